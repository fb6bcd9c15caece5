"""Template 1, "Reconstruction": one case, from the measured throw to the vehicle speed.

Inputs (yellow, unlocked, validated against the model's domain, each with a note giving its
default and source); results side by side from the add-in (UDF column) and from built-in
formulas (built-in column); the solver block of the built-in inverse (safeguarded Newton
steps from the Eq 17 start, :mod:`pedthrow_workbooks.solver`); the forward model at a trial
speed with every intermediate of Eqs 2-10; the throw-speed curve with the case marked; the
speed range (:mod:`pedthrow_workbooks.speed_range`): the add-in's Monte Carlo SPEED_RANGE and
the built-in range on a stored Latin hypercube design (the Draws sheet) with its histogram.

Every block is a function of its own; cells are addressed through :class:`~._layout.Block`
keys and defined names, and formulas of one block refer to another's cells by name only.
"""

from __future__ import annotations

from dataclasses import dataclass

import pedthrow as pt
from openpyxl.chart import Reference, ScatterChart
from openpyxl.worksheet.pagebreak import Break

from . import evidence, native, solver, speed_range
from ._book import (
    BOLD,
    CONST_FILL,
    FMT_COEFF,
    FMT_FACTOR,
    FMT_LENGTH,
    FMT_SI,
    FMT_SPEED,
    FMT_TIME,
    NATIVE_FILL,
    NOTE,
    Book,
    Result,
    constant_rows,
    formula_cell,
    header_row,
    input_cell,
    print_setup,
    protect,
    result_rows,
    section,
    text_row,
    title_block,
    widths,
)
from ._book import Constant as C
from ._chart import line, points, scatter_chart
from ._layout import Block
from .about import write_template
from .conditioning import (
    BANDS,
    band_constants,
    conditioning_block,
    root_constants,
    trial_constants,
)
from .inputs import (
    FACTOR,
    MODEL_INPUTS,
    PROBE,
    SI_FORMAT,
    SI_UNIT,
    USER_UNIT,
    InputRow,
    domain_test,
    grade_extra,
    input_check_formula,
    mass_joint,
    number_ok_expr,
    validate_input,
)
from .settings import by_unit_system, collision_constant, collision_row, unit_constants, units_row

SHEET = "Reconstruction"

TRIAL_SPEEDS = {"m/s": 14.0, "km/h": 50.0, "mph": 30.0}
CURVE_STEPS = {"m/s": 1.0, "km/h": 3.0, "mph": 2.0}  # 40 steps: 40 m/s, 120 km/h, 80 mph
CURVE_POINTS = 41
CHART_ROWS = 20


@dataclass(frozen=True)
class ReconstructionCase:
    """The case the template opens with. Lengths and masses in the units system's units
    (m and kg for "m/s" and "km/h", ft and lb for "mph"); ``None`` leaves the input blank,
    so that it takes the collision type's preset."""

    units: str = "km/h"
    collision: str = "wrap"
    throw: float = 18.78
    theta: float | None = None
    phi: float | None = None
    h: float | None = None
    f_p: float | None = None
    mu: float | None = None
    alpha: float | None = None
    x_L: float | None = None
    m_c: float | None = None
    m_p: float | None = None
    trial_speed: float | None = None
    # Speed range: the spread of each parameter as text ("N(mean, sd)", "TN(mean, sd, low,
    # high)", "U(low, high)"), in the units system's units; written into the sheet's numeric
    # spread cells. A parameter not listed is fixed at the case's value.
    spreads: tuple[tuple[str, str], ...] = (("f_p", "U(0.7, 0.8)"),)
    spread_preset: str | None = None
    samples: int = 50_000  # the add-in's Monte Carlo draws
    seed: int = 1  # the add-in's seed
    percentiles: tuple[float, float] = (5.0, 95.0)
    draws: int = speed_range.DRAWS  # rows of the stored design (built-in range)
    design_seed: int = speed_range.DESIGN_SEED
    # The throw's uncertainty u (+-) of the conditioning block, in the units system's length
    # unit; None: pedthrow.THROW_UNCERTAINTY (0.1 m) converted.
    throw_uncertainty: float | None = None


# The inputs: key, label, unit kind, number format, the core's domain name, required.
_INPUTS = [InputRow("throw", "Throw distance s_p", "length", FMT_LENGTH, "s_p", required=True),
           *MODEL_INPUTS.values()]
_TRIAL = InputRow("trial_speed", "Trial vehicle speed v_c0", "speed", FMT_SPEED, "v_c0",
                  required=True)
_LABELS = {row.key: row.label for row in _INPUTS}
_MODEL_KEYS = tuple(row.key for row in _INPUTS if row.key != "throw")

_NOTES = {
    "units": "Unit system: 'm/s' (m, kg), 'km/h' (m, kg) or 'mph' (ft, lb). Changing it "
    "re-reads every entered number in the new units. Default km/h.",
    "collision": "'wrap' (adult, Table 1 and Fig 3) or 'forward' (child forward "
    "projection, Table 1). Chooses the preset of every blank parameter.",
    "throw": "Measured throw distance s_p from the point of first contact to the "
    "pedestrian's rest position (Eq 1), in the units system's length unit. A number, not a "
    "date (a date reads as a count of days).",
    "theta": "Blank: wrap 5.9 deg (the paper's average fitted launch angle of the "
    "adult/reconstruction rows of Table 2), forward 0 deg (Table 1).",
    "phi": "Blank: 0 deg (Table 1). Positive uphill in the direction of travel. Both "
    "columns solve Eqs 1-10 on any grade.",
    "h": "Blank: 1.0 m adult (wrap), 0.4 m child (forward), Table 1. Measured normal to the "
    "road.",
    "f_p": "Blank: 0.74, Hill's data corrected for the ground impact (Eq 21); Table 1 gives "
    "0.7 to 0.8 (the results show the speed at both ends).",
    "mu": "Blank: equal to f_p (Table 1).",
    "alpha": "Blank: 1.0 (Table 1). The paper's fits to child dummies gave 1.2-1.3 (Table 2).",
    "x_L": "Blank: wrap uses the speed-dependent x_L of Fig 3 (0.5 m up to 5 m/s, linear to "
    "1.5 m at 20 m/s, 1.5 m above; a reading of the missing figure, not confirmed); "
    "forward 0 m (Table 1).",
    "m_c": "Blank: 1125 kg (Table 1).",
    "m_p": "Blank: 65 kg adult (wrap), 30 kg child (forward), Table 1.",
    "trial_speed": "Any vehicle speed from 0 to the core's limit (150 m/s): the block below "
    "evaluates the forward model (Eqs 1-10, on any grade) at it.",
}

