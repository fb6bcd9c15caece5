"""Excel functions (xlwings UDFs) over the pedthrow core.

Each Excel function is a ``def`` of its Excel name below, registered by ``@_excel(...)``
from the table of its arguments: that applies xlwings' decorators as xlwings documents them,
``@xw.func`` (its category in the function wizard) and one ``@xw.arg(name, doc=...)`` per
argument (the argument's wizard text, and ``ndim=2, err_to_str=True``: a cell or a range
arrives as a 2-D list, an error cell as its text, so that ``#N/A`` in an input is never
mistaken for an empty cell), after checking that the def's arguments are the table's, in
order. The function's docstring is its one-line description in the wizard (xlwings takes
``__doc__``; Excel allows 255 characters), so the numpydoc account of each function --
parameters with units and valid ranges, what it returns, the core function and equations it
calls -- is the comment block above its decorator (``inspect.getcomments`` reads it).

The shared parts are tables and one engine, called from each body: the argument texts are
the :class:`~pedthrow_xl._engine.Param` objects below (``THROW.doc`` ...), an engine's
``params`` are its function's table (``@_excel(*_E["THROW_DISTANCE"].params)``), and each body
hands its arguments, in order, to an engine object (:class:`~pedthrow_xl._engine.Udf` and
its variants, in ``ENGINES``) that reads the cells (:mod:`pedthrow_xl._cells`), broadcasts
them as Excel does, converts units, calls the core with ``errors="report"`` and returns per
cell a float, a boolean or an Excel error value (:class:`ExcelError`, a ``str`` equal to
``"#NUM!"``, ``"#VALUE!"`` or ``"#N/A"`` with a ``.reason``). No function raises.

Model arguments
---------------
The throw model's functions (THROW_DISTANCE, VEHICLE_SPEED, THROW_DETAILS,
SPEED_CONDITIONING, REST_GAP, MIN_THROW, SPEED_RANGE) share these, in this order; an omitted
argument or empty cell takes the ``collision`` preset (Table 1). Lengths are m (ft with units
"mph"), masses kg (lb).

collision : "wrap" (adult, default) or "forward" (child forward projection)
theta : launch angle above the road, deg; -60 <= theta <= 60 deg
h : centre-of-gravity height at launch, m; 0 <= h <= 5 m
f_p : pedestrian-road drag factor; f_p > 0, and tan|phi| <= 0.99 f_p on a grade
alpha : speed ratio, pedestrian launch speed / vehicle speed; 0 < alpha <= 2
phi : road grade, deg, + uphill; -90 < phi < 90 deg
x_L : travel between primary and secondary impact, m; x_L >= 0 m (blank: Fig 3 for wrap)
m_c, m_p : vehicle and pedestrian mass, kg; m_c > 0 kg, m_p > 0 kg, m_p <= m_c
mu : ground-impact impulse ratio; mu >= 0 (blank: equal to f_p)
units : "m/s" (default; m, kg), "km/h" (m, kg) or "mph" (ft, lb), for every input and result

The ranges are the core's (:data:`pedthrow.DOMAINS`); a value outside is ``#NUM!`` with the
core's reason, a wrong type (text, TRUE/FALSE, a date) ``#VALUE!``. A throw that does not
determine its speed (dv_c0/ds_p above :data:`pedthrow.CONDITIONING_LIMIT`, 100 m/s per m) is
``#NUM!`` in VEHICLE_SPEED and SPEED_CONDITIONING, naming what makes the throw flat.

Examples
--------
>>> round(VEHICLE_SPEED(18.78, units="km/h"), 1)     # README worked example, Eqs 1-10
55.6
>>> column = VEHICLE_SPEED([[18.78], [0.1], ["n/a"]])   # one column, one call
>>> round(column[0][0] * 3.6, 1), str(column[1][0]), str(column[2][0])  # per-cell errors
(55.6, '#NUM!', '#VALUE!')
>>> column[2][0].reason
"throw: text 'n/a' where a number belongs"

``SPEED_RANGE`` (one Monte Carlo case per cell: the model's arguments as numbers or
spread text, then ``units, samples, seed, preset, low_percentile, high_percentile``) and
``THROW_FIT(speeds, throws, collision, units, ...)`` (one row of fitted figures for a whole
data set, with ``THROW_FIT_HEADER`` and ``THROW_FIT_NOTES``):

>>> [round(v, 1) for v in SPEED_RANGE(18.78, f_p="N(0.80, 0.20)", theta="N(4.21, 0.80)",
...                                    units="km/h", samples=100_000, seed=1)[0]]  # Fig 6
[46.6, 58.4, 66.9]
>>> SPEED_RANGE(18.78, h="U(-0.1, 0.5)")[0][0].reason[:45]
"h ~ U(-0.1, 0.5) reaches outside h's domain ("
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
from typing import NamedTuple

import numpy as np
import pedthrow as pt
import xlwings as xw
from pedthrow.evidence import ESS_MIN
from pedthrow.fitting import UndeterminedFit
from pedthrow.units import UNIT_SYSTEMS

from ._cells import ExcelError, num_error, read_argument, value_error
from ._engine import UNIT_CHOICES, CaseUdf, DataUdf, Param, Udf, _fit
from ._evidence import NOT_FINITE, EvidenceUdf, finite, per_cell_values

__all__ = [
    "CATEGORY",
    "DEFAULT_SAMPLES",
    "DEFAULT_SEED",
    "ENGINES",
    "EXCEL_FUNCTIONS",
    "ExcelError",
    "SAMPLE_LIMITS",
]

CATEGORY = "pedthrow (Brach-Han throw)"
"""The function wizard's category for every function of the add-in."""

CELLS = {"ndim": 2, "err_to_str": True}
"""xlwings' conversion of every range argument: a 2-D list of rows, error cells as text."""
ONE_CELL = {"err_to_str": True}
"""xlwings' conversion of a single-cell argument (the headers' and PEDTHROW_REASON's name):
the value itself, an error cell as its text (xlwings would otherwise pass None, and an
``#N/A`` would read as a blank cell)."""



def _excel(*params: Param, cells: dict = CELLS):
    """xlwings' decorators of one Excel function, from the table of its arguments:
    ``@xw.func(category=CATEGORY)`` and, for each of ``params`` (the def's arguments, in its
    order: checked), ``@xw.arg(name, doc=..., **cells)``. Returns the function itself."""
    def register(function):
        names = list(inspect.signature(function).parameters)
        if names != [p.name for p in params]:
            raise TypeError(f"{function.__name__}: the def's arguments {names} are not those "
                            f"of its table {[p.name for p in params]}")
        for param in reversed(params):  # as the decorators written out apply, the last first
            function = xw.arg(param.name, doc=param.doc, **cells)(function)
        return xw.func(category=CATEGORY)(function)

    return register

_WRAP, _FWD = pt.PRESETS["wrap"], pt.PRESETS["forward"]
_LENGTH = "m, or ft with units \"mph\""
_SPEED = "m/s, km/h or mph as units says"
_MASS = "kg, or lb with units \"mph\""


def _by_collision(name: str, unit: str = "") -> str:
    return f"{_WRAP[name]:g}{unit} wrap, {_FWD[name]:g}{unit} forward"


# -- the arguments, each with its function-wizard text --------------------------------------
SPEED = Param("speed", f"Vehicle impact speed v_c0, {_SPEED}. A cell or a range.", "v_c0",
              "speed", required=True)
THROW = Param("throw", f"Measured throw distance s_p, first contact to rest, {_LENGTH}. "
              "A cell or a range.", "s_p", "length", required=True)
COLLISION = Param("collision", '"wrap" (adult, default) or "forward" (child forward '
                  "projection): presets every parameter left blank.", "collision",
                  choices={c: c for c in pt.COLLISION_TYPES})
THETA = Param("theta", f"Launch angle above the road, deg (blank: {_by_collision('theta')}).",
              "theta")
H = Param("h", f"Centre-of-gravity height at launch, {_LENGTH} (blank: "
          f"{_by_collision('h', ' m')}).", "h", "length")
