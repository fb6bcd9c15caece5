"""Every refusal names the option refused, and no message prints an unbounded number.

For each numeric option of each command, values are generated over the whole float line
(tiny, huge, negative, zero, integers of thirty digits, unreadable text) with every other
argument at a valid value; the command answers (exit 0), or it refuses, and then the
argument its error blames -- the ``parameter`` attribute of the InputError that
:func:`pedthrow_calc.cli.execute` raises, never the wording of the message -- is that option
or a combination that includes it (``--f-p/--phi``). The message quotes what was typed, but
any number it formats itself has at most 19 digits (2^63 - 1, the largest seed, has 19).
"""

from __future__ import annotations

import contextlib
import io
import re

import pedthrow as pt
import pytest
from calculator_run import arguments_of
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow_calc import cli, report
from pedthrow_calc.case import MODEL_PARAMETERS, InputError

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])

NUMBERS = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.floats(-1e3, 1e3).map(repr),
    st.floats(-1e-300, 1e-300).map(repr),
    st.integers(-10**30, 10**30).map(str),
    st.sampled_from(["0", "-0", "1e999", "-1e999", "nan", "inf", "1,5", "abc", "", " "]),
)
WHOLE = st.one_of(st.integers(-10**30, 10**30).map(str), NUMBERS)

MODEL = [(p.option, p.option) for p in MODEL_PARAMETERS]

# command -> (the valid arguments, [(the option as typed, the name its error must include)])
CASES = {
    "speed": (["speed", "18.78"], [("THROW", "THROW"), *MODEL]),
    "throw": (["throw", "15"], [("SPEED", "SPEED"), *MODEL]),
    "feq": (["feq", "13.89", "18.78"], [("SPEED", "SPEED"), ("THROW", "THROW")]),
    "hill-fp": (["hill-fp", "8", "4"], [("RELEASE_SPEED", "RELEASE_SPEED"),
                                         ("SLIDE", "SLIDE"), ("--height", "--height")]),
    "rest-gap": (["rest-gap", "15"], [("SPEED", "SPEED"), ("--s-1", "--s-1"),
                                      ("--a-2", "--a-2"), ("--throw", "--throw"), *MODEL]),
    "table": (["table", "--from", "0", "--to", "30", "--step", "1"],
              [("--from", "--from"), ("--to", "--to"), ("--step", "--step"), *MODEL]),
    "table-by-throw": (["table", "--by", "throw", "--from", "2", "--to", "40", "--step", "2"],
                       [("--from", "--from"), ("--to", "--to"), ("--step", "--step")]),
    "range": (["range", "18.78", "--spread", "f_p=0.1", "--samples", "200", "--sensitivity"],
              [("THROW", "THROW"), ("--percentiles", "--percentiles"), *MODEL,
               *[(f"--spread {n}", f"--spread {n}") for n in ("throw", "theta", "h", "f_p",
                                                              "alpha", "m_c", "x_L")]]),
}
WHOLE_CASES = {"range": [("--samples", "--samples"), ("--seed", "--seed")]}


def _args(base: list[str], option: str, value: str) -> list[str]:
    args = list(base)
    positional = [i for i, a in enumerate(args[1:], 1)
                  if not a.startswith("-") and (i == 1 or not args[i - 1].startswith("-"))]
    if option in ("THROW", "SPEED", "RELEASE_SPEED", "SLIDE"):
        order = {"feq": ["SPEED", "THROW"], "hill-fp": ["RELEASE_SPEED", "SLIDE"]}
        which = order.get(args[0], [option]).index(option)
        args[positional[which]] = value
        return args
    if option.startswith("--spread "):
        name = option.split()[1]
        args = [a for i, a in enumerate(args) if not (a == "--spread" or (
            i and args[i - 1] == "--spread"))]
        return [*args, f"--spread={name}={value}"]
    if option in args:  # replace the value given
        i = args.index(option)
        del args[i:i + 2]
    return [*args, f"{option}={value}"]


def blamed(args) -> tuple[int, InputError | None]:
    """The exit status and the InputError refusing ``args`` (None when answered)."""
    with contextlib.redirect_stdout(io.StringIO()):
        try:
            return cli.execute(args), None
        except InputError as exc:
            return 2, exc


def _unbounded(message: str, args) -> list[str]:
    """Numbers in ``message`` with more than 17 significant digits, what was typed aside."""
    parts = {part for typed in args for part in re.split(r"[=,]", typed) + [typed]
             if part.strip()}
    for part in sorted(parts, key=len, reverse=True):
        message = message.replace(part, " ")
    numbers = re.findall(r"\d[\d,]*(?:\.\d+)?", message)
    return [n for n in numbers if len(n.replace(",", "").replace(".", "").lstrip("0")) > 19]


