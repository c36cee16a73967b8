"""NACA Report 1332 (Pinkel & Rosenberg 1956) reproduced: its charts and its stated numbers.

:func:`write_charts` regenerates the report's analytical figures — 6a, 6b, 7, 8, 9, 11b,
12, 13, 15a, 15b, 17 and 28 — each as a PNG and the CSV of its data, plus
``README.md``: every number the report's text states beside what seatopt computes
(:func:`stated_numbers`), with the deviation and its cause.

Units: the report's — g's, cps, ft, lb, ft-lb — with **g = 32 ft/s²**
(:data:`seatopt.units.G_REPORT`), the value the report's equations use.  Computations are
in SI inside (200 lb = 90.718 kg); energies are converted with 1 ft-lbf = 1.35582 J, so an
Eq. 8b energy is 32/32.174 = 0.54 % below the report's own arithmetic, whose slug is
32 lb rather than 32.174 lb.
"""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from scipy.optimize import brentq, minimize_scalar  # noqa: E402

from ..files import save_figure  # noqa: E402
from ..physics import pulses, seats  # noqa: E402
from ..physics.simulate import simulate  # noqa: E402
from ..physics.units import G_REPORT  # noqa: E402
from . import design_chart as dc  # noqa: E402
from . import formulas  # noqa: E402

__all__ = [
    "G",
    "MASS",
    "Claim",
    "CHARTS",
    "fig6a_bounds",
    "slack_step_ratio",
    "slack_ratio",
    "calibrated_family",
    "design_config",
    "stated_numbers",
    "write_charts",
]

G = G_REPORT
"""The report's g, 32 ft/s² (m/s²)."""

MASS = 200 * 0.45359237
"""The report's passenger, 200 lb (kg)."""

FT = 0.3048
INCH = 0.0254
FT_LB = dc.FT_LB
_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- numbers


def fig6a_bounds() -> dict[str, float]:
    """Characteristic values of the half-sine response ratio, Fig. 6a.

    Returns
    -------
    dict
        ``lower``: f_n/f_a where A_s/A_a first reaches 1; ``peak`` and ``peak_at``: the
        maximum ratio and where it occurs; ``at_5``: the ratio at f_n/f_a = 5;
        ``max_above_5``: its largest value for f_n/f_a ≥ 5 (the report's "normal" zone).
    """
    ratio = formulas.half_sine_response_ratio
    lower = brentq(lambda r: ratio(r) - 1.0, 0.2, 1.0, xtol=1e-12)
    best = minimize_scalar(
        lambda r: -ratio(r), bounds=(1.0, 2.5), method="bounded", options={"xatol": 1e-9}
    )
    r = np.linspace(5.0, 60.0, 20001)
    return dict(
        lower=float(lower),
        peak=float(-best.fun),
        peak_at=float(best.x),
        at_5=float(ratio(5.0)),
        max_above_5=float(np.max(ratio(r))),
    )


def slack_step_ratio(f_n: Any, slack: float, amplitude: float) -> np.ndarray:
    """Peak ratio of a linear seat with slack s in a step of deceleration A (Fig. 28).

    The occupant crosses the slack with relative velocity v = √(2As) and meets the seat
    spring (ω = 2π f_n) under the constant load A, so y = A/ω²(1 − cos ωt) + (v/ω) sin ωt
    and A_s/A_a = 1 + √(1 + 2ω²s/A).  Without slack it is 2, the step's ratio.
    """
    w = _TWO_PI * np.asarray(f_n, dtype=float)
    return 1.0 + np.sqrt(1.0 + 2.0 * w * w * slack / amplitude)


def slack_ratio(f_n: float, slack: float, pulse: pulses.Pulse) -> float:
    """Simulated A_s,max/A_a,max of an elastic seat with slack (exact simulator, Fig. 28)."""
    k = seats.stiffness_from_frequency(f_n, MASS)
    tr = simulate(seats.Elastic(stiffness=k, slack=slack), pulse, mass=MASS, g=G)
    return tr.peak / pulse.peak


def _primary_secondary_total(f_n: Any, rise: float = 0.06) -> np.ndarray:
    """The report's Fig. 15a total (18 g primary, 15 g × 0.03 s secondary), in g."""
    f = np.asarray(f_n, dtype=float)
    return 18.0 * dc.cycloidal_rise_ratio(rise * f) + 15.0 * formulas.half_sine_response_ratio(
        f / formulas.half_sine_frequency(0.03)
    )


def _energy_ftlb(a_sd: float, f_n: float, a_s: float) -> float:
    """Eq. 8b (derived form) for a strength of ``a_sd`` g, ft-lb."""
    f_d = a_sd * MASS * G
    return float(formulas.destruction_energy(f_d, f_n, MASS, a_s, a_sd)) / FT_LB


