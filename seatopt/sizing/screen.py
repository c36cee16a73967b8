"""The global exact screen: a space-filling sample of the whole design box, every design
simulated exactly on the batch simulator (worst secondary start included), ranked.

The sample is a scrambled Sobol sequence (seeded: the same problem screens the same
designs) with the box's centre and corners added, since an optimum often sits on a bound.
Its size follows the number of free parameters and the cost of one design: a load case
whose secondary may start anywhere is swept at :data:`SCREEN_STEP` of the secondary's
width (the refined worst start comes with verification, :func:`seatopt.sizing.exact.exact_case`).
Every design of the sample goes through the batch simulator in one call per load case.
"""

from __future__ import annotations

import math
from itertools import product

import numpy as np
from scipy.stats import qmc

from ..physics import batch
from .exact import Exact, Row, Runs, row, worst_timing
from .model import Free, Sizing, design_values

__all__ = ["screen", "evaluate", "sample", "SCREEN_STEP", "RUN_BUDGET"]

SCREEN_STEP = 0.25
"""The screen's sweep of a secondary's start, as a fraction of the secondary's width."""

MAX_STARTS = 24
"""The screen's starts per secondary at most (a long window is swept more coarsely)."""

RUN_BUDGET = 16_000
"""Exact runs per load case the screen may spend (about half a second)."""

_SEED = 20_261_218


def sample(n_free: int, size: int) -> np.ndarray:
    """``size`` scrambled Sobol points of [0, 1]^n (rounded up to a power of two), the
    centre and the 2^n corners (for n ≤ 6).

    Parameters
    ----------
    n_free : int
        Dimension n of the scaled box, the number of free parameters.
    size : int
        Sobol points wanted; the sample holds the next power of two (at least 2).

    Returns
    -------
    numpy.ndarray
        The scaled designs, one per row: the centre, the corners, then the Sobol points
        (seeded, so one problem always screens the same designs).
    """
    m = max(1, math.ceil(math.log2(max(size, 2))))
    points = qmc.Sobol(d=n_free, scramble=True, seed=_SEED).random_base2(m)
    corners = (
        np.array(list(product((0.0, 1.0), repeat=n_free)))
        if n_free <= 6
        else np.zeros((0, n_free))
    )
    return np.vstack([np.full((1, n_free), 0.5), corners, points])


def _starts(case) -> np.ndarray:
    """The screen's secondary starts of a worst-timing load case, (K, S): a step of
    :data:`SCREEN_STEP` widths, at most :data:`MAX_STARTS` starts per secondary."""
    pulse = case.pulse
    axes = []
    for i, s in enumerate(pulse.secondaries):
        lo, hi = pulse.secondary_window(i)
        count = 1 if hi <= lo else math.ceil((hi - lo) / (SCREEN_STEP * s.width)) + 1
        axes.append(np.linspace(lo, hi, min(count, MAX_STARTS)))
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(axes))


