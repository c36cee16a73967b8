"""Pareto fronts: the epsilon-constraint sweep against a closed-form front, marks, schedule,
Ctrl-C and resume, and the command line."""

from __future__ import annotations

import json
import math
import multiprocessing
import os

import numpy as np
import pytest

from seatopt import pulses
from seatopt.sizing import Axis, LoadCase, Sizing, Var
from seatopt.studies import pareto
from seatopt.studies.executor import Checkpoint, Executor

M = 90.718474
G = 9.80665
DV, K = 8.0, 2e7  # velocity step (m/s) and crushable onset stiffness (N/m)


def _step_problem(stroke: float = 0.2) -> Sizing:
    quiet = pulses.Record(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    axis = Axis(
        "vertical",
        "crushable",
        {"crush_force": Var(5 * G * M, 40 * G * M)},
        stroke_limit=stroke,
        stiffness=K,
    )
    return Sizing(
        axes=(axis,),
        load_cases=(LoadCase("step", "vertical", quiet, v0=DV),),
        mass=M,
        objective="peak_g",
    )


def _least_peak_g(stroke: float) -> float:
    """Closed form of the front: a velocity step ΔV into a crushable absorber of onset
    stiffness k stops within S iff ½mΔV² ≤ ½F·F/k + F·(S − F/k), i.e. F²/k − 2SF + mΔV²
    ≤ 0; the least crush force is the smaller root, and the peak is F/m."""
    f = (2 * stroke - math.sqrt(4 * stroke**2 - 4 * M * DV**2 / K)) / (2 / K)
    return f / M / G


def _check_closed_form(front) -> None:
    """Each point on the closed-form curve, at its limit.

    Any crush force F gives the peak F/m and the stroke x with F²/k − 2xF + mΔV² = 0, so a
    point's exact coordinates must satisfy the closed form at its own stroke x (1e-4: the
    simulator's events are found to ~1e-9 s).  Optimality: the solver verifies strokes to
    1 mm (docs/optimisation.md) and backs a limit off by the exact excess, so S − 1 mm ≤ x
    ≤ S; and no point beats the least peak at its limit S (1e-6 for round-off).
    """
    for p in front.points:
        _check_point(p)


def _check_point(p: dict) -> None:
    assert p["mark"] == "front" and p["verified"], p
    assert p["y"] == pytest.approx(_least_peak_g(p["x"]), rel=1e-4)
    assert p["limit"] - 1e-3 <= p["x"] <= p["limit"] * (1 + 1e-9)
    assert p["y"] >= _least_peak_g(p["limit"]) * (1 - 1e-6)


def test_front_of_a_velocity_step_matches_the_closed_form():
    """Three stroke limits, one worker, every point cold: each verified point lies on the
    closed-form front (see :func:`_check_closed_form`).  The files carry every point with
    its design.
    """
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 3, 0.12, 0.36)
    front = pareto.pareto(sizing, spec, starts=3, warm=False)
    assert [p["index"] for p in front.points] == [0, 1, 2]
    assert [p["warm_start_from"] for p in front.points] == [None, None, None]
    _check_closed_form(front)
    rows = front.to_csv().splitlines()
    assert len(rows) == 4 and "vertical.crush_force_N" in rows[0]
    data = front.to_json()
    assert data["complete"] and data["points"][2]["record"]["design"]["vertical"]["crush_force"]


@pytest.mark.slow
def test_warm_started_front_of_a_velocity_step_matches_the_closed_form():
    """The same front warm-started (the default): four limits, one worker, each point after
    the first from its lower neighbour, then checked from cold (the better kept), on the
    closed-form curve at its limit."""
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 4, 0.12, 0.36)
    front = pareto.pareto(sizing, spec, starts=3)
    assert "check" not in front.points[0]
    for i, p in enumerate(front.points[1:], start=1):
        assert p["warm_start_from"] == (None if p["check"]["kept"] else i - 1)
    _check_closed_form(front)