F_P = Param("f_p", f"Pedestrian-road drag factor, dimensionless (blank: {_WRAP['f_p']:g}).", "f_p")
ALPHA = Param("alpha", "Speed ratio alpha, pedestrian launch speed / vehicle speed after "
              f"impact, dimensionless (blank: {_WRAP['alpha']:g}).", "alpha")
PHI = Param("phi", f"Road grade, deg, + uphill in the direction of travel (blank: "
            f"{_WRAP['phi']:g}).", "phi")
X_L = Param("x_L", f"Pedestrian travel between primary and secondary impact with the vehicle, "
            f"{_LENGTH} (blank: Fig 3 bilinear model for wrap, {_FWD['x_L']:g} forward).",
            "x_L", "length")
M_C = Param("m_c", f"Vehicle mass, {_MASS} (blank: {_WRAP['m_c']:g} kg).", "m_c", "mass")
M_P = Param("m_p", f"Pedestrian mass, {_MASS} (blank: {_by_collision('m_p', ' kg')}).",
            "m_p", "mass")
MU = Param("mu", "Ground-impact impulse ratio mu, dimensionless (blank: equal to f_p).", "mu")
UNITS = Param("units", '"m/s" (default: m/s, m, kg), "km/h" (km/h, m, kg) or "mph" '
              "(mph, ft, lb), for every input and result.", None, choices=UNIT_CHOICES)
MODEL = (COLLISION, THETA, H, F_P, ALPHA, PHI, X_L, M_C, M_P, MU)

RELEASE_SPEED = Param("release_speed", f"Pedestrian (dummy) release speed v_p0, {_SPEED}.",
                      "v_p0", "speed", required=True)
SLIDE = Param("slide", f"Slide distance from first ground contact to rest, {_LENGTH}.", "s",
              "length", required=True)
HEIGHT = Param("height", f"Release height of the body, {_LENGTH} (blank: 0.1 m, the release "
               "height of Hill's tests as the paper describes them).", "h", "length")
OPTIONAL_SPEED = Param("speed", f"Vehicle speed v_c0 at which to read x_L from Fig 3 (wrap "
                       f"with x_L blank), {_SPEED}.", "v_c0", "speed")
COEFFICIENTS = Param("coefficients", 'Coefficients of Eq 12: "evans-smith" (default, c1 = '
                     '1/3.58^2, c2 = 0) or "happer" (c1 = 1/3.53^2, c2 = 0.72 m/s).',
                     "coefficients", choices={c: c for c in pt.INDEX_COEFFICIENTS})
SEARLE_H = Param("h", f"Launch height H of the centre of gravity, {_LENGTH} (blank: "
                 f"{_WRAP['h']:g} m).", "h", "length", default=_WRAP["h"])
SEARLE_MU = Param("mu", "Searle's friction coefficient mu over flight and slide, "
                  f"dimensionless (blank: {_WRAP['f_p']:g}).", "mu", default=_WRAP["f_p"])
S_1 = Param("s_1", f"Vehicle travel at constant speed before braking, {_LENGTH} (blank: 0).",
            "s_1", "length")
A_2 = Param("a_2", "Vehicle braking deceleration, in g (blank: 0.5, Table 1).", "a_2")
OPTIONAL_THROW = Param("throw", f"Measured throw distance s_p, {_LENGTH} (blank: the model's "
                       "throw at speed).", "s_p", "length")
THROW_UNCERTAINTY = Param(
    "throw_uncertainty", f"Uncertainty u of the throw, +-, {_LENGTH} (blank: "
    f"{pt.THROW_UNCERTAINTY:g} m): the speeds of throw - u and throw + u.",
    "throw_uncertainty", "length")

# -- speed ranges (Monte Carlo) and fits to test data: their own arguments -------------------
DEFAULT_SAMPLES = 50_000
"""Samples of SPEED_RANGE when ``samples`` is blank: about 14-19 ms per call on a 2-core
machine, with the 5th percentile within about 0.09 km/h (1 sd over seeds) for the Fig 6
spreads at 18.78 m (README; measured with benchmarks/bench_addin.py)."""
DEFAULT_SEED = 1
"""Seed of SPEED_RANGE when ``seed`` is blank: a fixed seed, so that a sheet shows the same
range on every recalculation (the core's own default, a fresh seed, would change it)."""
SAMPLE_LIMITS = (1_000, 1_000_000)
"""Fewest samples (fewer make the 5th percentile a guess) and most (10^6 take about 0.2 s
here; more would stall Excel's recalculation and memory) of SPEED_RANGE."""
_SEED_LIMIT = 2**53  # whole numbers a worksheet cell holds exactly

_SPREAD_NOTE = ' A number, or a spread as text: "N(mean, sd)", "TN(mean, sd, low, high)", ' \
    '"U(low, high)".'


def _spread(param: Param, doc: str | None = None) -> Param:
    return dataclasses.replace(param, doc=(doc or param.doc) + _SPREAD_NOTE, spread=True)


RANGE_THROW = _spread(THROW, f"Measured throw distance s_p, first contact to rest, {_LENGTH}.")
RANGE_MODEL = (COLLISION, *(_spread(p) for p in MODEL[1:]))
SAMPLES = Param("samples", f"Number of Monte Carlo samples, {SAMPLE_LIMITS[0]:,} to "
                f"{SAMPLE_LIMITS[1]:,} (blank: {DEFAULT_SAMPLES:,}); the sampling error of the "
                "percentiles falls as 1/sqrt(samples).", "samples")
SEED = Param("seed", f"Seed of the random draws, a whole number >= 0 (blank: {DEFAULT_SEED}): "
             "the same seed gives the same range on every recalculation.", "seed")
PRESET = Param("preset", '"fig6": the paper\'s Fig 6 spreads, f_p ~ N(0.80, 0.20) and theta ~ '
               "N(4.21, 0.80), for those of the two left blank (blank: no preset).", "preset",
               choices={name.lower(): name for name in pt.SPREAD_PRESETS})
LOW_PERCENTILE = Param("low_percentile", "Percentile of the low speed, >= 0 and < 50 (blank: 5).",
                       "low_percentile")
HIGH_PERCENTILE = Param("high_percentile", "Percentile of the high speed, > 50 and <= 100 "
                        "(blank: 95).", "high_percentile")

_FIT_BOUNDS_F_P = pt.DEFAULT_FIT_BOUNDS["f_p"]
SPEEDS = Param("speeds", f"Measured impact speeds of the tests, {_SPEED}: a column or any "
               "range; rows blank in both speeds and throws are dropped.", "speeds", "speed",
               required=True)
THROWS = Param("throws", f"Measured throw distances of the same tests, {_LENGTH}, paired cell "
               "by cell with speeds.", "throws", "length", required=True)
FIT_COLLISION = Param("collision", '"wrap" (default: fits f_p and theta) or "forward" (fits '
                      "f_p and alpha); presets every parameter left blank.", "collision",
                      choices={c: c for c in pt.COLLISION_TYPES})
FIT_THETA = Param("theta", "Fixed launch angle, deg, for forward fits (blank: "
                  f"{_FWD['theta']:g}); wrap fits it: leave blank.", "theta")
FIT_ALPHA = Param("alpha", "Fixed speed ratio alpha, dimensionless, for wrap fits (blank: "
                  f"{_WRAP['alpha']:g}); forward fits it: leave blank.", "alpha")
F_P_MIN = Param("f_p_min", f"Lower bound of the fitted f_p (blank: {_FIT_BOUNDS_F_P[0]:g}, as "
                "the paper: Q has a trough along which theta or alpha trades off f_p).",
                "f_p_min")
F_P_MAX = Param("f_p_max", f"Upper bound of the fitted f_p (blank: {_FIT_BOUNDS_F_P[1]:g}).",
                "f_p_max")
FIT_PARAMS = (SPEEDS, THROWS, FIT_COLLISION, UNITS, FIT_THETA, H, FIT_ALPHA, PHI, X_L, M_C,
              M_P, F_P_MIN, F_P_MAX)

FUNCTION_NAME = Param("function_name", 'Name of the function, as text, e.g. "VEHICLE_SPEED".',
                      None)
