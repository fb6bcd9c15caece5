"""The case report of a reconstruction from all the evidence (``pedthrow reconstruct CASE
--report FILE``): a PDF, or one HTML file, that an expert can attach.

What it shows, as :mod:`pedthrow_calc.layout` blocks (:func:`document`): the header (the
case, its date, the case file and its SHA-256, the draws and seed, the versions); the impact
speed at the percentiles with the effective sample size and Pareto k of the weights; every
conflict; the evidence table with each item's source; each item's check against the other
items; the posterior point of impact; the prior and posterior of every uncertain quantity
and the fixed parameters; a figure of the prior and posterior of v_c0 (and of the impact
point); the method (the model, :attr:`pedthrow.Posterior.method`, the command that prints
the same numbers); the case file itself, line by line; references.

Every number is that of ``pedthrow reconstruct CASE --json``
(:func:`pedthrow_calc.posterior.reconstruction_json`). The layout, the date (now, or
``SOURCE_DATE_EPOCH``) and the figures' style are the throw report's
(:mod:`pedthrow_calc.report`): with ``SOURCE_DATE_EPOCH`` set the same case file writes the
same bytes. The file is written whole or not at all (:func:`pedthrow_calc.files.write_atomically`).
"""

from __future__ import annotations

import math
import shlex
from pathlib import Path

import numpy as np
import pedthrow as pt
from pedthrow.evidence import CONFLICT_LEVEL

from . import layout as lay
from .posterior import (
    Reconstruction,
    check_text,
    impact_sentence,
    reconstruction_json,
    span_text,
    summary_line,
    value_text,
)
from .report import check_output, ordinal, report_date, write_document
from .text import percentile_tag

__all__ = ["TITLE", "document", "evidence_blocks", "write_evidence_report"]

TITLE = "Impact speed from all the evidence of a case"
SUBTITLE = ("Brach & Han throw model, SAE 2001-01-0898: the posterior of the impact speed "
            "given every measurement of the case, each checked against the others")

POSTERIOR = (r"$p(v_{c0}, \vartheta, \delta \,|\, y) \;\propto\; p(v_{c0})\, p(\vartheta)\, "
             r"p(\delta) \prod_i \dfrac{1}{\sigma_i}\, "
             r"\varphi\!\left(\dfrac{y_i - f_i(v_{c0}, \vartheta, \delta)}{\sigma_i}\right)$")

MODEL_TEXT = (
    "The unknowns are the impact speed v_c0, the uncertain model parameters ϑ (those given a "
    "prior) and δ, the offset of the true point of impact from the estimated one along the "
    "direction of travel. Each item of evidence y_i is a measurement with an independent "
    "normal error of standard deviation σ_i of the model's value f_i (Eqs 1-11 of Brach & "
    "Han): the pedestrian's rest position s_p + δ, the first ground contact x_L + R + δ, the "
    "vehicle's rest position s_0 + s_1 + s_2 + δ, the rest gap d = s_0 + s_1 + s_2 - s_p, a "
    "speed v_c0. The posterior is Bayes' rule with nothing approximated; each prior is "
    "restricted to the model's domain (a normal with at most 0.1 % of its mass outside it is "
    "truncated there). It is computed by importance sampling with proposals fitted to the "
    "case, the weights exact, so that every figure converges to the exact posterior; the "
    "answer is refused, not printed, with fewer than 1,000 effective draws or with weights "
    "too heavy-tailed to trust (Pareto k above min(1 - 1/log10 n, 0.7)). Each item is "
    "checked against its posterior predictive distribution given the other items: outside "
    "its central 99.9 % it conflicts with them. docs/evidence.md states the model, which "
    "evidence to use when and what the prior decides."
)

