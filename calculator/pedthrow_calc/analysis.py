"""What the calculator computes from a case: the speed and the throw with their comparisons,
Eq 11's rest positions, speed ranges and their sensitivity, fits to test data, and the
curves the figures draw.

Every number comes from the core; each function takes a :class:`~pedthrow_calc.case.Case`
(inputs already in SI) and returns its results in SI, for :mod:`pedthrow_calc.text`,
:mod:`pedthrow_calc.report`, :mod:`pedthrow_calc.figure` and the window to show in the
user's units. An error of the core is translated into an
:class:`~pedthrow_calc.case.InputError` naming the option to correct. The core's
``pedthrow.uncertainty`` and ``pedthrow.fitting`` (scipy) are imported inside the functions
that need them, so that ``pedthrow speed`` starts without them.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field

import pedthrow as pt

from .case import (
    Case,
    Draws,
    InputError,
    TestData,
    Units,
    core_error,
    kind_of,
    options_of,
    or_nan,
    ordinal,
    quiet_numerics,
    require_finite,
    short_throw_error,
    with_culprits,
)
from .files import write_atomically

__all__ = [
    "VALIDATED_SPEED",
    "F_P_BOUNDS",
    "Comparison",
    "CaseResult",
    "SpeedResult",
    "ThrowResult",
    "RestGap",
    "RangeResult",
    "FitResult",
    "compute_speed",
    "compute_throw",
    "compute_rest_gap",
    "compute_feq",
    "compute_hill_fp",
    "speed_throw_table",
    "compute_range",
    "write_sample",
    "compute_fit",
    "case_curves",
    "eq17",
]

VALIDATED_SPEED = 25.0
"""Speed above which the calculator adds a caution note and its figure is shaded, [m/s]
(90 km/h): pedthrow's threshold, not the paper's. The paper's text does not state the
speeds its test data cover (docs/model.md, 'Domain and the speeds covered')."""

F_P_BOUNDS = (0.70, 0.80)
"""Table 1's range of the pedestrian drag factor, 0.7 <= f_p <= 0.8: the report and the
figures give the deterministic speed and the curve at both ends."""


@dataclass(frozen=True)
class Comparison:
    """Another method's answer for the same case, SI (None where it has none: ``reason``)."""

    key: str
    label: str
    equation: str
    value: float | None
    kind: str  # the unit kind of the value
    reason: str = ""
    note: str = ""


class CaseResult:
    """What every result of a case shows of it: the case's units, collision and throw (the
    throw as the user gave it, in the user's length unit)."""

    case: Case

    @property
    def units(self) -> Units:
        return self.case.units

    @property
    def collision(self) -> str:
        return self.case.collision

    @property
    def throw(self) -> float:
        """The throw as the user gave it [user length unit]."""
        return self.case.throw


def _comparison(key, label, equation, value_si, reason, kind, note="") -> Comparison:
    value = None if value_si is None or not math.isfinite(value_si) else float(value_si)
    return Comparison(key, label, equation, value, kind,
                      "" if value is not None else str(reason), note)


def _report(func, *args, **kwargs):
    """``(value, reason)`` of a core call made with errors="report"."""
    value, reason = func(*args, errors="report", **kwargs)
    return float(value), str(reason)


def _notes(collision, p, v_si, stuck) -> list[str]:
    notes = []
    if stuck:
        notes.append(
            "the body sticks at ground impact (Coulomb limit of Eq 9): no slide, and the "
            "reconstruction form Eqs 14-17 does not hold"
        )
    if v_si > VALIDATED_SPEED:
        notes.append(
            f"above {VALIDATED_SPEED:g} m/s ({VALIDATED_SPEED * 3.6:g} km/h), pedthrow's "
            "caution threshold: check the case against test data at such speeds (the paper "
            "states no speed range for its data)"
        )
    if collision != "wrap":
        notes.append("the Eq 12 indices were fitted to adult wrap collisions")
    if float(p["phi"]) != 0.0:
        notes.append("Eq 12 and Searle's equation assume a flat road")
    return notes


# ------------------------------------------------------------------ speed and throw


