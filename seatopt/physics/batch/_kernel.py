"""The compiled core of the batch simulator: one exact run per call of :func:`run_many`'s loop.

The physics and the event logic are those of :mod:`seatopt.simulate` (the reference), in
numba: the seat law is a sum of piecewise-linear terms of the structural distortion u, each
kink a switching function linear in the state; a *mode* fixes every kink's branch, the
loading state of a hysteretic seat and the contact; inside a mode on a pulse segment the
motion is the autonomous linear system ż = M z with

    z = (x, ẋ, [δ, δ′, F₀/m], w₀, w₁, y₁, q₁, …, y_F, q_F)

where w₀ + w₁·s is the linear part of the load a(t) + g_w − F₀/m over the step, (y_k, q_k)
the sine and cosine parts of the pulse at its k-th distinct frequency Ω_k, and (δ, δ′) the
spine model of the DRI (only where asked).  M depends on the mode only through
K = F_x/m and C = F_v/m, so the Taylor rows R_j = rows of (M h)^j/j! (j ≤ 15, ρh ≤ 1/2
with ρ a bound of M's rates: remainder below 1e-18) are built once per (K, C) and kept in a
small cache across the runs of a batch; the pulse's amplitudes and phases live in the
state.  A step advances z by Φ = Σ R_j; inside a step every event function is a polynomial
in σ = (t − t_i)/h whose coefficients come from the same rows.

Events are found without sampling: a step is searched only where the event's value at its
start is no larger than a bound of its change over the step (Σ_{j≥1}|R_j|·|z|, then the
exact Σ_{j≥1}|c_j|), and there the polynomial is cut into monotone pieces at the roots of its
derivatives (each found the same way, from the first derivative that the bound shows has
no root), so every crossing is found, a touch-and-go pair of crossings inside a step
included.  The root is polished by safeguarded Newton to 1e-15 of the step.  The reference
simulator searches its steps with the same routine (:func:`crossings`).

Every compiled function lives in this one module: numba's on-disk cache (``cache=True``,
the compile paid once per machine) keys each function on its own file, and would keep a
stale copy of a jitted helper changed in another module.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..dri import OMEGA as SPINE_OMEGA
from ..dri import ZETA as SPINE_ZETA

ORDER = 15
NT = ORDER + 1
THETA = 0.5  # ρh: the Taylor remainder (ρh)^16/16! < 1e-18
H_MAX = 1.0  # s: the step of a mode with no rate at all (its motion is a cubic in time)
MAX_CACHE = 16
LOW = 3  # the search test takes the series up to σ² exactly and bounds the rest
MAX_MODES = 200_000  # mode changes in one run before it is declared chattering

# seat vector: a header, then (kind, coefficient, offset) per backbone term
S_NTERMS, S_HYST, S_K, S_SLACK, S_ZETA, S_XD, S_XB, S_XBOT = 0, 1, 2, 3, 4, 5, 6, 7
S_TERMS = 8
LINEAR, RAMP, STEP = 0, 1, 2

# piece columns: a(t) = c0 + c1·t + A·sin(Ω·t + φ) on [t0, t1]; slot of Ω; component
P_T0, P_T1, P_C0, P_C1, P_A, P_OM, P_PHI, P_SLOT, P_COMP = 0, 1, 2, 3, 4, 5, 6, 7, 8
P_COLS = 9

# event kinds
EV_SWITCH, EV_UNLOAD, EV_BREAK, EV_RELOAD, EV_TURN, EV_FMAX, EV_SPINE = 0, 1, 2, 3, 4, 5, 6

# outputs per run
O_PEAK, O_TPEAK, O_STROKE, O_TSTROKE, O_BROKE, O_BOTTOMED = 0, 1, 2, 3, 4, 5
O_POST, O_DRI, O_STATUS, O_TEND, O_MODES = 6, 7, 8, 9, 10
N_OUT = 11
STATUS_OK, STATUS_STALLED, STATUS_CHATTER = 0, 1, 2


# --------------------------------------------------------------------------- polynomial roots
#
# Roots of polynomials on an interval, found without sampling: the event search of both
# exact simulators (:mod:`seatopt.simulate` and :mod:`seatopt.batch`).
#
# Inside one integration step every event function is a polynomial in the step's fraction
# σ (its Taylor series).  :func:`first_crossing` cuts it into monotone pieces at the roots of
# its first derivative, which it finds the same way from the roots of the next derivative,
# starting from the lowest derivative that the bound |p₀| > Σ_{j≥1}|p_j| shows to have no
# root on the interval; the first piece whose ends bracket zero in the event's direction holds
# the crossing, which safeguarded Newton iteration polishes to 1e-15 of the interval.  So
# every crossing is found, a pair of crossings closer together than any sampling would
# resolve (a touch-and-go of the distortion across a kink) included.
#
# :func:`crossings` applies it to many polynomials at once, each with the round-off band that
# keeps a terminal event from firing on noise (:data:`NOISE`).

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


# --------------------------------------------------------------------------- the seat law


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


# --------------------------------------------------------------------------- the pulse


@njit(cache=True, inline="always", error_model="numpy")
def _find(pieces, lo, hi, t):
    """The last piece in [lo, hi) starting at or before t (lo − 1 if none)."""
    a, b = lo, hi
    while a < b:
        mid = (a + b) // 2
        if pieces[mid, P_T0] <= t:
            a = mid + 1
        else:
            b = mid
    return a - 1


@njit(cache=True, inline="always", error_model="numpy")
def _piece_value(pieces, i, t):
    a = pieces[i, P_C0] + pieces[i, P_C1] * t
    if pieces[i, P_A] != 0.0:
        a += pieces[i, P_A] * math.sin(pieces[i, P_OM] * t + pieces[i, P_PHI])
    return a


@njit(cache=True, error_model="numpy")
def _pulse_at(pieces, comp, t):
    """a(t): each component's piece holding t (ends included), summed."""
    a = 0.0
    for c in range(comp.size - 1):
        i = _find(pieces, comp[c], comp[c + 1], t)
        if i >= comp[c] and t <= pieces[i, P_T1]:
            a += _piece_value(pieces, i, t)
    return a


