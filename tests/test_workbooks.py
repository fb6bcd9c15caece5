"""Template workbooks: generated with openpyxl, recalculated by two engines.

* the ``formulas`` package, with the UDF names bound to the add-in's functions: every UDF
  cell equals its built-in twin and the core;
* LibreOffice Calc, headless (the independent engine): every built-in cell equals the core
  to the 15 significant digits LibreOffice writes;
* openpyxl reads back the structure: names, validations, protection, charts, print set-up.

Expected values come from the core (``import pedthrow``), called here with the case's inputs
converted to SI. The built-in column is the exact model everywhere (the solver block of the
Reconstruction sheet, ``tests/test_workbooks_builtin.py`` for a grid of cases and its
refusals); the formulas package, slow to compile the solver's long formulas, recalculates
:data:`FORMULAS_KEYS` (two reconstruction cases covering Fig 3 on a flat road, a grade with
mu != f_p and sticking in mph, and the other templates), LibreOffice all of them.
"""

from __future__ import annotations

import functools
import math
import os
import re
import shutil
import subprocess
import sys
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import openpyxl
import pedthrow as pt
import pytest
from pedthrow.units import UNIT_SYSTEMS, from_si, to_si
from pedthrow_workbooks import (
    TEMPLATES,
    friction,
    libreoffice,
    paper_tables,
    reconstruction,
    throw_table,
    write_workbooks,
)
from pedthrow_workbooks.reconstruction import ReconstructionCase
from pedthrow_xl.udfs import EXCEL_FUNCTIONS

UDF_NAMES = (
    "THROW_DISTANCE", "VEHICLE_SPEED", "THROW_DETAILS", "FEQ", "HILL_FP", "HILL_DRAG",
    "RECON_A", "RECON_B", "INDEX_SPEED", "INDEX_THROW", "SEARLE_MIN", "SEARLE_MAX",
    "REST_GAP", "PEDTHROW_VERSION",
) + tuple(EXCEL_FUNCTIONS)  # the contract's names, and any the add-in adds
UDF_CALL = re.compile(r"\b(" + "|".join(UDF_NAMES) + r")\(", re.IGNORECASE)
# The reconstruction template's Evidence sheet is the one sheet that needs the add-in:
# pedthrow.reconstruct (importance sampling over the model) has no built-in twin, so its add-in
# cells are exempt from the twin rule; tests/test_workbooks_evidence.py checks them.
ADDIN_ONLY_SHEETS = {"Evidence"}

# Tolerances.
# UDF against its built-in twin and the core, in the formulas package: 1e-9
# relative. Both evaluate the same closed form in doubles (or the core's exact inverse,
# converged to ~2e-15), so anything above 1e-12 would be a wrong formula, not rounding.
# Measured worst: 7.9e-16 UDF against twin, 5.3e-16 UDF against the core.
REL_FORMULAS = 1e-9
# LibreOffice writes 15 significant digits: rounding to 15 digits is up to 5e-15 relative
# (5e-16 to 5e-15 depending on the leading digit), and the built-in formulas order their
# operations differently from numpy (an ulp or two). Measured worst: 4.7e-15. 1e-14 is that
# budget with a factor 2; a formula wrong by 1e-7 fails here (checked by editing Eq 10).
REL_LIBREOFFICE = 1e-14
# Absolute floor, for zeros (a stuck body's slide) and for the difference columns of the
# paper tables (A - printed A, B - f_p h), whose error is a few ulps of the operands
# (~4e-16 for A ~ 3.8), not of the small difference.
ABS_ZERO = 1e-14


# -- the cases ---------------------------------------------------------------------------
D = 2  # rows of the stored design in these workbooks (the range: test_workbooks_builtin.py)
RECON_CASES = {
    # README worked example: adult wrap, 18.78 m, paper defaults, Fig 3 x_L, km/h.
    "wrap-kmh": ReconstructionCase(draws=D),
    # Fig 3's flat parts: above v2 = 20 m/s and below v1 = 5 m/s (Eq 17 piecewise).
    "wrap-fast": ReconstructionCase(units="m/s", throw=40.0, draws=D),
    "wrap-slow": ReconstructionCase(units="m/s", throw=round(float(pt.throw_distance(4.5)), 4),
                                    trial_speed=4.5, draws=D),
    # Child forward projection in mph/ft/lb with several parameters given.
    "forward-mph": ReconstructionCase(units="mph", collision="forward", throw=40.0, theta=3.0,
                                      h=1.5, alpha=1.2, m_p=70.0, trial_speed=25.0, draws=D),
    # Uphill grade, constant x_L, mu != f_p: Eq 17 does not hold; at v = 0 the body lands
    # moving backwards (the minimum throw includes a slide down the grade).
    "uphill": ReconstructionCase(units="m/s", phi=4.0, x_L=1.0, mu=0.6, throw=20.0, draws=D),
    # Steep launch at low speed on a 3 deg uphill, mu != f_p, in mph: the body sticks at
    # ground impact (Eq 9).
    "sticking": ReconstructionCase(units="mph", theta=35.0, phi=3.0, mu=0.9, trial_speed=4.0,
                                   draws=D, throw=round(float(pt.throw_distance(
                                       1.5, theta=35.0, phi=3.0, mu=0.9)) / 0.3048, 4)),
    # mu given different from f_p, constant x_L: Eq 17 does not hold.
    "mu-not-fp": ReconstructionCase(units="km/h", mu=0.5, x_L=1.2, throw=25.0, draws=D),
}
THROW_CASES = {
    "kmh": {},
    "mph-grade": {"units": "mph", "first": 5.0, "step": 3.0,
                  "overrides": {("wrap", "phi"): -2.0, ("forward", "h"): 1.5,
                                ("forward", "alpha"): 1.25}},
}
FRICTION_CASES = {
    "ms": {},
    "kmh-short": {"units": "km/h", "rows": [(30.0, 4.5), (45.0, 11.0), (50.0, 14.2)]},
}


# The workbooks the formulas package recalculates (it takes ~15 s per reconstruction workbook,
# most of it compiling the solver's formulas): Fig 3 on a flat road; a grade with mu != f_p
# and sticking, in mph; the throw tables, the paper tables and a friction sheet.
FORMULAS_KEYS = ("reconstruction-wrap-kmh", "reconstruction-sticking",
                 "throw-table-kmh", "throw-table-mph-grade", "paper-tables", "friction-ms")
