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
    """The options of a command line that decide its answers.

    Where a run writes, how many processes it uses, whether it resumes and how it prints
    or draws do not change its answers, nor does the problem file's path (:func:`study`
    holds its content): they are left out, so that a run differing only in them resumes
    the same study.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (any object whose :func:`vars` are its options).

    Returns
    -------
    dict
        The deciding options by name, in alphabetical order, with their parsed values.
    """
    return {k: v for k, v in sorted(vars(args).items()) if k not in _NOT_DECIDING}


def study(problem: str | Path | None, options: dict[str, Any]) -> dict[str, Any]:
    """The fields that decide a run's answers, which a checkpoint must match to resume.

    Parameters
    ----------
    problem : str, Path or None
        The problem file; None for a run without one.
    options : dict
        The deciding options (:func:`run_options`), with JSON values.

    Returns
    -------
    dict
        ``seatopt`` (the version), ``problem_sha256`` (the hex SHA-256 of the file's
        bytes; None without a file or if it cannot be read) and ``options`` (sorted by
        name).
    """
    return {
        "seatopt": __version__,
        "problem_sha256": None if problem is None else _sha256(problem),
        "options": {k: options[k] for k in sorted(options)},
    }


def provenance(problem: str | Path | None, options: dict[str, Any]) -> dict[str, Any]:
    """The record an output file carries of the run that wrote it.

    Parameters
    ----------
    problem : str, Path or None
        The problem file; None for a run without one.
    options : dict
        The deciding options (:func:`run_options`), with JSON values.

    Returns
    -------
    dict
        The fields of :func:`study`, then ``problem`` (the path as given, or None),
        ``date`` (UTC, ISO 8601, to the second) and ``platform`` (the Python version, the
        operating system and the machine).
    """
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
    """What differs between two studies, for the message that refuses a resume.

    Parameters
    ----------
    saved : dict
        The study a checkpoint was written by (:func:`study`).
    current : dict
        The study of the run that would resume it.

    Returns
    -------
    list of str
        One phrase per field that differs, e.g. ``"option points (12 then, 20 now)"``:
        the version, the problem file's content (by a short hash), then each option by
        name; empty if the two are the same study.
    """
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
