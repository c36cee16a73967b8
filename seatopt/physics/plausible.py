"""Physical sense: the range of occupants, pulses and states seatopt accepts.

A value outside these ranges is almost always a slip (a mass in grams, a pulse in m/s²
read as g, a record with its sign flipped) and the simulator would return numbers for it
anyway; it is refused with the rule instead.  The ranges are wide: every aircraft crash
pulse, sled test and occupant from an infant to a loaded cargo pallet lies inside them.
"""

from __future__ import annotations

import math

from .units import G0

__all__ = [
    "MASS_RANGE_KG",
    "MAX_DELTA_V",
    "MAX_PEAK_G",
    "MAX_SEAT",
    "check_mass",
    "check_pulse",
    "check_seat_value",
]

MASS_RANGE_KG = (1.0, 1000.0)
"""The occupant (or item of mass) a seat restrains, kg."""

MAX_DELTA_V = 200.0
"""The largest velocity change of a crash pulse, m/s (390 knots)."""

MAX_PEAK_G = 1000.0
"""The largest floor deceleration of a pulse, in g."""

MAX_SEAT = {"force": 1000.0, "frequency": 1000.0, "length": 10.0}
"""The largest seat parameter of each kind: a force (strength, plateau, preload, crush
force) in g of the occupant, as hard as the hardest pulse (:data:`MAX_PEAK_G`); a natural
frequency in Hz (seats lie at 3-50 Hz, a rigid mount near 100 Hz); a stroke in m."""

_SEAT_UNIT = {"force": "g of the occupant", "frequency": "Hz", "length": "m"}


def check_mass(mass: float, where: str) -> None:
    """Refuse an occupant mass outside :data:`MASS_RANGE_KG`.

    Parameters
    ----------
    mass : float
        The occupant mass (kg).
    where : str
        The key or parameter that gave the mass, prefixed to the error message; an empty
        string gives no prefix.

    Raises
    ------
    ValueError
        If ``mass`` lies outside :data:`MASS_RANGE_KG`; the message also gives it in lb.
    """
    lo, hi = MASS_RANGE_KG
    if not lo <= mass <= hi:
        prefix = f"{where}: " if where else ""
        raise ValueError(
            f"{prefix}occupant mass {mass:g} kg is outside {lo:g}–{hi:g} kg "
            f"({mass / 0.45359237:g} lb): check its unit"
        )


def check_pulse(pulse, where: str, crash: bool = True) -> None:
    """Refuse a pulse whose peak or velocity change is implausible.

    Parameters
    ----------
    pulse : Pulse
        The floor deceleration (a :class:`seatopt.physics.pulses.Pulse`); its ``peak``
        (m/s²) and ``delta_v`` (m/s) are checked.
    where : str
        The key or file that gave the pulse, prefixed to the error message.
    crash : bool
        True for a crash pulse (of a problem file or a record): its velocity change must
        also be positive and at most :data:`MAX_DELTA_V`.  False for a bare simulation,
        which may be driven by a long step (the report's Fig. 28) or by a zero pulse at an
        impact speed ``v0``.

    Raises
    ------
    ValueError
        If the pulse starts before t = 0 (a record with negative sample times), the peak
        or velocity change is not a finite number, the peak exceeds
        :data:`MAX_PEAK_G`, or (with ``crash``) the velocity change exceeds
        :data:`MAX_DELTA_V` or is not positive (decelerations are positive in seatopt: a
        record mostly below zero has its sign flipped).
    """
    peak, dv = pulse.peak, pulse.delta_v
    if not (math.isfinite(peak) and math.isfinite(dv)):
        raise ValueError(f"{where}: the pulse's peak or velocity change is not a number")
    first = min(pulse.corners(), default=0.0)
    if first < 0:
        # Every run starts at t = 0: what a pulse does before it would be dropped unseen.
        raise ValueError(
            f"{where}: the pulse starts at {first:.4g} s, before the run's t = 0: shift its "
            "time so that it starts at 0 or later (a record's pre-trigger samples)"
        )
    if peak / G0 > MAX_PEAK_G:
        raise ValueError(
            f"{where}: pulse peak {peak / G0:.4g} g exceeds {MAX_PEAK_G:g} g: check its unit "
            "(m/s² read as g?)"
        )
    if crash and dv > MAX_DELTA_V:
        raise ValueError(
            f"{where}: pulse velocity change {dv:.4g} m/s exceeds {MAX_DELTA_V:g} m/s: check "
            "its units and duration"
        )
    if crash and dv <= 0:
        raise ValueError(
            f"{where}: pulse velocity change {dv:.4g} m/s is not positive: decelerations are "
            "positive in seatopt (a record mostly below zero has its sign flipped)"
        )


def check_seat_value(kind: str, value: float, mass: float, where: str) -> None:
    """Refuse a seat parameter above :data:`MAX_SEAT` for its kind.

    Parameters
    ----------
    kind : {"force", "frequency", "length"}
        The parameter's kind.
    value : float
        The value, SI (N, Hz, m).
    mass : float
        The occupant mass (kg), the measure of a force in g.
    where : str
        The key that gave the value (and the value as written), prefixed to the message.

    Raises
    ------
    ValueError
        If ``value`` exceeds the kind's limit; the message gives it in the limit's unit.
    """
    shown = value / (G0 * mass) if kind == "force" else value
    if shown > MAX_SEAT[kind]:
        unit = _SEAT_UNIT[kind]
        raise ValueError(
            f"{where}: {shown:.4g} {unit} exceeds {MAX_SEAT[kind]:g} {unit}: check its unit"
        )
