"""``pedthrow report``: the case report (PDF, HTML) holds the numbers of ``pedthrow range ...
--sensitivity --json`` and ``pedthrow speed ... --json`` for the same case, at the precision
it prints them; it has its pages and figures; it is the same file every time but for the
creation date; a bad case exits 2 with one line and leaves no file.

The text is read back with ``pdftotext -layout`` (poppler-utils, installed by scripts/setup;
a missing pdftotext fails in CI and skips elsewhere). A printed number must equal the JSON
value formatted with the decimals printed (``f"{value:.{d}f}"``): that is what "equal at the
printed precision" means, and it fails for any difference larger than the last printed digit's
rounding. The reconstruction form Eq 17 is checked against the paper's statement that it is a
true inverse of the model on a flat road (Brach & Han, "Reconstruction throw model").
"""

from __future__ import annotations

import base64
import json
import os
import re
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from calculator_run import require_tool, run
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow_calc import cli, report
from pedthrow_calc.case import MODEL_PARAMETERS, InputError
from pedthrow_calc.files import write_atomically

EPOCH = "1700000000"  # 2023-11-14 22:13:20 UTC: SOURCE_DATE_EPOCH for byte-identical runs
OPTION = {p.name: p.option for p in MODEL_PARAMETERS}


def run_json(args, capsys):
    status, out, err = run([*args, "--json"], capsys)
    assert status == 0, err
    return json.loads(out)


def pdf_text(path) -> str:
    done = subprocess.run([require_tool("pdftotext"), "-layout", str(path), "-"],
                          capture_output=True, text=True, check=True, timeout=60)
    return done.stdout


def pdf_info(path) -> dict:
    done = subprocess.run([require_tool("pdfinfo"), str(path)], capture_output=True, text=True,
                          check=True, timeout=60)
    return dict(line.split(":", 1) for line in done.stdout.splitlines() if ":" in line)


def printed(text: str, label: str, unit: str = "") -> str:
    """The number (or n/a) printed after ``label`` (a regex) in the layout text."""
    pattern = label + r"\s+(-?[0-9][0-9.,]*|n/a)" + (r"\s*" + re.escape(unit) if unit else "")
    match = re.search(pattern, text)
    assert match, f"{label!r} not found in the report's text"
    return match.groups()[-1]  # the last group: the label may have groups of its own


def same(shown: str, value) -> bool:
    """``shown`` is ``value`` at the printed precision (or both are n/a)."""
    if shown == "n/a" or value is None:
        return shown == "n/a" and value is None
    shown = shown.replace(",", "")
    decimals = len(shown.split(".")[1]) if "." in shown else 0
    return shown == f"{value:.{decimals}f}"


def ordinal(q: float) -> str:
    return report.ordinal(q)


# the cases: (report arguments besides THROW and -o, what they exercise)
CASES = {
    "fig6-kmh": ["18.78", "--preset", "fig6", "--units", "km/h", "--case", "2024/117"],
    "mph-grade": ["61.6", "--units", "mph", "--spread", "throw=1.5", "--spread", "f_p=0.05",
                  "--phi", "-2", "--paper", "letter"],
    "forward": ["7", "--collision", "forward", "--spread", "alpha=U(1.1, 1.3)",
                "--percentiles", "2.5,50,97.5", "--samples", "20000", "--seed", "7"],
    "defaults": ["18.78"],
    "bilinear": ["18.78", "--x-L-bilinear", "0.4", "1.4", "5", "20", "--spread", "f_p=0.05",
                 "--samples", "5000"],
}
_REPORT_ONLY = {"--case": 1, "--paper": 1, "-o": 1}


def _range_args(args: list[str]) -> list[str]:
    """The report's arguments as ``pedthrow range`` takes them (no --case, --paper)."""
    out, skip = [], 0
    for word in args:
        if skip:
            skip -= 1
            continue
        if word in _REPORT_ONLY:
            skip = _REPORT_ONLY[word]
            continue
        out.append(word)
    if not any(w in ("--spread", "--preset") for w in out):
        out += ["--spread", "f_p=0.20", "--spread", "theta=0.80"]  # the report's default
    return ["range", *out, "--sensitivity"]


