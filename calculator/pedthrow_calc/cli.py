"""The ``pedthrow`` command (also ``python -m pedthrow_calc``): the throw model at the
command line.

One parser function and one handler per command, side by side below, and the parser
function listed in :data:`COMMANDS`: that is all a new command needs. A handler reads its
arguments into a case once (:mod:`pedthrow_calc.case`, the inputs in SI), asks
:mod:`pedthrow_calc.analysis` for the results (SI) and prints them with
:mod:`pedthrow_calc.text` (the user's units, text or ``--json``). Bad input exits with
status 2 and one line on stderr naming the parameter and its valid range.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import functools
import io
import math
import os
import re
import sys
from pathlib import Path

import pedthrow as pt

from . import startup, text
from ._commands import json_option, subcommand
from .analysis import (
    compute_feq,
    compute_fit,
    compute_hill_fp,
    compute_range,
    compute_rest_gap,
    compute_speed,
    compute_throw,
    speed_throw_table,
    write_sample,
)
from .case import (
    DEFAULT_SAMPLES,
    DEFAULT_SEED,
    FIT_NAMES,
    LENGTH_UNIT_NAMES,
    MODEL_PARAMETERS,
    SAMPLE_LIMITS,
    SPEED_UNIT_NAMES,
    SPREAD_NAMES,
    InputError,
    Units,
    options_of,
    parse_number,
    quiet_numerics,
    read_case,
    read_draws,
    read_fit_options,
    read_spreads,
    read_test_data,
)
from .files import write_atomically

__all__ = ["main", "execute", "build_parser", "COMMANDS"]

PROG = "pedthrow"

DESCRIPTION = """\
Vehicle impact speed from a pedestrian's throw distance, and the reverse, with the throw
model of Brach & Han, "Throw Model for Frontal Pedestrian Collisions" (SAE 2001-01-0898).

Start with:   pedthrow speed 18.78            (impact speed for an 18.78 m throw)
Then:         pedthrow speed --help           (every model parameter, units, presets)
"""

EPILOG = """\
examples:
  pedthrow speed 18.78                          adult wrap collision, wrap presets, m/s and m
  pedthrow speed 61.6 --units mph               throw in ft, speed in mph
  pedthrow speed 7 --collision forward --units km/h
  pedthrow throw 50 --units km/h                throw distance at 50 km/h
  pedthrow feq 50 18.78 --units km/h            Eq 13 drag index
  pedthrow hill-fp 8 4                          Hill's sliding test, Eq 21
  pedthrow rest-gap 50 --units km/h             vehicle and pedestrian rest positions, Eq 11
  pedthrow range 18.78 --preset fig6 --units km/h   speed range, Fig 6 spreads (Monte Carlo)
  pedthrow range 18.78 --spread f_p=0.05 --spread throw=0.5 --sensitivity
  pedthrow report 18.78 --preset fig6 --units km/h --case "2024/117" -o case.pdf
                                                the case report (PDF, or .html)
  pedthrow fit tests.csv --units km/h           Eqs 22-24 and 13 fitted to staged-test data
  pedthrow reconstruct case.toml                the speed from all the evidence of a case
                                                (pedthrow reconstruct --example: a case file)
  pedthrow validate                             the method on published staged tests
  pedthrow validate --data tests.csv            ... or on your own (speed_kmh, throw_m)
  pedthrow table --units km/h > table.csv       speed-throw table as CSV
  pedthrow workbooks out/                       write the template workbooks
  pedthrow window                               the desktop window

With no arguments it prints a worked reconstruction. Add --json to any command for a
machine-readable result. Bad input: exit status 2 and one line on stderr.
"""

_NEGATIVE_NUMBER = re.compile(r"^-(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?$")

UNITS_HELP = (
    "unit system, by its speed unit: m/s (with m, kg), km/h (m, kg) or mph (ft, lb); "
    "default m/s. Angles are always in degrees, g in m/s^2."
)


class Parser(argparse.ArgumentParser):
    """argparse, with every error as one line on stderr and exit status 2, and a negative
    number in exponent form (``--phi -1e-3``) read as a value, not as an option."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):  # noqa: D102 - argparse's signature
        message = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _units_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("units")
    group.add_argument("--units", choices=SPEED_UNIT_NAMES, default="m/s", help=UNITS_HELP)
    group.add_argument(
        "--length-units",
        choices=LENGTH_UNIT_NAMES,
        default=None,
        help="override the system's length unit, e.g. --units mph --length-units m",
    )


