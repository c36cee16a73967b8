"""Tests of seatopt.studies.executor: executors agree, checkpoints survive interruption and
tearing, atomic writes never leave a half-written file, the progress bar's arithmetic.

Expected values are closed forms (square roots of perfect squares, ETA = remaining / rate
for a clock the test drives), never the code's own output.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import multiprocessing
import os
import signal
import stat
import threading
from pathlib import Path

import pytest

from seatopt import files
from seatopt.cli.options import add_arguments, executor_from_args
from seatopt.files import write_atomic
from seatopt.studies import executor as ex_mod
from seatopt.studies.executor import (
    Checkpoint,
    CheckpointError,
    Executor,
    Progress,
    sweep,
)

ITEMS = [0, 1, 4, 9, 16, -1, 25, 36]  # -1: math.sqrt raises ValueError


def _root(x: int) -> dict:
    """A point: the square root (exact for these perfect squares)."""
    return {"x": x, "root": math.sqrt(x)}


def _expected() -> dict:
    return {str(i): {"x": x, "root": float(round(x**0.5))} for i, x in enumerate(ITEMS) if x >= 0}


def _marked_root(item: tuple[str, int]) -> dict:
    """A point that leaves a file behind, so that a test can count how often it ran."""
    folder, x = item
    (Path(folder) / f"ran_{x}_{os.getpid()}_{os.urandom(4).hex()}").touch()
    return _root(x)


def _check(res) -> None:
    assert res.done == _expected()
    assert list(res.failed) == ["5"]
    assert "ValueError: math domain error" in res.failed["5"]
    assert not res.interrupted


# --------------------------------------------------------------------------- executors


def test_same_results_in_process_in_processes_and_on_dask(tmp_path):
    """workers=1, workers=2 and a Dask LocalCluster give the same done/failed sets, and the
    failing item never stops the sweep."""
    distributed = pytest.importorskip("distributed")
    _check(sweep(_root, ITEMS))
    with Executor(workers=2) as ex:
        assert ex.kind == "processes"
        _check(sweep(_root, ITEMS, executor=ex))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        with Executor(dask=cluster.scheduler_address) as ex:
            assert ex.kind == "dask"
            _check(sweep(_root, ITEMS, executor=ex, checkpoint=tmp_path / "c.jsonl"))


def _pids(folder: Path, x: int) -> set[int]:
    return {int(p.name.split("_")[2]) for p in folder.glob(f"ran_{x}_*")}


def test_processes_run_elsewhere(tmp_path):
    """With workers=2, once the workers are up, the points run in processes other than
    this one."""
    with Executor(workers=2) as ex:
        ex._starter.join(timeout=120)
        assert not ex.starting
        sweep(_marked_root, [(str(tmp_path), x) for x in (1, 4, 9)], executor=ex)
    pids = {int(p.name.split("_")[2]) for p in tmp_path.glob("ran_*")}
    assert pids and os.getpid() not in pids


def _dies_on_nine(x: int) -> dict:
    """A point whose worker process dies on 9 (as if killed or out of memory)."""
    if x == 9 and multiprocessing.parent_process() is not None:
        os._exit(3)
    return _root(x)


def test_a_worker_that_dies_fails_the_pending_points_and_resume_computes_them(tmp_path):
    """A dead worker breaks the pool: the sweep returns instead of raising, the points it
    could not finish are failed with the pool's error (never silently dropped), those done
    are checkpointed, and ``resume`` in this process computes exactly the failed ones."""
    ck = tmp_path / "points.jsonl"
    items = [1, 4, 9, 16, 25, 36]
    with Executor(workers=2) as ex:
        ex._starter.join(timeout=120)  # every point goes to a worker
        res = sweep(_dies_on_nine, items, executor=ex, checkpoint=ck)
    assert "2" in res.failed and "BrokenProcessPool" in res.failed["2"]
    assert set(res.done) | set(res.failed) == {str(i) for i in range(len(items))}
    again = sweep(_dies_on_nine, items, checkpoint=ck, resume=True)
    assert again.resumed == len(res.done) and not again.failed
    assert [again.done[str(i)]["root"] for i in range(len(items))] == [1, 2, 3, 4, 5, 6]


_RELEASE = threading.Event()


def _release_after(item: tuple[str, int]) -> dict:
    """A point that lets the held-back workers start once it has run."""
    out = _marked_root(item)
    _RELEASE.set()
    return out


def test_first_points_run_here_while_the_workers_start(tmp_path, monkeypatch):
    """While the worker processes start, the sweep runs points in this process instead of
    waiting.  The workers' start is held back until the first point has run, so that
    point is certainly run here; the results are those of an in-process sweep."""
    real = ex_mod._start_workers

    def held_back(pool, workers):
        _RELEASE.wait(timeout=60)
        real(pool, workers)

    _RELEASE.clear()
    monkeypatch.setattr(ex_mod, "_start_workers", held_back)
    items = [(str(tmp_path), x) for x in ITEMS]
    with Executor(workers=2) as ex:
        assert ex.starting
        res = sweep(_release_after, items, executor=ex)
    _check(res)
    assert _pids(tmp_path, ITEMS[0]) == {os.getpid()}


def test_local_future_interface():
    """submit/result/done/cancel in this process: the call runs when its result is needed."""
    ex = Executor()
    fut = ex.submit(_root, 9)
    assert not fut.done()
    assert fut.result() == {"x": 9, "root": 3.0}
    assert fut.done()
    later = ex.submit(_root, 4)
    assert later.cancel() and later.done()
    with pytest.raises(RuntimeError, match="cancelled"):
        later.result()
    with pytest.raises(ValueError, match="math domain error"):
        ex.submit(_root, -4).result()


def test_bad_executor_arguments():
    with pytest.raises(ValueError, match="workers must be a whole number"):
        Executor(workers=0)
    with pytest.raises(ValueError, match="keys must be unique, 'a' is repeated"):
        sweep(_root, [1, 4], keys=["a", "a"])
    with pytest.raises(ValueError, match="3 keys for 2 items"):
        sweep(_root, [1, 4], keys=["a", "b", "c"])


# --------------------------------------------------------------------------- checkpoints


class _Interrupting:
    """Raises KeyboardInterrupt (as Ctrl-C would) when it meets item ``at``."""

    def __init__(self, at: int):
        self.at = at
        self.calls: list[int] = []

    def __call__(self, x: int) -> dict:
        if x == self.at:
            raise KeyboardInterrupt
        self.calls.append(x)
        return _root(x)


def test_interrupt_then_resume_in_process(tmp_path):
    """Ctrl-C at the fourth item keeps the three done (checkpointed); resuming computes only
    the rest and ends with the same set as an uninterrupted sweep."""
    ck = tmp_path / "points.jsonl"
    first = _Interrupting(at=9)
    res = sweep(first, ITEMS, checkpoint=ck)
    assert res.interrupted
    assert first.calls == [0, 1, 4]
    assert set(res.done) == {"0", "1", "2"}
    assert set(Checkpoint(ck).load()) == {"0", "1", "2"}

    second = _Interrupting(at=None)
    res = sweep(second, ITEMS, checkpoint=ck, resume=True)
    assert second.calls == [9, 16, -1, 25, 36]  # -1 runs and fails; nothing done reruns
    assert res.resumed == 3
    _check(res)
    assert list(res.done) == [k for k in map(str, range(len(ITEMS))) if k != "5"]


def test_interrupt_then_resume_in_processes(tmp_path, monkeypatch):
    """Ctrl-C arriving in the parent (here raised from the progress bar's update after the
    third finished point) cancels what is pending; resume=True recomputes none of the
    checkpointed points."""
    ck = tmp_path / "points.jsonl"
    runs = tmp_path / "runs"
    runs.mkdir()
    items = [(str(runs), x) for x in ITEMS]
    real_update = Progress.update
    seen = []

    def interrupting_update(self, n=1):
        real_update(self, n)
        seen.append(n)
        if len(seen) == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(Progress, "update", interrupting_update)
    with Executor(workers=2) as ex:
        res = sweep(_marked_root, items, executor=ex, checkpoint=ck)
    monkeypatch.setattr(Progress, "update", real_update)
    assert res.interrupted
    saved = Checkpoint(ck).load()
    assert set(saved) == set(res.done) and len(res.done) + len(res.failed) == 3

    # Count the runs the resumed sweep makes: points not saved, and nothing else.
    for p in runs.iterdir():
        p.unlink()
    with Executor(workers=2) as ex:
        res = sweep(_marked_root, items, executor=ex, checkpoint=ck, resume=True)
    _check(res)
    ran = sorted(int(p.name.split("_")[1]) for p in runs.iterdir())
    assert ran == sorted(x for i, x in enumerate(ITEMS) if str(i) not in saved)


def test_without_resume_the_checkpoint_starts_afresh(tmp_path):
    ck = Checkpoint(tmp_path / "points.jsonl")
    ck.add("old", 1)
    sweep(_root, [4], checkpoint=ck)
    assert ck.load() == {"0": {"x": 4, "root": 2.0}}


def test_checkpointed_results_equal_resumed_results(tmp_path):
    """A tuple result comes back as a list from JSON; a fresh checkpointed sweep returns the
    same (JSON) form, so resumed and fresh runs are indistinguishable."""
    ck = tmp_path / "points.jsonl"
    fresh = sweep(_pair, [3], checkpoint=ck)
    resumed = sweep(_pair, [3], checkpoint=ck, resume=True)
    assert fresh.done == resumed.done == {"0": [3, 9]}


def _pair(x: int) -> tuple[int, int]:
    return (x, x * x)


def test_torn_last_line_is_ignored_and_cut(tmp_path):
    """A write interrupted mid-line leaves a line without its newline: load ignores it, and
    the next add starts on a clean line."""
    path = tmp_path / "points.jsonl"
    path.write_text('{"key": "a", "result": 1}\n{"key": "b", "result": [2, 3]}\n{"key": "c", "re')
    ck = Checkpoint(path)
    assert ck.load() == {"a": 1, "b": [2, 3]}
    ck.add("c", {"v": 4.5})
    assert Checkpoint(path).load() == {"a": 1, "b": [2, 3], "c": {"v": 4.5}}
    lines = path.read_text().splitlines()
    assert [json.loads(s)["key"] for s in lines] == ["a", "b", "c"]


def test_torn_line_cut_before_the_first_add(tmp_path):
    path = tmp_path / "points.jsonl"
    path.write_text('{"key": "a", "result": 1}\n{"key": "b", "res')
    Checkpoint(path).add("b", 2)
    assert Checkpoint(path).load() == {"a": 1, "b": 2}


def test_corrupt_middle_line_is_an_error(tmp_path):
    path = tmp_path / "points.jsonl"
    path.write_text('{"key": "a", "result": 1}\nnot json\n{"key": "b", "result": 2}\n')
    with pytest.raises(CheckpointError, match=r"points.jsonl: line 2 is not a checkpoint entry"):
        Checkpoint(path).load()


def test_a_binary_file_is_refused_naming_it(tmp_path):
    """A checkpoint that is not text at all (another program's file given as --out) is
    refused naming the file and the first byte that is not UTF-8, not with a bare decode
    error."""
    path = tmp_path / "points.jsonl"
    path.write_bytes(b'{"key": "a", "result": 1}\n\x89PNG\r\n\x1a\n')
    with pytest.raises(CheckpointError, match=r"points.jsonl: not a checkpoint \(byte 0x89"):
        Checkpoint(path).load()


def test_unserialisable_result_names_the_point(tmp_path):
    with pytest.raises(TypeError, match="result of point 'p' is not JSON-serialisable"):
        Checkpoint(tmp_path / "c.jsonl").add("p", object())


# --------------------------------------------------------------------------- atomic writes


@pytest.mark.parametrize("where", ["fsync", "replace"])
def test_write_atomic_keeps_the_old_file_when_the_write_fails(tmp_path, monkeypatch, where):
    path = tmp_path / "result.json"
    path.write_text("old content")

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, where, fail)
    with pytest.raises(OSError, match="No space left"):
        write_atomic(path, "new content " * 1000)
    monkeypatch.undo()
    assert path.read_text() == "old content"
    assert [p.name for p in tmp_path.iterdir()] == ["result.json"]  # no temporary left


def test_write_atomic_text_bytes_and_mode(tmp_path):
    """Text is UTF-8; the new file gets the mode a plain open() gives (0666 minus umask)."""
    write_atomic(tmp_path / "a.txt", "ΔV 24.4 m/s")
    write_atomic(tmp_path / "b.png", b"\x89PNG\r\n")
    assert (tmp_path / "a.txt").read_bytes() == "ΔV 24.4 m/s".encode()
    assert (tmp_path / "b.png").read_bytes() == b"\x89PNG\r\n"
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    mode = stat.S_IMODE((tmp_path / "a.txt").stat().st_mode)
    assert mode == stat.S_IMODE(plain.stat().st_mode)


# --------------------------------------------------------------------------- progress


class _Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_rate_and_eta_in_a_log(monkeypatch):
    """100 points at one per second: after 50, rate 1/s and ETA 50 s ("0:50").  A log (not
    a terminal) gets a line when the bar first shows (1/100), one at each tenth up to
    90/100 and the final line: 11 in all."""
    clock = _Clock()
    monkeypatch.setattr(ex_mod.time, "monotonic", clock)
    out = io.StringIO()
    bar = Progress(100, "samples", min_seconds=0.0, stream=out)
    for _ in range(50):
        clock.now += 1.0
        bar.update()
    assert bar.line().endswith("50/100  50.0 % 1/s ETA 0:50")
    for _ in range(50):
        clock.now += 1.0
        bar.update()
    bar.close()
    lines = out.getvalue().splitlines()
    assert len(lines) == 11
    assert lines[0].startswith("samples: [") and " 1/100 " in lines[0]
    assert [line.split("] ")[1].split()[0] for line in lines[1:-1]] == [
        f"{n}/100" for n in range(10, 100, 10)
    ]
    assert lines[-1] == "samples: 100/100 in 1:40"
    assert "\r" not in out.getvalue()


def test_progress_redraws_in_place_on_a_terminal(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr(ex_mod.time, "monotonic", clock)
    out = _Terminal()
    with Progress(4, min_seconds=0.0, stream=out) as bar:
        for _ in range(4):
            clock.now += 0.5
            bar.update()
    text = out.getvalue()
    assert text.count("\r") == 5 and text.count("\n") == 1  # 4 redraws, 1 final line
    assert text.endswith("\r4/4 in 0:02\033[K\n")


def test_progress_stays_quiet_for_a_short_sweep():
    out = io.StringIO()
    with Progress(1000, min_seconds=60.0, stream=out) as bar:
        bar.update(1000)
    assert out.getvalue() == ""


# --------------------------------------------------------------------------- CLI options


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="seatopt robust")
    add_arguments(ap)
    return ap


def test_cli_options():
    args = _parser().parse_args(["--workers", "2", "--resume"])
    assert (args.workers, args.dask, args.resume) == (2, None, True)
    args = _parser().parse_args([])
    assert (args.workers, args.dask, args.resume) == (1, None, False)
    with executor_from_args(args) as ex:
        assert ex.kind == "local"


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--workers", "0"], "--workers: must be a whole number from 1 to"),
        (["--workers", "two"], "got 'two'"),
        (["--workers", str(ex_mod.MAX_WORKERS + 1)], f"from 1 to {ex_mod.MAX_WORKERS}, got"),
        (["--workers", "2", "--dask", "tcp://h:8786"], "not allowed with argument"),
    ],
)
def test_cli_option_errors(argv, message, capsys):
    with pytest.raises(SystemExit):
        _parser().parse_args(argv)
    assert message in capsys.readouterr().err


def _state(pid: int) -> str | None:
    """A process's state letter from /proc (None: gone)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return ""


def _children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except (FileNotFoundError, ProcessLookupError):
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


_KILLED_PARENT = """
import sys, time
from seatopt.studies.executor import Executor
if __name__ == "__main__":
    ex = Executor(workers=2)
    ex._starter.join(timeout=120)
    print("up", flush=True)
    time.sleep(600)
"""


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux's /proc")
def test_workers_end_when_their_parent_is_killed():
    """SIGKILL of the process that started a pool (no shutdown runs): its workers, idle
    on the task queue, end within seconds instead of staying forever (they did, and the
    fork server with them).  The workers are the fork server's children."""
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-c", _KILLED_PARENT], stdout=subprocess.PIPE)
    try:
        assert proc.stdout.readline().strip() == b"up"
        servers = [c for c in _children(proc.pid) if "forkserver" in _cmdline(c)]
        workers = [w for s in servers for w in _children(s)]
        assert len(workers) == 2
    finally:
        proc.kill()
        proc.wait()
    left = workers + servers
    try:
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and any(_state(p) not in (None, "Z") for p in left):
            time.sleep(0.1)
        assert [p for p in left if _state(p) not in (None, "Z")] == []
    finally:
        for pid in left:  # whatever the outcome, leave no process behind
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)