# The three solutions of the sheet: the case, and the case with Table 1's ends of f_p.
VARIANTS = ("", "_fp_low", "_fp_high")


def _preset(collision: str, key: str):
    value = pt.PRESETS[collision][key]
    if key == "mu":
        return "equals f_p"
    if isinstance(value, pt.BilinearXL):
        return "Fig 3"
    return float(value)


def model_params(suffix: str = "") -> native.Params:
    """The defined names of the SI parameters and kernel constants of one solution."""
    f_p, mu = ("used_f_p", "used_mu") if not suffix else (
        f"f_p{suffix.removeprefix('_fp')}", f"mu{suffix}")
    return native.Params(
        theta="used_theta", phi="used_phi", h="used_h", f_p=f_p, mu=mu,
        alpha="used_alpha", m_c="used_m_c", m_p="used_m_p", g="g_si", fig3="xl_fig3",
        x_l="xl_const", x1="fig3_x1", x2="fig3_x2", v1="fig3_v1", v2="fig3_v2",
        k="launch_ratio", sin_theta="sin_theta", cos_theta="cos_theta", sin_phi="sin_phi",
        cos_phi="cos_phi", g_sin_phi="g_sin_phi", g_cos_phi="g_cos_phi",
        two_gh_cos_phi="two_gh_cos_phi", two_g_forward=f"two_g_forward{suffix}",
        two_g_backward=f"two_g_backward{suffix}",
    )


def _model_args(f_p: str = "input_f_p") -> str:
    return (f"input_collision,input_theta,input_h,{f_p},input_alpha,input_phi,input_x_L,"
            "input_m_c,input_m_p,input_mu,input_units")


def build(book: Book, case: ReconstructionCase = ReconstructionCase()) -> None:
    """Add the Reconstruction sheet and its Draws sheet to ``book``."""
    ws = book.sheet(SHEET)
    top = title_block(
        ws,
        "pedthrow - Reconstruction: vehicle impact speed from pedestrian throw distance",
        [
            "Yellow cells are inputs; a blank parameter takes the preset of the collision type "
            "(columns F-G). Column D shows every value in the SI units the model uses.",
            "Results: column B needs the pedthrow Excel add-in (#NAME? without it); column C "
            "uses built-in functions only (the exact inverse, by the solver block below).",
        ],
    )
    inputs = _inputs_block(book, ws, top, case)
    results = _results_block(book, ws, inputs.end + 1)
    conditioned = conditioning_block(book, ws, results.end + 1, case, _model_args())
    solver_block = _solver_block(book, ws, conditioned.end + 1)
    trial = _trial_block(book, ws, solver_block.end + 1, case)
    curve_chart_row = trial.end
    ranges = speed_range.range_block(book, ws, curve_chart_row + CHART_ROWS, case,
                                     labels=_LABELS)
    print_end = ranges.end - 1
    constants = _constants_block(book, ws, print_end + 3, case)
    helpers = _variant_solver_blocks(book, ws, constants.end + 1)
    curve = _curve_table(book, ws, helpers.end + 1)
    histogram_rows = speed_range.histogram_table(book, ws, curve.end + 1)
    _conditioning_helpers(book, ws, histogram_rows.end + 1)

    ws.add_chart(_curve_chart(ws, book, curve, case), f"A{curve_chart_row}")
    ws.add_chart(speed_range.histogram_chart(ws, histogram_rows, case),
                 ranges.chart_anchor)
    evidence.evidence_sheet(book)  # the one sheet that needs the add-in
    speed_range.draws_sheet(book, case)

    widths(ws, {"A": 42, "B": 13, "C": 15, "D": 11, "E": 18, "F": 11, "G": 11, "H": 36,
                "J": 9, "K": 40})
    protect(ws)
    print_setup(ws, f"A1:H{print_end}")
    for block in (solver_block, trial):
        ws.row_breaks.append(Break(id=block.top - 1))
    ws.row_breaks.append(Break(id=ranges.top - 1))
    ws.freeze_panes = "A5"


