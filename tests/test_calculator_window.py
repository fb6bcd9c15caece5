"""The real Tk window under Xvfb: it maps, the speed follows what is typed, invalid input is
marked at the field, Escape closes it. Skipped only where Xvfb, xdotool or tkinter is missing
on a user's machine; in CI a missing one is a failure (and under the project's own set-up,
scripts/test, any skip fails the run: tests/conftest.py).

``xvfb_display`` and ``drive_window`` are also used by tests/test_binary.py.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import select
import shutil
import subprocess
import sys
import time

import pytest
from test_calculator_startup import stop_signals_at_default

EXPECTED_TITLE = "pedthrow: 55.6 km/h from 18.78 m"  # README worked example, km/h window
EMPTY_TITLE = "pedthrow: impact speed from throw distance"


def _require(*tools: str) -> None:
    missing = [t for t in tools if shutil.which(t) is None]
    if importlib.util.find_spec("tkinter") is None:  # the window's toolkit
        missing.append("tkinter (Debian: python3-tk)")
    if missing:
        message = f"needs {', '.join(missing)} (Debian: xvfb, xdotool; see scripts/setup)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)


@contextlib.contextmanager
def _xvfb():
    """Start Xvfb on a display number it finds free itself (``-displayfd``: it writes the
    number it took once it listens, so parallel test workers and other users of the machine
    never race for one); yield ':N'."""
    read, write = os.pipe()
    proc = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, pass_fds=(write,),
    )
    os.close(write)
    try:
        number = b""
        deadline = time.monotonic() + 30
        while not number.endswith(b"\n") and time.monotonic() < deadline:
            if not select.select([read], [], [], deadline - time.monotonic())[0]:
                break  # no display within the deadline
            chunk = os.read(read, 16)
            if not chunk:  # Xvfb exited without a display
                break
            number += chunk
        if not number.strip().isdigit():
            pytest.fail(f"Xvfb did not start (exit status {proc.poll()})")
        yield f":{int(number)}"
    finally:
        os.close(read)
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture(scope="module")
def xvfb_display():
    _require("Xvfb", "xdotool")
    with _xvfb() as display:
        yield display


def _xdotool(display: str, *args: str, timeout: float = 20.0) -> str:
    done = subprocess.run(["xdotool", *args], capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, "DISPLAY": display})
    return done.stdout.strip()


def _wait_for_title(display: str, window: str, predicate, timeout: float = 15.0) -> str:
    deadline = time.monotonic() + timeout
    title = ""
    while time.monotonic() < deadline:
        title = _xdotool(display, "getwindowname", window)
        if predicate(title):
            return title
        time.sleep(0.1)
    return title


def drive_window(command: list[str], display: str) -> dict:
    """Start the window with ``command``, type a throw with xdotool, read the title bar
    (which carries the answer), close it with Escape; return what was seen."""
    env = {**os.environ, "DISPLAY": display}
    proc = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    seen: dict = {}
    try:
        deadline = time.monotonic() + 30
        window = ""
        while time.monotonic() < deadline and proc.poll() is None and not window:
            window = _xdotool(display, "search", "--onlyvisible", "--name", "^pedthrow")
            window = window.splitlines()[0] if window else ""
            if not window:
                time.sleep(0.1)
        seen["mapped"] = bool(window)
        if not window:
            return seen
        seen["first_title"] = _wait_for_title(display, window, lambda t: t == EMPTY_TITLE)
        _xdotool(display, "windowfocus", "--sync", window)
        _xdotool(display, "type", "--delay", "30", "18.78")
        seen["title"] = _wait_for_title(display, window, lambda t: t == EXPECTED_TITLE)
        _xdotool(display, "type", "--delay", "30", "x")  # "18.78x": invalid, no answer
        seen["invalid_title"] = _wait_for_title(display, window, lambda t: t == EMPTY_TITLE)
        _xdotool(display, "key", "Escape")
        try:
            seen["returncode"] = proc.wait(15)
        except subprocess.TimeoutExpired:
            seen["returncode"] = None
    finally:
        if proc.poll() is None:
            proc.kill()
        out, err = proc.communicate(timeout=10)
        seen["stderr"] = err
    return seen


def test_window_under_xvfb_types_and_closes(xvfb_display):
    seen = drive_window([sys.executable, "-m", "pedthrow_calc", "window", "--units", "km/h"],
                        xvfb_display)
    assert seen["mapped"], seen
    assert seen["first_title"] == EMPTY_TITLE
    assert seen["title"] == EXPECTED_TITLE, seen
    assert seen["invalid_title"] == EMPTY_TITLE, seen
    assert seen["returncode"] == 0, seen
    assert "Traceback" not in seen["stderr"]


def test_window_widgets_in_process(xvfb_display, tmp_path):
    """The real widgets: an edit in the entry reaches the result labels and marks errors."""
    import tkinter as tk

    import pedthrow as pt
    from pedthrow.units import from_si
    from pedthrow_calc import gui

    root = tk.Tk(screenName=xvfb_display)
    try:
        window = gui.CalculatorWindow(root, units="km/h")
        root.update()
        assert root.winfo_viewable()
        window.entries["throw"].insert(0, "18.78")
        root.update()
        assert root.title() == EXPECTED_TITLE
        assert window.speed_var.get() == "v_c0 = 55.6 km/h"
        assert window.result.case.speed == from_si(pt.vehicle_speed(18.78), "km/h")
        # the speed range with the Fig 6 sds, and a bad spread marked at its field
        assert window.range_var.get() == f"range {window.result.range_text}"
        assert window.range_var.get().startswith("range 43.7 km/h - 55.6 km/h - 63.9 km/h")
        assert window.spread_vars["f_p"].get() == "0.20"
        window.spread_entries["h"].insert(0, "N(1, 0.5)")
        root.update()
        assert window.spread_entries["h"].cget("background") == gui._BAD
        assert "0 <= h <= 5 m" in window.hint_labels["h"].cget("text")
        assert window.speed_var.get() == "v_c0 = 55.6 km/h" and window.range_var.get() == ""
        window.spread_entries["h"].delete(0, "end")
        root.update()
        assert window.range_var.get().startswith("range 43.7 km/h")
        normal = window.entries["theta"].cget("background")
        window.entries["theta"].insert(0, "95")
        root.update()
        assert window.entries["theta"].cget("background") == gui._BAD
        assert "-60 <= value <= 60" in window.hint_labels["theta"].cget("text")
        assert window.speed_var.get() == ""  # no answer while a field is invalid
        assert window.figure_button.instate(["disabled"])  # nothing to draw
        window.entries["theta"].delete(0, "end")
        root.update()
        assert window.entries["theta"].cget("background") == normal
        assert root.title() == EXPECTED_TITLE
        assert not window.figure_button.instate(["disabled"])
        assert window.save_figure(tmp_path / "case.png")
        assert window.saved_var.get() == f"saved {tmp_path / 'case.png'}"
        assert (tmp_path / "case.png").read_bytes()[:4] == b"\x89PNG"
        assert not window.save_figure(tmp_path / "no-such-dir" / "case.png")
        assert window.saved_var.get().startswith("not saved")
        window.units_var.set("mph")
        window._units_changed()
        root.update()
        assert window.unit_labels["throw"].cget("text") == "ft"
        assert window.vars["throw"].get() == f"{18.78 / 0.3048:.6g}"
        assert window.speed_var.get() == "v_c0 = 34.6 mph"
        window.collision_var.set("forward")
        window._collision_changed()
        assert window.result.case.collision == "forward"
    finally:
        root.destroy()


def test_window_pictures_follow_the_case_and_save_the_report(xvfb_display, tmp_path):
    """The canvas beside the numbers: the case marked on the throw-speed curve with the range
    as a band, the distribution below; redrawn after an edit; Save report writes the PDF."""
    import tkinter as tk

    from matplotlib.patches import Rectangle
    from pedthrow_calc import gui

    root = tk.Tk(screenName=xvfb_display)
    try:
        window = gui.CalculatorWindow(root, units="km/h")
        window.entries["throw"].insert(0, "18.78")
        assert window._pending_draw is not None  # the picture waits for a pause in typing
        root.update()
        window.draw_figures()
        root.update()
        top, bottom = window.figure.axes[:2]
        case = window.result.case
        marker = next(line for line in top.get_lines() if line.get_marker() == "o")
        assert list(marker.get_xdata()) == [case.speed]
        assert list(marker.get_ydata()) == [case.throw]
        rc = window.result.range_case
        band = next(p for p in top.patches if isinstance(p, Rectangle) or p.get_label())
        x0 = min(band.get_path().transformed(band.get_patch_transform()).vertices[:, 0])
        assert x0 == pytest.approx(rc.speed(rc.result.low), rel=1e-12)
        assert bottom.patches  # the histogram
        assert window.report_button.instate(["!disabled"])
        window.case_var.set("2024/117")
        assert window.save_report(tmp_path / "case.pdf")
        assert window.saved_var.get() == f"saved {tmp_path / 'case.pdf'}"
        assert (tmp_path / "case.pdf").read_bytes()[:5] == b"%PDF-"
        assert not window.save_report(tmp_path / "case.odt")
        assert window.saved_var.get().startswith("not saved")
        window.entries["theta"].insert(0, "95")  # invalid: no case, no picture, no report
        root.update()
        window.draw_figures()
        assert window.report_button.instate(["disabled"])
        assert not window.figure.axes[0].get_lines()
    finally:
        root.destroy()


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_a_signal_ends_the_window_with_one_line(xvfb_display, signame):
    # while it redraws (typing sets off the pictures' redraw 120 ms later, which takes a few
    # hundred ms here) or while it waits: not a callback's traceback with the window carrying
    # on, but one line and 128 + the signal. Random moments, four runs.
    import random
    import signal

    signum = getattr(signal, signame)
    rng = random.Random(signame)
    env = {**os.environ, "DISPLAY": xvfb_display}
    for _ in range(4):
        proc = subprocess.Popen([sys.executable, "-m", "pedthrow_calc", "window"], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                preexec_fn=stop_signals_at_default)
        try:
            deadline = time.monotonic() + 120  # a loaded machine; the window is up in ~1 s
            window = ""
            while time.monotonic() < deadline and proc.poll() is None and not window:
                window = _xdotool(xvfb_display, "search", "--onlyvisible", "--name",
                                  "^pedthrow")
                time.sleep(0.1)
            assert window, "the window did not open"
            window = window.splitlines()[0]
            _xdotool(xvfb_display, "windowfocus", "--sync", window)
            _xdotool(xvfb_display, "type", "--delay", "20", "18.7")
            time.sleep(rng.uniform(0.1, 0.45))
            proc.send_signal(signum)
            returncode = proc.wait(60)  # ~0.1-0.6 s after the signal; 60 s: a loaded machine
        finally:
            if proc.poll() is None:
                proc.kill()
            out, err = proc.communicate(timeout=10)
        assert returncode == 128 + signum, (returncode, err)
        assert err.count("\n") == 1 and f"pedthrow window: stopped by {signame}" in err, err