REFERENCES = (
    "Brach, R. M. and Han, I., \"Throw Model for Frontal Pedestrian Collisions\", SAE "
    "Technical Paper 2001-01-0898, 2001. doi:10.4271/2001-01-0898",
    "Vehtari, A., Simpson, D., Gelman, A., Yao, Y. and Gabry, J., \"Pareto Smoothed "
    "Importance Sampling\", Journal of Machine Learning Research 25(72), 1-58, 2024.",
    "Owen, A. and Zhou, Y., \"Safe and Effective Importance Sampling\", Journal of the "
    "American Statistical Association 95(449), 135-143, 2000.",
    "Talts, S., Betancourt, M., Simpson, D., Vehtari, A. and Gelman, A., \"Validating "
    "Bayesian Inference Algorithms with Simulation-Based Calibration\", arXiv:1804.06788, "
    "2018.",
)

_COLLISION_NAMES = {"wrap": "adult wrap collision", "forward": "child forward projection"}
_PRIOR_COLOR = "0.35"
_POSTERIOR_COLOR = "#2171b5"
_MARK_COLOR = "#8a1c1c"


_v = value_text


# ----------------------------------------------------------------------------- figures


def _user_prior(r: Reconstruction, name: str):
    """The prior of ``name`` (``"v_c0"`` or ``"delta"``) as a distribution in the case's
    units."""
    case, u = r.case, r.units
    if name == "v_c0":
        dist = case.speed_prior.si if case.speed_prior is not None else pt.Uniform(1.0, 60.0)
        return dist.scaled(1.0 / u.to_si(1.0, "speed"))
    how, value = case.impact_point
    return pt.Normal(0.0, value) if how == "sd" else pt.Uniform(*value)


def _density(dist, x: np.ndarray) -> np.ndarray:
    """The density of ``dist`` (Normal, TruncatedNormal, Uniform) at ``x``."""
    from scipy.special import ndtr

    if isinstance(dist, pt.Uniform):
        inside = (x >= dist.low) & (x <= dist.high)
        return np.where(inside, 1.0 / (dist.high - dist.low), 0.0)
    z = (x - dist.mean) / dist.sd
    pdf = np.exp(-0.5 * z * z) / (dist.sd * math.sqrt(2.0 * math.pi))
    if isinstance(dist, pt.TruncatedNormal):
        a, b = ((bound - dist.mean) / dist.sd for bound in (dist.low, dist.high))
        pdf = np.where((x >= dist.low) & (x <= dist.high), pdf / (ndtr(b) - ndtr(a)), 0.0)
    return pdf


def _weighted_quantile(x: np.ndarray, w: np.ndarray, q) -> np.ndarray:
    order = np.argsort(x)
    middle = np.cumsum(w[order]) - w[order] / 2
    return np.interp(q, middle, x[order])


def draw_prior_posterior(ax, values, weights, prior, marks, *, label: str, unit: str) -> None:
    """The weighted posterior sample ``values`` (the case's units) as a histogram beside the
    prior's density, ``marks`` ((name, value) pairs: the percentiles) as lines."""
    values = np.asarray(values, float)
    weights = np.asarray(weights, float)
    lo, hi = _weighted_quantile(values, weights, [0.001, 0.999])
    pad = 0.35 * max(hi - lo, 1e-9)
    lo, hi = lo - pad, hi + pad
    ax.hist(values, bins=70, range=(lo, hi), weights=weights, density=True,
            histtype="stepfilled", color="#9ecae1", edgecolor=_POSTERIOR_COLOR, lw=0.6,
            label="posterior (the weighted sample)")
    grid = np.linspace(lo, hi, 400)
    ax.plot(grid, _density(prior, grid), color=_PRIOR_COLOR, lw=1.1, ls="--",
            label=f"prior {prior}")
    for name, value in marks:
        ax.axvline(value, color=_MARK_COLOR, lw=0.8, ls=":")
        ax.annotate(f"{name}\n{_v(value, unit).split()[0]}", (value, 1.0),
                    xycoords=("data", "axes fraction"), xytext=(2, -2),
                    textcoords="offset points", va="top", ha="left", fontsize=6.5,
                    color=_MARK_COLOR)
    ax.set_xlim(lo, hi)
    ax.set_xlabel(f"{label} [{unit}]")
    ax.set_ylabel(f"probability density [1/{unit}]")
    ax.legend(loc="upper right", frameon=False, fontsize=6.5, bbox_to_anchor=(1.0, 0.86))
    ax.grid(True, color="0.9", lw=0.5)


