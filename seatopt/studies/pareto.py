"""Pareto fronts of a sizing problem by the epsilon-constraint method.

A front plots two of a sizing problem's quantities against each other:

- ``peak_g``: the worst peak occupant deceleration over the load cases (g);
- ``stroke``: the largest seat distortion on an axis (m; ``stroke:vertical`` names the
  axis when the problem has several);
- ``mass``: the seat mass of the problem's mass model (kg).

One of the two is *minimised* (``peak_g`` or ``mass``, the objectives the optimiser knows)
while the other is *limited* by a value ε swept over a range (``stroke`` through the axis's
``stroke_limit``, ``peak_g`` through its ``peak_limit``)::

    {stroke, peak_g}:  minimise peak_g  subject to  stroke ≤ ε   (peak limits lifted)
    {stroke, mass}:    minimise mass    subject to  stroke ≤ ε   (peak limits kept)
    {peak_g, mass}:    minimise mass    subject to  peak ≤ ε     (stroke limits kept)

Every other limit of the problem stays as the file gives it, except a peak limit on a
plotted peak that is minimised (it would only cut the front off).  Each ε is one
:func:`seatopt.sizing.solve` of a :func:`dataclasses.replace` of the problem, and each
point's coordinates are the *exact simulator's* figures of its design (the ones the solver
verifies), not the NLP's.

Warm starts and parallel points
-------------------------------
The ε values increase, so a lower point (a tighter limit) has a design that meets a
higher point's limit as well: a feasible start.  The lowest point is solved from cold
(the problem's ``options.starts`` starts); every further point starts from the design of
the highest finished, verified point below it, with ``warm_starts`` starts (the
neighbour's design first, see :func:`seatopt.sizing.solve`).  With W workers a wave of W
points moves up the range, each started from the best-placed finished point, so only one
point is solved cold (more where the lowest points do not verify).  While worker
processes start (:attr:`seatopt.studies.executor.Executor.starting`, about 2 s of imports), this
process solves the lowest points itself, the cold one first.  Where a cold point still
goes to a worker, a cold solve with several starts takes several times a warm one; with a
worker to spare it is paired with a single-start solve of the same point, the wave goes on
from whichever finishes first, and the better of the two is kept (noted under ``seed``).

The least objective cannot rise when the limit is relaxed.  Once every point is started,
a verified point worse (by more than 0.1 %) than a verified point below it has stopped in
a worse local optimum: it is solved once more from its lower neighbour's design (unless
it started from that very design, kept under ``start_design``: the solve is
deterministic) and the better of the two is kept (the attempt is recorded under
``repair``).

A warm-started point follows its neighbour's basin, which need not be the best one at
its own limit.  Once every point is started, each point first solved from a neighbour is
solved once more cold, with all the problem's starts, and the better of the two is kept
(noted under ``check``; ``check=False`` skips this); the repairs above wait for the
checks.  Either start can end in the better basin (on the shipped fronts each does at
some points), so neither alone is enough.

Marks
-----
No point is dropped.  Each carries a ``mark``:

- ``front``: verified by the exact simulator and not dominated;
- ``dominated``: verified, but another verified point is no worse in both coordinates and
  better in one (comparisons with a tolerance of 0.1 % of the front's span in each
  coordinate, so that round-off does not make a point dominate its twin);
- ``unverified``, ``infeasible``, ``failed``: the solver's own status (see
  :mod:`seatopt.sizing`); such a point keeps its design and exact figures when it has them;
- ``error``: the solve raised; the error text is kept.

The limiting-performance bound of :mod:`seatopt.bounds` is drawn where the axes allow: the
least peak any seat (passive or active) can reach with a stroke, a curve on a
stroke–peak chart, a floor on a peak–mass chart (at the axis's stroke limit), and the least
stroke for the axis's peak limit on a stroke–mass chart.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
import time
import tomllib
from collections.abc import Sequence
from concurrent.futures import BrokenExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..physics.units import G0, UnitError, parse
from ..problem import ProblemError, SizingProblem
from ..results import result_json
from ..sizing import FEASIBLE, Sizing, solve

__all__ = [
    "QUANTITIES",
    "FrontSpec",
    "Front",
    "front_spec",
    "variant",
    "solve_point",
    "mark_points",
    "pareto",
    "limit_overlay",
    "design_chart_points",
    "figure",
    "write_outputs",
    "settings",
    "x_span",
    "display",
    "MAX_POINTS",
]

QUANTITIES: dict[str, tuple[str, str]] = {
    "peak_g": ("peak occupant deceleration", "g"),
    "stroke": ("largest seat distortion", "m"),
    "mass": ("seat mass", "kg"),
}
"""The quantities a front can plot: name → (description, SI unit as stored)."""

_DOMINANCE_TOL = 1e-3  # of the front's span in each coordinate
_LIMIT_DT = 2e-4  # s; the bound's zoh scheme at 0.2 ms differs from 0.1 ms by ~1e-6


# --------------------------------------------------------------------------- the front's spec


@dataclass(frozen=True)
class FrontSpec:
    """What a front sweeps: plotted quantities, the minimised one and the limited one.

    Attributes
    ----------
    x, y : str
        The plotted quantities as given (``"stroke"``, ``"peak_g"``, ``"stroke:vertical"``).
    objective : str
        The minimised quantity, ``"peak_g"`` or ``"mass"``.
    swept : str
        The limited quantity, ``"stroke"`` or ``"peak_g"``.
    axes : tuple of str
        The axes whose limit is ε (one for a stroke; one or all for a peak).
    limits : tuple of float
        The values of ε, SI (m or m/s²), increasing.
    """

    x: str
    y: str
    objective: str
    swept: str
    axes: tuple[str, ...]
    limits: tuple[float, ...]

    @property
    def swept_name(self) -> str:
        """The plotted name (``x`` or ``y``) of the limited quantity."""
        return self.x if _split(self.x)[0] == self.swept else self.y

    def key(self, i: int) -> str:
        """A checkpoint key naming the front and the point (stable from run to run)."""
        return f"{self.x}|{self.y}|{self.limits[i]:.12g}"


def _split(name: str) -> tuple[str, str | None]:
    base, _, axis = name.partition(":")
    return base, (axis or None)


def _check_quantity(sizing: Sizing, name: str, flag: str) -> tuple[str, str | None]:
    base, axis = _split(name)
    if base not in QUANTITIES:
        raise ValueError(
            f"{flag}: {name!r} is not a quantity of a front; use one of {list(QUANTITIES)}"
            " (stroke and peak_g may name an axis, e.g. stroke:vertical)"
        )
    names = [a.name for a in sizing.axes]
    if axis is not None and (base == "mass" or axis not in names):
        raise ValueError(
            f"{flag}: {name!r}: the axis must be one of the problem's axes {names}"
            + (" (mass is the whole seat's, it names no axis)" if base == "mass" else "")
        )
    return base, axis


def front_spec(
    sizing: Sizing,
    x: str,
    y: str,
    points: int,
    lo: float | None = None,
    hi: float | None = None,
) -> FrontSpec:
    """Check a front's quantities and build the list of ε values.

    Parameters
    ----------
    sizing : Sizing
        The problem (its limits give the default range).
    x, y : str
        Two different quantities of :data:`QUANTITIES`, one of them ``peak_g`` or ``mass``.
    points : int
        Number of ε values (≥ 2).
    lo, hi : float, optional
        The range of ε, SI.  Default: 0.5–1.5 times the axis's stroke limit for a stroke,
        0.75–1.5 times the smallest peak limit of the swept axes for a peak.

    Raises
    ------
    ValueError
        Naming the flag and the rule broken.
    """
    qx, ax_x = _check_quantity(sizing, x, "--x")
    qy, ax_y = _check_quantity(sizing, y, "--y")
    pair = {qx, qy}
    if len(pair) != 2:
        raise ValueError(f"--x/--y: a front needs two different quantities, got {x!r} twice")
    if not (isinstance(points, int) and points >= 2):
        raise ValueError(f"--points: a front needs at least 2 points, got {points!r}")
    objective = "peak_g" if pair == {"stroke", "peak_g"} else "mass"
    if objective == "mass" and not sizing.mass_model.priced:
        raise ValueError(
            "--x/--y: a front of mass needs the problem's [objective.mass_model] (base, "
            "per_strength, specific_energy or per_stiffness); without one every seat weighs 0 kg"
        )
    swept = ({"stroke", "peak_g", "mass"} & pair - {objective}).pop()
    swept_axis = ax_x if qx == swept else ax_y
    if objective == "peak_g" and (ax_x if qx == "peak_g" else ax_y) is not None:
        raise ValueError(
            "--x/--y: a minimised peak is the worst over all load cases; write peak_g "
            "without an axis"
        )
    names = tuple(a.name for a in sizing.axes)
    if swept_axis is not None:
        axes = (swept_axis,)
    elif swept == "peak_g":
        axes = names
    elif len(names) == 1:
        axes = names
    else:
        raise ValueError(
            f"--x/--y: the problem has axes {list(names)}; name the stroke's axis, "
            "e.g. stroke:vertical"
        )
    lo, hi = _default_range(sizing, swept, axes, lo, hi)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"--range: need 0 < low < high, got {lo:g} and {hi:g} (SI)")
    limits = tuple(float(v) for v in np.linspace(lo, hi, points))
    return FrontSpec(x, y, objective, swept, axes, limits)


def _default_range(sizing: Sizing, swept: str, axes, lo, hi) -> tuple[float, float]:
    if lo is not None and hi is not None:
        return float(lo), float(hi)
    chosen = [sizing.axis(a) for a in axes]
    if swept == "stroke":
        ref = chosen[0].stroke_limit
        return (0.5 * ref if lo is None else lo), (1.5 * ref if hi is None else hi)
    peaks = [a.peak_limit for a in chosen if a.peak_limit is not None]
    if not peaks:
        raise ValueError(
            "--range: the problem sets no peak limit to take a default range from; "
            'give one, e.g. --range "15 g" "30 g"'
        )
    ref = min(peaks)
    return (0.75 * ref if lo is None else lo), (1.5 * ref if hi is None else hi)


def variant(sizing: Sizing, spec: FrontSpec, eps: float | None) -> Sizing:
    """The problem of one point: the objective and ε set, a minimised peak's limit lifted.

    ``eps=None`` gives the problem with the front's objective and the file's own limits
    (the objective changed only; for the shipped optimum use the problem itself).
    """
    axes = []
    for a in sizing.axes:
        changes: dict[str, Any] = {}
        if spec.objective == "peak_g":
            changes["peak_limit"] = None
        if eps is not None and a.name in spec.axes:
            changes["stroke_limit" if spec.swept == "stroke" else "peak_limit"] = eps
        axes.append(dataclasses.replace(a, **changes))
    return dataclasses.replace(sizing, axes=tuple(axes), objective=spec.objective)


# --------------------------------------------------------------------------- one point


def _plain(value: Any) -> Any:
    """JSON-ready copy: numpy scalars and arrays to Python numbers and lists."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def _seat_mass(sizing: Sizing, design: dict) -> float:
    # The solver's own evaluation of the mass model (one definition of the mass).
    from ..sizing.model import seat_mass

    return float(seat_mass(sizing, design))


