"""Monte Carlo robustness of a seat design: uncertain pulses and occupants.

A sizing optimum sits on its limits for the nominal pulse and the nominal occupant.  A real
crash differs from the design pulse and a real occupant from the 200 lb passenger, so this
module asks how likely a fixed design is to exceed each limit when

- the base pulse's **peak** and **duration** are scaled by uncertain factors (so its
  velocity change, peak × duration, scales with their product),
- each secondary pulse's **size** (peak) is scaled by an uncertain factor and its **start**
  is uniform over the times that keep it on the base pulse
  (:meth:`seatopt.pulses.Composite.secondary_window`), and
- the **occupant mass** is drawn between the 5th and the 95th percentile.

The seat does not change with its occupant: it is built once for the nominal occupant
(its stiffness k = (2πf_n)²·m_nominal and strength are then fixed) and simulated exactly
(:func:`seatopt.batch.simulate`, a chunk of samples at a time) with each sampled mass.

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
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator, Field, ValidationError, model_validator

from ..fileformat import ProblemError, Strict, describe_errors, quantity
from ..physics import pulses
from .executor import Checkpoint, Executor, sweep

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

LB = 0.45359237  # kg per pound (exact)
HYBRID_III_5TH_FEMALE = 108.0 * LB
"""Mass of the Hybrid III 5th percentile female dummy, 108.0 lb (49.0 kg): NHTSA, "Hybrid
III 5th Percentile Female", weight table of the dummy family (49 CFR 572 subpart O)."""
HYBRID_III_95TH_MALE = 223.0 * LB
"""Mass of the Hybrid III 95th percentile male dummy, 223 lb (101.2 kg)."""

_Z95 = 1.6448536269514722  # Φ⁻¹(0.95): the 5th and 95th percentiles are μ ∓ 1.645σ
_COLUMNS = ("peak", "duration", "secondary", "start", "mass")  # the uniforms' columns


# --------------------------------------------------------------------------- the model


