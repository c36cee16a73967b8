"""Benchmark: limiting-performance LPs of seatopt.bounds.

Prints JSON: the wall time of one peak bound for a 0.5 s pulse (Table I cargo 50 ft/s:
a 0.5 s half-sine base with a secondary) at 0.1 ms steps (target < 1 s), and of the
30-point bound curve, strokes 1 in to 12 in, re-solved parametrically (target < 10 s),
for each scheme, with the solver used; and beside it the same peak bound (``zoh``) by each
installed LP solver, the figures behind the choice of Clarabel as the default.
"""

from __future__ import annotations

import json
import time

import numpy as np

from seatopt import bounds, pulses

INCH = 0.0254


def run(solver: str = "CLARABEL") -> dict:
    pulse = pulses.table_i("cargo", 50)
    out: dict = {"pulse": "table_i cargo 50 ft/s (0.5 s)", "dt_s": 1e-4, "solver": solver}
    bounds.peak_bound(pulse, 8 * INCH, dt=1e-3, solver=solver)  # imports, caches
    for scheme in bounds.SCHEMES:
        t0 = time.perf_counter()
        r = bounds.peak_bound(pulse, 8 * INCH, dt=1e-4, scheme=scheme, solver=solver)
        single = time.perf_counter() - t0
        strokes = np.linspace(1, 12, 30) * INCH
        curves = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            c = bounds.bound_curve(
                pulse, strokes, dt=1e-4, scheme=scheme, solver=solver, workers=workers
            )
            curves[workers] = (time.perf_counter() - t0, c)
        same = bool(np.allclose(curves[1][1].peak_g, curves[2][1].peak_g, rtol=1e-6))
        out[scheme] = {
            "steps": int(r.t.size - 1),
            "single_bound_s": single,
            "single_target_met": single < 1.0,
            "peak_g_at_8in": r.peak_g,
            "curve_30_serial_s": curves[1][0],
            "curve_30_two_workers_s": curves[2][0],
            "curve_target_met": curves[2][0] < 10.0,
            "curves_identical": same,
            "curve_mean_solve_s": float(np.mean(curves[1][1].solve_times)),
            "curve_peak_g_1in_12in": [
                float(curves[1][1].peak_g[0]),
                float(curves[1][1].peak_g[-1]),
            ],
            "status": r.status,
        }
    out["solver_comparison_s"] = _solvers(pulse)
    return out


def _solvers(pulse) -> dict:
    """Wall time of the 0.1 ms peak bound by Clarabel and by HiGHS, where installed."""
    import cvxpy as cp

    times: dict = {}
    for solver in ("CLARABEL", "HIGHS"):
        if solver not in cp.installed_solvers():
            continue
        t0 = time.perf_counter()
        r = bounds.peak_bound(pulse, 8 * INCH, dt=1e-4, scheme="zoh", solver=solver)
        times[solver] = {"s": time.perf_counter() - t0, "peak_g_at_8in": r.peak_g}
    return times


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