def _model_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group(
        "model parameters (Table 1; a parameter not given takes the --collision preset's "
        "value; lengths in the length unit, masses in the mass unit)"
    )
    group.add_argument(
        "--collision",
        choices=("wrap", "forward"),
        default="wrap",
        help="preset: 'wrap' (adult wrap: theta 5.9 deg, h 1.0 m, m_p 65 kg, x_L Fig 3) or "
        "'forward' (child forward projection: theta 0, h 0.4 m, m_p 30 kg, x_L 0); "
        "default wrap",
    )
    helps = {
        "theta": "launch angle above the road, deg, -60 <= theta <= 60",
        "phi": "road grade, deg, positive uphill, -90 < phi < 90 (tan|phi| at most 0.99 f_p)",
        "h": "centre-of-gravity height at launch, normal to the road, 0 to 5 m",
        "f_p": "pedestrian-ground drag factor, > 0 (Table 1: 0.7-0.8; preset 0.74)",
        "mu": "ground-impact impulse ratio, >= 0 (default: = f_p)",
        "alpha": "pedestrian launch speed / vehicle speed at launch, 0 < alpha <= 2 (preset 1)",
        "m_c": "vehicle mass, > 0 and at least m_p (preset 1125 kg)",
        "m_p": "pedestrian mass, > 0 and at most m_c",
        "x_L": "constant travel between primary and secondary impact, >= 0 "
        "(wrap preset: the speed-dependent Fig 3 model)",
        "g": "acceleration of gravity, m/s^2, > 0 (default 9.81)",
    }
    for spec in MODEL_PARAMETERS:
        names = [spec.option]
        underscored = "--" + spec.name
        if underscored != spec.option:
            names.append(underscored)
        group.add_argument(*names, dest=spec.name, metavar=spec.name.upper(),
                           default=None, help=helps[spec.name])
    group.add_argument(
        "--x-L-bilinear",
        "--x_L-bilinear",
        dest="x_L_bilinear",
        nargs=4,
        metavar=("X1", "X2", "V1", "V2"),
        default=None,
        help="speed-dependent x_L (Fig 3): X1 up to V1, linear to X2 at V2, X2 above; "
        "lengths and speeds in the chosen units (paper: 0.5 m 1.5 m 5 m/s 20 m/s)",
    )


def _png_option(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--png", metavar="FILE", help=f"also write {what} as PNG")


def _case_options(parser: argparse.ArgumentParser) -> None:
    """The options of a command that computes a case of the model: units, model, JSON."""
    _units_options(parser)
    _model_options(parser)
    json_option(parser)


# One function per command: its parser, arguments and handler. A new command is one such
# function and one line in COMMANDS.

# ---------------------------------------------------------------------------- reading args


def _units_of(args) -> Units:
    return Units.from_names(args.units, args.length_units)


def _given(args) -> dict:
    return {spec.name: getattr(args, spec.name) for spec in MODEL_PARAMETERS}


def _case_of(args, **positional):
    """The case of a command with the model options: units, collision, parameters."""
    return read_case(_units_of(args), args.collision, _given(args), args.x_L_bilinear,
                     **positional)


def _show(args, json_of, text_of, *, figure: str | None = None) -> int:
    """Print a command's answer: ``json_of()`` as JSON with --json, else ``text_of()`` (and
    where --png wrote the ``figure``, that it did); returns the exit status, 0."""
    if args.json:
        print(text.json_text(json_of()))
    else:
        print(text_of())
        if figure:
            print(f"\nfigure written to {figure}")
    return 0


@contextlib.contextmanager
def _writing(option: str, path):
    """An error writing ``path`` (the file of ``option``) as one line naming the option."""
    try:
        yield
    except OSError as exc:
        reason = exc.strerror or str(exc) or type(exc).__name__
        raise InputError(option, f"cannot write {str(path)!r}: {reason}") from None


def _figures(option: str):
    """The figure writers (matplotlib), or one line naming ``option`` without it."""
    try:
        from .figure import write_case_figure, write_fit_figure
    except ImportError as exc:
        raise InputError(
            option, f"the figure needs matplotlib, which is not installed ({exc}); "
            "pip install 'pedthrow[plot]'"
        ) from None
    return write_case_figure, write_fit_figure


def _png(args, *data, fit: bool = False) -> None:
    """``--png FILE``: the throw-speed figure of a speed or throw result, or with ``fit``
    the figure of a fit (its result and JSON), written whole or not at all."""
    if not args.png:
        return
    write_case_figure, write_fit_figure = _figures("--png")
    with _writing("--png", args.png), write_atomically(args.png, "wb") as f:
        (write_fit_figure if fit else write_case_figure)(f, *data)


# ---------------------------------------------------------------------------- the commands
# One parser function and its handler per command; the parser functions are listed in
# COMMANDS (below), in the order `pedthrow --help` shows them.

def _speed_command(sub) -> None:
    p = subcommand(
        sub,
        "speed",
        "impact speed from a throw distance, with Eq 12 indices and Searle's bounds",
        "Vehicle impact speed v_c0 from the measured throw distance s_p (first contact to "
        "the pedestrian's rest): the exact inverse of the model, Eqs 1-10, with how well the "
        "throw determines it (dv/ds_p and the speeds of THROW - U and THROW + U; a speed that "
        "1 cm of throw moves by more than 1 m/s is refused). Beside it: the "
        "empirical index speeds of Eq 12 (Evans & Smith; Happer et al.), Searle's minimum "
        "and maximum launch speeds, f_eq (Eq 13) and the model's intermediate quantities.",
        [
            "pedthrow speed 18.78",
            "pedthrow speed 18.78 --units km/h --phi -5          5 deg downhill",
            "pedthrow speed 61.6 --units mph                     61.6 ft, answer in mph",
            "pedthrow speed 7 --collision forward --f-p 0.8 --json",
            "pedthrow speed 18.78 --png case.png                 with the throw-speed figure",
            "pedthrow speed 61.6 --units mph --throw-uncertainty 1   the speeds of 61.6 +- 1 ft",
        ],
        _speed,
    )
    p.add_argument("throw", metavar="THROW", help="throw distance s_p, in the length unit")
    _throw_uncertainty_option(p)
    _case_options(p)
    _png_option(p, "the throw-speed figure")


def _throw_uncertainty_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--throw-uncertainty", "--throw_uncertainty", dest="throw_uncertainty", metavar="U",
        default=None,
        help="the throw's uncertainty +-U, in the length unit, > 0: beside the speed, "
        "dv/ds_p and the speeds of THROW - U and THROW + U (default 0.1 m = 0.328084 ft)")