def _size(problem: Sizing, n_free: int) -> int:
    """Designs to screen: 256 per free parameter, fewer where a design costs many runs."""
    runs = max(len(_starts(c)) if worst_timing(c) else 1 for c in problem.load_cases)
    return int(max(64, min(256 * n_free, RUN_BUDGET // runs)))


def screen(problem: Sizing, free: list[Free], size: int | None = None) -> list[Row]:
    """Every design of the sample, simulated exactly and ranked (feasible first by
    objective, then by violation).

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    size : int, optional
        Sobol points of the sample; by default 256 per free parameter, fewer where a
        design costs many runs (:data:`RUN_BUDGET`), at least 64.

    Returns
    -------
    list of Row
        The designs that could be simulated, ranked by :attr:`Row.key`.
    """
    rows = evaluate(problem, free, sample(len(free), size or _size(problem, len(free))))
    rows.sort(key=lambda r: r.key)
    return rows


def evaluate(problem: Sizing, free: list[Free], points: np.ndarray) -> list[Row]:
    """The rows of the scaled designs ``points`` (one batch call per load case, the worst
    start by the screen's sweep), in their order; designs the force laws refuse (a break
    stroke inside the elastic range, a plateau above the strength) are left out.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    points : numpy.ndarray
        Scaled designs, one per row.

    Returns
    -------
    list of Row
        The rows of the designs that could be simulated on every load case.
    """
    designs, kept = [], []
    for s in points:
        values = design_values(problem, free, s)
        try:
            seats = {a.name: a.seat(values[a.name], problem.mass, 1e-4) for a in problem.axes}
        except ValueError:
            continue
        designs.append((values, seats))
        kept.append(s)
    if not designs:
        return []
    per_case = [_case_figures(problem, case, designs) for case in problem.load_cases]
    rows = []
    for d, (values, _) in enumerate(designs):
        exact = [e for figs in per_case if (e := figs[d]) is not None]
        if len(exact) < len(per_case):
            continue  # a load case's run could not finish
        rows.append(row(problem, values, kept[d], exact))
    return rows


def _top(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each row's largest value and its index, the maximum read off the parabola through
    the best sample and its neighbours where it lies between samples: a sampled maximum
    misses the true one by about f''·(step/2)²/2, the parabola's vertex by far less where
    the figure is smooth; the larger of the two is kept."""
    v = np.nan_to_num(values, nan=-np.inf)
    i = np.argmax(v, axis=1)
    best = v[np.arange(len(v)), i]
    if v.shape[1] >= 3:
        j = np.clip(i, 1, v.shape[1] - 2)
        rows = np.arange(len(v))
        a, b, c = v[rows, j - 1], v[rows, j], v[rows, j + 1]
        curve = a - 2 * b + c
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = b - (c - a) ** 2 / (8 * curve)
        inner = (j == i) & (curve < 0) & np.isfinite(vertex)
        best = np.where(inner, np.maximum(best, vertex), best)
    return best, i


def _case_figures(problem: Sizing, case, designs) -> list[Exact | None]:
    """The exact figures of every design on one load case (None: it could not finish)."""
    axis = problem.axis(case.axis)
    seats = [s[axis.name] for _, s in designs]
    spine = axis.dri_limit is not None
    kw = dict(mass=problem.mass, weight=case.weight, v0=case.v0, g=problem.g, dri=spine)
    if worst_timing(case):
        starts = _starts(case)
        res = batch.sweep(seats, case.pulse, starts, **kw)  # (designs, starts)
        ok = np.all(res.ok, axis=1)
        first = starts[:, 0]
        (peak, pk), (stroke, st) = _top(res.peak), _top(res.max_stroke)
        broke, bottomed = np.any(res.broke, axis=1), np.any(res.bottomed, axis=1)
        # a maximum read between the samples at or beyond the break (bottoming) stroke
        # breaks (bottoms) at the start where it is reached
        ends = np.array([(s.slack + s.break_stroke, s.slack + s.bottoming_stroke) for s in seats])
        broke |= stroke >= ends[:, 0]
        bottomed |= stroke > ends[:, 1]
        energy = np.max(np.nan_to_num(res.post_elastic_energy, nan=0.0), axis=1)
        dri = np.max(np.nan_to_num(res.dri, nan=0.0), axis=1)
        peak_start, stroke_start = first[pk], first[st]
    else:
        res = batch.simulate(seats, case.pulse, **kw)
        peak, stroke, broke, bottomed = res.peak, res.max_stroke, res.broke, res.bottomed
        energy, dri, ok = res.post_elastic_energy, res.dri, res.ok
        peak_start = stroke_start = np.full(len(seats), None)
    out: list[Exact | None] = []
    for d, (values, _) in enumerate(designs):
        if not ok[d]:
            out.append(None)
            continue
        out.append(
            Exact(
                peak=float(peak[d]), stroke=float(stroke[d]), broke=bool(broke[d]),
                post_elastic=float(energy[d]), bottomed=bool(bottomed[d]),
                peak_start=None if peak_start[d] is None else float(peak_start[d]),
                stroke_start=None if stroke_start[d] is None else float(stroke_start[d]),
                runs=Runs(problem, values, case), dri=float(dri[d]) if spine else 0.0,
            )
        )  # fmt: skip
    return out
