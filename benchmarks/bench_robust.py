"""Benchmark: a 2000-sample Monte Carlo study of one design, in one and in two processes,
beside the same study with one reference simulation a sample (the baseline).

The design is the optimum of ``problems/min-peak-transport-80.toml`` (elastic-plastic,
plateau = strength, 1 ft of stroke, Table I transport 80 ft/s) as ``seatopt solve`` gives
it, written here literally so that the benchmark times the study, not the solver.  The
uncertainty model is the default of docs/sweeps.md.  Targets: 2000 samples in under 60 s,
and the batch simulator's study (one process) at least 10 times faster than the baseline's
(``simulator="reference"``, one :func:`seatopt.simulate` run per sample) in the same run.

Prints JSON: wall time per run, samples per second, this process's CPU time, the
probability of exceeding the stroke limit (the same in every run: the samples do not depend
on the worker count or the simulator), and whether each run met the target.
"""

from __future__ import annotations

import json
import sys
import time

from seatopt.problem import build_sizing, load_sizing
from seatopt.studies.executor import Executor
from seatopt.studies.robust import robust_model, robust_study

PROBLEM = "problems/min-peak-transport-80.toml"
DESIGN = {"longitudinal": {"strength": 14443.1, "natural_frequency": 29.958}}  # the optimum
SAMPLES = 2000
TARGET_S = 60.0


TARGET_SPEED_UP = 10.0


def run(samples: int = SAMPLES, workers: tuple[int, ...] = (1, 2)) -> dict:
    sizing = build_sizing(load_sizing(PROBLEM))
    model = robust_model(None)
    runs = {}
    for simulator in ("batch", "reference"):  # first calls (the compiled kernel's cache load)
        robust_study(sizing, DESIGN, model, samples=4, seed=1, simulator=simulator)
    plan = [(n, "batch") for n in workers] + [(1, "reference")]
    for n, simulator in plan:
        t0, c0 = time.perf_counter(), time.process_time()
        with Executor(workers=n) as ex:  # pool start-up is part of the time
            res = robust_study(
                sizing, DESIGN, model, samples=samples, seed=1, executor=ex, simulator=simulator
            )
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        (lc,) = res.summary["load_cases"]
        stroke = next(x for x in lc["limits"] if x["limit"] == "stroke")
        runs[f"{simulator}, workers={n}"] = {
            "wall_s": wall,
            "samples_per_s": samples / wall,
            # CPU of this process: with workers=1 all the work, a measure that other jobs
            # on the machine do not inflate; with workers it is the dispatching alone.
            "cpu_s_this_process": cpu,
            "completed": res.summary["completed"],
            "p_stroke_exceeded": stroke["probability"],
            "ci95": stroke["ci95"],
            "under_target": wall < TARGET_S,
        }
    speed_up = runs["reference, workers=1"]["wall_s"] / runs["batch, workers=1"]["wall_s"]
    return {
        "benchmark": f"Monte Carlo, {samples} samples of one design",
        "speed_up_over_reference": speed_up,
        "target_speed_up": TARGET_SPEED_UP,
        "speed_up_met": speed_up >= TARGET_SPEED_UP,
        "problem": PROBLEM,
        "design": DESIGN,
        "model": "defaults (docs/sweeps.md)",
        "target_s": TARGET_S,
        "runs": runs,
        "same_answer": len({json.dumps(r["ci95"]) for r in runs.values()}) == 1,
    }


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else SAMPLES
    print(json.dumps(run(n), indent=2))
