"""``pedthrow validate``: how the methods do on tests of measured impact speed.

The bundled published staged tests, or (``--data FILE``) a CSV table of one's own with the
columns ``speed_kmh`` and ``throw_m`` (optional ``ground_contact_m``, ``vehicle_braked``,
``drag_measured``, ``source``, ``test``, ``reference``). Every figure comes from
:func:`pedthrow.validate`; this module opens the file, prints, and turns a refusal into an
InputError naming the file and line, which the command line prints as the contract's one line
on standard error with exit status 2 (docs/calculator-contract.md).

:func:`add_parser` adds the command to the ``pedthrow`` parser; :func:`run` runs it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pedthrow as pt

from ._commands import json_option, subcommand
from .case import InputError

__all__ = ["add_parser", "run"]

NAME = "validate"


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add ``validate`` to the ``pedthrow`` command's subparsers; returns its parser."""
    p = subcommand(
        subparsers,
        NAME,
        "how the methods do on published staged tests (or on your own: --data)",
        "For every test of measured impact speed: the exact-inverse speed at the wrap "
        "preset, the Fig 6 range (5/50/95 %, 100000 samples, seed 1) and whether it holds "
        "the measured speed, and for a test with a ground contact distance the posterior "
        "of reconstruct from the throw and the ground contact (each sd 0.1 m); then per "
        "source and overall the bias, RMS and mean absolute error (error = predicted - "
        "measured) and each range's coverage with its "
        "Clopper-Pearson 95 % interval. Tests outside the model's domain are listed as "
        "such. Without --data: the published tests bundled with pedthrow "
        "(docs/validation.md).",
        ["pedthrow validate", "pedthrow validate --data tests.csv",
         "pedthrow validate --data tests.csv --json"],
        run,
        note="FILE: CSV (UTF-8), a header naming speed_kmh and throw_m (optional "
             "ground_contact_m,\nvehicle_braked, drag_measured, source, test, reference); "
             "',' or ';' separated, numbers\nwritten as in docs/calculator-contract.md.",
    )
    p.add_argument("--data", metavar="FILE", default=None,
                   help="a CSV table of your own tests instead of the bundled ones")
    json_option(p)
    return p


def _read(path: str) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(path, "is not UTF-8 text: save it as CSV (UTF-8)") from None
    except OSError as exc:
        raise InputError("--data", f"cannot read {path!r}: {exc.strerror or exc}") from None


def _where(path: str | None, exc: pt.DomainError) -> str:
    """The file and line a refusal of the table names (the core's ``.index`` is the line)."""
    if path is None:
        return "the bundled tests"
    return f"{path} line {exc.index}" if exc.index is not None else path


def _why(exc: pt.DomainError) -> str:
    """The core's message without its "line N: " lead, which :func:`_where` gives."""
    text = str(exc)
    lead = f"line {exc.index}: "
    return text[len(lead):] if exc.index is not None and text.startswith(lead) else text


def run(args) -> int:
    """Run ``pedthrow validate``: the answer on standard output and 0, or one line on
    standard error and 2 for a file that cannot be read or a table that is refused (an
    InputError naming the file and line, or ``--data``, which the command line prints)."""
    path = args.data
    text = None if path is None else _read(path)
    try:
        result = pt.validate(text)
    except pt.DomainError as exc:
        raise InputError(_where(path, exc), _why(exc)) from None
    if args.json:
        answer = {"command": NAME, "data": path, **result.as_dict()}
        print(json.dumps(answer, indent=2, allow_nan=False, ensure_ascii=False))
    else:
        count = len(result.rows)
        tests = (f"the {count} test{'' if count == 1 else 's'} of {path}" if path is not None else
                 f"the {count} published staged tests bundled with pedthrow "
                 "(their sources: docs/validation.md)")
        print(f"Validation on {tests}\n")
        print(pt.validation_markdown(result), end="")
    return 0
