"""The spreads of a parameter: Normal, TruncatedNormal and Uniform, and their text form.

A parameter of :func:`pedthrow.speed_range`, :func:`pedthrow.reconstruct` or
:func:`pedthrow.validate` is either fixed (a plain number, or ``None`` for the collision
preset) or one of

* :class:`Normal` ``(mean, sd)``
* :class:`TruncatedNormal` ``(mean, sd, low, high)`` -- a normal restricted to [low, high]
* :class:`Uniform` ``(low, high)``

all drawn by inverse CDF from uniforms (vectorized, no rejection loops).
:func:`parse_distribution` reads the text forms ``"N(0.8, 0.2)"``,
``"TN(0.8, 0.2, 0.7, 0.9)"``, ``"U(0.7, 0.8)"`` and ``"0.74"`` for the Excel and CLI layers.
A spread must stay within its parameter's domain (:data:`PARAMETER_DOMAINS`); a
:class:`Normal` with at most :data:`AUTO_TRUNCATION_LIMIT` of its mass outside is truncated
to it (see :mod:`pedthrow.uncertainty`, 'Domains').
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from scipy.special import ndtr, ndtri

from ._docstrings import filler
from ._scaled import HUGE
from .domain import DOMAINS, MEASURED_THROW, DomainError, FormError

__all__ = [
    "AUTO_TRUNCATION_LIMIT",
    "MAX_SAMPLES",
    "PARAMETER_DOMAINS",
    "Distribution",
    "Normal",
    "TruncatedNormal",
    "Uniform",
    "parse_distribution",
]

AUTO_TRUNCATION_LIMIT = 1e-3
"""Largest probability mass of a :class:`Normal` outside its parameter's domain that is
truncated automatically (see :mod:`pedthrow.uncertainty`, 'Domains'); more is an error."""

MAX_SAMPLES = 10**7
"""Most samples of a range or a design. 10^7 draws give percentiles with a sampling error
near 1e-4 of the speed for the Fig 6 spreads (it falls as 1/sqrt(n)); the draws, their speeds
and the solver's arrays take about 100 bytes a draw, 1 GB at 10^7 (the calculator's
``--samples`` stops there too). More would only exhaust the memory."""


PARAMETER_DOMAINS = MappingProxyType({**DOMAINS, "s_p": MEASURED_THROW})
"""Domain of each parameter, for the checks on its distribution: the core's table
(:data:`pedthrow.domain.DOMAINS`), with the measured throw bounded below by 0."""

_fill = filler(
    raises_spread="""\
Raises
------
DomainError
    For impossible numbers (``.parameter`` is ``"spread"``); its subclass
    :class:`~pedthrow.domain.FormError` for a value that is not a real number.""",
    scaled="""\
Parameters
----------
factor : float
    The unit's factor, e.g. 0.3048 from ft to m (a negative factor swaps the bounds).

Returns
-------
The distribution of the same class.""",
)
"""The docstring texts the three distributions share (:mod:`pedthrow._docstrings`): their
refusal, and the arguments and result of ``scaled``."""


def _check_real(name: str, value) -> float:
    """One finite real number for a distribution's argument ``name`` ("Normal sd", ...)."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise FormError(f"{name} must be a real number (got {value!r})", parameter="spread",
                        value=value, valid="a real number")
    value = float(value)
    if not math.isfinite(value):
        raise DomainError(f"{name} must be finite (got {value!r})", parameter="spread",
                          value=value, valid="a finite number")
    return value


def _std_truncnorm_ppf(u: np.ndarray, a: float, b: float) -> np.ndarray:
    """Inverse CDF of the standard normal truncated to [a, b], for uniforms u in [0, 1).

    Computed in the lower tail (by reflection when a >= 0) so that far tails keep their
    precision."""
    if a >= 0:
        return -_std_truncnorm_ppf(1.0 - u, -b, -a)
    Fa, Fb = ndtr(a), ndtr(b)
    x = ndtri(Fa + u * (Fb - Fa))
    return np.clip(x, a, b)


