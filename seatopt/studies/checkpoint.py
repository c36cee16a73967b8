"""Checkpoints of a sweep: a JSON-lines file of finished points, safe against a crash.

:class:`Checkpoint` appends one line per finished point, flushed and fsynced, so that
Ctrl-C, a crash or a killed machine loses at most the points being computed; a resumed
sweep (:func:`seatopt.studies.executor.sweep`, :func:`seatopt.studies.pareto.pareto`, the
Monte Carlo study of :mod:`seatopt.studies.robust`) takes the points it holds instead of
computing them again.  A first line may record the study the points belong to, so that a
resume never mixes two problems' points.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ..files import write_atomic

__all__ = ["Checkpoint", "CheckpointError"]


class CheckpointError(ValueError):
    """A checkpoint file that cannot be read; the message names the file and the line."""


class Checkpoint:
    """A JSON-lines file of finished points: ``{"key": ..., "result": ...}`` per line.

    Each :meth:`add` appends one line and flushes and fsyncs it, so after a crash or Ctrl-C
    the file holds every point that finished.  A crash in the middle of a write can leave
    the last line torn: :meth:`load` ignores it (and cuts it off, so that the next line
    appended starts clean).  Any other unreadable line is an error.

    With a ``study`` (:func:`seatopt.provenance.study`: version, problem content, options)
    the file's first line records it, and :meth:`load` refuses a file written for another
    study, naming what differs: a resume then never mixes two problems' points.

    Parameters
    ----------
    path : str or path-like
        The file (created on the first :meth:`add`; its folder must exist).
    study : dict, optional
        The study the points belong to (JSON values).
    """

    def __init__(self, path: str | os.PathLike, study: dict | None = None):
        self.path = Path(path)
        self.study = None if study is None else json.loads(json.dumps(study))
        self._repaired = False

    def load(self) -> dict[str, Any]:
        """Every point saved so far.

        Returns
        -------
        dict
            Key → result as read back from JSON (the last line wins for a repeated key);
            empty if the file does not exist.

        Raises
        ------
        CheckpointError
            A line that is not an entry (other than a torn last line), or a study record
            of another study.
        """
        self._repair()
        if not self.path.exists():
            return {}
        try:
            lines = self.path.read_text(encoding="utf-8").split("\n")
        except UnicodeDecodeError as exc:
            raise CheckpointError(
                f"{self.path}: not a checkpoint (byte {exc.object[exc.start]:#04x} at "
                f"offset {exc.start} is not UTF-8 text); run with --restart to start "
                "afresh, or give another --out"
            ) from None
        out: dict[str, Any] = {}
        for number, text in enumerate(lines[:-1] if lines[-1] == "" else lines, start=1):
            if number == 1 and self._is_header(text):
                continue
            key, result = self._parse(text, number)
            out[key] = result
        return out

    def _is_header(self, text: str) -> bool:
        """Whether ``text`` (the first line) is a study record; refuses another study's."""
        try:
            saved = json.loads(text).get("study")
        except (ValueError, AttributeError):
            saved = None
        if saved is None:
            if self.study is not None:
                raise CheckpointError(
                    f"{self.path}: records no study, so it may hold another problem's "
                    "points; run with --restart to start afresh"
                )
            return False
        if self.study is not None:
            from ..provenance import study_differences

            differ = study_differences(saved, self.study)
            if differ:
                raise CheckpointError(
                    f"{self.path}: written for another study: {'; '.join(differ)}; run "
                    "with --restart to start afresh, or give another --out"
                )
        return True

    def _header(self) -> bytes:
        if self.study is None:
            return b""
        return (json.dumps({"study": self.study}) + "\n").encode("utf-8")

    def add(self, key: str, result: Any) -> None:
        """Append one finished point, flushed and fsynced.

        Parameters
        ----------
        key : str
            The point's stable name (see :func:`seatopt.studies.executor.sweep`).
        result : object
            Its result; must be JSON-serialisable (NaN and infinities allowed).
        """
        if not isinstance(key, str):
            raise TypeError(f"checkpoint {self.path}: keys are strings, got {key!r}")
        self._repair()
        try:
            text = json.dumps({"key": key, "result": result}, allow_nan=True)
        except (TypeError, ValueError) as exc:
            raise TypeError(
                f"checkpoint {self.path}: the result of point {key!r} is not "
                f"JSON-serialisable ({exc})"
            ) from None
        fresh = not self.path.exists() or self.path.stat().st_size == 0
        with self.path.open("a", encoding="utf-8") as f:
            if fresh:
                f.write(self._header().decode("utf-8"))
            f.write(text + "\n")
            f.flush()
            os.fsync(f.fileno())

    def clear(self) -> None:
        """Start the checkpoint afresh (the study record alone, if any)."""
        write_atomic(self.path, self._header())
        self._repaired = True

    def _parse(self, text: str, number: int) -> tuple[str, Any]:
        try:
            entry = json.loads(text)
            return entry["key"], entry["result"]
        except (ValueError, KeyError, TypeError):
            raise CheckpointError(
                f"{self.path}: line {number} is not a checkpoint entry "
                '({"key": ..., "result": ...}); the file is corrupt or not a checkpoint'
            ) from None

    def _repair(self) -> None:
        """Cut off a torn last line (one without its newline: its write did not finish)."""
        if self._repaired or not self.path.exists():
            return
        with self.path.open("rb+") as f:
            data = f.read()
            if data and not data.endswith(b"\n"):
                f.truncate(data.rfind(b"\n") + 1)
                f.flush()
                os.fsync(f.fileno())
        self._repaired = True
