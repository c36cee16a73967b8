"""Tests of seatopt.seats: force laws against hand-computed values and independent methods.

Expected values are computed by hand in comments or by scipy quadrature, never read back
from the module.  Tolerances: REL = 1e-12 relative for piecewise-linear arithmetic (only
rounding differs); QUAD = 1e-9 relative for quad over the linear pieces between kinks
(exact up to ~1e-15; the margin hides nothing, a wrong formula errs by O(1)).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from conftest import INCH, LB, LBF
from scipy.integrate import quad

from seatopt import seats, units
from seatopt.physics.backend import EXACT, Smooth

REL = 1e-12
QUAD = 1e-9
LN2 = math.log(2.0)

K = 2.0e5  # N/m
FD = 1.0e4  # N, so x_d = 0.05 m
FP = 8.0e3  # N
H = 2.0e4  # N/m
XB = 0.2  # m


def _laws():
    """Each law with a hand-computed table of backbone values (u, F) and its kinks (u)."""
    return {
        "elastic": (seats.Elastic(stiffness=K), [(0.0, 0.0), (0.01, 2000.0), (0.3, 6.0e4)], [0.0]),
        "ep-flat": (
            seats.ElasticPlastic(stiffness=K, strength=FD),
            # F = k u to x_d = 0.05, then F_d
            [(0.02, 4000.0), (0.05, FD), (0.07, FD), (0.4, FD)],
            [0.0, 0.05],
        ),
        "ep-drop-hard-break": (
            seats.ElasticPlastic(
                stiffness=K, strength=FD, plateau=FP, hardening=H, break_stroke=XB
            ),
            # beyond x_d: F_p + h (u − x_d): 0.1 -> 8000 + 1000; 0.2 -> 8000 + 3000
            [(0.03, 6000.0), (0.05, FD), (0.1, 9000.0), (0.2, 11000.0)],
            [0.0, 0.05],
        ),
        "ep-hard": (
            seats.ElasticPlastic(stiffness=K, strength=FD, hardening=H, break_stroke=XB),
            [(0.05, FD), (0.15, FD + H * 0.1)],
            [0.0, 0.05],
        ),
        "duplex": (
            seats.Duplex(stiffness=K, preload=4000.0, soft_stiffness=5.0e4),
            # knee at P/k1 = 0.02; beyond, P + k2 (u − 0.02)
            [(0.01, 2000.0), (0.02, 4000.0), (0.04, 5000.0)],
            [0.0, 0.02],
        ),
        "crushable": (
            seats.Crushable(crush_force=1.2e4, stroke=0.2, stiffness=1.0e7),
            # onset to F_c/k = 1.2 mm, F_c to the stroke, then bottoming with k
            [(6e-4, 6000.0), (0.1, 1.2e4), (0.2, 1.2e4), (0.201, 1.2e4 + 1e4)],
            [0.0, 1.2e-3, 0.2],
        ),
    }


LAWS = list(_laws())


@pytest.mark.parametrize("name", LAWS)
def test_backbone_values(name):
    law, table, _ = _laws()[name]
    for u, f in table:
        assert law.backbone(u) == pytest.approx(f, rel=REL, abs=1e-9)
        assert law.force(u) == pytest.approx(f, rel=REL, abs=1e-9)  # virgin loading


@pytest.mark.parametrize("name", LAWS)
def test_work_is_integral_of_backbone(name):
    law, _, kinks = _laws()[name]
    for u in (0.004, 0.03, 0.08, 0.25):
        pts = [c for c in kinks if 0 < c < u]
        expected = quad(lambda s: float(law.backbone(s)), 0.0, u, points=pts or None)[0]
        assert float(law.work(u)) == pytest.approx(expected, rel=QUAD)
    assert float(law.work(-0.1)) == 0.0  # clipped at u = 0


def test_work_by_hand():
    law = seats.ElasticPlastic(stiffness=K, strength=FD, plateau=FP, hardening=H, break_stroke=XB)
    # ½ k x_d² + F_p (u − x_d) + ½ h (u − x_d)² at u = 0.1: 250 + 400 + 25
    assert float(law.work(0.1)) == pytest.approx(675.0, rel=REL)


@pytest.mark.parametrize("name", LAWS)
def test_one_sided_with_slack(name):
    law, table, _ = _laws()[name]
    slack = 0.01
    from dataclasses import replace

    loose = replace(law, slack=slack)
    x = np.linspace(-0.1, 0.5, 6001)
    f = loose.force(x)
    assert np.all(f >= 0.0)
    assert np.all(f[x <= slack] == 0.0)  # zero before the slack is taken up
    for u, expected in table:
        assert loose.force(u + slack) == pytest.approx(expected, rel=1e-9, abs=1e-6)


@pytest.mark.parametrize("name", ["ep-flat", "ep-drop-hard-break", "crushable"])
def test_hysteretic_unloading(name):
    law, _, _ = _laws()[name]
    u_m = 0.15 if name != "crushable" else 0.1
    f_m = float(law.backbone(u_m))
    k = law.stiffness
    perm = u_m - f_m / k  # permanent set
    assert perm > 0
    u = np.linspace(0.0, u_m, 1501)
    f = law.force(u, x_max=u_m)
    line = np.maximum(0.0, f_m + k * (u - u_m))
    np.testing.assert_allclose(f, line, rtol=1e-12, atol=1e-9 * f_m)
    assert law.force(perm - 1e-9, x_max=u_m) == 0.0
    assert law.force(perm + 1e-6, x_max=u_m) == pytest.approx(k * 1e-6, rel=1e-6)
    # beyond u_m, reloading meets the backbone again
    assert law.force(u_m + 0.01, x_max=u_m) == pytest.approx(
        float(law.backbone(u_m + 0.01)), rel=REL
    )
    # energies: stored e²/2k, plastic = work − F(u_m)²/2k
    assert float(law.stored_energy(u_m, u_m)) == pytest.approx(f_m**2 / (2 * k), rel=REL)
    assert float(law.plastic_dissipation(u_m)) == pytest.approx(
        float(law.work(u_m)) - f_m**2 / (2 * k), rel=REL
    )


def test_elastic_laws_unload_on_their_backbone():
    for name in ("elastic", "duplex"):
        law, _, _ = _laws()[name]
        u = np.linspace(0, 0.1, 11)
        np.testing.assert_array_equal(law.force(u, x_max=0.1), law.backbone(u))
        assert float(law.plastic_dissipation(0.1)) == 0.0


def test_energy_capacity_by_hand():
    law = seats.ElasticPlastic(stiffness=K, strength=FD, plateau=FP, hardening=H, break_stroke=XB)
    # plateau × (x_b − x_d) + hardening triangle ½ h (x_b − x_d)²: 8000·0.15 + 1e4·0.0225
    assert law.energy_capacity == pytest.approx(1200.0 + 225.0, rel=REL)
    flat = seats.ElasticPlastic(stiffness=K, strength=FD, break_stroke=0.3)
    assert flat.energy_capacity == pytest.approx(FD * 0.25, rel=REL)
    assert seats.ElasticPlastic(stiffness=K, strength=FD).energy_capacity == math.inf
    assert seats.Elastic(stiffness=K).energy_capacity == math.inf
    crush = seats.Crushable(crush_force=1.2e4, stroke=0.2, stiffness=1e7)
    assert float(crush.post_elastic_energy(0.2)) == pytest.approx(1.2e4 * (0.2 - 1.2e-3), rel=REL)


def test_damping_acts_only_in_contact():
    m, zeta = 90.718474, 0.2
    law = seats.Elastic(stiffness=K, damping_ratio=zeta, slack=0.01)
    c = 2 * zeta * math.sqrt(K * m)
    assert law.damping(m) == pytest.approx(c, rel=REL)
    assert law.force(0.03, 1.5, mass=m) == pytest.approx(K * 0.02 + c * 1.5, rel=REL)
    assert law.force(0.03, -1.5, mass=m) == pytest.approx(K * 0.02 - c * 1.5, rel=REL)
    assert law.force(0.03, -100.0, mass=m) == 0.0  # a damper does not pull either
    assert law.force(0.005, 5.0, mass=m) == 0.0  # not in contact
    assert law.contact_labels(m) == ["contact", "damper release"]
    assert seats.Elastic(stiffness=K).contact_labels(m) == ["contact"]


def test_stiffness_from_frequency_eq4():
    # Eq. 4: f_n = (1/2π)·√(k g / W).  In the report's units, W = 200 lb and g = 32.174 ft/s²
    # (standard): k = (2π·11.5)²·200/32.174 lbf/ft; converted to N/m by hand.
    k_lbf_ft = (2 * math.pi * 11.5) ** 2 * 200.0 / (9.80665 / 0.3048)
    k = seats.stiffness_from_frequency("11.5 cps", "200 lb")
    assert k == pytest.approx(k_lbf_ft * LBF / 0.3048, rel=REL)
    assert seats.stiffness_from_frequency(12.0, 80.0) == pytest.approx(
        (24 * math.pi) ** 2 * 80, rel=REL
    )
    # and back: f_n = √(k/m)/2π
    assert math.sqrt(k / (200 * LB)) / (2 * math.pi) == pytest.approx(11.5, rel=REL)


def test_unit_strings_are_accepted():
    law = seats.ElasticPlastic(stiffness="5600 lbf/ft", strength="2400 lbf", break_stroke="12 in")
    assert law.stiffness == pytest.approx(5600 * LBF / 0.3048, rel=REL)
    assert law.strength == pytest.approx(2400 * LBF, rel=REL)
    assert law.break_stroke == pytest.approx(12 * INCH, rel=REL)
    c = seats.Crushable(crush_force="20 lbf", stroke="8 in", stiffness=1e5, slack="1 in")
    assert c.stroke == pytest.approx(8 * INCH, rel=REL)
    assert c.slack == pytest.approx(INCH, rel=REL)


# --------------------------------------------------------------------------- smoothing

DELTA = 1e-4  # m, the laws' default smoothing


def _max_err(law, u, **kw):
    exact = law.force(u, **kw)
    smooth = law.force(u, ops=Smooth(), **kw)
    return np.abs(smooth - exact), exact


@pytest.mark.parametrize(
    ("name", "x_max"),
    [
        ("elastic", None),
        ("ep-flat", None),
        ("ep-hard", None),
        ("duplex", None),
        ("crushable", None),
        ("ep-flat", 0.15),
        ("ep-hard", 0.15),
        ("crushable", 0.1),
    ],
)
def test_smooth_within_k_delta_ln2_everywhere(name, x_max):
    """Laws whose slope changes are ≤ k, kinks ≫ δ apart, no damping (the docstring's case)."""
    law, _, kinks = _laws()[name]
    k, DELTA = law.stiffness, law.smoothing  # noqa: N806 - δ of this law (crushable: 1e-5 m)
    u = np.linspace(-0.01, 0.3, 310001)  # spacing 1e-6 m ≤ δ/10
    u = np.sort(np.concatenate([u, kinks]))
    err, _ = _max_err(law, u, x_max=x_max)
    assert err.max() <= k * DELTA * LN2 * (1 + 1e-9)
    assert err.max() >= 0.99 * k * DELTA * LN2  # reached (at contact u = 0): the bound is tight
    # away from every kink the error decays like e^(−d/δ): switching points are the
    # backbone kinks, u = 0, and for the unloading case u_m and the permanent set
    # (near u_m on a hardening branch the min() argument grows only like (k − h)·d, so the
    # decay there is e^(−(1 − h/k)·d/δ), as the docstring states: distances are scaled)
    switches, rates = list(kinks), [1.0] * len(kinks)
    if x_max is not None:
        f_m = float(law.backbone(x_max))
        h = getattr(law, "hardening", 0.0)
        switches += [x_max, x_max - f_m / k]
        rates += [1.0 - h / k, 1.0]
    d = np.min(np.abs(u[:, None] - np.array(switches)[None, :]) * np.array(rates)[None, :], axis=1)
    away = d >= 3 * DELTA
    # C = number of primitives (each slope change ≤ k, each clip of width kδ); the extra
    # 1e-9·k·δ absorbs the rounding of the subtraction itself (force ~ 1e4 N, ulp ~ 2e-12 N)
    C = 4.0
    assert np.all(err[away] <= C * k * DELTA * np.exp(-d[away] / DELTA) + 1e-9 * k * DELTA)


def test_smooth_plateau_drop_bound():
    """A force jump J = F_p − F_d is blended by a logistic: error |J|/2 at x_d (docstring)."""
    law, _, _ = _laws()["ep-drop-hard-break"]
    J = FP - FD
    x_d = law.elastic_limit
    u = np.linspace(0.0, 0.25, 250001)
    err, _ = _max_err(law, u)
    # |J|/2 from the step plus (k − h)·δ·ln 2 from the coincident ramp and the contact clip
    bound = abs(J) / 2 + (K - H) * DELTA * LN2 + K * DELTA * LN2
    assert err.max() <= bound * (1 + 1e-9)
    assert err.max() > 0.4 * abs(J)  # far beyond k·δ·ln 2 = 13.9 N: a jump is not a kink
    # and exponentially small away: |J| e^(−d/δ) + the ramp terms
    d = np.minimum(np.abs(u - x_d), u)
    away = d >= 3 * DELTA
    tail = (abs(J) + 3 * K * DELTA) * np.exp(-d[away] / DELTA) + 1e-9 * K * DELTA
    assert np.all(err[away] <= tail)


def test_smooth_duplex_with_stiffening_is_bounded_by_slope_change():
    law = seats.Duplex(
        stiffness=K, preload=4000.0, soft_stiffness=5 * K
    )  # slope change 4k at the knee
    u = np.linspace(0.0, 0.05, 50001)
    err, _ = _max_err(law, u)
    assert err.max() <= 4 * K * DELTA * LN2 * (1 + 1e-9)
    assert err.max() > K * DELTA * LN2  # beyond k·δ·ln 2: the slope change sets the bound


# --------------------------------------------------------------------------- CasADi


def test_casadi_equals_numpy_symbolic_strength_and_x():
    x, v, F, xm = ca.SX.sym("x"), ca.SX.sym("v"), ca.SX.sym("F"), ca.SX.sym("xm")
    sym_law = seats.ElasticPlastic(
        stiffness=K,
        strength=F,
        plateau=FP,
        hardening=H,
        break_stroke=XB,
        damping_ratio=0.1,
        slack=0.01,
    )
    num_law = seats.ElasticPlastic(
        stiffness=K,
        strength=FD,
        plateau=FP,
        hardening=H,
        break_stroke=XB,
        damping_ratio=0.1,
        slack=0.01,
    )
    m = 80.0
    for ops in (EXACT, Smooth()):
        f = ca.Function("f", [x, v, F], [sym_law.force(x, v, mass=m, ops=ops)])
        g = ca.Function("g", [x, v, F, xm], [sym_law.force(x, v, xm, mass=m, ops=ops)])
        xs = np.linspace(-0.02, 0.3, 701)
        for vv in (-0.5, 0.0, 2.0):
            a = np.array(f.map(xs.size)(xs, vv, FD)).ravel()
            b = num_law.force(xs, vv, mass=m, ops=ops)
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)
            a = np.array(g.map(xs.size)(xs, vv, FD, 0.17)).ravel()
            b = num_law.force(xs, vv, 0.17, mass=m, ops=ops)
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)
    w = ca.Function("w", [x, F], [sym_law.work(x)])
    for u in (0.01, 0.1, 0.25):
        assert float(w(u, FD)) == pytest.approx(float(num_law.work(u)), rel=1e-12)


