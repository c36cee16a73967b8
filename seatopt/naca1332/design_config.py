"""A design-chart problem (NACA Report 1332, Figs. 15a–15b): its file and its strength family.

A design chart is asked for an occupant, a design pulse — a *primary* base pulse (Fig. 10:
rise τ, dwell, decay) and a *secondary* half-sine — a range of seat natural frequencies,
and the seat type's strength–frequency family F_d(f_n) (the designer's static test data:
a power law or a table).  :func:`load` reads such a problem from a TOML file and
:func:`from_dict` from a dict; both validate it into a :class:`DesignConfig`, with
quantities given in any unit (``"18 g"``, ``"0.06 s"``, ``"200 lb"``) held in SI, or raise
:class:`DesignChartError` naming the file, the key and the rule.  The method itself is
:func:`seatopt.naca1332.design_chart.design_chart`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import (
    Field,
    ValidationError,
    model_validator,
)

from ..fileformat import (
    Accel,
    ForceOrG,
    Frequency,
    Mass,
    ProblemError,
    Strict,
    Time,
    describe_errors,
    read_toml,
)
from ..physics import pulses
from ..physics.units import G0, UnitError, parse

__all__ = [
    "DesignChartError",
    "DesignConfig",
    "StrengthFamily",
    "PowerFamily",
    "TableFamily",
    "load",
    "from_dict",
]


class DesignChartError(ValueError):
    """A design-chart file that cannot be used; the message names file, key and rule."""


# --------------------------------------------------------------------------- families


@dataclass(frozen=True)
class StrengthFamily:
    """A strength–frequency relation F_d(f_n) of a seat type (N as a function of Hz).

    Calling it with natural frequencies (Hz) gives the design strengths F_d (N) of the
    seats of that type, the input of Eq. 8b in the report's design method.
    """

    def __call__(self, f_n: Any) -> np.ndarray:
        raise NotImplementedError

    def describe(self, mass: float, g: float) -> str:
        """One line for tables and titles.

        Parameters
        ----------
        mass : float
            Occupant mass (kg), to express strengths as A_s,d = F_d/(m g) in g.
        g : float
            The g of the problem (m/s²).

        Returns
        -------
        str
            The family in words, strengths in g.
        """
        raise NotImplementedError


@dataclass(frozen=True)
class PowerFamily(StrengthFamily):
    """Power law F_d = F₀·(f_n/f₀)ⁿ through the point (f₀, F₀).

    Parameters
    ----------
    strength : float
        F₀, the design strength of the seat at ``frequency`` (N).
    frequency : float
        f₀, the natural frequency of that seat (Hz).
    exponent : float
        n; for a constant design distortion x_d (Eq. 5, F_d ∝ f_n²) it is 2.
    """

    strength: float
    frequency: float
    exponent: float

    def __call__(self, f_n: Any) -> np.ndarray:
        return self.strength * (np.asarray(f_n, dtype=float) / self.frequency) ** self.exponent

    def describe(self, mass: float, g: float) -> str:
        """The power law in one line, F₀ in g.

        Parameters
        ----------
        mass : float
            Occupant mass (kg).
        g : float
            The g of the problem (m/s²).

        Returns
        -------
        str
            ``"power law F_d = A₀ g·(f_n/f₀ Hz)^n"``.
        """
        a0 = self.strength / (mass * g)
        return f"power law F_d = {a0:.4g} g·(f_n/{self.frequency:.4g} Hz)^{self.exponent:.4g}"


@dataclass(frozen=True)
class TableFamily(StrengthFamily):
    """Static test results (f_n, F_d), linearly interpolated in f_n.

    Parameters
    ----------
    frequencies : tuple of float
        Natural frequencies of the tested seats (Hz), strictly increasing.
    strengths : tuple of float
        Their design strengths F_d (N); outside the table the end values hold.
    """

    frequencies: tuple[float, ...]
    strengths: tuple[float, ...]

    def __call__(self, f_n: Any) -> np.ndarray:
        return np.interp(np.asarray(f_n, dtype=float), self.frequencies, self.strengths)

    def describe(self, mass: float, g: float) -> str:
        """The table in one line: how many static tests it holds.

        Parameters
        ----------
        mass : float
            Occupant mass (kg); unused, the line gives no strength.
        g : float
            The g of the problem (m/s²); unused.

        Returns
        -------
        str
            ``"table of N static tests, interpolated linearly"``.
        """
        return f"table of {len(self.frequencies)} static tests, interpolated linearly"


# --------------------------------------------------------------------------- config


class Occupant(Strict):
    """The occupant's mass (default 200 lb, the report's passenger)."""

    mass: Mass = Field(default=90.718474, gt=0)


class Primary(Strict):
    """The base pulse (Fig. 10): rise τ, dwell, decay = rise; ``duration`` or ``dwell``."""

    peak: Accel = Field(gt=0)
    rise: Time = Field(gt=0)
    duration: Time | None = Field(default=None, gt=0)
    dwell: Time | None = Field(default=None, ge=0)
    shape: Literal["cycloidal", "linear", "haversine"] = "cycloidal"

    @model_validator(mode="after")
    def _one_length(self) -> Primary:
        if (self.duration is None) == (self.dwell is None):
            raise ValueError("give exactly one of duration and dwell")
        if self.duration is not None and self.duration < 2.0 * self.rise:
            raise ValueError(
                f"duration {self.duration:g} s is shorter than rise + decay (2 × {self.rise:g} s)"
            )
        return self

    @property
    def dwell_time(self) -> float:
        """Dwell (s)."""
        if self.dwell is not None:
            return self.dwell
        assert self.duration is not None  # _one_length: exactly one of the two is given
        return self.duration - 2.0 * self.rise


class Secondary(Strict):
    """The secondary half-sine pulse (Fig. 10)."""

    peak: Accel = Field(gt=0)
    duration: Time = Field(gt=0)


class Frequencies(Strict):
    """The seat natural frequencies of the chart: ``count`` values from ``min`` to ``max``."""

    min: Frequency = Field(gt=0)
    max: Frequency = Field(gt=0)
    count: int = Field(default=15, ge=2, le=400)
    curve_points: int = Field(default=281, ge=10, le=5000)

    @model_validator(mode="after")
    def _ordered(self) -> Frequencies:
        if self.max <= self.min:
            raise ValueError(f"max ({self.max:g} Hz) must exceed min ({self.min:g} Hz)")
        return self


class Family(Strict):
    """The strength–frequency family: ``power`` (F_d = strength·(f/frequency)^exponent)
    or ``table`` (``points`` = [[f_n, strength], ...], interpolated)."""

    kind: Literal["power", "table"]
    strength: ForceOrG | None = None
    frequency: Frequency | None = Field(default=None, gt=0)
    exponent: float | None = None
    points: tuple[tuple[Frequency, ForceOrG], ...] = ()
    note: str = ""

    @model_validator(mode="after")
    def _complete(self) -> Family:
        if self.kind == "power":
            missing = [
                k for k in ("strength", "frequency", "exponent") if getattr(self, k) is None
            ]
            if missing:
                raise ValueError(f"a power family needs {', '.join(missing)}")
            if self.points:
                raise ValueError("points belong to a table family, not a power family")
        else:
            if len(self.points) < 2:
                raise ValueError("a table family needs at least 2 points [f_n, strength]")
            f = [p[0] for p in self.points]
            if any(b <= a for a, b in zip(f, f[1:], strict=False)):
                raise ValueError("table points must have strictly increasing f_n")
        return self


class Exact(Strict):
    """The exact time-domain comparison (simulations)."""

    enabled: bool = True
    starts: int = Field(default=9, ge=3, le=200)
    refine: int = Field(default=8, ge=0, le=50)
    grid_step: Time = Field(default=5e-4, gt=0)


class DesignConfig(Strict):
    """A validated design-chart problem, all quantities in SI.

    Parameters
    ----------
    title : str
        Title of the chart's figure (default: the report's Fig. 15).
    g : float
        The g of the problem (m/s²), for quantities given in g (default standard gravity;
        the report's 32 ft/s² is ``"32 ft/s^2"``).
    occupant : Occupant
        The occupant's mass.
    primary : Primary
        The base pulse of Fig. 10: peak, rise τ, dwell or total duration, rise shape.
    secondary : Secondary
        The secondary half-sine: peak and duration.
    frequencies : Frequencies
        The seat natural frequencies of the chart: the grid of the exact comparison and the
        number of points of the report's curves.
    family : Family
        The strength–frequency family as given (power law or table).
    exact : Exact
        The exact time-domain comparison: on or off, start-time grid and refinement.
    source : str
        Where the problem came from (the file), for error messages.
    """

    title: str = ""
    g: Accel = Field(default=G0, gt=0)
    occupant: Occupant = Occupant()
    primary: Primary
    secondary: Secondary
    frequencies: Frequencies
    family: Family
    exact: Exact = Exact()
    source: str = ""

    @model_validator(mode="after")
    def _family_covers(self) -> DesignConfig:
        if self.family.kind == "table":
            lo, hi = self.family.points[0][0], self.family.points[-1][0]
            if self.frequencies.min < lo * (1 - 1e-9) or self.frequencies.max > hi * (1 + 1e-9):
                raise ValueError(
                    f"frequencies [{self.frequencies.min:g}, {self.frequencies.max:g}] Hz "
                    f"must lie within the family table's range [{lo:g}, {hi:g}] Hz"
                )
        return self

    def strength_family(self) -> StrengthFamily:
        """The family with strengths in N.

        Returns
        -------
        StrengthFamily
            A :class:`PowerFamily` or a :class:`TableFamily`, strengths given in g turned
            into forces with the occupant's mass and the problem's g.
        """
        m, g = self.occupant.mass, self.g
        fam = self.family
        if fam.kind == "power":
            # Family._complete: a power family has all three
            assert fam.strength is not None and fam.frequency is not None
            assert fam.exponent is not None
            return PowerFamily(_newtons(fam.strength, m, g), fam.frequency, fam.exponent)
        return TableFamily(
            tuple(p[0] for p in fam.points), tuple(_newtons(p[1], m, g) for p in fam.points)
        )

    def pulse(self) -> pulses.Composite:
        """The design pulse, secondary centred on the base pulse's dwell.

        Returns
        -------
        Composite
            The base trapezoid (rise, dwell, decay = rise) plus the secondary half-sine,
            floor deceleration in m/s².
        """
        p, s = self.primary, self.secondary
        base = pulses.Trapezoid(p.peak, p.rise, p.dwell_time, p.rise, p.shape)
        start = max(0.0, 0.5 * base.duration - 0.5 * s.duration)
        return pulses.composite(base, pulses.HalfSine(s.peak, s.duration, start))


def _newtons(value: tuple[str, float], mass: float, g: float) -> float:
    kind, number = value
    return number * mass if kind == "acceleration" else number


def load(path: str | Path) -> DesignConfig:
    """Read and validate a design-chart TOML file.

    Parameters
    ----------
    path : str or Path
        The TOML file (format: ``docs/naca1332.md``, "Design-chart files").

    Returns
    -------
    DesignConfig
        The validated problem, its ``source`` the file's path.

    Raises
    ------
    DesignChartError
        Naming the file, the key and the rule broken.
    """
    path = Path(path)
    try:
        data = read_toml(path)
    except ProblemError as exc:
        raise DesignChartError(str(exc)) from None
    return from_dict(data, source=str(path))


def from_dict(data: dict, source: str = "<config>") -> DesignConfig:
    """Validate a design-chart configuration given as a dict (as read from TOML).

    Parameters
    ----------
    data : dict
        The configuration's tables and keys, quantities as strings with units
        (``"18 g"``) or numbers in SI.
    source : str
        Name of the configuration's origin, for error messages.

    Returns
    -------
    DesignConfig
        The validated problem.

    Raises
    ------
    DesignChartError
        Naming ``source``, the key and the rule broken.
    """
    data = dict(data, source=source)
    g = G0
    if "g" in data:
        try:
            g = parse(data["g"], "acceleration", "g")
        except UnitError as exc:
            raise DesignChartError(f"{source}: g: {str(exc).split(': ', 1)[-1]}") from None
    try:
        return DesignConfig.model_validate(data, context={"g": g})
    except ValidationError as exc:
        raise DesignChartError(
            describe_errors(source, exc, "docs/naca1332.md, 'Design-chart files'")
        ) from None

