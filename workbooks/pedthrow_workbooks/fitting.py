"""Template 5, "Fitting": the throw model fitted to the user's own (speed, throw) test data.

A paste area of :data:`ROWS` (speed, throw) pairs in the chosen units; THROW_FIT's figures
(Eqs 22, 23, 13, 24: a row of Table 2 and of Table 3) in a readable column with units and
equations; the residuals of each test against the index curve of Eq 13 (built-in) and the
fitted model of Eq 22 (add-in); a chart of the data with both fitted curves.

The built-in twin exists where the least-squares problem has a closed form: f_eq of Eq 13
fitted in throw distance, as :func:`pedthrow.fitting.fit_feq` does it. Minimizing
sum (c w_i - s_i)^2 with w = v^2/(2 g) and c = 1/f_eq gives c = sum(w s)/sum(w^2), i.e.
f_eq = sum(v^4) / (2 g sum(v^2 s)), and its standard error by the delta method,
se(f_eq) = sqrt(s^2/sum(w^2)) / c^2 with s^2 = Q/(n - 1). The fits of Eqs 22 and 23 are
iterative (bounded nonlinear least squares): add-in only, #N/A in the built-in column.
Blank rows (both cells empty) are ignored by both columns; a half-blank row, text or a
negative value is an error in both, and the status line says which.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pedthrow as pt
from openpyxl.chart import Reference, ScatterChart
from openpyxl.utils import get_column_letter
from openpyxl.worksheet.formula import ArrayFormula
from openpyxl.worksheet.pagebreak import Break

from ._book import (
    BOX,
    CONST_FILL,
    FMT_COEFF,
    FMT_FACTOR,
    FMT_LENGTH,
    FMT_SPEED,
    NATIVE_FILL,
    NOTE,
    UDF_FILL,
    WRAP,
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
    validate,
    widths,
)
from ._book import Constant as C
from ._chart import line, points, scatter_chart
from ._layout import Block
from .about import write_template
from .inputs import (
    MODEL_INPUTS,
    PROBE,
    USER_UNIT,
    InputRow,
    date_like_expr,
    number_ok_expr,
    validate_input,
)
from .settings import collision_constant, collision_row, unit_constants, units_row

SHEET = "Fitting"
ROWS = 200
"""Rows of the paste area."""
NOTE_ROWS = 4
"""Rows shown of THROW_FIT_NOTES (a parameter at its bound, a trough, Eq 24)."""
CURVE_POINTS = 41

# Illustrative data, not test data: Eqs 1-10 (wrap, f_p = 0.74, theta = 8 deg) at these
# speeds [m/s] with a fixed +-8 % scatter pattern, rounded (0.1 of the speed unit, 0.1 of the
# length unit). They show how the sheet works; paste real tests over them.
EXAMPLE_SPEEDS = (6.0, 7.5, 9.0, 10.0, 11.5, 12.5, 14.0, 15.0, 16.5, 18.0, 19.5, 21.0)
EXAMPLE_SCATTER = (0.5, -0.8, 0.2, 1.0, -0.3, -1.0, 0.7, 0.1, -0.6, 0.9, -0.2, 0.4)
EXAMPLE_PARAMETERS = {"f_p": 0.74, "theta": 8.0}


def example_rows(units: str) -> list[tuple[float, float]]:
    """The illustrative (speed, throw) pairs in the units system's units."""
    system = pt.units.UNIT_SYSTEMS[units]
    v = np.array(EXAMPLE_SPEEDS)
    s = pt.throw_distance(v, **EXAMPLE_PARAMETERS) * (1 + 0.08 * np.array(EXAMPLE_SCATTER))
    return [(round(float(pt.from_si(a, system["speed"])), 1),
             round(float(pt.from_si(b, system["length"])), 1)) for a, b in zip(v, s, strict=True)]


_WRAP, _FWD = pt.PRESETS["wrap"], pt.PRESETS["forward"]
F_P_BOUNDS = pt.DEFAULT_FIT_BOUNDS["f_p"]

