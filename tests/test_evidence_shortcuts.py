"""The evidence sampler's shortcuts give what the long way gives (pedthrow.evidence).

The posterior's weights are exact only if every density and prediction the sampler computes
the short way equals the model's. Each shortcut is checked here against the function it
replaces, over generated inputs that include the extremes where the two could part:

* Eq 11's vehicle travel s_0 + s_1 + s_2 for validated draws (``_vehicle_travel``) against
  :func:`pedthrow.vehicle_motion`, bit for bit, refusals (NaN) included: magnitudes down to
  1e-300 and up to 1e300 (where vehicle_motion changes to scaled arithmetic), masses
  against the mass-ratio rule, x_L fixed or Fig 3's;
* Eqs 1-10 kept in part (``_forward``) against the kernel's full pass, bit for bit;
* a multivariate t's squared distance known from its own draw against the triangular
  product at the drawn point, and its density against scipy's multivariate t;
* the mixture's log-sum-exp against scipy's, rows of -inf included.
"""

import math

import numpy as np
import pedthrow as pt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pedthrow import _kernel
from pedthrow.evidence import T_DF, _forward, _log_sum_exp, _Shape, _StudentT, _vehicle_travel
from pedthrow.parameters import resolve_parameters
from scipy import stats
from scipy.special import logsumexp


def _magnitudes(low, high, extreme_low=1e-300, extreme_high=1e300):
    """Ordinary values, with the magnitudes where vehicle_motion scales its arithmetic."""
    return st.one_of(st.floats(low, high), st.sampled_from([extreme_low, extreme_high]),
                     st.floats(extreme_low, extreme_high))


@given(
    v=st.lists(st.one_of(st.floats(0.5, 150.0), st.sampled_from([1e-300, 1e-40, 150.0])),
               min_size=1, max_size=6),
    a_2=st.one_of(_magnitudes(0.05, 2.0), st.lists(_magnitudes(0.05, 2.0), min_size=6,
                                                    max_size=6)),
    s_1=st.one_of(st.just(0.0), _magnitudes(0.0, 5.0)),
    m_c=_magnitudes(500.0, 3000.0),
    m_p=st.one_of(_magnitudes(10.0, 120.0), st.just(4000.0)),  # 4000 kg: m_p > m_c
    x_L=st.one_of(st.none(), st.just(0.0), _magnitudes(0.1, 2.0)),
    collision=st.sampled_from(["wrap", "forward"]),
)
@settings(max_examples=300, deadline=None)
def test_vehicle_travel_is_vehicle_motion_bit_for_bit(v, a_2, s_1, m_c, m_p, x_L, collision):
    # Eq 11, s_0 + s_1 + s_2: the same bits as vehicle_motion, NaN where it refuses
    v = np.array(v)
    a_2 = np.resize(np.asarray(a_2, float), v.shape) if np.ndim(a_2) else a_2
    p = dict(m_c=m_c, m_p=m_p, x_L=x_L)
    q = resolve_parameters(collision, **p)
    x_at_v = q["x_L"](v) if isinstance(q["x_L"], pt.BilinearXL) else q["x_L"]
    got = _vehicle_travel(v, p, s_1, a_2, x_at_v, collision)
    mo = pt.vehicle_motion(v, s_1=s_1, a_2=a_2, s_p=0.0, collision=collision, errors="nan",
                           **p)
    want = np.broadcast_to(np.asarray(mo.s_0 + mo.s_1 + mo.s_2, float), v.shape)
    assert np.array_equal(got, want, equal_nan=True)


@given(seed=st.integers(0, 2**32 - 1), phi=st.sampled_from([None, 2.0]),
       x_L=st.sampled_from([None, 0.8]), collision=st.sampled_from(["wrap", "forward"]),
       size=st.sampled_from([1, 7, _kernel.BLOCK + 3]), derivative=st.booleans())
