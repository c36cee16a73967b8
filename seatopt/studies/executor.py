"""Running many independent points: in-process, in worker processes, or on a Dask cluster.

A *sweep* evaluates one function at many points (Monte Carlo samples, the points of a
Pareto front, a parameter grid) and keeps what it has:

- :class:`Executor` hides where the work runs behind one ``submit`` / ``as_completed``
  interface: in this process (``workers=1``, the default: no pickling, easiest to debug),
  in ``workers`` processes on this machine (:mod:`concurrent.futures`), or on a Dask
  distributed cluster (``dask="tcp://host:8786"``).  The sweep's code path is the same.
- :class:`Progress` draws a progress bar with the rate and an estimated time to go on
  stderr for every sweep that lasts more than a couple of seconds.
- :class:`~seatopt.studies.checkpoint.Checkpoint` (re-exported here) appends one JSON
  line per finished point (flushed and fsynced), so that Ctrl-C or a crash loses at most
  the points being computed; ``resume=True`` skips the points it holds.
- results are written with :func:`seatopt.files.write_atomic`, so an interrupted run
  leaves either the old file or the new one.

Example
-------
>>> from seatopt.studies.executor import Executor, sweep
>>> with Executor(workers=2) as ex:                                   # doctest: +SKIP
...     res = sweep(simulate_one, samples, executor=ex, checkpoint="out/points.jsonl")
>>> res.done, res.failed, res.interrupted                             # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any, TextIO

from .checkpoint import Checkpoint, CheckpointError

__all__ = [
    "Progress",
    "Checkpoint",
    "CheckpointError",
    "Executor",
    "SweepResult",
    "sweep",
    "error_text",
    "MAX_WORKERS",
]


# --------------------------------------------------------------------------- progress


def _clock(seconds: float) -> str:
    """``h:mm:ss`` (or ``m:ss`` under an hour) of a duration in seconds."""
    if not math.isfinite(seconds):
        return "?"
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """A progress bar with rate and ETA on stderr.

    Nothing is shown during the first ``min_seconds`` (a short sweep stays quiet).  On a
    terminal the bar is redrawn in place (at most ten times a second); otherwise (a log
    file, CI) a line is printed when the bar first shows, at each tenth of the work done
    and whenever the last line is 30 s old.  ``close()`` prints the final count and the
    elapsed time if anything was shown.  Also a context manager.

    Parameters
    ----------
    total : int
        Number of points to do.
    label : str
        Shown before the count.
    min_seconds : float
        Stay silent for this long (s).
    stream : text file, optional
        Where to draw (default ``sys.stderr``, looked up when drawing).
    """

    _TTY_INTERVAL = 0.1  # s between redraws on a terminal
    _LOG_INTERVAL = 30.0  # s between lines in a log, at the latest
    _WIDTH = 24  # characters of the bar

    def __init__(
        self,
        total: int,
        label: str = "",
        *,
        min_seconds: float = 2.0,
        stream: TextIO | None = None,
    ):
        if total < 0:
            raise ValueError(f"progress: total must be non-negative, got {total}")
        self.total = int(total)
        self.label = label
        self.min_seconds = float(min_seconds)
        self.done = 0
        self.note = ""  # shown after the count: work beside the points counted
        self._stream = stream
        self._t0 = time.monotonic()
        self._last_draw = -math.inf
        self._last_tenth = 0
        self._shown = False
        self._closed = False

    @property
    def stream(self) -> TextIO:
        """Where the bar is drawn: the ``stream`` given, else the current ``sys.stderr``."""
        return self._stream if self._stream is not None else sys.stderr

    def update(self, n: int = 1) -> None:
        """Count more points done, and redraw if it is time to.

        Parameters
        ----------
        n : int
            Points finished since the last update.
        """
        self.done += n
        now = time.monotonic()
        if now - self._t0 < self.min_seconds or self._closed:
            return
        if self._is_tty():
            if now - self._last_draw >= self._TTY_INTERVAL or self.done >= self.total:
                self._draw(now, "\r")
        else:
            # A line when first shown, at each tenth crossed and when one is 30 s old; the
            # last line is close()'s.
            tenth = math.floor(10 * self.done / self.total) if self.total else 10
            stale = now - self._last_draw >= self._LOG_INTERVAL
            if self.done < self.total and (tenth > self._last_tenth or stale):
                self._last_tenth = tenth
                self._draw(now, "")

    def close(self) -> None:
        """Print the final line (only if the bar was shown)."""
        if self._closed:
            return
        self._closed = True
        if self._shown:
            elapsed = time.monotonic() - self._t0
            prefix = "\r" if self._is_tty() else ""
            tail = "\033[K" if self._is_tty() else ""
            self.stream.write(
                f"{prefix}{self._head()}{self.done}/{self.total} in {_clock(elapsed)}"
                f"{'; ' + self.note if self.note else ''}{tail}\n"
            )
            self.stream.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def line(self, now: float | None = None) -> str:
        """The progress text as it is drawn.

        Parameters
        ----------
        now : float, optional
            The time of :func:`time.monotonic` to measure the rate at (s); default now.

        Returns
        -------
        str
            Label, bar, done/total, percentage, rate (points/s), the estimated time to go
            (``m:ss``) and the note, if any.
        """
        now = time.monotonic() if now is None else now
        elapsed = max(now - self._t0, 1e-9)
        rate = self.done / elapsed
        left = self.total - self.done
        eta = left / rate if rate > 0 else math.inf
        fraction = self.done / self.total if self.total else 1.0
        filled = int(round(self._WIDTH * min(fraction, 1.0)))
        bar = "#" * filled + "." * (self._WIDTH - filled)
        return (
            f"{self._head()}[{bar}] {self.done}/{self.total} {100 * fraction:5.1f} % "
            f"{rate:.3g}/s ETA {_clock(eta)}{'; ' + self.note if self.note else ''}"
        )

    def _head(self) -> str:
        return f"{self.label}: " if self.label else ""

    def _draw(self, now: float, prefix: str) -> None:
        end = "\033[K" if prefix else "\n"  # clear the rest of a redrawn line
        self.stream.write(prefix + self.line(now) + end)
        self.stream.flush()
        self._shown = True
        self._last_draw = now

    def _is_tty(self) -> bool:
        isatty = getattr(self.stream, "isatty", None)
        return bool(isatty and isatty())


# --------------------------------------------------------------------------- executors


class _LocalFuture:
    """A call run in this process when its result is first needed (by ``as_completed``
    or ``result()``), so that Ctrl-C between points leaves later points unstarted."""

    def __init__(self, fn: Callable, args: tuple, kwargs: dict):
        self._call = (fn, args, kwargs)
        self._state = "pending"
        self._value: Any = None

    def run(self) -> None:
        if self._state != "pending":
            return
        fn, args, kwargs = self._call
        try:
            self._value = fn(*args, **kwargs)
            self._state = "finished"
        except Exception as exc:  # KeyboardInterrupt and SystemExit propagate
            self._value = exc
            self._state = "error"

    def result(self) -> Any:
        if self._state == "cancelled":
            raise RuntimeError("the call was cancelled")
        self.run()
        if self._state == "error":
            raise self._value
        return self._value

    def done(self) -> bool:
        return self._state != "pending"

    def cancel(self) -> bool:
        if self._state == "pending":
            self._state = "cancelled"
        return self._state == "cancelled"


def _worker_init() -> None:
    # Ctrl-C reaches every process of the terminal's process group: the parent handles it
    # (cancels what is pending, keeps what is done); a worker must not die mid-point.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import multiprocessing

    parent = multiprocessing.parent_process()
    if parent is not None:
        threading.Thread(target=_exit_with, args=(parent.sentinel,), daemon=True).start()


def _exit_with(sentinel: int) -> None:
    """End this worker when the process that started the pool has gone.  A parent killed
    outright (SIGKILL, the OOM killer) shuts no pool down, and a worker waiting for its
    next task never sees the queue close (every worker holds its write end too): measured,
    the two workers and the fork server of a killed ``seatopt pareto`` were still there,
    idle, a minute later."""
    from multiprocessing.connection import wait

    wait([sentinel])
    os._exit(1)


# The modules a worker needs for a sizing point or a Monte Carlo sample: numpy, scipy and
# CasADi with them (1-2 s to import by the machine's state, paid once by the fork server,
# not per worker).
_PRELOAD = ("seatopt.sizing", "seatopt.studies.pareto", "seatopt.studies.robust")


class Executor:
    """Where a sweep's points run: this process, worker processes, or a Dask cluster.

    Parameters
    ----------
    workers : int
        1 (default): run each call in this process, when its result is asked for.  More:
        a :class:`concurrent.futures.ProcessPoolExecutor` of that many processes.
    dask : str, optional
        Address of a Dask distributed scheduler (``"tcp://host:8786"``), or ``"local"`` /
        ``"local:N"`` for a :class:`distributed.LocalCluster` of N worker processes on this
        machine (its cores by default); the calls go to the workers through
        :class:`distributed.Client` (``workers`` is then ignored).
        Needs the ``cluster`` extra: ``pip install 'seatopt[cluster]'``; the workers must
        have seatopt installed.
    preload : tuple of str
        Modules the fork server imports once for all workers (default: the solver, the
        Pareto sweep and the Monte Carlo study, with numpy, scipy and CasADi).

    Notes
    -----
    Worker processes are started with the ``forkserver`` method where it exists (POSIX),
    ``spawn`` elsewhere, never plain ``fork``: forking a parent that has started OpenBLAS
    or CasADi threads copies their locks in whatever state they were, and a child can
    deadlock on a lock no thread of its own holds.  A fork server is a fresh interpreter
    that does nothing but fork workers, so it is idle (no lock held) whenever it forks.  It
    imports ``preload`` once, so a worker starts with them loaded, and a second pool in the
    same program starts in a fraction of a second instead of importing them in every
    worker.  A program that
    starts workers must guard its top level with ``if __name__ == "__main__":`` (the
    workers import the main module).  Workers ignore SIGINT: the parent handles Ctrl-C.

    Functions and arguments sent to processes or a cluster must be picklable (module-level
    functions, not lambdas or closures), and so must their results.

    ``submit`` returns a future with ``result()``, ``done()`` and ``cancel()``;
    ``as_completed(futures)`` yields them as they finish.  Use as a context manager; on
    exit, work not yet started is cancelled.
    """

    def __init__(
        self,
        workers: int = 1,
        dask: str | None = None,
        *,
        preload: tuple[str, ...] = _PRELOAD,
    ):
        if not (isinstance(workers, int) and workers >= 1):
            raise ValueError(f"executor: workers must be a whole number ≥ 1, got {workers!r}")
        self.workers = workers
        self.dask = dask
        self._pool = None
        self._client = self._cluster = None
        self._starter: threading.Thread | None = None
        if dask is not None:
            self._client, self._cluster = _dask_client(dask)
        elif workers > 1:
            self._pool = _process_pool(workers, preload)
            # The fork server's imports take 1-2 s of one core: started in the
            # background, so that the caller can meanwhile work in this process.
            self._starter = threading.Thread(
                target=_start_workers, args=(self._pool, workers), daemon=True
            )
            self._starter.start()

    @property
    def kind(self) -> str:
        """``"local"``, ``"processes"`` or ``"dask"``."""
        if self._client is not None:
            return "dask"
        return "processes" if self._pool is not None else "local"

    @property
    def capacity(self) -> int:
        """How many calls can run at once: 1 in this process, the number of worker
        processes, or the Dask cluster's workers connected now (at least 1)."""
        if self._client is not None:
            return max(1, len(self._client.scheduler_info().get("workers", {})))
        return self.workers if self._pool is not None else 1

    @property
    def starting(self) -> bool:
        """Whether the worker processes are still starting.  A submit would wait for them;
        a sweep runs its first points in this process instead (see :func:`sweep`)."""
        return self._starter is not None and self._starter.is_alive()

    def submit(self, fn: Callable, /, *args: Any, **kwargs: Any):
        """Schedule a call where the executor runs its work.

        Parameters
        ----------
        fn : callable
            The function; module-level (picklable) for processes or Dask.
        *args, **kwargs
            Its arguments (picklable likewise).

        Returns
        -------
        future
            With ``result()``, ``done()`` and ``cancel()``: a
            :class:`concurrent.futures.Future`, a :class:`distributed.Future`, or, in this
            process, a deferred call run when its result is first asked for.
        """
        if self._client is not None:
            return self._client.submit(fn, *args, pure=False, **kwargs)
        if self._pool is not None:
            return self._pool.submit(fn, *args, **kwargs)
        return _LocalFuture(fn, args, kwargs)

    def as_completed(self, futures: Iterable) -> Iterator:
        """Yield futures as they finish.

        Parameters
        ----------
        futures : iterable
            Futures of this executor's :meth:`submit`.

        Returns
        -------
        iterator
            The futures, each as soon as it is done; in this process, in submission order,
            each call run as it is reached (a cancelled one is skipped).
        """
        futures = list(futures)
        if self._client is not None:
            import distributed

            return iter(distributed.as_completed(futures))
        if self._pool is not None:
            import concurrent.futures

            return concurrent.futures.as_completed(futures)
        return self._local_as_completed(futures)

    @staticmethod
    def _local_as_completed(futures: list[_LocalFuture]) -> Iterator[_LocalFuture]:
        for fut in futures:
            fut.run()
            if fut.done() and fut._state != "cancelled":
                yield fut

    def cancel(self, futures: Iterable) -> None:
        """Cancel the futures that have not started (running and finished ones are kept).

        Parameters
        ----------
        futures : iterable
            Futures of this executor's :meth:`submit`.
        """
        futures = list(futures)
        if self._client is not None and futures:
            self._client.cancel(futures)
            return
        for fut in futures:
            fut.cancel()

    def close(self) -> None:
        """Cancel work not started, wait for running calls, release the processes/client."""
        try:
            if self._starter is not None:
                self._starter.join()
        finally:
            if self._pool is not None:
                self._pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        where = {"local": "in this process", "processes": f"{self.workers} processes"}
        return f"Executor({where.get(self.kind, f'dask {self.dask}')})"


