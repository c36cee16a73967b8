"""Exact integrals of a pulse over the steps of a time grid.

The limiting-performance programs (:mod:`seatopt.bounds`) discretise the occupant's motion
on a grid and need, for each step, the velocity change and the displacement the floor
pulse alone imposes.  Integrating the pulse exactly over each step, instead of sampling it
at the nodes, keeps a short secondary or a record's corner from falling between nodes.
"""

from __future__ import annotations

import numpy as np

from .base import Pulse
from .record import Record
from .sums import Composite, Sequence

__all__ = ["breaks", "step_integrals"]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(5)


def breaks(pulse: Pulse) -> list[float]:
    """Every time where the pulse (or its slope) may jump: corners and record samples.

    Parameters
    ----------
    pulse : Pulse
        Any pulse of the package.

    Returns
    -------
    list of float
        The times (s): each shape's corners, every sample of a record, those of a
        composite's base and secondaries and of a sequence's members.
    """
    if isinstance(pulse, Record):
        return list(pulse.time + pulse.start)
    if isinstance(pulse, Composite):
        out = breaks(pulse.base)
        for s in pulse.secondaries:
            out += breaks(s)
        return out
    if isinstance(pulse, Sequence):
        return [c for p in pulse.pulses for c in breaks(p)]
    return list(pulse.corners())


def step_integrals(
    pulse: Pulse | None, grid: np.ndarray, g_w: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """A_k = ∫(a + g_w) ds and B_k = ∫(t_{k+1} − s)(a + g_w) ds over each step of ``grid``.

    Gauss–Legendre quadrature, 5 points, on sub-intervals split at every break of the
    pulse (:func:`breaks`): exact for piecewise-polynomial pulses of degree ≤ 9 and to
    round-off for half-sines.

    Parameters
    ----------
    pulse : Pulse or None
        Floor deceleration a(t), m/s²; ``None`` for none (only g_w acts).
    grid : numpy.ndarray
        Node times t_0 < … < t_N, s.
    g_w : float
        Constant deceleration added to the pulse, m/s² (the occupant's weight, 1 g, or 0).

    Returns
    -------
    A : numpy.ndarray
        Velocity change over each step, m/s (N).
    B : numpy.ndarray
        Displacement over each step from the load alone, m (N): the load's contribution to
        x_{k+1} − x_k − h·v_k.
    """
    grid = np.asarray(grid, dtype=float)
    n, h = grid.size - 1, np.diff(grid)
    A = g_w * h
    B = 0.5 * g_w * h * h
    if pulse is None:
        return A, B
    extra = [c for c in breaks(pulse) if grid[0] < c < grid[-1]]
    pts = np.union1d(grid, np.asarray(extra, dtype=float))
    lo, hi = pts[:-1], pts[1:]
    keep = hi - lo > 1e-15 * max(grid[-1], 1.0)
    lo, hi = lo[keep], hi[keep]
    half, mid = 0.5 * (hi - lo), 0.5 * (hi + lo)
    s = mid[:, None] + half[:, None] * _GL_X[None, :]
    wts = half[:, None] * _GL_W[None, :]
    a = np.asarray(pulse(s.ravel()), dtype=float).reshape(s.shape)
    step = np.clip(np.searchsorted(grid, mid, side="right") - 1, 0, n - 1)
    t_next = grid[step + 1]
    A = A + np.bincount(step, weights=(wts * a).sum(axis=1), minlength=n)
    B = B + np.bincount(step, weights=(wts * a * (t_next[:, None] - s)).sum(axis=1), minlength=n)
    return A, B
