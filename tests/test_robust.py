"""Tests of seatopt.studies.robust: perturbed pulses, sampling, the exceedance probability
against an independent answer, its interval, the CLI with resume, and bad [robust] input.

Independent answers: velocity changes of perturbed pulses from the shapes' closed forms
(ΔV of every base shape is linear in its magnitude and in its time spans); the exceedance
probability of a mass-only study from a threshold mass found by bisection with the exact
simulator and the uniform distribution's CDF; the Clopper–Pearson bounds from the binomial
tail equations that define them; the log-normal sampler from its CDF (Kolmogorov–Smirnov).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import G_STD, LB
from scipy.optimize import brentq
from scipy.stats import binom

from seatopt import pulses, seats
from seatopt.cli import main
from seatopt.physics.simulate import simulate
from seatopt.problem import ProblemError, build_sizing, load_sizing
from seatopt.studies.executor import Executor, Progress
from seatopt.studies.robust import (
    HYBRID_III_5TH_FEMALE,
    HYBRID_III_95TH_MALE,
    clopper_pearson,
    draw_inputs,
    perturb,
    robust_model,
    robust_study,
)

PROBLEM = "problems/min-peak-transport-80.toml"
# A design of PROBLEM (elastic-plastic, plateau = strength): 14.44 kN (16.2 g for 200 lb),
# 30.0 Hz; its nominal stroke is within 1 mm of the 1 ft limit (the optimum's neighbourhood).
DESIGN = {"longitudinal": {"strength": 14443.1, "natural_frequency": 29.9582}}
MASS_ONLY = {
    "peak": 1.0,
    "duration": 1.0,
    "secondary_size": 1.0,
    "secondary_start": "nominal",
}


@pytest.fixture(scope="module")
def sizing():
    return build_sizing(load_sizing(PROBLEM))


# --------------------------------------------------------------------------- perturbed pulses


@pytest.mark.parametrize(
    "base",
    [
        pulses.HalfSine(15 * G_STD, 0.1),
        pulses.Trapezoid(18 * G_STD, 0.08, 0.04, 0.08, "cycloidal"),
        pulses.Triangle(16 * G_STD, 0.09, 0.17),
        pulses.Record(np.array([0.0, 0.02, 0.05, 0.1]), np.array([0.0, 100.0, 150.0, 0.0])),
    ],
    ids=["half-sine", "trapezoid", "triangle", "record"],
)
def test_base_pulse_scales(base):
    """ΔV ∝ magnitude × time span for every shape; the peak scales with the magnitude and
    the duration with the time spans."""
    p = perturb(base, peak=1.2, duration=0.8)
    assert type(p) is type(base)
    assert p.delta_v == pytest.approx(base.delta_v * 1.2 * 0.8, rel=1e-12)
    assert p.peak == pytest.approx(base.peak * 1.2, rel=1e-12)
    assert p.duration - p.start == pytest.approx((base.duration - base.start) * 0.8, rel=1e-12)


def test_composite_secondary_size_and_start():
    """Table I transport 80 ft/s: a trapezoid of 0.2 s (0.08 rise) and a 15 g, 0.03 s
    half-sine.  With duration × 1.1 the base lasts 0.22 s and the secondary 0.033 s; start
    fraction 0 puts it at the base's start, 1 at 0.22 − 0.033 s, ½ half-way."""
    nominal = pulses.table_i("transport", 80)
    for u, expected in ((0.0, 0.0), (1.0, 0.22 - 0.033), (0.5, 0.5 * (0.22 - 0.033))):
        p = perturb(nominal, peak=0.9, duration=1.1, secondary=1.4, start=u)
        (s,) = p.secondaries
        assert s.start == pytest.approx(expected, abs=1e-12)
        assert s.amplitude == pytest.approx(15 * G_STD * 1.4, rel=1e-12)
        assert s.width == pytest.approx(0.033, rel=1e-12)
        assert p.base.amplitude == pytest.approx(18 * G_STD * 0.9, rel=1e-12)
        base_dv = 18 * G_STD * 0.9 * (0.22 - 0.088)  # A·(dwell + rise): rise = decay
        sec_dv = 2 * 15 * G_STD * 1.4 * 0.033 / math.pi  # Eq. 6a
        assert p.delta_v == pytest.approx(base_dv + sec_dv, rel=1e-12)
    # Nominal start: its offset from the base's start scales with the duration.
    nominal_start = nominal.secondaries[0].start
    p = perturb(nominal, duration=1.1)
    assert p.secondaries[0].start == pytest.approx(1.1 * nominal_start, rel=1e-12)