@njit(cache=True, error_model="numpy")
def _segment(pieces, comp, lo, hi, act):
    """The pieces acting on the segment [lo, hi] (by its midpoint, as Pulse.closed_form)
    into ``act``; returns their number and the bits of the frequency slots they use."""
    tm = 0.5 * (lo + hi)
    n = 0
    mask = 0
    for c in range(comp.size - 1):
        first = comp[c]
        i = _find(pieces, first, comp[c + 1], tm)
        if i < first or tm >= pieces[i, P_T1] or (i == first and tm <= pieces[i, P_T0]):
            continue
        act[n] = i
        n += 1
        if pieces[i, P_A] != 0.0:
            mask |= 1 << int(pieces[i, P_SLOT])
    return n, mask


@njit(cache=True, error_model="numpy")
def _corners(pieces, t_init):
    """Piece ends after t_init, sorted, those closer than 1e-9 s merged into the later."""
    raw = np.empty(2 * pieces.shape[0])
    for i in range(pieces.shape[0]):
        raw[2 * i] = pieces[i, P_T0]
        raw[2 * i + 1] = pieces[i, P_T1]
    raw.sort()
    out = np.empty(raw.size)
    n = 0
    for c in raw:
        if c <= t_init:
            continue
        if n > 0 and c - out[n - 1] < 1e-9:
            out[n - 1] = c
        else:
            out[n] = c
            n += 1
    return out[:n]


# --------------------------------------------------------------------------- propagators


@njit(cache=True, inline="always", error_model="numpy")
def _layout(n_freq, dri):
    """(dynamic rows, index of w₀, state size)."""
    base = 5 if dri else 2
    return (4 if dri else 2), base, base + 2 + 2 * n_freq


@njit(cache=True, error_model="numpy")
def _entry(cache_key, cache_n, big_k, big_c, mask, freqs, dri, c_r, c_phi, c_w, c_h, c_cs):
    """The cache slot of the propagator of (K, C) with the frequencies in ``mask`` (bits)
    acting, built if missing.  The step is set by the rates acting: a frequency absent
    from the segment has zero amplitude in the state, so its columns do not matter."""
    n_used = cache_n[0]
    for i in range(min(n_used, MAX_CACHE)):
        if cache_key[i, 0] == big_k and cache_key[i, 1] == big_c and cache_key[i, 2] == mask:
            return i
    slot = n_used % MAX_CACHE
    cache_n[0] = n_used + 1
    cache_key[slot, 0], cache_key[slot, 1], cache_key[slot, 2] = big_k, big_c, mask
    rows, w0, n = _layout(freqs.size, dri)
    rho = math.sqrt(max(big_k, 0.0)) + abs(big_c)
    for k in range(freqs.size):
        if (mask >> k) & 1:
            rho = max(rho, abs(freqs[k]))
    if dri:
        rho = max(rho, SPINE_OMEGA * (1.0 + 2.0 * SPINE_ZETA))
    h = H_MAX if rho == 0.0 else min(THETA / rho, H_MAX)
    c_h[slot] = h
    mat = np.zeros((n, n))
    mat[0, 1] = 1.0
    mat[1, 0], mat[1, 1], mat[1, w0] = -big_k, -big_c, 1.0
    if dri:
        om2 = SPINE_OMEGA * SPINE_OMEGA
        mat[2, 3] = 1.0
        mat[3, 2], mat[3, 3] = -om2, -2.0 * SPINE_ZETA * SPINE_OMEGA
        mat[3, 0], mat[3, 1], mat[3, 4] = big_k, big_c, 1.0
    mat[w0, w0 + 1] = 1.0
    for k in range(freqs.size):
        iy = w0 + 2 + 2 * k
        mat[1, iy] = 1.0
        mat[iy, iy + 1] = freqs[k]
        mat[iy + 1, iy] = -freqs[k]
        c_cs[slot, k, 0] = math.cos(freqs[k] * h)
        c_cs[slot, k, 1] = math.sin(freqs[k] * h)
    mat *= h
    r = c_r[slot]
    r[:, :, :] = 0.0
    for i in range(rows):
        r[0, i, i] = 1.0
    for j in range(ORDER):
        scale = 1.0 / (j + 1)
        for i in range(rows):
            for col in range(n):
                acc = 0.0
                for m in range(n):
                    acc += r[j, i, m] * mat[m, col]
                r[j + 1, i, col] = acc * scale
    phi, w = c_phi[slot], c_w[slot]
    phi[:, :] = 0.0
    w[:, :] = 0.0
    for j in range(NT):
        for i in range(rows):
            for col in range(n):
                phi[i, col] += r[j, i, col]
                if j >= LOW:
                    w[i, col] += abs(r[j, i, col])
    for j in range(LOW, ORDER):  # the bound of ẍ's series: (j + 1)·|R_{j+1}|/h
        for col in range(n):
            w[rows, col] += (j + 1) * abs(r[j + 1, 1, col]) / h
    return slot


