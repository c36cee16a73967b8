"""Seats and pulses as the flat arrays the compiled kernel reads.

A seat is its backbone terms (:meth:`seatopt.seats.ForceLaw.terms`) and a header; a pulse
is a list of *pieces*, each a(t) = c0 + c1·t + A·sin(Ω·t + φ) on [t0, t1], taken from the
pulse's own :meth:`~seatopt.pulses.Pulse.closed_form` between its corners, so the batch
simulator reads the very definition the reference simulator integrates.  Pieces are grouped
by *component* (a leaf pulse: half-sine, trapezoid, triangle or record), sorted and
disjoint within one; every distinct frequency Ω gets a slot in the kernel's state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import pulses as _pulses
from ..backend import is_symbolic
from ..seats import ForceLaw
from . import _format as F

__all__ = ["encode_seat", "encode_pulse", "Encoded"]

_KINDS = {"linear": F.LINEAR, "ramp": F.RAMP, "step": F.STEP}


def encode_seat(seat: ForceLaw) -> np.ndarray:
    """The kernel's seat vector: header (terms, hysteretic, k, slack, ζ, x_d, x_b, x_bottom)
    and (kind, coefficient, offset) per backbone term."""
    if not isinstance(seat, ForceLaw):
        raise TypeError(f"batch: a seat must be a seatopt.seats force law, got {seat!r}")
    terms = seat.terms()
    values = [seat.stiffness, seat.slack, seat.damping_ratio, seat.elastic_limit]
    values += [seat.break_stroke, seat.bottoming_stroke]
    values += [v for _, coef, off, _ in terms for v in (coef, off)]
    if any(is_symbolic(v) for v in values):
        raise TypeError("batch: the seat has symbolic (CasADi) parameters; give numbers")
    out = np.zeros(F.S_TERMS + 3 * len(terms))
    out[F.S_NTERMS] = len(terms)
    out[F.S_HYST] = 1.0 if seat.hysteretic else 0.0
    out[F.S_K] = float(seat.stiffness)
    out[F.S_SLACK] = float(seat.slack)
    out[F.S_ZETA] = float(seat.damping_ratio)
    out[F.S_XD] = float(seat.elastic_limit)
    out[F.S_XB] = float(seat.break_stroke)
    out[F.S_XBOT] = float(seat.bottoming_stroke)
    for i, (kind, coef, off, _) in enumerate(terms):
        out[F.S_TERMS + 3 * i : F.S_TERMS + 3 * i + 3] = (_KINDS[kind], float(coef), float(off))
    return out


@dataclass(frozen=True, eq=False)
class Encoded:
    """A pulse as pieces (P, 9), component bounds (C + 1,), frequencies (F,), the run's
    start time, ΔV, and the piece of each secondary half-sine of a composite (in order)."""

    pieces: np.ndarray
    comp: np.ndarray
    freqs: np.ndarray
    t_init: float
    delta_v: float
    secondaries: tuple[int, ...]


def _leaves(pulse: _pulses.Pulse, out: list, secondaries: list) -> None:
    if isinstance(pulse, _pulses.Composite):
        _leaves(pulse.base, out, [])
        for s in pulse.secondaries:
            secondaries.append(len(out))
            out.append(s)
    elif isinstance(pulse, _pulses.Sequence):
        for p in pulse.pulses:
            _leaves(p, out, [])
    elif isinstance(pulse, _pulses.HalfSine | _pulses.Trapezoid | _pulses.Triangle):
        out.append(pulse)
    elif isinstance(pulse, _pulses.Record):
        out.append(pulse)
    else:
        raise TypeError(f"batch: no closed form for a pulse of type {type(pulse).__name__}")


def _record_rows(rec: _pulses.Record) -> np.ndarray:
    """A record's sample intervals, the linear interpolant on each (Record.closed_form)."""
    tt = rec.time + rec.start
    slope = np.diff(rec.values) / np.diff(tt)
    rows = np.zeros((tt.size - 1, F.P_COLS))
    rows[:, F.P_T0], rows[:, F.P_T1] = tt[:-1], tt[1:]
    rows[:, F.P_C0] = rec.values[:-1] - slope * tt[:-1]
    rows[:, F.P_C1] = slope
    return rows


def _shape_rows(leaf: _pulses.Pulse, comp: int, slots: dict[float, int]) -> list[tuple]:
    """A shaped pulse between its corners, from its closed form (at most one sine each),
    as rows; a new frequency takes the next slot of ``slots``."""
    corners = sorted(set(leaf.corners()))
    rows = []
    for a, b in zip(corners[:-1], corners[1:], strict=True):
        if b <= a:
            continue
        form = leaf.closed_form(a, b)
        if form is None or len(form[2]) > 1:
            raise TypeError(f"batch: {type(leaf).__name__} has no closed form on [{a}, {b}]")
        c0, c1, sines = form
        amp, omega, phase = sines[0] if sines else (0.0, 0.0, 0.0)
        if omega < 0.0:  # A·sin(−Ωt + φ) = −A·sin(Ωt − φ): one slot per |Ω|
            amp, omega, phase = -amp, -omega, -phase
        slot = slots.setdefault(omega, len(slots)) if amp != 0.0 else 0
        rows.append((a, b, c0, c1, amp, omega, phase, slot, comp))
    return rows


def encode_pulse(pulse: _pulses.Pulse) -> Encoded:
    """The kernel's arrays for ``pulse`` (see the module docstring)."""
    leaves: list = []
    secondary_leaves: list = []
    _leaves(pulse, leaves, secondary_leaves)
    blocks, bounds, first_piece = [], [0], []
    slots: dict[float, int] = {}
    for c, leaf in enumerate(leaves):
        if isinstance(leaf, _pulses.Record):
            rows = _record_rows(leaf)
            rows[:, F.P_COMP] = c
        else:
            rows = np.array(_shape_rows(leaf, c, slots), dtype=float).reshape(-1, F.P_COLS)
        first_piece.append(bounds[-1])
        blocks.append(rows)
        bounds.append(bounds[-1] + len(rows))
    pieces = np.concatenate(blocks) if blocks else np.zeros((0, F.P_COLS))
    start = float(pulse.start)
    return Encoded(
        pieces=np.ascontiguousarray(pieces),
        comp=np.array(bounds, dtype=np.int64),
        freqs=np.array(sorted(slots, key=slots.__getitem__), dtype=float),
        t_init=min(0.0, start) if math.isfinite(start) else 0.0,
        delta_v=float(pulse.delta_v),
        secondaries=tuple(first_piece[i] for i in secondary_leaves),
    )