@settings(max_examples=40, deadline=None)
def test_kernel_pass_in_part_is_the_kernel_bit_for_bit(seed, phi, x_L, collision, size,
                                                       derivative):
    # Eqs 1-10 (and ds_p/dv): the kept intermediates are the kernel's full pass, bit for bit
    rng = np.random.default_rng(seed)
    p = dict(theta=rng.normal(4.21, 0.8, size), f_p=rng.uniform(0.5, 1.0, size), phi=phi,
             x_L=x_L)
    v = rng.uniform(1.0, 40.0, size)
    got = _forward(v, p, collision, derivative=derivative)
    q = resolve_parameters(collision, **p)
    full = _kernel.forward(v, q, v.shape, components=True, derivative=derivative)
    full, slope = full if derivative else (full, None)
    for name in ("s_p", "x_L", "R"):
        assert np.array_equal(got[name], np.broadcast_to(full[name], v.shape)), name
    assert (got["slope"] is None) if not derivative else np.array_equal(got["slope"], slope)


def _shape(rng, d, tau=False):
    A = rng.normal(size=(d, d))
    cov = A @ A.T + 0.1 * np.eye(d)
    return _Shape(rng.normal(size=d), cov, np.zeros(d, bool), tau)


@given(seed=st.integers(0, 2**32 - 1), d=st.integers(1, 8),
       widen=st.sampled_from([1.0, 1.3, 2.2, 5.0]))
@settings(max_examples=60, deadline=None)
def test_a_t_knows_the_distance_of_its_own_draws(seed, d, widen):
    # widen |z|^2 / (c/df) from the draw = the product L^-1 (u - mean) at the drawn point,
    # to rounding (1e-9 relative: a distance of 1e4 from a chi-square near 0 keeps 12 digits)
    rng = np.random.default_rng(seed)
    t = _StudentT(_shape(rng, d), widen)
    U, q = t.draw(rng, 500)
    assert np.allclose(q, t.shape.distance(U), rtol=1e-9, atol=1e-12)


@given(seed=st.integers(0, 2**32 - 1), d=st.integers(1, 6),
       widen=st.sampled_from([1.0, 1.5, 5.0]))
@settings(max_examples=30, deadline=None)
def test_a_t_density_is_the_multivariate_t(seed, d, widen):
    # the density from the shape's distance, widened, is scipy's multivariate t with the
    # shape matrix widen L L^T (1e-10 absolute in log density: log(1 + x) for log1p)
    rng = np.random.default_rng(seed)
    t = _StudentT(_shape(rng, d), widen)
    U, q = t.draw(rng, 200)
    want = stats.multivariate_t(t.mean, widen * t.shape.chol @ t.shape.chol.T,
                                df=T_DF).logpdf(U.T)
    assert np.allclose(t.logpdf_at(q), want, rtol=0, atol=1e-10)
    assert np.allclose(t.logpdf(U), want, rtol=0, atol=1e-10)


@given(st.lists(st.lists(st.one_of(st.floats(-800.0, 800.0), st.just(-math.inf)),
                         min_size=5, max_size=5), min_size=1, max_size=4))
@settings(max_examples=200)
def test_the_mixture_log_sum_exp_is_scipys(rows):
    # a mixture's log density from its components': -inf where every term is -inf, the
    # rest to 1e-12 relative (the terms reach +-800: beyond exp's range unshifted)
    terms = [np.array(r) for r in rows]
    got = _log_sum_exp([t.copy() for t in terms])
    want = logsumexp(np.vstack(terms), axis=0)
    assert np.array_equal(np.isneginf(got), np.isneginf(want))
    finite = np.isfinite(want)
    assert np.allclose(got[finite], want[finite], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("widen", [1.3, 5.0])
def test_widened_ts_of_one_shape_differ_only_by_the_factor(widen):
    # the broad cover and the chosen t share one shape: the factor is the square root of
    # the widening, exactly as the distance assumes
    rng = np.random.default_rng(3)
    shape = _shape(rng, 4)
    t = _StudentT(shape, widen)
    assert np.array_equal(t.chol, shape.chol * math.sqrt(widen))
