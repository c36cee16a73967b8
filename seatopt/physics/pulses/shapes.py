"""The elementary pulse shapes: half-sine, trapezoid (Fig. 10) and triangle.

NACA Report 1332 models a crash pulse as a *base pulse* (a half-sine, or a trapezoid with a
rise, a dwell and a decay, Fig. 10) on which shorter *secondary* half-sine pulses are
superimposed (:mod:`.sums`); the regulations' test pulse is a triangle.  Each shape here is a
:class:`~.base.Pulse`: a floor deceleration a(t) in m/s², zero outside its support, that

- evaluates on numpy arrays, floats and CasADi expressions from one definition
  (``pulse(t)``; ``pulse.evaluate(t, ops)`` with a :mod:`seatopt.physics.backend` back-end);
- knows its ``peak`` (m/s²), ``duration`` (s, end of support) and ``delta_v`` (m/s, the
  exact integral of a(t), Eq. 6a for a half-sine);
- lists its ``corners()``: the times where a(t) or its slope jumps, where the exact
  simulator restarts its integrator, and its closed form between them.

The factories (:func:`half_sine`, :func:`trapezoid`, ...) take magnitudes as numbers (SI) or
strings parsed by :func:`seatopt.units.parse` ("18 g", "0.03 s").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from ..backend import EXACT
from ..units import parse
from .base import Form, Pulse, _non_negative, _pick_form, _positive

__all__ = [
    "HalfSine",
    "Trapezoid",
    "Triangle",
    "half_sine",
    "trapezoid",
    "trapezoid_of_duration",
    "triangle",
    "RISE_SHAPES",
]

RISE_SHAPES = ("linear", "cycloidal", "haversine")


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


@dataclass(frozen=True)
class HalfSine(Pulse):
    """Half-sine pulse a(t) = A·sin(π(t − t₀)/T) on [t₀, t₀ + T].

    Its frequency in the report's sense is f_a = 1/(2T) and its velocity change is
    ΔV = 2AT/π (Eq. 6a) = A/(π f_a) (Eq. 6b).

    Parameters
    ----------
    amplitude : float
        Peak deceleration A (m/s²), positive.
    width : float
        Duration T of the half-sine (s), positive.
    start : float
        Start time t₀ (s), non-negative.
    """

    amplitude: float
    width: float
    start: float = 0.0

    def __post_init__(self):
        _positive(self.amplitude, "peak", "half-sine pulse")
        _positive(self.width, "duration", "half-sine pulse")
        _non_negative(self.start, "start", "half-sine pulse")

    def evaluate(self, t, ops=EXACT):
        """A·sin(π(t − t₀)/T) on [t₀, t₀ + T], zero outside.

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
        t0 = self.start
        phase = math.pi * (t - t0) / self.width
        return ops.where(ops.inside(t, t0, t0 + self.width), self.amplitude * ops.sin(phase), 0.0)

    @property
    def duration(self) -> float:
        """End of the half-sine, t₀ + T (s)."""
        return self.start + self.width

    @property
    def frequency(self) -> float:
        """f_a = 1/(2T), the report's pulse frequency (Hz)."""
        return 0.5 / self.width

    @property
    def delta_v(self) -> float:
        """ΔV = 2AT/π (m/s), Eq. 6a."""
        return 2.0 * self.amplitude * self.width / math.pi

    @property
    def peak(self) -> float:
        """The amplitude A (m/s²), reached at t₀ + T/2."""
        return self.amplitude

    def corners(self) -> list[float]:
        """Start and end, where the slope of a(t) jumps.

        Returns
        -------
        list of float
            [t₀, t₀ + T] (s).
        """
        return [self.start, self.end]

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """a(t) on [t0, t1] as a :data:`~.base.Form`: one sine term, or zero outside.

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            (0, 0, ((A, π/T, −π t₀/T),)) inside the pulse, the zero form outside it; None if
            [t0, t1] reaches over the start or the end.
        """
        omega = math.pi / self.width
        form = (0.0, 0.0, ((self.amplitude, omega, -omega * self.start),))
        return _pick_form(t0, t1, [self.start, self.end], [form])

    def scaled(self, factor: float) -> HalfSine:
        """The same half-sine with amplitude ``factor``·A.

        Parameters
        ----------
        factor : float
            Multiplier of the amplitude (dimensionless).

        Returns
        -------
        HalfSine
            The scaled pulse, with the same start and width.
        """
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

    Parameters
    ----------
    amplitude : float
        Peak deceleration A during the dwell (m/s²), positive.
    rise : float
        Rise time τ from zero to A (s), positive.
    dwell : float
        Time at the peak (s), non-negative.
    decay : float
        Time from A back to zero (s), positive.
    shape : {"linear", "cycloidal", "haversine"}
        Shape of the rise and of the mirrored decay (:data:`RISE_SHAPES`).
    start : float
        Start time t₀ of the rise (s), non-negative.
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
        """A·r((t − t₀)/τ) on the rise, A on the dwell, the mirrored decay, zero outside.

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
        """End of the decay, t₀ + rise + dwell + decay (s)."""
        return self.start + self.rise + self.dwell + self.decay

    @property
    def delta_v(self) -> float:
        """ΔV = A·(dwell + (rise + decay)/2) (m/s), for every rise shape."""
        return self.amplitude * (self.dwell + 0.5 * (self.rise + self.decay))

    @property
    def peak(self) -> float:
        """The dwell's deceleration A (m/s²)."""
        return self.amplitude

    def corners(self) -> list[float]:
        """Start, end of rise, end of dwell and end of decay.

        Returns
        -------
        list of float
            The four corner times (s); the middle two coincide for a zero dwell.
        """
        t1 = self.start + self.rise
        return [self.start, t1, t1 + self.dwell, self.end]

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """a(t) on [t0, t1] as a :data:`~.base.Form`: rise, dwell or decay, or zero outside.

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            The form of the one piece [t0, t1] lies on; None if it reaches over a corner.
        """
        edges = self.corners()
        a, t3 = self.amplitude, self.end
        forms = [
            _rise_form(self.shape, a, 1.0 / self.rise, -self.start / self.rise),
            (a, 0.0, ()),
            _rise_form(self.shape, a, -1.0 / self.decay, t3 / self.decay),
        ]
        return _pick_form(t0, t1, edges, forms)

    def scaled(self, factor: float) -> Trapezoid:
        """The same trapezoid with peak ``factor``·A.

        Parameters
        ----------
        factor : float
            Multiplier of the amplitude (dimensionless).

        Returns
        -------
        Trapezoid
            The scaled pulse, with the same timing and rise shape.
        """
        return replace(self, amplitude=self.amplitude * factor)