# -- inputs ----------------------------------------------------------------------------------
def _inputs_block(book: Book, ws, top: int, case: ReconstructionCase) -> Block:
    """Units, collision type and the model's inputs: value, unit, the value used (SI), the
    presets, the valid range; outside the print area, whether the cell holds a number and
    why it is refused (column K, read by the status line)."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "C", "used": "D", "si": "E",
                        "wrap": "F", "forward": "G", "valid": "H", "number": "J",
                        "check": "K"})
    section(ws, b.add("section"), "Inputs")
    b.add("header")
    header_row(ws, b.row("header"), ["Input", "Value", "Unit", "Used (SI)", "SI unit",
                                     "Wrap preset", "Forward preset", "Valid range / note"])
    header_row(ws, b.row("header"), ["Number?", "Why refused (built-in)"], col=10)

    units_row(book, b, case.units, _NOTES["units"])
    formula_cell(ws, b.ref("units", "used"), 'speed_unit&", "&length_unit&", "&mass_unit')
    collision_row(book, b, case.collision, _NOTES["collision"],
                  "wrap (adult) or forward (child)")
    formula_cell(ws, b.ref("collision", "used"), 'IF(is_wrap,"wrap","forward")')
    for row in _INPUTS:
        _input_row(book, b, row, getattr(case, row.key))
    return b


def _input_row(book: Book, b: Block, row: InputRow, value) -> None:
    ws, key = b.ws, row.key
    b.add(key)
    cell = b.ref(key, "value")
    b.cell(key, "label").value = row.label
    input_cell(ws, cell, value, row.fmt, note=_NOTES[key])
    book.name(f"input_{key}", ws, cell)
    b.cell(key, "unit").value = USER_UNIT[row.kind]
    b.cell(key, "si").value = SI_UNIT[row.kind]
    b.cell(key, "valid").value = row.valid_text
    number = number_ok_expr(cell)
    as_si = f"IF({number},{cell}{FACTOR[row.kind]},#VALUE!)"
    if key == "throw":
        used = f"IF(ISBLANK({cell}),#VALUE!,{as_si})"
    elif key == "mu":
        used = f"IF(ISBLANK({cell}),used_f_p,{as_si})"
    elif key == "x_L":
        used = f'IF(ISBLANK({cell}),IF(is_wrap,"Fig 3",{b.ref(key, "forward")}),{as_si})'
    else:
        used = (f"IF(ISBLANK({cell}),IF(is_wrap,{b.ref(key, 'wrap')},{b.ref(key, 'forward')}),"
                f"{as_si})")
    formula_cell(ws, b.ref(key, "used"), used, fmt=SI_FORMAT[row.kind])
    book.name(f"used_{key}", ws, b.ref(key, "used"))
    if key != "throw":
        for role, collision in (("wrap", "wrap"), ("forward", "forward")):
            preset = b.cell(key, role)
            preset.value = _preset(collision, key)
            preset.fill = CONST_FILL
            preset.number_format = SI_FORMAT[row.kind]
    blank = "FALSE" if row.required else "TRUE"  # an empty throw is the add-in's #VALUE!
    formula_cell(ws, b.ref(key, "number"), f"IF(ISBLANK({cell}),{blank},{number})")
    book.name(f"number_{key}", ws, b.ref(key, "number"))
    used_ref = "xl_const" if key == "x_L" else f"used_{key}"
    formula_cell(ws, b.ref(key, "check"), input_check_formula(
        cell, row, used_ref, joint=mass_joint(key, "used_m_c", "used_m_p")))
    book.name(f"check_{key}", ws, b.ref(key, "check"))
    b.cell(key, "check").font = NOTE
    extra = grade_extra("used_phi") if key == "f_p" else None
    validate_input(ws, cell, row, extra)


# -- results -----------------------------------------------------------------------------
def _results_block(book: Book, ws, top: int) -> Block:
    """Each result from the add-in (UDF) and from built-in formulas, and the status line."""
    b = Block(ws, top, {"label": "A", "udf": "B", "native": "C", "unit": "D", "eq": "E",
                        "note": "F", "end": "H"})
    section(ws, b.add("section"), "Results")
    header_row(ws, b.add("header"), ["Result", "Add-in (UDF)", "Built-in formulas", "Unit",
                                     "Equation", "Note"])
    P = model_params()
    speed_native = "impact_speed_si"
    params_ok = _checks_clear(*_MODEL_KEYS)
    searle_ok = _checks_clear("throw", "h", "f_p")
    rows = [
        ("impact_speed", "Vehicle impact speed v_c0", f"VEHICLE_SPEED(input_throw,{_model_args()})",
         "impact_speed_si/speed_factor", "=speed_unit", FMT_SPEED, "Eqs 1-10",
         "Exact inverse in both columns (built-in: the solver block)"),
        ("impact_speed_fp_low", "  ... with f_p = 0.70 (Table 1 low)",
         f"VEHICLE_SPEED(input_throw,{_model_args('f_p_low')})",
         "impact_speed_fp_low_si/speed_factor", "=speed_unit", FMT_SPEED, "as above",
         "Table 1's range of f_p: quote the speed as a range."),
        ("impact_speed_fp_high", "  ... with f_p = 0.80 (Table 1 high)",
         f"VEHICLE_SPEED(input_throw,{_model_args('f_p_high')})",
         "impact_speed_fp_high_si/speed_factor", "=speed_unit", FMT_SPEED, "as above", ""),
        ("coeff_A", "Reconstruction coefficient A",
         "RECON_A(input_collision,input_theta,input_h,input_f_p,input_alpha,input_m_c,"
         "input_m_p,input_units)",
         f"IF({_checks_clear('theta', 'h', 'f_p', 'alpha', 'm_c', 'm_p')},"
         "eq17_A_si*SQRT(length_factor)/speed_factor,native_refusal)",
         '=speed_unit&"/sqrt("&length_unit&")"', FMT_COEFF, "Eqs 15, 18",
         "v_c0 = A sqrt(s_p - B), Eq 17 (flat road, μ = f_p)"),
        ("coeff_B", "Reconstruction offset B = x_L + f_p h",
         "RECON_B(input_collision,input_h,input_f_p,input_x_L,impact_speed,input_units)",
         f"IF({_checks_clear('h', 'f_p', 'x_L')},(IF(xl_fig3,{native.x_l_expr(speed_native, P)},"
         "xl_const)+used_f_p*used_h)/length_factor,native_refusal)",
         "=length_unit", FMT_COEFF, "Eq 16", "Fig 3 x_L at the vehicle speed"),
        ("drag_index", "Throw-distance drag index f_eq",
         "FEQ(impact_speed,input_throw,input_units)",
         f"IF(check_throw=\"\",{speed_native}^2/(2*g_si*used_throw),native_refusal)",
         "-", FMT_FACTOR, "Eq 13", "v_c0^2 / (2 g s_p), at the vehicle speed"),
        ("index_speed_evans_smith", "Index speed, Evans & Smith",
         'INDEX_SPEED(input_throw,"evans-smith",input_units)',
         "IF(check_throw<>\"\",native_refusal,IF(used_throw<c1_evans_smith*c2_evans_smith^2,"
         "#NUM!,SQRT(used_throw/c1_evans_smith)-c2_evans_smith))/speed_factor",
         "=speed_unit", FMT_SPEED, "Eq 12", "c1 = 1/3.58^2 s^2/m, c2 = 0 (wrap fits)"),
        ("index_speed_happer", "Index speed, Happer et al.",
         'INDEX_SPEED(input_throw,"happer",input_units)',
         "IF(check_throw<>\"\",native_refusal,IF(used_throw<c1_happer*c2_happer^2,#NUM!,"
         "SQRT(used_throw/c1_happer)-c2_happer))/speed_factor",
         "=speed_unit", FMT_SPEED, "Eq 12", "c1 = 1/3.53^2 s^2/m, c2 = 0.72 m/s"),
        ("searle_min_speed", "Searle minimum launch speed",
         "SEARLE_MIN(input_throw,searle_h,used_f_p,input_units)",
         f"IF({searle_ok},IF(used_throw<used_f_p*used_h,#N/A,SQRT(2*used_f_p*g_si*(used_throw"
         "-used_f_p*used_h)/(1+used_f_p^2))),native_refusal)/speed_factor",
         "=speed_unit", FMT_SPEED, "Searle (1983)", "Launch speed, tan θ = μ; μ = f_p, H = h"),
        ("searle_max_speed", "Searle maximum launch speed",
         "SEARLE_MAX(input_throw,searle_h,used_f_p,input_units)",
         f"IF({searle_ok},IF(used_throw<used_f_p*used_h,#N/A,SQRT(2*used_f_p*g_si*(used_throw"
         "-used_f_p*used_h))),native_refusal)/speed_factor",
         "=speed_unit", FMT_SPEED, "Searle (1983)", "Launch speed, θ = 0"),
        ("throw_at_speed", "Throw at the vehicle speed (check)",
         f"THROW_DISTANCE(impact_speed,{_model_args()})",
         f"{native.throw_expr(speed_native, P)}/length_factor",
         "=length_unit", FMT_LENGTH, "Eqs 1-10", "Equals the measured throw"),
        ("minimum_throw", "Shortest throw the model gives",
         f"THROW_DISTANCE(0,{_model_args()})",
         f"IF(AND({params_ok},grade_ok,{native.within_length_expr('min_throw_si')}),"
         "min_throw_si/length_factor,native_refusal)",
         "=length_unit", FMT_LENGTH, "Eqs 1-10 at v_c0 = 0", "Shorter throws have no speed"),
    ]
    result_rows(book, b, (Result(*row) for row in rows))
    text_row(book, b, "status", "Built-in column: status", _status_formula(), "udf", "end",
             name="native_status", height=45)
    return b


def _checks_clear(*keys: str) -> str:
    """TRUE where none of the inputs ``keys`` is refused (their check cells are empty),
    and the units and collision type are readable."""
    return "AND(ISNUMBER(speed_factor),ISLOGICAL(is_wrap)," + ",".join(
        f'check_{k}=""' for k in keys) + ")"


# The reasons of the built-in column, in the order they are tested: (condition, text).
def _status_formula() -> str:
    """Nested IF: the first reason why the built-in column refuses the case, or how it
    solved it."""
    reasons = [
        ("NOT(ISNUMBER(speed_factor))", '"the units system must be m/s, km/h or mph."'),
        ("NOT(ISLOGICAL(is_wrap))", '"the collision type must be wrap or forward."'),
    ]
    reasons += [(f'check_{row.key}<>""', f"check_{row.key}&\".\"") for row in _INPUTS]
    reasons += [
        ("NOT(grade_ok)", f'"f_p must exceed tan|φ| on a graded road by the core\'s margin, '
         f'tan|φ| <= {native.GRADE_LIMIT} f_p: at f_p = tan|φ| the pedestrian never comes to '
         'rest, and near it the slide (Eq 10) loses its digits."'),
        ("native_code=6", '"θ, φ, μ and f_p make the throw fall with speed somewhere (a launch '
         'back of the vertical, or a backward slide on a steep uphill that outgrows the flight):'
         ' one throw fits several speeds, so none is given; the inverse needs |θ + φ| < 90° and "'
         '&"(on such an uphill) (cot θ - tan φ)/2 >= B²/(8 (f_p - tan φ)), B = cot θ - 2 tan φ'
         ' + μ."'),
        ("native_code=3", '"the throw is shorter than the model\'s minimum throw for these '
         'parameters, "&ROUND(min_throw_si/length_factor,3)&" "&length_unit&" (the drop at '
         'v_c0 = 0): no speed."'),
        ("native_code=4", f'"the throw is longer than the model\'s throw at the speed limit '
         f'{pt.V_MAX:g} m/s, "&ROUND(max_throw_si/length_factor,1)&" "&length_unit&" (a date '
         'in the throw cell reads as a count of days)."'),
        ("native_code=5", f'"the inverse did not converge in {solver.NEWTON_STEPS} Newton steps '
         '(last correction "&solver_correction&" m/s): no speed is given."'),
        ("native_code=7", _ill_conditioned_reason()),
    ]
    ok = (f'"Built-in: exact inverse of Eqs 1-10, {solver.NEWTON_STEPS} safeguarded Newton '
          'steps from the Eq 17 start (solver block below), converged; "&IF(native_closed_form,'
          '"Eq 17 is exact here (φ = 0, μ = f_p, the body slides) and the start already '
          'solves it.","Eq 17 alone does not hold here (grade, μ ≠ f_p, Fig 3 ramp or sticking): '
          'the Newton steps solve Eqs 1-10.")')
    formula = ok
    for condition, reason in reversed(reasons):
        formula = f'IF({condition},"Built-in #NUM!/#VALUE!: "&{reason},{formula})'
    return f'IFERROR({formula},"Built-in: an input or constant is an error value.")'


def _ill_conditioned_reason() -> str:
    """The status text of verdict 7: dv_c0/ds_p at the root, above the core's limit."""
    rate = ('IF(root_slope>0,ROUND(length_factor/(root_slope*speed_factor),0)&" "&speed_unit&'
            '" per "&length_unit,"infinite")')
    return ('"the throw does not determine the speed here: dv/ds_p at the root is "&'
            f'{rate}&", above the limit of "&ROUND(conditioning_limit,1)&" (1 cm of throw '
            f'would move the speed by more than {pt.CONDITIONING_LIMIT / 100:g} m/s), so no '
            'speed is given. "&"The throw is nearly flat in the speed: a short flight that '
            "sticks where it lands (θ, h, μ), a backward slide on an uphill that nearly cancels "
            'the flight (φ, μ, f_p), "&"a slow launch (α) or a throw within millimetres of the '
            'drop."')


