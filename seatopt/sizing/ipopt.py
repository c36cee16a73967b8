"""IPOPT as the sizing NLP uses it: the solver of one NLP (:class:`Ipopt`), its options,
iteration cap and work budget (:class:`Work`), the smoothing bands of the two stages and
the return statuses that count as converged.

The NLP's graph (:mod:`seatopt.sizing.assemble`) knows nothing of the solver; this
module knows nothing of the graph beyond its sizes.
"""

from __future__ import annotations

import math
import time
from typing import Any

import casadi as ca
import numpy as np

from .. import interrupt

__all__ = [
    "CONVERGED",
    "EPS",
    "NARROW_ITER",
    "WARM_ITER",
    "NARROW_CAP",
    "Ipopt",
    "Work",
    "ipopt_options",
]


CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
"""IPOPT's return statuses of a converged solve."""


EPS = (5e-3, 1e-4)
"""Kink smoothing of the NLP, as a fraction of the elastic distortion: the wide band the
solve starts on, and the narrow one it finishes on."""


NARROW_ITER = 60
"""Iteration cap of a sequence's narrow stage.  A sequence's later deceleration meets the
seat after the rebound and free flight, whose re-contact moves across the mesh with the
design: where it moved far from its knot, the narrow band cost IPOPT its 600 iterations
(measured on the three-axis seat), and where it did not, 10-30.  A sequence's narrow stage
runs only for a round that the wide band fails to verify (its error in the rebound reaches
~1 mm)."""


NARROW_CAP = 50
"""Iteration cap of a single window's narrow stage: it converges in a few dozen iterations
on the shipped problems, and one that needs more has failed (the wide answer is kept)."""


WARM_ITER = 200
"""Iteration limit of a warm-started solve: from a settled start the warm solves of the
shipped problems take at most 120 iterations."""


_WARM = {
    "ipopt.mu_strategy": "monotone",
    "ipopt.mu_init": 1e-4,
    "ipopt.warm_start_init_point": "yes",
    "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_mult_bound_push": 1e-6,
}


PATHOLOGICAL_RATE = 3e-5
"""IPOPT's CPU seconds per variable-iteration of a budget past which its solves have run
away: over the randomized suite on this 2-core machine, converged IPOPT solves cost 14 µs
per variable-iteration at the median and 32 µs at the most, solves lost in a long
restoration phase up to 150 µs."""


SLOW_ITERATION = 3e-4
"""IPOPT's CPU seconds per variable in one iteration past which a solve has run away and is
stopped: ten times the most per variable-iteration any converged solve of the randomized
suite took on average (:data:`PATHOLOGICAL_RATE`).  Solves lost in a restoration phase
where MUMPS reallocates for a KKT matrix regularised by 1e8 and more take seconds in one
iteration."""


