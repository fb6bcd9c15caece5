"""The desktop window (Tk, standard library): impact speed from throw distance, as you type.

All logic is in :class:`pedthrow_calc.form.CalculatorForm` (tested without a display); this
module lays out the widgets, copies each keystroke into the form and shows its result. An
invalid field is marked at the field (red background and the reason beside it), never by a
dialog or a crash. The title bar carries the answer, e.g. ``pedthrow: 55.6 km/h from 18.78 m``.
Each field has a small spread field beside it (an sd, or N/TN/U); the speed range of those
spreads is shown under the speed. Beside the numbers, two pictures (a matplotlib canvas):
the throw-speed curve with the case and the range as a band, and the distribution of the
speed; they are redrawn shortly after the typing pauses (:data:`REDRAW_DELAY_MS`), so that a
keystroke never waits for a drawing. *Save report...* writes the case report
(:mod:`pedthrow_calc.report`, PDF or HTML) with the case reference typed beside it.
Escape or Ctrl+Q closes the window.
"""

from __future__ import annotations

import tkinter as tk
from tkinter import ttk

from ._window import REPORT_TYPES, ask_path, written
from .case import SPEED_UNIT_NAMES
from .form import FIELDS, CalculatorForm
from .startup import deferred, pending_signal

__all__ = ["CalculatorWindow", "run"]

_BAD = "#f6c6c6"
_ERROR_FG = "#a00000"
REDRAW_DELAY_MS = 120
"""The pictures are redrawn this long after the last edit (the numbers at once)."""
SIGNAL_LOOK_MS = 100
"""How often the event loop looks for a signal that stops the window (:func:`run`)."""


