"""The frozen calculator, dist/pedthrow/pedthrow (built by `bash build/build.sh`): its answers
are the core's, bad input exits 2 with one line, the window starts under Xvfb, and the case
report it writes is the source calculator's, byte for byte but for the creation date (the
same numpy, scipy and matplotlib are frozen, with matplotlib's own fonts).

Without the binary these tests skip, unless the environment variable CI is set: then the
binary must exist. scripts/test builds it while the suite runs and names in
PEDTHROW_BUILD_STATUS the file the build's exit status is written to when it ends: these
tests wait for it (a failed build fails them).
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import subprocess
import time
import zipfile
from pathlib import Path

import pedthrow as pt
import pytest
from pedthrow.units import from_si, to_si
from test_calculator_window import EMPTY_TITLE, EXPECTED_TITLE, drive_window, xvfb_display

ROOT = Path(__file__).resolve().parents[1]
BINARY = ROOT / "dist" / "pedthrow" / "pedthrow"

__all__ = ["xvfb_display"]  # the fixture, imported for the window test below


BUILD_WAIT = 1800  # s: PyInstaller takes one to two minutes, longer on a loaded machine


def _wait_for_the_build() -> None:
    """Where scripts/test builds the binary while the suite runs: wait until the build has
    ended (its exit status is in the file PEDTHROW_BUILD_STATUS names); fail if it failed."""
    status = os.environ.get("PEDTHROW_BUILD_STATUS")
    if not status:
        return
    deadline = time.monotonic() + BUILD_WAIT
    while not os.path.exists(status):
        if time.monotonic() > deadline:
            pytest.fail(f"the frozen build did not end within {BUILD_WAIT} s")
        time.sleep(0.5)
    with open(status) as f:
        code = f.read().strip()
    if code != "0":
        pytest.fail(f"the frozen build failed (bash build/build.sh: exit {code}); "
                    "scripts/test prints its output when the suite is done")


@pytest.fixture(scope="module")
def binary() -> Path:
    _wait_for_the_build()
    if not BINARY.is_file():
        message = f"{BINARY} not built: run `bash build/build.sh`"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return BINARY


def run(binary, *args, timeout=60, env=None):
    return subprocess.run([str(binary), *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_binary_speed_json_equals_the_core(binary):
    done = run(binary, "speed", "18.78", "--json")
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    assert data["vehicle_speed"] == pt.vehicle_speed(18.78)  # same core, same floats
    assert data["pedthrow_version"] == pt.__version__


def test_binary_speed_json_with_units_and_parameters(binary):
    done = run(binary, "speed", "61.6", "--units", "mph", "--phi", "-2", "--f-p", "0.8",
               "--collision", "forward", "--json")
    assert done.returncode == 0, done.stderr
    expected = pt.vehicle_speed(to_si(61.6, "ft"), phi=-2.0, f_p=0.8, collision="forward")
    assert json.loads(done.stdout)["vehicle_speed"] == from_si(expected, "mph")


def test_binary_throw_and_worked_example(binary):
    done = run(binary, "throw", "50", "--units", "km/h", "--json")
    assert json.loads(done.stdout)["throw_distance"] == pt.throw_distance(to_si(50.0, "km/h"))
    done = run(binary)
    assert done.returncode == 0 and "55.6 km/h" in done.stdout  # README worked example


def test_binary_range_json_equals_the_core(binary):
    # pedthrow.uncertainty (imported lazily by the core) is in the frozen build;
    # Fig 6 spreads, 100,000 draws, the fixed seed 1: the same floats as the core.
    done = run(binary, "range", "18.78", "--preset", "fig6", "--units", "km/h", "--json")
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    r = pt.speed_range(18.78, **pt.FIG6_SPREADS, n=100_000, seed=1)
    assert (data["low"], data["median"], data["high"]) == tuple(
        from_si(v, "km/h") for v in (r.low, r.median, r.high))
    assert data["seed"] == 1 and data["truncated"] == {"f_p": 1}


def test_binary_fit_json_equals_the_core(binary, tmp_path):
    # pedthrow.fitting (scipy.optimize) is in the frozen build.
    import numpy as np

    speeds = np.linspace(6.0, 20.0, 8)
    throws = pt.throw_distance(speeds, f_p=0.75, theta=10.0) + np.array(
        [0.3, -0.2, 0.5, -0.4, 0.1, 0.0, -0.3, 0.2])
    path = tmp_path / "tests.csv"
    path.write_text("speed,throw\n" + "".join(f"{float(v)!r},{float(s)!r}\n"
                                             for v, s in zip(speeds, throws, strict=True)))
    done = run(binary, "fit", str(path), "--json")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)["summary"]
    expected = pt.fit_test_data(speeds, throws).summary()
    # the frozen numpy/scipy are the installed ones: the same floats (NaN is JSON null)
    assert summary == {k: (None if v != v else v) for k, v in expected.items()}


@pytest.mark.parametrize(
    "args, word",
    [
        (["speed", "18", "--theta", "95"], "--theta"),
        (["speed", "0.2"], "THROW"),
        (["speed", "18", "--phi", "40"], "--f-p/--phi"),
        (["speed", "18", "--units", "kph"], "--units"),
        (["speed"], "THROW"),
        (["range", "18.78", "--spread", "h=N(1, 0.5)"], "--spread h"),
        (["range", "18.78", "--spread", "foo=1"], "--spread"),
        (["fit", "/nonexistent/tests.csv"], "tests.csv"),
    ],
)
def test_binary_bad_input_exits_2_with_one_line(binary, args, word):
    done = run(binary, *args)
    assert done.returncode == 2
    assert done.stdout == ""
    assert len(done.stderr.splitlines()) == 1 and word in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize("value", [" ", "abc", "1.5", "-1", "99999999999999999999"])
@pytest.mark.parametrize("args", [["speed", "18.78"], ["range", "18.78", "--preset", "fig6"],
                                  ["report", "18.78", "-o", "OUT"]], ids=lambda a: a[0])
def test_binary_refuses_a_bad_source_date_epoch_naming_it(binary, tmp_path, args, value):
    # scipy's import (numpy's f2py) would fail on it with a traceback: the frozen program
    # checks it first, as the source calculator does
    args = [str(tmp_path / "case.pdf") if a == "OUT" else a for a in args]
    done = run(binary, *args, env={**os.environ, "SOURCE_DATE_EPOCH": value})
    assert done.returncode == 2 and done.stdout == "", done.stderr
    assert len(done.stderr.splitlines()) == 1 and "SOURCE_DATE_EPOCH" in done.stderr
    assert list(tmp_path.iterdir()) == []


def test_binary_png_figure(binary, tmp_path):
    target = tmp_path / "case.png"
    done = run(binary, "speed", "18.78", "--png", str(target))
    assert done.returncode == 0, done.stderr  # matplotlib is in the build
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_binary_window_starts_under_xvfb(binary, xvfb_display):
    seen = drive_window([str(binary), "window", "--units", "km/h"], xvfb_display)
    assert seen["mapped"], seen
    assert seen["first_title"] == EMPTY_TITLE
    assert seen["title"] == EXPECTED_TITLE, seen
    assert seen["returncode"] == 0, seen


def test_binary_writes_the_workbooks(binary, tmp_path):
    from pedthrow_workbooks import TEMPLATES

    done = run(binary, "workbooks", str(tmp_path / "frozen"), "--json")
    assert done.returncode == 0, done.stderr
    files = [Path(name) for name in json.loads(done.stdout)["files"]]
    assert sorted(f.name for f in files) == sorted(TEMPLATES)
    assert source("workbooks", str(tmp_path / "source")).returncode == 0
    for frozen in files:  # the source calculator's workbooks, but for their creation time
        assert _workbook_parts(frozen) == _workbook_parts(tmp_path / "source" / frozen.name)


def _workbook_parts(path: Path) -> dict[str, bytes]:
    """An .xlsx's parts (a zip), without docProps/core.xml (its creation time)."""
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist() if n != "docProps/core.xml"}


