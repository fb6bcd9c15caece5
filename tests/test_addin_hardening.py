"""The add-in's promises under hostile numbers, each tested as a class of inputs.

* Every call returns, never raises, whatever numbers the cells hold inside, at and beyond
  the model's domain (extreme magnitudes, subnormal masses, launch angles where the
  inverse's start value divides by zero): a finite number, a boolean, or an Excel error
  with a reason -- and never the internal-failure error, which would mean the add-in met
  an exception it does not know.
* A speed VEHICLE_SPEED shows is the speed of that throw: THROW_DISTANCE of it gives the
  throw back (1e-9 relative, the round trip the core's inverse guarantees), else the cell
  is an error. A number that is not the answer (0 for a height of 1e308) must not appear.
* THROW_FIT on data that leave Eq 23 open (every speed, or every throw, the same) is #N/A
  with a reason naming the data, not A = 0.03 and B = -110977 m.
* A row does not depend on its neighbours: in a column of 8,200 rows, making one row
  invalid, or blank in a parameter column, leaves every other row's value unchanged to the
  last bit, and each row equals its own single-cell call (exact equality: the same
  arithmetic must give the same bits; the core's large-array paths once changed them).
"""

from __future__ import annotations

import math

import numpy as np
import pedthrow as pt
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow_xl.udfs import ENGINES, EXCEL_FUNCTIONS, ExcelError

INTERNAL_FAILURE = "please report it with the inputs"

EDGES = [0.0, -0.0, 5e-324, 1e-300, 1e-12, 1.0, 89.999999, 90.0, 150.0, 150.00000001,
         1e300, 1e308, -1e308, math.inf, -math.inf, math.nan]
"""Values at and beyond the edges of every domain (speeds, angles, masses, ratios)."""


def edge_numbers():
    return st.one_of(
        st.sampled_from(EDGES),
        st.floats(min_value=-100.0, max_value=200.0),
        st.floats(allow_nan=True, allow_infinity=True),
        st.floats(min_value=1e-320, max_value=1e-300),
    )


EDGE_OR_BLANK = st.one_of(st.none(), edge_numbers())
"""An argument at or past an edge, or blank: one strategy for every draw (hypothesis
analyses each new strategy it is given)."""


def theta_near_singular(draw):
    """A drag factor and the launch angle at which f_p sin(theta) + cos(theta) = 0 (the
    inverse's start value divides by its square), give or take a few ulps."""
    f_p = draw(st.floats(min_value=0.05, max_value=20.0))
    theta = -math.degrees(math.atan(1.0 / f_p))
    return f_p, theta + draw(st.sampled_from([0.0, 1e-13, -1e-13, 1e-9]))


def check_cell(cell):
    if isinstance(cell, ExcelError):
        assert str(cell).startswith("#") and cell.reason, repr(cell)
        assert INTERNAL_FAILURE not in cell.reason, repr(cell)
    elif not isinstance(cell, bool):
        assert type(cell) is float and math.isfinite(cell), repr(cell)


def cells_of(result):
    if isinstance(result, list):
        return [cell for row in result for cell in row]
    return [result]


ROW_FUNCTIONS = sorted(name for name in ENGINES if not name.startswith("THROW_FIT"))
# One case per call (the evidence range): their per-cell percentiles are checked for
# neighbours in test_addin_reconstruct.py.
ONE_CASE = {"RECONSTRUCT_SPEED", "RECONSTRUCT_DETAILS"}


@pytest.mark.slow
@pytest.mark.parametrize("name", ROW_FUNCTIONS)
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_edge_numbers_never_raise_and_give_numbers_or_reasons(name, data):
    """Every argument a number at or past an edge, or blank; text arguments left blank."""
    udf = ENGINES[name]
    args = []
    for p in udf.params:
        if p.choices is not None:
            args.append(None)
        elif p.name == "samples":
            args.append(1000.0)
        else:
            args.append(data.draw(EDGE_OR_BLANK))
    for cell in cells_of(EXCEL_FUNCTIONS[name](*args)):
        check_cell(cell)


@settings(max_examples=200, deadline=None)
@given(data=st.data(), throw=st.floats(min_value=-1.0, max_value=200.0),
       collision=st.sampled_from(["wrap", "forward"]))
def test_inverse_near_its_singular_start_returns_a_cell(data, throw, collision):
    """f_p sin(theta) + cos(theta) = 0 once made the inverse divide by zero and raise out
    of the UDF: now a speed that round-trips, or an error with a reason."""
    f_p, theta = theta_near_singular(data.draw)
    speed = EXCEL_FUNCTIONS["VEHICLE_SPEED"](throw, collision, theta, None, f_p)
    check_cell(speed)
    if not isinstance(speed, ExcelError):
        again = EXCEL_FUNCTIONS["THROW_DISTANCE"](speed, collision, theta, None, f_p)
        assert math.isclose(again, throw, rel_tol=1e-9, abs_tol=1e-9)


