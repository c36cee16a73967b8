"""The numbers NACA Report 1332's text states, each beside what seatopt computes.

A :class:`Claim` is one stated number: where the report states it, its text, the value
seatopt computes (exact closed forms, the shock spectrum or the exact simulator, with the
report's g = 32 ft/s² and 200 lb passenger), and the cause of any gap — usually a chart
reading or the report's rounding.  :func:`stated_numbers` lists them all, figure by figure
(6a, 7, 8, 11b, 15a–b with Eq. 8b and Table I, 28); :func:`fig28_cases` sets Fig. 28's
3½ beside the pulses the report might have used, since it does not give its own.
These are the tables of ``reports/naca1332/README.md`` (:func:`.charts.write_charts`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..physics import pulses
from . import design_chart as dc
from . import formulas
from .values import (
    FT,
    FT_LB,
    INCH,
    MASS,
    G,
    calibrated_family,
    design_config,
    energy_ftlb,
    fig6a_bounds,
    primary_secondary_total,
    slack_ratio,
    slack_step_ratio,
)

__all__ = ["Claim", "stated_numbers", "fig28_cases"]

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Claim:
    """A number the report's text states, beside seatopt's value.

    Parameters
    ----------
    where : str
        The figure, equation or table it belongs to (``"Fig. 15b"``).
    quantity : str
        What the number is, in words.
    report : str
        The number as the report prints it (``"~900"``, ``"3½"``).
    seatopt : float
        seatopt's value, in ``unit``.
    unit : str
        The report's unit (g, cps, ft, ft/s, lb, ft-lb, s; empty for a ratio).
    expected : float
        The report's number as a float, the reference of :attr:`deviation`.
    cause : str
        Why seatopt's value differs (or why it agrees).
    """

    where: str
    quantity: str
    report: str
    seatopt: float
    unit: str
    expected: float
    cause: str

    @property
    def deviation(self) -> float:
        """Relative deviation of seatopt's value from the report's, (seatopt − report)/report."""
        return (self.seatopt - self.expected) / self.expected


def stated_numbers(chart: dc.DesignChart | None = None) -> list[Claim]:
    """Every number the report's text states, with seatopt's value and the cause of any gap.

    Parameters
    ----------
    chart : DesignChart, optional
        The worked example's design chart (:func:`design_config`); computed (without the
        exact part) if not given.

    Returns
    -------
    list of Claim
        The report's stated numbers in the order of its figures: 6a, 7, 8, 11b, 15a–b
        (with Eq. 8b and Table I), 28.
    """
    return (
        _claims_6a() + _claims_7() + _claims_8() + _claims_11b() + _claims_15(chart) + _claims_28()
    )


def _claims_6a() -> list[Claim]:
    b = fig6a_bounds()
    return [
        Claim(
            "Fig. 6a",
            "f_n/f_a below which A_s < A_a",
            "0.52",
            b["lower"],
            "",
            0.52,
            "chart reading; the exact undamped half-sine spectrum crosses 1 at 0.535",
        ),
        Claim(
            "Fig. 6a",
            'largest A_s/A_a ("nearly 1.8")',
            "~1.8",
            b["peak"],
            "",
            1.8,
            f"chart reading; exact maximum {b['peak']:.3f} at f_n/f_a = {b['peak_at']:.2f}",
        ),
        Claim(
            "Fig. 6a",
            'A_s/A_a at f_n/f_a = 5.0 (start of "about equal")',
            "~1 (5.0)",
            b["at_5"],
            "",
            1.0,
            "5.0 is a zone boundary, not a crossing: the exact ratio stays above 1 for "
            f"every f_n/f_a > 0.535; for f_n/f_a >= 5 it is at most {b['max_above_5']:.3f}",
        ),
    ]


def _claims_7() -> list[Claim]:
    def f7(a: float, x_ft: float) -> float:
        return float(formulas.natural_frequency_from_strength(a, x_ft * FT, g=G))

    cause = "the report rounds to whole cps; g = 32.174 ft/s² would add 0.27 %"
    return [
        Claim("Fig. 7", "f_n, 5 g seat, x_d = 1/12 ft", "7", f7(5, 1 / 12), "cps", 7.0, cause),
        Claim("Fig. 7", "f_n, 30 g seat, x_d = 1/12 ft", "17", f7(30, 1 / 12), "cps", 17.0, cause),
        Claim("Fig. 7", "f_n, 5 g seat, x_d = 1 ft", "2", f7(5, 1.0), "cps", 2.0, cause),
        Claim("Fig. 7", "f_n, 30 g seat, x_d = 1 ft", "5", f7(30, 1.0), "cps", 5.0, cause),
    ]


def _claims_8() -> list[Claim]:
    a = 10 * G
    t_long = math.pi * 120 * FT / (2 * a)  # Eq. 6a solved for t
    t_short = math.pi * 25 * FT / (2 * a)
    f_long, f_short = 0.5 / t_long, 0.5 / t_short
    r = formulas.half_sine_response_ratio
    return [
        Claim(
            "Fig. 8",
            "duration, 10 g half-sine, ΔV = 120 ft/s",
            "0.6",
            t_long,
            "s",
            0.6,
            "the report rounds (Eq. 6a gives 0.589 s)",
        ),
        Claim(
            "Fig. 8",
            "f_a of that pulse",
            "~0.8",
            f_long,
            "cps",
            0.8,
            '"about"; f_a = 1/(2t) = 0.849 cps',
        ),
        Claim(
            "Fig. 8",
            'peak of an 8 cps, 10 g seat in it ("normal", 10 g)',
            "10",
            10 * float(r(8 / f_long)),
            "g",
            10.0,
            f"normal zone (f_n/f_a = {8 / f_long:.1f}), where the exact ratio is "
            f"{float(r(8 / f_long)):.3f}, not 1",
        ),
        Claim(
            "Fig. 8",
            "duration, 10 g half-sine, ΔV = 25 ft/s",
            "0.12",
            t_short,
            "s",
            0.12,
            "the report rounds (Eq. 6a gives 0.123 s)",
        ),
        Claim("Fig. 8", "f_a of that pulse", "~4", f_short, "cps", 4.0, '"about"; f_a = 4.07 cps'),
        Claim(
            "Fig. 8",
            "ΔV of a 10 g half-sine of 0.12 s",
            "25",
            float(formulas.half_sine_delta_v(a, 0.12)) / FT,
            "ft/s",
            25.0,
            "the report rounds (Eq. 6a gives 24.4 ft/s)",
        ),
    ]


def _claims_11b() -> list[Claim]:
    rho = np.linspace(2.0, 40.0, 200001)
    above = float(np.max(dc.cycloidal_rise_ratio(rho)))
    at06 = float(dc.cycloidal_rise_ratio(0.6))
    return [
        Claim(
            "Fig. 11b",
            "A_s/A_a for small τ/T (τ/T = 0.01)",
            "2",
            float(dc.cycloidal_rise_ratio(0.01)),
            "",
            2.0,
            "exact (a step's ratio is 2)",
        ),
        Claim(
            "Fig. 11b",
            "largest A_s/A_a for τ/T > 2",
            "~1",
            above,
            "",
            1.0,
            f'"about the same"; exact maximum {above:.3f} just above τ/T = 2',
        ),
        Claim(
            "Fig. 11b",
            "A_s/A_a at τ/T = 0.06/0.10 = 0.6",
            "1.7",
            at06,
            "",
            1.7,
            "chart reading: 1 + sin(0.6π)/(0.6π·0.64) = 1.788 for the cycloidal rise",
        ),
        Claim(
            "Fig. 11b",
            "primary A_s, 18 g pulse, 10 cps seat",
            "30.6",
            18 * at06,
            "g",
            30.6,
            "follows from 1.788 instead of 1.7",
        ),
    ]


def _claims_15(chart: dc.DesignChart | None) -> list[Claim]:
    if chart is None:
        chart = dc.design_chart(design_config(exact=False))
    g = chart.g
    total = chart.A_total / g
    cal = calibrated_family()
    a115 = float(primary_secondary_total(11.5))
    e48 = energy_ftlb(28, 11.5, 48.0)
    f_d = 28 * MASS * G / dc.LBF
    pulse = chart.config.pulse()
    table = pulses.table_i("transport", 80, g=G)
    return [
        Claim(
            "Fig. 15a",
            "f_a of the 0.03 s secondary half-sine",
            "17",
            chart.f_a,
            "cps",
            17.0,
            "the report rounds 16.7",
        ),
        Claim(
            "Fig. 15a",
            "peak of the design pulse (18 + 15 g)",
            "33",
            pulse.peak / g,
            "g",
            33.0,
            "exact (secondary centred on the dwell)",
        ),
        Claim(
            "Fig. 15a",
            "least total A_s over f_n = 2–16 cps",
            "40",
            float(total.min()),
            "g",
            40.0,
            "chart reading; at 2 cps (the lower end)",
        ),
        Claim(
            "Fig. 15a",
            "largest total A_s over f_n = 2–16 cps",
            "48",
            float(total.max()),
            "g",
            48.0,
            "Fig. 11b ratio 5 % above the report's reading (1.79 vs 1.7 at "
            "τ/T = 0.6) lifts the primary curve at high f_n",
        ),
        Claim(
            "Fig. 15b",
            "A_s of the 28 g, 11½ cps seat",
            "~48",
            a115,
            "g",
            48.0,
            "as above; the report quotes the chart's top value",
        ),
        Claim(
            "Fig. 15b",
            "design strength F_d of the 28 g seat",
            "5600",
            f_d,
            "lb",
            5600.0,
            "28 × 200 lb; lb here = 200 lb × 28 × 32 ft/s² in standard lbf is 0.54 % less",
        ),
        Claim(
            "Eq. 8b",
            "E for 28 g, 11½ cps, A_s = 48 g (32/m form)",
            "~900",
            e48,
            "ft-lb",
            900.0,
            '"about"; the derived Eq. 8b gives 931 ft-lb with the report\'s slug',
        ),
        Claim(
            "Eq. 8b",
            "E for the 28 g seat with seatopt's A_s(11½ cps)",
            "~900",
            energy_ftlb(28, 11.5, a115),
            "ft-lb",
            900.0,
            "seatopt's A_s = 49.5 g (see above) instead of 48 g",
        ),
        Claim(
            "Fig. 15b",
            "deformation beyond x_d at 5600 lb for E = 931 ft-lb",
            "0.16",
            e48 * FT_LB / (28 * MASS * G) / FT,
            "ft",
            0.16,
            "E/F_d; 900/5600 = 0.161",
        ),
        Claim(
            "Fig. 15b",
            "E for the 20 g seat (calibrates the family)",
            "~3000",
            energy_ftlb(20, cal["f_weak"], float(primary_secondary_total(cal["f_weak"]))),
            "ft-lb",
            3000.0,
            f"by construction: the power law through 28 g at 11.5 cps with exponent "
            f"{cal['exponent']:.3f} puts the 20 g seat at {cal['f_weak']:.2f} cps; a "
            f"constant-x_d family would put it at {cal['const_xd_frequency']:.2f} cps and "
            f"need only {cal['const_xd_energy']:.0f} ft-lb",
        ),
        Claim(
            "Table I",
            "ΔV of the 80 ft/s transport pulse, τ = 0.08 s (table)",
            "80",
            table.delta_v / FT,
            "ft/s",
            80.0,
            "the table's headings are approximate",
        ),
        Claim(
            "Table I",
            "ΔV of the 80 ft/s transport pulse, τ = 0.06 s (text)",
            "80",
            pulse.delta_v / FT,
            "ft/s",
            80.0,
            "the text's τ = 0.06 s lengthens the dwell; base pulse alone 80.6 ft/s",
        ),
    ]


def _claims_28() -> list[Claim]:
    s = 3 * INCH
    f = 17.0
    return [
        Claim(
            "Fig. 28",
            "A_s/A_a, 17 cps, 3 in slack, step of 33 g (assumed)",
            "3½",
            float(slack_step_ratio(f, s, 33 * G)),
            "",
            3.5,
            "the report does not give its pulse; a step of the design pulse's 33 g gives "
            "3.53 (see the Fig. 28 notes for other pulses)",
        ),
    ]



def fig28_cases() -> list[dict[str, Any]]:
    """Fig. 28 at 17 cps with 3 in of slack, for pulses the report might have used.

    Returns
    -------
    list of dict
        One row per pulse: ``pulse`` (its description), ``ratio`` (A_s,max/A_a,max) and
        ``method`` (``"closed form"``, :func:`slack_step_ratio`, or ``"simulate"``,
        :func:`slack_ratio`); the last row is the step amplitude that gives exactly 3½.
    """
    s = 3 * INCH
    base = pulses.trapezoid(18 * G, 0.06, 0.08, shape="cycloidal")
    design = pulses.composite(base, pulses.half_sine(15 * G, 0.03, 0.085))
    out = []
    for amp in (10, 18, 33):
        out.append(
            {
                "pulse": f"step {amp} g (instant rise, long dwell)",
                "ratio": float(slack_step_ratio(17.0, s, amp * G)),
                "method": "closed form",
            }
        )
    step = pulses.trapezoid(33 * G, 1e-4, 1.0)
    out.append(
        {
            "pulse": "step 33 g, simulated (rise 0.1 ms)",
            "ratio": slack_ratio(17.0, s, step),
            "method": "simulate",
        }
    )
    out.append(
        {
            "pulse": "18 g, cycloidal rise 0.06 s, long dwell",
            "ratio": slack_ratio(17.0, s, pulses.trapezoid(18 * G, 0.06, 1.0, shape="cycloidal")),
            "method": "simulate",
        }
    )
    out.append(
        {
            "pulse": "design pulse 18 + 15 g (τ = 0.06 s, secondary centred)",
            "ratio": slack_ratio(17.0, s, design),
            "method": "simulate",
        }
    )
    out.append(
        {
            "pulse": "Table I transport 80 (τ = 0.08 s linear, secondary centred)",
            "ratio": slack_ratio(17.0, s, pulses.table_i("transport", 80, g=G)),
            "method": "simulate",
        }
    )
    a_star = 2 * (_TWO_PI * 17) ** 2 * s / (2.5**2 - 1) / G
    out.append(
        {"pulse": f"step of {a_star:.1f} g: exactly 3.5", "ratio": 3.5, "method": "closed form"}
    )
    return out

