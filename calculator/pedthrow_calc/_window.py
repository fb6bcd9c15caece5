"""What the window's Tk parts (:mod:`pedthrow_calc.gui`, :mod:`pedthrow_calc.evidence_panel`)
share: the save dialog, and a file written with its outcome shown in a line of the window
(no dialog)."""

from __future__ import annotations

from pathlib import Path

from .case import InputError

__all__ = ["REPORT_TYPES", "ask_path", "written"]

REPORT_TYPES = [("PDF", "*.pdf"), ("HTML, figures embedded", "*.html")]
"""The file types a report is saved as."""


def ask_path(root, title: str, initialfile: str, filetypes) -> str:
    """The file the user names in a save dialog over ``root`` (the extension by default:
    ``initialfile``'s); ``""`` when cancelled."""
    from tkinter import filedialog

    return filedialog.asksaveasfilename(
        parent=root, title=title, defaultextension=Path(initialfile).suffix,
        filetypes=filetypes, initialfile=initialfile)


def written(var, write, *, busy: str = "", root=None) -> bool:
    """Run ``write()`` and show its message in ``var`` (a Tk variable), or ``"not saved:
    REASON"`` where it refuses (InputError) or fails (OSError); returns whether it wrote.
    ``busy`` is shown meanwhile (``root`` redrawn to show it)."""
    if busy:
        var.set(busy)
        root.update_idletasks()
    try:
        message = write()
    except (InputError, OSError) as exc:
        var.set(f"not saved: {exc}")
        return False
    var.set(message)
    return True
