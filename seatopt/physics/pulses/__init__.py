"""Crash deceleration pulses: shapes, composites, presets and measured records.

NACA Report 1332 models a crash pulse as a *base pulse* (a half-sine, or a trapezoid with a
rise, a dwell and a decay, Fig. 10) on which shorter *secondary* half-sine pulses are
superimposed at any time.  The pulse interface and its closed forms are in :mod:`.base`;
the half-sine, trapezoid and triangle in :mod:`.shapes`; their sums in :mod:`.sums`;
sampled records in :mod:`.record`; the report's Table I and the 14 CFR x.562 test pulses in
:mod:`.presets`.  All are re-exported here: ``seatopt.pulses.table_i``,
``seatopt.pulses.half_sine``, ...
"""

from .base import Form, Pulse
from .presets import (
    CFR_562,
    DIRECTION_FACTORS,
    TABLE_I,
    TABLE_I_COLUMNS,
    TABLE_I_RISE,
    cfr_562,
    table_i,
)
from .record import Record, check_samples, from_csv
from .shapes import (
    RISE_SHAPES,
    HalfSine,
    Trapezoid,
    Triangle,
    half_sine,
    trapezoid,
    trapezoid_of_duration,
    triangle,
)
from .sums import Composite, Sequence, composite, sequence

__all__ = [
    "CFR_562",
    "DIRECTION_FACTORS",
    "RISE_SHAPES",
    "TABLE_I",
    "TABLE_I_COLUMNS",
    "TABLE_I_RISE",
    "Composite",
    "Form",
    "HalfSine",
    "Pulse",
    "Record",
    "Sequence",
    "Trapezoid",
    "Triangle",
    "cfr_562",
    "check_samples",
    "composite",
    "from_csv",
    "half_sine",
    "sequence",
    "table_i",
    "trapezoid",
    "trapezoid_of_duration",
    "triangle",
]