def _speed_args(args: list[str], range_json: dict) -> list[str]:
    """``pedthrow speed`` for the case at every input's central value."""
    words = [w for w in _range_args(args)[1:] if w != "--sensitivity"]
    out, i = [], 0
    while i < len(words):
        if words[i] in ("--spread", "--preset", "--samples", "--seed", "--percentiles"):
            i += 2
            continue
        out.append(words[i])
        i += 1
    for name in range_json["spreads"]:
        if name == "throw" or OPTION[name] in out:
            continue
        out += [OPTION[name], repr(range_json["parameters"][name])]
    return ["speed", *out]


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    """Each case's PDF (written in-process) and the JSON of the same case."""
    directory = tmp_path_factory.mktemp("reports")
    out = {}
    for key, args in CASES.items():
        path = directory / f"{key}.pdf"
        assert cli.main([*["report", *args], "-o", str(path)]) == 0
        out[key] = path
    return out


def _json(args, capsys) -> tuple[dict, dict]:
    rng = run_json(_range_args(args), capsys)
    speed = run_json(_speed_args(args, rng), capsys)
    return rng, speed


@pytest.mark.parametrize("key", list(CASES))
def test_report_text_equals_the_json_of_the_same_case(reports, key, capsys):
    args = CASES[key]
    text = pdf_text(reports[key])
    rng, speed = _json(args, capsys)
    unit = rng["units"]["speed"]
    # the exact inverse: one number, from both calls
    shown = printed(text, r"impact speed v_c0, exact inverse of Eqs 1-10", unit)
    assert same(shown, rng["deterministic_speed"]) and same(shown, speed["vehicle_speed"])
    # the range: every percentile, named, and mean and sd
    for row in rng["percentiles"]:
        q = row["percentile"]
        shown = printed(text, rf"range: {re.escape(ordinal(q))} percentile( \(\w+\))?", unit)
        assert same(shown, row["speed"]), (q, shown, row["speed"])
    assert same(printed(text, "mean of the draws", unit), rng["mean"])
    assert same(printed(text, "standard deviation of the draws", unit), rng["sd"])
    assert f"{rng['samples']:,} draws, seed {rng['seed']}" in text
    # the speed at Table 1's f_p bounds, every other input central
    for f_p in ("0.70", "0.80"):
        words = _speed_args(args, rng)
        if "--f-p" in words:
            words[words.index("--f-p") + 1] = f_p
        else:
            words += ["--f-p", f_p]
        expected = run_json(words, capsys)["vehicle_speed"]
        assert same(printed(text, rf"deterministic speed at f_p = {f_p}", unit), expected)
    # the inputs, as given or preset, with up to 6 significant digits
    assert printed(text, r"s_p throw distance", rng["units"]["length"]) == \
        f"{rng['throw_distance']:.6g}"
    for name, value in rng["parameters"].items():
        if isinstance(value, dict):  # the bilinear x_L: four numbers
            assert f"{value['x1']:.6g} {rng['units']['length']} up to" in text
            continue
        symbol = report.SYMBOLS[name]
        label = next(p.label for p in MODEL_PARAMETERS if p.name == name)
        shown = printed(text, rf"{re.escape(symbol)} {re.escape(label)}")
        assert shown == f"{value:.6g}", (name, shown, value)
    # the comparison: Eq 12, Searle, v_p0, f_eq from `speed --json`
    comparisons = {c["key"]: c["value"] for c in speed["comparison"]}
    for key_, label in (("index_evans-smith", r"index, Evans & Smith\s+Eq 12"),
                        ("index_happer", r"index, Happer et al\.\s+Eq 12"),
                        ("searle_min", r"Searle, minimum\s+Searle 1983"),
                        ("searle_max", r"Searle, maximum\s+Searle 1983")):
        assert same(printed(text, label), comparisons[key_]), key_
    assert same(printed(text, r"Brach & Han, launch v_p0\s+Eq 2", unit),
                speed["components"]["v_p0"])
    assert same(printed(text, r"drag index f_eq\s+Eq 13"), speed["f_eq"])
    # Eq 17: the paper's "true inverse" of the model on a flat road; n/a on a grade
    eq17 = printed(text, r"Brach & Han, Eq 17\s+Eqs 15-18")
    if float(rng["parameters"]["phi"]) == 0.0:
        assert same(eq17, rng["deterministic_speed"])
    else:
        assert eq17 == "n/a" and "it assumes a flat road" in text
    # the sensitivity: each spread parameter's speeds at its low and high value
    for row in rng["sensitivity"]["rows"]:
        if row["low"] is None:
            continue
        symbol = re.escape(report.SYMBOLS[row["parameter"]])
        match = re.search(rf"\n\s*{symbol}\s[^\n]*?\s(-?[0-9.]+)\s*{re.escape(unit)}\s+"
                          rf"(-?[0-9.]+)\s*{re.escape(unit)}\s+(-?[0-9.]+)\s*{re.escape(unit)}",
                          text)
        assert match, row["parameter"]
        low, high, effect = match.groups()
        assert same(low, row["speed_low"]) and same(high, row["speed_high"])
        assert same(effect, abs(row["speed_high"] - row["speed_low"]))
    # the command that prints these numbers is in the report
    assert "pedthrow range" in text and "--sensitivity" in text


