"""Bad input: one table of (what the user does, a fragment the error message must contain).

Each fragment names the parameter (or file) and the rule broken, so a message that loses
either fails here.  Every case receives a temporary directory; CSV cases write their file
there as ``bad.csv`` and must also name that file.
"""

from __future__ import annotations

import os
import re
import shlex

import pytest

from seatopt import pulses, seats, units
from seatopt.physics.simulate import simulate


def _csv(text, read):
    """A case that writes ``text`` to tmp/bad.csv and reads it with ``read(path)``."""

    def case(tmp):
        path = tmp / "bad.csv"
        path.write_text(text)
        return read(path)

    case.file = "bad.csv"
    return case


def _problem_with_record(tmp, record: str):
    """Load a plain problem whose pulse is the CSV ``record`` (a run starts at t = 0, so a
    record that begins before it would lose what it does there)."""
    from seatopt.problem import load

    (tmp / "record.csv").write_text(record)
    toml = tmp / "record.toml"
    toml.write_text(
        '[seat]\nlaw = "elastic-plastic"\nstrength = "20 g"\nnatural_frequency = "10 Hz"\n'
        '[pulse]\nkind = "csv"\npath = "record.csv"\n'
    )
    return load(toml)


def _seat():
    return seats.Elastic(stiffness=1e5)


