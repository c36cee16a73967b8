"""The Dynamic Response Index against closed forms."""

import math

import numpy as np
import pytest

from seatopt.physics.dri import OMEGA, ZETA, dri, spine_response

G = 9.80665


def test_step_overshoot_closed_form():
    """A step of A held long: the damped oscillator's first overshoot is the classical
    1 + exp(−ζπ/√(1 − ζ²)), so DRI = (A/g)·(1 + e^(−ζπ/√(1−ζ²))) = 1.4857·A/g for
    ζ = 0.224.  The step rises over 0.1 ms (≪ the model's 119 ms period): 1e-4 relative."""
    a = 10 * G
    t = np.array([0.0, 1e-4, 0.5])
    expected = 10 * (1 + math.exp(-ZETA * math.pi / math.sqrt(1 - ZETA**2)))
    assert dri(t, np.array([0.0, a, a])) == pytest.approx(expected, rel=1e-4)


def test_slow_ramp_is_quasi_static():
    """An acceleration rising slowly (over 2 s, 17 periods) to A: the spine follows it
    quasi-statically, δ ≈ a/ω² − 2ζȧ/ω³, so DRI ≈ A/g − 2ζȦ/(ωg) at the end, a lag of
    2·0.224·(5 g/s)/52.9 = 0.042 g: DRI within 0.5 % of A/g."""
    t = np.array([0.0, 2.0])
    assert dri(t, np.array([0.0, 10 * G])) == pytest.approx(10.0, rel=5e-3)


def test_response_matches_an_independent_integrator():
    """δ(t) for a half-sine against scipy's solve_ivp (RK45, rtol 1e-10) on the same ODE.

    The filter is exact for the piecewise-linear input through the samples; the samples
    (every 50 µs) join the sine with error (πh/T)²/8 ≈ 1.2e-6 of its peak, and the IIR
    form's rounding (poles within ωh ≈ 5e-4 of the unit circle: ε/(ωh)² ≈ 1e-9) is far
    smaller: agreement to 1e-5 of the peak response."""
    from scipy.integrate import solve_ivp

    width, amp = 0.05, 15 * G

    def a_of(t):
        return amp * np.sin(np.pi * t / width) * (t < width)

    t = np.linspace(0.0, 0.2, 4001)
    t_u, delta, _ = spine_response(t, a_of(t), dt=1e-5)
    ref = solve_ivp(
        lambda s, y: [y[1], a_of(s) - 2 * ZETA * OMEGA * y[1] - OMEGA**2 * y[0]],
        (0.0, 0.2),
        [0.0, 0.0],
        t_eval=t_u[::100],
        rtol=1e-10,
        atol=1e-12,
        max_step=1e-4,
    )
    assert np.max(np.abs(delta[::100] - ref.y[0])) < 1e-5 * np.max(np.abs(ref.y[0]))


def test_bad_input():
    with pytest.raises(ValueError, match="time increasing"):
        dri(np.array([0.0, 0.0]), np.array([1.0, 1.0]))


@pytest.mark.slow
def test_vertical_absorber_with_a_dri_limit_against_a_scan():
    """The shipped least-mass vertical absorber with a DRI limit.  Independent reference:
    the crush forces at the full 8 in (the longest stroke is the lightest for a given
    force here, and the DRI rises with the force): a scan brackets the least force that
    does not bottom (a stronger absorber strokes less) and bisection narrows it to 1e-9
    of the force; the DRI there, d*, is the least any design in the box can have.  A limit of
    d* + 5 must leave the optimum where it was without one (the DRI is not active, and the
    result reports it, computed exactly); a limit of d* − 0.5 must be ``infeasible`` with
    the DRI named as violated, given the time IPOPT needs for its verdict."""
    from dataclasses import replace

    from seatopt import seats
    from seatopt.physics.dri import dri as dri_of
    from seatopt.physics.simulate import simulate
    from seatopt.problem import build_sizing, load_sizing
    from seatopt.sizing import solve

    m = 90.718474
    sizing = build_sizing(load_sizing("problems/min-mass-vertical-crushable.toml"))
    pulse = sizing.load_cases[0].pulse

    def run(f):
        seat = seats.Crushable(crush_force=f, stroke=8 * 0.0254, stiffness=1e7)
        return simulate(seat, pulse, mass=m, weight=True, dt_out=2e-4)

    forces = np.linspace(15.0, 20.0, 51) * G * m
    holds = [not run(f).bottomed for f in forces]
    assert holds[-1] and not holds[0]
    hi = forces[holds.index(True)]
    lo = forces[holds.index(True) - 1]
    while hi - lo > 1e-9 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if not run(mid).bottomed else (mid, hi)
    edge = run(hi)
    d_star = dri_of(edge.t, edge.occupant)
    free = solve(replace(sizing, axes=(replace(sizing.axes[0], dri_limit=d_star + 5),)))
    plain = solve(sizing)
    assert free.status == "optimal"
    assert free.objective["value"] == pytest.approx(plain.objective["value"], rel=1e-3)
    assert free.load_cases[0]["dri"] >= d_star * (1 - 1e-3)
    # IPOPT's verdict of local infeasibility takes it some 400 iterations here: one local
    # solve, with the time to reach it
    tight = solve(
        replace(sizing, axes=(replace(sizing.axes[0], dri_limit=d_star - 0.5),)),
        starts=1,
        budget=1.8e6,
    )
    assert tight.status == "infeasible"
    assert any(v["constraint"] == "DRI" for v in tight.diagnosis["violated"])
