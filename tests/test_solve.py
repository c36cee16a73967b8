"""The sizing optimiser against known optima (closed forms, brute force)."""

import math
import os
import signal
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from bruteforce import brute_force

from seatopt import pulses
from seatopt.problem import build_sizing, load_sizing
from seatopt.solve import (
    _NLP,
    Axis,
    LoadCase,
    Sizing,
    Var,
    _axis_problems,
    _edge_level,
    _exact_row,
    _first_edge,
    _Free,
    _free_variables,
    _IterationCap,
    _run,
    _scenarios,
    _values,
    solve,
)

M = 90.718474
G = 9.80665
PROBLEMS = Path(__file__).resolve().parent.parent / "problems"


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


def test_second_deceleration_nlp_at_a_fixed_design_matches_the_exact_run():
    """The NLP of Table I's first and second deceleration (0.5 s apart, the three-axis
    seat's longitudinal case) with the design held fixed: its windows chained by their
    states, the cut at the first largest stroke moved by the NLP to where its velocity
    vanishes.  The NLP's largest stroke (made in the second deceleration, after the
    rebound and 0.6 s of free flight) must agree with the exact simulator's within the
    verification's 1 mm with the wide smoothing band (measured 0.5 mm), and within 0.2 mm
    after the narrow stage a round runs when the wide band fails to verify (measured
    0.06 mm: the band's error shrinks with it).  The cut must sit where the exact run
    turns (its unloading event) within 0.1 ms, a thirtieth of the window's mean interval
    (measured: 6 µs; a cut left where the mesh was laid would miss by the design's move,
    ~10 ms per 0.1 of scaled strength).  The design lies next to the brute-force optimum
    (18.8 g, 23.6 Hz)."""
    sizing = build_sizing(load_sizing(PROBLEMS / "min-mass-three-axis.toml"))
    sub = _axis_problems(sizing)[0]
    free = _free_variables(sub)
    s = np.array([0.34, 0.75])
    _, _, _, exact = _exact_row(sub, free, s, 5)
    nlp = _NLP(sub, free, _scenarios(sub, exact), {}, None, (s, s))
    w0 = nlp.guess(s)
    # The start settled onto the NLP's model, all three chained windows (one with a
    # moving cut): defects at Newton's tolerance, not the exact samples' misfit.
    assert max(nlp._defect(w0, 5e-3, k) for k in range(len(nlp.trajs))) < 1e-8
    w, stats = nlp.solve(w0)
    assert stats["return_status"] == "Solve_Succeeded"
    run = _run(sub, _values(sub, free, s), sub.load_cases[0], None)
    turn = min((e.t for e in run.events if e.kind == "unloading"), key=lambda t: abs(t - 0.16))
    assert abs(nlp.starts(w)[1] - turn) < 1e-4
    assert abs(nlp.figures(w)[0][0] - run.max_stroke) < 1e-3
    w, _ = nlp.narrow(w)
    assert abs(nlp.starts(w)[1] - turn) < 1e-4
    assert abs(nlp.figures(w)[0][0] - run.max_stroke) < 2e-4


def _counted(margin):
    """A ``fits`` for :func:`_edge_level` from a margin function, counting its calls."""
    calls = []

    def fits(level):
        calls.append(level)
        return margin(level), level  # the "row" is the level itself

    return fits, calls


# The stroke margin of the three-axis seat's longitudinal axis at 0.75 of its frequency
# range, against the strength level: exact runs at steps of 0.01 (session 5).
_LEVELS = np.linspace(0.25, 0.55, 31)
_MARGINS = np.array(
    [2.1061, 2.0086, 1.9145, 1.8216, 1.7272, 1.627, 1.5149, 1.3835, 1.2223, 0.9921, 0.6069]
    + [0.3652, 0.4766, 0.773, 0.9242, 0.9881, 1.012, 1.0134, 1.0023, 0.9842, 0.9621]
    + [0.9375, 0.9114, 0.8842, 0.8562, 0.8277, 0.7988, 0.7698, 0.7405, 0.7111, 0.6816]
)


