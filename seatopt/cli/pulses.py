"""``seatopt pulses``: the preset pulses, with their peaks, durations and velocity changes."""

from __future__ import annotations

import argparse
from typing import Any

from ..physics import pulses
from ..physics.units import G0
from .options import add_verb

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``pulses`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    add_verb(subparsers, "pulses").set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print a table of the Table I and 14 CFR x.562 pulses.

    Each preset's peak (g), duration (s) and velocity change (ft/s), as
    :func:`~seatopt.physics.pulses.table_i` and :func:`~seatopt.physics.pulses.cfr_562`
    build it by default (Table I's: the first deceleration, longitudinal, the report's
    rise).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line; the verb has no options of its own.

    Returns
    -------
    int
        The exit code, 0.
    """
    rows: list[tuple[str, pulses.Pulse]] = []
    for cat in ("transport", "cargo"):
        for dv in (50, 80, 130, 180):
            p: pulses.Pulse = pulses.table_i(cat, dv)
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
