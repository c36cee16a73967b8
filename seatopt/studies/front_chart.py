"""The chart of a Pareto front: its points, the physical limit and the report's design seat.

:func:`figure` draws a computed :class:`~seatopt.studies.front.Front` as an engineering
chart (strokes in mm with inches opposite).  Two overlays put the front in context:

- :func:`limit_overlay`: the limiting-performance bound of :mod:`seatopt.bounds`, drawn
  where the axes allow: the least peak any seat (passive or active) can reach with a
  stroke, a curve on a stroke–peak chart, a floor on a peak–mass chart (at the axis's
  stroke limit), and the least stroke for the axis's peak limit on a stroke–mass chart;
  :func:`x_span` gives the stroke range its curve should cover;
- :func:`design_chart_points`: the seat of the report's design example (Figs. 15a–15b),
  by the report's method and simulated exactly, on a stroke–peak chart of its pulse.
"""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..physics.units import G0
from ..problem import SizingProblem
from ..sizing import Sizing
from .front import QUANTITIES, Front, FrontSpec, display, split_quantity

__all__ = ["limit_overlay", "design_chart_points", "figure", "x_span"]


# --------------------------------------------------------------------------- the overlays


_LIMIT_DT = 2e-4  # s; the bound's zoh scheme at 0.2 ms differs from 0.1 ms by ~1e-6


def limit_overlay(sizing: Sizing, spec: FrontSpec, x_range=None, count: int = 25) -> dict | None:
    """The physical limit where the front's axes allow it (see the module docstring).

    Each load case's bound is a lower bound for that case (a secondary pulse at its nominal
    start is one member of its family), so the largest over the load cases of the swept
    axis bounds every seat that must meet them all.

    Parameters
    ----------
    sizing : Sizing
        The front's problem (its load cases, occupant mass and limits).
    spec : FrontSpec
        The front: which quantities it plots, which axes it limits.
    x_range : tuple of float, optional
        (least, largest) stroke in m the curve of a stroke–peak chart covers
        (:func:`x_span`); default the ε range.
    count : int
        Number of strokes on that curve.

    Returns
    -------
    dict or None
        ``{"kind": "curve", "stroke_m": [...], "peak_g": [...]}`` (stroke–peak chart),
        ``{"kind": "peak_floor", "peak_g": P, "stroke_m": S}`` (peak–mass chart, the
        least peak with the axis's stroke limit S), ``{"kind": "stroke_floor",
        "stroke_m": S, "peak_g": P}`` (stroke–mass chart with a peak limit P), or None.
    """
    from ..bounds import bound_curve, peak_bound, stroke_bound

    pair = {split_quantity(spec.x)[0], split_quantity(spec.y)[0]}
    axis = sizing.axis(spec.axes[0])
    cases = [c for c in sizing.load_cases if c.axis in spec.axes]
    kw = lambda c: dict(mass=sizing.mass, weight=c.weight, v0=c.v0, g=sizing.g, dt=_LIMIT_DT)  # noqa: E731
    if pair == {"stroke", "peak_g"}:
        lo, hi = x_range if x_range is not None else (spec.limits[0], spec.limits[-1])
        strokes = np.linspace(lo, hi, count)
        peaks = np.max([bound_curve(c.pulse, strokes, **kw(c)).peak_g for c in cases], axis=0)
        return {"kind": "curve", "stroke_m": strokes.tolist(), "peak_g": peaks.tolist()}
    if pair == {"peak_g", "mass"}:
        cases = [c for c in sizing.load_cases]
        least = max(
            peak_bound(c.pulse, sizing.axis(c.axis).stroke_limit, **kw(c)).peak_g for c in cases
        )
        return {"kind": "peak_floor", "peak_g": float(least), "stroke_m": axis.stroke_limit}
    if axis.peak_limit is None:
        return None
    least = max(stroke_bound(c.pulse, axis.peak_limit, **kw(c)).stroke for c in cases)
    return {"kind": "stroke_floor", "stroke_m": float(least), "peak_g": axis.peak_limit / sizing.g}


