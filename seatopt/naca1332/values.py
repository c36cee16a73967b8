"""The values NACA Report 1332's figures and text are built on, computed exactly.

The report reads most of its numbers off its own charts; this module computes the quantities
behind them, for :mod:`.claims` (the numbers the text states) and :mod:`.figures` (the
figures redrawn) alike:

- the characteristic points of the half-sine response ratio, Fig. 6a
  (:func:`fig6a_bounds`);
- the response of a seat with slack, Fig. 28, in closed form for a step
  (:func:`slack_step_ratio`) and by the exact simulator for any pulse (:func:`slack_ratio`);
- the worked example of Fig. 15: the report's total seat deceleration
  (:func:`primary_secondary_total`), its Eq. 8b energy in ft-lb (:func:`energy_ftlb`), the
  strength–frequency family through its two stated seats (:func:`calibrated_family`) and
  the design chart's configuration (:func:`design_config`).

Units: SI inside, with the report's passenger (200 lb) and its g = 32 ft/s²
(:data:`seatopt.units.G_REPORT`); the report's g's, cps and ft-lb where a name says so.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..physics import pulses, seats
from ..physics.simulate import simulate
from ..physics.units import G_REPORT
from . import design_chart as dc
from . import formulas

__all__ = [
    "G",
    "MASS",
    "FT",
    "INCH",
    "FT_LB",
    "fig6a_bounds",
    "slack_step_ratio",
    "slack_ratio",
    "primary_secondary_total",
    "energy_ftlb",
    "calibrated_family",
    "design_config",
]

G = G_REPORT
"""The report's g, 32 ft/s² (m/s²)."""

MASS = 200 * 0.45359237
"""The report's passenger, 200 lb (kg)."""

FT = 0.3048
"""One foot (m)."""

INCH = 0.0254
"""One inch (m)."""

FT_LB = dc.FT_LB
"""One foot-pound-force (J)."""

_TWO_PI = 2.0 * math.pi


def fig6a_bounds() -> dict[str, float]:
    """Characteristic values of the half-sine response ratio, Fig. 6a.

    Returns
    -------
    dict
        ``lower``: f_n/f_a where A_s/A_a first reaches 1; ``peak`` and ``peak_at``: the
        maximum ratio and where it occurs; ``at_5``: the ratio at f_n/f_a = 5;
        ``max_above_5``: its largest value for f_n/f_a ≥ 5 (the report's "normal" zone).
    """
    ratio = formulas.half_sine_response_ratio
    lower = brentq(lambda r: ratio(r) - 1.0, 0.2, 1.0, xtol=1e-12)
    best = minimize_scalar(
        lambda r: -float(ratio(r)), bounds=(1.0, 2.5), method="bounded", options={"xatol": 1e-9}
    )
    r = np.linspace(5.0, 60.0, 20001)
    return dict(
        lower=float(lower),
        peak=float(-best.fun),
        peak_at=float(best.x),
        at_5=float(ratio(5.0)),
        max_above_5=float(np.max(ratio(r))),
    )


def slack_step_ratio(f_n: Any, slack: float, amplitude: float) -> np.ndarray:
    """Peak ratio of a linear seat with slack s in a step of deceleration A (Fig. 28).

    The occupant crosses the slack with relative velocity v = √(2As) and meets the seat
    spring (ω = 2π f_n) under the constant load A, so y = A/ω²(1 − cos ωt) + (v/ω) sin ωt
    and A_s/A_a = 1 + √(1 + 2ω²s/A).  Without slack it is 2, the step's ratio.

    Parameters
    ----------
    f_n : float or array_like
        Seat natural frequency (Hz).
    slack : float
        Slack s between occupant and seat (m).
    amplitude : float
        Step deceleration A (m/s²).

    Returns
    -------
    ndarray
        A_s,max/A_a,max, shaped like ``f_n`` (a NumPy scalar for a scalar ``f_n``).
    """
    w = _TWO_PI * np.asarray(f_n, dtype=float)
    return 1.0 + np.sqrt(1.0 + 2.0 * w * w * slack / amplitude)


def slack_ratio(f_n: float, slack: float, pulse: pulses.Pulse) -> float:
    """Simulated A_s,max/A_a,max of an elastic seat with slack (exact simulator, Fig. 28).

    Parameters
    ----------
    f_n : float
        Natural frequency of the seat with the report's 200 lb passenger (Hz).
    slack : float
        Slack between occupant and seat (m).
    pulse : Pulse
        Floor deceleration pulse (m/s²); A_a,max is its peak.

    Returns
    -------
    float
        Peak occupant deceleration over the pulse's peak.
    """
    k = seats.stiffness_from_frequency(f_n, MASS)
    tr = simulate(seats.Elastic(stiffness=k, slack=slack), pulse, mass=MASS, g=G)
    return tr.peak / pulse.peak