MAGNITUDES = st.sampled_from([5e-324, 1e-300, 1e-100, 1e-10, 1.0, 1e10, 1e100, 1e300, 1e308])


@settings(max_examples=300, deadline=None)
@given(throw=st.floats(min_value=0.0, max_value=200.0),
       which=st.sampled_from(["h", "f_p", "alpha", "x_L", "m_c", "m_p", "mu", "theta"]),
       magnitude=MAGNITUDES, collision=st.sampled_from(["wrap", "forward"]))
def test_a_speed_shown_is_the_speed_of_the_throw(throw, which, magnitude, collision):
    """One parameter at an extreme magnitude: VEHICLE_SPEED is a speed whose throw is the
    measured one, or #NUM! with a reason -- never a plausible number that is not the
    answer (the height of 1e308 once gave 0 m/s without an error)."""
    kwargs = {which: magnitude if which != "theta" else min(magnitude, 89.0)}
    speed = EXCEL_FUNCTIONS["VEHICLE_SPEED"](throw, collision, **kwargs)
    check_cell(speed)
    if isinstance(speed, ExcelError):
        assert speed == "#NUM!"
        return
    again = EXCEL_FUNCTIONS["THROW_DISTANCE"](speed, collision, **kwargs)
    assert not isinstance(again, ExcelError), again.reason
    assert math.isclose(again, throw, rel_tol=1e-9, abs_tol=1e-9), (speed, again)


def test_a_height_of_1e308_is_refused_not_answered_with_zero():
    """The example of the class above: VEHICLE_SPEED(18.78,,,1e308)."""
    speed = EXCEL_FUNCTIONS["VEHICLE_SPEED"](18.78, None, None, 1e308)
    assert isinstance(speed, ExcelError) and speed == "#NUM!" and speed.reason


# -- THROW_FIT on data that leave Eq 23 open -------------------------------------------------
@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(n=st.integers(min_value=2, max_value=12), value=st.floats(min_value=1.0, max_value=40.0),
       others=st.lists(st.floats(min_value=1.0, max_value=60.0), min_size=12, max_size=12),
       which=st.sampled_from(["speeds", "throws"]),
       collision=st.sampled_from(["wrap", "forward"]))
def test_throw_fit_on_data_that_do_not_determine_a_and_b_is_na(n, value, others, which,
                                                                 collision):
    """Every speed (or every throw) the same: A sqrt(s - B) = v holds along a whole curve of
    (A, B), so the fit has no answer: #N/A naming that column, for the row and the notes."""
    same, varied = [[value]] * n, [[x] for x in others[:n]]
    if len({row[0] for row in varied}) < 2:
        varied[0] = [varied[0][0] + 1.0]
    speeds, throws = (same, varied) if which == "speeds" else (varied, same)
    for name in ("THROW_FIT", "THROW_FIT_NOTES"):
        result = EXCEL_FUNCTIONS[name](speeds, throws, collision)
        assert isinstance(result, ExcelError) and result == "#N/A", result
        assert result.reason.startswith(which) and "Eq 23" in result.reason
    reason = EXCEL_FUNCTIONS["PEDTHROW_REASON"]("THROW_FIT", speeds, throws, collision)
    assert reason == result.reason


def test_throw_fit_on_identical_speeds_is_not_a_number():
    """The example: three tests at 10 m/s once gave A = 0.03, B = -110977 m."""
    result = EXCEL_FUNCTIONS["THROW_FIT"]([[10.0]] * 3, [[12.0], [13.0], [14.0]])
    assert result == "#N/A" and "every one of the 3 speeds is 10" in result.reason


# -- rows do not depend on their neighbours --------------------------------------------------
ROWS = 8_200  # past the core's 2,048 (start table) and 8,192 (fused kernel) sizes
RNG = np.random.default_rng(20260101)

COLUMNS = {  # function -> (argument holding the column, its values, a value out of domain)
    "THROW_DISTANCE": ("speed", RNG.uniform(0.0, 40.0, ROWS), -1.0),
    "VEHICLE_SPEED": ("throw", RNG.uniform(0.6, 80.0, ROWS), 0.01),
    "SPEED_CONDITIONING": ("throw", RNG.uniform(0.6, 80.0, ROWS), 0.01),
    "THROW_DETAILS": ("speed", RNG.uniform(0.0, 40.0, ROWS), 200.0),
    "FEQ": ("speed", RNG.uniform(0.5, 40.0, ROWS), -1.0),
    "HILL_FP": ("release_speed", RNG.uniform(0.5, 15.0, ROWS), -1.0),
    "HILL_DRAG": ("release_speed", RNG.uniform(0.5, 15.0, ROWS), -1.0),
    "RECON_A": ("theta", RNG.uniform(-10.0, 30.0, ROWS), 95.0),
    "RECON_B": ("speed", RNG.uniform(0.5, 40.0, ROWS), -1.0),
    "INDEX_SPEED": ("throw", RNG.uniform(0.5, 80.0, ROWS), -1.0),
    "INDEX_THROW": ("speed", RNG.uniform(0.0, 40.0, ROWS), -1.0),
    "SEARLE_MIN": ("throw", RNG.uniform(1.0, 80.0, ROWS), 0.1),
    "SEARLE_MAX": ("throw", RNG.uniform(1.0, 80.0, ROWS), 0.1),
    "REST_GAP": ("speed", RNG.uniform(0.5, 40.0, ROWS), 0.0),
    "MIN_THROW": ("theta", RNG.uniform(-10.0, 30.0, ROWS), 95.0),
}
SINGLE = {"FEQ": {"throw": 18.78}, "HILL_FP": {"slide": 4.0}, "HILL_DRAG": {"slide": 4.0}}


