"""Monte Carlo robustness of a seat design: uncertain pulses and occupants.

A sizing optimum sits on its limits for the nominal pulse and the nominal occupant.  A real
crash differs from the design pulse and a real occupant from the 200 lb passenger, so this
module asks how likely a fixed design is to exceed each limit when

- the base pulse's **peak** and **duration** are scaled by uncertain factors (so its
  velocity change, peak × duration, scales with their product),
- each secondary pulse's **size** (peak) is scaled by an uncertain factor and its **start**
  is uniform over the times that keep it on the base pulse
  (:meth:`seatopt.physics.pulses.Composite.secondary_window`), and
- the **occupant mass** is drawn between the 5th and the 95th percentile.

The seat does not change with its occupant: it is built once for the nominal occupant
(its stiffness k = (2πf_n)²·m_nominal and strength are then fixed) and simulated exactly
(:func:`seatopt.physics.batch.simulate`, a chunk of samples at a time) with each sampled mass.

For each load case and limit (stroke limit, peak limit where set, break, bottoming) the
result is the fraction of samples exceeding it with a **Clopper–Pearson** 95 % interval:
the exact binomial interval, whose coverage is at least 95 % for every true probability
(the normal-approximation interval fails for rare exceedances, and says [0, 0] when none
is seen); for k exceedances in n samples it is [B(0.025; k, n − k + 1),
B(0.975; k + 1, n − k)] with B the beta quantile.

All random inputs are drawn up front from one seeded generator, as an n × 5 matrix of
uniforms filled row by row (sample i's row does not depend on n), and transformed by
inverse CDFs; the samples are therefore the same whatever the number of workers and
whatever order they finish in.  The uncertainty model is the ``[robust]`` table of a sizing
file (docs/sweeps.md).

The model itself (its factors, the samples' inputs and the perturbed pulses) is
:mod:`seatopt.studies.uncertainty`; its public names are re-exported here.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..fileformat import ProblemError
from ..physics import pulses
from .checkpoint import Checkpoint
from .executor import Executor, sweep
from .uncertainty import (
    HYBRID_III_5TH_FEMALE,
    HYBRID_III_95TH_MALE,
    MassSpec,
    Range,
    RobustModel,
    draw_inputs,
    perturb,
    robust_model,
)

__all__ = [
    "HYBRID_III_5TH_FEMALE",
    "HYBRID_III_95TH_MALE",
    "Range",
    "MassSpec",
    "RobustModel",
    "RobustResult",
    "robust_model",
    "draw_inputs",
    "perturb",
    "clopper_pearson",
    "robust_study",
    "histograms",
    "load_design",
]

# --------------------------------------------------------------------------- one sample


@dataclass(frozen=True)
class _Case:
    """What one load case needs in a worker: the fixed seat and the nominal pulse."""

    name: str
    seat: Any
    pulse: pulses.Pulse
    weight: bool
    v0: float


SIMULATORS = ("batch", "reference")
"""How samples are simulated: the compiled batch simulator (:mod:`seatopt.physics.batch`), or one
:func:`seatopt.physics.simulate.simulate` run each (the reference, a slow cross-check)."""

_CHUNK = 100  # samples in one task: one batch call, its samples checkpointed together


@dataclass(frozen=True)
class _Evaluate:
    """A chunk of samples through every load case (picklable: sent to worker processes).

    Returns, per sample, a list (one per load case) of figures, or ``{"error": text}``
    for a sample whose pulse or run failed (the others of its chunk are kept).
    """

    cases: tuple[_Case, ...]
    g: float
    simulator: str = "batch"

    def __call__(self, chunk: list[dict]) -> list:
        out: list = [[] for _ in chunk]
        for case in self.cases:
            alive, moved = [], []
            for i, sample in enumerate(chunk):
                if not isinstance(out[i], list):
                    continue  # failed on an earlier load case
                try:
                    moved.append(
                        perturb(
                            case.pulse,
                            sample["peak"],
                            sample["duration"],
                            sample["secondary"],
                            sample["start"],
                        )
                    )
                    alive.append(i)
                except ValueError as exc:
                    out[i] = {"error": f"{case.name}: {exc}"}
            figures = self._figures(case, moved, [chunk[i]["mass"] for i in alive])
            for i, fig in zip(alive, figures, strict=True):
                out[i] = fig if "error" in fig else out[i] + [fig]
        return out

    def _figures(self, case: _Case, moved: list, masses: list[float]) -> list[dict]:
        if not moved:
            return []
        if self.simulator == "reference":
            return [self._reference(case, p, m) for p, m in zip(moved, masses, strict=True)]
        from ..physics import batch

        res = batch.simulate(
            case.seat, moved, mass=masses, weight=case.weight, v0=case.v0, g=self.g
        )
        return [
            {
                "peak_g": float(res.peak_g[i]),
                "max_stroke_m": float(res.max_stroke[i]),
                "broke": bool(res.broke[i]),
                "bottomed": bool(res.bottomed[i]),
                "secondary_start_s": _secondary_start(p),
            }
            if res.ok[i]
            else {"error": f"{case.name}: the exact simulation could not finish"}
            for i, p in enumerate(moved)
        ]

    def _reference(self, case: _Case, pulse, mass: float) -> dict:
        from ..physics.simulate import simulate

        try:
            tr = simulate(case.seat, pulse, mass=mass, weight=case.weight, v0=case.v0, g=self.g)
        except (RuntimeError, ValueError) as exc:
            return {"error": f"{case.name}: {exc}"}
        return {
            "peak_g": tr.peak_g,
            "max_stroke_m": tr.max_stroke,
            "broke": bool(tr.broke),
            "bottomed": bool(tr.bottomed),
            "secondary_start_s": _secondary_start(pulse),
        }


class _SampleLines(Checkpoint):
    """The study's checkpoint as the sweep sees it: a chunk's results are written one line
    per sample (key ``fingerprint-index``), so that a study of another length or chunking
    resumes every sample it shares; loading and clearing are the study's own."""

    def __init__(self, checkpoint: Checkpoint, fp: str, keys: list[str], chunks: list[list[int]]):
        super().__init__(checkpoint.path)
        self.checkpoint, self.fp = checkpoint, fp
        self.chunks = dict(zip(keys, chunks, strict=True))

    def add(self, key: str, result: list) -> None:
        for i, out in zip(self.chunks[key], result, strict=True):
            self.checkpoint.add(f"{self.fp}-{i}", out)

    def load(self) -> dict:
        return {}

    def clear(self) -> None:
        pass


