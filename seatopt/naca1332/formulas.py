"""The report's equations (4–8b), response ratios and the shock response spectrum.

Closed forms of NACA Report 1332 in consistent SI (the report writes them in feet, pounds
and g = 32 ft/s²; every function here is unit-agnostic as long as the inputs are
consistent, so the report's own units work too):

- Eqs. 4–5: natural frequency of the seat–passenger system, :func:`natural_frequency`,
  :func:`natural_frequency_from_strength` and its inverse :func:`design_distortion`.
- Eqs. 6a–6b: velocity change of a half-sine pulse, :func:`half_sine_delta_v`,
  :func:`half_sine_delta_v_from_frequency`, :func:`half_sine_frequency`.
- Eqs. 8a–8b: energy available to destroy the seat, :func:`destruction_energy_8a`,
  :func:`destruction_energy` (Eq. 8b as derived from 8a; the printed 8b has ``m/32`` where
  the derivation gives ``32/m``).
- Fig. 14: energy absorbed beyond the elastic limit of a measured force–deflection curve,
  :func:`post_elastic_energy` (and :func:`elastic_limit`), from :mod:`seatopt.physics.statics`.
- Figs. 6a and 11b: the ratio A_s,max/A_a,max of maximum seat (occupant) deceleration to
  maximum airplane deceleration of a linear seat, for any pulse, :func:`response_ratio`,
  and the closed form for a half-sine, :func:`half_sine_response_ratio`.
- :func:`srs`: the shock response spectrum (maximax absolute acceleration of a base-driven
  single-degree-of-freedom system) by the ramp-invariant digital filter of Smallwood (1981)
  and ISO 18431-4, vectorised over the natural frequencies, with the residual response
  after the pulse computed analytically.

The occupant deceleration of a linear seat is the absolute acceleration of a
single-degree-of-freedom oscillator on the floor: with the distortion x,

    ẍ + 2ζω ẋ + ω² x = a(t),      y = F/m = ω² x + 2ζω ẋ,

so the maximax of |y| over all time is the shock response spectrum of the floor pulse a.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..physics.pulses import Pulse, Record
from ..physics.seats import Elastic
from ..physics.simulate import simulate
from ..physics.statics import elastic_limit, force_deflection, post_elastic_energy
from ..physics.units import G0
from . import checks

__all__ = [
    "natural_frequency",
    "natural_frequency_from_strength",
    "design_distortion",
    "half_sine_delta_v",
    "half_sine_delta_v_from_frequency",
    "half_sine_frequency",
    "destruction_energy",
    "destruction_energy_8a",
    "elastic_limit",
    "force_deflection",
    "post_elastic_energy",
    "half_sine_response_ratio",
    "response_ratio",
    "srs",
    "SRS_KINDS",
]

SRS_KINDS = ("maximax", "primary", "residual")
"""Time frames of :func:`srs`: all time, during the samples, after the last sample."""

_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- Eqs. 4-5


def natural_frequency(stiffness: Any, mass: Any) -> float | np.ndarray:
    """Natural frequency of the seat–passenger system, Eq. 4.

    Parameters
    ----------
    stiffness : float or array_like
        Seat stiffness k = F_d/x_d (N/m).
    mass : float or array_like
        Passenger mass m (kg).

    Returns
    -------
    float or ndarray
        f_n = (1/2π)·√(k/m) (Hz).  The report writes Eq. 4 as (1/2π)√(k/(m/32)) with m in
        pounds, m/32 being the mass in slugs.
    """
    k = checks.positive(stiffness, "stiffness", "natural frequency (Eq. 4)")
    m = checks.positive(mass, "mass", "natural frequency (Eq. 4)")
    return checks.float_or_array(np.sqrt(k / m) / _TWO_PI)


def natural_frequency_from_strength(
    strength_g: Any, design_distortion: Any, g: float = G0
) -> float | np.ndarray:
    """Natural frequency from the seat strength and design distortion, Eq. 5.

    Parameters
    ----------
    strength_g : float or array_like
        Design strength A_s,d = F_d/m in g.
    design_distortion : float or array_like
        Distortion x_d at the design load (m; in ft with ``g=32``).
    g : float
        The value of g in the length unit of ``design_distortion`` per s² (9.80665 m/s²;
        the report uses 32 ft/s²).

    Returns
    -------
    float or ndarray
        f_n = (1/2π)·√(g·A_s,d/x_d) (Hz), the report's (1/2π)√(32 A_s,d/x_d) (Fig. 7).
    """
    a = checks.positive(strength_g, "strength", "natural frequency (Eq. 5)")
    x = checks.positive(design_distortion, "design distortion", "natural frequency (Eq. 5)")
    return checks.float_or_array(np.sqrt(g * a / x) / _TWO_PI)


def design_distortion(strength_g: Any, f_n: Any, g: float = G0) -> float | np.ndarray:
    """Design distortion for a strength and natural frequency, Eq. 5 inverted.

    Parameters
    ----------
    strength_g : float or array_like
        Design strength A_s,d in g.
    f_n : float or array_like
        Natural frequency (Hz).
    g : float
        The value of g (9.80665 m/s²; 32 ft/s² gives x_d in ft).

    Returns
    -------
    float or ndarray
        x_d = g·A_s,d/(2π f_n)².
    """
    a = checks.positive(strength_g, "strength", "design distortion (Eq. 5)")
    f = checks.positive(f_n, "natural frequency", "design distortion (Eq. 5)")
    return checks.float_or_array(g * a / (_TWO_PI * f) ** 2)


# --------------------------------------------------------------------------- Eqs. 6a-6b


def half_sine_delta_v(amplitude: Any, duration: Any) -> float | np.ndarray:
    """Velocity change of a half-sine deceleration pulse, Eq. 6a.

    Parameters
    ----------
    amplitude : float or array_like
        Pulse amplitude A_a (m/s²).
    duration : float or array_like
        Total pulse duration t (s).

    Returns
    -------
    float or ndarray
        ΔV = (2/π)·A_a·t (m/s).
    """
    a = checks.positive(amplitude, "amplitude", "half-sine velocity change (Eq. 6a)")
    t = checks.positive(duration, "duration", "half-sine velocity change (Eq. 6a)")
    return checks.float_or_array(2.0 / math.pi * a * t)


def half_sine_frequency(duration: Any) -> float | np.ndarray:
    """Frequency of a half-sine pulse in the report's sense, f_a = 1/(2t) (text of Eq. 6b).

    Parameters
    ----------
    duration : float or array_like
        Pulse duration t (s); the sine wave the half-sine is cut from has period 2t.

    Returns
    -------
    float or ndarray
        f_a (Hz).
    """
    t = checks.positive(duration, "duration", "half-sine frequency")
    return checks.float_or_array(0.5 / t)


def half_sine_delta_v_from_frequency(amplitude: Any, f_a: Any) -> float | np.ndarray:
    """Velocity change of a half-sine pulse from its frequency, Eq. 6b.

    Parameters
    ----------
    amplitude : float or array_like
        Pulse amplitude A_a (m/s²).
    f_a : float or array_like
        Pulse frequency f_a = 1/(2t) (Hz).

    Returns
    -------
    float or ndarray
        ΔV = A_a/(π f_a) (m/s).
    """
    a = checks.positive(amplitude, "amplitude", "half-sine velocity change (Eq. 6b)")
    f = checks.positive(f_a, "pulse frequency", "half-sine velocity change (Eq. 6b)")
    return checks.float_or_array(a / (math.pi * f))


# --------------------------------------------------------------------------- Eqs. 8a-8b


def destruction_energy_8a(stiffness: Any, x_max: Any, x_d: Any) -> float | np.ndarray:
    """Energy available to destroy the seat, Eq. 8a: E = E_max − E_d.

    Parameters
    ----------
    stiffness : float or array_like
        Seat stiffness k (N/m).
    x_max : float or array_like
        Distortion an elastic seat would reach, x_max = m A_s/k (m).
    x_d : float or array_like
        Distortion at the elastic limit (design distortion), x_d = m A_s,d/k (m).

    Returns
    -------
    float or ndarray
        E = ½·k·(x_max² − x_d²) (J), with Eq. 7's E_max = ½ k x_max²; zero when
        x_max ≤ x_d (the seat stays elastic).
    """
    k = checks.positive(stiffness, "stiffness", "destruction energy (Eq. 8a)")
    xm = np.asarray(x_max, dtype=float)
    xd = checks.positive(x_d, "design distortion", "destruction energy (Eq. 8a)")
    e = 0.5 * k * (xm * xm - xd * xd)
    return checks.float_or_array(np.where(xm > xd, e, 0.0))


def destruction_energy(
    strength: Any, f_n: Any, mass: Any, A_s: Any, A_sd: Any
) -> float | np.ndarray:
    """Energy available to destroy the seat, Eq. 8b (as derived from Eq. 8a).

    Derivation from Eq. 8a, E = ½k(x_max² − x_d²): an elastic seat has k·x_max = m·A_s and
    k·x_d = m·A_s,d = F_d, and its natural frequency (Eq. 4) gives k = (2π f_n)²·m in
    consistent units (k = (2π f_n)²·m/32 with m in pounds).  Hence

        E = ½ (k x_d)²/k · [(x_max/x_d)² − 1] = ½ F_d²/(m (2π f_n)²) · [(A_s/A_s,d)² − 1].

    The report prints the factor as m/32 where this derivation gives 1/(m/32) = 32/m; the
    worked example (28 g seat, 11½ cps, 200 lb passenger, A_s = 48 g: "about 900 ft-lb")
    agrees with 32/m (about 930 ft-lb) and not with m/32 (about 36,000 ft-lb).

    Parameters
    ----------
    strength : float or array_like
        Design strength F_d (N).
    f_n : float or array_like
        Seat natural frequency (Hz).
    mass : float or array_like
        Passenger mass m (kg).
    A_s : float or array_like
        Maximum seat deceleration an elastic seat would reach (any unit, as ``A_sd``).
    A_sd : float or array_like
        Design strength as a deceleration, F_d/m (same unit as ``A_s``).

    Returns
    -------
    float or ndarray
        E (J); zero when A_s ≤ A_s,d.
    """
    what = "destruction energy (Eq. 8b)"
    fd = checks.positive(strength, "strength", what)
    f = checks.positive(f_n, "natural frequency", what)
    m = checks.positive(mass, "mass", what)
    a_s = np.asarray(A_s, dtype=float)
    a_sd = checks.positive(A_sd, "design strength A_sd", what)
    ratio = a_s / a_sd
    e = 0.5 * fd * fd / (m * (_TWO_PI * f) ** 2) * (ratio * ratio - 1.0)
    return checks.float_or_array(np.where(a_s > a_sd, e, 0.0))


# --------------------------------------------------------------------------- Fig. 6a


def half_sine_response_ratio(ratio: Any) -> float | np.ndarray:
    """Maximax response ratio of an undamped linear seat to a half-sine pulse (Fig. 6a).

    The classical shock-spectrum closed form.  With the pulse a = A sin Ωt on [0, T]
    (Ω = π/T = 2π f_a), the seat ω = 2π f_n and r = f_n/f_a = ω/Ω, the occupant
    deceleration y = ω² x obeys ÿ + ω² y = ω² a.

    *Forced phase* (r ≠ 1): y = A r²/(r² − 1)·(sin Ωt − sin(ωt)/r).  Its stationary points
    satisfy cos Ωt = cos ωt, i.e. t = 2πn/(ω ± Ω); on the "+" family
    y = A sin(Ωt)·r/(r − 1) with Ωt = 2πn/(1 + r), inside the pulse for
    n ≤ (1 + r)/2, so the forced maximum is

        A·r/(r − 1)·max_n sin(2πn/(1 + r)),   n = 1 … ⌊(1 + r)/2⌋   (r > 1);

    the "−" family gives y = A sin(Ωt)/(1 + 1/r) < A, and for r < 1 there is no interior
    stationary point (the maximum is at the end, inside the residual bound below).  Every
    stationary value is ≥ 0, so the forced phase has no larger negative excursion.

    *Residual phase* (t > T): at t = T, y = −A r sin(πr)/(r² − 1) and
    ẏ/ω = −A (1 + cos πr)/(r² − 1), so the free vibration has the amplitude

        A·√(y² + (ẏ/ω)²) = A·2r|cos(πr/2)|/|r² − 1| = A·π r |sinc((r − 1)/2)|/(r + 1)

    (sinc x = sin πx/(πx); the second form has no 0/0 at r = 1).

    *r = 1*: y = (A/2)(sin ωt − ωt cos ωt) rises monotonically to πA/2 at t = T, equal to
    the residual amplitude's limit π/2.

    Parameters
    ----------
    ratio : float or array_like
        Frequency ratio r = f_n/f_a > 0.

    Returns
    -------
    float or ndarray
        A_s,max/A_a,max = max(forced maximum, residual amplitude).  It crosses 1 near
        r ≈ 0.535 and peaks at about 1.77 near r ≈ 1.6 (the report's Fig. 6a: "less than
        the airplane deceleration as long as the frequency ratio is less than 0.52", "nearly
        1.8 times").
    """
    r = checks.positive(ratio, "frequency ratio", "half-sine response ratio")
    residual = math.pi * r * np.abs(np.sinc(0.5 * (r - 1.0))) / (r + 1.0)
    n_max = np.floor(0.5 * (1.0 + r))
    best = np.zeros_like(r)
    for shift in (0.0, 1.0):  # n nearest to (1 + r)/4, where sin(2πn/(1 + r)) peaks
        n = np.clip(np.floor(0.25 * (1.0 + r)) + shift, 1.0, np.maximum(n_max, 1.0))
        # n = 1: r/(r − 1)·sin(π(r − 1)/(r + 1)) = π r/(r + 1)·sinc((r − 1)/(r + 1))
        one = math.pi * r / (r + 1.0) * np.sinc((r - 1.0) / (r + 1.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            other = r / (r - 1.0) * np.sin(_TWO_PI * n / (1.0 + r))
        value = np.where(n == 1.0, one, other)
        best = np.maximum(best, np.where((r > 1.0) & (n <= n_max), value, 0.0))
    return checks.float_or_array(np.maximum(best, residual))


# --------------------------------------------------------------------------- SRS


def _sample_pulse(pulse: Pulse, f_max: float, dt: float | None) -> tuple[np.ndarray, float]:
    """Uniform samples of a pulse over its support, and their step."""
    if dt is None and isinstance(pulse, Record):
        steps = np.diff(pulse.time)
        if np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
            return np.asarray(pulse.values, dtype=float), float(steps[0])
    t0, t1 = float(min(pulse.corners())), float(pulse.end)
    span = t1 - t0
    if dt is None:
        corners = np.unique(np.asarray(pulse.corners(), dtype=float))
        gaps = np.diff(corners)
        gaps = gaps[gaps > 1e-12 * max(span, 1.0)]
        dt = min(span / 2000.0, 1.0 / (20.0 * f_max), float(np.min(gaps, initial=span)) / 50.0)
    dt = float(checks.positive(dt, "dt", "shock response spectrum"))
    n = max(int(math.ceil(span / dt - 1e-9)), 1) + 1
    t = t0 + dt * np.arange(n)
    return np.asarray(pulse(t), dtype=float), dt


def _samples(signal: Any, f_max: float, dt: float | None) -> tuple[np.ndarray, float]:
    """Interpret the ``pulse_or_samples`` argument of :func:`srs`."""
    what = "shock response spectrum"
    if isinstance(signal, Pulse):
        return _sample_pulse(signal, f_max, dt)
    if isinstance(signal, tuple) and len(signal) == 2:
        t = np.asarray(signal[0], dtype=float)
        a = np.asarray(signal[1], dtype=float)
        if t.ndim != 1 or t.shape != a.shape:
            raise ValueError(f"{what}: time and acceleration must be 1-D of equal length")
        if t.size < 2:
            raise ValueError(f"{what}: at least 2 samples are needed, got {t.size}")
        steps = np.diff(t)
        if not (np.all(steps > 0) and np.allclose(steps, steps[0], rtol=1e-6, atol=0.0)):
            raise ValueError(f"{what}: time samples must be uniformly spaced and increasing")
        if dt is not None and not math.isclose(dt, steps[0], rel_tol=1e-6):
            raise ValueError(f"{what}: dt {dt!r} contradicts the time step {steps[0]:g} s")
        dt = float(np.mean(steps))
    else:
        a = np.asarray(signal, dtype=float)
        if dt is None:
            raise ValueError(f"{what}: dt must be given with an array of samples")
    if a.ndim != 1:
        raise ValueError(f"{what}: the samples must be a 1-D array, got shape {a.shape}")
    if a.size < 2:
        raise ValueError(f"{what}: at least 2 samples are needed, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: the samples must be finite numbers (NaN or inf found)")
    return a, float(checks.positive(dt, "dt", what))


class _Oscillators:
    """Ramp-invariant discretisation of ÿ-response oscillators at step h (arrays over f).

    The absolute-acceleration transfer function (2ζωs + ω²)/(s² + 2ζωs + ω²) divided by
    s² is 1/s² − 1/(s² + 2ζωs + ω²): the response to a unit ramp is
    t − e^{−σt} sin(ω_d t)/ω_d, so the response at sample n to a unit "hat" input at sample
    0 (the linear interpolation of a unit sample) is its second difference over h:

        h[0] = 1 − S/B,   h[n] = −Im[(p − 1)² p^{n−1}]/B  (n ≥ 1),

    with σ = ζω, ω_d = ω√(1 − ζ²), B = ω_d h, E = e^{−σh}, S = E sin B, p = E e^{iB}.
    Its z-transform is Smallwood's filter (b₀, b₁, b₂) = (1 − S/B, 2(S/B − E cos B),
    E² − S/B), (a₁, a₂) = (−2E cos B, E²) (ISO 18431-4).  Here it is written in modal
    form, h[n] = d₀δ[n] + 2 Re(c pⁿ), c = i(p − 1)²/(2Bp), d₀ = h[0] − 2 Re c, which is
    better conditioned than the direct form at low frequency (p → 1).
    """

    def __init__(self, frequencies: np.ndarray, zeta: float, h: float):
        self.frequencies = frequencies
        omega = _TWO_PI * frequencies
        self.h = h
        self.sigma = zeta * omega
        self.omega_d = omega * math.sqrt(1.0 - zeta * zeta)
        self.zeta = zeta
        big_b = self.omega_d * h
        e = np.exp(-self.sigma * h)
        self.E, self.B = e, big_b
        self.p = e * np.exp(1j * big_b)
        # p − 1 without cancellation: (E − 1) cos B + (cos B − 1) + i E sin B
        pm1 = np.expm1(-self.sigma * h) * np.cos(big_b) - 2.0 * np.sin(0.5 * big_b) ** 2
        pm1 = pm1 + 1j * e * np.sin(big_b)
        self.c = 1j * pm1 * pm1 / (2.0 * big_b * self.p)
        self.h0 = 1.0 - e * np.sin(big_b) / big_b
        self.d0 = self.h0 - 2.0 * self.c.real

    def subset(self, part: slice) -> _Oscillators:
        """The oscillators ``part`` of these."""
        return _Oscillators(self.frequencies[part], self.zeta, self.h)

    def impulse(self, length: int) -> np.ndarray:
        """h[0 … length−1], shape (F, length)."""
        n = np.arange(length)
        out = 2.0 * (self.c[:, None] * self.p[:, None] ** n[None, :]).real
        out[:, 0] += self.d0
        return out

    def interval_max(self, y0, y1, x0, x1, sub: int = 8, newton: int = 4) -> np.ndarray:
        """max |y| on one step, exactly: y = linear input + damped sinusoid (arrays over f).

        On a step with linear input the particular absolute-acceleration response is the
        input itself; the rest is a free damped sinusoid fixed by its end values.  The
        maximum is searched on ``sub`` sub-points and refined by Newton steps on ẏ = 0;
        every value taken is a true value of y, so the result never exceeds the true
        maximum.
        """
        h, s, wd = self.h, self.sigma, self.omega_d
        x0, x1 = np.broadcast_to(x0, y0.shape), np.broadcast_to(x1, y0.shape)
        c1 = y0 - x0
        c2 = ((y1 - x1) / self.E - c1 * np.cos(self.B)) / np.sin(self.B)
        slope = (x1 - x0) / h
        d1, d2 = -s * c1 + wd * c2, -s * c2 - wd * c1  # ẏ_h coefficients
        e1, e2 = -s * d1 + wd * d2, -s * d2 - wd * d1  # ÿ_h coefficients

        def value(tau, a1, a2, lin0, lin1):
            ph = wd[:, None] * tau
            env = np.exp(-s[:, None] * tau)
            return lin0 + lin1 * tau + env * (a1[:, None] * np.cos(ph) + a2[:, None] * np.sin(ph))

        zero = np.zeros_like(x0)[:, None]
        tau = np.linspace(0.0, h, sub + 1)[None, :] + zero
        ys = value(tau, c1, c2, x0[:, None], slope[:, None])
        best = np.max(np.abs(ys), axis=1)
        t = np.take_along_axis(tau, np.argmax(np.abs(ys), axis=1)[:, None], axis=1)
        for _ in range(newton):
            g1 = value(t, d1, d2, slope[:, None], 0.0)
            g2 = value(t, e1, e2, 0.0, 0.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                t = np.clip(t - np.where(g2 != 0.0, g1 / g2, 0.0), 0.0, h)
            t = np.nan_to_num(t, nan=0.0)
            yt = value(t, c1, c2, x0[:, None], slope[:, None])[:, 0]
            best = np.maximum(best, np.abs(yt))
        return best

    def free_max(self, y0: np.ndarray, y1: np.ndarray) -> np.ndarray:
        """max |y| for τ ≥ 0 of the free damped vibration through y(0) = y0, y(h) = y1.

        y = e^{−στ}(C₁ cos ω_dτ + C₂ sin ω_dτ) = R e^{−στ} cos(ω_dτ − φ) is stationary
        where ω_dτ = φ + ψ + π/2 (mod π), cos ψ = ζ, with |y| = R √(1 − ζ²) e^{−στ}; later
        extrema are smaller by e^{−σπ/ω_d}, so the maximum is at τ = 0 or at the first
        stationary point τ₁ ∈ [0, π/ω_d).
        """
        c1 = y0
        c2 = (y1 / self.E - c1 * np.cos(self.B)) / np.sin(self.B)
        amp = np.hypot(c1, c2)
        phi = np.arctan2(c2, c1)
        psi = math.acos(self.zeta)
        tau1 = np.mod(phi + psi + 0.5 * math.pi, math.pi) / self.omega_d
        peak = amp * math.sqrt(1.0 - self.zeta**2) * np.exp(-self.sigma * tau1)
        return np.maximum(np.abs(c1), peak)


def _scan(step: np.ndarray, drive: np.ndarray) -> np.ndarray:
    """States entering each step of Q_b = P Q_{b−1} + D_b, Q_{−1} = 0; shape (nb, F).

    A two-level scan, vectorised over the frequencies: partial recursions inside √nb
    segments (vectorised over the segments), a recursion over the segments, and the
    combination Q_{s,m} = P^{m+1} Z_s + R_{s,m}, in about 2√nb array operations.
    """
    nb, f_count = drive.shape
    seg = max(1, math.isqrt(nb))
    n_seg = -(-nb // seg)
    d = np.zeros((n_seg * seg, f_count), dtype=complex)
    d[:nb] = drive
    d = d.reshape(n_seg, seg, f_count)
    partial = np.empty_like(d)
    r = np.zeros((n_seg, f_count), dtype=complex)
    for m in range(seg):
        r = step * r + d[:, m]
        partial[:, m] = r
    powers = step[None, :] ** np.arange(1, seg + 1)[:, None]  # P^{m+1}, (seg, F)
    entering = np.empty((n_seg, f_count), dtype=complex)
    z = np.zeros(f_count, dtype=complex)
    for s in range(n_seg):
        entering[s] = z
        z = powers[-1] * z + partial[s, -1]
    after = (powers[None] * entering[:, None, :] + partial).reshape(-1, f_count)
    state = np.empty((nb, f_count), dtype=complex)
    state[0] = 0.0
    state[1:] = after[: nb - 1]
    return state


def _block_drive(xb: np.ndarray, p: np.ndarray) -> np.ndarray:
    """D_b = Σ_i p^{L−1−i} x[bL + i] for every block and pole, shape (nb, F), complex.

    One stacked product of small matrices (16 output columns each), which BLAS runs on
    one thread: a single wide product would be split over threads, which only slows it
    down when the other cores are busy.
    """
    nb, block = xb.shape
    powers = p[None, :] ** np.arange(block - 1, -1, -1)[:, None]  # (L, F)
    cols = np.concatenate([powers.real, powers.imag], axis=1)  # (L, 2F)
    width = _GROUP
    n_chunks = -(-cols.shape[1] // width)
    padded = np.zeros((block, n_chunks * width))
    padded[:, : cols.shape[1]] = cols
    stacked = np.ascontiguousarray(padded.reshape(block, n_chunks, width).transpose(1, 0, 2))
    out = np.matmul(xb, stacked)  # (n_chunks, nb, width)
    flat = out.transpose(1, 0, 2).reshape(nb, n_chunks * width)[:, : cols.shape[1]]
    f_count = p.size
    return flat[:, :f_count] + 1j * flat[:, f_count:]


def _block_weights(osc: _Oscillators, block: int) -> np.ndarray:
    """W_f with y_f[b, j] = ([x_b | Re Q_{b−1} | Im Q_{b−1}] @ W_f)[j]; shape (F, L+2, L).

    Rows i < L: the Toeplitz matrix h_f[j − i] (j ≥ i) of a block's response to its own
    input; rows L, L+1: 2 Re(c p^{j+1}) and −2 Im(c p^{j+1}), the response to the modal
    state entering the block.
    """
    imp = osc.impulse(block)  # (F, L)
    lag = np.arange(block)[None, :] - np.arange(block)[:, None]  # [i, j] -> j − i
    weights = np.empty((osc.p.size, block + 2, block))
    weights[:, :block] = np.where(lag[None] >= 0, imp[:, np.clip(lag, 0, None)], 0.0)
    carry = 2.0 * osc.c[:, None] * osc.p[:, None] ** np.arange(1, block + 1)[None, :]
    weights[:, block] = carry.real
    weights[:, block + 1] = -carry.imag
    return weights


def _responses(
    x: np.ndarray, n_last: int, up: int, osc: _Oscillators, block: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Filter ``x`` through every oscillator and keep what the maxima need.

    Time is cut into blocks of L samples; the modal state q[n] = p q[n−1] + x[n] entering
    each block comes from :func:`_scan` over the blocks (Q_b = p^L Q_{b−1} +
    Σ_i p^{L−1−i} x[bL + i]), and the response inside all blocks of a group of
    frequencies is one stacked matrix product.

    Returns the index k* of the largest |y| up to the last sample ``n_last``, y at
    k* − 1, k*, k* + 1 (clipped to [0, n_last], shape (3, F)) and y at n_last … n_last +
    up + 1 (the ramp out to zero and two free-vibration samples, shape (up + 2, F)).
    """
    xb = x.reshape(-1, block)
    nb = xb.shape[0]
    f_count = osc.p.size
    group = min(f_count, _GROUP)
    lhs = np.empty((group, nb, block + 2))
    lhs[:, :, :block] = xb
    out = np.empty((group, nb, block))
    k_star = np.empty(f_count, dtype=int)
    near = np.empty((3, f_count))
    tail = np.empty((up + 2, f_count))
    for s0 in range(0, f_count, _SCAN_GROUP):  # keep the states of a few groups in cache
        scan_part = slice(s0, min(s0 + _SCAN_GROUP, f_count))
        sub = osc.subset(scan_part)
        drive = _block_drive(xb, sub.p)
        state = np.ascontiguousarray(_scan(sub.p**block, drive).T)  # (F, nb)
        weights = _block_weights(sub, block)
        for g0 in range(s0, scan_part.stop, group):
            part = slice(g0, min(g0 + group, scan_part.stop))
            n = part.stop - g0
            local = slice(g0 - s0, part.stop - s0)
            lhs[:n, :, block] = state[local].real
            lhs[:n, :, block + 1] = state[local].imag
            np.matmul(lhs[:n], weights[local], out=out[:n])
            y = out[:n].reshape(n, nb * block)
            tail[:, part] = y[:, n_last : n_last + up + 2].T
            y[:, n_last + 1 :] = 0.0  # only the samples up to the last one count here
            i_max, i_min = np.argmax(y, axis=1), np.argmin(y, axis=1)
            rows = np.arange(n)
            k = np.where(y[rows, i_max] >= -y[rows, i_min], i_max, i_min)
            k_star[part] = k
            near[:, part] = np.stack([y[rows, np.clip(k + d, 0, n_last)] for d in (-1, 0, 1)])
    return k_star, near, tail


