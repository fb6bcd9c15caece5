"""The documentation stands on its own.

* The Sphinx build (``python -m sphinx -W docs out/docs``) passes with warnings as errors: a
  broken cross-reference, a link to a missing page or section, or a malformed docstring fails
  it.
* Every page of ``docs/`` is linked from the README, and every public name of the core is in
  the API reference with a numpydoc docstring.
* Nothing a reader sees points outside the repository: no README or docs link leaves it, and
  no page, source file or generated workbook cell names the reference material the project
  was built from, an absolute path, or the numbered notes that once stood for docs/model.md.
* Every pointer "docs/model.md, 'Section'" in code, docs and workbook cells names a section
  that exists, so a reader who follows it finds it.
"""

from __future__ import annotations

import importlib.util
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.glob("*.md"))
MODEL = DOCS / "model.md"
THIS = Path(__file__).resolve()

# What must not appear in anything a reader of the repository sees (built so that this file
# does not contain them literally).
OUTSIDE = [re.compile(pattern) for pattern in (
    r"\.\./" + "shared",
    r"(?<![\w./])/" + r"work/",  # an absolute /work/... path, not build/work/
    "shared/" + "reference",
    r"brach-han-2001-throw-" + r"model\.md",
)]
NUMBERED_NOTE = re.compile("reference" + r"\s+note\s*\d", re.IGNORECASE)
POINTER = re.compile(r"docs/model\.md,\s*'([^']+)'")
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)")


def _need(*modules: str) -> None:
    """Skip where a documentation tool is missing on a developer's machine; in CI, fail."""
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"{', '.join(missing)} missing in CI: scripts/setup installs the "
                        "docs extra (pip install -e '.[docs]')")
        pytest.skip(f"{', '.join(missing)} not installed (pip install -e '.[docs]'); CI runs "
                    "this test")


def _slug(heading: str) -> str:
    """The anchor GitHub and myst-parser give a Markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _headings(page: Path) -> list[str]:
    out, fenced = [], False
    for line in page.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and re.match(r"#{1,6} ", line):
            out.append(line.lstrip("#").strip())
    return out


def _flat(text: str) -> str:
    """Text with line breaks, indentation and comment markers folded into single blanks, so
    that a pointer wrapped over two lines of a docstring or a comment still reads whole."""
    return re.sub(r"\s*\n\s*(#\s*)?", " ", text)


def _tracked_text_files() -> list[Path]:
    names = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT, capture_output=True, check=True,
    ).stdout.decode().split("\0")
    files = []
    for name in filter(None, names):
        path = ROOT / name
        if path.suffix in {".py", ".md", ".toml", ".sh", ".spec", ".c", ".txt", ".cfg"} or (
            path.parent.name == "scripts" or name.startswith(".ci/")
        ):
            if path.is_file() and path.resolve() != THIS:
                files.append(path)
    return files


@pytest.fixture(scope="module")
def workbook_texts(tmp_path_factory) -> list[tuple[str, str]]:
    """The generated workbooks' texts, read once for the tests of this module."""
    from pedthrow_workbooks import write_workbooks

    texts = []
    for path in write_workbooks(tmp_path_factory.mktemp("docs-workbooks") / "workbooks"):
        texts += _workbook_texts(path)
    return texts


_MAIN = "{http://schemas.openxmlformats.org/spreadsheetml/2006/main}"
_REL_ID = "{http://schemas.openxmlformats.org/officeDocument/2006/relationships}id"


