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
    """Whether any of the values is a CasADi object.

    Parameters
    ----------
    *values : Any
        Numbers, arrays or CasADi expressions.

    Returns
    -------
    bool
        True if any value is a CasADi ``SX``, ``MX`` or ``DM`` (the optimiser's symbols and
        matrices), which the back-ends evaluate with CasADi's functions instead of numpy's.
    """
    return any(isinstance(v, _CASADI_TYPES) for v in values)


class Exact:
    """Exact primitives on numpy arrays, floats or CasADi expressions.

    Each primitive takes numpy arrays, Python floats or CasADi expressions and returns the
    same kind (CasADi's function where any argument is symbolic, numpy's otherwise).
    """

    def sin(self, z):
        """Sine of ``z``.

        Parameters
        ----------
        z : float, array or CasADi expression
            Angle, rad.

        Returns
        -------
        float, array or CasADi expression
            sin z.
        """
        return ca.sin(z) if is_symbolic(z) else np.sin(z)

    def cos(self, z):
        """Cosine of ``z``.

        Parameters
        ----------
        z : float, array or CasADi expression
            Angle, rad.

        Returns
        -------
        float, array or CasADi expression
            cos z.
        """
        return ca.cos(z) if is_symbolic(z) else np.cos(z)

    def where(self, cond, a, b):
        """Select ``a`` where ``cond`` holds, else ``b`` (``if_else`` for CasADi).

        Parameters
        ----------
        cond : bool, array of bool or CasADi expression
            The condition, elementwise.
        a, b : float, array or CasADi expression
            The values where ``cond`` holds and where it does not.

        Returns
        -------
        float, array or CasADi expression
            ``a`` where ``cond``, else ``b``.
        """
        if is_symbolic(cond, a, b):
            return ca.if_else(cond, a, b)
        return np.where(cond, a, b)

    def inside(self, t, lo, hi):
        """The condition lo <= t <= hi (a pulse's support, ends included).

        Parameters
        ----------
        t : float, array or CasADi expression
            Time, s.
        lo, hi : float or CasADi expression
            The interval's ends, s.

        Returns
        -------
        bool, array of bool or CasADi expression
            Whether ``t`` lies in [lo, hi].
        """
        if is_symbolic(t, lo, hi):
            return ca.logic_and(t >= lo, t <= hi)
        return (np.asarray(t) >= lo) & (np.asarray(t) <= hi)

    def ramp(self, z, width=None):  # noqa: ARG002 - width is used by Smooth only
        """max(z, 0), exactly.

        Parameters
        ----------
        z : float, array or CasADi expression
            The switching function (a distortion, m, or a force, N).
        width : float, optional
            Smoothing width, ignored here (the exact kink); :class:`Smooth` uses it.

        Returns
        -------
        float, array or CasADi expression
            max(z, 0).
        """
        return ca.fmax(z, 0) if is_symbolic(z) else np.maximum(z, 0.0)

    def step(self, z, width=None):  # noqa: ARG002
        """The Heaviside step [z > 0], exactly.

        Parameters
        ----------
        z : float, array or CasADi expression
            The switching function (a distortion, m, or a force, N).
        width : float, optional
            Smoothing width, ignored here (the exact jump); :class:`Smooth` uses it.

        Returns
        -------
        float, array or CasADi expression
            1 where z > 0, else 0.
        """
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
        """Softplus w·log(1 + exp(z/w)), the smooth max(z, 0), cut at :data:`RAMP_TAIL`.

        Parameters
        ----------
        z : float, array or CasADi expression
            The switching function (a distortion, m, or a force, N).
        width : float
            Smoothing width w, in the units of ``z``; required.

        Returns
        -------
        float, array or CasADi expression
            max(z, 0) plus the softplus tail w·log(1 + e^(−|z|/w)) (at most w·ln 2, at
            z = 0), taken as 0 beyond :data:`RAMP_TAIL` widths.
        """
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
        """Logistic 1/(1 + exp(−z/w)), the smooth step [z > 0] and the ramp's derivative.

        Parameters
        ----------
        z : float, array or CasADi expression
            The switching function (a distortion, m, or a force, N).
        width : float
            Smoothing width w, in the units of ``z``; required.

        Returns
        -------
        float, array or CasADi expression
            The blend from 0 to 1, ½ at z = 0.
        """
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
        """Sine of ``z``.

        Parameters
        ----------
        z : float
            Angle, rad.

        Returns
        -------
        float
            sin z.
        """
        return math.sin(z)

    def cos(self, z):
        """Cosine of ``z``.

        Parameters
        ----------
        z : float
            Angle, rad.

        Returns
        -------
        float
            cos z.
        """
        return math.cos(z)

    def where(self, cond, a, b):
        """Select ``a`` if ``cond`` holds, else ``b``.

        Parameters
        ----------
        cond : bool
            The condition.
        a, b : float
            The values if ``cond`` holds and if it does not.

        Returns
        -------
        float
            ``a`` if ``cond``, else ``b``.
        """
        return a if cond else b

    def inside(self, t, lo, hi):
        """The condition lo <= t <= hi (a pulse's support, ends included).

        Parameters
        ----------
        t : float
            Time, s.
        lo, hi : float
            The interval's ends, s.

        Returns
        -------
        bool
            Whether ``t`` lies in [lo, hi].
        """
        return lo <= t <= hi

    def ramp(self, z, width=None):  # noqa: ARG002
        """max(z, 0), exactly.

        Parameters
        ----------
        z : float
            The switching function (a distortion, m, or a force, N).
        width : float, optional
            Smoothing width, ignored (the exact kink).

        Returns
        -------
        float
            ``z`` if z > 0, else 0.
        """
        return z if z > 0.0 else 0.0

    def step(self, z, width=None):  # noqa: ARG002
        """The Heaviside step [z > 0], exactly.

        Parameters
        ----------
        z : float
            The switching function (a distortion, m, or a force, N).
        width : float, optional
            Smoothing width, ignored (the exact jump).

        Returns
        -------
        float
            1 if z > 0, else 0.
        """
        return 1.0 if z > 0.0 else 0.0


