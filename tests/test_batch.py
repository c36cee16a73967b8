"""The batch simulator against the reference simulator, closed forms and a brute force.

The reference (:func:`seatopt.simulate`) is an independent implementation of the same
physics: a numpy/scipy event loop over matrix-exponential steps, where the batch simulator
is a numba kernel over per-mode Taylor rows with its own step sizes, bounds and state
layout; they share only the force-law terms, the pulses' closed forms and the polynomial
root search.  Where a figure has a closed form, it is checked against that instead.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from random_seats import SEAT_ARGS, SHAPED_PULSES, random_seat

from seatopt import batch, pulses, simulate
from seatopt.physics.dri import OMEGA, ZETA, dri
from seatopt.physics.seats import Crushable, Duplex, Elastic, ElasticPlastic

M = 90.718474  # 200 lb, the report's passenger
G = 9.80665
QUIET = pulses.Record(np.array([0.0, 1.0]), np.array([0.0, 0.0]))


def _k(f_n: float) -> float:
    return (2 * math.pi * f_n) ** 2 * M


def _table_i(category, delta_v, shape, where):
    p = pulses.table_i(category, delta_v, shape=shape)
    lo, hi = p.secondary_window()
    return p.with_secondary_start(lo + where * (hi - lo))


def _record(n, duration, peak_g, ripple, even):
    """A crash-like record; an uneven one has at most 256 samples (the reference takes
    every sample of those as a corner; longer uneven ones it integrates numerically)."""
    t = np.linspace(0.0, duration, n if even else min(n, 256))
    if not even:  # jittered sample times, still increasing
        t[1:-1] += 0.3 * (duration / (t.size - 1)) * np.sin(np.arange(1, t.size - 1) * 2.1)
    a = peak_g * G * np.sin(np.pi * t / duration) ** 2 * (1 + 0.3 * np.sin(ripple * t))
    return pulses.Record(t, a)


ANY_PULSE = st.one_of(
    *SHAPED_PULSES,
    st.builds(
        _table_i,
        st.sampled_from(["transport", "cargo"]),
        st.sampled_from([50, 80, 130, 180]),
        st.sampled_from(pulses.RISE_SHAPES),
        st.floats(0.0, 1.0),
    ),
    st.builds(
        lambda cat, dv, gap: pulses.sequence(
            pulses.table_i(cat, dv), pulses.table_i(cat, dv, deceleration="second"), gap=gap
        ),
        st.sampled_from(["transport", "cargo"]),
        st.sampled_from([50, 80, 130, 180]),
        st.floats(0.02, 0.5),
    ),
    st.builds(
        _record,
        st.integers(3, 300),
        st.floats(0.03, 0.3),
        st.floats(5.0, 30.0),
        st.floats(10.0, 1000.0),
        st.booleans(),
    ),
)
"""Every pulse kind the batch simulator takes: shaped, composites with the secondary
anywhere on its window, sequences with a second deceleration, even and uneven records."""


def _close(a: float, b: float, scale: float) -> bool:
    """Equal to 1e-9 relative, or within 1e-12 of the case's own scale (a figure near 0)."""
    return abs(a - b) <= 1e-9 * abs(b) + 1e-12 * scale


