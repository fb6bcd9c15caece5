"""The generic UDF engine: Excel arguments -> one core call per parameter set -> Excel values.

A UDF is a :class:`Udf`: its Excel arguments (:class:`Param`), the core function it calls
and what it returns. :meth:`Udf.evaluate` reads and broadcasts the arguments
(:mod:`pedthrow_xl._cells`), converts them to SI through :mod:`pedthrow.units`, calls the
core with ``errors="report"`` once for every distinct combination of text arguments and
empty cells (once in the common case: a column of measurements with parameters in single
cells), and converts the result back. Out-of-domain cells become ``#NUM!``, wrong types
``#VALUE!``, cells beyond a shorter range ``#N/A``; every error keeps its reason.

Two variants share these steps: :class:`CaseUdf` calls the core once per cell with one case
(numbers or distributions, for a Monte Carlo range), and :class:`DataUdf` reads whole ranges
as one data set (for a fit) and returns one row.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from pedthrow.units import UNIT_SYSTEMS, from_si, to_si

from ._cells import (
    Cells,
    ExcelError,
    broadcast,
    is_range,
    num_error,
    read_argument,
    value_error,
)

__all__ = ["Param", "Udf", "CaseUdf", "DataUdf", "DataResult", "Result", "UNIT_CHOICES",
           "single_output"]

UNIT_CHOICES = {name.lower(): name for name in UNIT_SYSTEMS}
"""Accepted spellings of ``units`` (case and surrounding blanks do not matter)."""

_DEFAULT_UNITS = "m/s"
_SI = UNIT_SYSTEMS[_DEFAULT_UNITS]
_TOO_LARGE = num_error(
    "the result is beyond the range of floating-point numbers (an input is too large)"
)


def single_output(value) -> tuple:
    """``pick`` of a function with one output: the core's value itself."""
    return (value,)


@dataclass(frozen=True)
class Param:
    """One Excel argument of a UDF.

    ``core`` is the keyword of the core function it feeds (None for ``units``), ``unit`` its
    kind (``"speed"``, ``"length"``, ``"mass"`` or None for angles and ratios), ``choices``
    the accepted spellings of a text argument, ``default`` an SI value for an empty cell
    where the core function has no default of its own; ``spread`` marks an argument whose
    cells may also hold distribution text (``"N(0.8, 0.2)"``, :class:`CaseUdf` only).
    """

    name: str
    doc: str
    core: str | None
    unit: str | None = None
    required: bool = False
    choices: Mapping[str, str] | None = None
    default: float | None = None
    spread: bool = False


@dataclass
class Result:
    """Evaluated cells: ``values[i][j]`` output j of cell i in the cell's units,
    ``errors[i]`` None or the cell's :class:`ExcelError`. ``shape`` is the output's shape,
    None for a single value; a single cell (shape None or (1, 1)) holds plain lists, a range
    numpy arrays."""

    shape: tuple[int, int] | None
    values: np.ndarray | list
    errors: np.ndarray | list