def test_sequence_keeps_its_gap():
    """First and second deceleration 0.5 s apart: the gap survives a duration change."""
    first = pulses.table_i("transport", 80)
    second = pulses.table_i("transport", 80, deceleration="second")
    seq = pulses.sequence(first, second, gap=0.5)
    p = perturb(seq, peak=1.1, duration=0.9, secondary=1.0, start=0.5)
    a, b = p.pulses
    assert b.start - a.end == pytest.approx(0.5, abs=1e-12)
    assert a.end == pytest.approx(0.18, rel=1e-12)
    assert p.delta_v == pytest.approx(
        sum(perturb(q, 1.1, 0.9, 1.0, 0.5).delta_v for q in (first, second)), rel=1e-12
    )


def test_unknown_pulse_type():
    class Odd(pulses.Pulse):
        pass

    with pytest.raises(TypeError, match="cannot perturb a pulse of type Odd"):
        perturb(Odd(), peak=1.1)


# --------------------------------------------------------------------------- sampling


def test_defaults_are_the_documented_ones():
    m = robust_model(None)
    assert (m.peak.min, m.peak.max) == (0.9, 1.1)
    assert (m.duration.min, m.duration.max) == (0.9, 1.1)
    assert (m.secondary_size.min, m.secondary_size.max) == (0.5, 1.5)
    assert m.secondary_start == "uniform"
    assert m.occupant_mass.p5 == pytest.approx(108.0 * LB, rel=1e-15)
    assert m.occupant_mass.p95 == pytest.approx(223.0 * LB, rel=1e-15)
    assert HYBRID_III_5TH_FEMALE == pytest.approx(48.988, abs=1e-3)
    assert HYBRID_III_95TH_MALE == pytest.approx(101.151, abs=1e-3)


def test_samples_do_not_depend_on_their_number():
    """Sample i is the same in a study of 10 samples and one of 1000."""
    m = robust_model(None)
    short, long = draw_inputs(m, 10, seed=7), draw_inputs(m, 1000, seed=7)
    for k in short:
        np.testing.assert_array_equal(short[k], long[k][:10])
    assert np.all((long["mass"] >= 108 * LB) & (long["mass"] <= 223 * LB))
    assert np.all((long["peak"] >= 0.9) & (long["peak"] <= 1.1))


def test_lognormal_mass_follows_its_cdf():
    """Log-normal with p5 = 108 lb and p95 = 223 lb, restricted to [p5, p95]: the CDF there
    is (Φ((ln m − μ)/σ) − 0.05)/0.9.  Kolmogorov–Smirnov distance of 20 000 samples below
    the 1 % critical value 1.63/√n."""
    m = robust_model({"occupant_mass": {"distribution": "lognormal"}})
    x = np.sort(draw_inputs(m, 20_000, seed=3)["mass"])
    lo, hi = math.log(108 * LB), math.log(223 * LB)
    mu, sigma = 0.5 * (lo + hi), (hi - lo) / (2 * 1.6448536269514722)
    phi = 0.5 * (1 + np.vectorize(math.erf)((np.log(x) - mu) / (sigma * math.sqrt(2))))
    cdf = (phi - 0.05) / 0.9
    n = x.size
    d = max(np.max(np.arange(1, n + 1) / n - cdf), np.max(cdf - np.arange(n) / n))
    assert d < 1.63 / math.sqrt(n)


# --------------------------------------------------------------------------- statistics


@pytest.mark.parametrize("k, n", [(0, 50), (3, 50), (29, 200), (50, 50), (1, 1)])
def test_clopper_pearson_solves_the_binomial_tail_equations(k, n):
    """The exact interval's ends: P(X ≥ k | p_lo) = 0.025 and P(X ≤ k | p_hi) = 0.025, with
    p_lo = 0 at k = 0 and p_hi = 1 at k = n; for k = 0, p_hi = 1 − 0.025^(1/n)."""
    lo, hi = clopper_pearson(k, n)
    if k == 0:
        assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / n), rel=1e-10)
    else:
        assert binom.sf(k - 1, n, lo) == pytest.approx(0.025, rel=1e-8)
    if k == n:
        assert hi == 1.0
    else:
        assert binom.cdf(k, n, hi) == pytest.approx(0.025, rel=1e-8)


def test_clopper_pearson_bad_counts():
    with pytest.raises(ValueError, match="0 ≤ k ≤ n"):
        clopper_pearson(5, 4)


# --------------------------------------------------------------------------- the study


