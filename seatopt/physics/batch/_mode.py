"""One mode of the motion, propagated exactly by Taylor rows, with its events (numba).

Inside a mode on a pulse segment the motion is the autonomous linear system ż = M z with

    z = (x, ẋ, [δ, δ′, F₀/m], w₀, w₁, y₁, q₁, …, y_F, q_F)

where w₀ + w₁·s is the linear part of the load a(t) + g_w − F₀/m over the step, (y_k, q_k)
the sine and cosine parts of the pulse at its k-th distinct frequency Ω_k, and (δ, δ′) the
spine model of the DRI (only where asked).  M depends on the mode only through
K = F_x/m and C = F_v/m, so the Taylor rows R_j = rows of (M h)^j/j! (j ≤ 15, ρh ≤ 1/2
with ρ a bound of M's rates: remainder below 1e-18) are built once per (K, C) and kept in a
small cache across the runs of a batch (:func:`_entry`).  A step advances z by Φ = Σ R_j;
inside a step every event function is a polynomial in σ = (t − t_i)/h whose coefficients
come from the same rows, searched by :mod:`._roots` only where a bound says it may vanish
(:func:`_may_vanish`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..dri import OMEGA as SPINE_OMEGA
from ..dri import ZETA as SPINE_ZETA
from ._format import EV_FMAX, EV_SPINE, EV_TURN, P_A, P_C0, P_C1, P_OM, P_PHI, P_SLOT
from ._roots import band, first_crossing, horner

ORDER = 15
NT = ORDER + 1
THETA = 0.5  # ρh: the Taylor remainder (ρh)^16/16! < 1e-18
H_MAX = 1.0  # s: the step of a mode with no rate at all (its motion is a cubic in time)
MAX_CACHE = 16
LOW = 3  # the search test takes the series up to σ² exactly and bounds the rest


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
