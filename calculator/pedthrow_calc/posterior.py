"""The posterior of a case from all its evidence, in the case's units: computed, as JSON and
as text (``pedthrow reconstruct``, the window's evidence panel and the case report).

:func:`compute_reconstruction` calls :func:`pedthrow.reconstruct_from` with a case read once
(:class:`~pedthrow_calc.casefile.EvidenceCase`, SI) and turns a refusal of the core into a
:class:`~pedthrow_calc.casefile.CaseFileError` naming the case file's key: whom to blame
comes from the :class:`pedthrow.DomainError`'s ``parameter``, never from its text. A
refused posterior (fewer than :data:`pedthrow.evidence.ESS_MIN` effective draws, weights
too heavy-tailed) is such a refusal: no range is ever shown from it. :func:`reconstruction_json` and
:func:`format_reconstruction` convert the SI posterior to the case's units once, here; every
surface shows the conflicts (:attr:`pedthrow.Posterior.conflicts`) beside the answer.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass

import pedthrow as pt
from pedthrow.evidence import CONFLICT_LEVEL

from .case import quiet_numerics
from .casefile import QUANTITIES, EvidenceCase
from .report import ordinal
from .text import format_value, speed_summary

__all__ = [
    "Reconstruction",
    "compute_reconstruction",
    "conflict_messages",
    "format_reconstruction",
    "key_of",
    "posterior_rows",
    "reconstruction_json",
    "summary_line",
    "value_text",
]

WIDTH = 96
"""Columns of the text output's wrapped paragraphs."""

_CORE_KEYS = {
    "evidence": "evidence",
    "n": "sampling.n",
    "seed": "sampling.seed",
    "percentiles": "sampling.percentiles",
    "speed_prior": "priors.speed",
    "v_c0": "priors.speed",
    "impact_point_sd": "impact_point.sd",
    "impact_point_range": "impact_point.range",
    "delta": "impact_point",
    "collision": "case.collision",
}


def key_of(case: EvidenceCase, parameter: str) -> str:
    """The case file's key of the core's ``parameter`` (a keyword of
    :func:`pedthrow.reconstruct` or an evidence item)."""
    if parameter in pt.EVIDENCE_NAMES:
        return f"evidence.{parameter}"
    if parameter in _CORE_KEYS:
        return _CORE_KEYS[parameter]
    if parameter in QUANTITIES:
        q = case.quantities.get(parameter)
        return f"priors.{parameter}" if q is not None and not q.fixed else \
            f"parameters.{parameter}"
    return parameter


@dataclass(frozen=True)
class Reconstruction:
    """A case and its posterior (:class:`pedthrow.Posterior`, SI)."""

    case: EvidenceCase
    posterior: pt.Posterior

    @property
    def units(self):
        return self.case.units

    def speed(self, v_si: float) -> float:
        """A speed [m/s] in the case's speed unit."""
        return self.units.from_si(v_si, "speed")


def compute_reconstruction(case: EvidenceCase) -> Reconstruction:
    """The posterior of ``case``; CaseFileError naming the key the core blames."""
    try:
        with quiet_numerics():
            p = pt.reconstruct_from(case.evidence(), **case.keywords())
    except pt.DomainError as exc:
        message = str(exc)
        if exc.valid and str(exc.valid) not in message:
            message += f" (valid: {exc.valid})"
        if not case.units.si and _quoted_kind(exc.parameter) in ("speed", "length", "mass"):
            message += " [the core's values are in SI: m/s, m, kg]"
        raise case.error(key_of(case, exc.parameter), message) from None
    return Reconstruction(case, p)


def _quoted_kind(parameter: str) -> str:
    """The unit kind of the values a refusal of ``parameter`` quotes."""
    if parameter in ("speed", "speed_prior", "v_c0"):
        return "speed"
    if parameter in pt.EVIDENCE_NAMES or parameter.startswith(("impact_point", "delta")):
        return "length"
    return QUANTITIES[parameter].kind if parameter in QUANTITIES else ""


# ----------------------------------------------------------------------------- in units


