"""The posterior of the impact speed from a case's evidence (pedthrow.evidence).

Three kinds of check, none by eye:

* **Quadrature.** On fixed cases the posterior CDF of v_c0 at the reported percentiles, and
  the posterior means, are computed by direct numerical integration: ``scipy.integrate
  .quad_vec`` over v_c0 (adaptive, relative tolerance 1e-10) times composite Gauss-Legendre
  nodes over one normal parameter (400 nodes over +-8 sd), with the
  impact-point offset delta integrated in closed form (it enters every item linearly with
  normal errors). The sampler must agree within 4.5 of its own standard errors (the
  delta-method error of a self-normalised importance-sampling estimate, from the weights).
* **Simulation-based calibration** (Talts et al. 2018): truths drawn from the prior, evidence
  simulated from the model with its errors, the posterior computed; the posterior CDF at the
  truth must be uniform, so the central 50 % and 90 % intervals hold the truth at those rates.
  Tolerance: 3.3 binomial standard deviations (a correct sampler fails a check 1 time in 1000).
* **Refusals**, as classes of input (hypothesis): every bad item, sd, name or combination is a
  DomainError naming it.
"""

from __future__ import annotations

import math

import numpy as np
import pedthrow as pt
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from pedthrow.distributions import AUTO_TRUNCATION_LIMIT
from pedthrow.evidence import ESS_MIN, EVIDENCE, pareto_khat
from scipy import integrate, stats
from scipy.special import ndtr

FIG6 = pt.FIG6_SPREADS
A_2 = pt.Normal(0.7, 0.05)


# --- quadrature ------------------------------------------------------------------------------


def _se_cdf(p: pt.Posterior, x: float, q: float) -> float:
    """Standard error of the self-normalised estimate of P(v <= x) (= q) from the weights."""
    w = p.weights
    return float(math.sqrt(np.sum(w * w * ((p.speeds <= x) - q) ** 2)))


def _se_mean(w, x, mean) -> float:
    return float(math.sqrt(np.sum(w * w * (x - mean) ** 2)))


def _posterior_by_quadrature(like, nodes, weights, at, peaks, lo=1.0, hi=60.0):
    """The CDF at each of ``at`` and the mean of v_c0 for the unnormalised posterior
    ``like(v, nodes)`` (a vector over the nodes of one parameter, prior weights
    ``weights``), v uniform on (lo, hi): ``(cdf at each of at, mean)``."""
    at = np.asarray(at, float)
    k = at.size

    def f(v):
        L = like(v, nodes)
        return np.concatenate([L, v * L, np.outer(v <= at, L).ravel()])

    peaks = np.asarray(peaks, float)
    span = np.linspace(peaks.min() - 1.0, peaks.max() + 1.0, 16)  # where the mass is
    points = sorted({*(x for x in span if lo < x < hi), *(x for x in at if lo < x < hi)})
    out, _ = integrate.quad_vec(f, lo, hi, epsabs=0, epsrel=1e-10, points=points, limit=2000)
    m = nodes.size
    Z = weights @ out[:m]
    mean = weights @ out[m:2 * m] / Z
    cdf = np.array([weights @ out[2 * m + i * m:2 * m + (i + 1) * m] for i in range(k)]) / Z
    return cdf, mean


def _check_against(p: pt.Posterior, cdf, mean):
    for q, x, F in zip(p.percentiles, p.speed_percentiles, cdf, strict=True):
        se = _se_cdf(p, x, q / 100)
        assert abs(F - q / 100) <= 4.5 * se, (q, F, se)
    assert abs(p.mean - mean) <= 4.5 * _se_mean(p.weights, p.speeds, p.mean), (p.mean, mean)


def _gauss(mean, sd, panels=80, order=5):
    """Nodes and weights of a normal prior N(mean, sd): composite Gauss-Legendre over
    mean +- 8 sd (80 panels of 5 nodes: a posterior peak 0.02 sd wide gets 10 nodes per
    sd), weights times the normal density, normalised."""
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(-8.0, 8.0, panels + 1)
    half = (edges[1] - edges[0]) / 2
    z = ((edges[:-1] + half)[:, None] + half * x[None, :]).ravel()
    wz = np.tile(w * half, panels) * stats.norm.pdf(z)
    return mean + sd * z, wz / wz.sum()


def test_throw_alone_matches_quadrature():
    """Throw (18.0, 0.3) m, the wrap presets fixed, exact impact point: p(v | y) is
    U(1, 60) times N(y; s_p(v), 0.3) -- one dimension."""
    y, sd = 18.0, 0.3
    p = pt.reconstruct(throw=(y, sd), n=200_000, seed=3)

    def like(v, nodes):
        return np.exp(-0.5 * ((y - pt.throw_distance(v)) / sd) ** 2) * np.ones(nodes.size)

    cdf, mean = _posterior_by_quadrature(like, np.zeros(1), np.ones(1), p.speed_percentiles,
                                         [pt.vehicle_speed(y)])
    _check_against(p, cdf, mean)
    assert p.ess >= 0.8 * p.n  # the throw's own error through the inverse: nearly exact


