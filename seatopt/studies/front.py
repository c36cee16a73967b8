"""A Pareto front as data: what it plots, what it sweeps, its points' marks and its files.

:func:`front_spec` checks two quantities of :data:`QUANTITIES` against a sizing problem and
builds the :class:`FrontSpec`: the minimised quantity, the limited one and the ε values of
its limit; :func:`settings` reads the same from a problem file's ``[pareto]`` table and the
command line.  :func:`variant` is the problem of one ε.  A computed front is a
:class:`Front` (its points in ε order, with the run's facts), written by
:func:`write_outputs` as JSON, CSV and PNG.  How the points are solved is
:mod:`seatopt.studies.pareto`'s business, how they are drawn :mod:`seatopt.studies.front_chart`'s;
this module holds what both share, so that neither imports the other.

Marks
-----
No point is dropped.  Each carries a ``mark`` (:func:`mark_points`):

- ``front``: verified by the exact simulator and not dominated;
- ``dominated``: verified, but another verified point is no worse in both coordinates and
  better in one (comparisons with a tolerance of 0.1 % of the front's span in each
  coordinate, so that round-off does not make a point dominate its twin);
- ``unverified``, ``infeasible``, ``failed``: the solver's own status (see
  :mod:`seatopt.sizing`); such a point keeps its design and exact figures when it has them;
- ``error``: the solve raised; the error text is kept.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..physics.units import UnitError, parse
from ..problem import ProblemError, SizingProblem
from ..sizing import Sizing

__all__ = [
    "QUANTITIES",
    "FrontSpec",
    "Front",
    "split_quantity",
    "front_spec",
    "variant",
    "json_ready",
    "mark_points",
    "display",
    "write_outputs",
    "settings",
    "MAX_POINTS",
]


QUANTITIES: dict[str, tuple[str, str]] = {
    "peak_g": ("peak occupant deceleration", "g"),
    "stroke": ("largest seat distortion", "m"),
    "mass": ("seat mass", "kg"),
}
"""The quantities a front can plot: name → (description, SI unit as stored)."""

_DOMINANCE_TOL = 1e-3  # of the front's span in each coordinate


# --------------------------------------------------------------------------- the front's spec


@dataclass(frozen=True)
class FrontSpec:
    """What a front sweeps: plotted quantities, the minimised one and the limited one.

    Parameters
    ----------
    x, y : str
        The plotted quantities as given (``"stroke"``, ``"peak_g"``, ``"stroke:vertical"``).
    objective : str
        The minimised quantity, ``"peak_g"`` or ``"mass"``.
    swept : str
        The limited quantity, ``"stroke"`` or ``"peak_g"``.
    axes : tuple of str
        The axes whose limit is ε (one for a stroke; one or all for a peak).
    limits : tuple of float
        The values of ε, SI (m or m/s²), increasing.
    """

    x: str
    y: str
    objective: str
    swept: str
    axes: tuple[str, ...]
    limits: tuple[float, ...]

    @property
    def swept_name(self) -> str:
        """The plotted name (``x`` or ``y``) of the limited quantity."""
        return self.x if split_quantity(self.x)[0] == self.swept else self.y

    def key(self, i: int) -> str:
        """A checkpoint key naming the front and one of its points.

        Parameters
        ----------
        i : int
            The point's index in :attr:`limits`.

        Returns
        -------
        str
            ``"x|y|ε"`` (ε to 12 significant digits, SI): the same from run to run, so
            that a resumed sweep finds the point again.
        """
        return f"{self.x}|{self.y}|{self.limits[i]:.12g}"


def split_quantity(name: str) -> tuple[str, str | None]:
    """Split a plotted quantity's name into the quantity and the axis it names.

    Parameters
    ----------
    name : str
        A quantity of :data:`QUANTITIES`, optionally with an axis: ``"peak_g"``,
        ``"stroke:vertical"``.

    Returns
    -------
    tuple of (str, str or None)
        The quantity (``"stroke"``) and the axis (``"vertical"``), None without one.
        Nothing is checked (:func:`front_spec` checks).

    Examples
    --------
    >>> split_quantity("stroke:vertical")
    ('stroke', 'vertical')
    >>> split_quantity("mass")
    ('mass', None)
    """
    base, _, axis = name.partition(":")
    return base, (axis or None)


def _check_quantity(sizing: Sizing, name: str, flag: str) -> tuple[str, str | None]:
    base, axis = split_quantity(name)
    if base not in QUANTITIES:
        raise ValueError(
            f"{flag}: {name!r} is not a quantity of a front; use one of {list(QUANTITIES)}"
            " (stroke and peak_g may name an axis, e.g. stroke:vertical)"
        )
    names = [a.name for a in sizing.axes]
    if axis is not None and (base == "mass" or axis not in names):
        raise ValueError(
            f"{flag}: {name!r}: the axis must be one of the problem's axes {names}"
            + (" (mass is the whole seat's, it names no axis)" if base == "mass" else "")
        )
    return base, axis


def front_spec(
    sizing: Sizing,
    x: str,
    y: str,
    points: int,
    lo: float | None = None,
    hi: float | None = None,
) -> FrontSpec:
    """Check a front's quantities and build the list of ε values.

    Parameters
    ----------
    sizing : Sizing
        The problem (its limits give the default range).
    x, y : str
        Two different quantities of :data:`QUANTITIES`, one of them ``peak_g`` or ``mass``.
    points : int
        Number of ε values (≥ 2).
    lo, hi : float, optional
        The range of ε, SI.  Default: 0.5–1.5 times the axis's stroke limit for a stroke,
        0.75–1.5 times the smallest peak limit of the swept axes for a peak.

    Returns
    -------
    FrontSpec
        The quantities as given, the minimised and the limited one, the axes whose limit
        is swept, and ``points`` values of ε evenly spaced over the range.

    Raises
    ------
    ValueError
        Naming the flag and the rule broken.
    """
    qx, ax_x = _check_quantity(sizing, x, "--x")
    qy, ax_y = _check_quantity(sizing, y, "--y")
    pair = {qx, qy}
    if len(pair) != 2:
        raise ValueError(f"--x/--y: a front needs two different quantities, got {x!r} twice")
    if not (isinstance(points, int) and points >= 2):
        raise ValueError(f"--points: a front needs at least 2 points, got {points!r}")
    objective = "peak_g" if pair == {"stroke", "peak_g"} else "mass"
    if objective == "mass" and not sizing.mass_model.priced:
        raise ValueError(
            "--x/--y: a front of mass needs the problem's [objective.mass_model] (base, "
            "per_strength, specific_energy or per_stiffness); without one every seat weighs 0 kg"
        )
    swept = ({"stroke", "peak_g", "mass"} & pair - {objective}).pop()
    swept_axis = ax_x if qx == swept else ax_y
    if objective == "peak_g" and (ax_x if qx == "peak_g" else ax_y) is not None:
        raise ValueError(
            "--x/--y: a minimised peak is the worst over all load cases; write peak_g "
            "without an axis"
        )
    names = tuple(a.name for a in sizing.axes)
    axes: tuple[str, ...]
    if swept_axis is not None:
        axes = (swept_axis,)
    elif swept == "peak_g":
        axes = names
    elif len(names) == 1:
        axes = names
    else:
        raise ValueError(
            f"--x/--y: the problem has axes {list(names)}; name the stroke's axis, "
            "e.g. stroke:vertical"
        )
    lo, hi = _default_range(sizing, swept, axes, lo, hi)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"--range: need 0 < low < high, got {lo:g} and {hi:g} (SI)")
    limits = tuple(float(v) for v in np.linspace(lo, hi, points))
    return FrontSpec(x, y, objective, swept, axes, limits)


def _default_range(sizing: Sizing, swept: str, axes, lo, hi) -> tuple[float, float]:
    if lo is not None and hi is not None:
        return float(lo), float(hi)
    chosen = [sizing.axis(a) for a in axes]
    if swept == "stroke":
        ref = chosen[0].stroke_limit
        return (0.5 * ref if lo is None else lo), (1.5 * ref if hi is None else hi)
    peaks = [a.peak_limit for a in chosen if a.peak_limit is not None]
    if not peaks:
        raise ValueError(
            "--range: the problem sets no peak limit to take a default range from; "
            'give one, e.g. --range "15 g" "30 g"'
        )
    ref = min(peaks)
    return (0.75 * ref if lo is None else lo), (1.5 * ref if hi is None else hi)


def variant(sizing: Sizing, spec: FrontSpec, eps: float | None) -> Sizing:
    """The problem of one point: the objective and ε set, a minimised peak's limit lifted.

    Parameters
    ----------
    sizing : Sizing
        The front's problem, as the file gives it.
    spec : FrontSpec
        The front (its objective, swept quantity and axes).
    eps : float or None
        The point's limit ε, SI (m for a stroke, m/s² for a peak), set on every axis of
        ``spec.axes``.  None keeps the file's own limits and changes the objective only
        (for the shipped optimum use the problem itself).

    Returns
    -------
    Sizing
        A :func:`dataclasses.replace` of ``sizing``: the front's objective, ε as the swept
        axes' limit and, where the peak is minimised, every peak limit lifted.
    """
    axes = []
    for a in sizing.axes:
        changes: dict[str, Any] = {}
        if spec.objective == "peak_g":
            changes["peak_limit"] = None
        if eps is not None and a.name in spec.axes:
            changes["stroke_limit" if spec.swept == "stroke" else "peak_limit"] = eps
        axes.append(dataclasses.replace(a, **changes))
    return dataclasses.replace(sizing, axes=tuple(axes), objective=spec.objective)


# --------------------------------------------------------------------------- the computed front


def json_ready(value: Any) -> Any:
    """A copy of a result that :func:`json.dumps` can write.

    Parameters
    ----------
    value : object
        A number, string, numpy scalar or array, or dicts, lists and tuples of them.

    Returns
    -------
    object
        The same structure with numpy scalars as Python numbers, arrays and tuples as
        lists and dict keys as strings.

    Examples
    --------
    >>> import numpy as np
    >>> json_ready({1: (np.float64(0.5), np.arange(2))})
    {'1': [0.5, [0, 1]]}
    """
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def mark_points(points: list[dict]) -> None:
    """Set each point's ``mark``: front, dominated, or its status (see the module text).

    Dominance is among verified points with both coordinates: p is dominated if some q is
    no worse in both (q ≤ p + tol) and better in one (q < p − tol), tol being 0.1 % of the
    verified points' span in that coordinate.

    Parameters
    ----------
    points : list of dict
        The front's points (:attr:`Front.points`), each with ``status``, ``x`` and ``y``;
        their ``mark`` is set in place.
    """
    ok = [p for p in points if p["status"] == "optimal" and p["x"] is not None]
    for p in points:
        p["mark"] = p["status"]
    if not ok:
        return
    xs, ys = np.array([p["x"] for p in ok]), np.array([p["y"] for p in ok])
    tx = _DOMINANCE_TOL * max(float(np.ptp(xs)), 1e-12 * max(1.0, float(np.max(np.abs(xs)))))
    ty = _DOMINANCE_TOL * max(float(np.ptp(ys)), 1e-12 * max(1.0, float(np.max(np.abs(ys)))))
    for p in ok:
        no_worse = (xs <= p["x"] + tx) & (ys <= p["y"] + ty)
        better = (xs < p["x"] - tx) | (ys < p["y"] - ty)
        p["mark"] = "dominated" if np.any(no_worse & better) else "front"


@dataclass
class Front:
    """A computed front (see :mod:`seatopt.studies.pareto` for how it is solved).

    Parameters
    ----------
    spec : FrontSpec
        What the front plots and sweeps.
    points : list of dict
        One per ε, in ε order: ``index``, ``limit`` (ε, SI), ``status``, ``verified``,
        ``x``, ``y`` (SI, exact figures; None without a design), ``mark``,
        ``warm_start_from`` (the index of the neighbour it started from, or None), and
        ``record`` (the solve's result) or ``error`` (its text); where further solves
        were made, their notes ``seed``, ``check`` and ``repair`` (from where, objective,
        kept), and ``solved_cold`` once a cold solve of the point is done.  Points not
        computed (an interrupted run) are absent.
    optimum : dict or None
        The unmodified problem's optimum as a point (``index`` None), if asked for.
    title, source : str
        The problem's title and the path of its file.
    interrupted : bool
        Ctrl-C, or a worker process that died, stopped the sweep; the points done are
        kept.
    stopped : str
        Why, when a worker process died (empty otherwise).
    wall_s : float
        Wall-clock time of the sweep (s).
    workers : str
        Where it ran: the executor's ``repr`` (``"Executor(2 processes)"``).
    resumed : int
        Points taken from a checkpoint.
    warm, checked : bool
        Whether the points were warm-started from neighbours, and whether those were
        also solved from cold (see :func:`seatopt.studies.pareto.pareto`).
    """

    spec: FrontSpec
    points: list[dict] = field(default_factory=list)
    optimum: dict | None = None
    title: str = ""
    source: str = ""
    interrupted: bool = False
    stopped: str = ""
    wall_s: float = 0.0
    workers: str = ""
    resumed: int = 0
    warm: bool = True
    checked: bool = True

    def to_json(self) -> dict:
        """The front as the data of ``pareto.json``.

        Returns
        -------
        dict
            JSON-ready: ``problem``, ``title``, ``spec`` (with the units of x, y and the
            limits), ``complete``, the run's facts, ``counts`` of the marks, ``optimum``
            and ``points`` (with their designs), in SI.
        """
        spec = dataclasses.asdict(self.spec)
        spec["units"] = {
            "x": QUANTITIES[split_quantity(self.spec.x)[0]][1],
            "y": QUANTITIES[split_quantity(self.spec.y)[0]][1],
            "limits": "m" if self.spec.swept == "stroke" else "m/s^2",
        }
        return json_ready(
            {
                "problem": self.source,
                "title": self.title,
                "spec": spec,
                "complete": not self.interrupted and len(self.points) == len(self.spec.limits),
                "interrupted": self.interrupted,
                "stopped": self.stopped,
                "wall_s": self.wall_s,
                "workers": self.workers,
                "resumed": self.resumed,
                "warm": self.warm,
                "checked": self.checked,
                "counts": self.counts(),
                "optimum": self.optimum,
                "points": self.points,
            }
        )

    def counts(self) -> dict[str, int]:
        """How many points carry each mark.

        Returns
        -------
        dict of str to int
            Mark (``"front"``, ``"dominated"``, a status) → number of points, in the
            order the marks first occur.
        """
        out: dict[str, int] = {}
        for p in self.points:
            out[p["mark"]] = out.get(p["mark"], 0) + 1
        return out

    def to_csv(self) -> str:
        """The front as the table of ``pareto.csv``.

        Returns
        -------
        str
            A header, then one row per point: index, ε, x and y, mark, status, verified,
            the neighbour it started from, solve time and every design parameter.  All in
            SI, each column's unit in its name (``limit_stroke_m``, ``vertical.strength_N``);
            numbers to 9 significant digits, empty where there is none.
        """
        params = sorted(
            {
                (axis, k)
                for p in self.points
                for axis, d in (p.get("record") or {}).get("design", {}).items()
                for k in d
            }
        )
        ux = QUANTITIES[split_quantity(self.spec.x)[0]][1]
        uy = QUANTITIES[split_quantity(self.spec.y)[0]][1]
        ul = "m" if self.spec.swept == "stroke" else "m_s2"
        head = [
            "index",
            f"limit_{self.spec.swept}_{ul}",
            f"x_{self.spec.x}_{ux}",
            f"y_{self.spec.y}_{uy}",
            "mark",
            "status",
            "verified",
            "warm_start_from",
            "solve_time_s",
        ] + [f"{axis}.{k}_{_PARAM_UNITS.get(k, 'SI')}" for axis, k in params]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(head)
        for p in self.points:
            rec = p.get("record") or {}
            design = rec.get("design") or {}
            w.writerow(
                [
                    p["index"],
                    _num(p["limit"]),
                    _num(p["x"]),
                    _num(p["y"]),
                    p["mark"],
                    p["status"],
                    p["verified"],
                    "" if p["warm_start_from"] is None else p["warm_start_from"],
                    _num(rec.get("solve_time_s")),
                ]
                + [_num(design.get(axis, {}).get(k)) for axis, k in params]
            )
        return buf.getvalue()


_PARAM_UNITS = {
    "strength": "N",
    "plateau": "N",
    "preload": "N",
    "crush_force": "N",
    "natural_frequency": "Hz",
    "soft_frequency": "Hz",
    "break_stroke": "m",
    "stroke": "m",
    "stiffness": "N_m",
}


def _num(v) -> str:
    return "" if v is None else f"{v:.9g}"


def display(name: str, values: Any) -> np.ndarray:
    """SI values of a quantity in the unit of the front's chart and table.

    Parameters
    ----------
    name : str
        A quantity of :data:`QUANTITIES`, optionally with an axis (``"stroke:vertical"``).
    values : float or array_like
        Values in SI (m, g, kg).

    Returns
    -------
    numpy.ndarray
        The values in mm (stroke), g or kg.
    """
    base = split_quantity(name)[0]
    v = np.asarray(values, dtype=float)
    return v * 1e3 if base == "stroke" else v


# --------------------------------------------------------------------------- files and settings


def write_outputs(
    front: Front, out: Path, fig=None, stem: str = "pareto", provenance: dict | None = None
) -> list[Path]:
    """Write a front's files atomically (:func:`seatopt.files.write_atomic`) into a folder.

    Parameters
    ----------
    front : Front
        The computed front.
    out : pathlib.Path
        The folder, made if need be.
    fig : matplotlib.figure.Figure, optional
        Its chart (:func:`seatopt.studies.front_chart.figure`), saved as a PNG at 110 dpi;
        none without it.
    stem : str
        The files' name without suffix.
    provenance : dict, optional
        Stored under ``provenance`` in the JSON file (the run's versions and options).

    Returns
    -------
    list of pathlib.Path
        ``<stem>.json`` (:meth:`Front.to_json`), ``<stem>.csv`` (:meth:`Front.to_csv`) and,
        with ``fig``, ``<stem>.png``.
    """
    from ..files import write_atomic

    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{stem}.json", out / f"{stem}.csv"]
    summary = front.to_json() | ({} if provenance is None else {"provenance": provenance})
    write_atomic(paths[0], json.dumps(summary, indent=2))
    write_atomic(paths[1], front.to_csv())
    if fig is not None:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
        paths.append(out / f"{stem}.png")
        write_atomic(paths[2], buf.getvalue())
    return paths


def _table_settings(problem: SizingProblem) -> dict:
    """The sizing file's ``[pareto]`` table, checked: x, y, points, range."""
    table = dict(problem.pareto or {})
    unknown = set(table) - {"x", "y", "points", "range"}
    if unknown:
        raise ProblemError(
            f"{problem.source}: pareto.{sorted(unknown)[0]}: unknown key (the [pareto] table "
            "takes x, y, points, range; see docs/reports.md)"
        )
    for key in ("x", "y"):
        if key in table and not isinstance(table[key], str):
            raise ProblemError(f"{problem.source}: pareto.{key}: must be a quantity name")
    if "points" in table and not (isinstance(table["points"], int) and table["points"] >= 2):
        raise ProblemError(f"{problem.source}: pareto.points: must be a whole number ≥ 2")
    if "range" in table and not (isinstance(table["range"], list) and len(table["range"]) == 2):
        raise ProblemError(
            f'{problem.source}: pareto.range: must be [low, high], e.g. ["4 in", "18 in"]'
        )
    return table


def settings(
    problem: SizingProblem,
    sizing: Sizing,
    x: str | None = None,
    y: str | None = None,
    points: int | None = None,
    lim: Sequence[Any] | None = None,
) -> FrontSpec:
    """The front a problem asks for: command-line values over its ``[pareto]`` table over
    the defaults.

    Parameters
    ----------
    problem : SizingProblem
        The problem file as read (its ``[pareto]`` table is checked here).
    sizing : Sizing
        The problem built from it (:func:`seatopt.problem.build_sizing`).
    x, y : str, optional
        The plotted quantities (``--x``, ``--y``).  Default: the table's, else x the stroke
        (of the first load case's axis where there are several) and y the problem's
        objective.
    points : int, optional
        Number of points (``--points``).  Default: the table's, else 12.
    lim : sequence of two str or float, optional
        The range of the limit (``--range``), quantities with units (``"4 in"``) or SI
        numbers.  Default: the table's ``range``, else that of :func:`front_spec`.

    Returns
    -------
    FrontSpec
        The checked front (:func:`front_spec`).

    Raises
    ------
    seatopt.problem.ProblemError
        Naming the problem file and the quantity or table key at fault.
    """
    table = _table_settings(problem)
    # Several axes: the stroke of the first load case's axis.
    first = "stroke" if len(sizing.axes) == 1 else f"stroke:{sizing.load_cases[0].axis}"
    x = x or table.get("x", first)
    y = y or table.get("y", sizing.objective)
    n = points or table.get("points", 12)
    raw = lim or table.get("range")
    where = "--range" if lim else f"{problem.source}: pareto.range"
    try:
        probe = front_spec(sizing, x, y, 2, 1.0, 2.0)  # which quantity is limited
        dim = "length" if probe.swept == "stroke" else "acceleration"
        lo = hi = None
        if raw is not None:
            lo, hi = (parse(v, dim, f"{where}[{k}]") for k, v in enumerate(raw))
        return front_spec(sizing, x, y, n, lo, hi)
    except (ValueError, UnitError) as exc:
        raise ProblemError(f"{problem.source}: {exc}") from None


MAX_POINTS = 200
"""The most points a front is asked for: each is a verified solve of seconds."""
