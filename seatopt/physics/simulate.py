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
  it without sampling (:func:`seatopt.physics.batch._roots.first_crossing`), so a root is found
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

This module holds the entry point and the runner's main loop; the parts it drives are
modules of their own: the law within a mode (:mod:`seatopt.physics._modes`), a mode's
events (:mod:`seatopt.physics._mode_events`), the two propagators
(:mod:`seatopt.physics._closed`, :mod:`seatopt.physics._dop853`), the switch to the next
mode (:mod:`seatopt.physics._transitions`) and the assembly of the result
(:mod:`seatopt.physics._pieces`, a :class:`~seatopt.physics.trajectory.Trajectory`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ._closed import _closed_solve, _even_record, _Linear, _sampled_solve, _Samples
from ._dop853 import _dop853
from ._mode_events import _ModeEvents
from ._modes import _Affine, _Mode, _Model
from ._pieces import _assemble, _Piece
from ._transitions import _Transitions
from .backend import SCALAR
from .plausible import MAX_DELTA_V, check_mass, check_pulse
from .pulses import Form, Pulse
from .seats import ForceLaw
from .trajectory import Event, Trajectory
from .units import G0, parse

__all__ = ["simulate", "Trajectory", "Event"]

_RTOL = 1e-10
_METHODS = ("auto", "dop853")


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
        The time history (state, force, energies) with its events and the exact peak
        deceleration, largest distortion, break and bottoming.

    Examples
    --------
    A 200 lb occupant on a 10 Hz elastic–plastic seat of strength 4000 lbf (20 g), through
    a 15 g, 0.1 s half-sine: the seat yields, so the occupant's peak stays at its strength.

    >>> from seatopt.physics.pulses import HalfSine
    >>> from seatopt.physics.seats import ElasticPlastic
    >>> seat = ElasticPlastic(natural_frequency="10 Hz", mass="200 lb", strength="4000 lbf")
    >>> run = simulate(seat, HalfSine(amplitude=15 * 9.80665, width=0.1))
    >>> print(f"{run.peak_g:.2f} g, stroke {run.max_stroke * 1e3:.1f} mm")
    20.00 g, stroke 71.1 mm
    >>> [event.kind for event in run.events]
    ['contact', 'yield', 'unloading', 'separation']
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


class _Runner(_ModeEvents, _Transitions):
    """Mode-by-mode integration with events; collects the pieces of the trajectory.

    Each mode's events come from :class:`~seatopt.physics._mode_events._ModeEvents`, the
    next mode from :class:`~seatopt.physics._transitions._Transitions`; the pieces make the
    result in :func:`~seatopt.physics._pieces._assemble`.
    """

    def __init__(self, model: _Model, v0: float, rtol: float, closed: bool = True):
        self.model = model
        self.closed = closed
        self.form: Form | None = None  # the pulse's closed form on the current segment
        self.record: _Samples | None = None  # or the evenly sampled record acting on it
        self.segment = (0.0, 0.0)
        # (id of the affine rows, segment) -> the mode's linear system on the segment
        self._linear: dict[tuple[int, tuple[float, float]], _Linear] = {}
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

            def unforced(t, y):
                x, v = y[0], y[1]
                f = fx * x + fv * v + f0
                return [v, g_w - f / m, m * g_w * v, (f - (px * x + pv * v + p0)) * v]

            return unforced

        def forced(t, y):
            x, v = y[0], y[1]
            f = fx * x + fv * v + f0
            a = pulse.evaluate(t, SCALAR) + g_w
            return [v, a - f / m, m * a * v, (f - (px * x + pv * v + p0)) * v]

        return forced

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
        form, record = self.form, self.record
        key = (id(aff), self.segment)  # affine rows are cached by the model: ids hold
        lin = self._linear.get(key)
        m, g_w = self.model.m, self.model.g_w
        if form is not None:
            if lin is None:
                span = self.segment[1] - self.segment[0]
                lin = self._linear[key] = _Linear.of_form(aff, m, g_w, form, span)
            return _closed_solve(lin, t0, t1, self.state, events)
        if record is not None:
            if lin is None:
                lin = self._linear[key] = _Linear.of_samples(aff, m, g_w, record.dt)
            return _sampled_solve(lin, record, t0, t1, self.state, events)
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

    def trajectory(self, g: float, dt_out: float | None) -> Trajectory:
        """The run's result (see :func:`seatopt.physics._pieces._assemble`)."""
        return _assemble(self.pieces, self.model, self.events, self.broke, self.U0, g, dt_out)
