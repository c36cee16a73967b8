"""NACA Report 1332 (Pinkel & Rosenberg 1956) reproduced: its charts and its stated numbers.

:func:`write_charts` regenerates the report's analytical figures — 6a, 6b, 7, 8, 9, 11b,
12, 13, 15a, 15b, 17 and 28 — each as a PNG and the CSV of its data, plus
``README.md``: every number the report's text states beside what seatopt computes
(:func:`stated_numbers`), with the deviation and its cause.  The figures are drawn by
:mod:`.figures`, the stated numbers checked by :mod:`.claims`, both from the values of
:mod:`.values`; this module writes them out and re-exports their public names.

Units: the report's — g's, cps, ft, lb, ft-lb — with **g = 32 ft/s²**
(:data:`seatopt.units.G_REPORT`), the value the report's equations use.  Computations are
in SI inside (200 lb = 90.718 kg); energies are converted with 1 ft-lbf = 1.35582 J, so an
Eq. 8b energy is 32/32.174 = 0.54 % below the report's own arithmetic, whose slug is
32 lb rather than 32.174 lb.
"""

from __future__ import annotations

import csv
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..files import save_figure  # noqa: E402
from . import design_chart as dc  # noqa: E402
from .claims import Claim, fig28_cases, stated_numbers  # noqa: E402
from .figures import (  # noqa: E402
    Chart,
    chart_6a,
    chart_6b,
    chart_7,
    chart_8,
    chart_9,
    chart_11b,
    chart_12,
    chart_13,
    chart_15a,
    chart_15b,
    chart_17,
    chart_28,
)
from .values import (  # noqa: E402
    FT_LB,
    MASS,
    G,
    calibrated_family,
    design_config,
    fig6a_bounds,
    slack_ratio,
    slack_step_ratio,
)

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


CHARTS: dict[str, Callable[..., Chart]] = {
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