def _secondary_start(pulse: pulses.Pulse) -> float | None:
    first = pulse.pulses[0] if isinstance(pulse, pulses.Sequence) else pulse
    if isinstance(first, pulses.Composite) and first.secondaries:
        return first.secondaries[0].start
    return None


# --------------------------------------------------------------------------- statistics


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Exact (Clopper–Pearson) confidence interval of a binomial probability.

    The bounds solve P(X ≥ k | p_lo) = α/2 and P(X ≤ k | p_hi) = α/2 for X ~ Bin(n, p),
    α = 1 − ``level``: p_lo = B(α/2; k, n − k + 1), p_hi = B(1 − α/2; k + 1, n − k), with
    p_lo = 0 for k = 0 and p_hi = 1 for k = n.

    Parameters
    ----------
    k : int
        Number of successes (here: samples exceeding a limit), 0 ≤ k ≤ n.
    n : int
        Number of trials (samples), ≥ 1.
    level : float
        Confidence level, 1 − α.

    Returns
    -------
    tuple of float
        (p_lo, p_hi), an interval whose coverage is at least ``level`` for every true p.

    Examples
    --------
    >>> lo, hi = clopper_pearson(0, 1000)
    >>> lo, round(hi, 5)
    (0.0, 0.00368)
    """
    from scipy.stats import beta

    if not (isinstance(n, int | np.integer) and n >= 1 and 0 <= k <= n):
        raise ValueError(f"clopper_pearson: need 0 ≤ k ≤ n and n ≥ 1, got k={k}, n={n}")
    a = 1.0 - level
    lo = 0.0 if k == 0 else float(beta.ppf(a / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi


def _stats(values: np.ndarray) -> dict:
    if values.size == 0:
        return {}
    p5, p50, p95 = np.percentile(values, [5, 50, 95])
    return {
        "mean": float(values.mean()),
        "min": float(values.min()),
        "p5": float(p5),
        "median": float(p50),
        "p95": float(p95),
        "max": float(values.max()),
    }


# --------------------------------------------------------------------------- the study


@dataclass
class RobustResult:
    """A Monte Carlo study's outcome.

    Parameters
    ----------
    inputs : dict of arrays
        Every sample's inputs (:func:`draw_inputs`).
    outputs : list
        Per sample, a list (one per load case) of {peak_g, max_stroke_m, broke, bottomed,
        secondary_start_s}; None for a sample that failed or was not reached.
    failed : dict
        Sample index → error text.
    interrupted : bool
        Ctrl-C stopped the study; the finished samples are in the checkpoint.
    summary : dict
        Probabilities of exceedance with their intervals, distributions (:meth:`to_json`).
    """

    inputs: dict[str, np.ndarray]
    outputs: list
    failed: dict[int, str]
    interrupted: bool
    summary: dict

    def csv(self) -> str:
        """The samples as the table of ``robust.csv``.

        Returns
        -------
        str
            A header, then one row per finished sample: its index and inputs (scale
            factors, secondary start fraction, mass in kg), then each load case's peak (g),
            maximum stroke (m), break and bottoming (0 or 1) and secondary start (s).
        """
        names = [lc["name"] for lc in self.summary["load_cases"]]
        head = ["sample", "peak_scale", "duration_scale", "secondary_scale"]
        head += ["secondary_start_fraction", "mass_kg"]
        for name in names:
            head += [f"{name}: {k}" for k in ("peak_g", "max_stroke_m", "broke", "bottomed")]
            head.append(f"{name}: secondary_start_s")
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(head)
        for i, out in enumerate(self.outputs):
            if out is None:
                continue
            start = self.inputs["start"][i]
            row: list = [i, *(repr(float(self.inputs[k][i])) for k in ("peak", "duration"))]
            row += [repr(float(self.inputs["secondary"][i])), "" if np.isnan(start) else start]
            row.append(repr(float(self.inputs["mass"][i])))
            for c in out:
                row += [repr(c["peak_g"]), repr(c["max_stroke_m"]), int(c["broke"])]
                row += [
                    int(c["bottomed"]),
                    "" if c["secondary_start_s"] is None else c["secondary_start_s"],
                ]
            w.writerow(row)
        return buf.getvalue()


def _design_cases(sizing, design: dict) -> tuple[_Case, ...]:
    """The fixed seat of each load case, built for the nominal occupant."""
    cases = []
    for case in sizing.load_cases:
        axis = sizing.axis(case.axis)
        if axis.name not in design:
            raise ValueError(f"design: no parameters for the {axis.name} axis")
        seat = axis.seat(design[axis.name], sizing.mass, 1e-4)
        cases.append(_Case(case.name, seat, case.pulse, case.weight, case.v0))
    return tuple(cases)


def _fingerprint(sizing, design: dict, model: RobustModel, seed: int) -> str:
    """A short hash of everything a sample's result depends on except its index: a
    checkpoint's points are reused only by the same study."""
    text = json.dumps(
        {
            "model": model.model_dump(exclude={"samples", "seed"}),
            "seed": seed,
            "design": design,
            "mass": sizing.mass,
            "g": sizing.g,
            "cases": [repr(c) for c in sizing.load_cases],
            "axes": [repr(a) for a in sizing.axes],
        },
        sort_keys=True,
        default=repr,
    )
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def robust_study(
    sizing,
    design: dict,
    model: RobustModel | None = None,
    *,
    samples: int | None = None,
    seed: int | None = None,
    executor: Executor | None = None,
    checkpoint: Checkpoint | str | Path | None = None,
    resume: bool = False,
    simulator: str = "batch",
) -> RobustResult:
    """Monte Carlo study of a fixed design against the uncertainty model.

    Parameters
    ----------
    sizing : seatopt.sizing.Sizing
        The problem (:func:`seatopt.problem.build_sizing`): axes with their limits, load
        cases, nominal occupant mass.
    design : dict
        {axis: {parameter: SI value}} (``SizingResult.design`` or result.json's ``design``).
    model : RobustModel, optional
        The uncertainty model (default: every default of docs/sweeps.md).
    samples, seed : int, optional
        Override the model's.
    executor, checkpoint, resume
        As for :func:`seatopt.studies.executor.sweep`; a task is a chunk of samples,
        simulated in one batch and checkpointed a line per sample.
    simulator : {"batch", "reference"}
        See :data:`SIMULATORS`.

    Returns
    -------
    RobustResult
        Every sample's inputs and figures, the failed samples' errors, and the summary:
        per load case and limit, the probability of exceedance with its 95 %
        Clopper–Pearson interval, the distributions of peak and stroke and the nominal
        figures.  Ctrl-C returns what is done with ``interrupted=True``.
    """
    model = model or RobustModel()
    n = model.samples if samples is None else int(samples)
    seed = model.seed if seed is None else int(seed)
    if n < 1:
        raise ValueError(f"robust: samples must be at least 1, got {n}")
    cases = _design_cases(sizing, design)
    inputs = draw_inputs(model, n, seed)
    items = [
        {
            "peak": float(inputs["peak"][i]),
            "duration": float(inputs["duration"][i]),
            "secondary": float(inputs["secondary"][i]),
            "start": None if np.isnan(inputs["start"][i]) else float(inputs["start"][i]),
            "mass": float(inputs["mass"][i]),
        }
        for i in range(n)
    ]
    if simulator not in SIMULATORS:
        raise ValueError(f"robust: simulator must be one of {SIMULATORS}, got {simulator!r}")
    fp = _fingerprint(sizing, design, model, seed)
    evaluate = _Evaluate(cases, sizing.g, simulator)
    # The design's own figures (nominal pulse and occupant), beside the distributions;
    # first, so that a design the simulator cannot run fails before the sweep.
    (nominal,) = evaluate(
        [dict(peak=1.0, duration=1.0, secondary=1.0, start=None, mass=sizing.mass)]
    )
    if "error" in nominal:
        raise ValueError(f"robust: the nominal design: {nominal['error']}")
    t0 = time.perf_counter()
    if checkpoint is not None and not isinstance(checkpoint, Checkpoint):
        checkpoint = Checkpoint(checkpoint)
    saved = checkpoint.load() if (checkpoint is not None and resume) else {}
    if checkpoint is not None and not resume:
        checkpoint.clear()
    outputs: list = [saved.get(f"{fp}-{i}") for i in range(n)]
    resumed = sum(o is not None for o in outputs)
    todo = [i for i in range(n) if outputs[i] is None]
    chunks = [todo[j : j + _CHUNK] for j in range(0, len(todo), _CHUNK)]
    keys = [f"{fp}-from-{c[0]}" for c in chunks]
    res = sweep(
        evaluate,
        [[items[i] for i in c] for c in chunks],
        keys=keys,
        executor=executor,
        checkpoint=None if checkpoint is None else _SampleLines(checkpoint, fp, keys, chunks),
        label="robust samples",
    )
    failed: dict[int, str] = {}
    for key, chunk in zip(keys, chunks, strict=True):
        if key in res.failed:
            failed.update(dict.fromkeys(chunk, res.failed[key]))
        for i, out in zip(chunk, res.done.get(key) or [], strict=False):
            outputs[i] = out
    for i, out in enumerate(outputs):
        if isinstance(out, dict):
            failed[i], outputs[i] = out["error"], None
    summary = _summary(sizing, design, model, n, seed, outputs, failed)
    for lc, fig in zip(summary["load_cases"], nominal, strict=True):
        lc["nominal"] = fig
    summary.update(
        time_s=time.perf_counter() - t0,
        resumed=resumed,
        interrupted=res.interrupted,
        executor=repr(executor) if executor is not None else "Executor(in this process)",
    )
    return RobustResult(inputs, outputs, failed, res.interrupted, summary)


