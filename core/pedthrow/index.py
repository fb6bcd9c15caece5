"""Throw-distance index (Eqs 12-13) and Searle's bounds on launch speed (SAE 831622).

.. math::

    s_p = c_1 (v_{c0} + c_2)^2                          \\quad (12)

    f_{eq} = \\frac{v_{c0}^2}{2 g s_p}                  \\quad (13)

Named coefficient sets of Eq 12 for wrap collisions (paper, "Throw distance index"):

==================  ====================  ===========
key                 c1 [s^2/m]            c2 [m/s]
==================  ====================  ===========
``"evans-smith"``   1/3.58^2              0
``"happer"``        1/3.53^2              0.72
==================  ====================  ===========

Searle's equation gives the pedestrian *launch* speed for a total throw s, launch height H
and a single friction coefficient mu over flight and slide:

.. math::

    v = \\frac{\\sqrt{2\\mu g (s - \\mu H)}}{\\cos\\theta + \\mu\\sin\\theta},\\quad
    v_{min} = \\sqrt{\\frac{2\\mu g (s - \\mu H)}{1 + \\mu^2}}\\ (\\tan\\theta = \\mu),\\quad
    v_{max} = \\sqrt{2\\mu g (s - \\mu H)}\\ (\\theta = 0)

Reconstructionists quote v_min and v_max beside a model's vehicle speed; they are launch
speeds, equal to the vehicle speed only for alpha = 1 and a negligible mass ratio.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from . import _scaled
from ._docstrings import filler
from ._scaled import refuse_unrepresentable
from ._validation import (
    SPEED_VALID,
    Checks,
    finish_elementwise,
    finite_nonneg,
    finite_pos,
    open_angle,
    speed_range_ok,
)
from .domain import V_MAX, DomainError
from .parameters import G

__all__ = [
    "INDEX_COEFFICIENTS",
    "feq",
    "index_throw_distance",
    "index_speed",
    "searle_speed",
    "searle_min_speed",
    "searle_max_speed",
]

INDEX_COEFFICIENTS = MappingProxyType(
    {
        "evans-smith": (1.0 / 3.58**2, 0.0),
        "happer": (1.0 / 3.53**2, 0.72),
    }
)
"""(c1 [s^2/m], c2 [m/s]) of Eq 12: Evans & Smith (1999) and Happer et al. (2000)."""

_fill = filler(
    index_coefficients="""\
coefficients : {"evans-smith", "happer"}, default "evans-smith"
    Named coefficient set of :data:`INDEX_COEFFICIENTS`: Evans & Smith (c1 = 1/3.58^2
    s^2/m, c2 = 0) or Happer et al. (c1 = 1/3.53^2 s^2/m, c2 = 0.72 m/s).
c1 : float, optional
    Your own c1, [s^2/m]; finite and > 0. Overrides ``coefficients``.
c2 : float, optional
    Your own c2, [m/s]; finite and >= 0. Default 0 when ``c1`` is given.""",
    index_references="""\
.. [2] A. K. Evans and R. Smith, "Vehicle speed calculation from pedestrian throw
   distance", Proc. IMechE Part D 213, 441-448, 1999.
.. [3] A. Happer et al., "Comprehensive Analysis Method for Vehicle/Pedestrian
   Collisions", SAE Technical Paper 2000-01-0846, 2000.""",
    searle_parameters="""\
s_p : array_like of float
    Total throw distance, flight and slide, [m]; finite, >= 0 and >= mu h.
h : array_like of float
    Launch height of the centre of gravity, [m]; finite and >= 0.
mu : array_like of float
    Searle's single friction coefficient over flight and slide, [-]; finite and > 0.""",
    searle_launch_speed="""\
Searle's equation gives the pedestrian *launch* speed, not the vehicle speed: the two are
equal only for alpha = 1 and a negligible mass ratio. It is not part of Brach and Han's
model; pedthrow offers it for comparison (docs/model.md, 'Throw-distance index and the
Searle bounds'). Gravity is 9.81 m/s^2.

References
----------
.. [1] J. A. Searle and A. Searle, "The Trajectories of Pedestrians, Motorcycles,
   Motorcyclists, etc., Following a Road Accident", SAE Technical Paper 831622, 1983.""",
)
"""The docstring texts the index's and Searle's functions share (:mod:`pedthrow._docstrings`):
the coefficients of Eq 12 and their sources, Searle's arguments, note and reference."""


