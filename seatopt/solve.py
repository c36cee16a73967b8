"""Optimal seat sizing: NLP assembly, worst-timing exchange, multi-start, verification.

A sizing problem chooses the free parameters of each axis's seat (strength, natural
frequency, plateau force, break stroke, crush force, ...) to minimise the seat's mass or the
worst peak occupant deceleration over its load cases, subject to the stroke available, a
tolerance on the peak and "the seat must not break".  Each load case's trajectory is
transcribed by :mod:`seatopt.transcribe`; IPOPT solves the NLP with exact Hessians.

The answer is always judged by the exact simulator: its figures come from the batch
simulator (:mod:`seatopt.batch`), the NLP's windows and knots from the reference
trajectories (:mod:`seatopt.simulate`) at the starts that matter.

1. **Multi-start.** A coarse grid of designs is screened by exact simulation; the best few
   (feasible first, then by objective) start the NLP.
2. **Continuation.** Each start is solved with wide kink smoothing, then narrow.
3. **Exchange over the pulse family.** For a load case whose secondary pulse may start
   anywhere, the NLP first sees a few timings; the design's worst start, found to 1e-6 s
   by :func:`seatopt.batch.worst_case`, is added, until no start is worse than the NLP
   believes.
4. **Verification and back-off.** The optimum is re-simulated exactly.  Where the exact
   stroke or peak exceeds a limit (the smooth model is not the exact one), that limit is
   tightened in the NLP by the excess and the problem re-solved.  A result is ``optimal``
   only if the exact figures agree with the NLP's (0.5 % in peak, 1 mm in stroke) and
   meet every constraint; otherwise ``unverified``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import partial
from itertools import product

import casadi as ca
import numpy as np
from scipy.optimize import OptimizeResult

from . import batch, interrupt, pulses, seats
from .backend import is_symbolic
from .dri import spine_response
from .family import StrengthFamily
from .simulate import simulate
from .transcribe import Collocation, Scenario, transcribe

__all__ = [
    "Var",
    "Axis",
    "LoadCase",
    "MassModel",
    "Sizing",
    "SizingResult",
    "solve",
    "worth_text",
    "FAMILIES",
]

G0 = 9.80665


@dataclass(frozen=True)
class Var:
    """A design variable: a value in [lo, hi] (SI), optionally with an initial guess."""

    lo: float
    hi: float
    initial: float | None = None

    def __post_init__(self):
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo < self.hi):
            raise ValueError(f"design variable: need finite min < max, got [{self.lo}, {self.hi}]")


FAMILIES: dict[str, tuple[str, ...]] = {
    "elastic": ("natural_frequency",),
    "elastic-plastic": ("strength", "natural_frequency", "plateau", "break_stroke"),
    "duplex": ("natural_frequency", "preload", "soft_frequency"),
    "crushable": ("crush_force", "stroke"),
}
"""The designable parameters of each force-law family (SI: N, Hz, m)."""


@dataclass(frozen=True)
class Axis:
    """One axis of the seat: its family and parameters (floats fixed, :class:`Var` free).

    ``stroke_limit`` is the space available (m), ``peak_limit`` the occupant tolerance
    (m/s², or None), ``dri_limit`` a limit on the Dynamic Response Index (or None).
    ``plateau`` defaults to the strength, ``break_stroke`` to never.
    """

    name: str
    law: str
    params: dict[str, float | Var]
    stroke_limit: float
    peak_limit: float | None = None
    dri_limit: float | None = None  # Dynamic Response Index (seatopt.dri), vertical axes
    family: StrengthFamily | None = None  # strength follows the natural frequency
    hardening: float = 0.0
    stiffness: float = 1.0e7  # crushable onset stiffness
    slack: float = 0.0
    damping_ratio: float = 0.0

    def __post_init__(self):
        if self.law not in FAMILIES:
            raise ValueError(f"axis {self.name}: law must be one of {list(FAMILIES)}")
        unknown = set(self.params) - set(FAMILIES[self.law])
        if self.family is not None:
            if self.law != "elastic-plastic" or "strength" in self.params:
                raise ValueError(
                    f"axis {self.name}: a strength family sets an elastic-plastic seat's "
                    "strength from its natural frequency: give no strength beside it"
                )
            f_n = self.params.get("natural_frequency")
            if isinstance(f_n, Var):
                self.family.check_bounds(f_n.lo, f_n.hi, f"axis {self.name}: natural_frequency")
        if unknown:
            raise ValueError(
                f"axis {self.name}: {sorted(unknown)} are not parameters of a {self.law} "
                f"seat (those are {list(FAMILIES[self.law])})"
            )

    def seat(self, values: dict, mass: float, eps) -> seats.ForceLaw:
        """The force law for parameter ``values`` (floats or SX); smoothing ε·x_d."""
        common = dict(slack=self.slack, damping_ratio=self.damping_ratio)
        v = values
        if self.law == "elastic":
            k = (2 * math.pi * v["natural_frequency"]) ** 2 * mass
            return seats.Elastic(k=k, smoothing=eps * 0.01, **common)
        if self.law == "elastic-plastic":
            k = (2 * math.pi * v["natural_frequency"]) ** 2 * mass
            f_d = self.family(v["natural_frequency"]) if self.family else v["strength"]
            return seats.ElasticPlastic(
                k=k,
                strength=f_d,
                plateau=v.get("plateau", f_d),
                hardening=self.hardening,
                break_at=v.get("break_stroke", math.inf),
                smoothing=eps * f_d / k,
                **common,
            )
        if self.law == "duplex":
            k1 = (2 * math.pi * v["natural_frequency"]) ** 2 * mass
            k2 = (2 * math.pi * v["soft_frequency"]) ** 2 * mass
            return seats.Duplex(
                k1=k1, preload=v["preload"], k2=k2, smoothing=eps * v["preload"] / k1, **common
            )
        f_c = v["crush_force"]
        return seats.Crushable(
            crush_force=f_c,
            stroke=v.get("stroke", self.stroke_limit),
            k=self.stiffness,
            smoothing=eps * f_c / self.stiffness,
            **common,
        )


@dataclass(frozen=True)
class LoadCase:
    """A pulse met on one axis; ``worst`` makes the secondary pulse's start a free
    parameter of the pulse family, at its worst for the design."""

    name: str
    axis: str
    pulse: pulses.Pulse
    worst: bool = False
    weight: bool = False
    v0: float = 0.0


@dataclass(frozen=True)
class MassModel:
    """Seat mass = base + Σ over axes (per_strength·F + capacity/SEA + per_stiffness·k), SI.

    ``base`` is the seat's own frame, counted once however many axes it has; F is an
    axis's strength (crush force, preload) and the capacity its energy absorbed beyond the
    elastic limit up to breaking or bottoming.
    """

    base: float = 0.0
    per_strength: float = 0.0
    sea: float = math.inf
    per_stiffness: float = 0.0

    def axis_mass(self, seat: seats.ForceLaw, capacity):
        """The mass one axis adds to the base."""
        strength = getattr(seat, "strength", None)
        if strength is None:
            strength = getattr(seat, "crush_force", getattr(seat, "preload", 0.0))
        absorber = 0.0 if math.isinf(self.sea) else capacity / self.sea
        return self.per_strength * strength + absorber + self.per_stiffness * seat.stiffness


@dataclass(frozen=True)
class Sizing:
    """A sizing problem: axes, load cases, occupant and objective."""

    axes: tuple[Axis, ...]
    load_cases: tuple[LoadCase, ...]
    mass: float = 90.718474
    objective: str = "peak_g"
    mass_model: MassModel = field(default_factory=MassModel)
    method: object = field(default_factory=lambda: Collocation(intervals=60))
    g: float = G0
    polish: bool = False  # one more round with the mesh's knots at the answer's kinks

    def axis(self, name: str) -> Axis:
        for a in self.axes:
            if a.name == name:
                return a
        raise ValueError(f"load case axis {name!r} is not one of the problem's axes")


class SizingResult(OptimizeResult):
    """The answer (an :class:`scipy.optimize.OptimizeResult`).

    Attributes: ``status`` (optimal / infeasible / unverified / failed), ``objective``
    {name, value, unit}, ``design`` {axis: {parameter: SI value}}, ``load_cases`` (exact
    figures per case, with the worst secondary start), ``nlp`` (the NLP's own figures),
    ``verified``, ``active`` (active constraints with multipliers), ``solve_time_s``.
    """


# --------------------------------------------------------------------------- internals


@dataclass
class _Free:
    axis: str
    name: str
    var: Var

    def value(self, s):
        return self.var.lo + (self.var.hi - self.var.lo) * s


def _free_variables(problem: Sizing) -> list[_Free]:
    return [
        _Free(a.name, k, v)
        for a in problem.axes
        for k, v in a.params.items()
        if isinstance(v, Var)
    ]


def _values(problem: Sizing, free: list[_Free], s) -> dict[str, dict]:
    out = {
        a.name: {k: v for k, v in a.params.items() if not isinstance(v, Var)} for a in problem.axes
    }
    for i, f in enumerate(free):
        out[f.axis][f.name] = f.value(s[i])
    return out


def _worst_timing(case: LoadCase) -> bool:
    """Whether the load case's secondary pulse may start anywhere (its worst start)."""
    return case.worst and isinstance(case.pulse, pulses.Composite) and bool(case.pulse.secondaries)


def _scenario_pulse(case: LoadCase, start: float | None) -> pulses.Pulse:
    if start is None:
        return case.pulse
    return case.pulse.with_secondary_start(start)


class _Runs:
    """The reference trajectories of one design on one load case, run on demand at a
    secondary start and kept: the NLP's windows and knots come from them, while every
    figure the solver judges by comes from the batch simulator (:func:`_exact_case`)."""

    def __init__(self, problem: Sizing, values: dict, case: LoadCase):
        self.problem, self.values, self.case = problem, values, case
        self.spine = problem.axis(case.axis).dri_limit is not None
        self._runs: dict = {}

    def trajectory(self, start: float | None):
        key = None if start is None else round(float(start), 12)
        if key not in self._runs:
            self._runs[key] = _run(self.problem, self.values, self.case, start)
        return self._runs[key]

    def kinks(self, start: float | None) -> tuple[float, ...]:
        """The times of the run's events (the mesh's knots)."""
        return tuple(e.t for e in self.trajectory(start).events)

    def windows(self, start: float | None, split: bool = False) -> list[_Window]:
        """The run's windows (:func:`_windows`); ``split`` cuts them at unloadings too,
        except with a spine model, whose states a cut would restart."""
        tr = self.trajectory(start)
        return _windows(_scenario_pulse(self.case, start), tr, split and not self.spine)


@dataclass
class _Exact:
    """Exact figures of one design on one load case, at the worst secondary start where the
    secondary may start anywhere (:func:`seatopt.batch.worst_case`)."""

    peak: float
    stroke: float
    broke: bool
    post_elastic: float
    bottomed: bool
    peak_start: float | None  # the start of the largest peak
    stroke_start: float | None  # the start of the largest stroke
    runs: _Runs  # the reference trajectories, on demand
    dri: float = 0.0  # the largest DRI over the starts (0 unless the axis limits it)


@dataclass(frozen=True)
class _Window:
    """One deceleration of a load case's pulse as the exact run met it, or a piece of one
    (see :func:`_windows`): from t0 to t_next, the next window's start, which continues
    from this one's end state."""

    t0: float
    t_next: float
    part_end: float
    t_top: float  # when the largest stroke in the window is reached
    at_unloading: bool = False  # it starts where the seat unloads (a cut)
    later: bool = False  # it is a later deceleration's last window
    at_top: bool = False  # it starts at its deceleration's largest stroke (a moving cut)

    def t_end(self) -> float:
        """The transcription's horizon: the next window's start (whose state it hands
        on), else a quarter past the pulse or the largest stroke; a later deceleration
        gets twice its reach, since when the occupant meets it again after the rebound
        moves with the design."""
        if math.isfinite(self.t_next):
            return self.t_next
        reach = max(self.part_end, self.t_top) - self.t0
        return self.t0 + (2.0 if self.later else 1.25) * reach + 0.02


def _windows(pulse: pulses.Pulse, tr, split: bool = False) -> list[_Window]:
    """The exact run's windows: one per pulse of a :class:`~seatopt.pulses.Sequence` (one
    for a single deceleration), each but the last cut again at its largest stroke.

    The NLP chains the windows: each starts from the previous one's end state, with the
    largest distortion so far fixed (the distortion at its start if it starts at an
    unloading, else the previous window's).  The NLP's memoryless force law is exact
    while the seat loads; after an unloading it would retrace the plateau instead of the
    elastic line.  From a cut on, the fixed memory of a later window is exact until the
    seat unloads again beyond it — so a deceleration that a later one follows is cut
    where its largest stroke is reached (the seat unloads there and, by the definition of
    that stroke, stays below it until the next deceleration starts).

    With ``split``, a window is also cut where the seat unloads before its largest
    stroke (it reloads later).  Measured on Table I transport 50 ft/s: the least-peak
    seat (19.5 Hz) yields, unloads at 0.2 mm past its elastic limit and reloads 15 ms
    later; one memoryless window misread its stroke by about 0.8 mm.  The cuts cost NLP
    size and IPOPT iterations, so the solver uses them only once an uncut round fails to
    verify or for a probe whose run unloads (see :func:`_from_start`); not with a spine
    model, whose states a cut would restart.  Cuts closer than :data:`_CUT_GAP` to the
    window's start, to each other or to the largest stroke are dropped: they would only
    make windows too short to mesh.
    """
    parts = pulse.pulses if isinstance(pulse, pulses.Sequence) else (pulse,)
    starts = [0.0] + [p.start for p in parts[1:]]
    out = []
    for k, part in enumerate(parts):
        t0, t_next = starts[k], (starts[k + 1] if k + 1 < len(parts) else math.inf)
        inside = (tr.t >= t0) & (tr.t < t_next)
        t_top = float(tr.t[inside][np.argmax(tr.x[inside])]) if inside.any() else t0
        bounds = [t0]
        for e in tr.events if split else ():
            if e.kind == "unloading" and bounds[-1] + _CUT_GAP < e.t < t_top - _CUT_GAP:
                bounds.append(e.t)
        bounds = bounds[: _MAX_CUTS + 1]
        if math.isfinite(t_next) and bounds[-1] + _CUT_GAP < t_top < t_next - _CUT_GAP:
            bounds.append(t_top)
        bounds.append(t_next)
        for a, b in zip(bounds, bounds[1:], strict=False):
            top = t_top if b in (t_next, t_top) else b
            at_top = a == t_top and a > t0
            out.append(_Window(a, b, part.end, top, a > t0, k > 0 and b == t_next, at_top))
    return out


_MAX_CUTS = 3  # unloadings before the largest stroke that start a window of their own
_CUT_GAP = 1e-3  # s; the shortest window a cut may make


def _exact_case(problem: Sizing, values: dict, case: LoadCase, refine: bool = True) -> _Exact:
    """The design's exact figures on the load case from the batch simulator: at the worst
    secondary start to 1e-6 s where it may start anywhere (``refine``; without it, the
    best start of the dense sweep alone, a screening's figure), else at the case's own."""
    axis = problem.axis(case.axis)
    seat = axis.seat(values[axis.name], problem.mass, 1e-4)
    spine = axis.dri_limit is not None
    kw = dict(mass=problem.mass, weight=case.weight, v0=case.v0, g=problem.g)
    runs = _Runs(problem, values, case)
    if not _worst_timing(case):
        r = batch.simulate(seat, case.pulse, dri=spine, **kw)
        if not bool(r.ok):
            raise ValueError(f"load case {case.name}: the exact simulation could not finish")
        return _Exact(
            peak=float(r.peak), stroke=float(r.max_stroke), broke=bool(r.broke),
            post_elastic=float(r.post_elastic_energy), bottomed=bool(r.bottomed),
            peak_start=None, stroke_start=None, runs=runs,
            dri=float(r.dri) if spine else 0.0,
        )
    figures = ("stroke", "peak_g") + (("dri",) if spine else ())
    wc = batch.worst_case(seat, case.pulse, of=figures, refine=refine, **kw)
    top = wc["stroke"].result
    return _Exact(
        peak=wc["peak_g"].value * problem.g, stroke=wc["stroke"].value, broke=wc.broke,
        post_elastic=float(top.post_elastic_energy), bottomed=wc.bottomed,
        peak_start=wc["peak_g"].start[0], stroke_start=wc["stroke"].start[0], runs=runs,
        dri=wc["dri"].value if spine else 0.0,
    )


def _objective_value(problem: Sizing, values: dict, exact: list[_Exact]) -> float:
    if problem.objective == "peak_g":
        return max(e.peak for e in exact) / problem.g
    return _seat_mass(problem, values)


def _seat_mass(problem: Sizing, values: dict):
    """The mass model's seat mass (floats or CasADi expressions)."""
    return problem.mass_model.base + sum(
        _axis_mass(problem, a, values[a.name]) for a in problem.axes
    )


def _axis_mass(problem: Sizing, axis: Axis, values: dict):
    seat = axis.seat(values, problem.mass, 1e-4)
    x_b = seat.break_stroke if axis.law == "elastic-plastic" else seat.bottoming_stroke
    finite = is_symbolic(x_b) or math.isfinite(x_b)  # a free stroke is an SX symbol
    capacity = seat.post_elastic_energy(x_b) if finite else 0.0
    return problem.mass_model.axis_mass(seat, capacity)


# A design whose exact violation (relative, see _violation) is at most this is feasible:
# room for rounding in the exact figures, far below what verification tells apart.
FEASIBLE = 1e-9


def _violation(problem: Sizing, exact: list[_Exact]) -> float:
    """Largest relative violation of the exact constraints (0 when all hold; feasible up
    to :data:`FEASIBLE`)."""
    worst = 0.0
    for case, e in zip(problem.load_cases, exact, strict=True):
        axis = problem.axis(case.axis)
        worst = max(
            worst,
            e.stroke / axis.stroke_limit - 1.0,
            1.0 if e.broke else 0.0,
            1.0 if e.bottomed else 0.0,
        )
        if axis.peak_limit is not None:
            worst = max(worst, e.peak / axis.peak_limit - 1.0)
        if axis.dri_limit is not None:
            worst = max(worst, e.dri / axis.dri_limit - 1.0)
    return max(worst, 0.0)


# --------------------------------------------------------------------------- the NLP


@dataclass
class _Scen:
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


def _method(problem: Sizing, sc: _Scen):
    """The scenario's transcription: a later deceleration's first window, which holds
    the free flight after the rebound and the impact that ends it, twice the intervals
    (at 60, IPOPT failed in 600 iterations from the three-axis seat's best start; at 120
    it converged in 37)."""
    if sc.sequence and sc.chained and not sc.at_unloading:
        return replace(problem.method, intervals=2 * problem.method.intervals)
    return problem.method


_CUT_UNIT = 1e-2  # s; the scale of a moving cut's time in the NLP
_CUT_RANGE = 3e-2  # s; how far a cut may move from where the start design's run has it


def _cut_times(scens: list[_Scen]) -> dict[int, tuple[float, float, float]]:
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


def _chained(scen: Scenario, theta: tuple, z_prev: ca.MX, x_max, sc: _Scen):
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
    the narrow stage at :data:`_NARROW_CAP` or :data:`_NARROW_ITER`), where a solver per
    cap costs another IPOPT build (15-30 ms) for every NLP.  IPOPT then reports
    ``User_Requested_Stop``, which the driver treats as not converged.  Called every
    :attr:`STEP` iterations: every iteration cost 0.35 ms of Python (5 % of an
    iteration at 60 intervals)."""

    STEP = 10

    def __init__(self, nx: int, ng: int, n_p: int):
        ca.Callback.__init__(self)
        self._sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "f": 1, "lam_p": n_p}
        self.limit: int | None = None
        self.count = 0
        self.construct("iteration_cap", {})

    def arm(self, limit: int | None) -> None:
        if limit is not None and limit % self.STEP:
            raise ValueError(f"iteration cap {limit} is not a multiple of {self.STEP}")
        # IPOPT calls back at iterations 0, STEP, 2 STEP, ...: count is the iteration.
        self.limit, self.count = limit, -self.STEP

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
        return [float(self.limit is not None and self.count >= self.limit)]


class _NLP:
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
        free: list[_Free],
        scens: list[_Scen],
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
        values = _values(problem, free, s_sx)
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
            pulse = _scenario_pulse(case, sc.start)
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
            if problem.objective == "peak_g":
                add(tr.decel / peak_scale - p_var, -np.inf, 0.0, ("peak", case.axis))
            if axis.peak_limit is not None:
                cut = backoff.get(("peak limit", case.axis), 0.0)
                add(tr.decel / axis.peak_limit, -np.inf, 1.0 - cut, ("peak limit", case.axis))
            if tr.dri is not None:
                cut = backoff.get(("DRI", case.axis), 0.0)
                add(tr.dri / axis.dri_limit, -np.inf, 1.0 - cut, ("DRI", case.axis))
            if ("break", axis.name) in design:
                gap = (tr.stroke - design[("break", axis.name)]) / axis.stroke_limit
                add(gap, -np.inf, 0.0, ("no break", case.axis))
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
            for t in self.trajs
            for y in (t.stroke, t.decel, ca.MX(0) if t.dri is None else t.dri)
        ]
        self._outputs = ca.Function("out", [self.w, eps], outputs)
        t0s = [starts.get(k, ca.MX(sc.t0)) for k, sc in enumerate(scens)]
        self._starts = ca.Function("starts", [self.w], [ca.vertcat(*t0s)])
        inputs = [ca.MX(x) for t in self.trajs for x in t.inputs]
        self._inputs = ca.Function("inputs", [self.w, eps], inputs)
        self._defects = ca.Function("defects", [self.w, eps], [t.defects for t in self.trajs])
        self.eps_final = _EPS[0]

    def set_backoff(self, backoff: dict) -> None:
        """Tighten the limits in place: the constraint groups' upper bounds (see
        :func:`_back_off`); the NLP's structure, and so its solvers, stay."""
        for (kind, axis), lo, hi in self.groups:
            cut = backoff.get((kind, axis), 0.0)
            if kind in ("stroke", "peak limit", "DRI"):
                self.ubg[lo:hi] = 1.0 - cut
            elif kind == "no bottoming":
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
        iterations; one that fails to converge within :data:`_WARM_ITER` is given up.
        Shorter caps (the narrow stage's) come from the iteration callback
        (:class:`_IterationCap`), on the same solver."""
        if kind not in self._solvers:
            opts = {
                "ipopt.print_level": 0,
                "ipopt.sb": "yes",  # no banner
                "print_time": 0,
                "ipopt.tol": 1e-8,
                "ipopt.max_iter": 600 if kind == "cold" else _WARM_ITER,
                **(_WARM if kind != "cold" else {"ipopt.mu_strategy": "adaptive"}),
                **self._options,
                "iteration_callback": self._cap,
                "iteration_callback_step": _IterationCap.STEP,
            }
            self._solvers[kind] = ca.nlpsol("sizing", "ipopt", self._nlp, opts)
        return self._solvers[kind]

    def guess(self, s0: np.ndarray) -> np.ndarray:
        """Initial point: design s0 and trajectories from its exact simulation, settled
        onto the NLP's own model (:meth:`_settled`)."""
        problem = self.problem
        values = _values(problem, self.free, s0)
        parts = [np.asarray(s0, dtype=float)]
        peak = 0.0
        trajs = []
        for sc in self.scens:
            case = problem.load_cases[sc.case]
            axis = problem.axis(case.axis)
            seat = axis.seat(values[axis.name], problem.mass, 1e-4)
            tr = simulate(
                seat,
                _scenario_pulse(case, sc.start),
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
        :func:`seatopt.transcribe._settler`), window after window, and the peak variable
        lifted to the model's peak there.  A window whose settling leaves larger defects
        than its samples (Newton failed) keeps them, and so do the windows chained to
        it."""
        eps = _EPS[0]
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
        w, stats = self._run("warm", w0, _EPS[0])
        if fallback and stats["return_status"] not in _CONVERGED:
            w, _ = self._run("cold", w0, 0.05)
            w, stats = self._run("cold", w, _EPS[0])
        # Windows cut at unloadings (see _windows) start on a kink of the memory law, where
        # the narrow band costs IPOPT 50-90 iterations instead of 10-20.  Measured on
        # transport 50 and 130 ft/s: 2.2 s of 3.5 s of IPOPT, for 0.005 % of objective.
        # A sequence's narrow stage waits until a round fails to verify (see narrow()).
        # A probe's answer only ranks its basin: the narrow band's 1e-4 is wasted on it.
        narrow = not (self.probe or any(sc.at_unloading or sc.sequence for sc in self.scens))
        self.eps_final = _EPS[0]
        if narrow and stats["return_status"] in _CONVERGED:
            # Narrower still: with the mesh's knots at the exact kinks, the softplus band
            # then lies inside one interval and the NLP's optimum converges to the exact
            # one instead of stopping ~1e-4 short of it (the 0.005 band's own error).
            return self.narrow(w) or (w, stats)
        return w, stats

    def narrow(self, w: np.ndarray, cap: int | None = None) -> tuple[np.ndarray, dict] | None:
        """The narrow ε = 1e-4 stage from a wide solution w, at most ``cap`` iterations
        (default :data:`_NARROW_CAP`; None if IPOPT does not converge within them)."""
        cap = _NARROW_CAP if cap is None else cap
        w_fine, fine = self._run("warm", w, _EPS[1], cap)
        if fine["return_status"] not in _CONVERGED:
            return None
        self.eps_final = _EPS[1]
        return w_fine, fine

    @property
    def defers_narrow(self) -> bool:
        """Whether a round should try :meth:`narrow` when it fails to verify."""
        sequence = any(sc.sequence for sc in self.scens)
        return sequence and not self.probe and self.eps_final == _EPS[0]

    def _run(self, kind: str, w0: np.ndarray, eps: float, cap: int | None = None):
        """One IPOPT solve from w0 at smoothing eps, stopped after ``cap`` iterations if
        given (else at the solver's own limit): (w, stats)."""
        solver = self._solver(kind)
        self._cap.arm(cap)
        with interrupt.watching():  # IPOPT stopped on Ctrl-C is not a failed solve
            sol = solver(x0=w0, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg, p=eps)
        stats = dict(solver.stats())
        stats["lam_g"] = np.array(sol["lam_g"]).ravel()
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


_CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
_EPS = (5e-3, 1e-4)  # kink smoothing of the NLP, as a fraction of the elastic distortion
# A sequence's later deceleration meets the seat after the rebound and free flight, whose
# re-contact moves across the mesh with the design: where it moved far from its knot, the
# narrow band cost IPOPT its 600 iterations (measured on the three-axis seat), and where
# it did not, 10-30.  A sequence's narrow stage runs only for a round that the wide band
# fails to verify (its error in the rebound reaches ~1 mm), with _NARROW_ITER.
_NARROW_ITER = 60
# A single window's narrow stage takes 9-28 iterations on the shipped problems (session 6,
# every converged one); one that needs more has failed (the duplex seat's pursued probe
# ran to the cap, 100 before, 0.57 s), and the wide answer is kept.
_NARROW_CAP = 50
_WARM = {
    "ipopt.mu_strategy": "monotone",
    "ipopt.mu_init": 1e-4,
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_mult_bound_push": 1e-6,
}


def _design_terms(problem: Sizing, values: dict, s_sx, eps_sx) -> dict:
    """The design-only expressions, keyed (name, axis), as one SX function of (s, ε)."""
    terms: dict[tuple[str, str], object] = {}
    for axis in problem.axes:
        v = values[axis.name]
        seat = axis.seat(v, problem.mass, eps_sx)
        if axis.law == "elastic-plastic" and "plateau" in v:
            terms[("plateau gap", axis.name)] = v["plateau"] - seat.strength
        if is_symbolic(seat.break_stroke) or math.isfinite(seat.break_stroke):
            terms[("break", axis.name)] = seat.break_stroke
        if axis.law == "crushable":
            terms[("bottoming", axis.name)] = seat.bottoming_stroke
    if problem.objective == "mass":
        terms[("mass", "")] = _seat_mass(problem, values)
    keys = list(terms)
    fn = ca.Function("design", [s_sx, eps_sx], [ca.vertcat(*[terms[k] for k in keys])])

    def call(s, eps) -> dict:
        out = fn(s, eps)
        return {k: out[i] for i, k in enumerate(keys)}

    return call


# --------------------------------------------------------------------------- the driver


def _feasible_first(row) -> tuple:
    """Sort key of exact rows (violation, objective, ...): feasible ones first, by
    objective; then the rest, by violation."""
    infeasible = row[0] > FEASIBLE
    return (infeasible, row[0] if infeasible else row[1])


def _screen(problem: Sizing, free: list[_Free]):
    """Exact screening of a coarse grid of designs: (violation, objective, s, exact),
    feasible designs first by objective, then the others by violation."""
    n = len(free)
    levels = [0.1, 0.5, 0.9] if n <= 3 else [0.25, 0.75]
    rows = [_exact_row(problem, free, np.array(s), False) for s in product(levels, repeat=n)]
    rows = [r for r in rows if r is not None]
    rows.sort(key=_feasible_first)
    return rows


_FORCES = ("strength", "crush_force", "preload")
# At their upper bounds these give the stiffest, fullest, least breakable seat: the one
# closest to the constant-force ideal once its force is sized to the stroke.
_ROOMIEST = ("natural_frequency", "break_stroke", "plateau", "stroke")


def _stroke_edge(problem: Sizing, free: list[_Free], base: np.ndarray):
    """The design ``base`` with its force sized on exact simulations (:func:`_edge_level`)
    until the largest stroke just fits: (violation, objective, s, exact) or None.

    The least-peak seat for a given stroke is a constant-force seat (the bound's ideal),
    and the least-mass one uses its stroke too: the optima lie on this edge, so designs on
    it make the NLP's starts.
    """
    i_f = next(i for i, f in enumerate(free) if f.name in _FORCES)

    def fits(level: float):
        s = base.copy()
        s[i_f] = level
        row = _exact_row(problem, free, s, False)
        if row is None:
            return None
        return _stroke_margin(problem, _values(problem, free, s), row[3]), row

    return _edge_level(fits, target=0.99)


def _edge_level(fits, target: float):
    """The row of a low force level whose stroke margin is at most ``target``, to 0.5 %
    of the margin, or None if even the strongest seat (level 1) overruns its stroke.

    ``fits(level)`` gives (margin, row), or None where the design cannot be simulated.
    First a bracket [lo, hi] with margin(lo) > target ≥ margin(hi): the level halves from
    0.5 down to the first that does not fit (level 1 is tried only if 0.5 does not, and
    is the answer if it fits the stroke, margin ≤ 1, but not the target; a fitting region
    below a failing 0.5 is not looked for);
    :data:`_BISECTIONS` bisections, then regula falsi with the Illinois modification,
    narrow it.  The margin need not fall monotonically with the level (a weaker seat can
    stroke less if its largest stroke moves to another part of the pulse): on the
    three-axis seat's second deceleration it fits on [0.34, 0.40] and above 0.435 of
    the strength's range but not between, at 0.75 of the frequency's.  Secants from
    the halving bracket [0.25, 0.5] went to the upper crossing (a start 7 % heavier);
    bisecting first keeps the lower one, as the scan down in eighths this replaced did,
    at 7 exact runs an edge design on transport 80 ft/s against its 11-12.
    """

    def ok(got) -> bool:
        return got is not None and got[0] <= target

    hi = best = None
    level = 0.5
    while True:
        got = fits(level)
        if ok(got):
            hi, m_hi, best = level, got[0], got[1]
            if level == 0.0:
                return best  # even the weakest seat fits
            level = 0.0 if level < 0.04 else 0.5 * level
            continue
        lo, m_lo = level, None if got is None else got[0]
        if hi is not None:
            break
        top = fits(1.0)
        if top is None or top[0] > 1.0:
            return None  # even the strongest seat overruns its stroke
        if not ok(top):
            return top[1]  # only the strongest seat fits, with less room than the target
        hi, m_hi, best = 1.0, top[0], top[1]
        break
    for _ in range(_BISECTIONS):  # toward the lowest crossing before the secants
        if -(m_hi - target) < 5e-3 * target:
            break
        mid = 0.5 * (lo + hi)
        got = fits(mid)
        if ok(got):
            hi, m_hi, best = mid, got[0], got[1]
        else:
            lo, m_lo = mid, None if got is None else got[0]
    f_hi, f_lo = m_hi - target, None if m_lo is None else m_lo - target
    for _ in range(8):
        if -f_hi < 5e-3 * target:
            break
        mid = 0.5 * (lo + hi) if f_lo is None else hi - f_hi * (hi - lo) / (f_hi - f_lo)
        mid = min(max(mid, lo + 0.02 * (hi - lo)), hi - 0.02 * (hi - lo))
        got = fits(mid)
        if ok(got):
            hi, f_hi, best = mid, got[0] - target, got[1]
            # Illinois-type: the end kept while hi moves has its value halved, so the
            # secants do not creep towards hi from one side.
            f_lo = None if f_lo is None else 0.5 * f_lo
        else:
            lo, f_lo = mid, None if got is None else got[0] - target
    return best


def _edge_profile(problem: Sizing, free: list[_Free]) -> list:
    """Stroke-edge designs (:func:`_stroke_edge`) over a coarse grid of the other free
    parameters: the stiffest and roomiest first, then the others best first (feasible,
    then by objective).  Empty unless exactly one free parameter is a force."""
    if sum(f.name in _FORCES for f in free) != 1:
        return []
    others = [i for i, f in enumerate(free) if f.name not in _FORCES]
    levels = _edge_levels(free)
    rows = []
    for combo in product(levels, repeat=len(others)):
        base = np.array([1.0 if f.name in _ROOMIEST else 0.5 for f in free])
        base[others] = combo
        row = _stroke_edge(problem, free, base)
        if row is not None:
            rows.append(row)
    top, rest = rows[:1], rows[1:]
    if top and not np.all(top[0][2][others] == 1.0):
        top, rest = [], rows  # the top design could not be simulated or sized
    rest.sort(key=_feasible_first)
    return top + rest


def _edge_levels(free: list[_Free]) -> tuple[float, ...]:
    """The levels of each non-force parameter on the stroke-edge profile."""
    n = sum(f.name not in _FORCES for f in free)
    return _EDGE_LEVELS[min(n, len(_EDGE_LEVELS) - 1)]


_BISECTIONS = 2  # see _edge_level
# Levels of the non-force parameters on the stroke edge, by how many there are: the top
# level (stiffest, roomiest) first, the constant-force seat's neighbour.
_EDGE_LEVELS = ((), (1.0, 0.75, 0.5, 0.25, 0.05), (1.0, 0.5, 0.1), (1.0, 0.4))


def _stroke_margin(problem: Sizing, values: dict, exact: list[_Exact]) -> float:
    """The largest stroke as a fraction of the space available or, if smaller, of the
    stroke at which the seat breaks or the absorber bottoms (≥ 1: it does not fit)."""
    margin = 0.0
    for case, e in zip(problem.load_cases, exact, strict=True):
        axis = problem.axis(case.axis)
        seat = axis.seat(values[axis.name], problem.mass, 1e-4)
        x_end = min(axis.stroke_limit, seat.break_stroke, seat.bottoming_stroke)
        margin = max(margin, e.stroke / x_end, 1.0 if (e.broke or e.bottomed) else 0.0)
    return margin


def _case_scens(i: int, case: LoadCase, e: _Exact, start: float | None, cut: bool) -> list[_Scen]:
    """The scenarios of load case i at one secondary timing: one per deceleration (per
    piece of it between unloadings, with ``cut``), chained."""
    sequence = isinstance(case.pulse, pulses.Sequence)
    kinks = e.runs.kinks(start)
    cut = cut and not e.runs.spine  # no cuts with a spine model
    windows = e.runs.windows(start, split=cut)
    return [
        _Scen(i, start, w.t_end(), kinks, w.t0, cut, w.at_unloading, k > 0, sequence, w.at_top)
        for k, w in enumerate(windows)
    ]


def _scenarios(problem: Sizing, exact: list[_Exact], extra=(), cut=False) -> list[_Scen]:
    out = []
    for i, (case, e) in enumerate(zip(problem.load_cases, exact, strict=True)):
        starts = {e.peak_start, e.stroke_start} if case.worst else {None}
        for start in sorted(starts, key=lambda v: -1.0 if v is None else v):
            out += _case_scens(i, case, e, start, cut)
    for i, start in extra:
        if not any(sc.case == i and _same_start(sc.start, start) for sc in out):
            out += _case_scens(i, problem.load_cases[i], exact[i], start, cut)
    return out


def _cuts_differ(exact: list[_Exact], scens: list[_Scen]) -> bool:
    """Whether the exact run at some scenario's timing unloads before its largest stroke
    (see :func:`_windows`)."""
    for sc in scens:
        runs = exact[sc.case].runs
        if not runs.spine and len(runs.windows(sc.start, True)) != len(runs.windows(sc.start)):
            return True
    return False


def solve(
    problem: Sizing,
    starts: int = 3,
    max_rounds: int = 6,
    verbose: bool = False,
    start: dict | None = None,
) -> SizingResult:
    """Size the seat: multi-start NLP, worst-timing exchange, exact verification.

    Parameters
    ----------
    problem : Sizing
    starts : int
        How many starts the NLP gets: the first (``start``, else the stroke-edge design,
        else the best screened one) is solved to the end; each further one, from the best
        feasible screened designs that are not near a start already tried, is probed with
        a short IPOPT run and pursued only if its exact objective beats the incumbent;
        a start whose probe fails is solved on the full mesh if the start itself does.
    max_rounds : int
        Exchange and back-off rounds per start.
    start : dict, optional
        A design {axis: {parameter: SI value}} (e.g. a neighbour's ``result.design``) to
        start from; parameters that are not free are ignored, missing ones take the middle
        of their bounds.
    """
    t_start = time.perf_counter()
    if len({c.axis for c in problem.load_cases}) > 1:
        parts = [
            solve(sub, starts, max_rounds, verbose, start)
            for sub in _axis_problems(problem)
        ]
        return _combine(problem, parts, t_start)
    free = _free_variables(problem)
    first = None
    if start is not None:
        first = _exact_row(problem, free, _scaled(free, start), False)
    # A feasible start with no further starts to screen for needs no edge profile (about
    # 30 exact runs, a third of a warm Pareto point's time).
    lone = first is not None and first[0] <= FEASIBLE and starts <= 1
    edge = [] if lone else _edge_profile(problem, free)
    if first is None and edge:
        first = edge.pop(_first_edge(free, edge))
    screened = edge
    if not edge and (starts > 1 or first is None):
        screened = _screen(problem, free)
    if first is None:
        if not screened:
            return _failed(problem, "no design in the box could be simulated", t_start)
        first = screened.pop(0)
    if first[0] > FEASIBLE and any(a.peak_limit is not None for a in problem.axes):
        # Not even the best screened design holds: before any NLP, ask the physical limit
        # (two LPs per load case) whether any seat at all could meet the tolerances.
        diagnosis = _diagnosis(problem, first[3])
        if diagnosis["no_seat_can"]:
            cand = _unsolved(problem, free, first, "no seat can meet the tolerance")
            return _result(problem, free, cand, t_start, 0, diagnosis)
    best = _from_start(problem, free, first[2], first[3], max_rounds, verbose, None, False)
    if best is None or best["stats"]["return_status"] not in _CONVERGED:
        # IPOPT's warm start failed: before the costly cold continuation, ask the physical
        # limit (two LPs) whether any seat at all could meet the tolerances.
        if best is not None and best["violation"] > FEASIBLE:
            diagnosis = _diagnosis(problem, best["exact"])
            if diagnosis["no_seat_can"]:
                return _result(problem, free, best, t_start, 1, diagnosis)
        cold = _from_start(problem, free, first[2], first[3], max_rounds, verbose)
        if cold is not None and (best is None or _better(cold, best)):
            best = cold
        elif (
            cold is not None
            and best["violation"] > FEASIBLE
            and cold["stats"]["return_status"] == "Infeasible_Problem_Detected"
        ):
            # The warm run ended nearer feasibility without a verdict (at its iteration
            # cap, say), but the cold one converged to a point of local infeasibility.
            said = f"{cold['stats']['return_status']} from the cold start; reported: the warm "
            said += f"start's design, nearer feasibility ({best['stats']['return_status']})"
            best = {**best, "infeasible_detected": True, "message": said}
    tried = [first[2]] + ([] if best is None else [best["s"]])
    probes = 0
    for violation, objective0, s0, exact0 in screened:
        if probes >= starts - 1 or violation > FEASIBLE:
            break  # an infeasible coarse design is no start worth a probe
        if min(np.max(np.abs(s0 - t)) for t in tried) < _NEAR:
            continue  # the same basin as a start already tried
        probes += 1
        # A probe runs on a coarse mesh: it only has to tell whether this basin is better.
        coarse = replace(problem, method=replace(problem.method, intervals=_coarse(problem)))
        probe = _from_start(coarse, free, s0, exact0, 1, verbose, _PROBE, False, probe=True)
        if probe is None:
            tried.append(s0)
            continue
        # A probe that ends next to a design already solved found no new basin.
        known = min(np.max(np.abs(probe["s"] - t)) for t in tried) < _NEAR
        tried += [s0, probe["s"]]
        again = None
        if best is None or (
            not known and _promising(probe) and probe["objective"] < best["objective"] * (1 - 1e-4)
        ):
            # Pursued within a trust region about the probe's design: the full mesh's
            # first rounds would otherwise leave the probe's basin (measured on transport
            # 50 ft/s, whose best basin is a narrow one at 19.5 Hz).
            again = (problem, free, probe["s"], probe["exact"], max_rounds, verbose)
            cut = probe["violation"] >= _PROBE_SLACK and _unloads(probe)  # pursued for its cuts
        elif not best["verified"] or objective0 < best["objective"] * (1 - 1e-4):
            # The probe failed, but its start is an exact, feasible design (see above)
            # better than the answer so far, or there is no verified answer yet: the full
            # mesh from there.  Measured on the three-axis seat's second deceleration,
            # where the coarse mesh cannot follow the rebound: the start beat the first
            # start's answer by 7 %.
            again, cut = (problem, free, s0, exact0, max_rounds, verbose), False
        if again is not None:
            cand = _from_start(*again, trust=_PROBE_TRUST, cut=cut)
            if cand is not None:
                tried.append(cand["s"])
            if cand is not None and (best is None or _better(cand, best)):
                best = cand
    if start is not None and _left_the_start(first, best):
        first = _exact_row(problem, free, first[2])  # refined, as ``best`` was judged
    if start is not None and _left_the_start(first, best):
        # The NLP wandered from a feasible start into a worse basin (seen on Pareto fronts,
        # where the start is the neighbour's optimum): solve again within a trust region.
        again = (problem, free, first[2], first[3], max_rounds, verbose)
        cand = _from_start(*again, trust=_PROBE_TRUST)
        if cand is not None and (best is None or _better(cand, best)):
            best = cand
    if best is None:
        return _failed(problem, "IPOPT failed from every start", t_start)
    return _result(problem, free, best, t_start, 1 + probes)


def _first_edge(free: list[_Free], edge: list) -> int:
    """Which edge design (:func:`_edge_profile`'s rows) the first start takes: the
    stiffest, roomiest one (the constant-force seat's neighbour, row 0) unless a feasible
    design of the profile, on the edge (its force above the weakest) and off its softest
    level, is lighter or gentler by more than :data:`_FAR_BETTER`.

    Within 1.5 % of each other (the single-axis Table I problems) the top design leads to
    the best basin more often than the profile's best, whose NLP rounds can wander.  Where
    the best is far better, the top lies in a worse basin: measured on the three-axis
    seat's second deceleration (4.191 kg against 3.874 kg at 0.75 of the frequency's
    range), the top's start cost 8 s of the axis's 12 s and ended at 4.190 kg, while the
    3.872 kg answer came from a probe of the better design; starting there, 5.6 s.  Its
    lateral axis: 1.02 s against 1.27 s, the same answer.  A design on the softest level
    hugs the bound of its parameter: the duplex seat's (14.09 g against 20.65 g, at 0.05
    of the soft stage's frequency) ran its warm solve to the 200-iteration cap, 4.3 s
    against 1.6 s from the top, which reaches the same 12.166 g; its designs of zero
    preload fit with room to spare (not edge designs) and, taken first, ended 0.02 %
    worse.  With three or more non-force parameters (levels 1.0 and 0.4) every design
    but the top has one on the softest level: the top is always the first start.
    """
    top = edge[0]
    others = np.array([f.name not in _FORCES for f in free])
    softest = min(_edge_levels(free), default=0.0)

    def eligible(row) -> bool:  # feasible, on the edge (not the weakest seat), not softest
        s = row[2]
        return row[0] <= FEASIBLE and bool(
            np.all(s[~others] > 0.0) and np.all(s[others] > softest)
        )

    if top[0] > FEASIBLE:
        return 0
    k = min(range(len(edge)), key=lambda i: (not eligible(edge[i]), edge[i][1]))
    far = eligible(edge[k]) and edge[k][1] < top[1] * (1.0 - _FAR_BETTER)
    return k if far else 0


_FAR_BETTER = 0.05


def _left_the_start(first, best: dict | None) -> bool:
    """Whether a feasible start's exact objective beats the solve's best answer."""
    if first is None or first[0] > FEASIBLE:
        return False
    return (
        best is None or best["violation"] > FEASIBLE or best["objective"] > first[1] * (1 + 1e-6)
    )


def _promising(probe: dict) -> bool:
    """Whether a probe's design is near enough feasible to pursue: within
    :data:`_PROBE_SLACK`, or within :data:`_PROBE_SLACK_CUT` when the probe's memoryless
    NLP modelled its design's run wrongly (the exact run unloads before its largest
    stroke, see :func:`_windows`), so that its excess says little about the basin."""
    if probe["violation"] < _PROBE_SLACK:
        return True
    return probe["violation"] < _PROBE_SLACK_CUT and _unloads(probe)


def _unloads(cand: dict) -> bool:
    """Whether a candidate's exact run unloads where its NLP's windows had no cut."""
    scens = cand["nlp"].scens if cand.get("nlp") is not None else []
    return not any(sc.cut for sc in scens) and _cuts_differ(cand["exact"], scens)


def _axis_problems(problem: Sizing) -> list[Sizing]:
    """One sub-problem per axis, with that axis's load cases.

    The axes share no parameter and each constraint belongs to one axis, and the
    objective is a sum (the mass: the base counted in the first sub-problem only) or a
    maximum (the peak) of per-axis terms, so the sub-problems' optima together are the
    optimum, exactly; solving them apart spares each axis the others' exchange and
    back-off rounds.
    """
    subs = []
    for k, axis in enumerate(
        a for a in problem.axes if a.name in {c.axis for c in problem.load_cases}
    ):
        model = problem.mass_model if k == 0 else replace(problem.mass_model, base=0.0)
        cases = tuple(c for c in problem.load_cases if c.axis == axis.name)
        subs.append(replace(problem, axes=(axis,), load_cases=cases, mass_model=model))
    return subs


def _combine(problem: Sizing, parts: list[SizingResult], t_start: float) -> SizingResult:
    """The whole problem's result from its per-axis results (see :func:`_axis_problems`),
    load cases back in the problem's order."""
    rank = ("optimal", "unverified", "infeasible", "failed")
    status = max((p.status for p in parts), key=rank.index)
    axes = [a.name for a in problem.axes if a.name in {c.axis for c in problem.load_cases}]
    queues = {name: list(p.load_cases) for name, p in zip(axes, parts, strict=True)}
    cases = [queues[c.axis].pop(0) for c in problem.load_cases if queues[c.axis]]
    objective = None
    if all(p.objective for p in parts):
        values = [p.objective["value"] for p in parts]
        value = max(values) if problem.objective == "peak_g" else sum(values)
        objective = {**parts[0].objective, "value": value}
    diagnoses = [p.diagnosis for p in parts if p.get("diagnosis")]
    diagnosis = None
    if diagnoses:
        diagnosis = {
            "violated": [v for d in diagnoses for v in d["violated"]],
            "physical_limit": [x for d in diagnoses for x in d["physical_limit"]],
            "no_seat_can": any(d["no_seat_can"] for d in diagnoses),
        }
    return SizingResult(
        status=status,
        success=status == "optimal",
        verified=all(p.verified for p in parts),
        message="; ".join(f"{n}: {p.message}" for n, p in zip(axes, parts, strict=True)),
        x=np.concatenate([np.atleast_1d(p.get("x", [])) for p in parts]),
        fun=None if objective is None else objective["value"],
        objective=objective,
        design={k: v for p in parts for k, v in p.design.items()},
        load_cases=cases,
        nlp={name: p.get("nlp") for name, p in zip(axes, parts, strict=True)},
        active=[a for p in parts for a in (p.get("active") or [])],
        violation=max(p.get("violation", 0.0) for p in parts),
        diagnosis=diagnosis,
        starts=sum(p.get("starts", 0) for p in parts),
        solve_time_s=time.perf_counter() - t_start,
    )


def _unsolved(problem: Sizing, free: list[_Free], row, why: str) -> dict:
    """A candidate from an exactly simulated design that no NLP was solved for."""
    violation, objective, s, exact = row
    stats = {"return_status": why, "iter_count": 0, "f": math.nan, "lam_g": np.zeros(0)}
    return dict(
        s=s,
        values=_values(problem, free, s),
        exact=exact,
        stats=stats,
        nlp=None,
        nlp_stroke=math.nan,
        nlp_peak=math.nan,
        objective=objective,
        violation=violation,
        verified=False,
    )


_WARM_ITER = 200
_NEAR = 0.1  # scaled distance below which two starts are taken to lie in one basin


def _coarse(problem: Sizing) -> int:
    return max(20, problem.method.intervals // 3)


_PROBE = {"ipopt.max_iter": 40}
# How far a coarse probe's design may miss a limit and still be pursued.  Measured on the
# cargo 130 ft/s problem: a probe at 1.2 % over pointed to a basin whose full solve was
# worse than the incumbent, at twice the cost of the whole solve; so only near-feasible.
_PROBE_SLACK = 1e-3
# Measured on transport 50 ft/s: the probe into the 19.5 Hz basin overran by 0.85 % on a
# memoryless window; cut at its unloading, the pursued solve verified.
_PROBE_SLACK_CUT = 2e-2
_PROBE_TRUST = 0.1  # a probe that needs more is not converging to anything good


def _scaled(free: list[_Free], design: dict) -> np.ndarray:
    """The scaled design vector of a design dict (SI values), clipped to the box."""
    s = []
    for f in free:
        value = design.get(f.axis, {}).get(f.name)
        s.append(0.5 if value is None else (float(value) - f.var.lo) / (f.var.hi - f.var.lo))
    return np.clip(np.array(s), 0.0, 1.0)


def _exact_row(problem: Sizing, free: list[_Free], s: np.ndarray, refine: bool = True):
    """(violation, objective, s, exact) of one design, or None if it cannot be simulated;
    without ``refine``, at the best start of the dense sweep (see :func:`_exact_case`)."""
    values = _values(problem, free, s)
    try:
        exact = [_exact_case(problem, values, c, refine) for c in problem.load_cases]
    except ValueError:
        return None  # an inconsistent corner of the box (e.g. break inside the elastic range)
    return (_violation(problem, exact), _objective_value(problem, values, exact), s, exact)


def _from_start(
    problem,
    free,
    s0,
    exact0,
    max_rounds,
    verbose,
    options=None,
    fallback=True,
    trust=None,
    cut=False,
    probe=False,
):
    """One start: solve, verify, exchange timings and back off until verified.  Without
    ``fallback`` IPOPT only gets its warm start (see :meth:`_NLP.solve`); with ``cut``
    the windows are cut at unloadings from the first round on (else from the first round
    that fails to verify on a run that unloads, see :func:`_windows`); a ``probe`` is
    solved on the wide band only."""
    backoff: dict = {}
    extra: list = []
    scens = _scenarios(problem, exact0, cut=cut)
    best = None
    method = problem.method
    s_trust = np.asarray(s0, dtype=float)
    nlp = w = None
    for round_ in range(max_rounds):
        if round_ == 1:
            # Later rounds start next to a solution: one that IPOPT cannot finish within
            # its warm cap is not worth a cold restart (it is kept only if better).
            fallback = False
        if nlp is not None and w is not None:
            # Only a limit moved: the same NLP, from its own last solution.
            nlp.set_backoff(backoff)
            w, stats = nlp.solve(w, fallback=False)
        else:
            box = None if trust is None else (s_trust - trust, s_trust + trust)
            nlp = _NLP(replace(problem, method=method), free, scens, backoff, options, box, probe)
            w, stats = nlp.solve(nlp.guess(s0), fallback=fallback)
        cand = _candidate(problem, free, nlp, w, stats)
        if not cand["verified"] and nlp.defers_narrow and stats["return_status"] in _CONVERGED:
            fine = nlp.narrow(w, _NARROW_ITER)  # the wide band's own error may be what failed
            if fine is not None:
                w, stats = fine
                cand = _candidate(problem, free, nlp, w, stats)
        s, exact = cand["s"], cand["exact"]
        if verbose:
            print(
                f"  round: objective {cand['objective']:.5g}, violation "
                f"{cand['violation']:.2e}, verified {cand['verified']}, "
                f"{stats['return_status']}, {stats['iter_count']} it, "
                f"{len(scens)} scenarios × {method.intervals} intervals"
            )
        if best is None or _better(cand, best):
            best = cand
        short = _horizon_short(scens, exact)
        if stats["return_status"] not in _CONVERGED and not short:
            break  # neither a new timing nor a back-off helps a problem IPOPT cannot solve
        changed = _exchange(problem, scens, exact, extra)
        changed = changed or _windows_moved(scens, exact, nlp.starts(w))
        if not (cut or cand["verified"]) and _cuts_differ(exact, scens):
            cut = changed = True  # the memoryless law misread an unloading: cut there
        if not (short or changed):
            # With every worst timing seen and the horizon long enough, a disagreement of
            # the NLP with the exact run is the discretisation's (refine the mesh, up to
            # 4 times) or else the smooth model's error (back off the exceeded limit).
            # A bottoming exact run disagrees by its impact, which no finer mesh of the
            # smooth model resolves: the limit is backed off first.
            bottomed = any(e.bottomed for e in exact)
            fine = method.intervals >= 4 * problem.method.intervals
            if not (bottomed or fine or _figures_agree(cand)):
                method, changed = replace(method, intervals=2 * method.intervals), True
            elif _back_off(problem, exact, backoff):
                continue  # keep nlp and w: only the limits move
        if not (changed or short):
            break
        scens = _scenarios(problem, exact, extra, cut)
        s0, nlp, w = s, None, None
    for _ in range(2 if problem.polish and best is not None and best["verified"] else 0):
        best = _polished(problem, free, best, verbose)
    return best


def _candidate(problem: Sizing, free: list[_Free], nlp, w, stats: dict) -> dict:
    """An NLP solution with its exact runs, figures, objective, violation and verdict."""
    s = np.clip(w[: len(free)], 0.0, 1.0)
    values = _values(problem, free, s)
    exact = [_exact_case(problem, values, c) for c in problem.load_cases]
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
        objective=_objective_value(problem, values, exact),
        violation=_violation(problem, exact),
    )
    cand["verified"] = _agrees(problem, cand)
    return cand


def _polished(problem: Sizing, free: list[_Free], best: dict, verbose: bool):
    """One more solve of ``best``'s NLP with the mesh's knots at the kinks of ``best``'s own
    exact runs, not those of the round's start design: the NLP's optimum then converges
    to the exact one at the collocation's order (otherwise it stalls at the knots'
    offset, about 2e-5 relative on the known-optimum test), with a limit the exact run
    exceeds backed off as in :func:`_from_start`.  Kept if verified and no worse.  Costs
    one to three warm NLP solves (``Sizing.polish``, off by default)."""
    old = best["nlp"]
    scens = [
        replace(sc, knots=best["exact"][sc.case].runs.kinks(sc.start)) for sc in old.scens
    ]
    backoff, options, box = old.args
    backoff = dict(backoff)
    nlp = _NLP(old.problem, free, scens, backoff, options, box)
    w = nlp.guess(best["s"])
    for _ in range(3):  # the exact run may exceed a limit by the finer error: back off
        w, stats = nlp.solve(w, fallback=False)
        cand = _candidate(problem, free, nlp, w, stats)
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


def _run(problem: Sizing, values: dict, case: LoadCase, start: float | None):
    """The reference simulation (trajectory and events) of a design on a load case at one
    secondary start."""
    axis = problem.axis(case.axis)
    seat = axis.seat(values[axis.name], problem.mass, 1e-4)
    return simulate(
        seat,
        _scenario_pulse(case, start),
        mass=problem.mass,
        weight=case.weight,
        v0=case.v0,
        g=problem.g,
    )


def _horizon_short(scens: list[_Scen], exact: list[_Exact]) -> bool:
    """Whether a run's last window's exact largest stroke comes after (or near) the end
    of its transcription (the others end where the next starts)."""
    for sc in scens:
        w = _window_of(sc, exact, _CUT_MOVE)  # a cut moves with the design
        last = w is not None and math.isinf(w.t_next)
        if last and w.t_top > sc.t0 + 0.9 * (sc.t_end - sc.t0):
            return True
    return False


def _window_of(sc: _Scen, exact: list[_Exact], tol: float = 1e-9) -> _Window | None:
    """The exact run's window that starts within ``tol`` of where the scenario does (None:
    none does, the run's windows were cut elsewhere)."""
    windows = [w for w in _windows_of(sc, exact) if abs(w.t0 - sc.t0) < tol]
    return min(windows, key=lambda w: abs(w.t0 - sc.t0), default=None)


def _windows_of(sc: _Scen, exact: list[_Exact]) -> list[_Window]:
    """The exact run's windows at the scenario's secondary timing."""
    return exact[sc.case].runs.windows(sc.start, split=sc.cut)


def _windows_moved(scens: list[_Scen], exact: list[_Exact], starts: list[float]) -> bool:
    """Whether the scenarios' windows no longer match the exact run of the round's
    design: a cut appeared, vanished or lies more than :data:`_CUT_MOVE` from where the
    NLP's solution put it (``starts``, the windows' starts)."""
    for sc, t0 in zip(scens, starts, strict=True):
        windows = _windows_of(sc, exact)
        mine = [o for o in scens if o.case == sc.case and _same_start(o.start, sc.start)]
        if len(windows) != len(mine):
            return True
        if min(abs(w.t0 - t0) for w in windows) > _CUT_MOVE:
            return True
    return False


# How far an unloading cut may drift from the exact run's before the scenarios are rebuilt.
# A cut a little early is still exact (the fixed memory yields again beyond it); one late
# leaves a short unloading to the memoryless law.
_CUT_MOVE = 1e-3


def _same_start(a: float | None, b: float | None) -> bool:
    return a == b or (a is not None and b is not None and abs(a - b) < 1e-9)


def _better(a, b) -> bool:
    """Verified first, then what IPOPT solved, then feasible, then the lower objective."""

    def key(c):
        converged = c["stats"]["return_status"] in _CONVERGED
        infeasible = c["violation"] > FEASIBLE
        return (c["verified"], converged, not infeasible, -c["violation"] or -c["objective"])

    return key(a) > key(b)


def _agrees(problem: Sizing, cand) -> bool:
    """Exact and NLP figures within 0.5 % in peak and 1 mm in stroke on every load case,
    all constraints met (a maximum over all cases would let one case hide another's)."""
    if cand["violation"] > FEASIBLE or cand["stats"]["return_status"] not in _CONVERGED:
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


def _exchange(problem: Sizing, scens: list[_Scen], exact: list[_Exact], extra: list) -> bool:
    """Add each worst-case timing the NLP has not seen yet."""
    added = False
    for i, (case, e) in enumerate(zip(problem.load_cases, exact, strict=True)):
        if not case.worst:
            continue
        for start in {e.peak_start, e.stroke_start}:
            seen = any(
                sc.case == i and sc.start is not None and abs(sc.start - start) < 1e-6
                for sc in scens
            )
            if not seen:
                extra.append((i, start))
                added = True
    return added


def _back_off(problem: Sizing, exact: list[_Exact], backoff: dict) -> bool:
    """Tighten a limit the exact simulation exceeds, by the excess (plus a margin)."""
    changed = False
    for case, e in zip(problem.load_cases, exact, strict=True):
        axis = problem.axis(case.axis)
        over = e.stroke / axis.stroke_limit - 1.0
        if over > 0.0:
            key = ("stroke", axis.name)
            backoff[key] = backoff.get(key, 0.0) + 1.2 * over + 1e-5
            changed = True
        if e.bottomed:
            key = ("no bottoming", axis.name)
            backoff[key] = backoff.get(key, 0.0) + 2e-3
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


def _failed(problem: Sizing, why: str, t_start: float) -> SizingResult:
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


def _result(
    problem: Sizing, free, cand, t_start: float, starts: int, diagnosis: dict | None = None
) -> SizingResult:
    exact, values = cand["exact"], cand["values"]
    status = "optimal" if cand["verified"] else "unverified"
    if cand["violation"] > FEASIBLE:
        diagnosis = diagnosis or _diagnosis(problem, exact)
        ipopt_says = cand["stats"]["return_status"] in _INFEASIBLE
        ipopt_says = ipopt_says or cand.get("infeasible_detected", False)
        if ipopt_says or diagnosis["no_seat_can"]:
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
                "broke": e.broke,
                "dri": e.dri if problem.axis(case.axis).dri_limit is not None else None,
            }
        )
    design = {a.name: {k: float(v) for k, v in values[a.name].items()} for a in problem.axes}
    for a in problem.axes:
        seat = a.seat(values[a.name], problem.mass, 1e-4)
        design[a.name].update(stiffness=float(seat.stiffness))
        if a.family is not None:
            design[a.name].update(strength=float(seat.strength))
    return SizingResult(
        status=status,
        success=status == "optimal",
        verified=cand["verified"],
        message=cand.get("message", cand["stats"]["return_status"]),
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
        active=[] if cand["nlp"] is None else _active(problem, cand),
        violation=cand["violation"],
        diagnosis=diagnosis,
        starts=starts,
        solve_time_s=time.perf_counter() - t_start,
    )