def solve_point(sizing: Sizing, starts: int, start: dict | None = None) -> dict:
    """Solve one point's problem; the JSON-ready record of the result.

    Parameters
    ----------
    sizing : Sizing
        The point's problem (:func:`variant`).
    starts : int
        As :func:`seatopt.sizing.solve`.
    start : dict, optional
        A design {axis: {parameter: SI}} to start from (a neighbour's optimum).

    Returns
    -------
    dict
        ``status``, ``verified``, ``message``, ``objective``, ``design``, ``load_cases``
        (exact figures), ``active``, ``solve_time_s``, and ``mass_kg`` of the design.
    """
    kw = {} if start is None else {"start": start}
    result = solve(sizing, starts=starts, **kw)
    record = _plain(result_json(result))
    record["mass_kg"] = _seat_mass(sizing, record["design"]) if record["design"] else None
    return record


def _coordinate(sizing: Sizing, name: str, record: dict) -> float | None:
    """A quantity's value from a point record's exact figures (None without a design)."""
    if not record.get("design") or not record.get("load_cases"):
        return None
    base, axis = _split(name)
    if base == "mass":
        return record["mass_kg"]
    cases = [lc for lc in record["load_cases"] if axis is None or lc["axis"] == axis]
    if base == "peak_g":
        return max(lc["peak_g"] for lc in cases)
    return max(lc["max_stroke_m"] for lc in cases)


def _point(sizing: Sizing, spec: FrontSpec, i: int | None, record: dict, warm: int | None):
    """A front point: ε, coordinates and the record (or the error text)."""
    error = record.get("error")
    status = "error" if error else record["status"]
    return {
        "index": i,
        "limit": None if i is None else spec.limits[i],
        "limit_quantity": spec.swept,
        "status": status,
        "verified": bool(record.get("verified")),
        "x": None if error else _coordinate(sizing, spec.x, record),
        "y": None if error else _coordinate(sizing, spec.y, record),
        "warm_start_from": warm,
        "mark": status,
        **({"error": error} if error else {"record": record}),
    }


