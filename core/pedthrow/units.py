"""Unit conversions for the layers above the core (Excel, CLI), with strict unit names.

The core works in SI (m/s, m, kg) with angles in degrees. Speeds: ``"m/s"``, ``"km/h"``,
``"mph"``; lengths: ``"m"``, ``"ft"``; masses: ``"kg"``, ``"lb"``. The factors are exact by
definition (international foot and pound). A name not listed is an error, never a default.

>>> to_si(50.0, "km/h")
13.88888888888889
>>> round(from_si(13.88888888888889, "mph"), 6)
31.068560
>>> round(reconstruction_a_from_si(3.912, "km/h", "m"), 3)   # Eq 17's A, per sqrt(length)
14.083
>>> round(speed_per_length_from_si(0.445, "km/h", "m"), 3)    # dv_c0/ds_p, per length
1.602
>>> to_si(1.0, "kmh")
Traceback (most recent call last):
...
pedthrow.domain.DomainError: unit must be one of 'm/s', 'km/h', 'mph', 'm', 'ft', 'kg', 'lb' ...
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from ._docstrings import filler
from .domain import DomainError, as_real

__all__ = [
    "SPEED_UNITS",
    "LENGTH_UNITS",
    "MASS_UNITS",
    "UNIT_SYSTEMS",
    "to_si",
    "from_si",
    "convert",
    "unit_kind",
    "reconstruction_a_from_si",
    "speed_per_length_from_si",
]

SPEED_UNITS = MappingProxyType({"m/s": 1.0, "km/h": 1.0 / 3.6, "mph": 0.44704})
LENGTH_UNITS = MappingProxyType({"m": 1.0, "ft": 0.3048})
MASS_UNITS = MappingProxyType({"kg": 1.0, "lb": 0.45359237})
_ALL = {**SPEED_UNITS, **LENGTH_UNITS, **MASS_UNITS}
_KIND = {
    **{u: "speed" for u in SPEED_UNITS},
    **{u: "length" for u in LENGTH_UNITS},
    **{u: "mass" for u in MASS_UNITS},
}

UNIT_SYSTEMS = MappingProxyType(
    {
        "m/s": MappingProxyType({"speed": "m/s", "length": "m", "mass": "kg"}),
        "km/h": MappingProxyType({"speed": "km/h", "length": "m", "mass": "kg"}),
        "mph": MappingProxyType({"speed": "mph", "length": "ft", "mass": "lb"}),
    }
)
"""The unit systems the Excel and CLI layers offer, keyed by their speed unit."""

_fill = filler(
    unit="""\
unit : str
    ``"m/s"``, ``"km/h"``, ``"mph"``, ``"m"``, ``"ft"``, ``"kg"`` or ``"lb"``.""",
    raises_conversion="""\
Raises
------
DomainError
    For a unit name not listed (``.parameter`` is ``"unit"``); names are exact: ``"kmh"``
    or ``"KM/H"`` is an error, never a guess. For a finite value whose conversion is
    beyond floating point -- infinite, or a nonzero normal value that would become 0 or
    subnormal (``.parameter`` is ``"value"``); its subclass
    :class:`~pedthrow.domain.FormError` for a value that is not a real number (a bool,
    text).""",
    speed_and_length_units="""\
speed_unit : str
    ``"m/s"``, ``"km/h"`` or ``"mph"``.
length_unit : str
    ``"m"`` or ``"ft"``.""",
    raises_per_length="""\
