"""A design's exact figures: every figure the solver judges a design by comes from the
batch simulator (:mod:`seatopt.batch`) at the load case's worst secondary start; the NLP's
windows and knots come from reference trajectories (:mod:`seatopt.simulate`), run on demand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..physics import batch, pulses
from ..physics.simulate import simulate
from .model import Free, LoadCase, Sizing, design_values, seat_mass

__all__ = [
    "FEASIBLE",
    "Exact",
    "Row",
    "Runs",
    "Window",
    "exact_case",
    "exact_row",
    "objective_value",
    "row",
    "run_windows",
    "same_maximum",
    "same_start",
    "scenario_pulse",
    "violation",
    "worst_timing",
]


def worst_timing(case: LoadCase) -> bool:
    """Whether the load case's secondary pulse may start anywhere (its worst start).

    Parameters
    ----------
    case : LoadCase
        The load case.

    Returns
    -------
    bool
        True for a ``worst`` case whose pulse is a composite with at least one secondary.
    """
    return case.worst and isinstance(case.pulse, pulses.Composite) and bool(case.pulse.secondaries)


def scenario_pulse(case: LoadCase, start: float | None) -> pulses.Pulse:
    """The load case's pulse with its secondary pulse starting at ``start``.

    Parameters
    ----------
    case : LoadCase
        The load case.
    start : float or None
        Start of the secondary pulse (s); None for the pulse as the case gives it.

    Returns
    -------
    seatopt.physics.pulses.Pulse
        The pulse the seat meets in this scenario.

    Raises
    ------
    TypeError
        If a start is given for a pulse that is not a composite (it has no secondary).
    """
    pulse = case.pulse
    if start is None:
        return pulse
    if not isinstance(pulse, pulses.Composite):
        raise TypeError(f"load case {case.name}: only a composite pulse has a secondary start")
    return pulse.with_secondary_start(start)


class Runs:
    """The reference trajectories of one design on one load case, run on demand at a
    secondary start and kept: the NLP's windows and knots come from them, while every
    figure the solver judges by comes from the batch simulator (:func:`exact_case`).

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    values : dict
        The design, {axis: {parameter: SI value}}.
    case : LoadCase
        The load case run.
    """

    def __init__(self, problem: Sizing, values: dict, case: LoadCase):
        self.problem, self.values, self.case = problem, values, case
        self.spine = problem.axis(case.axis).dri_limit is not None
        self._runs: dict = {}

    def trajectory(self, start: float | None):
        """The reference run at a secondary start, simulated once and then kept.

        Parameters
        ----------
        start : float or None
            Start of the secondary pulse (s, kept to 1e-12 s); None for the case's own
            pulse.

        Returns
        -------
        Trajectory
            The run of :func:`seatopt.physics.simulate.simulate`: trajectory and events.
        """
        key = None if start is None else round(float(start), 12)
        if key not in self._runs:
            self._runs[key] = reference_run(self.problem, self.values, self.case, start)
        return self._runs[key]

    def kinks(self, start: float | None) -> tuple[float, ...]:
        """The times of the run's events (the mesh's knots).

        Parameters
        ----------
        start : float or None
            Start of the secondary pulse (s); None for the case's own pulse.

        Returns
        -------
        tuple of float
            The event times (s), in order.
        """
        return tuple(e.t for e in self.trajectory(start).events)

    def windows(self, start: float | None, split: bool = False) -> list[Window]:
        """The run's windows (:func:`run_windows`).

        Parameters
        ----------
        start : float or None
            Start of the secondary pulse (s); None for the case's own pulse.
        split : bool
            Cut the windows at unloadings too, except with a spine model, whose states a
            cut would restart.

        Returns
        -------
        list of Window
            The windows in time order.
        """
        tr = self.trajectory(start)
        return run_windows(scenario_pulse(self.case, start), tr, split and not self.spine)


@dataclass
class Exact:
    """Exact figures of one design on one load case, at the worst secondary start where the
    secondary may start anywhere (:func:`seatopt.physics.batch.worst_case`).

    Parameters
    ----------
    peak : float
        Largest occupant deceleration (m/s²).
    stroke : float
        Largest seat distortion, slack included (m).
    broke : bool
        Whether an elastic–plastic seat reached its break stroke (at any start).
    post_elastic : float
        Energy absorbed beyond the elastic limit (J); where the secondary may start
        anywhere, in the run of the largest stroke (the screen's: the largest over its
        sweep of starts).
    bottomed : bool
        Whether a crushable absorber bottomed (at any start).
    peak_start : float or None
        Secondary start of the largest peak (s); None where the start is fixed.
    stroke_start : float or None
        Secondary start of the largest stroke (s); None where the start is fixed.
    runs : Runs
        The reference trajectories, run on demand.
    dri : float
        The largest Dynamic Response Index over the starts (0 unless the axis limits it).
    """

    peak: float
    stroke: float
    broke: bool
    post_elastic: float
    bottomed: bool
    peak_start: float | None
    stroke_start: float | None
    runs: Runs
    dri: float = 0.0


@dataclass(frozen=True)
class Window:
    """One deceleration of a load case's pulse as the exact run met it, or a piece of one
    (see :func:`run_windows`): from t0 to t_next, the next window's start, which continues
    from this one's end state.

    Parameters
    ----------
    t0 : float
        Start of the window (s).
    t_next : float
        Start of the next window (s), infinite for the last.
    part_end : float
        End of the deceleration the window belongs to (s).
    t_top : float
        When the largest stroke in the window is reached (s).
    at_unloading : bool
        It starts where the seat unloads (a cut).
    later : bool
        It is a later deceleration's last window.
    at_top : bool
        It starts at its deceleration's largest stroke (a moving cut).
    """

    t0: float
    t_next: float
    part_end: float
    t_top: float
    at_unloading: bool = False
    later: bool = False
    at_top: bool = False

    def t_end(self) -> float:
        """The transcription's horizon: the next window's start (whose state it hands
        on), else a quarter past the pulse or the largest stroke; a later deceleration
        gets twice its reach, since when the occupant meets it again after the rebound
        moves with the design.

        Returns
        -------
        float
            The horizon (s).
        """
        if math.isfinite(self.t_next):
            return self.t_next
        reach = max(self.part_end, self.t_top) - self.t0
        return self.t0 + (2.0 if self.later else 1.25) * reach + 0.02


def run_windows(pulse: pulses.Pulse, tr, split: bool = False) -> list[Window]:
    """The exact run's windows: one per pulse of a :class:`~seatopt.pulses.Sequence` (one
    for a single deceleration), each but the last cut again at its largest stroke.

    The NLP chains the windows: each starts from the previous one's end state, with the
    largest distortion so far fixed (the distortion at its start if it starts at an
    unloading, else the previous window's).  The NLP's memoryless force law is exact
    while the seat loads; after an unloading it would retrace the plateau instead of the
    elastic line.  From a cut on, the fixed memory of a later window is exact until the
    seat unloads again beyond it — so a deceleration that a later one follows is cut
    where its largest stroke is reached (the seat unloads there and, by the definition of
    that stroke, stays below it until the next deceleration starts).

    With ``split``, a window is also cut where the seat unloads before its largest
    stroke (it reloads later).  Measured on Table I transport 50 ft/s: the least-peak
    seat (19.5 Hz) yields, unloads at 0.2 mm past its elastic limit and reloads 15 ms
    later; one memoryless window misread its stroke by about 0.8 mm.  The cuts cost NLP
    size and IPOPT iterations, so the solver uses them only once an uncut round fails to
    verify or for a probe whose run unloads (see :func:`seatopt.sizing.local.from_start`);
    not with a spine model, whose states a cut would restart.  Cuts closer than
    :data:`CUT_GAP` to the window's start, to each other or to the largest stroke are
    dropped: they would only make windows too short to mesh.

    Parameters
    ----------
    pulse : seatopt.physics.pulses.Pulse
        The pulse of the run (a secondary, if any, at the run's start).
    tr : Trajectory
        The exact run (:func:`seatopt.physics.simulate.simulate`): times ``t``,
        distortions ``x`` and ``events``.
    split : bool
        Cut at unloadings before the largest stroke too.

    Returns
    -------
    list of Window
        The windows in time order.
    """
    parts = pulse.pulses if isinstance(pulse, pulses.Sequence) else (pulse,)
    starts = [0.0] + [p.start for p in parts[1:]]
    out = []
    for k, part in enumerate(parts):
        t0, t_next = starts[k], (starts[k + 1] if k + 1 < len(parts) else math.inf)
        inside = (tr.t >= t0) & (tr.t < t_next)
        t_top = float(tr.t[inside][np.argmax(tr.x[inside])]) if inside.any() else t0
        bounds = [t0]
        for e in tr.events if split else ():
            if e.kind == "unloading" and bounds[-1] + CUT_GAP < e.t < t_top - CUT_GAP:
                bounds.append(e.t)
        bounds = bounds[: MAX_CUTS + 1]
        if math.isfinite(t_next) and bounds[-1] + CUT_GAP < t_top < t_next - CUT_GAP:
            bounds.append(t_top)
        bounds.append(t_next)
        for a, b in zip(bounds, bounds[1:], strict=False):
            top = t_top if b in (t_next, t_top) else b
            at_top = a == t_top and a > t0
            out.append(Window(a, b, part.end, top, a > t0, k > 0 and b == t_next, at_top))
    return out


MAX_CUTS = 3  # unloadings before the largest stroke that start a window of their own


CUT_GAP = 1e-3  # s; the shortest window a cut may make


def exact_case(problem: Sizing, values: dict, case: LoadCase, refine: bool = True) -> Exact:
    """The design's exact figures on the load case from the batch simulator: at the worst
    secondary start to 1e-6 s where it may start anywhere (``refine``; without it, the
    best start of the dense sweep alone, a screening's figure), else at the case's own.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    values : dict
        The design, {axis: {parameter: SI value}}.
    case : LoadCase
        The load case.
    refine : bool
        Refine the worst secondary start to 1e-6 s.

    Returns
    -------
    Exact
        The design's exact figures on the case.

    Raises
    ------
    ValueError
        If the exact simulation at the case's own start cannot finish.
    """
    axis = problem.axis(case.axis)
    seat = axis.seat(values[axis.name], problem.mass, 1e-4)
    spine = axis.dri_limit is not None
    mass, weight, v0, g = problem.mass, case.weight, case.v0, problem.g
    runs = Runs(problem, values, case)
    pulse = case.pulse
    if not (worst_timing(case) and isinstance(pulse, pulses.Composite)):
        r = batch.simulate(seat, pulse, mass=mass, weight=weight, v0=v0, g=g, dri=spine)
        if not bool(r.ok):
            raise ValueError(f"load case {case.name}: the exact simulation could not finish")
        return Exact(
            peak=float(r.peak),
            stroke=float(r.max_stroke),
            broke=bool(r.broke),
            post_elastic=float(r.post_elastic_energy),
            bottomed=bool(r.bottomed),
            peak_start=None,
            stroke_start=None,
            runs=runs,
            dri=float(r.dri) if spine else 0.0,
        )
    figures = ("stroke", "peak_g") + (("dri",) if spine else ())
    wc = batch.worst_case(
        seat, pulse, mass=mass, of=figures, weight=weight, v0=v0, g=g, refine=refine
    )
    top = wc["stroke"].result
    return Exact(
        peak=wc["peak_g"].value * problem.g,
        stroke=wc["stroke"].value,
        broke=wc.broke,
        post_elastic=float(top.post_elastic_energy),
        bottomed=wc.bottomed,
        peak_start=wc["peak_g"].start[0],
        stroke_start=wc["stroke"].start[0],
        runs=runs,
        dri=wc["dri"].value if spine else 0.0,
    )


def objective_value(problem: Sizing, values: dict, exact: list[Exact]) -> float:
    """The problem's objective for a design from its exact figures.

    Parameters
    ----------
    problem : Sizing
        The sizing problem (its ``objective``).
    values : dict
        The design, {axis: {parameter: SI value}}.
    exact : list of Exact
        The design's exact figures, one per load case.

    Returns
    -------
    float
        The largest peak over the load cases in g for ``"peak_g"``, else the seat mass
        (kg, :func:`seatopt.sizing.model.seat_mass`).
    """
    if problem.objective == "peak_g":
        return max(e.peak for e in exact) / problem.g
    return seat_mass(problem, values)


# A design whose exact violation (relative, see violation) is at most this is feasible:
# room for rounding in the exact figures, far below what verification tells apart.
FEASIBLE = 1e-9


def violation(problem: Sizing, exact: list[Exact]) -> float:
    """Largest relative violation of the exact constraints.

    Parameters
    ----------
    problem : Sizing
        The sizing problem (its axes' limits).
    exact : list of Exact
        A design's exact figures, one per load case.

    Returns
    -------
    float
        The largest positive :func:`excess` (0 when every limit holds; the design is
        feasible up to :data:`FEASIBLE`).
    """
    return max(excess(problem, exact), 0.0)


def excess(problem: Sizing, exact: list[Exact]) -> float:
    """Largest relative excess of the exact figures over their limits: positive where a
    limit is exceeded (1 for a break or a bottoming), minus the least relative slack
    where every limit holds."""
    worst = -math.inf
    for case, e in zip(problem.load_cases, exact, strict=True):
        axis = problem.axis(case.axis)
        worst = max(
            worst,
            e.stroke / axis.stroke_limit - 1.0,
            1.0 if e.broke else -math.inf,
            1.0 if e.bottomed else -math.inf,
        )
        if axis.peak_limit is not None:
            worst = max(worst, e.peak / axis.peak_limit - 1.0)
        if axis.dri_limit is not None:
            worst = max(worst, e.dri / axis.dri_limit - 1.0)
    return worst


def reference_run(problem: Sizing, values: dict, case: LoadCase, start: float | None):
    """The reference simulation (trajectory and events) of a design on a load case at one
    secondary start."""
    axis = problem.axis(case.axis)
    seat = axis.seat(values[axis.name], problem.mass, 1e-4)
    return simulate(
        seat,
        scenario_pulse(case, start),
        mass=problem.mass,
        weight=case.weight,
        v0=case.v0,
        g=problem.g,
    )


class Row(NamedTuple):
    """A screened design: its exact violation (0 when feasible), objective, scaled design
    and exact figures per load case.

    Parameters
    ----------
    violation : float
        The exact violation (:func:`violation`), 0 when feasible.
    objective : float
        The objective (:func:`objective_value`): g or kg.
    s : numpy.ndarray
        The scaled design, in [0, 1] per free parameter.
    exact : list of Exact
        The exact figures, one per load case.
    excess : float
        The largest relative excess over the limits (:func:`excess`): negative, the least
        slack, when feasible.
    """

    violation: float
    objective: float
    s: np.ndarray
    exact: list[Exact]
    excess: float = 0.0

    @property
    def key(self) -> tuple:
        """Feasible first by objective, the roomier first where objectives tie (an
        elastic–plastic seat's peak is its strength over a whole region of the box), then
        the infeasible by violation."""
        infeasible = self.violation > FEASIBLE
        if infeasible:
            return (True, self.violation, 0.0)
        return (False, self.objective, self.excess)


def exact_row(problem: Sizing, free: list[Free], s: np.ndarray, refine: bool = True):
    """The :class:`Row` of one design, or None if it cannot be simulated;
    without ``refine``, at the best start of the dense sweep (see :func:`exact_case`).

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    s : numpy.ndarray
        The scaled design.
    refine : bool
        Refine the worst secondary start to 1e-6 s.

    Returns
    -------
    Row or None
        The design's row; None where the force laws refuse the design or a run cannot
        finish.
    """
    values = design_values(problem, free, s)
    try:
        exact = [exact_case(problem, values, c, refine) for c in problem.load_cases]
    except ValueError:
        return None  # an inconsistent corner of the box (e.g. break inside the elastic range)
    return row(problem, values, s, exact)


def same_start(a: float | None, b: float | None) -> bool:
    """Whether two secondary starts are the same, to 1e-9 s.

    Parameters
    ----------
    a, b : float or None
        Secondary starts (s); None for a fixed start.

    Returns
    -------
    bool
        True if both are None, or both are given and less than 1e-9 s apart.
    """
    return a == b or (a is not None and b is not None and abs(a - b) < 1e-9)


def same_maximum(case: LoadCase, a: float | None, b: float | None) -> bool:
    """Whether two secondary starts of a load case are one maximum of a figure: closer than
    the worst-timing sweep's step (a sixteenth of the secondary's width), the resolution
    at which :func:`seatopt.physics.batch.worst_case` tells maxima apart.

    Parameters
    ----------
    case : LoadCase
        The load case (its secondary's width).
    a, b : float or None
        Secondary starts (s); None for a fixed start.

    Returns
    -------
    bool
        True if both are None, or both are given and within the sweep's step (1e-9 s for
        a case whose start is fixed).
    """
    if a is None or b is None:
        return a is b
    pulse = case.pulse
    if not (worst_timing(case) and isinstance(pulse, pulses.Composite)):
        return abs(a - b) <= 1e-9
    return abs(a - b) <= max(pulse.secondaries[0].width / 16, 1e-9)


def row(problem: Sizing, values: dict, s: np.ndarray, exact: list[Exact]) -> Row:
    """The :class:`Row` of a design from its exact figures.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    values : dict
        The design, {axis: {parameter: SI value}}.
    s : numpy.ndarray
        The same design, scaled.
    exact : list of Exact
        Its exact figures, one per load case.

    Returns
    -------
    Row
        The design's violation, objective, excess and figures.
    """
    over = excess(problem, exact)
    return Row(max(over, 0.0), objective_value(problem, values, exact), s, exact, over)
