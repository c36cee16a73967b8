"""Tests of seatopt.formulas.srs, the ISO 18431-4 (Smallwood) shock response spectrum.

The references are independent: the exact event-driven simulator, a scipy ``solve_ivp``
integration of the two-sided oscillator, and pyyeti.srs.  All see the same
piecewise-linear input (the samples joined by straight lines), which the ramp-invariant
filter treats exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from seatopt import formulas as fm
from seatopt import pulses
from seatopt.physics.seats import Elastic
from seatopt.physics.simulate import simulate

FS = 200.0  # Hz: the 0.1 s half-sine has 20 steps; fs/6 = 33 Hz
T_PULSE = 0.1


def _half_sine_record() -> pulses.Record:
    t = np.arange(round(T_PULSE * FS) + 1) / FS
    a = 100.0 * np.sin(np.pi * t / T_PULSE)
    a[-1] = 0.0  # sin(π) exactly
    return pulses.Record(t, a, name="sampled half-sine")


def test_srs_matches_exact_simulator_over_sweep():
    """100 frequencies, 2–95 Hz, a quarter of them above fs/6 (33 Hz), up to 0.48 fs.

    The simulator integrates the Record (np.interp, the same piecewise-linear input) with
    an undamped one-sided Elastic seat; before any separation that is the linear
    oscillator, and every maximum here comes before separation (checked).  The SRS is exact
    for that input between samples too, so the only error is the integrator's (rtol 1e-10,
    with a slope kink at every sample): 1e-5, far inside the required 0.5 %.
    """
    rec = _half_sine_record()
    freqs = np.geomspace(2.0, 95.0, 100)
    assert np.mean(freqs > FS / 6) > 0.25
    spectrum = fm.srs(rec, freqs)
    exact = np.empty_like(freqs)
    for i, f in enumerate(freqs):
        run = simulate(Elastic(stiffness=(2 * math.pi * f) ** 2), rec, mass=1.0)
        separations = [e.t for e in run.events if e.kind == "separation"]
        assert all(t > run.peak_time for t in separations), f
        exact[i] = run.peak
    assert spectrum == pytest.approx(exact, rel=1e-5)
    assert spectrum == pytest.approx(exact, rel=5e-3)  # the requirement, for the record


def _two_sided_reference(t, a, f, zeta, periods_after=1.5, points=200):
    """max |ω²x + 2ζωẋ| of ẍ + 2ζωẋ + ω²x = a(t) for piecewise-linear a, by solve_ivp.

    Integrated step by step (no kink inside a step) with DOP853, rtol 1e-12, and sampled
    densely (``points`` per step) — plus the free vibration for 1.5 periods, in which a
    damped oscillation reaches its largest free extremum.
    """
    w = 2 * math.pi * f
    tt = np.concatenate([t, [t[-1] + (t[1] - t[0])]])
    aa = np.concatenate([a, [0.0]])  # the SRS's ramp to zero over one step
    state = np.zeros(2)
    best = 0.0
    pieces = [(tt[i], tt[i + 1], aa[i], aa[i + 1]) for i in range(tt.size - 1)]
    pieces.append((tt[-1], tt[-1] + periods_after / f, 0.0, 0.0))
    for t0, t1, a0, a1 in pieces:
        slope = (a1 - a0) / (t1 - t0)

        def rhs(s, y, t0=t0, a0=a0, slope=slope):
            return [y[1], a0 + slope * (s - t0) - 2 * zeta * w * y[1] - w * w * y[0]]

        sol = solve_ivp(
            rhs, (t0, t1), state, method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True
        )
        n = points if t1 - t0 < 0.5 / f else 20000
        x, v = sol.sol(np.linspace(t0, t1, n))
        best = max(best, float(np.max(np.abs(w * w * x + 2 * zeta * w * v))))
        state = sol.y[:, -1]
    return best


@pytest.mark.parametrize("zeta", [0.05, 0.3])
def test_damped_srs_matches_solve_ivp(zeta):
    """Damped SRS vs an independent two-sided integration on the same input.

    Dense sampling (200 points per step, 20,000 over the free vibration) bounds the
    reference's own peak error by 1 − cos(π f h/200) < 1e-6: 1e-5 relative.
    """
    rec = _half_sine_record()
    freqs = np.array([2.0, 4.7, 9.0, 21.0, 40.0, 77.0])
    spectrum = fm.srs((rec.time, rec.values), freqs, damping=zeta)
    reference = [_two_sided_reference(rec.time, rec.values, f, zeta) for f in freqs]
    assert spectrum == pytest.approx(reference, rel=1e-5)


def test_srs_matches_pyyeti():
    """Against pyyeti.srs (absolute acceleration, |peak|, primary + residual, zero initial
    conditions), at ≥ 100 samples per cycle: pyyeti picks peaks at samples (error ≤
    1 − cos(π f/fs) ≤ 5e-4) and pads one cycle of zeros for the residual, so 0.1 %;
    ours finds the continuous maximum, so it may only be larger (up to round-off)."""
    pyyeti_srs = pytest.importorskip("pyyeti.srs")
    fs = 20000.0
    pulse = pulses.table_i("transport", 80)
    t = np.arange(0.0, pulse.end, 1 / fs)
    a = pulse(t)
    freqs = np.geomspace(1.0, 200.0, 60)
    for zeta in (0.0, 0.05):
        q = math.inf if zeta == 0 else 1 / (2 * zeta)
        theirs = pyyeti_srs.srs(
            a, fs, freqs, q, ic="zero", stype="absacce", peak="abs", time="total",
            rolloff="none", parallel="no",
        )  # fmt: skip
        ours = fm.srs(a, freqs, damping=zeta, dt=1 / fs)
        assert ours == pytest.approx(theirs, rel=1e-3)
        assert np.all(ours >= theirs * (1 - 1e-6))


def test_srs_kinds_and_residual():
    """maximax = max(primary, residual); the residual of an undamped oscillator after a
    half-sine is the closed-form amplitude 2r|cos(πr/2)|/|r² − 1| (r = f/f_a) — here for
    the continuous pulse sampled at 4000 points (interpolation error 1e-7)."""
    pulse = pulses.half_sine(1.0, 0.1)
    r = np.array([0.3, 0.7, 1.4, 2.5])
    f = r * 5.0
    prim = fm.srs(pulse, f, kind="primary")
    resid = fm.srs(pulse, f, kind="residual")
    both = fm.srs(pulse, f)
    assert both == pytest.approx(np.maximum(prim, resid), rel=1e-15)
    expected = 2 * r * np.abs(np.cos(np.pi * r / 2)) / np.abs(r * r - 1)
    assert fm.srs(pulse, f, kind="residual", dt=0.1 / 4000) == pytest.approx(expected, rel=1e-6)


def test_upsampling_and_points_per_cycle():
    """Running the filter at 10 or 40 points per cycle gives the same continuous maximum
    (both exact for the piecewise-linear input), here up to 0.45 fs."""
    rec = _half_sine_record()
    f = np.array([30.0, 60.0, 90.0])
    assert fm.srs(rec, f, ppc=10) == pytest.approx(fm.srs(rec, f, ppc=40), rel=1e-9)


def test_scalar_and_array_shapes():
    rec = _half_sine_record()
    value = fm.srs(rec, 10.0)
    assert isinstance(value, float)
    grid = fm.srs(rec, np.array([[5.0, 10.0], [20.0, 40.0]]))
    assert grid.shape == (2, 2)
    assert grid[0, 1] == pytest.approx(value, rel=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(frequencies=0.0), "frequencies must be positive"),
        (dict(frequencies=[5.0, -1.0]), "frequencies must be positive"),
        (dict(frequencies=[5.0, np.nan]), "frequencies must be positive"),
        (dict(damping=1.0), "0 <= damping < 1"),
        (dict(damping=-0.1), "0 <= damping < 1"),
        (dict(kind="peak"), "kind must be one of"),
        (dict(ppc=2), "at least 4"),
    ],
)
def test_bad_input_raises(kwargs, message):
    args = dict(pulse_or_samples=np.array([0.0, 1.0, 0.0]), frequencies=10.0, dt=0.01)
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        fm.srs(**args)


def test_bad_samples_raise():
    with pytest.raises(ValueError, match="at least 2 samples"):
        fm.srs(np.array([1.0]), 10.0, dt=0.01)
    with pytest.raises(ValueError, match="at least 2 samples"):
        fm.srs((np.array([0.0]), np.array([1.0])), 10.0)
    with pytest.raises(ValueError, match="dt must be given"):
        fm.srs(np.array([0.0, 1.0, 0.0]), 10.0)
    with pytest.raises(ValueError, match="uniformly spaced"):
        fm.srs((np.array([0.0, 0.1, 0.3]), np.array([0.0, 1.0, 0.0])), 10.0)
    with pytest.raises(ValueError, match="finite"):
        fm.srs(np.array([0.0, np.inf, 0.0]), 10.0, dt=0.01)
    with pytest.raises(ValueError, match="dt must be positive"):
        fm.srs(np.array([0.0, 1.0, 0.0]), 10.0, dt=-0.01)
