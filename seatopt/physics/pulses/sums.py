"""Sums of pulses: a base pulse with secondary half-sines (Fig. 10), and pulses in turn.

NACA Report 1332 superimposes shorter *secondary* half-sine pulses on a base pulse at any
time (:class:`Composite`), and follows Table I's first deceleration by a second one in the
same simulation (:class:`Sequence`).  A sum is zero where all its parts are, its velocity
change is the sum of theirs, and its corners are the union of theirs.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from ..backend import EXACT
from ..units import parse
from .base import Form, Pulse, _add_forms, _non_negative
from .shapes import HalfSine

__all__ = ["Composite", "Sequence", "composite", "sequence"]


def _numeric_peak(pulse: Pulse) -> float:
    """max a(t) of a sum of smooth pieces: dense sampling, then a bounded 1-D refinement."""
    from scipy.optimize import minimize_scalar

    corners = sorted(set(pulse.corners()))
    best = float(np.max(pulse(np.asarray(corners))))
    for lo, hi in zip(corners[:-1], corners[1:], strict=True):
        if hi <= lo:
            continue
        t = np.linspace(lo, hi, 257)
        a = pulse(t)
        i = int(np.argmax(a))
        a_lo, a_hi = t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]
        res = minimize_scalar(
            lambda s: -float(pulse(s)),
            bounds=(a_lo, a_hi),
            method="bounded",
            options={"xatol": 1e-12 * max(1.0, hi)},
        )
        best = max(best, float(a[i]), -float(res.fun))
    return best


MAX_SECONDARIES = 20
"""The most secondary pulses a composite takes: the report's model has one or two, and
each adds an event and a corner to every simulation of the pulse."""


@dataclass(frozen=True)
class Composite(Pulse):
    """A base pulse plus secondary half-sine pulses (the report's Fig. 10 model).

    ``peak`` is the true maximum of the sum (found numerically, to about 1e-10 relative),
    which is the sum of the magnitudes only when a secondary peak lands on the dwell.

    Parameters
    ----------
    base : Pulse
        The base pulse (a half-sine or a trapezoid in the report).
    secondaries : tuple of HalfSine
        The secondary pulses added to it, at most :data:`MAX_SECONDARIES`.
    """

    base: Pulse
    secondaries: tuple[HalfSine, ...] = field(default_factory=tuple)

    def __post_init__(self):
        object.__setattr__(self, "secondaries", tuple(self.secondaries))
        if len(self.secondaries) > MAX_SECONDARIES:
            raise ValueError(
                f"composite pulse: {len(self.secondaries)} secondaries, at most "
                f"{MAX_SECONDARIES} (a measured record is a Record, not a sum of half-sines)"
            )

    # A read-only property in place of the base class's attribute: the start follows parts.
    @property
    def start(self) -> float:  # type: ignore[override]
        """Earliest start of the base and secondary pulses (s)."""
        return min([self.base.start] + [s.start for s in self.secondaries])

    def evaluate(self, t, ops=EXACT):
        """The base pulse's deceleration plus every secondary's.

        Parameters
        ----------
        t : float, numpy.ndarray or casadi.SX/MX
            Absolute time (s).
        ops : object
            A back-end of :mod:`seatopt.physics.backend` (default ``EXACT``).

        Returns
        -------
        float, numpy.ndarray or casadi.SX/MX
            a(t) in m/s², of the kind of ``t``.
        """
        total = self.base.evaluate(t, ops)
        for s in self.secondaries:
            total = total + s.evaluate(t, ops)
        return total

    @property
    def duration(self) -> float:
        """Latest end of the base and secondary pulses (s)."""
        return max([self.base.end] + [s.end for s in self.secondaries])

    @property
    def delta_v(self) -> float:
        """ΔV of the base plus those of the secondaries (m/s)."""
        return self.base.delta_v + sum(s.delta_v for s in self.secondaries)

    @cached_property
    def peak(self) -> float:
        """True maximum of the sum (m/s²), found numerically between the corners."""
        return _numeric_peak(self)

    def corners(self) -> list[float]:
        """Every corner of the base and of the secondaries.

        Returns
        -------
        list of float
            The corner times (s), sorted, without repeats.
        """
        out = list(self.base.corners())
        for s in self.secondaries:
            out += s.corners()
        return sorted(set(out))

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """The sum of the parts' closed forms on [t0, t1].

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            The summed :data:`~.base.Form`; None if any part has none there.
        """
        return _add_forms(p.closed_form(t0, t1) for p in (self.base, *self.secondaries))

    def with_secondary_start(self, *starts: float) -> Composite:
        """The same pulse with its secondary pulses starting at ``starts`` (s).

        Parameters
        ----------
        *starts : float
            New start time of each secondary pulse, in order (s).

        Returns
        -------
        Composite
            The same base and secondaries, the secondaries moved.

        Raises
        ------
        ValueError
            If the number of start times differs from the number of secondaries.
        """
        if len(starts) != len(self.secondaries):
            raise ValueError(
                f"composite pulse: {len(starts)} start times given for "
                f"{len(self.secondaries)} secondary pulses"
            )
        moved = tuple(
            replace(s, start=float(t0)) for s, t0 in zip(self.secondaries, starts, strict=True)
        )
        return Composite(self.base, moved)

    def shifted(self, dt: float) -> Composite:
        """The same pulse, base and secondaries, ``dt`` seconds later.

        Parameters
        ----------
        dt : float
            Time shift (s).

        Returns
        -------
        Composite
            The shifted pulse.
        """
        return Composite(self.base.shifted(dt), tuple(s.shifted(dt) for s in self.secondaries))

    def scaled(self, factor: float) -> Composite:
        """The same pulse with the base and every secondary scaled by ``factor``.

        Parameters
        ----------
        factor : float
            Multiplier of every deceleration (dimensionless).

        Returns
        -------
        Composite
            The scaled pulse, with the same timing.
        """
        return Composite(
            self.base.scaled(factor), tuple(s.scaled(factor) for s in self.secondaries)
        )

    def on(self, t0: float, t1: float) -> Pulse | None:
        """The parts that are non-zero somewhere on [t0, t1].

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Pulse or None
            The single such part, a :class:`Sequence` of several, or None if there are
            none.
        """
        parts = [p for p in (self.base, *self.secondaries) if p.on(t0, t1) is not None]
        if len(parts) <= 1:
            return parts[0] if parts else None
        return Sequence(tuple(parts))

    def secondary_window(self, index: int = 0) -> tuple[float, float]:
        """Earliest and latest start of a secondary that keep it on the base pulse.

        Parameters
        ----------
        index : int
            Which secondary pulse (counting from 0).

        Returns
        -------
        earliest, latest : float
            The start of the base pulse, and the latest start (s) at which the secondary
            still ends on the base pulse (no earlier than the first).
        """
        s = self.secondaries[index]
        return self.base.start, max(self.base.start, self.base.end - s.width)

    def max_step(self) -> float:
        """The smallest of the parts' largest integrator steps.

        Returns
        -------
        float
            The step (s).
        """
        return min([self.base.max_step()] + [s.max_step() for s in self.secondaries])


@dataclass(frozen=True)
class Sequence(Pulse):
    """Several decelerations in turn: each pulse shifted to start ``gap`` after the last ends.

    Table I's *second deceleration* follows the first in one simulation, so the seat's
    permanent set and residual strength carry over.  :func:`sequence` places the pulses;
    the class sums them as given.

    Parameters
    ----------
    pulses : tuple of Pulse
        The pulses, at their absolute start times; at least one.
    """

    pulses: tuple[Pulse, ...]

    def __post_init__(self):
        if not self.pulses:
            raise ValueError("pulse sequence: at least one pulse is needed")

    # A read-only property in place of the base class's attribute: the start follows parts.
    @property
    def start(self) -> float:  # type: ignore[override]
        """Start of the first pulse (s)."""
        return self.pulses[0].start

    def evaluate(self, t, ops=EXACT):
        """The sum of the pulses' decelerations.

        Parameters
        ----------
        t : float, numpy.ndarray or casadi.SX/MX
            Absolute time (s).
        ops : object
            A back-end of :mod:`seatopt.physics.backend` (default ``EXACT``).

        Returns
        -------
        float, numpy.ndarray or casadi.SX/MX
            a(t) in m/s², of the kind of ``t``.
        """
        total = self.pulses[0].evaluate(t, ops)
        for p in self.pulses[1:]:
            total = total + p.evaluate(t, ops)
        return total

    @property
    def duration(self) -> float:
        """Latest end of the pulses (s)."""
        return max(p.end for p in self.pulses)

    @property
    def delta_v(self) -> float:
        """Total velocity change, the sum of the pulses' (m/s)."""
        return sum(p.delta_v for p in self.pulses)

    @property
    def peak(self) -> float:
        """Largest of the pulses' peaks (m/s²): the sum's peak while they do not overlap."""
        return max(p.peak for p in self.pulses)

    def corners(self) -> list[float]:
        """Every corner of every pulse.

        Returns
        -------
        list of float
            The corner times (s), sorted, without repeats.
        """
        return sorted({c for p in self.pulses for c in p.corners()})

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """The sum of the pulses' closed forms on [t0, t1].

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            The summed :data:`~.base.Form`; None if any pulse has none there.
        """
        return _add_forms(p.closed_form(t0, t1) for p in self.pulses)

    def shifted(self, dt: float) -> Sequence:
        """The same sequence, every pulse ``dt`` seconds later.

        Parameters
        ----------
        dt : float
            Time shift (s).

        Returns
        -------
        Sequence
            The shifted sequence.
        """
        return Sequence(tuple(p.shifted(dt) for p in self.pulses))

    def on(self, t0: float, t1: float) -> Pulse | None:
        """The pulses, each reduced by its own ``on``, that are non-zero on [t0, t1].

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Pulse or None
            The single such pulse, a :class:`Sequence` of several, or None if there are
            none.
        """
        parts = [q for q in (p.on(t0, t1) for p in self.pulses) if q is not None]
        if len(parts) <= 1:
            return parts[0] if parts else None
        return Sequence(tuple(parts))

    def scaled(self, factor: float) -> Sequence:
        """The same sequence with every pulse scaled by ``factor``.

        Parameters
        ----------
        factor : float
            Multiplier of every deceleration (dimensionless).

        Returns
        -------
        Sequence
            The scaled sequence, with the same timing.
        """
        return Sequence(tuple(p.scaled(factor) for p in self.pulses))

    def max_step(self) -> float:
        """The smallest of the pulses' largest integrator steps.

        Returns
        -------
        float
            The step (s).
        """
        return min(p.max_step() for p in self.pulses)


def composite(base: Pulse, *secondaries: HalfSine) -> Composite:
    """A base pulse with secondary half-sines superimposed (Fig. 10).

    Parameters
    ----------
    base : Pulse
        The base pulse, e.g. from :func:`~.shapes.trapezoid` or :func:`~.shapes.half_sine`.
    *secondaries : HalfSine
        The secondary half-sine pulses, at their absolute start times.

    Returns
    -------
    Composite
        The sum of the base and the secondaries.

    Raises
    ------
    TypeError
        If a secondary is not a :class:`~.shapes.HalfSine`.
    """
    for s in secondaries:
        if not isinstance(s, HalfSine):
            raise TypeError("composite pulse: secondary pulses must be half-sines")
    return Composite(base, tuple(secondaries))


def sequence(*pulses: Pulse, gap: Any = 0.5) -> Sequence:
    """Pulses in turn, each starting ``gap`` (default 0.5 s) after the previous one ends.

    Parameters
    ----------
    *pulses : Pulse
        The decelerations in order; the first keeps its start, the others are shifted.
    gap : float or str
        Time from the end of one pulse to the start of the next (s), non-negative.

    Returns
    -------
    Sequence
        The placed pulses, in one simulation's time.
    """
    gap_s = parse(gap, "time", "gap")
    _non_negative(gap_s, "gap", "pulse sequence")
    placed: list[Pulse] = []
    t_end = 0.0
    for i, p in enumerate(pulses):
        q = p if i == 0 else p.shifted(t_end + gap_s - p.start)
        placed.append(q)
        t_end = q.end
    return Sequence(tuple(placed))