# -- solver --------------------------------------------------------------------------------
_SOLVER_COLUMNS = {"label": "A", "v": "B", "throw": "C", "slope": "D", "step": "E",
                   "low": "F", "high": "G", "note": "H", "w": "J", "t": "K", "vx": "L",
                   "candidate": "M"}


def _solver_block(book: Book, ws, top: int) -> Block:
    """The case's built-in inverse, one row per Newton step, and its convergence check."""
    b = Block(ws, top, _SOLVER_COLUMNS)
    section(ws, b.add("section"), "Solver of the built-in column: safeguarded Newton steps "
            "from the Eq 17 start (Eqs 1-10, any grade)")
    b.add("note")
    b.cell("note", "label").value = (
        "Each step: s_p at the speed, its derivative, and the next speed (the local-quadratic "
        "Newton step, or the bracket's midpoint when that step would leave the bracket).")
    b.cell("note", "label").font = NOTE
    header_row(ws, b.add("header"), ["Step", "Speed v [m/s]", "s_p(v) [m]", "ds_p/dv [s]",
                                     "Next - this [m/s]", "Bracket low [m/s]",
                                     "Bracket high [m/s]", "Note"])
    header_row(ws, b.row("header"), ["|v_pRy| [m/s]", "t_R [s]", "v_pRx [m/s]",
                                     "Newton [m/s]"], col=10)
    _write_solver_rows(book, ws, b, "")
    last = f"step{solver.NEWTON_STEPS}"
    for key, label, formula, fmt in (
        ("residual", "|s_p(v) - measured s_p| at the last step [m]",
         f"ABS({b.ref(last, 'throw')}-used_throw)", "0.0E+00"),
        ("correction", "Newton correction at the last step [m/s]",
         f"IF({b.ref(last, 'slope')}>0,({b.ref(last, 'throw')}-used_throw)/"
         f"{b.ref(last, 'slope')},#N/A)", "0.0E+00"),
        ("converged", "Converged? (correction <= 1e-10 v)",
         solver.converged_formula(_vertical_layout(b), "used_throw"), "General"),
    ):
        b.add(key)
        b.cell(key, "label").value = label
        formula_cell(ws, b.ref(key, "v"), formula, NATIVE_FILL, fmt)
    book.name("solver_residual", ws, b.ref("residual", "v"))
    book.name("solver_correction", ws, b.ref("correction", "v"))
    book.name("converged", ws, b.ref("converged", "v"))
    return b


