"""Seat force laws: the holding force F of a massless seat on its occupant.

The seat distortion x is the occupant's displacement relative to the floor, positive into
the seat.  With slack s the seat is reached at x = s; u = x − s is the distortion of the seat
structure itself.  Every law is *one-sided*: a seat pushes, it never pulls (F ≥ 0).

Each law is defined once, as a sum of piecewise-linear *terms* of u::

    backbone(u) = Σ c_i · φ_i(u − u_i),   φ ∈ {linear, ramp = max(·, 0), step = [· > 0]}

from which follow, with no second definition, the loading curve, the work integral
∫₀ᵘ backbone, the elastic energy and the plastic dissipation.  Each term is evaluated by a
:mod:`seatopt.physics.backend` back-end: exactly (numpy, CasADi ``fmax``/``if_else``), smoothly
(softplus of width ``smoothing`` in distortion, for the optimiser), or branch-frozen (the
event-driven simulator, which stops at every kink).

Hysteretic laws (:class:`ElasticPlastic`, :class:`Crushable`) remember the largest
distortion reached, u_m.  Loading follows the backbone; unloading and reloading follow the
elastic line of the initial stiffness k through (u_m, backbone(u_m)), leaving a permanent
set u_m − backbone(u_m)/k.  In closed form the spring force is::

    e(u, u_m) = min(backbone(u), backbone(u_m) + k·(u − u_m))      (Fig. 14)

which requires every backbone slope beyond the elastic limit to be at most k (checked).
A virgin seat has u_m = x_d, the design distortion.  Viscous damping (ratio ζ of the initial
stiffness, c = 2ζ√(k m)) acts only in contact: F = [e > 0]·max(0, e + c·ẋ).
"""

from __future__ import annotations

import math
from dataclasses import InitVar, dataclass
from pathlib import Path
from typing import Any, ClassVar

import casadi as ca
import numpy as np

from ._backbone import Term, _Backbone
from .backend import EXACT, is_symbolic
from .statics import elastic_limit, force_deflection, post_elastic_energy
from .units import parse, read_csv

__all__ = [
    "ForceLaw",
    "Elastic",
    "ElasticPlastic",
    "Duplex",
    "Crushable",
    "from_static_test",
    "stiffness_from_frequency",
]

_COMMON = {"slack": "length", "damping_ratio": "dimensionless", "smoothing": "length"}


def _check(value: Any, name: str, what: str, positive: bool = True, finite: bool = True):
    """Validate a numeric parameter (symbolic CasADi parameters are the optimiser's own)."""
    if is_symbolic(value):
        return
    ok = isinstance(value, int | float) and not math.isnan(value)
    ok = ok and (value > 0 if positive else value >= 0)
    ok = ok and (math.isfinite(value) or not finite)
    if not ok:
        sign = "positive" if positive else "non-negative"
        raise ValueError(
            f"{what}: {name} must be {sign}{' and finite' if finite else ''}, got {value!r}"
        )


def _parse_fields(obj: Any, dims: dict[str, str]) -> None:
    """Read quantity strings (``"12 in"``, ``"2400 lbf"``) given for the fields ``dims``.

    Every quantity of the Python API may be an SI number or a string with units
    (:mod:`seatopt.physics.units`); a string in the wrong dimension is refused by name.
    Numbers and CasADi symbols are left untouched.
    """
    for name, dim in dims.items():
        value = getattr(obj, name)
        if isinstance(value, str):
            object.__setattr__(obj, name, parse(value, dim, name))


def stiffness_from_frequency(f_n: Any, mass: Any) -> float:
    """The stiffness of a seat from its natural frequency with its occupant (Eq. 4).

    Parameters
    ----------
    f_n : float or str
        Natural frequency of the seat with its occupant, Hz (or a string with units).
    mass : float or str
        Occupant mass m, kg (or a string with units, ``"200 lb"``).

    Returns
    -------
    float
        k = (2π f_n)² m, N/m.

    Examples
    --------
    >>> round(stiffness_from_frequency("10 Hz", "200 lb"))
    358142
    """
    f = parse(f_n, "frequency", "f_n")
    m = parse(mass, "mass", "mass")
    _check(f, "natural frequency", "stiffness")
    _check(m, "mass", "stiffness")
    return (2.0 * math.pi * f) ** 2 * m


