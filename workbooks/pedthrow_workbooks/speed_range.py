"""The speed range of the Reconstruction template: the add-in's Monte Carlo SPEED_RANGE, and
the same range in built-in formulas on a stored design.

The built-in range works on the **Draws** sheet: :data:`DRAWS` rows of a Latin hypercube of
standard uniforms (``pedthrow.uncertainty.latin_hypercube(DRAWS, DESIGN_NAMES, seed)``,
written as plain numbers, one column per input); formulas turn each row into the case's
parameter values from the spreads typed on the Reconstruction sheet (the inverse CDF:
``NORM.S.INV`` for a normal, the truncated normal's of
:func:`~pedthrow_workbooks.native.truncated_normal_quantile_expr`, a uniform's line), solve
each row with the solver of :mod:`pedthrow_workbooks.solver`, and the range is ``PERCENTILE``
of the speed column. ``pedthrow.uncertainty.speed_range_on_design`` computes the same from
the same design, so the two can be compared exactly; the add-in's random SPEED_RANGE is the
reference both are compared with. A spread is checked as the core checks it (the same
domains, the same automatic truncation of a normal with at most 0.1 % outside); a draw
outside the model's domain, or one the solver does not converge on, refuses the whole range
with the count in the status line, as the core refuses the sample.
"""

from __future__ import annotations

import math

import pedthrow as pt
from openpyxl.chart import BarChart, Reference
from openpyxl.utils import get_column_letter
from openpyxl.worksheet.formula import ArrayFormula
from pedthrow import uncertainty

from . import native, solver
from ._book import (
    BOLD,
    BOX,
    FMT_SPEED,
    NATIVE_FILL,
    NOTE,
    UDF_FILL,
    Book,
    formula_cell,
    header_row,
    input_cell,
    note_rows,
    print_setup,
    protect,
    section,
    text_row,
    validate,
)
from ._layout import Block, column_letter
from .inputs import date_like_expr, domain_test, literal, number_ok_expr

__all__ = ["DRAWS", "DESIGN_SEED", "DESIGN_NAMES", "BINS", "range_block", "draws_sheet",
           "histogram_table", "histogram_chart", "spread_cells"]

DRAWS = 2000
"""Rows of the stored design (built-in range)."""
DESIGN_SEED = 1
"""Seed of the stored design (``latin_hypercube``)."""
DESIGN_NAMES = uncertainty.DESIGN_NAMES
"""The design's columns, in order: the throw (s_p) and the model parameters but g."""
BINS = 20
"""Bars of the histogram of the draws' speeds."""
INTERVAL_Z = 1.96
"""The sampling interval of a percentile: order statistics Np -+ 1.96 sqrt(Np(1 - p)), 95 %
for independent draws."""

DRAWS_SHEET = "Draws"
DRAW_HELPERS = True
"""|v_pRy|, t_R and v_pRx of each step in cells of their own on the Draws sheet too: more
cells, but shorter formulas and less work in all (measured here for the 2,000-row template:
LibreOffice 5.0 s of CPU instead of 6.2 s, openpyxl's reading 11-13 s instead of 22 s)."""
KINDS = ("N", "TN", "U")
_SPREAD_NOTE = (
    "Spread for the range, in the units of column D of the inputs: kind N (mean, sd), TN "
    "(mean, sd, low, high: a normal bounded to [low, high]; a blank bound is unbounded) or U "
    "(low, high). Blank kind: fixed at the case's value. A blank mean is the case's value. A "
    "normal with at most 0.1 % of its mass outside the parameter's domain is truncated to "
    "it; more, or bounds outside it, is refused: give TN.")
_SETTINGS_NOTES = {
    "samples": "The add-in's Monte Carlo draws, 1,000 to 1,000,000 (random, from the seed). "
    "The built-in range uses the stored design of the Draws sheet instead.",
    "seed": "Seed of the add-in's random draws, a whole number >= 0. Fixed, so the sheet "
    "shows the same range on every recalculation; change it to see the sampling error.",
    "preset": "'fig6': the paper's Monte Carlo setting of Fig 6 (Schneider's data), f_p ~ "
    "N(0.80, 0.20) and θ ~ N(4.21, 0.80) deg, for whichever of f_p and θ has neither a "
    "spread nor a value. Blank: no preset.",
    "low": "Percentile of the low speed, >= 0 and < 50 (default 5).",
    "high": "Percentile of the high speed, > 50 and <= 100 (default 95).",
}
# The add-in's SPEED_RANGE argument order after (throw, collision).
_RANGE_ORDER = ("theta", "h", "f_p", "alpha", "phi", "x_L", "m_c", "m_p", "mu")
_KIND = {"s_p": "length", "theta": "deg", "phi": "deg", "h": "length", "f_p": "-",
         "mu": "-", "alpha": "-", "x_L": "length", "m_c": "mass", "m_p": "mass"}
_FACTOR = {"length": "length_factor", "mass": "mass_factor", "deg": "1", "-": "1"}
_INPUT_KEY = {"s_p": "throw"}  # the Reconstruction sheet's key of each design name
BIG = "1E+300"  # an unbounded end of a truncated normal, in the clipping


def _input_key(name: str) -> str:
    return _INPUT_KEY.get(name, name)


def spread_cells(text: str | None) -> tuple[str | None, list[float | None]]:
    """The kind and (mean, sd, low, high) cells of a spread given as text ("N(0.8, 0.2)")."""
    if text is None:
        return None, [None] * 4
    d = pt.parse_distribution(text)
    if isinstance(d, pt.Normal):
        return "N", [d.mean, d.sd, None, None]
    if isinstance(d, pt.TruncatedNormal):
        return "TN", [d.mean, d.sd, None if math.isinf(d.low) else d.low,
                      None if math.isinf(d.high) else d.high]
    if isinstance(d, pt.Uniform):
        return "U", [None, None, d.low, d.high]
    raise ValueError(f"a spread must be N, TN or U, not a fixed value ({text!r})")