def test_a_checkpoint_resumes_only_its_own_study(tmp_path):
    """Points saved for one study (problem content, options, version) come back for the
    same study; another problem's file, another option or a file that records no study is
    refused, naming what differs, before any point is read."""
    from seatopt.provenance import study

    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    a.write_text('title = "a"\n')
    b.write_text('title = "b"\n')
    path = tmp_path / "points.jsonl"
    mine = study(a, {"points": 12})
    cp = Checkpoint(path, mine)
    cp.clear()
    cp.add("p0", {"value": 1.0})
    assert Checkpoint(path, study(a, {"points": 12})).load() == {"p0": {"value": 1.0}}
    with pytest.raises(CheckpointError, match="another study: the problem file's content"):
        Checkpoint(path, study(b, {"points": 12})).load()
    with pytest.raises(CheckpointError, match=r"option points \(12 then, 8 now\)"):
        Checkpoint(path, study(a, {"points": 8})).load()
    bare = tmp_path / "bare.jsonl"
    Checkpoint(bare).add("p0", {"value": 1.0})
    with pytest.raises(CheckpointError, match="records no study"):
        Checkpoint(bare, mine).load()


def test_pareto_resume_of_another_problem_is_refused(tmp_path, capsys):
    """The front of one problem resumed under another's name (same --out): exit 2, the
    checkpoint named and the problem file's content given as the difference."""
    from seatopt.cli import main
    from seatopt.provenance import study

    out = tmp_path / "front"
    out.mkdir()
    other = study("problems/min-peak-transport-80.toml", {"points": 12})
    Checkpoint(out / "pareto.checkpoint.jsonl", other).add("x", {"status": "error"})
    argv = ["pareto", "problems/min-peak-transport-50.toml", "--out", str(out), "--resume"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "pareto.checkpoint.jsonl" in err and "the problem file's content" in err
    assert "Traceback" not in err


def test_solve_writes_what_was_run(tmp_path):
    """result.json carries the provenance: seatopt's version, the problem path and the
    SHA-256 of its bytes (hashlib over the file, computed here independently), the date."""
    import hashlib

    from seatopt import __version__
    from seatopt.cli import main

    problem = "problems/min-peak-cargo-50.toml"
    main(["solve", problem, "--json", "--out", str(tmp_path)])
    prov = json.loads((tmp_path / "result.json").read_text())["provenance"]
    assert prov["seatopt"] == __version__ and prov["problem"] == problem
    assert prov["problem_sha256"] == hashlib.sha256(Path(problem).read_bytes()).hexdigest()
    assert prov["date"].endswith("+00:00") and prov["platform"]["python"]


def test_dask_local_starts_and_stops_its_own_cluster(tmp_path):
    """--dask local:2: a LocalCluster of 2 worker processes, the same sweep results as in
    this process, and nothing left running once the executor closes; local:0 is refused
    with the flag and the rule."""
    pytest.importorskip("distributed")
    with Executor(dask="local:2") as ex:
        assert ex.kind == "dask" and len(ex._client.scheduler_info()["workers"]) == 2
        _check(sweep(_root, ITEMS, executor=ex))
        cluster = ex._cluster
    assert ex._client is None and cluster.status.name == "closed"
    with pytest.raises(ValueError, match="--dask local:0: local:N needs a whole number N"):
        Executor(dask="local:0")