def _limits(sizing, case) -> list[tuple[str, float | None, str]]:
    """(limit, SI value, unit) of a load case's axis: stroke, peak (where set), break,
    bottoming."""
    axis = sizing.axis(case.axis)
    out = [("stroke", axis.stroke_limit, "m")]
    if axis.peak_limit is not None:
        out.append(("peak", axis.peak_limit / sizing.g, "g"))
    return out + [("break", None, ""), ("bottoming", None, "")]


def _exceeds(limit: str, value: float | None, fig: dict) -> bool:
    if limit == "stroke":
        return fig["max_stroke_m"] > value
    if limit == "peak":
        return fig["peak_g"] > value
    return bool(fig["broke"] if limit == "break" else fig["bottomed"])


def _summary(sizing, design, model, n, seed, outputs, failed) -> dict:
    done = [o for o in outputs if o is not None]
    m = len(done)
    cases = []
    for j, case in enumerate(sizing.load_cases):
        figs = [o[j] for o in done]
        limits = []
        for name, value, unit in _limits(sizing, case):
            k = sum(_exceeds(name, value, f) for f in figs)
            lo, hi = clopper_pearson(k, m) if m else (0.0, 1.0)
            limits.append(
                {
                    "limit": name,
                    "value": value,
                    "unit": unit,
                    "exceeded": k,
                    "probability": k / m if m else None,
                    "ci95": [lo, hi],
                }
            )
        k_any = sum(any(_exceeds(nm, v, f) for nm, v, _ in _limits(sizing, case)) for f in figs)
        cases.append(
            {
                "name": case.name,
                "axis": case.axis,
                "limits": limits,
                "any_limit": {
                    "exceeded": k_any,
                    "probability": k_any / m if m else None,
                    "ci95": list(clopper_pearson(k_any, m)) if m else [0.0, 1.0],
                },
                "peak_g": _stats(np.array([f["peak_g"] for f in figs])),
                "max_stroke_m": _stats(np.array([f["max_stroke_m"] for f in figs])),
            }
        )
    return {
        "samples": n,
        "completed": m,
        "failed": len(failed),
        "seed": seed,
        "interval": "Clopper-Pearson (exact binomial), 95 %",
        "model": model.model_dump(exclude={"samples", "seed"}),
        "design": design,
        "nominal_mass_kg": sizing.mass,
        "load_cases": cases,
    }


