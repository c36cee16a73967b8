"""An independent optimum of a sizing problem: a grid and local refinement on the batch
simulator alone, never the NLP.

Nothing of :mod:`seatopt.sizing`'s solver is used: a design's force law comes from
:func:`bruteforce.force_law`, its mass from :func:`bruteforce.axis_mass` (the documented
mass model), every figure from :mod:`seatopt.batch` (the worst secondary start by
:func:`seatopt.batch.worst_case`, or on the grid by a sweep at an eighth of the secondary's
width), and a design is feasible when the exact figures meet the axis's limits.

Search, axis by axis (the axes share no parameter and every load case loads one axis: the
least mass is the sum of the axes' least masses, the least peak the largest of the axes'
least peaks):

1. a full grid of the axis's free parameters (about :data:`GRID_DESIGNS` designs), every
   design simulated in one batch call per load case;
2. from each of the :data:`REFINED` best feasible grid designs that are two grid cells apart,
   COBYLA on the exact figures at the true worst start (the objective; the stroke, peak
   tolerance, break, bottoming and plateau ≤ strength margins as constraints), to 1e-6 of
   the box;
3. the best design COBYLA met that is feasible at its true worst start (the start design,
   a grid point, among them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import product

import numpy as np
from bruteforce import axis_mass, force_law
from scipy.optimize import minimize

from seatopt import batch, pulses
from seatopt.sizing import Axis, Sizing, Var

__all__ = ["Optimum", "exact_search", "figures", "violates"]

GRID_DESIGNS = 3000
GRID_STEP = 1.0 / 8  # the grid's sweep of a secondary start, in secondary widths
REFINED = 3


@dataclass
class Optimum:
    """The search's answer: ``value`` (g or kg; None if no design is feasible), ``design``
    {axis: {parameter: SI}}, ``grid_value`` (the grid's best) and the runs it took."""

    value: float | None
    design: dict = field(default_factory=dict)
    grid_value: float | None = None
    runs: int = 0


def _free(axis: Axis) -> list[tuple[str, Var]]:
    return [(k, v) for k, v in axis.params.items() if isinstance(v, Var)]


def _worst(case) -> bool:
    return case.worst and isinstance(case.pulse, pulses.Composite)


def figures(problem: Sizing, axis: Axis, values: dict) -> list[dict] | None:
    """Exact figures of a design of one axis per load case, at the true worst start
    (None: the force law refuses the design)."""
    try:
        seat = force_law(axis, values, problem.mass)
    except ValueError:
        return None
    out = []
    for case in (c for c in problem.load_cases if c.axis == axis.name):
        kw = dict(mass=problem.mass, weight=case.weight, v0=case.v0, g=problem.g)
        if _worst(case):
            wc = batch.worst_case(seat, case.pulse, of=("stroke", "peak_g"), **kw)
            out.append(
                dict(peak_g=wc["peak_g"].value, stroke=wc["stroke"].value, broke=wc.broke,
                     bottomed=wc.bottomed, seat=seat)
            )  # fmt: skip
        else:
            r = batch.simulate(seat, case.pulse, **kw)
            out.append(
                dict(peak_g=float(r.peak_g), stroke=float(r.max_stroke), broke=bool(r.broke),
                     bottomed=bool(r.bottomed), seat=seat)
            )  # fmt: skip
    return out


def _margins(problem: Sizing, axis: Axis, figs: list[dict]) -> list[float]:
    """Every constraint as a margin ≥ 0 when met (relative to its limit)."""
    out = []
    for f in figs:
        seat = f["seat"]
        out.append(1.0 - f["stroke"] / axis.stroke_limit)
        if axis.peak_limit is not None:
            out.append(1.0 - f["peak_g"] * problem.g / axis.peak_limit)
        x_end = min(getattr(seat, "break_stroke", math.inf), getattr(seat, "stroke", math.inf))
        if math.isfinite(x_end):  # the run must stay short of breaking or bottoming
            out.append((x_end + axis.slack - f["stroke"]) / axis.stroke_limit)
        out.append(-1.0 if (f["broke"] or f["bottomed"]) else 1.0)
    return out


def violates(problem: Sizing, axis: Axis, figs: list[dict] | None) -> bool:
    return figs is None or min(_margins(problem, axis, figs), default=1.0) < -1e-9


def _objective(problem: Sizing, axis: Axis, values: dict, figs: list[dict]) -> float:
    if problem.objective == "peak_g":
        return max(f["peak_g"] for f in figs)
    return axis_mass(problem, axis, figs[0]["seat"])


def _grid(problem: Sizing, axis: Axis, free) -> tuple[np.ndarray, np.ndarray]:
    """(designs (N, d) scaled, objective per design, inf where infeasible)."""
    per = max(2, round(GRID_DESIGNS ** (1.0 / len(free))))
    points = np.array(list(product(np.linspace(0.0, 1.0, per), repeat=len(free))))
    seats, keep = [], []
    for i, s in enumerate(points):
        try:
            seats.append(force_law(axis, _values(free, s), problem.mass))
            keep.append(i)
        except ValueError:
            pass
    points = points[keep]
    score = np.zeros(len(points))
    bad = np.zeros(len(points), dtype=bool)
    for case in (c for c in problem.load_cases if c.axis == axis.name):
        kw = dict(mass=problem.mass, weight=case.weight, v0=case.v0, g=problem.g)
        if _worst(case):
            lo, hi = case.pulse.secondary_window()
            width = case.pulse.secondaries[0].width
            starts = np.linspace(lo, hi, max(2, math.ceil((hi - lo) / (GRID_STEP * width)) + 1))
            res = batch.sweep(seats, case.pulse, starts, **kw)
            stroke, peak = res.max_stroke.max(axis=1), res.peak_g.max(axis=1)
            failed = res.broke.any(axis=1) | res.bottomed.any(axis=1) | ~res.ok.all(axis=1)
        else:
            res = batch.simulate(seats, case.pulse, **kw)
            stroke, peak, failed = res.max_stroke, res.peak_g, res.broke | res.bottomed | ~res.ok
        bad |= failed | (stroke > axis.stroke_limit)
        if axis.peak_limit is not None:
            bad |= peak * problem.g > axis.peak_limit
        score = np.maximum(score, peak)
    if problem.objective == "mass":
        score = np.array([axis_mass(problem, axis, s) for s in seats])
    score[bad] = np.inf
    return points, score


def _values(free, s) -> dict:
    return {k: v.lo + (v.hi - v.lo) * float(x) for (k, v), x in zip(free, s, strict=True)}


def _refine(problem: Sizing, axis: Axis, free, s0: np.ndarray) -> tuple[float, np.ndarray]:
    """COBYLA on the exact figures from s0: (objective, design), inf if none feasible."""
    memo: dict = {}

    def evaluate(s):
        key = tuple(np.round(np.clip(s, 0, 1), 12))
        if key not in memo:
            values = _values(free, np.clip(s, 0, 1))
            figs = figures(problem, axis, values)
            if figs is None:
                memo[key] = (math.inf, None)
            else:
                memo[key] = (
                    _objective(problem, axis, values, figs),
                    _margins(problem, axis, figs),
                )
        return memo[key]

    def plateau_gap(s):
        values = {k: v for k, v in axis.params.items() if not isinstance(v, Var)} | _values(
            free, s
        )
        if "plateau" not in values or "strength" not in values:
            return 1.0
        return (values["strength"] - values["plateau"]) / values["strength"]

    n_margins = len(evaluate(s0)[1])

    def margin(s, i):
        m = evaluate(s)[1]
        return -1.0 if m is None else m[i]  # a design the force law refuses

    cons = [{"type": "ineq", "fun": lambda s, i=i: margin(s, i)} for i in range(n_margins)]
    cons += [{"type": "ineq", "fun": lambda s, i=i: s[i]} for i in range(len(s0))]
    cons += [{"type": "ineq", "fun": lambda s, i=i: 1.0 - s[i]} for i in range(len(s0))]
    cons.append({"type": "ineq", "fun": plateau_gap})
    scale = abs(evaluate(s0)[0]) or 1.0
    minimize(
        lambda s: evaluate(s)[0] / scale if math.isfinite(evaluate(s)[0]) else 1e3,
        s0, method="COBYLA", constraints=cons,
        options={"rhobeg": 0.05, "tol": 1e-7, "maxiter": 600},
    )  # fmt: skip
    best, best_s = math.inf, s0
    for key, (obj, margins) in memo.items():  # the best feasible point COBYLA visited
        if margins is not None and min(margins, default=1.0) >= -1e-9 and obj < best:
            best, best_s = obj, np.array(key)
    return best, best_s


def exact_search(problem: Sizing) -> Optimum:
    """The optimum by grid and refinement (see the module docstring)."""
    total, design, grid_total = [], {}, []
    for axis in (a for a in problem.axes if any(c.axis == a.name for c in problem.load_cases)):
        free = _free(axis)
        points, score = _grid(problem, axis, free)
        if not np.isfinite(score).any():
            return Optimum(None)
        order = np.argsort(score)
        cell = 2.0 / max(2, round(GRID_DESIGNS ** (1.0 / len(free))) - 1)
        starts: list[np.ndarray] = []
        for i in order:
            if not np.isfinite(score[i]) or len(starts) >= REFINED:
                break
            if all(np.max(np.abs(points[i] - s)) >= cell for s in starts):
                starts.append(points[i])
        best, best_s = min((_refine(problem, axis, free, s) for s in starts), key=lambda r: r[0])
        if not math.isfinite(best):
            return Optimum(None)
        total.append(best)
        grid_total.append(float(score[order[0]]))
        design[axis.name] = _values(free, best_s)
    if problem.objective == "peak_g":
        return Optimum(max(total), design, max(grid_total))
    base = problem.mass_model.base
    return Optimum(base + sum(total), design, base + sum(grid_total))