# --------------------------------------------------------------------------- one mode


@njit(cache=True, inline="always", error_model="numpy")
def _series(z, n, iw, freqs, h, big_k, big_c, dri, upto, u, ser):
    """Taylor coefficients in σ of the dynamic rows over a step from z, to order ``upto``:
    u_{j+1} = (M h) u_j / (j + 1) from u₀ = z, with M's sparsity (the mode's seat row,
    the load's ramp, each frequency's rotation, the spine model's row)."""
    for i in range(n):
        u[i] = z[i]
    rows = 4 if dri else 2
    for i in range(rows):
        ser[i, 0] = u[i]
    om2, damp = SPINE_OMEGA * SPINE_OMEGA, 2.0 * SPINE_ZETA * SPINE_OMEGA
    for j in range(upto):
        c = h / (j + 1)
        x, v = u[0], u[1]
        acc = u[iw] - big_k * x - big_c * v
        for k in range(freqs.size):
            iy = iw + 2 + 2 * k
            acc += u[iy]
            y, q = u[iy], u[iy + 1]
            u[iy], u[iy + 1] = c * freqs[k] * q, -c * freqs[k] * y
        if dri:
            d, dv = u[2], u[3]
            u[2] = c * dv
            u[3] = c * (u[4] - om2 * d - damp * dv + big_k * x + big_c * v)
            u[4] = 0.0
        u[0], u[1] = c * v, c * acc
        u[iw], u[iw + 1] = c * u[iw + 1], 0.0
        for i in range(rows):
            ser[i, j + 1] = u[i]


@njit(cache=True, inline="always", error_model="numpy")
def _event_poly(ser, h, e_r0, e_r1, e_r2, e_q, e_d, out):
    """The event's Taylor coefficients: r0·x + r1·ẋ + r2 + q·ẍ + d·δ′."""
    for j in range(NT):
        acc = e_r0 * ser[0, j] + e_r1 * ser[1, j]
        if e_q != 0.0 and j < ORDER:
            acc += e_q * (j + 1) * ser[1, j + 1] / h
        if e_d != 0.0:
            acc += e_d * ser[3, j]
        out[j] = acc
    out[0] += e_r2


@njit(cache=True, inline="always", error_model="numpy")
def _note(best, t, x, occ, delta):
    """Keep the largest occupant deceleration and distortion with their times, and δ."""
    if occ > best[0]:
        best[0], best[1] = occ, t
    if x > best[2]:
        best[2], best[3] = x, t
    if delta > best[4]:
        best[4] = delta


@njit(cache=True, inline="always", error_model="numpy")
def _may_vanish(c0, c1, c2, bound, s_end):
    """Whether c0 + c1·σ + c2·σ² + ρ(σ), |ρ| ≤ bound·σ³, can vanish on [0, s_end]."""
    q_end = c0 + (c1 + c2 * s_end) * s_end
    if (c0 > 0.0) != (q_end > 0.0) or c0 == 0.0 or q_end == 0.0:
        return True
    least = min(abs(c0), abs(q_end))
    if c1 * c2 < 0.0 and abs(c1) < 2.0 * abs(c2) * s_end:  # the vertex inside
        q_v = c0 - c1 * c1 / (4.0 * c2)
        if (q_v > 0.0) != (c0 > 0.0) or q_v == 0.0:
            return True
        least = min(least, abs(q_v))
    return least <= bound * s_end * s_end * s_end


