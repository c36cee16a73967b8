"""NACA Report 1332's analytical figures redrawn: each a matplotlib figure and its data.

One function per figure — :func:`chart_6a`, :func:`chart_6b`, :func:`chart_7`,
:func:`chart_8`, :func:`chart_9`, :func:`chart_11b`, :func:`chart_12`, :func:`chart_13`,
:func:`chart_15a`, :func:`chart_15b`, :func:`chart_17`, :func:`chart_28` — returns a
:class:`Chart`: the figure, drawn headless (Agg), and the rows of the CSV that holds its
data.  The curves come from the report's closed forms (:mod:`.formulas`), the design chart
(:mod:`.design_chart`, for Figs. 15a–b) and the exact simulator; each figure marks the
report's own reading beside them.  :func:`.charts.write_charts` saves them.

Units on the axes are the report's: g's, cps, ft, in, lb, ft-lb, with g = 32 ft/s².
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

from ..physics import pulses, seats  # noqa: E402
from ..physics.simulate import simulate  # noqa: E402
from . import design_chart as dc  # noqa: E402
from . import formulas  # noqa: E402
from .values import (  # noqa: E402
    FT,
    FT_LB,
    INCH,
    MASS,
    G,
    energy_ftlb,
    fig6a_bounds,
    slack_ratio,
    slack_step_ratio,
)

__all__ = [
    "Chart",
    "chart_6a",
    "chart_6b",
    "chart_7",
    "chart_8",
    "chart_9",
    "chart_11b",
    "chart_12",
    "chart_13",
    "chart_15a",
    "chart_15b",
    "chart_17",
    "chart_28",
]


@dataclass(frozen=True)
class Chart:
    """A redrawn figure and the data written beside it.

    Parameters
    ----------
    fig : Figure
        The matplotlib figure (Agg backend; the caller saves and closes it).
    rows : list of dict
        The figure's data, one dict per CSV row (column name → value).
    """

    fig: Figure
    rows: list[dict[str, Any]]


def _finish(fig: Figure, ax_list: Any) -> Figure:
    for ax in ax_list:
        ax.grid(True, alpha=0.3)
    return fig


def chart_6a() -> Chart:
    """Fig. 6a: A_s/A_a of a half-sine pulse against f_n/f_a (exact undamped closed form).

    Returns
    -------
    Chart
        The figure; rows ``f_n_over_f_a``, ``A_s_over_A_a``: the curve.
    """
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
    return Chart(_finish(fig, [ax]), rows)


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


def chart_6b() -> Chart:
    """Fig. 6b: zones of attenuated, amplified and normal response in the f_n–f_a plane.

    Returns
    -------
    Chart
        The figure; rows ``branch`` (rising, falling or normal), ``A_s_over_A_a`` and
        ``f_n_over_f_a``, one per line of constant ratio.
    """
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
    return Chart(_finish(fig, [ax]), rows)


def chart_7() -> Chart:
    """Fig. 7: f_n = (1/2π)√(32 A_s,d/x_d) (Eq. 5) against x_d for 5–30 g seats.

    Returns
    -------
    Chart
        The figure; rows ``strength_g``, ``x_d_ft``, ``f_n_cps``: one curve per strength.
    """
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
    return Chart(_finish(fig, [ax]), rows)


def chart_8() -> Chart:
    """Fig. 8: Fig. 6b beside ΔV = A_a/(π f_a) (Eq. 6b), with the pulse duration t = 1/(2f_a).

    Returns
    -------
    Chart
        The figure; rows ``delta_v_ftps``, ``A_a_g``, ``f_a_cps``: the ΔV lines of the right panel.
    """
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
    return Chart(_finish(fig, [left, right]), rows)


def _duration(f: np.ndarray) -> np.ndarray:
    return 0.5 / np.maximum(np.asarray(f, dtype=float), 1e-3)


def chart_9() -> Chart:
    """Fig. 9: an 8 cps seat in 10 g half-sines of ΔV = 25 ft/s (short) and 120 ft/s (long).

    Returns
    -------
    Chart
        The figure; rows ``case``, ``t_s``, ``floor_g``, ``seat_g``: both time histories.
    """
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
    return Chart(_finish(fig, axes), rows)


def chart_11b() -> Chart:
    """Fig. 11b: A_s/A_a against τ/T for a cycloidal rise and a long dwell.

    Returns
    -------
    Chart
        The figure; rows ``tau_over_T``, ``A_s_over_A_a``: the closed-form curve.
    """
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
    return Chart(_finish(fig, [ax]), rows)


def chart_12() -> Chart:
    """Fig. 12: energy for seat failure, read on a time history (Eqs. 7–8a).

    Returns
    -------
    Chart
        The figure; rows ``t_s``, ``floor_g``, ``elastic_seat_g`` and
        ``elastic_beyond_ftlb``: the elastic seat's time history.
    """
    pulse = pulses.trapezoid(18 * G, 0.06, 0.3, shape="cycloidal")
    f_n, a_sd = 11.5, 28.0
    k = seats.stiffness_from_frequency(f_n, MASS)
    plastic = seats.ElasticPlastic(stiffness=k, strength=a_sd * MASS * G)
    el = simulate(seats.Elastic(stiffness=k), pulse, mass=MASS, g=G, t_end=0.2, dt_out=2e-4)
    ep = simulate(plastic, pulse, mass=MASS, g=G, t_end=0.2, dt_out=2e-4)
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
    return Chart(_finish(fig, [top, bot]), rows)


def chart_13() -> Chart:
    """Fig. 13: E of Eq. 8b against f_n for seat strengths F_d, and against A_s/A_s,d.

    Returns
    -------
    Chart
        The figure; rows ``F_d_lb``, ``f_n_cps``, ``A_s_over_A_sd``, ``E_ftlb``: the left
        panel's curves.
    """
    f = np.linspace(2, 20, 181)
    ratio = 48 / 28
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    rows = []
    for lb in (1000, 2000, 3000, 4000, 5600, 8000):
        a_sd = lb / 200
        e = np.asarray([energy_ftlb(a_sd, x, ratio * a_sd) for x in f])
        left.semilogy(f, e, label=f"$F_d$ = {lb} lb ({a_sd:g} g)")
        rows += [
            {"F_d_lb": lb, "f_n_cps": x, "A_s_over_A_sd": ratio, "E_ftlb": y}
            for x, y in zip(f, e, strict=True)
        ]
    left.plot(11.5, energy_ftlb(28, 11.5, 48), "ko")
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
        e = np.asarray([energy_ftlb(28, fn, x * 28) for x in q])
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
    return Chart(_finish(fig, [left, right]), rows)


def chart_15a(res: dc.DesignChart) -> Chart:
    """Fig. 15a: the secondary's f_a line on Fig. 6b (upper) and A_s against f_n (lower).

    Parameters
    ----------
    res : DesignChart
        The worked example's design chart (:func:`.values.design_config`); its exact
        points are drawn when it has them.

    Returns
    -------
    Chart
        The figure, with the rows of :meth:`DesignChart.curve_rows` (the curves).
    """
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
    return Chart(_finish(fig, [top, bot]), res.curve_rows())


def chart_15b(res: dc.DesignChart) -> Chart:
    """Fig. 15b: the strength family (upper) and the seat-destruction energy (lower).

    Parameters
    ----------
    res : DesignChart
        The worked example's design chart (:func:`.values.design_config`); its exact
        points are drawn when it has them.

    Returns
    -------
    Chart
        The figure, with the rows of :meth:`DesignChart.rows` (one per grid frequency).
    """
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
    return Chart(_finish(fig, [top, bot]), res.rows())


def chart_17() -> Chart:
    """Fig. 17: duplex seat (stiff to 2400 lb, soft beyond) against single-stiffness seats.

    Returns
    -------
    Chart
        The figure; rows ``seat``, ``t_s``, ``floor_g``, ``seat_g``: one time history per seat.
    """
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
    return Chart(_finish(fig, [ax]), rows)


def chart_28() -> Chart:
    """Fig. 28: effect of 3 in of slack on the maximum seat deceleration.

    Returns
    -------
    Chart
        The figure; rows ``pulse``, ``f_n_cps``, ``A_s_over_A_a``: the closed-form step curves.
    """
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
    return Chart(_finish(fig, [ax]), rows)
