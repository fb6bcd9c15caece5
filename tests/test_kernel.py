"""The one kernel of Eqs 1-10 against a plain element-by-element evaluation.

The blocked kernel (numpy, every branch a mask inside a block, buffers reused) and its float
form (one Excel cell) must give what a straightforward Python loop over ``math`` gives for the
same equations -- Eqs 2-10 as printed in the module notes of :mod:`pedthrow.throw`, with the
Coulomb limit of Eq 9 and the backward slide on a steep uphill -- for s_p and for ds_p/dv_c0,
on arrays that mix every branch in one call and cross block boundaries.

Tolerance 1e-13, relative to the magnitude of the terms (x_L, R, and for the slide the terms
of Eq 9's difference |v_pRx| - mu |v_pRy|, which Eq 10 squares; the same for the
derivative's terms): both sides round the same expressions in double precision, in a
different order (a few roundings of 1.1e-16 each) and with a different trigonometry (the
kernel's arrays take sin and cos from one half-angle tangent, 1-4 ulp). The magnitudes, not
s_p itself, are the scale because s_p = x_L + R + s can cancel (a backward slide on an
uphill) and Eq 9's difference cancels near the onset of sticking; launch and grade angles
stay within 60 and 30 deg, since near 90 deg the cosine of an angle given in degrees is
ill-conditioned in any evaluation.
"""

from __future__ import annotations

import functools
import math
from fractions import Fraction

import numpy as np
import pedthrow as pt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pedthrow import _inverse, _kernel
from pedthrow._rules import CONDITIONING_RULE

G = 9.81
B = _kernel.BLOCK
SIZES = (1, B - 1, B, B + 1, 3 * B + 7)
RTOL = 1e-13


def reference(v, theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L, g=G):
    """Eqs 1-10 and ds_p/dv_c0 for one element, straight from the equations, with math.

    Returns (s_p, ds_p/dv_c0, scale of s_p's terms, scale of the derivative's terms,
    branches) -- branches: (downward launch, stuck, backward landing, on the x_L ramp)."""
    sn, cs = math.sin(math.radians(theta)), math.cos(math.radians(theta))
    sp, cp = math.sin(math.radians(phi)), math.cos(math.radians(phi))
    k = alpha * m_c / (m_c + m_p)  # Eqs 2-3
    v_p0 = k * v
    a = v_p0 * sn
    W = math.sqrt(a * a + 2 * g * h * cp)  # -v_pRy, Eq 7
    if a >= 0:  # Eq 5
        t = (a + W) / (g * cp)
    else:
        t = 2 * h / (W - a) if W - a > 0 else 0.0
    R = v_p0 * cs * t - 0.5 * g * sp * t * t  # Eq 4
    vx = v_p0 * cs - g * sp * t  # Eq 6
    remaining = abs(vx) - mu * W  # Eq 9 with the Coulomb limit
    stuck = remaining <= 0
    v_after = 0.0 if stuck else math.copysign(remaining, vx)
    if v_after >= 0:  # Eq 10, and the slide back down an uphill
        s = v_after**2 / (2 * g * (f_p * cp + sp))
    else:
        s = -(v_after**2) / (2 * g * (f_p * cp - sp))
    if isinstance(x_L, pt.BilinearXL):
        xl = x_L.x1 + (x_L.x2 - x_L.x1) * (min(max(v, x_L.v1), x_L.v2) - x_L.v1) / (x_L.v2 - x_L.v1)
        dxl = (x_L.x2 - x_L.x1) / (x_L.v2 - x_L.v1) if x_L.v1 < v < x_L.v2 else 0.0
        ramp = x_L.v1 < v < x_L.v2
    else:
        xl, dxl, ramp = x_L, 0.0, False
    s_p = xl + R + s  # Eq 1

    # derivative, chain rule through each equation
    da = k * sn
    dW = a * da / W if W > 0 else 0.0 if sn == 0 else math.nan  # W = |a| = 0 if h = sn = 0
    if a >= 0:
        dt = (da + dW) / (g * cp)
    else:
        dt = -2 * h * (dW - da) / (W - a) ** 2
    dR = k * cs * t + v_p0 * cs * dt - g * sp * t * dt
    dvx = k * cs - g * sp * dt
    dv_after = 0.0 if stuck else math.copysign(1.0, vx) * (math.copysign(1.0, vx) * dvx - mu * dW)
    if v_after >= 0:
        ds = 2 * v_after * dv_after / (2 * g * (f_p * cp + sp))
    else:
        ds = -2 * v_after * dv_after / (2 * g * (f_p * cp - sp))
    ds_p = dxl + dR + ds
    # magnitudes of the terms: Eq 9's difference |v_pRx| - mu W enters Eq 10 squared
    slide_scale = (abs(vx) + mu * W) / abs(2 * g * (f_p * cp + (sp if v_after >= 0 else -sp)))
    scale = abs(xl) + abs(R) + (abs(vx) + mu * W) * slide_scale
    dscale = (abs(dxl) + abs(k * cs * t) + abs(v_p0 * cs * dt) + abs(g * sp * t * dt)
              + 2 * slide_scale * (abs(dvx) + mu * abs(dW)))
    return s_p, ds_p, scale, dscale, (a < 0, stuck, vx < 0 and not stuck, ramp)