def source(*args) -> subprocess.CompletedProcess:
    """The source calculator's exit status and output for ``args``: ``pedthrow_calc.cli``
    run in this process (the code ``python -m pedthrow_calc`` runs, without starting and
    importing numpy, scipy and matplotlib in another interpreter for each comparison)."""
    from pedthrow_calc import cli

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = cli.main(list(args))
        except SystemExit as exit_:  # argparse's own exits (--help)
            status = exit_.code
    return subprocess.CompletedProcess(list(args), status, out.getvalue(), err.getvalue())


# ------------------------------------------------------------------ every command, frozen
# Each command of `pedthrow --help`, run frozen and from source (in this process: source())
# with the same arguments: the same exit status and the same output, byte for byte (the
# same numpy, scipy and matplotlib are frozen). The report, the workbooks and the window
# have their own tests above (a file written, a display); every other command is here, as
# text and as JSON.
COMMAND_CASES = {
    "speed": [["speed", "18.78", "--units", "km/h"], ["speed", "61.6", "--units", "mph",
                                                        "--phi", "-2", "--json"]],
    "throw": [["throw", "50", "--units", "km/h"], ["throw", "15", "--collision", "forward",
                                                     "--json"]],
    "feq": [["feq", "50", "18.78", "--units", "km/h"], ["feq", "13.89", "18.78", "--json"]],
    "hill-fp": [["hill-fp", "8", "4"], ["hill-fp", "8", "4", "--height", "0.9", "--json"]],
    "rest-gap": [["rest-gap", "50", "--units", "km/h", "--s-1", "5"],
                 ["rest-gap", "15", "--throw", "15.4", "--json"]],
    "table": [["table", "--to", "20"], ["table", "--units", "km/h", "--from", "20", "--to",
                                        "80", "--step", "10"]],
    "range": [["range", "18.78", "--preset", "fig6", "--units", "km/h", "--sensitivity"],
              ["range", "18.78", "--spread", "f_p=0.05", "--samples", "2000", "--json"]],
    "fit": [["fit", "{tests.csv}"], ["fit", "{tests.csv}", "--collision", "forward",
                                     "--json"]],
    "validate": [["validate"], ["validate", "--data", "{staged.csv}", "--json"]],
    "reconstruct": [["reconstruct", "--example"], ["reconstruct", "{case.toml}", "--json"]],
}
OWN_TESTS = {"report": "test_binary_writes_the_source_report",
             "workbooks": "test_binary_writes_the_workbooks",
             "window": "test_binary_window_starts_under_xvfb"}