@dataclass(frozen=True)
class Udf:
    """A UDF: its arguments, the core function and the kinds of its outputs.

    ``pick`` takes the core's value (before unit conversion) to a tuple of outputs, one per
    entry of ``outputs`` (``"speed"``, ``"length"``, ``"time"``, ``"none"``, ``"bool"``,
    ``"recon_a"`` for Eq 18's A in speed/sqrt(length)).
    """

    name: str
    params: tuple[Param, ...]
    core: Callable
    outputs: tuple[str, ...]
    pick: Callable = single_output
    excel_name_of: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        names = {p.core: p.name for p in self.params if p.core}
        object.__setattr__(self, "excel_name_of", names)

    # -- evaluation --------------------------------------------------------------------
    def evaluate(self, args) -> Result:
        cells = [read_argument(a, p.name, p.choices, spread=p.spread)
                 for a, p in zip(args, self.params, strict=True)]
        shape, cells = broadcast(cells)
        if shape is None:
            result = self._evaluate_single(cells)
            if any(map(is_range, args)):  # 1x1 ranges in: a 1x1 range out
                result.shape = (1, 1)
            return result
        n = shape[0] * shape[1]
        flat = [_flatten(c, n) for c in cells]
        errors = np.full(n, None, dtype=object)
        for p, c in zip(self.params, flat, strict=True):
            _merge_errors(errors, c.error)
            if p.required and c.empty is not False:
                where = np.broadcast_to(np.asarray(c.empty), (n,)) & _usable(errors)
                errors[where] = self._missing(p)
        values = np.full((n, len(self.outputs)), np.nan)
        usable = _usable(errors)
        if usable.any():
            codes = self._group_codes(flat)
            if codes is None:
                groups = [slice(None) if usable.all() else np.flatnonzero(usable)]
            else:
                groups = [np.flatnonzero(usable & (codes == code))
                          for code in np.unique(codes[usable])]
            for index in groups:
                self._run_group(flat, values, errors, index, n)
        return Result(shape, values, errors)

    def _evaluate_single(self, cells: list[Cells]) -> Result:
        """Every argument a single value: the same steps without per-cell arrays."""
        error = next((c.error for c in cells if c.error is not None), None)
        if error is None:
            error = next((self._missing(p) for p, c in zip(self.params, cells, strict=True)
                          if p.required and c.empty), None)
        row = [math.nan] * len(self.outputs)
        if error is None:
            kwargs, units = self._core_arguments(cells, 0, None)
            try:
                columns, reason = self._call_core(kwargs, units)
            except ValueError as exc:
                error = num_error(self._explain(str(exc), units))
            else:
                row = [column.item() for column in columns]
                reason = str(reason.item() if hasattr(reason, "item") else reason)
                if reason:
                    error = num_error(self._explain(reason, units))
                elif not all(map(math.isfinite, row)):
                    error = _TOO_LARGE
        return Result(None, [row], [error])

    def _missing(self, p: Param) -> ExcelError:
        return value_error(f"{p.name}: the cell is empty (a number is required)")

    def _group_codes(self, flat: list[Cells]):
        """An integer per cell that differs wherever the core call must differ (another text
        value, or an empty cell where another cell of the range has a number); None when
        every cell can go to one call."""
        codes = None
        for p, c in zip(self.params, flat, strict=True):
            if c.single:
                continue
            if p.choices is not None:
                _, component = np.unique(c.value.astype(str), return_inverse=True)
            elif c.empty is not False:
                component = c.empty.astype(np.int64)
            else:
                continue
            width = int(component.max()) + 1
            if codes is None:
                codes = component
            else:  # renumbered so that many text ranges cannot overflow the codes
                codes = np.unique(codes * width + component, return_inverse=True)[1]
        return codes

    def _core_arguments(self, cells: list[Cells], first: int, index):
        """The core's keyword arguments in SI for the cells ``index`` (all sharing the text
        values and empty cells of cell ``first``), and the units they were given in."""
        units = _DEFAULT_UNITS
        for p, c in zip(self.params, cells, strict=True):
            if p.core is None:  # the units argument: one text per core call
                units = (c.value if c.single else c.value[first]) or _DEFAULT_UNITS
        system = UNIT_SYSTEMS[units]
        kwargs = {}
        for p, c in zip(self.params, cells, strict=True):
            empty = c.empty if isinstance(c.empty, bool) else bool(c.empty[first])
            if p.core is None or (empty and p.default is None):
                continue  # an empty cell: the core's own default
            if empty:
                kwargs[p.core] = p.default
            elif p.choices is not None:
                kwargs[p.core] = c.value if c.single else c.value[first]
            else:
                number = c.value if c.single else c.value[index]
                kwargs[p.core] = number if p.unit is None else to_si(number, system[p.unit])
        return kwargs, units

    def _call_core(self, kwargs: dict, units: str):
        """(output columns converted to ``units``, reasons) of one core call."""
        with np.errstate(all="ignore"):
            value, reason = self.core(**kwargs, errors="report")
            system = UNIT_SYSTEMS[units]
            columns = [_from_si(np.asarray(column, dtype=float), kind, system)
                       for kind, column in zip(self.outputs, self.pick(value), strict=True)]
        return columns, reason

    def _run_group(self, flat, values, errors, index, n):
        first = 0 if isinstance(index, slice) else index[0]
        kwargs, units = self._core_arguments(flat, first, index)
        try:
            columns, reason = self._call_core(kwargs, units)
        except ValueError as exc:
            cells = range(n)[index] if isinstance(index, slice) else index
            if len(cells) > 1:  # a whole-call refusal: find the cells it belongs to
                for i in cells:
                    self._run_group(flat, values, errors, np.array([i]), n)
                return
            errors[cells[0]] = num_error(self._explain(str(exc), units))
            return
        size = n if isinstance(index, slice) else len(index)
        for j, column in enumerate(columns):
            values[index, j] = np.broadcast_to(column, (size,))
        reason = np.broadcast_to(np.asarray(reason, dtype=str), (size,))
        bad = reason != ""
        finite = np.isfinite(values[index]).all(axis=1)
        if bad.any() or not finite.all():
            positions = np.arange(n)[index]
            for i, why in zip(positions[bad], reason[bad], strict=True):
                errors[i] = num_error(self._explain(why, units))
            for i in positions[~finite & ~bad]:
                errors[i] = _TOO_LARGE

    def _explain(self, reason: str, units: str) -> str:
        """The core's reason with the Excel argument name in front of the core's symbol."""
        symbol, _, rest = reason.partition(" ")
        excel = self.excel_name_of.get(symbol)
        if excel is not None and excel != symbol:
            reason = f"{excel} ({symbol}) {rest}"
        if units != _DEFAULT_UNITS:
            reason += " [the model's limits are stated in m/s, m, kg]"
        return reason

    # -- presentation ------------------------------------------------------------------
    def to_excel(self, result: Result):
        """Float / 2-D list of floats, booleans and Excel errors, as Excel receives it: one
        cell per input cell for a single output, one row per input cell (row-major) for
        several."""
        if isinstance(result.values, list):  # a single cell
            error = result.errors[0]
            row = [bool(x) if kind == "bool" else x
                   for x, kind in zip(result.values[0], self.outputs, strict=True)]
            if error is not None:
                row = [error] * len(row)
            if len(row) > 1:
                return [row]
            return row[0] if result.shape is None else [row]
        errors = np.asarray(result.errors, dtype=object)
        bad = ~_usable(errors)
        if len(self.outputs) == 1:
            column = result.values[:, 0]
            if bad.any():
                column = column.astype(object)
                column[bad] = errors[bad]
            return column.reshape(result.shape).tolist()
        columns = [(result.values[:, j] != 0).tolist() if kind == "bool"
                   else result.values[:, j].tolist() for j, kind in enumerate(self.outputs)]
        rows = list(map(list, zip(*columns, strict=True)))
        for i in np.flatnonzero(bad):
            rows[i] = [errors[i]] * len(self.outputs)
        return rows

    def to_reasons(self, result: Result):
        """The reason of each error cell, ``""`` where a cell is computed: one per input
        cell, in the layout of a single-output call."""
        reasons = np.array(["" if e is None else _fit(e.reason) for e in result.errors],
                           dtype=object)
        if isinstance(result.values, list):  # a single cell
            return reasons[0] if result.shape is None else [[reasons[0]]]
        if len(self.outputs) == 1:
            return reasons.reshape(result.shape).tolist()
        return reasons.reshape(-1, 1).tolist()


