"""A short exact descent from the best screened designs, all at once on the batch simulator.

A screened design is a random point of the box: its objective says little about the basin
it lies in, since the optimum usually sits on the edge of the feasible set (the least force
that fits the stroke), which random points rarely touch.  Each of the best
:data:`COUNT` screened designs is therefore moved by a compass search on the exact figures:
each round tries a step of its current size along ± every free parameter, and (with two
or more) a pattern move (Hooke and Jeeves) along the displacement of its last two moves,
keeps the best move that improves the ranking (feasible with a lower objective, or less
violation), and halves the step where none does; every candidate's trial designs go
through the batch simulator together, and the worse half stops after the rounds of
:data:`HALVING`.  The pattern move follows a ridge that no single parameter does: where
the least mass needs the strength, the natural frequency and the break stroke to move
together along the edge of the feasible set, the coordinate moves alone zig-zag and their
steps halve away.  The descended designs rank the basins; the NLP finishes each.

The screen and the descent read a worst-timing case's figures off a sweep of the
secondary's start (:data:`seatopt.sizing.screen.SCREEN_STEP`), so a descended design on
the edge of the feasible set may exceed a limit at its true worst start.
:func:`repair` moves it back, along the segment to the nearest design that holds at its
true worst start, by bisection on the exact figures.
"""

from __future__ import annotations

import numpy as np

from .exact import FEASIBLE, Row, exact_row
from .model import Free, Sizing
from .screen import evaluate

__all__ = ["along", "descend", "repair", "toward", "COUNT", "ROUNDS", "HALVING"]

COUNT = 12  # screened designs descended
ROUNDS = 24  # compass rounds: moves and halvings of a step of 1/8 of the box, to 1/2^15
HALVING = (6, 12)
"""Rounds after which the worse half of the candidates, by their descended ranking so far,
stops descending (successive halving): only the best few distinct descended designs start
local solves.  Over the randomized suite's 60 problems (every axis) this cuts the
descent's time by two fifths, and the best descended design moves by at most 4e-5
(relative) where any is feasible, a fortieth of the 0.1 % margin of the claim optimal."""
_FIRST_STEP = 0.125
_LAST_STEP = 2.0**-15


