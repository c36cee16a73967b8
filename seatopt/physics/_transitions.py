"""Mode transitions of the exact simulator: the law-state bookkeeping at an event.

When events end a piece, :class:`_Transitions` enters the next mode: it flips the branch
of each kink crossed (and of every kink crossed at the same instant), records unloading
with its memory (u_m, F(u_m)), reloading and break, and names each change as an
:class:`~seatopt.physics.trajectory.Event`.  It also catches a kink crossed and re-crossed
inside one numerical step, which the step-end sign test of the numerical propagator misses.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import brentq

from ._modes import _Affine, _Mode, _Model, _same_row, _tolerance
from ._pieces import _Piece
from .trajectory import Event


class _Transitions:
    """The runner's part that switches modes at events (mixed into the runner)."""

    # The run's state, set by the simulator's runner (:class:`seatopt.physics.simulate._Runner`).
    model: _Model
    mode: _Mode
    t: float
    state: np.ndarray
    f_n: float
    events: list[Event]
    broke: bool

    if TYPE_CHECKING:

        def _accel(self, t: float, x: float, v: float, aff: _Affine) -> float: ...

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
