"""Excel functions (xlwings UDFs) over the pedthrow core.

Each function here is named as in Excel and is a plain Python callable: call it with what
Excel passes (float, None for an empty cell, str, bool, a 2-D list of rows for a range) and
it returns a float, a 2-D list, or an Excel error value per cell (:class:`ExcelError`, a
``str`` equal to ``"#NUM!"``, ``"#VALUE!"`` or ``"#N/A"`` with a ``.reason``). Every number
comes from :mod:`pedthrow`; this module only declares the functions. The conversion of cell
values, Excel's broadcasting, units and error mapping are in :mod:`pedthrow_xl._engine` and
:mod:`pedthrow_xl._cells`, shared by all functions.

The functions are built by :func:`excel_function` from a table of arguments rather than
written out, so that the twelve-argument signatures exist once. xlwings reads each function's
signature (``__signature__``), description (``__doc__``, <= 255 characters) and the argument
descriptions given to ``xw.arg``; ``EXCEL_FUNCTIONS`` maps every Excel name to its function.

Argument order of the model functions (an omitted argument or empty cell means the
collision type's default)::

    THROW_DISTANCE(speed, collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu, units)
    VEHICLE_SPEED(throw,  collision, theta, h, f_p, alpha, phi, x_L, m_c, m_p, mu, units)

>>> round(VEHICLE_SPEED(18.78, units="km/h"), 1)     # README worked example, Eqs 1-10
55.6
>>> column = VEHICLE_SPEED([[18.78], [0.1], ["n/a"]])   # one column, one call
>>> round(column[0][0] * 3.6, 1), str(column[1][0]), str(column[2][0])  # per-cell errors
(55.6, '#NUM!', '#VALUE!')
>>> column[2][0].reason
"throw: text 'n/a' where a number belongs"
"""

from __future__ import annotations

import functools
import inspect

import pedthrow as pt
import xlwings as xw
from pedthrow.units import UNIT_SYSTEMS

from ._cells import ExcelError, read_argument, value_error
from ._engine import UNIT_CHOICES, Param, Udf, single_output

__all__ = [
    "CATEGORY",
    "EXCEL_FUNCTIONS",
    "ExcelError",
    "excel_function",
]

CATEGORY = "pedthrow (Brach-Han throw)"
"""The function wizard's category for every function of the add-in."""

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
HEIGHT = Param("height", f"Release height of the centre of gravity, {_LENGTH} (blank: 0.1 m, "
               "Hill's tests).", "h", "length")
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


def excel_function(name: str, description: str, core, params: tuple[Param, ...],
                   outputs=("length",), pick=None):
    """Build the Excel function ``name`` and register it with xlwings.

    ``core`` is called with the arguments' core keywords in SI and ``errors="report"``;
    ``outputs`` and ``pick`` say what it returns (see :class:`pedthrow_xl._engine.Udf`).
    """
    udf = Udf(name, params, core, tuple(outputs), pick or single_output)
    signature = inspect.Signature([
        inspect.Parameter(p.name, inspect.Parameter.POSITIONAL_OR_KEYWORD,
                          default=inspect.Parameter.empty if p.required else None)
        for p in params
    ])
    count, required = len(params), sum(p.required for p in params)

    def function(*args, **kwargs):
        if kwargs or not required <= len(args) <= count:
            bound = signature.bind(*args, **kwargs)
            bound.apply_defaults()
            args = bound.args
        elif len(args) < count:  # omitted trailing arguments, as Excel omits them
            args = args + (None,) * (count - len(args))
        return udf.to_excel(udf.evaluate(args))

    function.__name__ = function.__qualname__ = name
    function.__signature__ = signature
    function.__doc__ = description
    function.udf = udf
    return _register(function, {p.name: p.doc for p in params})


def _register(function, docs: dict[str, str], *, ranges: bool = True):
    """Apply xlwings' decorators: every argument arrives as a 2-D list with error cells as
    text (so that ``#N/A`` in an input is never mistaken for an empty cell); ``xw.func`` goes
    last because ``xw.arg`` resets the category."""
    options = {"ndim": 2, "err_to_str": True} if ranges else {}
    for arg_name, doc in docs.items():
        function = xw.arg(arg_name, doc=doc, **options)(function)
    return xw.func(category=CATEGORY)(function)