def mixed(n, rng):
    """Per-element parameters and speeds that take every branch in one call: upward,
    level and downward launches, uphill, level and downhill roads, h = 0, sticking (a
    large mu at low speed), and a backward landing (a steep uphill, low speed, small mu)."""
    kind = rng.integers(0, 4, n)
    theta = rng.uniform(-60.0, 60.0, n)
    theta[kind == 1] = 0.0
    phi = rng.uniform(-25.0, 25.0, n)
    phi[rng.random(n) < 0.1] = 0.0
    f_p = np.abs(np.tan(np.radians(phi))) + rng.uniform(0.1, 1.2, n)
    mu = np.where(rng.random(n) < 0.5, f_p, rng.uniform(0.0, 3.0, n))
    h = rng.uniform(0.0, 1.5, n)
    h[rng.random(n) < 0.05] = 0.0
    v = rng.uniform(0.0, 60.0, n)
    v[kind == 2] = rng.uniform(0.0, 3.0, np.count_nonzero(kind == 2))
    back = kind == 3  # slides back down a steep uphill
    phi[back] = rng.uniform(15.0, 30.0, np.count_nonzero(back))
    f_p[back] = np.tan(np.radians(phi[back])) + rng.uniform(0.05, 0.5, np.count_nonzero(back))
    mu[back] = rng.uniform(0.0, 0.2, np.count_nonzero(back))
    theta[back] = rng.uniform(-10.0, 10.0, np.count_nonzero(back))
    h[back] = rng.uniform(0.5, 1.5, np.count_nonzero(back))
    v[back] = rng.uniform(0.0, 1.5, np.count_nonzero(back))
    v[rng.random(n) < 0.02] = 0.0
    return v, dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu,
                   alpha=rng.uniform(0.8, 1.5, n), m_c=rng.uniform(800.0, 2500.0, n),
                   m_p=rng.uniform(20.0, 120.0, n))


SCALAR_CASES = {
    # parameters shared by the whole call: the branches then mix through the speed
    "level wrap": dict(),
    "downhill, downward launch, sticking": dict(theta=-20.0, phi=-6.0, mu=2.5, h=1.2),
    "steep uphill, backward landing": dict(theta=3.0, phi=25.0, f_p=0.8, mu=0.05, h=1.3,
                                           x_L=0.0),
    "uphill forward projection": dict(collision="forward", phi=4.0, theta=12.0),
}


def conditioned(v, p) -> np.ndarray:
    """Where the throw determines the speed v: ds_p/dv_c0 >= 1/CONDITIONING_LIMIT, by the
    kernel's derivative at the element's own speed (the inverse refuses the others)."""
    q = pt.resolve_parameters("wrap", **p)
    _, slope = _kernel.forward(v, q, np.shape(v), derivative=True)
    return slope * pt.CONDITIONING_LIMIT >= 1.0


def _expect(v, p, x_L):
    n = len(v)
    rows = [reference(v[i], *(float(np.broadcast_to(p[name], (n,))[i]) for name in
                              ("theta", "phi", "h", "f_p", "mu", "alpha", "m_c", "m_p")),
                      x_L) for i in range(n)]
    return [np.array(col) for col in zip(*rows, strict=True)]


