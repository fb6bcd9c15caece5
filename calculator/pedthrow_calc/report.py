"""The case report: ``pedthrow report`` and the window's *Save report...*.

A PDF of a few pages (A4 or Letter), or one HTML file with its figures embedded, that an
expert can attach to a written report: the inputs and where each came from, the impact speed
with its range and how the range was obtained, what the other accepted methods give for the
same throw, a one-at-a-time sensitivity, the figures, the equations used, the model's
assumptions and limits, and references.

Every number comes from the calculator's own calls, the ones ``pedthrow range ... --json``
and ``pedthrow speed ... --json`` print: :func:`pedthrow_calc.analysis.compute_range` (the
Monte Carlo range and the sensitivity) and :func:`pedthrow_calc.analysis.compute_speed` (the
exact inverse and its comparisons, at every input's central value and at f_p = 0.70 and
0.80), all for one :class:`~pedthrow_calc.case.Case`. :func:`compute_report` collects them in
a :class:`ReportCase`; :func:`document` says what the report shows, as a list of blocks (a
section is a heading and its blocks there; a table is a :class:`~pedthrow_calc.layout.Table`
of rows); :func:`write_report` lays it out (:mod:`pedthrow_calc.layout`: fpdf2 for the PDF)
and writes the file whole or not at all (:func:`pedthrow_calc.files.write_atomically`).

The file is reproducible: the same inputs give the same bytes but for the creation date,
which is the time of the run or, when the environment variable ``SOURCE_DATE_EPOCH`` is set
(https://reproducible-builds.org/specs/source-date-epoch/), that time.

matplotlib and fpdf2 are imported only when the report is written, so :func:`compute_report`
(and the window's logic, :mod:`pedthrow_calc.form`) can be used without them.
"""

from __future__ import annotations

import datetime as _dt
import math
import shlex
import unicodedata
from dataclasses import dataclass
from pathlib import Path

import pedthrow as pt

from . import layout as lay
from . import published, startup
from .analysis import (
    F_P_BOUNDS,
    VALIDATED_SPEED,
    CaseResult,
    RangeResult,
    SpeedResult,
    case_curves,
    compute_range,
    compute_speed,
    eq17,
)
from .case import (
    MODEL_PARAMETERS,
    SD_FORM,
    Case,
    Draws,
    InputError,
    Units,
    ordinal,
    percentile_label,
    quiet_numerics,
)
from .files import write_atomically
from .text import (
    band_text,
    conditioning_in,
    format_value,
    percentile_tag,
    sensitivity_rows,
    unit_label,
)

__all__ = [
    "DEFAULT_SPREADS",
    "PAPER_SIZES",
    "REPORT_SUFFIXES",
    "ReportCase",
    "check_output",
    "check_target",
    "compute_report",
    "document",
    "report_of",
    "report_format",
    "write_document",
    "write_report",
]

DEFAULT_SPREADS = {"f_p": "0.20", "theta": "0.80"}
"""Spreads of a report given none: the standard deviations of the paper's Fig 6 (f_p ~
N(0.80, 0.20), theta ~ N(4.21, 0.80), theta read in degrees), as normals around the case's
own values. The window starts with the same; the report says so in its inputs."""

PAPER_SIZES = {"a4": (210.0, 297.0), "letter": (215.9, 279.4)}
"""Page sizes, [mm]."""

REPORT_SUFFIXES = {".pdf": "pdf", ".html": "html", ".htm": "html"}

TITLE = "Impact speed from pedestrian throw distance"
SUBTITLE = ("Brach & Han throw model, SAE 2001-01-0898: the exact inverse with a Monte Carlo "
            "range, the accepted comparisons and a sensitivity")

_COLLISION_NAMES = {"wrap": "adult wrap collision", "forward": "child forward projection"}

# Where each preset value comes from, as the paper states it (parameters.py gives the same).
_PRESET_SOURCES = {
    ("wrap", "theta"): "average fitted launch angle of the adult reconstructions (text beside "
                       "Table 2: 5.9°)",
    ("forward", "theta"): "Table 1 (forward projection)",
    ("wrap", "h"): "Table 1 (adult)",
    ("forward", "h"): "Table 1 (child, forward projection)",
    ("wrap", "m_p"): "Table 1 (adult)",
    ("forward", "m_p"): "Table 1 (child)",
    ("wrap", "x_L"): "Table 1, Fig 3: bilinear in speed; the four numbers are the paper's, "
                     "the shape between them is this program's reading",
    ("forward", "x_L"): "Table 1 (forward projection)",
    "phi": "Table 1",
    "f_p": "Hill's tests corrected for the ground impact, Eq 21 (Table 1: 0.7 to 0.8)",
    "mu": "Table 1: μ = f_p",
    "alpha": "Table 1",
    "m_c": "Table 1",
    "g": "conventional value (the paper states none)",
}
_SPREAD_PRESET_SOURCES = {
    "fig6": "Fig 6: the paper's Monte Carlo sample, f_p ~ N(0.80, 0.20), θ ~ N(4.21, 0.80), "
            "read in degrees (the paper gives θ's no unit)",
}

SYMBOLS = {"throw": "s_p", "theta": "θ", "phi": "φ", "h": "h", "f_p": "f_p", "mu": "μ",
           "alpha": "α", "m_c": "m_c", "m_p": "m_p", "x_L": "x_L", "g": "g"}
"""The paper's symbol of each input, as the report prints it."""

EQUATION_NOTE = (
    "Equation numbers are the paper's. In the gravity terms of Eqs 4-7 the paper's text "
    "prints the launch angle θ where this program writes the road grade φ; the reading "
    "changes the throw on a flat road whenever θ ≠ 0 "
    "(docs/model.md, 'Gravity on a graded road'). The speed is the exact inverse of "
    "Eqs 1-10 (solved numerically; s_p increases with v_c0, so the root is unique), not "
    "Eq 17."
)