def _fit(text: str, limit: int = 255) -> str:
    """Classic xlwings UDFs cannot return text longer than 255 characters in an array
    (xlwings issue #456): shorten, visibly, rather than lose the cell."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _flatten(c: Cells, n: int) -> Cells:
    if c.single:
        return c
    value = c.value.reshape(n)
    empty = c.empty if c.empty is False else np.asarray(c.empty).reshape(n)
    error = None if c.error is None else np.asarray(c.error).reshape(n)
    return Cells((n, 1), value, empty, error)


def _usable(errors: np.ndarray) -> np.ndarray:
    return np.equal(errors, None).astype(bool, copy=False)


def _merge_errors(errors: np.ndarray, new) -> None:
    """Keep the first error of a cell (arguments in order), as Excel reports the first."""
    if new is None:
        return
    if isinstance(new, ExcelError):
        errors[_usable(errors)] = new
        return
    for i, e in enumerate(new):
        if e is not None and errors[i] is None:
            errors[i] = e


def _from_si(column: np.ndarray, kind: str, system: Mapping[str, str]) -> np.ndarray:
    if system is _SI:
        return column  # every factor is 1: dividing by it would change nothing
    if kind in ("speed", "length", "mass"):
        return np.asarray(from_si(column, system[kind]))
    if kind == "recon_a":  # v = A sqrt(s): A in speed per sqrt(length)
        return np.asarray(from_si(column * math.sqrt(to_si(1.0, system["length"])),
                                  system["speed"]))
    return column


def _case_si(value, unit: str | None, system: Mapping[str, str]):
    """One case's value in SI: a number converted, a distribution scaled (``dist.scaled``)."""
    if unit is None:
        return value if hasattr(value, "scaled") else float(value)
    factor = to_si(1.0, system[unit])
    return value.scaled(factor) if hasattr(value, "scaled") else to_si(value, system[unit])


