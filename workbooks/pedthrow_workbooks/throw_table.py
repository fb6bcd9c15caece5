"""Template 2, "Throw table": impact speed against throw distance for the wrap and the
forward-projection presets (Eqs 1-10), beside the empirical index of Eq 12, with a chart."""

from __future__ import annotations

import dataclasses

import pedthrow as pt
from openpyxl.chart import ScatterChart
from openpyxl.worksheet.pagebreak import Break

from . import native
from ._book import (
    CONST_FILL,
    FMT_LENGTH,
    FMT_SPEED,
    NATIVE_FILL,
    NOTE,
    UDF_FILL,
    Book,
    constant_rows,
    formula_cell,
    header_row,
    input_cell,
    print_setup,
    protect,
    section,
    title_block,
    validate,
    widths,
)
from ._book import Constant as C
from ._chart import line, scatter_chart
from ._layout import Block
from .about import write_template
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
    number_ok_expr,
    validate_input,
)
from .settings import COLLISIONS, UNITS_TEXT, unit_constants, units_row

SHEET = "Throw table"
ROWS = 19  # 10, 15, ..., 100 km/h by default
CHART_ROWS = 23

_SHORT_LABELS = {"h": "cg height h", "x_L": "Travel x_L"}  # column A is narrower here
_PARAMS = [dataclasses.replace(row, label=_SHORT_LABELS.get(key, row.label))
           for key, row in MODEL_INPUTS.items()]
# Per collision type: (input, used, preset) columns of the parameters block.
_COLUMNS = {"wrap": ("wrap", "wrap_used", "wrap_preset"),
            "forward": ("forward", "forward_used", "forward_preset")}
# The table's columns after the speed: defined name, header, fill.
_TABLE = [
    ("wrap_throw", '="Wrap, add-in ["&length_unit&"]"', UDF_FILL),
    ("wrap_throw_native", '="Wrap, built-in ["&length_unit&"]"', NATIVE_FILL),
    ("forward_throw", '="Forward, add-in ["&length_unit&"]"', UDF_FILL),
    ("forward_throw_native", '="Forward, built-in ["&length_unit&"]"', NATIVE_FILL),
    ("index_throw_evans_smith", '="Eq 12 Evans & Smith, add-in ["&length_unit&"]"', UDF_FILL),
    ("index_throw_evans_smith_native", '="Eq 12 Evans & Smith, built-in ["&length_unit&"]"',
     NATIVE_FILL),
    ("index_throw_happer", '="Eq 12 Happer, add-in ["&length_unit&"]"', UDF_FILL),
    ("index_throw_happer_native", '="Eq 12 Happer, built-in ["&length_unit&"]"', NATIVE_FILL),
]
_V_C0 = InputRow("table_speed", "Impact speed", "speed", FMT_SPEED, "v_c0")


def build(book: Book, *, units: str = "km/h", first: float = 10.0, step: float = 5.0,
          overrides: dict | None = None) -> None:
    """Add the Throw table sheet. ``overrides``: {(collision, key): value in the units
    system's units} for inputs that should not be blank."""
    ws = book.sheet(SHEET)
    top = title_block(
        ws,
        "pedthrow - Throw table: throw distance against impact speed",
        [
            "Yellow cells are inputs; a blank model parameter takes the collision type's preset "
            "(Table 1, Fig 3). Add-in columns need the pedthrow add-in (#NAME? without it).",
            "Built-in columns use built-in functions only; where both show a number they agree.",
        ],
    )
    settings = _settings_block(book, ws, top, units, first, step)
    params = _params_block(book, ws, settings.end + 1, overrides or {})
    table = _table_block(book, ws, params.end + 1)
    print_end = table.end - 1
    _constants_block(book, ws, table.end + 1)
    ws.add_chart(_chart(ws, table, units), table.ref("chart", "speed"))
    widths(ws, {"A": 26, "B": 14, "C": 14, "D": 14, "E": 14, "F": 14, "G": 14, "H": 14,
                "I": 14, "J": 26})
    protect(ws)
    print_setup(ws, f"A1:J{print_end}")
    ws.freeze_panes = "A5"


