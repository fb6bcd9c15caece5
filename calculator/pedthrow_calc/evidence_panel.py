"""The window's evidence panel (Tk): the reconstruction from all the evidence of a case.

A window of its own, opened by the main window's *Evidence...* button: a row per evidence
item (value, sd, source), the impact point's sd, the braking a_2 and travel s_1, the speed
prior, the draws and seed; *Reconstruct* computes the posterior and shows it as
``pedthrow reconstruct`` prints it, conflicts first; *Save report...* writes the case report.
The model's parameters and priors are the main window's fields. Every check and number is
:class:`pedthrow_calc.evidence_form.EvidenceForm`'s; this module only shows them: an invalid
field turns red with the reason beside it (no dialog), and a refused posterior shows no range.
"""

from __future__ import annotations

import tkinter as tk
from tkinter import ttk

import pedthrow as pt

from ._window import REPORT_TYPES, ask_path, written
from .evidence_form import ITEM_COLUMNS, EvidenceForm

__all__ = ["EvidencePanel"]

_BAD = "#f6c6c6"
_ERROR_FG = "#a00000"
_OTHER = (  # field, label
    ("impact_sd", "impact point sd"),
    ("a_2", "braking a_2 (number or N(mean, sd))"),
    ("s_1", "travel before braking s_1"),
    ("speed_prior", "speed prior (empty: uniform 1-60 m/s)"),
    ("samples", "draws"),
    ("seed", "seed"),
)


class EvidencePanel:
    """The panel in ``root`` (a Toplevel) over the main window's form ``main``."""

    def __init__(self, root: tk.Misc, main):
        self.root = root
        self.form = EvidenceForm(main)
        self.entries: dict = {}  # (item, column) or field name -> tk.Entry
        self.vars: dict = {}
        self.hints: dict = {}  # item or field name -> ttk.Label
        self.result = None
        root.title("pedthrow: reconstruction from the evidence")
        root.bind("<Escape>", lambda _e: self.close())
        frame = ttk.Frame(root, padding=10)
        frame.grid(sticky="nsew")
        root.columnconfigure(0, weight=1)
        root.rowconfigure(0, weight=1)
        ttk.Label(frame, wraplength=760, text=(
            "Each item of evidence: the measured value, the standard deviation of its error, "
            "and where it came from. Distances along the direction of travel from the "
            "estimated point of impact (the rest gap: vehicle rest minus pedestrian rest). "
            "The model's parameters are the main window's: a field with a spread is a prior, "
            "a value alone is fixed, an empty field the preset.")).grid(
            row=0, column=0, columnspan=6, sticky="w", pady=(0, 6))
        for j, text in enumerate(("item", "value", "sd", "", "source")):
            ttk.Label(frame, text=text).grid(row=1, column=j, sticky="w")
        self._normal_bg = None
        for i, name in enumerate(pt.EVIDENCE_NAMES, start=2):
            ttk.Label(frame, text=name).grid(row=i, column=0, sticky="w")
            for j, column in enumerate(ITEM_COLUMNS):
                var = tk.StringVar(value="")
                entry = tk.Entry(frame, textvariable=var, width=40 if column == "source" else 9)
                entry.grid(row=i, column=j + 1 if column != "source" else 4, sticky="w",
                           padx=3, pady=1)
                var.trace_add("write", lambda *_a, n=name, c=column: self._edited_item(n, c))
                self.vars[(name, column)], self.entries[(name, column)] = var, entry
            ttk.Label(frame, text=self.form.unit_of(name), width=5).grid(row=i, column=3,
                                                                        sticky="w")
            self.hints[name] = ttk.Label(frame, text="", foreground=_ERROR_FG, wraplength=300)
            self.hints[name].grid(row=i, column=5, sticky="w")
        self._normal_bg = self.entries[("throw", "value")].cget("background")
        row = len(pt.EVIDENCE_NAMES) + 2
        for k, (name, label) in enumerate(_OTHER):
            ttk.Label(frame, text=label).grid(row=row + k, column=0, columnspan=1, sticky="w",
                                              pady=(6 if k == 0 else 1, 1))
            var = tk.StringVar(value=self.form.fields[name])
            entry = tk.Entry(frame, textvariable=var, width=18)
            entry.grid(row=row + k, column=1, columnspan=2, sticky="w", padx=3)
            var.trace_add("write", lambda *_a, n=name: self._edited(n))
            ttk.Label(frame, text=self.form.unit_of(name), width=5).grid(row=row + k, column=3,
                                                                        sticky="w")
            self.vars[name], self.entries[name] = var, entry
            self.hints[name] = ttk.Label(frame, text="", foreground=_ERROR_FG, wraplength=420)
            self.hints[name].grid(row=row + k, column=4, columnspan=2, sticky="w")
        row += len(_OTHER)
        buttons = ttk.Frame(frame)
        buttons.grid(row=row, column=0, columnspan=6, sticky="w", pady=(8, 4))
        self.reconstruct_button = ttk.Button(buttons, text="Reconstruct",
                                             command=self.reconstruct)
        self.reconstruct_button.pack(side="left")
        self.report_button = ttk.Button(buttons, text="Save report...",
                                        command=self._ask_report)
        self.report_button.pack(side="left", padx=(8, 0))
        self.status_var = tk.StringVar(value="")
        ttk.Label(frame, textvariable=self.status_var, wraplength=760).grid(
            row=row + 1, column=0, columnspan=6, sticky="w")
        self.text = tk.Text(frame, width=110, height=22, wrap="word", font="TkFixedFont")
        self.text.grid(row=row + 2, column=0, columnspan=6, sticky="nsew", pady=(4, 0))
        self.text.configure(state="disabled")
        frame.rowconfigure(row + 2, weight=1)
        frame.columnconfigure(4, weight=1)

    # -- events -------------------------------------------------------------------------
    def _edited_item(self, name: str, column: str) -> None:
        self.form.set_item(name, column, self.vars[(name, column)].get())

    def _edited(self, name: str) -> None:
        self.form.set(name, self.vars[name].get())

    def _ask_report(self) -> None:
        path = ask_path(self.root, "Save the case report", "pedthrow-evidence.pdf",
                        REPORT_TYPES)
        if path:
            self.save_report(path)

    def save_report(self, path) -> bool:
        """Write the case report of the fields to ``path``; the outcome under the buttons."""
        return written(self.status_var, lambda: self.form.save_report(path),
                       busy="writing the report...", root=self.root)

    def close(self) -> None:
        self.root.destroy()

    # -- display ------------------------------------------------------------------------
    def reconstruct(self):
        """Reconstruct from the fields and show the result; returns the EvidenceResult."""
        self.status_var.set("reconstructing...")
        self.root.update_idletasks()
        result = self.form.reconstruct()
        for key, entry in self.entries.items():
            entry.configure(background=_BAD if key in result.errors else self._normal_bg)
        for name, hint in self.hints.items():
            messages = [m for k, m in result.errors.items()
                        if k == name or (isinstance(k, tuple) and k[0] == name)]
            hint.configure(text="; ".join(messages))
        self.status_var.set(result.status)
        self.text.configure(state="normal")
        self.text.delete("1.0", "end")
        self.text.insert("1.0", result.text)
        self.text.configure(state="disabled")
        self.result = result
        return result