_GROUP = 16
"""Frequencies per stacked matrix product."""
_SCAN_GROUP = 64
"""Frequencies per block-state scan."""


def _maxima(
    x: np.ndarray, n_last: int, up: int, osc: _Oscillators, block: int
) -> tuple[np.ndarray, np.ndarray]:
    """Primary and residual maxima of |y|, exact between samples (see :func:`srs`).

    ``x`` holds the padded input: a zero, the (refined) samples with the last one at index
    ``n_last``, the ramp out over ``up`` steps to zero at ``n_last + up``, then zeros.
    """
    k_star, near, tail = _responses(x, n_last, up, osc, block)
    primary = np.abs(near[1])
    for lo in (0, 1):  # the steps (k* − 1, k*) and (k*, k* + 1)
        k0 = k_star - 1 + lo
        inside = (k0 >= 0) & (k0 + 1 <= n_last)
        k0 = np.clip(k0, 0, max(n_last - 1, 0))
        step = osc.interval_max(near[lo], near[lo + 1], x[k0], x[k0 + 1])
        primary = np.maximum(primary, np.where(inside, step, 0.0))
    residual = osc.free_max(tail[up], tail[up + 1])
    for i in range(up):
        step = osc.interval_max(tail[i], tail[i + 1], x[n_last + i], x[n_last + i + 1])
        residual = np.maximum(residual, step)
    return primary, residual


