"""The report's seat-design method as a tool (NACA Report 1332, Figs. 15a–15b).

The report sizes a seat for a design pulse in four steps (text of Figs. 15a–15b):

1. the peak seat (occupant) deceleration in response to the *primary* (base) pulse, from
   the ratio of Fig. 11b for a cycloidal rise of time τ followed by a long dwell,
   A_p(f_n) = R_11b(τ f_n)·A_a,p  (τ/T = τ f_n);
2. the peak response to the *secondary* half-sine of duration t_s, from the ratio of
   Fig. 6a at the frequency ratio f_n/f_a with f_a = 1/(2 t_s),
   A_s2(f_n) = R_6a(f_n/f_a)·A_a,s;
3. the two maxima *added* (the secondary pulse assumed to strike when it hurts most),
   A_s(f_n) = A_p + A_s2;
4. the energy available to destroy the seat, Eq. 8b (as derived from Eq. 8a),
   E(f_n) = ½ F_d²/(m (2π f_n)²)·[(A_s/A_s,d)² − 1], with the strength F_d(f_n) from a
   strength–frequency family of the seat type (the designer's static test data).

Beside it, :func:`design_chart` computes the exact time-domain answer to the same
question with the event-driven simulator (:func:`seatopt.physics.simulate.simulate`):

- the peak occupant deceleration of a linear elastic seat, k = (2π f_n)² m, in the
  composite pulse with the secondary at its *worst* start time on the base pulse
  (:meth:`~seatopt.pulses.Composite.secondary_window`);
- the energy actually absorbed beyond the elastic limit (Fig. 14) by an elastic–plastic
  seat of the family's strength at that f_n (plateau = strength, no hardening), again
  with the secondary at its worst start for that seat.

Worst timing.  For the linear seat the response to base plus shifted secondary is the
sum of the two responses (superposition, exact for a linear oscillator), so every start
time on a fine grid is scored at once; the best is then simulated exactly and refined by a
bounded Brent search of the exact peak.  For the elastic–plastic seat (not linear) the
exact simulator is run on a grid of ``starts`` start times plus the linear seat's worst
start, and the best is refined by a bounded Brent search.

The problem — occupant, pulses, frequencies, strength family — and its file format are
:mod:`.design_config`'s, re-exported here.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy import signal
from scipy.optimize import minimize_scalar

from ..files import save_figure
from ..physics import pulses, seats
from ..physics.simulate import simulate
from . import formulas
from .design_config import (
    DesignChartError,
    DesignConfig,
    PowerFamily,
    StrengthFamily,
    TableFamily,
    from_dict,
    load,
)

__all__ = [
    "DesignChartError",
    "DesignConfig",
    "DesignChart",
    "StrengthFamily",
    "PowerFamily",
    "TableFamily",
    "cycloidal_rise_ratio",
    "load",
    "from_dict",
    "design_chart",
    "figure",
    "write_outputs",
    "FT_LB",
    "LBF",
]

FT_LB = 1.3558179483314004
"""Joules per foot-pound-force."""

LBF = 4.4482216152605
"""Newtons per pound-force."""

_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- Fig. 11b


def cycloidal_rise_ratio(tau_over_T: Any) -> float | np.ndarray:
    """Response ratio to a cycloidal rise followed by a long dwell, Fig. 11b.

    The floor deceleration rises as a(t) = A(u − sin 2πu/2π), u = t/τ, then dwells at A.
    For the undamped seat ÿ + ω²y = ω²a the deviation y − a after the rise is a free
    oscillation of amplitude |∫₀^τ ȧ(t) e^{iωt} dt|, which for ȧ = (A/τ)(1 − cos 2πu)
    evaluates (ρ = τ/T = ωτ/2π) to A·|sin πρ|/(πρ|1 − ρ²|).  The peak during the dwell is

        A_s/A_a = 1 + |sin πρ| / (πρ |1 − ρ²|),

    which is 2 for ρ → 0 (a step), 3/2 at ρ = 1 (the limit), exactly 1 at ρ = 2, 3, …
    and below 1.03 for every ρ > 2 ("about the same" above τ/T = 2, the report's text).

    Parameters
    ----------
    tau_over_T : float or array_like
        Rise time over natural period, τ/T = τ f_n (> 0).

    Returns
    -------
    float or ndarray
        A_s,max/A_a,max, assuming the dwell lasts past the first peak of the seat.
    """
    rho = np.asarray(tau_over_T, dtype=float)
    if rho.size == 0 or not np.all(np.isfinite(rho)) or not np.all(rho > 0):
        raise ValueError(f"cycloidal rise ratio (Fig. 11b): τ/T must be positive, got {rho!r}")
    # sin(πρ)/(πρ(1 − ρ²)) = sinc(ρ)/(1 − ρ²); near ρ = 1 use sinc(ρ − 1)... via the limit
    near = np.abs(rho - 1.0) < 1e-6
    safe = np.where(near, 2.0, rho)
    amp = np.abs(np.sinc(safe) / (1.0 - safe * safe))
    out = 1.0 + np.where(near, 0.5, amp)
    return float(out) if out.ndim == 0 else out


# --------------------------------------------------------------------------- result


@dataclass
class DesignChart:
    """Result of :func:`design_chart`: the report's method and its exact check, in SI.

    Arrays in N, m/s², J, s and Hz; divide by ``g`` for the report's g's.  The report's
    method is evaluated twice: on a fine grid ``f_curve`` (the curves of Figs. 15a–15b)
    and on the grid ``f_n`` of the exact comparison.  The exact columns are NaN where the
    exact run is disabled.

    Parameters
    ----------
    config : DesignConfig
        The problem.
    g : float
        The problem's g (m/s²).
    mass : float
        Occupant mass m (kg).
    f_a : float
        Frequency of the secondary half-sine, f_a = 1/(2 t_s) (Hz).
    f_curve : ndarray
        Natural frequencies of the report's curves (Hz).
    ratio_primary : ndarray
        Fig. 11b ratio A_s/A_a of the primary pulse at ``f_curve`` (step 1).
    ratio_secondary : ndarray
        Fig. 6a ratio of the secondary half-sine at ``f_curve`` (step 2).
    A_primary : ndarray
        Peak seat deceleration due to the primary pulse (m/s²).
    A_secondary : ndarray
        Peak seat deceleration due to the secondary pulse (m/s²).
    A_total : ndarray
        Their sum, the report's design value of A_s (m/s², step 3).
    strength_curve : ndarray
        The family's design strength F_d at ``f_curve`` (N).
    energy_curve : ndarray
        Eq. 8b energy beyond the elastic limit with ``A_total`` (J, step 4).
    f_n : ndarray
        Natural frequencies of the exact comparison (Hz).
    A_report : ndarray
        The report's A_s (superposition) at ``f_n`` (m/s²).
    strength : ndarray
        F_d at ``f_n`` (N).
    energy_report : ndarray
        Eq. 8b energy with ``A_report`` (J).
    A_exact : ndarray
        Simulated peak deceleration of the linear seat, k = (2π f_n)² m, with the
        secondary at its worst start time (m/s²).
    start_elastic : ndarray
        That worst start time of the secondary (s).
    energy_8b_exact : ndarray
        Eq. 8b energy with ``A_exact`` in place of the superposition (J).
    energy_exact : ndarray
        Simulated energy absorbed beyond the elastic limit (Fig. 14) by the
        elastic–plastic seat of strength F_d, secondary at its worst start (J).
    start_plastic : ndarray
        That seat's worst start time of the secondary (s).
    stroke_exact : ndarray
        That seat's largest distortion (m).
    simulations : int
        Number of exact simulations run.
    family_text : str
        The strength family in one line (:meth:`StrengthFamily.describe`).
    notes : list of str
        Simulations that failed and were skipped.
    """

    config: DesignConfig
    g: float
    mass: float
    f_a: float
    f_curve: np.ndarray
    ratio_primary: np.ndarray
    ratio_secondary: np.ndarray
    A_primary: np.ndarray
    A_secondary: np.ndarray
    A_total: np.ndarray
    strength_curve: np.ndarray
    energy_curve: np.ndarray
    f_n: np.ndarray
    A_report: np.ndarray
    strength: np.ndarray
    energy_report: np.ndarray
    A_exact: np.ndarray
    start_elastic: np.ndarray
    energy_8b_exact: np.ndarray
    energy_exact: np.ndarray
    start_plastic: np.ndarray
    stroke_exact: np.ndarray
    simulations: int = 0
    family_text: str = ""
    notes: list[str] = field(default_factory=list)

    def rows(self) -> list[dict[str, float]]:
        """One row per exact-grid frequency, in the report's units (g, lb, ft-lb, ft).

        Returns
        -------
        list of dict
            Per ``f_n``: frequency (Hz), strength (g and lbf), the report's and the
            simulated A_s (g), the worst start times (s), the three energies (ft-lb) and
            the simulated stroke (ft); the columns of ``design-chart.csv``.
        """
        g = self.g
        out = []
        for i, f in enumerate(self.f_n):
            out.append(
                {
                    "f_n_Hz": f,
                    "strength_g": self.strength[i] / (self.mass * g),
                    "strength_lbf": self.strength[i] / LBF,
                    "A_report_g": self.A_report[i] / g,
                    "A_exact_g": self.A_exact[i] / g,
                    "worst_start_elastic_s": self.start_elastic[i],
                    "E_report_ftlb": self.energy_report[i] / FT_LB,
                    "E_8b_exact_A_ftlb": self.energy_8b_exact[i] / FT_LB,
                    "E_exact_ftlb": self.energy_exact[i] / FT_LB,
                    "worst_start_plastic_s": self.start_plastic[i],
                    "stroke_exact_ft": self.stroke_exact[i] / 0.3048,
                }
            )
        return out

    def curve_rows(self) -> list[dict[str, float]]:
        """The report's method on the fine grid (g, lb, ft-lb).

        Returns
        -------
        list of dict
            Per ``f_curve``: frequency (Hz), the Fig. 11b and 6a ratios, the primary,
            secondary and total A_s (g), strength (g and lbf) and Eq. 8b energy (ft-lb);
            the columns of ``design-chart-curves.csv``.
        """
        g = self.g
        return [
            {
                "f_n_Hz": f,
                "ratio_11b": self.ratio_primary[i],
                "ratio_6a": self.ratio_secondary[i],
                "A_primary_g": self.A_primary[i] / g,
                "A_secondary_g": self.A_secondary[i] / g,
                "A_total_g": self.A_total[i] / g,
                "strength_g": self.strength_curve[i] / (self.mass * g),
                "strength_lbf": self.strength_curve[i] / LBF,
                "E_report_ftlb": self.energy_curve[i] / FT_LB,
            }
            for i, f in enumerate(self.f_curve)
        ]

    def table(self) -> str:
        """A printed table of the comparison.

        Returns
        -------
        str
            A header of two lines (names, units) and one line per row of :meth:`rows`,
            with the ratio of simulated to superposed A_s.
        """
        head = (
            f"{'f_n':>6} {'F_d':>6} {'F_d':>7} {'A_s rep':>8} {'A_s sim':>8} {'sim/rep':>7} "
            f"{'E rep':>8} {'E 8b(sim)':>9} {'E sim':>8} {'stroke':>7}\n"
            f"{'cps':>6} {'g':>6} {'lbf':>7} {'g':>8} {'g':>8} {'':>7} "
            f"{'ft-lb':>8} {'ft-lb':>9} {'ft-lb':>8} {'ft':>7}"
        )
        lines = [head]
        for r in self.rows():
            lines.append(
                f"{r['f_n_Hz']:6.2f} {r['strength_g']:6.1f} {r['strength_lbf']:7.0f} "
                f"{r['A_report_g']:8.1f} {r['A_exact_g']:8.1f} "
                f"{r['A_exact_g'] / r['A_report_g']:7.3f} {r['E_report_ftlb']:8.0f} "
                f"{r['E_8b_exact_A_ftlb']:9.0f} {r['E_exact_ftlb']:8.0f} "
                f"{r['stroke_exact_ft']:7.3f}"
            )
        return "\n".join(lines)


# --------------------------------------------------------------------------- method


def design_chart(config: DesignConfig) -> DesignChart:
    """Carry out the report's design method and its exact time-domain check (Fig. 15).

    Parameters
    ----------
    config : DesignConfig
        From :func:`load` or :func:`from_dict`.

    Returns
    -------
    DesignChart
        The report's superposition (Figs. 11b + 6a, Eq. 8b) on a fine f_n grid, and on
        the exact grid the simulated worst-timing peak (linear seat) and post-elastic
        energy (elastic–plastic seat).
    """
    g, m = config.g, config.occupant.mass
    family = config.strength_family()
    fr = config.frequencies
    f_curve = np.linspace(fr.min, fr.max, fr.curve_points)
    f_n = np.linspace(fr.min, fr.max, fr.count)
    curve = _report_method(config, family, f_curve)
    at = _report_method(config, family, f_n)
    res = DesignChart(
        config=config,
        g=g,
        mass=m,
        f_a=curve["f_a"],
        f_curve=f_curve,
        ratio_primary=curve["ratio_primary"],
        ratio_secondary=curve["ratio_secondary"],
        A_primary=curve["A_primary"],
        A_secondary=curve["A_secondary"],
        A_total=curve["A_total"],
        strength_curve=curve["strength"],
        energy_curve=curve["energy"],
        f_n=f_n,
        A_report=at["A_total"],
        strength=at["strength"],
        energy_report=at["energy"],
        A_exact=np.full(f_n.size, np.nan),
        start_elastic=np.full(f_n.size, np.nan),
        energy_8b_exact=np.full(f_n.size, np.nan),
        energy_exact=np.full(f_n.size, np.nan),
        start_plastic=np.full(f_n.size, np.nan),
        stroke_exact=np.full(f_n.size, np.nan),
        family_text=family.describe(m, g),
    )
    if config.exact.enabled:
        _FAILED.clear()
        _exact(config, res)
        res.notes = [f"simulation failed and was skipped: {m}" for m in _FAILED]
    return res


def _report_method(config: DesignConfig, family: StrengthFamily, f: np.ndarray) -> dict:
    """Steps 1–4 of the report's method at frequencies ``f``."""
    p, s, m = config.primary, config.secondary, config.occupant.mass
    f_a = float(formulas.half_sine_frequency(s.duration))
    r_p = np.asarray(cycloidal_rise_ratio(p.rise * f))
    r_s = np.asarray(formulas.half_sine_response_ratio(f / f_a))
    a_total = r_p * p.peak + r_s * s.peak
    strength = np.asarray(family(f))
    if np.any(strength <= 0):
        raise DesignChartError(f"{config.source}: family: strength must stay positive")
    energy = np.asarray(formulas.destruction_energy(strength, f, m, a_total, strength / m))
    return dict(
        f_a=f_a,
        ratio_primary=r_p,
        ratio_secondary=r_s,
        A_primary=r_p * p.peak,
        A_secondary=r_s * s.peak,
        A_total=a_total,
        strength=strength,
        energy=energy,
    )


def _exact(config: DesignConfig, res: DesignChart) -> None:
    """Fill the exact columns of ``res`` (simulations at the worst secondary timing)."""
    pulse = config.pulse()
    m = res.mass
    count = [0]
    for i, f in enumerate(res.f_n):
        k = seats.stiffness_from_frequency(float(f), m)
        s_el, a_el = _worst_elastic(config, pulse, k, f, count)
        res.A_exact[i], res.start_elastic[i] = a_el, s_el
        f_d = float(res.strength[i])
        res.energy_8b_exact[i] = formulas.destruction_energy(f_d, f, m, a_el, f_d / m)
        seat = seats.ElasticPlastic(stiffness=k, strength=f_d, plateau=f_d)
        s_pl, e_pl, stroke = _worst_plastic(config, pulse, seat, s_el, count)
        res.energy_exact[i], res.start_plastic[i], res.stroke_exact[i] = e_pl, s_pl, stroke
    res.simulations = count[0]


def _linear_response(pulse: pulses.Pulse, f: float, t: np.ndarray) -> np.ndarray:
    """Occupant deceleration of a two-sided linear seat (exact for piecewise-linear input)."""
    w2 = (_TWO_PI * f) ** 2
    # (A, B, C, D) of the seat: lsim builds the same continuous state-space system from it
    system = (
        np.array([[0.0, 1.0], [-w2, 0.0]]),
        np.array([[0.0], [1.0]]),
        np.array([[w2, 0.0]]),
        np.array([[0.0]]),
    )
    _, y, _ = signal.lsim(system, pulse(t), t)
    return np.asarray(y)


def _worst_elastic(
    config: DesignConfig, pulse: pulses.Composite, k: float, f: float, count: list[int]
) -> tuple[float, float]:
    """Worst secondary start for a linear seat: superposition on a grid, then exact Brent."""
    lo, hi = pulse.secondary_window()
    dt = config.exact.grid_step
    t_end = pulse.duration + 1.5 / f
    t = np.arange(0.0, t_end + dt, dt)
    y_base = _linear_response(pulse.base, f, t)
    y_sec = _linear_response(pulse.secondaries[0].shifted(-pulse.secondaries[0].start), f, t)
    shifts = np.arange(int(round(lo / dt)), int(round(hi / dt)) + 1)
    scores = np.empty(shifts.size)
    for j, n in enumerate(shifts):
        total = y_base.copy()
        total[n:] += y_sec[: t.size - n]
        scores[j] = total.max()
    guess = float(np.clip(shifts[int(np.argmax(scores))] * dt, lo, hi))

    def peak(s: float) -> float:
        count[0] += 1
        moved = pulse.with_secondary_start(_snap(s, lo, hi))
        try:
            return simulate(seats.Elastic(stiffness=k), moved, mass=config.occupant.mass).peak
        except (RuntimeError, ValueError) as exc:  # a failed run scores nothing
            _FAILED.append(f"f_n = {f:g} Hz, elastic, start {s:.6f} s: {exc}")
            return -math.inf

    return _refine(peak, guess, lo, hi, 2.0 * dt, config.exact.refine)


def _worst_plastic(
    config: DesignConfig,
    pulse: pulses.Composite,
    seat: seats.ElasticPlastic,
    guess: float,
    count: list[int],
) -> tuple[float, float, float]:
    """Worst secondary start for the elastic–plastic seat (largest post-elastic energy)."""
    lo, hi = pulse.secondary_window()
    strokes: dict[float, float] = {}

    def energy(s: float) -> float:
        count[0] += 1
        try:
            tr = simulate(
                seat, pulse.with_secondary_start(_snap(s, lo, hi)), mass=config.occupant.mass
            )
        except (RuntimeError, ValueError) as exc:  # a failed run scores nothing
            _FAILED.append(f"elastic-plastic, start {s:.6f} s: {exc}")
            return -math.inf
        strokes[s] = tr.max_stroke
        return tr.post_elastic_energy

    grid = sorted(set(np.linspace(lo, hi, config.exact.starts).tolist() + [guess]))
    values = [energy(s) for s in grid]
    j = int(np.argmax(values))
    half = (hi - lo) / (config.exact.starts - 1)
    best_s, best_e = grid[j], values[j]
    if config.exact.refine and best_e > 0:
        best_s, best_e = _refine(energy, best_s, lo, hi, half, config.exact.refine, best_e)
    return best_s, best_e, strokes.get(best_s, math.nan)


_FAILED: list[str] = []
"""Simulations that raised during the current :func:`design_chart` call (skipped)."""


def _snap(s: float, lo: float, hi: float, tol: float = 1e-6) -> float:
    """A start within ``tol`` of a window end, moved onto it.

    Pulse corners a few picoseconds apart stall the simulator ("no progress ...
    chattering kink"), which a bounded search converging on a bound would produce.
    """
    if s - lo < tol:
        return lo
    if hi - s < tol:
        return hi
    return s


def _refine(
    fun, guess: float, lo: float, hi: float, half: float, maxiter: int, known: float | None = None
) -> tuple[float, float]:
    """Maximise ``fun`` near ``guess`` within [guess − half, guess + half] ∩ [lo, hi]."""
    best_s, best = guess, fun(guess) if known is None else known
    a, b = max(lo, guess - half), min(hi, guess + half)
    if maxiter and b > a:
        seen: dict[float, float] = {}

        def neg(s: float) -> float:
            seen[s] = fun(s)
            return -seen[s]

        minimize_scalar(
            neg, bounds=(a, b), method="bounded", options={"maxiter": maxiter, "xatol": 1e-5}
        )
        for s, v in seen.items():
            if v > best:
                best_s, best = s, v
    return float(best_s), float(best)


# --------------------------------------------------------------------------- outputs


def figure(res: DesignChart):
    """The design chart (Fig. 15) with the exact time-domain answer beside it.

    Left: peak occupant deceleration (g) vs f_n (cps): the report's primary, secondary and
    total (superposition) curves, and the simulated peak at the secondary's worst timing.
    Right: strength family (upper) and seat-destruction energy (ft-lb, lower): Eq. 8b with
    the superposed peak, Eq. 8b with the simulated peak, and the energy the elastic–plastic
    seat actually absorbs beyond its elastic limit.

    Parameters
    ----------
    res : DesignChart
        The chart to draw (its exact points when it has them).

    Returns
    -------
    Figure
        The matplotlib figure, drawn headless (Agg); the caller saves and closes it.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    g = res.g
    fig, axes = plt.subplots(
        2, 2, figsize=(12, 8), constrained_layout=True, gridspec_kw={"height_ratios": [1, 1.6]}
    )
    _panel_ratios(axes[0, 0], res)
    _panel_peaks(axes[1, 0], res, g)
    _panel_strength(axes[0, 1], res, g)
    _panel_energy(axes[1, 1], res)
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.set_xlim(res.f_curve[0], res.f_curve[-1])
    g_text = "32 ft/s²" if abs(g - 9.7536) < 1e-9 else f"{g:.5g} m/s²"
    fig.suptitle(
        (res.config.title or "Seat-design chart (NACA Report 1332, Fig. 15)")
        + f"\n(g = {g_text}; occupant {res.mass / 0.45359237:.0f} lb)",
        fontsize=11,
    )
    return fig


def _panel_ratios(ax, res: DesignChart) -> None:
    ax.plot(res.f_curve, res.ratio_primary, "C0", label="primary: Fig. 11b (cycloidal rise)")
    ax.plot(res.f_curve, res.ratio_secondary, "C1", label="secondary: Fig. 6a (half-sine)")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set(
        ylabel="$A_s/A_a$",
        title=f"Response ratios (τ = {res.config.primary.rise:g} s, "
        f"secondary f_a = {res.f_a:.1f} cps)",
    )
    ax.legend(fontsize=8)


def _panel_peaks(ax, res: DesignChart, g: float) -> None:
    ax.plot(res.f_curve, res.A_primary / g, "C0", label="primary pulse (report)")
    ax.plot(res.f_curve, res.A_secondary / g, "C1", label="secondary pulse (report)")
    ax.plot(res.f_curve, res.A_total / g, "k", lw=2, label="sum of maxima (report)")
    if np.any(np.isfinite(res.A_exact)):
        ax.plot(
            res.f_n,
            res.A_exact / g,
            "C3o-",
            ms=4,
            label="simulated, secondary at worst timing (linear seat)",
        )
    peak_floor = res.config.pulse().peak / g
    ax.axhline(peak_floor, color="0.5", ls="--", lw=1, label=f"floor peak {peak_floor:.0f} g")
    ax.set(
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="max seat deceleration $A_s$ (g)",
        title="Fig. 15a: maximum seat deceleration",
    )
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, loc="lower right")


def _panel_strength(ax, res: DesignChart, g: float) -> None:
    ax.plot(res.f_curve, res.strength_curve / LBF, "C2")
    ax.set(ylabel="design strength $F_d$ (lb)", title="Fig. 15b: strength family (input)")
    sec = ax.secondary_yaxis(
        "right",
        functions=(lambda lb: lb * LBF / (res.mass * g), lambda a: a * res.mass * g / LBF),
    )
    sec.set_ylabel("$A_{s,d}$ (g)")
    ax.text(0.02, 0.9, res.family_text, transform=ax.transAxes, fontsize=8, va="top")


def _panel_energy(ax, res: DesignChart) -> None:
    ax.semilogy(
        res.f_curve,
        np.maximum(res.energy_curve / FT_LB, 1e-1),
        "k",
        lw=2,
        label="Eq. 8b with the sum of maxima (report)",
    )
    if np.any(np.isfinite(res.energy_exact)):
        ax.semilogy(
            res.f_n,
            np.maximum(res.energy_8b_exact / FT_LB, 1e-1),
            "C3s--",
            ms=4,
            label="Eq. 8b with the simulated peak",
        )
        ax.semilogy(
            res.f_n,
            np.maximum(res.energy_exact / FT_LB, 1e-1),
            "C3o-",
            ms=4,
            label="simulated elastic–plastic seat (plateau = $F_d$)",
        )
    ax.set(
        xlabel="seat natural frequency $f_n$ (cps)",
        ylabel="energy beyond elastic limit E (ft-lb)",
        title="Fig. 15b: seat-destruction energy",
    )
    ax.set_ylim(bottom=100)
    ax.legend(fontsize=8)


def _write_csv(path: Path, rows: list[dict[str, float]]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: f"{v:.6g}" for k, v in r.items()})


def write_outputs(res: DesignChart, out: Path, stem: str = "design-chart") -> list[Path]:
    """Write ``stem``.png, ``stem``.csv (exact grid) and ``stem``-curves.csv into ``out``.

    Parameters
    ----------
    res : DesignChart
        The chart to write.
    out : Path
        Output folder (created).
    stem : str
        Name the three files start with.

    Returns
    -------
    list of Path
        The figure, the exact-grid CSV (:meth:`DesignChart.rows`) and the curves' CSV
        (:meth:`DesignChart.curve_rows`).
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{stem}.png", out / f"{stem}.csv", out / f"{stem}-curves.csv"]
    fig = figure(res)
    save_figure(fig, paths[0], dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    _write_csv(paths[1], res.rows())
    _write_csv(paths[2], res.curve_rows())
    return paths