def test_edge_level_keeps_the_lower_of_two_crossings():
    """The measured margin above (linear between the samples, continued linearly beyond
    them) fits from its lowest crossing, at 0.34 + 0.01 (0.9921 − 0.99) / (0.9921 − 0.6069)
    = 0.340055, to 0.40, and above 0.435, not between.  The edge must be the lowest
    crossing, the least force that fits (mass grows with the force): the level found
    within the 0.5 % band of the margin below the target (margin in [0.985, 0.99]), in
    the lower fitting range, and in no more runs than the scan in eighths plus secants
    it replaced (11-12; this steep crossing takes 11).  Secants straight from the
    halving bracket [0.25, 0.5] converge to the upper crossing near 0.435 instead (0.437
    measured with no bisections): the bisections are what this tests."""

    def margin(level):
        slope_lo = (_MARGINS[1] - _MARGINS[0]) / 0.01
        slope_hi = (_MARGINS[-1] - _MARGINS[-2]) / 0.01
        if level < _LEVELS[0]:
            return _MARGINS[0] + slope_lo * (level - _LEVELS[0])
        if level > _LEVELS[-1]:
            return _MARGINS[-1] + slope_hi * (level - _LEVELS[-1])
        return float(np.interp(level, _LEVELS, _MARGINS))

    fits, calls = _counted(margin)
    level = _edge_level(fits, target=0.99)
    assert 0.340055 <= level < 0.3402  # the lower crossing's 0.5 % band ends at 0.340184
    assert 0.985 <= margin(level) <= 0.99
    assert len(calls) <= 11


def test_edge_level_at_the_ends_of_the_range():
    """Level 1 overruns: no edge design (None), after at most two runs (0.5, then 1).
    Even level 0 fits: level 0 is the edge (the weakest seat of the box)."""
    fits, calls = _counted(lambda level: 1.2)
    assert _edge_level(fits, target=0.99) is None
    assert calls == [0.5, 1.0]
    fits, _ = _counted(lambda level: 0.5)
    assert _edge_level(fits, target=0.99) == 0.0
    # Only level 1 fits the stroke, with less room than the target: it is the edge.
    fits, _ = _counted(lambda level: 0.995 if level == 1.0 else 1.2)
    assert _edge_level(fits, target=0.99) == 1.0


