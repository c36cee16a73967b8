"""Engineering reports of sizing problems: one self-contained HTML page and a Markdown twin.

``seatopt report problems/X.toml --out reports/X`` writes

- ``report.html``: every figure embedded as a ``data:`` URI, the style sheet inline, no
  script and no reference outside the page (it opens offline, and can be mailed);
- ``README.md``: the same content, with the figures as PNG files beside it;
- the figures (``pulses.png``, ``time-history-N.png``, ``pareto.png``) and the data
  (``result.json``, ``pareto.json``, ``pareto.csv``).

Content: the problem in words and units; the floor pulses; the optimal design; the exact
figures per load case; time histories (floor and occupant deceleration, stroke, energy);
active constraints with what relaxing each is worth (IPOPT's multipliers); the Pareto front
(:mod:`seatopt.studies.pareto`) with the physical limit; and the gap between the optimum and the
limit no seat can beat (:mod:`seatopt.bounds`).

The page is built from one list of blocks (headings, paragraphs, tables, figures), rendered
twice, so that the HTML page and the Markdown twin cannot drift apart.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..physics.units import G0
from ..problem import SizingProblem, build_sizing, load_sizing
from ..sizing import Sizing, SizingResult, limit_unit, starts_text, worth_text

__all__ = ["Block", "CHECKPOINT", "render_html", "render_markdown", "build_report"]

CHECKPOINT = "report.checkpoint.jsonl"
"""The file in a report's folder that holds its front's finished points until it is
complete."""

IN = 0.0254
LBF = 4.4482216152605
FT_LB = 1.3558179483314004


# --------------------------------------------------------------------------- blocks


@dataclass(frozen=True)
class Block:
    """One piece of the report, rendered alike in HTML and Markdown.

    Parameters
    ----------
    kind : str
        ``"h1"``, ``"h2"`` (headings), ``"p"`` (a paragraph), ``"table"`` or ``"figure"``.
    text : str
        The heading's or paragraph's text (``**bold**`` and ```code``` are kept as
        Markdown and rendered in HTML), or a figure's caption.
    header : tuple of str
        A table's column headings.
    rows : tuple of tuple of str
        A table's rows, each as many cells as ``header``.
    name : str
        A figure's PNG file name, beside the report (the Markdown links to it).
    png : bytes
        A figure's PNG image (the HTML embeds it).
    """

    kind: str
    text: str = ""
    header: tuple[str, ...] = ()
    rows: tuple[tuple[str, ...], ...] = ()
    name: str = ""
    png: bytes = b""


_CSS = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; border-bottom: 2px solid #444; padding-bottom: .2em; }
h2 { font-size: 1.25em; margin-top: 1.8em; border-bottom: 1px solid #bbb; }
table { border-collapse: collapse; margin: .8em 0; font-size: .92em; }
th, td { border: 1px solid #bbb; padding: .25em .6em; text-align: left; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .9em; color: #555; }
code { background: #f3f3f3; padding: 0 .2em; }
"""


def _inline_html(text: str) -> str:
    """Escape, then render the two Markdown marks the blocks use: **bold** and `code`."""
    out = []
    for k, part in enumerate(html.escape(text).split("`")):
        if k % 2:
            out.append(f"<code>{part}</code>")
        else:
            bold = part.split("**")
            out.append("".join(f"<b>{b}</b>" if j % 2 else b for j, b in enumerate(bold)))
    return "".join(out)


def _is_number(cell: str) -> bool:
    try:
        float(cell.split()[0].replace("−", "-"))
    except (ValueError, IndexError):
        return False
    return True


