"""The exact simulator: event-driven integration of the seat–occupant equation of motion.

    ẍ = a(t) + g_w − F(x, ẋ, history)/m,      occupant deceleration = F/m

(g_w = g with the occupant's weight on, vertical axis; 0 otherwise).  The force law is
piecewise linear, so the right-hand side is smooth inside a *mode*: a fixed branch of every
kink of the law (:class:`seatopt.physics.backend.Frozen`), a fixed loading/unloading state of a
hysteretic seat, and a time segment between the pulse's corners.  Inside a mode the
equation is linear with constant coefficients, and every switching function is linear in
the state: yield, knee and bottoming kinks, contact and separation, loading → unloading
(ẋ = 0) and reloading (x = x_max), break; the pulse corners bound the segments.  At an
event the simulator restarts in the new mode, so no kink is smeared.  Extra non-terminal
events catch every local maximum of the force and of the distortion, so ``peak_g`` and
``max_stroke`` are exact, not sampled.

A mode is propagated in one of two ways (``simulate(method=...)``):

- in closed form (default), wherever the pulse has one on the segment: every preset pulse
  is c0 + c1·t + Σ A sin(Ωt + φ) between corners (:meth:`seatopt.pulses.Pulse.closed_form`)
  and an evenly sampled record is linear between samples.  The mode, with the pulse's
  terms as extra states, is an autonomous linear system ż = M z; it is stepped by the
  exact transition matrix exp(Mh), with the exponential's Taylor series as each step's
  dense output (exact to round-off).  The event functions are polynomials on each step:
  steps where a root is possible (by a bound on the polynomial's change) are searched for
  it without sampling (:func:`seatopt.physics.batch._kernel.first_crossing`), so a root is found
  even where the function does not change sign over the step (a turning point and back, a
  touch-and-go across a kink), which lets turning points pass without ending the mode.
  The work and viscous dissipation are integrated term by term on the same series.
- numerically: ``solve_ivp``'s DOP853, stepped directly, at ``rtol`` (where no closed form
  exists, as on an unevenly sampled long record, and on request: the independent check of
  the closed form in the tests), stopping at every turning point.

Energies are tracked in the floor frame: the work of the inertial (and weight) load
W = ∫ m(a + g_w) ẋ dt is a quadrature state, and W + U₀ = ½mẋ² + U + D_p + D_v, with U
the stored elastic energy and D_p the plastic dissipation (closed forms of the state, see
:mod:`seatopt.seats`) and D_v the viscous dissipation (a quadrature state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import DOP853, OdeSolution
from scipy.optimize import brentq

from .backend import SCALAR, Frozen
from .plausible import MAX_DELTA_V, check_mass, check_pulse
from .pulses import Pulse, Record
from .seats import ForceLaw
from .units import G0, parse

__all__ = ["simulate", "Trajectory", "Event"]

_RTOL = 1e-10
_METHODS = ("auto", "dop853")


@dataclass(frozen=True)
class Event:
    """A discrete change during a simulation: ``kind`` at time ``t`` (s), distortion ``x`` (m)."""

    t: float
    kind: str
    x: float


@dataclass
class Trajectory:
    """The result of :func:`simulate`; arrays on a common, increasing time grid (SI).

    Attributes
    ----------
    t : s.  floor : floor deceleration a(t), m/s².  occupant : occupant deceleration F/m,
    m/s² (what an accelerometer on the occupant reads; on the vertical axis it includes the
    1 g of weight).  x, v : distortion (m) and its rate (m/s).  force : seat force, N.
    work : W, J.  kinetic, stored, plastic, viscous : energies, J.  x_max : the largest
    distortion so far, m.  events : list of :class:`Event`.
    """

    t: np.ndarray
    floor: np.ndarray
    occupant: np.ndarray
    x: np.ndarray
    v: np.ndarray
    force: np.ndarray
    work: np.ndarray
    kinetic: np.ndarray
    stored: np.ndarray
    plastic: np.ndarray
    viscous: np.ndarray
    x_max: np.ndarray
    events: list[Event]
    peak: float
    peak_time: float
    max_stroke: float
    broke: bool
    bottomed: bool
    post_elastic_energy: float
    initial_stored: float
    mass: float
    g: float
    seat: ForceLaw = field(repr=False)
    pulse: Pulse = field(repr=False)

    @property
    def peak_g(self) -> float:
        """Peak occupant deceleration in g (g = ``self.g``)."""
        return self.peak / self.g

    @property
    def dissipated(self) -> np.ndarray:
        """Plastic plus viscous dissipation, J."""
        return self.plastic + self.viscous

    def energy_residual(self) -> float:
        """max |W + U₀ − (KE + U + D)| relative to the largest energy in the run."""
        lhs = self.work + self.initial_stored
        rhs = self.kinetic + self.stored + self.plastic + self.viscous
        scale = max(np.max(np.abs(lhs)), np.max(np.abs(rhs)), 1e-30)
        return float(np.max(np.abs(lhs - rhs)) / scale)

    def to_csv(self) -> str:
        """The time history as CSV, a row per output time, units in the header (SI, and
        decelerations in g of ``self.g`` as well)."""
        columns = {
            "time (s)": self.t,
            "floor deceleration (g)": self.floor / self.g,
            "occupant deceleration (g)": self.occupant / self.g,
            "distortion (m)": self.x,
            "distortion rate (m/s)": self.v,
            "seat force (N)": self.force,
            "work of the floor (J)": self.work + self.initial_stored,
            "kinetic energy (J)": self.kinetic,
            "stored energy (J)": self.stored,
            "plastic work (J)": self.plastic,
            "viscous work (J)": self.viscous,
        }
        rows = np.column_stack(list(columns.values()))
        lines = [",".join(columns)]
        lines += [",".join(f"{v:.10g}" for v in row) for row in rows]
        return "\n".join(lines) + "\n"

    def summary(self) -> dict:
        """Headline figures, SI and g."""
        return {
            "peak_g": self.peak_g,
            "peak_time_s": self.peak_time,
            "max_stroke_m": self.max_stroke,
            "post_elastic_energy_J": self.post_elastic_energy,
            "dissipated_J": float(self.dissipated[-1]),
            "broke": self.broke,
            "bottomed": self.bottomed,
            "floor_peak_g": self.pulse.peak / self.g,
            "delta_v_m_s": self.pulse.delta_v,
        }


@dataclass
class _Mode:
    """A discrete state: the loading state of a hysteretic seat and every kink's branch."""

    loading: bool  # hysteretic: on the backbone (u_m follows u)
    u_m: float  # hysteretic: largest structural distortion so far
    f_m: float  # hysteretic: backbone force at u_m (start of the unloading line)
    signs: list[bool]

    def copy(self) -> _Mode:
        return _Mode(self.loading, self.u_m, self.f_m, list(self.signs))