def _resolve_stiffness(
    obj: Any, name: str, natural_frequency: Any, mass: Any, what: str, default: Any = None
) -> None:
    """Set the stiffness field ``name`` from itself or from a natural frequency and a mass.

    The problem file's vocabulary: a stiffness, or a natural frequency f_n of the seat with
    its occupant of mass m, k = (2π f_n)² m (Eq. 4).  Exactly one of the two is given.
    """
    given = getattr(obj, name)
    by_frequency = natural_frequency is not None or mass is not None
    if given is not None and by_frequency:
        raise ValueError(f"{what}: give {name} or natural_frequency with mass, not both")
    if by_frequency:
        if natural_frequency is None or mass is None:
            raise ValueError(f"{what}: natural_frequency and mass are given together")
        given = stiffness_from_frequency(natural_frequency, mass)
    elif given is None:
        given = default
    if given is None:
        raise ValueError(f"{what}: {name} (or natural_frequency with mass) is required")
    object.__setattr__(obj, name, given)


@dataclass(frozen=True)
class ForceLaw(_Backbone):
    """Common part of every seat force law.

    Every law is built by keyword, with the problem file's names: ``stiffness`` (N/m or a
    string with units), or ``natural_frequency`` with the occupant's ``mass`` instead
    (Eq. 4).  The loading curve and its closed forms (``backbone``, ``work``, ``spring``,
    ``stored_energy``, ``plastic_dissipation``, ``post_elastic_energy``) come from
    :class:`seatopt.physics._backbone._Backbone`; this class adds the one-sided contact,
    the damping and the holding force on the occupant.

    Attributes
    ----------
    stiffness : float
        Initial (and unloading) stiffness k, N/m.
    slack : float
        Gap before the occupant reaches the seat structure, m (Fig. 28).
    damping_ratio : float
        Viscous damping ratio ζ of the initial stiffness; c = 2ζ√(k m).
    smoothing : float
        Distortion band δ (m) over which :class:`~seatopt.physics.backend.Smooth` rounds each kink:
        backbone ramps and steps use width δ in u; the hysteretic ``min`` and the one-sided
        contact clip use width k·δ in force.  A softplus of width w exceeds max(z, 0) by
        w·ln(1 + e^(−|z|/w)) ≤ min(w·ln 2, w·e^(−|z|/w)), and the errors of all primitives
        add, so the smooth force differs from the exact one by at most the sum of

        - |Δk|·δ·ln 2 at a backbone kink whose slope changes by Δk, |Δk|·δ·e^(−d/δ) at a
          distance d from it;
        - |J|/2 at a force jump J (the plateau drop F_p − F_d, a logistic blend), and
          |J|·e^(−d/δ) away;
        - k·δ·ln 2 where the unloading ``min`` or the contact clip switches (at u = u_m, at
          the permanent set, at u = 0), and k·δ·e^(−|z|/(k·δ)) where its force argument is
          z: z = k·d at a distance d on an elastic line, but only (k − h)·d near u_m on a
          hardening branch of slope h, where the decay is slower;
        - with damping, c·ẋ/2 at contact, where the exact force jumps by c·ẋ.

        Hence, for a law whose slope changes are all at most k (elastic, elastic–plastic
        without a plateau drop, crushable, duplex with k₂ ≤ 2k₁), without damping and with
        its kinks many δ apart, |smooth − exact| ≤ k·δ·ln 2 everywhere, and it decays like
        k·δ·e^(−d/δ) at a distance d from the nearest kink (e^(−(1 − h/k)·d/δ) near u_m).
    """


    def contact_labels(self, mass: float) -> list[str]:
        """Names of the one-sided contact primitives, in evaluation order.

        Parameters
        ----------
        mass : float
            Occupant mass m, kg (it sets the damping coefficient).

        Returns
        -------
        list of str
            ``["contact"]``, and ``"damper release"`` after it for a damped seat (the
            clip of e + c·ẋ at 0).
        """
        c = self.damping(mass)
        return ["contact", "damper release"] if (is_symbolic(c) or c != 0.0) else ["contact"]

    def damping(self, mass: float) -> float:
        """The viscous coefficient of the seat with its occupant.

        Parameters
        ----------
        mass : float or CasADi expression
            Occupant mass m, kg.

        Returns
        -------
        float or CasADi expression
            c = 2ζ√(k m), N·s/m.
        """
        km = self.stiffness * mass
        # math.sqrt of a CasADi symbol (a symbolic k or m) gives NaN without an error; CasADi's
        # sqrt keeps c an expression of the optimiser's parameters.
        root = ca.sqrt(km) if is_symbolic(km) else math.sqrt(km)
        return 2.0 * self.damping_ratio * root

    def contact_force(self, e, v, c: float, ops=EXACT):
        """The one-sided holding force from the spring force and the distortion rate.

        Parameters
        ----------
        e : float, array or CasADi expression
            Spring force e (:meth:`spring`), N; e ≤ 0 means no contact.
        v : float, array or CasADi expression
            Distortion rate ẋ, m/s.
        c : float or CasADi expression
            Viscous coefficient (:meth:`damping`), N·s/m.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            F = [e > 0]·max(0, e + c·ẋ), N (max(e, 0) without damping): a seat pushes, it
            never pulls.
        """
        width = self.stiffness * self.smoothing
        if is_symbolic(c) or c != 0.0:
            return ops.step(e, width) * ops.ramp(e + c * v, width)
        return ops.ramp(e, width)

    def force(self, x, v=0.0, x_max=None, mass: float = 1.0, ops=EXACT):
        """Holding force F(x, ẋ, history), Eq. 1 generalised.

        Parameters
        ----------
        x : float, array or CasADi expression
            Seat distortion, m (slack included).
        v : float, array or CasADi expression, optional
            Distortion rate ẋ, m/s; default 0.
        x_max : float, array or CasADi expression, optional
            Largest distortion so far, m, slack included (hysteretic laws); default: a
            virgin seat, loading on its backbone.
        mass : float, optional
            Occupant mass, kg, for the damping coefficient; default 1.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            The force of the seat on the occupant, N (≥ 0).

        Examples
        --------
        >>> seat = ElasticPlastic(stiffness=1e5, strength=2000.0)
        >>> [round(float(seat.force(x)), 6) for x in (0.01, 0.05)]  # elastic, then yielded
        [1000.0, 2000.0]
        >>> round(float(seat.force(0.045, x_max=0.05)), 6)  # unloading from x = 5 cm
        1500.0
        """
        u = x - self.slack
        u_max = None if x_max is None else x_max - self.slack
        e = self.spring(u, u_max, ops)
        return self.contact_force(e, v, self.damping(mass), ops)


