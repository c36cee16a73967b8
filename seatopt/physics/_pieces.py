"""The pieces of an exact simulation and their assembly into a :class:`Trajectory`.

A run is a sequence of pieces, one per mode (:class:`_Piece`): the propagator's points, its
dense output, and the extra points of non-terminal events (force maxima, turning points).
:func:`_assemble` samples them (their own points, or a uniform grid) and evaluates the
force and the energies from each piece's affine rows and the seat law's closed forms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._dop853 import _Dense
from ._modes import _Affine, _Mode, _Model
from .trajectory import Event, Trajectory


@dataclass
class _Piece:
    """The run in one mode: times t (s) and states y = (x, ẋ, W, D_v) (4, len(t)), the mode
    and its affine rows, the propagator's dense output (or None), and the points of the
    non-terminal events met (force maxima, turning points)."""

    t: np.ndarray
    y: np.ndarray
    mode: _Mode
    aff: _Affine
    dense: _Dense | None
    extra_t: list = field(default_factory=list)
    extra_y: list = field(default_factory=list)


def _samples(pieces: list[_Piece], dt: float | None):
    """Times and states of the output, and the piece each sample belongs to."""
    if dt is None:  # the pieces' own points and their extra points, piece by piece
        parts_t = [p.t for p in pieces] + [np.asarray(p.extra_t, float) for p in pieces]
        parts_y = [p.y for p in pieces]
        parts_y += [np.asarray(p.extra_y, float).reshape(-1, 4).T for p in pieces]
    else:
        parts_t, parts_y = [], []
        for p in pieces:
            tt, yy = _dense_samples(p, dt)
            parts_t.append(tt)
            parts_y.append(yy)
    sizes = [len(t) for t in parts_t]
    owner = np.repeat(np.arange(len(sizes)) % len(pieces), sizes)
    t, y = np.concatenate(parts_t), np.concatenate(parts_y, axis=1)
    order = np.lexsort((t, owner))
    return t[order], y[:, order], owner[order]


def _dense_samples(p: _Piece, dt: float):
    """A piece on the uniform grid of spacing ``dt`` plus its own and extra points."""
    t0, t1 = p.t[0], p.t[-1]
    grid = np.arange(math.ceil(t0 / dt) * dt, t1, dt) if t1 > t0 else np.empty(0)
    tt = np.unique(np.concatenate([grid, p.t, np.asarray(p.extra_t)]))
    if grid.size and p.dense is not None:
        yy = p.dense(tt)
        if p.extra_t:  # events are exact roots: keep their states
            idx = np.searchsorted(tt, p.extra_t)
            yy[:, idx] = np.asarray(p.extra_y).T
        return tt, yy
    tt = np.concatenate([p.t, np.asarray(p.extra_t, dtype=float)])
    yy = np.column_stack([p.y] + [np.asarray(y)[:, None] for y in p.extra_y])
    order = np.argsort(tt, kind="stable")
    return tt[order], yy[:, order]


def _assemble(
    pieces: list[_Piece],
    model: _Model,
    events: list[Event],
    broke: bool,
    initial_stored: float,
    g: float,
    dt_out: float | None,
) -> Trajectory:
    """The run's :class:`Trajectory` from its pieces, the events met, whether the seat
    broke and the elastic energy U₀ stored at the start (J); ``g`` (m/s²) and ``dt_out``
    (s, or None) as in :func:`seatopt.physics.simulate.simulate`."""
    seat = model.seat
    t, (x, v, w, d), owner = _samples(pieces, dt_out)
    force = np.array([p.aff.force for p in pieces])[owner]
    spring = np.array([p.aff.spring for p in pieces])[owner]
    f = force[:, 0] * x + force[:, 1] * v + force[:, 2]
    e = spring[:, 0] * x + spring[:, 1] * v + spring[:, 2]
    u = x - seat.slack
    loading = np.array([p.mode.loading or not seat.hysteretic for p in pieces])[owner]
    memory = np.array([(p.mode.u_m, p.mode.f_m) for p in pieces])[owner]
    u_m = np.where(loading, np.maximum(u, 0.0), memory[:, 0])
    # The backbone force at u_m on this piece's own branch: at a force jump (a plateau
    # below the strength) the left and right limits differ.  In the slack, u_m = 0
    # where F = 0.
    f_m = np.where(loading, np.maximum(e, 0.0), memory[:, 1])
    x_max = np.maximum.accumulate(u_m) + seat.slack
    if seat.hysteretic:
        stored = np.maximum(e, 0.0) ** 2 / (2.0 * model.k)
        plastic = np.asarray(seat.work(u_m), dtype=float) - f_m**2 / (2.0 * model.k)
    else:
        stored = np.asarray(seat.work(u), dtype=float)
        plastic = np.zeros_like(t)
    occupant = f / model.m
    i_pk = int(np.argmax(occupant))
    u_top = float(x_max[-1]) - seat.slack
    return Trajectory(
        t=t,
        floor=np.asarray(model.pulse(t), dtype=float),
        occupant=occupant,
        x=x,
        v=v,
        force=f,
        work=w,
        kinetic=0.5 * model.m * v**2,
        stored=stored,
        plastic=plastic,
        viscous=d,
        x_max=x_max,
        events=events,
        peak=float(occupant[i_pk]),
        peak_time=float(t[i_pk]),
        max_stroke=float(np.max(x)),
        broke=broke,
        bottomed=u_top > seat.bottoming_stroke,
        post_elastic_energy=float(seat.post_elastic_energy(u_top)),
        initial_stored=initial_stored,
        mass=model.m,
        g=g,
        seat=seat,
        pulse=model.pulse,
    )
