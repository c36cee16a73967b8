"""NACA Report 1332's stated numbers against seatopt, and the committed reproduction.

Every expected value below is typed from the report's text (the page quoted beside it),
never taken from seatopt's output.  Tolerances: where the report *read a chart* ("about",
"nearly", a value read off Figs. 6a, 11b, 15a), a few percent, stated per test; where it
*used an equation* (Eqs. 5, 6a, 6b, 8b), the rounding of the number it printed.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from seatopt import formulas, pulses
from seatopt.naca1332 import charts as naca1332
from seatopt.naca1332 import design_chart as dc

REPORTS = Path(__file__).resolve().parents[1] / "reports" / "naca1332"
G = 32 * 0.3048  # the report's g, 32 ft/s², typed here
FT, INCH, LB = 0.3048, 0.0254, 0.45359237
M = 200 * LB


# --------------------------------------------------------------------------- Fig. 6a


def test_fig6a_attenuation_below_0_52():
    # "less than the peak airplane deceleration as long as the frequency ratio is less
    # than 0.52": read off a chart; 3 % covers a reading of 0.52 for the exact 0.535.
    assert naca1332.fig6a_bounds()["lower"] == pytest.approx(0.52, rel=0.03)


def test_fig6a_peak_nearly_1_8():
    # "can be nearly 1.8 times": "nearly" and a chart reading; 2 %.
    assert naca1332.fig6a_bounds()["peak"] == pytest.approx(1.8, rel=0.02)
    assert naca1332.fig6a_bounds()["peak"] < 1.8  # "nearly"


def test_fig6a_about_equal_above_5():
    # "For frequency ratios above 5, the peak passenger and airplane decelerations are
    # about equal": the undamped ratio never returns to exactly 1; "about equal" is taken
    # as within 20 % (its envelope r/(r - 1) is 1.25 at r = 5 and falls beyond).
    b = naca1332.fig6a_bounds()
    assert 1.0 <= b["at_5"] <= 1.2
    assert b["max_above_5"] <= 1.2


def test_fig6a_amplified_between_0_52_and_5():
    # "Between a frequency ratio of 0.52 and 5.0 the peak passenger deceleration is
    # greater than that of the airplane."
    r = np.linspace(0.55, 5.0, 500)
    assert np.all(formulas.half_sine_response_ratio(r) > 1.0)


# --------------------------------------------------------------------------- Fig. 7


@pytest.mark.parametrize(
    "a_g, x_ft, f_report",
    [(5, 1 / 12, 7), (30, 1 / 12, 17), (5, 1.0, 2), (30, 1.0, 5)],
)
def test_fig7_natural_frequency(a_g, x_ft, f_report):
    # "from 7 to 17 cycles per second for seats ranging in strength from 5 to 30 g's"
    # (x_d = 1/12 ft) and "2 ... for the 5-g seat and 5 ... for the 30-g seat" (1 ft):
    # Eq. 5, printed to whole cps, so +-0.5 cps.
    f = formulas.natural_frequency_from_strength(a_g, x_ft * FT, g=G)
    assert abs(f - f_report) <= 0.5


# --------------------------------------------------------------------------- Fig. 8


def test_fig8_long_pulse():
    # "10-g amplitude that produces a velocity change of 120 feet per second ... lasts for
    # 0.6 second and has a frequency of about 0.8 cycle per second": Eq. 6a printed to
    # one digit (0.05 s); "about 0.8" read off Fig. 8 (0.1 cps).
    t = math.pi * 120 * FT / (2 * 10 * G)
    assert formulas.half_sine_delta_v(10 * G, t) == pytest.approx(120 * FT, rel=1e-12)
    assert abs(t - 0.6) <= 0.05
    assert abs(formulas.half_sine_frequency(t) - 0.8) <= 0.1


def test_fig8_short_pulse():
    # "time duration is only 0.12 second ... only 25 feet per second ... now about 4
    # cycles per second": Eq. 6a to two digits (1 ft/s), "about 4" (0.25 cps).
    dv = formulas.half_sine_delta_v(10 * G, 0.12) / FT
    assert abs(dv - 25) <= 1.0
    assert abs(formulas.half_sine_frequency(0.12) - 4) <= 0.25
    assert formulas.half_sine_delta_v_from_frequency(10 * G, 1 / 0.24) / FT == pytest.approx(
        dv, rel=1e-12
    )


def test_fig8_zones_of_the_8_cps_seat():
    # "a seat with a natural frequency of 8 cycles per second will have a normal response"
    # at 0.8 cps and "would be operating in the zone ... where the peak seat deceleration
    # is amplified" at 4 cps: zone membership by the report's own boundaries.
    assert 8 / 0.8 > 5.0
    r_short = 8 / 4.0
    assert 0.52 < r_short < 5.0
    assert formulas.half_sine_response_ratio(r_short) > 1.5


# --------------------------------------------------------------------------- Fig. 11b


def test_fig11b_twice_for_small_rise():
    # "can be equal to twice the peak airplane deceleration when the period ... is large
    # compared to the rise time": an equation limit (a step), so 1e-3.
    assert dc.cycloidal_rise_ratio(1e-3) == pytest.approx(2.0, abs=1e-3)


def test_fig11b_about_one_above_2():
    # "When the ratio tau/T is greater than 2, the airplane and seat deceleration peaks
    # are about the same": within 3 %.
    rho = np.linspace(2.0, 20.0, 20001)
    ratio = dc.cycloidal_rise_ratio(rho)
    assert np.all(ratio >= 1.0) and np.all(ratio <= 1.03)


def test_fig11b_at_0_6():
    # "for tau/T = 0.06/0.10 = 0.6 as A_s/A_a = 1.7" read off Fig. 11b: the cycloidal
    # closed form gives 1.79, so 6 % (a chart reading between grid lines 1.6 and 1.8).
    assert dc.cycloidal_rise_ratio(0.6) == pytest.approx(1.7, rel=0.06)
    assert 18 * dc.cycloidal_rise_ratio(0.6) == pytest.approx(30.6, rel=0.06)  # 1.7 x 18


def test_fig11b_closed_form_matches_shock_spectrum():
    # Independent check of the closed form: the SRS of a cycloidal-rise step of the
    # sampled pulse (formulas.srs), to its sampling accuracy.
    rho = np.array([0.1, 0.4, 0.6, 1.0, 1.5, 2.5])
    long = pulses.trapezoid(1.0, 0.06, 2.0, shape="cycloidal")
    srs = formulas.response_ratio(long, rho / 0.06)
    np.testing.assert_allclose(srs, dc.cycloidal_rise_ratio(rho), rtol=2e-3)


# --------------------------------------------------------------------------- Fig. 15 / Eq. 8b


@pytest.fixture(scope="module")
def chart():
    return dc.design_chart(naca1332.design_config(exact=False))


def test_fig15a_secondary_frequency(chart):
    # "duration ... 0.03 second. This corresponds to a full-wave frequency of 17 cycles
    # per second": rounded to whole cps (16.7).
    assert abs(chart.f_a - 17) <= 0.5


def test_fig15a_design_pulse_peak(chart):
    # "a peak airplane deceleration of 33 g's, being the sum of the magnitudes": exact.
    assert chart.config.pulse().peak / G == pytest.approx(33.0, rel=1e-6)


def test_fig15a_total_between_40_and_48(chart):
    # "Over the frequency range the maximum seat deceleration varies between 40 and 48
    # g's" (2-16 cps), read off Fig. 15a.  The Fig. 11b closed form sits 5 % above the
    # report's reading (test_fig11b_at_0_6), so 6 % at each end.
    total = chart.A_total / chart.g
    assert total.min() == pytest.approx(40, rel=0.06)
    assert total.max() == pytest.approx(48, rel=0.06)


def test_eq8b_worked_example():
    # "A seat designed for 28 g's would have to absorb about 900 foot-pounds ... 48 g's
    # ... 11 1/2 cycles per second": Eq. 8b (32/m form) with the stated inputs; "about"
    # 900, so 5 %.  The printed m/32 form would give ~36,000 ft-lb.
    f_d = 28 * M * G
    e = formulas.destruction_energy(f_d, 11.5, M, 48.0, 28.0) / dc.FT_LB
    assert e == pytest.approx(900, rel=0.05)


def test_eq8b_deformation_0_16_ft():
    # "a seat deformation of 0.16 foot beyond the elastic limit ... design holding force
    # F_d of 5600 pounds": E/F_d, printed to two digits (0.005 ft) plus the 3 % of "about
    # 900" above, so 0.01 ft.
    e = formulas.destruction_energy(28 * M * G, 11.5, M, 48.0, 28.0)
    assert abs(e / (28 * M * G) / FT - 0.16) <= 0.01
    assert 28 * 200 == 5600  # 28 g x 200 lb


def test_eq8b_with_seatopt_peak(chart):
    # The same 900 ft-lb with seatopt's own A_s(11.5 cps) instead of the quoted 48 g:
    # A_s is 3 % high (Fig. 11b reading), E scales with (A_s/A_sd)^2 - 1, so 15 %.
    i = int(np.argmin(np.abs(chart.f_curve - 11.5)))
    a_s = chart.A_total[i] / chart.g
    e = formulas.destruction_energy(28 * M * G, chart.f_curve[i], M, a_s, 28.0) / dc.FT_LB
    assert e == pytest.approx(900, rel=0.15)


def test_family_through_the_stated_points():
    # The Fig. 15b family is hypothetical; the one assumed must pass through "28 g's" at
    # "11 1/2 cycles per second" and make a "20 g's" seat need "about 3000 foot-pounds".
    cal = naca1332.calibrated_family()
    fam = dc.PowerFamily(28 * M * G, 11.5, cal["exponent"])
    assert fam(11.5) / (M * G) == pytest.approx(28, rel=1e-9)
    assert fam(cal["f_weak"]) / (M * G) == pytest.approx(20, rel=1e-6)
    cfg = naca1332.design_config(exact=False)
    res = dc.design_chart(cfg)
    e20 = np.interp(cal["f_weak"], res.f_curve, res.energy_curve) / dc.FT_LB
    assert e20 == pytest.approx(3000, rel=0.01)  # interpolation on the 0.05 cps grid


def test_shipped_config_matches_calibration():
    # problems/design-chart-transport-80.toml carries the exponent to two digits.
    cfg = dc.load(
        Path(__file__).resolve().parents[1] / "problems" / "design-chart-transport-80.toml"
    )
    assert cfg.family.exponent == pytest.approx(
        naca1332.calibrated_family()["exponent"], abs=0.006
    )
    assert cfg.primary.rise == pytest.approx(0.06)


# --------------------------------------------------------------------------- Fig. 28


def test_fig28_three_and_a_half_at_17_cps():
    # "This ratio attains a value of 3 1/2 when the seat natural frequency is 17 cycles
    # per second with an effective seat slack of 3 inches" read off Fig. 28; the pulse is
    # not stated: a step of the design pulse's 33 g (assumed), to 3 %.
    assert naca1332.slack_step_ratio(17, 3 * INCH, 33 * G) == pytest.approx(3.5, rel=0.03)


def test_fig28_simulated_step_matches_closed_form():
    # The exact simulator on a 0.1 ms rise to 33 g agrees with the closed form (a step);
    # the finite rise costs < 0.5 %.
    step = pulses.trapezoid(33 * G, 1e-4, 1.0)
    r = naca1332.slack_ratio(17.0, 3 * INCH, step)
    assert r == pytest.approx(float(naca1332.slack_step_ratio(17, 3 * INCH, 33 * G)), rel=5e-3)


def test_fig28_exceeds_twice_and_grows_with_frequency():
    # "the data of figure 28 show this ratio to increase well beyond this value [2] ...
    # increases with seat natural frequency".
    r = naca1332.slack_step_ratio(np.linspace(3, 20, 50), 3 * INCH, 33 * G)
    assert np.all(r > 2) and np.all(np.diff(r) > 0)


# --------------------------------------------------------------------------- claims table


def test_every_claim_has_a_cause_and_small_deviation(chart):
    claims = naca1332.stated_numbers(chart)
    assert len(claims) >= 25
    for c in claims:
        assert c.cause
        assert abs(c.deviation) < 0.15, c  # none farther than the A_s-driven energy row


# --------------------------------------------------------------------------- regeneration


def _read(path: Path) -> list[dict[str, str]]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def _same_csv(new: Path, old: Path) -> None:
    a, b = _read(new), _read(old)
    assert len(a) == len(b), new.name
    for ra, rb in zip(a, b, strict=True):
        assert ra.keys() == rb.keys(), new.name
        for k in ra:
            try:
                x, y = float(ra[k]), float(rb[k])
            except ValueError:
                assert ra[k] == rb[k], (new.name, k)
                continue
            # 6 significant digits are written; allow solver noise of 1e-4 relative.
            assert x == pytest.approx(y, rel=1e-4, abs=1e-6, nan_ok=True), (new.name, k)


FAST = ("fig06a", "fig06b", "fig07", "fig08", "fig11b", "fig13", "fig28")


def test_committed_reproduction_fast(tmp_path):
    # The cheap charts regenerate to the committed CSVs.
    naca1332.write_charts(tmp_path, only=FAST)
    for stem in FAST:
        _same_csv(tmp_path / f"{stem}.csv", REPORTS / f"{stem}.csv")


@pytest.mark.slow
def test_committed_reproduction_full(tmp_path):
    # `seatopt charts` regenerates every committed CSV and the README.
    naca1332.write_charts(tmp_path)
    committed = sorted(p.name for p in REPORTS.glob("*.csv"))
    assert committed == sorted(p.name for p in tmp_path.glob("*.csv"))
    for name in committed:
        _same_csv(tmp_path / name, REPORTS / name)
    assert (tmp_path / "README.md").read_text() == (REPORTS / "README.md").read_text()