def _number_or_range(value: Any) -> Any:
    """A plain number is a fixed factor: the range [x, x]."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return {"min": value, "max": value}
    return value


class Range(Strict):
    """A scale factor, uniform on [min, max] (equal ends: fixed)."""

    min: float = Field(gt=0)
    max: float = Field(gt=0)

    @model_validator(mode="after")
    def _ordered(self) -> Range:
        if self.min > self.max:
            raise ValueError(f"min ({self.min:g}) must not exceed max ({self.max:g})")
        return self

    def at(self, u: np.ndarray) -> np.ndarray:
        """The factor at uniform quantiles ``u`` (inverse CDF)."""
        return self.min + (self.max - self.min) * u


Factor = Annotated[Range, BeforeValidator(_number_or_range)]
Mass = Annotated[float, quantity("mass")]


class MassSpec(Strict):
    """Occupant mass between its 5th and 95th percentiles ``p5`` and ``p95``.

    ``distribution = "uniform"``: uniform on [p5, p95] (the default: every occupant of the
    range equally likely, which weighs the extremes more than a real population does).
    ``"lognormal"``: the log-normal with these 5th and 95th percentiles, restricted to
    [p5, p95] (ln m normal with μ = (ln p5 + ln p95)/2, σ = (ln p95 − ln p5)/(2·1.645)).
    """

    p5: Mass = Field(default=HYBRID_III_5TH_FEMALE, gt=0)
    p95: Mass = Field(default=HYBRID_III_95TH_MALE, gt=0)
    distribution: Literal["uniform", "lognormal"] = "uniform"

    @model_validator(mode="after")
    def _ordered(self) -> MassSpec:
        if self.p5 > self.p95:
            raise ValueError(f"p5 ({self.p5:g} kg) must not exceed p95 ({self.p95:g} kg)")
        if self.distribution == "lognormal" and self.p5 == self.p95:
            raise ValueError("a log-normal mass needs p5 < p95")
        return self

    def at(self, u: np.ndarray) -> np.ndarray:
        """Masses (kg) at uniform quantiles ``u`` (inverse CDF)."""
        if self.distribution == "uniform":
            return self.p5 + (self.p95 - self.p5) * u
        from scipy.special import ndtri

        mu = 0.5 * (math.log(self.p5) + math.log(self.p95))
        sigma = (math.log(self.p95) - math.log(self.p5)) / (2.0 * _Z95)
        # The restriction to [p5, p95] is the middle 90 % of the log-normal's quantiles.
        return np.exp(mu + sigma * ndtri(0.05 + 0.9 * np.asarray(u)))


class RobustModel(Strict):
    """The uncertainty model (the ``[robust]`` table; see docs/sweeps.md for the defaults'
    reasons).  Factors are numbers (fixed) or ``{min, max}`` (uniform)."""

    peak: Factor = Range(min=0.9, max=1.1)
    duration: Factor = Range(min=0.9, max=1.1)
    secondary_size: Factor = Range(min=0.5, max=1.5)
    secondary_start: Literal["uniform", "nominal"] = "uniform"
    occupant_mass: MassSpec = MassSpec()
    samples: int = Field(default=1000, ge=1, le=10_000_000)
    seed: int = Field(default=1, ge=0)


class _RobustFile(Strict):
    robust: RobustModel = RobustModel()


def robust_model(table: dict | None, source: str = "") -> RobustModel:
    """Validate a ``[robust]`` table (None: all defaults).

    Raises
    ------
    ProblemError
        One line per error: the file, the key (``robust.peak.min``) and the rule.
    """
    try:
        return _RobustFile.model_validate({"robust": table or {}}).robust
    except ValidationError as exc:
        raise ProblemError(describe_errors(source or "[robust]", exc, "docs/sweeps.md")) from None


def draw_inputs(model: RobustModel, samples: int, seed: int) -> dict[str, np.ndarray]:
    """Every sample's random inputs: scale factors, secondary start fraction, mass (kg).

    One generator (``numpy.random.default_rng(seed)``) fills an n × 5 matrix of uniforms
    row by row, so sample i is the same for every n ≥ i + 1 and every number of workers.
    """
    u = np.random.default_rng(seed).random((samples, len(_COLUMNS)))
    cols = dict(zip(_COLUMNS, u.T, strict=True))
    return {
        "peak": model.peak.at(cols["peak"]),
        "duration": model.duration.at(cols["duration"]),
        "secondary": model.secondary_size.at(cols["secondary"]),
        "start": cols["start"] if model.secondary_start == "uniform" else np.full(samples, np.nan),
        "mass": model.occupant_mass.at(cols["mass"]),
    }


# --------------------------------------------------------------------------- perturbed pulses


def _stretch(p: pulses.Pulse, peak: float, duration: float) -> pulses.Pulse:
    """A base pulse with its magnitude × ``peak`` and every time span × ``duration``."""
    if isinstance(p, pulses.HalfSine):
        return replace(p, amplitude=p.amplitude * peak, width=p.width * duration)
    if isinstance(p, pulses.Trapezoid):
        return replace(
            p,
            amplitude=p.amplitude * peak,
            rise=p.rise * duration,
            dwell=p.dwell * duration,
            decay=p.decay * duration,
        )
    if isinstance(p, pulses.Triangle):
        return replace(
            p, amplitude=p.amplitude * peak, rise=p.rise * duration, width=p.width * duration
        )
    if isinstance(p, pulses.Record):
        return pulses.Record(p.time * duration, p.values * peak, p.name, p.start)
    raise TypeError(f"robust: cannot perturb a pulse of type {type(p).__name__}")


def perturb(
    pulse: pulses.Pulse,
    peak: float = 1.0,
    duration: float = 1.0,
    secondary: float = 1.0,
    start: float | None = None,
) -> pulses.Pulse:
    """The pulse of one sample.

    Parameters
    ----------
    pulse : Pulse
        The nominal pulse: a base pulse (half-sine, trapezoid, triangle, record), a
        :class:`~seatopt.pulses.Composite` or a :class:`~seatopt.pulses.Sequence` of them.
    peak, duration : float
        Factors on the base pulse's magnitude and on every time span (rise, dwell, decay,
        width; secondary widths too).  ΔV scales by ``peak * duration``.
    secondary : float
        Factor on each secondary half-sine's peak.
    start : float, optional
        Each secondary's start as a fraction of its window on the perturbed base pulse
        (0: earliest, 1: latest).  None: the nominal start, its offset from the base
        pulse's start scaled by ``duration``.

    Returns
    -------
    Pulse
        Of the same kind; a sequence keeps the gaps between its pulses.
    """
    if isinstance(pulse, pulses.Sequence):
        placed: list[pulses.Pulse] = []
        for i, p in enumerate(pulse.pulses):
            q = perturb(p, peak, duration, secondary, start)
            if i:
                gap = p.start - pulse.pulses[i - 1].end
                q = q.shifted(placed[-1].end + gap - q.start)
            placed.append(q)
        return pulses.Sequence(tuple(placed))
    if not isinstance(pulse, pulses.Composite):
        return _stretch(pulse, peak, duration)
    t0 = pulse.base.start
    base = _stretch(pulse.base, peak, duration)
    moved = tuple(
        replace(
            s,
            amplitude=s.amplitude * secondary,
            width=s.width * duration,
            start=t0 + (s.start - t0) * duration,
        )
        for s in pulse.secondaries
    )
    out = pulses.Composite(base, moved)
    if start is None or not moved:
        return out
    windows = [out.secondary_window(i) for i in range(len(moved))]
    return out.with_secondary_start(*(lo + (hi - lo) * start for lo, hi in windows))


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
"""How samples are simulated: the compiled batch simulator (:mod:`seatopt.batch`), or one
:func:`seatopt.physics.simulate.simulate` run each (the reference, a slow cross-check)."""

_CHUNK = 100  # samples in one task: one batch call, one checkpoint line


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

    Attributes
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
        """One row per sample: inputs, then each load case's figures (SI, peak in g)."""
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
        As for :func:`seatopt.studies.executor.sweep`; a task (and a checkpoint line) is a chunk of
        samples, simulated in one batch.
    simulator : {"batch", "reference"}
        See :data:`SIMULATORS`.

    Returns
    -------
    RobustResult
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
    the limits drawn and the exceedance probabilities in the legend.  Returns a Figure."""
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
