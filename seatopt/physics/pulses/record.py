"""Sampled pulses: a measured (or tabulated) deceleration record, and its CSV reader.

A record is a pulse like the analytic shapes (:class:`~.base.Pulse`): linearly
interpolated between its samples and zero outside them, on numpy and CasADi alike.  Its
samples are checked when it is built (:func:`check_samples`), so that a file with a gap,
NaN or disordered times is refused with the row and the rule.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..backend import EXACT, is_symbolic
from ..units import G0, read_csv
from .base import ZERO_FORM, Form, Pulse, _pick_form

__all__ = ["Record", "check_samples", "from_csv"]


@dataclass(frozen=True, eq=False)
class Record(Pulse):
    """A measured (or tabulated) deceleration, linearly interpolated, zero outside.

    numpy evaluation uses ``np.interp``; CasADi evaluation a linear ``interpolant`` of the
    same samples (the same piecewise-linear function).

    Parameters
    ----------
    time : numpy.ndarray
        Sample times relative to ``start`` (s), strictly increasing.
    values : numpy.ndarray
        Deceleration at each sample (m/s²).
    name : str
        Where the record came from (a file path, say), for messages and CasADi names.
    start : float
        Time added to every sample time (s).
    """

    time: np.ndarray
    values: np.ndarray
    name: str = "record"
    start: float = 0.0

    def __post_init__(self):
        t = np.asarray(self.time, dtype=float)
        a = np.asarray(self.values, dtype=float)
        check_samples(t, a, self.name)
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "values", a)

    def evaluate(self, t, ops=EXACT):
        """The linear interpolant of the samples, zero outside them.

        Parameters
        ----------
        t : float, numpy.ndarray or casadi.SX/MX
            Absolute time (s).
        ops : object
            A back-end of :mod:`seatopt.physics.backend` (default ``EXACT``); its
            ``where`` and ``inside`` cut a CasADi interpolant off outside the samples.

        Returns
        -------
        float, numpy.ndarray or casadi.SX/MX
            a(t) in m/s², of the kind of ``t``.
        """
        tt = self.time + self.start
        if is_symbolic(t):
            import casadi as ca

            grid = np.concatenate([[tt[0] - 1.0], tt, [tt[-1] + 1.0]])
            vals = np.concatenate([[0.0], self.values, [0.0]])
            # CasADi accepts only identifier-like function names; a record read from a file
            # is named by its path ("/data/run 3.csv").
            fname = "record_" + "_".join(re.findall(r"[A-Za-z0-9]+", self.name))
            f = ca.interpolant(fname, "linear", [grid], vals)
            return ops.where(ops.inside(t, tt[0], tt[-1]), f(t), 0.0)
        if isinstance(t, float):
            return float(np.interp(t, tt, self.values, left=0.0, right=0.0))
        return np.interp(t, tt, self.values, left=0.0, right=0.0)

    @property
    def duration(self) -> float:
        """Time of the last sample (s)."""
        return float(self.time[-1] + self.start)

    @property
    def delta_v(self) -> float:
        """ΔV = ∫ a dt of the interpolant (m/s): the trapezoidal rule, exact for it."""
        return float(np.trapezoid(self.values, self.time))

    @property
    def peak(self) -> float:
        """Largest sample (m/s²), the interpolant's maximum."""
        return float(np.max(self.values))

    # A short record (a tabulated shape) is piecewise linear with a few kinks: every sample
    # is a corner.  A long measured record has a kink at every sample; restarting the
    # integrator at each would cost more than stepping at the typical sample spacing.
    _ALL_CORNERS = 256

    def corners(self) -> list[float]:
        """Every sample time of a short record, only the first and last of a long one.

        Returns
        -------
        list of float
            The corner times (s); a record of more than 256 samples is resolved by
            :meth:`max_step` between its ends instead.
        """
        if self.time.size <= self._ALL_CORNERS:
            return [float(t) for t in self.time + self.start]
        return [float(self.time[0] + self.start), self.duration]

    def max_step(self) -> float:
        """The median sample spacing of a long record; a short one needs no limit.

        Returns
        -------
        float
            The step (s); infinite for a record whose samples are all corners.
        """
        if self.time.size <= self._ALL_CORNERS:
            return math.inf
        return float(np.median(np.diff(self.time)))

    def closed_form(self, t0: float, t1: float) -> Form | None:
        """The linear interpolant on [t0, t1] if it lies within one sample interval.

        Parameters
        ----------
        t0, t1 : float
            The interval (s), t0 ≤ t1.

        Returns
        -------
        Form or None
            The line c0 + c1·t through the interval's two samples, the zero form outside
            the record; None if [t0, t1] reaches over a sample.
        """
        tt = self.time + self.start
        tm = 0.5 * (t0 + t1)
        if tm <= tt[0] or tm >= tt[-1]:
            return _pick_form(t0, t1, [float(tt[0]), float(tt[-1])], [ZERO_FORM])
        i = int(np.searchsorted(tt, tm, side="right")) - 1
        lo, hi = float(tt[i]), float(tt[i + 1])
        slope = (float(self.values[i + 1]) - float(self.values[i])) / (hi - lo)
        form = (float(self.values[i]) - slope * lo, slope, ())
        return _pick_form(t0, t1, [lo, hi], [form])

    def scaled(self, factor: float) -> Record:
        """The same record with every sample multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Multiplier of the decelerations (dimensionless).

        Returns
        -------
        Record
            The scaled record, with the same times, name and start.
        """
        return Record(self.time, self.values * factor, self.name, self.start)