def mark_points(points: list[dict]) -> None:
    """Set each point's ``mark``: front, dominated, or its status (see the module text).

    Dominance is among verified points with both coordinates: p is dominated if some q is
    no worse in both (q ≤ p + tol) and better in one (q < p − tol), tol being 0.1 % of the
    verified points' span in that coordinate.
    """
    ok = [p for p in points if p["status"] == "optimal" and p["x"] is not None]
    for p in points:
        p["mark"] = p["status"]
    if not ok:
        return
    xs, ys = np.array([p["x"] for p in ok]), np.array([p["y"] for p in ok])
    tx = _DOMINANCE_TOL * max(float(np.ptp(xs)), 1e-12 * max(1.0, float(np.max(np.abs(xs)))))
    ty = _DOMINANCE_TOL * max(float(np.ptp(ys)), 1e-12 * max(1.0, float(np.max(np.abs(ys)))))
    for p in ok:
        no_worse = (xs <= p["x"] + tx) & (ys <= p["y"] + ty)
        better = (xs < p["x"] - tx) | (ys < p["y"] - ty)
        p["mark"] = "dominated" if np.any(no_worse & better) else "front"


# --------------------------------------------------------------------------- the sweep


@dataclass
class Front:
    """A computed front (see the module docstring).

    Attributes
    ----------
    spec : FrontSpec
    points : list of dict
        One per ε, in ε order: ``index``, ``limit`` (ε, SI), ``status``, ``verified``,
        ``x``, ``y`` (SI, exact figures; None without a design), ``mark``,
        ``warm_start_from`` (the index of the neighbour it started from, or None), and
        ``record`` (the solve's result) or ``error`` (its text); where further solves
        were made, their notes ``seed``, ``check`` and ``repair`` (from where, objective,
        kept), and ``solved_cold`` once a cold solve of the point is done.  Points not
        computed (an interrupted run) are absent.
    optimum : dict or None
        The unmodified problem's optimum as a point (``index`` None), if asked for.
    title, source : str
        The problem's.
    interrupted : bool
        Ctrl-C, or a worker process that died, stopped the sweep; the points done are
        kept.
    stopped : str
        Why, when a worker process died (empty otherwise).
    wall_s : float
        Wall-clock time of the sweep (s).
    workers : str
        Where it ran.
    resumed : int
        Points taken from a checkpoint.
    warm, checked : bool
        Whether the points were warm-started from neighbours, and whether those were
        also solved from cold (see :func:`pareto`).
    """

    spec: FrontSpec
    points: list[dict] = field(default_factory=list)
    optimum: dict | None = None
    title: str = ""
    source: str = ""
    interrupted: bool = False
    stopped: str = ""
    wall_s: float = 0.0
    workers: str = ""
    resumed: int = 0
    warm: bool = True
    checked: bool = True

    def to_json(self) -> dict:
        """JSON-ready summary: spec, points (with designs), optimum and run facts."""
        spec = dataclasses.asdict(self.spec)
        spec["units"] = {
            "x": QUANTITIES[_split(self.spec.x)[0]][1],
            "y": QUANTITIES[_split(self.spec.y)[0]][1],
            "limits": "m" if self.spec.swept == "stroke" else "m/s^2",
        }
        return _plain(
            {
                "problem": self.source,
                "title": self.title,
                "spec": spec,
                "complete": not self.interrupted and len(self.points) == len(self.spec.limits),
                "interrupted": self.interrupted,
                "stopped": self.stopped,
                "wall_s": self.wall_s,
                "workers": self.workers,
                "resumed": self.resumed,
                "warm": self.warm,
                "checked": self.checked,
                "counts": self.counts(),
                "optimum": self.optimum,
                "points": self.points,
            }
        )

    def counts(self) -> dict[str, int]:
        """How many points carry each mark."""
        out: dict[str, int] = {}
        for p in self.points:
            out[p["mark"]] = out.get(p["mark"], 0) + 1
        return out

    def to_csv(self) -> str:
        """One row per point: ε, coordinates in SI and display units, mark, design."""
        params = sorted(
            {
                (axis, k)
                for p in self.points
                for axis, d in (p.get("record") or {}).get("design", {}).items()
                for k in d
            }
        )
        ux = QUANTITIES[_split(self.spec.x)[0]][1]
        uy = QUANTITIES[_split(self.spec.y)[0]][1]
        ul = "m" if self.spec.swept == "stroke" else "m_s2"
        head = [
            "index",
            f"limit_{self.spec.swept}_{ul}",
            f"x_{self.spec.x}_{ux}",
            f"y_{self.spec.y}_{uy}",
            "mark",
            "status",
            "verified",
            "warm_start_from",
            "solve_time_s",
        ] + [f"{axis}.{k}_{_PARAM_UNITS.get(k, 'SI')}" for axis, k in params]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(head)
        for p in self.points:
            rec = p.get("record") or {}
            design = rec.get("design") or {}
            w.writerow(
                [
                    p["index"],
                    _num(p["limit"]),
                    _num(p["x"]),
                    _num(p["y"]),
                    p["mark"],
                    p["status"],
                    p["verified"],
                    "" if p["warm_start_from"] is None else p["warm_start_from"],
                    _num(rec.get("solve_time_s")),
                ]
                + [_num(design.get(axis, {}).get(k)) for axis, k in params]
            )
        return buf.getvalue()


_PARAM_UNITS = {
    "strength": "N",
    "plateau": "N",
    "preload": "N",
    "crush_force": "N",
    "natural_frequency": "Hz",
    "soft_frequency": "Hz",
    "break_stroke": "m",
    "stroke": "m",
    "stiffness": "N_m",
}


def _num(v) -> str:
    return "" if v is None else f"{v:.9g}"


def _schedule(n: int, started: set[int], good: set[int], running: int, warm: bool = True):
    """The next point to start and the verified point to start it from.

    The limits increase with the index, so a lower point (a tighter limit) has a design
    that meets this point's limit too: a feasible start.  Hence: the lowest free point with
    a verified point below it, started from the highest such point; while none has and
    points still run, wait (None); else the lowest free point, from the nearest verified
    point above it if there is one, cold if not.  Without ``warm``, every point is cold.

    Returns
    -------
    tuple or None
        (index, neighbour index or None for a cold start), or None: wait.
    """
    free = [i for i in range(n) if i not in started]
    if not free:
        return None
    if not warm:
        return free[0], None
    for i in free:
        below = [j for j in good if j < i]
        if below:
            return i, max(below)
    if running:
        return None
    above = [j for j in good if j > free[0]]
    return free[0], (min(above) if above else None)


