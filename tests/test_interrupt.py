"""Ctrl-C during a CasADi call (seatopt.interrupt)."""

import os
import signal
import threading

import pytest

from seatopt import interrupt


def _swallowed_sigint() -> None:
    """Send SIGINT to this process and swallow the KeyboardInterrupt, as CasADi does."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(10**6):  # the handler runs between bytecodes
            pass
    except KeyboardInterrupt:
        return
    raise AssertionError("SIGINT did not raise KeyboardInterrupt")


def test_a_swallowed_interrupt_is_raised_again():
    with interrupt.watching() as watch:
        _swallowed_sigint()
    with pytest.raises(KeyboardInterrupt):
        watch.check()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_no_interrupt_no_raise():
    with interrupt.watching() as watch:
        pass
    watch.check()


def test_an_ignored_sigint_stays_ignored():
    """A sweep's workers ignore SIGINT (the parent stops them): nothing is recorded."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with interrupt.watching() as watch:
            os.kill(os.getpid(), signal.SIGINT)
        watch.check()
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


def test_off_the_main_thread_nothing_is_set():
    seen = []

    def run():
        with interrupt.watching() as watch:
            seen.append(signal.getsignal(signal.SIGINT))
        watch.check()

    t = threading.Thread(target=run)
    t.start()
    t.join(timeout=10)
    assert seen == [signal.default_int_handler]
