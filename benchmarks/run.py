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
#: Benchmarks that need software beyond the project's dependencies; they skip
#: with a message when it is missing, a failure does not fail the run, and
#: ``--no-optional`` leaves them out.
OPTIONAL = {"bench_pyclaw"}


def main(argv=None):
    only = set(argv or sys.argv[1:])
    skip_optional = "--no-optional" in only
    only.discard("--no-optional")
    scripts = sorted(p for p in HERE.glob("bench_*.py") if not only or p.stem in only)
    if skip_optional:
        scripts = [p for p in scripts if p.stem not in OPTIONAL]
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
        if rc and path.stem in OPTIONAL:
            print(f"--- {path.name} is optional: its failure is not counted", flush=True)
        elif rc:
            failed.append(path.name)
    if failed:
        print("failed: " + ", ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