STATIC = "deflection (in), force (lbf)\n"
CASES = {
    # non-positive quantities
    "mass zero": (
        lambda tmp: simulate(_seat(), pulses.half_sine("10 g", "0.1 s"), mass=0),
        "mass must be positive",
    ),
    "mass negative string": (
        lambda tmp: simulate(_seat(), pulses.half_sine("10 g", "0.1 s"), mass="-1 lb"),
        "mass must be positive",
    ),
    "stiffness zero": (lambda tmp: seats.Elastic(stiffness=0.0), "stiffness must be positive"),
    "stiffness negative": (
        lambda tmp: seats.ElasticPlastic(stiffness=-1e5, strength=1e4),
        "elastic-plastic seat: stiffness must be positive",
    ),
    "stiffness k2 zero": (
        lambda tmp: seats.Duplex(stiffness=1e5, preload=1e3, soft_stiffness=0.0),
        "stiffness k2 must be positive",
    ),
    "stiffness nan": (
        lambda tmp: seats.Crushable(crush_force=1e4, stiffness=float("nan")),
        "stiffness must be positive",
    ),
    "frequency zero": (
        lambda tmp: seats.stiffness_from_frequency(0, 90.0),
        "natural frequency must be positive",
    ),
    "half-sine duration zero": (
        lambda tmp: pulses.half_sine("16 g", 0.0),
        "half-sine pulse: duration must be positive",
    ),
    "trapezoid duration negative": (
        lambda tmp: pulses.trapezoid_of_duration("16 g", "0.01 s", "-0.2 s"),
        "trapezoid pulse: duration must be positive",
    ),
    "triangle velocity zero": (
        lambda tmp: pulses.triangle("16 g", "0.09 s", 0.0),
        "velocity change must be positive",
    ),
    # inconsistent timing
    "trapezoid rise+decay > duration": (
        lambda tmp: pulses.trapezoid_of_duration("20 g", "0.15 s", "0.2 s"),
        "rise and decay (0.15 s each) exceed its duration 0.2 s",
    ),
    "triangle rise > duration": (
        lambda tmp: pulses.triangle("16 g", "0.2 s", "44 ft/s"),
        "triangle pulse: rise time 0.2 s exceeds its duration",
    ),
    # wrong units
    "duration in kg": (
        lambda tmp: pulses.half_sine("16 g", "12 kg"),
        "duration: '12 kg' has dimension [mass], but a time (s) is expected",
    ),
    "rise in kg": (
        lambda tmp: pulses.trapezoid("16 g", "12 kg", "0.1 s"),
        "rise: '12 kg' has dimension [mass], but a time",
    ),
    "stroke in kg": (
        lambda tmp: seats.Crushable(crush_force="3000 lbf", stroke="12 kg"),
        "stroke: '12 kg' has dimension [mass], but a length (m) is expected",
    ),
    "strength in lb": (
        lambda tmp: seats.ElasticPlastic(stiffness=1e5, strength="2400 lb"),
        "strength: '2400 lb' has dimension [mass], but a force (N) is expected "
        "(a pound of force is written 'lbf')",
    ),
    "peak in m/s": (
        lambda tmp: pulses.half_sine("16 m/s", 0.1),
        "peak: '16 m/s' has dimension",
    ),
    # CSV records
    "csv empty": (_csv("", pulses.from_csv), "the file is empty"),
    "csv nan": (
        _csv("time (ms), deceleration (g)\n0, 0\n10, nan\n20, 0\n", pulses.from_csv),
        "deceleration sample 1 (counting from 0) is not a finite number (NaN or inf)",
    ),
    "csv time not increasing": (
        _csv("time (ms), deceleration (g)\n0, 0\n10, 5\n10, 4\n20, 0\n", pulses.from_csv),
        "time must increase strictly, but sample 2 (0.01 s) does not exceed sample 1",
    ),
    "csv record before t = 0": (
        lambda tmp: _problem_with_record(
            tmp, "time (ms), deceleration (g)\n-100, 0\n-50, 20\n0, 0\n"
        ),
        "record.toml: pulse: the pulse starts at -0.1 s, before the run's t = 0",
    ),
    "csv header without units": (
        _csv("time, deceleration (g)\n0, 0\n1, 1\n", pulses.from_csv),
        "column 1 header 'time' has no unit",
    ),
    "csv cell not a number": (
        _csv("time (ms), deceleration (g)\n0, 0\n10, five\n", pulses.from_csv),
        "row 3, column 2 is not a number",
    ),
    "csv one sample": (
        _csv("time (ms), deceleration (g)\n0, 0\n", pulses.from_csv),
        "at least 2 samples are needed",
    ),
    "csv no acceleration column": (
        _csv("time (ms), speed (ft/s)\n0, 0\n1, 1\n", pulses.from_csv),
        "no column has a unit of acceleration",
    ),
    "static csv nan": (
        _csv(STATIC + "0, 0\n1, 10\n2, nan\n3, 10\n4, 0\n", lambda p: seats.from_static_test(p)),
        "deflection and force must be finite numbers (NaN found)",
    ),
    "static csv deflection not increasing": (
        _csv(STATIC + "0, 0\n1, 10\n1, 11\n3, 10\n4, 0\n", lambda p: seats.from_static_test(p)),
        "deflection must increase strictly",
    ),
    "static csv force in lb": (
        _csv("deflection (in), force (lb)\n0, 0\n1, 1\n", lambda p: seats.from_static_test(p)),
        "force (lb)']); a pound of force is written 'lbf'",
    ),
    # seat law rules
    "plateau above strength": (
        lambda tmp: seats.ElasticPlastic(stiffness=1e5, strength=1e4, plateau=1.2e4),
        "plateau force 12000 N exceeds the strength 10000 N",
    ),
    "break inside elastic range": (
        lambda tmp: seats.ElasticPlastic(stiffness=1e5, strength=1e4, break_stroke=0.05),
        "break stroke 0.05 m must exceed the design distortion x_d = F_d/k = 0.1 m",
    ),
    "hardening not below k": (
        lambda tmp: seats.ElasticPlastic(stiffness=1e5, strength=1e4, hardening=1e5),
        "hardening 100000 N/m must be below k",
    ),
    "crush stroke inside onset": (
        lambda tmp: seats.Crushable(crush_force=1e4, stroke=1e-4, stiffness=1e7),
        "stroke 0.0001 m must exceed the elastic onset",
    ),
    # presets
    "table column": (
        lambda tmp: pulses.table_i("transport", 100),
        "Table I: delta_v must be one of [50, 80, 130, 180] ft/s, got 100",
    ),
    "table column string": (
        lambda tmp: pulses.table_i("transport", "100 ft/s"),
        "Table I: delta_v must be one of",
    ),
    "table category": (
        lambda tmp: pulses.table_i("fighter", 80),
        "Table I: category must be 'transport' or 'cargo', got 'fighter'",
    ),
    "table direction": (
        lambda tmp: pulses.table_i("cargo", 80, direction="upward"),
        "Table I: direction must be one of",
    ),
    "table deceleration": (
        lambda tmp: pulses.table_i("cargo", 80, deceleration="third"),
        "Table I: deceleration must be 'first' or 'second', got 'third'",
    ),
    "cfr part": (lambda tmp: pulses.cfr_562(24, 1), "14 CFR 24.562 test 1 (other): no such"),
    "cfr test": (lambda tmp: pulses.cfr_562(25, 3), "14 CFR 25.562 test 3 (other): no such"),
    "a thousand secondaries": (
        lambda tmp: pulses.composite(
            pulses.half_sine("10 g", "0.1 s"),
            *(pulses.half_sine("1 g", "1 ms", f"{k * 0.1} ms") for k in range(1000)),
        ),
        "1000 secondaries, at most 20",
    ),
    "v0 not a number": (
        lambda tmp: simulate(_seat(), pulses.half_sine("10 g", "0.1 s"), v0=float("nan")),
        "v0 must be finite",
    ),
    "a 1e30 g pulse": (
        lambda tmp: simulate(_seat(), pulses.half_sine("1e30 g", "0.1 s")),
        "exceeds 1000 g",
    ),
    "a 10 g occupant": (
        lambda tmp: simulate(_seat(), pulses.half_sine("10 g", "0.1 s"), mass="10 g"),
        "outside 1–1000 kg",
    ),
    "cfr first-row outside part 23": (
        lambda tmp: pulses.cfr_562(25, 2, "first-row"),
        "seat 'first-row' exists for part 23 only",
    ),
    "cfr unknown seat": (
        lambda tmp: pulses.cfr_562(23, 1, "aft"),
        "14 CFR 23.562 test 1 (aft): no such pulse",
    ),
}