@dataclass
class SpeedResult(CaseResult):
    """Impact speed from a throw distance and its comparison with other methods (SI)."""

    case: Case
    speed_si: float  # Brach & Han, exact inverse of Eqs 1-10, [m/s]
    components: object  # the core's ThrowComponents at that speed
    f_eq: float
    comparisons: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    # the core's SpeedConditioning at the throw (SI): dv_c0/ds_p and the speeds of s_p -+ u;
    # None where the band has no upper speed (conditioning_reason says why)
    conditioning: object = None
    conditioning_reason: str = ""
    throw_uncertainty_si: float = pt.THROW_UNCERTAINTY  # the band's u, [m]

    @property
    def speed(self) -> float:
        """The impact speed in the user's speed unit."""
        return self.units.from_si(self.speed_si, "speed")

    @property
    def stuck(self) -> bool:
        return bool(self.components.stuck)


def _conditioning(case: Case, throw_uncertainty: float | None):
    """``(SpeedConditioning or None, reason)`` of the case's throw for +-``throw_uncertainty``
    [m] (None: the core's default, 0.1 m). A band the core refuses (s_p + u beyond the throw
    at 150 m/s) is an InputError naming ``--throw-uncertainty`` when the user gave u, else no
    band, with the reason: the speed itself stands."""
    u = pt.THROW_UNCERTAINTY if throw_uncertainty is None else throw_uncertainty
    try:
        return pt.speed_conditioning(case.s_p, collision=case.collision,
                                     throw_uncertainty=u, **case.given), ""
    except (ValueError, ArithmeticError) as exc:
        band = isinstance(exc, pt.DomainError) and exc.parameter == "throw_uncertainty"
        if throw_uncertainty is None and (band or isinstance(exc, ArithmeticError)):
            return None, str(exc)
        if isinstance(exc, ArithmeticError):
            raise
        raise core_error(exc, case.units, {"s_p": "THROW",
                                           "throw_uncertainty": "--throw-uncertainty"}) from None


def compute_speed(case: Case, throw_uncertainty: float | None = None) -> SpeedResult:
    """Impact speed for the case's measured throw, with its conditioning (dv_c0/ds_p and the
    speeds of the throw +- ``throw_uncertainty`` [m], default the core's 0.1 m), the Eq 12
    index speeds, Searle's launch speeds and f_eq (Eq 13). InputError naming the option for
    a case outside the model's domain (a throw below the minimum throw: THROW, in the user's
    units; a speed the throw does not determine: the inputs the core names)."""
    given, s_p, collision = case.given, case.s_p, case.collision
    try:
        v = or_nan(pt.vehicle_speed, s_p, collision=collision, **given)
        require_finite(v, "THROW", case.typed.get("throw"), "impact speed", given_si=given,
                       given=case.typed,
                       recompute=lambda q: pt.vehicle_speed(s_p, collision=collision, **q))
        comps = pt.throw_components(v, collision=collision, **given)
    except InputError:
        raise
    except ValueError as exc:
        error = short_throw_error(exc, s_p, collision, given, option="THROW",
                                  typed=case.typed.get("throw"), units=case.units) or \
            core_error(exc, case.units, {"s_p": "THROW"})
        if error.parameter == "THROW":  # outside the throws of these parameters: which?
            error = with_culprits(error, given, lambda q: pt.vehicle_speed(
                s_p, collision=collision, **q))
        raise error from None
    conditioning, conditioning_reason = _conditioning(case, throw_uncertainty)
    u = pt.THROW_UNCERTAINTY if throw_uncertainty is None else float(throw_uncertainty)
    p = case.parameters
    comparisons = []
    for key, label in (("evans-smith", "Evans & Smith"), ("happer", "Happer et al.")):
        value, reason = _report(pt.index_speed, s_p, coefficients=key)
        comparisons.append(_comparison(f"index_{key}", f"index speed, {label}", "Eq 12",
                                       value, reason, "speed", note="vehicle speed"))
    searle_note = f"launch speed, h and mu of the model (mu = {float(p['mu']):.3g})"
    for key, func, label in (
        ("searle_min", pt.searle_min_speed, "Searle, minimum"),
        ("searle_max", pt.searle_max_speed, "Searle, maximum"),
    ):
        value, reason = _report(func, s_p, h=p["h"], mu=p["mu"])
        comparisons.append(_comparison(key, label, "Searle 1983", value, reason, "speed",
                                       note=searle_note))
    # NaN (shown as n/a) where f_eq is beyond floating point, e.g. for a speed of 1e-307 m/s
    f_eq = pt.feq(v, s_p, errors="nan") if s_p > 0 else math.nan
    return SpeedResult(case=case, speed_si=float(v), components=comps, f_eq=float(f_eq),
                       comparisons=comparisons,
                       notes=_notes(collision, p, v, bool(comps.stuck)),
                       conditioning=conditioning, conditioning_reason=conditioning_reason,
                       throw_uncertainty_si=u)