def _start_workers(pool, workers: int) -> None:
    """Start every worker of a fresh pool (each submit starts one while none is idle)."""
    try:
        for fut in [pool.submit(os.getpid) for _ in range(workers)]:
            fut.result()
    except Exception:  # noqa: BLE001 -- a broken or closed pool: the caller's submit says so
        pass


def _process_pool(workers: int, preload: tuple[str, ...]):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx: multiprocessing.context.BaseContext
    if "forkserver" in multiprocessing.get_all_start_methods():
        forkserver = multiprocessing.get_context("forkserver")
        # Effective only before the (one, shared) fork server has started.
        forkserver.set_forkserver_preload(list(preload))
        ctx = forkserver
    else:
        ctx = multiprocessing.get_context("spawn")
    return ProcessPoolExecutor(workers, mp_context=ctx, initializer=_worker_init)


_DASK_TIMEOUT = 30.0  # s to reach a scheduler before giving up


MAX_WORKERS = max(8, 4 * (os.cpu_count() or 1))
"""More local processes than this only queue on the machine's cores (use ``--dask``)."""


def _local_workers(address: str) -> int | None:
    """N of ``local`` or ``local:N`` (the machine's cores for ``local``); None otherwise."""
    if address != "local" and not address.startswith("local:"):
        return None
    text = address.partition(":")[2] or str(os.cpu_count() or 1)
    try:
        n = int(text)
    except ValueError:
        n = 0
    if not 1 <= n <= MAX_WORKERS:
        raise ValueError(
            f"--dask {address}: local:N needs a whole number N from 1 to {MAX_WORKERS}"
        )
    return n


