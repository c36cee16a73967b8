"""Units at the edges: parse user quantities into SI floats.

Every quantity a user gives, in the Python API or in a file, is either a plain number (taken
as SI: m, s, kg, N, m/s², Hz) or a string with units parsed by pint: ``"200 lb"``,
``"12 in"``, ``"44 ft/s"``, ``"16 g"``, ``"2400 lbf"``, ``"12 Hz"``, ``"900 ft-lb"``.

Conventions
-----------
- In an acceleration, ``g`` means standard gravity, 9.80665 m/s² (``G0``).  NACA Report
  1332 rounds g to 32 ft/s² (``G_REPORT``); pass ``g=G_REPORT`` for strict reproduction.
  Elsewhere ``g`` keeps pint's meaning (gram).
- ``cps`` (the report's cycles per second) is a hertz.
- ``lb`` is a pound of mass.  A force in pounds is written ``lbf``; a force given in ``lb``
  is refused with a hint, because mixing pound-mass and pound-force is the classic error.
  ``ft-lb`` (energy) is read as foot-pound-force.
"""

from __future__ import annotations

import csv
import numbers
import re
from pathlib import Path
from typing import Any

import numpy as np
import pint

__all__ = [
    "G0",
    "G_REPORT",
    "UnitError",
    "DIMENSIONS",
    "ureg",
    "parse",
    "convert",
    "read_csv",
]

G0 = 9.80665
"""Standard gravity, m/s²."""

G_REPORT = 32.0 * 0.3048
"""The report's g, 32 ft/s² in m/s²."""

ureg: pint.UnitRegistry = pint.UnitRegistry()
ureg.define("cps = hertz")

DIMENSIONS: dict[str, str] = {
    "dimensionless": "dimensionless",
    "length": "m",
    "time": "s",
    "mass": "kg",
    "force": "N",
    "acceleration": "m/s**2",
    "velocity": "m/s",
    "frequency": "Hz",
    "stiffness": "N/m",
    "energy": "J",
    "damping": "N*s/m",
    "mass_per_force": "kg/N",
    "specific_energy": "J/kg",
    "mass_per_stiffness": "kg*m/N",
}
"""The dimensions a parameter may have, with the SI unit each is returned in."""

_G_TOKEN = re.compile(r"(?<![A-Za-z_])g(?:'s|s)?(?![A-Za-z_0-9])")
_FT_LB = re.compile(r"ft[-·.\s]?lbf?\b")


class UnitError(ValueError):
    """A quantity whose unit or dimension is wrong; the message names the parameter."""


def _prepare(text: str, dimension: str, g: float) -> str:
    text = _FT_LB.sub("ft*lbf", text.strip())
    if dimension == "acceleration":
        text = _G_TOKEN.sub(f"({g!r} m/s**2)", text)
    return text


def parse(value: Any, dimension: str, name: str = "value", g: float = G0) -> float:
    """Convert a user quantity to an SI float.

    Parameters
    ----------
    value : float, int or str
        A number (already SI) or a string with units, e.g. ``"12 in"``.
    dimension : str
        One of :data:`DIMENSIONS` (``"length"``, ``"force"``, ...).
    name : str
        The parameter's name, used in error messages.
    g : float
        The value of g in m/s² for accelerations given in g.

    Returns
    -------
    float
        The quantity in SI units (see :data:`DIMENSIONS`).

    Raises
    ------
    UnitError
        If the string cannot be parsed or has the wrong dimension.
    """
    if dimension not in DIMENSIONS:
        raise ValueError(f"unknown dimension {dimension!r}; expected one of {list(DIMENSIONS)}")
    target = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise UnitError(f"{name}: expected a number or a quantity string, got {value!r}")
    # Any real number, numpy scalars such as np.int64 or np.float32 (what indexing an array
    # gives) included: they are not int/float subclasses.
    if isinstance(value, numbers.Real):
        return float(value)
    if not isinstance(value, str):
        raise UnitError(f"{name}: expected a number or a quantity string, got {value!r}")
    registry = ureg
    text = _prepare(value, dimension, g)
    try:
        q: pint.Quantity = registry.Quantity(text)
    except Exception as exc:  # pint raises several unrelated types for bad strings
        raise UnitError(f"{name}: cannot read {value!r} as a quantity ({exc})") from None
    if not isinstance(q, pint.Quantity):
        q = registry.Quantity(q)
    try:
        return float(q.to(target).magnitude)
    except pint.DimensionalityError:
        hint = ""
        if dimension in ("force", "stiffness") and "lb" in value and "lbf" not in value:
            hint = " (a pound of force is written 'lbf')"
        raise UnitError(
            f"{name}: {value!r} has dimension {q.dimensionality}, but a {dimension} "
            f"({target}) is expected{hint}"
        ) from None


