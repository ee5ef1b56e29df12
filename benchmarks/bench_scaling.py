"""Scaling of the solver's cost with the final time and with `cells`.

1. A default run (order 2, graded mesh, cells = 200, delta = 1) to
   tau_end = 1e1 ... 1e8, for gamma = 5/3 and 4/3: steps, largest number of
   active cells, cell updates and CPU time (median of repeated runs).  The
   mesh is designed for the disturbed region [0, ln tau_end] with 200 cells,
   so the cost stays nearly flat.
2. The same at a fixed cell size (the default's at tau = 1000:
   cells = 200 ln(tau_end)/ln(1000)): the disturbed region, and with it the
   active cells and the steps, grow like H = ln tau, so steps/ln(tau) and
   cells/ln(tau) stay about constant and the cost grows like (ln tau)^2.
3. Against `cells` at tau = 1000 (gamma = 5/3): steps grow like N (the head
   crosses one cell per step), cell updates like N^2.

A run that stops with FloatingPointError is reported as failed, with the
time at which it stopped.  Not a test.  Writes results/scaling.png and
results/scaling.md.
"""
from __future__ import annotations

import math
import pathlib
import re
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import expwave as ew  # noqa: E402
from bench_solver import build_id, cpu_model  # noqa: E402
from bench_work_precision import cpu_median  # noqa: E402

TAUS = [10.0 ** k for k in range(1, 9)]
GAMMAS = [(5.0 / 3.0, "5/3"), (4.0 / 3.0, "4/3")]
CELLS = [50, 100, 200, 400, 800, 1600, 3200]




def run(g, tau, cells, repeat=5):
    try:
        cost, s = cpu_median(lambda: ew.simulate(g, 1.0, tau - 1.0, cells=cells), repeat)
    except FloatingPointError as exc:
        m = re.search(r"t = ([0-9.eE+-]+)", str(exc))
        return {"tau": tau, "cells": cells, "failed": True,
                "stopped_tau": 1.0 + float(m.group(1)) if m else float("nan")}
    return {"tau": tau, "cells": cells, "failed": False, "steps": s.steps,
            "cells_max": int(s.info["cells_max"]), "cell_updates": s.cell_updates,
            "cpu": cost}


def tables_against_tau(out):
    """Parts 1 and 2: the default run and the fixed cell size against tau_end."""
    results = {}
    for mode in ("default", "fixed"):
        if mode == "default":
            out("## Default run (cells = 200) against tau_end\n")
        else:
            out("\n## Fixed cell size (cells = 200 ln(tau)/ln(1000)) against tau_end\n")
        out("| gamma | tau_end | cells | steps | active cells (max) | cell updates | CPU | "
            "steps / ln tau | active cells / ln tau |")
        out("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for g, gname in GAMMAS:
            rs = []
            for tau in TAUS:
                N = 200 if mode == "default" else max(1, round(200 * math.log(tau) / math.log(1e3)))
                r = run(g, tau, N)
                rs.append(r)
                L = math.log(tau)
                if r["failed"]:
                    out(f"| {gname} | {tau:.0e} | {N} | failed: non-physical state at tau = "
                        f"{r['stopped_tau']:.3g} | | | | | |")
                else:
                    out(f"| {gname} | {tau:.0e} | {N} | {r['steps']} | {r['cells_max']} | "
                        f"{r['cell_updates']} | {r['cpu'] * 1e3:.2f} ms | {r['steps'] / L:.1f} | "
                        f"{r['cells_max'] / L:.1f} |")
            results[(mode, gname)] = rs
    return results


def table_against_cells(out):
    """Part 3: the cost against cells at tau = 1000, gamma = 5/3."""
    out("\n## Against cells (gamma = 5/3, tau = 1000)\n")
    out("| cells | steps | steps / cells | cell updates | CPU | ns per cell update |")
    out("| ---: | ---: | ---: | ---: | ---: | ---: |")
    rc = []
    for N in CELLS:
        r = run(5.0 / 3.0, 1e3, N, repeat=5 if N <= 800 else 3)
        rc.append(r)
        if r["failed"]:
            out(f"| {N} | failed at tau = {r['stopped_tau']:.3g} | | | | |")
        else:
            out(f"| {N} | {r['steps']} | {r['steps'] / N:.2f} | {r['cell_updates']} | "
                f"{r['cpu'] * 1e3:.2f} ms | {r['cpu'] / r['cell_updates'] * 1e9:.0f} |")
    ok = [r for r in rc if not r["failed"]]
    if len(ok) >= 2:
        p = np.polyfit(np.log([r["cells"] for r in ok]), np.log([r["cpu"] for r in ok]), 1)[0]
        out(f"\nFitted CPU ~ cells^{p:.2f} over cells = {ok[0]['cells']}...{ok[-1]['cells']}.")
    return rc


def plot(results, rc, cond, path):
    """The three panels of results/scaling.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    for (mode, gname), rs in results.items():
        ok = [r for r in rs if not r["failed"]]
        ls = "-" if mode == "default" else "--"
        lab = f"gamma = {gname}, " + ("cells = 200" if mode == "default" else "fixed cell size")
        ax[0].semilogx([r["tau"] for r in ok], [r["steps"] for r in ok], ls=ls, marker="o",
                       label=lab + " (steps)")
        ax[0].semilogx([r["tau"] for r in ok], [r["cells_max"] for r in ok], ls=ls,
                       marker="x", label=lab + " (active cells)")
        ax[1].loglog([r["tau"] for r in ok], [r["cpu"] for r in ok], ls=ls, marker="o", label=lab)
        for r in rs:
            if r["failed"]:
                ax[1].axvline(r["tau"], color="0.7", lw=0.8, ls=ls)
    ax[0].set_xlabel("tau_end")
    ax[0].set_ylabel("steps, active cells")
    ax[0].set_title("steps and active cells (straight lines: ~ ln tau)", fontsize=10)
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("tau_end")
    ax[1].set_ylabel("CPU seconds (median)")
    ax[1].set_title("cost against tau_end (grey: runs that failed)", fontsize=10)
    ax[1].legend(fontsize=7)
    ok = [r for r in rc if not r["failed"]]
    ax[2].loglog([r["cells"] for r in ok], [r["cpu"] for r in ok], marker="o", label="CPU")
    if ok:
        c0 = ok[0]["cpu"] / ok[0]["cells"] ** 2
        ax[2].loglog([r["cells"] for r in ok], [c0 * r["cells"] ** 2 for r in ok], "k:",
                     label="~ cells^2")
    ax[2].set_xlabel("cells")
    ax[2].set_ylabel("CPU seconds (median)")
    ax[2].set_title("cost against cells (gamma = 5/3, tau = 1000)", fontsize=10)
    ax[2].legend(fontsize=8)
    fig.suptitle("expwave solver scaling: " + cond, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(res=HERE / "results"):
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    cond = f"{date}; {cpu_model()}, 2 cores shared; {build_id()}; CPU time, medians of 5 runs"
    lines = ["# Scaling of the solver (`benchmarks/bench_scaling.py`)", "",
             f"Measured {cond}; delta = 1, order 2, graded mesh.", ""]

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    results = tables_against_tau(out)
    rc = table_against_cells(out)
    res.mkdir(exist_ok=True)
    plot(results, rc, cond, res / "scaling.png")
    (res / "scaling.md").write_text("\n".join(lines) + "\n")
    return 0

if __name__ == "__main__":
    sys.exit(main())
