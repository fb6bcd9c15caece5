"""The Evidence sheet of the Reconstruction template: the impact speed from all the evidence of
a case (the add-in's RECONSTRUCT_SPEED and RECONSTRUCT_DETAILS, ``pedthrow.reconstruct``).

The one sheet of the templates that needs the add-in, and it says so at its top: the
posterior of the speed given several items that share the impact point's error is computed by
importance sampling over the model, which built-in formulas cannot do, so its result cells
have no built-in twin (without the add-in they show #NAME?). The evidence table (item, value,
sd, source) opens with the worked case of docs/evidence.md; the units system, the collision
type and the model parameters are the Reconstruction sheet's (``input_units``, ...); the
settings of the reconstruction (spread preset, impact point sd, speed prior, a_2, s_1,
samples, seed, percentiles) are the sheet's own. Every cell that shows a result calls an
add-in function itself, so that no built-in cell reads one.
"""

from __future__ import annotations

from dataclasses import dataclass

import pedthrow as pt
from openpyxl.styles import Alignment, Font

from ._book import (
    BOLD,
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
    title_block,
    validate,
    widths,
)
from ._layout import Block
from .inputs import date_like_expr
from .settings import chosen

__all__ = ["SHEET", "EvidenceCase", "evidence_sheet", "ABOUT_ROWS", "SPEED_ARGUMENTS",
           "DETAILS_ARGUMENTS", "DETAILS_CELLS"]

SHEET = "Evidence"

ADDIN_NOTE = (
    "THIS SHEET NEEDS THE pedthrow EXCEL ADD-IN: without it every result cell below shows "
    "#NAME?. It is the one sheet with no built-in twin: the posterior of the speed given "
    "several items of evidence is computed by importance sampling over the model "
    "(pedthrow.reconstruct), which built-in formulas cannot do.")

WORKED_CASE = (  # docs/evidence.md, "A case": the lengths in m (the template's km/h)
    ("throw", 18.0, 0.3, "tape measure: the pedestrian's rest position from the estimated "
     "point of impact"),
    ("ground_contact", 9.0, 0.5, "scuff mark: the first ground contact"),
    ("vehicle_rest", 24.0, 0.6, "the vehicle's rest position (the same point of the vehicle "
     "as at impact)"),
)


@dataclass(frozen=True)
class EvidenceCase:
    """What the Evidence sheet opens with. Lengths in the units system's length unit, speeds
    in its speed unit; ``None`` leaves the cell blank (the add-in's default). Spreads as text
    ("N(0.7, 0.05)")."""

    rows: tuple[tuple[str, float, float, str], ...] = WORKED_CASE
    table_rows: int = 8  # rows of the evidence table (blank ones are ignored)
    preset: str | None = "fig6"
    impact_point_sd: float | None = 0.8
    speed_prior_low: float | None = None
    speed_prior_high: float | None = None
    a_2: float | str | None = "N(0.7, 0.05)"
    s_1: float | str | None = None
    samples: int = 20_000
    seed: int = 1
    percentiles: tuple[float, float] = (5.0, 95.0)


# The add-in's arguments, in the order of RECONSTRUCT_SPEED and RECONSTRUCT_DETAILS (the
# tests check them against the functions' signatures).
_MODEL = ("input_collision", "input_theta", "input_h", "input_f_p", "input_alpha", "input_phi",
          "input_x_L", "input_m_c", "input_m_p", "input_mu", "input_units")
_SETTINGS = ("evidence_samples", "evidence_seed", "evidence_preset",
             "evidence_impact_point_sd", "evidence_prior_low", "evidence_prior_high",
             "evidence_a_2", "evidence_s_1")
SPEED_ARGUMENTS = ("evidence_table", "{percentile}", *_MODEL, *_SETTINGS)
"""RECONSTRUCT_SPEED's arguments as the sheet passes them (the percentile filled in)."""
DETAILS_ARGUMENTS = ("evidence_table", *_MODEL, *_SETTINGS, "evidence_low_percentile",
                     "evidence_high_percentile")
"""RECONSTRUCT_DETAILS's arguments as the sheet passes them."""
DETAILS_CELLS = ("low", "median", "high", "ess", "pareto_k", "offset", "offset_sd",
                 "conflicts")
"""RECONSTRUCT_DETAILS's eight cells, in its order (RECONSTRUCT_DETAILS_HEADER)."""


def _speed_call(percentile: str) -> str:
    return "RECONSTRUCT_SPEED(" + ",".join(SPEED_ARGUMENTS).format(percentile=percentile) + ")"


def _details_call() -> str:
    return "RECONSTRUCT_DETAILS(" + ",".join(DETAILS_ARGUMENTS) + ")"