def _marks(r: Reconstruction, values_si, kind: str) -> list:
    p = r.posterior
    qs = sorted(p.percentiles)
    at = _weighted_quantile(np.asarray(values_si), p.weights, [q / 100 for q in qs])
    return [(ordinal(q), r.units.from_si(float(v), kind)) for q, v in zip(qs, at, strict=True)]


# ----------------------------------------------------------------------------- blocks


def _header_rows(r: Reconstruction, date, versions: dict) -> list:
    case = r.case
    file_row = (f"{Path(case.source_name).name}, SHA-256 {case.digest[:16]}…" if case.text
                else case.source_name)
    return [
        ("case", case.reference or "(no reference in [case])"),
        ("collision", f"{case.date or 'date not given'}; {_COLLISION_NAMES[case.collision]}"
                      f" ({case.collision} preset)"),
        ("case file", file_row),
        ("units", f"speed {r.units.speed}, length {r.units.length}, mass {r.units.mass}, "
                  "angles in degrees, braking a_2 in g"),
        ("sampling", f"{r.posterior.n:,} draws, seed {r.posterior.seed}"),
        ("report", f"{date.strftime('%Y-%m-%d')}; pedthrow {versions['pedthrow']}, numpy "
                   f"{versions['numpy']}, scipy {versions['scipy']}"),
    ]


