"""Random seats and pulses for the simulator's property tests: one set of strategies."""

import math

from hypothesis import strategies as st

from seatopt import pulses
from seatopt.physics.seats import Crushable, Duplex, Elastic, ElasticPlastic

M = 90.718474  # 200 lb, the report's passenger
G = 9.80665

SHAPED_PULSES = (
    st.builds(pulses.HalfSine, st.floats(3 * G, 40 * G), st.floats(0.01, 0.3)),
    st.builds(
        lambda a, r, d, shape: pulses.Trapezoid(a, r, d, r, shape),
        st.floats(3 * G, 30 * G),
        st.floats(0.005, 0.1),
        st.floats(0.0, 0.3),
        st.sampled_from(pulses.RISE_SHAPES),
    ),
    st.builds(
        lambda a, r, w: pulses.Triangle(a, r * w, w),
        st.floats(5 * G, 30 * G),
        st.floats(0.1, 1.0),
        st.floats(0.02, 0.3),
    ),
)
"""Strategies for the half-sine, trapezoid (every rise shape) and triangle pulses."""

SEAT_ARGS = dict(
    kind=st.sampled_from(["elastic", "plastic", "duplex", "crushable"]),
    f_n=st.floats(4.0, 25.0),
    strength_g=st.floats(8.0, 40.0),
    plateau_frac=st.floats(0.5, 1.0),
    hardening_frac=st.floats(0.0, 0.3),
    slack=st.sampled_from([0.0, 0.01, 0.0762]),
    zeta=st.sampled_from([0.0, 0.05, 0.3]),
    stroke=st.floats(0.02, 0.3),
    weight=st.booleans(),
)
"""Hypothesis strategies for :func:`random_seat`'s arguments (and the occupant's weight)."""


def random_seat(kind, f_n, strength_g, plateau_frac, hardening_frac, slack, zeta, stroke):
    """A seat of every force law, sized from the drawn numbers (200 lb occupant)."""
    k = (2 * math.pi * f_n) ** 2 * M
    if kind == "elastic":
        return Elastic(stiffness=k, slack=slack, damping_ratio=zeta)
    if kind == "plastic":
        f_d = strength_g * G * M
        return ElasticPlastic(
            stiffness=k,
            strength=f_d,
            plateau=plateau_frac * f_d,
            hardening=hardening_frac * k,
            break_stroke=f_d / k + stroke,
            slack=slack,
            damping_ratio=zeta,
        )
    if kind == "duplex":
        return Duplex(
            stiffness=4 * k,
            preload=strength_g * G * M * 0.5,
            soft_stiffness=k / 4,
            slack=slack,
            damping_ratio=zeta,
        )
    return Crushable(
        crush_force=strength_g * G * M,
        stroke=stroke,
        stiffness=50 * k,
        slack=slack,
        damping_ratio=zeta,
    )