def _number_text(cell: str) -> str:
    """A number as text with a decimal point whatever the spreadsheet's locale (the core
    reads "0.8", not "0,8")."""
    return f'SUBSTITUTE({cell}&"",",",".")'


# -- the block of the Reconstruction sheet ---------------------------------------------------
class RangeBlock(Block):
    chart_anchor: str


def range_block(book: Book, ws, top: int, case, *, labels: dict[str, str]) -> RangeBlock:
    """Spreads and settings in, the add-in's range and the built-in range out, the sampling
    interval, the status line and the histogram's place."""
    spreads = dict(case.spreads)
    unknown = set(spreads) - {"throw", *_RANGE_ORDER}
    if unknown:
        raise ValueError(f"spreads given for unknown parameters: {sorted(unknown)}")
    b = RangeBlock(ws, top, {"label": "A", "kind": "B", "mean": "C", "sd": "D", "low": "E",
                             "high": "F", "text": "G", "note": "H"})
    section(ws, b.add("section"), "Speed range: add-in (Monte Carlo) and built-in (stored "
            "design, Draws sheet)")
    b.add("intro")
    b.cell("intro", "label").value = (
        "Each draw is solved with the exact inverse of Eqs 1-10. The add-in draws at random "
        "(samples, seed); the built-in range solves the stored Latin hypercube design of the "
        "Draws sheet with the same solver as the case.")
    b.cell("intro", "label").font = NOTE
    b.add("header")
    header_row(ws, b.row("header"), ["Parameter", "Spread kind", "Mean", "SD", "Low", "High",
                                     "Passed to the add-in", "Note"])
    for name in DESIGN_NAMES:
        _spread_row(book, b, name, labels[_input_key(name)], spreads.get(_input_key(name)))
    _settings_rows(book, b, case)
    b.gap()
    b.add("results_header")
    header_row(ws, b.row("results_header"), ["Result", "", "", "", "", "", "Equation",
                                             "Note"])
    for role, text in (("kind", '="low "&input_low_percentile&" % ["&speed_unit&"]"'),
                       ("mean", '="median ["&speed_unit&"]"'),
                       ("sd", '="high "&input_high_percentile&" % ["&speed_unit&"]"')):
        formula_cell(ws, b.ref("results_header", role), text)
    ws.row_dimensions[b.row("results_header")].height = 30
    _result_rows(book, b, case)
    b.gap()
    b.chart_anchor = f"A{b.end}"
    b.add("chart", height=18)
    return b


def _spread_row(book: Book, b: Block, name: str, label: str, text: str | None) -> None:
    ws, key = b.ws, _input_key(name)
    b.add(name)
    b.cell(name, "label").value = label
    kind, numbers = spread_cells(text)
    input_cell(ws, b.ref(name, "kind"), kind, note=_SPREAD_NOTE)
    book.name(f"spread_kind_{name}", ws, b.ref(name, "kind"))
    validate(ws, b.ref(name, "kind"), kind="list", formula1='"' + ",".join(KINDS) + '"',
             title=f"Spread of {key}", message="N (mean, sd), TN (mean, sd, low, high) or "
             "U (low, high); blank: fixed at the case's value.")
    for role, value in zip(("mean", "sd", "low", "high"), numbers, strict=True):
        cell = b.ref(name, role)
        input_cell(ws, cell, value)
        book.name(f"spread_{role}_{name}", ws, cell)
        validate(ws, cell, kind="custom", formula1=f"AND(ISNUMBER({cell}),NOT(ISLOGICAL({cell})),"
                 f"NOT({date_like_expr(cell)}))", title=f"{role} of {key}'s spread",
                 message="A number in the units of the input (a date reads as a count of "
                 "days); blank: see the note of the kind.")
    # The text SPEED_RANGE reads: the kind and its numbers, or the input (blank: the preset).
    mean = (f"IF(ISBLANK({b.ref(name, 'mean')}),{_case_value_user(key)},"
            f"{b.ref(name, 'mean')})")
    parts = {
        "N": [mean, b.ref(name, "sd")],
        "TN": [mean, b.ref(name, "sd"), b.ref(name, "low"), b.ref(name, "high")],
        "U": [b.ref(name, "low"), b.ref(name, "high")],
    }
    kind_ref = f"UPPER(TRIM({b.ref(name, 'kind')}))"
    text_expr = '""'
    for k in reversed(KINDS):
        args = []
        for i, part in enumerate(parts[k]):
            if k == "TN" and i >= 2:
                inf = '"-inf"' if i == 2 else '"inf"'
                args.append(f"IF(ISBLANK({part}),{inf},{_number_text(part)})")
            else:
                args.append(_number_text(part))
        joined = '&", "&'.join(args)
        text_expr = f'IF({kind_ref}="{k}","{k}("&{joined}&")",{text_expr})'
    fixed = ("input_throw" if key == "throw" else
             f'IF(ISBLANK(input_{key}),"",input_{key})')
    formula_cell(ws, b.ref(name, "text"),
                 f"IF(ISBLANK({b.ref(name, 'kind')}),{fixed},{text_expr})")
    book.name(f"range_{key}", ws, b.ref(name, "text"))
    note = {"s_p": "Blank: the measured throw exactly", "mu": "Blank and no value: follows "
            "f_p draw by draw (Table 1: μ = f_p)"}.get(name, "Blank: the case's value")
    b.cell(name, "note").value = note
    b.cell(name, "note").font = NOTE


def _case_value_user(key: str) -> str:
    """The case's value of input ``key`` in the sheet's units (the typed value, else the
    preset converted)."""
    if key == "throw":
        return "input_throw"
    factor = _FACTOR[_KIND[key]]
    return f"IF(ISBLANK(input_{key}),used_{key}/{factor},input_{key})"


