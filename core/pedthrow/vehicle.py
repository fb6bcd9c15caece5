"""Vehicle motion after the impact and the rest separation, Eq 11.

The paper splits the vehicle's travel from first contact to rest into

* s_0 over the time t_0 the pedestrian takes to travel x_L, "at half its launch velocity":
  t_0 = x_L / (v'_c0 / 2) and s_0 = v_c0 t_0, both as printed (the paper's "rough
  approximation": it writes v'_c0, not the launch speed alpha v'_c0, and the vehicle covers
  s_0 at v_c0);
* s_1 at the constant speed v'_c0 (a distance the analyst gives; 0 when braking starts at
  once), ending at t_c1 = t_0 + s_1 / v'_c0;
* s_2 braking to rest at a constant deceleration a_2 g (Table 1's a_2 = 0.5 read in units
  of g): s_2 = v'_c0^2 / (2 a_2 g), ending at t_c = t_c1 + v'_c0 / (a_2 g).

.. math::

    d = s_0 + s_1 + s_2 - s_p                                           \\quad (11)

d > 0 means the vehicle comes to rest beyond the pedestrian. See docs/model.md, 'Vehicle
motion: the approximations of Eq 11' and 'a_2 is a deceleration in g'.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _scaled
from ._docstrings import fill
from ._inputs import _safe_parameters, _shape, _xl_value, check_model_parameters
from ._scaled import refuse_unrepresentable
from ._validation import Checks, finite_nonneg, finite_pos, scalar_or_array, speed_positive_ok
from .parameters import resolve_parameters
from .throw import throw_distance

__all__ = ["VehicleMotion", "vehicle_motion", "rest_separation"]


class VehicleMotion(NamedTuple):
    """The pieces of Eq 11, SI units: times [s], distances [m].

    Returned by :func:`vehicle_motion`; floats, or arrays broadcast to the call's shape.

    Attributes
    ----------
    t_0 : float or ndarray
        Time the pedestrian takes to travel x_L, x_L / (v'_c0 / 2), [s].
    s_0 : float or ndarray
        Vehicle travel during t_0, v_c0 t_0, [m].
    s_1 : float or ndarray
        Vehicle travel at the constant speed v'_c0 before braking, [m] (as given).
    t_c1 : float or ndarray
        Time braking starts, t_0 + s_1 / v'_c0, [s].
    s_2 : float or ndarray
        Braking distance to rest, v'_c0^2 / (2 a_2 g), [m].
    t_c : float or ndarray
        Time the vehicle comes to rest, t_c1 + v'_c0 / (a_2 g), [s].
    s_p : float or ndarray
        Pedestrian throw distance used, given or the model's, [m].
    d : float or ndarray
        Rest separation s_0 + s_1 + s_2 - s_p, [m]; > 0 when the vehicle stops beyond the
        pedestrian.
    """

    t_0: float | np.ndarray
    s_0: float | np.ndarray
    s_1: float | np.ndarray
    t_c1: float | np.ndarray
    s_2: float | np.ndarray
    t_c: float | np.ndarray
    s_p: float | np.ndarray
    d: float | np.ndarray


@fill
def vehicle_motion(
    v_c0,
    *,
    s_1=0.0,
    a_2=0.5,
    s_p=None,
    collision: str = "wrap",
    errors: str = "raise",
    **params,
) -> VehicleMotion:
    r"""Vehicle travel to rest and its separation from the pedestrian's rest position, Eq 11.

    Parameters
    ----------
    v_c0 : array_like of float
        Vehicle speed at first contact, [m/s]; 0 < v_c0 <= 150.
    s_1 : array_like of float, default 0.0
        Vehicle travel at constant speed after the impact, before braking, [m]; finite and
        >= 0.
    a_2 : array_like of float, default 0.5
        Braking deceleration in units of g, [-]; finite and > 0. Table 1 gives 0.5 without a
        unit; pedthrow reads it in g (docs/model.md, 'a_2 is a deceleration in g').
    s_p : array_like of float, optional
        Measured throw distance, [m]; finite and >= 0. Default: the model's,
        :func:`throw_distance` at ``v_c0`` with the same parameters.
    collision : {"wrap", "forward"}, default "wrap"
        Preset for the model parameters not given.
    {errors}
    **params
        Model parameters of :func:`throw_distance` (theta, phi, h, f_p, mu, alpha, m_c, m_p,
        x_L, g), with its units and valid ranges; x_L and the masses enter t_0 and v'_c0.

    Returns
    -------
    VehicleMotion
        ``(t_0, s_0, s_1, t_c1, s_2, t_c, s_p, d)``, finite (times and the distances s_0,
        s_1, s_2 >= 0); with ``errors="report"`` a :class:`~pedthrow.Report`
        ``(VehicleMotion, reason)``.

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    rest_separation : d alone.

    Notes
    -----
    .. math::

        d = s_0 + s_1 + s_2 - s_p
          = v_{c0} t_0 + v'_{c0} (t_{c1} - t_0) + a_2 g (t_c - t_{c1})^2 / 2 - s_p
                                                                            \quad (11)

    with :math:`t_0 = x_L / (v'_{c0}/2)` as printed (docs/model.md, 'Vehicle motion: the
    approximations of Eq 11'): for alpha != 1 it differs from "half its launch velocity", which
    would be :math:`\alpha v'_{c0}/2`. For forward projection x_L = 0, so t_0 = s_0 = 0.

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import vehicle_motion
    >>> m = vehicle_motion(50 / 3.6)                 # adult wrap, braking at once at 0.5 g
    >>> round(m.s_0, 2), round(m.s_2, 2), round(m.s_p, 2), round(m.d, 2)
    (2.31, 17.57, 15.45, 4.44)
    >>> m = vehicle_motion(10.0, collision="forward")
    >>> round(m.s_2, 3), round(m.d, 3)
    (9.671, 2.841)
    """
    p = resolve_parameters(collision, **params)
    checks = Checks(errors)
    checks.require("v_c0", v_c0, speed_positive_ok, "a finite speed > 0 and <= 150 m/s")
    checks.require("s_1", s_1, finite_nonneg, "a finite distance >= 0 m")
    checks.require("a_2", a_2, finite_pos, "a finite deceleration > 0 g")
    if s_p is not None:
        checks.require("s_p", s_p, finite_nonneg, "a finite throw distance >= 0 m")
    check_model_parameters(checks, p)
    arrays = [np.asarray(x) for x in (v_c0, s_1, a_2) + ((s_p,) if s_p is not None else ())]
    shape = np.broadcast_shapes(_shape(v_c0, p), *(a.shape for a in arrays))
    q = _safe_parameters(p, checks, shape)
    bad = checks.invalid_mask(shape) if not checks.ok else np.zeros(shape, bool)
    v = np.where(bad, 1.0, np.broadcast_to(np.asarray(v_c0, float), shape))
    s1 = np.where(bad, 0.0, np.broadcast_to(np.asarray(s_1, float), shape))
    a2 = np.where(bad, 0.5, np.broadcast_to(np.asarray(a_2, float), shape))
    g = np.asarray(q["g"], float)
    if s_p is None:
        with np.errstate(all="ignore"):  # a throw that is not a number is refused below
            model = throw_distance(v, collision=collision, errors="report", **q)
        _absorb(checks, model.reason)
        refused = np.asarray(model.reason != "", bool)
        checks.fail_where(
            ~refused & ~np.isfinite(model.value),
            "the throw of Eqs 1-10 is not a finite number for these parameters",
            parameter="v_c0", related=tuple(name for name in q if name != "collision"),
            valid="parameters for which the model's throw is finite",
        )
        sp = np.where(refused | ~np.isfinite(model.value), 0.0, model.value)
    else:
        sp = np.where(bad, 0.0, np.asarray(s_p, float))
    m_c, m_p = np.asarray(q["m_c"], float), np.asarray(q["m_p"], float)
    x_L = _xl_value(q["x_L"], v)
    x = _scaled.lift(v, s1, a2, g, m_c, m_p, x_L, sp)
    with np.errstate(all="ignore"):
        # v'_c0 = m_c / (m_c + m_p) v_c0, Eq 3, as the throw's kernel computes it: the ratio
        # as 1 / (1 + m_p/m_c), without the sum of masses
        v1 = x(1.0) / (x(m_p) / m_c + 1.0) * v
        t_0 = x(x_L) / (v1 / 2.0)
        s_0 = x(v) * t_0
        t_c1 = t_0 + x(s1) / v1
        s_2 = v1 * v1 / (x(2.0) * a2 * g)
        t_c = t_c1 + v1 / (x(a2) * g)
        d = s_0 + s1 + s_2 - sp
    masses = ("m_c", "m_p")
    pieces = []
    for piece, quantity, parameter, related in (
        (t_0, "t_0 = x_L / (v'_c0/2)", "v_c0", ("x_L", *masses)),
        (s_0, "s_0 = v_c0 t_0", "x_L", masses),
        (s1, "", "", ()),
        (t_c1, "t_c1 = t_0 + s_1/v'_c0", "v_c0", ("s_1", "x_L", *masses)),
        (s_2, "s_2 = v'_c0^2/(2 a_2 g)", "a_2", ("g", "v_c0", *masses)),
        (t_c, "t_c = t_c1 + v'_c0/(a_2 g)", "a_2", ("g", "v_c0", "s_1", "x_L",
                                                          *masses)),
        (sp, "", "", ()),
        (d, "d = s_0 + s_1 + s_2 - s_p", "s_1", ("a_2", "g", "x_L", *masses)),
    ):
        if quantity:
            piece = refuse_unrepresentable(checks, piece, quantity, parameter=parameter,
                                           related=related, small=piece is not d)
        pieces.append(piece)
    values = tuple(np.broadcast_to(x, shape) for x in pieces)
    out = checks.finish(values, shape)
    if checks.errors == "report":
        values, reason = out
        return VehicleMotion(*(scalar_or_array(np.asarray(x)) for x in values)), reason
    return VehicleMotion(*(scalar_or_array(np.asarray(x)) for x in out))


def _absorb(checks: Checks, reason: np.ndarray) -> None:
    """Record in ``checks`` the refusals of another call's report (each with its own
    parameter to blame)."""
    reason = np.asarray(reason, dtype=object)
    seen = {}
    for r in reason.flat:
        if r:
            seen.setdefault(id(r), r)
    for r in seen.values():
        mask = np.asarray(np.frompyfunc(lambda y, r=r: y is r, 1, 1)(reason), dtype=bool)
        checks.fail_where(mask, str(r), parameter=r.parameter, related=r.related,
                          valid=r.valid)


@fill
def rest_separation(v_c0, **kwargs):
    r"""Distance d between the vehicle's and the pedestrian's rest positions, Eq 11, [m].

    Parameters
    ----------
    v_c0 : array_like of float
        Vehicle speed at first contact, [m/s]; 0 < v_c0 <= 150.
    **kwargs
        ``s_1``, ``a_2``, ``s_p``, ``collision``, ``errors`` and the model parameters, as for
        :func:`vehicle_motion`.

    Returns
    -------
    float or ndarray
        d, [m]; > 0 when the vehicle comes to rest beyond the pedestrian. With
        ``errors="report"`` a pair ``(d, reason)``.

    {raises_domain_error}
        {beyond_floating_point}

    See Also
    --------
    vehicle_motion : every piece of Eq 11.

    Notes
    -----
    .. math::

        d = s_0 + s_1 + s_2 - s_p                                           \quad (11)

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import rest_separation
    >>> round(rest_separation(10.0, collision="forward"), 3)
    2.841
    >>> round(rest_separation(50 / 3.6, s_1=3.0, s_p=18.0), 2)   # 3 m before braking, 18 m throw
    4.89
    """
    result = vehicle_motion(v_c0, **kwargs)
    if kwargs.get("errors") == "report":
        motion, reason = result
        return motion.d, reason
    return result.d
