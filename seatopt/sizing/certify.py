"""What a solve reports: its status, the exact figures, the NLP's own, the constraints that
bind and what relaxing each is worth, and, where no design meets the limits, why.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..physics.seats import ElasticPlastic
from .exact import FEASIBLE, Exact, Row, exact_row
from .model import Free, Sizing, SizingResult, design_values

__all__ = [
    "result",
    "failed",
    "unsolved",
    "diagnosis",
    "limit_unit",
    "starts_text",
    "worth_text",
    "INFEASIBLE",
    "MARGIN",
]

MARGIN = 1e-3
"""A screened design better than the answer by more than this (relative) makes it local."""

ELASTICITY = 1e-5
"""A constraint or bound binds where relaxing it by its own size would move the objective
by at least this fraction (|λ|·scale/|f|): below, IPOPT's multiplier is complementarity
round-off, not a price."""


def _message(status: str, cand: dict) -> str:
    said = cand.get("message", cand["stats"]["return_status"])
    if status == "unverified" and cand["violation"] > FEASIBLE:
        over = 100 * cand["violation"]
        return f"no design found meets every limit (the best exceeds one by {over:.3g} %); {said}"
    return said


def _beaten(problem: Sizing, free: list[Free], cand: dict, rows: list[Row]) -> Row | None:
    """The best screened design better than the answer by over :data:`MARGIN` that is
    feasible at its true worst start (re-simulated: the screen's sweep is coarse)."""
    for row in rows:
        if row.violation > FEASIBLE or row.objective >= cand["objective"] * (1 - MARGIN):
            break  # ranked: the rest is infeasible or no better
        again = exact_row(problem, free, row.s)
        if again is not None and again.violation <= FEASIBLE:
            if again.objective < cand["objective"] * (1 - MARGIN):
                return again
    return None


def _named(problem: Sizing, free: list[Free], row: Row) -> dict:
    values = design_values(problem, free, row.s)
    return {
        "objective": row.objective,
        "design": {a.name: {k: float(v) for k, v in values[a.name].items()} for a in problem.axes},
    }


def relative_gain(reference: float | None, value: float) -> float | None:
    """How far ``value`` is below ``reference``, relative; None where either is unknown (a
    broken seat's objective is infinite)."""
    if reference is None or not (math.isfinite(reference) and math.isfinite(value)):
        return None
    if reference == 0.0:
        return 0.0 if value == 0.0 else None
    return (reference - value) / abs(reference)


def _certificate(problem: Sizing, cand: dict, rows: list[Row]) -> dict:
    """What the answer was checked against: the screen's size, its best feasible design's
    objective and how far the answer is below it."""
    feasible = [r for r in rows if r.violation <= FEASIBLE]
    best = feasible[0].objective if feasible else None
    return {
        "screened": len(rows),
        "screened_feasible": len(feasible),
        "best_screened": best,
        "gain_over_screen": relative_gain(best, cand["objective"]),
        "verified": cand["verified"],
        "worst_starts": [
            {"peak": e.peak_start, "stroke": e.stroke_start} for e in cand["exact"]
        ],
    }


def failed(problem: Sizing, why: str, t_start: float) -> SizingResult:
    """The answer of a solve that found no design to report.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    why : str
        What went wrong, the result's message.
    t_start : float
        The solve's start, a :func:`time.perf_counter` time.

    Returns
    -------
    SizingResult
        Status ``failed``, no design and no load case figures.
    """
    return SizingResult(
        status="failed",
        success=False,
        message=why,
        verified=False,
        objective=None,
        design={},
        load_cases=[],
        solve_time_s=time.perf_counter() - t_start,
    )


def result(
    problem: Sizing,
    free: list[Free],
    cand: dict,
    rows: list[Row],
    t_start: float,
    starts: int,
    why: dict | None = None,
) -> SizingResult:
    """The answer from the best candidate, certified against the screen (``rows``).

    ``optimal``: verified by the exact simulator, a local solve's answer or a vertex
    optimum (:mod:`.corner`), and no screened design, itself exact at its worst start,
    better by more than :data:`MARGIN`; ``local``: verified, but such a
    design exists (``better`` names it), or the answer is itself a screened design, not
    a local solve's; ``infeasible``: no design meets the limits and IPOPT or the physical
    limit (:func:`diagnosis`) says none can; ``unverified`` otherwise.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of s.
    cand : dict
        The best candidate (:func:`seatopt.sizing.local.candidate`, or :func:`unsolved`).
    rows : list of Row
        The screened designs, ranked best first.
    t_start : float
        The solve's start, a :func:`time.perf_counter` time.
    starts : int
        The number of local solves started.
    why : dict or None
        The :func:`diagnosis` of an infeasible answer, if already made.

    Returns
    -------
    SizingResult
        The status, the design (SI), the exact figures of every load case, the NLP's own
        figures, the binding constraints with their prices (:func:`_active`), the
        diagnosis, a better screened design if any, and the certificate.
    """
    exact, values = cand["exact"], cand["values"]
    status = "optimal" if cand["verified"] else "unverified"
    beaten = _beaten(problem, free, cand, rows) if cand["verified"] else None
    local_answer = cand["nlp"] is not None or cand.get("kkt", False)
    if cand["verified"] and (beaten is not None or not local_answer):
        status = "local"
    if cand["violation"] > FEASIBLE:
        why = why or diagnosis(problem, exact)
        ipopt_says = cand["stats"]["return_status"] in INFEASIBLE
        ipopt_says = ipopt_says or cand.get("infeasible_detected", False)
        if ipopt_says or why["no_seat_can"]:
            status = "infeasible"
    unit = "g" if problem.objective == "peak_g" else "kg"
    cases = []
    for case, e in zip(problem.load_cases, exact, strict=True):
        cases.append(
            {
                "name": case.name,
                "axis": case.axis,
                "peak_g": e.peak / problem.g,
                "max_stroke_m": e.stroke,
                "post_elastic_energy_J": e.post_elastic,
                "worst_secondary_start_s": e.peak_start if case.worst else None,
                "worst_stroke_start_s": e.stroke_start if case.worst else None,
                "broke": e.broke,
                "dri": e.dri if problem.axis(case.axis).dri_limit is not None else None,
            }
        )
    design = {a.name: {k: float(v) for k, v in values[a.name].items()} for a in problem.axes}
    for a in problem.axes:
        seat = a.seat(values[a.name], problem.mass, 1e-4)
        design[a.name].update(stiffness=float(seat.stiffness))
        if not isinstance(seat, ElasticPlastic):
            continue  # the only law with a plateau or a strength family
        if "plateau" in design[a.name]:  # as the seat holds it (an NLP's round-off clipped)
            assert seat.plateau is not None  # the law sets it to the strength if not given
            design[a.name]["plateau"] = float(seat.plateau)
        if a.family is not None:
            design[a.name].update(strength=float(seat.strength))
    return SizingResult(
        status=status,
        success=status == "optimal",
        verified=cand["verified"],
        message=_message(status, cand),
        x=cand["s"],
        fun=cand["objective"],
        objective={"name": problem.objective, "value": cand["objective"], "unit": unit},
        design=design,
        load_cases=cases,
        nlp=None
        if cand["nlp"] is None
        else {
            "objective": cand["stats"]["f"] * (10.0 if problem.objective == "peak_g" else 1.0),
            "peak_g": cand["nlp_peak"] / problem.g,
            "max_stroke_m": cand["nlp_stroke"],
            "iterations": cand["stats"]["iter_count"],
        },
        active=cand.get("active") or ([] if cand["nlp"] is None else _active(problem, free, cand)),
        violation=cand["violation"],
        diagnosis=why,
        better=None if beaten is None else _named(problem, free, beaten),
        certificate=_certificate(problem, cand, rows),
        starts=starts,
        solve_time_s=time.perf_counter() - t_start,
    )


INFEASIBLE = ("Infeasible_Problem_Detected", "Restoration_Failed")


def diagnosis(problem: Sizing, exact: list[Exact]) -> dict:
    """What the best design found violates (exact figures, by how much) and whether any
    seat at all could meet each tolerance with its stroke: the limiting-performance bound
    (:func:`seatopt.bounds.check_feasible`, a lower bound valid for every seat, passive or
    active) of each load case whose axis has a peak tolerance.  For a pulse family the
    bound is taken at the pulse's own secondary timing: one member that no seat survives
    is enough to prove the family impossible.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    exact : list of Exact
        The best design's exact runs, one per load case.

    Returns
    -------
    dict
        ``violated``: the limits exceeded, each with its load case, axis, value, limit,
        excess and unit (m, g or none); ``physical_limit``: per load case with a peak
        tolerance, whether no seat can meet it (``no_seat_can``), the least peak (g) and
        stroke (m) and the verdict's text; ``no_seat_can``: whether any load case is
        impossible.
    """
    from ..bounds import check_feasible

    violated, limits = [], []
    for case, e in zip(problem.load_cases, exact, strict=True):
        axis = problem.axis(case.axis)
        where = {"load_case": case.name, "axis": axis.name}
        if e.stroke > axis.stroke_limit:
            violated.append(
                {"constraint": "stroke", **where, "value": e.stroke, "limit": axis.stroke_limit,
                 "excess": e.stroke - axis.stroke_limit, "unit": "m"}
            )  # fmt: skip
        if axis.peak_limit is not None and e.peak > axis.peak_limit:
            violated.append(
                {"constraint": "peak limit", **where, "value": e.peak / problem.g,
                 "limit": axis.peak_limit / problem.g,
                 "excess": (e.peak - axis.peak_limit) / problem.g, "unit": "g"}
            )  # fmt: skip
        if axis.dri_limit is not None and e.dri > axis.dri_limit:
            violated.append(
                {"constraint": "DRI", **where, "value": e.dri, "limit": axis.dri_limit,
                 "excess": e.dri - axis.dri_limit, "unit": None}
            )  # fmt: skip
        for kind, hit in (("no break", e.broke), ("no bottoming", e.bottomed)):
            if hit:
                violated.append({"constraint": kind, **where, "unit": None})
        if axis.peak_limit is not None:
            verdict = check_feasible(
                case.pulse,
                axis.stroke_limit,
                axis.peak_limit / problem.g,
                g=problem.g,
                mass=problem.mass,
                weight=case.weight,
                v0=case.v0,
            )
            limits.append(
                {**where, "no_seat_can": not verdict.feasible,
                 "least_peak_g": verdict.least_peak_g, "least_stroke_m": verdict.least_stroke,
                 "text": str(verdict)}
            )  # fmt: skip
    return {
        "violated": violated,
        "physical_limit": limits,
        "no_seat_can": any(x["no_seat_can"] for x in limits),
    }


_SI_UNIT = {"natural_frequency": "Hz", "soft_frequency": "Hz", "break_stroke": "m", "stroke": "m"}
"""The SI unit of a bounded design variable (a force's is N)."""


def limit_unit(active: dict) -> str:
    """The SI unit of an active row's limit, the unit of its d objective / d limit.

    Parameters
    ----------
    active : dict
        A row of ``SizingResult.active``.

    Returns
    -------
    str
        ``m`` (a stroke, or a length bound), ``m/s^2`` (a peak limit), ``DRI``, ``Hz`` or
        ``N`` (a frequency's or a force's bound).
    """
    if active["constraint"].startswith("bound"):
        return _SI_UNIT.get(active["per"], "N")
    return active["per"]


def starts_text(case: dict) -> str:
    """A load case's worst secondary starts as text: one time where the peak's and the
    stroke's agree (to 0.05 ms), else both, named (the peak of a seat that holds its
    strength is flat over the starts, so its start says little where the stroke binds).

    Parameters
    ----------
    case : dict
        A row of ``SizingResult.load_cases``.

    Returns
    -------
    str
        The start(s) in ms; empty for a load case with a fixed timing.
    """
    peak, stroke = case["worst_secondary_start_s"], case.get("worst_stroke_start_s")
    if peak is None:
        return ""
    if stroke is None or abs(stroke - peak) < 5e-5:
        return f"{peak * 1e3:.1f} ms"
    return f"{peak * 1e3:.1f} ms (peak), {stroke * 1e3:.1f} ms (stroke)"


def worth_text(active: dict) -> str:
    """What relaxing an active constraint or bound is worth, as text: the objective's
    change per unit the limit is relaxed by, so that a gain reads negative whichever way
    the limit moves (a bound at its min is relaxed downward).

    Parameters
    ----------
    active : dict
        A row of ``SizingResult.active``.

    Returns
    -------
    str
        The change per inch more stroke, per g more peak, per unit more DRI, or per unit
        a design variable's bound is relaxed (an inch of a length, a hertz, a newton).
    """
    unit = active["unit"]
    if active["constraint"].startswith("bound"):
        per = limit_unit(active)
        per, size = ("inch", 0.0254) if per == "m" else (per, 1.0)
        lower = active["constraint"].endswith("at its min")
        change = active["d_objective_d_limit"] * size * (-1.0 if lower else 1.0)
        return f"{change:+.4g} {unit} per {per} {'lower' if lower else 'higher'}"
    if active["per"] == "m":
        return f"{active['d_objective_per_inch']:+.4g} {unit} per inch more"
    if active["per"] == "DRI":
        return f"{active['d_objective_d_limit']:+.4g} {unit} per unit more DRI"
    return f"{active['d_objective_per_g']:+.4g} {unit} per g more"


def _active(problem: Sizing, free: list[Free], cand: dict) -> list[dict]:
    """The constraints and bounds that bind, and what relaxing each is worth.

    IPOPT's multiplier λ of a constraint g ≤ u is −∂f*/∂u.  Every group here is scaled so
    that u is the limit divided by itself (x/S ≤ 1, A/A_lim ≤ 1), so ∂f*/∂S = −λ·c/S with c
    the objective's scale (10 g for the peak, 1 kg for the mass).  A design variable's
    bound on s ∈ [0, 1] has ∂f*/∂(bound) = −λ·c/(max − min) in the parameter's unit.  Only
    those with |λ|·c/|f| ≥ :data:`ELASTICITY` are listed.
    """
    lam = cand["stats"]["lam_g"]
    scale = 10.0 if problem.objective == "peak_g" else 1.0
    unit = "g" if problem.objective == "peak_g" else "kg"
    floor = ELASTICITY * max(abs(cand["objective"]), 1e-12) / scale
    totals: dict[tuple, float] = {}
    for tag, lo, hi in cand["nlp"].groups:
        totals[tag] = totals.get(tag, 0.0) + float(np.sum(lam[lo:hi]))
    out = []
    for (kind, axis_name), lam_sum in totals.items():
        if abs(lam_sum) < floor or kind in ("peak", "plateau ≤ strength"):
            continue  # the epigraph's own multiplier is 1; the ordering is not a limit
        axis = problem.axis(axis_name)
        # (the limit the group is scaled by, the unit of d limit, per-unit extra)
        limit, per, extra = {
            "DRI": (axis.dri_limit, "DRI", None),
            "peak limit": (axis.peak_limit, "m/s^2", ("d_objective_per_g", problem.g)),
        }.get(kind, (axis.stroke_limit, "m", ("d_objective_per_inch", 0.0254)))
        assert limit is not None  # a group exists only for a limit the axis has
        per_si = -lam_sum * scale / limit
        row = {
            "constraint": kind,
            "axis": axis_name,
            "multiplier": lam_sum,
            "d_objective_d_limit": per_si,
            "per": per,
            "unit": unit,
        }
        if extra is not None:
            row[extra[0]] = per_si * extra[1]
        out.append(row)
    lam_x = cand["stats"].get("lam_x", np.zeros(0))
    for f, lam_i, s_i in zip(free, lam_x, cand["s"], strict=False):
        if abs(lam_i) < floor:
            continue
        side = "max" if s_i > 0.5 else "min"
        span = f.var.hi - f.var.lo
        out.append(
            {
                "constraint": f"bound: {f.name} at its {side}",
                "axis": f.axis,
                "multiplier": float(lam_i),
                "d_objective_d_limit": -float(lam_i) * scale / span,
                "per": f.name,
                "value": f.var.hi if side == "max" else f.var.lo,
                "unit": unit,
            }
        )
    return out


def unsolved(problem: Sizing, free: list[Free], row, why: str) -> dict:
    """A candidate from an exactly simulated design that no NLP was solved for.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of s.
    row : Row
        The design with its exact runs, objective and violation
        (:func:`seatopt.sizing.exact.exact_row`).
    why : str
        Why no NLP was solved, the candidate's return status.

    Returns
    -------
    dict
        A candidate as :func:`seatopt.sizing.local.candidate` makes one, unverified,
        without NLP (``nlp`` None, its figures NaN).
    """
    violation, objective, s, exact = row.violation, row.objective, row.s, row.exact
    stats = {"return_status": why, "iter_count": 0, "f": math.nan, "lam_g": np.zeros(0)}
    stats["lam_x"] = np.zeros(0)
    return dict(
        s=s,
        values=design_values(problem, free, s),
        exact=exact,
        stats=stats,
        nlp=None,
        nlp_stroke=math.nan,
        nlp_peak=math.nan,
        objective=objective,
        violation=violation,
        verified=False,
    )