@pytest.mark.parametrize("name", LAWS)
def test_casadi_equals_numpy_each_law(name):
    law, _, _ = _laws()[name]
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [law.force(x)])
    fs = ca.Function("fs", [x], [law.force(x, ops=Smooth())])
    xs = np.linspace(-0.02, 0.3, 1001)
    np.testing.assert_allclose(np.array(f.map(xs.size)(xs)).ravel(), law.force(xs), rtol=1e-12)
    np.testing.assert_allclose(
        np.array(fs.map(xs.size)(xs)).ravel(), law.force(xs, ops=Smooth()), rtol=1e-12
    )


def test_casadi_symbolic_stiffness_with_damping():
    # a symbolic k must give a symbolic damping coefficient, not NaN
    k, x, v = ca.SX.sym("k"), ca.SX.sym("x"), ca.SX.sym("v")
    law = seats.Elastic(stiffness=k, damping_ratio=0.2)
    f = ca.Function("f", [x, v, k], [law.force(x, v, mass=80.0)])
    num = seats.Elastic(stiffness=K, damping_ratio=0.2).force(0.03, 1.0, mass=80.0)
    assert float(f(0.03, 1.0, K)) == pytest.approx(num, rel=1e-12)
    assert num == pytest.approx(K * 0.03 + 0.4 * math.sqrt(K * 80.0), rel=REL)