# The fixed-parameter inputs, and the note of each.
_LABELS = {"theta": "Launch angle θ (forward only)", "alpha": "Speed ratio α (wrap only)"}
_INPUTS = [
    *(dataclasses.replace(MODEL_INPUTS[k], label=_LABELS.get(k, MODEL_INPUTS[k].label))
      for k in ("theta", "h", "alpha", "phi", "x_L", "m_c", "m_p")),
    InputRow("f_p_min", "Lower bound of the fitted f_p", "-", FMT_FACTOR, "f_p",
             valid="> 0, below the upper"),
    InputRow("f_p_max", "Upper bound of the fitted f_p", "-", FMT_FACTOR, "f_p",
             valid="> 0, above the lower"),
]
_INPUT_NOTES = {
    "theta": f"Forward projection: the fixed launch angle (blank: {_FWD['theta']:g} deg, Table "
    "1). Wrap fits θ: leave blank (a value is refused with #NUM!).",
    "h": f"Blank: {_WRAP['h']:g} m adult (wrap), {_FWD['h']:g} m child (forward), Table 1. Also "
    "used for Eq 24's check f_p = (B - x_L)/h.",
    "alpha": f"Wrap: the fixed speed ratio (blank: {_WRAP['alpha']:g}, Table 1). Forward fits "
    "α: leave blank (a value is refused with #NUM!).",
    "phi": "Blank: 0 deg (Table 1); staged tests are usually on the flat.",
    "x_L": "Blank: wrap uses the speed-dependent x_L of Fig 3 (0.5 m to 1.5 m between 5 and 20 "
    "m/s; a reading of the missing figure); forward 0 m (Table 1).",
    "m_c": f"Blank: {_WRAP['m_c']:g} kg (Table 1).",
    "m_p": f"Blank: {_WRAP['m_p']:g} kg adult (wrap), {_FWD['m_p']:g} kg child (forward), "
    "Table 1.",
    "f_p_min": f"Blank: {F_P_BOUNDS[0]:g}, as the paper constrained f_p (Q has a trough along "
    "which θ or α trades off f_p; Hill's mean 0.74).",
    "f_p_max": f"Blank: {F_P_BOUNDS[1]:g} (the paper's constraint).",
}

# THROW_FIT's 23 figures in the order of fit_test_data(...).summary(): defined-name key,
# label (wrap, forward), unit kind, number format, equation, whether the built-in column has
# a closed form for it.
_PARTNER = ("Launch angle θ", "Speed ratio α")
_RESULTS = [
    ("n", ("Test data points n",) * 2, "-", "0", "-", True),
    ("f_p", ("Drag factor f_p",) * 2, "-", FMT_FACTOR, "Eq 22", False),
    ("se_f_p", ("  standard error of f_p",) * 2, "-", FMT_FACTOR, "Eq 22", False),
    ("f_p_at_bound", ("  f_p at its bound?",) * 2, "bool", "General", "Eq 22", False),
    ("partner", _PARTNER, "partner", FMT_FACTOR, "Eq 22", False),
    ("se_partner", tuple(f"  standard error of {p.split()[-1]}" for p in _PARTNER), "partner",
     FMT_FACTOR, "Eq 22", False),
    ("partner_at_bound", tuple(f"  {p.split()[-1]} at its bound?" for p in _PARTNER), "bool",
     "General", "Eq 22", False),
    ("A_model", ("A of the fitted model",) * 2, "recon_a", FMT_COEFF, "Eqs 15, 18", False),
    ("B_model", ("B of the fitted model",) * 2, "length", FMT_COEFF, "Eq 16", False),
    ("mean_model", ("Mean throw deviation, model",) * 2, "length", FMT_LENGTH, "Eq 22", False),
    ("sd_model", ("SD of throw deviations, model",) * 2, "length", FMT_LENGTH, "Eq 22", False),
    ("f_eq", ("Drag index f_eq",) * 2, "-", FMT_FACTOR, "Eq 13", True),
    ("se_f_eq", ("  standard error of f_eq",) * 2, "-", FMT_FACTOR, "Eq 13", True),
    ("mean_index", ("Mean throw deviation, Eq 13",) * 2, "length", FMT_LENGTH, "Eq 13", True),
    ("sd_index", ("SD of throw deviations, Eq 13",) * 2, "length", FMT_LENGTH, "Eq 13", True),
    ("A", ("A of Eq 17, fitted in speed",) * 2, "recon_a", FMT_COEFF, "Eq 23", False),
    ("se_A", ("  standard error of A",) * 2, "recon_a", FMT_COEFF, "Eq 23", False),
    ("B", ("B of Eq 17, fitted in speed",) * 2, "length", FMT_COEFF, "Eq 23", False),
    ("se_B", ("  standard error of B",) * 2, "length", FMT_COEFF, "Eq 23", False),
    ("mean_reconstruction", ("Mean speed deviation, Eq 17",) * 2, "speed", FMT_SPEED, "Eq 23",
     False),
    ("sd_reconstruction", ("SD of speed deviations, Eq 17",) * 2, "speed", FMT_SPEED, "Eq 23",
     False),
    ("f_p_eq24", ("Drag factor implied by B",) * 2, "-", FMT_FACTOR, "Eq 24", False),
    ("f_p_eq24_physical", ("  physical (0 < f_p <= 1.5)?",) * 2, "bool", "General", "Eq 24",
     False),
]
_UNIT_TEXT = {
    "-": '"-"', "bool": '"-"', "length": "length_unit", "speed": "speed_unit",
    "recon_a": 'speed_unit&"/sqrt("&length_unit&")"', "partner": 'IF(is_wrap,"deg","-")',
}