@dataclass(frozen=True, kw_only=True)
class Elastic(ForceLaw):
    """Linear elastic seat, F = k x (Eq. 1), unbounded.

    Parameters
    ----------
    stiffness : float or str, optional
        Initial (and unloading) stiffness k, N/m.  Give it, or
        ``natural_frequency`` with ``mass``.
    slack : float or str, optional
        Gap s before the occupant reaches the seat structure, m (Fig. 28); default 0.
    damping_ratio : float, optional
        Viscous damping ratio ζ of the initial stiffness, c = 2ζ√(k m), acting in contact
        only; default 0.
    smoothing : float or str, optional
        Distortion band δ over which the optimiser's smooth form rounds each kink, m
        (see :class:`ForceLaw`); default 1e-4 m.
    natural_frequency : float or str, optional
        Natural frequency f_n of the seat with its occupant, Hz: k = (2π f_n)² m (Eq. 4).
    mass : float or str, optional
        Occupant mass m, kg, given with ``natural_frequency`` to set k (not stored).

    Examples
    --------
    >>> Elastic(natural_frequency="10 Hz", mass="200 lb").stiffness  # doctest: +ELLIPSIS
    358...
    """

    stiffness: float = None  # type: ignore[assignment]  # None: from natural_frequency
    slack: float = 0.0
    damping_ratio: float = 0.0
    smoothing: float = 1e-4
    natural_frequency: InitVar[Any] = None
    mass: InitVar[Any] = None

    def __post_init__(self, natural_frequency: Any, mass: Any) -> None:
        _resolve_stiffness(self, "stiffness", natural_frequency, mass, "elastic seat")
        _parse_fields(self, _COMMON | {"stiffness": "stiffness"})
        _check(self.stiffness, "stiffness", "elastic seat")
        _check(self.slack, "slack", "elastic seat", positive=False)
        _check(self.damping_ratio, "damping ratio", "elastic seat", positive=False)
        _check(self.smoothing, "smoothing", "elastic seat")

    def terms(self) -> list[Term]:
        """The backbone's one term: k·u.

        Returns
        -------
        list of tuple
            ``[("linear", k, 0, "")]`` (see :meth:`ForceLaw.terms`).
        """
        return [("linear", self.stiffness, 0.0, "")]


