"""The preset design pulses: NACA Report 1332's Table I and the 14 CFR x.562 dynamic tests.

Table I gives, per airplane category and velocity change, a base pulse (a half-sine, or a
trapezoid with a rise time) and a secondary half-sine; the regulations give a minimum peak,
a latest time to peak and a minimum velocity change, which AC 25.562-1B draws as a
triangle.  Each preset is built from the shapes of :mod:`.shapes` and :mod:`.sums`.
"""

from __future__ import annotations

from typing import Any

from ..units import G0, parse
from .base import Pulse
from .shapes import HalfSine, Triangle, trapezoid_of_duration, triangle
from .sums import Composite

__all__ = [
    "CFR_562",
    "DIRECTION_FACTORS",
    "TABLE_I",
    "TABLE_I_COLUMNS",
    "TABLE_I_RISE",
    "cfr_562",
    "table_i",
]

# --------------------------------------------------------------------------- Table I

TABLE_I: dict[tuple[str, int], dict[str, Any]] = {}
"""NACA Report 1332, Table I: longitudinal design pulses, keyed by (category, ΔV in ft/s).

Each entry: primary peak (g), pulse duration (s), rise time (s, or ``None`` for "Sine"),
secondary peak (g) and duration (s), and the second-deceleration primary and secondary
magnitudes (g) for a 180 ft/s landing speed.
"""
TABLE_I_COLUMNS = (50, 80, 130, 180)
"""Table I's columns: the velocity changes (ft/s) it gives pulses for."""
_COLUMNS = list(TABLE_I_COLUMNS)
_ROWS: dict[str, dict[str, list[float | None]]] = {
    "transport": dict(
        primary=[12, 18, 20, 20],
        duration=[0.20, 0.20, 0.25, 0.30],
        rise=[None, 0.08, 0.045, 0.03],
        secondary=[10, 15, 20, 25],
        secondary_duration=[0.02, 0.03, 0.04, 0.03],
        second_primary=[9, 9, 7, 1],
        second_secondary=[8, 7, 7, 1],
    ),
    "cargo": dict(
        primary=[5, 8, 10, 10],
        duration=[0.50, 0.38, 0.40, 0.58],
        rise=[None, 0.10, 0.08, 0.08],
        secondary=[7, 10, 12, 15],
        secondary_duration=[0.06, 0.04, 0.04, 0.03],
        second_primary=[4, 4, 3, 1],
        second_secondary=[6, 5, 4, 1],
    ),
}
for _cat, _vals in _ROWS.items():
    for _i, _dv in enumerate(_COLUMNS):
        TABLE_I[(_cat, _dv)] = {k: v[_i] for k, v in _vals.items()}

DIRECTION_FACTORS = {"longitudinal": 1.0, "lateral": 0.75, "rearward": 0.5, "vertical": 1.0}
"""The report's magnitude factors for other directions, with the same durations."""


def _table_column(delta_v: Any) -> int:
    if isinstance(delta_v, int | float) and not isinstance(delta_v, bool):
        key = float(delta_v)
    else:
        key = parse(delta_v, "velocity", "delta_v") / 0.3048
    for col in _COLUMNS:
        if abs(key - col) <= 0.01 * col:
            return col
    raise ValueError(f"Table I: delta_v must be one of {_COLUMNS} ft/s, got {delta_v!r}")


TABLE_I_RISE = "cycloidal"
"""Rise shape of Table I's trapezoidal base pulses by default.  The table gives rise times
but no shape; the report's design method computes its response ratios (Fig. 11b, and so
Figs. 14-15 and the worked example) "on the assumption that the rise-time portion of the
airplane deceleration pulse has the cycloidal shape shown on the figure", so the preset
rises as the method it serves assumes.  A linear rise reaches the same peak at the same
time with the same velocity change, but its slope jumps at both ends of the rise where the
cycloid's is smooth, and a seat's overshoot answers to that; ``shape="linear"`` asks for
it."""