# --------------------------------------------------------------------------- static test


def _curve(dx, k=K, f_d=FD, f_p=FP, x_b=XB, x_end=0.25, offset=0.0):
    """A piecewise-linear static test: k x to x_d = F_d/k, F_p to x_b, then broken (0)."""
    x = np.arange(offset, x_end, dx)
    x_d = f_d / k
    f = np.where(x <= x_d, k * x, np.where(x <= x_b, f_p, 0.0))
    return x, f


@pytest.mark.parametrize(("dx", "offset"), [(1e-3, 0.0), (1.1e-3, 0.0), (1e-3, 3.7e-4)])
@pytest.mark.parametrize("f_p", [FD, FP])
def test_from_static_test_recovers_law(dx, offset, f_p):
    x, f = _curve(dx, f_p=f_p, offset=offset)
    law = seats.from_static_test(deflection=x, force=f)
    # k: least squares through exact samples on the line -> exact
    assert law.stiffness == pytest.approx(K, rel=1e-12)
    # F_d: the last sample on the line is at most one spacing before x_d (a drop), or on
    # the plateau itself (flat): |F_d − F_d,true| ≤ k·dx
    assert abs(law.strength - FD) <= K * dx
    if f_p == FD:
        assert law.strength == pytest.approx(FD, rel=1e-12)
        assert law.elastic_limit == pytest.approx(FD / K, rel=1e-12)
    # break: the first sample after the drop, within one spacing beyond x_b
    assert XB <= law.break_stroke <= XB + dx
    # plateau: the mean force over [x_d, x_b] of the sampled curve; the trapezoid rule
    # smears the two jumps over one spacing each, ≤ (F_d/2 + F_p/2)·dx of area over a
    # stroke of about x_b − x_d = 0.15 m: ≤ F_d·dx/(x_b − x_d − dx)
    assert abs(law.plateau - f_p) <= FD * dx / (XB - FD / K - dx)