def _dask_client(address: str):
    """A client of the scheduler at ``address``, or of a :class:`distributed.LocalCluster`
    of N single-threaded worker processes started here for ``local[:N]``: (client, the
    cluster to close with it or None)."""
    local = _local_workers(address)
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise RuntimeError(
            "executor: --dask needs the 'distributed' package: pip install 'seatopt[cluster]'"
        ) from None
    if local is not None:
        cluster = LocalCluster(
            n_workers=local, threads_per_worker=1, processes=True, dashboard_address=None
        )
        return Client(cluster), cluster
    try:
        return Client(address, timeout=_DASK_TIMEOUT), None
    except (OSError, TimeoutError) as exc:
        raise RuntimeError(
            f"executor: cannot reach the Dask scheduler at {address!r} ({exc})"
        ) from None


# --------------------------------------------------------------------------- sweeps


@dataclass
class SweepResult:
    """What a sweep produced.

    Parameters
    ----------
    done : dict
        key → result of every point that finished (with those read from the checkpoint).
    failed : dict
        key → error text (exception type, message and where it was raised) of every point
        whose function raised.
    interrupted : bool
        True if Ctrl-C (KeyboardInterrupt) stopped the sweep before every point was done.
    resumed : int
        How many points were taken from the checkpoint instead of computed.
    """

    done: dict[str, Any] = field(default_factory=dict)
    failed: dict[str, str] = field(default_factory=dict)
    interrupted: bool = False
    resumed: int = 0

    @property
    def complete(self) -> bool:
        """Every point finished (none failed, none left)."""
        return not self.interrupted and not self.failed


