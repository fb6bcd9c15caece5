"""Text output: the calculator's results in the user's units, as text and as JSON.

The one value formatter (:func:`format_value`) and the one unit label (:func:`unit_label`)
of the calculator are here; the command line, the report, the figures and the window show
every number through them. Each command's text (``format_*``) and JSON (``*_json``) take the
SI results of :mod:`pedthrow_calc.analysis` and convert them to the user's units here, once,
where they are shown.
"""

from __future__ import annotations

import json
import math

import pedthrow as pt

from .analysis import RangeResult, RestGap, SpeedResult, ThrowResult
from .case import MODEL_PARAMETERS, SPEED_UNIT_NAMES, Units, ordinal, percentile_label

__all__ = ["format_value", "unit_label", "parameters_in", "format_speed", "speed_json",
           "conditioning_in", "conditioning_line", "band_text", "format_throw", "throw_json",
           "format_range", "range_json", "percentile_tag", "speed_summary", "format_fit",
           "fit_json", "format_rest_gap", "rest_gap_json", "json_text"]

_DECIMALS = {"m/s": 2, "km/h": 1, "mph": 1, "m": 2, "ft": 2, "kg": 0, "lb": 0, "deg": 1,
             "°": 1, "s": 3, "": 3, "m/s^2": 2, "m/s²": 2}


def format_value(value, unit: str = "", *, digits: int | None = None) -> str:
    """A value for display with its unit; ``"n/a"`` for None/NaN.

    By default with the decimals its unit deserves (1 for km/h and mph, 2 for m/s and
    lengths, ...); ``digits`` gives that many significant digits instead (an input as the
    user would write it). A unit ``"°"`` is written against the number.

    >>> format_value(15.448, "m/s"), format_value(55.61, "km/h"), format_value(None)
    ('15.45 m/s', '55.6 km/h', 'n/a')
    >>> format_value(5.9, "°", digits=6), format_value(0.03125, digits=4)
    ('5.9°', '0.03125')
    """
    if value is None or not math.isfinite(value):
        return "n/a"
    if digits is not None:
        text = f"{value:.{digits}g}"
    elif abs(value) >= 1e7:
        text = f"{value:.4g}"
    else:
        text = f"{value:.{_DECIMALS.get(unit, 3)}f}"
    if unit == "°":
        return f"{text}°"
    return f"{text} {unit}" if unit else text


def unit_label(units: Units, kind: str, *, typeset: bool = False) -> str:
    """The label of the unit of ``kind`` in the user's ``units``: ``"km/h"``, ``"deg"``, Eq 17's
    A ``"km/h/sqrt(m)"``, dv_c0/ds_p ``"(km/h)/m"``; ``typeset`` for the report (``"°"``,
    ``"m/s²"``)."""
    if kind == "recon_a":
        return f"{units.speed}/sqrt({units.length})"
    if kind == "speed_per_length":
        return f"({units.speed})/{units.length}"
    if kind in ("flag", "count"):
        return ""
    unit = units.of(kind)
    return {"deg": "°", "m/s^2": "m/s²"}.get(unit, unit) if typeset else unit


def parameters_in(units: Units, parameters: dict) -> dict:
    """Every model parameter of ``parameters`` (SI, the preset applied) in the user's units
    (x_L: a number or a dict describing the bilinear model)."""
    out = {}
    for spec in MODEL_PARAMETERS:
        value = parameters[spec.name]
        if isinstance(value, pt.BilinearXL):
            out[spec.name] = {
                "model": "bilinear (Fig 3)",
                "x1": units.from_si(value.x1, "length"),
                "x2": units.from_si(value.x2, "length"),
                "v1": units.from_si(value.v1, "speed"),
                "v2": units.from_si(value.v2, "speed"),
            }
        else:
            out[spec.name] = units.from_si(float(value), spec.kind)
    return out


def collision_name(collision: str) -> str:
    return {"wrap": "Adult wrap collision", "forward": "Child forward projection"}[collision]


def json_text(data) -> str:
    """JSON of a result: NaN and inf as null (a comparison's reason says why)."""
    return json.dumps(_json_safe(data), indent=2, allow_nan=False, default=_json_default)


def _json_default(value):
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serializable: {type(value).__name__}")


