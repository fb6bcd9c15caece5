"""The calculator's command line: every number is the core's, in the user's units;
bad input exits 2 with one line on stderr naming the parameter and its valid range.

The JSON results are compared with the core *exactly*: the CLI makes the same core call on the
same floats (unit factors of pedthrow.units are exact), and JSON round-trips a float exactly.
The text tables are checked against the paper-derived figures of the README's worked example
(adult wrap, s_p = 18.78 m: 55.6 km/h; Eq 12 Happer 52.5 km/h; Searle 46.8 / 58.3 km/h).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import types
from pathlib import Path

import pedthrow as pt
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow.example import worked_example
from pedthrow.units import UNIT_SYSTEMS, from_si, to_si
from pedthrow_calc import cli


def run(args, capsys):
    """main() in-process: (exit status, stdout, stderr)."""
    status = cli.main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def run_json(args, capsys):
    status, out, err = run([*args, "--json"], capsys)
    assert status == 0, err
    return json.loads(out)


# ------------------------------------------------------------------ python -m pedthrow


def test_python_m_pedthrow_without_arguments_prints_the_worked_example():
    # The README's main job (scripts/demo) relies on this output.
    done = subprocess.run([sys.executable, "-m", "pedthrow"], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == worked_example().strip()
    assert "55.6 km/h" in done.stdout  # README, worked example: 18.78 m -> 55.6 km/h
    assert "52.5 km/h" in done.stdout  # Eq 12, Happer et al.
    assert "46.8 / 58.3 km/h" in done.stdout  # Searle's bounds


def test_python_m_pedthrow_calc_runs_the_cli():
    done = subprocess.run([sys.executable, "-m", "pedthrow_calc", "speed", "18.78", "--json"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["vehicle_speed"] == pt.vehicle_speed(18.78)


def test_python_m_pedthrow_takes_no_arguments():
    # The core's __main__ only prints the example; the command line is the calculator's.
    done = subprocess.run([sys.executable, "-m", "pedthrow", "speed", "18.78"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stdout == ""
    assert len(done.stderr.splitlines()) == 1 and "pedthrow --help" in done.stderr


# ------------------------------------------------------------------ speed


def test_speed_json_equals_the_core_with_paper_defaults(capsys):
    data = run_json(["speed", "18.78"], capsys)
    v = pt.vehicle_speed(18.78)
    assert data["vehicle_speed"] == v
    assert data["units"] == {"speed": "m/s", "length": "m", "mass": "kg", "angle": "deg"}
    comps = pt.throw_components(v).as_dict()
    for key in ("v_p0", "t_R", "R", "s", "x_L"):
        assert data["components"][key] == comps[key], key
    assert data["components"]["stuck"] is False
    assert data["f_eq"] == pt.feq(v, 18.78)
    comparison = {c["key"]: c["value"] for c in data["comparison"]}
    assert comparison["index_evans-smith"] == pt.index_speed(18.78)
    assert comparison["index_happer"] == pt.index_speed(18.78, coefficients="happer")
    assert comparison["searle_min"] == pt.searle_min_speed(18.78, h=1.0, mu=0.74)
    assert comparison["searle_max"] == pt.searle_max_speed(18.78, h=1.0, mu=0.74)
    assert data["parameters"]["x_L"]["model"].startswith("bilinear")


def test_speed_json_every_model_parameter_reaches_the_core(capsys):
    options = ["--theta", "10", "--phi", "-3", "--h", "0.9", "--f-p", "0.8", "--mu", "0.7",
               "--alpha", "1.1", "--m-c", "1500", "--m-p", "80", "--x-L", "1.0",
               "--g", "9.8"]
    data = run_json(["speed", "20", *options], capsys)
    expected = pt.vehicle_speed(20.0, theta=10.0, phi=-3.0, h=0.9, f_p=0.8, mu=0.7,
                                alpha=1.1, m_c=1500.0, m_p=80.0, x_L=1.0, g=9.8)
    assert data["vehicle_speed"] == expected
    assert data["parameters"]["x_L"] == 1.0 and data["parameters"]["g"] == 9.8


def test_speed_underscore_spelling_of_options_is_accepted(capsys):
    a = run_json(["speed", "20", "--f_p", "0.8", "--m_p", "80"], capsys)
    b = run_json(["speed", "20", "--f-p", "0.8", "--m-p", "80"], capsys)
    assert a["vehicle_speed"] == b["vehicle_speed"] == pt.vehicle_speed(20.0, f_p=0.8,
                                                                         m_p=80.0)


def test_speed_forward_preset(capsys):
    data = run_json(["speed", "7", "--collision", "forward"], capsys)
    assert data["vehicle_speed"] == pt.vehicle_speed(7.0, collision="forward")
    assert data["parameters"]["h"] == 0.4 and data["parameters"]["x_L"] == 0.0  # Table 1
    assert any("wrap collisions" in n for n in data["notes"])


@pytest.mark.parametrize(
    "units, length_units, speed_unit, length_unit, mass_unit",
    [
        ("m/s", None, "m/s", "m", "kg"),
        ("km/h", None, "km/h", "m", "kg"),
        ("mph", None, "mph", "ft", "lb"),  # pedthrow.units.UNIT_SYSTEMS: mph implies ft, lb
        ("mph", "m", "mph", "m", "lb"),
        ("km/h", "ft", "km/h", "ft", "kg"),
    ],
)
def test_speed_units(capsys, units, length_units, speed_unit, length_unit, mass_unit):
    args = ["speed", "60", "--units", units, "--m-p", "150"]
    if length_units:
        args += ["--length-units", length_units]
    data = run_json(args, capsys)
    assert data["units"] == {"speed": speed_unit, "length": length_unit, "mass": mass_unit,
                             "angle": "deg"}
    v = pt.vehicle_speed(to_si(60.0, length_unit), m_p=to_si(150.0, mass_unit))
    assert data["vehicle_speed"] == from_si(v, speed_unit)
    comps = pt.throw_components(v, m_p=to_si(150.0, mass_unit))
    assert data["components"]["R"] == from_si(float(comps.R), length_unit)


def test_speed_bilinear_x_L_in_user_units(capsys):
    data = run_json(["speed", "60", "--units", "mph", "--x-L-bilinear", "2", "5", "10", "45"],
                    capsys)
    xl = pt.BilinearXL(x1=to_si(2.0, "ft"), x2=to_si(5.0, "ft"), v1=to_si(10.0, "mph"),
                       v2=to_si(45.0, "mph"))
    assert data["vehicle_speed"] == from_si(pt.vehicle_speed(to_si(60.0, "ft"), x_L=xl), "mph")


def test_speed_text_table_shows_the_worked_example(capsys):
    status, out, err = run(["speed", "18.78", "--units", "km/h"], capsys)
    assert status == 0 and err == ""
    lines = out.splitlines()
    headline = next(line for line in lines if "IMPACT SPEED" in line)
    assert "55.6 km/h" in headline and "15.45 m/s" in headline and "34.6 mph" in headline
    assert "52.5 km/h" in next(line for line in lines if "Happer" in line)
    assert "46.8 km/h" in next(line for line in lines if "Searle, minimum" in line)
    assert "58.3 km/h" in next(line for line in lines if "Searle, maximum" in line)
    assert "0.648" in next(line for line in lines if "f_eq" in line)


def test_speed_marks_given_parameters_and_notes(capsys):
    _, out, _ = run(["speed", "80", "--theta", "7"], capsys)
    theta_line = next(line for line in out.splitlines() if "launch angle" in line)
    assert theta_line.lstrip().startswith("*theta")
    assert "caution threshold" in out  # 80 m throw: above pedthrow's 25 m/s caution threshold


def test_speed_comparison_outside_its_domain_is_n_a_not_a_number(capsys):
    # s_p = 0.6 m < mu h = 0.74 m: Searle's root is negative; the model's speed still exists.
    data = run_json(["speed", "0.6"], capsys)
    searle = next(c for c in data["comparison"] if c["key"] == "searle_min")
    assert searle["value"] is None and "mu h" in searle["reason"]
    assert data["vehicle_speed"] == pt.vehicle_speed(0.6)
    _, out, _ = run(["speed", "0.6"], capsys)
    assert "n/a" in next(line for line in out.splitlines() if "Searle, minimum" in line)


# ------------------------------------------------------------------ throw and the others


def test_throw_json_equals_the_core(capsys):
    data = run_json(["throw", "50", "--units", "km/h"], capsys)
    v = 50 / 3.6
    assert data["throw_distance"] == pt.throw_distance(to_si(50.0, "km/h"))
    assert round(data["throw_distance"], 2) == 15.45  # throw_distance docstring example
    comps = pt.throw_components(to_si(50.0, "km/h")).as_dict()
    for key in ("t_R", "R", "s", "x_L"):
        assert data["components"][key] == comps[key]
    assert math.isclose(data["comparison"][0]["value"], pt.index_throw_distance(v),
                        rel_tol=1e-15)


def test_throw_text_names_the_intermediates(capsys):
    status, out, _ = run(["throw", "10", "--collision", "forward"], capsys)
    assert status == 0
    for label in ("THROW DISTANCE", "flight time t_R", "flight range R", "slide s", "x_L",
                  "stuck at ground impact"):
        assert label in out
    assert "6.83 m" in out  # throw_distance(10, forward) = 6.83 m (core docstring)


def test_throw_reports_sticking(capsys):
    data = run_json(["throw", "2"], capsys)
    assert data["components"]["stuck"] is True
    assert data["components"]["s"] == 0.0
    assert any("sticks" in n for n in data["notes"])


def test_feq_eq13(capsys):
    data = run_json(["feq", "50", "18.78", "--units", "km/h"], capsys)
    assert data["f_eq"] == pt.feq(to_si(50.0, "km/h"), 18.78)
    assert round(data["f_eq"], 3) == 0.524  # Eq 13 docstring example


def test_hill_fp_eq21_and_eq19(capsys):
    data = run_json(["hill-fp", "8", "4"], capsys)
    assert data["f_p"] == pt.hill_fp(8.0, 4.0) and round(data["f_p"], 4) == 0.6424
    assert data["hill_drag"] == pt.hill_drag(8.0, 4.0) and round(data["hill_drag"], 4) == 0.8155
    feet = run_json(["hill-fp", "18", "13", "--units", "mph", "--height", "0.33"], capsys)
    assert feet["f_p"] == pt.hill_fp(to_si(18.0, "mph"), to_si(13.0, "ft"), h=to_si(0.33, "ft"))


def test_rest_gap_eq11(capsys):
    data = run_json(["rest-gap", "10", "--collision", "forward"], capsys)
    m = pt.vehicle_motion(10.0, collision="forward")
    assert data["d"] == m.d and round(data["d"], 3) == 2.841  # vehicle_motion docstring
    assert data["s_2"] == m.s_2
    given = run_json(["rest-gap", "50", "--units", "km/h", "--throw", "15", "--s-1", "3",
                      "--a-2", "0.7"], capsys)
    m = pt.vehicle_motion(to_si(50.0, "km/h"), s_1=3.0, a_2=0.7, s_p=15.0)
    assert given["d"] == m.d and given["s_p"] == 15.0


def test_table_csv_by_speed(capsys):
    status, out, _ = run(["table", "--units", "km/h", "--from", "20", "--to", "60",
                          "--step", "10"], capsys)
    assert status == 0
    lines = out.splitlines()
    assert lines[0] == "speed [km/h],throw [m],t_R [s],R [m],s [m],x_L [m],stuck"
    assert len(lines) == 1 + 5
    for line in lines[1:]:
        speed, throw, *_rest, stuck = line.split(",")
        expected = pt.throw_distance(to_si(float(speed), "km/h"))
        assert float(throw) == round(expected, 4)  # the CSV prints 4 decimals
        assert stuck in ("0", "1")


def test_table_csv_by_throw_and_to_file(capsys, tmp_path):
    target = tmp_path / "throws.csv"
    status, out, _ = run(["table", "--by", "throw", "--from", "5", "--to", "25", "--step",
                          "5", "--output", str(target)], capsys)
    assert status == 0 and out == ""
    rows = [line.split(",") for line in target.read_text().splitlines()[1:]]
    assert [float(r[1]) for r in rows] == [5.0, 10.0, 15.0, 20.0, 25.0]
    for r in rows:
        assert float(r[0]) == round(pt.vehicle_speed(float(r[1])), 4)


def test_table_json(capsys):
    data = run_json(["table", "--from", "0", "--to", "2"], capsys)
    assert [row[0] for row in data["rows"]] == [0.0, 1.0, 2.0]
    assert data["rows"][2][1] == pt.throw_distance(2.0)


def test_workbooks_calls_the_generator(capsys, tmp_path, monkeypatch):
    calls = []

    def write_workbooks(directory):
        calls.append(directory)
        return [directory / "pedthrow-reconstruction.xlsx"]

    fake = types.ModuleType("pedthrow_workbooks")
    fake.write_workbooks = write_workbooks
    monkeypatch.setitem(sys.modules, "pedthrow_workbooks", fake)
    target = tmp_path / "new" / "dir"
    data = run_json(["workbooks", str(target)], capsys)
    assert calls == [target] and target.is_dir()
    assert data["files"] == [str(target / "pedthrow-reconstruction.xlsx")]


def test_workbooks_missing_generator_is_a_clear_exit_2(capsys, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pedthrow_workbooks", types.ModuleType("pedthrow_workbooks"))
    status, out, err = run(["workbooks", str(tmp_path)], capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "write_workbooks" in err


def test_png_figure(capsys, tmp_path):
    target = tmp_path / "case.png"
    status, out, _ = run(["speed", "18.78", "--units", "km/h", "--png", str(target)], capsys)
    assert status == 0 and str(target) in out
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert target.stat().st_size > 20_000  # a drawn figure, not an empty canvas
    status, _, _ = run(["throw", "30", "--units", "mph", "--png", str(target)], capsys)
    assert status == 0


def test_png_without_matplotlib_is_exit_2(capsys, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pedthrow_calc.figure", None)  # import fails
    status, _, err = run(["speed", "18.78", "--png", str(tmp_path / "x.png")], capsys)
    assert status == 2 and err.count("\n") == 1 and "--png" in err and "matplotlib" in err


# ------------------------------------------------------------------ help


@pytest.mark.parametrize("command", ["speed", "throw", "range", "report", "fit", "feq",
                                     "hill-fp", "rest-gap", "table", "workbooks", "window"])
def test_help_has_an_example_per_command(capsys, command):
    with pytest.raises(SystemExit) as exit_:
        cli.main([command, "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert "examples:" in out and f"pedthrow {command}" in out.split("examples:")[1]


def test_top_level_help_lists_every_command(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    out = capsys.readouterr().out
    for command in ("speed", "throw", "range", "fit", "feq", "hill-fp", "rest-gap", "table",
                    "workbooks", "window"):
        assert f"pedthrow {command}" in out


# ------------------------------------------------------------------ bad input

BAD = [
    # (args, words the one line must contain)
    (["speed", "18", "--theta", "95"], ["--theta", "-60 <= value <= 60 deg"]),
    (["speed", "18", "--theta", "nan"], ["--theta", "-60 <= value <= 60"]),
    (["speed", "18", "--h", "-1"], ["--h", "0 <= value <= 5 m"]),
    (["speed", "18", "--h", "-1", "--units", "mph"], ["--h", "0 <= value <= 16.4042 ft"]),
    (["speed", "18", "--f-p", "0"], ["--f-p", "> 0"]),
    (["speed", "18", "--f-p", "abc"], ["--f-p", "> 0", "'abc'"]),
    (["speed", "18", "--mu", "-0.1"], ["--mu", ">= 0"]),
    (["speed", "18", "--alpha", "0"], ["--alpha", "0 < value <= 2"]),
    (["speed", "18", "--m-c", "0"], ["--m-c", "> 0 kg"]),
    (["speed", "18", "--m-p", "-65", "--units", "mph"], ["--m-p", "> 0 lb"]),
    (["speed", "18", "--x-L", "-1"], ["--x-L", ">= 0 m"]),
    (["speed", "18", "--g", "inf"], ["--g", "> 0"]),
    (["speed", "18", "--phi", "40"], ["--f-p/--phi", "tan|phi|"]),
    (["speed", "0.2"], ["THROW", "minimum throw", "0.5 m"]),
    (["speed", "1", "--units", "mph"], ["THROW", "minimum throw", "1.64 ft"]),
    (["speed", "inf"], ["THROW", "finite"]),
    (["speed"], ["THROW", "required"]),
    (["speed", "18", "--units", "kph"], ["--units", "m/s", "km/h", "mph"]),
    (["speed", "18", "--length-units", "yd"], ["--length-units", "'m'", "'ft'"]),
    (["speed", "18", "--collision", "side"], ["--collision", "wrap", "forward"]),
    (["speed", "18", "--x-L", "1", "--x-L-bilinear", "0.5", "1.5", "5", "20"],
     ["--x-L-bilinear", "not both"]),
    (["speed", "18", "--x-L-bilinear", "0.5", "1.5", "20", "5"], ["--x-L-bilinear", "v2 > v1"]),
    (["speed", "18", "--x-L-bilinear", "0.5", "1.5"], ["--x-L-bilinear", "4"]),
    (["speed", "18", "--thta", "5"], ["unrecognized", "--thta"]),
    (["speed", "18", "--the", "5"], ["unrecognized", "--the"]),  # no silent abbreviations
    (["throw", "-5"], ["SPEED", "0 <= value <= 150 m/s"]),
    (["throw", "10", "--phi", "-95"], ["--phi", "-90 < value < 90"]),
    (["feq", "10", "0"], ["THROW", "> 0"]),
    (["hill-fp", "8", "0"], ["SLIDE", "> 0"]),
    (["hill-fp", "8", "4", "--height", "-0.1"], ["--height", "0 <= value <= 5 m"]),
    (["rest-gap", "0"], ["SPEED", "0 < value <= 150 m/s"]),
    (["rest-gap", "10", "--a-2", "0"], ["--a-2", "> 0"]),
    (["rest-gap", "10", "--throw", "-1"], ["--throw", ">= 0"]),
    (["table", "--step", "0"], ["--step", "> 0"]),
    (["table", "--from", "10", "--to", "5"], ["--from/--to", "at least --from"]),
    (["table", "--by", "throw", "--from", "0.1"], ["--from", "minimum throw"]),
    (["frobnicate"], ["invalid choice", "frobnicate"]),
    (["--units", "m/s"], ["COMMAND", "invalid choice"]),  # options follow the command
]


@pytest.mark.parametrize("args, words", BAD, ids=[" ".join(b[0]) for b in BAD])
def test_bad_input_exits_2_with_one_line(capsys, args, words):
    try:
        status = cli.main(args)
    except SystemExit as exit_:  # what argparse itself finds
        status = exit_.code
    out, err = capsys.readouterr()
    assert status == 2
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.startswith("pedthrow")
    assert "Traceback" not in err
    for word in words:
        assert word in err, (word, err)


def test_bad_input_in_a_subprocess_has_no_traceback():
    # The real process: exit status 2 and exactly one line on stderr.
    for args in (["speed", "18", "--theta", "95"], ["speed", "0.2"], ["speed", "18", "--phi",
                                                                         "40"]):
        done = subprocess.run([sys.executable, "-m", "pedthrow_calc", *args], capture_output=True,
                              text=True, timeout=60)
        assert done.returncode == 2, args
        assert done.stdout == ""
        assert len(done.stderr.splitlines()) == 1 and "Traceback" not in done.stderr


def test_window_without_a_display_is_one_line_exit_2():
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    done = subprocess.run([sys.executable, "-m", "pedthrow_calc", "window"], capture_output=True,
                          text=True, timeout=60, env=env)
    assert done.returncode == 2
    assert len(done.stderr.splitlines()) == 1 and "cannot open the window" in done.stderr


def test_calc_doctests():
    import doctest

    from pedthrow_calc import case

    failed, attempted = doctest.testmod(case)
    assert attempted >= 2 and failed == 0


def test_workbooks_real_generator(capsys, tmp_path):
    from pedthrow_workbooks import TEMPLATES

    data = run_json(["workbooks", str(tmp_path / "out")], capsys)
    assert len(data["files"]) == len(TEMPLATES)  # every template, each a whole workbook
    for name in data["files"]:
        assert Path(name).parent == tmp_path / "out"
        assert Path(name).read_bytes()[:2] == b"PK"  # an .xlsx is a zip


# argparse's help option as the calculator's parsers read it, and its near misses
HELP_LIKE = ["-h", "-hh", "--help", "--he", "--hel", "--help=", "-h5", "-H", "- h", "-h "]
_NUMBERISH = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**6, 10**6).map(str),
    st.text(max_size=8),
    st.sampled_from(["", " ", "1e999", "-0", "nan", "1,5", "0x10", "--", *HELP_LIKE]),
)


def reads_as_help(token: str) -> bool:
    """Whether argparse reads ``token`` as the help option of the calculator's parsers:
    ``--help``, or ``-h`` alone or grouped with itself (``-hh``: it is the only one-letter
    flag). Not an abbreviation such as ``--he``: the parsers are built with
    ``allow_abbrev=False``, so that is an unknown option, refused (exit 2)."""
    return token == "--help" or re.fullmatch(r"-h+", token) is not None


def command_help(command: str) -> str:
    """``pedthrow COMMAND --help``'s text, from the parser itself."""
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[command].format_help()


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    command=st.sampled_from(["speed", "throw", "rest-gap"]),
    value=_NUMBERISH,
    options=st.lists(
        st.tuples(st.sampled_from(["--theta", "--phi", "--h", "--f-p", "--mu", "--alpha",
                                   "--m-c", "--m-p", "--x-L", "--g"]), _NUMBERISH),
        max_size=3,
    ),
    units=st.sampled_from(["m/s", "km/h", "mph"]),
)
def test_any_input_answers_or_exits_2_with_one_line(capsys, command, value, options, units):
    # Whatever is typed: the core's answer to what was typed (read as a number, converted
    # to SI as the unit system says), or exit 2 and one line.
    args = [command, value, "--units", units, "--json"]
    for option, text in options:
        args += [option, text]
    try:
        status = cli.main(args)
    except SystemExit as exit_:
        status = exit_.code
    out, err = capsys.readouterr()
    if reads_as_help(value):
        # the first argument after the command: argparse reads the help option before any
        # other (a help token in an option's place is that option's missing value: exit 2)
        assert (status, out, err) == (0, command_help(command), "")
    elif status == 0:
        data = json.loads(out)
        given = {option[2:].replace("-", "_"): text for option, text in options}  # last wins
        given = {name: text for name, text in given.items() if text.strip()}  # blank: preset
        key, expected = core_answer(command, value, given, units)
        assert data[key] == expected and err == ""
    else:
        assert status == 2 and out == ""
        assert err.count("\n") == 1 and err.startswith("pedthrow"), err
        assert "Traceback" not in err