@dataclass(frozen=True)
@_fill
class Normal:
    """Normal distribution N(mean, sd) of a parameter, in the parameter's unit.

    Parameters
    ----------
    mean : float
        Mean, finite.
    sd : float
        Standard deviation, finite and >= 0; ``sd = 0`` gives the fixed value ``mean``.

    {raises_spread}

    See Also
    --------
    TruncatedNormal : a normal restricted to [low, high].
    speed_range : takes it as a parameter's value.

    Notes
    -----
    A normal with at most :data:`AUTO_TRUNCATION_LIMIT` (0.1 %) of its probability outside its
    parameter's domain is truncated to the domain when drawn (the Fig 6 f_p ~ N(0.80, 0.20)
    has 3e-5 below 0); more is an error.

    Examples
    --------
    >>> from pedthrow import Normal
    >>> str(Normal(0.8, 0.2)), Normal(0.8, 0.2).nominal
    ('N(0.8, 0.2)', 0.8)
    """

    mean: float
    sd: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "mean", _check_real("Normal mean", self.mean))
        object.__setattr__(self, "sd", _check_real("Normal sd", self.sd))
        if self.sd < 0:
            raise DomainError(f"Normal sd must be >= 0 (got {self.sd!r})", parameter="spread",
                              value=self.sd, valid="sd >= 0")

    @property
    def nominal(self) -> float:
        """The case's value: the mean."""
        return self.mean

    @_fill
    def scaled(self, factor: float) -> Normal:
        """The same distribution in another unit: every value multiplied by ``factor``.

        {scaled}

        Examples
        --------
        >>> from pedthrow import Normal
        >>> str(Normal(60.0, 2.0).scaled(0.3048))        # a throw in ft, in m
        'N(18.288, 0.6096)'
        """
        return Normal(*_in_unit(self, factor, self.mean, self.sd))

    def ppf(self, q) -> np.ndarray:
        """Quantile at probability ``q``, 0 < q < 1 (array_like), in the parameter's unit.

        Raises :class:`~pedthrow.DomainError` for ``q`` outside (0, 1) (``.parameter``
        ``"q"``: the quantiles at 0 and 1 are infinite) or a quantile beyond floating point
        (``"spread"``)."""
        return _quantiles(self, q, open_ends=self.sd > 0)

    def _uniforms_to_values(self, u: np.ndarray) -> np.ndarray:
        if self.sd == 0:
            return np.full(np.shape(u), self.mean)
        return self.mean + self.sd * ndtri(u)

    def __str__(self) -> str:
        return f"N({self.mean:g}, {self.sd:g})"


@dataclass(frozen=True)
@_fill
class TruncatedNormal:
    """Normal N(mean, sd) restricted to [low, high] and renormalised, in the parameter's unit.

    Parameters
    ----------
    mean : float
        Mean of the untruncated normal (the mode), finite, low <= mean <= high.
    sd : float
        Standard deviation of the untruncated normal, finite and >= 0.
    low, high : float, default -inf, inf
        Bounds, low < high; either may be infinite. They must lie inside the parameter's
        domain when drawn (a bound may sit on an edge, e.g. ``low=0`` for f_p).

    {raises_spread}

    Examples
    --------
    >>> from pedthrow import TruncatedNormal
    >>> d = TruncatedNormal(0.8, 0.2, 0.7, 0.9)
    >>> round(float(d.ppf(0.5)), 12), str(d)
    (0.8, 'TN(0.8, 0.2, 0.7, 0.9)')
    """

    mean: float
    sd: float
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self) -> None:
        object.__setattr__(self, "mean", _check_real("TruncatedNormal mean", self.mean))
        object.__setattr__(self, "sd", _check_real("TruncatedNormal sd", self.sd))
        for name in ("low", "high"):
            value = getattr(self, name)
            if isinstance(value, bool) or value is None or not np.isscalar(value):
                raise FormError(f"TruncatedNormal {name} must be a real number (got {value!r})",
                                parameter="spread", value=value, valid="a real number")
            value = float(value)
            if math.isnan(value):
                raise DomainError(f"TruncatedNormal {name} must not be NaN",
                                  parameter="spread", value=value, valid="a number")
            object.__setattr__(self, name, value)
        if self.sd < 0:
            raise DomainError(f"TruncatedNormal sd must be >= 0 (got {self.sd!r})",
                              parameter="spread", value=self.sd, valid="sd >= 0")
        if not self.low < self.high:
            raise DomainError(
                f"TruncatedNormal needs low < high (got low = {self.low!r}, high = {self.high!r})",
                parameter="spread", valid="low < high",
            )
        if not self.low <= self.mean <= self.high:
            raise DomainError(
                f"TruncatedNormal mean must lie in [low, high] (got mean = {self.mean!r}, "
                f"low = {self.low!r}, high = {self.high!r})",
                parameter="spread", valid="low <= mean <= high",
            )

    @property
    def nominal(self) -> float:
        """The case's value: the mean of the untruncated normal (the mode)."""
        return self.mean

    @_fill
    def scaled(self, factor: float) -> TruncatedNormal:
        """The same distribution in another unit: every value multiplied by ``factor``.

        {scaled}

        Examples
        --------
        >>> from pedthrow import TruncatedNormal
        >>> str(TruncatedNormal(3.0, 0.5, 2.0, 4.0).scaled(0.3048))   # a height in ft, in m
        'TN(0.9144, 0.1524, 0.6096, 1.2192)'
        """
        mean, sd, low, high = _in_unit(self, factor, self.mean, self.sd, self.low, self.high)
        lo, hi = sorted((low, high))
        return TruncatedNormal(mean, sd, lo, hi)

    def ppf(self, q) -> np.ndarray:
        """Quantile at probability ``q``, 0 <= q <= 1 (array_like), in the parameter's unit.

        Raises :class:`~pedthrow.DomainError` for ``q`` outside [0, 1] or at an unbounded
        end (``.parameter`` ``"q"``), or a quantile beyond floating point (``"spread"``)."""
        return _quantiles(self, q, open_ends=False)

    def _uniforms_to_values(self, u: np.ndarray) -> np.ndarray:
        if self.sd == 0:
            return np.full(np.shape(u), self.mean)
        a = (self.low - self.mean) / self.sd
        b = (self.high - self.mean) / self.sd
        return np.clip(self.mean + self.sd * _std_truncnorm_ppf(u, a, b), self.low, self.high)

    def __str__(self) -> str:
        return f"TN({self.mean:g}, {self.sd:g}, {self.low:g}, {self.high:g})"


