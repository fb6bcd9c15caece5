"""Speed ranges and sensitivity for a measured throw: Monte Carlo through the exact inverse.

A court wants a range, not a point. :func:`speed_range` draws every uncertain parameter
(and the measured throw distance itself) from a stated distribution, solves each draw with
the exact inverse :func:`pedthrow.vehicle_speed` (Eqs 1-10), and reports percentiles of the
vehicle speed. :func:`sensitivity` gives the change of the reconstructed speed per unit change
of each parameter at the case's values, and the one-at-a-time range that some peer tools
report.

Distributions
-------------
A parameter is either fixed (a plain number, or ``None`` for the collision preset) or one of
the distributions of :mod:`pedthrow.distributions` (re-exported here and by ``pedthrow``)

* :class:`Normal` ``(mean, sd)``
* :class:`TruncatedNormal` ``(mean, sd, low, high)`` -- a normal restricted to [low, high]
* :class:`Uniform` ``(low, high)``

all drawn by inverse CDF from a seeded :class:`numpy.random.Generator` (vectorized, no
rejection loops). :func:`parse_distribution` reads the text forms ``"N(0.8, 0.2)"``,
``"TN(0.8, 0.2, 0.7, 0.9)"``, ``"U(0.7, 0.8)"`` and ``"0.74"`` for the Excel and CLI layers.

Domains: what happens to a spread that leaves the model's domain
----------------------------------------------------------------
Each parameter has a domain (``f_p > 0``, ``0 <= h <= 5``, ``|theta| <= 60``, ...; see
:data:`PARAMETER_DOMAINS`). The paper's own Fig 6 setting f_p ~ N(0.80, 0.20) puts about
3e-5 of its mass below 0, and a careful analyst means "normal, restricted to physical
values" by it. The rule implemented:

* a :class:`Normal` with at most :data:`AUTO_TRUNCATION_LIMIT` (0.1 %) of its mass outside the
  domain is truncated to the domain automatically: every draw that falls outside is redrawn
  from the normal truncated to the domain (exactly the truncated normal, no sample is
  dropped) and the number of redrawn samples is reported per parameter in
  :attr:`SpeedRange.truncated`. Truncating a mass m moves any percentile by at most m in
  probability (the 5th percentile becomes at worst the 5.1th);
* a :class:`Normal` with more mass outside is an error: say how it is bounded with a
  :class:`TruncatedNormal`;
* a :class:`TruncatedNormal` or :class:`Uniform` whose bounds reach outside the domain is an
  error (a bound may sit on the domain's edge, e.g. ``low=0`` for f_p);
* a combination outside the joint domain (f_p <= tan|phi| on a grade, a throw shorter than
  the model's minimum throw for the drawn parameters) is an error naming the condition and
  the number of offending samples;
* a draw whose speed the throw does not determine (dv_c0/ds_p above
  :data:`pedthrow.CONDITIONING_LIMIT`) is given no speed: such draws are left out of the
  percentiles, mean and sd, counted in :attr:`SpeedRange.ill_conditioned`, NaN in
  :attr:`SpeedRange.sample`; more than :data:`ILL_CONDITIONED_LIMIT` of them is an error;
* a spread of zero width (``N(0.74, 0)``, ``U(1, 1)``) is no spread: give the number, and a
  range needs at least one spread.

``mu`` left as ``None`` follows ``f_p`` draw by draw (Table 1: mu = f_p; the paper uses
mu = f_p throughout). See docs/model.md, 'Speed ranges: the Fig 6 spreads'.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from ._docstrings import filler
from ._rules import CONDITIONING_RULE
from ._sampling import (
    _as_sampled,
    _check_n,
    _check_percentiles,
    _check_seed,
    _interior,
    _split,
)
from ._scaled import HUGE, Scaled
from .distributions import (
    AUTO_TRUNCATION_LIMIT,
    MAX_SAMPLES,
    PARAMETER_DOMAINS,
    Distribution,
    Normal,
    TruncatedNormal,
    Uniform,
    parse_distribution,
)
from .domain import DomainError, FormError, Reason, as_real
from .parameters import MODEL_PARAMETERS, resolve_parameters
from .reconstruction import vehicle_speed
from .secondary_impact import BilinearXL

__all__ = [
    "AUTO_TRUNCATION_LIMIT",
    "ILL_CONDITIONED_LIMIT",
    "MAX_SAMPLES",
    "FIG6_SPREADS",
    "PARAMETER_DOMAINS",
    "SPREAD_PRESETS",
    "Normal",
    "Sensitivity",
    "SensitivityRow",
    "SpeedRange",
    "TruncatedNormal",
    "Uniform",
    "latin_hypercube",
    "parse_distribution",
    "sensitivity",
    "speed_range",
    "speed_range_on_design",
]

ILL_CONDITIONED_LIMIT = AUTO_TRUNCATION_LIMIT
"""Largest share of the draws whose speed the throw does not determine (dv_c0/ds_p above
:data:`pedthrow.CONDITIONING_LIMIT`) that a range leaves out of its percentiles; more is an
error. Leaving out a share m of the draws moves any percentile by at most m in probability,
as truncating does (the 5th percentile is at worst the 4.9th or the 5.1th)."""

# Order of the random streams: each parameter draws from its own child of the seed, so making
# one more parameter random does not change the draws of the others.
_STREAMS = ("s_p", *MODEL_PARAMETERS)
_TINY = float(np.finfo(float).tiny)

_fill = filler(spread_parameters="""\
collision : {"wrap", "forward"}, default "wrap"
    Preset of the parameters given as ``None``.
theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L : float or distribution, optional
    Each fixed (a number; ``None`` for the preset) or a :class:`Normal`,
    :class:`TruncatedNormal` or :class:`Uniform`, in the core's units (deg, m, kg, -) and
    inside the parameter's domain (:data:`PARAMETER_DOMAINS`). ``mu=None`` follows ``f_p``
    draw by draw; ``x_L`` may also be the fixed :class:`~pedthrow.BilinearXL` model.
g : float, optional
    Acceleration of gravity, [m/s^2], fixed; default 9.81 (pedthrow's value).""")
"""The docstring texts of the ranges (:mod:`pedthrow._docstrings`): the model's parameters as
numbers or spreads."""


FIG6_SPREADS = MappingProxyType({"f_p": Normal(0.80, 0.20), "theta": Normal(4.21, 0.80)})
"""The paper's Monte Carlo setting of Fig 6: f_p ~ N(0.80, 0.20) and theta ~ N(4.21, 0.80),
the two parameters the paper gave normal distributions. The paper gives theta's numbers
without a unit; they are read in degrees, like every angle of the paper. The other
parameters stay fixed (the presets unless given). Use as ``speed_range(s_p, **FIG6_SPREADS)``;
see docs/model.md, 'Speed ranges: the Fig 6 spreads'."""

SPREAD_PRESETS = MappingProxyType({"fig6": FIG6_SPREADS})
"""Named spread presets for the layers (``pedthrow range --preset fig6``)."""

def _stream(seed: int, name: str) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_STREAMS.index(name),)))


def _draw(name: str, dist: Distribution, n: int, seed: int) -> tuple[np.ndarray, int]:
    """n draws of ``dist`` for parameter ``name`` and the number redrawn into the domain."""
    rng = _stream(seed, name)
    dom = PARAMETER_DOMAINS[name]
    x = dist._uniforms_to_values(rng.random(n))
    redrawn = 0
    if isinstance(dist, Normal) and dist.sd > 0:
        outside = (x < dom.low) | (x > dom.high)
        outside |= (x == dom.low) & dom.low_open
        outside |= (x == dom.high) & dom.high_open
        redrawn = int(np.count_nonzero(outside))
        if redrawn:
            in_domain = TruncatedNormal(dist.mean, dist.sd, dom.low, dom.high)
            x[outside] = in_domain._uniforms_to_values(rng.random(redrawn))
    if not np.all(np.isfinite(x)):  # a spread reaching beyond floating point
        raise DomainError(
            f"{name} ~ {dist}: {int(np.count_nonzero(~np.isfinite(x)))} draws are beyond "
            f"floating-point arithmetic (above {HUGE:.3g}): narrow the spread",
            parameter=name, related=("spread",), valid=f"a spread within +-{HUGE:.3g}")
    return _interior(x, dom), redrawn


class SpeedRange(NamedTuple):
    """Monte Carlo range of the vehicle speed for a measured throw, speeds in [m/s].

    Returned by :func:`speed_range`.

    Attributes
    ----------
    low, median, high : float
        The speeds at the smallest requested percentile, the 50th and the largest, [m/s].
    percentiles : tuple of float
        The requested percentiles.
    speeds : ndarray
        The speed at each of ``percentiles`` (numpy's default linear interpolation between
        order statistics), [m/s].
    deterministic : float
        Speed at the nominal values of every parameter (means, midpoints), [m/s].
    mean, sd : float
        Mean and sample standard deviation of the sampled speeds, [m/s].
    n : int
        Number of samples.
    seed : int
        The seed used: pass it again to reproduce the sample exactly.
    truncated : Mapping of str to int
        Samples redrawn into the domain, per automatically truncated Normal parameter.
    spreads : Mapping of str to str
        The distribution of each random parameter, as text (``"N(0.8, 0.2)"``).
    sample : ndarray or None
        The n sampled speeds [m/s], when asked for with ``sample=True``.
    draws : Mapping of str to ndarray, or None
        With ``sample=True``: the n draws of each random parameter (core units), paired
        element by element with ``sample``.
    ill_conditioned : int
        Draws whose speed the throw does not determine (dv_c0/ds_p above
        :data:`pedthrow.CONDITIONING_LIMIT`): given no speed (NaN in ``sample``) and left out
        of the percentiles, ``mean`` and ``sd``; at most :data:`ILL_CONDITIONED_LIMIT` of n.
    """

    low: float
    median: float
    high: float
    percentiles: tuple[float, ...]
    speeds: np.ndarray
    deterministic: float
    mean: float
    sd: float
    n: int
    seed: int
    truncated: Mapping[str, int]
    spreads: Mapping[str, str]
    sample: np.ndarray | None
    draws: Mapping[str, np.ndarray] | None
    ill_conditioned: int = 0


