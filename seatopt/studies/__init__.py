"""Studies built on the sizing solver: many independent runs and what they add up to.

:mod:`.executor` runs points in this process, in worker processes or on a Dask cluster,
with checkpoints and a progress bar; :mod:`.pareto` traces Pareto fronts by the
epsilon-constraint method; :mod:`.robust` estimates the chance of exceeding each limit
under an uncertain pulse and occupant; :mod:`.report` writes the engineering report of a
sizing problem.
"""
