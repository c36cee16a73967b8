"""Strength–frequency families from static test data, alone and in a sizing problem."""

import casadi as ca
import numpy as np
import pytest

from seatopt import pulses, seats
from seatopt.physics.family import StrengthFamily
from seatopt.physics.simulate import simulate
from seatopt.sizing import Axis, LoadCase, Sizing, Var, solve

M, G = 90.718474, 9.80665
F_TESTED = np.array([4.0, 6.0, 9.0, 12.0, 16.0, 21.0, 28.0])
# The report's family through its two stated seats, as a power law (see docs/naca1332.md):
# strength 28 g at 11.5 Hz, growing as f^0.635 — "measured" here at seven frequencies.
S_TESTED = 28 * G * M * (F_TESTED / 11.5) ** 0.635


def test_spline_passes_through_the_tests_and_is_one_definition():
    """CasADi's B-spline interpolant passes through every tabulated point; the float and
    the symbolic evaluations agree everywhere (one definition); between points a smooth
    power law is followed to 1 % (a cubic through seven points of f^0.635)."""
    fam = StrengthFamily(F_TESTED, S_TESTED)
    for f, s in zip(F_TESTED, S_TESTED, strict=True):
        assert fam(f) == pytest.approx(s, rel=1e-9)
    x = ca.SX.sym("f")
    sym = ca.Function("fam", [x], [fam(x)])
    for f in np.linspace(4.0, 28.0, 37):
        assert float(sym(f)) == pytest.approx(fam(f), rel=1e-12)
        assert fam(f) == pytest.approx(28 * G * M * (f / 11.5) ** 0.635, rel=1e-2)


@pytest.mark.parametrize(
    "f, s, message",
    [
        ([4.0, 6.0, 9.0], [1.0, 2.0, 3.0], "at least 4"),
        ([4.0, 6.0, 6.0, 9.0], [1.0, 2.0, 3.0, 4.0], "strictly increasing"),
        ([4.0, 6.0, 8.0, 9.0], [1.0, -2.0, 3.0, 4.0], "positive"),
        ([4.0, 6.0, 8.0, np.nan], [1.0, 2.0, 3.0, 4.0], "finite"),
    ],
)
def test_bad_family(f, s, message):
    with pytest.raises(ValueError, match=message):
        StrengthFamily(np.array(f), np.array(s))


def test_design_range_must_stay_inside_the_tested_one():
    fam = StrengthFamily(F_TESTED, S_TESTED)
    with pytest.raises(ValueError, match="not extrapolated"):
        Axis(
            "longitudinal",
            "elastic-plastic",
            {"natural_frequency": Var(3.0, 20.0)},
            stroke_limit=0.3048,
            family=fam,
        )


def test_least_peak_within_a_family_is_where_the_stroke_just_fits():
    """Within the family, strength rises with the frequency, so the least peak with 1 ft
    of stroke in the 80 ft/s transport pulse is the least frequency whose exact stroke
    fits (the stroke falls as the seat gets stronger).  Independent reference: bisection
    of exact simulations on that frequency, to 1e-4 Hz.  The solver's verified optimum
    must lie within 0.5 % of it in peak g (the verification tolerance) and report the
    family's strength at its frequency."""
    fam = StrengthFamily(F_TESTED, S_TESTED)
    pulse = pulses.table_i("transport", 80)

    def stroke(f):
        seat = seats.ElasticPlastic(
            stiffness=seats.stiffness_from_frequency(f, M), strength=fam(f)
        )
        return simulate(seat, pulse, mass=M)

    lo, hi = 4.0, 28.0
    assert stroke(lo).max_stroke > 0.3048 > stroke(hi).max_stroke
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stroke(mid).max_stroke > 0.3048 else (lo, mid)
    reference = stroke(hi).peak_g
    axis = Axis(
        "longitudinal",
        "elastic-plastic",
        {"natural_frequency": Var(4.0, 28.0)},
        stroke_limit=0.3048,
        family=fam,
    )
    problem = Sizing(axes=(axis,), load_cases=(LoadCase("t80", "longitudinal", pulse),), mass=M)
    result = solve(problem)
    assert result.status == "optimal" and result.verified
    assert result.objective["value"] == pytest.approx(reference, rel=5e-3)
    d = result.design["longitudinal"]
    assert d["strength"] == pytest.approx(fam(d["natural_frequency"]), rel=1e-12)


_FILE = """
[occupant]
mass = "200 lb"
[axes.longitudinal]
law = "elastic-plastic"
natural_frequency = {{ min = "5 Hz", max = "25 Hz" }}
stroke_limit = "1 ft"
[axes.longitudinal.family]
{family}
[[load_cases]]
name = "t80"
axis = "longitudinal"
pulse = {{ kind = "table_i", category = "transport", delta_v = "80 ft/s" }}
"""


def test_family_in_a_problem_file_from_lists_or_csv(tmp_path):
    """The same family given as lists (strength in g of the occupant) and as a CSV with
    units in its header builds the same spline."""
    from seatopt.problem import build_sizing, load_sizing

    lists = tmp_path / "lists.toml"
    lists.write_text(
        _FILE.format(
            family='natural_frequency = ["4 Hz", "8 Hz", "14 Hz", "28 Hz"]\n'
            'strength = ["15 g", "22 g", "31 g", "48 g"]'
        )
    )
    (tmp_path / "family.csv").write_text(
        "natural frequency (Hz),strength (N)\n"
        + "\n".join(f"{f},{a * G * M}" for f, a in ((4, 15), (8, 22), (14, 31), (28, 48)))
    )
    table = tmp_path / "csv.toml"
    table.write_text(_FILE.format(family='csv = "family.csv"'))
    a = build_sizing(load_sizing(lists)).axes[0].family
    b = build_sizing(load_sizing(table)).axes[0].family
    for f in (4.0, 10.0, 20.0):
        assert a(f) == pytest.approx(b(f), rel=1e-9)
    assert a(8.0) == pytest.approx(22 * G * M, rel=1e-9)


def test_family_errors_name_the_file_and_key(tmp_path):
    from seatopt.problem import ProblemError, load_sizing

    bad = tmp_path / "bad.toml"
    bad.write_text(_FILE.format(family='natural_frequency = ["4 Hz", "8 Hz"]\nstrength = ["1 g"]'))
    with pytest.raises(ProblemError, match=r"bad.toml.*axes.longitudinal.family.*one length"):
        load_sizing(bad)
