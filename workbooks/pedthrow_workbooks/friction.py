"""Template 4, "Friction": Hill's uncorrected drag factor (Eq 19) and the drag corrected for
the ground impact (Eq 21) for a list of release speeds and slide distances."""

from __future__ import annotations

import pedthrow as pt

from ._book import (
    BOLD,
    FMT_FACTOR,
    FMT_LENGTH,
    FMT_SPEED,
    NATIVE_FILL,
    UDF_FILL,
    Book,
    constant_rows,
    formula_cell,
    header_row,
    input_cell,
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
from .inputs import InputRow, domain_test, validate_input
from .settings import unit_constants, units_row

SHEET = "Friction"
ROWS = 12
# Illustrative release speeds [m/s]; their slides are Eq 20 with f_p = 0.74, h = 0.1 m,
# theta = 0 (Hill's set-up), rounded to 1 cm: Eq 21 then gives back about 0.74 while Eq 19
# gives more, which is the paper's point.
EXAMPLE_SPEEDS = (8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0)
EXAMPLE_F_P = 0.74
EXAMPLE_H = 0.1


def example_rows(units: str) -> list[tuple[float, float]]:
    """(release speed, slide) in the units system's units, rounded to two decimals."""
    system = pt.units.UNIT_SYSTEMS[units]
    rows = []
    for v in EXAMPLE_SPEEDS:
        s = pt.slide_distance(v, f_p=EXAMPLE_F_P, h=EXAMPLE_H)
        rows.append((round(pt.from_si(v, system["speed"]), 2),
                     round(pt.from_si(s, system["length"]), 2)))
    return rows


_SLIDE = pt.Domain("s", "length", 0.0, pt.domain.LENGTH_MAX, True, False,
                   f"a finite slide distance > 0 m and <= {pt.domain.LENGTH_MAX:g} m", "m")
"""The slide's domain as ``pedthrow.hill_drag`` and ``hill_fp`` check it, up to the core's
longest length (:data:`pedthrow.domain.LENGTH_MAX`; the core's table of domains has no entry
for a slide)."""
_INPUTS = {
    "speed": InputRow("release_speed", "Release speed v_p0", "speed", FMT_SPEED, "v_c0",
                      blank="the row is skipped"),
    "slide": InputRow("slide", "Slide s", "length", FMT_LENGTH, _SLIDE,
                      blank="the row is skipped"),
    "height": InputRow("height", "Release height h", "length", FMT_LENGTH, "h", required=True),
}
_COLUMNS = {"speed": "A", "slide": "B", "eq19": "C", "eq19_native": "D", "eq21": "E",
            "eq21_native": "F"}


def build(book: Book, *, units: str = "m/s", rows: list[tuple[float, float]] | None = None,
          height: float | None = None) -> None:
    ws = book.sheet(SHEET)
    rows = example_rows(units) if rows is None else rows
    if height is None:
        height = round(pt.from_si(EXAMPLE_H, pt.units.UNIT_SYSTEMS[units]["length"]), 4)
    top = title_block(
        ws,
        "pedthrow - Friction: pedestrian drag factor from sliding tests",
        [
            "Enter each test's horizontal release speed and slide from first ground contact to "
            "rest.",
            "Hill's Eq 19 ignores the impact with the ground; Eq 21 corrects for it.",
            f"Example rows: illustrative (slides from Eq 20, f_p = {EXAMPLE_F_P}, "
            f"h = {EXAMPLE_H} m, to 1 cm); replace them with your tests.",
        ],
    )
    settings = _settings_block(book, ws, top, units, height)
    tests = _tests_block(book, ws, settings.end + 1, rows)
    b = Block(ws, tests.end + 1, {"label": "A", "value": "B"})
    constant_rows(book, b, [C("g_si", "g [m/s^2]", pt.G), *unit_constants(("speed", "length")),
                            C("height_si", "Release height [m]", "=input_height*length_factor")])
    widths(ws, [36, 16, 18, 18, 18, 18])
    protect(ws)
    print_setup(ws, f"A1:F{tests.end}", landscape=False)


def _settings_block(book: Book, ws, top: int, units: str, height: float) -> Block:
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "C"})
    section(ws, b.add("section"), "Settings")
    units_row(book, b, units, "m/s (m, kg), km/h (m, kg) or mph (ft, lb).")
    b.add("height")
    cell = b.ref("height", "value")
    b.cell("height", "label").value = "Release height h (above the road)"
    input_cell(ws, cell, height, FMT_LENGTH,
               note="Default 0.1 m: Hill's dummy was held about 0.1 m above the road (the "
                    "paper), a release height, not a stated cg height. Give your test's. "
                    "Eq 21.")
    formula_cell(ws, b.ref("height", "unit"), "length_unit")
    book.name("input_height", ws, cell)
    validate_input(ws, cell, _INPUTS["height"])
    return b