def _two_items_delta(r1, s1, r2, s2, sd_delta):
    """The likelihood of two residuals (item - model without delta) sharing delta ~ N(0,
    sd_delta), delta integrated: bivariate normal, unnormalised."""
    c11, c22, c12 = s1**2 + sd_delta**2, s2**2 + sd_delta**2, sd_delta**2
    det = c11 * c22 - c12**2
    return np.exp(-0.5 * (c22 * r1 * r1 - 2 * c12 * r1 * r2 + c11 * r2 * r2) / det)


def test_throw_and_ground_contact_with_impact_sd_match_quadrature():
    """Throw (18.0, 0.3), ground contact (9.0, 0.5), impact-point sd 0.8 m, f_p ~ N(0.8,
    0.06) (mu follows it): two dimensions (v, f_p), delta in closed form. The impact point's
    posterior mean too: E[delta | r] = sd_d^2 (r_T/s_T^2 + r_G/s_G^2) / (1 + sd_d^2 (1/s_T^2
    + 1/s_G^2)) given the residuals r."""
    yT, sT, yG, sG, sdd = 18.0, 0.3, 9.0, 0.5, 0.8
    nodes, wts = _gauss(0.8, 0.06)
    p = pt.reconstruct(throw=(yT, sT), ground_contact=(yG, sG), impact_point_sd=sdd,
                       f_p=pt.Normal(0.8, 0.06), n=200_000, seed=5)

    def residuals(v, f_p):
        c = pt.throw_components(np.full(f_p.size, v), f_p=f_p)
        return yT - c.s_p, yG - (c.x_L + c.R)

    def like(v, f_p):
        rT, rG = residuals(v, f_p)
        return _two_items_delta(rT, sT, rG, sG, sdd)

    peaks = pt.vehicle_speed(yT, f_p=nodes)
    cdf, mean = _posterior_by_quadrature(like, nodes, wts, p.speed_percentiles, peaks)
    _check_against(p, cdf, mean)

    gain = sdd**2 / (1 + sdd**2 * (1 / sT**2 + 1 / sG**2))

    def delta_moment(v):
        rT, rG = residuals(v, nodes)
        L = _two_items_delta(rT, sT, rG, sG, sdd)
        return np.concatenate([L, L * gain * (rT / sT**2 + rG / sG**2)])

    out, _ = integrate.quad_vec(delta_moment, 1.0, 60.0, epsabs=0, epsrel=1e-10,
                                points=np.linspace(peaks.min() - 1, peaks.max() + 1, 16),
                                limit=2000)
    m = nodes.size
    delta_mean = (wts @ out[m:]) / (wts @ out[:m])
    x = p.draws["delta"]
    assert abs(p.impact_point.mean - delta_mean) <= 4.5 * _se_mean(p.weights, x,
                                                                 p.impact_point.mean)


def test_throw_and_vehicle_rest_with_braking_spread_match_quadrature():
    """Throw (18.0, 0.3), vehicle rest (24.0, 0.6), impact-point sd 0.8 m, a_2 ~ N(0.7,
    0.05): (v, a_2), delta in closed form; the vehicle rest from Eq 11's pieces."""
    yT, sT, yV, sV, sdd = 18.0, 0.3, 24.0, 0.6, 0.8
    nodes, wts = _gauss(0.7, 0.05)
    p = pt.reconstruct(throw=(yT, sT), vehicle_rest=(yV, sV), impact_point_sd=sdd,
                       a_2=pt.Normal(0.7, 0.05), n=200_000, seed=7)

    def like(v, a_2):
        vv = np.full(a_2.size, v)
        m = pt.vehicle_motion(vv, a_2=a_2, s_p=0.0)
        rest = m.s_0 + m.s_1 + m.s_2
        return _two_items_delta(yT - pt.throw_distance(vv), sT, yV - rest, sV, sdd)

    cdf, mean = _posterior_by_quadrature(like, nodes, wts, p.speed_percentiles,
                                         [pt.vehicle_speed(yT)])
    _check_against(p, cdf, mean)