def test_every_row_function_is_tested_for_neighbours():
    assert set(COLUMNS) | {"SPEED_RANGE"} | ONE_CASE == set(ROW_FUNCTIONS)


def call(name, column_values, f_p=None):
    udf = ENGINES[name]
    argument = COLUMNS[name][0]
    args = {**SINGLE.get(name, {}), argument: [[v] for v in column_values]}
    if f_p is not None:
        args["f_p"] = f_p
    return EXCEL_FUNCTIONS[name](*[args.get(p.name) for p in udf.params])


def single(name, value, f_p=None):
    udf = ENGINES[name]
    args = {**SINGLE.get(name, {}), COLUMNS[name][0]: value, "f_p": f_p}
    return EXCEL_FUNCTIONS[name](*[args.get(p.name) for p in udf.params])


def rows_of(result):
    return [tuple(row) for row in result]


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(COLUMNS))
def test_one_invalid_row_leaves_every_other_row_to_the_last_bit(name):
    _, values, outside = COLUMNS[name]
    values = values.tolist()
    reference = rows_of(call(name, values))
    k = ROWS // 3
    required = next(p for p in ENGINES[name].params if p.name == COLUMNS[name][0]).required
    for bad in ("x", outside, True) + ((None,) if required else ()):
        changed = list(values)
        changed[k] = bad
        got = rows_of(call(name, changed))
        assert all(isinstance(cell, ExcelError) for cell in got[k]), (bad, got[k])
        differ = [i for i in range(ROWS) if i != k and got[i] != reference[i]]
        assert not differ, (bad, len(differ), differ[:3])
    for i in list(range(0, ROWS, 97)) + [ROWS - 1]:
        alone = single(name, values[i])
        alone = tuple(alone[0]) if isinstance(alone, list) else (alone,)
        assert alone == reference[i], (i, alone, reference[i])


@pytest.mark.parametrize("name", ["THROW_DISTANCE", "VEHICLE_SPEED", "REST_GAP", "MIN_THROW"])
def test_blank_parameter_cells_split_the_call_without_changing_a_row(name):
    """A parameter column with blanks makes one core call per pattern of blanks; each row
    still equals its single-cell call."""
    _, values, _ = COLUMNS[name]
    values = values.tolist()
    f_p = [[None if i % 3 == 0 else 0.6 + (i % 7) / 20] for i in range(ROWS)]
    got = rows_of(call(name, values, f_p))
    for i in list(range(0, ROWS, 89)) + [ROWS - 1]:
        alone = single(name, values[i], f_p[i][0])
        alone = tuple(alone[0]) if isinstance(alone, list) else (alone,)
        assert alone == got[i], (i, alone, got[i])


def test_speed_range_rows_are_their_own_cases():
    """SPEED_RANGE is one Monte Carlo run per row: a bad row changes no other row."""
    throws = [[15.0], [18.78], ["N(18.78, 0.5)"], [25.0], [30.0]]
    reference = EXCEL_FUNCTIONS["SPEED_RANGE"](throws, samples=1000.0)
    changed = [list(row) for row in throws]
    changed[2] = ["n/a"]
    got = EXCEL_FUNCTIONS["SPEED_RANGE"](changed, samples=1000.0)
    assert [got[i] for i in (0, 1, 3, 4)] == [reference[i] for i in (0, 1, 3, 4)]
    assert got[2][0] == "#VALUE!"
    assert reference[1] == EXCEL_FUNCTIONS["SPEED_RANGE"](18.78, samples=1000.0)[0]


def test_the_core_still_has_size_dependent_paths():
    """Why the engine evaluates in blocks: the core's own large-array routes round
    differently (if this stops failing, the blocks are no longer needed for this)."""
    throws = RNG.uniform(0.6, 80.0, ROWS)
    whole = pt.vehicle_speed(throws)
    alone = np.array([pt.vehicle_speed(float(s)) for s in throws[:500]])
    assert np.any(whole[:500] != alone)
