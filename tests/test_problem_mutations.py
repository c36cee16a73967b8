"""Mutated shipped problem files: loading one either works or is refused with a message.

Hypothesis takes a shipped problem file, changes one thing in it (a value replaced by a
number, NaN, infinity, a string with or without units, a list, a table or a boolean; a key
removed; an unknown key added) and loads it as the command line does.  Whatever the
mutation, the answer is a problem (the mutation was harmless) or a ``ValueError`` whose
message names the file: never another exception, which would reach the user as a
traceback.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seatopt.problem import build_pulse, build_seat, build_sizing, is_sizing, load, load_sizing

# Problem and sizing files (the design-chart file has its own reader and tests).
PROBLEMS = sorted(
    p
    for p in (Path(__file__).resolve().parents[1] / "problems").glob("*.toml")
    if not p.name.startswith("design-chart")
)

SCALARS = st.one_of(
    st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.sampled_from(["12 in", "-3 g", "0 Hz", "12 kg", "1e9 m", "nan g", "", "g", "worst"]),
    st.text(max_size=12),
)
VALUES = st.one_of(SCALARS, st.lists(SCALARS, max_size=3), st.just({"min": "1 g"}))


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"


def _toml(data: dict, prefix: str = "") -> str:
    """A minimal TOML writer: scalars and inline values first, then tables, then arrays
    of tables."""
    lines, tables, arrays = [], [], []
    for k, v in data.items():
        key = json.dumps(k)
        if isinstance(v, dict):
            tables.append((key, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((key, v))
        else:
            lines.append(f"{key} = {_toml_value(v)}")
    out = "\n".join(lines) + "\n"
    for key, v in tables:
        name = f"{prefix}{key}"
        out += f"\n[{name}]\n" + _toml(v, f"{name}.")
    for key, items in arrays:
        name = f"{prefix}{key}"
        for item in items:
            out += f"\n[[{name}]]\n" + _toml(item, f"{name}.")
    return out


def _paths(data, at=()):
    """Every key path of a parsed TOML document (into tables and arrays of tables)."""
    for k, v in data.items():
        yield (*at, k)
        if isinstance(v, dict):
            yield from _paths(v, (*at, k))
        elif isinstance(v, list):
            for i, item in enumerate(v):
                if isinstance(item, dict):
                    yield from _paths(item, (*at, k, i))


def _parent(data, path):
    for step in path[:-1]:
        data = data[step]
    return data


@st.composite
def mutated(draw):
    path = draw(st.sampled_from(PROBLEMS))
    data = tomllib.loads(path.read_text())
    where = draw(st.sampled_from(list(_paths(data))))
    parent = _parent(data, where)
    action = draw(st.sampled_from(["replace", "remove", "add"]))
    if action == "replace":
        parent[where[-1]] = draw(VALUES)
    elif action == "remove":
        del parent[where[-1]]
    else:
        parent["colour"] = draw(VALUES)
    return path, data


def _load(path: Path) -> None:
    if is_sizing(path):
        build_sizing(load_sizing(path))
    else:
        problem = load(path)
        build_seat(problem)
        build_pulse(problem)


def test_the_writer_writes_what_tomllib_reads():
    """The test's own TOML writer round-trips every shipped file."""
    for path in PROBLEMS:
        data = tomllib.loads(path.read_text())
        assert tomllib.loads(_toml(data)) == data, path.name


@settings(
    max_examples=400,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(mutated())
def test_a_mutated_problem_file_loads_or_is_refused_by_name(tmp_path, case):
    source, data = case
    target = tmp_path / f"mutated-{source.name}"
    # CSV records and strength families are found beside the problem file
    for extra in source.parent.glob("*.csv"):
        (tmp_path / extra.name).write_bytes(extra.read_bytes())
    target.write_text(_toml(data))
    try:
        _load(target)
    except ValueError as exc:
        assert target.name in str(exc), str(exc)