@dataclass
class _Affine:
    """Inside a mode every quantity is affine in (x, ẋ): rows (coef_x, coef_v, const)."""

    force: np.ndarray  # holding force F
    spring: np.ndarray  # spring force e (negative: no contact)
    powered: np.ndarray  # e·[contact]: the part of F that loads the structure
    switches: np.ndarray  # (n, 3): switching function of every kink
    active: np.ndarray  # (n,) bool: kinks evaluated in this mode

    @staticmethod
    def at(row: np.ndarray, x, v):
        return row[0] * x + row[1] * v + row[2]


class _Model:
    """The seat law seen by the simulator: frozen-branch evaluation and its affine form."""

    def __init__(self, seat: ForceLaw, mass: float, g_w: float, pulse: Pulse):
        self.seat, self.m, self.g_w, self.pulse = seat, mass, g_w, pulse
        self.c = seat.damping(mass)
        self.k = float(seat.stiffness)
        self.n_backbone = len(seat.kink_labels())
        self.labels = seat.kink_labels() + seat.contact_labels(mass)
        self.contact = self.n_backbone  # index of the "contact" kink
        self._affine: dict = {}

    def _frozen(self, x: float, v: float, mode: _Mode):
        fr = Frozen(mode.signs)
        u = x - self.seat.slack
        if self.seat.hysteretic and not mode.loading:
            e = mode.f_m + self.k * (u - mode.u_m)
            fr.switches = [0.0] * self.n_backbone  # the unloading line has no backbone kink
        else:
            e = float(self.seat.backbone(u, fr))
        f = float(self.seat.contact_force(e, v, self.c, fr))
        return f, e, fr.switches

    def affine(self, mode: _Mode) -> _Affine:
        """The mode's affine rows (cached: turning points re-enter the same mode)."""
        frozen_line = self.seat.hysteretic and not mode.loading
        key = (tuple(mode.signs), mode.u_m, mode.f_m) if frozen_line else tuple(mode.signs)
        aff = self._affine.get(key)
        if aff is None:
            aff = self._affine[key] = self._new_affine(mode)
        return aff

    def _new_affine(self, mode: _Mode) -> _Affine:
        pts = [self._frozen(x, v, mode) for x, v in ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))]
        f, e, z = (np.array([p[j] for p in pts], dtype=float) for j in range(3))

        def rows(vals):  # vals[0] at (0,0), vals[1] at (1,0), vals[2] at (0,1)
            return np.stack([vals[1] - vals[0], vals[2] - vals[0], vals[0]], axis=-1)

        spring = rows(e)
        contact = mode.signs[self.contact]
        active = np.ones(len(self.labels), dtype=bool)
        if self.seat.hysteretic and not mode.loading:
            active[: self.n_backbone] = False
        return _Affine(rows(f), spring, spring * float(contact), rows(z).reshape(-1, 3), active)

    def initial_signs(self, x: float, v: float, mode: _Mode) -> list[bool]:
        """The branch of every kink at the initial state (taken from the values)."""
        fr = Frozen()
        u = x - self.seat.slack
        e = float(self.seat.backbone(u, fr))
        self.seat.contact_force(e, v, self.c, fr)
        return fr.signs


@dataclass
class _Solution:
    """What :func:`scipy.integrate.solve_ivp` returns, as far as the simulator uses it."""

    t: np.ndarray
    y: np.ndarray
    t_events: list
    y_events: list
    status: int
    sol: OdeSolution | None
    message: str = ""