def _stroke(mass: float) -> float:
    """The design's stroke for one occupant mass, with the seat built here from the design's
    figures for the 200 lb nominal occupant: k = (2π f)² m_nominal, plateau = strength."""
    d = DESIGN["longitudinal"]
    k = (2 * math.pi * d["natural_frequency"]) ** 2 * (200 * LB)
    seat = seats.ElasticPlastic(stiffness=k, strength=d["strength"], plateau=d["strength"])
    return simulate(seat, pulses.table_i("transport", 80), mass=mass).max_stroke


def test_mass_only_probability_against_the_threshold_mass(sizing):
    """Only the occupant mass uncertain (uniform on [108, 223] lb), the pulse nominal.  The
    stroke rises with the mass (a fixed force decelerates a heavier occupant less; checked
    on a grid), so the stroke limit is exceeded exactly when M > m*, the mass whose stroke
    is 1 ft (bisection, to 1e-9 kg): P = (p95 − m*)/(p95 − p5).

    Checks: every sample is classified as its mass says (k = #{M_i > m*}); the true P lies
    inside the 95 % interval; the estimate is within 3.3 standard errors of P (a 0.1 %
    event for a random seed)."""
    grid = np.linspace(108 * LB, 223 * LB, 6)
    strokes = [_stroke(m) for m in grid]
    assert np.all(np.diff(strokes) > 0)
    limit = 0.3048
    m_star = brentq(lambda m: _stroke(m) - limit, grid[0], grid[-1], xtol=1e-9)
    p_true = (223 * LB - m_star) / (115 * LB)

    n = 120
    model = robust_model({**MASS_ONLY, "samples": n, "seed": 11})
    res = robust_study(sizing, DESIGN, model)
    (lc,) = res.summary["load_cases"]
    stroke = next(x for x in lc["limits"] if x["limit"] == "stroke")
    assert stroke["value"] == pytest.approx(limit, rel=1e-12)
    assert res.summary["completed"] == n
    assert stroke["exceeded"] == int(np.sum(res.inputs["mass"] > m_star))
    p_hat = stroke["probability"]
    lo, hi = stroke["ci95"]
    assert lo <= p_true <= hi
    assert abs(p_hat - p_true) <= 3.3 * math.sqrt(p_true * (1 - p_true) / n)
    assert (lo, hi) == clopper_pearson(stroke["exceeded"], n)
    # The nominal occupant (200 lb) is just below m*: the design holds its stroke.
    assert lc["nominal"]["max_stroke_m"] == pytest.approx(_stroke(200 * LB), rel=1e-9)
    assert m_star > 200 * LB


def test_samples_independent_of_worker_count(sizing, tmp_path, capsys):
    """The same samples (inputs and outputs) in this process, in two worker processes and,
    through the CLI's --dask, on a Dask LocalCluster."""
    distributed = pytest.importorskip("distributed")
    model = robust_model({"samples": 10, "seed": 5})
    serial = robust_study(sizing, DESIGN, model)
    with Executor(workers=2) as ex:
        parallel = robust_study(sizing, DESIGN, model, executor=ex)
    assert serial.outputs == parallel.outputs
    assert serial.csv() == parallel.csv()
    assert serial.summary["load_cases"] == parallel.summary["load_cases"]
    design = str(_write_design(tmp_path))
    argv = ["robust", PROBLEM, "--samples", "10", "--seed", "5", "--design", design, "--json"]
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        assert main([*argv, "--dask", cluster.scheduler_address]) == 0
    on_dask = json.loads(capsys.readouterr().out)
    assert on_dask["load_cases"] == serial.summary["load_cases"]
    assert on_dask["executor"].startswith("Executor(dask ")


def test_a_longer_study_resumes_a_shorter_one(sizing, tmp_path):
    """Sample i does not depend on the number of samples, so 7 samples resumed from a
    checkpoint of 4 compute 3 and agree with 7 computed afresh."""
    model = robust_model({**MASS_ONLY, "seed": 4})
    ck = tmp_path / "points.jsonl"
    robust_study(sizing, DESIGN, model, samples=4, checkpoint=ck)
    longer = robust_study(sizing, DESIGN, model, samples=7, checkpoint=ck, resume=True)
    assert longer.summary["resumed"] == 4 and longer.summary["completed"] == 7
    assert longer.outputs == robust_study(sizing, DESIGN, model, samples=7).outputs
    # Another seed is another study: nothing of the checkpoint is reused.
    other = robust_study(sizing, DESIGN, model, samples=4, seed=5, checkpoint=ck, resume=True)
    assert other.summary["resumed"] == 0