@dataclass(frozen=True)
@_fill
class Uniform:
    """Uniform distribution on [low, high], in the parameter's unit.

    Parameters
    ----------
    low, high : float
        Bounds, finite, low <= high (``low == high``: the fixed value).

    {raises_spread}

    Examples
    --------
    >>> from pedthrow import Uniform
    >>> Uniform(0.7, 0.8).nominal, str(Uniform(0.7, 0.8))
    (0.75, 'U(0.7, 0.8)')
    """

    low: float
    high: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "low", _check_real("Uniform low", self.low))
        object.__setattr__(self, "high", _check_real("Uniform high", self.high))
        if not self.low <= self.high:
            raise DomainError(
                f"Uniform needs low <= high (got low = {self.low!r}, high = {self.high!r})",
                parameter="spread", valid="low <= high",
            )

    @property
    def nominal(self) -> float:
        """The case's value: the midpoint."""
        return 0.5 * self.low + 0.5 * self.high  # no overflowing sum

    @_fill
    def scaled(self, factor: float) -> Uniform:
        """The same distribution in another unit: every value multiplied by ``factor``.

        {scaled}

        Examples
        --------
        >>> from pedthrow import Uniform
        >>> str(Uniform(2.0, 4.0).scaled(0.3048))        # a height in ft, in m
        'U(0.6096, 1.2192)'
        """
        lo, hi = sorted(_in_unit(self, factor, self.low, self.high))
        return Uniform(lo, hi)

    def ppf(self, q) -> np.ndarray:
        """Quantile at probability ``q``, 0 <= q <= 1 (array_like), in the parameter's unit.

        Raises :class:`~pedthrow.DomainError` for ``q`` outside [0, 1] (``.parameter``
        ``"q"``)."""
        return _quantiles(self, q, open_ends=False)

    def _uniforms_to_values(self, u: np.ndarray) -> np.ndarray:
        span = self.high - self.low
        if math.isfinite(span):
            return self.low + span * u
        # the bounds' difference overflows: the same point, halved and doubled back
        return 2.0 * (0.5 * self.low + (0.5 * self.high - 0.5 * self.low) * u)

    def __str__(self) -> str:
        return f"U({self.low:g}, {self.high:g})"


Distribution = Normal | TruncatedNormal | Uniform


def _in_unit(dist, factor: float, *values: float) -> tuple[float, ...]:
    """``values`` multiplied by ``factor`` (the sd by its magnitude), refused where the
    product is beyond floating point."""
    factor = _check_real("a unit's factor", factor)
    out = tuple(x * (abs(factor) if i == 1 and not isinstance(dist, Uniform) else factor)
                for i, x in enumerate(values))
    if any(math.isinf(y) and math.isfinite(x) for x, y in zip(values, out, strict=True)):
        raise DomainError(
            f"{dist} in the new unit (times {factor:g}) is beyond floating-point arithmetic "
            f"(above {HUGE:.3g})", parameter="spread", value=factor,
            valid=f"a spread whose values in the new unit are at most {HUGE:.3g}")
    return out


