"""Domain checks shared by every public function.

Each public function of the core takes ``errors=`` with one of

``"raise"`` (default)
    a :class:`ValueError` naming the first offending parameter, its valid range and the
    value it got;
``"nan"``
    invalid elements of the (broadcast) result become NaN, valid ones are computed;
``"report"``
    a :class:`Report` ``(value, reason)``: ``value`` as for ``"nan"``, ``reason`` an array of
    str of the same shape, ``""`` where the element is valid and the first failed check
    otherwise. The Excel layer uses this to show one bad cell without losing a column.

The checks are cheap reductions while everything is valid; per-element reasons are built
only when something fails.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

__all__ = ["Report", "ERRORS_MODES"]

ERRORS_MODES = ("raise", "nan", "report")


class Report(NamedTuple):
    """Result of a call made with ``errors="report"``."""

    value: Any
    """The result, NaN where the input was invalid (a tuple of such arrays for components)."""
    reason: np.ndarray
    """Array of str, ``""`` where valid, else why the element is outside the model's domain."""


def check_errors_mode(errors: str) -> None:
    if errors not in ERRORS_MODES:
        raise ValueError(f"errors must be one of {ERRORS_MODES!r}, got {errors!r}")


class Checks:
    """Collects per-element verdicts for one call.

    ``bad(mask, message)`` records where a condition fails. ``message`` is complete and says
    the parameter name and its valid range; the offending value is appended when raising.
    """

    def __init__(self, errors: str = "raise"):
        check_errors_mode(errors)
        self.errors = errors
        self._failures: list[tuple[np.ndarray, str, np.ndarray | None]] = []

    def require(
        self,
        name: str,
        value: Any,
        predicate: Callable[[np.ndarray], np.ndarray],
        valid: str,
    ) -> None:
        """Record the elements of ``value`` for which ``predicate`` is false.

        NaN fails every predicate built from comparisons, so "finite" needs no separate check
        beyond ``np.isfinite`` for inf.
        """
        arr = np.asarray(value, dtype=float)
        with np.errstate(invalid="ignore"):
            ok = predicate(arr)
        if ok.all():
            return
        self._record(~np.asarray(ok), f"{name} must be {valid}", arr)

    def fail_where(self, mask: np.ndarray, message: str, value: Any = None) -> None:
        mask = np.asarray(mask, dtype=bool)
        if mask.any():
            self._record(mask, message, None if value is None else np.asarray(value, float))

    def _record(self, mask: np.ndarray, message: str, value: np.ndarray | None) -> None:
        if self.errors == "raise":
            got = ""
            if value is not None:
                shape = np.broadcast_shapes(mask.shape, value.shape)
                first = np.broadcast_to(value, shape)[np.broadcast_to(mask, shape)]
                if first.size:
                    got = f" (got {first.flat[0]:.6g}"
                    more = first.size - 1
                    got += f" and {more} more invalid elements)" if more else ")"
            raise ValueError(message + got)
        self._failures.append((mask, message, value))

    @property
    def ok(self) -> bool:
        return not self._failures

    def invalid_mask(self, shape: tuple[int, ...]) -> np.ndarray:
        mask = np.zeros(shape, dtype=bool)
        for m, _, _ in self._failures:
            mask |= np.broadcast_to(m, shape)
        return mask

    def reasons(self, shape: tuple[int, ...]) -> np.ndarray:
        reason = np.full(shape, "", dtype=object)
        # The first failure recorded wins: iterate in reverse so earlier ones overwrite.
        for m, msg, _ in reversed(self._failures):
            reason[np.broadcast_to(m, shape)] = msg
        return reason.astype(str) if reason.size else reason

    def finish(self, value: Any, shape: tuple[int, ...]) -> Any:
        """Apply NaN to the invalid elements of ``value`` (array or tuple of arrays) and wrap
        it as the ``errors`` mode asks."""
        if self._failures:
            mask = self.invalid_mask(shape)
            value = _mask_nan(value, mask)
        if self.errors == "report":
            return Report(value, self.reasons(shape))
        return value


def _mask_nan(value: Any, mask: np.ndarray) -> Any:
    if isinstance(value, tuple) and not hasattr(value, "_fields"):
        return tuple(_mask_nan(v, mask) for v in value)
    if hasattr(value, "_replace_all"):
        return value._replace_all(lambda a: _mask_nan(a, mask))
    arr = np.array(value, dtype=float, copy=True)
    if arr.shape != mask.shape:
        arr = np.broadcast_to(arr, mask.shape).copy()
    arr[mask] = np.nan
    return arr


def finite(x: np.ndarray) -> np.ndarray:
    return np.isfinite(x)


def finite_nonneg(x: np.ndarray) -> np.ndarray:
    return np.isfinite(x) & (x >= 0)


def speed_range_ok(x: np.ndarray) -> np.ndarray:
    """0 <= x <= V_MAX (150 m/s), finite."""
    return np.isfinite(x) & (x >= 0) & (x <= 150.0)


def speed_positive_ok(x: np.ndarray) -> np.ndarray:
    """0 < x <= V_MAX (150 m/s), finite."""
    return np.isfinite(x) & (x > 0) & (x <= 150.0)


SPEED_VALID = "a finite speed >= 0 and <= 150 m/s"


def finite_pos(x: np.ndarray) -> np.ndarray:
    return np.isfinite(x) & (x > 0)


def open_angle(x: np.ndarray) -> np.ndarray:
    return np.isfinite(x) & (np.abs(x) < 90)


def scalar_or_array(x: np.ndarray) -> Any:
    """Return a Python float (bool for a mask) for 0-d results, the array otherwise."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        return bool(x) if x.dtype == bool else float(x)
    return x


def finish_elementwise(checks: Checks, value: Any, shape: tuple[int, ...] | None = None) -> Any:
    """``checks.finish`` for an elementwise result (broadcast to ``shape`` when given), 0-d
    results as Python floats."""
    value = np.asarray(value, float)
    if shape is not None:
        value = np.broadcast_to(value, shape)
    out = checks.finish(value, value.shape)
    if isinstance(out, tuple):
        return type(out)(scalar_or_array(np.asarray(out[0])), out[1])
    return scalar_or_array(np.asarray(out))