def _compare(got_s, got_ds, v, h, expected):
    """The kernel's s_p and ds_p/dv_c0 against the element loop's (``expected``, of
    :func:`_expect`); returns which branches the elements took, one row a branch."""
    s_ref, ds_ref, scale, dscale, branches = expected
    assert np.all(np.abs(got_s - s_ref) <= RTOL * scale), np.max(np.abs(got_s - s_ref) / scale)
    has_slope = ~((v == 0) & (np.broadcast_to(h, v.shape) == 0))  # W = 0: see below
    err = np.abs(got_ds - ds_ref)[has_slope]
    assert np.all(err <= RTOL * dscale[has_slope]), np.max(err / dscale[has_slope])
    return np.asarray(branches).reshape(-1, 4).T


SAMPLE = max(SIZES)
"""The calls of every size take the first n elements of one sample of SAMPLE, so that the
element loop (the slow side) runs over the sample once, not once a size; the block
boundaries each size crosses are the same."""
X_LS = (pt.BILINEAR_WRAP, 0.7)


@functools.cache
def _mixed_sample():
    return mixed(SAMPLE, np.random.default_rng(SAMPLE))


@functools.cache
def _mixed_expected(which: int):
    """The element loop over the mixed sample with x_L = X_LS[which]."""
    v, p = _mixed_sample()
    q = pt.resolve_parameters("wrap", **p, x_L=X_LS[which])
    return _expect(v, q, X_LS[which])


