"""``pedthrow reconstruct CASE.toml``: the case file, the answer, its JSON, the case report,
``--example``, and the window's evidence panel.

* The case file is read strictly, and each refusal is tested as a class over generated bad
  files: every key of the example misspelt (hypothesis: one character inserted, deleted or
  replaced), every number of the example written as text, a date, a time, a truth value,
  with a decimal comma or with a unit, every sd at or below zero, every required key left
  out. Each is exit 2 with one line on standard error naming the file, the line and the key.
* ``--json`` holds the numbers :func:`pedthrow.reconstruct` gives for the same case called
  by hand in SI, converted to the case's units by :func:`pedthrow.units.from_si`: equal
  exactly (the same call; the one conversion is the same multiplication), for km/h with m and
  for mph with ft and lb.
* A posterior the core refuses (fewer than 1000 effective draws) is one line naming
  ``sampling.n`` and its line, nothing on standard output, and a report file already there is
  left as it was; conflicts are shown by the text, the JSON and the report.
* The report is read back with ``pdftotext`` (poppler-utils): the numbers of the JSON at the
  precision printed, every source, every check, the impact point, the method; with
  SOURCE_DATE_EPOCH two runs write the same bytes.
* docs/evidence.md's worked case: its case file is ``--example``'s, its printed answer the
  command's.
* The evidence panel's logic without a display gives the numbers of the same call, marks a
  bad field; the Tk panel under Xvfb, as tests/test_calculator_window.py drives the window.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pedthrow as pt
import pytest
from calculator_run import require_tool, run
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow.evidence import ESS_MIN
from pedthrow.units import from_si, to_si
from pedthrow_calc.casefile import (
    EXAMPLE,
    QUANTITIES,
    TABLES,
    CaseFileError,
    key_line,
    read_case_file,
)
from pedthrow_calc.text import format_value
from test_calculator_window import xvfb_display

__all__ = ["xvfb_display"]  # the fixture, imported for the panel's test below

ROOT = Path(__file__).resolve().parents[1]
EVIDENCE_PAGE = ROOT / "docs" / "evidence.md"
EPOCH = "1700000000"  # 2023-11-14 UTC: SOURCE_DATE_EPOCH for byte-identical runs
SLOW = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def pdf_text(path) -> str:
    done = subprocess.run([require_tool("pdftotext"), str(path), "-"], capture_output=True,
                          text=True, check=True, timeout=60)
    return " ".join(done.stdout.split())


def flat(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def example_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("case") / "case.toml"
    path.write_text(EXAMPLE, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def example_json(example_file) -> dict:
    """``pedthrow reconstruct case.toml --json`` of the example (run once)."""
    out = subprocess.run([sys.executable, "-m", "pedthrow_calc", "reconstruct",
                          str(example_file), "--json"], capture_output=True, text=True,
                         timeout=300, env={**os.environ, "PYTHONPATH": os.pathsep.join(
                             sys.path)})
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


# ----------------------------------------------------------------------------- the example


def test_example_is_printed_whole_and_parses(capsys):
    status, out, err = run(["reconstruct", "--example"], capsys)
    assert (status, err) == (0, "")
    assert out == EXAMPLE
    case = read_case_file(out, "case.toml")
    assert [i.name for i in case.items] == ["throw", "ground_contact", "vehicle_rest"]
    assert all(i.source for i in case.items)
    assert case.reference and case.date == "2024-05-01" and case.units.speed == "km/h"


def test_example_runs_and_its_json_is_the_cores_call_by_hand(example_json):
    # The example in SI, written out here independently of the case-file reader: km/h to m/s
    # by pedthrow.units (lengths are already in m). Equal exactly: the same call.
    kmh = "km/h"
    p = pt.reconstruct(
        throw=(18.0, 0.3), ground_contact=(9.0, 0.5), vehicle_rest=(24.0, 0.6),
        impact_point_sd=0.8, speed_prior=pt.Uniform(to_si(3.6, kmh), to_si(216.0, kmh)),
        f_p=pt.Normal(0.80, 0.20), theta=pt.Normal(4.21, 0.80), a_2=pt.Normal(0.70, 0.05),
        s_1=0.0, n=100_000, seed=1, percentiles=(5, 50, 95))
    d = example_json
    assert d["conflicts"] == [] and p.conflicts == ()
    speed = d["speed"]
    assert [q["speed"] for q in speed["percentiles"]] == [from_si(v, kmh)
                                                         for v in p.speed_percentiles]
    for key in ("low", "median", "high", "mean", "sd"):
        assert speed[key] == from_si(getattr(p, key), kmh), key
    assert (d["ess"], d["pareto_k"], d["n"], d["seed"]) == (p.ess, p.pareto_k, p.n, p.seed)
    ip, delta = d["impact_point"], p.impact_point
    assert [ip[k] for k in ("mean", "sd", "low", "median", "high")] == [
        delta.mean, delta.sd, delta.low, delta.median, delta.high]
    for name in ("f_p", "theta", "a_2"):
        s = p.parameters[name]
        assert [d["parameters"][name][k] for k in ("mean", "sd", "median")] == [
            s.mean, s.sd, s.median], name
    for row in d["evidence"]:
        ch = p.checks[row["item"]]
        assert [row["check"][k] for k in ("probability", "low", "high", "conflict",
                                          "method")] == [ch.probability, ch.low, ch.high,
                                                         ch.conflict, ch.method]
        assert row["source"]
    assert d["method"] == p.method
    assert d["ess"] >= ESS_MIN


MPH_CASE = """\
[case]
reference = "mph and ft"
units = "mph"

