r"""Reconstruction from all the evidence of a case: the posterior of the impact speed.

A throw distance is rarely the only trace of a collision. The point of impact is itself an
estimate (debris, scuffs, the vehicle's damage) and every distance is measured from it; the
scene may also show the pedestrian's first ground contact, the vehicle's rest position after
braking, the gap between the two rest positions, and an event-data-recorder or video may give
a speed. :func:`reconstruct` combines any subset of these with their uncertainties into the
posterior distribution of the impact speed v_c0 (and of every uncertain parameter and of the
impact point), by Bayes' rule with the exact model of Eqs 1-11.

The statistical model
---------------------
Unknowns and their priors (each prior restricted to the model's domain, as in
:func:`pedthrow.speed_range`, and the joint prior to the model's joint domain, f_p >
tan|phi| and m_p <= m_c, where that removes at most 0.1 % of it; a draw outside is no valid
case, of weight 0 and counted as refused):

* v_c0 ~ ``speed_prior``: uniform on (low, high) m/s, default (1, 60), or a distribution;
* the model parameters theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L: fixed or distributions
  (``mu`` follows ``f_p`` draw by draw unless given);
* the braking a_2 [g] and the travel s_1 [m] before braking (Eq 11), fixed or distributions,
  for vehicle-side evidence only;
* delta, the offset of the true point of impact from the estimated one along the direction of
  travel [m]: normal with sd ``impact_point_sd`` or uniform on ``impact_point_range``.

Evidence items, each an optional ``(value, sd)`` with independent normal errors e of sd > 0;
distances in m from the estimated point of impact along the direction of travel:

====================  ==========================================================
``throw``             pedestrian rest position = s_p + delta + e (Eq 1)
``ground_contact``    first ground contact = x_L + R + delta + e (Eqs 1, 4)
``vehicle_rest``      vehicle rest position = s_0 + s_1 + s_2 + delta + e (Eq 11)
``rest_gap``          vehicle minus pedestrian rest position = d + e (Eq 11)
``speed``             an independent speed measurement = v_c0 + e [m/s]
====================  ==========================================================

The target is the exact posterior p(v_c0, parameters, delta | evidence); nothing in it is
approximated. docs/evidence.md explains the model, which evidence to use when and what the
prior decides.

The algorithm
-------------
Self-normalised importance sampling with proposals adapted to the case; only the proposals
are fitted, the weights are exact, so every estimate converges to the exact posterior of the
model of Brach & Han [1]_.

1. **Coordinates.** With a throw, a proposal may live in the coordinates (tau, parameters,
   delta), tau = s_p(v_c0, parameters) the model's throw, and map to the speed with the exact
   inverse :func:`pedthrow.vehicle_speed`; its density carries the Jacobian
   ``|ds_p/dv_c0|`` of the kernel. The throw's likelihood is then a function of tau alone,
   and the thin curved ridge that a sharp throw draws in (v_c0, f_p, theta) becomes
   straight. Otherwise the coordinates are (v_c0, parameters, delta). A positive quantity
   whose spread is narrow (the speed, the braking) enters as its logarithm, where the
   model's products and powers of it become sums.
2. **Anchor.** The first stage draws the parameters and delta from their priors and the throw's
   own error e, solving tau = throw - delta - e (or v_c0 = speed - e): the posterior under the
   anchor item alone, sampled almost exactly (for a throw alone, the final proposal). A rest
   gap alone with an uncertain braking is solved for a_2 instead (Eq 11 in closed form, d
   falling strictly with a_2; :class:`_GapAnchor`), the speed and the other parameters from
   their priors or, among the final candidates, from t's fitted to the pilot.
3. **Tempering.** The remaining items enter with a power beta of their likelihood, raised from
   0 to 1 in as few steps as keep a fifth of the pilot sample effective; at each step a
   multivariate t (5 degrees of freedom) is fitted to the weighted sample (mean and
   covariance, widened 1.3 times) and a fresh pilot is drawn from it.
4. **Choice.** At beta = 1, two pilots from a broad t (its covariance widened 5 times) see the
   posterior's tails; candidate proposals (the anchor; t's with the broad pilot's moments
   widened 1 to 5 times, in throw and in speed coordinates) are scored by their effective
   sample size estimated on that pilot, speed coordinates (no inverse) winning within 90 %.
5. **Final sample.** n draws from a deterministic mixture [4]_ of the chosen proposal (65 %),
   the broad t (30 %) and the prior (5 %, a defensive component [5]_): the weights are the
   target over the mixture's density, bounded where the broad t and the prior cover the
   posterior, so that a region the chosen proposal misses shows as large weights (a high
   Pareto k) rather than as a silently missing piece. The chosen and the broad t are one
   fitted shape widened twice, so one squared distance gives both densities at a draw (at
   a t's own draws it is known from the draw itself). Draws that the inverse refuses (a
   parameter draw for which one throw fits several speeds, or any other refusal) are
   counted; the mixture's density counts the throw-coordinate components as zero there, so
   the prior draws still weigh that region exactly.

Reliability: the effective sample size (Kish) ESS = (sum w)^2 / sum w^2 must reach
:data:`ESS_MIN` and the Pareto shape k of the largest weights (:func:`pareto_khat`: the
generalized Pareto fit of Zhang & Stephens [3]_ as Vehtari et al. [2]_ use it) must stay below
min(1 - 1/log10 n, 0.7); otherwise :func:`reconstruct` refuses rather than print a range from
a handful of draws. tests/test_evidence.py checks the posterior against numerical
integration and by simulation-based calibration [6]_.

References
----------
.. [1] R. M. Brach and I. Han, "Throw Model for Frontal Pedestrian Collisions", SAE Technical
   Paper 2001-01-0898, 2001. https://doi.org/10.4271/2001-01-0898
.. [2] A. Vehtari, D. Simpson, A. Gelman, Y. Yao and J. Gabry, "Pareto Smoothed Importance
   Sampling", Journal of Machine Learning Research 25(72), 1-58, 2024.
.. [3] J. Zhang and M. A. Stephens, "A New and Efficient Estimation Method for the
   Generalized Pareto Distribution", Technometrics 51(3), 316-325, 2009.
.. [4] A. Owen and Y. Zhou, "Safe and Effective Importance Sampling", Journal of the American
   Statistical Association 95(449), 135-143, 2000.
.. [5] T. Hesterberg, "Weighted Average Importance Sampling and Defensive Mixture
   Distributions", Technometrics 37(2), 185-194, 1995.
.. [6] S. Talts, M. Betancourt, D. Simpson, A. Vehtari and A. Gelman, "Validating Bayesian
   Inference Algorithms with Simulation-Based Calibration", arXiv:1804.06788, 2018.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq
from scipy.special import gammaln, logsumexp, ndtr

from . import _kernel
from ._sampling import (
    _as_sampled,
    _check_distribution,
    _check_n,
    _check_percentiles,
    _check_seed,
    _is_distribution,
    _split,
)
from .distributions import AUTO_TRUNCATION_LIMIT, Normal, Uniform
from .domain import (
    DOMAINS,
    GRADE_LIMIT,
    GRADE_RULE,
    MASS_RATIO_MAX,
    MASS_RATIO_RULE,
    V_MAX,
    Domain,
    DomainError,
    FormError,
    as_real,
    mass_ratio_ok,
    rests_on_grade,
)
from .monotonicity import throw_determines_speed
from .parameters import MODEL_PARAMETERS, resolve_parameters
from .reconstruction import vehicle_speed
from .secondary_impact import BilinearXL
from .throw import throw_distance
from .vehicle import vehicle_motion

__all__ = [
    "CONFLICT_LEVEL",
    "ESS_MIN",
    "EVIDENCE",
    "EVIDENCE_NAMES",
    "RECONSTRUCT_KEYWORDS",
    "Conflict",
    "EvidenceCheck",
    "EvidenceKind",
    "ParameterPosterior",
    "Posterior",
    "pareto_khat",
    "reconstruct",
    "reconstruct_from",
]


class EvidenceKind(NamedTuple):
    """What one kind of evidence measures (:data:`EVIDENCE`).

    Attributes
    ----------
    name : str
        The keyword of :func:`reconstruct` and the name in a case file or an Excel range.
    quantity : str
        What is measured, in words.
    unit : str
        ``"m"`` or ``"m/s"`` (SI; the layers convert).
    model : str
        The model's value of it, with the equations.
    impact_point : bool
        Measured from the estimated point of impact (its error delta enters).
    vehicle : bool
        Depends on the vehicle's braking (Eq 11): needs ``a_2``.
    """

    name: str
    quantity: str
    unit: str
    model: str
    impact_point: bool
    vehicle: bool


EVIDENCE = MappingProxyType({k.name: k for k in (
    EvidenceKind("throw", "pedestrian rest position", "m", "s_p + delta (Eq 1)", True, False),
    EvidenceKind("ground_contact", "pedestrian first ground contact", "m",
                 "x_L + R + delta (Eqs 1, 4)", True, False),
    EvidenceKind("vehicle_rest", "vehicle rest position", "m",
                 "s_0 + s_1 + s_2 + delta (Eq 11)", True, True),
    EvidenceKind("rest_gap", "vehicle rest minus pedestrian rest position", "m",
                 "d = s_0 + s_1 + s_2 - s_p (Eq 11)", False, True),
    EvidenceKind("speed", "independent measurement of the impact speed", "m/s", "v_c0",
                 False, False),
)})
"""The evidence :func:`reconstruct` takes, by name, in this order (:class:`EvidenceKind`).
Distances are measured from the estimated point of impact along the direction of travel."""

EVIDENCE_NAMES = tuple(EVIDENCE)
"""The names of the evidence items: ``("throw", "ground_contact", "vehicle_rest",
"rest_gap", "speed")`` -- the keywords of :func:`reconstruct` and the names a case file or an
Excel evidence range uses."""

ESS_MIN = 1000
"""Smallest effective sample size :func:`reconstruct` answers with: below it the percentiles
rest on too few draws, and the call is refused (raise ``n``)."""

CONFLICT_LEVEL = 0.999
"""An item conflicts with the others when its value lies outside the central 99.9 % of its
posterior predictive distribution given the other items (and the prior)."""

PILE_UP_RATIO = 0.05
"""The posterior piles against a bound of its prior (or of the model's domain) when its
density at the bound is at least 5 % of its largest density (for a normal-shaped posterior, a
bound closer than 2.45 sd) and at least 1.5 times the prior's density there (the evidence
pushes it against the bound): there the bound, not the evidence, decides the posterior."""

DEFENSIVE_SHARE = 0.05
"""Share of the final draws taken from the prior (the defensive component)."""

T_DF = 5
"""Degrees of freedom of the multivariate t proposals."""

_PILOT_MAX = 20_000
_WIDEN = 1.3  # the tempering's proposals: the fitted covariance widened
_BROAD = 5.0  # the pilots at the posterior
_BROAD_PASSES = 2
_WIDENINGS = (1.0, 1.5, 2.2, 3.3, 5.0)  # the final candidates
_COVER_SHARE = 0.3  # final draws from the broad t of the chosen one's moments
_LOG_CV = 0.2  # a positive quantity this narrow (sd / mean) enters as its logarithm
_PILOT_MIN = 4_000
_TEMPER_KEEP = 0.2  # each tempering step keeps this share of the pilot effective
_MAX_STAGES = 60
_SPEED_COORDINATES = 0.9  # share of the throw coordinates' ESS worth the inverse's cost
_ANCHOR_GOOD = 0.8  # an anchor sample this effective needs no fitted proposal
_STUCK_MAX = 4  # refits at one power that fail to keep the pilot effective
_LOO_N = 3_000
_JOINT_NODES = 100_000  # quantile nodes of the share of the prior outside the joint domain
_SUMMARY_N = 100_000
_CHUNK = 65_536
_LOG_2PI = math.log(2.0 * math.pi)
_U_MIN = 2.0**-53
_U_MAX = 1.0 - 2.0**-53

A_2_DOMAIN = Domain("a_2", "ratio", 0.0, math.inf, True, True,
                    "a finite braking deceleration > 0 g")
"""Valid range of the braking deceleration a_2 of Eq 11 (in g)."""
S_1_DOMAIN = Domain("s_1", "length", 0.0, math.inf, False, True,
                    "a finite distance >= 0 m", "m")
"""Valid range of the travel s_1 at constant speed before braking, Eq 11."""
DELTA_DOMAIN = Domain("delta", "length", -math.inf, math.inf, True, True,
                      "a finite offset in m", "m")
SPEED_DOMAIN = Domain("v_c0", "speed", 0.0, V_MAX, True, False,
                      f"a finite speed > 0 and <= {V_MAX:g} m/s", "m/s")
"""The speed prior's domain: the core's speeds (0 excluded: no collision, and Eq 11 divides
by the speed)."""

_OTHER_KEYWORDS = ("impact_point_sd", "impact_point_range", "speed_prior", "a_2", "s_1",
                   "collision", *MODEL_PARAMETERS, "n", "seed", "percentiles")
RECONSTRUCT_KEYWORDS = (*EVIDENCE_NAMES, *_OTHER_KEYWORDS)
"""Every keyword :func:`reconstruct` takes (for layers that read a case from a file)."""


# -- the pieces of a result -------------------------------------------------------------


@dataclass(frozen=True)
class ParameterPosterior:
    """The posterior of one uncertain quantity beside its prior.

    Attributes
    ----------
    name : str
        ``"v_c0"``, a model parameter, ``"a_2"``, ``"s_1"`` or ``"delta"`` (the true point
        of impact minus the estimated one, m, positive in the direction of travel).
    prior : str
        The prior as text (``"N(0.8, 0.2)"``, ``"U(1, 60)"``).
    mean, sd : float
        Posterior mean and standard deviation, in the quantity's core unit.
    low, median, high : float
        At the smallest requested percentile, the 50th and the largest.
    """

    name: str
    prior: str
    mean: float
    sd: float
    low: float
    median: float
    high: float


@dataclass(frozen=True)
class EvidenceCheck:
    """The posterior-predictive check of one evidence item given the other items.

    Attributes
    ----------
    item : str
        The evidence item (:data:`EVIDENCE_NAMES`).
    value, sd : float
        The item as given.
    probability : float
        P(a new measurement <= value | the other items), from the exact normal mixture
        over the weighted sample; NaN where the check could not be made (``method``).
    low, high : float
        The central :data:`CONFLICT_LEVEL` interval of that predictive distribution.
    conflict : bool
        The value lies outside that interval.
    method : str
        ``"reweighted"``: the weights of the full posterior divided by the item's likelihood
        (valid where that leave-one-out ratio has Pareto k <= 0.7 and an effective sample of
        at least :data:`ESS_MIN`); ``"refit"``: a reconstruction without the item (where the
        item dominates the posterior, as a lone throw does); ``"unavailable"``: neither was
        reliable.
    """

    item: str
    value: float
    sd: float
    probability: float
    low: float
    high: float
    conflict: bool
    method: str


@dataclass(frozen=True)
class Conflict:
    """One reason not to take the posterior at face value.

    Attributes
    ----------
    kind : str
        ``"evidence"``: an item contradicts the others (see :class:`EvidenceCheck`);
        ``"prior_bound"``: the posterior piles against a bound of a prior or of the model's
        domain (:data:`PILE_UP_RATIO`), so that the bound, not the evidence, decides there;
        ``"refused"``: the inverse refused draws that carry posterior weight;
        ``"unchecked"``: the item could not be checked against the others (its check's
        ``method`` is ``"unavailable"``).
    name : str
        The evidence item, or the quantity whose bound it is (``"v_c0"`` for the speed
        prior, ``"delta"`` for the impact point).
    message : str
        The finding in one sentence.
    """

    kind: str
    name: str
    message: str


@dataclass(frozen=True)
class Posterior:
    """The posterior of the impact speed given the evidence of a case (speeds in m/s).

    Returned by :func:`reconstruct`.

    Attributes
    ----------
    low, median, high : float
        The speed at the smallest requested percentile, the 50th and the largest, [m/s].
    percentiles : tuple of float
        The requested percentiles; ``speed_percentiles`` holds the speed at each.
    speed_percentiles : tuple of float
        [m/s].
    mean, sd : float
        Posterior mean and standard deviation of the speed, [m/s].
    ess : float
        Effective sample size (Kish) of the weighted sample, >= :data:`ESS_MIN`.
    pareto_k : float
        Pareto shape k of the largest weights (:func:`pareto_khat`); below 0.5 the weights
        are as reliable as their ESS says, 0.5-0.7 still usable.
    n : int
        Number of draws.
    seed : int
        The seed: pass it again to reproduce the sample exactly.
    speeds, weights : ndarray
        The weighted sample: n speeds [m/s] and their weights (summing to 1).
    draws : Mapping of str to ndarray
        The draws of every uncertain parameter and of ``"delta"``, paired with ``speeds``.
    parameters : Mapping of str to ParameterPosterior
        The posterior of the speed (``"v_c0"``), of every uncertain parameter and of delta.
    impact_point : ParameterPosterior or None
        The posterior of delta, where the true point of impact was relative to the
        estimated one (None where delta is fixed at 0).
    checks : Mapping of str to EvidenceCheck
        Each item's check against the others.
    conflicts : tuple of Conflict
        Every finding that limits the answer; empty when there is none.
    evidence : Mapping of str to (float, float)
        The items as given, (value, sd).
    priors : Mapping of str to str
        The prior of every uncertain quantity, as text.
    refused : int
        Draws the model or its inverse refused, and parameter draws outside the model's
        joint domain (m_p > m_c, f_p <= tan|phi|: no valid case), each of weight 0 (see
        ``conflicts``).
    method : str
        The final proposal, in words.
    outside_domain : float
        The probability of the stated priors' product outside the model's joint domain
        (m_p > m_c or f_p <= tan|phi|), by quadrature: what restricting the prior to the
        domain removes, at most 0.1 % (more is refused). The final draws that fall there
        are counted in ``refused``.
    """

    low: float
    median: float
    high: float
    percentiles: tuple[float, ...]
    speed_percentiles: tuple[float, ...]
    mean: float
    sd: float
    ess: float
    pareto_k: float
    n: int
    seed: int
    speeds: np.ndarray
    weights: np.ndarray
    draws: Mapping[str, np.ndarray]
    parameters: Mapping[str, ParameterPosterior]
    impact_point: ParameterPosterior | None
    checks: Mapping[str, EvidenceCheck]
    conflicts: tuple[Conflict, ...]
    evidence: Mapping[str, tuple[float, float]]
    priors: Mapping[str, str]
    refused: int
    method: str
    outside_domain: float = 0.0

    def percentile(self, p) -> float:
        """The posterior speed at percentile ``p`` (0 <= p <= 100), [m/s].

        Weighted percentiles interpolate linearly between the sorted draws placed at the
        midpoints of their cumulative weights (with equal weights, Hazen's rule).

        Raises
        ------
        DomainError
            For ``p`` outside [0, 100] (``.parameter`` ``"percentiles"``).
        """
        (q,) = _check_percentiles((p,))
        return float(_weighted_quantiles(self.speeds, self.weights, [q / 100.0])[0])


# -- priors -------------------------------------------------------------------------------


class _Coordinate:
    """One uncertain quantity: its prior (restricted to its domain) as the sampler needs it:
    draws by inverse CDF, the normalised log density, the support."""

    def __init__(self, name: str, given, domain: Domain, text: str | None = None):
        _check_distribution(name, given, domain)
        dist = _as_sampled(name, given, domain)
        self.name = name
        self.text = text or str(given)
        self.domain = domain
        self.dist = dist
        if isinstance(dist, Uniform):
            self.low, self.high = dist.low, dist.high
            self.scale = (dist.high - dist.low) / math.sqrt(12.0)
            self._log_c = -math.log(dist.high - dist.low)
        else:
            low = getattr(dist, "low", -math.inf)
            high = getattr(dist, "high", math.inf)
            self.low, self.high = max(low, domain.low), min(high, domain.high)
            self.scale = dist.sd
            a, b = (self.low - dist.mean) / dist.sd, (self.high - dist.mean) / dist.sd
            mass = ndtr(-a) - ndtr(-b) if a > 0 else ndtr(b) - ndtr(a)
            self._log_c = -math.log(dist.sd) - 0.5 * _LOG_2PI - math.log(mass)
        self.low_open = domain.low_open and self.low == domain.low
        self.high_open = domain.high_open and self.high == domain.high
        # a quantity bounded away from 0 by its domain (drag factor, masses, speed ratio,
        # braking, speed) may enter the proposal as its logarithm: the model's products and
        # powers of it become sums there (the fit chooses, by the skewness of each)
        self.log = domain.low == 0.0 and domain.low_open

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        x = self.dist.ppf(np.clip(rng.random(n), _U_MIN, _U_MAX))
        return self._inside(x)

    def _inside(self, x):
        low = np.nextafter(self.low, math.inf) if self.low_open else self.low
        high = np.nextafter(self.high, -math.inf) if self.high_open else self.high
        return np.clip(x, low, high)

    def logpdf(self, x: np.ndarray) -> np.ndarray:
        return self.add_logpdf(x, np.zeros(np.shape(x)))

    def cdf(self, x) -> np.ndarray:
        """The prior's distribution function at ``x`` (restricted to its support)."""
        x = np.asarray(x, float)
        if isinstance(self.dist, Uniform):
            return np.clip((x - self.low) / (self.high - self.low), 0.0, 1.0)
        mean, sd = self.dist.mean, self.dist.sd
        a, b = ndtr((self.low - mean) / sd), ndtr((self.high - mean) / sd)
        return np.clip((ndtr((x - mean) / sd) - a) / (b - a), 0.0, 1.0)

    def midpoints(self, m: int) -> np.ndarray:
        """The prior's quantiles at (i + 1/2)/m, i < m: nodes of a midpoint rule in
        probability (an expectation over the prior as their mean, to 1/m of the integrand's
        variation)."""
        return self._inside(self.dist.ppf((np.arange(m) + 0.5) / m))

    def add_logpdf(self, x: np.ndarray, out: np.ndarray, scratch=None) -> np.ndarray:
        """``out`` plus the log density at ``x`` (-inf outside the support), in place;
        ``scratch``: a float and two bool arrays of x's size to work in."""
        if scratch is None:
            shape = np.shape(x)
            scratch = np.empty(shape), np.empty(shape, bool), np.empty(shape, bool)
        t, inside, below = scratch
        if isinstance(self.dist, Uniform):
            out += self._log_c
        else:
            np.subtract(x, self.dist.mean, out=t)
            t /= self.dist.sd
            t *= t
            t *= 0.5  # z^2 / 2 (the halving is exact)
            np.subtract(self._log_c, t, out=t)
            out += t
        with np.errstate(invalid="ignore"):
            (np.greater if self.low_open else np.greater_equal)(x, self.low, out=inside)
            (np.less if self.high_open else np.less_equal)(x, self.high, out=below)
        inside &= below
        np.logical_not(inside, out=inside)  # outside, NaN included
        np.copyto(out, -np.inf, where=inside)
        return out


def _fixed_or_coordinate(name: str, value, domain: Domain):
    """A fixed number (checked against ``domain``) or a :class:`_Coordinate`; a degenerate
    distribution (sd 0, low == high) is its fixed value."""
    if isinstance(value, str):
        raise FormError(f"{name}: give a number or a distribution object, not text {value!r} "
                        "(parse_distribution reads text)", parameter=name, value=value,
                        valid="a number or a distribution")
    if _is_distribution(value):
        degenerate = (value.low == value.high) if isinstance(value, Uniform) else value.sd == 0
        if not degenerate:
            return _Coordinate(name, value, domain)
        value = value.nominal
    x = float(as_real(name, value)) if np.ndim(value) == 0 else None
    if x is None or not domain.contains_scalar(x):
        raise DomainError(f"{name} must be {domain.must} (got {value!r})", parameter=name,
                          value=value, valid=domain.text)
    return x


# -- the evidence as given ----------------------------------------------------------------


def _check_item(name: str, item) -> tuple[float, float]:
    """One evidence item as ``(value, sd)``: two finite real numbers, sd > 0."""
    kind = EVIDENCE[name]
    if isinstance(item, str | bytes) or not isinstance(item, Sequence) or len(item) != 2:
        raise FormError(f"{name} must be a pair (value, sd) of numbers (got {item!r})",
                        parameter=name, value=item, valid="(value, sd)")
    value, sd = (float(as_real(name, x)) if np.ndim(x) == 0 else None for x in item)
    if value is None or sd is None:
        raise FormError(f"{name} must be a pair (value, sd) of numbers (got {item!r})",
                        parameter=name, value=item, valid="(value, sd)")
    if not math.isfinite(value) or (name == "speed" and not 0 <= value <= V_MAX):
        valid = f"0 <= speed <= {V_MAX:g} m/s" if name == "speed" else "a finite distance"
        raise DomainError(f"{name}: the value must be {valid} (got {value!r})",
                          parameter=name, value=value, valid=valid)
    if not (math.isfinite(sd) and sd > 0):
        raise DomainError(f"{name}: the sd must be a finite number > 0 {kind.unit} (got "
                          f"{sd!r}); a measurement without error is not evidence a posterior "
                          "can weigh", parameter=name, value=sd, valid="sd > 0")
    return value, sd


def reconstruct_from(evidence, /, **keywords) -> Posterior:
    """:func:`reconstruct` from a plain mapping of evidence items, as a case file gives them.

    Parameters
    ----------
    evidence : Mapping or sequence
        ``{name: (value, sd)}`` or ``{name: {"value": v, "sd": s}}`` (a case file's table),
        or rows ``(name, value, sd)`` (a spreadsheet range); names from
        :data:`EVIDENCE_NAMES`.
    **keywords
        Any other keyword of :func:`reconstruct` (:data:`RECONSTRUCT_KEYWORDS`).

    Returns
    -------
    Posterior

    Raises
    ------
    FormError
        For an unknown evidence name or keyword (``.parameter`` ``"evidence"`` or the
        keyword, ``.value`` the name), a name given twice, or an item that is not a value and
        an sd (``.parameter`` the item).
    DomainError
        As :func:`reconstruct`, naming the item or keyword.

    Examples
    --------
    >>> from pedthrow import reconstruct_from
    >>> p = reconstruct_from({"throw": {"value": 18.0, "sd": 0.3}}, f_p=0.74, n=20_000, seed=1)
    >>> round(p.median, 2)
    15.1

    A misspelt name is refused, naming it:

    >>> from pedthrow import DomainError
    >>> try:
    ...     reconstruct_from([("thorw", 18.0, 0.3)])
    ... except DomainError as error:
    ...     print(error.parameter, error.value)
    evidence thorw
    """
    items = {}
    if isinstance(evidence, Mapping):
        rows = [(name, item) for name, item in evidence.items()]
    elif isinstance(evidence, Sequence) and not isinstance(evidence, str | bytes):
        rows = []
        for row in evidence:
            if isinstance(row, str | bytes) or not isinstance(row, Sequence) or len(row) != 3:
                raise FormError(f"an evidence row must be (name, value, sd) (got {row!r})",
                                parameter="evidence", value=row, valid="(name, value, sd)")
            rows.append((row[0], tuple(row[1:])))
    else:
        raise FormError("evidence must be a mapping {name: (value, sd)} or rows "
                        f"(name, value, sd) (got {type(evidence).__name__})",
                        parameter="evidence", valid="a mapping or rows")
    for name, item in rows:
        if name not in EVIDENCE:
            raise FormError(f"{name!r} is not an evidence item: use one of "
                            f"{', '.join(EVIDENCE_NAMES)}", parameter="evidence", value=name,
                            valid=", ".join(EVIDENCE_NAMES))
        if name in items:
            raise FormError(f"{name} is given twice", parameter=name, value=name,
                            valid="each evidence item once")
        if isinstance(item, Mapping):
            extra = sorted(set(item) - {"value", "sd"})
            if extra or not {"value", "sd"} <= set(item):
                raise FormError(f"{name} must have exactly the keys value and sd (got "
                                f"{', '.join(map(str, item))})", parameter=name,
                                value=extra[0] if extra else None, valid="value, sd")
            item = (item["value"], item["sd"])
        items[name] = item
    for key in keywords:
        if key not in _OTHER_KEYWORDS:
            raise FormError(f"{key!r} is not a keyword of reconstruct: use one of "
                            f"{', '.join(_OTHER_KEYWORDS)}", parameter=key, value=key,
                            valid=", ".join(_OTHER_KEYWORDS))
    return reconstruct(**items, **keywords)


# -- the model: prior and likelihood over a block of draws ---------------------------------


class _Model:
    """The posterior's ingredients: the coordinates (column 0 is v_c0), the fixed values,
    the items. ``lik`` names the items in the likelihood; every item is predicted (the
    leave-one-out checks need the left-out one)."""

    def __init__(self, collision, fixed, coords, items, vehicle_fixed, lik=None):
        self.collision = collision
        self.fixed = fixed  # model parameters: fixed values (None for the preset)
        self.vehicle_fixed = vehicle_fixed  # a_2, s_1 fixed values
        self.coords = coords
        self.column = {c.name: j for j, c in enumerate(coords)}
        self.items = items  # name -> (value, sd), in the order of EVIDENCE_NAMES
        self.item_index = {name: k for k, name in enumerate(items)}
        self.lik = tuple(items) if lik is None else tuple(lik)
        self.anchor = next((a for a in ("throw", "speed") if a in self.lik), None)
        if self.anchor is None and self.lik == ("rest_gap",) and "a_2" in self.column:
            self.anchor = "rest_gap"  # solved for the braking (:class:`_GapAnchor`)
        self.tempered = tuple(i for i in self.lik if i != self.anchor)
        self.vehicle = any(EVIDENCE[i].vehicle for i in items)
        # the joint rules of the model's domain (GRADE_RULE, MASS_RATIO_RULE): the prior's
        # support, tested where a rule's parameters are uncertain (fixed values: once)
        self.grade = "f_p" in self.column or "phi" in self.column
        self.masses = "m_c" in self.column or "m_p" in self.column
        # the speed determined by the throw: only angle, grade, height and friction matter
        self.monotone_random = any(p in self.column for p in ("theta", "phi", "h", "mu", "f_p"))

    def without(self, item):
        return _Model(self.collision, self.fixed, self.coords, self.items, self.vehicle_fixed,
                      [i for i in self.lik if i != item])

    @property
    def dim(self) -> int:
        return len(self.coords)

    def params(self, X) -> dict:
        """The model parameters of the rows ``X`` (columns, or the fixed values)."""
        p = dict(self.fixed)
        for name in MODEL_PARAMETERS:
            if name in self.column:
                p[name] = X[:, self.column[name]]
        return p

    def value(self, X, name):
        j = self.column.get(name)
        if j is not None:
            return X[:, j]
        if name == "delta":
            return 0.0
        return self.vehicle_fixed[name]

    def log_prior(self, X, start: int = 0, count: bool = False, skip: int | None = None):
        """Sum of the coordinates' log densities from column ``start`` on, -inf outside the
        prior's support: each coordinate's own, and the model's joint domain (the grade
        rule of f_p and phi, the mass rule of m_c and m_p). With ``count``, ``(lp,
        outside)``: also the number of rows outside the joint domain (parameter draws that
        are no valid case: refused)."""
        m = X.shape[0]
        lp = np.zeros(m)
        scratch = np.empty(m), np.empty(m, bool), np.empty(m, bool)
        for j in range(start, self.dim):
            if j != skip:
                self.coords[j].add_logpdf(X[:, j], lp, scratch)
        outside = 0
        if self.grade or self.masses:
            bad = np.broadcast_to(self.outside_joint(X), lp.shape)
            if count:
                outside = int(np.count_nonzero(bad))
            np.copyto(lp, -np.inf, where=bad)
        return (lp, outside) if count else lp

    def outside_joint(self, X, rules: bool = False):
        """Rows of ``X`` outside the model's joint domain: f_p <= tan|phi|
        (:data:`~pedthrow.domain.GRADE_RULE`) or m_p > m_c
        (:data:`~pedthrow.domain.MASS_RATIO_RULE`), fixed values and presets where a
        parameter is not a coordinate. Only the rules with an uncertain parameter are
        tested, except with ``rules``: then both, returned separately, ``(grade,
        masses)``."""
        p = self.params(X)
        preset = resolve_parameters(self.collision)

        def get(name):
            x = p[name] if p[name] is not None else preset[name]
            return np.asarray(x, float)

        grade = masses = False
        with np.errstate(invalid="ignore"):
            if self.grade or rules:
                grade = ~np.asarray(rests_on_grade(get("f_p"), get("phi")), bool)
            if self.masses or rules:
                masses = ~np.asarray(mass_ratio_ok(get("m_c"), get("m_p")), bool)
        return (grade, masses) if rules else grade | masses

    def evaluate(self, X, slope: bool):
        """The prediction of every item (rows x items) at the draws ``X``, all inside the
        prior's support, and with ``slope`` the log of |ds_p/dv_c0| and the model's throw
        s_p; ``refused`` where the model gives no finite prediction (an overflow: a
        refusal, counted by the caller, never a value)."""
        m = X.shape[0]
        pred = np.empty((m, len(self.items)), order="F")  # an item's column contiguous
        v = X[:, 0]
        p = self.params(X)
        parts = ("s_p", "x_L", "R") if "ground_contact" in self.item_index else (
            ("s_p", "x_L") if self.vehicle else ("s_p",))
        c = _forward(v, p, self.collision, derivative=slope, parts=parts)
        delta = self.value(X, "delta")
        k = self.item_index
        if "throw" in k:
            np.add(c["s_p"], delta, out=pred[:, k["throw"]])
        if "ground_contact" in k:
            pred[:, k["ground_contact"]] = c["x_L"] + c["R"] + delta
        if self.vehicle:
            rest = _vehicle_travel(v, p, self.value(X, "s_1"), self.value(X, "a_2"),
                                   c["x_L"], self.collision)
            if "vehicle_rest" in k:
                np.add(rest, delta, out=pred[:, k["vehicle_rest"]])
            if "rest_gap" in k:
                np.subtract(rest, c["s_p"], out=pred[:, k["rest_gap"]])
        if "speed" in k:
            pred[:, k["speed"]] = v
        refused = ~np.isfinite(pred[:, 0])
        for j in range(1, pred.shape[1]):
            refused |= ~np.isfinite(pred[:, j])
        logslope = None
        if slope:
            with np.errstate(divide="ignore"):
                logslope = np.log(np.abs(c["slope"]))
            refused |= ~np.isfinite(logslope)
        return pred, logslope, c["s_p"], refused

    def loglik(self, pred, names) -> np.ndarray:
        """Sum of the normal log likelihoods of the items ``names`` at the predictions."""
        out = np.zeros(pred.shape[0])
        r = np.empty_like(out)
        term = np.empty_like(out)
        for name in names:
            y, sd = self.items[name]
            # -0.5 r^2 - log(sd) - log(2 pi)/2, r = (y - prediction)/sd, in place
            np.subtract(y, pred[:, self.item_index[name]], out=r)
            r /= sd
            np.multiply(r, -0.5, out=term)
            term *= r
            term -= math.log(sd)
            term -= 0.5 * _LOG_2PI
            out += term
        out[np.isnan(out)] = -np.inf
        return out

    # -- the throw coordinate ----------------------------------------------------------
    def speeds_of(self, tau, Z, lp_eta):
        """v_c0 for the throws ``tau`` and the parameters of rows ``Z`` (columns 1...):
        ``(v, refused)``, v NaN where there is none. ``refused`` where the inverse refused a
        throw the model reaches at some speed in [0, 150] m/s (parameters for which one
        throw fits several speeds, or any other refusal of the inverse); a throw outside
        that reach has no speed and is no refusal."""
        m = tau.size
        v = np.full(m, np.nan)
        refused = np.zeros(m, bool)
        inside = np.isfinite(lp_eta) & np.isfinite(tau)
        if inside.all():
            idx = slice(None)
            p, t = self.params(Z), tau
        else:
            idx = np.flatnonzero(inside)
            if not idx.size:
                return v, refused
            p = _rows(self.params(Z), idx)
            t = tau[idx]
        size = t.size
        if self.monotone_random:
            q = resolve_parameters(self.collision, **p)
            determined = np.broadcast_to(
                throw_determines_speed(q["theta"], q["phi"], q["h"], q["mu"], q["f_p"]),
                (size,))
        else:
            determined = np.ones(size, bool)
        if determined.all():
            rows = np.arange(size)
            got = np.asarray(vehicle_speed(t, collision=self.collision, errors="nan", **p),
                             float).reshape(-1)
        else:
            rows = np.flatnonzero(determined)
            got = np.asarray(vehicle_speed(t[rows], collision=self.collision, errors="nan",
                                           **_rows(p, rows)), float).reshape(-1)
        solved = np.full(size, np.nan)
        solved[rows] = got
        v[idx] = solved
        # where the inverse gave no speed: outside the model's reach, or refused
        unsolved = np.flatnonzero(~determined)
        lost = rows[~np.isfinite(got)]
        if lost.size:
            sub = _rows(p, lost)
            lo = throw_distance(0.0, collision=self.collision, errors="nan", **sub)
            hi = throw_distance(V_MAX, collision=self.collision, errors="nan", **sub)
            with np.errstate(invalid="ignore"):
                reach = ~((t[lost] < lo) | (t[lost] > hi))
            unsolved = np.concatenate([unsolved, lost[reach]])
        if unsolved.size:
            flags = np.zeros(size, bool)
            flags[unsolved] = True
            refused[idx] = flags
        return v, refused


def _rows(p: dict, rows) -> dict:
    return {n: (x[rows] if np.ndim(x) else x) for n, x in p.items()}


def _forward(v, p: dict, collision: str, derivative: bool = True,
             parts=("s_p", "x_L", "R")) -> dict:
    """Eqs 1-10 and, with ``derivative``, ds_p/dv_c0 (``"slope"``) at speeds ``v`` and
    parameters ``p`` inside the model's domain (the priors are restricted to it; fixed
    values are checked once by the public :func:`pedthrow.throw_distance`): the kernel's
    one pass block by block, as :func:`pedthrow._kernel.forward` runs it (the same
    arithmetic, bit for bit), with its analytic derivative (the one the inverse's Newton
    steps use), keeping only the intermediates ``parts`` (copying every intermediate of a
    large sample costs as much as the equations). Non-finite values (an overflow) are
    refusals."""
    q = resolve_parameters(collision, **p)
    blocks = _kernel.Blocks(np.shape(v), v=v, **q)
    out = {name: np.empty(blocks.size) for name in parts}
    slope = np.empty(blocks.size) if derivative else None
    shared = None
    if blocks.shared(*_kernel.MODEL_PARAMETERS):
        shared = _kernel.constants({n: blocks.flat[n] for n in _kernel.MODEL_PARAMETERS},
                                   _kernel.SCALAR)
    with _kernel.workspace() as ws, np.errstate(all="ignore"):
        for where, b in blocks:
            w = ws.view(where.stop - where.start)
            c = shared or _kernel.constants(b, _kernel.NUMPY, w)
            result = _kernel.evaluate(b["v"], c, _kernel.NUMPY, w, components=True,
                                      derivative=derivative)
            if derivative:
                result, slope[where] = result
            for name in parts:
                out[name][where] = result[name]
    out["slope"] = slope
    return out


_PLAIN = (2.0**-100, 2.0**100)  # magnitudes Eq 11's few operations keep in the normal range


def _vehicle_travel(v, p: dict, s_1, a_2, x_L, collision: str) -> np.ndarray:
    """s_0 + s_1 + s_2 of Eq 11, the vehicle's travel from the impact to rest, at the draws
    ``v`` (speeds), ``p`` (model parameters), ``s_1``, ``a_2`` and the kernel's ``x_L`` at
    v, all inside their domains.

    The arithmetic of :func:`pedthrow.vehicle_motion`, operation for operation, without its
    per-call validation (the draws are inside the priors' supports, which lie inside the
    domains; fixed values were checked once): where every input is 0 or of a magnitude
    between 2**-100 and 2**100, vehicle_motion itself computes in plain floating point, and
    the result here is bit for bit its result. The rows outside that, or against
    :data:`pedthrow.domain.MASS_RATIO_RULE` (the one joint rule of Eq 11's inputs no prior
    restricts), go through vehicle_motion (its scaled arithmetic, its refusals: NaN)."""
    q = resolve_parameters(collision, **p)
    m_c, m_p, g = q["m_c"], q["m_p"], q["g"]
    with np.errstate(all="ignore"):
        v1 = 1.0 / (m_p / m_c + 1.0) * v  # v'_c0, Eq 3, as vehicle_motion forms it
        t_0 = x_L / (v1 / 2.0)
        rest = v * t_0  # s_0
        rest += s_1
        rest += v1 * v1 / (2.0 * a_2 * g)  # s_2
    other = ~np.asarray(mass_ratio_ok(np.asarray(m_c, float), np.asarray(m_p, float)), bool)
    for x in (v, s_1, a_2, g, m_c, m_p, x_L):  # vehicle_motion's inputs (s_p = 0)
        x = np.asarray(x, float)
        if x.min() < _PLAIN[0]:
            other = other | ((x < _PLAIN[0]) & (x != 0))
        if x.max() > _PLAIN[1]:
            other = other | (x > _PLAIN[1])
    if np.any(other):
        other = np.broadcast_to(other, rest.shape)
        rows = np.flatnonzero(other)
        sub = {name: (x[rows] if np.ndim(x) else x) for name, x in p.items()}
        mo = vehicle_motion(v[rows], s_1=s_1[rows] if np.ndim(s_1) else s_1,
                            a_2=a_2[rows] if np.ndim(a_2) else a_2, s_p=0.0,
                            collision=collision, errors="nan", **sub)
        rest[rows] = mo.s_0 + mo.s_1 + mo.s_2
    return rest


# -- proposals ----------------------------------------------------------------------------


def _lower_times(L: np.ndarray, E: np.ndarray, out=None) -> np.ndarray:
    """L @ E for a lower-triangular d x d matrix L and a d x m block E, by rows (d is a
    dozen at most: a few vector operations, and no threaded BLAS call, which costs more
    than the arithmetic on a loaded machine), into ``out`` when given."""
    out = np.empty_like(E) if out is None else out
    scratch = np.empty_like(E[0])
    for j in range(L.shape[0]):
        row = out[j]
        np.multiply(E[0], L[j, 0], out=row)
        for k in range(1, j + 1):
            row += np.multiply(E[k], L[j, k], out=scratch)
    return out


class _Shape:
    """The fitted shape of the multivariate t proposals of one set of moments, before
    widening: location, the Cholesky factor of the shape matrix (the fitted covariance times
    (T_DF - 2)/T_DF) and its inverse, in the proposal coordinates u. The t's widened from
    one shape (:class:`_StudentT`) differ only by a factor of the shape matrix, so that the
    squared Mahalanobis distance of a draw in this shape's metric gives every one of their
    densities at once."""

    def __init__(self, mean: np.ndarray, cov: np.ndarray, logs: np.ndarray, tau: bool):
        self.mean = mean
        self.logs = logs  # the coordinates the t holds as logarithms
        self.tau = tau  # coordinate 0 is the throw tau (else the speed)
        shape = cov * ((T_DF - 2) / T_DF)
        scale = np.sqrt(np.maximum(np.diag(shape), 0.0))
        scale[scale == 0] = 1.0
        corr = shape / scale[:, None] / scale[None, :]
        w, V = np.linalg.eigh((corr + corr.T) / 2)
        w = np.maximum(w, 1e-10 * max(w.max(), 1e-300))
        corr = (V * w) @ V.T
        self.chol = np.linalg.cholesky(corr) * scale[:, None]
        self.inv_chol = np.linalg.inv(self.chol)
        self.log_det = float(np.log(np.abs(np.diag(self.chol))).sum())

    def distance(self, U) -> np.ndarray:
        """Squared Mahalanobis distance of the d x m block ``U`` (unwidened)."""
        Y = _lower_times(self.inv_chol, U - self.mean[:, None])
        return np.einsum("ij,ij->j", Y, Y)


class _StudentT:
    """Multivariate t with ``T_DF`` degrees of freedom in the proposal coordinates u: a
    :class:`_Shape` whose covariance is widened ``widen`` times (default ``_WIDEN``: a
    pilot's weighted sample understates the spread of its target, and a proposal wider than
    its target costs little, a narrower one much)."""

    kind = "t"

    def __init__(self, shape: _Shape, widen: float | None = None):
        d = shape.mean.size
        self.shape = shape
        self.mean = shape.mean
        self.logs = shape.logs
        self.tau = shape.tau
        self.widen = _WIDEN if widen is None else widen
        self.chol = shape.chol * math.sqrt(self.widen)
        self.log_norm = (gammaln((T_DF + d) / 2) - gammaln(T_DF / 2)
                         - d / 2 * math.log(T_DF * math.pi)
                         - shape.log_det - d / 2 * math.log(self.widen))

    def draw(self, rng, m, buffers=None):
        """m draws as a d x m block of u, and their squared Mahalanobis distances in the
        shape's metric: u = mean + sqrt(widen) L z / sqrt(c / T_DF), z standard normal, c
        chi-square, so the distance is widen |z|^2 / (c / T_DF), known without inverting L.
        ``buffers``: a :class:`_Buffers` to draw into (reused from chunk to chunk)."""
        d = self.mean.size
        if buffers is None:
            Z, c, E = rng.standard_normal((d, m)), rng.chisquare(T_DF, m), None
        else:
            Z = rng.standard_normal(out=buffers.get("z", (d, m)))
            # chisquare(T_DF) is 2 standard_gamma(T_DF / 2): the same draws, into a buffer
            c = rng.standard_gamma(T_DF / 2, out=buffers.get("c", (m,)))
            c *= 2.0
            E = buffers.get("u", (d, m))
        c /= T_DF
        q = np.einsum("ij,ij->j", Z, Z)
        q /= c
        q *= self.widen
        E = _lower_times(self.chol, Z, E)
        E /= np.sqrt(c, out=c)
        E += self.mean[:, None]
        return E, q

    def logpdf_at(self, q) -> np.ndarray:
        """Log density at the squared distances ``q`` in the shape's metric: log_norm -
        (T_DF + d)/2 log(1 + q / (widen T_DF)). (log of 1 + x rather than log1p: its error
        is an ulp of 1, 1e-16 absolute in a log density, and numpy's log is vectorised
        where its log1p is not, ten times slower.)"""
        out = np.multiply(q, 1.0 / (self.widen * T_DF))
        out += 1.0
        np.log(out, out=out)
        out *= -(T_DF + self.mean.size) / 2
        out += self.log_norm
        return out

    def logpdf(self, U) -> np.ndarray:
        """Log density at the d x m block ``U``."""
        return self.logpdf_at(self.shape.distance(U))


class _Buffers:
    """Float buffers reused from chunk to chunk, by name (cut to the size asked for)."""

    def __init__(self):
        self._store = {}

    def get(self, name, shape):
        size = math.prod(shape)
        buf = self._store.get(name)
        if buf is None or buf.size < size:
            buf = self._store[name] = np.empty(size)
        return buf[:size].reshape(shape)


class _Anchor:
    """The parameters and delta from their priors, the anchor item's own error: tau =
    throw - delta - e (throw coordinates), or v_c0 = speed - e."""

    kind = "anchor"

    def __init__(self, model: _Model):
        self.model = model
        self.tau = model.anchor == "throw"
        self.y, self.sd = model.items[model.anchor]
        self.minus_delta = model.anchor == "throw" and "delta" in model.column

    def draw(self, rng, m, out=None):
        """``(first, X)``: the anchor coordinate (tau or v) and the parameters' columns
        (written into ``out`` when given)."""
        X = np.empty((m, self.model.dim), order="F") if out is None else out
        for j in range(1, self.model.dim):
            X[:, j] = self.model.coords[j].draw(rng, m)
        first = self.y - self.sd * rng.standard_normal(m)
        if self.minus_delta:
            first -= X[:, self.model.column["delta"]]
        return first, X

    def log_density(self, first, X, lp_eta):
        centre = self.y - (X[:, self.model.column["delta"]] if self.minus_delta else 0.0)
        r = (first - centre) / self.sd
        return lp_eta - 0.5 * r * r - (math.log(self.sd) + 0.5 * _LOG_2PI)


class _GapAnchor(_Anchor):
    """A rest gap alone, solved for the braking: the speed and every other parameter from
    their priors, the gap's own error e, and a_2 from Eq 11 solved exactly,
    d = s_0 + s_1 + v'_c0^2 / (2 a_2 g) - s_p = gap - e, so a_2 = v'_c0^2 / (2 g (gap - e -
    s_0 - s_1 + s_p)) (no a_2 > 0 where the bracket is not positive: no draw). d falls
    strictly with a_2, so the solution is unique, and the density at (v, parameters, a_2)
    is p(v) p(parameters) N(gap - d; 0, sd) |dd/da_2|, |dd/da_2| = s_2 / a_2 (a
    sub-probability density: the draws without a solution are draws of weight 0). Speed
    coordinates. With ``t``, the speed and the other parameters come from that
    multivariate t (over every coordinate but a_2) instead of their priors, p(v)
    p(parameters) replaced by its density."""

    def __init__(self, model: _Model, t: _StudentT | None = None):
        super().__init__(model)
        self.tau = False
        self.minus_delta = False
        self.j = model.column["a_2"]
        # optionally the speed and the other parameters from a t fitted to a pilot (over
        # every coordinate but a_2) instead of their priors
        self.t = t
        self.others = np.arange(model.dim) != self.j
        self.widen = None if t is None else t.widen

    def _pieces(self, X):
        """s_p, s_0 + s_1 (the travel before braking) and v'_c0^2 / (2 g) at the rows X."""
        model = self.model
        v = X[:, 0]
        p = model.params(X)
        c = _forward(v, p, model.collision, derivative=False, parts=("s_p", "x_L"))
        q = resolve_parameters(model.collision, **p)
        with np.errstate(all="ignore"):
            v1 = 1.0 / (q["m_p"] / q["m_c"] + 1.0) * v  # v'_c0, Eq 3
            before = v * (c["x_L"] / (v1 / 2.0)) + model.value(X, "s_1")  # s_0 + s_1
            kinetic = v1 * v1 / (2.0 * q["g"])  # s_2 a_2
        return c["s_p"], before, kinetic

    def draw(self, rng, m, out=None):
        X = np.empty((m, self.model.dim), order="F") if out is None else out
        if self.t is None:
            for j, c in enumerate(self.model.coords):
                if j != self.j:
                    X[:, j] = c.draw(rng, m)
        else:
            U, _ = self.t.draw(rng, m)
            with np.errstate(over="ignore"):
                for row, j in enumerate(np.flatnonzero(self.others)):
                    X[:, j] = np.exp(U[row]) if self.t.logs[row] else U[row]
        target = self.y - self.sd * rng.standard_normal(m)
        s_p, before, kinetic = self._pieces(X)
        with np.errstate(all="ignore"):
            braking = target - before + s_p  # s_2 = kinetic / a_2
            # no a_2 > 0 solves it: a_2 = 0, outside its domain (weight 0; a number, as
            # the speed of a refused draw is, so that the sample holds no NaN)
            X[:, self.j] = np.where(braking > 0, kinetic / braking, 0.0)
        return X[:, 0].copy(), X

    def log_density(self, first, X, lp_eta):
        model = self.model
        if self.t is None:
            lq = model.log_prior(X, skip=self.j)  # the speed and the others: their priors
        else:
            rest = X[:, self.others]
            U = _to_u(rest, rest[:, 0], self.t.logs)
            bad = ~np.isfinite(U).all(axis=0)
            U[:, bad] = 0.0
            lq = self.t.logpdf(U) + _log_jacobian(U, self.t.logs)
            lq[bad] = -np.inf
        s_p, before, kinetic = self._pieces(X)
        a_2 = X[:, self.j]
        with np.errstate(all="ignore"):
            s_2 = kinetic / a_2
            r = (self.y - (before + s_2 - s_p)) / self.sd
            lq += -0.5 * r * r - (math.log(self.sd) + 0.5 * _LOG_2PI) + np.log(s_2 / a_2)
        lq[~np.isfinite(lq)] = -np.inf
        return lq


def _anchor(model: _Model) -> _Anchor:
    return _GapAnchor(model) if model.anchor == "rest_gap" else _Anchor(model)


class _Prior:
    """Every coordinate from its prior."""

    kind = "prior"
    tau = False

    def __init__(self, model: _Model):
        self.model = model

    def draw(self, rng, m, out=None):
        X = np.empty((m, self.model.dim), order="F") if out is None else out
        for j, c in enumerate(self.model.coords):
            X[:, j] = c.draw(rng, m)
        return X[:, 0].copy(), X


class _Draws(NamedTuple):
    X: np.ndarray  # rows of (v_c0, coordinates...)
    pred: np.ndarray  # rows x items
    log_ratio: np.ndarray  # log prior - log proposal (-inf: weight 0)
    refused: int  # draws the model or its inverse refused
    gap: np.ndarray  # prior draws where the inverse refuses: the fitted part misses them
    s_p: np.ndarray | None = None  # the model's throw (tau) of each draw, kept for pilots
    logslope: np.ndarray | None = None  # log |ds_p/dv_c0| of each draw, kept for pilots
    log_weight: np.ndarray | None = None  # log_ratio + log likelihood, for a final sample


def _to_u(X, first, logs) -> np.ndarray:
    """The draws ``X`` in a t's coordinates as a d x m block: row 0 ``first`` (tau, the
    model's throw, or the speed), then the parameters; the logarithm where ``logs``."""
    U = np.empty((X.shape[1], X.shape[0]))
    U[0] = first
    U[1:] = X[:, 1:].T
    with np.errstate(divide="ignore", invalid="ignore"):
        for j in np.flatnonzero(logs):
            U[j] = np.log(U[j])
    return U


def _log_jacobian(U, logs) -> np.ndarray:
    """log |du/dx| of the logarithmic coordinates at the t's coordinates ``U``: -u."""
    out = np.zeros(U.shape[1])
    for j in np.flatnonzero(logs):
        out -= U[j]
    return out


def _draw(model: _Model, components, counts, rng, keep: bool = False, lik=None) -> _Draws:
    """Draw ``counts[k]`` from each component (a deterministic mixture) and evaluate them:
    the log ratio prior / mixture density of every draw, the prediction of every item, and
    with ``lik`` (item names) the log weight: the log ratio plus their log likelihood,
    summed chunk by chunk while the predictions are in cache."""
    n = int(sum(counts))
    throw_z = any(c.tau for c, k in zip(components, counts, strict=True) if k)
    X = np.empty((n, model.dim), order="F")
    pred = np.empty((n, len(model.items)), order="F")
    log_ratio = np.full(n, -np.inf)
    live = [(math.log(k / n), c) for c, k in zip(components, counts, strict=True) if k]
    refused = 0
    gap = np.zeros(n, bool)
    keep = keep and throw_z
    s_p_all = np.full(n, np.nan) if keep else None
    slope_all = np.full(n, np.nan) if keep else None
    log_weight = None if lik is None else np.full(n, -np.inf)
    buffers = _Buffers()
    at = 0
    for comp, count in zip(components, counts, strict=True):
        for start in range(0, count, _CHUNK):
            m = min(_CHUNK, count - start)
            rows = slice(at, at + m)
            at += m
            own = None  # a t's own draws in speed coordinates: (distances, u)
            Xc = X[rows]  # the chunk's draws are written in place (columns contiguous)
            if comp.kind == "t":
                U, q = comp.draw(rng, m, buffers)
                for j in range(model.dim):
                    if comp.logs[j]:
                        np.exp(U[j], out=Xc[:, j])
                    else:
                        Xc[:, j] = U[j]
                first = U[0] if comp.tau else Xc[:, 0]
                if not comp.tau:
                    own = (q, U)
            else:
                first, _ = comp.draw(rng, m, out=Xc)
            lp_eta, outside = model.log_prior(Xc, start=1, count=True)
            refused += outside  # outside the joint domain: no valid case, weight 0
            if comp.kind != "prior":
                if comp.tau:
                    Xc[:, 0], refused_here = model.speeds_of(first, Xc, lp_eta)
                    refused += int(np.count_nonzero(refused_here))
                elif own is None:  # (a t's speeds are in place already)
                    Xc[:, 0] = first
            logp = model.coords[0].add_logpdf(Xc[:, 0], lp_eta.copy())  # no speed: -inf
            ok = np.flatnonzero(np.isfinite(logp))
            if ok.size < m:
                pred[rows] = np.nan  # rows outside the support: no prediction
                X[rows.start + np.flatnonzero(np.isnan(Xc[:, 0])), 0] = 0.0
                if not ok.size:
                    continue
                Xc = np.take(Xc.T, ok, axis=1).T  # columns kept contiguous
                logp, lp_eta = logp[ok], lp_eta[ok]
                if own is not None:
                    own = (own[0][ok], own[1][:, ok])
            out = rows.start + ok if ok.size < m else rows
            p_c, logslope, s_p, bad = model.evaluate(Xc, slope=throw_z)
            refused += int(np.count_nonzero(bad))
            pred[out] = p_c
            if keep:
                s_p_all[out], slope_all[out] = s_p, logslope
            # the mixture's density at each draw, in x: every component at the draw (the
            # throw coordinate tau = s_p, the model's throw)
            first = s_p if throw_z else Xc[:, 0]
            in_gap = None
            if throw_z and not comp.tau:
                # prior draws the throw-coordinate components cannot reach: the inverse
                # refuses their throw (their density is 0 there)
                _, in_gap = model.speeds_of(first, Xc, lp_eta)
                gap[out] = in_gap
            terms = []
            distances = {}  # the t's of one shape share their distances (one product)
            for log_share, other in live:
                if other.kind == "prior":
                    lq = logp + log_share
                else:
                    at_first = first if other.tau else Xc[:, 0]
                    if other.kind == "t":
                        here = distances.get(id(other.shape))
                        if here is None:
                            if own is not None and other.shape is comp.shape:
                                q, U = own  # the draw's own distance: no product
                            else:
                                U = _to_u(Xc, at_first, other.logs)
                                q = other.shape.distance(U)
                            here = distances[id(other.shape)] = (
                                q, _log_jacobian(U, other.logs))
                        lq = other.logpdf_at(here[0])
                        lq += here[1]
                    else:
                        lq = other.log_density(at_first, Xc, lp_eta)
                    if other.tau:
                        lq += logslope
                        if in_gap is not None:
                            lq[in_gap] = -np.inf
                    lq += log_share
                terms.append(lq)
            with np.errstate(invalid="ignore"):
                ratio = logp - _log_sum_exp(terms)
            ratio[np.isnan(ratio) | bad] = -np.inf
            log_ratio[out] = ratio
            if lik is not None:
                log_weight[out] = ratio + model.loglik(p_c, lik)
    return _Draws(X, pred, log_ratio, refused, gap, s_p_all, slope_all, log_weight)


def _logsumexp(x: np.ndarray) -> float:
    """log(sum(exp(x))) of one array, shifted by its maximum (-inf for no terms or all
    -inf, inf if any is inf): scipy's logsumexp without its checks and conversions, which
    cost more than the sum on a pilot's few thousand draws."""
    top = float(x.max()) if x.size else -math.inf
    if not math.isfinite(top):
        return top
    return math.log(float(np.exp(x - top).sum())) + top


def _log_sum_exp(terms) -> np.ndarray:
    """log(sum_k exp(terms[k])) elementwise over a few arrays (a mixture's log density from
    its components'), shifted by their maximum; -inf where every term is -inf. (Not
    np.logaddexp: it is not vectorised, and costs ten times numpy's exp and log.)"""
    if len(terms) == 1:
        return terms[0]
    top = np.maximum(terms[0], terms[1])
    for t in terms[2:]:
        np.maximum(top, t, out=top)
    total = np.zeros_like(top)
    scratch = np.empty_like(top)
    with np.errstate(invalid="ignore"):  # -inf - -inf where every term is -inf
        for t in terms:
            np.subtract(t, top, out=scratch)
            np.exp(scratch, out=scratch)
            total += scratch
    np.log(total, out=total)
    total += top
    np.copyto(total, top, where=~np.isfinite(top))
    return total


def _fit(model: _Model, d: _Draws, lw: np.ndarray, tau: bool | None = None,
         widen: float | None = None) -> _StudentT:
    """The t of :func:`_moments`, its covariance widened ``widen`` times."""
    return _StudentT(_Shape(*_moments(model, d, lw, tau)), widen)


def _moments(model: _Model, d: _Draws, lw: np.ndarray, tau: bool | None = None):
    """The weighted pilot's mean and covariance in proposal coordinates, ``(mean, cov,
    logs, tau)``: coordinate 0 tau (the model's throw, s_p = the throw's prediction - delta)
    with a throw anchor, else the speed; a positive quantity whose weighted spread is narrow
    (sd/mean <= _LOG_CV) as its logarithm (``logs``); each variance floored at 1e-6 of the
    coordinate's prior scale, squared."""
    w = np.exp(lw - lw.max())
    throw_z = model.anchor == "throw" if tau is None else tau
    first = (d.pred[:, model.item_index["throw"]] - model.value(d.X, "delta") if throw_z
             else d.X[:, 0])
    ok = (w > 0) & np.isfinite(first)
    X, first, w = d.X[ok], first[ok], w[ok] / w[ok].sum()
    eligible = np.array([(j == 0 and not throw_z) or (j > 0 and c.log)
                         for j, c in enumerate(model.coords)])
    U = _to_u(X, first, np.zeros(model.dim, bool))
    logs = np.zeros(model.dim, bool)
    for j in np.flatnonzero(eligible):
        mean = np.einsum("i,i->", w, U[j])
        dx = U[j] - mean
        cv = math.sqrt(max(np.einsum("i,i,i->", w, dx, dx), 0.0)) / abs(mean)
        if cv <= _LOG_CV and (U[j] > 0).all():
            U[j], logs[j] = np.log(U[j]), True
    mean = np.einsum("ij,j->i", U, w)
    dU = U - mean[:, None]
    dim = mean.size
    cov = np.empty((dim, dim))
    for i in range(dim):
        wi = w * dU[i]
        for j in range(i + 1):
            cov[i, j] = cov[j, i] = np.einsum("i,i->", wi, dU[j])
    floor = np.array([1.0 if logs[j] else _prior_scale(model, j, throw_z)
                      for j in range(dim)]) * 1e-6
    cov[np.diag_indices_from(cov)] = np.maximum(np.diag(cov), floor**2)
    return mean, cov, logs, throw_z


def _x_logpdf(model: _Model, comp, d: _Draws, distances=None) -> np.ndarray:
    """The log density of the proposal ``comp`` at the pilot's draws ``d`` (kept
    geometry), in the draws' own coordinates (speed and parameters). ``distances``: a dict
    in which the t's of one shape share their distances (and Jacobian) at the draws."""
    X = d.X
    first = d.s_p if comp.tau else X[:, 0]
    if comp.kind == "t":
        here = None if distances is None else distances.get(id(comp.shape))
        if here is None:
            U = _to_u(X, first, comp.logs)
            bad = ~np.isfinite(U).all(axis=0)
            U[:, bad] = 0.0
            here = comp.shape.distance(U), _log_jacobian(U, comp.logs), bad
            if distances is not None:
                distances[id(comp.shape)] = here
        q, jac, bad = here
        lq = comp.logpdf_at(q) + jac
        lq[bad] = -np.inf
    elif comp.kind == "anchor":
        lq = comp.log_density(first, X, model.log_prior(X, start=1))
    else:
        lq = model.log_prior(X)
    if comp.tau:
        lq = lq + d.logslope
    return lq


def _choose(model: _Model, d: _Draws, lw: np.ndarray, lq_pilot: np.ndarray, candidates):
    """The candidate proposal with the largest ESS share, estimated on the pilot ``d``
    (drawn from a broad proposal of log density ``lq_pilot``, log weights ``lw``): the share
    of candidate c is (E w)^2 / E[w^2 q_pilot / q_c], its second moment of pi/q_c written
    as an expectation over the pilot. Speed coordinates win within _SPEED_COORDINATES of
    the best (they need no inverse)."""
    ok = np.isfinite(lw) & np.isfinite(lq_pilot)
    lw, lq_pilot = lw[ok], lq_pilot[ok]
    first = 2 * _logsumexp(lw) - math.log(ok.size)
    scores = []
    distances = {}
    for comp in candidates:
        lq = _x_logpdf(model, comp, d, distances)[ok]
        lq[np.isnan(lq)] = -np.inf
        with np.errstate(invalid="ignore", divide="ignore"):
            second = _logsumexp(2 * lw + lq_pilot - lq)
        scores.append(math.exp(min(first - second, 0.0)) if np.isfinite(second) else 0.0)
    best = int(np.argmax(scores))
    if candidates[best].tau:
        cheap = [i for i, c in enumerate(candidates) if not c.tau]
        if cheap:
            j = max(cheap, key=lambda i: scores[i])
            if scores[j] >= _SPEED_COORDINATES * scores[best]:
                best = j
    return candidates[best], scores[best]


def _prior_scale(model: _Model, j: int, tau: bool) -> float:
    """A scale of coordinate j in the proposal coordinates (not its logarithm)."""
    if j == 0 and tau:
        return model.items["throw"][1]
    c = model.coords[j]
    return c.scale if math.isfinite(c.scale) and c.scale > 0 else 1.0


def _power(base: np.ndarray, beta: float, ell: np.ndarray) -> np.ndarray:
    """log weights base + beta ell of the tempered target (a draw without a prediction has
    ell = -inf and weight 0 at every power, also at beta = 0)."""
    with np.errstate(invalid="ignore"):
        out = base + beta * ell
    out[np.isnan(out)] = -np.inf
    return out


def ess(log_weights: np.ndarray) -> float:
    """Kish's effective sample size (sum w)^2 / sum w^2 of log weights (-inf: weight 0)."""
    return _kish(log_weights)[1]


def _kish(log_weights: np.ndarray):
    """``(w, ess)``: the weights exp(lw - max lw) (None where no weight is positive) and
    Kish's effective sample size (sum w)^2 / sum w^2."""
    lw = np.asarray(log_weights, float)
    top = lw.max() if lw.size else -math.inf
    if not math.isfinite(top):
        return None, 0.0
    w = np.exp(lw - top)
    return w, float(w.sum() ** 2 / np.einsum("i,i->", w, w))  # not BLAS: threads cost more


def _sample(model: _Model, n: int, n_pilot: int, seed: int, key: int):
    """Adapt the proposal (anchor, tempering, refinement) and draw the final sample.

    Returns ``(draws, method, stages)``."""

    def rng(stage):
        return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(key, stage)))

    first = _anchor(model) if model.anchor is not None else _Prior(model)
    d = _draw(model, [first], [n_pilot], rng(0))
    anchor = (model.anchor,) if model.anchor else ()
    base_anchor = d.log_ratio + model.loglik(d.pred, anchor)
    ell = model.loglik(d.pred, model.tempered)
    if ess(base_anchor) == 0:
        raise _no_support(model)
    anchor_ess = ess(_power(base_anchor, 1.0, ell)) / n_pilot
    beta = 0.0 if model.tempered else 1.0
    base = base_anchor
    best, best_ess = first, anchor_ess
    stages = 0
    proposal = None
    stuck = 0
    keep = max(_TEMPER_KEEP * n_pilot, 200.0)
    while stages < _MAX_STAGES and beta < 1.0:
        if ess(_power(base, 1.0, ell)) >= keep:
            target = 1.0
        elif ess(_power(base, beta, ell)) < keep:
            target = beta  # the last fit was poor: fit again at the same power
        else:
            lo, hi = beta, 1.0
            for _ in range(16):
                mid = 0.5 * (lo + hi)
                if ess(_power(base, mid, ell)) >= keep:
                    lo = mid
                else:
                    hi = mid
            target = lo
        lw = _power(base, target, ell)
        if ess(lw) == 0:
            raise _no_support(model)
        proposal = _fit(model, d, lw)
        stages += 1
        d = _draw(model, [proposal], [n_pilot], rng(stages))
        base = d.log_ratio + model.loglik(d.pred, anchor)
        ell = model.loglik(d.pred, model.tempered)
        if target == beta:
            stuck += 1
            if stuck >= _STUCK_MAX:
                break
        else:
            stuck = 0
        beta = target
    if beta < 1.0:
        raise DomainError(
            f"the sampler could not adapt to the posterior of this evidence "
            f"({', '.join(model.lik)}): it is not of one piece a fitted proposal covers (the "
            "items may contradict each other or the priors, or leave the speed trading off "
            "against the parameters along a curved ridge, as a rest gap with a fixed braking "
            "does); add "
            "evidence that fixes the speed (a throw, a speed) or narrow the priors",
            parameter="evidence", related=model.lik, valid="evidence the sampler can cover")
    cover = None
    if not (model.anchor and not model.tempered and anchor_ess >= _ANCHOR_GOOD):
        # at the posterior: pilots from a broad t (their weighted moments see the tails a
        # narrow fit misses), then the candidate proposals scored on the last of them
        lw = _power(base, 1.0, ell)
        for _ in range(_BROAD_PASSES):
            if ess(lw) == 0:
                raise _no_support(model)
            broad = _fit(model, d, lw, widen=_BROAD)
            stages += 1
            d = _draw(model, [broad], [n_pilot], rng(stages), keep=True)
            lw = d.log_ratio + model.loglik(d.pred, model.lik)
        if ess(lw) == 0:
            raise _no_support(model)
        with np.errstate(invalid="ignore"):
            lq_pilot = model.log_prior(d.X) - d.log_ratio
        candidates = [_anchor(model)] if model.anchor else []
        shapes = {tau: _Shape(*_moments(model, d, lw, tau))
                  for tau in ((True, False) if model.anchor == "throw" else (False,))}
        for shape in shapes.values():
            candidates += [_StudentT(shape, widen) for widen in _WIDENINGS]
        if model.anchor == "rest_gap":  # the gap solved for a_2, the others from t's
            mean, cov, logs, _ = _moments(model, d, lw, False)
            keep_ = np.arange(model.dim) != model.column["a_2"]
            reduced = _Shape(mean[keep_], cov[np.ix_(keep_, keep_)], logs[keep_], False)
            candidates += [_GapAnchor(model, _StudentT(reduced, widen))
                           for widen in _WIDENINGS]
        best, best_ess = _choose(model, d, lw, lq_pilot, candidates)
        # the broad t of the chosen one's moments: of one shape with it, so that one
        # distance gives the density of both at every draw
        cover = _StudentT(shapes[best.tau], _BROAD)
    n_prior = max(1, int(math.ceil(DEFENSIVE_SHARE * n))) if n > 1 else 0
    if cover is None:
        components, counts = [best, _Prior(model)], [n - n_prior, n_prior]
    else:
        n_cover = int(math.ceil(_COVER_SHARE * n))
        components = [best, cover, _Prior(model)]
        counts = [n - n_prior - n_cover, n_cover, n_prior]
    final = _draw(model, components, counts, rng(_MAX_STAGES + 1), lik=model.lik)
    if isinstance(best, _Anchor):
        name = (f"the {model.anchor}'s own error drawn"
                + (" and solved with the exact inverse" if best.tau else "")
                + (" and Eq 11 solved for the braking a_2"
                   if isinstance(best, _GapAnchor) else "")
                + (f", the other coordinates from a multivariate t (df {T_DF}) fitted in "
                   f"{stages} stages, its covariance widened {best.widen:g} times"
                   if isinstance(best, _GapAnchor) and best.t is not None else ""))
    else:
        name = (f"a multivariate t (df {T_DF}) fitted in {stages} stages, in "
                + ("throw coordinates" if best.tau else "speed coordinates")
                + f", its covariance widened {best.widen:g} times")
    method = (f"importance sampling from {name}"
              + (f", {_COVER_SHARE:.0%} of the draws from it widened {_BROAD:g} times"
                 if cover is not None else "")
              + f", {DEFENSIVE_SHARE:.0%} from the prior")
    return final, method, stages


