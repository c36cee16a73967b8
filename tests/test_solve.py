"""The sizing optimiser against known optima (closed forms, brute force)."""

import math
import os
import signal
from dataclasses import replace
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from bruteforce import brute_force

from seatopt import pulses
from seatopt.problem import build_sizing, load_sizing
from seatopt.sizing import Axis, LoadCase, Sizing, Var, solve
from seatopt.sizing.exact import exact_row, reference_run
from seatopt.sizing.ipopt import Ipopt, Work, _IterationCap
from seatopt.sizing.model import design_values, free_variables
from seatopt.sizing.nlp import NLP, scenarios
from seatopt.sizing.pipeline import _axis_problems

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
    result, best = _one_foot_seat_against_brute_force(pulses.table_i("transport", 80))
    assert result.status == "optimal"
    assert best.value * (1 - 1e-4) <= result.objective["value"] <= best.grid_value * 1.01


def _one_foot_seat_against_brute_force(pulse):
    """The solver's and the brute force's least peak of an elastic–plastic seat
    (plateau = strength, 8–40 g × 3–30 Hz) with 1 ft of stroke in ``pulse``."""
    axis = Axis(
        "longitudinal",
        "elastic-plastic",
        {"strength": Var(8 * G * M, 40 * G * M), "natural_frequency": Var(3.0, 30.0)},
        stroke_limit=0.3048,
    )
    problem = Sizing(axes=(axis,), load_cases=(LoadCase("c", "longitudinal", pulse),), mass=M)
    return solve(problem), brute_force(problem)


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
    verification's 1 mm with the wide smoothing band (measured 0.3 mm), and within 0.2 mm
    after the narrow stage a round runs when the wide band fails to verify (measured
    0.02 mm: the band's error shrinks with it).  The cut must sit where the exact run
    turns (its unloading event) within 0.1 ms, a thirtieth of the window's mean interval
    (measured: 13 µs; a cut left where the mesh was laid would miss by the design's move,
    ~10 ms per 0.1 of scaled strength).  The design lies next to the brute-force optimum
    (21.3 g, 25.1 Hz), a little stronger."""
    sizing = build_sizing(load_sizing(PROBLEMS / "min-mass-three-axis.toml"))
    sub = _axis_problems(sizing)[0]
    free = free_variables(sub)
    s = np.array([0.43, 0.82])
    exact = exact_row(sub, free, s, refine=False).exact
    nlp = NLP(sub, free, scenarios(sub, exact), {}, None, (s, s))
    w0 = nlp.guess(s)
    # The start settled onto the NLP's model, all three chained windows (one with a
    # moving cut): defects at Newton's tolerance, not the exact samples' misfit.
    assert max(nlp._defect(w0, 5e-3, k) for k in range(len(nlp.trajs))) < 1e-8
    w, stats = nlp.solve(w0)
    assert stats["return_status"] == "Solve_Succeeded"
    run = reference_run(sub, design_values(sub, free, s), sub.load_cases[0], None)
    turn = min((e.t for e in run.events if e.kind == "unloading"), key=lambda t: abs(t - 0.16))
    assert abs(nlp.starts(w)[1] - turn) < 1e-4
    assert abs(nlp.figures(w)[0][0] - run.max_stroke) < 1e-3
    w, _ = nlp.narrow(w)
    assert abs(nlp.starts(w)[1] - turn) < 1e-4
    assert abs(nlp.figures(w)[0][0] - run.max_stroke) < 2e-4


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
    opts |= {"iteration_callback": cap, "iteration_callback_step": _IterationCap.EVERY}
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


def _rosenbrock(n: int = 10) -> Ipopt:
    x = ca.MX.sym("x", n)
    f = ca.sum1(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)
    p = ca.MX.sym("p")
    return Ipopt({"x": x, "f": f, "g": ca.sum1(x) + p, "p": p}, 1, {"ipopt.tol": 1e-10})


def test_the_work_budget_stops_ipopt_by_iterations_not_by_the_clock(monkeypatch):
    """A work budget of W variable-iterations lets an n-variable NLP run W/n iterations
    (rounded down to the cap's STEP), charges what was used, and stops the next solve at
    once when it is spent.  The Rosenbrock function in 10 variables from -1.2 takes
    IPOPT more than 20 iterations, so a budget of 25 iterations' work stops it at 20;
    the 50 variable-iterations left do not pay for one STEP of 10 iterations of that
    NLP, so the budget counts as spent (no further solve is started for nothing), while
    a budget of 30 iterations' work is not spent after those 20.
    The stop must not depend on the machine's speed: with the process clock running
    three times as fast (a machine three times slower, or loaded), the solve is the
    same, iterate for iterate; a budget in CPU seconds would stop it sooner."""
    args = dict(x0=np.full(10, -1.2), lbg=-1e3, ubg=1e3, p=0.0)
    work = Work(25 * 10)
    sol, stats = _rosenbrock().run(None, work, **args)
    assert stats["return_status"] == "User_Requested_Stop"
    assert stats["iter_count"] == 20 and work.used == 200.0 and work.spent()
    roomy = Work(30 * 10)
    roomy.charge(20, 10)
    assert not roomy.spent()
    _, again = _rosenbrock().run(None, work, **args)
    assert again["iter_count"] == 0  # 50 variable-iterations left: not one STEP of 10
    import seatopt.sizing.ipopt as ipopt_module

    clock = ipopt_module.time.process_time
    monkeypatch.setattr(ipopt_module.time, "process_time", lambda: 3.0 * clock())
    slow, slow_stats = _rosenbrock().run(None, Work(25 * 10), **args)
    assert slow_stats["iter_count"] == 20
    assert np.array_equal(np.array(slow["x"]), np.array(sol["x"]))


def test_a_solve_that_leaves_the_feasible_set_it_reached_is_stopped():
    """The rule of :data:`seatopt.sizing.ipopt.LEFT`, check by check (every STEP
    iterations): a solve stops once its iterate, after meeting every constraint, lies
    more than 1e-3 outside one at two checks in a row; an iterate that never met them (a
    cold start working its way in) is never stopped, and one excursion that comes back is
    forgiven.  g ≤ 1 is the constraint."""
    from seatopt.sizing.ipopt import LEFT

    bounds = (np.array([-np.inf]), np.array([1.0]))
    inside, near, far = [1.0 - 1e-3], [1.0 + LEFT[0] / 2], [1.0 + 2 * LEFT[1]]

    def stops(checks: list) -> list[bool]:
        cap = _IterationCap(1, 1, 1)
        cap.arm(None, math.inf, bounds)
        return [cap._left(np.array(g)) for g in checks]

    assert stops([inside, far, far]) == [False, False, True]
    assert stops([near, far, inside, far, inside]) == [False] * 5
    assert stops([far, far, far, far]) == [False] * 4
    assert stops([far, inside, far, far]) == [False, False, False, True]


def test_a_solve_with_one_run_away_iteration_is_stopped_after_it(monkeypatch):
    """:data:`seatopt.sizing.ipopt.SLOW_ITERATION`: one iteration that costs more CPU per
    variable than that (MUMPS reallocating inside a restoration phase) stops the solve at
    the callback that follows it.  With the process clock jumping by 1 s during iteration
    5 (10 variables: 3 ms would be enough), the Rosenbrock solve (more than 20 iterations
    to converge) stops at iteration 5, not converged; on the true clock it converges."""
    import seatopt.sizing.ipopt as ipopt_module

    args = dict(x0=np.full(10, -1.2), lbg=-1e3, ubg=1e3, p=0.0)
    ipopt = _rosenbrock()
    real = ipopt_module.time.process_time
    monkeypatch.setattr(
        ipopt_module.time, "process_time", lambda: real() + (ipopt._cap.count >= 5)
    )
    _, stats = ipopt.run(None, Work(), **args)
    assert stats["return_status"] == "User_Requested_Stop" and stats["iter_count"] == 5
    monkeypatch.setattr(ipopt_module.time, "process_time", real)
    _, stats = _rosenbrock().run(None, Work(), **args)
    assert stats["return_status"] == "Solve_Succeeded" and stats["iter_count"] > 20


def test_a_healthy_solve_is_not_stopped_by_the_run_away_guard():
    """The guard against solves whose linear algebra runs away (:meth:`Work.seconds`)
    allows more CPU per variable-iteration than any converged solve of the randomized
    suite took: an unbudgeted Rosenbrock solve and one with twenty times the work it
    needs converge alike (f = 0 at all ones), in the same iterations."""
    args = dict(x0=np.full(10, -1.2), lbg=-1e3, ubg=1e3, p=0.0)
    free_sol, free_stats = _rosenbrock().run(None, Work(), **args)
    assert free_stats["return_status"] == "Solve_Succeeded"
    need = free_stats["iter_count"] * 10
    sol, stats = _rosenbrock().run(None, Work(20 * need), **args)
    assert stats["return_status"] == "Solve_Succeeded"
    assert stats["iter_count"] == free_stats["iter_count"] and float(sol["f"]) < 1e-12


def test_an_axis_below_the_peak_of_another_is_not_solved_and_does_not_demote_the_answer():
    """The least peak of a two-axis seat is the larger of the axes' least peaks.  The
    forward axis (the solve docstring's seat: 15 Hz, 20 g × 100 ms half-sine, 0.3 m)
    needs about 11.5 g; the vertical one, in a 6 g × 100 ms half-sine with the same
    stroke, far less.  Expected: the problem's optimum is the forward axis's own optimum
    (solved alone, an independent solve), status ``optimal``; the vertical design is
    taken from the descent without a local solve, holds at its limits, and its peak
    lies below the answer; the wrong answers caught are a vertical axis that demotes
    the status to ``local`` for not being minimal itself, and a combined peak that is
    not the forward axis's optimum."""
    forward = Axis(
        "forward",
        "elastic-plastic",
        {"strength": Var(2000.0, 40000.0), "natural_frequency": 15.0},
        stroke_limit=0.3,
    )
    vertical = replace(forward, name="vertical")
    cases = (
        LoadCase("crash", "forward", pulses.half_sine("20 g", "100 ms")),
        LoadCase("drop", "vertical", pulses.half_sine("6 g", "100 ms")),
    )
    lines: list[str] = []
    both = solve(Sizing(axes=(forward, vertical), load_cases=cases), progress=lines.append)
    alone = solve(Sizing(axes=(forward,), load_cases=cases[:1]))
    assert alone.status == "optimal"
    assert both.status == "optimal" and both.verified
    assert both.objective["value"] == pytest.approx(alone.objective["value"], rel=1e-6)
    assert any(line.startswith("below the") for line in lines)
    drop = next(c for c in both.load_cases if c["axis"] == "vertical")
    assert drop["peak_g"] < both.objective["value"] * (1 - 1e-3)
    assert drop["max_stroke_m"] <= 0.3 and not drop["broke"]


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


@pytest.mark.parametrize("samples", [41, pytest.param(256, marks=pytest.mark.slow)])
def test_sampled_record_of_any_length_against_brute_force(samples: int):
    """A measured pulse in a sizing problem: Table I's transport 80 ft/s pulse sampled at
    ``samples`` points (every sample is a corner of the piecewise-linear record, so the
    transcription must give each one a node however many there are).  The least peak of
    an elastic–plastic seat with 1 ft of stroke over strength 8–40 g and f_n 3–30 Hz must
    verify and lie within 1 % above the brute force of the exact simulator on the same
    record (tests/bruteforce.py) and not below its refined optimum by more than its
    resolution (1e-4)."""
    base = pulses.table_i("transport", 80)
    t = np.linspace(0.0, base.duration, samples)
    record = pulses.Record(t, np.asarray(base(t)), name=f"{samples}-sample record")
    result, best = _one_foot_seat_against_brute_force(record)
    assert result.verified
    assert best.value * (1 - 1e-4) <= result.objective["value"] <= best.grid_value * 1.01


def test_a_later_basin_close_to_the_answer_is_still_solved():
    """Table I cargo 130 ft/s with a linear rise (the shipped problem's box otherwise): the
    best basin's local optimum (11.0526 g) lies 0.19 % above the brute-force optimum,
    11.031815 g (tests/bruteforce.py on this pulse, exact simulator only), which a second
    basin, starting 0.55 % above the first answer, reaches.  The answer must be optimal
    within 0.1 % of it: a driver that skips the second basin misses it (see
    seatopt.sizing.pipeline.BASIN_GAP)."""
    sizing = build_sizing(load_sizing(PROBLEMS / "min-peak-cargo-130.toml"))
    case = sizing.load_cases[0]
    linear = replace(case, pulse=pulses.table_i("cargo", 130, shape="linear"))
    result = solve(replace(sizing, load_cases=(linear,)))
    assert result.status == "optimal" and result.verified
    assert 11.031815 * (1 - 1e-4) <= result.objective["value"] <= 11.031815 * 1.001


def test_a_box_whose_every_design_the_force_law_refuses_says_why():
    """A hardening above every stiffness of the box (1e12 N/m against a 15 Hz seat's
    stiffness of about 8e5 N/m) makes every design one the elastic–plastic law refuses:
    the result is ``failed`` and its message gives the law's own rule (hardening must be
    below the stiffness), the key a user must change, not only that nothing could be
    simulated."""
    seat = Axis(
        "forward",
        "elastic-plastic",
        {"strength": Var(2000.0, 40000.0), "natural_frequency": 15.0},
        stroke_limit=0.3,
        hardening=1e12,
    )
    crash = LoadCase("crash", "forward", pulses.half_sine("20 g", "100 ms"))
    result = solve(Sizing(axes=(seat,), load_cases=(crash,)))
    assert result.status == "failed"
    assert "no design in the box could be simulated" in result.message
    assert "hardening" in result.message and "must be below k" in result.message


def test_a_round_that_holds_beats_the_descended_design_when_no_round_verifies():
    """A vertical troop seat in Table I cargo 130 ft/s, weight on, secondary at its worst
    start; elastic–plastic with strength, plateau and natural frequency free, 8 in of
    stroke, 20 g (a new user's problem).  IPOPT's budget runs out in the round that holds,
    so nothing verifies; the descended design alone gives 13.30 g.  Independent
    reference: at 25 Hz with the plateau at the strength, the least strength whose worst
    stroke (batch simulator, worst start to 1e-6 s) fits 8 in, by bisection: about
    12.90 g, a feasible seat.  Expected: ``local`` (no optimum proved), verified, within
    0.5 % of that seat, holding at its worst start; the wrong answer caught is the
    descended design, 3 % above."""
    from seatopt import batch, seats
    from seatopt.physics.units import G0

    mass, limit = 200 * 0.45359237, 8 * 0.0254
    pulse = pulses.table_i(category="cargo", delta_v=130, direction="vertical")
    g = lambda v: v * mass * G0  # noqa: E731 - a force of v g of the occupant
    seat_axis = Axis(
        "vertical",
        "elastic-plastic",
        {  # in the order of the user's file: the screen's sample follows it
            "strength": Var(g(6), g(30)),
            "natural_frequency": Var(4.0, 25.0),
            "plateau": Var(g(4), g(30)),
        },
        stroke_limit=limit,
        peak_limit=20 * G0,
    )
    case = LoadCase("cargo 130 vertical", "vertical", pulse, worst=True, weight=True)
    result = solve(Sizing(axes=(seat_axis,), load_cases=(case,), mass=mass))

    def stroke(strength_g: float) -> float:
        k = (2 * math.pi * 25.0) ** 2 * mass
        seat = seats.ElasticPlastic(stiffness=k, strength=g(strength_g))
        wc = batch.worst_case(seat, pulse, mass=mass, of=("stroke",), weight=True)
        return wc["stroke"].value

    lo, hi = 10.0, 16.0  # 10 g overruns the stroke, 16 g holds
    assert stroke(lo) > limit > stroke(hi)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stroke(mid) > limit else (lo, mid)
    assert result.status == "local" and result.verified
    assert result.objective["value"] <= hi * 1.005, (result.objective, hi)
    held = result.load_cases[0]
    assert held["max_stroke_m"] <= limit and not held["broke"] and held["peak_g"] <= 20.0
