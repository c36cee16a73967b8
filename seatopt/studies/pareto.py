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

The front's parts
-----------------
This module solves the points.  What a front plots and sweeps, its result type
(:class:`~seatopt.studies.front.Front`), the marks of its points (``front``,
``dominated`` or the solver's status; none is dropped) and its files are
:mod:`seatopt.studies.front`; its chart, with the physical limit of :mod:`seatopt.bounds`
and the report's design seat, is :mod:`seatopt.studies.front_chart`.  Their public names
are re-exported here.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import BrokenExecutor
from dataclasses import dataclass, field
from typing import Any

from ..results import result_json
from ..sizing import FEASIBLE, Sizing, solve
from .executor import Checkpoint, Executor, Progress, error_text
from .front import (
    MAX_POINTS,
    QUANTITIES,
    Front,
    FrontSpec,
    display,
    front_spec,
    json_ready,
    mark_points,
    settings,
    split_quantity,
    variant,
    write_outputs,
)
from .front_chart import design_chart_points, figure, limit_overlay, x_span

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


# --------------------------------------------------------------------------- one point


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
    result = solve(sizing, starts=starts, start=start)
    record = json_ready(result_json(result))
    record["mass_kg"] = _seat_mass(sizing, record["design"]) if record["design"] else None
    return record


def _coordinate(sizing: Sizing, name: str, record: dict) -> float | None:
    """A quantity's value from a point record's exact figures (None without a design)."""
    if not record.get("design") or not record.get("load_cases"):
        return None
    base, axis = split_quantity(name)
    if base == "mass":
        return record["mass_kg"]
    cases = [lc for lc in record["load_cases"] if axis is None or lc["axis"] == axis]
    if base == "peak_g":
        return max(lc["peak_g"] for lc in cases)
    return max(lc["max_stroke_m"] for lc in cases)


def _point(
    sizing: Sizing, spec: FrontSpec, i: int | None, record: dict, warm: int | str | None
) -> dict:
    """A front point: ε, coordinates and the record (or the error text); ``warm`` is the
    index of the point it started from, :data:`OPTIMUM`, or None for a cold start."""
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


# --------------------------------------------------------------------------- the sweep


def _schedule(
    n: int, started: set[int], good: set[int], running: int, warm: bool = True
) -> tuple[int, int | None] | None:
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


def _objective(spec: FrontSpec, p: dict) -> float:
    """The minimised quantity's value of a point that has coordinates."""
    return p["x"] if split_quantity(spec.x)[0] == spec.objective else p["y"]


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
    out: list[tuple[int, int | str]] = []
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
    if reach is None or optimum is None:
        return out
    bar = _objective(spec, optimum) * (1 + 1e-3)
    for hi in sorted(points):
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
    executor: Executor | None = None,
    checkpoint: Checkpoint | None = None,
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
    resume : bool
        Take the points the checkpoint holds; without it the checkpoint is started
        afresh.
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
    title, source : str
        The problem's title and the path of its file, kept in the :class:`Front`.
    label : str
        Label of the progress bar.

    Returns
    -------
    Front
        Ctrl-C returns what is done with ``interrupted=True`` instead of raising.
    """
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
    ex = Executor() if executor is None else executor
    run = _Sweep(ex, sizing, spec, starts, warm_starts, warm, points, check=check, optimum=opt)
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
                run.fill(ex.capacity, bar)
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
        start = self._design(start_from)
        starts = self.starts if start is None and kind != "quick" else self.warm_starts
        fut = (ex or self.ex).submit(solve_point, problem, starts, start)
        self.running[fut] = (i, start_from, kind)
        self.designs[fut] = start
        return fut

    def _design(self, start_from: int | str | None) -> dict | None:
        """The design a solve starts from: that of point ``start_from``, of the shipped
        problem's optimum (:data:`OPTIMUM`), or None for a cold start."""
        if start_from is None:
            return None
        source = self.optimum if start_from == OPTIMUM else self.points.get(int(start_from))
        if source is None:
            raise KeyError(f"pareto: no finished point {start_from!r} to start from")
        return source["record"]["design"]

    def solve_here(self) -> tuple[str, dict, int | None] | None:
        """Solve the next scheduled point in this process, as :meth:`finish` returns it;
        None when no point is left to start.

        A cold point is solved here with all its starts and no single-start companion:
        measured on the benchmark front, the companion's worker then duplicates 2 s of
        work the wave does not need (10.1 s against 8.8 s).  The workers wait only if the
        cold solve outlasts their start (about 2 s), worth pairing for cold solves over
        about twice that."""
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


def _finish(
    fut: Any, sizing: Sizing, spec: FrontSpec, i: int | None, warm: int | str | None
) -> dict:
    try:
        record = fut.result()
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a failing point is kept with its error, never dropped
        record = {"error": error_text(exc)}
    problem = sizing if i is None else variant(sizing, spec, spec.limits[i])
    return _point(problem, spec, i, record, warm)
