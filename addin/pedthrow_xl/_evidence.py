"""The engine of the reconstruction functions: one evidence range -> one ``pt.reconstruct``.

RECONSTRUCT_SPEED and RECONSTRUCT_DETAILS (:mod:`pedthrow_xl.udfs`) take the evidence of a
case as a range of rows ``(name, value, sd)`` and every other argument as a single cell; one
call is one reconstruction. :class:`EvidenceUdf` reads the range (:func:`read_evidence`: blank
rows dropped, a row with only some of its cells filled refused naming the row, names read as
the add-in reads text: case and surrounding blanks ignored), converts the evidence and the
other arguments to SI (a distance in the units system's length unit, m or ft; a speed in its
speed unit), calls the core and hands the posterior to the function's ``present``, which
makes its cells. The promises of :mod:`pedthrow_xl._engine` hold: no exception reaches a
cell, no number that is not one, and whom an error blames is read from the core's error
attributes (``parameter``: an evidence item is blamed on its row of the range, an unknown
name -- ``parameter`` ``"evidence"``, ``value`` the name -- on the rows that hold it).

A reconstruction costs a fraction of a second (``benchmarks/bench_addin.py``), and a sheet
calls it several times with the same arguments (the speed, the details row, the reasons):
the last :data:`CACHE_SIZE` results are kept, keyed by the exact SI arguments, each without
its drawn parameters (the speeds and weights stay: 16 bytes a draw). Refusals are not kept.
"""

from __future__ import annotations

import dataclasses
import math
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
from pedthrow.evidence import EVIDENCE, EVIDENCE_NAMES
from pedthrow.units import UNIT_SYSTEMS, to_si

from ._cells import (
    EXCEL_ERRORS,
    Cells,
    ExcelError,
    _describe,
    _number_verdict,
    _rows,
    read_argument,
    value_error,
)
from ._engine import (
    _NOT_FINITE,
    _UNITS_NOTE,
    Engine,
    Param,
    _case_si,
    _fit,
    _label,
    _quote,
    refusal,
)

__all__ = ["CACHE_SIZE", "EvidenceRow", "EvidenceUdf", "NOT_FINITE", "finite", "per_cell_values",
           "read_evidence"]

NOT_FINITE = _NOT_FINITE
"""The error of a result that is not a finite number (as every function of the add-in)."""

CACHE_SIZE = 4
"""Reconstructions kept (the last ones called): at most 16 MB each at 10^6 draws."""

_DEFAULT_UNITS = "m/s"
_KIND = {"m": "length", "m/s": "speed"}  # the core's unit of an item -> its unit kind
_CELL_NAMES = ("name", "value", "sd")


class EvidenceRow(NamedTuple):
    """One filled row of the evidence range: its row number in the range (from 1), the name
    as the core gets it (canonical where it is one of :data:`EVIDENCE_NAMES`, else the text
    as typed, stripped), value and sd in the cell's units."""

    row: int
    name: str
    value: float
    sd: float


def _blank(cell) -> bool:
    return cell is None or (type(cell) is str and cell == "")


def read_evidence(value) -> list[EvidenceRow] | ExcelError:
    """The filled rows of an evidence range (a 2-D list of rows of three cells), or the
    Excel error of the first row that is not (name, value, sd) or blank."""
    rows = _rows(value)
    if isinstance(rows, ExcelError):
        return ExcelError(rows, f"evidence: {rows.reason}")
    if rows is None:
        if isinstance(value, str) and value in EXCEL_ERRORS:
            return ExcelError(value, f"evidence: the input cell holds {value}")
        return value_error("evidence: a range of rows (name, value, sd) is required, not a "
                           "single cell")
    if len(rows[0]) != 3:
        width = len(rows[0])
        return value_error(f"evidence: a range of 3 columns, name, value and sd (got {width} "
                           f"column{'' if width == 1 else 's'})")
    out = []
    for i, cells in enumerate(rows, 1):
        for which, cell in zip(_CELL_NAMES, cells, strict=True):
            if isinstance(cell, str) and cell in EXCEL_ERRORS:
                return ExcelError(cell, f"evidence row {i}: the {which} cell holds {cell}")
        blank = [which for which, cell in zip(_CELL_NAMES, cells, strict=True) if _blank(cell)]
        if len(blank) == 3:
            continue
        if blank:
            return value_error(f"evidence row {i}: the {' and '.join(blank)} "
                               f"{'cell is' if len(blank) == 1 else 'cells are'} blank: give "
                               "name, value and sd, or leave the whole row blank")
        name = cells[0]
        if not isinstance(name, str):
            return value_error(f"evidence row {i}: the name must be text, one of "
                               f"{', '.join(EVIDENCE_NAMES)} (got {_describe(name)})")
        numbers = []
        for which, cell in zip(_CELL_NAMES[1:], cells[1:], strict=True):
            number, _, error = _number_verdict(cell, f"evidence row {i} {which}")
            if error is not None:
                return error
            numbers.append(number)
        canonical = name.strip().lower()
        out.append(EvidenceRow(i, canonical if canonical in EVIDENCE else name.strip(),
                               *numbers))
    if not out:
        return value_error("evidence: the range is blank (at least one row name, value, sd "
                           f"is required; names: {', '.join(EVIDENCE_NAMES)})")
    return out


