"""What the calculator settles before it imports numpy and scipy, and what a signal does.

SOURCE_DATE_EPOCH: unset or empty dates the report now; digits naming 0 to 9999-12-31
23:59:59 UTC date it then; anything else is refused by every command, exit 2 and one line
naming the variable -- never the traceback of scipy's import (numpy's f2py reads the variable
with ``int()``). Signals: SIGINT, SIGTERM and SIGHUP stop a command with one line and exit
128 + the signal, and leave no temporary ``.part`` file, at whatever moment they arrive
(real processes, real signals, random moments, a bounded number of runs).
"""

from __future__ import annotations

import datetime as dt
import os
import random
import re
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow_calc import cli, report, startup
from pedthrow_calc.files import write_atomically

ROOT = Path(__file__).resolve().parents[1]
SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])
BRIEF = ["", " ", "abc", "1.5", "-1", "99999999999999999999"]
"""The values a hostile pass tried; "" is unset, the others are refused."""
REFUSED = BRIEF[1:] + ["+5", "1e9", "0x10", " 1700000000", "1700000000\n", "1_700_000_000",
                       "\u0661\u0662", str(startup.EPOCH_MAX + 1), "9" * 5000]


def _env(**extra) -> dict:
    paths = [str(ROOT / part) for part in ("core", "addin", "workbooks", "calculator")]
    env = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}
    env["PYTHONPATH"] = os.pathsep.join(paths + [env.get("PYTHONPATH", "")])
    env.update(extra)
    return env


# ------------------------------------------------------------------ the rule


@given(seconds=st.integers(0, startup.EPOCH_MAX), zeros=st.integers(0, 3))
def test_digits_up_to_year_9999_are_that_second(seconds, zeros):
    text = "0" * zeros + str(seconds)
    assert startup.read_epoch(text) == seconds
    date = dt.datetime(1970, 1, 1, tzinfo=dt.UTC) + dt.timedelta(seconds=seconds)
    assert date.year <= 9999


@given(text=st.text(max_size=30))
def test_anything_but_digits_in_range_is_refused_naming_the_variable(text):
    accepted = bool(re.fullmatch(r"[0-9]+", text)) and int(text) <= startup.EPOCH_MAX
    if text == "":
        assert startup.read_epoch(text) is None
    elif accepted:
        assert startup.read_epoch(text) == int(text)
    else:
        with pytest.raises(startup.SettingError) as caught:
            startup.read_epoch(text)
        assert caught.value.parameter == "SOURCE_DATE_EPOCH"
        assert len(str(caught.value)) < 300  # the value is quoted, at most 40 characters


