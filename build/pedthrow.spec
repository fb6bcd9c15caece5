# PyInstaller spec of the standalone calculator: one-folder build, dist/pedthrow/pedthrow.
# Build with `bash build/build.sh` (from anywhere); see the README, "Standalone calculator".
# Set PEDTHROW_ONEFILE=1 for the one-file variant (dist/pedthrow-onefile), measured in
# benchmarks/bench_calculator.py. matplotlib is a dependency of the calculator (the report,
# --png, the window's pictures): it must be installed (pip install -e ".[build]").
import os
import sys
from pathlib import Path

from PyInstaller.utils.hooks import collect_submodules

ROOT = Path(SPECPATH).resolve().parent  # the repository (this file is in build/)
# the project's packages, for collect_submodules below
sys.path[:0] = [str(ROOT / part) for part in ("core", "calculator", "workbooks")]
ONEFILE = os.environ.get("PEDTHROW_ONEFILE") == "1"

# What the calculator never imports, but PyInstaller's hooks or optional imports would drag
# in. Found by listing sys.modules after every command of `pedthrow --help` (the report, the
# window and `workbooks` included) against what the build carried; tests/test_binary.py runs
# every command of the frozen build. A module listed here and imported after all fails at
# once with ModuleNotFoundError (never a different number): remove it from this list.
excludes = [
    # scipy: the core needs scipy.special (ndtr, ndtri) and scipy.optimize (least_squares),
    # which imports linalg, sparse, sparse.linalg, spatial, fft and constants at import;
    # no other subpackage is imported.
    "scipy.stats", "scipy.integrate", "scipy.interpolate", "scipy.ndimage", "scipy.signal",
    "scipy.io", "scipy.datasets", "scipy.misc", "scipy.odr", "scipy.cluster",
    "scipy.differentiate", "scipy.sparse.csgraph", "scipy.special.cython_special",
    # (numpy.f2py stays: scipy's array-API layer runs `from numpy import *`, which imports
    # every lazily loaded submodule numpy lists)
    "numpy.distutils", "numpy._core._multiarray_tests",
    # test, build and documentation tools, and the add-in
    "pytest", "_pytest", "hypothesis", "xlwings", "formulas", "pandas",
    "IPython", "jedi", "setuptools", "distutils", "pip", "PyInstaller", "docutils", "sphinx",
    "jinja2", "markupsafe", "cffi", "_cffi_backend", "pycparser", "yaml",
    "pedthrow_xl",
    # the standard library's network, process-pool and debugging parts: no command uses
    # them (hashlib falls back to its built-in md5/sha256, the same digests, without
    # OpenSSL; matplotlib imports certifi only to fetch URLs). Nor TLS: ssl and OpenSSL
    # (5 MB) are left out; fpdf2 subclasses https classes at import, which the report's
    # layout gives it as classes that refuse to connect (pedthrow_calc.layout._https_refused).
    # asyncio stays: fpdf2's signing module imports unittest.mock, which imports it.
    "ssl", "_ssl",
    "_hashlib", "certifi", "multiprocessing", "xmlrpc",
    # fpdf2 imports cryptography only to encrypt a PDF (inside try/except ImportError); the
    # report is never encrypted, and the package is 14 MB of the folder
    "cryptography",
    # charset_normalizer (a compiled 0.4 MB) comes with a hook; nothing the calculator runs
    # imports it
    "charset_normalizer",
    "http.server", "ftplib", "webbrowser", "pdb", "doctest", "readline",
    # matplotlib backends and GUI toolkits the calculator does not use (it uses Agg for
    # PNG, pdf for the report, tkagg for the window), and its C parts for contours and
    # triangulations, which no figure draws
    "PyQt5", "PyQt6", "PySide2", "PySide6", "gi", "wx",
    "matplotlib.backends.backend_qtagg", "matplotlib.backends.backend_qt5agg",
    "matplotlib.backends.backend_webagg",
    "matplotlib.backends.backend_gtk3agg", "matplotlib.backends.backend_gtk4agg",
    "matplotlib.backends.backend_wxagg", "matplotlib.backends.backend_macosx",
    "matplotlib.backends.backend_ps",
    "matplotlib.backends.backend_pgf",
    "contourpy", "matplotlib._tri", "matplotlib._qhull",
    # Pillow's codecs beyond PNG (matplotlib writes PNG; AVIF alone carries a 5 MB library)
    "PIL._avif", "PIL.AvifImagePlugin", "PIL._webp", "PIL.WebPImagePlugin",
    "PIL._imagingcms", "PIL.ImageCms", "PIL.ImageQt",
    "matplotlib.tests", "numpy.tests", "tkinter.test", "lib2to3", "pydoc_data",
]
# Every module of the calculator (some are imported inside functions: the window, the
# report), whatever the modules are called; and the workbooks generator (openpyxl), imported
# lazily by `pedthrow workbooks`.
hiddenimports = collect_submodules("pedthrow_calc")
# pedthrow/__init__.py imports these through importlib (PEP 562 __getattr__), which
# PyInstaller's import scan cannot see; `range`, `fit`, `validate` and `reconstruct` need them.
hiddenimports += ["pedthrow.fitting", "pedthrow.uncertainty", "pedthrow.validation",
                  "pedthrow.evidence", "pedthrow.distributions"]