def _si_rows(rows: list[EvidenceRow], system) -> list[tuple[str, float, float]]:
    """``(name, value, sd)`` in SI: an item's value and sd in its quantity's unit of the
    system (a name that is none of the items is passed as given: the core refuses it)."""
    out = []
    for r in rows:
        kind = EVIDENCE[r.name] if r.name in EVIDENCE else None
        if kind is None:
            out.append((r.name, r.value, r.sd))
            continue
        unit = system[_KIND[kind.unit]]
        out.append((r.name, to_si(r.value, unit), to_si(r.sd, unit)))
    return out


_CACHE: OrderedDict[str, object] = OrderedDict()


def _slim(posterior):
    """The posterior without its drawn parameters: what the presentations read (speeds,
    weights, summaries) in a fraction of the memory."""
    if not dataclasses.is_dataclass(posterior) or not hasattr(posterior, "draws"):
        return posterior
    return dataclasses.replace(posterior, speeds=np.array(posterior.speeds),
                               draws=MappingProxyType({}))


def _cached_call(core: Callable, evidence: list, kwargs: dict):
    """``core(evidence=evidence, **kwargs)``, or the kept result of the same call. The key
    is the ``repr`` of the SI arguments: floats to the last bit (``-0.0`` is not ``0.0``),
    distributions by their numbers. A refusal is not kept: it is raised again, afresh."""
    key = repr((core.__module__, core.__qualname__, evidence, sorted(kwargs.items())))
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    with np.errstate(all="ignore"):
        kept = _slim(core(evidence=evidence, **kwargs))
    _CACHE[key] = kept
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return kept


@dataclass
class Evaluated:
    """One call: ``error`` for the whole call (in ``shape``: None for one cell, else the
    shape of the per-cell argument), or ``value``, the function's cells."""

    error: ExcelError | None = None
    value: object = None
    shape: tuple[int, int] | None = None


