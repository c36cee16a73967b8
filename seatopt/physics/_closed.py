"""The closed-form propagator of the exact simulator: a mode as the linear system ż = M z.

On a pulse segment with a closed form (every preset pulse between its corners, an evenly
sampled record between samples) a mode is an autonomous linear system, stepped by its
exact transition matrix with the exponential's Taylor series as dense output
(:class:`_Linear`); the event functions are polynomials on each step, searched for roots
without sampling (:func:`_search`).  :func:`_closed_solve` and :func:`_sampled_solve` have
the semantics of the numerical propagator (:func:`seatopt.physics._dop853._dop853`) and
return the same :class:`~seatopt.physics._dop853._Solution`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._dop853 import _Solution
from ._modes import _Affine
from .pulses import Pulse, Record

# The closed-form propagator: Taylor order, largest ρ·h (ρ bounds the system's rates; 1/2
# rad is 1/12 of the fastest period present, finer than the quarter period that keeps a
# sign change of an event function from hiding inside a step), fewest steps per segment (a
# polynomial pulse and no oscillation: still sampled), steps propagated per chunk.
_ORDER = 15  # truncation (ρh)^16/16! < 1e-18 at ρh = 1/2
_THETA = 0.5
_MIN_STEPS = 8
_CHUNK = 32
_FIRST_CHUNK = 8  # most modes end within a few steps
_HANKEL = np.add.outer(np.arange(_ORDER + 1), np.arange(_ORDER + 1))
_INV_HANKEL = 1.0 / (_HANKEL + 1.0)  # ∫₀¹ σ^(n+m) dσ
_POWERS_1 = np.arange(1.0, 2 * _ORDER + 2)  # p + 1 for p = 0 … 2N
_HANKEL_FLAT = _HANKEL.ravel()
_DEGREES = np.arange(_ORDER + 1)
_INV_FACTORIAL = 1.0 / np.array([math.factorial(j) for j in range(_ORDER + 1)], dtype=float)


def _powers(a: np.ndarray, n: int) -> np.ndarray:
    """I, A, A², …, Aⁿ stacked, by doubling (about log₂ n batched products)."""
    out = np.empty((n + 1, *a.shape))
    out[0] = 0.0
    out[0].flat[:: a.shape[0] + 1] = 1.0  # the identity
    out[1:2] = a
    have = 1
    while have < n:
        take = min(have, n - have)
        out[have + 1 : have + 1 + take] = out[have] @ out[1 : 1 + take]
        have += take
    return out


class _Linear:
    """A mode on a pulse segment in closed form: the autonomous linear system ż = M z.

    z = (x, ẋ, 1, t, sin ψ₁, cos ψ₁, …), ψ_k = Ω_k·t + φ_k: the segment's pulse
    c0 + c1·t + Σ A_k sin ψ_k (:meth:`seatopt.pulses.Pulse.closed_form`) and the mode's
    affine force are linear in z, so z(t) = exp(M (t − t₀)) z₀ exactly, whatever the
    stiffness, damping, resonance or free flight.  Over a step h from z_j,
    z(t_j + σh) = Σₙ σⁿ Bₙ z_j with Bₙ = (Mh)ⁿ/n! (n ≤ 15): the exponential's Taylor series,
    whose remainder is below 1e-18 of the state for ρh ≤ 1/2, so every step carries an
    exact dense output.  The work W and the viscous dissipation D_v have quadratic
    integrands v·(q·z); their Taylor coefficients are products of the series of v and q·z,
    integrated term by term.
    """

    @classmethod
    def of_form(cls, aff: _Affine, m: float, g_w: float, form, span: float) -> _Linear:
        """The mode on a segment of span ``span`` where the pulse has the closed form
        ``form``: z = (x, ẋ, 1, t, sin ψ₁, cos ψ₁, …)."""
        c0, c1, sines = form
        n = 4 + 2 * len(sines)
        mat = np.zeros((n, n))
        fx, fv, f0 = aff.force
        mat[0, 1] = 1.0
        mat[1, :4] = (-fx / m, -fv / m, c0 + g_w - f0 / m, c1)
        mat[3, 2] = 1.0
        rate = math.sqrt(abs(fx) / m) + abs(fv) / m
        load = np.zeros(n)  # a + g_w
        load[2:4] = (c0 + g_w, c1)
        for k, (amp, omega, _) in enumerate(sines):
            i = 4 + 2 * k
            mat[1, i] = load[i] = amp
            mat[i, i + 1], mat[i + 1, i] = omega, -omega
            rate = max(rate, abs(omega))  # M is block triangular: its spectrum is the union
        h = span / _MIN_STEPS if rate == 0.0 else min(span / _MIN_STEPS, _THETA / rate)
        lin = cls(mat, load, aff, m, h)
        lin.sines = sines
        return lin

    @classmethod
    def of_samples(cls, aff: _Affine, m: float, g_w: float, spacing: float) -> _Linear:
        """The mode under a sampled record, linear between samples ``spacing`` apart:
        z = (x, ẋ, 1, a, ȧ), the record's value and slope (reset at every sample).  A
        sample interval is a whole number of steps."""
        fx, fv, f0 = aff.force
        mat = np.zeros((5, 5))
        mat[0, 1] = 1.0
        mat[1, :4] = (-fx / m, -fv / m, g_w - f0 / m, 1.0)
        mat[3, 4] = 1.0
        load = np.array([0.0, 0.0, g_w, 1.0, 0.0])
        rate = math.sqrt(abs(fx) / m) + abs(fv) / m
        substeps = max(1, math.ceil(rate * spacing / _THETA))
        lin = cls(mat, load, aff, m, spacing / substeps)
        lin.substeps = substeps
        return lin

    def __init__(self, mat: np.ndarray, load: np.ndarray, aff: _Affine, m: float, h: float):
        n = len(mat)
        fx, fv, f0 = aff.force
        self.sines: tuple[tuple[float, float, float], ...] = ()  # (A_k, Ω_k, φ_k)
        self.substeps = 1
        self.mat, self.n, self.h = mat, n, h
        taylor = _powers(mat * h, _ORDER)
        taylor *= _INV_FACTORIAL[:, None, None]
        # (n, (N+1)·n): z @ by_state gives the Taylor coefficients of z(σ), flattened
        self.by_state = taylor.transpose(2, 0, 1).reshape(n, -1)
        px, pv, p0 = aff.powered
        rows = np.zeros((4, n))  # x, ẋ, m(a + g_w), F − e·[contact] as rows on z
        rows[0, 0] = rows[1, 1] = 1.0
        rows[2] = m * load
        rows[3, :3] = (fx - px, fv - pv, f0 - p0)
        series = rows @ taylor  # (N+1, 4, n)
        # z @ series: Taylor coefficients of x, ẋ, m(a + g_w) and F − e·[contact]
        self.series = series.transpose(2, 1, 0).reshape(n, -1)
        # over a whole step, the gains of W and D_v are quadratic forms z·S·z: (2, n, n)
        lhs = series[:, 1, :].T @ _INV_HANKEL
        self.full = self.h * np.matmul(lhs, series[:, 2:, :].transpose(1, 0, 2))
        self.phi = taylor.sum(axis=0)
        self._powers = np.empty((0, n, n))

    def powers(self, size: int) -> np.ndarray:
        """I, Φ, Φ², …, Φ^size (on demand: most modes end within a few steps)."""
        if len(self._powers) <= size:
            self._powers = _powers(self.phi, max(size, 2 * (len(self._powers) - 1), 1))
        return self._powers[: size + 1]

    @property
    def substep_powers(self) -> np.ndarray:
        """I, Φ, …, Φ^(substeps − 1): from a sample to each step start in its interval."""
        return self.powers(self.substeps - 1)

    def interval_chain(self, xv0: np.ndarray, inputs: np.ndarray) -> np.ndarray:
        """(x, ẋ) at the samples: (x, ẋ)ᵢ₊₁ = A (x, ẋ)ᵢ + B wᵢ with A, B the blocks of the
        transition matrix over one interval and wᵢ = (1, aᵢ, ȧᵢ) the rows of ``inputs``;
        the sequential recurrence, in floats.  Returns (len(inputs) + 1, 2)."""
        phi = self.powers(self.substeps)[-1]
        (a00, a01), (a10, a11) = phi[:2, :2].tolist()
        forced = (inputs @ phi[:2, 2:].T).tolist()
        x, v = float(xv0[0]), float(xv0[1])
        out = [(x, v)]
        for u0, u1 in forced:
            x, v = a00 * x + a01 * v + u0, a10 * x + a11 * v + u1
            out.append((x, v))
        return np.array(out)

    def start(self, t0: float, y0) -> np.ndarray:
        z = np.empty(self.mat.shape[0])
        z[:4] = (y0[0], y0[1], 1.0, t0)
        for k, (_, omega, phase) in enumerate(self.sines):
            psi = omega * t0 + phase
            z[4 + 2 * k], z[5 + 2 * k] = math.sin(psi), math.cos(psi)
        return z

    def at(self, z: np.ndarray, sigma: float) -> np.ndarray:
        """The state at a fraction ``sigma`` of a step from state ``z``."""
        coef = (z @ self.by_state).reshape(_ORDER + 1, self.n)
        return (sigma**_DEGREES) @ coef

    def points(self, z: np.ndarray, sigma: np.ndarray) -> np.ndarray:
        """x, ẋ and the gains of W and D_v at fractions ``sigma`` (K,) of steps from states
        ``z`` (K, n): (4, K)."""
        coef = (z @ self.series).reshape(len(z), 4, _ORDER + 1)
        out = np.empty((4, len(z)))
        out[:2] = (coef[:, :2] @ (sigma[:, None] ** _DEGREES)[:, :, None])[:, :, 0].T
        # the integrands' coefficients: products of the series of ẋ and of the loads
        prod = (coef[:, 1:2, :, None] * coef[:, 2:, None, :]).reshape(len(z), 2, -1)
        weights = (sigma[:, None] ** _POWERS_1 / _POWERS_1)[:, _HANKEL_FLAT]  # ∫₀^σ s^(n+m)
        out[2:] = self.h * (prod @ weights[:, :, None])[:, :, 0].T
        return out


class _ClosedDense:
    """Dense output of a closed-form piece: the Taylor series of the step holding t."""

    def __init__(self, lin: _Linear, t: np.ndarray, z: np.ndarray, w: np.ndarray, d: np.ndarray):
        self.lin, self.t, self.z, self.w, self.d = lin, t, z, w, d

    def __call__(self, t):
        scalar = np.ndim(t) == 0
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        k = np.clip(np.searchsorted(self.t, tt, side="right") - 1, 0, self.t.size - 2)
        sigma = (tt - self.t[k]) / self.lin.h
        y = self.lin.points(self.z[k], sigma)
        y[2] += self.w[k]
        y[3] += self.d[k]
        return y[:, 0] if scalar else y


_NO_TIMES = np.empty(0)
_NO_STATES = np.empty((0, 4))


def _event_rows(lin: _Linear, events) -> tuple[np.ndarray, np.ndarray]:
    """The events as rows on the state z (every one is linear in z), and their directions."""
    evs = np.zeros((len(events), lin.n))
    evs[:, :3] = [ev.row for ev in events]
    evs += np.outer([ev.acc for ev in events], lin.mat[1])
    return evs, np.array([float(ev.direction) for ev in events])


def _search(lin: _Linear, starts, evs, direction, events, s_last: float):
    """The event roots in steps from the states ``starts`` (the last one of fraction
    ``s_last``), in time order, up to the first terminal one: [(step, σ, event)], and
    whether one stopped the run.

    Every step's event functions are polynomials (their Taylor series): a step can hold a
    root only where |g(0)| ≤ Σₙ₌₁ |cₙ|, the bound of the change over the step, and only
    those steps are searched, each by :func:`seatopt.physics.batch._roots.crossings`
    (monotone pieces between the roots of the derivatives, no sampling), so a double
    crossing inside a step is not missed.
    """
    series = (starts @ lin.by_state).reshape(len(starts), _ORDER + 1, lin.n)
    coef = series @ evs.T  # (steps, N+1, events): the events' Taylor coefficients
    spread = np.abs(coef[:, 1:]).sum(axis=1)
    rows, cols = np.nonzero(np.abs(coef[:, 0]) <= spread)  # steps that may hold a root
    if not rows.size:
        return [], False
    s_end = np.where(rows == len(starts) - 1, s_last, 1.0)
    from .batch._kernel import crossings  # numba: imported on the first run, not with seatopt

    terminal = np.array([events[i].terminal for i in cols.tolist()], dtype=bool)
    sig = crossings(np.ascontiguousarray(coef[rows, :, cols]), direction[cols], s_end, terminal)
    found = sorted(
        (r, s_r, i)
        for r, s_r, i in zip(rows.tolist(), sig.tolist(), cols.tolist(), strict=True)
        if s_r == s_r  # not NaN
    )  # in time order
    for k, (_, _, i) in enumerate(found):
        if events[i].terminal:
            return found[: k + 1], True
    return found, False


def _closed_solve(lin: _Linear, t0: float, t1: float, y0, events, z=None) -> _Solution:
    """The closed-form counterpart of :func:`_dop853`: the same events, with the same
    semantics (a crossing in the event's direction; roots in time order; the first
    terminal root ends the run; see :func:`_search`), on the steps of :class:`_Linear`,
    from the state ``z`` (default: from t0 and y0)."""
    h = lin.h
    z = lin.start(t0, y0) if z is None else z
    evs, direction = _event_rows(lin, events)
    n_full = max(1, math.ceil((t1 - t0) / h - 1e-9)) - 1
    end = (t1 - t0) / h - n_full  # σ of the last step
    grid, hits, done = [], [], 0
    while True:
        size = min(_CHUNK if done else _FIRST_CHUNK, n_full - done)
        chunk = lin.powers(size) @ z  # z, Φz, …, Φ^size z: the starts of the steps
        last = done + size == n_full  # then the chunk's last step is the one to t1
        starts = chunk if last else chunk[:size]
        found, stop = _search(lin, starts, evs, direction, events, end if last else 1.0)
        hits += [(done + r, s_r, i) for r, s_r, i in found]
        if stop:
            grid.append(starts[: found[-1][0] + 1])
            break
        grid.append(starts)
        if last:
            hits.append((n_full, end, -1))  # the end of the run, at t1
            break
        z, done = chunk[size], done + size
    return _closed_solution(lin, t0, t1, np.concatenate(grid), hits, y0, len(events), stop)


# Sample intervals propagated at once by the sampled-record path (one piece each).
_RECORD_CHUNK = 256


def _sampled_solve(lin: _Linear, rec, t0: float, t1: float, y0, events) -> _Solution:
    """A mode under a sampled record (times ``rec.t`` evenly ``rec.dt`` apart, values
    ``rec.a``, slopes ``rec.slope``), from t0 to at most t1: the rest of a sample interval
    if t0 is inside one; else up to _RECORD_CHUNK whole intervals at once, by the
    recurrence (x, ẋ)ᵢ₊₁ = A (x, ẋ)ᵢ + B (1, aᵢ, ȧᵢ) of the interval's transition matrix
    (see :meth:`_Linear.interval_chain`); a run shorter than t1 ends with status 0 and
    the caller resumes it."""
    i = min(max(int(math.floor((t0 - rec.t[0]) / rec.dt + 1e-9)), 0), len(rec.t) - 2)
    t_i = rec.t[0] + i * rec.dt
    t_next = t_i + rec.dt
    if t0 > t_i + 1e-9 * rec.dt or t1 < t_next - 1e-9 * rec.dt:  # part of one interval
        t_end = min(t1, t_next)
        z = np.array([y0[0], y0[1], 1.0, rec.a[i] + rec.slope[i] * (t0 - t_i), rec.slope[i]])
        return _closed_solve(lin, t0, t_end, y0, events, z=z)
    count = min(_RECORD_CHUNK, int(math.floor((t1 - t_i) / rec.dt + 1e-9)), len(rec.t) - 1 - i)
    inputs = np.column_stack([np.ones(count), rec.a[i : i + count], rec.slope[i : i + count]])
    xv = lin.interval_chain(np.asarray(y0[:2], dtype=float), inputs)[:-1]
    heads = np.column_stack([xv, inputs])  # the state at each interval's start
    starts = np.einsum("sij,lj->lsi", lin.substep_powers, heads).reshape(-1, lin.n)
    evs, direction = _event_rows(lin, events)
    found, stop = _search(lin, starts, evs, direction, events, 1.0)
    if stop:
        grid, hits = starts[: found[-1][0] + 1], found
    else:  # the end of the last step, the next sample
        grid, hits = starts, found + [(len(starts) - 1, 1.0, -1)]
    t_end = t_i + count * rec.dt
    return _closed_solution(lin, t_i, t_end, grid, hits, y0, len(events), stop)


def _closed_solution(lin: _Linear, t0, t1, grid, hits, y0, n_events, stop) -> _Solution:
    """Assemble :func:`_closed_solve`'s run: the states at the whole steps ``grid`` (from
    t0 on), and the points ``hits`` (step, σ, event; the last one ends the run)."""
    k = len(grid)
    y = np.empty((4, k + 1))
    y[:2, :k] = grid[:, :2].T
    y[2:, 0] = y0[2:4]
    gains = np.einsum("ki,rij,kj->rk", grid[:-1], lin.full, grid[:-1])
    np.cumsum(gains, axis=1, out=y[2:, 1:k])
    y[2:, 1:k] += y[2:, :1]
    step, sigma, which = (list(c) for c in zip(*hits, strict=True))
    y_hit = lin.points(grid[step], np.array(sigma))
    y_hit[2:] += y[2:, step]
    y[:, k] = y_hit[:, -1]
    t_hit = [t0 + lin.h * (j + s) for j, s in zip(step, sigma, strict=True)]
    t = t0 + lin.h * np.arange(k + 1.0)
    t[k] = t_hit[-1] if stop else t1
    t_ev, y_ev = [_NO_TIMES] * n_events, [_NO_STATES] * n_events
    for i in set(which) - {-1}:
        idx = [j for j, w in enumerate(which) if w == i]
        t_ev[i], y_ev[i] = np.array([t_hit[j] for j in idx]), y_hit[:, idx].T
    dense = _ClosedDense(lin, t, grid, y[2, :k], y[3, :k])
    return _Solution(t, y, t_ev, y_ev, 1 if stop else 0, dense)


@dataclass(frozen=True)
class _Samples:
    """An evenly sampled record on a segment: sample times t (s), spacing dt, values a and
    the slopes of the interpolant (m/s², m/s³)."""

    t: np.ndarray
    dt: float
    a: np.ndarray
    slope: np.ndarray


def _even_record(pulse: Pulse, seg: tuple[float, float]) -> _Samples | None:
    """The record acting alone on the segment, if its samples are evenly spaced (to 1e-9)."""
    part = pulse.on(*seg)
    if not isinstance(part, Record) or part.time.size < 3:
        return None
    t = part.time + part.start
    steps = np.diff(t)
    dt = float(t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(steps - dt)) > 1e-9 * dt:
        return None
    return _Samples(t, dt, part.values, np.diff(part.values) / dt)