def _throw_uncertainty_of(args, units: Units) -> float | None:
    """``--throw-uncertainty`` in m, or None (the core's default, 0.1 m)."""
    if args.throw_uncertainty is None:
        return None
    u = parse_number(args.throw_uncertainty, "--throw-uncertainty", "throw_uncertainty",
                     units.length)
    return units.to_si(u, "length")


def _speed(args) -> int:
    case = _case_of(args, throw=args.throw)
    result = compute_speed(case, _throw_uncertainty_of(args, case.units))
    _png(args, result)
    return _show(args, lambda: text.speed_json(result), lambda: text.format_speed(result),
                 figure=args.png)


def _throw_command(sub) -> None:
    p = subcommand(
        sub,
        "throw",
        "throw distance from an impact speed, with flight time, range, slide, x_L",
        "Throw distance s_p for a vehicle impact speed v_c0, Eqs 1-10, with the "
        "intermediate quantities: launch speed, flight time t_R, range R, slide s, x_L and "
        "whether the body sticks at ground impact; beside it the Eq 12 index throws.",
        [
            "pedthrow throw 15.45",
            "pedthrow throw 50 --units km/h",
            "pedthrow throw 30 --units mph --collision forward --json",
        ],
        _throw,
    )
    p.add_argument("speed", metavar="SPEED", help="vehicle impact speed v_c0, >= 0")
    _case_options(p)
    _png_option(p, "the throw-speed figure")

def _throw(args) -> int:
    result = compute_throw(_case_of(args, speed=args.speed))
    _png(args, result)
    return _show(args, lambda: text.throw_json(result), lambda: text.format_throw(result),
                 figure=args.png)


def _feq_command(sub) -> None:
    p = subcommand(
        sub,
        "feq",
        "throw-distance drag index f_eq = v^2 / (2 g s_p), Eq 13",
        "The throw-distance drag index f_eq = v_c0^2 / (2 g s_p) of Eq 13.",
        ["pedthrow feq 13.89 18.78", "pedthrow feq 50 18.78 --units km/h"],
        _feq,
    )
    p.add_argument("speed", metavar="SPEED", help="vehicle impact speed, >= 0")
    p.add_argument("throw", metavar="THROW", help="throw distance, > 0")
    _units_options(p)
    json_option(p)

def _feq(args) -> int:
    units = _units_of(args)
    speed = parse_number(args.speed, "SPEED", "v_c0", units.speed)
    throw = parse_number(args.throw, "THROW", "pos", units.length, names=("s_p",))
    f_eq = compute_feq(units.to_si(speed, "speed"), units.to_si(throw, "length"),
                       units=units, typed=args.speed)
    data = text.feq_json(f_eq, speed, throw, units)
    return _show(args, lambda: data, lambda: text.format_feq(data, units))


def _hill_fp_command(sub) -> None:
    p = subcommand(
        sub,
        "hill-fp",
        "pedestrian drag factor from a sliding test (Hill), Eq 21 and Eq 19",
        "Pedestrian-ground drag factor from a sliding test in which a body released at "
        "RELEASE_SPEED (horizontally, from --height) slides SLIDE to rest: Eq 21, corrected "
        "for the ground impact, beside Hill's uncorrected Eq 19.",
        ["pedthrow hill-fp 8 4", "pedthrow hill-fp 18 13 --units mph --height 0.33"],
        _hill_fp,
    )
    p.add_argument("release_speed", metavar="RELEASE_SPEED", help="release speed, >= 0")
    p.add_argument("slide", metavar="SLIDE", help="slide from first ground contact, > 0")
    p.add_argument("--height", default=None,
                   help="release height of the body, 0 to 5 m (default 0.1 m, the release "
                        "height of Hill's tests as the paper describes them)")
    _units_options(p)
    json_option(p)

def _hill_fp(args) -> int:
    units = _units_of(args)
    v = parse_number(args.release_speed, "RELEASE_SPEED", "nonneg", units.speed)
    s = parse_number(args.slide, "SLIDE", "pos", units.length)
    h = None
    if args.height is not None:
        h = units.to_si(parse_number(args.height, "--height", "h", units.length), "length")
    r = compute_hill_fp(units.to_si(v, "speed"), units.to_si(s, "length"), units=units, h=h,
                        typed=args.release_speed, typed_height=args.height)
    data = text.hill_fp_json(r, v, s, units)
    return _show(args, lambda: data, lambda: text.format_hill_fp(data, units))


