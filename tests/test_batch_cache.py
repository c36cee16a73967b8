"""The batch kernel's on-disk cache follows every source it was compiled from.

numba keys a cached function on its own file only: a cached caller keeps running the old
copy of a callee edited in another file.  The test builds that situation in a throw-away
package (a caller in ``b.py`` calling ``f`` of ``a.py``, both ``cache=True``), edits only
``a.py`` (keeping ``b.py``'s file untouched), and checks in fresh processes that
:func:`seatopt.physics.batch._cache.refresh` makes the caller see the edit.  The expected
values are the callee's return values, 1 before the edit and 2 after.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

RUN = textwrap.dedent(
    """
    import sys
    sys.path.insert(0, {root!r})
    from pkg import a, b
    from seatopt.physics.batch import _cache
    stale = _cache.refresh([a, b])
    print(b.g(), stale)
    """
)


def _package(tmp_path: Path, value: int) -> None:
    pkg = tmp_path / "pkg"
    pkg.mkdir(exist_ok=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text(
        f"from numba import njit\n\n@njit(cache=True)\ndef f():\n    return {value}\n"
    )
    if not (pkg / "b.py").exists():
        (pkg / "b.py").write_text(
            "from numba import njit\nfrom .a import f\n\n"
            "@njit(cache=True)\ndef g():\n    return f()\n"
        )


def _run(tmp_path: Path) -> str:
    env = {**os.environ, "NUMBA_CACHE_DIR": ""}
    env.pop("NUMBA_CACHE_DIR")
    out = subprocess.run(
        [sys.executable, "-c", RUN.format(root=str(tmp_path))],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    return out.stdout.strip()


@pytest.mark.filterwarnings("ignore")
def test_an_edited_callee_reaches_its_cached_caller(tmp_path):
    """After ``a.py`` changes, the cached ``g`` in the untouched ``b.py`` returns the new value."""
    _package(tmp_path, 1)
    assert _run(tmp_path) == "1 True"  # first run: no stamp yet, compiled and cached
    assert _run(tmp_path) == "1 False"  # loaded from the cache, nothing stale
    b_file = tmp_path / "pkg" / "b.py"
    stamp = b_file.stat().st_mtime_ns
    _package(tmp_path, 2)
    assert b_file.stat().st_mtime_ns == stamp  # the caller's own file did not change
    assert _run(tmp_path) == "2 True"


def test_sources_follow_relative_imports():
    """The kernel's digest covers the modules whose constants it compiles in (dri's OMEGA)."""
    from seatopt.physics.batch import _cache, _kernel

    names = {p.name for p in _cache.sources([_kernel])}
    assert {"_kernel.py", "_format.py", "_mode.py", "_roots.py", "dri.py"} <= names