def check_samples(t: np.ndarray, a: np.ndarray, where: str, min_samples: int = 2) -> None:
    """Validate a sampled record.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times (s): 1-D, finite, strictly increasing.
    a : numpy.ndarray
        Deceleration at each sample (m/s²): 1-D, finite, as long as ``t``.
    where : str
        The record's name or file, named in error messages.
    min_samples : int
        The fewest samples accepted.

    Raises
    ------
    ValueError
        Naming ``where`` and the rule broken: 1-D arrays of equal length, at least
        ``min_samples`` samples, finite numbers, time strictly increasing.
    """
    if t.ndim != 1 or a.ndim != 1 or t.size != a.size:
        raise ValueError(f"{where}: time and deceleration must be 1-D arrays of equal length")
    if t.size < min_samples:
        raise ValueError(
            f"{where}: too few samples: at least {min_samples} samples are needed, got {t.size}"
        )
    for arr, label in ((t, "time"), (a, "deceleration")):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise ValueError(
                f"{where}: {label} sample {bad[0]} (counting from 0) is not a finite number "
                "(NaN or inf)"
            )
    steps = np.flatnonzero(np.diff(t) <= 0)
    if steps.size:
        i = int(steps[0])
        raise ValueError(
            f"{where}: time must increase strictly, but sample {i + 1} ({t[i + 1]:g} s) "
            f"does not exceed sample {i} ({t[i]:g} s) (counting from 0)"
        )


def from_csv(path: str | Path, g: float = G0, name: str | None = None) -> Record:
    """Read a measured deceleration record from a CSV file.

    The first row is a header with units in parentheses or brackets; the first column whose
    unit is a time is the time, the first whose unit is an acceleration the deceleration,
    e.g. ``time (ms), deceleration (g)``.  Samples are linearly interpolated.

    Parameters
    ----------
    path : str or Path
        The CSV file (UTF-8).
    g : float
        m/s² per g, for a deceleration column in g.
    name : str, optional
        The record's name; default the path.

    Returns
    -------
    Record
        The record in SI units (s, m/s²), its times those of the file (``start`` 0).

    Raises
    ------
    ValueError
        Naming the file, the row or column and the rule broken: an empty file, a header
        without units, a cell that is not a number, NaN, too few samples, or a time column
        that does not increase strictly.
    """
    t, a = read_csv(path, ("time", "acceleration"), g=g)
    return Record(t, a, name=name or str(path))