EQUATIONS = (
    # (number, mathtext for matplotlib, what it is)
    ("1", r"$s_p = x_L + R + s$", "throw: travel to secondary impact, flight, slide"),
    ("2, 3", r"$v_{p0} = \alpha\, v'_{c0}, \quad v'_{c0} = \dfrac{m_c}{m_c + m_p}\, v_{c0}$",
     "launch speed; vehicle speed after the primary impact (momentum)"),
    ("5", r"$t_R = \dfrac{v_{p0}\sin\theta + \sqrt{v_{p0}^2 \sin^2\theta + 2 g h \cos\phi}}"
          r"{g \cos\phi}$", "flight time"),
    ("4", r"$R = v_{p0} \cos\theta\; t_R - \dfrac{1}{2}\, g \sin\phi\; t_R^2$", "flight range"),
    ("6, 7", r"$v_{pRx} = v_{p0}\cos\theta - g\sin\phi\; t_R, \quad "
             r"v_{pRy} = v_{p0}\sin\theta - g\cos\phi\; t_R$", "velocity at ground impact"),
    ("8, 9", r"$v'_{pRy} = 0, \quad v'_{pRx} = v_{pRx} + \mu\, v_{pRy}$"
             r"$\;\;$(not past zero: the body sticks)", "inelastic ground impact, Coulomb"),
    ("10", r"$s = \dfrac{(v'_{pRx})^2}{2 g\, (f_p \cos\phi + \sin\phi)}$", "slide to rest"),
    ("Fig 3", r"$x_L = x_1$ for $v_{c0} \leq v_1$, linear to $x_2$ at $v_2$, $x_2$ above",
     "wrap: x1 = 0.5 m, x2 = 1.5 m, v1 = 5 m/s, v2 = 20 m/s"),
    ("12, 13", r"$s_p = c_1\, (v_{c0} + c_2)^2, \quad f_{eq} = \dfrac{v_{c0}^2}{2 g s_p}$",
     "throw-distance index (Evans & Smith; Happer et al.)"),
    ("15, 16", r"$A_p = \sqrt{\dfrac{2 f_p g}{f_p^2 \sin^2\theta + f_p \sin 2\theta + "
               r"\cos^2\theta}}, \quad B = x_L + f_p h$", "reconstruction form (φ ≈ 0)"),
    ("17, 18", r"$v_{c0} = A \sqrt{s_p - B}, \quad A = A_p \dfrac{m_c + m_p}{\alpha\, m_c}$",
     "flat road, μ = f_p, constant x_L, no sticking"),
    ("Searle", r"$v_{min} = \sqrt{\dfrac{2 \mu g (s_p - \mu h)}{1 + \mu^2}}, \quad "
               r"v_{max} = \sqrt{2 \mu g (s_p - \mu h)}$", "bounds on the launch speed"),
)

ASSUMPTIONS = (
    "The model is planar. The paper means it for wrap collisions (primary and secondary "
    "impact), forward projection (primary impact only), roof vaults and somersaults, and its "
    "Fig 3 x_L \"does allow\" the last two to be modelled, but it does not treat them in any "
    "depth: the presets, the comparisons and this report are for wrap and forward "
    "projection. A carry phase on the hood is not considered; fender vaults are not among "
    "the collisions the model is meant for.",
    "The flight is free flight under gravity without air drag; the ground impact is a single "
    "perfectly inelastic impact with Coulomb friction of impulse ratio μ, taken equal to "
    "f_p as in the paper (there is no information on which to establish any other value); "
    "the pedestrian then slides to rest with drag factor f_p.",
    "Where the friction impulse at ground impact would reverse the body's motion "
    "(μ|v_pRy| ≥ |v_pRx|), this program stops it instead: the body sticks, the slide is "
    "zero, and the reconstruction form Eqs 14-17 does not hold (the throw can then be "
    "shorter than B).",
    "On a grade the gravity terms of Eqs 4-7 use the road grade φ (positive uphill); with "
    "φ = 0 they reduce to the paper's Eq 20. Eq 12, Searle's bounds and Eq 17 are flat-road "
    "formulas; the exact inverse includes the grade.",
    "x_L of Fig 3 (wrap) is read as flat at x1 up to v1, linear to x2 at v2, flat after; the "
    "paper calls the function to some extent arbitrary and in need of experimental "
    "verification. Forward projection has x_L = 0.",
    "The paper finds 0.7 ≤ f_p ≤ 0.8 appropriate for asphalt from Hill's tests corrected "
    "for the ground impact (average 0.74); others measured lower values (Fricke 0.45-0.65, "
    "Bratten about 0.5). The speeds at f_p = 0.70 and 0.80 show that span.",
    "The paper compared the model with 14 sets of staged tests and reconstructions (Table 2) "
    "and found wide scatter: for example, deviations of the throw from the fitted index "
    "curve with a standard deviation of 3.12 m (Hill's data, Fig 5) and 3.42 m (Schneider's, "
    "Fig 6). The range here covers only the spreads given; a spread of the throw is one way "
    "to include such scatter.",
    "The numbers are only as good as the parameters put in: quote the range, the spreads, "
    "the seed and the number of draws with the speed.",
)

REFERENCES = (
    "Brach, R. M. and Han, I., \"Throw Model for Frontal Pedestrian Collisions\", SAE "
    "Technical Paper 2001-01-0898, 2001. doi:10.4271/2001-01-0898",
    "Evans, A. K. and Smith, R., \"Vehicle speed calculation from pedestrian throw "
    "distance\", Proc. IMechE Part D 213, 441-448, 1999.",
    "Happer, A. et al., \"Comprehensive Analysis Method for Vehicle/Pedestrian Collisions\", "
    "SAE Technical Paper 2000-01-0846, 2000.",
    "Searle, J. A. and Searle, A., \"The Trajectories of Pedestrians, Motorcycles, "
    "Motorcyclists, etc., Following a Road Accident\", SAE Technical Paper 831622, 1983.",
    "Hill, G. S., \"Calculations of vehicle speed from pedestrian throw\", Impact, "
    "Spring 1994.",
)



