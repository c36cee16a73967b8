"""The file format's building blocks: quantities with units, strict tables, readable errors.

Every file seatopt reads (problem files, design-chart files, a sizing file's ``[robust]``
table) is TOML validated by pydantic with these: a quantity is a number in SI or a string
with units ("200 lb", "28 g", "11.5 Hz"), a table refuses unknown keys, and a validation
error becomes one line per mistake naming the file, the key, the rule and the value as
written (:func:`describe_errors`).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError, ValidationInfo

from .physics.units import G0, UnitError, parse

__all__ = [
    "Accel",
    "ForceOrG",
    "Frequency",
    "Length",
    "Mass",
    "ProblemError",
    "Stiffness",
    "Strict",
    "Time",
    "Velocity",
    "describe_errors",
    "force_or_g",
    "quantity",
    "read_toml",
]


class ProblemError(ValueError):
    """A problem file that cannot be used; the message names the file, the key and the rule."""


def quantity(dimension: str) -> BeforeValidator:
    """A pydantic validator reading a number (SI) or a string with units of ``dimension``.

    An acceleration in g uses the validation context's ``g`` (default 9.80665 m/s²), so a
    file read for strict reproduction of the report can ask for 32 ft/s².

    Parameters
    ----------
    dimension : str
        One of :data:`seatopt.physics.units.DIMENSIONS` (``"length"``, ``"force"``,
        ``"mass_per_force"``, ...): what the field measures.

    Returns
    -------
    pydantic.BeforeValidator
        For ``Annotated[float, quantity(...)]``: gives the value in SI, or a validation
        error saying why the string is not a quantity of that dimension.
    """

    def check(value: Any, info: ValidationInfo) -> float:
        g = (info.context or {}).get("g", G0)
        try:
            return parse(value, dimension, g=g)
        except UnitError as exc:
            raise ValueError(str(exc).split(": ", 1)[-1]) from None

    return BeforeValidator(check)


def force_or_g(value: Any, info: ValidationInfo | None) -> tuple[str, float]:
    """A force, or an acceleration in g to be multiplied by the occupant mass later.

    A seat's strength is often given in g (the report's "20 g seat"): the force is then
    that acceleration times the occupant's mass, which the table holding the value may not
    know, so the kind is kept beside the number.

    Parameters
    ----------
    value : float, int or str
        A number (a force in N) or a string with units: a force (``"4500 lbf"``) or an
        acceleration (``"20 g"``, ``"196 m/s**2"``).
    info : pydantic.ValidationInfo or None
        The validation's context, whose ``g`` (m/s² per g, default 9.80665) converts an
        acceleration in g; None outside a validation.

    Returns
    -------
    tuple of (str, float)
        ``("force", F)`` with F in N, or ``("acceleration", a)`` with a in m/s².

    Raises
    ------
    ValueError
        If the value is neither a force nor an acceleration.
    """
    g = ((info.context if info is not None else None) or {}).get("g", G0)
    if isinstance(value, int | float) and not isinstance(value, bool):
        return ("force", float(value))
    if isinstance(value, str):
        for dim in ("force", "acceleration"):
            try:
                return (dim, parse(value, dim, g=g))
            except UnitError:
                pass
        raise ValueError(
            f"{value!r} is neither a force (N, lbf) nor an acceleration (g, m/s**2, "
            "times the occupant mass)"
        )
    raise ValueError(f"expected a force or an acceleration, got {value!r}")


Length = Annotated[float, quantity("length")]
Time = Annotated[float, quantity("time")]
Mass = Annotated[float, quantity("mass")]
Velocity = Annotated[float, quantity("velocity")]
Accel = Annotated[float, quantity("acceleration")]
Frequency = Annotated[float, quantity("frequency")]
Stiffness = Annotated[float, quantity("stiffness")]
ForceOrG = Annotated[tuple[str, float], BeforeValidator(force_or_g)]


class Strict(BaseModel):
    """A table of a file: unknown keys refused, the validated object frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def read_toml(path: Path) -> dict:
    """A TOML file's content, or an error naming the file.

    Parameters
    ----------
    path : Path
        The file (UTF-8 TOML).

    Returns
    -------
    dict
        The file's tables and values as :mod:`tomllib` reads them, not yet validated.

    Raises
    ------
    ProblemError
        If the file cannot be read, is not UTF-8, is not TOML or nests too deeply.
    """
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ProblemError(f"{path}: cannot read the file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ProblemError(
            f"{path}: not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset {exc.start}); "
            "a problem file is TOML, which is UTF-8"
        ) from None
    except tomllib.TOMLDecodeError as exc:
        raise ProblemError(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ProblemError(f"{path}: nested too deeply to read as TOML") from None


def _dotted(loc: tuple) -> str:
    """A validation error's location as the messages write keys: ``load_cases[0].axis``."""
    key = ""
    for part in loc:
        key += f"[{part}]" if isinstance(part, int) else f".{part}" if key else str(part)
    return key or "(top level)"


def describe_errors(
    source, exc: ValidationError, doc: str = "docs/problem-format.md", data: Any = None
) -> str:
    """One line per validation error: file, dotted key, rule and the value as written.

    A container's own error that only echoes its items' (pydantic reports a tuple with
    a bad item as too short too) is left out: the item's error says what is wrong.

    Parameters
    ----------
    source : str or Path
        The file (or table) validated, which starts each line.
    exc : pydantic.ValidationError
        The errors of the validation.
    doc : str
        The document that lists the format's keys, which an unknown key's line points to.
    data : dict, optional
        The file's content as read; a value is quoted as written there (``"12 kg"``, not
        as converted), or as validated where it is not given.

    Returns
    -------
    str
        The lines, ``<source>: <dotted key>: <rule> (got <value>)``, joined by newlines.
    """
    errors = exc.errors()
    locs = [tuple(e["loc"]) for e in errors]
    lines = []
    for err, loc in zip(errors, locs, strict=True):
        if err["type"] == "too_short" and any(o[: len(loc)] == loc and o != loc for o in locs):
            continue
        key = _dotted(loc)
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = f"unknown key (see {doc})"
        elif _shown(value := _written(data, loc, err.get("input")), msg):
            msg = f"{msg} (got {value!r})"
        lines.append(f"{source}: {key}: {msg}")
    return "\n".join(lines)


def _written(data: Any, loc: tuple, default: Any) -> Any:
    """The value at ``loc`` in the file's content, or ``default`` where it is not there."""
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return default
    return data


def _shown(value: Any, msg: str) -> bool:
    """Whether to quote a scalar input after a message that does not quote it already."""
    scalar = isinstance(value, str | int | float) and not isinstance(value, bool)
    return scalar and repr(value) not in msg
