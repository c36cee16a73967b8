"""Static tests: the qualities of a measured force–deflection curve (Figs. 3 and 14).

NACA Report 1332 judges a seat by three statically measurable qualities; two of them come
from its static force–deflection curve: the elastic limit (where the curve leaves its
initial line) and the energy absorbed beyond it up to breaking (the area of Fig. 14).
The force laws (:mod:`seatopt.seats`) read a static test through these, and the report's
equations (:mod:`seatopt.formulas`) list them with Fig. 14.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["elastic_limit", "force_deflection", "post_elastic_energy"]


def force_deflection(
    deflection: Any, force: Any, what: str, min_samples: int = 3
) -> tuple[np.ndarray, np.ndarray]:
    """Validated arrays of a measured force–deflection curve (m, N).

    Parameters
    ----------
    deflection : array_like
        Deflections of the static test (m), strictly increasing.
    force : array_like
        The force at each deflection (N).
    what : str
        The quantity being computed from the curve, named in error messages.
    min_samples : int
        The fewest samples accepted.

    Returns
    -------
    deflection, force : numpy.ndarray
        The curve as 1-D float arrays (m, N).

    Raises
    ------
    ValueError
        Naming ``what`` and the rule: equal 1-D lengths, at least ``min_samples`` samples,
        finite numbers, strictly increasing deflection.
    """
    x = np.asarray(deflection, dtype=float)
    f = np.asarray(force, dtype=float)
    if x.ndim != 1 or f.shape != x.shape:
        raise ValueError(f"{what}: deflection and force must be 1-D arrays of equal length")
    if x.size < min_samples:
        raise ValueError(f"{what}: at least {min_samples} samples are needed, got {x.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(f))):
        raise ValueError(f"{what}: deflection and force must be finite numbers (NaN found)")
    if np.any(np.diff(x) <= 0):
        i = int(np.flatnonzero(np.diff(x) <= 0)[0])
        raise ValueError(f"{what}: deflection must increase strictly (sample {i + 1})")
    return x, f


def elastic_limit(
    deflection: Any, force: Any, linearity: float = 0.02, stiffness: float | None = None
) -> float:
    """Elastic limit of a measured force–deflection curve (Figs. 3 and 14).

    The initial line is the first segment of the curve (through its first two samples),
    or, given ``stiffness``, the line k·x through the origin.  The elastic limit is the last
    sample before the force first falls short of that line by more than ``linearity``
    times the line's value.

    Parameters
    ----------
    deflection, force : array_like
        The curve, deflection strictly increasing (m, N).
    linearity : float
        Allowed fractional departure from the initial line (default 2 %).
    stiffness : float, optional
        Slope of the initial line through the origin (N/m), e.g. a least-squares fit.

    Returns
    -------
    float
        Deflection x_d at the elastic limit (m).

    Raises
    ------
    ValueError
        If the curve never leaves the initial line.
    """
    what = "elastic limit (Fig. 14)"
    x, f = force_deflection(deflection, force, what)
    return _detect_elastic_limit(x, f, linearity, what, stiffness)


def _detect_elastic_limit(
    x: np.ndarray, f: np.ndarray, linearity: float, what: str, stiffness: float | None = None
) -> float:
    if not 0.0 < linearity < 1.0:
        raise ValueError(f"{what}: linearity must lie in (0, 1), got {linearity!r}")
    if stiffness is None:
        line = f[0] + (f[1] - f[0]) / (x[1] - x[0]) * (x - x[0])
    else:
        line = stiffness * x
    below = np.flatnonzero(f < line - linearity * np.abs(line))
    below = below[below > 0]
    if below.size == 0:
        raise ValueError(f"{what}: the curve never leaves its initial line; no elastic limit")
    return float(x[int(below[0]) - 1])


def post_elastic_energy(
    deflection: Any,
    force: Any,
    elastic_limit: float | None = None,
    x_max: float | None = None,
    linearity: float = 0.02,
) -> float:
    """Energy absorbed beyond the elastic limit: the area under the curve, Fig. 14.

    The area ∫ F dx from the elastic limit x_d to ``x_max`` (default: the last sample)
    under the piecewise-linear curve through the samples (trapezoidal rule, exact for a
    piecewise-linear curve; the end points are interpolated linearly).

    Parameters
    ----------
    deflection, force : array_like
        Measured static force–deflection curve, deflection strictly increasing (m, N).
    elastic_limit : float, optional
        Deflection x_d at the elastic limit (m).  Default: detected by
        :func:`elastic_limit` as the last sample before the force departs from the initial
        line by more than ``linearity``.
    x_max : float, optional
        Deflection up to which the energy is counted (m), e.g. the breaking point.
    linearity : float
        Departure fraction for the detection of the elastic limit.

    Returns
    -------
    float
        The post-elastic energy (J); zero if ``x_max`` ≤ x_d.
    """
    what = "post-elastic energy (Fig. 14)"
    x, f = force_deflection(deflection, force, what)
    if elastic_limit is None:
        x_d = _detect_elastic_limit(x, f, linearity, what)
    else:
        x_d = float(elastic_limit)
    x_e = float(x[-1]) if x_max is None else float(x_max)
    for value, name in ((x_d, "elastic limit"), (x_e, "x_max")):
        if not (math.isfinite(value) and x[0] <= value <= x[-1]):
            raise ValueError(
                f"{what}: {name} {value!r} must lie within the measured deflections "
                f"[{x[0]:g}, {x[-1]:g}]"
            )
    if x_e <= x_d:
        return 0.0
    inside = (x > x_d) & (x < x_e)
    xs = np.concatenate([[x_d], x[inside], [x_e]])
    fs = np.interp(xs, x, f)
    return float(np.sum(0.5 * (fs[1:] + fs[:-1]) * np.diff(xs)))