def design_chart_points(problem: SizingProblem, sizing: Sizing, spec: FrontSpec) -> list[dict]:
    """The report's design-chart seat on a stroke–peak chart, where it applies.

    It applies to a single load case in Table I's 80 ft/s transport pulse on the
    longitudinal axis, the pulse the report's design example (Figs. 15a–15b,
    ``problems/design-chart-transport-80.toml``) is for.  Two points: the report's own
    figures for its 28 g, 11½ cps seat (peak = strength, the seat yields; stroke = the
    elastic distortion F_d/k plus E/F_d with E from Eq. 8b), and the same seat simulated
    exactly in this problem's pulse.  The report's g is 32 ft/s²; the chart's is standard.

    Parameters
    ----------
    problem : SizingProblem
        The problem file as read (its pulse and where it lies: the design-chart file is
        looked for beside it).
    sizing : Sizing
        The problem built from it (its load case and g for the exact simulation).
    spec : FrontSpec
        The front; only a stroke–peak front gets the points.

    Returns
    -------
    list of dict
        ``label``, ``stroke_m``, ``peak_g`` (standard g); empty where it does not apply.
    """
    from ..naca1332 import design_chart
    from ..physics import seats
    from ..physics.simulate import simulate

    if {split_quantity(spec.x)[0], split_quantity(spec.y)[0]} != {"stroke", "peak_g"}:
        return []
    if len(problem.load_cases) != 1 or problem.load_cases[0].axis != "longitudinal":
        return []
    p = problem.load_cases[0].pulse
    column = p.column if p.column is not None else round((p.delta_v or 0.0) / 0.3048)
    if (p.kind, p.category, column, p.direction) != ("table_i", "transport", 80, "longitudinal"):
        return []
    path = _design_chart_file(problem.source)
    if path is None:
        return []
    config = design_chart.load(path)
    f0 = config.family.frequency
    if f0 is None:
        raise ValueError(f"{path}: the design example's family names no frequency")
    # The report's method at f0 alone: the file's pulse and family, one frequency (f0 and
    # a neighbour, as the grid needs two), no exact runs.
    data = tomllib.loads(path.read_text())
    data["frequencies"] = {"min": f"{f0} Hz", "max": f"{1.01 * f0} Hz", "count": 2}
    data["exact"] = {"enabled": False}
    chart = design_chart.design_chart(design_chart.from_dict(data, str(path)))
    m = config.occupant.mass
    f_d = float(chart.strength[0])
    k = seats.stiffness_from_frequency(f0, m)
    report = {
        "label": f"report's design ({f_d / (m * config.g):.0f} g, {f0:g} cps): its method",
        "stroke_m": f_d / k + float(chart.energy_report[0]) / f_d,
        "peak_g": f_d / m / G0,
    }
    case = sizing.load_cases[0]
    tr = simulate(seats.ElasticPlastic(stiffness=k, strength=f_d), case.pulse, mass=m, g=sizing.g)
    exact = {
        "label": "report's design: exact simulation in this pulse",
        "stroke_m": float(tr.max_stroke),
        "peak_g": float(tr.peak_g),
    }
    return [report, exact]


def _design_chart_file(source: str) -> Path | None:
    """The shipped design-chart file: beside the problem file, else in the repository."""
    name = "design-chart-transport-80.toml"
    for folder in (
        Path(source).parent if source else None,
        Path(__file__).parents[1] / "problems",
    ):
        if folder is not None and (folder / name).is_file():
            return folder / name
    return None


# --------------------------------------------------------------------------- the chart


# The markers of each mark (keyword arguments of matplotlib's ``Axes.plot``).
_STYLE: dict[str, dict[str, Any]] = {
    "front": dict(marker="o", color="C0", ms=6, ls="none", label="front (verified)"),
    "dominated": dict(
        marker="o", mfc="none", color="0.45", ms=7, ls="none", label="dominated (verified)"
    ),
    "unverified": dict(marker="^", color="C1", ms=7, ls="none", label="unverified"),
    "infeasible": dict(marker="v", color="C3", ms=7, ls="none", label="infeasible"),
    "failed": dict(marker="X", color="C3", ms=8, ls="none", label="failed"),
    "error": dict(marker="X", color="k", ms=8, ls="none", label="error"),
}