_NOTES = {
    "name": "One of throw, ground_contact, vehicle_rest, rest_gap, speed (case and blanks "
    "ignored), each at most once. Distances along the direction of travel from the estimated "
    "point of impact (rest_gap: vehicle's rest minus pedestrian's rest). Blank rows are "
    "ignored; a row with only some cells filled is refused.",
    "value": "The measured value: a distance in the length unit of the units system (m, or "
    "ft with mph), a speed in its speed unit. A number, not a date.",
    "sd": "The standard deviation of the measurement's error, > 0, in the value's unit. Put "
    "the impact point's own uncertainty in the impact point sd below, not here.",
    "source": "Where the value comes from (a photograph, a tape measure, the data "
    "recorder): text, for the record.",
    "preset": "'fig6': the paper's Fig 6 spreads, f_p ~ N(0.80, 0.20) and θ ~ N(4.21, 0.80) "
    "deg, for whichever of the two the Reconstruction sheet leaves blank. Blank: no spread "
    "(every parameter fixed).",
    "impact_point_sd": "Standard deviation of the estimated point of impact along the road, "
    ">= 0, in the length unit; it is shared by every distance measured from it. Blank or 0: "
    "the estimate is taken as exact.",
    "prior": "The uniform prior of the impact speed, in the speed unit. Blank: the core's "
    "1 m/s and 60 m/s (3.6 and 216 km/h). Where the posterior piles against an end, the "
    "conflicts say so: the prior, not the evidence, decides there.",
    "a_2": "The vehicle's braking deceleration in g: a number or a spread (\"N(0.7, 0.05)\"). "
    "Required with vehicle_rest or rest_gap (no default), refused without them: leave it "
    "blank then.",
    "s_1": "The vehicle's travel at constant speed before braking, in the length unit: a "
    "number or a spread. Blank: 0. Only with vehicle_rest or rest_gap.",
    "samples": "Draws of the importance sample, 1,000 to 1,000,000. Fewer than 1,000 "
    "effective draws is refused (raise samples).",
    "seed": "Seed of the draws, a whole number >= 0: fixed, so the sheet shows the same "
    "figures on every recalculation; another seed shows the sampling error.",
    "low": "Percentile of the low speed, >= 0 and < 50.",
    "high": "Percentile of the high speed, > 50 and <= 100.",
}


def evidence_sheet(book: Book, case: EvidenceCase = EvidenceCase()) -> None:
    """Add the Evidence sheet to ``book`` (after the Reconstruction sheet, whose units,
    collision type and model inputs it reads by name)."""
    if len(case.rows) > case.table_rows:
        raise ValueError(f"{len(case.rows)} evidence rows for a table of {case.table_rows}")
    ws = book.sheet(SHEET)
    top = title_block(ws, "pedthrow - Evidence: the impact speed from all the evidence of a "
                      "case", [])
    note = ws.cell(3, 1, ADDIN_NOTE)
    note.font = Font(bold=True, color="C00000")
    note.fill = UDF_FILL
    note.alignment = Alignment(wrap_text=True, vertical="top")
    ws.merge_cells("A3:E3")
    ws.row_dimensions[3].height = 48
    ws.cell(4, 1, "Yellow cells are inputs. The units system, the collision type and the model "
            "parameters (blank: the preset) are the Reconstruction sheet's; the measured "
            "distances, the throw among them, are this table's.").font = NOTE
    table = _evidence_block(book, ws, top + 1, case)
    settings = _settings_block(book, ws, table.end + 1, case)
    results = _results_block(book, ws, settings.end + 1)
    widths(ws, {"A": 40, "B": 14, "C": 12, "D": 12, "E": 70})
    protect(ws)
    print_setup(ws, f"A1:E{results.end - 1}")


def _number_rule(cell: str) -> str:
    """A number, not TRUE/FALSE, not a date (as the spread cells of the range block)."""
    return f"AND(ISNUMBER({cell}),NOT(ISLOGICAL({cell})),NOT({date_like_expr(cell)}))"