def _coefficients(coefficients, c1, c2):
    if c1 is not None or c2 is not None:
        if c1 is None:
            raise DomainError("c1 must be given with c2 (s^2/m, > 0)", parameter="c1",
                              related=("c2",), valid="c1 > 0 s^2/m")
        return c1, 0.0 if c2 is None else c2
    if coefficients not in INDEX_COEFFICIENTS:
        raise DomainError(
            f"coefficients must be one of {tuple(INDEX_COEFFICIENTS)!r}, got {coefficients!r}",
            parameter="coefficients", value=coefficients, valid=", ".join(INDEX_COEFFICIENTS),
        )
    return INDEX_COEFFICIENTS[coefficients]


@_fill
def feq(v_c0, s_p, *, g=G, errors="raise"):
    r"""Throw-distance drag index f_eq = v_c0^2 / (2 g s_p), Eq 13, [-].

    The constant deceleration, in units of g, that would stop a body moving at v_c0 over the
    whole throw distance: an index for comparing data sets, not a drag factor of the body.

    Parameters
    ----------
    v_c0 : array_like of float
        Vehicle speed at first contact, [m/s]; 0 <= v_c0 <= 150.
    s_p : array_like of float
        Throw distance, [m]; finite and > 0.
    {gravity}
    {errors}

    Returns
    -------
    float or ndarray
        f_eq, [-]; finite and >= 0 (0 only at v_c0 = 0).

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    fit_feq : f_eq fitted to test data by least squares, as for Table 2.

    Notes
    -----
    .. math::

        f_{eq} = \frac{v_{c0}^2}{2 g s_p}                                  \quad (13)

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import feq, vehicle_speed
    >>> round(feq(vehicle_speed(18.78), 18.78), 3)      # the worked example
    0.648
    """
    checks = Checks(errors)
    checks.require("v_c0", v_c0, speed_range_ok, SPEED_VALID)
    checks.require("s_p", s_p, finite_pos, "a finite throw distance > 0 m")
    checks.require("g", g, finite_pos, "a finite acceleration > 0 m/s^2")
    v, s, g_ = (np.asarray(x, float) for x in (v_c0, s_p, g))
    x = _scaled.lift(v, s, g_)
    with np.errstate(all="ignore"):
        value = x(v) * v / (x(2.0) * g_ * s)
    value = refuse_unrepresentable(checks, value, "f_eq = v_c0^2/(2 g s_p)", parameter="s_p",
                                   related=("v_c0", "g"))
    return finish_elementwise(checks, value)


@_fill
def index_throw_distance(v_c0, *, coefficients="evans-smith", c1=None, c2=None, errors="raise"):
    r"""Throw distance of the empirical index, s_p = c1 (v_c0 + c2)^2, Eq 12, [m].

    Parameters
    ----------
    v_c0 : array_like of float
        Vehicle speed at first contact, [m/s]; 0 <= v_c0 <= 150.
    {index_coefficients}
    {errors}

    Returns
    -------
    float or ndarray
        Throw distance of the index, [m]; finite and >= 0.

    {raises_domain_error}
        {beyond_floating_point}
        An unknown ``coefficients`` name, or ``c2`` without ``c1``, is always an error.

    See Also
    --------
    index_speed : the same equation solved for the speed.
    throw_distance : the physical model, Eqs 1-10.

    Notes
    -----
    .. math::

        s_p = c_1 (v_{c0} + c_2)^2                                          \quad (12)

    Both coefficient sets were fitted to wrap collisions on flat roads (docs/model.md,
    'Throw-distance index and the Searle bounds').

    {references_brach_han}
    {index_references}

    Examples
    --------
    >>> from pedthrow import index_throw_distance
    >>> v = 50 / 3.6
    >>> round(index_throw_distance(v), 2), round(index_throw_distance(v, coefficients="happer"), 2)
    (15.05, 17.13)
    """
    c1, c2 = _coefficients(coefficients, c1, c2)
    checks = Checks(errors)
    checks.require("v_c0", v_c0, speed_range_ok, SPEED_VALID)
    checks.require("c1", c1, finite_pos, "finite and > 0 s^2/m")
    checks.require("c2", c2, finite_nonneg, "finite and >= 0 m/s")
    c1a, v, c2a = (np.asarray(x, float) for x in (c1, v_c0, c2))
    x = _scaled.lift(c1a, v, c2a)
    with np.errstate(all="ignore"):
        w = v + c2a
        value = x(c1a) * (x(w) * w)
    value = refuse_unrepresentable(checks, value, "s_p = c1 (v_c0 + c2)^2", parameter="c1",
                                   related=("c2", "v_c0"))
    return finish_elementwise(checks, value)