ARGS = Param("args", "The arguments of that function, in its order (blank: its default).", None)


# -- what the SPEED_RANGE and THROW_FIT engines call -----------------------------------------
def _whole_number(name: str, value, default: int, low: int, high: int) -> int:
    if value is None:
        return default
    if not (math.isfinite(value) and float(value).is_integer() and low <= value <= high):
        raise pt.DomainError(f"{name} must be a whole number from {low:,} to {high:,} "
                             f"(got {value:.15g})", parameter=name, value=value,
                             valid=f"a whole number from {low:,} to {high:,}")
    return int(value)


def _percentiles(low, high) -> tuple[float, float, float]:
    low = 5.0 if low is None else float(low)
    high = 95.0 if high is None else float(high)
    if not 0.0 <= low < 50.0:
        raise pt.DomainError(f"low_percentile must be >= 0 and < 50 (got {low:.15g})",
                             parameter="low_percentile", value=low, valid=">= 0 and < 50")
    if not 50.0 < high <= 100.0:
        raise pt.DomainError(f"high_percentile must be > 50 and <= 100 (got {high:.15g})",
                             parameter="high_percentile", value=high, valid="> 50 and <= 100")
    return low, 50.0, high


def speed_range_case(*, s_p, preset="", samples=None, seed=None, low_percentile=None,
                     high_percentile=None, **params):
    """One SPEED_RANGE case: ``pt.speed_range`` with the add-in's defaults (samples, a fixed
    seed, 5/50/95 %) and the preset's spreads for the parameters left out. SI in and out."""
    for name, spread in pt.SPREAD_PRESETS[preset].items() if preset else ():
        params.setdefault(name, spread)  # a value or spread in the cell wins over the preset
    return pt.speed_range(
        s_p, n=_whole_number("samples", samples, DEFAULT_SAMPLES, *SAMPLE_LIMITS),
        seed=_whole_number("seed", seed, DEFAULT_SEED, 0, _SEED_LIMIT),
        percentiles=_percentiles(low_percentile, high_percentile), **params)


def fit_case(*, speeds, throws, collision="wrap", f_p_min=None, f_p_max=None, **fixed):
    """``pt.fit_test_data`` with the f_p bounds given as two cells (SI); a bound outside
    f_p's domain (:data:`pedthrow.DOMAINS`) is blamed on its own cell, which the core, given
    the pair as ``bounds``, cannot name."""
    bounds = None
    domain = pt.DOMAINS["f_p"]
    for name, value in (("f_p_min", f_p_min), ("f_p_max", f_p_max)):
        if value is not None and not domain.contains_scalar(value):
            raise pt.DomainError(f"{name} must be a drag factor inside f_p's domain "
                                 f"({domain.text}) (got {value:g})", parameter=name,
                                 value=value, valid=domain.text)
    if f_p_min is not None or f_p_max is not None:
        low, high = pt.DEFAULT_FIT_BOUNDS["f_p"]
        low = low if f_p_min is None else f_p_min
        high = high if f_p_max is None else f_p_max
        if not low < high:
            raise pt.DomainError(f"f_p_min must be below f_p_max (got {low:g} and {high:g})",
                                 parameter="f_p_min", related=("f_p_max",), value=low,
                                 valid="f_p_min < f_p_max")
        bounds = {"f_p": (low, high)}
    return pt.fit_test_data(speeds, throws, collision=collision, bounds=bounds, **fixed)


# THROW_FIT: the figures of fit_test_data(...).summary(), in this order, with their kinds.
_FIT_TAIL = {
    "A_model": "recon_a", "B_model": "length", "mean_model": "length", "sd_model": "length",
    "f_eq": "none", "se_f_eq": "none", "mean_index": "length", "sd_index": "length",
    "A": "recon_a", "se_A": "recon_a", "B": "length", "se_B": "length",
    "mean_reconstruction": "speed", "sd_reconstruction": "speed",
    "f_p_eq24": "none", "f_p_eq24_physical": "bool",
}
_FIT_OWNER = {**dict.fromkeys(("f_eq", "se_f_eq", "mean_index", "sd_index"), "index"),
              **dict.fromkeys(("A", "se_A", "B", "se_B", "mean_reconstruction",
                               "sd_reconstruction", "f_p_eq24", "f_p_eq24_physical"),
                              "reconstruction")}
_DEGREES = {"theta", "se_theta"}


def throw_fit_columns(collision: str) -> list[tuple[str, str]]:
    """(summary key, kind) of each cell of THROW_FIT's row for ``collision``."""
    head = [("n", "none")]
    for name in pt.DEFAULT_FITTED[collision]:
        head += [(name, "none"), (f"se_{name}", "none"), (f"{name}_at_bound", "bool")]
    return head + list(_FIT_TAIL.items())


def _fit_cells(fit, units: str):
    """THROW_FIT's row: (key, SI value, kind, reason if the value is NaN)."""
    summary = fit.summary()
    columns = throw_fit_columns(fit.model.collision)
    if [key for key, _ in columns] != list(summary):  # the core changed its summary
        raise RuntimeError("THROW_FIT's columns no longer match fit_test_data().summary()")
    cells = []
    for key, kind in columns:
        notes = getattr(fit, _FIT_OWNER.get(key, "model"), None)
        notes = getattr(notes, "notes", ())
        why = f"{key} is not determined by these data" + (f": {notes[0]}" if notes else "")
        cells.append((key, summary[key], kind, why))
    return cells


def _fit_notes(fit) -> list[str]:
    return ([f"Eq 22: {note}" for note in fit.model.notes]
            + [note if note.startswith("Eq ") else f"Eq 23: {note}"
               for note in fit.reconstruction.notes])


@dataclasses.dataclass(frozen=True)
class _NotesUdf(DataUdf):
    """THROW_FIT's notes: one cell per note, in a column."""

    def to_excel(self, result):
        if result.error is not None:
            return result.error
        return [[_fit(note)] for note in _fit_notes(result.value)] or [[""]]

    def to_reasons(self, result):
        if result.error is not None:
            return _fit(result.error.reason)
        return [[""] for _ in _fit_notes(result.value)] or [[""]]


# -- THROW_DETAILS: the components and, where the throw determines the speed, its conditioning
class _Details(NamedTuple):
    components: pt.ThrowComponents
    conditioning: pt.SpeedConditioning
    missing: object  # a reason per element where the conditioning is not available


def throw_details(v_c0, *, collision="wrap", throw_uncertainty=None, errors="report",
                  **params):
    """``pt.throw_components`` and, at each speed's throw, ``pt.speed_conditioning``
    (dv_c0/ds_p and the speeds of the throw +- u): a Report whose reason is the
    components'; where the conditioning is refused (a throw that does not determine the
    speed, parameters for which one throw fits several speeds) ``missing`` holds its reason
    and those cells are #N/A. A ``throw_uncertainty`` out of range refuses the row."""
    u = pt.THROW_UNCERTAINTY if throw_uncertainty is None else throw_uncertainty
    components, reason = pt.throw_components(v_c0, collision=collision, errors="report",
                                             **params)
    bad_u = not (math.isfinite(u) and 0 < u <= pt.domain.LENGTH_MAX)
    if bad_u:
        why = pt.Reason(f"throw_uncertainty must be a finite throw uncertainty > 0 m and <= "
                        f"{pt.domain.LENGTH_MAX:g} m (got {u:.6g})",
                        parameter="throw_uncertainty", valid="0 < throw_uncertainty <= 10 km")
        reason = np.where(np.asarray(reason, dtype=object) == "", why, reason)
    throws = np.where(np.isfinite(components.s_p), components.s_p, 0.0)
    conditioning, missing = pt.speed_conditioning(
        throws, collision=collision, errors="report", throw_uncertainty=u if not bad_u
        else pt.THROW_UNCERTAINTY, **params)
    return pt.Report(_Details(components, conditioning, missing), reason)


# -- the engines: one per Excel function, its arguments in the order of its def --------------
_COMPONENTS = ("t_R", "R", "s", "x_L", "v_p0", "stuck")
_CONDITIONING = ("dv_ds", "speed_low", "speed_high")
_FIT_OPEN = (UndeterminedFit,)

