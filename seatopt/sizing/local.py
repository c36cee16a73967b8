"""A local solve from one start: the NLP, then the exact check of its answer at the true
worst secondary start; a timing the NLP has not seen is added (exchange), a window the exact
run cuts differently is rebuilt, a mesh too coarse is refined and a limit the exact run
exceeds is backed off, round after round until the answer verifies.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .exact import (
    FEASIBLE,
    Exact,
    Window,
    exact_case,
    objective_value,
    same_maximum,
    same_start,
    violation,
)
from .ipopt import CONVERGED, NARROW_ITER, Work
from .model import Free, Sizing, admissible, design_values, scaled
from .nlp import NLP
from .scenario import Scen, cuts_differ, scenarios

__all__ = ["from_start", "candidate", "better"]


TRUST = 0.1
"""Half-width (scaled) of the box a round's NLP may move its design in, about the round's
start: the start comes from the exact descent, which has already chosen the basin, and the
smooth model's first round would otherwise leave a narrow basin for a broad one (a round
that ends on the box's edge starts the next from there)."""


def from_start(
    problem: Sizing,
    free: list[Free],
    s0: np.ndarray,
    exact0: list[Exact],
    max_rounds: int = 6,
    verbose: bool = False,
    work: Work | None = None,
    cut: bool = False,
) -> dict | None:
    """One start: solve, verify, exchange timings and back off until verified.

    With ``cut`` the windows are cut at unloadings from the first round on (else from
    the first round that fails to verify on a run that unloads, see
    :func:`seatopt.sizing.exact.run_windows`).  No round starts, and IPOPT stops, once
    ``work`` is spent; the best candidate so far is kept.  Each round's design stays
    within :data:`TRUST` of the round's start.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of s.
    s0 : ndarray
        The start, a scaled design in [0, 1] for each free parameter.
    exact0 : list of Exact
        The start's exact runs, one per load case.
    max_rounds : int
        The most rounds of solve and verify.
    verbose : bool
        Whether to print a line per round.
    work : Work, optional
        The IPOPT work budget the rounds share (see
        :data:`seatopt.sizing.pipeline.WORK_BUDGET`); None for no limit.
    cut : bool
        Whether to cut the runs' windows at unloadings from the first round on.

    Returns
    -------
    dict or None
        The best round's candidate (:func:`candidate`; under ``"near"`` a converged
        optimum a sliver over a limit, if another round found one; under ``"held"`` the
        lowest round that holds at its true worst start, converged or not, or None), or
        None if no round ran.
    """
    backoff: dict = {}
    extra: list = []
    scens = scenarios(problem, exact0, cut=cut)
    if not cut and cuts_differ(exact0, scens):
        # the start's own run unloads before its largest stroke, which the memoryless law
        # of one window cannot follow: cut there from the first round
        cut, scens = True, scenarios(problem, exact0, cut=True)
    best = near = held = None
    method = problem.method
    nlp = w = None
    work = Work() if work is None else work
    for _ in range(max_rounds):
        if work.spent():
            break
        if nlp is not None and w is not None:
            # Only a limit moved: the same NLP, from its own last solution.
            nlp.set_backoff(backoff)
            w, stats = nlp.solve(w)
        else:
            box = (np.asarray(s0) - TRUST, np.asarray(s0) + TRUST)
            nlp = NLP(replace(problem, method=method), free, scens, backoff, None, box)
            nlp.work = work
            w, stats = nlp.solve(nlp.guess(s0))
        cand = candidate(problem, free, nlp, w, stats)
        if not cand["verified"] and nlp.defers_narrow and stats["return_status"] in CONVERGED:
            fine = nlp.narrow(w, NARROW_ITER)  # the wide band's own error may be what failed
            if fine is not None:
                w, stats = fine
                cand = candidate(problem, free, nlp, w, stats)
        s, exact = cand["s"], cand["exact"]
        if verbose:
            print(
                f"  round: objective {cand['objective']:.5g}, violation "
                f"{cand['violation']:.2e}, verified {cand['verified']}, "
                f"{stats['return_status']}, {stats['iter_count']} it, "
                f"{len(scens)} scenarios × {method.intervals} intervals"
            )
        if best is None or better(cand, best):
            best = cand
        if near_optimum(cand) and (near is None or cand["objective"] < near["objective"]):
            near = cand
        lower = held is None or cand["objective"] < held["objective"]
        if cand["violation"] <= FEASIBLE and lower:
            held = cand
        short = _horizon_short(scens, exact)
        if cand["verified"] and not short:
            if not trust_edge(cand["s"], s0):
                break  # the exact figures at the true worst starts hold and agree with the NLP's
            # verified, but stopped on the trust region's edge inside the box: the optimum
            # lies beyond it, and the next round starts from there
            scens = scenarios(problem, exact, extra, cut)
            s0, nlp, w = s, None, None
            continue
        if stats["return_status"] not in CONVERGED and not short:
            break  # neither a new timing nor a back-off helps a problem IPOPT cannot solve
        changed = _exchange(problem, scens, exact, extra)
        changed = changed or _windows_moved(scens, exact, nlp.starts(w))
        if not (cut or cand["verified"]) and cuts_differ(exact, scens):
            cut = changed = True  # the memoryless law misread an unloading: cut there
        if not (short or changed):
            # With every worst timing seen and the horizon long enough, a disagreement of
            # the NLP with the exact run is the discretisation's (refine the mesh, up to
            # 4 times) or else the smooth model's error (back off the exceeded limit).
            # A bottoming exact run disagrees by its impact, and a breaking one by its
            # end, which no finer mesh of the smooth model resolves: the limit is backed
            # off first.
            bottomed = any(e.bottomed or e.broke for e in exact)
            finest = method.intervals >= 4 * problem.method.intervals
            if not (bottomed or finest or _figures_agree(cand)):
                method, changed = replace(method, intervals=2 * method.intervals), True
            elif _back_off(problem, exact, backoff):
                continue  # keep nlp and w: only the limits move
        if not (changed or short):
            break
        scens = scenarios(problem, exact, extra, cut)
        s0, nlp, w = s, None, None
    if problem.polish and best is not None and best["verified"]:
        for _ in range(2):
            best = _polished(problem, free, best, verbose)
    if best is not None:
        best = {**best, "held": held}  # perhaps from a round IPOPT did not finish
    if best is not None and near is not None and near is not best:
        best = {**best, "near": near}  # a round's optimum in another basin, a sliver over
    return best


