"""The CasADi transcription converges to the exact solution at its expected order."""

import math
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from seatopt import pulses, seats
from seatopt.physics.simulate import simulate
from seatopt.sizing.transcribe import Collocation, MultipleShooting, Scenario, mesh, transcribe

M = 90.718474
G = 9.80665
A0, WIDTH, F_N = 15 * G, 0.05, 9.0


def _duhamel(t):
    """Undamped linear seat under A·sin(Ωt) on [0, T] (see test_simulate): x(t)."""
    w, big = 2 * math.pi * F_N, math.pi / WIDTH
    c = A0 / (w**2 - big**2)
    forced = c * (np.sin(big * t) - big / w * np.sin(w * t))
    x_t = c * (math.sin(big * WIDTH) - big / w * math.sin(w * WIDTH))
    v_t = c * (big * math.cos(big * WIDTH) - big * math.cos(w * WIDTH))
    s = t - WIDTH
    return np.where(t <= WIDTH, forced, x_t * np.cos(w * s) + v_t / w * np.sin(w * s))


def _node_error(method) -> float:
    """Solve the defects of a fixed design by Newton; max node error against Duhamel.

    The smoothing width is 1e-10 m, so the softplus contact differs from the exact one by
    k·δ·ln 2 ≈ 2e-5 N: far below the discretisation errors measured here.  The horizon
    (0.07 s) ends before the first separation, where a one-sided seat stops being linear.
    """
    seat = seats.Elastic(stiffness=(2 * math.pi * F_N) ** 2 * M, smoothing=1e-10)
    sc = Scenario(pulses.HalfSine(A0, WIDTH), M, False, 0.07, 0.05, 1.0)
    tr = transcribe(seat, sc, method)
    t_fine = np.linspace(0, 0.07, 7001)
    w0 = tr.guess(t_fine, _duhamel(t_fine))
    solve = ca.rootfinder(
        "defects", "newton", ca.Function("d", [tr.w], [tr.defects]), {"abstol": 1e-13}
    )
    w = solve(w0)
    x_nodes = np.array(ca.Function("x", [tr.w], [tr.node_x])(w)).ravel()
    return float(np.max(np.abs(x_nodes - _duhamel(tr.nodes))))


@pytest.mark.parametrize(
    "make, order",
    [
        # Radau IIA with 3 points is of order 2s − 1 = 5 at the mesh nodes; RK4 of order 4.
        # Demand a little less than the theory (4.5 and 3.7) to leave room for the
        # pre-asymptotic range.
        (lambda n: Collocation(intervals=n, degree=3), 4.5),
        (lambda n: MultipleShooting(intervals=n, substeps=1), 3.7),
    ],
)
def test_grid_convergence_order(make, order):
    errors = [_node_error(make(n)) for n in (14, 28, 56)]
    observed = [math.log2(a / b) for a, b in zip(errors[:-1], errors[1:], strict=True)]
    assert min(observed) > order, (errors, observed)
    assert errors[-1] < 1e-6 * 0.05  # and accurate in absolute terms at the finest grid


def test_mesh_has_every_pulse_corner_and_a_fixed_count():
    """Exactly N intervals (the NLP's structure must not depend on the design), every pulse
    corner and every extra knot a node, and K segments between knots sharing N intervals
    by length: each interval shorter than t_end/(N − K) (see :func:`mesh`)."""
    pulse = pulses.table_i("transport", 80)
    knots = (0.0123, 0.2011)
    nodes = mesh(pulse, 0.4, 50, knots)
    assert nodes.size == 51
    for c in (*pulse.corners(), *knots):
        assert np.min(np.abs(nodes - c)) < 1e-15
    segments = len({0.0, 0.4, *pulse.corners(), *knots}) - 1
    assert np.max(np.diff(nodes)) < 0.4 / (50 - segments)
    assert nodes[0] == 0.0 and nodes[-1] == pytest.approx(0.4)