def _workbook_texts(path: Path) -> list[tuple[str, str]]:
    """Every string an .xlsx shows: cell values (formulas included), cell notes,
    data-validation prompts and errors, headers and footers, read from its XML parts. A shared
    formula (the form a filled-down column is stored in: the Reconstruction template's 2,000
    rows of draws) is stored once, in its first cell; the cells below show that text with their
    references moved, which adds no pointer and no path, so the first cell stands for them
    (openpyxl would spend ten seconds moving the references of 244,000 cells)."""
    import posixpath
    import xml.etree.ElementTree as ET
    import zipfile

    def text_of(element) -> str:
        return "".join(t.text or "" for t in element.iter(f"{_MAIN}t"))

    texts = []
    with zipfile.ZipFile(path) as book:
        parts = set(book.namelist())

        def xml(part):
            return ET.fromstring(book.read(part))

        def targets(part) -> dict[str, str]:
            folder, name = posixpath.split(part)
            rels = posixpath.join(folder, "_rels", f"{name}.rels")
            if rels not in parts:
                return {}
            return {r.get("Id"): r.get("Target").lstrip("/") if r.get("Target").startswith("/")
                    else posixpath.normpath(posixpath.join(folder, r.get("Target")))
                    for r in xml(rels)}

        shared = ([text_of(si) for si in xml("xl/sharedStrings.xml").iter(f"{_MAIN}si")]
                  if "xl/sharedStrings.xml" in parts else [])
        sheets = targets("xl/workbook.xml")
        for sheet in xml("xl/workbook.xml").iter(f"{_MAIN}sheet"):
            part = sheets[sheet.get(_REL_ID)]
            where = f"{path.name}!{sheet.get('name')}"
            ws = xml(part)
            for cell in ws.iter(f"{_MAIN}c"):
                formula, kind = cell.find(f"{_MAIN}f"), cell.get("t")
                if formula is not None and formula.text:
                    texts.append((f"{where}!{cell.get('r')}", "=" + formula.text))
                elif kind == "inlineStr":
                    texts.append((f"{where}!{cell.get('r')}", text_of(cell)))
                elif kind == "s":
                    texts.append((f"{where}!{cell.get('r')}",
                                  shared[int(cell.find(f"{_MAIN}v").text)]))
            for dv in ws.iter(f"{_MAIN}dataValidation"):
                for attribute in ("prompt", "error", "promptTitle", "errorTitle"):
                    if dv.get(attribute):
                        texts.append((f"{where} (validation {dv.get('sqref')})",
                                      dv.get(attribute)))
            for header in ws.iter(f"{_MAIN}headerFooter"):
                texts += [(f"{where} (header/footer)", h.text) for h in header if h.text]
            for target in targets(part).values():
                if posixpath.basename(target).startswith("comment") and target in parts:
                    texts += [(f"{where}!{note.get('ref')} (note)", text_of(note))
                              for note in xml(target).iter(f"{_MAIN}comment")]
    return texts


# -- the build ---------------------------------------------------------------------------------

def test_sphinx_build_passes_with_warnings_as_errors(tmp_path):
    _need("sphinx", "numpydoc", "myst_parser", "pydata_sphinx_theme", "xlwings")
    out = tmp_path / "html"
    result = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-E",
         "-d", str(tmp_path / "doctrees"), str(DOCS), str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=900,
    )
    assert result.returncode == 0, result.stderr + result.stdout
    assert "WARNING" not in result.stderr and "ERROR" not in result.stderr, result.stderr
    for page in PAGES:
        assert (out / f"{page.stem}.html").is_file(), page.name
    # the API reference holds a page per public function, the core's and the add-in's
    assert (out / "generated" / "pedthrow.vehicle_speed.html").is_file()
    api = (out / "api.html").read_text(encoding="utf-8")
    assert "pedthrow_xl.udfs.VEHICLE_SPEED" in api


# -- links and pointers ------------------------------------------------------------------------

def test_every_docs_page_is_linked_from_the_readme():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    targets = {t.split("#")[0] for t in LINK.findall(readme)}
    missing = [p.name for p in PAGES if f"docs/{p.name}" not in targets]
    assert not missing, f"docs pages the README does not link: {missing}"


@pytest.mark.parametrize("page", [ROOT / "README.md", *PAGES], ids=lambda p: p.name)
def test_links_stay_inside_the_repository_and_resolve(page):
    text = page.read_text(encoding="utf-8")
    for target in LINK.findall(text):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):  # https:, mailto:, doi: ...
            continue
        path, _, anchor = target.partition("#")
        assert not path.startswith(("/", "~")), f"{page.name}: absolute link {target!r}"
        resolved = (page.parent / path).resolve() if path else page.resolve()
        assert resolved.is_relative_to(ROOT), f"{page.name}: {target!r} leaves the repository"
        assert resolved.exists(), f"{page.name}: {target!r} does not exist"
        if anchor and resolved.suffix == ".md":
            anchors = {_slug(h) for h in _headings(resolved)}
            assert anchor in anchors, f"{page.name}: no section #{anchor} in {resolved.name}"


