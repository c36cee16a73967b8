"""The sizing optimiser against known optima (closed forms, brute force)."""

import math

import numpy as np
import pytest
from bruteforce import brute_force

from seatopt import pulses
from seatopt.solve import Axis, LoadCase, Sizing, Var, solve

M = 90.718474
G = 9.80665


def test_velocity_step_into_crushable_absorber_known_optimum():
    """Least peak for a velocity step ΔV into a crushable absorber with stroke S.

    A crushable seat with onset stiffness k holds F = k·x up to x_c = F/k, then F.  Energy:
    ½mΔV² = ½F·x_c + F·(S − x_c), i.e. F²/k − 2S·F + mΔV² = 0, whose smaller root is the
    least crush force (and so the least peak F/m) that stops the occupant within S.  The
    optimiser sees only the bounds on F; it must find this root.  Tolerance 0.2 %: the
    verified optimum sits at or above the root by the back-off margin (the exact stroke
    may not exceed S), which is a few hundredths of a percent here.
    """
    dv, stroke, k = 8.0, 0.2, 2e7
    quiet = pulses.Record(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    axis = Axis(
        "vertical",
        "crushable",
        {"crush_force": Var(5 * G * M, 40 * G * M)},
        stroke_limit=stroke,
        stiffness=k,
    )
    problem = Sizing(
        axes=(axis,),
        load_cases=(LoadCase("step", "vertical", quiet, v0=dv),),
        mass=M,
        objective="peak_g",
    )
    result = solve(problem)
    f_star = (2 * stroke - math.sqrt(4 * stroke**2 - 4 * M * dv**2 / k)) / (2 / k)
    assert result.status == "optimal" and result.verified
    assert result.objective["value"] == pytest.approx(f_star / M / G, rel=2e-3)
    assert result.objective["value"] >= f_star / M / G * (1 - 1e-6)  # never below the root
    assert result.load_cases[0]["max_stroke_m"] <= stroke
    assert any(a["constraint"] == "stroke" for a in result.active)


@pytest.mark.slow
def test_worked_example_pulse_against_brute_force_grid():
    """Least peak of an elastic–plastic seat (plateau = strength) with 1 ft of stroke in the
    80 ft/s transport pulse, over strength 8–40 g and f_n 3–30 Hz: the optimiser's verified
    answer must be within 1 % of the best grid point of a brute-force search by the exact
    simulator (tests/bruteforce.py: the least feasible strength on a 28-point f_n grid,
    refined), and, being verified, not below the refined optimum by more than its
    resolution (1e-4)."""
    pulse = pulses.table_i("transport", 80)
    axis = Axis(
        "longitudinal",
        "elastic-plastic",
        {"strength": Var(8 * G * M, 40 * G * M), "natural_frequency": Var(3.0, 30.0)},
        stroke_limit=0.3048,
    )
    problem = Sizing(
        axes=(axis,),
        load_cases=(LoadCase("t80", "longitudinal", pulse),),
        mass=M,
        objective="peak_g",
    )
    result = solve(problem)
    best = brute_force(problem)
    assert result.status == "optimal"
    assert best.value * (1 - 1e-4) <= result.objective["value"] <= best.grid_value * 1.01


@pytest.mark.slow
def test_min_mass_crushable_against_brute_force_grid():
    """The shipped least-mass vertical absorber against a brute-force search of exact
    simulations over the same box (crush force 5–20 g, bottoming stroke 2–8 in), keeping the
    designs that meet 20 g, 8 in and do not bottom (tests/bruteforce.py: the least feasible
    crush force on a 28-point stroke grid, refined): the optimiser's verified mass must be
    within 1 % of the best grid point, and not below the refined optimum by more than its
    resolution (1e-4)."""
    from seatopt.problem import build_sizing, load_sizing

    sizing = build_sizing(load_sizing("problems/min-mass-vertical-crushable.toml"))
    result = solve(sizing)
    assert result.status == "optimal"
    best = brute_force(sizing)
    assert best.value * (1 - 1e-4) <= result.objective["value"] <= best.grid_value * 1.01