def table_i(
    category: str = "transport",
    delta_v: Any = 80,
    direction: str = "longitudinal",
    deceleration: str = "first",
    secondary_start: float | None = None,
    shape: str = TABLE_I_RISE,
    g: float = G0,
) -> Composite:
    """A design pulse of NACA Report 1332, Table I.

    Parameters
    ----------
    category : {"transport", "cargo"}
        The airplane category: the row group of the table.
    delta_v : {50, 80, 130, 180} or str
        The column: the approximate airplane velocity change in ft/s ("80 ft/s" also works).
    direction : {"longitudinal", "lateral", "rearward", "vertical"}
        Magnitudes are scaled by 1.0, 0.75, 0.5, 1.0 (the report's text), durations kept.
    deceleration : {"first", "second"}
        ``"second"`` uses the second-deceleration magnitudes (180 ft/s landing speed) with
        the first deceleration's durations and rise times, as the report prescribes.
    secondary_start : float, optional
        Start of the secondary half-sine (s).  Default: centred on the base pulse's peak
        (the middle of its dwell, or of the half-sine), where it adds to the full base
        magnitude; the worst timing for a given seat is found by the optimiser.
    shape : {"cycloidal", "linear", "haversine"}
        Rise shape of trapezoidal base pulses (:data:`TABLE_I_RISE`, the report's: see
        there).
    g : float
        m/s² per g (9.80665; the report's 32 ft/s² is ``units.G_REPORT``).

    Returns
    -------
    Composite
        The base pulse with its secondary half-sine, in m/s² and s, starting at t = 0.

    Notes
    -----
    "Sine" in the rise-time row means the base pulse is a half-sine of the stated duration;
    otherwise a trapezoid with that rise time, an equal decay and the remaining dwell.

    Examples
    --------
    >>> p = table_i("transport", 80)
    >>> print(f"{p.base.peak / 9.80665:.0f} g for {p.duration:.2f} s, ΔV {p.delta_v:.2f} m/s")
    18 g for 0.20 s, ΔV 23.99 m/s
    """
    if category not in ("transport", "cargo"):
        raise ValueError(f"Table I: category must be 'transport' or 'cargo', got {category!r}")
    if direction not in DIRECTION_FACTORS:
        raise ValueError(
            f"Table I: direction must be one of {list(DIRECTION_FACTORS)}, got {direction!r}"
        )
    if deceleration not in ("first", "second"):
        raise ValueError(
            f"Table I: deceleration must be 'first' or 'second', got {deceleration!r}"
        )
    cell = TABLE_I[(category, _table_column(delta_v))]
    first = deceleration == "first"
    a_p = (cell["primary"] if first else cell["second_primary"]) * g
    a_s = (cell["secondary"] if first else cell["second_secondary"]) * g
    if cell["rise"] is None:
        base: Pulse = HalfSine(a_p, cell["duration"])
    else:
        base = trapezoid_of_duration(a_p, cell["rise"], cell["duration"], shape)
    width = cell["secondary_duration"]
    if secondary_start is None:
        secondary_start = 0.5 * cell["duration"] - 0.5 * width
    pulse = Composite(base, (HalfSine(a_s, width, float(secondary_start)),))
    return pulse.scaled(DIRECTION_FACTORS[direction])


# --------------------------------------------------------------------------- 14 CFR x.562