# --------------------------------------------------------------------------- charts


def histograms(result: RobustResult, sizing, index: int):
    """Histograms of one load case's peak occupant deceleration (g) and stroke (mm), with
    the limits drawn and the exceedance probabilities in the legend.

    Parameters
    ----------
    result : RobustResult
        The study's outcome.
    sizing : seatopt.sizing.Sizing
        The problem it was run for.
    index : int
        The load case's index in ``sizing.load_cases``.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, peak and stroke (inches on the top axis), drawn headless (Agg).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    case = sizing.load_cases[index]
    lc = result.summary["load_cases"][index]
    figs = [o[index] for o in result.outputs if o is not None]
    peak = np.array([f["peak_g"] for f in figs])
    stroke = np.array([f["max_stroke_m"] for f in figs]) * 1e3
    by_name = {lim["limit"]: lim for lim in lc["limits"]}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3), constrained_layout=True)
    panels = (
        (axes[0], peak, "peak occupant deceleration (g)", "peak", 1.0, "g", "C3"),
        (axes[1], stroke, "maximum seat stroke (mm)", "stroke", 1e3, "mm", "C0"),
    )
    for ax, data, xlabel, limit, scale, unit, color in panels:
        ax.hist(data, bins=_bins(data), color=color, alpha=0.75, label=f"{data.size} samples")
        lim = by_name.get(limit)
        if lim is not None:
            lo, hi = lim["ci95"]
            ax.axvline(
                lim["value"] * scale,
                color="k",
                lw=1.6,
                ls="--",
                label=f"{limit} limit {lim['value'] * scale:.4g} {unit}: "
                f"P(exceed) = {lim['probability']:.3f} [{lo:.3f}, {hi:.3f}]",
            )
        nominal = lc["nominal"]["peak_g" if limit == "peak" else "max_stroke_m"] * scale
        ax.axvline(nominal, color="0.3", lw=1.2, ls=":", label=f"nominal {nominal:.4g} {unit}")
        ax.set(xlabel=xlabel, ylabel="samples")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=8)
    sec = axes[1].secondary_xaxis("top", functions=(lambda mm: mm / 25.4, lambda i: i * 25.4))
    sec.set_xlabel("maximum seat stroke (in)")
    fig.suptitle(
        f"{case.name}: Monte Carlo, {peak.size} samples (95 % Clopper–Pearson intervals)",
        fontsize=11,
    )
    return fig


def _bins(data: np.ndarray) -> int | np.ndarray:
    if data.size == 0 or np.ptp(data) == 0:
        return 1
    return int(np.clip(np.sqrt(data.size), 10, 60))


# --------------------------------------------------------------------------- the design studied


def load_design(path: str | Path, sizing) -> dict[str, dict[str, float]]:
    """The ``design`` of a result.json written by ``seatopt solve --out``, checked.

    Parameters
    ----------
    path : str or Path
        The result.json file.
    sizing : seatopt.sizing.Sizing
        The problem the design is for: the design must give every axis of it a seat its
        force law accepts.

    Returns
    -------
    dict
        {axis: {parameter: SI value}}.

    Raises
    ------
    ProblemError
        The file cannot be read, is not JSON, or its design does not fit the problem
        (the message names the file, the key and the rule).
    """
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except OSError as exc:
        raise ProblemError(f"{p}: cannot read the file ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise ProblemError(f"{p}: not valid JSON: {exc}") from None
    design = data.get("design") if isinstance(data, dict) else None
    if not isinstance(design, dict) or not design:
        raise ProblemError(f"{p}: design: missing or empty (a result.json of seatopt solve)")
    for axis in sizing.axes:
        params = design.get(axis.name)
        if not isinstance(params, dict):
            raise ProblemError(f"{p}: design.{axis.name}: missing (the problem has this axis)")
        for key, value in params.items():
            number = isinstance(value, int | float) and not isinstance(value, bool)
            if not (number and math.isfinite(value)):
                raise ProblemError(
                    f"{p}: design.{axis.name}.{key}: must be a finite number, got {value!r}"
                )
        try:
            axis.seat(params, sizing.mass, 1e-4)
        except KeyError as exc:
            raise ProblemError(
                f"{p}: design.{axis.name}.{exc.args[0]}: missing (a parameter of the "
                f"{axis.law} seat)"
            ) from None
        except (ValueError, TypeError) as exc:
            raise ProblemError(f"{p}: design.{axis.name}: {exc}") from None
    return design
