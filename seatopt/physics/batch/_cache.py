"""numba's on-disk cache of the batch kernel, kept true to the kernel's sources.

``cache=True`` keys each compiled function on the source file that defines it (its
modification time and size).  A compiled caller holds its own copy of every jitted
function it calls and of the module constants it reads, so a cached ``run_many`` in
``_kernel.py`` would go on running an old ``_mode._solve_mode`` after ``_mode.py`` changed.
:func:`refresh` closes that gap: it digests the sources of the kernel's modules and of the
seatopt modules they import, and where the digest differs from the one stamped beside the
cache, it empties the index of every cached function of those modules, so that the next
call compiles afresh.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import re
import sys
import tempfile
from collections.abc import Iterable
from pathlib import Path
from types import ModuleType
from typing import Any

import numba
from numba.core.dispatcher import Dispatcher

__all__ = ["refresh", "digest", "sources"]

STAMP = "seatopt-kernel-sources.sha256"
"""The file, in each cache folder, holding the digest of the sources last compiled."""


def sources(modules: Iterable[ModuleType]) -> list[Path]:
    """The source files of the modules and of every module of their package they import.

    Parameters
    ----------
    modules : iterable of module
        The modules whose jitted functions are cached.

    Returns
    -------
    list of Path
        Their files and, transitively, the files of the modules they import by a relative
        import (``from ..dri import OMEGA``), sorted.
    """
    found: dict[str, Path] = {}
    todo = [(m.__name__, Path(m.__file__ or "")) for m in modules]
    while todo:
        name, path = todo.pop()
        if name in found or not path.is_file():
            continue
        found[name] = path
        todo.extend(_relative_imports(name, path))
    return sorted(found.values())


_FROM = re.compile(r"^from\s+(\.+)([\w.]*)\s+import\s+(\([^)]*\)|[^\n]*)", re.MULTILINE)
"""A module-level relative import: its dots, its module and the names it imports."""


def _relative_imports(name: str, path: Path) -> list[tuple[str, Path]]:
    """The (name, file) of each module a source imports relatively at module level.

    Read with a regular expression rather than parsed: this runs on every import of the
    batch package, and the modules it names are already imported (``sys.modules``).
    """
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for dots, module, names in _FROM.findall(path.read_text(encoding="utf-8")):
        base = importlib.util.resolve_name(dots + module, package)
        listed = re.sub(r"#[^\n]*", "", names).strip("() \n").split(",")
        for target in [base] + [f"{base}.{n.split()[0]}" for n in listed if n.strip()]:
            file = getattr(sys.modules.get(target), "__file__", None)
            if file is not None and file.endswith(".py"):
                out.append((target, Path(file)))
    return out


def digest(files: Iterable[Path]) -> str:
    """The SHA-256 of the files' contents, with numba's version.

    Parameters
    ----------
    files : iterable of Path
        The source files compiled into the cache.

    Returns
    -------
    str
        The hexadecimal digest.
    """
    h = hashlib.sha256(numba.__version__.encode())
    for path in files:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def refresh(modules: Iterable[ModuleType]) -> bool:
    """Empty the cache of the modules' jitted functions if their sources changed.

    Parameters
    ----------
    modules : iterable of module
        The modules whose ``cache=True`` functions call one another.

    Returns
    -------
    bool
        True if the cache was stale and has been emptied (the next call compiles).
    """
    modules = list(modules)
    # numba's dispatcher keeps its cache as a private attribute: a FunctionCache with
    # cache=True (it has a cache_path), a NullCache otherwise.
    caches: list[Any] = [
        cache
        for m in modules
        for d in vars(m).values()
        if isinstance(d, Dispatcher) and d.py_func.__module__ == m.__name__
        if hasattr(cache := getattr(d, "_cache", None), "cache_path")
    ]
    want = digest(sources(modules))
    folders = {Path(c.cache_path) for c in caches}
    if all(_stamp(folder) == want for folder in folders):
        return False
    for cache in caches:
        try:
            cache.flush()
        except OSError:  # a read-only cache folder: numba compiles in memory there anyway
            continue
    for folder in folders:
        _write_stamp(folder, want)
    return True


def _stamp(folder: Path) -> str | None:
    try:
        return (folder / STAMP).read_text(encoding="ascii").strip()
    except OSError:
        return None


def _write_stamp(folder: Path, value: str) -> None:
    """Write the stamp atomically: processes starting together may race here."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=STAMP, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="ascii") as f:
            f.write(value)
        os.replace(tmp, folder / STAMP)
    except OSError:
        pass  # without a writable folder numba caches nothing, so nothing can go stale