[evidence.throw]
value = 61.6
sd = 1.0
source = "measuring wheel"

[evidence.speed]
value = 35.0
sd = 3.0
source = "dash camera, frame count"

[impact_point]
range = [-2.0, 2.0]

[priors]
f_p = { distribution = "truncated_normal", mean = 0.8, sd = 0.2, low = 0.3, high = inf }
h = { distribution = "uniform", low = 2.8, high = 3.6 }

[parameters]
m_c = 2500

[sampling]
n = 20_000
seed = 7
percentiles = [2.5, 50, 97.5]
"""


def test_mph_ft_lb_case_json_is_the_cores_call_by_hand(tmp_path, capsys):
    path = tmp_path / "mph.toml"
    path.write_text(MPH_CASE, encoding="utf-8")
    status, out, err = run(["reconstruct", str(path), "--json"], capsys)
    assert status == 0, err
    d = json.loads(out)
    ft, mph = "ft", "mph"
    p = pt.reconstruct(
        throw=(to_si(61.6, ft), to_si(1.0, ft)), speed=(to_si(35.0, mph), to_si(3.0, mph)),
        impact_point_range=(to_si(-2.0, ft), to_si(2.0, ft)),
        f_p=pt.TruncatedNormal(0.8, 0.2, 0.3, float("inf")),
        h=pt.Uniform(to_si(2.8, ft), to_si(3.6, ft)), m_c=to_si(2500.0, "lb"),
        n=20_000, seed=7, percentiles=(2.5, 50, 97.5))
    assert d["units"]["speed"] == mph and d["units"]["length"] == ft
    assert [q["speed"] for q in d["speed"]["percentiles"]] == [
        from_si(v, mph) for v in p.speed_percentiles]
    assert d["impact_point"]["median"] == from_si(p.impact_point.median, ft)
    assert d["parameters"]["h"]["mean"] == from_si(p.parameters["h"].mean, ft)
    assert d["parameters"]["h"]["prior"] == "U(2.8, 3.6) ft"
    assert d["fixed"] == {"m_c": "2500 lb"}
    check = p.checks["speed"]
    (row,) = (r for r in d["evidence"] if r["item"] == "speed")
    assert (row["check"]["low"], row["check"]["high"]) == (from_si(check.low, mph),
                                                           from_si(check.high, mph))


def test_text_shows_the_numbers_of_the_json(example_json, example_file, capsys):
    status, out, err = run(["reconstruct", str(example_file)], capsys)
    assert status == 0, err
    assert max(len(line) for line in out.splitlines()) <= 100
    s, u = example_json["speed"], "km/h"
    assert (f"IMPACT SPEED v_c0   {format_value(s['median'], u)} (median), 5th-95th "
            f"percentile {format_value(s['low'], u)} - {format_value(s['high'], u)}") in out
    text = flat(out)
    assert f"effective sample size {example_json['ess']:,.0f} of 100,000" in text
    assert f"Pareto k {example_json['pareto_k']:.2f}" in text
    assert "conflicts none" in text
    ip = example_json["impact_point"]
    assert f"lay {format_value(abs(ip['median']), 'm')} before the estimated one" in text
    for row in example_json["evidence"]:
        assert f"source: {row['source']}" in text
        assert (f"{format_value(row['check']['low'], 'm')} to "
                f"{format_value(row['check']['high'], 'm')}") in text
    for name, row in example_json["parameters"].items():
        assert f"{name} {row['prior']} {format_value(row['mean'], row['unit']).split()[0]}" \
            in text
    assert flat(example_json["method"]) in text


# ----------------------------------------------------------------------------- refusals


def _refused(text: str, tmp_path, capsys, name: str = "case.toml"):
    """Run the command on ``text``; return the one line of the refusal."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    status, out, err = run(["reconstruct", str(path)], capsys)
    assert status == 2, (out, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"pedthrow reconstruct: error: {path}"), lines[0]
    assert "Traceback" not in err
    return lines[0]


