"""``seatopt report``: an HTML and Markdown engineering report of a sizing problem
(:mod:`seatopt.studies.report`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..studies.pareto import MAX_POINTS
from ..studies.report import build_report
from .options import (
    add_arguments,
    add_verb,
    default_out,
    executor_from_args,
    keep_finished,
    whole_number,
)

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``report`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "report")
    p.add_argument("problem", help="sizing problem (TOML)")
    p.add_argument("--out", help="the report's folder (default out/report-<problem>)")
    p.add_argument(
        "--points",
        type=whole_number(2, MAX_POINTS),
        help="points of the Pareto front (default 12)",
    )
    add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the report and list the files written.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``problem`` (the sizing file), ``out`` (the report's
        folder; None: ``out/report-<problem>``), ``points`` (of its Pareto front) and the
        executor's ``workers``, ``dask``, ``resume`` and ``restart``.

    Returns
    -------
    int
        The exit code: 130 if interrupted (the points done are kept), else 0.
    """
    out = Path(args.out or default_out("report", args.problem))
    try:
        with executor_from_args(args) as ex:
            written = build_report(
                args.problem,
                out,
                points=args.points,
                executor=ex,
                resume=args.resume,
                guard=lambda path, record: keep_finished(path, record, args),
            )
    except KeyboardInterrupt:
        print("interrupted: the points done are kept; rerun with --resume to finish")
        return 130
    print(f"wrote {len(written)} files into {out}: " + ", ".join(p.name for p in written))
    return 0