def _header_label_expr(key: str, kind: str) -> str:
    """THROW_FIT_HEADER's text of one column, in built-in formulas (the units of the sheet)."""
    unit = {"length": "length_unit", "speed": "speed_unit",
            "recon_a": 'speed_unit&"/sqrt("&length_unit&")"'}.get(kind)
    return f'"{key} ["&{unit}&"]"' if unit else f'"{key}"'


def _summary_keys(collision: str) -> list[str]:
    """The keys of ``fit_test_data(...).summary()`` for ``collision``, in its order (the
    fitted pair from the core; the tests check them against the add-in's header)."""
    head = []
    for name in pt.DEFAULT_FITTED[collision]:
        head += [name, f"se_{name}", f"{name}_at_bound"]
    return ["n", *head, *(key for key, *_ in _RESULTS[7:])]


if any(pt.DEFAULT_FITTED[c] != ("f_p", p) for c, p in (("wrap", "theta"),
                                                        ("forward", "alpha"))):
    raise RuntimeError("the core fits another pair than the Fitting sheet's rows name")


def _header_exprs() -> list[str]:
    """THROW_FIT_HEADER's 23 texts in built-in formulas (the fitted pair by is_wrap)."""
    out = []
    for kw, kf, (_, _, kind, *_rest) in zip(_summary_keys("wrap"), _summary_keys("forward"),
                                            _RESULTS, strict=True):
        a = f'"{kw} [deg]"' if kw in ("theta", "se_theta") else _header_label_expr(kw, kind)
        b = f'"{kf} [deg]"' if kf in ("theta", "se_theta") else _header_label_expr(kf, kind)
        out.append(a if a == b else f"IF(is_wrap,{a},{b})")
    return out


def build(book: Book, *, units: str = "km/h", collision: str = "wrap",
          rows: list[tuple[float, float]] | None = None, fixed: dict | None = None,
          paste_rows: int = ROWS) -> None:
    """Add the Fitting sheet to ``book``. ``rows``: (speed, throw) pairs in the units
    system's units (default: the illustrative rows); ``fixed``: values of the fixed-parameter
    inputs (keys of :data:`_INPUTS`), in the units system's units; ``paste_rows``: rows of the
    paste area (default :data:`ROWS`)."""
    ws = book.sheet(SHEET)
    rows = example_rows(units) if rows is None else rows
    if len(rows) > paste_rows:
        raise ValueError(f"at most {paste_rows} test rows (got {len(rows)})")
    top = title_block(
        ws,
        "pedthrow - Fitting: the throw model fitted to your own test data",
        [
            "Paste (speed, throw) pairs of staged tests into the yellow columns A-B of 'Test "
            f"data' (up to {paste_rows} rows; blank rows are ignored).",
            "Add-in column: THROW_FIT, the paper's fits (Eqs 22, 23, 13, 24). Built-in column: "
            "the closed form of Eq 13's fit; the other fits are iterative: #N/A there.",
            "The example rows are illustrative (Eqs 1-10, f_p = 0.74, θ = 8°, ±8 % scatter), "
            "not test data: replace them with yours.",
        ],
    )
    settings = _settings_block(book, ws, top, units, collision, dict(fixed or {}))
    results = _results_block(book, ws, settings.end + 1)
    chart_row = results.end + 1
    data = _data_block(book, ws, chart_row + CHART_ROWS, rows, paste_rows)
    print_end = data.end
    helper = _fit_row_block(book, ws, print_end + 3)
    constants = _constants_block(book, ws, helper.end + 1)
    curve = _curve_block(book, ws, constants.end + 1)
    ws.add_chart(_chart(ws, data, curve, units), f"A{chart_row}")

    widths(ws, {"A": 36, "B": 14, "C": 14, "D": 14, "E": 14, "F": 46, "H": 14})
    protect(ws)
    print_setup(ws, f"A1:F{print_end}", landscape=False)
    ws.row_breaks.append(Break(id=data.top - 1))


CHART_ROWS = 21
_MODEL_ARGS = ("input_collision,fit_theta_used,input_h,fit_f_p_value,fit_alpha_used,input_phi,"
               'input_x_L,input_m_c,input_m_p,"",input_units')