def calibrated_family(
    point: tuple[float, float] = (11.5, 28.0), energy: float = 3000.0, weak: float = 20.0
) -> dict[str, float]:
    """The power-law strength–frequency family through the report's two stated points.

    Fig. 15b's family is "purely hypothetical".  The text gives a 28 g seat at 11½ cps,
    and says a 20 g seat must absorb about 3000 ft-lb.  With the report's own A_s(f_n)
    (Figs. 11b + 6a, summed), the 20 g seat's frequency f₂₀ solves
    E(20 g, f₂₀, A_s(f₂₀)) = 3000 ft-lb (Eq. 8b); the power law
    A_s,d = 28 g·(f_n/11.5)ⁿ through both points has n = ln(28/20)/ln(11.5/f₂₀).

    Returns
    -------
    dict
        ``f_weak`` (Hz), ``exponent`` n, and for comparison ``const_xd_energy``: the energy
        of a 20 g seat in the constant-design-distortion family (f_n ∝ √A_s,d, the other
        natural guess) through the 28 g point.
    """
    f0, a0 = point

    def gap(f: float) -> float:
        return _energy_ftlb(weak, f, float(_primary_secondary_total(f))) - energy

    f_weak = brentq(gap, 2.0, f0, xtol=1e-10)
    f_xd = f0 * math.sqrt(weak / a0)
    return dict(
        f_weak=float(f_weak),
        exponent=math.log(a0 / weak) / math.log(f0 / f_weak),
        const_xd_frequency=f_xd,
        const_xd_energy=_energy_ftlb(weak, f_xd, float(_primary_secondary_total(f_xd))),
    )


def design_config(exponent: float | None = None, exact: bool = True) -> dc.DesignConfig:
    """The design chart of the report's worked example (Table I transport 80 ft/s, τ = 0.06 s)."""
    n = calibrated_family()["exponent"] if exponent is None else exponent
    return dc.from_dict(
        {
            "title": "NACA Report 1332, Fig. 15: transport 80 ft/s pulse, τ = 0.06 s",
            "g": "32 ft/s^2",
            "occupant": {"mass": "200 lb"},
            "primary": {"peak": "18 g", "rise": "0.06 s", "duration": "0.20 s"},
            "secondary": {"peak": "15 g", "duration": "0.03 s"},
            "frequencies": {"min": "2 Hz", "max": "16 Hz", "count": 15},
            "family": {"kind": "power", "strength": "28 g", "frequency": "11.5 Hz", "exponent": n},
            "exact": {"enabled": exact},
        },
        source="naca1332.design_config",
    )


@dataclass(frozen=True)
class Claim:
    """A number the report's text states, beside seatopt's value."""

    where: str
    quantity: str
    report: str
    seatopt: float
    unit: str
    expected: float
    cause: str

    @property
    def deviation(self) -> float:
        """(seatopt − report)/report."""
        return (self.seatopt - self.expected) / self.expected