def test_dominated_and_failed_points_are_marked_not_dropped():
    """By definition: p is dominated if another verified point is no worse in both
    coordinates and better in one.  (1, 3) is dominated by (1, 2); (2, 2) by (1, 2) too;
    (0.5, 4) and (3, 1) are not; a failed point with no design and an unverified one with
    a better position than all are kept and keep their status as their mark."""

    def pt(x, y, status="optimal"):
        return {"x": x, "y": y, "status": status}

    points = [
        pt(1.0, 2.0),
        pt(1.0, 3.0),
        pt(2.0, 2.0),
        pt(0.5, 4.0),
        pt(3.0, 1.0),
        pt(None, None, "failed"),
        pt(0.1, 0.1, "unverified"),
        pt(1.0, 2.0),  # a twin of the first: neither dominates the other
    ]
    pareto.mark_points(points)
    marks = [p["mark"] for p in points]
    assert marks == [
        "front",
        "dominated",
        "dominated",
        "front",
        "front",
        "failed",
        "unverified",
        "front",
    ]


def test_schedule_starts_each_point_from_a_feasible_verified_neighbour():
    """Ten points, limits increasing with the index: the lowest point cold; a second
    worker waits for it (nothing is verified yet); then each free point starts from the
    highest verified point below it (whose design meets its looser limit); past a failed
    point (3) the chain goes on from the verified point below the failure."""
    assert pareto._schedule(10, set(), set(), 0) == (0, None)
    assert pareto._schedule(10, {0}, set(), 1) is None
    assert pareto._schedule(10, {0}, {0}, 0) == (1, 0)
    assert pareto._schedule(10, {0, 1}, {0}, 1) == (2, 0)  # two in flight from 0
    assert pareto._schedule(10, {0, 1, 2, 3}, {0, 1, 2}, 0) == (4, 2)  # 3 failed
    assert pareto._schedule(10, set(range(10)), set(range(10)), 0) is None
    # The lowest points failed and nothing runs: the next one cold.
    assert pareto._schedule(10, {0, 1}, set(), 0) == (2, None)
    assert pareto._schedule(10, {0, 1}, {0}, 0, warm=False) == (2, None)


def test_a_point_worse_than_one_below_is_repaired_once():
    """Relaxing a limit cannot raise the least objective: point 2 (worse than point 1)
    is solved again from point 1; point 3, whose lower neighbour waits for its repair,
    not yet; a point already repaired, never again."""
    spec = pareto.front_spec(_step_problem(), "stroke", "peak_g", 4, 0.1, 0.4)

    def pt(y, **kw):
        return {"x": 0.1, "y": y, "status": "optimal", **kw}

    points = {0: pt(20.0), 1: pt(15.0), 2: pt(15.5), 3: pt(15.6)}
    assert pareto._repairs(spec, points, set()) == [(2, 1)]
    assert pareto._repairs(spec, points, {2}) == []
    points[2] = pt(14.0, repair={"from": 1, "objective": 14.0, "kept": True})
    assert pareto._repairs(spec, points, set()) == [(3, 2)]
    points[3]["repair"] = {"from": 2, "objective": 15.6, "kept": False}
    assert pareto._repairs(spec, points, set()) == []


def test_a_point_is_not_repaired_from_the_start_it_had():
    """A solve is deterministic: a point started from its lower neighbour's design and
    still worse would only repeat its answer from there, so it is not solved again; but
    once a repair has replaced the neighbour's design, it is."""
    spec = pareto.front_spec(_step_problem(), "stroke", "peak_g", 3, 0.1, 0.3)
    a, b = {"vertical": {"crush_force": 2.0e4}}, {"vertical": {"crush_force": 1.5e4}}

    def pt(x, y, start=None, design=None):
        rec = {"design": design}
        return {"x": x, "y": y, "status": "optimal", "start_design": start, "record": rec}

    points = {0: pt(0.1, 20.0, design=a), 1: pt(0.2, 15.0, a, b), 2: pt(0.3, 15.5, b, b)}
    assert pareto._repairs(spec, points, set()) == []
    points[1]["record"]["design"] = {"vertical": {"crush_force": 1.4e4}}  # a kept repair
    assert pareto._repairs(spec, points, set()) == [(2, 1)]


