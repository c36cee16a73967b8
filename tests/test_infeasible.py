"""Infeasible sizing problems: a result with a diagnosis and a certificate, not a traceback."""

import numpy as np

from seatopt import pulses
from seatopt.sizing import Axis, LoadCase, Sizing, Var, solve

M = 90.718474
G = 9.80665


def _greedy_least_stroke(pulse, peak: float, dt: float = 2e-5) -> float:
    """The least stroke with which any seat holds the occupant's deceleration to ``peak``
    (weight off), by the greedy argument: the occupant's velocity loss V_o may grow at most
    at rate ``peak`` and may not overtake the floor's V_f (the seat only pushes), so the
    pointwise-largest V_o — follow the floor while it decelerates less than ``peak``, else
    lag at ``peak`` until caught up — minimises x(t) = ∫(V_f − V_o) at every t at once."""
    t = np.arange(0.0, 2.0 * pulse.end + 1.0, dt)
    v_f = np.cumsum(pulse(t)) * dt
    v_o = x = x_max = 0.0
    for vf in v_f:
        v_o = min(v_o + peak * dt, vf) if x <= 0.0 else v_o + peak * dt
        x = max(x + (vf - v_o) * dt, 0.0)
        x_max = max(x_max, x)
        if v_o >= v_f[-1] and x <= 0.0:
            break
    return x_max


def _vertical_problem(pulse, stroke: float) -> Sizing:
    axis = Axis(
        "vertical",
        "crushable",
        {"crush_force": Var(5 * G * M, 40 * G * M)},
        stroke_limit=stroke,
        peak_limit=20 * G,
    )
    return Sizing(
        axes=(axis,),
        load_cases=(LoadCase("vertical", "vertical", pulse, weight=True),),
        mass=M,
        objective="peak_g",
    )


def test_impossible_tolerance_is_infeasible_with_a_certificate():
    """Table I's 180 ft/s transport pulse, vertical, with 2 in of stroke and a 20 g
    tolerance: no seat at all can do it.  Independent evidence: the greedy least stroke
    for 20 g (:func:`_greedy_least_stroke`, weight off — the weight only adds to the
    demand) is about 27 in.  The solver must (a) return ``infeasible``, not a traceback or
    ``unverified``, (b) name the violated limit with the best design's exact figures, and
    (c) carry the physical-limit certificate: least possible peak above 20 g, least
    stroke for 20 g at least the greedy figure (the LP's is with the weight on; 1 % for
    the LP's 0.1 ms grid)."""
    pulse = pulses.table_i("transport", 180, direction="vertical")
    greedy = _greedy_least_stroke(pulse, 20 * G)
    assert greedy > 10 * 2 * 0.0254
    result = solve(_vertical_problem(pulse, 2 * 0.0254))
    assert result.status == "infeasible" and not result.verified
    d = result.diagnosis
    assert d["no_seat_can"]
    violated = {v["constraint"] for v in d["violated"]}
    assert violated & {"peak limit", "stroke", "no bottoming"}
    (limit,) = d["physical_limit"]
    assert limit["least_peak_g"] > 20.0
    assert limit["least_stroke_m"] >= greedy * (1 - 1e-2)
    assert "no seat" in limit["text"]


def test_greedy_least_stroke_matches_rectangular_pulse_closed_form():
    """The greedy bound itself, against a closed form: a rectangular pulse of A_f for T
    and a tolerance A < A_f.  The occupant lags at A from t = 0; x(t) grows as
    ½(A_f − A)t² to t = T, then shrinks at relative deceleration A until the velocities
    meet at t₁ = A_f·T/A: x_max = ½(A_f − A)T² + (A_f − A)T·(t₁ − T) − ½A(t₁ − T)²
    = ½·A_f·T²·(A_f − A)/A.  With A_f = 30 g, T = 0.1 s, A = 20 g: 0.7355 m."""
    a_f, width, a = 30 * G, 0.1, 20 * G
    rect = pulses.Trapezoid(a_f, rise=1e-7, dwell=width - 1e-7, decay=1e-7)
    expected = 0.5 * a_f * width**2 * (a_f - a) / a
    # Euler on a 1e-5 s grid: first-order error of order dt/t₁ ≈ 1e-4.
    assert abs(_greedy_least_stroke(rect, a, dt=1e-5) / expected - 1) < 1e-3
