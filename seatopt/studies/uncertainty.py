"""The uncertainty model of a Monte Carlo robustness study, and the pulse of one sample.

A sizing optimum is sized for the nominal pulse and the nominal occupant;
:mod:`seatopt.studies.robust` asks how likely it is to exceed its limits when

- the base pulse's **peak** and **duration** are scaled by uncertain factors (so its
  velocity change, peak × duration, scales with their product),
- each secondary pulse's **size** (peak) is scaled by an uncertain factor and its **start**
  is uniform over the times that keep it on the base pulse
  (:meth:`seatopt.physics.pulses.Composite.secondary_window`), and
- the **occupant mass** is drawn between the 5th and the 95th percentile.

This module is that model: :class:`RobustModel` (the ``[robust]`` table of a sizing file,
checked by :func:`robust_model`; docs/sweeps.md), the samples' random inputs
(:func:`draw_inputs`, reproducible whatever the number of workers) and the perturbed pulse
of one sample (:func:`perturb`).  It knows nothing of seats or simulation.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator, Field, ValidationError, model_validator

from ..fileformat import ProblemError, Strict, describe_errors, quantity
from ..physics import pulses
from ..physics.plausible import check_mass

__all__ = [
    "HYBRID_III_5TH_FEMALE",
    "HYBRID_III_95TH_MALE",
    "Range",
    "MassSpec",
    "RobustModel",
    "robust_model",
    "draw_inputs",
    "perturb",
]

LB = 0.45359237  # kg per pound (exact)
HYBRID_III_5TH_FEMALE = 108.0 * LB
"""Mass of the Hybrid III 5th percentile female dummy, 108.0 lb (49.0 kg): NHTSA, "Hybrid
III 5th Percentile Female", weight table of the dummy family (49 CFR 572 subpart O)."""
HYBRID_III_95TH_MALE = 223.0 * LB
"""Mass of the Hybrid III 95th percentile male dummy, 223 lb (101.2 kg)."""

_Z95 = 1.6448536269514722  # Φ⁻¹(0.95): the 5th and 95th percentiles are μ ∓ 1.645σ
_COLUMNS = ("peak", "duration", "secondary", "start", "mass")  # the uniforms' columns


# --------------------------------------------------------------------------- the model