@_fill
def index_speed(s_p, *, coefficients="evans-smith", c1=None, c2=None, errors="raise"):
    r"""Vehicle speed of the empirical index, v_c0 = sqrt(s_p / c1) - c2, Eq 12 solved, [m/s].

    Parameters
    ----------
    s_p : array_like of float
        Throw distance, [m]; finite, >= c1 c2^2 (the index's throw at v_c0 = 0) and
        <= c1 (150 + c2)^2 (its throw at 150 m/s, pedthrow's speed limit).
    {index_coefficients}
    {errors}

    Returns
    -------
    float or ndarray
        Vehicle speed of the index, [m/s]; 0 <= v_c0 <= 150.

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    index_throw_distance : Eq 12 itself.
    vehicle_speed : the physical model's speed for the throw.

    Notes
    -----
    .. math::

        v_{c0} = \sqrt{s_p / c_1} - c_2                                     \quad (12)

    {references_brach_han}
    {index_references}

    Examples
    --------
    >>> from pedthrow import index_speed
    >>> round(index_speed(18.78) * 3.6, 1)
    55.9
    >>> round(index_speed(18.78, coefficients="happer") * 3.6, 1)
    52.5
    >>> round(index_speed(18.78, c1=1 / 3.6**2) * 3.6, 1)      # your own c1, c2 = 0
    56.2
    """
    c1, c2 = _coefficients(coefficients, c1, c2)
    checks = Checks(errors)
    checks.require("s_p", s_p, finite_nonneg, "a finite throw distance >= 0 m")
    checks.require("c1", c1, finite_pos, "finite and > 0 s^2/m")
    checks.require("c2", c2, finite_nonneg, "finite and >= 0 m/s")
    s = np.asarray(s_p, float)
    c1a, c2a = np.asarray(c1, float), np.asarray(c2, float)
    x = _scaled.lift(s, c1a, c2a)
    with np.errstate(all="ignore"):
        s_min = x(c1a) * c2a * c2a  # may lie outside the range of floats: then Scaled
        short = s_min.greater(s) if isinstance(s_min, _scaled.Scaled) else s_min > s
        short = np.isfinite(s) & (s >= 0) & short
        if short.any():
            checks.fail_where(
                short,
                f"s_p must be >= c1 c2^2{_shown(s_min)}, the index's throw at v_c0 = 0",
                s,
                parameter="s_p", related=("c1", "c2"), valid="s_p >= c1 c2^2",
            )
        root = _scaled.value(_scaled.sqrt(x(s) / c1a))  # inf where far beyond V_MAX
        value = np.maximum(root - c2a, 0.0)  # >= 0 where s_p >= c1 c2^2, but for rounding
        fast = np.isfinite(s) & (s >= 0) & (value > V_MAX)
        if fast.any():
            s_max = _scaled.Scaled.of(c1a) * _scaled.Scaled.of(V_MAX + c2a).square()
            checks.fail_where(
                fast,
                f"s_p must be <= c1 ({V_MAX:g} + c2)^2{_shown(s_max)}, the index's throw at "
                f"{V_MAX:g} m/s (pedthrow's speed limit)",
                s,
                parameter="s_p", related=("c1", "c2"), valid=f"s_p <= c1 ({V_MAX:g} + c2)^2",
            )
    return finish_elementwise(checks, value)


def _shown(x) -> str:
    """`` = <value> m`` for a bound given by scalar coefficients, for the message; ``""`` for
    coefficients given as arrays (a row's message does not depend on the other rows)."""
    if np.ndim(x.m if isinstance(x, _scaled.Scaled) else x):
        return ""
    v = float(_scaled.value(x))
    return f" = {v:.4g} m" if np.isfinite(v) else f" (more than {_scaled.HUGE:.3g} m)"


def _searle_checks(s_p, h, mu, errors):
    checks = Checks(errors)
    checks.require("s_p", s_p, finite_nonneg, "a finite throw distance >= 0 m")
    checks.require("h", h, finite_nonneg, "a finite height >= 0 m")
    checks.require("mu", mu, finite_pos, "a finite friction coefficient > 0")
    s, H, m = (np.asarray(x, float) for x in (s_p, h, mu))
    x = _scaled.lift(s, H, m)
    with np.errstate(all="ignore"):
        mH = x(m) * H
        short = mH.greater(s) if isinstance(mH, _scaled.Scaled) else s < mH
        checks.fail_where(
            np.isfinite(s) & np.isfinite(H) & np.isfinite(m) & (m > 0) & short,
            "s_p must be >= mu h for Searle's equation (s - mu H under the root)",
            s,
            parameter="s_p", related=("mu", "h"), valid="s_p >= mu h",
        )
        core = x(2.0) * m * G * _scaled.maximum(x(s) - mH, 0.0)
    return checks, core, m, x


