"""Run every benchmark of this folder (``make bench``).

Each ``bench_*.py`` script is run in its own process, in name order, with
the folder as working directory; it prints its table and writes its figures
and tables into ``benchmarks/results/``. Timings are medians of repeated runs
and comparisons are ratios measured in the same process, because the machine
may be shared and absolute times drift.
"""
import os
import pathlib
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent


def main(argv=None):
    only = set(argv or sys.argv[1:])
    scripts = sorted(p for p in HERE.glob("bench_*.py") if not only or p.stem in only)
    if not scripts:
        print("no benchmarks found", file=sys.stderr)
        return 1
    (HERE / "results").mkdir(exist_ok=True)
    env = dict(os.environ, PYTHONPATH=str(HERE.parent) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               MPLBACKEND="Agg")
    failed = []
    for path in scripts:
        print(f"\n=== {path.name} ===", flush=True)
        t0 = time.perf_counter()
        rc = subprocess.call([sys.executable, str(path)], cwd=HERE, env=env)
        print(f"--- {path.name}: exit {rc}, {time.perf_counter() - t0:.1f} s wall", flush=True)
        if rc:
            failed.append(path.name)
    if failed:
        print("failed: " + ", ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