def stated_numbers(chart: dc.DesignChart | None = None) -> list[Claim]:
    """Every number the report's text states, with seatopt's value and the cause of any gap.

    Parameters
    ----------
    chart : DesignChart, optional
        The worked example's design chart (:func:`design_config`); computed (without the
        exact part) if not given.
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
    a115 = float(_primary_secondary_total(11.5))
    e48 = _energy_ftlb(28, 11.5, 48.0)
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
            _energy_ftlb(28, 11.5, a115),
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
            _energy_ftlb(20, cal["f_weak"], float(_primary_secondary_total(cal["f_weak"]))),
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


# --------------------------------------------------------------------------- figures


@dataclass(frozen=True)
class _Chart:
    fig: Figure
    rows: list[dict[str, Any]]


def _finish(fig: Figure, ax_list) -> Figure:
    for ax in ax_list:
        ax.grid(True, alpha=0.3)
    return fig


def chart_6a() -> _Chart:
    """Fig. 6a: A_s/A_a of a half-sine pulse against f_n/f_a (exact undamped closed form)."""
    r = np.linspace(0.02, 8.0, 800)
    ratio = np.asarray(formulas.half_sine_response_ratio(r))
    b = fig6a_bounds()
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    ax.plot(r, ratio, "k", lw=2, label="half-sine pulse, undamped seat")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.axvspan(0, b["lower"], color="C0", alpha=0.1, label="attenuated (A_s < A_a)")
    ax.axvspan(b["lower"], 5.0, color="C3", alpha=0.08, label="amplified")
    ax.axvspan(5.0, 8.0, color="C2", alpha=0.08, label="normal (report: above 5)")
    ax.plot(b["peak_at"], b["peak"], "C3o")
    ax.annotate(
        f"max {b['peak']:.2f} at {b['peak_at']:.2f}\n(report: nearly 1.8)",
        (b["peak_at"], b["peak"]),
        (2.4, 1.9),
        fontsize=9,
        arrowprops=dict(arrowstyle="->"),
    )
    ax.annotate(
        f"A_s = A_a at {b['lower']:.3f}\n(report: 0.52)",
        (b["lower"], 1.0),
        (0.9, 0.35),
        fontsize=9,
        arrowprops=dict(arrowstyle="->"),
    )
    ax.set(
        xlim=(0, 8),
        ylim=(0, 2.1),
        xlabel="frequency ratio $f_n/f_a$",
        ylabel="$A_{s,max}/A_{a,max}$",
        title="Fig. 6a: ratio of maximum seat to maximum airplane deceleration",
    )
    ax.legend(loc="lower right", fontsize=9)
    rows = [{"f_n_over_f_a": x, "A_s_over_A_a": y} for x, y in zip(r, ratio, strict=True)]
    return _Chart(_finish(fig, [ax]), rows)


_LEVELS_UP = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75)
_LEVELS_DOWN = (1.75, 1.6, 1.25)


def _contours() -> list[tuple[str, float, float]]:
    """(branch, A_s/A_a, f_n/f_a) of the lines of constant ratio in Figs. 6b, 8, 15a."""
    ratio = formulas.half_sine_response_ratio
    peak_at = fig6a_bounds()["peak_at"]
    out = [("rising", c, brentq(lambda r, c=c: ratio(r) - c, 0.01, peak_at)) for c in _LEVELS_UP]
    out += [
        ("falling", c, brentq(lambda r, c=c: ratio(r) - c, peak_at, 5.0)) for c in _LEVELS_DOWN
    ]
    out.append(("normal", 1.0, 5.0))
    return out


def _wedges(ax, x_max: float, y_max: float | None = None) -> list[dict[str, Any]]:
    """Draw the zones and constant-ratio lines of Fig. 6b on ``ax`` (f_n abscissa)."""
    y_max = x_max if y_max is None else y_max
    lower = fig6a_bounds()["lower"]
    fn = np.array([0.0, x_max])
    ax.fill_between(fn, fn / lower, 10 * y_max, color="C0", alpha=0.10, lw=0)
    ax.fill_between(fn, fn / 5.0, fn / lower, color="C3", alpha=0.08, lw=0)
    ax.fill_between(fn, 0, fn / 5.0, color="C2", alpha=0.10, lw=0)
    rows = []
    for branch, c, r in _contours():
        style = {"rising": "-", "falling": "--", "normal": ":"}[branch]
        ax.plot(fn, fn / r, "k", ls=style, lw=0.9)
        x = 0.92 * min(x_max, y_max * r)
        text = "$f_n/f_a$ = 5" if branch == "normal" else f"{c:g}"
        ax.text(
            x,
            x / r,
            text,
            fontsize=7,
            ha="center",
            va="bottom",
            bbox=dict(fc="white", ec="none", pad=0.5),
        )
        rows.append({"branch": branch, "A_s_over_A_a": c, "f_n_over_f_a": r})
    ax.text(0.05 * x_max, 0.85 * y_max, "attenuated", color="C0", fontsize=10)
    ax.text(0.45 * x_max, 0.38 * x_max, "amplified", color="C3", fontsize=10)
    ax.text(0.75 * x_max, 0.06 * x_max, "normal", color="C2", fontsize=10)
    return rows


def chart_6b() -> _Chart:
    """Fig. 6b: zones of attenuated, amplified and normal response in the f_n–f_a plane."""
    fig, ax = plt.subplots(figsize=(7, 6.5), constrained_layout=True)
    rows = _wedges(ax, 20.0)
    ax.set(
        xlim=(0, 20),
        ylim=(0, 20),
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="airplane deceleration frequency $f_a$ (cps)",
        title="Fig. 6b: lines of constant $A_s/A_a$ (half-sine pulse)\n"
        "solid: rising branch, dashed: falling branch, dotted: $f_n/f_a$ = 5",
    )
    return _Chart(_finish(fig, [ax]), rows)


def chart_7() -> _Chart:
    """Fig. 7: f_n = (1/2π)√(32 A_s,d/x_d) (Eq. 5) against x_d for 5–30 g seats."""
    x_ft = np.geomspace(1 / 48, 1.5, 200)
    fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
    rows: list[dict[str, Any]] = []
    for a in (5, 10, 15, 20, 25, 30):
        f = np.asarray(formulas.natural_frequency_from_strength(a, x_ft * FT, g=G))
        ax.plot(x_ft * 12, f, label=f"{a} g seat")
        rows += [
            {"strength_g": a, "x_d_ft": x, "f_n_cps": y} for x, y in zip(x_ft, f, strict=True)
        ]
    for x in (1, 12):
        ax.axvline(x, color="0.5", ls=":", lw=1)
    ax.set(
        xscale="log",
        yscale="log",
        xlabel="design distortion $x_d$ (in)",
        ylabel="seat natural frequency $f_n$ (cps)",
        title="Fig. 7: natural frequency against design distortion (Eq. 5, g = 32 ft/s², 200 lb)",
    )
    ax.set_xticks([0.25, 0.5, 1, 2, 4, 6, 12, 18])
    ax.set_xticklabels(["1/4", "1/2", "1", "2", "4", "6", "12", "18"])
    ax.set_yticks([1, 2, 3, 5, 7, 10, 17, 20, 30, 50])
    ax.set_yticklabels(["1", "2", "3", "5", "7", "10", "17", "20", "30", "50"])
    ax.legend(fontsize=9)
    return _Chart(_finish(fig, [ax]), rows)


def chart_8() -> _Chart:
    """Fig. 8: Fig. 6b beside ΔV = A_a/(π f_a) (Eq. 6b), with the pulse duration t = 1/(2f_a)."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 6), sharey=True, constrained_layout=True)
    _wedges(left, 10.0)
    left.plot([8, 8], [0.849, 4.07], "ko", ms=5)
    left.annotate(
        "8 cps seat,\n0.85 cps pulse: normal",
        (8, 0.849),
        (4.5, 0.3),
        fontsize=8,
        arrowprops=dict(arrowstyle="->"),
    )
    left.annotate(
        "8 cps seat,\n4.1 cps pulse: amplified",
        (8, 4.07),
        (3.6, 6.2),
        fontsize=8,
        arrowprops=dict(arrowstyle="->"),
    )
    left.set(
        xlim=(0, 10),
        ylim=(0.25, 10),
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="airplane deceleration frequency $f_a$ (cps)",
        title="Seat response (Fig. 6b)",
    )
    a_g = np.linspace(0, 40, 81)
    rows = []
    for dv in (25, 50, 80, 120, 180):
        fa = a_g * G / (math.pi * dv * FT)
        right.plot(a_g, fa, label=f"ΔV = {dv} ft/s")
        rows += [
            {"delta_v_ftps": dv, "A_a_g": a, "f_a_cps": f} for a, f in zip(a_g, fa, strict=True)
        ]
    right.plot([10, 10], [0.849, 4.07], "ko", ms=5)
    right.set(
        xlim=(0, 40),
        xlabel="airplane deceleration amplitude $A_a$ (g)",
        title="Velocity change of a half-sine pulse (Eq. 6b, g = 32 ft/s²)",
    )
    right.legend(fontsize=8, loc="upper left")
    sec = right.secondary_yaxis("right", functions=(_duration, _duration))
    sec.set_ylabel("pulse duration t = 1/(2 $f_a$) (s)")
    sec.set_yticks([0.05, 0.06, 0.08, 0.1, 0.12, 0.15, 0.2, 0.3, 0.6])
    fig.suptitle("Fig. 8: seat response, half-sine pulse", fontsize=12)
    return _Chart(_finish(fig, [left, right]), rows)


