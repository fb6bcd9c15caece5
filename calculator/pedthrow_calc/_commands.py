"""What the modules of the ``pedthrow`` command share: a subcommand's parser, laid out one way
(its description wrapped, its examples as the epilog, its handler as a default), and the
``--json`` option."""

from __future__ import annotations

import argparse
import textwrap

__all__ = ["subcommand", "json_option"]


def subcommand(sub, name: str, help_: str, description: str, examples: list[str], handler, *,
               note: str = "") -> argparse.ArgumentParser:
    """A subcommand's parser in ``sub`` (the subparsers of ``pedthrow``): ``description``
    wrapped to 88 columns, the ``examples`` (and ``note`` after them) as the epilog;
    ``handler(args)`` runs it."""
    epilog = "examples:\n" + "\n".join(f"  {e}" for e in examples)
    if note:
        epilog += "\n\n" + note
    parser = sub.add_parser(
        name,
        help=help_,
        description=textwrap.fill(description, 88),
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        allow_abbrev=False,
    )
    parser.set_defaults(handler=handler)
    return parser


def json_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
