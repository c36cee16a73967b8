"""``seatopt simulate``: a problem's seat through its pulse, by the exact simulator."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ..files import save_figure, write_atomic
from ..physics.simulate import Trajectory, simulate
from ..problem import build_pulse, build_seat, load
from ..provenance import provenance, run_options
from .options import add_outputs, add_verb

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``simulate`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "simulate")
    p.add_argument("problem", help="problem file (TOML), e.g. problems/transport-80.toml")
    add_outputs(p, "folder for simulation.json, time-history.csv and the time-history figure")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Simulate, print the summary (or its JSON) and write ``--out``'s files.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``problem`` (the file of one seat and one pulse),
        ``json``, ``out`` (a folder, or None to write nothing) and ``format`` (the
        figure's).

    Returns
    -------
    int
        The exit code: 1 if the seat broke, else 0.

    Raises
    ------
    ProblemError
        For a problem file that cannot be used, the message naming the file and the key;
        :func:`seatopt.cli.main` prints it in one line with exit code 2.
    """
    if args.out:
        # matplotlib is slow to import: only a run that draws pays for it.
        from .. import plots
    problem = load(args.problem)
    seat, pulse = build_seat(problem), build_pulse(problem)
    tr = simulate(
        seat,
        pulse,
        mass=problem.occupant.mass,
        weight=problem.occupant.weight,
        t_end=problem.t_end,
        dt_out=plots.plot_step(pulse) if args.out else None,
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
        save_figure(plots.time_history(tr, title=problem.title), figure)
        write_atomic(out / "time-history.csv", tr.to_csv())
        if not args.json:
            print(f"\nwrote {out / 'simulation.json'}, {figure} and {out / 'time-history.csv'}")
    return 1 if tr.broke else 0


def _print_summary(title: str, tr: Trajectory) -> None:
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