def _settings_block(book: Book, ws, top: int, units: str, first: float, step: float) -> Block:
    """The units system and the speeds of the table."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "D", "valid": "E"})
    section(ws, b.add("section"), "Settings")
    units_row(book, b, units, UNITS_TEXT)
    for key, label, value, note in (("table_first", "First speed", first, "speed of the first row"),
                                    ("table_step", "Speed step", step, f"{ROWS} rows")):
        b.add(key)
        cell = b.ref(key, "value")
        b.cell(key, "label").value = label
        input_cell(ws, cell, value, FMT_SPEED, note=note)
        b.cell(key, "unit").value = "=speed_unit"
        b.cell(key, "valid").value = note
        book.name(key, ws, cell)
        validate(ws, cell, kind="custom", formula1=f"AND({number_ok_expr(cell)},{cell}>=0)",
                 title=label, message=f"A speed >= 0 (the model's limit is {pt.V_MAX:g} m/s), "
                 "a number, not a date.")
    return b


def _params_block(book: Book, ws, top: int, overrides: dict) -> Block:
    """The model's parameters of each collision type: input, the value used (SI), preset."""
    b = Block(ws, top, {"label": "A", "wrap": "B", "forward": "C", "unit": "D",
                        "wrap_used": "E", "forward_used": "F", "si": "G", "wrap_preset": "H",
                        "forward_preset": "I", "valid": "J"})
    section(ws, b.add("section"), "Model parameters (blank: the preset)")
    header_row(ws, b.add("header"), ["Parameter", "Wrap", "Forward", "Unit", "Wrap used (SI)",
                                     "Forward used (SI)", "SI unit", "Wrap preset",
                                     "Forward preset", "Valid range"])
    for row in _PARAMS:
        b.add(row.key)
        b.cell(row.key, "label").value = row.label
        b.cell(row.key, "unit").value = USER_UNIT[row.kind]
        b.cell(row.key, "si").value = SI_UNIT[row.kind]
        b.cell(row.key, "valid").value = row.valid_text
        for collision in COLLISIONS:
            _param_cells(book, b, row, collision, overrides.get((collision, row.key)))
    return b


def _param_cells(book: Book, b: Block, row: InputRow, collision: str, value) -> None:
    """One parameter of one collision type: its input cell, preset and value used (SI)."""
    ws, key, c = b.ws, row.key, collision
    role_in, role_used, role_preset = _COLUMNS[c]
    cell = b.ref(key, role_in)
    input_cell(ws, cell, value)
    book.name(f"{c}_input_{key}", ws, cell)
    extra = grade_extra(f"{c}_used_phi") if key == "f_p" else None
    validate_input(ws, cell, row, extra)
    as_si = f"IF({number_ok_expr(cell)},{cell}{FACTOR[row.kind]},#VALUE!)"
    preset = pt.PRESETS[c][key]
    preset_cell = b.cell(key, role_preset)
    preset_cell.fill = CONST_FILL
    if key == "mu":
        preset_cell.value = "equals f_p"
        used = f"IF(ISBLANK({cell}),{c}_used_f_p,{as_si})"
    elif isinstance(preset, pt.BilinearXL):
        preset_cell.value = "Fig 3"
        used = f'IF(ISBLANK({cell}),"Fig 3",{as_si})'
    else:
        preset_cell.value = float(preset)
        preset_cell.number_format = SI_FORMAT[row.kind]
        used = f"IF(ISBLANK({cell}),{b.ref(key, role_preset)},{as_si})"
    formula_cell(ws, b.ref(key, role_used), used, fmt=SI_FORMAT[row.kind])
    book.name(f"{c}_used_{key}", ws, b.ref(key, role_used))