def _dop853(fun, t0, t1, y0, rtol, atol, max_step, events, dense) -> _Solution:
    """solve_ivp's DOP853 with events, stepped here directly.

    The same integrator, the same event semantics (a sign change at a step's end in the
    event's direction, located by Brent's method on that step's dense output, the first
    terminal one ending the run), without solve_ivp's per-call overhead, which dominates
    the simulator's many short mode integrations.
    """
    solver = DOP853(fun, t0, y0, t1, rtol=rtol, atol=atol, max_step=max_step)
    ts, ys, interps = [t0], [np.array(y0, dtype=float)], []
    t_ev: list[list] = [[] for _ in events]
    y_ev: list[list] = [[] for _ in events]
    g_old = [ev(t0, y0) for ev in events]
    status = 0
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            return _Solution(
                np.array(ts),
                np.array(ys).T,
                [np.array(e) for e in t_ev],
                [np.array(e) for e in y_ev],
                -1,
                None,
                str(message),
            )
        t_new, y_new = solver.t, solver.y
        step_sol = solver.dense_output() if dense else None
        g_new = [ev(t_new, y_new) for ev in events]
        hit = _step_events(events, g_old, g_new, solver, step_sol, ts[-1], t_new, t_ev, y_ev)
        if hit is not None:
            t_new, y_new = hit
            status = 1
        ts.append(t_new)
        ys.append(np.array(y_new, dtype=float))
        if dense:
            interps.append(step_sol)
        if status == 1:
            break
        g_old = g_new
    sol = OdeSolution(np.array(ts), interps) if dense and interps else None
    return _Solution(
        np.array(ts),
        np.array(ys).T,
        [np.array(e) for e in t_ev],
        [np.array(e) for e in y_ev],
        status,
        sol,
    )


def _step_events(events, g_old, g_new, solver, step_sol, t_old, t_new, t_ev, y_ev):
    """Roots of the events that changed sign in the last step; the first terminal stops."""
    active = []
    for i, ev in enumerate(events):
        lo, hi = g_old[i], g_new[i]
        d = ev.direction
        if (lo <= 0.0 <= hi and d >= 0) or (lo >= 0.0 >= hi and d <= 0):
            active.append(i)
    if not active:
        return None
    if step_sol is None:
        step_sol = solver.dense_output()
    roots = []
    for i in active:
        ev = events[i]
        t_r = brentq(
            lambda t, ev=ev: ev(t, step_sol(t)),
            t_old,
            t_new,
            xtol=4 * np.finfo(float).eps,
            rtol=4 * np.finfo(float).eps,
        )
        roots.append((t_r, i))
    roots.sort()
    for t_r, i in roots:
        y_r = step_sol(t_r)
        t_ev[i].append(t_r)
        y_ev[i].append(y_r)
        if events[i].terminal:
            return t_r, y_r
    return None


class _Ev:
    """An event function g = r·(x, ẋ, 1) + q·ẍ, with solve_ivp's ``terminal`` and
    ``direction``.  q ≠ 0 only for a force maximum (dF/dt = 0), where ``accel`` gives ẍ.

    The numerical integrator calls it; the closed-form propagator reads its coefficients
    (every event is linear in the propagator's state).
    """

    __slots__ = ("row", "terminal", "direction", "acc", "accel")

    def __init__(self, row, terminal: bool, direction: int, acc: float = 0.0, accel=None):
        self.row, self.terminal, self.direction = row, terminal, direction
        self.acc, self.accel = acc, accel

    def __call__(self, t: float, y) -> float:
        g = self.row[0] * y[0] + self.row[1] * y[1] + self.row[2]
        if self.acc:
            g += self.acc * self.accel(t, y[0], y[1])
        return g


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
        self.sines, self.substeps = (), 1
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
    those steps are searched, each by :func:`seatopt.physics.batch._kernel.crossings`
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


def _merge_close(times: list[float]) -> list[float]:
    """Pulse corners closer than 1e-9 s are one corner: a sliver segment between them would
    be shorter than the integrator can step (a secondary pulse placed a hair after the base
    pulse's start, say); the kink is then taken at the later time."""
    out: list[float] = []
    for t in times:
        if out and t - out[-1] < 1e-9:
            out[-1] = t
        else:
            out.append(t)
    return out


def _same_row(a: np.ndarray, b: np.ndarray) -> bool:
    """Two switching functions that are the same kink (equal to round-off)."""
    return all(abs(p - q) <= 1e-12 * max(abs(p), abs(q)) for p, q in zip(a, b, strict=True))


def _tolerance(row: np.ndarray, state: np.ndarray) -> float:
    """Round-off scale of a switching function at a state."""
    return 1e-12 * (abs(row[0] * state[0]) + abs(row[1] * state[1]) + abs(row[2]) + 1e-300)


def _initial_state(seat: ForceLaw, mass: float, g_w: float) -> float:
    """Static equilibrium distortion x₀ under the weight (0 without weight)."""
    if g_w == 0.0:
        return 0.0
    target = mass * g_w
    x_hi = seat.slack + 1e-3
    while float(seat.backbone(x_hi - seat.slack)) < target:
        x_hi = seat.slack + 2.0 * (x_hi - seat.slack)
        if x_hi > 1e3:
            raise ValueError("simulate: the seat cannot carry the occupant's weight")
    return brentq(
        lambda x: float(seat.backbone(x - seat.slack)) - target,
        seat.slack,
        x_hi,
        xtol=1e-15,
        rtol=1e-15,
    )


