"""Brute-force optima of sizing problems, by the exact simulator alone.

The reference against which the optimiser's answers are judged: a dense search of the same
design space, every design evaluated by the exact simulator.  Nothing here uses
:mod:`seatopt.solve`'s internals: a design's force law is built from :mod:`seatopt.seats`
with the grid's values, every load case is run by :func:`seatopt.physics.simulate.simulate`, and a
design is feasible when the exact figures meet the axis's limits (stroke, peak tolerance,
no break, no bottoming).  Only the problem's description is read from the
:class:`seatopt.solve.Sizing` (its axes, load cases, occupant and mass model are data).

Search.  Every axis of the shipped problems has one *force* parameter (strength, crush force,
preload) and at most one other (natural frequency, absorber stroke, soft frequency).

- :func:`profile_minimum` (elastic–plastic and crushable axes).  At a fixed value of the
  other parameter the objective does not fall as the force rises (an elastic–plastic seat
  with plateau = strength never holds more than its strength, and holds exactly that once it
  yields; mass grows with the force), so the best design there is the least force whose
  exact figures are feasible.  That force is found by a scan of the force range followed by
  bisection in the first feasible cell (:func:`least_feasible`); the profile over the other
  parameter is then scanned on a grid and refined by a bounded Brent search around its best
  grid point and around the next two best local minima of the grid (the profile over the
  natural frequency has shallow local minima a few 1e-4 apart).
- :func:`zoom_minimum` (duplex axes, where the peak is not monotone in the preload): a dense
  2-D grid, then grids zooming on the best point.

Separability.  When the axes share no parameter and every load case loads one axis, a
least-mass problem is the sum of one least-mass problem per axis (the mass is a sum of
per-axis terms and every constraint involves one axis only), and a least-peak problem's
optimum is the largest per-axis least peak; :func:`brute_force` grids each axis alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import minimize_scalar

from seatopt import pulses, seats
from seatopt.physics.simulate import simulate
from seatopt.sizing import Axis, LoadCase, Sizing, Var

__all__ = [
    "Best",
    "Figures",
    "brute_force",
    "case_figures",
    "force_law",
    "least_feasible",
    "profile_minimum",
    "zoom_minimum",
]

FORCE_KEYS = ("strength", "crush_force", "preload")
REFINED_MINIMA = 3  # the profile over f_n has shallow local minima a few 1e-4 apart
BISECTION_RTOL = 1e-5  # of the force range (3e-4 g in 8-40 g): below every test tolerance


@dataclass(frozen=True)
class Figures:
    """Exact figures of one design on one load case (worst over the secondary timings)."""

    peak: float  # occupant deceleration, m/s²
    stroke: float  # largest distortion, m
    failed: bool  # broke or bottomed


@dataclass
class Best:
    """A brute-force optimum.

    ``value`` is the best objective found (the refined search), ``grid_value`` the best on
    the search's own grid before refinement: their difference shows how much the grid's
    resolution is worth.  ``design`` holds SI values by axis; ``simulations`` counts runs.
    For one axis of a least-mass problem the values are that axis's share, without the base.
    """

    value: float
    grid_value: float
    design: dict[str, dict[str, float]] = field(default_factory=dict)
    simulations: int = 0


class _Counter:
    """Counts exact simulations (the cost of a brute-force search)."""

    def __init__(self):
        self.n = 0

    def run(self, seat, pulse, case: LoadCase, mass: float, g: float):
        self.n += 1
        return simulate(seat, pulse, mass=mass, weight=case.weight, v0=case.v0, g=g)


def force_law(axis: Axis, values: dict[str, float], mass: float) -> seats.ForceLaw:
    """The force law of ``axis``'s family with its fixed parameters and ``values`` (SI).

    Parameters follow docs/problem-format.md: stiffness from the natural frequency by Eq. 4,
    k = (2π f_n)² m; plateau defaults to the strength; a crushable absorber's stroke to the
    axis's stroke limit and its onset stiffness to the axis's ``stiffness``.
    """
    p = {k: v for k, v in axis.params.items() if not isinstance(v, Var)} | values
    common = dict(slack=axis.slack, damping_ratio=axis.damping_ratio)
    if axis.law == "elastic":
        k = seats.stiffness_from_frequency(p["natural_frequency"], mass)
        return seats.Elastic(stiffness=k, **common)
    if axis.law == "elastic-plastic":
        return seats.ElasticPlastic(
            stiffness=seats.stiffness_from_frequency(p["natural_frequency"], mass),
            strength=p["strength"],
            plateau=p.get("plateau", p["strength"]),
            hardening=axis.hardening,
            break_stroke=p.get("break_stroke", math.inf),
            **common,
        )
    if axis.law == "duplex":
        return seats.Duplex(
            stiffness=seats.stiffness_from_frequency(p["natural_frequency"], mass),
            preload=p["preload"],
            soft_stiffness=seats.stiffness_from_frequency(p["soft_frequency"], mass),
            **common,
        )
    return seats.Crushable(
        crush_force=p["crush_force"],
        stroke=p.get("stroke", axis.stroke_limit),
        stiffness=axis.stiffness,
        **common,
    )


def case_figures(
    seat: seats.ForceLaw,
    case: LoadCase,
    mass: float,
    g: float,
    counter: _Counter,
    with_peak: bool = True,
    timings: int = 17,
) -> Figures:
    """Exact figures of ``seat`` on ``case``.

    With ``case.worst`` the secondary pulse may start anywhere in its window: the stroke (and
    the peak, if ``with_peak``; else it is reported as nan) is maximised over ``timings``
    evenly spaced starts, then by a bounded Brent search between the neighbours of the best
    start (to 1e-5 s).
    """
    if not (case.worst and isinstance(case.pulse, pulses.Composite)):  # no timing to choose
        tr = counter.run(seat, case.pulse, case, mass, g)
        return Figures(tr.peak, tr.max_stroke, tr.broke or tr.bottomed)
    runs: dict[float, object] = {}

    def run(start: float):
        if start not in runs:
            runs[start] = counter.run(seat, case.pulse.with_secondary_start(start), case, mass, g)
        return runs[start]

    lo, hi = case.pulse.secondary_window()
    starts = np.linspace(lo, hi, timings)
    worst = {"peak": math.nan}
    for key in ("peak", "max_stroke") if with_peak else ("max_stroke",):
        values = [getattr(run(float(s)), key) for s in starts]
        i = int(np.argmax(values))
        a, b = starts[max(i - 1, 0)], starts[min(i + 1, timings - 1)]
        res = minimize_scalar(
            lambda s, key=key: -getattr(run(float(s)), key),
            bounds=(a, b),
            method="bounded",
            options={"xatol": 1e-5},
        )
        worst[key] = max(values[i], -float(res.fun))
    failed = any(tr.broke or tr.bottomed for tr in runs.values())
    return Figures(worst["peak"], worst["max_stroke"], failed)


def _capacity(axis: Axis, seat: seats.ForceLaw) -> float:
    """Energy the seat can absorb beyond its elastic limit (J), from the law's parameters.

    Crushable: F_c·(S − F_c/k), the crush force over the stroke beyond the elastic onset.
    Elastic–plastic: F_p·(x_e − x_d) + ½h·(x_e − x_d)² to x_e, the break stroke or, for a
    seat that never breaks, the stroke limit less the slack (docs/problem-format.md).
    Otherwise 0.
    """
    if axis.law == "crushable":
        return seat.crush_force * (seat.stroke - seat.crush_force / seat.stiffness)
    if axis.law == "elastic-plastic":
        end = (
            seat.break_stroke
            if math.isfinite(seat.break_stroke)
            else axis.stroke_limit - axis.slack
        )
        run = max(end - seat.strength / seat.stiffness, 0.0)
        return seat.plateau * run + 0.5 * seat.hardening * run**2
    return 0.0


def axis_mass(problem: Sizing, axis: Axis, seat: seats.ForceLaw) -> float:
    """The mass one axis adds to the seat's base by the documented mass model
    (docs/problem-format.md): per_strength·(strength, crush force or preload) +
    per_stiffness·k + capacity/specific energy.  The base is the seat's frame, counted once
    per problem (:func:`brute_force` adds it)."""
    mm = problem.mass_model
    force = {"elastic-plastic": "strength", "crushable": "crush_force", "duplex": "preload"}
    f = getattr(seat, force[axis.law]) if axis.law in force else 0.0
    absorber = 0.0 if math.isinf(mm.sea) else _capacity(axis, seat) / mm.sea
    return mm.per_strength * f + mm.per_stiffness * seat.stiffness + absorber


def _prefix(case: LoadCase) -> LoadCase:
    """The load case cut to its first deceleration (a relaxation: the figures of a run's
    first part never exceed those of the whole run)."""
    if isinstance(case.pulse, pulses.Sequence):
        return replace(case, pulse=case.pulse.pulses[0])
    return case


class _AxisEvaluator:
    """Exact feasibility and objective of designs of one axis."""

    def __init__(self, problem: Sizing, axis: Axis, timings: int = 17):
        self.problem, self.axis, self.timings = problem, axis, timings
        self.cases = [c for c in problem.load_cases if c.axis == axis.name]
        self.counter = _Counter()
        self._memo: dict = {}  # the profile's refinement revisits its designs

    def figures(
        self, values: dict[str, float], relaxed: bool = False, with_peak: bool = True
    ) -> list[Figures] | None:
        """Exact figures per load case (None for an inconsistent design).  Feasibility needs
        the worst-timing peak only when the axis has a peak limit, so a search may skip it
        (it is half the cost of a worst-timing case)."""
        with_peak = with_peak or self.axis.peak_limit is not None
        key = (tuple(sorted(values.items())), relaxed, with_peak)
        if key not in self._memo:
            self._memo[key] = self._figures(values, relaxed, with_peak)
        return self._memo[key]

    def _figures(self, values, relaxed: bool, with_peak: bool) -> list[Figures] | None:
        try:
            seat = force_law(self.axis, values, self.problem.mass)
        except ValueError:
            return None  # an inconsistent corner of the box (stroke inside the elastic onset)
        cases = [_prefix(c) for c in self.cases] if relaxed else self.cases
        p = self.problem
        return [
            case_figures(seat, c, p.mass, p.g, self.counter, with_peak, self.timings)
            for c in cases
        ]

    def feasible(self, figs: list[Figures] | None) -> bool:
        if figs is None:
            return False
        a = self.axis
        return all(
            f.stroke <= a.stroke_limit
            and not f.failed
            and (a.peak_limit is None or f.peak <= a.peak_limit)
            for f in figs
        )

    def objective(self, values: dict[str, float], figs: list[Figures]) -> float:
        if self.problem.objective == "peak_g":
            return max(f.peak for f in figs) / self.problem.g
        return axis_mass(self.problem, self.axis, force_law(self.axis, values, self.problem.mass))


def least_feasible(
    fits: Callable[[float], bool], lo: float, hi: float, step: float, tol: float
) -> float | None:
    """Least x in [lo, hi] with ``fits(x)``, to ``tol``, or None.

    Scans lo, lo + step, ... for the first feasible level, then bisects between it and the
    level below.  The answer is exact (to the tolerance) unless a feasible island narrower
    than ``step`` lies below the first feasible level: monotone feasibility is not assumed.
    """
    below, level = None, lo
    while True:
        if fits(level):
            break
        below = level
        if level >= hi:
            return None
        level = min(level + step, hi)
    if below is None:
        return level
    while level - below > tol:
        mid = 0.5 * (below + level)
        if fits(mid):
            level = mid
        else:
            below = mid
    return level


def _split(axis: Axis) -> tuple[str, Var, str | None, Var | None]:
    free = {k: v for k, v in axis.params.items() if isinstance(v, Var)}
    force = [k for k in free if k in FORCE_KEYS]
    other = [k for k in free if k not in FORCE_KEYS]
    if len(force) != 1 or len(other) > 1:
        raise ValueError(
            f"axis {axis.name}: the brute force needs one free force and at most one other "
            f"free parameter, got {sorted(free)}"
        )
    o = other[0] if other else None
    return force[0], free[force[0]], o, (free[o] if o else None)


def profile_minimum(
    problem: Sizing,
    axis: Axis,
    points: int = 28,
    scan: int = 16,
    fine_step: float = 0.0,
    timings: int = 17,
) -> Best:
    """Least objective of one axis by the force profile (see the module docstring).

    Parameters
    ----------
    points : int
        Grid of the other parameter (natural frequency, stroke) before the Brent refinement.
    scan : int
        Levels of the force scan before bisection.
    fine_step : float
        For a load case with a second deceleration (a pulse sequence), feasibility need not
        be monotone in the force: the least force feasible for the first deceleration alone
        (a lower bound) is found first, and the whole sequence is then scanned upward from
        there in steps of ``fine_step`` (N) before bisecting.
    timings : int
        Secondary-pulse starts swept (before a Brent search) for a worst-timing load case.
    """
    ev = _AxisEvaluator(problem, axis, timings)
    key, var, other, ovar = _split(axis)
    sequence = any(isinstance(c.pulse, pulses.Sequence) for c in ev.cases)
    if sequence and not fine_step > 0:
        raise ValueError("profile_minimum: a second deceleration needs a fine_step (N)")

    def at(x: float) -> tuple[float, dict[str, float]]:
        base = {} if other is None else {other: x}

        def fits(relaxed: bool):
            return lambda f: ev.feasible(ev.figures(base | {key: f}, relaxed, with_peak=False))

        span = var.hi - var.lo
        tol = BISECTION_RTOL * span
        f = least_feasible(fits(True), var.lo, var.hi, span / scan, tol)
        if f is not None and sequence:
            f = least_feasible(fits(False), f, var.hi, fine_step, tol)
        if f is None:
            return math.inf, {}
        values = base | {key: f}
        return ev.objective(values, ev.figures(values)), values

    if other is None:
        value, design = at(0.0)
        return Best(value, value, {axis.name: design}, ev.counter.n)
    grid = np.linspace(ovar.lo, ovar.hi, points)
    found = [at(float(x)) for x in grid]
    scores = np.array([v for v, _ in found])
    if not np.isfinite(scores).any():
        return Best(math.inf, math.inf, {}, ev.counter.n)
    grid_value = float(np.min(scores))
    cap = 10.0 * float(np.max(scores[np.isfinite(scores)]))  # Brent needs finite values
    best_value, best_design = min(found, key=lambda r: r[0])
    for i in _local_minima(scores, REFINED_MINIMA):
        res = minimize_scalar(
            lambda x: min(at(float(x))[0], cap),
            bounds=(grid[max(i - 1, 0)], grid[min(i + 1, points - 1)]),
            method="bounded",
            options={"xatol": 1e-5 * (ovar.hi - ovar.lo)},
        )
        value, design = at(float(res.x))
        if value < best_value:
            best_value, best_design = value, design
    return Best(best_value, grid_value, {axis.name: best_design}, ev.counter.n)


def _local_minima(scores: np.ndarray, count: int) -> list[int]:
    """Indices of the ``count`` lowest finite local minima of a profile on a grid."""
    n = scores.size
    idx = [
        i
        for i in range(n)
        if np.isfinite(scores[i])
        and (i == 0 or scores[i] <= scores[i - 1])
        and (i == n - 1 or scores[i] <= scores[i + 1])
    ]
    return sorted(idx, key=lambda i: scores[i])[:count]


def zoom_minimum(problem: Sizing, axis: Axis, points: int = 25, zooms: int = 3) -> Best:
    """Least objective of one axis over its two free parameters by grids.

    A ``points`` × ``points`` grid over the box; then ``zooms`` times a 9 × 9 grid over the
    two grid cells either side of the best point so far (each zoom 4 times finer), so the
    final spacing is the box over (points − 1)·4^zooms.  Infeasible designs score inf.
    """
    ev = _AxisEvaluator(problem, axis)
    free = [(k, v) for k, v in axis.params.items() if isinstance(v, Var)]
    if len(free) != 2:
        raise ValueError(f"axis {axis.name}: zoom_minimum needs two free parameters")
    (ka, va), (kb, vb) = free

    def score(a: float, b: float) -> float:
        values = {ka: a, kb: b}
        figs = ev.figures(values)
        return ev.objective(values, figs) if ev.feasible(figs) else math.inf

    def best_of(xa: np.ndarray, xb: np.ndarray) -> tuple[float, float, float]:
        rows = [(score(float(a), float(b)), float(a), float(b)) for a in xa for b in xb]
        return min(rows)

    ha, hb = (va.hi - va.lo) / (points - 1), (vb.hi - vb.lo) / (points - 1)
    value, a, b = best_of(np.linspace(va.lo, va.hi, points), np.linspace(vb.lo, vb.hi, points))
    grid_value = value
    for _ in range(zooms):
        xa = np.clip(np.linspace(a - 2 * ha, a + 2 * ha, 9), va.lo, va.hi)
        xb = np.clip(np.linspace(b - 2 * hb, b + 2 * hb, 9), vb.lo, vb.hi)
        value, a, b = min((value, a, b), best_of(np.unique(xa), np.unique(xb)))
        ha, hb = ha / 4, hb / 4
    return Best(value, grid_value, {axis.name: {ka: a, kb: b}}, ev.counter.n)


def brute_force(problem: Sizing, **options) -> Best:
    """The brute-force optimum of a sizing problem, axis by axis (exact when the axes share
    no parameter, see the module docstring); a mass includes the base once.  ``options``
    go to :func:`profile_minimum` (duplex axes use :func:`zoom_minimum`)."""
    parts = []
    for axis in problem.axes:
        if axis.law == "duplex":
            parts.append(zoom_minimum(problem, axis))
        else:
            parts.append(profile_minimum(problem, axis, **options))
    design = {k: v for p in parts for k, v in p.design.items()}
    runs = sum(p.simulations for p in parts)
    if problem.objective == "peak_g":
        return Best(max(p.value for p in parts), max(p.grid_value for p in parts), design, runs)
    base = problem.mass_model.base
    return Best(
        base + sum(p.value for p in parts), base + sum(p.grid_value for p in parts), design, runs
    )
