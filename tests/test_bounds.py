"""Limiting-performance LPs (seatopt.bounds) against closed forms and the exact simulator.

Expected values are closed forms derived in ``seatopt.bounds``' docstring (and
docs/bounds-and-records.md): a velocity step ΔV with stroke S needs ΔV²/(2S) (plus 1 g with
weight on), a rectangular pulse a₀ for T with stroke D needs a₀²T²/(2D + a₀T²).

Tolerance 1e-4 relative: the pulse is integrated exactly over every step and its corners are
nodes, so the only discretisation error is the step holding the optimum's switching instant,
second order in h for the default ("zoh") scheme — measured below 2e-5 at h = T/100 and
below 1e-6 at the h = T/1000 used here (plus the solver's ~1e-8).
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest
from conftest import G_STD, INCH
from hypothesis import given, settings
from hypothesis import strategies as st

from seatopt import bounds, pulses, seats
from seatopt.cli import bound as bound_verb
from seatopt.physics.simulate import simulate

REL = 1e-4


def rectangle(a0: float, width: float, start: float = 0.0) -> pulses.Record:
    """An exact rectangular pulse: a two-sample record is a0 on [0, T] and zero outside."""
    return pulses.Record(np.array([0.0, width]), np.array([a0, a0]), start=start)


def rect_bound(a0: float, width: float, stroke: float) -> float:
    return a0**2 * width**2 / (2 * stroke + a0 * width**2)


@pytest.mark.parametrize("dv, stroke", [(10.0, 0.2), (15.0, 12 * INCH), (5.0, 0.05)])
def test_velocity_step(dv, stroke):
    h = (2 * stroke / dv) / 2000
    r = bounds.peak_bound(None, stroke, v0=dv, dt=h)
    assert r.success
    assert r.peak == pytest.approx(dv**2 / (2 * stroke), rel=REL)
    assert np.max(r.distortion) <= stroke * (1 + 1e-7)
    assert abs(r.velocity[-1]) < 1e-9


def test_velocity_step_with_weight():
    """Net deceleration P − g stops ΔV within S: P ≥ g + ΔV²/(2S)."""
    dv, stroke = 8.0, 0.2
    r = bounds.peak_bound(None, stroke, v0=dv, weight=True, dt=(2 * stroke / dv) / 2000)
    assert r.peak == pytest.approx(G_STD + dv**2 / (2 * stroke), rel=REL)


@pytest.mark.parametrize(
    "a0_g, width, stroke", [(20.0, 0.1, 0.15), (30.0, 0.05, 0.1), (10.0, 0.2, 8 * INCH)]
)
def test_rectangular_pulse(a0_g, width, stroke):
    a0 = a0_g * G_STD
    r = bounds.peak_bound(rectangle(a0, width), stroke, dt=width / 1000)
    assert r.peak == pytest.approx(rect_bound(a0, width, stroke), rel=REL)


def test_stroke_bound_inverts_peak_bound():
    """Least stroke for the rectangle's closed-form peak is the stroke D again."""
    a0, width, stroke = 20 * G_STD, 0.1, 0.15
    r = bounds.stroke_bound(rectangle(a0, width), rect_bound(a0, width, stroke), dt=1e-4)
    assert r.stroke == pytest.approx(stroke, rel=REL)


def _envelope(scheme: str, h: float) -> tuple[float, list[float]]:
    """Worst relative error over pulse onsets at several phases of the grid."""
    a0, width, stroke = 20 * G_STD, 0.1, 0.15
    exact = rect_bound(a0, width, stroke)
    errs = []
    for phase in (0.13, 0.37, 0.61, 0.89):
        pulse = rectangle(a0, width, start=phase * h)
        r = bounds.peak_bound(pulse, stroke, dt=h, scheme=scheme, t_end=0.16)
        errs.append((r.peak - exact) / exact)
    return max(abs(e) for e in errs), errs


def test_convergence_order():
    """Observed order of the default scheme ≈ 2; the relaxed scheme ≈ 1 and always below."""
    hs = (4e-3, 2e-3, 1e-3)
    zoh = [_envelope("zoh", h)[0] for h in hs]
    orders = np.log2(np.array(zoh[:-1]) / np.array(zoh[1:]))
    assert np.all(orders > 1.7), orders
    relaxed = [_envelope("relaxed", h) for h in hs]
    orders = np.log2(np.array([e for e, _ in relaxed[:-1]]) / [e for e, _ in relaxed[1:]])
    assert np.all(orders > 0.8), orders
    assert all(e <= 1e-9 for _, errs in relaxed for e in errs)  # a true lower bound


def test_curve_is_parametric_and_decreasing():
    p = pulses.table_i("transport", 80)
    strokes = np.array([4, 8, 12]) * INCH
    c = bounds.bound_curve(p, strokes, dt=1e-3)
    assert c.success and np.all(np.diff(c.peak) < 0)
    singles = [bounds.peak_bound(p, s, dt=1e-3, t_end=c.t_end).peak for s in strokes]
    assert np.allclose(c.peak, singles, rtol=1e-6)  # re-solved = rebuilt
    assert c.peak_g[-1] < p.peak / G_STD  # a rigid seat (u = a) is feasible
    # shared among two processes, each building the same program: the same curve
    c2 = bounds.bound_curve(p, strokes, dt=1e-3, workers=2)
    assert c2.workers == 2 and np.allclose(c2.peak, c.peak, rtol=1e-6)