def test_rest_gap_and_speed_match_quadrature():
    """Rest gap (4.0, 0.3) m and a speed (15.0, 0.5) m/s, a_2 ~ N(0.7, 0.05): no impact
    point (the gap is between two rest positions); (v, a_2). Speed coordinates."""
    yD, sD, yS, sS = 4.0, 0.3, 15.0, 0.5
    nodes, wts = _gauss(0.7, 0.05)
    p = pt.reconstruct(rest_gap=(yD, sD), speed=(yS, sS), a_2=pt.Normal(0.7, 0.05),
                       n=200_000, seed=9)

    def like(v, a_2):
        vv = np.full(a_2.size, v)
        gap = pt.rest_separation(vv, a_2=a_2)
        return np.exp(-0.5 * ((yD - gap) / sD) ** 2 - 0.5 * ((yS - v) / sS) ** 2)

    cdf, mean = _posterior_by_quadrature(like, nodes, wts, p.speed_percentiles,
                                         [yS - 1, yS, yS + 1])
    _check_against(p, cdf, mean)


@pytest.mark.parametrize("sD, final", [
    (0.3, "Eq 11 solved for the braking a_2, the other coordinates from a multivariate t"),
    (1.0, "importance sampling from a multivariate t (df 5) fitted in")])
def test_rest_gap_alone_matches_quadrature(sD, final):
    """Rest gap (4.0, sD) m alone, a_2 ~ N(0.7, 0.05): (v, a_2). With the presets the gap
    hardly depends on the speed (braking and throw grow alike), so the posterior of v is
    broad, 20-57 m/s; the gap's anchor solves Eq 11 for a_2 instead (the first stage), and
    the final proposal is that anchor with the other coordinates from a fitted t (sD =
    0.3) or a t fitted to its pilot (sD = 1.0)."""
    yD = 4.0
    nodes, wts = _gauss(0.7, 0.05, panels=800)  # the peak in a_2 is 0.0015 g wide at 57 m/s
    p = pt.reconstruct(rest_gap=(yD, sD), a_2=pt.Normal(0.7, 0.05), n=200_000, seed=9)
    assert final in p.method
    assert p.ess >= 0.2 * p.n

    def like(v, a_2):
        gap = pt.rest_separation(np.full(a_2.size, v), a_2=a_2)
        return np.exp(-0.5 * ((yD - gap) / sD) ** 2)

    cdf, mean = _posterior_by_quadrature(like, nodes, wts, p.speed_percentiles,
                                         np.linspace(2.0, 59.0, 6))
    _check_against(p, cdf, mean)


def test_uniform_impact_point_matches_quadrature():
    """Throw (18.0, 0.3) and ground contact (9.0, 0.3) from an impact point known only to
    lie within (-1, 1) m: delta ~ U(-1, 1), integrated in closed form (the product of the two
    normal densities in delta is a normal density in delta times a constant)."""
    yT, sT, yG, sG, a, b = 18.0, 0.3, 9.0, 0.3, -1.0, 1.0
    p = pt.reconstruct(throw=(yT, sT), ground_contact=(yG, sG), impact_point_range=(a, b),
                       n=200_000, seed=11)
    prec = 1 / sT**2 + 1 / sG**2

    def like(v, nodes):
        c = pt.throw_components(v)
        rT, rG = yT - float(c.s_p), yG - float(c.x_L + c.R)
        centre = (rT / sT**2 + rG / sG**2) / prec
        const = np.exp(-0.5 * (rT - rG) ** 2 / (sT**2 + sG**2))
        s = 1 / math.sqrt(prec)
        return const * (ndtr((b - centre) / s) - ndtr((a - centre) / s)) * np.ones(nodes.size)

    cdf, mean = _posterior_by_quadrature(like, np.zeros(1), np.ones(1), p.speed_percentiles,
                                         [pt.vehicle_speed(yT)])
    _check_against(p, cdf, mean)


# --- simulation-based calibration ------------------------------------------------------------

_SBC_SETS = {
    "throw": dict(items={"throw": 0.3}, delta=0.0, a_2=False),
    "throw+ground_contact": dict(items={"throw": 0.3, "ground_contact": 0.3}, delta=0.0,
                                 a_2=False),
    "throw+vehicle_rest": dict(items={"throw": 0.3, "vehicle_rest": 0.5}, delta=0.8,
                               a_2=True),
    "rest_gap+speed": dict(items={"rest_gap": 0.3, "speed": 1.0}, delta=0.0, a_2=True),
    # a rest gap alone leaves the speed trading off against f_p, theta and a_2: for about
    # one truth in five of the Fig 6 prior the weights are refused (ESS < 1000 or Pareto k
    # > 0.7 at n = 100,000), an honest answer; the refusal depends on the evidence alone, and
    # given the evidence the truth is a posterior draw, so the answered cases must still be
    # calibrated
    "rest_gap": dict(items={"rest_gap": 0.3}, delta=0.0, a_2=True, refusals=0.3),
}