def render_html(blocks: list[Block], title: str) -> str:
    """The report as one self-contained HTML page.

    Parameters
    ----------
    blocks : list of Block
        The report's content, in order.
    title : str
        The page's title.

    Returns
    -------
    str
        The page: inline style, figures as base64 ``data:`` URIs, no script.
    """
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{_CSS}</style></head><body>",
    ]
    for b in blocks:
        if b.kind in ("h1", "h2"):
            parts.append(f"<{b.kind}>{_inline_html(b.text)}</{b.kind}>")
        elif b.kind == "p":
            parts.append(f"<p>{_inline_html(b.text)}</p>")
        elif b.kind == "table":
            head = "".join(f"<th>{_inline_html(h)}</th>" for h in b.header)
            # Right-align a column of numbers only (a column that mixes words and numbers
            # reads better aligned left).
            numeric = [all(_is_number(r[j]) for r in b.rows) for j in range(len(b.header))]
            body = "".join(
                "<tr>"
                + "".join(
                    f'<td class="num">{_inline_html(c)}</td>'
                    if numeric[j]
                    else f"<td>{_inline_html(c)}</td>"
                    for j, c in enumerate(row)
                )
                + "</tr>"
                for row in b.rows
            )
            parts.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
        elif b.kind == "figure":
            data = base64.b64encode(b.png).decode("ascii")
            parts.append(
                f'<figure><img src="data:image/png;base64,{data}" alt="{html.escape(b.text)}">'
                f"<figcaption>{_inline_html(b.text)}</figcaption></figure>"
            )
        else:
            raise ValueError(f"report: unknown block kind {b.kind!r}")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|")


def render_markdown(blocks: list[Block]) -> str:
    """The report as Markdown, the twin of :func:`render_html`.

    Parameters
    ----------
    blocks : list of Block
        The report's content, in order.

    Returns
    -------
    str
        The same blocks in Markdown, figures as links to their PNG files.
    """
    lines: list[str] = []
    for b in blocks:
        if b.kind == "h1":
            lines += [f"# {b.text}", ""]
        elif b.kind == "h2":
            lines += [f"## {b.text}", ""]
        elif b.kind == "p":
            lines += [b.text, ""]
        elif b.kind == "table":
            lines.append("| " + " | ".join(_md_cell(h) for h in b.header) + " |")
            lines.append("|" + "---|" * len(b.header))
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in b.rows]
            lines.append("")
        elif b.kind == "figure":
            lines += [f"![{b.text}]({b.name})", "", f"*{b.text}*", ""]
        else:
            raise ValueError(f"report: unknown block kind {b.kind!r}")
    return "\n".join(lines)


def _png(fig, dpi: int = 110) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return buf.getvalue()


# --------------------------------------------------------------------------- formatting


def _force(v: float, sizing: Sizing) -> str:
    return f"{v:.5g} N ({v / (sizing.mass * sizing.g):.2f} g, {v / LBF:.0f} lbf)"


def _length(v: float) -> str:
    return f"{v * 1e3:.1f} mm ({v / IN:.2f} in)"


_PARAMS = {
    "strength": ("strength F_d (yield force)", "force"),
    "plateau": ("plateau force after yield", "force"),
    "preload": ("preload", "force"),
    "crush_force": ("crush force", "force"),
    "natural_frequency": ("natural frequency f_n", "Hz"),
    "soft_frequency": ("soft-stage frequency", "Hz"),
    "break_stroke": ("break stroke", "length"),
    "stroke": ("absorber stroke", "length"),
    "stiffness": ("stiffness k", "N/m"),
}


def _param_value(key: str, v: float, sizing: Sizing) -> str:
    kind = _PARAMS.get(key, (key, ""))[1]
    if kind == "force":
        return _force(v, sizing)
    if kind == "length":
        return "never" if math.isinf(v) else _length(v)
    if kind == "Hz":
        return f"{v:.4g} Hz"
    if kind == "N/m":
        return f"{v:.4g} N/m ({v * IN / LBF:.4g} lbf/in)"
    return f"{v:.6g}"


def _energy(v: float) -> str:
    return f"{v:.0f} J ({v / FT_LB:.0f} ft-lb)"


def _pulse_words(pulse) -> str:
    return (
        f"peak {pulse.peak / G0:.1f} g, {pulse.duration * 1e3:.0f} ms, "
        f"ΔV {pulse.delta_v:.2f} m/s ({pulse.delta_v / 0.3048:.1f} ft/s)"
    )


# --------------------------------------------------------------------------- sections