def _duration(f: np.ndarray) -> np.ndarray:
    return 0.5 / np.maximum(np.asarray(f, dtype=float), 1e-3)


def chart_9() -> _Chart:
    """Fig. 9: an 8 cps seat in 10 g half-sines of ΔV = 25 ft/s (short) and 120 ft/s (long)."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), constrained_layout=True)
    rows = []
    k = seats.stiffness_from_frequency(8.0, MASS)
    for ax, dv, name in zip(axes, (25, 120), ("(a) short pulse", "(b) long pulse"), strict=True):
        width = math.pi * dv * FT / (2 * 10 * G)
        p = pulses.HalfSine(10 * G, width)
        tr = simulate(
            seats.Elastic(stiffness=k), p, mass=MASS, g=G, t_end=width + 0.1, dt_out=width / 400
        )
        ax.plot(tr.t, tr.floor / G, "0.4", lw=1.5, label="airplane (floor)")
        ax.plot(tr.t, tr.occupant / G, "C3", lw=1.8, label="seat (passenger)")
        ax.plot(tr.peak_time, tr.peak_g, "C3o", label=f"seat peak {tr.peak_g:.1f} g")
        ax.set(
            xlabel="time (s)",
            ylabel="deceleration (g)",
            title=f"{name}: 10 g, {width:.3f} s, ΔV = {dv} ft/s, $f_n$ = 8 cps",
        )
        ax.legend(fontsize=8)
        rows += [
            {"case": name, "t_s": t, "floor_g": a / G, "seat_g": s / G}
            for t, a, s in zip(tr.t, tr.floor, tr.occupant, strict=True)
        ]
    fig.suptitle("Fig. 9: effect of airplane deceleration frequency on seat deceleration")
    return _Chart(_finish(fig, axes), rows)


def chart_11b() -> _Chart:
    """Fig. 11b: A_s/A_a against τ/T for a cycloidal rise and a long dwell."""
    rho = np.linspace(0.005, 4.0, 800)
    ratio = np.asarray(dc.cycloidal_rise_ratio(rho))
    check_rho = np.array([0.1, 0.3, 0.6, 1.0, 1.5, 2.0, 2.5, 3.0])
    long = pulses.trapezoid(1.0, 0.06, 2.0, shape="cycloidal")
    check = np.asarray(formulas.response_ratio(long, check_rho / 0.06))
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    ax.plot(rho, ratio, "k", lw=2, label="closed form 1 + |sin πρ|/(πρ|1 − ρ²|)")
    ax.plot(check_rho, check, "C3o", label="shock spectrum of the pulse (formulas.srs)")
    ax.plot([0.6], [1.7], "C0s", label="report's reading at τ/T = 0.6: 1.7")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set(
        xlim=(0, 4),
        ylim=(0, 2.2),
        xlabel="rise time / natural period, τ/T",
        ylabel="$A_{s,max}/A_{a,max}$",
        title="Fig. 11b: cycloidal rise followed by a long dwell",
    )
    ax.legend(fontsize=9)
    rows = [{"tau_over_T": x, "A_s_over_A_a": y} for x, y in zip(rho, ratio, strict=True)]
    return _Chart(_finish(fig, [ax]), rows)


def chart_12() -> _Chart:
    """Fig. 12: energy for seat failure, read on a time history (Eqs. 7–8a)."""
    pulse = pulses.trapezoid(18 * G, 0.06, 0.3, shape="cycloidal")
    f_n, a_sd = 11.5, 28.0
    k = seats.stiffness_from_frequency(f_n, MASS)
    opts = dict(mass=MASS, g=G, t_end=0.2, dt_out=2e-4)
    el = simulate(seats.Elastic(stiffness=k), pulse, **opts)
    ep = simulate(seats.ElasticPlastic(stiffness=k, strength=a_sd * MASS * G), pulse, **opts)
    x_d = a_sd * MASS * G / k
    e_8a = float(formulas.destruction_energy_8a(k, el.max_stroke, x_d)) / FT_LB
    fig, (top, bot) = plt.subplots(2, 1, figsize=(8, 7.5), sharex=True, constrained_layout=True)
    top.plot(el.t, el.floor / G, "0.4", lw=1.5, label="airplane: 18 g, cycloidal rise 0.06 s")
    top.plot(el.t, el.occupant / G, "C3", lw=1.8, label=f"elastic seat, {f_n} cps")
    top.plot(ep.t, ep.occupant / G, "C0", lw=1.5, label=f"elastic–plastic seat, {a_sd:g} g")
    top.axhline(el.peak_g, color="C3", ls=":", lw=1)
    top.axhline(a_sd, color="C0", ls="--", lw=1)
    top.text(0.16, el.peak_g + 0.5, f"$A_s$ = {el.peak_g:.1f} g", color="C3")
    top.text(0.16, a_sd - 2.2, f"$A_{{s,d}}$ = {a_sd:g} g", color="C0")
    top.set(ylabel="deceleration (g)", ylim=(0, 36), title="Fig. 12: energy for seat failure")
    top.legend(fontsize=8, loc="lower right")
    el_beyond = np.where(el.x > x_d, 0.5 * k * (el.x**2 - x_d**2), 0.0) / FT_LB
    bot.plot(el.t, el_beyond, "C3", label="elastic seat: ½k(x² − x_d²), Eq. 8a at its peak")
    bot.plot(ep.t, ep.plastic / FT_LB, "C0", label="elastic–plastic seat: work beyond x_d")
    bot.axhline(e_8a, color="C3", ls=":", lw=1)
    bot.text(0.005, e_8a + 3, f"Eq. 8a: E = {e_8a:.0f} ft-lb", color="C3")
    bot.set(xlabel="time (s)", ylabel="energy beyond elastic limit (ft-lb)")
    bot.legend(fontsize=8, loc="center right")
    rows = [
        {"t_s": t, "floor_g": a / G, "elastic_seat_g": s / G, "elastic_beyond_ftlb": e}
        for t, a, s, e in zip(el.t, el.floor, el.occupant, el_beyond, strict=True)
    ]
    return _Chart(_finish(fig, [top, bot]), rows)


def chart_13() -> _Chart:
    """Fig. 13: E of Eq. 8b against f_n for seat strengths F_d, and against A_s/A_s,d."""
    f = np.linspace(2, 20, 181)
    ratio = 48 / 28
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    rows = []
    for lb in (1000, 2000, 3000, 4000, 5600, 8000):
        a_sd = lb / 200
        e = np.asarray([_energy_ftlb(a_sd, x, ratio * a_sd) for x in f])
        left.semilogy(f, e, label=f"$F_d$ = {lb} lb ({a_sd:g} g)")
        rows += [
            {"F_d_lb": lb, "f_n_cps": x, "A_s_over_A_sd": ratio, "E_ftlb": y}
            for x, y in zip(f, e, strict=True)
        ]
    left.plot(11.5, _energy_ftlb(28, 11.5, 48), "ko")
    left.annotate(
        "28 g, 11½ cps, 48 g:\n931 ft-lb (report: about 900)",
        (11.5, 931),
        (12.5, 3000),
        fontsize=8,
        arrowprops=dict(arrowstyle="->"),
    )
    left.set(
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="E (ft-lb)",
        title=f"$A_s/A_{{s,d}}$ = 48/28 = {ratio:.3f}",
        xlim=(2, 20),
    )
    left.legend(fontsize=8)
    q = np.linspace(1.0, 2.5, 151)
    for fn in (5, 8, 11.5, 16):
        e = np.asarray([_energy_ftlb(28, fn, x * 28) for x in q])
        right.plot(q, e, label=f"$f_n$ = {fn:g} cps")
    right.set(
        xlabel="$A_s/A_{s,d}$",
        ylabel="E (ft-lb)",
        title="$F_d$ = 5600 lb (28 g)",
        xlim=(1, 2.5),
        ylim=(0, 12000),
    )
    right.legend(fontsize=8)
    fig.suptitle("Fig. 13: energy for seat destruction, Eq. 8b (32/m form), 200 lb passenger")
    return _Chart(_finish(fig, [left, right]), rows)


def chart_15a(res: dc.DesignChart) -> _Chart:
    """Fig. 15a: the secondary's f_a line on Fig. 6b (upper) and A_s against f_n (lower)."""
    g = res.g
    fig, (top, bot) = plt.subplots(
        2,
        1,
        figsize=(8, 9),
        sharex=True,
        constrained_layout=True,
        gridspec_kw={"height_ratios": [1, 1.2]},
    )
    _wedges(top, 16.0, 40.0)
    top.axhline(res.f_a, color="C1", lw=2)
    top.text(
        2.3,
        res.f_a + 0.6,
        f"secondary pulse: $f_a$ = {res.f_a:.1f} cps (0.03 s)",
        color="C1",
        fontsize=9,
    )
    top.set(
        xlim=(2, 16),
        ylim=(0, 40),
        ylabel="$f_a$ (cps)",
        title="Fig. 15a: determination of maximum seat deceleration",
    )
    bot.plot(res.f_curve, res.A_primary / g, "C0", label="primary: 18 g, τ = 0.06 s (Fig. 11b)")
    bot.plot(res.f_curve, res.A_secondary / g, "C1", label="secondary: 15 g, 0.03 s (Fig. 6a)")
    bot.plot(res.f_curve, res.A_total / g, "k", lw=2, label="sum (report's design value)")
    if np.any(np.isfinite(res.A_exact)):
        bot.plot(
            res.f_n, res.A_exact / g, "C3o", ms=4, label="simulated, secondary at worst timing"
        )
    bot.axhspan(40, 48, color="0.85", zorder=0, label="report: 40–48 g")
    bot.set(
        xlim=(2, 16), ylim=(0, 60), xlabel="seat natural frequency $f_n$ (cps)", ylabel="$A_s$ (g)"
    )
    bot.legend(fontsize=8, loc="lower right")
    return _Chart(_finish(fig, [top, bot]), res.curve_rows())