class Work:
    """The IPOPT work a solve may spend, in variable-iterations: each iteration of an NLP
    with n variables costs n.

    An iteration's cost grows with the NLP's size (its function evaluations and the
    factorisation of its sparse KKT matrix), so this is a measure of the work done that
    does not depend on the machine or its load: the same problem gets the same answer
    on any machine, at any load, only sooner or later.  IPOPT is stopped (by the
    iteration cap, in whole :attr:`_IterationCap.STEP` iterations) where the next
    step would overdraw it.

    Parameters
    ----------
    limit : float
        The variable-iterations allowed; ``math.inf`` for no limit.
    """

    def __init__(self, limit: float = math.inf):
        self.limit, self.used, self.cpu = float(limit), 0.0, 0.0
        self.nx = 0  # the size of the NLP last charged

    def spent(self) -> bool:
        """Whether the budget is used up: what is left would not pay for one check's
        worth of iterations (``_IterationCap.STEP``) of the NLP last solved.  A solve
        started then would run no iteration, and still cost its set-up (IPOPT's start,
        the NLP's build, the exact check of its unchanged start) for nothing.

        Returns
        -------
        bool
            True once the iterations charged reach the limit, or so near it that the
            last NLP could not run one check's worth.
        """
        left = self.limit - self.used
        return left <= 0.0 or left < _IterationCap.STEP * self.nx

    def iterations(self, nx: int) -> int | None:
        """The iterations left for an NLP of ``nx`` variables, a multiple of the iteration
        cap's step (None: no limit).

        Parameters
        ----------
        nx : int
            The NLP's number of variables.

        Returns
        -------
        int or None
            The iterations that fit in what is left.
        """
        if math.isinf(self.limit):
            return None
        whole = int(max(self.limit - self.used, 0.0) // (nx * _IterationCap.STEP))
        return whole * _IterationCap.STEP

    def seconds(self) -> float:
        """IPOPT's CPU time left before it is stopped regardless (inf: no limit): the
        whole budget at :data:`PATHOLOGICAL_RATE`, less the CPU time its solves have
        taken.  Only solves whose linear algebra runs away (MUMPS reallocating for a KKT
        matrix regularised by 1e16 in a long restoration phase) reach it, so that the
        answer of a healthy solve does not depend on the machine's speed or load.

        Returns
        -------
        float
            Seconds of CPU time, at least 0.05.
        """
        return max(self.limit * PATHOLOGICAL_RATE - self.cpu, 0.05)

    def charge(self, iterations: int, nx: int, cpu: float = 0.0) -> None:
        """Charge a solve's iterations of an NLP of ``nx`` variables and its CPU time.

        Parameters
        ----------
        iterations : int
            The iterations IPOPT took.
        nx : int
            The NLP's number of variables.
        cpu : float
            The CPU time (s) the solve took.
        """
        self.used += float(iterations) * nx
        self.cpu += cpu
        self.nx = nx


LEFT = (1e-8, 1e-3)
"""A solve whose iterate met every constraint to the first (scaled) and then exceeds one by
more than the second at two checks in a row (ten iterations apart) has left the optimum it
was converging to: IPOPT's restoration phase after a step at a tiny barrier parameter,
where MUMPS then meets a KKT matrix regularised by 1e16 and an iteration costs hundreds of
milliseconds.  It is stopped; not converged, its answer is not used."""


class _IterationCap(ca.Callback):
    """IPOPT's iteration callback, stopping a solve after the iterations it is armed with
    (:meth:`arm`): one solver then serves solves of different caps (the wide stage, and
    the narrow stage at :data:`NARROW_CAP` or :data:`NARROW_ITER`), where a solver per
    cap costs another IPOPT build (15-30 ms) for every NLP.  IPOPT then reports
    ``User_Requested_Stop``, which the driver treats as not converged.  It also stops a
    solve that has run away (:meth:`Work.seconds`, :data:`SLOW_ITERATION`), and one that
    has left the feasible set it had reached (:data:`LEFT`, checked every :attr:`STEP`
    iterations).  Called every iteration, so that a run-away solve is stopped after its
    first slow iteration, not after ten of them (each can take seconds); a call costs
    about 30 µs, under 1 % of an iteration of the sizing NLPs."""

    STEP = 10
    EVERY = 1  # IPOPT calls it every EVERY iterations

    def __init__(self, nx: int, ng: int, n_p: int):
        ca.Callback.__init__(self)
        self._sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "f": 1, "lam_p": n_p}
        self.limit: int | None = None
        self.count = 0
        self.guard = math.inf
        self.clock = 0.0  # the CPU clock at the last call (or the arming)
        self.bounds: tuple[np.ndarray, np.ndarray] | None = None
        self.feasible = False  # an iterate seen so far met every constraint
        self.outside = 0  # checks in a row since, far outside the constraints
        self.construct("iteration_cap", {})

    def arm(self, limit: int | None, guard: float = math.inf, bounds=None) -> None:
        if limit is not None and limit % self.STEP:
            raise ValueError(f"iteration cap {limit} is not a multiple of {self.STEP}")
        # IPOPT calls back at iterations 0, EVERY, 2 EVERY, ...: count is the iteration.
        self.limit, self.count, self.guard = limit, -self.EVERY, guard
        self.clock = time.process_time()
        self.bounds, self.feasible, self.outside = bounds, False, 0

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
        self.count += self.EVERY
        now, before = time.process_time(), self.clock
        self.clock = now
        slow = self.count > 0 and now - before > SLOW_ITERATION * self.EVERY * self._sizes["x"]
        ran_away = now > self.guard or slow  # see Work.seconds
        left = self.count % self.STEP == 0 and self._left(arg[2])
        return [float(ran_away or left or self._capped())]

    def _capped(self) -> bool:
        return self.limit is not None and self.count >= self.limit

    def _left(self, g) -> bool:
        """Whether the iterate has stayed far outside the constraints (:data:`LEFT`) for
        two checks in a row after an iterate that met them all."""
        if self.bounds is None:
            return False
        g = np.asarray(g).ravel()
        lo, hi = self.bounds
        excess = float(np.max(np.maximum(g - hi, lo - g), initial=0.0))
        if excess <= LEFT[0]:
            self.feasible, self.outside = True, 0
        elif self.feasible and excess > LEFT[1]:
            self.outside += 1
        else:
            self.outside = 0
        return self.outside >= 2