@dataclass(frozen=True)
class CaseUdf(Udf):
    """A UDF whose core function takes one case at a time: every argument one number, text
    or distribution (arguments with ``spread``), never arrays. Arguments broadcast as for
    :class:`Udf`; each cell of the result is one core call, which raises ValueError for bad
    input (no ``errors="report"``)."""

    def _group_codes(self, flat):
        return None  # each cell is its own call anyway

    def _run_group(self, flat, values, errors, index, n):
        for i in (range(n)[index] if isinstance(index, slice) else index):
            Udf._run_group(self, flat, values, errors, np.array([i]), n)

    def _core_arguments(self, cells: list[Cells], first: int, index):
        units = _DEFAULT_UNITS
        for p, c in zip(self.params, cells, strict=True):
            if p.core is None:
                units = (c.value if c.single else c.value[first]) or _DEFAULT_UNITS
        system = UNIT_SYSTEMS[units]
        kwargs = {}
        for p, c in zip(self.params, cells, strict=True):
            empty = c.empty if isinstance(c.empty, bool) else bool(c.empty[first])
            if p.core is None or (empty and p.default is None):
                continue
            value = p.default if empty else (c.value if c.single else c.value[first])
            kwargs[p.core] = value if p.choices is not None or empty else _case_si(
                value, p.unit, system)
        return kwargs, units

    def _call_core(self, kwargs: dict, units: str):
        with np.errstate(all="ignore"):
            try:
                value = self.core(**kwargs)
            except ArithmeticError as exc:  # the core's float arithmetic on extreme input
                raise ValueError(f"the input is beyond what floating point can compute "
                                 f"({type(exc).__name__}: {exc})") from None
            system = UNIT_SYSTEMS[units]
            columns = [_from_si(np.asarray(column, dtype=float), kind, system)
                       for kind, column in zip(self.outputs, self.pick(value), strict=True)]
        return columns, ""


@dataclass
class DataResult:
    """A :class:`DataUdf`'s evaluation: ``error`` for the whole call, or ``row`` (values in
    the call's units and per-cell :class:`ExcelError`), ``kinds`` of its cells and ``value``
    the core's result."""

    error: ExcelError | None = None
    row: list = field(default_factory=list)
    kinds: list = field(default_factory=list)
    value: object = None