_INFEASIBLE = ("Infeasible_Problem_Detected", "Restoration_Failed")


def _diagnosis(problem: Sizing, exact: list[_Exact]) -> dict:
    """What the best design found violates (exact figures, by how much) and whether any
    seat at all could meet each tolerance with its stroke: the limiting-performance bound
    (:func:`seatopt.bounds.check_feasible`, a lower bound valid for every seat, passive or
    active) of each load case whose axis has a peak tolerance.  For a pulse family the
    bound is taken at the pulse's own secondary timing: one member that no seat survives
    is enough to prove the family impossible."""
    from .bounds import check_feasible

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


def worth_text(active: dict) -> str:
    """What relaxing an active constraint (a row of ``SizingResult.active``) is worth."""
    if active["per"] == "m":
        return f"{active['d_objective_per_inch']:+.4g} {active['unit']} per inch"
    if active["per"] == "DRI":
        return f"{active['d_objective_d_limit']:+.4g} {active['unit']} per unit of DRI"
    return f"{active['d_objective_per_g']:+.4g} {active['unit']} per g"


def _active(problem: Sizing, cand) -> list[dict]:
    """Active constraints and what relaxing each is worth: d(objective)/d(limit).

    IPOPT's multiplier λ of a constraint g ≤ u is −∂f*/∂u.  Every group here is scaled so
    that u is the limit divided by itself (x/S ≤ 1, A/A_lim ≤ 1), so ∂f*/∂S = −λ·c/S with c
    the objective's scale (10 g for the peak, 1 kg for the mass).
    """
    lam = cand["stats"]["lam_g"]
    scale = 10.0 if problem.objective == "peak_g" else 1.0
    unit = "g" if problem.objective == "peak_g" else "kg"
    totals: dict[tuple, float] = {}
    for tag, lo, hi in cand["nlp"].groups:
        totals[tag] = totals.get(tag, 0.0) + float(np.sum(lam[lo:hi]))
    out = []
    for (kind, axis_name), lam_sum in totals.items():
        if abs(lam_sum) < 1e-8 or kind in ("peak", "plateau ≤ strength"):
            continue  # the epigraph's own multiplier is 1; the ordering is not a limit
        axis = problem.axis(axis_name)
        # (the limit the group is scaled by, the unit of d limit, per-unit extra)
        limit, per, extra = {
            "DRI": (axis.dri_limit, "DRI", None),
            "peak limit": (axis.peak_limit, "m/s^2", ("d_objective_per_g", problem.g)),
        }.get(kind, (axis.stroke_limit, "m", ("d_objective_per_inch", 0.0254)))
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
    return out