def _solve_in_chunks(s_p, collision: str, params: dict, n: int):
    """The speed of every draw: one call of the inverse, which solves block by block (its
    blocks keep the working set in cache and its memory to a few arrays of n).

    Returns ``(speeds, ill)``: NaN where the throw does not determine the draw's speed
    (:data:`~pedthrow.conditioning.CONDITIONING_RULE`), ``ill`` the first such draw's
    :class:`~pedthrow.Reason` (None if none). Any other refusal raises, naming its
    parameters and how many draws it concerns."""
    speeds, reason = vehicle_speed(s_p, collision=collision, errors="report", **params)
    speeds = np.asarray(speeds, dtype=float)
    if speeds.shape != (n,):
        speeds = np.full(n, float(speeds))
        reason = np.full(n, reason.item() if np.ndim(reason) == 0 else reason, dtype=object)
    elif not speeds.flags.writeable:
        speeds = speeds.copy()
    if not np.isnan(speeds).any():
        return speeds, None
    reason = np.broadcast_to(np.asarray(reason, dtype=object), (n,))
    bad = np.flatnonzero(reason != "")
    ill = None
    for i in bad:
        why = reason[i]
        if why.valid != CONDITIONING_RULE:
            count = int(np.count_nonzero([reason[j] is why for j in bad]))
            raise _draws_error(why, count, n)
        ill = ill or why
    return speeds, ill


def _nominal_case(s_p, collision: str, given: dict):
    """A range's case at its nominal values: ``(nominal, spreads, deterministic)``, the fixed
    values with the nominal ones in place of the spreads (``s_p`` among them), the spreads by
    name and the speed at the nominal values; refused without a spread."""
    nominal, spreads = _split(s_p, given)
    deterministic = vehicle_speed(nominal["s_p"], collision=collision,
                                  **{name: nominal[name] for name in given})
    _require_a_spread(spreads)
    return nominal, spreads, deterministic


def _solve_sample(what: str, drawn: dict, nominal: dict, collision: str, n: int):
    """The speeds of a range's n draws (``drawn`` by name, the others at ``nominal``):
    ``(sampled, speeds, ill_conditioned)``, every draw's speed (NaN where the throw does not
    determine it), the speeds kept and how many were left out. A draw outside the model's
    domain is refused as ``what`` leaving it, blaming the draw's own parameters."""
    params = {name: drawn.get(name, value) for name, value in nominal.items() if name != "s_p"}
    try:
        sampled, ill = _solve_in_chunks(drawn.get("s_p", nominal["s_p"]), collision, params, n)
        speeds, ill_conditioned = _without_ill(sampled, ill, n)
    except DomainError as exc:
        raise DomainError(
            f"{what} leaves the model's domain: {exc}; narrow or truncate the spreads",
            parameter=exc.parameter, related=exc.related, value=exc.value, valid=exc.valid,
        ) from None
    return sampled, speeds, ill_conditioned


def _draws_error(why: Reason, count: int, n: int, extra: str = "") -> DomainError:
    return DomainError(f"{why} ({count} of {n} draws{extra})", parameter=why.parameter,
                       related=why.related, valid=why.valid)


def _without_ill(speeds: np.ndarray, ill: Reason | None, n: int):
    """The draws with a speed, and how many have none: refused beyond
    :data:`ILL_CONDITIONED_LIMIT` of ``n``."""
    if ill is None:
        return speeds, 0
    kept = speeds[~np.isnan(speeds)]
    count = n - kept.size
    if count > ILL_CONDITIONED_LIMIT * n or kept.size == 0:
        raise _draws_error(ill, count, n, f", more than the {ILL_CONDITIONED_LIMIT:g} of "
                           "them left out of a range")
    return kept, count