@dataclass(frozen=True, kw_only=True)
class ElasticPlastic(ForceLaw):
    """Elastic to the strength F_d at x_d = F_d/k, then a post-elastic plateau (Fig. 14a).

    Loading: F = k u up to x_d; beyond, F = F_p + h·(u − x_d) (plateau F_p ≤ F_d, optional
    hardening slope h < k) up to the break stroke x_b, where the link breaks (F = 0).
    Unloading is elastic with stiffness k, leaving a permanent set; reloading retraces the
    unloading line, so a second deceleration meets the residual strength.

    Parameters
    ----------
    strength : float or str
        Strength F_d, the force at the elastic limit x_d = F_d/k, N.
    stiffness : float or str, optional
        Initial (and unloading) stiffness k, N/m.  Give it, or
        ``natural_frequency`` with ``mass``.
    slack : float or str, optional
        Gap s before the occupant reaches the seat structure, m (Fig. 28); default 0.
    damping_ratio : float, optional
        Viscous damping ratio ζ of the initial stiffness, c = 2ζ√(k m), acting in contact
        only; default 0.
    smoothing : float or str, optional
        Distortion band δ over which the optimiser's smooth form rounds each kink, m
        (see :class:`ForceLaw`); default 1e-4 m.
    natural_frequency : float or str, optional
        Natural frequency f_n of the seat with its occupant, Hz: k = (2π f_n)² m (Eq. 4).
    mass : float or str, optional
        Occupant mass m, kg, given with ``natural_frequency`` to set k (not stored).
    plateau : float or str, optional
        Post-elastic plateau force F_p ≤ F_d, N; default F_d (no drop at yield).
    hardening : float or str, optional
        Slope h < k of the post-elastic branch, N/m; default 0 (a flat plateau).
    break_stroke : float or str, optional
        Distortion of the structure x_b at which the link breaks (F = 0 from there), m;
        default inf (never).
    """

    strength: float
    stiffness: float = None  # type: ignore[assignment]  # None: from natural_frequency
    plateau: float | None = None
    hardening: float = 0.0
    break_stroke: float = math.inf
    slack: float = 0.0
    damping_ratio: float = 0.0
    smoothing: float = 1e-4
    natural_frequency: InitVar[Any] = None
    mass: InitVar[Any] = None

    hysteretic: ClassVar[bool] = True

    def __post_init__(self, natural_frequency: Any, mass: Any) -> None:
        what = "elastic-plastic seat"
        _resolve_stiffness(self, "stiffness", natural_frequency, mass, what)
        _parse_fields(
            self,
            _COMMON
            | {
                "stiffness": "stiffness",
                "strength": "force",
                "plateau": "force",
                "hardening": "stiffness",
                "break_stroke": "length",
            },
        )
        if self.plateau is None:
            object.__setattr__(self, "plateau", self.strength)
        _check(self.stiffness, "stiffness", what)
        _check(self.strength, "strength", what)
        _check(self.plateau, "plateau force", what, positive=False)
        _check(self.hardening, "hardening", what, positive=False)
        _check(self.break_stroke, "break stroke", what, finite=False)
        _check(self.slack, "slack", what, positive=False)
        _check(self.damping_ratio, "damping ratio", what, positive=False)
        _check(self.smoothing, "smoothing", what)
        plateau = self._plateau_or_strength
        if not is_symbolic(plateau, self.strength) and plateau > self.strength:
            raise ValueError(
                f"{what}: plateau force {plateau:g} N exceeds the strength "
                f"{self.strength:g} N; a rising curve is modelled by 'hardening'"
            )
        if not is_symbolic(self.hardening, self.stiffness) and self.hardening >= self.stiffness:
            raise ValueError(f"{what}: hardening {self.hardening:g} N/m must be below k")
        if (
            not is_symbolic(self.break_stroke, self.strength, self.stiffness)
            and self.break_stroke <= self.elastic_limit
        ):
            raise ValueError(
                f"{what}: break stroke {self.break_stroke:g} m must exceed the design distortion "
                f"x_d = F_d/k = {self.elastic_limit:g} m"
            )
        self._check_hysteretic(what)

    @property
    def elastic_limit(self):
        """Design distortion x_d = F_d/k where yield begins, m."""
        return self.strength / self.stiffness

    @property
    def _plateau_or_strength(self) -> float:
        """Post-elastic plateau force F_p (N): ``plateau``, or the strength F_d if None."""
        return self.strength if self.plateau is None else self.plateau

    def terms(self) -> list[Term]:
        """The backbone's terms: k·u, a ramp of slope h − k at x_d, a step F_p − F_d there.

        Returns
        -------
        list of tuple
            The linear term, the ``"yield"`` ramp and, if the plateau lies below the
            strength, the ``"yield"`` step (see :meth:`ForceLaw.terms`).
        """
        x_d = self.elastic_limit
        out: list[Term] = [
            ("linear", self.stiffness, 0.0, ""),
            ("ramp", self.hardening - self.stiffness, x_d, "yield"),
        ]
        drop = self._plateau_or_strength - self.strength
        if is_symbolic(drop) or drop != 0.0:
            out.append(("step", drop, x_d, "yield"))
        return out