def simulate(
    seat: ForceLaw,
    pulse: Pulse,
    mass: float | str = 90.718474,
    weight: bool = False,
    v0: float | str = 0.0,
    t_end: float | str | None = None,
    g: float = G0,
    dt_out: float | None = None,
    rtol: float = _RTOL,
    method: str = "auto",
) -> Trajectory:
    """Simulate the seat and occupant through a floor deceleration pulse, exactly.

    Parameters
    ----------
    seat : ForceLaw
        The seat (:mod:`seatopt.seats`).
    pulse : Pulse
        Floor deceleration a(t) (:mod:`seatopt.pulses`); a :class:`~seatopt.pulses.Sequence`
        runs a first and a second deceleration in one simulation.
    mass : float or str
        Occupant mass (default 200 lb, the report's passenger).
    weight : bool
        Add the occupant's weight (1 g preload; vertical axis).  The run starts from static
        equilibrium on the seat.
    v0 : float or str
        Initial distortion rate (m/s), e.g. a velocity step ΔV.
    t_end : float or str, optional
        End time.  Default: after the pulse ends, run to the next maximum of the distortion
        (after which the force can only fall), plus half a natural period; or stop when the
        occupant has left a weightless seat for good.
    g : float
        Value of g (m/s²) for the weight and for ``peak_g``.
    dt_out : float, optional
        Spacing of a uniform output grid (s) added to the output, for smooth plots.  By
        default the trajectory holds the integrator's steps, every event and every extremum
        of force and distortion (exact points; peaks never depend on the grid).
    rtol : float
        Relative tolerance of the numerical integrator (absolute tolerances are scaled to
        the run).
    method : {"auto", "dop853"}
        ``"auto"``: every mode on a pulse segment with a closed form (every preset pulse, a
        record, evenly sampled or short) is propagated in closed form (the matrix
        exponential of the mode's linear system, exact to round-off); DOP853 integrates
        the rest (an unevenly sampled long record, a long record summed with other
        pulses).  ``"dop853"``: DOP853 everywhere, at ``rtol`` (the independent check).

    Returns
    -------
    Trajectory
    """
    m = parse(mass, "mass", "mass")
    if not m > 0 or not math.isfinite(m):
        raise ValueError(f"simulate: mass must be positive and finite, got {mass!r}")
    check_mass(m, "simulate: mass")
    check_pulse(pulse, "simulate", crash=False)
    speed = parse(v0, "velocity", "v0")
    if not math.isfinite(speed) or abs(speed) > MAX_DELTA_V:
        raise ValueError(f"simulate: v0 must be finite, at most {MAX_DELTA_V:g} m/s, got {v0!r}")
    if method not in _METHODS:
        raise ValueError(f"simulate: method must be one of {_METHODS}, got {method!r}")
    model = _Model(seat, m, g if weight else 0.0, pulse)
    runner = _Runner(model, speed, rtol, closed=method == "auto")
    runner.dense = dt_out is not None
    runner.run(None if t_end is None else parse(t_end, "time", "t_end"))
    return runner.trajectory(g, dt_out)


@dataclass
class _Piece:
    t: np.ndarray
    y: np.ndarray
    mode: _Mode
    aff: _Affine
    dense: object
    extra_t: list = field(default_factory=list)
    extra_y: list = field(default_factory=list)