def _order_statistics(speeds: np.ndarray, qs, in_place: bool):
    """``np.percentile(speeds, qs)`` (numpy's default "linear" method) and
    ``np.median(speeds)``, to the last bit, from one partition of the sample (numpy's own
    functions partition a copy each). ``in_place``: the sample may be reordered."""
    n = speeds.size
    heights = [(n - 1) * (q / 100.0) for q in qs]  # h = (n - 1) q, the position to read
    below = [min(math.floor(h), n - 1) for h in heights]
    middle = {n // 2, max(n // 2 - 1, 0)}
    part = speeds if in_place else speeds.copy()
    part.partition(sorted({*below, *(min(i + 1, n - 1) for i in below), *middle}))
    values = []
    for h, i in zip(heights, below, strict=True):
        a, b = part[i], part[min(i + 1, n - 1)]
        t, diff = h - i, b - a
        # numpy's interpolation a + (b - a) t, taken from b's side where t >= 1/2
        values.append(b - diff * (1.0 - t) if t >= 0.5 else a + diff * t)
    median = part[n // 2] if n % 2 else (part[n // 2 - 1] + part[n // 2]) / 2.0
    return np.array(values, dtype=float), float(median)


def _check_range_percentiles(percentiles) -> tuple[float, ...]:
    """Percentiles of a range: in [0, 100], each once, at least two different ones (a
    range of one percentile, or of two equal ones, has no width)."""
    qs = _check_percentiles(percentiles)
    if len(set(qs)) != len(qs) or len(qs) < 2:
        raise DomainError(
            f"percentiles must be at least two different numbers in [0, 100], each once (got "
            f"{percentiles!r}): a range needs a low and a high percentile",
            parameter="percentiles", value=percentiles,
            valid="two or more different numbers in [0, 100]")
    return qs


@_fill
def speed_range(
    s_p,
    *,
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
    sample: bool = False,
) -> SpeedRange:
    r"""Monte Carlo range of the vehicle impact speed for a measured throw distance.

    Each uncertain parameter, and the measured throw itself, is drawn from its distribution;
    every draw is solved with the exact inverse of Eqs 1-10 (:func:`pedthrow.vehicle_speed`);
    the result gives percentiles of the speed. Spreads that reach outside a parameter's domain
    are handled as the module notes say.

    Parameters
    ----------
    s_p : float or distribution
        Measured throw distance, [m]; >= 0 (a distribution: inside s_p >= 0) and at least the
        model's minimum throw for every draw.
    {spread_parameters}
    n : int, default 100000
        Number of samples, 1 <= n <= 10^7 (:data:`MAX_SAMPLES`). The percentiles' sampling
        error falls as 1/sqrt(n); 10^5 gives the 5th/95th percentiles to about 0.1 % of the
        speed for the Fig 6 spreads.
    seed : int or None, default None
        Seed of the random streams, an integer >= 0; the same seed gives the same sample (each
        parameter has its own stream). ``None`` draws a fresh seed, reported in the result.
    percentiles : sequence of float, default (5, 50, 95)
        Percentiles to report: at least two different numbers in [0, 100], each once (the
        smallest and largest are the range's ends).
    sample : bool, default False
        Also return the n sampled speeds (NaN for a draw whose speed the throw does not
        determine) and the parameter draws behind them.

    Returns
    -------
    SpeedRange
        Speeds in m/s.

    Raises
    ------
    DomainError
        For a spread outside its parameter's domain or of zero width, no spread at all, a
        sample that leaves the model's domain (f_p <= tan|phi|, a throw below the minimum
        throw; more than :data:`ILL_CONDITIONED_LIMIT` of the draws with a speed the throw
        does not determine), or ``n``, ``seed``, ``percentiles`` out of range
        (``.parameter`` names it).

    See Also
    --------
    sensitivity : derivative and one-at-a-time range per parameter.
    FIG6_SPREADS : the paper's Monte Carlo spreads.

    Notes
    -----
    Each draw solves :math:`s_p(v_{c0}; \theta, \phi, h, f_p, \mu, \alpha, m_c, m_p, x_L) =
    s_p` exactly (Eqs 1-10), so the range holds on a grade and in the sticking regime. See
    docs/model.md, 'Speed ranges: the Fig 6 spreads'.

    {references_brach_han}

    Examples
    --------
    The paper's Fig 6 spreads for an adult wrap throw of 18.78 m:

    >>> from pedthrow import speed_range, FIG6_SPREADS, Normal
    >>> r = speed_range(18.78, **FIG6_SPREADS, n=20_000, seed=1)
    >>> [round(v * 3.6, 1) for v in (r.low, r.median, r.high)]
    [46.8, 58.4, 67.0]
    >>> round(r.deterministic * 3.6, 1), r.n
    (58.4, 20000)

    The measured throw's own uncertainty goes in the same way:

    >>> r = speed_range(Normal(18.78, 0.5), f_p=Normal(0.74, 0.03), n=20_000, seed=1)
    >>> r.spreads["s_p"], r.spreads["f_p"]
    ('N(18.78, 0.5)', 'N(0.74, 0.03)')
    """
    n = _check_n(n)
    seed = _check_seed(seed)
    qs = _check_range_percentiles(percentiles)
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    nominal, spreads, deterministic = _nominal_case(s_p, collision, given)

    drawn = {}
    truncated = {}
    for name in _STREAMS:
        if name in spreads:
            drawn[name], redrawn = _draw(name, spreads[name], n, seed)
            if redrawn:
                truncated[name] = redrawn
    sampled, speeds, ill_conditioned = _solve_sample(
        "the Monte Carlo sample", drawn, nominal, collision, n)
    kept = speeds.size
    shift = float(speeds[0])
    deviation = speeds - shift  # moments of shifted data: exact when all speeds agree
    at, median = _order_statistics(speeds, qs, in_place=not sample or ill_conditioned > 0)
    return SpeedRange(
        low=float(at[int(np.argmin(qs))]),
        median=median,
        high=float(at[int(np.argmax(qs))]),
        percentiles=qs,
        speeds=at,
        deterministic=float(deterministic),
        mean=float(shift + np.mean(deviation)),
        sd=float(np.std(deviation, ddof=1)) if kept > 1 else 0.0,
        n=n,
        seed=seed,
        truncated=MappingProxyType(truncated),
        spreads=MappingProxyType({k: str(v) for k, v in spreads.items()}),
        sample=sampled if sample else None,
        draws=MappingProxyType(drawn) if sample else None,
        ill_conditioned=ill_conditioned,
    )


def _require_a_spread(spreads: dict) -> None:
    if not spreads:
        raise DomainError(
            "a speed range needs at least one spread: give the throw or a parameter a "
            "distribution (Normal, TruncatedNormal, Uniform) of width > 0",
            parameter="spread", valid="at least one distribution of width > 0")


class SensitivityRow(NamedTuple):
    """Sensitivity of the reconstructed speed to one parameter (speeds in m/s).

    Attributes
    ----------
    parameter : str
        The parameter's name (``"s_p"`` for the measured throw).
    value : float
        The case's value of the parameter, in its core unit (m, kg, deg or -).
    derivative : float
        d v_c0 / d parameter at the case's values, [m/s per unit of the parameter]; NaN where
        neither side of the difference stays in the model's domain.
    elasticity : float
        (value / v_c0) d v_c0 / d parameter: % change of speed per % change of the parameter;
        NaN where it is undefined: at v_c0 = 0 (a throw at the minimum throw), where the
        derivative is NaN, or where the ratio is beyond floating point.
    low, high : float
        The parameter's low and high value: its distribution's quantiles at ``levels``; NaN for
        a fixed parameter.
    speed_low, speed_high : float
        Speed with the parameter at ``low`` / ``high`` and every other at its case value, [m/s].
    """

    parameter: str
    value: float
    derivative: float
    elasticity: float
    low: float
    high: float
    speed_low: float
    speed_high: float


class Sensitivity(NamedTuple):
    """Speed at the case's values and one :class:`SensitivityRow` per numeric parameter.

    Returned by :func:`sensitivity`.

    Attributes
    ----------
    speed : float
        Vehicle speed at the case's values, [m/s].
    levels : (float, float)
        The percentiles of ``low`` and ``high`` in the rows.
    rows : tuple of SensitivityRow
        In the order s_p, theta, phi, h, f_p, (mu), alpha, m_c, m_p, (x_L).
    """

    speed: float
    levels: tuple[float, float]
    rows: tuple[SensitivityRow, ...]

    def row(self, parameter: str) -> SensitivityRow:
        """The row of ``parameter``.

        Raises
        ------
        KeyError
            For a parameter without a row (the bilinear x_L, or mu when it follows f_p).
        """
        for r in self.rows:
            if r.parameter == parameter:
                return r
        raise KeyError(parameter)


_SENSITIVITY_ORDER = ("s_p", "theta", "phi", "h", "f_p", "mu", "alpha", "m_c", "m_p", "x_L")
_STEP = 6e-6  # ~ cube root of machine epsilon: balances truncation and rounding error


@_fill
def sensitivity(
    s_p,
    *,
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
    levels: tuple[float, float] = (5.0, 95.0),
) -> Sensitivity:
    """Sensitivity of the reconstructed vehicle speed to each parameter at the case's values.

    Arguments are those of :func:`speed_range` (numbers or distributions); a distribution's
    case value is its mean (Normal, TruncatedNormal) or midpoint (Uniform).

    Parameters
    ----------
    s_p : float or distribution
        Measured throw distance, [m].
    {spread_parameters}
    levels : (float, float), default (5, 95)
        Percentiles of a distribution taken as the parameter's low and high value, low < high,
        in [0, 100] (``(0, 100)`` gives a Uniform's bounds).

    Returns
    -------
    Sensitivity

    Raises
    ------
    DomainError
        For parameters or spreads outside the domain, or ``levels`` out of range.

    See Also
    --------
    speed_range : the joint range over every spread at once.

    Notes
    -----
    ``derivative`` is a central difference of the exact inverse :func:`pedthrow.vehicle_speed`
    with step 6e-6 max(abs(p), 1) (one-sided at a domain edge such as h = 0); at a kink of the
    model (the ends of the bilinear x_L ramp of Fig 3, the onset of sticking at ground impact)
    it is the mean of the two one-sided slopes. ``speed_low`` / ``speed_high`` are the
    one-at-a-time range some peer tools report: the parameter at its low and high value, every
    other at its case value; it ignores the combination of spreads. ``mu=None`` follows ``f_p``
    (Table 1), so the ``f_p`` row includes its effect through mu; ``mu`` gets its own row only
    when given. The bilinear x_L has no row.

    Examples
    --------
    >>> from pedthrow import sensitivity, Uniform, Normal
    >>> s = sensitivity(18.78, f_p=Uniform(0.7, 0.8), theta=Normal(5.9, 1.0))
    >>> r = s.row("s_p")
    >>> round(r.derivative, 3)          # m/s per m of throw
    0.448
    >>> r = s.row("f_p")
    >>> round(r.speed_low * 3.6, 1), round(r.speed_high * 3.6, 1)
    (54.6, 57.2)
    """
    lv = _check_percentiles(levels)
    if len(lv) != 2 or not lv[0] < lv[1]:
        raise DomainError(f"levels must be two percentiles, low < high (got {levels!r})",
                          parameter="levels", value=levels,
                          valid="two percentiles in [0, 100], low < high")
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    nominal, spreads = _split(s_p, given)
    case = resolve_parameters(collision, **{k: nominal[k] for k in given})
    tie_mu = mu is None  # mu follows f_p
    case_s_p = nominal["s_p"]

    def speed_with(name: str, value, errors: str = "raise") -> np.ndarray:
        p = dict(case)
        s = case_s_p
        if name == "s_p":
            s = value
        else:
            p[name] = value
            if name == "f_p" and tie_mu:
                p["mu"] = value
        return vehicle_speed(s, collision=collision, errors=errors, **p)

    v0 = float(vehicle_speed(case_s_p, collision=collision, **case))
    rows = []
    for name in _SENSITIVITY_ORDER:
        if name == "mu" and tie_mu:
            continue
        x = case_s_p if name == "s_p" else case[name]
        if isinstance(x, BilinearXL):
            continue
        x = float(x)
        dom = PARAMETER_DOMAINS[name]
        step = _STEP * max(abs(x), 1.0)
        # A side of the difference is used where the case stays in the model's domain: the
        # parameter's own range (h = 0) and the rules it shares with the others (a throw at
        # the minimum throw has no speed below it; f_p against the grade). Central where
        # both sides are, else one-sided.
        v_minus, v_plus = (float(v) for v in speed_with(
            name, np.array([x - step, x + step]), errors="nan"))
        if math.isfinite(v_minus) and math.isfinite(v_plus):
            derivative = (v_plus - v_minus) / (2 * step)
        elif math.isfinite(v_plus):
            derivative = (v_plus - v0) / step
        elif math.isfinite(v_minus):
            derivative = (v0 - v_minus) / step
        else:
            derivative = math.nan
        with np.errstate(all="ignore"):
            elasticity = float(Scaled.of(derivative) * x / v0) if v0 > 0 else math.nan
        if not math.isfinite(elasticity) or 0 < abs(elasticity) < _TINY:
            elasticity = math.nan  # beyond floating point (a speed close to 0): undefined
        if name in spreads:
            with np.errstate(all="ignore"):
                low, high = (float(q) for q in _as_sampled(
                    name, spreads[name])._uniforms_to_values(np.array(lv) / 100.0))
            if not (math.isfinite(low) and math.isfinite(high)):
                raise DomainError(
                    f"{name} ~ {spreads[name]} has no finite quantile at levels {lv}: use "
                    "levels inside (0, 100) for an unbounded distribution (or a spread "
                    f"whose quantiles are within +-{HUGE:.3g})",
                    parameter="levels", related=(name,), value=levels,
                    valid="levels inside (0, 100) for an unbounded distribution",
                )
            low, high = (float(_interior(np.array(q), dom)) for q in (low, high))
            speed_low, speed_high = (float(v) for v in speed_with(name, np.array([low, high])))
        else:
            low = high = speed_low = speed_high = math.nan
        rows.append(
            SensitivityRow(name, x, derivative, elasticity, low, high, speed_low, speed_high)
        )
    return Sensitivity(v0, (lv[0], lv[1]), tuple(rows))


# -- a stored design: the same sample in the core and in a spreadsheet ----------------------
DESIGN_NAMES = ("s_p", "theta", "phi", "h", "f_p", "mu", "alpha", "x_L", "m_c", "m_p")
"""The inputs a stored design has a column for: the throw and every model parameter but g."""

_U_MIN = 2.0**-53
_U_MAX = 1.0 - 2.0**-53


def latin_hypercube(n: int, names: Sequence[str] = DESIGN_NAMES, seed: int = 1
                    ) -> Mapping[str, np.ndarray]:
    """A Latin hypercube of standard uniforms: n rows, one column per name in ``names``.

    Each column holds one value in each of the n strata ((i, i + 1)/n, i = 0 ... n - 1), in
    a random order: ``u = (permutation + U)/n`` with ``U`` uniform on [0, 1), clipped into
    [2^-53, 1 - 2^-53] so that every value has a finite normal quantile. Each name draws
    from its own stream of ``seed`` (as in :func:`speed_range`), so a column does not depend
    on which other names are in the design. Written as plain numbers into a sheet, the design
    lets built-in spreadsheet formulas (``NORM.S.INV``) and :func:`speed_range_on_design` map
    the same uniforms to the same draws: the two ranges can be compared exactly.

    Parameters
    ----------
    n : int
        Number of rows (draws), >= 1.
    names : sequence of str
        Inputs to make columns for: ``"s_p"`` (the throw) and model parameters
        (:data:`DESIGN_NAMES`, the default).
    seed : int
        Seed, >= 0. The same seed gives the same design (same numpy version).

    Returns
    -------
    Mapping[str, ndarray]
        name -> the n uniforms of its column.

    Examples
    --------
    >>> u = latin_hypercube(4, ("f_p",), seed=1)["f_p"]
    >>> sorted((u * 4).astype(int).tolist())          # one value in each quarter
    [0, 1, 2, 3]
    """
    n = _check_n(n)
    seed = _check_seed(seed)
    if seed is None or isinstance(names, str):
        raise DomainError(
            "latin_hypercube needs a seed (an integer >= 0) and a sequence of names",
            parameter="names" if isinstance(names, str) else "seed",
            valid="a seed >= 0 and a sequence of input names")
    columns = {}
    for name in names:
        if name not in _STREAMS or name == "g":
            raise DomainError(f"latin_hypercube: {name!r} is not an input a design can hold "
                              f"(one of {', '.join(DESIGN_NAMES)})",
                              parameter="names", value=name, valid=", ".join(DESIGN_NAMES))
        if name in columns:
            raise DomainError(f"latin_hypercube: {name!r} given twice", parameter="names",
                              value=name, valid="distinct names")
        rng = _stream(seed, name)
        order = rng.permutation(n)
        columns[name] = np.clip((order + rng.random(n)) / n, _U_MIN, _U_MAX)
    return MappingProxyType(columns)


def _design_values(name: str, dist: Distribution, u: np.ndarray) -> tuple[np.ndarray, int]:
    """The draws of ``dist`` at the design's uniforms ``u`` by the inverse CDF of the
    distribution the sample follows (a Normal reaching outside the domain is truncated to
    it, :func:`_as_sampled`), and how many points the untruncated normal would have put
    outside the domain."""
    dom = PARAMETER_DOMAINS[name]
    sampled = _as_sampled(name, dist)
    outside = 0
    if sampled is not dist:
        plain = dist._uniforms_to_values(u)
        outside = int(np.count_nonzero((plain < dom.low) | (plain > dom.high)
                                       | ((plain == dom.low) & dom.low_open)
                                       | ((plain == dom.high) & dom.high_open)))
    return _interior(sampled._uniforms_to_values(u), dom), outside


def _design_columns(design, spreads) -> dict[str, np.ndarray]:
    """The design's columns as float arrays, checked: one length n >= 1, real numbers in
    (0, 1), a column for every spread parameter, and no column that is not used -- unless
    the design is a stored one, a column for every input (:data:`DESIGN_NAMES`) from which
    each case takes the columns of its spreads."""
    if not isinstance(design, Mapping) or not design:
        raise DomainError("design must be a mapping of parameter name -> uniforms in (0, 1)",
                          parameter="design", valid="a mapping name -> uniforms in (0, 1)")
    columns = {}
    for name, values in design.items():
        if name not in DESIGN_NAMES:
            raise DomainError(f"design[{name!r}] is not an input a design can hold (one of "
                              f"{', '.join(DESIGN_NAMES)})", parameter="design", value=name,
                              valid=", ".join(DESIGN_NAMES))
        try:
            u = as_real("design", values)
        except FormError:
            raise FormError(f"design[{name!r}] must be real numbers in (0, 1), not text or "
                            "other values", parameter="design", related=(name,),
                            valid="uniforms in (0, 1)") from None
        if u.ndim != 1 or not u.size or not np.all((u > 0) & (u < 1)):
            raise DomainError(f"design[{name!r}] must be a 1-D column of numbers in (0, 1)",
                              parameter="design", valid="uniforms in (0, 1)")
        columns[name] = u
    if len({u.size for u in columns.values()}) != 1:
        raise DomainError("the design's columns differ in length", parameter="design",
                          valid="columns of one length")
    missing = sorted(set(spreads) - set(columns))
    if missing:
        raise DomainError(f"the design has no column for {', '.join(missing)}, given a spread",
                          parameter="design", related=tuple(missing),
                          valid="a column for every parameter with a spread")
    unused = [name for name in columns if name not in spreads]
    if unused and set(columns) != set(DESIGN_NAMES):
        raise DomainError(
            f"the design has a column for {', '.join(unused)}, given no spread: give "
            f"{'it' if len(unused) == 1 else 'them'} a distribution, or leave the column out "
            "(only a stored design, a column for every input, may hold unused columns)",
            parameter="design", related=tuple(unused),
            valid="the columns of the spreads, or a column for every input (DESIGN_NAMES)")
    return columns


def speed_range_on_design(
    s_p,
    design: Mapping[str, Sequence[float]],
    *,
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
    percentiles: Sequence[float] = (5.0, 50.0, 95.0),
    sample: bool = False,
) -> SpeedRange:
    """The speed range of :func:`speed_range` on a stored design instead of random draws.

    Row i of ``design`` (e.g. :func:`latin_hypercube`, or the columns read back from a
    workbook) gives each spread parameter the value at its uniform ``design[name][i]``: the
    inverse CDF of its distribution (``mean + sd * ndtri(u)`` for a Normal; a Normal with
    some mass outside the parameter's domain, at most :data:`AUTO_TRUNCATION_LIMIT`, by the
    inverse CDF of the normal truncated to the domain instead of redrawing; the truncated
    normal's inverse CDF; ``low + (high - low) u`` for a Uniform). Every row is solved with
    the exact inverse of Eqs 1-10 and the percentiles are numpy's (linear interpolation, as
    a spreadsheet's ``PERCENTILE``). Spreads are checked as in :func:`speed_range`.

    Parameters
    ----------
    s_p, collision, theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L, g
        As for :func:`speed_range`.
    design : Mapping[str, sequence of float]
        name -> uniforms in (0, 1) (real numbers, not text), all columns of one length
        n <= 10^7; a column for every parameter given a distribution and no other, or a
        stored design with a column for every input (:data:`DESIGN_NAMES`, as
        :func:`latin_hypercube` makes it by default), of which the spreads' columns are
        used.
    percentiles : sequence of float
        At least two different numbers in [0, 100], each once. Default 5, 50, 95.
    sample : bool
        Return the n speeds and the draws behind them, row by row as in ``design`` (NaN
        for a row whose speed the throw does not determine).

    Returns
    -------
    SpeedRange
        Speeds in m/s; ``seed`` is None (the design carries the sample), ``truncated``
        counts, per truncated Normal, the rows the untruncated normal would have put outside
        the domain.

    Examples
    --------
    The paper's Fig 6 spreads on a 2,000-row design (the random :func:`speed_range` with
    10^6 draws gives 46.7, 58.4, 67.0 km/h):

    >>> u = latin_hypercube(2000, seed=1)
    >>> r = speed_range_on_design(18.78, u, **FIG6_SPREADS)
    >>> [round(v * 3.6, 1) for v in (r.low, r.median, r.high)]
    [46.5, 58.3, 67.0]
    """
    qs = _check_range_percentiles(percentiles)
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    nominal, spreads, deterministic = _nominal_case(s_p, collision, given)
    columns = _design_columns(design, spreads)
    n = next(iter(columns.values())).size
    drawn, truncated = {}, {}
    for name, dist in spreads.items():
        drawn[name], outside = _design_values(name, dist, columns[name])
        if outside:
            truncated[name] = outside
    sampled, speeds, ill_conditioned = _solve_sample(
        "the design's sample", drawn, nominal, collision, n)
    at = np.percentile(speeds, qs)
    return SpeedRange(
        low=float(at[int(np.argmin(qs))]),
        median=float(np.median(speeds)),
        high=float(at[int(np.argmax(qs))]),
        percentiles=qs,
        speeds=at,
        deterministic=float(deterministic),
        mean=float(np.mean(speeds)),
        sd=float(np.std(speeds, ddof=1)) if speeds.size > 1 else 0.0,
        n=n,
        seed=None,
        truncated=MappingProxyType(truncated),
        spreads=MappingProxyType({k: str(v) for k, v in spreads.items()}),
        sample=sampled if sample else None,
        draws=MappingProxyType(drawn) if sample else None,
        ill_conditioned=ill_conditioned,
    )
