"""The sizing NLP: each scenario (a load case at one secondary start, one window of its run)
transcribed by :mod:`seatopt.sizing.transcribe`, joined into one CasADi problem with the
design's own terms, solved by IPOPT with a wide then a narrow smoothing band.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from functools import partial

import casadi as ca
import numpy as np

from .. import interrupt
from ..physics import pulses
from ..physics.backend import is_symbolic
from ..physics.dri import spine_response
from ..physics.simulate import simulate
from .exact import Exact, same_maximum, scenario_pulse
from .model import Free, LoadCase, Sizing, design_values, seat_mass
from .transcribe import Scenario, enough_intervals, transcribe

__all__ = [
    "NLP",
    "Scen",
    "CONVERGED",
    "EPS",
    "NARROW_ITER",
    "scenarios",
    "cuts_differ",
    "relative_size",
]


@dataclass
class Scen:
    case: int
    start: float | None
    t_end: float
    knots: tuple[float, ...] = ()
    t0: float = 0.0
    cut: bool = False  # one of the run's windows cut at unloadings (see _windows)
    at_unloading: bool = False  # it starts at a cut where the seat unloads
    chained: bool = False  # it starts from the previous scenario's end state
    sequence: bool = False  # a window of a sequence of decelerations (see _case_scens)
    at_top: bool = False  # it starts at a deceleration's largest stroke (see _cut_times)


def _method(problem: Sizing, sc: Scen):
    """The scenario's transcription: a later deceleration's first window, which holds
    the free flight after the rebound and the impact that ends it, twice the intervals
    (at 60, IPOPT failed in 600 iterations from the three-axis seat's best start; at 120
    it converged in 37)."""
    if sc.sequence and sc.chained and not sc.at_unloading:
        return replace(problem.method, intervals=2 * problem.method.intervals)
    return problem.method


_CUT_UNIT = 1e-2  # s; the scale of a moving cut's time in the NLP


_CUT_RANGE = 3e-2  # s; how far a cut may move from where the start design's run has it


def _cut_times(scens: list[Scen]) -> dict[int, tuple[float, float, float]]:
    """The windows that start at a deceleration's largest stroke (see :func:`_windows`),
    by index: (the start design's cut time, the earliest and the latest the NLP may move
    it to).  The NLP puts each such cut where the previous window's velocity vanishes, so
    the memory the next window fixes is the distortion's true maximum at the solution's
    design: a cut left where the start design turns misplaces the top as the design
    moves, and a memoryless window run past its top retraces the plateau (measured on the
    three-axis seat: a cut 10 ms late sent the NLP's rebound 22 cm beyond the exact one
    by the second deceleration).  A cut stays within :data:`_CUT_RANGE` and the middle of
    its windows.  Cuts at an unloading before the largest stroke stay fixed: such a turn
    can vanish as the design moves (transport 50 ft/s's seat unloads 0.2 mm past its
    elastic limit), and with it the vanishing velocity (IPOPT then ran out of
    iterations); a fixed cut a little early is still exact (see :data:`_CUT_MOVE`)."""
    out = {}
    for k, sc in enumerate(scens):
        if sc.chained and sc.at_top:
            prev = scens[k - 1]
            lo = max(sc.t0 - _CUT_RANGE, 0.5 * (prev.t0 + sc.t0))
            hi = min(sc.t0 + _CUT_RANGE, 0.5 * (sc.t0 + sc.t_end))
            out[k] = (sc.t0, lo, hi)
    return out


def _chained(scen: Scenario, theta: tuple, z_prev: ca.MX, x_max, sc: Scen):
    """A window that continues from the previous one's end state ``z_prev`` (MX, scaled;
    the windows of a run share their scales): the state and the fixed largest distortion
    enter the window's interval function as extra symbols, the distortion at its start
    if it starts at an unloading, else the previous window's (see :func:`_windows`).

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