_FIT_ARGS = ("fit_speeds,fit_throws,input_collision,input_units,input_theta,input_h,"
             "input_alpha,input_phi,input_x_L,input_m_c,input_m_p,input_f_p_min,input_f_p_max")


def _settings_block(book: Book, ws, top: int, units: str, collision: str, fixed: dict) -> Block:
    """Units, collision type and the fixed parameters of the fit."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "C", "wrap": "D", "forward": "E",
                        "valid": "F"})
    section(ws, b.add("section"), "Settings")
    header_row(ws, b.add("header"), ["Input", "Value", "Unit", "Wrap preset", "Forward preset",
                                     "Valid range / note"])
    units_row(book, b, units, "Unit system of the data and results: 'm/s' (m, kg), 'km/h' "
              "(m, kg) or 'mph' (ft, lb). Default km/h.")
    collision_row(book, b, collision, "'wrap' (adult): fits f_p and θ, α fixed; 'forward' "
                  "(child forward projection): fits f_p and α, θ fixed (Eq 22, as the paper did "
                  "for Table 2). Presets every blank parameter (Table 1).",
                  "wrap (fits f_p, θ) or forward (fits f_p, α)")
    for row in _INPUTS:
        key = row.key
        b.add(key)
        cell = b.ref(key, "value")
        b.cell(key, "label").value = row.label
        input_cell(ws, cell, fixed.get(key), row.fmt, note=_INPUT_NOTES[key])
        book.name(f"input_{key}", ws, cell)
        b.cell(key, "unit").value = USER_UNIT[row.kind]
        if key in ("f_p_min", "f_p_max"):
            presets = [F_P_BOUNDS[key == "f_p_max"]] * 2
        else:
            presets = [_WRAP[key], _FWD[key]]
        for role, value in zip(("wrap", "forward"), presets, strict=True):
            preset = b.cell(key, role)
            if key == "theta" and role == "wrap" or key == "alpha" and role == "forward":
                preset.value = "fitted"
            else:
                preset.value = "Fig 3" if isinstance(value, pt.BilinearXL) else float(value)
            preset.fill = CONST_FILL
        b.cell(key, "valid").value = row.valid_text + ("; SI presets" if row.kind in (
            "length", "mass") else "")
        validate_input(ws, cell, row)
    return b


def _results_block(book: Book, ws, top: int) -> Block:
    """THROW_FIT's 23 figures, add-in and built-in, one per row; the data status, the add-in's
    reason and its notes."""
    b = Block(ws, top, {"label": "A", "udf": "B", "native": "C", "unit": "D", "eq": "E",
                        "note": "F"})
    section(ws, b.add("section"), "Fit (THROW_FIT; a row of Table 2 and of Table 3)")
    header_row(ws, b.add("header"), ["Result", "Add-in (UDF)", "Built-in formulas", "Unit",
                                     "Equation", "Note"])
    notes = {
        "n": "Rows with a speed and a throw",
        "f_p": "Fitted in throw, Eq 22, within the f_p bounds",
        "partner": "Fitted with f_p: θ for wrap, α for forward",
        "A_model": "Fitted parameters; x_L averaged (Table 2)",
        "f_eq": "Least squares in throw: sum(v^4) / (2 g sum(v^2 s))",
        "se_f_eq": "Delta method: sqrt(s^2 / sum w^2) / c^2",
        "mean_index": "Model minus measured (the paper's sign)",
        "A": "Unconstrained fit in speed (Table 3)",
        "f_p_eq24": "(B - x_L)/h; not physical: B is doubtful",
    }
    result_rows(book, b, [
        Result(key, label_wrap if label_wrap == label_fwd else
               f'=IF(is_wrap,"{label_wrap}","{label_fwd}")', f"INDEX(fit_row,1,{j})",
               f"INDEX(fit_row_native,1,{j})", "=" + _UNIT_TEXT[kind],
               fmt if kind != "partner" else FMT_FACTOR, eq, notes.get(key, ""))
        for j, (key, (label_wrap, label_fwd), kind, fmt, eq, _closed) in enumerate(_RESULTS, 1)
    ], prefix="fit_")
    text_row(book, b, "status", "Data status (built-in)", "fit_status_native", "udf", "note")
    text_row(book, b, "reason", "Why the add-in column is an error",
             'IF(ISERROR(fit_reason),"(add-in not loaded)",fit_reason)', "udf", "note",
             name="fit_reason_shown", height=30)
    b.add("iterative")
    b.cell("iterative", "label").value = ("Built-in #N/A in rows of Eqs 22-24: those fits are "
                                          "iterative (no closed form): add-in only.")
    b.cell("iterative", "label").font = NOTE
    for k in range(NOTE_ROWS):
        key = f"notes{k}"
        b.add(key)
        b.cell(key, "label").value = "Notes of the fit (add-in)" if k == 0 else ""
        # Blank where there are fewer notes (the array's padding); THROW_FIT's own error
        # shows in the results above and in the reason line.
        formula_cell(ws, b.ref(key, "udf"), f'IFERROR(INDEX(fit_notes,{k + 1},1),"")')
        book.name(f"fit_notes_shown_{k + 1}", ws, b.ref(key, "udf"))
        ws.merge_cells(f"{b.ref(key, 'udf')}:{b.ref(key, 'note')}")
        b.cell(key, "udf").alignment = WRAP
        b.cell(key, "udf").font = NOTE
        ws.row_dimensions[b.row(key)].height = 26
    return b


def _data_block(book: Book, ws, top: int, rows, paste_rows: int) -> Block:
    """The paste area: (speed, throw) in, the residual of each test against Eq 13's curve
    (built-in) and the fitted model (add-in) out; outside the print area, whether a cell
    holds TRUE/FALSE or a date."""
    b = Block(ws, top, {"speed": "A", "throw": "B", "index": "C", "index_residual": "D",
                        "model": "E", "model_residual": "F", "model_native": "H",
                        "refused": "J"})
    section(ws, b.add("section"), f"Test data (paste up to {paste_rows} rows) and residuals, "
            "model minus measured")
    b.add("header")
    header_row(ws, b.row("header"), [""] * 6)
    heads = {"speed": '="Speed v ["&speed_unit&"]"', "throw": '="Throw s ["&length_unit&"]"',
             "index": '="Eq 13 throw at f_eq, built-in ["&length_unit&"]"',
             "index_residual": '="Eq 13 residual, built-in ["&length_unit&"]"',
             "model": '="Eq 22 model throw, add-in ["&length_unit&"]"',
             "model_residual": '="Eq 22 residual, add-in ["&length_unit&"]"'}
    for role, text in heads.items():
        b.cell("header", role).value = text
    b.cell("header", "model_native").value = "Eq 22 model, built-in (none: iterative fit)"
    b.cell("header", "model_native").font = NOTE
    b.cell("header", "refused").value = "TRUE/FALSE or date?"
    b.cell("header", "refused").font = NOTE
    ws.row_dimensions[b.row("header")].height = 45
    for i in range(paste_rows):
        key = f"test{i}"
        b.add(key)
        v, s = rows[i] if i < len(rows) else (None, None)
        a, t = b.ref(key, "speed"), b.ref(key, "throw")
        input_cell(ws, a, v, FMT_SPEED)
        input_cell(ws, t, s, FMT_LENGTH)
        blank = f'IF(COUNT({a},{t})<2,"",'
        formula_cell(ws, b.ref(key, "index"), f"{blank}IF(feq_ok,({a}*speed_factor)^2*"
                     "feq_inverse/(2*g_si)/length_factor,NA()))", NATIVE_FILL, FMT_LENGTH)
        formula_cell(ws, b.ref(key, "index_residual"), f"{blank}{b.ref(key, 'index')}-{t})",
                     NATIVE_FILL, FMT_LENGTH)
        formula_cell(ws, b.ref(key, "model"), f"{blank}THROW_DISTANCE({a},{_MODEL_ARGS}))",
                     UDF_FILL, FMT_LENGTH)
        formula_cell(ws, b.ref(key, "model_residual"), f"{blank}{b.ref(key, 'model')}-{t})",
                     UDF_FILL, FMT_LENGTH)
        formula_cell(ws, b.ref(key, "model_native"), f"{blank}NA())", NATIVE_FILL)
        ws[b.ref(key, "refused")] = (f"=IF(OR(ISLOGICAL({a}),ISLOGICAL({t}),{date_like_expr(a)},"
                                     f"{date_like_expr(t)}),1,0)")
    first, last = "test0", f"test{paste_rows - 1}"
    for role, kind in (("speed", "speed"), ("throw", "throw")):
        cell = b.ref(first, role)
        dv = validate(ws, cell, kind="custom", formula1=f"AND({number_ok_expr(cell)},{cell}>=0)",
                      title=f"Test {kind}", message=f"A {kind} >= 0 in the units of the header "
                      "(a number, not a date: a date reads as a count of days); leave both "
                      "cells of a row blank to skip it.")
        dv.add(f"{b.columns[role]}{b.row(first) + 1}:{b.columns[role]}{b.row(last)}")
    for name, role in (("fit_speeds", "speed"), ("fit_throws", "throw"),
                       ("fit_index_throw_native", "index"),
                       ("fit_index_residual_native", "index_residual"),
                       ("fit_model_throw", "model"), ("fit_model_throw_native", "model_native"),
                       ("fit_model_residual", "model_residual"),
                       ("data_refused_cells", "refused")):
        book.name(name, ws, b.span(role, first, last))
    return b


def _fit_row_block(book: Book, ws, top: int) -> Block:
    """THROW_FIT's row, its header and notes (add-in) and their built-in twins, which the
    results above read (below the print area)."""
    b = Block(ws, top, {"label": "A", "first": "B", "second": "C"})
    section(ws, b.add("section"), "THROW_FIT's row and the built-in twin (locked; the results "
            "above read it)")
    last_col = get_column_letter(1 + len(_RESULTS))
    for key, label, formula, name, fill in (
        ("header", "THROW_FIT_HEADER (add-in)", "=THROW_FIT_HEADER(input_collision,input_units)",
         "fit_header", UDF_FILL),
        ("header_native", "  ... built-in labels", None, "fit_header_native", NATIVE_FILL),
        ("row", "THROW_FIT (add-in)", f"=THROW_FIT({_FIT_ARGS})", "fit_row", UDF_FILL),
        ("row_native", "  ... built-in formulas", None, "fit_row_native", NATIVE_FILL),
    ):
        b.add(key)
        b.cell(key, "label").value = label
        span = f"{b.ref(key, 'first')}:{last_col}{b.row(key)}"
        if formula:
            ws[b.ref(key, "first")] = ArrayFormula(span, formula)
            for j in range(len(_RESULTS)):
                ws.cell(b.row(key), 2 + j).fill = fill
                if key == "row":
                    ws.cell(b.row(key), 2 + j).border = BOX
        book.name(name, ws, span)
    for j, expr in enumerate(_header_exprs()):
        formula_cell(ws, f"{get_column_letter(2 + j)}{b.row('header_native')}", expr,
                     NATIVE_FILL)
    for j, (key, *_rest) in enumerate(_RESULTS):
        formula_cell(ws, f"{get_column_letter(2 + j)}{b.row('row_native')}",
                     _NATIVE_ROW.get(key, "NA()"), NATIVE_FILL)
    b.add("notes", height=NOTE_ROWS)
    b.cell("notes", "label").value = "THROW_FIT_NOTES (add-in), first rows"
    first = b.row("notes")
    last = first + NOTE_ROWS - 1
    ws[b.ref("notes", "first")] = ArrayFormula(f"B{first}:B{last}",
                                               f"=THROW_FIT_NOTES({_FIT_ARGS})")
    book.name("fit_notes", ws, f"B{first}:B{last}")
    for row in range(first, last + 1):
        ws[f"B{row}"].fill = UDF_FILL
        formula_cell(ws, f"C{row}", "NA()", NATIVE_FILL)
    book.name("fit_notes_native", ws, f"C{first}:C{last}")
    b.add("reason")
    b.cell("reason", "label").value = "Why THROW_FIT is an error (add-in)"
    formula_cell(ws, b.ref("reason", "first"),
                 f'INDEX(PEDTHROW_REASON("THROW_FIT",{_FIT_ARGS}),1,1)', UDF_FILL)
    book.name("fit_reason", ws, b.ref("reason", "first"))
    formula_cell(ws, b.ref("reason", "second"), "fit_status_native", NATIVE_FILL)
    book.name("fit_reason_native", ws, b.ref("reason", "second"))
    b.gap()
    return b


# the built-in twin of THROW_FIT's row: Eq 13's closed form (#N/A for the iterative fits)
_NATIVE_ROW = {
    "n": "IF(data_ok,COUNT(fit_speeds),NA())",
    "f_eq": "IF(feq_ok,1/feq_inverse,NA())",
    "se_f_eq": "IF(feq_ok,SQRT(feq_q_si/(COUNT(fit_speeds)-1)/(sum_v4_si/(4*g_si^2)))"
               "/feq_inverse^2,NA())",
    "mean_index": "IF(feq_ok,AVERAGE(fit_index_residual_native),NA())",
    "sd_index": "IF(feq_ok,STDEV(fit_index_residual_native),NA())",
}


def _constants_block(book: Book, ws, top: int) -> Block:
    """Constants, unit factors, the checks of the data and the sums of Eq 13's fit (SI)."""
    b = Block(ws, top, {"label": "A", "value": "B", "source": "C"})
    v_si, s_si = "(fit_speeds*speed_factor)", "(fit_throws*length_factor)"
    count_pairs = "SUMPRODUCT(ISNUMBER(fit_speeds)*ISNUMBER(fit_throws))"
    constant_rows(book, b, [
        C("g_si", "Gravity g [m/s^2]", pt.G, source="pedthrow's 9.81 m/s^2 (the paper gives no g)"),
        *unit_constants(),
        collision_constant(),
        C(PROBE, "Format probe (a number in General format)", 0,
          source='CELL("format") of a General cell: tells a date format from General'),
    ])
    constants = [
        ("data_numbers", "Data cells: numbers", "=COUNT(fit_speeds)+COUNT(fit_throws)", ""),
        ("data_filled", "Data cells: filled", "=COUNTA(fit_speeds)+COUNTA(fit_throws)", ""),
        ("data_pairs", "Rows with both numbers", "=" + count_pairs, ""),
        ("data_negative", "Negative values",
         '=COUNTIF(fit_speeds,"<0")+COUNTIF(fit_throws,"<0")', ""),
        ("data_refused", "Cells with TRUE/FALSE or a date", "=SUM(data_refused_cells)", ""),
        ("fit_status_native", "Status of the data (built-in)", "=" + _status_formula(), ""),
        ("data_ok", "Data fit to use?", '=IFERROR(LEFT(fit_status_native,2)="OK",FALSE)', ""),
        ("sum_v4_si", "sum v^4 [m^4/s^4]", f"=SUMPRODUCT({v_si}^4)", "Eq 13 fit"),
        ("sum_v2s_si", "sum v^2 s [m^3/s^2]", f"=SUMPRODUCT({v_si}^2*{s_si})", "Eq 13 fit"),
        ("feq_ok", "Eq 13 fit determined?",
         "=IF(data_ok,AND(sum_v4_si>0,sum_v2s_si>0),FALSE)", "a speed and a throw > 0"),
        ("feq_inverse", "c = 1/f_eq = 2 g sum(v^2 s)/sum(v^4)",
         "=IF(feq_ok,2*g_si*sum_v2s_si/sum_v4_si,NA())", "least squares in throw"),
        ("feq_q_si", "Q of Eq 13's fit [m^2]",
         "=IF(feq_ok,SUMSQ(fit_index_residual_native)*length_factor^2,NA())", ""),
        ("curve_step", "Chart: speed step",
         "=IF(COUNT(fit_speeds)>0,MAX(fit_speeds),0)*1.05/" + str(CURVE_POINTS - 1), ""),
        ("fit_f_p_value", "Fitted f_p (add-in)", f"=INDEX(fit_row,1,{_col('f_p')})", ""),
        ("fit_theta_used", "θ of the fitted model",
         f'=IF(is_wrap,INDEX(fit_row,1,{_col("partner")}),'
         'IF(ISBLANK(input_theta),"",input_theta))', "fitted (wrap) or fixed"),
        ("fit_alpha_used", "α of the fitted model", '=IF(is_wrap,IF(ISBLANK(input_alpha),"",'
         f'input_alpha),INDEX(fit_row,1,{_col("partner")}))', "fixed (wrap) or fitted"),
    ]
    constant_rows(book, b, [C(key, label, value, source=source)
                            for key, label, value, source in constants])
    b.gap()
    return b