def si_value(name: str, text: str, units: str) -> float:
    """The SI value of a model parameter typed as ``text`` in the unit system ``units``
    (lengths m or ft, masses kg or lb, g in m/s^2 or ft/s^2, angles deg), read by Python's
    own float(): an independent reading of what the calculator accepted."""
    system = UNIT_SYSTEMS[units]
    kind = pt.DOMAINS[name].kind
    unit = {"length": system["length"], "acceleration": system["length"],
            "mass": system["mass"], "speed": system["speed"]}.get(kind)
    return to_si(float(text), unit) if unit else float(text)


def core_answer(command: str, value: str, given: dict[str, str], units: str,
                collision: str = "wrap") -> tuple[str, float]:
    """(the JSON key, the core's number for it in the user's unit) for ``command`` typed
    with ``value`` and the model parameters ``given`` (name -> text): the same conversions
    (pedthrow.units) and the same core call, so the same floats."""
    system = UNIT_SYSTEMS[units]
    params = {name: si_value(name, text, units) for name, text in given.items()}
    if command == "speed":
        v = pt.vehicle_speed(to_si(float(value), system["length"]), collision=collision,
                             **params)
        return "vehicle_speed", from_si(v, system["speed"])
    speed = to_si(float(value), system["speed"])
    if command == "throw":
        return "throw_distance", from_si(pt.throw_distance(speed, collision=collision,
                                                           **params), system["length"])
    return "d", from_si(pt.vehicle_motion(speed, collision=collision, **params).d,
                        system["length"])


@pytest.mark.parametrize("args", [["throw", "1e200"], ["rest-gap", "1e200"],
                                  ["feq", "1e200", "1"], ["hill-fp", "1e200", "1"],
                                  ["table", "--to", "1e200", "--step", "1e199"]])
def test_overflow_is_an_error_not_a_null_answer(capsys, args):
    # Absurd speeds: the core refuses them (speeds above 150 m/s); the CLI must not print
    # "n/a" / null as the answer with exit 0, nor numpy's warnings on stderr.
    status = cli.main([*args, "--json"])
    out, err = capsys.readouterr()
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "<= 150 m/s" in err