def _kind(name: str) -> str:
    if name == "v_c0":
        return "speed"
    if name == "delta":
        return "length"
    return QUANTITIES[name].kind


def prior_texts(r: Reconstruction) -> dict:
    """The prior of every uncertain quantity of the posterior, as text in the case's units
    (the case file's distributions as given)."""
    case, u = r.case, r.units
    texts = {}
    for name in r.posterior.priors:
        if name == "v_c0":
            if case.speed_prior is not None:
                texts[name] = case.speed_prior.text
            else:
                low, high = (u.from_si(x, "speed") for x in (1.0, 60.0))
                texts[name] = f"U({low:g}, {high:g}) {u.speed} (the default)"
        elif name == "delta":
            how, value = case.impact_point
            texts[name] = (f"N(0, {value:g}) {u.length}" if how == "sd"
                           else f"U({value[0]:g}, {value[1]:g}) {u.length}")
        else:
            texts[name] = case.quantities[name].text
    return texts


def posterior_rows(r: Reconstruction) -> list[dict]:
    """Every uncertain quantity: its prior and posterior summary in the case's units."""
    u = r.units
    priors = prior_texts(r)
    rows = []
    for name, s in r.posterior.parameters.items():
        kind = _kind(name)

        def conv(x, kind=kind):
            return u.from_si(x, kind)

        rows.append({"name": name, "prior": priors[name], "unit": u.of(kind),
                     "mean": conv(s.mean), "sd": conv(s.sd), "low": conv(s.low),
                     "median": conv(s.median), "high": conv(s.high)})
    return rows


def _item_unit(r: Reconstruction, name: str) -> tuple[str, str]:
    kind = "speed" if name == "speed" else "length"
    return kind, r.units.of(kind)


def conflict_messages(r: Reconstruction) -> list[dict]:
    """The conflicts of the posterior, each ``{"kind", "name", "message"}``, the message in
    the case's units where it quotes a value (an evidence item's check, a prior's bounds)."""
    p = r.posterior
    priors = prior_texts(r)
    out = []
    for c in p.conflicts:
        message = c.message
        if c.kind == "evidence" and c.name in p.checks:
            ch = p.checks[c.name]
            kind, unit = _item_unit(r, c.name)
            low, high, value = (r.units.from_si(x, kind) for x in (ch.low, ch.high, ch.value))
            message = (f"{c.name} = {value:.4g} {unit} lies outside the central "
                       f"{CONFLICT_LEVEL:.1%} of what the other evidence and the priors "
                       f"predict ({low:.4g} to {high:.4g} {unit}): the items contradict each "
                       "other, or one of them is wrong")
        elif c.kind == "prior_bound" and c.name in priors:
            message = (f"the posterior of {c.name} piles against a bound of its prior "
                       f"{priors[c.name]} (or of the model's domain): there the bound, not "
                       "the evidence, decides the answer")
        out.append({"kind": c.kind, "name": c.name, "message": message})
    return out


def _evidence_rows(r: Reconstruction) -> list[dict]:
    p = r.posterior
    rows = []
    for item in r.case.items:
        ch = p.checks[item.name]
        kind, unit = _item_unit(r, item.name)
        rows.append({
            "item": item.name,
            "measures": pt.EVIDENCE[item.name].quantity,
            "value": item.value,
            "sd": item.sd,
            "unit": unit,
            "source": item.source,
            "check": {
                "probability": ch.probability,
                "low": r.units.from_si(ch.low, kind),
                "high": r.units.from_si(ch.high, kind),
                "level": CONFLICT_LEVEL,
                "conflict": ch.conflict,
                "method": ch.method,
            },
        })
    return rows


