"""Studies built on the sizing solver: many independent runs and what they add up to.

:mod:`.executor` runs points in this process, in worker processes or on a Dask cluster,
with a progress bar and the checkpoints of :mod:`.checkpoint`; :mod:`.pareto` traces
Pareto fronts by the epsilon-constraint method (:mod:`.front`: what a front is and its
files; :mod:`.front_chart`: its chart); :mod:`.robust` estimates the chance of exceeding
each limit under an uncertain pulse and occupant (the model of :mod:`.uncertainty`);
:mod:`.report` writes the engineering report of a sizing problem.
"""