def _table_block(book: Book, ws, top: int) -> Block:
    """The table: a speed per row, the throw of each model in both columns; the chart below
    it on a page of its own."""
    b = Block(ws, top, {"speed": "A"} | {key: chr(ord("B") + i)
                                          for i, (key, _, _) in enumerate(_TABLE)})
    section(ws, b.add("section"), "Throw distance against impact speed")
    header_row(ws, b.add("header"), [""] * (1 + len(_TABLE)))
    b.cell("header", "speed").value = '="Impact speed ["&speed_unit&"]"'
    for key, header, _ in _TABLE:
        b.cell("header", key).value = header
    ws.row_dimensions[b.row("header")].height = 45
    params = {c: _params(c) for c in COLLISIONS}
    for i in range(ROWS):
        b.add(f"row{i}")
        speed = b.ref(f"row{i}", "speed")
        formula_cell(ws, speed, f"table_first+{i}*table_step", fmt=FMT_SPEED)
        cells = _row_formulas(speed, params)
        for key, _, fill in _TABLE:
            formula_cell(ws, b.ref(f"row{i}", key), cells[key], fill, FMT_LENGTH)
    for role in b.columns:
        book.name("table_speed" if role == "speed" else role, ws,
                  b.span(role, "row0", f"row{ROWS - 1}"))
    b.add("note")
    b.cell("note", "speed").value = (
        "Eq 12 is fitted to wrap collisions. Both throw columns are Eqs 1-10 on any grade, with "
        "μ, sticking and a body landing backwards on a steep uphill; #NUM! beyond the core's "
        f"speed limit ({pt.V_MAX:g} m/s) and for a throw beyond {pt.domain.LENGTH_MAX:g} m, "
        "#VALUE! where an input is not a number.")
    b.cell("note", "speed").font = NOTE
    ws.row_breaks.append(Break(id=b.row("note")))  # the chart on a page of its own
    b.gap()
    b.add("chart", height=CHART_ROWS)
    return b


def _row_formulas(speed: str, params: dict[str, native.Params]) -> dict[str, str]:
    """The formulas of one row of the table, by column key, at the speed in ``speed``."""
    v_si = _V_C0.si(speed)
    cells = {}
    for c in COLLISIONS:
        args = ",".join(f"{c}_input_{k}"
                        for k in ("theta", "h", "f_p", "alpha", "phi", "x_L", "m_c", "m_p", "mu"))
        cells[f"{c}_throw"] = f'THROW_DISTANCE({speed},"{c}",{args},input_units)'
        throw = native.throw_expr(v_si, params[c])
        cells[f"{c}_throw_native"] = (
            f"IF(AND({c}_domain_ok,{number_ok_expr(speed)},{domain_test(v_si, _V_C0.domain)}),"
            f"IF({native.within_length_expr(throw)},{throw},#NUM!),"
            f"IF({c}_type_ok,#NUM!,#VALUE!))/length_factor")
    for key in ("evans_smith", "happer"):
        cells[f"index_throw_{key}"] = (f'INDEX_THROW({speed},"{key.replace("_", "-")}",'
                                       "input_units)")
        cells[f"index_throw_{key}_native"] = f"c1_{key}*({v_si}+c2_{key})^2/length_factor"
    return cells


def _constants_block(book: Book, ws, top: int) -> Block:
    """Constants of the paper, the units block and the kernel's constants of each collision
    type (locked, below the print area)."""
    b = Block(ws, top, {"label": "A", "value": "B"})
    section(ws, b.add("section"), "Constants and derived values (locked)")
    xl = pt.BILINEAR_WRAP
    constant_rows(book, b, [
        C("g_si", "Gravity g [m/s^2]", pt.G),
        C("fig3_x1", "Fig 3 x1 [m]", xl.x1),
        C("fig3_x2", "Fig 3 x2 [m]", xl.x2),
        C("fig3_v1", "Fig 3 v1 [m/s]", xl.v1),
        C("fig3_v2", "Fig 3 v2 [m/s]", xl.v2),
        C("c1_evans_smith", "Eq 12 c1 Evans & Smith [s^2/m]", "=1/3.58^2"),
        C("c2_evans_smith", "Eq 12 c2 Evans & Smith [m/s]",
          pt.INDEX_COEFFICIENTS["evans-smith"][1]),
        C("c1_happer", "Eq 12 c1 Happer et al. [s^2/m]", "=1/3.53^2"),
        C("c2_happer", "Eq 12 c2 Happer et al. [m/s]", pt.INDEX_COEFFICIENTS["happer"][1]),
        *unit_constants(),
        C(PROBE, "Format probe (a number in General format)", 0),
    ])
    for c in COLLISIONS:
        constant_rows(book, b, _collision_constants(c))
    return b


