"""The events of a mode: where the exact simulator must stop or record a point.

Every event is linear in the state (:class:`_Ev`): a departure from the current branch of a
kink, unloading (ẋ = 0 on the backbone), break, reloading (x = x_max), a turning point, and
a maximum of the damped force (dF/dt = 0).  :class:`_ModeEvents` builds a mode's list for
the runner, with the biases that keep a mode starting on a switching surface from firing at
once.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ._closed import _Samples
from ._modes import _Affine, _Mode, _Model, _same_row, _tolerance
from .pulses import Form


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


class _ModeEvents:
    """The runner's part that lists a mode's events (mixed into the runner)."""

    # The run's state, set by the simulator's runner (:class:`seatopt.physics.simulate._Runner`).
    model: _Model
    mode: _Mode
    t: float
    state: np.ndarray
    f_n: float
    form: Form | None
    record: _Samples | None
    v_tol: float
    pulse_peak: float

    if TYPE_CHECKING:

        def _accel(self, t: float, x: float, v: float, aff: _Affine) -> float: ...

    def _events(self, mode: _Mode, aff: _Affine, post: bool):
        events: list[_Ev] = []
        kinds: list[tuple[str, int | None]] = []

        def linear(row, terminal, direction, bias=0.0):
            return _Ev((row[0], row[1], row[2] + bias), terminal, direction)

        seen: list[np.ndarray] = []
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
