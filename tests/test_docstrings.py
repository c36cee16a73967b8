"""Every public object of seatopt documents itself in the numpydoc format.

The public objects of a module are those it names in ``__all__``, or, where it has none,
the functions and classes it defines without a leading underscore; with each class come
its public methods and properties, inherited ones included.  Each is checked by
:func:`numpydoc.validate.validate` for the errors in :data:`CHECKS`: a docstring at all, a
summary, every parameter documented (and none that does not exist), with a description,
and a Returns section where the object returns a value.  The main entry points
(:data:`ENTRY_POINTS`) carry an Examples section too, and every example in the package
runs (:func:`test_examples_run`), so an example cannot go stale.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
from collections.abc import Iterator

import numpydoc.validate as numpydoc_validate
import pytest

import seatopt

# numpydoc's codes (numpydoc.validate.ERROR_MSGS): the content a reader relies on.  The
# layout codes (blank lines, quote placement, capitalisation) are ruff's concern.
CHECKS = {
    "GL08": "no docstring",
    "SS01": "no summary",
    "PR01": "a parameter is not documented",
    "PR02": "a documented parameter does not exist",
    "PR07": "a parameter has no description",
    "RT01": "no Returns section",
    "RT03": "a return value has no description",
}

# The calls a user starts from, each with an Examples section.
ENTRY_POINTS = (
    "seatopt.physics.simulate.simulate",
    "seatopt.physics.batch.simulate",
    "seatopt.physics.batch.worst_case",
    "seatopt.sizing.solve",
    "seatopt.bounds.peak_bound",
    "seatopt.naca1332.formulas.srs",
)


def _modules() -> list[str]:
    """Every public module of the package (none whose dotted name has a ``_`` part)."""
    names = [seatopt.__name__]
    for info in pkgutil.walk_packages(seatopt.__path__, f"{seatopt.__name__}."):
        if not any(part.startswith("_") for part in info.name.split(".")[1:]):
            names.append(info.name)
    return names


def _own(module, value) -> bool:
    return (inspect.isfunction(value) or inspect.isclass(value)) and getattr(
        value, "__module__", ""
    ).startswith(seatopt.__name__)


def _public(module_name: str) -> Iterator[str]:
    """The dotted names of a module's public objects, their public members included."""
    module = importlib.import_module(module_name)
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items() if v is not None and _defined_here(module, v)]
        names = [n for n in names if not n.startswith("_")]
    for name in names:
        value = getattr(module, name)
        if not _own(module, value):
            continue
        qualified = f"{value.__module__}.{value.__qualname__}"
        yield qualified
        if inspect.isclass(value):
            yield from _members(value)


def _members(cls: type) -> Iterator[str]:
    """A class's public methods and properties, those it inherits from seatopt's own
    (private) base classes included, each named where it is defined."""
    seen = set()
    for owner in cls.__mro__:
        if not owner.__module__.startswith(seatopt.__name__):
            continue
        for member, attr in vars(owner).items():
            if member in seen or member.startswith("_"):
                continue
            seen.add(member)
            if inspect.isfunction(attr) or isinstance(attr, property):
                yield f"{owner.__module__}.{owner.__qualname__}.{member}"


def _defined_here(module, value) -> bool:
    return _own(module, value) and value.__module__ == module.__name__


@pytest.mark.parametrize("module_name", _modules())
def test_public_docstrings_follow_numpydoc(module_name):
    """Each public object of the module passes numpydoc's checks in :data:`CHECKS`."""
    problems = []
    for name in _public(module_name):
        for code, message in numpydoc_validate.validate(name)["errors"]:
            if code in CHECKS:
                problems.append(f"{name}: {code} {message}")
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_entry_points_have_examples(name):
    """A user's first call shows how it is made."""
    codes = {code for code, _ in numpydoc_validate.validate(name)["errors"]}
    assert "EX01" not in codes, f"{name} has no Examples section"


def _examples() -> list[doctest.DocTest]:
    """The examples of every module, private ones included: a public function defined in a
    private module (``physics.batch._api.worst_case``) is found only through its own module."""
    finder = doctest.DocTestFinder(exclude_empty=True)
    tests = []
    names = [seatopt.__name__]
    names += [
        m.name
        for m in pkgutil.walk_packages(seatopt.__path__, f"{seatopt.__name__}.")
        if not m.name.endswith(".__main__")  # importing it runs the command
    ]
    for module_name in names:
        module = importlib.import_module(module_name)
        tests.extend(t for t in finder.find(module) if t.examples)
    return tests


@pytest.mark.parametrize("test", _examples(), ids=lambda t: t.name)
def test_examples_run(test):
    """Every example in a docstring gives the output it shows."""
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.failures == 0, f"{test.name}: {runner.failures} example(s) failed"