def _problem_blocks(problem: SizingProblem, sizing: Sizing) -> list[Block]:
    from ..sizing import Var

    goal = (
        "the worst peak occupant deceleration over the load cases"
        if sizing.objective == "peak_g"
        else "the seat's mass"
    )
    blocks = [
        Block("h2", "The problem"),
        Block(
            "p",
            f"Choose the seat's free parameters to minimise {goal}, for an occupant of "
            f"{sizing.mass:.1f} kg ({sizing.mass / 0.45359237:.0f} lb), within the stroke "
            "available on each axis and its peak tolerance, without breaking or bottoming "
            "the seat. Every figure below is the exact simulator's (event-driven, "
            "`seatopt.simulate`), not the optimiser's smooth model. "
            f"Source: `{problem.source}`.",
        ),
    ]
    rows = []
    for a in sizing.axes:
        for key, v in a.params.items():
            name = _PARAMS.get(key, (key, ""))[0]
            if isinstance(v, Var):
                value = (
                    f"free: {_param_value(key, v.lo, sizing)} to {_param_value(key, v.hi, sizing)}"
                )
            else:
                value = f"fixed: {_param_value(key, v, sizing)}"
            rows.append((a.name, a.law, name, value))
        rows.append((a.name, a.law, "stroke available", _length(a.stroke_limit)))
        peak = "none" if a.peak_limit is None else f"{a.peak_limit / sizing.g:.1f} g"
        rows.append((a.name, a.law, "peak tolerance", peak))
    blocks.append(
        Block("table", header=("axis", "force law", "quantity", "value"), rows=tuple(rows))
    )
    cases = []
    for c in sizing.load_cases:
        timing = "worst start of the secondary pulse" if c.worst else "as given"
        cases.append((c.name, c.axis, _pulse_words(c.pulse), "on" if c.weight else "off", timing))
    blocks.append(
        Block(
            "table",
            header=("load case", "axis", "floor pulse", "occupant weight", "secondary timing"),
            rows=tuple(cases),
        )
    )
    if sizing.objective == "mass":
        mm = sizing.mass_model
        sea = "none" if math.isinf(mm.sea) else f"{mm.sea / 1e3:.4g} kJ/kg"
        blocks.append(
            Block(
                "p",
                f"Mass model: {mm.base:.3g} kg + {mm.per_strength * 1e3:.3g} kg/kN × force "
                f"+ energy capacity / specific energy absorption ({sea})"
                + (
                    f" + {mm.per_stiffness:.3g} kg per N/m of stiffness"
                    if mm.per_stiffness
                    else ""
                )
                + ".",
            )
        )
    return blocks