def _json_safe(data):
    if isinstance(data, float) and not math.isfinite(data):
        return None
    if isinstance(data, dict):
        return {k: _json_safe(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [_json_safe(v) for v in data]
    return data


def _number(value: float, spec: str) -> str:
    """A number for a table, "n/a" where there is none (an elasticity at speed 0)."""
    return format(value, spec) if math.isfinite(value) else "n/a"


# ------------------------------------------------------------------ speed and throw

COMPONENT_ROWS = (
    # key, label, equation, kind
    ("v_c0_prime", "vehicle speed at launch v'_c0", "Eq 3", "speed"),
    ("v_p0", "pedestrian launch speed v_p0", "Eq 2", "speed"),
    ("t_R", "flight time t_R", "Eq 5", "time"),
    ("R", "flight range R", "Eq 4", "length"),
    ("s", "slide s", "Eqs 8-10", "length"),
    ("x_L", "x_L, to secondary impact", "Fig 3", "length"),
)


def components_in(units: Units, comps) -> dict:
    """The intermediate quantities of Eqs 1-10 (the core's ThrowComponents) in user units."""
    c = comps.as_dict()
    return {
        "v_c0_prime": units.from_si(c["v_c0_prime"], "speed"),
        "v_p0": units.from_si(c["v_p0"], "speed"),
        "t_R": float(c["t_R"]),
        "R": units.from_si(c["R"], "length"),
        "s": units.from_si(c["s"], "length"),
        "x_L": units.from_si(c["x_L"], "length"),
        "s_p": units.from_si(c["s_p"], "length"),
        "stuck": bool(comps.stuck),
    }


def comparisons_in(units: Units, comparisons) -> list[dict]:
    """The other methods' answers in user units (``value`` None where there is none)."""
    return [{"key": c.key, "label": c.label, "equation": c.equation,
             "value": None if c.value is None else units.from_si(c.value, c.kind),
             "unit": units.of(c.kind), "reason": c.reason, "note": c.note}
            for c in comparisons]


CONDITIONING_EQUATION = (
    "dv_ds = dv_c0/ds_p = 1/(ds_p/dv_c0), the derivative of Eqs 1-10 at v_c0 "
    "(pedthrow.speed_conditioning); speed_low, speed_high: the exact inverse at s_p - u and "
    "s_p + u (speed_low 0 where s_p - u is at or below the minimum throw); speed_change: "
    "u dv_ds, linearised")


def conditioning_in(units: Units, r: SpeedResult) -> dict:
    """How well the throw determines the speed, in the user's units: dv_c0/ds_p (speed per
    length), the throw uncertainty u (length), the speeds of the throw -+ u and the
    linearised change (speed); numbers None (``reason`` says why) where the band has none."""
    c = r.conditioning
    out = {
        "dv_ds": None,
        "dv_ds_unit": unit_label(units, "speed_per_length"),
        "throw_uncertainty": units.from_si(r.throw_uncertainty_si, "length"),
        "throw_uncertainty_unit": units.length,
        "speed_change": None,
        "speed_low": None,
        "speed_high": None,
        "speed_unit": units.speed,
        "limit": units.from_si(pt.CONDITIONING_LIMIT, "speed_per_length"),
        "equation": CONDITIONING_EQUATION,
        "reason": r.conditioning_reason,
    }
    if c is not None:
        out.update(dv_ds=units.from_si(float(c.dv_ds), "speed_per_length"),
                   speed_change=units.from_si(float(c.speed_change), "speed"),
                   speed_low=units.from_si(float(c.speed_low), "speed"),
                   speed_high=units.from_si(float(c.speed_high), "speed"))
    return out


def band_text(low: float, high: float, change: float, unit: str) -> str:
    """Two speeds of a band, ``"15.40 … 15.49 m/s"``: with the decimals of their unit, or
    more (up to 6) where the linearised half-width ``change`` needs them to show."""
    decimals = _DECIMALS.get(unit, 3)
    if math.isfinite(change) and change > 0:
        decimals = min(max(decimals, -math.floor(math.log10(change))), 6)
    return f"{low:.{decimals}f} … {high:.{decimals}f} {unit}"


def conditioning_line(d: dict) -> str:
    """The conditioning of a speed as one sentence, from :func:`conditioning_in`: ``"dv/ds_p
    0.445 (m/s)/m: ±0.1 m of throw moves the speed to 15.40 … 15.49 m/s"``."""
    u = format_value(d["throw_uncertainty"], d["throw_uncertainty_unit"], digits=6)
    if d["dv_ds"] is None:
        return f"dv/ds_p: no band for ±{u} of throw: {d['reason']}"
    band = band_text(d["speed_low"], d["speed_high"], d["speed_change"], d["speed_unit"])
    return f"dv/ds_p {d['dv_ds']:.3g} {d['dv_ds_unit']}: ±{u} of throw moves the speed to {band}"


def speed_json(r: SpeedResult) -> dict:
    u = r.units
    return {
        "command": "speed",
        "pedthrow_version": pt.__version__,
        "units": u.as_dict(),
        "collision": r.collision,
        "throw_distance": r.throw,
        "parameters": parameters_in(u, r.case.parameters),
        "vehicle_speed": r.speed,
        "vehicle_speed_equation": "exact inverse of Eqs 1-10 (Brach & Han 2001)",
        "conditioning": conditioning_in(u, r),
        "components": components_in(u, r.components),
        "f_eq": r.f_eq,
        "comparison": comparisons_in(u, r.comparisons),
        "notes": r.notes,
    }


def throw_json(r: ThrowResult) -> dict:
    u = r.units
    return {
        "command": "throw",
        "pedthrow_version": pt.__version__,
        "units": u.as_dict(),
        "collision": r.collision,
        "vehicle_speed": r.speed,
        "parameters": parameters_in(u, r.case.parameters),
        "throw_distance": r.throw,
        "throw_distance_equation": "Eqs 1-10 (Brach & Han 2001)",
        "components": components_in(u, r.components),
        "comparison": comparisons_in(u, r.comparisons),
        "notes": r.notes,
    }


def _parameter_lines(parameters: dict, given, units: Units, collision: str,
                     spread=None) -> list:
    spread = spread or {}
    legend = "; ~ = spread, at its central value" if spread else ""
    lines = [f"Model parameters ({collision} preset; * = given{legend})"]
    for spec in MODEL_PARAMETERS:
        value = parameters[spec.name]
        mark = "*" if spec.name in given else " "
        mark = "~" if spec.name in spread else mark
        if isinstance(value, dict):
            text = (
                f"{value['model']}: {format_value(value['x1'], units.length)} up to "
                f"{format_value(value['v1'], units.speed)}, "
                f"{format_value(value['x2'], units.length)} from "
                f"{format_value(value['v2'], units.speed)}"
            )
        else:
            text = format_value(value, units.of(spec.kind))
        lines.append(f" {mark}{spec.name:<6} {spec.label:<30} {text}")
    return lines


def _note_lines(notes) -> list:
    return ["", "Notes:", *(f"  - {n}" for n in notes)] if notes else []


def _case_text(lines: list, r, d: dict, spread=None) -> str:
    """A result's text: ``lines``, then the model parameters of its JSON ``d`` (those given
    marked, and with ``spread`` those with a spread) and the result's notes."""
    parameters = _parameter_lines(d["parameters"], _given_marks(r.case), r.units, r.collision,
                                  spread=spread)
    return "\n".join([*lines, "", *parameters, *_note_lines(r.notes)])


def _given_marks(case) -> set:
    """The parameters to mark as given: those typed (the bilinear x_L is not an option's)."""
    return {name for name in case.typed if name not in ("throw", "speed")}


def _comparison_lines(comparisons: list) -> list:
    lines = []
    for c in comparisons:
        value = format_value(c["value"], c["unit"]) if c["value"] is not None else "n/a"
        note = c["note"] if c["value"] is not None else c["reason"]
        lines.append(f"  {c['label']:<32} {c['equation']:<12} {value:>12}   {note}")
    return lines


def _component_lines(components: dict, units: Units) -> list:
    lines = []
    for key, label, equation, kind in COMPONENT_ROWS:
        lines.append(f"  {label:<32} {equation:<12} "
                     f"{format_value(components[key], units.of(kind)):>12}")
    stuck = "yes (s = 0)" if components["stuck"] else "no"
    lines.append(f"  {'stuck at ground impact':<32} {'Eq 9':<12} {stuck:>12}")
    return lines


def format_speed(r: SpeedResult) -> str:
    u = r.units
    d = speed_json(r)
    others = ", ".join(format_value(pt.from_si(r.speed_si, x), x)
                       for x in SPEED_UNIT_NAMES if x != u.speed)
    lines = [
        "Impact speed from throw distance: Brach & Han, SAE 2001-01-0898",
        f"{collision_name(r.collision)}, throw distance s_p = "
        f"{format_value(r.throw, u.length)}",
        "",
        f"  {'IMPACT SPEED v_c0':<32} {'Eqs 1-10':<12} {format_value(r.speed, u.speed):>12}   "
        f"({others})",
        f"  {conditioning_line(d['conditioning'])}",
        "",
        "Comparison, same throw",
        *_comparison_lines(d["comparison"]),
        f"  {'Brach & Han launch speed v_p0':<32} {'Eq 2':<12} "
        f"{format_value(d['components']['v_p0'], u.speed):>12}   compare with Searle's",
        f"  {'drag index f_eq':<32} {'Eq 13':<12} {format_value(r.f_eq):>12}",
        "",
        "Intermediate quantities at v_c0",
        *_component_lines(d["components"], u),
    ]
    return _case_text(lines, r, d)


def format_throw(r: ThrowResult) -> str:
    u = r.units
    d = throw_json(r)
    lines = [
        "Throw distance from impact speed: Brach & Han, SAE 2001-01-0898",
        f"{collision_name(r.collision)}, impact speed v_c0 = {format_value(r.speed, u.speed)}",
        "",
        f"  {'THROW DISTANCE s_p':<32} {'Eqs 1-10':<12} "
        f"{format_value(r.throw, u.length):>12}",
        "",
        "Intermediate quantities (s_p = x_L + R + s, Eq 1)",
        *_component_lines(d["components"], u),
        "",
        "Comparison, same speed",
        *_comparison_lines(d["comparison"]),
    ]
    return _case_text(lines, r, d)


# ------------------------------------------------------------------ the other commands


def feq_json(f_eq: float, speed: float, throw: float, units: Units) -> dict:
    return {"command": "feq", "pedthrow_version": pt.__version__, "units": units.as_dict(),
            "vehicle_speed": speed, "throw_distance": throw, "f_eq": f_eq,
            "equation": "Eq 13: f_eq = v_c0^2 / (2 g s_p)"}


def format_feq(d: dict, units: Units) -> str:
    return (f"f_eq = v_c0^2 / (2 g s_p) (Eq 13) = {format_value(d['f_eq'])}   for v_c0 = "
            f"{format_value(d['vehicle_speed'], units.speed)}, s_p = "
            f"{format_value(d['throw_distance'], units.length)}")


def hill_fp_json(r: dict, release_speed: float, slide: float, units: Units) -> dict:
    return {
        "command": "hill-fp",
        "pedthrow_version": pt.__version__,
        "units": units.as_dict(),
        "release_speed": release_speed,
        "slide": slide,
        "height": units.from_si(r["h"], "length"),
        "f_p": r["f_p"],
        "f_p_equation": "Eq 21 (corrected for the ground impact)",
        "hill_drag": r["hill_drag"],
        "hill_drag_equation": "Eq 19 (uncorrected)",
    }


def format_hill_fp(r: dict, units: Units) -> str:
    return "\n".join([
        "Pedestrian drag factor from a sliding test (Hill; Brach & Han Eqs 19-21)",
        f"  release speed {format_value(r['release_speed'], units.speed)}, slide "
        f"{format_value(r['slide'], units.length)}, release height "
        f"{format_value(r['height'], units.length)}",
        f"  {'f_p corrected for ground impact':<34} {'Eq 21':<8} {format_value(r['f_p'])}",
        f"  {'Hill drag, uncorrected':<34} {'Eq 19':<8} {format_value(r['hill_drag'])}",
    ])


def rest_gap_json(r: RestGap) -> dict:
    u, m = r.case.units, r.motion
    lengths = {k: u.from_si(getattr(m, k), "length") for k in ("s_0", "s_1", "s_2", "s_p", "d")}
    return {
        "command": "rest-gap",
        "pedthrow_version": pt.__version__,
        "units": u.as_dict(),
        "collision": r.case.collision,
        "vehicle_speed": r.case.speed,
        "a_2": r.a_2,
        "throw_distance_given": r.throw_given,
        "parameters": parameters_in(u, r.case.parameters),
        "t_0": float(m.t_0),
        "t_c1": float(m.t_c1),
        "t_c": float(m.t_c),
        **lengths,
        "equation": "Eq 11: d = s_0 + s_1 + s_2 - s_p",
    }


def format_rest_gap(r: RestGap) -> str:
    d = rest_gap_json(r)
    L = r.case.units.length
    source = "given" if d["throw_distance_given"] else "model, Eqs 1-10"
    rows = [
        ("s_0 travel while the pedestrian covers x_L", d["s_0"], L),
        ("s_1 travel at constant speed", d["s_1"], L),
        (f"s_2 braking to rest at {format_value(d['a_2'])} g", d["s_2"], L),
        (f"s_p throw distance ({source})", d["s_p"], L),
        ("d = s_0 + s_1 + s_2 - s_p (Eq 11)", d["d"], L),
        ("t_0 end of s_0", d["t_0"], "s"),
        ("t_c1 braking starts", d["t_c1"], "s"),
        ("t_c vehicle at rest", d["t_c"], "s"),
    ]
    return "\n".join([
        "Rest positions: Brach & Han, Eq 11",
        f"{collision_name(r.case.collision)}, impact speed v_c0 = "
        f"{format_value(d['vehicle_speed'], r.case.units.speed)}",
        "",
        *(f"  {label:<46} {format_value(value, unit):>12}" for label, value, unit in rows),
        "",
        "  d > 0: the vehicle comes to rest beyond the pedestrian.",
    ])


def table_columns(units: Units, v, s_p, comps) -> tuple[list[str], list[list[float]]]:
    """The header and rows of a speed-throw table in user units."""
    import numpy as np

    header = [f"speed [{units.speed}]", f"throw [{units.length}]", "t_R [s]",
              f"R [{units.length}]", f"s [{units.length}]", f"x_L [{units.length}]", "stuck"]
    columns = [
        np.atleast_1d(units.from_si(v, "speed")),
        np.atleast_1d(units.from_si(s_p, "length")),
        np.atleast_1d(comps.t_R),
        np.atleast_1d(units.from_si(comps.R, "length")),
        np.atleast_1d(units.from_si(comps.s, "length")),
        np.atleast_1d(units.from_si(comps.x_L, "length")),
        np.atleast_1d(comps.stuck).astype(int),
    ]
    return header, [list(row) for row in zip(*columns, strict=True)]


# ------------------------------------------------------------------ ranges


def percentile_tag(q: float, percentiles) -> str:
    """What the percentile ``q`` of ``percentiles`` is to a range: ``"median"`` (the 50th),
    ``"low"`` (the lowest, below 50), ``"high"`` (the highest, above 50), else ``""``."""
    if q == 50:
        return "median"
    if q == min(percentiles) and q < 50:
        return "low"
    return "high" if q == max(percentiles) and q > 50 else ""


def speed_summary(dist, speeds, speed) -> dict:
    """A distribution of the speed as its JSON gives it: ``percentiles`` (each with its
    ``speed``), ``low``, ``median``, ``high``, ``mean`` and ``sd``; ``dist`` has the
    percentiles and the summary (the core's SpeedRange or Posterior, SI), ``speeds`` the
    speeds at the percentiles, ``speed`` converts a speed to the user's unit."""
    return {
        "percentiles": [{"percentile": q, "speed": speed(v)}
                        for q, v in zip(dist.percentiles, speeds, strict=True)],
        **{key: speed(getattr(dist, key)) for key in ("low", "median", "high", "mean", "sd")},
    }


def sensitivity_rows(rng: RangeResult) -> list[dict]:
    """The one-at-a-time rows of a range's sensitivity, in user units."""
    if rng.sensitivity is None:
        return []
    u = rng.units
    rows = []
    for r in rng.sensitivity.rows:
        name = "throw" if r.parameter == "s_p" else r.parameter
        kind = "length" if name == "throw" else next(
            p.kind for p in MODEL_PARAMETERS if p.name == name)
        per = u.from_si(1.0, kind)  # user units per SI unit of the parameter
        rows.append({
            "parameter": name,
            "value": u.from_si(r.value, kind),
            "unit": u.of(kind),
            "derivative": (u.from_si(r.derivative, "speed_per_length") if kind == "length"
                           else u.from_si(r.derivative, "speed") / per),
            "derivative_unit": f"{u.speed} per {u.of(kind) or 'unit'}",
            "elasticity": r.elasticity,
            "low": u.from_si(r.low, kind),
            "high": u.from_si(r.high, kind),
            "speed_low": u.from_si(r.speed_low, "speed"),
            "speed_high": u.from_si(r.speed_high, "speed"),
        })
    return rows


def range_json(rng: RangeResult) -> dict:
    r = rng.result
    u = rng.units
    out = {
        "command": "range",
        "pedthrow_version": pt.__version__,
        "units": u.as_dict(),
        "collision": rng.collision,
        "throw_distance": rng.throw,
        "parameters": parameters_in(u, pt.resolve_parameters(rng.collision,
                                                             **rng.case.spread_centres)),
        "spreads": rng.spreads,
        "method": "Monte Carlo: every draw solved with the exact inverse of Eqs 1-10 "
                  "(pedthrow.speed_range)",
        "samples": r.n,
        "seed": r.seed,
        **speed_summary(r, r.speeds, rng.speed),
        "deterministic_speed": rng.speed(r.deterministic),
        "ill_conditioned": r.ill_conditioned,
        "ill_conditioned_note": "draws where the throw does not determine the speed "
                                "(dv_c0/ds_p above pedthrow.CONDITIONING_LIMIT): given no "
                                "speed (nan in --sample-out) and left out of the "
                                "percentiles, mean and sd",
        "truncated": dict(r.truncated),
        "notes": rng.notes,
    }
    if rng.sensitivity is not None:
        out["sensitivity"] = {
            "method": "one at a time (pedthrow.sensitivity): dv/dp by central difference "
                      "of the exact inverse; the speed with one parameter at its low/high "
                      "percentile, the others at their values",
            "levels": list(rng.sensitivity.levels),
            "speed": rng.speed(rng.sensitivity.speed),
            "rows": sensitivity_rows(rng),
        }
    if rng.sample_file is not None:
        out["sample_file"] = rng.sample_file
    return out


def format_range(rng: RangeResult) -> str:
    u = rng.units
    r = rng.result
    d = range_json(rng)
    fmt = format_value
    lines = [
        "Impact speed range from throw distance: Brach & Han, SAE 2001-01-0898",
        f"{collision_name(rng.collision)}, throw distance s_p = {fmt(rng.throw, u.length)}",
        f"Monte Carlo: {r.n:,} draws, seed {r.seed} (the same seed gives the same numbers), "
        "each solved with the exact inverse of Eqs 1-10",
        "",
        "Spreads (user units)",
        *(f"  {name:<8} {text}" for name, text in rng.spreads.items()),
        "",
        f"  {'percentile':<12} {'speed':>12}",
    ]
    for q, v in zip(r.percentiles, r.speeds, strict=True):
        lines.append(f"  {percentile_label(q):>9} %  {fmt(rng.speed(v), u.speed):>12}   "
                     f"{percentile_tag(q, r.percentiles)}")
    lines += [
        f"  {'RANGE':<12} {fmt(d['low'], u.speed)} - {fmt(d['median'], u.speed)} - "
        f"{fmt(d['high'], u.speed)}   (low - median - high)",
        f"  {'mean, sd':<12} {fmt(d['mean'], u.speed)}, {fmt(d['sd'], u.speed)}",
        f"  deterministic speed, every input at its central value: "
        f"{fmt(d['deterministic_speed'], u.speed)}",
        "  draws redrawn into a parameter's domain: "
        + (", ".join(f"{k} {v}" for k, v in r.truncated.items()) or "none"),
    ]
    if r.ill_conditioned:
        limit = u.from_si(pt.CONDITIONING_LIMIT, "speed_per_length")
        lines.append(
            f"  draws given no speed: {r.ill_conditioned:,} of {r.n:,}, where the throw does "
            f"not determine it (dv/ds_p above {limit:.4g} {unit_label(u, 'speed_per_length')}"
            "); left out of the percentiles, mean and sd")
    if rng.sensitivity is not None:
        lo, hi = rng.sensitivity.levels
        lines += [
            "",
            f"Sensitivity, one parameter at a time (the others at their values); low/high = "
            f"the {ordinal(lo)}/{ordinal(hi)} percentile of its spread",
            f"  {'param':<7} {'value':>12} {'dv/dp':>22} {'elasticity':>10} "
            f"{'low - high':>20} {'speed at low - high':>26}",
        ]
        for row in d["sensitivity"]["rows"]:
            unit = row["unit"]
            per = f"{u.speed}/{unit}" if unit else u.speed
            if math.isfinite(row["low"]):
                span = f"{fmt(row['low'], unit)} - {fmt(row['high'], unit)}"
                speeds = f"{fmt(row['speed_low'], u.speed)} - {fmt(row['speed_high'], u.speed)}"
            else:
                span, speeds = "fixed", ""
            lines.append(
                f"  {row['parameter']:<7} {fmt(row['value'], unit):>12} "
                f"{_number(row['derivative'], '.4g'):>13} {per:<8} "
                f"{_number(row['elasticity'], '.3f'):>10} "
                f"{span:>20} {speeds:>26}"
            )
    if rng.sample_file:
        without = f" ({r.ill_conditioned:,} without a speed: nan)" if r.ill_conditioned else ""
        lines += ["", f"draws written to {rng.sample_file}{without}"]
    return _case_text(lines, rng, d, spread=rng.spreads)


# ------------------------------------------------------------------ fits

_SUMMARY_KINDS = {
    "A_model": "recon_a", "B_model": "length", "mean_model": "length", "sd_model": "length",
    "f_eq": "ratio", "se_f_eq": "ratio", "mean_index": "length", "sd_index": "length",
    "A": "recon_a", "se_A": "recon_a", "B": "length", "se_B": "length",
    "mean_reconstruction": "speed", "sd_reconstruction": "speed",
    "f_p_eq24": "ratio", "f_p_eq24_physical": "flag", "n": "count",
}


def _summary_kind(key: str) -> str:
    if key in _SUMMARY_KINDS:
        return _SUMMARY_KINDS[key]
    if key.endswith("_at_bound"):
        return "flag"
    return next(p.kind for p in MODEL_PARAMETERS if p.name == key.removeprefix("se_"))


def _user(units: Units, value: float, kind: str) -> float:
    if kind in ("flag", "count", "ratio", "angle"):
        return float(value)
    return units.from_si(value, kind)


def fit_json(result) -> dict:
    """``pedthrow fit``'s result in the user's units (its JSON)."""
    units, data = result.units, result.data
    m, rec, idx = result.fit
    summary = result.fit.summary()
    kinds = {k: _summary_kind(k) for k in summary}
    parameters = []
    for i, pname in enumerate(m.parameters):
        kind = next(p.kind for p in MODEL_PARAMETERS if p.name == pname)
        lo, hi = m.bounds[i]
        parameters.append({
            "name": pname,
            "value": _user(units, float(m.values[i]), kind),
            "standard_error": _user(units, float(m.standard_errors[i]), kind),
            "conditional_standard_error": _user(
                units, float(m.conditional_standard_errors[i]), kind),
            "at_bound": bool(m.at_bound[i]),
            "bounds": [_user(units, lo, kind), _user(units, hi, kind)],
            "unit": units.of(kind),
        })
    fixed = parameters_in(units, {k: v for k, v in m.model_parameters.items()
                                  if k != "collision"})
    L, S = units.length, units.speed

    def stats(s, unit):
        return {"mean": _user(units, s.mean, unit), "sd": _user(units, s.sd, unit)}

    return {
        "command": "fit",
        "pedthrow_version": pt.__version__,
        "units": units.as_dict(),
        "collision": result.case.collision,
        "file": data.path,
        "n": m.n,
        "residual_sign": "model minus measured (Eqs 22, 23)",
        "model": {
            "equation": "Eq 22: least squares in throw of the model, Eqs 1-10",
            "parameters": parameters,
            "model_parameters": fixed,
            "A": _user(units, m.A, "recon_a"),
            "B": _user(units, m.B, "length"),
            "A_B_equations": "Eqs 18 and 16 with the fitted parameters (x_L averaged over the "
                             "data's speeds, as Table 2)",
            "residuals": {**stats(m.statistics, "length"), "unit": L,
                          "values": [_user(units, x, "length") for x in m.residuals]},
            "notes": list(m.notes),
        },
        "reconstruction": {
            "equation": "Eq 23: least squares in speed of Eq 17, v = A sqrt(s_p - B)",
            "A": _user(units, rec.A, "recon_a"),
            "se_A": _user(units, float(rec.standard_errors[0]), "recon_a"),
            "A_unit": unit_label(units, "recon_a"),
            "B": _user(units, rec.B, "length"),
            "se_B": _user(units, float(rec.standard_errors[1]), "length"),
            "B_unit": L,
            "n_below_B": rec.n_below_B,
            "eq24": {"f_p": rec.drag_factor.f_p, "physical": rec.drag_factor.physical,
                     "reason": rec.drag_factor.reason,
                     "x_L": _user(units, rec.drag_factor.x_L, "length"),
                     "h": _user(units, rec.drag_factor.h, "length")},
            "residuals": {**stats(rec.statistics, "speed"), "unit": S,
                          "values": [_user(units, x, "speed") for x in rec.residuals]},
            "notes": list(rec.notes),
        },
        "index": {
            "equation": "Eq 13: f_eq by least squares of the throw deviations",
            "f_eq": idx.f_eq,
            "se_f_eq": idx.standard_error,
            "residuals": {**stats(idx.statistics, "length"), "unit": L,
                          "values": [_user(units, x, "length") for x in idx.residuals]},
        },
        "summary": {k: _user(units, v, kinds[k]) for k, v in summary.items()},
        "summary_units": {k: unit_label(units, kinds[k]) for k in summary},
    }


def _pm(value, se, unit=""):
    text = format_value(value, unit) if unit else f"{value:.4g}"
    se_text = "no se" if se is None or not math.isfinite(se) else (
        f"± {format_value(se, unit)}" if unit else f"± {se:.2g}")
    return f"{text} {se_text}"


def format_fit(r: dict, units: Units) -> str:
    L, S = units.length, units.speed
    fmt = format_value
    m, rec, idx = r["model"], r["reconstruction"], r["index"]
    lines = [
        "Throw model fitted to test data: Brach & Han, SAE 2001-01-0898, Eqs 22-24 and 13",
        f"{collision_name(r['collision'])}, {r['n']} tests from {r['file']} "
        f"(speeds in {S}, throws in {L}); residuals are model minus measured",
        "",
        "Eq 22, least squares in throw of the model (Eqs 1-10)  [± standard error]",
    ]
    for p in m["parameters"]:
        unit = p["unit"]
        bound = "  AT BOUND" if p["at_bound"] else ""
        lines.append(
            f"  {p['name']:<7} {_pm(p['value'], p['standard_error'], unit):<28} bounds "
            f"{fmt(p['bounds'][0], unit)} to {fmt(p['bounds'][1], unit)}{bound}"
        )
    lines += [
        f"  A, B (Eqs 18, 16, x_L averaged over the data)  {m['A']:.4g} {S}/sqrt({L}), "
        f"{fmt(m['B'], L)}",
        f"  residuals: mean {fmt(m['residuals']['mean'], L)}, sd {fmt(m['residuals']['sd'], L)}",
        "",
        "Eq 23, least squares in speed of Eq 17, v = A sqrt(s_p - B)",
        f"  A       {_pm(rec['A'], rec['se_A'])} {rec['A_unit']}",
        f"  B       {_pm(rec['B'], rec['se_B'], L)}",
        f"  Eq 24   f_p = (B - x_L)/h = {rec['eq24']['f_p']:.3g} "
        + ("(physical)" if rec["eq24"]["physical"] else f"NOT PHYSICAL: {rec['eq24']['reason']}"),
        f"  residuals: mean {fmt(rec['residuals']['mean'], S)}, "
        f"sd {fmt(rec['residuals']['sd'], S)}",
        "",
        "Eq 13, f_eq by least squares of the throw deviations",
        f"  f_eq    {_pm(idx['f_eq'], idx['se_f_eq'])}",
        f"  residuals: mean {fmt(idx['residuals']['mean'], L)}, "
        f"sd {fmt(idx['residuals']['sd'], L)}",
    ]
    return "\n".join(lines + _note_lines([*m["notes"], *rec["notes"]]))
