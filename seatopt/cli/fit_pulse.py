"""``seatopt fit-pulse``: a crash record filtered (CFC) and fitted with the report's pulse
model (:mod:`seatopt.records`)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ..files import save_figure, write_atomic
from ..physics.units import G0
from ..records import CFC_CLASSES, MAX_FIT_SECONDARIES, fit_pulse, plot_fit
from .options import add_verb, whole_number

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``fit-pulse`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "fit-pulse")
    p.add_argument("record", help="CSV record with units in the header, e.g. 'time (ms), a (g)'")
    p.add_argument("--cfc", type=int, default=60, choices=CFC_CLASSES, help="J211 class")
    p.add_argument(
        "--max-secondaries",
        type=whole_number(0, MAX_FIT_SECONDARIES),
        default=3,
        help=f"most secondaries tried (0 to {MAX_FIT_SECONDARIES})",
    )
    p.add_argument("--out", help="write the [pulse] table here (and a PNG beside it)")
    p.add_argument("--plot", help="PNG path (default: --out with .png; none without --out)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Fit the record, print its ``[pulse]`` table (or the fit's JSON), write ``--out``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``record`` (the CSV file), ``cfc`` (the SAE J211 filter
        class), ``max_secondaries``, ``out`` (the TOML file to write, or None), ``plot``
        (the PNG, or None: beside ``out``) and ``json``.

    Returns
    -------
    int
        The exit code: 2 for a record that cannot be read or fitted (the message, on
        standard error, names it), else 0.
    """
    try:
        fit = fit_pulse(args.record, cfc=args.cfc, max_secondaries=args.max_secondaries)
    except ValueError as exc:
        where = "" if str(exc).startswith(str(args.record)) else f"{args.record}: "
        print(f"seatopt fit-pulse: {where}{exc}", file=sys.stderr)
        return 2
    text = fit.to_toml()
    if args.out:
        write_atomic(Path(args.out), text)
    png = Path(args.plot) if args.plot else None
    if png is None and args.out:
        png = Path(args.out).with_suffix(".png")
    if png is not None:
        save_figure(plot_fit(fit), png)
    summary = {
        "record": str(args.record),
        "cfc": fit.cfc,
        "t0_s": fit.t0,
        "base": {
            "peak_g": fit.base.amplitude / G0,
            "rise_s": fit.base.rise,
            "dwell_s": fit.base.dwell,
            "decay_s": fit.base.decay,
        },
        "secondaries": [
            {"peak_g": s.amplitude / G0, "duration_s": s.width, "start_s": s.start}
            for s in fit.secondaries
        ],
        "delta_v_record_m_s": fit.delta_v_record,
        "delta_v_fit_m_s": fit.delta_v_fit,
        "rms_residual_g": fit.residual / G0,
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(text, end="")
        if args.out:
            print(f"\nwrote {args.out} and {png}")
    return 0