@dataclass
class ThrowResult(CaseResult):
    """Throw distance from an impact speed, with the intermediates of Eqs 1-10 (SI)."""

    case: Case
    throw_si: float
    components: object
    comparisons: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    @property
    def speed(self) -> float:
        """The impact speed as the user gave it [user speed unit]."""
        return self.case.speed

    @property
    def throw(self) -> float:
        """The throw of the model at the speed [user length unit]."""
        return self.units.from_si(self.throw_si, "length")


def compute_throw(case: Case) -> ThrowResult:
    """Throw distance for the case's impact speed, Eqs 1-10, with the Eq 12 index throws."""
    given, v, collision = case.given, case.v_c0, case.collision
    try:
        s_p = or_nan(pt.throw_distance, v, collision=collision, **given)
        require_finite(s_p, "SPEED", case.typed.get("speed"), "throw distance",
                       given_si=given, given=case.typed,
                       recompute=lambda q: pt.throw_distance(v, collision=collision, **q))
        comps = pt.throw_components(v, collision=collision, **given)
    except InputError:
        raise
    except ValueError as exc:
        raise core_error(exc, case.units, {"v_c0": "SPEED"}) from None
    comparisons = []
    for key, label in (("evans-smith", "Evans & Smith"), ("happer", "Happer et al.")):
        value, reason = _report(pt.index_throw_distance, v, coefficients=key)
        comparisons.append(_comparison(f"index_{key}", f"index throw, {label}", "Eq 12",
                                       value, reason, "length"))
    return ThrowResult(case=case, throw_si=float(s_p), components=comps,
                       comparisons=comparisons,
                       notes=_notes(collision, case.parameters, v, bool(comps.stuck)))


@dataclass(frozen=True)
class RestGap:
    """Eq 11: the vehicle's travel to rest and its separation from the pedestrian (SI)."""

    case: Case
    motion: object  # the core's VehicleMotion
    a_2: float  # [g]
    throw_given: bool


def compute_rest_gap(case: Case, *, s_1: float = 0.0, a_2: float = 0.5,
                     s_p: float | None = None) -> RestGap:
    """Vehicle travel to rest and the rest separation d, Eq 11, at the case's speed;
    ``s_1`` [m] at constant speed before braking at ``a_2`` [g]; ``s_p`` [m] the measured
    throw (None: the model's)."""
    # the model's parameters and the command's own inputs, each with its default: an
    # overflowing answer is blamed on the one whose default makes it finite
    defaults = {"s_1": 0.0, "a_2": 0.5, "s_p": None}
    given = {**case.given, "s_1": s_1, "a_2": a_2, **({"s_p": s_p} if s_p is not None else {})}

    def motion(params):
        params = dict(params)
        own = {k: params.pop(k, default) for k, default in defaults.items()}
        return pt.vehicle_motion(case.v_c0, collision=case.collision, **own, **params)

    try:
        m = or_nan(motion, given)
    except ValueError as exc:
        raise core_error(
            exc, case.units, {"v_c0": "SPEED", "s_1": "--s-1", "a_2": "--a-2", "s_p": "--throw"}
        ) from None
    require_finite(m if m is math.nan else tuple(m), "SPEED", case.typed.get("speed"),
                   "rest separation", recompute=lambda q: tuple(motion(q)), given_si=given,
                   given=case.typed, options={"s_1": "--s-1", "a_2": "--a-2", "s_p": "--throw"})
    return RestGap(case=case, motion=m, a_2=a_2, throw_given=s_p is not None)


def compute_feq(v_c0: float, s_p: float, *, units: Units, typed=None) -> float:
    """Eq 13, f_eq = v_c0^2 / (2 g s_p), from SI speed and throw."""
    try:
        value = pt.feq(v_c0, s_p)
    except ValueError as exc:
        raise core_error(exc, units, {"v_c0": "SPEED", "s_p": "THROW", "g": ""}) from None
    require_finite(value, "SPEED", typed, "f_eq")
    return float(value)