def _no_support(model: _Model) -> DomainError:
    if model.anchor:
        y, _ = model.items[model.anchor]
        return DomainError(
            f"{model.anchor} = {y:g}: no speed in the speed prior ({model.coords[0].text}) "
            "and no parameter draw gives a value near it", parameter=model.anchor, value=y,
            related=("speed_prior",), valid="a value the model reaches within the priors")
    return DomainError(
        f"the evidence ({', '.join(model.lik)}) has no support under the priors: no draw of "
        "the prior comes near it", parameter=model.lik[0] if model.lik else "evidence",
        related=tuple(model.lik[1:]), valid="evidence the model reaches within the priors")


# -- the generalized Pareto fit of the largest weights ---------------------------------------


def pareto_khat(log_weights) -> float:
    r"""Pareto shape k of the largest importance weights: PSIS's reliability diagnostic.

    The M = ceil(min(n/5, 3 sqrt(n))) largest weights above the next one are fitted with a
    generalized Pareto distribution by the empirical-Bayes method of Zhang & Stephens (2009),
    with the weakly informative prior on k of Vehtari et al. (2024): k = (M k_ZS + 10 x
    0.5)/(M + 10). k < 0.5: the weights' variance is finite and the ESS reliable; 0.5 <= k <
    0.7: usable; k >= min(1 - 1/log10 n, 0.7): the estimate cannot be trusted whatever the
    ESS says (the variance of the weights is effectively infinite).

    Parameters
    ----------
    log_weights : array_like of float
        Log importance weights (-inf for weight 0), at least 5 positive.

    Returns
    -------
    float
        k; ``inf`` for fewer than 6 positive weights (too few to fit a tail), ``-inf``
        where the largest weights are all equal (no tail: equal weights).

    Notes
    -----
    With the tail x_1 <= ... <= x_M of the weights minus the threshold, Zhang & Stephens
    estimate theta = -k/sigma as the posterior mean over a grid of m = 80 + floor(sqrt(M))
    values b_j = 1/x_M + (1 - sqrt(m/(j - 1/2)))/(3 x_{floor(M/4 + 1/2)}) weighted by the
    profile likelihood M [log(-b_j/k_j) - k_j - 1], k_j = mean log(1 - b_j x_i); then
    k = mean log(1 - theta x_i) (the sign of k is that of the Pareto shape, the negative of
    Zhang & Stephens' k).

    References
    ----------
    .. [1] J. Zhang and M. A. Stephens, "A New and Efficient Estimation Method for the
       Generalized Pareto Distribution", Technometrics 51(3), 316-325, 2009.
    .. [2] A. Vehtari, D. Simpson, A. Gelman, Y. Yao and J. Gabry, "Pareto Smoothed
       Importance Sampling", Journal of Machine Learning Research 25(72), 1-58, 2024.

    Examples
    --------
    Weights of a t proposal (df 3) for a normal target: light tails, k < 0.5; of a normal
    proposal too narrow for its target: heavy tails, k > 0.7.

    >>> import numpy as np
    >>> from scipy import stats
    >>> from pedthrow.evidence import pareto_khat
    >>> x = stats.t(3).rvs(100_000, random_state=1)
    >>> bool(pareto_khat(stats.norm.logpdf(x) - stats.t(3).logpdf(x)) < 0.5)
    True
    >>> x = stats.norm(0, 0.5).rvs(100_000, random_state=1)
    >>> bool(pareto_khat(stats.norm.logpdf(x) - stats.norm(0, 0.5).logpdf(x)) > 0.7)
    True
    """
    lw = np.asarray(log_weights, float).ravel()
    lw = lw[np.isfinite(lw)]
    n = lw.size
    tail_len = int(math.ceil(min(0.2 * n, 3.0 * math.sqrt(n))))
    if n < 6 or tail_len < 5:
        return math.inf
    part = _largest(lw, tail_len + 1)
    cutoff = part[0]
    top = part.max()
    tail = np.sort(np.exp(part[1:] - top) - math.exp(cutoff - top))
    if not tail[-1] > 0:
        return -math.inf  # the largest weights equal: no tail at all (equal weights)
    return _gpd_shape(tail)


