"""The pulse in the kernel: its pieces a(t) = c0 + c1·t + A·sin(Ω·t + φ) (numba).

A pulse is the piece rows of :mod:`._format` (``P_*``), grouped by component, each
component's pieces sorted and disjoint (:mod:`._encode`).  Here: the load at a time, the
pieces acting on a segment between two corners, and the corners themselves.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._format import P_A, P_C0, P_C1, P_OM, P_PHI, P_SLOT, P_T0, P_T1


@njit(cache=True, inline="always", error_model="numpy")
def _find(pieces, lo, hi, t):
    """The last piece in [lo, hi) starting at or before t (lo − 1 if none)."""
    a, b = lo, hi
    while a < b:
        mid = (a + b) // 2
        if pieces[mid, P_T0] <= t:
            a = mid + 1
        else:
            b = mid
    return a - 1


@njit(cache=True, inline="always", error_model="numpy")
def _piece_value(pieces, i, t):
    a = pieces[i, P_C0] + pieces[i, P_C1] * t
    if pieces[i, P_A] != 0.0:
        a += pieces[i, P_A] * math.sin(pieces[i, P_OM] * t + pieces[i, P_PHI])
    return a


@njit(cache=True, error_model="numpy")
def _pulse_at(pieces, comp, t):
    """a(t): each component's piece holding t (ends included), summed."""
    a = 0.0
    for c in range(comp.size - 1):
        i = _find(pieces, comp[c], comp[c + 1], t)
        if i >= comp[c] and t <= pieces[i, P_T1]:
            a += _piece_value(pieces, i, t)
    return a


@njit(cache=True, error_model="numpy")
def _segment(pieces, comp, lo, hi, act):
    """The pieces acting on the segment [lo, hi] (by its midpoint, as Pulse.closed_form)
    into ``act``; returns their number and the bits of the frequency slots they use."""
    tm = 0.5 * (lo + hi)
    n = 0
    mask = 0
    for c in range(comp.size - 1):
        first = comp[c]
        i = _find(pieces, first, comp[c + 1], tm)
        if i < first or tm >= pieces[i, P_T1] or (i == first and tm <= pieces[i, P_T0]):
            continue
        act[n] = i
        n += 1
        if pieces[i, P_A] != 0.0:
            mask |= 1 << int(pieces[i, P_SLOT])
    return n, mask


@njit(cache=True, error_model="numpy")
def _corners(pieces, t_init):
    """Piece ends after t_init, sorted, those closer than 1e-9 s merged into the later."""
    raw = np.empty(2 * pieces.shape[0])
    for i in range(pieces.shape[0]):
        raw[2 * i] = pieces[i, P_T0]
        raw[2 * i + 1] = pieces[i, P_T1]
    raw.sort()
    out = np.empty(raw.size)
    n = 0
    for c in raw:
        if c <= t_init:
            continue
        if n > 0 and c - out[n - 1] < 1e-9:
            out[n - 1] = c
        else:
            out[n] = c
            n += 1
    return out[:n]