def _objective(spec: FrontSpec, p: dict) -> float | None:
    return p["x"] if _split(spec.x)[0] == spec.objective else p["y"]


def _verified(points: dict[int, dict]) -> set[int]:
    return {i for i, p in points.items() if p["status"] == "optimal" and p["x"] is not None}


OPTIMUM = "optimum"  # a repair's start: the shipped problem's optimum


def _repairs(
    spec: FrontSpec,
    points: dict[int, dict],
    busy: set[int],
    optimum: dict | None = None,
    g: float = 9.80665,
) -> list[tuple[int, int | str]]:
    """Points to solve again, each from its verified lower neighbour or from the shipped
    problem's ``optimum`` (a point of :func:`_point`; ``g`` converts its peak to the
    limits' m/s²): (index, neighbour or :data:`OPTIMUM`).

    The least objective cannot rise when the limit is relaxed (the feasible set grows), so
    a verified point worse than a verified point below it (by more than 0.1 %) stopped in a
    worse local optimum; its lower neighbour's design is a feasible start that may find the
    better one.  The verified optimum (solved with all starts) is such a point too, for
    every limit at or above its own swept figure: measured on the three-axis seat, whose
    warm-started front stayed in a basin 3-4 % above it.  A point there with no verified
    answer is solved again from the optimum too (on the three-axis seat, the 12.9 in
    point's sequence NLP ran out of iterations from its neighbour's design, 68 s, and
    ended unverified with the exact stroke a third of the NLP's).  Each point is repaired
    at most once, never from the start it was solved from, and never from a point that
    itself waits for a repair or is being solved.
    """
    good = sorted(_verified(points))
    out = []
    pending: set[int] = set()
    for lo, hi in zip(good, good[1:], strict=False):
        worse = _objective(spec, points[hi]) > _objective(spec, points[lo]) * (1 + 1e-3)
        # The solve is deterministic: from the design it already started from (the lower
        # neighbour's, unless a repair or seed has replaced it since), it would repeat.
        started = points[hi].get("start_design")
        same = started is not None and started == points[lo].get("record", {}).get("design")
        if worse and not same and "repair" not in points[hi] and hi not in busy:
            if lo not in pending and lo not in busy:
                out.append((hi, lo))
            pending.add(hi)
    reach = _reach(spec, optimum, g)
    bar = None if reach is None else _objective(spec, optimum) * (1 + 1e-3)
    for hi in sorted(points) if reach is not None else ():
        # A point with no verified answer (unverified, failed, or infeasible where the
        # optimum's design is feasible) is as much in need of a good start.
        worse = hi not in good or _objective(spec, points[hi]) > bar
        same = points[hi].get("start_design") == optimum["record"]["design"]
        free = hi not in pending and hi not in busy and "repair" not in points[hi]
        if free and worse and not same and spec.limits[hi] >= reach:
            out.append((hi, OPTIMUM))
    return out


def _reach(spec: FrontSpec, optimum: dict | None, g: float) -> float | None:
    """The verified optimum's own figure of the swept quantity, SI as the limits (None if
    it is not verified): every limit at or above it admits the optimum's design."""
    if optimum is None or optimum["status"] != "optimal" or optimum["x"] is None:
        return None
    value = optimum["x"] if spec.swept_name == spec.x else optimum["y"]
    return value * g if spec.swept == "peak_g" else value


def pareto(
    sizing: Sizing,
    spec: FrontSpec,
    *,
    executor=None,
    checkpoint=None,
    resume: bool = False,
    starts: int = 3,
    warm_starts: int = 1,
    warm: bool = True,
    check: bool = True,
    optimum: bool = False,
    title: str = "",
    source: str = "",
    label: str = "pareto",
) -> Front:
    """Compute a front: every ε solved, warm-started from its neighbour, exactly verified.

    Parameters
    ----------
    sizing : Sizing
        The problem.
    spec : FrontSpec
        From :func:`front_spec`.
    executor : seatopt.studies.executor.Executor, optional
        Where the points run (default: in this process).
    checkpoint : seatopt.studies.executor.Checkpoint, optional
        Every finished point is appended there; with ``resume`` the points it holds for
        this front (same quantities and ε) are taken instead of solved.
    starts : int
        Starts of a cold point (the problem's ``options.starts``).
    warm : bool
        Warm-start each point from a verified lower neighbour and repair a point that is
        worse than one below it (default); False solves every point cold, once.
    warm_starts : int
        Starts of a warm-started point (the neighbour's design is the first).
    check : bool
        Solve each warm-started point once more from cold, with ``starts`` starts, and
        keep the better (default; see the module docstring).
    optimum : bool
        Also solve the unmodified problem (its optimum is marked on the chart).

    Returns
    -------
    Front
        Ctrl-C returns what is done with ``interrupted=True`` instead of raising.
    """
    from .executor import Executor, Progress

    t0 = time.perf_counter()
    n = len(spec.limits)
    saved = checkpoint.load() if (checkpoint is not None and resume) else {}
    if checkpoint is not None and not resume:
        checkpoint.clear()
    points: dict[int, dict] = {}
    for i in range(n):
        # A point whose solve raised is tried again, and so is one whose companion solve
        # had not finished (provisional); a solver's verdict is a result.
        got = saved.get(spec.key(i))
        if got is not None and got["status"] != "error" and not got.get("provisional"):
            points[i] = got
    resumed = len(points)
    opt = saved.get(f"{spec.x}|{spec.y}|optimum") if optimum else None
    if opt is not None and opt["status"] == "error":
        opt = None
    own = executor is None
    ex = Executor() if own else executor
    run = _Sweep(
        ex, sizing, spec, starts, warm_starts, warm, points, check=check, optimum=opt
    )
    front = Front(
        spec,
        title=title,
        source=source,
        workers=repr(ex),
        resumed=resumed,
        warm=warm,
        checked=warm and check,
    )
    todo = n - len(points) + (1 if optimum and opt is None else 0)
    try:
        with Progress(todo, label) as bar:

            counted: set[int | None] = set()

            def record(key: str, point: dict, i: int | None) -> None:
                nonlocal opt
                if i is None:
                    opt = point
                if checkpoint is not None:
                    checkpoint.add(key, point)
                if i not in counted:  # a point's first answer; later solves improve it
                    counted.add(i)
                    bar.update()

            while ex.starting and (done := run.solve_here()) is not None:
                record(*done)  # the workers are not up yet: this process takes a point
            if optimum and opt is None:
                run.submit(None, None)
            while True:
                run.fill(_capacity(ex), bar)
                if not run.running:
                    break
                record(*run.finish(next(iter(ex.as_completed(list(run.running))))))
    except KeyboardInterrupt:
        front.interrupted = True
        ex.cancel(list(run.running))
    except BrokenExecutor as exc:
        # A worker process died (killed, out of memory) and took the pool with it: stop as
        # for Ctrl-C, keeping every point done; a resume solves the rest.
        front.interrupted = True
        front.stopped = f"a worker process died ({type(exc).__name__}: {exc})"
    finally:
        if own:
            ex.close()
    front.points = [points[i] for i in sorted(points)]
    front.optimum = opt
    mark_points(front.points)
    front.wall_s = time.perf_counter() - t0
    return front


