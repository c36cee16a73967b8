"""A vertex certificate: an optimum on the box's bounds with every limit slack, proved by
the exact simulator alone.

Where the best descended design meets every limit with room to spare, the limits are
inactive near it and the problem is, locally, the objective over the box.  Each free
parameter then either sits on a bound with the objective rising into the box, or does not
move the objective at all.  That is the first-order optimality (KKT) condition of the box
problem with nonzero bound multipliers, and the design is a strict local minimum in the
parameters that move the objective: nothing is left for the NLP to do.  The derivatives
are one-sided exact differences (no smoothing), a step of :data:`STEP` of the scaled box
into it; a parameter counts as not moving the objective only if both neighbours give the
same objective to :data:`FLAT`.
"""

from __future__ import annotations

from .exact import FEASIBLE, Row, exact_row
from .model import Free, Sizing

__all__ = ["corner_optimum"]

SLACK = 1e-3
"""The least relative slack every limit must have (the limits then stay inactive over the
differences' steps)."""

STEP = 1e-4
"""The difference step, a fraction of each parameter's range."""

FLAT = 1e-12
"""Relative change of the objective below which a parameter does not move it."""

RISE = 1e-9
"""Relative rise of the objective into the box above which a bound binds (the exact
figures' own accuracy is about 1e-10)."""


def corner_optimum(problem: Sizing, free: list[Free], start: Row) -> dict | None:
    """The candidate answer at ``start`` if it is a vertex optimum (see the module), with
    the price of each binding bound in ``active``.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    start : Row
        The best descended design.

    Returns
    -------
    dict or None
        ``{"s", "row", "active"}``: the scaled design, its exact :class:`Row` and one
        ``active`` entry per binding bound with d(objective)/d(bound) and the NLP-scaled
        multiplier; None unless every limit has :data:`SLACK` and the objective rises into
        the box along every parameter that moves it.
    """
    here = exact_row(problem, free, start.s)
    if here is None or here.violation > FEASIBLE or here.excess > -SLACK:
        return None
    scale = max(abs(here.objective), 1e-12)
    active = []
    for i, f in enumerate(free):
        slope = _inward_slope(problem, free, here, i)
        if slope is None:
            return None
        side, rise = slope
        if side is None:
            continue  # the objective does not depend on this parameter here
        if rise <= RISE * scale:
            return None  # interior, or a bound the objective does not push against
        active.append(_bound_row(problem, f, side, rise))
    return {"s": here.s, "row": here, "active": active}


def _inward_slope(problem, free, here: Row, i: int) -> tuple[str | None, float] | None:
    """(the bound parameter i sits on or None if the objective is flat in it, the
    objective's rise over one step into the box); None where neither holds or a
    neighbour cannot be simulated."""
    s = here.s
    lo, hi = s[i] <= 0.0, s[i] >= 1.0
    steps = [STEP] if lo else ([-STEP] if hi else [STEP, -STEP])
    rises = []
    for h in steps:
        trial = s.copy()
        trial[i] = min(max(trial[i] + h, 0.0), 1.0)
        other = exact_row(problem, free, trial)
        if other is None or other.violation > FEASIBLE:
            return None
        rises.append(other.objective - here.objective)
    scale = max(abs(here.objective), 1e-12)
    if all(abs(r) <= FLAT * scale for r in rises):
        return None, 0.0
    if not (lo or hi):
        return None
    return ("min" if lo else "max"), rises[0]


def _bound_row(problem: Sizing, f: Free, side: str, rise: float) -> dict:
    """An ``active`` row for a binding bound: d(objective)/d(bound) in the parameter's
    unit (raising a lower bound costs the rise, raising an upper bound gains it), and the
    multiplier in the NLP's scaling (see :func:`seatopt.sizing.certify._active`)."""
    span = f.var.hi - f.var.lo
    per_unit = rise / (STEP * span) * (1.0 if side == "min" else -1.0)
    scale = 10.0 if problem.objective == "peak_g" else 1.0
    return {
        "constraint": f"bound: {f.name} at its {side}",
        "axis": f.axis,
        "multiplier": float(-per_unit * span / scale),
        "d_objective_d_limit": float(per_unit),
        "per": f.name,
        "value": f.var.hi if side == "max" else f.var.lo,
        "unit": "g" if problem.objective == "peak_g" else "kg",
    }
