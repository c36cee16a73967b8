"""``seatopt solve``: the optimum of a sizing problem, verified by the exact simulator."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..files import write_atomic
from ..problem import build_sizing, load_sizing
from ..provenance import provenance, run_options
from ..results import result_json
from .options import add_outputs, add_verb

if TYPE_CHECKING:
    from ..sizing import Sizing, SizingResult

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``solve`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "solve")
    p.add_argument(
        "problem", help="sizing problem (TOML), e.g. problems/min-peak-transport-80.toml"
    )
    add_outputs(p, "folder for result.json and each load case's time history (figure, CSV)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Solve, print the answer (or its JSON) and write ``--out``'s files.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``problem`` (the sizing file), ``json``, ``out`` (a
        folder, or None to write nothing) and ``format`` (the figures').

    Returns
    -------
    int
        The exit code: 0 for a verified optimum (status ``optimal``), else 1.

    Raises
    ------
    ProblemError
        For a sizing problem file that cannot be used, the message naming the file and the key;
        :func:`seatopt.cli.main` prints it in one line with exit code 2.
    """
    # CasADi and matplotlib are slow to import: `seatopt solve --help` and a usage
    # error do not wait for them, and only a run that draws pays for matplotlib.
    from ..sizing import solve
    from ..sizing.pipeline import terminal_progress

    problem = load_sizing(args.problem)
    sizing = build_sizing(problem)
    opts = problem.options
    progress = terminal_progress if sys.stderr.isatty() and not args.json else None
    result = solve(sizing, starts=opts.starts, progress=progress)
    summary = result_json(result) | {"provenance": provenance(args.problem, run_options(args))}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print_solution(problem.title or str(args.problem), sizing, result)
    if args.out:
        from ..plots import solution_plots

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        write_atomic(out / "result.json", json.dumps(summary, indent=2))
        figures, tables = solution_plots(sizing, result, out, args.format)
        written = figures + tables
        if not args.json:
            print(f"\nwrote {out / 'result.json'}" + "".join(f", {w}" for w in written))
    return 0 if result.status == "optimal" else 1


def _print_solution(title: str, sizing: Sizing, result: SizingResult) -> None:
    from ..sizing import starts_text, worth_text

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
        when = starts_text(lc)
        when = when and f", worst secondary start {when}"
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
