"""Shared openpyxl plumbing: styles, defined names, input cells, print set-up, protection."""

from __future__ import annotations

import contextlib
import copy
import io
import os
import re
import tempfile
import zipfile
from pathlib import Path
from typing import NamedTuple
from xml.etree import ElementTree

import pedthrow as pt
from openpyxl import Workbook
from openpyxl.comments import Comment
from openpyxl.styles import Alignment, Border, Font, PatternFill, Protection, Side
from openpyxl.utils import get_column_letter, quote_sheetname
from openpyxl.workbook.defined_name import DefinedName
from openpyxl.workbook.properties import CalcProperties
from openpyxl.worksheet.datavalidation import DataValidation
from openpyxl.worksheet.worksheet import Worksheet

from ._layout import Block, BulkColumns

AUTHOR = "pedthrow"
CITATION = (
    'Brach, R. M. and Han, I., "Throw Model for Frontal Pedestrian Collisions", '
    "SAE Technical Paper 2001-01-0898, 2001, doi:10.4271/2001-01-0898"
)

INPUT_FILL = PatternFill("solid", fgColor="FFF2CC")  # pale yellow: type here
UDF_FILL = PatternFill("solid", fgColor="DDEBF7")  # pale blue: add-in
NATIVE_FILL = PatternFill("solid", fgColor="E2EFDA")  # pale green: built-in formulas
HEADER_FILL = PatternFill("solid", fgColor="D9D9D9")
CONST_FILL = PatternFill("solid", fgColor="F2F2F2")
THIN = Side(style="thin", color="A6A6A6")
BOX = Border(left=THIN, right=THIN, top=THIN, bottom=THIN)
BOLD = Font(bold=True)
TITLE = Font(bold=True, size=14)
NOTE = Font(italic=True, size=9, color="595959")
UNLOCKED = Protection(locked=False)
WRAP = Alignment(wrap_text=True, vertical="top")

# Number formats that match what the model can claim: speeds to 0.1 (km/h, mph, m/s),
# lengths to 0.01 (m, ft), coefficients A and B to 0.01 like Table 2, drag factors to
# 0.001, angles to 0.1 deg. The cells hold full double precision; only the display rounds.
FMT_SPEED = "0.0"
FMT_LENGTH = "0.00"
FMT_COEFF = "0.00"
FMT_FACTOR = "0.000"
FMT_ANGLE = "0.0"
FMT_TIME = "0.000"
FMT_MASS = "0"
FMT_SI = "0.000"


class Book:
    """An openpyxl workbook with the pedthrow conventions: workbook-scoped defined names,
    full recalculation on load (UDF cells show their values as soon as the add-in is
    loaded), and the generator's version in the document properties."""

    def __init__(self, title: str):
        self.wb = Workbook()
        self.wb.remove(self.wb.active)
        self.wb.calculation = CalcProperties(fullCalcOnLoad=True)
        self.wb.properties.title = title
        self.wb.properties.creator = f"pedthrow {pt.__version__} (pedthrow_workbooks)"
        self.wb.properties.subject = CITATION
        self.names: dict[str, str] = {}
        self.bulk: dict[str, BulkColumns] = {}  # sheet title -> its long columns

    def sheet(self, title: str) -> Worksheet:
        return self.wb.create_sheet(title)

    def name(self, name: str, ws: Worksheet, ref: str) -> str:
        """Define a workbook-scoped name for ``ref`` (e.g. ``"B7"`` or ``"B7:B20"``)."""
        if name in self.names:
            raise ValueError(f"defined name {name!r} used twice")
        absolute = _absolute(ref)
        target = f"{quote_sheetname(ws.title)}!{absolute}"
        self.wb.defined_names[name] = DefinedName(name, attr_text=target)
        self.names[name] = target
        return name

    def bulk_columns(self, ws: Worksheet, first: int, last: int) -> BulkColumns:
        """The long columns of ``ws`` from row ``first`` (its last openpyxl row) to ``last``."""
        if ws.title in self.bulk:
            raise ValueError(f"sheet {ws.title!r} has its bulk columns already")
        self.bulk[ws.title] = BulkColumns(first, last)
        return self.bulk[ws.title]

    def save(self, path) -> None:
        """Write the workbook whole or not at all (:func:`atomic_write`). The bulk columns
        (:meth:`bulk_columns`) are added to openpyxl's package in memory before it is
        written."""
        package = io.BytesIO()
        self.wb.save(package)
        if self.bulk:
            package = _with_bulk_rows(package, self.wb, self.bulk)
        with atomic_write(path) as f:
            f.write(package.getbuffer())