def test_iteration_cap_stops_ipopt_at_the_armed_iteration():
    """The cap stops IPOPT at exactly the iteration it is armed with (a multiple of its
    STEP), and disarmed lets it run to convergence.  The problem: the n-dimensional
    Rosenbrock function from x = -1.2 (IPOPT's standard start), which IPOPT's default
    options take more than 20 iterations to solve (its minimum, all ones, has f = 0)."""
    x = ca.MX.sym("x", 10)
    f = ca.sum1(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)
    p = ca.MX.sym("p")
    cap = _IterationCap(10, 1, 1)
    opts = {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes"}
    opts |= {"iteration_callback": cap, "iteration_callback_step": _IterationCap.STEP}
    solver = ca.nlpsol("s", "ipopt", {"x": x, "f": f, "g": ca.sum1(x) + p, "p": p}, opts)
    cap.arm(None)
    sol = solver(x0=np.full(10, -1.2), lbg=-1e3, ubg=1e3, p=0.0)
    assert solver.stats()["return_status"] == "Solve_Succeeded"
    assert solver.stats()["iter_count"] > 20
    assert float(sol["f"]) < 1e-10
    cap.arm(20)
    solver(x0=np.full(10, -1.2), lbg=-1e3, ubg=1e3, p=0.0)
    assert solver.stats()["return_status"] == "User_Requested_Stop"
    assert solver.stats()["iter_count"] == 20


def _rows(objectives, s):
    """Edge-profile rows (violation, objective, s, exact) of feasible designs."""
    return [(0.0, o, np.array(x), None) for o, x in zip(objectives, s, strict=True)]


def test_first_edge_takes_a_far_better_edge_design():
    """The edge profiles measured on three shipped problems (exact objectives at the
    start sweep, s = [force, frequency]); the rule of :func:`_first_edge`: the top row
    unless an eligible row (feasible, force above 0, frequency above the softest level
    0.05) is more than 5 % better.

    - three-axis, second deceleration (kg): 3.874 is 7.6 % below 4.191, eligible: row 1;
    - cargo 130 ft/s (g): the best, 11.106, is 0.5 % below 11.166: the top, row 0;
    - duplex (g): 14.09 is 32 % below 20.65 but on the softest level (0.05), and the
      zero-preload rows are not on the edge: none is eligible, row 0.
    """
    freq = _Free("a", "natural_frequency", Var(1.0, 10.0))
    free = [_Free("a", "strength", Var(1.0, 2.0)), freq]
    three_axis = _rows(
        [4.19133, 3.87358, 3.98070, 4.20520],
        [[0.4065, 1.0], [0.3401, 0.75], [0.4115, 0.5], [0.5126, 0.25]],
    )
    assert _first_edge(free, three_axis) == 1
    cargo = _rows(
        [11.16610, 11.10611, 11.10793, 11.57073, 14.25573],
        [[0.2756, 1.0], [0.2733, 0.5], [0.2734, 0.75], [0.2912, 0.25], [0.3945, 0.05]],
    )
    assert _first_edge(free, cargo) == 0
    free = [_Free("a", "preload", Var(0.0, 1.0)), freq]
    duplex = _rows(
        [20.65378, 14.08956, 18.96024, 20.73112, 20.88258],
        [[0.0, 1.0], [0.0665, 0.05], [0.0, 0.25], [0.0, 0.5], [0.0, 0.75]],
    )
    assert _first_edge(free, duplex) == 0
    # An infeasible top design keeps its place: the rule ranks feasible designs only.
    assert _first_edge(free, [(1e-3, *three_axis[0][1:]), *three_axis[1:]]) == 0


def test_first_edge_softest_level_with_two_shape_parameters():
    """With two non-force parameters the profile's levels are (1.0, 0.5, 0.1): the
    softest is 0.1, not the single parameter's 0.05.  Synthetic rows, s = [force,
    frequency, plateau]: a design 20 % better with its frequency at 0.1 hugs that bound
    and is not eligible (row 0); one 10 % better at (0.5, 0.5) is (row 2)."""
    free = [
        _Free("a", "strength", Var(1.0, 2.0)),
        _Free("a", "natural_frequency", Var(1.0, 10.0)),
        _Free("a", "plateau", Var(1.0, 2.0)),
    ]
    rows = _rows([10.0, 8.0], [[0.3, 1.0, 1.0], [0.3, 0.1, 1.0]])
    assert _first_edge(free, rows) == 0
    rows += _rows([9.0], [[0.3, 0.5, 0.5]])
    assert _first_edge(free, rows) == 2


def test_edge_level_where_the_weaker_designs_cannot_be_simulated():
    """Below level 0.2 no design can be simulated (``fits`` gives None, as for a corner
    where the break lies inside the elastic range); above it the margin is 0.1/level,
    which would reach the target only at 0.101.  The edge is then the least level that
    can be simulated, to the bracket's resolution: the scan brackets [0.125, 0.25], the
    two bisections leave [0.1875, 0.21875], and the 8 bisections that follow (no margin
    at lo to draw a secant from) narrow it by 2^8, to 1.2e-4."""

    def margin(level):
        return None if level < 0.2 else 0.1 / level

    def fits(level):
        m = margin(level)
        return None if m is None else (m, level)

    level = _edge_level(fits, target=0.99)
    assert 0.2 <= level <= 0.2 + 0.03125 / 2**8


@pytest.mark.usefixtures("default_sigint")
def test_ctrl_c_during_ipopt_stops_the_solve(monkeypatch):
    """Ctrl-C while IPOPT iterates reaches the caller as KeyboardInterrupt.  CasADi stops
    IPOPT on the signal with ``NonIpopt_Exception_Thrown`` and consumes the interrupt;
    without :mod:`seatopt.interrupt` the driver took that for a failed solve and went on
    (the three-axis solve finished 15 s after Ctrl-C).  The signal is sent from inside
    IPOPT's own iteration callback, at its first call, so the test does not depend on
    timing."""

    def interrupt_now(self, arg):
        os.kill(os.getpid(), signal.SIGINT)
        return [0.0]

    monkeypatch.setattr(_IterationCap, "eval", interrupt_now)
    sizing = build_sizing(load_sizing(PROBLEMS / "min-peak-transport-80.toml"))
    with pytest.raises(KeyboardInterrupt):
        solve(sizing)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
