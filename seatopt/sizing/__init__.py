"""Optimal seat sizing: the problem's model and the solver's pipeline of stages
(screen → basins → local solves → certify, :mod:`seatopt.sizing.pipeline`)."""

from .certify import limit_unit, starts_text, worth_text
from .exact import FEASIBLE
from .model import FAMILIES, Axis, LoadCase, MassModel, Sizing, SizingResult, Var
from .pipeline import solve

__all__ = [
    "Var",
    "Axis",
    "LoadCase",
    "MassModel",
    "Sizing",
    "SizingResult",
    "solve",
    "limit_unit",
    "starts_text",
    "worth_text",
    "FAMILIES",
    "FEASIBLE",
]