ALL_KEYS = sorted(
    [f"reconstruction-{k}" for k in RECON_CASES] + [f"throw-table-{k}" for k in THROW_CASES]
    + ["paper-tables"] + [f"friction-{k}" for k in FRICTION_CASES])


@dataclass
class Expected:
    """Core values of one workbook: name -> value or list of values (None: an empty cell
    ("")), and the names whose built-in cells are meant to be #N/A."""

    values: dict[str, object] = field(default_factory=dict)
    native_na: set[str] = field(default_factory=set)
    # built-in twins whose expectation is not the add-in's (the range on the stored design)
    native_values: dict[str, object] = field(default_factory=dict)


def _factors(units):
    system = UNIT_SYSTEMS[units]
    return (to_si(1.0, system["speed"]), to_si(1.0, system["length"]),
            to_si(1.0, system["mass"]))


def _si_params(case: ReconstructionCase):
    _, length, mass = _factors(case.units)
    scale = {"h": length, "x_L": length, "m_c": mass, "m_p": mass}
    params = {}
    for key in ("theta", "phi", "h", "f_p", "mu", "alpha", "x_L", "m_c", "m_p"):
        value = getattr(case, key)
        params[key] = None if value is None else value * scale.get(key, 1.0)
    return params


def _closed_form(s_p, params, collision):
    """Where the sheet says Eq 17 is exact: phi = 0, mu = f_p, s_p >= B(0), sliding."""
    p = pt.resolve_parameters(collision, **params)
    x_l0 = float(p["x_L"](0.0)) if isinstance(p["x_L"], pt.BilinearXL) else p["x_L"]
    if p["phi"] != 0 or p["mu"] != p["f_p"] or s_p < x_l0 + p["f_p"] * p["h"]:
        return False
    v = pt.vehicle_speed(s_p, collision=collision, **params)
    return not bool(pt.throw_components(v, collision=collision, **params).stuck)


def expected_reconstruction(case: ReconstructionCase) -> Expected:
    S, L, _ = _factors(case.units)
    params = _si_params(case)
    c = case.collision
    p = pt.resolve_parameters(c, **params)
    s_p = case.throw * L
    v = pt.vehicle_speed(s_p, collision=c, **params)
    e = Expected()
    val = e.values
    val["impact_speed"] = v / S
    for suffix, f_p in (("_fp_low", 0.7), ("_fp_high", 0.8)):
        low = {**params, "f_p": f_p}
        val[f"impact_speed{suffix}"] = pt.vehicle_speed(s_p, collision=c, **low) / S
    coeff = {k: params[k] for k in ("theta", "h", "f_p", "alpha", "m_c", "m_p")}
    val["coeff_A"] = pt.reconstruction_coefficients(collision=c, x_L=0.0, **coeff).A * (
        math.sqrt(L) / S)
    val["coeff_B"] = pt.reconstruction_coefficients(
        collision=c, x_L=params["x_L"], v_c0=v, **coeff).B / L
    val["drag_index"] = pt.feq(v, s_p)
    for key in ("evans-smith", "happer"):
        val[f"index_speed_{key.replace('-', '_')}"] = pt.index_speed(s_p, coefficients=key) / S
    val["searle_min_speed"] = pt.searle_min_speed(s_p, h=p["h"], mu=p["f_p"]) / S
    val["searle_max_speed"] = pt.searle_max_speed(s_p, h=p["h"], mu=p["f_p"]) / S
    val["throw_at_speed"] = pt.throw_distance(v, collision=c, **params) / L
    val["minimum_throw"] = pt.minimum_throw(collision=c, **params) / L
    # the conditioning block: SPEED_CONDITIONING's four cells and the built-in row's own
    u = pt.THROW_UNCERTAINTY if case.throw_uncertainty is None else case.throw_uncertainty * L
    band = pt.speed_conditioning(s_p, collision=c, throw_uncertainty=u, **params)
    val["impact_speed_conditioning"] = [band.v_c0 / S, band.dv_ds * L / S, band.speed_low / S,
                                        band.speed_high / S]
    val |= {"speed_dv_ds": band.dv_ds * L / S, "speed_low": band.speed_low / S,
            "speed_high": band.speed_high / S, "speed_change_linear": band.speed_change / S}
    trial = case.trial_speed if case.trial_speed is not None else (
        reconstruction.TRIAL_SPEEDS[case.units])
    comps = pt.throw_components(trial * S, collision=c, **params)
    val |= {
        "trial_launch_speed": comps.v_p0 / S, "trial_flight_time": comps.t_R,
        "trial_flight_range": comps.R / L, "trial_impact_vx": comps.v_pRx / S,
        "trial_impact_vy": -comps.v_pRy / S, "trial_slide_speed": comps.v_pRx_prime / S,
        "trial_slide": comps.s / L, "trial_x_L": comps.x_L / L, "trial_throw": comps.s_p / L,
    }
    speeds = np.arange(reconstruction.CURVE_POINTS) * reconstruction.CURVE_STEPS[case.units]
    curve = pt.throw_components(speeds * S, collision=c, **params)
    val["curve_speed"] = list(speeds)
    val["curve_throw"] = list(curve.s_p / L)
    val["impact_speed_range"] = expected_speed_range(case)
    e.native_values["impact_speed_range"] = expected_speed_range(case, design=True)
    for key in ("theta", "phi", "h", "f_p", "mu", "alpha", "x_L", "m_c", "m_p"):
        # What the range passes to SPEED_RANGE: the spread, else the input; "" (a blank
        # argument, the preset) where both are blank.
        spread = dict(case.spreads).get(key)
        val[f"range_{key}"] = [spread if spread is not None else getattr(case, key)]
    val["model_version"] = pt.__version__
    return e


