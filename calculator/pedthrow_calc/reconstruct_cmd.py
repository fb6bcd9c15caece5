"""``pedthrow reconstruct``: the impact speed from all the evidence of a case file.

``pedthrow reconstruct case.toml`` reads the case file (:mod:`pedthrow_calc.casefile`), asks
:func:`pedthrow.reconstruct` for the posterior (:mod:`pedthrow_calc.posterior`) and prints
it; ``--json`` prints the same numbers as JSON, ``--report FILE.pdf|FILE.html`` also writes
the case report (:mod:`pedthrow_calc.evidence_report`), and ``--example`` prints a
commented case file to start from. A refusal -- a file that cannot be read, a key the file
format does not know, a value of the wrong type or out of its range, a posterior the core
refuses (too few effective draws, weights too heavy-tailed to trust) -- is the contract's
one line on standard error naming the file, the line and the key, with exit status 2
(docs/calculator-contract.md); nothing is printed or written then.

:func:`add_parser` adds the command to the ``pedthrow`` parser; :func:`run` runs it.
"""

from __future__ import annotations

import argparse

from ._commands import json_option, subcommand

__all__ = ["add_parser", "run"]

NAME = "reconstruct"


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add ``reconstruct`` to the ``pedthrow`` command's subparsers; returns its parser."""
    p = subcommand(
        subparsers,
        NAME,
        "the impact speed from all the evidence of a case file (throw, ground contact, rest "
        "positions, a speed), with its checks",
        "The posterior of the impact speed given every item of evidence in CASE (a TOML case "
        "file: its units, collision type, each item with its value, sd and source, the impact "
        "point's uncertainty, the priors, the fixed parameters, n and seed): the speed at the "
        "percentiles, the effective sample size and Pareto k of the weights, where the true "
        "point of impact lay, each item's check against the others, and every conflict "
        "(pedthrow.reconstruct). Start from the example: pedthrow reconstruct --example > "
        "case.toml. A bad case file, or a posterior too poorly sampled to give a range, exits "
        "2 with one line naming the key.",
        [
            "pedthrow reconstruct --example > case.toml     a commented case to edit",
            "pedthrow reconstruct case.toml",
            "pedthrow reconstruct case.toml --json",
            "pedthrow reconstruct case.toml --report case.pdf",
            "pedthrow reconstruct case.toml --report case.html --paper letter",
        ],
        run,
    )
    p.add_argument("case", metavar="CASE", nargs="?", default=None,
                   help="the case file (TOML, UTF-8)")
    p.add_argument("--example", action="store_true",
                   help="print a commented case file to start from, and nothing else")
    json_option(p)
    p.add_argument("--report", metavar="FILE", default=None,
                   help="also write the case report: FILE.pdf, or FILE.html (figures "
                        "embedded); written whole or not at all")
    p.add_argument("--paper", choices=("a4", "letter"), default="a4",
                   help="page size of the PDF report (default a4)")
    return p


def run(args) -> int:
    """Run ``pedthrow reconstruct``: the answer on standard output and 0; a refusal raises
    the calculator's InputError (the command line prints its one line, exit 2)."""
    from .case import InputError

    if args.example:
        if args.case is not None or args.json or args.report:
            raise InputError("--example", "prints the example case file and takes no CASE, "
                             "--json or --report")
        from .casefile import EXAMPLE

        print(EXAMPLE, end="")
        return 0
    if args.case is None:
        raise InputError("CASE", "give the case file to reconstruct (pedthrow reconstruct "
                         "--example prints one to start from)")
    if args.report:
        from .report import check_target

        check_target(args.report)  # a bad file name fails before any computation
    from . import text
    from .casefile import load_case_file
    from .posterior import (
        compute_reconstruction,
        format_reconstruction,
        reconstruction_json,
        summary_line,
    )

    case = load_case_file(args.case)
    result = compute_reconstruction(case)
    if args.report:
        from .evidence_report import write_evidence_report

        try:
            write_evidence_report(args.report, result, paper=args.paper)
        except OSError as exc:
            reason = exc.strerror or str(exc) or type(exc).__name__
            raise InputError("--report", f"cannot write {args.report!r}: {reason}") from None
    if args.json:
        answer = reconstruction_json(result)
        if args.report:
            answer["report"] = args.report
        print(text.json_text(answer))
    else:
        print(format_reconstruction(result))
        if args.report:
            print(f"\nreport written to {args.report}: {summary_line(result)}")
    return 0