@njit(cache=True, error_model="numpy")
def _solve_mode(ctx, force, t0, t1, y, segment, ev, n_ev, best, work):
    """Propagate the mode (its ``force`` rows (fx, fv, f0) on the pieces ``segment`` =
    (indices, count, frequency bits)) from t0 until t1 or its first terminal event.

    ``y`` (x, ẋ, δ, δ′) is updated in place; ``ev`` rows are (r0, r1, r2, q, d, direction,
    terminal, kind, index).  A step is searched for an event's root only where its series
    up to σ², with the rest bounded by W·|z|, may vanish (:func:`_may_vanish`).  Returns
    (time reached, index of the terminal event or −1).
    """
    pieces, _, freqs, m, g_w, _, _, _, dri = ctx
    fx, fv, f0 = force
    act, n_act, mask = segment
    cache_key, cache_n, c_r, c_phi, c_w, c_h, c_cs = work[0]
    z, az, ser, poly, dtab, roots, nroots, flag, found_sig, found_ev, low, u = work[1]
    big_k, big_c = fx / m, fv / m
    slot = _entry(cache_key, cache_n, big_k, big_c, mask, freqs, dri, c_r, c_phi, c_w, c_h, c_cs)
    phi, wb, h, cs = c_phi[slot], c_w[slot], c_h[slot], c_cs[slot]
    rows, iw, n = _layout(freqs.size, dri)
    _note(best, t0, y[0], (fx * y[0] + fv * y[1] + f0) / m, y[2])
    z[:n] = 0.0
    z[0], z[1] = y[0], y[1]
    if dri:
        z[2], z[3], z[4] = y[2], y[3], f0 / m
    w0, w1 = g_w - f0 / m, 0.0
    for k in range(n_act):
        i = act[k]
        w0 += pieces[i, P_C0] + pieces[i, P_C1] * t0
        w1 += pieces[i, P_C1]
        if pieces[i, P_A] != 0.0:
            psi = pieces[i, P_OM] * t0 + pieces[i, P_PHI]
            iy = iw + 2 + 2 * int(pieces[i, P_SLOT])
            z[iy] += pieces[i, P_A] * math.sin(psi)
            z[iy + 1] += pieces[i, P_A] * math.cos(psi)
    z[iw], z[iw + 1] = w0, w1
    n_steps = max(1, math.ceil((t1 - t0) / h - 1e-9))
    for step in range(n_steps):
        s_end = 1.0 if step < n_steps - 1 else (t1 - t0) / h - (n_steps - 1)
        _series(z, n, iw, freqs, h, big_k, big_c, dri, LOW, u, low)
        for col in range(n):
            az[col] = abs(z[col])
        bx, bv, ba, bd = 0.0, 0.0, 0.0, 0.0
        for col in range(n):
            bx += wb[0, col] * az[col]
            bv += wb[1, col] * az[col]
        if fv != 0.0:  # the force maximum's event reads ẍ
            for col in range(n):
                ba += wb[rows, col] * az[col]
        if dri:
            for col in range(n):
                bd += wb[3, col] * az[col]
        # ẍ's series from ẋ's: (j + 1)·V_{j+1}/h
        a0, a1, a2 = low[1, 1] / h, 2.0 * low[1, 2] / h, 3.0 * low[1, 3] / h
        # upper bounds over the step of x, F and δ: an extremum event that cannot beat the
        # largest value so far need not be located
        x_ub = low[0, 0] + abs(low[0, 1]) + abs(low[0, 2]) + bx
        x_lb = low[0, 0] - abs(low[0, 1]) - abs(low[0, 2]) - bx
        v_ub = low[1, 0] + abs(low[1, 1]) + abs(low[1, 2]) + bv
        v_lb = low[1, 0] - abs(low[1, 1]) - abs(low[1, 2]) - bv
        f_ub = (
            f0 + (fx * x_ub if fx >= 0.0 else fx * x_lb) + (fv * v_ub if fv >= 0.0 else fv * v_lb)
        )
        d_ub = math.inf
        if dri:
            bdd = 0.0
            for col in range(n):
                bdd += wb[2, col] * az[col]
            d_ub = low[2, 0] + abs(low[2, 1]) + abs(low[2, 2]) + bdd
        any_flag = False
        for e in range(n_ev):
            kind = ev[e, 7]
            if kind == EV_TURN and ev[e, 6] == 0.0:
                if x_ub <= best[2] and f_ub <= best[0] * m:
                    flag[e] = False
                    continue
            elif kind == EV_FMAX:
                if f_ub <= best[0] * m:
                    flag[e] = False
                    continue
            elif kind == EV_SPINE:
                if d_ub <= best[4]:
                    flag[e] = False
                    continue
            e_r0, e_r1, e_q, e_d = ev[e, 0], ev[e, 1], ev[e, 3], ev[e, 4]
            c0 = e_r0 * low[0, 0] + e_r1 * low[1, 0] + e_q * a0 + ev[e, 2]
            c1 = e_r0 * low[0, 1] + e_r1 * low[1, 1] + e_q * a1
            c2 = e_r0 * low[0, 2] + e_r1 * low[1, 2] + e_q * a2
            if dri:
                c0 += e_d * low[3, 0]
                c1 += e_d * low[3, 1]
                c2 += e_d * low[3, 2]
            bound = abs(e_r0) * bx + abs(e_r1) * bv + abs(e_q) * ba + abs(e_d) * bd
            flag[e] = _may_vanish(c0, c1, c2, bound, s_end)
            any_flag = any_flag or flag[e]
        have_series = False
        stop_sigma, stop_ev = math.inf, -1
        if any_flag:
            _series(z, n, iw, freqs, h, big_k, big_c, dri, ORDER, u, ser)
            have_series = True
            n_found = 0
            for e in range(n_ev):
                if not flag[e]:
                    continue
                _event_poly(ser, h, ev[e, 0], ev[e, 1], ev[e, 2], ev[e, 3], ev[e, 4], poly)
                if ev[e, 6] != 0.0:
                    band(poly, ORDER, s_end, ev[e, 5])
                sig = first_crossing(poly, ORDER, s_end, ev[e, 5], dtab, roots, nroots)
                if sig < 0.0:
                    continue
                if ev[e, 6] != 0.0:
                    if sig < stop_sigma:
                        stop_sigma, stop_ev = sig, e
                else:
                    found_sig[n_found], found_ev[n_found] = sig, e
                    n_found += 1
            for k in range(n_found):  # extrema before the terminal event
                sig, e = found_sig[k], found_ev[k]
                if sig > stop_sigma or (sig == stop_sigma and e > stop_ev):
                    continue
                xs, vs = horner(ser[0], ORDER, sig), horner(ser[1], ORDER, sig)
                ds = horner(ser[2], ORDER, sig) if dri else 0.0
                _note(best, t0 + h * (step + sig), xs, (fx * xs + fv * vs + f0) / m, ds)
        if stop_ev >= 0:
            y[0], y[1] = horner(ser[0], ORDER, stop_sigma), horner(ser[1], ORDER, stop_sigma)
            if dri:
                y[2], y[3] = horner(ser[2], ORDER, stop_sigma), horner(ser[3], ORDER, stop_sigma)
            t_hit = t0 + h * (step + stop_sigma)
            _note(best, t_hit, y[0], (fx * y[0] + fv * y[1] + f0) / m, y[2])
            return t_hit, stop_ev
        if step < n_steps - 1:
            for i in range(rows):
                acc = 0.0
                for col in range(n):
                    acc += phi[i, col] * z[col]
                az[i] = acc
            for i in range(rows):
                z[i] = az[i]
            z[iw] += h * z[iw + 1]
            for k in range(freqs.size):
                iy = iw + 2 + 2 * k
                sy, sq = z[iy], z[iy + 1]
                z[iy] = sy * cs[k, 0] + sq * cs[k, 1]
                z[iy + 1] = sq * cs[k, 0] - sy * cs[k, 1]
            t_step = t0 + h * (step + 1)
        else:
            if not have_series:
                _series(z, n, iw, freqs, h, big_k, big_c, dri, ORDER, u, ser)
            for i in range(rows):
                z[i] = horner(ser[i], ORDER, s_end)
            t_step = t1
        _note(best, t_step, z[0], (fx * z[0] + fv * z[1] + f0) / m, z[2] if dri else 0.0)
    y[0], y[1] = z[0], z[1]
    if dri:
        y[2], y[3] = z[2], z[3]
    return t1, -1


