"""Crash deceleration pulses: shapes, composites and measured records.

NACA Report 1332 models a crash pulse as a *base pulse* (a half-sine, or a trapezoid with a
rise, a dwell and a decay, Fig. 10) on which shorter *secondary* half-sine pulses are
superimposed at any time.  Every pulse here is a floor deceleration a(t) in m/s² (positive
decelerates the floor along the load axis), zero outside its support, and

- evaluates on numpy arrays, floats and CasADi expressions from one definition
  (``pulse(t)``; ``pulse.evaluate(t, ops)`` with a :mod:`seatopt.physics.backend` back-end);
- knows its ``peak`` (m/s²), ``duration`` (s, end of support) and ``delta_v`` (m/s, the
  exact integral of a(t), Eq. 6a for a half-sine);
- lists its ``corners()``: the times where a(t) or its slope jumps, where the exact
  simulator restarts its integrator.

Magnitudes given as strings are parsed by :func:`seatopt.units.parse` ("18 g", "0.03 s").
"""

from __future__ import annotations

import bisect
import math
import re
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from ..backend import EXACT, is_symbolic
from ..units import G0, parse, read_csv

__all__ = [
    "Pulse",
    "HalfSine",
    "Trapezoid",
    "Triangle",
    "Composite",
    "Sequence",
    "Record",
    "half_sine",
    "trapezoid",
    "triangle",
    "composite",
    "sequence",
    "from_csv",
    "check_samples",
    "RISE_SHAPES",
    "Form",
]

RISE_SHAPES = ("linear", "cycloidal", "haversine")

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


def _rise_form(shape: str, amplitude: float, alpha: float, beta: float) -> Form:
    """A·r(u) with u = α·t + β in closed form (r of :func:`_rise`)."""
    a = amplitude
    if shape == "linear":
        return a * beta, a * alpha, ()
    if shape == "cycloidal":  # A·u − A/(2π)·sin(2πu)
        two_pi = 2.0 * math.pi
        return a * beta, a * alpha, ((-a / two_pi, two_pi * alpha, two_pi * beta),)
    # haversine: A/2 − (A/2)·cos(πu) = A/2 − (A/2)·sin(πu + π/2)
    return 0.5 * a, 0.0, ((-0.5 * a, math.pi * alpha, math.pi * beta + 0.5 * math.pi),)