def test_a_point_worse_than_the_optimum_at_a_looser_limit_is_repaired_from_it():
    """The shipped problem's optimum (solved with all starts) is feasible for every limit
    at or above its own swept figure (here 0.25 m), so a verified point there worse than
    it by over 0.1 % is solved again from its design: point 2, not point 1 (limit 0.2 m,
    which the optimum's design exceeds) nor point 3 (within 0.1 %); not while it runs,
    not twice, not from the start it had, and not from an unverified optimum.  A point
    there with no verified answer is, whatever its objective."""
    spec = pareto.front_spec(_step_problem(), "stroke", "peak_g", 4, 0.1, 0.4)
    design = {"vertical": {"crush_force": 1.3e4}}
    opt = {"x": 0.25, "y": 14.0, "status": "optimal", "record": {"design": design}}

    def pt(x, y, **kw):
        return {"x": x, "y": y, "status": "optimal", **kw}

    points = {0: pt(0.1, 20.0), 1: pt(0.2, 16.0), 2: pt(0.3, 15.0), 3: pt(0.4, 14.005)}
    assert pareto._repairs(spec, points, set(), opt) == [(2, pareto.OPTIMUM)]
    assert pareto._repairs(spec, points, {2}, opt) == []
    assert pareto._repairs(spec, points, set(), {**opt, "status": "unverified"}) == []
    assert (
        pareto._repairs(spec, {**points, 2: pt(0.3, 15.0, start_design=design)}, set(), opt) == []
    )
    points[2]["repair"] = {"from": pareto.OPTIMUM, "objective": 15.0, "kept": False}
    assert pareto._repairs(spec, points, set(), opt) == []
    # With no verified answer at a limit the optimum meets (3), or at one it does not (1):
    # repaired from it at 3 only, whatever its objective.
    points[3] = {"x": 0.1, "y": 13.0, "status": "unverified"}
    points[1] = {"x": None, "y": None, "status": "failed"}
    assert pareto._repairs(spec, points, set(), opt) == [(3, pareto.OPTIMUM)]


def _fake_record(sizing: Sizing) -> dict:
    """A point record of the closed-form front (the sweep machinery under test, not the
    optimiser)."""
    s = sizing.axes[0].stroke_limit
    f = _least_peak_g(s) * M * G
    return {
        "status": "optimal",
        "verified": True,
        "message": "closed form",
        "objective": {"name": "peak_g", "value": f / M / G, "unit": "g"},
        "design": {"vertical": {"crush_force": f}},
        "load_cases": [
            {"name": "step", "axis": "vertical", "peak_g": f / M / G, "max_stroke_m": s}
        ],
        "active": [],
        "solve_time_s": 0.0,
        "mass_kg": 0.0,
    }


def test_ctrl_c_keeps_points_done_and_resume_finishes(tmp_path, monkeypatch):
    """Ctrl-C during the third point: the two done are kept (in the front and in the
    checkpoint) and ``interrupted`` is set; ``resume`` solves only the rest.  An error in
    one point is kept with its text and tried again on resume."""
    calls = []

    def fake(sizing, starts, start=None):
        calls.append(sizing.axes[0].stroke_limit)
        if len(calls) == 3 and not resumed:
            raise KeyboardInterrupt
        if len(calls) == 2 and not resumed:
            raise RuntimeError("solver crashed")
        return _fake_record(sizing)

    monkeypatch.setattr(pareto, "solve_point", fake)
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 5, 0.12, 0.36)
    ck = Checkpoint(tmp_path / "front.jsonl")
    resumed = False
    first = pareto.pareto(sizing, spec, checkpoint=ck)
    assert first.interrupted
    assert [p["index"] for p in first.points] == [0, 1]
    assert first.points[1]["mark"] == "error" and "solver crashed" in first.points[1]["error"]
    assert len(ck.load()) == 2
    resumed = True
    calls.clear()
    second = pareto.pareto(sizing, spec, checkpoint=ck, resume=True)
    assert not second.interrupted and second.resumed == 1
    # the error point again, the three never started, then a cold check of those four
    assert len(calls) == 4 + 4
    assert [p["mark"] for p in second.points] == ["front"] * 5


