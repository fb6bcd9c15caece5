"""The Evidence sheet of the Reconstruction template: RECONSTRUCT_SPEED and RECONSTRUCT_DETAILS
on an evidence table that opens with the worked case of docs/evidence.md.

Checked: the sheet is generated, says at its top that it needs the add-in, and holds the
worked case; every add-in formula passes the arguments of its function's signature, in order,
from the right cells (the evidence table's three columns, the Reconstruction sheet's units,
collision type and model inputs, the sheet's settings); the formulas package, with the add-in
bound, computes the core's posterior (docs/evidence.md's 59.0 / 63.1 / 67.3 km/h);
LibreOffice, without the add-in, shows #NAME? in exactly the add-in cells and the units of
the Reconstruction sheet's system in the others; and the other sheets' formulas are those of
a template built without the Evidence sheet.
"""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import openpyxl
import pedthrow as pt
import pytest
import test_workbooks as tw
from pedthrow_workbooks import evidence, libreoffice, reconstruction
from pedthrow_workbooks.reconstruction import ReconstructionCase

udfs = pytest.importorskip("pedthrow_xl.udfs")

CASE = ReconstructionCase(draws=2)  # the range's stored design is not this sheet's business
N = evidence.EvidenceCase().samples
REL = 1e-12  # the same function on the same cells; LibreOffice's text is exact


@pytest.fixture(scope="module")
def books(tmp_path_factory) -> dict[str, Path]:
    """The template as shipped (km/h), the same with the units cell set to mph, and the
    template built without the Evidence sheet."""
    d = tmp_path_factory.mktemp("evidence")
    out = {"kmh": d / "kmh.xlsx", "mph": d / "mph.xlsx", "without": d / "without.xlsx"}
    reconstruction.write(out["kmh"], CASE)
    wb = openpyxl.load_workbook(out["kmh"])
    ((sheet, cell),) = tw._cells_of(wb, "input_units")
    wb[sheet][cell] = "mph"
    wb.save(out["mph"])
    saved = evidence.evidence_sheet
    evidence.evidence_sheet = lambda book, case=None: None
    try:
        reconstruction.write(out["without"], CASE)
    finally:
        evidence.evidence_sheet = saved
    return out


def _cell(wb, name):
    ((sheet, coord),) = tw._cells_of(wb, name)
    return wb[sheet][coord]


def _arguments(text: str, function: str) -> list[str]:
    """The top-level arguments of the call of ``function`` in a formula."""
    start = text.index(function + "(") + len(function) + 1
    depth, args, current = 0, [], ""
    for ch in text[start:]:
        if ch == "(":
            depth += 1
        elif ch == ")":
            if depth == 0:
                break
            depth -= 1
        if ch == "," and depth == 0:
            args.append(current)
            current = ""
        else:
            current += ch
    return args + [current]


# -- structure -----------------------------------------------------------------------------------
def test_the_sheet_is_generated_and_says_it_needs_the_addin(books):
    wb = openpyxl.load_workbook(books["kmh"])
    assert wb.sheetnames == ["Reconstruction", evidence.SHEET, "Draws", "About"]
    ws = wb[evidence.SHEET]
    assert ws.sheet_state == "visible"
    top = " ".join(str(ws.cell(r, 1).value) for r in range(1, 5))
    assert "NEEDS THE pedthrow EXCEL ADD-IN" in top and "#NAME?" in top
    assert "no built-in twin" in top
    assert ws.protection.sheet is True and ws.print_area
    about = " ".join(str(c.value) for row in wb["About"].iter_rows() for c in row if c.value)
    assert "evidence_speed" in about and "pedthrow.reconstruct" in about


def test_the_table_holds_the_worked_case_of_the_evidence_page(books):
    """docs/evidence.md's case (throw 18.0 / 0.3 m, ground contact 9.0 / 0.5 m, vehicle rest
    24.0 / 0.6 m, with its sources), then blank rows; the settings of that case."""
    wb = openpyxl.load_workbook(books["kmh"])
    ws = wb[evidence.SHEET]
    ((sheet, ref),) = wb.defined_names["evidence_table"].destinations
    assert sheet == evidence.SHEET
    block = ws[ref.replace("$", "")]
    rows = [[c.value for c in row] for row in block]
    assert len(rows) == evidence.EvidenceCase().table_rows and len(rows[0]) == 3
    assert rows[:3] == [["throw", 18, 0.3], ["ground_contact", 9, 0.5], ["vehicle_rest", 24, 0.6]]
    assert all(r == [None] * 3 for r in rows[3:])
    sources = [c.value for (c,) in ws[wb.defined_names["evidence_sources"].attr_text.split("!")[1]
                                       .replace("$", "")]]
    assert all(sources[:3]) and sources[3:] == [None] * (len(rows) - 3)
    for row in block:
        for c in row:
            assert c.protection.locked is False and c.fill.fgColor.rgb.endswith("FFF2CC")
    settings = {k: _cell(wb, f"evidence_{k}").value for k in (
        "preset", "impact_point_sd", "a_2", "s_1", "prior_low", "prior_high", "samples", "seed",
        "low_percentile", "high_percentile")}
    assert settings == {"preset": "fig6", "impact_point_sd": 0.8, "a_2": "N(0.7, 0.05)",
                        "s_1": None, "prior_low": None, "prior_high": None, "samples": 20000,
                        "seed": 1, "low_percentile": 5, "high_percentile": 95}
    rules = {rng.coord: dv for dv in ws.data_validations.dataValidation
             for rng in dv.sqref.ranges}
    for name in ("evidence_" + k for k in settings):
        assert _cell(wb, name).comment is not None and _cell(wb, name).coordinate in rules
    assert rules[block[0][0].coordinate].formula1 == '"' + ",".join(pt.EVIDENCE_NAMES) + '"'
    # no name of this sheet passes for one of the Reconstruction sheet's inputs
    mine = [n for n, d in wb.defined_names.items() if d.attr_text.startswith("'Evidence'")]
    assert mine and all(n.startswith("evidence_") for n in mine)


