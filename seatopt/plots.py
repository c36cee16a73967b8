"""Matplotlib figures: one figure per function, never ``show()``; and the time histories
of a sizing result's load cases, written as figures and CSV files.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .files import save_figure, write_atomic  # noqa: E402
from .physics.pulses import Pulse  # noqa: E402
from .physics.simulate import Trajectory, simulate  # noqa: E402

if TYPE_CHECKING:  # the sizing package imports CasADi: only the type checker needs it here
    from .sizing import Sizing, SizingResult

__all__ = ["time_history", "plot_step", "design_text", "solution_plots"]

_MARKED = ("yield", "crush", "bottoming", "preload", "unloading", "break", "contact")


def time_history(
    tr: Trajectory,
    title: str = "",
    stroke_limit: float | None = None,
    design: str = "",
) -> Figure:
    """Floor and occupant deceleration, distortion, energies and the force–distortion loop.

    Four panels: deceleration in g (of ``tr.g``) with the occupant's peak marked and the
    force law's events as labelled lines, distortion in mm and inches, energies in J (the
    floor's work beside the kinetic, stored, plastic and viscous parts), and seat force in
    kN and in g of the occupant's weight against distortion; time in ms.

    Parameters
    ----------
    tr : seatopt.physics.simulate.Trajectory
        The run to draw, from :func:`seatopt.physics.simulate.simulate` (an output grid
        as fine as :func:`plot_step` gives a smooth figure).
    title : str
        The figure's heading; if empty, whether the seat held, bottomed or broke.
    stroke_limit : float, optional
        The stroke allowed (m), drawn on the distortion panel if given.
    design : str
        A line of text under the heading, the seat's parameters (:func:`design_text`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, not shown: save it (:func:`seatopt.files.save_figure`) or close it.
    """
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), constrained_layout=True)
    t_ms = tr.t * 1e3
    ax = axes[0, 0]
    ax.plot(t_ms, tr.floor / tr.g, color="0.45", lw=1.4, label="floor (airplane)")
    ax.plot(t_ms, tr.occupant / tr.g, color="C3", lw=1.8, label="occupant (seat force / mass)")
    ax.plot(
        tr.peak_time * 1e3,
        tr.peak_g,
        "o",
        color="C3",
        ms=6,
        label=f"peak {tr.peak_g:.1f} g at {tr.peak_time * 1e3:.0f} ms",
    )
    _event_lines(ax, tr)
    ax.set(xlabel="time (ms)", ylabel="deceleration (g)", title="Deceleration")
    ax.legend(loc="best", fontsize=8)

    ax = axes[0, 1]
    ax.plot(t_ms, tr.x * 1e3, color="C0", lw=1.8, label="distortion x")
    ax.plot(t_ms, tr.x_max * 1e3, color="C0", lw=1.0, ls="--", label="largest so far")
    ax.axhline(tr.max_stroke * 1e3, color="C0", lw=0.6, ls=":")
    if stroke_limit is not None:
        ax.axhline(
            stroke_limit * 1e3,
            color="C3",
            lw=1.2,
            ls="--",
            label=f"stroke limit {stroke_limit * 1e3:.0f} mm ({stroke_limit / 0.0254:.1f} in)",
        )
    ax.set(
        xlabel="time (ms)",
        ylabel="distortion (mm)",
        title=f"Seat distortion (max {tr.max_stroke * 1e3:.0f} mm"
        f" = {tr.max_stroke / 0.0254:.2f} in)",
    )
    sec = ax.secondary_yaxis("right", functions=(lambda mm: mm / 25.4, lambda inch: inch * 25.4))
    sec.set_ylabel("distortion (in)")
    ax.legend(loc="lower right", fontsize=8)

    ax = axes[1, 0]
    ax.plot(t_ms, tr.work + tr.initial_stored, color="k", lw=1.6, label="work of the floor")
    ax.plot(t_ms, tr.kinetic, color="C2", label="kinetic (relative)")
    ax.plot(t_ms, tr.stored, color="C0", label="stored elastic")
    ax.plot(t_ms, tr.plastic, color="C1", label="plastic (beyond elastic limit)")
    if np.any(tr.viscous > 0):
        ax.plot(t_ms, tr.viscous, color="C4", label="viscous")
    ax.set(
        xlabel="time (ms)",
        ylabel="energy (J)",
        title=f"Energy (balance residual {tr.energy_residual():.1e})",
    )
    ax.legend(loc="upper left", fontsize=8)

    ax = axes[1, 1]
    ax.plot(tr.x * 1e3, tr.force / 1e3, color="C3", lw=1.6)
    ax.set(xlabel="distortion (mm)", ylabel="seat force (kN)", title="Force–distortion path")
    sec = ax.secondary_yaxis(
        "right",
        functions=(lambda kn: kn * 1e3 / (tr.mass * tr.g), lambda gs: gs * tr.mass * tr.g / 1e3),
    )
    sec.set_ylabel("seat force (g of occupant mass)")
    for a in axes.flat:
        a.grid(True, alpha=0.3)
    verdict = "BROKE" if tr.broke else ("bottomed" if tr.bottomed else "held")
    heading = title or f"Seat response: {verdict}"
    fig.suptitle(heading + (f"\n{design}" if design else ""), fontsize=12)
    return fig


def _event_lines(ax, tr: Trajectory, most: int = 12) -> None:
    """A thin line at each event of the force law, labelled with its kind at the top (the
    first ``most`` of them; later ones unlabelled, so that labels never pile up)."""
    marked = [e for e in tr.events if e.kind in _MARKED]
    for k, e in enumerate(marked):
        ax.axvline(e.t * 1e3, color="0.8", lw=0.8, zorder=0)
        if k < most:
            ax.text(
                e.t * 1e3,
                1.0,
                f" {e.kind}",
                transform=ax.get_xaxis_transform(),
                rotation=90,
                va="top",
                ha="right",
                fontsize=7,
                color="0.4",
            )


def plot_step(pulse: Pulse) -> float:
    """The output spacing of a time history that is to be plotted.

    Peaks and events are exact on any output grid; only a figure needs a fine one.

    Parameters
    ----------
    pulse : seatopt.pulses.Pulse
        The floor pulse of the run.

    Returns
    -------
    float
        Seconds between output points: about 2000 points over the pulse.
    """
    return max(pulse.end, 1e-3) / 2000


_FORCES = ("strength", "plateau", "preload", "crush_force")
_LENGTHS = ("break_stroke", "stroke")


def design_text(design: dict[str, float], weight: float) -> str:
    """A design's parameters on one line, for the heading of a figure.

    Parameters
    ----------
    design : dict
        One axis's design {parameter: SI value}.
    weight : float
        The occupant's weight (N), the unit of a force in g.

    Returns
    -------
    str
        Forces in N and in g of the weight, lengths in mm, frequencies in Hz; other
        parameters are left out.
    """
    parts = []
    for name, value in design.items():
        label = name.replace("_", " ")
        if name in _FORCES:
            parts.append(f"{label} {value:.5g} N ({value / weight:.3g} g)")
        elif name in _LENGTHS:
            parts.append(f"{label} {value * 1e3:.4g} mm")
        elif name.endswith("frequency"):
            parts.append(f"{label} {value:.4g} Hz")
    return ", ".join(parts)


def solution_plots(
    sizing: Sizing, result: SizingResult, out: Path, fmt: str = "png"
) -> tuple[list[str], list[str]]:
    """Each load case's exact time history at a sizing result's design.

    A secondary pulse starts at the worst time the result found.

    Parameters
    ----------
    sizing : seatopt.sizing.Sizing
        The sizing problem.
    result : seatopt.sizing.SizingResult
        Its answer; without a design nothing is written.
    out : Path
        The folder to write into (it must exist).
    fmt : str
        The figures' format: png, svg or pdf.

    Returns
    -------
    figures : list of str
        The paths of ``time-history-N.<fmt>``, the figures with the stroke limit and the
        design drawn, N counting the load cases from 1.
    tables : list of str
        The paths of ``time-history-N.csv``, the same runs as tables.
    """
    from .sizing.exact import scenario_pulse

    figures: list[str] = []
    tables: list[str] = []
    if not result.design:
        return figures, tables
    for i, (case, lc) in enumerate(zip(sizing.load_cases, result.load_cases, strict=True)):
        axis = sizing.axis(case.axis)
        seat = axis.seat(result.design[axis.name], sizing.mass, 1e-4)
        pulse = scenario_pulse(case, lc["worst_secondary_start_s"])
        tr = simulate(
            seat,
            pulse,
            mass=sizing.mass,
            weight=case.weight,
            v0=case.v0,
            g=sizing.g,
            dt_out=plot_step(pulse),
        )
        fig = time_history(
            tr,
            title=f"{case.name}: optimum, exact simulation",
            stroke_limit=axis.stroke_limit,
            design=design_text(result.design[axis.name], sizing.mass * sizing.g),
        )
        path = out / f"time-history-{i + 1}.{fmt}"
        save_figure(fig, path)
        figures.append(str(path))
        table = out / f"time-history-{i + 1}.csv"
        write_atomic(table, tr.to_csv())
        tables.append(str(table))
    return figures, tables
