"""The batch simulator's entry points: many exact runs at once, and the worst timing."""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from .. import pulses as _pulses
from ..seats import ForceLaw
from ..units import G0, parse
from . import _format as F
from . import _kernel as K
from ._encode import Encoded, encode_pulse, encode_seat

__all__ = ["BatchResult", "Worst", "WorstCase", "simulate", "sweep", "worst_case", "FIGURES"]

_T = TypeVar("_T")

_MASS = 90.718474  # 200 lb, the report's passenger (simulate's default)


@dataclass(frozen=True)
class BatchResult:
    """Exact figures of many runs, as arrays of the broadcast shape of the inputs (SI).

    Parameters
    ----------
    peak : numpy.ndarray
        Maximum occupant deceleration F/m, m/s² (with the weight, where it is on).
    peak_g : numpy.ndarray
        ``peak`` in g (divided by the run's ``g``).
    peak_time : numpy.ndarray
        Time at which ``peak`` is reached, s.
    max_stroke : numpy.ndarray
        Largest distortion x reached (slack included), m.
    stroke_time : numpy.ndarray
        Time at which ``max_stroke`` is reached, s.
    broke : numpy.ndarray
        bool: the distortion reached the seat's break stroke (the run stops there).
    bottomed : numpy.ndarray
        bool: the seat's distortion went past its bottoming stroke.
    post_elastic_energy : numpy.ndarray
        Area under the loading curve beyond the elastic limit up to the largest distortion
        reached, J (Fig. 14).
    dri : numpy.ndarray
        Dynamic Response Index (:mod:`seatopt.physics.dri`), NaN unless asked for.
    ok : numpy.ndarray
        bool: False where a run could not be completed (a chattering kink, a seat that
        cannot carry the weight); its figures are NaN.
    """

    peak: np.ndarray
    peak_g: np.ndarray
    peak_time: np.ndarray
    max_stroke: np.ndarray
    stroke_time: np.ndarray
    broke: np.ndarray
    bottomed: np.ndarray
    post_elastic_energy: np.ndarray
    dri: np.ndarray
    ok: np.ndarray

    def __len__(self) -> int:
        return int(self.peak.size)

    def row(self, index: Any) -> BatchResult:
        """The figures of one run.

        Parameters
        ----------
        index : int or tuple of int
            Index of the run in the result's shape (as for numpy indexing).

        Returns
        -------
        BatchResult
            The run's figures, each a 0-d array.
        """
        return BatchResult(**{k: np.asarray(getattr(self, k)[index]) for k in _FIELDS})


_FIELDS = tuple(BatchResult.__dataclass_fields__)

FIGURES = {"stroke": "max_stroke", "peak_g": "peak_g", "dri": "dri"}
"""The figures :func:`worst_case` maximises, by name, and the field each reads."""


def _as_array(value: Any) -> np.ndarray:
    if isinstance(value, np.ndarray):
        return value
    if isinstance(value, list | tuple):
        out = np.empty(len(value), dtype=object)
        out[:] = list(value)
        return out
    out = np.empty((), dtype=object)
    out[()] = value
    return out


def _quantities(values: np.ndarray, dim: str, name: str) -> np.ndarray:
    flat = [parse(v, dim, name) for v in values.ravel()]
    return np.array(flat, dtype=float).reshape(values.shape)


def _unique(objects: np.ndarray, encode: Callable[[Any], _T]) -> tuple[list[_T], np.ndarray]:
    """Encode each distinct object once; the index of each element's encoding."""
    seen: dict[int, int] = {}
    codes: list[_T] = []
    index = np.empty(objects.size, dtype=np.int64)
    for i, obj in enumerate(objects.ravel()):
        key = id(obj)
        if key not in seen:
            seen[key] = len(codes)
            codes.append(encode(obj))
        index[i] = seen[key]
    return codes, index


def _pack_seats(codes: list[np.ndarray]) -> np.ndarray:
    width = max(c.size for c in codes)
    out = np.zeros((len(codes), width))
    for i, c in enumerate(codes):
        out[i, : c.size] = c
    return out


_Packed = tuple[
    np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray
]