def srs(
    pulse_or_samples: Any,
    frequencies: Any,
    damping: float = 0.0,
    dt: float | None = None,
    kind: str = "maximax",
    ppc: float = 10.0,
) -> float | np.ndarray:
    """Shock response spectrum: maximax absolute acceleration of base-driven oscillators.

    For each natural frequency f the oscillator ẍ + 2ζωẋ + ω²x = a(t) (ω = 2πf) starts at
    rest and the result is max |ω²x + 2ζωẋ| — the peak occupant deceleration of a linear
    seat (two-sided: a seat that could also pull), the ordinate of Figs. 6a and 11b times
    the pulse peak.

    Method: the ramp-invariant recursive filter of Smallwood (1981) as standardised in
    ISO 18431-4, which is the *exact* response at the samples to the piecewise-linear
    input through them.  The samples are joined by straight lines, and to zero one step
    before the first and one step after the last sample (so a record that does not start
    or end at zero ramps in or out over one step; ISO 18431-4's zero initial conditions).
    Beyond that:

    - *Between samples*: on every step the response is the linear input plus a free damped
      sinusoid fixed by its end values, so the peak is refined exactly on the two steps
      next to the largest sample (no 1 − cos(πf/f_s) peak-picking loss of the bare
      filter).  Where the samples give fewer than ``ppc`` points per cycle, the
      piecewise-linear input is resampled finer (exactly, by linear interpolation) for
      those frequencies.  The result can only miss the true maximum if another step holds
      a continuous peak that is higher although both its samples are lower — two peaks
      within 1 − cos(π/ppc) of each other (of the oscillatory part) — and it never
      exceeds the true maximum.
    - *Residual*: after the input has returned to zero the response is a free damped
      vibration whose maximum is computed analytically from two samples of it (not by
      appending zeros), so it is exact at every frequency, however low.

    Implementation: the filter in modal form, h[n] = d₀δ[n] + 2 Re(c pⁿ) (better
    conditioned at low frequency than the direct form); the modal state at the start of
    every block of 12 samples by a two-level scan over the blocks; the response inside
    all blocks by stacked matrix products, 16 frequencies at a time.  A 10,000-sample
    pulse at 1,000 frequencies takes about 0.08–0.1 s on one core
    (``benchmarks/bench_srs.py``).

    Parameters
    ----------
    pulse_or_samples : Pulse, (t, a) tuple or array_like
        A :class:`~seatopt.pulses.Pulse` (sampled uniformly over its support at ``dt``;
        default min(duration/2000, 1/(20 f_max), shortest corner gap/50); a uniformly
        sampled :class:`~seatopt.pulses.Record` is used as it is), a pair of uniformly
        spaced times and accelerations, or an array of accelerations with ``dt``.
    frequencies : float or array_like
        Natural frequencies (Hz), positive.
    damping : float
        Damping ratio ζ, 0 ≤ ζ < 1.
    dt : float, optional
        Sample step (s); required with a bare array.
    kind : {"maximax", "primary", "residual"}
        Time frame: all time; during the samples (up to the last sample); after the last
        sample (the ramp out and the free vibration).
    ppc : float
        Minimum points per cycle at which the filter is run (≥ 4; default 10).

    Returns
    -------
    float or ndarray
        The spectrum, in the unit of the accelerations, shaped like ``frequencies``.

    Raises
    ------
    ValueError
        Naming the rule: frequencies not positive and finite, damping outside [0, 1),
        fewer than 2 samples, non-uniform times, non-finite samples, unknown ``kind``.

    References
    ----------
    D. O. Smallwood, "An improved recursive formula for calculating shock response
    spectra", Shock and Vibration Bulletin 51 (1981); ISO 18431-4:2007, Mechanical
    vibration and shock — Signal processing — Part 4: Shock-response spectrum analysis.

    Examples
    --------
    A 10 g half-sine of 0.05 s (f_a = 10 Hz): the spectrum over its peak is the ratio of
    Fig. 6a, here at f_n/f_a = 0.5, 1 and 2, beside the closed form.

    >>> from seatopt.physics import pulses
    >>> from seatopt.naca1332.formulas import half_sine_response_ratio, srs
    >>> pulse = pulses.half_sine(98.0665, 0.05)
    >>> spectrum = srs(pulse, [5.0, 10.0, 20.0])  # m/s², peak seat deceleration
    >>> [round(float(a / pulse.peak), 3) for a in spectrum]
    [0.943, 1.571, 1.732]
    >>> [round(float(half_sine_response_ratio(r)), 3) for r in (0.5, 1.0, 2.0)]
    [0.943, 1.571, 1.732]
    """
    what = "shock response spectrum"
    freq = checks.positive(frequencies, "frequencies", what)
    zeta = checks.damping(damping, what)
    if kind not in SRS_KINDS:
        raise ValueError(f"{what}: kind must be one of {SRS_KINDS}, got {kind!r}")
    if not (isinstance(ppc, int | float) and ppc >= 4):
        raise ValueError(f"{what}: ppc (points per cycle) must be at least 4, got {ppc!r}")
    flat = freq.reshape(-1)
    a, h = _samples(pulse_or_samples, float(np.max(flat)), dt)
    factor = np.maximum(np.ceil(ppc * flat * h - 1e-12), 1.0).astype(int)
    primary = np.empty(flat.size)
    residual = np.empty(flat.size)
    for up in np.unique(factor):
        sel = np.flatnonzero(factor == up)
        p_sel, r_sel = _spectrum(a, h, int(up), flat[sel], zeta)
        primary[sel], residual[sel] = p_sel, r_sel
    out = {"maximax": np.maximum(primary, residual), "primary": primary, "residual": residual}
    return checks.float_or_array(out[kind], freq.shape)


