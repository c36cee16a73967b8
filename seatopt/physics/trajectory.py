"""The result of the exact simulator: the time history of one run and its discrete events.

:class:`Trajectory` holds the state, the forces and the energy balance of one run of
:func:`seatopt.physics.simulate.simulate` on a common time grid, with the run's headline
figures (peak deceleration, largest distortion, break and bottoming); :class:`Event` is
one discrete change of the seat (contact, yield, unloading, break …).  The result is kept
apart from the integration so that plots, the command line and the studies read a run
without the machinery that made it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .pulses import Pulse
from .seats import ForceLaw

__all__ = ["Trajectory", "Event"]


@dataclass(frozen=True)
class Event:
    """A discrete change during a simulation.

    Parameters
    ----------
    t : float
        Time of the change, s.
    kind : str
        What changed: ``"contact"`` or ``"separation"`` (the occupant reaches or leaves the
        seat structure), the name of a backbone kink entered (``"yield"``, ``"preload"``,
        ``"crush"``, ``"bottoming"``; ``"<name> (reversed)"`` when left), ``"unloading"``
        and ``"reloading"`` of a hysteretic seat beyond its elastic limit, ``"damper
        engage"`` / ``"damper release"`` (the damped force's one-sided clip), ``"break"``.
    x : float
        Seat distortion at the change, m (slack included).
    """

    t: float
    kind: str
    x: float


@dataclass
class Trajectory:
    """The result of :func:`seatopt.physics.simulate.simulate`: one run's time history (SI).

    The arrays share one increasing time grid; the energies obey the balance
    W + U₀ = ½mẋ² + U + D_p + D_v (:meth:`energy_residual`).

    Parameters
    ----------
    t : numpy.ndarray
        Time, s.
    floor : numpy.ndarray
        Floor deceleration a(t), m/s².
    occupant : numpy.ndarray
        Occupant deceleration F/m, m/s²: what an accelerometer on the occupant reads (on
        the vertical axis it includes the 1 g of weight).
    x : numpy.ndarray
        Seat distortion, the occupant's displacement relative to the floor, m (slack
        included, positive into the seat).
    v : numpy.ndarray
        Distortion rate ẋ, m/s.
    force : numpy.ndarray
        Holding force F of the seat on the occupant, N.
    work : numpy.ndarray
        Work of the inertial (and weight) load in the floor frame, W = ∫ m(a + g_w) ẋ dt, J.
    kinetic : numpy.ndarray
        Kinetic energy ½mẋ² relative to the floor, J.
    stored : numpy.ndarray
        Recoverable elastic energy U of the seat, J.
    plastic : numpy.ndarray
        Plastic dissipation D_p of a hysteretic seat (0 otherwise), J.
    viscous : numpy.ndarray
        Viscous dissipation D_v, J.
    x_max : numpy.ndarray
        Largest distortion so far, m (slack included).
    events : list of Event
        The discrete changes of the run, in time order.
    peak : float
        Peak occupant deceleration, m/s² (exact: found at dF/dt = 0, not sampled).
    peak_time : float
        Time of the peak, s.
    max_stroke : float
        Largest distortion reached, m (slack included).
    broke : bool
        Whether the seat reached its break stroke (the run ends there).
    bottomed : bool
        Whether the structure's largest distortion went beyond the bottoming stroke.
    post_elastic_energy : float
        Area under the loading curve beyond the elastic limit up to the largest distortion
        of the structure, J (Fig. 14).
    initial_stored : float
        Elastic energy U₀ stored at the start (the static deflection under the weight), J.
    mass : float
        Occupant mass m, kg.
    g : float
        The value of g, m/s², in which :attr:`peak_g` and the CSV's decelerations are given.
    seat : ForceLaw
        The seat simulated.
    pulse : Pulse
        The floor deceleration pulse.
    """

    t: np.ndarray
    floor: np.ndarray
    occupant: np.ndarray
    x: np.ndarray
    v: np.ndarray
    force: np.ndarray
    work: np.ndarray
    kinetic: np.ndarray
    stored: np.ndarray
    plastic: np.ndarray
    viscous: np.ndarray
    x_max: np.ndarray
    events: list[Event]
    peak: float
    peak_time: float
    max_stroke: float
    broke: bool
    bottomed: bool
    post_elastic_energy: float
    initial_stored: float
    mass: float
    g: float
    seat: ForceLaw = field(repr=False)
    pulse: Pulse = field(repr=False)

    @property
    def peak_g(self) -> float:
        """Peak occupant deceleration in g (g = ``self.g``)."""
        return self.peak / self.g

    @property
    def dissipated(self) -> np.ndarray:
        """Plastic plus viscous dissipation, J."""
        return self.plastic + self.viscous

    def energy_residual(self) -> float:
        """How far the run is from the energy balance W + U₀ = KE + U + D_p + D_v.

        Returns
        -------
        float
            max |W + U₀ − (KE + U + D_p + D_v)| over the run, relative to the largest
            energy in it: round-off (about 1e-12) for an exact run.
        """
        lhs = self.work + self.initial_stored
        rhs = self.kinetic + self.stored + self.plastic + self.viscous
        scale = max(np.max(np.abs(lhs)), np.max(np.abs(rhs)), 1e-30)
        return float(np.max(np.abs(lhs - rhs)) / scale)

    def to_csv(self) -> str:
        """The time history as CSV.

        Returns
        -------
        str
            A header row naming each column with its unit, then a row per output time:
            time (s), floor and occupant decelerations (in g of :attr:`g`), distortion (m)
            and its rate (m/s), seat force (N), the work of the floor W + U₀ and the
            kinetic, stored, plastic and viscous energies (J); ten significant digits.
        """
        columns = {
            "time (s)": self.t,
            "floor deceleration (g)": self.floor / self.g,
            "occupant deceleration (g)": self.occupant / self.g,
            "distortion (m)": self.x,
            "distortion rate (m/s)": self.v,
            "seat force (N)": self.force,
            "work of the floor (J)": self.work + self.initial_stored,
            "kinetic energy (J)": self.kinetic,
            "stored energy (J)": self.stored,
            "plastic work (J)": self.plastic,
            "viscous work (J)": self.viscous,
        }
        rows = np.column_stack(list(columns.values()))
        lines = [",".join(columns)]
        lines += [",".join(f"{v:.10g}" for v in row) for row in rows]
        return "\n".join(lines) + "\n"

    def summary(self) -> dict:
        """Headline figures of the run.

        Returns
        -------
        dict
            ``peak_g`` (g), ``peak_time_s``, ``max_stroke_m``, ``post_elastic_energy_J``,
            ``dissipated_J`` (plastic plus viscous, at the end), ``broke``, ``bottomed``,
            ``floor_peak_g`` (the pulse's peak, g) and ``delta_v_m_s`` (its velocity
            change, m/s).
        """
        return {
            "peak_g": self.peak_g,
            "peak_time_s": self.peak_time,
            "max_stroke_m": self.max_stroke,
            "post_elastic_energy_J": self.post_elastic_energy,
            "dissipated_J": float(self.dissipated[-1]),
            "broke": self.broke,
            "bottomed": self.bottomed,
            "floor_peak_g": self.pulse.peak / self.g,
            "delta_v_m_s": self.pulse.delta_v,
        }
