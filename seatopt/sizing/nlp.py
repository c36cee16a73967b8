"""The sizing NLP: its graph (:mod:`seatopt.sizing.assemble`) of the scenarios
(:mod:`seatopt.sizing.scenario`), each transcribed by :mod:`seatopt.sizing.transcribe`,
solved by IPOPT (:mod:`seatopt.sizing.ipopt`) with a wide then a narrow smoothing band,
from a start settled onto the NLP's own model; and the NLP's own figures at a solution.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from .assemble import assemble
from .ipopt import CONVERGED, EPS, NARROW_CAP, NARROW_ITER, Ipopt, Work
from .model import Free, Sizing
from .scenario import Scen, cuts_differ, relative_size, scenarios
from .start import largest_defect, start_point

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
# The scenarios (Scen, scenarios, cuts_differ, relative_size) and IPOPT's statuses and
# bands (CONVERGED, EPS, NARROW_ITER) are re-exported: they go with the NLP.


class NLP:
    """The sizing NLP of a problem over a set of scenarios, and its IPOPT solves.

    The graph is :func:`seatopt.sizing.assemble.assemble`'s: each scenario's trajectory a
    mapped SX interval function, joined with the design-only terms in one MX graph that
    IPOPT solves without expanding it.  The solvers are built on first use and kept:
    :meth:`set_backoff` only moves bounds.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of the scaled design s.
    scens : list of Scen
        The scenarios to transcribe (:func:`seatopt.sizing.scenario.scenarios`).
    backoff : dict
        How far each limit is tightened, keyed (kind, axis name), as a fraction of it
        (:func:`seatopt.sizing.assemble.assemble`).
    options : dict or None
        Extra CasADi/IPOPT options (:func:`seatopt.sizing.ipopt.ipopt_options`).
    box : (ndarray, ndarray) or None
        Bounds on s within [0, 1] (the round's trust region), or None.
    probe : bool
        Whether the NLP only tells a start's basin: its solves skip the narrow stage.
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
        self.probe = probe
        self.args = (backoff, options, box)  # to rebuild it on another mesh (polish)
        a = assemble(problem, free, scens, backoff, box)
        self.groups, self.trajs, self._assembly = a.groups, a.trajs, a
        self.n_cuts, self.n_free, self.peak_scale = a.n_cuts, a.n_free, a.peak_scale
        self.w, self.lbw, self.ubw, self.lbg, self.ubg = a.w, a.lbw, a.ubw, a.lbg, a.ubg
        nlp = {"x": self.w, "f": a.f, "g": a.g, "p": a.eps}
        self._ipopt = Ipopt(nlp, self.lbg.size, options or {})
        self.eps_final = EPS[0]  # the band of the last converged stage
        self.work = Work()  # the budget IPOPT draws on (the local solves' share)

    def set_backoff(self, backoff: dict) -> None:
        """Tighten the limits in place; the NLP's structure, and so its solvers, stay.

        Parameters
        ----------
        backoff : dict
            How far each limit is tightened, keyed (kind, axis name), as a fraction of it:
            the constraint groups' upper bounds become 1 − backoff (stroke, peak limit,
            DRI) or −backoff (the no-break and no-bottoming gaps).
        """
        for (kind, axis), lo, hi in self.groups:
            cut = backoff.get((kind, axis), 0.0)
            if kind in ("stroke", "peak limit", "DRI"):
                self.ubg[lo:hi] = 1.0 - cut
            elif kind in ("no bottoming", "no break"):
                self.ubg[lo:hi] = -cut

    def guess(self, s0: np.ndarray) -> np.ndarray:
        """The start of a solve from a design (:func:`seatopt.sizing.start.start_point`).

        Parameters
        ----------
        s0 : ndarray
            The scaled design, in [0, 1] for each free parameter.

        Returns
        -------
        ndarray
            The NLP's variables w, settled onto its own model.
        """
        return start_point(self.problem, self.free, self._assembly, s0)

    def _defect(self, w: np.ndarray, eps: float, k: int) -> float:
        """The largest scaled defect of trajectory k at w."""
        return largest_defect(self._assembly, w, eps, k)

    def solve(self, w0: np.ndarray) -> tuple[np.ndarray, dict]:
        """Solve from a start: the wide band, then the narrow one.

        The wide band (ε = 5e-3) is solved from the start with a small barrier parameter
        (:func:`seatopt.sizing.ipopt.ipopt_options`).  A solve that does not converge is
        not retried from a cold start with IPOPT's adaptive barrier and a continuation in
        ε: over the randomized suite 4 of the 19 such retries that ran converged, none
        changed the answer of a problem with a feasible seat, and they took a quarter of
        IPOPT's time.  A converged solve then takes the narrow stage (:meth:`narrow`,
        ε = 1e-4), except for a probe, a sequence's windows (deferred, see
        :attr:`defers_narrow`) and windows cut at an unloading.

        Parameters
        ----------
        w0 : ndarray
            The start (:meth:`guess`, or a previous solution of this NLP).

        Returns
        -------
        w : ndarray
            The last stage's solution.
        stats : dict
            IPOPT's statistics (``return_status``, ``iter_count``, ...), with the
            objective ``f`` and the multipliers ``lam_g`` of the constraints and
            ``lam_x`` of the design's bounds.
        """
        w, stats = self._run(w0, EPS[0])
        # Windows cut at unloadings (see run_windows) start on a kink of the memory law,
        # where the narrow band costs IPOPT 50-90 iterations instead of 10-20.  Measured on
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
        """The narrow stage, ε = 1e-4, from a wide solution.

        Parameters
        ----------
        w : ndarray
            A converged solution of the wide band.
        cap : int or None
            The most iterations, a multiple of ``_IterationCap.STEP``; None for
            :data:`seatopt.sizing.ipopt.NARROW_CAP`.

        Returns
        -------
        (ndarray, dict) or None
            The narrow solution and IPOPT's statistics (as :meth:`solve`'s), or None if
            IPOPT does not converge within ``cap`` (or the work budget is spent).
        """
        cap = NARROW_CAP if cap is None else cap
        if self.work.spent():
            return None
        w_fine, fine = self._run(w, EPS[1], cap)
        if fine["return_status"] not in CONVERGED:
            return None
        self.eps_final = EPS[1]
        return w_fine, fine

    @property
    def defers_narrow(self) -> bool:
        """Whether a round should try :meth:`narrow` when it fails to verify."""
        sequence = any(sc.sequence for sc in self.scens)
        return sequence and not self.probe and self.eps_final == EPS[0]

    def _run(self, w0: np.ndarray, eps: float, cap: int | None = None) -> tuple[np.ndarray, dict]:
        """One IPOPT solve from w0 at smoothing eps, stopped after ``cap`` iterations if
        given (else at the solver's own limit): (w, stats)."""
        bounds = dict(lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg)
        sol, stats = self._ipopt.run(cap, self.work, x0=w0, p=eps, **bounds)
        stats["lam_g"] = np.array(sol["lam_g"]).ravel()
        stats["lam_x"] = np.array(sol["lam_x"]).ravel()[: self.n_free]
        stats["f"] = float(sol["f"])
        return np.array(sol["x"]).ravel(), stats

    def starts(self, w: np.ndarray) -> list[float]:
        """Where a solution's windows start: the moving cuts where it put them.

        Parameters
        ----------
        w : ndarray
            A point of the NLP (a solution).

        Returns
        -------
        list of float
            Each scenario's window start (s).
        """
        return [float(t) for t in np.array(self._assembly.window_starts(w)).ravel()]

    def figures(self, w: np.ndarray) -> dict[int, tuple[float, float, float]]:
        """The NLP's own figures of each load case at a solution, over its scenarios.

        Parameters
        ----------
        w : ndarray
            A point of the NLP (a solution), read at the band of its last stage.

        Returns
        -------
        dict of int to (float, float, float)
            By load case index: the largest stroke (m), the peak occupant deceleration
            (m/s²) and the DRI (0 where not modelled).
        """
        out: dict[int, tuple[float, float, float]] = {}
        values = self._assembly.outputs(w, self.eps_final)
        for k, sc in enumerate(self.scens):
            new = [float(ca.mmax(values[3 * k + j])) for j in range(3)]
            old = out.get(sc.case, (-math.inf,) * 3)
            out[sc.case] = (max(old[0], new[0]), max(old[1], new[1]), max(old[2], new[2]))
        return out