def _settings_rows(book: Book, b: Block, case) -> None:
    ws = b.ws
    settings = [
        ("samples", "Monte Carlo samples (add-in)", case.samples, "0",
         "AND(ISNUMBER(X),X=INT(X),X>=1000,X<=1000000)", "1,000 to 1,000,000, whole"),
        ("seed", "Random seed (add-in)", case.seed, "0", "AND(ISNUMBER(X),X=INT(X),X>=0)",
         "a whole number >= 0"),
        ("low_percentile", "Low percentile", case.percentiles[0], "0.0",
         "AND(ISNUMBER(X),X>=0,X<50)", ">= 0 and < 50"),
        ("high_percentile", "High percentile", case.percentiles[1], "0.0",
         "AND(ISNUMBER(X),X>50,X<=100)", "> 50 and <= 100"),
    ]
    notes = {"samples": "samples", "seed": "seed", "low_percentile": "low",
             "high_percentile": "high"}
    for key, label, value, fmt, test, text in settings:
        b.add(key)
        b.cell(key, "label").value = label
        cell = b.ref(key, "kind")
        input_cell(ws, cell, value, fmt, note=_SETTINGS_NOTES[notes[key]])
        book.name(f"input_{key}", ws, cell)
        validate(ws, cell, kind="custom", formula1=test.replace("X", cell), title=label,
                 message=f"{label}: {text}.")
        b.cell(key, "note").value = text
        b.cell(key, "note").font = NOTE
    b.add("preset")
    b.cell("preset", "label").value = "Spread preset"
    input_cell(ws, b.ref("preset", "kind"), case.spread_preset, note=_SETTINGS_NOTES["preset"])
    book.name("input_spread_preset", ws, b.ref("preset", "kind"))
    validate(ws, b.ref("preset", "kind"), kind="list",
             formula1='"' + ",".join(pt.SPREAD_PRESETS) + '"', title="Spread preset",
             message="fig6 (the paper's Fig 6 spreads) or blank.")
    b.cell("preset", "note").value = ("Fig 6 preset 'fig6': f_p ~ N(0.80, 0.20), θ ~ N(4.21, "
                                      "0.80) deg")
    b.cell("preset", "note").font = NOTE


def _result_rows(book: Book, b: Block, case) -> None:
    ws, nm = b.ws, book.name
    cols = ("kind", "mean", "sd")
    args = ",".join(["range_throw", "input_collision", *(f"range_{k}" for k in _RANGE_ORDER),
                     "input_units", "input_samples", "input_seed", "input_spread_preset",
                     "input_low_percentile", "input_high_percentile"])
    b.add("udf")
    b.cell("udf", "label").value = "Impact speed range v_c0, add-in (UDF)"
    first, last = b.ref("udf", "kind"), b.ref("udf", "sd")
    ws[first] = ArrayFormula(f"{first}:{last}", f"=SPEED_RANGE({args})")
    for role in cols:
        cell = b.cell("udf", role)
        cell.fill, cell.border, cell.number_format = UDF_FILL, BOX, FMT_SPEED
    nm("impact_speed_range", ws, f"{first}:{last}")
    b.cell("udf", "text").value = "Eqs 1-10"
    b.cell("udf", "note").value = "Random draws; #NUM!/#VALUE!: a spread is refused"
    b.cell("udf", "note").font = NOTE

    b.add("native")
    b.cell("native", "label").value = "  ... built-in, stored design (Draws sheet)"
    for role, level in zip(cols, ("input_low_percentile", "50", "input_high_percentile"),
                           strict=True):
        formula_cell(ws, b.ref("native", role),
                     f"IF(range_native_ok,PERCENTILE(draw_speeds,{level}/100),#NUM!)",
                     NATIVE_FILL, FMT_SPEED)
    nm("impact_speed_range_native", ws, f"{b.ref('native', 'kind')}:{b.ref('native', 'sd')}")
    b.cell("native", "text").value = "Eqs 1-10"
    formula_cell(ws, b.ref("native", "note"),
                 '=design_draws&" stored draws (Latin hypercube, seed "&design_seed&")"')
    b.cell("native", "note").font = NOTE
    for key, label, which in (("interval_low", "  ... 95 % sampling interval, from", "low"),
                              ("interval_high", "  ... to", "high")):
        b.add(key)
        b.cell(key, "label").value = label
        for role, level in zip(cols, ("input_low_percentile", "50", "input_high_percentile"),
                               strict=True):
            formula_cell(ws, b.ref(key, role), _interval_expr(level, which), NATIVE_FILL,
                         FMT_SPEED)
        nm(f"impact_speed_range_{key}", ws, f"{b.ref(key, 'kind')}:{b.ref(key, 'sd')}")
    b.cell("interval_low", "note").value = "Ranks N p -+ 1.96 sqrt(N p (1 - p)): 95 % for"
    b.cell("interval_high", "note").value = "independent draws; the design's error is smaller"
    for key in ("interval_low", "interval_high"):
        b.cell(key, "note").font = NOTE
    text_row(book, b, "status", "Built-in range: status", _status_formula(), "kind", "note",
             name="range_native_status", height=45)
    note_rows(b, "advice", "label", (
        "Compare the median with the vehicle speed at the case's values (Results) and the range "
        "with the rows f_p = 0.70 / 0.80; quote the range with its spreads and the number of "
        "draws.",
        'Why an add-in cell is an error: =PEDTHROW_REASON("SPEED_RANGE", the same arguments).',
    ))


def _interval_expr(level: str, which: str) -> str:
    p = f"({level}/100)"
    n = "COUNT(draw_speeds)"  # the draws with a speed
    spread = f"{INTERVAL_Z}*SQRT({n}*{p}*(1-{p}))"
    if which == "low":
        rank = f"MAX(1,INT({n}*{p}-{spread}))"
    else:
        rank = f"MIN({n},INT({n}*{p}+{spread})+1)"
    return f"IF(range_native_ok,SMALL(draw_speeds,{rank}),#NUM!)"