def test_no_text_of_the_repository_points_outside_it():
    bad = []
    for path in _tracked_text_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        for needle in OUTSIDE:
            if needle.search(text):
                bad.append(f"{path.relative_to(ROOT)}: {needle.pattern!r}")
        if NUMBERED_NOTE.search(text):
            bad.append(f"{path.relative_to(ROOT)}: a pointer to a numbered note kept "
                       "elsewhere (point to a section of docs/model.md instead)")
    assert not bad, "\n".join(bad)


def test_no_generated_workbook_cell_points_outside_the_repository(workbook_texts):
    bad = []
    for where, text in workbook_texts:
        for needle in OUTSIDE:
            if needle.search(text):
                bad.append(f"{where}: {needle.pattern!r}")
        if NUMBERED_NOTE.search(text):
            bad.append(f"{where}: a pointer to a numbered note kept elsewhere")
        if re.search(r"\bREADME\b,\s*'", text):
            bad.append(f"{where}: points to a README section (the model is in docs/model.md)")
        if re.search(r"(^|[\s(])(/[A-Za-z0-9_.-]+){2,}", text) or re.search(r"[A-Z]:\\", text):
            bad.append(f"{where}: an absolute path: {text[:80]!r}")
    assert not bad, "\n".join(bad)


def _pointers(text: str) -> list[str]:
    return [" ".join(m.split()) for m in POINTER.findall(_flat(text))]


def test_every_pointer_to_docs_model_names_a_section_that_exists(workbook_texts):
    sections = {" ".join(h.split()) for h in _headings(MODEL)}
    found, bad = 0, []
    sources = [(str(p.relative_to(ROOT)), p.read_text(encoding="utf-8"))
               for p in _tracked_text_files()]
    sources += workbook_texts
    for where, text in sources:
        for section in _pointers(text):
            found += 1
            if section not in sections:
                bad.append(f"{where}: docs/model.md has no section {section!r}")
    assert not bad, "\n".join(bad)
    assert found >= 10  # the pointers exist: the core, the layers and the workbooks use them


# -- the API reference -------------------------------------------------------------------------

def test_every_public_name_of_the_core_is_in_the_api_reference():
    import pedthrow

    api = (DOCS / "api.md").read_text(encoding="utf-8")
    listed = set(re.findall(r"^\s{3}(?:[a-z_]+\.)?(\w+)\s*$", api, flags=re.MULTILINE))
    missing = [name for name in pedthrow.__all__ if name != "__version__" and name not in listed]
    assert not missing, f"public names missing from docs/api.md: {missing}"


def _public_callables():
    import pedthrow

    for name in pedthrow.__all__:
        obj = getattr(pedthrow, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield name, obj


@pytest.mark.parametrize("name", [n for n, _ in _public_callables()])
def test_every_public_function_and_class_has_a_numpydoc_docstring(name):
    _need("numpydoc")
    import pedthrow
    from numpydoc.docscrape import FunctionDoc, NumpyDocString

    obj = getattr(pedthrow, name)
    if inspect.isclass(obj):
        doc = NumpyDocString(inspect.getdoc(obj) or "")  # the class's own text only
        assert doc["Summary"], f"{name}: no summary line"
        entries = [*doc["Attributes"], *doc["Parameters"]]
        assert entries, f"{name}: neither an Attributes nor a Parameters section"
        bare = [e.name for e in entries if not e.desc]
        assert not bare, f"{name}: entries without a description: {bare}"
        return
    doc = FunctionDoc(obj)
    assert doc["Summary"], f"{name}: no summary line"
    params = [p for p in inspect.signature(obj).parameters.values()]
    if params:
        assert doc["Parameters"], f"{name}: no Parameters section"
        documented = set()
        for p in doc["Parameters"]:
            documented.update(n.strip().lstrip("*") for n in p.name.split(","))
        undocumented = [p.name for p in params if p.name not in documented]
        assert not undocumented, f"{name}: parameters without an entry: {undocumented}"
    assert doc["Returns"], f"{name}: no Returns section"
    assert doc["Examples"], f"{name}: no Examples section"