class _Runner:
    """Mode-by-mode integration with events; collects the pieces of the trajectory."""

    def __init__(self, model: _Model, v0: float, rtol: float, closed: bool = True):
        self.model = model
        self.closed = closed
        self.form = None  # the pulse's closed form on the current segment
        self.record = None  # or the evenly sampled record acting on it
        self.segment = (0.0, 0.0)
        self._linear: dict = {}  # (affine rows, segment) -> _Linear
        seat = model.seat
        self.rtol = rtol
        x0 = _initial_state(seat, model.m, model.g_w)
        u0 = x0 - seat.slack
        self.U0 = float(seat.stored_energy(u0)) if u0 > 0 else 0.0
        self.state = np.array([x0, v0, 0.0, 0.0])
        self.t = min(0.0, model.pulse.start)
        u_m = max(u0, 0.0)
        f_m = float(seat.backbone(u_m)) if seat.hysteretic else 0.0
        self.mode = _Mode(loading=True, u_m=u_m, f_m=f_m, signs=[])
        self.mode.signs = model.initial_signs(x0, v0, self.mode)
        self.f_n = math.sqrt(model.k / model.m) / (2 * math.pi)
        scale_v = max(abs(v0), model.pulse.delta_v, 1e-3)
        scale_x = scale_v / (2 * math.pi * self.f_n)
        scale_e = 0.5 * model.m * scale_v**2
        self.atol = np.array([scale_x, scale_v, scale_e, scale_e]) * rtol
        # ẋ below this is zero (round-off at rest): where turning points are watched from
        self.v_tol = 1e-12 * scale_v
        self.pieces: list[_Piece] = []
        self.events: list[Event] = []
        self.broke = False
        self.peak_found = False
        self.dense = False
        # A magnitude scale only (the exact peak of a composite costs an optimisation).
        pulse = model.pulse
        self.pulse_peak = abs(pulse.delta_v) / max(pulse.duration, 1e-6) + model.g_w + 1e-300

    def _accel(self, t: float, x: float, v: float, aff: _Affine) -> float:
        model = self.model
        return model.pulse.evaluate(t, SCALAR) + model.g_w - _Affine.at(aff.force, x, v) / model.m

    def _rhs(self, aff: _Affine, t0: float, t1: float):
        m, g_w = self.model.m, self.model.g_w
        (fx, fv, f0), (px, pv, p0) = aff.force, aff.powered
        pulse = self.model.pulse.on(t0, t1)  # only the parts acting in this segment
        if pulse is None:

            def rhs(t, y):
                x, v = y[0], y[1]
                f = fx * x + fv * v + f0
                return [v, g_w - f / m, m * g_w * v, (f - (px * x + pv * v + p0)) * v]

            return rhs

        def rhs(t, y):
            x, v = y[0], y[1]
            f = fx * x + fv * v + f0
            a = pulse.evaluate(t, SCALAR) + g_w
            return [v, a - f / m, m * a * v, (f - (px * x + pv * v + p0)) * v]

        return rhs

    def _events(self, mode: _Mode, aff: _Affine, post: bool):
        events, kinds = [], []

        def linear(row, terminal, direction, bias=0.0):
            return _Ev((row[0], row[1], row[2] + bias), terminal, direction)

        seen = []
        for i, row in enumerate(aff.switches):
            if not aff.active[i] or (row[0] == 0.0 and row[1] == 0.0):
                continue
            if any(_same_row(row, r) for r in seen):
                continue  # the same kink as another term's: one event serves both
            seen.append(row)
            # Watch only for a departure from the current branch, and from a hair inside it,
            # so a mode that starts on the switching surface (z = 0) and leaves it on its
            # own side does not re-fire.
            bias = _tolerance(row, self.state) * (1.0 if mode.signs[i] else -1.0)
            events.append(linear(row, True, -1 if mode.signs[i] else 1, bias))
            kinds.append(("switch", i))
        self._motion_events(mode, post, events, kinds)
        fx, fv, _ = aff.force
        if fv != 0.0:  # undamped, F peaks where ẋ = 0: at a turning point or an unloading

            def accel(t, x, v):
                return self._accel(t, x, v, aff)

            # dF/dt = fx·ẋ + fv·ẍ
            events.append(_Ev((0.0, fx, 0.0), False, -1, acc=fv, accel=accel))
            kinds.append(("force max", None))
        return events, kinds

    def _motion_events(self, mode: _Mode, post: bool, events: list, kinds: list) -> None:
        """Unloading, break, reloading and turning-point events of the mode."""
        seat = self.model.seat
        # In closed form every crossing inside a step is found (see _closed_solve), so a
        # turning point need not end the mode: it is only recorded (an undamped seat's
        # force peaks there), except after the pulse, where the first maximum of the
        # distortion sets the end of the run.  On the elastic branch of a hysteretic law
        # the unloading line is the loading line, so unloading there changes nothing.
        free = (self.form is not None or self.record is not None) and not post
        loading = seat.hysteretic and mode.loading
        elastic = not any(mode.signs[: self.model.n_backbone])
        if loading and not (free and elastic):
            # from a hair above ẋ = 0 (the run's velocity resolution), so that a run at rest
            # (in the slack or at equilibrium, before a pulse starts) does not unload at once
            bias = 1e-12 * abs(self.state[1]) + self.v_tol
            events.append(_Ev((0.0, 1.0, bias), True, -1))
            kinds.append(("unload", None))
        if loading and math.isfinite(seat.break_stroke):
            events.append(_Ev((1.0, 0.0, -seat.slack - seat.break_stroke), True, 1))
            kinds.append(("break", None))
        if loading and not (free and elastic):
            return
        if seat.hysteretic and not mode.loading:
            events.append(_Ev((1.0, 0.0, -seat.slack - mode.u_m), True, 1))
            kinds.append(("reload", None))
        if free:
            events.append(_Ev((0.0, 1.0, 0.0), False, 0))
            kinds.append(("turn", None))
            return
        # Stop at every turning point: between two, x is monotonic, so no kink of the
        # distortion can be crossed twice inside one (possibly long) integrator step.
        rising = self._rising()
        bias = (1e-12 * abs(self.state[1]) + self.v_tol) * (1.0 if rising else -1.0)
        events.append(_Ev((0.0, 1.0, bias), True, -1 if rising else 1))
        kinds.append(("turn", None))

    def _rising(self) -> bool:
        """Whether the distortion grows from the current state (ẋ > 0, or ẍ > 0 at ẋ = 0)."""
        x, v = float(self.state[0]), float(self.state[1])
        if abs(v) > self.v_tol:
            return v > 0.0
        aff = self.model.affine(self.mode)
        acc = self._accel(self.t, x, v, aff)
        if abs(acc) > 1e-12 * self.pulse_peak:
            return acc > 0.0
        return self._accel(self.t + 1e-6 / self.f_n, x, v, aff) > 0.0  # a pulse rising from 0

    # -- the main loop -------------------------------------------------------------------

    def run(self, t_stop: float | None) -> None:
        pulse = self.model.pulse
        corners = _merge_close(sorted({c for c in pulse.corners() if c > self.t}))
        t_start = self.t
        period = 1.0 / self.f_n
        cap = pulse.end + max(1.0, 10.0 * period) if t_stop is None else t_stop
        max_step = pulse.max_step()
        self._leave_start_ties()
        stalls = 0
        while self.t < cap and not self.broke:
            post = t_stop is None and self.t >= pulse.end - 1e-15 and not self.peak_found
            if post and self._left_for_good():
                break
            nxt = [c for c in corners if c > self.t + 1e-15]
            t_seg = min(nxt[0], cap) if nxt else cap
            if self.closed:
                self._enter_segment(corners, t_start, t_seg)
            t_before = self.t
            done = self._integrate(self.t, t_seg, post, max_step)
            stalls = stalls + 1 if self.t <= t_before else 0
            if stalls > 50:
                raise RuntimeError(f"simulate: no progress at t = {self.t:g} s (chattering kink)")
            if done == "peak":
                self.peak_found = True
                cap = min(cap, self.t + 0.5 * period)

    def _leave_start_ties(self) -> None:
        """A run that starts on a kink (the occupant on a seat without slack, at rest) takes
        the branch its motion enters, and says so (a contact at the start), rather than
        ending a first mode at once."""
        x, v = float(self.state[0]), float(self.state[1])
        new = self.mode.copy()
        self._settle(self.mode, new, self.model.affine(self.mode), set(), x, v)
        self.mode = new

    def _enter_segment(self, corners: list[float], t_start: float, t_seg: float) -> None:
        """The pulse's closed form on the segment [last corner, t_seg] holding ``self.t``."""
        before = [c for c in corners if c <= self.t + 1e-15]
        seg = (before[-1] if before else t_start, t_seg)
        if seg != self.segment:
            self.segment = seg
            self.form = self.model.pulse.closed_form(*seg)
            self.record = None if self.form is not None else _even_record(self.model.pulse, seg)

    def _left_for_good(self) -> bool:
        """Weightless, out of contact and moving away after the pulse: nothing more happens."""
        return (
            self.model.g_w == 0.0
            and not self.mode.signs[self.model.contact]
            and self.state[1] < 0.0
        )

    def _solve(self, aff: _Affine, t0: float, t1: float, events, max_step: float, dense: bool):
        if self.form is not None or self.record is not None:
            key = (id(aff), self.segment)  # affine rows are cached by the model: ids hold
            lin = self._linear.get(key)
            m, g_w = self.model.m, self.model.g_w
            if lin is None and self.form is not None:
                span = self.segment[1] - self.segment[0]
                lin = self._linear[key] = _Linear.of_form(aff, m, g_w, self.form, span)
            elif lin is None:
                lin = self._linear[key] = _Linear.of_samples(aff, m, g_w, self.record.dt)
            if self.form is not None:
                return _closed_solve(lin, t0, t1, self.state, events)
            return _sampled_solve(lin, self.record, t0, t1, self.state, events)
        sol = _dop853(
            self._rhs(aff, t0, t1),
            t0,
            t1,
            self.state,
            self.rtol,
            self.atol,
            max_step,
            events,
            dense,
        )
        if sol.status < 0:
            raise RuntimeError(
                f"simulate: integration failed at t = {sol.t[-1]:g} s: {sol.message}"
            )
        return sol

    def _integrate(self, t0: float, t1: float, post: bool, max_step: float) -> str | None:
        mode = self.mode
        aff = self.model.affine(mode)
        events, kinds = self._events(mode, aff, post)
        state0 = self.state
        sol = self._solve(aff, t0, t1, events, max_step, self.dense)
        ended_by = {
            kinds[i][1] for i, te in enumerate(sol.t_events) if te.size and events[i].terminal
        }
        astray = self._ends_astray(mode, aff, sol.y[:, -1], ended_by)
        if astray and sol.sol is None:
            sol = self._solve(aff, t0, t1, events, max_step, True)  # to find the crossing
        self.state = state0
        piece = _Piece(sol.t, sol.y, mode.copy(), aff, sol.sol)
        for ev, te, ye in zip(events, sol.t_events, sol.y_events, strict=True):
            if not ev.terminal and te.size:  # force maxima, turning points
                piece.extra_t += list(te)
                piece.extra_y += list(ye)
        self.pieces.append(piece)
        self.t, self.state = float(sol.t[-1]), sol.y[:, -1].copy()
        missed = self._missed_switch(mode, aff, piece) if astray else None
        if missed is not None:
            return self._switch(mode, aff, [("switch", missed)], post)
        if sol.status == 0:
            return None
        tol = 1e-12 * max(1.0, abs(self.t))
        fired = [
            kinds[i]
            for i, te in enumerate(sol.t_events)
            if events[i].terminal and te.size and abs(te[-1] - self.t) <= tol
        ]
        return self._switch(mode, aff, fired, post)

    def _ends_astray(self, mode: _Mode, aff: _Affine, y_end: np.ndarray, fired: set) -> bool:
        """Whether a piece ends on the wrong side of a distortion kink it was not stopped
        by (see :meth:`_missed_switch`)."""
        for j, row in enumerate(aff.switches):
            if j in fired or not aff.active[j] or row[1] != 0.0 or row[0] == 0.0:
                continue
            if any(_same_row(row, aff.switches[i]) for i in fired if isinstance(i, int)):
                continue
            z1 = _Affine.at(row, y_end[0], y_end[1])
            if (z1 > 0.0) != mode.signs[j] and abs(z1) > _tolerance(row, y_end):
                return True
        return False

    def _missed_switch(self, mode: _Mode, aff: _Affine, piece: _Piece) -> int | None:
        """Catch a kink crossed and re-crossed inside one integrator step.

        solve_ivp compares event signs at step ends only.  A piece ends at the latest at a
        turning point of x, so a kink of the distortion is crossed at most once in it: if
        the piece ends on the wrong side of a kink, the crossing is found on the dense
        output, the piece is cut there, and the run resumes from the crossing.
        """
        t0, t1 = float(piece.t[0]), float(piece.t[-1])
        if t1 <= t0 or piece.dense is None:
            return None
        first = None
        for j, row in enumerate(aff.switches):
            if not aff.active[j] or row[1] != 0.0 or row[0] == 0.0:
                continue
            z1 = _Affine.at(row, self.state[0], self.state[1])
            if (z1 > 0.0) == mode.signs[j] or abs(z1) <= _tolerance(row, self.state):
                continue

            def z(t, row=row):
                y = piece.dense(t)
                return _Affine.at(row, y[0], y[1])

            if (z(t0) > 0.0) != mode.signs[j]:
                continue  # started on the other side: a tie at the mode start, not a miss
            # the first of the piece's points beyond the kink, and the point before it (a
            # piece may run along the kink, z = 0, before it leaves: the root is where)
            z_k = row[0] * piece.y[0] + row[1] * piece.y[1] + row[2]
            tol = _tolerance(row, self.state)
            k = int(np.argmax(((z_k > 0.0) != mode.signs[j]) & (np.abs(z_k) > tol)))
            lo = float(piece.t[k - 1]) if k > 0 else t0
            t_root = brentq(z, lo, float(piece.t[k]), xtol=1e-15, rtol=4 * np.finfo(float).eps)
            if first is None or t_root < first[0]:
                first = (t_root, j)
        if first is None:
            return None
        t_root, j = first
        keep = piece.t < t_root
        y_root = piece.dense(t_root)
        piece.t = np.append(piece.t[keep], t_root)
        piece.y = np.column_stack([piece.y[:, keep], y_root])
        extra = [i for i, te in enumerate(piece.extra_t) if te <= t_root]
        piece.extra_t = [piece.extra_t[i] for i in extra]
        piece.extra_y = [piece.extra_y[i] for i in extra]
        self.t, self.state = float(t_root), np.asarray(y_root, dtype=float).copy()
        return j

    def _switch(self, mode: _Mode, aff: _Affine, fired: list, post: bool) -> str | None:
        """Enter the mode that follows the terminal events ``fired`` at the current state."""
        seat = self.model.seat
        x, v = float(self.state[0]), float(self.state[1])
        result = None
        new = mode.copy()
        flipped = set()
        for kind, idx in fired:
            if kind == "break":
                self.broke = True
                self.events.append(Event(self.t, "break", x))
                return "break"
            if kind == "unload":
                new.loading = False
                new.u_m = x - seat.slack
                new.f_m = float(_Affine.at(aff.spring, x, v))
                if new.u_m > seat.elastic_limit:  # below it, unloading is plain elasticity
                    self.events.append(Event(self.t, "unloading", x))
                result = "peak" if post else result
            elif kind == "reload":
                new.loading = True
                if mode.u_m > seat.elastic_limit:
                    self.events.append(Event(self.t, "reloading", x))
            elif kind == "turn":
                if post and self._accel(self.t, x, v, aff) < 0.0:
                    result = "peak"  # a maximum of the distortion after the pulse
            elif kind == "switch":
                row = aff.switches[idx]
                for j, r in enumerate(aff.switches):
                    if aff.active[j] and _same_row(r, row):
                        new.signs[j] = not mode.signs[j]
                        flipped.add(j)
                self._label(idx, mode, x)
        self._settle(mode, new, aff, flipped, x, v)
        self.mode = new
        return result

    def _label(self, idx: int, mode: _Mode, x: float) -> None:
        label = self.model.labels[idx]
        entering = not mode.signs[idx]
        if label == "contact":
            label = "contact" if entering else "separation"
        elif label == "damper release":
            if not mode.signs[self.model.contact]:
                return  # the damper branch changes out of contact: no physical event
            label = "damper engage" if entering else "damper release"
        elif not entering:
            label = f"{label} (reversed)"
        self.events.append(Event(self.t, label, x))

    def _settle(
        self, old: _Mode, new: _Mode, aff: _Affine, flipped: set, x: float, v: float
    ) -> None:
        """Make every other branch agree with the state (ties between kinks, round-off)."""
        h = 1e-7 / self.f_n

        def probe(t_acc: float) -> tuple[float, float]:  # the state h later
            acc = self._accel(t_acc, x, v, aff)
            return x + v * h + 0.5 * acc * h * h, v + acc * h

        near, later = probe(self.t), None
        for j, row in enumerate(aff.switches):
            if j in flipped or not aff.active[j]:
                continue
            z = _Affine.at(row, x, v)
            tol = _tolerance(row, self.state)
            if abs(z) <= tol:
                z = _Affine.at(row, *near)
            if abs(z) <= tol:  # at rest on a pulse rising from zero: the pulse decides
                later = later or probe(self.t + h)
                z = _Affine.at(row, *later)
            if abs(z) > tol and (z > 0) != new.signs[j]:
                new.signs[j] = z > 0
                if new.signs[j] != old.signs[j]:
                    self._label(j, old, x)  # a kink reached at the same instant

    # -- assembling the result -----------------------------------------------------------

    def _samples(self, dt: float | None):
        """Times and states of the output, and the piece each sample belongs to."""
        pieces = self.pieces
        if dt is None:  # the pieces' own points and their extra points, piece by piece
            parts_t = [p.t for p in pieces] + [np.asarray(p.extra_t, float) for p in pieces]
            parts_y = [p.y for p in pieces]
            parts_y += [np.asarray(p.extra_y, float).reshape(-1, 4).T for p in pieces]
        else:
            parts_t, parts_y = [], []
            for p in pieces:
                tt, yy = self._dense_samples(p, dt)
                parts_t.append(tt)
                parts_y.append(yy)
        sizes = [len(t) for t in parts_t]
        owner = np.repeat(np.arange(len(sizes)) % len(pieces), sizes)
        t, y = np.concatenate(parts_t), np.concatenate(parts_y, axis=1)
        order = np.lexsort((t, owner))
        return t[order], y[:, order], owner[order]

    @staticmethod
    def _dense_samples(p: _Piece, dt: float):
        """A piece on the uniform grid of spacing ``dt`` plus its own and extra points."""
        t0, t1 = p.t[0], p.t[-1]
        grid = np.arange(math.ceil(t0 / dt) * dt, t1, dt) if t1 > t0 else np.empty(0)
        tt = np.unique(np.concatenate([grid, p.t, np.asarray(p.extra_t)]))
        if grid.size and p.dense is not None:
            yy = p.dense(tt)
            if p.extra_t:  # events are exact roots: keep their states
                idx = np.searchsorted(tt, p.extra_t)
                yy[:, idx] = np.asarray(p.extra_y).T
            return tt, yy
        tt = np.concatenate([p.t, np.asarray(p.extra_t, dtype=float)])
        yy = np.column_stack([p.y] + [np.asarray(y)[:, None] for y in p.extra_y])
        order = np.argsort(tt, kind="stable")
        return tt[order], yy[:, order]

    def trajectory(self, g: float, dt_out: float | None) -> Trajectory:
        model, seat = self.model, self.model.seat
        t, (x, v, w, d), owner = self._samples(dt_out)
        pieces = self.pieces
        force = np.array([p.aff.force for p in pieces])[owner]
        spring = np.array([p.aff.spring for p in pieces])[owner]
        f = force[:, 0] * x + force[:, 1] * v + force[:, 2]
        e = spring[:, 0] * x + spring[:, 1] * v + spring[:, 2]
        u = x - seat.slack
        loading = np.array([p.mode.loading or not seat.hysteretic for p in pieces])[owner]
        memory = np.array([(p.mode.u_m, p.mode.f_m) for p in pieces])[owner]
        u_m = np.where(loading, np.maximum(u, 0.0), memory[:, 0])
        # The backbone force at u_m on this piece's own branch: at a force jump (a plateau
        # below the strength) the left and right limits differ.  In the slack, u_m = 0
        # where F = 0.
        f_m = np.where(loading, np.maximum(e, 0.0), memory[:, 1])
        x_max = np.maximum.accumulate(u_m) + seat.slack
        if seat.hysteretic:
            stored = np.maximum(e, 0.0) ** 2 / (2.0 * model.k)
            plastic = np.asarray(seat.work(u_m), dtype=float) - f_m**2 / (2.0 * model.k)
        else:
            stored = np.asarray(seat.work(u), dtype=float)
            plastic = np.zeros_like(t)
        occupant = f / model.m
        i_pk = int(np.argmax(occupant))
        u_top = float(x_max[-1]) - seat.slack
        return Trajectory(
            t=t,
            floor=np.asarray(model.pulse(t), dtype=float),
            occupant=occupant,
            x=x,
            v=v,
            force=f,
            work=w,
            kinetic=0.5 * model.m * v**2,
            stored=stored,
            plastic=plastic,
            viscous=d,
            x_max=x_max,
            events=self.events,
            peak=float(occupant[i_pk]),
            peak_time=float(t[i_pk]),
            max_stroke=float(np.max(x)),
            broke=self.broke,
            bottomed=u_top > seat.bottoming_stroke,
            post_elastic_energy=float(seat.post_elastic_energy(u_top)),
            initial_stored=self.U0,
            mass=model.m,
            g=g,
            seat=seat,
            pulse=model.pulse,
        )