def _pack_pulses(codes: list[Encoded]) -> _Packed:
    """The pulses' arrays concatenated, with their row pointers, in ``run_many``'s order."""
    piece_ptr = np.cumsum([0] + [c.pieces.shape[0] for c in codes])
    comp_ptr = np.cumsum([0] + [c.comp.size for c in codes])
    freq_ptr = np.cumsum([0] + [c.freqs.size for c in codes])
    pieces = np.concatenate([c.pieces for c in codes]) if codes else np.zeros((0, F.P_COLS))
    return (
        np.ascontiguousarray(pieces),
        piece_ptr.astype(np.int64),
        np.concatenate([c.comp for c in codes]).astype(np.int64),
        comp_ptr.astype(np.int64),
        np.concatenate([c.freqs for c in codes] + [np.zeros(0)]),
        freq_ptr.astype(np.int64),
        np.array([c.t_init for c in codes]),
        np.array([c.delta_v for c in codes]),
    )


def _kernel_runs(
    seat_codes, seat_of, pulse_codes, pulse_of, masses, g_ws, v0s, dri, movable, shifts
) -> np.ndarray:
    """Call the kernel: (runs, N_OUT) figures."""
    out = np.zeros((masses.size, F.N_OUT))
    if masses.size == 0:
        return out
    K.run_many(
        _pack_seats(seat_codes),
        np.ascontiguousarray(masses, dtype=float),
        np.ascontiguousarray(g_ws, dtype=float),
        np.ascontiguousarray(v0s, dtype=float),
        np.ascontiguousarray(seat_of, dtype=np.int64),
        *_pack_pulses(pulse_codes),
        np.ascontiguousarray(pulse_of, dtype=np.int64),
        np.ascontiguousarray(movable, dtype=np.int64),
        np.ascontiguousarray(shifts, dtype=float),
        bool(dri),
        out,
    )
    return out


def _result(out: np.ndarray, shape: tuple, g: np.ndarray, dri: bool) -> BatchResult:
    ok = out[:, F.O_STATUS] == F.STATUS_OK
    bad = ~ok

    def col(i):
        v = out[:, i].copy()
        v[bad] = np.nan
        return v.reshape(shape)

    return BatchResult(
        peak=col(F.O_PEAK),
        peak_g=col(F.O_PEAK) / g.reshape(shape),
        peak_time=col(F.O_TPEAK),
        max_stroke=col(F.O_STROKE),
        stroke_time=col(F.O_TSTROKE),
        broke=(out[:, F.O_BROKE] != 0.0).reshape(shape),
        bottomed=(out[:, F.O_BOTTOMED] != 0.0).reshape(shape),
        post_elastic_energy=col(F.O_POST),
        dri=col(F.O_DRI) / g.reshape(shape) if dri else np.full(shape, np.nan),
        ok=ok.reshape(shape),
    )


