"""Models of x_L, the pedestrian's travel between primary and secondary impact (Fig 3).

The paper (section "Modeling of x_L") uses a *bilinear* function of the initial vehicle speed
v_c0 with x1 = 0.5 m, x2 = 1.5 m, v1 = 5 m/s and v2 = 20 m/s for wrap collisions, and
x_L = 0 for forward projection. Fig 3 itself is missing from the text pedthrow was built
from; the reading implemented here is the one that fits the four numbers (docs/model.md,
'x_L: the reading of Fig 3')::

    x_L = x1                                   v_c0 <= v1
    x_L = x1 + (x2 - x1) (v_c0 - v1)/(v2 - v1)  v1 < v_c0 < v2
    x_L = x2                                   v_c0 >= v2

It is *not* confirmed from the figure, which is why the four numbers are parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._docstrings import fill
from .domain import DomainError, FormError

__all__ = ["BilinearXL", "BILINEAR_WRAP"]


@dataclass(frozen=True)
@fill
class BilinearXL:
    r"""Speed-dependent x_L of Fig 3: x1, a linear ramp from (v1, x1) to (v2, x2), then x2.

    Pass an instance as ``x_L=`` to any function of the model; calling it gives x_L at a
    speed.
    The defaults are the paper's four numbers for wrap collisions (:data:`BILINEAR_WRAP`).

    Parameters
    ----------
    x1 : float, default 0.5
        x_L at and below ``v1``, [m]; finite and >= 0.
    x2 : float, default 1.5
        x_L at and above ``v2``, [m]; finite and >= ``x1`` (x_L must not decrease with speed,
        or one throw could fit several speeds).
    v1 : float, default 5.0
        Vehicle speed where the ramp starts, [m/s]; finite and >= 0.
    v2 : float, default 20.0
        Vehicle speed where the ramp ends, [m/s]; finite and > ``v1``.

    Raises
    ------
    DomainError
        For a value outside those ranges, or a ramp whose slope (x2 - x1)/(v2 - v1) is
        beyond floating point (infinite, or nonzero below 2.2e-308; ``.parameter`` is
        ``"x_L"``); its subclass
        :class:`~pedthrow.domain.FormError` for a value that is not a real number.

    See Also
    --------
    throw_distance, vehicle_speed : take it as ``x_L``.

    Notes
    -----
    .. math::

        x_L(v_{c0}) = x_1 + \frac{x_2 - x_1}{v_2 - v_1}
                      \left(\min(\max(v_{c0}, v_1), v_2) - v_1\right)

    The reading of the missing Fig 3 is not confirmed (docs/model.md, 'x_L: the reading of
    Fig 3'); the paper calls the function arbitrary "to some extent" and in need of experimental
    verification.

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import BilinearXL
    >>> xl = BilinearXL()
    >>> float(xl(5.0)), float(xl(12.5)), float(xl(30.0))
    (0.5, 1.0, 1.5)
    >>> xl(12.5) == BilinearXL(x1=0.5, x2=1.5, v1=5.0, v2=20.0)(12.5)
    True
    """

    x1: float = 0.5
    x2: float = 1.5
    v1: float = 5.0
    v2: float = 20.0

    def __post_init__(self) -> None:
        for name in ("x1", "x2", "v1", "v2"):
            value = getattr(self, name)
            if isinstance(value, (bool, np.bool_)) or not isinstance(
                value, (int, float, np.integer, np.floating)
            ):
                raise FormError(f"BilinearXL.{name} must be a real number (got {value!r})",
                                parameter="x_L", value=value, valid="a real number")
            if not (np.isfinite(value) and value >= 0):
                raise DomainError(f"BilinearXL.{name} must be finite and >= 0 (got {value!r})",
                                  parameter="x_L", value=value, valid=f"{name} >= 0")
            object.__setattr__(self, name, float(value))
        if not self.v2 > self.v1:
            raise DomainError(
                f"BilinearXL needs v2 > v1 (got v1 = {self.v1!r} m/s, v2 = {self.v2!r} m/s)",
                parameter="x_L", valid="v2 > v1",
            )
        if not self.x2 >= self.x1:
            # A decreasing x_L can make the throw decrease with speed: one throw would then
            # fit several speeds, and the inverse could not say which.
            raise DomainError(
                f"BilinearXL needs x2 >= x1, x_L not decreasing with speed (got x1 = "
                f"{self.x1!r} m, x2 = {self.x2!r} m): a decreasing x_L lets one throw fit "
                "several speeds",
                parameter="x_L", valid="x2 >= x1",
            )
        with np.errstate(all="ignore"):
            top = self.x1 + self.slope * (self.v2 - self.v1)
        if not (np.isfinite(self.slope) and np.isfinite(top)):
            # e.g. x2 - x1 = 1e300 m over v2 - v1 = 1e-16 m/s: the ramp's slope overflows
            raise DomainError(
                f"BilinearXL's ramp is too steep for floating-point arithmetic: (x2 - x1)/(v2 - "
                f"v1) = ({self.x2!r} - {self.x1!r})/({self.v2!r} - {self.v1!r}) m/(m/s) is "
                "beyond 1.8e308",
                parameter="x_L", valid="(x2 - x1)/(v2 - v1) a finite slope",
            )
        if 0 < self.slope < np.finfo(float).tiny:
            # a subnormal slope has lost its digits: x_L would not reach x2 at v2
            raise DomainError(
                f"BilinearXL's ramp is too shallow for floating-point arithmetic: (x2 - x1)/"
                f"(v2 - v1) = {self.slope!r} m/(m/s) is below 2.2e-308 (give x2 = x1 for a "
                "constant x_L)",
                parameter="x_L", valid="(x2 - x1)/(v2 - v1) = 0 or at least 2.2e-308",
            )

    @property
    def slope(self) -> float:
        """Slope of the ramp, dx_L/dv_c0 between v1 and v2, [s].

        Examples
        --------
        >>> from pedthrow import BilinearXL
        >>> round(BilinearXL().slope, 6)          # 1 m over 15 m/s
        0.066667
        """
        return (self.x2 - self.x1) / (self.v2 - self.v1)

    def __call__(self, v_c0, out=None):
        """x_L at vehicle impact speed ``v_c0`` [m/s] (float or array_like), in [m].
        ``out``: an array to write the result into (the same arithmetic, no temporaries)."""
        if isinstance(v_c0, float) and out is None:
            return self.x1 + self.slope * (min(max(v_c0, self.v1), self.v2) - self.v1)
        if out is None:
            v = np.asarray(v_c0, dtype=float)
            return self.x1 + self.slope * (np.clip(v, self.v1, self.v2) - self.v1)
        np.clip(v_c0, self.v1, self.v2, out=out)
        out -= self.v1
        out *= self.slope
        out += self.x1
        return out

    def derivative(self, v_c0, out=None):
        """Derivative dx_L/dv_c0 at ``v_c0`` [m/s], [s] (written into ``out`` when given).

        The ramp's slope strictly inside (v1, v2), 0 outside (at the two corners the one-sided
        slopes differ; 0 is returned there).

        Examples
        --------
        >>> from pedthrow import BilinearXL
        >>> BilinearXL().derivative([3.0, 10.0, 25.0]).round(4).tolist()
        [0.0, 0.0667, 0.0]
        """
        if isinstance(v_c0, float) and out is None:
            return self.slope if self.v1 < v_c0 < self.v2 else 0.0
        v = np.asarray(v_c0, dtype=float)
        if out is None:
            return np.where((v > self.v1) & (v < self.v2), self.slope, 0.0)
        return np.multiply((v > self.v1) & (v < self.v2), self.slope, out=out)


BILINEAR_WRAP = BilinearXL()
"""The paper's wrap-collision x_L (Fig 3, as read): x1 = 0.5 m, x2 = 1.5 m, v1 = 5 m/s,
v2 = 20 m/s. The wrap preset's ``x_L``."""