_COMPONENTS = ("t_R", "R", "s", "x_L", "v_p0", "stuck")

THROW_DISTANCE = excel_function(
    "THROW_DISTANCE",
    "Pedestrian throw distance from vehicle impact speed, Brach & Han throw model Eqs 1-10 "
    '(m, or ft with units "mph"). Blank parameters: the collision type\'s defaults.',
    pt.throw_distance, (SPEED, *MODEL, UNITS))

VEHICLE_SPEED = excel_function(
    "VEHICLE_SPEED",
    "Vehicle impact speed from pedestrian throw distance: the exact inverse of THROW_DISTANCE "
    "(Eqs 1-10), in m/s, km/h or mph. #NUM! below the model's minimum throw.",
    pt.vehicle_speed, (THROW, *MODEL, UNITS), outputs=("speed",))

THROW_DETAILS = excel_function(
    "THROW_DETAILS",
    "One row per speed: flight time t_R (s), range R, slide s, x_L, launch speed v_p0, stuck "
    "(TRUE: no slide after ground impact), Eqs 1-10. Headers: THROW_DETAILS_HEADER().",
    pt.throw_components, (SPEED, *MODEL, UNITS),
    outputs=("time", "length", "length", "length", "speed", "bool"),
    pick=lambda c: tuple(getattr(c, name) for name in _COMPONENTS))

FEQ = excel_function(
    "FEQ", "Throw-distance drag index f_eq = v^2 / (2 g s_p), Eq 13, dimensionless.",
    pt.feq, (SPEED, THROW, UNITS), outputs=("none",))

HILL_FP = excel_function(
    "HILL_FP",
    "Hill's sliding-test drag factor corrected for the impact with the ground, Eq 21, "
    "dimensionless (release horizontal from height, default 0.1 m).",
    pt.hill_fp, (RELEASE_SPEED, SLIDE, HEIGHT, UNITS), outputs=("none",))

HILL_DRAG = excel_function(
    "HILL_DRAG", "Hill's uncorrected drag factor f_p = v^2 / (2 g s), Eq 19, dimensionless.",
    pt.hill_drag, (RELEASE_SPEED, SLIDE, UNITS), outputs=("none",))

RECON_A = excel_function(
    "RECON_A",
    "Reconstruction coefficient A of v = A sqrt(s_p - B), Eqs 15 and 18 (flat road, mu = f_p), "
    "in speed per sqrt(length) of units (m/s per sqrt(m) by default).",
    # A does not involve x_L; a constant x_L only keeps the core from asking for a speed.
    functools.partial(pt.reconstruction_coefficients, x_L=0.0),
    (COLLISION, THETA, H, F_P, ALPHA, M_C, M_P, UNITS), outputs=("recon_a",),
    pick=lambda c: (c.A,))

RECON_B = excel_function(
    "RECON_B",
    "Reconstruction coefficient B = x_L + f_p h of v = A sqrt(s_p - B), Eq 16 (m or ft). Wrap "
    "with x_L blank: x_L of Fig 3 at speed.",
    pt.reconstruction_coefficients, (COLLISION, H, F_P, X_L, OPTIONAL_SPEED, UNITS),
    pick=lambda c: (c.B,))

INDEX_SPEED = excel_function(
    "INDEX_SPEED",
    "Vehicle speed of the empirical throw-distance index s_p = c1 (v + c2)^2, Eq 12 solved "
    "for v (m/s, km/h or mph).",
    pt.index_speed, (THROW, COEFFICIENTS, UNITS), outputs=("speed",))

INDEX_THROW = excel_function(
    "INDEX_THROW", "Throw distance of the empirical index s_p = c1 (v + c2)^2, Eq 12.",
    pt.index_throw_distance, (SPEED, COEFFICIENTS, UNITS))