def _simulate(rng, spec):
    """A truth from the prior of the SBC runs (v ~ U(1, 60), the Fig 6 spreads, f_p
    truncated to f_p > 0 as the sampler's prior is, a_2 ~ N(0.7, 0.05), delta ~ N(0, sd))
    and the evidence it gives, with the items' normal errors."""
    v = rng.uniform(1.0, 60.0)
    f_p = stats.truncnorm.rvs(-4.0, math.inf, loc=0.8, scale=0.2, random_state=rng)
    theta = rng.normal(4.21, 0.8)
    a_2 = rng.normal(0.7, 0.05)
    delta = rng.normal(0.0, spec["delta"]) if spec["delta"] else 0.0
    c = pt.throw_components(v, f_p=f_p, theta=theta)
    m = pt.vehicle_motion(v, a_2=a_2, s_p=0.0, f_p=f_p, theta=theta)
    rest = m.s_0 + m.s_1 + m.s_2
    truth = {"throw": float(c.s_p) + delta, "ground_contact": float(c.x_L + c.R) + delta,
             "vehicle_rest": rest + delta, "rest_gap": rest - float(c.s_p), "speed": v}
    evidence = {k: (truth[k] + sd * rng.standard_normal(), sd)
                for k, sd in spec["items"].items()}
    kw = dict(**evidence, **FIG6)
    if spec["a_2"]:
        kw["a_2"] = A_2
    if spec["delta"]:
        kw["impact_point_sd"] = spec["delta"]
    return v, kw


def _sbc(name, replicates, seed, n=4000):
    spec = _SBC_SETS[name]
    rng = np.random.default_rng(seed)
    ranks, refused = [], 0
    for r in range(replicates):
        v, kw = _simulate(rng, spec)
        try:
            p = pt.reconstruct(**kw, n=n, seed=seed * 1000 + r)
        except pt.DomainError:
            refused += 1
            continue
        ranks.append(float(p.weights[p.speeds <= v].sum()))
    u = np.array(ranks)
    # a refusal is an answer (never a wrong number) but must stay rare here
    assert refused <= spec.get("refusals", 0.05) * replicates, refused
    for level in (0.5, 0.9):
        inside = np.mean(np.abs(u - 0.5) <= level / 2)
        tolerance = 3.3 * math.sqrt(level * (1 - level) / u.size)
        assert abs(inside - level) <= tolerance, (name, level, inside, tolerance)
    pvalue = stats.kstest(u, "uniform").pvalue
    assert pvalue > 1e-3, name
    return {"replicates": replicates, "refused": refused,
            "50%": float(np.mean(np.abs(u - 0.5) <= 0.25)),
            "90%": float(np.mean(np.abs(u - 0.5) <= 0.45)), "ks_pvalue": float(pvalue)}


def test_sbc_throw_alone():
    _sbc("throw", 200, seed=1)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["throw+ground_contact", "throw+vehicle_rest",
                                  "rest_gap+speed", "rest_gap"])
def test_sbc_several_items(name):
    _sbc(name, 100, seed=2, n=100_000 if name == "rest_gap" else 10_000)


# --- the result ------------------------------------------------------------------------------


def test_posterior_fields_and_reproducibility():
    kw = dict(throw=(18.0, 0.3), ground_contact=(9.0, 0.5), impact_point_sd=0.8, **FIG6,
              n=20_000)
    a = pt.reconstruct(**kw, seed=4)
    b = pt.reconstruct(**kw, seed=4)
    assert a.speeds.tolist() == b.speeds.tolist() and a.median == b.median
    assert a.speeds.shape == a.weights.shape == (20_000,)
    assert math.isclose(a.weights.sum(), 1.0, rel_tol=1e-12)
    assert set(a.draws) == {"theta", "f_p", "delta"}
    assert set(a.parameters) == {"v_c0", "theta", "f_p", "delta"}
    assert a.impact_point is a.parameters["delta"]
    assert a.percentile(50) == a.median and a.low < a.median < a.high
    assert a.ess >= ESS_MIN and a.pareto_k < 0.7
    with pytest.raises(ValueError):
        a.speeds[0] = 1.0  # the sample is read-only
    assert set(a.checks) == {"throw", "ground_contact"}
    assert a.evidence["throw"] == (18.0, 0.3)
    assert a.priors["v_c0"] == "U(1, 60)" and a.priors["f_p"] == "N(0.8, 0.2)"


def test_reconstruct_from_a_mapping_equals_the_keywords():
    a = pt.reconstruct_from({"throw": {"value": 18.0, "sd": 0.3}, "speed": (15.5, 1.0)},
                            n=10_000, seed=2)
    b = pt.reconstruct_from([("throw", 18.0, 0.3), ("speed", 15.5, 1.0)], n=10_000, seed=2)
    c = pt.reconstruct(throw=(18.0, 0.3), speed=(15.5, 1.0), n=10_000, seed=2)
    assert a.median == b.median == c.median