class _IterationCap(ca.Callback):
    """IPOPT's iteration callback, stopping a solve after the iterations it is armed with
    (:meth:`arm`): one solver then serves solves of different caps (the wide stage, and
    the narrow stage at :data:`_NARROW_CAP` or :data:`NARROW_ITER`), where a solver per
    cap costs another IPOPT build (15-30 ms) for every NLP.  IPOPT then reports
    ``User_Requested_Stop``, which the driver treats as not converged.  It also stops a
    solve past the solve's deadline (the time budget of its local solves).  Called every
    :attr:`STEP` iterations: every iteration cost 0.35 ms of Python (5 % of an
    iteration at 60 intervals)."""

    STEP = 10

    def __init__(self, nx: int, ng: int, n_p: int):
        ca.Callback.__init__(self)
        self._sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "f": 1, "lam_p": n_p}
        self.limit: int | None = None
        self.deadline = math.inf
        self.count = 0
        self.construct("iteration_cap", {})

    def arm(self, limit: int | None, deadline: float = math.inf) -> None:
        if limit is not None and limit % self.STEP:
            raise ValueError(f"iteration cap {limit} is not a multiple of {self.STEP}")
        # IPOPT calls back at iterations 0, STEP, 2 STEP, ...: count is the iteration.
        self.limit, self.count, self.deadline = limit, -self.STEP, deadline

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "ret"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self._sizes[ca.nlpsol_out(i)], 1)

    def eval(self, arg):
        self.count += self.STEP
        late = time.process_time() > self.deadline
        return [float(late or (self.limit is not None and self.count >= self.limit))]