def _number_or_range(value: Any) -> Any:
    """A plain number is a fixed factor: the range [x, x]."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return {"min": value, "max": value}
    return value


class Range(Strict):
    """A scale factor, uniform on [min, max] (equal ends: fixed).

    Parameters
    ----------
    min, max : float
        The ends of the range (> 0, ``min`` ≤ ``max``), dimensionless factors on the
        nominal value.
    """

    min: float = Field(gt=0)
    max: float = Field(gt=0)

    @model_validator(mode="after")
    def _ordered(self) -> Range:
        if self.min > self.max:
            raise ValueError(f"min ({self.min:g}) must not exceed max ({self.max:g})")
        return self

    def at(self, u: np.ndarray) -> np.ndarray:
        """The factor at uniform quantiles (the inverse CDF).

        Parameters
        ----------
        u : numpy.ndarray
            Quantiles in [0, 1).

        Returns
        -------
        numpy.ndarray
            min + (max − min)·u, of the shape of ``u``.
        """
        return self.min + (self.max - self.min) * u


Factor = Annotated[Range, BeforeValidator(_number_or_range)]
Mass = Annotated[float, quantity("mass")]


class MassSpec(Strict):
    """Occupant mass between its 5th and 95th percentiles.

    Parameters
    ----------
    p5, p95 : float
        The 5th and 95th percentile masses, kg (a quantity with units in the file);
        default the Hybrid III 5th percentile female and 95th percentile male.
    distribution : {"uniform", "lognormal"}
        ``"uniform"``: uniform on [p5, p95] (the default: every occupant of the range
        equally likely, which weighs the extremes more than a real population does).
        ``"lognormal"``: the log-normal with these 5th and 95th percentiles, restricted to
        [p5, p95] (ln m normal with μ = (ln p5 + ln p95)/2, σ = (ln p95 − ln p5)/(2·1.645)).
    """

    p5: Mass = Field(default=HYBRID_III_5TH_FEMALE, gt=0)
    p95: Mass = Field(default=HYBRID_III_95TH_MALE, gt=0)
    distribution: Literal["uniform", "lognormal"] = "uniform"

    @model_validator(mode="after")
    def _ordered(self) -> MassSpec:
        check_mass(self.p5, "p5")
        check_mass(self.p95, "p95")
        if self.p5 > self.p95:
            raise ValueError(f"p5 ({self.p5:g} kg) must not exceed p95 ({self.p95:g} kg)")
        if self.distribution == "lognormal" and self.p5 == self.p95:
            raise ValueError("a log-normal mass needs p5 < p95")
        return self

    def at(self, u: np.ndarray) -> np.ndarray:
        """The masses at uniform quantiles (the inverse CDF of :attr:`distribution`).

        Parameters
        ----------
        u : numpy.ndarray
            Quantiles in [0, 1).

        Returns
        -------
        numpy.ndarray
            Masses in kg, within [p5, p95], of the shape of ``u``.
        """
        if self.distribution == "uniform":
            return self.p5 + (self.p95 - self.p5) * u
        from scipy.special import ndtri

        mu = 0.5 * (math.log(self.p5) + math.log(self.p95))
        sigma = (math.log(self.p95) - math.log(self.p5)) / (2.0 * _Z95)
        # The restriction to [p5, p95] is the middle 90 % of the log-normal's quantiles.
        return np.exp(mu + sigma * ndtri(0.05 + 0.9 * np.asarray(u)))


class RobustModel(Strict):
    """The uncertainty model (the ``[robust]`` table; see docs/sweeps.md for the defaults'
    reasons).  Factors are numbers (fixed) or ``{min, max}`` (uniform).

    Parameters
    ----------
    peak, duration : Range
        Factors on the base pulse's magnitude and on its time spans (default 0.9–1.1).
    secondary_size : Range
        Factor on each secondary pulse's peak (default 0.5–1.5).
    secondary_start : {"uniform", "nominal"}
        Each secondary's start: uniform over its window on the base pulse, or the
        nominal start (scaled with the duration).
    occupant_mass : MassSpec
        The occupant's mass distribution.
    samples : int
        Number of Monte Carlo samples (1 to 10⁷).
    seed : int
        Seed of the random generator (≥ 0): the same seed gives the same samples.
    """

    peak: Factor = Range(min=0.9, max=1.1)
    duration: Factor = Range(min=0.9, max=1.1)
    secondary_size: Factor = Range(min=0.5, max=1.5)
    secondary_start: Literal["uniform", "nominal"] = "uniform"
    occupant_mass: MassSpec = MassSpec()
    samples: int = Field(default=1000, ge=1, le=10_000_000)
    seed: int = Field(default=1, ge=0)


class _RobustFile(Strict):
    robust: RobustModel = RobustModel()


def robust_model(table: dict | None, source: str = "") -> RobustModel:
    """Validate a ``[robust]`` table.

    Parameters
    ----------
    table : dict or None
        The table as read from the sizing file (None: all defaults).
    source : str
        The file's name, for the error messages.

    Returns
    -------
    RobustModel
        The checked model, quantities in SI.

    Raises
    ------
    ProblemError
        One line per error: the file, the key (``robust.peak.min``) and the rule.
    """
    try:
        return _RobustFile.model_validate({"robust": table or {}}).robust
    except ValidationError as exc:
        raise ProblemError(describe_errors(source or "[robust]", exc, "docs/sweeps.md")) from None


def draw_inputs(model: RobustModel, samples: int, seed: int) -> dict[str, np.ndarray]:
    """Every sample's random inputs.

    One generator (``numpy.random.default_rng(seed)``) fills an n × 5 matrix of uniforms
    row by row, so sample i is the same for every n ≥ i + 1 and every number of workers.

    Parameters
    ----------
    model : RobustModel
        The uncertainty model.
    samples : int
        Number of samples n.
    seed : int
        Seed of the generator.

    Returns
    -------
    dict of str to numpy.ndarray
        n values each: ``peak``, ``duration`` and ``secondary`` scale factors, ``start``
        (the secondary's start as a fraction of its window; NaN for the nominal start)
        and ``mass`` (kg).
    """
    u = np.random.default_rng(seed).random((samples, len(_COLUMNS)))
    cols = dict(zip(_COLUMNS, u.T, strict=True))
    return {
        "peak": model.peak.at(cols["peak"]),
        "duration": model.duration.at(cols["duration"]),
        "secondary": model.secondary_size.at(cols["secondary"]),
        "start": cols["start"] if model.secondary_start == "uniform" else np.full(samples, np.nan),
        "mass": model.occupant_mass.at(cols["mass"]),
    }


# --------------------------------------------------------------------------- perturbed pulses


def _stretch(p: pulses.Pulse, peak: float, duration: float) -> pulses.Pulse:
    """A base pulse with its magnitude × ``peak`` and every time span × ``duration``."""
    if isinstance(p, pulses.HalfSine):
        return replace(p, amplitude=p.amplitude * peak, width=p.width * duration)
    if isinstance(p, pulses.Trapezoid):
        return replace(
            p,
            amplitude=p.amplitude * peak,
            rise=p.rise * duration,
            dwell=p.dwell * duration,
            decay=p.decay * duration,
        )
    if isinstance(p, pulses.Triangle):
        return replace(
            p, amplitude=p.amplitude * peak, rise=p.rise * duration, width=p.width * duration
        )
    if isinstance(p, pulses.Record):
        return pulses.Record(p.time * duration, p.values * peak, p.name, p.start)
    raise TypeError(f"robust: cannot perturb a pulse of type {type(p).__name__}")


def perturb(
    pulse: pulses.Pulse,
    peak: float = 1.0,
    duration: float = 1.0,
    secondary: float = 1.0,
    start: float | None = None,
) -> pulses.Pulse:
    """The pulse of one sample.

    Parameters
    ----------
    pulse : Pulse
        The nominal pulse: a base pulse (half-sine, trapezoid, triangle, record), a
        :class:`~seatopt.physics.pulses.Composite` or a
        :class:`~seatopt.physics.pulses.Sequence` of them.
    peak, duration : float
        Factors on the base pulse's magnitude and on every time span (rise, dwell, decay,
        width; secondary widths too).  ΔV scales by ``peak * duration``.
    secondary : float
        Factor on each secondary half-sine's peak.
    start : float, optional
        Each secondary's start as a fraction of its window on the perturbed base pulse
        (0: earliest, 1: latest).  None: the nominal start, its offset from the base
        pulse's start scaled by ``duration``.

    Returns
    -------
    Pulse
        Of the same kind; a sequence keeps the gaps between its pulses.
    """
    if isinstance(pulse, pulses.Sequence):
        placed: list[pulses.Pulse] = []
        for i, p in enumerate(pulse.pulses):
            q = perturb(p, peak, duration, secondary, start)
            if i:
                gap = p.start - pulse.pulses[i - 1].end
                q = q.shifted(placed[-1].end + gap - q.start)
            placed.append(q)
        return pulses.Sequence(tuple(placed))
    if not isinstance(pulse, pulses.Composite):
        return _stretch(pulse, peak, duration)
    t0 = pulse.base.start
    base = _stretch(pulse.base, peak, duration)
    moved = tuple(
        replace(
            s,
            amplitude=s.amplitude * secondary,
            width=s.width * duration,
            start=t0 + (s.start - t0) * duration,
        )
        for s in pulse.secondaries
    )
    out = pulses.Composite(base, moved)
    if start is None or not moved:
        return out
    windows = [out.secondary_window(i) for i in range(len(moved))]
    return out.with_secondary_start(*(lo + (hi - lo) * start for lo, hi in windows))
