"""What a run was: the record every output file carries, and the study a checkpoint keeps.

A result read months later must say what produced it: the seatopt version, the problem
file (its path and the SHA-256 of its bytes, so an edited file is told apart from the one
that was run), the options, the date and the platform.  The *study* is the part of that
record that decides the answers (version, problem content, options): a checkpoint is
resumed only by the same study (see :class:`seatopt.studies.executor.Checkpoint`).
"""

from __future__ import annotations

import datetime
import hashlib
import platform
from pathlib import Path
from typing import Any

from . import __version__

__all__ = ["provenance", "run_options", "study", "study_differences"]

# Command-line settings that change where, how fast or how drawn a run is, not its answers.
_NOT_DECIDING = {
    "func", "verb", "problem", "out", "resume", "workers", "dask", "debug", "json",
    "format", "no_limit",  # how results are drawn
}  # fmt: skip


def _sha256(path: str | Path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def run_options(args: Any) -> dict[str, Any]:
    """The options of a command line (an ``argparse.Namespace``) that decide its answers."""
    return {k: v for k, v in sorted(vars(args).items()) if k not in _NOT_DECIDING}


def study(problem: str | Path | None, options: dict[str, Any]) -> dict[str, Any]:
    """The fields that decide a run's answers: seatopt's version, the problem file's
    SHA-256 and the options (JSON values)."""
    return {
        "seatopt": __version__,
        "problem_sha256": None if problem is None else _sha256(problem),
        "options": {k: options[k] for k in sorted(options)},
    }


def provenance(problem: str | Path | None, options: dict[str, Any]) -> dict[str, Any]:
    """The record an output file carries: :func:`study`, the problem's path, the date
    (UTC, ISO 8601) and the platform (Python, operating system, machine)."""
    now = datetime.datetime.now(datetime.UTC).replace(microsecond=0)
    return {
        **study(problem, options),
        "problem": None if problem is None else str(problem),
        "date": now.isoformat(),
        "platform": {
            "python": platform.python_version(),
            "system": platform.system(),
            "machine": platform.machine(),
        },
    }


def _short(sha: str | None) -> str:
    return "unknown" if sha is None else f"sha256 {sha[:12]}…"


def study_differences(saved: dict[str, Any], current: dict[str, Any]) -> list[str]:
    """What differs between two studies, one phrase per field (empty if the same)."""
    out = []
    for key in ("seatopt", "problem_sha256"):
        if saved.get(key) != current.get(key):
            then, now = saved.get(key), current.get(key)
            if key == "problem_sha256":
                what, then, now = "the problem file's content", _short(then), _short(now)
            else:
                what = "seatopt version"
            out.append(f"{what} ({then} then, {now} now)")
    old, new = saved.get("options", {}), current.get("options", {})
    for name in sorted(set(old) | set(new)):
        if old.get(name) != new.get(name):
            out.append(f"option {name} ({old.get(name)!r} then, {new.get(name)!r} now)")
    return out
