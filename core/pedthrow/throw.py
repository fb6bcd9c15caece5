"""Throw distance from vehicle speed: flight and slide, Eqs 1-10 of Brach & Han (2001).

Coordinates (Fig 2): x along the road in the direction of travel, y normal to the road. The
road rises at the grade angle ``phi`` in the direction of travel (``phi > 0`` uphill), the
pedestrian is launched at ``theta`` above the road surface from a height ``h`` measured
normal to the road. Gravity has components ``-g sin(phi)`` along and ``-g cos(phi)`` normal
to the road. The text of the paper writes ``theta`` in the gravity terms of Eqs 4-7; pedthrow
uses the grade ``phi`` there (docs/model.md, 'Gravity on a graded road'), and the equations
implemented are

.. math::

    v'_{c0} = \\frac{m_c}{m_c + m_p} v_{c0}                                   \\quad (3)

    v_{p0} = \\alpha v'_{c0}                                                  \\quad (2)

    t_R = \\frac{v_{p0}\\sin\\theta + \\sqrt{v_{p0}^2\\sin^2\\theta + 2 g h\\cos\\phi}}
               {g\\cos\\phi}                                                  \\quad (5)

    R = v_{p0}\\cos\\theta\\, t_R - \\tfrac12 g \\sin\\phi\\, t_R^2              \\quad (4)

    v_{pRx} = v_{p0}\\cos\\theta - g\\sin\\phi\\, t_R                          \\quad (6)

    v_{pRy} = v_{p0}\\sin\\theta - g\\cos\\phi\\, t_R                          \\quad (7)

    v'_{pRy} = 0,\\qquad v'_{pRx} = v_{pRx} + \\mu v_{pRy}                    \\quad (8, 9)

    s = \\frac{(v'_{pRx})^2}{2 g (f_p\\cos\\phi + \\sin\\phi)}                 \\quad (10)

    s_p = x_L + R + s                                                         \\quad (1)

Eq 9 is a Coulomb impulse: the friction impulse can stop the tangential motion but not
reverse it (docs/model.md, 'Eq 9: the Coulomb limit and sticking'). When
``mu |v_pRy| >= |v_pRx|`` the body *sticks*: v'_pRx = 0, s = 0. On a steep uphill at very
low speed the body can land moving backwards (``v_pRx < 0``); the same impulse law then acts
forwards, and a remaining backward velocity slides down the grade over
``(v'_pRx)^2 / [2 g (f_p cos(phi) - sin(phi))]``, counted negative (docs/model.md, 'Landing
backwards on a steep uphill'). The paper does not discuss that case; the reading keeps
``s_p`` continuous in ``v_c0``. Where it also increases with ``v_c0`` (one throw, one speed)
is :func:`pedthrow.throw_determines_speed` (docs/model.md, 'When one throw fits several
speeds').

Domain (:data:`pedthrow.domain.DOMAINS`): ``0 <= v_c0 <= V_MAX`` (150 m/s, pedthrow's bound),
``|theta| <= 60``, ``|phi| < 90``, ``0 <= h <= 5``, ``f_p > 0``, ``mu >= 0``,
``0 < alpha <= 2``, masses ``> 0`` with ``m_p <= m_c``, ``x_L >= 0``, ``g > 0``, throws and
slides of at most 10 km, and ``tan|phi| <= 0.99 f_p`` (otherwise the body never
comes to rest on the grade); see docs/model.md, 'Domain and the speeds covered'.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from . import _kernel
from ._docstrings import fill
from ._inputs import (
    ARITHMETIC_RULE,  # noqa: F401 -- the ``valid`` of an overflow refusal, importable here
    _refuse_overflow,
    _safe_parameters,
    _scalar_fast,
    _shape,
    check_model_parameters,
)
from ._rules import refuse_too_long
from ._validation import (
    Checks,
    Report,
    finish_elementwise,
    scalar_or_array,
)
from .domain import LENGTH_MAX
from .parameters import V_MAX, resolve_parameters

__all__ = ["throw_distance", "throw_components", "ThrowComponents", "minimum_throw"]


@dataclass(frozen=True)
class ThrowComponents:
    """Every intermediate of one throw, Eqs 1-10, in SI units.

    Returned by :func:`throw_components`; each attribute is an array broadcast to the shape of
    the call (a 0-d array for a scalar call).

    Attributes
    ----------
    v_c0_prime : ndarray
        Vehicle speed when the pedestrian is launched, after the momentum loss of Eq 3, [m/s].
    v_p0 : ndarray
        Pedestrian launch speed, Eq 2, [m/s].
    t_R : ndarray
        Flight time from launch to ground impact, Eq 5, [s].
    R : ndarray
        Flight range along the road, Eq 4, [m] (negative if the body lands behind its launch
        point, on an uphill grade at low speed).
    v_pRx : ndarray
        Velocity along the road at ground impact, Eq 6, [m/s].
    v_pRy : ndarray
        Velocity normal to the road at ground impact, Eq 7, [m/s]; negative (towards the road).
    v_pRx_prime : ndarray
        Velocity along the road after the ground impact, Eq 9 with the Coulomb limit, [m/s]; 0
        where the body sticks.
    s : ndarray
        Slide from ground impact to rest, Eq 10, [m]; 0 where the body sticks, negative for a
        slide back down an uphill grade.
    x_L : ndarray
        Travel between the primary and the secondary impact, [m].
    s_p : ndarray
        Throw distance, Eq 1, [m].
    stuck : ndarray of bool
        True where the ground-impact impulse stopped the body (Coulomb limit of Eq 9: s = 0).

    See Also
    --------
    throw_components : computes it.

    Notes
    -----
    See docs/model.md, 'Eq 9: the Coulomb limit and sticking' for ``stuck`` and docs/model.md,
    'Landing backwards on a steep uphill' for negative ``v_pRx``, ``R`` and ``s``.

    Examples
    --------
    >>> from pedthrow import throw_components
    >>> c = throw_components(10.0, collision="forward")
    >>> round(float(c.x_L + c.R + c.s), 3) == round(float(c.s_p), 3)
    True
    """

    v_c0_prime: np.ndarray
    v_p0: np.ndarray
    t_R: np.ndarray
    R: np.ndarray
    v_pRx: np.ndarray
    v_pRy: np.ndarray
    v_pRx_prime: np.ndarray
    s: np.ndarray
    x_L: np.ndarray
    s_p: np.ndarray
    stuck: np.ndarray

    def _replace_all(self, func):
        values = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "stuck":
                values[f.name] = value
            else:
                values[f.name] = func(value)
        return ThrowComponents(**values)

    def as_dict(self) -> dict:
        """The attributes as a dict, 0-d arrays as Python floats (bool for ``stuck``).

        Returns
        -------
        dict
            ``{name: value}`` in the order of the attributes.

        Examples
        --------
        >>> from pedthrow import throw_components
        >>> d = throw_components(10.0, collision="forward").as_dict()
        >>> round(d["t_R"], 4), d["stuck"]
        (0.2856, False)
        """
        return {f.name: scalar_or_array(getattr(self, f.name)) for f in fields(self)}


def _prepare(v_c0, collision, errors, given):
    """A forward call checked and made safe for the kernel: ``(checks, shape, v, p)``, the
    domain checks, the broadcast shape, and the speeds and parameters with their invalid
    elements replaced by harmless values."""
    p = resolve_parameters(collision, **given)
    checks = Checks(errors)
    checks.within("v_c0", v_c0)
    check_model_parameters(checks, p)
    v = np.asarray(v_c0, dtype=float)
    shape = _shape(v, p)
    safe_v = v if checks.ok else np.where(checks.invalid_mask(shape), 0.0, v)
    return checks, shape, safe_v, _safe_parameters(p, checks, shape)


@fill
def throw_distance(
    v_c0,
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
    errors: str = "raise",
):
    r"""Pedestrian throw distance s_p from vehicle impact speed v_c0, Eqs 1-10.

    Every model parameter left as ``None`` takes the value of the ``collision`` preset
    (:data:`pedthrow.parameters.PRESETS`); ``mu`` left as ``None`` equals ``f_p``. All
    arguments broadcast like numpy arrays.

    Parameters
    ----------
    v_c0 : array_like of float
        Vehicle speed at first contact with the pedestrian, [m/s]; 0 <= v_c0 <= 150.
    {model_parameters}
    {errors}

    Returns
    -------
    s_p : float or ndarray
        Throw distance from the point of first contact to the pedestrian's rest, along the
        road, [m]. A float for scalar input; a :class:`~pedthrow.Report` with
        ``errors="report"``.

    {raises_domain_error}

    See Also
    --------
    throw_components : every intermediate quantity of the same computation.
    vehicle_speed : the exact inverse, speed from throw distance.
    minimum_throw : the throw at v_c0 = 0.

    Notes
    -----
    With the road grade in the gravity terms (docs/model.md, 'Gravity on a graded road'):

    .. math::

        v_{p0} = \alpha \frac{m_c}{m_c + m_p} v_{c0}                     \quad (2, 3)

        t_R = \frac{v_{p0}\sin\theta + \sqrt{v_{p0}^2\sin^2\theta + 2 g h\cos\phi}}
                   {g\cos\phi}                                              \quad (5)

        R = v_{p0}\cos\theta\, t_R - \tfrac12 g \sin\phi\, t_R^2              \quad (4)

        v'_{pRx} = \operatorname{sign}(v_{pRx}) \max(|v_{pRx}| + \mu v_{pRy}, 0)
                                                                              \quad (6, 7, 9)

        s = \frac{(v'_{pRx})^2}{2 g (f_p\cos\phi + \sin\phi)}                 \quad (10)

        s_p = x_L + R + s                                                     \quad (1)

    with :math:`v_{pRx} = v_{p0}\cos\theta - g\sin\phi\, t_R` and
    :math:`v_{pRy} = v_{p0}\sin\theta - g\cos\phi\, t_R < 0`. The ``max`` is the Coulomb
    limit of Eq 9: the body sticks (s = 0) where the impact impulse stops it. A body landing
    backwards on an uphill slides back with the deceleration
    :math:`g (f_p\cos\phi - \sin\phi)`, s counted negative. ``s_p`` is continuous in
    ``v_c0``, and increasing where :func:`pedthrow.throw_determines_speed` holds.

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import throw_distance
    >>> round(throw_distance(50 / 3.6), 2)              # adult wrap at 50 km/h, presets
    15.45
    >>> round(throw_distance(10.0, collision="forward"), 3)   # child forward projection
    6.83
    >>> throw_distance([10.0, 15.0, 20.0], phi=-3.0).round(2).tolist()   # 3 deg downhill
    [9.18, 19.02, 32.66]
    """
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    fast = _scalar_fast(v_c0, collision, errors, given)
    if fast is not None and 0 <= v_c0 <= V_MAX:
        value = _kernel.evaluate(float(v_c0), _kernel.constants(fast, _kernel.SCALAR),
                                 _kernel.SCALAR)
        if abs(value) <= LENGTH_MAX:  # else the array path says what overflows or is long
            return Report(value, np.array("")) if errors == "report" else value
    checks, shape, safe_v, q = _prepare(v_c0, collision, errors, given)
    finite = []
    s_p = _kernel.forward(safe_v, q, shape, finite=finite)
    _refuse_overflow(checks, s_p, safe_v, q, shape, finite[0])
    refuse_too_long(checks, s_p, safe_v, q, shape)
    return finish_elementwise(checks, s_p, shape)


@fill
def throw_components(
    v_c0,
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
    errors: str = "raise",
) -> ThrowComponents:
    """Every intermediate quantity of Eqs 1-10 for a throw.

    Takes the same arguments as :func:`throw_distance` and returns the flight time, range,
    landing velocities, slide and the sticking flag beside the throw distance.

    Parameters
    ----------
    v_c0 : array_like of float
        Vehicle speed at first contact with the pedestrian, [m/s]; 0 <= v_c0 <= 150.
    {model_parameters}
    {errors}

    Returns
    -------
    ThrowComponents
        Arrays broadcast to the call's shape; with ``errors="report"`` a
        :class:`~pedthrow.Report` ``(ThrowComponents, reason)``.

    {raises_domain_error}

    See Also
    --------
    throw_distance : the throw distance alone (faster).
    ThrowComponents : the attributes and their units.

    Notes
    -----
    The equations are those of :func:`throw_distance` (Eqs 1-10); see docs/model.md, 'Eq 9:
    the Coulomb limit and sticking' for ``stuck``.

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import throw_components
    >>> c = throw_components(10.0, collision="forward")
    >>> round(float(c.t_R), 4), round(float(c.R), 3), bool(c.stuck)
    (0.2856, 2.781, False)
    >>> bool(throw_components(3.0).stuck)     # adult wrap at 3 m/s: no slide after impact
    True
    """
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    checks, shape, safe_v, q = _prepare(v_c0, collision, errors, given)
    comps = _kernel.forward(safe_v, q, shape, components=True)
    _refuse_overflow(checks, comps["s_p"], safe_v, q, shape)
    refuse_too_long(checks, comps["s_p"], safe_v, q, shape)
    return checks.finish(ThrowComponents(**comps), shape)


@fill
def minimum_throw(*, collision: str = "wrap", errors: str = "raise", **params):
    """The shortest throw the model gives for these parameters: s_p at v_c0 = 0, [m].

    :func:`pedthrow.vehicle_speed` refuses shorter throws. At v_c0 = 0 the body drops from
    height ``h``: s_p = x_L(0) - h tan(phi), plus a slide back down a steep uphill where the
    impact impulse does not stop it (docs/model.md, 'Landing backwards on a steep uphill').

    Parameters
    ----------
    collision : {"wrap", "forward"}, default "wrap"
        Preset for the parameters not given.
    {errors}
    **params
        The model parameters of :func:`throw_distance` (theta, phi, h, f_p, mu, alpha, m_c,
        m_p, x_L, g), with the same units and valid ranges.

    Returns
    -------
    float or ndarray
        The throw distance at zero speed, [m]; negative where the body comes to rest behind
        the point of first contact (uphill).

    {raises_domain_error}

    See Also
    --------
    throw_distance, vehicle_speed

    Examples
    --------
    >>> from pedthrow import minimum_throw
    >>> minimum_throw(collision="forward")
    0.0
    >>> minimum_throw()                      # wrap: x_L of Fig 3 at zero speed, 0.5 m
    0.5
    >>> round(minimum_throw(collision="forward", phi=5.0), 4)   # uphill: lands 3.5 cm behind
    -0.035
    """
    return throw_distance(0.0, collision=collision, errors=errors, **params)