def _commands_of_the_help(binary) -> set[str]:
    done = run(binary, "--help")
    assert done.returncode == 0, done.stderr
    listing = done.stdout.split("positional arguments:", 1)[1].split("options:", 1)[0]
    return {m.group(1) for m in re.finditer(r"^ {4}([a-z][a-z-]*)\b", listing, re.M)}


def test_every_command_of_the_help_is_run_frozen(binary):
    commands = _commands_of_the_help(binary)
    assert len(commands) >= 11
    assert commands == set(COMMAND_CASES) | set(OWN_TESTS)
    assert all(callable(globals()[name]) for name in OWN_TESTS.values())
    for command in sorted(commands):  # and each one's own help
        done = run(binary, command, "--help")
        assert done.returncode == 0 and done.stdout.startswith("usage: pedthrow " + command)


def _fit_data(folder: Path) -> Path:
    import numpy as np

    speeds = np.linspace(6.0, 20.0, 8)
    throws = pt.throw_distance(speeds, f_p=0.75, theta=10.0) + np.array(
        [0.3, -0.2, 0.5, -0.4, 0.1, 0.0, -0.3, 0.2])
    path = folder / "tests.csv"
    path.write_text("speed,throw\n" + "".join(f"{float(v)!r},{float(s)!r}\n"
                                              for v, s in zip(speeds, throws, strict=True)))
    return path


def _staged_tests(folder: Path) -> Path:
    """A user's own staged tests in the columns `pedthrow validate --data` reads."""
    path = folder / "staged.csv"
    path.write_text("speed_kmh,throw_m\n40.0,10.6\n55.0,17.5\n", encoding="utf-8")
    return path


def _case_file(folder: Path) -> Path:
    """The calculator's example case file, with fewer draws (the frozen and the source
    calculator must print the same answer, not a precise one)."""
    from pedthrow_calc.casefile import EXAMPLE

    path = folder / "case.toml"
    text = EXAMPLE.replace("n = 100_000", "n = 20_000")
    assert text != EXAMPLE
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("args", [args for cases in COMMAND_CASES.values() for args in cases],
                         ids=lambda args: " ".join(args))
def test_binary_command_prints_what_the_source_prints(binary, tmp_path, args):
    files = {"{tests.csv}": str(_fit_data(tmp_path)), "{case.toml}": str(_case_file(tmp_path)),
             "{staged.csv}": str(_staged_tests(tmp_path))}
    args = [files.get(a, a) for a in args]
    frozen = run(binary, *args, timeout=120)
    from_source = source(*args)
    assert frozen.returncode == from_source.returncode == 0, frozen.stderr + from_source.stderr
    assert frozen.stdout == from_source.stdout and frozen.stderr == from_source.stderr
    assert frozen.stdout.strip()


