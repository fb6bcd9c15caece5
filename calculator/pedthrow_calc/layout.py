"""The report's layout: a document of blocks (headings, paragraphs, tables, figures,
equations), set as a PDF by fpdf2 or written as one HTML file.

:mod:`pedthrow_calc.report` says *what* the report holds as a list of blocks; this module
says how it looks. fpdf2 wraps the text, breaks the pages (a table's header repeats on the
next page) and embeds the fonts (DejaVu Sans, matplotlib's own, subset with a Unicode map, so
that the text can be searched and copied) and the figures (matplotlib's SVG, as vectors, its
text kept as text). Equations are matplotlib's mathtext, as vector outlines. The HTML form
has the same blocks, its figures as embedded PNG.

The PDF is reproducible: the same blocks give the same bytes but for the creation date given.
"""

from __future__ import annotations

import base64
import functools
import html
import io
import logging
import unicodedata
from dataclasses import dataclass, field

__all__ = ["Heading", "Paragraph", "Bullets", "Table", "Figure", "Equations", "KeyValues",
           "Headline", "pdf_bytes", "html_text", "unrenderable"]

ACCENT = (31, 59, 90)  # the headings' blue, #1f3b5a
SHADE = (242, 242, 242)


@dataclass
class Heading:
    text: str


@dataclass
class Paragraph:
    text: str
    size: float = 7.6
    grey: int = 51  # 0 black .. 255 white
    bold: bool = False


@dataclass
class Bullets:
    items: list
    size: float = 7.9


@dataclass
class Table:
    """``widths`` relative; ``aligns`` "left"/"right" per column; ``header`` None for none."""

    header: list | None
    rows: list
    widths: list
    aligns: list | None = None
    size: float = 7.4
    numeric: tuple = ()  # the HTML form's right-aligned columns


@dataclass
class Figure:
    """A matplotlib figure drawn by ``draw(fig)`` at ``width`` x ``height`` inches."""

    draw: object
    width: float
    height: float
    caption: str = ""
    alt: str = ""


@dataclass
class Equations:
    """Rows (number, mathtext, what it is)."""

    rows: list


@dataclass
class KeyValues:
    """The shaded header box: (label, value) rows."""

    rows: list


@dataclass
class Headline:
    """The answer in large type: (text, size, bold, colour) parts on one line."""

    parts: list = field(default_factory=list)


# ------------------------------------------------------------------ figures

def _svg(draw, width: float, height: float, *, tight: bool = False) -> bytes:
    from matplotlib.backends.backend_svg import FigureCanvasSVG
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=(width, height))
    FigureCanvasSVG(fig)
    draw(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None, "Creator": None},
                **({"bbox_inches": "tight", "pad_inches": 0.02} if tight else {}))
    return buffer.getvalue()


def _png(draw, width: float, height: float) -> str:
    """A figure drawn by ``draw(fig)`` as a base64 PNG for an <img> (150 dpi)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=(width, height), dpi=150)
    FigureCanvasAgg(fig)
    draw(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", metadata={"Software": None})
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _math(text: str, size: float):
    def draw(fig):
        fig.text(0.0, 0.0, text, fontsize=size)
    return draw


_EQUATION_RC = ("font.", "mathtext.", "text.", "svg.", "path.", "figure.", "savefig.")
"""The matplotlib settings an equation's SVG depends on (the key of its cache)."""


def _equation_svg(math_text: str) -> bytes:
    """One equation at 9 pt as SVG, its glyphs as outlines. Drawn once a process for each
    text and settings: every report carries the same equations page (rendering it took half
    of a report's time)."""
    import matplotlib

    rc = matplotlib.rcParams
    return _drawn_equation(math_text, repr(sorted(
        (k, rc[k]) for k in rc if k.startswith(_EQUATION_RC) and k != "svg.fonttype")))


@functools.lru_cache(maxsize=256)
def _drawn_equation(math_text: str, settings: str) -> bytes:  # noqa: ARG001 - the key
    import matplotlib

    with matplotlib.rc_context({"svg.fonttype": "path"}):
        return _svg(_math(math_text, 9.0), 0.1, 0.1, tight=True)


# ------------------------------------------------------------------ PDF


def _fonts():
    from matplotlib import font_manager

    def find(**kw):
        prop = font_manager.FontProperties(family="DejaVu Sans", **kw)
        return font_manager.findfont(prop, fallback_to_default=False)

    return {"": find(), "B": find(weight="bold"), "I": find(style="oblique"),
            "BI": find(weight="bold", style="oblique")}


@functools.cache
def _glyphs() -> frozenset[int]:
    """The code points the report's font (DejaVu Sans, regular) has a glyph for."""
    from matplotlib import ft2font

    return frozenset(ft2font.FT2Font(_fonts()[""]).get_charmap())


