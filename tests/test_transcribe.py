"""The CasADi transcription converges to the exact solution at its expected order."""

import math

import casadi as ca
import numpy as np
import pytest

from seatopt import pulses, seats
from seatopt.transcribe import Collocation, MultipleShooting, Scenario, mesh, transcribe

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
    seat = seats.Elastic(k=(2 * math.pi * F_N) ** 2 * M, smoothing=1e-10)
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