def reconstruction_json(r: Reconstruction) -> dict:
    """``pedthrow reconstruct --json``: every number in the case's units (the posterior's SI
    numbers converted once, by :mod:`pedthrow.units`)."""
    p, case, u = r.posterior, r.case, r.units
    rows = {row["name"]: row for row in posterior_rows(r)}
    delta = rows.pop("delta", None)
    speed = rows.pop("v_c0")
    return {
        "command": "reconstruct",
        "pedthrow_version": pt.__version__,
        "case_file": case.source_name,
        "case_file_sha256": case.digest if case.text else None,
        "case": {"reference": case.reference, "date": case.date or None,
                 "description": case.description, "collision": case.collision},
        "units": {**u.as_dict(), "a_2": "g"},
        "speed": {"prior": speed["prior"], **speed_summary(p, p.speed_percentiles, r.speed)},
        "n": p.n,
        "seed": p.seed,
        "ess": p.ess,
        "ess_share": p.ess / p.n,
        "pareto_k": p.pareto_k,
        "refused_draws": p.refused,
        "impact_point": None if delta is None else {
            **{k: delta[k] for k in ("prior", "unit", "mean", "sd", "low", "median", "high")},
            "source": case.impact_source,
            "meaning": "the true point of impact minus the estimated one, along the "
                       "direction of travel",
        },
        "parameters": {name: {k: v for k, v in row.items() if k != "name"}
                       for name, row in rows.items()},
        "fixed": {name: q.text for name, q in case.quantities.items() if q.fixed},
        "evidence": _evidence_rows(r),
        "conflicts": conflict_messages(r),
        "method": p.method,
    }


# ----------------------------------------------------------------------------- text


def span_text(r: Reconstruction) -> str:
    """``"5th-95th percentile"`` of the posterior's percentiles."""
    qs = r.posterior.percentiles
    return f"{ordinal(min(qs))}-{ordinal(max(qs))} percentile"


def summary_line(r: Reconstruction) -> str:
    """One line: the median, the range and how many conflicts."""
    p, u = r.posterior, r.units
    count = len(p.conflicts)
    tail = ("no conflicts" if not count else
            f"{count} CONFLICT{'S' if count > 1 else ''}: see the report")
    return (f"v_c0 = {format_value(r.speed(p.median), u.speed)} (median), "
            f"{format_value(r.speed(p.low), u.speed)} - "
            f"{format_value(r.speed(p.high), u.speed)} ({span_text(r)}), "
            f"ESS {p.ess:,.0f} of {p.n:,}, {tail}")


def value_text(x: float, unit: str) -> str:
    """A value with the decimals its unit deserves (:func:`pedthrow_calc.text.format_value`),
    a value that rounds to zero without a sign (``0.00 m``, not ``-0.00 m``)."""
    text = format_value(x, unit)
    if text.startswith("-") and not any(c in "123456789" for c in text.split()[0]):
        text = text[1:]
    return text


_value = value_text


def check_text(row: dict) -> str:
    """An item's check in words: consistent or CONFLICT, or why it was not made."""
    ch = row["check"]
    if ch["method"] == "unavailable":
        return "NOT CHECKED: the other items alone could not be sampled reliably"
    verdict = "CONFLICT" if ch["conflict"] else "consistent"
    return (f"{verdict}: the others predict {_value(ch['low'], row['unit'])} to "
            f"{_value(ch['high'], row['unit'])} ({ch['level']:.1%}); P(below) "
            f"{ch['probability']:.3f}, {ch['method']}")


def impact_sentence(r: Reconstruction, ip: dict) -> str:
    """Where the true point of impact lay, in words."""
    L = r.units.length
    median = ip["median"]
    where = ("beyond the estimated one (in the direction of travel)" if median > 0 else
             "before the estimated one (against the direction of travel)")
    return (f"the true point of impact lay {_value(abs(median), L)} {where}, median; "
            f"{span_text(r)} {_value(ip['low'], L)} to {_value(ip['high'], L)} (true minus "
            f"estimated), mean {_value(ip['mean'], L)}, sd {_value(ip['sd'], L)}")


def _wrap(text: str, first: str = "", rest: str = "  ") -> list[str]:
    """A paragraph of the text output, wrapped to :data:`WIDTH` columns."""
    return textwrap.wrap(text, WIDTH, initial_indent=first, subsequent_indent=rest,
                         break_long_words=False, break_on_hyphens=False) or [first]