ENGINES = {udf.name: udf for udf in (
    Udf("THROW_DISTANCE", (SPEED, *MODEL, UNITS), pt.throw_distance, ("length",)),
    Udf("VEHICLE_SPEED", (THROW, *MODEL, UNITS), pt.vehicle_speed, ("speed",)),
    Udf("THROW_DETAILS", (SPEED, *MODEL, UNITS, THROW_UNCERTAINTY), throw_details,
        ("time", "length", "length", "length", "speed", "bool", "speed_per_length", "speed",
         "speed"),
        lambda d: (*(getattr(d.components, name) for name in _COMPONENTS),
                   *(getattr(d.conditioning, name) for name in _CONDITIONING)),
        optional=len(_CONDITIONING), optional_reasons=lambda d: d.missing),
    Udf("SPEED_CONDITIONING", (THROW, *MODEL, UNITS, THROW_UNCERTAINTY), pt.speed_conditioning,
        ("speed", "speed_per_length", "speed", "speed"),
        lambda c: (c.v_c0, c.dv_ds, c.speed_low, c.speed_high)),
    Udf("FEQ", (SPEED, THROW, UNITS), pt.feq, ("none",)),
    Udf("HILL_FP", (RELEASE_SPEED, SLIDE, HEIGHT, UNITS), pt.hill_fp, ("none",)),
    Udf("HILL_DRAG", (RELEASE_SPEED, SLIDE, UNITS), pt.hill_drag, ("none",)),
    # A does not involve x_L; a constant x_L only keeps the core from asking for a speed.
    Udf("RECON_A", (COLLISION, THETA, H, F_P, ALPHA, M_C, M_P, UNITS),
        functools.partial(pt.reconstruction_coefficients, x_L=0.0), ("recon_a",),
        lambda c: (c.A,)),
    Udf("RECON_B", (COLLISION, H, F_P, X_L, OPTIONAL_SPEED, UNITS),
        pt.reconstruction_coefficients, ("length",), lambda c: (c.B,)),
    Udf("INDEX_SPEED", (THROW, COEFFICIENTS, UNITS), pt.index_speed, ("speed",)),
    Udf("INDEX_THROW", (SPEED, COEFFICIENTS, UNITS), pt.index_throw_distance, ("length",)),
    Udf("SEARLE_MIN", (THROW, SEARLE_H, SEARLE_MU, UNITS), pt.searle_min_speed, ("speed",)),
    Udf("SEARLE_MAX", (THROW, SEARLE_H, SEARLE_MU, UNITS), pt.searle_max_speed, ("speed",)),
    Udf("REST_GAP", (SPEED, S_1, A_2, OPTIONAL_THROW, *MODEL, UNITS), pt.rest_separation,
        ("length",)),
    Udf("MIN_THROW", (*MODEL, UNITS), pt.minimum_throw, ("length",)),
    CaseUdf("SPEED_RANGE", (RANGE_THROW, *RANGE_MODEL, UNITS, SAMPLES, SEED, PRESET,
                            LOW_PERCENTILE, HIGH_PERCENTILE), speed_range_case,
            ("speed", "speed", "speed"), lambda r: (r.low, r.median, r.high)),
    DataUdf("THROW_FIT", FIT_PARAMS, fit_case, _fit_cells, undetermined=_FIT_OPEN),
    _NotesUdf("THROW_FIT_NOTES", FIT_PARAMS, fit_case, lambda fit, units: [],
              undetermined=_FIT_OPEN),
)}
"""The engine of each Excel function that evaluates cells (all but PEDTHROW_REASON,
PEDTHROW_VERSION and the headers), by Excel name: ``ENGINES[name](*args)`` is the
function's value, ``ENGINES[name].reasons(*args)`` its reasons."""
_E = ENGINES


# -- the Excel functions ---------------------------------------------------------------------


# Parameters
# ----------
# speed : vehicle impact speed v_c0 in the speed unit of units; 0 <= v_c0 <= 150 m/s.
# collision ... units : the model arguments (module docstring).
#
# Returns
# -------
# The throw s_p per cell of the broadcast arguments, m (ft with "mph").
#
# Calls pedthrow.throw_distance: flight and slide, Eqs 1-10, x_L of Fig 3.
@_excel(*_E["THROW_DISTANCE"].params)
def THROW_DISTANCE(speed, collision=None, theta=None, h=None, f_p=None, alpha=None, phi=None,
                   x_L=None, m_c=None, m_p=None, mu=None, units=None):
    ("Pedestrian throw distance from vehicle impact speed, Brach & Han throw model Eqs 1-10 "
     '(m, or ft with units "mph"). Blank parameters: the collision type\'s defaults.')
    return _E["THROW_DISTANCE"](speed, collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu,
                                units)


# Parameters
# ----------
# throw : measured throw s_p, m (ft with "mph"); from MIN_THROW of the same parameters
#     (the drop at v_c0 = 0) to the model's throw at 150 m/s.
# collision ... units : the model arguments (module docstring).
#
# Returns
# -------
# The impact speed v_c0 per cell, in the speed unit of units, with
# THROW_DISTANCE(VEHICLE_SPEED(s)) = s.
#
# Calls pedthrow.vehicle_speed: Eqs 1-10 solved for v_c0 (Newton, bracketed).
@_excel(*_E["VEHICLE_SPEED"].params)
def VEHICLE_SPEED(throw, collision=None, theta=None, h=None, f_p=None, alpha=None, phi=None,
                  x_L=None, m_c=None, m_p=None, mu=None, units=None):
    ("Vehicle impact speed from pedestrian throw distance: the exact inverse of THROW_DISTANCE "
     "(Eqs 1-10), in m/s, km/h or mph. #NUM! below the model's minimum throw.")
    return _E["VEHICLE_SPEED"](throw, collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu,
                               units)


# Parameters
# ----------
# speed : vehicle impact speed v_c0, speed unit of units; 0 <= v_c0 <= 150 m/s.
# collision ... units : the model arguments (module docstring).
# throw_uncertainty : u, m (ft with "mph"); 0 < u <= 10 km (blank: 0.1 m).
#
# Returns
# -------
# One row of nine cells per input cell (row-major): t_R [s], R, s, x_L [m or ft],
# v_p0 [speed unit], stuck [TRUE/FALSE]; R + s + x_L = THROW_DISTANCE; then how well the
# throw determines that speed: dv_c0/ds_p [speed unit per length unit] and the speeds of
# the throw - u and + u (the exact inverse), #N/A where the throw does not determine it.
#
# Calls pedthrow.throw_components: Eqs 2-10 (t_R Eq 3, R Eq 4, s Eq 10, v_p0 Eq 2), and
# pedthrow.speed_conditioning at the throw.
@_excel(*_E["THROW_DETAILS"].params)
def THROW_DETAILS(speed, collision=None, theta=None, h=None, f_p=None, alpha=None, phi=None,
                  x_L=None, m_c=None, m_p=None, mu=None, units=None, throw_uncertainty=None):
    ("One row per speed: t_R (s), R, s, x_L, v_p0, stuck, Eqs 1-10; then dv/ds_p and the "
     "speeds of the throw -u and +u (#N/A where the throw does not determine the speed). "
     "Headers: THROW_DETAILS_HEADER().")
    return _E["THROW_DETAILS"](speed, collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu,
                               units, throw_uncertainty)


