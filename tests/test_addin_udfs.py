"""Excel UDFs (issue 3) called as Excel calls them give the core's numbers or the right Excel
error, per cell.

Tolerance: 1e-12 relative. The add-in converts units through ``pedthrow.units`` and calls
the same core function, so the only differences allowed are a few ulps of the conversion
(the reference below does the same conversion; most comparisons are exact).
"""

from __future__ import annotations

import datetime as dt
import doctest
import inspect
import math

import numpy as np
import pedthrow as pt
import pedthrow_xl._cells
import pedthrow_xl._engine
import pedthrow_xl.udfs as udfs
import pytest
from pedthrow.units import UNIT_SYSTEMS, from_si, to_si
from pedthrow_xl.udfs import EXCEL_FUNCTIONS, ExcelError

REL = 1e-12


def close(a, b, rel=REL):
    return math.isclose(a, b, rel_tol=rel, abs_tol=1e-300)


def column(values):
    return [[v] for v in values]


def flat(result):
    return [cell for row in result for cell in row]


def si(value, units, kind):
    return to_si(value, UNIT_SYSTEMS[units][kind])


def back(value, units, kind):
    return from_si(value, UNIT_SYSTEMS[units][kind])


# -- the contract: names and argument order -------------------------------------------------
CONTRACT = {
    "THROW_DISTANCE": "speed collision theta h f_p alpha phi x_L m_c m_p mu units",
    "VEHICLE_SPEED": "throw collision theta h f_p alpha phi x_L m_c m_p mu units",
    "FEQ": "speed throw units",
    "HILL_FP": "release_speed slide height units",
    "HILL_DRAG": "release_speed slide units",
    "RECON_A": "collision theta h f_p alpha m_c m_p units",
    "RECON_B": "collision h f_p x_L speed units",
    "THROW_DETAILS": "speed collision theta h f_p alpha phi x_L m_c m_p mu units",
    "INDEX_SPEED": "throw coefficients units",
    "INDEX_THROW": "speed coefficients units",
    "SEARLE_MIN": "throw h mu units",
    "SEARLE_MAX": "throw h mu units",
    "REST_GAP": "speed s_1 a_2 throw collision theta h f_p alpha phi x_L m_c m_p mu units",
    "PEDTHROW_VERSION": "",
}


@pytest.mark.parametrize("name", CONTRACT)
def test_contract_names_and_argument_order(name):
    """The briefing's UDF contract: the workbook and the calculator rely on it."""
    function = EXCEL_FUNCTIONS[name]
    assert function.__name__ == name
    assert " ".join(inspect.signature(function).parameters) == CONTRACT[name]
    assert getattr(udfs, name) is function


def test_version_is_the_core_version():
    assert udfs.PEDTHROW_VERSION() == pt.__version__


def test_module_doctests():
    for module in (pedthrow_xl._cells, pedthrow_xl._engine, udfs):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.failed == 0, module.__name__
        assert module is pedthrow_xl._engine or result.attempted > 0


# -- agreement with the core, Eqs 1-10 ------------------------------------------------------
SPEEDS_SI = [0.0, 3.0, 5.0, 9.7, 12.5, 20.0, 27.0, 40.0]
UNITS = ["m/s", "km/h", "mph"]


@pytest.mark.parametrize("units", UNITS)
@pytest.mark.parametrize("collision", ["wrap", "forward"])
def test_throw_distance_column_is_the_core(units, collision):
    """THROW_DISTANCE of a column equals pt.throw_distance (Eqs 1-10), converted by units."""
    speeds = [back(v, units, "speed") for v in SPEEDS_SI]
    got = flat(udfs.THROW_DISTANCE(column(speeds), collision, units=units))
    want = pt.throw_distance(si(np.array(speeds), units, "speed"), collision=collision)
    for g, w in zip(got, want, strict=True):
        assert close(g, back(w, units, "length"))


