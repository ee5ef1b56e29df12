"""The dense model's E_inf, M_inf and h_m against phi0: the table of
docs/solver.md, section 10 ("The answer").

Runs :func:`expwave.report.dense.dense_table` (phi0 = 0, 0.05, 0.1, 0.2,
0.3, 0.4; e = 0.9 smooth and e = 0.9, beta = 0.5 rough; 200 cells and 100
for the error, to tau' = 1e8), prints it as Markdown with the CPU time, and
writes it to ``benchmarks/results/dense_table.md``. ``--figure PATH`` also
draws :func:`expwave.report.dense.upper_bound_figure` from the same rows
(timed apart).

Not a test: ``python benchmarks/dense_table.py [--cells N] [--figure PATH]``.
"""
from __future__ import annotations

import argparse
import pathlib
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from expwave.report import dense  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=dense.CELLS)
    ap.add_argument("--figure", default=None)
    args = ap.parse_args(argv)
    t0 = time.process_time()
    rows = dense.dense_table(cells=args.cells)
    cpu = time.process_time() - t0
    text = dense.format_table(rows) + f"\n\nCPU time of the table: {cpu:.1f} s ({args.cells} cells)\n"
    if args.figure:
        t1 = time.process_time()
        dense.upper_bound_figure(args.figure, rows)
        text += f"Figure {args.figure}: {time.process_time() - t1:.1f} s CPU\n"
    print(text)
    out = HERE / "results" / "dense_table.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