# --------------------------------------------------------------------------- one run


@njit(cache=True, inline="always", error_model="numpy")
def _add_event(ev, n, r0, r1, r2, q, d, direction, terminal, kind, index):
    ev[n, 0], ev[n, 1], ev[n, 2], ev[n, 3], ev[n, 4] = r0, r1, r2, q, d
    ev[n, 5], ev[n, 6], ev[n, 7], ev[n, 8] = direction, terminal, kind, index
    return n + 1


@njit(cache=True, error_model="numpy")
def _accel(ctx, force, t, x, v):
    """ẍ = a(t) + g_w − F/m in the mode of ``force`` (fx, fv, f0)."""
    pieces, comp, _, m, g_w, _, _, _, _ = ctx
    return _pulse_at(pieces, comp, t) + g_w - (force[0] * x + force[1] * v + force[2]) / m


@njit(cache=True, error_model="numpy")
def _settle(ctx, force, switches, new, flipped, x, v, t):
    """Make every other branch agree with the state (ties between kinks, round-off):
    a switching function within round-off of zero is read a hair later
    (simulate._Runner._settle)."""
    sw, active, n_sw, _ = switches
    hh = 1e-7 / ctx[5]
    acc = _accel(ctx, force, t, x, v)
    xn, vn = x + v * hh + 0.5 * acc * hh * hh, v + acc * hh
    have_later = False
    xl, vl = 0.0, 0.0
    for j in range(n_sw):
        if flipped[j] or not active[j]:
            continue
        r0, r1, r2 = sw[j, 0], sw[j, 1], sw[j, 2]
        zj = r0 * x + r1 * v + r2
        tol = _tolerance(r0, r1, r2, x, v)
        if abs(zj) <= tol:
            zj = r0 * xn + r1 * vn + r2
        if abs(zj) <= tol:
            if not have_later:
                acc2 = _accel(ctx, force, t + hh, x, v)
                xl, vl = x + v * hh + 0.5 * acc2 * hh * hh, v + acc2 * hh
                have_later = True
            zj = r0 * xl + r1 * vl + r2
        if abs(zj) > tol and (zj > 0.0) != new[j]:
            new[j] = zj > 0.0