def _status_formula() -> str:
    reasons = [
        ("NOT(ISNUMBER(speed_factor))", '"the units system must be m/s, km/h or mph."'),
        ("NOT(ISLOGICAL(is_wrap))", '"the collision type must be wrap or forward."'),
        ("NOT(AND(ISNUMBER(input_low_percentile),ISNUMBER(input_high_percentile)))",
         '"the percentiles must be numbers."'),
        ("OR(input_low_percentile<0,input_low_percentile>=50,input_high_percentile<=50,"
         "input_high_percentile>100)", '"the percentiles must be 0 <= low < 50 < high <= 100."'),
        ("range_input_refused<>\"\"", 'range_input_refused&"."'),
        ("range_spread_refused<>\"\"", 'range_spread_refused&"."'),
        ("range_rows_refused>0",
         'range_rows_refused&" of "&design_draws&" draws leave the model\'s domain ("&'
         'COUNTIF(draw_codes,1)&" a parameter outside its range, "&COUNTIF(draw_codes,2)&'
         f'" tan|φ| > {native.GRADE_LIMIT} f_p, "&COUNTIF(draw_codes,8)&" m_p > m_c, "&'
         'COUNTIF(draw_codes,6)&" one throw from several speeds, "&'
         'COUNTIF(draw_codes,3)&" a throw below the draw\'s minimum throw, "&COUNTIF('
         'draw_codes,4)&" beyond its throw at the speed limit): narrow or truncate the spreads."'),
        ("COUNTIF(draw_codes,5)>0",
         f'COUNTIF(draw_codes,5)&" draws did not converge in {solver.NEWTON_STEPS} Newton '
         'steps: no range is given."'),
        ("range_ill_conditioned>range_ill_allowed",
         'range_ill_conditioned&" of "&design_draws&" draws have a speed the throw does not '
         f"determine (dv/ds_p above {pt.CONDITIONING_LIMIT:g} m/s per m), more than the "
         f'{float(native.ILL_CONDITIONED_LIMIT):g} of them left out of a range: narrow the '
         'spreads."'),
        ("COUNT(draw_speeds)=0", '"no draw has a speed."'),
    ]
    ok = ('"Built-in: "&design_draws&" draws of the stored Latin hypercube design (seed "&'
          'design_seed&"), each solved exactly"&IF(range_ill_conditioned>0,", "&'
          'range_ill_conditioned&" of them left out (the throw does not determine their '
          f'speed: dv/ds_p above {pt.CONDITIONING_LIMIT:g} m/s per m)","")&"; the add-in\'s '
          'random range above is the reference, within sampling error."')
    formula = ok
    for condition, reason in reversed(reasons):
        formula = f'IF({condition},"Built-in range #NUM!: "&{reason},{formula})'
    return f'IFERROR({formula},"Built-in range: an input or constant is an error value.")'


# -- the Draws sheet -------------------------------------------------------------------------
_DERIVED = (
    # key, label; one cell per parameter (its value column), SI units
    ("kind", "Spread kind (fig6 preset applied)"),
    ("mean", "Mean [SI]"),
    ("sd", "SD [SI]"),
    ("low", "Low [SI] (blank: unbounded)"),
    ("high", "High [SI] (blank: unbounded)"),
    ("mass", "Normal: probability outside the domain"),
    ("check", "Refused because"),
    ("sampled", "Kind sampled (N truncated to the domain: TN)"),
    ("s_low", "Sampled low (-1E+300: unbounded)"),
    ("s_high", "Sampled high (1E+300: unbounded)"),
    ("reflect", "TN: lower tail by reflection (a >= 0)?"),
    ("q0", "TN: Phi(a), or Phi(-b) reflected"),
    ("q1", "TN: Phi(b), or Phi(-a) reflected"),
    ("z_low", "TN: clip low, standard units"),
    ("z_high", "TN: clip high, standard units"),
    ("fixed", "Fixed value [SI] (no spread)"),
)
_KERNEL = ("k", "sin_theta", "cos_theta", "g_sin_phi", "g_cos_phi", "two_gh_cos_phi",
           "two_g_forward", "two_g_backward")
_ROW_TAIL = ("domain", "min_throw", "max_throw", "at_floor")
_RESULT = ("code", "speed", "bin", "root_slope")


class DrawsLayout:
    """Columns of the Draws sheet: the design, the values, the kernel constants, the
    solver's steps side by side, the verdict and speed of each row."""

    def __init__(self, first_row: int, n: int):
        self.first = first_row
        self.last = first_row + n - 1
        self.col: dict[str, str] = {"draw": "A"}
        offset = 1
        for group in (tuple(f"u_{n}" for n in DESIGN_NAMES), tuple(DESIGN_NAMES), _KERNEL,
                      _ROW_TAIL):
            for key in group:
                self.col[key] = get_column_letter(offset + 1)
                offset += 1
        self.iteration_base = offset + 1
        offset += len(self.quantities(0)) * solver.NEWTON_STEPS + len(
            self.quantities(solver.NEWTON_STEPS))
        for key in _RESULT:
            self.col[key] = get_column_letter(offset + 1)
            offset += 1

    @staticmethod
    def quantities(k: int) -> tuple[str, ...]:
        """The cells of step ``k`` (the last step is evaluated, not stepped from)."""
        helpers = solver.HELPERS if DRAW_HELPERS else ()
        last = k == solver.NEWTON_STEPS
        return helpers + (solver.FINAL_QUANTITIES if last else solver.STEP_QUANTITIES)

    def step(self, quantity: str, k: int) -> str:
        """The column of ``quantity`` at step ``k``."""
        width = len(self.quantities(0))
        return get_column_letter(self.iteration_base + k * width
                                 + self.quantities(k).index(quantity))

    def ref(self, key: str, row: int | None = None) -> str:
        return f"{self.col[key]}{self.first if row is None else row}"

    def span(self, key: str) -> str:
        return f"{self.col[key]}{self.first}:{self.col[key]}{self.last}"