_KEY = re.compile(r"^(\s*)([A-Za-z0-9_]+)(\s*=)")
_HEAD = re.compile(r"^\[([A-Za-z0-9_.]+)\]")
_INLINE = re.compile(r"([{,]\s*)([A-Za-z0-9_]+)(\s*=)")


def _sites():
    """Every key of the example: (line number, dotted key, start, end of the name in the
    line, the names allowed in its place)."""
    from pedthrow_calc import casefile as cf

    allowed_in = {"case": cf._CASE_KEYS, "impact_point": cf._IMPACT_KEYS,
                  "priors": ("speed", *QUANTITIES), "parameters": tuple(QUANTITIES),
                  "sampling": cf._SAMPLING_KEYS}
    distribution_keys = ("distribution", "mean", "sd", "low", "high")
    sites, table = [], ()
    for number, line in enumerate(EXAMPLE.splitlines(), start=1):
        head = _HEAD.match(line)
        if head:
            table = tuple(head.group(1).split("."))
            allowed = TABLES if len(table) == 1 else pt.EVIDENCE_NAMES
            start = line.index(table[-1], 1)
            sites.append((number, ".".join(table), start, start + len(table[-1]), allowed))
            continue
        key = _KEY.match(line.split("#", 1)[0])
        if not key:
            continue
        allowed = cf._ITEM_KEYS if table[0] == "evidence" else allowed_in[table[0]]
        dotted = ".".join((*table, key.group(2)))
        sites.append((number, dotted, key.start(2), key.end(2), allowed))
        for inline in _INLINE.finditer(line.split("#", 1)[0]):
            sites.append((number, f"{dotted}.{inline.group(2)}", inline.start(2),
                          inline.end(2), distribution_keys))
    return sites


SITES = _sites()


def test_the_sites_cover_every_table_and_key_of_the_example():
    keys = {s[1] for s in SITES}
    assert {"case", "evidence.throw", "evidence.throw.sd", "impact_point.source",
            "priors.f_p.mean", "priors.speed.distribution", "sampling.percentiles",
            "parameters.s_1"} <= keys
    assert len(SITES) > 40
    for number, dotted, *_ in SITES:  # the line finder finds each where it is
        assert key_line(EXAMPLE, dotted) == number, dotted


@SLOW
@given(site=st.sampled_from(SITES), edit=st.sampled_from(("insert", "delete", "replace")),
       where=st.integers(0, 30), char=st.sampled_from("abcdefghijklmnopqrstuvwxyz_"))
def test_a_misspelt_key_is_refused_naming_it_and_its_line(site, edit, where, char, tmp_path,
                                                           capsys):
    number, dotted, start, end, allowed = site
    name = EXAMPLE.splitlines()[number - 1][start:end]
    i = where % (len(name) + (edit == "insert"))
    wrong = {"insert": name[:i] + char + name[i:], "delete": name[:i] + name[i + 1:],
             "replace": name[:i] + char + name[i + 1:]}[edit]
    if not wrong or wrong == name or wrong in allowed:
        return  # not a misspelling (another valid name, or none)
    lines = EXAMPLE.splitlines()
    lines[number - 1] = lines[number - 1][:start] + wrong + lines[number - 1][end:]
    line = _refused("\n".join(lines) + "\n", tmp_path, capsys)
    key = ".".join((*dotted.split(".")[:-1], wrong))
    assert f"line {number}: {key}: " in line, line
    assert "not" in line and "use " in line  # what it is not, and what to use