@njit(cache=True, error_model="numpy")
def _rising(ctx, force, x, v, t):
    """Whether the distortion grows from the state (ẋ > 0, or ẍ > 0 at ẋ = 0)."""
    v_tol, pulse_peak, f_n = ctx[6], ctx[7], ctx[5]
    if abs(v) > v_tol:
        return v > 0.0
    acc = _accel(ctx, force, t, x, v)
    if abs(acc) > 1e-12 * pulse_peak:
        return acc > 0.0
    return _accel(ctx, force, t + 1e-6 / f_n, x, v) > 0.0


@njit(cache=True, error_model="numpy")
def _switch_events(switches, signs, x, v, ev):
    """A kink's departure from its branch, watched from a hair inside it; rows that are
    the same kink as another term's share one event."""
    sw, active, n_sw, _ = switches
    n = 0
    for i in range(n_sw):
        if not active[i] or (sw[i, 0] == 0.0 and sw[i, 1] == 0.0):
            continue
        seen = False
        for e in range(n):
            if ev[e, 7] == EV_SWITCH and _same_row(sw, i, int(ev[e, 8])):
                seen = True
        if seen:
            continue
        sign = 1.0 if signs[i] else -1.0
        bias = _tolerance(sw[i, 0], sw[i, 1], sw[i, 2], x, v) * sign
        n = _add_event(
            ev, n, sw[i, 0], sw[i, 1], sw[i, 2] + bias, 0.0, 0.0, -sign, 1.0, EV_SWITCH, i
        )
    return n


@njit(cache=True, error_model="numpy")
def _events(ctx, seat, force, switches, loading, u_m, signs, y, t, post, ev):
    """The mode's events (simulate._Runner._events and _motion_events)."""
    x, v = y[0], y[1]
    n = _switch_events(switches, signs, x, v, ev)
    hyst = seat[S_HYST] != 0.0
    free = not post
    ld = hyst and loading
    elastic = True
    for j in range(switches[3]):
        if signs[j]:
            elastic = False
    watch = 1e-12 * abs(v) + ctx[6]
    slack = seat[S_SLACK]
    if ld and not (free and elastic):
        n = _add_event(ev, n, 0.0, 1.0, watch, 0.0, 0.0, -1.0, 1.0, EV_UNLOAD, -1)
    if ld and math.isfinite(seat[S_XB]):
        n = _add_event(ev, n, 1.0, 0.0, -slack - seat[S_XB], 0.0, 0.0, 1.0, 1.0, EV_BREAK, -1)
    if not (ld and not (free and elastic)):
        if hyst and not loading:
            n = _add_event(ev, n, 1.0, 0.0, -slack - u_m, 0.0, 0.0, 1.0, 1.0, EV_RELOAD, -1)
        if free:
            n = _add_event(ev, n, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, EV_TURN, -1)
        else:
            sign = 1.0 if _rising(ctx, force, x, v, t) else -1.0
            n = _add_event(ev, n, 0.0, 1.0, watch * sign, 0.0, 0.0, -sign, 1.0, EV_TURN, -1)
    fx, fv, _ = force
    if fv != 0.0:  # dF/dt = fx·ẋ + fv·ẍ: the force's maxima
        n = _add_event(ev, n, 0.0, fx, 0.0, fv, 0.0, -1.0, 0.0, EV_FMAX, -1)
    if ctx[8]:  # the spine's largest compression: δ′ falling through zero
        n = _add_event(ev, n, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, EV_SPINE, -1)
    return n


@njit(cache=True, error_model="numpy")
def _flip(switches, signs, new_signs, flipped, idx):
    """The branches after kink ``idx`` fired (every row that is the same kink), or, with
    idx < 0, as they are."""
    sw, active, n_sw, _ = switches
    for j in range(n_sw):
        new_signs[j] = signs[j]
        flipped[j] = False
        if idx >= 0 and active[j] and _same_row(sw, j, idx):
            new_signs[j] = not signs[j]
            flipped[j] = True


