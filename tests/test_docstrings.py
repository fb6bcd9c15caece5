"""The core's shared docstring texts (pedthrow._docstrings): each ``{name}`` line of a
docstring is replaced at import by its text, indented as the line, so that ``__doc__``,
help() and the API reference read whole docstrings; none is left unfilled."""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import textwrap

import pedthrow
import pytest
from pedthrow import _docstrings

PLACEHOLDER = re.compile(r"^[ \t]*\{[a-z_]+\}[ \t]*$", flags=re.MULTILINE)


def _documented():
    """(where, docstring) of every module, function, class, method and property of the core."""
    for info in pkgutil.iter_modules(pedthrow.__path__):
        if info.name == "__main__":
            continue
        module = importlib.import_module(f"pedthrow.{info.name}")
        yield module.__name__, module.__doc__
        for name, obj in vars(module).items():
            if getattr(obj, "__module__", None) != module.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{module.__name__}.{name}", obj.__doc__
            elif inspect.isclass(obj):
                yield f"{module.__name__}.{name}", obj.__doc__
                for attr, member in vars(obj).items():
                    member = getattr(member, "fget", member)
                    if inspect.isfunction(member):
                        yield f"{module.__name__}.{name}.{attr}", member.__doc__


def test_no_docstring_of_the_core_keeps_a_placeholder():
    found = list(_documented())
    assert len(found) > 200  # the walk reaches the modules' functions, classes and methods
    left = [where for where, doc in found if doc and PLACEHOLDER.search(doc)]
    assert not left, f"docstrings with an unfilled {{name}} line: {left}"


def test_the_shared_texts_stand_whole_in_the_docstrings_that_name_them():
    # throw_distance names the model's parameters, errors, Raises and the reference: each
    # text stands in __doc__ as written, indented by the docstring's four blanks
    doc = pedthrow.throw_distance.__doc__
    for name in ("model_parameters", "errors", "raises_domain_error", "references_brach_han"):
        assert textwrap.indent(_docstrings.SHARED[name], "    ") in doc, name
    assert "theta : array_like of float, optional" in pedthrow.vehicle_speed.__doc__
    assert "Searle's equation gives the pedestrian *launch* speed" in (
        pedthrow.searle_max_speed.__doc__)


def test_fill_indents_as_the_line_and_refuses_an_unknown_name():
    fill = _docstrings.filler(mine="first line\n    second, indented")

    def f():
        """Summary.

        Parameters
        ----------
        {mine}
        x: {mine} stays, not a line of its own
        """

    assert fill(f) is f
    assert "        first line\n            second, indented\n" in f.__doc__
    assert "x: {mine} stays" in f.__doc__

    def g():
        """Summary.

        {no_such_text}
        """

    with pytest.raises(KeyError):
        fill(g)

    def h():
        pass

    assert fill(h).__doc__ is None  # python -OO: nothing to fill
