"""Pieces of the sizing NLP checked against their numeric twins."""

import casadi as ca
import numpy as np
import pytest

from seatopt import seats
from seatopt.problem import build_sizing, load_sizing
from seatopt.solve import _free_variables, _seat_mass, _values

M, G = 90.718474, 9.80665


@pytest.mark.parametrize(
    "make",
    [
        lambda f, x: seats.Crushable(crush_force=f, stroke=x, k=1e7),
        lambda f, x: seats.ElasticPlastic(k=3e6, strength=f, break_at=x),
    ],
)
def test_post_elastic_energy_is_the_same_on_casadi_symbols(make):
    """The energy beyond the elastic limit (Fig. 14) of a seat whose parameters are CasADi
    symbols must equal the numeric one: the NLP's mass objective (absorber = capacity /
    SEA) is built from it.  Closed form for a constant force F from x_d = F/k to x:
    F·(x − x_d)."""
    f, x = ca.SX.sym("f"), ca.SX.sym("x")
    fn = ca.Function("e", [f, x], [make(f, x).post_elastic_energy(x)])
    for force, stroke in ((15 * G * M, 0.2), (8 * G * M, 0.15)):
        numeric = make(force, stroke).post_elastic_energy(stroke)
        k = make(force, stroke).stiffness
        assert float(fn(force, stroke)) == pytest.approx(numeric, rel=1e-9)
        assert numeric == pytest.approx(force * (stroke - force / k), rel=1e-9)


def test_nlp_mass_objective_equals_the_exact_mass_model():
    """The symbolic seat mass of the shipped crushable problem, evaluated at a design, is
    the numeric mass model's figure (base + per_strength·F + capacity/SEA)."""
    sizing = build_sizing(load_sizing("problems/min-mass-vertical-crushable.toml"))
    free = _free_variables(sizing)
    s = ca.SX.sym("s", len(free))
    fn = ca.Function("m", [s], [_seat_mass(sizing, _values(sizing, free, s))])
    for point in (np.array([0.86, 1.0]), np.array([0.3, 0.4])):
        exact = _seat_mass(sizing, _values(sizing, free, point))
        assert float(fn(point)) == pytest.approx(exact, rel=1e-12)