def expected_speed_range(case: ReconstructionCase, *, design: bool = False) -> list[float]:
    """The core's range for the case's spreads (text in the case's units), the case's values
    elsewhere: the add-in's Monte Carlo (its samples and seed), or with ``design`` the range
    on the case's stored design (``speed_range_on_design``)."""
    from pedthrow.uncertainty import DESIGN_NAMES, latin_hypercube, speed_range_on_design

    S, L, M = _factors(case.units)
    scale = {"throw": L, "h": L, "x_L": L, "m_c": M, "m_p": M}
    params = _si_params(case)
    if case.spread_preset:
        for name, spread in pt.SPREAD_PRESETS[case.spread_preset].items():
            if params[name] is None and name not in dict(case.spreads):
                params[name] = spread
    s_p = case.throw * L
    for key, text in case.spreads:
        d = pt.parse_distribution(text)
        d = d * scale.get(key, 1.0) if isinstance(d, float) else d.scaled(scale.get(key, 1.0))
        if key == "throw":
            s_p = d
        else:
            params[key] = d
    qs = (case.percentiles[0], 50.0, case.percentiles[1])
    if design:
        u = latin_hypercube(case.draws, DESIGN_NAMES, case.design_seed)
        r = speed_range_on_design(s_p, u, collision=case.collision, percentiles=qs, **params)
    else:
        r = pt.speed_range(s_p, collision=case.collision, n=case.samples, seed=case.seed,
                           percentiles=qs, **params)
    return [r.low / S, r.median / S, r.high / S]


def expected_throw_table(units="km/h", first=10.0, step=5.0, overrides=None) -> Expected:
    S, L, M = _factors(units)
    overrides = overrides or {}
    scale = {"h": L, "x_L": L, "m_c": M, "m_p": M}
    speeds = first + np.arange(throw_table.ROWS) * step
    e = Expected()
    e.values["table_speed"] = list(speeds)
    for c in throw_table.COLLISIONS:
        params = {k: v * scale.get(k, 1.0) for (col, k), v in overrides.items() if col == c}
        e.values[f"{c}_throw"] = list(pt.throw_distance(speeds * S, collision=c, **params) / L)
    for key in ("evans-smith", "happer"):
        e.values[f"index_throw_{key.replace('-', '_')}"] = list(
            pt.index_throw_distance(speeds * S, coefficients=key) / L)
    e.values["model_version"] = pt.__version__
    return e


def expected_paper_tables() -> Expected:
    e = Expected()
    rows = pt.TABLE_2
    coeffs = []
    for row in rows:
        p = row.parameters()
        kw = {k: p[k] for k in ("theta", "h", "f_p", "alpha", "m_c", "m_p")}
        coeffs.append((row, p, pt.reconstruction_coefficients(collision=row.collision,
                                                              x_L=0.0, **kw)))
    e.values["table2_A"] = [c.A for _, _, c in coeffs]
    e.values["table2_fph"] = [c.B for _, _, c in coeffs]  # Eq 16 with x_L = 0: f_p h
    e.values["table2_A_deviation"] = [c.A - r.A for r, _, c in coeffs]
    e.values["table2_x_L_implied"] = [r.B - c.B for r, _, c in coeffs]
    e.values["table2_alpha_implied"] = [c.A_p * (p["m_c"] + p["m_p"]) / (r.A * p["m_c"])
                                        for r, p, c in coeffs]
    e.values["model_version"] = pt.__version__
    return e


def expected_friction(units="m/s", rows=None, height=None) -> Expected:
    S, L, _ = _factors(units)
    rows = friction.example_rows(units) if rows is None else rows
    if height is None:  # the template's default: 0.1 m in the units system, 4 decimals
        height = round(from_si(friction.EXAMPLE_H, UNIT_SYSTEMS[units]["length"]), 4)
    h = height * L
    drag, corrected = [], []
    for i in range(friction.ROWS):
        if i < len(rows):
            v, s = rows[i][0] * S, rows[i][1] * L
            drag.append(pt.hill_drag(v, s))
            corrected.append(pt.hill_fp(v, s, h=h))
        else:
            drag.append(None)
            corrected.append(None)
    e = Expected()
    e.values["drag_eq19"], e.values["drag_eq21"] = drag, corrected
    e.values["mean_drag_eq19"] = float(np.mean([d for d in drag if d is not None]))
    e.values["mean_drag_eq21"] = float(np.mean([d for d in corrected if d is not None]))
    e.values["model_version"] = pt.__version__
    return e


@dataclass
class Generated:
    path: Path
    expected: Expected


def _generate(directory: Path) -> dict[str, Generated]:
    directory.mkdir(parents=True, exist_ok=True)
    out = {}
    for key, case in RECON_CASES.items():
        path = directory / f"reconstruction-{key}.xlsx"
        reconstruction.write(path, case)
        out[f"reconstruction-{key}"] = Generated(path, expected_reconstruction(case))
    for key, kwargs in THROW_CASES.items():
        path = directory / f"throw-table-{key}.xlsx"
        throw_table.write(path, **kwargs)
        out[f"throw-table-{key}"] = Generated(path, expected_throw_table(**kwargs))
    path = directory / "reconstruction-mixed-case.xlsx"  # text inputs as a user may type them
    reconstruction.write(path, RECON_CASES["wrap-kmh"])
    wb = openpyxl.load_workbook(path)
    for name, text in (("input_units", " KM/H "), ("input_collision", "Wrap ")):
        ((sheet, coord),) = _cells_of(wb, name)
        wb[sheet][coord] = text
    wb.save(path)
    out["reconstruction-mixed-case"] = Generated(path, out["reconstruction-wrap-kmh"].expected)
    path = directory / "paper-tables.xlsx"
    paper_tables.write(path)
    out["paper-tables"] = Generated(path, expected_paper_tables())
    for key, kwargs in FRICTION_CASES.items():
        path = directory / f"friction-{key}.xlsx"
        friction.write(path, **kwargs)
        out[f"friction-{key}"] = Generated(path, expected_friction(**kwargs))
    return out


# The fixtures ``generated`` (the workbooks of :func:`_generate`) and ``formulas_values`` (those
# of FORMULAS_KEYS computed by the formulas package, :func:`compute_formulas_values`) are
# tests/conftest.py's: one instance for this module and tests/test_workbooks_evidence.py.


# -- reading cells back ------------------------------------------------------------------
@functools.cache
def _workbook(path: Path):
    """The generated workbook at ``path`` as openpyxl reads it, loaded once for the tests
    that read it (none changes it)."""
    return openpyxl.load_workbook(path)


def _cells_of(wb, name):
    """[(sheet title, 'B7'), ...] of a defined name."""
    cells = []
    for sheet, ref in wb.defined_names[name].destinations:
        block = wb[sheet][ref.replace("$", "")]
        if isinstance(block, tuple):
            cells += [(sheet, c.coordinate) for row in block for c in row]
        else:
            cells.append((sheet, block.coordinate))
    return cells


