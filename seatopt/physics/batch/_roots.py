"""Roots of polynomials on an interval, found without sampling (numba).

The event search of both exact simulators (:mod:`seatopt.physics.simulate`, which calls
:func:`crossings`, and the batch kernel, which calls :func:`first_crossing` and
:func:`band` from :mod:`._mode`).

Inside one integration step every event function is a polynomial in the step's fraction
σ (its Taylor series).  :func:`first_crossing` cuts it into monotone pieces at the roots of
its first derivative, which it finds the same way from the roots of the next derivative,
starting from the lowest derivative that the bound |p₀| > Σ_{j≥1}|p_j| shows to have no
root on the interval; the first piece whose ends bracket zero in the event's direction holds
the crossing, which safeguarded Newton iteration polishes to 1e-15 of the interval.  So
every crossing is found, a pair of crossings closer together than any sampling would
resolve (a touch-and-go of the distortion across a kink) included.

:func:`crossings` applies it to many polynomials at once, each with the round-off band that
keeps a terminal event from firing on noise (:data:`NOISE`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

NOISE = 1e-13
"""A terminal event's round-off band, relative to its function's change over the interval:
a function that starts within the band (on its switching surface) departs from the
current branch once it leaves the band.  At rest on a switching surface the state's own
tolerance is zero, and a pulse rising from zero would otherwise make the branch chatter
at round-off."""


@njit(cache=True, inline="always", error_model="numpy")
def horner(p, deg, u):
    f = 0.0
    for j in range(deg, -1, -1):
        f = f * u + p[j]
    return f


@njit(cache=True, inline="always", error_model="numpy")
def _definite(p, deg):
    """Whether the polynomial has no root on [0, 1] by |p₀| > Σ_{j≥1}|p_j|."""
    spread = 0.0
    for j in range(1, deg + 1):
        spread += abs(p[j])
    return abs(p[0]) > spread


@njit(cache=True, error_model="numpy")
def _root(p, deg, lo, hi, f_lo, f_hi):
    """The root in [lo, hi] of p (f_lo, f_hi its values there, of opposite signs):
    Newton from the secant, kept in the shrinking bracket, to 1e-15."""
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi
    if (f_lo > 0.0) == (f_hi > 0.0):
        return lo if abs(f_lo) <= abs(f_hi) else hi
    x = lo - f_lo * (hi - lo) / (f_hi - f_lo)
    for _ in range(200):
        f, df = 0.0, 0.0
        for j in range(deg, -1, -1):
            df = df * x + f
            f = f * x + p[j]
        if f == 0.0:
            return x
        if (f > 0.0) == (f_lo > 0.0):
            lo = x
        else:
            hi = x
        x_new = x - f / df if df != 0.0 else lo - 1.0
        if not (lo <= x_new <= hi):
            x_new = 0.5 * (lo + hi)
        if abs(x_new - x) <= 1e-15 or hi - lo <= 1e-15:
            return x_new
        x = x_new
    return x


@njit(cache=True, error_model="numpy")
def first_crossing(c, order, s_end, direction, d, roots, new_roots):
    """The first σ in [0, s_end] where the polynomial c (lowest first, degree ``order``)
    crosses zero in ``direction`` (+1 rising, −1 falling, 0 either), or −1.

    The polynomial on u = σ/s_end is cut into monotone pieces at the roots of its first
    derivative, found from the lowest derivative the bound shows to be root-free; the
    first piece whose ends bracket zero the right way holds the crossing.
    """
    deg = order
    s, total = 1.0, 0.0
    for j in range(order + 1):
        d[0, j] = c[j] * s
        total += abs(d[0, j])
        s *= s_end
    # terms below 1e-18 of the whole cannot move a value on [0, 1] past round-off
    while deg > 0 and abs(d[0, deg]) <= 1e-18 * total:
        deg -= 1
    if deg == 0 or _definite(d[0], deg):
        return -1.0
    top = 1  # the first derivative level that has no root on [0, 1]
    while True:
        for j in range(deg - top + 1):
            d[top, j] = (j + 1) * d[top - 1, j + 1]
        if top == deg or _definite(d[top], deg - top):
            break
        top += 1
    n_r = 0
    for level in range(top - 1, 0, -1):  # roots of d[level] from those of d[level + 1]
        dl = deg - level
        n_new = 0
        a = 0.0
        f_a = horner(d[level], dl, a)
        for k in range(n_r + 1):
            b = roots[k] if k < n_r else 1.0
            if b <= a:
                continue
            f_b = horner(d[level], dl, b)
            if f_a == 0.0 or (f_a > 0.0) != (f_b > 0.0):
                if f_a == 0.0:
                    r = a
                else:
                    r = _root(d[level], dl, a, b, f_a, f_b)
                if n_new == 0 or r > new_roots[n_new - 1]:
                    new_roots[n_new] = r
                    n_new += 1
            a, f_a = b, f_b
        for k in range(n_new):
            roots[k] = new_roots[k]
        n_r = n_new
    a = 0.0
    f_a = d[0, 0]
    for k in range(n_r + 1):
        b = roots[k] if k < n_r else 1.0
        if b < a:
            continue
        f_b = horner(d[0], deg, b)
        sa = 0.0 if f_a == 0.0 else (1.0 if f_a > 0.0 else -1.0)
        sb = 0.0 if f_b == 0.0 else (1.0 if f_b > 0.0 else -1.0)
        if sa * sb <= 0.0 and (f_b - f_a) * direction >= 0.0:
            return _root(d[0], deg, a, b, f_a, f_b) * s_end
        a, f_a = b, f_b
    return -1.0


@njit(cache=True, error_model="numpy")
def band(c, order, s_end, direction):
    """Where the function starts inside the round-off band about zero (see :data:`NOISE`),
    shift c₀ by the band against ``direction``: the departure counts once it leaves the
    band.  A function that starts outside it crosses for real, and is left alone."""
    spread, power = 0.0, 1.0
    for j in range(1, order + 1):
        power *= s_end
        spread += abs(c[j]) * power
    width = NOISE * spread
    if abs(c[0]) <= width:
        c[0] -= direction * width


@njit(cache=True, error_model="numpy")
def crossings(coef, direction, s_end, terminal):
    """First crossings of many polynomials: ``coef`` (P, N+1), lowest first; ``direction``
    (P,) +1 rising, −1 falling, 0 either; ``s_end`` (P,) the interval's ends; terminal
    events (``terminal``, (P,) bool) get the round-off band.  Returns (P,) σ, NaN where
    there is none."""
    n_poly, width = coef.shape
    order = width - 1
    out = np.full(n_poly, np.nan)
    d = np.zeros((width, width))
    roots, new_roots = np.zeros(width), np.zeros(width)
    c = np.zeros(width)
    for p in range(n_poly):
        c[:] = coef[p]
        if terminal[p] and direction[p] != 0.0:
            band(c, order, s_end[p], direction[p])
        sig = first_crossing(c, order, s_end[p], direction[p], d, roots, new_roots)
        if sig >= 0.0:
            out[p] = sig
    return out
