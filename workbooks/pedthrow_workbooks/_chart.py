"""The templates' charts: a scatter chart laid out one way, its curves (a line down a block's
columns) and its marked points (red circles)."""

from __future__ import annotations

from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.chart.marker import Marker
from openpyxl.chart.shapes import GraphicalProperties
from openpyxl.chart.text import RichText
from openpyxl.drawing.text import CharacterProperties, Paragraph, ParagraphProperties

__all__ = ["scatter_chart", "line", "points", "axis_font"]

LINE_WIDTH = 22000
"""A curve's line width, [EMU]: about 1.7 pt."""
POINT_COLOUR = "C00000"


def scatter_chart(title: str, x_title: str, y_title: str, height: float, width: float, *,
                  line_markers: bool = False) -> ScatterChart:
    """An empty scatter chart (style 13, both axes shown, the legend below) of ``height`` by
    ``width`` [cm]; ``line_markers``, a chart that marks points among its curves: the
    "lineMarker" style, and axis labels small enough to read at print size."""
    chart = ScatterChart()
    chart.title = title
    chart.style = 13
    chart.x_axis.title = x_title
    chart.y_axis.title = y_title
    chart.height, chart.width = height, width
    chart.x_axis.delete = False
    chart.y_axis.delete = False
    chart.legend.position = "b"
    if line_markers:
        chart.scatterStyle = "lineMarker"
        axis_font(chart)
    return chart


def line(ws, rows: tuple[int, int], *, x: int, y: int, title: str, colour: str,
          dash: str | None = None) -> Series:
    """Column ``y`` against column ``x`` of ``ws`` (1-based) over the ``rows`` (first, last):
    a line of ``colour`` without markers, ``dash`` its dash style ("dash", "sysDot")."""
    first, last = rows
    series = Series(Reference(ws, min_col=y, min_row=first, max_row=last),
                    Reference(ws, min_col=x, min_row=first, max_row=last), title=title)
    series.marker = Marker(symbol="none")
    series.smooth = False
    series.graphicalProperties.line.solidFill = colour
    series.graphicalProperties.line.width = LINE_WIDTH
    if dash:
        series.graphicalProperties.line.dashStyle = dash
    return series


def points(values: Reference, xvalues: Reference, title: str, size: int) -> Series:
    """The points (``xvalues``, ``values``) as red circles of ``size`` [pt], no line."""
    series = Series(values, xvalues, title=title)
    series.marker = Marker(symbol="circle", size=size)
    series.marker.graphicalProperties = GraphicalProperties(solidFill=POINT_COLOUR)
    series.marker.graphicalProperties.line.solidFill = POINT_COLOUR
    series.graphicalProperties.line.noFill = True
    return series


def axis_font(chart) -> None:
    """Smaller axis labels, so the chart reads at print size."""
    props = RichText(p=[Paragraph(pPr=ParagraphProperties(defRPr=CharacterProperties(sz=900)),
                                  endParaRPr=CharacterProperties(sz=900))])
    chart.x_axis.txPr = props
    chart.y_axis.txPr = props