@functools.cache
def _scalar_sample(case: str):
    """Speeds from 0 to 60 m/s with low speeds (0 to 2 m/s) every (B - 1) // 7 elements,
    the parameters of ``case`` and the element loop over them."""
    kwargs = dict(SCALAR_CASES[case])
    q = pt.resolve_parameters(kwargs.pop("collision", "wrap"), **kwargs)
    v = np.random.default_rng(SAMPLE).uniform(0.0, 60.0, SAMPLE)
    v[:: (B - 1) // 7] = np.linspace(0.0, 2.0, len(v[:: (B - 1) // 7]))  # low speeds
    return v, q, _expect(v, q, q["x_L"])


def _first(n, expected):
    return [column[:n] for column in expected]


@pytest.mark.slow
@pytest.mark.parametrize("n", SIZES)
def test_blocked_kernel_equals_element_loop_per_element_parameters(n):
    # Every branch in one call, each element with its own theta, phi, h, f_p, mu, alpha and
    # masses (their trigonometry computed once per block). At v = 0 with h = 0 the kernel's
    # derivative is its limit from the iteration's side, which the solver never needs (a
    # throw at the minimum is v_c0 = 0 outright): excluded from the derivative check.
    sample, sample_p = _mixed_sample()
    v, p = sample[:n].copy(), {k: x[:n].copy() for k, x in sample_p.items()}
    for which, x_L in enumerate(X_LS):
        q = pt.resolve_parameters("wrap", **p, x_L=x_L)
        s, ds = _kernel.forward(v, q, v.shape, derivative=True)
        branches = _compare(s, ds, v, q["h"], _first(n, _mixed_expected(which)))
        if n > 1000:  # every branch taken in this one call (Fig 3's ramp: bilinear x_L only)
            taken = branches.any(axis=1)
            assert taken[:3].all() and taken[3] == isinstance(x_L, pt.BilinearXL), taken
        assert np.array_equal(pt.throw_distance(v, **p, x_L=x_L), s)


@pytest.mark.slow
@pytest.mark.parametrize("case", SCALAR_CASES)
@pytest.mark.parametrize("n", SIZES)
def test_blocked_kernel_equals_element_loop_scalar_parameters(case, n):
    # Parameters shared by the call (trigonometry once per call, branches fixed for the
    # whole call skipped), speeds from 0 to 60 m/s.
    sample, q, expected = _scalar_sample(case)
    v = sample[:n].copy()
    s, ds = _kernel.forward(v, q, v.shape, derivative=True)
    _compare(s, ds, v, q["h"], _first(n, expected))


def test_float_path_runs_the_same_equations():
    # One Excel cell: the float form compiled from the kernel's source, the kernel run through
    # the float namespace, and the element loop agree (the first two bit for bit).
    rng = np.random.default_rng(3)
    v, p = mixed(400, rng)
    for i in range(len(v)):
        q = pt.resolve_parameters("wrap", **{k: float(x[i]) for k, x in p.items()})
        c = _kernel.constants(q, _kernel.SCALAR)
        inlined = _kernel.evaluate(float(v[i]), c, _kernel.SCALAR, derivative=True)
        through = _kernel._equations(float(v[i]), _kernel._constants(q, _kernel.SCALAR,
                                                                     _kernel.NO_BUFFERS),
                                     _kernel.SCALAR, _kernel.NO_BUFFERS, derivative=True)
        assert inlined == through
        s_ref, ds_ref, scale, dscale, _ = reference(float(v[i]), *(float(p[k][i]) for k in (
            "theta", "phi", "h", "f_p", "mu", "alpha", "m_c", "m_p")), pt.BILINEAR_WRAP)
        assert abs(inlined[0] - s_ref) <= RTOL * scale
        if not (v[i] == 0 and p["h"][i] == 0):
            assert abs(inlined[1] - ds_ref) <= RTOL * dscale


def test_an_element_does_not_depend_on_its_neighbours():
    # Blocks skip a branch no element of theirs takes, and pack the elements still iterating:
    # neither may change any element's value. Reordering the call changes every block's
    # composition; the values must move with their elements, bit for bit.
    rng = np.random.default_rng(5)
    v, p = mixed(2 * B + 11, rng)
    order = rng.permutation(len(v))
    s = pt.throw_distance(v, **p)
    s_shuffled = pt.throw_distance(v[order], **{k: x[order] for k, x in p.items()})
    assert np.array_equal(s[order], s_shuffled)
    ok = pt.throw_determines_speed(p["theta"], p["phi"], p["h"], p["mu"], p["f_p"])
    ok &= conditioned(v, p)
    speeds = pt.vehicle_speed(s, **p, errors="nan")
    shuffled = pt.vehicle_speed(s[order], **{k: x[order] for k, x in p.items()}, errors="nan")
    assert np.array_equal(speeds[order], shuffled, equal_nan=True)
    assert np.isfinite(speeds[ok]).mean() > 0.99


@pytest.mark.parametrize("n", SIZES)
def test_inverse_across_blocks_with_every_branch(n):
    # The one solver on the mixed arrays: round trip to 1e-9 (the Newton iteration converges
    # to ~1e-14) wherever the throw determines the speed; elsewhere a refusal with a reason:
    # where the parameters determine it but the throw is too flat at the speed (dv_c0/ds_p >
    # CONDITIONING_LIMIT), the refusal for conditioning, and only there (but for speeds
    # within 1e-6 of the limit, where the root and the element's own speed differ).
    rng = np.random.default_rng(100 + n)
    v, p = mixed(n, rng)
    s = pt.throw_distance(v, **p)
    out = pt.vehicle_speed(s, **p, errors="report")
    solved = np.isfinite(out.value)
    assert all(bool(r) for r in np.asarray(out.reason)[~solved])
    ok = pt.throw_determines_speed(p["theta"], p["phi"], p["h"], p["mu"], p["f_p"])
    q = pt.resolve_parameters("wrap", **p)
    _, slope = _kernel.forward(v, q, v.shape, derivative=True)
    clear = np.abs(slope * pt.CONDITIONING_LIMIT - 1.0) > 1e-6
    assert np.all(solved[ok & clear & (slope * pt.CONDITIONING_LIMIT > 1)])
    flat = ok & clear & (slope * pt.CONDITIONING_LIMIT < 1)
    assert (flat.any() or n < 1000) and not solved[flat].any()
    assert all(out.reason[i].valid == CONDITIONING_RULE for i in np.flatnonzero(flat))
    back = pt.throw_distance(out.value[solved], **{k: x[solved] for k, x in p.items()})
    assert np.allclose(back, s[solved], rtol=1e-9, atol=1e-9)


# --- start value and overflow: every input answered or refused naming the parameter -------


@pytest.mark.parametrize("f_p", [0.2, 0.5, 1.0, 1.7, 3.0])
@pytest.mark.parametrize("offset", [0.0, 1e-12, -1e-12, 1e-6, -1e-6, 0.5, -0.5])
def test_start_value_where_eq15_denominator_vanishes(f_p, offset):
    # Eq 15's (f_p sin(theta) + cos(theta))^2 is 0 at theta = -atan(1/f_p): the Eq 17 start
    # is infinite there, the solver starts at V_MAX inside its bracket. Every throw between
    # the minimum and the throw at V_MAX solves, scalar and array alike, in every errors mode.
    # Near that angle the body sticks where it lands and the throw saturates with speed: the
    # throws the speed determines (dv_c0/ds_p <= CONDITIONING_LIMIT at their speed) solve,
    # the others are refused for conditioning. Launched more steeply downwards than
    # -60 deg (f_p < 0.58) the angle is outside the domain.
    theta = -math.degrees(math.atan(1.0 / f_p)) + offset
    p = dict(theta=theta, f_p=f_p)
    if not pt.DOMAINS["theta"].contains_scalar(theta):
        with pytest.raises(pt.DomainError) as info:
            pt.vehicle_speed(1.0, **p)
        assert info.value.parameter == "theta"
        return
    speeds = pt.V_MAX * np.array([1e-6, 0.01, 0.1, 0.3, 0.7, 0.999])
    throws = pt.throw_distance(speeds, **p)
    determined = conditioned(speeds, p)
    for s, ok in zip(throws, determined, strict=True):
        report = pt.vehicle_speed(float(s), **p, errors="report")
        if ok:
            v = pt.vehicle_speed(float(s), **p)
            assert math.isfinite(v) and pt.throw_distance(v, **p) == pytest.approx(s, rel=1e-9)
            assert report.value == v and report.reason == ""
        else:
            why = np.asarray(report.reason).item()
            assert math.isnan(report.value) and why.valid == CONDITIONING_RULE
    out = pt.vehicle_speed(throws, **p, errors="nan")
    assert np.array_equal(np.isfinite(out), determined)
    assert np.allclose(pt.throw_distance(out[determined], **p), throws[determined], rtol=1e-9)


EXTREME_MASSES = [5e-324, 1e-300, 1e-10, 65.0, 1125.0, 1e10, 1e300, 1e308, 1.7976931348623157e308]


@pytest.mark.parametrize("m_c", EXTREME_MASSES)
@pytest.mark.parametrize("m_p", EXTREME_MASSES)
def test_mass_ratio_never_overflows(m_c, m_p):
    # Eq 3's m_c/(m_c + m_p) is computed as 1/(1 + m_p/m_c): no sum to overflow. Exact
    # rational arithmetic is the reference (1e-13 as above).
    ratio = float(Fraction(m_c) / (Fraction(m_c) + Fraction(m_p)))
    kwargs = dict(collision="forward", m_c=m_c, m_p=m_p)
    if m_p > m_c:  # a vehicle lighter than the pedestrian: outside the model, both named
        for function in (pt.throw_distance, pt.vehicle_speed):
            with pytest.raises(pt.DomainError) as info:
                function(10.0, **kwargs)
            assert set(info.value.parameters) == {"m_c", "m_p"}
        return
    got = pt.throw_components(10.0, **kwargs)
    assert float(got.v_c0_prime) == pytest.approx(10.0 * ratio, rel=1e-15, abs=1e-300)
    s_ref, _, scale, _, _ = reference(10.0, 0.0, 0.0, 0.4, 0.74, 0.74, 1.0, m_c, m_p, 0.0)
    if ratio > 1e-300:  # the reference's own m_c + m_p overflows for the largest masses
        expected = pt.throw_distance(10.0 * ratio, collision="forward", m_p=1e-300 * 65)
        assert pt.throw_distance(10.0, **kwargs) == pytest.approx(expected, rel=1e-12)
    if m_c + m_p < math.inf:
        assert pt.throw_distance(10.0, **kwargs) == pytest.approx(s_ref, abs=RTOL * scale)
    # the inverse: the speed, or a refusal of the throw naming s_p (beyond the throw at V_MAX)
    report = pt.vehicle_speed(np.array([3.0]), **kwargs, errors="report")
    try:
        v = pt.vehicle_speed(3.0, **kwargs)
    except pt.DomainError as exc:
        assert exc.parameter == "s_p"
        assert pt.throw_distance(pt.V_MAX, **kwargs) < 3.0
        # report mode: the same refusal, in the element
        assert report.reason[0].parameter == "s_p" and np.isnan(report.value[0])
    else:
        assert pt.throw_distance(v, **kwargs) == pytest.approx(3.0, rel=1e-9)
        assert report.reason[0] == "" and report.value[0] == v  # the same answer


def test_huge_masses_give_the_true_throw():
    # The paper's equations with both masses equal: m_c/(m_c + m_p) = 1/2 at any size.
    assert pt.throw_distance(10, m_c=1e308, m_p=1e308) == pytest.approx(
        pt.throw_distance(10, m_c=1.0, m_p=1.0), rel=1e-15)
    assert pt.throw_distance(10, m_c=1e308, m_p=1e308) == pytest.approx(3.548, abs=5e-4)


MODEL = ("theta", "phi", "h", "f_p", "mu", "alpha", "m_c", "m_p", "x_L", "g")
extreme = st.one_of(st.floats(5e-324, 1e-250), st.floats(1e250, 1.7976931348623157e308),
                    st.sampled_from([5e-324, 1e-308, 1e308, 1.7976931348623157e308]))


@pytest.mark.slow
@settings(max_examples=300, deadline=None, derandomize=True)
@given(name=st.sampled_from(["h", "f_p", "mu", "alpha", "m_c", "m_p", "x_L", "g"]),
       value=extreme, v=st.floats(0.0, 150.0), other=st.sampled_from(["f_p", "g", None]),
       other_value=extreme)
def test_extreme_parameters_are_answered_finite_or_refused(name, value, v, other, other_value):
    # Each parameter within its range but so large or small that Eqs 1-10 may overflow: the
    # answer is a finite number, or a DomainError naming a model parameter; never NaN or inf
    # in raise mode, never NaN without a reason in report mode.
    kwargs = {name: value}
    if other and other != name:
        kwargs[other] = other_value
    if not pt.DOMAINS["f_p"].contains_scalar(kwargs.get("f_p", 0.74)):
        return
    try:
        s = pt.throw_distance(v, **kwargs)
    except pt.DomainError as exc:
        assert exc.parameter in MODEL + ("v_c0",)  # the speed: a flight beyond LENGTH_MAX
    else:
        assert math.isfinite(s)
    report = pt.throw_distance(np.array([v, 10.0]), **kwargs, errors="report")
    for value_i, reason in zip(report.value, report.reason, strict=True):
        assert math.isfinite(value_i) == (reason == "")
        assert reason == "" or reason.parameter in MODEL + ("v_c0",)
    for throw in (1.0, 10.0, 1e6):
        try:
            speed = pt.vehicle_speed(throw, **kwargs)
        except pt.DomainError as exc:
            assert exc.parameter in MODEL + ("s_p",)
        else:
            assert 0.0 <= speed <= pt.V_MAX
        report = pt.vehicle_speed(np.array([throw]), **kwargs, errors="report")
        assert math.isfinite(report.value[0]) == (report.reason[0] == "")


def test_overflow_names_the_parameter():
    # alpha beyond its bound (2) is refused as such; a tiny f_p overflows the slide, or
    # makes it longer than LENGTH_MAX; a huge x_L makes the throw too long: each is named
    with pytest.raises(pt.DomainError) as info:
        pt.throw_distance(100.0, alpha=1e306)
    assert info.value.parameter == "alpha"
    with pytest.raises(pt.DomainError) as info:
        pt.throw_distance(100.0, f_p=1e-320, mu=0.0)
    assert info.value.parameter == "f_p"
    with pytest.raises(pt.DomainError) as info:
        pt.throw_distance(10.0, x_L=1.7976931348623157e308)
    assert info.value.parameter == "x_L"
    out = pt.throw_distance(np.array([10.0, 100.0]), f_p=np.array([0.74, 1e-320]), mu=0.0,
                            errors="report")
    assert out.reason[0] == "" and out.reason[1].parameter == "f_p"
    assert math.isfinite(out.value[0]) and math.isnan(out.value[1])


def test_one_solver_for_floats_and_arrays():
    # The scalar call and a one-element array run the same step and start value (the float
    # form of each is compiled from its own source): the same speed to the last bit where
    # the parameters are the same floats.
    for kwargs in ({}, dict(phi=3.0), dict(phi=-4.0, theta=-10.0), dict(collision="forward")):
        s = pt.throw_distance(17.0, **kwargs)
        arr = {k: np.array([val]) if not isinstance(val, str) else val
               for k, val in kwargs.items()}
        assert pt.vehicle_speed(s, **kwargs) == pt.vehicle_speed(np.array([s]), **arr)[0]
    assert _inverse._step_floats is not _inverse._step


def test_level_road_drop_is_x_L_at_zero_for_every_element():
    # The inverse takes the drop at v_c0 = 0 on a level road as x_L(0) for every element
    # (the launch speed is 0: no flight range, no slide), whatever the element's theta, f_p,
    # mu, alpha and masses: the kernel's own value at v_c0 = 0, element by element.
    rng = np.random.default_rng(11)
    n = B + 5
    p = dict(theta=rng.uniform(-60, 60, n), f_p=rng.uniform(0.2, 1.5, n),
             mu=rng.uniform(0.0, 3.0, n), alpha=rng.uniform(0.5, 2.0, n),
             m_c=rng.uniform(500, 3000, n), m_p=rng.uniform(10, 150, n))
    assert np.array_equal(pt.throw_distance(np.zeros(n), **p), np.full(n, 0.5))
    speeds = pt.vehicle_speed(np.full(n, 0.5), **p)
    assert np.array_equal(speeds, np.zeros(n))
    out = pt.vehicle_speed(np.full(n, 0.5 - 1e-9), **p, errors="report")
    assert np.isnan(out.value).all() and all(r.parameter == "s_p" for r in out.reason)


SPECIAL = [0.0, -0.0, 1.5, -2.5, math.inf, -math.inf, math.nan, 5e-324, 1e308]


def test_float_namespace_is_numpy_elementwise():
    # The float form of the kernel and the solver replaces each numpy operation by a Python
    # expression; each must give what numpy gives for one element, including for nan, inf
    # and signed zeros (the safeguards rely on fmin/fmax ignoring nan).
    ops = ("mul", "add", "sub", "div", "maximum", "fmin", "fmax", "less", "greater",
           "less_equal", "greater_equal", "equal")
    with np.errstate(all="ignore"):
        for op in ops:
            for x in SPECIAL:
                for y in SPECIAL:
                    want = getattr(_kernel.NUMPY, op)(np.array([x]), np.array([y]),
                                                      np.empty(1, dtype=bool if op in (
                                                          "less", "greater", "less_equal",
                                                          "greater_equal", "equal")
                                                          else float))[0]
                    got = getattr(_kernel.SCALAR, op)(x, y, None)
                    assert (got == want or (got != got and want != want)), (op, x, y, got, want)
        for op in ("sqrt", "abs", "sign"):
            for x in SPECIAL:
                want = getattr(_kernel.NUMPY, op)(np.array([x]), np.empty(1))[0]
                got = getattr(_kernel.SCALAR, op)(x, None)
                assert got == want or (got != got and want != want), (op, x, got, want)


def test_scalar_call_is_a_one_element_array_call():
    # One solver: the speed of one float and of a one-element array agree to the last bit,
    # over every branch (the floats' form is the same written code).
    rng = np.random.default_rng(21)
    v, p = mixed(300, rng)
    for i in range(len(v)):
        one = {k: float(x[i]) for k, x in p.items()}
        if not pt.throw_determines_speed(one["theta"], one["phi"], one["h"], one["mu"],
                                         one["f_p"]):
            continue
        s = pt.throw_distance(float(v[i]), **one)
        assert pt.throw_distance(np.array([v[i]]), **one)[0] == s
        try:
            speed = pt.vehicle_speed(s, **one)
        except pt.DomainError:
            continue
        assert pt.vehicle_speed(np.array([s]), **one)[0] == speed


def test_the_iteration_keeps_every_constant_the_equations_read():
    # The Newton iteration packs only the constants Eqs 1-10 read; a constant the kernel
    # starts to read must be packed too (else the packed elements would use stale values).
    import inspect
    import re

    read = set(re.findall(r"\bc\.(\w+)", inspect.getsource(_kernel._equations)))
    assert read <= _inverse._ITERATION_CONSTANTS


@pytest.mark.parametrize("n", [200, B + 3])
def test_alpha_beyond_its_bound_is_refused_naming_alpha(n):
    # alpha = 1e308 gave roots of ~1e-308 m/s whose slope in v_c0 overflows: now alpha is
    # bounded by 2 (an impact adds no energy), and every throw is refused naming alpha.
    throws = np.random.default_rng(n).normal(18.78, 0.2, n)
    out = pt.vehicle_speed(throws, alpha=1e308, errors="report")
    assert np.isnan(out.value).all()
    assert all(r.parameter == "alpha" and r.valid == pt.DOMAINS["alpha"].text
               for r in out.reason)