@pytest.mark.parametrize("units", UNITS)
def test_single_cells_with_every_parameter(units):
    """A single cell with all twelve arguments: the core with the same SI parameters."""
    args = dict(theta=8.0, h=0.9, f_p=0.7, alpha=1.1, phi=-2.0, x_L=0.6, m_c=1400.0,
                m_p=80.0, mu=0.65)
    speed = 45.0
    excel = [speed, "wrap"] + [
        back(args[n], units, "length") if n in ("h", "x_L")
        else back(args[n], units, "mass") if n in ("m_c", "m_p") else args[n]
        for n in ("theta", "h", "f_p", "alpha", "phi", "x_L", "m_c", "m_p", "mu")
    ] + [units]
    core = {**args, **{n: si(excel[i], units, k) for i, n, k in
                       ((3, "h", "length"), (7, "x_L", "length"), (8, "m_c", "mass"),
                        (9, "m_p", "mass"))}}
    s_p = udfs.THROW_DISTANCE(*excel)
    want = back(pt.throw_distance(si(speed, units, "speed"), **core), units, "length")
    assert isinstance(s_p, float) and close(s_p, want)
    v = udfs.VEHICLE_SPEED(s_p, *excel[1:])
    want_v = back(pt.vehicle_speed(si(s_p, units, "length"), **core), units, "speed")
    assert close(v, want_v)


@pytest.mark.parametrize("units", UNITS)
@pytest.mark.parametrize("collision", ["wrap", "forward"])
def test_vehicle_speed_is_the_exact_inverse(units, collision):
    """VEHICLE_SPEED(THROW_DISTANCE(x)) = x (issue 3): the core's inverse to its own accuracy,
    plus two unit conversions; 1e-12 relative above 1 m/s, 1e-12 m/s absolute at 0.

    Speed 0 round-trips only in SI: its throw is the model's minimum, and ft -> m can land
    one ulp below it, which the core refuses (#NUM!) rather than clamps."""
    speeds = [back(v, units, "speed") for v in SPEEDS_SI if v > 0 or units == "m/s"]
    throws = udfs.THROW_DISTANCE(column(speeds), collision, units=units)
    again = flat(udfs.VEHICLE_SPEED(throws, collision, units=units))
    for x, y in zip(speeds, again, strict=True):
        assert math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-12)


def test_throw_details_row_is_throw_components():
    """THROW_DETAILS: t_R, R, s, x_L, v_p0, stuck of pt.throw_components (Eqs 2-10, Fig 3)."""
    speeds = [2.0, 10.0, 25.0]
    rows = udfs.THROW_DETAILS(column(speeds), units="km/h")
    c = pt.throw_components(si(np.array(speeds), "km/h", "speed"))
    for i, row in enumerate(rows):
        assert len(row) == 6
        assert close(row[0], c.t_R[i])
        for j, name in ((1, "R"), (2, "s"), (3, "x_L")):
            assert close(row[j], getattr(c, name)[i])
        assert close(row[4], back(c.v_p0[i], "km/h", "speed"))
        assert row[5] is bool(c.stuck[i])
    assert rows[0][5] is True  # 2 km/h: the body sticks at ground impact (reference note 2)
    assert udfs.THROW_DETAILS_HEADER("mph") == [
        ["t_R [s]", "R [ft]", "s [ft]", "x_L [ft]", "v_p0 [mph]", "stuck"]]
    single = udfs.THROW_DETAILS(10.0, "forward")
    assert len(single) == 1 and len(single[0]) == 6