def test_family_bound():
    base = pulses.table_i("transport", 80)
    lo, hi = base.secondary_window()
    family = [base.with_secondary_start(t) for t in np.linspace(lo, hi, 4)]
    stroke = 8 * INCH
    singles = [bounds.peak_bound(p, stroke, dt=1e-3, t_end=0.45).peak for p in family]
    open_loop = bounds.family_bound(family, stroke, dt=1e-3, t_end=0.45, causal=False)
    assert open_loop.peak == pytest.approx(max(singles), rel=1e-5)
    causal = bounds.family_bound(family, stroke, dt=1e-3, t_end=0.45)
    assert causal.peak >= open_loop.peak * (1 - 1e-6)
    assert len(causal.histories) == 4


def test_check_feasible_180_fps():
    """20 g with 2 in of stroke in the 180 ft/s transport pulse: impossible for any seat."""
    pulse = pulses.table_i("transport", 180)
    verdict = bounds.check_feasible(pulse, 2 * INCH, 20.0, dt=5e-4)
    assert not verdict.feasible
    assert 20.0 < verdict.least_peak_g <= pulse.peak / G_STD  # rigid seat is feasible
    assert verdict.excess_g == pytest.approx(verdict.least_peak_g - 20.0)
    assert verdict.stroke_shortfall > 0
    back = bounds.peak_bound(pulse, verdict.least_stroke, dt=5e-4)
    assert back.peak_g == pytest.approx(20.0, rel=1e-3)
    assert "INFEASIBLE" in str(verdict)


def test_bad_input():
    p = pulses.half_sine("10 g", "0.1 s")
    with pytest.raises(ValueError, match="stroke must be positive"):
        bounds.peak_bound(p, -0.1)
    with pytest.raises(ValueError, match="weight"):
        bounds.stroke_bound(p, "0.5 g", weight=True)
    with pytest.raises(ValueError, match="scheme"):
        bounds.peak_bound(p, 0.1, scheme="euler")
    with pytest.raises(ValueError, match="nothing to stop"):
        bounds.peak_bound(None, 0.1)


def test_cli(capsys):
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers()
    bound_verb.register(sub)
    args = ap.parse_args(
        ["bound", "problems/transport-80.toml", "--stroke", "12 in", "--peak", "20 g"]
        + ["--dt", "1 ms", "--json"]
    )
    code = args.func(args)
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["feasible"]
    assert out["peak_bound"]["peak_g"] < 20.0


def test_cli_on_a_sizing_problem_bounds_every_load_case_at_its_axis_limits(capsys):
    """A sizing problem: each load case against its own axis's limits.  The three-axis
    problem's vertical case is bounded at its 8 in stroke and 20 g tolerance (the ideal
    seat meets both there: a verified design exists, 8.53550 kg pinned in test_shipped),
    and the shipped transport 80 ft/s optimum, 16.2346 g with 1 ft, lies above its bound."""
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers()
    bound_verb.register(sub)
    args = ap.parse_args(["bound", "problems/min-mass-three-axis.toml", "--dt", "1 ms", "--json"])
    code = args.func(args)
    out = json.loads(capsys.readouterr().out)
    vertical = [c for c in out["load_cases"] if "stroke_bound" in c]
    assert code == 0 and vertical and all(c["feasible"] for c in vertical)
    assert vertical[0]["peak_bound"]["stroke_m"] == pytest.approx(8 * 0.0254)
    args = ap.parse_args(["bound", "problems/min-peak-transport-80.toml", "--json"])
    assert args.func(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["peak_bound"]["stroke_m"] == pytest.approx(0.3048)
    assert out["peak_bound"]["peak_g"] < 16.2346


# --------------------------------------------------------------------------- any seat


def _seat(kind: str, level_g: float, f_n: float, mass: float):
    k = seats.stiffness_from_frequency(f_n, mass)
    force = level_g * G_STD * mass
    if kind == "elastic":
        return seats.Elastic(stiffness=k)
    if kind == "plastic":
        return seats.ElasticPlastic(stiffness=k, strength=force, plateau=0.8 * force)
    return seats.Crushable(crush_force=force, stroke=0.3, stiffness=50 * k)


@settings(max_examples=25, derandomize=True, deadline=None)
@given(
    kind=st.sampled_from(["elastic", "plastic", "crushable"]),
    level_g=st.floats(8.0, 30.0),
    f_n=st.floats(5.0, 25.0),
    peak_g=st.floats(8.0, 25.0),
    width=st.floats(0.04, 0.2),
    weight=st.booleans(),
)
def test_bound_never_exceeds_a_seat(kind, level_g, f_n, peak_g, width, weight):
    """Every seat is one admissible force history: the relaxed LP (a true lower bound at
    every h) with the seat's own max stroke cannot exceed the seat's peak."""
    mass = 77.0
    pulse = pulses.HalfSine(peak_g * G_STD, width)
    tr = simulate(_seat(kind, level_g, f_n, mass), pulse, mass=mass, weight=weight)
    x0 = tr.x[0]
    stroke = tr.max_stroke - x0
    i_max = int(np.argmax(tr.x))
    t_end = max(tr.t[i_max], pulse.end) + 0.05
    r = bounds.peak_bound(
        pulse, stroke, mass=mass, weight=weight, dt=1e-3, t_end=t_end, scheme="relaxed"
    )
    assert r.success
    assert r.peak <= tr.peak * (1 + 1e-6) + 1e-6, (r.peak_g, tr.peak_g)
    assert math.isfinite(r.solve_time)
