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
    """Whether the load case's secondary pulse may start anywhere (its worst start)."""
    return case.worst and isinstance(case.pulse, pulses.Composite) and bool(case.pulse.secondaries)


def scenario_pulse(case: LoadCase, start: float | None) -> pulses.Pulse:
    if start is None:
        return case.pulse
    return case.pulse.with_secondary_start(start)


class Runs:
    """The reference trajectories of one design on one load case, run on demand at a
    secondary start and kept: the NLP's windows and knots come from them, while every
    figure the solver judges by comes from the batch simulator (:func:`exact_case`)."""

    def __init__(self, problem: Sizing, values: dict, case: LoadCase):
        self.problem, self.values, self.case = problem, values, case
        self.spine = problem.axis(case.axis).dri_limit is not None
        self._runs: dict = {}

    def trajectory(self, start: float | None):
        key = None if start is None else round(float(start), 12)
        if key not in self._runs:
            self._runs[key] = reference_run(self.problem, self.values, self.case, start)
        return self._runs[key]

    def kinks(self, start: float | None) -> tuple[float, ...]:
        """The times of the run's events (the mesh's knots)."""
        return tuple(e.t for e in self.trajectory(start).events)

    def windows(self, start: float | None, split: bool = False) -> list[Window]:
        """The run's windows (:func:`_windows`); ``split`` cuts them at unloadings too,
        except with a spine model, whose states a cut would restart."""
        tr = self.trajectory(start)
        return run_windows(scenario_pulse(self.case, start), tr, split and not self.spine)


@dataclass
class Exact:
    """Exact figures of one design on one load case, at the worst secondary start where the
    secondary may start anywhere (:func:`seatopt.batch.worst_case`)."""

    peak: float
    stroke: float
    broke: bool
    post_elastic: float
    bottomed: bool
    peak_start: float | None  # the start of the largest peak
    stroke_start: float | None  # the start of the largest stroke
    runs: Runs  # the reference trajectories, on demand
    dri: float = 0.0  # the largest DRI over the starts (0 unless the axis limits it)


@dataclass(frozen=True)
class Window:
    """One deceleration of a load case's pulse as the exact run met it, or a piece of one
    (see :func:`_windows`): from t0 to t_next, the next window's start, which continues
    from this one's end state."""

    t0: float
    t_next: float
    part_end: float
    t_top: float  # when the largest stroke in the window is reached
    at_unloading: bool = False  # it starts where the seat unloads (a cut)
    later: bool = False  # it is a later deceleration's last window
    at_top: bool = False  # it starts at its deceleration's largest stroke (a moving cut)

    def t_end(self) -> float:
        """The transcription's horizon: the next window's start (whose state it hands
        on), else a quarter past the pulse or the largest stroke; a later deceleration
        gets twice its reach, since when the occupant meets it again after the rebound
        moves with the design."""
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
    verify or for a probe whose run unloads (see :func:`from_start`); not with a spine
    model, whose states a cut would restart.  Cuts closer than :data:`CUT_GAP` to the
    window's start, to each other or to the largest stroke are dropped: they would only
    make windows too short to mesh.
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
    best start of the dense sweep alone, a screening's figure), else at the case's own."""
    axis = problem.axis(case.axis)
    seat = axis.seat(values[axis.name], problem.mass, 1e-4)
    spine = axis.dri_limit is not None
    kw = dict(mass=problem.mass, weight=case.weight, v0=case.v0, g=problem.g)
    runs = Runs(problem, values, case)
    if not worst_timing(case):
        r = batch.simulate(seat, case.pulse, dri=spine, **kw)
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
    wc = batch.worst_case(seat, case.pulse, of=figures, refine=refine, **kw)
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
    if problem.objective == "peak_g":
        return max(e.peak for e in exact) / problem.g
    return seat_mass(problem, values)


# A design whose exact violation (relative, see violation) is at most this is feasible:
# room for rounding in the exact figures, far below what verification tells apart.
FEASIBLE = 1e-9


def violation(problem: Sizing, exact: list[Exact]) -> float:
    """Largest relative violation of the exact constraints (0 when all hold; feasible up
    to :data:`FEASIBLE`)."""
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
    and exact figures per load case."""

    violation: float
    objective: float
    s: np.ndarray
    exact: list[Exact]
    excess: float = 0.0  # see excess(): negative, the least slack, when feasible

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
    without ``refine``, at the best start of the dense sweep (see :func:`exact_case`)."""
    values = design_values(problem, free, s)
    try:
        exact = [exact_case(problem, values, c, refine) for c in problem.load_cases]
    except ValueError:
        return None  # an inconsistent corner of the box (e.g. break inside the elastic range)
    return row(problem, values, s, exact)


def same_start(a: float | None, b: float | None) -> bool:
    return a == b or (a is not None and b is not None and abs(a - b) < 1e-9)


def same_maximum(case: LoadCase, a: float | None, b: float | None) -> bool:
    """Whether two secondary starts of a load case are one maximum of a figure: closer than
    the worst-timing sweep's step (a sixteenth of the secondary's width), the resolution
    at which :func:`seatopt.batch.worst_case` tells maxima apart."""
    if a is None or b is None:
        return a is b
    width = case.pulse.secondaries[0].width if worst_timing(case) else 0.0
    return abs(a - b) <= max(width / 16, 1e-9)


def row(problem: Sizing, values: dict, s: np.ndarray, exact: list[Exact]) -> Row:
    """The :class:`Row` of a design from its exact figures."""
    over = excess(problem, exact)
    return Row(max(over, 0.0), objective_value(problem, values, exact), s, exact, over)