def _capacity(ex) -> int:
    """How many points can run at once: 1 in this process, else the workers available."""
    if ex.kind == "local":
        return 1
    if ex.kind == "processes":
        return ex.workers
    return max(1, len(ex._client.scheduler_info().get("workers", {})))


@dataclass
class _Sweep:
    """The state of one front's sweep (see :func:`pareto`).

    A running task is (index, start_from, kind): ``"point"`` (a point's solve), ``"quick"``
    (a cold point's single-start companion, see :meth:`fill`), ``"check"`` (a warm
    point solved again from cold) or ``"repair"``; ``designs``
    holds the start design of each running task.
    """

    ex: Any
    sizing: Sizing
    spec: FrontSpec
    starts: int
    warm_starts: int
    warm: bool
    points: dict[int, dict] = field(default_factory=dict)
    check: bool = True  # solve each warm-started point once more from cold
    running: dict[Any, tuple[int | None, int | str | None, str]] = field(default_factory=dict)
    designs: dict[Any, dict | None] = field(default_factory=dict)
    optimum: dict | None = None  # the shipped problem's optimum, once solved
    further: int = 0  # solves of points already started: companions, checks, repairs

    def submit(self, i: int | None, start_from: int | str | None, kind: str = "point", ex=None):
        """Start point ``i`` (None: the unmodified problem) from point ``start_from``, on
        ``ex`` (default: the sweep's executor); returns the future."""
        spec = self.spec
        problem = self.sizing if i is None else variant(self.sizing, spec, spec.limits[i])
        source = self.optimum if start_from == OPTIMUM else self.points.get(start_from)
        start = None if start_from is None else source["record"]["design"]
        starts = self.starts if start is None and kind != "quick" else self.warm_starts
        fut = (ex or self.ex).submit(solve_point, problem, starts, start)
        self.running[fut] = (i, start_from, kind)
        self.designs[fut] = start
        return fut

    def solve_here(self) -> tuple[str, dict, int | None] | None:
        """Solve the next scheduled point in this process, as :meth:`finish` returns it;
        None when no point is left to start.

        A cold point is solved here with all its starts and no single-start companion:
        measured on the benchmark front, the companion's worker then duplicates 2 s of
        work the wave does not need (10.1 s against 8.8 s).  The workers wait only if the
        cold solve outlasts their start (about 2 s), worth pairing for cold solves over
        about twice that."""
        from .executor import Executor

        n = len(self.spec.limits)
        pick = _schedule(n, set(self.points), _verified(self.points), 0, self.warm)
        if pick is None:
            return None
        return self.finish(self.submit(*pick, ex=Executor()))

    def _cold_pair(self, pick: tuple[int, int | None]) -> bool:
        """Whether a pick is a cold point worth a single-start companion solve."""
        return pick[1] is None and self.warm and self.starts > self.warm_starts

    def fill(self, workers: int, bar) -> None:
        """Start points, then repairs, until every worker is busy or nothing is ready.

        A cold point with several starts takes several times a warm one, and the wave
        behind it would wait: with a worker to spare, the same point is also solved with
        a single start, the wave goes on from whichever finishes first, and the better of
        the two is kept.  The bar counts the front's points (its total is known from the
        start); these further solves of points already counted are noted beside it.
        """
        n = len(self.spec.limits)
        while len(self.running) < workers:
            busy = {i for i, _, _ in self.running.values() if i is not None}
            started = set(self.points) | busy
            pick = _schedule(n, started, _verified(self.points), len(busy), self.warm)
            if pick is not None:
                self.submit(*pick)
                if self._cold_pair(pick) and len(self.running) < workers:
                    self.submit(pick[0], None, "quick")
                    self._more(bar)
                continue
            if len(started) < n or not self.warm:
                return  # checks and repairs wait until every point has been started
            checks = self._checks(busy)
            if checks:
                self.submit(checks[0], None, "check")
                self._more(bar)
                continue
            if any(i is not None and kind != "repair" for i, _, kind in self.running.values()):
                return  # a repair starts from a neighbour's final design: checks first
            fixes = _repairs(self.spec, self.points, busy, self.optimum, self.sizing.g)
            if not fixes:
                return
            self.submit(*fixes[0], "repair")
            self._more(bar)

    def _more(self, bar) -> None:
        """Count one more solve of a point already started (a companion, check or
        repair) on the bar's note."""
        self.further += 1
        bar.note = f"+{self.further} further solves (companions, checks, repairs)"

    def _checks(self, busy: set[int]) -> list[int]:
        """The points to solve once more from cold: first solved from a neighbour's
        design (not cold, not yet checked) and not being solved."""
        if not self.check:
            return []
        return [
            i
            for i, p in sorted(self.points.items())
            if p.get("warm_start_from") is not None
            and "check" not in p
            and not p.get("solved_cold")
            and i not in busy
        ]

    def finish(self, fut) -> tuple[str, dict, int | None]:
        """Collect a finished future: (checkpoint key, point, index or None)."""
        i, start_from, kind = self.running.pop(fut)
        point = _finish(fut, self.sizing, self.spec, i, start_from)
        point["start_design"] = self.designs.pop(fut, None)
        if start_from is None and i is not None:
            point["solved_cold"] = True  # a cold check of it would repeat this solve
        if i is None:
            self.optimum = point
            return f"{self.spec.x}|{self.spec.y}|optimum", point, None
        twin = any(j == i for j, _, _ in self.running.values())
        if kind == "repair":
            point = _keep_better(self.spec, self.points[i], point, "repair", start_from)
        elif kind == "check":
            point = _keep_better(self.spec, self.points[i], point, "check", None, _CHECK_GAIN)
        elif i in self.points:  # the other of a cold point's two solves came first
            point = _keep_better(self.spec, self.points[i], point, "seed", None)
        if twin:
            point["provisional"] = True  # its companion still runs; a resume solves it again
        else:
            point.pop("provisional", None)
        self.points[i] = point
        return self.spec.key(i), point, i


