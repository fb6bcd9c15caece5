"""The command line's contract: exit 0 with the full answer, or exit 2 with one line on
standard error naming the argument to correct -- never a traceback, never a number read a
way the user did not mean, never a silent exit 0 without the answer.

Each class is tested with generated inputs: ambiguous numbers (commas, separators, dates,
truth values) for every numeric argument of every command; CSV files with decimal commas or
rows of the wrong length; a full and a closed standard output for every command; the figure
for every speed the command accepts; values that overflow the arithmetic for every model
parameter; fits of tiny throws; the sensitivity at the minimum throw.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pedthrow as pt
import pytest
from calculator_run import arguments_of, run
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow.units import to_si
from pedthrow_calc import cli
from test_calculator import core_answer

ROOT = Path(__file__).resolve().parents[1]
SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


def _env() -> dict:
    paths = [str(ROOT / part) for part in ("core", "addin", "workbooks", "calculator")]
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(paths + [env.get("PYTHONPATH", "")])
    return env


def blamed(err: str) -> str:
    return err.split(": error: ", 1)[1].split(": ", 1)[0]


def assert_refused_naming(status, out, err, command, *, files=()):
    """Exit 2, nothing on stdout, one line whose blamed part is arguments of ``command``
    (options, positionals, ``--spread NAME``, a file and its line)."""
    assert status == 2 and out == "", (status, out, err)
    assert err.count("\n") == 1 and err.startswith(f"pedthrow {command}: error: "), err
    assert "Traceback" not in err
    known = arguments_of(command)
    who = blamed(err)
    for part in re.split(r"/(?=-|[A-Z])| and ", who):
        part = re.sub(r" line \d+(: \w+)?$", "", part)
        ok = (part in known or part in files
              or (part.startswith("--spread ") and "--spread" in known)
              or (part.startswith("--bounds ") and "--bounds" in known)
              or part.split(" ")[0] in known)
        assert ok, (who, part, sorted(known))
    return who


# ------------------------------------------------------------------ numbers read one way

_COMMA = st.one_of(
    st.tuples(st.integers(0, 999), st.integers(0, 999)).map(lambda t: f"{t[0]},{t[1]}"),
    st.tuples(st.integers(1, 999), st.integers(0, 999)).map(lambda t: f"{t[0]},{t[1]:03d}"),
    st.tuples(st.integers(1, 999), st.integers(0, 999), st.integers(0, 99)).map(
        lambda t: f"{t[0]}.{t[1]:03d},{t[2]}"),
    st.tuples(st.integers(1, 99), st.integers(0, 999), st.integers(0, 999)).map(
        lambda t: f"{t[0]},{t[1]:03d},{t[2]:03d}"),
    st.floats(0.01, 1e4).map(lambda x: f"{x:.2f}".replace(".", ",")),
)
_SEPARATED = st.tuples(st.integers(1, 999), st.integers(0, 999),
                       st.sampled_from([" ", "_", "'", "\u00a0", "."])).map(
    lambda t: f"{t[0]}{t[2]}{t[1]:03d}" + (f"{t[2]}000" if t[2] == "." else ""))
_DATES = st.one_of(
    st.dates().map(lambda d: d.isoformat()),
    st.dates().map(lambda d: d.strftime("%d/%m/%Y")),
    st.dates().map(lambda d: d.strftime("%d.%m.%Y")),
    st.times().map(lambda t: t.strftime("%H:%M")),
)
_TRUTH = st.sampled_from(["TRUE", "False", "true", "yes", "NO", "WAHR", "FALSCH"])
_NOT_FINITE = st.sampled_from(["nan", "NaN", "inf", "Infinity", "+inf"])
AMBIGUOUS = st.one_of(_COMMA, _SEPARATED, _DATES, _TRUTH, _NOT_FINITE)

# (command, arguments with X where the generated text goes, the argument blamed)
NUMBER_SLOTS = [
    (["speed", "X"], "THROW"),
    (["throw", "X"], "SPEED"),
    (["feq", "X", "18.78"], "SPEED"),
    (["feq", "13.89", "X"], "THROW"),
    (["hill-fp", "X", "4"], "RELEASE_SPEED"),
    (["hill-fp", "8", "X"], "SLIDE"),
    (["hill-fp", "8", "4", "--height", "X"], "--height"),
    (["rest-gap", "X"], "SPEED"),
    (["rest-gap", "15", "--s-1", "X"], "--s-1"),
    (["rest-gap", "15", "--a-2", "X"], "--a-2"),
    (["rest-gap", "15", "--throw", "X"], "--throw"),
    (["table", "--from", "X"], "--from"),
    (["table", "--to", "X"], "--to"),
    (["table", "--step", "X"], "--step"),
    (["range", "X", "--preset", "fig6"], "THROW"),
    (["range", "18.78", "--preset", "fig6", "--samples", "X"], "--samples"),
    (["range", "18.78", "--preset", "fig6", "--seed", "X"], "--seed"),
    (["range", "18.78", "--spread", "f_p=X"], "--spread f_p"),
    (["range", "18.78", "--spread", "theta=N(5.9, X)"], "--spread theta"),
    (["speed", "18.78", "--x-L-bilinear", "X", "1.5", "5", "20"], "--x-L-bilinear"),
    *[(["speed", "18.78", p.option, "X"], p.option) for p in cli.MODEL_PARAMETERS],
    *[(["throw", "12", p.option, "X"], p.option) for p in cli.MODEL_PARAMETERS],
]


@pytest.mark.parametrize("template, option", NUMBER_SLOTS,
                         ids=[" ".join(s[0]) for s in NUMBER_SLOTS])
@settings(max_examples=15, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=AMBIGUOUS)
def test_an_ambiguous_number_is_refused_naming_its_argument(capsys, template, option, text):
    # 1,5 could be 1.5 or 15; 1,000 could be 1 or 1000; a date or TRUE is not a number.
    args = [a.replace("X", text) for a in template]
    status, out, err = run(args, capsys)
    assert_refused_naming(status, out, err, args[0])
    assert blamed(err) == option, err
    if option not in ("--samples", "--seed", "--spread theta"):  # N(5.9, 1,5): 3 numbers
        assert "cannot read" in err, err


_PLAIN = st.one_of(
    st.floats(0.6, 40.0).map(repr),
    st.floats(0.6, 40.0).map(lambda x: f"{x:.3e}"),
    st.floats(0.6, 40.0).map(lambda x: f"+{x:.4f}"),
    st.floats(0.6, 40.0).map(lambda x: f"  {x:.2f}\t"),
    st.integers(1, 40).map(lambda i: f"{i}."),
)


@SETTINGS
@given(text=_PLAIN)
def test_a_plain_number_is_read_as_itself(capsys, text):
    # Digits, one '.', an exponent, a sign, blanks around: float(text), exactly.
    status, out, err = run(["speed", text, "--json"], capsys)
    assert status == 0, err
    assert json.loads(out)["vehicle_speed"] == pt.vehicle_speed(float(text))


# ------------------------------------------------------------------ CSV input of fit

SPEEDS = np.linspace(6.0, 20.0, 8)
THROWS = pt.throw_distance(SPEEDS, f_p=0.75, theta=10.0) + np.array(
    [0.3, -0.2, 0.5, -0.4, 0.1, 0.0, -0.3, 0.2])


def _rows(decimals: int, mark: str, delimiter: str) -> list[str]:
    return [f"{v:.{decimals}f}{delimiter}{s:.{decimals}f}".replace(".", mark)
            if mark == "," else f"{v:.{decimals}f}{delimiter}{s:.{decimals}f}"
            for v, s in zip(SPEEDS, THROWS, strict=True)]


@SETTINGS
@given(row=st.integers(0, len(SPEEDS) - 1), decimals=st.integers(1, 4),
       header_lines=st.integers(0, 3))
def test_a_decimal_comma_in_a_comma_separated_file_names_its_line(capsys, tmp_path, row,
                                                                  decimals, header_lines):
    # 5,3,3 is not (5, 3) with a field dropped: the row has more fields than the header.
    lines = ["# comment"] * header_lines + ["speed,throw"] + _rows(decimals, ".", ",")
    first = header_lines + 1 + row
    v, s = SPEEDS[row], THROWS[row]
    lines[first] = f"{v:.{decimals}f},{s:.{decimals}f}".replace(".", ",")  # 13,9,18,2
    path = tmp_path / "tests.csv"
    path.write_text("\n".join(lines) + "\n")
    status, out, err = run(["fit", str(path)], capsys)
    assert_refused_naming(status, out, err, "fit", files=(str(path),))
    assert f"{path} line {first + 1}" in err and "fields" in err, err


@SETTINGS
@given(row=st.integers(0, len(SPEEDS) - 1), change=st.sampled_from([-1, 1, 2]),
       delimiter=st.sampled_from([",", ";", "\t"]))
def test_a_row_with_more_or_fewer_fields_than_the_header_names_its_line(
        capsys, tmp_path, row, change, delimiter):
    lines = [f"speed{delimiter}throw"] + _rows(4, "." if delimiter == "," else ",", delimiter)
    cells = lines[1 + row].split(delimiter)
    cells = cells[:1] if change < 0 else cells + ["7"] * change
    lines[1 + row] = delimiter.join(cells)
    path = tmp_path / "tests.csv"
    path.write_text("\n".join(lines) + "\n")
    status, out, err = run(["fit", str(path)], capsys)
    assert_refused_naming(status, out, err, "fit", files=(str(path),))
    assert f"{path} line {row + 2}" in err, err


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(decimals=st.integers(2, 6), delimiter=st.sampled_from([";", "\t"]))
def test_decimal_commas_where_the_separator_is_not_a_comma_read_the_same_numbers(
        capsys, tmp_path, decimals, delimiter):
    comma = tmp_path / "comma.csv"
    comma.write_text("\n".join([f"speed{delimiter}throw", *_rows(decimals, ",", delimiter)]))
    point = tmp_path / "point.csv"
    point.write_text("\n".join(["speed,throw", *_rows(decimals, ".", ",")]))
    results = []
    for path in (comma, point):
        status, out, err = run(["fit", str(path), "--json"], capsys)
        assert status == 0, err
        results.append(json.loads(out)["summary"])
    assert results[0] == results[1]


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(row=st.integers(1, len(SPEEDS) - 1))
def test_a_file_mixing_decimal_points_and_commas_is_refused(capsys, tmp_path, row):
    lines = ["speed;throw", *_rows(3, ",", ";")]
    lines[1 + row] = lines[1 + row].replace(",", ".")
    path = tmp_path / "mixed.csv"
    path.write_text("\n".join(lines) + "\n")
    status, out, err = run(["fit", str(path)], capsys)
    assert_refused_naming(status, out, err, "fit", files=(str(path),))
    assert "mixes decimal points" in err and f"line {row + 2}" in err


@SETTINGS
@given(text=st.one_of(_DATES, _TRUTH, _SEPARATED, _NOT_FINITE), column=st.sampled_from([0, 1]))
def test_a_date_or_separator_in_a_csv_cell_names_its_line(capsys, tmp_path, text, column):
    lines = ["speed,throw", *_rows(3, ".", ",")]
    cells = lines[3].split(",")
    cells[column] = f'"{text}"'
    lines[3] = ",".join(cells)
    path = tmp_path / "tests.csv"
    path.write_text("\n".join(lines) + "\n")
    status, out, err = run(["fit", str(path)], capsys)
    assert_refused_naming(status, out, err, "fit", files=(str(path),))
    assert f"{path} line 4" in err, err


# ------------------------------------------------------------------ a full or closed stdout

COMMANDS = [
    [],
    ["--version"],
    ["--help"],
    ["speed", "18.78"],
    ["speed", "18.78", "--json"],
    ["throw", "15"],
    ["feq", "13.89", "18.78"],
    ["hill-fp", "8", "4"],
    ["rest-gap", "15"],
    ["table"],
    ["table", "--units", "km/h", "--from", "0", "--to", "500", "--step", "0.01"],  # > 2 MB
    ["range", "18.78", "--preset", "fig6", "--samples", "1000"],
    ["fit", "FILE"],
    ["validate"],
]


def _command_line(args, tmp_path):
    csv_file = tmp_path / "tests.csv"
    csv_file.write_text("\n".join(["speed,throw", *_rows(4, ".", ",")]) + "\n")
    return [sys.executable, "-m", "pedthrow_calc",
            *[str(csv_file) if a == "FILE" else a for a in args]]


@pytest.mark.parametrize("args", COMMANDS, ids=[" ".join(c) or "(none)" for c in COMMANDS])
def test_a_full_device_is_one_line_and_exit_2(tmp_path, args):
    with open("/dev/full", "w") as full:
        done = subprocess.run(_command_line(args, tmp_path), stdout=full,
                              stderr=subprocess.PIPE, text=True, env=_env(), timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1, done.stderr
    assert "standard output" in done.stderr and "No space left on device" in done.stderr


@pytest.mark.parametrize("args", COMMANDS[:4] + COMMANDS[9:10],
                         ids=[" ".join(c) or "(none)" for c in COMMANDS[:4] + COMMANDS[9:10]])
def test_a_closed_stdout_is_one_line_and_exit_2_not_a_silent_0(tmp_path, args):
    line = " ".join(f"'{a}'" for a in _command_line(args, tmp_path))
    done = subprocess.run(["bash", "-c", f"exec {line} >&-"], stderr=subprocess.PIPE,
                          text=True, env=_env(), timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "standard output" in done.stderr, done.stderr


def test_an_error_leaves_nothing_half_printed(capsys):
    # the answer is written whole when complete: a refusal prints nothing on stdout
    status, out, err = run(["range", "18.78", "--spread", "h=N(1, 0.5)"], capsys)
    assert status == 2 and out == ""


def test_a_reader_that_goes_away_is_not_an_error(tmp_path):
    line = " ".join(f"'{a}'" for a in _command_line(COMMANDS[10], tmp_path))
    done = subprocess.run(["bash", "-c", f"set -o pipefail; {line} | head -1"],
                          capture_output=True, text=True, env=_env(), timeout=120)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert done.stdout.startswith("speed [km/h]")


# ------------------------------------------------------------------ the figure


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(fraction=st.floats(0.0, 0.999), units=st.sampled_from(["m/s", "km/h", "mph"]),
       collision=st.sampled_from(["wrap", "forward"]))
def test_the_figure_accepts_every_speed_the_command_accepts(capsys, tmp_path, fraction, units,
                                                             collision):
    from pedthrow.units import from_si

    speed = from_si(fraction * pt.V_MAX, units)  # up to the limit, 150 m/s
    target = tmp_path / "case.png"
    status, out, err = run(["throw", repr(speed), "--units", units, "--collision", collision,
                            "--png", str(target)], capsys)
    assert status == 0, err
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    throw = json.loads(run(["throw", repr(speed), "--units", units, "--collision",
                            collision, "--json"], capsys)[1])["throw_distance"]
    status, out, err = run(["speed", repr(throw), "--units", units,
                            "--collision", collision, "--png", str(target)], capsys)
    assert status == 0, err


# ------------------------------------------------------------------ overflowing values

HUGE = st.sampled_from(["1e308", "1.7e308", "1e300", "1e200", "1e100", "5e-324", "1e-300"])
OVERFLOW_COMMANDS = [["speed", "18.78"], ["throw", "15"], ["rest-gap", "15"],
                     ["table", "--to", "20"], ["range", "18.78", "--spread", "throw=0.2",
                                               "--samples", "200"]]


@settings(max_examples=80, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command=st.sampled_from(OVERFLOW_COMMANDS),
       options=st.lists(st.tuples(st.sampled_from([p.option for p in cli.MODEL_PARAMETERS
                                                   if p.name not in ("theta", "phi")]),
                                  HUGE), min_size=1, max_size=2,
                        unique_by=lambda t: t[0]))
def test_values_that_overflow_answer_or_blame_an_option_given(capsys, command, options):
    args = [*command]
    for option, text in options:
        args += [option, text]
    status, out, err = run([*args, "--json"], capsys)
    if status == 0:
        data = json.loads(out)
        assert all(v is None or not isinstance(v, float) or math.isfinite(v)
                   for v in data.values() if not isinstance(v, dict | list))
        if command[0] in ("speed", "throw", "rest-gap"):  # and the core's answer to it
            given = {option[2:].replace("-", "_"): text for option, text in options}
            key, expected = core_answer(command[0], command[1], given, "m/s")
            assert data[key] == expected
        return
    who = assert_refused_naming(status, out, err, command[0])
    if "overflows" in err:  # the arithmetic overflowed: an option given is named, not SPEED
        assert any(option in who.split("/") for option, _ in options), err


def _core_outcome(command: list[str], f_p: float):
    """What the core says to ``command`` with f_p (and so mu) = ``f_p``: ("answer", the
    number the command prints as JSON) or ("refused", the parameter the core blames)."""
    try:
        if command[0] == "speed":
            return "answer", pt.vehicle_speed(float(command[1]), f_p=f_p)
        return "answer", pt.vehicle_motion(float(command[1]), f_p=f_p).d
    except pt.DomainError as exc:
        return "refused", exc.parameter


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(f_p=st.one_of(st.sampled_from([1e308, 1.7976931348623157e308, 1e300]),
                     st.floats(1e3, 1.7976931348623157e308)),
       command=st.sampled_from([["speed", "18.78"], ["rest-gap", "15"]]))
def test_a_huge_drag_factor_is_the_core_answer_or_blamed_on_f_p(capsys, f_p, command):
    # A huge f_p = mu once overflowed and was blamed on v_c0 (the inverse's NaN reached the
    # next call as a speed). Whatever the core does with it, the command does the same: the
    # core's number exactly (same floats, m/s and m), or exit 2 blaming --f-p.
    status, out, err = run([*command, "--f-p", repr(f_p), "--json"], capsys)
    outcome, value = _core_outcome(command, f_p)
    if outcome == "answer":
        assert status == 0, err
        data = json.loads(out)
        assert data["vehicle_speed" if command[0] == "speed" else "d"] == value
    else:
        assert value == "f_p", value  # the core blames f_p: nothing else was changed
        assert_refused_naming(status, out, err, command[0])
        assert blamed(err) == "--f-p", err


# ------------------------------------------------------------------ fits of tiny throws


@SETTINGS
@given(exponent=st.integers(-323, -30), n=st.integers(3, 8),
       spread=st.floats(1.0, 100.0))
def test_a_fit_of_tiny_throws_answers_or_names_the_file(capsys, tmp_path, exponent, n, spread):
    speeds = np.linspace(1.0, 20.0, n)
    throws = [float(f"{1 + spread * i / n:.3f}e{exponent}") for i in range(n)]
    path = tmp_path / "tiny.csv"
    path.write_text("speed,throw\n" + "".join(f"{v!r},{s!r}\n"
                                             for v, s in zip(speeds, throws, strict=True)))
    status, out, err = run(["fit", str(path)], capsys)
    assert "infs or NaNs" not in err and "Traceback" not in err
    if status != 0:
        assert_refused_naming(status, out, err, "fit", files=(str(path),))


# ------------------------------------------------------------------ sensitivity at the edge


# The options of the core's names in this range (f_p has a spread: its option is the spread).
_MINIMUM_THROW_OPTIONS = {"s_p": "THROW", "h": "--h", "theta": "--theta", "g": "--g",
                          "phi": "--phi", "mu": "--mu", "f_p": "--spread f_p",
                          "alpha": "--alpha", "m_c": "--m-c", "m_p": "--m-p"}


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(collision=st.sampled_from(["wrap", "forward"]),
       h=st.one_of(st.sampled_from([0.0, 1e-6, 1e-4, 5e-4, 6e-4, 1e-3]), st.floats(0.0, 1.5)),
       phi=st.floats(-10.0, 10.0), x_L=st.one_of(st.none(), st.floats(0.0, 2.0)))
def test_the_sensitivity_at_the_minimum_throw_or_its_refusal_for_conditioning(
        capsys, collision, h, phi, x_L):
    # The minimum throw itself is a valid throw (speed 0) where the throw determines the
    # speed there: its sensitivity steps only to the side where the model has a speed, and
    # no longer quotes the stepped throw. From (almost) the road (h below about 0.5 mm) the
    # throw grows with the square of the speed at the minimum (dv_c0/ds_p infinite at
    # h = 0): the throw does not determine the speed, and the range is refused naming the
    # core's parameters for it (docs/model.md, 'What the throw determines').
    params = {"h": h, "phi": phi} | ({} if x_L is None else {"x_L": x_L})
    s_min = pt.minimum_throw(collision=collision, **params)
    args = ["range", repr(s_min), "--collision", collision, "--h", repr(h), "--phi", repr(phi),
            "--spread", "f_p=0.02", "--samples", "200", "--sensitivity", "--json"]
    if x_L is not None:
        args += ["--x-L", repr(x_L)]
    status, out, err = run(args, capsys)
    try:
        pt.vehicle_speed(s_min, collision=collision, **params)
        refusal = None
    except pt.DomainError as exc:
        refusal = exc
    if h == 0.0:  # ds_p/dv_c0 = 0 at the drop from the road
        assert refusal is not None
    if h >= 1e-3:  # a flight of at least 14 ms: ds_p/dv_c0 above 0.01 s
        assert refusal is None
    if refusal is not None:
        assert refusal.valid == pt.domain.CONDITIONING_RULE
        assert_refused_naming(status, out, err, "range")
        want = {_MINIMUM_THROW_OPTIONS[n] for n in refusal.parameters}
        assert set(blamed(err).split("/")) == want, err
        assert "the throw does not determine the speed" in err
        return
    assert status == 0, err
    rows = json.loads(out)["sensitivity"]["rows"]
    throw_row = next(r for r in rows if r["parameter"] == "throw")
    assert throw_row["derivative"] is not None and throw_row["derivative"] > 0
    assert to_si(throw_row["value"], "m") == s_min