def _formula_cells(wb):
    """{(sheet, coordinate): formula text} of every formula cell."""
    out = {}
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for cell in row:
                if isinstance(cell.value, str) and cell.value.startswith("="):
                    out[(ws.title, cell.coordinate)] = cell.value
    return out


def _twins(wb):
    """Names X with a twin X_native (the UDF cell and its built-in twin)."""
    return sorted(n for n in wb.defined_names if f"{n}_native" in wb.defined_names)


def _is_error(value):
    return isinstance(value, str) and value.startswith("#")


def _close(actual, expected, rel):
    if isinstance(expected, str):
        return actual == expected
    return (isinstance(actual, (int, float)) and not isinstance(actual, bool)
            and math.isclose(actual, expected, rel_tol=rel, abs_tol=ABS_ZERO))


def _check_values(values, wb, gen: Generated, names, rel, *, native: bool):
    """Compare the engine's values of ``names`` (+ "_native" if native) with the core;
    returns a list of failures (empty: all good)."""
    failures = []
    for base in names:
        if base not in gen.expected.values:
            continue
        name = f"{base}_native" if native else base
        expected = gen.expected.values[base]
        if native:
            expected = gen.expected.native_values.get(base, expected)
        expected = expected if isinstance(expected, list) else [expected]
        cells = _cells_of(wb, name)
        assert len(cells) == len(expected), name
        for cell, want in zip(cells, expected, strict=True):
            got = values[cell]
            if native and base in gen.expected.native_na or want is None and base.startswith(
                    "curve"):
                if not (got == "#N/A"):
                    failures.append(f"{name} {cell}: {got!r}, meant to be #N/A")
            elif want is None:
                if got not in (None, ""):
                    failures.append(f"{name} {cell}: {got!r}, meant to be empty")
            elif not _close(got, want, rel):
                failures.append(f"{name} {cell}: {got!r} != core {want!r}")
    return failures


# -- structure (openpyxl) ----------------------------------------------------------------
def test_write_workbooks_writes_every_template(tmp_path):
    paths = write_workbooks(tmp_path / "new")
    assert [p.name for p in paths] == list(TEMPLATES)
    for path in paths:
        wb = openpyxl.load_workbook(path, read_only=True)  # the Draws sheet: 300,000 cells
        assert wb.sheetnames[-1] == "About"
        with zipfile.ZipFile(path) as archive:  # plain .xlsx: no macros
            names = archive.namelist()
            assert not any("vbaProject" in n for n in names)
            assert "macroEnabled" not in archive.read("[Content_Types].xml").decode()
            # each sheet's stated extent reaches its last row: a reader that trusts it
            # (openpyxl's read-only mode, and pandas through it) reads every row
            for name in names:
                if name.startswith("xl/worksheets/sheet"):
                    xml = archive.read(name).decode("utf-8")
                    last = re.findall(r'<row r="(\d+)"', xml)[-1]
                    extent = re.search(r'<dimension ref="[A-Z]+\d+:[A-Z]+(\d+)"', xml)
                    assert extent and extent.group(1) == last, (path.name, name)