def _vertical_layout(b: Block, suffix: str = ""):
    def layout(quantity: str, step: int) -> str:
        return b.ref(f"step{step}{suffix}", quantity)
    return layout


def _write_solver_rows(book: Book, ws, b: Block, suffix: str, throw: str = "used_throw",
                       params: native.Params | None = None) -> None:
    """Steps 0 ... NEWTON_STEPS of one solution into ``b`` (rows keyed step0...): the throw
    ``throw`` (a reference, SI) with the parameters ``params`` (default: the solution
    ``suffix``'s)."""
    steps = solver.NEWTON_STEPS
    for k in range(steps + 1):
        b.add(f"step{k}{suffix}")
    layout = _vertical_layout(b, suffix)
    digits = "0.000000000"  # the iteration's progress shows in the last digits
    formats = {"v": digits, "throw": digits, "slope": FMT_SI, "low": FMT_SI, "high": FMT_SI,
               "w": FMT_SI, "t": FMT_TIME, "vx": FMT_SI, "candidate": digits}
    p = model_params(suffix) if params is None else params
    for (quantity, k), formula in solver.solver_formulas(layout, p, throw).items():
        formula_cell(ws, layout(quantity, k), formula,
                     NATIVE_FILL if quantity in ("v", "throw") else None, formats.get(quantity))
    for k in range(steps + 1):
        key = f"step{k}{suffix}"
        b.cell(key, "label").value = f"step {k}"
        if k < steps:
            formula_cell(ws, b.ref(key, "step"), f"{layout('v', k + 1)}-{layout('v', k)}",
                         fmt="0.0E+00")
    b.cell(f"step0{suffix}", "note").value = "Eq 17 start, grade folded in"
    b.cell(f"step{steps}{suffix}", "note").value = "last step: checked below"
    for cell in (b.cell(f"step0{suffix}", "note"), b.cell(f"step{steps}{suffix}", "note")):
        cell.font = NOTE
    book.name(f"solver_speed{suffix}", ws, layout("v", steps))
    book.name(f"solver_slope{suffix}", ws, layout("slope", steps))


def _variant_solver_blocks(book: Book, ws, top: int) -> Block:
    """The solver of the f_p = 0.70 and 0.80 rows (below the print area), laid out as the
    case's."""
    b = Block(ws, top, _SOLVER_COLUMNS)
    for suffix in VARIANTS[1:]:
        section(ws, b.add(f"section{suffix}"),
                f"Solver, f_p = {suffix.replace('_fp_', '')} end of Table 1's range")
        _write_solver_rows(book, ws, b, suffix)
        b.add(f"converged{suffix}")
        b.cell(f"converged{suffix}", "label").value = "Converged?"
        formula_cell(ws, b.ref(f"converged{suffix}", "v"),
                     solver.converged_formula(_vertical_layout(b, suffix), "used_throw"),
                     NATIVE_FILL)
        book.name(f"converged{suffix}", ws, b.ref(f"converged{suffix}", "v"))
        b.gap()
    return b