class NLP:
    """The NLP of a problem over a set of scenarios (load case, secondary timing).

    Design-only expressions (the objective, the plateau ordering, break and bottoming
    strokes) are traced once in SX as functions of the scaled design s and the smoothing
    ε; each scenario's trajectory is a mapped SX interval function (:func:`transcribe`);
    the NLP that joins them is an MX graph, which CasADi differentiates and IPOPT solves
    without expanding it, so building it costs milliseconds.
    """

    def __init__(
        self,
        problem: Sizing,
        free: list[Free],
        scens: list[Scen],
        backoff: dict,
        options: dict | None = None,
        box: tuple | None = None,
        probe: bool = False,
    ):
        self.problem, self.free, self.scens = problem, free, scens
        self.probe = probe  # a probe only tells a basin: no narrow stage (see solve())
        self.args = (backoff, options, box)  # to rebuild it on another mesh (polish)
        n = len(free)
        s_sx, eps_sx = ca.SX.sym("s", n), ca.SX.sym("eps")
        s, eps = ca.MX.sym("s", n), ca.MX.sym("eps")
        theta = (ca.vertcat(s_sx, eps_sx), ca.vertcat(s, eps))
        values = design_values(problem, free, s_sx)
        design = _design_terms(problem, values, s_sx, eps_sx)(s, eps)
        lo, hi = np.zeros(n), np.ones(n)
        if box is not None:
            lo, hi = np.maximum(lo, box[0]), np.minimum(hi, box[1])
        w, lbw, ubw = [s], [lo], [hi]
        peak_scale = 10.0 * problem.g
        if problem.objective == "peak_g":
            p_var = ca.MX.sym("P")
            w.append(p_var)
            lbw.append([0.0])
            ubw.append([1e3])
        self.groups: list[tuple[tuple[str, str], int, int]] = []
        self.trajs = []
        decels = []  # each scenario's occupant decelerations, the yield's included
        self._slices: list[slice] = []  # each trajectory's variables in w
        starts = {}  # scenario index -> its moving start time (MX)
        for k, (t_ref, lo_t, hi_t) in _cut_times(scens).items():
            u = ca.MX.sym("u")  # the cut's time, in units of _CUT_UNIT from t_ref
            w.append(u)
            lbw.append([(lo_t - t_ref) / _CUT_UNIT])
            ubw.append([(hi_t - t_ref) / _CUT_UNIT])
            starts[k] = t_ref + _CUT_UNIT * u
        self.n_cuts = len(starts)
        x_max = None  # the largest distortion so far, fixed in a chained window (MX)
        g, lbg, ubg = [], [], []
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
                    self._add(g, lbg, ubg, self.trajs[-1].z_end[1], 0.0, 0.0, None)
                scen, args, x_max = _chained(scen, theta, self.trajs[-1].z_end, x_max, sc)
            else:
                x_max = None
            span = None
            if k in starts or k + 1 in starts:
                span = (starts.get(k, sc.t0), starts.get(k + 1, sc.t_end))
            tr = transcribe(seat, scen, _method(problem, sc), args, span)
            self.trajs.append(tr)
            at = sum(e.numel() for e in w)
            self._slices.append(slice(at, at + tr.w.numel()))
            w.append(tr.w)
            lbw.append(tr.lbw)
            ubw.append(tr.ubw)
            add = partial(self._add, g, lbg, ubg)
            add(tr.defects, 0.0, 0.0, None)
            cut = backoff.get(("stroke", case.axis), 0.0)
            add(tr.stroke / axis.stroke_limit, -np.inf, 1.0 - cut, ("stroke", case.axis))
            decel = tr.decel
            if ("yield force", axis.name) in design:
                decel = ca.vertcat(decel, _yield_decel(design, axis.name, tr.stroke, problem))
            decels.append(decel)
            if problem.objective == "peak_g":
                add(decel / peak_scale - p_var, -np.inf, 0.0, ("peak", case.axis))
            if axis.peak_limit is not None:
                cut = backoff.get(("peak limit", case.axis), 0.0)
                add(decel / axis.peak_limit, -np.inf, 1.0 - cut, ("peak limit", case.axis))
            if tr.dri is not None:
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
                self._add(g, lbg, ubg, gap, -np.inf, 0.0, ("plateau ≤ strength", axis.name))
        f = p_var if problem.objective == "peak_g" else design[("mass", "")]
        self.w = ca.vertcat(*w)
        self.lbw, self.ubw = np.concatenate(lbw), np.concatenate(ubw)
        self.lbg, self.ubg = np.concatenate(lbg), np.concatenate(ubg)
        self._nlp = {"x": self.w, "f": f, "g": ca.vertcat(*g), "p": eps}
        self._options = options or {}
        self._solvers: dict[str, ca.Function] = {}
        self._cap = _IterationCap(self.w.numel(), self.lbg.size, 1)
        self.n_free = n
        self.peak_scale = peak_scale
        outputs = [
            y
            for t, decel in zip(self.trajs, decels, strict=True)
            for y in (t.stroke, decel, ca.MX(0) if t.dri is None else t.dri)
        ]
        self._outputs = ca.Function("out", [self.w, eps], outputs)
        t0s = [starts.get(k, ca.MX(sc.t0)) for k, sc in enumerate(scens)]
        self._starts = ca.Function("starts", [self.w], [ca.vertcat(*t0s)])
        inputs = [ca.MX(x) for t in self.trajs for x in t.inputs]
        self._inputs = ca.Function("inputs", [self.w, eps], inputs)
        self._defects = ca.Function("defects", [self.w, eps], [t.defects for t in self.trajs])
        self.eps_final = EPS[0]
        self.deadline = math.inf  # IPOPT stops past it (see _IterationCap)

    def set_backoff(self, backoff: dict) -> None:
        """Tighten the limits in place: the constraint groups' upper bounds (see
        :func:`_back_off`); the NLP's structure, and so its solvers, stay."""
        for (kind, axis), lo, hi in self.groups:
            cut = backoff.get((kind, axis), 0.0)
            if kind in ("stroke", "peak limit", "DRI"):
                self.ubg[lo:hi] = 1.0 - cut
            elif kind in ("no bottoming", "no break"):
                self.ubg[lo:hi] = -cut

    def _add(self, g, lbg, ubg, expr, lo, hi, tag):
        start = sum(e.numel() for e in g)
        g.append(expr)
        n = expr.numel()
        lbg.append(np.full(n, lo))
        ubg.append(np.full(n, hi))
        if tag is not None:
            self.groups.append((tag, start, start + n))

    def _solver(self, kind: str) -> ca.Function:
        """IPOPT, built on first use: ``warm`` starts with a small barrier parameter at the
        given point (the start is an exact trajectory of a good design: a large barrier
        would first push it far into the interior and cost hundreds of iterations);
        ``cold`` is IPOPT's default adaptive barrier, the fallback.  From a settled start
        (:meth:`guess`) the warm solves of the shipped problems take at most 120
        iterations; one that fails to converge within :data:`WARM_ITER` is given up.
        Shorter caps (the narrow stage's) come from the iteration callback
        (:class:`_IterationCap`), on the same solver."""
        if kind not in self._solvers:
            opts = {
                "ipopt.print_level": 0,
                "ipopt.sb": "yes",  # no banner
                "print_time": 0,
                "ipopt.tol": 1e-8,
                # MUMPS's own automatic scaling of the KKT matrix can send a crushable
                # seat's sequence NLP into delayed pivots that exhaust its workspace: IPOPT
                # then refactorises with ever more memory, minutes inside one iteration
                # where no deadline is checked.  IPOPT's gradient scaling of the NLP is
                # enough (the random suite solves to the same optima without MUMPS's).
                "ipopt.mumps_scaling": 0,
                "ipopt.max_iter": 600 if kind == "cold" else WARM_ITER,
                **(_WARM if kind != "cold" else {"ipopt.mu_strategy": "adaptive"}),
                **self._options,
                "iteration_callback": self._cap,
                "iteration_callback_step": _IterationCap.STEP,
            }
            if math.isfinite(self.deadline):  # IPOPT's own clock, checked every iteration
                opts["ipopt.max_cpu_time"] = max(self.deadline - time.process_time(), 0.05)
            self._solvers[kind] = ca.nlpsol("sizing", "ipopt", self._nlp, opts)
        return self._solvers[kind]

    def guess(self, s0: np.ndarray) -> np.ndarray:
        """Initial point: design s0 and trajectories from its exact simulation, settled
        onto the NLP's own model (:meth:`_settled`)."""
        problem = self.problem
        values = design_values(problem, self.free, s0)
        parts = [np.asarray(s0, dtype=float)]
        peak = 0.0
        trajs = []
        for sc in self.scens:
            case = problem.load_cases[sc.case]
            axis = problem.axis(case.axis)
            seat = axis.seat(values[axis.name], problem.mass, 1e-4)
            tr = simulate(
                seat,
                scenario_pulse(case, sc.start),
                mass=problem.mass,
                weight=case.weight,
                v0=case.v0,
                g=problem.g,
                t_end=sc.t_end,
                dt_out=sc.t_end / 2000,
            )
            peak = max(peak, tr.peak)
            trajs.append(tr)
        if problem.objective == "peak_g":
            parts.append([peak / self.peak_scale])
        parts.append(np.zeros(self.n_cuts))  # the cuts where the start design has them
        for tr, t in zip(trajs, self.trajs, strict=True):
            spine = spine_response(tr.t, tr.occupant) if t.dri is not None else None
            parts.append(t.guess(tr.t, tr.x, tr.v, spine))
        return self._settled(np.concatenate(parts))

    def _settled(self, w: np.ndarray) -> np.ndarray:
        """The guess w with its trajectories settled onto the NLP's own model (see
        :func:`seatopt.sizing.transcribe._settler`), window after window, and the peak variable
        lifted to the model's peak there.  A window whose settling leaves larger defects
        than its samples (Newton failed) keeps them, and so do the windows chained to
        it."""
        eps = EPS[0]
        out = w.copy()
        for k, (t, at) in enumerate(zip(self.trajs, self._slices, strict=True)):
            z0, hs, acc, theta = self._inputs(out, eps)[4 * k : 4 * k + 4]
            trial = out.copy()
            trial[at] = t.settle(z0, hs, acc, theta, out[at])
            if not self._defect(trial, eps, k) <= self._defect(out, eps, k):
                break
            out = trial
        if self.problem.objective == "peak_g":
            values = self._outputs(out, eps)
            peak = max(float(ca.mmax(values[3 * k + 1])) for k in range(len(self.trajs)))
            out[self.n_free] = peak / self.peak_scale
        return out

    def _defect(self, w: np.ndarray, eps: float, k: int) -> float:
        """The largest scaled defect of trajectory k at w."""
        return float(np.max(np.abs(np.array(self._defects(w, eps)[k])), initial=0.0))

    def solve(self, w0: np.ndarray, fallback: bool = True) -> tuple[np.ndarray, dict]:
        """Solve from w0 on the wide band (ε = 5e-3) with the warm-start barrier; if IPOPT
        does not converge (and ``fallback``), by continuation ε = 0.05 → 5e-3 with the
        default adaptive barrier.  A converged solve then takes the narrow stage
        (:meth:`narrow`, ε = 1e-4), except for a probe, a sequence's windows (deferred,
        see :attr:`defers_narrow`) and windows cut at an unloading."""
        w, stats = self._run("warm", w0, EPS[0])
        if fallback and stats["return_status"] not in CONVERGED:
            w, _ = self._run("cold", w0, 0.05)
            w, stats = self._run("cold", w, EPS[0])
        # Windows cut at unloadings (see _windows) start on a kink of the memory law, where
        # the narrow band costs IPOPT 50-90 iterations instead of 10-20.  Measured on
        # transport 50 and 130 ft/s: 2.2 s of 3.5 s of IPOPT, for 0.005 % of objective.
        # A sequence's narrow stage waits until a round fails to verify (see narrow()).
        # A probe's answer only ranks its basin: the narrow band's 1e-4 is wasted on it.
        narrow = not (self.probe or any(sc.at_unloading or sc.sequence for sc in self.scens))
        self.eps_final = EPS[0]
        if narrow and stats["return_status"] in CONVERGED:
            # Narrower still: with the mesh's knots at the exact kinks, the softplus band
            # then lies inside one interval and the NLP's optimum converges to the exact
            # one instead of stopping ~1e-4 short of it (the 0.005 band's own error).
            return self.narrow(w) or (w, stats)
        return w, stats

    def narrow(self, w: np.ndarray, cap: int | None = None) -> tuple[np.ndarray, dict] | None:
        """The narrow ε = 1e-4 stage from a wide solution w, at most ``cap`` iterations
        (default :data:`_NARROW_CAP`; None if IPOPT does not converge within them)."""
        cap = _NARROW_CAP if cap is None else cap
        w_fine, fine = self._run("warm", w, EPS[1], cap)
        if fine["return_status"] not in CONVERGED:
            return None
        self.eps_final = EPS[1]
        return w_fine, fine

    @property
    def defers_narrow(self) -> bool:
        """Whether a round should try :meth:`narrow` when it fails to verify."""
        sequence = any(sc.sequence for sc in self.scens)
        return sequence and not self.probe and self.eps_final == EPS[0]

    def _run(self, kind: str, w0: np.ndarray, eps: float, cap: int | None = None):
        """One IPOPT solve from w0 at smoothing eps, stopped after ``cap`` iterations if
        given (else at the solver's own limit): (w, stats)."""
        solver = self._solver(kind)
        self._cap.arm(cap, self.deadline)
        with interrupt.watching():  # IPOPT stopped on Ctrl-C is not a failed solve
            sol = solver(x0=w0, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg, p=eps)
        stats = dict(solver.stats())
        stats["lam_g"] = np.array(sol["lam_g"]).ravel()
        stats["lam_x"] = np.array(sol["lam_x"]).ravel()[: self.n_free]
        stats["f"] = float(sol["f"])
        return np.array(sol["x"]).ravel(), stats

    def starts(self, w: np.ndarray) -> list[float]:
        """Where the solution's windows start: the moving cuts where it put them."""
        return [float(t) for t in np.array(self._starts(w)).ravel()]

    def figures(self, w: np.ndarray) -> dict[int, tuple[float, float, float]]:
        """The NLP's own largest stroke (m), peak (m/s²) and DRI (0 if not modelled) of
        each load case, over its scenarios."""
        out: dict[int, tuple[float, float, float]] = {}
        values = self._outputs(w, self.eps_final)
        for k, sc in enumerate(self.scens):
            new = [float(ca.mmax(values[3 * k + j])) for j in range(3)]
            old = out.get(sc.case, (-math.inf,) * 3)
            out[sc.case] = tuple(max(a, b) for a, b in zip(old, new, strict=True))
        return out


CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


EPS = (5e-3, 1e-4)  # kink smoothing of the NLP, as a fraction of the elastic distortion


# A sequence's later deceleration meets the seat after the rebound and free flight, whose
# re-contact moves across the mesh with the design: where it moved far from its knot, the
# narrow band cost IPOPT its 600 iterations (measured on the three-axis seat), and where
# it did not, 10-30.  A sequence's narrow stage runs only for a round that the wide band
# fails to verify (its error in the rebound reaches ~1 mm), with NARROW_ITER.
NARROW_ITER = 60


# A single window's narrow stage converges in a few dozen iterations on the shipped
# problems; one that needs more than the cap has failed, and the wide answer is kept.
_NARROW_CAP = 50


_WARM = {
    "ipopt.mu_strategy": "monotone",
    "ipopt.mu_init": 1e-4,
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_mult_bound_push": 1e-6,
}


WARM_ITER = 200


def _design_terms(problem: Sizing, values: dict, s_sx, eps_sx) -> dict:
    """The design-only expressions, keyed (name, axis), as one SX function of (s, ε)."""
    terms: dict[tuple[str, str], object] = {}
    for axis in problem.axes:
        v = values[axis.name]
        seat = axis.seat(v, problem.mass, eps_sx)
        if axis.law == "elastic-plastic" and "plateau" in v:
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

    def call(s, eps) -> dict:
        out = fn(s, eps)
        return {k: out[i] for i, k in enumerate(keys)}

    return call


