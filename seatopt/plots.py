"""Matplotlib figures.  Every function returns a Figure and never calls ``show()``."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .simulate import Trajectory  # noqa: E402

__all__ = ["time_history"]

_MARKED = ("yield", "crush", "bottoming", "preload", "unloading", "break", "contact")


def time_history(
    tr: Trajectory,
    title: str = "",
    stroke_limit: float | None = None,
    design: str = "",
) -> Figure:
    """Floor and occupant deceleration, distortion, energies and the force–distortion loop.

    Deceleration in g (``tr.g``), time in ms, distortion in mm and inches, energy in J.
    The force law's events are drawn as labelled lines; ``stroke_limit`` (m), if given,
    on the distortion panel, and ``design`` (a line of text: the seat's parameters) under
    the title.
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