NEAR = 5e-3
"""The largest excess over a limit (a fraction of it) of a converged NLP optimum's exact run
that counts as the smooth model's error near a kink (the 0.5 % by which NLP and exact
peaks may differ in a verified answer), not a wrong basin: such an optimum can be
repaired (see :func:`seatopt.sizing.pipeline.solve`)."""


def near_optimum(cand: dict) -> bool:
    """Whether a round's answer is a converged optimum a sliver over a limit."""
    converged = cand["stats"]["return_status"] in CONVERGED
    return converged and not cand["verified"] and FEASIBLE < cand["violation"] <= NEAR


def trust_edge(s: np.ndarray, s0: np.ndarray) -> bool:
    """Whether design ``s`` lies on the edge of the trust region about ``s0`` (half-width
    :data:`TRUST`) where that edge is inside the box, not on its bounds."""
    lo, hi = np.asarray(s0) - TRUST, np.asarray(s0) + TRUST
    s = np.asarray(s)
    at_lo = (lo > 0.0) & (s <= lo + 1e-7)
    at_hi = (hi < 1.0) & (s >= hi - 1e-7)
    return bool(np.any(at_lo | at_hi))


def candidate(problem: Sizing, free: list[Free], nlp: NLP, w: np.ndarray, stats: dict) -> dict:
    """An NLP solution with its exact runs, figures, objective, violation and verdict.

    The solution's design, clipped to its bounds and made admissible, is simulated
    exactly on every load case at its worst secondary start; it is verified when it
    meets every limit and agrees with the NLP's own figures (0.5 % in peak, 1 mm in
    stroke, 1 % in DRI) on every load case.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of s.
    nlp : NLP
        The NLP solved.
    w : ndarray
        Its solution.
    stats : dict
        IPOPT's statistics of the solve (:meth:`NLP.solve`).

    Returns
    -------
    dict
        ``s`` and ``values`` (the design), ``exact`` (its runs), ``stats``, ``nlp``,
        ``w``, the NLP's figures ``nlp_stroke`` (m), ``nlp_peak`` (m/s²) and
        ``nlp_cases``, the exact ``objective`` and ``violation``, and ``verified``.
    """
    values = admissible(problem, design_values(problem, free, np.clip(w[: len(free)], 0, 1)))
    s = scaled(free, values)
    exact = [exact_case(problem, values, c) for c in problem.load_cases]
    nlp_cases = nlp.figures(w)
    cand = dict(
        s=s,
        values=values,
        exact=exact,
        stats=stats,
        nlp=nlp,
        w=w,
        nlp_stroke=max(v[0] for v in nlp_cases.values()),
        nlp_peak=max(v[1] for v in nlp_cases.values()),
        nlp_cases=nlp_cases,
        objective=objective_value(problem, values, exact),
        violation=violation(problem, exact),
    )
    cand["verified"] = _agrees(problem, cand)
    return cand


