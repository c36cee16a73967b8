"""The ``seatopt`` command."""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import traceback
from pathlib import Path

from . import __version__, pulses
from .executor import save_figure, write_atomic
from .problem import ProblemError, build_pulse, build_seat, load
from .provenance import provenance, run_options
from .units import G0

__all__ = ["main"]

FIGURE_FORMATS = ("png", "svg", "pdf")


def _plot_step(pulse) -> float:
    """Output spacing for a time-history plot: about 2000 points over the pulse."""
    return max(pulse.end, 1e-3) / 2000


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .plots import time_history
    from .simulate import simulate

    problem = load(args.problem)
    seat, pulse = build_seat(problem), build_pulse(problem)
    # Peaks and events are exact on any output grid; a plot only needs a fine one.
    tr = simulate(
        seat,
        pulse,
        mass=problem.occupant.mass,
        weight=problem.occupant.weight,
        t_end=problem.t_end,
        dt_out=_plot_step(pulse) if args.out else None,
    )
    summary = {
        "problem": str(args.problem),
        "title": problem.title,
        **tr.summary(),
        "energy_residual": tr.energy_residual(),
        "events": [{"t_s": e.t, "kind": e.kind, "x_m": e.x} for e in tr.events],
        "provenance": provenance(args.problem, run_options(args)),
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_summary(problem.title or str(args.problem), tr)
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        write_atomic(out / "simulation.json", json.dumps(summary, indent=2))
        figure = out / f"time-history.{args.format}"
        save_figure(time_history(tr, title=problem.title), figure)
        write_atomic(out / "time-history.csv", tr.to_csv())
        if not args.json:
            print(f"\nwrote {out / 'simulation.json'}, {figure} and {out / 'time-history.csv'}")
    return 1 if tr.broke else 0


def _print_summary(title: str, tr) -> None:
    s = tr.summary()
    print(f"{title}\n")
    print(
        f"  floor pulse       peak {s['floor_peak_g']:.2f} g, ΔV {s['delta_v_m_s']:.3f} m/s "
        f"({s['delta_v_m_s'] / 0.3048:.1f} ft/s)"
    )
    print(f"  occupant          peak {s['peak_g']:.2f} g at {s['peak_time_s'] * 1e3:.1f} ms")
    print(
        f"  stroke            {s['max_stroke_m'] * 1e3:.1f} mm "
        f"({s['max_stroke_m'] / 0.0254:.2f} in)"
    )
    print(
        f"  beyond elastic    {s['post_elastic_energy_J']:.1f} J "
        f"({s['post_elastic_energy_J'] / 1.3558179483314:.1f} ft-lb)"
    )
    print(f"  dissipated        {s['dissipated_J']:.1f} J")
    verdict = "BROKE" if s["broke"] else ("bottomed" if s["bottomed"] else "held")
    print(f"  seat              {verdict}; energy balance residual {tr.energy_residual():.1e}")
    print("  events            " + ", ".join(f"{e.kind} {e.t * 1e3:.1f} ms" for e in tr.events))


def _cmd_solve(args: argparse.Namespace) -> int:
    from .problem import build_sizing, load_sizing
    from .sizing import solve
    from .sizing.pipeline import terminal_progress

    problem = load_sizing(args.problem)
    sizing = build_sizing(problem)
    opts = problem.options
    progress = terminal_progress if sys.stderr.isatty() and not args.json else None
    result = solve(sizing, starts=opts.starts, progress=progress)
    summary = _result_json(result) | {"provenance": provenance(args.problem, run_options(args))}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_solution(problem.title or str(args.problem), sizing, result)
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        write_atomic(out / "result.json", json.dumps(summary, indent=2))
        figures, tables = _solution_plots(sizing, result, out, args.format)
        written = figures + tables
        if not args.json:
            print(f"\nwrote {out / 'result.json'}" + "".join(f", {w}" for w in written))
    return 0 if result.status == "optimal" else 1


def _result_json(result) -> dict:
    keys = (
        "status",
        "objective",
        "design",
        "load_cases",
        "verified",
        "solve_time_s",
        "nlp",
        "active",
        "diagnosis",
        "message",
        "violation",
        "better",
        "certificate",
    )
    return {k: result.get(k) for k in keys}


def _print_solution(title: str, sizing, result) -> None:
    from .sizing import worth_text

    print(f"{title}\n")
    obj = result.objective or {}
    print(
        f"  status            {result.status} ({result.message}); "
        f"verified by the exact simulator: {result.verified}"
    )
    if obj:
        print(f"  objective         {obj['name']} = {obj['value']:.4g} {obj['unit']}")
    for axis, d in result.design.items():
        parts = []
        for k, v in d.items():
            unit = {
                "strength": ("N", 1.0),
                "plateau": ("N", 1.0),
                "preload": ("N", 1.0),
                "crush_force": ("N", 1.0),
                "natural_frequency": ("Hz", 1.0),
                "soft_frequency": ("Hz", 1.0),
                "break_stroke": ("m", 1.0),
                "stroke": ("m", 1.0),
                "stiffness": ("N/m", 1.0),
            }.get(k, ("", 1.0))
            extra = ""
            if unit[0] == "N":
                extra = f" ({v / (sizing.mass * sizing.g):.2f} g, {v / 4.4482216152605:.0f} lbf)"
            elif unit[0] == "m":
                extra = f" ({v / 0.0254:.2f} in)"
            parts.append(f"{k} {v:.5g} {unit[0]}{extra}")
        print(f"  {axis:17s} " + "\n                    ".join(parts))
    for lc in result.load_cases:
        timing = lc["worst_secondary_start_s"]
        when = "" if timing is None else f", worst secondary start {timing * 1e3:.1f} ms"
        print(
            f"  {lc['name']:17s} peak {lc['peak_g']:.2f} g, stroke {lc['max_stroke_m'] * 1e3:.1f}"
            f" mm, beyond elastic {lc['post_elastic_energy_J']:.0f} J{when}"
        )
    for a in result.get("active") or []:
        worth = worth_text(a)
        print(
            f"  active            {a['constraint']} ({a['axis']}): relaxing it is worth "
            f"{worth} (multiplier {a['multiplier']:.4g})"
        )
    _print_diagnosis(result.get("diagnosis"))
    for axis, better in _better_rows(result.get("better")):
        print(
            f"  better            a screened design{axis} reaches {better['objective']:.5g} "
            f"{obj.get('unit', '')}: {better['design']}"
        )
    print(f"  solve time        {result.solve_time_s:.2f} s")


def _better_rows(better: dict | None) -> list[tuple[str, dict]]:
    """The screened designs better than the answer: one, or one per axis of several."""
    if not better:
        return []
    if "objective" in better:
        return [("", better)]
    return [(f" ({axis})", b) for axis, b in better.items()]


def _print_diagnosis(diagnosis: dict | None) -> None:
    if not diagnosis:
        return
    for v in diagnosis["violated"]:
        what = f"{v['constraint']} ({v['axis']}, {v['load_case']})"
        if v["unit"] == "m":
            by = f": {v['value'] * 1e3:.1f} mm against {v['limit'] * 1e3:.1f} mm"
        elif v["unit"] == "g":
            by = f": {v['value']:.2f} g against {v['limit']:.2f} g"
        else:
            by = ""
        print(f"  violated          {what}{by}")
    for lim in diagnosis["physical_limit"]:
        print(f"  physical limit    {lim['load_case']}: {lim['text']}")


def _solution_plots(sizing, result, out: Path, fmt: str = "png") -> tuple[list[str], list[str]]:
    """Each load case's exact time history at the answer (worst secondary start): a
    figure ``time-history-N.<fmt>`` with the stroke limit and the design drawn, and the
    same run as ``time-history-N.csv``.  Returns (figures, tables)."""
    from .plots import time_history
    from .simulate import simulate
    from .sizing.exact import scenario_pulse as _scenario_pulse

    figures: list[str] = []
    tables: list[str] = []
    if not result.design:
        return figures, tables
    for i, (case, lc) in enumerate(zip(sizing.load_cases, result.load_cases, strict=True)):
        axis = sizing.axis(case.axis)
        seat = axis.seat(result.design[axis.name], sizing.mass, 1e-4)
        pulse = _scenario_pulse(case, lc["worst_secondary_start_s"])
        tr = simulate(
            seat,
            pulse,
            mass=sizing.mass,
            weight=case.weight,
            v0=case.v0,
            g=sizing.g,
            dt_out=_plot_step(pulse),
        )
        fig = time_history(
            tr,
            title=f"{case.name}: optimum, exact simulation",
            stroke_limit=axis.stroke_limit,
            design=_design_text(result.design[axis.name], sizing.mass * sizing.g),
        )
        path = out / f"time-history-{i + 1}.{fmt}"
        save_figure(fig, path)
        figures.append(str(path))
        table = out / f"time-history-{i + 1}.csv"
        write_atomic(table, tr.to_csv())
        tables.append(str(table))
    return figures, tables


_FORCES = ("strength", "plateau", "preload", "crush_force")
_LENGTHS = ("break_stroke", "stroke")


def _design_text(design: dict, weight: float) -> str:
    """A design's parameters on one line: forces in N and g of the occupant's weight,
    lengths in mm, frequencies in Hz."""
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


def _cmd_pulses(args: argparse.Namespace) -> int:
    rows = []
    for cat in ("transport", "cargo"):
        for dv in (50, 80, 130, 180):
            p = pulses.table_i(cat, dv)
            rows.append((f"table_i {cat} {dv} ft/s", p))
    for part in (23, 25, 27, 29):
        for test in (1, 2):
            seats = ("first-row", "other") if part == 23 else ("other",)
            for seat in seats:
                label = f"cfr_562 part {part} test {test}" + (f" {seat}" if part == 23 else "")
                rows.append((label, pulses.cfr_562(part, test, seat)))
    print(f"{'pulse':38s} {'peak (g)':>9s} {'duration (s)':>13s} {'ΔV (ft/s)':>10s}")
    for label, p in rows:
        print(f"{label:38s} {p.peak / G0:9.2f} {p.duration:13.3f} {p.delta_v / 0.3048:10.1f}")
    return 0


# Verbs whose modules import heavy dependencies (cvxpy, plotting): their parsers are built
# only when the verb is used, so that every other command starts quickly.
_LAZY_VERBS = {
    "bound": ("bounds", "the physical limit: least peak for a stroke, least stroke for a peak"),
    "fit-pulse": ("records", "filter a crash record (CFC) and fit the report's pulse model"),
    "charts": ("naca1332", "redraw NACA Report 1332's charts and check its stated numbers"),
    "design-chart": ("design_chart", "the report's seat design method beside the exact answer"),
    "robust": ("robust", "Monte Carlo: chance of exceeding each limit, uncertain pulse/occupant"),
    "pareto": ("pareto", "a Pareto front of two quantities (epsilon-constraint), verified"),
    "report": ("report", "an HTML and Markdown engineering report of a sizing problem"),
}


def _parser(verb: str | None = None) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="seatopt",
        description="Crash-survival sizing of aircraft seats, after NACA Report 1332.",
    )
    ap.add_argument("--version", action="version", version=f"seatopt {__version__}")
    ap.add_argument(
        "--debug", action="store_true", help="show the traceback of an error (before the verb)"
    )
    sub = ap.add_subparsers(dest="verb", metavar="VERB")
    sim = sub.add_parser("simulate", help="simulate a problem's seat through its pulse, exactly")
    sim.add_argument("problem", help="problem file (TOML), e.g. problems/transport-80.toml")
    sim.add_argument("--json", action="store_true", help="print the result as JSON")
    sim.add_argument(
        "--out", help="folder for simulation.json, time-history.csv and the time-history figure"
    )
    sim.add_argument("--format", choices=FIGURE_FORMATS, default="png", help="figure format")
    sim.set_defaults(func=_cmd_simulate)
    so = sub.add_parser("solve", help="size a seat: the optimum of a sizing problem, verified")
    so.add_argument(
        "problem", help="sizing problem (TOML), e.g. problems/min-peak-transport-80.toml"
    )
    so.add_argument("--json", action="store_true", help="print the result as JSON")
    so.add_argument(
        "--out", help="folder for result.json and each load case's time history (figure, CSV)"
    )
    so.add_argument("--format", choices=FIGURE_FORMATS, default="png", help="figure format")
    so.set_defaults(func=_cmd_solve)
    pl = sub.add_parser("pulses", help="list the preset pulses (Table I, 14 CFR x.562)")
    pl.set_defaults(func=_cmd_pulses)
    for name, (module, help_text) in _LAZY_VERBS.items():
        if name == verb:
            importlib.import_module(f"seatopt.{module}").register(sub)
        else:
            sub.add_parser(name, help=help_text)
    return ap