def _collision_constants(c: str) -> list[C]:
    """x_L, the kernel's constants and the input checks of collision type ``c``."""
    used = ",".join(f"{c}_xl_const" if row.key == "x_L" else f"{c}_used_{row.key}"
                    for row in _PARAMS)
    domain = ",".join(domain_test(f"{c}_xl_const" if row.key == "x_L" else f"{c}_used_{row.key}",
                                  row.domain) for row in _PARAMS)
    return [
        C(f"{c}_xl_fig3", f"{c}: x_L from Fig 3?",
          f"=AND(ISBLANK({c}_input_x_L),{'TRUE' if c == 'wrap' else 'FALSE'})"),
        C(f"{c}_xl_const", f"{c}: constant x_L [m]", f"=IF({c}_xl_fig3,0,{c}_used_x_L)"),
        C(f"{c}_launch_ratio", f"{c}: α m_c/(m_c+m_p), Eqs 2-3",
          "=" + native.launch_ratio_expr(_params(c))),
        C(f"{c}_sin_theta", f"{c}: sin θ", f"=SIN(RADIANS({c}_used_theta))"),
        C(f"{c}_cos_theta", f"{c}: cos θ", f"=COS(RADIANS({c}_used_theta))"),
        C(f"{c}_sin_phi", f"{c}: sin φ", f"=SIN(RADIANS({c}_used_phi))"),
        C(f"{c}_cos_phi", f"{c}: cos φ", f"=COS(RADIANS({c}_used_phi))"),
        C(f"{c}_type_ok", f"{c}: every parameter a number?",
          "=AND(" + ",".join(f"OR(ISBLANK({c}_input_{row.key}),"
                             f"{number_ok_expr(f'{c}_input_{row.key}')})" for row in _PARAMS)
          + ")"),
        C(f"{c}_domain_ok", f"{c}: inside the model's domain?",
          f"=IFERROR(AND({c}_type_ok,COUNT({used})={len(_PARAMS)},{domain},"
          f"{native.grade_ok_expr(f'{c}_used_f_p', f'{c}_used_phi')},"
          f"{native.mass_ratio_ok_expr(f'{c}_used_m_c', f'{c}_used_m_p')}),FALSE)"),
    ]


def _chart(ws, table: Block, units: str) -> ScatterChart:
    length = pt.units.UNIT_SYSTEMS[units]["length"]
    chart = scatter_chart("Throw distance against impact speed", f"Impact speed v_c0 [{units}]",
                          f"Throw distance s_p [{length}]", 11, 20)
    rows = (table.row("row0"), table.row(f"row{ROWS - 1}"))
    for col, title, dash, color in ((3, "Wrap (adult), Eqs 1-10", None, "1F4E79"),
                                    (5, "Forward projection (child), Eqs 1-10", None, "C55A11"),
                                    (7, "Eq 12, Evans & Smith", "dash", "7F7F7F"),
                                    (9, "Eq 12, Happer et al.", "sysDot", "7F7F7F")):
        chart.series.append(line(ws, rows, x=1, y=col, title=title, colour=color, dash=dash))
    return chart


def _params(c: str) -> native.Params:
    return native.Params(
        theta=f"{c}_used_theta", phi=f"{c}_used_phi", h=f"{c}_used_h", f_p=f"{c}_used_f_p",
        mu=f"{c}_used_mu", alpha=f"{c}_used_alpha", m_c=f"{c}_used_m_c", m_p=f"{c}_used_m_p",
        g="g_si", fig3=f"{c}_xl_fig3", x_l=f"{c}_xl_const", x1="fig3_x1", x2="fig3_x2",
        v1="fig3_v1", v2="fig3_v2", k=f"{c}_launch_ratio", sin_theta=f"{c}_sin_theta",
        cos_theta=f"{c}_cos_theta", sin_phi=f"{c}_sin_phi", cos_phi=f"{c}_cos_phi",
    )


ABOUT_ROWS = [
    ("table_speed", "Impact speed of each row", "input: first speed + n × step"),
    ("wrap_throw / wrap_throw_native", "Throw, adult wrap collision", "Eqs 1-10, Fig 3 x_L"),
    ("forward_throw / forward_throw_native", "Throw, child forward projection", "Eqs 1-10"),
    ("index_throw_evans_smith / _native", "Throw of the empirical index", "Eq 12, Evans & Smith"),
    ("index_throw_happer / _native", "Throw of the empirical index", "Eq 12, Happer et al."),
]


def write(path, **kwargs) -> dict[str, str]:
    """Write the Throw table workbook to ``path``; return its defined names (name -> cells)."""
    return write_template(path, "pedthrow - Throw table", build, ABOUT_ROWS, **kwargs)