def _dying_point(sizing, starts, start=None):
    """A point whose worker process dies (as if killed or out of memory); in the main
    process (a resume without workers) a fake record."""
    if multiprocessing.parent_process() is not None:
        os._exit(3)
    return _fake_record(sizing)


def test_a_worker_that_dies_stops_the_front_and_resume_finishes(tmp_path, monkeypatch):
    """A worker process dies during the first point: the pool is broken, the front stops
    as after Ctrl-C (``interrupted``, with the reason), the dead point is kept as an error
    and checkpointed, and a resume solves every point."""
    monkeypatch.setattr(pareto, "solve_point", _dying_point)
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 3, 0.12, 0.36)
    ck = Checkpoint(tmp_path / "front.jsonl")
    with Executor(workers=2) as ex:
        ex._starter.join(timeout=120)  # every point goes to a worker
        first = pareto.pareto(sizing, spec, executor=ex, checkpoint=ck)
    assert first.interrupted and "worker process died" in first.stopped
    assert first.points and all(p["mark"] == "error" for p in first.points)
    assert first.to_json()["stopped"] == first.stopped
    second = pareto.pareto(sizing, spec, checkpoint=ck, resume=True)
    assert not second.interrupted and second.resumed == 0
    assert [p["mark"] for p in second.points] == ["front"] * 3


def test_front_spec_rules():
    """The minimised and the limited quantity follow from the pair; bad names and pairs are
    refused with the flag named."""
    import dataclasses

    from seatopt.sizing import MassModel

    bare = _step_problem()
    with pytest.raises(ValueError, match="front of mass needs.*mass_model"):
        pareto.front_spec(bare, "stroke", "mass", 2)
    sizing = dataclasses.replace(bare, mass_model=MassModel(base=1.0, per_strength=1e-4))
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 3, 0.1, 0.3)
    assert (spec.objective, spec.swept, spec.axes) == ("peak_g", "stroke", ("vertical",))
    assert spec.limits == pytest.approx((0.1, 0.2, 0.3))
    spec = pareto.front_spec(sizing, "mass", "peak_g", 3, 100.0, 200.0)
    assert (spec.objective, spec.swept) == ("mass", "peak_g")
    assert pareto.front_spec(sizing, "stroke", "mass", 2).limits == pytest.approx((0.1, 0.3))
    with pytest.raises(ValueError, match="--x: 'speed' is not a quantity"):
        pareto.front_spec(sizing, "speed", "peak_g", 3)
    with pytest.raises(ValueError, match="two different quantities"):
        pareto.front_spec(sizing, "peak_g", "peak_g", 3)
    with pytest.raises(ValueError, match="--points"):
        pareto.front_spec(sizing, "stroke", "peak_g", 1)
    with pytest.raises(ValueError, match="axes"):
        pareto.front_spec(sizing, "stroke:lateral", "peak_g", 3)
    with pytest.raises(ValueError, match="no peak limit"):
        pareto.front_spec(sizing, "mass", "peak_g", 3)