def unrenderable(text: str) -> list[str]:
    """The characters of ``text`` the report cannot set, each once, in order: those DejaVu
    Sans has no glyph for (CJK, for one), which would be boxes, and those written right to
    left (Hebrew, Arabic), which fpdf2, setting text left to right without shaping, would
    print reversed and unjoined."""
    glyphs = _glyphs()
    bad = [c for c in text if ord(c) not in glyphs or
           unicodedata.bidirectional(c) in ("R", "AL")]
    return list(dict.fromkeys(bad))


def _https_refused():
    """Let fpdf2 import on a Python without TLS. fpdf2's image parser defines its https
    handler and connection at import, as subclasses of ``urllib.request.HTTPSHandler`` and
    ``http.client.HTTPSConnection``, which Python defines only where its ssl module loads. The
    frozen calculator is built without OpenSSL (5 MB of the folder, and no command goes on the
    network; build/pedthrow.spec): there both are given as classes that refuse to connect, so
    an https address (which the report never gives fpdf2: its figures are in memory) fails
    with this error instead of fpdf2 failing to import. Where Python has ssl, nothing
    changes."""
    import http.client
    import urllib.error
    import urllib.request

    if hasattr(http.client, "HTTPSConnection") and hasattr(urllib.request, "HTTPSHandler"):
        return
    reason = "this pedthrow has no TLS (no ssl module): it opens no https address"

    class HTTPSConnection(http.client.HTTPConnection):
        default_port = http.client.HTTPS_PORT

        def connect(self):
            raise OSError(reason)

    class HTTPSHandler(urllib.request.AbstractHTTPHandler):
        def https_open(self, req):
            raise urllib.error.URLError(reason)

    http.client.HTTPSConnection = HTTPSConnection
    urllib.request.HTTPSHandler = HTTPSHandler


def pdf_bytes(blocks, *, size_mm, metadata: dict, footer: str, date, identity: str) -> bytes:
    """The PDF of ``blocks`` on pages of ``size_mm`` (width, height), with ``metadata``
    (title, subject, keywords, creator), ``footer`` on every page and ``date`` as its
    creation date; its file identifier is a digest of ``identity`` (what makes the document
    what it is), so that the file differs from another of the same content only in its
    date."""
    import hashlib

    import matplotlib

    _https_refused()
    from fpdf import FPDF

    class Document(FPDF):
        def file_id(self):
            digest = hashlib.sha256(identity.encode("utf-8")).hexdigest()[:32].upper()
            return f"<{digest}><{digest}>"

        def footer(self):
            self.set_y(-11)
            self.set_font("DejaVu Sans", "", 7)
            self.set_text_color(102)
            self.cell(0, 4, footer, align="L")
            self.set_x(self.l_margin)
            self.cell(0, 4, f"page {self.page_no()} of {{nb}}", align="R")

    pdf = Document(unit="mm", format=tuple(size_mm))
    pdf.set_margins(19, 19, 19)
    pdf.set_auto_page_break(True, margin=19)
    pdf.set_creation_date(date)
    pdf.set_title(metadata["title"])
    pdf.set_subject(metadata["subject"])
    pdf.set_keywords(metadata["keywords"])
    pdf.set_creator(metadata["creator"])
    pdf.set_producer(metadata["creator"])
    for style, path in _fonts().items():
        pdf.add_font("DejaVu Sans", style, path)
    pdf.add_page()
    svg_log = logging.getLogger("fpdf.svg")
    level = svg_log.level
    svg_log.setLevel(logging.ERROR)  # matplotlib's <metadata> element, which fpdf2 skips
    try:
        with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "pedthrow"}):
            for block in blocks:
                _PDF[type(block)](pdf, block)
    finally:
        svg_log.setLevel(level)
    missing = sorted({chr(c) for font in pdf.fonts.values()
                      for c in getattr(font, "missing_glyphs", ())})
    if missing:  # text the checks before let through: no boxes, and no warning on stderr
        raise ValueError("the report's font (DejaVu Sans) cannot set "
                         + ", ".join(f"U+{ord(c):04X}" for c in missing[:8]))
    return bytes(pdf.output())


def _text(pdf, size: float, *, bold=False, grey=0, color=None):
    pdf.set_font("DejaVu Sans", "B" if bold else "", size)
    if color is not None:
        pdf.set_text_color(*color)
    else:
        pdf.set_text_color(grey)


def _lh(size: float) -> float:
    return size * 1.38 * 25.4 / 72.0  # [mm]


def _need(pdf, height: float) -> None:
    if pdf.get_y() + height > pdf.page_break_trigger:
        pdf.add_page()