def _tests_block(book: Book, ws, top: int, rows) -> Block:
    """One row per test: speed and slide in, Eqs 19 and 21 out (add-in and built-in), their
    means; the notes on the equations."""
    b = Block(ws, top, _COLUMNS)
    section(ws, b.add("section"), "Drag factor of each test")
    header_row(ws, b.add("header"), [
        '="Release speed v_p0 ["&speed_unit&"]"', '="Slide s ["&length_unit&"]"',
        "f_p, Eq 19, add-in [-]", "f_p, Eq 19, built-in [-]",
        "f_p, Eq 21, add-in [-]", "f_p, Eq 21, built-in [-]",
    ])
    ws.row_dimensions[b.row("header")].height = 32
    for i in range(ROWS):
        _test_row(b, f"test{i}", rows[i] if i < len(rows) else (None, None))
    first, last = "test0", f"test{ROWS - 1}"
    for role in _COLUMNS:
        name = {"speed": "release_speed", "slide": "slide"}.get(role, f"drag_{role}")
        book.name(name, ws, b.span(role, first, last))
    b.add("mean")
    b.cell("mean", "speed").value = "Mean of the tests"
    b.cell("mean", "speed").font = BOLD
    for role in ("eq19", "eq19_native", "eq21", "eq21_native"):
        fill = NATIVE_FILL if role.endswith("native") else UDF_FILL
        formula_cell(ws, b.ref("mean", role), f"AVERAGE({b.span(role, first, last)})", fill,
                     FMT_FACTOR)
        book.name(f"mean_drag_{role}", ws, b.ref("mean", role))
    b.gap()
    note_rows(b, "note", "speed", (
        "Eq 19: f_p = v_p0^2 / (2 g s). Eq 21 (θ = 0): the drag that reproduces s by Eqs 8-10 "
        "with μ = f_p, evaluated as v^2 / (X + sqrt(X^2 - 2 g h v^2)), X = g s + v sqrt(2 g h),",
        "which is Eq 21 as printed with the square root rationalized (no cancellation). "
        "Hill's tests: Eq 19 gave 0.80 on average, Eq 21 0.74 (the paper).",
    ))
    return b


def _test_row(b: Block, key: str, values: tuple) -> None:
    """One test: its speed and slide (inputs) and the drag factors of Eqs 19 and 21."""
    ws = b.ws
    b.add(key)
    a, s = b.ref(key, "speed"), b.ref(key, "slide")
    for role, value in zip(("speed", "slide"), values, strict=True):
        row = _INPUTS[role]
        input_cell(ws, b.ref(key, role), value, row.fmt)
        validate_input(ws, b.ref(key, role), row)
    blank = f'IF(COUNT({a},{s})<2,"",'
    v_si, s_si, h_si = _INPUTS["speed"].si(a), _INPUTS["slide"].si(s), "height_si"
    inside = (f"AND({domain_test(v_si, 'v_c0')},{domain_test(s_si, _SLIDE)},"
              f"{domain_test(h_si, 'h')})")
    x = f"(g_si*{s_si}+{v_si}*SQRT(2*g_si*{h_si}))"
    cells = {
        "eq19": f"{blank}HILL_DRAG({a},{s},input_units))",
        "eq19_native": f"{blank}IF(NOT({inside}),NA(),{v_si}^2/(2*g_si*{s_si})))",
        "eq21": f"{blank}HILL_FP({a},{s},input_height,input_units))",
        "eq21_native": (f"{blank}IF(NOT({inside}),NA(),"
                        f"{v_si}^2/({x}+SQRT({x}^2-2*g_si*{h_si}*{v_si}^2))))"),
    }
    for role, formula in cells.items():
        fill = NATIVE_FILL if role.endswith("native") else UDF_FILL
        formula_cell(ws, b.ref(key, role), formula, fill, FMT_FACTOR)


ABOUT_ROWS = [
    ("drag_eq19 / drag_eq19_native", "Hill's drag factor, uncorrected", "Eq 19"),
    ("drag_eq21 / drag_eq21_native", "Drag factor corrected for the ground impact", "Eq 21"),
    ("mean_drag_eq19 / _native, mean_drag_eq21 / _native", "Means over the tests",
     "Eqs 19, 21"),
]


def write(path, **kwargs) -> dict[str, str]:
    """Write the Friction workbook to ``path``; return its defined names (name -> cells)."""
    return write_template(path, "pedthrow - Friction", build, ABOUT_ROWS, **kwargs)
