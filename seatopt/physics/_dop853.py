"""The numerical propagator of the exact simulator: DOP853 with solve_ivp's event rules.

:func:`_dop853` steps :class:`scipy.integrate.DOP853` directly, locating events as
:func:`scipy.integrate.solve_ivp` does; :class:`_Solution` is the run record it returns,
which the closed-form propagator (:mod:`seatopt.physics._closed`) returns too, so that the
simulator reads either alike.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import DOP853, DenseOutput, OdeSolution
from scipy.optimize import brentq

# A run's dense output: the state (x, ẋ, W, D_v) at a time t (s), or at each of an array of
# times as the columns of a (4, len(t)) array.
_Dense = Callable[[Any], np.ndarray]


@dataclass
class _Solution:
    """What :func:`scipy.integrate.solve_ivp` returns, as far as the simulator uses it."""

    t: np.ndarray
    y: np.ndarray
    t_events: list
    y_events: list
    status: int
    sol: _Dense | None
    message: str = ""


def _dop853(fun, t0, t1, y0, rtol, atol, max_step, events, dense) -> _Solution:
    """solve_ivp's DOP853 with events, stepped here directly.

    The same integrator, the same event semantics (a sign change at a step's end in the
    event's direction, located by Brent's method on that step's dense output, the first
    terminal one ending the run), without solve_ivp's per-call overhead, which dominates
    the simulator's many short mode integrations.
    """
    solver = DOP853(fun, t0, y0, t1, rtol=rtol, atol=atol, max_step=max_step)
    ts, ys = [t0], [np.array(y0, dtype=float)]
    interps: list[DenseOutput] = []
    t_ev: list[list] = [[] for _ in events]
    y_ev: list[list] = [[] for _ in events]
    g_old = [ev(t0, y0) for ev in events]
    status = 0
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            return _Solution(
                np.array(ts),
                np.array(ys).T,
                [np.array(e) for e in t_ev],
                [np.array(e) for e in y_ev],
                -1,
                None,
                str(message),
            )
        t_new, y_new = solver.t, solver.y
        step_sol = solver.dense_output() if dense else None
        g_new = [ev(t_new, y_new) for ev in events]
        hit = _step_events(events, g_old, g_new, solver, step_sol, ts[-1], t_new, t_ev, y_ev)
        if hit is not None:
            t_new, y_new = hit
            status = 1
        ts.append(t_new)
        ys.append(np.array(y_new, dtype=float))
        if step_sol is not None:  # dense
            interps.append(step_sol)
        if status == 1:
            break
        g_old = g_new
    sol = OdeSolution(np.array(ts), interps) if dense and interps else None
    return _Solution(
        np.array(ts),
        np.array(ys).T,
        [np.array(e) for e in t_ev],
        [np.array(e) for e in y_ev],
        status,
        sol,
    )


def _step_events(events, g_old, g_new, solver, step_sol, t_old, t_new, t_ev, y_ev):
    """Roots of the events that changed sign in the last step; the first terminal stops."""
    active = []
    for i, ev in enumerate(events):
        lo, hi = g_old[i], g_new[i]
        d = ev.direction
        if (lo <= 0.0 <= hi and d >= 0) or (lo >= 0.0 >= hi and d <= 0):
            active.append(i)
    if not active:
        return None
    if step_sol is None:
        step_sol = solver.dense_output()
    roots = []
    for i in active:
        ev = events[i]
        t_r = brentq(
            lambda t, ev=ev: ev(t, step_sol(t)),
            t_old,
            t_new,
            xtol=4 * np.finfo(float).eps,
            rtol=4 * np.finfo(float).eps,
        )
        roots.append((t_r, i))
    roots.sort()
    for t_r, i in roots:
        y_r = step_sol(t_r)
        t_ev[i].append(t_r)
        y_ev[i].append(y_r)
        if events[i].terminal:
            return t_r, y_r
    return None