# Verbs whose --out names a file, not a folder.
_OUT_IS_FILE = {"fit-pulse"}


def _check_out(verb: str, out: str) -> None:
    """Refuse an output path that cannot be written, before any work and without creating
    anything: a folder that is a file (or the reverse), or one under a file or a folder
    without write permission."""
    path = Path(out)
    folder = path.parent if verb in _OUT_IS_FILE else path
    if verb in _OUT_IS_FILE and path.is_dir():
        raise ProblemError(f"--out {out}: is a folder; give the file to write")
    there = folder
    while not there.exists() and there != there.parent:
        there = there.parent
    if not there.is_dir():
        raise ProblemError(f"--out {out}: {there} is a file; give a folder to write into")
    if not os.access(there, os.W_OK | os.X_OK):
        raise ProblemError(f"--out {out}: no permission to write into {there}")


def _internal_error(exc: BaseException, debug: bool) -> int:
    """A fault of seatopt's own: one line and a request to report it; the traceback only
    with ``--debug``."""
    if debug:
        traceback.print_exception(exc)
    where = "" if debug else " (run again with --debug for the traceback)"
    print(
        f"seatopt: internal error, please report it with the command and problem file{where}: "
        f"{type(exc).__name__}: {exc}",
        file=sys.stderr,
    )
    return 1