@settings(
    max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(pulse=ANY_PULSE, v0=st.sampled_from([0.0, 0.0, 3.0]), **SEAT_ARGS)
def test_agrees_with_the_reference(
    pulse, v0, kind, f_n, strength_g, plateau_frac, hardening_frac, slack, zeta, stroke, weight
):
    """Peak, stroke, post-elastic energy, break and bottoming equal the reference's to 1e-9.

    Both are exact to round-off (closed-form propagation, events as polynomial roots), so
    any difference beyond that is a different event sequence: a missed kink, a wrong
    branch after a tie, a different end of run.
    """
    if weight and slack > 0:
        slack = 0.0  # the weight takes up a cushion's slack before the crash
    seat = random_seat(kind, f_n, strength_g, plateau_frac, hardening_frac, slack, zeta, stroke)
    tr = simulate(seat, pulse, mass=M, weight=weight, v0=v0)
    res = batch.simulate(seat, pulse, mass=M, weight=weight, v0=v0)
    assert bool(res.ok)
    assert _close(float(res.peak), tr.peak, pulse.peak + G)
    assert _close(float(res.max_stroke), tr.max_stroke, 1.0)
    energy_scale = 0.5 * M * (pulse.delta_v + v0) ** 2 + 1.0
    assert _close(float(res.post_elastic_energy), tr.post_elastic_energy, energy_scale)
    assert bool(res.broke) == tr.broke
    assert bool(res.bottomed) == tr.bottomed
    # the times of the figures: where the trajectory reaches them
    assert abs(float(res.peak_time) - tr.peak_time) <= 1e-9 + 1e-6 * tr.peak_time or _close(
        float(tr.occupant[np.argmin(np.abs(tr.t - float(res.peak_time)))]), tr.peak, tr.peak
    )


@pytest.mark.slow
@settings(
    max_examples=2000,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(pulse=ANY_PULSE, v0=st.sampled_from([0.0, 0.0, 3.0]), **SEAT_ARGS)
def test_agrees_with_the_reference_at_length(
    pulse, v0, kind, f_n, strength_g, plateau_frac, hardening_frac, slack, zeta, stroke, weight
):
    """The same agreement on 2000 more draws."""
    test_agrees_with_the_reference.hypothesis.inner_test(
        pulse,
        v0,
        kind,
        f_n,
        strength_g,
        plateau_frac,
        hardening_frac,
        slack,
        zeta,
        stroke,
        weight,
    )


# --------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("f_n, width", [(2.0, 0.05), (4.0, 0.06), (6.0, 0.02)])
def test_short_half_sine_peak_is_the_residual_vibration(f_n, width):
    """Undamped elastic seat, half-sine A·sin(Ωt) on [0, T] with ωT < π: the seat is still
    compressing when the pulse ends, so the largest distortion is the free vibration's
    amplitude √(x_T² + (ẋ_T/ω)²) (Duhamel: x = A/(ω² − Ω²)(sin Ωt − (Ω/ω) sin ωt)), and
    the peak is ω² times it."""
    a0 = 15 * G
    w, big = 2 * math.pi * f_n, math.pi / width
    assert w * width < math.pi
    x_t = a0 / (w**2 - big**2) * (math.sin(big * width) - big / w * math.sin(w * width))
    v_t = a0 / (w**2 - big**2) * (big * math.cos(big * width) - big * math.cos(w * width))
    amplitude = math.hypot(x_t, v_t / w)
    res = batch.simulate(Elastic(stiffness=_k(f_n)), pulses.half_sine(a0, width), mass=M)
    assert float(res.max_stroke) == pytest.approx(amplitude, rel=1e-12)
    assert float(res.peak) == pytest.approx(w**2 * amplitude, rel=1e-12)


def test_slack_under_a_constant_deceleration():
    """Slack s under a constant a₀: contact at √(2a₀s), peak a₀(1 + √(1 + 2sω²/a₀)) (the
    free fall through the slack plus the spring; a 1e-7 s rise changes it by (ω·1e-7)²)."""
    a0, s, f_n = 10 * G, 0.0762, 17.0
    w = 2 * math.pi * f_n
    res = batch.simulate(
        Elastic(stiffness=_k(f_n), slack=s), pulses.trapezoid(a0, 1e-7, 2.0), mass=M
    )
    assert float(res.peak) == pytest.approx(a0 * (1 + math.sqrt(1 + 2 * s * w**2 / a0)), rel=1e-9)


def test_velocity_step_into_a_crushable_absorber():
    """½mΔV² = ∫F dx: S = x_c + (½mΔV² − ½F_c x_c)/F_c, x_c = F_c/k; F never above F_c; the
    post-elastic energy is F_c(S − x_c); the stroke S is short of the bottoming stroke.
    (A kink is located a hair past its switching surface, 1e-12 of the state's terms, as in
    the reference: the peak at the crush kink may exceed F_c by k·1e-12·x_c.)"""
    f_c, dv = 20 * G * M, 9.0
    seat = Crushable(crush_force=f_c, stroke=0.3, stiffness=2e7)
    res = batch.simulate(seat, QUIET, mass=M, v0=dv)
    x_c = f_c / seat.stiffness
    expected = x_c + (0.5 * M * dv**2 - 0.5 * f_c * x_c) / f_c
    assert float(res.max_stroke) == pytest.approx(expected, rel=1e-12)
    assert float(res.peak) == pytest.approx(f_c / M, rel=1e-11)
    assert float(res.post_elastic_energy) == pytest.approx(f_c * (expected - x_c), rel=1e-9)
    assert not res.bottomed and not res.broke


def test_velocity_step_beyond_the_crush_stroke_bottoms():
    """Kinetic energy above the absorber's capacity ½F_c x_c + F_c(S − x_c): it bottoms."""
    f_c = 20 * G * M
    seat = Crushable(crush_force=f_c, stroke=0.1, stiffness=2e7)
    capacity = 0.5 * f_c * f_c / seat.stiffness + f_c * (0.1 - f_c / seat.stiffness)
    res = batch.simulate(seat, QUIET, mass=M, v0=math.sqrt(2 * capacity / M) * 1.1)
    assert bool(res.bottomed) and float(res.peak) > f_c / M


@pytest.mark.parametrize("margin, breaks", [(0.99, False), (1.01, True)])
def test_break_exactly_at_the_energy_capacity(margin, breaks):
    """A velocity step: the seat breaks iff ½mΔV² exceeds ∫₀^x_b F dx = ½F_d x_d + F_d(x_b − x_d)
    (flat plateau); below it the stroke is x_d + (½mΔV² − ½F_d x_d)/F_d."""
    seat = ElasticPlastic(stiffness=_k(10), strength=9 * G * M, break_stroke=0.3048)
    f_d, x_d = seat.strength, seat.elastic_limit
    capacity = 0.5 * f_d * x_d + f_d * (0.3048 - x_d)
    dv = math.sqrt(2 * margin * capacity / M)
    res = batch.simulate(seat, QUIET, mass=M, v0=dv)
    assert bool(res.broke) == breaks
    expected = 0.3048 if breaks else x_d + (0.5 * M * dv**2 - 0.5 * f_d * x_d) / f_d
    assert float(res.max_stroke) == pytest.approx(expected, rel=1e-12)


def test_velocity_step_into_a_duplex_seat():
    """Elastic duplex seat (k₁ to the preload P, then k₂): the largest distortion solves
    ½mΔV² = ½P x_k + P(x − x_k) + ½k₂(x − x_k)², x_k = P/k₁, and the peak is F(x)/m."""
    k1, k2, p = _k(20), _k(5), 12 * G * M
    seat = Duplex(stiffness=k1, preload=p, soft_stiffness=k2)
    dv = 7.0
    x_k = p / k1
    energy = 0.5 * M * dv**2 - 0.5 * p * x_k
    d = (-p + math.sqrt(p * p + 2 * k2 * energy)) / k2  # ½k₂d² + P d = energy
    res = batch.simulate(seat, QUIET, mass=M, v0=dv)
    assert float(res.max_stroke) == pytest.approx(x_k + d, rel=1e-12)
    assert float(res.peak) == pytest.approx((p + k2 * d) / M, rel=1e-12)


def test_damped_velocity_step_stroke():
    """A damped elastic seat after a velocity step: x = (ΔV/ω_d)e^(−ζωt) sin ω_d t, largest
    at tan ω_d t* = ω_d/(ζω) (ẋ = 0); the contact force kx + cẋ peaks earlier, found here
    from the same closed form on a fine grid, refined by golden section."""
    f_n, zeta, dv = 9.0, 0.2, 6.0
    w = 2 * math.pi * f_n
    wd = w * math.sqrt(1 - zeta**2)
    t_star = math.atan2(wd, zeta * w) / wd
    x_star = dv / wd * math.exp(-zeta * w * t_star) * math.sin(wd * t_star)
    res = batch.simulate(Elastic(stiffness=_k(f_n), damping_ratio=zeta), QUIET, mass=M, v0=dv)
    assert float(res.max_stroke) == pytest.approx(x_star, rel=1e-12)

    def accel(t):  # (kx + cẋ)/m = ω²x + 2ζωẋ
        e = np.exp(-zeta * w * t)
        x = dv / wd * e * np.sin(wd * t)
        v = dv * e * (np.cos(wd * t) - zeta * w / wd * np.sin(wd * t))
        return w * w * x + 2 * zeta * w * v

    t = np.linspace(0.0, t_star, 20001)
    i = int(np.argmax(accel(t)))
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]
    phi = (math.sqrt(5) - 1) / 2
    for _ in range(100):
        a, b = hi - phi * (hi - lo), lo + phi * (hi - lo)
        lo, hi = (lo, b) if accel(a) > accel(b) else (a, hi)
    assert float(res.peak) == pytest.approx(float(accel(0.5 * (lo + hi))), rel=1e-12)


def test_dri_of_the_weight_alone():
    """An occupant at rest on a seat under 1 g (a pulse of 1e-9 g) drives the spine model
    from rest with a step of g: δ_max = (g/ω²)(1 + exp(−πζ/√(1 − ζ²))), so DRI = 1 +
    exp(−πζ/√(1 − ζ²)) (its first maximum, at π/ω_d, inside the run)."""
    pulse = pulses.half_sine(1e-9 * G, 0.2)
    res = batch.simulate(Elastic(stiffness=_k(12)), pulse, mass=M, weight=True, dri=True)
    expected = 1 + math.exp(-math.pi * ZETA / math.sqrt(1 - ZETA**2))
    assert float(res.dri) == pytest.approx(expected, rel=1e-8)
    assert float(res.peak_g) == pytest.approx(1.0, rel=1e-8)
    assert OMEGA > 0


@pytest.mark.parametrize("weight", [False, True])
@pytest.mark.parametrize(
    "seat, pulse",
    [
        (Crushable(crush_force=14 * G * 77.0, stroke=0.3), pulses.cfr_562(27, 1)),
        (
            Elastic(stiffness=(2 * math.pi * 12) ** 2 * 77.0, damping_ratio=0.1),
            pulses.cfr_562(25, 1),
        ),
        (
            ElasticPlastic(stiffness=(2 * math.pi * 15) ** 2 * 77.0, strength=16 * G * 77.0),
            pulses.half_sine(20 * G, 0.05),
        ),
    ],
)
def test_dri_matches_the_spine_filter_on_a_fine_trajectory(seat, pulse, weight):
    """The exact DRI against :func:`seatopt.physics.dri.dri` (a ramp-invariant filter, exact for
    piecewise-linear input) of the reference trajectory sampled every 10 µs: their
    difference is the filter's interpolation of F/m between samples, O((ω·10 µs)²), and
    its ramp from rest at the start where the weight is on (a step here)."""
    tr = simulate(seat, pulse, mass=77.0, weight=weight, dt_out=1e-5)
    ref = dri(tr.t, tr.occupant, G, dt=5e-6)
    res = batch.simulate(seat, pulse, mass=77.0, weight=weight, dri=True)
    assert float(res.dri) == pytest.approx(ref, rel=1e-5)


# --------------------------------------------------------------------------- the API


def test_broadcasting_seats_against_pulses():
    """seats[:, None] against pulses gives the grid of every pair, each equal to its own run."""
    seats_ = [Elastic(stiffness=_k(f)) for f in (6.0, 11.5, 18.0)]
    pulses_ = [pulses.table_i("transport", v) for v in (50, 80)]
    res = batch.simulate(np.array(seats_, dtype=object)[:, None], pulses_, mass=M)
    assert res.peak.shape == (3, 2)
    for i, s in enumerate(seats_):
        for j, p in enumerate(pulses_):
            assert res.peak[i, j] == float(batch.simulate(s, p, mass=M).peak)


def test_masses_broadcast_and_strings_parse():
    res = batch.simulate(
        Elastic(stiffness=_k(10)), pulses.half_sine(10 * G, 0.05), mass=["170 lb", 90.0]
    )
    one = batch.simulate(
        Elastic(stiffness=_k(10)), pulses.half_sine(10 * G, 0.05), mass=170 * 0.45359237
    )
    assert res.peak.shape == (2,) and res.peak[0] == float(one.peak)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(seats="a seat", pulses=QUIET), "force law"),
        (dict(seats=Elastic(stiffness=1e5), pulses="a pulse"), "seatopt.pulses"),
        (dict(seats=Elastic(stiffness=1e5), pulses=QUIET, mass=-1.0), "mass must be positive"),
        (dict(seats=Elastic(stiffness=1e5), pulses=QUIET, v0=math.nan), "v0 must be finite"),
    ],
)
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises((TypeError, ValueError), match=match):
        batch.simulate(**kwargs)