def chart_15b(res: dc.DesignChart) -> _Chart:
    """Fig. 15b: the strength family (upper) and the seat-destruction energy (lower)."""
    fig, (top, bot) = plt.subplots(2, 1, figsize=(8, 8), sharex=True, constrained_layout=True)
    top.plot(res.f_curve, res.strength_curve / (res.mass * res.g) * 200, "C2", lw=2)
    top.plot([11.5], [5600], "ko")
    top.set(
        ylabel="design strength $F_d$ (lb)",
        ylim=(0, 8000),
        title=f"Fig. 15b: seat-destruction energy requirement\nassumed family: {res.family_text}",
    )
    sec = top.secondary_yaxis("right", functions=(lambda lb: lb / 200, lambda a: a * 200))
    sec.set_ylabel("$A_{s,d}$ (g)")
    bot.semilogy(
        res.f_curve,
        res.energy_curve / FT_LB,
        "k",
        lw=2,
        label="Eq. 8b with the report's A_s (sum of maxima)",
    )
    if np.any(np.isfinite(res.energy_exact)):
        bot.semilogy(
            res.f_n,
            res.energy_8b_exact / FT_LB,
            "C3s",
            ms=4,
            mfc="none",
            label="Eq. 8b with the simulated peak",
        )
        bot.semilogy(
            res.f_n,
            res.energy_exact / FT_LB,
            "C3o-",
            ms=4,
            label="simulated elastic–plastic seat (plateau = $F_d$)",
        )
    bot.plot([11.5], [900], "ks", label="report: 28 g, 11½ cps: about 900 ft-lb")
    bot.set(
        xlim=(2, 16),
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="E beyond the elastic limit (ft-lb)",
    )
    bot.legend(fontsize=8)
    return _Chart(_finish(fig, [top, bot]), res.rows())