def _expected_arguments(function: str) -> list[str]:
    """The sheet's argument for each parameter of the function, by the parameter's name."""
    own = {"evidence": "evidence_table", "percentile": "50", "units": "input_units",
           "speed_prior_low": "evidence_prior_low", "speed_prior_high": "evidence_prior_high"}
    model = {"collision", "theta", "h", "f_p", "alpha", "phi", "x_L", "m_c", "m_p", "mu"}
    out = []
    for p in inspect.signature(getattr(udfs, function)).parameters:
        out.append(own.get(p, f"input_{p}" if p in model else f"evidence_{p}"))
    return out


def test_the_formulas_call_the_addin_with_the_right_ranges(books):
    """Each add-in cell of the sheet calls its function with the signature's arguments in
    order: the evidence table, the Reconstruction sheet's units, collision type and model
    inputs (on that sheet), the sheet's own settings (on this one); each details cell takes
    the cell of RECONSTRUCT_DETAILS's row that RECONSTRUCT_DETAILS_HEADER labels so."""
    wb = openpyxl.load_workbook(books["kmh"])
    ws = wb[evidence.SHEET]
    formulas = {c: t for (s, c), t in tw._formula_cells(wb).items() if s == evidence.SHEET}
    addin = {c: t for c, t in formulas.items() if tw.UDF_CALL.search(t)}
    named = {coord: n for n in wb.defined_names for (_, coord) in tw._cells_of(wb, n)
             if wb.defined_names[n].attr_text.startswith("'Evidence'")}
    assert {named[c] for c in addin} == {
        "evidence_speed", "evidence_reason", *(f"evidence_{k}" for k in evidence.DETAILS_CELLS
                                               if k != "median")}
    speed = _expected_arguments("RECONSTRUCT_SPEED")
    details = _expected_arguments("RECONSTRUCT_DETAILS")
    header = udfs.RECONSTRUCT_DETAILS_HEADER("km/h")[0]
    labels = {"low": "low 5 % [km/h]", "high": "high 95 % [km/h]", "ess": "effective draws (ESS)",
              "pareto_k": "Pareto k", "offset": "impact point offset [m]",
              "offset_sd": "impact point sd [m]", "conflicts": "conflicts"}
    for coord, text in addin.items():
        name = named[coord].removeprefix("evidence_")
        if name == "speed":
            assert text == f"=RECONSTRUCT_SPEED({','.join(speed)})"
        elif name == "reason":
            assert _arguments(text, "PEDTHROW_REASON") == ['"RECONSTRUCT_SPEED"', *speed]
        else:
            match = re.fullmatch(r"=INDEX\(RECONSTRUCT_DETAILS\((.*)\),1,(\d)\)", text)
            assert match, text
            assert _arguments(text, "RECONSTRUCT_DETAILS") == details
            assert header[int(match.group(2)) - 1] == labels[name]
    for argument in set(speed + details) - {"50"}:
        ((sheet, _),) = wb.defined_names[argument].destinations
        want = evidence.SHEET if argument.startswith("evidence_") else "Reconstruction"
        assert sheet == want, argument
    assert _cell(wb, "input_units").parent.title == "Reconstruction"
    # each setting's name is on the row of its label
    for key, label in (("a_2", "a_2"), ("s_1", "s_1"), ("impact_point_sd", "Impact point sd"),
                       ("samples", "Samples"), ("seed", "seed"), ("prior_low", "low end"),
                       ("prior_high", "high end"), ("preset", "preset")):
        cell = _cell(wb, f"evidence_{key}")
        assert label in ws.cell(cell.row, 1).value, key