def test_the_last_second_of_9999_dates_the_report_and_the_next_is_refused(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", str(startup.EPOCH_MAX))
    assert startup.report_date() == dt.datetime(9999, 12, 31, 23, 59, 59, tzinfo=dt.UTC)
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    assert startup.report_date() == dt.datetime(1970, 1, 1, tzinfo=dt.UTC)
    monkeypatch.setenv("SOURCE_DATE_EPOCH", str(startup.EPOCH_MAX + 1))
    with pytest.raises(report.InputError) as caught:
        report._report_date()
    assert caught.value.parameter == "SOURCE_DATE_EPOCH"


# ------------------------------------------------------------------ every command refuses

COMMANDS = [
    [], ["--help"], ["--version"], ["speed", "18.78"], ["throw", "15"], ["feq", "13", "18"],
    ["hill-fp", "8", "4"], ["rest-gap", "15"], ["table"], ["range", "18.78", "--preset", "fig6"],
    ["report", "18.78", "-o", "OUT/case.pdf"], ["fit", "FILE"], ["workbooks", "OUT/books"],
    ["validate"], ["window"],
]


@pytest.mark.parametrize("args", COMMANDS, ids=[" ".join(c) or "(none)" for c in COMMANDS])
@SETTINGS
@given(value=st.sampled_from(REFUSED))
def test_every_command_refuses_a_bad_value_in_one_line(monkeypatch, capsys, tmp_path, args,
                                                       value):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", value)
    out_dir = tmp_path / "out"
    out_dir.mkdir(exist_ok=True)
    argv = [str(out_dir / a[4:]) if a.startswith("OUT/") else
            str(tmp_path / "tests.csv") if a == "FILE" else a for a in args]
    try:
        status = cli.main(argv)
    except SystemExit as exit_:
        status = exit_.code
    out, err = capsys.readouterr()
    assert status == 2 and out == "", (status, out, err)
    assert err.count("\n") == 1 and ": error: SOURCE_DATE_EPOCH: " in err, err
    assert list(out_dir.iterdir()) == []


def _run(args, value, cwd, timeout=300):
    return subprocess.run([sys.executable, "-m", "pedthrow_calc", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout,
                          env=_env(SOURCE_DATE_EPOCH=value))


# The commands that import scipy (and so numpy's f2py), in a fresh process: the variable is
# read before those imports could trip on it.
SCIPY_COMMANDS = [["range", "18.78", "--preset", "fig6", "--samples", "200"],
                  ["report", "18.78", "--samples", "200", "-o", "case.pdf"],
                  ["fit", "fit.csv"], ["validate", "--data", "tests.csv"]]


@pytest.mark.parametrize("value", BRIEF, ids=[repr(v) for v in BRIEF])
@pytest.mark.parametrize("args", SCIPY_COMMANDS, ids=[c[0] for c in SCIPY_COMMANDS])
def test_a_fresh_process_refuses_before_scipy_is_imported(tmp_path, args, value):
    (tmp_path / "fit.csv").write_text("speed,throw\n8,8.7\n10,12.2\n12,16.2\n14,20.7\n")
    (tmp_path / "tests.csv").write_text("speed_kmh,throw_m\n28.8,8.7\n36,12.2\n")
    done = _run(args, value, tmp_path)
    if value == "":  # empty is unset
        assert done.returncode == 0, done.stderr
        assert done.stderr == ""
        return
    assert done.returncode == 2 and done.stdout == "", done.stderr
    assert done.stderr.count("\n") == 1, done.stderr
    assert "error: SOURCE_DATE_EPOCH: must be empty or a whole number" in done.stderr
    assert not (tmp_path / "case.pdf").exists()


def test_the_workbooks_too(tmp_path):
    done = _run(["workbooks", str(tmp_path / "books")], "abc", tmp_path)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert "SOURCE_DATE_EPOCH" in done.stderr and not (tmp_path / "books").exists()


def test_a_value_set_aside_at_import_is_still_refused(monkeypatch):
    # pedthrow_calc took the value out of os.environ (so that scipy imports); the report's
    # date does not then silently become "now"
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    monkeypatch.setitem(startup._set_aside, "SOURCE_DATE_EPOCH", "abc")
    with pytest.raises(startup.SettingError):
        startup.check_environment()
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")  # set again: that value counts
    assert startup.source_date_epoch() == 1700000000


# ------------------------------------------------------------------ signals, in-process

SIGNALS = [s for s in (signal.SIGINT, signal.SIGTERM, getattr(signal, "SIGHUP", None)) if s]


def stop_signals_at_default() -> None:
    """A child's ``preexec_fn``: SIGINT, SIGTERM and SIGHUP at their defaults. Whoever
    started the tests may ignore one (a shell without job control starts a background
    command with SIGINT ignored), a child inherits that, and the calculator rightly keeps a
    signal ignored (test_a_signal_ignored_by_whoever_started_it_stays_ignored): a test that
    stops a child by a signal starts it with the signal caught as a user's terminal would."""
    for signum in SIGNALS:
        signal.signal(signum, signal.SIG_DFL)


@pytest.fixture
def stop_signals_not_ignored():
    """This process with SIGINT, SIGTERM and SIGHUP not ignored while the test runs (Python's
    own defaults where they were ignored: see :func:`stop_signals_at_default`)."""
    previous = {signum: signal.getsignal(signum) for signum in SIGNALS}
    for signum, handler in previous.items():
        if handler == signal.SIG_IGN:
            signal.signal(signum, signal.default_int_handler if signum == signal.SIGINT
                          else signal.SIG_DFL)
    yield
    for signum, handler in previous.items():
        signal.signal(signum, handler)


@pytest.mark.parametrize("signum", SIGNALS, ids=[s.name for s in SIGNALS])
@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(at=st.integers(0, 40), existing=st.booleans())
def test_a_signal_while_writing_removes_the_temporary_file(tmp_path, capsys,
                                                           stop_signals_not_ignored, signum,
                                                           at, existing):
    target = tmp_path / f"out-{at}-{existing}.csv"
    if existing:
        target.write_text("the previous file\n")

    def write():
        with write_atomically(target) as f:
            for i in range(41):
                if i == at:
                    os.kill(os.getpid(), signum)
                f.write(f"row {i}\n")
        return 0

    status = startup.guarded("pedthrow test", write)
    err = capsys.readouterr().err
    assert status == 128 + signum
    assert err == f"pedthrow test: stopped by {signal.Signals(signum).name}" + (
        " (Ctrl-C)" if signum == signal.SIGINT else "") + "; no file was left half-written\n"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".part")]
    if existing:
        assert target.read_text() == "the previous file\n"
    else:
        assert not target.exists()


def test_the_handlers_are_given_back(capsys):
    before = {s: signal.getsignal(s) for s in SIGNALS}
    assert cli.main(["speed", "18.78"]) == 0
    assert {s: signal.getsignal(s) for s in SIGNALS} == before


# ------------------------------------------------------------------ signals, real processes


