"""Native Excel formula text for the closed forms of Brach & Han (2001).

These are the workbooks' independent twin of the add-in: the one place in pedthrow where an
equation is written a second time, on purpose, in built-in spreadsheet functions only (SQRT,
SIN, COS, RADIANS, MAX, MIN, IF, NA, ...), so that a workbook computes without the add-in
and the two columns check each other. Every function here returns formula *text* (without
the leading ``=``); the arguments are cell references or defined names, in SI units
(m/s, m, kg) with angles in degrees.

* :func:`throw_expr` -- Eqs 1-10 with the road grade and the Coulomb limit of Eq 9
  (``MAX(v_pRx - mu |v_pRy|, 0)``); ``#N/A`` where the body would land moving backwards
  (steep uphill at low speed), a case the core handles and the closed form does not.
* :func:`eq17_speed_expr` -- Eq 17 (with Eqs 15, 16, 18) solved for the speed, with the
  bilinear x_L of Fig 3 solved piecewise (a quadratic on the ramp). Exact only for
  phi = 0, mu = f_p and a body that slides after ground impact: :func:`closed_form_expr`
  tests those conditions, and the workbook shows ``#N/A`` outside them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = [
    "Params",
    "throw_expr",
    "a_p_expr",
    "a_expr",
    "eq17_speed_expr",
    "sliding_expr",
    "closed_form_expr",
    "components_exprs",
    "shortest_eq17_throw_expr",
    "x_l_expr",
    "unit_factor_expr",
    "launch_ratio_expr",
]


@dataclass(frozen=True)
class Params:
    """References (cell addresses or defined names) to the SI model parameters.

    ``fig3`` is a reference to TRUE/FALSE: TRUE for the speed-dependent x_L of Fig 3
    (then ``x1, x2, v1, v2`` are used), FALSE for the constant ``x_l``.
    """

    theta: str
    phi: str
    h: str
    f_p: str
    mu: str
    alpha: str
    m_c: str
    m_p: str
    g: str
    fig3: str
    x_l: str
    x1: str
    x2: str
    v1: str
    v2: str
    # Optional references to precomputed cells (shorter formulas): the launch ratio
    # alpha m_c / (m_c + m_p) of Eqs 2-3 and the sines and cosines of theta and phi.
    k: str | None = None
    sin_theta: str | None = None
    cos_theta: str | None = None
    sin_phi: str | None = None
    cos_phi: str | None = None

    def trig(self) -> tuple[str, str, str, str]:
        return (
            self.sin_theta or _sin(self.theta),
            self.cos_theta or _cos(self.theta),
            self.sin_phi or _sin(self.phi),
            self.cos_phi or _cos(self.phi),
        )

    def with_(self, **changes) -> Params:
        return replace(self, **changes)


def _sin(angle: str) -> str:
    return f"SIN(RADIANS({angle}))"


def _cos(angle: str) -> str:
    return f"COS(RADIANS({angle}))"


def launch_speed_expr(v: str, p: Params) -> str:
    """v_p0 = alpha m_c / (m_c + m_p) v_c0, Eqs 2-3."""
    return f"({launch_ratio_expr(p) if p.k is None else p.k}*{v})"


def launch_ratio_expr(p: Params) -> str:
    """alpha m_c / (m_c + m_p), Eqs 2-3."""
    return f"({p.alpha}*{p.m_c}/({p.m_c}+{p.m_p}))"


def x_l_expr(v: str, p: Params) -> str:
    """x_L at vehicle speed v: Fig 3 (flat, ramp, flat) or the constant."""
    ramp = f"({p.x1}+({p.x2}-{p.x1})/({p.v2}-{p.v1})*(MIN(MAX({v},{p.v1}),{p.v2})-{p.v1}))"
    return f"IF({p.fig3},{ramp},{p.x_l})"


def components_exprs(v: str, p: Params, *, w: str | None = None, t_r: str | None = None,
                     v_rx: str | None = None) -> dict[str, str]:
    """Each intermediate of Eqs 2-10 as an expression of the speed reference ``v``.

    ``w`` (|v_pRy|), ``t_r`` and ``v_rx`` may name cells that already hold those
    intermediates (SI), which keeps long tables short."""
    vp = launch_speed_expr(v, p)
    st, ct, sp, cp = p.trig()
    w = w or f"SQRT(({vp}*{st})^2+2*{p.g}*{p.h}*{cp})"  # |v_pRy|, Eq 7
    t_r = t_r or f"(({vp}*{st}+{w})/({p.g}*{cp}))"  # Eq 5
    r = f"(({vp}*{ct}-0.5*{p.g}*{sp}*{t_r})*{t_r})"  # Eq 4
    v_rx = v_rx or f"({vp}*{ct}-{p.g}*{sp}*{t_r})"  # Eq 6
    v_rx_after = f"MAX({v_rx}-{p.mu}*{w},0)"  # Eqs 8-9, Coulomb limit
    s = f"({v_rx_after}^2/(2*{p.g}*({p.f_p}*{cp}+{sp})))"  # Eq 10
    return {
        "v_p0": vp,
        "v_pRy_abs": w,
        "t_R": t_r,
        "R": r,
        "v_pRx": v_rx,
        "v_pRx_prime": v_rx_after,
        "s": s,
        "x_L": x_l_expr(v, p),
    }


def throw_expr(v: str, p: Params, **parts: str) -> str:
    """s_p = x_L + R + s, Eqs 1-10 (SI); #N/A where the body lands moving backwards.
    ``parts``: see :func:`components_exprs`."""
    c = components_exprs(v, p, **parts)
    return f"IF({c['v_pRx']}<0,NA(),{c['x_L']}+{c['R']}+{c['s']})"


def a_p_expr(p: Params) -> str:
    """A_p of Eq 15, [sqrt(m)/s]."""
    f = p.f_p
    st, ct, _, _ = p.trig()
    return f"SQRT(2*{f}*{p.g}/({f}^2*{st}^2+{f}*SIN(2*RADIANS({p.theta}))+{ct}^2))"


def a_expr(p: Params) -> str:
    """A of Eq 18, [sqrt(m)/s]."""
    return f"({a_p_expr(p)}*({p.m_c}+{p.m_p})/({p.alpha}*{p.m_c}))"


def eq17_speed_expr(s_p: str, p: Params, a: str | None = None) -> str:
    """v_c0 = A sqrt(s_p - x_L(v_c0) - f_p h), Eq 17, solved for v_c0 (SI).

    Constant x_L: one square root. Fig 3: the flat parts are square roots, the ramp
    x_L = x1 + m (v - v1) gives v^2/A^2 + m v - c = 0 with c = s_p - f_p h - x1 + m v1,
    whose positive root is written 2c / (m + sqrt(m^2 + 4c/A^2)) (no cancellation).
    Unguarded: #NUM! for a throw shorter than B. ``a`` may name a cell holding A (Eq 18)
    to keep the formula short.
    """
    a = a or a_expr(p)
    fh = f"{p.f_p}*{p.h}"
    constant = f"{a}*SQRT({s_p}-{fh}-{p.x_l})"
    slope = f"(({p.x2}-{p.x1})/({p.v2}-{p.v1}))"
    v_lo = f"{a}*SQRT({s_p}-{fh}-{p.x1})"
    v_hi = f"{a}*SQRT(MAX({s_p}-{fh}-{p.x2},0))"
    c = f"({s_p}-{fh}-{p.x1}+{slope}*{p.v1})"
    v_ramp = f"2*{c}/({slope}+SQRT({slope}^2+4*MAX({c},0)/{a}^2))"
    fig3 = f"IF({v_lo}<={p.v1},{v_lo},IF({v_hi}>={p.v2},{v_hi},{v_ramp}))"
    return f"IF({p.fig3},{fig3},{constant})"


def sliding_expr(v: str, p: Params) -> str:
    """TRUE where the body slides on after ground impact on a flat road (Eq 9 does not
    stop it): v_p0 cos(theta) >= mu sqrt(v_p0^2 sin^2(theta) + 2 g h)."""
    vp = launch_speed_expr(v, p)
    st, ct, _, _ = p.trig()
    return f"({vp}*{ct}-{p.mu}*SQRT(({vp}*{st})^2+2*{p.g}*{p.h})>=0)"


def shortest_eq17_throw_expr(p: Params) -> str:
    """B at v_c0 = 0: the shortest throw Eq 17 can invert, x_L(0) + f_p h, [m]."""
    return f"(IF({p.fig3},{p.x1},{p.x_l})+{p.f_p}*{p.h})"


def closed_form_expr(s_p: str, p: Params, v: str) -> str:
    """TRUE where Eq 17 is the exact inverse: phi = 0, mu = f_p, s_p >= B and the body
    slides at the speed ``v`` that Eq 17 gives (a reference to :func:`eq17_speed_expr`)."""
    return (
        f"AND({p.phi}=0,{p.mu}={p.f_p},{s_p}>={shortest_eq17_throw_expr(p)},"
        f"IF({s_p}>={shortest_eq17_throw_expr(p)},{sliding_expr(v, p)},FALSE))"
    )


# Exact conversion factors to SI, written so that the spreadsheet's double equals the
# core's (pedthrow.units): 1/3.6 is computed, not rounded to a decimal literal.
SPEED_FACTORS = {"m/s": "1", "km/h": "1/3.6", "mph": "0.44704"}
LENGTH_FACTORS = {"m/s": "1", "km/h": "1", "mph": "0.3048"}
MASS_FACTORS = {"m/s": "1", "km/h": "1", "mph": "0.45359237"}


def unit_factor_expr(units: str, factors: dict[str, str]) -> str:
    """SI factor of the unit system named in ``units``: case and surrounding blanks ignored,
    as the add-in reads text arguments (Excel's ``=`` on text ignores case); #N/A for any
    other name."""
    expr = "NA()"
    for name, factor in reversed(factors.items()):
        expr = f'IF(TRIM({units})="{name}",{factor},{expr})'
    return expr
