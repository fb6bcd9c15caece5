"""Pedestrian-ground drag from sliding tests: Hill's Eq 19, the impact correction of
Eqs 20-21.

.. math::

    f_p = \\frac{v_{p0}^2}{2 g s}                                              \\quad (19)

    s = \\frac{1}{2 f_p g}\\left[v_{p0}\\cos\\theta
        - f_p\\sqrt{v_{p0}^2\\sin^2\\theta + 2 g h}\\right]^2                    \\quad (20)

    f_p = \\left[g s + v_{p0}\\sqrt{2gh}
        - \\sqrt{(g s + v_{p0}\\sqrt{2gh})^2 - 2 v_{p0}^2 g h}\\right] / 2gh     \\quad (21)

Eq 20 is Eqs 8-10 on a flat road with mu = f_p; where the bracket would be negative the
body sticks at ground impact and s = 0 (reference note 2). Eq 21 inverts Eq 20 for
theta = 0 (Hill's tests: released horizontally about 0.1 m above the road). It is evaluated
here in the algebraically equal form ``v^2 / (X + sqrt(X^2 - 2 g h v^2))``,
``X = g s + v sqrt(2 g h)``, which has no cancellation and tends to Eq 19 as h -> 0.
"""

from __future__ import annotations

import numpy as np

from ._validation import (
    SPEED_VALID,
    Checks,
    finish_elementwise,
    finite_nonneg,
    finite_pos,
    open_angle,
    speed_range_ok,
)
from .parameters import G

__all__ = ["hill_drag", "hill_fp", "slide_distance"]


def hill_drag(v_p0, s, *, g=G, errors="raise"):
    """Hill's uncorrected drag factor f_p = v_p0^2 / (2 g s), Eq 19, [-].

    ``v_p0`` release speed [m/s] >= 0, ``s`` slide distance [m] > 0.

    >>> round(hill_drag(8.0, 4.0), 4)
    0.8155
    """
    checks = Checks(errors)
    checks.require("v_p0", v_p0, speed_range_ok, SPEED_VALID)
    checks.require("s", s, finite_pos, "a finite slide distance > 0 m")
    checks.require("g", g, finite_pos, "a finite acceleration > 0 m/s^2")
    with np.errstate(all="ignore"):
        value = np.asarray(v_p0, float) ** 2 / (2.0 * np.asarray(g, float) * np.asarray(s, float))
    return finish_elementwise(checks, value)


def hill_fp(v_p0, s, *, h=0.1, g=G, errors="raise"):
    """Hill's drag corrected for the impact with the ground, Eq 21, [-].

    ``v_p0`` horizontal release speed [m/s] >= 0, ``s`` slide distance from first ground
    contact to rest [m] > 0, ``h`` release height of the centre of gravity [m] >= 0
    (default 0.1 m, Hill's tests). Always <= :func:`hill_drag` (equal at h = 0).

    >>> round(hill_fp(8.0, 4.0, h=0.1), 4)
    0.6424
    """
    checks = Checks(errors)
    checks.require("v_p0", v_p0, speed_range_ok, SPEED_VALID)
    checks.require("s", s, finite_pos, "a finite slide distance > 0 m")
    checks.require("h", h, finite_nonneg, "a finite height >= 0 m")
    checks.require("g", g, finite_pos, "a finite acceleration > 0 m/s^2")
    v, s_, h_, g_ = (np.asarray(x, float) for x in (v_p0, s, h, g))
    with np.errstate(all="ignore"):
        X = g_ * s_ + v * np.sqrt(2.0 * g_ * h_)
        value = v**2 / (X + np.sqrt(X**2 - 2.0 * g_ * h_ * v**2))
    return finish_elementwise(checks, value)


def slide_distance(v_p0, *, f_p, theta=0.0, h=0.1, g=G, errors="raise"):
    """Slide from ground impact to rest on a flat road with mu = f_p, Eq 20, [m].

    ``v_p0`` launch speed [m/s], ``theta`` launch angle [deg], ``h`` launch height [m],
    ``f_p`` drag factor. Zero where the body sticks at ground impact.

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
    with np.errstate(all="ignore"):
        bracket = v * np.cos(th) - f * np.sqrt(v**2 * np.sin(th) ** 2 + 2.0 * g_ * h_)
        value = np.maximum(bracket, 0.0) ** 2 / (2.0 * f * g_)
    return finish_elementwise(checks, value)