REPORT_ARGS = ["report", "18.78", "--preset", "fig6", "--units", "km/h", "--case", "2024/117"]


def _without_creation_date(data: bytes) -> bytes:
    return re.sub(rb"/CreationDate \(D:[0-9Z+\-']+\)", b"", data)


def test_binary_writes_the_source_report(binary, tmp_path, monkeypatch):
    frozen, from_source = tmp_path / "frozen.pdf", tmp_path / "source.pdf"
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    done = run(binary, *REPORT_ARGS, "-o", str(frozen), env=dict(os.environ))
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert "report written to" in done.stdout and "58.4 km/h" in done.stdout
    assert source(*REPORT_ARGS, "-o", str(from_source)).returncode == 0
    assert frozen.read_bytes() == from_source.read_bytes()
    # and at the time of the run: the same but for the creation date
    monkeypatch.delenv("SOURCE_DATE_EPOCH")
    assert run(binary, *REPORT_ARGS, "-o", str(frozen), env=dict(os.environ)).returncode == 0
    assert source(*REPORT_ARGS, "-o", str(from_source)).returncode == 0
    assert _without_creation_date(frozen.read_bytes()) == \
        _without_creation_date(from_source.read_bytes())
    html = tmp_path / "case.html"
    assert run(binary, *REPORT_ARGS, "-o", str(html)).returncode == 0
    assert html.read_text(encoding="utf-8").count('src="data:image/png;base64,') == 4


def test_binary_report_of_a_bad_case_writes_nothing(binary, tmp_path):
    done = run(binary, "report", "0.2", "-o", str(tmp_path / "case.pdf"))
    assert done.returncode == 2 and done.stdout == ""
    assert len(done.stderr.splitlines()) == 1 and "THROW" in done.stderr
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ the command line's contract
# (exit 0 with the full answer, or exit 2 with one line naming the argument), frozen


@pytest.mark.parametrize("args", [["speed", "18.78"], ["feq", "13.89", "18.78"], ["--version"],
                                  []], ids=["speed", "feq", "--version", "(none)"])
def test_binary_full_device_is_one_line_and_exit_2(binary, args):
    # It exited 120 with Python's "Exception ignored ... flush" lines on stderr.
    with open("/dev/full", "w") as full:
        done = subprocess.run([str(binary), *args], stdout=full, stderr=subprocess.PIPE,
                              text=True, timeout=60)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "standard output" in done.stderr, done.stderr
    assert "No space left on device" in done.stderr


def test_binary_closed_stdout_is_not_a_silent_exit_0(binary):
    done = subprocess.run(["bash", "-c", f"exec '{binary}' speed 18.78 >&-"],
                          stderr=subprocess.PIPE, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "standard output" in done.stderr


@pytest.mark.parametrize(
    "args, word",
    [
        (["speed", "1,5"], "THROW"),
        (["speed", "1,000"], "THROW"),
        (["speed", "1.000,5"], "THROW"),
        (["speed", "2024-05-01"], "THROW"),
        (["speed", "TRUE"], "THROW"),
        (["throw", "15", "--f-p", "0,8"], "--f-p"),
        (["range", "18.78", "--preset", "fig6", "--samples", "1,000"], "--samples"),
    ],
)
def test_binary_ambiguous_or_overflowing_number_exits_2_naming_it(binary, args, word):
    done = run(binary, *args)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
    assert done.stderr.split(": error: ", 1)[1].startswith(f"{word}: "), done.stderr


def test_binary_huge_drag_factor_is_the_core_answer(binary):
    # f_p = mu = 1e308: the body sticks at ground impact and the throw is x_L + R, a finite
    # answer of the model (it once overflowed and was blamed on v_c0): the core's, exactly.
    done = run(binary, "speed", "18.78", "--f-p", "1e308", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["vehicle_speed"] == pt.vehicle_speed(18.78, f_p=1e308)


def test_binary_sensitivity_at_the_minimum_throw(binary):
    done = run(binary, "range", "0.5", "--spread", "f_p=0.05", "--samples", "500",
               "--sensitivity", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["sensitivity"]["rows"][0]["parameter"] == "throw"


def test_binary_png_at_the_speed_limit(binary, tmp_path):
    target = tmp_path / "case.png"
    done = run(binary, "throw", "149", "--png", str(target))
    assert done.returncode == 0, done.stderr  # matplotlib is in the build
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