def draws_sheet(book: Book, case) -> None:
    """The Draws sheet: the stored design and one solved row per draw."""
    n, seed = case.draws, case.design_seed
    ws = book.sheet(DRAWS_SHEET)
    ws["A1"] = "pedthrow - Draws: the stored design of the built-in speed range"
    ws["A1"].font = BOLD
    ws["A2"] = (f"{n} rows of a Latin hypercube of standard uniforms (columns u_*), written by "
                f"pedthrow.uncertainty.latin_hypercube({n}, DESIGN_NAMES, seed={seed}); each "
                "row turned into parameter values by the spreads of the Reconstruction sheet "
                "and solved exactly. pedthrow.uncertainty.speed_range_on_design gives the "
                "same speeds.")
    ws["A2"].font = NOTE
    derived_top = 4
    header = derived_top + len(_DERIVED) + 1
    layout = DrawsLayout(header + 1, n)
    _verdict_row(book, ws, 3, n, seed)
    derived = _derived_table(book, ws, derived_top, layout)
    if derived.end != header:
        raise RuntimeError("the derived table and the draws' header overlap")
    _draw_header(ws, header, layout)
    design = uncertainty.latin_hypercube(n, DESIGN_NAMES, seed)
    bulk = book.bulk_columns(ws, layout.first, layout.last)
    bulk.value_column(ws, "A", range(1, n + 1))
    for name in DESIGN_NAMES:
        bulk.value_column(ws, layout.col["u_" + name], design[name])
    _draw_formulas(ws, layout, derived, bulk)
    book.name("draw_speeds", ws, layout.span("speed"))
    book.name("draw_codes", ws, layout.span("code"))
    book.name("draw_bins", ws, layout.span("bin"))
    for name in DESIGN_NAMES:
        book.name(f"design_u_{name}", ws, layout.span(f"u_{name}"))
        book.name(f"draw_{name}", ws, layout.span(name))
    ws.freeze_panes = f"B{layout.first}"
    ws.column_dimensions["A"].width = 44
    protect(ws)
    print_setup(ws, f"A1:{layout.col['m_p']}{header + 5}")


def _spread_domain(name: str):
    return uncertainty.PARAMETER_DOMAINS[name]


def _derived_table(book: Book, ws, top: int, layout: DrawsLayout) -> Block:
    """One column per parameter: its spread read from the Reconstruction sheet and checked
    as the core checks it, and the constants of its inverse CDF; the first spread refused."""
    b = Block(ws, top, {"label": "A", "first": "B"} | {n: layout.col[n] for n in DESIGN_NAMES})
    for key, label in _DERIVED:
        b.add(key)
        b.cell(key, "label").value = label
        b.cell(key, "label").font = NOTE
    for name in DESIGN_NAMES:
        ref = {key: f"{layout.col[name]}${b.row(key)}" for key, _ in _DERIVED}
        for key, formula in _derived_formulas(name, ref).items():
            b.cell(key, name).value = "=" + formula
        for key, _ in _DERIVED:
            book.name(f"spread_{key}_si_{name}", ws, b.ref(key, name))
        book.name(f"spread_check_{name}", ws, b.ref("check", name))
    formula = '""'
    for name in reversed(DESIGN_NAMES):
        cell = b.ref("check", name)
        formula = f'IF({cell}<>"",{cell},{formula})'
    b.add("refused")
    b.cell("refused", "label").value = "First spread refused"
    b.cell("refused", "first").value = "=" + formula
    book.name("range_spread_refused", ws, b.ref("refused", "first"))
    return b


def _derived_formulas(name: str, ref: dict[str, str]) -> dict[str, str]:
    key = _input_key(name)
    dom = _spread_domain(name)
    factor = _FACTOR[_KIND[name]]
    kind_cell = f"spread_kind_{name}"
    fig6 = uncertainty.SPREAD_PRESETS["fig6"].get(name)
    kind = f'IF(ISBLANK({kind_cell}),"",UPPER(TRIM({kind_cell})))'
    fig6_used = None
    if fig6 is not None:
        fig6_used = (f'AND(ISBLANK({kind_cell}),ISBLANK(input_{key}),'
                     f'IFERROR(LOWER(TRIM(input_spread_preset))="fig6",FALSE))')
        kind = f'IF({fig6_used},"N",{kind})'
    case_si = "used_throw" if name == "s_p" else ("IF(xl_fig3,\"Fig 3\",xl_const)"
                                                  if name == "x_L" else f"used_{key}")
    mean = (f"IF(ISBLANK(spread_mean_{name}),{case_si},"
            f"IF({number_ok_expr(f'spread_mean_{name}')},spread_mean_{name}*{factor},#VALUE!))")
    sd = (f"IF(ISBLANK(spread_sd_{name}),\"\",IF({number_ok_expr(f'spread_sd_{name}')},"
          f"spread_sd_{name}*{factor},#VALUE!))")
    bound = {r: (f"IF(ISBLANK(spread_{r}_{name}),\"\",IF({number_ok_expr(f'spread_{r}_{name}')},"
                 f"spread_{r}_{name}*{factor},#VALUE!))") for r in ("low", "high")}
    if fig6_used is not None:
        mean = f"IF({fig6_used},{literal(fig6.mean)},{mean})"
        sd = f"IF({fig6_used},{literal(fig6.sd)},{sd})"
    k, m, s, lo, hi = ref["kind"], ref["mean"], ref["sd"], ref["low"], ref["high"]
    out = {"kind": kind, "mean": f'IF({k}="","",{mean})', "sd": f'IF({k}="","",{sd})',
           "low": f'IF(OR({k}="TN",{k}="U"),{bound["low"]},"")',
           "high": f'IF(OR({k}="TN",{k}="U"),{bound["high"]},"")'}
    dl, dh = dom.low, dom.high
    below = f"_xlfn.NORM.S.DIST(({literal(dl)}-{m})/{s},TRUE)" if math.isfinite(dl) else "0"
    above = f"_xlfn.NORM.S.DIST(({m}-{literal(dh)})/{s},TRUE)" if math.isfinite(dh) else "0"
    out["mass"] = f'IF({k}<>"N",0,IF({s}=0,0,{below}+{above}))'
    out["check"] = (f'IFERROR({_check_formula(name, ref, dom)},'
                    f'"{name}: a spread cell is not a number")')
    sampled = ref["sampled"]
    out["sampled"] = f'IF({k}="","",IF({k}="N",IF({ref["mass"]}>0,"TN","N"),{k}))'
    # the bounds the sample follows: the domain's for a truncated normal
    dom_low = literal(dl) if math.isfinite(dl) else f"0-{BIG}"
    dom_high = literal(dh) if math.isfinite(dh) else BIG
    out["s_low"] = (f'IF({k}="N",{dom_low},IF({lo}="",0-{BIG},{lo}))')
    out["s_high"] = (f'IF({k}="N",{dom_high},IF({hi}="",{BIG},{hi}))')
    sl, sh = ref["s_low"], ref["s_high"]
    a = f"IF({sl}<=0-{BIG},0-{BIG},({sl}-{m})/{s})"
    b = f"IF({sh}>={BIG},{BIG},({sh}-{m})/{s})"
    phi_a = f"IF({sl}<=0-{BIG},0,_xlfn.NORM.S.DIST({a},TRUE))"
    phi_b = f"IF({sh}>={BIG},1,_xlfn.NORM.S.DIST({b},TRUE))"
    phi_neg_a = f"IF({sl}<=0-{BIG},1,_xlfn.NORM.S.DIST(0-{a},TRUE))"
    phi_neg_b = f"IF({sh}>={BIG},0,_xlfn.NORM.S.DIST(0-{b},TRUE))"
    tn = f'AND({sampled}="TN",{s}>0)'
    out["reflect"] = f"IF({tn},{a}>=0,FALSE)"
    r = ref["reflect"]
    out["q0"] = f"IF({tn},IF({r},{phi_neg_b},{phi_a}),0)"
    out["q1"] = f"IF({tn},IF({r},{phi_neg_a},{phi_b}),1)"
    out["z_low"] = f"IF({tn},IF({r},0-{b},{a}),0)"
    out["z_high"] = f"IF({tn},IF({r},0-{a},{b}),0)"
    out["fixed"] = case_si if name != "mu" else 'IF(ISBLANK(input_mu),"f_p",used_mu)'
    return out