def _positive(value: float, name: str, what: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ValueError(f"{what}: {name} must be positive and finite, got {value!r}")


def _non_negative(value: float, name: str, what: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
        raise ValueError(f"{what}: {name} must be non-negative and finite, got {value!r}")


class Pulse:
    """Base class of floor deceleration pulses (all quantities SI)."""

    start: float = 0.0

    def evaluate(self, t, ops=EXACT):
        """Deceleration a(t) in m/s², with the primitives of back-end ``ops``."""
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
        raise NotImplementedError

    @property
    def delta_v(self) -> float:
        raise NotImplementedError

    @property
    def peak(self) -> float:
        raise NotImplementedError

    def corners(self) -> list[float]:
        raise NotImplementedError

    def shifted(self, dt: float) -> Pulse:
        """The same pulse, ``dt`` seconds later."""
        return replace(self, start=self.start + dt)

    def scaled(self, factor: float) -> Pulse:
        """The same pulse with every magnitude multiplied by ``factor`` (same timing)."""
        raise NotImplementedError

    def max_step(self) -> float:
        """Largest integrator step that resolves the pulse's shape (s)."""
        return math.inf

    def on(self, t0: float, t1: float) -> Pulse | None:
        """A pulse equal to this one on [t0, t1] (None if zero there), cheaper to evaluate:
        the parts of a sum whose support misses the interval are dropped."""
        return self if self.start < t1 and self.end > t0 else None

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """a(t) on [t0, t1] as c0 + c1·t + Σ A·sin(Ω·t + φ) (a :data:`Form`), or None.

        None when [t0, t1] reaches over one of the pulse's corners, or when the pulse has no
        such form there.  The exact simulator integrates a segment between corners in
        closed form when it has one, numerically otherwise.
        """
        return None


@dataclass(frozen=True)
class HalfSine(Pulse):
    """Half-sine pulse a(t) = A·sin(π(t − t₀)/T) on [t₀, t₀ + T].

    Its frequency in the report's sense is f_a = 1/(2T) and its velocity change is
    ΔV = 2AT/π (Eq. 6a) = A/(π f_a) (Eq. 6b).
    """

    amplitude: float
    width: float
    start: float = 0.0

    def __post_init__(self):
        _positive(self.amplitude, "peak", "half-sine pulse")
        _positive(self.width, "duration", "half-sine pulse")
        _non_negative(self.start, "start", "half-sine pulse")

    def evaluate(self, t, ops=EXACT):
        t0 = self.start
        phase = math.pi * (t - t0) / self.width
        return ops.where(ops.inside(t, t0, t0 + self.width), self.amplitude * ops.sin(phase), 0.0)

    @property
    def duration(self) -> float:
        return self.start + self.width

    @property
    def frequency(self) -> float:
        """f_a = 1/(2T), the report's pulse frequency (Hz)."""
        return 0.5 / self.width

    @property
    def delta_v(self) -> float:
        return 2.0 * self.amplitude * self.width / math.pi

    @property
    def peak(self) -> float:
        return self.amplitude

    def corners(self) -> list[float]:
        return [self.start, self.end]

    def closed_form(self, t0: float, t1: float) -> Form | None:
        omega = math.pi / self.width
        form = (0.0, 0.0, ((self.amplitude, omega, -omega * self.start),))
        return _pick_form(t0, t1, [self.start, self.end], [form])

    def scaled(self, factor: float) -> HalfSine:
        return replace(self, amplitude=self.amplitude * factor)


def _rise(u, shape: str, ops):
    """Normalised rise r(u), u ∈ [0, 1]: 0 → 1; every shape has ∫₀¹ r du = 1/2."""
    if shape == "linear":
        return u
    if shape == "cycloidal":  # Fig. 11b: u − sin(2πu)/(2π)
        return u - ops.sin(2.0 * math.pi * u) / (2.0 * math.pi)
    return 0.5 * (1.0 - ops.cos(math.pi * u))  # haversine


@dataclass(frozen=True)
class Trapezoid(Pulse):
    """Base pulse of Fig. 10: a rise of time τ, a dwell at the peak A, and a decay.

    The rise shape is ``"linear"``, ``"cycloidal"`` (Fig. 11b, r = u − sin 2πu / 2π) or
    ``"haversine"`` (r = (1 − cos πu)/2); the decay mirrors it.  All three rise shapes
    enclose half the rectangle, so ΔV = A·(dwell + (rise + decay)/2) exactly.
    """

    amplitude: float
    rise: float
    dwell: float
    decay: float
    shape: str = "linear"
    start: float = 0.0

    def __post_init__(self):
        _positive(self.amplitude, "peak", "trapezoid pulse")
        _positive(self.rise, "rise time", "trapezoid pulse")
        _non_negative(self.dwell, "dwell", "trapezoid pulse")
        _positive(self.decay, "decay time", "trapezoid pulse")
        _non_negative(self.start, "start", "trapezoid pulse")
        if self.shape not in RISE_SHAPES:
            raise ValueError(
                f"trapezoid pulse: shape must be one of {RISE_SHAPES}, got {self.shape!r}"
            )

    def evaluate(self, t, ops=EXACT):
        t0 = self.start
        t1 = t0 + self.rise
        t2 = t1 + self.dwell
        t3 = t2 + self.decay
        up = _rise((t - t0) / self.rise, self.shape, ops)
        down = _rise((t3 - t) / self.decay, self.shape, ops)
        inner = ops.where(ops.inside(t, t0, t1), up, ops.where(t <= t2, 1.0, down))
        return ops.where(ops.inside(t, t0, t3), self.amplitude * inner, 0.0)

    @property
    def duration(self) -> float:
        return self.start + self.rise + self.dwell + self.decay

    @property
    def delta_v(self) -> float:
        return self.amplitude * (self.dwell + 0.5 * (self.rise + self.decay))

    @property
    def peak(self) -> float:
        return self.amplitude

    def corners(self) -> list[float]:
        t1 = self.start + self.rise
        return [self.start, t1, t1 + self.dwell, self.end]

    def closed_form(self, t0: float, t1: float) -> Form | None:
        edges = self.corners()
        a, t3 = self.amplitude, self.end
        forms = [
            _rise_form(self.shape, a, 1.0 / self.rise, -self.start / self.rise),
            (a, 0.0, ()),
            _rise_form(self.shape, a, -1.0 / self.decay, t3 / self.decay),
        ]
        return _pick_form(t0, t1, edges, forms)

    def scaled(self, factor: float) -> Trapezoid:
        return replace(self, amplitude=self.amplitude * factor)


@dataclass(frozen=True)
class Triangle(Pulse):
    """Triangular pulse: linear rise to A at t₀ + rise, linear fall to zero at the end.

    AC 25.562-1B's ideal dynamic-test pulse; ΔV = A·duration/2.
    """

    amplitude: float
    rise: float
    width: float
    start: float = 0.0

    def __post_init__(self):
        _positive(self.amplitude, "peak", "triangle pulse")
        _positive(self.rise, "rise time", "triangle pulse")
        _positive(self.width, "duration", "triangle pulse")
        _non_negative(self.start, "start", "triangle pulse")
        if self.rise > self.width:
            raise ValueError(
                f"triangle pulse: rise time {self.rise:g} s exceeds its duration {self.width:g} s "
                "(duration = 2·ΔV/peak)"
            )

    def evaluate(self, t, ops=EXACT):
        tp = self.start + self.rise
        fall = self.width - self.rise
        up = (t - self.start) / self.rise
        down = (self.end - t) / fall if fall > 0 else 0.0 * t
        inner = ops.where(t <= tp, up, down)
        return ops.where(ops.inside(t, self.start, self.end), self.amplitude * inner, 0.0)

    @property
    def duration(self) -> float:
        return self.start + self.width

    @property
    def delta_v(self) -> float:
        return 0.5 * self.amplitude * self.width

    @property
    def peak(self) -> float:
        return self.amplitude

    def corners(self) -> list[float]:
        return [self.start, self.start + self.rise, self.end]

    def closed_form(self, t0: float, t1: float) -> Form | None:
        a, tp, fall = self.amplitude, self.start + self.rise, self.width - self.rise
        up = _rise_form("linear", a, 1.0 / self.rise, -self.start / self.rise)
        if fall <= 0.0:
            return _pick_form(t0, t1, [self.start, tp], [up])
        down = _rise_form("linear", a, -1.0 / fall, self.end / fall)
        return _pick_form(t0, t1, [self.start, tp, self.end], [up, down])

    def scaled(self, factor: float) -> Triangle:
        return replace(self, amplitude=self.amplitude * factor)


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

    @property
    def start(self) -> float:  # type: ignore[override]
        return min([self.base.start] + [s.start for s in self.secondaries])

    def evaluate(self, t, ops=EXACT):
        total = self.base.evaluate(t, ops)
        for s in self.secondaries:
            total = total + s.evaluate(t, ops)
        return total

    @property
    def duration(self) -> float:
        return max([self.base.end] + [s.end for s in self.secondaries])

    @property
    def delta_v(self) -> float:
        return self.base.delta_v + sum(s.delta_v for s in self.secondaries)

    @cached_property
    def peak(self) -> float:
        return _numeric_peak(self)

    def corners(self) -> list[float]:
        out = list(self.base.corners())
        for s in self.secondaries:
            out += s.corners()
        return sorted(set(out))

    def closed_form(self, t0: float, t1: float) -> Form | None:
        return _add_forms(p.closed_form(t0, t1) for p in (self.base, *self.secondaries))

    def with_secondary_start(self, *starts: float) -> Composite:
        """The same pulse with its secondary pulses starting at ``starts`` (s)."""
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
        return Composite(self.base.shifted(dt), tuple(s.shifted(dt) for s in self.secondaries))

    def scaled(self, factor: float) -> Composite:
        return Composite(
            self.base.scaled(factor), tuple(s.scaled(factor) for s in self.secondaries)
        )

    def on(self, t0: float, t1: float) -> Pulse | None:
        parts = [p for p in (self.base, *self.secondaries) if p.on(t0, t1) is not None]
        if len(parts) <= 1:
            return parts[0] if parts else None
        return Sequence(tuple(parts))

    def secondary_window(self, index: int = 0) -> tuple[float, float]:
        """Earliest and latest start of secondary ``index`` that keeps it on the base pulse."""
        s = self.secondaries[index]
        return self.base.start, max(self.base.start, self.base.end - s.width)

    def max_step(self) -> float:
        return min([self.base.max_step()] + [s.max_step() for s in self.secondaries])


@dataclass(frozen=True)
class Sequence(Pulse):
    """Several decelerations in turn: each pulse shifted to start ``gap`` after the last ends.

    Table I's *second deceleration* follows the first in one simulation, so the seat's
    permanent set and residual strength carry over.
    """

    pulses: tuple[Pulse, ...]

    def __post_init__(self):
        if not self.pulses:
            raise ValueError("pulse sequence: at least one pulse is needed")

    @property
    def start(self) -> float:  # type: ignore[override]
        return self.pulses[0].start

    def evaluate(self, t, ops=EXACT):
        total = self.pulses[0].evaluate(t, ops)
        for p in self.pulses[1:]:
            total = total + p.evaluate(t, ops)
        return total

    @property
    def duration(self) -> float:
        return max(p.end for p in self.pulses)

    @property
    def delta_v(self) -> float:
        return sum(p.delta_v for p in self.pulses)

    @property
    def peak(self) -> float:
        return max(p.peak for p in self.pulses)

    def corners(self) -> list[float]:
        return sorted({c for p in self.pulses for c in p.corners()})

    def closed_form(self, t0: float, t1: float) -> Form | None:
        return _add_forms(p.closed_form(t0, t1) for p in self.pulses)

    def shifted(self, dt: float) -> Sequence:
        return Sequence(tuple(p.shifted(dt) for p in self.pulses))

    def on(self, t0: float, t1: float) -> Pulse | None:
        parts = [q for q in (p.on(t0, t1) for p in self.pulses) if q is not None]
        if len(parts) <= 1:
            return parts[0] if parts else None
        return Sequence(tuple(parts))

    def scaled(self, factor: float) -> Sequence:
        return Sequence(tuple(p.scaled(factor) for p in self.pulses))

    def max_step(self) -> float:
        return min(p.max_step() for p in self.pulses)


@dataclass(frozen=True, eq=False)
class Record(Pulse):
    """A measured (or tabulated) deceleration, linearly interpolated, zero outside.

    numpy evaluation uses ``np.interp``; CasADi evaluation a linear ``interpolant`` of the
    same samples (the same piecewise-linear function).
    """

    time: np.ndarray
    values: np.ndarray
    name: str = "record"
    start: float = 0.0

    def __post_init__(self):
        t = np.asarray(self.time, dtype=float)
        a = np.asarray(self.values, dtype=float)
        check_samples(t, a, self.name)
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "values", a)

    def evaluate(self, t, ops=EXACT):
        tt = self.time + self.start
        if is_symbolic(t):
            import casadi as ca

            grid = np.concatenate([[tt[0] - 1.0], tt, [tt[-1] + 1.0]])
            vals = np.concatenate([[0.0], self.values, [0.0]])
            # Fix: CasADi accepts only identifier-like function names; a record read from a
            # file is named by its path ("/data/run 3.csv"), which made interpolant() raise.
            fname = "record_" + "_".join(re.findall(r"[A-Za-z0-9]+", self.name))
            f = ca.interpolant(fname, "linear", [grid], vals)
            return ops.where(ops.inside(t, tt[0], tt[-1]), f(t), 0.0)
        if isinstance(t, float):
            return float(np.interp(t, tt, self.values, left=0.0, right=0.0))
        return np.interp(t, tt, self.values, left=0.0, right=0.0)

    @property
    def duration(self) -> float:
        return float(self.time[-1] + self.start)

    @property
    def delta_v(self) -> float:
        return float(np.trapezoid(self.values, self.time))

    @property
    def peak(self) -> float:
        return float(np.max(self.values))

    # A short record (a tabulated shape) is piecewise linear with a few kinks: every sample
    # is a corner.  A long measured record has a kink at every sample; restarting the
    # integrator at each would cost more than stepping at the typical sample spacing.
    _ALL_CORNERS = 256

    def corners(self) -> list[float]:
        if self.time.size <= self._ALL_CORNERS:
            return [float(t) for t in self.time + self.start]
        return [float(self.time[0] + self.start), self.duration]

    def max_step(self) -> float:
        if self.time.size <= self._ALL_CORNERS:
            return math.inf
        return float(np.median(np.diff(self.time)))

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """The linear interpolant on [t0, t1] if it lies within one sample interval."""
        tt = self.time + self.start
        tm = 0.5 * (t0 + t1)
        if tm <= tt[0] or tm >= tt[-1]:
            return _pick_form(t0, t1, [float(tt[0]), float(tt[-1])], [ZERO_FORM])
        i = int(np.searchsorted(tt, tm, side="right")) - 1
        lo, hi = float(tt[i]), float(tt[i + 1])
        slope = (float(self.values[i + 1]) - float(self.values[i])) / (hi - lo)
        form = (float(self.values[i]) - slope * lo, slope, ())
        return _pick_form(t0, t1, [lo, hi], [form])

    def scaled(self, factor: float) -> Record:
        return Record(self.time, self.values * factor, self.name, self.start)


def check_samples(t: np.ndarray, a: np.ndarray, where: str, min_samples: int = 2) -> None:
    """Validate a sampled record: 1-D, equal lengths, enough samples, finite, time strictly
    increasing.  Raises ValueError naming ``where`` and the rule."""
    if t.ndim != 1 or a.ndim != 1 or t.size != a.size:
        raise ValueError(f"{where}: time and deceleration must be 1-D arrays of equal length")
    if t.size < min_samples:
        raise ValueError(
            f"{where}: too few samples: at least {min_samples} samples are needed, got {t.size}"
        )
    for arr, label in ((t, "time"), (a, "deceleration")):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise ValueError(
                f"{where}: {label} sample {bad[0]} (counting from 0) is not a finite number "
                "(NaN or inf)"
            )
    steps = np.flatnonzero(np.diff(t) <= 0)
    if steps.size:
        i = int(steps[0])
        raise ValueError(
            f"{where}: time must increase strictly, but sample {i + 1} ({t[i + 1]:g} s) "
            f"does not exceed sample {i} ({t[i]:g} s) (counting from 0)"
        )


# --------------------------------------------------------------------------- factories


def half_sine(peak: Any, duration: Any, start: Any = 0.0) -> HalfSine:
    """Half-sine pulse of peak ``peak`` and duration ``duration`` (Eq. 6a)."""
    return HalfSine(
        parse(peak, "acceleration", "peak"),
        parse(duration, "time", "duration"),
        parse(start, "time", "start"),
    )


def trapezoid(
    peak: Any,
    rise: Any,
    dwell: Any,
    decay: Any = None,
    shape: str = "linear",
    start: Any = 0.0,
) -> Trapezoid:
    """Trapezoid base pulse (Fig. 10); the decay equals the rise unless given."""
    rise_s = parse(rise, "time", "rise")
    return Trapezoid(
        parse(peak, "acceleration", "peak"),
        rise_s,
        parse(dwell, "time", "dwell"),
        rise_s if decay is None else parse(decay, "time", "decay"),
        shape,
        parse(start, "time", "start"),
    )


def trapezoid_of_duration(peak: Any, rise: Any, duration: Any, shape: str = "linear") -> Trapezoid:
    """Trapezoid given its total duration, with decay = rise (Table I's convention)."""
    tau = parse(rise, "time", "rise")
    total = parse(duration, "time", "duration")
    _positive(tau, "rise time", "trapezoid pulse")
    # Fix: a non-positive duration was reported as "rise and decay exceed its duration".
    _positive(total, "duration", "trapezoid pulse")
    if 2.0 * tau > total:
        raise ValueError(
            f"trapezoid pulse: rise and decay ({tau:g} s each) exceed its duration {total:g} s"
        )
    return Trapezoid(parse(peak, "acceleration", "peak"), tau, total - 2.0 * tau, tau, shape)


def triangle(peak: Any, rise: Any, delta_v: Any, start: Any = 0.0) -> Triangle:
    """Triangle of given peak, rise time and velocity change: duration = 2·ΔV/peak."""
    a = parse(peak, "acceleration", "peak")
    dv = parse(delta_v, "velocity", "delta_v")
    _positive(a, "peak", "triangle pulse")
    _positive(dv, "velocity change", "triangle pulse")
    return Triangle(a, parse(rise, "time", "rise"), 2.0 * dv / a, parse(start, "time", "start"))


def composite(base: Pulse, *secondaries: HalfSine) -> Composite:
    """A base pulse with secondary half-sines superimposed (Fig. 10)."""
    for s in secondaries:
        if not isinstance(s, HalfSine):
            raise TypeError("composite pulse: secondary pulses must be half-sines")
    return Composite(base, tuple(secondaries))


def sequence(*pulses: Pulse, gap: Any = 0.5) -> Sequence:
    """Pulses in turn, each starting ``gap`` (default 0.5 s) after the previous one ends."""
    gap_s = parse(gap, "time", "gap")
    _non_negative(gap_s, "gap", "pulse sequence")
    placed: list[Pulse] = []
    t_end = 0.0
    for i, p in enumerate(pulses):
        q = p if i == 0 else p.shifted(t_end + gap_s - p.start)
        placed.append(q)
        t_end = q.end
    return Sequence(tuple(placed))


# --------------------------------------------------------------------------- CSV records


def from_csv(path: str | Path, g: float = G0, name: str | None = None) -> Record:
    """Read a measured deceleration record from a CSV file.

    The first row is a header with units in parentheses or brackets; the first column whose
    unit is a time is the time, the first whose unit is an acceleration the deceleration,
    e.g. ``time (ms), deceleration (g)``.  Samples are linearly interpolated.

    Raises
    ------
    ValueError
        Naming the file, the row or column and the rule broken: an empty file, a header
        without units, a cell that is not a number, NaN, too few samples, or a time column
        that does not increase strictly.
    """
    t, a = read_csv(path, ("time", "acceleration"), g=g)
    return Record(t, a, name=name or str(path))