def primary_secondary_total(f_n: Any, rise: float = 0.06) -> float | np.ndarray:
    """The report's Fig. 15a total seat deceleration: the sum of the two pulses' maxima.

    An 18 g primary with a cycloidal rise (Fig. 11b) plus a 15 g, 0.03 s half-sine
    secondary (Fig. 6a), each the peak response of a linear seat, added as the report's
    design method adds them.

    Parameters
    ----------
    f_n : float or array_like
        Seat natural frequency (Hz).
    rise : float
        Rise time τ of the primary pulse (s).

    Returns
    -------
    float or ndarray
        Total A_s (g), shaped like ``f_n``.
    """
    f = np.asarray(f_n, dtype=float)
    return 18.0 * dc.cycloidal_rise_ratio(rise * f) + 15.0 * formulas.half_sine_response_ratio(
        f / formulas.half_sine_frequency(0.03)
    )


def energy_ftlb(a_sd: float, f_n: float, a_s: float) -> float:
    """Eq. 8b (derived form) for the report's passenger, in ft-lb.

    Parameters
    ----------
    a_sd : float
        Design strength A_s,d (g); the seat's strength F_d is A_s,d × 200 lb × g.
    f_n : float
        Seat natural frequency (Hz).
    a_s : float
        Maximum seat deceleration A_s the seat would reach if it stayed elastic (g).

    Returns
    -------
    float
        Energy to absorb beyond the elastic limit (ft-lb), zero if A_s ≤ A_s,d.
    """
    f_d = a_sd * MASS * G
    return float(formulas.destruction_energy(f_d, f_n, MASS, a_s, a_sd)) / FT_LB


def calibrated_family(
    point: tuple[float, float] = (11.5, 28.0), energy: float = 3000.0, weak: float = 20.0
) -> dict[str, float]:
    """The power-law strength–frequency family through the report's two stated points.

    Fig. 15b's family is "purely hypothetical".  The text gives a 28 g seat at 11½ cps,
    and says a 20 g seat must absorb about 3000 ft-lb.  With the report's own A_s(f_n)
    (Figs. 11b + 6a, summed), the 20 g seat's frequency f₂₀ solves
    E(20 g, f₂₀, A_s(f₂₀)) = 3000 ft-lb (Eq. 8b); the power law
    A_s,d = 28 g·(f_n/11.5)ⁿ through both points has n = ln(28/20)/ln(11.5/f₂₀).

    Parameters
    ----------
    point : tuple of float
        The stated seat the family passes through: (f_n in Hz, A_s,d in g).
    energy : float
        Energy the weaker seat must absorb beyond its elastic limit (ft-lb).
    weak : float
        Design strength of the weaker seat (g).

    Returns
    -------
    dict
        ``f_weak`` (Hz), ``exponent`` n, and for comparison ``const_xd_frequency`` (Hz) and
        ``const_xd_energy`` (ft-lb): the frequency and energy of a 20 g seat in the
        constant-design-distortion family (f_n ∝ √A_s,d, the other natural guess) through
        the 28 g point.
    """
    f0, a0 = point

    def gap(f: float) -> float:
        return energy_ftlb(weak, f, float(primary_secondary_total(f))) - energy

    f_weak = brentq(gap, 2.0, f0, xtol=1e-10)
    f_xd = f0 * math.sqrt(weak / a0)
    return dict(
        f_weak=float(f_weak),
        exponent=math.log(a0 / weak) / math.log(f0 / f_weak),
        const_xd_frequency=f_xd,
        const_xd_energy=energy_ftlb(weak, f_xd, float(primary_secondary_total(f_xd))),
    )


def design_config(exponent: float | None = None, exact: bool = True) -> dc.DesignConfig:
    """The design chart of the report's worked example (Table I transport 80 ft/s, τ = 0.06 s).

    Parameters
    ----------
    exponent : float, optional
        Exponent n of the power-law strength family through 28 g at 11.5 cps; default
        that of :func:`calibrated_family`.
    exact : bool
        Whether the chart also runs the exact time-domain simulations.

    Returns
    -------
    DesignConfig
        The configuration of Fig. 15: 200 lb passenger, g = 32 ft/s², an 18 g primary with
        a 0.06 s cycloidal rise over 0.20 s, a 15 g, 0.03 s secondary, 2–16 cps.
    """
    n = calibrated_family()["exponent"] if exponent is None else exponent
    return dc.from_dict(
        {
            "title": "NACA Report 1332, Fig. 15: transport 80 ft/s pulse, τ = 0.06 s",
            "g": "32 ft/s^2",
            "occupant": {"mass": "200 lb"},
            "primary": {"peak": "18 g", "rise": "0.06 s", "duration": "0.20 s"},
            "secondary": {"peak": "15 g", "duration": "0.03 s"},
            "frequencies": {"min": "2 Hz", "max": "16 Hz", "count": 15},
            "family": {"kind": "power", "strength": "28 g", "frequency": "11.5 Hz", "exponent": n},
            "exact": {"enabled": exact},
        },
        source="naca1332.design_config",
    )
