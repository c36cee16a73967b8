"""``seatopt pareto``: a Pareto front of two quantities by epsilon constraints, every point
verified (:mod:`seatopt.studies.pareto`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..problem import build_sizing, load_sizing
from ..provenance import provenance, run_options, study
from ..studies.executor import Checkpoint
from ..studies.pareto import (
    MAX_POINTS,
    Front,
    design_chart_points,
    display,
    figure,
    limit_overlay,
    pareto,
    settings,
    write_outputs,
    x_span,
)
from .options import (
    add_arguments,
    add_verb,
    default_out,
    executor_from_args,
    keep_finished,
    whole_number,
)

CHECKPOINT = "pareto.checkpoint.jsonl"
"""The front's checkpoint file in its output folder."""

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``pareto`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "pareto")
    p.add_argument("problem", help="sizing problem (TOML)")
    p.add_argument("--x", help="quantity on the x axis: stroke, peak_g or mass (default stroke)")
    p.add_argument("--y", help="quantity on the y axis (default: the problem's objective)")
    p.add_argument(
        "--points", type=whole_number(2, MAX_POINTS), help="number of points (default 12)"
    )
    p.add_argument(
        "--range", nargs=2, metavar=("LOW", "HIGH"), help='range of the limit, e.g. "4 in" "18 in"'
    )
    p.add_argument("--out", help="folder for pareto.json, pareto.csv, pareto.png")
    p.add_argument("--no-optimum", action="store_true", help="do not solve the shipped problem")
    p.add_argument("--no-limit", action="store_true", help="do not draw the physical limit")
    p.add_argument(
        "--cold", action="store_true", help="solve every point from cold (no warm starts)"
    )
    p.add_argument(
        "--no-check",
        action="store_true",
        help="do not solve the warm-started points once more from cold (faster, but a point "
        "may stay in its neighbour's worse basin)",
    )
    add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Compute the front, print its points and write its JSON, CSV and figure.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``problem`` (the sizing file), the front's ``x``, ``y``,
        ``points`` and ``range`` (None: the ``[pareto]`` table's, else the defaults),
        ``out``, the switches ``no_optimum``, ``no_limit``, ``cold`` and ``no_check``, and
        the executor's ``workers``, ``dask`` and ``resume``.

    Returns
    -------
    int
        The exit code: 130 if interrupted (the points done are kept in the checkpoint),
        1 if the front has fewer than two points, else 0.

    Raises
    ------
    ValueError
        For a sizing problem file (:class:`~seatopt.problem.ProblemError`), a ``[pareto]``
        setting or a flag's value that cannot be used, the message naming the file and the
        key or flag; :func:`seatopt.cli.main` prints it in one line with exit code 2.
    """
    problem = load_sizing(args.problem)
    sizing = build_sizing(problem)
    spec = settings(problem, sizing, args.x, args.y, args.points, args.range)
    out = Path(args.out or default_out("pareto", args.problem))
    out.mkdir(parents=True, exist_ok=True)
    fp = study(args.problem, run_options(args))
    keep_finished(out / CHECKPOINT, fp, args)
    with executor_from_args(args) as ex:
        front = pareto(
            sizing,
            spec,
            executor=ex,
            checkpoint=Checkpoint(out / CHECKPOINT, fp),
            resume=args.resume,
            starts=problem.options.starts,
            optimum=not args.no_optimum,
            warm=not args.cold,
            check=not args.no_check,
            title=problem.title,
            source=str(args.problem),
        )
    design = design_chart_points(problem, sizing, spec)
    limit = None if args.no_limit else limit_overlay(sizing, spec, x_span(front, design))
    fig = figure(front, limit, design)
    paths = write_outputs(front, out, fig, provenance=provenance(args.problem, run_options(args)))
    _print_front(front)
    print("\nwrote " + ", ".join(str(p) for p in paths))
    if front.interrupted:
        why = front.stopped or "interrupted"
        print(f"{why}: the points done are kept; rerun with --resume to finish")
        return 130
    return 0 if front.counts().get("front", 0) >= 2 else 1


def _print_front(front: Front) -> None:
    spec = front.spec
    ux = {"stroke": "mm", "peak_g": "g", "mass": "kg"}
    print(f"{front.title or front.source}: {spec.y} against {spec.x}\n")
    print(f"  {'#':>3} {'limit':>10} {spec.x:>16} {spec.y:>16}  mark")
    for p in front.points:
        lim = float(display(spec.swept_name, p["limit"]))
        x = "" if p["x"] is None else f"{float(display(spec.x, p['x'])):.4g}"
        y = "" if p["y"] is None else f"{float(display(spec.y, p['y'])):.4g}"
        print(f"  {p['index']:3d} {lim:10.4g} {x:>16} {y:>16}  {p['mark']}")
    print(f"\n  units: limit and coordinates in {', '.join(f'{k} {v}' for k, v in ux.items())}")
    print(f"  {front.counts()}; {front.wall_s:.1f} s wall, {front.workers}")
