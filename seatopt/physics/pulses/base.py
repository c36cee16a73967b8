"""The pulse interface: what every floor deceleration a(t) offers, and its closed forms.

:class:`Pulse` is the base class of the shapes (:mod:`.shapes`), their sums (:mod:`.sums`)
and sampled records (:mod:`.record`).  A pulse in closed form on an interval (a
:data:`Form`) lets the exact simulator integrate that interval without steps; the helpers
here build and pick such forms, and check the magnitudes the pulses are built from.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import Field, replace
from typing import Any, ClassVar, Self

import numpy as np

from ..backend import EXACT, is_symbolic

__all__ = ["Form", "Pulse"]

Sines = tuple[tuple[float, float, float], ...]
Form = tuple[float, float, Sines]
"""A pulse in closed form on an interval: ``(c0, c1, ((A, Ω, φ), ...))`` stands for
a(t) = c0 + c1·t + Σ A·sin(Ω·t + φ) (SI; t is absolute time)."""

ZERO_FORM: Form = (0.0, 0.0, ())

# Corners closer than this (s) are one corner to the simulator (its ``_merge_close``): a
# closed form may be used across such a sliver.
_CORNER_TOL = 1e-9


def _add_forms(forms) -> Form | None:
    """The sum of closed forms (None if any is None)."""
    c0, c1, sines = 0.0, 0.0, []
    for f in forms:
        if f is None:
            return None
        c0, c1 = c0 + f[0], c1 + f[1]
        sines += [s for s in f[2] if s[0] != 0.0]
    return c0, c1, tuple(sines)


def _pick_form(t0: float, t1: float, edges, forms) -> Form | None:
    """The closed form on [t0, t1] of a piecewise pulse: ``forms[i]`` on
    [edges[i], edges[i + 1]], zero outside [edges[0], edges[-1]].  None if [t0, t1] reaches
    over an edge (by more than the corner tolerance)."""
    tm = 0.5 * (t0 + t1)
    if tm <= edges[0]:
        lo, hi, form = -math.inf, edges[0], ZERO_FORM
    elif tm >= edges[-1]:
        lo, hi, form = edges[-1], math.inf, ZERO_FORM
    else:
        i = bisect.bisect_right(edges, tm) - 1
        lo, hi, form = edges[i], edges[i + 1], forms[i]
    if t0 < lo - _CORNER_TOL or t1 > hi + _CORNER_TOL:
        return None
    return form


def _positive(value: float, name: str, what: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ValueError(f"{what}: {name} must be positive and finite, got {value!r}")


def _non_negative(value: float, name: str, what: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
        raise ValueError(f"{what}: {name} must be non-negative and finite, got {value!r}")


class Pulse:
    """Base class of floor deceleration pulses (all quantities SI).

    A pulse is a floor deceleration a(t) in m/s² (positive decelerates the floor along the
    load axis), zero outside its support.  Every concrete pulse is a frozen dataclass, so
    the default :meth:`shifted` is a ``dataclasses.replace`` of its ``start``.
    """

    # Declared for the type checker: the concrete subclasses are dataclasses.
    __dataclass_fields__: ClassVar[dict[str, Field[Any]]]

    start: float = 0.0

    def evaluate(self, t, ops=EXACT):
        """Deceleration a(t) in m/s², with the primitives of back-end ``ops``.

        Parameters
        ----------
        t : float, numpy.ndarray or casadi.SX/MX
            Absolute time (s).
        ops : object
            A back-end of :mod:`seatopt.physics.backend` (``EXACT``, ``SCALAR``, ...):
            its ``where``, ``inside``, ``sin`` and ``cos`` build the expression.

        Returns
        -------
        float, numpy.ndarray or casadi.SX/MX
            a(t) in m/s², of the kind of ``t``; zero outside the pulse's support.
        """
        raise NotImplementedError

    def __call__(self, t):
        if is_symbolic(t):
            return self.evaluate(t, EXACT)
        return self.evaluate(np.asarray(t, dtype=float), EXACT)

    @property
    def end(self) -> float:
        """Time at which the pulse ends (s)."""
        return self.duration

    @property
    def duration(self) -> float:
        """End of the pulse's support, in absolute time (s)."""
        raise NotImplementedError

    @property
    def delta_v(self) -> float:
        """Velocity change ΔV = ∫ a dt over the whole pulse (m/s), exact."""
        raise NotImplementedError

    @property
    def peak(self) -> float:
        """Largest deceleration max a(t) (m/s²)."""
        raise NotImplementedError

    def corners(self) -> list[float]:
        """Times where a(t) or its slope jumps, where the exact simulator restarts.

        Returns
        -------
        list of float
            The corner times (s), in increasing order.
        """
        raise NotImplementedError

    def shifted(self, dt: float) -> Self:
        """The same pulse, ``dt`` seconds later.

        Parameters
        ----------
        dt : float
            Time shift (s); negative moves the pulse earlier.

        Returns
        -------
        Pulse
            A pulse of the same type with ``start`` increased by ``dt``.
        """
        return replace(self, start=self.start + dt)

    def scaled(self, factor: float) -> Pulse:
        """The same pulse with every magnitude multiplied by ``factor`` (same timing).

        Parameters
        ----------
        factor : float
            Multiplier of every deceleration (dimensionless).

        Returns
        -------
        Pulse
            The scaled pulse: ``peak`` and ``delta_v`` times ``factor``.
        """
        raise NotImplementedError

    def max_step(self) -> float:
        """Largest integrator step that resolves the pulse's shape (s).

        Returns
        -------
        float
            The step (s); infinite when :meth:`corners` resolve the shape.
        """
        return math.inf

    def on(self, t0: float, t1: float) -> Pulse | None:
        """A pulse equal to this one on [t0, t1], cheaper to evaluate.

        The parts of a sum whose support misses the interval are dropped.

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Pulse or None
            A pulse equal to this one on [t0, t1], or None if this one is zero there.
        """
        return self if self.start < t1 and self.end > t0 else None

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """a(t) on [t0, t1] as c0 + c1·t + Σ A·sin(Ω·t + φ) (a :data:`Form`), or None.

        The exact simulator integrates a segment between corners in closed form when it has
        one, numerically otherwise.

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            The closed form valid on all of [t0, t1]; None when the interval reaches over
            one of the pulse's corners, or when the pulse has no such form there.
        """
        return None
