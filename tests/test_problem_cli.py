"""Problem files and the command line."""

import json
import math
import subprocess
import sys

import pytest

from seatopt import __version__
from seatopt.cli import main
from seatopt.problem import ProblemError, build_pulse, build_seat, load

G = 9.80665
LB = 0.45359237


def test_shipped_problem_loads_with_units():
    """28 g at 200 lb is 5600 lbf-ish: F_d = 28·g·200 lb exactly; 11.5 Hz → k = (2πf)²m."""
    p = load("problems/transport-80.toml")
    seat = build_seat(p)
    m = 200 * LB
    assert p.occupant.mass == pytest.approx(m, rel=1e-12)
    assert seat.strength == pytest.approx(28 * G * m, rel=1e-12)
    assert seat.stiffness == pytest.approx((2 * math.pi * 11.5) ** 2 * m, rel=1e-12)
    assert seat.break_stroke == pytest.approx(0.3048, rel=1e-12)
    assert build_pulse(p).peak == pytest.approx(33 * G, rel=1e-9)  # 18 g + 15 g on the dwell


def test_cli_simulate_worked_example(tmp_path, capsys):
    """With the plateau equal to the strength the holding force can never exceed F_d, and
    the 33 g pulse drives this 28 g seat past yield, so the peak is exactly 28 g and the
    energy beyond the elastic limit is F_d·(x_max − x_d) (a flat plateau)."""
    code = main(["simulate", "problems/transport-80.toml", "--json", "--out", str(tmp_path)])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["peak_g"] == pytest.approx(28.0, rel=1e-9)
    m = 200 * LB
    f_d = 28 * G * m
    x_d = f_d / ((2 * math.pi * 11.5) ** 2 * m)
    assert out["post_elastic_energy_J"] == pytest.approx(
        f_d * (out["max_stroke_m"] - x_d), rel=1e-9
    )
    assert not out["broke"]
    assert (tmp_path / "time-history.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "simulation.json").read_text())["peak_g"] == out["peak_g"]


def test_the_time_history_comes_as_csv_and_in_the_format_asked(tmp_path, capsys):
    """simulate --out writes the time history as CSV beside the figure: its columns are
    the run's (the largest distortion is the run's stroke; the occupant's peak is the
    28 g of this seat, as above), its energies balance (work of the floor = kinetic +
    stored + plastic + viscous, the energy equation) and --format svg / pdf write those
    formats (their files' magic)."""
    import numpy as np

    for fmt, magic in (("svg", b"<?xml"), ("pdf", b"%PDF")):
        out = tmp_path / fmt
        argv = ["simulate", "problems/transport-80.toml", "--out", str(out), "--format", fmt]
        assert main(argv) == 0
        assert (out / f"time-history.{fmt}").read_bytes().startswith(magic)
    capsys.readouterr()
    table = np.genfromtxt(tmp_path / "svg" / "time-history.csv", delimiter=",", names=True)
    summary = json.loads((tmp_path / "svg" / "simulation.json").read_text())
    assert table["distortion_m"].max() == pytest.approx(summary["max_stroke_m"], rel=1e-6)
    assert table["occupant_deceleration_g"].max() == pytest.approx(28.0, rel=1e-6)
    balance = table["kinetic_energy_J"] + table["stored_energy_J"] + table["plastic_work_J"]
    balance += table["viscous_work_J"]
    scale = table["work_of_the_floor_J"].max()
    assert np.max(np.abs(table["work_of_the_floor_J"] - balance)) < 1e-6 * scale


def test_version_and_help():
    res = subprocess.run(
        [sys.executable, "-m", "seatopt.cli", "--version"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert __version__ in res.stdout
    res = subprocess.run(
        [sys.executable, "-m", "seatopt.cli", "--help"], capture_output=True, text=True, check=True
    )
    assert "simulate" in res.stdout and "pulses" in res.stdout


def _write(tmp_path, text):
    path = tmp_path / "p.toml"
    path.write_text(text)
    return path


BASE = """
[seat]
law = "elastic-plastic"
strength = "{strength}"
natural_frequency = "11.5 Hz"
[pulse]
kind = "table_i"
"""


@pytest.mark.parametrize(
    "text, fragment",
    [
        (BASE.format(strength="12 kg"), "seat.strength"),
        (BASE.format(strength="28 g") + "colour = 'red'\n", "pulse.colour: unknown key"),
        (
            BASE.format(strength="28 g").replace('natural_frequency = "11.5 Hz"', ""),
            "exactly one of stiffness, natural_frequency, design_distortion",
        ),
        (BASE.format(strength="28 g").replace("11.5 Hz", "-3 Hz"), "seat.natural_frequency"),
        ("[seat]\nlaw = 'rubber'\n[pulse]\nkind = 'table_i'\n", "seat.law"),
        (BASE.format(strength="28 g") + "delta_v = '77 ft/s'\n", "is not a Table I column"),
        ("this is not toml", "not valid TOML"),
        (BASE.format(strength="28 g") + "kind2 = 1\n", "unknown key"),
    ],
)
def test_bad_problem_files_name_file_key_and_rule(tmp_path, text, fragment):
    path = _write(tmp_path, text)
    with pytest.raises(ProblemError) as info:
        load(path)
    assert str(path) in str(info.value)
    assert fragment in str(info.value)


def test_cli_reports_bad_file_without_traceback(tmp_path, capsys):
    path = _write(tmp_path, BASE.format(strength="12 kg"))
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "seat.strength" in err and "Traceback" not in err


SIZING = """
[occupant]
mass = "200 lb"
[axes.vertical]
law = "crushable"
crush_force = {{ min = "{lo}", max = "30 g" }}
stroke_limit = "8 in"
[[load_cases]]
name = "drop"
axis = "vertical"
weight = false
pulse = {{ kind = "half_sine", peak = "30 g", duration = "0.03 s" }}
"""


def test_sizing_file_builds_the_problem(tmp_path):
    """Bounds in g are multiples of the occupant's weight; the vertical axis defaults to the
    report's 20 g tolerance; the stroke limit is read with its unit."""
    from seatopt.problem import build_sizing, load_sizing
    from seatopt.sizing import Var

    path = _write(tmp_path, SIZING.format(lo="5 g"))
    sizing = build_sizing(load_sizing(path))
    (axis,) = sizing.axes
    m = 200 * LB
    var = axis.params["crush_force"]
    assert isinstance(var, Var)
    assert (var.lo, var.hi) == pytest.approx((5 * G * m, 30 * G * m), rel=1e-12)
    assert axis.stroke_limit == pytest.approx(8 * 0.0254, rel=1e-12)
    assert axis.peak_limit == pytest.approx(20 * G, rel=1e-12)
    assert sizing.load_cases[0].weight is False
    assert sizing.polish is False
    path = _write(tmp_path, SIZING.format(lo="5 g") + "[options]\npolish = true\n")
    assert build_sizing(load_sizing(path)).polish is True


def test_polish_must_be_a_boolean(tmp_path):
    from seatopt.problem import load_sizing

    path = _write(tmp_path, SIZING.format(lo="5 g") + "[options]\npolish = 3\n")
    with pytest.raises(ProblemError) as info:
        load_sizing(path)
    assert "options.polish" in str(info.value) and str(path) in str(info.value)


@pytest.mark.parametrize(
    "lo, fragment",
    [
        ("40 g", "axes.vertical.crush_force: min must be below max (got min = '40 g'"),
        ("12 kg", "axes.vertical.crush_force.min"),
    ],
)
def test_bad_sizing_file_names_the_key(tmp_path, lo, fragment):
    from seatopt.problem import load_sizing

    path = _write(tmp_path, SIZING.format(lo=lo))
    with pytest.raises(ProblemError) as info:
        load_sizing(path)
    assert fragment in str(info.value) and str(path) in str(info.value)


def test_cli_solve_shipped_problem(tmp_path, capsys):
    """The shipped least-peak problem solves to a verified optimum that respects its 1 ft
    stroke and lies above the limiting-performance bound (no seat can beat the LP)."""
    from seatopt import bounds, pulses

    code = main(["solve", "problems/min-peak-transport-80.toml", "--json", "--out", str(tmp_path)])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["status"] == "optimal" and out["verified"]
    (case,) = out["load_cases"]
    assert case["max_stroke_m"] <= 0.3048
    limit = bounds.peak_bound(pulses.table_i("transport", 80), "12 in", dt=5e-4, scheme="relaxed")
    assert out["objective"]["value"] >= limit.peak_g
    assert (tmp_path / "result.json").exists() and (tmp_path / "time-history-1.png").exists()
    assert (tmp_path / "time-history-1.csv").read_text().startswith("time (s),")


def test_cli_solve_interrupted_exits_130(tmp_path, capsys, monkeypatch):
    """Ctrl-C (KeyboardInterrupt out of the solve, see seatopt.interrupt) ends `seatopt
    solve` with the shell's status for SIGINT, 128 + 2, a one-line message and no
    traceback; a single solve has nothing finished to write."""
    import seatopt.sizing

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(seatopt.sizing, "solve", interrupted)
    out = tmp_path / "out"
    code = main(["solve", "problems/min-peak-transport-80.toml", "--out", str(out)])
    assert code == 130
    assert capsys.readouterr().err.strip() == "seatopt: interrupted"
    assert not out.exists()