def test_conflicting_items_are_named():
    """A first ground contact 10 cm short of an 18 m throw needs a slide of 0.1 m: nothing
    the Fig 6 spreads allow at the speed of that throw."""
    p = pt.reconstruct(throw=(18.0, 0.1), ground_contact=(17.9, 0.1), **FIG6, n=20_000,
                       seed=1)
    named = {c.name for c in p.conflicts if c.kind == "evidence"}
    assert named & {"throw", "ground_contact"}
    assert any(p.checks[i].conflict for i in named)


def test_consistent_items_raise_no_conflict():
    """Evidence simulated from the model at the Fig 6 means, errors at their sds."""
    v, f_p, theta = 15.0, 0.8, 4.21
    c = pt.throw_components(v, f_p=f_p, theta=theta)
    p = pt.reconstruct(throw=(float(c.s_p) + 0.1, 0.3), ground_contact=(
        float(c.x_L + c.R) - 0.2, 0.3), **FIG6, n=20_000, seed=1)
    assert not [x for x in p.conflicts if x.kind == "evidence"]
    assert all(0.0005 < x.probability < 0.9995 for x in p.checks.values())


def test_prior_bound_pile_up_is_reported():
    """An 18 m throw comes from about 15.1 m/s with the presets: a speed prior ending at
    15 m/s decides the posterior's upper end."""
    p = pt.reconstruct(throw=(18.0, 0.3), speed_prior=(1.0, 15.0), n=20_000, seed=1)
    assert any(c.kind == "prior_bound" and c.name == "v_c0" for c in p.conflicts)
    q = pt.reconstruct(throw=(18.0, 0.3), n=20_000, seed=1)
    assert not [c for c in q.conflicts if c.kind == "prior_bound"]
    # a uniform prior the evidence does not inform is flat up to its bounds: no finding
    u = pt.reconstruct(throw=(18.0, 0.3), x_L=pt.Uniform(0.5, 1.5), n=20_000, seed=1)
    assert not [c for c in u.conflicts if c.kind == "prior_bound"]
    # the evidence pushing the braking against its prior's bound: a finding
    b = pt.reconstruct(throw=(18.0, 0.3), vehicle_rest=(24.0, 0.3), a_2=pt.Uniform(0.6, 0.8),
                       n=20_000, seed=1)
    assert any(c.kind == "prior_bound" and c.name == "a_2" for c in b.conflicts)


def test_throw_alone_differs_from_speed_range_by_the_jacobian():
    """speed_range solves v for a throw drawn from N(y, sd) over parameter draws: the
    posterior under a prior proportional to |ds_p/dv| (docs/evidence.md). Reweighting the
    reconstruct sample by |ds_p/dv| (a uniform speed prior far from the answer) gives
    speed_range's median; without it the medians differ by more than their errors."""
    kw = dict(**FIG6)
    r = pt.speed_range(pt.Normal(18.0, 0.3), **kw, n=200_000, seed=1)
    p = pt.reconstruct(throw=(18.0, 0.3), **kw, n=200_000, seed=1)
    from pedthrow import _kernel

    params = pt.resolve_parameters("wrap", f_p=p.draws["f_p"], theta=p.draws["theta"])
    slope = _kernel.forward(p.speeds, params, p.speeds.shape, derivative=True)[1]
    w = p.weights * np.abs(slope)
    w /= w.sum()
    order = np.argsort(p.speeds)
    median = np.interp(0.5, np.cumsum(w[order]) - 0.5 * w[order], p.speeds[order])
    assert abs(median - r.median) < 0.02  # m/s: both errors are below 0.01 m/s
    assert abs(p.median - r.median) > 0.05


# --- the prior's support: the model's joint domain --------------------------------------------


def _scipy_prior(given):
    """A mass prior as scipy sees it (a fixed value: None): a normal restricted to m > 0
    (its domain), or a uniform."""
    if isinstance(given, pt.Uniform):
        return stats.uniform(given.low, given.high - given.low)
    if isinstance(given, pt.Normal):
        return stats.truncnorm(-given.mean / given.sd, np.inf, given.mean, given.sd)
    return None


def _heavier_pedestrian(m_c, m_p) -> float:
    """P(m_p > m_c) under independent priors, by scipy: the survival function of m_p
    integrated against the density of m_c (quad, relative tolerance 1e-12)."""
    c, p = _scipy_prior(m_c), _scipy_prior(m_p)
    if c is None:
        return float(p.sf(m_c))
    if p is None:
        return float(c.cdf(m_p))
    lo, hi = c.ppf(1e-15), c.isf(1e-15)
    return float(integrate.quad(lambda x: c.pdf(x) * p.sf(x), lo, hi, epsabs=0,
                                epsrel=1e-12, points=[p.mean()], limit=400)[0])