@dataclass(frozen=True)
class DataUdf:
    """A UDF over one data set: the first ``data`` arguments are ranges paired cell by cell
    (row-major), whose pairs of blank cells are dropped; the other arguments are single
    cells. One core call with the data as 1-D SI arrays; the result is one row, whose cells
    ``columns(value, units)`` lists as ``(label, number in SI, kind, reason if missing)``.
    A number that is NaN is the cell's ``#N/A`` with that reason. Any bad data cell, a
    half-blank pair or ranges of different sizes make the whole call an error."""

    name: str
    params: tuple[Param, ...]
    core: Callable
    columns: Callable
    data: int = 2

    def evaluate(self, args) -> DataResult:
        cells = [read_argument(a, p.name, p.choices)
                 for a, p in zip(args, self.params, strict=True)]
        for p, c in zip(self.params[self.data:], cells[self.data:], strict=True):
            if not c.single:
                return DataResult(value_error(f"{p.name}: one cell, not a range"))
        columns = []
        for c in cells[: self.data]:
            if c.single and c.error is not None:
                return DataResult(c.error)
            columns.append(_flatten(c, c.value.size) if not c.single else Cells(
                (1, 1), np.array([c.value], dtype=float), np.array([bool(c.empty)]), None))
        sizes = [c.value.size for c in columns]
        if len(set(sizes)) > 1:
            names = " and ".join(p.name for p in self.params[: self.data])
            return DataResult(value_error(
                f"{names} must be ranges of the same size, one pair per test (got "
                f"{' and '.join(map(str, sizes))} cells)"))
        n = sizes[0]
        empty = np.array([np.broadcast_to(np.asarray(c.empty), (n,)) for c in columns])
        for p, c in zip(self.params[: self.data], columns, strict=True):
            if c.error is not None:
                k = next(i for i, e in enumerate(c.error) if e is not None)
                e = c.error[k]
                return DataResult(ExcelError(e, f"{e.reason} (cell {k + 1} of {p.name})"))
        keep = ~empty.all(axis=0)
        if not keep.any():
            return DataResult(value_error(
                f"no test data: {' and '.join(p.name for p in self.params[: self.data])} "
                "are blank"))
        for p, blank in zip(self.params, empty, strict=False):
            if blank.all():
                return DataResult(value_error(f"{p.name}: the range is blank (data required)"))
        half = np.flatnonzero(empty.any(axis=0) & ~empty.all(axis=0))
        if half.size:
            k = int(half[0])
            blank = [p.name for p, e in zip(self.params, empty[:, k], strict=False) if e]
            return DataResult(value_error(
                f"cell {k + 1}: {' and '.join(blank)} is blank but its pair is not: give "
                "both or neither (blank pairs are dropped)"))
        single = [(p, c) for p, c in zip(self.params[self.data:], cells[self.data:],
                                         strict=True)]
        first_error = next((c.error for _, c in single if c.error is not None), None)
        if first_error is not None:
            return DataResult(first_error)
        units = next((c.value for p, c in single if p.core is None), "") or _DEFAULT_UNITS
        system = UNIT_SYSTEMS[units]
        kwargs = {}
        for p, c in zip(self.params[: self.data], columns, strict=True):
            kwargs[p.core] = to_si(np.asarray(c.value[keep], dtype=float), system[p.unit])
        for p, c in single:
            if p.core is None or c.empty:
                continue
            kwargs[p.core] = c.value if p.choices is not None else _case_si(
                c.value, p.unit, system)
        try:
            with np.errstate(all="ignore"):
                value = self.core(**kwargs)
        except ValueError as exc:
            return DataResult(num_error(self._explain(str(exc), units, np.flatnonzero(keep))))
        except ArithmeticError as exc:  # the core's float arithmetic on extreme data
            return DataResult(num_error(
                f"the data are beyond what floating point can fit ({type(exc).__name__}: "
                f"{exc}): check the units and the magnitudes of speeds and throws"))
        row, kinds = [], []
        for _label, number, kind, missing in self.columns(value, units):
            number = float(_from_si(np.asarray(number, dtype=float), kind, system))
            if not math.isfinite(number):
                row.append(ExcelError("#N/A", missing))
            else:
                row.append(bool(number) if kind == "bool" else number)
            kinds.append(kind)
        return DataResult(None, row, kinds, value)

    def _explain(self, reason: str, units: str, kept: np.ndarray) -> str:
        """The core's reason with its data index (of the data without blank pairs) turned
        into the cell's place in the range."""
        names = "|".join(re.escape(p.core) for p in self.params[: self.data])

        def cell(match):
            k = int(match.group(2))
            where = f"cell {kept[k] + 1}" if k < kept.size else f"value {k + 1}"
            return f"{self.excel_name(match.group(1))} {where}"

        reason = re.sub(rf"\b({names})\[(\d+)\]", cell, reason)
        if units != _DEFAULT_UNITS:
            reason += " [the core states data in m/s and m]"
        return reason

    def excel_name(self, core: str) -> str:
        return next((p.name for p in self.params if p.core == core), core)

    def to_excel(self, result: DataResult):
        """The whole call's error value, or one row (a 2-D list of one row)."""
        return result.error if result.error is not None else [list(result.row)]

    def to_reasons(self, result: DataResult):
        """The whole call's reason, or one reason per cell of the row (``""`` where a
        number)."""
        if result.error is not None:
            return _fit(result.error.reason)
        return [[_fit(cell.reason) if isinstance(cell, ExcelError) else ""
                 for cell in result.row]]