def _searle_speed(checks, speed, related=("mu", "h")):
    """The launch speed as floats, refused where above :data:`~pedthrow.V_MAX` (or beyond
    the range of floats)."""
    big = _scaled.Scaled.of(speed).greater(V_MAX) if isinstance(speed, _scaled.Scaled) else (
        speed > V_MAX)
    checks.fail_where(
        big,
        f"Searle's launch speed for this throw exceeds {V_MAX:g} m/s, pedthrow's speed limit: "
        "s_p is too long for mu and h",
        parameter="s_p", related=related, valid=f"a throw whose launch speed is <= {V_MAX:g} m/s",
    )
    return refuse_unrepresentable(checks, speed, "Searle's launch speed", parameter="s_p",
                                  related=related)


@_fill
def searle_speed(s_p, *, theta, h, mu, errors="raise"):
    r"""Searle's pedestrian launch speed for a total throw s_p at launch angle ``theta``, [m/s].

    Parameters
    ----------
    {searle_parameters}
    theta : array_like of float
        Launch angle, [deg]; -atan(1/mu) < theta < 90: launched more steeply downwards,
        cos(theta) + mu sin(theta) <= 0 and the equation has no throw.
    {errors}

    Returns
    -------
    float or ndarray
        Launch speed, [m/s]; 0 <= v <= 150 (a longer throw is refused).

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    searle_min_speed, searle_max_speed : its minimum over theta, and its value at theta = 0.

    Notes
    -----
    .. math::

        v = \frac{\sqrt{2\mu g (s_p - \mu h)}}{\cos\theta + \mu\sin\theta}

    {searle_launch_speed}

    Examples
    --------
    >>> from pedthrow import searle_speed
    >>> round(searle_speed(18.78, theta=0.0, h=1.0, mu=0.74) * 3.6, 1)   # = searle_max_speed
    58.3
    """
    checks, core, m, x = _searle_checks(s_p, h, mu, errors)
    checks.require("theta", theta, open_angle, "finite with -90 < theta < 90 deg")
    th = np.radians(np.asarray(theta, float))
    with np.errstate(all="ignore"):
        denominator = np.cos(th) + m * np.sin(th)
        checks.fail_where(
            np.isfinite(th) & (np.abs(th) < np.pi / 2) & np.isfinite(m) & (m > 0)
            & ~(denominator > 0),
            "theta must exceed -atan(1/mu) for Searle's equation (cos(theta) + mu sin(theta) "
            "> 0): a body launched more steeply downwards has no throw of this form",
            np.asarray(theta, float),
            parameter="theta", related=("mu",), valid="cos(theta) + mu sin(theta) > 0",
        )
        value = _searle_speed(checks, _scaled.sqrt(core) / denominator,
                              related=("mu", "h", "theta"))
    return finish_elementwise(checks, value)


@_fill
def searle_min_speed(s_p, *, h, mu, errors="raise"):
    r"""Searle's minimum launch speed for a total throw s_p, at tan(theta) = mu, [m/s].

    Parameters
    ----------
    {searle_parameters}
    {errors}

    Returns
    -------
    float or ndarray
        Minimum launch speed over all launch angles, [m/s]; 0 <= v <= 150 (a longer throw
        is refused).

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    searle_speed, searle_max_speed

    Notes
    -----
    .. math::

        v_{min} = \sqrt{\frac{2\mu g (s_p - \mu h)}{1 + \mu^2}}

    {searle_launch_speed}

    Examples
    --------
    >>> from pedthrow import searle_min_speed
    >>> round(searle_min_speed(18.78, h=1.0, mu=0.74) * 3.6, 1)
    46.8
    """
    checks, core, m, x = _searle_checks(s_p, h, mu, errors)
    with np.errstate(all="ignore"):
        value = _searle_speed(checks, _scaled.sqrt(core / (x(1.0) + x(m) * m)))
    return finish_elementwise(checks, value)


@_fill
def searle_max_speed(s_p, *, h, mu, errors="raise"):
    r"""Searle's maximum launch speed for a total throw s_p, at theta = 0, [m/s].

    Parameters
    ----------
    {searle_parameters}
    {errors}

    Returns
    -------
    float or ndarray
        Launch speed for a horizontal launch, [m/s]; 0 <= v <= 150 (a longer throw is
        refused).

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    searle_speed, searle_min_speed

    Notes
    -----
    .. math::

        v_{max} = \sqrt{2\mu g (s_p - \mu h)}

    {searle_launch_speed}

    Examples
    --------
    >>> from pedthrow import searle_max_speed
    >>> round(searle_max_speed(18.78, h=1.0, mu=0.74) * 3.6, 1)
    58.3
    """
    checks, core, _, _ = _searle_checks(s_p, h, mu, errors)
    with np.errstate(all="ignore"):
        value = _searle_speed(checks, _scaled.sqrt(core))
    return finish_elementwise(checks, value)
