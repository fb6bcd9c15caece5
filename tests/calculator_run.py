"""Helpers of the calculator's tests: a command run in-process, and a tool of the set-up.
Not a test module."""

import argparse
import functools
import shutil

import pytest
from pedthrow_calc import cli
from project_setup import PROJECT_SETUP


def run(args, capsys):
    """``pedthrow ARGS`` in this process: (exit status, stdout, stderr); what argparse itself
    refuses is its SystemExit's status."""
    try:
        status = cli.main(list(args))
    except SystemExit as exit_:
        status = exit_.code
    out, err = capsys.readouterr()
    return status, out, err


def require_tool(tool: str) -> str:
    """The path of the command-line ``tool`` (poppler-utils); a skip where it is missing, a
    failure under the project's set-up, which installs it."""
    path = shutil.which(tool)
    if path is None:
        message = f"{tool} (poppler-utils) is not installed: scripts/setup installs it"
        if PROJECT_SETUP:
            pytest.fail(message)
        pytest.skip(message)
    return path


@functools.cache
def arguments_of(command: str) -> frozenset[str]:
    """The options and positionals of ``command``: the names a one-line error of it may
    blame (read once a command from a parser of its own)."""
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    names = set()
    for action in sub.choices[command]._actions:
        names.update(action.option_strings)
        if not action.option_strings:
            names.add(action.metavar or action.dest)
    return frozenset(names)
