"""``seatopt design-chart``: the report's seat design method (Fig. 15) beside the exact
time-domain answer (:mod:`seatopt.naca1332.design_chart`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..naca1332.design_chart import DesignChartError, design_chart, load, write_outputs
from .options import add_verb, default_out

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``design-chart`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "design-chart")
    p.add_argument(
        "config", help="design-chart file (TOML), e.g. problems/design-chart-transport-80.toml"
    )
    p.add_argument(
        "--out", help="folder for the PNG and CSVs (default out/design-chart-<config name>)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Compute the chart, print its table and write the PNG and CSVs.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``config`` (the design-chart file) and ``out`` (the
        folder to write into; None: ``out/design-chart-<config name>``).

    Returns
    -------
    int
        The exit code: 2 for a configuration that cannot be used (the message, on
        standard error, names the file), else 0.
    """
    try:
        config = load(args.config)
    except DesignChartError as exc:
        print(f"seatopt: {exc}", file=sys.stderr)
        return 2
    res = design_chart(config)
    print(config.title or str(args.config))
    print(f"strength family: {res.family_text}; secondary f_a = {res.f_a:.2f} cps")
    print(res.table())
    if config.exact.enabled:
        print(f"({res.simulations} exact simulations)")
    for note in res.notes:
        print(f"warning: {note}", file=sys.stderr)
    out = Path(args.out) if args.out else default_out("design-chart", args.config)
    paths = write_outputs(res, out)
    print("wrote " + ", ".join(str(p) for p in paths))
    return 0