def test_chained_windows_with_a_moving_cut_follow_one_trajectory():
    """Three windows, each starting from the previous one's end state (``z0`` chained to
    ``z_end``), the first two meeting at a cut that the NLP moves (``span``): the mesh is
    laid with the cut at 30 ms and stretched to put it at 31 ms.  Newton on the joint
    defects must give the one Duhamel trajectory, at the stretched nodes, as accurately as
    one window does (the half-sine is smooth on both sides of the moving cut and its end,
    at 50 ms, is a fixed window boundary).  Tolerance: the single window's own bound at a
    comparable mesh (test_grid_convergence_order: 5e-8 m at 56 intervals; here 3 × 28).
    """
    seat = seats.Elastic(stiffness=(2 * math.pi * F_N) ** 2 * M, smoothing=1e-10)
    pulse = pulses.HalfSine(A0, WIDTH)
    t_ref, t_cut = 0.03, 0.031
    cut = ca.MX.sym("t_cut")
    windows = [(0.0, t_ref, (0.0, cut)), (t_ref, WIDTH, (cut, WIDTH)), (WIDTH, 0.07, None)]
    trajs = []
    for t0, t1, span in windows:
        sc = Scenario(pulse, M, False, t1, 0.05, 1.0, t0=t0)
        theta = None
        if trajs:
            z0 = ca.SX.sym("z0", 2)
            sc, theta = replace(sc, z0=z0), (z0, trajs[-1].z_end)
        trajs.append(transcribe(seat, sc, Collocation(intervals=28), theta, span))
    w = ca.vertcat(*(tr.w for tr in trajs))
    defects = ca.Function("d", [w, cut], [ca.vertcat(*(tr.defects for tr in trajs))])
    t_fine = np.linspace(0, 0.07, 7001)
    w0 = np.concatenate([tr.guess(t_fine, _duhamel(t_fine)) for tr in trajs])
    sol = ca.rootfinder("defects", "newton", defects, {"abstol": 1e-13})(w0, t_cut)
    x_nodes = ca.Function("x", [w], [ca.vertcat(*(tr.node_x for tr in trajs))])(sol)
    stretched = [
        trajs[0].nodes * t_cut / t_ref,
        t_cut + (trajs[1].nodes - t_ref) * (WIDTH - t_cut) / (WIDTH - t_ref),
        trajs[2].nodes,
    ]
    error = np.abs(np.array(x_nodes).ravel() - _duhamel(np.concatenate(stretched)))
    assert np.max(error) < 5e-8


@pytest.mark.parametrize(
    "method", [Collocation(intervals=40), MultipleShooting(intervals=40, substeps=2)]
)
def test_settled_trajectory_is_the_joint_newton_solution(method):
    """``settle`` solves the defects interval after interval; Newton on all the defects
    at once, from the same guess, is an independent solve of the same equations, so the
    two must agree to the solvers' tolerance (1e-12 on scaled defects; agreement demanded
    to 1e-9, the accumulation over 40 intervals of a contraction near 1 leaving room).
    The seat is an elastic-plastic one that yields inside the window (a kink smoothed
    over 1e-4 of its elastic distortion) with its strength a symbol θ, under the Table I
    transport 80 ft/s pulse: the nonlinear case the solver settles its starts on."""
    theta = ca.SX.sym("theta")
    k = (2 * math.pi * 12.0) ** 2 * M
    seat = seats.ElasticPlastic(stiffness=k, strength=theta, smoothing=1e-4)
    pulse = pulses.table_i("transport", 80)
    sc = Scenario(pulse, M, False, 0.12, 0.3048, pulse.delta_v)
    strength = 14.0 * G * M
    tr = transcribe(seat, sc, method, (theta, ca.MX(strength)))
    exact = simulate(
        seats.ElasticPlastic(stiffness=k, strength=strength),
        pulse,
        mass=M,
        t_end=0.12,
        dt_out=1e-4,
    )
    w0 = tr.guess(exact.t, exact.x, exact.v)
    inputs = ca.Function("inputs", [tr.w], [ca.MX(x) for x in tr.inputs])(w0)
    settled = tr.settle(*inputs, w0)
    defects = ca.Function("d", [tr.w], [tr.defects])
    joint = ca.rootfinder("defects", "newton", defects, {"abstol": 1e-12})(w0)
    assert np.max(np.abs(np.array(defects(settled)))) < 1e-10
    assert np.max(np.abs(settled - np.array(joint).ravel())) < 1e-9
    # Not a trivial fixed point: the exact run's samples are off the model by its
    # discretisation and smoothing (measured 5e-5 and more).
    assert np.max(np.abs(np.array(defects(w0)))) > 1e-5