def _evidence_block(book: Book, ws, top: int, case: EvidenceCase) -> Block:
    """The evidence table: item, value, sd (the range the add-in reads), unit, source."""
    b = Block(ws, top, {"name": "A", "value": "B", "sd": "C", "unit": "D", "source": "E"})
    section(ws, b.add("section"), "Evidence (docs/evidence.md: which evidence to use when)")
    header_row(ws, b.add("header"), ["Item", "Value", "SD", "Unit", "Source"])
    rows = list(case.rows) + [(None, None, None, None)] * (case.table_rows - len(case.rows))
    names = '"' + ",".join(pt.EVIDENCE_NAMES) + '"'
    for i, (name, value, sd, source) in enumerate(rows):
        key = f"row{i}"
        b.add(key)
        for role, content in (("name", name), ("value", value), ("sd", sd),
                              ("source", source)):
            input_cell(ws, b.ref(key, role), content, note=_NOTES[role] if i == 0 else "")
        name_ref, value_ref, sd_ref = (b.ref(key, r) for r in ("name", "value", "sd"))
        validate(ws, name_ref, kind="list", formula1=names, title="Evidence item",
                 message="One of " + ", ".join(pt.EVIDENCE_NAMES) + ", each at most once.")
        validate(ws, value_ref, kind="custom", formula1=_number_rule(value_ref),
                 title="Measured value", message="A number in the item's unit (a date reads "
                 "as a count of days).")
        validate(ws, sd_ref, kind="custom", formula1=f"AND({_number_rule(sd_ref)},{sd_ref}>0)",
                 title="Standard deviation", message="A number > 0 in the item's unit.")
        formula_cell(ws, b.ref(key, "unit"), f'IF(ISBLANK({name_ref}),"",IF({chosen(name_ref)}'
                     f'="speed",speed_unit,length_unit))')
        ws[b.ref(key, "source")].alignment = Alignment(wrap_text=True, vertical="top")
    last = f"row{len(rows) - 1}"
    book.name("evidence_table", ws, f"{b.ref('row0', 'name')}:{b.ref(last, 'sd')}")
    book.name("evidence_sources", ws, b.span("source", "row0", last))
    b.add("hint")
    b.cell("hint", "name").value = (
        "Give each measurement once: with both rest positions measured from the impact point, "
        "give throw and vehicle_rest, not rest_gap as well.")
    b.cell("hint", "name").font = NOTE
    return b


