"""Problem files: TOML → validated, frozen objects (pydantic).

A problem file describes an occupant, a seat and the pulse it meets; every quantity is a
number in SI or a string with units ("200 lb", "28 g", "11.5 Hz").  Errors name the file,
the key and the rule broken, e.g.::

    problems/x.toml: seat.strength: '12 kg' has dimension [mass], but a force (N) or an
    acceleration (m/s**2, times the occupant mass) is expected

The format is documented key by key in ``docs/problem-format.md``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    Field,
    ValidationError,
    field_validator,
)

from .fileformat import (
    Accel,
    ForceOrG,
    Frequency,
    Length,
    Mass,
    ProblemError,
    Stiffness,
    Strict,
    Time,
    Velocity,
    describe_errors,
    force_or_g,
    quantity,
    read_toml,
)
from .physics import pulses, seats
from .physics.plausible import check_mass, check_pulse
from .physics.units import G0, parse

__all__ = [
    "ProblemError",
    "Problem",
    "SizingProblem",
    "load",
    "load_sizing",
    "is_sizing",
    "build_seat",
    "build_pulse",
    "build_sizing",
    "pulse_from_spec",
]


class Occupant(Strict):
    """The occupant: mass (default 200 lb, the report's passenger) and weight on/off."""

    mass: Mass = Field(default=90.718474, gt=0)
    weight: bool = False

    @field_validator("mass")
    @classmethod
    def _plausible(cls, value: float) -> float:
        check_mass(value, "")  # the loader names the file and the key
        return value


class Seat(Strict):
    """A seat force law and its parameters (see :mod:`seatopt.seats`)."""

    law: Literal["elastic", "elastic-plastic", "duplex", "crushable"]
    stiffness: Stiffness | None = Field(default=None, gt=0)
    natural_frequency: Frequency | None = Field(default=None, gt=0)
    design_distortion: Length | None = Field(default=None, gt=0)
    strength: ForceOrG | None = None
    plateau: ForceOrG | None = None
    hardening: Stiffness = Field(default=0.0, ge=0)
    break_stroke: Length = Field(default=math.inf, gt=0)
    preload: ForceOrG | None = None
    soft_stiffness: Stiffness | None = Field(default=None, gt=0)
    crush_force: ForceOrG | None = None
    stroke: Length | None = Field(default=None, gt=0)
    slack: Length = Field(default=0.0, ge=0)
    damping_ratio: float = Field(default=0.0, ge=0, lt=1)


class Secondary(Strict):
    peak: Accel = Field(gt=0)
    duration: Time = Field(gt=0)
    start: Time = Field(default=0.0, ge=0)


class PulseSpec(Strict):
    """A pulse: a preset (Table I, 14 CFR x.562), a shape, or a measured record (CSV)."""

    kind: Literal["table_i", "cfr_562", "half_sine", "trapezoid", "triangle", "csv"]
    category: Literal["transport", "cargo"] = "transport"
    delta_v: Velocity | None = None
    column: int | None = None
    direction: Literal["longitudinal", "lateral", "rearward", "vertical"] = "longitudinal"
    deceleration: Literal["first", "second", "both"] = "first"
    gap: Time = Field(default=0.5, ge=0)
    secondary_start: Time | None = None
    part: Literal[23, 25, 27, 29] = 25
    test: Literal[1, 2] = 2
    seat: Literal["other", "first-row"] = "other"
    peak: Accel | None = Field(default=None, gt=0)
    duration: Time | None = Field(default=None, gt=0)
    rise: Time | None = Field(default=None, gt=0)
    dwell: Time = Field(default=0.0, ge=0)
    decay: Time | None = Field(default=None, gt=0)
    # Rise shape: Table I's default is the report's cycloidal rise, a trapezoid's linear.
    shape: Literal["linear", "cycloidal", "haversine"] | None = None
    path: str | None = None
    secondary: tuple[Secondary, ...] = ()


class Problem(Strict):
    """A validated problem: what seat, which occupant, which pulse."""

    title: str = ""
    occupant: Occupant = Occupant()
    seat: Seat
    pulse: PulseSpec
    t_end: Time | None = Field(default=None, gt=0)
    source: str = ""


def load(path: str | Path) -> Problem:
    """Read and validate a problem file; raises :class:`ProblemError` naming file and key."""
    return _load(path, Problem, lambda p: (build_seat(p), build_pulse(p)))


def _load(path: str | Path, model, build):
    """Read TOML, validate it with ``model``, and build it once with ``build`` so that
    physical inconsistencies are reported with the file's name too."""
    path = Path(path)
    data = read_toml(path)
    sizing = "axes" in data
    if model is SizingProblem and not sizing:
        raise ProblemError(
            f"{path}: not a sizing problem (it has no [axes] table): `seatopt simulate` runs "
            "a problem with one [seat] and [pulse]"
        )
    if model is not SizingProblem and sizing:
        raise ProblemError(
            f"{path}: a sizing problem (it has [axes]): `seatopt solve` sizes it; `simulate` "
            "runs a problem with one [seat] and [pulse]"
        )
    data["source"] = str(path)
    try:
        problem = model.model_validate(data)
    except ValidationError as exc:
        raise ProblemError(describe_errors(path, exc, data=data)) from None
    try:
        build(problem)
    except (ValueError, TypeError) as exc:
        raise ProblemError(f"{path}: {exc}") from None
    return problem


def _force(value: tuple[str, float] | None, mass: float, key: str) -> float:
    if value is None:
        raise ValueError(f"seat.{key} is required for this law")
    kind, number = value
    return number * mass if kind == "acceleration" else number


def _stiffness(s: Seat, mass: float, strength: float | None) -> float:
    given = [
        n
        for n in ("stiffness", "natural_frequency", "design_distortion")
        if getattr(s, n) is not None
    ]
    if len(given) != 1:
        raise ValueError(
            "seat: give exactly one of stiffness, natural_frequency, design_distortion "
            f"(got {given or 'none'})"
        )
    if s.stiffness is not None:
        return s.stiffness
    if s.natural_frequency is not None:
        return seats.stiffness_from_frequency(s.natural_frequency, mass)
    if strength is None:
        raise ValueError("seat.design_distortion needs seat.strength (k = F_d/x_d)")
    return strength / s.design_distortion


def build_seat(problem: Problem) -> seats.ForceLaw:
    """The force law a problem describes."""
    s, m = problem.seat, problem.occupant.mass
    common = dict(slack=s.slack, damping_ratio=s.damping_ratio)
    if s.law == "elastic":
        return seats.Elastic(stiffness=_stiffness(s, m, None), **common)
    if s.law == "elastic-plastic":
        f_d = _force(s.strength, m, "strength")
        plateau = f_d if s.plateau is None else _force(s.plateau, m, "plateau")
        return seats.ElasticPlastic(
            stiffness=_stiffness(s, m, f_d),
            strength=f_d,
            plateau=plateau,
            hardening=s.hardening,
            break_stroke=s.break_stroke,
            **common,
        )
    if s.law == "duplex":
        if s.soft_stiffness is None:
            raise ValueError("seat.soft_stiffness is required for a duplex seat")
        return seats.Duplex(
            stiffness=_stiffness(s, m, None),
            preload=_force(s.preload, m, "preload"),
            soft_stiffness=s.soft_stiffness,
            **common,
        )
    if s.stroke is None:
        raise ValueError("seat.stroke is required for a crushable absorber")
    k = 1.0e7 if s.stiffness is None and s.natural_frequency is None else _stiffness(s, m, None)
    return seats.Crushable(
        crush_force=_force(s.crush_force, m, "crush_force"), stroke=s.stroke, stiffness=k, **common
    )


def build_pulse(problem: Problem, g: float = G0) -> pulses.Pulse:
    """The pulse a problem describes."""
    return pulse_from_spec(problem.pulse, problem.source, g)


def pulse_from_spec(
    p: PulseSpec, source: str = "", g: float = G0, where: str = "pulse"
) -> pulses.Pulse:
    """The pulse a ``[pulse]`` table describes (CSV paths relative to ``source``'s folder),
    refused if outside physical sense (:func:`seatopt.physics.plausible.check_pulse`)."""
    try:
        pulse = _pulse(p, source, g)
    except ValueError as exc:  # name the table the pulse came from
        text = str(exc)
        if text.startswith("pulse."):
            raise ValueError(where + text.removeprefix("pulse")) from None
        raise ValueError(f"{where}: {text}") from None
    check_pulse(pulse, where)
    return pulse


def _pulse(p: PulseSpec, source: str, g: float) -> pulses.Pulse:
    if p.kind == "table_i":
        column = (
            p.column
            if p.column is not None
            else (round(p.delta_v / 0.3048) if p.delta_v is not None else 80)
        )
        kw = dict(
            category=p.category,
            delta_v=column,
            direction=p.direction,
            secondary_start=p.secondary_start,
            shape=p.shape or pulses.TABLE_I_RISE,
            g=g,
        )
        if p.deceleration == "both":
            return pulses.sequence(
                pulses.table_i(**kw), pulses.table_i(**kw, deceleration="second"), gap=p.gap
            )
        return pulses.table_i(**kw, deceleration=p.deceleration)
    if p.kind == "cfr_562":
        return pulses.cfr_562(p.part, p.test, p.seat, g=g)
    if p.kind == "csv":
        if p.path is None:
            raise ValueError("pulse.path (the CSV file) is required for kind = 'csv'")
        base_dir = Path(source).parent if source else Path(".")
        return pulses.from_csv(base_dir / p.path, g=g)
    need = {
        "half_sine": ("peak", "duration"),
        "trapezoid": ("peak", "rise"),
        "triangle": ("peak", "rise", "delta_v"),
    }[p.kind]
    missing = [k for k in need if getattr(p, k) is None]
    if missing:
        raise ValueError(f"pulse.{missing[0]} is required for kind = {p.kind!r}")
    if p.kind == "half_sine":
        base: pulses.Pulse = pulses.HalfSine(p.peak, p.duration)
    elif p.kind == "trapezoid":
        base = pulses.trapezoid(p.peak, p.rise, p.dwell, p.decay, p.shape or "linear")
    else:
        base = pulses.triangle(p.peak, p.rise, p.delta_v)
    if not p.secondary:
        return base
    return pulses.composite(
        base, *(pulses.HalfSine(s.peak, s.duration, s.start) for s in p.secondary)
    )


# --------------------------------------------------------------------------- sizing problems

_PARAM_DIMENSION = {
    "strength": "force",
    "plateau": "force",
    "preload": "force",
    "crush_force": "force",
    "natural_frequency": "frequency",
    "soft_frequency": "frequency",
    "break_stroke": "length",
    "stroke": "length",
}
_DEFAULT_STROKE = {"longitudinal": 0.3048, "lateral": 0.3048, "vertical": 0.2032}
_DEFAULT_PEAK_G = {"vertical": 20.0}


class FamilySpec(Strict):
    """A strength–frequency family from static tests: a CSV (``natural frequency (Hz),
    strength (lbf)`` columns, path relative to the problem file) or the two lists."""

    csv: str | None = None
    natural_frequency: list[Any] | None = None
    strength: list[Any] | None = None


class AxisSpec(Strict):
    """One axis of a sizing problem: a force-law family, its parameters (fixed values or
    ``{min, max, initial}`` design variables) and the axis's limits."""

    law: Literal["elastic", "elastic-plastic", "duplex", "crushable"]
    strength: Any = None
    plateau: Any = None
    natural_frequency: Any = None
    break_stroke: Any = None
    preload: Any = None
    soft_frequency: Any = None
    crush_force: Any = None
    stroke: Any = None
    hardening: Stiffness = Field(default=0.0, ge=0)
    stiffness: Stiffness = Field(default=1.0e7, gt=0)
    slack: Length = Field(default=0.0, ge=0)
    damping_ratio: float = Field(default=0.0, ge=0, lt=1)
    stroke_limit: Length | None = Field(default=None, gt=0)
    peak_limit: Accel | None = Field(default=None, gt=0)
    dri_limit: float | None = Field(default=None, gt=0)
    family: FamilySpec | None = None


class LoadCaseSpec(Strict):
    """A pulse on one axis; ``secondary = "worst"`` lets its secondary pulse start anywhere."""

    name: str
    axis: Literal["longitudinal", "lateral", "vertical"]
    pulse: PulseSpec
    secondary: Literal["fixed", "worst"] = "fixed"
    weight: bool | None = None


class MassModelSpec(Strict):
    """Seat mass = base + per_strength·F_d + capacity/specific_energy + per_stiffness·k."""

    base: Mass = Field(default=0.0, ge=0)
    per_strength: Annotated[float, quantity("mass_per_force")] = Field(default=0.0, ge=0)
    specific_energy: Annotated[float, quantity("specific_energy")] = Field(default=math.inf, gt=0)
    per_stiffness: Annotated[float, quantity("mass_per_stiffness")] = Field(default=0.0, ge=0)


class ObjectiveSpec(Strict):
    minimize: Literal["peak_g", "mass"] = "peak_g"
    mass_model: MassModelSpec = MassModelSpec()


class OptionsSpec(Strict):
    method: Literal["collocation", "shooting"] = "collocation"
    intervals: int = Field(default=60, ge=10, le=2000)
    starts: int = Field(default=3, ge=1, le=50)
    polish: bool = False


class SizingProblem(Strict):
    """A validated sizing problem (see docs/problem-format.md)."""

    title: str = ""
    occupant: Occupant = Occupant()
    axes: dict[Literal["longitudinal", "lateral", "vertical"], AxisSpec]
    load_cases: tuple[LoadCaseSpec, ...] = Field(min_length=1)
    objective: ObjectiveSpec = ObjectiveSpec()
    options: OptionsSpec = OptionsSpec()
    # Tables read and validated by the modules that use them (seatopt.studies.robust: the
    # uncertainty model of a Monte Carlo study; seatopt.studies.pareto: a front's defaults), so
    # that a sizing file can carry them without this schema knowing their keys.
    robust: dict[str, Any] | None = None
    pareto: dict[str, Any] | None = None
    source: str = ""


def load_sizing(path: str | Path) -> SizingProblem:
    """Read and validate a sizing problem file; raises :class:`ProblemError`."""
    return _load(path, SizingProblem, build_sizing)


def is_sizing(path: str | Path) -> bool:
    """Whether a problem file is a sizing problem (it has ``[axes]``)."""
    return "axes" in read_toml(Path(path))


def _param(value: Any, key: str, where: str, mass: float):
    """A fixed SI value or a :class:`solve.Var` from a number, a string or {min, max}."""
    from .sizing import Var

    dim = _PARAM_DIMENSION[key]

    def one(v: Any, part: str) -> float:
        name = f"{where}.{key}{part}"
        if dim == "force":
            try:
                kind, number = force_or_g(v, None)
            except ValueError as exc:
                raise ValueError(f"{name}: {exc}") from None
            number = number * mass if kind == "acceleration" else number
        else:
            number = parse(v, dim, name)
        if not (math.isfinite(number) and number > 0):  # every seat parameter is a size
            raise ValueError(f"{name}: must be positive and finite (got {v!r})")
        return number

    if isinstance(value, dict):
        unknown = set(value) - {"min", "max", "initial"}
        if unknown or not {"min", "max"} <= set(value):
            raise ValueError(
                f"{where}.{key}: a design variable is {{min = ..., max = ...}} "
                f"(optionally initial), got keys {sorted(value)}"
            )
        lo, hi = one(value["min"], ".min"), one(value["max"], ".max")
        if not lo < hi:
            raise ValueError(f"{where}.{key}: min must be below max (got {lo:g} and {hi:g} SI)")
        init = None if "initial" not in value else one(value["initial"], ".initial")
        return Var(lo, hi, init)
    return one(value, "")


def _family(spec: FamilySpec, where: str, mass: float, source: str):
    """The :class:`~seatopt.physics.family.StrengthFamily` of an axis's ``family`` table."""
    from .physics.family import StrengthFamily

    name = f"{where}.family"
    if spec.csv is not None:
        if spec.natural_frequency is not None or spec.strength is not None:
            raise ValueError(f"{name}: give either csv or the two lists, not both")
        path = Path(source).parent / spec.csv if source else Path(spec.csv)
        return StrengthFamily.from_csv(path)
    if spec.natural_frequency is None or spec.strength is None:
        raise ValueError(f"{name}: give csv, or both natural_frequency and strength lists")
    if len(spec.natural_frequency) != len(spec.strength):
        raise ValueError(f"{name}: natural_frequency and strength must be lists of one length")
    f = [
        parse(v, "frequency", f"{name}.natural_frequency[{i}]")
        for i, v in enumerate(spec.natural_frequency)
    ]
    forces = []
    for i, v in enumerate(spec.strength):
        try:
            kind, number = force_or_g(v, None)
        except ValueError as exc:
            raise ValueError(f"{name}.strength[{i}]: {exc}") from None
        forces.append(number * mass if kind == "acceleration" else number)
    return StrengthFamily(f, forces, source=name)


def _check_plateau(params: dict, where: str, mass: float) -> None:
    """Refuse a plateau that lies above every strength the axis allows: an elastic–plastic
    seat's plateau is at most its strength (:class:`seatopt.seats.ElasticPlastic`)."""
    if "plateau" not in params or "strength" not in params:
        return
    low = getattr(params["plateau"], "lo", params["plateau"])
    high = getattr(params["strength"], "hi", params["strength"])
    if low > high:
        raise ValueError(
            f"{where}.plateau: its least value ({low / (mass * G0):.4g} g, {low:.6g} N) lies "
            f"above the largest strength ({high / (mass * G0):.4g} g, {high:.6g} N): a plateau "
            "is at most the seat's strength"
        )


def build_sizing(problem: SizingProblem):
    """The :class:`solve.Sizing` a sizing problem file describes."""
    from .sizing import FAMILIES, Axis, LoadCase, MassModel, Sizing
    from .sizing.transcribe import Collocation, MultipleShooting

    mass = problem.occupant.mass
    axes = []
    for name, spec in problem.axes.items():
        where = f"axes.{name}"
        params = {}
        for key in FAMILIES[spec.law]:
            value = getattr(spec, key)
            if value is not None:
                params[key] = _param(value, key, where, mass)
        for key in (
            "strength",
            "plateau",
            "natural_frequency",
            "break_stroke",
            "preload",
            "soft_frequency",
            "crush_force",
            "stroke",
        ):
            if getattr(spec, key) is not None and key not in FAMILIES[spec.law]:
                raise ValueError(f"{where}.{key}: not a parameter of a {spec.law} seat")
        family = None if spec.family is None else _family(spec.family, where, mass, problem.source)
        required = {
            "elastic": ("natural_frequency",),
            "elastic-plastic": ("natural_frequency",) + (() if family else ("strength",)),
            "duplex": ("natural_frequency", "preload", "soft_frequency"),
            "crushable": ("crush_force",),
        }[spec.law]
        for key in required:
            if key not in params:
                raise ValueError(f"{where}.{key} is required for a {spec.law} seat")
        _check_plateau(params, where, mass)
        peak = spec.peak_limit
        if peak is None and name in _DEFAULT_PEAK_G:
            peak = _DEFAULT_PEAK_G[name] * G0
        axes.append(
            Axis(
                name,
                spec.law,
                params,
                stroke_limit=spec.stroke_limit or _DEFAULT_STROKE[name],
                peak_limit=peak,
                dri_limit=spec.dri_limit,
                family=family,
                hardening=spec.hardening,
                stiffness=spec.stiffness,
                slack=spec.slack,
                damping_ratio=spec.damping_ratio,
            )
        )
    names = {a.name for a in axes}
    cases = []
    for i, lc in enumerate(problem.load_cases):
        if lc.name in [c.name for c in cases]:
            raise ValueError(f"load_cases[{i}].name: {lc.name!r} names two load cases")
        if lc.axis not in names:
            raise ValueError(f"load_cases[{i}].axis: {lc.axis!r} has no [axes.{lc.axis}] table")
        weight = (lc.axis == "vertical") if lc.weight is None else lc.weight
        cases.append(
            LoadCase(
                lc.name,
                lc.axis,
                pulse_from_spec(lc.pulse, problem.source, where=f"load_cases[{i}].pulse"),
                worst=lc.secondary == "worst",
                weight=weight,
            )
        )
    for a in axes:  # an axis no load case loads has nothing to size it
        if not any(c.axis == a.name for c in cases):
            raise ValueError(f"axes.{a.name}: no load case loads this axis (give one, or drop it)")
    mm = problem.objective.mass_model
    model = MassModel(mm.base, mm.per_strength, mm.specific_energy, mm.per_stiffness)
    if problem.objective.minimize == "mass" and not model.priced:
        raise ProblemError(
            f"{problem.source}: objective.mass_model: minimize = \"mass\" needs a mass model "
            "(base, per_strength, specific_energy or per_stiffness); without one every seat "
            "weighs 0 kg"
        )
    opts = problem.options
    method = (
        Collocation(intervals=opts.intervals)
        if opts.method == "collocation"
        else MultipleShooting(intervals=opts.intervals)
    )
    return Sizing(
        axes=tuple(axes),
        load_cases=tuple(cases),
        mass=mass,
        objective=problem.objective.minimize,
        mass_model=model,
        method=method,
        polish=opts.polish,
    )