def simulate(
    seats: Any,
    pulses: Any,
    mass: Any = _MASS,
    weight: Any = False,
    v0: Any = 0.0,
    g: float = G0,
    dri: bool = False,
) -> BatchResult:
    """Exact runs of seats through pulses, broadcast against each other (numpy rules).

    The same physics, events and end of run as :func:`seatopt.simulate` (the reference,
    which also gives trajectories); compiled, with no trajectory kept.

    Parameters
    ----------
    seats : ForceLaw or array-like of them
        Seat force laws (:mod:`seatopt.physics.seats`), with numeric parameters.
    pulses : Pulse or array-like of them
        Floor decelerations a(t), every pulse with a closed form: half-sines, trapezoids of
        every rise shape, triangles, composites, sequences, records (linear between
        samples).
    mass : float, str or array-like of them
        Occupant mass m, kg or a string with units ("200 lb").
    weight : bool or array-like of bool
        Add the occupant's weight, a 1 g preload g_w = ``g`` (vertical axis); the run
        starts at the static distortion that carries it.
    v0 : float, str or array-like of them
        Initial distortion rate ẋ(0), m/s.
    g : float
        Standard gravity, m/s² per g: the weight, ``peak_g`` and the DRI use it.
    dri : bool
        Also drive the spine model with F/m and report the DRI (from rest at the start).

    Returns
    -------
    BatchResult
        Arrays of the broadcast shape; ``[i, j]`` of ``seats[:, None]`` against ``pulses``
        is seat i in pulse j.

    Examples
    --------
    >>> from seatopt import batch, pulses, seats
    >>> seat = seats.ElasticPlastic(stiffness=4.74e5, strength=24900.0, break_stroke=0.3048)
    >>> res = batch.simulate(seat, [pulses.table_i("transport", v) for v in (50, 80)])
    >>> res.peak_g.shape
    (2,)
    """
    arrays = np.broadcast_arrays(
        _as_array(seats), _as_array(pulses), _as_array(mass), _as_array(weight), _as_array(v0)
    )
    shape = arrays[0].shape
    seat_codes, seat_of = _unique(arrays[0], encode_seat)
    pulse_codes, pulse_of = _unique(arrays[1], _encode_checked)
    masses = _quantities(arrays[2], "mass", "mass").ravel()
    if np.any(~(masses > 0)) or np.any(~np.isfinite(masses)):
        raise ValueError("batch.simulate: mass must be positive and finite")
    v0s = _quantities(arrays[4], "velocity", "v0").ravel()
    if np.any(~np.isfinite(v0s)):
        raise ValueError("batch.simulate: v0 must be finite")
    g_ws = np.where(np.array([bool(w) for w in arrays[3].ravel()], dtype=bool), g, 0.0)
    no_shift = np.zeros((max(len(pulse_codes), 1), 0), dtype=np.int64)
    out = _kernel_runs(
        seat_codes,
        seat_of,
        pulse_codes,
        pulse_of,
        masses,
        g_ws,
        v0s,
        dri,
        no_shift,
        np.zeros((masses.size, 0)),
    )
    return _result(out, shape, np.full(masses.size, g), dri)