def evidence_blocks(r: Reconstruction) -> list:
    """The report's sections from the result to the method, as layout blocks: the part
    another report could include (:func:`document` adds the header, the case file and the
    references)."""
    d = reconstruction_json(r)
    p, u = r.posterior, r.units
    S = u.speed
    span = span_text(r)
    blocks = [
        lay.Heading("1  Result"),
        lay.Headline([(f"v_c0 = {_v(d['speed']['median'], S)} (median)", 13, True,
                       (0, 0, 0)),
                      (f"{span} {_v(d['speed']['low'], S)} - {_v(d['speed']['high'], S)}",
                       9.5, True, (138, 28, 28))]),
    ]
    rows = []
    low_q, high_q = min(p.percentiles), max(p.percentiles)
    for q in d["speed"]["percentiles"]:
        tag = percentile_tag(q["percentile"], p.percentiles)  # as the range's report tags
        rows.append([f"{ordinal(q['percentile'])} percentile" + (f" ({tag})" if tag else ""),
                     _v(q["speed"], S), "the posterior of the impact speed"])
    rows += [
        ["posterior mean, sd", f"{_v(d['speed']['mean'], S)}, {_v(d['speed']['sd'], S)}", ""],
        ["effective sample size", f"{p.ess:,.0f}", f"of {p.n:,} draws ({p.ess / p.n:.0%}); "
         "at least 1,000 are needed for a range"],
        ["Pareto k of the largest weights", f"{p.pareto_k:.2f}",
         "reliable below 0.5, usable to 0.7 (Vehtari et al.)"],
        ["draws the model refused", f"{p.refused:,}", "weight 0; reported where they matter"],
    ]
    blocks.append(lay.Table(None, rows, [2.4, 1.3, 3.3], ["left", "right", "left"],
                            size=8.2, numeric=(1,)))
    conflicts = d["conflicts"]
    if conflicts:
        blocks += [lay.Paragraph(f"Conflicts ({len(conflicts)}): read them before using the "
                                 "range", size=8.6, grey=0, bold=True),
                   lay.Bullets([f"{c['kind']}, {c['name']}: {c['message']}"
                                for c in conflicts], size=7.8)]
    else:
        blocks.append(lay.Paragraph(
            "Conflicts: none. Every item lies within the central 99.9 % of what the other "
            "items and the priors predict, and no posterior piles against a bound of its "
            "prior.", size=8.0, grey=0))

    blocks += [lay.Heading("2  Evidence"),
               lay.Table(["item", "measures", "value ± sd", "source"],
                         [[row["item"], row["measures"],
                           f"{_v(row['value'], row['unit'])} ± {_v(row['sd'], row['unit'])}",
                           row["source"]] for row in d["evidence"]],
                         [1.05, 1.6, 1.2, 3.15], numeric=(2,)),
               lay.Paragraph("Distances along the direction of travel from the estimated point "
                             "of impact (the rest gap: the vehicle's rest position minus the "
                             "pedestrian's). The model's value of each: "
                             + "; ".join(f"{row['item']}, {pt.EVIDENCE[row['item']].model}"
                                         for row in d["evidence"]) + ".")]
    blocks += [
        lay.Heading("3  Each item against the others"),
        lay.Table(["item", "value", f"the others predict ({CONFLICT_LEVEL:.1%})", "P(below)",
                   "how", "verdict"],
                  [[row["item"], _v(row["value"], row["unit"]),
                    "n/a" if row["check"]["method"] == "unavailable" else
                    f"{_v(row['check']['low'], row['unit'])} to "
                    f"{_v(row['check']['high'], row['unit'])}",
                    "n/a" if row["check"]["method"] == "unavailable" else
                    f"{row['check']['probability']:.3f}", row["check"]["method"],
                    check_text(row).split(":")[0]] for row in d["evidence"]],
                  [1.05, 0.95, 1.9, 0.75, 0.85, 1.5],
                  ["left", "right", "right", "right", "left", "left"], numeric=(1, 2, 3)),
        lay.Paragraph("Each item's value against its posterior predictive distribution given "
                      "the other items and the priors: P(below) is the probability that a "
                      "new measurement would fall below the value; outside the central 99.9 % "
                      "the item conflicts with the others. 'reweighted': the posterior's "
                      "weights divided by the item's likelihood; 'refit': a reconstruction "
                      "without the item; a lone item is checked against the prior "
                      "predictive."),
    ]
    ip = d["impact_point"]
    blocks.append(lay.Heading("4  The point of impact"))
    if ip is None:
        blocks.append(lay.Paragraph("The case gives the estimated point of impact no "
                                    "uncertainty: it is taken as exact, δ = 0.",
                                    size=8.0, grey=0))
    else:
        text = (f"Prior of the offset δ (true minus estimated): {ip['prior']}"
                + (f" ({ip['source']})" if ip["source"] else "") + ". Posterior: "
                + impact_sentence(r, ip) + ".")
        blocks.append(lay.Paragraph(text[0].upper() + text[1:], size=8.0, grey=0))

    rows = [["v_c0", d["speed"]["prior"], *(_v(d["speed"][k], S) for k in
                                            ("mean", "sd", "low", "median", "high"))]]
    for name, row in d["parameters"].items():
        rows.append([name, row["prior"], *(_v(row[k], row["unit"]) for k in
                                           ("mean", "sd", "low", "median", "high"))])
    if ip is not None:
        rows.append(["δ", ip["prior"], *(_v(ip[k], ip["unit"]) for k in
                                         ("mean", "sd", "low", "median", "high"))])
    fixed = ", ".join(f"{k} = {v}" for k, v in d["fixed"].items()) or "none"
    follows = (" μ follows f_p draw by draw (Table 1: μ = f_p)." if "f_p" in d["parameters"]
               and "mu" not in r.case.quantities else "")
    blocks += [
        lay.Heading("5  Priors and posteriors"),
        lay.Table(["quantity", "prior", "mean", "sd", ordinal(low_q), "median",
                   ordinal(high_q)], rows, [0.8, 1.9, 0.9, 0.8, 0.9, 0.9, 0.9],
                  ["left", "left"] + ["right"] * 5, numeric=(2, 3, 4, 5, 6)),
        lay.Paragraph(f"Fixed: {fixed}; every other model parameter at the "
                      f"{r.case.collision} preset (Table 1).{follows} The prior of v_c0 "
                      "decides the answer where the evidence is weak (docs/evidence.md, "
                      "'What the prior decides')."),
    ]

    def speed_figure(fig):
        ax = fig.add_axes([0.09, 0.15, 0.88, 0.78])
        draw_prior_posterior(ax, r.speed(p.speeds), p.weights, _user_prior(r, "v_c0"),
                             _marks(r, p.speeds, "speed"),
                             label="vehicle impact speed v_c0", unit=S)

    blocks += [lay.Heading("6  Figures"),
               lay.Figure(speed_figure, 6.8, 2.8, alt="Figure 1: prior and posterior of v_c0",
                          caption=f"Figure 1. The impact speed: the posterior (the weighted "
                          f"sample of {p.n:,} draws, histogram) beside its prior (dashed), "
                          f"the {', '.join(ordinal(q) for q in sorted(p.percentiles))} "
                          "percentiles marked.")]
    if ip is not None:
        def delta_figure(fig):
            ax = fig.add_axes([0.09, 0.17, 0.88, 0.75])
            delta = p.draws["delta"]
            draw_prior_posterior(ax, u.from_si(delta, "length"), p.weights,
                                 _user_prior(r, "delta"), _marks(r, delta, "length"),
                                 label="offset δ of the true point of impact (true minus "
                                       "estimated)", unit=u.length)

        blocks.append(lay.Figure(delta_figure, 6.8, 2.5,
                                 alt="Figure 2: prior and posterior of the impact point",
                                 caption="Figure 2. Where the true point of impact lay: the "
                                 "posterior of δ, positive in the direction of travel, "
                                 "beside its prior (dashed)."))
    blocks += [
        lay.Heading("7  Method"),
        lay.Equations([("Bayes", POSTERIOR, "the posterior (nothing approximated)")]),
        lay.Paragraph(MODEL_TEXT),
        lay.Paragraph(f"This case: {p.method}.", size=7.6, grey=0),
        lay.Paragraph(f"The same numbers as JSON: {command_of(r)}", size=7.0, grey=89),
    ]
    return blocks