def test_the_other_sheets_are_those_of_the_template_without_it(books):
    """The Reconstruction and Draws sheets, cell by cell (formulas, values, styles' number
    formats), and every defined name outside the Evidence and About sheets, are the same
    as in the template built without the Evidence sheet."""
    a = openpyxl.load_workbook(books["kmh"])
    b = openpyxl.load_workbook(books["without"])
    assert b.sheetnames == ["Reconstruction", "Draws", "About"]
    for title in b.sheetnames[:-1]:
        assert _cells(a[title]) == _cells(b[title]), title
    assert _names_outside(a) == _names_outside(b)


def _cells(ws) -> set:
    """(cell, its formula or value, an array formula's range, number format) of a sheet."""
    return {(c.coordinate, getattr(c.value, "text", c.value), getattr(c.value, "ref", None),
             c.number_format) for row in ws.iter_rows() for c in row}


def _names_outside(wb) -> dict[str, str]:
    return {n: d.attr_text for n, d in wb.defined_names.items()
            if not d.attr_text.startswith(("'Evidence'", "'About'"))}


# -- computed ------------------------------------------------------------------------------------
# The template as shipped computed by the formulas package with the add-in bound is
# tests/test_workbooks.py's "reconstruction-wrap-kmh" (the same case: asserted below), computed
# once for both modules (tests/conftest.py's formulas_values).


def test_the_sheet_computes_the_cores_posterior(generated, formulas_values):
    """With the add-in, the sheet shows pt.reconstruct on the worked case (km/h, Fig 6
    spreads, a_2 ~ N(0.7, 0.05), impact point sd 0.8 m, 20,000 draws, seed 1): the median,
    the 5-95 % range of docs/evidence.md, the ESS, Pareto k, the impact point, no conflict,
    an empty reason."""
    assert tw.RECON_CASES["wrap-kmh"] == CASE  # the template as shipped, as books["kmh"]
    with_addin = formulas_values["reconstruction-wrap-kmh"]
    wb = openpyxl.load_workbook(generated["reconstruction-wrap-kmh"].path)
    got = {k: with_addin[tw._cells_of(wb, f"evidence_{k}")[0]] for k in (
        "speed", "low", "high", "ess", "pareto_k", "offset", "offset_sd", "conflicts",
        "reason")}
    p = pt.reconstruct(throw=(18.0, 0.3), ground_contact=(9.0, 0.5), vehicle_rest=(24.0, 0.6),
                       impact_point_sd=0.8, a_2=pt.Normal(0.7, 0.05), **pt.FIG6_SPREADS, n=N,
                       seed=1)
    want = {"speed": p.median * 3.6, "low": p.low * 3.6, "high": p.high * 3.6, "ess": p.ess,
            "pareto_k": p.pareto_k, "offset": p.impact_point.mean,
            "offset_sd": p.impact_point.sd}
    for key, value in want.items():
        assert tw._close(got[key], value, REL), (key, got[key], value)
    assert [round(got[k], 1) for k in ("low", "speed", "high")] == [59.0, 63.1, 67.3]
    assert got["conflicts"] == "none" and got["reason"] in ("", None)


@pytest.fixture(scope="module")
def without_addin(books, tmp_path_factory):
    """The template (km/h and mph) recalculated by LibreOffice, which has no add-in."""
    tw._require_libreoffice()
    keys = ["kmh", "mph"]
    out = libreoffice.convert([books[k] for k in keys], tmp_path_factory.mktemp("lo-evidence"))
    return {k: tw._lo_values(openpyxl.load_workbook(p, data_only=True))
            for k, p in zip(keys, out, strict=True)}


@pytest.mark.parametrize("key, speed, length", [("kmh", "km/h", "m"), ("mph", "mph", "ft")])
def test_without_the_addin_only_its_cells_are_errors(books, without_addin, key, speed, length):
    """#NAME? in every add-in cell (no number is made up), the Reconstruction sheet's units
    system in the others: the evidence table's unit column, the settings' units."""
    wb = openpyxl.load_workbook(books[key])
    values = without_addin[key]
    formulas = {c: t for c, t in tw._formula_cells(wb).items() if c[0] == evidence.SHEET}
    addin = {c for c, t in formulas.items() if tw.UDF_CALL.search(t)}
    assert addin and all(values[c] == "#NAME?" for c in addin)
    assert not [c for c in set(formulas) - addin if tw._is_error(values[c])]
    ((_, ref),) = wb.defined_names["evidence_table"].destinations
    first = int(re.search(r"\d+", ref).group())
    units = [values[(evidence.SHEET, f"D{first + i}")] for i in range(4)]
    assert units[:3] == [length] * 3 and units[3] in ("", None)
    assert values[(evidence.SHEET, f"C{_cell(wb, 'evidence_speed').row}")] == speed
    settings_units = next(v for (s, c), v in values.items() if s == evidence.SHEET
                          and isinstance(v, str) and v.startswith(speed + ", "))
    assert settings_units == f"{speed}, {length}, {'lb' if key == 'mph' else 'kg'}"