def _number_sites():
    """Every number of the example: (line number, dotted key, start, end)."""
    out = []
    number_re = re.compile(r"(?<![\w.])[+-]?\d[\d_]*(?:\.\d+)?(?![\w.-])")
    for number, line, dotted in ((s[0], EXAMPLE.splitlines()[s[0] - 1], s[1]) for s in SITES):
        code = line.split("#", 1)[0]
        if "{" in code and dotted.count(".") == 1:
            continue  # the inline table's own site: its numbers are the inner keys'
        if dotted.endswith(".date") or "=" not in code:
            continue
        value_at = code.index("=") + 1
        if code[value_at:].lstrip().startswith('"'):
            continue  # text
        if dotted.count(".") == 2 and dotted.split(".")[0] == "priors":
            # the number right after "name ="
            m = re.search(rf"\b{dotted.split('.')[-1]}\s*=\s*", code)
            value_at = m.end()
            m = number_re.match(code, value_at)
            if m:
                out.append((number, dotted, m.start(), m.end()))
            continue
        for m in number_re.finditer(code, value_at):
            out.append((number, dotted, m.start(), m.end()))
    return out


NUMBER_SITES = _number_sites()


def _bad_forms(text: str):
    decimal_comma = text.replace(".", ",") if "." in text else f"{text},5"
    return {
        "text": f'"{text}"', "date": "2024-05-01", "datetime": "2024-05-01T08:30:00",
        "time": "08:30:00", "truth": "true", "decimal comma": decimal_comma,
        "unit": f"{text} m", "not finite": "nan",
    }


def test_the_number_sites_are_every_number_of_the_example():
    keys = [s[1] for s in NUMBER_SITES]
    assert "evidence.throw.value" in keys and "priors.a_2.sd" in keys
    assert keys.count("sampling.percentiles") == 3
    assert len(NUMBER_SITES) == 21


@pytest.mark.parametrize("form", tuple(_bad_forms("1.0")))
@pytest.mark.parametrize("site", NUMBER_SITES, ids=lambda s: f"{s[1]}@{s[2]}")
def test_a_number_written_any_other_way_is_refused_naming_its_line(site, form, tmp_path,
                                                                    capsys):
    # every number of the example, every way of writing it wrongly: the whole class
    number, dotted, start, end = site
    lines = EXAMPLE.splitlines()
    written = lines[number - 1][start:end]
    bad = _bad_forms(written)[form]
    lines[number - 1] = lines[number - 1][:start] + bad + lines[number - 1][end:]
    line = _refused("\n".join(lines) + "\n", tmp_path, capsys)
    assert f"line {number}" in line, line
    if form in ("decimal comma",):
        assert "comma" in line, line
    elif form == "unit":
        assert "no unit beside it" in line, line
    else:  # TOML reads it, as the wrong type: the key is named
        assert f"line {number}: {dotted}: " in line, line


SD_SITES = [s for s in NUMBER_SITES if s[1].endswith(".sd")]


@SLOW
@given(site=st.sampled_from(SD_SITES),
       sd=st.floats(max_value=0.0, allow_nan=False, allow_infinity=False))
def test_an_sd_at_or_below_zero_is_refused_naming_it(site, sd, tmp_path, capsys):
    number, dotted, start, end = site
    if dotted == "impact_point.sd" and sd == 0:
        return  # an impact point known exactly is allowed (the same as no [impact_point])
    lines = EXAMPLE.splitlines()
    lines[number - 1] = lines[number - 1][:start] + repr(sd) + lines[number - 1][end:]
    line = _refused("\n".join(lines) + "\n", tmp_path, capsys)
    assert f"line {number}: {dotted}: " in line, line
    assert "> 0" in line or ">= 0" in line


REQUIRED = [s for s in SITES if s[1] == "case.units"
            or re.fullmatch(r"evidence\.\w+\.(value|sd|source)", s[1])]


@pytest.mark.parametrize("site", REQUIRED, ids=lambda s: s[1])
def test_a_required_key_left_out_is_refused_naming_it(site, tmp_path, capsys):
    number, dotted = site[:2]
    lines = EXAMPLE.splitlines()
    del lines[number - 1]
    line = _refused("\n".join(lines) + "\n", tmp_path, capsys)
    table_line = key_line(EXAMPLE, dotted.rsplit(".", 1)[0])
    assert f"line {table_line}: {dotted}: is required" in line, line


@pytest.mark.parametrize("text, key", [
    ("", "case.units"),
    ('[case]\nunits = "km/h"\n', "evidence"),
    ('[case]\nunits = "kmh"\n', "case.units"),
    ('[case]\nunits = "mph"\nlength_units = "yd"\n', "case.length_units"),
    ('[case]\nunits = "km/h"\ncollision = "side"\n', "case.collision"),
    ('[case]\nunits = "km/h"\ndate = "2024-05-01"\n', "case.date"),
    ('[cases]\nunits = "km/h"\n', "cases"),
])
def test_other_refusals_of_the_case_table(text, key, tmp_path, capsys):
    line = _refused(text, tmp_path, capsys)
    assert f": {key}: " in line, line


