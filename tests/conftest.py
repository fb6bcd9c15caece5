"""Test-wide settings: hypothesis's profile, the quick loop, parallel runs, no skips on the
project's own set-up, and the fixtures that test modules share (made once a run).

Hypothesis: in CI (env CI set) it runs derandomized: the same examples on every run, so a
submission's CI result is reproducible and a failure can be replayed locally with
``CI=1 python -m pytest``. Elsewhere it explores new examples each run.

The quick loop, ``python -m pytest -m quick -n auto``: the core's and the add-in's tests
(the modules below and the core's doctests) but those marked ``slow`` (long property
searches, the Office.js child processes, wheel builds), which only the full run
(``bash scripts/test``) runs. With ``-m quick`` the other test modules are not even
imported.

Parallel runs (pytest-xdist, ``-n auto --dist loadgroup`` in scripts/test): the tests that
share a module- or session-scoped fixture (a LibreOffice recalculation, the generated
workbooks, the Office.js calls) run on one worker, so that each such fixture is made once.

No skips on the project's set-up: a skip is for what a user's machine may lack (Xvfb,
LibreOffice, a licence key, the frozen build). Where the project's own set-up has run --
``bash scripts/test`` (which sets PEDTHROW_TEST_SETUP=1 after scripts/setup) or CI (env CI
set) -- everything is there, and a skipped test is a broken set-up or a hidden regression:
the run fails, listing the skips.
"""

import os
from pathlib import Path

import pytest
from hypothesis import settings
from project_setup import PROJECT_SETUP

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

# A script the Office.js tests run in a child process (it imports xlwings Lite's main.py,
# which exists only on that child's path): not a test module, and not importable here.
collect_ignore = ["officejs_calls.py"]

ROOT = Path(__file__).resolve().parents[1]
CORE_TESTS = {
    "test_bad_input.py", "test_docstrings.py", "test_domain.py", "test_equations.py",
    "test_fitting.py",
    "test_fitting_memory.py", "test_flight_integration.py", "test_inverse.py",
    "test_kernel.py", "test_overflow.py", "test_paper_tables.py", "test_rows_independent.py",
    "test_uncertainty.py", "test_uniqueness.py",
}
"""The test modules of the core (the add-in's are tests/test_addin_*.py)."""


def _quick_module(path: Path) -> bool:
    try:
        parts = path.resolve().relative_to(ROOT).parts
    except ValueError:
        return False
    if parts[0] == "core":
        return True
    return parts[0] == "tests" and len(parts) == 2 and (
        parts[1] in CORE_TESTS or parts[1].startswith("test_addin_"))


def _quick_only(config) -> bool:
    return config.getoption("markexpr", "").strip() == "quick"


def pytest_configure(config):
    config.addinivalue_line("markers", "quick: the quick loop (added here to the core's and "
                                       "the add-in's tests not marked slow)")
    config.addinivalue_line("markers", "slow: long; the full run only, not the quick loop")


def pytest_ignore_collect(collection_path, config):
    if (_quick_only(config) and collection_path.suffix == ".py"
            and collection_path.name.startswith("test_") and not _quick_module(collection_path)):
        return True  # the quick loop imports no other test module
    return None


@pytest.hookimpl(tryfirst=True)  # before -m deselects, and before xdist reads the groups
def pytest_collection_modifyitems(config, items):
    groups = _Groups()
    for item in items:
        if _quick_module(Path(str(item.path))) and not item.get_closest_marker("slow"):
            item.add_marker(pytest.mark.quick)
        shared = [key for key in (_shared_fixture_key(d, item) for d in _fixture_defs(item))
                  if key is not None]
        if shared:
            groups.join(shared)
            item.stash[_SHARED] = shared[0]
    for item in items:
        if _SHARED in item.stash:
            item.add_marker(pytest.mark.xdist_group(groups.name(item.stash[_SHARED])))


_SHARED = pytest.StashKey[tuple]()


def _fixture_defs(item):
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return []
    return [defs[-1] for defs in info.name2fixturedefs.values() if defs]


def _shared_fixture_key(fixturedef, item):
    """One fixture instance's key: a session fixture is one instance, a module fixture one
    per module that uses it; None for function-scoped fixtures and pytest's own."""
    if fixturedef.scope not in ("module", "session") or fixturedef.baseid in ("", None):
        return None
    if fixturedef.scope == "session":
        return (fixturedef.argname, fixturedef.baseid)
    return (fixturedef.argname, str(item.path))


class _Groups:
    """Union-find over fixture keys: tests that share any fixture instance, directly or
    through others, form one group."""

    def __init__(self):
        self.parent = {}

    def find(self, key):
        self.parent.setdefault(key, key)
        while self.parent[key] != key:
            self.parent[key] = self.parent[self.parent[key]]
            key = self.parent[key]
        return key

    def join(self, keys):
        first = self.find(keys[0])
        for key in keys[1:]:
            self.parent[self.find(key)] = first

    def name(self, key):
        argname, where = self.find(key)
        return f"{Path(where).stem}.{argname}"


# -- fixtures shared by test modules (defined here, so that they are made once a run) ------

@pytest.fixture(scope="session")
def generated(tmp_path_factory):
    """The template workbooks of tests/test_workbooks.py's cases with the core's expected
    values: {key: Generated}."""
    from test_workbooks import _generate

    return _generate(tmp_path_factory.mktemp("workbooks"))


@pytest.fixture(scope="session")
def formulas_values(generated):
    """The workbooks of test_workbooks.FORMULAS_KEYS computed by the formulas package with
    the add-in bound (half a minute each for the Reconstruction template): {key: {(sheet,
    coordinate): value}}. Used by tests/test_workbooks.py and, for the template as shipped,
    tests/test_workbooks_evidence.py."""
    from test_workbooks import compute_formulas_values

    return compute_formulas_values(generated)


_skipped: list[tuple[str, str]] = []


def pytest_runtest_logreport(report):
    if report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(
            report.longrepr)
        _skipped.append((report.nodeid, reason))


def pytest_sessionfinish(session, exitstatus):
    if PROJECT_SETUP and _skipped and not hasattr(session.config, "workerinput"):
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter):
    if PROJECT_SETUP and _skipped:
        terminalreporter.section("skipped on the project's own set-up (a failure)", red=True)
        for nodeid, reason in _skipped:
            terminalreporter.line(f"{nodeid}: {reason}")
