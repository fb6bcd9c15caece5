"""What the calculator settles before it imports anything heavy: the environment variable it
reads, and what a catchable signal does.

This module imports the standard library only, so that it runs before numpy, scipy and
matplotlib are imported (``pedthrow_calc/__init__.py`` calls :func:`set_aside_environment`;
``python -m pedthrow_calc``, the ``pedthrow`` command and the frozen program enter through
:func:`pedthrow_calc.__main__.main`, which installs the signal handling before it imports the
command line).

**SOURCE_DATE_EPOCH** (https://reproducible-builds.org/specs/source-date-epoch/) sets the
report's date, so that the same command writes the same bytes. Unset or empty: the report is
dated now. Otherwise it must be digits only (no sign, blank, decimal point or exponent),
a whole number of seconds since 1970-01-01 00:00 UTC from 0 to :data:`EPOCH_MAX`
(9999-12-31 23:59:59 UTC: the report prints four-digit years). numpy's f2py, which scipy
imports, reads the variable with ``int()`` and fails on anything else with a traceback
(``invalid literal for int()``) before the calculator could say what is wrong; so a value
that is empty or refused is *set aside* at import -- taken out of ``os.environ`` and kept
here -- and every command then refuses a refused value, exit 2 and one line naming the
variable (:func:`check_environment`), while the libraries below import as if it were unset.
A core that checks the variable itself at ``import pedthrow`` sees it already set aside.

**Signals.** SIGINT (Ctrl-C), SIGTERM and SIGHUP stop a command with one line on standard
error and exit status 128 + the signal's number (130, 143, 129): :func:`guarded` turns the
signal into :class:`Stopped`, an exception that unwinds through every file being written
(:func:`pedthrow_calc.files.write_atomically` removes its temporary file on any exception),
so that nothing is left half-written and no traceback is printed. Where a temporary file is
being created or removed (:func:`deferred`) a signal waits until that is done. A signal that
whoever started the program ignores (``nohup`` ignores SIGHUP) stays ignored.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import os
import re
import signal
import sys
import threading

__all__ = [
    "EPOCH_MAX",
    "EPOCH_VARIABLE",
    "SettingError",
    "Stopped",
    "check_environment",
    "deferred",
    "guarded",
    "pending_signal",
    "read_epoch",
    "report_date",
    "set_aside_environment",
    "source_date_epoch",
]

EPOCH_VARIABLE = "SOURCE_DATE_EPOCH"
EPOCH_MAX = 253_402_300_799
"""The last second SOURCE_DATE_EPOCH may name: 9999-12-31 23:59:59 UTC, the last date with
the four-digit year the report and the PDF's creation date print."""

_EPOCH = re.compile(r"[0-9]+")
_UNIX = _dt.datetime(1970, 1, 1, tzinfo=_dt.UTC)


class SettingError(ValueError):
    """An environment variable the calculator cannot use.

    Attributes
    ----------
    parameter : str
        The variable (``"SOURCE_DATE_EPOCH"``).
    message : str
        What it must be.
    """

    def __init__(self, parameter: str, message: str):
        super().__init__(f"{parameter}: {message}")
        self.parameter = parameter
        self.message = message


def _shown(value: str) -> str:
    """``value`` quoted for a message, at most 40 characters of it."""
    return repr(value if len(value) <= 40 else value[:40] + "...")


def read_epoch(value: str | None) -> int | None:
    """SOURCE_DATE_EPOCH's seconds: None for a variable unset (``None``) or empty, else the
    whole number its digits write, from 0 to :data:`EPOCH_MAX`; :class:`SettingError`
    otherwise.

    >>> read_epoch("1700000000"), read_epoch(""), read_epoch(None)
    (1700000000, None, None)
    >>> read_epoch("1.5")
    Traceback (most recent call last):
    ...
    pedthrow_calc.startup.SettingError: SOURCE_DATE_EPOCH: must be empty or a whole number \
of seconds since 1970-01-01 00:00 UTC, digits only, from 0 to 253402300799 (9999-12-31 \
23:59:59 UTC) (got '1.5')
    """
    if value is None or value == "":
        return None
    digits = value.lstrip("0") or "0"
    if _EPOCH.fullmatch(value) and len(digits) <= len(str(EPOCH_MAX)) and \
            int(digits) <= EPOCH_MAX:
        return int(digits)
    raise SettingError(EPOCH_VARIABLE, "must be empty or a whole number of seconds since "
                       f"1970-01-01 00:00 UTC, digits only, from 0 to {EPOCH_MAX} (9999-12-31 "
                       f"23:59:59 UTC) (got {_shown(value)})")


_set_aside: dict[str, str] = {}
"""Values taken out of ``os.environ`` at import because no library below can read them."""