def report_format(path) -> str:
    """``"pdf"`` or ``"html"`` from the file name's suffix; InputError otherwise."""
    suffix = Path(str(path)).suffix.lower()
    if suffix not in REPORT_SUFFIXES:
        raise InputError("-o", f"must name a .pdf or .html file (got {str(path)!r})")
    return REPORT_SUFFIXES[suffix]


def check_target(path) -> str:
    """The report's format from ``path``, after checking that its folder exists: a bad file
    name fails before anything is computed. InputError naming ``-o`` otherwise."""
    kind = report_format(path)
    folder = Path(str(path)).parent
    if str(folder) and not folder.is_dir():
        raise InputError("-o", f"cannot write {str(path)!r}: the folder {str(folder)!r} does "
                         "not exist")
    return kind


_NOT_TEXT = {"Cc": "a control character", "Cf": "an invisible format character",
             "Cs": "a lone surrogate", "Co": "a private-use character",
             "Cn": "an unassigned code point", "Zl": "a line break", "Zp": "a paragraph break"}
"""Unicode categories a case reference may not hold: it is one line of printable text."""


def _named(chars) -> str:
    return ", ".join(f"{c!r} (U+{ord(c):04X})" if unicodedata.category(c)[0] != "C"
                     else f"U+{ord(c):04X}" for c in chars)


def case_reference_text(text) -> str:
    """The user's case reference (``--case``) as the report prints it: one line of
    printable text, at most 200 characters, blanks folded, in Unicode's composed form (NFC).

    InputError naming ``--case`` for a control or format character (a tab, a line break, a
    bidirectional override), and for a character the report's font cannot set
    (:func:`pedthrow_calc.layout.unrenderable`: a CJK character, right-to-left script): the
    report would show a box or a reversed word in its place."""
    raw = unicodedata.normalize("NFC", str(text or ""))
    hidden = list(dict.fromkeys(c for c in raw if unicodedata.category(c) in _NOT_TEXT))
    if hidden:
        kinds = sorted({_NOT_TEXT[unicodedata.category(c)] for c in hidden})
        raise InputError("--case", f"must be one line of printable text: it holds "
                         f"{' and '.join(kinds)}, {_named(hidden[:8])}"
                         f"{' ...' if len(hidden) > 8 else ''}")
    reference = " ".join(raw.split())
    if len(reference) > 200:
        raise InputError("--case", f"must be at most 200 characters (got {len(reference)})")
    try:
        missing = lay.unrenderable(reference)
    except ImportError:  # no matplotlib: no report can be written, and says so itself
        missing = []
    if missing:
        raise InputError("--case", f"the report's font (DejaVu Sans) cannot set "
                         f"{_named(missing[:8])}{' ...' if len(missing) > 8 else ''}: it has no "
                         "glyph for them or they are written right to left; write the "
                         "reference in Latin, Greek or Cyrillic letters, digits and "
                         "punctuation")
    return reference


def _report_date() -> _dt.datetime:
    """The time of the report: now, or SOURCE_DATE_EPOCH (reproducible builds; the values it
    may take: :func:`pedthrow_calc.startup.read_epoch`)."""
    try:
        return startup.report_date()
    except startup.SettingError as exc:
        raise InputError(exc.parameter, exc.message) from None


def _speed(value, units: Units) -> str:
    return format_value(value, units.speed)


def report_date() -> _dt.datetime:
    """The time a report is dated (now, or SOURCE_DATE_EPOCH), for the other reports of the
    calculator (:mod:`pedthrow_calc.evidence_report`): one rule for every report."""
    return _report_date()


# ------------------------------------------------------------------------------ the data


@dataclass
class InputRow:
    """One input of the report: the throw or a model parameter."""

    name: str
    symbol: str
    label: str
    value_text: str
    status: str  # "given", "preset", "spread centre", "fig6 mean" ...
    source: str
    spread: str  # the distribution in user units, or "fixed"


@dataclass
class ComparisonRow:
    """One row of the comparison table (speed in the user's unit)."""

    method: str
    equation: str
    value: float | None
    kind: str  # "vehicle" or "launch": what the speed is the speed of
    note: str


@dataclass
class ReportCase(CaseResult):
    """Everything a report shows, in the user's units; built by :func:`compute_report`."""

    case: Case
    range_result: RangeResult
    central: SpeedResult
    bounds: list  # (f_p, SpeedResult or None, reason)
    eq17: dict
    inputs: list
    comparisons: list
    notes: list
    curves: dict
    case_reference: str
    date: _dt.datetime
    versions: dict
    default_spreads: bool
    command: str
    track_record: object = None  # pedthrow_calc.published.TrackRecord: the published tests

    @property
    def speed(self) -> float:
        """Impact speed at every input's central value, exact inverse [user speed unit]."""
        return self.central.speed

    def percentile_rows(self) -> list[tuple[str, float]]:
        """(name of the percentile, speed [user unit]) for every percentile asked for."""
        r = self.range_result.result
        rows = []
        for q, v in zip(r.percentiles, r.speeds, strict=True):
            tag = percentile_tag(q, r.percentiles)
            name = f"{ordinal(q)} percentile" + (f" ({tag})" if tag else "")
            rows.append((name, self.range_result.speed(float(v))))
        return rows

    def sensitivity_rows(self) -> list[dict]:
        """The one-at-a-time rows, spread parameters first ordered by effect (the speed
        difference between the parameter's high and low value), then the fixed ones by
        the size of their elasticity."""
        rows = [dict(r) for r in sensitivity_rows(self.range_result)]
        for r in rows:
            spread = math.isfinite(r["speed_low"]) and math.isfinite(r["speed_high"])
            r["effect"] = abs(r["speed_high"] - r["speed_low"]) if spread else math.nan
            r["spread"] = spread
        spread_rows = sorted((r for r in rows if r["spread"]), key=lambda r: -r["effect"])
        fixed_rows = sorted((r for r in rows if not r["spread"]),
                            key=lambda r: -abs(r["elasticity"]))
        return spread_rows + fixed_rows