@pytest.mark.parametrize(("call", "fragment"), list(CASES.values()), ids=list(CASES))
def test_bad_input_is_refused_with_a_clear_message(tmp_path, call, fragment):
    with pytest.raises(ValueError) as info:  # UnitError is a ValueError
        call(tmp_path)
    message = str(info.value)
    assert fragment in message
    if getattr(call, "file", None):
        assert call.file in message  # CSV errors name the file


def test_unit_errors_are_unit_error():
    with pytest.raises(units.UnitError):
        pulses.half_sine("16 g", "12 kg")
    with pytest.raises(units.UnitError):
        seats.Crushable(crush_force="3000 lbf", stroke="12 kg")


# ----------------------------------------------------------------------------- the command
# Each case: the command line (``{tmp}`` is the case's folder, holding ``afile``, a file;
# ``latin1.toml``, non-UTF-8 (è is byte 0xe8 in Latin-1); ``deep.toml``, 500 brackets deep;
# ``r.csv``, a record; ``light.toml``, ``hard.toml``: a 200 g occupant, a 20,000 g pulse;
# ``massless.toml``: least mass with no mass model), and fragments that the one line on
# stderr must contain: the flag or file, the value and the rule.  Every case exits 2.
SIZING_P = "problems/min-peak-transport-80.toml"
PLAIN_P = "problems/transport-80.toml"
CLI_CASES = {
    "solve --out is a file": (f"solve {SIZING_P} --out {{tmp}}/afile", ["--out", "is a file"]),
    "simulate --out is a file": (f"simulate {PLAIN_P} --out {{tmp}}/afile", ["--out", "afile"]),
    "pareto --out under a file": (f"pareto {SIZING_P} --out {{tmp}}/afile/x", ["--out", "afile"]),
    "robust --out is a file": (f"robust {SIZING_P} --out {{tmp}}/afile", ["--out", "is a file"]),
    "report --out is a file": (f"report {SIZING_P} --out {{tmp}}/afile", ["--out", "is a file"]),
    "design-chart --out is a file": (f"design-chart {SIZING_P} --out {{tmp}}/afile", ["--out"]),
    "fit-pulse --out is a folder": ("fit-pulse {tmp}/r.csv --out {tmp}", ["--out", "is a folder"]),
    "fit-pulse --plot is a folder": (
        "fit-pulse {tmp}/r.csv --out {tmp}/f.toml --plot {tmp}",
        ["--plot", "is a folder"],
    ),
    "pareto --points 0": (f"pareto {SIZING_P} --points 0", ["--points", "'0'", "from 2 to"]),
    "pareto --points huge": (f"pareto {SIZING_P} --points 1000000000", ["--points", "2 to 200"]),
    "pareto --points word": (f"pareto {SIZING_P} --points many", ["--points", "'many'"]),
    "report --points 1": (f"report {SIZING_P} --points 1", ["--points", "'1'"]),
    "robust --workers 1000": (f"robust {SIZING_P} --workers 1000", ["--workers", "'1000'"]),
    "robust --workers 0": (f"robust {SIZING_P} --workers 0", ["--workers", "'0'"]),
    "robust --samples -5": (f"robust {SIZING_P} --samples -5", ["--samples", "'-5'"]),
    "robust --seed -1": (f"robust {SIZING_P} --seed -1", ["--seed", "'-1'", "≥ 0"]),
    "fit-pulse a record in absurd g": (
        "fit-pulse {tmp}/huge.csv",
        ["huge.csv", "1e+300 g", "exceeds 1000 g"],
    ),
    "fit-pulse a row with a value too many": (
        "fit-pulse {tmp}/wide.csv",
        ["wide.csv", "row 11", "3 values", "2 columns"],
    ),
    "fit-pulse --max-secondaries -1": (
        "fit-pulse {tmp}/r.csv --max-secondaries -1",
        ["--max-secondaries", "'-1'", "0 to 8"],
    ),
    "bound --stroke in kg": (f"bound {PLAIN_P} --stroke '12 kg'", ["--stroke", "12 kg", "length"]),
    "bound --stroke bare number": (f"bound {PLAIN_P} --stroke 0.3048", ["--stroke", "dimension"]),
    "bound --stroke 0 in": (f"bound {PLAIN_P} --stroke '0 in'", ["stroke must be positive"]),
    "bound --peak 0 g": (f"bound {PLAIN_P} --peak '0 g'", ["peak must be positive"]),
    "solve a missing file": ("solve {tmp}/none.toml", ["none.toml", "cannot read"]),
    "solve a non-UTF-8 file": ("solve {tmp}/latin1.toml", ["latin1.toml", "not UTF-8", "0xe8"]),
    "solve a 500-deep file": ("solve {tmp}/deep.toml", ["deep.toml", "nested too deeply"]),
    "simulate a folder": ("simulate {tmp}", ["cannot read"]),
    "an occupant in grams": ("simulate {tmp}/light.toml", ["occupant.mass", "0.2 kg", "1000 kg"]),
    "a pulse in m/s² read as g": ("simulate {tmp}/hard.toml", ["pulse", "2e+04 g", "1000 g"]),
    "least mass without a mass model": (
        "solve {tmp}/massless.toml",
        ["massless.toml", "objective.mass_model", "0 kg"],
    ),
    "a front of mass without a mass model": (
        f"pareto {SIZING_P} --y mass --x stroke",
        ["--x/--y", "mass_model", "0 kg"],
    ),
}

