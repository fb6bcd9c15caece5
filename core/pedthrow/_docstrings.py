"""Docstring texts that several public functions share, each written once.

A docstring names a shared text by a line of its own, ``{name}``, indented as the text is to
stand; :func:`fill` puts the text in its place when the module is imported, and
:func:`filler` makes such a decorator that also knows a module's own texts. ``help()``, the
API reference (Sphinx's autodoc reads ``__doc__``) and the doctests see the whole docstring,
the same text as if each function wrote it out.

* ``{model_parameters}`` -- ``collision`` and the model parameters of Eqs 1-10 (theta ... g)
  of :func:`pedthrow.throw_distance`, :func:`pedthrow.throw_components` and
  :func:`pedthrow.vehicle_speed`;
* ``{errors}`` -- the ``errors`` argument of an element-wise function; ``{gravity}`` -- its
  ``g`` where g is an argument of its own;
* ``{raises_domain_error}`` -- the Raises section of an element-wise function, and
  ``{beyond_floating_point}`` -- its sentence on results beyond floating point;
* ``{references_brach_han}`` -- the References section's first entry, the paper.
"""

from __future__ import annotations

import re
import textwrap

SHARED = {
    "model_parameters": """\
collision : {"wrap", "forward"}, default "wrap"
    Preset for every model parameter left as ``None``: adult wrap collision or child
    forward projection (:data:`pedthrow.parameters.PRESETS`, Table 1).
theta : array_like of float, optional
    Launch angle above the road surface, [deg]; -60 <= theta <= 60. Preset: 5.9 (wrap),
    0 (forward).
phi : array_like of float, optional
    Road grade, positive uphill in the direction of travel, [deg]; -90 < phi < 90, with
    ``tan|phi| <= 0.99 f_p``. Preset: 0.
h : array_like of float, optional
    Centre-of-gravity height at launch, measured normal to the road, [m]; 0 <= h <= 5.
    Preset: 1.0 (wrap), 0.4 (forward).
f_p : array_like of float, optional
    Pedestrian-ground drag factor, [-]; > 0, and tan|phi| <= 0.99 f_p. Preset: 0.74.
mu : array_like of float, optional
    Impulse ratio of the ground impact, Eq 9, [-]; >= 0. Default: equal to ``f_p``.
alpha : array_like of float, optional
    Launch speed ratio v_p0 / v'_c0 of Eq 2, [-]; 0 < alpha <= 2. Preset: 1.0.
m_c : array_like of float, optional
    Vehicle mass, [kg]; > 0 and >= m_p. Preset: 1125.
m_p : array_like of float, optional
    Pedestrian mass, [kg]; > 0 and <= m_c. Preset: 65 (wrap), 30 (forward).
x_L : array_like of float or BilinearXL, optional
    Pedestrian travel between the primary and the secondary impact, [m]; >= 0, or a
    speed-dependent :class:`~pedthrow.BilinearXL`. Preset: Fig 3's model (wrap), 0
    (forward).
g : array_like of float, optional
    Acceleration of gravity, [m/s^2]; > 0. Default 9.81, pedthrow's value (the paper gives
    none).""",
    "gravity": """\
g : array_like of float, default 9.81
    Acceleration of gravity, [m/s^2]; > 0 (pedthrow's value; the paper gives none).""",
    "errors": """\
errors : {"raise", "nan", "report"}, default "raise"
    What to do with input outside the domain: raise :class:`~pedthrow.DomainError`; set
    the invalid elements of the result to NaN; or return a :class:`~pedthrow.Report` of
    the result (NaN where invalid) and a :class:`~pedthrow.Reason` per element.""",
    "raises_domain_error": """\
Raises
------
DomainError
    With ``errors="raise"``, for input outside the domain; ``.parameter`` names the input
    to blame and ``.valid`` its valid range. Its subclass :class:`~pedthrow.domain.FormError`
    for input that is not a real number (text, a bool, a date).""",
    "beyond_floating_point": """\
Also where the result is beyond floating point (above 1.8e308, or nonzero
below 2.2e-308) for extreme inputs: the message says so and ``.parameter`` and
``.related`` name the inputs involved.""",
    "references_brach_han": """\
References
----------
.. [1] R. M. Brach and I. Han, "Throw Model for Frontal Pedestrian Collisions", SAE
   Technical Paper 2001-01-0898, 2001. https://doi.org/10.4271/2001-01-0898""",
}
"""The shared texts by name, unindented."""

_PLACE = re.compile(r"^([ \t]*)\{([a-z_]+)\}[ \t]*$", flags=re.MULTILINE)


def filler(**texts):
    """A decorator as :func:`fill` that also knows ``texts``, a module's own shared texts by
    name (unindented), for the docstrings of that module's functions."""
    known = {**SHARED, **texts}

    def fill_docstring(obj):
        if obj.__doc__:  # None under python -OO
            obj.__doc__ = _PLACE.sub(lambda m: textwrap.indent(known[m[2]], m[1]), obj.__doc__)
        return obj

    return fill_docstring


fill = filler()
"""Decorator: ``obj``'s docstring with each ``{name}`` line replaced by ``SHARED[name]``,
indented as the line; an unknown name is a KeyError at import. Returns ``obj``."""
