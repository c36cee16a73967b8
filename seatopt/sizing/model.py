"""The sizing problem's model: design variables, axes, load cases, the mass model, the
problem and its result (an :class:`scipy.optimize.OptimizeResult`), and the map between a
design and the scaled vector s ∈ [0, 1]ⁿ that every stage of the solver works on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import OptimizeResult

from ..physics import pulses, seats
from ..physics.backend import is_symbolic
from ..physics.family import StrengthFamily
from .transcribe import Collocation

__all__ = [
    "Var",
    "FAMILIES",
    "Axis",
    "LoadCase",
    "MassModel",
    "Sizing",
    "SizingResult",
    "Free",
    "free_variables",
    "design_values",
    "scaled",
    "seat_mass",
    "axis_mass",
]


G0 = 9.80665


@dataclass(frozen=True)
class Var:
    """A design variable: a value in [lo, hi] (SI), optionally with an initial guess."""

    lo: float
    hi: float
    initial: float | None = None

    def __post_init__(self):
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo < self.hi):
            raise ValueError(f"design variable: need finite min < max, got [{self.lo}, {self.hi}]")


FAMILIES: dict[str, tuple[str, ...]] = {
    "elastic": ("natural_frequency",),
    "elastic-plastic": ("strength", "natural_frequency", "plateau", "break_stroke"),
    "duplex": ("natural_frequency", "preload", "soft_frequency"),
    "crushable": ("crush_force", "stroke"),
}
"""The designable parameters of each force-law family (SI: N, Hz, m)."""


@dataclass(frozen=True)
class Axis:
    """One axis of the seat: its family and parameters (floats fixed, :class:`Var` free).

    ``stroke_limit`` is the space available (m), ``peak_limit`` the occupant tolerance
    (m/s², or None), ``dri_limit`` a limit on the Dynamic Response Index (or None).
    ``plateau`` defaults to the strength, ``break_stroke`` to never.
    """

    name: str
    law: str
    params: dict[str, float | Var]
    stroke_limit: float
    peak_limit: float | None = None
    dri_limit: float | None = None  # Dynamic Response Index (seatopt.physics.dri), vertical axes
    family: StrengthFamily | None = None  # strength follows the natural frequency
    hardening: float = 0.0
    stiffness: float = 1.0e7  # crushable onset stiffness
    slack: float = 0.0
    damping_ratio: float = 0.0

    def __post_init__(self):
        if self.law not in FAMILIES:
            raise ValueError(f"axis {self.name}: law must be one of {list(FAMILIES)}")
        unknown = set(self.params) - set(FAMILIES[self.law])
        if self.family is not None:
            if self.law != "elastic-plastic" or "strength" in self.params:
                raise ValueError(
                    f"axis {self.name}: a strength family sets an elastic-plastic seat's "
                    "strength from its natural frequency: give no strength beside it"
                )
            f_n = self.params.get("natural_frequency")
            if isinstance(f_n, Var):
                self.family.check_bounds(f_n.lo, f_n.hi, f"axis {self.name}: natural_frequency")
        if unknown:
            raise ValueError(
                f"axis {self.name}: {sorted(unknown)} are not parameters of a {self.law} "
                f"seat (those are {list(FAMILIES[self.law])})"
            )

    def seat(self, values: dict, mass: float, eps) -> seats.ForceLaw:
        """The force law for parameter ``values`` (floats or SX); smoothing ε·x_d."""
        common = dict(slack=self.slack, damping_ratio=self.damping_ratio)
        v = values
        if self.law == "elastic":
            k = (2 * math.pi * v["natural_frequency"]) ** 2 * mass
            return seats.Elastic(stiffness=k, smoothing=eps * 0.01, **common)
        if self.law == "elastic-plastic":
            k = (2 * math.pi * v["natural_frequency"]) ** 2 * mass
            f_d = self.family(v["natural_frequency"]) if self.family else v["strength"]
            plateau = v.get("plateau", f_d)
            if not is_symbolic(plateau, f_d) and f_d < plateau <= f_d * (1 + 1e-7):
                plateau = f_d  # an NLP's answer on its "plateau ≤ strength" bound, to tolerance
            return seats.ElasticPlastic(
                stiffness=k,
                strength=f_d,
                plateau=plateau,
                hardening=self.hardening,
                break_stroke=v.get("break_stroke", math.inf),
                smoothing=eps * f_d / k,
                **common,
            )
        if self.law == "duplex":
            k1 = (2 * math.pi * v["natural_frequency"]) ** 2 * mass
            k2 = (2 * math.pi * v["soft_frequency"]) ** 2 * mass
            return seats.Duplex(
                stiffness=k1,
                preload=v["preload"],
                soft_stiffness=k2,
                smoothing=eps * v["preload"] / k1,
                **common,
            )
        f_c = v["crush_force"]
        return seats.Crushable(
            crush_force=f_c,
            stroke=v.get("stroke", self.stroke_limit),
            stiffness=self.stiffness,
            smoothing=eps * f_c / self.stiffness,
            **common,
        )


@dataclass(frozen=True)
class LoadCase:
    """A pulse met on one axis; ``worst`` makes the secondary pulse's start a free
    parameter of the pulse family, at its worst for the design."""

    name: str
    axis: str
    pulse: pulses.Pulse
    worst: bool = False
    weight: bool = False
    v0: float = 0.0


@dataclass(frozen=True)
class MassModel:
    """Seat mass = base + Σ over axes (per_strength·F + capacity/SEA + per_stiffness·k), SI.

    ``base`` is the seat's own frame, counted once however many axes it has; F is an
    axis's strength (crush force, preload) and the capacity its energy absorbed beyond the
    elastic limit up to breaking, bottoming or, for a seat that does neither, the stroke
    limit (:func:`axis_mass`).
    """

    base: float = 0.0
    per_strength: float = 0.0
    sea: float = math.inf
    per_stiffness: float = 0.0

    @property
    def priced(self) -> bool:
        """Whether the model weighs anything (with every term zero each seat is 0 kg)."""
        terms = (self.base, self.per_strength, self.per_stiffness)
        return any(t != 0 for t in terms) or not math.isinf(self.sea)

    def axis_mass(self, seat: seats.ForceLaw, capacity):
        """The mass one axis adds to the base."""
        strength = getattr(seat, "strength", None)
        if strength is None:
            strength = getattr(seat, "crush_force", getattr(seat, "preload", 0.0))
        absorber = 0.0 if math.isinf(self.sea) else capacity / self.sea
        return self.per_strength * strength + absorber + self.per_stiffness * seat.stiffness


@dataclass(frozen=True)
class Sizing:
    """A sizing problem: axes, load cases, occupant and objective."""

    axes: tuple[Axis, ...]
    load_cases: tuple[LoadCase, ...]
    mass: float = 90.718474
    objective: str = "peak_g"
    mass_model: MassModel = field(default_factory=MassModel)
    method: object = field(default_factory=lambda: Collocation(intervals=60))
    g: float = G0
    polish: bool = False  # one more round with the mesh's knots at the answer's kinks

    def axis(self, name: str) -> Axis:
        for a in self.axes:
            if a.name == name:
                return a
        raise ValueError(f"load case axis {name!r} is not one of the problem's axes")


class SizingResult(OptimizeResult):
    """The answer (an :class:`scipy.optimize.OptimizeResult`).

    Attributes: ``status`` (optimal / infeasible / unverified / failed), ``objective``
    {name, value, unit}, ``design`` {axis: {parameter: SI value}}, ``load_cases`` (exact
    figures per case, with the worst secondary start), ``nlp`` (the NLP's own figures),
    ``verified``, ``active`` (active constraints with multipliers), ``solve_time_s``.
    """


@dataclass
class Free:
    axis: str
    name: str
    var: Var

    def value(self, s):
        return self.var.lo + (self.var.hi - self.var.lo) * s


def free_variables(problem: Sizing) -> list[Free]:
    return [
        Free(a.name, k, v) for a in problem.axes for k, v in a.params.items() if isinstance(v, Var)
    ]


def design_values(problem: Sizing, free: list[Free], s) -> dict[str, dict]:
    out = {
        a.name: {k: v for k, v in a.params.items() if not isinstance(v, Var)} for a in problem.axes
    }
    for i, f in enumerate(free):
        out[f.axis][f.name] = f.value(s[i])
    return out


def admissible(problem: Sizing, values: dict[str, dict]) -> dict[str, dict]:
    """The design nearest to ``values`` (floats) that the force laws admit: an elastic–
    plastic plateau above its strength is lowered to it, and a break stroke inside the
    elastic range raised to just past it (a seat then breaks as it yields).  An NLP that
    IPOPT stops before it converges may leave its iterate off these constraints; the
    exact simulator judges the admissible design next to it."""
    out = {name: dict(v) for name, v in values.items()}
    for axis in problem.axes:
        v = out[axis.name]
        if axis.law != "elastic-plastic":
            continue
        f_d = axis.family(v["natural_frequency"]) if axis.family else v["strength"]
        if "plateau" in v:
            v["plateau"] = min(v["plateau"], f_d)
        if "break_stroke" in v:
            x_d = f_d / ((2 * math.pi * v["natural_frequency"]) ** 2 * problem.mass)
            v["break_stroke"] = max(v["break_stroke"], x_d * (1 + 1e-9))
    return out


def scaled(free: list[Free], design: dict) -> np.ndarray:
    """The scaled design vector of a design dict (SI values), clipped to the box."""
    s = []
    for f in free:
        value = design.get(f.axis, {}).get(f.name)
        s.append(0.5 if value is None else (float(value) - f.var.lo) / (f.var.hi - f.var.lo))
    return np.clip(np.array(s), 0.0, 1.0)


def seat_mass(problem: Sizing, values: dict):
    """The mass model's seat mass (floats or CasADi expressions)."""
    return problem.mass_model.base + sum(
        axis_mass(problem, a, values[a.name]) for a in problem.axes
    )


def axis_mass(problem: Sizing, axis: Axis, values: dict):
    """The mass one axis adds (floats or CasADi expressions of the design).

    The absorber's capacity is its energy beyond the elastic limit up to where it can
    absorb no more: the break stroke of an elastic–plastic seat, or, without one, the
    stroke limit (the seat strokes until it meets the structure in front, so all of that
    capacity is material the seat carries); the bottoming stroke of a crushable absorber;
    none for an elastic or duplex seat.
    """
    seat = axis.seat(values, problem.mass, 1e-4)
    capacity = 0.0
    if axis.law == "elastic-plastic":
        x_b = seat.break_stroke
        finite = is_symbolic(x_b) or math.isfinite(x_b)  # a free stroke is an SX symbol
        capacity = seat.post_elastic_energy(x_b if finite else axis.stroke_limit - axis.slack)
    elif axis.law == "crushable":
        capacity = seat.post_elastic_energy(seat.bottoming_stroke)
    return problem.mass_model.axis_mass(seat, capacity)