def _quantiles(dist, q, *, open_ends: bool) -> np.ndarray:
    """``dist``'s quantiles at ``q``, checked: q in [0, 1] (or (0, 1)), the result finite."""
    q = np.asarray(q, float)
    with np.errstate(invalid="ignore"):
        inside = (q > 0) & (q < 1) if open_ends else (q >= 0) & (q <= 1)
    if not np.all(inside):
        bad = float(q[~inside].flat[0]) if q.ndim else float(q)
        interval = "0 < q < 1" if open_ends else "0 <= q <= 1"
        raise DomainError(f"q must be a probability with {interval} for {dist} (got {bad!r})",
                          parameter="q", value=bad, valid=interval)
    with np.errstate(all="ignore"):
        x = dist._uniforms_to_values(q)
    if not np.all(np.isfinite(x)):
        at = float(q[~np.isfinite(x)].flat[0]) if q.ndim else float(q)
        unbounded = isinstance(dist, TruncatedNormal) and at in (0.0, 1.0) and math.isinf(
            dist.low if at == 0.0 else dist.high)
        if unbounded:
            raise DomainError(f"{dist} is unbounded: its quantile at q = {at:g} is infinite",
                              parameter="q", value=at, valid="0 < q < 1 at an unbounded end")
        raise DomainError(f"the quantile of {dist} at q = {at:g} is beyond floating-point "
                          f"arithmetic (above {HUGE:.3g})", parameter="spread", value=at,
                          valid=f"a spread whose quantiles are at most {HUGE:.3g}")
    return x


_PARSE_FORMS = {
    "n": (Normal, 2),
    "normal": (Normal, 2),
    "tn": (TruncatedNormal, 4),
    "truncnormal": (TruncatedNormal, 4),
    "truncatednormal": (TruncatedNormal, 4),
    "u": (Uniform, 2),
    "uniform": (Uniform, 2),
}
_CALL = re.compile(r"^\s*([A-Za-z_ ]+?)\s*\((.*)\)\s*$")


def parse_distribution(text: str) -> float | Distribution:
    """Read a parameter's spread from text, as the Excel and command-line layers give it.

    Parameters
    ----------
    text : str
        ``"N(mean, sd)"``, ``"TN(mean, sd, low, high)"`` (bounds may be ``inf``/``-inf``),
        ``"U(low, high)"``, or the long names ``normal``, ``truncnormal``, ``uniform`` (any
        case, blanks ignored); or a number for a fixed value.

    Returns
    -------
    float or Normal or TruncatedNormal or Uniform

    Raises
    ------
    FormError
        For text that is no such form (a :class:`~pedthrow.DomainError`; the add-in shows it
        as ``#VALUE!``).
    DomainError
        For impossible numbers in a valid form (``"N(0.8, -0.2)"``) or a non-finite fixed
        value.

    Examples
    --------
    >>> from pedthrow import parse_distribution
    >>> parse_distribution("N(0.80, 0.20)")
    Normal(mean=0.8, sd=0.2)
    >>> parse_distribution(" u(0.7,0.8) ")
    Uniform(low=0.7, high=0.8)
    >>> parse_distribution("0.74")
    0.74
    """
    forms = "a number, N(mean, sd), TN(mean, sd, low, high) or U(low, high)"
    if not isinstance(text, str):
        raise FormError(f"a distribution must be given as text: {forms} (got {text!r})",
                        parameter="spread", value=text, valid=forms)
    try:
        value = float(text)
    except ValueError:
        pass
    else:
        if not math.isfinite(value):
            raise DomainError(f"a fixed value must be finite (got {text!r})",
                              parameter="spread", value=text, valid="a finite number")
        return value
    match = _CALL.match(text)
    key = match.group(1).replace(" ", "").replace("_", "").lower() if match else None
    if key not in _PARSE_FORMS:
        raise FormError(f"cannot read {text!r} as a distribution: give {forms}",
                        parameter="spread", value=text, valid=forms)
    cls, count = _PARSE_FORMS[key]
    parts = [p.strip() for p in match.group(2).split(",")]
    try:
        args = [float(p) for p in parts]
    except ValueError:
        args = None
    if args is None or len(args) != count:
        raise FormError(f"cannot read {text!r}: {cls.__name__} takes {count} numbers ({forms})",
                        parameter="spread", value=text, valid=forms)
    return cls(*args)