def compute_hill_fp(v: float, s: float, *, units: Units, h: float | None = None,
                    typed=None, typed_height=None) -> dict:
    """Hill's drag from a sliding test, corrected for the ground impact (Eq 21), and the
    uncorrected Eq 19, from SI release speed ``v``, slide ``s`` and height ``h`` (None: the
    core's 0.1 m). Returns ``{"f_p", "hill_drag", "h"}`` (h in m)."""
    kwargs = {} if h is None else {"h": h}
    names = {"v_p0": "RELEASE_SPEED", "s": "SLIDE", "h": "--height", "g": ""}  # no --g
    try:
        corrected = pt.hill_fp(v, s, **kwargs)
        uncorrected = pt.hill_drag(v, s)
    except ValueError as exc:
        raise core_error(exc, units, names) from None
    require_finite([corrected, uncorrected], "RELEASE_SPEED", typed, "drag factor",
                   recompute=lambda q: pt.hill_fp(v, s, **q), given_si=kwargs,
                   given={"h": typed_height}, options={"h": "--height"})
    h_used = kwargs.get("h", inspect.signature(pt.hill_fp).parameters["h"].default)
    return {"f_p": corrected, "hill_drag": uncorrected, "h": h_used}


def speed_throw_table(case: Case, xs_si, *, by: str = "speed", typed_start=None,
                      typed_stop=None):
    """A speed-throw table: ``by="speed"`` the throw at the speeds ``xs_si`` [m/s],
    ``by="throw"`` the speed for the throws ``xs_si`` [m]; returns ``(v, s_p, components)``,
    SI arrays."""
    import numpy as np

    given, collision = case.given, case.collision
    xs_si = np.asarray(xs_si, dtype=float)
    try:
        if by == "speed":
            v = xs_si
            s_p = pt.throw_distance(v, collision=collision, **given)
        else:
            s_p = xs_si
            try:
                v = pt.vehicle_speed(s_p, collision=collision, **given)
            except ValueError as exc:
                error = short_throw_error(exc, float(xs_si[0]), collision, given,
                                          option="--from", typed=typed_start,
                                          units=case.units)
                raise error or exc from None
        require_finite([v, s_p], "--to", typed_stop, "table row", given_si=given,
                       given=case.typed,
                       recompute=lambda q: (pt.throw_distance if by == "speed" else
                                            pt.vehicle_speed)(xs_si, collision=collision, **q))
        comps = pt.throw_components(v, collision=collision, **given)
    except InputError:
        raise
    except ValueError as exc:
        raise core_error(exc, case.units, {"v_c0": "--from/--to", "s_p": "--from/--to"}
                         ) from None
    return v, s_p, comps


# ------------------------------------------------------------------ the figures' curves


def case_curves(collision: str, given_si: dict, v_max: float, *, points: int = 241,
                f_p_values=F_P_BOUNDS) -> dict:
    """Throw distance against speed for the figures [SI]: the case's model, the model at
    each f_p of ``f_p_values`` (mu following f_p unless given), the Eq 12 index curves.

    Returns ``{"v": speeds, "model": throws, "f_p": {f_p: throws}, "index": {key:
    throws}}``; a point outside the model's domain is NaN (a gap in the curve).
    """
    import numpy as np

    v = np.linspace(0.0, min(float(v_max), pt.V_MAX), points)  # the speeds the core accepts
    with quiet_numerics():
        model = pt.throw_distance(v, collision=collision, errors="nan", **given_si)
        by_fp = {}
        for f in f_p_values:
            params = dict(given_si, f_p=f)
            by_fp[f] = pt.throw_distance(v, collision=collision, errors="nan", **params)
        index = {key: pt.index_throw_distance(v, coefficients=key)
                 for key in ("evans-smith", "happer")}
    return {"v": v, "model": model, "f_p": by_fp, "index": index}