_ONE_ITEM = '[case]\nunits = "km/h"\n[evidence.throw]\nvalue = 18.0\nsd = 0.3\nsource = "x"\n'


@pytest.mark.parametrize("extra, key", [
    ("[priors]\nf_p = 0.8\n", "priors.f_p"),
    ('[priors]\nf_p = { distribution = "normal", mean = 0.8, sd = 0 }\n', "priors.f_p.sd"),
    ('[priors]\nf_p = { distribution = "normal", mean = 0.8 }\n', "priors.f_p.sd"),
    ('[priors]\nf_p = { distribution = "gauss", mean = 0.8, sd = 0.2 }\n',
     "priors.f_p.distribution"),
    ('[priors]\nf_p = { distribution = "uniform", low = 0.9, high = 0.7 }\n', "priors.f_p"),
    ('[priors]\ng = { distribution = "normal", mean = 9.81, sd = 0.1 }\n', "priors.g"),
    ('[parameters]\nf_p = { distribution = "normal", mean = 0.8, sd = 0.2 }\n',
     "parameters.f_p"),
    ('[parameters]\ntheta = 95\n', "parameters.theta"),
    ('[parameters]\nf_p = 0.8\n[priors]\nf_p = { distribution = "normal", mean = 0.8, '
     'sd = 0.2 }\n', "parameters.f_p"),
    ("[sampling]\nn = 1e5\n", "sampling.n"),
    ("[sampling]\nn = 10\n", "sampling.n"),
    ("[sampling]\nseed = -1\n", "sampling.seed"),
    ("[sampling]\npercentiles = [95, 5]\n", "sampling.percentiles"),
    ("[sampling]\npercentiles = [2,5, 50, 97,5]\n", "sampling.percentiles"),
    ("[sampling]\npercentiles = [5, 150]\n", "sampling.percentiles"),
    ("[impact_point]\nsd = 0.8\nrange = [-1.0, 1.0]\n", "impact_point"),
    ("[impact_point]\nrange = [-1,5]\n", "impact_point.range"),
    ("[impact_point]\nrange = [1.0, -1.0]\n", "impact_point.range"),
])
def test_refusals_of_priors_parameters_sampling(extra, key, tmp_path, capsys):
    line = _refused(_ONE_ITEM + extra, tmp_path, capsys)
    number = key_line(_ONE_ITEM + extra, key)
    assert f"line {number}: {key}: " in line, line


def test_a_file_that_cannot_be_read_is_one_line(tmp_path, capsys):
    status, _, err = run(["reconstruct", str(tmp_path / "missing.toml")], capsys)
    assert status == 2 and "cannot read it" in err and len(err.splitlines()) == 1
    path = tmp_path / "latin1.toml"
    path.write_bytes(_ONE_ITEM.replace('"x"', '"Straße"').encode("latin-1"))
    status, _, err = run(["reconstruct", str(path)], capsys)
    assert status == 2 and "is not UTF-8" in err
    status, _, err = run(["reconstruct"], capsys)
    assert status == 2 and "CASE:" in err
    status, _, err = run(["reconstruct", "--example", "--json"], capsys)
    assert status == 2 and "--example" in err


def test_a_case_file_error_is_an_input_error_with_its_key_and_line():
    with pytest.raises(CaseFileError) as info:
        read_case_file(_ONE_ITEM.replace("sd = 0.3", "sd = -0.3"), "c.toml")
    assert (info.value.key, info.value.line) == ("evidence.throw.sd", 5)
    assert info.value.parameter == "c.toml line 5: evidence.throw.sd"


# ----------------------------------------------------------------------------- the core's refusals


def test_too_few_effective_draws_prints_no_range_and_keeps_the_old_report(tmp_path, capsys):
    text = EXAMPLE.replace("n = 100_000 ", "n = 1_000   ")
    report = tmp_path / "case.pdf"
    report.write_bytes(b"the previous report")
    path = tmp_path / "small.toml"
    path.write_text(text, encoding="utf-8")
    for extra in ([], ["--json"], ["--report", str(report)]):
        status, out, err = run(["reconstruct", str(path), *extra], capsys)
        assert (status, out) == (2, ""), err
        assert f"line {key_line(text, 'sampling.n')}: sampling.n: " in err
        assert "effective size" in err and len(err.splitlines()) == 1
    assert report.read_bytes() == b"the previous report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.pdf", "small.toml"]