def _pulse_figure(sizing: Sizing, record: dict) -> bytes:
    """The floor pulses; a secondary pulse free to start anywhere is drawn where it hurts
    the optimum most (the exact worst start), with the window it may start in shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..sizing.exact import scenario_pulse as _scenario_pulse

    worst = [lc.get("worst_secondary_start_s") for lc in record.get("load_cases") or []]
    worst += [None] * (len(sizing.load_cases) - len(worst))
    fig, ax = plt.subplots(figsize=(9, 4.2), constrained_layout=True)
    for k, (c, start) in enumerate(zip(sizing.load_cases, worst, strict=True)):
        pulse, label = c.pulse, f"{c.name} ({c.axis})"
        if c.worst and start is not None:
            pulse = _scenario_pulse(c, start)
            label += f", secondary at the optimum's worst start {start * 1e3:.0f} ms"
        t = np.linspace(0.0, pulse.end * 1.05, 1500)
        ax.plot(t * 1e3, pulse(t) / G0, color=f"C{k}", lw=1.6, label=label)
        if c.worst and hasattr(c.pulse, "secondary_window"):
            lo, hi = c.pulse.secondary_window()
            ax.axvspan(
                lo * 1e3,
                hi * 1e3,
                color=f"C{k}",
                alpha=0.08,
                label=f"{c.name}: the secondary pulse may start here",
            )
    ax.set(xlabel="time (ms)", ylabel="floor deceleration (g)", title="Floor pulses")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return _png(fig)


def _design_blocks(sizing: Sizing, record: dict) -> list[Block]:
    obj = record.get("objective") or {}
    status = record["status"]
    blocks = [Block("h2", "The optimum")]
    verdict = "verified by the exact simulator" if record["verified"] else "NOT verified"
    if obj:
        blocks.append(
            Block(
                "p",
                f"**{obj['name']} = {obj['value']:.4g} {obj['unit']}**: status {status} "
                f"({record.get('message')}), {verdict}; solved in "
                f"{record['solve_time_s']:.1f} s.",
            )
        )
    else:
        blocks.append(Block("p", f"No design: status {status} ({record.get('message')})."))
        return blocks
    rows = []
    for axis, d in record["design"].items():
        for key, v in d.items():
            rows.append((axis, _PARAMS.get(key, (key, ""))[0], _param_value(key, v, sizing)))
    blocks.append(Block("table", header=("axis", "parameter", "value"), rows=tuple(rows)))
    cases = []
    for lc in record["load_cases"]:
        start = starts_text(lc)
        cases.append(
            (
                lc["name"],
                f"{lc['peak_g']:.2f} g",
                _length(lc["max_stroke_m"]),
                _energy(lc["post_elastic_energy_J"]),
                start or "–",
                "yes" if lc["broke"] else "no",
            )
        )
    blocks.append(
        Block(
            "table",
            header=(
                "load case",
                "peak occupant deceleration",
                "largest stroke",
                "energy beyond elastic",
                "worst secondary start",
                "broke",
            ),
            rows=tuple(cases),
        )
    )
    return blocks


def _active_blocks(record: dict) -> list[Block]:
    active = record.get("active") or []
    blocks = [Block("h2", "Active constraints and what relaxing them is worth")]
    if not active:
        blocks.append(Block("p", "No constraint is active at the optimum."))
        return blocks
    rows = []
    for a in active:
        worth = worth_text(a)  # handles a DRI limit too
        rows.append(
            (
                a["constraint"],
                a["axis"],
                f"{a['multiplier']:.4g}",
                f"{a['d_objective_d_limit']:+.4g} {a['unit']} per {limit_unit(a)}",
                worth,
            )
        )
    blocks += [
        Block(
            "p",
            "IPOPT's multiplier λ of each active limit (scaled so that the limit is 1), "
            "the derivative of the optimum with respect to the limit's value, d objective "
            "/ d limit = −λ·(objective scale)/(limit), and what relaxing the limit is "
            "worth: the objective's change per unit of room given (a stroke or peak limit "
            "raised, a bound at its max raised, a bound at its min lowered), negative "
            "where the room lowers the objective.",
        ),
        Block(
            "table",
            header=(
                "constraint",
                "axis",
                "multiplier λ",
                "d objective / d limit",
                "relaxing it is worth",
            ),
            rows=tuple(rows),
        ),
    ]
    return blocks


def _gap_blocks(sizing: Sizing, record: dict) -> list[Block]:
    """The optimum's peak beside the least peak any seat could reach with the same stroke."""
    from ..bounds import peak_bound

    blocks = [Block("h2", "Gap to the physical limit")]
    if not record.get("load_cases"):
        blocks.append(Block("p", "No design, so no gap to report."))
        return blocks
    rows = []
    for case, lc in zip(sizing.load_cases, record["load_cases"], strict=True):
        stroke = sizing.axis(case.axis).stroke_limit
        b = peak_bound(
            case.pulse, stroke, mass=sizing.mass, weight=case.weight, v0=case.v0, g=sizing.g
        )
        gap = lc["peak_g"] - b.peak_g
        rows.append(
            (
                case.name,
                _length(stroke),
                f"{b.peak_g:.2f} g",
                f"{lc['peak_g']:.2f} g",
                f"{gap:+.2f} g ({100 * gap / b.peak_g:+.1f} %)",
            )
        )
    blocks += [
        Block(
            "p",
            "The least peak occupant deceleration any seat — passive, hysteretic or active — "
            "can give within the stroke available (a linear program over force histories, "
            "`seatopt.bounds`, 0.1 ms steps; the secondary pulse at its given start, one "
            "member of its family, so a lower bound for the worst start too)."
            + (
                " The optimum minimises the mass, not the peak: the gap says how much "
                "deceleration the lighter seat costs."
                if sizing.objective == "mass"
                else ""
            ),
        ),
        Block(
            "table",
            header=(
                "load case",
                "stroke available",
                "least possible peak",
                "the optimum's peak",
                "gap",
            ),
            rows=tuple(rows),
        ),
    ]
    return blocks


