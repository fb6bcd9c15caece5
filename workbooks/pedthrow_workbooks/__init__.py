"""pedthrow_workbooks: openpyxl generator of the pedthrow template workbooks.

Five templates, each a plain .xlsx (no macros) with an About sheet that cites the paper and
the equation behind every result:

* ``pedthrow-reconstruction.xlsx`` -- one case: vehicle speed, A and B, f_eq, the index
  speeds of Eq 12 and Searle's bounds, the forward model at a trial speed, a chart;
* ``pedthrow-throw-table.xlsx`` -- impact speed against throw for the wrap and forward
  presets (Eqs 1-10) and the index of Eq 12, with a chart;
* ``pedthrow-paper-tables.xlsx`` -- Table 1, and Table 2 with A and B recomputed;
* ``pedthrow-friction.xlsx`` -- Hill's drag factor, Eq 19, and its impact correction, Eq 21;
* ``pedthrow-fitting.xlsx`` -- the throw model fitted to the user's own (speed, throw) test
  data: THROW_FIT (Eqs 22, 23, 13, 24), residuals and a chart.

Every add-in (UDF) result has a twin in built-in Excel functions, named ``name_native``
beside the UDF cell's ``name``. ``python -m pedthrow_workbooks DIR`` writes them all.
"""

from __future__ import annotations

from pathlib import Path

from . import fitting, friction, paper_tables, reconstruction, throw_table

__all__ = ["write_workbooks", "TEMPLATES"]

TEMPLATES = {
    "pedthrow-reconstruction.xlsx": reconstruction.write,
    "pedthrow-throw-table.xlsx": throw_table.write,
    "pedthrow-paper-tables.xlsx": paper_tables.write,
    "pedthrow-friction.xlsx": friction.write,
    "pedthrow-fitting.xlsx": fitting.write,
}
"""File name -> writer(path) of each template."""


def write_workbooks(directory) -> list[Path]:
    """Write the template workbooks into ``directory`` (created if missing) and return
    their paths. Existing files of the same names are replaced."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for filename, write in TEMPLATES.items():
        path = directory / filename
        write(path)
        paths.append(path)
    return paths
