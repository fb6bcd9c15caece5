"""Pedestrian-ground drag from sliding tests: Hill's Eq 19, the impact correction of
Eqs 20-21.

.. math::

    f_p = \\frac{v_{p0}^2}{2 g s}                                              \\quad (19)

    s = \\frac{1}{2 f_p g}\\left[v_{p0}\\cos\\theta
        - f_p\\sqrt{v_{p0}^2\\sin^2\\theta + 2 g h}\\right]^2                    \\quad (20)

    f_p = \\left[g s + v_{p0}\\sqrt{2gh}
        - \\sqrt{(g s + v_{p0}\\sqrt{2gh})^2 - 2 v_{p0}^2 g h}\\right] / 2gh     \\quad (21)

Eq 20 is Eqs 8-10 on a flat road with mu = f_p; where the bracket would be negative the
body sticks at ground impact and s = 0 (docs/model.md, 'Eq 9: the Coulomb limit and
sticking'). Eq 21 inverts Eq 20 for theta = 0, the paper's "Hill's conditions": in Hill's
tests the dummy was held "approximately 0.1m above the ground" and released from the rear of
a vehicle. It is evaluated here in the algebraically equal form
``v^2 / (X + sqrt(X^2 - 2 g h v^2))``, ``X = g s + v sqrt(2 g h)``, which has no
cancellation and tends to Eq 19 as h -> 0 (docs/model.md, 'Drag from sliding tests:
Eqs 19-21').
"""

from __future__ import annotations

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
from .domain import LENGTH_MAX
from .parameters import G

_SLIDE_VALID = f"a finite slide distance > 0 m and <= {LENGTH_MAX:g} m"


def _slide_ok(x):
    """0 < s <= LENGTH_MAX (pedthrow's bound of every length), finite."""
    return finite_pos(x) & (x <= LENGTH_MAX)


_fill = filler(sliding_test="""\
v_p0 : array_like of float
    Horizontal release speed of the body, [m/s]; 0 <= v_p0 <= 150.
s : array_like of float
    Slide from first ground contact to rest, [m]; finite, > 0 and <= 10 km
    (:data:`pedthrow.domain.LENGTH_MAX`).""")
"""The docstring texts of the sliding tests' functions (:mod:`pedthrow._docstrings`): the
measured release speed and slide."""

__all__ = ["hill_drag", "hill_fp", "slide_distance"]


@_fill
def hill_drag(v_p0, s, *, g=G, errors="raise"):
    r"""Hill's drag factor from a sliding test, uncorrected for the ground impact, Eq 19, [-].

    Parameters
    ----------
    {sliding_test}
    {gravity}
    {errors}

    Returns
    -------
    float or ndarray
        f_p = v_p0^2 / (2 g s), [-]; finite and >= 0.

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    hill_fp : the same test corrected for the ground impact (Eq 21), always smaller.

    Notes
    -----
    .. math::

        f_p = \frac{v_{p0}^2}{2 g s}                                         \quad (19)

    The paper reports that Hill found 0.8 on average with this equation, and 0.74 with the
    impact correction of Eq 21.

    {references_brach_han}
    .. [2] G. S. Hill, "Calculations of vehicle speed from pedestrian throw", Impact, J. Inst.
       Traffic Accident Investigation, Spring 1994, pp. 18-20.

    Examples
    --------
    >>> from pedthrow import hill_drag
    >>> round(hill_drag(8.0, 4.0), 4)
    0.8155
    """
    checks = Checks(errors)
    checks.require("v_p0", v_p0, speed_range_ok, SPEED_VALID)
    checks.require("s", s, _slide_ok, _SLIDE_VALID)
    checks.require("g", g, finite_pos, "a finite acceleration > 0 m/s^2")
    v, s_, g_ = (np.asarray(x, float) for x in (v_p0, s, g))
    x = _scaled.lift(v, s_, g_)
    with np.errstate(all="ignore"):
        value = x(v) * v / (x(2.0) * g_ * s_)
    value = refuse_unrepresentable(checks, value, "f_p = v_p0^2/(2 g s)", parameter="s",
                                   related=("v_p0", "g"))
    return finish_elementwise(checks, value)


