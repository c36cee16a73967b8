"""``seatopt robust``: the Monte Carlo study of a design, the chance of exceeding each limit
under an uncertain pulse and occupant (:mod:`seatopt.studies.robust`)."""

from __future__ import annotations

import argparse
import io
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..files import write_atomic
from ..problem import ProblemError, SizingProblem, build_sizing, load_sizing
from ..provenance import provenance, run_options, study
from ..studies.executor import Checkpoint
from ..studies.robust import RobustResult, histograms, load_design, robust_model, robust_study
from .options import add_arguments, add_verb, executor_from_args, keep_finished, whole_number

CHECKPOINT = "robust-checkpoint.jsonl"
"""The study's checkpoint file in its output folder."""

if TYPE_CHECKING:
    from ..sizing import Sizing

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``robust`` verb, its arguments and its handler :func:`run`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned for the ``seatopt`` command
        (:func:`seatopt.cli.main`), to which the verb's parser is added.
    """
    p = add_verb(subparsers, "robust")
    p.add_argument("problem", help="sizing problem (TOML); its [robust] table is the model")
    p.add_argument(
        "--samples",
        type=whole_number(1),
        default=None,
        help="number of samples (default: [robust] or 1000)",
    )
    p.add_argument(
        "--seed", type=whole_number(0), default=None, help="random seed (default: [robust] or 1)"
    )
    p.add_argument(
        "--design", help="result.json of seatopt solve --out (default: solve the problem)"
    )
    p.add_argument("--out", help="folder for robust.json, robust-samples.csv, charts, checkpoint")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the study, print its summary (or its JSON) and write ``--out``'s files.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``problem`` (the sizing file, whose ``[robust]`` table is
        the uncertainty model), ``samples`` and ``seed`` (None: the table's, else the
        default), ``design`` (a ``result.json``, or None: solve the problem), ``out``,
        ``json`` and the executor's ``workers``, ``dask`` and ``resume``.

    Returns
    -------
    int
        The exit code: 130 if interrupted (the samples done are kept in ``--out``'s
        checkpoint), else 0.

    Raises
    ------
    ValueError
        For ``--resume`` without ``--out``, a Dask scheduler that cannot be reached, or a
        problem file, ``[robust]`` table or design that cannot be used
        (:class:`~seatopt.problem.ProblemError`); :func:`seatopt.cli.main` prints it in
        one line with exit code 2.
    """
    problem = load_sizing(args.problem)
    sizing = build_sizing(problem)
    model = robust_model(problem.robust, f"{args.problem}")
    if args.resume and not args.out:
        raise ValueError("--resume: needs --out, the folder of the checkpoint to resume")
    # The sample count is not part of the study: samples are keyed by their index, so a
    # longer or shorter study resumes every sample it shares.
    options = {k: v for k, v in run_options(args).items() if k != "samples"}
    fp = study(args.problem, options)
    out = Path(args.out) if args.out else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        keep_finished(out / CHECKPOINT, fp, args)  # before any work
    design = load_design(args.design, sizing) if args.design else _solved_design(sizing, problem)
    try:
        executor = executor_from_args(args)
    except RuntimeError as exc:  # no distributed package, or no scheduler at the address
        raise ValueError(f"--dask: {exc}") from None
    with executor as ex:
        result = robust_study(
            sizing,
            design,
            model,
            samples=args.samples,
            seed=args.seed,
            executor=ex,
            checkpoint=None if out is None else Checkpoint(out / CHECKPOINT, fp),
            resume=args.resume,
        )
    summary = {
        "problem": str(args.problem),
        "title": problem.title,
        "design_from": args.design or "seatopt solve (the problem's optimum)",
        **result.summary,
        "provenance": provenance(args.problem, run_options(args)),
    }
    if result.interrupted:
        print(
            f"seatopt robust: interrupted after {result.summary['completed']} of "
            f"{result.summary['samples']} samples"
            + (f"; continue with --resume --out {out}" if out else ""),
            file=sys.stderr,
        )
        return 130
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        _print(problem.title or str(args.problem), summary)
    if out is not None:
        written = _write(out, result, sizing, summary)
        if not args.json:
            print("\nwrote " + ", ".join(written))
    return 0


def _solved_design(sizing: Sizing, problem: SizingProblem) -> dict:
    from ..sizing import solve

    opts = problem.options
    result = solve(sizing, starts=opts.starts)
    if not result.design:
        raise ProblemError(
            f"{problem.source}: the sizing problem has no solution ({result.status})"
        )
    if result.status != "optimal":
        print(f"seatopt robust: warning: the optimum is {result.status}", file=sys.stderr)
    return result.design


def _write(out: Path, result: RobustResult, sizing: Sizing, summary: dict) -> list[str]:
    files = {"robust.json": json.dumps(summary, indent=2), "robust-samples.csv": result.csv()}
    for name, text in files.items():
        write_atomic(out / name, text)
    written = [str(out / n) for n in files]
    for i in range(len(sizing.load_cases)):
        fig = histograms(result, sizing, i)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=120)
        path = out / f"robust-{i + 1}.png"
        write_atomic(path, buf.getvalue())
        written.append(str(path))
    return written


def _print(title: str, s: dict) -> None:
    print(f"{title}\n")
    print(
        f"  Monte Carlo       {s['completed']} of {s['samples']} samples (seed {s['seed']}), "
        f"{s['failed']} failed, {s['time_s']:.1f} s"
    )
    print(f"  intervals         {s['interval']}")
    for lc in s["load_cases"]:
        pk, st = lc["peak_g"], lc["max_stroke_m"]
        print(f"\n  {lc['name']}")
        nom = lc["nominal"]
        print(
            f"    nominal         peak {nom['peak_g']:.2f} g, stroke "
            f"{nom['max_stroke_m'] * 1e3:.1f} mm (design pulse, nominal occupant)"
        )
        if pk:
            print(
                f"    peak            median {pk['median']:.2f} g, 5–95 % "
                f"{pk['p5']:.2f}–{pk['p95']:.2f} g, max {pk['max']:.2f} g"
            )
            print(
                f"    stroke          median {st['median'] * 1e3:.1f} mm, 5–95 % "
                f"{st['p5'] * 1e3:.1f}–{st['p95'] * 1e3:.1f} mm, max {st['max'] * 1e3:.1f} mm"
            )
        for lim in [*lc["limits"], {"limit": "any limit", "value": None, **lc["any_limit"]}]:
            value = "" if lim["value"] is None else _limit_text(lim)
            lo, hi = lim["ci95"]
            p = lim["probability"]
            print(
                f"    {lim['limit'] + value:24s} P(exceed) = {'n/a' if p is None else f'{p:.4f}'}"
                f"  [{lo:.4f}, {hi:.4f}]  ({lim['exceeded']} samples)"
            )


def _limit_text(lim: dict) -> str:
    if lim["unit"] == "m":
        return f" {lim['value'] * 1e3:.0f} mm"
    return f" {lim['value']:.4g} {lim['unit']}"