def _label(name: str) -> str:
    base, axis = split_quantity(name)
    where = f" ({axis})" if axis else ""
    unit = {"stroke": "mm", "peak_g": "g", "mass": "kg"}[base]
    return f"{QUANTITIES[base][0]}{where} ({unit})"


def figure(
    front: Front,
    limit: dict | None = None,
    design_points: list[dict] | None = None,
    title: str = "",
):
    """The front as an engineering chart.

    Verified non-dominated points joined in order; dominated, unverified and failed points
    drawn with their own markers (a point without a design as a tick at its ε on the swept
    axis's edge); the physical limit (:func:`limit_overlay`) shaded "no seat can lie here";
    the report's design-chart seat and the shipped problem's optimum marked.  Strokes in
    mm with inches on the opposite axis.  Drawn with matplotlib's Agg backend (headless).

    Parameters
    ----------
    front : Front
        The computed front.
    limit : dict, optional
        The physical limit to draw (:func:`limit_overlay`).
    design_points : list of dict, optional
        The report's design-chart seat (:func:`design_chart_points`).
    title : str
        The chart's title (default: the front's title, else "Pareto front"); a second line
        names the objective, the limit and the counts of the marks.

    Returns
    -------
    matplotlib.figure.Figure
        The chart, 9 × 6.2 in.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import transforms

    spec = front.spec
    fig, ax = plt.subplots(figsize=(9, 6.2), constrained_layout=True)
    pts = front.points
    line = sorted((p for p in pts if p["mark"] == "front"), key=lambda p: p["x"])
    if line:
        ax.plot(
            display(spec.x, [p["x"] for p in line]),
            display(spec.y, [p["y"] for p in line]),
            "-",
            color="C0",
            lw=1.4,
            zorder=2,
        )
    for mark, style in _STYLE.items():
        with_xy = [p for p in pts if p["mark"] == mark and p["x"] is not None]
        if with_xy:
            ax.plot(
                display(spec.x, [p["x"] for p in with_xy]),
                display(spec.y, [p["y"] for p in with_xy]),
                zorder=3,
                **style,
            )
    _draw_unplaced(ax, spec, [p for p in pts if p["x"] is None], transforms)
    shade = _draw_limit(ax, spec, limit)
    for k, dp in enumerate(design_points or []):
        xy = {"stroke": dp["stroke_m"], "peak_g": dp["peak_g"]}
        ax.plot(
            display(spec.x, xy[split_quantity(spec.x)[0]]),
            display(spec.y, xy[split_quantity(spec.y)[0]]),
            marker="D" if k == 0 else "s",
            color="C2",
            mfc="none" if k == 0 else "C2",
            ms=8,
            ls="none",
            label=dp["label"],
            zorder=4,
        )
    opt = front.optimum
    if opt is not None and opt["x"] is not None:
        ax.plot(
            display(spec.x, opt["x"]),
            display(spec.y, opt["y"]),
            marker="*",
            color="C3",
            ms=16,
            mec="k",
            ls="none",
            label=f"shipped problem's optimum ({opt['status']})",
            zorder=5,
        )
    xl, yl = ax.get_xlim(), ax.get_ylim()
    shade(xl, yl)
    ax.set_xlim(xl)
    ax.set_ylim(yl)
    ax.set_xlabel(_label(spec.x))
    ax.set_ylabel(_label(spec.y))
    for name, which in ((spec.x, "x"), (spec.y, "y")):
        if split_quantity(name)[0] == "stroke":
            if which == "x":
                sec = ax.secondary_xaxis("top", functions=(_mm_to_in, _in_to_mm))
                sec.set_xlabel("stroke (in)")
            else:
                sec = ax.secondary_yaxis("right", functions=(_mm_to_in, _in_to_mm))
                sec.set_ylabel("stroke (in)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    swept = "stroke" if spec.swept == "stroke" else "peak"
    counts = ", ".join(f"{v} {k}" for k, v in front.counts().items())
    ax.set_title(
        (title or front.title or "Pareto front")
        + f"\nminimum {spec.objective.replace('_g', '')} for each {swept} limit: {counts}",
        fontsize=10,
    )
    return fig


def _mm_to_in(mm):
    return np.asarray(mm) / 25.4


def _in_to_mm(inch):
    return np.asarray(inch) * 25.4


def _draw_unplaced(ax, spec: FrontSpec, pts: list[dict], transforms) -> None:
    """Points without a design: a marker at ε on the swept quantity's axis edge."""
    if not pts:
        return
    on_x = split_quantity(spec.x)[0] == spec.swept
    values = display(spec.swept_name, [p["limit"] for p in pts])
    if on_x:
        trans = transforms.blended_transform_factory(ax.transData, ax.transAxes)
        xy = (values, np.full(len(pts), 0.03))
    else:
        trans = transforms.blended_transform_factory(ax.transAxes, ax.transData)
        xy = (np.full(len(pts), 0.03), values)
    for mark in ("failed", "error", "infeasible", "unverified"):
        sel = [k for k, p in enumerate(pts) if p["mark"] == mark]
        if sel:
            style = dict(_STYLE[mark], label=f"{_STYLE[mark]['label']} (no design; at its limit)")
            ax.plot(xy[0][sel], xy[1][sel], transform=trans, clip_on=False, **style)


