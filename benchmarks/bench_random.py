"""Benchmark: the sizing solver on seeded random problems against an independent optimum.

For every seed (tests/random_problems.py: every law, any subset of parameters free, Table I
and 14 CFR x.562 pulses, fixed and worst timing, one to three axes, both objectives), prints
JSON: the solver's status, objective and solve time (wall and this process's CPU), the
independent optimum (tests/exact_search.py: grid and COBYLA on the batch simulator, never
the NLP) and the gap to it, and a 20,000-start check of the reported design: every load
case whose secondary may start anywhere is run at 20,000 evenly spaced starts, and any
start at which the design exceeds a limit, breaks or bottoms is a violation.

Summary: fraction verified, fraction within 0.5 % of the independent optimum (of the
problems where either finds a feasible design), the worst gap, the violations, the statuses
the median and largest solve time, and the share of the suite's solve time each stage
of the solver takes (from its progress lines).  Targets: every problem within 0.5 %, no violation,
median ≤ 1 s, largest ≤ 5 s.

Usage: ``python benchmarks/bench_random.py [first_seed] [count] [workers]`` (default 0 60 2).
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor, TimeoutError
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

TIMEOUT_S = 300.0
CHECK_STARTS = 20_000
TARGET_GAP = 5e-3


def _one(seed: int) -> dict:
    from exact_search import exact_search
    from random_problems import random_problem
    from test_random_problems import violations

    from seatopt.sizing import solve

    problem = random_problem(seed)
    stages = _Stages()
    t0, c0 = time.perf_counter(), time.process_time()
    result = solve(problem, progress=stages)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    t0 = time.perf_counter()
    best = exact_search(problem)
    value = result.objective["value"] if result.objective and result.design else None
    feasible = result.status in ("optimal", "local") and result.verified
    gap = None
    if best.value is not None and feasible:
        gap = (value - best.value) / best.value
    return {
        "seed": seed,
        "status": result.status,
        "verified": bool(result.verified),
        "objective": value,
        "independent": best.value,
        "gap": gap,
        "missed": best.value is not None and not feasible,
        "solve_s": wall,
        "solve_cpu_s": cpu,
        "stage_s": stages.seconds,
        "independent_s": time.perf_counter() - t0,
        "violations": violations(problem, result, CHECK_STARTS) if feasible else 0,
        "axes": len(problem.axes),
        "free": sum(1 for a in problem.axes for v in a.params.values() if hasattr(v, "lo")),
        "worst_timing": any(c.worst for c in problem.load_cases),
        "objective_kind": problem.objective,
    }


class _Stages:
    """The solver's progress lines as wall seconds per stage (screen, descent, vertex,
    local solve): each line closes the stage it names, so the time since the previous line
    is that stage's."""

    def __init__(self) -> None:
        self.last = time.perf_counter()
        self.seconds: dict[str, float] = {}

    def __call__(self, line: str) -> None:
        now = time.perf_counter()
        stage = "local solve" if line.startswith("local solve") else line.split(":")[0]
        stage = stage if stage in STAGES else "other"
        self.seconds[stage] = self.seconds.get(stage, 0.0) + now - self.last
        self.last = now


STAGES = ("screen", "descent", "vertex", "local solve")


def run(first: int = 0, count: int = 60, workers: int = 2) -> dict:
    rows = []
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {seed: pool.submit(_one, seed) for seed in range(first, first + count)}
        for seed, fut in futures.items():
            try:
                row = fut.result(timeout=TIMEOUT_S)
            except TimeoutError:
                row = {"seed": seed, "status": "timeout"}
            except Exception as exc:  # a crash is a result of the benchmark too
                row = {"seed": seed, "status": "error", "error": repr(exc)}
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
        pool.shutdown(cancel_futures=True)
    solved = [r for r in rows if "solve_s" in r]
    judged = [r for r in solved if r["gap"] is not None or r["missed"]]
    within = [r for r in judged if r["gap"] is not None and r["gap"] <= TARGET_GAP]
    statuses: dict[str, int] = {}
    for r in rows:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    times = [r["solve_s"] for r in solved]
    stage_total = {k: sum(r["stage_s"].get(k, 0.0) for r in solved) for k in (*STAGES, "other")}
    return {
        "benchmark": "seatopt solve on seeded random problems against an independent optimum",
        "seeds": [first, first + count - 1],
        "problems": len(rows),
        "statuses": statuses,
        "fraction_verified": sum(r.get("verified", False) for r in rows) / len(rows),
        "judged": len(judged),
        "fraction_within_0.5%": len(within) / len(judged) if judged else None,
        "worst_gap": max((r["gap"] for r in judged if r["gap"] is not None), default=None),
        "missed_feasible": [r["seed"] for r in judged if r["missed"]],
        "violations": sum(r.get("violations", 0) for r in solved),
        "median_solve_s": statistics.median(times) if times else None,
        "max_solve_s": max(times) if times else None,
        "median_solve_cpu_s": statistics.median(r["solve_cpu_s"] for r in solved)
        if solved
        else None,
        "stage_share": {k: v / sum(times) for k, v in stage_total.items()} if times else None,
        "targets": {"within": TARGET_GAP, "violations": 0, "median_s": 1.0, "max_s": 5.0},
        "rows": rows,
    }


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:4]]
    print(json.dumps(run(*args), indent=2))