def _check_formula(name: str, ref: dict[str, str], dom) -> str:
    """The reason ``_sampling._check_distribution`` (and the distributions' own checks)
    would refuse the spread, or ""."""
    k, m, s, lo, hi = ref["kind"], ref["mean"], ref["sd"], ref["low"], ref["high"]
    text = dom.text.replace('"', '""')
    dl, dh = dom.low, dom.high

    def inside(x: str) -> str:  # the mean in the domain: dom.low < x < dom.high, or = low
        tests = []
        if math.isfinite(dl):
            tests.append(f"{x}>{literal(dl)}" if dom.low_open else f"{x}>={literal(dl)}")
        if math.isfinite(dh):
            tests.append(f"{x}<{literal(dh)}" if dom.high_open else f"{x}<={literal(dh)}")
        return "AND(" + ",".join(tests) + ")" if tests else "TRUE"

    reach_low = f'OR({lo}="",{lo}<{literal(dl)})' if math.isfinite(dl) else "FALSE"
    reach_low_u = f"{lo}<{literal(dl)}" if math.isfinite(dl) else "FALSE"
    reach_high = f'OR({hi}="",{hi}>{literal(dh)})' if math.isfinite(dh) else "FALSE"
    reach_high_u = f"{hi}>{literal(dh)}" if math.isfinite(dh) else "FALSE"
    edge = []
    if dom.low_open and math.isfinite(dl):
        edge.append(f"{lo}={literal(dl)}")
    if dom.high_open and math.isfinite(dh):
        edge.append(f"{lo}={literal(dh)}")
    degenerate = f"AND({lo}={hi},OR({','.join(edge)}))" if edge else "FALSE"
    normal = (
        f'IF(NOT(ISNUMBER({m})),"{name}: the spread has no mean (x_L of Fig 3 has no single '
        f'value: give the mean)",IF(NOT(ISNUMBER({s})),"{name}: N needs an SD",IF({s}<0,'
        f'"{name}: the SD must be >= 0",IF({ref["mass"]}>{uncertainty.AUTO_TRUNCATION_LIMIT!r},'
        f'"{name} ~ N("&{m}&", "&{s}&") puts "&ROUND({ref["mass"]},4)&" of its probability '
        f"outside {name}'s domain ({text}), more than the "
        f'{uncertainty.AUTO_TRUNCATION_LIMIT:g} truncated automatically: give TN with bounds",'
        f'IF(NOT({inside(m)}),"{name}: the mean must lie in {name}\'s domain ({text})","")))))')
    truncated = (
        f'IF(NOT(ISNUMBER({m})),"{name}: the spread has no mean (x_L of Fig 3 has no single '
        f'value: give the mean)",IF(NOT(ISNUMBER({s})),"{name}: TN needs an SD",IF({s}<0,'
        f'"{name}: the SD must be >= 0",IF(AND({lo}<>"",{hi}<>""),IF({lo}>={hi},"{name}: TN '
        f'needs low < high",""),"")&IF(AND(OR({lo}="",{m}>={lo}),OR({hi}="",{m}<={hi})),'
        f'IF(OR({reach_low},{reach_high}),"{name}: the bounds of TN reach outside {name}\'s '
        f'domain ({text}): keep them within it",""),"{name}: the mean of TN must lie in '
        f'[low, high]"))))')
    uniform = (
        f'IF(OR({lo}="",{hi}=""),"{name}: U needs low and high",IF({lo}>{hi},"{name}: U needs '
        f'low <= high",IF(OR({reach_low_u},{reach_high_u}),"{name}: the bounds of U reach '
        f'outside {name}\'s domain ({text}): keep them within it",IF({degenerate},"{name}: U '
        f'is fixed on the edge of {name}\'s domain ({text})",""))))')
    unknown = f'"{name}: the spread kind must be N, TN or U"'
    return (f'IF({k}="","",IF({k}="N",{normal},IF({k}="TN",{truncated},IF({k}="U",{uniform},'
            f'{unknown}))))')