def test_from_static_test_csv_in_lbf(write_csv):
    # k = 1000 lbf/in, F_d = 2000 lbf (x_d = 2 in), plateau 1500 lbf, break at 8 in
    dx = 0.1
    xs = np.round(np.arange(0.0, 9.0 + 1e-9, dx), 10)
    fs = np.where(xs <= 2.0, 1000.0 * xs, np.where(xs <= 8.0 + 1e-9, 1500.0, 0.0))
    text = "deflection (in), force (lbf)\n" + "".join(
        f"{a:.10g}, {b:.10g}\n" for a, b in zip(xs, fs, strict=True)
    )
    law = seats.from_static_test(write_csv(text))
    assert law.stiffness == pytest.approx(1000 * LBF / INCH, rel=1e-9)
    assert law.strength == pytest.approx(2000 * LBF, rel=1e-9)  # x = 2 in is a sample
    assert 8 * INCH <= law.break_stroke <= (8 + dx) * INCH * (1 + 1e-9)
    assert abs(law.plateau - 1500 * LBF) <= 2000 * LBF * dx / (6 - dx)


def test_static_test_default_smoothing_units():
    assert units.parse("0.1 mm", "length") == pytest.approx(DELTA, rel=REL)


def test_symbolic_ramp_derivatives_are_exact_zero_or_one_far_from_the_kink():
    """d/dz of the softplus ramp w·log(1 + e^(z/w)) is the logistic 1/(1 + e^(−z/w)) and
    its second derivative σ(1 − σ)/w (closed forms).  At |z| = 10 w both hold to round-off;
    at |z| = 720 w the exact tail, e^(−720) ≈ 2e-313, is a subnormal number, on which the
    NLP's sparse factorisation can stall: there the slopes are exactly 0 and 1 and the
    curvature exactly 0."""
    w = 1e-3
    z = ca.SX.sym("z")
    r = Smooth().ramp(z, w)
    slope = ca.Function("d", [z], [ca.jacobian(r, z), ca.hessian(r, z)[0]])
    for a in (10.0, -10.0):
        sig = 1.0 / (1.0 + math.exp(-a))
        d1, d2 = (float(v) for v in slope(a * w))
        assert d1 == pytest.approx(sig, rel=1e-14)
        assert d2 == pytest.approx(sig * (1 - sig) / w, rel=1e-10)
    assert [float(v) for v in slope(-720 * w)] == [0.0, 0.0]
    assert [float(v) for v in slope(720 * w)] == [1.0, 0.0]