def _inputs(case: Case, default_spreads: bool) -> list[InputRow]:
    """The input table: every input's value, status, source and spread."""
    u = case.units
    # a spread given as an sd is a normal around the value (given or preset): the value's
    # source is that of the value; a whole distribution sets the value by its centre
    centred = {name for name, text in case.spread_typed.items()
               if not SD_FORM.match(str(text))}
    preset = case.preset
    preset_names = set()
    if preset:
        preset_names = {name for name in pt.SPREAD_PRESETS[preset] if name not in case.given}
    shown = pt.resolve_parameters(case.collision, **case.spread_centres)
    throw_spread = case.spread_texts.get("throw", "fixed")
    rows = [InputRow(name="throw", symbol="s_p", label="throw distance",
                     value_text=format_value(case.throw, u.length, digits=6),
                     status="given", source="measured (the case)",
                     spread=throw_spread + (" (given)" if "throw" in case.spread_texts
                                            else ""))]
    for spec in MODEL_PARAMETERS:
        name = spec.name
        value = shown[name]
        unit = unit_label(u, spec.kind, typeset=True)
        spread = case.spread_texts.get(name, "fixed")
        if name in preset_names:
            spread = spread.removesuffix(f" ({preset} preset)")
        if isinstance(value, pt.BilinearXL):
            text = (f"{format_value(u.from_si(value.x1, 'length'), u.length, digits=6)} up to "
                    f"{format_value(u.from_si(value.v1, 'speed'), u.speed, digits=6)}, "
                    f"{format_value(u.from_si(value.x2, 'length'), u.length, digits=6)} from "
                    f"{format_value(u.from_si(value.v2, 'speed'), u.speed, digits=6)}")
        else:
            text = format_value(u.from_si(float(value), spec.kind), unit, digits=6)
        if name in case.given:
            status, source = "given", "the user"
        elif name in preset_names:
            status, source = f"{preset} mean", _SPREAD_PRESET_SOURCES[preset]
        elif name in centred:
            status, source = "spread centre", "the centre of the spread given"
        else:
            status = "preset"
            source = _PRESET_SOURCES.get((case.collision, name), _PRESET_SOURCES.get(name, ""))
            if name == "mu":
                status = "= f_p"
        if name in preset_names:
            spread_source = f"{preset} preset"
        elif default_spreads and name in DEFAULT_SPREADS:
            spread_source = "default"
        elif name in case.spread_texts:
            spread_source = "given"
        else:
            spread_source = ""
        if name == "mu" and "mu" not in case.spreads and "mu" not in case.given and \
                "f_p" in case.spreads:
            spread = "follows f_p"
        rows.append(InputRow(
            name=name, symbol=SYMBOLS[name], label=spec.label, value_text=text,
            status=status, source=source,
            spread=f"{spread} ({spread_source})" if spread_source else spread))
    return rows


def _comparisons(central: SpeedResult, eq: dict, units: Units) -> list[ComparisonRow]:
    c = central
    rows = [ComparisonRow("Brach & Han, exact inverse", "Eqs 1-10", c.speed, "vehicle",
                          "the model solved for the speed, every input at its central value")]
    if eq["holds"]:
        note = (f"A = {units.from_si(eq['A'], 'recon_a'):.4g} {unit_label(units, 'recon_a')}, "
                f"B = {format_value(units.from_si(eq['B'], 'length'), units.length)}"
                + (f" ({eq['x_L_note']})" if eq["x_L_note"] else ""))
    else:
        note = f"does not hold: {eq['reason']}"
    rows.append(ComparisonRow("Brach & Han, Eq 17", "Eqs 15-18",
                              None if eq["value"] is None else units.from_si(eq["value"],
                                                                              "speed"),
                              "vehicle", note))
    for item in c.comparisons:
        value = None if item.value is None else units.from_si(item.value, item.kind)
        if item.key.startswith("index_"):
            coefficients = {"index_evans-smith": "c1 = 1/3.58² s²/m, c2 = 0",
                            "index_happer": "c1 = 1/3.53² s²/m, c2 = 0.72 m/s"}[item.key]
            note = coefficients if value is not None else item.reason
            rows.append(ComparisonRow(f"index, {item.label.split(', ')[1]}", "Eq 12", value,
                                      "vehicle", note))
        else:
            which = "minimum" if item.key == "searle_min" else "maximum"
            note = ("pedestrian launch speed; h and μ of the model"
                    if value is not None else item.reason)
            rows.append(ComparisonRow(f"Searle, {which}", "Searle 1983", value, "launch",
                                      note))
    rows.append(ComparisonRow("Brach & Han, launch v_p0", "Eq 2",
                              units.from_si(float(c.components.v_p0), "speed"), "launch",
                              "compare with Searle's bounds"))
    return rows