def _rest_gap_command(sub) -> None:
    p = subcommand(
        sub,
        "rest-gap",
        "vehicle travel to rest and its distance to the pedestrian's rest, Eq 11",
        "Vehicle travel from first contact to rest (s_0 + s_1 + s_2) and the separation "
        "d = s_0 + s_1 + s_2 - s_p of Eq 11 (d > 0: the vehicle stops beyond the "
        "pedestrian). s_p is the model's throw at SPEED unless --throw is given.",
        [
            "pedthrow rest-gap 15",
            "pedthrow rest-gap 50 --units km/h --s-1 5 --a-2 0.7",
            "pedthrow rest-gap 50 --units km/h --throw 15.4 --json",
        ],
        _rest_gap,
    )
    p.add_argument("speed", metavar="SPEED", help="vehicle impact speed, > 0")
    p.add_argument("--s-1", "--s_1", dest="s_1", default="0",
                   help="travel at constant speed before braking, >= 0 (default 0)")
    p.add_argument("--a-2", "--a_2", dest="a_2", default="0.5",
                   help="braking deceleration in g, > 0 (default 0.5, Table 1)")
    p.add_argument("--throw", default=None,
                   help="measured throw distance s_p (default: the model's)")
    _case_options(p)

def _rest_gap(args) -> int:
    units = _units_of(args)
    case = _case_of(args, speed=args.speed, speed_rule="v_c0_pos")
    s_1 = parse_number(args.s_1, "--s-1", "nonneg", units.length)
    a_2 = parse_number(args.a_2, "--a-2", "pos", "g")
    throw = None if args.throw is None else parse_number(args.throw, "--throw", "nonneg",
                                                         units.length, names=("s_p",))
    result = compute_rest_gap(case, s_1=units.to_si(s_1, "length"), a_2=a_2,
                              s_p=None if throw is None else units.to_si(throw, "length"))
    return _show(args, lambda: text.rest_gap_json(result),
                 lambda: text.format_rest_gap(result))


def _table_command(sub) -> None:
    p = subcommand(
        sub,
        "table",
        "a speed-throw table as CSV",
        "A speed-throw table as CSV (comma-separated, header row, 4 decimals): throw "
        "distance for speeds --from..--to (--by speed, default), or impact speed for throws "
        "(--by throw), with t_R, R, s, x_L and whether the body sticks.",
        [
            "pedthrow table > table.csv                  0-30 m/s in steps of 1",
            "pedthrow table --units km/h --from 20 --to 80 --step 10",
            "pedthrow table --by throw --units mph --output throws.csv",
        ],
        _table,
    )
    p.add_argument("--by", choices=("speed", "throw"), default="speed",
                   help="tabulate throw by speed (default) or speed by throw")
    p.add_argument("--from", dest="start", default=None, help="first value of the table")
    p.add_argument("--to", dest="stop", default=None, help="last value (inclusive)")
    p.add_argument("--step", default=None, help="step between rows, > 0")
    p.add_argument("--output", metavar="FILE", default=None,
                   help="write to FILE instead of standard output")
    _case_options(p)


TABLE_ROWS = 100_000
"""The most rows ``pedthrow table`` writes (a larger table is refused, naming --step, --from
and --to): 100,000 rows are about 5 MB of CSV."""

_TABLE_DEFAULTS = {
    # (by, unit): (from, to, step)
    ("speed", "m/s"): ("0", "30", "1"),
    ("speed", "km/h"): ("0", "110", "5"),
    ("speed", "mph"): ("0", "70", "5"),
    ("throw", "m"): ("2", "40", "2"),
    ("throw", "ft"): ("5", "130", "5"),
}


def _table(args) -> int:
    units = _units_of(args)
    kind = "speed" if args.by == "speed" else "length"
    unit = units.of(kind)
    defaults = _TABLE_DEFAULTS[(args.by, unit)]
    start, stop, step = (d if a is None else a for a, d in
                         zip((args.start, args.stop, args.step), defaults, strict=True))
    rule = "v_c0" if args.by == "speed" else "s_p"
    lo = parse_number(start, "--from", rule, unit)
    hi = parse_number(stop, "--to", rule, unit)
    dx = parse_number(step, "--step", "pos", unit)
    if hi < lo:
        raise InputError("--from/--to", f"--to must be at least --from (got --from "
                         f"{start!r}, --to {stop!r})")
    steps = (hi - lo) / dx  # a float: inf, or beyond any count, for a tiny step
    if not steps + 1e-9 < TABLE_ROWS:  # the rows, floor(steps + 1e-9) + 1, too many
        raise InputError(
            "--step/--from/--to", f"would give more than {TABLE_ROWS:,} rows, the most a "
            f"table has: a larger --step or a narrower --from..--to (got --from {start!r}, "
            f"--to {stop!r}, --step {step!r})")
    count = int(math.floor(steps + 1e-9)) + 1
    case = _case_of(args)
    xs_si = [units.to_si(lo + i * dx, kind) for i in range(count)]
    v, s_p, comps = speed_throw_table(case, xs_si, by=args.by, typed_start=start,
                                      typed_stop=stop)
    header, rows = text.table_columns(units, v, s_p, comps)
    if args.json:
        out = text.json_text({"command": "table", "units": units.as_dict(),
                              "collision": args.collision, "columns": header,
                              "rows": [[float(x) for x in row] for row in rows]}) + "\n"
    else:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(header)
        for row in rows:
            writer.writerow([f"{x:.4f}" for x in row[:-1]] + [int(row[-1])])
        out = buffer.getvalue()
    if args.output:
        with _writing("--output", args.output), write_atomically(args.output) as f:
            f.write(out)
    else:
        sys.stdout.write(out)
    return 0