@pytest.mark.parametrize(
    ("law", "given", "missing"),
    [
        (seats.ElasticPlastic, {"stiffness": 1e5}, "strength"),
        (seats.Duplex, {"stiffness": 1e5, "preload": 1e3}, "soft_stiffness"),
        (seats.Crushable, {}, "crush_force"),
    ],
)
def test_a_force_law_without_its_required_parameters_is_refused(law, given, missing):
    """A seat with a required parameter missing is an error, never a 1 N/m stand-in."""
    with pytest.raises(TypeError, match=missing):
        law(**given)


@pytest.mark.parametrize(
    ("law", "given"),
    [
        (seats.Elastic, {}),
        (seats.ElasticPlastic, {"strength": 1e3}),
        (seats.Duplex, {"preload": 1e3, "soft_stiffness": 1e4}),
    ],
)
def test_a_law_without_stiffness_or_natural_frequency_is_refused(law, given):
    """The stiffness has no default on a structural seat: neither it nor f_n is an error."""
    with pytest.raises(ValueError, match="stiffness .*natural_frequency.* is required"):
        law(**given)


def test_natural_frequency_with_mass_gives_the_stiffness_of_eq_4():
    """k = (2π f_n)² m (Eq. 4): 10 Hz with 200 lb (90.718474 kg) is 358,142 N/m.

    (2π·10)² = 3947.8418; times 90.718474 kg = 358,142.2 N/m, by hand.
    """
    law = seats.ElasticPlastic(strength="2000 lbf", natural_frequency="10 Hz", mass="200 lb")
    assert law.stiffness == pytest.approx((2 * math.pi * 10) ** 2 * 90.718474, rel=1e-12)
    assert law.stiffness == pytest.approx(358142.2, rel=1e-6)
    crush = seats.Crushable(crush_force=2e4, natural_frequency=30.0, mass=80.0)
    assert crush.stiffness == pytest.approx((2 * math.pi * 30) ** 2 * 80.0, rel=1e-12)


@pytest.mark.parametrize(
    ("given", "rule"),
    [
        ({"stiffness": 1e5, "natural_frequency": 10.0, "mass": 90.0}, "not both"),
        ({"natural_frequency": 10.0}, "given together"),
        ({"mass": 90.0}, "given together"),
    ],
)
def test_stiffness_and_natural_frequency_are_alternatives(given, rule):
    """Exactly one of a stiffness or a natural frequency with its mass defines k."""
    with pytest.raises(ValueError, match=rule):
        seats.Elastic(**given)


def test_force_laws_are_built_by_keyword_only():
    """Positional arguments would silently swap strength and stiffness: they are refused."""
    with pytest.raises(TypeError):
        seats.ElasticPlastic(1e5, 1e3)  # type: ignore[misc]