def _settings_block(book: Book, ws, top: int, case: EvidenceCase) -> Block:
    """The reconstruction's settings: the Reconstruction sheet's units and collision type
    (shown), the sheet's own preset, impact point sd, speed prior, a_2, s_1, samples, seed
    and percentiles."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "C", "note": "D"})
    section(ws, b.add("section"), "Settings")
    header_row(ws, b.add("header"), ["Setting", "Value", "Unit", "Note"])
    for key, label, formula, note in (
        ("units", "Units system (the Reconstruction sheet's)",
         'speed_unit&", "&length_unit&", "&mass_unit', "change it there"),
        ("collision", "Collision type (the Reconstruction sheet's)",
         'IF(is_wrap,"wrap","forward")', "and its model parameters, blank: the preset"),
    ):
        b.add(key)
        b.cell(key, "label").value = label
        formula_cell(ws, b.ref(key, "value"), formula)
        b.cell(key, "note").value = note
        b.cell(key, "note").font = NOTE
    number = "AND(ISNUMBER(X),NOT(ISLOGICAL(X)),{})"
    spread = "OR(ISTEXT(X),AND(ISNUMBER(X),NOT(ISLOGICAL(X)),{}))"
    rows = [
        ("preset", "Spread preset", case.preset, None, '"fig6"', "fig6 or blank", "preset"),
        ("impact_point_sd", "Impact point sd", case.impact_point_sd, "=length_unit",
         number.format("X>=0"), ">= 0; blank: exact", "impact_point_sd"),
        ("prior_low", "Speed prior, low end", case.speed_prior_low, "=speed_unit",
         number.format("X>=0"), "uniform; blank: 1 m/s", "prior"),
        ("prior_high", "Speed prior, high end", case.speed_prior_high, "=speed_unit",
         number.format("X>0"), "blank: 60 m/s", "prior"),
        ("a_2", "Braking deceleration a_2 (Eq 11)", case.a_2, "g", spread.format("X>0"),
         "a number or a spread; vehicle items only", "a_2"),
        ("s_1", "Travel before braking s_1 (Eq 11)", case.s_1, "=length_unit",
         spread.format("X>=0"), "blank: 0; vehicle items only", "s_1"),
        ("samples", "Samples (draws)", case.samples, None,
         "AND(ISNUMBER(X),X=INT(X),X>=1000,X<=1000000)", "1,000 to 1,000,000, whole",
         "samples"),
        ("seed", "Random seed", case.seed, None, "AND(ISNUMBER(X),X=INT(X),X>=0)",
         "a whole number >= 0", "seed"),
        ("low_percentile", "Low percentile", case.percentiles[0], "%",
         "AND(ISNUMBER(X),X>=0,X<50)", ">= 0 and < 50", "low"),
        ("high_percentile", "High percentile", case.percentiles[1], "%",
         "AND(ISNUMBER(X),X>50,X<=100)", "> 50 and <= 100", "high"),
    ]
    for key, label, value, unit, rule, text, note in rows:
        b.add(key)
        b.cell(key, "label").value = label
        cell = b.ref(key, "value")
        input_cell(ws, cell, value, note=_NOTES[note])
        book.name(f"evidence_{key}", ws, cell)
        if key == "preset":
            validate(ws, cell, kind="list", formula1=rule, title=label, message=f"{text}.")
        else:
            validate(ws, cell, kind="custom", formula1=rule.replace("X", cell), title=label,
                     message=f"{label}: {text}.")
        if unit is not None:
            b.cell(key, "unit").value = unit
        b.cell(key, "note").value = text
        b.cell(key, "note").font = NOTE
    return b


_RESULTS = (  # key, label, the details' cell (None: RECONSTRUCT_SPEED's median), unit, format
    ("speed", "Impact speed v_c0, median", None, "=speed_unit", "0.0",
     "RECONSTRUCT_SPEED: the posterior median given every item above"),
    ("low", '="Low end ("&evidence_low_percentile&" %)"', "low", "=speed_unit", "0.0",
     "quote the speed as this range, with its prior and spreads"),
    ("high", '="High end ("&evidence_high_percentile&" %)"', "high", "=speed_unit", "0.0", ""),
    ("ess", "Effective draws (ESS)", "ess", "draws", "#,##0",
     "fewer than 1,000 is refused (#NUM!)"),
    ("pareto_k", "Pareto k of the largest weights", "pareto_k", "-", "0.00",
     "below 0.5 reliable, 0.5-0.7 usable, above: refused"),
    ("offset", "Impact point: true minus estimated", "offset", "=length_unit", "0.00",
     "+ in the direction of travel (#N/A: impact point sd blank)"),
    ("offset_sd", "  ... its sd", "offset_sd", "=length_unit", "0.00", ""),
)


def _results_block(book: Book, ws, top: int) -> Block:
    """The add-in's results: RECONSTRUCT_SPEED's median, RECONSTRUCT_DETAILS's cells (each
    cell its own INDEX of the row: a kept reconstruction, not eight), the conflicts and the
    reason of an error."""
    b = Block(ws, top, {"label": "A", "value": "B", "unit": "C", "note": "D", "end": "E"})
    section(ws, b.add("section"), "Results (the add-in: pedthrow.reconstruct)")
    header_row(ws, b.add("header"), ["Result", "Add-in (UDF)", "Unit", "Note"])
    for key, label, cell, unit, fmt, note in _RESULTS:
        b.add(key)
        b.cell(key, "label").value = label  # a text, or a formula of the percentile
        formula = (_speed_call("50") if cell is None else
                   f"INDEX({_details_call()},1,{DETAILS_CELLS.index(cell) + 1})")
        formula_cell(ws, b.ref(key, "value"), formula, UDF_FILL, fmt)
        book.name(f"evidence_{key}", ws, b.ref(key, "value"))
        b.cell(key, "unit").value = unit
        b.cell(key, "note").value = note
        b.cell(key, "note").font = NOTE
    b.cell("speed", "label").font = BOLD
    conflicts = text_row(book, b, "conflicts", "Conflicts (none, or what limits the answer)",
                         f"INDEX({_details_call()},1,{DETAILS_CELLS.index('conflicts') + 1})",
                         "value", "end", name="evidence_conflicts", height=30)
    ws[conflicts].fill = UDF_FILL
    reasons = text_row(book, b, "reason", "Why a result is an error (PEDTHROW_REASON)",
                       'PEDTHROW_REASON("RECONSTRUCT_SPEED",'
                       + ",".join(SPEED_ARGUMENTS).format(percentile="50") + ")", "value", "end",
                       name="evidence_reason", height=45)
    ws[reasons].fill = UDF_FILL
    note_rows(b, "advice", "label", (
        "Compare with the Reconstruction sheet's speed from the throw alone, and its range: "
        "the other items narrow the range, or say where they disagree (conflicts).",
        "Without the add-in these cells show #NAME?; the Reconstruction sheet's built-in "
        "column needs no add-in.",
    ))
    return b


ABOUT_ROWS = [
    ("evidence_speed", "Evidence sheet: impact speed from all the evidence (median), add-in "
     "only", "pedthrow.reconstruct: the exact posterior of Eqs 1-11 given the evidence items, "
     "by importance sampling (docs/evidence.md); no built-in twin"),
    ("evidence_low / evidence_high / evidence_ess / ...", "Its range, effective draws, Pareto "
     "k, the impact point's posterior, the conflicts", "RECONSTRUCT_DETAILS, the same "
     "posterior"),
]
"""The About sheet's rows of the Evidence sheet's results."""