def chart_17() -> _Chart:
    """Fig. 17: duplex seat (stiff to 2400 lb, soft beyond) against single-stiffness seats."""
    pulse = pulses.table_i("transport", 50, g=G)
    k1 = seats.stiffness_from_frequency(20.0, MASS)
    k2 = seats.stiffness_from_frequency(5.0, MASS)
    cases = [
        (
            "duplex: 20 cps to 2400 lb (12 g), 5 cps beyond",
            seats.Duplex(stiffness=k1, preload=12 * MASS * G, soft_stiffness=k2),
            "C3",
        ),
        ("elastic 20 cps", seats.Elastic(stiffness=k1), "C0"),
        ("elastic 5 cps", seats.Elastic(stiffness=k2), "C2"),
    ]
    fig, ax = plt.subplots(figsize=(9, 5.5), constrained_layout=True)
    rows = []
    t_grid = np.linspace(0, 0.35, 701)
    ax.plot(
        t_grid,
        pulse(t_grid) / G,
        "0.4",
        lw=1.5,
        label="airplane: Table I transport 50 ft/s (12 g + 10 g)",
    )
    for name, seat, color in cases:
        tr = simulate(seat, pulse, mass=MASS, g=G, t_end=0.35, dt_out=5e-4)
        ax.plot(tr.t, tr.occupant / G, color, lw=1.6, label=f"{name}: peak {tr.peak_g:.1f} g")
        seat_g = np.interp(t_grid, tr.t, tr.occupant / G)
        rows += [
            {"seat": name, "t_s": t, "floor_g": a, "seat_g": s}
            for t, a, s in zip(t_grid, pulse(t_grid) / G, seat_g, strict=True)
        ]
    ax.axhline(12, color="C3", ls=":", lw=1)
    ax.set(
        xlabel="time (s)",
        ylabel="deceleration (g)",
        xlim=(0, 0.35),
        title="Fig. 17: duplex-seat response (frequencies assumed; preload from the text)",
    )
    ax.legend(fontsize=8)
    return _Chart(_finish(fig, [ax]), rows)


def fig28_cases() -> list[dict[str, Any]]:
    """Fig. 28 at 17 cps with 3 in of slack, for pulses the report might have used."""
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


def chart_28() -> _Chart:
    """Fig. 28: effect of 3 in of slack on the maximum seat deceleration."""
    f = np.linspace(1, 20, 191)
    s = 3 * INCH
    fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
    rows = []
    for amp, style in ((33, "k-"), (18, "C0--"), (10, "C2:")):
        r = slack_step_ratio(f, s, amp * G)
        ax.plot(f, r, style, lw=2 if amp == 33 else 1.4, label=f"step of {amp} g, 3 in slack")
        rows += [
            {"pulse": f"step {amp} g", "f_n_cps": x, "A_s_over_A_a": y}
            for x, y in zip(f, r, strict=True)
        ]
    check_f = np.array([5.0, 10.0, 17.0])
    step = pulses.trapezoid(33 * G, 1e-4, 1.0)
    ax.plot(
        check_f,
        [slack_ratio(x, s, step) for x in check_f],
        "C3o",
        label="simulated (33 g step, slack 3 in)",
    )
    ax.axhline(2.0, color="0.5", lw=1, ls="-.", label="no slack (step): 2")
    ax.plot([17], [3.5], "ks", ms=7, mfc="none", label="report: 3½ at 17 cps")
    ax.set(
        xlim=(0, 20),
        ylim=(0, 6),
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="$A_{s,max}/A_{a,max}$",
        title="Fig. 28: effect of 3 in of seat slack (pulse assumed: a step)",
    )
    ax.legend(fontsize=8, loc="upper left")
    return _Chart(_finish(fig, [ax]), rows)