SEARLE_MIN = excel_function(
    "SEARLE_MIN",
    "Searle's minimum pedestrian launch speed for a throw, sqrt(2 mu g (s - mu H) / "
    "(1 + mu^2)) (m/s, km/h or mph).",
    pt.searle_min_speed, (THROW, SEARLE_H, SEARLE_MU, UNITS), outputs=("speed",))

SEARLE_MAX = excel_function(
    "SEARLE_MAX",
    "Searle's maximum pedestrian launch speed for a throw, sqrt(2 mu g (s - mu H)), at "
    "launch angle 0 (m/s, km/h or mph).",
    pt.searle_max_speed, (THROW, SEARLE_H, SEARLE_MU, UNITS), outputs=("speed",))

REST_GAP = excel_function(
    "REST_GAP",
    "Distance d from the pedestrian's rest to the vehicle's rest, Eq 11 (+: vehicle beyond "
    "the pedestrian), m or ft.",
    pt.rest_separation, (SPEED, S_1, A_2, OPTIONAL_THROW, *MODEL, UNITS))

MIN_THROW = excel_function(
    "MIN_THROW",
    "Shortest throw the model gives for these parameters (the body dropped at speed 0): "
    "VEHICLE_SPEED refuses shorter throws with #NUM! (m or ft).",
    pt.minimum_throw, MODEL + (UNITS,))

_UDFS = {
    f.__name__: f.udf
    for f in (THROW_DISTANCE, VEHICLE_SPEED, THROW_DETAILS, FEQ, HILL_FP, HILL_DRAG, RECON_A,
              RECON_B, INDEX_SPEED, INDEX_THROW, SEARLE_MIN, SEARLE_MAX, REST_GAP, MIN_THROW)
}


def PEDTHROW_REASON(function_name, *args):
    """Why a pedthrow cell is an error: the function's name and the same arguments give each cell's reason ("" where it gives a number)."""  # noqa: E501 (one line for Excel)
    udf = _UDFS.get(function_name.strip().upper()) if isinstance(function_name, str) else None
    if udf is None:
        return value_error(f"function_name must be one of {', '.join(_UDFS)}")
    if len(args) > len(udf.params):
        return value_error(f"{udf.name} takes at most {len(udf.params)} arguments")
    args = list(args) + [None] * (len(udf.params) - len(args))
    return udf.to_reasons(udf.evaluate(args))


PEDTHROW_REASON = xw.arg("args", ndim=2, err_to_str=True, doc="The arguments of that "
                         "function, in its order (blank: its default).")(PEDTHROW_REASON)
PEDTHROW_REASON = _register(PEDTHROW_REASON, {"function_name": 'Name of the function, as text, '
                            'e.g. "VEHICLE_SPEED".'}, ranges=False)


def PEDTHROW_VERSION():
    """Version of the pedthrow model behind these functions (quote it with the results)."""
    return pt.__version__


PEDTHROW_VERSION = _register(PEDTHROW_VERSION, {})


def THROW_DETAILS_HEADER(units=None):
    """Column headers of THROW_DETAILS, with the units of units: one row of six texts."""
    verdict = read_argument(units, "units", UNIT_CHOICES)
    if not verdict.single:
        return value_error("units: one cell, not a range")
    if verdict.error is not None:
        return verdict.error
    system = UNIT_SYSTEMS[verdict.value or "m/s"]
    length, speed = system["length"], system["speed"]
    return [["t_R [s]", f"R [{length}]", f"s [{length}]", f"x_L [{length}]",
             f"v_p0 [{speed}]", "stuck"]]


THROW_DETAILS_HEADER = _register(THROW_DETAILS_HEADER, {"units": UNITS.doc}, ranges=False)

EXCEL_FUNCTIONS = {
    **{name: globals()[name] for name in _UDFS},
    "PEDTHROW_REASON": PEDTHROW_REASON,
    "PEDTHROW_VERSION": PEDTHROW_VERSION,
    "THROW_DETAILS_HEADER": THROW_DETAILS_HEADER,
}
"""Every Excel function of the add-in: ``{EXCEL_NAME: python_callable}``."""