def test_report_pages_paper_and_metadata(reports):
    a4 = pdf_info(reports["fig6-kmh"])
    assert int(a4["Pages"]) >= 3
    assert "595" in a4["Page size"] and "841" in a4["Page size"]  # A4, 210 x 297 mm
    assert a4["Title"].strip() == "Impact speed from pedestrian throw distance: 2024/117"
    assert a4["Creator"].strip().startswith("pedthrow ")
    letter = pdf_info(reports["mph-grade"])
    assert "612 x 792" in letter["Page size"]  # US Letter, 8.5 x 11 in
    text = pdf_text(reports["fig6-kmh"])
    footers = re.findall(r"page (\d+) of (\d+)", text)
    assert [int(i) for i, _ in footers] == list(range(1, int(a4["Pages"]) + 1))


def test_report_sections_and_sources(reports):
    text = " ".join(pdf_text(reports["fig6-kmh"]).split())  # a table cell wraps its text
    for heading in ("1 Result", "2 Inputs", "3 Comparison", "4 Figures",
                    "5 Sensitivity, one parameter at a time", "6 Equations used",
                    "7 Assumptions and limits", "8 References"):
        assert heading in text
    assert "case 2024/117" in text
    assert re.search(r"software\s+pedthrow \S+, numpy \S+, scipy \S+", text)
    # where each value came from: Table 1, the paper's fitted averages, Fig 3, Fig 6
    assert "fig6 mean" in text and "Fig 6: the paper's Monte Carlo" in text
    assert "Table 1 (adult)" in text and "Fig 3: bilinear in speed" in text
    assert "the paper states none" in text  # g: the paper gives no value
    defaults = " ".join(pdf_text(reports["defaults"]).split())
    assert "(default)" in defaults and "the standard deviations of the paper's Fig 6" in \
        defaults  # spreads the user did not give are named
    assert "average fitted launch angle" in defaults
    # claims the paper does not make are not in the report
    for wrong in ("25 m/s", "up to about 25", "validated"):
        assert wrong not in text


def _colored_pixels(pdf, page: int, tmp_path) -> int:
    """Pixels of colour (not grey: channels differing by more than 25 of 255) on ``page``
    rendered at 40 dpi; the range band, the lightest colour drawn, differs by 32."""
    import numpy as np
    from PIL import Image

    prefix = tmp_path / f"page{page}"
    subprocess.run([require_tool("pdftoppm"), "-r", "40", "-png", "-f", str(page), "-l", str(page),
                    str(pdf), str(prefix)], check=True, timeout=60)
    (png,) = tmp_path.glob(f"page{page}*.png")
    pixels = np.asarray(Image.open(png).convert("RGB"), dtype=int)
    return int(((pixels.max(axis=2) - pixels.min(axis=2)) > 25).sum())


def test_report_figures_are_drawn(reports, tmp_path):
    pdf = reports["fig6-kmh"]
    pages = int(pdf_info(pdf)["Pages"])
    found = {}
    for page in range(1, pages + 1):
        done = subprocess.run([require_tool("pdftotext"), "-f", str(page), "-l", str(page),
                               "-layout", str(pdf), "-"], capture_output=True, text=True,
                              check=True)
        for figure, words in (("throw-speed", "Throw distance and impact speed"),
                              ("distribution", "Monte Carlo distribution of the impact"),
                              ("sensitivity", "parameter at its 5th and 95th percentile")):
            if words in done.stdout:
                found[figure] = page
    assert set(found) == {"throw-speed", "distribution", "sensitivity"}, found
    for figure, page in found.items():
        # the band, the histogram, the bars: coloured areas, not an empty frame
        assert _colored_pixels(pdf, page, tmp_path) > 2000, figure


