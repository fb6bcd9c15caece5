"""Overflow and underflow never become a plausible number: every public function of the core
outside the throw kernel (Eqs 1-10 and its inverse) either returns a finite number in its
stated range or refuses, naming one of its arguments.

Each argument is drawn over the whole floating-point range -- ordinary values of the
argument, a log-uniform magnitude from the smallest subnormal to the largest float, the
edges (5e-324, 2.2e-308, 1e+-300, 1.8e308), infinities and NaN -- and each function is
checked in all three ``errors`` modes:

* ``"raise"``: a finite result inside the function's stated range (speeds <= V_MAX,
  distances and drag factors >= 0, ...), or a :class:`pedthrow.DomainError` whose
  ``.parameter`` or ``.related`` names an argument of the call;
* ``"report"``: never NaN with an empty reason; a reason exactly where raise mode raises,
  naming an argument; the value where it does not;
* ``"nan"``: NaN exactly where report mode gives a reason;
* an array call gives, element by element, what the scalar calls give (the fast path of
  ordinary numbers and the scaled path of extreme ones agree bit for bit).

The examples a review found (``feq(1e-300, 1e-300)`` = 0 by an underflowing v^2, a sum of
masses that overflows) are among the generated inputs, not pinned alone. Tolerances: the
range checks are exact (no tolerance): a value outside the stated range by any amount is a
failure. hill_fp <= hill_drag is allowed 4 ulp, the rounding of two different formulas, and
x_L of the bilinear model <= x2 likewise (x1 + slope (v2 - v1) rounds to x2 or next to it).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pedthrow as pt
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

INF, NAN = math.inf, math.nan
HUGE, TINY = float(np.finfo(float).max), float(np.finfo(float).tiny)
EDGES = [0.0, -0.0, 5e-324, -5e-324, TINY, 1e-308, 1e-300, 1e-200, 1e-154, 1e-100, 1e100,
         1e154, 1e200, 1e300, 1e308, HUGE, -1e-300, -1.0, -1e300, -HUGE, INF, -INF, NAN]

magnitudes = st.builds(math.ldexp, st.floats(1.0, 2.0, exclude_max=True),
                       st.integers(-1074, 1023))


@functools.cache  # one strategy a range: hypothesis analyses each new one it is given
def number(lo: float, hi: float):
    """An argument: an ordinary value in [lo, hi], or anything from the float range."""
    return st.one_of(
        st.floats(lo, hi),
        st.floats(lo, hi),
        st.sampled_from(EDGES),
        magnitudes,
        magnitudes.map(lambda x: -x),
        st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
    )


# numpy's own default ignores underflow; an overflow, a division by 0 or an invalid operation
# that reaches the caller as a warning fails the test
def RAISE():
    return np.errstate(over="raise", divide="raise", invalid="raise")


COMMON = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])


def names_an_argument(error, args) -> bool:
    return error.parameter in args or bool(set(error.related) & set(args))


def finite_in(lo: float, hi: float):
    def check(value, args):
        v = np.asarray(value, float)
        return bool(np.all(np.isfinite(v) & (v >= lo) & (v <= hi)))
    return check


def hill_fp_below_hill_drag(value, args):
    if not finite_in(0.0, HUGE)(value, args):
        return False
    drag = pt.hill_drag(args["v_p0"], args["s"], g=args["g"], errors="nan")
    return not (drag == drag) or value <= drag * (1 + 4 * np.finfo(float).eps)


# name: (function, {argument: ordinary range}, the stated range of the result)
ELEMENTWISE = {
    "feq": (pt.feq, {"v_c0": (0, 150), "s_p": (0.1, 2000), "g": (9, 10)},
            finite_in(0, HUGE)),
    "index_throw_distance": (pt.index_throw_distance,
                             {"v_c0": (0, 150), "c1": (0.05, 0.1), "c2": (0, 1)},
                             finite_in(0, HUGE)),
    "index_speed": (pt.index_speed, {"s_p": (0, 2000), "c1": (0.05, 0.1), "c2": (0, 1)},
                    finite_in(0, pt.V_MAX)),
    "searle_speed": (pt.searle_speed,
                     {"s_p": (0, 2000), "theta": (-89, 89), "h": (0, 2), "mu": (0.3, 1.2)},
                     finite_in(0, pt.V_MAX)),
    "searle_min_speed": (pt.searle_min_speed, {"s_p": (0, 2000), "h": (0, 2), "mu": (0.3, 1.2)},
                         finite_in(0, pt.V_MAX)),
    "searle_max_speed": (pt.searle_max_speed, {"s_p": (0, 2000), "h": (0, 2), "mu": (0.3, 1.2)},
                         finite_in(0, pt.V_MAX)),
    "hill_drag": (pt.hill_drag, {"v_p0": (0, 150), "s": (0.1, 100), "g": (9, 10)},
                  finite_in(0, HUGE)),
    "hill_fp": (pt.hill_fp, {"v_p0": (0, 150), "s": (0.1, 100), "h": (0, 2), "g": (9, 10)},
                hill_fp_below_hill_drag),
    "slide_distance": (pt.slide_distance,
                       {"v_p0": (0, 150), "f_p": (0.3, 1.2), "theta": (-89, 89), "h": (0, 2),
                        "g": (9, 10)},
                       finite_in(0, HUGE)),
    "eq17_speed": (pt.eq17_speed, {"s_p": (0, 2000), "A": (2, 6), "B": (0, 3)},
                   finite_in(0, pt.V_MAX)),
    "rest_separation": (pt.rest_separation,
                        {"v_c0": (0.1, 150), "s_1": (0, 20), "a_2": (0.2, 1), "s_p": (0, 2000),
                         "m_c": (500, 3000), "m_p": (10, 120), "x_L": (0, 3), "g": (9, 10)},
                        finite_in(-HUGE, HUGE)),
}


@functools.cache
def _cases(name):
    _, ranges, _ = ELEMENTWISE[name]
    return st.fixed_dictionaries({a: number(*r) for a, r in ranges.items()})


def _call(func, args, errors):
    with RAISE():  # a warning on the way is a failure too
        return func(**args, errors=errors)


def _report(func, args):
    value, reason = _call(func, args, "report")
    return np.asarray(value, float), np.asarray(reason, dtype=object)


def _check_one(name, args):
    func, ranges, in_range = ELEMENTWISE[name]
    try:
        value = _call(func, args, "raise")
        raised = None
    except pt.DomainError as exc:
        raised = exc
        assert names_an_argument(exc, ranges), (exc.parameter, exc.related, str(exc))
        assert str(exc)
    else:
        assert in_range(value, args), (name, args, value)
    rep_value, rep_reason = _report(func, args)
    why = rep_reason.item()
    nan_value = np.asarray(_call(func, args, "nan"), float)
    if raised is None:
        assert why == "", (name, args, why)
        assert rep_value.item() == value and nan_value.item() == value
    else:
        assert why != "" and isinstance(why, pt.Reason), (name, args)
        assert names_an_argument(why, ranges), (why.parameter, why.related, str(why))
        assert math.isnan(rep_value.item()) and math.isnan(nan_value.item())
    return rep_value.item(), why


@pytest.mark.slow
@pytest.mark.parametrize("name", list(ELEMENTWISE))
@COMMON
@given(data=st.data())
def test_elementwise_functions_answer_in_range_or_refuse_naming_an_argument(name, data):
    cases = [data.draw(_cases(name)) for _ in range(3)]
    scalar = [_check_one(name, args) for args in cases]
    # the same cases as one array call: element by element what the scalar calls give
    func = ELEMENTWISE[name][0]
    arrays = {a: np.array([c[a] for c in cases]) for a in cases[0]}
    value, reason = _report(func, arrays)
    for k, (v, why) in enumerate(scalar):
        # the same verdict and blame (a bound quoted in the text may be left out when the
        # coefficients are arrays)
        assert (reason[k] == "") == (why == ""), (name, cases[k])
        if why:
            assert (reason[k].parameter, reason[k].related) == (why.parameter, why.related)
        assert (value[k] == v) or (math.isnan(value[k]) and math.isnan(v)), (name, cases[k])


def test_the_review_examples_are_answered_exactly():
    # f_eq = v^2/(2 g s) of v = s = 1e-300: 1e-300/19.62, not 0 (v^2 underflows)
    assert pt.feq(1e-300, 1e-300) == pytest.approx(1e-300 / (2 * 9.81), rel=1e-15)
    # the Searle maximum for mu = 1e300 and s = 1e300: sqrt(2 mu g s), not inf
    assert pt.searle_max_speed(1e-300, h=0.0, mu=1e-300) == pytest.approx(
        math.sqrt(2 * 9.81) * 1e-300, rel=1e-15)
    # A of Eq 18 with masses whose sum overflows: the mass ratio is that of equal masses
    both = pt.reconstruction_coefficients(m_c=1e308, m_p=1e308, x_L=0.0)
    assert both.A == pytest.approx(pt.reconstruction_coefficients(m_c=1.0, m_p=1.0,
                                                                  x_L=0.0).A, rel=1e-15)


# --- vehicle motion: every piece of Eq 11 -------------------------------------------------

MOTION_ARGS = {"v_c0": (0.1, 150), "s_1": (0, 20), "a_2": (0.2, 1), "m_c": (500, 3000),
               "m_p": (10, 120), "x_L": (0, 3), "g": (9, 10), "f_p": (0.5, 1), "h": (0, 2),
               "alpha": (0.8, 1.5), "theta": (-10, 40)}


@pytest.mark.slow
@COMMON
@given(args=st.fixed_dictionaries({a: number(*r) for a, r in MOTION_ARGS.items()}),
       given_throw=st.booleans())
def test_vehicle_motion_pieces_are_finite_or_refused(args, given_throw):
    if given_throw:
        args = {**args, "s_p": 15.0}
    try:
        with RAISE():
            m = pt.vehicle_motion(**args)
    except pt.DomainError as exc:
        assert names_an_argument(exc, {**args, "phi": 0, "mu": 0})
        m = None
    else:
        for piece in ("t_0", "s_0", "s_1", "t_c1", "s_2", "t_c", "s_p", "d"):
            assert math.isfinite(getattr(m, piece)), (piece, args, m)
        for piece in ("t_0", "s_0", "s_1", "t_c1", "s_2", "t_c"):
            assert getattr(m, piece) >= 0, (piece, args, m)
    value, reason = pt.vehicle_motion(**args, errors="report")
    assert (reason.item() == "") == (m is not None)
    if m is None:
        assert all(math.isnan(x) for x in value)
    else:
        assert tuple(value) == tuple(m)


# --- the reconstruction form: Eqs 15, 16, 18 -----------------------------------------------

RECON_ARGS = {"theta": (-30, 60), "h": (0, 2), "f_p": (0.5, 1), "alpha": (0.8, 1.5),
              "m_c": (500, 3000), "m_p": (10, 120), "x_L": (0, 3), "g": (9, 10)}


@COMMON
@given(args=st.fixed_dictionaries({a: number(*r) for a, r in RECON_ARGS.items()}))
def test_reconstruction_coefficients_are_finite_or_refused(args):
    try:
        with RAISE():
            c = pt.reconstruction_coefficients(**args)
    except pt.DomainError as exc:
        assert names_an_argument(exc, args), (exc.parameter, str(exc))
        c = None
    else:
        assert all(math.isfinite(x) for x in c), (args, c)
        assert c.A_p > 0 and c.A > 0 and c.B >= 0, (args, c)
    value, reason = pt.reconstruction_coefficients(**args, errors="report")
    if c is None:
        assert reason.item() != "" and names_an_argument(reason.item(), args)
        assert all(math.isnan(x) for x in value)
    else:
        assert reason.item() == "" and tuple(value) == tuple(c)


# --- units and the x_L model ---------------------------------------------------------------

UNITS = ["m/s", "km/h", "mph", "m", "ft", "kg", "lb"]


@COMMON
@given(value=number(-1e4, 1e4), unit=st.sampled_from(UNITS), other=st.sampled_from(UNITS))
def test_unit_conversions_are_numbers_or_refused(value, unit, other):
    calls = [(pt.to_si, (value, unit)), (pt.from_si, (value, unit))]
    if pt.units.unit_kind(unit) == pt.units.unit_kind(other):
        calls.append((pt.convert, (value, unit, other)))
    for func, args in calls:
        try:
            with RAISE():
                out = func(*args)
        except pt.DomainError as exc:
            assert exc.parameter == "value" and math.isfinite(value)
            assert "floating-point" in str(exc)
            continue
        if math.isfinite(value):
            assert math.isfinite(out), (func.__name__, args, out)
            # 0 only from 0; a normal value stays normal
            assert (out == 0) == (value == 0), (func.__name__, args, out)
            if abs(value) >= TINY:
                assert abs(out) >= TINY, (func.__name__, args, out)
        else:  # a conversion is not a domain check: NaN and infinities pass through
            assert (math.isnan(out) and math.isnan(value)) or out == value


@COMMON
@given(x1=number(0, 1), x2=number(1, 3), v1=number(0, 5), v2=number(10, 25))
def test_bilinear_xl_is_finite_between_its_ends_or_refused(x1, x2, v1, v2):
    try:
        xl = pt.BilinearXL(x1, x2, v1, v2)
    except pt.DomainError as exc:
        assert exc.parameter == "x_L"
        return
    v = np.concatenate([np.linspace(0.0, pt.V_MAX, 301), [v1, v2, 0.0, 5e-324]])
    with RAISE():
        x = xl(v)
    # between its ends, to the rounding of x1 + slope (v2 - v1) (which can be x2 + 1 ulp)
    slack = 4 * np.finfo(float).eps * xl.x2
    assert np.all(np.isfinite(x)) and np.all((x >= xl.x1) & (x <= xl.x2 + slack))
    assert all(xl.x1 <= xl(float(s)) <= xl.x2 + slack for s in (v1, v2, 0.5 * (v1 + v2)))


# --- fits: Eqs 13, 22-24 and the residual statistics ----------------------------------------

speeds_strategy = st.lists(st.one_of(st.floats(0, 150), st.sampled_from(
    [0.0, 5e-324, TINY, 1e-300, 1e-100, 150.0])), min_size=2, max_size=6)
throws_strategy = st.lists(st.one_of(st.floats(0, 1e4), st.sampled_from(
    [0.0, 5e-324, TINY, 1e-300, 1e-100, 1e4])), min_size=2, max_size=6)
DATA_ARGS = ("speeds", "throws")


def _pair(speeds, throws):
    n = min(len(speeds), len(throws))
    return speeds[:n], throws[:n]


def _all_finite(*arrays) -> bool:
    return all(np.all(np.isfinite(np.asarray(a, float))) for a in arrays)


@COMMON
@given(speeds=speeds_strategy, throws=throws_strategy, g=number(9, 10))
def test_fit_feq_is_a_number_or_refused(speeds, throws, g):
    v, s = _pair(speeds, throws)
    try:
        with RAISE():
            r = pt.fit_feq(v, s, g=g)
    except pt.DomainError as exc:
        assert names_an_argument(exc, (*DATA_ARGS, "g")), str(exc)
        return
    assert r.f_eq > 0 and _all_finite(r.f_eq, r.standard_error, r.Q, r.residual_sd,
                                      r.residuals), r
    assert r.f_eq >= TINY and (r.standard_error == 0 or r.standard_error >= TINY)


@pytest.mark.slow
@settings(COMMON, max_examples=40)
@given(speeds=speeds_strategy, throws=throws_strategy)
def test_fit_reconstruction_is_a_number_or_refused(speeds, throws):
    v, s = _pair(speeds, throws)
    try:
        with RAISE():
            r = pt.fit_reconstruction(v, s)
    except pt.DomainError as exc:
        assert names_an_argument(exc, (*DATA_ARGS, "B_bounds")), str(exc)
        return
    assert _all_finite(r.A, r.B, r.Q, r.residuals, r.drag_factor.f_p), r
    # a standard error is a number, or NaN with a note saying why there is none
    assert _all_finite(r.standard_errors) or r.notes, r


@pytest.mark.slow
@settings(COMMON, max_examples=15)
@given(speeds=speeds_strategy, throws=throws_strategy,
       fixed=st.fixed_dictionaries({}, optional={"g": number(9, 10), "h": number(0, 2),
                                                 "x_L": number(0, 3), "m_p": number(10, 120)}))
def test_fit_throw_model_is_a_number_or_refused(speeds, throws, fixed):
    v, s = _pair(speeds, throws)
    try:
        r = pt.fit_throw_model(v, s, **fixed)
    except pt.DomainError as exc:
        assert names_an_argument(exc, (*DATA_ARGS, "bounds", *fixed)), str(exc)
        return
    assert _all_finite(r.values, r.Q, r.residuals), r


@COMMON
@given(B=number(-5, 5), x_L=number(0, 3), h=number(0.1, 2),
       physical=st.sampled_from([(0.0, 1.5), (NAN, NAN), (1.5, 0.0), (-INF, INF), "ab"]))
def test_implied_drag_factor_is_a_number_or_refused(B, x_L, h, physical):
    try:
        with RAISE():
            c = pt.implied_drag_factor(B, x_L=x_L, h=h, physical=physical)
    except pt.DomainError as exc:
        assert exc.parameter in ("B", "x_L", "h", "physical")
        return
    assert math.isfinite(c.f_p) and (c.f_p == 0 or abs(c.f_p) >= TINY)
    assert c.physical == (c.reason == "")


@COMMON
@given(residuals=st.lists(number(-10, 10), min_size=1, max_size=5))
def test_residual_statistics_are_numbers_or_refused(residuals):
    try:
        with RAISE():
            r = pt.residual_statistics(residuals)
    except pt.DomainError as exc:
        assert exc.parameter == "residuals"
        return
    assert _all_finite(r.mean, r.rms, r.sorted_residuals, r.normal_quantiles)
    assert r.n == 1 or math.isfinite(r.sd)
    # 0 only for residuals that are all 0, or subnormal (their rms rounds to 0)
    assert r.rms >= 0 and (r.rms > 0 or all(abs(x) < TINY for x in residuals))
    assert r.rms == 0 or any(x != 0 for x in residuals)


# --- distributions, speed ranges and sensitivity --------------------------------------------

KINDS = {"N": (pt.Normal, ((-1, 1), (0, 1))),
         "TN": (pt.TruncatedNormal, ((-1, 1), (0, 1), (-3, -1), (1, 3))),
         "U": (pt.Uniform, ((-2, 0), (0, 2)))}


def _distribution(data, kind=None, ranges=None):
    """A distribution of any numbers, or None where the numbers are refused when built."""
    kind = kind or data.draw(st.sampled_from(sorted(KINDS)))
    cls, default = KINDS[kind]
    values = [data.draw(number(*r)) for r in (ranges or default)]
    try:
        return cls(*values)
    except pt.DomainError as exc:  # impossible numbers are refused when built
        assert exc.parameter == "spread"
        return None


@COMMON
@given(data=st.data(), q=number(0, 1), factor=number(0.3, 3))
def test_distributions_give_finite_quantiles_or_refuse(data, q, factor):
    d = _distribution(data)
    if d is None:
        return
    assert math.isfinite(d.nominal), d
    try:
        with RAISE():
            x = d.ppf(q)
    except pt.DomainError as exc:
        assert exc.parameter in ("q", "spread")
    else:
        assert math.isfinite(float(x)), (d, q, x)
    try:
        e = d.scaled(factor)
    except pt.DomainError as exc:
        assert exc.parameter == "spread"
    else:
        assert math.isfinite(e.nominal)


SPREAD_ARGS = {"f_p": (0.6, 0.9), "theta": (0, 15), "h": (0.5, 1.5), "m_c": (800, 2000),
               "m_p": (30, 100)}


@settings(COMMON, max_examples=30)
@given(data=st.data(), s_p=number(5, 40))
def test_speed_range_and_sensitivity_are_numbers_or_refused(data, s_p):
    name = data.draw(st.sampled_from(sorted(SPREAD_ARGS)))
    lo, hi = SPREAD_ARGS[name]
    kind = data.draw(st.sampled_from(["U", "N", None]))
    ranges = [(lo, lo), (hi, hi)] if kind == "U" else [(lo, hi), (0, 0.01 * hi)]
    spread = _distribution(data, kind, ranges) if kind else None
    kwargs = {} if spread is None else {name: spread}
    args = ("s_p", name, "spread", "n", "seed", "percentiles", "levels", *pt.DOMAINS)
    for call in (lambda: pt.speed_range(s_p, n=200, seed=1, **kwargs),
                 lambda: pt.sensitivity(s_p, **kwargs)):
        try:
            r = call()
        except pt.DomainError as exc:
            assert names_an_argument(exc, args), str(exc)
            continue
        if isinstance(r, pt.SpeedRange):
            assert _all_finite(r.low, r.median, r.high, r.speeds, r.mean, r.sd)
            assert 0 <= r.low <= r.high <= pt.V_MAX
        else:
            assert math.isfinite(r.speed) and 0 <= r.speed <= pt.V_MAX
            for row in r.rows:  # NaN only as the row's documentation says
                assert math.isfinite(row.derivative) or math.isnan(row.derivative)
                assert math.isfinite(row.elasticity) or math.isnan(row.elasticity)


# --- the throw kernel, checked from outside --------------------------------------------------

def test_vehicle_speed_with_a_huge_drag_factor_is_a_speed_or_refused():
    # It returned NaN with no reason; the kernel's solver now answers or refuses
    for f_p in (1e308, HUGE, 1e300, 5e-324):
        try:
            v = pt.vehicle_speed(18.78, f_p=f_p)
        except pt.DomainError as exc:
            assert names_an_argument(exc, ("s_p", "f_p"))
        else:
            assert math.isfinite(v) and 0 <= v <= pt.V_MAX


def test_the_throw_depends_on_the_masses_only_through_their_ratio():
    # 1e308 + 1e308 overflows; the answer is that of equal masses, 3.548 m (to rounding:
    # the ratio m_p/m_c is exactly 1 either way)
    assert pt.throw_distance(10.0, m_c=1e308, m_p=1e308) == pytest.approx(
        pt.throw_distance(10.0, m_c=1.0, m_p=1.0), rel=1e-12)
    # and Eq 11's pieces likewise
    big = pt.vehicle_motion(10.0, m_c=1e308, m_p=1e308)
    small = pt.vehicle_motion(10.0, m_c=1.0, m_p=1.0)
    assert tuple(big) == pytest.approx(tuple(small), rel=1e-12)
