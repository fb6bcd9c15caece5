"""Benchmark of the frozen calculator (issue 5). Prints figures; asserts nothing about time.

    bash build/build.sh                               # dist/pedthrow/pedthrow
    python benchmarks/bench_calculator.py             # size and start-to-answer time
    python benchmarks/bench_calculator.py --variants  # also builds (in a temp dir) and
                                                      # measures one-file and no-figure builds

Wall time is from process start to exit for one ``pedthrow speed 18.78`` (answer printed),
the median of 15 runs after one warm-up run (file cache warm), next to the reference
``python -c "import numpy, scipy"`` and the source install ``python -m pedthrow speed 18.78``
on the same machine. The issue's goal: the answer within 0.7 s for the one-folder build.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ONE_FOLDER = ROOT / "dist" / "pedthrow" / "pedthrow"
RUNS = 15


def wall_time(command: list[str], runs: int = RUNS) -> tuple[float, float]:
    """(median, max) wall time of ``command`` in s, after one warm-up run."""
    subprocess.run(command, capture_output=True, check=True)
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(command, capture_output=True, check=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), max(times)


def size_mb(path: Path) -> float:
    if path.is_file():
        return path.stat().st_size / 1e6
    # PyInstaller 6 links some libraries into _internal/ by symlink: count each file once.
    files = (p for p in path.rglob("*") if p.is_file() and not p.is_symlink())
    return sum(p.stat().st_size for p in files) / 1e6


def build_variant(distpath: Path, workpath: Path, **env) -> None:
    subprocess.run(
        [sys.executable, "-m", "PyInstaller", "--noconfirm", "--log-level", "ERROR",
         "--distpath", str(distpath), "--workpath", str(workpath),
         str(ROOT / "build" / "pedthrow.spec")],
        check=True, env={**os.environ, **env}, cwd=ROOT,
    )


def report(label: str, command: list[str], size: float | None = None) -> None:
    median, worst = wall_time(command)
    size_text = f"{size:7.1f} MB" if size is not None else " " * 10
    print(f"  {label:<44} {size_text}   {median:6.3f} s median  {worst:6.3f} s max")


def main() -> int:
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}, Python "
          f"{sys.version.split()[0]}, {RUNS} runs after a warm-up, wall time start to exit")
    print(f"  {'':<44} {'size':>10}   {'speed 18.78':>13}")
    report('python -c "import numpy, scipy" (reference)',
           [sys.executable, "-c", "import numpy, scipy"])
    report('python -c "import numpy"', [sys.executable, "-c", "import numpy"])
    report('python -c "import pedthrow"', [sys.executable, "-c", "import pedthrow"])
    report("python -m pedthrow speed 18.78 (source install)",
           [sys.executable, "-m", "pedthrow", "speed", "18.78"])
    if not ONE_FOLDER.is_file():
        print(f"{ONE_FOLDER} missing: run `bash build/build.sh` first")
        return 1
    folder = ONE_FOLDER.parent
    report("dist/pedthrow/pedthrow speed 18.78 (one folder)", [str(ONE_FOLDER), "speed",
                                                               "18.78"], size_mb(folder))
    report("  ... speed 18.78 --json", [str(ONE_FOLDER), "speed", "18.78", "--json"])
    report("  ... speed 18.78 --png (matplotlib loaded)",
           [str(ONE_FOLDER), "speed", "18.78", "--png", os.devnull])
    parts = sorted(((size_mb(p), p.name) for p in (folder / "_internal").iterdir()
                    if not p.is_symlink()), reverse=True)[:8]
    print("  largest parts of the one-folder build: "
          + ", ".join(f"{name} {mb:.0f} MB" for mb, name in parts))

    if "--variants" in sys.argv:
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            t0 = time.perf_counter()
            build_variant(tmp / "onefile", tmp / "work1", PEDTHROW_ONEFILE="1")
            built = time.perf_counter() - t0
            onefile = tmp / "onefile" / "pedthrow-onefile"
            report(f"one-file build (built in {built:.0f} s)", [str(onefile), "speed", "18.78"],
                   size_mb(onefile))
            build_variant(tmp / "nofig", tmp / "work2", PEDTHROW_NO_FIGURE="1")
            nofig = tmp / "nofig" / "pedthrow" / "pedthrow"
            report("one folder without matplotlib", [str(nofig), "speed", "18.78"],
                   size_mb(nofig.parent))
            build_variant(tmp / "nofig1", tmp / "work3", PEDTHROW_NO_FIGURE="1",
                          PEDTHROW_ONEFILE="1")
            nofig1 = tmp / "nofig1" / "pedthrow-onefile"
            report("one file without matplotlib", [str(nofig1), "speed", "18.78"],
                   size_mb(nofig1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
