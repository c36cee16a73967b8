"""Seeded random sizing problems, written as problem files would be (a dict of the TOML).

Each seed draws: one to three axes; per axis a force law (elastic–plastic, crushable, duplex,
elastic) with any non-empty subset of its parameters free over generous bounds (strength,
natural frequency, plateau, break stroke; duplex preload and soft frequency; crush force and
stroke), the rest fixed inside those bounds; one or two load cases per axis from Table I
(both categories, four columns, the axis's directions, linear or cycloidal rise, first,
second or both decelerations; the secondary fixed or at its worst start) or the 14 CFR
x.562 tests (parts 23, 25, 27, 29); the vertical axis with the occupant's weight and its
20 g tolerance; an objective, the least peak or the least mass under a drawn mass model.
Nothing here is tuned to a solver: the draws are uniform over the stated choices.
"""

from __future__ import annotations

import numpy as np

from seatopt.problem import SizingProblem, build_sizing

LAWS = ("elastic-plastic", "elastic-plastic", "crushable", "duplex", "elastic")
_DIRECTIONS = {"longitudinal": ("longitudinal", "rearward"), "lateral": ("lateral",)}


def _range(rng, lo: tuple[float, float], hi: tuple[float, float], unit: str) -> dict:
    return {"min": f"{rng.uniform(*lo):.4g} {unit}", "max": f"{rng.uniform(*hi):.4g} {unit}"}


def _params(rng, law: str, axis: str) -> dict:
    """Bounds of every parameter of the law, then each kept free or fixed at a draw
    inside its bounds (at least one free)."""
    vertical = axis == "vertical"
    full = {
        "elastic-plastic": {
            "strength": _range(rng, (5, 12), (25, 60), "g"),
            "natural_frequency": _range(rng, (3, 8), (15, 30), "Hz"),
            "plateau": _range(rng, (3, 6), (20, 40), "g"),
            "break_stroke": _range(rng, (4, 8), (10, 20), "in"),
        },
        "crushable": {
            "crush_force": _range(rng, (4, 10), (20, 40), "g"),
            "stroke": _range(rng, (2, 4), (6, 10) if vertical else (10, 14), "in"),
        },
        "duplex": {
            "natural_frequency": _range(rng, (8, 14), (20, 30), "Hz"),
            "preload": _range(rng, (2, 6), (12, 25), "g"),
            "soft_frequency": _range(rng, (1, 2), (4, 8), "Hz"),
        },
        "elastic": {"natural_frequency": _range(rng, (2, 5), (15, 30), "Hz")},
    }[law]
    names = list(full)
    free = [n for n in names if rng.random() < 0.6] or [names[int(rng.integers(len(names)))]]
    out = {}
    for name, bounds in full.items():
        if name in free:
            out[name] = bounds
        else:
            lo, hi = (float(bounds[k].split()[0]) for k in ("min", "max"))
            unit = bounds["min"].split()[1]
            out[name] = f"{rng.uniform(lo, hi):.4g} {unit}"
    if law == "elastic-plastic" and "plateau" not in free:
        # a fixed plateau at or below the least strength the box allows
        strength = full["strength"]["min"] if "strength" in free else out["strength"]
        out["plateau"] = f"{rng.uniform(0.5, 1.0) * float(strength.split()[0]):.4g} g"
    if law == "elastic-plastic" and "break_stroke" not in free and rng.random() < 0.5:
        del out["break_stroke"]  # no break stroke: the seat never breaks
    return out


def _pulse(rng, axis: str) -> tuple[dict, bool]:
    """A pulse table for the axis and whether its secondary may start anywhere."""
    if rng.random() < 0.3:
        if axis == "vertical":
            part, test = int(rng.choice([23, 25, 27, 29])), 1
        else:
            part, test = int(rng.choice([23, 25, 27, 29])), 2
        return {"kind": "cfr_562", "part": part, "test": test}, False
    direction = "vertical" if axis == "vertical" else str(rng.choice(_DIRECTIONS[axis]))
    deceleration = str(rng.choice(["first", "first", "second", "both"]))
    pulse = {
        "kind": "table_i",
        "category": str(rng.choice(["transport", "cargo"])),
        "delta_v": f"{int(rng.choice([50, 80, 130, 180]))} ft/s",
        "direction": direction,
        "deceleration": deceleration,
        "shape": str(rng.choice(["linear", "cycloidal"])),
    }
    if deceleration == "both":
        pulse["gap"] = f"{rng.uniform(0.2, 0.6):.3g} s"
    return pulse, deceleration == "first" and rng.random() < 0.5


def random_problem_dict(seed: int) -> dict:
    """The problem file (as a dict) of ``seed``."""
    rng = np.random.default_rng(seed)
    n_axes = int(rng.choice([1, 1, 1, 1, 2, 3]))
    names = list(rng.permutation(["longitudinal", "lateral", "vertical"])[:n_axes])
    axes, cases = {}, []
    for axis in names:
        law = str(rng.choice(LAWS if axis != "vertical" else ("crushable",) + LAWS))
        axes[axis] = {"law": law, **_params(rng, law, axis)}
        for k in range(int(rng.choice([1, 1, 2]))):
            pulse, worst = _pulse(rng, axis)
            case = {"name": f"{axis} {k + 1}", "axis": axis, "pulse": pulse}
            if worst:
                case["secondary"] = "worst"
            cases.append(case)
    minimize = str(rng.choice(["peak_g", "peak_g", "mass"]))
    problem = {
        "title": f"random problem {seed}",
        "occupant": {"mass": str(rng.choice(["170 lb", "200 lb"]))},
        "axes": axes,
        "load_cases": cases,
        "objective": {"minimize": minimize},
    }
    if minimize == "mass":
        model = {
            "base": f"{rng.uniform(0.5, 5):.3g} kg",
            "per_strength": f"{rng.uniform(0.1, 0.5):.3g} kg/kN",
        }
        if rng.random() < 0.6:
            model["specific_energy"] = f"{rng.uniform(10, 30):.3g} kJ/kg"
        problem["objective"]["mass_model"] = model
    return problem


def random_problem(seed: int):
    """The :class:`seatopt.sizing.Sizing` of ``seed`` (through the problem-file schema)."""
    data = random_problem_dict(seed)
    return build_sizing(SizingProblem.model_validate({**data, "source": f"seed {seed}"}))
