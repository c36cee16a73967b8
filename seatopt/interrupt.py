"""Ctrl-C during a CasADi call: seen, not swallowed.

CasADi checks Python's signals while IPOPT iterates and, on Ctrl-C, stops the solve with
``NonIpopt_Exception_Thrown`` (warning "KeyboardInterruptException"), consuming the
KeyboardInterrupt: the driver then took the interrupted solve for a failed one and went
on to its next start (measured: ``seatopt solve`` of the three-axis seat, interrupted
during an IPOPT solve, finished 15 s later with status 0, and a sweep's in-process points
could not be stopped).  :func:`watching` records the signal so the caller can raise it
again once CasADi has returned.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager


class Watch:
    """Whether SIGINT arrived while :func:`watching` was active."""

    def __init__(self) -> None:
        self.hit = False

    def check(self) -> None:
        """Raise KeyboardInterrupt if the signal arrived."""
        if self.hit:
            raise KeyboardInterrupt


@contextmanager
def watching() -> Iterator[Watch]:
    """Record SIGINT for the duration of the block, then let it act as before.

    The handler in place is kept and called (Python's default raises KeyboardInterrupt,
    which CasADi catches); an ignored SIGINT (a sweep's worker processes) stays ignored
    and is not recorded.  Off the main thread, where handlers cannot be set, nothing is
    recorded.
    """
    watch = Watch()
    if threading.current_thread() is not threading.main_thread():
        yield watch
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous in (signal.SIG_IGN, None):
        yield watch
        return

    def handler(signum, frame):
        watch.hit = True
        if callable(previous):
            previous(signum, frame)
        else:  # SIG_DFL: what Python does by default
            raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    try:
        yield watch
    finally:
        signal.signal(signal.SIGINT, previous)