def _conditioning_helpers(book: Book, ws, top: int) -> Block:
    """The cells of the conditioning (below the print area, after every other block): the
    slope at the root and the verdict of each solution, the band's constants, and the two
    solvers of the band, s_p - u and s_p + u, laid out as the case's."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "E", "source": "H"})
    section(ws, b.add("section"), "Conditioning: dv/ds_p at the root, the band s_p -+ u "
            "(locked)")
    header_row(ws, b.add("header"), ["Quantity", "Value", "", "", "Unit", "", "", "Source"])
    for suffix in VARIANTS:
        constant_rows(book, b, root_constants(suffix, model_params(suffix)))
    constant_rows(book, b, band_constants())
    constant_rows(book, b, trial_constants(
        native.throw_expr(_TRIAL.si("input_trial_speed"), model_params())))
    b.gap()
    solvers = Block(ws, b.end, _SOLVER_COLUMNS)
    for suffix, throw in BANDS.items():
        side = "s_p - u" if suffix.endswith("low") else "s_p + u"
        section(ws, solvers.add(f"section{suffix}"), f"Solver of the band: the speed at {side}")
        _write_solver_rows(book, ws, solvers, suffix, throw, model_params())
        solvers.add(f"converged{suffix}")
        solvers.cell(f"converged{suffix}", "label").value = "Converged?"
        formula_cell(ws, solvers.ref(f"converged{suffix}", "v"),
                     solver.converged_formula(_vertical_layout(solvers, suffix), throw),
                     NATIVE_FILL)
        book.name(f"converged{suffix}", ws, solvers.ref(f"converged{suffix}", "v"))
        solvers.gap()
    return solvers


# -- trial speed ---------------------------------------------------------------------------
def _trial_block(book: Book, ws, top: int, case: ReconstructionCase) -> Block:
    """The forward model at a speed the user types, with every intermediate of Eqs 2-10."""
    b = Block(ws, top, {"label": "A", "udf": "B", "native": "C", "unit": "D", "eq": "E",
                        "note": "F"})
    section(ws, b.add("section"), "Forward model at a trial speed (Eqs 1-10, any grade)")
    header_row(ws, b.add("header"), ["Quantity", "Add-in (UDF)", "Built-in formulas", "Unit",
                                     "Equation", "Note"])
    b.add("speed")
    trial = case.trial_speed if case.trial_speed is not None else TRIAL_SPEEDS[case.units]
    cell = b.ref("speed", "native")
    b.cell("speed", "label").value = _TRIAL.label
    input_cell(ws, cell, trial, FMT_SPEED, note=_NOTES["trial_speed"])
    book.name("input_trial_speed", ws, cell)
    validate_input(ws, cell, _TRIAL)
    b.cell("speed", "unit").value = "=speed_unit"
    b.cell("speed", "note").value = "Input"
    trial_si = _TRIAL.si("input_trial_speed")
    comps = native.components_exprs(trial_si, model_params())
    guard = (f"IF(AND({_checks_clear(*_MODEL_KEYS)},grade_ok,{number_ok_expr(cell)},"
             f"{domain_test(trial_si, _TRIAL.domain)},trial_length_ok),")
    rows = [
        ("trial_launch_speed", "Launch speed v_p0", comps["v_p0"], "/speed_factor",
         "=speed_unit", FMT_SPEED, "Eqs 2-3", "α m_c/(m_c+m_p) v_c0"),
        ("trial_flight_time", "Flight time t_R", comps["t_R"], "", "s", FMT_TIME, "Eq 5", ""),
        ("trial_flight_range", "Flight range R", comps["R"], "/length_factor", "=length_unit",
         FMT_LENGTH, "Eq 4", ""),
        ("trial_impact_vx", "Velocity along the road at ground impact v_pRx", comps["v_pRx"],
         "/speed_factor", "=speed_unit", FMT_SPEED, "Eq 6", "negative: the body lands "
         "moving backwards (steep uphill)"),
        ("trial_impact_vy", "Speed normal to the road at ground impact |v_pRy|",
         comps["v_pRy_abs"], "/speed_factor", "=speed_unit", FMT_SPEED, "Eq 7", ""),
        ("trial_slide_speed", "Velocity after ground impact v'_pRx", comps["v_pRx_prime"],
         "/speed_factor", "=speed_unit", FMT_SPEED, "Eqs 8-9",
         "0: the body sticks (Coulomb limit)"),
        ("trial_slide", "Slide s", comps["s"], "/length_factor", "=length_unit", FMT_LENGTH,
         "Eq 10", "negative: a slide down the grade"),
        ("trial_x_L", "x_L", comps["x_L"], "/length_factor", "=length_unit", FMT_LENGTH,
         "Fig 3 / input", ""),
    ]
    result_rows(book, b, [
        Result(key, label, None, f"{guard}{expr}{scale},native_refusal)", unit, fmt, eq, note)
        for key, label, expr, scale, unit, fmt, eq, note in rows] + [
        Result("trial_throw", "Throw distance s_p = x_L + R + s",
               f"THROW_DISTANCE(input_trial_speed,{_model_args()})",
               f"{guard}{native.throw_expr(trial_si, model_params())}/length_factor,"
               "native_refusal)", "=length_unit", FMT_LENGTH, "Eq 1")])
    b.cell("trial_throw", "label").font = BOLD
    return b


# -- constants -----------------------------------------------------------------------------
def _constants_block(book: Book, ws, top: int, case: ReconstructionCase) -> Block:
    """Model constants, unit factors, the kernel's derived constants and the verdicts of
    the three solutions (locked, below the print area)."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "E", "source": "H"})
    section(ws, b.add("section"), "Model constants and derived values (locked)")
    header_row(ws, b.add("header"), ["Quantity", "Value", "", "", "Unit", "", "", "Source"])
    constant_rows(book, b, _paper_constants() + unit_constants() + [collision_constant()]
                  + _case_constants())
    for suffix in VARIANTS:
        constant_rows(book, b, _solution_constants(suffix))
    constant_rows(book, b, [
        C("marker_throw", "Chart: case throw", "=input_throw", "=length_unit"),
        C("marker_speed", "Chart: case speed", "=IFERROR(impact_speed,impact_speed_native)",
          "=speed_unit", "add-in if loaded, else built-in"),
        C("curve_step", "Chart: speed step",
          "=" + by_unit_system({u: repr(s) for u, s in CURVE_STEPS.items()}), "=speed_unit"),
    ])
    return b


def _paper_constants() -> list[C]:
    xl = pt.BILINEAR_WRAP
    f_lo, f_hi = pt.TABLE_1["f_p_range"]
    return [
        C("g_si", "Gravity g", pt.G, "m/s^2", "pedthrow's 9.81 m/s^2 (the paper gives no g)"),
        C("fig3_x1", "Fig 3 x1", xl.x1, "m",
          "Fig 3 (bilinear reading, docs/model.md, 'x_L: the reading of Fig 3')"),
        C("fig3_x2", "Fig 3 x2", xl.x2, "m", "Fig 3"),
        C("fig3_v1", "Fig 3 v1", xl.v1, "m/s", "Fig 3"),
        C("fig3_v2", "Fig 3 v2", xl.v2, "m/s", "Fig 3"),
        C("c1_evans_smith", "Eq 12 c1, Evans & Smith", "=1/3.58^2", "s^2/m", "Evans & Smith"),
        C("c2_evans_smith", "Eq 12 c2, Evans & Smith", pt.INDEX_COEFFICIENTS["evans-smith"][1],
          "m/s", "Evans & Smith"),
        C("c1_happer", "Eq 12 c1, Happer et al.", "=1/3.53^2", "s^2/m", "Happer et al."),
        C("c2_happer", "Eq 12 c2, Happer et al.", pt.INDEX_COEFFICIENTS["happer"][1], "m/s",
          "Happer et al."),
        C("f_p_low", "f_p, low end", f_lo, "-", "Table 1: 0.7 <= f_p <= 0.8"),
        C("f_p_high", "f_p, high end", f_hi, "-", "Table 1"),
    ]