def _draw_header(ws, row: int, layout: DrawsLayout) -> None:
    labels = {"draw": "Draw"}
    labels |= {f"u_{n}": f"u {n}" for n in DESIGN_NAMES}
    labels |= {n: f"{n} [SI]" for n in DESIGN_NAMES}
    labels |= {k: k for k in _KERNEL + _ROW_TAIL}
    labels |= {"code": "verdict (0 solved)", "speed": "speed [sheet unit]",
               "bin": "histogram bin", "root_slope": "ds_p/dv at the root [s]"}
    for key, text in labels.items():
        ws[f"{layout.col[key]}{row}"] = text
    for k in range(solver.NEWTON_STEPS + 1):
        for q in layout.quantities(k):
            ws[f"{layout.step(q, k)}{row}"] = f"{q} {k}"
    for cell in ws[row]:
        if cell.value is not None:
            cell.font = BOLD


def _row_params(layout: DrawsLayout, row: int) -> native.Params:
    c = {key: f"{layout.col[key]}{row}" for key in layout.col}
    return native.Params(
        theta=c["theta"], phi=c["phi"], h=c["h"], f_p=c["f_p"], mu=c["mu"], alpha=c["alpha"],
        m_c=c["m_c"], m_p=c["m_p"], g="g_si", fig3="draw_xl_fig3", x_l=c["x_L"],
        x1="fig3_x1", x2="fig3_x2", v1="fig3_v1", v2="fig3_v2", k=c["k"],
        sin_theta=c["sin_theta"], cos_theta=c["cos_theta"],
        g_sin_phi=c["g_sin_phi"], g_cos_phi=c["g_cos_phi"],
        two_gh_cos_phi=c["two_gh_cos_phi"], two_g_forward=c["two_g_forward"],
        two_g_backward=c["two_g_backward"],
    )


def _draw_formulas(ws, layout: DrawsLayout, derived: Block, bulk) -> None:
    """Every formula column of the draw rows, written as shared formulas from the first row."""
    row = layout.first
    p = _row_params(layout, row)
    c = {key: f"{layout.col[key]}{row}" for key in layout.col}
    formulas: dict[str, str] = {}
    sp, cp = f"SIN(RADIANS({p.phi}))", f"COS(RADIANS({p.phi}))"
    for name in DESIGN_NAMES:
        col = layout.col[name]
        d = {key: f"{col}${derived.row(key)}" for key, _ in _DERIVED}
        u = c[f"u_{name}"]
        tn = native.truncated_normal_quantile_expr(
            u, mean=d["mean"], sd=d["sd"], low=d["s_low"], high=d["s_high"],
            reflect=d["reflect"], q0=d["q0"], q1=d["q1"], z_low=d["z_low"], z_high=d["z_high"])
        fixed = d["fixed"] if name != "mu" else f'IF({d["fixed"]}="f_p",{c["f_p"]},{d["fixed"]})'
        if name == "x_L":
            fixed = f'IF(draw_xl_fig3,0,{d["fixed"]})'
        formulas[name] = (
            f'IF({d["kind"]}="",{fixed},IF({d["sampled"]}="N",{d["mean"]}+{d["sd"]}*'
            f'_xlfn.NORM.S.INV({u}),IF({d["sampled"]}="TN",IF({d["sd"]}=0,{d["mean"]},{tn}),'
            f'IF({d["sampled"]}="U",{d["low"]}+({d["high"]}-{d["low"]})*{u},#NUM!))))')
    formulas |= {
        "k": native.launch_ratio_expr(p.with_(k=None)),
        "sin_theta": f"SIN(RADIANS({p.theta}))", "cos_theta": f"COS(RADIANS({p.theta}))",
        "g_sin_phi": f"g_si*{sp}", "g_cos_phi": f"g_si*{cp}",
        "two_gh_cos_phi": f"2*g_si*{p.h}*{cp}",
        "two_g_forward": f"2*g_si*({p.f_p}*{cp}+{sp})",
        "two_g_backward": f"2*g_si*({p.f_p}*{cp}-{sp})",
    }
    single = [domain_test(c[n], n) for n in ("theta", "phi", "h", "f_p", "mu", "alpha",
                                               "m_c", "m_p")]
    single.append(f"OR(draw_xl_fig3,{domain_test(c['x_L'], 'x_L')})")
    grade = native.grade_ok_expr(p.f_p, p.phi)
    masses = native.mass_ratio_ok_expr(p.m_c, p.m_p)
    # 0 inside, 1 a parameter outside its range, 2 tan|phi| > 0.99 f_p (pedthrow.GRADE_RULE),
    # 8 m_p > m_c (pedthrow.domain.MASS_RATIO_RULE), 6 one throw from several speeds
    # (pedthrow.throw_determines_speed)
    determined = native.speed_determined_expr(p.with_(sin_phi=sp, cos_phi=cp))
    formulas["domain"] = (f"IFERROR(IF(AND(ISNUMBER({c['s_p']}),{','.join(single)}),"
                          f"IF({grade},IF({masses},IF({determined},0,6),8),2),1),1)")
    formulas["min_throw"] = native.throw_expr("0", p)
    formulas["max_throw"] = native.throw_expr(native.V_MAX, p)
    formulas["at_floor"] = (f"IFERROR(ABS({c['s_p']}-{c['min_throw']})<="
                            f"{native.AT_FLOOR_TOLERANCE}*MAX(ABS({c['min_throw']}),1),FALSE)")

    def step_ref(quantity: str, k: int) -> str:
        return f"{layout.step(quantity, k)}{row}"

    steps = solver.solver_formulas(step_ref, p, c["s_p"], helpers=DRAW_HELPERS)
    converged = solver.converged_formula(step_ref, c["s_p"])
    # 7: the throw does not determine the draw's speed (dv_c0/ds_p above the core's limit at
    # the root): no speed, left out of the range up to ILL_CONDITIONED_LIMIT of the draws
    conditioned = f"IF({native.conditioned_expr(c['root_slope'])},0,7)"
    formulas["code"] = (
        f"IF(NOT(range_spreads_ok),9,IFERROR(IF({c['domain']}>0,{c['domain']},"
        f"IF({c['at_floor']},{conditioned},IF({c['s_p']}<{c['min_throw']},3,IF({c['s_p']}>"
        f"{c['max_throw']},4,IF({converged},{conditioned},5))))),5))")
    last_v = step_ref("v", solver.NEWTON_STEPS)
    formulas["root_slope"] = (f"IF({c['at_floor']},{native.throw_slope_expr('0', p)},"
                              f"{step_ref('slope', solver.NEWTON_STEPS)})")
    formulas["speed"] = (f"IF({c['code']}=0,IF({c['at_floor']},0,{last_v})/speed_factor,"
                         f'IF({c["code"]}=7,"",#NUM!))')
    formulas["bin"] = (f"IFERROR(IF(histogram_width>0,MIN(INT(({c['speed']}-histogram_low)/"
                       f"histogram_width),{BINS - 1}),0),\"\")")
    for key, formula in formulas.items():
        bulk.shared_column(ws, layout.col[key], formula)
    for (quantity, k), formula in steps.items():
        bulk.shared_column(ws, layout.step(quantity, k), formula)