def _draw_limit(ax, spec: FrontSpec, limit: dict | None):
    """Draw the limit's line; return a function that shades the region no seat can reach
    once the axes' ranges are known (the shading must not widen them)."""
    if limit is None:
        return lambda xl, yl: None
    hatch = dict(color="0.85", alpha=0.6, zorder=0)
    text = "no seat can lie in the shaded region (seatopt.bounds)"
    if limit["kind"] == "curve":
        xy = {"stroke": np.asarray(limit["stroke_m"]), "peak_g": np.asarray(limit["peak_g"])}
        xs = display(spec.x, xy[split_quantity(spec.x)[0]])
        ys = display(spec.y, xy[split_quantity(spec.y)[0]])
        order = np.argsort(xs)
        xs, ys = xs[order], ys[order]
        ax.plot(xs, ys, "k--", lw=1.4, label="least peak of any seat (LP bound)", zorder=1)
        if split_quantity(spec.y)[0] == "peak_g":
            return lambda xl, yl: ax.fill_between(xs, yl[0], ys, label=text, **hatch)
        return lambda xl, yl: ax.fill_betweenx(ys, xl[0], xs, label=text, **hatch)
    if limit["kind"] == "peak_floor":
        v, name = limit["peak_g"], "peak_g"
        what = f"least peak of any seat with {limit['stroke_m'] * 1e3:.0f} mm: {v:.2f} g"
    else:
        v, name = limit["stroke_m"], "stroke"
        what = f"least stroke of any seat within {limit['peak_g']:.1f} g: {v * 1e3:.0f} mm"
    d = float(display(name, v))
    if split_quantity(spec.x)[0] == name:
        ax.axvline(d, color="k", ls="--", lw=1.4, label=what)
        return lambda xl, yl: ax.axvspan(min(xl[0], d), d, label=text, **hatch)
    ax.axhline(d, color="k", ls="--", lw=1.4, label=what)
    return lambda xl, yl: ax.axhspan(min(yl[0], d), d, label=text, **hatch)


def x_span(front: Front, design_points: Sequence[dict] = ()) -> tuple[float, float] | None:
    """The stroke range the limit curve of a front's figure should cover.

    Parameters
    ----------
    front : Front
        The computed front.
    design_points : sequence of dict
        The design-chart points drawn with it (:func:`design_chart_points`).

    Returns
    -------
    tuple of float or None
        (least, largest) stroke in m over the ε range, every point and the design-chart
        points, the least lowered by a tenth; None if the front does not limit the
        stroke.
    """
    spec = front.spec
    if spec.swept != "stroke":
        return None
    base = "x" if split_quantity(spec.x)[0] == "stroke" else "y"
    vals = [p[base] for p in front.points if p[base] is not None] + list(spec.limits)
    vals += [d["stroke_m"] for d in design_points]
    if front.optimum and front.optimum[base] is not None:
        vals.append(front.optimum[base])
    return min(vals) * 0.9, max(vals)