def _range_command(sub) -> None:
    p = subcommand(
        sub,
        "range",
        "speed range for a throw (Monte Carlo over spreads of the parameters), sensitivity",
        "Range of the impact speed for a measured throw when parameters (and the throw "
        "itself) are uncertain: each of --samples draws is solved with the exact inverse of "
        "Eqs 1-10 (pedthrow.speed_range) and the percentiles of the speeds are reported, "
        "beside the deterministic speed at the central values. A spread is --spread "
        "NAME=SPREAD, NAME one of " + ", ".join(SPREAD_NAMES) + ", SPREAD an sd (a normal "
        "around the value: the option given, the preset, or THROW) or N(mean, sd), "
        "TN(mean, sd, low, high), U(low, high), in the chosen units (lengths in the length "
        "unit, angles in deg). A normal with at most 0.1 % of its mass outside the "
        "parameter's domain is truncated to it (the redrawn draws are counted); more is an "
        f"error. The seed is fixed (default {DEFAULT_SEED}): the same command gives the same "
        "numbers.",
        [
            "pedthrow range 18.78 --preset fig6                  Fig 6: f_p ~ N(0.80, 0.20), "
            "theta ~ N(4.21, 0.80)",
            "pedthrow range 18.78 --units km/h --spread f_p=0.05 --spread theta=2",
            'pedthrow range 18.78 --spread f_p="U(0.7, 0.8)" --spread throw=0.5 --sensitivity',
            "pedthrow range 61.6 --units mph --spread h=0.2      h +- 0.2 ft around the preset",
            "pedthrow range 18.78 --preset fig6 --samples 20000 --seed 7 --percentiles 2.5,50,97.5",
            "pedthrow range 18.78 --preset fig6 --sample-out draws.csv --json",
        ],
        _range,
    )
    p.add_argument("throw", metavar="THROW", help="measured throw distance s_p, in the length "
                   "unit (its spread: --spread throw=SD)")
    _spread_options(p)
    _case_options(p)


def _spread_options(p: argparse.ArgumentParser) -> None:
    """The Monte Carlo options of ``range``: spreads, preset, draws, seed, output."""
    _monte_carlo_options(p)
    p.add_argument("--sensitivity", action="store_true",
                   help="also the one-at-a-time sensitivity: dv/dp, elasticity and the speed "
                   "with each spread parameter at the lowest/highest percentile")
    p.add_argument("--sample-out", metavar="FILE", default=None,
                   help="write every draw (speed and the random parameters) to FILE as CSV")


def _monte_carlo_options(p: argparse.ArgumentParser) -> None:
    """The Monte Carlo options of ``range`` and ``report``: spreads, preset, draws, seed,
    percentiles."""
    p.add_argument("--spread", action="append", default=[], metavar="NAME=SPREAD",
                   help="a parameter's spread, repeatable: NAME=SD (normal around its value) "
                   "or NAME=N(mean, sd) | TN(mean, sd, low, high) | U(low, high), user units")
    p.add_argument("--preset", choices=tuple(_spread_presets()), default=None,
                   help="named spreads for the parameters given no value or spread: fig6 = "
                   "the paper's Fig 6, f_p ~ N(0.80, 0.20), theta ~ N(4.21, 0.80) read in "
                   "degrees")
    p.add_argument("--samples", default=None,
                   help=f"number of Monte Carlo draws, {SAMPLE_LIMITS[0]:,} to "
                   f"{SAMPLE_LIMITS[1]:,} (default {DEFAULT_SAMPLES:,})")
    p.add_argument("--seed", default=None,
                   help=f"seed of the draws, a whole number >= 0 (default {DEFAULT_SEED})")
    p.add_argument("--percentiles", default="5,50,95",
                   help="percentiles to report, comma-separated, in [0, 100] (default "
                   "5,50,95; the lowest and highest are the range)")

def _spread_texts(items: list[str]) -> dict:
    spreads = {}
    for item in items:
        name, sep, typed = item.partition("=")
        name = name.strip()
        if name == "s_p":
            name = "throw"
        if not sep or not typed.strip():
            option = f"--spread {name}" if sep and name in SPREAD_NAMES else "--spread"
            raise InputError(option, f"must be NAME=SPREAD, e.g. f_p=0.05 or "
                             f"theta=\"N(5.9, 1)\" (got {item!r})")
        if name not in SPREAD_NAMES:
            raise InputError("--spread", f"{name!r} is not a parameter with a spread: give one "
                             f"of {', '.join(SPREAD_NAMES)} (got {item!r})")
        if name in spreads:
            raise InputError(f"--spread {name}", f"is given twice (got {item!r})")
        spreads[name] = typed
    return spreads


