"""Helpers of the calculator's tests: a command run in-process, and a tool of the set-up.
Not a test module."""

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
