"""The Dynamic Response Index: the spinal-injury measure of a vertical seat.

Stech & Payne (1969) model the occupant's spine as a damped single-degree-of-freedom
system driven by the seat-pan acceleration z̈(t) (MIL-S-9479, MIL-S-58095; see the
standards notes)::

    δ″ + 2ζω δ′ + ω² δ = z̈(t),    ω = 52.9 rad/s,  ζ = 0.224,

and DRI = ω²·δ_max / g, the largest spinal compression expressed as a static load factor.
A DRI of 18 is commonly taken as about a 5 % risk of spinal injury.

seatopt drives the model with the occupant deceleration it reports (the seat force per
unit mass, F/m): with the weight on, that is the specific force a seat-pan accelerometer
reads, so an occupant at rest has DRI 1, the spine compressed by the body's own weight.
"""

from __future__ import annotations

import numpy as np

from .units import G0

__all__ = ["OMEGA", "ZETA", "spine_response", "dri"]

OMEGA = 52.9  # rad/s, Stech & Payne (1969)
ZETA = 0.224


def spine_response(
    t: np.ndarray, accel: np.ndarray, dt: float = 5e-5
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The spine model's compression δ and rate δ′ for an acceleration history.

    Parameters
    ----------
    t, accel : array
        Times (s, non-decreasing: at a repeated time the last value holds) and seat-pan
        acceleration (m/s², positive compressing the
        spine), joined by straight lines.
    dt : float
        Uniform step the history is resampled on (s).  The response at the steps is the
        exact one to the piecewise-linear input through them (first-order hold); only
        the resampling of a non-uniform history (linear) errs, by O(dt²·ä).

    Returns
    -------
    t_u, delta, rate : array
        The uniform times, δ (m) and δ′ (m/s).
    """
    t = np.asarray(t, dtype=float)
    a = np.asarray(accel, dtype=float)
    bad = t.ndim != 1 or t.shape != a.shape or t.size < 2
    if bad or np.any(np.diff(t) < -1e-12 * max(abs(t[-1] - t[0]), 1.0)):
        raise ValueError("dri: need matching 1-D time and acceleration arrays, time increasing")
    order = np.argsort(t, kind="stable")  # rounding-level disorder of merged output grids
    t, a = t[order], a[order]
    keep = np.append(np.diff(t) > 0, True)  # a repeated time (an event) keeps its last value
    t, a = t[keep], a[keep]
    if t.size < 2:
        raise ValueError("dri: need matching 1-D time and acceleration arrays, time increasing")
    n = max(int(np.ceil((t[-1] - t[0]) / dt)), 1)
    t_u = np.linspace(t[0], t[-1], n + 1)
    u = np.interp(t_u, t, a)
    # Imported here: scipy.signal is a quarter of the solver's import time (0.37 of 1.35 s,
    # paid by every command and by the fork server of a sweep's workers), and only a
    # vertical axis's DRI needs it.
    from scipy.signal import lfilter

    delta, rate = (lfilter(b, den, u) for b, den in _filters(t_u[1] - t_u[0]))
    return t_u, delta, rate


def _filters(h: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """The first-order-hold (ramp-invariant) discretisation of the spine model at step h,
    as one IIR filter per output (δ, δ′): exact at the steps for piecewise-linear input,
    run at C speed by :func:`scipy.signal.lfilter` from rest."""
    from scipy.signal import cont2discrete, ss2tf  # see spine_response

    a = np.array([[0.0, 1.0], [-(OMEGA**2), -2.0 * ZETA * OMEGA]])
    system = (a, np.array([[0.0], [1.0]]), np.eye(2), np.zeros((2, 1)))
    a_d, b_d, c_d, d_d, _ = cont2discrete(system, h, "foh")
    out = []
    for row in range(2):
        num, den = ss2tf(a_d, b_d, c_d[row : row + 1], d_d[row : row + 1])
        out.append((np.ravel(num), den))
    return out


def dri(t: np.ndarray, accel: np.ndarray, g: float = G0, dt: float = 5e-5) -> float:
    """Dynamic Response Index DRI = ω²·max δ / g of an acceleration history.

    Parameters
    ----------
    t : array
        Times (s), non-decreasing, as for :func:`spine_response`.
    accel : array
        Seat-pan acceleration at ``t`` (m/s², positive compressing the spine), joined by
        straight lines.
    g : float
        m/s² per g that the peak static load factor is expressed in (default 9.80665).
    dt : float
        Uniform step of the spine model's resampled input (s), see :func:`spine_response`.

    Returns
    -------
    float
        The DRI: the largest spinal compression δ as a static load factor, in g (18 is about
        a 5 % risk of spinal injury).
    """
    _, delta, _ = spine_response(t, accel, dt)
    return float(OMEGA**2 * np.max(delta) / g)