@contextlib.contextmanager
def atomic_write(path):
    """A binary file to write ``path`` through, whole or not at all: a temporary file in the
    same folder (an ordinary file's mode, 0666 less the umask, not mkstemp's 0600), synced
    and renamed over ``path`` when the block ends without an error; removed otherwise, so a
    killed or failing write leaves the previous file, never a truncated one."""
    path = Path(path)
    fd, temp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    try:
        mask = os.umask(0)
        os.umask(mask)
        with contextlib.suppress(OSError, AttributeError):
            os.fchmod(fd, 0o666 & ~mask)
        with os.fdopen(fd, "wb") as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(temp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise


def _sheet_paths(archive: zipfile.ZipFile) -> dict[str, str]:
    """Sheet title -> the path of its XML part in the package."""
    ns = {"m": "http://schemas.openxmlformats.org/spreadsheetml/2006/main",
          "r": "http://schemas.openxmlformats.org/officeDocument/2006/relationships",
          "p": "http://schemas.openxmlformats.org/package/2006/relationships"}
    book = ElementTree.fromstring(archive.read("xl/workbook.xml"))
    rels = ElementTree.fromstring(archive.read("xl/_rels/workbook.xml.rels"))
    targets = {r.get("Id"): r.get("Target") for r in rels.findall("p:Relationship", ns)}
    out = {}
    for sheet in book.find("m:sheets", ns).findall("m:sheet", ns):
        target = targets[sheet.get(f"{{{ns['r']}}}id")].lstrip("/")
        out[sheet.get("name")] = target if target.startswith("xl/") else f"xl/{target}"
    return out


def _with_bulk_rows(package: io.BytesIO, wb: Workbook, bulk: dict[str, BulkColumns]):
    """A copy of the saved ``package`` with the rows of each sheet's bulk columns appended
    to the sheet's XML."""
    for title, columns in bulk.items():
        if wb[title].max_row > columns.first:
            raise ValueError(f"sheet {title!r} has openpyxl rows below its bulk columns")
    out = io.BytesIO()
    with zipfile.ZipFile(package) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        parts = {part: title for title, part in _sheet_paths(src).items() if title in bulk}
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename in parts:
                columns = bulk[parts[item.filename]]
                text = data.decode("utf-8")
                if "</sheetData>" not in text:
                    raise ValueError(f"no sheetData in {item.filename}")
                text = text.replace("</sheetData>", columns.rows_xml() + "</sheetData>", 1)
                text = re.sub(r'<dimension ref="([A-Z]+\d+):[A-Z]+\d+"\s*/>',
                              rf'<dimension ref="\1:{columns.last_column}{columns.last}"/>',
                              text, count=1)
                data = text.encode("utf-8")
            dst.writestr(item, data)
    return out


def _absolute(ref: str) -> str:
    parts = []
    for cell in ref.split(":"):
        letters = "".join(ch for ch in cell if ch.isalpha())
        digits = cell[len(letters) :]
        parts.append(f"${letters}${digits}")
    return ":".join(parts)


def title_block(ws: Worksheet, title: str, lines: list[str], width: int = 8) -> int:
    """Title, citation and instructions; returns the next free row."""
    ws["A1"] = title
    ws["A1"].font = TITLE
    ws["A2"] = CITATION
    ws["A2"].font = NOTE
    row = 3
    for line in lines:
        ws.cell(row, 1, line).alignment = Alignment(wrap_text=False)
        row += 1
    return row + 1


def header_row(ws: Worksheet, row: int, labels: list[str], col: int = 1) -> None:
    for i, label in enumerate(labels):
        cell = ws.cell(row, col + i, label)
        cell.font = BOLD
        cell.fill = HEADER_FILL
        cell.border = BOX
        cell.alignment = Alignment(wrap_text=True, vertical="center")
    if any(len(str(label)) > 12 for label in labels):
        ws.row_dimensions[row].height = 30

def section(ws: Worksheet, row: int, text: str) -> None:
    cell = ws.cell(row, 1, text)
    cell.font = Font(bold=True, size=12)


def _styled(cell, key: tuple, apply) -> None:
    """Give ``cell`` the style ``apply`` sets, from a cache per workbook: openpyxl hashes
    each fill and border it is given, which costs more than all else for the thousands of
    formula cells of a template; cells of one look share one set of style indices."""
    wb = cell.parent.parent
    cache = wb.__dict__.setdefault("_pedthrow_styles", {})
    style = cache.get(key)
    if style is None:
        apply(cell)
        cache[key] = copy.copy(cell._style)
    else:
        cell._style = copy.copy(style)


def input_cell(ws: Worksheet, ref: str, value, fmt: str | None = None, note: str = ""):
    cell = ws[ref]
    cell.value = value

    def apply(c):
        c.fill = INPUT_FILL
        c.border = BOX
        c.protection = UNLOCKED
        if fmt:
            c.number_format = fmt

    _styled(cell, ("input", fmt), apply)
    if note:
        cell.comment = Comment(note, AUTHOR, width=320, height=160)
    return cell


def formula_cell(ws: Worksheet, ref: str, formula: str, fill=None, fmt: str | None = None):
    cell = ws[ref]
    cell.value = formula if formula.startswith("=") else "=" + formula

    def apply(c):
        if fill is not None:
            c.fill = fill
        c.border = BOX
        if fmt:
            c.number_format = fmt

    _styled(cell, ("formula", id(fill), fmt), apply)
    return cell


def validate(
    ws: Worksheet,
    ref: str,
    *,
    kind: str,
    formula1: str,
    formula2: str | None = None,
    operator: str | None = None,
    title: str,
    message: str,
) -> DataValidation:
    """Data validation that refuses values outside the model's domain (blank allowed:
    a blank parameter takes the preset)."""
    dv = DataValidation(
        type=kind,
        formula1=formula1,
        formula2=formula2,
        operator=operator,
        allow_blank=True,
        showErrorMessage=True,
        showInputMessage=True,
        errorStyle="stop",
        errorTitle=title[:32],
        error=message[:255],
        promptTitle=title[:32],
        prompt=message[:255],
    )
    ws.add_data_validation(dv)
    dv.add(ws[ref])
    return dv


def protect(ws: Worksheet) -> None:
    """Sheet protection without a password: formulas cannot be overwritten by accident,
    the unlocked input cells stay editable (Review > Unprotect Sheet lifts it)."""
    ws.protection.sheet = True
    ws.protection.selectLockedCells = False
    ws.protection.selectUnlockedCells = False


def print_setup(ws: Worksheet, area: str, *, landscape: bool = True, title_rows: str = ""):
    ws.print_area = area
    ws.page_setup.orientation = "landscape" if landscape else "portrait"
    ws.page_setup.paperSize = ws.PAPERSIZE_A4
    ws.page_setup.fitToWidth = 1
    ws.page_setup.fitToHeight = 0
    ws.sheet_properties.pageSetUpPr.fitToPage = True
    ws.print_options.gridLines = False
    ws.page_margins.left = ws.page_margins.right = 0.5
    ws.page_margins.top = ws.page_margins.bottom = 0.75
    ws.page_margins.header = ws.page_margins.footer = 0.3
    if title_rows:
        ws.print_title_rows = title_rows
    ws.oddHeader.left.text = "&A"
    ws.oddHeader.right.text = f"pedthrow {pt.__version__}"
    ws.oddFooter.left.text = "Brach && Han (2001), SAE 2001-01-0898"  # && prints one &
    ws.oddFooter.right.text = "page &P of &N"


def widths(ws: Worksheet, values: dict[str, float] | list[float]) -> None:
    if isinstance(values, dict):
        items = values.items()
    else:
        items = ((get_column_letter(i + 1), w) for i, w in enumerate(values))
    for letter, width in items:
        ws.column_dimensions[letter].width = width


class Constant(NamedTuple):
    """One locked cell of a constants block: defined name, label, value (a number or a
    formula), its unit and its source (written where the block has those columns)."""

    key: str
    label: str
    value: object
    unit: str = ""
    source: str = ""


def constant_rows(book: Book, b: Block, constants) -> None:
    """Each :class:`Constant` as a row of ``b`` (columns "label", "value" and, where the block
    has them, "unit" and "source"), its value cell named by its key."""
    for c in constants:
        b.add(c.key)
        b.cell(c.key, "label").value = c.label
        cell = b.cell(c.key, "value")
        cell.value = c.value
        cell.fill = CONST_FILL
        book.name(c.key, b.ws, b.ref(c.key, "value"))
        if "unit" in b.columns:
            b.cell(c.key, "unit").value = c.unit
        if "source" in b.columns:
            b.cell(c.key, "source").value = c.source
            b.cell(c.key, "source").font = NOTE


class Result(NamedTuple):
    """One result row: its key (the defined names are ``prefix + key`` for the add-in cell
    and ``prefix + key + "_native"`` for the built-in one), label, the add-in's and the
    built-in formula (``None``: no such cell), unit, number format, equation and note."""

    key: str
    label: str
    udf: str | None
    native: str | None
    unit: str = ""
    fmt: str | None = None
    eq: str = ""
    note: str = ""


def result_rows(book: Book, b: Block, results, *, prefix: str = "") -> None:
    """Each :class:`Result` as a row of ``b`` (columns "label", "udf", "native", "unit",
    "eq", "note"), the add-in cell pale blue, the built-in cell pale green."""
    ws = b.ws
    for r in results:
        b.add(r.key)
        b.cell(r.key, "label").value = r.label
        for role, formula, fill, name in (("udf", r.udf, UDF_FILL, prefix + r.key),
                                          ("native", r.native, NATIVE_FILL,
                                           f"{prefix}{r.key}_native")):
            if formula is not None:
                formula_cell(ws, b.ref(r.key, role), formula, fill, r.fmt)
                book.name(name, ws, b.ref(r.key, role))
        b.cell(r.key, "unit").value = r.unit
        b.cell(r.key, "eq").value = r.eq
        b.cell(r.key, "note").value = r.note
        b.cell(r.key, "note").font = NOTE


def text_row(book: Book, b: Block, key: str, label: str, formula: str, first: str, last: str,
             *, name: str | None = None, height: float | None = None) -> str:
    """A bold label and a formula of text (a status line, a reason) across the columns of
    roles ``first`` to ``last``, merged and wrapped; returns the formula's cell."""
    ws = b.ws
    b.add(key)
    b.cell(key, "label").value = label
    b.cell(key, "label").font = BOLD
    b.cell(key, "label").alignment = WRAP
    cell = b.ref(key, first)
    formula_cell(ws, cell, formula)
    ws.merge_cells(f"{cell}:{b.ref(key, last)}")
    ws[cell].alignment = WRAP
    if height is not None:
        ws.row_dimensions[b.row(key)].height = height
    if name is not None:
        book.name(name, ws, cell)
    return cell


def note_rows(b: Block, key: str, role: str, texts) -> None:
    """Each of ``texts`` as a note (small grey italics) in column ``role`` of a row of its
    own, keyed ``key0``, ``key1``, ..."""
    for i, text in enumerate(texts):
        b.add(f"{key}{i}")
        b.cell(f"{key}{i}", role).value = text
        b.cell(f"{key}{i}", role).font = NOTE