def _notes(rng: RangeResult, central: SpeedResult, default_spreads: bool) -> list[str]:
    """What the reader must know about this case, from the results' attributes."""
    notes = []
    case = rng.case
    r = rng.result
    if default_spreads:
        notes.append("No spread was given: the spreads marked 'default' are the standard "
                     "deviations of the paper's Fig 6 (f_p 0.20, θ 0.80, read in degrees) "
                     "around the case's values.")
    if central.stuck:
        notes.append("At the central values the body sticks at ground impact (the Coulomb "
                     "limit of Eq 9): there is no slide, and Eqs 14-17 do not hold.")
    if case.collision != "wrap":
        notes.append("The Eq 12 index coefficients were fitted to adult wrap collisions.")
    if float(central.case.parameters["phi"]) != 0.0:
        notes.append("Eq 12, Searle's bounds and Eq 17 assume a flat road; the exact "
                     "inverse includes the grade.")
    if "f_p" in case.spread_texts and "mu" not in case.spread_texts and \
            "mu" not in case.given:
        notes.append("μ follows f_p draw by draw (Table 1: μ = f_p).")
    if r.high > VALIDATED_SPEED:
        notes.append(f"The range reaches above {VALIDATED_SPEED:g} m/s "
                     f"({VALIDATED_SPEED * 3.6:g} km/h), pedthrow's caution threshold; the "
                     "paper's text does not state the speeds its test data cover.")
    if r.ill_conditioned:
        notes.append(f"{r.ill_conditioned:,} of the {r.n:,} draws landed where the throw "
                     "does not determine the speed (1 cm of throw moving it by more than "
                     "1 m/s): they are given no speed and left out of the percentiles, the "
                     "mean, the sd and Figure 2.")
    if r.truncated:
        notes.append("Draws outside a parameter's domain were redrawn from the normal "
                     "truncated to it: " + ", ".join(f"{k} {v:,}" for k, v in
                                                    r.truncated.items()) + ".")
    return notes


def _typed(value) -> str:
    """A value as the user typed it, for the command line: a number's own digits (a float's
    repr, which reads back as the same float), blanks folded, the typographic minus as '-';
    every such text reads back as the same number or distribution."""
    if isinstance(value, float | int) and not isinstance(value, bool):
        return repr(value)
    return " ".join(str(value).split()).replace("\u2212", "-")


def _command(case: Case, draws: Draws) -> str:
    """The ``pedthrow range`` command that prints the report's numbers as JSON: every value
    in it reads back as the value the report used (the percentiles by their exact labels,
    :func:`pedthrow_calc.case.percentile_label`), so that it gives the same numbers."""
    u = case.units
    words = ["pedthrow", "range", _typed(case.typed["throw"]), "--units", u.speed]
    if u.length != pt.units.UNIT_SYSTEMS[u.speed]["length"]:
        words += ["--length-units", u.length]
    if case.collision != "wrap":
        words += ["--collision", case.collision]
    for spec in MODEL_PARAMETERS:
        if spec.name in case.typed:
            words += [spec.option, _typed(case.typed[spec.name])]
    if case.bilinear is not None:
        words += ["--x-L-bilinear", *(_typed(x) for x in case.bilinear)]
    for name, text in case.spread_typed.items():
        words += ["--spread", f"{name}={_typed(text)}"]
    if case.preset:
        words += ["--preset", case.preset]
    words += ["--samples", str(draws.n), "--seed", str(draws.seed), "--percentiles",
              ",".join(percentile_label(q) for q in draws.percentiles), "--sensitivity",
              "--json"]
    return " ".join(shlex.quote(w) for w in words)


def ordered_spreads(spreads, preset: str | None = None) -> tuple[dict, bool]:
    """The spreads typed, in one order (the throw, then the parameters' order: the same
    spreads typed in another order give the same report), or :data:`DEFAULT_SPREADS` where
    neither spreads nor a preset are given; and whether they are the defaults."""
    from .case import SPREAD_NAMES

    spreads = {k: v for k, v in (spreads or {}).items() if v is not None and str(v).strip()}
    default = not spreads and not preset
    if default:
        spreads = dict(DEFAULT_SPREADS)
    return {name: spreads[name] for name in SPREAD_NAMES if name in spreads} | spreads, default


def compute_report(throw, *, units: Units, collision: str = "wrap", given=None,
                   bilinear=None, spreads=None, preset: str | None = None, samples=None,
                   seed=None, percentiles="5,50,95", case_reference: str = "",
                   date: _dt.datetime | None = None, throw_uncertainty=None) -> ReportCase:
    """Every number of the report for a measured throw ``throw`` [user length unit], the
    user's text read once into a case (:func:`pedthrow_calc.case.read_case`,
    :func:`~pedthrow_calc.case.read_spreads`) and reported by :func:`report_of`.

    The arguments are those of ``pedthrow report`` (``given``: model parameters as typed,
    user units; ``spreads``: name -> spread text; ``preset``: ``"fig6"``). With neither
    spreads nor a preset the report uses :data:`DEFAULT_SPREADS` and says so.
    ``case_reference`` is the user's reference, printed in the header.
    ``throw_uncertainty``: the half-width of the conditioning band as typed, user length
    unit (None: the core's 0.1 m). InputError naming the input for a bad case, before
    anything is drawn or written.
    """
    from .case import parse_number, read_case, read_draws, read_spreads

    spreads, default = ordered_spreads(spreads, preset)
    reference = case_reference_text(case_reference)
    case = read_case(units, collision, given, bilinear, throw=throw)
    draws = read_draws(samples, seed, percentiles)
    case = read_spreads(case, spreads, preset)
    u = None
    if throw_uncertainty is not None:
        u = units.to_si(parse_number(throw_uncertainty, "--throw-uncertainty",
                                     "throw_uncertainty", units.length), "length")
    return report_of(case, draws, reference=reference, default_spreads=default, date=date,
                     throw_uncertainty=u)


