"""Argument checks and result shaping for the report's closed forms and the spectrum.

The functions of :mod:`.formulas` (the equations, the response ratios and the shock
response spectrum) accept a float or an array and return the same kind; these helpers
reject what their physics cannot take (a non-positive length, an overdamped seat) with a
message that names the formula, and turn a 0-d result back into a float.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["positive", "damping", "float_or_array"]


def positive(value: Any, name: str, what: str) -> np.ndarray:
    """The argument as a float array, after checking that it is positive and finite.

    Parameters
    ----------
    value : float or array_like
        The argument to check (any unit).
    name : str
        Its name, for the error message.
    what : str
        The formula it is an argument of, for the error message.

    Returns
    -------
    ndarray
        ``value`` as an array of floats, every element positive and finite.

    Raises
    ------
    ValueError
        If ``value`` is empty or has an element that is not positive and finite.
    """
    arr = np.asarray(value, dtype=float)
    if arr.size == 0 or not np.all(np.isfinite(arr)) or not np.all(arr > 0):
        raise ValueError(f"{what}: {name} must be positive and finite, got {value!r}")
    return arr


def damping(zeta: float, what: str) -> float:
    """The damping ratio as a float, after checking that the seat is underdamped.

    Parameters
    ----------
    zeta : float
        Damping ratio ζ (dimensionless).
    what : str
        The formula it is an argument of, for the error message.

    Returns
    -------
    float
        ``zeta``, with 0 ≤ ζ < 1: the closed forms and the spectrum's filter assume a
        damped oscillation, so a critically damped or overdamped seat is refused.

    Raises
    ------
    ValueError
        If ``zeta`` is not a finite number in [0, 1).
    """
    if not (isinstance(zeta, int | float) and math.isfinite(zeta) and 0.0 <= zeta < 1.0):
        raise ValueError(
            f"{what}: damping ratio must satisfy 0 <= damping < 1 (underdamped), got {zeta!r}"
        )
    return float(zeta)


def float_or_array(result: Any, shape: tuple[int, ...] | None = None) -> float | np.ndarray:
    """A float for a 0-d result, else the array, so a scalar call returns a scalar.

    Parameters
    ----------
    result : float or array_like
        The computed values.
    shape : tuple of int, optional
        Shape to give the array (that of the caller's argument) before the choice.

    Returns
    -------
    float or ndarray
        ``float(result)`` if the (reshaped) result is 0-d, else the array of floats.
    """
    result = np.asarray(result, dtype=float)
    if shape is not None:
        result = result.reshape(shape)
    return float(result) if result.ndim == 0 else result