def _curve_block(book: Book, ws, top: int) -> Block:
    """The chart's curves: Eq 13 at the fitted f_eq (built-in), the fitted model (add-in)."""
    b = Block(ws, top, {"speed": "A", "index": "B", "model": "C", "model_native": "D"})
    section(ws, b.add("section"), "Fitted curves (chart data)")
    b.add("header")
    header_row(ws, b.row("header"), ["Speed", "Eq 13 at f_eq, built-in", "Eq 22 model, add-in",
                                     "Eq 22 model, built-in"])
    formula_cell(ws, b.ref("header", "speed"), '="Speed ["&speed_unit&"]"')
    for i in range(CURVE_POINTS):
        key = f"point{i}"
        b.add(key)
        speed = b.ref(key, "speed")
        formula_cell(ws, speed, f"{i}*curve_step", fmt=FMT_SPEED)
        formula_cell(ws, b.ref(key, "index"), f"IF(feq_ok,({speed}*speed_factor)^2*feq_inverse"
                     "/(2*g_si)/length_factor,NA())", NATIVE_FILL, FMT_LENGTH)
        formula_cell(ws, b.ref(key, "model"), f"THROW_DISTANCE({speed},{_MODEL_ARGS})",
                     UDF_FILL, FMT_LENGTH)
        formula_cell(ws, b.ref(key, "model_native"), "NA()", NATIVE_FILL)
    first, last = "point0", f"point{CURVE_POINTS - 1}"
    for name, role in (("fit_curve_speed_native", "speed"), ("fit_curve_index_native", "index"),
                       ("fit_curve_model", "model"),
                       ("fit_curve_model_native", "model_native")):
        book.name(name, ws, b.span(role, first, last))
    return b


