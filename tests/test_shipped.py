"""Every shipped sizing problem (problems/min-*.toml) is a regression case with its optimum
pinned, and the optimiser's answer is held to a brute-force search of the same design space
by the exact simulator alone.

The pinned optima are brute-force figures: :func:`bruteforce.brute_force` (exact simulations
only, no part of seatopt.solve) run on each file as shipped; docs/shipped-problems.md lists
each with its design space and search.  Each slow test recomputes the brute force, so a
pinned value that no longer matches the exact simulator (a changed problem file, pulse
preset or simulator) fails too.

Tolerances:

- the optimiser's verified objective at most 0.1 % above the brute-force optimum (the
  margin of the claim ``optimal``), and not below it by more than 1e-4 relative: the brute
  force resolves its optimum to about 5e-5 (bisection of the force to 1e-5 of its range,
  Brent searches around the best local minima of its grid), and a verified answer further
  below would be a design the exact simulator rejects at a secondary timing the solver did
  not check;
- the recomputed brute-force optimum equal to the pinned one within 1e-4 relative (the same
  computation; the margin covers integrator round-off);
- the optimiser's objective within 0.1 % of the pinned optimum (the same rule, for the
  fast cases that do not recompute the brute force).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pytest
from bruteforce import brute_force

from seatopt.problem import build_sizing, load_sizing
from seatopt.sizing import solve

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
G = 9.80665
M = 90.718474  # kg, 200 lb


@dataclass(frozen=True)
class Pinned:
    """A shipped problem's brute-force optimum (objective unit: g or kg) and the options
    its search needs (see :func:`bruteforce.profile_minimum`)."""

    value: float
    options: dict | None = None


# Brute-force optima, computed by tests/bruteforce.py's brute_force on the shipped files
# (exact simulator only; docs/shipped-problems.md lists the grids and the optimal designs).
# Objective units: g for min-peak-*, kg for min-mass-*.  Default search: a 28-point grid of
# the non-force parameter, the least feasible force at each (16-level scan, bisection to
# 1e-5 of the force range), Brent searches around the three best grid minima.
PINNED: dict[str, Pinned] = {
    # Table I (the preset's cycloidal rise), least peak with 1 ft (elastic-plastic, strength x
    # f_n box); 750-1700 runs each.
    "min-peak-transport-50.toml": Pinned(8.749268),  # at 19.48 Hz, 7784 N
    "min-peak-transport-80.toml": Pinned(16.234619),  # at 29.96 Hz
    "min-peak-transport-130.toml": Pinned(23.004395),  # at 22.59 Hz
    "min-peak-transport-180.toml": Pinned(23.080322),  # at 25.48 Hz
    "min-peak-cargo-50.toml": Pinned(5.411758),  # at 26.47 Hz
    "min-peak-cargo-80.toml": Pinned(8.447327),  # at 25.94 Hz
    "min-peak-cargo-130.toml": Pinned(11.097870),  # at 18.88 Hz
    "min-peak-cargo-180.toml": Pinned(11.154205),  # at 19.68 Hz
    "min-peak-cfr25-562-test2.toml": Pinned(7.766663),  # at 22.89 Hz, 170 lb dummy
    # Duplex: 25 x 25 grid of preload x soft frequency and three 9 x 9 zooms (743 runs).
    "min-peak-duplex-transport-50.toml": Pinned(12.165843),  # preload 8.65 g, soft 2 Hz
    # Worst secondary timing: the full search (28 f_n x 17 timings, 24368 runs) and the
    # test's cheaper one (10 f_n x 9 timings, 10882 runs) agree: 30 Hz (the bound), 16401 N.
    "min-peak-worked-example.toml": Pinned(18.435547, {"points": 10, "timings": 9}),
    "min-mass-vertical-crushable.toml": Pinned(3.812659),  # 8 in stroke (bound), 16467 N
    # Axis by axis (exact: the axes share nothing), the base once; the longitudinal case's
    # second deceleration scanned in 0.05 g steps above the first's bound.  The seats
    # without a break stroke carry their absorbers' capacity up to the stroke limit.
    "min-mass-three-axis.toml": Pinned(8.535496, {"fine_step": 0.05 * G * M}),
}

# Known solver failures (xfail strict: an entry whose problem starts passing fails, and then
# goes).
SOLVER_FAILURES: dict[str, str] = {}


def _cases() -> list:
    return [
        pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=SOLVER_FAILURES[name]))
        if name in SOLVER_FAILURES
        else name
        for name in sorted(PINNED)
    ]


# Solved in the default run (1-2 s each): cargo 50 ft/s, and transport 50 ft/s, whose
# optimum lies in a narrow basin at 19.5 Hz that only a window cut at the seat's early
# unloading verifies (see seatopt.sizing.exact.run_windows).
FAST_CASES = ("min-peak-cargo-50.toml", "min-peak-transport-50.toml")


def _solve(name: str):
    sizing = build_sizing(load_sizing(PROBLEMS / name))
    return sizing, solve(sizing)


def test_every_shipped_sizing_problem_has_a_pinned_optimum():
    shipped = sorted(p.name for p in PROBLEMS.glob("min-*.toml"))
    assert shipped == sorted(PINNED), "pin the brute-force optimum of each new problem"


@pytest.mark.parametrize("name", FAST_CASES)
def test_fast_shipped_case_reaches_its_pinned_optimum(name: str):
    """Shipped problems in the default run: optimal, verified, within 0.1 % of the pinned
    brute-force optimum (and not below it by more than the brute force's resolution).
    0.1 %, not 1 %: transport 50 ft/s's wrong basin (the 30 Hz corner) lies 1.03 % above
    its optimum, and 1 % would barely tell them apart."""
    _, result = _solve(name)
    pinned = PINNED[name].value
    assert result.status == "optimal" and result.verified
    assert pinned * (1 - 1e-4) <= result.objective["value"] <= pinned * 1.001


@pytest.mark.slow
@pytest.mark.parametrize("name", _cases())
def test_shipped_problem_against_brute_force(name: str):
    sizing, result = _solve(name)
    pinned = PINNED[name]
    best = brute_force(sizing, **(pinned.options or {}))
    assert math.isfinite(best.value), "the brute force found no feasible design"
    assert best.value == pytest.approx(pinned.value, rel=1e-4)
    assert result.status == "optimal" and result.verified, result.message
    value = result.objective["value"]
    assert value <= best.value * 1.001, (value, best)
    assert value >= best.value * (1 - 1e-4), (value, best)