class Frozen(Scalar):
    """Branch-frozen scalar primitives for the event-driven simulator.

    Parameters
    ----------
    signs : list of bool, optional
        The branch of each ``ramp``/``step`` call, in call order (True: ``z > 0``).  When
        absent, or shorter than the call sequence, the branch is taken from the value of
        ``z`` (a probe evaluation, used to find the signature of a new mode).

    Attributes
    ----------
    signs : list of bool
        After an evaluation, the branch taken by every call.
    switches : list of float
        After an evaluation, the switching function ``z`` of every call.
    """

    def __init__(self, signs: list[bool] | None = None):
        self.signs = list(signs) if signs is not None else []
        self.switches: list[float] = []

    def reset(self) -> None:
        """Forget the switching functions recorded, for a new evaluation (the branches
        ``signs`` are kept)."""
        self.switches = []

    def _branch(self, z: float) -> bool:
        i = len(self.switches)
        self.switches.append(z)
        if i >= len(self.signs):
            self.signs.append(z > 0.0)
        return self.signs[i]

    def ramp(self, z, width=None):  # noqa: ARG002
        """max(z, 0) on the frozen branch of this call, recording ``z``.

        Parameters
        ----------
        z : float
            The switching function (a distortion, m, or a force, N).
        width : float, optional
            Smoothing width, ignored (the exact kink).

        Returns
        -------
        float
            ``z`` on the branch z > 0, else 0, whatever the sign of ``z`` itself.
        """
        return z if self._branch(z) else 0.0

    def step(self, z, width=None):  # noqa: ARG002
        """The step [z > 0] on the frozen branch of this call, recording ``z``.

        Parameters
        ----------
        z : float
            The switching function (a distortion, m, or a force, N).
        width : float, optional
            Smoothing width, ignored (the exact jump).

        Returns
        -------
        float
            1 on the branch z > 0, else 0, whatever the sign of ``z`` itself.
        """
        return 1.0 if self._branch(z) else 0.0


EXACT = Exact()
SCALAR = Scalar()
