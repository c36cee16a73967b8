"""The seat law in the kernel: the backbone of piecewise-linear terms and its modes (numba).

A seat is the vector of :mod:`._format` (``S_*``): a header, then (kind, coefficient,
offset) per backbone term, a linear term, a ramp (a kink) or a step.  A *mode* fixes the
branch of every kink, the loading state of a hysteretic seat and the contact; in it the
seat force is affine in the state, F = f_x·x + f_v·ẋ + f_0 (:func:`_affine`), and every
kink is a switching function linear in (x, ẋ).  The same law as
:class:`seatopt.physics.seats.ForceLaw`, which the encoder reads.
"""

from __future__ import annotations

import math

from numba import njit

from ._format import (
    LINEAR,
    RAMP,
    S_HYST,
    S_K,
    S_NTERMS,
    S_SLACK,
    S_TERMS,
    S_XD,
)


@njit(cache=True, error_model="numpy")
def _n_kinks(seat):
    n = 0
    for i in range(int(seat[S_NTERMS])):
        if int(seat[S_TERMS + 3 * i]) != LINEAR:
            n += 1
    return n


@njit(cache=True, error_model="numpy")
def _backbone(seat, u):
    """The loading curve F(u), every branch taken from u itself (exact)."""
    f = 0.0
    for i in range(int(seat[S_NTERMS])):
        kind = int(seat[S_TERMS + 3 * i])
        coef, off = seat[S_TERMS + 3 * i + 1], seat[S_TERMS + 3 * i + 2]
        if kind == LINEAR:
            f += coef * u
        elif kind == RAMP:
            if u - off > 0.0:
                f += coef * (u - off)
        elif u - off > 0.0:
            f += coef
    return f


@njit(cache=True, error_model="numpy")
def _work(seat, u):
    """∫₀ᵘ backbone (J), u clipped at 0 (seats.ForceLaw.work)."""
    u = max(u, 0.0)
    w = 0.0
    for i in range(int(seat[S_NTERMS])):
        kind = int(seat[S_TERMS + 3 * i])
        coef, off = seat[S_TERMS + 3 * i + 1], seat[S_TERMS + 3 * i + 2]
        z = u - off
        if kind == LINEAR:
            w += coef * 0.5 * z * z
        elif kind == RAMP:
            r = max(z, 0.0)
            w += coef * 0.5 * r * r
        else:
            w += coef * max(z, 0.0)
    return w


@njit(cache=True, error_model="numpy")
def _post_elastic(seat, u_top):
    x_d = seat[S_XD]
    if not math.isfinite(x_d):
        return 0.0
    return max(_work(seat, u_top) - _work(seat, x_d), 0.0)


@njit(cache=True, error_model="numpy")
def _equilibrium(seat, target):
    """The least distortion x₀ where the backbone carries ``target`` (N), or NaN."""
    slack = seat[S_SLACK]
    if target == 0.0:
        return 0.0
    x_hi = slack + 1e-3
    while _backbone(seat, x_hi - slack) < target:
        x_hi = slack + 2.0 * (x_hi - slack)
        if x_hi > 1e3:
            return math.nan
    lo, hi = slack, x_hi
    for _ in range(200):  # bisection to round-off (the backbone is piecewise linear)
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if _backbone(seat, mid - slack) - target < 0.0:
            lo = mid
        else:
            hi = mid
    # the exact root on the linear piece holding it
    u_lo, u_hi = lo - slack, hi - slack
    f_lo, f_hi = _backbone(seat, u_lo) - target, _backbone(seat, u_hi) - target
    if f_hi != f_lo and f_lo < 0.0 <= f_hi:
        return lo - f_lo * (hi - lo) / (f_hi - f_lo)
    return hi


@njit(cache=True, error_model="numpy")
def _affine(seat, c, loading, u_m, f_m, signs, n_kinks, sw, active):
    """The mode's affine rows: force (fx, fv, f0), spring (ex, e0) and every switching
    function's row (x, ẋ, 1) into ``sw``, with ``active`` marking those evaluated."""
    hyst = seat[S_HYST] != 0.0
    slack, k = seat[S_SLACK], seat[S_K]
    if hyst and not loading:
        ex, e0 = k, f_m - k * (u_m + slack)
        for j in range(n_kinks):
            sw[j, 0] = 0.0
            sw[j, 1] = 0.0
            sw[j, 2] = 0.0
            active[j] = False
    else:
        e1, eu0 = 0.0, 0.0
        j = 0
        for i in range(int(seat[S_NTERMS])):
            kind = int(seat[S_TERMS + 3 * i])
            coef, off = seat[S_TERMS + 3 * i + 1], seat[S_TERMS + 3 * i + 2]
            if kind == LINEAR:
                e1 += coef
                continue
            if signs[j]:
                if kind == RAMP:
                    e1 += coef
                    eu0 -= coef * off
                else:
                    eu0 += coef
            sw[j, 0] = 1.0
            sw[j, 1] = 0.0
            sw[j, 2] = -slack - off
            active[j] = True
            j += 1
        ex, e0 = e1, eu0 - e1 * slack
    ic = n_kinks
    sw[ic, 0], sw[ic, 1], sw[ic, 2] = ex, 0.0, e0
    active[ic] = True
    on = 1.0 if signs[ic] else 0.0
    if c != 0.0:
        sw[ic + 1, 0], sw[ic + 1, 1], sw[ic + 1, 2] = ex, c, e0
        active[ic + 1] = True
        on = on * (1.0 if signs[ic + 1] else 0.0)
        return on * ex, on * c, on * e0, ex, e0
    return on * ex, 0.0, on * e0, ex, e0


@njit(cache=True, error_model="numpy")
def _initial_signs(seat, c, x, v, n_kinks, signs):
    u = x - seat[S_SLACK]
    j = 0
    for i in range(int(seat[S_NTERMS])):
        if int(seat[S_TERMS + 3 * i]) != LINEAR:
            signs[j] = u - seat[S_TERMS + 3 * i + 2] > 0.0
            j += 1
    e = _backbone(seat, u)
    signs[n_kinks] = e > 0.0
    if c != 0.0:
        signs[n_kinks + 1] = e + c * v > 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _tolerance(r0, r1, r2, x, v):
    return 1e-12 * (abs(r0 * x) + abs(r1 * v) + abs(r2) + 1e-300)


@njit(cache=True, inline="always", error_model="numpy")
def _same_row(sw, i, j):
    for col in range(3):
        p, q = sw[i, col], sw[j, col]
        if abs(p - q) > 1e-12 * max(abs(p), abs(q)):
            return False
    return True