def test_sweep_equals_runs_of_the_moved_pulse():
    """Moving the secondary inside the kernel equals building the moved pulse (to the
    round-off of the moved phase, −Ω·start computed two ways)."""
    seat = ElasticPlastic(stiffness=_k(11.5), strength=28 * G * M, break_stroke=0.3048)
    pulse = pulses.table_i("transport", 80, shape="cycloidal")
    starts = np.array([0.0, 0.031, 0.1, 0.17])
    res = batch.sweep(seat, pulse, starts, mass=M)
    for i, s in enumerate(starts):
        one = batch.simulate(seat, pulse.with_secondary_start(s), mass=M)
        assert res.max_stroke[i] == pytest.approx(float(one.max_stroke), rel=1e-12)
        assert res.peak[i] == pytest.approx(float(one.peak), rel=1e-12)


# --------------------------------------------------------------------------- worst timing

_WORST_CASES = [
    (
        "transport",
        180,
        ElasticPlastic(stiffness=_k(20), strength=24.4 * G * 77.1, break_stroke=1.0),
    ),
    (
        "transport",
        80,
        ElasticPlastic(stiffness=_k(11.5), strength=28 * G * M, break_stroke=0.3048),
    ),
    ("cargo", 130, ElasticPlastic(stiffness=_k(7), strength=12 * G * M, plateau=10 * G * M)),
    ("transport", 50, Elastic(stiffness=_k(14), damping_ratio=0.05)),
]