def command_of(r: Reconstruction) -> str:
    """The command that prints this report's numbers as JSON."""
    name = r.case.source_name if r.case.text else "CASE.toml"
    return " ".join(shlex.quote(w) for w in ("pedthrow", "reconstruct", name, "--json"))


def _case_file_table(r: Reconstruction) -> lay.Table:
    lines = r.case.text.splitlines()
    return lay.Table(["line", "text"], [[str(i), line] for i, line in enumerate(lines, 1)],
                     [0.45, 6.55], ["right", "left"], size=6.4, numeric=(0,))


def document(r: Reconstruction, *, date, versions: dict) -> list:
    """Every block of the report, in order (the title is added by the writer)."""
    blocks = [lay.KeyValues(_header_rows(r, date, versions)), *evidence_blocks(r)]
    if r.case.text:
        blocks += [lay.Heading("8  The case file"),
                   lay.Paragraph(f"{r.case.source_name}, as read (SHA-256 {r.case.digest}); "
                                 "its line numbers are those the refusals of a case file "
                                 "name.", size=7.2),
                   _case_file_table(r)]
    blocks += [lay.Heading("9  References" if r.case.text else "8  References"),
               lay.Bullets(list(REFERENCES))]
    return blocks


def write_evidence_report(path, r: Reconstruction, *, paper: str = "a4") -> Path:
    """Write the case report of ``r`` to ``path`` (.pdf or .html) whole or not at all.

    InputError for a bad name or paper size; OSError when the file cannot be written (the
    target is then unchanged)."""
    import matplotlib  # noqa: F401 - the report is drawn with it
    import scipy

    kind = check_output(path, paper)
    date = report_date()
    versions = {"pedthrow": pt.__version__, "numpy": np.__version__,
                "scipy": scipy.__version__}
    return write_document(
        path, kind, lambda: document(r, date=date, versions=versions), paper=paper,
        heading=TITLE, subtitle=SUBTITLE, command="reconstruct", reference=r.case.reference,
        date=date, version=versions["pedthrow"],
        identity=f"reconstruct\n{r.case.text}\n{r.case.digest}\n{paper}\n{versions}\n"
                 f"{summary_line(r)}",
        keywords="pedestrian throw, impact speed, evidence, posterior, accident reconstruction",
        subject="Brach & Han throw model (SAE 2001-01-0898): the posterior of the impact "
                "speed from all the evidence")