@dataclass(frozen=True, kw_only=True)
class Duplex(ForceLaw):
    """The report's duplex seat (Figs. 16–17): stiff (k₁) up to a preload P, soft (k₂) above.

    Elastic: it unloads along the same curve (an elastic band holds the pedestal halves).

    Parameters
    ----------
    preload : float or str
        Preload P, the force at the knee, N.
    soft_stiffness : float or str
        Stiffness k₂ above the preload, N/m.
    stiffness : float or str, optional
        Stiffness k₁ below the preload, N/m.  Give it, or
        ``natural_frequency`` with ``mass``.
    slack : float or str, optional
        Gap s before the occupant reaches the seat structure, m (Fig. 28); default 0.
    damping_ratio : float, optional
        Viscous damping ratio ζ of the initial stiffness, c = 2ζ√(k m), acting in contact
        only; default 0.
    smoothing : float or str, optional
        Distortion band δ over which the optimiser's smooth form rounds each kink, m
        (see :class:`ForceLaw`); default 1e-4 m.
    natural_frequency : float or str, optional
        Natural frequency f_n of the seat with its occupant, Hz: k = (2π f_n)² m (Eq. 4).
    mass : float or str, optional
        Occupant mass m, kg, given with ``natural_frequency`` to set k (not stored).
    """

    preload: float
    soft_stiffness: float
    stiffness: float = None  # type: ignore[assignment]  # None: from natural_frequency
    slack: float = 0.0
    damping_ratio: float = 0.0
    smoothing: float = 1e-4
    natural_frequency: InitVar[Any] = None
    mass: InitVar[Any] = None

    def __post_init__(self, natural_frequency: Any, mass: Any) -> None:
        what = "duplex seat"
        _resolve_stiffness(self, "stiffness", natural_frequency, mass, what)
        _parse_fields(
            self,
            _COMMON
            | {"stiffness": "stiffness", "preload": "force", "soft_stiffness": "stiffness"},
        )
        _check(self.stiffness, "stiffness k1", what)
        _check(self.preload, "preload", what)
        _check(self.soft_stiffness, "soft stiffness k2", what)
        _check(self.slack, "slack", what, positive=False)
        _check(self.damping_ratio, "damping ratio", what, positive=False)
        _check(self.smoothing, "smoothing", what)

    @property
    def knee(self):
        """Distortion at the preload, P/k₁ (m)."""
        return self.preload / self.stiffness

    def terms(self) -> list[Term]:
        """The backbone's terms: k₁·u and a ramp of slope k₂ − k₁ at the knee P/k₁.

        Returns
        -------
        list of tuple
            The linear term and the ``"preload"`` ramp (see :meth:`ForceLaw.terms`).
        """
        return [
            ("linear", self.stiffness, 0.0, ""),
            ("ramp", self.soft_stiffness - self.stiffness, self.knee, "preload"),
        ]