@dataclass(frozen=True)
class Triangle(Pulse):
    """Triangular pulse: linear rise to A at t₀ + rise, linear fall to zero at the end.

    AC 25.562-1B's ideal dynamic-test pulse; ΔV = A·duration/2.

    Parameters
    ----------
    amplitude : float
        Peak deceleration A (m/s²), positive.
    rise : float
        Time from the start to the peak (s), positive and at most ``width``.
    width : float
        Duration of the triangle (s), positive.
    start : float
        Start time t₀ (s), non-negative.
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
        """Linear rise from t₀ to A at t₀ + rise, linear fall to zero at the end.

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
        tp = self.start + self.rise
        fall = self.width - self.rise
        up = (t - self.start) / self.rise
        down = (self.end - t) / fall if fall > 0 else 0.0 * t
        inner = ops.where(t <= tp, up, down)
        return ops.where(ops.inside(t, self.start, self.end), self.amplitude * inner, 0.0)

    @property
    def duration(self) -> float:
        """End of the fall, t₀ + width (s)."""
        return self.start + self.width

    @property
    def delta_v(self) -> float:
        """ΔV = A·width/2 (m/s)."""
        return 0.5 * self.amplitude * self.width

    @property
    def peak(self) -> float:
        """The apex A (m/s²), reached at t₀ + rise."""
        return self.amplitude

    def corners(self) -> list[float]:
        """Start, apex and end.

        Returns
        -------
        list of float
            [t₀, t₀ + rise, t₀ + width] (s).
        """
        return [self.start, self.start + self.rise, self.end]

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """a(t) on [t0, t1] as a :data:`~.base.Form`: a line, or zero outside.

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            The rise's or the fall's line c0 + c1·t; None if [t0, t1] reaches over a
            corner.
        """
        a, tp, fall = self.amplitude, self.start + self.rise, self.width - self.rise
        up = _rise_form("linear", a, 1.0 / self.rise, -self.start / self.rise)
        if fall <= 0.0:
            return _pick_form(t0, t1, [self.start, tp], [up])
        down = _rise_form("linear", a, -1.0 / fall, self.end / fall)
        return _pick_form(t0, t1, [self.start, tp, self.end], [up, down])

    def scaled(self, factor: float) -> Triangle:
        """The same triangle with peak ``factor``·A.

        Parameters
        ----------
        factor : float
            Multiplier of the amplitude (dimensionless).

        Returns
        -------
        Triangle
            The scaled pulse, with the same timing.
        """
        return replace(self, amplitude=self.amplitude * factor)