def test_variant_sets_the_limit_and_lifts_a_minimised_peak_limit():
    import dataclasses

    from seatopt.sizing import MassModel

    sizing = _step_problem()
    axis = sizing.axes[0]
    sizing = dataclasses.replace(
        sizing,
        axes=(dataclasses.replace(axis, peak_limit=20 * G),),
        mass_model=MassModel(base=1.0, per_strength=1e-4),
    )
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 3, 0.1, 0.3)
    v = pareto.variant(sizing, spec, 0.1)
    assert v.axes[0].stroke_limit == 0.1 and v.axes[0].peak_limit is None
    spec = pareto.front_spec(sizing, "peak_g", "mass", 3, 15 * G, 25 * G)
    v = pareto.variant(sizing, spec, 15 * G)
    assert v.objective == "mass" and v.axes[0].peak_limit == 15 * G
    assert v.axes[0].stroke_limit == 0.2


def test_bad_pareto_table_names_the_file_and_key(tmp_path):
    from seatopt.problem import ProblemError, build_sizing, load_sizing

    text = open("problems/min-peak-transport-80.toml").read() + "\n[pareto]\npoint = 3\n"
    path = tmp_path / "p.toml"
    path.write_text(text)
    problem = load_sizing(path)
    with pytest.raises(ProblemError, match=r"p.toml: pareto.point: unknown key"):
        pareto.settings(problem, build_sizing(problem))
    path.write_text(text.replace("point = 3", 'range = ["4 in", "20 g"]'))
    problem = load_sizing(path)
    with pytest.raises(ProblemError, match=r"pareto.range\[1\].*length"):
        pareto.settings(problem, build_sizing(problem))


@pytest.mark.slow
def test_two_workers_and_dask_give_the_one_worker_front(tmp_path):
    """The same front with 2 processes and on a local Dask cluster: every verified point on
    the closed-form curve at its limit (:func:`_check_closed_form`), and an infeasible
    point (0.05 m needs 65 g, the box stops at 40 g) kept and marked."""
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 5, 0.05, 0.35)
    one = pareto.pareto(sizing, spec)
    with Executor(workers=2) as ex:
        two = pareto.pareto(sizing, spec, executor=ex)
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as lc:
        with Executor(dask=lc.scheduler_address) as ex:
            dask = pareto.pareto(sizing, spec, executor=ex)
    for front in (one, two, dask):
        assert front.points[0]["mark"] in ("infeasible", "unverified", "failed")
        for p in front.points[1:]:
            _check_point(p)