def format_reconstruction(r: Reconstruction) -> str:
    """``pedthrow reconstruct``: the answer as text, in the case's units (lines of at most
    :data:`WIDTH` columns, but for a word longer than that)."""
    p, case, u = r.posterior, r.case, r.units
    d = reconstruction_json(r)
    S = u.speed
    about = ", ".join(x for x in (
        f"case {case.reference}" if case.reference else "",
        case.date,
        {"wrap": "adult wrap collision", "forward": "child forward projection"}[
            case.collision],
        f"case file {case.source_name}" if case.text else case.source_name) if x)
    lines = [
        "Impact speed from all the evidence of a case: Brach & Han throw model, "
        "SAE 2001-01-0898",
        *_wrap(about, "", "  "),
        "",
        f"  IMPACT SPEED v_c0   {_value(r.speed(p.median), S)} (median), {span_text(r)} "
        f"{_value(r.speed(p.low), S)} - {_value(r.speed(p.high), S)}",
    ]
    conflicts = d["conflicts"]
    if conflicts:
        lines += ["", f"CONFLICTS ({len(conflicts)}): read them before using the range"]
        for c in conflicts:
            lines += _wrap(f"{c['kind']}, {c['name']}: {c['message']}", "  - ", "    ")
    else:
        lines.append("  conflicts           none")
    lines += [
        "",
        "  percentile   speed",
        *(f"  {q['percentile']:>8g} %   {_value(q['speed'], S):>12}"
          for q in d["speed"]["percentiles"]),
        f"  mean, sd     {_value(d['speed']['mean'], S)}, {_value(d['speed']['sd'], S)}",
        f"  effective sample size {p.ess:,.0f} of {p.n:,} draws ({p.ess / p.n:.0%}), seed "
        f"{p.seed}" + (f"; {p.refused:,} draws refused by the model" if p.refused else ""),
        f"  Pareto k     {p.pareto_k:.2f} (the weights: reliable below 0.5, usable to 0.7)",
        "",
    ]
    ip = d["impact_point"]
    if ip is None:
        lines.append("Point of impact: the estimated point, taken as exact (the case gives "
                     "it no uncertainty)")
    else:
        lines += _wrap(f"Point of impact (prior of the offset: {ip['prior']}): "
                       + impact_sentence(r, ip), "", "  ")
    lines += ["", "Evidence, each item checked against what the other items and the priors "
              "predict"]
    for row in d["evidence"]:
        indent = " " * 18
        lines.append(f"  {row['item']:<15} {_value(row['value'], row['unit'])} ± "
                     f"{_value(row['sd'], row['unit'])}, {row['measures']}")
        lines += _wrap(check_text(row), indent, indent + "  ")
        lines += _wrap(f"source: {row['source']}", indent, indent + "  ")
    qs = sorted(p.percentiles)
    head = f"{ordinal(qs[0])}"[:8], "median", f"{ordinal(qs[-1])}"[:8]
    lines += ["", "Priors and posteriors (the posterior's mean, sd and percentiles)",
              f"  {'':<8} {'prior':<26} {'mean':>8} {'sd':>8} {head[0]:>8} {head[1]:>8} "
              f"{head[2]:>8}"]
    rows = [{"name": "v_c0", **d["speed"], "unit": S}]
    rows += [{"name": k, **v} for k, v in d["parameters"].items()]
    for row in rows:
        unit = row["unit"]
        numbers = " ".join(f"{_value(row[k], unit).split()[0]:>8}"
                           for k in ("mean", "sd", "low", "median", "high"))
        lines.append(f"  {row['name']:<8} {row['prior']:<26} {numbers}  {unit}".rstrip())
    fixed = d["fixed"]
    follows = ("; mu follows f_p draw by draw" if "f_p" in d["parameters"]
               and "mu" not in case.quantities else "")
    lines += _wrap("fixed: " + (", ".join(f"{k} {v}" for k, v in fixed.items()) or "none")
                   + f"; every other parameter at the {case.collision} preset{follows}",
                   "  ", "    ")
    lines += ["", *_wrap(f"Method (pedthrow.reconstruct, the exact posterior): {p.method}.",
                         "", "  ")]
    return "\n".join(lines)