# numpy.random's compiled bit generator imports secrets, which the import scan cannot see
hiddenimports += ["secrets"]
# the standard library's TOML reader, for `pedthrow reconstruct`'s case files
hiddenimports += ["tomllib"]
hiddenimports += collect_submodules("pedthrow_workbooks")
# matplotlib's backends are imported by name inside functions: list the three it needs
hiddenimports += ["matplotlib.backends.backend_agg", "matplotlib.backends.backend_svg",
                  "matplotlib.backends.backend_tkagg"]
# The report's layout library, fpdf2 (on matplotlib's own fontTools and Pillow). It reads no
# data files of its own (the report embeds matplotlib's DejaVu Sans); PyInstaller has no hook
# for it, so any it comes to need go in REPORT_DATAS as (source, destination folder).
hiddenimports += ["fpdf"]
REPORT_DATAS = []

# matplotlib's data the calculator never reads: sample data, and the fonts other than
# DejaVu Sans (the figures' and the report's font), STIX and cm (mathtext's) and the
# last-resort font. Keep a font here if the report or a figure starts using it.
MPL_DATA_UNUSED = (
    "matplotlib/mpl-data/sample_data/",
    "matplotlib/mpl-data/fonts/afm/",
    "matplotlib/mpl-data/fonts/pdfcorefonts/",
    "matplotlib/mpl-data/fonts/ttf/DejaVuSerif",
    "matplotlib/mpl-data/fonts/ttf/DejaVuSansMono",
    # the toolbar's and the window manager's icons: the window draws on a bare
    # FigureCanvasTkAgg, with no toolbar and no matplotlib window
    "matplotlib/mpl-data/images/",
)

# matplotlib's font cache. PyInstaller's run-time hook points MPLCONFIGDIR at a new temporary
# folder at every start (right for the one-file build, which unpacks to a new folder each
# time), so matplotlib scans the system's fonts again at every report, figure and window:
# 0.2-0.4 s here, seconds on a machine with many fonts. The one-folder build's paths do not
# change: it keeps the cache in a per-user cache folder instead (one per installed copy).
MPL_CACHE_HOOK = r'''
# pedthrow (build/pedthrow.spec): matplotlib's config and font cache in a per-user cache
# folder kept between runs, unless MPLCONFIGDIR is set already.
import atexit
import hashlib
import os
import shutil
import sys
import tempfile


def _pedthrow_mplconfig():
    if os.environ.get("MPLCONFIGDIR"):
        return
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or os.path.expanduser(r"~\AppData\Local")
    elif sys.platform == "darwin":
        base = os.path.expanduser("~/Library/Caches")
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache")
    key = hashlib.sha256(os.path.abspath(sys._MEIPASS).encode()).hexdigest()[:12]
    folder = os.path.join(base, "pedthrow", "matplotlib-" + key)
    try:
        os.makedirs(folder, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()  # writable?
    except OSError:  # no writable home: a temporary folder, as PyInstaller's hook does
        folder = tempfile.mkdtemp(prefix="pedthrow-mpl-")
        atexit.register(shutil.rmtree, folder, ignore_errors=True)
    os.environ["MPLCONFIGDIR"] = folder


_pedthrow_mplconfig()
'''
runtime_hooks = []
if not ONEFILE:
    hook = ROOT / "build" / "work" / "rthooks" / "pedthrow_mplconfig.py"
    hook.parent.mkdir(parents=True, exist_ok=True)
    hook.write_text(MPL_CACHE_HOOK, encoding="utf-8")
    runtime_hooks.append(str(hook))

a = Analysis(
    [str(ROOT / "calculator" / "pedthrow_calc" / "__main__.py")],
    pathex=[str(ROOT / "core"), str(ROOT / "calculator"), str(ROOT / "workbooks")],
    hiddenimports=hiddenimports,
    # the core's data: the published staged tests pedthrow.published_tests() reads
    datas=[(str(ROOT / "core" / "pedthrow" / "data" / "published_tests.csv"),
            "pedthrow/data")],
    excludes=excludes,
    runtime_hooks=runtime_hooks,
    # the core's source beside its bytecode: the kernel compiles its single-cell form from
    # its own source at import (pedthrow._kernel.for_floats); without it a cell is slower
    module_collection_mode={"pedthrow": "pyz+py"},
    noarchive=False,
    optimize=0,  # keep asserts and docstrings: numpy uses docstrings at import
)
if not ONEFILE:  # PyInstaller's temporary MPLCONFIGDIR would replace the kept cache
    a.scripts = [entry for entry in a.scripts if entry[0] != "pyi_rth_mplconfig"]
