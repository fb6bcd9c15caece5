"""What the package's commands (``python -m pedthrow_workbooks``, ``python -m
pedthrow_workbooks.render``) share: the files they write, printed one a line, or one line on
standard error."""

from __future__ import annotations

import sys

__all__ = ["print_paths"]


def print_paths(produce, errors, lead: str) -> int:
    """Print the paths ``produce()`` returns, one a line, and return 0; where it raises one
    of ``errors`` (an exception class or a tuple of them), print ``LEAD: ERROR`` on standard
    error and return 2."""
    try:
        paths = produce()
    except errors as exc:
        print(f"{lead}: {exc}", file=sys.stderr)
        return 2
    for path in paths:
        print(path)
    return 0