def _chart(ws, data: Block, curve: Block, units: str) -> ScatterChart:
    system = pt.units.UNIT_SYSTEMS[units]
    chart = scatter_chart("Test data and the fitted curves", f"Impact speed v_c0 [{units}]",
                          f"Throw distance s_p [{system['length']}]", 9.5, 17,
                          line_markers=True)
    first, last = data.row("test0"), data.end - 1
    chart.series.append(points(Reference(ws, min_col=2, min_row=first, max_row=last),
                               Reference(ws, min_col=1, min_row=first, max_row=last),
                               "Test data", 6))
    rows = (curve.row("point0"), curve.end - 1)
    for col, title, colour in ((2, "Eq 13 at the fitted f_eq (built-in)", "548235"),
                               (3, "Eq 22, fitted model (add-in)", "1F4E79")):
        chart.series.append(line(ws, rows, x=1, y=col, title=title, colour=colour))
    return chart


def _col(key: str) -> int:
    """Column (1-based) of ``key`` in THROW_FIT's row."""
    return 1 + [k for k, *_ in _RESULTS].index(key)


_STATUS = [
    ("NOT(ISNUMBER(speed_factor))", "the units system must be m/s, km/h or mph."),
    ("NOT(ISLOGICAL(is_wrap))", "the collision type must be wrap or forward."),
    ("AND(is_wrap,NOT(ISBLANK(input_theta)))", "wrap fits θ: leave its fixed value blank "
     "(as THROW_FIT refuses it)."),
    ("AND(NOT(is_wrap),NOT(ISBLANK(input_alpha)))", "forward projection fits α: leave its "
     "fixed value blank (as THROW_FIT refuses it)."),
    (f"IF(ISBLANK(input_f_p_min),{F_P_BOUNDS[0]!r},input_f_p_min)>="
     f"IF(ISBLANK(input_f_p_max),{F_P_BOUNDS[1]!r},input_f_p_max)",
     "the lower bound of f_p must be below the upper."),
    ("data_filled=0", "no test data: paste (speed, throw) pairs into columns A-B."),
    ("data_refused>0", "a data cell holds TRUE/FALSE or a date where a number belongs (a date "
     "reads as a count of days)."),
    ("data_filled>data_numbers", "a data cell holds text (or an error) where a number belongs."),
    ("COUNT(fit_speeds)<>COUNT(fit_throws)", "a row has a speed or a throw but not both: give "
     "both or neither (blank rows are skipped)."),
    ("data_pairs<>COUNT(fit_speeds)", "a row has a speed or a throw but not both: give both or "
     "neither (blank rows are skipped)."),
    ("data_negative>0", "a speed or throw is negative: both must be >= 0."),
    ("COUNT(fit_speeds)<2", "fewer test points than fitted parameters (2: f_p and θ or α)."),
]


