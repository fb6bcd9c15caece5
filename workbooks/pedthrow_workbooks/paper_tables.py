"""Template 3, "Paper tables": Table 1's defaults and Table 2's rows with A and B recomputed
(Eqs 15, 16, 18) next to the published values, so a reader sees the reproduction."""

from __future__ import annotations

import pedthrow as pt

from ._book import (
    BOLD,
    CONST_FILL,
    FMT_ANGLE,
    FMT_COEFF,
    NATIVE_FILL,
    NOTE,
    UDF_FILL,
    WRAP,
    Book,
    constant_rows,
    formula_cell,
    header_row,
    note_rows,
    print_setup,
    protect,
    section,
    title_block,
    widths,
)
from ._book import Constant as C
from ._layout import Block
from .about import write_template

SHEET = "Paper tables"

_TABLE_1 = [
    ("α", "velocity ratio", "1.0", "alpha", "-"),
    ("θ", "launch angle", "0° (forward projection)", "theta", "deg"),
    ("φ", "road grade angle", "0°", "phi", "deg"),
    ("μ", "pedestrian-ground impact impulse ratio", "f_p", "mu", "-"),
    ("a_2", "deceleration of vehicle", "0.5", None, "g"),
    ("f_p", "pedestrian-ground drag factor", "0.7 ≤ f_p ≤ 0.8", "f_p", "-"),
    ("h", "pedestrian cg height at launch", "1 m (adult), 0.4 m (child, forward projection)",
     "h", "m"),
    ("m_c", "mass of vehicle", "1125 kg", "m_c", "kg"),
    ("m_p", "mass of pedestrian", "65 kg (adult) and 30 kg (child)", "m_p", "kg"),
    ("x_L", "pedestrian displacement from primary to secondary vehicle impacts",
     "0 m (forward projection), Fig 3 (wrap)", "x_L", "m"),
]

_TABLE_1_NOTES = {
    "theta": "wrap: 5.9° is the paper's average fitted launch angle of the "
    "adult/reconstruction rows of Table 2 only (the dummy wrap rows average 7.3° without "
    "Stcherbatcheff and Wood); Table 1 gives θ only for forward projection",
    "f_p": "0.74: Hill's data corrected for the ground impact (Eq 21), inside Table 1's range",
    "mu": "μ = f_p",
    "x_L": "Fig 3 (missing): read as 0.5 m to 5 m/s, linear to 1.5 m at 20 m/s (not confirmed)",
    None: "a deceleration in g (docs/model.md, 'a_2 is a deceleration in g'); used by Eq 11 "
    "only",
}


_TABLE_2_COLUMNS = {
    "source": "A", "conditions": "B", "f_eq": "C", "f_p": "D", "theta": "E", "alpha": "F",
    "h": "G", "m_c": "H", "m_p": "I", "A": "J", "A_udf": "K", "A_native": "L",
    "A_deviation": "M", "B": "N", "fph_udf": "O", "fph_native": "P", "x_L_implied": "Q",
    "alpha_implied": "R",
}
_TABLE_2_NOTES = [
    "Wrap rows: the recomputed A matches the printed one to ±0.01 (the print's two "
    "decimals plus θ's one decimal).",
    "Forward rows: α is printed rounded to one decimal; the printed A corresponds to α of "
    "about 1.34, 1.21 and 1.23 (last column), so A differs by up to 3 % (docs/model.md, "
    "'Table 2: the forward rows and the rounding of alpha').",
    "Forward rows: x_L = 0 (Table 1), so B = f_p h = 0.32 m exactly, as printed.",
    "Wrap rows: the implied mean x_L lies inside Fig 3's 0.5-1.5 m.",
    "f_eq (Eq 13) is a fit to each data set's points, which the paper does not list: it is "
    "shown as printed.",
]


def build(book: Book) -> None:
    ws = book.sheet(SHEET)
    top = title_block(
        ws,
        "pedthrow - Paper tables: Table 1 defaults and Table 2 reproduced",
        [
            "Table 2's A recomputed from each row's f_p, θ, α and h with Table 1's masses "
            "(Eqs 15 and 18), beside the printed value; add-in and built-in columns agree.",
            "B = x_L + f_p h (Eq 16) contains a mean x_L over each data set that the paper does "
            "not give: the sheet shows f_p h and the x_L that the printed B implies.",
        ],
    )
    table_1 = _table_1_block(ws, top)
    table_2 = _table_2_block(book, ws, table_1.end + 1)
    constants = Block(ws, table_2.end + 1, {"label": "A", "value": "B"})
    constant_rows(book, constants, [C("g_si", "g [m/s^2]", pt.G)])
    constants.cell("g_si", "label").font = BOLD
    widths(ws, {"A": 14, "B": 30, "C": 24, "D": 11, "E": 11, "F": 8, "G": 10, "H": 9, "I": 9}
           | {col: 12 for col in "JKLMNOPQR"})
    protect(ws)
    print_setup(ws, f"A1:R{table_2.end}")


