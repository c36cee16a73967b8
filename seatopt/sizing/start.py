"""The sizing NLP's start point: a design's exact runs, sampled onto the NLP's variables
and settled onto its own model.

Started from an exact run's samples alone, IPOPT begins off its own model wherever the
smooth force law departs from the exact one, and its small warm-start barrier then pays
for it in iterations; settled (:func:`seatopt.sizing.transcribe._settler`), the start
satisfies the defects and only the limits can be off.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..physics.dri import spine_response
from ..physics.simulate import simulate
from .assemble import Assembly
from .exact import scenario_pulse
from .ipopt import EPS
from .model import Free, Sizing, design_values

__all__ = ["start_point", "largest_defect"]


def start_point(problem: Sizing, free: list[Free], a: Assembly, s0: np.ndarray) -> np.ndarray:
    """The NLP's variables at a design, from its exact simulation.

    Each scenario's trajectory is sampled from the design's exact run (with the spine
    model's response where the NLP has one), then settled onto the NLP's own model; the
    peak variable is the model's peak there and the moving cuts lie where the design's
    own run has them.

    Parameters
    ----------
    problem : Sizing
        The sizing problem.
    free : list of Free
        The free design parameters, in the order of s.
    a : Assembly
        The NLP (:func:`seatopt.sizing.assemble.assemble`).
    s0 : ndarray
        The scaled design, in [0, 1] for each free parameter.

    Returns
    -------
    ndarray
        The NLP's variables w.
    """
    values = design_values(problem, free, s0)
    parts = [np.asarray(s0, dtype=float)]
    peak = 0.0
    trajs = []
    for sc in a.scens:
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
        parts.append(np.array([peak / a.peak_scale]))
    parts.append(np.zeros(a.n_cuts))  # the cuts where the start design has them
    for tr, t in zip(trajs, a.trajs, strict=True):
        spine = spine_response(tr.t, tr.occupant) if t.dri is not None else None
        parts.append(t.guess(tr.t, tr.x, tr.v, spine))
    return _settled(problem, a, np.concatenate(parts))


def _settled(problem: Sizing, a: Assembly, w: np.ndarray) -> np.ndarray:
    """The guess w with its trajectories settled onto the NLP's own model, window after
    window, and the peak variable lifted to the model's peak there.  A window whose
    settling leaves larger defects than its samples (Newton failed) keeps them, and so do
    the windows chained to it."""
    eps = EPS[0]
    out = w.copy()
    for k, (t, at) in enumerate(zip(a.trajs, a.slices, strict=True)):
        z0, hs, acc, theta = a.inputs(out, eps)[4 * k : 4 * k + 4]
        trial = out.copy()
        trial[at] = t.settle(z0, hs, acc, theta, out[at])
        if not largest_defect(a, trial, eps, k) <= largest_defect(a, out, eps, k):
            break
        out = trial
    if problem.objective == "peak_g":
        values = a.outputs(out, eps)
        peak = max(float(ca.mmax(values[3 * k + 1])) for k in range(len(a.trajs)))
        out[a.n_free] = peak / a.peak_scale
    return out


def largest_defect(a: Assembly, w: np.ndarray, eps: float, k: int) -> float:
    """The largest scaled defect of one trajectory.

    Parameters
    ----------
    a : Assembly
        The NLP.
    w : ndarray
        A point of the NLP.
    eps : float
        The smoothing ε (a fraction of the elastic distortion).
    k : int
        The trajectory's index (its scenario's).

    Returns
    -------
    float
        max |defect| of trajectory k at w (0 for a trajectory without defects).
    """
    return float(np.max(np.abs(np.array(a.defects(w, eps)[k])), initial=0.0))