def _yield_decel(design: dict, axis: str, stroke, problem: Sizing):
    """The deceleration a seat whose plateau lies below its strength holds at the instant
    it yields, F_d/m where the distortion passes x_d (a logistic step of the seat's
    smoothing band, at every evaluation point).  The force drops to the plateau right
    after, so no evaluation point of the trajectory sits on that peak: without this term
    the NLP's peak misses it by up to the strength's excess over the plateau."""
    step = 0.5 * (1 + ca.tanh((stroke - design[("yield distortion", axis)])
                              / (2 * design[("yield width", axis)])))  # fmt: skip
    return design[("yield force", axis)] / problem.mass * step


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


def scenarios(problem: Sizing, exact: list[Exact], extra=(), cut=False) -> list[Scen]:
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
    """The largest window's transcription in the NLP from a start's exact runs, in single
    transcriptions of ``problem.method.intervals``: a later deceleration's flight window
    has twice the intervals, a long record's window one node per corner."""
    sizes = [_window_intervals(problem, sc) for sc in scenarios(problem, exact)]
    return max(sizes, default=0) / problem.method.intervals


def _window_intervals(problem: Sizing, sc: Scen) -> int:
    pulse = scenario_pulse(problem.load_cases[sc.case], sc.start)
    corners = sum(sc.t0 < c < sc.t_end for c in pulse.corners())
    return enough_intervals(_method(problem, sc).intervals, corners)


def cuts_differ(exact: list[Exact], scens: list[Scen]) -> bool:
    """Whether the exact run at some scenario's timing unloads before its largest stroke
    (see :func:`_windows`)."""
    for sc in scens:
        runs = exact[sc.case].runs
        if not runs.spine and len(runs.windows(sc.start, True)) != len(runs.windows(sc.start)):
            return True
    return False
