"""Shared fixtures and constants for the unit, pulse, seat and bad-input tests.

The constants are the exact definitions (NIST SP 811), typed here so that no expected value
comes from the code under test.
"""

from __future__ import annotations

import signal
from pathlib import Path

import pytest

FT = 0.3048  # m per international foot (exact)
INCH = 0.0254  # m per inch (exact)
LB = 0.45359237  # kg per avoirdupois pound (exact)
G_STD = 9.80665  # m/s², standard gravity (exact)
LBF = LB * G_STD  # N per pound-force (exact by definition)


@pytest.fixture
def write_csv(tmp_path: Path):
    """Write ``text`` to a CSV file in a temporary directory and return its path."""
    counter = iter(range(10**6))

    def _write(text: str, name: str | None = None) -> Path:
        path = tmp_path / (name or f"data{next(counter)}.csv")
        path.write_text(text)
        return path

    return _write


@pytest.fixture
def default_sigint():
    """Python's own SIGINT handler for the test, whatever the runner started with (a
    background job in a non-interactive shell starts with SIGINT ignored)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)