def _case_constants() -> list[C]:
    """The format probe, x_L, the kernel's constants of the case and its verdicts."""
    return [
        C(PROBE, "Format probe (a number in General format)", 0, "",
          "CELL(\"format\") of a General cell: tells a date format from General"),
        C("xl_fig3", "x_L from Fig 3?", "=AND(ISBLANK(input_x_L),is_wrap)"),
        C("xl_const", "Constant x_L", "=IF(xl_fig3,0,used_x_L)", "m", "input or preset"),
        C("launch_ratio", "Launch ratio α m_c/(m_c+m_p)",
          "=" + native.launch_ratio_expr(model_params().with_(k=None)), "-",
          "Eqs 2-3: v_p0 = ratio × v_c0"),
        C("sin_theta", "sin θ", "=SIN(RADIANS(used_theta))", "-"),
        C("cos_theta", "cos θ", "=COS(RADIANS(used_theta))", "-"),
        C("sin_phi", "sin φ", "=SIN(RADIANS(used_phi))", "-"),
        C("cos_phi", "cos φ", "=COS(RADIANS(used_phi))", "-"),
        C("g_sin_phi", "g sin φ", "=g_si*sin_phi", "m/s^2", "Eqs 4, 6"),
        C("g_cos_phi", "g cos φ", "=g_si*cos_phi", "m/s^2", "Eqs 5, 7"),
        C("two_gh_cos_phi", "2 g h cos φ", "=2*g_si*used_h*cos_phi", "m^2/s^2", "Eq 5"),
        C("searle_h", "Searle's H = h", "=used_h/length_factor", "=length_unit"),
        C("grade_ok", f"tan|φ| <= {native.GRADE_LIMIT} f_p?",
          f"=IFERROR({native.grade_ok_expr('used_f_p', 'used_phi')},FALSE)", "", pt.GRADE_RULE),
        C("native_type_error", "An input of the wrong type?",
          "=NOT(AND(" + ",".join(f"number_{row.key}" for row in _INPUTS) + "))", "",
          "text, TRUE/FALSE, a date or an error where a number belongs"),
        C("native_refusal", "Error of a refused built-in cell",
          "=IF(native_type_error,#VALUE!,#NUM!)", "", "#VALUE! wrong type, #NUM! domain"),
    ]


def _solution_constants(suffix: str) -> list[C]:
    """The grade terms, the throw's bounds and the verdict of one solution (the case, or
    an end of Table 1's f_p)."""
    p = model_params(suffix)
    f_ref = p.f_p
    rows = [C(f"mu{suffix}", f"μ with {f_ref}", f"=IF(ISBLANK(input_mu),{f_ref},used_mu)", "-",
              "Table 1")] if suffix else []
    keys = _MODEL_KEYS if not suffix else tuple(k for k in _MODEL_KEYS if k != "f_p")
    conditioned = f"IF(conditioned{suffix},0,7)"  # dv_c0/ds_p at the root: conditioning.py
    verdict = (f"=IFERROR(IF(NOT({_checks_clear('throw', *keys)}),1,IF(NOT("
               f"{'grade_ok' if not suffix else _grade_ok(f_ref)}),2,IF(NOT(speed_determined"
               f"{suffix}),6,IF(at_floor{suffix},{conditioned},IF(used_throw<min_throw{suffix}"
               f"_si,3,IF(used_throw>max_throw{suffix}_si,4,IF(converged{suffix},{conditioned},"
               "5))))))),1)")
    return rows + [
        C(f"two_g_forward{suffix}", f"2 g (f_p cos φ + sin φ){suffix}",
          f"=2*g_si*({f_ref}*cos_phi+sin_phi)", "m/s^2", "Eq 10"),
        C(f"two_g_backward{suffix}", f"2 g (f_p cos φ - sin φ){suffix}",
          f"=2*g_si*({f_ref}*cos_phi-sin_phi)", "m/s^2", "Eq 10, a slide down the grade"),
        C(f"speed_determined{suffix}", f"One speed per throw?{suffix}",
          "=" + native.speed_determined_expr(p), "", pt.SPEED_DETERMINED_RULE[:80] + "..."),
        C(f"min_throw{suffix}_si", f"Minimum throw{suffix}", "=" + native.throw_expr("0", p),
          "m", "Eqs 1-10 at v_c0 = 0"),
        C(f"max_throw{suffix}_si", f"Throw at {pt.V_MAX:g} m/s{suffix}",
          "=" + native.throw_expr(native.V_MAX, p), "m", "the core's speed limit"),
        C(f"at_floor{suffix}", f"Throw = minimum (speed 0)?{suffix}",
          f"=IFERROR(ABS(used_throw-min_throw{suffix}_si)<={native.AT_FLOOR_TOLERANCE}"
          f"*MAX(ABS(min_throw{suffix}_si),1),FALSE)", "", "as the core"),
        C(f"native_code{suffix}", f"Built-in verdict{suffix}", verdict, "",
          "0 solved, 1 input, 2 grade, 3 short, 4 long, 5 not converged, 6 several speeds, "
          "7 the throw does not determine the speed"),
        C(f"impact_speed{suffix}_si", f"Built-in speed (SI){suffix}",
          f"=IF(native_code{suffix}=0,IF(at_floor{suffix},0,solver_speed{suffix}),"
          "native_refusal)", "m/s", "the solver's last step"),
        C(f"eq17_A{suffix}_si", f"A (SI){suffix}", "=" + native.a_expr(p), "sqrt(m)/s",
          "Eqs 15, 18"),
        C(f"eq17_speed{suffix}_si", f"Eq 17 speed (SI){suffix}",
          "=" + native.eq17_speed_expr("used_throw", p, f"eq17_A{suffix}_si"), "m/s",
          "Eq 17, Fig 3 piecewise"),
        C(f"native_closed_form{suffix}", f"Eq 17 exact?{suffix}",
          "=IFERROR(" + native.closed_form_expr("used_throw", p, f"eq17_speed{suffix}_si")
          + ",FALSE)", "", "φ = 0, μ = f_p, sliding"),
    ]


