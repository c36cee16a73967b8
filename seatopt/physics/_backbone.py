"""The loading curve of a seat force law, defined once, and everything that follows from it.

A law is a sum of piecewise-linear *terms* of the structure's distortion u (:data:`Term`),
backbone(u) = Σ c_i·φ_i(u − u_i) with φ ∈ {linear, ramp, step}; :class:`_Backbone`
evaluates it in any back-end (:mod:`seatopt.physics.backend`) and derives from the same
terms, with no second definition, the work integral, the hysteretic spring force
(Fig. 14), the stored energy, the plastic dissipation and the post-elastic energy.  It is
the base of :class:`seatopt.physics.seats.ForceLaw`, which adds the one-sided contact, the
damping and the occupant.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, ClassVar

from .backend import EXACT, is_symbolic

Term = tuple[str, Any, Any, str]  # (kind, coefficient, offset u_i, name of the kink)


def _primitive(kind: str, z, ops, width):
    if kind == "linear":
        return z
    if kind == "ramp":
        return ops.ramp(z, width)
    return ops.step(z, width)


def _integral(kind: str, z, ops):
    """∫ φ(z) dz from z = −offset (u = 0) upward, for u ≥ 0 and offsets ≥ 0."""
    if kind == "linear":
        return 0.5 * z * z
    r = ops.ramp(z)
    return 0.5 * r * r if kind == "ramp" else r



class _Backbone:
    """The loading curve of a force law and its closed forms (functions of u alone)."""

    hysteretic: ClassVar[bool] = False
    if TYPE_CHECKING:
        # Every law has these fields (see seatopt.physics.seats.ForceLaw); they are declared
        # by each law so that each may order and default them as the problem file does.
        stiffness: float
        slack: float
        damping_ratio: float
        smoothing: float

    def terms(self) -> list[Term]:
        """The backbone as a sum of piecewise-linear terms of u (each law defines it).

        Returns
        -------
        list of tuple
            ``(kind, c_i, u_i, name)`` for each term c_i·φ(u − u_i) of the backbone, with
            φ = ``"linear"`` (z), ``"ramp"`` (max(z, 0)) or ``"step"`` ([z > 0]); c_i in
            N/m for linear and ramp terms, N for a step; u_i in m; ``name`` labels the
            kink (``""`` for the linear term).
        """
        raise NotImplementedError

    @property
    def elastic_limit(self) -> float:
        """Design distortion x_d where yield begins (m); inf for an elastic law."""
        return math.inf

    @property
    def break_stroke(self) -> float:
        """Distortion of the structure u at which the seat breaks (m); inf if never."""
        return math.inf

    @property
    def bottoming_stroke(self) -> float:
        """Distortion at which the seat bottoms (m); inf if never."""
        return math.inf

    # --- one definition, several evaluations -------------------------------------------

    def backbone(self, u, ops=EXACT):
        """The loading curve: backbone(u) = Σ c_i·φ_i(u − u_i).

        Parameters
        ----------
        u : float, array or CasADi expression
            Distortion of the seat structure u = x − s, m.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            Force on first loading, N; negative for u < 0, meaning "no contact".
        """
        width = self.smoothing
        total = 0.0
        for kind, coef, offset, _ in self.terms():
            total = total + coef * _primitive(kind, u - offset, ops, width)
        return total

    def work(self, u, ops=EXACT):
        """The work of the loading curve, ∫₀ᵘ backbone(s) ds, in closed form.

        Parameters
        ----------
        u : float, array or CasADi expression
            Distortion of the seat structure, m; clipped at 0.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            The area under the loading curve from 0 to u, J.
        """
        u = ops.ramp(u)
        total = 0.0
        for kind, coef, offset, _ in self.terms():
            total = total + coef * _integral(kind, u - offset, ops)
        return total

    def spring(self, u, u_max=None, ops=EXACT):
        """Spring force e(u, u_m) before the one-sided clip (Fig. 14).

        Parameters
        ----------
        u : float, array or CasADi expression
            Distortion of the seat structure u = x − s, m.
        u_max : float, array or CasADi expression, optional
            Largest structural distortion so far u_m, m (hysteretic laws); None: the seat
            is loading for the first time, on its backbone.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            e = min(backbone(u), backbone(u_m) + k·(u − u_m)) for a hysteretic law with a
            memory u_m, else backbone(u), N; negative means no contact.
        """
        bb = self.backbone(u, ops)
        if not self.hysteretic or u_max is None:
            return bb
        k = self.stiffness
        line = self.backbone(u_max, ops) + k * (u - u_max)
        return bb - ops.ramp(bb - line, k * self.smoothing)

    def kink_labels(self) -> list[str]:
        """Names of the backbone's kinks, in the order a back-end meets them.

        Returns
        -------
        list of str
            The name of every ramp and step term (``"yield"``, ``"preload"``, ``"crush"``,
            ``"bottoming"``), as :meth:`terms` lists them; the simulator names its events
            by them.
        """
        return [name for kind, _, _, name in self.terms() if kind != "linear"]

    # --- energies ----------------------------------------------------------------------

    def stored_energy(self, u, u_max=None, ops=EXACT):
        """The recoverable elastic energy of the seat.

        Parameters
        ----------
        u : float, array or CasADi expression
            Distortion of the seat structure u = x − s, m.
        u_max : float, array or CasADi expression, optional
            Largest structural distortion so far u_m, m (hysteretic laws); None: the seat
            is loading for the first time, on its backbone.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            U, J: the work of the loading curve for an elastic law, max(e, 0)²/2k on the
            unloading line of a hysteretic one.
        """
        if not self.hysteretic:
            return self.work(u, ops)
        e = ops.ramp(self.spring(u, u_max, ops))
        return e * e / (2.0 * self.stiffness)

    def plastic_dissipation(self, u_max, ops=EXACT):
        """The energy dissipated by loading to u_m along the backbone.

        Parameters
        ----------
        u_max : float, array or CasADi expression
            Largest structural distortion reached u_m, m.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            D_p = ∫₀^u_m backbone − backbone(u_m)²/2k, J (0 for an elastic law).
        """
        if not self.hysteretic:
            return 0.0 * u_max
        f = self.backbone(u_max, ops)
        return self.work(u_max, ops) - f * f / (2.0 * self.stiffness)

    def post_elastic_energy(self, u_max, ops=EXACT):
        """The energy absorbed beyond the elastic limit, the report's measure (Fig. 14).

        Parameters
        ----------
        u_max : float, array or CasADi expression
            Largest structural distortion reached u_m, m.
        ops : backend, optional
            Back-end of the primitives (:mod:`seatopt.physics.backend`): exact by default,
            ``Smooth()`` for the optimiser, ``Frozen`` for the event-driven simulator.

        Returns
        -------
        float, array or CasADi expression
            Area under the loading curve from the elastic limit x_d up to u_m, J (0 below
            x_d, and for a law without an elastic limit).
        """
        x_d = self.elastic_limit
        if not is_symbolic(x_d) and not math.isfinite(x_d):  # math.isfinite(SX) is False
            return 0.0 * u_max
        return ops.ramp(self.work(u_max, ops) - self.work(x_d, ops))

    @property
    def energy_capacity(self) -> float:
        """Energy the seat absorbs beyond its elastic limit before it breaks (J)."""
        if not math.isfinite(self.break_stroke):
            return math.inf
        return float(self.post_elastic_energy(self.break_stroke))

    def _check_hysteretic(self, what: str) -> None:
        """The min() form of unloading needs backbone slopes ≤ k and backbone ≤ k·u."""
        if any(is_symbolic(c) or is_symbolic(o) for _, c, o, _ in self.terms()):
            return
        k = self.stiffness
        slope = 0.0
        for kind, coef, _, _ in sorted(self.terms(), key=lambda t: t[2]):
            if kind in ("linear", "ramp"):
                slope += coef
            if slope > k * (1 + 1e-12):
                raise ValueError(f"{what}: the loading slope may not exceed the stiffness k")
            if kind == "step" and coef > 0:
                raise ValueError(f"{what}: the force may not jump up beyond the elastic limit")

