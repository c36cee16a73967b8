"""Exact simulation in batches at compiled speed, and the true worst timing.

:func:`simulate` runs many seats through many pulses (numpy broadcasting) with the physics,
events and end of run of :func:`seatopt.simulate`, compiled with numba and keeping no
trajectory; :func:`sweep` runs one seat at many starts of a composite pulse's secondaries;
:func:`worst_case` finds the starts that maximise the stroke, the peak or the DRI, by a
dense sweep and refinement
(docs/physics.md, "The batch simulator").  Trajectories stay with :func:`seatopt.simulate`,
which remains the reference.
"""

from . import _cache, _kernel, _law, _mode, _pulse, _roots
from ._api import FIGURES, BatchResult, Worst, WorstCase, simulate, sweep, worst_case

# Before the first call loads a compiled kernel: one that holds an edited callee is dropped.
_cache.refresh([_roots, _law, _pulse, _mode, _kernel])

__all__ = ["BatchResult", "Worst", "WorstCase", "simulate", "sweep", "worst_case", "FIGURES"]