def _status_formula() -> str:
    """Nested IF: the first reason why the data cannot be fitted, or OK. Each condition is
    reached only when the ones before are FALSE (is_wrap is then TRUE or FALSE)."""
    formula = '"OK: "&COUNT(fit_speeds)&" test points"'
    for condition, reason in reversed(_STATUS):
        formula = f'IF({condition},"Not fitted: {reason}",{formula})'
    return formula


ABOUT_ROWS = [
    ("fit_row", "THROW_FIT's 23 figures (a row of Table 2 and Table 3)",
     "Eqs 22 (f_p, θ or α by bounded least squares in throw), 23 (A, B of Eq 17 in speed), "
     "13 (f_eq in throw), 24 (f_p implied by B)"),
    ("fit_n, fit_f_p, ... / _native", "Each figure of the fit, add-in and built-in",
     "built-in: Eq 13's closed form (n, f_eq, its standard error, mean and SD of the "
     "deviations); Eqs 22-24 iterative: add-in only"),
    ("fit_f_eq_native", "Drag index fitted in throw", "Eq 13: f_eq = sum(v^4) / (2 g sum(v^2 "
     "s)), minimizing sum (v^2/(2 g f_eq) - s)^2"),
    ("fit_index_residual_native", "Deviation of each test from Eq 13's curve",
     "Eq 13, model minus measured"),
    ("fit_model_throw / fit_model_residual", "The fitted model at each test's speed",
     "Eqs 1-10 with the fitted parameters (add-in)"),
]


def write(path, **kwargs) -> dict[str, str]:
    """Write the Fitting workbook to ``path``; return its defined names (name -> cells)."""
    return write_template(path, "pedthrow - Fitting", build, ABOUT_ROWS, **kwargs)
