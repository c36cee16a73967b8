"""Numeric back-ends: one model definition, three evaluations.

Every pulse and force law in seatopt is written once, in terms of a handful of primitives
(``sin``, ``cos``, ``where``, ``ramp`` = max(z, 0) and ``step`` = [z > 0]).  The primitives
are supplied by a back-end object:

- :class:`Exact` evaluates them exactly on numpy arrays, Python floats or CasADi symbols
  (``fmax`` / ``if_else``).  This is what plots, checks and the recorded trajectory use.
- :class:`Smooth` replaces every kink by a softplus / logistic blend of width ``w`` given at
  the call site.  The optimiser differentiates this form; its error is bounded by
  ``w·ln 2`` for ``ramp`` (at ``z = 0``) and decays like ``w·exp(-|z|/w)`` away from it.
- :class:`Frozen` is the exact simulator's view: every ``ramp``/``step`` takes the branch
  fixed in its signature, so the right-hand side is smooth (here: affine in the state)
  inside a mode, and each primitive reports its switching function ``z`` so the simulator
  can stop exactly where a branch changes.  No kink is ever smeared.

A model never branches on values itself; it only calls primitives.  That keeps the call
sequence of a model identical in every back-end, which :class:`Frozen` relies on.
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np

__all__ = ["Exact", "Smooth", "Scalar", "Frozen", "EXACT", "SCALAR", "is_symbolic"]

_CASADI_TYPES = (ca.SX, ca.MX, ca.DM)


def is_symbolic(*values: Any) -> bool:
    """True if any value is a CasADi SX, MX or DM object."""
    return any(isinstance(v, _CASADI_TYPES) for v in values)


class Exact:
    """Exact primitives on numpy arrays, floats or CasADi expressions."""

    def sin(self, z):
        return ca.sin(z) if is_symbolic(z) else np.sin(z)

    def cos(self, z):
        return ca.cos(z) if is_symbolic(z) else np.cos(z)

    def where(self, cond, a, b):
        """Select ``a`` where ``cond`` holds, else ``b`` (``if_else`` for CasADi)."""
        if is_symbolic(cond, a, b):
            return ca.if_else(cond, a, b)
        return np.where(cond, a, b)

    def inside(self, t, lo, hi):
        """The condition lo <= t <= hi."""
        if is_symbolic(t, lo, hi):
            return ca.logic_and(t >= lo, t <= hi)
        return (np.asarray(t) >= lo) & (np.asarray(t) <= hi)

    def ramp(self, z, width=None):  # noqa: ARG002 - width is used by Smooth only
        """max(z, 0)."""
        return ca.fmax(z, 0) if is_symbolic(z) else np.maximum(z, 0.0)

    def step(self, z, width=None):  # noqa: ARG002
        """1 where z > 0, else 0."""
        if is_symbolic(z):
            return ca.if_else(z > 0, 1, 0)
        return np.where(np.asarray(z) > 0, 1.0, 0.0)


RAMP_TAIL = 40.0
"""Widths from the kink beyond which a symbolic softplus is its asymptote: the tail there,
w·log(1 + e⁻⁴⁰) ≈ 4e-18·w, is below the rounding of the asymptote itself."""


class Smooth(Exact):
    """Smoothed kinks for gradient-based optimisation.

    ``ramp(z, w) = w·log(1 + exp(z/w))`` (softplus) and ``step(z, w) = 1/(1 + exp(-z/w))``,
    its derivative; written in overflow-free form.  The width ``w`` is in the units of
    ``z`` and is chosen by each model (a distortion band for length kinks, the stiffness
    times that band for force kinks).  The ramp's tail ends at :data:`RAMP_TAIL` widths
    from the kink, where it is below double precision of ``w``: beyond, the exact
    exponential's derivatives underflow to subnormal numbers, on which IPOPT's sparse
    factorisation (MUMPS) can stall for minutes within one iteration.  Numeric and
    symbolic ramps end alike, so that the NLP's model and its numeric twin agree.
    """

    def ramp(self, z, width=None):
        if width is None:
            raise ValueError("Smooth.ramp needs a smoothing width")
        if is_symbolic(z):
            a = ca.fabs(z) / width
            tail = ca.if_else(a < RAMP_TAIL, width * ca.log1p(ca.exp(-a)), 0)
            return ca.fmax(z, 0) + tail
        z = np.asarray(z, dtype=float)
        a = np.abs(z) / width
        tail = np.where(a < RAMP_TAIL, width * np.log1p(np.exp(-np.minimum(a, RAMP_TAIL))), 0.0)
        return np.maximum(z, 0.0) + tail

    def step(self, z, width=None):
        if width is None:
            raise ValueError("Smooth.step needs a smoothing width")
        if is_symbolic(z):
            return 0.5 * (1 + ca.tanh(z / (2 * width)))
        return 0.5 * (1.0 + np.tanh(np.asarray(z, dtype=float) / (2.0 * width)))


class Scalar:
    """Exact primitives on Python floats, several times faster than numpy on scalars.

    The simulator's right-hand side evaluates pulses through this back-end.
    """

    def sin(self, z):
        return math.sin(z)

    def cos(self, z):
        return math.cos(z)

    def where(self, cond, a, b):
        return a if cond else b

    def inside(self, t, lo, hi):
        return lo <= t <= hi

    def ramp(self, z, width=None):  # noqa: ARG002
        return z if z > 0.0 else 0.0

    def step(self, z, width=None):  # noqa: ARG002
        return 1.0 if z > 0.0 else 0.0


class Frozen(Scalar):
    """Branch-frozen scalar primitives for the event-driven simulator.

    Parameters
    ----------
    signs : list of bool, optional
        The branch of each ``ramp``/``step`` call, in call order (True: ``z > 0``).  When
        absent, or shorter than the call sequence, the branch is taken from the value of
        ``z`` (a probe evaluation, used to find the signature of a new mode).

    After an evaluation, :attr:`switches` holds the switching function ``z`` of every call
    and :attr:`signs` the branch taken.
    """

    def __init__(self, signs: list[bool] | None = None):
        self.signs = list(signs) if signs is not None else []
        self.switches: list[float] = []

    def reset(self) -> None:
        self.switches = []

    def _branch(self, z: float) -> bool:
        i = len(self.switches)
        self.switches.append(z)
        if i >= len(self.signs):
            self.signs.append(z > 0.0)
        return self.signs[i]

    def ramp(self, z, width=None):  # noqa: ARG002
        return z if self._branch(z) else 0.0

    def step(self, z, width=None):  # noqa: ARG002
        return 1.0 if self._branch(z) else 0.0


EXACT = Exact()
SCALAR = Scalar()