def _range_case(args, spreads: dict):
    """The case of ``range`` and ``report``: THROW and the model, the draws, the spreads."""
    case = _case_of(args, throw=args.throw)
    draws = read_draws(args.samples, args.seed, args.percentiles)
    return read_spreads(case, spreads, args.preset), draws


def _range(args) -> int:
    case, draws = _range_case(args, _spread_texts(args.spread))
    result = compute_range(case, draws, with_sensitivity=args.sensitivity,
                           sample=args.sample_out is not None)
    if args.sample_out:
        with _writing("--sample-out", args.sample_out):
            write_sample(args.sample_out, result)
        result.sample_file = args.sample_out
    return _show(args, lambda: text.range_json(result), lambda: text.format_range(result))


def _report_command(sub) -> None:
    p = subcommand(
        sub,
        "report",
        "the case report: inputs, speed and range, comparison, sensitivity, figures (PDF/HTML)",
        "Write the case report for a measured throw to FILE (-o case.pdf, or case.html with "
        "the figures embedded): a header with the case reference, date, versions, seed and "
        "draws; every input with its value, unit, whether given or preset and the source; the "
        "impact speed (exact inverse), the Monte Carlo range (the percentiles named), mean "
        "and sd, the speed at f_p = 0.70 and 0.80; the comparison with Eq 12 (Evans & Smith, "
        "Happer et al.), Searle's bounds and Eq 17 where it holds; the one-at-a-time "
        "sensitivity as a table and a bar chart; the throw-speed curve with the range as a "
        "band and the distribution of the speed; the equations, the assumptions and limits, "
        "and references. Spreads and options as for 'pedthrow range'; with no --spread and "
        "no --preset the spreads are Fig 6's standard deviations (f_p 0.20, theta 0.80 deg) "
        "around the case's values. The numbers are those of 'pedthrow range ... "
        "--sensitivity --json' (the report prints that command). The file is written whole "
        "or not at all; a bad case exits 2 and writes nothing.",
        [
            "pedthrow report 18.78 -o case.pdf",
            'pedthrow report 18.78 --preset fig6 --units km/h --case "2024/117, Main St" '
            "-o case.pdf",
            "pedthrow report 61.6 --units mph --spread throw=1.5 --spread f_p=0.05 "
            "--paper letter -o case.pdf",
            "pedthrow report 18.78 --phi -2 --spread phi=0.5 --spread f_p=0.05 -o case.html",
        ],
        _report,
    )
    p.add_argument("throw", metavar="THROW", help="measured throw distance s_p, in the length "
                   "unit (its spread: --spread throw=SD)")
    p.add_argument("-o", "--output", metavar="FILE", required=True,
                   help="the report file: .pdf, or .html (figures embedded)")
    p.add_argument("--case", default="", metavar="TEXT",
                   help="your case reference, printed in the header and footer")
    p.add_argument("--paper", choices=("a4", "letter"), default="a4",
                   help="page size of the PDF (default a4)")
    _throw_uncertainty_option(p)
    _monte_carlo_options(p)
    _units_options(p)
    _model_options(p)

def _report(args) -> int:
    from .report import check_target, compute_report, summary_line, write_report

    units = _units_of(args)
    check_target(args.output)  # a bad file name fails before any computation
    rep = compute_report(
        args.throw, units=units, collision=args.collision, given=_given(args),
        bilinear=args.x_L_bilinear, spreads=_spread_texts(args.spread), preset=args.preset,
        samples=args.samples, seed=args.seed, percentiles=args.percentiles,
        case_reference=args.case, throw_uncertainty=args.throw_uncertainty,
    )
    try:
        import matplotlib  # noqa: F401 - the report is drawn with it
    except ImportError as exc:
        raise InputError("report", f"needs matplotlib, which is not installed ({exc}); "
                         "pip install 'pedthrow[plot]'") from None
    with _writing("-o", args.output):
        write_report(args.output, rep, paper=args.paper)
    print(f"report written to {args.output}: {summary_line(rep)}")
    return 0