def eq17(central: SpeedResult) -> dict:
    """Eq 17 (with Eqs 15, 16, 18) for the case where it holds: a flat road, mu = f_p, no
    sticking; with Fig 3's x_L taken at the solved speed. SI: ``A`` [m/s per sqrt(m)],
    ``B`` [m], ``value`` [m/s] or None with ``reason``."""
    case = central.case
    params = case.parameters
    reasons = []
    if float(params["phi"]) != 0.0:
        reasons.append(f"it assumes a flat road (φ ≈ 0); here φ = {float(params['phi']):g}°")
    if float(params["mu"]) != float(params["f_p"]):
        reasons.append("it assumes μ = f_p")
    if central.stuck:
        reasons.append("the body sticks at ground impact (Eq 9), where Eqs 14-17 do not hold")
    bilinear = isinstance(params["x_L"], pt.BilinearXL)
    kwargs = {k: params[k] for k in ("theta", "h", "f_p", "alpha", "m_c", "m_p", "g")}
    coefficients = pt.reconstruction_coefficients(
        collision=case.collision, x_L=params["x_L"],
        v_c0=central.speed_si if bilinear else None, **kwargs)
    value, reason = pt.eq17_speed(case.s_p, coefficients.A, coefficients.B, errors="report")
    if str(reason):
        reasons.append(str(reason))
    return {
        "A": float(coefficients.A),
        "B": float(coefficients.B),
        "x_L_note": ("x_L of Fig 3 taken at the solved speed" if bilinear else ""),
        "holds": not reasons,
        "reason": "; ".join(reasons),
        "value": float(value) if not reasons else None,
    }


# ------------------------------------------------------------------ speed ranges


@dataclass
class RangeResult(CaseResult):
    """A speed range for a case; ``result`` is the core's SpeedRange (SI)."""

    case: Case
    draws: Draws
    result: object
    sensitivity: object | None = None
    sample_file: str | None = None
    notes: list = field(default_factory=list)

    @property
    def spreads(self) -> dict:
        """``"throw"`` or parameter name -> the distribution as shown, user units."""
        return self.case.spread_texts

    def speed(self, value_si):
        """A speed of the range in the user's unit."""
        return self.units.from_si(value_si, "speed")


_ARGUMENT_OPTIONS = {"percentiles": "--percentiles", "levels": "--percentiles",
                     "n": "--samples", "seed": "--seed", "collision": "--collision"}
"""Options of the core's non-model arguments of a range (the names its DomainError uses)."""


def _range_error(exc: ValueError, units: Units, spread_names, given_names=(),
                 default: str = "input", draws: bool = False) -> InputError:
    """The core's error of a range, blamed from its attributes (``parameter``, ``related``):
    a model input by its option (THROW for s_p), and by ``--spread NAME`` where it has a
    spread (its option too only when its value was given as well); the core's other
    arguments by their options (``--percentiles``, ``--samples``, ``--seed``).

    ``draws``: the error is the Monte Carlo draws' (the case at the central values was
    accepted), so where no input blamed has a spread, every spread is named too (the
    draws of alpha can ask for a speed above the limit for the throw)."""
    if not isinstance(exc, pt.DomainError):
        return InputError(default, str(exc))
    error = core_error(exc, units, {"s_p": "THROW", **_ARGUMENT_OPTIONS})
    parts, names, spreads = [], [], []
    for name in exc.parameters:
        if name in _ARGUMENT_OPTIONS:
            parts.append(_ARGUMENT_OPTIONS[name])
            continue
        names.append(name)
        spread = name in spread_names
        if not spread or name == "s_p" or name in given_names:
            parts.append(options_of((name,), {"s_p": "THROW"}))
        if spread:
            spreads.append(name)
            parts.append(options_of((), spreads=(name,)))
    if draws and names and not spreads:
        spreads = sorted(set(spread_names) - {"s_p"}) + (["s_p"] if "s_p" in spread_names
                                                          else [])
        parts += [options_of((), spreads=(name,)) for name in spreads]
    return InputError("/".join(dict.fromkeys(parts)) or error.parameter, error.message,
                      names=names, spreads=spreads)


def _levels_error(exc: ValueError, units: Units, spread_names, given_names,
                  levels) -> InputError:
    """An error of the sensitivity after the range itself was computed: it comes from the
    levels, the lowest and highest of ``--percentiles``, at which the sensitivity puts each
    spread parameter. Blamed on ``--percentiles`` and the spreads the error names (every
    spread where it names none); the core's own reason is kept where it is about the levels,
    and otherwise said from its attributes (the parameter, its value there, its range)."""
    error = _range_error(exc, units, spread_names, given_names)
    if not isinstance(exc, pt.DomainError):
        return InputError("--percentiles", error.message)
    if set(exc.parameters) & {"levels", "percentiles"}:
        return error  # the core's refusal of the levels themselves (no finite quantile)
    spreads = [n for n in exc.parameters if n in spread_names] or sorted(spread_names)
    parts = ["--percentiles", *(options_of((), spreads=(n,)) for n in spreads)]
    at = f" = {exc.value:.6g}" if isinstance(exc.value, int | float) else ""
    low, high = (ordinal(q) for q in levels)
    valid = f" ({exc.valid})" if exc.valid else ""
    return InputError(
        "/".join(parts),
        f"the sensitivity sets each spread parameter to its {low} and {high} percentile "
        f"(the lowest and highest of --percentiles), and there the model refuses "
        f"{exc.parameter}{at}{valid}: give percentiles nearer 50, or a narrower spread",
        names=error.names, spreads=tuple(spreads))


