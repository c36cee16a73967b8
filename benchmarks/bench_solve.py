"""Benchmark: seatopt's sizing optimiser against a black-box baseline, in the same run.

For every shipped sizing problem: seatopt's solve time and verified objective beside
``scipy.optimize.differential_evolution`` driving the exact simulator over the same bounds
(the batch simulator at the worst secondary start, the figures seatopt verifies with; the
constraints as a penalty: any exact violation of stroke, peak limit, break or bottoming
makes a design infeasible and ranks it by its violation).  Prints JSON.

DE runs twice: with ``tol=1e-6`` (run until its population has collapsed) and with
scipy's default ``tol=0.01``, which on the shipped problems stops sooner within 0.1 % of
the same optimum (both with
``polish=False``: scipy's L-BFGS-B polish would difference a penalised, kinked objective,
costing DE runs for no better answer).  For each run the
benchmark also records when DE first came within 0.5 % of seatopt's objective
(``to_target``): a lower bound for any stopping rule DE could be given, since it needs
the answer to be known.

With ``--literal`` DE also runs as scipy's call reads with the same bounds and
constraints (:func:`_baseline_literal`: the violation as a ``NonlinearConstraint``, tol
and polish at their defaults).

Targets: an objective at least as good (within +0.5 %); on problems with five or more free
parameters or a secondary at its worst start, seatopt's verified answer at least 20 times
sooner than DE first reaches the same objective (``speedup_to_same_objective``).
``--random N`` adds the first N random seeds' hard problems (tests/random_problems.py).
Each problem's row is also printed to stderr as soon as it is measured; give problem
file names as arguments to run only those.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution

from seatopt.problem import build_sizing, load_sizing
from seatopt.sizing import solve
from seatopt.sizing.exact import exact_case as _exact_case
from seatopt.sizing.exact import objective_value as _objective_value
from seatopt.sizing.exact import violation as _violation
from seatopt.sizing.model import design_values as _values
from seatopt.sizing.model import free_variables as _free_variables

# DE's wall-clock budget per problem (a 6-variable problem with sequences would otherwise
# run for hours here); a row stopped by it says so.
BUDGET_S = 900.0
PROBLEMS = sorted(Path(__file__).resolve().parent.parent.glob("problems/min-*.toml"))


class _Budget:
    """DE's callback: stop once the run has used :data:`BUDGET_S` since ``t0``; ``hit``
    says whether it did (a polish after the stop can run on past the budget)."""

    def __init__(self, t0: float) -> None:
        self.t0, self.hit = t0, False

    def __call__(self, *_args) -> bool:
        self.hit = self.hit or time.perf_counter() - self.t0 > BUDGET_S
        return self.hit


def _baseline(sizing, tol: float, target: float | None, seed: int = 1) -> dict:
    """DE on the exact simulator; ``target``: the objective whose +0.5 % DE's
    ``to_target`` figures are measured against (None: seatopt's answer is not
    verified, so there is no target)."""
    free = _free_variables(sizing)
    calls = 0
    reached = None  # when DE's best first came within 0.5 % of the target

    def cost(s: np.ndarray) -> float:
        nonlocal calls, reached
        calls += 1
        values = _values(sizing, free, s)
        try:
            # The same exact figures seatopt verifies with, from the batch simulator at the
            # worst secondary start: a sampled worst case would let DE "beat" it by missing it.
            exact = [_exact_case(sizing, values, c) for c in sizing.load_cases]
        except ValueError:
            return 1e6
        violation = _violation(sizing, exact)
        objective = _objective_value(sizing, values, exact)
        near = target is not None and objective <= target * 1.005
        if reached is None and violation <= 0.0 and near:
            reached = {"simulations": calls, "time_s": time.perf_counter() - t0}
        return objective if violation <= 0.0 else 1e3 * (1.0 + violation)

    t0 = time.perf_counter()
    out_of_time = _Budget(t0)
    res = differential_evolution(
        cost,
        [(0.0, 1.0)] * len(free),
        seed=seed,
        tol=tol,
        polish=False,
        maxiter=200,
        callback=out_of_time,
    )
    return {
        "tol": tol,
        "objective": float(res.fun),
        "time_s": time.perf_counter() - t0,
        "simulations": calls,
        "feasible": bool(res.fun < 1e3),
        # Stopped by the budget, not converged: its time is a lower bound of DE's.
        "budget_exhausted": out_of_time.hit,
        "to_target": reached,
    }


def _baseline_literal(sizing, target: float | None, seed: int = 1) -> dict:
    """DE as scipy's call reads with the same bounds and constraints: the constraint
    violation as a ``NonlinearConstraint`` (scipy's feasibility rules instead of the
    penalty), ``tol`` and ``polish`` at their defaults (the polish is then scipy's
    trust-constr, finite differences on the exact runs).  Objective and constraint share
    one exact run per design (cached), so ``simulations`` counts designs run."""
    free = _free_variables(sizing)
    cache: dict[tuple, tuple[float, float]] = {}
    reached = None

    def run(s: np.ndarray) -> tuple[float, float]:
        nonlocal reached
        key = tuple(float(v) for v in s)
        if key not in cache:
            values = _values(sizing, free, s)
            try:
                exact = [_exact_case(sizing, values, c) for c in sizing.load_cases]
                got = (_objective_value(sizing, values, exact), _violation(sizing, exact))
            except ValueError:
                got = (1e6, 1e6)
            cache[key] = got
            near = target is not None and got[0] <= target * 1.005
            if reached is None and got[1] <= 0.0 and near:
                reached = {"simulations": len(cache), "time_s": time.perf_counter() - t0}
        return cache[key]

    t0 = time.perf_counter()
    out_of_time = _Budget(t0)  # the polish that follows a stop is not bounded by it
    res = differential_evolution(
        lambda s: run(s)[0],
        [(0.0, 1.0)] * len(free),
        seed=seed,
        constraints=NonlinearConstraint(lambda s: run(s)[1], -np.inf, 0.0),
        callback=out_of_time,
    )
    violation = run(res.x)[1]
    return {
        "tol": 0.01,
        "polish": True,
        "constraints": "NonlinearConstraint",
        "objective": float(res.fun),
        "time_s": time.perf_counter() - t0,
        "simulations": len(cache),
        "feasible": bool(violation <= 0.0),
        "budget_exhausted": out_of_time.hit,
        "to_target": reached,
    }


TARGET_SPEED_UP = 20.0  # on problems with 5 or more free parameters or worst timing


def _versus(value: float, ours: float, base: dict) -> dict:
    """Objective ratio, speed-ups and targets of seatopt against one DE run."""
    ok = bool(base["feasible"] and value <= base["objective"] * 1.005)
    to = base["to_target"]  # None: never within 0.5 % of seatopt's objective
    return {
        "objective_ratio": value / base["objective"] if base["feasible"] else None,
        "speedup": base["time_s"] / ours,
        "speedup_to_target": None if to is None else to["time_s"] / ours,
        "objective_within_0.5%": ok,
    }


def _hard(sizing) -> bool:
    """Five or more free parameters, or a secondary at its worst start."""
    free = len(_free_variables(sizing))
    return free >= 5 or any(c.worst for c in sizing.load_cases)


def _problems(names, random_count: int):
    """(name, sizing) of the shipped problems asked for and of the first ``random_count``
    random seeds whose problem is hard (:func:`_hard`)."""
    for path in [p for p in PROBLEMS if not names or p.name in names]:
        yield path.name, build_sizing(load_sizing(path))
    if random_count:
        sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
        from random_problems import random_problem

        for seed in range(random_count):
            sizing = random_problem(seed)
            if _hard(sizing):
                yield f"random-{seed}", sizing


def run(names=(), literal: bool = False, random_count: int = 0) -> dict:
    rows = []
    for name, sizing in _problems(names, random_count):
        t0 = time.perf_counter()
        result = solve(sizing)
        ours = time.perf_counter() - t0
        value = float(result.objective["value"]) if result.objective else float("nan")
        target = value if result.verified else None
        tight = _baseline(sizing, 1e-6, target)
        default = _baseline(sizing, 0.01, target)
        extra = {}
        if literal:
            base = _baseline_literal(sizing, target)
            extra = {"differential_evolution_literal": base}
            extra |= {"versus_literal": _versus(value, ours, base)}
        # A worst-timing case is a sweep of secondary timings (many scenarios): the 15 s
        # class of "a worst-timing multi-load-case problem", like several load cases.
        several = len(sizing.load_cases) > 1 or any(c.worst for c in sizing.load_cases)
        limit = 15.0 if several else 2.0
        to = tight["to_target"]
        rows.append(
            {
                "problem": name,
                "hard": _hard(sizing),
                "seatopt": {"status": result.status, "objective": value, "time_s": ours},
                "speedup_to_same_objective": None if to is None else to["time_s"] / ours,
                "meets_20x": None
                if not _hard(sizing) or to is None
                else to["time_s"] / ours >= TARGET_SPEED_UP,
                "differential_evolution": tight,
                "differential_evolution_default_tol": default,
                "versus_tol_1e-6": _versus(value, ours, tight),
                "versus_default_tol": _versus(value, ours, default),
                **extra,
                f"under_{limit:g}s": ours < limit,
            }
        )
        print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    return {
        "benchmark": "sizing: seatopt vs differential evolution on the exact simulator",
        **_summary(rows),
        "problems": rows,
    }


def _summary(rows: list[dict]) -> dict:
    """The figures of the table: how many problems, how many hard, the least and median
    speed-up to DE's first reaching seatopt's objective (all and hard ones), against DE run
    to ``tol=1e-6``, and how many hard problems meet the target."""

    def spread(values: list[float]) -> dict:
        if not values:
            return {"min": None, "median": None, "max": None}
        return {"min": min(values), "median": statistics.median(values), "max": max(values)}

    def speedups(subset: list[dict], key) -> list[float]:
        return [v for r in subset if (v := key(r)) is not None]

    def to_target(r: dict) -> float | None:
        return r["speedup_to_same_objective"]

    def to_tol(r: dict) -> float | None:
        return r["versus_tol_1e-6"]["speedup"]

    hard = [r for r in rows if r["hard"]]
    return {
        "count": len(rows),
        "hard": len(hard),
        "hard_meeting_20x": sum(bool(r["meets_20x"]) for r in hard),
        "objective_within_0.5%_of_de": sum(
            r["versus_tol_1e-6"]["objective_within_0.5%"] for r in rows
        ),
        "speedup_to_same_objective": spread(speedups(rows, to_target)),
        "hard_speedup_to_same_objective": spread(speedups(hard, to_target)),
        "speedup_vs_de_tol_1e-6": spread(speedups(rows, to_tol)),
        "target_speedup_hard": TARGET_SPEED_UP,
    }


if __name__ == "__main__":
    args = sys.argv[1:]
    literal = "--literal" in args
    count = 0
    if "--random" in args:
        count = int(args[args.index("--random") + 1])
        args = [a for i, a in enumerate(args) if a != "--random" and args[i - 1] != "--random"]
    print(json.dumps(run([a for a in args if a != "--literal"], literal, count), indent=2))