@pytest.mark.parametrize("units", UNITS)
def test_small_functions_are_the_core(units):
    """Eqs 12, 13, 19, 21 and Searle's bounds, each against its core function."""
    v, s = 14.0, 18.78
    v_si, s_si = si(v, units, "speed"), si(s, units, "length")
    assert close(udfs.FEQ(v, s, units), pt.feq(v_si, s_si))
    assert close(udfs.HILL_DRAG(v, s, units), pt.hill_drag(v_si, s_si))
    assert close(udfs.HILL_FP(v, s, None, units), pt.hill_fp(v_si, s_si))
    assert close(udfs.HILL_FP(v, s, 0.3, units), pt.hill_fp(v_si, s_si, h=si(0.3, units,
                                                                             "length")))
    for coefficients in (None, "evans-smith", "happer"):
        key = coefficients or "evans-smith"
        assert close(udfs.INDEX_SPEED(s, coefficients, units),
                     back(pt.index_speed(s_si, coefficients=key), units, "speed"))
        assert close(udfs.INDEX_THROW(v, coefficients, units),
                     back(pt.index_throw_distance(v_si, coefficients=key), units, "length"))
    h_default, mu_default = pt.PRESETS["wrap"]["h"], pt.PRESETS["wrap"]["f_p"]
    for excel, core in ((udfs.SEARLE_MIN, pt.searle_min_speed),
                        (udfs.SEARLE_MAX, pt.searle_max_speed)):
        assert close(excel(s, None, None, units),
                     back(core(s_si, h=h_default, mu=mu_default), units, "speed"))
        assert close(excel(s, 0.8, 0.7, units),
                     back(core(s_si, h=si(0.8, units, "length"), mu=0.7), units, "speed"))


@pytest.mark.parametrize("units", UNITS)
def test_reconstruction_coefficients(units):
    """RECON_A (Eqs 15, 18) in speed/sqrt(length) and RECON_B (Eq 16) in length.
    Table 2, Dettinger row: f_p = 0.8, theta = 7.3 gives A = 3.83 m/s per sqrt(m)."""
    assert round(udfs.RECON_A(None, 7.3, None, 0.8), 2) == 3.83
    a = udfs.RECON_A("forward", None, None, None, None, None, None, units)
    a_si = pt.reconstruction_coefficients(collision="forward").A
    # v = A sqrt(s): A_units = A_si sqrt(length factor) / speed factor
    assert close(a, back(a_si * math.sqrt(si(1.0, units, "length")), units, "speed"))
    s = 20.0
    v_from_a = a * math.sqrt(s - udfs.RECON_B("forward", None, None, None, None, units))
    assert close(v_from_a, udfs.VEHICLE_SPEED(s, "forward", units=units), rel=1e-9)
    b = udfs.RECON_B("wrap", None, None, None, back(12.5, units, "speed"), units)
    assert close(b, back(pt.reconstruction_coefficients(v_c0=12.5).B, units, "length"))


@pytest.mark.parametrize("units", UNITS)
def test_min_throw_is_the_limit_of_vehicle_speed(units):
    """MIN_THROW = pt.minimum_throw (s_p at v_c0 = 0); VEHICLE_SPEED is 0 there and #NUM!
    just below."""
    for collision, phi in (("wrap", None), ("forward", None), ("wrap", 4.0)):
        got = udfs.MIN_THROW(collision, None, None, None, None, phi, units=units)
        want = pt.minimum_throw(collision=collision, **({} if phi is None else {"phi": phi}))
        assert close(got, back(want, units, "length"))
    assert udfs.VEHICLE_SPEED(udfs.MIN_THROW()) == 0.0
    assert udfs.VEHICLE_SPEED(udfs.MIN_THROW() * (1 - 1e-9)) == "#NUM!"


def test_rest_gap_is_eq_11():
    """REST_GAP = pt.rest_separation (Eq 11), with and without a measured throw."""
    assert close(udfs.REST_GAP(10.0, None, None, None, "forward"),
                 pt.rest_separation(10.0, collision="forward"))
    assert close(udfs.REST_GAP(36.0, 2.0, 0.7, 15.0, units="km/h"),
                 pt.rest_separation(si(36.0, "km/h", "speed"), s_1=2.0, a_2=0.7, s_p=15.0))