@st.composite
def _mass_priors(draw):
    """A pedestrian's mass prior N(mu, sd) (sd <= mu/4: inside m_p > 0 to 3e-5) or fixed,
    and a vehicle's, fixed, normal or uniform, centred z spreads of the pedestrian's above
    it: from z = 7 (no overlap worth a digit) to z = -0.5 (most of the prior m_p > m_c),
    often near the 0.1 % that the restriction may remove."""
    mp = draw(st.floats(20.0, 100.0))
    sp = draw(st.floats(0.02, 0.25)) * mp
    z = draw(st.one_of(st.floats(-0.5, 7.0), st.floats(2.0, 4.5)))  # 4.5 to 2: ~1e-3
    kind = draw(st.sampled_from(["fixed", "normal", "uniform"]))
    random_p = kind == "fixed" or draw(st.booleans())
    m_p = pt.Normal(mp, sp) if random_p else mp
    centre = mp + z * sp
    sc = draw(st.floats(0.02, 0.25)) * centre
    m_c = {"fixed": centre, "normal": pt.Normal(centre, sc),
           "uniform": pt.Uniform(max(centre - 1.7 * sc, 1.0), centre + 1.7 * sc)}[kind]
    return m_c, m_p


_MASS_SETS = {
    "throw": lambda v, mc, mp: dict(throw=(18.0, 0.3)),
    "throw+ground_contact": lambda v, mc, mp: dict(throw=(18.0, 0.3),
                                                   ground_contact=(9.0, 0.5)),
    "throw+vehicle_rest": lambda v, mc, mp: dict(throw=(18.0, 0.3), vehicle_rest=(
        _vehicle_rest_at(v, mc, mp), 0.6), a_2=0.7),
}


def _vehicle_rest_at(v, m_c, m_p) -> float:
    mo = pt.vehicle_motion(v, a_2=0.7, s_p=0.0, m_c=m_c, m_p=m_p)
    return float(mo.s_0 + mo.s_1 + mo.s_2)


@pytest.mark.parametrize("name", list(_MASS_SETS))
@given(masses=_mass_priors())
@example(masses=(pt.Normal(1500.0, 200.0), pt.Normal(75.0, 15.0)))  # no overlap
@example(masses=(pt.Normal(140.0, 10.0), pt.Normal(100.0, 10.0)))  # 2.3e-3: refused
@example(masses=(pt.Uniform(70.0, 400.0), pt.Normal(60.0, 7.0)))  # 7.3e-4: restricted
@example(masses=(90.0, pt.Normal(80.0, 15.0)))  # 25 %: refused
@example(masses=(17.5, pt.Normal(20.0, 5.0)))  # 69 %, the nominal pedestrian the heavier
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_draws_outside_the_mass_rule_are_no_valid_case(name, masses):
    """The prior's support is the model's joint domain for every evidence set: a draw with
    m_p > m_c has weight 0 and is counted as refused; the prior is restricted to m_p <= m_c
    where that removes at most 0.1 % of it (Posterior.outside_domain reports how much),
    refused beyond (DomainError.value the same probability). That probability must equal
    scipy's direct integral within 1e-5: the sampler takes it by a midpoint rule over
    100,000 quantiles of one mass, whose error is below 1/100,000 for the monotone
    integrand. With a throw alone the masses are drawn from their prior (the throw's own
    error solved through the exact inverse), so the refused share of the draws is
    binomial with that probability: within 4.5 binomial sds."""
    m_c, m_p = masses
    P = _heavier_pedestrian(m_c, m_p)
    nominal = {k: (x.nominal if isinstance(x, pt.Normal | pt.Uniform) else x)
               for k, x in (("m_c", m_c), ("m_p", m_p))}
    # the evidence: the model's at nominal masses inside the rule (m_p at most m_c)
    mc, mp = nominal["m_c"], min(nominal["m_p"], nominal["m_c"])
    kw = _MASS_SETS[name](float(pt.vehicle_speed(18.0, m_c=mc, m_p=mp)), mc, mp)
    n = 20_000
    try:
        p = pt.reconstruct(**kw, m_c=m_c, m_p=m_p, n=n, seed=5)
    except pt.DomainError as error:
        assert error.parameter == "m_p" and error.related == ("m_c",), error
        assert P > AUTO_TRUNCATION_LIMIT - 1e-5, (P, error)
        assert abs(error.value - P) <= 1e-5, (error.value, P)
        return
    assert P <= AUTO_TRUNCATION_LIMIT + 1e-5, P
    assert abs(p.outside_domain - P) <= 1e-5, (p.outside_domain, P)
    draws = {k: p.draws.get(k, nominal[k]) for k in ("m_c", "m_p")}
    heavier = np.broadcast_to(draws["m_p"] > draws["m_c"], p.weights.shape)
    assert not p.weights[heavier].any()  # no weight where the model does not hold
    assert np.count_nonzero(heavier) <= p.refused  # each of them counted as refused
    if name == "throw":
        assert "own error" in p.method  # the masses from their prior in every draw
        sd = math.sqrt(n * P * (1 - P))
        assert abs(p.refused - n * P) <= 4.5 * sd + 1, (p.refused, n * P)