# --------------------------------------------------------------------------- writing

CHARTS: dict[str, Callable[..., _Chart]] = {
    "fig06a": chart_6a,
    "fig06b": chart_6b,
    "fig07": chart_7,
    "fig08": chart_8,
    "fig09": chart_9,
    "fig11b": chart_11b,
    "fig12": chart_12,
    "fig13": chart_13,
    "fig15a": chart_15a,
    "fig15b": chart_15b,
    "fig17": chart_17,
    "fig28": chart_28,
}
"""File stem → chart function (15a and 15b take the design chart result)."""

_NEEDS_CHART = ("fig15a", "fig15b")


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow(
                {
                    k: (f"{v:.6g}" if isinstance(v, float | np.floating) else v)
                    for k, v in r.items()
                }
            )


def write_charts(
    out: str | Path, only: tuple[str, ...] | None = None, exact: bool = True
) -> dict[str, float]:
    """Regenerate the report's figures, their CSVs and ``README.md`` in ``out``.

    Parameters
    ----------
    out : path
        Output folder (created).
    only : tuple of str, optional
        Stems of :data:`CHARTS` to write (default all, plus the design chart and README).
    exact : bool
        Run the exact simulations of the design chart (Fig. 15).

    Returns
    -------
    dict
        Seconds spent per chart.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = tuple(CHARTS) if only is None else only
    timings: dict[str, float] = {}
    res = None
    if only is None or any(n in _NEEDS_CHART for n in names):
        t0 = time.perf_counter()
        res = dc.design_chart(design_config(exact=exact))
        if only is None:
            dc.write_outputs(res, out)
        timings["design-chart"] = time.perf_counter() - t0
    for name in names:
        t0 = time.perf_counter()
        chart = CHARTS[name](res) if name in _NEEDS_CHART else CHARTS[name]()
        save_figure(chart.fig, out / f"{name}.png", dpi=110)
        plt.close(chart.fig)
        _write_csv(out / f"{name}.csv", chart.rows)
        timings[name] = time.perf_counter() - t0
    if only is None:
        t0 = time.perf_counter()
        claims = stated_numbers(res)
        _write_csv(out / "numbers.csv", [_claim_row(c) for c in claims])
        _write_csv(out / "fig28-cases.csv", fig28_cases())
        (out / "README.md").write_text(_readme(claims, res))
        timings["README"] = time.perf_counter() - t0
    return timings


def _claim_row(c: Claim) -> dict[str, Any]:
    return {
        "where": c.where,
        "quantity": c.quantity,
        "report": c.report,
        "seatopt": c.seatopt,
        "unit": c.unit,
        "deviation_pct": 100 * c.deviation,
    }


_FIGURES = (
    ("fig06a", "Fig. 6a — A_s/A_a of a half-sine pulse against f_n/f_a"),
    ("fig06b", "Fig. 6b — attenuated, amplified and normal zones in the f_n–f_a plane"),
    ("fig07", "Fig. 7 — natural frequency against design distortion, 5–30 g seats"),
    ("fig08", "Fig. 8 — velocity change against amplitude and frequency, beside Fig. 6b"),
    ("fig09", "Fig. 9 — time histories, short and long 10 g pulses, 8 cps seat"),
    ("fig11b", "Fig. 11b — A_s/A_a against τ/T, cycloidal rise and dwell"),
    ("fig12", "Fig. 12 — energy for seat failure on a time history"),
    ("fig13", "Fig. 13 — destruction energy against strength and frequency (Eq. 8b)"),
    ("fig15a", "Fig. 15a — design chart, maximum seat deceleration"),
    ("fig15b", "Fig. 15b — design chart, seat-destruction energy"),
    ("fig17", "Fig. 17 — duplex-seat response"),
    ("fig28", "Fig. 28 — effect of 3 in of slack"),
    ("design-chart", "`seatopt design-chart`: the method beside its exact time-domain check"),
)


def _fmt(x: float) -> str:
    return f"{x:.4g}" if abs(x) < 1e4 else f"{x:.0f}"


def _readme(claims: list[Claim], res: dc.DesignChart | None) -> str:
    cal = calibrated_family()
    lines = [
        "# NACA Report 1332 reproduced",
        "",
        "Generated by `seatopt charts --out reports/naca1332` (do not edit by hand).",
        "Units are the report's: g's, cps, ft, lb, ft-lb, with **g = 32 ft/s²** (the report's",
        "value); the passenger weighs 200 lb.  Energies are SI converted with 1 ft-lbf =",
        "1.35582 J, 0.54 % below the report's own arithmetic (its slug is 32 lb, not 32.174).",
        "Each figure is a PNG and the CSV of its data; `numbers.csv` holds the table below.",
        "",
        "## Numbers the report states, and what seatopt computes",
        "",
        "| where | quantity | report | seatopt | unit | deviation | cause |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in claims:
        lines.append(
            f"| {c.where} | {c.quantity} | {c.report} | {_fmt(c.seatopt)} | {c.unit} | "
            f"{100 * c.deviation:+.1f} % | {c.cause} |"
        )
    lines += [
        "",
        "## Assumptions",
        "",
        "- **g = 32 ft/s²** throughout (`seatopt.units.G_REPORT`); with 32.174 ft/s² the",
        "  frequencies of Fig. 7 rise by 0.27 % and the durations of Fig. 8 fall by 0.54 %.",
        "- **Eq. 8b** in the form derived from Eq. 8a (factor 32/m, not the printed m/32):",
        "  the printed form gives about 36,000 ft-lb for the worked example, not 900.",
        "- **Fig. 11b** is the closed form 1 + |sin πρ|/(πρ|1 − ρ²|), ρ = τ/T, for a cycloidal",
        "  rise and a dwell long enough for the first peak; checked against the shock",
        "  spectrum of the pulse (`formulas.srs`).  The report reads 1.7 at τ/T = 0.6 where",
        "  the curve gives 1.79 — the source of its 30.6 g and of the 48 g top of Fig. 15a.",
        "- **Design pulse** (Fig. 15): Table I transport 80 ft/s with the text's τ = 0.06 s",
        "  (the table says 0.08 s), cycloidal rise, 0.20 s total, so a 0.08 s dwell; secondary",
        "  15 g half-sine of 0.03 s (f_a = 16.7 cps).",
        '- **Strength–frequency family** (Fig. 15b, "purely hypothetical" in the report):',
        f"  the power law A_s,d = 28 g·(f_n/11.5 cps)^{cal['exponent']:.3f}, the one through",
        "  the report's two stated points: 28 g at 11½ cps, and a 20 g seat needing about",
        f"  3000 ft-lb, which puts the 20 g seat at {cal['f_weak']:.2f} cps.  The 3000 ft-lb",
        "  row is therefore a calibration, not a check.  The other natural family — the same",
        "  design distortion for every strength (f_n ∝ √A_s,d, x_d = 2.06 in) — puts the",
        f"  20 g seat at {cal['const_xd_frequency']:.2f} cps and needs only "
        f"{cal['const_xd_energy']:.0f} ft-lb there.",
        "- **Fig. 28**: the report does not give the pulse.  A step (instant rise, long",
        "  dwell) makes the ratio 1 + √(1 + 2ω²s/A): it depends on the amplitude A, since",
        "  the slack s adds a length.  A step of the design pulse's 33 g gives 3.53 at",
        "  17 cps; other assumptions give:",
        "",
        "| pulse (3 in slack, 17 cps) | A_s/A_a | method |",
        "|---|---|---|",
    ]
    lines += [f"| {c['pulse']} | {c['ratio']:.2f} | {c['method']} |" for c in fig28_cases()]
    lines += [
        "",
        "- **Fig. 17**: the report gives the duplex seat's 2400 lb (12 g) preload but not its",
        "  two stiffnesses; 20 cps below and 5 cps above the preload are assumed, in the",
        "  Table I transport 50 ft/s pulse.",
        "- **Fig. 12**: 18 g pulse with a 0.06 s cycloidal rise and a long dwell, 11½ cps seat,",
        "  elastic and elastic–plastic (28 g, plateau = strength).",
        "",
    ]
    lines += _readme_exact(res)
    lines += ["## Figures", ""]
    lines += [
        f"- [{text}]({stem}.png) — data: [{stem}.csv]({stem}.csv)" for stem, text in _FIGURES
    ]
    return "\n".join(lines) + "\n"


def _readme_exact(res: dc.DesignChart | None) -> list[str]:
    if res is None or not np.any(np.isfinite(res.A_exact)):
        return []
    ratio = res.A_exact / res.A_report
    i = int(np.argmin(np.abs(res.f_n - 12.0)))
    return (
        [
            "## How conservative is the report's superposition?",
            "",
            "`design-chart.png` / `design-chart.csv` set the report's method beside the exact",
            "simulation of the same pulse with the secondary at its worst start time:",
            "",
            f"- Peak deceleration: simulated / superposed = {ratio.min():.3f} to "
            f"{ratio.max():.3f} over {res.f_n[0]:g}–{res.f_n[-1]:g} cps.  Where the base pulse's",
            "  dwell is long enough for the seat's first peak, the two maxima *can* coincide and",
            "  the sum is exact, not conservative; at low f_n the short dwell (0.08 s) cuts the",
            "  primary response below Fig. 11b's value and the sum over-estimates.",
            "- Energy: an elastic–plastic seat whose force stays at F_d beyond the elastic limit",
            "  absorbs *more* than Eq. 8b says (as the report's text warns: stiffness that",
            f"  declines beyond the limit raises the energy): at {res.f_n[i]:g} cps Eq. 8b gives",
            f"  {res.energy_report[i] / FT_LB:.0f} ft-lb, the simulated seat absorbs "
            f"{res.energy_exact[i] / FT_LB:.0f} ft-lb.",
            "",
            "```",
            res.table(),
            "```",
            "",
        ]
        + [f"- {note}" for note in res.notes]
        + ([""] if res.notes else [])
    )