# Parameters
# ----------
# throw : measured throw s_p, m (ft with "mph"); as for VEHICLE_SPEED.
# collision ... units : the model arguments (module docstring).
# throw_uncertainty : u, m (ft with "mph"); 0 < u <= 10 km (blank: 0.1 m); throw + u
#     within the model's throw at 150 m/s.
#
# Returns
# -------
# One row of four cells per input cell (row-major): the impact speed v_c0, dv_c0/ds_p
# [speed unit per length unit], the speeds of throw - u and throw + u (the exact inverse;
# 0 where throw - u is at or below MIN_THROW). #NUM! where VEHICLE_SPEED is, and where the
# throw does not determine the speed (dv_c0/ds_p > 100 m/s per m).
#
# Calls pedthrow.speed_conditioning: the inverse of Eqs 1-10 and the kernel's ds_p/dv_c0.
@_excel(*_E["SPEED_CONDITIONING"].params)
def SPEED_CONDITIONING(throw, collision=None, theta=None, h=None, f_p=None, alpha=None,
                       phi=None, x_L=None, m_c=None, m_p=None, mu=None, units=None,
                       throw_uncertainty=None):
    ("How well a throw determines the speed: one row per throw, speed, dv/ds_p (speed per "
     "length), speeds of throw -u and +u (exact inverse, Eqs 1-10). #NUM! where 1 cm of "
     "throw moves the speed by more than 1 m/s.")
    return _E["SPEED_CONDITIONING"](throw, collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p,
                                    mu, units, throw_uncertainty)


# Parameters
# ----------
# speed : v_c0, speed unit of units; 0 <= v_c0 <= 150 m/s.
# throw : s_p, m (ft with "mph"); > 0.
# units : "m/s", "km/h" or "mph".
#
# Returns
# -------
# f_eq per cell, dimensionless. Calls pedthrow.feq, Eq 13.
@_excel(*_E["FEQ"].params)
def FEQ(speed, throw, units=None):
    "Throw-distance drag index f_eq = v^2 / (2 g s_p), Eq 13, dimensionless."
    return _E["FEQ"](speed, throw, units)


# Parameters
# ----------
# release_speed : horizontal release speed v_p0, speed unit of units; >= 0.
# slide : slide distance s from first ground contact to rest, m (ft); > 0.
# height : release height h of the centre of gravity, m (ft); >= 0 (blank: 0.1 m).
# units : "m/s", "km/h" or "mph".
#
# Returns
# -------
# f_p per cell, dimensionless. Calls pedthrow.hill_fp, Eq 21 (Eq 20 solved for f_p).
@_excel(*_E["HILL_FP"].params)
def HILL_FP(release_speed, slide, height=None, units=None):
    ("Hill's sliding-test drag factor corrected for the impact with the ground, Eq 21, "
     "dimensionless (release horizontal from height, default 0.1 m).")
    return _E["HILL_FP"](release_speed, slide, height, units)


# Parameters
# ----------
# release_speed : v_p0, speed unit of units; >= 0.
# slide : slide distance s, m (ft); > 0.
# units : "m/s", "km/h" or "mph".
#
# Returns
# -------
# f_p per cell, dimensionless. Calls pedthrow.hill_drag, Eq 19.
@_excel(*_E["HILL_DRAG"].params)
def HILL_DRAG(release_speed, slide, units=None):
    "Hill's uncorrected drag factor f_p = v^2 / (2 g s), Eq 19, dimensionless."
    return _E["HILL_DRAG"](release_speed, slide, units)


# Parameters
# ----------
# collision, theta, h, f_p, alpha, m_c, m_p, units : the model arguments (module
#     docstring); a flat road (phi = 0) and mu = f_p, as Eq 18 assumes.
#
# Returns
# -------
# A per cell: m/s per sqrt(m), km/h per sqrt(m) or mph per sqrt(ft).
#
# Calls pedthrow.reconstruction_coefficients (A of Eq 18, the form of Eq 15).
@_excel(*_E["RECON_A"].params)
def RECON_A(collision=None, theta=None, h=None, f_p=None, alpha=None, m_c=None, m_p=None,
            units=None):
    ("Reconstruction coefficient A of v = A sqrt(s_p - B), Eqs 15 and 18 (flat road, mu = f_p), "
     "in speed per sqrt(length) of units (m/s per sqrt(m) by default).")
    return _E["RECON_A"](collision, theta, h, f_p, alpha, m_c, m_p, units)


# Parameters
# ----------
# collision, h, f_p, x_L, units : the model arguments (module docstring).
# speed : v_c0 at which Fig 3 gives x_L (wrap with x_L blank; #NUM! without it),
#     speed unit of units; 0 <= v_c0 <= 150 m/s.
#
# Returns
# -------
# B per cell, m (ft). Calls pedthrow.reconstruction_coefficients, Eq 16.
@_excel(*_E["RECON_B"].params)
def RECON_B(collision=None, h=None, f_p=None, x_L=None, speed=None, units=None):
    ("Reconstruction coefficient B = x_L + f_p h of v = A sqrt(s_p - B), Eq 16 (m or ft). Wrap "
     "with x_L blank: x_L of Fig 3 at speed.")
    return _E["RECON_B"](collision, h, f_p, x_L, speed, units)


# Parameters
# ----------
# throw : s_p, m (ft); >= c1 c2^2 (0 for "evans-smith").
# coefficients : "evans-smith" (default) or "happer".
# units : "m/s", "km/h" or "mph".
#
# Returns
# -------
# v per cell, speed unit of units. Calls pedthrow.index_speed, Eq 12.
@_excel(*_E["INDEX_SPEED"].params)
def INDEX_SPEED(throw, coefficients=None, units=None):
    ("Vehicle speed of the empirical throw-distance index s_p = c1 (v + c2)^2, Eq 12 solved "
     "for v (m/s, km/h or mph).")
    return _E["INDEX_SPEED"](throw, coefficients, units)


# Parameters
# ----------
# speed : v_c0, speed unit of units; 0 <= v_c0 <= 150 m/s.
# coefficients : "evans-smith" (default) or "happer".
# units : "m/s", "km/h" or "mph".
#
# Returns
# -------
# s_p per cell, m (ft). Calls pedthrow.index_throw_distance, Eq 12.
@_excel(*_E["INDEX_THROW"].params)
def INDEX_THROW(speed, coefficients=None, units=None):
    "Throw distance of the empirical index s_p = c1 (v + c2)^2, Eq 12."
    return _E["INDEX_THROW"](speed, coefficients, units)


# Parameters
# ----------
# throw : s, m (ft); >= mu H.
# h : launch height H, m (ft); >= 0 (blank: 1 m).
# mu : friction coefficient over flight and slide; > 0 (blank: 0.74).
# units : "m/s", "km/h" or "mph".
#
# Returns
# -------
# The launch speed per cell, speed unit of units. Calls pedthrow.searle_min_speed.
@_excel(*_E["SEARLE_MIN"].params)
def SEARLE_MIN(throw, h=None, mu=None, units=None):
    ("Searle's minimum pedestrian launch speed for a throw, sqrt(2 mu g (s - mu H) / "
     "(1 + mu^2)) (m/s, km/h or mph).")
    return _E["SEARLE_MIN"](throw, h, mu, units)


# Parameters and returns as SEARLE_MIN. Calls pedthrow.searle_max_speed.
@_excel(*_E["SEARLE_MAX"].params)
def SEARLE_MAX(throw, h=None, mu=None, units=None):
    ("Searle's maximum pedestrian launch speed for a throw, sqrt(2 mu g (s - mu H)), at "
     "launch angle 0 (m/s, km/h or mph).")
    return _E["SEARLE_MAX"](throw, h, mu, units)


# Parameters
# ----------
# speed : v_c0, speed unit of units; 0 < v_c0 <= 150 m/s.
# s_1 : vehicle travel at constant speed before braking, m (ft); >= 0 (blank: 0).
# a_2 : braking deceleration, in g; > 0 (blank: 0.5, Table 1).
# throw : measured s_p, m (ft) (blank: the model's throw at speed).
# collision ... units : the model arguments (module docstring).
#
# Returns
# -------
# d per cell, m (ft). Calls pedthrow.rest_separation, Eq 11.
@_excel(*_E["REST_GAP"].params)
def REST_GAP(speed, s_1=None, a_2=None, throw=None, collision=None, theta=None, h=None,
             f_p=None, alpha=None, phi=None, x_L=None, m_c=None, m_p=None, mu=None,
             units=None):
    ("Distance d from the pedestrian's rest to the vehicle's rest, Eq 11 (+: vehicle beyond "
     "the pedestrian), m or ft.")
    return _E["REST_GAP"](speed, s_1, a_2, throw, collision, theta, h, f_p, alpha, phi, x_L,
                          m_c, m_p, mu, units)