# -- empty cells, omitted arguments and defaults --------------------------------------------
def test_empty_and_omitted_mean_the_collision_default():
    """None, "" and an omitted argument all mean the preset (Table 1), x_L blank the Fig 3
    model for wrap and 0 for forward, mu blank equal to f_p."""
    for collision in ("wrap", "forward"):
        want = pt.throw_distance(12.0, collision=collision)
        assert udfs.THROW_DISTANCE(12.0, collision) == want
        assert udfs.THROW_DISTANCE(12.0, collision, *[None] * 9, None) == want
        assert udfs.THROW_DISTANCE(12.0, collision, "", "", "", "", "", "", "", "", "",
                                   "") == want
    assert udfs.THROW_DISTANCE(12.0) == pt.throw_distance(12.0)
    assert udfs.THROW_DISTANCE(12.0, f_p=0.6) == pt.throw_distance(12.0, f_p=0.6, mu=0.6)


def test_mixed_empty_cells_in_a_parameter_range():
    """A parameter column with some blanks: blank rows take the default, the others their
    value, each row exactly as its single-cell call."""
    speeds = [[5.0], [12.0], [20.0], [30.0]]
    x_l = [[None], [2.0], [""], [0.0]]
    got = flat(udfs.THROW_DISTANCE(speeds, x_L=x_l))
    for (v,), (x,), g in zip(speeds, x_l, got, strict=True):
        assert g == udfs.THROW_DISTANCE(v, x_L=x)
    assert got[0] == pt.throw_distance(5.0) and got[1] == pt.throw_distance(12.0, x_L=2.0)


def test_collision_and_units_per_row():
    """Text arguments broadcast too: each row its own collision type and units."""
    speeds = column([10.0, 36.0, 22.0])
    kinds = column(["wrap", "Forward", " wrap "])
    units = column(["m/s", "KM/H", "mph"])
    got = flat(udfs.THROW_DISTANCE(speeds, kinds, units=units))
    assert got[0] == pt.throw_distance(10.0)
    assert close(got[1], pt.throw_distance(to_si(36.0, "km/h"), collision="forward"))
    assert close(got[2], from_si(pt.throw_distance(to_si(22.0, "mph")), "ft"))


def test_broadcasting_like_excel():
    """A column of speeds against a row of drag factors gives the table of every pair; a
    shorter range leaves #N/A beyond its end (Excel's rule for array arithmetic)."""
    table = udfs.THROW_DISTANCE(column([8.0, 16.0]), None, None, None, [[0.6, 0.7, 0.8]])
    assert len(table) == 2 and all(len(row) == 3 for row in table)
    assert table[1][2] == pt.throw_distance(16.0, f_p=0.8)
    short = flat(udfs.THROW_DISTANCE(column([8.0, 16.0, 24.0]), theta=column([3.0, 4.0])))
    assert short[1] == pt.throw_distance(16.0, theta=4.0)
    assert short[2] == "#N/A" and "beyond the end" in short[2].reason


SINGLE_CALLS = [
    ("THROW_DISTANCE", [12.0, "forward", 3.0, 0.5, 0.7, 1.1, -1.0, 0.2, 1300.0, 35.0, 0.6,
                        "mph"]),
    ("VEHICLE_SPEED", [18.78, None, None, None, None, None, None, None, None, None, None,
                       "km/h"]),
    ("THROW_DETAILS", [12.0]),
    ("THROW_DISTANCE", [-1.0]),
    ("FEQ", [12.0, "x"]),
    ("RECON_B", ["wrap"]),
]


@pytest.mark.parametrize("name, args", SINGLE_CALLS)
def test_one_by_one_ranges_are_single_cells(name, args):
    """xlwings (ndim=2) passes a single cell as [[x]]: the same value (or error) comes back
    as a 1x1 range, and from the same single-cell path."""
    function = EXCEL_FUNCTIONS[name]
    single = function(*args)
    ranged = function(*[None if a is None else [[a]] for a in args])
    if isinstance(single, list):  # THROW_DETAILS: already one row
        assert ranged == single
    else:
        assert ranged == [[single]]
        assert type(ranged[0][0]) is type(single)
        assert getattr(ranged[0][0], "reason", None) == getattr(single, "reason", None)