@pytest.mark.slow
def test_cli_pareto_writes_csv_json_png(tmp_path):
    from seatopt.cli import main

    out = tmp_path / "front"
    code = main(
        [
            "pareto",
            "problems/min-peak-transport-80.toml",
            "--x",
            "stroke",
            "--y",
            "peak_g",
            "--points",
            "4",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    data = json.loads((out / "pareto.json").read_text())
    assert data["complete"] and len(data["points"]) == 4
    assert data["optimum"]["status"] == "optimal"
    assert (out / "pareto.png").stat().st_size > 10_000
    assert len((out / "pareto.csv").read_text().splitlines()) == 5


def test_design_chart_point_is_the_reports_28_g_seat():
    """The report's design (Figs. 15a-15b): a 28 g seat (report's g = 32 ft/s²) at 11½ cps.

    Its method's point: peak = the strength, 28·32 ft/s² = 27.85 standard g; stroke = the
    elastic distortion x_d = F_d/k = 28 g_r/(2π·11.5)² (k = (2πf_n)²m) plus E/F_d, with E
    "about 900 ft-lb" in the report's text.  Tolerance 8 %: seatopt's Eq. 8b energy is
    13.5 % above 900 ft-lb (its A_s is 49.6 g, the report's 48 g; reports/naca1332), which
    moves the stroke by 6.5 %.  Its exact simulation: an elastic-plastic seat without
    hardening yields at its strength in a 33 g pulse, so the peak is the strength (1e-6).
    No design-chart point on a mass front.
    """
    from seatopt.problem import build_sizing, load_sizing

    problem = load_sizing("problems/min-peak-transport-80.toml")
    sizing = build_sizing(problem)
    ours, exact = pareto.design_chart_points(
        problem, sizing, pareto.front_spec(sizing, "stroke", "peak_g", 2)
    )
    g_r = 32 * 0.3048
    f_d = 28 * g_r * M
    x_d = 28 * g_r / (2 * math.pi * 11.5) ** 2
    assert ours["peak_g"] == pytest.approx(28 * g_r / G, rel=1e-9)
    assert ours["stroke_m"] == pytest.approx(x_d + 900 * 1.3558179483314004 / f_d, rel=0.08)
    assert exact["peak_g"] == pytest.approx(28 * g_r / G, rel=1e-6)
    assert exact["stroke_m"] > x_d
    import dataclasses

    from seatopt.sizing import MassModel

    priced = dataclasses.replace(sizing, mass_model=MassModel(base=1.0, per_strength=1e-4))
    mass_front = pareto.front_spec(priced, "stroke", "mass", 2)
    assert pareto.design_chart_points(problem, priced, mass_front) == []


def test_keep_better_ranks_unverified_solves_by_their_violation():
    """Of two solves of one point: a verified one wins by objective; of two unverified
    ones, the smaller exact violation wins whatever the objective (a smaller violation is
    nearer a design that holds), then the objective (violations within the solver's
    feasibility tolerance count as none); an unknown violation (a record of
    an older version) loses to a known one; a solve with no design never wins."""
    spec = pareto.FrontSpec("stroke", "mass", "mass", "stroke", ("longitudinal",), (0.3,))

    def pt(status, mass, violation=None):
        record = {} if violation is None else {"violation": violation}
        return {"status": status, "x": 0.3, "y": mass, "record": record}

    def kept(old, new):
        return pareto._keep_better(spec, old, new, "repair", None)["repair"]["kept"]

    assert kept(pt("unverified", 7.865, 2e-3), pt("unverified", 7.660, 1e-3))
    assert not kept(pt("unverified", 7.660, 1e-3), pt("unverified", 7.865, 2e-3))
    assert kept(pt("unverified", 7.865, 0.0), pt("unverified", 7.660, 0.0))
    # under the solver's feasibility tolerance a violation is rounding: the objective decides
    assert kept(pt("unverified", 7.865, 0.0), pt("unverified", 7.660, 1e-12))
    assert kept(pt("unverified", 7.0), pt("unverified", 7.9, 5e-2))
    assert kept(pt("unverified", 7.0, 0.0), pt("optimal", 7.9))
    assert not kept(pt("optimal", 7.0), pt("optimal", 7.9))
    assert not kept(pt("optimal", 7.9), pt("unverified", 7.0, 0.0))
    assert not kept(pt("unverified", 7.9, 1.0), {"status": "error", "x": None, "y": None})


def test_each_warm_point_is_checked_from_cold_and_the_better_kept(monkeypatch):
    """Fake solves of the closed-form front, except that a cold solve of point 2 finds a
    basin 1 % lower and a cold solve of point 1 one 1 % higher.  After the wave, each
    warm-started point (1-3) is solved once more from cold with all the starts: point 2
    keeps the cold answer (its start now "cold"), points 1 and 3 their warm ones; point
    0, cold already, is solved once.  With ``check=False`` no point is solved twice."""
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 4, 0.12, 0.36)
    calls = []

    def fake(point, starts, start=None):
        i = spec.limits.index(point.axes[0].stroke_limit)
        calls.append((i, start is None, starts))
        record = _fake_record(point)
        factor = {(1, True): 1.01, (2, True): 0.99}.get((i, start is None), 1.0)
        record["objective"]["value"] *= factor
        record["load_cases"][0]["peak_g"] *= factor
        return record

    monkeypatch.setattr(pareto, "solve_point", fake)
    front = pareto.pareto(sizing, spec, starts=3)
    assert sorted(calls) == sorted(
        [(0, True, 3), (1, False, 1), (2, False, 1), (3, False, 1)]
        + [(1, True, 3), (2, True, 3), (3, True, 3)]
    )
    p0, p1, p2, p3 = front.points
    assert "check" not in p0
    assert not p1["check"]["kept"] and p1["warm_start_from"] == 0
    assert p2["check"]["kept"] and p2["warm_start_from"] is None
    assert p2["y"] == pytest.approx(0.99 * _least_peak_g(spec.limits[2]), rel=1e-12)
    assert not p3["check"]["kept"] and p3["warm_start_from"] == 2
    calls.clear()
    front = pareto.pareto(sizing, spec, starts=3, check=False)
    assert len(calls) == 4 and not any("check" in p for p in front.points)


def test_keep_better_needs_the_gain_and_keeps_earlier_notes():
    """A check replaces a verified point only if lower by more than its gain (1e-6
    relative: round-off between two solves of one basin); the notes of earlier attempts
    (a repair) stay with whichever solve is kept."""
    spec = pareto.FrontSpec("stroke", "mass", "mass", "stroke", ("longitudinal",), (0.3,))

    def pt(mass, **notes):
        return {"status": "optimal", "x": 0.3, "y": mass, "record": {}, **notes}

    repair = {"from": 0, "objective": 7.2, "kept": False}
    close = pareto._keep_better(
        spec, pt(7.0, repair=repair), pt(7.0 * (1 - 1e-7)), "check", None, 1e-6
    )
    assert not close["check"]["kept"] and close["repair"] == repair
    far = pareto._keep_better(spec, pt(7.0, repair=repair), pt(6.9), "check", None, 1e-6)
    assert far["check"]["kept"] and far["y"] == 6.9 and far["repair"] == repair


class _Stub:
    """An executor and progress bar that only record what is submitted."""

    def __init__(self):
        self.submitted, self.total, self.note = [], 0, ""

    def submit(self, fn, *args):
        self.submitted.append(args)
        return object()


def test_checks_skip_points_solved_cold_and_repairs_wait_for_first_solves():
    """Which points a cold check takes: 2 only.  Point 0 was solved cold; point 1 too,
    though a kept repair has since given it a neighbour as its start (``solved_cold``
    stays with it); point 3 is checked already; point 4 is being solved.  While point
    4's first solve runs, no repair starts (its check and result could change the start
    a repair takes), although point 2 is worse than point 1."""
    sizing = _step_problem()
    spec = pareto.front_spec(sizing, "stroke", "peak_g", 5, 0.1, 0.4)
    design = {"vertical": {"crush_force": 1.0}}

    def pt(y, warm, **notes):
        record = {"design": design}
        return {
            "x": 0.1,
            "y": y,
            "status": "optimal",
            "warm_start_from": warm,
            "record": record,
            **notes,
        }

    points = {
        0: pt(20.0, None, solved_cold=True),
        1: pt(15.0, 0, solved_cold=True, repair={"from": 0, "objective": 15.0, "kept": True}),
        2: pt(15.5, 1),
        3: pt(14.0, 2, check={"from": None, "objective": 14.1, "kept": False}),
    }
    stub = _Stub()
    run = pareto._Sweep(stub, sizing, spec, 3, 1, True, points)
    running = object()
    run.running[running] = (4, 3, "point")
    assert run._checks({4}) == [2]
    run.fill(2, stub)  # one worker free: the check of point 2, then nothing
    assert [a[1] for a in stub.submitted] == [3] and stub.total == 0  # points only
    assert stub.note.startswith("+1 further solve")
    assert list(run.running.values())[-1] == (2, None, "check")
    points[2]["check"] = {"from": None, "objective": 15.6, "kept": False}
    run.running = {running: (4, 3, "point")}
    run.fill(2, stub)  # no check left to start, but point 4's first solve runs: wait
    assert list(run.running.values()) == [(4, 3, "point")]
    points[4] = pt(13.0, 3, check={"from": None, "objective": 13.0, "kept": False})
    run.running.clear()
    run.fill(2, stub)  # checks done, nothing running: point 2's repair from point 1
    assert list(run.running.values()) == [(2, 1, "repair")]
