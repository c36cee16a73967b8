"""The sizing solver on seeded random problems, against an independent optimum.

The problems come from :mod:`random_problems` (every law, any subset of its parameters free,
Table I and 14 CFR x.562 pulses, fixed and worst timing, one to three axes, both
objectives); the optima from :mod:`exact_search` (a grid and COBYLA on the batch simulator,
never the NLP), pinned in ``data/random_optima.json`` by :func:`pinned_optimum` and
recomputed by the slow test.  Each solve must be verified, hold at every one of a dense set
of secondary starts, and come within 0.5 % of the independent optimum (it may be lower: the
independent search is a grid and a local method, not a proof).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from bruteforce import force_law
from exact_search import exact_search
from random_problems import random_problem

from seatopt import batch, pulses
from seatopt.sizing import Var, solve

PINS = Path(__file__).resolve().parent / "data" / "random_optima.json"
GAP = 5e-3

# Seeds of the default run: feasible problems, three with a secondary at its worst start.
FAST = (1, 5, 9, 10, 12, 14, 16, 21, 23, 25)
# More for the slow run: the other seeds of bench_random's first 30, feasible or not.
SLOW = (2, 6, 7, 8, 11, 13, 15, 17, 18, 19, 22, 27, 28)
NO_DESIGN = (24, 26, 29)  # the independent search finds no feasible design


def pinned_optimum(seed: int) -> dict:
    """The independent optimum of a seed: {"value", "design"} (value None: infeasible)."""
    best = exact_search(random_problem(seed))
    return {"value": best.value, "design": best.design}


def _pins() -> dict:
    return json.loads(PINS.read_text()) if PINS.exists() else {}


def violations(problem, result, starts: int) -> int:
    """Secondary starts (``starts`` evenly spaced in each worst-timing case's window) at
    which the reported design exceeds a limit, breaks or bottoms; a fixed-timing case
    counts as one start."""
    count = 0
    for case in problem.load_cases:
        axis = problem.axis(case.axis)
        values = {
            k: v
            for k, v in result.design[axis.name].items()
            if isinstance(axis.params.get(k), Var)
        }
        seat = force_law(axis, values, problem.mass)
        kw = dict(mass=problem.mass, weight=case.weight, v0=case.v0, g=problem.g)
        if case.worst and isinstance(case.pulse, pulses.Composite):
            lo, hi = case.pulse.secondary_window()
            res = batch.sweep(seat, case.pulse, np.linspace(lo, hi, starts), **kw)
        else:
            res = batch.simulate(seat, [case.pulse], **kw)
        bad = (res.max_stroke > axis.stroke_limit * (1 + 1e-9)) | res.broke | res.bottomed
        if axis.peak_limit is not None:
            bad |= res.peak > axis.peak_limit * (1 + 1e-9)
        count += int(np.sum(bad))
    return count


def _check(seed: int, optimum: float, starts: int) -> None:
    problem = random_problem(seed)
    result = solve(problem)
    assert result.status in ("optimal", "local") and result.verified, result.message
    assert result.objective["value"] <= optimum * (1 + GAP)
    assert violations(problem, result, starts) == 0


@pytest.mark.parametrize("seed", FAST)
def test_random_problem_reaches_its_independent_optimum(seed):
    _check(seed, _pins()[str(seed)]["value"], starts=2000)


@pytest.mark.slow
@pytest.mark.parametrize("seed", FAST + SLOW + NO_DESIGN)
def test_pinned_optimum_is_what_the_independent_search_finds(seed):
    """The pins are the independent search's own answer: recomputed, the same to 1e-9."""
    pin = _pins()[str(seed)]["value"]
    got = pinned_optimum(seed)["value"]
    assert got == pin if pin is None else got == pytest.approx(pin, rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("seed", NO_DESIGN)
def test_where_no_design_is_known_any_answer_holds(seed):
    """Where the independent search finds no feasible design, the solver reports none,
    or one that holds at every one of 20,000 starts (the search then missed it)."""
    problem = random_problem(seed)
    result = solve(problem)
    if result.status in ("optimal", "local"):
        assert violations(problem, result, 20_000) == 0
    else:
        assert result.status in ("infeasible", "unverified")


# Known shortfalls (xfail strict: each must start passing, and then its entry goes).
SHORT = {
    6: "the answer (local, the descended design) is 0.6 % above the independent optimum: the "
    "NLP does not verify within the work budget (a worst-timing break-stroke problem)",
}


@pytest.mark.slow
@pytest.mark.parametrize(
    "seed",
    [
        pytest.param(s, marks=pytest.mark.xfail(strict=True, reason=SHORT[s])) if s in SHORT else s
        for s in SLOW
    ],
)
def test_more_random_problems_reach_their_independent_optima(seed):
    _check(seed, _pins()[str(seed)]["value"], starts=20_000)


def test_the_default_seeds_cover_worst_timing_and_both_objectives():
    """The default run's seeds are the suite's claim: at least ten, worst timing and a
    least-mass problem among them."""
    problems = [random_problem(s) for s in FAST]
    assert len(FAST) >= 10
    assert any(c.worst for p in problems for c in p.load_cases)
    assert {p.objective for p in problems} == {"peak_g", "mass"}