@dataclass(frozen=True, kw_only=True)
class Crushable(ForceLaw):
    """Vertical crushable energy absorber (Fig. 22a): a constant crush force, then bottoming.

    A stiff elastic onset (stiffness k) up to the crush force F_c, a constant F_c while it
    crushes, and beyond the stroke S (the space below the seat pan) the seat bottoms on the
    floor structure, stiff again (stiffness k).  Unloading is elastic with stiffness k.

    Parameters
    ----------
    crush_force : float or str
        Crush force F_c, the constant force while the absorber crushes, N.
    stroke : float or str, optional
        Stroke S available before bottoming (the space below the seat pan), m; default
        0.2032 m (8 in).
    stiffness : float or str, optional
        Initial (and unloading) stiffness k, N/m; default 1e7 N/m.  Give it, or
        ``natural_frequency`` with ``mass``.
    slack : float or str, optional
        Gap s before the occupant reaches the seat structure, m (Fig. 28); default 0.
    damping_ratio : float, optional
        Viscous damping ratio ζ of the initial stiffness, c = 2ζ√(k m), acting in contact
        only; default 0.
    smoothing : float or str, optional
        Distortion band δ over which the optimiser's smooth form rounds each kink, m
        (see :class:`ForceLaw`); default 1e-5 m.
    natural_frequency : float or str, optional
        Natural frequency f_n of the seat with its occupant, Hz: k = (2π f_n)² m (Eq. 4).
    mass : float or str, optional
        Occupant mass m, kg, given with ``natural_frequency`` to set k (not stored).
    """

    crush_force: float
    stroke: float = 0.2032
    stiffness: float = None  # type: ignore[assignment]  # None: 1e7 N/m, or natural_frequency
    slack: float = 0.0
    damping_ratio: float = 0.0
    smoothing: float = 1e-5
    natural_frequency: InitVar[Any] = None
    mass: InitVar[Any] = None

    hysteretic: ClassVar[bool] = True

    def __post_init__(self, natural_frequency: Any, mass: Any) -> None:
        what = "crushable absorber"
        _resolve_stiffness(self, "stiffness", natural_frequency, mass, what, default=1.0e7)
        _parse_fields(
            self,
            _COMMON | {"crush_force": "force", "stroke": "length", "stiffness": "stiffness"},
        )
        _check(self.crush_force, "crush force", what)
        _check(self.stroke, "stroke", what)
        _check(self.stiffness, "stiffness", what)
        _check(self.slack, "slack", what, positive=False)
        _check(self.damping_ratio, "damping ratio", what, positive=False)
        _check(self.smoothing, "smoothing", what)
        if (
            not is_symbolic(self.stroke, self.crush_force, self.stiffness)
            and self.stroke <= self.elastic_limit
        ):
            raise ValueError(
                f"{what}: stroke {self.stroke:g} m must exceed the elastic onset F_c/k = "
                f"{self.elastic_limit:g} m"
            )
        self._check_hysteretic(what)

    @property
    def elastic_limit(self):
        """End of the elastic onset F_c/k, where crushing begins, m."""
        return self.crush_force / self.stiffness

    @property
    def bottoming_stroke(self):
        """The stroke S, beyond which the seat bottoms on the floor structure, m."""
        return self.stroke

    def terms(self) -> list[Term]:
        """The backbone's terms: k·u, a ramp of slope −k at F_c/k, a ramp of slope k at S.

        Returns
        -------
        list of tuple
            The linear term, the ``"crush"`` ramp and the ``"bottoming"`` ramp (see
            :meth:`ForceLaw.terms`).
        """
        return [
            ("linear", self.stiffness, 0.0, ""),
            ("ramp", -self.stiffness, self.elastic_limit, "crush"),
            ("ramp", self.stiffness, self.stroke, "bottoming"),
        ]