def convert(si_value: float, unit: str, dimension: str, g: float = G0) -> float:
    """Express an SI value in another unit.

    Parameters
    ----------
    si_value : float
        The value in the SI unit of ``dimension`` (see :data:`DIMENSIONS`).
    unit : str
        The unit wanted, as :func:`parse` reads it (``"in"``, ``"g"``, ``"lbf"``, ...).
    dimension : str
        One of :data:`DIMENSIONS`; ``unit`` must have it.
    g : float
        m/s² per g, for ``unit`` ``"g"`` in an acceleration.

    Returns
    -------
    float
        The value in ``unit``.

    Raises
    ------
    UnitError
        If ``unit`` cannot be parsed or is not of ``dimension``.

    Examples
    --------
    >>> round(convert(0.3048, "in", "length"), 9)
    12.0
    """
    one = parse(f"1 {unit}", dimension, name=unit, g=g)
    return si_value / one


_HEADER = re.compile(r"^\s*(?P<name>[^(\[]*?)\s*[(\[](?P<unit>[^)\]]+)[)\]]\s*$")


def _header_unit(header: str, path: str, col: int) -> str:
    m = _HEADER.match(header)
    if not m:
        raise ValueError(
            f"{path}: column {col + 1} header {header!r} has no unit; write it as "
            "'name (unit)' or 'name [unit]', e.g. 'time (s)', 'deceleration (g)'"
        )
    return m.group("unit")


def _find_columns(header: list[str], dims: tuple[str, ...], path: str, g: float):
    found: dict[str, tuple[int, float]] = {}
    for j, h in enumerate(header):
        unit = _header_unit(h, path, j)
        for dim in dims:
            if dim in found:
                continue
            try:
                found[dim] = (j, parse(f"1 {unit}", dim, name=f"{path} column {j + 1}", g=g))
                break
            except UnitError:
                continue
    for dim in dims:
        if dim not in found:
            # parse()'s pound-force hint, which the column search above does not pass on.
            hint = ""
            if dim in ("force", "stiffness") and any("lb" in h and "lbf" not in h for h in header):
                hint = "; a pound of force is written 'lbf'"
            raise ValueError(f"{path}: no column has a unit of {dim} (header {header}){hint}")
    return [found[d] for d in dims]


def _trimmed(row: list[str]) -> list[str]:
    """A CSV row without its trailing empty cells (a line ending in a comma)."""
    end = len(row)
    while end and not row[end - 1].strip():
        end -= 1
    return row[:end]


def read_csv(path: str | Path, dims: tuple[str, ...], g: float = G0) -> list[np.ndarray]:
    """Read columns of a CSV file whose header carries units, into SI arrays.

    The first row is a header, each cell ``name (unit)`` or ``name [unit]``; for each
    dimension in ``dims`` the first column whose unit has that dimension is returned.

    Parameters
    ----------
    path : str or Path
        The CSV file (UTF-8).
    dims : tuple of str
        The dimensions wanted, each one of :data:`DIMENSIONS`, in the order returned.
    g : float
        m/s² per g, for a column in g.

    Returns
    -------
    list of numpy.ndarray
        One array per dimension in ``dims``, in its SI unit (see :data:`DIMENSIONS`).

    Raises
    ------
    ValueError
        Naming the file and the row or column: unreadable or empty file, a header without
        units, no column of a wanted dimension, a cell that is not a number, no samples.
        (Checks of the values themselves, NaN or order, are the caller's.)
    """
    path = str(path)
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r)]
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"{path}: not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset {exc.start})"
        ) from None
    if not rows:
        raise ValueError(f"{path}: the file is empty; expected a header row and samples")
    columns = _find_columns(rows[0], dims, path, g)
    width = len(_trimmed(rows[0]))
    out: list[list[float]] = [[] for _ in dims]
    for i, row in enumerate(rows[1:], start=2):
        if len(_trimmed(row)) > width:  # a value the header names no column for
            raise ValueError(
                f"{path}: row {i} has {len(_trimmed(row))} values but the header names "
                f"{width} columns: {row!r}"
            )
        for k, (j, scale) in enumerate(columns):
            try:
                out[k].append(float(row[j]) * scale)
            except (ValueError, IndexError):
                raise ValueError(
                    f"{path}: row {i}, column {j + 1} is not a number: {row!r}"
                ) from None
    if not out[0]:
        raise ValueError(f"{path}: the file has a header but no samples")
    return [np.array(c) for c in out]