# Parameters
# ----------
# collision ... units : the model arguments (module docstring).
#
# Returns
# -------
# s_p at v_c0 = 0 per cell, m (ft). Calls pedthrow.minimum_throw (Eqs 1-10 at v_c0 = 0).
@_excel(*_E["MIN_THROW"].params)
def MIN_THROW(collision=None, theta=None, h=None, f_p=None, alpha=None, phi=None, x_L=None,
              m_c=None, m_p=None, mu=None, units=None):
    ("Shortest throw the model gives for these parameters (the body dropped at speed 0): "
     "VEHICLE_SPEED refuses shorter throws with #NUM! (m or ft).")
    return _E["MIN_THROW"](collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu, units)


# Parameters
# ----------
# throw, theta ... mu : a number, blank, or a spread as text ("N(mean, sd)",
#     "TN(mean, sd, low, high)", "U(low, high)") in the units of units; a spread must
#     keep the parameter in its domain (module docstring; a throw >= 0 m).
# collision, units : as for the model arguments.
# samples : 1,000 to 1,000,000 whole (blank: 50,000).
# seed : a whole number 0 to 2^53 (blank: 1).
# preset : "fig6", Fig 6's spreads of f_p and theta for those left blank.
# low_percentile, high_percentile : 0 <= low < 50 < high <= 100 (blank: 5, 95).
#
# Returns
# -------
# One row per case: low, median and high impact speed, speed unit of units.
#
# Calls pedthrow.speed_range (Monte Carlo of pedthrow.vehicle_speed, Fig 6).
@_excel(*_E["SPEED_RANGE"].params)
def SPEED_RANGE(throw, collision=None, theta=None, h=None, f_p=None, alpha=None, phi=None,
                x_L=None, m_c=None, m_p=None, mu=None, units=None, samples=None, seed=None,
                preset=None, low_percentile=None, high_percentile=None):
    ("Monte Carlo range of the impact speed for a throw: one row, low (5 %), median, high "
     "(95 %), each draw solved with the exact inverse (Eqs 1-10). Parameters as numbers or "
     'spreads ("N(0.8, 0.2)"). Fixed seed.')
    return _E["SPEED_RANGE"](throw, collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu,
                             units, samples, seed, preset, low_percentile, high_percentile)


# Parameters
# ----------
# speeds : measured impact speeds, speed unit of units; 0 to 150 m/s each.
# throws : the tests' throws, m (ft), paired cell by cell; 0 to 10,000 m each.
# collision, units, theta, h, alpha, phi, x_L, m_c, m_p : the model's fixed arguments
#     (module docstring), one cell each; the fitted pair must be left blank.
# f_p_min, f_p_max : bounds of the fitted f_p, inside f_p > 0 (blank: 0.7, 0.8).
#
# Returns
# -------
# One row of 23 figures in the order of THROW_FIT_HEADER; #N/A for a figure the data do
# not determine, or for the whole row when the data leave the fit open (every speed the
# same).
#
# Calls pedthrow.fit_test_data: Eq 22 (fit_throw_model), Eq 23 with Eq 24's check
# (fit_reconstruction), Eq 13 (fit_feq).
@_excel(*_E["THROW_FIT"].params)
def THROW_FIT(speeds, throws, collision=None, units=None, theta=None, h=None, alpha=None,
              phi=None, x_L=None, m_c=None, m_p=None, f_p_min=None, f_p_max=None):
    ("Fits the throw model to test data (speeds, throws), Eqs 22 (f_p, theta or alpha), 23 (A, "
     "B), 13 (f_eq), 24: one row of 23 figures, labels THROW_FIT_HEADER(). #N/A: no standard "
     "error; see THROW_FIT_NOTES.")
    return _E["THROW_FIT"](speeds, throws, collision, units, theta, h, alpha, phi, x_L, m_c, m_p,
                           f_p_min, f_p_max)


# Parameters as THROW_FIT. Returns a column of texts (<= 255 characters each), "" when
# there is no note, or THROW_FIT's whole-call error.
@_excel(*_E["THROW_FIT_NOTES"].params)
def THROW_FIT_NOTES(speeds, throws, collision=None, units=None, theta=None, h=None, alpha=None,
                    phi=None, x_L=None, m_c=None, m_p=None, f_p_min=None, f_p_max=None):
    ("Notes on THROW_FIT's figures (same arguments), one per cell in a column: a parameter at "
     'its bound, a trough (f_p and theta correlated), Eq 24 not physical; "" when none.')
    return _E["THROW_FIT_NOTES"](speeds, throws, collision, units, theta, h, alpha, phi, x_L,
                                 m_c, m_p, f_p_min, f_p_max)


# -- reconstruction from all the evidence of a case (pedthrow.reconstruct) -------------------
# RECONSTRUCT_SPEED and RECONSTRUCT_DETAILS take the evidence as a range of rows (name,
# value, sd), the model's arguments as SPEED_RANGE takes them (numbers or spreads, the
# preset), then the reconstruction's own: the impact point's sd, the speed prior's ends, the
# vehicle's braking a_2 and travel s_1 before braking. One call is one pt.reconstruct
# (:mod:`pedthrow_xl._evidence`).
DEFAULT_RECONSTRUCT_SAMPLES = 100_000
"""Draws of RECONSTRUCT_SPEED when ``samples`` is blank: the core's own default (on the case
of docs/evidence.md, 67 % of them effective)."""
_SPEED_PRIOR = pt.reconstruct.__kwdefaults__["speed_prior"]  # the core's (1, 60) m/s
_EVIDENCE_NAMES = ", ".join(pt.EVIDENCE_NAMES)

EVIDENCE_RANGE = Param("evidence", f"Rows (name, value, sd > 0), name one of {_EVIDENCE_NAMES}; "
                       f"distances from the estimated point of impact in {_LENGTH}, a speed "
                       "as units says. Blank rows are ignored.", "evidence", required=True)
PERCENTILE = Param("percentile", "Percentile of the posterior impact speed, 0 to 100 (blank: "
                   "50, the median). A cell or a range: one speed per cell.", "percentile")
RECONSTRUCT_SAMPLES = Param(
    "samples", f"Number of draws, {SAMPLE_LIMITS[0]:,} to {SAMPLE_LIMITS[1]:,} (blank: "
    f"{DEFAULT_RECONSTRUCT_SAMPLES:,}); fewer than {ESS_MIN:,} effective draws is #NUM! "
    "(raise samples).", "samples")
IMPACT_POINT_SD = Param("impact_point_sd", "Standard deviation of the estimated point of impact "
                        f"along the road, {_LENGTH}; >= 0 (blank: 0, the estimate taken as "
                        "exact).", "impact_point_sd", "length")
SPEED_PRIOR_LOW = Param("speed_prior_low", "Low end of the uniform prior of the impact speed, "
                        f"{_SPEED} (blank: {_SPEED_PRIOR[0]:g} m/s).", "speed_prior_low", "speed")
SPEED_PRIOR_HIGH = Param("speed_prior_high", "High end of the uniform prior of the impact "
                         f"speed, {_SPEED} (blank: {_SPEED_PRIOR[1]:g} m/s).", "speed_prior_high",
                         "speed")
EVIDENCE_A_2 = _spread(Param("a_2", "Vehicle braking deceleration, in g: required with "
                             "vehicle_rest or rest_gap, refused without them.", "a_2"))
EVIDENCE_S_1 = _spread(Param("s_1", f"Vehicle travel at constant speed before braking, "
                             f"{_LENGTH} (blank: 0); only with vehicle_rest or rest_gap.", "s_1",
                             "length"))
RECONSTRUCT_TAIL = (*RANGE_MODEL, UNITS, RECONSTRUCT_SAMPLES, SEED, PRESET, IMPACT_POINT_SD,
                    SPEED_PRIOR_LOW, SPEED_PRIOR_HIGH, EVIDENCE_A_2, EVIDENCE_S_1)