# A cold check replaces a point only if it is better by more than this (relative): the
# two solves of a point in the same basin differ by round-off, which should not change
# where the table says the point came from.
_CHECK_GAIN = 1e-6


def _keep_better(
    spec: FrontSpec, old: dict, new: dict, note: str, start_from, gain: float = 0.0
) -> dict:
    """The better of two solves of one point (:func:`_rank`; of two verified ones the
    new must be lower by more than ``gain``, relative), with the attempt noted under
    ``note``: from where, its objective, whether it was kept."""
    r_new, r_old = _rank(spec, new), _rank(spec, old)
    if r_new[:2] == r_old[:2] == (0, 0.0):
        better = r_new[2] < r_old[2] - gain * abs(r_old[2])
    else:
        better = r_new < r_old
    # The notes of earlier attempts stay: each kind is made at most once a point.
    kept = {**{k: old[k] for k in _NOTES if k in old}, **(new if better else old)}
    tried = _objective(spec, new) if new["x"] is not None else None
    kept[note] = {"from": start_from, "objective": tried, "kept": bool(better)}
    return kept


_NOTES = ("seed", "check", "repair", "solved_cold")


def _rank(spec: FrontSpec, p: dict) -> tuple:
    """A solve's rank among solves of one point, lower is better: a verified one first,
    by objective; then one with a design, by its exact constraint violation (unknown, as
    in a record of an older version, counts as the worst), then by objective; then none.
    Without the violation, of two unverified solves the first was kept: the three-axis
    seat's 12.9 in point kept 7.865 kg against its repair's 7.660 kg."""
    if p["x"] is None:
        return (2, math.inf, math.inf)
    if p["status"] == "optimal":
        return (0, 0.0, _objective(spec, p))
    violation = p.get("record", {}).get("violation")
    if violation is None:
        violation = math.inf
    elif violation <= FEASIBLE:  # rounding: the objective decides
        violation = 0.0
    return (1, violation, _objective(spec, p))


def _finish(fut, sizing: Sizing, spec: FrontSpec, i: int | None, warm: int | None) -> dict:
    from .executor import _error_text

    try:
        record = fut.result()
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a failing point is kept with its error, never dropped
        record = {"error": _error_text(exc)}
    problem = sizing if i is None else variant(sizing, spec, spec.limits[i])
    return _point(problem, spec, i, record, warm)


# --------------------------------------------------------------------------- the chart


def limit_overlay(sizing: Sizing, spec: FrontSpec, x_range=None, count: int = 25) -> dict | None:
    """The physical limit where the front's axes allow it (see the module docstring).

    Each load case's bound is a lower bound for that case (a secondary pulse at its nominal
    start is one member of its family), so the largest over the load cases of the swept
    axis bounds every seat that must meet them all.

    Returns
    -------
    dict or None
        ``{"kind": "curve", "stroke_m": [...], "peak_g": [...]}`` (stroke–peak chart),
        ``{"kind": "peak_floor", "peak_g": P, "stroke_m": S}`` (peak–mass chart, the
        least peak with the axis's stroke limit S), ``{"kind": "stroke_floor",
        "stroke_m": S, "peak_g": P}`` (stroke–mass chart with a peak limit P), or None.
    """
    from ..bounds import bound_curve, peak_bound, stroke_bound

    pair = {_split(spec.x)[0], _split(spec.y)[0]}
    axis = sizing.axis(spec.axes[0])
    cases = [c for c in sizing.load_cases if c.axis in spec.axes]
    kw = lambda c: dict(mass=sizing.mass, weight=c.weight, v0=c.v0, g=sizing.g, dt=_LIMIT_DT)  # noqa: E731
    if pair == {"stroke", "peak_g"}:
        lo, hi = x_range if x_range is not None else (spec.limits[0], spec.limits[-1])
        strokes = np.linspace(lo, hi, count)
        peaks = np.max([bound_curve(c.pulse, strokes, **kw(c)).peak_g for c in cases], axis=0)
        return {"kind": "curve", "stroke_m": strokes.tolist(), "peak_g": peaks.tolist()}
    if pair == {"peak_g", "mass"}:
        cases = [c for c in sizing.load_cases]
        least = max(
            peak_bound(c.pulse, sizing.axis(c.axis).stroke_limit, **kw(c)).peak_g for c in cases
        )
        return {"kind": "peak_floor", "peak_g": float(least), "stroke_m": axis.stroke_limit}
    if axis.peak_limit is None:
        return None
    least = max(stroke_bound(c.pulse, axis.peak_limit, **kw(c)).stroke for c in cases)
    return {"kind": "stroke_floor", "stroke_m": float(least), "peak_g": axis.peak_limit / sizing.g}


def design_chart_points(problem: SizingProblem, sizing: Sizing, spec: FrontSpec) -> list[dict]:
    """The report's design-chart seat on a stroke–peak chart, where it applies.

    It applies to a single load case in Table I's 80 ft/s transport pulse on the
    longitudinal axis, the pulse the report's design example (Figs. 15a–15b,
    ``problems/design-chart-transport-80.toml``) is for.  Two points: the report's own
    figures for its 28 g, 11½ cps seat (peak = strength, the seat yields; stroke = the
    elastic distortion F_d/k plus E/F_d with E from Eq. 8b), and the same seat simulated
    exactly in this problem's pulse.  The report's g is 32 ft/s²; the chart's is standard.

    Returns
    -------
    list of dict
        ``label``, ``stroke_m``, ``peak_g`` (standard g); empty where it does not apply.
    """
    from ..naca1332 import design_chart
    from ..physics import seats
    from ..physics.simulate import simulate

    if {_split(spec.x)[0], _split(spec.y)[0]} != {"stroke", "peak_g"}:
        return []
    if len(problem.load_cases) != 1 or problem.load_cases[0].axis != "longitudinal":
        return []
    p = problem.load_cases[0].pulse
    column = p.column if p.column is not None else round((p.delta_v or 0.0) / 0.3048)
    if (p.kind, p.category, column, p.direction) != ("table_i", "transport", 80, "longitudinal"):
        return []
    path = _design_chart_file(problem.source)
    if path is None:
        return []
    config = design_chart.load(path)
    f0 = config.family.frequency
    # The report's method at f0 alone: the file's pulse and family, one frequency (f0 and
    # a neighbour, as the grid needs two), no exact runs.
    data = tomllib.loads(path.read_text())
    data["frequencies"] = {"min": f"{f0} Hz", "max": f"{1.01 * f0} Hz", "count": 2}
    data["exact"] = {"enabled": False}
    chart = design_chart.design_chart(design_chart.from_dict(data, str(path)))
    m = config.occupant.mass
    f_d = float(chart.strength[0])
    k = seats.stiffness_from_frequency(f0, m)
    report = {
        "label": f"report's design ({f_d / (m * config.g):.0f} g, {f0:g} cps): its method",
        "stroke_m": f_d / k + float(chart.energy_report[0]) / f_d,
        "peak_g": f_d / m / G0,
    }
    case = sizing.load_cases[0]
    tr = simulate(seats.ElasticPlastic(stiffness=k, strength=f_d), case.pulse, mass=m, g=sizing.g)
    exact = {
        "label": "report's design: exact simulation in this pulse",
        "stroke_m": float(tr.max_stroke),
        "peak_g": float(tr.peak_g),
    }
    return [report, exact]


