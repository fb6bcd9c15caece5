"""Vehicle motion after the impact and the rest separation, Eq 11.

The paper splits the vehicle's travel from first contact to rest into

* s_0 over the time t_0 the pedestrian takes to travel x_L, "at half its launch velocity":
  t_0 = x_L / (v'_c0 / 2) and s_0 = v_c0 t_0 (both as printed: the paper's approximation);
* s_1 at the constant speed v'_c0 (a distance the analyst gives; 0 when braking starts at
  once), ending at t_c1 = t_0 + s_1 / v'_c0;
* s_2 braking to rest at a constant deceleration a_2 g: s_2 = v'_c0^2 / (2 a_2 g), ending at
  t_c = t_c1 + v'_c0 / (a_2 g).

.. math::

    d = s_0 + s_1 + s_2 - s_p                                           \\quad (11)

d > 0 means the vehicle comes to rest beyond the pedestrian.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._validation import Checks, finite_nonneg, finite_pos, scalar_or_array, speed_positive_ok
from .parameters import resolve_parameters
from .throw import (
    _flight_and_slide,
    _safe_parameters,
    _shape,
    _xl_value,
    check_model_parameters,
)

__all__ = ["VehicleMotion", "vehicle_motion", "rest_separation"]


class VehicleMotion(NamedTuple):
    """Eq 11's pieces, SI units: times [s], distances [m]."""

    t_0: float | np.ndarray
    s_0: float | np.ndarray
    s_1: float | np.ndarray
    t_c1: float | np.ndarray
    s_2: float | np.ndarray
    t_c: float | np.ndarray
    s_p: float | np.ndarray
    d: float | np.ndarray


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
    """Vehicle travel to rest and its separation from the pedestrian's rest, Eq 11.

    Parameters
    ----------
    v_c0 : array_like
        Vehicle speed at first contact, [m/s], > 0.
    s_1 : array_like
        Travel at constant speed after the launch before braking, [m], >= 0.
    a_2 : array_like
        Braking deceleration in units of g, [-], > 0 (Table 1: 0.5).
    s_p : array_like, optional
        Measured throw distance [m]; default: the model's, :func:`pedthrow.throw_distance`.
    collision, **params
        Model parameters as for :func:`pedthrow.throw_distance` (x_L, masses, ...).

    Examples
    --------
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
    comps, _ = _flight_and_slide(v, q)
    v1 = comps["v_c0_prime"]
    x_L = _xl_value(q["x_L"], v)
    t_0 = x_L / (v1 / 2.0)
    s_0 = v * t_0
    t_c1 = t_0 + s1 / v1
    s_2 = v1**2 / (2.0 * a2 * g)
    t_c = t_c1 + v1 / (a2 * g)
    sp = comps["s_p"] if s_p is None else np.where(bad, 0.0, np.asarray(s_p, float))
    d = s_0 + s1 + s_2 - sp
    values = tuple(np.broadcast_to(x, shape) for x in (t_0, s_0, s1, t_c1, s_2, t_c, sp, d))
    out = checks.finish(values, shape)
    if checks.errors == "report":
        values, reason = out
        return VehicleMotion(*(scalar_or_array(np.asarray(x)) for x in values)), reason
    return VehicleMotion(*(scalar_or_array(np.asarray(x)) for x in out))


def rest_separation(v_c0, **kwargs):
    """Distance d between the vehicle's and the pedestrian's rest positions, Eq 11, [m].

    Arguments as for :func:`vehicle_motion`.

    >>> round(rest_separation(10.0, collision="forward"), 3)
    2.841
    """
    result = vehicle_motion(v_c0, **kwargs)
    if kwargs.get("errors") == "report":
        motion, reason = result
        return motion.d, reason
    return result.d
