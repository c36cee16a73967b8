"""Ctrl-C during a CasADi call: seen, not swallowed.

CasADi checks Python's signals while IPOPT iterates and, on Ctrl-C, stops the solve with
``NonIpopt_Exception_Thrown`` (warning "KeyboardInterruptException"), consuming the
KeyboardInterrupt.  Left so, the driver would take the interrupted solve for a failed one
and go on to its next start: ``seatopt solve`` interrupted during an IPOPT solve would run
on and exit with status 0, and a sweep's in-process points could not be stopped.
:func:`watching` records the signal and raises it again once CasADi has returned.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager


class Watch:
    """What SIGINT raised while :func:`watching` was active (None: it did not arrive)."""

    def __init__(self) -> None:
        self.raised: BaseException | None = None


@contextmanager
def watching() -> Iterator[Watch]:
    """Record SIGINT for the duration of the block and raise it again at its end.

    The handler in place is kept and called (Python's default raises KeyboardInterrupt,
    which CasADi catches); whatever it raises is recorded and raised again when the block
    ends, even where the block itself raises (an interrupted solve that CasADi reports as
    an error is an interruption, not a failed point).  A handler that raises nothing (a
    host's graceful-shutdown flag) is left to act as before.  An ignored SIGINT (a
    sweep's worker processes) or the default action (the process ends) is left in place.
    Off the main thread, where handlers cannot be set, nothing is recorded.
    """
    watch = Watch()
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or not callable(previous):
        yield watch
        return

    def handler(signum, frame):
        try:
            previous(signum, frame)
        except BaseException as exc:
            watch.raised = exc
            raise

    try:  # installed inside: a signal right after it still restores the old handler
        signal.signal(signal.SIGINT, handler)
        yield watch
    finally:
        signal.signal(signal.SIGINT, previous)
        if watch.raised is not None:
            raise watch.raised