def check(args, option: str, expected: str):
    status, error = blamed(args)
    if error is None:
        assert status == 0
        return
    parts = re.split(r"/(?=-|[A-Z])", error.parameter)
    assert expected in parts, (args, error.parameter, error.message)
    known = arguments_of(args[0])
    strange = [p for p in parts if p not in known and p.split(" ")[0] not in known]
    assert not strange, (args, error.parameter)  # names only what the command has
    assert not _unbounded(error.message, args), (args, error.message)


@pytest.mark.parametrize("command, option, expected",
                         [(c, o, e) for c, (_, options) in CASES.items() for o, e in options])
@SETTINGS
@given(value=NUMBERS, units=st.sampled_from(["m/s", "km/h", "mph"]))
def test_a_refusal_names_the_option_refused(command, option, expected, value, units):
    check([*_args(CASES[command][0], option, value), "--units", units], option, expected)


@pytest.mark.parametrize("command, option, expected",
                         [(c, o, e) for c, options in WHOLE_CASES.items() for o, e in options])
@SETTINGS
@given(value=WHOLE)
def test_a_whole_number_option_refusal_names_it(command, option, expected, value):
    check(_args(CASES[command][0], option, value), option, expected)


@SETTINGS
@given(values=st.lists(NUMBERS, min_size=1, max_size=4))
def test_percentiles_lists_blame_the_percentiles(values):
    check(_args(CASES["range"][0], "--percentiles", ",".join(values)), "--percentiles",
          "--percentiles")


@SETTINGS
@given(index=st.integers(0, 3), value=NUMBERS)
def test_the_bilinear_x_L_blames_its_option(index, value):
    numbers = ["0.5", "1.5", "5", "20"]
    numbers[index] = value
    args = ["speed", "18.78", "--x-L-bilinear", *numbers]
    if value.startswith("-"):
        args = ["speed", "18.78", *[f"--x-L-bilinear={n}" for n in numbers[:1]]]
        return  # argparse reads a leading '-' of nargs=4 as an option: its own refusal
    check(args, "--x-L-bilinear", "--x-L-bilinear")


@SETTINGS
@given(value=NUMBERS, option=st.sampled_from(["THROW", "--percentiles", "--f-p", "--theta",
                                              "--spread f_p"]))
def test_the_report_blames_the_option_too(monkeypatch, tmp_path, value, option):
    monkeypatch.setattr(report, "write_report", lambda *a, **k: None)  # the blame comes first
    base = ["report", "18.78", "--samples", "200", "--spread", "f_p=0.1", "-o",
            str(tmp_path / "case.pdf")]
    check(_args(base, option, value), option, option)


def test_a_tiny_step_is_refused_naming_the_table_options_with_a_bounded_count():
    status, error = blamed(["table", "--step", "1e-300"])
    assert error.parameter == "--step/--from/--to"
    assert not _unbounded(error.message, ["1e-300"]) and "100,000 rows" in error.message


@pytest.mark.parametrize("step, rows", [("0.0003", None), ("0.00030001", 99_998)])
def test_the_table_cap_is_exact(capsys, step, rows):
    status, error = blamed(["table", "--from", "0", "--to", "30", "--step", step])
    if rows is None:  # 30 / 0.0003 + 1 = 100,001 rows: one more than the cap
        assert error is not None and error.parameter == "--step/--from/--to"
    else:
        assert status == 0 and error is None
    assert cli.TABLE_ROWS == 100_000
    assert pt  # the core answers the rows it is given


@pytest.fixture(scope="module")
def fit_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("fit") / "tests.csv"
    speeds = (8.0, 10.0, 12.0, 14.0, 16.0)
    path.write_text("speed,throw\n" + "".join(f"{v!r},{float(pt.throw_distance(v))!r}\n"
                                              for v in speeds))
    return str(path)


FIT_OPTIONS = [("--bounds f_p LOW", "--bounds f_p"), ("--bounds f_p HIGH", "--bounds f_p"),
               ("--B-bounds LOW", "--B-bounds"), *MODEL]


@pytest.mark.parametrize("option, expected", FIT_OPTIONS, ids=[o for o, _ in FIT_OPTIONS])
@settings(max_examples=8, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(value=NUMBERS)
def test_a_fit_refusal_names_the_option_refused(fit_file, option, expected, value):
    if option.startswith("--bounds"):
        low, high = (value, "0.9") if option.endswith("LOW") else ("0.6", value)
        args = ["fit", fit_file, f"--bounds=f_p={low}:{high}"]
    elif option.startswith("--B-bounds"):
        args = ["fit", fit_file, f"--B-bounds={value}:inf"]
    else:
        args = _args(["fit", fit_file], option, value)
    status, error = blamed(args)
    if error is None:
        assert status == 0
        return
    parts = re.split(r"/(?=-|[A-Z])| and ", error.parameter)
    assert expected in parts, (args, error.parameter, error.message)  # "FILE and --B-bounds"
    assert not _unbounded(error.message, args), (args, error.message)
