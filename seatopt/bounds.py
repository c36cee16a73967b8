"""Limiting performance: the least possible occupant deceleration for a given stroke.

With the seat's force history itself as the unknown, any seat — passive, hysteretic, active
— is one admissible history, so the least peak occupant deceleration over *all* histories
that keep the distortion within a stroke S is a lower bound for every seat (Sevin & Pilkey,
*Optimum Shock and Vibration Isolation*, 1971; Balandin, Bolotnik & Pilkey, *Optimal
Protection from Impact, Shock and Vibration*, 2001).  With the occupant deceleration
u(t) = F(t)/m and the distortion x (positive into the seat, :mod:`seatopt.simulate`)::

    minimise P  subject to   ẍ = a(t) + g_w − u(t),  x(0) = 0,  ẋ(0) = v₀,
                             0 ≤ u(t) ≤ P,  0 ≤ x(t) ≤ S,  ẋ(t_f) = 0,

a linear program once time is discretised; so is the least stroke for a given peak P
(swap the roles of P and S).  The stroke S counts from the initial position (with weight
on, the static deflection under 1 g is not part of it).

Discretisation (``scheme``)
---------------------------
Time steps t_k, k = 0 … N, of at most h, with the horizon t_f = N·h long enough for the occupant to
be stopped after the pulse ends.  Over a step the floor pulse is integrated *exactly*
(Gauss–Legendre, 5 points, on sub-intervals split at every corner of the pulse and every
sample of a record, so exact for piecewise-polynomial pulses of degree ≤ 9 and to round-off
for half-sines)::

    A_k = ∫ (a + g_w) ds,     B_k = ∫ (t_{k+1} − s)(a + g_w) ds     over [t_k, t_{k+1}],

and with ū_k the step's *mean* occupant deceleration and w_k = ∫ (t_{k+1} − s) u ds the exact
update of the state is::

    v_{k+1} = v_k + A_k − h·ū_k,        x_{k+1} = x_k + h·v_k + B_k − w_k.

- ``"zoh"`` (default): w_k = h²ū_k/2, the exact dynamics of a force held constant over each
  step.  This restricts the force while the stroke is checked at the nodes only, so the
  result is not a guaranteed bound at finite h; it **converges** to the continuous limit at
  second order (observed, ``tests/test_bounds.py``), and its error at h = 0.1 ms is ~1e-7
  relative on the closed forms.
- ``"relaxed"``: ū_k = e_k + l_k and w_k = h²e_k with 0 ≤ e_k, l_k ≤ P/2 — the linear hull
  (the parallelogram with vertices (0, 0), (P/2, 0), (P, P/2), (P/2, P/2) in (ū, w/h²)) of
  every (ū, w) a force history with 0 ≤ u ≤ P on the step can produce (exactly
  h²ū²/2P ≤ w ≤ h²(ū − ū²/2P)).  Every continuous history satisfying the constraints maps
  onto a feasible point (with the stroke and contact limits at the nodes only, a relaxation
  too), so the optimum is a **true lower bound** of the continuous problem at every h.  The
  hull is loose by up to h²P/8 per step where 0 < ū < P, so it converges at first order.

Pulse corners are always nodes of the grid (steps of at most ``dt`` otherwise uniform), so
only the optimum's own switching instants fall inside steps.

Solver: Clarabel by default.  The LP is banded; on a 0.5 s pulse at 0.1 ms (5 450 steps)
HiGHS took 38 s (dual simplex) and 12 s (IPX), Clarabel 0.35 s (zoh) / 0.45 s (relaxed).
Any cvxpy LP solver may be passed (``solver="HIGHS"``).

The horizon is the pulse's end plus 4·S/ΔV (peak bound; ΔV = v₀ + ∫(a + g_w) dt, twice
the time to stop from ΔV over the stroke at constant force) or plus 2·ΔV/(P − g_w) (stroke
bound).  The bound is over histories that stop the occupant within the horizon; pass
``t_end`` to lengthen it.

Variables are scaled to order one (x by the stroke, v by ΔV, u by ΔV²/2S) and the programs
are built once with cvxpy Parameters (the stroke or the peak, the pulse integrals, v₀), so
:func:`bound_curve` re-solves one compiled program, warm-started, for every stroke.

Closed forms (tested)
---------------------
*Velocity step.*  A zero pulse with ẋ(0) = ΔV: the distance to stop with u ≤ P is at least
ΔV²/2P, so P ≥ ΔV²/(2S), reached by a constant force.

*Rectangular pulse* of magnitude a₀ and duration T, stroke D.  For any history with u ≤ P
(P ≤ a₀), at t* = a₀T/P ≥ T::

    x(t*) = ∫₀^{t*} (t* − s)(a − u) ds ≥ a₀T(t* − T/2) − P·t*²/2 = a₀T²(a₀ − P)/(2P),

and x(t*) ≤ D gives P ≥ a₀²T²/(2D + a₀T²).  A constant-force seat u = P reaches it: the
occupant stops exactly at t* with x(t*) = D.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np
from scipy.optimize import OptimizeResult

from .physics.pulses import Pulse
from .physics.pulses.integrals import step_integrals
from .physics.units import G0, parse

__all__ = [
    "BoundResult",
    "FamilyBoundResult",
    "Feasibility",
    "peak_bound",
    "stroke_bound",
    "bound_curve",
    "family_bound",
    "check_feasible",
    "step_integrals",
    "SCHEMES",
]

SCHEMES = ("relaxed", "zoh")
_MAX_STEPS = 2_000_000
_SOLVED = ("optimal", "optimal_inaccurate")


class BoundResult(OptimizeResult):
    """A limiting-performance solution (an :class:`scipy.optimize.OptimizeResult`).

    Attributes
    ----------
    peak : float
        Least peak occupant deceleration P, m/s² (the given peak for :func:`stroke_bound`).
    peak_g : float
        ``peak / g``.
    stroke : float
        The stroke S, m (the least stroke for :func:`stroke_bound`).
    t : ndarray
        Node times t_k, s (N + 1).
    decel : ndarray
        Mean occupant deceleration on each step [t_k, t_{k+1}), m/s² (N).
    force : ndarray
        The optimal seat force history ``mass * decel``, N (N).
    distortion, velocity : ndarray
        x_k (m) and ẋ_k (m/s) at the nodes (N + 1).
    status : str
        cvxpy's status ("optimal", "infeasible", ...); ``success`` is True when solved.
    solve_time : float
        Wall time of the solve (s), compilation excluded after the first solve.
    solver, scheme, dt, mass, g : the settings used.
    """


class FamilyBoundResult(BoundResult):
    """:class:`BoundResult` of :func:`family_bound`; ``histories`` holds one per pulse and
    ``critical`` the index of the pulse whose own bound is the largest (``single`` lists
    them, when computed)."""


@dataclass(frozen=True)
class Feasibility:
    """The verdict of :func:`check_feasible`.

    ``feasible`` is False when even the physical limit breaks the tolerance: then
    ``excess_g`` and ``stroke_shortfall`` quantify by how much.

    Parameters
    ----------
    feasible : bool
        Whether the least possible peak is within the tolerance.
    tolerance_g : float
        The occupant's tolerance, g.
    stroke : float
        The stroke available S, m.
    least_peak_g : float
        Least peak occupant deceleration any seat can achieve with ``stroke``, g
        (:func:`peak_bound`).
    least_stroke : float
        Least stroke any seat needs to hold ``tolerance_g``, m (:func:`stroke_bound`).
    excess_g : float
        ``least_peak_g − tolerance_g`` where positive, else 0, g.
    stroke_shortfall : float
        ``least_stroke − stroke`` where positive, else 0, m.
    """

    feasible: bool
    tolerance_g: float
    stroke: float
    least_peak_g: float
    least_stroke: float
    excess_g: float
    stroke_shortfall: float

    def __str__(self) -> str:
        s_in, need_in = self.stroke / 0.0254, self.least_stroke / 0.0254
        if self.feasible:
            return (
                f"feasible: the limit is {self.least_peak_g:.2f} g with {s_in:.2f} in of "
                f"stroke, within {self.tolerance_g:g} g; {need_in:.2f} in would suffice"
            )
        return (
            f"INFEASIBLE: no seat, passive or active, keeps the occupant within "
            f"{self.tolerance_g:g} g with {s_in:.2f} in of stroke: the least possible peak is "
            f"{self.least_peak_g:.2f} g ({self.excess_g:.2f} g over); holding "
            f"{self.tolerance_g:g} g needs at least {need_in:.2f} in "
            f"({self.stroke_shortfall / 0.0254:.2f} in more)"
        )


# --------------------------------------------------------------------------- the programs


@dataclass
class _Scales:
    length: float  # m
    velocity: float  # m/s
    decel: float  # m/s²


class _Program:
    """One parametric LP for K pulses on a common grid: the peak or the stroke is shared.

    mode "peak": minimise P̂ with Ŝ a Parameter; mode "stroke": minimise Ŝ with P̂ a
    Parameter.  The pulse integrals and v₀ are Parameters too.
    """

    def __init__(self, k, grid, mode, scheme, sc: _Scales, pmin, links=()):
        n = grid.size - 1
        h = np.tile(np.diff(grid), (k, 1))
        self.k, self.n, self.grid, self.mode, self.sc = k, n, grid, mode, sc
        self.A = cp.Parameter((k, n))
        self.B = cp.Parameter((k, n))
        self.v0 = cp.Parameter()
        self.x = cp.Variable((k, n + 1))
        self.v = cp.Variable((k, n + 1))
        # the optimised one of (P̂, Ŝ) is a Variable, the other a Parameter
        self.P: cp.Variable | cp.Parameter
        self.S: cp.Variable | cp.Parameter
        if mode == "peak":
            self.P, self.S = cp.Variable(), cp.Parameter(nonneg=True)
            objective, extra = self.P, [self.P >= pmin / sc.decel]
        else:
            self.P, self.S = cp.Parameter(nonneg=True), cp.Variable()
            objective, extra = self.S, []
        c_v = h * sc.decel / sc.velocity
        c_x = h * sc.velocity / sc.length
        c_w = h * h * sc.decel / sc.length
        x, v = self.x, self.v
        if scheme == "zoh":
            u = self.u = cp.Variable((k, n), nonneg=True)
            w, caps = 0.5 * u, [u <= self.P]
        else:  # (ū, w/h²) = (e + l, e): the parallelogram of the module docstring
            e = cp.Variable((k, n), nonneg=True)  # force early in the step
            late = cp.Variable((k, n), nonneg=True)  # force late in the step
            self.e, self.late = e, late
            u, w, caps = e + late, e, [e <= self.P / 2, late <= self.P / 2]
        self.u = u
        cons = [
            v[:, 1:] == v[:, :-1] + self.A - cp.multiply(c_v, u),
            x[:, 1:] == x[:, :-1] + cp.multiply(c_x, v[:, :-1]) + self.B - cp.multiply(c_w, w),
            x[:, 0] == 0,
            v[:, 0] == self.v0,
            v[:, n] == 0,
            x >= 0,
            x <= self.S,
            *extra,
        ]
        self.caps = caps
        cons += caps
        for i, j, d in links:  # non-anticipativity: identical pulses up to step d
            cons.append(u[i, :d] == u[j, :d])
            if scheme != "zoh":
                cons.append(w[i, :d] == w[j, :d])
        self.problem = cp.Problem(cp.Minimize(objective), cons)

    def set_pulses(self, integrals, v0: float) -> None:
        self.A.value = np.stack([a for a, _ in integrals]) / self.sc.velocity
        self.B.value = np.stack([b for _, b in integrals]) / self.sc.length
        self.v0.value = v0 / self.sc.velocity

    def solve(self, solver: str, **opts) -> tuple[str, float]:
        t0 = time.perf_counter()
        try:
            self.problem.solve(solver=solver, warm_start=True, **opts)
        except cp.error.SolverError as exc:  # report, do not crash: OptimizeResult style
            warnings.warn(f"bounds: the solver failed ({exc})", RuntimeWarning, stacklevel=3)
            return "solver_error", time.perf_counter() - t0
        return self.problem.status, time.perf_counter() - t0


def _check_positive(value: float, name: str) -> float:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"bounds: {name} must be positive and finite, got {value!r}")
    return value


def _delta_v(pulse: Pulse | None, v0: float, g_w: float) -> tuple[float, float]:
    """(ΔV to remove, end of the pulse) — the scale of the problem."""
    end = 0.0 if pulse is None else float(pulse.end)
    dv = v0 + (0.0 if pulse is None else float(pulse.delta_v)) + g_w * end
    if not dv > 0:
        raise ValueError(
            "bounds: nothing to stop — the pulse's velocity change plus v0 must be positive"
        )
    return dv, end


def _grid(t_f: float, dt: float, pulses=()) -> np.ndarray:
    """Steps of at most ``dt`` on [0, t_f], with every corner of the pulses a node.

    Corners on nodes keep the node-only stroke and contact constraints from cutting a
    corner of the pulse: only the optimum's own switching instants fall inside steps.
    """
    n = max(int(math.ceil(t_f / dt - 1e-9)), 2)
    if n > _MAX_STEPS:
        raise ValueError(
            f"bounds: {n} time steps (horizon {t_f:g} s at dt {dt:g} s) exceed {_MAX_STEPS}; "
            "increase dt or shorten t_end"
        )
    grid = np.linspace(0.0, t_f, n + 1)
    corners = [c for p in pulses if p is not None for c in p.corners() if 0.0 < c < t_f]
    if not corners:
        return grid
    grid = np.union1d(grid, corners)
    close = np.diff(grid) < 1e-3 * dt
    return grid[np.concatenate([[True], ~close[:-1], [True]])] if close.any() else grid


def _settings(mass, weight, v0, dt, g, scheme):
    m = _check_positive(parse(mass, "mass", "mass"), "mass")
    h = _check_positive(parse(dt, "time", "dt"), "dt")
    v_0 = parse(v0, "velocity", "v0")
    if not math.isfinite(v_0) or v_0 < 0:
        raise ValueError(f"bounds: v0 must be non-negative and finite, got {v0!r}")
    if scheme not in SCHEMES:
        raise ValueError(f"bounds: scheme must be one of {SCHEMES}, got {scheme!r}")
    return m, h, v_0, (g if weight else 0.0)


def _value(expr: cp.Expression) -> np.ndarray:
    """The value of a variable after a successful solve, or of a parameter once set."""
    value = expr.value
    if value is None:
        raise RuntimeError(f"bounds: {expr} has no value (the program was not solved)")
    return np.asarray(value)


def _result(prog: _Program, status, wall, solver, scheme, mass, g, idx=0, **kw) -> dict:
    ok = status in _SOLVED
    n, sc = prog.n, prog.sc
    t = prog.grid
    nan_n, nan_n1 = np.full(n, np.nan), np.full(n + 1, np.nan)
    u = _value(prog.u)[idx] * sc.decel if ok else nan_n
    P = float(_value(prog.P)) * sc.decel if ok or prog.mode == "stroke" else math.nan
    S = float(_value(prog.S)) * sc.length if ok or prog.mode == "peak" else math.nan
    return dict(
        success=ok,
        status=status,
        message=f"{solver}: {status}",
        peak=P,
        peak_g=P / g,
        stroke=S,
        fun=P if prog.mode == "peak" else S,
        t=t,
        decel=u,
        force=mass * u,
        distortion=_value(prog.x)[idx] * sc.length if ok else nan_n1,
        velocity=_value(prog.v)[idx] * sc.velocity if ok else nan_n1,
        solve_time=wall,
        solver=solver,
        scheme=scheme,
        dt=float(np.max(np.diff(prog.grid))),
        mass=mass,
        g=g,
        **kw,
    )


def _warn(status: str, what: str) -> None:
    if status not in _SOLVED:
        warnings.warn(f"bounds: {what}: the LP ended {status!r}", RuntimeWarning, stacklevel=3)


def _peak_program(pulses, stroke_ref, v0, g_w, h_req, t_end, scheme, links_fn=None):
    dvs = [_delta_v(p, v0, g_w) for p in pulses]
    dv = max(d for d, _ in dvs)
    end = max(e for _, e in dvs)
    t_f = end + 4.0 * stroke_ref / dv if t_end is None else parse(t_end, "time", "t_end")
    if t_f <= end:
        raise ValueError(f"bounds: t_end {t_f:g} s must come after the pulse ends ({end:g} s)")
    grid = _grid(t_f, h_req, pulses)
    sc = _Scales(stroke_ref, dv, dv * dv / (2.0 * stroke_ref))
    integrals = [step_integrals(p, grid, g_w) for p in pulses]
    links = links_fn(integrals) if links_fn else ()
    prog = _Program(len(pulses), grid, "peak", scheme, sc, g_w, links)
    prog.set_pulses(integrals, v0)
    return prog


def peak_bound(
    pulse: Pulse | None,
    stroke: Any,
    mass: Any = 90.718474,
    weight: bool = False,
    v0: Any = 0.0,
    dt: Any = 1e-4,
    t_end: Any = None,
    g: float = G0,
    scheme: str = "zoh",
    solver: str = "CLARABEL",
) -> BoundResult:
    """The least peak occupant deceleration any seat can achieve with a given stroke.

    Parameters
    ----------
    pulse : Pulse or None
        Floor deceleration a(t) (:mod:`seatopt.pulses`); ``None`` for no pulse (use ``v0``).
    stroke : float or str
        Distortion available beyond the initial position, S (m or "8 in").
    mass : float or str
        Occupant mass (scales the force history only; the bound in g does not depend on it).
    weight : bool
        Add the 1 g of the occupant's weight (g_w = g, vertical axis); then P ≥ g.
    v0 : float or str
        Initial distortion rate (m/s), e.g. a velocity step ΔV.
    dt : float or str
        Time step h (the horizon is divided into equal steps of at most ``dt``).
    t_end : float or str, optional
        Horizon (default: pulse end + 4·S/ΔV).
    g : float
        Standard gravity, m/s² per g: the weight and ``peak_g`` use it.
    scheme : {"relaxed", "zoh"}
        "zoh": piecewise-constant force, second-order convergent (not a guaranteed bound
        at finite ``dt``); "relaxed": a true lower bound at every ``dt``, first order.
        See the module docstring.
    solver : str
        A cvxpy LP solver ("CLARABEL", default; "HIGHS").

    Returns
    -------
    BoundResult
        The least peak P and the force history reaching it.  A failed solve warns and
        returns ``success=False`` with NaN histories.

    Examples
    --------
    A velocity step ΔV = 10 m/s stopped within 0.5 m: the limit is ΔV²/(2S) = 100 m/s²,
    a constant force.

    >>> from seatopt import bounds
    >>> res = bounds.peak_bound(None, 0.5, v0=10.0, dt=1e-3)
    >>> res.success, f"{res.peak:.2f} m/s²", f"{res.peak_g:.2f} g"
    (True, '100.00 m/s²', '10.20 g')
    """
    m, h, v_0, g_w = _settings(mass, weight, v0, dt, g, scheme)
    S = _check_positive(parse(stroke, "length", "stroke"), "stroke")
    prog = _peak_program([pulse], S, v_0, g_w, h, t_end, scheme)
    prog.S.value = S / prog.sc.length
    status, wall = prog.solve(solver)
    _warn(status, "peak bound")
    return BoundResult(**_result(prog, status, wall, solver, scheme, m, g))


def stroke_bound(
    pulse: Pulse | None,
    peak: Any,
    mass: Any = 90.718474,
    weight: bool = False,
    v0: Any = 0.0,
    dt: Any = 1e-4,
    t_end: Any = None,
    g: float = G0,
    scheme: str = "zoh",
    solver: str = "CLARABEL",
) -> BoundResult:
    """The least stroke any seat needs to keep the occupant deceleration within ``peak``.

    The program of :func:`peak_bound` with the roles of P and S swapped.

    Parameters
    ----------
    pulse : Pulse or None
        Floor deceleration a(t) (:mod:`seatopt.pulses`); ``None`` for no pulse (use ``v0``).
    peak : float or str
        Largest occupant deceleration allowed, P (m/s² or "20 g"); it must exceed 1 g with
        weight on.
    mass : float or str
        Occupant mass (scales the force history only).
    weight : bool
        Add the 1 g of the occupant's weight (g_w = g, vertical axis).
    v0 : float or str
        Initial distortion rate (m/s), e.g. a velocity step ΔV.
    dt : float or str
        Time step h (the horizon is divided into equal steps of at most ``dt``).
    t_end : float or str, optional
        Horizon (default: pulse end + 2·ΔV/(P − g_w)).
    g : float
        Standard gravity, m/s² per g.
    scheme : {"relaxed", "zoh"}
        Discretisation, as in :func:`peak_bound`.
    solver : str
        A cvxpy LP solver ("CLARABEL", default; "HIGHS").

    Returns
    -------
    BoundResult
        The least stroke S (``stroke``) and the force history needing it.  A failed solve
        warns and returns ``success=False`` with NaN histories.
    """
    m, h, v_0, g_w = _settings(mass, weight, v0, dt, g, scheme)
    P = _check_positive(parse(peak, "acceleration", "peak", g=g), "peak")
    if P <= g_w:
        raise ValueError(
            f"bounds: peak {P / g:.3g} g cannot hold the occupant's weight (1 g); "
            "the peak must exceed 1 g with weight on"
        )
    dv, end = _delta_v(pulse, v_0, g_w)
    t_f = end + 2.0 * dv / (P - g_w) if t_end is None else parse(t_end, "time", "t_end")
    if t_f <= end:
        raise ValueError(f"bounds: t_end {t_f:g} s must come after the pulse ends ({end:g} s)")
    grid = _grid(t_f, h, [pulse])
    s_ref = dv * dv / (2.0 * P)
    sc = _Scales(s_ref, dv, P)
    prog = _Program(1, grid, "stroke", scheme, sc, g_w)
    prog.set_pulses([step_integrals(pulse, grid, g_w)], v_0)
    prog.P.value = 1.0
    status, wall = prog.solve(solver)
    _warn(status, "stroke bound")
    return BoundResult(**_result(prog, status, wall, solver, scheme, m, g))


def bound_curve(
    pulse: Pulse | None,
    strokes: Any,
    mass: Any = 90.718474,
    weight: bool = False,
    v0: Any = 0.0,
    dt: Any = 1e-4,
    t_end: Any = None,
    g: float = G0,
    scheme: str = "zoh",
    solver: str = "CLARABEL",
    workers: int = 1,
) -> OptimizeResult:
    """The limit curve: least peak (g) against stroke, one compiled program re-solved.

    The program is built once on the horizon of the largest stroke, with the stroke a cvxpy
    Parameter; each solve is warm-started from the previous solution.  With ``workers`` > 1
    the strokes are shared among that many processes, each building the same program once
    (same horizon and grid, so the curve is identical to the serial one).

    Parameters
    ----------
    pulse : Pulse or None
        Floor deceleration a(t); ``None`` for no pulse (use ``v0``).
    strokes : float, str or array-like of them
        Strokes S at which to solve, m or strings with units.
    mass : float or str
        Occupant mass, as in :func:`peak_bound`.
    weight : bool
        Add the 1 g of the occupant's weight.
    v0 : float or str
        Initial distortion rate (m/s).
    dt : float or str
        Time step h, at most.
    t_end : float or str, optional
        Horizon (default: pulse end + 4·S/ΔV at the largest stroke).
    g : float
        Standard gravity, m/s² per g.
    scheme : {"relaxed", "zoh"}
        Discretisation, as in :func:`peak_bound`.
    solver : str
        A cvxpy LP solver.
    workers : int
        Processes to share the strokes among (1: serial).

    Returns
    -------
    OptimizeResult
        ``strokes`` (m), ``peak`` (m/s²), ``peak_g``, ``status`` (list), ``solve_times`` (s),
        ``total_time`` (s, compilation included), ``solver``, ``t_end`` (the horizon, s),
        ``success``.
    """
    m, h, v_0, g_w = _settings(mass, weight, v0, dt, g, scheme)
    s_all = np.atleast_1d(np.asarray([parse(s, "length", "stroke") for s in np.ravel(strokes)]))
    for s in s_all:
        _check_positive(float(s), "stroke")
    t0 = time.perf_counter()
    job = (pulse, float(np.max(s_all)), v_0, g_w, h, t_end, scheme, solver)
    chunks = [c for c in np.array_split(s_all, max(1, min(int(workers), s_all.size))) if c.size]
    if len(chunks) == 1:
        parts = [_curve_chunk(job, chunks[0])]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        ctx = multiprocessing.get_context("fork")  # the workers inherit the imports
        with ProcessPoolExecutor(len(chunks), mp_context=ctx) as pool:
            parts = list(pool.map(_curve_chunk, [job] * len(chunks), chunks))
    peaks = [p for part in parts for p in part[0]]
    stats = [st for part in parts for st in part[1]]
    walls = [w for part in parts for w in part[2]]
    grid = parts[0][3]
    for st, s in zip(stats, s_all, strict=True):
        _warn(st, f"bound curve at stroke {s:g} m")
    peaks_a = np.asarray(peaks)
    # scipy-stubs type OptimizeResult as a read-only Mapping without a constructor; at run
    # time it is a dict built from keyword arguments, as scipy's own solvers build it
    return OptimizeResult(  # type: ignore[call-arg]
        strokes=s_all,
        peak=peaks_a,
        peak_g=peaks_a / g,
        status=stats,
        solve_times=np.asarray(walls),
        total_time=time.perf_counter() - t0,
        solver=solver,
        scheme=scheme,
        dt=float(np.max(np.diff(grid))),
        t_end=float(grid[-1]),
        workers=len(chunks),
        success=all(s in _SOLVED for s in stats),
    )


def _curve_chunk(job, strokes):
    """Build the curve's program once and re-solve it for each stroke of ``strokes``."""
    pulse, s_max, v_0, g_w, h, t_end, scheme, solver = job
    prog = _peak_program([pulse], s_max, v_0, g_w, h, t_end, scheme)
    peaks, stats, walls = [], [], []
    for s in strokes:
        prog.S.value = float(s) / prog.sc.length
        status, wall = prog.solve(solver)
        ok = status in _SOLVED
        peaks.append(float(prog.P.value) * prog.sc.decel if ok else math.nan)
        stats.append(status)
        walls.append(wall)
    return peaks, stats, walls, prog.grid