def error_text(exc: BaseException) -> str:
    """The one-line text a sweep keeps for a point whose function raised.

    Parameters
    ----------
    exc : BaseException
        The exception, raised here or in a worker process (whose traceback
        :mod:`concurrent.futures` sends back as text, in ``exc.__cause__.tb``).

    Returns
    -------
    str
        ``Type: message (at file:line in function)``, the innermost frame where it was
        raised; without a traceback, ``Type: message`` alone.
    """
    text = "".join(traceback.format_exception_only(type(exc), exc)).strip()
    remote = getattr(exc.__cause__, "tb", None)
    if isinstance(remote, str):
        frames = re.findall(r'File "(.*)", line (\d+), in (\S+)', remote)
    else:
        frames = [(f.filename, f.lineno, f.name) for f in traceback.extract_tb(exc.__traceback__)]
    if frames:
        filename, lineno, name = frames[-1]
        text += f" (at {filename}:{lineno} in {name})"
    return text


def _keys_for(items: list, keys: Iterable[str] | None) -> list[str]:
    if keys is None:
        return [str(i) for i in range(len(items))]
    keys = list(keys)
    if len(keys) != len(items):
        raise ValueError(f"sweep: {len(keys)} keys for {len(items)} items")
    bad = [k for k in keys if not isinstance(k, str)]
    if bad:
        raise TypeError(f"sweep: keys must be strings, got {bad[0]!r}")
    if len(set(keys)) != len(keys):
        seen: set[str] = set()
        for dup in keys:
            if dup in seen:
                break
            seen.add(dup)
        raise ValueError(f"sweep: keys must be unique, {dup!r} is repeated")
    return keys