def _pdf_heading(pdf, b: Heading):
    _need(pdf, 20)  # never a heading alone at a page's end
    pdf.ln(3)
    _text(pdf, 11.5, bold=True, color=ACCENT)
    pdf.cell(0, _lh(11.5), b.text, new_x="LMARGIN", new_y="NEXT")
    pdf.set_draw_color(*ACCENT)
    pdf.set_line_width(0.2)
    pdf.line(pdf.l_margin, pdf.get_y(), pdf.w - pdf.r_margin, pdf.get_y())
    pdf.ln(1.5)


def _pdf_paragraph(pdf, b: Paragraph):
    _text(pdf, b.size, bold=b.bold, grey=b.grey)
    pdf.multi_cell(0, _lh(b.size), b.text, align="L", new_x="LMARGIN", new_y="NEXT")
    pdf.ln(1.2)


def _pdf_bullets(pdf, b: Bullets):
    _text(pdf, b.size)
    for item in b.items:
        _need(pdf, 2 * _lh(b.size))
        pdf.cell(4.5, _lh(b.size), "•")
        pdf.multi_cell(0, _lh(b.size), item, align="L", new_x="LMARGIN", new_y="NEXT")
        pdf.ln(0.9)


def _pdf_table(pdf, b: Table):
    from fpdf.enums import TableCellFillMode, VAlign
    from fpdf.fonts import FontFace

    aligns = [a.upper() for a in (b.aligns or ["left"] * len(b.widths))]
    _text(pdf, b.size)
    pdf.set_draw_color(150)
    pdf.set_line_width(0.1)
    with pdf.table(col_widths=tuple(b.widths), text_align=tuple(aligns),
                   first_row_as_headings=b.header is not None, repeat_headings=1,
                   borders_layout="HORIZONTAL_LINES", cell_fill_color=SHADE,
                   cell_fill_mode=TableCellFillMode.ROWS, line_height=_lh(b.size),
                   padding=(0.5, 0.8), v_align=VAlign.T,
                   headings_style=FontFace(emphasis="BOLD", fill_color=(255, 255, 255))
                   ) as table:
        for row in ([b.header] if b.header is not None else []) + list(b.rows):
            table.row([str(cell) for cell in row])
    pdf.ln(2)


def _image(pdf, svg: bytes, **where) -> None:
    """An SVG at ``where``, drawn in black: fpdf2 fills what the SVG leaves unset with the
    current colours."""
    pdf.set_fill_color(0)
    pdf.set_draw_color(0)
    pdf.set_text_color(0)
    pdf.image(io.BytesIO(svg), **where)


def _pdf_figure(pdf, b: Figure):
    width = pdf.w - pdf.l_margin - pdf.r_margin
    height = width * b.height / b.width
    _need(pdf, height + 2)
    _image(pdf, _svg(b.draw, b.width, b.height), x=pdf.l_margin, w=width, h=height)
    if b.caption:
        _pdf_paragraph(pdf, Paragraph(b.caption))


def _pdf_equations(pdf, b: Equations):
    import re


    for number, math_text, what in b.rows:
        svg = _equation_svg(math_text)
        # at its own size (pt), so that every equation's type is 9 pt
        size = re.search(rb'width="([0-9.]+)pt" height="([0-9.]+)pt"', svg)
        w, h = (float(x) * 25.4 / 72.0 for x in size.groups())
        height = max(h + 1.5, 5.0)
        _need(pdf, height + 1)
        y = pdf.get_y()
        _text(pdf, 8.0, grey=77)
        label = f"({number})" if number[0].isdigit() else number
        pdf.set_xy(pdf.l_margin, y + height / 2 - 2)
        pdf.cell(14, 4, label)
        _text(pdf, 7.2, grey=77)
        pdf.set_xy(pdf.w - pdf.r_margin - 62, y + height / 2 - 2)
        pdf.multi_cell(62, 3.2, what, align="R")
        _image(pdf, svg, x=pdf.l_margin + 15, y=y + (height - h) / 2, w=w, h=h)
        pdf.set_xy(pdf.l_margin, y + height)
    pdf.ln(1)


def _pdf_key_values(pdf, b: KeyValues):
    lh = _lh(8.5)
    top = pdf.get_y()
    pdf.set_fill_color(238, 242, 246)
    pdf.rect(pdf.l_margin, top, pdf.w - pdf.l_margin - pdf.r_margin, len(b.rows) * lh + 2,
             style="F")
    pdf.set_y(top + 1)
    for label, value in b.rows:
        _text(pdf, 8.5, bold=True)
        pdf.set_x(pdf.l_margin + 2.5)
        pdf.cell(27, lh, label)
        _text(pdf, 8.5)
        pdf.cell(0, lh, value, new_x="LMARGIN", new_y="NEXT")
    pdf.ln(3)


