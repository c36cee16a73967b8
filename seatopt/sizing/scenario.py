"""The scenarios of the sizing NLP: which trajectories it transcribes for a problem.

A scenario is one load case at one secondary start, and one window of its run (a
deceleration of a sequence, or a piece of one between unloadings, see
:func:`seatopt.sizing.exact.run_windows`), with the kink times of the exact run that the
mesh keeps as knots.  The list follows from the exact runs of the current design alone:
:mod:`seatopt.sizing.nlp` transcribes it, and :mod:`seatopt.sizing.local` rebuilds it
when the exact run of a round's answer shows a new worst start or a window cut elsewhere.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

from ..physics import pulses
from .exact import Exact, same_maximum, scenario_pulse
from .model import LoadCase, Sizing
from .transcribe import Collocation, MultipleShooting, enough_intervals

__all__ = ["Scen", "scenarios", "window_method", "relative_size", "cuts_differ"]


@dataclass
class Scen:
    """One scenario of the NLP: a load case at one secondary start, one window of its run.

    Parameters
    ----------
    case : int
        Index of the load case in ``Sizing.load_cases``.
    start : float or None
        Start of the secondary pulse (s), for a load case whose worst timing is sought;
        None for a pulse taken as given.
    t_end : float
        End of the window's transcription (s).
    knots : tuple of float
        Kink times of the exact run (contact, yield, crush, bottoming; s) that the mesh
        keeps as nodes (:func:`seatopt.sizing.transcribe.mesh`).
    t0 : float
        Start of the window (s); 0 for a run's first window.
    cut : bool
        Whether the run's windows are cut at unloadings too.
    at_unloading : bool
        Whether the window starts at a cut where the seat unloads.
    chained : bool
        Whether the window starts from the previous scenario's end state.
    sequence : bool
        Whether the window belongs to a sequence of decelerations
        (:class:`seatopt.physics.pulses.Sequence`).
    at_top : bool
        Whether the window starts at a deceleration's largest stroke (a cut the NLP
        moves with the design, see :mod:`seatopt.sizing.assemble`).
    """

    case: int
    start: float | None
    t_end: float
    knots: tuple[float, ...] = ()
    t0: float = 0.0
    cut: bool = False
    at_unloading: bool = False
    chained: bool = False
    sequence: bool = False
    at_top: bool = False


def window_method(problem: Sizing, sc: Scen) -> Collocation | MultipleShooting:
    """The transcription of a scenario's window.

    A later deceleration's first window, which holds the free flight after the rebound
    and the impact that ends it, takes twice the problem's intervals (at 60, IPOPT failed
    in 600 iterations from the three-axis seat's best start; at 120 it converged in 37);
    every other window the problem's own method.

    Parameters
    ----------
    problem : Sizing
        The sizing problem, whose ``method`` is the transcription of a single window.
    sc : Scen
        The scenario.

    Returns
    -------
    Collocation or MultipleShooting
        The transcription strategy of the window.
    """
    if sc.sequence and sc.chained and not sc.at_unloading:
        return replace(problem.method, intervals=2 * problem.method.intervals)
    return problem.method


def _case_scens(i: int, case: LoadCase, e: Exact, start: float | None, cut: bool) -> list[Scen]:
    """The scenarios of load case i at one secondary timing: one per deceleration (per
    piece of it between unloadings, with ``cut``), chained."""
    sequence = isinstance(case.pulse, pulses.Sequence)
    kinks = e.runs.kinks(start)
    cut = cut and not e.runs.spine  # no cuts with a spine model
    windows = e.runs.windows(start, split=cut)
    return [
        Scen(i, start, w.t_end(), kinks, w.t0, cut, w.at_unloading, k > 0, sequence, w.at_top)
        for k, w in enumerate(windows)
    ]


def scenarios(
    problem: Sizing,
    exact: list[Exact],
    extra: Iterable[tuple[int, float | None]] = (),
    cut: bool = False,
) -> list[Scen]:
    """The NLP's scenarios for a design whose exact runs are ``exact``.

    Each load case contributes its windows at the secondary starts where the design's
    exact peak and stroke are worst (one run, at no start, for a pulse taken as given);
    each ``extra`` timing its windows too, unless one of the design's own worst starts
    lies at the same maximum (:func:`seatopt.sizing.exact.same_maximum`).

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    exact : list of Exact
        The exact runs of the design, one per load case.
    extra : iterable of (int, float or None)
        Earlier maxima, as (load case index, secondary start in s), that later rounds
        keep so that they do not cycle between maxima.
    cut : bool
        Whether to cut the runs' windows at unloadings too (not with a spine model).

    Returns
    -------
    list of Scen
        The scenarios, load case by load case, each run's windows in time order.
    """
    out = []
    for i, (case, e) in enumerate(zip(problem.load_cases, exact, strict=True)):
        starts = {e.peak_start, e.stroke_start} if case.worst else {None}
        for start in sorted(starts, key=lambda v: -1.0 if v is None else v):
            out += _case_scens(i, case, e, start, cut)
    for i, start in extra:  # earlier maxima, unless the design's own lie at them
        case = problem.load_cases[i]
        if not any(sc.case == i and same_maximum(case, sc.start, start) for sc in out):
            out += _case_scens(i, case, exact[i], start, cut)
    return out


def relative_size(problem: Sizing, exact: list[Exact]) -> float:
    """The size of the NLP's largest window, in single transcriptions of the problem.

    A later deceleration's flight window has twice ``problem.method.intervals``
    (:func:`window_method`), a long record's window one node per corner
    (:func:`seatopt.sizing.transcribe.enough_intervals`).

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    exact : list of Exact
        The exact runs of a start design, one per load case.

    Returns
    -------
    float
        The largest window's mesh intervals over ``problem.method.intervals`` (0 with no
        scenario).
    """
    sizes = [_window_intervals(problem, sc) for sc in scenarios(problem, exact)]
    return max(sizes, default=0) / problem.method.intervals


def _window_intervals(problem: Sizing, sc: Scen) -> int:
    pulse = scenario_pulse(problem.load_cases[sc.case], sc.start)
    corners = sum(sc.t0 < c < sc.t_end for c in pulse.corners())
    return enough_intervals(window_method(problem, sc).intervals, corners)


def cuts_differ(exact: list[Exact], scens: list[Scen]) -> bool:
    """Whether the exact run at some scenario's timing unloads before its largest stroke.

    Such a run has more windows cut at unloadings than at decelerations
    (:func:`seatopt.sizing.exact.run_windows`); a run with a spine model is never cut.

    Parameters
    ----------
    exact : list of Exact
        The exact runs of a design, one per load case.
    scens : list of Scen
        The scenarios whose timings are checked.

    Returns
    -------
    bool
        True if cutting at unloadings would change some scenario's windows.
    """
    for sc in scens:
        runs = exact[sc.case].runs
        if not runs.spine and len(runs.windows(sc.start, True)) != len(runs.windows(sc.start)):
            return True
    return False