def _verdict_row(book: Book, ws, row: int, n: int, seed: int) -> Block:
    """The design's size and seed, and the verdicts of the range as a whole, in one row."""
    verdicts = [
        ("draw_xl_fig3", "x_L of Fig 3 in every draw?", "=AND(xl_fig3,ISBLANK(spread_kind_x_L))"),
        ("range_spreads_ok", "Spreads accepted?", '=range_spread_refused=""'),
        ("range_rows_refused", "Draws refused",
         '=COUNTIF(draw_codes,">0")-COUNTIF(draw_codes,5)-COUNTIF(draw_codes,9)'
         "-COUNTIF(draw_codes,7)"),
        ("range_input_refused", "Input refused",
         '=IF(NOT(ISNUMBER(speed_factor)),"units",' + _first_check() + ")"),
        ("range_native_ok", "Range solved?",
         '=AND(range_input_refused="",range_spreads_ok,COUNTIF(draw_codes,"<>0")='
         "range_ill_conditioned,range_ill_conditioned<=range_ill_allowed,COUNT(draw_speeds)>0,"
         "input_low_percentile>=0,input_low_percentile<50,input_high_percentile>50,"
         "input_high_percentile<=100)"),
        # draws whose speed the throw does not determine: left out, up to the core's share
        ("range_ill_conditioned", "Draws without a speed (dv/ds_p)",
         "=COUNTIF(draw_codes,7)"),
        ("range_ill_allowed", "... at most",
         f"=INT({native.ILL_CONDITIONED_LIMIT}*design_draws)"),
    ]
    columns = {"design_draws_label": "A", "design_draws": "B", "design_seed_label": "C",
               "design_seed": "D"}
    for k, (name, _, _) in enumerate(verdicts):
        columns |= {f"{name}_label": column_letter("F", 3 * k), name: column_letter("H", 3 * k)}
    b = Block(ws, row, columns)
    b.add("verdicts")
    for name, label, value in [("design_draws", "Draws", n), ("design_seed", "Seed", seed),
                               *verdicts]:
        b.cell("verdicts", f"{name}_label").value = label
        b.cell("verdicts", name).value = value
        book.name(name, ws, b.ref("verdicts", name))
    return b


def _first_check() -> str:
    formula = '""'
    for key in reversed(("throw", *(n for n in DESIGN_NAMES if n != "s_p"))):
        formula = f'IF(check_{key}<>"",check_{key},{formula})'
    return formula


# -- histogram -------------------------------------------------------------------------------
def histogram_table(book: Book, ws, top: int) -> Block:
    """The bars of the histogram: :data:`BINS` equal bins from the slowest to the fastest
    draw, counted from the Draws sheet's bin column."""
    b = Block(ws, top, {"label": "A", "centre": "B", "count": "C", "note": "D"})
    section(ws, b.add("section"), "Histogram of the built-in range's draws (chart data)")
    for key, label, formula in (
        ("low", "Slowest draw", "MIN(draw_speeds)"),
        ("width", "Bin width", f"(MAX(draw_speeds)-MIN(draw_speeds))/{BINS}"),
    ):
        b.add(key)
        b.cell(key, "label").value = label
        formula_cell(ws, b.ref(key, "centre"), f"IFERROR({formula},0)", NATIVE_FILL)
        book.name(f"histogram_{key}", ws, b.ref(key, "centre"))
    b.add("header")
    header_row(ws, b.row("header"), ["Bin", "Centre", "Draws"])
    formula_cell(ws, b.ref("header", "centre"), '="Speed ["&speed_unit&"]"')
    for i in range(BINS):
        key = f"bin{i}"
        b.add(key)
        b.cell(key, "label").value = i
        formula_cell(ws, b.ref(key, "centre"), f"ROUND(histogram_low+({i}+0.5)*histogram_width,1)",
                     NATIVE_FILL, FMT_SPEED)
        formula_cell(ws, b.ref(key, "count"), f"IF(range_native_ok,COUNTIF(draw_bins,{i}),0)",
                     NATIVE_FILL, "0")
    book.name("histogram_centres", ws, b.span("centre", "bin0", f"bin{BINS - 1}"))
    book.name("histogram_counts", ws, b.span("count", "bin0", f"bin{BINS - 1}"))
    return b


def histogram_chart(ws, table: Block, case) -> BarChart:
    chart = BarChart()
    chart.type = "col"
    chart.grouping = "clustered"
    chart.gapWidth = 10
    chart.title = "Built-in range: speeds of the stored draws"
    chart.x_axis.title = f"Impact speed v_c0 [{case.units}]"
    chart.y_axis.title = "Draws"
    chart.height, chart.width = 8.5, 17
    first, last = table.row("bin0"), table.row(f"bin{BINS - 1}")
    data = Reference(ws, min_col=3, min_row=first, max_row=last)
    chart.add_data(data, titles_from_data=False)
    chart.set_categories(Reference(ws, min_col=2, min_row=first, max_row=last))
    chart.series[0].graphicalProperties.solidFill = "548235"
    chart.legend = None
    chart.y_axis.scaling.min = 0
    chart.x_axis.delete = False
    chart.y_axis.delete = False
    return chart