# Every verb that reads a file: a missing one and one that is not UTF-8, named.
for _verb in ("simulate", "solve", "pareto", "report", "robust", "bound", "fit-pulse",
              "design-chart"):  # fmt: skip
    CLI_CASES[f"{_verb} a missing file"] = (f"{_verb} {{tmp}}/none.toml", ["none.toml", "read"])
    CLI_CASES[f"{_verb} a non-UTF-8 file"] = (f"{_verb} {{tmp}}/latin1.toml", ["latin1", "UTF-8"])
CLI_CASES.update({
    "simulate a sizing problem": (f"simulate {SIZING_P}", ["a sizing problem", "seatopt solve"]),
    "solve a plain problem": (f"solve {PLAIN_P}", ["not a sizing problem", "seatopt simulate"]),
    "pareto --range in kg": (f"pareto {SIZING_P} --range '1 kg' '2 kg'", ["--range[0]", "length"]),
    "fit-pulse --cfc 7": ("fit-pulse {tmp}/r.csv --cfc 7", ["--cfc", "7", "60, 180, 600, 1000"]),
    "robust --seed x": (f"robust {SIZING_P} --seed x", ["--seed", "'x'"]),
    "charts --out is a file": ("charts --out {tmp}/afile", ["--out", "is a file"]),
    "--dask local:0": (f"robust {SIZING_P} --dask local:0", ["--dask local:0", "1 to"]),
    "bound without --stroke or --peak": (f"bound {PLAIN_P}", ["--stroke", "--peak"]),
    "bound --dt coarser than the pulse": (
        f"bound {SIZING_P} --dt '1 s'", ["--dt", "'1 s'", "too coarse", "steps across it"]
    ),
    "robust --resume without --out": (f"robust {SIZING_P} --resume", ["--resume", "--out"]),
})  # fmt: skip

PLAIN = """
[occupant]
mass = "{mass}"
[seat]
law = "elastic"
natural_frequency = "10 Hz"
[pulse]
kind = "half_sine"
peak = "{peak}"
duration = "0.1 s"
"""

MASSLESS = """
[axes.longitudinal]
law = "elastic-plastic"
strength = { min = "8 g", max = "40 g" }
natural_frequency = "12 Hz"
[[load_cases]]
name = "c"
axis = "longitudinal"
pulse = { kind = "half_sine", peak = "20 g", duration = "0.1 s" }
[objective]
minimize = "mass"
"""


def _run_cli(argv: list[str], capsys) -> tuple[int, str]:
    from seatopt.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    return code, capsys.readouterr().err