def _pdf_headline(pdf, b: Headline):
    height = max(_lh(size) for _, size, _, _ in b.parts)
    right = pdf.w - pdf.r_margin
    for i, (text, size, bold, color) in enumerate(b.parts):
        _text(pdf, size, bold=bold, color=color)
        width = pdf.get_string_width(text) + 6
        if i and pdf.get_x() + width - 6 > right:  # the next line, not past the margin
            pdf.ln(height)
        pdf.cell(min(width, right - pdf.get_x()), height, text)
    pdf.ln(height + 1.5)


_PDF = {Heading: _pdf_heading, Paragraph: _pdf_paragraph, Bullets: _pdf_bullets,
        Table: _pdf_table, Figure: _pdf_figure, Equations: _pdf_equations,
        KeyValues: _pdf_key_values, Headline: _pdf_headline}


# ------------------------------------------------------------------ HTML

_CSS = """
body { font-family: "DejaVu Sans", Arial, sans-serif; font-size: 10pt; max-width: 52em;
       margin: 2em auto; color: #111; }
h1 { font-size: 16pt; color: #1f3b5a; margin-bottom: 0.2em; }
h2 { font-size: 12pt; color: #1f3b5a; border-bottom: 1px solid #1f3b5a; margin-top: 1.5em; }
table { border-collapse: collapse; margin: 0.5em 0; width: 100%; }
th, td { text-align: left; padding: 2px 6px; vertical-align: top; font-size: 9pt; }
th { border-bottom: 1px solid #555; }
tr:nth-child(even) td { background: #f2f2f2; }
td.num { text-align: right; white-space: nowrap; }
.header td { background: #eef2f6; }
.answer { font-size: 13pt; font-weight: bold; }
.small { font-size: 8.5pt; color: #333; }
img { max-width: 100%; }
code { font-size: 8pt; }
"""


def _html_table(b: Table) -> str:
    out = ["<table>"]
    if b.header:
        out.append("<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in b.header) + "</tr>")
    for row in b.rows:
        cells = []
        for j, cell in enumerate(row):
            cls = ' class="num"' if j in b.numeric else ""
            cells.append(f"<td{cls}>{html.escape(str(cell))}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def _html_equations(b: Equations) -> str:
    def draw(fig):
        n = len(b.rows)
        for i, (number, math_text, what) in enumerate(b.rows):
            y = 1.0 - (i + 0.6) / n
            fig.text(0.01, y, f"({number})" if number[0].isdigit() else number, fontsize=8,
                     color="0.3", va="center")
            fig.text(0.1, y, math_text, fontsize=9, va="center")
            fig.text(0.99, y, what, fontsize=7, color="0.3", va="center", ha="right")

    return (f'<p><img alt="the equations of the model" '
            f'src="data:image/png;base64,{_png(draw, 6.8, 0.42 * len(b.rows))}"></p>')


def _html_block(block) -> str:
    esc = html.escape
    if isinstance(block, Heading):
        return f"<h2>{esc(block.text)}</h2>"
    if isinstance(block, Paragraph):
        text = f"<b>{esc(block.text)}</b>" if block.bold else esc(block.text)
        return f'<p class="small">{text}</p>' if not block.bold else f"<p>{text}</p>"
    if isinstance(block, Bullets):
        return "<ul>" + "".join(f"<li>{esc(i)}</li>" for i in block.items) + "</ul>"
    if isinstance(block, Table):
        return _html_table(block)
    if isinstance(block, Figure):
        return (f'<p><img alt="{esc(block.alt)}" src="data:image/png;base64,'
                f'{_png(block.draw, block.width, block.height)}"></p>'
                + (f'\n<p class="small">{esc(block.caption)}</p>' if block.caption else ""))
    if isinstance(block, Equations):
        return _html_equations(block)
    if isinstance(block, KeyValues):
        return '<table class="header">' + "".join(
            f"<tr><td><b>{esc(k)}</b></td><td>{esc(v)}</td></tr>" for k, v in block.rows
        ) + "</table>"
    if isinstance(block, Headline):
        return f'<p class="answer">{esc(": ".join(p[0] for p in block.parts[:2]))}, ' + \
            f"{esc(', '.join(p[0] for p in block.parts[2:]))}</p>"
    raise TypeError(f"no HTML for {type(block).__name__}")


def html_text(blocks, *, title: str, heading: str, subtitle: str, generator: str,
              footer: str) -> str:
    """One HTML file of ``blocks``, its figures embedded as PNG."""
    esc = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{esc(title)}</title>",
        f'<meta name="generator" content="{esc(generator)}">',
        f"<style>{_CSS}</style></head><body>",
        f"<h1>{esc(heading)}</h1>",
        f'<p class="small">{esc(subtitle)}</p>',
        *(_html_block(b) for b in blocks),
        f'<p class="small">{esc(footer)}</p>',
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"
