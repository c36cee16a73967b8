"""The sizing NLP's graph: decision variables, objective and constraints, with their bounds.

Each scenario (:mod:`seatopt.sizing.scenario`) is transcribed by
:func:`seatopt.sizing.transcribe.transcribe` and joined with the design's own terms into
one CasADi problem: the stroke, peak and DRI limits of every trajectory, the no-break and
no-bottoming gaps, the plateau ordering, and the objective (the peak deceleration as an
epigraph variable, or the seat's mass).  Design-only expressions are traced once in SX as
functions of the scaled design s and the smoothing ε; the NLP that joins them is an MX
graph, which CasADi differentiates and IPOPT solves without expanding it, so building it
costs milliseconds.  Solving it is :class:`seatopt.sizing.nlp.NLP`'s job.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np
import numpy.typing as npt

from ..physics.backend import is_symbolic
from ..physics.seats import ElasticPlastic
from .exact import scenario_pulse
from .model import Free, Sizing, design_values, seat_mass
from .scenario import Scen, window_method
from .transcribe import Scenario, TrajectoryNLP, transcribe

__all__ = ["Assembly", "assemble"]


Tag = tuple[str, str]  # a constraint group's (kind, axis name)

_CUT_UNIT = 1e-2  # s; the scale of a moving cut's time in the NLP


_CUT_RANGE = 3e-2  # s; how far a cut may move from where the start design's run has it


@dataclass
class Assembly:
    """The sizing NLP's graph and bounds, as :func:`assemble` builds it.

    Parameters
    ----------
    w : casadi.MX
        All decision variables: the scaled design s, the peak epigraph variable P (peak
        objective only), the moving cuts' times, then each trajectory's variables.
    lbw, ubw : ndarray
        Their bounds.
    f : casadi.MX
        The objective: P, the peak in units of :attr:`peak_scale`, or the seat's mass in
        kg.
    g : casadi.MX
        All constraints, lbg ≤ g ≤ ubg, each scaled to order one by its limit.
    lbg, ubg : ndarray
        Their bounds.
    eps : casadi.MX
        The smoothing ε, the NLP's parameter (a fraction of the elastic distortion).
    scens : list of Scen
        The scenarios, in the order of their trajectories.
    n_free : int
        Number of design variables (the length of s).
    n_cuts : int
        Number of moving cuts.
    peak_scale : float
        The peak's scale in the NLP, 10 g (m/s²).
    groups : list of ((str, str), int, int)
        The constraint groups: (kind, axis name) and their slice [lo, hi) in g.
    trajs : list of TrajectoryNLP
        The scenarios' transcriptions, in order.
    decels : list of casadi.MX
        Each scenario's occupant decelerations (m/s²), the yield peak's included.
    slices : list of slice
        Each trajectory's variables in w.
    starts : dict of int to casadi.MX
        The moving start time (s) of each scenario whose window starts at a moving cut.

    Attributes
    ----------
    outputs : casadi.Function
        (w, ε) -> each scenario's strokes (m), decelerations (m/s²) and DRI (0 where not
        modelled), three outputs per scenario.
    window_starts : casadi.Function
        w -> each scenario's window start (s), the moving cuts where w puts them.
    inputs : casadi.Function
        (w, ε) -> what each trajectory's intervals are given, four outputs per scenario
        (see :attr:`seatopt.sizing.transcribe.TrajectoryNLP.inputs`).
    defects : casadi.Function
        (w, ε) -> each trajectory's scaled defects.
    """

    w: ca.MX
    lbw: np.ndarray
    ubw: np.ndarray
    f: ca.MX
    g: ca.MX
    lbg: np.ndarray
    ubg: np.ndarray
    eps: ca.MX
    scens: list[Scen]
    n_free: int
    n_cuts: int
    peak_scale: float
    groups: list[tuple[Tag, int, int]] = field(default_factory=list)
    trajs: list[TrajectoryNLP] = field(default_factory=list)
    decels: list[ca.MX] = field(default_factory=list)
    slices: list[slice] = field(default_factory=list)
    starts: dict[int, ca.MX] = field(default_factory=dict)
    outputs: ca.Function = field(init=False)
    window_starts: ca.Function = field(init=False)
    inputs: ca.Function = field(init=False)
    defects: ca.Function = field(init=False)

    def __post_init__(self) -> None:
        w, eps, trajs = self.w, self.eps, self.trajs
        outputs = [
            y
            for t, decel in zip(trajs, self.decels, strict=True)
            for y in (t.stroke, decel, ca.MX(0) if t.dri is None else t.dri)
        ]
        self.outputs = ca.Function("out", [w, eps], outputs)
        t0s = [self.starts.get(k, ca.MX(sc.t0)) for k, sc in enumerate(self.scens)]
        self.window_starts = ca.Function("starts", [w], [ca.vertcat(*t0s)])
        inputs = [ca.MX(x) for t in trajs for x in t.inputs]
        self.inputs = ca.Function("inputs", [w, eps], inputs)
        self.defects = ca.Function("defects", [w, eps], [t.defects for t in trajs])


class _Constraints:
    """The constraints g as they are added, with their bounds and tagged groups."""

    def __init__(self) -> None:
        self.g: list[ca.MX] = []
        self.lbg: list[np.ndarray] = []
        self.ubg: list[np.ndarray] = []
        self.groups: list[tuple[Tag, int, int]] = []

    def add(self, expr: ca.MX, lo: float, hi: float, tag: Tag | None) -> None:
        start = sum(e.numel() for e in self.g)
        self.g.append(expr)
        n = expr.numel()
        self.lbg.append(np.full(n, lo))
        self.ubg.append(np.full(n, hi))
        if tag is not None:
            self.groups.append((tag, start, start + n))


def assemble(
    problem: Sizing,
    free: list[Free],
    scens: list[Scen],
    backoff: dict[Tag, float],
    box: tuple[np.ndarray, np.ndarray] | None = None,
) -> Assembly:
    """Build the sizing NLP of a problem over a set of scenarios.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of s.
    scens : list of Scen
        The scenarios to transcribe, each run's windows in time order.
    backoff : dict
        How far each limit is tightened, keyed (kind, axis name), as a fraction of the
        limit: "stroke", "peak limit" and "DRI" to 1 − backoff of it, and the gaps
        "no break" and "no bottoming" to −backoff of the stroke limit.
    box : (ndarray, ndarray) or None
        Bounds on the scaled design s within [0, 1] (a trust region), or None.

    Returns
    -------
    Assembly
        The NLP's variables, objective, constraints and bounds.
    """
    n = len(free)
    s_sx, eps_sx = ca.SX.sym("s", n), ca.SX.sym("eps")
    s, eps = ca.MX.sym("s", n), ca.MX.sym("eps")
    theta = (ca.vertcat(s_sx, eps_sx), ca.vertcat(s, eps))
    values = design_values(problem, free, s_sx)
    design = _design_terms(problem, values, s_sx, eps_sx)(s, eps)
    lo, hi = np.zeros(n), np.ones(n)
    if box is not None:
        lo, hi = np.maximum(lo, box[0]), np.minimum(hi, box[1])
    w: list[ca.MX] = [s]
    lbw: list[npt.ArrayLike] = [lo]
    ubw: list[npt.ArrayLike] = [hi]
    peak_scale = 10.0 * problem.g
    p_var = ca.MX.sym("P") if problem.objective == "peak_g" else None
    if p_var is not None:
        w.append(p_var)
        lbw.append([0.0])
        ubw.append([1e3])
    trajs: list[TrajectoryNLP] = []
    decels = []  # each scenario's occupant decelerations, the yield's included
    slices: list[slice] = []  # each trajectory's variables in w
    starts = {}  # scenario index -> its moving start time (MX)
    for k, (t_ref, lo_t, hi_t) in _cut_times(scens).items():
        u = ca.MX.sym("u")  # the cut's time, in units of _CUT_UNIT from t_ref
        w.append(u)
        lbw.append([(lo_t - t_ref) / _CUT_UNIT])
        ubw.append([(hi_t - t_ref) / _CUT_UNIT])
        starts[k] = t_ref + _CUT_UNIT * u
    x_max = None  # the largest distortion so far, fixed in a chained window (MX)
    con = _Constraints()
    add = con.add
    for k, sc in enumerate(scens):
        case = problem.load_cases[sc.case]
        axis = problem.axis(case.axis)
        seat = axis.seat(values[axis.name], problem.mass, eps_sx)
        pulse = scenario_pulse(case, sc.start)
        scen = Scenario(
            pulse,
            problem.mass,
            case.weight,
            sc.t_end,
            axis.stroke_limit,
            max(pulse.delta_v, abs(case.v0), 1.0),
            problem.g,
            v0=case.v0,
            knots=sc.knots,
            t0=sc.t0,
            dri=axis.dri_limit is not None,
        )
        args = theta
        if sc.chained:
            if k in starts:  # the previous window ends at the top its start is
                add(trajs[-1].z_end[1], 0.0, 0.0, None)
            scen, args, x_max = _chained(scen, theta, trajs[-1].z_end, x_max, sc)
        else:
            x_max = None
        span = None
        if k in starts or k + 1 in starts:
            span = (starts.get(k, sc.t0), starts.get(k + 1, sc.t_end))
        tr = transcribe(seat, scen, window_method(problem, sc), args, span)
        trajs.append(tr)
        at = sum(e.numel() for e in w)
        slices.append(slice(at, at + tr.w.numel()))
        w.append(tr.w)
        lbw.append(tr.lbw)
        ubw.append(tr.ubw)
        add(tr.defects, 0.0, 0.0, None)
        cut = backoff.get(("stroke", case.axis), 0.0)
        add(tr.stroke / axis.stroke_limit, -np.inf, 1.0 - cut, ("stroke", case.axis))
        decel = tr.decel
        if ("yield force", axis.name) in design:
            decel = ca.vertcat(decel, _yield_decel(design, axis.name, tr.stroke, problem))
        decels.append(decel)
        if p_var is not None:
            add(decel / peak_scale - p_var, -np.inf, 0.0, ("peak", case.axis))
        if axis.peak_limit is not None:
            cut = backoff.get(("peak limit", case.axis), 0.0)
            add(decel / axis.peak_limit, -np.inf, 1.0 - cut, ("peak limit", case.axis))
        if tr.dri is not None and axis.dri_limit is not None:  # (one holds if the other)
            cut = backoff.get(("DRI", case.axis), 0.0)
            add(tr.dri / axis.dri_limit, -np.inf, 1.0 - cut, ("DRI", case.axis))
        if ("break", axis.name) in design:
            gap = (tr.stroke - design[("break", axis.name)]) / axis.stroke_limit
            cut = backoff.get(("no break", case.axis), 0.0)
            add(gap, -np.inf, -cut, ("no break", case.axis))
        if axis.law == "crushable":  # the absorber must not bottom on the floor
            gap = (tr.stroke - design[("bottoming", axis.name)]) / axis.stroke_limit
            cut = backoff.get(("no bottoming", case.axis), 0.0)
            add(gap, -np.inf, -cut, ("no bottoming", case.axis))
    for axis in problem.axes:
        if ("plateau gap", axis.name) in design:
            gap = design[("plateau gap", axis.name)] / (problem.mass * peak_scale)
            add(gap, -np.inf, 0.0, ("plateau ≤ strength", axis.name))
    f = p_var if p_var is not None else design[("mass", "")]
    return Assembly(
        w=ca.vertcat(*w),
        lbw=np.concatenate(lbw),
        ubw=np.concatenate(ubw),
        f=f,
        g=ca.vertcat(*con.g),
        lbg=np.concatenate(con.lbg),
        ubg=np.concatenate(con.ubg),
        eps=eps,
        scens=scens,
        n_free=n,
        n_cuts=len(starts),
        peak_scale=peak_scale,
        groups=con.groups,
        trajs=trajs,
        decels=decels,
        slices=slices,
        starts=starts,
    )


def _cut_times(scens: list[Scen]) -> dict[int, tuple[float, float, float]]:
    """The windows that start at a deceleration's largest stroke (see
    :func:`seatopt.sizing.exact.run_windows`), by index: (the start design's cut time, the
    earliest and the latest the NLP may move it to).  The NLP puts each such cut where the
    previous window's velocity vanishes, so the memory the next window fixes is the
    distortion's true maximum at the solution's design: a cut left where the start design
    turns misplaces the top as the design moves, and a memoryless window run past its top
    retraces the plateau (measured on the three-axis seat: a cut 10 ms late sent the NLP's
    rebound 22 cm beyond the exact one by the second deceleration).  A cut stays within
    :data:`_CUT_RANGE` and the middle of its windows.  Cuts at an unloading before the
    largest stroke stay fixed: such a turn can vanish as the design moves (transport
    50 ft/s's seat unloads 0.2 mm past its elastic limit), and with it the vanishing
    velocity (IPOPT then ran out of iterations); a fixed cut a little early is still exact
    (see :data:`seatopt.sizing.local._CUT_MOVE`)."""
    out = {}
    for k, sc in enumerate(scens):
        if sc.chained and sc.at_top:
            prev = scens[k - 1]
            lo = max(sc.t0 - _CUT_RANGE, 0.5 * (prev.t0 + sc.t0))
            hi = min(sc.t0 + _CUT_RANGE, 0.5 * (sc.t0 + sc.t_end))
            out[k] = (sc.t0, lo, hi)
    return out


def _chained(
    scen: Scenario,
    theta: tuple[ca.SX, ca.MX],
    z_prev: ca.MX,
    x_max: ca.MX | None,
    sc: Scen,
) -> tuple[Scenario, tuple[ca.SX, ca.MX], ca.MX]:
    """A window that continues from the previous one's end state ``z_prev`` (MX, scaled;
    the windows of a run share their scales): the state and the fixed largest distortion
    enter the window's interval function as extra symbols, the distortion at its start
    if it starts at an unloading, else the previous window's (see
    :func:`seatopt.sizing.exact.run_windows`).

    Chaining makes the later windows' start states exact functions of the design inside
    the NLP.  A first-order model of them from exact runs missed by 5 mm for a scaled
    strength step of 0.01 on the three-axis seat's second deceleration (0.5 s of rebound
    and free flight amplify the sensitivity), so its rounds never settled.
    """
    z_sym, m_sym = ca.SX.sym("z0", z_prev.numel()), ca.SX.sym("x_max")
    if sc.at_unloading or x_max is None:
        x_max = z_prev[0] * scen.x_scale
    scen = replace(scen, z0=z_sym, x_max=m_sym)
    args = (ca.vertcat(theta[0], m_sym, z_sym), ca.vertcat(theta[1], x_max, z_prev))
    return scen, args, x_max


Term = ca.SX | float  # a design-only expression, symbolic in (s, ε) or a number


def _design_terms(
    problem: Sizing, values: dict, s_sx: ca.SX, eps_sx: ca.SX
) -> Callable[[ca.MX, ca.MX], dict[Tag, ca.MX]]:
    """The design-only expressions, keyed (name, axis), as one SX function of (s, ε)."""
    terms: dict[Tag, Term] = {}
    for axis in problem.axes:
        v = values[axis.name]
        seat = axis.seat(v, problem.mass, eps_sx)
        if isinstance(seat, ElasticPlastic) and "plateau" in v:  # (law "elastic-plastic")
            terms[("plateau gap", axis.name)] = v["plateau"] - seat.strength
            if is_symbolic(v["plateau"], seat.strength) or v["plateau"] < seat.strength:
                terms[("yield force", axis.name)] = seat.strength
                terms[("yield distortion", axis.name)] = seat.slack + seat.elastic_limit
                terms[("yield width", axis.name)] = seat.smoothing
        if is_symbolic(seat.break_stroke) or math.isfinite(seat.break_stroke):
            terms[("break", axis.name)] = seat.break_stroke
        if axis.law == "crushable":
            terms[("bottoming", axis.name)] = seat.bottoming_stroke
    if problem.objective == "mass":
        terms[("mass", "")] = seat_mass(problem, values)
    keys = list(terms)
    fn = ca.Function("design", [s_sx, eps_sx], [ca.vertcat(*[terms[k] for k in keys])])

    def call(s: ca.MX, eps: ca.MX) -> dict[Tag, ca.MX]:
        out = fn(s, eps)
        return {k: out[i] for i, k in enumerate(keys)}

    return call


def _yield_decel(design: dict[Tag, ca.MX], axis: str, stroke: ca.MX, problem: Sizing) -> ca.MX:
    """The deceleration a seat whose plateau lies below its strength holds at the instant
    it yields, F_d/m where the distortion passes x_d (a logistic step of the seat's
    smoothing band, at every evaluation point).  The force drops to the plateau right
    after, so no evaluation point of the trajectory sits on that peak: without this term
    the NLP's peak misses it by up to the strength's excess over the plateau."""
    step = 0.5 * (1 + ca.tanh((stroke - design[("yield distortion", axis)])
                              / (2 * design[("yield width", axis)])))  # fmt: skip
    return design[("yield force", axis)] / problem.mass * step
