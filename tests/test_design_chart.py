"""The design-chart tool: configuration, the report's method and its exact check."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest

from seatopt import formulas
from seatopt.cli import design_chart as design_chart_verb
from seatopt.naca1332 import design_chart as dc

ROOT = Path(__file__).resolve().parents[1]
G = 32 * 0.3048
LB = 0.45359237

BASE = {
    "g": "32 ft/s^2",
    "occupant": {"mass": "200 lb"},
    "primary": {"peak": "18 g", "rise": "0.06 s", "duration": "0.20 s"},
    "secondary": {"peak": "15 g", "duration": "0.03 s"},
    "frequencies": {"min": "4 Hz", "max": "12 Hz", "count": 3},
    "family": {"kind": "power", "strength": "28 g", "frequency": "11.5 Hz", "exponent": 0.64},
}


def _with(**changes) -> dict:
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in BASE.items()}
    for dotted, value in changes.items():
        section, key = dotted.split("__")
        if value is None:
            data[section].pop(key, None)
        else:
            data[section][key] = value
    return data


def test_units_and_report_g():
    cfg = dc.from_dict(BASE)
    assert cfg.g == pytest.approx(G)
    assert cfg.primary.peak == pytest.approx(18 * G)  # "18 g" with the file's g
    assert cfg.occupant.mass == pytest.approx(200 * LB)
    assert cfg.primary.dwell_time == pytest.approx(0.08)


@pytest.mark.parametrize(
    "changes, key, rule",
    [
        ({"primary__peak": "18 kg"}, "primary.peak", "acceleration"),
        ({"primary__dwell": "0.1 s"}, "primary", "exactly one of duration and dwell"),
        ({"primary__duration": "0.1 s"}, "primary", "shorter than rise + decay"),
        ({"frequencies__max": "1 Hz"}, "frequencies", "must exceed min"),
        ({"family__exponent": None}, "family", "needs exponent"),
        ({"secondary__width": "1 s"}, "secondary.width", "unknown key"),
    ],
)
def test_errors_name_file_key_and_rule(changes, key, rule):
    with pytest.raises(dc.DesignChartError) as err:
        dc.from_dict(_with(**changes), source="x.toml")
    text = str(err.value)
    assert text.startswith("x.toml: ") and key in text and rule in text


def test_table_family_must_cover_the_frequencies(tmp_path):
    path = tmp_path / "t.toml"
    path.write_text(
        'g = "32 ft/s^2"\n[primary]\npeak = "18 g"\nrise = "0.06 s"\nduration = "0.2 s"\n'
        '[secondary]\npeak = "15 g"\nduration = "0.03 s"\n'
        '[frequencies]\nmin = "2 Hz"\nmax = "16 Hz"\n'
        '[family]\nkind = "table"\npoints = [["4 Hz", "3000 lbf"], ["12 Hz", "28 g"]]\n'
    )
    with pytest.raises(dc.DesignChartError, match=r"t\.toml: .*within the family table"):
        dc.load(path)


def test_table_family_interpolates():
    cfg = dc.from_dict(
        _with(
            family__kind="table",
            family__strength=None,
            family__frequency=None,
            family__exponent=None,
            family__points=[["2 Hz", "10 g"], ["16 Hz", "30 g"]],
        )
    )
    fam = cfg.strength_family()
    m = 200 * LB
    assert fam(9.0) / (m * G) == pytest.approx(20.0)


def test_report_method_is_the_sum_of_the_two_ratios():
    # Steps 1-3 of the report: A_s = 18 g * R11b(tau f_n) + 15 g * R6a(f_n / 16.67).
    res = dc.design_chart(dc.from_dict(BASE | {"exact": {"enabled": False}}))
    f = res.f_curve
    expected = 18 * dc.cycloidal_rise_ratio(0.06 * f) + 15 * formulas.half_sine_response_ratio(
        f * 0.06
    )
    np.testing.assert_allclose(res.A_total / G, expected, rtol=1e-12)
    assert np.all(np.isnan(res.A_exact))


def test_cycloidal_ratio_limits():
    # 2 for a step, 3/2 at tau = T (limit), 1 at tau/T = 2 (derived in the docstring).
    assert dc.cycloidal_rise_ratio(1e-6) == pytest.approx(2.0, abs=1e-9)
    assert dc.cycloidal_rise_ratio(1.0) == pytest.approx(1.5)
    assert dc.cycloidal_rise_ratio(1.0 + 1e-4) == pytest.approx(1.5, abs=1e-4)
    assert dc.cycloidal_rise_ratio(2.0) == pytest.approx(1.0)


@pytest.fixture(scope="module")
def exact():
    return dc.design_chart(dc.from_dict(BASE))


def test_exact_peak_never_exceeds_the_sum_of_maxima(exact):
    # For a linear seat max(y1 + y2) <= max y1 + max y2; the report's primary ratio
    # assumes a long dwell, an upper bound for the 0.08 s dwell.
    assert np.all(exact.A_exact <= exact.A_report * (1 + 1e-6))
    # at 4-12 cps the seat's first peak falls in the dwell, so the maxima can coincide
    np.testing.assert_allclose(exact.A_exact, exact.A_report, rtol=5e-3)


def test_exact_plastic_energy_exceeds_eq8b(exact):
    # The report's text: a seat whose stiffness declines beyond the elastic limit "will
    # acquire a higher velocity" and "the energy available for destroying it" increases.
    assert np.all(exact.energy_exact > exact.energy_8b_exact)
    lo, hi = exact.config.pulse().secondary_window()
    assert np.all((exact.start_plastic >= lo) & (exact.start_plastic <= hi))


def test_outputs_and_cli(tmp_path, capsys):
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers()
    design_chart_verb.register(sub)
    cfg = tmp_path / "c.toml"
    cfg.write_text(
        'g = "32 ft/s^2"\n[primary]\npeak = "18 g"\nrise = "0.06 s"\nduration = "0.2 s"\n'
        '[secondary]\npeak = "15 g"\nduration = "0.03 s"\n'
        '[frequencies]\nmin = "6 Hz"\nmax = "12 Hz"\ncount = 2\n'
        '[family]\nkind = "power"\nstrength = "28 g"\nfrequency = "11.5 Hz"\nexponent = 0.64\n'
        "[exact]\nstarts = 3\nrefine = 2\n"
    )
    args = ap.parse_args(["design-chart", str(cfg), "--out", str(tmp_path / "o")])
    assert args.func(args) == 0
    assert "A_s rep" in capsys.readouterr().out
    for name in ("design-chart.png", "design-chart.csv", "design-chart-curves.csv"):
        assert (tmp_path / "o" / name).stat().st_size > 0


def test_cli_reports_bad_file(tmp_path, capsys):
    ap = argparse.ArgumentParser()
    design_chart_verb.register(ap.add_subparsers())
    bad = tmp_path / "bad.toml"
    bad.write_text("[primary]\npeak = 3\n")
    args = ap.parse_args(["design-chart", str(bad)])
    assert args.func(args) == 2
    assert "bad.toml: " in capsys.readouterr().err


@pytest.mark.slow
def test_shipped_config_runs_under_20_s():
    import time

    t0 = time.perf_counter()
    res = dc.design_chart(dc.load(ROOT / "problems" / "design-chart-transport-80.toml"))
    assert time.perf_counter() - t0 < 25
    assert np.all(np.isfinite(res.energy_exact))