"""The arguments of RECONSTRUCT_SPEED after (evidence, percentile), and of
RECONSTRUCT_DETAILS after evidence (before its low and high percentiles)."""


def reconstruct_case(*, evidence, preset="", samples=None, seed=None, speed_prior_low=None,
                     speed_prior_high=None, **params):
    """One reconstruction: ``pt.reconstruct_from`` with the add-in's defaults (samples, a
    fixed seed), the preset's spreads for the parameters left out and the speed prior
    uniform between its two cells (blank: the core's ends). SI in and out."""
    for name, spread in pt.SPREAD_PRESETS[preset].items() if preset else ():
        params.setdefault(name, spread)  # a value or spread in the cell wins over the preset
    low = _SPEED_PRIOR[0] if speed_prior_low is None else speed_prior_low
    high = _SPEED_PRIOR[1] if speed_prior_high is None else speed_prior_high
    return pt.reconstruct_from(
        evidence, speed_prior=(low, high),
        n=_whole_number("samples", samples, DEFAULT_RECONSTRUCT_SAMPLES, *SAMPLE_LIMITS),
        seed=_whole_number("seed", seed, DEFAULT_SEED, 0, _SEED_LIMIT), **params)


def _percentile(q: float) -> float:
    if not (math.isfinite(q) and 0.0 <= q <= 100.0):
        raise pt.DomainError(f"percentile must be >= 0 and <= 100 (got {q:.15g})",
                             parameter="percentile", value=q, valid=">= 0 and <= 100")
    return q


def _check_percentile(shown) -> None:
    cells = shown["percentile"]
    if cells.single and not cells.empty and cells.error is None:
        _percentile(cells.value)


def _speed_cells(posterior, units: str, shown):
    """RECONSTRUCT_SPEED's cells: the posterior speed at each percentile cell."""
    speed = UNIT_SYSTEMS[units]["speed"]

    def one(q):
        try:
            q = _percentile(q)
        except ValueError as exc:
            return num_error(str(exc))
        return finite(float(pt.from_si(posterior.percentile(q), speed)), NOT_FINITE)

    return per_cell_values(shown["percentile"], 50.0, one)


_CONFLICT_TEXT = {"evidence": "{name} contradicts the other evidence",
                  "prior_bound": "{name} piles against a bound of its prior",
                  "refused": "refused draws carry posterior weight",
                  "unchecked": "{name} could not be checked against the others"}


def conflicts_text(conflicts) -> str:
    """The findings of ``Posterior.conflicts`` in one short text ("none" where there are
    none), at most 255 characters (the full sentences: pt.reconstruct)."""
    if not conflicts:
        return "none"
    return _fit("; ".join(_CONFLICT_TEXT.get(c.kind, c.kind + ": {name}").format(name=c.name)
                          for c in conflicts))


_IMPACT_POINT_FIXED = ExcelError(
    "#N/A", "impact_point_sd is blank or 0: the estimated point of impact is taken as exact, "
    "so it has no posterior")


def _details_check(shown) -> None:
    _percentiles(shown["low_percentile"], shown["high_percentile"])


def _details_row(posterior, units: str, shown):
    """RECONSTRUCT_DETAILS's row, in the order of RECONSTRUCT_DETAILS_HEADER."""
    low, median, high = _percentiles(shown["low_percentile"], shown["high_percentile"])
    system = UNIT_SYSTEMS[units]
    row = [float(pt.from_si(posterior.percentile(q), system["speed"]))
           for q in (low, median, high)]
    row += [float(posterior.ess), float(posterior.pareto_k)]
    delta = posterior.impact_point
    if delta is None:
        row += [_IMPACT_POINT_FIXED] * 2
    else:
        row += [float(pt.from_si(x, system["length"])) for x in (delta.mean, delta.sd)]
    row = [finite(x, NOT_FINITE) if isinstance(x, float) else x for x in row]
    return [row + [conflicts_text(posterior.conflicts)]]


_ALIASES = (("n", "samples"), ("speed_prior", "speed_prior_low, speed_prior_high"))
ENGINES.update({udf.name: udf for udf in (
    EvidenceUdf("RECONSTRUCT_SPEED", (EVIDENCE_RANGE, PERCENTILE, *RECONSTRUCT_TAIL),
                reconstruct_case, _speed_cells, shown=("percentile",), per_cell="percentile",
                check=_check_percentile, aliases=_ALIASES),
    EvidenceUdf("RECONSTRUCT_DETAILS", (EVIDENCE_RANGE, *RECONSTRUCT_TAIL, LOW_PERCENTILE,
                                        HIGH_PERCENTILE), reconstruct_case, _details_row,
                shown=("low_percentile", "high_percentile"), check=_details_check,
                aliases=_ALIASES),
)})


# Parameters
# ----------
# evidence : a range of rows (name, value, sd): name one of pedthrow.EVIDENCE_NAMES (throw,
#     ground_contact, vehicle_rest, rest_gap, speed; case and blanks ignored), value and
#     sd > 0 numbers; distances from the estimated point of impact along the direction of
#     travel in the length unit of units (m, ft with "mph"), a speed in its speed unit;
#     blank rows ignored, a row with only some cells filled refused.
# percentile : 0 to 100, a cell or a range (blank: 50).
# collision, theta ... mu : as SPEED_RANGE (numbers or spreads, in the units of units).
# units : "m/s", "km/h" or "mph".
# samples : 1,000 to 1,000,000 whole (blank: 100,000); seed : 0 to 2^53 whole (blank: 1).
# preset : "fig6", Fig 6's spreads of f_p and theta for those left blank.
# impact_point_sd : sd of the estimated point of impact, m (ft); >= 0 (blank: 0).
# speed_prior_low, speed_prior_high : the uniform speed prior, speed unit of units;
#     0 <= low < high <= 150 m/s (blank: 1 and 60 m/s).
# a_2 : braking deceleration, in g, > 0, a number or a spread: required by vehicle_rest
#     and rest_gap, refused without them.
# s_1 : travel before braking, m (ft), >= 0, a number or a spread (blank: 0).
#
# Returns
# -------
# The posterior impact speed at each percentile cell, speed unit of units. #VALUE! for an
# unknown evidence name or a malformed row, #NUM! for an sd <= 0, a value out of its
# domain, fewer than 1,000 effective draws or weights too heavy-tailed to trust.
#
# Calls pedthrow.reconstruct_from (pedthrow.reconstruct: importance sampling of the exact
# posterior of Eqs 1-11 given the evidence).
@_excel(*_E["RECONSTRUCT_SPEED"].params)
def RECONSTRUCT_SPEED(evidence, percentile=None, collision=None, theta=None, h=None, f_p=None,
                      alpha=None, phi=None, x_L=None, m_c=None, m_p=None, mu=None, units=None,
                      samples=None, seed=None, preset=None, impact_point_sd=None,
                      speed_prior_low=None, speed_prior_high=None, a_2=None, s_1=None):
    ("Posterior impact speed from all the evidence of a case (rows name, value, sd), at "
     "percentile (blank: the median), m/s, km/h or mph: the exact model, Eqs 1-11, by "
     "importance sampling. Fixed seed.")
    return _E["RECONSTRUCT_SPEED"](evidence, percentile, collision, theta, h, f_p, alpha, phi,
                                   x_L, m_c, m_p, mu, units, samples, seed, preset,
                                   impact_point_sd, speed_prior_low, speed_prior_high, a_2,
                                   s_1)


