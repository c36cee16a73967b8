"""``seatopt pulses``: the preset pulses, with their peaks, durations and velocity changes."""

from __future__ import annotations

import argparse
from typing import Any

from ..physics import pulses
from ..physics.units import G0
from .options import add_verb

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``pulses`` verb to the ``seatopt`` command's subparsers."""
    add_verb(subparsers, "pulses").set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print a table of the Table I and 14 CFR x.562 pulses (the exit code is 0)."""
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