CFR_562: dict[tuple[int, int, str], dict[str, float]] = {
    # §25.562(b)(1): "downward vertical velocity (Δv) of not less than 35 feet per second ...
    # Peak floor deceleration must occur in not more than 0.08 seconds after impact and must
    # reach a minimum of 14g."  (b)(2): "forward longitudinal velocity (Δv) of not less than
    # 44 feet per second ... not more than 0.09 seconds ... minimum of 16g."
    (25, 1, "other"): dict(delta_v_fps=35.0, peak_g=14.0, rise_s=0.08),
    (25, 2, "other"): dict(delta_v_fps=44.0, peak_g=16.0, rise_s=0.09),
    # §23.562(b)(1): 31 ft/s; "first row ... not more than 0.05 seconds ... minimum of 19g.
    # For all other seat/restraint systems ... 0.06 seconds ... minimum of 15g."
    # (b)(2): 42 ft/s; first row 26 g in 0.05 s, other seats 21 g in 0.06 s.
    (23, 1, "first-row"): dict(delta_v_fps=31.0, peak_g=19.0, rise_s=0.05),
    (23, 1, "other"): dict(delta_v_fps=31.0, peak_g=15.0, rise_s=0.06),
    (23, 2, "first-row"): dict(delta_v_fps=42.0, peak_g=26.0, rise_s=0.05),
    (23, 2, "other"): dict(delta_v_fps=42.0, peak_g=21.0, rise_s=0.06),
    # §27.562(b)(1): "downward velocity of not less than 30 feet per second ... not more than
    # 0.031 seconds after impact and must reach a minimum of 30g's."  (b)(2): 42 ft/s forward,
    # 18.4 g in not more than 0.071 s.  §29.562(b) prescribes the same two tests.
    (27, 1, "other"): dict(delta_v_fps=30.0, peak_g=30.0, rise_s=0.031),
    (27, 2, "other"): dict(delta_v_fps=42.0, peak_g=18.4, rise_s=0.071),
    (29, 1, "other"): dict(delta_v_fps=30.0, peak_g=30.0, rise_s=0.031),
    (29, 2, "other"): dict(delta_v_fps=42.0, peak_g=18.4, rise_s=0.071),
}
"""Minimum velocity change (ft/s), minimum peak floor deceleration (g) and the latest time
of that peak (s) of each dynamic test, keyed by (part, test, seat).

Sources: the regulation text of §§25.562(b), 23.562(b)(1) and 27.562(b)(1) (quoted beside
each entry).  §23.562(b)(2) (26 g / 21 g), §27.562(b)(2) (18.4 g, 0.071 s) and §29.562 are
the regulation's values as its text reads, not re-checked against a stored copy here: the
copies we could consult were cut short there (EASA MOC VTOL.2270 repeats 26 g / 21 g).
§23.562 applies to certification bases before Amendment 23-64 (2017), which replaced it by
the performance-based §23.2270.  The test occupant is a 170 lb ATD (49 CFR 572 subpart B).
"""


def cfr_562(part: int = 25, test: int = 2, seat: str = "other", g: float = G0) -> Triangle:
    """Dynamic seat test pulse of 14 CFR part 23/25/27/29, §.562 (b), as AC 25.562-1B's
    ideal triangle: linear rise to the minimum peak at the maximum time to peak, linear
    fall, area equal to the minimum velocity change.

    Parameters
    ----------
    part : {23, 25, 27, 29}
        The airworthiness standard: normal-category airplanes (23), transport airplanes
        (25), normal (27) and transport (29) rotorcraft.
    test : {1, 2}
        1: mostly vertical (downward) test; 2: longitudinal (forward) test.
    seat : {"other", "first-row"}
        Part 23 only: first-row seats have a higher peak.
    g : float
        m/s² per g, for the peak given in g.

    Returns
    -------
    Triangle
        The test pulse (m/s², s): peak and time to peak from :data:`CFR_562`, and a
        duration that gives the minimum velocity change.

    Raises
    ------
    ValueError
        If the part, test and seat name no pulse of :data:`CFR_562`.

    Examples
    --------
    >>> p = cfr_562(25, 2)
    >>> print(f"{p.peak / 9.80665:.0f} g, {p.delta_v / 0.3048:.0f} ft/s, {p.duration:.3f} s")
    16 g, 44 ft/s, 0.171 s
    """
    # A seat the part does not define is an error, never the part's ordinary pulse.
    key = (part, test, seat)
    if key not in CFR_562:
        raise ValueError(
            f"14 CFR {part}.562 test {test} ({seat}): no such pulse; parts are 23, 25, 27, 29, "
            "tests 1 and 2, and seat 'first-row' exists for part 23 only"
        )
    row = CFR_562[key]
    return triangle(row["peak_g"] * g, row["rise_s"], row["delta_v_fps"] * 0.3048)