# Parameters
# ----------
# evidence, collision ... s_1 : as RECONSTRUCT_SPEED (without percentile).
# low_percentile, high_percentile : 0 <= low < 50 < high <= 100 (blank: 5, 95).
#
# Returns
# -------
# One row of eight cells, labels RECONSTRUCT_DETAILS_HEADER: the posterior speed at
# low_percentile, 50 and high_percentile (speed unit of units); the effective sample size;
# the Pareto k of the largest weights; the posterior mean and sd of the impact point's
# offset (true minus estimated, + in the direction of travel, m or ft; #N/A with
# impact_point_sd blank); the conflicts as text ("none"). Errors as RECONSTRUCT_SPEED, for
# the whole row.
#
# Calls pedthrow.reconstruct_from (Posterior.percentile, .ess, .pareto_k, .impact_point,
# .conflicts).
@_excel(*_E["RECONSTRUCT_DETAILS"].params)
def RECONSTRUCT_DETAILS(evidence, collision=None, theta=None, h=None, f_p=None, alpha=None,
                        phi=None, x_L=None, m_c=None, m_p=None, mu=None, units=None,
                        samples=None, seed=None, preset=None, impact_point_sd=None,
                        speed_prior_low=None, speed_prior_high=None, a_2=None, s_1=None,
                        low_percentile=None, high_percentile=None):
    ("One row on RECONSTRUCT_SPEED's posterior: speed at low (5 %), 50 %, high (95 %), "
     "effective sample size, Pareto k, impact point offset and sd, conflicts. Labels: "
     "RECONSTRUCT_DETAILS_HEADER().")
    return _E["RECONSTRUCT_DETAILS"](evidence, collision, theta, h, f_p, alpha, phi, x_L, m_c,
                                     m_p, mu, units, samples, seed, preset, impact_point_sd,
                                     speed_prior_low, speed_prior_high, a_2, s_1,
                                     low_percentile, high_percentile)


# units, low_percentile, high_percentile : as RECONSTRUCT_DETAILS. Returns one row of its
# 8 labels, with the units of units.
@_excel(UNITS, LOW_PERCENTILE, HIGH_PERCENTILE, cells=ONE_CELL)
def RECONSTRUCT_DETAILS_HEADER(units=None, low_percentile=None, high_percentile=None):
    ("Column headers of RECONSTRUCT_DETAILS with its percentiles and the units of units: one "
     "row of eight texts.")
    found = _percentile_labels(units, low_percentile, high_percentile)
    if isinstance(found, ExcelError):
        return found
    system, speeds = found
    length = system["length"]
    return [[*speeds, "effective draws (ESS)", "Pareto k", f"impact point offset [{length}]",
             f"impact point sd [{length}]", "conflicts"]]


# -- the reasons, the version and the headers ------------------------------------------------


# Parameters
# ----------
# function_name : the Excel name of one of ENGINES' functions, any case.
# args : that function's arguments, in its order.
#
# Returns
# -------
# One text per cell of that function's result (one per row for a row-valued one): the
# reason of an error cell, "" for a number; #VALUE! for an unknown name or too many
# arguments.
@xw.func(category=CATEGORY)
@xw.arg("function_name", doc=FUNCTION_NAME.doc, **ONE_CELL)
@xw.arg("args", doc=ARGS.doc, **CELLS)
def PEDTHROW_REASON(function_name, *args):
    ("Why a pedthrow cell is an error: the function's name and the same arguments give each "
     'cell\'s reason ("" where it gives a number).')
    udf = ENGINES.get(function_name.strip().upper()) if isinstance(function_name, str) else None
    if udf is None:
        return value_error(f"function_name must be one of {', '.join(ENGINES)}")
    if len(args) > len(udf.params):
        return value_error(f"{udf.name} takes at most {len(udf.params)} arguments")
    return udf.reasons(*args)


# Returns pedthrow.__version__.
@_excel()
def PEDTHROW_VERSION():
    "Version of the pedthrow model behind these functions (quote it with the results)."
    return pt.__version__


def _single_cells(*pairs):
    """The values of single-cell text/number arguments, or the first ExcelError."""
    values = []
    for value, param in pairs:
        verdict = read_argument(value, param.name, param.choices)
        if not verdict.single:
            return value_error(f"{param.name}: one cell, not a range")
        if verdict.error is not None:
            return verdict.error
        values.append(None if verdict.empty else verdict.value)
    return values


def _percentile_labels(units, low_percentile, high_percentile):
    """``(unit system, labels)`` of the speeds at a range's low, median and high percentiles
    (SPEED_RANGE_HEADER, RECONSTRUCT_DETAILS_HEADER), or the ExcelError of a bad cell."""
    values = _single_cells((units, UNITS), (low_percentile, LOW_PERCENTILE),
                           (high_percentile, HIGH_PERCENTILE))
    if isinstance(values, ExcelError):
        return values
    units, low, high = values
    try:
        low, _, high = _percentiles(low, high)
    except ValueError as exc:
        return num_error(str(exc))
    system = UNIT_SYSTEMS[units or "m/s"]
    speed = system["speed"]
    return system, [f"low {low:g} % [{speed}]", f"median [{speed}]", f"high {high:g} % [{speed}]"]


def _conditioning_labels(system) -> list[str]:
    length, speed = system["length"], system["speed"]
    return [f"dv/ds_p [{speed} per {length}]", f"speed at throw-u [{speed}]",
            f"speed at throw+u [{speed}]"]


# units : "m/s", "km/h" or "mph". Returns one row: t_R [s], R, s, x_L, v_p0, stuck,
# dv/ds_p, the speeds at throw - u and + u.
@_excel(UNITS, cells=ONE_CELL)
def THROW_DETAILS_HEADER(units=None):
    "Column headers of THROW_DETAILS, with the units of units: one row of nine texts."
    values = _single_cells((units, UNITS))
    if isinstance(values, ExcelError):
        return values
    system = UNIT_SYSTEMS[values[0] or "m/s"]
    length, speed = system["length"], system["speed"]
    return [["t_R [s]", f"R [{length}]", f"s [{length}]", f"x_L [{length}]",
             f"v_p0 [{speed}]", "stuck", *_conditioning_labels(system)]]


# units : "m/s", "km/h" or "mph". Returns one row: speed, dv/ds_p, the speeds at throw - u
# and + u.
@_excel(UNITS, cells=ONE_CELL)
def SPEED_CONDITIONING_HEADER(units=None):
    "Column headers of SPEED_CONDITIONING, with the units of units: one row of four texts."
    values = _single_cells((units, UNITS))
    if isinstance(values, ExcelError):
        return values
    system = UNIT_SYSTEMS[values[0] or "m/s"]
    return [[f"speed [{system['speed']}]", *_conditioning_labels(system)]]


# units, low_percentile, high_percentile : as SPEED_RANGE. Returns one row of 3 labels.
@_excel(UNITS, LOW_PERCENTILE, HIGH_PERCENTILE, cells=ONE_CELL)
def SPEED_RANGE_HEADER(units=None, low_percentile=None, high_percentile=None):
    ("Column headers of SPEED_RANGE with its percentiles and the speed unit of units: one row "
     "of three texts.")
    found = _percentile_labels(units, low_percentile, high_percentile)
    return found if isinstance(found, ExcelError) else [found[1]]


def _unit_label(key: str, kind: str, system) -> str:
    length, speed = system["length"], system["speed"]
    unit = {"length": length, "speed": speed, "recon_a": f"{speed}/sqrt({length})"}.get(kind)
    if key in _DEGREES:
        unit = "deg"
    return f"{key} [{unit}]" if unit else key


# collision, units : as THROW_FIT. Returns one row of 23 labels with their units.
@_excel(FIT_COLLISION, UNITS, cells=ONE_CELL)
def THROW_FIT_HEADER(collision=None, units=None):
    ("Column headers of THROW_FIT for collision (its fitted pair) with the units of units: one "
     "row of 23 texts.")
    values = _single_cells((collision, FIT_COLLISION), (units, UNITS))
    if isinstance(values, ExcelError):
        return values
    collision, units = values
    system = UNIT_SYSTEMS[units or "m/s"]
    return [[_unit_label(key, kind, system)
             for key, kind in throw_fit_columns(collision or "wrap")]]


EXCEL_FUNCTIONS = {
    name: globals()[name]
    for name in (*ENGINES, "PEDTHROW_REASON", "PEDTHROW_VERSION", "THROW_DETAILS_HEADER",
                 "SPEED_CONDITIONING_HEADER", "SPEED_RANGE_HEADER", "THROW_FIT_HEADER",
                 "RECONSTRUCT_DETAILS_HEADER")
}
"""Every Excel function of the add-in: ``{EXCEL_NAME: python_callable}``."""
