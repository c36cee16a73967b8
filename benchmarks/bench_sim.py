"""Benchmark: one exact simulation of an elastic–plastic seat through a Table I pulse.

Prints JSON: for each of the eight Table I first-deceleration pulses, with the seat of the
report's worked example (28 g, 11.5 cps, flat plateau, 1 ft break stroke, 200 lb), the best
and median wall time of ``seatopt.simulate`` (closed-form propagation, the default) and of
the same simulation integrated numerically (``method="dop853"``, the reference baseline),
measured in the same run, interleaved so that both see the same machine load (and the CPU
time of this process, which other jobs on a shared machine hardly change); whether each
wall-time median meets the 20 ms target; and how far the two answers differ (peak, stroke,
event times), which is the accuracy check of the fast path.
"""

from __future__ import annotations

import json
import statistics
import time

import numpy as np

from seatopt import pulses, seats, simulate

MASS = 90.718474
G = 9.80665
TARGET_MS = 20.0


def _seat() -> seats.ElasticPlastic:
    f_d = 28 * G * MASS
    k = seats.stiffness_from_frequency(11.5, MASS)
    return seats.ElasticPlastic(stiffness=k, strength=f_d, plateau=f_d, break_stroke=0.3048)


def _timed(seat, pulse, method: str) -> tuple[float, float, object]:
    """Wall and CPU time (this process only: robust to other jobs on the machine)."""
    t0, c0 = time.perf_counter(), time.process_time()
    tr = simulate(seat, pulse, mass=MASS, method=method)
    return time.perf_counter() - t0, time.process_time() - c0, tr


def _case(seat, pulse, repeats: int, numerical_repeats: int) -> dict:
    simulate(seat, pulse, mass=MASS)  # warm caches (composite peak, imports)
    fast, slow, fast_cpu, slow_cpu = [], [], [], []
    for i in range(repeats):
        dt, cpu, tr = _timed(seat, pulse, "auto")
        fast.append(dt)
        fast_cpu.append(cpu)
        if i < numerical_repeats:
            dt, cpu, ref = _timed(seat, pulse, "dop853")
            slow.append(dt)
            slow_cpu.append(cpu)
    kinds_match = [e.kind for e in tr.events] == [e.kind for e in ref.events]
    median = 1e3 * statistics.median(fast)
    return {
        "median_ms": median,
        "best_ms": 1e3 * min(fast),
        "numerical_median_ms": 1e3 * statistics.median(slow),
        "numerical_best_ms": 1e3 * min(slow),
        "cpu_median_ms": 1e3 * statistics.median(fast_cpu),
        "numerical_cpu_median_ms": 1e3 * statistics.median(slow_cpu),
        "speed_up": statistics.median(slow) / statistics.median(fast),
        "meets_target": median < TARGET_MS,
        "peak_g": tr.peak_g,
        "max_stroke_m": tr.max_stroke,
        "broke": tr.broke,
        "energy_residual": tr.energy_residual(),
        "peak_rel_diff_vs_numerical": abs(tr.peak - ref.peak) / ref.peak,
        "stroke_rel_diff_vs_numerical": abs(tr.max_stroke - ref.max_stroke) / ref.max_stroke,
        "events_match_numerical": kinds_match,
        "event_time_max_diff_s": (
            max(abs(a.t - b.t) for a, b in zip(tr.events, ref.events, strict=True))
            if kinds_match and tr.events
            else None
        ),
    }


def _long_record(samples: int = 10_001) -> pulses.Record:
    """A measured-like record: 0.2 s at 50 kHz, a sine-squared 20 g base with a 180 Hz
    ripple (a long record: corners only at its ends)."""
    t = np.linspace(0.0, 0.2, samples)
    a = 20 * G * np.sin(np.pi * t / 0.2) ** 2 * (1 + 0.3 * np.sin(2 * np.pi * 180 * t))
    return pulses.Record(t, a, name="synthetic 10k-sample record")


def _record_case(seat, repeats: int) -> dict:
    """The same seat through a 10,001-sample record: closed form per sample interval
    against DOP853 stepping at the sample spacing (one run: it takes seconds)."""
    rec = _long_record()
    fast = [_timed(seat, rec, "auto") for _ in range(repeats)]
    slow_dt, _, ref = _timed(seat, rec, "dop853")
    tr = fast[-1][2]
    return {
        "samples": int(rec.time.size),
        "median_ms": 1e3 * statistics.median(f[0] for f in fast),
        "numerical_ms": 1e3 * slow_dt,
        "peak_rel_diff_vs_numerical": abs(tr.peak - ref.peak) / ref.peak,
        "stroke_rel_diff_vs_numerical": abs(tr.max_stroke - ref.max_stroke) / ref.max_stroke,
        "energy_residual": tr.energy_residual(),
    }


def run(repeats: int = 40, numerical_repeats: int = 10) -> dict:
    seat = _seat()
    cases = {}
    for cat in ("transport", "cargo"):
        for dv in (50, 80, 130, 180):
            cases[f"{cat}-{dv}"] = _case(seat, pulses.table_i(cat, dv), repeats, numerical_repeats)
    medians = [c["median_ms"] for c in cases.values()]
    return {
        "benchmark": "exact simulation, elastic-plastic seat, Table I pulses",
        "seat": "28 g, 11.5 Hz, plateau = strength, break at 1 ft, 200 lb occupant",
        "repeats": repeats,
        "numerical_repeats": numerical_repeats,
        "median_of_medians_ms": statistics.median(medians),
        "worst_median_ms": max(medians),
        "numerical_worst_median_ms": max(c["numerical_median_ms"] for c in cases.values()),
        "target_ms": TARGET_MS,
        "target_met": all(c["meets_target"] for c in cases.values()),
        "cases": cases,
        "long_record": _record_case(seat, repeats=5),
    }


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