def sweep(
    fn: Callable,
    items: Iterable,
    *,
    keys: Iterable[str] | None = None,
    executor: Executor | None = None,
    checkpoint: Checkpoint | str | os.PathLike | None = None,
    resume: bool = False,
    label: str = "",
) -> SweepResult:
    """Evaluate ``fn(item)`` for every item; keep what finishes, whatever happens.

    Parameters
    ----------
    fn : callable
        One point's work; module-level (picklable) for processes or Dask.
    items : iterable
        The points' inputs.
    keys : iterable of str, optional
        A unique, stable name for each item (default: its index as a string).  Resuming
        matches points by key, so keys must name the same inputs from run to run.
    executor : Executor, optional
        Where to run (default: in this process).
    checkpoint : Checkpoint or path, optional
        Save every finished point there as it finishes.  Results then go through JSON
        (tuples come back as lists), so that a resumed sweep returns exactly what a fresh
        one does.
    resume : bool
        Take the points already in the checkpoint instead of computing them.  Without it,
        an existing checkpoint is started afresh.
    label : str
        Label of the progress bar.

    Returns
    -------
    SweepResult
        ``done`` (key → result), ``failed`` (key → error text: a failing point never stops
        the sweep), ``interrupted`` (Ctrl-C: pending points were cancelled, finished ones
        kept and checkpointed; the sweep returns instead of raising).
    """
    items = list(items)
    keys = _keys_for(items, keys)
    if checkpoint is not None and not isinstance(checkpoint, Checkpoint):
        checkpoint = Checkpoint(checkpoint)
    result = SweepResult()
    if checkpoint is not None:
        if resume:
            saved = checkpoint.load()
            result.done = {k: saved[k] for k in keys if k in saved}
            result.resumed = len(result.done)
        else:
            checkpoint.clear()
    todo = [(k, item) for k, item in zip(keys, items, strict=True) if k not in result.done]
    own = executor is None
    ex = Executor() if executor is None else executor
    try:
        _run(fn, todo, ex, checkpoint, result, label)
    finally:
        if own:
            ex.close()
    # Report points in the items' order, whatever order they finished in.
    result.done = {k: result.done[k] for k in keys if k in result.done}
    return result


def _run(fn, todo, ex: Executor, checkpoint, result: SweepResult, label: str) -> None:
    futures: dict[Any, str] = {}
    todo = list(todo)
    with Progress(len(todo), label) as bar:
        try:
            while todo and ex.starting:
                # The workers are not up yet: this process takes the first points itself.
                key, item = todo.pop(0)
                _collect(_LocalFuture(fn, (item,), {}), key, checkpoint, result)
                bar.update()
            for key, item in todo:
                futures[ex.submit(fn, item)] = key
            for fut in ex.as_completed(list(futures)):
                key = futures.pop(fut)
                _collect(fut, key, checkpoint, result)
                bar.update()
        except KeyboardInterrupt:
            result.interrupted = True
            ex.cancel(list(futures))


def _collect(fut, key: str, checkpoint: Checkpoint | None, result: SweepResult) -> None:
    try:
        value = fut.result()
    except KeyboardInterrupt:
        raise
    except Exception as exc:
        result.failed[key] = error_text(exc)
        return
    if checkpoint is not None:
        checkpoint.add(key, value)
        value = json.loads(json.dumps(value, allow_nan=True))
    result.done[key] = value