def _grade_ok(f_p: str) -> str:
    return f"IFERROR({native.grade_ok_expr(f_p, 'used_phi')},FALSE)"


# -- curve ---------------------------------------------------------------------------------
def _curve_table(book: Book, ws, top: int) -> Block:
    """The chart's data: throw at 41 speeds by the built-in forward model."""
    b = Block(ws, top, {"speed": "A", "throw": "B", "w": "C", "t": "D", "vx": "E", "note": "F"})
    section(ws, b.add("section"), "Throw-speed curve (chart data, built-in formulas)")
    b.add("header")
    header_row(ws, b.row("header"), ["Speed", "Throw", "|v_pRy| [m/s]", "t_R [s]",
                                     "v_pRx [m/s]"])
    formula_cell(ws, b.ref("header", "speed"), '="Speed ["&speed_unit&"]"')
    formula_cell(ws, b.ref("header", "throw"), '="Throw ["&length_unit&"]"')
    b.cell("header", "note").value = "Eqs 7, 5, 6 at each speed (SI), for column B"
    b.cell("header", "note").font = NOTE
    P = model_params()
    ok = f"AND({_checks_clear(*_MODEL_KEYS)},grade_ok)"
    for i in range(CURVE_POINTS):
        key = f"point{i}"
        b.add(key)
        v_si = f"({b.ref(key, 'speed')}*speed_factor)"
        formula_cell(ws, b.ref(key, "speed"), f"{i}*curve_step", fmt=FMT_SPEED)
        w, t, vx = b.ref(key, "w"), b.ref(key, "t"), b.ref(key, "vx")
        formula_cell(ws, w, native.components_exprs(v_si, P)["v_pRy_abs"], fmt=FMT_SI)
        formula_cell(ws, t, native.components_exprs(v_si, P, w=w)["t_R"], fmt=FMT_SI)
        formula_cell(ws, vx, native.components_exprs(v_si, P, w=w, t_r=t)["v_pRx"], fmt=FMT_SI)
        throw = native.throw_expr(v_si, P, w=w, t_r=t, v_rx=vx)
        formula_cell(ws, b.ref(key, "throw"), f"IF({ok},IF({native.within_length_expr(throw)},"
                     f"{throw},NA()),NA())/length_factor", fmt=FMT_LENGTH)
    last = f"point{CURVE_POINTS - 1}"
    book.name("curve_speed_native", ws, b.span("speed", "point0", last))
    book.name("curve_throw_native", ws, b.span("throw", "point0", last))
    return b


def _curve_chart(ws, book: Book, curve: Block, case: ReconstructionCase) -> ScatterChart:
    chart = scatter_chart("Vehicle speed against throw distance",
                          f"Throw distance s_p [{pt.units.UNIT_SYSTEMS[case.units]['length']}]",
                          f"Impact speed v_c0 [{case.units}]", 9.5, 17, line_markers=True)
    rows = (curve.row("point0"), curve.row(f"point{CURVE_POINTS - 1}"))
    chart.series.append(line(ws, rows, x=2, y=1, title="Model, Eqs 1-10", colour="1F4E79"))
    speed_row = int(book.names["marker_speed"].split("$")[-1])
    throw_row = int(book.names["marker_throw"].split("$")[-1])
    chart.series.append(points(Reference(ws, min_col=2, min_row=speed_row),
                               Reference(ws, min_col=2, min_row=throw_row), "This case", 9))
    return chart


ABOUT_ROWS = [
    ("impact_speed", "Vehicle impact speed", "Eqs 1-10 inverted exactly: the add-in, and the "
     "built-in solver block (safeguarded Newton steps from the Eq 17 start)"),
    ("impact_speed_fp_low / _fp_high", "Speed at the ends of Table 1's f_p range", "as above"),
    ("impact_speed_conditioning", "How well the throw determines the speed: dv/ds_p and the "
     "speeds of s_p -+ u", "1 / (ds_p/dv) at the root, Eqs 1-10; the exact inverse at s_p -+ u "
     "(built-in: two more solver blocks); refused above dv/ds_p = 100 m/s per m"),
    ("coeff_A", "Reconstruction coefficient A", "Eqs 15, 18"),
    ("coeff_B", "Reconstruction offset B = x_L + f_p h", "Eq 16, x_L of Fig 3"),
    ("drag_index", "Throw-distance drag index", "Eq 13"),
    ("index_speed_evans_smith / _happer", "Empirical index speeds", "Eq 12 solved for v_c0"),
    ("searle_min_speed / searle_max_speed", "Searle's bounds on the launch speed",
     "Searle & Searle (1983), SAE 831622"),
    ("throw_at_speed", "Throw at the reconstructed speed (round trip)", "Eqs 1-10"),
    ("minimum_throw", "Shortest throw with a speed (v_c0 = 0)", "Eqs 1-10"),
    ("impact_speed_range", "Speed range (low, median, high), add-in",
     "Eqs 1-10 inverted exactly for each Monte Carlo draw"),
    ("impact_speed_range_native", "Speed range, built-in",
     "the same on the stored Latin hypercube design of the Draws sheet (NORM.S.INV of the "
     "stored uniforms, the solver block per draw, PERCENTILE)"),
    ("trial_*", "Forward model at a trial speed, every intermediate",
     "Eqs 2-3 (v_p0), 5 (t_R), 4 (R), 6-7 (v_pRx, v_pRy), 8-9 (v'_pRx), 10 (s), 1 (s_p)"),
]

ABOUT_ROWS += evidence.ABOUT_ROWS  # the Evidence sheet's results


def write(path, case: ReconstructionCase = ReconstructionCase()) -> dict[str, str]:
    """Write the Reconstruction workbook to ``path``; return its defined names (name -> cells)."""
    return write_template(path, "pedthrow - Reconstruction", build, ABOUT_ROWS, case,
                          closed_form_note=True)

