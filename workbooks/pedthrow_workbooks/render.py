"""``python -m pedthrow_workbooks.render DIR``: the Reconstruction and Fitting templates as a
person sees them, printed by LibreOffice to PDF and rasterized to PNG by pdftoppm
(poppler-utils).

Writes ``DIR/pedthrow-reconstruction.xlsx``, ``.pdf`` (the print set-up of every sheet) and
``DIR/pedthrow-reconstruction-N.png`` (one per page), the same for ``pedthrow-fitting``, and
prints their paths. LibreOffice has
no pedthrow add-in, so the add-in column shows #NAME? and the built-in column the numbers:
the rendering shows the workbook as it is where the add-in is not installed.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

from . import fitting, libreoffice, reconstruction
from ._command import print_paths

__all__ = ["render"]


RENDERED = {"pedthrow-reconstruction": reconstruction.write, "pedthrow-fitting": fitting.write}


def render(directory, *, dpi: int = 110) -> list[Path]:
    """Write, print and rasterize the templates of :data:`RENDERED` (one LibreOffice start);
    returns [xlsx, pdf, png..., xlsx, pdf, png...]."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    pdftoppm = shutil.which("pdftoppm")
    if pdftoppm is None:
        raise FileNotFoundError("pdftoppm is not installed: apt-get install poppler-utils")
    books = []
    for stem, write in RENDERED.items():
        books.append(directory / f"{stem}.xlsx")
        write(books[-1])
    pdfs = libreoffice.convert(books, directory, "pdf")
    out = []
    for xlsx, pdf in zip(books, pdfs, strict=True):
        prefix = directory / xlsx.stem
        for old in directory.glob(f"{xlsx.stem}-*.png"):
            old.unlink()
        subprocess.run([pdftoppm, "-png", "-r", str(dpi), str(pdf), str(prefix)], check=True,
                       capture_output=True, timeout=120)
        out += [xlsx, pdf, *sorted(directory.glob(f"{xlsx.stem}-*.png"))]
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pedthrow_workbooks.render",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("directory", metavar="DIR")
    parser.add_argument("--dpi", type=int, default=110, help="PNG resolution (default 110)")
    args = parser.parse_args(argv)
    return print_paths(lambda: render(args.directory, dpi=args.dpi),
                       (OSError, RuntimeError, subprocess.SubprocessError),
                       "pedthrow_workbooks.render")


if __name__ == "__main__":
    sys.exit(main())