@dataclass(frozen=True)
class EvidenceUdf(Engine):
    """A UDF over one case's evidence: ``params[0]`` is the evidence range, the others
    single cells (``per_cell``, if named, may be a range: one result per cell).

    ``core(evidence=[(name, value, sd), ...], **kwargs)`` gets the rows and the arguments
    in SI, keyed by each :class:`Param`'s ``core``, except ``units`` and the arguments in
    ``shown``; those go to ``check(shown)`` before the core is called (raise ValueError to
    refuse) and to ``present(posterior, units, shown)``, which returns the function's value
    (a number, a text, an :class:`ExcelError`, or rows of them) in the call's units.
    ``shown`` maps an argument's name to its value (None for a blank cell), or to its
    :class:`~pedthrow_xl._cells.Cells` for ``per_cell``. ``aliases`` names the Excel
    argument of a core keyword that no Param feeds by that name (``"n"``: ``"samples"``).

    Called like :class:`~pedthrow_xl._engine.Udf`: ``udf(*args)`` and
    ``udf.reasons(*args)``."""

    name: str
    params: tuple[Param, ...]
    core: Callable
    present: Callable
    shown: tuple[str, ...] = ()
    per_cell: str | None = None
    check: Callable = lambda shown: None
    aliases: tuple[tuple[str, str], ...] = ()

    # -- evaluation ------------------------------------------------------------------------
    def evaluate(self, args) -> Evaluated:
        args = tuple(args) + (None,) * (len(self.params) - len(args))
        evidence = read_evidence(args[0])
        shape = None
        values, shown = {}, {}
        errors = [] if not isinstance(evidence, ExcelError) else [evidence]
        for p, a in zip(self.params[1:], args[1:], strict=True):
            cells = read_argument(a, p.name, p.choices, spread=p.spread)
            if p.name == self.per_cell and not cells.single:
                shape = cells.shape
                shown[p.name] = cells
                continue
            if not cells.single:
                errors.append(value_error(f"{p.name}: one cell, not a range"))
            elif cells.error is not None:
                errors.append(cells.error)
            value = None if cells.empty else cells.value
            if p.name == self.per_cell:
                shown[p.name] = cells
            elif p.name in self.shown:
                shown[p.name] = value
            else:
                values[p.name] = value
        if errors:
            return Evaluated(errors[0], shape=shape)
        units = values.pop("units", None) or _DEFAULT_UNITS
        system = UNIT_SYSTEMS[units]
        try:
            self.check(shown)
        except Exception as exc:
            return Evaluated(refusal(exc, lambda e: self._explain(e, units, evidence)),
                             shape=shape)
        try:
            kwargs = {}
            for p in self.params[1:]:
                if p.name in values and values[p.name] is not None:
                    value = values[p.name]
                    kwargs[p.core] = value if p.choices is not None else _case_si(
                        value, p.unit, system)
            posterior = _cached_call(self.core, _si_rows(evidence, system), kwargs)
            value = self.present(posterior, units, shown)
        except Exception as exc:
            return Evaluated(refusal(exc, lambda e: self._explain(e, units, evidence)),
                             shape=shape)
        return Evaluated(None, value, shape)

    def _explain(self, why, units: str, evidence: list[EvidenceRow]) -> str:
        """The core's reason behind the label of what it blames: the evidence row(s) of an
        item or of an unknown name, else the Excel argument (``samples (n)``)."""
        parameter = getattr(why, "parameter", None)
        value = getattr(why, "value", None)
        rows = []
        if parameter in EVIDENCE:
            rows = [r.row for r in evidence if r.name == parameter]
        elif parameter == self.params[0].core and isinstance(value, str):
            rows = [r.row for r in evidence if r.name == value]
        text = str(why)
        if rows:
            where = (f"evidence row {rows[0]}" if len(rows) == 1 else
                     f"evidence rows {', '.join(map(str, rows[:-1]))} and {rows[-1]}")
            label = where if parameter == self.params[0].core else f"{where} ({parameter})"
            if len(rows) > 1:  # the core's sentence names the item itself
                text = f"{label}: {text}"
                parameter = None
        else:
            names = {p.core: p.name for p in self.params if p.core} | dict(self.aliases)
            label = parameter and _label(parameter, names.get(parameter))
        if parameter is not None and text.startswith(parameter + ":"):
            reason = label + text[len(parameter):]  # "throw: the sd" -> "<label>: the sd"
        else:
            reason = _quote(text, parameter, label)
        if units != _DEFAULT_UNITS:
            reason += _UNITS_NOTE["data"]
        return reason

    # -- presentation ----------------------------------------------------------------------
    def to_excel(self, result: Evaluated):
        """The value, or the whole call's error (in every cell of a per-cell range)."""
        if result.error is None:
            return result.value
        if result.shape is None:
            return result.error
        return [[result.error] * result.shape[1] for _ in range(result.shape[0])]

    def to_reasons(self, result: Evaluated):
        """The reason of each cell of ``self(*args)`` (``""`` where a number or a text)."""
        value = self.to_excel(result)
        if isinstance(value, list):
            return [[_fit(c.reason) if isinstance(c, ExcelError) else "" for c in row]
                    for row in value]
        return _fit(value.reason) if isinstance(value, ExcelError) else ""


def per_cell_values(cells: Cells, default: float, one: Callable):
    """``one(number)`` for each cell of a per-cell argument (``default`` where blank; the
    cell's own error where it has one), in the argument's layout: one value for a single
    cell, rows of values for a range."""
    if cells.single:
        return cells.error if cells.error is not None else one(
            default if cells.empty else cells.value)
    out = []
    for i in range(cells.shape[0]):
        row = []
        for j in range(cells.shape[1]):
            error = None if cells.error is None else cells.error[i, j]
            empty = cells.empty if isinstance(cells.empty, bool) else bool(cells.empty[i, j])
            row.append(error if error is not None else one(
                default if empty else float(cells.value[i, j])))
        out.append(row)
    return out


def finite(number: float, error: ExcelError) -> float | ExcelError:
    """``number``, or ``error`` where it is NaN or infinite (never a number that is not one)."""
    return number if math.isfinite(number) else error