def test_draws_outside_the_grade_rule_follow_the_same_rule():
    """The grade rule f_p > tan|phi| / (1 - GRADE_MARGIN): phi ~ N(28, 2) deg with f_p ~
    N(0.8, 0.06) leaves about 3e-4 of the product outside (scipy's integral of F_f at
    tan|phi| / (1 - GRADE_MARGIN) over phi), within the 0.1 % restricted; those draws carry
    no weight."""
    from pedthrow.domain import GRADE_LIMIT

    f, phi = stats.truncnorm(-0.8 / 0.06, np.inf, 0.8, 0.06), stats.norm(28.0, 2.0)
    P = integrate.quad(lambda x: phi.pdf(x) * f.cdf(np.tan(np.radians(abs(x))) / GRADE_LIMIT),
                       0.0, 60.0, epsabs=0, epsrel=1e-12, limit=400)[0]
    assert 1e-5 < P < 1e-3
    p = pt.reconstruct(throw=(18.0, 0.3), f_p=pt.Normal(0.8, 0.06), phi=pt.Normal(28.0, 2.0),
                       n=20_000, seed=1)
    assert abs(p.outside_domain - P) <= 1e-5, (p.outside_domain, P)
    outside = GRADE_LIMIT * p.draws["f_p"] < np.tan(np.radians(np.abs(p.draws["phi"])))
    assert outside.any() and not p.weights[outside].any()
    assert np.count_nonzero(outside) <= p.refused


def test_fixed_masses_outside_the_rule_are_refused_naming_them():
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(18.0, 0.3), m_c=100.0, m_p=120.0)
    assert e.value.parameter == "m_p" and e.value.related == ("m_c",)


def test_pareto_khat_recovers_a_known_tail():
    """Weights whose tail is generalized Pareto with shape k: the estimate is within 0.1 of
    k (n = 10^5: the tail fit uses 949 weights, the estimate's sd is about 0.04)."""
    for k in (0.2, 0.5, 0.8):
        x = stats.genpareto(c=k).rvs(100_000, random_state=3)
        assert abs(pareto_khat(np.log(x + 1.0)) - k) < 0.1, k
    assert pareto_khat(np.zeros(1000)) == -math.inf  # equal weights: no tail at all
    assert pareto_khat(np.zeros(4)) == math.inf  # too few to fit


# --- refusals --------------------------------------------------------------------------------

items = st.sampled_from(list(EVIDENCE))
bad_sd = st.one_of(st.floats(max_value=0.0, allow_nan=False), st.just(math.nan),
                   st.just(math.inf))


def _kw_for(item, value_sd):
    kw = {item: value_sd}
    if EVIDENCE[item].vehicle:
        kw["a_2"] = 0.7
    return kw


@given(item=items, sd=bad_sd)
@settings(max_examples=60, suppress_health_check=[HealthCheck.too_slow])
def test_an_sd_that_is_not_positive_is_refused_naming_the_item(item, sd):
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(**_kw_for(item, (10.0, sd)), n=2000)
    assert e.value.parameter == item


@given(item=items, value=st.one_of(st.text(max_size=3), st.just((1.0,)),
                                   st.just((1.0, 2.0, 3.0)), st.just(("1", 0.3)),
                                   st.just((True, 0.3)), st.just(None)))
@settings(max_examples=60)
def test_an_item_that_is_not_a_value_and_an_sd_is_refused_naming_it(item, value):
    if value is None:
        return  # None is "not given"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(**_kw_for(item, value), n=2000)
    assert e.value.parameter == item


@given(value=st.one_of(st.just(math.nan), st.just(math.inf), st.just(-math.inf)))
def test_a_value_that_is_not_finite_is_refused(value):
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(value, 0.3), n=2000)
    assert e.value.parameter == "throw"


def test_no_evidence_is_refused():
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(**FIG6)
    assert e.value.parameter == "evidence"


@given(item=st.sampled_from([k for k, v in EVIDENCE.items() if v.vehicle]))
@settings(max_examples=10)
def test_vehicle_side_evidence_without_a_2_is_refused(item):
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(**{item: (20.0, 0.5)}, n=2000)
    assert e.value.parameter == "a_2" and item in e.value.related


@given(a_2=st.one_of(st.floats(min_value=0.1, max_value=1.0), st.just(A_2)),
       s_1=st.floats(min_value=0.01, max_value=10.0))
