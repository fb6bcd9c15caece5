"""The generic UDF engine: Excel arguments -> one core call per parameter set -> Excel values.

A UDF is a :class:`Udf`: its Excel arguments (:class:`Param`), the core function it calls
and what it returns. :meth:`Udf.evaluate` reads and broadcasts the arguments
(:mod:`pedthrow_xl._cells`), converts them to SI through :mod:`pedthrow.units`, calls the
core with ``errors="report"`` once for every distinct combination of text arguments and
empty cells (once in the common case: a column of measurements with parameters in single
cells), and converts the result back. Out-of-domain cells become ``#NUM!``, wrong types
``#VALUE!``, cells beyond a shorter range ``#N/A``; every error keeps its reason.

Three promises hold for every function, whatever Excel hands it:

* **No exception reaches a cell.** A refusal of the core becomes the cell's error with the
  core's reason; an arithmetic failure inside the core (``ZeroDivisionError`` and the like)
  is ``#NUM!`` for the cells it belongs to; anything else unexpected is ``#VALUE!`` saying
  so (:meth:`Engine.__call__`).
* **No number that is not one.** A NaN or infinity from the core is ``#NUM!`` with a reason,
  never a number in a cell.
* **A row does not depend on its neighbours.** The core is called on blocks of at most
  :data:`ROWS_PER_CORE_CALL` rows, below the sizes at which it switches to start tables and
  fused kernels whose last bits depend on the rest of the array; so each row of a range
  equals its single-cell call, bit for bit, whatever the other rows hold.

Whom an error blames is read from the core's error attributes (``parameter``, ``index`` of
a data element; :class:`pedthrow.DomainError`, :class:`pedthrow.Reason`), never from the
text of its message: the message is quoted whole behind the label of the Excel argument
it names.

Two variants share these steps: :class:`CaseUdf` calls the core once per cell with one case
(numbers or distributions, for a Monte Carlo range), and :class:`DataUdf` reads whole ranges
as one data set (for a fit) and returns one row.
"""


from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from pedthrow.domain import FormError
from pedthrow.units import (
    UNIT_SYSTEMS,
    from_si,
    reconstruction_a_from_si,
    speed_per_length_from_si,
    to_si,
)

from ._cells import (
    Cells,
    ExcelError,
    broadcast,
    is_range,
    num_error,
    read_argument,
    value_error,
)

__all__ = ["Engine", "Param", "Udf", "CaseUdf", "DataUdf", "DataResult", "Result",
           "UNIT_CHOICES", "ROWS_PER_CORE_CALL", "single_output", "refusal"]

UNIT_CHOICES = {name.lower(): name for name in UNIT_SYSTEMS}
"""Accepted spellings of ``units`` (case and surrounding blanks do not matter)."""

ROWS_PER_CORE_CALL = 2000
"""Most rows of a range given to one core call. The core evaluates large arrays by other
routes than small ones -- the inverse starts from an interpolation table from 2,048 throws
on, the forward model uses a fused kernel from 8,192 speeds on -- and both round a row's
last bits according to the rest of the array (the table spans the largest throw). Below
those sizes every element is computed as its single-cell call computes it, so a row's value
cannot depend on its neighbours. Cost: about 1.6 ms per 10,000 rows of VEHICLE_SPEED and
0.7 ms of THROW_DISTANCE (``benchmarks/bench_addin.py``)."""

_DEFAULT_UNITS = "m/s"
_SI = UNIT_SYSTEMS[_DEFAULT_UNITS]
_NOT_FINITE = num_error(
    "the result is not a finite number: an input is beyond what floating point can "
    "compute (check its magnitude and units)"
)
_UNITS_NOTE = {"cells": " [the model's limits are stated in m/s, m, kg]",
               "data": " [the core states data in m/s and m]"}


def single_output(value) -> tuple:
    """``pick`` of a function with one output: the core's value itself."""
    return (value,)


def _label(core: str, excel: str | None) -> str:
    """How a reason names an argument: the Excel name, with the core's symbol if it
    differs (``throw (s_p)``)."""
    return core if excel is None or excel == core else f"{excel} ({core})"


def _quote(message: str, parameter: str | None, label: str, index: int | None = None,
           where: str = "") -> str:
    """``message`` behind the ``label`` of the argument its error names (``parameter`` and,
    for a data element, ``index``). Where the message already opens with the core's name
    of it (``s_p must ...``, ``speeds[3] must ...``), that name is replaced by the label
    rather than repeated; the blame is the attribute either way."""
    if parameter is None:
        return message
    label += where
    for own in ((f"{parameter}[{index}]",) if index is not None else ()) + (parameter,):
        if message == own or message.startswith(own + " "):
            return label + message[len(own):]
    return f"{label}: {message}"


