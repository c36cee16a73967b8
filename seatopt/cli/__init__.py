"""The ``seatopt`` command: its parser, its one error path and its verbs.

Each verb lives in a module of this package (:data:`~seatopt.cli.options.VERBS`) with a
``register(subparsers)`` and a handler; a verb's module, and with it what the verb needs
(cvxpy, CasADi, matplotlib), is imported only when that verb is used, so that
``seatopt --help`` and the quick verbs start quickly.  This package is the only part of
seatopt that imports argparse.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
import traceback
from pathlib import Path

from .. import __version__
from .options import VERBS

__all__ = ["main"]

# Verbs whose --out names a file, not a folder.
_OUT_IS_FILE = {"fit-pulse"}


def _parser(verb: str | None = None) -> argparse.ArgumentParser:
    """The command's parser, with the full parser of ``verb`` only (the other verbs are
    listed with their help line but not loaded)."""
    ap = argparse.ArgumentParser(
        prog="seatopt",
        description="Crash-survival sizing of aircraft seats, after NACA Report 1332.",
    )
    ap.add_argument("--version", action="version", version=f"seatopt {__version__}")
    ap.add_argument(
        "--debug", action="store_true", help="show the traceback of an error (before the verb)"
    )
    sub = ap.add_subparsers(dest="verb", metavar="VERB")
    for name, (module, help_text) in VERBS.items():
        if name == verb:
            importlib.import_module(f"{__name__}.{module}").register(sub)
        else:
            sub.add_parser(name, help=help_text)
    return ap


def _check_out(out: str, is_file: bool, flag: str = "--out") -> None:
    """Refuse an output path that cannot be written, before any work and without leaving
    anything: a folder that is a file (or the reverse), one under a file or a folder
    without write permission, or one on a file system that takes no new file there (a
    temporary file is made and removed at once)."""
    from ..problem import ProblemError

    path = Path(out)
    folder = path.parent if is_file else path
    if is_file and path.is_dir():
        raise ProblemError(f"{flag} {out}: is a folder; give the file to write")
    there = folder
    while not there.exists() and there != there.parent:
        there = there.parent
    if not there.is_dir():
        raise ProblemError(f"{flag} {out}: {there} is a file; give a folder to write into")
    if not os.access(there, os.W_OK | os.X_OK):
        raise ProblemError(f"{flag} {out}: no permission to write into {there}")
    try:  # what the permissions allow, the file system may not (read-only, /proc)
        with tempfile.TemporaryFile(dir=there):
            pass
    except OSError as exc:
        raise ProblemError(f"{flag} {out}: cannot write into {there} ({exc.strerror})") from None


def _internal_error(exc: BaseException, debug: bool) -> int:
    """A fault of seatopt's own: one line and a request to report it; the traceback only
    with ``--debug``."""
    if debug:
        traceback.print_exception(exc)
    where = "" if debug else " (run again with --debug for the traceback)"
    print(
        f"seatopt: internal error, please report it with the command and problem file{where}: "
        f"{type(exc).__name__}: {exc}",
        file=sys.stderr,
    )
    return 1


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    The library refuses a bad value with a ``ValueError`` that says why; a file that
    cannot be read or written is an ``OSError``: both are the user's to fix.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program's name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0 on success, 2 for a mistake in what the user gave (the message
        names the file, key or flag, the value and the rule), 1 for seatopt's own fault,
        130 when interrupted.  A verb may also return 1 for an answer that is not a
        success (a seat that broke, an optimum not verified).
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    verb = next((a for a in argv if not a.startswith("-")), None)
    ap = _parser(verb)
    args = ap.parse_args(argv)
    if not getattr(args, "func", None):
        ap.print_help()
        return 2
    try:
        if getattr(args, "out", None):
            _check_out(args.out, args.verb in _OUT_IS_FILE)
        if getattr(args, "plot", None):
            _check_out(args.plot, True, "--plot")
        return args.func(args)
    except KeyboardInterrupt:
        # A sweep keeps its finished points (its checkpoint); a single solve has none.
        print("seatopt: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of the output went away (``seatopt pulses | head``): not an error to
        # report; stdout goes to devnull so that the interpreter's final flush is quiet.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # as a shell reports a process ended by SIGPIPE
    except (ValueError, OSError) as exc:
        if args.debug:
            traceback.print_exception(exc)
        print(f"seatopt: {_user_message(exc)}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - the one place that turns a fault into a report
        return _internal_error(exc, args.debug)


def _user_message(exc: ValueError | OSError) -> str:
    if isinstance(exc, OSError) and exc.filename is not None:
        return f"{exc.filename}: {exc.strerror or exc}"
    return str(exc)