def set_aside_environment() -> None:
    """Take SOURCE_DATE_EPOCH out of ``os.environ`` if it is empty (the same as unset) or
    refused by :func:`read_epoch`, keeping a refused value for :func:`check_environment`.
    Called once, when ``pedthrow_calc`` is imported, before numpy and scipy are."""
    value = os.environ.get(EPOCH_VARIABLE)
    if value is None:
        return
    try:
        read_epoch(value)
    except SettingError:
        _set_aside[EPOCH_VARIABLE] = value
    else:
        if value != "":
            return
    del os.environ[EPOCH_VARIABLE]


def source_date_epoch() -> int | None:
    """The seconds SOURCE_DATE_EPOCH gives now (None: unset or empty); a value set aside at
    import counts while the variable is not set again. SettingError for a refused value."""
    value = os.environ.get(EPOCH_VARIABLE, _set_aside.get(EPOCH_VARIABLE))
    return read_epoch(value)


def check_environment() -> None:
    """SettingError naming the variable if SOURCE_DATE_EPOCH is refused: every command
    checks this first."""
    source_date_epoch()


def report_date() -> _dt.datetime:
    """The report's date: SOURCE_DATE_EPOCH's time (UTC) if it is set, else now (local time,
    to the second). SettingError for a refused value."""
    seconds = source_date_epoch()
    if seconds is None:
        return _dt.datetime.now().astimezone().replace(microsecond=0)
    return _UNIX + _dt.timedelta(seconds=seconds)  # no platform time_t: any year to 9999


# ------------------------------------------------------------------ signals

STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                     if hasattr(signal, name))
"""The catchable signals that stop a command (SIGHUP where the system has it)."""


class Stopped(BaseException):  # noqa: N818 - not an error: the user stopped the command
    """A command stopped by a signal; a BaseException, as KeyboardInterrupt is, so that no
    ``except Exception`` swallows it.

    Attributes
    ----------
    signum : int
        The signal's number.
    status : int
        The exit status, 128 + ``signum``.
    """

    def __init__(self, signum: int):
        self.signum = int(signum)
        self.status = 128 + self.signum
        super().__init__(self.name)

    @property
    def name(self) -> str:
        try:
            return signal.Signals(self.signum).name
        except ValueError:
            return f"signal {self.signum}"

    def line(self, prog: str) -> str:
        """The one line on standard error."""
        how = " (Ctrl-C)" if self.signum == getattr(signal, "SIGINT", None) else ""
        return f"{prog}: stopped by {self.name}{how}; no file was left half-written"


_state = {"depth": 0, "pending": None, "stopping": False}


def _handler(signum, frame):  # noqa: ARG001 - the signal module's signature
    if _state["stopping"]:
        return  # a second signal while the first unwinds: the cleaning-up goes on
    if _state["depth"]:
        _state["pending"] = signum  # raised when the temporary file is in order
        return
    _state["stopping"] = True
    raise Stopped(signum)


@contextlib.contextmanager
def deferred():
    """A signal that arrives inside the block stops the command when the block is done:
    around creating a temporary file and recording its name, and around removing it; and
    around the window's event loop, which looks for the signal (:func:`pending_signal`) at
    moments of its own choosing (:func:`pedthrow_calc.gui.run`)."""
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1
        signum = _state["pending"]
        if not _state["depth"] and signum is not None and not _state["stopping"]:
            _state["pending"] = None
            _state["stopping"] = True
            raise Stopped(signum)


def pending_signal() -> int | None:
    """The number of the signal a :func:`deferred` block holds back; None when none has
    arrived."""
    return _state["pending"]


def _install() -> dict | None:
    if threading.current_thread() is not threading.main_thread():
        return None  # only the main thread may set handlers; a caller's thread keeps its own
    previous = {}
    for signum in STOP_SIGNALS:
        if signal.getsignal(signum) == signal.SIG_IGN:
            continue  # ignored by whoever started us (nohup, a background job): it stays so
        with contextlib.suppress(OSError, ValueError):
            previous[signum] = signal.signal(signum, _handler)
    return previous


def _restore(previous: dict | None) -> None:
    if previous is None:
        return
    for signum, handler in previous.items():
        with contextlib.suppress(OSError, ValueError, TypeError):
            signal.signal(signum, handler if handler is not None else signal.SIG_DFL)


def guarded(prog: str, run, *, final: bool = False) -> int:
    """``run()``'s exit status with SIGINT, SIGTERM and SIGHUP turned into :class:`Stopped`
    while it runs: then one line on standard error and 128 + the signal's number.

    When ``run`` is done the previous handlers are restored (an in-process caller, such as
    a test, gets its own back); with ``final`` (the program's entry point, which exits next)
    they stay and a signal is ignored from then on: the command is complete, its status
    stands, and the interpreter's exit prints no traceback."""
    outer = _state["stopping"], _state["pending"]
    previous = _install()
    try:
        return run()
    except Stopped as stop:
        _line(stop.line(prog))
        return stop.status
    finally:
        _state["stopping"] = True  # a signal from here on finds the command done
        if not final:
            _restore(previous)
            _state["stopping"], _state["pending"] = outer


def _line(text: str) -> None:
    if sys.stderr is None:
        return
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.write(" ".join(text.split()) + "\n")
        sys.stderr.flush()
