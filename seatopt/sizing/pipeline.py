"""The sizing solver: a short pipeline of named stages.

1. **Screen** (:mod:`.screen`): a space-filling sample of the whole design box, every design
   simulated exactly on the batch simulator, its worst secondary start swept.
2. **Descent** (:mod:`.descent`): a short exact compass search from the best screened
   designs, so that they rank by the basin they lie in, not by where the sample fell.
3. **Basins** (:mod:`.basins`): the best descended designs that lie apart from each other.
4. **Vertex** (:mod:`.corner`): the best descended design proved optimal by exact
   differences where every limit has slack and it sits on bounds the objective rises from.
5. **Local solves** (:mod:`.local`): from each basin's design, the NLP (CasADi, IPOPT) with
   the worst-timing exchange, exact verification at the true worst start and back-off; a
   converged optimum a sliver over a limit is repaired toward the best descended design.
6. **Certify** (:mod:`.certify`): ``optimal`` only for a verified answer that no screened
   feasible design beats by more than 0.1 %; ``local`` where one does (it is named), or
   where the NLP's answers failed the exact check and the answer is the best screened
   design that passes it; ``infeasible`` where no seat meets the limits; ``unverified``
   where nothing found passes the exact check.

A problem whose load cases load several axes is solved axis by axis (the axes share no
parameter, so the sub-problems' optima are the optimum).  Where the objective is the peak,
the largest axis's, every axis is screened and descended first and the highest finished
first; an axis whose exact design already lies below that answer needs no local solve.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from .basins import basins
from .certify import INFEASIBLE, MARGIN, diagnosis, failed, relative_gain, result, unsolved
from .corner import corner_optimum
from .descent import along, descend, repair, toward
from .exact import FEASIBLE, Row, exact_case, exact_row, row
from .ipopt import Work
from .local import better, from_start, near_optimum
from .model import Free, Sizing, SizingResult, design_values, free_variables, scaled
from .nlp import relative_size
from .screen import screen

__all__ = ["solve"]


WORK_BUDGET = 1.8e5
"""IPOPT work (variable-iterations, :class:`seatopt.sizing.ipopt.Work`) the local solves of
one axis may spend by default: the axes of a problem are independent sub-problems, each
solved as if alone.  Counted in iterations, not seconds, so that the same problem gets the
same answer on a loaded machine (a Pareto sweep's other workers, a test run beside it) as
on an idle one; at this machine's rate an iteration of a 1,000-variable NLP takes 10-20 ms
and the default about 3 s of CPU (``benchmarks/bench_random.py`` measures the solve
times)."""


def solve(
    problem: Sizing,
    starts: int = 3,
    max_rounds: int = 6,
    verbose: bool = False,
    start: dict | None = None,
    progress: Callable[[str], None] | None = None,
    budget: float = WORK_BUDGET,
) -> SizingResult:
    """Size the seat: the design that minimises the objective within every limit.

    The stages are those of :mod:`seatopt.sizing.pipeline`; a problem whose load cases
    load several axes is solved axis by axis and the answers combined.

    Parameters
    ----------
    problem : Sizing
        The problem: axes with their free parameters and limits, load cases, occupant
        and objective.
    starts : int
        Local solves: from at most this many basins (the ``start`` design, if given,
        being the first).  With ``start`` and ``starts=1`` the screen is skipped: one local
        solve from the given design (a Pareto point warm-started from its neighbour).
    max_rounds : int
        Exchange and back-off rounds of a local solve.
    verbose : bool
        Print each local round.
    start : dict, optional
        A design {axis: {parameter: SI value}} to start from; parameters that are not
        free are ignored, missing ones take the middle of their bounds.
    progress : callable, optional
        Called with a line per stage (the command line prints them on a terminal).
    budget : float
        IPOPT work (variable-iterations) the local solves of each axis may spend; once
        spent none starts and IPOPT stops, and the answer is the best verified design so
        far.

    Returns
    -------
    SizingResult
        The answer and how far it is proved: ``status`` (``optimal``, ``local``,
        ``infeasible``, ``unverified`` or ``failed``), ``objective`` {name, value, unit},
        ``design`` {axis: {parameter: SI value}}, the exact figures per load case,
        ``verified`` (whether the exact simulation at the worst secondary start confirms
        every limit) and the active constraints with their multipliers.

    Examples
    --------
    The least strength of a 15 Hz elastic–plastic seat that stops the occupant (200 lb)
    within 0.3 m of a 20 g, 100 ms half-sine; the peak is the strength over the mass:

    >>> from seatopt import pulses
    >>> from seatopt.sizing import Axis, LoadCase, Sizing, Var, solve
    >>> seat = Axis(
    ...     "forward",
    ...     "elastic-plastic",
    ...     {"strength": Var(2000.0, 40000.0), "natural_frequency": 15.0},
    ...     stroke_limit=0.3,
    ... )
    >>> crash = LoadCase("crash", "forward", pulses.half_sine("20 g", "100 ms"))
    >>> result = solve(Sizing(axes=(seat,), load_cases=(crash,)))
    >>> result.status, result.verified
    ('optimal', True)
    >>> strength = result.design["forward"]["strength"]
    >>> print(f"{strength / 1000:.1f} kN, peak {result.objective['value']:.1f} g")
    10.2 kN, peak 11.5 g
    """
    t_start = time.perf_counter()
    say = progress or (lambda _line: None)
    if len({c.axis for c in problem.load_cases}) > 1:
        subs = _axis_problems(problem)
        if problem.objective != "peak_g":
            args = (starts, max_rounds, verbose, start, progress, budget)
            return _combine(problem, [solve(sub, *args) for sub in subs], t_start)
        # The peak is the largest axis's: explore every axis first and finish the one
        # with the highest peak first, so that an axis whose exact design already lies
        # below the peak another axis sets needs no local solve (see _finish).
        explored = [_explore(sub, starts, start, say) for sub in subs]
        order = sorted(range(len(subs)), key=lambda k: _peak_rank(explored[k][2]), reverse=True)
        parts_by: dict[int, SizingResult] = {}
        ceiling = None
        for k in order:
            free, first, rows = explored[k]
            rounds = (starts, max_rounds, verbose, say, budget)
            part = _finish(subs[k], free, first, rows, *rounds, ceiling)
            parts_by[k] = part
            if part.verified and part.objective and part.get("violation", 0.0) <= FEASIBLE:
                value = part.objective["value"]
                ceiling = value if ceiling is None else max(ceiling, value)
        return _combine(problem, [parts_by[k] for k in range(len(subs))], t_start)
    free, first, rows = _explore(problem, starts, start, say)
    rounds = (starts, max_rounds, verbose, say, budget)
    return _finish(problem, free, first, rows, *rounds, None, t_start)


def _explore(
    problem: Sizing, starts: int, start: dict | None, say
) -> tuple[list[Free], Row | None, list[Row]]:
    """The free parameters, the given start's exact row (or None) and the screened and
    descended designs, ranked: (free, first, rows)."""
    free = free_variables(problem)
    first = None if start is None else exact_row(problem, free, scaled(free, start))
    rows = [] if (first is not None and starts <= 1) else screen(problem, free)
    if rows:
        feasible = sum(r.violation <= FEASIBLE for r in rows)
        say(f"screen: {len(rows)} designs, {feasible} feasible, best {_fmt(problem, rows[0])}")
        rows = descend(problem, free, rows)
        say(f"descent: best {_fmt(problem, rows[0])}")
    return free, first, rows


def _peak_rank(rows) -> tuple:
    """How high an axis's peak is likely to be, from its descended designs: an axis with
    no feasible design first (it decides the status), then by the best design's peak."""
    if not rows:
        return (0, 0.0)
    best = rows[0]
    return (1, best.violation) if best.violation > FEASIBLE else (0, best.objective)


def _finish(
    problem: Sizing,
    free,
    first,
    rows,
    starts: int,
    max_rounds: int,
    verbose: bool,
    say,
    budget: float,
    ceiling: float | None,
    t_start: float | None = None,
) -> SizingResult:
    """The stages after the descent (basins, vertex, local solves, certify) of one axis.

    ``ceiling``: the highest peak of the verified answers of the problem's other axes;
    where this axis's best descended design holds at its true worst start more than
    :data:`MARGIN` below it, that design is the answer and no local solve runs, since
    the problem's peak is the largest axis's and a lower peak here cannot change it
    (:func:`_combine`)."""
    t_start = time.perf_counter() if t_start is None else t_start
    seeds = ([first] if first is not None else []) + basins(rows, starts)
    seeds = seeds[: max(starts, 1)]
    if not seeds:
        return failed(problem, _unsimulable(problem, free), t_start)
    if ceiling is not None:
        below = _below(problem, free, first, rows, ceiling)
        if below is not None:
            say(f"below the {ceiling:.5g} g another axis needs: no local solve")
            return result(problem, free, below, rows, t_start, 0)
    if seeds[0].violation > FEASIBLE and any(a.peak_limit is not None for a in problem.axes):
        # Not even the best design found holds: ask the physical limit (two LPs per load
        # case) whether any seat at all could meet the tolerances.
        why = diagnosis(problem, seeds[0].exact)
        if why["no_seat_can"]:
            cand = unsolved(problem, free, seeds[0], "no seat can meet the tolerance")
            return result(problem, free, cand, rows, t_start, 0, why)
    vertex = corner_optimum(problem, free, seeds[0]) if seeds[0].violation <= FEASIBLE else None
    if vertex is not None:
        say("vertex: every limit has slack and the objective rises into the box: optimal")
        return result(problem, free, _vertex_candidate(problem, free, vertex), rows, t_start, 0)
    best = _local_solves(problem, free, seeds, max_rounds, verbose, say, budget)
    exact, said = _lowest_held(problem, free, _best_exact(problem, free, rows), best)
    if best is not None and not best["verified"]:
        best = _repaired(problem, free, best, exact, rows) or best
    elif best is not None and best.get("near") is not None:
        best = _better_repair(problem, free, best, exact, rows)
    if exact is not None and (
        best is None or not best["verified"] or exact.objective < best["objective"] * (1 - MARGIN)
    ):
        best = unsolved(problem, free, exact, said)
        best["verified"] = True
    if rows and (best is None or best["violation"] > FEASIBLE):
        closest = exact_row(problem, free, rows[0].s)  # the least violating design found
        if closest is not None and (best is None or closest.violation < best["violation"]):
            said = "no design found meets every limit: the least violating one found"
            flag = {"infeasible_detected": bool(best and best.get("infeasible_detected"))}
            best = {**unsolved(problem, free, closest, said), **flag}
    if best is None:
        return failed(problem, "IPOPT failed from every start", t_start)
    return result(problem, free, best, rows, t_start, len(seeds))


def _unsimulable(problem: Sizing, free) -> str:
    """Why no design of the box could be simulated: the force law's own refusal of the
    box's centre (a hardening above every stiffness, a break inside the elastic range)."""
    said = "no design in the box could be simulated"
    values = design_values(problem, free, np.full(len(free), 0.5))
    for case in problem.load_cases:
        try:
            exact_case(problem, values, case)
        except ValueError as exc:
            return f"{said}; at the box's centre the {case.axis} seat is refused: {exc}"
    return said


def _below(problem: Sizing, free, first, rows, ceiling: float) -> dict | None:
    """The candidate of this axis's best design that holds at its true worst start with a
    peak no higher than ``ceiling`` (g), or None."""
    found = _best_exact(problem, free, rows) if rows else first
    if found is None or found.violation > FEASIBLE:
        return None
    if found.objective >= ceiling * (1 - MARGIN):
        return None  # it may set the problem's peak: it is solved
    said = (
        f"below the peak another axis needs ({ceiling:.5g} g), exact at the worst start: "
        "the problem's peak is the largest axis's, so no local solve"
    )
    cand = unsolved(problem, free, found, said)
    return {**cand, "verified": True, "below": ceiling}


def _local_solves(problem, free, seeds, max_rounds, verbose, say, budget) -> dict | None:
    """The best candidate of the local solves from ``seeds`` (every distinct basin, the
    best first) within the work budget.  No basin is skipped for its start's objective: a
    local solve can gain far more in one basin than in another (on cargo 130 ft/s the
    second basin's start is worse and its optimum 0.18 % better).  The budget is for
    windows of one transcription and grows with the largest window's
    (:func:`.nlp.relative_size`: a sequence's flight window, a long record's corners).  It
    does not grow with the number of windows, load cases or timings: over the randomized
    suite that made the slowest solves two to four times slower and changed two statuses
    of 60."""
    work = Work(budget * max(relative_size(problem, seeds[0].exact), 1.0))
    best, verdict, held = None, False, None
    for k, seed in enumerate(seeds):
        if work.spent():
            say(
                f"work budget of {work.limit:.3g} variable-iterations spent: basins {k + 1} "
                f"to {len(seeds)} not solved"
            )
            break
        if _outclassed(seed, best):
            say(
                f"basin {k + 1} of {len(seeds)} not solved: its start lies more than "
                f"{BASIN_GAP:.0%} above the answer"
            )
            continue
        cand = from_start(problem, free, seed.s, seed.exact, max_rounds, verbose, work)
        if cand is None:
            continue
        say(f"local solve {k + 1} of {len(seeds)}: {_cand_text(problem, cand)}")
        lowest = cand["held"]
        if lowest is not None and (held is None or lowest["objective"] < held["objective"]):
            held = lowest
        if best is None or better(cand, best):
            best = cand
        verdict = verdict or cand["stats"]["return_status"] in INFEASIBLE
    if best is not None and verdict and best["violation"] > FEASIBLE:
        best = {**best, "infeasible_detected": True}  # IPOPT's verdict from one start
    if best is not None:
        best = {**best, "held": held}
    return best


BASIN_GAP = 0.02
"""How far (relative) a further basin's descended start may lie above the best verified
local optimum and still get its local solve.  A later basin rarely beats an earlier
one's verified optimum, and then from a start close to it: over the randomized suite
(benchmarks/bench_random.py) none did by more than 1e-4, and on cargo 130 ft/s with a
linear rise a second basin starting 0.55 % above the answer ends 0.18 % below it.  The
solves this cut skips are about a fifth of the suite's solve time, and no answer of the
suite changes with it."""


def _outclassed(seed, best: dict | None) -> bool:
    """Whether a feasible basin start lies more than :data:`BASIN_GAP` above the verified
    answer ``best`` (an infeasible start is always solved: its NLP may reach the edge)."""
    if best is None or not best["verified"] or seed.violation > FEASIBLE:
        return False
    return seed.objective > best["objective"] * (1 + BASIN_GAP)


def _vertex_candidate(problem: Sizing, free, vertex: dict) -> dict:
    """The candidate of a vertex optimum (:mod:`.corner`): exact, verified, with the
    binding bounds priced by exact differences."""
    why = (
        "a vertex of the box: every limit has slack and the objective rises into the box "
        "along each bound it sits on (exact differences)"
    )
    cand = unsolved(problem, free, vertex["row"], why)
    return {**cand, "verified": True, "kkt": True, "active": vertex["active"], "message": why}


REPAIR_GAP = MARGIN
"""How far above the NLP optimum's exact objective (relative) its repaired design may lie
and still be the local solve's answer: the tolerance of the claim ``optimal`` (the same
0.1 % by which a screened design must beat an answer to unseat it)."""


def _better_repair(problem: Sizing, free, best: dict, exact, rows) -> dict:
    """``best`` (verified), or the repair of another round's optimum (``best["near"]``, in
    another basin and a sliver over a limit) where that beats it by more than
    :data:`MARGIN`: within :data:`REPAIR_GAP` of its optimum it is the local solve's
    answer; further, an exact design that shows the verified answer is not optimal, and
    the answer is ``local``."""
    near = best["near"]
    if not near["objective"] < best["objective"] * (1 - MARGIN):
        return best  # moving it onto the limits would not make it better by the margin
    fixed = _repaired(problem, free, near, exact, rows, gap=math.inf)
    if fixed is None or not fixed["objective"] < best["objective"] * (1 - MARGIN):
        return best
    if fixed["repair_gap"] <= REPAIR_GAP:
        return fixed
    said = (
        f"a repaired NLP optimum of another round, {fixed['repair_gap']:.1e} above that "
        f"optimum, beats the verified answer ({best['objective']:.6g}) by "
        f"{relative_gain(best['objective'], fixed['objective']):.1e}"
    )
    return {**fixed, "nlp": None, "message": said}


def _repaired(problem: Sizing, free, cand: dict, exact, rows, gap: float = REPAIR_GAP):
    """A converged NLP optimum whose exact run exceeds a limit by at most
    :data:`seatopt.sizing.local.NEAR`, moved back to the nearest design that holds at its
    true worst start: on the segment to ``exact`` (the best descended design, which
    holds) or else to a screened design with room (:func:`seatopt.sizing.descent.repair`).
    None if there is none within ``gap`` of the optimum's objective (relative; the
    repaired candidate records it as ``repair_gap``)."""
    if cand["nlp"] is None or not near_optimum(cand):
        return None
    s = np.asarray(cand["s"], dtype=float)
    found = [] if exact is None else [toward(problem, free, np.asarray(exact.s), s)]
    for d in np.vstack([np.eye(len(s)), -np.eye(len(s))]):
        found.append(along(problem, free, s, d))  # one parameter moved: often the cheapest
    found = [r for r in found if r is not None and r.violation <= FEASIBLE]
    if not found:
        start = exact_row(problem, free, s)
        fallback = None if start is None else repair(problem, free, start, rows)
        found = [] if fallback is None else [fallback]
    fixed = min(found, key=lambda r: r.key, default=None)
    if fixed is None:
        return None
    gain = relative_gain(cand["objective"], fixed.objective)
    if gain is None or -gain > gap:
        return None
    said = (
        f"the NLP optimum exceeds a limit by {100 * cand['violation']:.2g} % in the exact run; "
        f"the nearest design that holds, {max(-gain, 0.0):.1e} above it"
    )
    values = design_values(problem, free, fixed.s)
    return {
        **cand,
        **dict(s=fixed.s, values=values, exact=fixed.exact, objective=fixed.objective),
        **dict(violation=fixed.violation, verified=True, message=said),
        "repair_gap": max(-gain, 0.0),
    }


def _lowest_held(problem: Sizing, free, exact, best: dict | None):
    """The best exact design and what it is: the best descended design, or a local solve's
    round that holds at its true worst start where that is lower (IPOPT stopped before
    converging there, so it is no optimum, but it is a seat that holds: on a worst-timing
    problem whose budget ran out, 3 % below the descended design)."""
    said = "the best descended design, exact at the worst start: no local solve beat it"
    held = None if best is None else best.get("held")
    if held is None or (exact is not None and held["objective"] >= exact.objective):
        return exact, said
    why = held["stats"]["return_status"]
    found = row(problem, held["values"], held["s"], held["exact"])  # already exact
    return found, f"a local solve's round that holds at the worst start ({why}): no optimum proved"


def _best_exact(problem: Sizing, free, rows):
    """The best of the first few distinct descended designs, each made to hold at its true
    worst start (:func:`seatopt.sizing.descent.repair`), or None."""
    found = [r for r in (repair(problem, free, c, rows) for c in basins(rows, 3)) if r is not None]
    return min(found, key=lambda r: r.key, default=None)


def _fmt(problem: Sizing, row) -> str:
    unit = "g" if problem.objective == "peak_g" else "kg"
    if row.violation > FEASIBLE:
        return f"violates its limits by {100 * row.violation:.2g} %"
    return f"{row.objective:.5g} {unit}"


def _cand_text(problem: Sizing, cand: dict) -> str:
    unit = "g" if problem.objective == "peak_g" else "kg"
    state = "verified" if cand["verified"] else "not verified"
    ipopt = cand["stats"]["return_status"]
    return f"{cand['objective']:.6g} {unit}, {state} ({ipopt})"


def terminal_progress(line: str) -> None:
    """Print a stage line to stderr (the command line's ``progress`` on a terminal)."""
    print(f"  {line}", file=sys.stderr, flush=True)


def _axis_problems(problem: Sizing) -> list[Sizing]:
    """One sub-problem per axis, with that axis's load cases.

    The axes share no parameter and each constraint belongs to one axis, and the
    objective is a sum (the mass: the base counted in the first sub-problem only) or a
    maximum (the peak) of per-axis terms, so the sub-problems' optima together are the
    optimum, exactly.
    """
    subs = []
    for k, axis in enumerate(
        a for a in problem.axes if a.name in {c.axis for c in problem.load_cases}
    ):
        model = problem.mass_model if k == 0 else replace(problem.mass_model, base=0.0)
        cases = tuple(c for c in problem.load_cases if c.axis == axis.name)
        subs.append(replace(problem, axes=(axis,), load_cases=cases, mass_model=model))
    return subs


_RANK = ("optimal", "local", "unverified", "infeasible", "failed")


def _part_status(problem: Sizing, part: SizingResult, parts: list[SizingResult]) -> str:
    """An axis's share in the problem's status.  The peak of a problem is its largest
    axis's, so an axis whose verified design holds with a peak more than :data:`MARGIN`
    below another axis's cannot make the problem's answer better or worse: it counts as
    ``optimal`` whatever its own optimality (it need only hold).  A mass adds every
    axis's, and each counts as it is."""
    if problem.objective != "peak_g" or not (part.verified and part.objective):
        return part.status
    if part.get("violation", 0.0) > FEASIBLE or part.status not in ("optimal", "local"):
        return part.status
    peaks = [p.objective["value"] for p in parts if p.objective]
    below = part.objective["value"] < max(peaks) * (1 - MARGIN)
    return "optimal" if below else part.status


def _combine(problem: Sizing, parts: list[SizingResult], t_start: float) -> SizingResult:
    """The whole problem's result from its per-axis results (see :func:`_axis_problems`),
    load cases back in the problem's order."""
    import numpy as np

    status = max((_part_status(problem, p, parts) for p in parts), key=_RANK.index)
    axes = [a.name for a in problem.axes if a.name in {c.axis for c in problem.load_cases}]
    queues = {name: list(p.load_cases) for name, p in zip(axes, parts, strict=True)}
    cases = [queues[c.axis].pop(0) for c in problem.load_cases if queues[c.axis]]
    objective = None
    if all(p.objective for p in parts):
        values = [p.objective["value"] for p in parts]
        value = max(values) if problem.objective == "peak_g" else sum(values)
        objective = {**parts[0].objective, "value": value}
    diagnoses = [p.diagnosis for p in parts if p.get("diagnosis")]
    why = None
    if diagnoses:
        why = {
            "violated": [v for d in diagnoses for v in d["violated"]],
            "physical_limit": [x for d in diagnoses for x in d["physical_limit"]],
            "no_seat_can": any(d["no_seat_can"] for d in diagnoses),
        }
    better_parts = {n: p.get("better") for n, p in zip(axes, parts, strict=True)}
    return SizingResult(
        status=status,
        success=status == "optimal",
        verified=all(p.verified for p in parts),
        message="; ".join(f"{n}: {p.message}" for n, p in zip(axes, parts, strict=True)),
        x=np.concatenate([np.atleast_1d(p.get("x", [])) for p in parts]),
        fun=None if objective is None else objective["value"],
        objective=objective,
        design={k: v for p in parts for k, v in p.design.items()},
        load_cases=cases,
        nlp={name: p.get("nlp") for name, p in zip(axes, parts, strict=True)},
        active=[a for p in parts for a in (p.get("active") or [])],
        violation=max(p.get("violation", 0.0) for p in parts),
        diagnosis=why,
        better={n: b for n, b in better_parts.items() if b} or None,
        certificate={n: p.get("certificate") for n, p in zip(axes, parts, strict=True)},
        starts=sum(p.get("starts", 0) for p in parts),
        solve_time_s=time.perf_counter() - t_start,
    )