def _front_blocks(front, png: bytes, limit: dict | None, design: list) -> list[Block]:
    from .front import display, split_quantity

    spec = front.spec
    unit = {"stroke": "mm", "peak_g": "g", "mass": "kg"}
    swept = split_quantity(spec.swept_name)[0]
    rows = []
    for p in front.points:
        lim = float(display(spec.swept_name, p["limit"]))
        x = "–" if p["x"] is None else f"{float(display(spec.x, p['x'])):.4g}"
        y = "–" if p["y"] is None else f"{float(display(spec.y, p['y'])):.4g}"
        warm = "cold" if p["warm_start_from"] is None else f"from #{p['warm_start_from']}"
        rows.append((str(p["index"]), f"{lim:.4g}", x, y, p["mark"], warm))
    counts = ", ".join(f"{v} {k}" for k, v in front.counts().items())
    if not front.warm:
        how = "each point solved from cold"
    else:
        how = (
            "each point started from the design of a verified point with a tighter limit "
            "(a feasible start)"
        )
        if front.checked:
            how += ", solved once more from cold (the better kept: 'cold' in the table)"
    text = (
        f"{len(front.points)} points ({counts}) by the epsilon-constraint method: minimum "
        f"{spec.objective} for each limit on {spec.swept}, {how} and verified by the exact "
        f"simulator; {front.wall_s:.0f} s wall on {front.workers}. Data: "
        "`pareto.csv`, `pareto.json` (with the designs). The star is the problem's own "
        "optimum."
    )
    if limit is not None and limit["kind"] == "curve":
        text += " The dashed curve is the least peak any seat can give with each stroke."
    elif limit is not None:
        text += " The dashed line is the physical limit on the swept quantity."
    if design:
        text += (
            " The green markers are the report's design-chart seat (NACA Report 1332, "
            "Figs. 15a–15b: 28 g, 11½ cps): where the report's method puts it, and its exact "
            "simulation in this problem's pulse."
        )
    return [
        Block("h2", "Pareto front"),
        Block("p", text),
        Block("figure", text=f"{spec.y} against {spec.x}", name="pareto.png", png=png),
        Block(
            "table",
            header=(
                "#",
                f"limit on {spec.swept} ({unit[swept]})",
                f"{spec.x} ({unit[split_quantity(spec.x)[0]]})",
                f"{spec.y} ({unit[split_quantity(spec.y)[0]]})",
                "mark",
                "start",
            ),
            rows=tuple(rows),
        ),
    ]


def _provenance_blocks(prov: dict) -> list[Block]:
    """What was run: version, problem file and its SHA-256, options, date, platform."""
    plat = prov["platform"]
    options = ", ".join(f"{k} = {v}" for k, v in prov["options"].items()) or "none"
    return [
        Block("h2", "Provenance"),
        Block(
            "p",
            f"seatopt {prov['seatopt']}, problem `{prov['problem']}` (SHA-256 "
            f"`{prov['problem_sha256']}`), options: {options}; run {prov['date']} on "
            f"Python {plat['python']}, {plat['system']} {plat['machine']}.",
        ),
    ]


# --------------------------------------------------------------------------- the report