def _central_case_ok(case: Case) -> bool:
    """Whether the case at the spreads' central values has a speed: then an error of the
    range is its draws', and the spreads are to blame with the inputs the error names."""
    central = case.central
    try:
        pt.vehicle_speed(central.s_p, collision=case.collision, **central.given)
    except ValueError:
        return False
    return True


def compute_range(case: Case, draws: Draws | None = None, *, with_sensitivity: bool = False,
                  sample: bool = False) -> RangeResult:
    """The speed range for a case with spreads (:func:`pedthrow_calc.case.read_spreads`):
    the core's Monte Carlo (:func:`pedthrow.speed_range`), every draw solved with the exact
    inverse, and with ``with_sensitivity`` the one-at-a-time sensitivity
    (:func:`pedthrow.sensitivity`); ``sample`` keeps the draws."""
    import pedthrow.uncertainty as unc  # scipy.special: only for a range

    draws = draws or Draws()
    dists, given, collision = case.spreads, case.given, case.collision
    s_p = case.s_p
    central = case.central
    kwargs = {**given, **{k: d for k, d in dists.items() if k != "s_p"}}
    qs = draws.percentiles

    def throw_refused(exc) -> InputError | None:
        """A fixed throw below the minimum throw at the spreads' centres: THROW."""
        if "s_p" in dists:
            return None
        if not isinstance(exc, pt.DomainError) or exc.parameter != "s_p":
            try:
                pt.vehicle_speed(s_p, collision=collision, **central.given)
                return None
            except ValueError as first:
                exc = first
        return short_throw_error(exc, s_p, collision, central.given, option="THROW",
                                 typed=case.typed.get("throw"), units=case.units,
                                 where=" (at the spreads' central values)")

    sens = None
    try:
        result = unc.speed_range(dists.get("s_p", s_p), collision=collision, n=draws.n,
                                 seed=draws.seed, percentiles=qs, sample=sample, **kwargs)
    except ValueError as exc:
        error = throw_refused(exc) or _range_error(
            exc, case.units, set(dists), set(given), draws=_central_case_ok(case))
        if error.names == ("s_p",):
            # outside the throws of these parameters: with which given one at its preset
            # is the range computed? (on a sample of at most 2,000 draws, the same seed)
            error = with_culprits(error, given, lambda q: unc.speed_range(
                dists.get("s_p", s_p), collision=collision, n=min(draws.n, 2000),
                seed=draws.seed, percentiles=qs,
                **{**q, **{k: d for k, d in dists.items() if k != "s_p"}}),
                note=f"{min(draws.n, 2000):,} draws of the same seed are within the "
                     "model's range")
        raise error from None
    except ArithmeticError:  # the core's arithmetic failed (an underflowed zero): blame below
        result = None
    if with_sensitivity and result is not None:
        levels = (min(qs), max(qs))
        try:
            sens = unc.sensitivity(dists.get("s_p", s_p), collision=collision,
                                   levels=levels, **kwargs)
        except ValueError as exc:
            raise _levels_error(exc, case.units, set(dists), set(given), levels) from None
        except ArithmeticError as exc:  # the arithmetic fails at a parameter's extreme
            raise InputError(
                "/".join(["--percentiles", *(options_of((), spreads=(n,)) for n in
                                             sorted(dists))]),
                f"the sensitivity sets each spread parameter to its {ordinal(levels[0])} and "
                f"{ordinal(levels[1])} percentile, and there the model's arithmetic fails "
                f"({type(exc).__name__}): give percentiles nearer 50, or narrower spreads",
                spreads=tuple(sorted(dists))) from None
    checked = math.nan if result is None else [result.low, result.high, result.deterministic]
    require_finite(checked, "THROW", case.typed.get("throw"), "speed range", given_si=given,
                   given=case.typed,
                   recompute=lambda q: pt.vehicle_speed(
                       central.s_p, collision=collision,
                       **{**q, **{k: d.nominal for k, d in dists.items() if k != "s_p"}}))
    notes = []
    if "mu" not in dists and "mu" not in given and "f_p" in dists:
        notes.append("mu follows f_p draw by draw (Table 1: mu = f_p)")
    if result.truncated:
        notes.append(
            "draws outside a parameter's domain were redrawn from the normal truncated to it: "
            + ", ".join(f"{k} {v}" for k, v in result.truncated.items())
        )
    if result.high > VALIDATED_SPEED:
        notes.append(f"the range reaches above {VALIDATED_SPEED:g} m/s, pedthrow's caution "
                     "threshold: check it against test data at such speeds (the paper "
                     "states no speed range for its data)")
    return RangeResult(case=case, draws=draws, result=result, sensitivity=sens, notes=notes)


