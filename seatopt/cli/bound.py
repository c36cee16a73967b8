"""``seatopt bound``: the physical limit, the least peak for a stroke and the least stroke
for a peak over every seat (:mod:`seatopt.bounds`)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..bounds import peak_bound, stroke_bound
from ..physics.pulses import Pulse
from ..physics.units import G0, convert, parse
from ..problem import build_pulse, build_sizing, is_sizing, load, load_sizing
from .options import add_verb

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``bound`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "bound")
    p.add_argument(
        "problem",
        help="problem file (TOML): its pulse and occupant, or a sizing problem's load cases",
    )
    p.add_argument("--stroke", help='available stroke, e.g. "12 in" (default: the axis\'s)')
    p.add_argument(
        "--peak", help='allowed peak occupant deceleration, e.g. "20 g" (default: the axis\'s)'
    )
    p.add_argument(
        "--dt",
        default="1e-4 s",
        help="time step (default 0.1 ms; at most 1/20 of the shortest pulse)",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Bound a problem's pulses and print the figures (or their JSON).

    A plain problem: its pulse and occupant against ``--stroke`` and/or ``--peak``.  A
    sizing problem: each load case against ``--stroke``/``--peak`` or else its axis's own
    limits; a secondary at its worst start is bounded at its nominal start, a lower bound
    for the worst one too (every seat's worst-start peak is at least its peak there).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``problem`` (the file), ``stroke`` and ``peak`` (strings
        with units, or None), ``dt`` (the bounds' time step, with units) and ``json``.

    Returns
    -------
    int
        The exit code: 1 if a stroke and a peak are given (or are the axis's) and no seat
        can meet both, else 0.

    Raises
    ------
    ValueError
        For a plain problem without ``--stroke`` or ``--peak``, a flag's value that is not
        a quantity of its kind, or a problem file that cannot be used
        (:class:`~seatopt.problem.ProblemError`); :func:`seatopt.cli.main` prints it in
        one line with exit code 2.
    """
    dt = parse(args.dt, "time", "--dt")
    S = None if args.stroke is None else parse(args.stroke, "length", "--stroke")
    P = None if args.peak is None else parse(args.peak, "acceleration", "--peak")
    if not is_sizing(args.problem):
        if S is None and P is None:
            raise ValueError(
                "--stroke/--peak: give --stroke, --peak or both for a problem without limits"
            )
        problem = load(args.problem)
        occ = problem.occupant
        kw = dict(mass=occ.mass, weight=occ.weight, dt=dt)
        cases = [("", build_pulse(problem), kw, S, P)]
        title = problem.title
    else:
        sizing_problem = load_sizing(args.problem)
        sizing = build_sizing(sizing_problem)
        cases = []
        for case in sizing.load_cases:
            axis = sizing.axis(case.axis)
            kw = dict(mass=sizing.mass, weight=case.weight, dt=dt)
            stroke: float | None = axis.stroke_limit if S is None else S
            peak: float | None = axis.peak_limit if P is None else P
            cases.append((case.name, case.pulse, kw, stroke, peak))
        title = sizing_problem.title
    for name, pulse, _, _, _ in cases:
        _check_step(dt, pulse, name, args)
    out: dict[str, Any] = {"problem": str(args.problem), "title": title, "load_cases": []}
    code = 0
    blocks = []
    for name, pulse, kw, stroke, peak in cases:
        figures, rows, feasible = _bounds_of(pulse, kw, stroke, peak)
        out["load_cases"].append({"name": name, **figures})
        code = max(code, 0 if feasible in (None, True) else 1)
        blocks.append((name, pulse, rows))
    if len(cases) == 1:
        out.update(out.pop("load_cases")[0])
        out.pop("name")
    if args.json:
        print(json.dumps(out, indent=2))
        return code
    print(f"{title or args.problem}\n")
    for name, pulse, rows in blocks:
        if name:
            print(f"  {name}")
        print(f"  floor pulse            peak {pulse.peak / G0:.2f} g, ΔV {pulse.delta_v:.3f} m/s")
        for k, v in rows:
            print(f"  {k:22s} {v}")
    return code


STEPS_PER_PULSE = 20
"""Time steps the bound's grid must put across the shortest pulse (a base pulse or a
secondary): the optimum of the discrete program converges to the limit from above as the
step shrinks, so a coarse step overstates the least peak, and what is printed is no longer
a bound.  On Table I transport 80 ft/s (30 ms secondary) the least peak in 1 ft is 0.01 %
high at a twentieth of the secondary (1.5 ms), 6 % at 50 ms and 70 % at 1 s."""


def _check_step(dt: float, pulse: Pulse | None, case: str, args: argparse.Namespace) -> None:
    """Refuse a ``--dt`` too coarse for ``pulse``, load case ``case`` ("" for a plain
    problem) (:data:`STEPS_PER_PULSE`)."""
    if pulse is None:
        return
    widths = [pulse.duration] + [s.width for s in getattr(pulse, "secondaries", ())]
    shortest = min(w for w in widths if w > 0)
    if dt > shortest / STEPS_PER_PULSE:
        raise ValueError(
            f"--dt: {args.dt!r} is too coarse for {args.problem}"
            + (f", load case {case!r}" if case else "")
            + f": its shortest pulse lasts "
            f"{shortest * 1e3:.4g} ms, and the step must put at least {STEPS_PER_PULSE} "
            f"steps across it (at most {shortest / STEPS_PER_PULSE:.3g} s), or the least "
            "peak found is no longer a bound"
        )


def _bounds_of(
    pulse: Pulse, kw: dict, S: float | None, P: float | None
) -> tuple[dict[str, Any], list[tuple[str, str]], bool | None]:
    """The least peak for stroke S and the least stroke for peak P (either may be None):
    (JSON figures, printed rows, whether S and P are jointly feasible or None)."""
    out: dict[str, Any] = {}
    rows: list[tuple[str, str]] = []
    feasible = None
    if S is not None:
        r = peak_bound(pulse, S, **kw)
        out["peak_bound"] = {"stroke_m": S, "peak_g": r.peak_g, "status": r.status}
        rows.append(
            ("stroke available", f"{S * 1e3:.1f} mm ({convert(S, 'in', 'length'):.2f} in)")
        )
        rows.append(("least possible peak", f"{r.peak_g:.2f} g  [{r.status}, {r.solver}]"))
    if P is not None:
        r = stroke_bound(pulse, P, **kw)
        out["stroke_bound"] = {"peak_g": P / G0, "stroke_m": r.stroke, "status": r.status}
        rows.append(("peak allowed", f"{P / G0:.2f} g"))
        rows.append(
            (
                "least possible stroke",
                f"{r.stroke * 1e3:.1f} mm ({r.stroke / 0.0254:.2f} in)  [{r.status}]",
            )
        )
    if S is not None and P is not None:
        feasible = bool(out["peak_bound"]["peak_g"] <= P / G0 * (1 + 1e-9))
        out["feasible"] = feasible
        rows.append(("verdict", "feasible" if feasible else "INFEASIBLE even for an ideal seat"))
    return out, rows, feasible