def _design_chart_file(source: str) -> Path | None:
    """The shipped design-chart file: beside the problem file, else in the repository."""
    name = "design-chart-transport-80.toml"
    for folder in (
        Path(source).parent if source else None,
        Path(__file__).parents[1] / "problems",
    ):
        if folder is not None and (folder / name).is_file():
            return folder / name
    return None


_STYLE = {
    "front": dict(marker="o", color="C0", ms=6, ls="none", label="front (verified)"),
    "dominated": dict(
        marker="o", mfc="none", color="0.45", ms=7, ls="none", label="dominated (verified)"
    ),
    "unverified": dict(marker="^", color="C1", ms=7, ls="none", label="unverified"),
    "infeasible": dict(marker="v", color="C3", ms=7, ls="none", label="infeasible"),
    "failed": dict(marker="X", color="C3", ms=8, ls="none", label="failed"),
    "error": dict(marker="X", color="k", ms=8, ls="none", label="error"),
}


def display(name: str, values: Any) -> np.ndarray:
    """SI values of a quantity in the unit of the front's chart and table.

    Parameters
    ----------
    name : str
        A quantity of :data:`QUANTITIES`, optionally with an axis (``"stroke:vertical"``).
    values : float or array_like
        Values in SI (m, g, kg).

    Returns
    -------
    numpy.ndarray
        The values in mm (stroke), g or kg.
    """
    base = _split(name)[0]
    v = np.asarray(values, dtype=float)
    return v * 1e3 if base == "stroke" else v


def _label(name: str) -> str:
    base, axis = _split(name)
    where = f" ({axis})" if axis else ""
    unit = {"stroke": "mm", "peak_g": "g", "mass": "kg"}[base]
    return f"{QUANTITIES[base][0]}{where} ({unit})"


def figure(
    front: Front,
    limit: dict | None = None,
    design_points: list[dict] | None = None,
    title: str = "",
):
    """The front as an engineering chart.

    Verified non-dominated points joined in order; dominated, unverified and failed points
    drawn with their own markers (a point without a design as a tick at its ε on the swept
    axis's edge); the physical limit (:func:`limit_overlay`) shaded "no seat can lie here";
    the report's design-chart seat and the shipped problem's optimum marked.  Strokes in
    mm with inches on the opposite axis.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import transforms

    spec = front.spec
    fig, ax = plt.subplots(figsize=(9, 6.2), constrained_layout=True)
    pts = front.points
    line = sorted((p for p in pts if p["mark"] == "front"), key=lambda p: p["x"])
    if line:
        ax.plot(
            display(spec.x, [p["x"] for p in line]),
            display(spec.y, [p["y"] for p in line]),
            "-",
            color="C0",
            lw=1.4,
            zorder=2,
        )
    for mark, style in _STYLE.items():
        with_xy = [p for p in pts if p["mark"] == mark and p["x"] is not None]
        if with_xy:
            ax.plot(
                display(spec.x, [p["x"] for p in with_xy]),
                display(spec.y, [p["y"] for p in with_xy]),
                zorder=3,
                **style,
            )
    _draw_unplaced(ax, spec, [p for p in pts if p["x"] is None], transforms)
    shade = _draw_limit(ax, spec, limit)
    for k, dp in enumerate(design_points or []):
        xy = {"stroke": dp["stroke_m"], "peak_g": dp["peak_g"]}
        ax.plot(
            display(spec.x, xy[_split(spec.x)[0]]),
            display(spec.y, xy[_split(spec.y)[0]]),
            marker="D" if k == 0 else "s",
            color="C2",
            mfc="none" if k == 0 else "C2",
            ms=8,
            ls="none",
            label=dp["label"],
            zorder=4,
        )
    opt = front.optimum
    if opt is not None and opt["x"] is not None:
        ax.plot(
            display(spec.x, opt["x"]),
            display(spec.y, opt["y"]),
            marker="*",
            color="C3",
            ms=16,
            mec="k",
            ls="none",
            label=f"shipped problem's optimum ({opt['status']})",
            zorder=5,
        )
    xl, yl = ax.get_xlim(), ax.get_ylim()
    shade(xl, yl)
    ax.set_xlim(xl)
    ax.set_ylim(yl)
    ax.set_xlabel(_label(spec.x))
    ax.set_ylabel(_label(spec.y))
    for name, which in ((spec.x, "x"), (spec.y, "y")):
        if _split(name)[0] == "stroke":
            if which == "x":
                sec = ax.secondary_xaxis("top", functions=(_mm_to_in, _in_to_mm))
                sec.set_xlabel("stroke (in)")
            else:
                sec = ax.secondary_yaxis("right", functions=(_mm_to_in, _in_to_mm))
                sec.set_ylabel("stroke (in)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    swept = "stroke" if spec.swept == "stroke" else "peak"
    counts = ", ".join(f"{v} {k}" for k, v in front.counts().items())
    ax.set_title(
        (title or front.title or "Pareto front")
        + f"\nminimum {spec.objective.replace('_g', '')} for each {swept} limit: {counts}",
        fontsize=10,
    )
    return fig


def _mm_to_in(mm):
    return np.asarray(mm) / 25.4


def _in_to_mm(inch):
    return np.asarray(inch) * 25.4


def _draw_unplaced(ax, spec: FrontSpec, pts: list[dict], transforms) -> None:
    """Points without a design: a marker at ε on the swept quantity's axis edge."""
    if not pts:
        return
    on_x = _split(spec.x)[0] == spec.swept
    values = display(spec.swept_name, [p["limit"] for p in pts])
    if on_x:
        trans = transforms.blended_transform_factory(ax.transData, ax.transAxes)
        xy = (values, np.full(len(pts), 0.03))
    else:
        trans = transforms.blended_transform_factory(ax.transAxes, ax.transData)
        xy = (np.full(len(pts), 0.03), values)
    for mark in ("failed", "error", "infeasible", "unverified"):
        sel = [k for k, p in enumerate(pts) if p["mark"] == mark]
        if sel:
            style = dict(_STYLE[mark], label=f"{_STYLE[mark]['label']} (no design; at its limit)")
            ax.plot(xy[0][sel], xy[1][sel], transform=trans, clip_on=False, **style)


