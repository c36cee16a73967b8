"""A strength–frequency family: the seats one design can become, from static test data.

NACA Report 1332 sizes a seat within a *family*: making a given structure stiffer also makes
it stronger, so strength and natural frequency are not free of each other (the report's
Fig. 24 family through its two stated seats).  A family measured by static tests of several
variants — each a natural frequency (from its static stiffness, Eq. 4) and a strength — is a
table; seatopt turns it into one cubic B-spline (:func:`casadi.interpolant`, which passes
through every point) that the simulator evaluates on floats and the optimiser
differentiates on CasADi symbols: one definition, as everywhere else.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from .backend import is_symbolic
from .units import G0, read_csv

__all__ = ["StrengthFamily", "MIN_POINTS"]

MIN_POINTS = 4  # a cubic B-spline needs four coefficients


@dataclass(frozen=True)
class StrengthFamily:
    """Strength (N) as a function of natural frequency (Hz), through tabulated points.

    Parameters
    ----------
    frequencies : array
        Natural frequencies of the tested variants (Hz), strictly increasing.
    strengths : array
        Their strengths (N), positive.
    source : str
        Where the table came from, for error messages.
    """

    frequencies: np.ndarray
    strengths: np.ndarray
    source: str = "strength family"
    _spline: ca.Function = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        f = np.asarray(self.frequencies, dtype=float)
        s = np.asarray(self.strengths, dtype=float)
        where = self.source
        if f.ndim != 1 or f.shape != s.shape or f.size < MIN_POINTS:
            raise ValueError(
                f"{where}: need at least {MIN_POINTS} (natural frequency, strength) points "
                f"for a cubic B-spline, got {f.size}"
            )
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(s))):
            raise ValueError(f"{where}: frequencies and strengths must be finite numbers")
        if np.any(np.diff(f) <= 0):
            raise ValueError(f"{where}: natural frequencies must be strictly increasing")
        if np.any(f <= 0) or np.any(s <= 0):
            raise ValueError(f"{where}: natural frequencies and strengths must be positive")
        object.__setattr__(self, "frequencies", f)
        object.__setattr__(self, "strengths", s)
        object.__setattr__(self, "_spline", ca.interpolant("family", "bspline", [f], s))

    @property
    def span(self) -> tuple[float, float]:
        """The tested frequency range (Hz); the family is not extrapolated beyond it."""
        return float(self.frequencies[0]), float(self.frequencies[-1])

    def __call__(self, natural_frequency):
        """Strength (N) at a natural frequency (Hz): a float, or a CasADi expression."""
        if is_symbolic(natural_frequency):
            return self._spline(natural_frequency)
        return float(self._spline(float(natural_frequency)))

    def check_bounds(self, lo: float, hi: float, name: str) -> None:
        """Refuse a natural-frequency range that leaves the tested one.

        Parameters
        ----------
        lo, hi : float
            The natural-frequency range the optimiser may search (Hz).
        name : str
            The bound's name, for the error message.

        Raises
        ------
        ValueError
            If [lo, hi] reaches outside :attr:`span` (by more than a relative 1e-12): the
            family is not extrapolated.
        """
        a, b = self.span
        if lo < a * (1 - 1e-12) or hi > b * (1 + 1e-12):
            raise ValueError(
                f"{name}: [{lo:g}, {hi:g}] Hz leaves the family's tested range "
                f"[{a:g}, {b:g}] Hz ({self.source}); the family is not extrapolated"
            )

    @classmethod
    def from_csv(cls, path: str | Path, g: float = G0) -> StrengthFamily:
        """Read a family from a CSV with units in its header, e.g.
        ``natural frequency (Hz), strength (lbf)``."""
        f, s = read_csv(path, ("frequency", "force"), g)
        return cls(f, s, source=str(path))