def _polished(problem: Sizing, free: list[Free], best: dict, verbose: bool):
    """One more solve of ``best``'s NLP with the mesh's knots at the kinks of ``best``'s own
    exact runs, not those of the round's start design: the NLP's optimum then converges
    to the exact one at the collocation's order (otherwise it stalls at the knots'
    offset, about 2e-5 relative on the known-optimum test), with a limit the exact run
    exceeds backed off as in :func:`from_start`.  Kept if verified and no worse.  Costs
    one to three warm NLP solves (``Sizing.polish``, off by default)."""
    old = best["nlp"]
    scens = [
        replace(sc, knots=best["exact"][sc.case].runs.kinks(sc.start)) for sc in old.scens
    ]
    backoff, options, box = old.args
    backoff = dict(backoff)
    nlp = NLP(old.problem, free, scens, backoff, options, box)
    w = nlp.guess(best["s"])
    for _ in range(3):  # the exact run may exceed a limit by the finer error: back off
        w, stats = nlp.solve(w)
        cand = candidate(problem, free, nlp, w, stats)
        if cand["verified"] or not _back_off(problem, cand["exact"], backoff):
            break
        nlp.set_backoff(backoff)
    if verbose:
        print(
            f"  polish: objective {cand['objective']:.9g} (was {best['objective']:.9g}), "
            f"verified {cand['verified']}, violation {cand['violation']:.2e}, NLP stroke "
            f"{cand['nlp_stroke']:.6f} exact {max(e.stroke for e in cand['exact']):.6f}"
        )
    keep = cand["verified"] and cand["objective"] <= best["objective"] * (1 + 1e-9)
    return cand if keep else best


def _horizon_short(scens: list[Scen], exact: list[Exact]) -> bool:
    """Whether a run's last window's exact largest stroke comes after (or near) the end
    of its transcription (the others end where the next starts)."""
    for sc in scens:
        w = _window_of(sc, exact, _CUT_MOVE)  # a cut moves with the design
        last = w is not None and math.isinf(w.t_next)  # the run's last window
        if w is not None and last and w.t_top > sc.t0 + 0.9 * (sc.t_end - sc.t0):
            return True
    return False


def _window_of(sc: Scen, exact: list[Exact], tol: float = 1e-9) -> Window | None:
    """The exact run's window that starts within ``tol`` of where the scenario does (None:
    none does, the run's windows were cut elsewhere)."""
    windows = [w for w in _windows_of(sc, exact) if abs(w.t0 - sc.t0) < tol]
    return min(windows, key=lambda w: abs(w.t0 - sc.t0), default=None)


def _windows_of(sc: Scen, exact: list[Exact]) -> list[Window]:
    """The exact run's windows at the scenario's secondary timing."""
    return exact[sc.case].runs.windows(sc.start, split=sc.cut)


def _windows_moved(scens: list[Scen], exact: list[Exact], starts: list[float]) -> bool:
    """Whether the scenarios' windows no longer match the exact run of the round's
    design: a cut appeared, vanished or lies more than :data:`_CUT_MOVE` from where the
    NLP's solution put it (``starts``, the windows' starts)."""
    for sc, t0 in zip(scens, starts, strict=True):
        windows = _windows_of(sc, exact)
        mine = [o for o in scens if o.case == sc.case and same_start(o.start, sc.start)]
        if len(windows) != len(mine):
            return True
        if min(abs(w.t0 - t0) for w in windows) > _CUT_MOVE:
            return True
    return False


# How far an unloading cut may drift from the exact run's before the scenarios are rebuilt.
# A cut a little early is still exact (the fixed memory yields again beyond it); one late
# leaves a short unloading to the memoryless law.
_CUT_MOVE = 1e-3