def refusal(exc: BaseException, explain: Callable[[BaseException], str]) -> ExcelError:
    """The Excel error of an exception raised by the core for some input: ``#VALUE!`` for
    a wrong form (``FormError``), ``#NUM!`` for any other refusal (``ValueError``: out of
    the domain) and for arithmetic that failed (``ZeroDivisionError``, ``OverflowError``:
    an input at the edge of floating point),
    ``#VALUE!`` for anything else (a failure of pedthrow, said as such)."""
    if isinstance(exc, ValueError):
        return ExcelError("#VALUE!" if isinstance(exc, FormError) else "#NUM!", explain(exc))
    if isinstance(exc, ArithmeticError):
        return num_error(f"the inputs are beyond what floating point can compute here "
                         f"({type(exc).__name__}: {exc})")
    return value_error(f"pedthrow failed on these inputs ({type(exc).__name__}: {exc}); "
                       "please report it with the inputs")


def _failure(name: str, exc: Exception) -> ExcelError:
    """The whole call's error when something outside the core's call failed."""
    return value_error(f"{name} failed on these arguments ({type(exc).__name__}: {exc}); "
                       "please report it with the inputs")


class Engine:
    """What every engine shares: its two entry points, which never raise.

    ``udf(*args)`` is the Excel value(s) of one call and ``udf.reasons(*args)`` the reason of
    each cell (``""`` where a number), both from the engine's ``evaluate(args)``,
    ``to_excel(result)`` and ``to_reasons(result)``; whatever goes wrong outside the core's
    call is the whole call's ``#VALUE!`` with its reason (:func:`_failure`)."""

    def __call__(self, *args):
        """The Excel value(s) of one call. Never raises: whatever goes wrong is a cell
        error with its reason."""
        try:
            return self.to_excel(self.evaluate(args))
        except Exception as exc:  # the layer's promise: an error value, never an exception
            return _failure(self.name, exc)

    def reasons(self, *args):
        """The reason of each cell of ``self(*args)`` (``""`` where a number)."""
        try:
            return self.to_reasons(self.evaluate(args))
        except Exception as exc:
            return _fit(_failure(self.name, exc).reason)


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
    numpy arrays. ``missing[i]``: the ``#N/A`` of cell i's optional outputs
    (:attr:`Udf.optional`) where the rest of its row is computed."""

    shape: tuple[int, int] | None
    values: np.ndarray | list
    errors: np.ndarray | list
    missing: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Udf(Engine):
    """A UDF: its arguments, the core function and the kinds of its outputs.

    ``pick`` takes the core's value (before unit conversion) to a tuple of outputs, one per
    entry of ``outputs`` (``"speed"``, ``"length"``, ``"time"``, ``"none"``, ``"bool"``,
    ``"recon_a"`` for Eq 18's A in speed/sqrt(length), ``"speed_per_length"`` for dv/ds).

    The last ``optional`` outputs may be missing alone: ``optional_reasons`` takes the core's
    value to a reason per element (``""`` where they are computed), and those cells are
    ``#N/A`` with that reason while the rest of the row keeps its numbers.

    Call it with the Excel arguments in the order of ``params`` (what the Excel function's
    ``def`` receives): ``udf(*args)`` is the Excel value, ``udf.reasons(*args)`` the reason
    of each cell (``PEDTHROW_REASON``).
    """

    name: str
    params: tuple[Param, ...]
    core: Callable
    outputs: tuple[str, ...]
    pick: Callable = single_output
    optional: int = 0
    optional_reasons: Callable | None = None
    excel_name_of: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        names = {p.core: p.name for p in self.params if p.core}
        object.__setattr__(self, "excel_name_of", names)

    # -- evaluation --------------------------------------------------------------------
    def evaluate(self, args) -> Result:
        args = tuple(args) + (None,) * (len(self.params) - len(args))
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
        missing = {}
        usable = _usable(errors)
        if usable.any():
            codes = self._group_codes(flat)
            if codes is None:
                groups = [np.arange(n) if usable.all() else np.flatnonzero(usable)]
            else:
                groups = [np.flatnonzero(usable & (codes == code))
                          for code in np.unique(codes[usable])]
            for group in groups:
                for start in range(0, group.size, ROWS_PER_CORE_CALL):
                    block = group[start:start + ROWS_PER_CORE_CALL]
                    if block[-1] - block[0] == block.size - 1:  # contiguous: a view
                        block = slice(int(block[0]), int(block[-1]) + 1)
                    self._run_block(flat, values, errors, block, n, missing)
        return Result(shape, values, errors, missing)

    def _evaluate_single(self, cells: list[Cells]) -> Result:
        """Every argument a single value: the same steps without per-cell arrays."""
        error = next((c.error for c in cells if c.error is not None), None)
        if error is None:
            error = next((self._missing(p) for p, c in zip(self.params, cells, strict=True)
                          if p.required and c.empty), None)
        row = [math.nan] * len(self.outputs)
        missing = {}
        if error is None:
            kwargs, units = self._core_arguments(cells, 0, None)
            try:
                columns, reason, optional = self._call_core(kwargs, units)
            except Exception as exc:
                error = refusal(exc, lambda e: self._explain(e, units))
            else:
                row = [column.item() for column in columns]
                reason = reason.item() if isinstance(reason, np.ndarray) else reason
                required = len(row) - self.optional
                if reason:
                    error = num_error(self._explain(reason, units))
                elif not all(map(math.isfinite, row[:required])):
                    error = _NOT_FINITE
                elif self.optional:
                    why = np.asarray(optional, dtype=object).item()
                    if why or not all(map(math.isfinite, row[required:])):
                        missing[0] = self._missing_cells(why, units)
        return Result(None, [row], [error], missing)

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
                kwargs[p.core] = self._si(p, c, first, index, system)
        return kwargs, units

    def _si(self, p: Param, c: Cells, first: int, index, system: Mapping[str, str]):
        """The numbers of argument ``p`` for the cells ``index``, in SI."""
        number = c.value if c.single else c.value[index]
        return number if p.unit is None else to_si(number, system[p.unit])

    def _call_core(self, kwargs: dict, units: str):
        """(output columns converted to ``units``, reasons, reasons of the optional outputs
        or None) of one core call."""
        with np.errstate(all="ignore"):
            value, reason = self.core(**kwargs, errors="report")
            system = UNIT_SYSTEMS[units]
            columns = [_from_si(np.asarray(column, dtype=float), kind, system)
                       for kind, column in zip(self.outputs, self.pick(value), strict=True)]
        optional = self.optional_reasons(value) if self.optional else None
        return columns, reason, optional

    def _missing_cells(self, why, units: str) -> ExcelError:
        """The ``#N/A`` of a row's optional outputs, with their reason."""
        if not why:
            return ExcelError("#N/A", _NOT_FINITE.reason)
        return ExcelError("#N/A", self._explain(why, units))

    def _run_block(self, flat, values, errors, block, n, missing):
        """One core call for the cells ``block`` (a slice or index array of at most
        ROWS_PER_CORE_CALL cells sharing their text values and empty cells); ``missing``
        receives the ``#N/A`` of optional outputs by cell."""
        positions = np.arange(n)[block] if isinstance(block, slice) else block
        kwargs, units = self._core_arguments(flat, int(positions[0]), block)
        try:
            columns, reason, optional = self._call_core(kwargs, units)
        except Exception as exc:
            if positions.size > 1:  # a whole-call refusal: find the cells it belongs to
                for i in positions:
                    self._run_block(flat, values, errors, np.array([i]), n, missing)
                return
            errors[positions[0]] = refusal(exc, lambda e: self._explain(e, units))
            return
        size = positions.size
        for j, column in enumerate(columns):
            values[block, j] = np.broadcast_to(column, (size,))
        reason = np.broadcast_to(np.asarray(reason, dtype=object), (size,))
        bad = reason != ""
        required = len(self.outputs) - self.optional
        finite = np.isfinite(values[block][:, :required]).all(axis=1)
        if bad.any() or not finite.all():
            for i, why in zip(positions[bad], reason[bad], strict=True):
                errors[i] = num_error(self._explain(why, units))
            for i in positions[~finite & ~bad]:
                errors[i] = _NOT_FINITE
        if self.optional:
            why = np.broadcast_to(np.asarray(optional, dtype=object), (size,))
            open_ = ((why != "") | ~np.isfinite(values[block][:, required:]).all(axis=1))
            for k in np.flatnonzero(open_ & finite & ~bad):
                missing[int(positions[k])] = self._missing_cells(why[k], units)

    def _explain(self, why, units: str) -> str:
        """The core's reason (a :class:`pedthrow.Reason` or an exception) behind the label of
        the Excel argument it names (its ``parameter`` attribute)."""
        parameter = getattr(why, "parameter", None)
        label = parameter and _label(parameter, self.excel_name_of.get(parameter))
        reason = _quote(str(why), parameter, label)
        if units != _DEFAULT_UNITS:
            reason += _UNITS_NOTE["cells"]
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
            elif 0 in result.missing:
                row[len(row) - self.optional:] = [result.missing[0]] * self.optional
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
        for i, na in result.missing.items():
            rows[i][len(self.outputs) - self.optional:] = [na] * self.optional
        return rows

    def to_reasons(self, result: Result):
        """The reason of each error cell, ``""`` where a cell is computed: one per input
        cell, in the layout of a single-output call."""
        reasons = np.array(["" if e is None else _fit(e.reason) for e in result.errors],
                           dtype=object)
        for i, na in result.missing.items():  # a row's #N/A cells: their reason
            reasons[i] = _fit(na.reason)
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
        return np.asarray(reconstruction_a_from_si(column, system["speed"], system["length"]))
    if kind == "speed_per_length":  # dv/ds: speed per length
        return np.asarray(speed_per_length_from_si(column, system["speed"], system["length"]))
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

    def _run_block(self, flat, values, errors, block, n, missing):
        for i in (np.arange(n)[block] if isinstance(block, slice) else block):
            Udf._run_block(self, flat, values, errors, np.array([i]), n, missing)

    def _si(self, p: Param, c: Cells, first: int, index, system: Mapping[str, str]):
        """The case's value of argument ``p`` (cell ``first``), in SI."""
        return _case_si(c.value if c.single else c.value[first], p.unit, system)

    def _call_core(self, kwargs: dict, units: str):
        with np.errstate(all="ignore"):
            value = self.core(**kwargs)
            system = UNIT_SYSTEMS[units]
            columns = [_from_si(np.asarray(column, dtype=float), kind, system)
                       for kind, column in zip(self.outputs, self.pick(value), strict=True)]
        return columns, "", None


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
class DataUdf(Engine):
    """A UDF over one data set: the first ``data`` arguments are ranges paired cell by cell
    (row-major), whose pairs of blank cells are dropped; the other arguments are single
    cells. One core call with the data as 1-D SI arrays; the result is one row, whose cells
    ``columns(value, units)`` lists as ``(label, number in SI, kind, reason if missing)``.
    A number that is NaN is the cell's ``#N/A`` with that reason. Any bad data cell, a
    half-blank pair or ranges of different sizes make the whole call an error; the core's
    exceptions of the types ``undetermined`` (data that leave the fit open) are ``#N/A``
    for the whole call, its other refusals as :func:`refusal` says.

    Called like :class:`Udf`: ``udf(*args)`` and ``udf.reasons(*args)``."""

    name: str
    params: tuple[Param, ...]
    core: Callable
    columns: Callable
    data: int = 2
    undetermined: tuple[type, ...] = ()

    def evaluate(self, args) -> DataResult:
        args = tuple(args) + (None,) * (len(self.params) - len(args))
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
        kept = np.flatnonzero(keep)
        try:
            with np.errstate(all="ignore"):
                value = self.core(**kwargs)
        except Exception as exc:
            if isinstance(exc, self.undetermined):
                return DataResult(ExcelError("#N/A", self._explain(exc, units, kept)))
            return DataResult(refusal(exc, lambda e: self._explain(e, units, kept)))
        row, kinds = [], []
        for _, number, kind, missing in self.columns(value, units):
            number = float(_from_si(np.asarray(number, dtype=float), kind, system))
            if not math.isfinite(number):
                row.append(ExcelError("#N/A", missing))
            else:
                row.append(bool(number) if kind == "bool" else number)
            kinds.append(kind)
        return DataResult(None, row, kinds, value)

    def _explain(self, why, units: str, kept: np.ndarray) -> str:
        """The core's reason behind the label of the argument it names (``parameter``) and,
        for a data element (``index`` into the data without blank pairs), that element's
        cell in its range."""
        parameter = getattr(why, "parameter", None)
        index = getattr(why, "index", None)
        excel = next((p.name for p in self.params if p.core == parameter), None)
        label = parameter and _label(parameter, excel)
        where = ""
        if parameter is not None and index is not None:
            where = (f" cell {kept[index] + 1}" if 0 <= index < kept.size
                     else f" value {index + 1}")
            label = excel or parameter
        reason = _quote(str(why), parameter, label, index, where)
        if units != _DEFAULT_UNITS:
            reason += _UNITS_NOTE["data"]
        return reason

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
