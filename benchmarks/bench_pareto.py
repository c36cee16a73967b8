"""Benchmark: a 30-point Pareto front of a single-load-case problem, 1 and 2 workers.

The target: the front in under 30 s with 2 workers, and at least 1.7 times
faster with 2 workers than with 1, measured in the same run.  The problem is the shipped
least-peak problem (Table I transport 80 ft/s, elastic–plastic seat), the front peak g
against stroke, 30 stroke limits over the default range (0.5 to 1.5 times its 1 ft).
The default front warm-starts each point from a neighbour and then checks it from cold
(:mod:`seatopt.studies.pareto`).  Also measured, with 2 workers: the same front without the cold
checks (``check=False``), and with every point solved cold once (no warm starts); and how
the fronts differ point by point (peak g at the same stroke limit: the largest absolute
difference, and the signed extremes of another front minus the default one, so that a
positive figure is a point where the default front is lower).  Wall times include
starting the worker processes.

Prints one JSON object.  Run: ``.venv/bin/python benchmarks/bench_pareto.py [--points N]``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from seatopt.problem import build_sizing, load_sizing
from seatopt.studies import pareto
from seatopt.studies.executor import Executor

PROBLEM = Path(__file__).resolve().parents[1] / "problems" / "min-peak-transport-80.toml"


def _run(sizing, spec, workers: int, warm: bool, starts: int, check: bool = True) -> dict:
    t0 = time.perf_counter()
    with Executor(workers=workers) as ex:
        front = pareto.pareto(
            sizing,
            spec,
            executor=ex,
            starts=starts,
            warm=warm,
            check=check,
            label="",
        )
    wall = time.perf_counter() - t0  # pool start-up included: it is part of the user's wait
    times = [p["record"]["solve_time_s"] for p in front.points if "record" in p]
    return {
        "workers": workers,
        "warm": warm,
        "check": warm and check,
        "wall_s": wall,
        "counts": front.counts(),
        "solve_time_sum_s": sum(times),
        "solve_time_max_s": max(times) if times else None,
        "peak_g": [p["y"] for p in front.points],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=30)
    args = ap.parse_args()
    problem = load_sizing(PROBLEM)
    sizing = build_sizing(problem)
    spec = pareto.front_spec(sizing, "stroke", "peak_g", args.points)
    opts = problem.options
    runs = [
        _run(sizing, spec, 1, True, opts.starts),
        _run(sizing, spec, 2, True, opts.starts),
        _run(sizing, spec, 2, False, opts.starts),
        _run(sizing, spec, 2, True, opts.starts, check=False),
    ]
    serial, parallel, cold, unchecked = runs

    def diffs(a, b):
        return [u - v for u, v in zip(a["peak_g"], b["peak_g"], strict=True) if None not in (u, v)]

    def gap(a, b):
        d = diffs(a, b)
        return max(abs(x) for x in d) if d else None

    def extremes(other):
        d = diffs(other, parallel)
        return {"min": min(d), "max": max(d)} if d else None

    out = {
        "benchmark": "pareto front, 30 points, single load case",
        "problem": PROBLEM.name,
        "points": args.points,
        "cpus": os.cpu_count(),
        "runs": [{k: v for k, v in r.items() if k != "peak_g"} for r in runs],
        "speedup_2_workers": serial["wall_s"] / parallel["wall_s"],
        "target_wall_2_workers_s": 30.0,
        "target_speedup": 1.7,
        "meets_wall_target": parallel["wall_s"] < 30.0,
        "meets_speedup_target": serial["wall_s"] / parallel["wall_s"] >= 1.7,
        "max_peak_difference_g_1_vs_2_workers": gap(serial, parallel),
        "max_peak_difference_g_warm_vs_cold": gap(parallel, cold),
        "peak_g_cold_minus_default": extremes(cold),
        "peak_g_unchecked_minus_default": extremes(unchecked),
        "cold_over_warm_wall": cold["wall_s"] / parallel["wall_s"],
        "unchecked_over_warm_wall": unchecked["wall_s"] / parallel["wall_s"],
    }
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