@_fill
def hill_fp(v_p0, s, *, h=0.1, g=G, errors="raise"):
    r"""Drag factor from a sliding test, corrected for the impact with the ground, Eq 21, [-].

    The drag factor that reproduces the measured slide ``s`` by Eqs 8-10 (flat road,
    mu = f_p) for a body released horizontally at ``v_p0`` from height ``h``.

    Parameters
    ----------
    {sliding_test}
    h : array_like of float, default 0.1
        Release height, [m]; finite and >= 0. The default 0.1 m is the height at which Hill's
        dummy was held in the paper's description of his tests ("approximately 0.1m above the
        ground"): a release height, not a centre-of-gravity height the paper states. Give the
        height of your own test.
    {gravity}
    {errors}

    Returns
    -------
    float or ndarray
        Corrected drag factor, [-]; finite, >= 0 and <= :func:`hill_drag` of the same test
        (equal at h = 0).

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    hill_drag : Eq 19, uncorrected.
    slide_distance : Eq 20, the slide for a given drag factor.

    Notes
    -----
    .. math::

        f_p = \left[g s + v_{p0}\sqrt{2gh}
            - \sqrt{(g s + v_{p0}\sqrt{2gh})^2 - 2 v_{p0}^2 g h}\right] / 2gh   \quad (21)

    evaluated as :math:`v_{p0}^2 / (X + \sqrt{X^2 - 2 g h v_{p0}^2})` with
    :math:`X = g s + v_{p0}\sqrt{2gh}`, which is algebraically equal, loses no digits to
    cancellation and tends to Eq 19 as :math:`h \to 0` (docs/model.md, 'Drag from sliding
    tests: Eqs 19-21'); :math:`X^2 - 2 g h v_{p0}^2` is computed as
    :math:`g s\,(g s + 2 v_{p0}\sqrt{2gh})`, its exact factorisation, and every product
    without overflow or underflow.

    {references_brach_han}
    .. [2] G. S. Hill, "Calculations of vehicle speed from pedestrian throw", Impact, J. Inst.
       Traffic Accident Investigation, Spring 1994, pp. 18-20.

    Examples
    --------
    >>> from pedthrow import hill_fp, hill_drag
    >>> round(hill_fp(8.0, 4.0), 4), round(hill_drag(8.0, 4.0), 4)     # h = 0.1 m
    (0.6424, 0.8155)
    >>> round(hill_fp(8.0, 4.0, h=0.3), 4)                              # your test's height
    0.5614
    """
    checks = Checks(errors)
    checks.require("v_p0", v_p0, speed_range_ok, SPEED_VALID)
    checks.require("s", s, _slide_ok, _SLIDE_VALID)
    checks.require("h", h, finite_nonneg, "a finite height >= 0 m")
    checks.require("g", g, finite_pos, "a finite acceleration > 0 m/s^2")
    v, s_, h_, g_ = (np.asarray(x, float) for x in (v_p0, s, h, g))
    x = _scaled.lift(v, s_, h_, g_)
    with np.errstate(all="ignore"):
        gs = x(g_) * s_
        Y = x(v) * _scaled.sqrt(x(2.0) * g_ * h_)  # v_p0 sqrt(2 g h)
        X = gs + Y
        # X^2 - 2 g h v_p0^2 = X^2 - Y^2 = g s (g s + 2 Y), without the cancellation
        value = x(v) * v / (X + _scaled.sqrt(gs * (X + Y)))
    value = refuse_unrepresentable(checks, value, "f_p of Eq 21", parameter="s",
                                   related=("v_p0", "h", "g"))
    return finish_elementwise(checks, value)


@_fill
def slide_distance(v_p0, *, f_p, theta=0.0, h=0.1, g=G, errors="raise"):
    r"""Slide from ground impact to rest on a flat road with mu = f_p, Eq 20, [m].

    Parameters
    ----------
    v_p0 : array_like of float
        Launch speed of the body, [m/s]; 0 <= v_p0 <= 150.
    f_p : array_like of float
        Pedestrian-ground drag factor, equal to the impact's mu, [-]; finite and > 0.
    theta : array_like of float, default 0.0
        Launch angle above the road, [deg]; -90 < theta < 90.
    h : array_like of float, default 0.1
        Launch height, [m]; finite and >= 0. The default is the release height of Hill's
        tests as the paper describes them (see :func:`hill_fp`).
    {gravity}
    {errors}

    Returns
    -------
    float or ndarray
        Slide distance, [m]; finite and >= 0; 0 where the body sticks at ground impact.

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    hill_fp : Eq 21, the drag factor that gives a measured slide.
    throw_components : the slide ``s`` of the full model on any grade.

    Notes
    -----
    .. math::

        s = \frac{1}{2 f_p g}\left[v_{p0}\cos\theta
            - f_p\sqrt{v_{p0}^2\sin^2\theta + 2 g h}\right]^2              \quad (20)

    where the bracket is positive; where it is not, the Coulomb limit of Eq 9 stops the body
    (s = 0; docs/model.md, 'Eq 9: the Coulomb limit and sticking').

    {references_brach_han}
    .. [2] G. S. Hill, "Calculations of vehicle speed from pedestrian throw", Impact, J. Inst.
       Traffic Accident Investigation, Spring 1994, pp. 18-20.

    Examples
    --------
    Eq 20 with the drag factor of Eq 21 gives back the measured slide:

    >>> from pedthrow import slide_distance, hill_fp
    >>> round(slide_distance(8.0, f_p=hill_fp(8.0, 4.0, h=0.1), h=0.1), 10)
    4.0
    """
    checks = Checks(errors)
    checks.require("v_p0", v_p0, speed_range_ok, SPEED_VALID)
    checks.require("f_p", f_p, finite_pos, "a finite drag factor > 0")
    checks.require("theta", theta, open_angle, "finite with -90 < theta < 90 deg")
    checks.require("h", h, finite_nonneg, "a finite height >= 0 m")
    checks.require("g", g, finite_pos, "a finite acceleration > 0 m/s^2")
    v, f, h_, g_ = (np.asarray(x, float) for x in (v_p0, f_p, h, g))
    th = np.radians(np.asarray(theta, float))
    x = _scaled.lift(v, f, h_, g_)
    with np.errstate(all="ignore"):
        sin2 = np.sin(th) ** 2
        bracket = x(v) * np.cos(th) - x(f) * _scaled.sqrt(x(v) * v * sin2 + x(2.0) * g_ * h_)
        b = _scaled.maximum(bracket, 0.0)
        value = b * b / (x(2.0) * f * g_)
    value = refuse_unrepresentable(checks, value, "the slide of Eq 20", parameter="f_p",
                                   related=("v_p0", "h", "g"))
    return finish_elementwise(checks, value)