def test_report_is_the_same_file_but_for_the_creation_date(tmp_path, monkeypatch, capsys):
    args = ["report", "18.78", "--preset", "fig6", "--samples", "5000"]
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    first, second = tmp_path / "a.pdf", tmp_path / "b.pdf"
    assert run([*args, "-o", str(first)], capsys)[0] == 0
    assert run([*args, "-o", str(second)], capsys)[0] == 0
    assert first.read_bytes() == second.read_bytes()
    assert b"/CreationDate (D:20231114221320Z)" in first.read_bytes()
    monkeypatch.delenv("SOURCE_DATE_EPOCH")
    for _ in range(2):  # a run straddling midnight prints two dates: once more then
        third, fourth = tmp_path / "c.pdf", tmp_path / "d.pdf"
        assert run([*args, "-o", str(third)], capsys)[0] == 0
        assert run([*args, "-o", str(fourth)], capsys)[0] == 0
        masked = [re.sub(rb"/CreationDate \(D:[0-9Z+\-']+\)", b"", p.read_bytes())
                  for p in (third, fourth)]
        if pdf_info(third)["CreationDate"][:17] == pdf_info(fourth)["CreationDate"][:17]:
            break
    assert masked[0] == masked[1]
    assert third.read_bytes() != first.read_bytes()  # the date of the run, not a constant


def test_report_html_has_the_numbers_and_embedded_figures(tmp_path, capsys):
    path = tmp_path / "case.html"
    args = ["18.78", "--preset", "fig6", "--units", "km/h", "--case", "A&B <1>"]
    status, out, err = run(["report", *args, "-o", str(path)], capsys)
    assert status == 0, err
    page = path.read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>") and "A&amp;B &lt;1&gt;" in page
    images = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert len(images) == 4  # throw-speed, distribution, sensitivity, equations
    assert all(base64.b64decode(i).startswith(b"\x89PNG") for i in images)
    assert not re.search(r'(src|href)="(?!data:)', page)  # nothing outside the file
    rng, speed = _json(args, capsys)
    text = re.sub(r"<[^>]+>", " ", page)
    assert same(printed(text, r"impact speed v_c0, exact inverse of Eqs 1-10", "km/h"),
                speed["vehicle_speed"])
    assert same(printed(text, r"range: 5th percentile \(low\)", "km/h"), rng["low"])
    assert same(printed(text, r"range: 95th percentile \(high\)", "km/h"), rng["high"])


@pytest.mark.parametrize(
    "args, blame",
    [
        (["0.2"], "THROW"),  # below the model's minimum throw
        (["18.78", "--spread", "h=N(1, 0.5)"], "--spread h"),
        (["18.78", "--theta", "95"], "--theta"),
        (["18.78", "--percentiles", "5,50,101"], "--percentiles"),
        (["18.78", "--samples", "10"], "--samples"),
        (["18.78", "--case", "x" * 201], "--case"),
        (["18.78", "--preset", "fig6", "--spread", "f_p=N(0.9, 0.1)", "--f-p", "0.8"],
         "--spread f_p"),
    ],
)
def test_report_of_a_bad_case_exits_2_and_writes_nothing(tmp_path, capsys, args, blame):
    target = tmp_path / "case.pdf"
    status, out, err = run(["report", *args, "-o", str(target)], capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("pedthrow report: error: ")
    assert blame in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # no report, no temporary file


@pytest.mark.parametrize("name, blame", [("case.docx", "-o"), ("no-such-dir/case.pdf", "-o"),
                                         ("case", "-o")])
def test_report_bad_file_name_exits_2(tmp_path, capsys, name, blame):
    status, out, err = run(["report", "18.78", "-o", str(tmp_path / name)], capsys)
    assert status == 2 and err.count("\n") == 1 and blame in err
    assert list(tmp_path.iterdir()) == []


def test_report_bad_paper_is_refused_by_the_parser(tmp_path, capsys):
    status, _, err = run(["report", "18.78", "--paper", "a5", "-o", str(tmp_path / "x.pdf")],
                         capsys)
    assert status == 2 and err.count("\n") == 1 and "--paper" in err


def test_a_failure_while_writing_keeps_the_old_report(tmp_path, monkeypatch, capsys):
    target = tmp_path / "case.pdf"
    target.write_bytes(b"the old report")
    rep = report.compute_report("18.78", units=cli.Units(), samples="2000")

    def broken(*_args, **_kwargs):
        raise RuntimeError("disk full, say")

    from fpdf import FPDF

    monkeypatch.setattr(FPDF, "output", broken)
    with pytest.raises(RuntimeError):
        report.write_report(target, rep)
    assert target.read_bytes() == b"the old report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.pdf"]


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(throw=st.floats(3.0, 40.0).map(lambda x: round(x, 2)),
       units=st.sampled_from(["m/s", "km/h", "mph"]),
       collision=st.sampled_from(["wrap", "forward"]),
       sd=st.floats(0.01, 0.1).map(lambda x: round(x, 3)),
       seed=st.integers(0, 2**31))