def _divergence(integrals, rtol: float = 1e-12) -> list[tuple[int, int, int]]:
    """(i, j, d): pulses i and j have identical step integrals on steps 0 … d − 1."""
    links = []
    for i in range(len(integrals)):
        for j in range(i + 1, len(integrals)):
            (ai, bi), (aj, bj) = integrals[i], integrals[j]
            scale = max(np.max(np.abs(ai)), np.max(np.abs(aj)), 1e-300)
            diff = (np.abs(ai - aj) > rtol * scale) | (np.abs(bi - bj) > rtol * scale * 1e-3)
            d = int(np.argmax(diff)) if diff.any() else ai.size
            if d > 0:
                links.append((i, j, d))
    return links


def family_bound(
    pulses: list[Pulse],
    stroke: Any,
    mass: Any = 90.718474,
    weight: bool = False,
    v0: Any = 0.0,
    dt: Any = 1e-4,
    t_end: Any = None,
    g: float = G0,
    scheme: str = "zoh",
    solver: str = "CLARABEL",
    causal: bool = True,
) -> FamilyBoundResult:
    """The limit over a pulse family (secondary timings, several pulses), as ONE program.

    One force history per pulse, a shared peak P: minimise P such that for every pulse
    there is a history with u ≤ P and 0 ≤ x ≤ S that stops the occupant.

    Why this program.  The question "the least peak of a *single seat* over the family" is
    not an LP: a seat's force is one function of its state, shared by all pulses, which
    makes the set of admissible history tuples non-convex.  Any single seat, however, gives
    one admissible history per pulse with its own peak, so the program above is a valid
    lower bound for it.  Without further constraints the program decouples and its value
    is the largest of the single-pulse bounds (``causal=False``).  With ``causal=True``
    (default) it adds non-anticipativity, which every physical seat obeys: while two pulses
    are still identical (up to the step where their integrals first differ, e.g. the
    earliest secondary start) the two histories must be identical, because the seat cannot
    know which pulse is coming.  These are linear equalities, so the program stays an LP,
    is at least the largest single bound, and is still a lower bound for every seat, passive
    or active, that does not see the future.

    Parameters
    ----------
    pulses : list of Pulse
        The family: floor decelerations a(t) on a common grid.
    stroke : float or str
        Stroke available S, m or a string with units, shared by every pulse.
    mass : float or str
        Occupant mass, as in :func:`peak_bound`.
    weight : bool
        Add the 1 g of the occupant's weight.
    v0 : float or str
        Initial distortion rate (m/s).
    dt : float or str
        Time step h, at most.
    t_end : float or str, optional
        Horizon (default: the latest pulse end + 4·S/ΔV with the largest ΔV).
    g : float
        Standard gravity, m/s² per g.
    scheme : {"relaxed", "zoh"}
        Discretisation, as in :func:`peak_bound`.
    solver : str
        A cvxpy LP solver.
    causal : bool
        Add non-anticipativity (default); without it the value is the largest
        single-pulse bound.

    Returns
    -------
    FamilyBoundResult
        As :class:`BoundResult` for the critical pulse, plus ``histories`` (one dict of
        ``decel``, ``force``, ``distortion``, ``velocity`` per pulse) and ``critical``.
    """
    if not pulses:
        raise ValueError("bounds: family_bound needs at least one pulse")
    m, h, v_0, g_w = _settings(mass, weight, v0, dt, g, scheme)
    S = _check_positive(parse(stroke, "length", "stroke"), "stroke")
    prog = _peak_program(
        list(pulses), S, v_0, g_w, h, t_end, scheme, _divergence if causal else None
    )
    prog.S.value = S / prog.sc.length
    status, wall = prog.solve(solver)
    _warn(status, "family bound")
    ok = status in _SOLVED
    hist = []
    crit = 0
    if ok:
        sc = prog.sc
        u = prog.u.value * sc.decel
        for i in range(len(pulses)):
            hist.append(
                dict(
                    decel=u[i],
                    force=m * u[i],
                    distortion=prog.x.value[i] * sc.length,
                    velocity=prog.v.value[i] * sc.velocity,
                )
            )
        duals = [c.dual_value for c in prog.caps]
        crit = (
            0
            if any(d is None for d in duals)
            else int(np.argmax(sum(np.sum(d, axis=1) for d in duals)))
        )
    res = _result(prog, status, wall, solver, scheme, m, g, idx=crit, causal=causal)
    # scipy-stubs: OptimizeResult (a dict at run time) has no typed constructor
    return FamilyBoundResult(**res, histories=hist, critical=crit)  # type: ignore[call-arg]