def write_sample(path, rng: RangeResult) -> int:
    """Write the sampled speeds and the draws behind them as CSV (user units, 17 significant
    digits: every value as the core computed it), whole or not at all
    (:func:`~pedthrow_calc.files.write_atomically`); returns the number of rows."""
    import numpy as np

    r = rng.result
    u = rng.units
    columns = [u.from_si(r.sample, "speed")]
    header = [f"speed [{u.speed}]"]
    for core_name, draws in r.draws.items():
        name = "throw" if core_name == "s_p" else core_name
        kind = kind_of(name)
        columns.append(u.from_si(draws, kind) if kind in ("length", "mass") else draws)
        unit = u.of(kind)
        header.append(f"{name} [{unit}]" if unit else name)
    with write_atomically(path) as f:  # a killed run leaves no partial CSV under `path`
        np.savetxt(f, np.column_stack(columns), delimiter=",", fmt="%.17g",
                   header=",".join(header), comments="")
    return int(r.n)


# ------------------------------------------------------------------ fits


@dataclass(frozen=True)
class FitResult(CaseResult):
    """Eqs 22, 23 (with Eq 24's check) and 13 fitted to test data; ``fit`` is the core's
    TestDataFit (SI)."""

    case: Case
    data: TestData
    fit: object


def _fit_error(exc: ValueError, units: Units, data: TestData) -> InputError:
    """The core's error of a fit, blamed from its attributes: the data (``speeds``,
    ``throws``) by the file (and its line, from the error's ``index``), ``bounds`` and
    ``B_bounds`` and ``fit`` by their options, a model parameter by its option."""
    where = data.path
    index = getattr(exc, "index", None)
    if index is not None and 0 <= index < len(data.lines):
        where = f"{data.path} line {data.lines[index]}"
    if not isinstance(exc, pt.DomainError):
        return InputError(where, str(exc))
    bounds = "--bounds"
    if exc.parameter == "bounds" and exc.related:
        bounds = f"--bounds {exc.related[0]}"
    positional = {"speeds": where, "throws": where, "bounds": bounds,
                  "B_bounds": "--B-bounds", "fit": "--fit"}
    error = core_error(exc, units, positional)
    message = error.message
    if exc.parameter == "bounds" and not exc.related:  # bounds of a parameter not fitted
        message += "; give NAME=LOW:HIGH for a fitted parameter (--fit), e.g. f_p=0.7:0.8"
    parts = [positional.get(n) or options_of((n,)) for n in exc.parameters]
    if exc.parameter == "bounds":  # the bounds of one parameter: --bounds NAME, not --NAME
        parts = [bounds]
    names = tuple(n for n in exc.parameters if n in pt.DOMAINS)
    parts = list(dict.fromkeys(parts))
    if where in parts and len(parts) > 1:  # a file and options: "FILE and --B-bounds"
        parts.remove(where)
        return InputError(f"{where} and {'/'.join(parts)}", message, names=names)
    return InputError("/".join(parts), message, names=names)


def compute_fit(case: Case, data: TestData, options: dict) -> FitResult:
    """Eqs 22, 23 (with Eq 24's check) and 13 fitted to ``data`` with the case's fixed
    parameters; ``options`` from :func:`pedthrow_calc.case.read_fit_options`. The core
    checks the names fitted and their bounds; its error is blamed on the option."""
    import pedthrow.fitting as fitting  # scipy.optimize: only for a fit

    try:
        result = fitting.fit_test_data(data.speeds, data.throws, collision=case.collision,
                                       **options, **case.given)
    except ValueError as exc:
        raise _fit_error(exc, case.units, data) from None
    return FitResult(case=case, data=data, fit=result)