def test_vehicle_evidence_without_a_2_is_blamed_on_a_2(tmp_path, capsys):
    text = "\n".join(line for line in EXAMPLE.splitlines() if not line.startswith("a_2"))
    line = _refused(text + "\n", tmp_path, capsys)
    assert "parameters.a_2: vehicle_rest needs the vehicle's braking a_2" in line


CONFLICTING = """\
[case]
units = "m/s"

[evidence.throw]
value = 18.0
sd = 0.1
source = "tape"

[evidence.ground_contact]
value = 17.9
sd = 0.1
source = "a mark 10 cm short of the rest position"

[priors]
f_p = { distribution = "normal", mean = 0.8, sd = 0.2 }
theta = { distribution = "normal", mean = 4.21, sd = 0.8 }

[sampling]
n = 20_000
"""


def test_conflicts_are_shown_by_the_text_the_json_and_the_report(tmp_path, capsys):
    # docs/evidence.md's example of items that contradict each other
    path = tmp_path / "conflict.toml"
    path.write_text(CONFLICTING, encoding="utf-8")
    p = pt.reconstruct(throw=(18.0, 0.1), ground_contact=(17.9, 0.1), **pt.FIG6_SPREADS,
                       n=20_000, seed=1)
    expected = [(c.kind, c.name) for c in p.conflicts]
    assert ("evidence", "throw") in expected and ("evidence", "ground_contact") in expected
    status, out, err = run(["reconstruct", str(path), "--json"], capsys)
    assert status == 0, err
    d = json.loads(out)
    assert [(c["kind"], c["name"]) for c in d["conflicts"]] == expected
    status, out, err = run(["reconstruct", str(path), "--report", str(tmp_path / "c.html")],
                           capsys)
    assert status == 0, err
    assert f"CONFLICTS ({len(expected)}): read them before using the range" in out
    for c in d["conflicts"]:
        assert c["message"] in flat(out)
    page = (tmp_path / "c.html").read_text(encoding="utf-8")
    assert f"Conflicts ({len(expected)})" in page
    assert "CONFLICT" in page and d["conflicts"][0]["message"].split(" lies")[0] in page


# ----------------------------------------------------------------------------- the report


@pytest.fixture(scope="module")
def pdf_report(example_file, tmp_path_factory):
    folder = tmp_path_factory.mktemp("report")
    env = {**os.environ, "SOURCE_DATE_EPOCH": EPOCH,
           "PYTHONPATH": os.pathsep.join(sys.path)}
    paths = []
    for name in ("a.pdf", "b.pdf"):
        path = folder / name
        done = subprocess.run([sys.executable, "-m", "pedthrow_calc", "reconstruct",
                               str(example_file), "--report", str(path)],
                              capture_output=True, text=True, timeout=300, env=env)
        assert done.returncode == 0, done.stderr
        paths.append(path)
    return paths


def test_report_is_byte_reproducible_with_source_date_epoch(pdf_report):
    a, b = pdf_report
    assert a.read_bytes()[:5] == b"%PDF-"
    assert a.read_bytes() == b.read_bytes()
    assert sorted(p.name for p in a.parent.iterdir()) == ["a.pdf", "b.pdf"]  # no .part left


def test_report_holds_the_json_numbers_sources_checks_and_method(pdf_report, example_json):
    text = pdf_text(pdf_report[0])
    d, u = example_json, "km/h"
    s = d["speed"]
    assert f"v_c0 = {format_value(s['median'], u)} (median)" in text
    assert (f"5th-95th percentile {format_value(s['low'], u)} - "
            f"{format_value(s['high'], u)}") in text
    assert f"{d['ess']:,.0f}" in text and f"{d['pareto_k']:.2f}" in text
    assert "Conflicts: none." in text
    assert "2023-11-14; pedthrow" in text  # the date of SOURCE_DATE_EPOCH
    for row in d["evidence"]:
        assert flat(row["source"]) in text, row["source"]
        assert (f"{format_value(row['check']['low'], 'm')} to "
                f"{format_value(row['check']['high'], 'm')}") in text
        assert f"{row['check']['probability']:.3f}" in text
    ip = d["impact_point"]
    assert f"lay {format_value(abs(ip['median']), 'm')} before the estimated one" in text
    assert flat(d["method"]) in text
    for name, row in d["parameters"].items():
        assert f"{name} {row['prior']}" in text
    assert "Figure 1. The impact speed" in text and "Figure 2. Where the true point" in text
    assert f"pedthrow reconstruct {d['case_file']} --json" in text
    assert d["case_file_sha256"] in text
    for line in EXAMPLE.splitlines()[8:12]:  # the case file, line by line
        assert flat(line) in text