def _draw_limit(ax, spec: FrontSpec, limit: dict | None):
    """Draw the limit's line; return a function that shades the region no seat can reach
    once the axes' ranges are known (the shading must not widen them)."""
    if limit is None:
        return lambda xl, yl: None
    hatch = dict(color="0.85", alpha=0.6, zorder=0)
    text = "no seat can lie in the shaded region (seatopt.bounds)"
    if limit["kind"] == "curve":
        xy = {"stroke": np.asarray(limit["stroke_m"]), "peak_g": np.asarray(limit["peak_g"])}
        xs = display(spec.x, xy[_split(spec.x)[0]])
        ys = display(spec.y, xy[_split(spec.y)[0]])
        order = np.argsort(xs)
        xs, ys = xs[order], ys[order]
        ax.plot(xs, ys, "k--", lw=1.4, label="least peak of any seat (LP bound)", zorder=1)
        if _split(spec.y)[0] == "peak_g":
            return lambda xl, yl: ax.fill_between(xs, yl[0], ys, label=text, **hatch)
        return lambda xl, yl: ax.fill_betweenx(ys, xl[0], xs, label=text, **hatch)
    if limit["kind"] == "peak_floor":
        v, name = limit["peak_g"], "peak_g"
        what = f"least peak of any seat with {limit['stroke_m'] * 1e3:.0f} mm: {v:.2f} g"
    else:
        v, name = limit["stroke_m"], "stroke"
        what = f"least stroke of any seat within {limit['peak_g']:.1f} g: {v * 1e3:.0f} mm"
    d = float(display(name, v))
    if _split(spec.x)[0] == name:
        ax.axvline(d, color="k", ls="--", lw=1.4, label=what)
        return lambda xl, yl: ax.axvspan(min(xl[0], d), d, label=text, **hatch)
    ax.axhline(d, color="k", ls="--", lw=1.4, label=what)
    return lambda xl, yl: ax.axhspan(min(yl[0], d), d, label=text, **hatch)


# --------------------------------------------------------------------------- files and settings


def write_outputs(
    front: Front, out: Path, fig=None, stem: str = "pareto", provenance: dict | None = None
) -> list[Path]:
    """Write ``<stem>.json`` (points with designs), ``<stem>.csv`` and ``<stem>.png``
    atomically into ``out``; returns the paths written."""
    from ..files import write_atomic

    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{stem}.json", out / f"{stem}.csv"]
    summary = front.to_json() | ({} if provenance is None else {"provenance": provenance})
    write_atomic(paths[0], json.dumps(summary, indent=2))
    write_atomic(paths[1], front.to_csv())
    if fig is not None:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
        paths.append(out / f"{stem}.png")
        write_atomic(paths[2], buf.getvalue())
    return paths


def _table_settings(problem: SizingProblem) -> dict:
    """The sizing file's ``[pareto]`` table, checked: x, y, points, range."""
    table = dict(problem.pareto or {})
    unknown = set(table) - {"x", "y", "points", "range"}
    if unknown:
        raise ProblemError(
            f"{problem.source}: pareto.{sorted(unknown)[0]}: unknown key (the [pareto] table "
            "takes x, y, points, range; see docs/reports.md)"
        )
    for key in ("x", "y"):
        if key in table and not isinstance(table[key], str):
            raise ProblemError(f"{problem.source}: pareto.{key}: must be a quantity name")
    if "points" in table and not (isinstance(table["points"], int) and table["points"] >= 2):
        raise ProblemError(f"{problem.source}: pareto.points: must be a whole number ≥ 2")
    if "range" in table and not (isinstance(table["range"], list) and len(table["range"]) == 2):
        raise ProblemError(
            f'{problem.source}: pareto.range: must be [low, high], e.g. ["4 in", "18 in"]'
        )
    return table


def settings(problem: SizingProblem, sizing: Sizing, x=None, y=None, points=None, lim=None):
    """The front a problem asks for: command-line values over its ``[pareto]`` table over
    the defaults (x = the stroke of the first load case's axis, y = the problem's
    objective, 12 points, the default range of :func:`front_spec`)."""
    table = _table_settings(problem)
    # Several axes: the stroke of the first load case's axis.
    first = "stroke" if len(sizing.axes) == 1 else f"stroke:{sizing.load_cases[0].axis}"
    x = x or table.get("x", first)
    y = y or table.get("y", sizing.objective)
    n = points or table.get("points", 12)
    raw = lim or table.get("range")
    where = "--range" if lim else f"{problem.source}: pareto.range"
    try:
        probe = front_spec(sizing, x, y, 2, 1.0, 2.0)  # which quantity is limited
        dim = "length" if probe.swept == "stroke" else "acceleration"
        lo = hi = None
        if raw is not None:
            lo, hi = (parse(v, dim, f"{where}[{k}]") for k, v in enumerate(raw))
        return front_spec(sizing, x, y, n, lo, hi)
    except (ValueError, UnitError) as exc:
        raise ProblemError(f"{problem.source}: {exc}") from None


def x_span(front: Front, design_points: Sequence[dict] = ()) -> tuple[float, float] | None:
    """The stroke range the limit curve of a front's figure should cover.

    Parameters
    ----------
    front : Front
        The computed front.
    design_points : sequence of dict
        The design-chart points drawn with it (:func:`design_chart_points`).

    Returns
    -------
    tuple of float or None
        (least, largest) stroke in m over the ε range, every point and the design-chart
        points, the least lowered by a tenth; None if the front does not limit the
        stroke.
    """
    spec = front.spec
    if spec.swept != "stroke":
        return None
    base = "x" if _split(spec.x)[0] == "stroke" else "y"
    vals = [p[base] for p in front.points if p[base] is not None] + list(spec.limits)
    vals += [d["stroke_m"] for d in design_points]
    if front.optimum and front.optimum[base] is not None:
        vals.append(front.optimum[base])
    return min(vals) * 0.9, max(vals)


MAX_POINTS = 200
"""The most points a front is asked for: each is a verified solve of seconds."""
