"""Files a run writes, never seen half-written: results, tables and figures.

:func:`write_atomic` writes through a temporary file in the same folder and
:func:`os.replace`, so an interrupted run leaves either the old file or the new one;
:func:`save_figure` writes a matplotlib figure the same way.  Every module that writes a
result file uses these.
"""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # matplotlib is imported only by the runs that draw
    from matplotlib.figure import Figure

__all__ = ["save_figure", "write_atomic"]


def _umask() -> int:
    # os.umask can only be read by setting it; done once, at import, before any threads.
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()


def write_atomic(path: str | os.PathLike, data: str | bytes) -> None:
    """Write ``data`` to ``path`` so that the file is never seen half-written.

    The data go to a temporary file in the same folder (same file system), which is flushed,
    fsynced and then renamed over ``path`` with :func:`os.replace` (atomic on POSIX and
    Windows).  If anything fails, the temporary file is removed and ``path`` keeps its old
    content.  Text is written as UTF-8.

    Parameters
    ----------
    path : str or path-like
        The file to write; its folder must exist.
    data : str or bytes
        The whole new content.
    """
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a folder; give the file to write", str(path))
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:  # name the file asked for, not the temporary one
        raise type(exc)(exc.errno, exc.strerror, str(path)) from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(payload)
            f.flush()
            os.fsync(f.fileno())
        # mkstemp creates the file 0600; give it the mode a plain open() would have.
        os.chmod(tmp, _FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        with _suppress_os_error():
            os.unlink(tmp)
        raise


def save_figure(fig: Figure, path: str | os.PathLike, dpi: int = 120) -> None:
    """Write a matplotlib figure atomically (see :func:`write_atomic`).

    The figure is drawn into memory first, so a failure while drawing leaves no file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to write.
    path : str or path-like
        The file to write; its folder must exist.  Its suffix names the format (``.png``,
        ``.svg``, ``.pdf``; PNG if it has none).
    dpi : int
        The resolution of a raster format, in dots per inch.
    """
    import io

    path = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", dpi=dpi)
    write_atomic(path, buf.getvalue())


class _suppress_os_error:
    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        return kind is not None and issubclass(kind, OSError)
