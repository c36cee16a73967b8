"""SAE J211 CFC filters and pulse identification (seatopt.records).

Independent references: the analog 2-pole Butterworth |H|² = 1/(1 + (f/f_d)⁴) mapped by
the bilinear transform (frequency warping tan(πf/fs)/tan(πf_d/fs)), squared for the
forward–backward pair; the J211 / ISO 6487 corridor points (flat ±0.5 dB to CFC, between
−4 and +0.5 dB at F_N, −3 dB near F_N = 100, 300, 1000, 1650 Hz); synthetic records made
from known components.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest
from conftest import G_STD

from seatopt import problem, pulses, records
from seatopt.cli import fit_pulse as fit_pulse_verb


@pytest.mark.parametrize(
    "cfc, fs", [(60, 10_000.0), (180, 10_000.0), (600, 20_000.0), (1000, 50_000.0)]
)
def test_response_is_the_bilinear_butterworth(cfc, fs):
    """Exact to round-off: the J211 section is a bilinear-transformed 2-pole Butterworth."""
    f = np.geomspace(0.1, 0.45 * fs, 400)
    fd = 2.0775 * cfc
    ratio = np.tan(np.pi * f / fs) / np.tan(np.pi * fd / fs)
    expected = -20 * np.log10(1 + ratio**4)  # |H|² in dB, forward × backward
    assert np.allclose(records.cfc_response(cfc, fs, f), expected, atol=1e-9)


@pytest.mark.parametrize(
    "cfc, fs", [(60, 10_000.0), (180, 10_000.0), (600, 20_000.0), (1000, 50_000.0)]
)
def test_j211_corridor(cfc, fs):
    """Flat within ±0.5 dB from 0.1 Hz to CFC (J211's +0.5/−1 dB band, tightened as the
    brief asks); between −4 and +0.5 dB at F_N; −3 dB within 1.5 % of F_N."""
    f_n = records.F_N[cfc]
    flat = records.cfc_response(cfc, fs, np.geomspace(0.1, cfc, 200))
    assert np.all(flat <= 0.5) and np.all(flat >= -0.5)
    at_fn = float(records.cfc_response(cfc, fs, np.array([f_n]))[0])
    assert -4.0 <= at_fn <= 0.5
    f = np.linspace(cfc, 2 * f_n, 20001)
    r = records.cfc_response(cfc, fs, f)
    f3 = f[np.argmin(np.abs(r + 3.0))]
    assert f3 == pytest.approx(f_n, rel=0.015)
    # monotone roll-off beyond F_N (no ripple, a Butterworth)
    beyond = records.cfc_response(cfc, fs, np.linspace(f_n, 0.45 * fs, 500))
    assert np.all(np.diff(beyond) < 0)


def test_zero_phase():
    """A passband sine keeps its phase: no cosine component in the filtered interior."""
    fs, f0 = 10_000.0, 20.0
    t = np.arange(0, 1.0, 1 / fs)
    y = records.cfc_filter(np.sin(2 * np.pi * f0 * t), 60, fs=fs)
    mid = slice(2000, 8000)
    s = 2 * np.mean(y[mid] * np.sin(2 * np.pi * f0 * t[mid]))
    c = 2 * np.mean(y[mid] * np.cos(2 * np.pi * f0 * t[mid]))
    gain = 10 ** (records.cfc_response(60, fs, np.array([f0]))[0] / 20)
    assert s == pytest.approx(gain, rel=1e-3)
    assert abs(c) < 1e-3
    # a symmetric pulse stays symmetric about its centre
    p = pulses.HalfSine(10 * G_STD, 0.05, 0.2)(t)
    yp = records.cfc_filter(p, 60, fs=fs)
    assert abs(t[np.argmax(yp)] - 0.225) <= 1 / fs


def test_end_handling_keeps_constants_and_ramps():
    """Odd reflection continues value and slope: constants and ramps pass unchanged."""
    fs = 2000.0
    t = np.arange(0, 0.2, 1 / fs)
    for x in (np.full(t.size, 3.0), 1.0 + 40.0 * t):
        assert np.allclose(records.cfc_filter(x, 60, fs=fs), x, atol=1e-9)


@pytest.mark.parametrize(
    "t, a, rule",
    [
        (np.arange(100) / 1e4, np.r_[np.zeros(50), np.nan, np.zeros(49)], "not a finite"),
        (np.r_[np.arange(50), 48, np.arange(51, 100)] / 1e4, np.zeros(100), "increase"),
        (np.arange(10) / 1e4, np.zeros(10), "too few samples"),
        (np.arange(100) / 500.0, np.ones(100), "600 Hz"),
    ],
)
def test_bad_records(t, a, rule):
    with pytest.raises(ValueError, match=rule):
        records.fit_pulse(t, a, cfc=60)


def test_bad_class_and_rate():
    with pytest.raises(ValueError, match="one of"):
        records.cfc_filter(np.zeros(100), 100, fs=1e4)
    with pytest.raises(ValueError, match="too low for CFC 1000"):
        records.cfc_filter(np.zeros(100), 1000, fs=5000.0)


# --------------------------------------------------------------------------- identification


def synthetic(seed: int, secondaries, fs: float = 10_000.0):
    """Known base + secondaries, 0.5 g white noise and 3 g of 300 Hz ringing."""
    t = np.arange(0, 0.4, 1 / fs)
    base = pulses.Trapezoid(18 * G_STD, 0.06, 0.08, 0.06, "linear", 0.05)
    clean = base(t) + sum(s(t) for s in secondaries)
    rng = np.random.default_rng(seed)
    ring = 3 * G_STD * np.sin(2 * np.pi * 300 * t) * np.exp(-np.clip(t - 0.05, 0, None) / 0.1)
    noisy = clean + 0.5 * G_STD * rng.standard_normal(t.size) + ring * (t > 0.05)
    return t, noisy, base


CASES = [
    [pulses.HalfSine(15 * G_STD, 0.03, 0.135)],
    [pulses.HalfSine(12 * G_STD, 0.025, 0.09), pulses.HalfSine(8 * G_STD, 0.03, 0.16)],
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_components_come_back(case):
    """Tolerances: peaks 4 % (noise 0.5 g RMS is ~3 % of 18 g before filtering), times
    4 ms (a CFC 60 channel resolves ~1/(2·100 Hz) = 5 ms), durations 15 %."""
    secs = CASES[case]
    t, a, base = synthetic(case, secs)
    fit = records.fit_pulse(t, a, cfc=60)
    assert fit.t0 == pytest.approx(base.start, abs=4e-3)
    b = fit.base
    assert b.amplitude == pytest.approx(base.amplitude, rel=0.04)
    assert b.rise == pytest.approx(base.rise, abs=4e-3)
    assert b.dwell == pytest.approx(base.dwell, abs=4e-3)
    assert b.decay == pytest.approx(base.decay, abs=4e-3)
    assert len(fit.secondaries) == len(secs)
    for got, want in zip(fit.secondaries, sorted(secs, key=lambda s: s.start), strict=True):
        assert got.amplitude == pytest.approx(want.amplitude, rel=0.04)
        assert got.width == pytest.approx(want.width, rel=0.15)
        assert got.start + fit.t0 == pytest.approx(want.start, abs=4e-3)
    dv_record = float(np.trapezoid(a, t))  # the raw record's velocity change
    assert fit.pulse.delta_v == pytest.approx(dv_record, rel=0.01)


def test_cli_writes_a_usable_pulse(tmp_path, write_csv):
    t, a, _ = synthetic(7, CASES[0])
    rows = "\n".join(f"{ti * 1e3:.4f},{ai / G_STD:.6f}" for ti, ai in zip(t, a, strict=True))
    csv = write_csv("time (ms), deceleration (g)\n" + rows + "\n", "record.csv")
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers()
    fit_pulse_verb.register(sub)
    out = tmp_path / "pulse.toml"
    args = ap.parse_args(["fit-pulse", str(csv), "--cfc", "60", "--out", str(out)])
    assert args.func(args) == 0
    assert out.with_suffix(".png").stat().st_size > 10_000
    prob = tmp_path / "problem.toml"
    prob.write_text('[seat]\nlaw = "elastic"\nnatural_frequency = "10 Hz"\n' + out.read_text())
    pulse = problem.build_pulse(problem.load(prob))
    assert isinstance(pulse, pulses.Composite)
    assert pulse.delta_v == pytest.approx(float(np.trapezoid(a, t)), rel=0.01)
    assert math.isfinite(pulse.peak)


def _half_sine_record(t_from: float, sign: float = 1.0):
    """A 20 g, 100 ms half-sine sampled at 10 kHz from ``t_from`` (s) to 150 ms."""
    t = np.arange(round(t_from * 1e4), 1500) * 1e-4
    a = np.where((t >= 0) & (t <= 0.1), 20 * G_STD * np.sin(np.pi * t / 0.1), 0.0)
    return t, sign * a


def test_a_record_with_pre_trigger_samples_is_fitted_in_its_own_time():
    """A record that starts 20 ms before the trigger is fitted as the same samples timed
    from zero are: the same pulse, its onset 20 ms earlier in the record's time (the fit
    does not depend on the time origin); its velocity change is the half-sine's,
    2·A·T/π = 12.486 m/s (closed form), and the model overlays the record."""
    t, a = _half_sine_record(-0.02)
    fit, from_zero = records.fit_pulse(t, a), records.fit_pulse(t - t[0], a)
    assert fit.t0 == pytest.approx(from_zero.t0 - 0.02, abs=1e-12)
    assert fit.pulse == from_zero.pulse and fit.t[0] == pytest.approx(-0.02)
    assert fit.pulse.delta_v == pytest.approx(2 * 20 * G_STD * 0.1 / math.pi, rel=5e-3)
    assert fit.residual < 0.01 * 20 * G_STD


def test_a_sign_flipped_record_is_refused():
    """Decelerations are positive: a record mostly below zero is a flipped channel."""
    with pytest.raises(ValueError, match="mostly negative.*flip its sign"):
        records.fit_pulse(*_half_sine_record(0.0, sign=-1.0))