@pytest.mark.parametrize("category, delta_v, seat", _WORST_CASES)
def test_worst_case_beats_a_20000_start_sweep(category, delta_v, seat):
    """The worst start found by the sweep-and-refine search is no lower than the largest of
    20,000 evenly spaced starts (a brute force 100 to 200 times denser than the search's
    sweep), and its figure is what the reference simulator gives at that start."""
    pulse = pulses.table_i(category, delta_v, shape="cycloidal")
    lo, hi = pulse.secondary_window()
    brute = batch.sweep(seat, pulse, np.linspace(lo, hi, 20_000), mass=M)
    found = batch.worst_case(seat, pulse, mass=M)
    for name, field in (("stroke", "max_stroke"), ("peak_g", "peak_g")):
        worst = found[name]
        top = float(np.max(getattr(brute, field)))
        assert worst.value >= top * (1 - 1e-12)
        assert lo <= worst.start[0] <= hi
        tr = simulate(seat, pulse.with_secondary_start(worst.start[0]), mass=M)
        direct = tr.max_stroke if name == "stroke" else tr.peak_g
        assert worst.value == pytest.approx(direct, rel=1e-9)
    assert found.broke == bool(np.any(brute.broke))


def test_worst_case_of_the_solver_issue_design():
    """The design the solver once called verified on a 21-point sweep (transport 180 ft/s,
    170 lb, plateau = strength, 20 Hz, 24.37 g): a start between two of those samples,
    19.5 ms, strokes 320 mm.  The true worst start strokes at least that."""
    m = 170 * 0.45359237
    seat = ElasticPlastic(stiffness=(2 * math.pi * 20) ** 2 * m, strength=24.37 * G * m)
    pulse = pulses.table_i("transport", 180)
    at_sample = simulate(seat, pulse.with_secondary_start(0.0195), mass=m).max_stroke
    found = batch.worst_case(seat, pulse, mass=m, of=("stroke",))
    assert found["stroke"].value >= at_sample
    assert found.step[0] <= pulse.secondaries[0].width / 16