@njit(cache=True, error_model="numpy")
def _report(seat, best, broke, status, t, modes, dri, out):
    u_top = max(best[2] - seat[S_SLACK], 0.0)
    out[O_PEAK], out[O_TPEAK] = best[0], best[1]
    out[O_STROKE], out[O_TSTROKE] = best[2], best[3]
    out[O_BROKE] = 1.0 if broke else 0.0
    out[O_BOTTOMED] = 1.0 if u_top > seat[S_XBOT] else 0.0
    out[O_POST] = _post_elastic(seat, u_top)
    out[O_DRI] = best[4] * SPINE_OMEGA * SPINE_OMEGA if dri else 0.0
    out[O_STATUS] = status
    out[O_TEND] = t
    out[O_MODES] = modes


@njit(cache=True, error_model="numpy")
def run_one(seat, m, g_w, v0, pieces, comp, freqs, t_init, delta_v, dri, work, out):
    """One exact run (simulate.simulate with its default end): figures into ``out``."""
    (signs, new_signs, flipped, sw, active, ev, act, best, y) = work[2]
    slack, k = seat[S_SLACK], seat[S_K]
    c = 2.0 * seat[S_ZETA] * math.sqrt(k * m)
    n_kinks = _n_kinks(seat)
    switches = (sw, active, n_kinks + (2 if c != 0.0 else 1), n_kinks)
    n_sw = switches[2]
    hyst = seat[S_HYST] != 0.0
    x0 = _equilibrium(seat, m * g_w) if g_w != 0.0 else 0.0
    out[:] = 0.0
    if math.isnan(x0):
        out[O_STATUS] = STATUS_STALLED
        return
    y[0], y[1], y[2], y[3] = x0, v0, 0.0, 0.0
    t = min(0.0, t_init)
    loading, u_m = True, max(x0 - slack, 0.0)
    f_m = _backbone(seat, u_m) if hyst else 0.0
    _initial_signs(seat, c, x0, v0, n_kinks, signs)
    f_n = math.sqrt(k / m) / (2.0 * math.pi)
    corners = _corners(pieces, t)
    p_end = 0.0
    for i in range(pieces.shape[0]):
        p_end = max(p_end, pieces[i, P_T1])
    pulse_peak = abs(delta_v) / max(p_end, 1e-6) + g_w + 1e-300
    v_tol = 1e-12 * max(abs(v0), delta_v, 1e-3)  # ẋ below this is zero (round-off at rest)
    ctx = (pieces, comp, freqs, m, g_w, f_n, v_tol, pulse_peak, dri)
    best[0], best[1], best[2], best[3], best[4] = -math.inf, 0.0, -math.inf, 0.0, -math.inf
    # leave a start on a kink into the branch the motion enters
    fx, fv, f0, ex, e0 = _affine(seat, c, loading, u_m, f_m, signs, n_kinks, sw, active)
    _flip(switches, signs, new_signs, flipped, -1)
    _settle(ctx, (fx, fv, f0), switches, new_signs, flipped, y[0], y[1], t)
    signs[:n_sw] = new_signs[:n_sw]
    period = 1.0 / f_n
    cap = p_end + max(1.0, 10.0 * period)
    t_start = t
    ci = 0
    seg_lo, seg_hi, n_act, mask = math.nan, math.nan, 0, 0
    peak_found, broke = False, False
    stalls, modes = 0, 0
    status = STATUS_OK
    while t < cap and not broke:
        post = t >= p_end - 1e-15 and not peak_found
        if post and g_w == 0.0 and not signs[n_kinks] and y[1] < 0.0:
            break  # weightless, out of contact, moving away: nothing more happens
        while ci < corners.size and corners[ci] <= t + 1e-15:
            ci += 1
        t_seg = min(corners[ci], cap) if ci < corners.size else cap
        lo = corners[ci - 1] if ci > 0 else t_start
        if lo != seg_lo or t_seg != seg_hi:
            seg_lo, seg_hi = lo, t_seg
            n_act, mask = _segment(pieces, comp, lo, t_seg, act)
        fx, fv, f0, ex, e0 = _affine(seat, c, loading, u_m, f_m, signs, n_kinks, sw, active)
        force = (fx, fv, f0)
        n_ev = _events(ctx, seat, force, switches, loading, u_m, signs, y, t, post, ev)
        t_before = t
        t, hit = _solve_mode(ctx, force, t, t_seg, y, (act, n_act, mask), ev, n_ev, best, work)
        modes += 1
        stalls = stalls + 1 if t <= t_before else 0
        if stalls > 50:
            status = STATUS_STALLED
            break
        if modes > MAX_MODES:
            status = STATUS_CHATTER
            break
        if hit < 0:
            continue
        kind = int(ev[hit, 7])
        if kind == EV_BREAK:
            broke = True
            break
        x, v = y[0], y[1]
        _flip(switches, signs, new_signs, flipped, int(ev[hit, 8]) if kind == EV_SWITCH else -1)
        peak = False
        if kind == EV_UNLOAD:
            loading, u_m, f_m = False, x - slack, ex * x + e0
            peak = post
        elif kind == EV_RELOAD:
            loading = True
        elif kind == EV_TURN:
            peak = post and _accel(ctx, force, t, x, v) < 0.0
        _settle(ctx, force, switches, new_signs, flipped, x, v, t)
        signs[:n_sw] = new_signs[:n_sw]
        if peak:  # the largest distortion after the pulse: half a period more
            peak_found = True
            cap = min(cap, t + 0.5 * period)
    _report(seat, best, broke, status, t, modes, dri, out)