def _write_design(tmp_path: Path, design=DESIGN) -> Path:
    path = tmp_path / "result.json"
    path.write_text(json.dumps({"status": "optimal", "design": design}))
    return path


def test_cli_interrupt_and_resume(tmp_path, monkeypatch, capsys):
    """Ctrl-C after 4 samples: exit 130, 4 samples checkpointed; a rerun without --resume is
    refused and keeps them; --resume computes the other 8 and reports what a study without
    interruption reports; --restart starts afresh."""
    import seatopt.studies.robust as robust

    monkeypatch.setattr(robust, "_CHUNK", 1)  # a task per sample, so that 4 updates are 4
    design = _write_design(tmp_path)
    argv = ["robust", PROBLEM, "--samples", "12", "--design", str(design), "--json"]
    real_update = Progress.update
    count = []

    def interrupting(self, n=1):
        real_update(self, n)
        count.append(n)
        if len(count) == 4:
            raise KeyboardInterrupt

    monkeypatch.setattr(Progress, "update", interrupting)
    assert main([*argv, "--out", str(tmp_path / "a")]) == 130
    assert "interrupted after 4 of 12 samples" in capsys.readouterr().err
    monkeypatch.setattr(Progress, "update", real_update)
    lines = (tmp_path / "a" / "robust-checkpoint.jsonl").read_text().splitlines()
    assert "study" in json.loads(lines[0]) and len(lines) == 1 + 4  # the study, 4 samples

    # A rerun that forgets --resume would start afresh: refused, the 4 samples kept.
    assert main([*argv, "--out", str(tmp_path / "a")]) == 2
    err = capsys.readouterr().err
    assert "holds 4 finished points" in err and "--resume" in err and "--restart" in err
    assert (tmp_path / "a" / "robust-checkpoint.jsonl").read_text().splitlines() == lines

    assert main([*argv, "--out", str(tmp_path / "a"), "--resume"]) == 0
    resumed = json.loads(capsys.readouterr().out)
    assert resumed["resumed"] == 4 and resumed["completed"] == 12
    longer = [a if a != "12" else "15" for a in argv]  # a longer study keeps the 12 done
    assert main([*longer, "--out", str(tmp_path / "a"), "--resume"]) == 0
    assert json.loads(capsys.readouterr().out)["resumed"] == 12
    assert main([*argv, "--out", str(tmp_path / "a"), "--restart"]) == 0  # asked: afresh
    assert json.loads(capsys.readouterr().out)["resumed"] == 0
    assert main([*argv, "--out", str(tmp_path / "b")]) == 0
    fresh = json.loads(capsys.readouterr().out)
    assert fresh["load_cases"] == resumed["load_cases"]
    for name in ("robust.json", "robust-samples.csv", "robust-1.png"):
        assert (tmp_path / "b" / name).stat().st_size > 0
    rows = (tmp_path / "b" / "robust-samples.csv").read_text().splitlines()
    assert len(rows) == 13 and rows[0].startswith("sample,peak_scale,duration_scale")


def test_shipped_robust_problem(tmp_path, capsys):
    """problems/robust-transport-80.toml: its [robust] table is read (log-normal mass, 2000
    samples by default) and the verb runs it (6 samples here, the design given)."""
    problem = load_sizing("problems/robust-transport-80.toml")
    model = robust_model(problem.robust, problem.source)
    assert model.samples == 2000 and model.occupant_mass.distribution == "lognormal"
    argv = ["robust", problem.source, "--samples", "6", "--design", str(_write_design(tmp_path))]
    assert main([*argv, "--out", str(tmp_path / "out")]) == 0
    text = capsys.readouterr().out
    assert "Monte Carlo       6 of 6 samples (seed 1), 0 failed" in text
    assert "stroke 305 mm" in text and "any limit" in text
    assert (tmp_path / "out" / "robust-1.png").read_bytes()[:4] == b"\x89PNG"


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "table, message",
    [
        ({"peak": {"min": 1.2, "max": 1.1}}, "x.toml: robust.peak: min (1.2) must not exceed max"),
        ({"peak": {"min": 0, "max": 1.1}}, "x.toml: robust.peak.min: Input should be greater"),
        ({"peek": 1.0}, "x.toml: robust.peek: unknown key (see docs/sweeps.md)"),
        ({"occupant_mass": {"p5": "12 in"}}, "x.toml: robust.occupant_mass.p5: '12 in' has"),
        (
            {"occupant_mass": {"p5": "230 lb"}},
            "x.toml: robust.occupant_mass: p5 (104.326 kg) must not exceed p95",
        ),
        (
            {"occupant_mass": {"p95": "1e6 kg"}},
            "x.toml: robust.occupant_mass: p95: occupant mass 1e+06 kg is outside 1–1000 kg",
        ),
        ({"secondary_start": "random"}, "x.toml: robust.secondary_start: Input should be"),
        ({"samples": 0}, "x.toml: robust.samples: Input should be greater than or equal to 1"),
    ],
)
def test_bad_robust_table(table, message):
    with pytest.raises(ProblemError) as err:
        robust_model(table, "x.toml")
    assert message in str(err.value)


