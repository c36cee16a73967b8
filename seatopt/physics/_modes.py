"""The seat law as the exact simulator sees it: modes and their affine force rows.

A *mode* (:class:`_Mode`) is a fixed branch of every kink of the force law and, for a
hysteretic seat, a fixed loading/unloading state with its memory (u_m, F(u_m)).  Inside a
mode the holding force, the spring force and every switching function are affine in the
state (x, ẋ) (:class:`_Affine`), read off the law by :class:`_Model` through the
branch-frozen back-end :class:`seatopt.physics.backend.Frozen`.  The round-off rules that
compare switching functions (:func:`_same_row`, :func:`_tolerance`) live here with them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .backend import Frozen
from .pulses import Pulse
from .seats import ForceLaw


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



def _same_row(a: np.ndarray, b: np.ndarray) -> bool:
    """Two switching functions that are the same kink (equal to round-off)."""
    return all(abs(p - q) <= 1e-12 * max(abs(p), abs(q)) for p, q in zip(a, b, strict=True))


def _tolerance(row: np.ndarray, state: np.ndarray) -> float:
    """Round-off scale of a switching function at a state."""
    return 1e-12 * (abs(row[0] * state[0]) + abs(row[1] * state[1]) + abs(row[2]) + 1e-300)