def _fit_command(sub) -> None:
    p = subcommand(
        sub,
        "fit",
        "fit the model to staged-test data in a CSV file: Eqs 22, 23, 24 and 13",
        "Fit the throw model to measured (speed, throw) pairs, as the paper did for Tables 2 "
        "and 3: Eq 22, least squares in throw of the model (f_p and theta for wrap, f_p "
        "and alpha for forward projection; f_p bounded to 0.7-0.8 as in the paper), with "
        "standard errors and notes when a parameter sits at a bound; Eq 23, A and B of "
        "Eq 17 by least squares in speed, with Eq 24's check of the drag factor B implies; "
        "f_eq of Eq 13; and the residuals' mean and sd (model minus measured, Figs 5-6). "
        "FILE is CSV with a header line naming a 'speed' and a 'throw' column (any order, "
        "other columns ignored; 'speed [km/h]' with a unit is checked against --units), "
        "values in the chosen units; blank and # lines are skipped; ';' or tab separators "
        "(with decimal commas) are read too.",
        [
            "pedthrow fit tests.csv                               speed in m/s, throw in m",
            "pedthrow fit tests.csv --units km/h --png fit.png    and the figure",
            "pedthrow fit child.csv --collision forward --json",
            "pedthrow fit tests.csv --bounds f_p=0.6:0.9 --B-bounds 0:inf",
            "pedthrow fit tests.csv --fit f_p,theta,h --h 1.1     ignored: h is fitted",
        ],
        _fit,
    )
    p.add_argument("file", metavar="FILE", help="CSV with the columns speed and throw")
    p.add_argument("--fit", default=None, metavar="NAMES",
                   help="parameters to fit, comma-separated, from " + ", ".join(FIT_NAMES)
                   + " (default f_p,theta for wrap, f_p,alpha for forward)")
    p.add_argument("--bounds", action="append", default=[], metavar="NAME=LOW:HIGH",
                   help="bounds of a fitted parameter, repeatable, user units (default f_p "
                   "0.7:0.8, theta -30:60, alpha 0.5:2)")
    p.add_argument("--B-bounds", dest="B_bounds", default=None, metavar="LOW:HIGH",
                   help="bounds of Eq 23's B in the length unit (default none; 0:inf as "
                   "Table 3 seems to have)")
    _png_option(p, "the data and fitted curves")
    _case_options(p)

def _fit(args) -> int:
    units = _units_of(args)
    data = read_test_data(args.file, units)
    case = _case_of(args)
    options = read_fit_options(units, args.fit, args.bounds, args.B_bounds)
    result = compute_fit(case, data, options)
    shown = text.fit_json(result)
    _png(args, result, shown, fit=True)
    return _show(args, lambda: shown, lambda: text.format_fit(shown, units), figure=args.png)


def _workbooks_command(sub) -> None:
    p = subcommand(
        sub,
        "workbooks",
        "write the template workbooks (Excel) into a directory",
        "Write the template workbooks into DIRECTORY (created if missing).",
        ["pedthrow workbooks out/"],
        _workbooks,
    )
    p.add_argument("directory", metavar="DIRECTORY", help="where to write the workbooks")
    json_option(p)

def _workbooks(args) -> int:
    try:
        from pedthrow_workbooks import write_workbooks
    except ImportError as exc:
        raise InputError(
            "workbooks", f"the template workbooks are not available in this installation "
            f"(pedthrow_workbooks.write_workbooks: {exc})"
        ) from None
    directory = Path(args.directory)
    if directory.exists() and not directory.is_dir():
        raise InputError("DIRECTORY", f"must be a directory (got a file: {str(directory)!r})")
    directory.mkdir(parents=True, exist_ok=True)
    written = write_workbooks(directory)
    files = [str(p) for p in written] if written is not None else []
    return _show(args, lambda: {"command": "workbooks", "directory": str(directory),
                                "files": files},
                 lambda: "\n".join(files) or f"workbooks written to {directory}")


def _window_command(sub) -> None:
    p = subcommand(
        sub,
        "window",
        "open the desktop window (speed from throw, updated as you type)",
        "Open the desktop calculator window: the same inputs and presets; the speed and "
        "its comparison update as you type.",
        ["pedthrow window", "pedthrow window --units km/h"],
        _window,
    )
    p.add_argument("--units", choices=SPEED_UNIT_NAMES, default="km/h",
                   help="initial unit system (default km/h)")

def _window(args) -> int:
    from .gui import run

    return run(units=args.units)


COMMANDS = (
    _speed_command,
    _throw_command,
    _feq_command,
    _hill_fp_command,
    _rest_gap_command,
    _table_command,
    _range_command,
    _report_command,
    _fit_command,
    _workbooks_command,
    _window_command,
)
"""The subcommands, in the order ``pedthrow --help`` lists them: each adds its parser."""