def test_bad_robust_table_in_a_sizing_file(tmp_path, capsys):
    text = Path(PROBLEM).read_text() + '\n[robust]\nduration = { min = 0.9, max = "1.1 s" }\n'
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["robust", str(path), "--samples", "3", "--design", "nowhere.json"]) == 2
    assert (
        f"{path}: robust.duration.max: Input should be a valid number" in capsys.readouterr().err
    )


@pytest.mark.parametrize(
    "content, message",
    [
        ("{not json", "not valid JSON"),
        ('{"status": "failed"}', "design: missing or empty"),
        ('{"design": {"vertical": {}}}', "design.longitudinal: missing"),
        (
            '{"design": {"longitudinal": {"strength": 1.0e4}}}',
            "design.longitudinal.natural_frequency: missing (a parameter of the elastic-plastic",
        ),
        (
            '{"design": {"longitudinal": {"strength": "13 kN", "natural_frequency": 29}}}',
            "design.longitudinal.strength: must be a finite number",
        ),
    ],
)
def test_bad_design_file(tmp_path, capsys, content, message):
    path = tmp_path / "result.json"
    path.write_text(content)
    assert main(["robust", PROBLEM, "--samples", "3", "--design", str(path)]) == 2
    assert message in capsys.readouterr().err


def test_unreachable_dask_scheduler(tmp_path, monkeypatch, capsys):
    """A scheduler that cannot be reached is a one-line error naming the flag (exit 2),
    not a traceback."""
    pytest.importorskip("distributed")
    import seatopt.studies.executor as executor

    monkeypatch.setattr(executor, "_DASK_TIMEOUT", 1.0)
    argv = ["robust", PROBLEM, "--dask", "tcp://127.0.0.1:9"]  # discard port: nobody listens
    assert main([*argv, "--design", str(_write_design(tmp_path))]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]
    assert "--dask" in err[0]
    assert "cannot reach the Dask scheduler at 'tcp://127.0.0.1:9'" in err[0]


def test_failing_samples_are_counted_not_fatal(sizing, monkeypatch):
    """A sample whose simulation raises is reported as failed; the others are counted."""
    import seatopt.studies.robust as robust

    real = robust._Evaluate.__call__

    def flaky(self, chunk):
        if chunk[0]["mass"] < 80.0:
            raise RuntimeError("integrator gave up")
        return real(self, chunk)

    monkeypatch.setattr(robust, "_CHUNK", 1)  # a task per sample: one raises alone
    monkeypatch.setattr(robust._Evaluate, "__call__", flaky)
    model = robust_model({**MASS_ONLY, "samples": 8, "seed": 2})
    res = robust_study(sizing, DESIGN, model)
    light = int(np.sum(res.inputs["mass"] < 80.0))  # the nominal 90.7 kg runs
    assert 0 < light < 8
    assert res.summary["failed"] == light and res.summary["completed"] == 8 - light
    assert all("RuntimeError: integrator gave up" in v for v in res.failed.values())


def test_batch_samples_equal_the_reference_simulator(sizing):
    """The study's samples from the batch simulator, in chunks, equal one reference run
    each (:func:`seatopt.simulate`, an independent implementation) to 1e-9."""
    model = robust_model({"samples": 9, "seed": 3})
    fast = robust_study(sizing, DESIGN, model)
    slow = robust_study(sizing, DESIGN, model, simulator="reference")
    assert fast.summary["completed"] == slow.summary["completed"] == 9
    for a, b in zip(fast.outputs, slow.outputs, strict=True):
        for x, y in zip(a, b, strict=True):
            assert x["peak_g"] == pytest.approx(y["peak_g"], rel=1e-9)
            assert x["max_stroke_m"] == pytest.approx(y["max_stroke_m"], rel=1e-9)
            assert (x["broke"], x["bottomed"]) == (y["broke"], y["bottomed"])
    with pytest.raises(ValueError, match="simulator must be one of"):
        robust_study(sizing, DESIGN, model, simulator="euler")