def better(a: dict, b: dict) -> bool:
    """Whether candidate ``a`` is better than ``b``.

    Verified first, then what IPOPT solved, then feasible, then the lower violation, and
    at no violation the lower objective.

    Parameters
    ----------
    a, b : dict
        Candidates (:func:`candidate`, or :func:`seatopt.sizing.certify.unsolved`).

    Returns
    -------
    bool
        True if ``a`` ranks above ``b``.
    """

    def key(c):
        converged = c["stats"]["return_status"] in CONVERGED
        infeasible = c["violation"] > FEASIBLE
        return (c["verified"], converged, not infeasible, -c["violation"] or -c["objective"])

    return key(a) > key(b)


def _agrees(problem: Sizing, cand) -> bool:
    """Exact and NLP figures within 0.5 % in peak and 1 mm in stroke on every load case,
    all constraints met (a maximum over all cases would let one case hide another's)."""
    if cand["violation"] > FEASIBLE or cand["stats"]["return_status"] not in CONVERGED:
        return False
    return _figures_agree(cand)


def _figures_agree(cand) -> bool:
    for i, e in enumerate(cand["exact"]):
        stroke, peak, dri = cand["nlp_cases"][i]
        if abs(e.peak - peak) > 5e-3 * e.peak or abs(e.stroke - stroke) > 1e-3:
            return False
        if abs(e.dri - dri) > _DRI_AGREEMENT * e.dri:
            return False
    return True


# The spine model integrates the occupant deceleration, whose smooth and exact forms differ
# most where the DRI is made: at a crush onset and at the edge of bottoming (an optimum
# that uses its whole stroke touches it).  Measured: 0.6 % on the shipped vertical
# absorber at ε = 1e-4, against 0.002 % at the exact trajectory's own state.
_DRI_AGREEMENT = 1e-2


def _exchange(problem: Sizing, scens: list[Scen], exact: list[Exact], extra: list) -> bool:
    """Whether the design's worst starts are new to the NLP; a start away from every one
    the NLP has seen (by more than :func:`seatopt.sizing.exact.same_maximum`'s step) is
    a new maximum, kept as an extra timing in later rounds, so that the rounds do not
    cycle between maxima; one near a seen start is that maximum, moved with the design
    (the next round takes it from the design's own exact figures)."""
    changed = False
    for i, (case, e) in enumerate(zip(problem.load_cases, exact, strict=True)):
        if not case.worst:
            continue
        seen = [sc.start for sc in scens if sc.case == i and sc.start is not None]
        for start in {e.peak_start, e.stroke_start}:
            if not any(same_start(start, s) for s in seen):
                changed = True
            if not any(same_maximum(case, start, s) for s in seen):
                extra.append((i, start))
    return changed


def _back_off(problem: Sizing, exact: list[Exact], backoff: dict) -> bool:
    """Tighten a limit the exact simulation exceeds, by the excess (plus a margin)."""
    changed = False
    for case, e in zip(problem.load_cases, exact, strict=True):
        axis = problem.axis(case.axis)
        over = e.stroke / axis.stroke_limit - 1.0
        if over > 0.0:
            key = ("stroke", axis.name)
            backoff[key] = backoff.get(key, 0.0) + 1.2 * over + 1e-5
            changed = True
        for kind, hit in (("no bottoming", e.bottomed), ("no break", e.broke)):
            if hit:  # the exact run reaches the stroke where it bottoms or breaks
                backoff[(kind, axis.name)] = backoff.get((kind, axis.name), 0.0) + 2e-3
                changed = True
        if axis.peak_limit is not None and e.peak > axis.peak_limit:
            key = ("peak limit", axis.name)
            backoff[key] = backoff.get(key, 0.0) + 1.2 * (e.peak / axis.peak_limit - 1) + 1e-5
            changed = True
        if axis.dri_limit is not None and e.dri > axis.dri_limit:
            key = ("DRI", axis.name)
            backoff[key] = backoff.get(key, 0.0) + 1.2 * (e.dri / axis.dri_limit - 1) + 1e-5
            changed = True
    return changed


def _unloads(cand: dict) -> bool:
    """Whether a candidate's exact run unloads where its NLP's windows had no cut."""
    scens = cand["nlp"].scens if cand.get("nlp") is not None else []
    return not any(sc.cut for sc in scens) and cuts_differ(cand["exact"], scens)