_ENCODED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""Pulses encoded so far (a pulse is immutable; the solver asks for the same ones again)."""


def _encode_checked(pulse: Any) -> Encoded:
    if not isinstance(pulse, _pulses.Pulse):
        raise TypeError(f"batch: a pulse must be a seatopt.pulses pulse, got {pulse!r}")
    try:
        return _ENCODED[pulse]
    except (KeyError, TypeError):  # TypeError: a pulse that cannot be hashed
        code = encode_pulse(pulse)
    try:
        _ENCODED[pulse] = code
    except TypeError:
        pass
    return code


# --------------------------------------------------------------------------- worst timing


@dataclass(frozen=True)
class Worst:
    """The secondary starts that maximise one figure, with the figure's value there.

    Parameters
    ----------
    figure : str
        The figure maximised, a key of :data:`FIGURES`.
    start : tuple of float
        Start time of each secondary half-sine, s, in the pulse's order.
    value : float
        The figure's largest value: m for the stroke, g for the peak and the DRI.
    result : BatchResult
        Every figure of the run at ``start`` (0-d arrays).
    """

    figure: str
    start: tuple[float, ...]
    value: float
    result: BatchResult


@dataclass(frozen=True)
class WorstCase:
    """:func:`worst_case`'s answer: the worst timing of each figure asked for.

    Index it by figure, ``case["stroke"]``.

    Parameters
    ----------
    worst : dict of str to Worst
        A :class:`Worst` per figure asked for.
    broke : bool
        Whether any start swept or refined breaks the seat.
    bottomed : bool
        Whether any start swept or refined bottoms the seat.
    step : tuple of float
        The sweep's step per secondary, s.
    runs : int
        Number of exact runs taken, sweep and refinement.
    """

    worst: dict[str, Worst]
    broke: bool
    bottomed: bool
    step: tuple[float, ...]
    runs: int

    def __getitem__(self, figure: str) -> Worst:
        return self.worst[figure]


_SWEEP_FRACTION = 1.0 / 16  # sweep step: at most this fraction of the secondary's width
_NEAR_BEST = 0.01  # local maxima within this fraction of the largest are refined
_START_TOL = 1e-6  # s: the refined start's accuracy
_TIE = 1e-9  # relative difference below which two sampled figures are one flat top
_BUDGET = 200_000  # runs of a joint sweep of several secondaries, at most


def worst_case(
    seat: ForceLaw,
    pulse: _pulses.Composite,
    mass: Any = _MASS,
    of: Sequence[str] = ("stroke", "peak_g"),
    weight: bool = False,
    v0: Any = 0.0,
    g: float = G0,
    budget: int = _BUDGET,
    refine: bool = True,
) -> WorstCase:
    """The starts of the secondary pulses, anywhere in their windows, that maximise each
    figure ``of`` ("stroke", "peak_g", "dri"), found to 1e-6 s.

    Method: a dense sweep of each secondary's window (:meth:`Composite.secondary_window`)
    with a step no coarser than its width/16, then every local maximum of the sampled
    figure within 1 % of the largest is refined within the two steps about it down to a
    bracket of 1e-6 s: by golden-section search (one secondary; all maxima at once, one
    batch of runs per step), by nested grids (several: evenly spaced starts across the
    bracket, the best of them the centre of the next, narrower one).

    Why no maximum wider than the step is missed: let t* be a local maximum of the figure
    f(t) whose neighbourhood on which f rises to t* and falls after it reaches at least one
    step Δ to each side.  That neighbourhood holds a sampled start on each side of t*, so
    the largest sample in it, t_i, has both sampled neighbours no higher and lying on the
    unimodal slopes (a sample is a local maximum of the sweep); t* lies within [t_i − Δ,
    t_i + Δ], the first bracket, and every refinement keeps it bracketed, since on a
    unimodal stretch the maximum is within one sub-step of the best sub-sample.  Maxima
    narrower than 2Δ (a kink's spike) may be missed by the sweep; the step is set by the
    secondary's width because the figure's dependence on its start varies on that scale.

    Several secondaries: their starts are swept jointly on the product grid of the
    windows (each axis at width/16, made coarser evenly if the grid would exceed
    ``budget`` runs: see ``step`` in the answer), local maxima are grid points no lower than
    their 3^S − 1 neighbours, and each within 1 % is refined by the nested grid in all
    starts at once (8 per axis and round, bracket shrinking fourfold).  The argument above
    holds per cell: a maximum whose unimodal neighbourhood holds the grid cell about it is
    found.

    Parameters
    ----------
    seat : ForceLaw
        Seat force law (:mod:`seatopt.physics.seats`), with numeric parameters.
    pulse : Composite
        A base pulse with secondary half-sines (Table I, a fitted record's model, ...).
    mass : float or str
        Occupant mass m, kg or a string with units, as in :func:`simulate`.
    of : sequence of str
        Figures to maximise, each a key of :data:`FIGURES`: "stroke" (m), "peak_g" (g),
        "dri".
    weight : bool
        Add the occupant's 1 g weight, as in :func:`simulate`.
    v0 : float or str
        Initial distortion rate ẋ(0), m/s.
    g : float
        Standard gravity, m/s² per g.
    budget : int
        Most runs of the joint sweep of several secondaries; the grid is made coarser to
        fit.
    refine : bool
        Refine the sweep's maxima (default); without it the answer is the sweep's best
        sampled start, within the figure's change over one step of the true worst (a
        screening's figure).

    Returns
    -------
    WorstCase
        A :class:`Worst` per figure of ``of``, whether any start run broke or bottomed the
        seat, the sweep's step per secondary and the number of runs taken.

    Examples
    --------
    >>> from seatopt import batch, pulses, seats
    >>> seat = seats.ElasticPlastic(stiffness=4.74e5, strength=24900.0, break_stroke=0.3048)
    >>> case = batch.worst_case(seat, pulses.table_i("transport", 50), of=("stroke",))
    >>> worst = case["stroke"]
    >>> len(worst.start), worst.value > 0.0
    (1, True)
    """
    if not isinstance(pulse, _pulses.Composite) or not pulse.secondaries:
        raise ValueError("batch.worst_case: the pulse must be a composite with secondaries")
    if not of or any(f not in FIGURES for f in of):
        raise ValueError(f"batch.worst_case: figures must be among {list(FIGURES)}, got {of!r}")
    figures = [FIGURES[f] for f in of]
    ctx = _Context([seat], pulse, mass, weight, v0, g, "dri" in of)
    grid, step = ctx.grid(budget)
    res = ctx.run(grid)
    broke, bottomed = bool(np.any(res.broke)), bool(np.any(res.bottomed))
    worst: dict[str, Worst] = {}
    maxima: list[tuple[str, str, np.ndarray]] = []
    for name, field in zip(of, figures, strict=True):
        values = np.nan_to_num(getattr(res, field).ravel(), nan=-np.inf)
        if not np.isfinite(np.max(values)):
            raise ValueError("batch.worst_case: the exact simulation failed at every start")
        if not refine:
            i = int(np.argmax(values))
            at = res.row(np.unravel_index(i, grid.shape[:-1]))
            start = grid.reshape(-1, grid.shape[-1])[i]
            worst[name] = Worst(name, tuple(float(s) for s in start), float(values[i]), at)
            continue
        peaks = _local_maxima(values.reshape(grid.shape[:-1]))
        maxima.extend((name, field, grid[idx]) for idx in peaks)
    if maxima:
        found, seen = _refined(ctx, maxima, step)
        broke, bottomed = broke or seen[0], bottomed or seen[1]
        for name in dict.fromkeys(m[0] for m in maxima):
            f_best, t_best = max((c for c in found if c[0] == name), key=lambda c: c[1])[1:]
            at = ctx.run(t_best[None, :])
            worst[name] = Worst(name, tuple(float(s) for s in t_best), float(f_best), at.row(0))
    return WorstCase({f: worst[f] for f in of}, broke, bottomed, tuple(step), ctx.runs)


def _refined(ctx: _Context, maxima: list, step: np.ndarray) -> tuple[list, tuple[bool, bool]]:
    """Every sampled maximum (figure, field, start) refined: [(figure, value, start)] and
    whether any run on the way broke or bottomed.  One secondary: golden-section search on
    all maxima at once (:meth:`_Context.golden`); several: the nested grid per maximum."""
    if ctx.windows.shape[0] == 1:
        return ctx.golden(maxima, float(step[0]))
    found, broke, bottomed = [], False, False
    for name, field, centre in maxima:
        t, f, extra = ctx.refine(centre, step, field)
        broke, bottomed = broke or extra[0], bottomed or extra[1]
        found.append((name, f, t))
    return found, (broke, bottomed)


def sweep(
    seat: Any,
    pulse: _pulses.Composite,
    starts: Any,
    mass: Any = _MASS,
    weight: bool = False,
    v0: Any = 0.0,
    g: float = G0,
    dri: bool = False,
) -> BatchResult:
    """Runs of seats through a composite pulse with its secondaries moved to ``starts``.

    Parameters
    ----------
    seat : ForceLaw or sequence of them
        One seat, or D seats each run at every start.
    pulse : Composite
        A base pulse with secondary half-sines whose starts are moved.
    starts : array-like
        Secondary start times (s): shape (N,) for a pulse with one secondary, (N, S) for S.
    mass : float or str
        Occupant mass m, kg or a string with units, as in :func:`simulate`.
    weight : bool
        Add the occupant's 1 g weight, as in :func:`simulate`.
    v0 : float or str
        Initial distortion rate ẋ(0), m/s.
    g : float
        Standard gravity, m/s² per g.
    dri : bool
        Also report the DRI, as in :func:`simulate`.

    Returns
    -------
    BatchResult
        Of shape (N,) for one seat, (D, N) for D: run [d, i] is seat d with the
        secondaries starting at ``starts[i]``, the pulse being otherwise the same
        (``pulse.with_secondary_start(*starts[i])``).
    """
    if not isinstance(pulse, _pulses.Composite) or not pulse.secondaries:
        raise ValueError("batch.sweep: the pulse must be a composite with secondaries")
    at = np.asarray(starts, dtype=float)
    n_sec = len(pulse.secondaries)
    if at.ndim == 1 and n_sec == 1:
        at = at[:, None]
    if at.ndim != 2 or at.shape[1] != n_sec or not np.all(np.isfinite(at)):
        raise ValueError(
            f"batch.sweep: starts must be finite, of shape (N,) or (N, {n_sec}) for this "
            f"pulse's {n_sec} secondaries, got shape {np.shape(starts)}"
        )
    many = isinstance(seat, list | tuple | np.ndarray)
    ctx = _Context(list(seat) if many else [seat], pulse, mass, weight, v0, g, dri)
    res = ctx.run(at, every_seat=True)
    return res if many else res.row(0)


def _local_maxima(values: np.ndarray) -> list[tuple]:
    """Grid points no lower than every neighbour (edges count) and within _NEAR_BEST of
    the largest, best first; of a flat top (neighbours equal to _TIE) only its first
    point in index order, which stands for the whole top."""
    top = np.max(values)
    tie = _TIE * abs(top)  # values this close are equal (a flat top's round-off)
    padded = np.pad(values, 1, constant_values=-np.inf)
    is_max = np.ones(values.shape, dtype=bool)
    for offset in np.ndindex(*(3,) * values.ndim):
        if all(o == 1 for o in offset):
            continue
        window = tuple(slice(o, o + n) for o, n in zip(offset, values.shape, strict=True))
        neighbour = padded[window]
        earlier = offset < (1,) * values.ndim  # a neighbour before this point in index order
        is_max &= (values > neighbour + tie) if earlier else (values >= neighbour - tie)
    floor = top - _NEAR_BEST * abs(top)
    picks = np.argwhere(is_max & (values >= floor))
    order = np.argsort(-values[tuple(picks.T)])
    return [tuple(p) for p in picks[order]]


class _Context:
    """Seats, an occupant and a composite pulse, encoded once; runs at shifted starts."""

    def __init__(self, seats: list, pulse: _pulses.Composite, mass, weight, v0, g, dri):
        self.code = _encode_checked(pulse)
        self.seats = [encode_seat(s) for s in seats]
        self.mass = parse(mass, "mass", "mass")
        self.v0 = parse(v0, "velocity", "v0")
        self.g_w = g if weight else 0.0
        self.g, self.dri = g, dri
        self.windows = np.array([pulse.secondary_window(i) for i in range(len(pulse.secondaries))])
        self.widths = np.array([s.width for s in pulse.secondaries])
        self.starts0 = np.array([s.start for s in pulse.secondaries])
        self.runs = 0

    def grid(self, budget: int) -> tuple[np.ndarray, np.ndarray]:
        """The sweep's starts (grid shape + (S,)) and its step per secondary."""
        lo, hi = self.windows[:, 0], self.windows[:, 1]
        span = hi - lo
        step = self.widths * _SWEEP_FRACTION
        counts = np.where(span > 0, np.ceil(span / step).astype(int) + 1, 1)
        while np.prod(counts.astype(float)) > budget:
            step = step * 1.25
            counts = np.where(span > 0, np.ceil(span / step).astype(int) + 1, 1)
        axes = [np.linspace(a, b, n) for a, b, n in zip(lo, hi, counts, strict=True)]
        step = np.array([(b - a) / max(n - 1, 1) for a, b, n in zip(lo, hi, counts, strict=True)])
        mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        return mesh, step

    def run(self, starts: np.ndarray, every_seat: bool = False) -> BatchResult:
        """Runs of the first seat at the secondary starts ``starts`` (..., S), or of every
        seat at each (shape (seats, ...))."""
        flat = starts.reshape(-1, starts.shape[-1])
        n_seats = len(self.seats) if every_seat else 1
        n = flat.shape[0] * n_seats
        self.runs += n
        movable = np.array([self.code.secondaries], dtype=np.int64)
        out = _kernel_runs(
            self.seats[:n_seats],
            np.repeat(np.arange(n_seats, dtype=np.int64), flat.shape[0]),
            [self.code],
            np.zeros(n, dtype=np.int64),
            np.full(n, self.mass),
            np.full(n, self.g_w),
            np.full(n, self.v0),
            self.dri,
            movable,
            np.tile(flat - self.starts0, (n_seats, 1)),
        )
        shape = ((n_seats,) if every_seat else ()) + starts.shape[:-1]
        return _result(out, shape, np.full(n, self.g), self.dri)

    def golden(self, maxima: list, step: float) -> tuple[list, tuple[bool, bool]]:
        """Golden-section search of one secondary's start about each sampled maximum
        (figure, field, start), all maxima in one batch of runs per step, down to a
        bracket of _START_TOL: [(figure, value, start)] and whether any run broke or
        bottomed.

        Each bracket is the two sweep steps about its sample, clipped to the window; on
        the unimodal stretch that the sweep's argument (:func:`worst_case`) gives it,
        every step keeps the maximum inside while the bracket shrinks by the golden
        ratio, so a bracket of 2Δ reaches 1e-6 s in log(2Δ/1e-6)/log(1.618) runs (18 at
        Δ = 2 ms) instead of the nested grid's 16 per sevenfold cut.  The answer is the
        best start sampled, the sweep's own included, within the final bracket of the
        true maximum.
        """
        ratio = (math.sqrt(5.0) - 1.0) / 2.0
        centre = np.array([float(m[2][0]) for m in maxima])
        fields = [m[1] for m in maxima]
        lo_w, hi_w = self.windows[0]
        a, b = np.maximum(centre - step, lo_w), np.minimum(centre + step, hi_w)
        x1, x2 = b - ratio * (b - a), a + ratio * (b - a)
        seen = [False, False]

        def values(t: np.ndarray) -> np.ndarray:
            res = self.run(t[:, None])
            seen[0] = seen[0] or bool(np.any(res.broke))
            seen[1] = seen[1] or bool(np.any(res.bottomed))
            figures = {f: getattr(res, f) for f in set(fields)}
            # t holds the maxima's starts once or several times over, in order
            vals = np.array([figures[fields[i % len(fields)]][i] for i in range(len(t))])
            return np.nan_to_num(vals.astype(float), nan=-np.inf)

        k = len(maxima)
        first = values(np.concatenate([centre, x1, x2]))
        best_t, best_f = centre.copy(), first[:k]
        f1, f2 = first[k : 2 * k], first[2 * k :]
        for t, f in ((x1, f1), (x2, f2)):
            up = f > best_f
            best_t, best_f = np.where(up, t, best_t), np.where(up, f, best_f)
        while np.any(b - a > _START_TOL):
            left = f1 >= f2  # the maximum lies in [a, x2]
            b, a = np.where(left, x2, b), np.where(left, a, x1)
            x1, x2, f1, f2 = (
                np.where(left, b - ratio * (b - a), x2),
                np.where(left, x1, a + ratio * (b - a)),
                np.where(left, 0.0, f2),
                np.where(left, f1, 0.0),
            )
            new = np.where(left, x1, x2)
            f_new = values(new)
            f1, f2 = np.where(left, f_new, f1), np.where(left, f2, f_new)
            up = f_new > best_f
            best_t, best_f = np.where(up, new, best_t), np.where(up, f_new, best_f)
        found = [(m[0], float(best_f[i]), np.array([best_t[i]])) for i, m in enumerate(maxima)]
        return found, (seen[0], seen[1])

    def refine(self, centre: np.ndarray, step: np.ndarray, field: str):
        """Nested grids about a sampled maximum down to _START_TOL: (starts, value,
        (broke, bottomed) seen on the way)."""
        s = centre.size
        per_axis = 16 if s == 1 else 8
        lo_w, hi_w = self.windows[:, 0], self.windows[:, 1]
        half = step.astype(float).copy()
        best_t, best_f = centre.astype(float), -math.inf
        broke = bottomed = False
        while True:
            axes = [
                np.linspace(max(c - h, a), min(c + h, b), per_axis) if h > 0 else np.array([c])
                for c, h, a, b in zip(best_t, half, lo_w, hi_w, strict=True)
            ]
            pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, s)
            res = self.run(pts)
            vals = np.nan_to_num(getattr(res, field).ravel(), nan=-np.inf)
            broke, bottomed = (
                broke or bool(np.any(res.broke)),
                bottomed or bool(np.any(res.bottomed)),
            )
            i = int(np.argmax(vals))
            if vals[i] >= best_f:
                best_t, best_f = pts[i], float(vals[i])
            sub = np.array([ax[1] - ax[0] if ax.size > 1 else 0.0 for ax in axes])
            if np.all(sub <= _START_TOL):
                return best_t, best_f, (broke, bottomed)
            half = sub