Raises
------
DomainError
    For a unit name not listed, or one of the wrong kind (``.parameter`` is
    ``"speed_unit"`` or ``"length_unit"``); for a value whose conversion is beyond
    floating point, as for :func:`from_si` (``.parameter`` is ``"value"``).""",
)
"""The docstring texts the conversions share (:mod:`pedthrow._docstrings`): the unit
arguments and their refusals."""


def _factor(unit: str) -> float:
    if not isinstance(unit, str) or unit not in _ALL:
        names = ", ".join(repr(u) for u in _ALL)
        raise DomainError(f"unit must be one of {names} (got {unit!r})", parameter="unit",
                          value=unit, valid=names)
    return _ALL[unit]


def unit_kind(unit: str) -> str:
    """The kind of a unit: ``"speed"``, ``"length"`` or ``"mass"``.

    Parameters
    ----------
    unit : str
        One of ``"m/s"``, ``"km/h"``, ``"mph"``, ``"m"``, ``"ft"``, ``"kg"``, ``"lb"``.

    Returns
    -------
    str

    Raises
    ------
    DomainError
        For a unit name not listed (``.parameter`` is ``"unit"``); names are exact: ``"kmh"``
        or ``"KM/H"`` is an error, never a guess.

    Examples
    --------
    >>> from pedthrow.units import unit_kind
    >>> unit_kind("mph"), unit_kind("ft")
    ('speed', 'length')
    """
    _factor(unit)
    return _KIND[unit]


@_fill
def to_si(value, unit: str):
    """A value in ``unit`` expressed in the core's SI unit of its kind: m/s, m or kg.

    Parameters
    ----------
    value : array_like of float
        The value(s) in ``unit``.
        NaN and infinities pass through unchanged: a conversion checks no domain.
    {unit}

    Returns
    -------
    float or ndarray
        The value(s) in m/s, m or kg (a float for scalar input).

    {raises_conversion}

    See Also
    --------
    from_si, convert

    Notes
    -----
    The factors are exact by definition: 1 km/h = 1/3.6 m/s, 1 mph = 0.44704 m/s,
    1 ft = 0.3048 m, 1 lb = 0.45359237 kg.

    Examples
    --------
    >>> from pedthrow import to_si
    >>> to_si(50.0, "km/h")
    13.88888888888889
    >>> to_si([10.0, 20.0], "ft").tolist()
    [3.048, 6.096]
    """
    return _convert(value, _factor(unit), unit, "the core's SI unit", divide=False)


@_fill
def from_si(value, unit: str):
    """A value in m/s, m or kg expressed in ``unit``.

    Parameters
    ----------
    value : array_like of float
        The value(s) in the SI unit of the kind of ``unit``.
        NaN and infinities pass through unchanged: a conversion checks no domain.
    {unit}

    Returns
    -------
    float or ndarray
        The value(s) in ``unit``.

    {raises_conversion}

    See Also
    --------
    to_si, convert

    Examples
    --------
    >>> from pedthrow import from_si, vehicle_speed
    >>> round(from_si(vehicle_speed(18.78), "km/h"), 1)
    55.6
    """
    return _convert(value, _factor(unit), "SI", unit, divide=True)


_TINY = float(np.finfo(float).tiny)


def _convert(value, factor: float, source: str, target: str, *, divide: bool):
    """``value`` times (or divided by) ``factor``, refused where the product leaves the range
    of floating point: a finite value that would become infinite, or a nonzero normal one
    that would become 0 or lose digits as a subnormal."""
    x = as_real("value", value)
    with np.errstate(all="ignore"):
        out = x / factor if divide else x * factor
        lost = np.isfinite(x) & (
            np.isinf(out)
            | ((x != 0) & (out == 0))
            | ((np.abs(x) >= _TINY) & (out != 0) & (np.abs(out) < _TINY))
        )
    if lost.any():
        bad = float(x[lost].flat[0]) if x.ndim else float(x)
        size = "large" if abs(bad) > 1 else "small"
        becomes = "infinite" if size == "large" else "0 or lose digits"
        raise DomainError(
            f"value {bad!r} ({source}) is too {size} for floating-point arithmetic in "
            f"{target}: its conversion would be {becomes}",
            parameter="value", value=bad,
            valid=f"a value whose conversion to {target} is a floating-point number",
        )
    return float(out) if out.ndim == 0 else out


def convert(value, from_unit: str, to_unit: str):
    """Convert between two units of the same kind.

    Parameters
    ----------
    value : array_like of float
        The value(s) in ``from_unit``.
        NaN and infinities pass through unchanged: a conversion checks no domain.
    from_unit, to_unit : str
        Units of the same kind: ``"m/s"``, ``"km/h"``, ``"mph"``; ``"m"``, ``"ft"``; or
        ``"kg"``, ``"lb"``.

    Returns
    -------
    float or ndarray
        The value(s) in ``to_unit``.

    Raises
    ------
    DomainError
        For a unit name not listed, or units of different kinds (``.parameter`` is
        ``"to_unit"``); for a value whose conversion is beyond floating point, as for
        :func:`to_si` (``.parameter`` is ``"value"``).

    Examples
    --------
    >>> from pedthrow import convert
    >>> convert(30.0, "mph", "km/h")
    48.28032
    """
    if unit_kind(from_unit) != unit_kind(to_unit):
        raise DomainError(
            f"cannot convert {unit_kind(from_unit)} ({from_unit!r}) to "
            f"{unit_kind(to_unit)} ({to_unit!r})",
            parameter="to_unit", related=("from_unit",), value=to_unit,
            valid=f"a {unit_kind(from_unit)} unit",
        )
    return from_si(to_si(value, from_unit), to_unit)


def _speed_and_length_units(speed_unit: str, length_unit: str) -> None:
    """Refuse a ``speed_unit`` that is no speed unit or a ``length_unit`` that is no length
    unit (``.parameter`` names the argument)."""
    for name, unit, kind in (("speed_unit", speed_unit, "speed"),
                             ("length_unit", length_unit, "length")):
        if not isinstance(unit, str) or _KIND.get(unit) != kind:
            names = ", ".join(repr(u) for u, k in _KIND.items() if k == kind)
            raise DomainError(f"{name} must be one of {names} (got {unit!r})", parameter=name,
                              value=unit, valid=names)


@_fill
def reconstruction_a_from_si(value, speed_unit: str, length_unit: str):
    r"""Eq 17's coefficient A from m/s per sqrt(m) to ``speed_unit`` per sqrt(``length_unit``).

    The reconstruction form :math:`v_{c0} = A \sqrt{s_p - B}` (Eq 17, with A of Eq 18) gives a
    speed from the square root of a length, so A carries the unit speed / sqrt(length):

    .. math:: A_{user} = A_{SI} \, \frac{\sqrt{L}}{S}

    with S the speed unit in m/s and L the length unit in m (e.g. km/h per sqrt(ft):
    S = 1/3.6, L = 0.3048). The layers above the core (the add-in's RECON_A and the fit
    summaries, the calculator's fit and report) show A this way.

    Parameters
    ----------
    value : array_like of float
        A in m/s per sqrt(m). NaN and infinities pass through unchanged.
    {speed_and_length_units}

    Returns
    -------
    float or ndarray
        A in ``speed_unit`` per sqrt(``length_unit``) (a float for scalar input).

    {raises_per_length}

    See Also
    --------
    from_si, pedthrow.reconstruction_coefficients

    References
    ----------
    .. [1] R. M. Brach and I. Han, "Throw Model for Frontal Pedestrian Collisions", SAE
       Technical Paper 2001-01-0898, 2001, Eqs 17-18. https://doi.org/10.4271/2001-01-0898

    Examples
    --------
    >>> from pedthrow.units import reconstruction_a_from_si
    >>> reconstruction_a_from_si(3.912, "m/s", "m")
    3.912
    >>> round(reconstruction_a_from_si(3.912, "mph", "ft"), 4)    # mph per sqrt(ft)
    4.8312
    """
    _speed_and_length_units(speed_unit, length_unit)
    per_root_length = float(np.sqrt(LENGTH_UNITS[length_unit]))
    speed = from_si(value, speed_unit)
    return speed * per_root_length


@_fill
def speed_per_length_from_si(value, speed_unit: str, length_unit: str):
    r"""A speed per length, such as dv_c0/ds_p, from m/s per m to ``speed_unit`` per
    ``length_unit``.

    The conditioning of the inverse, :math:`dv_{c0}/ds_p` (the speed change per unit of
    throw, :func:`pedthrow.speed_conditioning`), and the sensitivity of a speed to a length
    carry the unit speed / length:

    .. math:: q_{user} = q_{SI} \, \frac{L}{S}

    with S the speed unit in m/s and L the length unit in m (e.g. km/h per ft: S = 1/3.6,
    L = 0.3048, so 1 (m/s)/m is 1.09728 (km/h)/ft). The layers above the core (the add-in's
    THROW_DETAILS and SPEED_CONDITIONING, the calculator's ``speed`` and report) show it
    this way.

    Parameters
    ----------
    value : array_like of float
        The quantity in m/s per m, [1/s]. NaN and infinities pass through unchanged.
    {speed_and_length_units}

    Returns
    -------
    float or ndarray
        The quantity in ``speed_unit`` per ``length_unit`` (a float for scalar input).

    {raises_per_length}

    See Also
    --------
    from_si, reconstruction_a_from_si, pedthrow.speed_conditioning

    Examples
    --------
    >>> from pedthrow.units import speed_per_length_from_si
    >>> speed_per_length_from_si(0.445, "m/s", "m")
    0.445
    >>> round(speed_per_length_from_si(1.0, "mph", "ft"), 6)     # mph per ft
    0.681818
    """
    _speed_and_length_units(speed_unit, length_unit)
    return from_si(value, speed_unit) * LENGTH_UNITS[length_unit]
