"""``seatopt charts``: NACA Report 1332's charts redrawn and its numbers checked
(:mod:`seatopt.naca1332`)."""

from __future__ import annotations

import argparse
import time
from typing import Any

from ..naca1332.charts import CHARTS, write_charts
from .options import add_verb, default_out

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``charts`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "charts")
    p.add_argument(
        "--out", help="output folder (default out/charts; make charts: reports/naca1332)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the charts, their data and README.md, and print how long each took.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``out``, the folder to write into (None: ``out/charts``).

    Returns
    -------
    int
        The exit code, 0; a chart that cannot be computed or written raises instead.
    """
    t0 = time.perf_counter()
    out = args.out or default_out("charts")
    timings = write_charts(out)
    for name, sec in timings.items():
        print(f"  {name:14s} {sec:6.2f} s")
    print(
        f"wrote {len(CHARTS)} charts, the design chart and README.md to {out} "
        f"in {time.perf_counter() - t0:.1f} s"
    )
    return 0