def ipopt_options(options: dict[str, Any], cap: _IterationCap) -> dict[str, Any]:
    """The options of the sizing NLP's IPOPT solver.

    It starts with a small barrier parameter at the given point (the start is an exact
    trajectory of a good design, settled onto the NLP's model: a large barrier would first
    push it far into the interior and cost hundreds of iterations), and gives up after
    :data:`WARM_ITER` iterations.  Shorter caps (the narrow stage's, the work budget's)
    come from the iteration callback ``cap``.

    Parameters
    ----------
    options : dict
        Extra CasADi/IPOPT options, overriding these.
    cap : _IterationCap
        The iteration callback, called every ``_IterationCap.EVERY`` iterations.

    Returns
    -------
    dict
        Options for :func:`casadi.nlpsol` with the ``"ipopt"`` plugin.
    """
    opts: dict[str, Any] = {
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",  # no banner
        "print_time": 0,
        "ipopt.tol": 1e-8,
        # MUMPS's own automatic scaling of the KKT matrix can send a crushable seat's
        # sequence NLP into delayed pivots that exhaust its workspace: IPOPT then
        # refactorises with ever more memory, minutes inside one iteration where no
        # budget is checked.  IPOPT's gradient scaling of the NLP is enough (the random
        # suite solves to the same optima without MUMPS's).
        "ipopt.mumps_scaling": 0,
        "ipopt.max_iter": WARM_ITER,
        **_WARM,
        **options,
        "iteration_callback": cap,
        "iteration_callback_step": _IterationCap.EVERY,
    }
    return opts


class Ipopt:
    """IPOPT on one NLP: its solver, built on first use and kept, with one iteration cap
    (:class:`_IterationCap`), so that a solve of any cap or smoothing costs no rebuild.

    Parameters
    ----------
    nlp : dict
        The CasADi NLP: ``x`` (variables), ``f`` (objective), ``g`` (constraints) and
        ``p`` (the smoothing ε).
    ng : int
        The number of constraints.
    options : dict
        Extra CasADi/IPOPT options (:func:`ipopt_options`).
    """

    def __init__(self, nlp: dict[str, ca.MX], ng: int, options: dict[str, Any]):
        self._nlp, self._options = nlp, options
        self._solver: ca.Function | None = None
        self._nx, self._ng = nlp["x"].numel(), ng
        self._cap = _IterationCap(self._nx, ng, 1)

    def run(
        self, cap: int | None, work: Work, **args: Any
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """One solve within the work left, stopped on Ctrl-C
        (:func:`seatopt.interrupt.watching`).

        Parameters
        ----------
        cap : int or None
            The most iterations, a multiple of ``_IterationCap.STEP``; None for the
            solver's own limit.
        work : Work
            The budget the solve draws on: it stops where the budget would run out,
            and its iterations are charged to it.
        **args
            The solver's inputs: ``x0``, ``lbx``, ``ubx``, ``lbg``, ``ubg``, ``p``.

        Returns
        -------
        sol : dict
            The solver's outputs (``x``, ``f``, ``lam_g``, ``lam_x``, ...).
        stats : dict
            IPOPT's statistics (``return_status``, ``iter_count``, ...).
        """
        if self._solver is None:
            opts = ipopt_options(self._options, self._cap)
            if math.isfinite(work.seconds()):  # the run-away guard, within an iteration
                opts["ipopt.max_cpu_time"] = work.seconds()
            self._solver = ca.nlpsol("sizing", "ipopt", self._nlp, opts)
        solver = self._solver
        allowed = work.iterations(self._nx)
        if allowed is not None:
            cap = allowed if cap is None else min(cap, allowed)
        t0 = time.process_time()
        self._cap.arm(cap, t0 + work.seconds(), self._bounds(args))
        with interrupt.watching():  # IPOPT stopped on Ctrl-C is not a failed solve
            sol = solver(**args)
        stats = dict(solver.stats())
        work.charge(stats["iter_count"], self._nx, time.process_time() - t0)
        return sol, stats

    def _bounds(self, args: dict[str, Any]) -> tuple[np.ndarray, np.ndarray] | None:
        """The constraints' bounds of a solve, one value per constraint (None if not given)."""
        if "lbg" not in args or "ubg" not in args:
            return None
        lo, hi = (np.asarray(args[k], float).ravel() for k in ("lbg", "ubg"))
        return np.broadcast_to(lo, (self._ng,)), np.broadcast_to(hi, (self._ng,))