def build_parser() -> Parser:
    """The ``pedthrow`` parser with every command of :data:`COMMANDS`."""
    parser = Parser(
        prog=PROG,
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        allow_abbrev=False,
    )
    from pedthrow import __version__

    parser.add_argument("--version", action="version", version=f"pedthrow {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for add_command in COMMANDS:
        add_command(sub)
    from . import reconstruct_cmd, validate_cmd  # commands in modules of their own

    validate_cmd.add_parser(sub)
    reconstruct_cmd.add_parser(sub)
    return parser


@functools.cache
def _parser() -> Parser:
    """:func:`build_parser`'s parser, built once a process. A parse keeps nothing in the
    parser (each makes a namespace of its own, and the list defaults of ``--spread`` and
    ``--bounds`` are copied before they are appended to), and building it (every command's
    arguments, argparse's translated texts) costs more than most commands take."""
    return build_parser()


def _spread_presets():
    # The names only (pedthrow.SPREAD_PRESETS imports scipy): kept in step by a test.
    return ("fig6",)


# ---------------------------------------------------------------------------- entry point


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status: 0 with the full answer on standard
    output, or 2 with one line on standard error naming the argument to correct (bad input,
    an unusable SOURCE_DATE_EPOCH, a file that cannot be written, a standard output that is
    closed or full), or 128 + the signal's number with one line when SIGINT, SIGTERM or
    SIGHUP stops it (no file left half-written: :mod:`pedthrow_calc.startup`).

    The answer is collected while the command runs and written when it is complete, so
    that an error leaves nothing half-printed on standard output."""
    if argv is None:
        argv = sys.argv[1:]
    argv = list(argv)
    return startup.guarded(_prog(argv), lambda: _main(argv))


def _prog(argv) -> str:
    return PROG if not argv or argv[0].startswith("-") else f"{PROG} {argv[0]}"


def _main(argv: list[str]) -> int:
    try:
        startup.check_environment()  # before a command imports scipy, which reads it
    except startup.SettingError as exc:
        _fail(_prog(argv), f"{exc.parameter}: {exc.message}")
        return 2
    stdout = sys.stdout
    answer = io.StringIO()
    try:
        with contextlib.redirect_stdout(answer):
            status = _run(argv)
    except SystemExit as exit_:  # argparse: --help, --version (0) or a usage error (2)
        if exit_.code not in (0, None):
            raise
        raise SystemExit(_emit(answer.getvalue(), stdout, argv)) from None
    if status != 0:
        return status
    return _emit(answer.getvalue(), stdout, argv)


def _run(argv: list[str]) -> int:
    try:
        return execute(argv)
    except InputError as exc:
        _fail(_prog(argv), f"{exc.parameter}: {exc.message}" if exc.parameter else exc.message)
    return 2


def execute(argv: list[str]) -> int:
    """Parse ``argv`` and run its command, printing the answer; returns the exit status.

    Bad input raises :class:`~pedthrow_calc.case.InputError`, whose ``parameter`` is the
    argument the one line on standard error names (an option, a positional, a file and
    line; empty only for an error no layer could attribute) and ``message`` why: what
    :func:`main` prints. argparse's own refusals exit through SystemExit, as in
    :func:`main`."""
    if not argv:
        if getattr(sys, "frozen", False) and sys.platform == "win32":
            # Double-clicked pedthrow.exe: the investigator wants the window.
            from .gui import run

            return run()
        from pedthrow.example import worked_example

        print(worked_example())
        return 0
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.error(f"a COMMAND is required: {_command_names(parser)}")
    try:
        with quiet_numerics():
            return args.handler(args)
    except InputError:
        raise
    except pt.DomainError as exc:  # a core check no layer above translated: its options
        raise InputError(options_of(exc.parameters), str(exc), names=exc.parameters) from None
    except ValueError as exc:
        raise InputError("", str(exc)) from None
    except ArithmeticError as exc:  # the core's arithmetic failed where no check caught it
        raise InputError("input", f"the arithmetic fails for these values "
                         f"({type(exc).__name__}: {exc}); the model is meant for values of "
                         "ordinary size") from None
    except OSError as exc:
        raise InputError(str(exc.filename or ""), str(exc.strerror or exc)) from None


def _command_names(parser: argparse.ArgumentParser) -> str:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    names = list(sub.choices)
    return ", ".join(names[:-1]) + f" or {names[-1]}"


def _emit(text: str, stdout, argv) -> int:
    """Write the answer to standard output: 0 when it is all written, else one line on
    standard error and 2 (a closed standard output, a full device)."""
    prog = _prog(argv)
    if not text:
        return 0
    if stdout is None:  # started with standard output closed (>&-)
        _fail(prog, "standard output: it is closed, so the answer cannot be written "
                    "(redirect it to a file, or to /dev/null to discard it)")
        return 2
    try:
        stdout.write(text)
        stdout.flush()
    except BrokenPipeError:
        # The reader (e.g. ``| head``) has gone: not an error of the input.
        _discard(stdout)
        return 0
    except OSError as exc:
        _discard(stdout)
        _fail(prog, f"standard output: cannot write the answer: {exc.strerror or exc}")
        return 2
    except UnicodeEncodeError as exc:
        _discard(stdout)
        _fail(prog, f"standard output: cannot write the answer in its encoding "
                    f"{exc.encoding} (set PYTHONIOENCODING=utf-8)")
        return 2
    return 0


def _discard(stdout) -> None:
    """Point standard output at the null device, so that what is left in its buffer does
    not fail again (a second message, exit 120) when Python flushes it at exit."""
    try:
        fd = stdout.fileno()
    except (OSError, ValueError, AttributeError):
        return
    with contextlib.suppress(OSError):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, fd)
        os.close(null)


def _fail(prog: str, message: str) -> None:
    message = " ".join(str(message).split())
    if sys.stderr is None:  # started with standard error closed: the status says it
        return
    with contextlib.suppress(OSError, ValueError):
        sys.stderr.write(f"{prog}: error: {message}\n")
        sys.stderr.flush()


if __name__ == "__main__":
    sys.exit(main())

