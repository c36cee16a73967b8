"""CasADi transcription of one seat–occupant trajectory.

The ODE knows nothing of its discretisation: :func:`transcribe` takes a *strategy object*,
:class:`Collocation` (direct collocation, Legendre–Gauss–Radau, degree 3 by default) or
:class:`MultipleShooting` (RK4 with substeps), and returns the trajectory's decision
variables, its defect constraints and the expressions the optimiser constrains: the
occupant deceleration F/m and the distortion x at every evaluation point.

The dynamics are those of :mod:`seatopt.simulate` with the seat law evaluated by the smooth
back-end (:class:`seatopt.physics.backend.Smooth`)::

    ẋ = v,    v̇ = a(t) + g_w − F(x, v, x_m)/m,    ẋ_m = ramp(v)·step(x − x_m)

where x_m, the largest distortion so far, is carried only by hysteretic laws.  Its smooth
evolution lags the true running maximum by a few smoothing widths; the exact simulator,
which re-simulates every optimum, has the true memory.  Everything is scaled to order one:
distortions by ``x_scale`` (the stroke limit), rates by ``v_scale`` (the pulse's ΔV).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from ..physics.backend import Smooth
from ..physics.dri import OMEGA, ZETA
from ..physics.pulses import Pulse
from ..physics.seats import ForceLaw

__all__ = [
    "Collocation",
    "MultipleShooting",
    "Method",
    "Scenario",
    "TrajectoryNLP",
    "transcribe",
    "mesh",
    "enough_intervals",
    "KINK_ROOM",
]

SMOOTH = Smooth()


@dataclass(frozen=True)
class Collocation:
    """Direct collocation on ``intervals`` mesh intervals, ``degree`` Radau points each.

    Parameters
    ----------
    intervals : int
        Mesh intervals of a window (at least; :func:`mesh` adds some for many pulse
        corners).
    degree : int
        Legendre–Gauss–Radau collocation points per interval, the last at its end.
    """

    intervals: int = 120
    degree: int = 3


@dataclass(frozen=True)
class MultipleShooting:
    """Multiple shooting: one RK4 integrator of ``substeps`` steps per mesh interval.

    Parameters
    ----------
    intervals : int
        Mesh intervals of a window (at least; :func:`mesh` adds some for many pulse
        corners).
    substeps : int
        RK4 steps per interval.
    """

    intervals: int = 120
    substeps: int = 4


Method = Collocation | MultipleShooting
"""A transcription strategy."""


@dataclass(frozen=True)
class Scenario:
    """One trajectory to transcribe: a pulse met by an occupant of ``mass``.

    ``memory`` carries the hysteretic seat's largest distortion as a state; without it the
    NLP loads and unloads along the backbone, which changes nothing before the first
    maximum of the distortion and is what a single pulse needs (the exact re-simulation,
    with the true hysteresis, is the judge).

    A later piece of a run (a later deceleration of a sequence, or the run after an
    unloading) is transcribed on its own window [t0, t_end], from the scaled state ``z0``
    (CasADi symbols: the solver chains it to the previous window's end state, see
    :attr:`TrajectoryNLP.z_end`) or from (``x0``, ``v0``), with the largest distortion so
    far fixed at ``x_max``: the seat then reloads along its unloading line and yields
    again on the backbone beyond x_max, which is exact up to the window's largest
    distortion (after it, a new unloading would need the memory to grow).

    Parameters
    ----------
    pulse : Pulse
        The seat's deceleration a(t), m/s².
    mass : float
        Occupant mass m, kg.
    weight : bool
        Whether the occupant's weight m·g acts along the axis.
    t_end : float
        End of the window, s.
    x_scale : float
        Scale of the distortions in the NLP (the stroke limit), m.
    v_scale : float
        Scale of the rates in the NLP (the pulse's ΔV), m/s.
    g : float
        Standard gravity, m/s².
    memory : bool
        Whether a hysteretic seat carries its largest distortion x_m as a state.
    v0 : float
        Occupant velocity relative to the seat at t0 (without ``z0``), m/s.
    knots : tuple of float
        Times (s) the mesh keeps as nodes (the exact run's kinks).
    t0 : float
        Start of the window, s.
    x0 : float or None
        Distortion at t0, m; None: the slack, statically loaded by the weight if on.
    x_max : float, casadi.SX or None
        The largest distortion so far, held fixed in a memoryless window, m; None for
        none yet.
    dri : bool
        Whether to carry the spine model's (δ, δ′) and output the DRI
        (:mod:`seatopt.physics.dri`).
    z0 : casadi.SX or None
        The whole scaled initial state, overriding ``x0`` and ``v0``.
    """

    pulse: Pulse
    mass: float
    weight: bool
    t_end: float
    x_scale: float
    v_scale: float
    g: float = 9.80665
    memory: bool = False
    v0: float = 0.0
    knots: tuple[float, ...] = ()
    t0: float = 0.0
    x0: float | None = None
    x_max: float | ca.SX | None = None
    dri: bool = False
    z0: ca.SX | None = None


@dataclass
class TrajectoryNLP:
    """The transcribed trajectory: MX variables, bounds, defects and constrained outputs.

    Parameters
    ----------
    w : casadi.MX
        The trajectory's decision variables (scaled states).
    lbw, ubw : ndarray
        Their bounds (unbounded).
    defects : casadi.MX
        The defect constraints, zero on a trajectory of the model.
    decel : casadi.MX
        Occupant deceleration F/m (m/s²) at every evaluation point.
    stroke : casadi.MX
        Distortion x (m) at every evaluation point.
    times : ndarray
        The evaluation points' times, s.
    nodes : ndarray
        Mesh node times, s.
    node_x : casadi.MX
        Distortion at the nodes (m), for warm starts and plots.
    guess : callable
        (t, x, v[, spine (t, δ, δ′)]) samples (SI) -> initial values of ``w``.
    z_end : casadi.MX
        The scaled state at t_end, for a window that continues from it.
    inputs : tuple of casadi.MX
        What the intervals are given: initial state, interval lengths, pulse, θ.
    settle : callable
        (z0, lengths, pulse, θ, w0) -> ``w`` satisfying the defects, solved interval by
        interval from the guess w0 (numbers in and out, see :func:`_settler`).
    dri : casadi.MX or None
        ω²δ/g, the DRI, at every evaluation point (collocation) or node (shooting), if
        the scenario carries the spine model.
    """

    w: ca.MX
    lbw: np.ndarray
    ubw: np.ndarray
    defects: ca.MX
    decel: ca.MX
    stroke: ca.MX
    times: np.ndarray
    nodes: np.ndarray
    node_x: ca.MX
    guess: Callable[..., np.ndarray]
    z_end: ca.MX
    inputs: tuple
    settle: Callable[..., np.ndarray]
    dri: ca.MX | None = None


KINK_ROOM = 4  # force-law kinks a mesh keeps nodes for beside the pulse's corners


def enough_intervals(intervals: int, corners: int) -> int:
    """The intervals :func:`mesh` lays on a window.

    ``intervals``, or more where ``corners`` pulse corners and :data:`KINK_ROOM` kinks
    would not all be nodes of half the intervals.

    Parameters
    ----------
    intervals : int
        The transcription's intervals.
    corners : int
        The pulse's corners inside the window.

    Returns
    -------
    int
        The mesh intervals.
    """
    return max(intervals, 2 * (corners + 1 + KINK_ROOM))


def mesh(
    pulse: Pulse,
    t_end: float,
    intervals: int,
    knots: Iterable[float] = (),
    t0: float = 0.0,
) -> np.ndarray:
    """At least ``intervals`` mesh intervals on [t0, t_end], with every pulse corner and
    every extra knot a node.

    The solver passes the kink times of the exact simulation of the current design
    (contact, yield, crush, bottoming) as knots, so that no collocation polynomial
    straddles a kink of the force law.  The count depends on the pulse and the window,
    never on the design, so that the NLP's structure does not: ``intervals``, raised where
    the pulse has many corners (a sampled record has one per sample) so that every corner
    is a node with room left for :data:`KINK_ROOM` kinks.  The K segments between knots
    get one interval each and the rest by largest remainder in proportion to their
    length, so every interval is shorter than t_end/(N − K).  Knots closer than a
    thousandth of t_end/N to a kept one are merged; extra knots beyond N/2 are dropped.

    Parameters
    ----------
    pulse : Pulse
        The pulse, whose corners (:meth:`~seatopt.physics.pulses.Pulse.corners`) become
        nodes.
    t_end : float
        End of the window, s.
    intervals : int
        The least number of intervals N.
    knots : iterable of float
        Extra node times (s); those outside (t0, t_end) are ignored.
    t0 : float
        Start of the window, s.

    Returns
    -------
    ndarray
        The node times, s, increasing from t0 to t_end.
    """
    span = t_end - t0
    corners = [c for c in pulse.corners() if t0 < c < t_end]
    intervals = enough_intervals(intervals, len(corners))
    tol = 1e-3 * span / intervals
    extra = [k for k in knots if t0 < k < t_end]
    kept: list[float] = [t0, t_end]
    for k in [*sorted(corners), *sorted(extra)]:
        if len(kept) - 1 >= intervals // 2:
            break
        if min(abs(k - q) for q in kept) > tol:
            kept.append(k)
    kept.sort()
    lengths = np.diff(kept)
    spare = intervals - lengths.size
    share = lengths / span * spare
    counts = 1 + np.floor(share).astype(int)
    order = np.argsort(-(share - np.floor(share)))
    counts[order[: intervals - int(counts.sum())]] += 1
    nodes = [t0]
    for lo, hi, n in zip(kept[:-1], kept[1:], counts, strict=True):
        nodes += list(np.linspace(lo, hi, n + 1)[1:])
    return np.array(nodes)


def _dynamics(seat: ForceLaw, sc: Scenario):
    """Scaled right-hand side f(a, state) and the occupant deceleration F/m."""
    g_w = sc.g if sc.weight else 0.0
    xs, vs = sc.x_scale, sc.v_scale
    width_v = 1e-3 * vs

    memory = seat.hysteretic and sc.memory

    def rhs(a, z):
        x, v = z[0] * xs, z[1] * vs
        x_m = z[2] * xs if memory else sc.x_max
        f = seat.force(x, v, x_m, sc.mass, SMOOTH)
        dz = [v / xs, (a + g_w - f / sc.mass) / vs]
        if memory:
            grow = SMOOTH.ramp(v, width_v) * SMOOTH.step(x - x_m, seat.smoothing)
            dz.append(grow / xs)
        if sc.dri:
            # The spine model driven by F/m, δ in units of g/ω² and δ′ of g/ω: O(DRI).
            d, d_rate = z[-2], z[-1]
            dz += [OMEGA * d_rate, (f / sc.mass / sc.g - 2 * ZETA * d_rate - d) * OMEGA]
        return ca.vertcat(*dz), f / sc.mass

    return rhs


def _initial_state(seat: ForceLaw, sc: Scenario) -> list:
    """Scaled initial state: ``z0`` if given; else ``x0`` if given, else statically loaded
    by the weight if it is on; moving at v0."""
    if sc.z0 is not None:
        return [sc.z0[i] for i in range(_states(seat, sc))]
    x0 = seat.slack if sc.x0 is None else sc.x0
    if sc.weight and sc.x0 is None:
        x0 = x0 + sc.mass * sc.g / seat.stiffness  # the weight stays in the elastic range
    z = [x0 / sc.x_scale, sc.v0 / sc.v_scale]
    if seat.hysteretic and sc.memory:
        z.append(x0 / sc.x_scale)
    if sc.dri:  # the spine at rest, statically compressed by the weight if it is on
        z += [1.0 if sc.weight else 0.0, 0.0]
    return z


def _states(seat: ForceLaw, sc: Scenario) -> int:
    return 2 + (seat.hysteretic and sc.memory) + 2 * sc.dri


def _theta(theta):
    """The seat's free symbols as (SX inputs, MX arguments); empty for a numeric seat."""
    if theta is None:
        return ca.SX(0, 1), ca.MX(0, 1)
    return theta


def transcribe(
    seat: ForceLaw,
    sc: Scenario,
    method: Method | None = None,
    theta: tuple[ca.SX, ca.MX] | None = None,
    span: tuple[ca.MX | float, ca.MX | float] | None = None,
) -> TrajectoryNLP:
    """Transcribe the trajectory of ``seat`` in ``sc``.

    The seat's parameters may be CasADi SX expressions of the symbols ``theta[0]`` (an SX
    column); ``theta[1]`` is the MX column the NLP passes in their place.  One mesh
    interval is traced once into an SX :class:`casadi.Function` and mapped over all
    intervals, so that the NLP graph (MX) stays small and builds in milliseconds whatever
    the number of intervals; the pulse enters as its numeric value at every evaluation
    point.

    ``span``, MX expressions (t0, t_end), makes the window's ends move with the solution:
    the mesh laid on [sc.t0, sc.t_end] is stretched onto them, and the pulse is then
    evaluated symbolically at the moving points.

    Parameters
    ----------
    seat : ForceLaw
        The seat's force law, numeric or with SX parameters.
    sc : Scenario
        The trajectory's pulse, occupant, window and scales.
    method : Collocation, MultipleShooting or None
        The transcription; None for ``Collocation()``.
    theta : (casadi.SX, casadi.MX) or None
        The seat's free symbols and the NLP's arguments in their place; None for a
        numeric seat.
    span : (casadi.MX or float, casadi.MX or float) or None
        The window's moving ends (s), or None for the fixed [sc.t0, sc.t_end].

    Returns
    -------
    TrajectoryNLP
        The trajectory's variables, defects and outputs.
    """
    method = Collocation() if method is None else method
    nodes = mesh(sc.pulse, sc.t_end, method.intervals, sc.knots, sc.t0)
    nz = _states(seat, sc)
    th_sx, th_mx = _theta(theta)
    rhs = _dynamics(seat, sc)
    z0 = ca.Function("z0", [th_sx], [ca.vertcat(*_initial_state(seat, sc))])(th_mx)
    grid = _Grid(sc.pulse, nodes, span)
    if isinstance(method, Collocation):
        return _collocation(rhs, nz, z0, grid, sc, method.degree, th_sx, th_mx)
    return _shooting(rhs, nz, z0, grid, sc, method.substeps, th_sx, th_mx)


class _Grid:
    """The mesh's interval lengths and the pulse at given fractions of every interval:
    numbers on a fixed window, MX expressions on a moving one (see :func:`transcribe`)."""

    def __init__(self, pulse: Pulse, nodes: np.ndarray, span=None):
        self.pulse, self.nodes, self.span = pulse, nodes, span
        self.hs = np.diff(nodes)

    def lengths(self):
        hs = ca.DM(self.hs).T
        return hs if self.span is None else hs * self._stretch()

    def _stretch(self):
        t0, t_end = self.span
        return (t_end - t0) / (self.nodes[-1] - self.nodes[0])

    def pulse_at(self, frac: np.ndarray):
        """The pulse at t_i + frac[j]·h_i: a (len(frac), n) matrix, DM or MX."""
        times = self.nodes[:-1][None, :] + frac[:, None] * self.hs[None, :]
        if self.span is None:
            acc = np.asarray(self.pulse(times.ravel(order="F")), dtype=float)
            return ca.DM(acc.reshape(times.shape, order="F"))
        t_sx = ca.SX.sym("t")
        pulse = ca.Function("pulse", [t_sx], [self.pulse(t_sx)])
        offsets = ca.DM(times.ravel(order="F") - self.nodes[0]).T
        acc = pulse.map(times.size)(self.span[0] + offsets * self._stretch())
        return ca.reshape(acc, times.shape[0], times.shape[1])


@cache
def _radau(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """Radau points τ (with 0 prepended) and the derivative matrix C[j, r] = ℓ_j'(τ_r)."""
    tau = np.append(0.0, ca.collocation_points(degree, "radau"))
    c_mat = np.zeros((degree + 1, degree + 1))
    for j in range(degree + 1):
        basis = np.poly1d([1.0])
        for r in range(degree + 1):
            if r != j:
                basis *= np.poly1d([1.0, -tau[r]]) / (tau[j] - tau[r])
        deriv = np.polyder(basis)
        for r in range(degree + 1):
            c_mat[j, r] = deriv(tau[r])
    return tau, c_mat


def _collocation(rhs, nz, z0, grid: _Grid, sc: Scenario, degree, th_sx, th_mx) -> TrajectoryNLP:
    tau, c_mat = _radau(degree)
    zs, zc = ca.SX.sym("zs", nz), ca.SX.sym("zc", nz, degree)
    h, a = ca.SX.sym("h"), ca.SX.sym("a", degree)
    pts = [zs] + [zc[:, j] for j in range(degree)]
    defects, decel, stroke = [], [], []
    for j in range(1, degree + 1):
        dz, acc = rhs(a[j - 1], pts[j])
        slope = sum(c_mat[r, j] * pts[r] for r in range(degree + 1))
        defects.append(h * dz - slope)
        decel.append(acc)
        stroke.append(pts[j][0] * sc.x_scale)
    step = ca.Function(
        "radau_interval",
        [zs, ca.vec(zc), h, a, th_sx],
        [ca.vertcat(*defects), ca.vertcat(*decel), ca.vertcat(*stroke)],
    )
    nodes = grid.nodes
    n = nodes.size - 1
    times = nodes[:-1][None, :] + tau[1:, None] * grid.hs[None, :]  # (degree, n)
    acc = grid.pulse_at(tau[1:])
    w = ca.MX.sym("z", nz * degree, n)
    starts = ca.horzcat(z0, w[nz * (degree - 1) :, : n - 1])
    inputs = (z0, grid.lengths(), acc, th_mx)
    d, dec, x = step.map(n)(starts, w, inputs[1], acc, ca.repmat(th_mx, 1, n))
    node_x = ca.vertcat(z0[0], w[nz * (degree - 1), :].T) * sc.x_scale
    t_eval = times.ravel(order="F")

    def guess(t_s: np.ndarray, x_s: np.ndarray, v_s=None, spine=None) -> np.ndarray:
        return _guess_from_samples(t_s, x_s, v_s, t_eval, nz, sc, spine)

    dri = None
    if sc.dri:  # the spine state δ, already in DRI units, at every collocation point
        dri = ca.vec(w[[j * nz + nz - 2 for j in range(degree)], :])
    z_end = w[nz * (degree - 1) :, n - 1]  # the last Radau point is the interval's end
    parts = (ca.vec(w), d, dec, x, t_eval, nodes, node_x, guess, z_end, dri)
    return _assemble(*parts, inputs, _settler(step, nz, n))


def _shooting(rhs, nz, z0, grid: _Grid, sc: Scenario, substeps, th_sx, th_mx) -> TrajectoryNLP:
    zs, ze = ca.SX.sym("zs", nz), ca.SX.sym("ze", nz)
    h, a = ca.SX.sym("h"), ca.SX.sym("a", 2 * substeps + 1)
    hh = h / substeps
    zi, decel, stroke = zs, [], []
    for s in range(substeps):
        a0, am, a1 = a[2 * s], a[2 * s + 1], a[2 * s + 2]
        k1, acc = rhs(a0, zi)
        k2, _ = rhs(am, zi + 0.5 * hh * k1)
        k3, _ = rhs(am, zi + 0.5 * hh * k2)
        k4, _ = rhs(a1, zi + hh * k3)
        if s > 0:
            decel.append(acc)
            stroke.append(zi[0] * sc.x_scale)
        zi = zi + hh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    _, acc_end = rhs(a[-1], ze)
    decel.append(acc_end)
    stroke.append(ze[0] * sc.x_scale)
    step = ca.Function(
        "rk4_interval",
        [zs, ze, h, a, th_sx],
        [zi - ze, ca.vertcat(*decel), ca.vertcat(*stroke)],
    )
    nodes, hs = grid.nodes, grid.hs
    n = nodes.size - 1
    acc = grid.pulse_at(np.arange(2 * substeps + 1) / (2 * substeps))
    w = ca.MX.sym("z", nz, n)
    starts = ca.horzcat(z0, w[:, : n - 1])
    inputs = (z0, grid.lengths(), acc, th_mx)
    d, dec, x = step.map(n)(starts, w, inputs[1], acc, ca.repmat(th_mx, 1, n))
    t_out = nodes[:-1][None, :] + (np.arange(1, substeps + 1) / substeps)[:, None] * hs[None, :]
    t_eval = t_out.ravel(order="F")
    node_x = ca.vertcat(z0[0], w[0, :].T) * sc.x_scale

    def guess(t_s: np.ndarray, x_s: np.ndarray, v_s=None, spine=None) -> np.ndarray:
        return _guess_from_samples(t_s, x_s, v_s, nodes[1:], nz, sc, spine)

    dri = ca.vec(w[nz - 2, :]) if sc.dri else None  # at the nodes only
    parts = (ca.vec(w), d, dec, x, t_eval, nodes, node_x, guess, w[:, n - 1], dri)
    return _assemble(*parts, inputs, _settler(step, nz, n))


def _settler(step: ca.Function, nz: int, n: int):
    """The trajectory that satisfies the defects exactly, interval after interval from
    the initial state, each interval's unknowns (collocation states, or a shooting
    interval's end) found by Newton's method from a guess: (z0, lengths, pulse, θ, w0)
    -> w, numbers in and out.

    Started from an exact run's samples, IPOPT begins off its own model wherever the
    smooth law departs from the exact one: after the largest stroke a memoryless seat
    reloads along its backbone where the exact one unloads elastically (defects of 3e-2
    on the cargo 180 ft/s seat), and its small warm-start barrier then once needed 600
    iterations.  From the settled trajectory only the limits can be off.
    """
    col = step.size1_in(1)
    # built on first use: a transcription used outside the solver need not
    sweep: list[ca.Function] = []

    def settle(z0, hs, acc, theta, w0: np.ndarray) -> np.ndarray:
        if not sweep:
            sweep.append(_newton_sweep(step, nz, n))
        theta = ca.repmat(ca.DM(theta), 1, n)
        _, w = sweep[0](z0, ca.reshape(ca.DM(w0), col, n), hs, acc, theta)
        return np.array(ca.vec(w)).ravel()

    return settle


def _newton_sweep(step: ca.Function, nz: int, n: int) -> ca.Function:
    """Newton on one interval's defects for its unknowns, accumulated over n intervals:
    (z0, guesses, lengths, pulse, θ) -> (end states, unknowns)."""
    col, n_a, n_th = step.size1_in(1), step.size1_in(3), step.size1_in(4)
    w_sx, zs = ca.SX.sym("w", col), ca.SX.sym("zs", nz)
    h, a, th = ca.SX.sym("h"), ca.SX.sym("a", n_a), ca.SX.sym("th", n_th)
    residual = ca.Function("residual", [w_sx, zs, h, a, th], [step(zs, w_sx, h, a, th)[0]])
    newton = ca.rootfinder(
        "newton", "newton", residual, {"error_on_fail": False, "max_iter": 30, "abstol": 1e-12}
    )
    w_mx, zs_mx = ca.MX.sym("w", col), ca.MX.sym("zs", nz)
    h_mx, a_mx, th_mx = ca.MX.sym("h"), ca.MX.sym("a", n_a), ca.MX.sym("th", n_th)
    w_new = newton(w_mx, zs_mx, h_mx, a_mx, th_mx)
    one = ca.Function("settle", [zs_mx, w_mx, h_mx, a_mx, th_mx], [w_new[col - nz :], w_new])
    return one.mapaccum("settle_all", n)


def _assemble(
    w, defects, decel, stroke, times, nodes, node_x, guess, z_end, dri, inputs, settle
) -> TrajectoryNLP:
    n = w.numel()
    return TrajectoryNLP(
        w=w,
        lbw=np.full(n, -np.inf),
        ubw=np.full(n, np.inf),
        defects=ca.vec(defects),
        decel=ca.vec(decel),
        stroke=ca.vec(stroke),
        times=np.asarray(times),
        nodes=nodes,
        node_x=node_x,
        guess=guess,
        z_end=z_end,
        dri=dri,
        inputs=inputs,
        settle=settle,
    )


def _guess_from_samples(t_s, x_s, v_s, at, nz, sc: Scenario, spine=None) -> np.ndarray:
    """Initial guess for the trajectory variables from (t, x, v) samples of a simulation
    (v, if not given, a finite difference of x over the points) and, for a scenario with
    the spine model, (t, δ, δ′) samples of its response (SI)."""
    x = np.interp(at, t_s, x_s)
    if v_s is not None:
        v = np.interp(at, t_s, v_s)
    else:
        v = np.gradient(x, at) if at.size > 1 else np.zeros_like(x)
    cols = [x / sc.x_scale, v / sc.v_scale]
    if sc.memory and nz - 2 * sc.dri == 3:  # the samples' running maximum, from their start
        cols.append(np.interp(at, t_s, np.maximum.accumulate(x_s)) / sc.x_scale)
    if sc.dri:
        t_d, delta, rate = spine if spine is not None else (at, 0 * at, 0 * at)
        cols += [
            np.interp(at, t_d, delta) * OMEGA**2 / sc.g,
            np.interp(at, t_d, rate) * OMEGA / sc.g,
        ]
    return np.column_stack(cols).ravel()