def _spectrum(
    a: np.ndarray, h: float, up: int, freq: np.ndarray, zeta: float
) -> tuple[np.ndarray, np.ndarray]:
    """Primary and residual maxima at frequencies ``freq`` with the input refined ``up``×."""
    padded = np.concatenate([[0.0], a, [0.0]])
    if up > 1:  # the same piecewise-linear input, sampled ``up`` times finer
        coarse = np.arange(padded.size, dtype=float)
        padded = np.interp(np.arange((padded.size - 1) * up + 1) / up, coarse, padded)
    block = _BLOCK
    total = -(-(padded.size + 3) // block) * block
    x = np.zeros(total)
    x[: padded.size] = padded
    return _maxima(x, a.size * up, up, _Oscillators(freq, zeta, h / up), block)


_BLOCK = 12
"""Samples per block of the block-Toeplitz evaluation."""


# --------------------------------------------------------------------------- Figs. 6a, 11b


def response_ratio(
    pulse: Pulse,
    f_n: Any,
    damping: float = 0.0,
    method: str = "srs",
    dt: float | None = None,
) -> float | np.ndarray:
    """Maximax response ratio A_s,max/A_a,max of a linear seat to any pulse (Figs. 6a, 11b).

    Parameters
    ----------
    pulse : Pulse
        Floor deceleration pulse; A_a,max is ``pulse.peak``.
    f_n : float or array_like
        Seat natural frequencies (Hz).
    damping : float
        Damping ratio ζ of the seat, 0 ≤ ζ < 1.
    method : {"srs", "simulate"}
        ``"srs"``: the two-sided linear oscillator's maximax by :func:`srs` on the pulse
        sampled finely (vectorised over ``f_n``; Fig. 6a is this for a half-sine, Fig. 11b
        for a cycloidal-rise step).  ``"simulate"``: the exact event-driven simulator,
        :func:`seatopt.physics.simulate.simulate`, with a :class:`seatopt.seats.Elastic` seat of
        k = (2πf_n)²·m, one f_n at a time.  That seat is one-sided (it cannot pull): it
        equals the linear oscillator until the first separation (and, when damped, until
        its damper would have to pull), so the two methods agree whenever the absolute
        maximum occurs before then — true of the report's cases, whose maxima are positive
        and reached while the seat is still loaded.
    dt : float, optional
        Sample step for ``"srs"`` (default: see :func:`srs`).

    Returns
    -------
    float or ndarray
        A_s,max/A_a,max, shaped like ``f_n``.
    """
    what = "response ratio"
    freq = checks.positive(f_n, "natural frequency", what)
    zeta = checks.damping(damping, what)
    if method == "srs":
        ratio = np.asarray(srs(pulse, freq, zeta, dt=dt)) / pulse.peak
        return checks.float_or_array(ratio, freq.shape)
    if method != "simulate":
        raise ValueError(f"{what}: method must be 'srs' or 'simulate', got {method!r}")

    mass = 1.0
    out = [
        simulate(
            Elastic(stiffness=(_TWO_PI * f) ** 2 * mass, damping_ratio=zeta), pulse, mass=mass
        ).peak
        for f in freq.reshape(-1)
    ]
    return checks.float_or_array(np.asarray(out) / pulse.peak, freq.shape)
