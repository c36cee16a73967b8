"""What the verbs' parsers share: the verb table, number types, executor flags, ``--out``."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..studies.checkpoint import Checkpoint, CheckpointError
from ..studies.executor import MAX_WORKERS, Executor

__all__ = [
    "FIGURE_FORMATS",
    "VERBS",
    "add_arguments",
    "add_outputs",
    "add_verb",
    "default_out",
    "executor_from_args",
    "whole_number",
]

FIGURE_FORMATS = ("png", "svg", "pdf")
"""The formats ``--format`` offers for a figure."""

VERBS: dict[str, tuple[str, str]] = {
    "simulate": ("simulate", "simulate a problem's seat through its pulse, exactly"),
    "solve": ("solve", "size a seat: the optimum of a sizing problem, verified"),
    "pulses": ("pulses", "list the preset pulses (Table I, 14 CFR x.562)"),
    "bound": ("bound", "the physical limit: least peak for a stroke, least stroke for a peak"),
    "fit-pulse": ("fit_pulse", "filter a crash record (CFC) and fit the report's pulse model"),
    "charts": ("charts", "redraw NACA Report 1332's charts and check its stated numbers"),
    "design-chart": ("design_chart", "the report's seat design method beside the exact answer"),
    "robust": ("robust", "Monte Carlo: chance of exceeding each limit, uncertain pulse/occupant"),
    "pareto": ("pareto", "a Pareto front of two quantities (epsilon-constraint), verified"),
    "report": ("report", "an HTML and Markdown engineering report of a sizing problem"),
}
"""Each verb's module in :mod:`seatopt.cli` and its line in ``seatopt --help``.

The table is what lets ``seatopt --help`` list every verb without importing any verb's
module (several import cvxpy, CasADi or matplotlib); the verb's own parser takes its help
from here too, so the two cannot drift apart.
"""


def add_verb(subparsers: Any, verb: str) -> argparse.ArgumentParser:
    """The parser of one verb, with its line of ``seatopt --help``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    verb : str
        A key of :data:`VERBS`.

    Returns
    -------
    argparse.ArgumentParser
        The verb's parser, without arguments.
    """
    return subparsers.add_parser(verb, help=VERBS[verb][1])


def add_outputs(parser: argparse.ArgumentParser, out_help: str) -> None:
    """Add ``--json``, ``--out`` and ``--format`` to a verb's parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser of a verb that prints a result and can write it, with its figures, into
        a folder.
    out_help : str
        What ``--out`` holds, for its help.
    """
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--out", help=out_help)
    parser.add_argument("--format", choices=FIGURE_FORMATS, default="png", help="figure format")


def whole_number(lo: int, hi: int | None = None) -> Callable[[str], int]:
    """An argparse type: a whole number in [lo, hi].

    Parameters
    ----------
    lo : int
        The least number allowed.
    hi : int, optional
        The largest number allowed; no upper limit if None.

    Returns
    -------
    callable
        A ``type=`` for ``add_argument``: the number, or argparse's usage error naming
        the flag, the value and the range.
    """

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            n = None
        if n is None or n < lo or (hi is not None and n > hi):
            rule = f"a whole number ≥ {lo}" if hi is None else f"a whole number from {lo} to {hi}"
            raise argparse.ArgumentTypeError(f"must be {rule}, got {text!r}")
        return n

    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--workers N``, ``--dask ADDRESS``, ``--resume`` and ``--restart`` to a verb's
    parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser of a verb that sweeps (:func:`seatopt.studies.executor.sweep`).
    """
    where = parser.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=whole_number(1, MAX_WORKERS),
        default=1,
        metavar="N",
        help="run the points in N processes on this machine (default 1: in this process)",
    )
    where.add_argument(
        "--dask",
        metavar="ADDRESS",
        help="send the points to a Dask distributed scheduler, e.g. tcp://host:8786, or to "
        "local[:N], a local cluster of N worker processes started for this run",
    )
    again = parser.add_mutually_exclusive_group()
    again.add_argument(
        "--resume",
        action="store_true",
        help="continue an interrupted run from the points saved in its output folder",
    )
    again.add_argument(
        "--restart",
        action="store_true",
        help="discard the points an earlier run saved in the output folder and start afresh",
    )


def keep_finished(path: Path, study: dict, args: argparse.Namespace) -> None:
    """Refuse to discard the finished points of an earlier run of the same study unasked.

    A sweep without ``--resume`` starts its checkpoint afresh; where the output folder
    already holds points of this very study (problem file and options), that would
    silently throw away hours of work for a forgotten flag, so the user must say which
    they want.  A checkpoint of another study could not be resumed anyway, and is
    replaced.

    Parameters
    ----------
    path : Path
        The checkpoint file the sweep will write.
    study : dict
        The sweep's study record (:func:`seatopt.provenance.study`).
    args : argparse.Namespace
        The verb's arguments (``resume``, ``restart``).

    Raises
    ------
    ValueError
        If ``path`` holds finished points of ``study`` and neither ``--resume`` nor
        ``--restart`` is given.
    """
    if args.resume or args.restart or not path.exists():
        return
    try:
        done = len(Checkpoint(path, study).load())
    except CheckpointError:
        return  # another study's, or not a checkpoint: nothing a resume could use
    if done:
        raise ValueError(
            f"{path}: holds {done} finished point{'s' * (done != 1)} of an earlier run of this "
            "study: add --resume to use them, or --restart to discard them"
        )


def executor_from_args(args: argparse.Namespace) -> Executor:
    """The executor that :func:`add_arguments`' options ask for.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments; without the options, one process.

    Returns
    -------
    seatopt.studies.executor.Executor
        Not yet started: use it as a context manager.
    """
    return Executor(workers=getattr(args, "workers", 1), dask=getattr(args, "dask", None))


def default_out(verb: str, source: str | os.PathLike | None = None) -> Path:
    """Where a verb writes without ``--out``.

    Never the committed ``reports/``, which only an explicit ``--out`` (``make charts``,
    ``make reports``) rewrites.

    Parameters
    ----------
    verb : str
        The verb, e.g. ``"pareto"``.
    source : str or path-like, optional
        The problem or configuration file the verb reads.

    Returns
    -------
    Path
        ``out/<verb>-<stem of source>``, or ``out/<verb>`` without a source.
    """
    return Path("out") / (verb if source is None else f"{verb}-{Path(source).stem}")