def test_one_dimensional_list_is_a_row():
    assert udfs.FEQ([10.0, 20.0], 15.0) == [[pt.feq(10.0, 15.0), pt.feq(20.0, 15.0)]]
    assert udfs.FEQ(np.array([[10.0], [20.0]]), 15.0) == [[pt.feq(10.0, 15.0)],
                                                         [pt.feq(20.0, 15.0)]]


# -- errors, per cell -----------------------------------------------------------------------
def error_of(result):
    assert isinstance(result, ExcelError), result
    assert result.reason
    return str(result)


def test_one_bad_row_leaves_the_others_computed():
    """#NUM! below the minimum throw, #VALUE! for text, TRUE and a date; the other rows are
    the core's numbers."""
    throws = column([18.78, 0.2, "abc", True, dt.datetime(2026, 1, 2), 25.0, None])
    got = flat(udfs.VEHICLE_SPEED(throws))
    assert got[0] == pt.vehicle_speed(18.78) and got[5] == pt.vehicle_speed(25.0)
    assert [error_of(x) for x in got[1:5] + got[6:]] == ["#NUM!"] + ["#VALUE!"] * 4
    assert "minimum throw" in got[1].reason and got[1].reason.startswith("throw (s_p)")
    assert "text 'abc'" in got[2].reason
    assert "TRUE/FALSE" in got[3].reason
    assert "empty" in got[6].reason


@pytest.mark.parametrize("call, code, words", [
    (lambda: udfs.THROW_DISTANCE(10.0, h=-1.0), "#NUM!", "h must be a finite height >= 0"),
    (lambda: udfs.THROW_DISTANCE(-1.0), "#NUM!", "speed (v_c0) must be a finite speed"),
    (lambda: udfs.THROW_DISTANCE(10.0, theta=95.0), "#NUM!", "theta must be"),
    (lambda: udfs.THROW_DISTANCE(10.0, phi=40.0), "#NUM!", "f_p must exceed tan|phi|"),
    (lambda: udfs.THROW_DISTANCE(10.0, m_c="heavy"), "#VALUE!", "m_c: text"),
    (lambda: udfs.THROW_DISTANCE(10.0, f_p=False), "#VALUE!", "f_p: TRUE/FALSE"),
    (lambda: udfs.THROW_DISTANCE(10.0, units="kmh"), "#VALUE!", "units must be one of"),
    (lambda: udfs.THROW_DISTANCE(10.0, units="m"), "#VALUE!", "units must be one of"),
    (lambda: udfs.THROW_DISTANCE(10.0, units=3.6), "#VALUE!", "units must be one of"),
    (lambda: udfs.THROW_DISTANCE(10.0, "roof vault"), "#VALUE!", "collision must be one of"),
    (lambda: udfs.THROW_DISTANCE("#DIV/0!"), "#DIV/0!", "the input cell holds #DIV/0!"),
    (lambda: udfs.THROW_DISTANCE(10.0, h="#N/A"), "#N/A", "h: the input cell holds #N/A"),
    (lambda: udfs.THROW_DISTANCE(math.inf), "#NUM!", "speed (v_c0)"),
    (lambda: udfs.THROW_DISTANCE(1e200), "#NUM!", "floating-point"),
    (lambda: udfs.THROW_DISTANCE(10**400), "#NUM!", "too large"),
    (lambda: udfs.VEHICLE_SPEED(None), "#VALUE!", "throw: the cell is empty"),
    (lambda: udfs.VEHICLE_SPEED(0.3), "#NUM!", "minimum throw"),
    (lambda: udfs.INDEX_SPEED(0.01, "happer"), "#NUM!", "c1 c2^2"),
    (lambda: udfs.INDEX_SPEED(10.0, "haper"), "#VALUE!", "coefficients must be one of"),
    (lambda: udfs.HILL_FP(8.0, 4.0, -0.1), "#NUM!", "height (h) must be a finite"),
    (lambda: udfs.HILL_FP(8.0, 0.0), "#NUM!", "slide (s) must be"),
    (lambda: udfs.FEQ(10.0, 0.0), "#NUM!", "throw (s_p) must be"),
    (lambda: udfs.SEARLE_MIN(0.1, 1.0, 0.7), "#NUM!", "mu h"),
    (lambda: udfs.RECON_B("wrap"), "#NUM!", "give v_c0"),
    (lambda: udfs.REST_GAP(0.0), "#NUM!", "speed (v_c0) must be a finite speed > 0"),
    (lambda: udfs.THROW_DISTANCE([[1.0, 2.0], [3.0]]), "#VALUE!", "rectangular"),
    (lambda: udfs.THROW_DISTANCE([]), "#VALUE!", "empty range"),
])
def test_the_right_excel_error_with_a_readable_reason(call, code, words):
    result = call()
    if isinstance(result, list):  # a malformed range in, a 1x1 range out
        (result,), = result
    assert error_of(result) == code
    assert words in result.reason


