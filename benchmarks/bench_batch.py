"""Benchmark: the batch simulator against the reference simulator and a solve_ivp model.

Prints JSON, every figure measured in one run on this machine (compare ratios, not
seconds).  For the report's worked-example seat (28 g, 11.5 cps, plateau = strength, break
at 1 ft, 200 lb) on the eight Table I first-deceleration pulses:

- ``batch_us``: per-run time of :func:`seatopt.batch.simulate` in a batch of identical runs
  (best of three), and ``batch_call_us``, one run through the whole Python call;
- ``reference_us``: :func:`seatopt.simulate` (median);
- ``solve_ivp_us``: the model as a user would write it with
  :func:`scipy.integrate.solve_ivp` (RK45, rtol 1e-9, the plastic set as a state, a
  terminal break event, the peak read off a 0.1 ms grid), with how far its peak and stroke
  are from the batch's;
- ``speed_up``: reference over batch (target ≥ 100, i.e. ≤ 30 µs a run).

Then the worst timing on transport 80 ft/s: a 1,000-start sweep (target ≤ 30 ms) and a
:func:`seatopt.batch.worst_case` search (its runs and time).  The first call's compile (or
cache load) time is reported as ``first_call_s``.
"""

from __future__ import annotations

import json
import statistics
import time

import numpy as np
from bench_sim import MASS, _seat  # the same seat as the reference's own benchmark
from scipy.integrate import solve_ivp

from seatopt import batch, pulses, seats, simulate

G = 9.80665
TARGET_SPEED_UP = 100.0
TARGET_SWEEP_MS = 30.0


def _solve_ivp_run(seat: seats.ElasticPlastic, pulse, t_end: float) -> tuple[float, float]:
    """An elastic–perfectly-plastic seat as a user writes it for solve_ivp: state (x, ẋ, x_p),
    the plastic set x_p growing while the spring force sits at the strength and the seat
    loads; one-sided contact; a terminal event at the break stroke."""
    k, f_y, m, x_b = seat.stiffness, seat.strength, MASS, seat.break_stroke

    def rhs(t, y):
        x, v, xp = y
        f = k * (x - xp)
        dxp = 0.0
        if f >= f_y and v > 0.0:
            f, dxp = f_y, v
        f = max(f, 0.0)
        return [v, float(pulse(t)) - f / m, dxp]

    def broke(t, y):
        return y[0] - x_b

    broke.terminal = True
    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        [0.0, 0.0, 0.0],
        rtol=1e-9,
        atol=1e-12,
        dense_output=True,
        events=broke,
        max_step=pulse.duration / 50,
    )
    t = np.arange(0.0, sol.t[-1], 1e-4)
    x, _, xp = sol.sol(t)
    force = np.clip(np.minimum(k * (x - xp), f_y), 0.0, None)
    return float(np.max(force) / m / G), float(np.max(x))


def _timed(fn, repeats: int) -> list[float]:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def _case(seat, pulse, batch_runs: int, repeats: int) -> dict:
    many = [pulse] * batch_runs
    per_run = min(_timed(lambda: batch.simulate(seat, many, mass=MASS), 3)) / batch_runs
    call = statistics.median(_timed(lambda: batch.simulate(seat, pulse, mass=MASS), repeats))
    ref_times = _timed(lambda: simulate(seat, pulse, mass=MASS), repeats)
    tr = simulate(seat, pulse, mass=MASS)
    res = batch.simulate(seat, pulse, mass=MASS)
    t0 = time.perf_counter()
    ivp_peak, ivp_stroke = _solve_ivp_run(seat, pulse, float(tr.t[-1]))
    ivp_time = time.perf_counter() - t0
    reference = statistics.median(ref_times)
    return {
        "batch_us": 1e6 * per_run,
        "batch_call_us": 1e6 * call,
        "reference_us": 1e6 * reference,
        "solve_ivp_us": 1e6 * ivp_time,
        "speed_up": reference / per_run,
        "speed_up_over_solve_ivp": ivp_time / per_run,
        "meets_target": reference / per_run >= TARGET_SPEED_UP,
        "peak_g": float(res.peak_g),
        "max_stroke_m": float(res.max_stroke),
        "peak_rel_diff_vs_reference": abs(float(res.peak) - tr.peak) / tr.peak,
        "stroke_rel_diff_vs_reference": abs(float(res.max_stroke) - tr.max_stroke) / tr.max_stroke,
        "solve_ivp_peak_rel_diff": abs(ivp_peak - float(res.peak_g)) / float(res.peak_g),
        "solve_ivp_stroke_rel_diff": abs(ivp_stroke - float(res.max_stroke))
        / float(res.max_stroke),
    }


def _worst_timing(seat) -> dict:
    pulse = pulses.table_i("transport", 80)
    lo, hi = pulse.secondary_window()
    starts = np.linspace(lo, hi, 1000)
    sweep = min(_timed(lambda: batch.sweep(seat, pulse, starts, mass=MASS), 3))
    search = _timed(lambda: batch.worst_case(seat, pulse, mass=MASS), 3)
    found = batch.worst_case(seat, pulse, mass=MASS)
    return {
        "pulse": "Table I transport 80 ft/s",
        "sweep_1000_starts_ms": 1e3 * sweep,
        "sweep_target_ms": TARGET_SWEEP_MS,
        "sweep_meets_target": 1e3 * sweep <= TARGET_SWEEP_MS,
        "worst_case_ms": 1e3 * min(search),
        "worst_case_runs": found.runs,
        "worst_stroke_m": found["stroke"].value,
        "worst_stroke_start_s": found["stroke"].start[0],
        "worst_peak_g": found["peak_g"].value,
    }


def run(batch_runs: int = 2000, repeats: int = 20) -> dict:
    seat = _seat()
    t0 = time.perf_counter()
    batch.simulate(seat, pulses.table_i("transport", 80), mass=MASS)
    first_call = time.perf_counter() - t0
    cases = {}
    for cat in ("transport", "cargo"):
        for dv in (50, 80, 130, 180):
            cases[f"{cat}-{dv}"] = _case(seat, pulses.table_i(cat, dv), batch_runs, repeats)
    return {
        "benchmark": "batch simulator, elastic-plastic seat, Table I pulses",
        "seat": "28 g, 11.5 Hz, plateau = strength, break at 1 ft, 200 lb occupant",
        "first_call_s": first_call,
        "target_speed_up": TARGET_SPEED_UP,
        "worst_speed_up": min(c["speed_up"] for c in cases.values()),
        "median_batch_us": statistics.median(c["batch_us"] for c in cases.values()),
        "worst_batch_us": max(c["batch_us"] for c in cases.values()),
        "target_met": all(c["meets_target"] for c in cases.values()),
        "cases": cases,
        "worst_timing": _worst_timing(seat),
    }


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