# Tcl's and Tk's data the window never reads: the month and day names of Tcl's `clock
# format -locale` (Tk's own message catalogues, in _tk_data/msgs, stay) and Tk's demo images.
# Tcl's encodings all stay: one of them is the system encoding on a Japanese, Chinese or
# Korean Windows or legacy Unix locale.
TK_DATA_UNUSED = ("_tcl_data/msgs/", "_tk_data/images/")
a.datas = [entry for entry in a.datas
           if not entry[0].replace(os.sep, "/").startswith(MPL_DATA_UNUSED + TK_DATA_UNUSED)]
a.datas += [(str(dest), str(src), "DATA") for src, dest in REPORT_DATAS]


def _load_layout_kept(path):
    """Whether every loadable segment of the ELF file at `path` keeps its file offset and
    its address congruent modulo the page size, as the dynamic loader requires."""
    import subprocess

    headers = subprocess.run(["readelf", "-l", "-W", path], capture_output=True,
                             text=True).stdout
    loads = [line.split() for line in headers.splitlines() if line.split()[:1] == ["LOAD"]]
    return bool(loads) and all((int(f[2], 16) - int(f[1], 16)) % 4096 == 0 for f in loads)


def _stripped(binaries):
    """The binaries without the symbols and debug sections nothing loads them for
    (``strip --strip-unneeded`` on a copy in build/work/stripped/): what the dynamic loader
    and the code use (code, data, the dynamic symbol table) stays, so what runs is the same.
    This Python's libpython and extension modules lose their debug information (built from
    source, 75 % of their bytes), the wheels' libraries their static symbol tables.
    Libraries that a wheel's repair tool relinked (patchelf: numpy's and scipy's OpenBLAS
    and libgfortran) can come out of ``strip`` with segments the loader refuses ("ELF load
    command address/offset not page-aligned"): every stripped copy is checked for that, and
    a copy that fails it is not used (the original is). Elsewhere than on Linux, or without
    binutils: unchanged. tests/test_binary.py loads every library through the commands that
    use it."""
    import shutil
    import subprocess

    if not sys.platform.startswith("linux") or not (shutil.which("strip")
                                                     and shutil.which("readelf")):
        return binaries
    out = ROOT / "build" / "work" / "strip"
    done = []
    for dest, src, kind in binaries:
        target = out / dest
        if kind not in ("BINARY", "EXTENSION"):
            done.append((dest, src, kind))
            continue
        if not target.exists() or target.stat().st_mtime < os.stat(src).st_mtime:
            target.parent.mkdir(parents=True, exist_ok=True)
            partial = target.with_name(target.name + ".partial")
            result = subprocess.run(["strip", "--strip-unneeded", "-o", str(partial), src],
                                    capture_output=True)
            if (result.returncode == 0 and _load_layout_kept(str(partial))
                    and partial.stat().st_size < os.stat(src).st_size):
                os.replace(partial, target)
            else:  # not an ELF file strip can read, or one it would break: kept as it is
                partial.unlink(missing_ok=True)
                shutil.copy2(src, target)
        done.append((dest, str(target), kind))
    return done


def _linked_duplicates(binaries):
    """A library that two wheels ship under the same name, byte for byte (numpy's and
    scipy's libgfortran and libquadmath), once; its second place is a symbolic link to the
    first (the loader maps one library per name anyway)."""
    import filecmp

    first = {}
    done = []
    for dest, src, kind in binaries:
        name = Path(dest).name
        if kind == "BINARY" and name in first and filecmp.cmp(first[name][1], src,
                                                               shallow=False):
            target = os.path.relpath(first[name][0], os.path.dirname(dest) or ".")
            done.append((dest, target, "SYMLINK"))
            continue
        if kind == "BINARY":
            first.setdefault(name, (dest, src))
        done.append((dest, src, kind))
    return done


a.binaries = _linked_duplicates(_stripped(a.binaries))
pyz = PYZ(a.pure)

if ONEFILE:
    exe = EXE(
        pyz, a.scripts, a.binaries, a.datas, [],
        name="pedthrow-onefile", console=True, strip=False, upx=False,
    )
else:
    exe = EXE(
        pyz, a.scripts, [], exclude_binaries=True,
        name="pedthrow", console=True, strip=False, upx=False,
    )
    coll = COLLECT(exe, a.binaries, a.datas, name="pedthrow", strip=False, upx=False)