# --------------------------------------------------------------------------- many runs


@njit(cache=True, error_model="numpy")
def workspace(n_terms_max, n_freq_max, n_comp_max):
    """The arrays one run uses, sized for the batch (no allocation inside the loop)."""
    n_sw = n_terms_max + 2
    n = 5 + 2 + 2 * n_freq_max
    n_ev = n_sw + 8
    cache = (
        np.zeros((MAX_CACHE, 3)),
        np.zeros(1, dtype=np.int64),
        np.zeros((MAX_CACHE, NT, 4, n)),
        np.zeros((MAX_CACHE, 4, n)),
        np.zeros((MAX_CACHE, 5, n)),
        np.zeros(MAX_CACHE),
        np.zeros((MAX_CACHE, max(n_freq_max, 1), 2)),
    )
    mode = (
        np.zeros(n),
        np.zeros(n),
        np.zeros((4, NT)),
        np.zeros(NT),
        np.zeros((NT, NT)),
        np.zeros(NT),
        np.zeros(NT),
        np.zeros(n_ev, dtype=np.bool_),
        np.zeros(n_ev),
        np.zeros(n_ev, dtype=np.int64),
        np.zeros((4, LOW + 2)),
        np.zeros(n),
    )
    run = (
        np.zeros(n_sw, dtype=np.bool_),
        np.zeros(n_sw, dtype=np.bool_),
        np.zeros(n_sw, dtype=np.bool_),
        np.zeros((n_sw, 3)),
        np.zeros(n_sw, dtype=np.bool_),
        np.zeros((n_ev, 9)),
        np.zeros(max(n_comp_max, 1), dtype=np.int64),
        np.zeros(5),
        np.zeros(4),
    )
    return cache, mode, run


@njit(cache=True, error_model="numpy")
def run_many(
    seats,
    masses,
    g_ws,
    v0s,
    seat_of,
    pieces_all,
    piece_ptr,
    comp_all,
    comp_ptr,
    freq_all,
    freq_ptr,
    t_inits,
    delta_vs,
    pulse_of,
    movable,
    shifts,
    dri,
    out,
):
    """Every run r: seat ``seat_of[r]`` with occupant mass ``masses[r]`` (weight g_ws[r],
    initial rate v0s[r]) on pulse ``pulse_of[r]``, whose movable pieces (``movable``, rows
    per pulse, −1 padded) start ``shifts[r]`` later; figures into ``out[r]``."""
    n_terms_max = 0
    for s in range(seats.shape[0]):
        n_terms_max = max(n_terms_max, int(seats[s, S_NTERMS]))
    n_freq_max, n_comp_max, n_piece_max = 0, 0, 0
    for p in range(piece_ptr.size - 1):
        n_freq_max = max(n_freq_max, freq_ptr[p + 1] - freq_ptr[p])
        n_comp_max = max(n_comp_max, comp_ptr[p + 1] - comp_ptr[p])
        n_piece_max = max(n_piece_max, piece_ptr[p + 1] - piece_ptr[p])
    work = workspace(n_terms_max, n_freq_max, n_comp_max)
    local = np.empty((n_piece_max, P_COLS))
    last_pulse = -1
    for r in range(masses.size):
        p = pulse_of[r]
        pieces = pieces_all[piece_ptr[p] : piece_ptr[p + 1]]
        if shifts.shape[1] > 0 and movable[p, 0] >= 0:
            n_p = piece_ptr[p + 1] - piece_ptr[p]
            local[:n_p] = pieces
            for j in range(shifts.shape[1]):
                i = movable[p, j]
                if i < 0:
                    continue
                dt = shifts[r, j]
                local[i, P_T0] += dt
                local[i, P_T1] += dt
                local[i, P_PHI] -= local[i, P_OM] * dt
            pieces = local[:n_p]
        if p != last_pulse:
            work[0][1][0] = 0  # the propagators depend on the pulse's frequencies
            last_pulse = p
        comp = comp_all[comp_ptr[p] : comp_ptr[p + 1]]
        freqs = freq_all[freq_ptr[p] : freq_ptr[p + 1]]
        run_one(
            seats[seat_of[r]],
            masses[r],
            g_ws[r],
            v0s[r],
            pieces,
            comp,
            freqs,
            t_inits[p],
            delta_vs[p],
            dri,
            work,
            out[r],
        )
