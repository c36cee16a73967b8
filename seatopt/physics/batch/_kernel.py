"""The compiled core of the batch simulator: one exact run, and a batch of them (numba).

The physics and the event logic are those of :mod:`seatopt.physics.simulate` (the
reference).  A run is a sequence of *modes* (:mod:`._law`: every kink's branch, the loading
state of a hysteretic seat, the contact), each propagated exactly to its first terminal
event (:mod:`._mode`) on the pulse's segments (:mod:`._pulse`); this module sets up each
mode's events, reads which branch the state enters after one fires, ends the run as
:func:`seatopt.physics.simulate.simulate` does by default, and runs a batch
(:func:`run_many`) in one workspace allocated once (:func:`workspace`).

The kernel's modules, from the bottom up: :mod:`._format` (the flat rows' columns),
:mod:`._roots` (polynomial roots, also the reference simulator's event search),
:mod:`._law`, :mod:`._pulse`, :mod:`._mode`, and this one.  numba compiles a jitted
function together with the jitted functions it calls, imported as module-level globals.

Caching: ``cache=True`` compiles once per machine.  numba keys each cached function on its
own source file only, while a compiled caller holds its callees and the constants it
reads, so the package empties the cache of all these modules when any of their sources
changes (:mod:`._cache`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..dri import OMEGA as SPINE_OMEGA
from ._format import (
    EV_BREAK,
    EV_FMAX,
    EV_RELOAD,
    EV_SPINE,
    EV_SWITCH,
    EV_TURN,
    EV_UNLOAD,
    O_BOTTOMED,
    O_BROKE,
    O_DRI,
    O_MODES,
    O_PEAK,
    O_POST,
    O_STATUS,
    O_STROKE,
    O_TEND,
    O_TPEAK,
    O_TSTROKE,
    P_COLS,
    P_OM,
    P_PHI,
    P_T0,
    P_T1,
    S_HYST,
    S_K,
    S_NTERMS,
    S_SLACK,
    S_XB,
    S_XBOT,
    S_ZETA,
    STATUS_CHATTER,
    STATUS_OK,
    STATUS_STALLED,
)
from ._law import (
    _affine,
    _backbone,
    _equilibrium,
    _initial_signs,
    _n_kinks,
    _post_elastic,
    _same_row,
    _tolerance,
)
from ._mode import LOW, MAX_CACHE, NT, _solve_mode
from ._pulse import _corners, _pulse_at, _segment
from ._roots import NOISE, crossings, first_crossing

__all__ = ["run_many", "run_one", "workspace", "crossings", "first_crossing", "NOISE"]

MAX_MODES = 200_000  # mode changes in one run before it is declared chattering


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
    (the reference simulator's ``_Transitions._settle``)."""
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
    """The mode's events (the reference simulator's ``_ModeEvents._events`` and
    ``_motion_events``)."""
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