def descend(problem: Sizing, free: list[Free], rows: list[Row]) -> list[Row]:
    """The best :data:`COUNT` rows descended (see the module docstring), with every other
    row, ranked again.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    rows : list of Row
        The screened designs, ranked (best first, :attr:`Row.key`).

    Returns
    -------
    list of Row
        The descended designs and the rest of ``rows``, ranked again.
    """
    if not rows or not free:
        return rows
    current = list(rows[:COUNT])
    before = [r.s for r in current]  # each candidate's design two moves back
    last = [r.s for r in current]  # and one move back
    steps = np.full(len(current), _FIRST_STEP)
    n = len(free)
    moves = np.vstack([np.eye(n), -np.eye(n)])
    alive = list(range(len(current)))
    for round_ in range(ROUNDS):
        if round_ in HALVING:
            alive = sorted(alive, key=lambda i: current[i].key)[: max(len(alive) // 2, 1)]
        active = [i for i in sorted(alive) if steps[i] > _LAST_STEP]
        if not active:
            break
        blocks = [_trials(current[i].s, steps[i] * moves, before[i]) for i in active]
        tried = evaluate(problem, free, np.vstack(blocks))
        by_point = {tuple(r.s): r for r in tried}
        for block, i in zip(blocks, active, strict=True):
            options = [by_point[tuple(p)] for p in block if tuple(p) in by_point]
            best = min(options, key=lambda r: r.key, default=None)
            if best is not None and best.key < current[i].key:
                before[i], last[i] = last[i], current[i].s
                current[i] = best
            else:
                steps[i] /= 2.0
    out = current + list(rows[COUNT:])
    out.sort(key=lambda r: r.key)
    return out


def _trials(s: np.ndarray, moves: np.ndarray, before: np.ndarray) -> np.ndarray:
    """A candidate's trial designs: ``s`` moved by each of ``moves``, and the pattern
    move s + (s − ``before``) where the last two moves went somewhere and there are two
    parameters or more (along one, the moves themselves follow the line), clipped to the
    box."""
    pattern = s + (s - before)
    if s.size < 2 or np.allclose(pattern, s):
        return np.clip(s + moves, 0.0, 1.0)
    return np.clip(np.vstack([s + moves, pattern[None, :]]), 0.0, 1.0)


REPAIR_STEPS = 12  # bisections of the segment: 1/4096 of it


def repair(problem: Sizing, free: list[Free], candidate: Row, rows: list[Row]) -> Row | None:
    """``candidate`` as it is if it holds at its true worst start (exact figures), else the
    design nearest to it on the segment to the nearest screened design that holds there
    (bisection to 1/2^:data:`REPAIR_STEPS` of the segment).

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    candidate : Row
        The design to repair (figures possibly from the screen's sweep of starts).
    rows : list of Row
        The screened designs; the anchors are those feasible with more than 1 % slack,
        the eight nearest to ``candidate`` (largest coordinate) tried in turn.

    Returns
    -------
    Row or None
        The repaired design, exact at its true worst start; None if neither the candidate
        nor any segment to an anchor gives a design that holds.
    """
    exact = exact_row(problem, free, candidate.s)
    if exact is None:
        return None
    if exact.violation <= FEASIBLE:
        return exact
    roomy = [r for r in rows if r.violation <= FEASIBLE and r.excess < -1e-2]
    roomy.sort(key=lambda r: float(np.max(np.abs(r.s - candidate.s))))
    for anchor in roomy[:8]:
        inside = toward(problem, free, anchor.s, candidate.s)
        if inside is not None:
            return inside
    return None


def along(problem: Sizing, free: list[Free], s: np.ndarray, d: np.ndarray, reach: float = 0.1):
    """The design nearest to ``s`` on the ray s + t·d (t ≤ ``reach``, clipped to the box)
    that holds at its true worst start: steps doubling from reach/1024 until one holds,
    then bisection between it and the last that did not.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    s : numpy.ndarray
        The scaled design to start from.
    d : numpy.ndarray
        The direction, in the scaled box.
    reach : float
        The largest step t along ``d``.

    Returns
    -------
    Row or None
        The nearest design that holds; None if none within reach, or ``s`` sits on the
        box's edge in direction ``d``.
    """
    lo, t = 0.0, reach / 1024
    while t <= reach * (1 + 1e-12):
        trial = np.clip(s + t * d, 0.0, 1.0)
        if np.allclose(trial, s):
            return None  # on the box's edge in this direction
        if _holds(exact_row(problem, free, trial)):
            return toward(problem, free, trial, np.clip(s + lo * d, 0.0, 1.0))
        lo, t = t, 2 * t
    return None


def _holds(row) -> bool:
    return row is not None and row.violation <= FEASIBLE


def toward(problem: Sizing, free: list[Free], inside: np.ndarray, target: np.ndarray):
    """The design nearest to ``target`` on the segment from ``inside`` (scaled designs)
    that holds at its true worst start, by bisection to 1/2^:data:`REPAIR_STEPS` of the
    segment.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        Its free parameters (:func:`seatopt.sizing.model.free_variables`).
    inside : numpy.ndarray
        A scaled design that holds.
    target : numpy.ndarray
        The scaled design to approach.

    Returns
    -------
    Row or None
        The design that holds nearest to ``target``; None if ``inside`` itself does not
        hold.
    """
    best = exact_row(problem, free, inside)
    if best is None or best.violation > FEASIBLE:
        return None
    lo, hi = 0.0, 1.0
    for _ in range(REPAIR_STEPS):
        mid = 0.5 * (lo + hi)
        trial = exact_row(problem, free, inside + mid * (target - inside))
        if trial is not None and trial.violation <= FEASIBLE:
            lo, best = mid, trial
        else:
            hi = mid
    return best