@pytest.mark.parametrize(("line", "fragments"), list(CLI_CASES.values()), ids=list(CLI_CASES))
def test_a_bad_command_exits_2_with_one_clear_line(tmp_path, capsys, line, fragments):
    (tmp_path / "afile").write_text("")
    (tmp_path / "latin1.toml").write_bytes('title = "siège"\n'.encode("latin-1"))
    (tmp_path / "deep.toml").write_text("a = " + "[" * 500 + "]" * 500 + "\n")
    (tmp_path / "r.csv").write_text("time (ms), a (g)\n0, 0\n1, 1\n2, 0\n")
    rows = [f"{i}, {1e300 if 5 < i < 15 else 0}" for i in range(20)]
    (tmp_path / "huge.csv").write_text("time (ms), a (g)\n" + "\n".join(rows) + "\n")
    rows = [f"{i}, {i % 7}" + (", 3" if i == 9 else "") for i in range(20)]
    (tmp_path / "wide.csv").write_text("time (ms), a (g)\n" + "\n".join(rows) + "\n")
    (tmp_path / "light.toml").write_text(PLAIN.format(mass="200 g", peak="20 g"))
    (tmp_path / "hard.toml").write_text(PLAIN.format(mass="200 lb", peak="20000 g"))
    (tmp_path / "massless.toml").write_text(MASSLESS)
    code, err = _run_cli(shlex.split(line.format(tmp=tmp_path)), capsys)
    assert code == 2, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    for fragment in fragments:
        assert fragment in last, last
    assert not re.search(r"(\S+\.toml): \1:", last), f"names its file twice: {last}"


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux's /proc")
def test_an_out_folder_on_a_file_system_that_takes_no_file_is_refused_first(capsys):
    """/proc grants a folder's permissions but takes no new file: the --out check makes
    (and removes) a temporary file there, so the refusal comes before any work and names
    --out, not after the work with a bare "No such file or directory"."""
    from seatopt.cli import main

    code = main(["simulate", PLAIN_P, "--out", "/proc/seatopt-out"])
    out, err = capsys.readouterr()
    assert code == 2 and "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert "--out /proc/seatopt-out" in last and "cannot write into /proc" in last
    assert out == ""  # refused before the simulation printed its figures


def test_a_fault_of_seatopt_exits_1_asking_for_a_report(capsys, monkeypatch):
    """A fault that is not the user's (here an arbitrary RuntimeError inside the verb):
    exit 1, one line asking for a report, the traceback only under --debug."""
    from seatopt.cli import pulses as pulses_verb

    def broken(args):
        raise RuntimeError("a fault inside the verb")

    monkeypatch.setattr(pulses_verb, "run", broken)
    code, err = _run_cli(["pulses"], capsys)
    assert code == 1 and "please report" in err and "a fault inside the verb" in err
    assert "Traceback" not in err
    code, err = _run_cli(["--debug", "pulses"], capsys)
    assert code == 1 and "Traceback" in err


# ------------------------------------------------------------------ mistakes in problem files
# Each case edits one shipped file (replacing ``old`` by ``new`` once) into {tmp}/m.toml and
# runs the verb on it; the one line on stderr must name the file, the key and the value as
# written or the rule.  Every case exits 2.
BOX = 'strength = { min = "8 g", max = "40 g" }'
FN_BOX = 'natural_frequency = { min = "3 Hz", max = "30 Hz" }'
STROKE = 'stroke_limit = "1 ft"'
T80 = 'pulse = { kind = "table_i", category = "transport", delta_v = "80 ft/s" }'
OBJ = 'minimize = "peak_g"'


def _in_t80(extra: str) -> str:
    return T80.replace(" }", f", {extra} }}")


