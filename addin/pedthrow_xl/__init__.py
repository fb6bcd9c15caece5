"""pedthrow_xl: the Excel add-in (xlwings UDFs) over the pedthrow core.

The Excel functions are in :mod:`pedthrow_xl.udfs` (the module to name in xlwings' *UDF
Modules* setting); :class:`ExcelError` is the per-cell error value they return.
"""

from ._cells import ExcelError

__all__ = ["ExcelError"]
