"""Parameter sets of the paper: Table 1's defaults, collision-type presets and Table 2.

Every default names its source. Where the paper gives a range rather than a number, the
preset takes the paper's stated average and says so (docs/model.md, 'Table 1 and the
presets').

========  ==========================  ==========================  =============================
symbol    adult ``"wrap"``            child ``"forward"``         source
========  ==========================  ==========================  =============================
theta     5.9 deg                     0 deg                       wrap: the paper's average
                                                                  fitted launch angle of the
                                                                  adult/reconstruction rows of
                                                                  Table 2 only (7.3, 5.4, 5.8,
                                                                  5.0 deg); forward: Table 1
phi       0 deg                       0 deg                       Table 1
h         1.0 m                       0.4 m                       Table 1
f_p       0.74                        0.74                        Table 1 gives 0.7 <= f_p <= 0.8;
                                                                  0.74 is Hill's data corrected
                                                                  for impact (Eq 21, Discussion)
mu        = f_p                       = f_p                       Table 1
alpha     1.0                         1.0                         Table 1 (fits to child dummies
                                                                  gave 1.2-1.3, Table 2)
m_c       1125 kg                     1125 kg                     Table 1
m_p       65 kg                       30 kg                       Table 1
x_L       bilinear (Fig 3)            0 m                         Table 1, Fig 3
a_2       0.5 g                       0.5 g                       Table 1, read in g
                                                                  (docs/model.md, 'a_2 is a
                                                                  deceleration in g')
g         9.81 m/s^2                  9.81 m/s^2                  pedthrow's value; the paper
                                                                  gives none
========  ==========================  ==========================  =============================
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

from ._docstrings import fill
from .domain import V_MAX, DomainError
from .secondary_impact import BILINEAR_WRAP, BilinearXL

__all__ = [
    "G",
    "V_MAX",
    "COLLISION_TYPES",
    "TABLE_1",
    "PRESETS",
    "TABLE_2",
    "Table2Row",
    "resolve_parameters",
]

G = 9.81
"""Acceleration of gravity, [m/s^2]: pedthrow's value, the default of every ``g``. The paper
gives no value of g (docs/model.md, 'Table 1 and the presets')."""

COLLISION_TYPES = ("wrap", "forward")

# V_MAX, the largest speed the core accepts, is defined with the rest of the domain.

TABLE_1 = MappingProxyType(
    {
        "alpha": 1.0,
        "theta_forward": 0.0,
        "phi": 0.0,
        "mu": "f_p",
        "a_2": 0.5,
        "f_p_range": (0.7, 0.8),
        "h_adult": 1.0,
        "h_child": 0.4,
        "m_c": 1125.0,
        "m_p_adult": 65.0,
        "m_p_child": 30.0,
        "x_L_forward": 0.0,
        "x_L_wrap": "Fig 3",
    }
)
"""Table 1 of the paper, "Default values of Model Parameters", as printed (a_2 without a
unit: it is read in g)."""

PRESETS = MappingProxyType(
    {
        "wrap": MappingProxyType(
            {
                "theta": 5.9,
                "phi": 0.0,
                "h": 1.0,
                "f_p": 0.74,
                "mu": None,
                "alpha": 1.0,
                "m_c": 1125.0,
                "m_p": 65.0,
                "x_L": BILINEAR_WRAP,
                "g": G,
            }
        ),
        "forward": MappingProxyType(
            {
                "theta": 0.0,
                "phi": 0.0,
                "h": 0.4,
                "f_p": 0.74,
                "mu": None,
                "alpha": 1.0,
                "m_c": 1125.0,
                "m_p": 30.0,
                "x_L": 0.0,
                "g": G,
            }
        ),
    }
)
"""Model parameters of the two collision types the paper treats, ``"wrap"`` (adult) and
``"forward"`` (child forward projection), with their sources in the module table."""

MODEL_PARAMETERS = ("theta", "phi", "h", "f_p", "mu", "alpha", "m_c", "m_p", "x_L", "g")


def resolve_parameters(collision: str = "wrap", **given):
    """The model parameters of a call: those given, the ``collision`` preset for the rest.

    Parameters
    ----------
    collision : {"wrap", "forward"}, default "wrap"
        The preset (:data:`PRESETS`) of every parameter not given or given as ``None``.
    **given
        Model parameters by name: theta, phi, h, f_p, mu, alpha, m_c, m_p, x_L, g (units and
        ranges as in :func:`pedthrow.throw_distance`; not checked here). ``mu`` left as
        ``None`` becomes ``f_p`` (Table 1: mu = f_p).

    Returns
    -------
    dict
        Every model parameter by name.

    Raises
    ------
    DomainError
        For an unknown ``collision`` (``.parameter`` is ``"collision"``).
    TypeError
        For a keyword that is not a model parameter.

    Examples
    --------
    >>> from pedthrow import resolve_parameters
    >>> p = resolve_parameters("forward", h=0.5)
    >>> p["h"], p["theta"], p["m_p"], p["mu"]
    (0.5, 0.0, 30.0, 0.74)
    """
    if collision not in PRESETS:
        raise DomainError(f"collision must be one of {COLLISION_TYPES!r}, got {collision!r}",
                          parameter="collision", value=collision,
                          valid=", ".join(COLLISION_TYPES))
    unknown = set(given) - set(MODEL_PARAMETERS)
    if unknown:
        raise TypeError(f"unknown model parameter(s): {', '.join(sorted(unknown))}")
    params = dict(PRESETS[collision])
    for name, value in given.items():
        if value is not None:
            params[name] = value
    if params["mu"] is None:
        params["mu"] = params["f_p"]
    return params


@dataclass(frozen=True)
@fill
class Table2Row:
    """One row of Table 2 as printed: the parameters fitted to one data set and A, B of Eq 17.

    The text prints Table 2 without a caption; its columns are the data source, the
    experimental conditions, f_eq (Eq 13), the fitted or default f_p, theta, alpha and h, and
    the reconstruction coefficients A and B (Eqs 17-18). :data:`TABLE_2` holds the 14 rows.

    Attributes
    ----------
    source : str
        The data set's author, e.g. ``"Dettinger"``.
    conditions : str
        ``"adult/reconstruction"``, ``"adult/dummy/wrap"`` or ``"child/forward projection"``.
    f_eq : float
        Throw-distance drag index of the data set, Eq 13, [-].
    f_p : float
        Pedestrian-ground drag factor, [-] (fitted, at a bound of 0.7-0.8).
    theta : float
        Launch angle, [deg] (fitted for wrap rows, 0 for forward rows).
    alpha : float
        Launch speed ratio, [-] (1.0 for wrap rows; fitted for forward rows and printed rounded
        to one decimal).
    h : float
        Centre-of-gravity height at launch, [m] (Table 1's default).
    A : float
        Printed coefficient A of Eq 18, [m^0.5/s].
    B : float
        Printed coefficient B = x_L + f_p h of Eq 16, [m]; includes a mean x_L over the data set
        that the paper does not give.

    Notes
    -----
    The wrap rows' A reproduces to +-0.01 with Eqs 15 and 18 (m_c = 1125 kg, m_p = 65 kg); the
    forward rows' A only with the unrounded alpha, about 1.34, 1.21 and 1.23 (docs/model.md,
    'Table 2: the forward rows and the rounding of alpha').

    {references_brach_han}

    Examples
    --------
    >>> from pedthrow import TABLE_2
    >>> row = TABLE_2[0]
    >>> row.key, row.collision, row.theta, row.A
    ('dettinger-adult/reconstruction', 'wrap', 7.3, 3.83)
    """

    source: str
    conditions: str
    f_eq: float
    f_p: float
    theta: float
    alpha: float
    h: float
    A: float
    B: float

    @property
    def collision(self) -> str:
        """The collision type of the row, ``"wrap"`` or ``"forward"``."""
        return "forward" if "forward" in self.conditions else "wrap"

    @property
    def key(self) -> str:
        """Short unique key, e.g. ``"kramer-adult/dummy/wrap"``."""
        return f"{self.source.lower()}-{self.conditions}"

    def parameters(self, x_L: float | BilinearXL | None = None) -> dict:
        """Model parameters of this row: its fitted values, Table 1's defaults for the rest.

        Parameters
        ----------
        x_L : float or BilinearXL, optional
            x_L to use instead of the default: Fig 3's model for wrap rows, 0 for forward rows,
            [m].

        Returns
        -------
        dict
            Every model parameter, for ``throw_distance(v, **row.parameters())``: m_p 65 kg
            (adult) or 30 kg (child), m_c 1125 kg, mu = f_p.

        Examples
        --------
        >>> from pedthrow import TABLE_2, throw_distance
        >>> p = TABLE_2[-1].parameters()                 # Sturtz, child/forward projection
        >>> p["m_p"], p["alpha"], p["x_L"]
        (30.0, 1.2, 0.0)
        >>> round(throw_distance(10.0, collision="forward", **p), 2)   # this row's curve at 10 m/s
        9.02
        """
        return resolve_parameters(
            self.collision,
            f_p=self.f_p,
            theta=self.theta,
            alpha=self.alpha,
            h=self.h,
            x_L=x_L,
        )


def _row(source, conditions, f_eq, f_p, theta, alpha, h, A, B):
    return Table2Row(source, conditions, f_eq, f_p, theta, alpha, h, A, B)


TABLE_2 = (
    _row("Dettinger", "adult/reconstruction", 0.70, 0.8, 7.3, 1.0, 1.0, 3.83, 2.05),
    _row("Hill", "adult/reconstruction", 0.64, 0.7, 5.4, 1.0, 1.0, 3.70, 1.86),
    _row("Kramer", "adult/reconstruction", 0.65, 0.8, 5.8, 1.0, 1.0, 3.89, 1.66),
    _row("Sturtz", "adult/reconstruction", 0.68, 0.8, 5.0, 1.0, 1.0, 3.93, 1.68),
    _row("Kramer", "adult/dummy/wrap", 0.60, 0.7, 5.2, 1.0, 1.0, 3.70, 1.52),
    _row("Kuhnel", "adult/dummy/wrap", 0.68, 0.8, 4.5, 1.0, 1.0, 3.95, 1.79),
    _row("Lucchini", "adult/dummy/wrap", 0.59, 0.8, 13.1, 1.0, 1.0, 3.63, 1.76),
    _row("Schneider", "adult/dummy/wrap", 0.74, 0.8, 4.2, 1.0, 1.0, 3.97, 1.97),
    _row("Severy", "adult/dummy/wrap", 0.63, 0.8, 9.7, 1.0, 1.0, 3.74, 1.80),
    _row("Stcherbatcheff", "adult/dummy/wrap", 0.42, 0.7, 35.0, 1.0, 1.0, 3.21, 1.38),
    _row("Wood", "adult/dummy/wrap", 0.50, 0.7, 24.9, 1.0, 1.0, 3.26, 1.83),
    _row("Lucchini", "child/forward projection", 0.46, 0.8, 0.0, 1.3, 0.4, 3.04, 0.32),
    _row("Severy", "child/forward projection", 0.57, 0.8, 0.0, 1.2, 0.4, 3.37, 0.32),
    _row("Sturtz", "child/forward projection", 0.55, 0.8, 0.0, 1.2, 0.4, 3.30, 0.32),
)
"""Table 2 as printed, row by row: 4 adult/reconstruction, 7 adult/dummy/wrap and 3
child/forward projection rows (:class:`Table2Row`)."""