def test_generated_cases_print_the_json_numbers(tmp_path, capsys, throw, units, collision, sd,
                                                seed):
    if units == "mph":
        throw = round(throw / 0.3048, 2)
    args = [str(throw), "--units", units, "--collision", collision, "--spread", f"f_p={sd}",
            "--spread", "throw=0.3", "--samples", "2000", "--seed", str(seed)]
    path = tmp_path / f"{seed}.pdf"
    status, _, err = run(["report", *args, "-o", str(path)], capsys)
    assert status == 0, err
    text = pdf_text(path)
    rng, speed = _json(args, capsys)
    assert same(printed(text, r"impact speed v_c0, exact inverse of Eqs 1-10", units),
                speed["vehicle_speed"])
    for name, key in (("5th", "low"), ("50th", "median"), ("95th", "high")):
        assert same(printed(text, rf"range: {name} percentile \(\w+\)", units), rng[key])
    assert same(printed(text, r"index, Happer et al\.\s+Eq 12"),
                next(c["value"] for c in speed["comparison"] if c["key"] == "index_happer"))


def test_compute_report_refuses_a_bad_case_before_drawing():
    with pytest.raises(InputError) as info:
        report.compute_report("0.2", units=cli.Units())
    assert info.value.parameter == "THROW"
    with pytest.raises(InputError) as info:
        report.report_format("case.txt")
    assert info.value.parameter == "-o"


# ------------------------------------------------------------------ writing the file
# (files.write_atomically itself: tests/test_calculator_files.py)


def test_a_full_disk_keeps_the_old_report_and_is_one_line(tmp_path, monkeypatch, capsys):
    import errno

    from pedthrow_calc import files

    target = tmp_path / "case.pdf"
    target.write_bytes(b"the old report")

    def full_disk(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files.os, "fsync", full_disk)  # the disk fills at the last moment
    status, out, err = run(["report", "18.78", "--samples", "500", "-o", str(target)], capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "-o: cannot write" in err and "No space left" in err
    assert target.read_bytes() == b"the old report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.pdf"]


def test_write_atomically_follows_a_link_and_refuses_a_folder(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("old")
    path.chmod(0o640)
    link = tmp_path / "link.txt"
    link.symlink_to(path)
    with write_atomically(link) as f:
        f.write("through the link")
    assert link.is_symlink() and path.read_text() == "through the link"
    assert stat.S_IMODE(path.stat().st_mode) == 0o640  # the replaced file's mode is kept
    with pytest.raises(IsADirectoryError), write_atomically(tmp_path, "wb") as f:
        f.write(b"x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "link.txt"]


def test_write_atomically_keeps_the_old_file_on_ctrl_c(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("old")
    with pytest.raises(KeyboardInterrupt), write_atomically(path) as f:
        f.write("half a fi")
        raise KeyboardInterrupt
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


_WITHOUT_TLS = r"""
import sys
sys.modules["ssl"] = sys.modules["_ssl"] = None  # a Python without TLS: `import ssl` fails
from pedthrow_calc import cli
status = cli.main(sys.argv[1:])
import urllib.error
import urllib.request
try:  # what the report's layout gave fpdf2 in place of https refuses, before any network
    urllib.request.build_opener().open("https://example.invalid/figure.png", timeout=1)
except urllib.error.URLError as error:
    print("refused:", error.reason)
sys.exit(status)
"""


def test_report_is_the_same_on_a_python_without_tls(tmp_path):
    # The frozen calculator is built without ssl (build/pedthrow.spec); fpdf2 subclasses
    # https classes at import, which layout._https_refused stands in for. The report must be
    # the same file, byte for byte, as with ssl, and an https address refused, not fetched.
    args = ["report", "18.78", "--preset", "fig6", "--samples", "5000"]
    root = Path(__file__).resolve().parents[1]  # this checkout's packages, not an install's
    paths = [str(root / part) for part in ("core", "addin", "workbooks", "calculator")]
    env = {**os.environ, "SOURCE_DATE_EPOCH": EPOCH,
           "PYTHONPATH": os.pathsep.join([*paths, os.environ.get("PYTHONPATH", "")])}
    plain, bare = tmp_path / "with-ssl.pdf", tmp_path / "without-ssl.pdf"
    for script, path in (("from pedthrow_calc import cli; import sys; "
                          "sys.exit(cli.main(sys.argv[1:]))", plain), (_WITHOUT_TLS, bare)):
        done = subprocess.run([sys.executable, "-c", script, *args, "-o", str(path)],
                              capture_output=True, text=True, env=env, timeout=300)
        assert done.returncode == 0, done.stderr
    assert "refused: this pedthrow has no TLS" in done.stdout
    assert bare.read_bytes() == plain.read_bytes()
