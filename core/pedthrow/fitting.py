"""Fitting the throw model to (speed, throw) test data: Eqs 22-24 and the residuals of Figs 5-6.

Three fits, as the paper made them for Tables 2 and 3:

* :func:`fit_throw_model` -- least squares of the forward model (Eqs 1-10) in throw distance,
  Eq 22:

  .. math:: Q(u, v) = \\sum_n [s_{pm}(u, v) - s_{pe}]^2                       \\quad (22)

  with (u, v) = (f_p, theta) for wrap collisions (alpha fixed) and (f_p, alpha) for forward
  projection (theta fixed), f_p bounded to 0.7-0.8 by default because Q forms a trough
  along which theta (or alpha) compensates f_p. Bounded least squares
  (:func:`scipy.optimize.least_squares`, ``trf``) started from the best points of a grid scan
  of the bounded box, so the trough's minimum is found from any data. mu follows f_p
  (the paper's mu = f_p) unless given.
* :func:`fit_reconstruction` -- the unconstrained fit of Eq 17 in speed, Eq 23:

  .. math:: Q(A, B) = \\sum_n [A\\sqrt{s_{pe} - B} - v_{c0e}]^2              \\quad (23)

  and Eq 24's check, f_p = (B - x_L)/h, of the drag factor that a fitted B implies.
* :func:`fit_feq` -- f_eq of Eq 13 by least squares of the *throw-distance* deviations from
  the index curve s_p = v_c0^2 / (2 g f_eq), as the paper did ("minimizing the sum of
  squares of deviations of each data point from the index curve", Figs 5-6 in metres).

:func:`fit_test_data` runs all three (a row of Table 2 and of Table 3).

Residuals are *model minus measured*, the sign of Eqs 22 and 23: Schneider's data, 9 of 12
points above the curves, has the negative mean deviation of Fig 6 (-1.64 m).
:func:`residual_statistics` gives their mean, standard deviation and the data of a normal
probability plot (Figs 5-6) with Blom's plotting positions (i - 3/8)/(n + 1/4).

Standard errors come from the Jacobian at the minimum, cov = s^2 (J^T J)^-1 with
s^2 = Q/(n - p). They are a linearisation: a parameter at a bound has none (NaN; the others'
are then conditional on it staying at the bound), and a nearly singular J^T J (the trough)
makes them unreliable. Each fit says so in ``notes``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from scipy.optimize import least_squares
from scipy.special import ndtri

from . import _scaled
from ._docstrings import filler
from ._scaled import Scaled
from .domain import DOMAINS, DomainError, FormError
from .parameters import PRESETS, V_MAX, G, resolve_parameters
from .reconstruction import reconstruction_coefficients
from .secondary_impact import BilinearXL
from .throw import throw_distance

__all__ = [
    "MAX_TEST_POINTS",
    "DEFAULT_FIT_BOUNDS",
    "DEFAULT_FITTED",
    "PHYSICAL_DRAG_FACTOR",
    "DragFactorCheck",
    "FeqFit",
    "ReconstructionFit",
    "ResidualStatistics",
    "TestDataFit",
    "ThrowFit",
    "UndeterminedFit",
    "fit_feq",
    "fit_reconstruction",
    "fit_test_data",
    "fit_throw_model",
    "implied_drag_factor",
    "residual_statistics",
]

DEFAULT_FITTED = MappingProxyType({"wrap": ("f_p", "theta"), "forward": ("f_p", "alpha")})
"""Parameters the paper fitted (Eq 22): (f_p, theta) for wrap, (f_p, alpha) for forward."""

DEFAULT_FIT_BOUNDS = MappingProxyType(
    {
        "f_p": (0.7, 0.8),
        "theta": (-30.0, 60.0),
        "alpha": (0.5, 2.0),
        "h": (0.0, 2.5),
        "x_L": (0.0, 5.0),
        "mu": (0.0, 1.5),
        "phi": (-20.0, 20.0),
    }
)
"""Default bounds of each fittable parameter. f_p: 0.7-0.8, as the paper constrained it (Q's
trough; Hill's mean 0.74). theta: -30 to 60 deg, wide around every wrap fit of Table 2
(4.2-35 deg). alpha: 0.5-2 around the forward fits (1.2-1.3). The others: wide physical
ranges."""

PHYSICAL_DRAG_FACTOR = (0.0, 1.5)
"""Range (low excluded, high included) of a pedestrian-ground drag factor that Eq 24's check
accepts as physical. A drag factor <= 0 is meaningless (the paper's Kramer example,
f_p = -0.69); measured values lie between about 0.45 and 0.8 (Fricke, Bratten, Hill), and a
value above 1.5 would be a grip no sliding body on a road has."""

FITTABLE = ("theta", "phi", "h", "f_p", "mu", "alpha", "x_L")
"""The model parameters :func:`fit_throw_model` can fit; their domains are the core's
(:data:`pedthrow.domain.DOMAINS`)."""
_GRID_POINTS = {1: 41, 2: 21, 3: 9}
_TROUGH_CORRELATION = 0.99
_STARTS = 3


class ResidualStatistics(NamedTuple):
    """Residual statistics as the paper reports them (Figs 5-6), in the residuals' unit.

    Returned by :func:`residual_statistics` and in the ``statistics`` of every fit. Normal
    residuals plot as a straight line through (0, mean) of slope sd: ``sorted_residuals``
    against ``normal_quantiles``.

    Attributes
    ----------
    n : int
        Number of residuals.
    mean : float
        Mean residual (the paper's "mean (50% probability point)").
    sd : float
        Sample standard deviation (n - 1); NaN for one residual.
    rms : float
        Root mean square.
    sorted_residuals : ndarray
        The residuals in increasing order.
    probabilities : ndarray
        Blom's plotting positions (i - 3/8)/(n + 1/4), i = 1..n.
    normal_quantiles : ndarray
        Standard normal quantiles of ``probabilities``.
    """

    n: int
    mean: float
    sd: float
    rms: float
    sorted_residuals: np.ndarray
    probabilities: np.ndarray
    normal_quantiles: np.ndarray


def residual_statistics(residuals) -> ResidualStatistics:
    r"""Mean, standard deviation and normal-probability-plot data of residuals (Figs 5-6).

    Parameters
    ----------
    residuals : array_like of float
        At least one finite value, in any unit (flattened).

    Returns
    -------
    ResidualStatistics

    Raises
    ------
    DomainError
        For no values, or a value that is NaN or infinite; for residuals whose standard
        deviation or root mean square is beyond floating point (above 1.8e308).

    Notes
    -----
    The plotting positions are Blom's, :math:`p_i = (i - 3/8)/(n + 1/4)`, and the quantiles
    :math:`z_i = \Phi^{-1}(p_i)`. The sums are formed in a scale of a power of two near the
    largest residual, so no square overflows or underflows; statistics of residuals below
    2.2e-308 (subnormal numbers) are rounded to the nearest such number, possibly 0.

    Examples
    --------
    >>> from pedthrow import residual_statistics
    >>> r = residual_statistics([1.0, -1.0, 0.5, -0.5])
    >>> r.mean, round(r.sd, 4), [round(float(z), 3) for z in r.normal_quantiles]
    (0.0, 0.9129, [-1.049, -0.299, 0.299, 1.049])
    """
    x = np.asarray(residuals, dtype=float).ravel()
    if x.size == 0:
        raise DomainError("residuals must hold at least one value", parameter="residuals",
                          valid="at least one finite number")
    if not np.all(np.isfinite(x)):
        raise DomainError("residuals must be finite numbers (got NaN or inf)",
                          parameter="residuals", valid="finite numbers")
    n = x.size
    i = np.arange(1, n + 1)
    p = (i - 0.375) / (n + 0.25)
    # Scaled by an even power of two near the largest residual, so that neither the sums
    # nor the squares overflow or underflow (the same bits where they would not).
    top = float(np.max(np.abs(x)))
    k = 2 * (math.frexp(top)[1] // 2) if top > 0 else 0
    with np.errstate(all="ignore"):
        y = np.ldexp(x, -k)
        mean = float(np.ldexp(np.mean(y), k))
        sd = float(np.ldexp(np.std(y, ddof=1), k)) if n > 1 else math.nan
        rms = float(np.ldexp(np.sqrt(np.mean(y * y)), k))
    if not all(math.isfinite(z) for z in (mean, rms, 0.0 if n == 1 else sd)):
        raise DomainError(
            f"the residuals are too large for their statistics in floating-point arithmetic "
            f"(their spread is above {_scaled.HUGE:.3g})",
            parameter="residuals", valid=f"residuals whose spread is at most {_scaled.HUGE:.3g}")
    return ResidualStatistics(
        n=n,
        mean=mean,
        sd=sd,
        rms=rms,
        sorted_residuals=np.sort(x),
        probabilities=p,
        normal_quantiles=ndtri(p),
    )


_MAX_TEST_THROW = 10_000.0
"""Longest throw accepted in test data, [m]: far beyond any throw at V_MAX = 150 m/s
(about 2 km with f_eq = 0.5), short of overflow in the fits' sums of squares."""


def _data(speeds, throws, *, positive_speed=False, positive_throw=False):
    """Validated 1-D float arrays of equal length (any shape of equal size is flattened)."""
    out = []
    for name, values, positive in (
        ("speeds", speeds, positive_speed),
        ("throws", throws, positive_throw),
    ):
        try:
            arr = np.asarray(values, dtype=float).ravel()
        except (TypeError, ValueError):
            raise FormError(f"{name} must be numbers (m/s for speeds, m for throws)",
                            parameter=name, valid="numbers") from None
        bad = ~np.isfinite(arr)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise DomainError(
                f"{name}[{k}] is not a finite number ({float(arr[k])!r}): test data must not "
                f"hold NaN or inf ({int(bad.sum())} such value(s))",
                parameter=name, index=k, value=float(arr[k]), valid="finite numbers",
            )
        top = V_MAX if name == "speeds" else _MAX_TEST_THROW
        neg = ((arr <= 0) if positive else (arr < 0)) | (arr > top)
        if neg.any():
            k = int(np.flatnonzero(neg)[0])
            rule = ("> 0" if positive else ">= 0") + f" and <= {top:g}"
            unit = "m/s" if name == "speeds" else "m"
            raise DomainError(f"{name}[{k}] must be {rule} {unit} (got {float(arr[k])!r})",
                              parameter=name, index=k, value=float(arr[k]),
                              valid=f"{rule} {unit}")
        out.append(arr)
    if out[0].size != out[1].size:
        raise DomainError(
            f"speeds and throws must pair up: got {out[0].size} speeds and {out[1].size} throws",
            parameter="throws", related=("speeds",), valid="as many throws as speeds",
        )
    if out[0].size == 0:
        raise DomainError("no test data: speeds and throws are empty", parameter="speeds",
                          related=("throws",), valid="at least one pair")
    if out[0].size > MAX_TEST_POINTS:
        raise DomainError(
            f"too many test data points ({out[0].size}): a fit takes at most "
            f"{MAX_TEST_POINTS:,} (is a whole column selected?)",
            parameter="speeds", related=("throws",), value=out[0].size,
            valid=f"at most {MAX_TEST_POINTS:,} data points",
        )
    return out[0], out[1]


def _covariance(J: np.ndarray, Q: float, n: int, free: np.ndarray):
    """cov = s^2 (J^T J)^-1 over the free parameters; NaN rows/columns elsewhere."""
    p = J.shape[1]
    cov = np.full((p, p), math.nan)
    notes = []
    k = int(free.sum())
    dof = n - k
    if k == 0:
        return cov, math.nan, notes
    if dof <= 0:
        notes.append(
            f"no degrees of freedom ({n} points, {k} free parameters): no standard errors"
        )
        return cov, math.nan, notes
    s2 = Q / dof
    Jf = J[:, free]
    JtJ = Jf.T @ Jf
    # Scale to unit diagonal before judging the condition: units must not matter.
    d = np.sqrt(np.diag(JtJ))
    if np.any(d == 0):
        notes.append("a fitted parameter has no effect on the residuals: no standard errors")
        return cov, s2, notes
    C = JtJ / np.outer(d, d)
    cond = np.linalg.cond(C)
    if cond > 1e12:
        notes.append(
            f"J^T J is singular to working precision (condition {cond:.2g} after scaling): "
            "the data do not determine the parameters separately; no standard errors"
        )
        return cov, s2, notes
    inv = np.linalg.inv(C) / np.outer(d, d)
    idx = np.flatnonzero(free)
    cov[np.ix_(idx, idx)] = s2 * inv
    return cov, s2, notes


def _trough_notes(names, cov) -> list[str]:
    """Flag pairs of parameters whose estimates are correlated beyond |r| = 0.99: Q forms a
    trough along which one compensates the other (the paper's finding for f_p and theta)."""
    notes = []
    sd = np.sqrt(np.diag(cov))
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if not sd[i] * sd[j] > 0:
                continue
            r = cov[i, j] / (sd[i] * sd[j])
            if math.isfinite(r) and abs(r) > _TROUGH_CORRELATION:
                notes.append(
                    f"{names[i]} and {names[j]} are correlated (r = {r:.4f}): Q forms a trough "
                    "along which one compensates the other, so each is poorly determined on "
                    "its own (see standard_errors) although the curve is well determined"
                )
    return notes


class ThrowFit(NamedTuple):
    """Least-squares fit of the forward model to test data, Eq 22 (Table 2).

    Returned by :func:`fit_throw_model` and as ``model`` of :func:`fit_test_data`.

    Attributes
    ----------
    collision : str
        ``"wrap"`` or ``"forward"``.
    parameters : tuple of str
        Names of the fitted parameters, in the order of ``values``.
    values : ndarray
        The fitted values, in each parameter's unit (deg for angles).
    standard_errors : ndarray
        From cov = s^2 (J^T J)^-1 over all fitted parameters at the fitted values (the
        linearisation ignores the bounds): how well the data alone determine each parameter.
    conditional_standard_errors : ndarray
        The same with every parameter at a bound held fixed there (NaN for those): valid only
        if the bound is taken as known. Much smaller than ``standard_errors`` along a trough.
    at_bound : ndarray of bool
        True for a parameter that sits at one of its bounds.
    bounds : tuple of (float, float)
        The bounds of each fitted parameter.
    covariance : ndarray
        cov = s^2 (J^T J)^-1 of all fitted parameters, [units of the parameters squared].
    Q : float
        Eq 22 at the minimum, [m^2].
    n : int
        Number of data points.
    residual_sd : float
        s = sqrt(Q/(n - p)), [m].
    residuals : ndarray
        Model minus measured throw distance for each data point, [m].
    statistics : ResidualStatistics
        Of ``residuals``.
    model_parameters : Mapping
        Every model parameter of the fitted model, and the collision type, for
        ``throw_distance(v, **model_parameters)``.
    A, B : float
        Eqs 18 and 16 with the fitted parameters, B with x_L averaged over the data's speeds,
        as in Table 2, [m^0.5/s] and [m].
    notes : tuple of str
        Why the standard errors may not be reliable (a parameter at a bound, a trough, no
        degrees of freedom); empty when the linearisation applies.
    """

    collision: str
    parameters: tuple[str, ...]
    values: np.ndarray
    standard_errors: np.ndarray
    conditional_standard_errors: np.ndarray
    at_bound: np.ndarray
    bounds: tuple[tuple[float, float], ...]
    covariance: np.ndarray
    Q: float
    n: int
    residual_sd: float
    residuals: np.ndarray
    statistics: ResidualStatistics
    model_parameters: Mapping
    A: float
    B: float
    notes: tuple[str, ...]

    def value(self, name: str) -> float:
        """Fitted value of parameter ``name`` (one of ``parameters``), in its unit."""
        return float(self.values[self.parameters.index(name)])

    def standard_error(self, name: str) -> float:
        """Standard error of parameter ``name`` (one of ``parameters``), ignoring the bounds."""
        return float(self.standard_errors[self.parameters.index(name)])


def _fit_bounds(fit: tuple[str, ...], bounds: Mapping | None) -> list[tuple[float, float]]:
    out = []
    bounds = dict(bounds or {})
    unknown = set(bounds) - set(fit)
    if unknown:
        raise DomainError(
            f"bounds given for parameters that are not fitted: {', '.join(sorted(unknown))}",
            parameter="bounds", valid="bounds of fitted parameters only",
        )
    for name in fit:
        lo, hi = bounds.get(name, DEFAULT_FIT_BOUNDS[name])
        lo, hi = float(lo), float(hi)
        d = DOMAINS[name]
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise DomainError(
                f"bounds of {name} must be finite with low < high (got ({lo!r}, {hi!r}))",
                parameter="bounds", related=(name,), valid="finite, low < high",
            )
        if not (d.contains_scalar(lo) and d.contains_scalar(hi)):
            raise DomainError(
                f"bounds of {name} must lie inside its domain ({d.text}); got ({lo:g}, {hi:g})",
                parameter="bounds", related=(name,), valid=d.text,
            )
        out.append((lo, hi))
    return out


def _grid_starts(residual_rows, n: int, bounds, k_starts: int) -> list[np.ndarray]:
    """The best ``k_starts`` points of a regular grid over the bounded box.

    ``residual_rows(x, rows)`` gives the residuals of the data rows ``rows`` (a slice) at the
    grid points ``x`` (shape (p, 1, G)). The sum of squares is accumulated over blocks of rows
    so that memory stays bounded (about :data:`_GRID_BLOCK` elements at a time), however many
    data points there are."""
    p = len(bounds)
    m = _GRID_POINTS.get(p, 5)
    axes = [np.linspace(lo, hi, m) for lo, hi in bounds]
    mesh = np.meshgrid(*axes, indexing="ij")
    points = np.stack([g.ravel() for g in mesh], axis=1)  # (G, p)
    x = points.T[:, None, :]
    rows = max(1, _GRID_BLOCK // points.shape[0])
    Q = np.zeros(points.shape[0])
    for start in range(0, n, rows):
        with np.errstate(all="ignore"):  # extreme fixed parameters: Q = inf, refused later
            r = residual_rows(x, slice(start, min(start + rows, n)))  # (rows, G)
            Q += np.sum(r * r, axis=0)
    Q = np.where(np.isfinite(Q), Q, np.inf)
    order = np.argsort(Q, kind="stable")
    return [points[i] for i in order[:k_starts] if np.isfinite(Q[i])]


_GRID_BLOCK = 1 << 18  # grid points x data rows evaluated at once by _grid_starts

MAX_TEST_POINTS = 100_000
"""Most test data points a fit accepts. Staged-test and reconstruction data sets hold tens to
hundreds of tests; far more is an input error (a column selected whole), and the fits' cost
grows with it."""

_fill = filler(
    test_data="""\
speeds : array_like of float
    Measured vehicle impact speeds v_c0e, [m/s]; finite, 0 <= v <= 150.
throws : array_like of float
    Measured throw distances s_pe, [m]; finite, 0 <= s <= 10000, paired element by element
    with ``speeds`` (any shape of the same size; flattened).""",
    raises_test_data="""\
Raises
------
DomainError
    For data that are not finite numbers in range, of different sizes, empty, or fewer
    than the fitted parameters (``.parameter`` is ``"speeds"`` or ``"throws"``, ``.index``
    the first offending element), and for parameters or bounds outside the model's domain.""",
)
"""The docstring texts the fits share (:mod:`pedthrow._docstrings`): the test data and
their refusal."""


@_fill
def fit_throw_model(
    speeds,
    throws,
    *,
    collision: str = "wrap",
    fit: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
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
) -> ThrowFit:
    r"""Fit model parameters to measured (speed, throw) pairs by least squares in throw, Eq 22.

    As the paper fitted the data sets of Table 2: (f_p, theta) for wrap collisions with alpha
    fixed, (f_p, alpha) for forward projection with theta fixed, f_p bounded to 0.7-0.8
    because Q forms a trough along which theta (or alpha) compensates f_p. A grid scan of the
    bounded box seeds :func:`scipy.optimize.least_squares`, so the trough's minimum is found
    from any data.

    Parameters
    ----------
    {test_data}
    collision : {"wrap", "forward"}, default "wrap"
        Preset of the fixed parameters, and of the fitted pair (:data:`DEFAULT_FITTED`).
    fit : sequence of str, optional
        Parameters to fit instead, distinct names from theta, phi, h, f_p, mu, alpha, x_L.
    bounds : mapping, optional
        ``{name: (low, high)}`` replacing :data:`DEFAULT_FIT_BOUNDS` for fitted parameters;
        finite, low < high, inside the parameter's domain.
    theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L, g : float, optional
        Fixed values of the parameters not fitted, one number each, units and ranges as in
        :func:`throw_distance` (``None``: the preset; ``mu=None`` follows f_p, fitted or not).

    Returns
    -------
    ThrowFit

    {raises_test_data}
        Also for a fixed value given for a fitted parameter, or fixed values with which the
        model has no throw inside the bounds (e.g. f_p <= tan|phi|), or with which Eq 22's
        sum of squares is beyond floating point everywhere inside them (``.parameter`` the
        first fixed parameter whose preset would make it a number).

    See Also
    --------
    fit_test_data : this fit with those of Eqs 23 and 13.

    Notes
    -----
    .. math::

        Q(u, v) = \sum_n [s_{pm}(u, v) - s_{pe}]^2                          \quad (22)

    Standard errors come from the Jacobian at the minimum, a linearisation: see ``notes``
    before quoting one (docs/model.md, 'Fits to test data: Eqs 22-24').

    {references_brach_han}

    Examples
    --------
    Data made with f_p = 0.75 and theta = 10 deg are fitted back exactly:

    >>> import numpy as np
    >>> from pedthrow import fit_throw_model, throw_distance
    >>> v = np.linspace(6.0, 20.0, 8)
    >>> s = throw_distance(v, f_p=0.75, theta=10.0)
    >>> r = fit_throw_model(v, s)
    >>> [round(float(x), 4) for x in r.values], round(r.Q, 12)
    ([0.75, 10.0], 0.0)

    With scatter, the minimum lies along the trough and f_p ends at a bound:

    >>> s = s + np.array([0.3, -0.2, 0.4, -0.5, 0.2, 0.6, -0.4, 0.1])
    >>> r = fit_throw_model(v, s)
    >>> r.parameters, r.at_bound.tolist(), round(r.value("theta"), 1)
    (('f_p', 'theta'), [True, False], 12.7)
    >>> len(r.notes)                   # at the bound; f_p and theta trade off (|r| > 0.99)
    2
    """
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    v, s, fit = _throw_fit_inputs(speeds, throws, collision, fit, given)
    box = _fit_bounds(fit, bounds)
    fixed = {k: val for k, val in given.items() if k not in fit}
    _check_fixed_inside_bounds(v, collision, fixed, fit, box)
    x, at_bound, r, Q, J = _least_squares_in_throw(v, s, collision, fixed, fit, box, given)
    return _throw_fit(collision, fit, box, fixed, v, x, at_bound, r, Q, J)


def _throw_fit_inputs(speeds, throws, collision, fit, given):
    """Eq 22's inputs checked: the data ``(v, s)`` and the fitted names as a tuple.

    Refuses the data :func:`_data` refuses, an unknown collision, fitted names that are not
    distinct names of :data:`FITTABLE`, a fixed value that is not one number or is given for
    a fitted parameter, and fewer data points than fitted parameters."""
    v, s = _data(speeds, throws)
    if collision not in PRESETS:
        resolve_parameters(collision)  # raises the error naming the collision types
    if isinstance(fit, str):
        fit = (fit,)
    fit = tuple(DEFAULT_FITTED[collision] if fit is None else fit)
    unknown = [name for name in fit if name not in FITTABLE]
    if unknown or len(set(fit)) != len(fit) or not fit:
        raise DomainError(
            f"fit must name distinct parameters from {', '.join(FITTABLE)} (got {fit!r})",
            parameter="fit", value=fit, valid=", ".join(FITTABLE),
        )
    for name, value in given.items():
        if value is not None and not isinstance(value, BilinearXL) and (
            isinstance(value, bool) or not np.isscalar(value)
        ):
            raise FormError(
                f"{name} must be one number for the whole data set (got "
                f"{type(value).__name__}): fit data sets with different fixed values separately",
                parameter=name, valid="one number",
            )
    clash = [name for name in fit if given[name] is not None]
    if clash:
        raise DomainError(f"{', '.join(clash)} is fitted: do not also give it a fixed value",
                          parameter=clash[0], related=("fit",),
                          valid="either fitted or fixed")
    n, p = v.size, len(fit)
    if n < p:
        raise DomainError(
            f"fewer data points ({n}) than fitted parameters ({p}: {', '.join(fit)})",
            parameter="speeds", related=("throws", "fit"),
            valid=f"at least {p} data points",
        )
    return v, s, fit


def _check_fixed_inside_bounds(v, collision, fixed, fit, box) -> None:
    """Validate the fixed parameters with the fitted ones at every corner of the box, before
    the search: e.g. a fixed grade that the bounded f_p cannot rest on (f_p <= tan|phi|)."""
    p = len(fit)
    middle = {name: 0.5 * (lo + hi) for name, (lo, hi) in zip(fit, box, strict=True)}
    throw_distance(v, collision=collision, **fixed, **middle)  # the fixed ones alone
    corners = np.array(np.meshgrid(*box, indexing="ij")).reshape(p, -1)
    try:
        # the parameters' domain does not depend on the speed: one speed, every corner
        throw_distance(v[:1, None], collision=collision, **fixed,
                       **{name: corners[i][None, :] for i, name in enumerate(fit)})
    except DomainError as exc:
        text = f"{exc} (with the fitted parameters inside their bounds " \
               f"{dict(zip(fit, box, strict=True))})"
        fitted = [name for name in exc.parameters if name in fit]
        if fitted:  # a corner of a fitted parameter's box is refused: its bounds are to blame
            raise DomainError(text, parameter="bounds", related=tuple(fitted),
                              value=exc.value, valid=exc.valid) from None
        raise DomainError(text, parameter=exc.parameter, related=(*exc.related, "bounds"),
                          value=exc.value, valid=exc.valid) from None


def _least_squares_in_throw(v, s, collision, fixed, fit, box, given):
    """The minimum of Eq 22 inside ``box``: :func:`scipy.optimize.least_squares` from the
    best points of a grid over the box (:func:`_grid_starts`).

    Returns the fitted values ``x`` (exactly on the bound each sits at), ``at_bound``, the
    residuals ``r``, Q and the Jacobian at ``x``; refuses a sum of squares that is beyond
    floating point (:func:`_beyond_floats`)."""

    def residual_rows(x, rows) -> np.ndarray:
        params = dict(fixed)
        params.update({name: x[i] for i, name in enumerate(fit)})
        vv, ss = v[rows], s[rows]
        if np.ndim(x[0]) != 0:
            vv, ss = vv[:, None], ss[:, None]
        return throw_distance(vv, collision=collision, errors="nan", **params) - ss

    def residual(x) -> np.ndarray:
        return residual_rows(x, slice(None))

    lo = np.array([b[0] for b in box])
    hi = np.array([b[1] for b in box])

    def beyond_floats() -> DomainError:
        return _beyond_floats(v, s, collision, fixed, fit, box, given)

    best = None
    for x0 in _grid_starts(residual_rows, v.size, box, _STARTS):
        try:
            with np.errstate(all="ignore"):
                res = least_squares(
                    residual, x0, bounds=(lo, hi), method="trf", x_scale=hi - lo,
                    ftol=1e-14, xtol=1e-14, gtol=1e-14, max_nfev=2000,
                )
        except ValueError:  # residuals or their Jacobian not finite on the way
            continue
        if math.isfinite(res.cost) and (best is None or res.cost < best.cost):
            best = res
    if best is None:
        raise beyond_floats()
    x = best.x.copy()
    tol = 1e-7 * (hi - lo)
    at_low = (best.active_mask < 0) | (x - lo <= tol)
    at_high = (best.active_mask > 0) | (hi - x <= tol)
    x = np.where(at_low, lo, np.where(at_high, hi, x))  # exactly on the bound it sits at
    at_bound = at_low | at_high
    r = residual(x)
    with np.errstate(all="ignore"):
        Q = float(np.sum(r * r))
        J = _central_jacobian(residual, x, lo, hi)
    if not (math.isfinite(Q) and np.all(np.isfinite(J))):
        raise beyond_floats()
    return x, at_bound, r, Q, J


def _throw_fit(collision, fit, box, fixed, v, x, at_bound, r, Q, J) -> ThrowFit:
    """The :class:`ThrowFit` of the minimum ``x``: the standard errors (every fitted
    parameter free, and conditional on those at a bound), the notes, and Table 2's A and B
    with the fitted values."""
    n, p = v.size, len(fit)
    cov, s2, notes = _covariance(J, Q, n, np.ones(p, bool))
    cov_cond, _, notes_cond = _covariance(J, Q, n, ~at_bound)
    notes += [note for note in notes_cond if note not in notes]
    notes += _trough_notes(fit, cov)
    for name, flag, val in zip(fit, at_bound, x, strict=True):
        if flag:
            notes.insert(
                0,
                f"{name} = {val:.6g} is at its bound: the minimum of Q lies at or beyond it, so "
                f"the standard errors are a linearisation at the bound, and the conditional "
                f"ones hold only if {name} = {val:.6g} is taken as known",
            )
    se = np.sqrt(np.clip(np.diag(cov), 0, None))
    se_cond = np.sqrt(np.clip(np.diag(cov_cond), 0, None))
    params = resolve_parameters(collision, **fixed, **{nm: float(x[i]) for i, nm in
                                                       enumerate(fit)})
    A, B = _table2_coefficients(collision, params, v)
    return ThrowFit(
        collision=collision,
        parameters=fit,
        values=np.array(x, dtype=float),
        standard_errors=se,
        conditional_standard_errors=se_cond,
        at_bound=np.asarray(at_bound, bool),
        bounds=tuple(box),
        covariance=cov,
        Q=Q,
        n=n,
        residual_sd=math.sqrt(s2) if math.isfinite(s2) else math.nan,
        residuals=r,
        statistics=residual_statistics(r),
        model_parameters=MappingProxyType({"collision": collision, **params}),
        A=A,
        B=B,
        notes=tuple(notes),
    )


def _beyond_floats(v, s, collision, fixed, fit, box, given) -> DomainError:
    """The refusal of a fit whose sum of squares (Eq 22) is not a finite number anywhere
    in the bounds: the model's throws, or their squared deviations from the data, are beyond
    floating point. Blames the first fixed parameter given whose preset makes it finite."""
    middle = {name: 0.5 * (lo + hi) for name, (lo, hi) in zip(fit, box, strict=True)}

    def finite_q(params) -> bool:
        with np.errstate(all="ignore"):
            model = throw_distance(v, collision=collision, errors="nan", **params, **middle)
            r = model - s
            return bool(np.all(np.isfinite(r)) and math.isfinite(float(np.sum(r * r))))

    blame = [name for name, value in fixed.items() if value is not None and given[name] is
             not None and finite_q({k: val for k, val in fixed.items() if k != name})]
    parameter = blame[0] if blame else "bounds"
    related = tuple(name for name, value in fixed.items() if value is not None
                    and name != parameter)
    return DomainError(
        "the model's throws with these parameters are beyond floating-point arithmetic "
        f"(Eq 22's sum of squared deviations from the data is not a number below "
        f"{_scaled.HUGE:.3g} anywhere inside the bounds {dict(zip(fit, box, strict=True))}): "
        f"check {', '.join((parameter, *related))}",
        parameter=parameter, related=(*related, "throws"),
        valid="parameters for which the model's throws are finite",
    )


def _central_jacobian(residual, x, lo, hi) -> np.ndarray:
    """Jacobian of the residuals by central differences (one-sided at a bound)."""
    cols = []
    for j in range(x.size):
        step = 1e-6 * max(hi[j] - lo[j], abs(x[j]), 1e-3)
        up = x.copy()
        dn = x.copy()
        up[j] = min(x[j] + step, hi[j])
        dn[j] = max(x[j] - step, lo[j])
        cols.append((residual(up) - residual(dn)) / (up[j] - dn[j]))
    return np.stack(cols, axis=1)


def _mean_x_L(collision: str, x_L, v: np.ndarray) -> float:
    if isinstance(x_L, BilinearXL):
        return float(np.mean(x_L(v)))
    return float(x_L)


def _table2_coefficients(collision, params, v):
    """A of Eq 18 and B of Eq 16 with x_L averaged over the data's speeds (Table 2)."""
    xl = _mean_x_L(collision, params["x_L"], v)
    c = reconstruction_coefficients(
        collision=collision, theta=params["theta"], h=params["h"], f_p=params["f_p"],
        alpha=params["alpha"], m_c=params["m_c"], m_p=params["m_p"], x_L=xl, g=params["g"],
    )
    return float(c.A), float(c.B)


class DragFactorCheck(NamedTuple):
    """Eq 24's check: the drag factor f_p = (B - x_L)/h implied by a fitted B.

    Returned by :func:`implied_drag_factor` and as ``drag_factor`` of
    :func:`fit_reconstruction`.

    Attributes
    ----------
    f_p : float
        (B - x_L)/h, [-].
    physical : bool
        True when ``physical[0] < f_p <= physical[1]`` (:data:`PHYSICAL_DRAG_FACTOR`).
    reason : str
        Why it is not physical (``""`` when it is).
    x_L, h : float
        The x_L [m] and h [m] used.
    """

    f_p: float
    physical: bool
    reason: str
    x_L: float
    h: float


@_fill
def implied_drag_factor(B, *, x_L, h, physical=PHYSICAL_DRAG_FACTOR) -> DragFactorCheck:
    r"""Eq 24, f_p = (B - x_L)/h: the drag factor a fitted B implies, flagged when not physical.

    Parameters
    ----------
    B : float
        Fitted offset of Eq 17, [m]; finite.
    x_L : float
        Travel between the primary and the secondary impact, [m]; finite and >= 0.
    h : float
        Centre-of-gravity height at launch, [m]; finite and > 0.
    physical : (float, float), default (0.0, 1.5)
        A physical f_p must be > ``low`` and <= ``high`` (:data:`PHYSICAL_DRAG_FACTOR`,
        pedthrow's range); two numbers with low < high, either may be infinite.

    Returns
    -------
    DragFactorCheck

    Raises
    ------
    DomainError
        For B, x_L or h not a finite number in its range, ``physical`` not two numbers
        with low < high, or (B - x_L)/h beyond floating point (``.parameter`` ``"h"``).

    Notes
    -----
    .. math::

        f_p = (B - x_L) / h                                                 \quad (24)

    {references_brach_han}

    Examples
    --------
    The paper's example (Kramer, adult/dummy/wrap, Table 3): B = 0.31 m with x_L = 1.0 m and
    h = 1.0 m gives f_p = -0.69, which "certainly does not make physical sense":

    >>> from pedthrow import implied_drag_factor
    >>> c = implied_drag_factor(0.31, x_L=1.0, h=1.0)
    >>> round(c.f_p, 2), c.physical
    (-0.69, False)
    """
    for name, value in (("B", B), ("x_L", x_L), ("h", h)):
        if isinstance(value, bool) or not np.isscalar(value) or not math.isfinite(float(value)):
            raise DomainError(f"{name} must be a finite number in m (got {value!r})",
                              parameter=name, value=value, valid="a finite number in m")
    B, x_L, h = float(B), float(x_L), float(h)
    if h <= 0:
        raise DomainError(f"h must be > 0 m for Eq 24 (got {h!r})", parameter="h", value=h,
                          valid="h > 0 m")
    if x_L < 0:
        raise DomainError(f"x_L must be >= 0 m (got {x_L!r})", parameter="x_L", value=x_L,
                          valid=DOMAINS["x_L"].text)
    low, high = _physical_range(physical)
    fs = (Scaled.of(B) - x_L) / h
    if fs.too_large() or fs.too_small():
        raise DomainError(
            f"f_p = (B - x_L)/h is {'too large' if fs.too_large() else 'too small'} for "
            f"floating-point arithmetic (beyond {_scaled.HUGE:.3g} or nonzero below "
            f"{_scaled.TINY:.3g}) with B = {B!r} m, x_L = {x_L!r} m, h = {h!r} m",
            parameter="h", related=("B", "x_L"),
            valid="B, x_L and h for which (B - x_L)/h is a number",
        )
    f = float(fs.value())
    if f <= low:
        reason = (f"f_p = (B - x_L)/h = {f:.3g} is <= {low:g}: B = {B:.3g} m is below "
                  f"x_L + {low:g} h, no physical drag factor gives it")
    elif f > high:
        reason = (f"f_p = (B - x_L)/h = {f:.3g} exceeds {high:g}: no pedestrian slides with "
                  "that much drag")
    else:
        reason = ""
    return DragFactorCheck(f, reason == "", reason, x_L, h)


def _physical_range(physical) -> tuple[float, float]:
    """``physical`` as (low, high): numbers with low < high (either may be infinite)."""
    try:
        low, high = (float(b) for b in physical)
        ok = not isinstance(physical, str | bytes) and not any(
            isinstance(b, bool | str | bytes) for b in physical)
    except (TypeError, ValueError):
        ok = False
    if not ok or not low < high:  # also NaN
        raise DomainError(
            f"physical must be (low, high), two numbers with low < high (got {physical!r})",
            parameter="physical", value=physical, valid="(low, high) with low < high")
    return low, high


class ReconstructionFit(NamedTuple):
    """Unconstrained least-squares fit of Eq 17 in speed, Eq 23 (Table 3).

    Returned by :func:`fit_reconstruction` and as ``reconstruction`` of :func:`fit_test_data`.

    Attributes
    ----------
    A : float
        Fitted A of v_c0 = A sqrt(s_p - B), [m^0.5/s].
    B : float
        Fitted B, [m].
    standard_errors : ndarray
        (se of A, se of B) from cov = s^2 (J^T J)^-1; NaN for B at a bound.
    covariance : ndarray
        The 2 x 2 covariance of (A, B).
    Q : float
        Eq 23 at the minimum, [(m/s)^2].
    n : int
        Number of data points.
    residual_sd : float
        sqrt(Q/(n - 2)), [m/s].
    residuals : ndarray
        Model minus measured speed for each data point, [m/s].
    statistics : ResidualStatistics
        Of ``residuals``.
    n_below_B : int
        Data points with a throw shorter than the fitted B, where Eq 17 gives no speed (the
        fit uses 0 there).
    drag_factor : DragFactorCheck
        Eq 24's check of B.
    notes : tuple of str
        B at a bound, throws below B, Eq 24's drag factor not physical.
    """

    A: float
    B: float
    standard_errors: np.ndarray
    covariance: np.ndarray
    Q: float
    n: int
    residual_sd: float
    residuals: np.ndarray
    statistics: ResidualStatistics
    n_below_B: int
    drag_factor: DragFactorCheck
    notes: tuple[str, ...]


class UndeterminedFit(DomainError):
    """The test data leave the fitted figures open: every value may be valid, but the set
    does not determine them (every speed the same, for Eq 23's A and B). Not a number out of
    its range, so the add-in shows it as ``#N/A`` where other refusals are ``#NUM!``."""


def _eq17(A, B, s):
    return A * np.sqrt(np.maximum(s - B, 0.0))


@_fill
def fit_reconstruction(
    speeds,
    throws,
    *,
    collision: str = "wrap",
    x_L=None,
    h=None,
    B_bounds: tuple[float, float] = (-math.inf, math.inf),
    physical=PHYSICAL_DRAG_FACTOR,
) -> ReconstructionFit:
    r"""Fit A and B of Eq 17, v_c0 = A sqrt(s_p - B), by least squares in speed, Eq 23.

    Unconstrained, as the paper did (Table 3). Where a fitted B exceeds a measured throw,
    Eq 17 has no speed for that point; the fit takes the model speed there as 0 (so Q stays
    continuous) and reports the count in ``n_below_B``. Table 3 prints B = 0.00 for four data
    sets, which suggests the paper bounded B >= 0 after all: pass ``B_bounds=(0, inf)`` to do
    the same.

    Parameters
    ----------
    {test_data}
    collision : {"wrap", "forward"}, default "wrap"
        Preset of ``h`` and ``x_L`` for Eq 24's check.
    x_L : float or BilinearXL, optional
        x_L for Eq 24's check, [m]; default the preset's, averaged over the data's speeds
        (Fig 3 for wrap).
    h : float, optional
        h for Eq 24's check, [m]; > 0. Default the preset's, 1.0 m (wrap) or 0.4 m (forward).
    B_bounds : (float, float), default (-inf, inf)
        Bounds of B, [m]; low < high.
    physical : (float, float), default (0.0, 1.5)
        The range of a physical drag factor for Eq 24's check.

    Returns
    -------
    ReconstructionFit

    {raises_test_data}
        Also for data of so small a scale that A, B, Q or their covariance would be beyond
        floating point (the message says so; data of a tiny but representable scale are
        fitted in units scaled by a power of two, exactly).

    See Also
    --------
    fit_test_data : this fit with those of Eqs 22 and 13.
    implied_drag_factor : Eq 24.

    Notes
    -----
    .. math::

        Q(A, B) = \sum_n [A\sqrt{s_{pe} - B} - v_{c0e}]^2                  \quad (23)

    The text's title of Table 3 names Eq 13, its footnote and Eq 23 name Eq 17; this is Eq 23
    (docs/model.md, 'Fits to test data: Eqs 22-24').

    {references_brach_han}

    Examples
    --------
    Noise-free data on Eq 17 with A = 3.83 and B = 2.05 (Table 2, Dettinger):

    >>> import numpy as np
    >>> from pedthrow import fit_reconstruction
    >>> s = np.linspace(5.0, 40.0, 6)
    >>> r = fit_reconstruction(3.83 * np.sqrt(s - 2.05), s)
    >>> round(r.A, 6), round(r.B, 6), r.drag_factor.physical
    (3.83, 2.05, True)
    """
    v, s, (b_lo, b_hi), preset = _reconstruction_fit_inputs(speeds, throws, collision, x_L, h,
                                                            B_bounds)
    kv, ks, (sv, ss, b_lo, b_hi) = _eq17_scaled(v, s, b_lo, b_hi)
    starts = _eq17_starts(sv, ss, b_lo, b_hi)
    A, B, r, Q, at_bound, J = _least_squares_in_speed(sv, ss, b_lo, b_hi, starts)
    A, B, Q, s2, r, cov, notes, below = _eq17_statistics(A, B, r, Q, at_bound, J, ss, kv, ks)
    return _reconstruction_fit(A, B, Q, s2, r, cov, notes, at_bound, below, v, collision,
                               preset, physical)


def _reconstruction_fit_inputs(speeds, throws, collision, x_L, h, B_bounds):
    """Eq 23's inputs checked: the data ``(v, s)``, the bounds of B as ``(low, high)`` and
    the preset parameters of Eq 24's check.

    Refuses the data :func:`_data` refuses, fewer than two points, data without two
    different speeds or throws (:class:`UndeterminedFit`), bounds of B that are not
    low < high, and throws all at or below the lower bound of B."""
    v, s = _data(speeds, throws)
    n = v.size
    if n < 2:
        raise DomainError(f"fewer data points ({n}) than fitted parameters (2: A, B)",
                          parameter="speeds", related=("throws",), valid="at least 2 data points")
    for name, values, other in (("speeds", v, "throws"), ("throws", s, "speeds")):
        if np.ptp(values) == 0:  # A sqrt(s - B) = v then holds along a whole curve of (A, B)
            raise UndeterminedFit(
                f"every one of the {n} {name} is {float(values[0]):g}: Eq 23 cannot "
                f"determine A and B of Eq 17 from data without different {name} (a column "
                "copied down?)", parameter=name, related=(other,), value=float(values[0]),
                valid=f"at least two different {name}")
    b_lo, b_hi = (float(b) for b in B_bounds)
    if not b_lo < b_hi or math.isnan(b_lo) or math.isnan(b_hi):
        raise DomainError(f"B_bounds must be (low, high) with low < high (got {B_bounds!r})",
                          parameter="B_bounds", value=B_bounds, valid="(low, high), low < high")
    preset = resolve_parameters(collision, x_L=x_L, h=h)
    if s.max() <= b_lo:
        raise DomainError("every throw is at or below the lower bound of B: Eq 17 has no speed",
                          parameter="throws", related=("B_bounds",),
                          valid="some throw above the lower bound of B")
    return v, s, (b_lo, b_hi), preset


def _eq17_scaled(v, s, b_lo, b_hi):
    """The data and the bounds of B in the units Eq 23 is fitted in: ``(kv, ks, (v, s, b_lo,
    b_hi))`` with speeds / 2^kv and throws / 2^ks.

    Data of a tiny scale (all speeds or all throws below 2^-20 in SI) are fitted in units
    scaled by a power of two, exactly, so that A ~ v/sqrt(s), its Jacobian and Q stay in
    floating point; ordinary data are fitted as they are (kv = ks = 0)."""
    kv, ks = _tiny_scale(v), _tiny_scale(s)
    with np.errstate(over="ignore"):
        v, s = np.ldexp(v, -kv), np.ldexp(s, -ks)
        b_lo, b_hi = float(np.ldexp(b_lo, -ks)), float(np.ldexp(b_hi, -ks))
    return kv, ks, (v, s, b_lo, b_hi)


def _eq17_starts(v, s, b_lo, b_hi) -> list[tuple[float, float]]:
    """Starts (A, B) of Eq 23's search: the straight line s = B + v^2 / A^2 (exact on
    noise-free data) and the best B of a scan with A profiled out (A is linear for fixed B).
    Refuses data that give neither."""

    def profile_A(B):
        root = np.sqrt(np.maximum(s - B, 0.0))
        denominator = np.sum(root * root)
        return float(np.sum(root * v) / denominator) if denominator > 0 else math.nan

    starts = []
    slope, intercept = math.nan, math.nan
    if np.ptp(v * v) > 0:
        try:
            slope, intercept = np.polyfit(v * v, s, 1)
        except np.linalg.LinAlgError:  # degenerate data: the scan below still runs
            pass
    if slope > 0 and b_lo <= intercept < min(b_hi, s.max()):
        starts.append((1.0 / math.sqrt(slope), intercept))
    span = max(float(np.ptp(s)), 1.0)
    grid = np.linspace(max(b_lo, s.min() - 2 * span), min(b_hi, s.max()) - 1e-9 * span, 401)
    grid = grid[np.isfinite(grid)]
    q_scan = []
    for B in grid:
        A = profile_A(B)
        q_scan.append(np.sum((_eq17(A, B, s) - v) ** 2) if math.isfinite(A) and A > 0
                      else math.inf)
    if q_scan and math.isfinite(min(q_scan)):
        B0 = float(grid[int(np.argmin(q_scan))])
        starts.append((profile_A(B0), B0))
    if not starts:
        raise DomainError("the test data do not determine A and B of Eq 17 (no start found)",
                          parameter="throws", related=("speeds",),
                          valid="data that determine A and B")
    return starts


def _least_squares_in_speed(v, s, b_lo, b_hi, starts):
    """The minimum of Eq 23 with b_lo <= B <= b_hi: :func:`scipy.optimize.least_squares`
    from each start, the best kept. Returns A, B (exactly on the bound it sits at), the
    residuals ``r``, Q, ``at_bound`` (of A and B) and the Jacobian at (A, B)."""

    def residual(x):
        return _eq17(x[0], x[1], s) - v

    def jac(x):
        root = np.sqrt(np.maximum(s - x[1], 0.0))
        with np.errstate(divide="ignore"):
            dB = np.where(root > 0, -x[0] / (2.0 * np.where(root > 0, root, 1.0)), 0.0)
        return np.stack([root, dB], axis=1)

    best = None
    for x0 in starts:
        x0 = (x0[0], min(max(x0[1], b_lo), b_hi)) if math.isfinite(b_lo) or math.isfinite(
            b_hi) else x0
        res = least_squares(residual, np.array(x0, float), jac=jac,
                            bounds=([-math.inf, b_lo], [math.inf, b_hi]), method="trf",
                            ftol=1e-15, xtol=1e-15, gtol=1e-15, max_nfev=5000)
        if best is None or res.cost < best.cost:
            best = res
    A, B = (float(x) for x in best.x)
    if best.active_mask[1] != 0:
        B = b_lo if best.active_mask[1] < 0 else b_hi  # exactly on the bound it sits at
    x = np.array([A, B])
    r = residual(x)
    Q = float(np.sum(r * r))
    at_bound = np.array([False, best.active_mask[1] != 0])
    J = jac(x)
    return A, B, r, Q, at_bound, J


def _eq17_statistics(A, B, r, Q, at_bound, J, s, kv: int, ks: int):
    """The covariance of the fit (B at a bound held fixed) and the count of throws ``s``
    below B, in the fitted units, then every figure back in SI (:func:`_unscale_eq17`).
    Returns ``A, B, Q, s2, r, cov, notes, below``."""
    cov, s2, notes = _covariance(J, Q, r.size, ~at_bound)
    below = int(np.count_nonzero(s < B))
    if kv or ks:  # back to SI: A ~ v/sqrt(s), B ~ s, Q ~ v^2
        A, B, Q, s2, r, cov = _unscale_eq17(A, B, Q, s2, r, cov, kv, ks)
    return A, B, Q, s2, r, cov, notes, below


def _reconstruction_fit(A, B, Q, s2, r, cov, notes, at_bound, below, v, collision, preset,
                        physical) -> ReconstructionFit:
    """The :class:`ReconstructionFit` of the fitted A and B: the notes (B at a bound, throws
    below B) and Eq 24's check of B with the preset's h and x_L averaged over the speeds
    ``v``."""
    n = v.size
    if at_bound[1]:
        notes.insert(0, f"B = {B:.6g} m is at its bound: it has no standard error")
    if below:
        notes.append(
            f"{below} of {n} throws are shorter than B = {B:.4g} m: Eq 17 gives them no speed "
            "(taken as 0 in the fit)"
        )
    xl = _mean_x_L(collision, preset["x_L"], v)
    check = implied_drag_factor(B, x_L=xl, h=float(preset["h"]), physical=physical)
    if not check.physical:
        notes.append(f"Eq 24: {check.reason}")
    return ReconstructionFit(
        A=A,
        B=B,
        standard_errors=np.sqrt(np.clip(np.diag(cov), 0, None)),
        covariance=cov,
        Q=Q,
        n=n,
        residual_sd=math.sqrt(s2) if math.isfinite(s2) else math.nan,
        residuals=r,
        statistics=residual_statistics(r),
        n_below_B=below,
        drag_factor=check,
        notes=tuple(notes),
    )


def _tiny_scale(x: np.ndarray) -> int:
    """0 for data of an ordinary scale; for data whose largest magnitude is below 2^-20, the
    even power of two that brings it near 1."""
    top = float(np.max(np.abs(x))) if x.size else 0.0
    if top == 0 or top >= 2.0**-20:
        return 0
    return 2 * (math.frexp(top)[1] // 2)


def _unrepresentable(x: float, k: int) -> bool:
    """Whether x 2^k is beyond the range of normal floats (too large, or nonzero and too
    small)."""
    y = Scaled(x, k)
    return bool(y.too_large() or y.too_small())


def _unscale_eq17(A, B, Q, s2, r, cov, kv: int, ks: int):
    """The fit of Eq 17 in scaled units (speeds / 2^kv, throws / 2^ks) in SI, refused where a
    figure leaves the range of floating point."""
    ka = kv - ks // 2
    k2 = ((ka, ka + ks), (ka + ks, 2 * ks))
    scaled = [(A, ka), (B, ks), (Q, 2 * kv),
              *((cov[i, j], k2[i][j]) for i in range(2) for j in range(2)
                if math.isfinite(cov[i, j]))]
    with np.errstate(all="ignore"):
        A, B = float(np.ldexp(A, ka)), float(np.ldexp(B, ks))
        Q, s2 = float(np.ldexp(Q, 2 * kv)), float(np.ldexp(s2, 2 * kv))
        r = np.ldexp(r, kv)
        k = np.array([ka, ks])
        cov = np.ldexp(cov, (k[:, None] + k[None, :]).astype(np.int32))
    if any(_unrepresentable(x, k) for x, k in scaled):
        which = "speeds" if kv < ks // 2 else "throws"
        raise DomainError(
            f"the {which} are too small for Eq 23's fit in floating-point arithmetic: A, B, Q "
            f"or their covariance would be beyond {_scaled.HUGE:.3g} or below {_scaled.TINY:.3g}",
            parameter=which, related=("throws" if which == "speeds" else "speeds",),
            valid=f"{which} whose fit of Eq 17 stays in floating point",
        )
    return A, B, Q, s2, r, cov


class FeqFit(NamedTuple):
    """Least-squares f_eq of Eq 13 in throw distance (Table 2's f_eq column, Figs 5-6).

    Returned by :func:`fit_feq` and as ``index`` of :func:`fit_test_data`.

    Attributes
    ----------
    f_eq : float
        The fitted drag index, [-].
    standard_error : float
        Its standard error by the delta method, [-]; NaN for one data point.
    Q : float
        Sum of squared throw deviations at the minimum, [m^2].
    n : int
        Number of data points.
    residual_sd : float
        sqrt(Q/(n - 1)), [m].
    residuals : ndarray
        Index-curve throw minus measured throw, v^2/(2 g f_eq) - s_pe, [m].
    statistics : ResidualStatistics
        Of ``residuals`` (the paper's Figs 5-6).
    """

    f_eq: float
    standard_error: float
    Q: float
    n: int
    residual_sd: float
    residuals: np.ndarray
    statistics: ResidualStatistics


@_fill
def fit_feq(speeds, throws, *, g: float = G) -> FeqFit:
    r"""f_eq of Eq 13 by least squares of the throw-distance deviations from the index curve.

    Minimizes the sum of (v_i^2 / (2 g f_eq) - s_i)^2, the paper's "deviations of each data
    point from the index curve given by Eq 13" (in metres, as in Figs 5-6).

    Parameters
    ----------
    {test_data}
    g : float, default 9.81
        Acceleration of gravity, [m/s^2]; finite and > 0 (pedthrow's value).

    Returns
    -------
    FeqFit

    {raises_test_data}
        Also when every speed or every throw is 0, and for data with which f_eq, its
        standard error or Q is beyond floating point (throws or speeds too small for the
        arithmetic: the message says so).

    Notes
    -----
    With :math:`c = 1/f_{eq}` the index curve :math:`s = c\, v^2/(2g)` is linear in c, so the
    minimum is closed-form: :math:`c = \sum w s / \sum w^2`, :math:`w = v^2/(2g)`; the standard
    error of f_eq follows by the delta method, se(c)/c^2.

    .. math::

        f_{eq} = \frac{v_{c0}^2}{2 g s_p}                                  \quad (13)

    {references_brach_han}

    Examples
    --------
    >>> import numpy as np
    >>> from pedthrow import fit_feq
    >>> v = np.array([8.0, 12.0, 16.0])
    >>> round(fit_feq(v, v**2 / (2 * 9.81 * 0.65)).f_eq, 12)
    0.65
    """
    v, s = _data(speeds, throws)
    if isinstance(g, bool) or not np.isscalar(g) or not (math.isfinite(g) and g > 0):
        raise DomainError(f"g must be a finite acceleration > 0 m/s^2 (got {g!r})",
                          parameter="g", value=g, valid=DOMAINS["g"].text)
    n = v.size
    # Every sum and product as a Scaled number (m 2^e): nothing overflows or underflows on the
    # way, and where the ordinary arithmetic stays in range the bits are the same.
    w = Scaled.of(v) * v / (2.0 * g)
    sww = (w * w).sum()
    if sww.m == 0:
        raise DomainError("every speed is 0: the test data do not determine f_eq",
                          parameter="speeds", valid="some speed > 0")
    c = (w * s).sum() / sww
    if not c.m > 0:
        raise DomainError("the throws do not determine a positive f_eq (every throw at a "
                          "speed > 0 is 0)", parameter="throws", valid="some throw > 0")
    f_eq = 1.0 / c
    if f_eq.too_large():
        raise DomainError(
            "the throws are too small for f_eq to be a number: f_eq = v^2/(2 g s) is above "
            f"{_scaled.HUGE:.3g}, beyond floating-point arithmetic",
            parameter="throws", related=("speeds", "g"),
            valid="throws large enough for a finite f_eq",
        )
    if f_eq.too_small():
        raise DomainError(
            f"f_eq = v^2/(2 g s) is below {_scaled.TINY:.3g}, too small for floating-point "
            "arithmetic: the speeds are too small for the throws (or g too large)",
            parameter="speeds", related=("throws", "g"),
            valid="speeds large enough for f_eq to be a number",
        )
    c_value = float(c.value())
    r = (c_value * w - s).value()  # bounded by the throws' scale (Cauchy-Schwarz)
    Q = (Scaled.of(r) * r).sum()
    if Q.too_small():
        raise DomainError(
            "the throws are too small for f_eq's fit in floating-point arithmetic: the sum of "
            f"squared deviations is below {_scaled.TINY:.3g}",
            parameter="throws", related=("speeds",),
            valid="throws whose deviations from the index curve can be squared",
        )
    if n > 1:
        s2 = Q / (n - 1)
        standard_error = (s2 / sww).sqrt() / (Scaled.of(c_value) * c_value)
        if standard_error.too_large() or standard_error.too_small():
            raise DomainError(
                "the throws are too small for f_eq to be a number: its standard error is "
                "beyond floating-point arithmetic",
                parameter="throws", related=("speeds", "g"),
                valid="throws large enough for a finite f_eq",
            )
        standard_error, residual_sd = float(standard_error.value()), float(s2.sqrt().value())
    else:
        standard_error = residual_sd = math.nan
    return FeqFit(
        f_eq=float(f_eq.value()),
        standard_error=standard_error,
        Q=float(Q.value()),
        n=n,
        residual_sd=residual_sd,
        residuals=r,
        statistics=residual_statistics(r),
    )


class TestDataFit(NamedTuple):
    """All three fits of one data set: Table 2 (the model and f_eq) and Table 3 (A and B).

    Returned by :func:`fit_test_data`.

    Attributes
    ----------
    model : ThrowFit
        Eq 22, :func:`fit_throw_model`.
    reconstruction : ReconstructionFit
        Eq 23 with Eq 24's check, :func:`fit_reconstruction`.
    index : FeqFit
        Eq 13, :func:`fit_feq`.
    """

    model: ThrowFit
    reconstruction: ReconstructionFit
    index: FeqFit

    def summary(self) -> dict:
        """The figures of a Table 2 and a Table 3 row as one flat, ordered dict of numbers.

        For a worksheet row or a command-line table (the add-in's ``THROW_FIT`` and the
        calculator's ``fit`` print these keys).

        Returns
        -------
        dict of str to float
            Units: m/s for speeds, m for throws and throw residuals, m/s for Eq 23's speed
            residuals, m^0.5/s for A, deg for theta. Keys: ``n``; each fitted parameter,
            ``se_<name>`` (the standard error ignoring the bounds) and ``<name>_at_bound``
            (1.0/0.0); ``A_model``, ``B_model`` (Eqs 18, 16 from the fit); ``mean_model``,
            ``sd_model`` (Eq 22 residuals); ``f_eq``, ``se_f_eq``, ``mean_index``, ``sd_index``
            (Eq 13); ``A``, ``se_A``, ``B``, ``se_B``, ``mean_reconstruction``,
            ``sd_reconstruction`` (Eq 23); ``f_p_eq24`` and ``f_p_eq24_physical`` (1.0/0.0,
            Eq 24).
        """
        m, r, i = self
        out = {"n": float(m.n)}
        for name, value, se, pinned in zip(m.parameters, m.values, m.standard_errors,
                                           m.at_bound, strict=True):
            out[name] = float(value)
            out[f"se_{name}"] = float(se)
            out[f"{name}_at_bound"] = float(bool(pinned))
        out.update(
            A_model=m.A, B_model=m.B, mean_model=m.statistics.mean, sd_model=m.statistics.sd,
            f_eq=i.f_eq, se_f_eq=i.standard_error, mean_index=i.statistics.mean,
            sd_index=i.statistics.sd,
            A=r.A, se_A=float(r.standard_errors[0]), B=r.B, se_B=float(r.standard_errors[1]),
            mean_reconstruction=r.statistics.mean, sd_reconstruction=r.statistics.sd,
            f_p_eq24=r.drag_factor.f_p, f_p_eq24_physical=float(r.drag_factor.physical),
        )
        return out


TestDataFit.__test__ = False  # not a pytest test class despite its name


@_fill
def fit_test_data(
    speeds,
    throws,
    *,
    collision: str = "wrap",
    fit: Sequence[str] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    B_bounds: tuple[float, float] = (-math.inf, math.inf),
    **fixed,
) -> TestDataFit:
    """The paper's three fits of one set of (speed, throw) test data: Eqs 22, 23 (with 24) and 13.

    Runs :func:`fit_throw_model` (Eq 22), :func:`fit_reconstruction` with Eq 24's check
    (Eq 23) and :func:`fit_feq` (Eq 13): a row of Table 2 and one of Table 3.

    Parameters
    ----------
    {test_data}
    collision : {"wrap", "forward"}, default "wrap"
        Preset of the fixed parameters and of the fitted pair.
    fit : sequence of str, optional
        Parameters to fit in Eq 22 instead of the paper's pair.
    bounds : mapping, optional
        Bounds of the fitted parameters of Eq 22 (:data:`DEFAULT_FIT_BOUNDS`).
    B_bounds : (float, float), default (-inf, inf)
        Bounds of B in Eq 23, [m].
    **fixed
        Fixed model parameters of :func:`fit_throw_model`; ``h`` and ``x_L`` among them are
        also used for Eq 24's check.

    Returns
    -------
    TestDataFit
        ``(model, reconstruction, index)``; ``summary()`` flattens it.

    {raises_test_data}

    Notes
    -----
    See docs/model.md, 'Fits to test data: Eqs 22-24'.

    {references_brach_han}

    Examples
    --------
    >>> import numpy as np
    >>> from pedthrow import fit_test_data, throw_distance
    >>> v = np.linspace(6.0, 20.0, 8)
    >>> scatter = np.array([0.3, -0.2, 0.4, -0.5, 0.2, 0.6, -0.4, 0.1])
    >>> s = throw_distance(v, f_p=0.75, theta=10.0) + scatter
    >>> r = fit_test_data(v, s)
    >>> round(r.reconstruction.A, 2), round(r.reconstruction.B, 2), round(r.index.f_eq, 3)
    (3.58, 1.4, 0.613)
    >>> list(r.summary())[:4]
    ['n', 'f_p', 'se_f_p', 'f_p_at_bound']
    """
    model = fit_throw_model(speeds, throws, collision=collision, fit=fit, bounds=bounds,
                            **fixed)
    h = model.model_parameters["h"]
    x_L = model.model_parameters["x_L"]
    recon = fit_reconstruction(speeds, throws, collision=collision, h=h, x_L=x_L,
                               B_bounds=B_bounds)
    index = fit_feq(speeds, throws, g=model.model_parameters["g"])
    return TestDataFit(model, recon, index)
