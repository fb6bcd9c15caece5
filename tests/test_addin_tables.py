"""The add-in's functions are registered from their argument tables (udfs._excel): the
decorator applies xlwings' own decorators with the table's names and wizard texts, and
refuses a def whose arguments are not the table's, so the def, its wizard texts and its
engine cannot drift apart (that every function's registration is its engine's table is
tests/test_addin_registration.py's). xlwings' Windows decorators are used as in
tests/test_addin_registration.py (on Linux ``xw.func`` and ``xw.arg`` record nothing)."""

from __future__ import annotations

import pedthrow_xl.udfs as udfs
import pytest
import xlwings
from pedthrow_xl.udfs import CELLS, ONE_CELL, THROW, UNITS
from test_addin_registration import xlwings_udfs  # noqa: F401 -- the fixture


@pytest.fixture
def windows(xlwings_udfs, monkeypatch):  # noqa: F811 -- the imported fixture
    """xlwings' Windows decorators in place of the Linux no-ops, for one test."""
    monkeypatch.setattr(xlwings, "func", xlwings_udfs.xlfunc)
    monkeypatch.setattr(xlwings, "arg", xlwings_udfs.xlarg)


def test_the_decorator_registers_the_tables_names_texts_and_conversion(windows):
    @udfs._excel(THROW, UNITS)
    def F(throw, units=None):
        "One line."

    info = F.__xlfunc__
    assert [a["name"] for a in info["args"]] == ["throw", "units"]
    assert [a["doc"] for a in info["args"]] == [THROW.doc, UNITS.doc]
    assert all(a["options"] == CELLS for a in info["args"])
    assert info["category"] == udfs.CATEGORY

    @udfs._excel(UNITS, cells=ONE_CELL)
    def G(units=None):
        "One line."

    assert G.__xlfunc__["args"][0]["options"] == ONE_CELL


@pytest.mark.parametrize("table", [(UNITS, THROW), (THROW,), (THROW, UNITS, UNITS)])
def test_a_def_whose_arguments_are_not_its_tables_is_refused(windows, table):
    with pytest.raises(TypeError, match="not those of its table"):
        @udfs._excel(*table)
        def F(throw, units=None):
            "One line."