class CalculatorWindow:
    """The window over a :class:`CalculatorForm`; ``root`` is a ``tk.Tk`` (or Toplevel)."""

    def __init__(self, root: tk.Misc, units: str = "km/h", collision: str = "wrap"):
        self.root = root
        self.form = CalculatorForm(units=units, collision=collision)
        self.vars: dict[str, tk.StringVar] = {}
        self.entries: dict[str, tk.Entry] = {}
        self.unit_labels: dict[str, ttk.Label] = {}
        self.hint_labels: dict[str, ttk.Label] = {}
        self.spread_vars: dict[str, tk.StringVar] = {}
        self.spread_entries: dict[str, tk.Entry] = {}
        self._updating = False
        root.title(self.form.title(self.form.evaluate()))
        root.protocol("WM_DELETE_WINDOW", self.close)
        root.bind("<Escape>", lambda _e: self.close())
        root.bind("<Control-q>", lambda _e: self.close())

        frame = ttk.Frame(root, padding=10)
        frame.grid(sticky="nsew")
        root.columnconfigure(0, weight=1)
        root.rowconfigure(0, weight=1)

        top = ttk.Frame(frame)
        top.grid(row=0, column=0, columnspan=3, sticky="w", pady=(0, 8))
        ttk.Label(frame, text="spread: sd or N, TN, U").grid(row=0, column=3, sticky="sw",
                                                               pady=(0, 8))
        ttk.Label(top, text="units").pack(side="left")
        self.units_var = tk.StringVar(value=self.form.units.speed)
        units_box = ttk.Combobox(top, textvariable=self.units_var, values=SPEED_UNIT_NAMES,
                                 state="readonly", width=6)
        units_box.pack(side="left", padx=(4, 16))
        units_box.bind("<<ComboboxSelected>>", lambda _e: self._units_changed())
        ttk.Label(top, text="collision").pack(side="left")
        self.collision_var = tk.StringVar(value=collision)
        for value, text in (("wrap", "adult wrap"), ("forward", "child forward projection")):
            ttk.Radiobutton(top, text=text, value=value, variable=self.collision_var,
                            command=self._collision_changed).pack(side="left", padx=4)

        for row, name in enumerate(FIELDS, start=1):
            ttk.Label(frame, text=self.form.label_of(name)).grid(row=row, column=0, sticky="w")
            var = tk.StringVar(value="")
            entry = tk.Entry(frame, textvariable=var, width=12)
            entry.grid(row=row, column=1, sticky="w", padx=4, pady=1)
            unit = ttk.Label(frame, text=self.form.unit_of(name), width=6)
            unit.grid(row=row, column=2, sticky="w")
            spread_var = tk.StringVar(value=self.form.spreads[name])
            spread = tk.Entry(frame, textvariable=spread_var, width=14)
            spread.grid(row=row, column=3, sticky="w", padx=4, pady=1)
            hint = ttk.Label(frame, text="", wraplength=300)
            hint.grid(row=row, column=4, sticky="w")
            var.trace_add("write", lambda *_a, n=name: self._edited(n))
            spread_var.trace_add("write", lambda *_a, n=name: self._spread_edited(n))
            self.spread_vars[name], self.spread_entries[name] = spread_var, spread
            self.vars[name], self.entries[name] = var, entry
            self.unit_labels[name], self.hint_labels[name] = unit, hint
        self._normal_bg = self.entries["throw"].cget("background")

        out = ttk.LabelFrame(frame, text="result", padding=8)
        out.grid(row=len(FIELDS) + 1, column=0, columnspan=5, sticky="nsew", pady=(10, 0))
        self.speed_var = tk.StringVar(value="")
        ttk.Label(out, textvariable=self.speed_var, font=("TkDefaultFont", 16, "bold")).grid(
            row=0, column=0, columnspan=3, sticky="w"
        )
        self.range_var = tk.StringVar(value="")
        ttk.Label(out, textvariable=self.range_var, font=("TkDefaultFont", 12, "bold")).grid(
            row=1, column=0, columnspan=3, sticky="w")
        self.range_note_var = tk.StringVar(value="")
        ttk.Label(out, textvariable=self.range_note_var, wraplength=640).grid(
            row=2, column=0, columnspan=3, sticky="w", pady=(0, 4))
        self.row_vars = []
        for i in range(10):
            cells = [tk.StringVar(value="") for _ in range(3)]
            for j, var in enumerate(cells):
                ttk.Label(out, textvariable=var).grid(row=i + 3, column=j, sticky="w", padx=4)
            self.row_vars.append(cells)
        self.status_var = tk.StringVar(value="")
        ttk.Label(out, textvariable=self.status_var, foreground=_ERROR_FG, wraplength=640).grid(
            row=13, column=0, columnspan=3, sticky="w", pady=(6, 0)
        )
        buttons = ttk.Frame(frame)
        buttons.grid(row=len(FIELDS) + 2, column=0, columnspan=5, sticky="w", pady=(8, 0))
        self.report_button = ttk.Button(buttons, text="Save report...",
                                        command=self._ask_report)
        self.report_button.pack(side="left")
        ttk.Label(buttons, text="case").pack(side="left", padx=(8, 2))
        self.case_var = tk.StringVar(value="")
        tk.Entry(buttons, textvariable=self.case_var, width=18).pack(side="left")
        self.paper_var = tk.StringVar(value="a4")
        ttk.Combobox(buttons, textvariable=self.paper_var, values=("a4", "letter"),
                     state="readonly", width=6).pack(side="left", padx=4)
        self.figure_button = ttk.Button(buttons, text="Save figure (PNG)...",
                                        command=self._ask_figure)
        self.figure_button.pack(side="left", padx=(8, 0))
        self.evidence_panel = None  # the reconstruction from all the evidence, on demand
        ttk.Button(buttons, text="Evidence...", command=self.open_evidence).pack(
            side="left", padx=(8, 0))
        self.saved_var = tk.StringVar(value="")
        ttk.Label(frame, textvariable=self.saved_var, wraplength=640).grid(
            row=len(FIELDS) + 3, column=0, columnspan=5, sticky="w")
        self._pending_draw = None
        self.canvas = None
        self._make_canvas(frame)
        self.entries["throw"].focus_set()
        self.refresh()
        # The range needs scipy.special (0.3-0.5 s to import in the frozen build): load it
        # while the user reads the window, not on the first keystroke.
        root.after(50, _preload_range)

    # -- events -------------------------------------------------------------------------
    def _edited(self, name: str) -> None:
        if self._updating:
            return
        self.form.set(name, self.vars[name].get())
        self.refresh()

    def _spread_edited(self, name: str) -> None:
        if self._updating:
            return
        self.form.set_spread(name, self.spread_vars[name].get())
        self.refresh()

    def _units_changed(self) -> None:
        self.form.set_units(self.units_var.get())
        self._updating = True
        try:
            for name in FIELDS:
                self.vars[name].set(self.form.texts[name])
                self.spread_vars[name].set(self.form.spreads[name])
                self.unit_labels[name].configure(text=self.form.unit_of(name))
        finally:
            self._updating = False
        self.refresh()

    def _collision_changed(self) -> None:
        self.form.set_collision(self.collision_var.get())
        self.refresh()

    def _ask_figure(self) -> None:
        path = ask_path(self.root, "Save the throw-speed figure", "pedthrow-case.png",
                        [("PNG image", "*.png")])
        if path:
            self.save_figure(path)

    def _ask_report(self) -> None:
        path = ask_path(self.root, "Save the case report", "pedthrow-report.pdf", REPORT_TYPES)
        if path:
            self.save_report(path)

    def save_report(self, path) -> bool:
        """Write the case report of the current fields to ``path`` (.pdf or .html); the
        outcome is shown under the buttons (no dialog). Returns whether it was written."""
        return written(self.saved_var, lambda: self.form.save_report(
            path, paper=self.paper_var.get(), case_reference=self.case_var.get()),
            busy="writing the report...", root=self.root)

    def save_figure(self, path) -> bool:
        """Write the current case's throw-speed figure to ``path``; the outcome is shown
        beside the button (no dialog). Returns whether it was written."""
        return written(self.saved_var, lambda: self.form.save_figure(path))

    def open_evidence(self):
        """Open (or raise) the evidence panel over this window's fields; returns it."""
        from .evidence_panel import EvidencePanel

        panel = self.evidence_panel
        if panel is None or not panel.root.winfo_exists():
            panel = self.evidence_panel = EvidencePanel(tk.Toplevel(self.root), self.form)
        panel.root.lift()
        return panel

    def close(self) -> None:
        if self._pending_draw is not None:
            self.root.after_cancel(self._pending_draw)
            self._pending_draw = None
        self.root.destroy()

    # -- pictures -----------------------------------------------------------------------
    def _make_canvas(self, frame) -> None:
        """The matplotlib canvas right of the fields (Tk backend of matplotlib)."""
        from matplotlib.backends.backend_tkagg import FigureCanvasTkAgg
        from matplotlib.figure import Figure

        self.figure = Figure(figsize=(4.4, 6.6), dpi=96)
        self.canvas = FigureCanvasTkAgg(self.figure, master=frame)
        self.canvas.get_tk_widget().grid(row=0, column=5, rowspan=len(FIELDS) + 4,
                                         sticky="nsew", padx=(12, 0))
        frame.columnconfigure(5, weight=1)
        for row in range(len(FIELDS) + 4):
            frame.rowconfigure(row, weight=0)

    def _schedule_draw(self) -> None:
        if self.canvas is None:
            return
        if self._pending_draw is not None:
            self.root.after_cancel(self._pending_draw)
        self._pending_draw = self.root.after(REDRAW_DELAY_MS, self.draw_figures)

    def draw_figures(self) -> None:
        """Redraw both pictures for the last result (empty axes while there is no case)."""
        from . import figure

        self._pending_draw = None
        result = self.result
        fig = self.figure
        fig.clear()
        top, bottom = fig.subplots(2, 1, height_ratios=(1.25, 1.0))
        fig.subplots_adjust(left=0.13, right=0.87, top=0.98, bottom=0.07, hspace=0.22)
        units = self.form.units
        rc = result.range_case if result.ok else None
        if result.ok:
            band = None
            if rc is not None:
                band = (rc.speed(rc.result.low), rc.speed(rc.result.high))
            figure.draw_throw_speed(top, result.curves, units,
                                    case=(result.case.speed, result.case.throw), band=band,
                                    band_label="range, 5th-95th percentile",
                                    collision=result.case.collision, title=False)
            top.legend(loc="upper left", frameon=False, fontsize=7)
        else:
            top.text(0.5, 0.5, result.status or "type the throw distance", ha="center",
                     va="center", transform=top.transAxes, fontsize=8, wrap=True)
            top.set_axis_off()
        if rc is not None and rc.result.sample is not None:
            rows = [(f"{q:g}th", rc.speed(v)) for q, v in zip(rc.result.percentiles,
                                                              rc.result.speeds, strict=True)]
            figure.draw_distribution(bottom, rc.speed(rc.result.sample), rows, units,
                                     deterministic=result.case.speed, title=False, bins=50)
        else:
            bottom.text(0.5, 0.5, "no speed range", ha="center", va="center",
                        transform=bottom.transAxes, fontsize=8)
            bottom.set_axis_off()
        for ax in fig.axes:
            ax.tick_params(labelsize=7)
            ax.xaxis.label.set_fontsize(7.5)
            ax.yaxis.label.set_fontsize(7.5)
        self.canvas.draw_idle()

    # -- display ------------------------------------------------------------------------
    def refresh(self):
        """Evaluate the form and show the result; returns the :class:`FormResult`."""
        result = self.form.evaluate()
        for name in FIELDS:
            error = result.errors.get(name)
            self.entries[name].configure(background=_BAD if error else self._normal_bg)
            spread_error = result.spread_errors.get(name)
            self.spread_entries[name].configure(
                background=_BAD if spread_error else self._normal_bg)
            error = error or spread_error
            hint = self.hint_labels[name]
            if error:
                hint.configure(text=error, foreground=_ERROR_FG)
            else:
                hint.configure(text=self.form.preset_hint(name), foreground="")
        self.speed_var.set(result.speed_text and f"v_c0 = {result.speed_text}")
        self.range_var.set(result.range_text and f"range {result.range_text}")
        self.range_note_var.set(result.range_note if result.ok else "")
        for i, cells in enumerate(self.row_vars):
            row = result.rows[i] if i < len(result.rows) else ("", "", "")
            for var, text in zip(cells, row, strict=True):
                var.set(text)
        self.status_var.set(result.status)
        self.root.title(self.form.title(result))
        self.figure_button.state(["!disabled"] if result.ok else ["disabled"])
        self.report_button.state(["!disabled"] if result.range_case is not None
                                 else ["disabled"])
        self.result = result
        self._schedule_draw()
        return result


def _preload_range() -> None:
    import pedthrow.uncertainty  # noqa: F401 - imported for its side effect only


def run(units: str = "km/h") -> int:
    """Open the window and wait until it is closed; returns the exit status.

    SIGINT, SIGTERM and SIGHUP end the window, one line and 128 + the signal's number
    (:mod:`pedthrow_calc.startup`), at the event loop's next look for them (every
    :data:`SIGNAL_LOOK_MS`), not inside whatever Python code runs when the signal arrives:
    raised there, the stop could land in code whose exceptions Python or a library ignores
    (a weak reference's callback, an ``__del__``, both frequent while matplotlib draws), and
    the window would carry on, deaf to any later signal. A report being saved is finished
    first (it is written whole either way)."""
    with deferred():  # a signal waits for look() below; leaving the block raises it
        try:
            root = tk.Tk()
        except tk.TclError as exc:
            import sys

            sys.stderr.write(f"pedthrow window: error: cannot open the window ({exc})\n")
            return 2
        CalculatorWindow(root, units=units)

        def look() -> None:
            if pending_signal() is None:
                root.after(SIGNAL_LOOK_MS, look)
            else:
                root.quit()

        look()
        root.mainloop()
    return 0
