"""The exact simulator against closed forms, energy balance and physical invariants."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from random_seats import SEAT_ARGS, SHAPED_PULSES, random_seat

from seatopt import pulses
from seatopt.physics.seats import Crushable, Elastic, ElasticPlastic
from seatopt.physics.simulate import simulate

M = 90.718474  # 200 lb, the report's passenger
G = 9.80665


def _k(f_n: float) -> float:
    return (2 * math.pi * f_n) ** 2 * M


def _first_contact_span(tr):
    """Samples before the first separation (one-sided = two-sided seat until then)."""
    sep = [e.t for e in tr.events if e.kind == "separation"]
    end = sep[0] if sep else tr.t[-1]
    return tr.t <= end


@pytest.mark.parametrize("f_n, width", [(4.0, 0.05), (9.0, 0.05), (23.0, 0.03), (7.0, 0.2)])
def test_half_sine_matches_duhamel(f_n, width):
    """Undamped linear seat, half-sine A·sin(Ωt) on [0, T], Ω = π/T, from rest.

    Duhamel: x = A/(ω² − Ω²)·(sin Ωt − (Ω/ω) sin ωt) during the pulse, then free vibration
    from (x(T), ẋ(T)).  Agreement to 1e-6 of max|x| over the whole trajectory up to the first
    separation (after it a one-sided seat is no longer linear); the integrator runs at
    rtol 1e-10, so 1e-6 leaves four orders of margin.
    """
    a0 = 15 * G
    w, big = 2 * math.pi * f_n, math.pi / width
    tr = simulate(Elastic(stiffness=_k(f_n)), pulses.half_sine(a0, width), mass=M)

    def exact(t):
        t = np.asarray(t)
        forced = a0 / (w**2 - big**2) * (np.sin(big * t) - big / w * np.sin(w * t))
        x_t = a0 / (w**2 - big**2) * (np.sin(big * width) - big / w * np.sin(w * width))
        v_t = a0 / (w**2 - big**2) * (big * np.cos(big * width) - big * np.cos(w * width))
        s = t - width
        free = x_t * np.cos(w * s) + v_t / w * np.sin(w * s)
        return np.where(t <= width, forced, free)

    keep = _first_contact_span(tr)
    ref = exact(tr.t[keep])
    err = np.max(np.abs(tr.x[keep] - ref)) / np.max(np.abs(ref))
    assert err < 1e-6
    # the occupant deceleration of a linear seat is ω²x
    assert np.allclose(tr.occupant[keep], w**2 * tr.x[keep], rtol=0, atol=1e-9 * tr.peak)


@pytest.mark.parametrize("f_n, rise", [(5.0, 0.06), (12.0, 0.045), (20.0, 0.08)])
def test_cycloidal_step_matches_duhamel(f_n, rise):
    """Cycloidal rise a = A(u − sin 2πu/2π), u = t/τ, then a long dwell at A.

    Particular solutions: A·t/(τω²) for the ramp and −(A/2π)·sin(Ωt)/(ω² − Ω²) for the sine
    (Ω = 2π/τ); ẋ(0) = 0 fixes C₂ = −(A/τ)(1/ω² − 1/(ω² − Ω²))/ω.  After τ the forcing is
    the constant A: x = A/ω² + (x_τ − A/ω²) cos ω(t−τ) + (ẋ_τ/ω) sin ω(t−τ).
    """
    a0 = 18 * G
    w, big = 2 * math.pi * f_n, 2 * math.pi / rise
    pulse = pulses.trapezoid(a0, rise, dwell=2.0, shape="cycloidal")
    tr = simulate(Elastic(stiffness=_k(f_n)), pulse, mass=M, t_end=rise + 0.5)
    c2 = -(a0 / rise) * (1 / w**2 - 1 / (w**2 - big**2)) / w

    def rise_part(t):
        x = a0 * t / (rise * w**2) - a0 / (2 * math.pi) * np.sin(big * t) / (w**2 - big**2)
        v = a0 / (rise * w**2) - (a0 / rise) * np.cos(big * t) / (w**2 - big**2)
        return x + c2 * np.sin(w * t), v + c2 * w * np.cos(w * t)

    def exact(t):
        x_r, _ = rise_part(t)
        x_t, v_t = rise_part(rise)
        s = t - rise
        dwell = a0 / w**2 + (x_t - a0 / w**2) * np.cos(w * s) + v_t / w * np.sin(w * s)
        return np.where(t <= rise, x_r, dwell)

    keep = _first_contact_span(tr)
    ref = exact(tr.t[keep])
    assert np.max(np.abs(tr.x[keep] - ref)) / np.max(np.abs(ref)) < 1e-6


def test_slack_with_constant_deceleration():
    """Slack s under a constant deceleration a₀: contact at v_c = √(2a₀s), then a spring

    under a₀ with that velocity peaks at F/m = a₀(1 + √(1 + 2sω²/a₀)) (energy balance of
    the free-fall through the slack plus the spring).  The pulse reaches a₀ in 1e-7 s, a
    change of order (ω·1e-7)² to the peak, so 1e-6 is a fair tolerance.
    """
    a0, s, f_n = 10 * G, 0.0762, 17.0
    w = 2 * math.pi * f_n
    pulse = pulses.trapezoid(a0, 1e-7, dwell=2.0)
    tr = simulate(Elastic(stiffness=_k(f_n), slack=s), pulse, mass=M, t_end=0.4)
    expected = a0 * (1 + math.sqrt(1 + 2 * s * w**2 / a0))
    assert tr.peak == pytest.approx(expected, rel=1e-6)
    assert tr.events[0].kind == "contact"
    assert tr.events[0].x == pytest.approx(s, abs=1e-12)


def test_velocity_step_into_crushable_absorber():
    """A velocity step ΔV into a crushable absorber: the stroke solves ½mΔV² = ∫F dx,

    S = x_c + (½mΔV² − ½F_c x_c)/F_c with x_c = F_c/k, and the force never exceeds F_c.
    """
    f_c, dv = 20 * G * M, 9.0
    seat = Crushable(crush_force=f_c, stroke=0.3, stiffness=2e7)
    quiet = pulses.Record(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    tr = simulate(seat, quiet, mass=M, v0=dv, t_end=0.5)
    x_c = f_c / seat.stiffness
    expected = x_c + (0.5 * M * dv**2 - 0.5 * f_c * x_c) / f_c
    assert tr.max_stroke == pytest.approx(expected, rel=1e-9)
    assert tr.peak == pytest.approx(f_c / M, rel=1e-9)
    assert tr.post_elastic_energy == pytest.approx(f_c * (expected - x_c), rel=1e-9)
    assert not tr.bottomed and not tr.broke


def test_break_ends_the_run_at_the_break_stroke():
    """Energy beyond capacity: a 1 ft-stroke seat hit by ΔV well over √(2·capacity/m) breaks."""
    seat = ElasticPlastic(stiffness=_k(10), strength=9 * G * M, break_stroke=0.3048)
    quiet = pulses.Record(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    capacity = seat.energy_capacity + 0.5 * seat.strength * seat.elastic_limit
    dv = 1.5 * math.sqrt(2 * capacity / M)
    tr = simulate(seat, quiet, mass=M, v0=dv, t_end=1.0)
    assert tr.broke
    assert tr.events[-1].kind == "break"
    assert tr.max_stroke == pytest.approx(0.3048, rel=1e-9)


def test_weight_at_rest_stays_at_static_equilibrium():
    """With weight and no pulse the occupant sits still at x₀ = mg/k reading exactly 1 g."""
    k = _k(8)
    quiet = pulses.Record(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    tr = simulate(Elastic(stiffness=k), quiet, mass=M, weight=True, t_end=0.5)
    assert np.allclose(tr.x, M * G / k, rtol=1e-9)
    assert np.allclose(tr.occupant, G, rtol=1e-9)


def test_second_deceleration_meets_the_permanent_set():
    """Two decelerations in sequence: the seat yields in the first, unloads with a permanent
    set, and reloads along its elastic line in the second; the distortion memory never
    decreases and the plastic work only grows."""
    seat = ElasticPlastic(
        stiffness=_k(11.5), strength=26 * G * M, plateau=22 * G * M, break_stroke=0.6
    )
    first = pulses.table_i("transport", 80)
    second = pulses.table_i("transport", 80, deceleration="second")
    tr = simulate(seat, pulses.sequence(first, second, gap=0.3), mass=M)
    kinds = [e.kind for e in tr.events]
    assert "yield" in kinds and "unloading" in kinds and "reloading" in kinds
    assert np.all(np.diff(tr.x_max) >= 0)
    assert np.all(np.diff(tr.plastic) >= -1e-9 * tr.plastic.max())
    assert tr.energy_residual() < 1e-6
    assert tr.peak <= seat.strength / M * (1 + 1e-9)


# ------------------------------------------------------------------------ energy balance

_pulse = st.one_of(
    *SHAPED_PULSES,
    st.builds(
        lambda f, s: pulses.table_i("transport", f, secondary_start=s),
        st.sampled_from([50, 80, 130, 180]),
        st.floats(0.0, 0.15),
    ),
)


@settings(
    max_examples=80, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(pulse=_pulse, **SEAT_ARGS)
def test_energy_balance(
    pulse, kind, f_n, strength_g, plateau_frac, hardening_frac, slack, zeta, stroke, weight
):
    """Floor work + initial stored energy = kinetic + stored + dissipated, to 1e-6.

    W is integrated as a quadrature of m(a + g_w)ẋ, independent of the force law; U and the
    plastic dissipation are closed forms of the state (seats.py); so the balance checks the
    integration, every mode switch and the bookkeeping together.
    """
    if weight and slack > 0:
        slack = 0.0  # the weight takes up a cushion's slack before the crash
    seat = random_seat(kind, f_n, strength_g, plateau_frac, hardening_frac, slack, zeta, stroke)
    tr = simulate(seat, pulse, mass=M, weight=weight)
    assert tr.energy_residual() < 1e-6
    # One-sided contact: no pull beyond round-off.  A separation is located to about 1e-12 m
    # of distortion; on the stiffest branch drawn here (a crushable onset at 50·k, 3.5e7
    # N/m) that is up to 3.5e-5 N, 5e-9 of a peak force of 7 kN: allow 1e-8 of the peak.
    assert np.all(tr.force >= -1e-8 * max(tr.force.max(), 1.0))