def _table_1_block(ws, top: int) -> Block:
    """Table 1 as printed, beside the presets of the two collision types."""
    b = Block(ws, top, {"symbol": "A", "label": "B", "printed": "C", "wrap": "D",
                        "forward": "E", "unit": "F", "note": "G"})
    section(ws, b.add("section"), "Table 1. Default values of model parameters")
    header_row(ws, b.add("header"), ["Symbol", "Parameter", "As printed", "Wrap preset",
                                     "Forward preset", "Unit", "Note"])
    for symbol, label, printed, key, unit in _TABLE_1:
        row = key or "a_2"
        b.add(row)
        for role, text in (("symbol", symbol), ("label", label), ("printed", printed),
                           ("unit", unit)):
            b.cell(row, role).value = text
        b.cell(row, "label").alignment = b.cell(row, "printed").alignment = WRAP
        for collision in ("wrap", "forward"):
            if key is None:
                value = pt.TABLE_1["a_2"]
            elif key == "mu":
                value = "equals f_p"
            else:
                value = pt.PRESETS[collision][key]
                value = "Fig 3" if isinstance(value, pt.BilinearXL) else float(value)
            b.cell(row, collision).value = value
            b.cell(row, collision).fill = CONST_FILL
        b.cell(row, "note").value = _TABLE_1_NOTES.get(key, "")
        b.cell(row, "note").font = NOTE
    return b


def _table_2_block(book: Book, ws, top: int) -> Block:
    """Table 2's rows as printed, A and f_p h recomputed (add-in and built-in), the x_L and
    α the printed values imply; the notes."""
    b = Block(ws, top, _TABLE_2_COLUMNS)
    section(ws, b.add("section"), "Table 2 (printed without a caption): the fitted parameters "
            "and A, B of each data set")
    header_row(ws, b.add("header"), [
        "Source", "Conditions", "f_eq", "f_p", "θ [deg]", "α", "h [m]", "m_c [kg]", "m_p [kg]",
        "A printed [sqrt(m)/s]", "A add-in [sqrt(m)/s]", "A built-in [sqrt(m)/s]",
        "A built-in − printed", "B printed [m]", "f_p h add-in [m]", "f_p h built-in [m]",
        "x_L implied = B − f_p h [m]", "α that gives the printed A",
    ])
    ws.row_dimensions[b.row("header")].height = 45
    for i, row in enumerate(pt.TABLE_2):
        _table_2_row(b, f"row{i}", row)
    first, last = "row0", f"row{len(pt.TABLE_2) - 1}"
    for name, role in (("table2_A", "A_udf"), ("table2_A_native", "A_native"),
                       ("table2_fph", "fph_udf"), ("table2_fph_native", "fph_native"),
                       ("table2_A_printed", "A"), ("table2_B_printed", "B"),
                       ("table2_x_L_implied_native", "x_L_implied"),
                       ("table2_alpha_implied_native", "alpha_implied"),
                       ("table2_A_deviation_native", "A_deviation")):
        book.name(name, ws, b.span(role, first, last))
    b.gap()
    note_rows(b, "note", "source", _TABLE_2_NOTES)
    return b


def _table_2_row(b: Block, key: str, row) -> None:
    """One data set of Table 2: its printed values and the recomputed A and f_p h."""
    ws = b.ws
    b.add(key)
    p = row.parameters()
    printed = [("source", row.source, "General"), ("conditions", row.conditions, "General"),
               ("f_eq", row.f_eq, "0.00"), ("f_p", row.f_p, "0.0"),
               ("theta", row.theta, FMT_ANGLE), ("alpha", row.alpha, "0.0"),
               ("h", row.h, "0.0"), ("m_c", p["m_c"], "0"), ("m_p", p["m_p"], "0"),
               ("A", row.A, FMT_COEFF)]
    for role, value, fmt in printed:
        cell = b.cell(key, role)
        cell.value = value
        cell.number_format = fmt
        cell.fill = CONST_FILL
    c = {role: b.ref(key, role) for role in b.columns}
    collision = f'"{row.collision}"'
    a_p = (f"SQRT(2*{c['f_p']}*g_si/({c['f_p']}^2*SIN(RADIANS({c['theta']}))^2+{c['f_p']}"
           f"*SIN(2*RADIANS({c['theta']}))+COS(RADIANS({c['theta']}))^2))")
    masses = f"({c['m_c']}+{c['m_p']})"
    formula_cell(ws, c["A_udf"], f"RECON_A({collision},{c['theta']},{c['h']},{c['f_p']},"
                 f'{c["alpha"]},{c["m_c"]},{c["m_p"]},"m/s")', UDF_FILL, "0.000")
    formula_cell(ws, c["A_native"], f"{a_p}*{masses}/({c['alpha']}*{c['m_c']})", NATIVE_FILL,
                 "0.000")
    formula_cell(ws, c["A_deviation"], f"{c['A_native']}-{c['A']}", None, "+0.000;-0.000;0.000")
    b.cell(key, "B").value = row.B
    b.cell(key, "B").number_format = FMT_COEFF
    b.cell(key, "B").fill = CONST_FILL
    formula_cell(ws, c["fph_udf"], f'RECON_B({collision},{c["h"]},{c["f_p"]},0,0,"m/s")',
                 UDF_FILL, "0.000")
    formula_cell(ws, c["fph_native"], f"{c['f_p']}*{c['h']}", NATIVE_FILL, "0.000")
    formula_cell(ws, c["x_L_implied"], f"{c['B']}-{c['fph_native']}", None, "0.00")
    formula_cell(ws, c["alpha_implied"], f"{a_p}*{masses}/({c['A']}*{c['m_c']})", None,
                 "0.00")


ABOUT_ROWS = [
    ("table2_A / table2_A_native", "A recomputed for each Table 2 row", "Eqs 15, 18"),
    ("table2_fph / table2_fph_native", "f_p h, the part of B the row determines", "Eq 16"),
    ("table2_x_L_implied_native", "x_L implied by the printed B", "Eq 16"),
    ("table2_alpha_implied_native", "α that reproduces the printed A", "Eqs 15, 18"),
]


def write(path) -> dict[str, str]:
    """Write the Paper tables workbook to ``path``; return its defined names (name -> cells)."""
    return write_template(path, "pedthrow - Paper tables", build, ABOUT_ROWS)