@settings(max_examples=20)
def test_inputs_that_no_item_depends_on_are_refused(a_2, s_1):
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(18.0, 0.3), a_2=a_2, n=2000)
    assert e.value.parameter == "a_2"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(18.0, 0.3), s_1=s_1, n=2000)
    assert e.value.parameter == "s_1"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(speed=(15.0, 1.0), impact_point_sd=s_1, n=2000)
    assert e.value.parameter == "impact_point_sd"


def test_impact_point_given_twice_or_badly_is_refused():
    for kw, blamed in ((dict(impact_point_sd=0.5, impact_point_range=(-1, 1)),
                        "impact_point_range"),
                       (dict(impact_point_range=(1, -1)), "impact_point_range"),
                       (dict(impact_point_range=(0, 0)), "impact_point_range"),
                       (dict(impact_point_sd=-0.1), "impact_point_sd"),
                       (dict(impact_point_sd=math.nan), "impact_point_sd")):
        with pytest.raises(pt.DomainError) as e:
            pt.reconstruct(throw=(18.0, 0.3), **kw, n=2000)
        assert e.value.parameter == blamed, kw


@given(prior=st.one_of(
    st.tuples(st.floats(min_value=-10, max_value=200), st.floats(min_value=-10, max_value=200))
    .filter(lambda t: not 0 <= t[0] < t[1] <= pt.V_MAX),
    st.just("1, 60"), st.just((1.0,)), st.just(pt.Normal(-5.0, 1.0))))
@settings(max_examples=40)
def test_a_speed_prior_outside_the_speeds_is_refused(prior):
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(18.0, 0.3), speed_prior=prior, n=2000)
    assert e.value.parameter == "speed_prior"


def test_priors_outside_the_domain_are_refused_as_speed_range_does():
    with pytest.raises(pt.DomainError) as e:  # 31 % of N(0.1, 0.2) below f_p = 0
        pt.reconstruct(throw=(18.0, 0.3), f_p=pt.Normal(0.1, 0.2))
    assert e.value.parameter == "f_p"
    with pytest.raises(pt.DomainError) as e:  # f_p <= tan|phi| for most of the prior
        pt.reconstruct(throw=(18.0, 0.3), phi=pt.Normal(40.0, 2.0))
    assert e.value.parameter == "f_p" and "phi" in e.value.related
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(vehicle_rest=(20.0, 0.5), a_2=pt.Uniform(-0.1, 0.5))
    assert e.value.parameter == "a_2"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(18.0, 0.3), g=pt.Normal(9.81, 0.01))
    assert e.value.parameter == "g"


def test_evidence_no_prior_draw_reaches_is_refused_naming_it():
    with pytest.raises(pt.DomainError) as e:  # shorter than x_L at zero speed, 0.5 m
        pt.reconstruct(throw=(0.1, 0.01))
    assert e.value.parameter == "throw"
    with pytest.raises(pt.DomainError) as e:  # beyond the speed prior
        pt.reconstruct(speed=(100.0, 0.5))
    assert e.value.parameter == "speed"


def test_parameters_for_which_one_throw_fits_several_speeds_are_refused():
    # a launch back of the vertical (theta + phi = 95 deg), inside every parameter's own bound
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(5.0, 0.3), theta=60.0, phi=35.0, f_p=0.74)
    assert e.value.parameter == "theta" and "phi" in e.value.related


def test_too_few_effective_draws_are_refused_not_answered():
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct(throw=(18.0, 0.3), n=900)
    assert e.value.parameter == "n"


@given(name=st.text(min_size=1, max_size=12).filter(lambda s: s not in EVIDENCE))
@settings(max_examples=50)
def test_reconstruct_from_refuses_unknown_names_and_keys(name):
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct_from({name: (18.0, 0.3)})
    assert e.value.parameter == "evidence" and e.value.value == name
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct_from([(name, 18.0, 0.3)])
    assert e.value.parameter == "evidence" and e.value.value == name
    if name not in pt.RECONSTRUCT_KEYWORDS:
        with pytest.raises(pt.DomainError) as e:
            pt.reconstruct_from({"throw": (18.0, 0.3)}, **{name: 1})
        assert e.value.parameter == name


def test_reconstruct_from_refuses_duplicates_and_bad_rows():
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct_from([("throw", 18.0, 0.3), ("throw", 18.5, 0.3)])
    assert e.value.parameter == "throw"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct_from({"throw": {"value": 18.0, "sd": 0.3, "sauce": "tape"}})
    assert e.value.parameter == "throw" and e.value.value == "sauce"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct_from([("throw", 18.0)])
    assert e.value.parameter == "evidence"
    with pytest.raises(pt.DomainError) as e:
        pt.reconstruct_from("throw=18")
    assert e.value.parameter == "evidence"