SIZING_EDITS = {
    "strength in kg": (BOX, BOX.replace('"8 g"', '"8 kg"'), ["strength.min", "'8 kg'", "force"]),
    "strength min above max": (
        BOX,
        'strength = { min = "40 g", max = "8 g" }',
        ["axes.longitudinal.strength", "below max"],
    ),
    "strength negative": (
        BOX,
        BOX.replace('"8 g"', '"-8 g"'),
        ["strength.min", "'-8 g'", "positive"],
    ),
    "strength zero fixed": (BOX, 'strength = "0 N"', ["axes.longitudinal.strength", "positive"]),
    "strength NaN": (BOX, "strength = nan", ["axes.longitudinal.strength", "positive"]),
    "strength infinite": (
        BOX,
        'strength = { min = "8 g", max = inf }',
        ["strength.max", "finite"],
    ),
    "strength a list": (BOX, 'strength = ["8 g", "40 g"]', ["axes.longitudinal.strength"]),
    "strength step key": (
        BOX,
        BOX.replace(" }", ', step = "1 g" }'),
        ["axes.longitudinal.strength", "'step'"],
    ),
    "strength no max": (BOX, 'strength = { min = "8 g" }', ["axes.longitudinal.strength", "max"]),
    "strength initial in Hz": (
        BOX,
        BOX.replace(" }", ', initial = "9 Hz" }'),
        ["strength.initial", "'9 Hz'"],
    ),
    "strength max of 1e300 N": (
        BOX,
        BOX.replace('"40 g"', '"1e300 N"'),
        ["strength.max", "1e300 N", "1000 g of the occupant"],
    ),
    "frequency max of a megahertz": (
        FN_BOX,
        FN_BOX.replace('"30 Hz"', '"1 MHz"'),
        ["natural_frequency.max", "1 MHz", "1000 Hz"],
    ),
    "strength initial outside its bounds": (
        BOX,
        BOX.replace(" }", ', initial = "50 g" }'),
        ["strength.initial", "'50 g'", "within min and max"],
    ),
    "frequency zero": (
        FN_BOX,
        FN_BOX.replace('"3 Hz"', '"0 Hz"'),
        ["natural_frequency.min", "'0 Hz'"],
    ),
    "frequency in metres": (
        FN_BOX,
        FN_BOX.replace('"3 Hz"', '"3 m"'),
        ["natural_frequency.min", "'3 m'"],
    ),
    "frequency no unit word": (
        FN_BOX,
        FN_BOX.replace('"3 Hz"', '"three"'),
        ["natural_frequency.min"],
    ),
    "stroke negative": (
        STROKE,
        'stroke_limit = "-1 ft"',
        ["stroke_limit", "'-1 ft'", "greater than 0"],
    ),
    "stroke in seconds": (STROKE, 'stroke_limit = "1 s"', ["stroke_limit", "'1 s'", "length"]),
    "stroke a boolean": (STROKE, "stroke_limit = true", ["stroke_limit"]),
    "stroke key misspelt": (STROKE, 'stroke_limt = "1 ft"', ["stroke_limt", "unknown key"]),
    "peak limit in kg": (STROKE, STROKE + '\npeak_limit = "20 kg"', ["peak_limit", "'20 kg'"]),
    "peak limit zero": (STROKE, STROKE + '\npeak_limit = "0 g"', ["peak_limit", "'0 g'"]),
    "dri limit negative": (STROKE, STROKE + "\ndri_limit = -1", ["dri_limit"]),
    "damping ratio 1.5": (STROKE, STROKE + "\ndamping_ratio = 1.5", ["damping_ratio", "1.5"]),
    "slack negative": (STROKE, STROKE + '\nslack = "-1 in"', ["slack", "'-1 in'"]),
    "plateau above every strength": (
        STROKE,
        STROKE + '\nplateau = "60 g"',
        ["axes.longitudinal.plateau", "60 g", "at most"],
    ),
    "break stroke negative": (
        STROKE,
        STROKE + '\nbreak_stroke = "-1 in"',
        ["break_stroke", "'-1 in'", "positive"],
    ),
    "an axis no load case loads": (
        STROKE,
        STROKE + '\n[axes.vertical]\nlaw = "crushable"\ncrush_force = "10 g"',
        ["axes.vertical", "no load case"],
    ),
    "crush force on an elastic-plastic seat": (
        STROKE,
        STROKE + '\ncrush_force = "10 g"',
        ["crush_force", "not a parameter"],
    ),
    "law unknown": ('law = "elastic-plastic"', 'law = "plastic"', ["law", "'plastic'"]),
    "law missing": ('law = "elastic-plastic"\n', "", ["axes.longitudinal.law", "required"]),
    "elastic seat with a strength": (
        'law = "elastic-plastic"',
        'law = "elastic"',
        ["strength", "not a parameter"],
    ),
    "duplex seat without a preload": (
        'law = "elastic-plastic"',
        'law = "duplex"',
        ["axes.longitudinal"],
    ),
    "axis unknown": ("[axes.longitudinal]", "[axes.forward]", ["axes.forward", "'forward'"]),
    "load case on an axis not given": (
        'axis = "longitudinal"',
        'axis = "vertical"',
        ["load_cases[0].axis", "'vertical'"],
    ),
    "load case weight as a word": (
        'axis = "longitudinal"\n',
        'axis = "longitudinal"\nweight = "yes"\n',
        ["load_cases[0].weight", "valid boolean", "'yes'"],
    ),
    "load case without a name": ('name = "transport 80 ft/s"\n', "", ["load_cases[0].name"]),
    "load case name twice": (
        "[objective]",
        f'[[load_cases]]\nname = "transport 80 ft/s"\naxis = "longitudinal"\n{T80}\n[objective]',
        ["load_cases[1].name", "'transport 80 ft/s'", "two load cases"],
    ),
    "load cases misspelt": ("[[load_cases]]", "[[load_case]]", ["load_case", "unknown key"]),
    "secondary neither worst nor fixed": (
        'axis = "longitudinal"',
        'axis = "longitudinal"\nsecondary = "best"',
        ["secondary", "'best'"],
    ),
    "weight a number": ('axis = "longitudinal"', 'axis = "longitudinal"\nweight = 3', ["weight"]),
    "pulse kind unknown": (T80, T80.replace('"table_i"', '"sine"'), ["pulse.kind", "'sine'"]),
    "Table I column 90 ft/s": (
        T80,
        T80.replace('"80 ft/s"', '"90 ft/s"'),
        ["load_cases[0].pulse", "90"],
    ),
    "Table I delta_v in ft": (
        T80,
        T80.replace('"80 ft/s"', '"80 ft"'),
        ["pulse.delta_v", "'80 ft'"],
    ),
    "Table I category": (
        T80,
        T80.replace('"transport"', '"fighter"'),
        ["pulse.category", "'fighter'"],
    ),
    "Table I direction": (_in_t80('direction = "up"'), None, ["pulse.direction", "'up'"]),
    "Table I deceleration": (
        _in_t80('deceleration = "third"'),
        None,
        ["pulse.deceleration", "'third'"],
    ),
    "Table I rise shape": (_in_t80('shape = "square"'), None, ["pulse.shape", "'square'"]),
    "Table I secondary before impact": (
        _in_t80('secondary_start = "-1 s"'),
        None,
        ["load_cases[0].pulse", "start", "-1"],
    ),
    "Table I gap negative": (_in_t80('gap = "-1 s"'), None, ["pulse.gap", "'-1 s'"]),
    "14 CFR part 24": (T80, 'pulse = { kind = "cfr_562", part = 24 }', ["pulse.part", "24"]),
    "14 CFR test 3": (T80, 'pulse = { kind = "cfr_562", test = 3 }', ["pulse.test", "3"]),
    "half-sine without a duration": (
        T80,
        'pulse = { kind = "half_sine", peak = "20 g" }',
        ["load_cases[0].pulse.duration"],
    ),
    "half-sine of 5000 g": (
        T80,
        'pulse = { kind = "half_sine", peak = "5000 g", duration = "0.1 s" }',
        ["1000 g"],
    ),
    "trapezoid rise negative": (
        T80,
        'pulse = { kind = "trapezoid", peak = "10 g", rise = "-0.1 s" }',
        ["pulse.rise", "'-0.1 s'"],
    ),
    "CSV record missing": (
        T80,
        'pulse = { kind = "csv", path = "none.csv" }',
        ["none.csv", "read"],
    ),
    "CSV record without a path": (T80, 'pulse = { kind = "csv" }', ["load_cases[0].pulse.path"]),
    "objective unknown": (OBJ, 'minimize = "cost"', ["objective.minimize", "'cost'"]),
    "least mass without a model": (OBJ, 'minimize = "mass"', ["objective.mass_model", "0 kg"]),
    "mass model base negative": (
        OBJ,
        OBJ + '\n[objective.mass_model]\nbase = "-2 kg"',
        ["mass_model.base", "'-2 kg'"],
    ),
    "specific energy zero": (
        OBJ,
        OBJ + '\n[objective.mass_model]\nspecific_energy = "0 kJ/kg"',
        ["specific_energy"],
    ),
    "per strength in kg/m": (
        OBJ,
        OBJ + '\n[objective.mass_model]\nper_strength = "0.3 kg/m"',
        ["per_strength", "'0.3 kg/m'"],
    ),
    "intervals 5": (OBJ, OBJ + "\n[options]\nintervals = 5", ["options.intervals", "5"]),
    "starts 0": (OBJ, OBJ + "\n[options]\nstarts = 0", ["options.starts", "0"]),
    "method euler": (OBJ, OBJ + '\n[options]\nmethod = "euler"', ["options.method", "'euler'"]),
    "occupant mass zero": (
        'mass = "200 lb"',
        'mass = "0 lb"',
        ["occupant.mass", "greater than 0"],
    ),
    "occupant mass in newtons": (
        'mass = "200 lb"',
        'mass = "200 N"',
        ["occupant.mass", "'200 N'"],
    ),
    "occupant of two tonnes": ('mass = "200 lb"', 'mass = "2 t"', ["occupant.mass", "1000 kg"]),
    "not TOML": ("title =", "title = = =", ["not valid TOML", "line"]),
    "a key given twice": (STROKE, STROKE + "\n" + STROKE, ["not valid TOML", "line"]),
    "title a number": (
        'title = "Least peak g with 1 ft of stroke: Table I transport 80 ft/s"',
        "title = 5",
        ["title", "valid string", "5"],
    ),
}

