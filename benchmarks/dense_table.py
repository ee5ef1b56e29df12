"""The dense model's E_inf, M_inf and h_m against phi0: the table of
docs/terminal.md, "Dense gas" (and of docs/solver.md, section 10).

Runs :func:`expwave.report.dense.dense_table` (phi0 = 0, 0.05, 0.1, 0.2,
0.3, 0.4; e = 0.9 smooth and e = 0.9, beta = 0.5 rough), which asks
``expwave.terminal(..., solid_fraction=phi0, e=0.9)`` for each (runs at
N, 2N and 4N cells, default N = 100, extrapolated in N and in tau'; phi0 = 0
from the dilute table), prints it as Markdown with the CPU time of each
closure's dense points, and writes it to ``benchmarks/results/dense_table.md``.
``--figure PATH`` also draws :func:`expwave.report.dense.upper_bound_figure`
from the same rows (timed apart).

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
    rows, lines = [], []
    for e, beta in dense.CLOSURES:
        for phi in dense.PHIS:
            t0 = time.process_time()
            rows.append(dense.dense_terminal(e, beta, phi, args.cells))
            if phi > 0:
                lines.append(f"e = {e:g}, beta = {beta:g}, phi0 = {phi:g}: "
                             f"{time.process_time() - t0:.2f} s CPU")
    text = (dense.format_table(rows) + f"\n\nCPU time per point ({args.cells}, "
            f"{2 * args.cells}, {4 * args.cells} cells):\n" + "\n".join(lines) + "\n")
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