def test_two_secondaries_joint_worst_start():
    """With two secondaries the joint worst pair is no lower than a 200 × 200 brute grid."""
    seat = ElasticPlastic(stiffness=_k(12), strength=22 * G * M)
    base = pulses.trapezoid(15 * G, 0.04, 0.12)
    pulse = pulses.composite(base, pulses.half_sine(8 * G, 0.03), pulses.half_sine(6 * G, 0.02))
    (lo1, hi1), (lo2, hi2) = pulse.secondary_window(0), pulse.secondary_window(1)
    grid = np.stack(
        np.meshgrid(np.linspace(lo1, hi1, 200), np.linspace(lo2, hi2, 200), indexing="ij"), -1
    ).reshape(-1, 2)
    brute = batch.sweep(seat, pulse, grid, mass=M)
    found = batch.worst_case(seat, pulse, mass=M, of=("stroke",))
    assert found["stroke"].value >= float(np.max(brute.max_stroke)) * (1 - 1e-12)
    tr = simulate(seat, pulse.with_secondary_start(*found["stroke"].start), mass=M)
    assert found["stroke"].value == pytest.approx(tr.max_stroke, rel=1e-9)


def test_worst_case_refuses_a_pulse_without_secondaries():
    with pytest.raises(ValueError, match="composite with secondaries"):
        batch.worst_case(Elastic(stiffness=1e5), pulses.half_sine(10 * G, 0.05))
    with pytest.raises(ValueError, match="figures must be among"):
        batch.worst_case(Elastic(stiffness=1e5), pulses.table_i("transport", 80), of=("energy",))
