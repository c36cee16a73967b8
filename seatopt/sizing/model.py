"""The sizing problem's model: design variables, axes, load cases, the mass model, the
problem and its result (an :class:`scipy.optimize.OptimizeResult`), and the map between a
design and the scaled vector s ∈ [0, 1]ⁿ that every stage of the solver works on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import OptimizeResult

from ..physics import pulses, seats
from ..physics.backend import is_symbolic
from ..physics.family import StrengthFamily
from .transcribe import Collocation, Method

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
    """A design variable: a value in [lo, hi] (SI), optionally with an initial guess.

    Parameters
    ----------
    lo : float
        Least value, in the parameter's SI unit (N, Hz or m); finite.
    hi : float
        Greatest value, same unit; finite and above ``lo``.
    initial : float, optional
        An initial guess (a problem file's ``initial``), kept with the problem; the
        solver does not read it: it starts from its screen of the whole box, or from
        :func:`seatopt.sizing.solve`'s ``start``.
    """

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

    Parameters
    ----------
    name : str
        The axis's name, by which load cases refer to it.
    law : str
        The force-law family, a key of :data:`FAMILIES`.
    params : dict of str to float or Var
        The family's designable parameters (SI: N, Hz, m): a float fixes one, a
        :class:`Var` leaves it free.  ``plateau`` defaults to the strength,
        ``break_stroke`` to never (an unbreakable link), a crushable ``stroke`` to the
        stroke limit.
    stroke_limit : float
        Space available to the seat's distortion, slack included (m).
    peak_limit : float, optional
        Occupant tolerance: the largest deceleration allowed (m/s²); None for no limit.
    dri_limit : float, optional
        Limit on the Dynamic Response Index (:mod:`seatopt.physics.dri`) of a vertical
        axis; None for no limit (and no spine model in the simulations).
    family : StrengthFamily, optional
        For an elastic–plastic seat, the strength as a function of the natural frequency
        (tested variants); the strength is then no parameter of its own.
    hardening : float
        Post-elastic hardening slope h of an elastic–plastic seat (N/m), below its
        stiffness.
    stiffness : float
        Stiffness of a crushable absorber's elastic onset and of its bottoming (N/m).
    slack : float
        Gap before the occupant reaches the seat structure (m, Fig. 28).
    damping_ratio : float
        Viscous damping ratio ζ of the initial stiffness, c = 2ζ√(k m) (dimensionless).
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
        """The force law of this axis for a set of parameter values.

        The stiffness follows the natural frequency f_n and the occupant mass m as
        k = (2π f_n)² m; an elastic–plastic plateau within 1e-7 (relative) above the
        strength is the strength itself (an NLP's answer on that bound, to tolerance).

        Parameters
        ----------
        values : dict
            Every parameter of the family by name (SI; floats, or CasADi SX expressions
            for the NLP), see :data:`FAMILIES`.
        mass : float
            Occupant mass m (kg).
        eps : float
            Relative smoothing: each kink is rounded over ε times the seat's elastic
            distortion x_d (0.01·ε m for an elastic seat, which has none).

        Returns
        -------
        seatopt.physics.seats.ForceLaw
            The seat's force law.
        """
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
    """A pulse met on one axis.

    Parameters
    ----------
    name : str
        The load case's name, for reports and messages.
    axis : str
        Name of the :class:`Axis` the pulse loads.
    pulse : seatopt.physics.pulses.Pulse
        The floor's deceleration pulse.
    worst : bool
        Whether the secondary pulses of a composite pulse may start anywhere in their
        windows: the case is then judged at the start worst for the design.
    weight : bool
        Add the occupant's weight (a 1 g preload, vertical axes): the run starts from
        static equilibrium on the seat.
    v0 : float
        Initial distortion rate (m/s), e.g. a velocity step ΔV.
    """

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

    Parameters
    ----------
    base : float
        Mass of the seat's frame (kg), counted once.
    per_strength : float
        Mass per unit strength F of each axis (kg/N).
    sea : float
        Specific energy absorption of the absorber material (J/kg); infinite prices no
        absorber.
    per_stiffness : float
        Mass per unit stiffness k of each axis (kg per N/m).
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
        """The mass one axis adds to the base: per_strength·F + capacity/SEA + per_stiffness·k.

        Parameters
        ----------
        seat : seatopt.physics.seats.ForceLaw
            The axis's force law; F is its strength, crush force or preload (0 if it has
            none), k its stiffness.
        capacity : float or casadi.SX
            Energy the absorber takes beyond its elastic limit (J).

        Returns
        -------
        float or casadi.SX
            The axis's mass (kg).
        """
        strength = getattr(seat, "strength", None)
        if strength is None:
            strength = getattr(seat, "crush_force", getattr(seat, "preload", 0.0))
        absorber = 0.0 if math.isinf(self.sea) else capacity / self.sea
        return self.per_strength * strength + absorber + self.per_stiffness * seat.stiffness


@dataclass(frozen=True)
class Sizing:
    """A sizing problem: axes, load cases, occupant and objective.

    Parameters
    ----------
    axes : tuple of Axis
        The seat's axes, each with its own parameters and limits.
    load_cases : tuple of LoadCase
        The pulses the seat must meet; each names one of the axes.
    mass : float
        Occupant mass (kg; default 200 lb, the report's passenger).
    objective : str
        What to minimise: ``"peak_g"``, the largest occupant deceleration over the load
        cases (in g), or ``"mass"``, the seat mass of ``mass_model`` (kg).
    mass_model : MassModel
        The seat mass as a function of the design.
    method : Collocation or MultipleShooting
        The NLP's transcription of the equations of motion
        (:mod:`seatopt.sizing.transcribe`).
    g : float
        Value of g (m/s²) for the weight and for decelerations in g.
    polish : bool
        Whether to finish a verified answer with warm NLP solves on a mesh whose knots sit
        at the answer's kinks.
    """

    axes: tuple[Axis, ...]
    load_cases: tuple[LoadCase, ...]
    mass: float = 90.718474
    objective: str = "peak_g"
    mass_model: MassModel = field(default_factory=MassModel)
    method: Method = field(default_factory=lambda: Collocation(intervals=60))
    g: float = G0
    polish: bool = False  # one more round with the mesh's knots at the answer's kinks

    def axis(self, name: str) -> Axis:
        """The axis called ``name``.

        Parameters
        ----------
        name : str
            An axis's name, as a load case gives it.

        Returns
        -------
        Axis
            The first of the problem's axes by that name.

        Raises
        ------
        ValueError
            If no axis has that name.
        """
        for a in self.axes:
            if a.name == name:
                return a
        raise ValueError(f"load case axis {name!r} is not one of the problem's axes")


class SizingResult(OptimizeResult):
    """The answer (an :class:`scipy.optimize.OptimizeResult`, a dict read as attributes).

    Attributes: ``status`` (optimal / local / infeasible / unverified / failed),
    ``success`` (status is optimal), ``message``, ``objective`` {name, value, unit} and
    ``fun`` (its value), ``design`` {axis: {parameter: SI value}}, ``load_cases`` (exact
    figures per case, with the worst secondary start), ``nlp`` (the NLP's own figures, None
    where no NLP gave the answer), ``verified``, ``violation`` (relative excess over the
    limits in the exact run, 0 when none), ``active`` (the binding constraints and bounds
    with their multipliers), ``better`` (for ``local``: the screened design that beats the
    answer), ``certificate``, ``diagnosis``, ``solve_time_s``.  ``x`` is the design
    scaled to the box, s ∈ [0, 1]ⁿ in the order of :func:`free_variables` (0 at each
    free parameter's min, 1 at its max); ``design`` holds the same design in SI.
    """

    if TYPE_CHECKING:
        # scipy-stubs type OptimizeResult as a read-only Mapping with no constructor; at
        # run time it is a dict, built from its fields as keywords.
        def __init__(self, **fields: object) -> None: ...


@dataclass
class Free:
    """A free design parameter and its place in the scaled design vector s ∈ [0, 1]ⁿ.

    Parameters
    ----------
    axis : str
        Name of the axis the parameter belongs to.
    name : str
        The parameter's name (a key of :data:`FAMILIES` for the axis's law).
    var : Var
        Its bounds: s = 0 is ``var.lo``, s = 1 ``var.hi``.
    """

    axis: str
    name: str
    var: Var

    def value(self, s):
        """The parameter's SI value at scaled coordinate ``s``: lo + (hi − lo)·s.

        Parameters
        ----------
        s : float or casadi.SX
            The scaled coordinate, 0 at the lower bound and 1 at the upper.

        Returns
        -------
        float or casadi.SX
            The value in the parameter's SI unit.
        """
        return self.var.lo + (self.var.hi - self.var.lo) * s


def free_variables(problem: Sizing) -> list[Free]:
    """The free parameters of a problem, in the order of the scaled design vector.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.

    Returns
    -------
    list of Free
        One entry per :class:`Var` parameter, axis by axis in the problem's order and,
        within an axis, in the order of its ``params``.
    """
    return [
        Free(a.name, k, v) for a in problem.axes for k, v in a.params.items() if isinstance(v, Var)
    ]


def design_values(problem: Sizing, free: list[Free], s) -> dict[str, dict]:
    """The design of scaled vector ``s``: every axis's parameters, fixed and free.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`free_variables`).
    s : sequence of float or casadi.SX
        The scaled design, one coordinate in [0, 1] per free parameter.

    Returns
    -------
    dict
        {axis: {parameter: SI value}}, the fixed parameters as given and the free ones
        mapped from ``s`` (:meth:`Free.value`).
    """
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
    """The scaled design vector of a design dict (SI values), clipped to the box.

    Parameters
    ----------
    free : list of Free
        The problem's free parameters (:func:`free_variables`).
    design : dict
        {axis: {parameter: SI value}}; a free parameter missing from it takes the middle
        of its bounds, and parameters that are not free are ignored.

    Returns
    -------
    numpy.ndarray
        The scaled design s, one coordinate in [0, 1] per free parameter.
    """
    s = []
    for f in free:
        value = design.get(f.axis, {}).get(f.name)
        s.append(0.5 if value is None else (float(value) - f.var.lo) / (f.var.hi - f.var.lo))
    return np.clip(np.array(s), 0.0, 1.0)


def seat_mass(problem: Sizing, values: dict):
    """The mass model's seat mass: the base plus every axis's :func:`axis_mass`.

    Parameters
    ----------
    problem : Sizing
        The sizing problem, whose ``mass_model`` prices the seat.
    values : dict
        {axis: {parameter: value}} for every axis (SI floats or CasADi expressions).

    Returns
    -------
    float or casadi.SX
        The seat mass (kg).
    """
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

    Parameters
    ----------
    problem : Sizing
        The sizing problem (its occupant mass and mass model).
    axis : Axis
        The axis priced.
    values : dict
        The axis's parameters by name (SI floats or CasADi expressions).

    Returns
    -------
    float or casadi.SX
        The mass the axis adds to the base (kg).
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