PLAIN_EDITS = {
    "seat strength in Hz": (
        'strength = "28 g"',
        'strength = "28 Hz"',
        ["seat.strength", "'28 Hz'"],
    ),
    "seat without a law": ('law = "elastic-plastic"\n', "", ["seat.law", "required"]),
    "seat frequency and stiffness both": (
        'natural_frequency = "11.5 Hz"',
        'natural_frequency = "11.5 Hz"\nstiffness = "1e6 N/m"',
        ["exactly one of stiffness, natural_frequency"],
    ),
    "seat plateau above strength": ('plateau = "28 g"', 'plateau = "40 g"', ["plateau"]),
    "seat break stroke zero": ('break_stroke = "1 ft"', 'break_stroke = "0 ft"', ["break_stroke"]),
    "seat a range in a plain problem": (
        'strength = "28 g"',
        'strength = { min = "8 g", max = "40 g" }',
        ["seat.strength"],
    ),
    "pulse missing": ("[pulse]", "[pulses]", ["pulses", "unknown key"]),
    "pulse column beside delta_v": (
        'delta_v = "80 ft/s"',
        'delta_v = "80 ft/s"\ncolumn = 50',
        ["pulse.column", "not both"],
    ),
    "pulse delta_v a bare number": (
        'delta_v = "80 ft/s"',
        "delta_v = 130",
        ["pulse.delta_v", "130 m/s", "426.5 ft/s", "without a unit is read in m/s"],
    ),
    "pulse column 100": ('delta_v = "80 ft/s"', 'delta_v = "100 ft/s"', ["pulse", "100"]),
    "occupant in grams": ('mass = "200 lb"', 'mass = "200 g"', ["occupant.mass", "1000 kg"]),
    "t_end negative": ("[occupant]", 't_end = "-1 s"\n[occupant]', ["t_end", "'-1 s'"]),
}