def main(argv: list[str] | None = None) -> int:
    """Run the command line; exit 0 on success, 2 for a mistake in what the user gave (the
    message names the file, key or flag, the value and the rule), 1 for seatopt's own
    fault, 130 when interrupted.  The library refuses a bad value with a ``ValueError``
    that says why; a file that cannot be read or written is an ``OSError``: both are the
    user's to fix."""
    argv = sys.argv[1:] if argv is None else list(argv)
    verb = next((a for a in argv if not a.startswith("-")), None)
    ap = _parser(verb if verb in _LAZY_VERBS else None)
    args = ap.parse_args(argv)
    if not getattr(args, "func", None):
        ap.print_help()
        return 2
    try:
        if getattr(args, "out", None):
            _check_out(args.verb, args.out)
        return args.func(args)
    except KeyboardInterrupt:
        # A sweep keeps its finished points (its checkpoint); a single solve has none.
        print("seatopt: interrupted", file=sys.stderr)
        return 130
    except (ValueError, OSError) as exc:
        if args.debug:
            traceback.print_exception(exc)
        print(f"seatopt: {_user_message(exc)}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - the one place that turns a fault into a report
        return _internal_error(exc, args.debug)


def _user_message(exc: ValueError | OSError) -> str:
    if isinstance(exc, OSError) and exc.filename is not None:
        return f"{exc.filename}: {exc.strerror or exc}"
    return str(exc)


if __name__ == "__main__":
    sys.exit(main())