def test_report_to_a_bad_name_fails_before_computing(tmp_path, example_file, capsys):
    for name, blame in (("case.docx", "must name a .pdf or .html"),
                        ("missing/case.pdf", "does not exist")):
        status, out, err = run(["reconstruct", str(example_file), "--report",
                                str(tmp_path / name)], capsys)
        assert (status, out) == (2, "") and blame in err and len(err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------------------- the docs


def _block(page: str, lang: str, after: str) -> str:
    """The first fenced block of ``lang`` after the heading ``after``."""
    section = page.split(after, 1)[1]
    return section.split(f"```{lang}\n", 1)[1].split("```", 1)[0]


def test_the_docs_worked_case_is_the_example_and_the_commands_answer(tmp_path, capsys,
                                                                     monkeypatch):
    page = EVIDENCE_PAGE.read_text(encoding="utf-8")
    heading = "## A worked case, from the case file to the report"
    assert heading in page
    assert _block(page, "toml", heading) == EXAMPLE
    shown = _block(page, "text", heading)
    assert shown.startswith("$ pedthrow reconstruct case.toml\n")
    monkeypatch.chdir(tmp_path)
    Path("case.toml").write_text(EXAMPLE, encoding="utf-8")
    status, out, err = run(["reconstruct", "case.toml"], capsys)
    assert status == 0, err
    assert shown.split("\n", 1)[1] == out


# ----------------------------------------------------------------------------- the window


def _panel(units="km/h"):
    from pedthrow_calc.evidence_form import EvidenceForm
    from pedthrow_calc.form import CalculatorForm

    main = CalculatorForm(units=units)
    return main, EvidenceForm(main)


def _fill(form, rows):
    for name, (value, sd, source) in rows.items():
        for column, text in zip(("value", "sd", "source"), (value, sd, source), strict=True):
            form.set_item(name, column, text)


def test_the_panel_gives_the_cores_numbers_with_the_main_windows_priors():
    main, form = _panel("km/h")
    _fill(form, {"throw": ("18", "0.3", "tape"), "ground_contact": ("9", "0.5", "scuff")})
    form.set("impact_sd", "0.8")
    result = form.reconstruct()
    assert result.ok, result.status
    # the main window's spread fields start at Fig 6's sds around the preset's values
    assert main.spreads["f_p"] == "0.20" and main.spreads["theta"] == "0.80"
    p = pt.reconstruct(throw=(18.0, 0.3), ground_contact=(9.0, 0.5), impact_point_sd=0.8,
                       f_p=pt.Normal(0.74, 0.20), theta=pt.Normal(5.9, 0.80), n=20_000,
                       seed=1)
    assert result.result.posterior.speed_percentiles == p.speed_percentiles
    assert result.text.startswith("Impact speed from all the evidence of a case")
    assert format_value(from_si(p.median, "km/h"), "km/h") in result.status
    # a value typed in the main window is fixed; its spread cleared, it is no prior
    main.set("h", "1.1")
    main.set_spread("theta", "")
    result = form.reconstruct()
    q = pt.reconstruct(throw=(18.0, 0.3), ground_contact=(9.0, 0.5), impact_point_sd=0.8,
                       f_p=pt.Normal(0.74, 0.20), h=1.1, n=20_000, seed=1)
    assert result.result.posterior.median == q.median


def test_the_panel_in_mph_converts_its_fields_once():
    main, form = _panel("mph")
    _fill(form, {"throw": ("59", "1", "wheel"), "speed": ("35", "3", "video")})
    form.set("speed_prior", "U(5, 100)")
    result = form.reconstruct()
    assert result.ok, result.status
    p = pt.reconstruct(throw=(to_si(59.0, "ft"), to_si(1.0, "ft")),
                       speed=(to_si(35.0, "mph"), to_si(3.0, "mph")),
                       speed_prior=pt.Uniform(to_si(5.0, "mph"), to_si(100.0, "mph")),
                       f_p=pt.Normal(0.74, 0.20), theta=pt.Normal(5.9, 0.80), n=20_000,
                       seed=1)
    assert result.result.posterior.speed_percentiles == p.speed_percentiles


@settings(max_examples=40, deadline=None)
@given(where=st.sampled_from([("throw", "value"), ("throw", "sd"), "impact_sd", "a_2",
                              "samples", "seed"]),
       text=st.sampled_from(["1,5", "2024-05-01", "12:30", "abc", "18 m", "TRUE", "nan",
                             "-1", "1 000"]))
def test_a_bad_field_is_marked_and_gives_no_answer(where, text):
    _, form = _panel()
    _fill(form, {"throw": ("18", "0.3", "tape")})
    if isinstance(where, tuple):
        form.set_item(*where, text)
    else:
        form.set(where, text)
    result = form.reconstruct()
    if where == ("throw", "value") and text == "-1":
        return  # a distance may be negative (from the estimated point of impact)
    assert not result.ok and result.text == ""
    assert where in result.errors, (result.errors, result.status)


def test_a_missing_source_or_sd_is_marked_and_a_refused_posterior_shows_no_range():
    _, form = _panel()
    _fill(form, {"throw": ("18", "", "")})
    result = form.reconstruct()
    assert {("throw", "sd"), ("throw", "source")} <= set(result.errors)
    _fill(form, {"throw": ("18", "0.3", "tape"), "vehicle_rest": ("24", "0.6", "tape")})
    result = form.reconstruct()  # vehicle evidence without a_2
    assert not result.ok and "a_2" in result.errors
    form.set("a_2", "0.7")
    form.set("samples", "1000")
    result = form.reconstruct()  # fewer than 1000 effective draws: no range
    assert not result.ok and "samples" in result.errors and result.text == ""
    assert "effective size" in result.status


PANEL_SCRIPT = r"""
import json, sys, tkinter as tk
from pedthrow_calc import evidence_panel, gui

folder = sys.argv[1]
root = tk.Tk()
seen = {}
try:
    window = gui.CalculatorWindow(root, units="km/h")
    panel = window.open_evidence()
    root.update()
    seen["viewable"] = bool(panel.root.winfo_viewable())
    seen["one panel"] = window.open_evidence() is panel
    for column, text in (("value", "18"), ("sd", "-0.3"), ("source", "tape")):
        panel.entries[("throw", column)].insert(0, text)
    panel.reconstruct_button.invoke()
    root.update()
    seen["bad marked"] = panel.entries[("throw", "sd")].cget("background") == evidence_panel._BAD
    seen["bad hint"] = panel.hints["throw"].cget("text")
    seen["bad text"] = panel.text.get("1.0", "end").strip()
    panel.entries[("throw", "sd")].delete(0, "end")
    panel.entries[("throw", "sd")].insert(0, "0.3")
    panel.reconstruct_button.invoke()
    root.update()
    result = panel.result
    seen["ok"] = result.ok
    seen["unmarked"] = panel.entries[("throw", "sd")].cget("background") != evidence_panel._BAD
    seen["text shown"] = panel.text.get("1.0", "end").rstrip("\n") == result.text
    seen["status shown"] = panel.status_var.get() == result.status
    seen["median"] = result.result.posterior.median
    seen["saved"] = panel.save_report(folder + "/panel.pdf")
    seen["refused"] = not panel.save_report(folder + "/panel.odt")
    seen["refused status"] = panel.status_var.get()
finally:
    root.destroy()
print(json.dumps(seen))
"""


def test_the_panel_under_xvfb(xvfb_display, tmp_path):
    # The real widgets, in a process of its own (a Tk connection left in the test process
    # would outlive this module's X server).
    pytest.importorskip("tkinter")
    done = subprocess.run([sys.executable, "-c", PANEL_SCRIPT, str(tmp_path)],
                          capture_output=True, text=True, timeout=300,
                          env={**os.environ, "DISPLAY": xvfb_display,
                               "PYTHONPATH": os.pathsep.join(sys.path)})
    assert done.returncode == 0, done.stderr
    seen = json.loads(done.stdout.splitlines()[-1])
    assert seen["viewable"] and seen["one panel"]
    assert seen["bad marked"] and "> 0" in seen["bad hint"] and seen["bad text"] == ""
    assert seen["ok"] and seen["unmarked"] and seen["text shown"] and seen["status shown"]
    p = pt.reconstruct(throw=(18.0, 0.3), f_p=pt.Normal(0.74, 0.20),
                       theta=pt.Normal(5.9, 0.80), n=20_000, seed=1)
    assert seen["median"] == p.median
    assert seen["saved"] and (tmp_path / "panel.pdf").read_bytes()[:5] == b"%PDF-"
    assert seen["refused"] and seen["refused status"].startswith("not saved")