def report_of(case: Case, draws: Draws | None = None, *, reference: str = "",
              default_spreads: bool = False, date: _dt.datetime | None = None,
              throw_uncertainty: float | None = None) -> ReportCase:
    """Every number of the report for a case with spreads (:func:`ordered_spreads`,
    :func:`pedthrow_calc.case.read_spreads`): the range with its sensitivity, the exact
    inverse at the spreads' centres (with its conditioning for the throw +-
    ``throw_uncertainty`` [m], default 0.1 m) and at Table 1's f_p bounds, Eq 17, the
    curves. ``date`` defaults to now (or SOURCE_DATE_EPOCH). InputError naming the input for
    a bad case, before anything is drawn or written."""
    import numpy as np
    import scipy

    draws = draws or Draws()
    with quiet_numerics():
        rng = compute_range(case, draws, with_sensitivity=True, sample=True)
        centre = case.central
        central = compute_speed(centre, throw_uncertainty)
        if not math.isclose(central.speed_si, rng.result.deterministic, rel_tol=1e-9):
            raise RuntimeError(  # the two calls describe the same case: a bug if not
                f"internal inconsistency: exact inverse {central.speed_si!r} m/s against the "
                f"range's deterministic speed {rng.result.deterministic!r} m/s")
        bounds = []
        for f_p in F_P_BOUNDS:
            try:
                bounds.append((f_p, compute_speed(centre.with_given(f_p=f_p)), ""))
            except InputError as exc:
                bounds.append((f_p, None, exc.message))
        eq = eq17(central)
        v_top = max(rng.result.high, central.speed_si, *(
            c.speed_si for _, c, _ in bounds if c is not None))
        curves = case_curves(case.collision, centre.given, max(1.3 * v_top, 5.0))
    return ReportCase(
        case=case, range_result=rng, central=central, bounds=bounds, eq17=eq,
        inputs=_inputs(case, default_spreads),
        comparisons=_comparisons(central, eq, case.units),
        notes=_notes(rng, central, default_spreads), curves=curves,
        case_reference=reference, date=date or _report_date(),
        versions={"pedthrow": pt.__version__, "numpy": np.__version__,
                  "scipy": scipy.__version__},
        default_spreads=default_spreads, command=_command(case, draws),
        track_record=published.track_record(),
    )


# ------------------------------------------------------------------------------ the document


def _method_text(rep: ReportCase) -> str:
    r = rep.range_result.result
    levels = rep.range_result.sensitivity.levels
    return (
        f"Monte Carlo: {r.n:,} draws of the spread inputs, each parameter from its own "
        f"random stream of seed {r.seed} (pedthrow.speed_range; the same seed, pedthrow and "
        f"numpy versions give the same draws). Every draw is solved with the exact inverse "
        f"of Eqs 1-10; the percentiles are those of the {r.n - r.ill_conditioned:,} speeds "
        + (f"(the {r.ill_conditioned:,} draws the throw does not determine left out; "
           if r.ill_conditioned else "(") +
        f"linear interpolation between order statistics). The sensitivity moves one parameter at a "
        f"time to its {ordinal(levels[0])} and {ordinal(levels[1])} percentile, the "
        f"others at their central values (pedthrow.sensitivity); it ignores the combination "
        f"of spreads, which the Monte Carlo range includes."
    )


def summary_line(rep: ReportCase) -> str:
    """One line for the terminal: the speed and the range the report gives."""
    u = rep.units
    rng = rep.range_result
    r = rng.result
    qs = r.percentiles
    return (f"v_c0 = {_speed(rep.speed, u)}, range {_speed(rng.speed(r.low), u)} - "
            f"{_speed(rng.speed(r.median), u)} - "
            f"{_speed(rng.speed(r.high), u)} ({ordinal(min(qs))}-50th-"
            f"{ordinal(max(qs))} percentile, {r.n:,} draws, seed {r.seed})")


def _header_rows(rep: ReportCase) -> list[tuple[str, str]]:
    r = rep.range_result.result
    v = rep.versions
    return [
        ("case", rep.case_reference or "(no reference given: --case)"),
        ("date", rep.date.strftime("%Y-%m-%d")),
        ("collision", f"{_COLLISION_NAMES[rep.collision]} ({rep.collision} preset)"),
        ("units", f"speed {rep.units.speed}, length {rep.units.length}, mass "
                  f"{rep.units.mass}, angles in degrees"),
        ("Monte Carlo", f"{r.n:,} draws, seed {r.seed}"),
        ("software", f"pedthrow {v['pedthrow']}, numpy {v['numpy']}, scipy {v['scipy']}"),
    ]


def _result_table(rep: ReportCase) -> lay.Table:
    u = rep.units
    rng = rep.range_result
    r = rng.result
    rows = [["impact speed v_c0, exact inverse of Eqs 1-10", _speed(rep.speed, u),
             "every input at its central value"]]
    c = conditioning_in(u, rep.central)
    throw_u = format_value(c["throw_uncertainty"], u.length, digits=6)
    if c["dv_ds"] is None:
        rows.append([f"speeds for the throw ± {throw_u}", "n/a", c["reason"]])
    else:
        limit = f"{c['limit']:.4g} {c['dv_ds_unit']}"
        rows.append(["dv/ds_p, the speed change per unit of throw",
                     f"{c['dv_ds']:.3g} {c['dv_ds_unit']}",
                     f"the derivative of Eqs 1-10 at v_c0; refused above {limit}"])
        rows.append([f"speeds for the throw ± {throw_u}",
                     band_text(c["speed_low"], c["speed_high"], c["speed_change"], u.speed),
                     "exact inverse at s_p - u and s_p + u, the other inputs central"])
    for name, value in rep.percentile_rows():
        rows.append([f"range: {name}", _speed(value, u), ""])
    rows.append(["mean of the draws", _speed(rng.speed(r.mean), u), ""])
    rows.append(["standard deviation of the draws", _speed(rng.speed(r.sd), u), ""])
    if r.ill_conditioned:
        rows.append(["draws given no speed", f"{r.ill_conditioned:,} of {r.n:,}",
                     "the throw does not determine the speed there (dv/ds_p above "
                     f"{c['limit']:.4g} {c['dv_ds_unit']}): left out of the range, mean "
                     "and sd"])
    for f_p, case, reason in rep.bounds:
        label = f"deterministic speed at f_p = {f_p:.2f}"
        note = "Table 1's " + ("lower" if f_p == min(F_P_BOUNDS) else "upper") + " f_p"
        if case is None:
            rows.append([label, "n/a", reason])
        else:
            rows.append([label, _speed(case.speed, u), note + "; the other inputs central"])
    return lay.Table(None, rows, [3.0, 1.2, 2.8], ["left", "right", "left"], size=8.2,
                     numeric=(1,))