def test_command_line_writes_into_the_named_folder(tmp_path):
    done = subprocess.run([sys.executable, "-m", "pedthrow_workbooks", str(tmp_path / "x")],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (tmp_path / "x").iterdir()) == sorted(TEMPLATES)
    blocker = tmp_path / "file"
    blocker.write_text("")
    done = subprocess.run([sys.executable, "-m", "pedthrow_workbooks", str(blocker / "x")],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1


def test_generated_formulas_have_no_cached_values(generated):
    # What an engine reads back from these cells must have been computed by that engine.
    for gen in generated.values():
        wb = openpyxl.load_workbook(gen.path, data_only=True)
        formulas = _formula_cells(_workbook(gen.path))
        assert formulas
        assert all(wb[s][c].value is None for s, c in formulas)


def test_formulas_within_excel_limits(generated):
    # Excel refuses a formula over 8192 characters or with a text literal over 255, and reads
    # -x^2 as (-x)^2: the generator writes no unary minus at all.
    for gen in generated.values():
        for cell, text in _formula_cells(_workbook(gen.path)).items():
            assert len(text) <= 8192, cell
            assert all(len(literal) <= 255 for literal in re.findall(r'"([^"]*)"', text)), cell
            code = re.sub(r'"(?:[^"]|"")*"', '""', text)  # outside text literals
            assert not re.search(r'(^=|[(,=<>*/^+&-])-', code), (cell, text)


@pytest.mark.parametrize("key", ["reconstruction-wrap-kmh", "throw-table-kmh", "paper-tables",
                                 "friction-ms"])
def test_every_udf_cell_has_a_named_native_twin(generated, key):
    wb = _workbook(generated[key].path)
    formulas = _formula_cells(wb)
    named = {cell: name for name in wb.defined_names for cell in _cells_of(wb, name)}
    udf_cells = {cell for cell, text in formulas.items() if UDF_CALL.search(text)
                 and cell[0] not in ADDIN_ONLY_SHEETS}
    assert udf_cells
    for cell in udf_cells:
        name = named.get(cell)
        assert name, f"UDF cell {cell} has no defined name"
        assert f"{name}_native" in wb.defined_names, name
        twin = _cells_of(wb, f"{name}_native")
        assert len(twin) == len(_cells_of(wb, name))
        assert all(not UDF_CALL.search(formulas[c]) for c in twin), f"{name}_native uses a UDF"


def test_no_defined_name_is_also_a_function_name(generated):
    # OOXML stores an add-in function call like a defined name, so a workbook name equal to
    # a UDF's (names are case-insensitive) would shadow it: LibreOffice already misreads
    # VEHICLE_SPEED(...) as the name vehicle_speed (Err:509). Hence impact_speed, not
    # vehicle_speed, for the speed cell.
    functions = {n.upper() for n in UDF_NAMES} | {n.upper() for n in EXCEL_FUNCTIONS}
    for gen in generated.values():
        names = {n.upper() for n in _workbook(gen.path).defined_names}
        assert not names & functions


def test_reconstruction_names_inputs_validations_notes(generated):
    wb = _workbook(generated["reconstruction-wrap-kmh"].path)
    ws = wb["Reconstruction"]
    for name in ("impact_speed", "impact_speed_native", "coeff_A", "coeff_A_native",
                 "coeff_B", "coeff_B_native", "drag_index", "drag_index_native",
                 "index_speed_happer_native", "searle_min_speed_native",
                 "searle_max_speed_native", "native_status"):
        assert name in wb.defined_names
        assert wb.defined_names[name].localSheetId is None  # workbook-scoped
    inputs = [n for n in wb.defined_names if n.startswith("input_")]
    assert {"input_units", "input_collision", "input_throw", "input_theta", "input_phi",
            "input_h", "input_f_p", "input_mu", "input_alpha", "input_x_L", "input_m_c",
            "input_m_p"} <= set(inputs)
    validated = {}
    for dv in ws.data_validations.dataValidation:
        for rng in dv.sqref.ranges:
            validated[rng.coord] = dv
    for name in inputs:
        (_, coord), = _cells_of(wb, name)
        cell = ws[coord]
        assert cell.protection.locked is False, name
        assert cell.comment is not None and cell.comment.text, name
        dv = validated[coord]
        assert dv.showErrorMessage and dv.errorStyle == "stop" and dv.allow_blank, name
    (_, units), = _cells_of(wb, "input_units")
    assert validated[units].type == "list" and validated[units].formula1 == '"m/s,km/h,mph"'
    (_, theta), = _cells_of(wb, "input_theta")
    assert f"AND({theta}>=(0-60.0),{theta}<=60.0)" in validated[theta].formula1  # DOMAINS
    (_, f_p), = _cells_of(wb, "input_f_p")
    assert f"{f_p}>0" in validated[f_p].formula1 and "used_phi" in validated[f_p].formula1
    # Formulas are locked, the sheet is protected without a password.
    for name in ("impact_speed", "impact_speed_native", "used_theta", "eq17_speed_si"):
        assert ws[_cells_of(wb, name)[0][1]].protection.locked is True
    assert ws.protection.sheet is True and not ws.protection.password
    # Number formats: speeds to 0.1, A and B to 0.01 like Table 2.
    assert ws[_cells_of(wb, "impact_speed")[0][1]].number_format == "0.0"
    assert ws[_cells_of(wb, "coeff_A_native")[0][1]].number_format == "0.00"


# The model's domain (README): value accepted, value refused; the f_p row with a 5 deg grade
# (tan 5 deg = 0.0875).
DOMAIN = {
    "input_throw": ([0.0, 18.78, -0.01], []),  # any number: the minimum throw bounds it
    "input_theta": ([-60.0, 0.0, 60.0], [60.5, -61.0, 90.0, -90.0]),
    "input_phi": ([-10.0, 10.0], [90.0, -95.0]),
    # 5.5 is inside 5 m in ft: a validation holds only the bounds of every units system,
    # the built-in column refuses 5.5 m (tests/test_workbooks_sources.py probes both)
    "input_h": ([0.0, 1.0, 5.0, 5.5], [-0.1]),
    "input_f_p": ([0.09, 0.74], [0.08, 0.0, -0.7]),
    "input_mu": ([0.0, 0.5], [-0.1]),
    "input_alpha": ([0.5, 1.3, 2.0], [0.0, -1.0, 2.5]),
    "input_x_L": ([0.0, 1.0], [-0.5]),
    "input_m_c": ([1.0, 1125.0], [0.0]),
    "input_m_p": ([1.0, 65.0], [0.0, -65.0]),
    "input_trial_speed": ([0.0, 50.0], [-1.0]),
}


def test_reconstruction_validations_enforce_the_domain(generated):
    # Each custom validation formula, compiled by the formulas package and evaluated as Excel
    # evaluates it when a value is typed: TRUE accepts, FALSE or an error refuses.
    import formulas

    _register_cell_function()
    wb = _workbook(generated["reconstruction-wrap-kmh"].path)
    ws = wb["Reconstruction"]
    rules = {rng.coord: dv for dv in ws.data_validations.dataValidation
             for rng in dv.sqref.ranges}
    for name, (accepted, refused) in DOMAIN.items():
        (_, coord), = _cells_of(wb, name)
        dv = rules[coord]
        assert dv.type == "custom", name
        check = formulas.Parser().ast("=" + dv.formula1)[1].compile()
        inputs = list(check.inputs)
        assert coord in inputs, name

        def verdict(value, inputs=inputs, check=check, coord=coord):
            args = [value if i == coord else 5.0 for i in inputs]  # used_phi = 5 deg
            result = np.asarray(check(*args)).ravel()[0]
            return result is True or result is np.True_

        assert all(verdict(v) for v in accepted), (name, accepted)
        assert not any(verdict(v) for v in refused), (name, refused)
        assert not verdict("n/a"), name


def test_every_sheet_is_protected_and_printable(generated):
    for gen in generated.values():
        wb = _workbook(gen.path)
        for ws in wb.worksheets:
            assert ws.protection.sheet is True and not ws.protection.password, ws.title
            assert ws.print_area, ws.title
            assert str(ws.page_setup.paperSize) == ws.PAPERSIZE_A4
            assert ws.page_setup.fitToWidth == 1 and ws.sheet_properties.pageSetUpPr.fitToPage
            for row in ws.iter_rows():
                for cell in row:
                    if cell.protection.locked is False:
                        assert cell.fill.fgColor.rgb.endswith("FFF2CC"), (ws.title, cell)


def test_charts(generated):
    wb = _workbook(generated["reconstruction-wrap-kmh"].path)
    charts = wb["Reconstruction"]._charts
    assert [c.tagname for c in charts] == ["scatterChart", "barChart"]
    curve, case = charts[0].series
    assert "$B$" in curve.xVal.numRef.f and "$A$" in curve.yVal.numRef.f
    names = {n: wb.defined_names[n].attr_text for n in ("marker_throw", "marker_speed")}
    assert case.xVal.numRef.f == names["marker_throw"]
    assert case.yVal.numRef.f == names["marker_speed"]
    # the histogram of the built-in range: the counts and centres of its bins
    (bars,) = charts[1].series
    assert bars.val.numRef.f == wb.defined_names["histogram_counts"].attr_text
    assert bars.cat.numRef.f == wb.defined_names["histogram_centres"].attr_text
    wb = _workbook(generated["throw-table-kmh"].path)
    (chart,) = wb["Throw table"]._charts
    assert len(chart.series) == 4


def test_about_sheet_cites_the_paper_and_the_equations(generated):
    wb = _workbook(generated["reconstruction-wrap-kmh"].path)
    text = " ".join(str(c.value) for row in wb["About"].iter_rows() for c in row if c.value)
    assert "SAE Technical Paper 2001-01-0898" in text
    for eq in ("Eq 17", "Eq 13", "Eq 12", "Eqs 15, 18", "Eq 16", "Searle"):
        assert eq in text
    assert "safeguarded Newton steps" in text and "Latin hypercube" in text


def test_headers_carry_units(generated):
    wb = _workbook(generated["throw-table-kmh"].path)
    ws = wb["Throw table"]
    (_, first), = _cells_of(wb, "table_speed")[:1]
    header_row = ws[first].row - 1
    headers = [c.value for c in ws[header_row] if c.value]
    assert len(headers) == 9
    assert all("speed_unit" in h or "length_unit" in h for h in headers)


# -- formulas package: the UDF names bound to the add-in -----------------------------------
def _register_cell_function():
    """The formulas package has no CELL: give it the answer of Excel for the web, which has
    no CELL("format") either (#VALUE!), so that the templates' date checks (wrapped in
    IFERROR) read "cannot tell" there, as the templates say."""
    import formulas
    from formulas.functions import Error, wrap_ranges_func

    registry = formulas.get_functions()
    if "CELL" not in registry:
        registry["CELL"] = wrap_ranges_func(lambda *args: Error.errors["#VALUE!"])


def _bind_addin():
    import formulas
    import schedula as sh
    from formulas.functions import Error, wrap_func
    from formulas.ranges import Ranges
    from formulas.tokens.operand import XlError

    _register_cell_function()

    def cell(x):
        if x is sh.EMPTY:
            return None
        if isinstance(x, XlError):
            return str(x)
        if isinstance(x, (bool, np.bool_)):
            return bool(x)
        if isinstance(x, (int, float, np.integer, np.floating)):
            return float(x)
        return x

    def argument(a):
        if isinstance(a, Ranges):
            a = a.value
        if isinstance(a, np.ndarray):
            if a.size == 1:
                return cell(a.ravel()[0])
            return [[cell(x) for x in row] for row in a.tolist()]
        return cell(a)

    def result(r):
        if isinstance(r, list):
            return np.array([[result(x) for x in row] for row in r], dtype=object)
        if isinstance(r, str) and r.startswith("#"):
            return Error.errors.get(str(r), Error.errors["#VALUE!"])
        return r

    def adapt(function):
        def excel_call(*args):
            return result(function(*map(argument, args)))
        # formulas' own wrapper: resolves Ranges to values, waits for uncomputed inputs.
        return wrap_func(excel_call)

    registry = formulas.get_functions()
    saved = {name: registry.get(name) for name in EXCEL_FUNCTIONS}
    for name, function in EXCEL_FUNCTIONS.items():
        registry[name] = adapt(function)
    return registry, saved


def compute_formulas_values(generated) -> dict:
    """The workbooks of FORMULAS_KEYS computed by the formulas package with the add-in
    bound: {key: {(sheet, coordinate): value}}.

    Compiling a workbook's formulas is nine tenths of the package's time. Two workbooks
    with the same formulas, defined names and sheets (one template written for two cases:
    the Reconstruction cases, the throw tables) differ only in constant cells, and a model
    computes any values of its constant cells: the second is the first's model calculated
    with the cells where the two differ as inputs. That gave every one of the second's
    cells exactly as its own compilation did (2,969 and 494 cells, checked when this was
    written), in a tenth of the time."""
    import formulas

    registry, saved = _bind_addin()
    try:
        out, models = {}, {}
        for key in FORMULAS_KEYS:
            gen = generated[key]
            wb = _workbook(gen.path)
            signature, constants = _formulas_and_constants(wb)
            if signature in models:
                path, model, base = models[signature]
                changed = {k: constants.get(k) for k in set(base) | set(constants)
                           if base.get(k) != constants.get(k)}
                solution = model.calculate(inputs={
                    f"'[{path.name}]{sheet.upper()}'!{cell}": _formulas_input(value)
                    for (sheet, cell), value in changed.items()})
            else:
                path, model = gen.path, formulas.ExcelModel().loads(str(gen.path)).finish()
                models[signature] = (path, model, constants)
                solution = model.calculate()
            values = {}
            prefix = f"'[{path.name}]".upper()
            for ref, ranges in solution.items():
                ref_upper = ref.upper()
                if not ref_upper.startswith(prefix) or "!" not in ref:
                    continue
                sheet_part, coord = ref.rsplit("!", 1)
                sheet = sheet_part[len(prefix):].strip("'")
                values.update(_array_cells(sheet, coord, ranges))
            titles = {t.upper(): t for t in wb.sheetnames}
            out[key] = {(titles[s], c): v for (s, c), v in values.items() if s in titles}
        return out
    finally:
        _restore(registry, saved)


def _formulas_and_constants(wb):
    """(what the values of ``wb`` are computed by: its sheets, defined names and formulas,
    array formulas with their ranges; {(sheet, cell): value} of its other cells)."""
    from openpyxl.worksheet.formula import ArrayFormula

    formulas_, constants = [], {}
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for cell in row:
                value = cell.value
                if isinstance(value, ArrayFormula):
                    formulas_.append((ws.title, cell.coordinate, value.text, value.ref))
                elif isinstance(value, str) and value.startswith("="):
                    formulas_.append((ws.title, cell.coordinate, value, None))
                elif value is not None:
                    constants[(ws.title, cell.coordinate)] = value
    names = tuple(sorted((n, d.attr_text) for n, d in wb.defined_names.items()))
    return (tuple(wb.sheetnames), names, tuple(formulas_)), constants


def _formulas_input(value):
    """A constant cell's value as the formulas package reads it from a file (a float to 15
    decimals), or its empty cell."""
    import schedula as sh

    if value is None:
        return sh.EMPTY
    return round(value, 15) if isinstance(value, float) else value


def _array_cells(sheet, coord, ranges):
    """{(sheet, cell): value} of one solution entry: a single cell, or the cells of an array
    formula's block (SPEED_RANGE and THROW_FIT fill a row); other ranges (those formulas
    read) are skipped, their cells have entries of their own."""
    from openpyxl.utils.cell import get_column_letter, range_boundaries

    if ":" not in coord:
        return {(sheet, coord): _plain(np.asarray(ranges.value).ravel()[0])}
    block = np.asarray(ranges.value)
    min_col, min_row, max_col, max_row = range_boundaries(coord)
    if block.shape != (max_row - min_row + 1, max_col - min_col + 1):
        return {}
    return {(sheet, f"{get_column_letter(min_col + j)}{min_row + i}"): _plain(block[i, j])
            for i in range(block.shape[0]) for j in range(block.shape[1])}


def _restore(registry, saved):
    for name, function in saved.items():
        if function is None:
            registry.pop(name, None)
        else:
            registry[name] = function


def _plain(v):
    import schedula as sh
    from formulas.tokens.operand import XlError

    if v is sh.EMPTY:
        return None
    if isinstance(v, XlError):
        return str(v)
    if isinstance(v, (np.bool_, bool)):
        return bool(v)
    if isinstance(v, (np.integer, np.floating, int, float)):
        return float(v)
    return v


@pytest.mark.parametrize("key", FORMULAS_KEYS)
def test_formulas_udf_equals_native_twin_and_core(generated, formulas_values, key):
    gen = generated[key]
    values = formulas_values[key]
    wb = _workbook(gen.path)
    twins = _twins(wb)
    assert twins
    natives = sorted({n[: -len("_native")] for n in wb.defined_names if n.endswith("_native")})
    failures = _check_values(values, wb, gen, twins, REL_FORMULAS, native=False)
    failures += _check_values(values, wb, gen, natives, REL_FORMULAS, native=True)
    # UDF and twin against each other where both are numbers (they check each other); the
    # range is random in the add-in and on a stored design built in: compared with the core.
    for name in set(twins) - set(gen.expected.native_values):
        for udf, nat in zip(_cells_of(wb, name), _cells_of(wb, f"{name}_native"), strict=True):
            a, b = values[udf], values[nat]
            if isinstance(a, float) and isinstance(b, float):
                if not math.isclose(a, b, rel_tol=REL_FORMULAS, abs_tol=ABS_ZERO):
                    failures.append(f"{name} {udf} {a!r} vs twin {nat} {b!r}")
    assert not failures, "\n".join(failures)
    # Every twin has a core expectation: nothing was left unchecked.
    assert set(twins) <= set(gen.expected.values)


@pytest.mark.parametrize("key", FORMULAS_KEYS)
def test_formulas_no_unintended_errors(generated, formulas_values, key):
    gen = generated[key]
    values = formulas_values[key]
    wb = _workbook(gen.path)
    allowed = _allowed_errors(wb, gen)
    errors = {cell: values.get(cell) for cell in _formula_cells(wb)
              if _is_error(values.get(cell)) and cell not in allowed}
    assert not errors


def _expected_blank_cells(wb, gen: Generated):
    cells = set()
    for base, want in gen.expected.values.items():
        if isinstance(want, list) and not base.startswith("curve"):
            for name in (base, f"{base}_native"):
                if name in wb.defined_names:
                    cells |= {c for c, w in zip(_cells_of(wb, name), want, strict=True)
                              if w is None}
    return cells


def test_text_inputs_read_like_the_addin(generated, libreoffice_values):
    # The add-in ignores case and surrounding blanks in text arguments; the built-in twin
    # must read " KM/H " and "Wrap " the same way, or the two columns would part (the
    # workbook "reconstruction-mixed-case": wrap-kmh with those two cells edited).
    gen = generated["reconstruction-wrap-kmh"]
    wb = _workbook(generated["reconstruction-mixed-case"].path)
    values = _lo_values(libreoffice_values["reconstruction-mixed-case"])
    for name in ("impact_speed_native", "coeff_A_native", "searle_max_speed_native"):
        (cell,) = _cells_of(wb, name)
        base = name.removesuffix("_native")
        assert _close(values[cell], gen.expected.values[base], REL_LIBREOFFICE), name
    udf = EXCEL_FUNCTIONS["VEHICLE_SPEED"](18.78, "Wrap ", units=" KM/H ")
    assert _close(udf, gen.expected.values["impact_speed"], REL_FORMULAS)


def _allowed_errors(wb, gen: Generated):
    """Cells meant to be errors: the built-in cells the expectations list as #N/A, and the
    cell that holds the error a refused built-in cell shows (#VALUE! or #NUM!)."""
    allowed = set()
    if "native_refusal" in wb.defined_names:
        allowed |= set(_cells_of(wb, "native_refusal"))
    for base in gen.expected.native_na:
        allowed |= set(_cells_of(wb, f"{base}_native"))
    return allowed


# -- LibreOffice: the independent engine ---------------------------------------------------
def _require_libreoffice():
    """Skip where LibreOffice is missing on a developer's machine; in CI, fail."""
    if libreoffice.soffice() is None:
        if os.environ.get("CI"):
            pytest.fail("LibreOffice (soffice) is missing in CI: .ci/run installs "
                        "libreoffice-calc-nogui")
        pytest.skip("LibreOffice (soffice) is not installed (apt-get install "
                    "libreoffice-calc-nogui); CI runs this test")


@pytest.fixture(scope="session")
def libreoffice_values(generated, tmp_path_factory):
    """Each generated workbook opened, recalculated and saved by LibreOffice Calc (one
    LibreOffice start for all), read back with openpyxl: {key: workbook with values}."""
    _require_libreoffice()
    out_dir = tmp_path_factory.mktemp("libreoffice")
    keys = list(generated)
    outputs = libreoffice.convert([generated[k].path for k in keys], out_dir)
    return {k: openpyxl.load_workbook(p, data_only=True) for k, p in zip(keys, outputs,
                                                                       strict=True)}


@functools.cache  # each workbook's values read once for the tests that compare them
def _lo_values(wb_values):
    return {(ws.title, c.coordinate): c.value for ws in wb_values.worksheets
            for row in ws.iter_rows() for c in row}


@pytest.mark.parametrize("key", ALL_KEYS)
def test_libreoffice_native_cells_equal_the_core(generated, libreoffice_values, key):
    gen = generated[key]
    wb = _workbook(gen.path)
    values = _lo_values(libreoffice_values[key])
    natives = sorted({n[: -len("_native")] for n in wb.defined_names if n.endswith("_native")})
    failures = _check_values(values, wb, gen, natives, REL_LIBREOFFICE, native=True)
    assert not failures, "\n".join(failures)
    checked = [n for n in natives if n in gen.expected.values]
    assert len(checked) >= 3


@pytest.mark.parametrize("key", ALL_KEYS)
def test_libreoffice_no_native_cell_is_an_error(generated, libreoffice_values, key):
    gen = generated[key]
    wb = _workbook(gen.path)
    values = _lo_values(libreoffice_values[key])
    formulas = _formula_cells(wb)
    # The add-in's cells: those that call a UDF, and those named as a UDF result (the mean
    # of a UDF column calls none itself).
    udf_cells = {cell for cell, text in formulas.items() if UDF_CALL.search(text)}
    udf_cells |= {cell for name in _twins(wb) for cell in _cells_of(wb, name)}
    allowed = _allowed_errors(wb, gen)
    # LibreOffice computed every formula (openpyxl wrote none of these values); only the
    # formulas that are meant to show an empty text ("" for a blank input row) read back
    # as empty.
    blank = _expected_blank_cells(wb, gen)
    blank |= {cell for cell, text in formulas.items() if '""' in text}  # may show ""
    missing = [cell for cell in formulas if values.get(cell) is None and cell not in blank]
    assert not missing
    errors = {cell: values[cell] for cell in formulas
              if cell not in udf_cells and cell not in allowed and _is_error(values[cell])}
    assert not errors
    # Without the add-in the UDF cells are errors: proof that no value was made up.
    assert all(_is_error(values[cell]) for cell in udf_cells - blank)


def test_render_command_prints_the_reconstruction_to_pdf_and_png(tmp_path):
    _require_libreoffice()
    if shutil.which("pdftoppm") is None and not os.environ.get("CI"):
        pytest.skip("pdftoppm (poppler-utils) is not installed; CI runs this test")
    done = subprocess.run([sys.executable, "-m", "pedthrow_workbooks.render", str(tmp_path)],
                          capture_output=True, text=True, check=False, timeout=300)
    assert done.returncode == 0, done.stderr
    printed = [Path(line) for line in done.stdout.split()]
    pdf = tmp_path / "pedthrow-reconstruction.pdf"
    first = tmp_path / "pedthrow-reconstruction-1.png"
    assert pdf in printed and first in printed
    assert pdf.read_bytes().startswith(b"%PDF")
    assert tmp_path / "pedthrow-fitting-1.png" in printed  # the Fitting template
    png = first.read_bytes()
    assert png.startswith(b"\x89PNG")
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert width > height > 500  # an A4 landscape page at 110 dpi: 1286 x 909


def test_libreoffice_status_line_says_how_the_builtin_column_solved(generated,
                                                                    libreoffice_values):
    status = {}
    for key in RECON_CASES:
        wb = _workbook(generated[f"reconstruction-{key}"].path)
        (cell,) = _cells_of(wb, "native_status")
        status[key] = _lo_values(libreoffice_values[f"reconstruction-{key}"])[cell]
    assert all(s.startswith("Built-in: exact inverse of Eqs 1-10") for s in status.values())
    for key in ("wrap-kmh", "forward-mph", "wrap-fast", "wrap-slow"):
        assert "Eq 17 is exact here" in status[key], key
    for key in ("uphill", "sticking", "mu-not-fp"):
        assert "Eq 17 alone does not hold here" in status[key], key


@pytest.mark.parametrize("key", [k for k in FORMULAS_KEYS if k.startswith("reconstruction")])
def test_formulas_package_agrees_with_libreoffice(generated, formulas_values,
                                                   libreoffice_values, key):
    # Every built-in cell (not the add-in's, not those that read the add-in's) of the
    # workbooks both engines computed: the same number to 1e-12 (LibreOffice's 15 digits, and
    # the solver's settled iterates, which may differ by the 1e-14 at which it stops), the
    # same text, the same truth value; an error in one is an error in the other.
    gen = generated[key]
    wb = _workbook(gen.path)
    formulas = _formula_cells(wb)
    udf = {c for c, t in formulas.items() if UDF_CALL.search(t)}
    udf |= {c for name in _twins(wb) for c in _cells_of(wb, name)}
    reads_udf = re.compile(r"\b(" + "|".join(map(re.escape, _twins(wb)))
                           + r"|marker_speed)\b")
    # The solvers' intermediate steps are left out: LibreOffice rounds the difference of two
    # numbers within ~1e-15 of each other to 0, so a residual the formulas package has as
    # -7e-15 is 0 there, and the brackets and steps after it differ; the speeds they settle
    # on (the named results) do not.
    steps = set()
    for name in wb.defined_names:
        if name.startswith("solver_speed"):
            ((sheet, last),) = _cells_of(wb, name)
            row = int(re.sub(r"[A-Z]", "", last))
            steps |= {(sheet, f"{col}{r}") for col in "BCDEFGJKLM"
                      for r in range(row - reconstruction.solver.NEWTON_STEPS, row + 1)}
    lo, fo = _lo_values(libreoffice_values[key]), formulas_values[key]
    failures = []
    compared = 0
    for cell, text in formulas.items():
        if (cell in udf or cell in steps or reads_udf.search(text)
                or cell[0] in ("About", "Draws")):
            continue
        a, b = fo.get(cell), lo.get(cell)
        compared += 1
        if isinstance(b, (int, float)) and not isinstance(b, bool):
            if not (isinstance(a, float) and math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-13)):
                failures.append(f"{cell}: formulas {a!r}, LibreOffice {b!r}")
        elif _is_error(b) or _is_error(a):
            if not (_is_error(a) and _is_error(b)):
                failures.append(f"{cell}: formulas {a!r}, LibreOffice {b!r}")
        elif (a or None) != (b or None):
            failures.append(f"{cell}: formulas {a!r}, LibreOffice {b!r}")
    # and the Draws sheet's speeds
    for cell in _cells_of(wb, "draw_speeds"):
        a, b = fo.get(cell), lo.get(cell)
        compared += 1
        if not (isinstance(a, float) and isinstance(b, float)
                and math.isclose(a, b, rel_tol=1e-12)):
            failures.append(f"{cell}: formulas {a!r}, LibreOffice {b!r}")
    assert compared > 300
    assert not failures, "\n".join(failures[:20])
