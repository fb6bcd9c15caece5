"""``python -m pedthrow_workbooks DIR``: write the template workbooks into DIR."""

from __future__ import annotations

import argparse
import sys

from . import write_workbooks
from ._command import print_paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pedthrow_workbooks",
        description="Write the pedthrow template workbooks (.xlsx) into DIR.",
    )
    parser.add_argument("directory", metavar="DIR", help="folder to write into (created)")
    args = parser.parse_args(argv)
    return print_paths(lambda: write_workbooks(args.directory), OSError,
                       f"pedthrow_workbooks: cannot write to {args.directory}")


if __name__ == "__main__":
    sys.exit(main())