def _largest(x: np.ndarray, k: int) -> np.ndarray:
    """The k largest elements of x (1 <= k <= x.size), partitioned: the smallest of them
    first. A large x is first cut to the elements above a threshold that a subsample puts
    below about its 2k largest (the same k elements, without partitioning all of x); where
    the cut keeps fewer than k, all of x is partitioned."""
    n = x.size
    if n > 64 * k:
        step = n // (16 * k)
        sub = x[::step]
        r = min(sub.size, 2 * k // step + 8)
        cand = x[x >= np.partition(sub, sub.size - r)[sub.size - r]]
        if cand.size >= k:
            x, n = cand, cand.size
    return np.partition(x, n - k)[n - k:]


def _gpd_shape(x: np.ndarray) -> float:
    """Zhang & Stephens' (2009) estimate of the generalized Pareto shape of the sorted
    exceedances ``x``, with Vehtari et al.'s (2024) prior (see :func:`pareto_khat`)."""
    n = x.size
    m = 80 + int(math.sqrt(n))
    j = np.arange(1, m + 1, dtype=float)
    quartile = x[int(n / 4 + 0.5) - 1]
    if quartile <= 0:
        quartile = x[x > 0][0]  # the caller ensures x[-1] > 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        b = 1.0 / x[-1] + (1.0 - np.sqrt(m / (j - 0.5))) / (3.0 * quartile)
        k = np.log1p(-b[:, None] * x[None, :]).mean(axis=1)
        profile = n * (np.log(-b / k) - k - 1.0)
    profile[~np.isfinite(profile)] = -np.inf
    if not np.isfinite(profile).any():
        return math.inf
    w = np.exp(profile - logsumexp(profile))
    theta = float(np.dot(b, w))
    shape = float(np.log1p(-theta * x).mean())
    return (n * shape + 10 * 0.5) / (n + 10)


def _k_max(n: int) -> float:
    return min(1.0 - 1.0 / math.log10(n), 0.7) if n > 10 else 0.0


# -- weighted summaries -----------------------------------------------------------------


def _weighted_quantiles(x, w, qs) -> np.ndarray:
    """Quantiles of the weighted sample: the sorted draws at the midpoints of their
    cumulative weights, linear in between (Hazen's rule for equal weights).

    A large sample is not sorted whole: a sorted subsample brackets each quantile, and only
    the draws inside the bracket are sorted (the weight below it is summed); the result is
    the same as from the full sort (which is used where a bracket misses)."""
    x = np.asarray(x, float)
    qs, repeat = np.unique(np.asarray(qs, float), return_inverse=True)  # each one once
    if x.size <= 2 * _SUMMARY_N:
        return _Sorted(x, w).quantiles(qs)[repeat]
    stride = x.size // _SUMMARY_N
    sub = _Sorted(x[::stride], w[::stride])
    sub_ess = 1.0 / np.einsum("i,i->", sub.w, sub.w)
    total = float(w.sum())
    out = np.empty(qs.size)
    masked = np.empty_like(w)  # w where x is below a bracket, else 0
    for i, q in enumerate(qs):
        margin = 8.0 * math.sqrt(max(q * (1.0 - q), 0.0) / sub_ess) + 4.0 / sub_ess
        lo, hi = sub.quantiles([max(q - margin, 0.0), min(q + margin, 1.0)])
        inside = np.flatnonzero((x >= lo) & (x <= hi))
        xb, wb = x[inside], w[inside]
        order = np.argsort(xb)
        xb, wb = xb[order], wb[order]
        below = float(np.multiply(w, x < lo, out=masked).sum())  # no copy of half of w
        mid = (below + np.cumsum(wb) - 0.5 * wb) / total
        if q * 1.0 == 0.0 or q == 1.0 or not (mid.size and mid[0] <= q <= mid[-1]):
            return _Sorted(x, w).quantiles(qs)[repeat]  # the bracket missed: sort the sample
        out[i] = np.interp(q, mid, xb)
    return out[repeat]


class _Sorted:
    """A weighted sample sorted once: its quantiles, moments and the density at a bound."""

    def __init__(self, x, w):
        # a strided subsample gathered once: sorting and reordering it in place of the
        # strided view costs twice as much
        x = np.ascontiguousarray(x, dtype=float)
        w = np.ascontiguousarray(w, dtype=float)
        keep = w > 0
        if not keep.all():
            x, w = x[keep], w[keep]
        order = np.argsort(x)
        self.x = x[order]
        total = w.sum()
        self.w = w[order]
        self.w /= total
        self.mid = np.cumsum(self.w)
        self.mid -= 0.5 * self.w
        self.mean = float(np.einsum("i,i->", self.w, self.x))
        dx = self.x - self.mean
        self.sd = float(math.sqrt(max(np.einsum("i,i,i->", self.w, dx, dx), 0.0)))

    def quantiles(self, qs) -> np.ndarray:
        return np.interp(np.asarray(qs, float), self.mid, self.x)

    def piles_at(self, bound: float, upper: bool, prior) -> bool:
        """Whether the posterior piles against ``bound`` of the coordinate ``prior``: its
        density there (weighted histogram, bins of 0.2 posterior sd, one ending at the
        bound) is at least PILE_UP_RATIO of its largest density and at least 1.5 times the
        prior's density there (the evidence pushes it against the bound; a posterior that
        is the prior, flat up to its bounds, does not pile)."""
        if not (self.sd > 0 and math.isfinite(bound)):
            return False
        h = 0.2 * self.sd
        lo, hi = self.quantiles([0.0005, 0.9995])
        if (upper and hi < bound - 3 * h) or (not upper and lo > bound + 3 * h):
            return False
        if upper:
            count = min(int(math.ceil((bound - lo) / h)) + 1, 10_000)
            edges = bound - h * np.arange(count, -1, -1)
        else:
            count = min(int(math.ceil((hi - bound) / h)) + 1, 10_000)
            edges = bound + h * np.arange(0, count + 1)
        cum = np.concatenate([[0.0], np.cumsum(self.w)])
        mass = np.diff(cum[np.searchsorted(self.x, edges, side="right")])
        edge = mass[-1] if upper else mass[0]
        if not (mass.max() > 0 and edge >= PILE_UP_RATIO * mass.max()):
            return False
        middle = bound - h / 2 if upper else bound + h / 2
        prior_density = math.exp(float(prior.logpdf(np.array([middle]))[0]))
        return bool(edge / h >= 1.5 * prior_density)

    def summary(self, name, prior, qs) -> ParameterPosterior:
        at = self.quantiles(sorted({min(qs) / 100, 0.5, max(qs) / 100}))
        return ParameterPosterior(name, prior, self.mean, self.sd, float(at[0]),
                                  float(at[len(at) // 2]), float(at[-1]))


# -- the public function -------------------------------------------------------------------


def reconstruct(
    *,
    throw=None,
    ground_contact=None,
    vehicle_rest=None,
    rest_gap=None,
    speed=None,
    impact_point_sd: float = 0.0,
    impact_point_range=None,
    speed_prior=(1.0, 60.0),
    a_2=None,
    s_1=0.0,
    collision: str = "wrap",
    theta=None,
    phi=None,
    h=None,
    f_p=None,
    mu=None,
    alpha=None,
    m_c=None,
    m_p=None,
    x_L=None,
    g=None,
    n: int = 100_000,
    seed: int | None = None,
    percentiles: Sequence[float] = (5.0, 50.0, 95.0),
) -> Posterior:
    r"""The posterior of the impact speed given any subset of the evidence of a case.

    Parameters
    ----------
    throw, ground_contact, vehicle_rest, rest_gap : (float, float), optional
        Measured distances with their standard deviations ``(value, sd)``, [m], sd > 0
        (:data:`EVIDENCE`): the pedestrian's rest position, the first ground contact and the
        vehicle's rest position from the estimated point of impact along the direction of
        travel, and the vehicle's minus the pedestrian's rest position.
    speed : (float, float), optional
        An independent measurement of the impact speed (event data recorder, video) with its
        sd, [m/s].
    impact_point_sd : float, default 0
        Standard deviation of the estimated point of impact along the direction of travel,
        [m], >= 0: delta ~ N(0, impact_point_sd). 0 with no ``impact_point_range``: the
        estimate is taken as exact.
    impact_point_range : (float, float), optional
        delta ~ U(a, b) instead, [m], a < b (then ``impact_point_sd`` must be 0).
    speed_prior : (float, float) or distribution, default (1, 60)
        The prior of v_c0, [m/s]: uniform on (low, high), 0 <= low < high <= 150, or a
        :class:`~pedthrow.Normal`, :class:`~pedthrow.TruncatedNormal` or
        :class:`~pedthrow.Uniform` (restricted to 0 < v_c0 <= 150 as for every parameter).
    a_2 : float or distribution, optional
        The vehicle's braking deceleration of Eq 11, in g, > 0. Required by ``vehicle_rest``
        and ``rest_gap`` (no default: the braking decides a vehicle rest position as much as
        the speed does); refused without them.
    s_1 : float or distribution, default 0
        The vehicle's travel at constant speed before braking, Eq 11, [m], >= 0; only with
        vehicle-side evidence (otherwise it must stay 0).
    collision : {"wrap", "forward"}, default "wrap"
        Preset of the model parameters given as ``None``.
    theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L, g
        Model parameters as :func:`pedthrow.speed_range` takes them: fixed (a number,
        ``None`` for the preset, ``x_L`` also a :class:`~pedthrow.BilinearXL`) or a
        distribution (``**pt.FIG6_SPREADS`` works); ``mu=None`` follows ``f_p`` draw by draw;
        ``g`` fixed.
    n : int, default 100000
        Number of draws of the final sample.
    seed : int or None
        Seed (an integer >= 0); ``None`` draws one, reported in the result.
    percentiles : sequence of float, default (5, 50, 95)
        The speed percentiles to report.

    Returns
    -------
    Posterior

    Raises
    ------
    DomainError
        A case with no evidence (``.parameter`` ``"evidence"``); an item that is not a value
        and an sd > 0 (``.parameter`` the item); vehicle-side evidence without ``a_2``
        (``"a_2"``, ``.related`` the item); an input no evidence item depends on (``a_2`` or
        ``s_1`` without vehicle-side evidence, an impact-point spread without an item
        measured from it); a prior outside its domain (as :func:`pedthrow.speed_range`);
        evidence no draw of the priors comes near (the item); an effective sample below
        :data:`ESS_MIN` (``"n"``: raise n); weights too heavy-tailed to trust (Pareto k above
        min(1 - 1/log10 n, 0.7); ``"evidence"``).

    See Also
    --------
    reconstruct_from : the same from a mapping of items, as a case file holds them.
    speed_range : the spread of the inverse over parameter draws for one throw.

    Notes
    -----
    The posterior is

    .. math::

        p(v_{c0}, \vartheta, \delta \mid y) \propto p(v_{c0})\, p(\vartheta)\, p(\delta)
        \prod_i \frac{1}{\sigma_i} \varphi\!\left(\frac{y_i - f_i(v_{c0}, \vartheta,
        \delta)}{\sigma_i}\right)

    with f_i the model's value of item i (:data:`EVIDENCE`, Eqs 1-11) and phi the standard
    normal density; the module notes give the sampler. Priors of parameters are restricted to
    the model's domain as :func:`pedthrow.speed_range` does: a normal with at most 0.1 % of
    its mass outside it is truncated there (its density renormalised), more is refused; the
    joint rule f_p > tan|phi| restricts the joint prior the same way. Draws the model or its
    inverse refuses are counted (``refused``) and reported in ``conflicts`` when they carry
    weight, never dropped silently.

    References
    ----------
    .. [1] R. M. Brach and I. Han, "Throw Model for Frontal Pedestrian Collisions", SAE
       Technical Paper 2001-01-0898, 2001. https://doi.org/10.4271/2001-01-0898
    .. [2] A. Vehtari, D. Simpson, A. Gelman, Y. Yao and J. Gabry, "Pareto Smoothed
       Importance Sampling", JMLR 25(72), 2024.
    .. [3] A. Owen and Y. Zhou, "Safe and Effective Importance Sampling", JASA 95(449),
       135-143, 2000.

    Examples
    --------
    A throw of 18 m (sd 0.3 m) from an impact point known to 0.8 m, with the first ground
    contact at 9 m and the Fig 6 spreads:

    >>> import pedthrow as pt
    >>> p = pt.reconstruct(throw=(18.0, 0.3), ground_contact=(9.0, 0.5), impact_point_sd=0.8,
    ...                    **pt.FIG6_SPREADS, n=20_000, seed=1)
    >>> [round(v * 3.6, 1) for v in (p.low, p.median, p.high)]        # km/h
    [47.7, 54.8, 61.9]
    >>> p.ess > 10_000, p.conflicts
    (True, ())
    """
    items = {}
    for name, item in (("throw", throw), ("ground_contact", ground_contact),
                       ("vehicle_rest", vehicle_rest), ("rest_gap", rest_gap),
                       ("speed", speed)):
        if item is not None:
            items[name] = _check_item(name, item)
    if not items:
        raise DomainError("reconstruct needs at least one evidence item: "
                          f"{', '.join(EVIDENCE_NAMES)}", parameter="evidence",
                          valid=", ".join(EVIDENCE_NAMES))
    n = _check_n(n)
    seed = _check_seed(seed)
    qs = _check_percentiles(percentiles)

    coords = [_speed_prior(speed_prior)]
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    _split(None, given)  # the same refusals as speed_range (text, arrays, a spread of g)
    fixed = {}
    for name in MODEL_PARAMETERS:
        value = given[name]
        if _is_distribution(value):
            c = _fixed_or_coordinate(name, value, DOMAINS[name])
            if isinstance(c, _Coordinate):
                coords.append(c)
                fixed[name] = None
                continue
            value = c
        elif value is not None and not (name == "x_L" and isinstance(value, BilinearXL)):
            value = _fixed_or_coordinate(name, value, DOMAINS[name])
        fixed[name] = value
    resolve_parameters(collision)  # an unknown collision type is refused, naming it

    vehicle_items = [i for i in items if EVIDENCE[i].vehicle]
    vehicle_fixed = {}
    if vehicle_items:
        if a_2 is None:
            raise DomainError(
                f"{vehicle_items[0]} needs the vehicle's braking a_2 (in g; a number or a "
                "distribution): the braking decides a vehicle rest position as much as the "
                "speed does, and there is no default", parameter="a_2",
                related=tuple(vehicle_items), valid=A_2_DOMAIN.text)
        for name, value, dom in (("a_2", a_2, A_2_DOMAIN), ("s_1", s_1, S_1_DOMAIN)):
            c = _fixed_or_coordinate(name, value, dom)
            if isinstance(c, _Coordinate):
                coords.append(c)
            else:
                vehicle_fixed[name] = c
    else:
        if a_2 is not None:
            raise DomainError("a_2 enters only vehicle_rest and rest_gap (Eq 11); give one "
                              "of them or leave a_2 out", parameter="a_2",
                              related=("vehicle_rest", "rest_gap"),
                              valid="no a_2 without vehicle-side evidence")
        if not (isinstance(s_1, int | float) and not isinstance(s_1, bool) and s_1 == 0):
            raise DomainError("s_1 enters only vehicle_rest and rest_gap (Eq 11); give one "
                              "of them or leave s_1 at 0", parameter="s_1",
                              related=("vehicle_rest", "rest_gap"),
                              valid="s_1 = 0 without vehicle-side evidence")
    delta = _impact_point(impact_point_sd, impact_point_range, items)
    if delta is not None:
        coords.append(delta)

    model = _Model(collision, fixed, coords, items, vehicle_fixed)
    outside = _check_joint(model)
    if "throw" in items and not model.monotone_random:
        q = resolve_parameters(collision, **fixed)
        if not throw_determines_speed(q["theta"], q["phi"], q["h"], q["mu"], q["f_p"]):
            raise DomainError(
                "theta, phi, h, mu and f_p as given make one throw fit several speeds (the "
                "rule of pedthrow.throw_determines_speed): the throw cannot be inverted",
                parameter="theta", related=("phi", "h", "mu", "f_p"),
                valid="parameters for which the throw increases with the speed")
    n_pilot = int(min(_PILOT_MAX, max(_PILOT_MIN, n // 5)))
    draws, method, _ = _sample(model, n, n_pilot, seed, key=0)
    return _posterior(model, draws, method, n, seed, qs, n_pilot, outside)


def _check_joint(model: _Model) -> float:
    """The model's joint domain, f_p > tan|phi| (GRADE_RULE) and m_p <= m_c
    (MASS_RATIO_RULE): the joint prior is the product of the marginals restricted to it, as
    a marginal normal is restricted to its domain -- allowed where at most
    AUTO_TRUNCATION_LIMIT (0.1 %) of the product lies outside, refused otherwise, naming
    the rule.

    Returns the share of the product outside the joint domain (the probability the
    restriction removes): for each rule P(m_p > m_c) = E[1 - F_p(m_c)] and P(f_p <=
    tan|phi| / (1 - GRADE_MARGIN)) = E[F_f(tan|phi| / (1 - GRADE_MARGIN))], the expectation
    over the other parameter by a midpoint rule in its probability (``_JOINT_NODES``
    nodes: an error below 1/``_JOINT_NODES`` of the probability's range, far less for a
    smooth one), exact where a rule's parameters are fixed; the two rules concern
    independent parameters, so the union is 1 - (1 - a)(1 - b)."""
    fixed = resolve_parameters(model.collision, **model.fixed)

    def part(name):
        j = model.column.get(name)
        return None if j is None else model.coords[j]

    def nodes(name):
        c = part(name)
        return np.array([fixed[name]]) if c is None else c.midpoints(_JOINT_NODES)

    f_p, phi, m_c, m_p = (part(x) for x in ("f_p", "phi", "m_c", "m_p"))
    if f_p is not None:  # P(f_p < tan|phi| / GRADE_LIMIT)
        grade = float(np.mean(f_p.cdf(np.tan(np.radians(np.abs(nodes("phi")))) / GRADE_LIMIT)))
    elif phi is not None:  # P(|phi| > atan(GRADE_LIMIT f_p))
        edge = math.degrees(math.atan(GRADE_LIMIT * fixed["f_p"]))
        grade = float(phi.cdf(-edge) + 1.0 - phi.cdf(edge))
    else:
        grade = 0.0 if rests_on_grade(float(fixed["f_p"]), float(fixed["phi"])) else 1.0
    if m_p is not None:  # P(m_p > m_c)
        masses = float(np.mean(1.0 - m_p.cdf(MASS_RATIO_MAX * nodes("m_c"))))
    elif m_c is not None:  # P(m_c < m_p)
        masses = float(m_c.cdf(fixed["m_p"] / MASS_RATIO_MAX))
    else:
        masses = 0.0 if mass_ratio_ok(float(fixed["m_c"]), float(fixed["m_p"])) else 1.0
    share = 1.0 - (1.0 - grade) * (1.0 - masses)
    if share > AUTO_TRUNCATION_LIMIT:
        if grade >= masses:
            what, parameter, related, valid, rule = (
                "f_p <= tan|phi| (the pedestrian never comes to rest)", "f_p", "phi",
                GRADE_RULE, grade)
        else:
            what, parameter, related, valid, rule = (
                "m_p > m_c (a pedestrian heavier than the vehicle, outside the model)",
                "m_p", "m_c", MASS_RATIO_RULE, masses)
        if part(parameter) is None and part(related) is None:  # no prior to restrict
            raise DomainError(
                f"{parameter} = {fixed[parameter]:g} and {related} = {fixed[related]:g}: "
                f"outside the model's domain ({valid})", parameter=parameter,
                related=(related,), value=fixed[parameter], valid=valid)
        raise DomainError(
            f"the priors put {rule:.3g} of their probability where {what}, more than the "
            f"{AUTO_TRUNCATION_LIMIT:g} restricted automatically: narrow or truncate the "
            f"spreads of {parameter} and {related}", parameter=parameter,
            related=(related,), value=rule, valid=valid)
    return share


def _speed_prior(speed_prior) -> _Coordinate:
    if _is_distribution(speed_prior):
        try:
            return _Coordinate("v_c0", speed_prior, SPEED_DOMAIN)
        except DomainError as error:  # blame the argument, not the speed
            raise DomainError(f"speed_prior: {error}", parameter="speed_prior",
                              value=speed_prior, valid=error.valid) from None
    if (isinstance(speed_prior, str | bytes) or not isinstance(speed_prior, Sequence)
            or len(speed_prior) != 2):
        raise FormError("speed_prior must be (low, high) in m/s or a distribution (got "
                        f"{speed_prior!r})", parameter="speed_prior", value=speed_prior,
                        valid="(low, high) or a distribution")
    low, high = (float(as_real("speed_prior", x)) if np.ndim(x) == 0 else math.nan
                 for x in speed_prior)
    if not (0 <= low < high <= V_MAX):
        raise DomainError(f"speed_prior must be (low, high) with 0 <= low < high <= {V_MAX:g}"
                          f" m/s (got {speed_prior!r})", parameter="speed_prior",
                          value=speed_prior, valid=f"0 <= low < high <= {V_MAX:g} m/s")
    return _Coordinate("v_c0", Uniform(low, high), SPEED_DOMAIN)


def _impact_point(sd, span, items) -> _Coordinate | None:
    if isinstance(sd, bool) or not isinstance(sd, int | float | np.integer | np.floating):
        raise FormError(f"impact_point_sd must be a number >= 0 m (got {sd!r})",
                        parameter="impact_point_sd", value=sd, valid="sd >= 0 m")
    sd = float(sd)
    if not (math.isfinite(sd) and sd >= 0):
        raise DomainError(f"impact_point_sd must be a finite number >= 0 m (got {sd!r})",
                          parameter="impact_point_sd", value=sd, valid="sd >= 0 m")
    if span is not None and sd > 0:
        raise DomainError("give the impact point's uncertainty once: impact_point_sd or "
                          "impact_point_range", parameter="impact_point_range",
                          related=("impact_point_sd",), valid="one of the two")
    if sd == 0 and span is None:
        return None
    if not any(EVIDENCE[i].impact_point for i in items):
        name = "impact_point_sd" if span is None else "impact_point_range"
        raise DomainError(f"{name}: no evidence item is measured from the point of impact "
                          "(throw, ground_contact, vehicle_rest); the impact point's error "
                          "does not enter", parameter=name,
                          related=("throw", "ground_contact", "vehicle_rest"),
                          valid="an item measured from the point of impact")
    if span is None:
        return _Coordinate("delta", Normal(0.0, sd), DELTA_DOMAIN)
    if isinstance(span, str | bytes) or not isinstance(span, Sequence) or len(span) != 2:
        raise FormError(f"impact_point_range must be (a, b) in m (got {span!r})",
                        parameter="impact_point_range", value=span, valid="(a, b), a < b")
    a, b = (float(as_real("impact_point_range", x)) if np.ndim(x) == 0 else math.nan
            for x in span)
    if not (math.isfinite(a) and math.isfinite(b) and a < b):
        raise DomainError(f"impact_point_range must be (a, b) with finite a < b m (got "
                          f"{span!r})", parameter="impact_point_range", value=span,
                          valid="finite a < b")
    return _Coordinate("delta", Uniform(a, b), DELTA_DOMAIN)


def _posterior(model: _Model, d: _Draws, method: str, n: int, seed: int, qs, n_pilot,
               outside: float = 0.0):
    lw = d.log_weight  # log_ratio + the log likelihood of model.lik
    w, e = _kish(lw)
    if e < ESS_MIN:
        raise DomainError(
            f"the weighted sample has an effective size of {e:.0f} of {n} draws, below "
            f"{ESS_MIN}: too few to give a range; raise n (to about "
            f"{int(math.ceil(1.2 * ESS_MIN * n / max(e, 1.0))):d}), or check the evidence "
            "items against each other", parameter="n", value=n, related=model.lik,
            valid=f"an effective sample size >= {ESS_MIN}")
    k = pareto_khat(lw)
    if not k <= _k_max(n):
        raise DomainError(
            f"the importance weights are too heavy-tailed to trust (Pareto k = {k:.2f} > "
            f"{_k_max(n):.2f}): the proposal does not cover the posterior well (several "
            f"modes, or items that contradict each other: {', '.join(model.lik)}); with "
            f"n = {n} a larger n may also settle it", parameter="evidence", value=k,
            related=(*model.lik, "n"), valid=f"Pareto k <= {_k_max(n):.2f}")
    w /= w.sum()
    d.X.flags.writeable = False
    w.flags.writeable = False
    speeds = d.X[:, 0]
    # the speed's percentiles and moments from every draw; everything else from at most
    # _SUMMARY_N of them, evenly spaced (the mixture's components in their shares)
    stride = max(1, n // _SUMMARY_N)
    at = _weighted_quantiles(speeds, w, [q / 100 for q in qs] + [0.5])
    median = float(at[-1])
    at = at[:-1]
    mean = float(np.einsum("i,i->", w, speeds))
    dv = speeds - mean
    sd = math.sqrt(max(float(np.einsum("i,i,i->", w, dv, dv)), 0.0))
    parameters = {"v_c0": ParameterPosterior(
        "v_c0", model.coords[0].text, mean, sd, float(at[int(np.argmin(qs))]), median,
        float(at[int(np.argmax(qs))]))}
    draws = {}
    conflicts = []
    sw = w[::stride] / w[::stride].sum()
    for j, c in enumerate(model.coords):
        x = d.X[:, j]
        sample = _Sorted(x[::stride], sw)
        if j:
            draws[c.name] = x
            parameters[c.name] = sample.summary(c.name, c.text, qs)
        for bound, upper in ((c.low, False), (c.high, True)):
            if sample.piles_at(bound, upper, c):
                what = "the domain" if (bound in (c.domain.low, c.domain.high)
                                         and c.name != "v_c0") else "its prior"
                side = "upper" if upper else "lower"
                conflicts.append(Conflict(
                    "prior_bound", c.name,
                    f"the posterior of {c.name} piles against the {side} bound {bound:g} of "
                    f"{what} ({c.text}): there the bound, not the evidence, decides"))
    if d.gap.any():
        share = float(w[d.gap].sum())
        if share > 1e-3:
            conflicts.append(Conflict(
                "refused", "v_c0",
                f"{share:.2%} of the posterior weight lies where the inverse refuses the "
                "parameters (one throw fitting several speeds, or a refusal of the inverse); "
                "it is weighed by the prior draws alone"))
    checks = {}
    for i, item in enumerate(model.lik):
        check = _check(model, d, lw, item, seed, 100 + i, _LOO_N)
        checks[item] = check
        if check.method == "unavailable":
            conflicts.append(Conflict(
                "unchecked", item,
                f"{item} could not be checked against the other evidence: the posterior "
                "without it could not be sampled reliably"))
        if check.conflict:
            conflicts.append(Conflict(
                "evidence", item,
                f"{item} = {check.value:g} lies outside the central {CONFLICT_LEVEL:.1%} of "
                f"what the other evidence and the priors predict ({check.low:.4g} to "
                f"{check.high:.4g})"))
    priors = {c.name: c.text for c in model.coords}
    delta = parameters.get("delta")
    return Posterior(
        low=float(at[int(np.argmin(qs))]),
        median=median,
        high=float(at[int(np.argmax(qs))]),
        percentiles=qs,
        speed_percentiles=tuple(float(x) for x in at),
        mean=mean,
        sd=sd,
        ess=e,
        pareto_k=k,
        n=n,
        seed=seed,
        speeds=speeds,
        weights=w,
        draws=MappingProxyType(draws),
        parameters=MappingProxyType(parameters),
        impact_point=delta,
        checks=MappingProxyType(checks),
        conflicts=tuple(conflicts),
        evidence=MappingProxyType(dict(model.items)),
        priors=MappingProxyType(priors),
        refused=d.refused,
        method=method,
        outside_domain=outside,
    )


def _check(model: _Model, d: _Draws, lw, item, seed, key, n_loo) -> EvidenceCheck:
    """The posterior-predictive check of ``item`` given the others (leave-one-out)."""
    y, sd = model.items[item]
    column = model.item_index[item]
    stride = max(1, lw.size // _SUMMARY_N)  # at most _SUMMARY_N draws, evenly spaced
    lw, pred = lw[::stride], d.pred[::stride, column]
    with np.errstate(invalid="ignore"):
        loo = np.where(np.isfinite(lw), lw - model.loglik(d.pred[::stride], (item,)), -np.inf)
    method = "reweighted"
    if not (ess(loo) >= ESS_MIN and pareto_khat(loo) <= _k_max(loo.size)):
        method = "refit"
        try:
            sub = model.without(item)
            dd, _, _ = _sample(sub, n_loo, n_loo, seed, key=key)
            loo = dd.log_weight  # log_ratio + the log likelihood of sub.lik
            pred = dd.pred[:, column]
            if not (ess(loo) >= ESS_MIN and pareto_khat(loo) <= _k_max(loo.size)):
                raise DomainError("unreliable", parameter="evidence")
        except DomainError:
            return EvidenceCheck(item, y, sd, math.nan, math.nan, math.nan, False,
                                 "unavailable")
    w = np.exp(loo - loo.max())
    ok = w > 0
    w, pred = w[ok] / w[ok].sum(), pred[ok]
    probability = float(np.einsum("i,i->", w, ndtr((y - pred) / sd)))
    # the central interval of the predictive normal mixture
    ws, ps = w, pred

    def cdf(x, q):
        return float(np.einsum("i,i->", ws, ndtr((x - ps) / sd))) - q

    tail = (1.0 - CONFLICT_LEVEL) / 2
    lo, hi = float(ps.min()) - 6 * sd, float(ps.max()) + 6 * sd
    low, high = (brentq(cdf, lo, hi, args=(q,), xtol=1e-9 * sd) for q in (tail, 1 - tail))
    conflict = not (tail <= probability <= 1.0 - tail)
    return EvidenceCheck(item, y, sd, probability, low, high, conflict, method)