# --------------------------------------------------------------------------- factories


def half_sine(peak: Any, duration: Any, start: Any = 0.0) -> HalfSine:
    """Half-sine pulse of given peak and duration (Eq. 6a).

    Parameters
    ----------
    peak : float or str
        Peak deceleration A (m/s², or a string such as ``"18 g"``).
    duration : float or str
        Duration T (s, or a string such as ``"100 ms"``).
    start : float or str
        Start time (s).

    Returns
    -------
    HalfSine
        The pulse, with ΔV = 2AT/π.

    Examples
    --------
    >>> p = half_sine("20 g", "0.1 s")
    >>> f"{p.delta_v:.3f} m/s"
    '12.486 m/s'
    """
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
    """Trapezoid base pulse (Fig. 10); the decay equals the rise unless given.

    Parameters
    ----------
    peak : float or str
        Deceleration A of the dwell (m/s², or a string such as ``"18 g"``).
    rise : float or str
        Rise time τ (s).
    dwell : float or str
        Time at the peak (s).
    decay : float or str, optional
        Decay time (s); default equal to ``rise``.
    shape : {"linear", "cycloidal", "haversine"}
        Shape of the rise and the mirrored decay.
    start : float or str
        Start time (s).

    Returns
    -------
    Trapezoid
        The pulse, with ΔV = A·(dwell + (rise + decay)/2).
    """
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
    """Trapezoid given its total duration, with decay = rise (Table I's convention).

    Parameters
    ----------
    peak : float or str
        Deceleration A of the dwell (m/s², or a string such as ``"18 g"``).
    rise : float or str
        Rise time τ, and decay time (s).
    duration : float or str
        Total duration (s), at least 2τ; the dwell is the rest.
    shape : {"linear", "cycloidal", "haversine"}
        Shape of the rise and the mirrored decay.

    Returns
    -------
    Trapezoid
        The pulse, starting at t = 0 with dwell ``duration`` − 2τ.

    Raises
    ------
    ValueError
        If the rise time or duration is not positive, or the rise and decay exceed the
        duration.
    """
    tau = parse(rise, "time", "rise")
    total = parse(duration, "time", "duration")
    _positive(tau, "rise time", "trapezoid pulse")
    # A non-positive duration is reported as such, not as a rise exceeding it.
    _positive(total, "duration", "trapezoid pulse")
    if 2.0 * tau > total:
        raise ValueError(
            f"trapezoid pulse: rise and decay ({tau:g} s each) exceed its duration {total:g} s"
        )
    return Trapezoid(parse(peak, "acceleration", "peak"), tau, total - 2.0 * tau, tau, shape)


def triangle(peak: Any, rise: Any, delta_v: Any, start: Any = 0.0) -> Triangle:
    """Triangle of given peak, rise time and velocity change: duration = 2·ΔV/peak.

    Parameters
    ----------
    peak : float or str
        Apex deceleration A (m/s², or a string such as ``"16 g"``).
    rise : float or str
        Time from the start to the apex (s), at most the duration.
    delta_v : float or str
        Velocity change ΔV (m/s, or a string such as ``"44 ft/s"``).
    start : float or str
        Start time (s).

    Returns
    -------
    Triangle
        The pulse, of duration 2·ΔV/A.
    """
    a = parse(peak, "acceleration", "peak")
    dv = parse(delta_v, "velocity", "delta_v")
    _positive(a, "peak", "triangle pulse")
    _positive(dv, "velocity change", "triangle pulse")
    return Triangle(a, parse(rise, "time", "rise"), 2.0 * dv / a, parse(start, "time", "start"))