def _caught(pid: int) -> int:
    """The mask of signals the process has handlers for (Linux /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return int(line.split()[1], 16)
    return 0


def _kill_when_guarded(process, signum, delay: float) -> bool:
    """Send ``signum`` ``delay`` s after the process has installed its handlers (SIGTERM is
    caught: before that a signal finds Python's defaults, not the calculator). False when
    the process ended first."""
    deadline = time.monotonic() + 120
    while process.poll() is None and time.monotonic() < deadline:
        try:
            if _caught(process.pid) & (1 << (signal.SIGTERM - 1)):
                break
        except OSError:
            return False
        time.sleep(0.005)
    time.sleep(delay)
    if process.poll() is not None:
        return False
    process.send_signal(signum)
    return True


needs_proc = pytest.mark.skipif(not Path("/proc/self/status").exists(),
                                reason="reads the handlers from /proc (Linux)")

SLOW_WRITER = textwrap.dedent("""
    import sys, time
    from pedthrow_calc import startup
    from pedthrow_calc.files import write_atomically

    def write():
        with write_atomically(sys.argv[1]) as f:
            for i in range(400):
                f.write("x" * 1000 + "\\n")
                f.flush()
                time.sleep(0.001)
        return 0

    sys.exit(startup.guarded("writer", write, final=True))
""")


@needs_proc
@pytest.mark.parametrize("signum", SIGNALS, ids=[s.name for s in SIGNALS])
def test_a_real_signal_at_a_random_moment_of_writing(tmp_path, signum):
    rng = random.Random(signum)
    for run in range(6):  # bounded: six kills per signal
        target = tmp_path / f"out{run}.txt"
        process = subprocess.Popen([sys.executable, "-c", SLOW_WRITER, str(target)],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                   env=_env(), preexec_fn=stop_signals_at_default)
        sent = _kill_when_guarded(process, signum, rng.uniform(0.0, 0.5))
        out, err = process.communicate(timeout=120)
        assert not [p.name for p in tmp_path.iterdir() if p.name.endswith(".part")]
        if sent and process.returncode == 128 + signum:
            assert err.count("\n") == 1 and "stopped by" in err, err
            assert not target.exists()
        else:
            # done; or done and then killed by the signal's default action, which Python
            # restores as the interpreter finalizes
            assert process.returncode in (0, -signum) and err == "", err
            assert target.stat().st_size == 400 * 1001


CLI_RUNS = [
    (["report", "18.78", "--samples", "2000", "-o", "case.pdf"], "case.pdf"),
    (["table", "--from", "0", "--to", "100", "--step", "0.002", "--output", "t.csv"], "t.csv"),
    (["range", "18.78", "--preset", "fig6", "--sample-out", "draws.csv"], "draws.csv"),
]


@needs_proc
@pytest.mark.parametrize("signum", SIGNALS, ids=[s.name for s in SIGNALS])
@pytest.mark.parametrize("args, name", CLI_RUNS, ids=[a[0] for a, _ in CLI_RUNS])
def test_a_command_stopped_at_a_random_moment_leaves_one_line_and_no_litter(tmp_path, signum,
                                                                           args, name):
    rng = random.Random(f"{signum}{name}")
    for _ in range(2):  # bounded: two kills per signal and command
        for p in tmp_path.iterdir():
            p.unlink()
        process = subprocess.Popen([sys.executable, "-m", "pedthrow_calc", *args],
                                   cwd=tmp_path, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, env=_env(),
                                   preexec_fn=stop_signals_at_default)
        sent = _kill_when_guarded(process, signum, rng.uniform(0.0, 2.5))
        out, err = process.communicate(timeout=300)
        left = sorted(p.name for p in tmp_path.iterdir())
        assert not [n for n in left if n.endswith(".part")], left
        assert "Traceback" not in err, err
        if process.returncode in (0, -signum):  # done (and killed as Python finalized)
            assert err == "" and name in left, err
            continue
        assert sent and process.returncode == 128 + signum, (process.returncode, err)
        assert out == "" and err.count("\n") == 1, err
        assert err == f"pedthrow {args[0]}: stopped by {signal.Signals(signum).name}" + (
            " (Ctrl-C)" if signum == signal.SIGINT else "") + \
            "; no file was left half-written\n"
        assert left in ([], [name])  # none, or the whole file (stopped after the rename)
        if left and name.endswith(".pdf"):
            assert (tmp_path / name).read_bytes().rstrip().endswith(b"%%EOF")


@needs_proc
@pytest.mark.skipif(not hasattr(signal, "SIGHUP"), reason="no SIGHUP here")
def test_a_signal_ignored_by_whoever_started_it_stays_ignored(tmp_path):
    # nohup: SIGHUP ignored; the command must not take it back and stop on a hangup
    target = tmp_path / "out.txt"
    process = subprocess.Popen(
        [sys.executable, "-c", SLOW_WRITER, str(target)], stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True, env=_env(),
        preexec_fn=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN))
    assert _kill_when_guarded(process, signal.SIGHUP, 0.1)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0 and err == "", err
    assert target.stat().st_size == 400 * 1001
