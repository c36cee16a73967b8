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
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, TypeVar

import numpy as np
from pydantic import (
    Field,
    StrictBool,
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
from .physics.plausible import check_mass, check_pulse, check_seat_value
from .physics.units import G0, parse

if TYPE_CHECKING:  # the sizing package imports CasADi: only the type checker needs it here
    from .physics.family import StrengthFamily
    from .sizing import Sizing, Var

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
    weight: StrictBool = False

    @field_validator("mass")
    @classmethod
    def _plausible(cls, value: float) -> float:
        check_mass(value, "")  # the loader names the file and the key
        return value


class Seat(Strict):
    """A seat force law and its parameters (see :mod:`seatopt.physics.seats`)."""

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
    """A half-sine secondary pulse on a shape pulse: its peak, duration and start."""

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
    """A validated problem: what seat, which occupant, which pulse.

    What :func:`load` returns for a file with one ``[seat]`` and ``[pulse]`` table; every
    quantity is held in SI.  :func:`build_seat` and :func:`build_pulse` turn it into the
    objects the simulator runs.

    Parameters
    ----------
    title : str
        A line naming the problem, for printed results and figures.
    occupant : Occupant
        The occupant's mass (kg, default 200 lb) and whether its weight acts.
    seat : Seat
        The seat's force law and its parameters (SI).
    pulse : PulseSpec
        The floor pulse: a preset, a shape or a measured record.
    t_end : float, optional
        The end of the simulation (s); None lets the simulator choose.
    source : str
        The path of the file the problem was read from (set by :func:`load`), which
        errors name and CSV paths are relative to.
    """

    title: str = ""
    occupant: Occupant = Occupant()
    seat: Seat
    pulse: PulseSpec
    t_end: Time | None = Field(default=None, gt=0)
    source: str = ""


def load(path: str | Path) -> Problem:
    """Read and validate a problem file of one seat and one pulse.

    The seat and the pulse are built once, so that a physical inconsistency (a plateau
    above the strength, an implausible pulse) is refused here, with the file's name, not
    later in the simulator.

    Parameters
    ----------
    path : str or Path
        The problem file (TOML, format in ``docs/problem-format.md``).

    Returns
    -------
    Problem
        The validated problem, quantities in SI.

    Raises
    ------
    ProblemError
        Naming the file, the key and the rule broken; also for a sizing problem (one with
        ``[axes]``), which :func:`load_sizing` reads.
    """
    return _load(path, Problem, lambda p: (build_seat(p), build_pulse(p)))


_Model = TypeVar("_Model", Problem, "SizingProblem")


def _load(path: str | Path, model: type[_Model], build: Callable[[_Model], object]) -> _Model:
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
    except ProblemError:
        raise  # it names the file already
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
    assert s.design_distortion is not None  # exactly one of the three is given
    return strength / s.design_distortion


def build_seat(problem: Problem) -> seats.ForceLaw:
    """The force law a problem describes.

    Forces given in g are multiplied by the occupant's mass; the stiffness comes from
    whichever of stiffness, natural frequency and design distortion the file gives.

    Parameters
    ----------
    problem : Problem
        A problem read by :func:`load`.

    Returns
    -------
    seatopt.physics.seats.ForceLaw
        The seat's force law, in SI.

    Raises
    ------
    ValueError
        Naming the ``seat.`` key that the law needs and the file lacks, or that
        contradicts another.
    """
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
    """The pulse a problem describes (see :func:`pulse_from_spec`).

    Parameters
    ----------
    problem : Problem
        A problem read by :func:`load`.
    g : float
        Metres per second squared per g (default 9.80665): the unit of the accelerations
        in g of a preset pulse or of a CSV record.

    Returns
    -------
    seatopt.physics.pulses.Pulse
        The floor pulse, in SI.
    """
    return pulse_from_spec(problem.pulse, problem.source, g)


def pulse_from_spec(
    p: PulseSpec, source: str = "", g: float = G0, where: str = "pulse"
) -> pulses.Pulse:
    """The pulse a ``[pulse]`` table describes, refused if outside physical sense.

    Parameters
    ----------
    p : PulseSpec
        The validated table: a preset, a shape or a CSV record.
    source : str
        The problem file's path; a CSV path is relative to its folder (to the working
        folder if empty).
    g : float
        Metres per second squared per g (default 9.80665): the unit of the accelerations
        in g of a preset pulse or of a CSV record.
    where : str
        The table's dotted key in the file (``pulse``, ``load_cases[0].pulse``), which an
        error names.

    Returns
    -------
    seatopt.physics.pulses.Pulse
        The floor pulse, in SI, checked by :func:`seatopt.physics.plausible.check_pulse`.

    Raises
    ------
    ValueError
        Naming ``where`` and the key that is missing or out of range.
    """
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
        if p.column is not None and p.delta_v is not None:
            raise ValueError(
                "pulse.column: give the Table I column or delta_v, not both "
                f"(got column = {p.column}, delta_v = {p.delta_v:g} m/s)"
            )
        column = (
            p.column
            if p.column is not None
            else (round(p.delta_v / 0.3048) if p.delta_v is not None else 80)
        )
        if p.delta_v is not None and column not in pulses.TABLE_I_COLUMNS:
            raise ValueError(
                f"pulse.delta_v: {p.delta_v:g} m/s ({p.delta_v / 0.3048:.4g} ft/s) is not a "
                f"Table I column ({', '.join(map(str, pulses.TABLE_I_COLUMNS))} ft/s); a "
                'number without a unit is read in m/s (write "130 ft/s")'
            )

        def preset(deceleration: str) -> pulses.Pulse:
            return pulses.table_i(
                category=p.category,
                delta_v=column,
                direction=p.direction,
                deceleration=deceleration,
                secondary_start=p.secondary_start,
                shape=p.shape or pulses.TABLE_I_RISE,
                g=g,
            )

        if p.deceleration == "both":
            return pulses.sequence(preset("first"), preset("second"), gap=p.gap)
        return preset(p.deceleration)
    if p.kind == "cfr_562":
        return pulses.cfr_562(p.part, p.test, p.seat, g=g)
    if p.kind == "csv":
        if p.path is None:
            raise ValueError("pulse.path (the CSV file) is required for kind = 'csv'")
        base_dir = Path(source).parent if source else Path(".")
        return pulses.from_csv(base_dir / p.path, g=g)
    if p.kind == "half_sine":
        peak, duration = _required(p, "peak", "duration")
        base: pulses.Pulse = pulses.HalfSine(peak, duration)
    elif p.kind == "trapezoid":
        peak, rise = _required(p, "peak", "rise")
        base = pulses.trapezoid(peak, rise, p.dwell, p.decay, p.shape or "linear")
    else:
        peak, rise, delta_v = _required(p, "peak", "rise", "delta_v")
        base = pulses.triangle(peak, rise, delta_v)
    if not p.secondary:
        return base
    end = base.start + base.duration
    for k, sec in enumerate(p.secondary):
        if sec.start >= end:
            raise ValueError(
                f"pulse.secondary[{k}].start: {sec.start:g} s is not before the base pulse "
                f"ends ({end:g} s): a secondary pulse rides on the base pulse"
            )
    return pulses.composite(
        base, *(pulses.HalfSine(s.peak, s.duration, s.start) for s in p.secondary)
    )


def _required(p: PulseSpec, *keys: str) -> list[float]:
    """The values of a shape's keys, the first one missing refused by name."""
    values: list[float | None] = [getattr(p, k) for k in keys]
    for key, value in zip(keys, values, strict=True):
        if value is None:
            raise ValueError(f"pulse.{key} is required for kind = {p.kind!r}")
    return [v for v in values if v is not None]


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
    weight: StrictBool | None = None


class MassModelSpec(Strict):
    """Seat mass = base + per_strength·F_d + capacity/specific_energy + per_stiffness·k."""

    base: Mass = Field(default=0.0, ge=0)
    per_strength: Annotated[float, quantity("mass_per_force")] = Field(default=0.0, ge=0)
    specific_energy: Annotated[float, quantity("specific_energy")] = Field(default=math.inf, gt=0)
    per_stiffness: Annotated[float, quantity("mass_per_stiffness")] = Field(default=0.0, ge=0)


class ObjectiveSpec(Strict):
    """What a sizing problem minimizes: the peak deceleration or the seat's mass model."""

    minimize: Literal["peak_g", "mass"] = "peak_g"
    mass_model: MassModelSpec = MassModelSpec()


class OptionsSpec(Strict):
    """How the optimum is sought: the transcription, its intervals, the starts, a polish."""

    method: Literal["collocation", "shooting"] = "collocation"
    intervals: int = Field(default=60, ge=10, le=2000)
    starts: int = Field(default=3, ge=1, le=50)
    polish: StrictBool = False


class SizingProblem(Strict):
    """A validated sizing problem: the axes to size, the load cases that load them, the
    objective and the solver's options (format in ``docs/problem-format.md``).

    What :func:`load_sizing` returns for a file with an ``[axes]`` table; every quantity
    is held in SI, and :func:`build_sizing` turns it into the solver's
    :class:`~seatopt.sizing.Sizing`.

    Parameters
    ----------
    title : str
        A line naming the problem, for printed results, figures and reports.
    occupant : Occupant
        The occupant's mass (kg, default 200 lb) and whether its weight acts.
    axes : dict
        One :class:`AxisSpec` per axis sized (``longitudinal``, ``lateral``,
        ``vertical``): its force-law family, fixed parameters and design variables
        (SI), and its stroke (m), peak (m/s²) and DRI limits.
    load_cases : tuple of LoadCaseSpec
        At least one: a pulse on one axis, with its secondary fixed or at its worst start.
    objective : ObjectiveSpec
        The peak deceleration or the seat's mass (by its mass model) to minimize.
    options : OptionsSpec
        The solver's transcription, intervals, number of starts and polish.
    robust : dict, optional
        The ``[robust]`` table as written, the uncertainty model of a Monte Carlo study
        (validated by :func:`seatopt.studies.robust.robust_model`).
    pareto : dict, optional
        The ``[pareto]`` table as written, a front's defaults (validated by
        :mod:`seatopt.studies.pareto`).
    source : str
        The path of the file the problem was read from (set by :func:`load_sizing`),
        which errors name and CSV paths are relative to.
    """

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
    """Read and validate a sizing problem file.

    The problem is built once (:func:`build_sizing`), so that an inconsistency between its
    tables (a load case on an axis not given, a parameter the law does not have) is
    refused here, with the file's name.

    Parameters
    ----------
    path : str or Path
        The sizing problem file (TOML with ``[axes]`` and ``[[load_cases]]``).

    Returns
    -------
    SizingProblem
        The validated problem, quantities in SI.

    Raises
    ------
    ProblemError
        Naming the file, the key and the rule broken; also for a file without ``[axes]``,
        which :func:`load` reads.
    """
    return _load(path, SizingProblem, build_sizing)


def is_sizing(path: str | Path) -> bool:
    """Whether a problem file is a sizing problem, so that a verb can read either kind.

    Parameters
    ----------
    path : str or Path
        A problem file (TOML).

    Returns
    -------
    bool
        True if it has an ``[axes]`` table (read it with :func:`load_sizing`), False if
        not (read it with :func:`load`).

    Raises
    ------
    ProblemError
        If the file cannot be read or is not TOML.
    """
    return "axes" in read_toml(Path(path))


def _param(value: Any, key: str, where: str, mass: float) -> float | Var:
    """A fixed SI value or a :class:`~seatopt.sizing.Var` from a number, a string or
    {min, max}."""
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
        check_seat_value(dim, number, mass, f"{name} = {v!r}")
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
            raise ValueError(
                f"{where}.{key}: min must be below max "
                f"(got min = {value['min']!r}, max = {value['max']!r})"
            )
        init = None if "initial" not in value else one(value["initial"], ".initial")
        if init is not None and not lo <= init <= hi:
            raise ValueError(
                f"{where}.{key}.initial: must lie within min and max (got initial = "
                f"{value['initial']!r}, min = {value['min']!r}, max = {value['max']!r})"
            )
        return Var(lo, hi, init)
    return one(value, "")


def _family(spec: FamilySpec, where: str, mass: float, source: str) -> StrengthFamily:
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
    return StrengthFamily(np.asarray(f, dtype=float), np.asarray(forces, dtype=float), source=name)


def _check_plateau(params: dict[str, float | Var], where: str, mass: float) -> None:
    """Refuse a plateau that lies above every strength the axis allows: an elastic–plastic
    seat's plateau is at most its strength (:class:`seatopt.physics.seats.ElasticPlastic`)."""
    from .sizing import Var

    if "plateau" not in params or "strength" not in params:
        return
    plateau, strength = params["plateau"], params["strength"]
    low = plateau.lo if isinstance(plateau, Var) else plateau
    high = strength.hi if isinstance(strength, Var) else strength
    if low > high:
        raise ValueError(
            f"{where}.plateau: its least value ({low / (mass * G0):.4g} g, {low:.6g} N) lies "
            f"above the largest strength ({high / (mass * G0):.4g} g, {high:.6g} N): a plateau "
            "is at most the seat's strength"
        )


def build_sizing(problem: SizingProblem) -> Sizing:
    """The solver's model of a sizing problem.

    Each axis's parameters become fixed values or :class:`~seatopt.sizing.Var` design
    variables (forces in g times the occupant's mass), its limits default to the axis's
    (12 in of stroke longitudinally and laterally, 8 in and 20 g vertically), and each
    load case's pulse is built and checked.

    Parameters
    ----------
    problem : SizingProblem
        A problem read by :func:`load_sizing`.

    Returns
    -------
    seatopt.sizing.Sizing
        The axes, load cases, occupant mass, objective, mass model and transcription that
        :func:`seatopt.sizing.solve` takes.

    Raises
    ------
    ValueError
        Naming the key that is missing, contradicts another or names no axis.
    ProblemError
        For ``minimize = "mass"`` without a mass model.
    """
    from .sizing import FAMILIES, Axis, LoadCase, MassModel, Sizing
    from .sizing.transcribe import Collocation, MultipleShooting

    mass = problem.occupant.mass
    axes = []
    for name, spec in problem.axes.items():
        where = f"axes.{name}"
        params: dict[str, float | Var] = {}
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
    cases: list[LoadCase] = []
    for i, lc in enumerate(problem.load_cases):
        if lc.name in [c.name for c in cases]:
            raise ValueError(f"load_cases[{i}].name: {lc.name!r} names two load cases")
        if lc.axis not in names:
            raise ValueError(f"load_cases[{i}].axis: {lc.axis!r} has no [axes.{lc.axis}] table")
        weight = (lc.axis == "vertical") if lc.weight is None else lc.weight
        pulse = pulse_from_spec(lc.pulse, problem.source, where=f"load_cases[{i}].pulse")
        if lc.secondary == "worst" and not getattr(pulse, "secondaries", ()):
            raise ValueError(
                f'load_cases[{i}].secondary: "worst" lets a secondary pulse start anywhere, '
                "but this load case's pulse has none (give the pulse a secondary, or drop "
                "the key)"
            )
        cases.append(
            LoadCase(lc.name, lc.axis, pulse, worst=lc.secondary == "worst", weight=weight)
        )
    for a in axes:  # an axis no load case loads has nothing to size it
        if not any(c.axis == a.name for c in cases):
            raise ValueError(f"axes.{a.name}: no load case loads this axis (give one, or drop it)")
    mm = problem.objective.mass_model
    model = MassModel(mm.base, mm.per_strength, mm.specific_energy, mm.per_stiffness)
    if problem.objective.minimize == "mass" and not model.priced:
        raise ProblemError(
            f'{problem.source}: objective.mass_model: minimize = "mass" needs a mass model '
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