def _input_table(rep: ReportCase) -> lay.Table:
    header = ["input", "value", "status", "spread", "source of the value"]
    rows = [[f"{row.symbol} {row.label}", row.value_text, row.status, row.spread, row.source]
            for row in rep.inputs]
    return lay.Table(header, rows, [2.0, 1.05, 0.75, 1.45, 1.85], numeric=(1,))


def _comparison_table(rep: ReportCase) -> lay.Table:
    u = rep.units
    header = ["method", "equation", "speed", "of", "note"]
    rows = [[c.method, c.equation, _speed(c.value, u) if c.value is not None else "n/a",
             c.kind, c.note] for c in rep.comparisons]
    rows.append(["drag index f_eq", "Eq 13", format_value(rep.central.f_eq),
                 "", "v_c0² / (2 g s_p), at the exact inverse"])
    return lay.Table(header, rows, [1.75, 0.8, 0.85, 0.55, 2.6],
                     ["left", "left", "right", "left", "left"], size=7.6, numeric=(2,))


def _sensitivity_table(rep: ReportCase) -> lay.Table:
    u = rep.units
    lo, hi = rep.range_result.sensitivity.levels
    header = ["parameter", "value", f"{ordinal(lo)} - {ordinal(hi)} pct of the spread",
              "speed at low", "speed at high", "effect", "dv/dp", "elasticity"]
    rows = []
    for r in rep.sensitivity_rows():
        unit = {"deg": "°"}.get(r["unit"], r["unit"])
        per = f"{u.speed}/{unit}" if unit else u.speed
        if r["spread"]:
            span = (f"{format_value(r['low'], unit, digits=4)} - "
                    f"{format_value(r['high'], unit, digits=4)}")
            cells = [span, _speed(r["speed_low"], u), _speed(r["speed_high"], u),
                     _speed(r["effect"], u)]
        else:
            cells = ["fixed", "", "", ""]
        rows.append([SYMBOLS.get(r["parameter"], r["parameter"]),
                     format_value(r["value"], unit, digits=6), *cells,
                     f"{r['derivative']:.4g} {per}", f"{r['elasticity']:.3f}"])
    return lay.Table(header, rows, [0.75, 0.8, 1.3, 0.85, 0.85, 0.75, 1.1, 0.7],
                     ["left"] + ["right"] * 7, numeric=(1, 2, 3, 4, 5, 6, 7))


def document(rep: ReportCase) -> list:
    """What the report shows, in order: a list of :mod:`pedthrow_calc.layout` blocks. A
    section is a Heading and the blocks after it; the PDF and the HTML form both lay out
    this list."""
    from . import figure

    u = rep.units
    rng = rep.range_result
    r = rng.result
    low, high = rng.speed(r.low), rng.speed(r.high)
    qs = r.percentiles
    span = f"{ordinal(min(qs))}-{ordinal(max(qs))} percentile"

    def throw_speed(fig):
        ax = fig.add_axes([0.09, 0.12, 0.88, 0.8])
        figure.draw_throw_speed(ax, rep.curves, u, case=(rep.speed, rep.throw),
                                band=(low, high), band_label=f"range, {span}",
                                collision=rep.collision)

    def distribution(fig):
        ax = fig.add_axes([0.09, 0.15, 0.8, 0.75])
        figure.draw_distribution(ax, rng.speed(r.sample), rep.percentile_rows(), u,
                                 deterministic=rep.speed)

    blocks = [
        lay.KeyValues(_header_rows(rep)),
        lay.Heading("1  Result"),
        lay.Headline([(f"s_p = {format_value(rep.throw, u.length)}", 10, False, (0, 0, 0)),
                      (f"v_c0 = {_speed(rep.speed, u)}", 13, True, (0, 0, 0)),
                      (f"range {_speed(low, u)} - {_speed(high, u)}  ({span})", 9.5, True,
                       (138, 28, 28))]),
        _result_table(rep),
        lay.Paragraph(_method_text(rep)),
        lay.Paragraph(f"The same numbers as JSON: {rep.command}", size=7.0, grey=89),
        lay.Paragraph("How the method did on published tests. "
                      + published.sentence(rep.track_record, u.speed)),
        lay.Heading("2  Inputs"),
        _input_table(rep),
        lay.Heading("3  Comparison: other methods, the same throw"),
        _comparison_table(rep),
        lay.Paragraph("Searle's bounds and v_p0 are launch speeds of the pedestrian, equal to "
                      "the vehicle speed only for α = 1 and a negligible mass ratio "
                      "(Eqs 2, 3)."),
    ]
    if rep.notes:
        blocks += [lay.Paragraph("Notes on this case", size=8.2, grey=0, bold=True),
                   lay.Bullets(list(rep.notes), size=7.8)]
    blocks += [
        lay.Heading("4  Figures"),
        lay.Figure(throw_speed, 6.8, 3.4, alt="Figure 1: throw distance against impact speed",
                   caption=f"Figure 1. Throw distance against impact speed: the model at the "
                   f"central values (solid), at f_p = 0.70 and 0.80 (dashed), and the Eq 12 "
                   f"index curves (grey); the case at {format_value(rep.throw, u.length)} "
                   f"and {_speed(rep.speed, u)}, and the Monte Carlo range as a band."),
        lay.Figure(distribution, 6.8, 2.7,
                   alt="Figure 2: distribution of the Monte Carlo speeds",
                   caption=f"Figure 2. The {r.n - r.ill_conditioned:,} Monte Carlo speeds"
                   + (f" ({r.ill_conditioned:,} draws without a speed left out)"
                      if r.ill_conditioned else "")
                   + ": histogram (left scale) and cumulative fraction (right scale), the "
                   "percentiles marked."),
        lay.Heading("5  Sensitivity, one parameter at a time"),
        _sensitivity_table(rep),
    ]
    spread_rows = [row for row in rep.sensitivity_rows() if row["spread"]]
    if spread_rows:
        def bars(fig):
            ax = fig.add_axes([0.14, 0.3, 0.83, 0.62])
            figure.draw_sensitivity(ax, spread_rows, rep.central.speed, u,
                                    levels=rng.sensitivity.levels)

        blocks.append(lay.Figure(
            bars, 6.8, 0.75 + 0.32 * len(spread_rows), alt="Figure 3: one-at-a-time sensitivity",
            caption="Figure 3. Speed with each spread parameter at its low and high value (the "
            "others central), largest effect at the top; the line is the speed at the central "
            "values."))
    blocks += [
        lay.Paragraph("dv/dp: change of the speed per unit of the parameter; elasticity: % "
                      "change of the speed per % change of the parameter (central differences "
                      "of the exact inverse)."),
        lay.Heading("6  Equations used"),
        lay.Equations(list(EQUATIONS)),
        lay.Paragraph(EQUATION_NOTE),
        lay.Heading("7  Assumptions and limits"),
        lay.Bullets(list(ASSUMPTIONS)),
        lay.Heading("8  References"),
        lay.Bullets(list(REFERENCES)),
    ]
    return blocks


