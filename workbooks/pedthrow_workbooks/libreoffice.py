"""LibreOffice Calc, headless: recalculate workbooks and print them to PDF.

openpyxl writes formulas without cached values; LibreOffice computes every formula on
load and writes the values (15 significant digits) into the converted file. To be sure it
never reuses a cached value (a workbook saved by Excel has them), the conversion runs in a
throw-away user profile whose ``registrymodifications.xcu`` sets "recalculation on file
load" to *always* for Excel 2007+ and ODF files
(``org.openoffice.Office.Calc/Formula/Load``: ``OOXMLRecalcMode`` = ``ODFRecalcMode`` = 0).
The temporary profile also keeps the run independent of the user's own LibreOffice.

UDF cells come back as errors (LibreOffice has no pedthrow add-in): only the built-in
formulas are meaningful there.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

__all__ = ["soffice", "convert", "RECALC_ALWAYS"]

RECALC_ALWAYS = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry"
 xmlns:xs="http://www.w3.org/2001/XMLSchema"
 xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode"
 oor:op="fuse"><value>0</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode"
 oor:op="fuse"><value>0</value></prop></item>
</oor:items>
"""


def soffice() -> str | None:
    """Path of LibreOffice's ``soffice``, or None where it is not installed."""
    return shutil.which("soffice") or shutil.which("libreoffice")


def convert(paths, outdir, fmt: str = "xlsx", *, timeout: float = 300.0) -> list[Path]:
    """Open each workbook in LibreOffice (recalculating every formula) and save it as
    ``fmt`` (``"xlsx"``, ``"pdf"``, ``"ods"``, ...) in ``outdir``; one LibreOffice start for
    all of them. Returns the converted files in the order of ``paths``."""
    exe = soffice()
    if exe is None:
        raise FileNotFoundError("LibreOffice (soffice) is not installed: apt-get install "
                                "libreoffice-calc-nogui")
    paths = [Path(p).resolve() for p in paths]
    outdir = Path(outdir).resolve()
    outdir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="pedthrow-lo-") as profile:
        user = Path(profile) / "user"
        user.mkdir()
        (user / "registrymodifications.xcu").write_text(RECALC_ALWAYS, encoding="utf-8")
        command = [
            exe, f"-env:UserInstallation={Path(profile).as_uri()}", "--headless",
            "--norestore", "--nologo", "--convert-to", fmt, "--outdir", str(outdir),
            *map(str, paths),
        ]
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout,
                              check=False)
    outputs = [outdir / (p.stem + "." + fmt) for p in paths]
    missing = [str(p) for p in outputs if not p.exists()]
    if done.returncode != 0 or missing:
        raise RuntimeError(
            f"LibreOffice failed (exit {done.returncode}); missing {missing}; "
            f"stderr: {done.stderr.strip()[-2000:]}"
        )
    return outputs
