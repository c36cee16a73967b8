"""Ctrl-C during a CasADi call (seatopt.interrupt)."""

import os
import signal
import threading

import pytest

from seatopt import interrupt

pytestmark = pytest.mark.usefixtures("default_sigint")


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
    with pytest.raises(KeyboardInterrupt):
        with interrupt.watching():
            _swallowed_sigint()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_the_interrupt_wins_over_the_error_it_caused():
    """CasADi may report the stopped solve as an error: the interrupt is raised instead."""
    with pytest.raises(KeyboardInterrupt):
        with interrupt.watching():
            _swallowed_sigint()
            raise RuntimeError("Error in Function::call for 'solver'")


def test_no_interrupt_no_raise():
    with interrupt.watching() as watch:
        pass
    assert watch.raised is None


def test_a_handler_that_raises_nothing_acts_as_before():
    """A host's graceful-shutdown handler sets its flag; nothing is raised for it."""
    calls = []
    signal.signal(signal.SIGINT, lambda signum, frame: calls.append(signum))
    with interrupt.watching() as watch:
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(10**6):
            pass
    assert calls == [signal.SIGINT]
    assert watch.raised is None


@pytest.mark.parametrize("action", [signal.SIG_IGN, signal.SIG_DFL])
def test_an_ignored_or_default_sigint_is_left_in_place(action):
    """A sweep's workers ignore SIGINT (the parent stops them); the default action ends
    the process, which no handler should turn into an exception."""
    signal.signal(signal.SIGINT, action)
    with interrupt.watching() as watch:
        assert signal.getsignal(signal.SIGINT) == action
    assert watch.raised is None
    assert signal.getsignal(signal.SIGINT) == action


def test_off_the_main_thread_nothing_is_set():
    seen, errors = [], []

    def run():
        try:
            with interrupt.watching():
                seen.append(signal.getsignal(signal.SIGINT))
        except BaseException as exc:  # noqa: BLE001 -- reported by the main thread
            errors.append(exc)

    t = threading.Thread(target=run)
    t.start()
    t.join(timeout=10)
    assert not t.is_alive()
    assert seen == [signal.default_int_handler]
    assert errors == []
