"""Pieces of the sizing NLP checked against their numeric twins."""

import casadi as ca
import numpy as np
import pytest

from seatopt import seats
from seatopt.problem import build_sizing, load_sizing
from seatopt.sizing.model import design_values as _values
from seatopt.sizing.model import free_variables as _free_variables
from seatopt.sizing.model import seat_mass as _seat_mass

M, G = 90.718474, 9.80665


@pytest.mark.parametrize(
    "make",
    [
        lambda f, x: seats.Crushable(crush_force=f, stroke=x, stiffness=1e7),
        lambda f, x: seats.ElasticPlastic(stiffness=3e6, strength=f, break_stroke=x),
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


def test_nlp_mass_objective_equals_the_mass_model_closed_form():
    """The symbolic seat mass of the shipped crushable problem, at a design, against the
    file's mass model written out: base 2 kg + 0.1 kg/kN·F + F·(x_b − F/k)/(20 kJ/kg), the
    absorber's capacity being the constant crush force over its stroke less the elastic
    onset F/k (k = 1e7 N/m).  The numeric model must give the same."""
    sizing = build_sizing(load_sizing("problems/min-mass-vertical-crushable.toml"))
    free = _free_variables(sizing)
    s = ca.SX.sym("s", len(free))
    fn = ca.Function("m", [s], [_seat_mass(sizing, _values(sizing, free, s))])
    for point in (np.array([0.86, 1.0]), np.array([0.3, 0.4])):
        values = _values(sizing, free, point)["vertical"]
        f, x_b = values["crush_force"], values["stroke"]
        expected = 2.0 + 1e-4 * f + f * (x_b - f / 1e7) / 2e4
        assert float(fn(point)) == pytest.approx(expected, rel=1e-9)
        assert _seat_mass(sizing, _values(sizing, free, point)) == pytest.approx(
            expected, rel=1e-9
        )


def test_an_elastic_plastic_seat_without_a_break_stroke_pays_for_its_stroke():
    """A seat that never breaks absorbs beyond its elastic limit until it meets the stroke
    limit S (less the slack): its absorber is priced at that capacity, F·(S − F/k) for a
    flat plateau, over the specific energy (here 20 kJ/kg), beside 0.3 kg/kN·F and 2 kg."""
    from seatopt import pulses
    from seatopt.sizing import Axis, LoadCase, MassModel, Sizing, Var

    axis = Axis("longitudinal", "elastic-plastic",
                {"strength": Var(5e3, 3e4), "natural_frequency": 12.0}, stroke_limit=0.3048)
    sizing = Sizing(
        axes=(axis,), load_cases=(LoadCase("c", "longitudinal", pulses.cfr_562(25, 2)),),
        mass=M, objective="mass", mass_model=MassModel(base=2.0, per_strength=3e-4, sea=2e4),
    )  # fmt: skip
    free = _free_variables(sizing)
    for point in (0.2, 0.7):
        values = _values(sizing, free, np.array([point]))
        f = values["longitudinal"]["strength"]
        k = (2 * np.pi * 12.0) ** 2 * M
        expected = 2.0 + 3e-4 * f + f * (0.3048 - f / k) / 2e4
        assert _seat_mass(sizing, values) == pytest.approx(expected, rel=1e-12)


def test_an_nlp_iterate_off_the_law_constraints_is_moved_onto_them():
    """IPOPT stopped early may leave plateau > strength or a break stroke inside the
    elastic range, which the force law refuses.  The admissible design next to it: the
    plateau lowered to the strength, the break stroke raised to x_d = F_d/k (k = (2πf)²m),
    everything else as it was; an admissible design is left alone."""
    from seatopt import pulses
    from seatopt.sizing import Axis, LoadCase, Sizing, Var
    from seatopt.sizing.model import admissible

    params = {"strength": Var(5e3, 3e4), "natural_frequency": Var(5.0, 25.0),
              "plateau": Var(4e3, 3e4), "break_stroke": Var(0.01, 0.5)}
    axis = Axis("longitudinal", "elastic-plastic", params, stroke_limit=0.3048)
    sizing = Sizing(
        axes=(axis,), load_cases=(LoadCase("c", "longitudinal", pulses.cfr_562(25, 2)),),
        mass=M, objective="peak_g",
    )  # fmt: skip
    off = {"strength": 1.0e4, "natural_frequency": 10.0, "plateau": 1.2e4, "break_stroke": 0.02}
    got = admissible(sizing, {"longitudinal": off})["longitudinal"]
    x_d = 1.0e4 / ((2 * np.pi * 10.0) ** 2 * M)
    assert got["plateau"] == 1.0e4
    assert got["break_stroke"] == pytest.approx(x_d, rel=1e-8) and got["break_stroke"] > x_d
    assert (got["strength"], got["natural_frequency"]) == (1.0e4, 10.0)
    axis.seat(got, M, 1e-4)  # the law takes it
    ok = {**off, "plateau": 8e3, "break_stroke": 0.3}
    assert admissible(sizing, {"longitudinal": ok})["longitudinal"] == ok


def test_toward_stops_at_the_last_design_that_holds():
    """descent.toward bisects the segment from a design that holds to one that does not
    (transport 80 ft/s, strength at 50 % and 10 % of its range: the weak seat overruns
    its stroke).  Along this segment the designs that hold form one interval (a stronger
    seat strokes less), so the answer holds and a step of 2/4096 of the segment further,
    twice the bisection's resolution, does not; from a start that does not hold, None."""
    from seatopt.sizing.descent import REPAIR_STEPS, toward
    from seatopt.sizing.exact import FEASIBLE, exact_row

    sizing = build_sizing(load_sizing("problems/min-peak-transport-80.toml"))
    free = _free_variables(sizing)
    inside, outside = np.array([0.5, 0.5]), np.array([0.1, 0.5])
    got = toward(sizing, free, inside, outside)
    assert got is not None and got.violation <= FEASIBLE
    beyond = got.s + 2.0 ** (1 - REPAIR_STEPS) * (outside - inside)
    assert exact_row(sizing, free, beyond).violation > FEASIBLE
    assert toward(sizing, free, outside, inside) is None


def test_a_vertex_optimum_with_slack_is_proved_without_the_nlp():
    """Least mass = 2 kg + 0.3 kg/kN·F_d (no absorber term), strength in [8, 40] g, natural
    frequency free: on 14 CFR 25.562 test 2 (16 g, ΔV 44 ft/s) an 8 g seat of 12 Hz strokes
    well inside 1 ft, so the optimum is the least strength, mass 2 + 3e-4·8 g·m exactly,
    with d(mass)/d(strength bound) = 3e-4 kg/N (the closed form's slope); the frequency
    does not move the mass and is not listed.  The vertex certificate says so without an
    NLP.  With the stroke limit cut to just above that seat's stroke a limit binds and the
    certificate declines."""
    from dataclasses import replace

    from seatopt import pulses
    from seatopt.sizing import Axis, LoadCase, MassModel, Sizing, Var, solve
    from seatopt.sizing.corner import corner_optimum
    from seatopt.sizing.exact import exact_row

    f_lo = 8 * G * M
    params = {"strength": Var(f_lo, 40 * G * M), "natural_frequency": Var(10.0, 14.0)}
    axis = Axis("longitudinal", "elastic-plastic", params, stroke_limit=2.0)
    sizing = Sizing(
        axes=(axis,), load_cases=(LoadCase("c", "longitudinal", pulses.cfr_562(25, 2)),),
        mass=M, objective="mass", mass_model=MassModel(base=2.0, per_strength=3e-4),
    )  # fmt: skip
    result = solve(sizing)
    assert result.status == "optimal" and result.verified and result.nlp is None
    assert result.objective["value"] == pytest.approx(2.0 + 3e-4 * f_lo, rel=1e-12)
    (bound,) = result.active
    assert bound["constraint"] == "bound: strength at its min"
    assert bound["d_objective_d_limit"] == pytest.approx(3e-4, rel=1e-6)
    free = _free_variables(sizing)
    row = exact_row(sizing, free, np.array([0.0, 0.5]))
    tight = replace(sizing, axes=(replace(axis, stroke_limit=row.exact[0].stroke * 1.0005),))
    assert corner_optimum(tight, free, exact_row(tight, free, row.s)) is None


def test_along_finds_the_first_design_that_holds_on_a_ray():
    """descent.along from a seat that overruns its stroke (transport 80 ft/s, strength at
    10 % of its range): stronger seats stroke less, so on the ray of rising strength the
    designs that hold are the far part, and the answer holds while a point 2/4096 of its
    step back does not; on the ray of falling strength none holds."""
    from seatopt.sizing.descent import REPAIR_STEPS, along
    from seatopt.sizing.exact import FEASIBLE, exact_row

    sizing = build_sizing(load_sizing("problems/min-peak-transport-80.toml"))
    free = _free_variables(sizing)
    s = np.array([0.1, 0.5])
    got = along(sizing, free, s, np.array([1.0, 0.0]), reach=0.5)
    assert got is not None and got.violation <= FEASIBLE and got.s[1] == 0.5
    back = got.s - 2.0 ** (1 - REPAIR_STEPS) * (got.s - s)
    assert exact_row(sizing, free, back).violation > FEASIBLE
    assert along(sizing, free, s, np.array([-1.0, 0.0]), reach=0.05) is None


def test_what_relaxing_a_limit_is_worth_reads_as_the_change_per_unit_of_room():
    """``worth_text`` gives the objective's change per unit of room: a bound at its min is
    relaxed downward, so a derivative d f*/d(bound) of +1.721 g per Hz (raising the min
    raises the peak) reads "-1.721 g per Hz lower" (a wrong sign there told a user that
    lowering the bound raises the peak); a bound at its max is relaxed upward, its
    derivative read as is; a length bound is priced per inch like the stroke limit
    (-39.37 kg per m is -1 kg per inch)."""
    from seatopt.sizing import worth_text

    low = {"constraint": "bound: soft_frequency at its min", "per": "soft_frequency"}
    assert worth_text({**low, "d_objective_d_limit": 1.721, "unit": "g"}) == (
        "-1.721 g per Hz lower"
    )
    high = {"constraint": "bound: break_stroke at its max", "per": "break_stroke"}
    assert worth_text({**high, "d_objective_d_limit": -1 / 0.0254, "unit": "kg"}) == (
        "-1 kg per inch higher"
    )
    stroke = {"constraint": "stroke", "per": "m", "d_objective_per_inch": -0.5, "unit": "g"}
    assert worth_text(stroke) == "-0.5 g per inch more"


def test_worst_starts_name_the_peak_and_the_stroke_where_they_differ():
    """A seat that holds its strength has a flat peak over the secondary's starts, so the
    peak's worst start (here 0) says nothing where the stroke binds: both are given where
    they differ by more than 0.05 ms, one where they agree, none for a fixed timing."""
    from seatopt.sizing import starts_text

    assert starts_text({"worst_secondary_start_s": 0.0, "worst_stroke_start_s": 0.0479}) == (
        "0.0 ms (peak), 47.9 ms (stroke)"
    )
    assert starts_text({"worst_secondary_start_s": 0.02, "worst_stroke_start_s": 0.02002}) == (
        "20.0 ms"
    )
    assert starts_text({"worst_secondary_start_s": None, "worst_stroke_start_s": None}) == ""