# ------------------------------------------------------------------------------ writing

_RC = {
    "font.family": "DejaVu Sans",
    "axes.titlesize": 9,
    "axes.labelsize": 8,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "legend.fontsize": 7,
    "axes.linewidth": 0.6,
    "path.simplify": False,
}


def check_output(path, paper: str) -> str:
    """The format of the report file ``path`` (:func:`check_target`) after checking ``paper``,
    ``"a4"`` or ``"letter"``: InputError naming ``-o`` or ``--paper``."""
    kind = check_target(path)
    if paper not in PAPER_SIZES:
        raise InputError("--paper", f"must be one of {', '.join(PAPER_SIZES)} (got {paper!r})")
    return kind


def write_document(path, kind: str, blocks_of, *, paper: str, heading: str, subtitle: str,
                   command: str, reference: str, date: _dt.datetime, version: str,
                   identity: str, keywords: str, subject: str,
                   html_footer: str | None = None) -> Path:
    """Write a report of the calculator to ``path`` whole or not at all; returns the path.

    ``kind`` is the file's format (:func:`check_output`); ``blocks_of()`` gives the blocks
    (:mod:`pedthrow_calc.layout`), called with the reports' figure style whatever the user's
    matplotlibrc says. The PDF is headed by ``heading`` and ``subtitle`` on ``paper`` with
    the footer ``pedthrow COMMAND · REFERENCE · DATE`` (the HTML's: ``html_footer``, or the
    same), its metadata from ``reference``, ``keywords``, ``subject`` and ``version``, and
    ``identity`` what makes its bytes its own (:func:`pedthrow_calc.layout.pdf_bytes`).
    OSError when the file cannot be written (the target is then unchanged)."""
    import logging

    import matplotlib

    footer = f"pedthrow {command}" + (f" · {reference}" if reference else "")
    footer += f" · {date.strftime('%Y-%m-%d')}"
    title = f"{heading}: {reference}" if reference else heading
    # fontTools, subsetting the embedded font, logs warnings about DejaVu's tables: stderr
    # carries errors only
    font_log = logging.getLogger("fontTools")
    level = font_log.level
    font_log.setLevel(logging.ERROR)
    try:
        with matplotlib.rc_context(), quiet_numerics():
            matplotlib.rcdefaults()  # the same report whatever the user's matplotlibrc says
            matplotlib.rcParams.update(_RC)
            blocks = blocks_of()
            if kind == "pdf":
                data = lay.pdf_bytes(
                    [lay.Paragraph(heading, size=16, bold=True, grey=0),
                     lay.Paragraph(subtitle, size=8.5, grey=64), *blocks],
                    size_mm=PAPER_SIZES[paper], footer=footer, date=date, identity=identity,
                    metadata={"title": title, "keywords": keywords, "subject": subject,
                              "creator": f"pedthrow {version} (pedthrow {command})"})
                with write_atomically(path, "wb") as handle:
                    handle.write(data)
            else:
                text = lay.html_text(blocks, title=title, heading=heading, subtitle=subtitle,
                                     generator=f"pedthrow {version}",
                                     footer=footer if html_footer is None else html_footer)
                with write_atomically(path, "w") as handle:
                    handle.write(text)
    finally:
        font_log.setLevel(level)
    return Path(path)


def write_report(path, rep: ReportCase, *, paper: str = "a4") -> Path:
    """Write the report to ``path`` (.pdf or .html) whole or not at all; returns the path.

    ``paper`` is ``"a4"`` or ``"letter"`` (PDF). InputError for a bad name or paper size;
    OSError when the file cannot be written (the target is then unchanged).
    """
    kind = check_output(path, paper)
    return write_document(
        path, kind, lambda: document(rep), paper=paper, heading=TITLE, subtitle=SUBTITLE,
        command="report", reference=rep.case_reference, date=rep.date,
        version=rep.versions["pedthrow"],
        identity=f"{rep.command}\n{rep.case_reference}\n{paper}\n{rep.versions}",
        keywords="pedestrian throw, impact speed, accident reconstruction",
        subject="Brach & Han throw model (SAE 2001-01-0898): impact speed, range, comparison "
                "and sensitivity",
        html_footer=f"pedthrow report · {rep.date.strftime('%Y-%m-%d')}")
