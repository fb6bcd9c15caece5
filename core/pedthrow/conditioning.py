r"""How well a throw determines the speed: dv_c0/ds_p, and the speeds of a throw +- u.

The inverse :func:`pedthrow.vehicle_speed` finds the one speed whose throw (Eqs 1-10) is the
measured one. How much that speed can be trusted depends on how steeply the throw grows with
the speed there: with the presets a centimetre of throw moves the speed by 2-30 mm/s, but
with a launch that barely leaves the road (a small h, a downward launch, a body that sticks
at ground impact) the throw hardly changes with the speed at all, and a speed read from it
means nothing. :func:`speed_conditioning` (also ``vehicle_speed(..., detailed=True)``)
returns beside each speed

.. math::

    \frac{dv_{c0}}{ds_p} = \left(\frac{ds_p}{dv_{c0}}\right)^{-1},

the reciprocal of the kernel's own analytic derivative of Eqs 1-10 at the root, [m/s per m
of throw]; its linearised speed change for a throw uncertainty :math:`\pm u`,
:math:`u\,dv_{c0}/ds_p`; and the exact inverse at :math:`s_p - u` and :math:`s_p + u`. The
exact band is the one to quote: the throw is curved in the speed (close to
:math:`B + v^2/A^2`, Eq 17), so the band is not symmetric, and near the minimum throw the
linearisation fails outright (:math:`s_p - u` below the minimum throw has the speed 0).

The inverse refuses speeds with :math:`dv_{c0}/ds_p >` :data:`CONDITIONING_LIMIT`
(100 s^-1: 1 cm of throw moving the speed by more than 1 m/s), naming what makes the throw
flat there; see docs/model.md, 'What the throw determines'.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._docstrings import fill
from ._inputs import _HARMLESS, _safe_parameters, _shape
from ._inverse import _solve, inverse
from ._rules import throw_slope
from ._validation import Checks, Report, check_errors_mode, scalar_or_array
from .domain import CONDITIONING_LIMIT, CONDITIONING_RULE, LENGTH_MAX, as_real
from .parameters import V_MAX, resolve_parameters

__all__ = ["CONDITIONING_LIMIT", "CONDITIONING_RULE", "THROW_UNCERTAINTY", "SpeedConditioning",
           "speed_conditioning"]


class SpeedConditioning(NamedTuple):
    """A speed from a throw and how well the throw determines it, speeds in [m/s].

    Returned by :func:`speed_conditioning` and ``vehicle_speed(..., detailed=True)``; each
    field is a float, or an array of the call's broadcast shape.

    Attributes
    ----------
    v_c0 : float or ndarray
        The vehicle speed, the exact inverse at the throw, [m/s].
    dv_ds : float or ndarray
        dv_c0/ds_p at that speed, [m/s per m of throw]: the reciprocal of the kernel's
        derivative ds_p/dv_c0; at most :data:`CONDITIONING_LIMIT`.
    throw_uncertainty : float or ndarray
        The throw's uncertainty u the band is for, [m].
    speed_change : float or ndarray
        The linearised speed change for +-u, u dv_c0/ds_p, [m/s].
    speed_low, speed_high : float or ndarray
        The exact inverse at s_p - u and s_p + u, [m/s]; ``speed_low`` is 0 where s_p - u is
        at or below the minimum throw.
    """

    v_c0: float | np.ndarray
    dv_ds: float | np.ndarray
    throw_uncertainty: float | np.ndarray
    speed_change: float | np.ndarray
    speed_low: float | np.ndarray
    speed_high: float | np.ndarray


THROW_UNCERTAINTY = 0.1
"""The throw uncertainty of the detailed inverse when none is given, [m]: +-0.1 m, a careful
measurement of a rest position from a marked point of first contact."""

_UNCERTAINTY_VALID = f"a finite throw uncertainty > 0 m and <= {LENGTH_MAX:g} m"


@fill
def speed_conditioning(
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
    throw_uncertainty=THROW_UNCERTAINTY,
    errors: str = "raise",
) -> SpeedConditioning:
    r"""The speed of a throw and its conditioning: dv_c0/ds_p and the speeds of s_p +- u.

    The same inverse as :func:`pedthrow.vehicle_speed` (same arguments, same refusals,
    including the refusal of a speed the throw does not determine, dv_c0/ds_p >
    :data:`CONDITIONING_LIMIT`), and beside each speed its conditioning.

    Parameters
    ----------
    s_p : array_like of float
        Measured throw distance, [m]; from :func:`pedthrow.minimum_throw` to the throw at
        150 m/s, as for :func:`pedthrow.vehicle_speed`.
    collision, theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L, g
        The model's parameters, as for :func:`pedthrow.vehicle_speed`.
    throw_uncertainty : array_like of float, default 0.1
        The throw's uncertainty u, a half-width [m]; finite, > 0 and <= 10 km. s_p + u must
        be within the throw at 150 m/s.
    errors : {"raise", "nan", "report"}, default "raise"
        As for :func:`pedthrow.vehicle_speed`.

    Returns
    -------
    SpeedConditioning
        ``(v_c0, dv_ds, throw_uncertainty, speed_change, speed_low, speed_high)``; with
        ``errors="report"`` a :class:`~pedthrow.Report` ``(SpeedConditioning, reason)``.

    Raises
    ------
    DomainError
        Where :func:`pedthrow.vehicle_speed` raises (a refusal for conditioning has
        ``.valid`` :data:`CONDITIONING_RULE`); for a ``throw_uncertainty`` out of range, or
        with s_p + u beyond the throw at 150 m/s (``.parameter`` ``"throw_uncertainty"``).

    See Also
    --------
    vehicle_speed : the speed alone.
    speed_range : a Monte Carlo range over uncertain parameters and throw.

    Notes
    -----
    .. math::

        \frac{dv_{c0}}{ds_p} = \left(\frac{ds_p}{dv_{c0}}\right)^{-1}, \qquad
        v_{low,high} = s_p^{-1}(s_p \mp u)

    with :math:`ds_p/dv_{c0}` the chain rule through Eqs 2-10 and x_L (the kernel's own
    derivative, the one the Newton iteration uses). The band is exact, not linearised:
    :math:`s_p(v)` is convex in the speed over most of the range (close to
    :math:`B + v^2/A^2`, Eq 17), so ``speed_high - v_c0`` is smaller than
    ``v_c0 - speed_low`` and both differ from ``speed_change``; at the minimum throw the
    linearisation is of no use at all. See docs/model.md, 'What the throw determines'.

    {references_brach_han}

    Examples
    --------
    The README's worked example, an adult thrown 18.78 m (wrap presets), +-0.1 m:

    >>> from pedthrow import speed_conditioning
    >>> c = speed_conditioning(18.78)
    >>> round(c.v_c0, 3), round(c.dv_ds, 3), round(c.speed_change, 4)
    (15.448, 0.445, 0.0445)
    >>> round(c.speed_low, 4), round(c.speed_high, 4)
    (15.4037, 15.4927)

    A launch that barely leaves the road and sticks where it lands does not determine the
    speed: the throw is refused, naming what makes it flat:

    >>> try:
    ...     speed_conditioning(0.5, theta=-60.0, h=1e-4, x_L=0.5 - 1e-7)
    ... except ValueError as error:
    ...     print(error.parameters[:3])
    ('theta', 'h', 'mu')
    """
    check_errors_mode(errors)
    given = dict(theta=theta, phi=phi, h=h, f_p=f_p, mu=mu, alpha=alpha, m_c=m_c, m_p=m_p,
                 x_L=x_L, g=g)
    inner = "raise" if errors == "raise" else "report"
    out = inverse(s_p, collision, inner, given)  # as vehicle_speed
    if inner == "report":
        out, reason = out
    p = resolve_parameters(collision, **given)
    S = as_real("s_p", s_p)
    u = as_real("throw_uncertainty", throw_uncertainty)
    shape = np.broadcast_shapes(_shape(S, p), u.shape)
    checks = Checks(errors)
    if inner == "report":
        checks.adopt(np.broadcast_to(reason, shape))
    checks.require("throw_uncertainty", throw_uncertainty,
                   lambda u: np.isfinite(u) & (u > 0) & (u <= LENGTH_MAX), _UNCERTAINTY_VALID)
    q = _safe_parameters(p, checks, shape)
    valid = True if checks.ok else ~checks.invalid_mask(shape)
    v = np.broadcast_to(np.asarray(out, float), shape)
    if valid is not True:
        v = np.where(valid, v, 0.0)
        S = np.where(valid, S, _HARMLESS["x_L"])
        u = np.where(valid, u, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        dv_ds = 1.0 / throw_slope(v, q, shape)
    high_throw = np.broadcast_to(S + u, shape)
    low = _solve(np.broadcast_to(S - u, shape), q, shape)
    high = _solve(high_throw, q, shape)
    beyond = (high.long | (high_throw > LENGTH_MAX)) & valid
    checks.fail_where(
        beyond,
        f"s_p + throw_uncertainty is beyond the model's throw at {V_MAX:g} m/s for these "
        f"parameters (or {LENGTH_MAX:g} m): the band s_p +- u has no upper speed",
        np.broadcast_to(u, shape), parameter="throw_uncertainty", related=("s_p",),
        valid=f"s_p + throw_uncertainty <= the throw at v_c0 = {V_MAX:g} m/s")
    unsolved = (low.failed | low.slope | low.overflow | high.failed | high.slope
                | high.overflow) & valid & ~beyond
    checks.fail_where(
        unsolved,
        "the inverse found no speed for s_p +- throw_uncertainty for these parameters",
        np.broadcast_to(u, shape), parameter="throw_uncertainty", related=("s_p",),
        valid="a band s_p +- u the model reaches at speeds in [0, 150] m/s")
    values = tuple(np.broadcast_to(x, shape) for x in (
        v, dv_ds, u, dv_ds * u, low.v, high.v))
    result = checks.finish(values, shape)
    if errors == "report":
        result, why = result
        return Report(SpeedConditioning(*map(scalar_or_array, result)), why)
    return SpeedConditioning(*map(scalar_or_array, result))
