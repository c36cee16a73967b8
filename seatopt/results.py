"""The JSON record of a sizing result: what ``result.json``, ``seatopt solve --json`` and a
Pareto point keep of a :class:`~seatopt.sizing.SizingResult`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["RESULT_KEYS", "result_json"]

RESULT_KEYS = (
    "status",
    "objective",
    "design",
    "load_cases",
    "verified",
    "solve_time_s",
    "nlp",
    "active",
    "diagnosis",
    "message",
    "violation",
    "better",
    "certificate",
)
"""The fields of a result that its record keeps, in the order they are written."""


def result_json(result: Mapping[str, Any]) -> dict[str, Any]:
    """The fields of a sizing result that its JSON record keeps.

    Parameters
    ----------
    result : seatopt.sizing.SizingResult or mapping
        The answer of :func:`seatopt.sizing.solve` (a dict subclass).

    Returns
    -------
    dict
        One entry per name of :data:`RESULT_KEYS`, None where the result has no such
        field; values as the result holds them (NumPy numbers are not converted).
    """
    return {k: result.get(k) for k in RESULT_KEYS}