def from_static_test(
    path: str | Path | None = None,
    deflection: Any = None,
    force: Any = None,
    linearity: float = 0.05,
    break_drop: float = 0.5,
) -> ElasticPlastic:
    """An elastic–plastic law from a measured static force–deflection curve.

    The report's premise: static measurements (stiffness, strength, energy absorbed beyond
    the elastic limit) predict dynamic service.

    Parameters
    ----------
    path : str or Path, optional
        CSV file with a length column and a force column, units in the header; or give
        ``deflection`` and ``force`` instead.
    deflection : array_like, optional
        Measured deflections, m (or quantities with units).
    force : array_like, optional
        Measured forces at those deflections, N.
    linearity : float
        The elastic limit is the last sample before the force first falls more than this
        fraction below the initial elastic line k·x.
    break_drop : float
        The breaking point is the first sample after the peak force where the force has
        fallen below this fraction of the peak (or the last sample).

    Returns
    -------
    ElasticPlastic
        k from a least-squares line through the origin over the samples up to half the
        peak force; F_d, x_d at the elastic limit; F_p the mean force between x_d and the
        breaking point (the same post-elastic energy as the curve, Fig. 14); break stroke
        at the breaking point.
    """
    where = str(path) if path is not None else "static test"
    if path is not None:
        deflection, force = read_csv(path, ("length", "force"))
    x, f = force_deflection(deflection, force, where, min_samples=4)
    i_peak = int(np.argmax(f))
    fit = (f <= 0.5 * f[i_peak]) & (np.arange(f.size) <= i_peak) & (x > 0)
    if fit.sum() < 2:
        raise ValueError(f"{where}: too few samples below half the peak force to fit a stiffness")
    k = float(np.sum(x[fit] * f[fit]) / np.sum(x[fit] ** 2))
    x_d = elastic_limit(x, f, linearity, stiffness=k)
    i_d = int(np.searchsorted(x, x_d))
    after = np.flatnonzero((np.arange(f.size) > i_peak) & (f < break_drop * f[i_peak]))
    i_b = int(after[0]) if after.size else f.size - 1
    if i_b <= i_d:
        raise ValueError(f"{where}: the curve breaks before it leaves the elastic line")
    f_d, x_b = float(f[i_d]), float(x[i_b])
    energy = post_elastic_energy(x, f, elastic_limit=x_d, x_max=x_b)
    plateau = min(energy / (x_b - x_d), f_d)
    # k is the fitted stiffness, not F_d/x_d of the last sample within ``linearity`` of the
    # line: on a flat plateau that sample may lie up to 1/(1 − linearity) beyond the true
    # elastic limit.  The fitted k keeps the strength F_d and puts x_d = F_d/k.
    return ElasticPlastic(stiffness=k, strength=f_d, plateau=plateau, break_stroke=x_b)