CFR_P = "problems/min-peak-cfr25-562-test2.toml"
CFR_EDITS = {
    "worst timing of a pulse without a secondary": (
        'axis = "longitudinal"\n',
        'axis = "longitudinal"\nsecondary = "worst"\n',
        ["load_cases[0].secondary", '"worst"', "has none"],
    ),
}

WORKED_P = "problems/min-peak-worked-example.toml"
WORKED_EDITS = {
    "secondary after its base pulse ends": (
        'duration = "0.03 s" }',
        'duration = "0.03 s", start = "1 s" }',
        ["load_cases[0].pulse.secondary[0].start", "1 s", "rides on the base"],
    ),
}


def _edits():
    for verb, path, table in (
        ("solve", SIZING_P, SIZING_EDITS),
        ("solve", CFR_P, CFR_EDITS),
        ("solve", WORKED_P, WORKED_EDITS),
        ("simulate", PLAIN_P, PLAIN_EDITS),
    ):
        for name, (old, new, fragments) in table.items():
            yield pytest.param(verb, path, old, new, fragments, id=f"{verb}: {name}")


@pytest.mark.parametrize(("verb", "path", "old", "new", "fragments"), list(_edits()))
def test_a_mistake_in_a_problem_file_exits_2_naming_file_and_key(
    tmp_path, capsys, verb, path, old, new, fragments
):
    text = open(path, encoding="utf-8").read()
    if new is None:  # an extra key inside the Table I pulse's inline table
        old, new = T80, old
    assert old in text, f"the edit's anchor is not in {path}: {old!r}"
    (tmp_path / "m.toml").write_text(text.replace(old, new, 1), encoding="utf-8")
    code, err = _run_cli([verb, str(tmp_path / "m.toml"), "--out", str(tmp_path / "o")], capsys)
    assert code == 2, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    for fragment in ["m.toml", *fragments]:
        assert fragment in last, last
