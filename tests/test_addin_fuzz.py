"""Property-based fuzzing of every Excel function (issue 3): arbitrary cell values (numbers
of any size, NaN, inf, text, error values, booleans, dates, blanks) in single cells and
ranges of any small shape. A function never raises, never returns NaN or inf as if it were
a number, and gives every error cell a reason.
"""

from __future__ import annotations

import datetime as dt
import inspect
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow_xl.udfs import EXCEL_FUNCTIONS, PEDTHROW_REASON, ExcelError

TEXTS = ["wrap", "forward", "WRAP", "m/s", "km/h", "mph", "happer", "evans-smith", "kmh",
         "#N/A", "#DIV/0!", "abc", " ", "1.5", "wrap "]

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-5.0, max_value=60.0),
    st.floats(min_value=0.0, max_value=2.0),
    st.integers(min_value=-10**30, max_value=10**30),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, 10**400]),
)
cells = st.one_of(
    numbers,
    st.none(),
    st.just(""),
    st.sampled_from(TEXTS),
    st.text(max_size=8),
    st.booleans(),
    st.datetimes(min_value=dt.datetime(1900, 1, 1), max_value=dt.datetime(2100, 1, 1)),
)


@st.composite
def ranges(draw):
    rows = draw(st.integers(min_value=1, max_value=4))
    width = draw(st.integers(min_value=1, max_value=3))
    return [[draw(cells) for _ in range(width)] for _ in range(rows)]


arguments = st.one_of(cells, cells, ranges())  # single cells twice as likely


def check_cell(cell):
    if isinstance(cell, ExcelError):
        assert str(cell).startswith("#") and cell.reason, repr(cell)
    elif isinstance(cell, bool):
        pass
    else:
        assert type(cell) is float, repr(cell)
        assert math.isfinite(cell), cell


def check_result(result):
    if isinstance(result, list):
        assert result and all(isinstance(row, list) for row in result)
        assert len({len(row) for row in result}) == 1  # rectangular
        for row in result:
            for cell in row:
                check_cell(cell)
    else:
        check_cell(result)


FUZZED = {name: f for name, f in EXCEL_FUNCTIONS.items()
          if name not in ("PEDTHROW_VERSION", "PEDTHROW_REASON")}


@pytest.mark.parametrize("name", FUZZED)
@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_fuzz_never_raises_nor_returns_a_non_finite_number(name, data):
    function = FUZZED[name]
    parameters = inspect.signature(function).parameters.values()
    count = len(parameters)
    required = sum(p.default is inspect.Parameter.empty for p in parameters)  # as Excel
    given_count = data.draw(st.integers(min_value=max(required, min(1, count)), max_value=count))
    args = [data.draw(arguments) for _ in range(given_count)]
    if name == "THROW_DETAILS_HEADER":
        result = function(*args)
        assert isinstance(result, ExcelError) or len(result[0]) == 6
        return
    check_result(function(*args))
    reasons = PEDTHROW_REASON(name, *args)
    if isinstance(reasons, list):
        assert all(isinstance(r, str) for row in reasons for r in row)
    else:
        assert isinstance(reasons, str)