def test_units_note_in_reasons_outside_si():
    reason = udfs.VEHICLE_SPEED(1.0, units="mph").reason
    assert "minimum throw" in reason and "m/s, m, kg" in reason


def test_a_whole_call_refusal_is_narrowed_to_its_cell():
    """RECON_B for wrap needs a speed for Fig 3: the rows without one get #NUM!, the rows
    with one their B (the core refuses the call as a whole; the add-in retries per cell)."""
    got = flat(udfs.RECON_B("wrap", None, None, None, column([12.0, None, 3.0])))
    assert got[0] == pt.reconstruction_coefficients(v_c0=12.0).B
    assert error_of(got[1]) == "#NUM!" and "give v_c0" in got[1].reason
    assert got[2] == pt.reconstruction_coefficients(v_c0=3.0).B


def test_errors_are_excel_error_strings():
    """An ExcelError is the str Excel (through xlwings) turns into its error value."""
    e = udfs.THROW_DISTANCE(-1.0)
    assert isinstance(e, str) and e == "#NUM!" and str(e) == "#NUM!"


# -- the reasons as text in cells -----------------------------------------------------------
def test_pedthrow_reason_gives_the_reason_of_each_cell():
    throws = column([18.78, 0.2, "abc"])
    reasons = udfs.PEDTHROW_REASON("vehicle_speed", throws)
    values = udfs.VEHICLE_SPEED(throws)
    assert reasons[0] == [""]
    assert reasons[1] == [values[1][0].reason] and reasons[2] == [values[2][0].reason]
    assert udfs.PEDTHROW_REASON("THROW_DISTANCE", 10.0, None, None, -1.0) == (
        udfs.THROW_DISTANCE(10.0, h=-1.0).reason)
    assert udfs.PEDTHROW_REASON("THROW_DISTANCE", 10.0) == ""
    details = udfs.PEDTHROW_REASON("THROW_DETAILS", column([10.0, -1.0]))
    assert details[0] == [""] and "v_c0" in details[1][0]
    assert error_of(udfs.PEDTHROW_REASON("NO_SUCH", 1.0)) == "#VALUE!"
    assert error_of(udfs.PEDTHROW_REASON("FEQ", 1.0, 2.0, "m/s", 4.0)) == "#VALUE!"
    assert error_of(udfs.PEDTHROW_REASON(3.0)) == "#VALUE!"


def test_every_function_has_a_short_description():
    """Function wizard texts fit Excel's 255-character limit (issue 3)."""
    for name, function in EXCEL_FUNCTIONS.items():
        assert 20 <= len(function.__doc__) <= 255, name
        assert "\n" not in function.__doc__, name  # the wizard shows one line
