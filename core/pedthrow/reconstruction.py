"""Vehicle speed from throw distance: the exact inverse of Eqs 1-10, and Eqs 14-18.

:func:`vehicle_speed` inverts :func:`pedthrow.throw_distance` for the same parameters, on any
grade, with a speed-dependent x_L and in the sticking regime, by a vectorized safeguarded
Newton iteration (analytic derivative, bracket kept for every element, bisection whenever a
Newton step leaves it). The inverse's domain is where ``s_p(v_c0)`` is continuous and
increasing (:func:`pedthrow.monotonicity.throw_determines_speed`; parameters outside it are
refused, since one throw would fit several speeds), so the root is unique.

The reconstruction form of the paper (flat road, constant x_L, no sticking, mu = f_p) is

.. math::

    A_p = \\sqrt{\\frac{2 f_p g}{f_p^2 \\sin^2\\theta + f_p \\sin 2\\theta + \\cos^2\\theta}}
                                                                         \\quad (15)

    B = x_L + f_p h                                                       \\quad (16)

    A = A_p \\frac{m_c + m_p}{\\alpha m_c}                                  \\quad (18)

    v_{p0} = A_p \\sqrt{s_p - B}, \\qquad v_{c0} = A \\sqrt{s_p - B}          \\quad (14, 17)

Under those assumptions Eq 17 is exact, and :func:`vehicle_speed` agrees with it to
rounding. On a grade, with the bilinear x_L, or where the body sticks at ground impact, only
:func:`vehicle_speed` is right: in the sticking regime s_p can be smaller than B (docs/model.md,
'The reconstruction form, Eqs 14-18').
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _scaled
from ._docstrings import fill
from ._inputs import _safe_parameters, check_model_parameters
from ._inverse import inverse
from ._scaled import refuse_unrepresentable
from ._validation import (
    SPEED_VALID,
    Checks,
    Report,
    finish_elementwise,
    finite,
    scalar_or_array,
    speed_range_ok,
)
from .conditioning import speed_conditioning
from .domain import DomainError
from .parameters import V_MAX, resolve_parameters
from .secondary_impact import BilinearXL

__all__ = [
    "vehicle_speed",
    "reconstruction_coefficients",
    "ReconstructionCoefficients",
    "eq17_speed",
]


class ReconstructionCoefficients(NamedTuple):
    """The coefficients of the reconstruction form, Eqs 15, 18 and 16.

    Returned by :func:`reconstruction_coefficients`; each is a float, or an array broadcast to
    the shape of the call.

    Attributes
    ----------
    A_p : float or ndarray
        Eq 15: launch speed per root throw, v_p0 = A_p sqrt(s_p - B), [m^0.5/s].
    A : float or ndarray
        Eq 18: vehicle speed per root throw, v_c0 = A sqrt(s_p - B), [m^0.5/s].
    B : float or ndarray
        Eq 16: throw offset x_L + f_p h, [m].

    Examples
    --------
    >>> from pedthrow import reconstruction_coefficients
    >>> A_p, A, B = reconstruction_coefficients(collision="forward")
    >>> round(A, 3), round(B, 3)
    (3.912, 0.296)
    """

    A_p: float | np.ndarray
    A: float | np.ndarray
    B: float | np.ndarray


@fill
def reconstruction_coefficients(
    *,
    collision: str = "wrap",
    theta=None,
    h=None,
    f_p=None,
    alpha=None,
    m_c=None,
    m_p=None,
    x_L=None,
    v_c0=None,
    g=None,
    errors: str = "raise",
) -> ReconstructionCoefficients:
    r"""Coefficients A_p, A and B of the reconstruction form v_c0 = A sqrt(s_p - B), Eqs 15-18.

    The form assumes a flat road, mu = f_p, a constant x_L and a body that slides after the
    ground impact (docs/model.md, 'The reconstruction form, Eqs 14-18'); A and A_p do not
    depend on the grade, mu or x_L, so those are not arguments. B needs a constant x_L: with
    the bilinear x_L of Fig 3 (the wrap preset) give ``v_c0`` to evaluate x_L(v_c0), or pass
    a constant ``x_L``.

    Parameters
    ----------
    collision : {"wrap", "forward"}, default "wrap"
        Preset for every parameter left as ``None`` (Table 1).
    theta : array_like of float, optional
        Launch angle above the road surface, [deg]; -atan(1/f_p) < theta <= 60 (launched
        more steeply downwards the body sticks at ground impact at every speed, and the form
        does not apply). Preset: 5.9 (wrap), 0 (forward).
    h : array_like of float, optional
        Centre-of-gravity height at launch, [m]; 0 <= h <= 5. Preset: 1.0 (wrap), 0.4
        (forward).
    f_p : array_like of float, optional
        Pedestrian-ground drag factor, [-]; > 0. Preset: 0.74.
    alpha : array_like of float, optional
        Launch speed ratio v_p0 / v'_c0, [-]; 0 < alpha <= 2. Preset: 1.0.
    m_c, m_p : array_like of float, optional
        Vehicle and pedestrian mass, [kg]; > 0, m_p <= m_c. Preset: 1125; 65 (wrap), 30
        (forward).
    x_L : array_like of float or BilinearXL, optional
        Travel between the primary and the secondary impact, [m]; >= 0. Preset: Fig 3's model
        (wrap), 0 (forward).
    v_c0 : array_like of float, optional
        Vehicle speed at which to evaluate a speed-dependent x_L, [m/s]; 0 <= v_c0 <= 150.
        Required when x_L is a :class:`~pedthrow.BilinearXL`, ignored otherwise.
    g : array_like of float, optional
        Acceleration of gravity, [m/s^2]; > 0. Default 9.81 (pedthrow's value).
    {errors}

    Returns
    -------
    ReconstructionCoefficients
        ``(A_p, A, B)`` in [m^0.5/s], [m^0.5/s] and [m], finite (A_p, A > 0, B >= 0); with
        ``errors="report"`` a :class:`~pedthrow.Report` ``(ReconstructionCoefficients,
        reason)``.

    {raises_domain_error}
        {beyond_floating_point}
        Also when x_L is speed-dependent and ``v_c0`` is not given (``.parameter`` is
        ``"x_L"``).

    See Also
    --------
    eq17_speed : Eq 17 with these coefficients.
    vehicle_speed : the exact inverse, valid where Eq 17 is not.

    Notes
    -----
    .. math::

        A_p = \sqrt{\frac{2 f_p g}{f_p^2 \sin^2\theta + f_p \sin 2\theta + \cos^2\theta}}
                                                                         \quad (15)

        B = x_L + f_p h                                                   \quad (16)

        A = A_p \frac{m_c + m_p}{\alpha m_c}                              \quad (18)

    Eq 15's denominator is :math:`(f_p \sin\theta + \cos\theta)^2`; A_p is evaluated as
    :math:`\sqrt{2 f_p g} / (f_p \sin\theta + \cos\theta)`, and every product and sum
    (the masses' included) without overflow or underflow.

    The wrap rows of Table 2 reproduce to +-0.01 with these equations; the forward rows only
    with the unrounded alpha (docs/model.md, 'Table 2: the forward rows and the rounding of
    alpha').

    {references_brach_han}

    Examples
    --------
    Table 2, Dettinger (adult/reconstruction): f_p = 0.8, theta = 7.3 deg, alpha = 1 and
    h = 1 m give the printed A = 3.83:

    >>> from pedthrow import reconstruction_coefficients
    >>> c = reconstruction_coefficients(f_p=0.8, theta=7.3, x_L=0.0)
    >>> round(c.A, 2), round(c.B, 2)
    (3.83, 0.8)

    With Fig 3's x_L (the wrap preset), B depends on the speed:

    >>> round(reconstruction_coefficients(v_c0=15.0).B, 4)      # x_L(15 m/s) = 1.1667 m
    1.9067
    """
    p = resolve_parameters(
        collision, theta=theta, h=h, f_p=f_p, alpha=alpha, m_c=m_c, m_p=m_p, x_L=x_L, g=g
    )
    checks = Checks(errors)
    check_model_parameters(checks, p)
    if isinstance(p["x_L"], BilinearXL):
        if v_c0 is None:
            raise DomainError(
                "x_L is the speed-dependent model of Fig 3, so B = x_L + f_p h is not a "
                "constant: give v_c0 (m/s) to evaluate x_L(v_c0), or a constant x_L (m)",
                parameter="x_L", related=("v_c0",), valid="a constant x_L, or v_c0 given",
            )
        checks.require("v_c0", v_c0, speed_range_ok, SPEED_VALID)
    shape = np.broadcast_shapes(
        *(np.shape(v) for v in p.values() if not isinstance(v, BilinearXL)),
        np.shape(v_c0) if v_c0 is not None else (),
    )
    q = _safe_parameters(p, checks, shape)
    f = np.asarray(q["f_p"], float)
    th = np.radians(np.asarray(q["theta"], float))
    g_ = np.asarray(q["g"], float)
    m_c_, m_p_ = np.asarray(q["m_c"], float), np.asarray(q["m_p"], float)
    alpha = np.asarray(q["alpha"], float)
    h_ = np.asarray(q["h"], float)
    if isinstance(p["x_L"], BilinearXL):
        v = np.asarray(v_c0, float)
        xl = p["x_L"](np.where(np.isfinite(v), v, 0.0))
    else:
        xl = np.asarray(q["x_L"], float)
    x = _scaled.lift(f, g_, m_c_, m_p_, alpha, h_, xl)
    with np.errstate(all="ignore"):
        # Eq 15's denominator is (f_p sin(theta) + cos(theta))^2: zero at theta =
        # -atan(1/f_p), where the throw would not depend on the speed; below it the body
        # sticks at ground impact at every speed, and the form does not apply.
        root = x(f) * np.sin(th) + np.cos(th)
        checks.fail_where(
            ~root.greater(0.0) if isinstance(root, _scaled.Scaled) else ~(root > 0),
            "theta must exceed -atan(1/f_p) for the reconstruction form (f_p sin(theta) + "
            "cos(theta) > 0): launched more steeply downwards the body sticks at ground "
            "impact at every speed, so Eqs 14-18 do not apply (vehicle_speed does)",
            np.asarray(p["theta"], float),
            parameter="theta", related=("f_p",), valid="f_p sin(theta) + cos(theta) > 0",
        )
        A_p = _scaled.sqrt(x(2.0) * f * g_) / _scaled.maximum(root, 0.0)  # Eq 15
        A = A_p * (x(m_c_) + m_p_) / (x(alpha) * m_c_)  # Eq 18
        B = x(xl) + x(f) * h_  # Eq 16
    A_p = refuse_unrepresentable(checks, A_p, "A_p of Eq 15", parameter="f_p",
                                 related=("theta", "g"))
    A = refuse_unrepresentable(checks, A, "A of Eq 18", parameter="alpha",
                               related=("m_c", "m_p", "f_p", "theta", "g"))
    B = refuse_unrepresentable(checks, B, "B = x_L + f_p h of Eq 16", parameter="h",
                               related=("f_p", "x_L"))
    out = checks.finish(
        tuple(np.broadcast_to(x, shape) for x in (A_p, A, B)), shape
    )
    if checks.errors == "report":
        values, reason = out
        return Report(ReconstructionCoefficients(*(scalar_or_array(x) for x in values)), reason)
    return ReconstructionCoefficients(*(scalar_or_array(x) for x in out))


@fill
def eq17_speed(s_p, A, B, *, errors: str = "raise"):
    r"""Vehicle speed of the reconstruction form, v_c0 = A sqrt(s_p - B), Eq 17, [m/s].

    With A_p in place of A it is Eq 14, the launch speed. Exact only where the form's
    assumptions hold (flat road, mu = f_p, constant x_L, no sticking); use
    :func:`vehicle_speed` otherwise.

    Parameters
    ----------
    s_p : array_like of float
        Throw distance, [m]; finite, >= ``B`` and <= B + (150/A)^2 (the form's throw at
        150 m/s, pedthrow's speed limit).
    A : array_like of float
        Coefficient A of Eq 18 (or A_p of Eq 15), [m^0.5/s]; finite and > 0.
    B : array_like of float
        Offset B of Eq 16, [m]; finite.
    {errors}

    Returns
    -------
    float or ndarray
        Vehicle speed (launch speed with A_p), [m/s]; 0 <= v <= 150.

    {raises_domain_error}
        {beyond_floating_point}
        ``s_p < B`` is outside the form's domain (``.parameter`` ``"s_p"``).

    See Also
    --------
    reconstruction_coefficients : A_p, A and B from the model parameters.
    vehicle_speed : the exact inverse of Eqs 1-10.

    Notes
    -----
    .. math::

        v_{p0} = A_p \sqrt{s_p - B} \quad (14), \qquad v_{c0} = A \sqrt{s_p - B} \quad (17)

    {references_brach_han}

    Examples
    --------
    Table 2, Dettinger: A = 3.83, B = 2.05 m, for a throw of 20 m:

    >>> from pedthrow import eq17_speed
    >>> round(eq17_speed(20.0, 3.83, 2.05), 3)
    16.227
    """
    checks = Checks(errors)
    checks.require("s_p", s_p, finite, "a finite throw distance in m")
    checks.require("A", A, lambda a: np.isfinite(a) & (a > 0), "finite and > 0")
    checks.require("B", B, finite, "finite (m)")
    s = np.asarray(s_p, float)
    b = np.asarray(B, float)
    a = np.asarray(A, float)
    x = _scaled.lift(s, a, b)
    with np.errstate(all="ignore"):
        checks.fail_where(
            np.isfinite(s) & np.isfinite(b) & (s < b),
            "s_p must be >= B for Eq 17 (the throw is shorter than the reconstruction "
            "form's offset B = x_L + f_p h)",
            s,
            parameter="s_p", related=("B",), valid="s_p >= B",
        )
        value = x(a) * _scaled.sqrt(_scaled.maximum(x(s) - b, 0.0))
        fast = value.greater(V_MAX) if isinstance(value, _scaled.Scaled) else value > V_MAX
        checks.fail_where(
            np.isfinite(s) & np.isfinite(b) & (s >= b) & np.isfinite(a) & (a > 0) & fast,
            f"the speed of Eq 17 exceeds {V_MAX:g} m/s, pedthrow's speed limit: s_p is too "
            "long for A and B",
            s,
            parameter="s_p", related=("A", "B"),
            valid=f"s_p <= B + ({V_MAX:g}/A)^2",
        )
    value = refuse_unrepresentable(checks, value, "the speed of Eq 17", parameter="s_p",
                                   related=("A", "B"))
    return finish_elementwise(checks, value)


@fill
def vehicle_speed(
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
    errors: str = "raise",
    detailed: bool = False,
    throw_uncertainty=None,
):
    r"""Vehicle impact speed v_c0 from throw distance s_p: the exact inverse of Eqs 1-10.

    Solves :func:`pedthrow.throw_distance` ``(v_c0, **parameters) = s_p`` for the same
    parameters, on any grade, with a speed-dependent x_L and in the sticking regime. The throw
    distance is continuous in the speed, and increasing wherever
    :func:`pedthrow.throw_determines_speed` holds (the presets and every row of Table 2
    among them), so each throw at or above the model's minimum has one speed there; other
    parameters are refused (docs/model.md, 'When one throw fits several speeds').

    Parameters
    ----------
    s_p : array_like of float
        Measured throw distance, first contact to rest along the road, [m]; at least
        :func:`minimum_throw` for the parameters (the body dropped at v_c0 = 0) and at most
        the throw at 150 m/s.
    {model_parameters}
    {errors}
    detailed : bool, default False
        Return beside each speed how well the throw determines it: a
        :class:`~pedthrow.SpeedConditioning` (dv_c0/ds_p and the speeds of the throw +- u),
        as :func:`pedthrow.speed_conditioning`.
    throw_uncertainty : array_like of float, optional
        With ``detailed=True``: the throw's uncertainty u, [m]; 0 < u <= 10 km (default
        0.1 m). Refused without ``detailed=True``.

    Returns
    -------
    v_c0 : float or ndarray
        Vehicle speed at first contact, [m/s]. A float for scalar input; a
        :class:`~pedthrow.Report` with ``errors="report"``; a
        :class:`~pedthrow.SpeedConditioning` with ``detailed=True``.

    {raises_domain_error}
        A throw shorter than the minimum throw, or longer than the throw at 150 m/s, is
        outside the domain (``.parameter`` ``"s_p"``); so are parameters for which one throw
        fits several speeds (``.parameter`` ``"theta"``, ``.related`` phi, mu, f_p, h), and
        a throw that does not determine its speed, dv_c0/ds_p above
        :data:`pedthrow.domain.CONDITIONING_LIMIT` (``.valid``
        :data:`pedthrow.domain.CONDITIONING_RULE`; ``.parameter`` and ``.related`` name
        what makes the throw flat there: docs/model.md, 'What the throw determines').

    See Also
    --------
    throw_distance : the forward model, Eqs 1-10.
    throw_determines_speed : the parameters for which the inverse is unique.
    eq17_speed : the paper's closed form, Eq 17, exact on a flat road without sticking.
    speed_range : a Monte Carlo range of the speed over uncertain parameters.

    Notes
    -----
    The equations inverted are those of :func:`throw_distance`. Where the assumptions of the
    reconstruction form hold (:math:`\phi = 0`, constant :math:`x_L`, :math:`\mu = f_p`, no
    sticking) the result equals Eq 17,

    .. math::

        v_{c0} = A \sqrt{s_p - B}                                           \quad (17)

    to rounding. The inverse is a safeguarded Newton iteration on the throw distance, with the
    analytic derivative and a bracket kept for every element, started from Eq 17 with the grade
    folded in.

    {references_brach_han}

    Examples
    --------
    The README's worked example, an adult thrown 18.78 m (wrap presets):

    >>> from pedthrow import vehicle_speed, throw_distance
    >>> v = vehicle_speed(18.78)
    >>> round(v * 3.6, 1)                                  # km/h
    55.6
    >>> round(throw_distance(v), 10)                       # and back
    18.78

    On a 5 deg downhill grade the same throw needs less speed:

    >>> round(vehicle_speed(18.78, phi=-5.0) * 3.6, 1)
    52.2

    A throw shorter than the model allows is an error, or NaN element by element:

    >>> vehicle_speed([18.78, 0.2], errors="nan").round(3).tolist()
    [15.448, nan]

    How well the throw determines the speed: 1 m of throw moves it by 0.445 m/s here, and
    +-0.1 m of throw gives 15.404 to 15.493 m/s:

    >>> c = vehicle_speed(18.78, detailed=True)
    >>> round(c.dv_ds, 3), round(c.speed_low, 3), round(c.speed_high, 3)
    (0.445, 15.404, 15.493)
    """
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    if detailed or throw_uncertainty is not None:
        if not detailed:
            raise DomainError("throw_uncertainty belongs to the detailed form: give "
                              "detailed=True with it", parameter="throw_uncertainty",
                              related=("detailed",), valid="detailed=True")
        band = {} if throw_uncertainty is None else {"throw_uncertainty": throw_uncertainty}
        return speed_conditioning(s_p, collision=collision, errors=errors, **band, **given)
    return inverse(s_p, collision, errors, given)