def build_report(
    path: str | Path,
    out: str | Path,
    *,
    points: int | None = None,
    executor=None,
    resume: bool = False,
    guard: Callable[[Path, dict], None] | None = None,
) -> list[Path]:
    """Solve a sizing problem, compute its front and write its report into ``out``.

    Parameters
    ----------
    path : str or Path
        The sizing problem file.
    out : str or Path
        The report's folder (created).
    points : int, optional
        Points of the front (default: the file's ``[pareto]`` table, else 12).
    executor : seatopt.studies.executor.Executor, optional
        Where the solves run (the optimum and the front's points share it).
    resume : bool
        Take the points a previous, interrupted run saved in ``out``.
    guard : callable, optional
        Called with the checkpoint's path and the study's record before any work, to
        refuse a run that would discard an earlier run's finished points
        (:func:`seatopt.cli.options.keep_finished`).

    Returns
    -------
    list of Path
        The files written.  An interrupted run writes nothing but its checkpoint and
        raises :class:`KeyboardInterrupt`.
    """
    from ..files import write_atomic
    from ..plots import solution_plots
    from ..provenance import provenance, study
    from . import pareto
    from .executor import Checkpoint

    problem = load_sizing(path)
    sizing = build_sizing(problem)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    spec = pareto.settings(problem, sizing, points=points)
    options = {"points": len(spec.limits)}
    prov = provenance(path, options)
    record = study(path, options)
    if guard is not None:
        guard(out / CHECKPOINT, record)
    checkpoint = Checkpoint(out / CHECKPOINT, record)
    front = pareto.pareto(
        sizing,
        spec,
        executor=executor,
        checkpoint=checkpoint,
        resume=resume,
        starts=problem.options.starts,
        optimum=True,
        title=problem.title,
        source=str(path),
        label=f"report {Path(path).stem}",
    )
    if front.interrupted:
        raise KeyboardInterrupt
    optimum = front.optimum
    if optimum is None:  # optimum=True: an uninterrupted front has solved it
        raise RuntimeError("report: the front returned without the problem's optimum")
    record = optimum.get("record") or {
        "status": "error",
        "verified": False,
        "message": optimum.get("error"),
        "design": {},
        "load_cases": [],
        "active": [],
        "objective": None,
        "solve_time_s": math.nan,
    }
    written = [out / "result.json"]
    write_atomic(written[0], json.dumps(record | {"provenance": prov}, indent=2))
    design = pareto.design_chart_points(problem, sizing, spec)
    limit = pareto.limit_overlay(sizing, spec, pareto.x_span(front, design))
    fig = pareto.figure(front, limit, design)
    written += pareto.write_outputs(front, out, fig, provenance=prov)
    pulses_png = _pulse_figure(sizing, record)
    write_atomic(out / "pulses.png", pulses_png)
    written.append(out / "pulses.png")
    figures, tables = solution_plots(sizing, SizingResult(**record), out)
    histories = [Path(p) for p in figures]
    written += histories + [Path(p) for p in tables]
    title = problem.title or Path(path).stem
    blocks = [
        Block("h1", title),
        Block(
            "p",
            f"Generated by `seatopt report {path}` (do not edit by hand). SI inside; "
            "forces also in g of the occupant's weight and lbf, lengths also in inches, "
            "g = 9.80665 m/s².",
        ),
        *_problem_blocks(problem, sizing),
        Block("figure", text="Floor pulses of the load cases", name="pulses.png", png=pulses_png),
        *_design_blocks(sizing, record),
        Block("h2", "Time histories of the optimum"),
    ]
    for case, h in zip(sizing.load_cases, histories, strict=False):
        blocks.append(
            Block(
                "figure",
                text=f"{case.name}: floor and occupant deceleration, seat distortion, "
                "energies and the force–distortion path (exact simulation"
                + (", secondary pulse at its worst start)" if case.worst else ")"),
                name=h.name,
                png=h.read_bytes(),
            )
        )
    blocks += _active_blocks(record)
    blocks += _front_blocks(front, (out / "pareto.png").read_bytes(), limit, design)
    blocks += _gap_blocks(sizing, record)
    blocks += _provenance_blocks(prov)
    write_atomic(out / "report.html", render_html(blocks, title))
    write_atomic(out / "README.md", render_markdown(blocks))
    written += [out / "report.html", out / "README.md"]
    checkpoint.path.unlink(missing_ok=True)  # complete: the JSON files hold every point
    return written
