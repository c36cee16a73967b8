"""The sizing optimiser against optima known in closed form, and the transcription's grid
convergence toward the exact-simulation optimum.

Each expected value is derived in the test's docstring and, where it rests on a derivation
of the dynamics, first checked against the exact simulator (an independent method), so that
a wrong derivation fails here rather than passing for the optimiser's error.

The velocity step into a crushable absorber (least peak, root of F²/k − 2SF + mΔV² = 0) is
in ``tests/test_solve.py``; here the same energy balance is used for an elastic–plastic
seat and extended to what relaxing the stroke is worth (the multiplier the solver reports)
and to a least-mass problem solved by its KKT conditions.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

from seatopt import pulses, seats
from seatopt.physics.simulate import simulate
from seatopt.sizing import Axis, LoadCase, MassModel, Sizing, Var, solve
from seatopt.sizing.transcribe import Collocation

M = 90.718474  # kg, the report's 200 lb passenger
G = 9.80665
QUIET = pulses.Record(np.array([0.0, 0.05]), np.array([0.0, 0.0]))  # a floor at rest


def _plateau_seat_problem(pulse, stroke, f_n, v0=0.0, method=None) -> Sizing:
    """Least peak of an elastic–plastic seat (plateau = strength) at a fixed natural
    frequency: the strength is the only design variable."""
    axis = Axis(
        "longitudinal",
        "elastic-plastic",
        {"strength": Var(2 * G * M, 40 * G * M), "natural_frequency": f_n},
        stroke_limit=stroke,
    )
    return Sizing(
        axes=(axis,),
        load_cases=(LoadCase("case", "longitudinal", pulse, v0=v0),),
        mass=M,
        objective="peak_g",
        **({} if method is None else {"method": method}),
    )


def _stroke_worth(result) -> float:
    """d(objective)/d(stroke limit) the solver reports (objective unit per m)."""
    (row,) = [a for a in result.active if a["constraint"] == "stroke"]
    return row["d_objective_d_limit"]


# --------------------------------------------------------------------- rectangular pulse

A_RECT, T_RECT, S_RECT, FN_RECT = 15 * G, 0.1, 0.3048, 20.0


def _rect_stroke(p: float, a: float, t_p: float, omega: float) -> float:
    """Largest distortion of a plateau seat (force P·m, elastic onset ω² = k/m) under a
    rectangular floor pulse a for t_p, for P < a (derivation in the test below)."""
    x_c = p / omega**2
    t_1 = math.acos(1.0 - p / a) / omega
    v_1 = math.sqrt(p * (2.0 * a - p)) / omega
    tau = t_p - t_1
    v_t = v_1 + (a - p) * tau
    return x_c + v_1 * tau + 0.5 * (a - p) * tau**2 + v_t**2 / (2.0 * p)


def test_rectangular_pulse_constant_force_seat_with_elastic_onset():
    """Least peak for stroke S under a rectangular pulse A for T, elastic onset included.

    Seat: elastic–plastic with plateau = strength, F = k·x up to x_c = F/k, then F; write
    P = F/m and ω² = k/m.  Relative motion ẍ = a(t) − F/m from rest.

    1. Onset, 0 ≤ t ≤ t₁: ẍ = A − ω²x, so x = (A/ω²)(1 − cos ωt), reaching x_c = P/ω² at
       cos ωt₁ = 1 − P/A with v₁ = (A/ω) sin ωt₁ = √(P(2A − P))/ω.
    2. Crushing to the end of the pulse (τ = T − t₁ > 0): ẍ = A − P > 0, so
       x(T) = x_c + v₁τ + ½(A − P)τ², v(T) = v₁ + (A − P)τ.
    3. After the pulse the seat keeps holding P while ẋ > 0: a further v(T)²/(2P).

    S(P) = x_c + v₁τ + ½(A − P)τ² + v(T)²/(2P) falls as P rises, and the peak is P (the
    force never exceeds the plateau), so the least peak is the root of S(P) = S.  For
    ω → ∞ it tends to standard.md's limiting performance A²T²/(2S + AT²).

    Checks: the root against the exact simulator (stroke S to 1e-6 relative: the
    derivation), the onset effect large enough to matter (the test must tell the two forms
    apart: > 5 %), the solver's verified optimum within 0.05 % above the root (it may not be
    below: its exact stroke may not exceed S), and the stroke's worth dP*/dS = 1/S'(P*)
    against the multiplier the solver reports, within 3 % (an NLP multiplier of a smoothed,
    discretised model; the two agree to about 1 % in the runs seen).
    """
    omega = 2 * math.pi * FN_RECT
    p_star = brentq(lambda p: _rect_stroke(p, A_RECT, T_RECT, omega) - S_RECT, 1e-3, A_RECT)
    pulse = pulses.Record(np.array([0.0, T_RECT]), np.array([A_RECT, A_RECT]))
    k = seats.stiffness_from_frequency(FN_RECT, M)
    tr = simulate(seats.ElasticPlastic(stiffness=k, strength=p_star * M), pulse, mass=M)
    assert tr.max_stroke == pytest.approx(S_RECT, rel=1e-6)
    assert tr.peak == pytest.approx(p_star, rel=1e-9)
    ideal = A_RECT**2 * T_RECT**2 / (2 * S_RECT + A_RECT * T_RECT**2)
    assert p_star / ideal - 1 > 0.05

    result = solve(_plateau_seat_problem(pulse, S_RECT, FN_RECT))
    assert result.status == "optimal" and result.verified
    value = result.objective["value"]
    assert p_star / G * (1 - 1e-6) <= value <= p_star / G * (1 + 5e-4)
    h = 1e-6 * p_star
    slope = (
        _rect_stroke(p_star + h, A_RECT, T_RECT, omega)
        - _rect_stroke(p_star - h, A_RECT, T_RECT, omega)
    ) / (2 * h)
    assert _stroke_worth(result) == pytest.approx(1 / slope / G, rel=0.03)


# --------------------------------------------------------------------- velocity step

DV, S_STEP, FN_STEP = 8.0, 0.2, 20.0


def test_velocity_step_plateau_seat_peak_and_worth_of_stroke():
    """Least peak for a velocity step ΔV into a plateau seat, and what a longer stroke is
    worth.

    The energy balance of ``test_solve.py``'s crushable absorber holds for an elastic–plastic
    seat with plateau = strength (the same force law without bottoming): ½mΔV² = F²/(2k) +
    F(S − F/k), i.e. g(F, S) = F²/k − 2SF + mΔV² = 0, the least force being the smaller root.
    Implicit differentiation gives dF/dS = −g_S/g_F = 2F/(2F/k − 2S) = −F/(S − F/k), so
    d(peak in g)/dS = −F/(S − F/k)/(m·g) (negative: more stroke, less peak).

    Checks: the optimum within 0.05 % above the root (the verified optimum may not be below
    it), and the reported worth of the stroke within 3 % of the derivative.
    """
    k = seats.stiffness_from_frequency(FN_STEP, M)
    f_star = (2 * S_STEP - math.sqrt(4 * S_STEP**2 - 4 * M * DV**2 / k)) * k / 2
    result = solve(_plateau_seat_problem(QUIET, S_STEP, FN_STEP, v0=DV))
    assert result.status == "optimal" and result.verified
    value = result.objective["value"]
    assert f_star / (M * G) * (1 - 1e-6) <= value <= f_star / (M * G) * (1 + 5e-4)
    worth = -f_star / (S_STEP - f_star / k) / (M * G)
    assert _stroke_worth(result) == pytest.approx(worth, rel=0.03)


# --------------------------------------------------------------------- least mass, KKT

PER_STRENGTH = 1e-4  # kg/N (0.1 kg/kN)
PER_STIFFNESS = 1e-7  # kg/(N/m) (0.1 kg per kN/mm)
BASE = 0.0  # kg: a constant would only dilute the relative tolerance on the mass


def test_least_mass_linear_model_one_active_constraint_kkt():
    """Least mass a·F + b·k (+ base) of a plateau seat stopping a velocity step ΔV in S.

    Stroke of a plateau seat (strength F, stiffness k) from the energy balance above:
    x(F, k) = E/F + F/(2k), E = ½mΔV², valid once it yields (x ≥ F/k).  Problem:

        minimise  a·F + b·k   subject to  c(F, k) = E/F + F/(2k) − S ≤ 0.

    Mass falls as F or k falls and the stroke then grows, so the constraint is active.
    KKT, with multiplier λ ≥ 0 of c:

        ∂/∂F:  a + λ(−E/F² + 1/(2k)) = 0
        ∂/∂k:  b − λF/(2k²) = 0            ⇒  λ = 2bk²/F
        c = 0: E/F + F/(2k) = S.

    With r = k/F (1/x_d): c = 0 gives F = E/(S − 1/(2r)); the ∂/∂F condition becomes
    a + b·r − 2b·r²·E/F = 0, i.e. a + 2b·r − 2bS·r² = 0, whose positive root is

        r* = (b + √(b² + 2abS)) / (2bS),   F* = E/(S − 1/(2r*)),   k* = r*·F*.

    It is the global minimum: along c = 0 the mass E(a + br)/(S − 1/(2r)) tends to +∞ at
    r → 1/(2S) and at r → ∞, and r* is its only stationary point.  The seat yields there
    (1/r* < S, since b < √(b² + 2abS)).  The multiplier is what a longer stroke is worth:
    d(mass*)/dS = −λ = −2b·k*²/F* (kg/m).

    The solver designs strength and natural frequency (k = (2πf_n)²m, a bijection on the
    box, so the KKT point is the same).  Checks: mass within 0.05 % above the closed form
    (the exact stroke may not exceed S, so never meaningfully below; the solver's back-off
    margin costs about 0.02 % here); F* within 1 %; k* within 10 %, which is all the mass
    tolerance implies: along c = 0 the mass is flat at r* (a 10 % change of r costs 0.05 %
    of the mass, 3 % costs 0.005 %); and the worth of the stroke within 3 %.
    """
    a, b, s = PER_STRENGTH, PER_STIFFNESS, S_STEP
    energy = 0.5 * M * DV**2
    r = (b + math.sqrt(b * b + 2 * a * b * s)) / (2 * b * s)
    f_star = energy / (s - 1 / (2 * r))
    k_star = r * f_star
    mass_star = BASE + a * f_star + b * k_star
    lam = 2 * b * k_star**2 / f_star
    axis = Axis(
        "longitudinal",
        "elastic-plastic",
        {"strength": Var(5 * G * M, 40 * G * M), "natural_frequency": Var(3.0, 30.0)},
        stroke_limit=s,
    )
    problem = Sizing(
        axes=(axis,),
        load_cases=(LoadCase("step", "longitudinal", QUIET, v0=DV),),
        mass=M,
        objective="mass",
        mass_model=MassModel(base=BASE, per_strength=a, per_stiffness=b),
    )
    # One start: the KKT point is the only stationary point (above), so further starts
    # would only find it again.
    result = solve(problem, starts=1)
    assert result.status == "optimal" and result.verified
    value = result.objective["value"]
    assert mass_star * (1 - 1e-6) <= value <= mass_star * (1 + 5e-4)
    design = result.design["longitudinal"]
    assert design["strength"] == pytest.approx(f_star, rel=0.01)
    assert design["stiffness"] == pytest.approx(k_star, rel=0.10)
    assert _stroke_worth(result) == pytest.approx(-lam, rel=0.03)


# --------------------------------------------------------------------- grid convergence

HS = pulses.HalfSine(15 * G, 0.1)
S_HS, FN_HS = 0.3048, 20.0


def _exact_least_strength(stroke: float) -> float:
    """Least strength (in g) whose exact stroke under HS is at most ``stroke``: bisection
    of exact simulations to 1e-11 g (the stroke falls as the strength rises)."""
    k = seats.stiffness_from_frequency(FN_HS, M)
    lo, hi = 2.0, 15.0
    while hi - lo > 1e-11:
        mid = 0.5 * (lo + hi)
        tr = simulate(seats.ElasticPlastic(stiffness=k, strength=mid * G * M), HS, mass=M)
        lo, hi = (lo, mid) if tr.max_stroke <= stroke else (mid, hi)
    return hi


@pytest.mark.slow
def test_transcription_optimum_converges_to_exact_optimum():
    """The NLP's own optimum converges to the exact-simulation optimum as the mesh refines.

    Problem: least peak of a plateau seat (20 cps, strength free) with 1 ft of stroke under a
    15 g, 0.1 s half-sine (smooth: no piece of the motion is polynomial, so every interval
    has a discretisation error).  For each ``Collocation(intervals=N)`` the NLP's optimum
    P_N (result.nlp) is compared with the exact optimum *at the stroke the NLP itself
    reached* (result.nlp's max stroke x_N; this removes any back-off the solver applied):
    P*(x_N), the least strength whose exact stroke is x_N, by bisection of exact runs.

    Expected order.  With ``Sizing.polish`` the solver puts a mesh node at every kink of
    the exact run of its answer (yield; the largest distortion, where the seat starts
    unloading), so every interval holds a smooth piece of the motion and the largest
    distortion is read at a node.  (Without it the knots are the kinks of the round's
    start design, and the error stalls near 2e-5: 4.6e-5, 4.3e-5, 2.2e-5 at N = 16, 32,
    64, measured.)  Radau IIA with 3 points converges at order 2s − 1 = 5 at the nodes
    (measured for a fixed design in test_transcribe.py); the optimum inherits the nodal
    order, down to the floor that the NLP's final kink smoothing sets.  Measured for this
    problem's optimal design (Newton on the defects, knots at its exact kinks): the
    stroke's relative error is 8.0e-5, 1.1e-5, 1.9e-6 at N = 16, 32, 64 with the solver's
    final smoothing ε = 1e-4 of x_d (mean order 2.7, the last step near a 1.5e-6 floor),
    and 8.2e-5, 1.5e-5, 1e-7 with ε = 1e-5 (order 4.9).  Measured through the solver with
    ``polish``: 4.2e-5, 5.5e-6, 1.2e-6 (mean order 2.56).  Demanded: a mean observed order
    of at least 2.5 from N = 16 to 64 and a relative error below 1e-5 at N = 64.  A floor
    from a wider smoothing, or knots away from the final design's kinks, shows as an order
    near 0.
    """
    errors = []
    for n in (16, 32, 64):
        problem = _plateau_seat_problem(HS, S_HS, FN_HS, method=Collocation(intervals=n))
        result = solve(replace(problem, polish=True))
        assert result.status == "optimal"
        exact = _exact_least_strength(result.nlp["max_stroke_m"])
        errors.append(abs(result.nlp["objective"] - exact) / exact)
    order = math.log2(errors[0] / errors[-1]) / 2
    assert order >= 2.5 and errors[-1] < 1e-5, (errors, order)