def check_feasible(
    pulse: Pulse | None,
    stroke: Any,
    tolerance_g: float = 20.0,
    g: float = G0,
    **kw: Any,
) -> Feasibility:
    """Does the physical limit itself break the tolerance?  By how much?

    Solves :func:`peak_bound` at the stroke and :func:`stroke_bound` at the tolerance
    (keyword arguments are passed on).  ``feasible`` is False when the least possible peak
    exceeds ``tolerance_g`` — no seat, passive or active, can then meet it; the certificate
    is the pair (least peak, least stroke), each a lower bound valid for every seat.

    Example: the 180 ft/s transport pulse of Table I with 2 in of stroke and 20 g.

    Parameters
    ----------
    pulse : Pulse or None
        Floor deceleration a(t); ``None`` for no pulse (pass ``v0``).
    stroke : float or str
        Stroke available S, m or a string with units.
    tolerance_g : float
        The occupant's tolerance, g.
    g : float
        Standard gravity, m/s² per g.
    **kw : Any
        Passed on to :func:`peak_bound` and :func:`stroke_bound` (``mass``, ``weight``,
        ``v0``, ``dt``, ``scheme``, ...).

    Returns
    -------
    Feasibility
        The verdict, with the least peak and the least stroke.
    """
    S = _check_positive(parse(stroke, "length", "stroke"), "stroke")
    tol = _check_positive(float(tolerance_g), "tolerance_g")
    pb = peak_bound(pulse, S, g=g, **kw)
    sb = stroke_bound(pulse, tol * g, g=g, **kw)
    for r, what in ((pb, "peak"), (sb, "stroke")):
        if not r.success:
            raise RuntimeError(f"bounds: check_feasible: the {what} bound failed ({r.status})")
    least = pb.peak_g
    return Feasibility(
        feasible=bool(least <= tol),
        tolerance_g=tol,
        stroke=S,
        least_peak_g=least,
        least_stroke=sb.stroke,
        excess_g=max(least - tol, 0.0),
        stroke_shortfall=max(sb.stroke - S, 0.0),
    )
