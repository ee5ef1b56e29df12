"""Build expwave/data/terminal.npz: the model's terminal energy E_1(gamma).

    python scripts/build_tables.py [--out PATH] [--cells N1 N2 N3] [--nodes n]

For every node gamma, expwave.terminal.solve_terminal runs the solver at three
resolutions far into the terminal regime (delta = 1) and extrapolates in N and
tau. ln E_1 is interpolated in y = ln(gamma - 1) by a Chebyshev polynomial on
each of three panels (Chebyshev-Lobatto nodes), so that the large
extrapolation errors near gamma = 1 do not leak into the rest of the range.
The error bound of the table at any gamma is the Lebesgue-weighted sum of the
nodes' errors, sum_j |l_j(y)| err_j, plus the truncation estimate of the
Chebyshev series; it is stored on a fine grid. Gammas half-way (in the
Chebyshev angle) between the nodes are solved the same way and stored too:
they are the check of the table (docs/terminal.md, tests/test_terminal.py).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pickle
import sys
import time

import numpy as np
from numpy.polynomial import chebyshev as C

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from expwave import tables as T   # noqa: E402

#: Panels in gamma and their numbers of nodes; the table is one Chebyshev
#: interpolant of ln E_1 in y = ln(gamma - 1) per panel. The panels are
#: short where the nodes' errors change fast (the extrapolation in tau
#: below gamma of about 1.1), so that a node's error reaches only its own
#: panel.
PANELS = ((T.GAMMA_LO, 1.02), (1.02, 1.04), (1.04, 1.06), (1.06, 1.1),
          (1.1, 1.15), (1.15, 1.3), (1.3, T.GAMMA_HI))
NODES = 9


def lobatto(n):
    """Chebyshev-Lobatto points on [-1, 1], ascending."""
    return -np.cos(np.pi * np.arange(n) / (n - 1))


def mids(n):
    """Points half-way in angle between the Lobatto points."""
    return -np.cos(np.pi * (np.arange(n - 1) + 0.5) / (n - 1))


def to_gamma(s, a, b):
    ya, yb = math.log(a - 1.0), math.log(b - 1.0)
    g = 1.0 + np.exp(ya + 0.5 * (s + 1.0) * (yb - ya))
    return np.where(s == -1.0, a, np.where(s == 1.0, b, g))   # shared ends exactly


def lebesgue_weighted(s_nodes, eps, s):
    """sum_j |l_j(s)| eps_j for the Lagrange basis on s_nodes."""
    out = np.zeros_like(s)
    for j, sj in enumerate(s_nodes):
        others = np.delete(s_nodes, j)
        lj = np.prod((s[:, None] - others[None, :]) / (sj - others[None, :]), axis=1)
        out += np.abs(lj) * eps[j]
    return out


def _solve(job):
    g, cells, cache = job
    path = os.path.join(cache, f"{g!r}-{'-'.join(map(str, cells))}.pkl") if cache else None
    if path and os.path.exists(path):
        with open(path, "rb") as f:
            return g, pickle.load(f)
    r = T.solve_terminal(g, cells=cells)
    if path:
        with open(path + ".tmp", "wb") as f:
            pickle.dump(r, f)
        os.replace(path + ".tmp", path)
    return g, r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(HERE), "expwave", "data", "terminal.npz"))
    ap.add_argument("--cells", type=int, nargs=3, default=None,
                    help="the three resolutions at every gamma (default: tables.terminal_cells)")
    ap.add_argument("--nodes", type=int, default=NODES, help="Lobatto nodes per panel")
    ap.add_argument("--jobs", type=int, default=1, help="solver processes in parallel")
    ap.add_argument("--cache", default=os.path.join(os.path.dirname(HERE), "build", "terminal-cache"),
                    help="directory keeping every solve, so that an interrupted build resumes "
                         "('' for none)")
    args = ap.parse_args(argv)
    try:
        from tqdm import tqdm
    except ImportError:                      # progress is a convenience
        tqdm = None

    n = args.nodes
    s_nodes, s_mid = lobatto(n), mids(n)
    jobs = []                                # (kind, panel, gamma)
    for p, (a, b) in enumerate(PANELS):
        for g in to_gamma(s_nodes, a, b):
            jobs.append(("node", p, float(g)))
        for g in to_gamma(s_mid, a, b):
            jobs.append(("check", p, float(g)))
    todo = sorted({g for _, _, g in jobs})          # shared panel ends are exact
    solved = {}
    t_start = time.perf_counter()
    bar = tqdm(total=len(todo), desc="terminal table", unit="gamma") if tqdm else None
    if args.cache:
        os.makedirs(args.cache, exist_ok=True)
    def cells_at(g):
        return tuple(args.cells) if args.cells else T.terminal_cells(g)
    work = [(g, cells_at(g), args.cache) for g in todo]
    # the slowest first, so that the two processes end together
    work.sort(key=lambda w: -(w[1][-1] ** 2) * math.log(T.tau_max_for(w[0])) ** 2)
    if args.jobs > 1:
        from multiprocessing import Pool
        pool = Pool(args.jobs)
        results = pool.imap_unordered(_solve, work)
    else:
        pool, results = None, map(_solve, work)
    for g, r in results:
        solved[g] = r
        if bar is not None:
            bar.set_postfix_str(f"gamma={g:.5f}")
            bar.update()
        else:
            print(f"gamma = {g:.6f}: E_1 = {r.E_inf:.10g} +- {r.E_inf_err:.2g}", flush=True)
    if pool is not None:
        pool.close()
    if bar is not None:
        bar.close()
    build_seconds = time.perf_counter() - t_start

    coef, trunc, err_s, err_rel = [], [], [], []
    node_g, node_E, node_err, node_lo, node_hi = [], [], [], [], []
    hist_tau, hist_KE, hist_IE, hist_KE_err = [], [], [], []
    for p, (a, b) in enumerate(PANELS):
        gs = to_gamma(s_nodes, a, b)
        res = [solved[float(g)] for g in gs]
        E = np.array([r.E_inf for r in res])
        eps = np.array([r.E_inf_err for r in res]) / E
        c = C.chebfit(s_nodes, np.log(E), n - 1)
        coef.append(c)
        # truncation: size of the last two coefficients
        trunc.append(float(abs(c[-1]) + abs(c[-2])))
        s = np.linspace(-1.0, 1.0, 801)
        err_s.append(s)
        err_rel.append(lebesgue_weighted(s_nodes, eps, s) + trunc[-1])
        node_g.append(gs); node_E.append(E); node_err.append(eps * E)
        node_lo.append([r.E_lower for r in res]); node_hi.append([r.E_upper for r in res])
    # the time history behind every node (delta = 1)
    for key in sorted(solved):
        r = solved[key]
        hist_tau.append(r.solver["tau"]); hist_KE.append(r.solver["KE"])
        hist_IE.append(r.solver["IE"]); hist_KE_err.append(r.solver["KE_err"])

    checks = [(p, g) for kind, p, g in jobs if kind == "check"]
    chk_g = np.array([g for _, g in checks])
    chk = [solved[float(g)] for g in chk_g]
    chk_E = np.array([r.E_inf for r in chk])
    chk_err = np.array([r.E_inf_err for r in chk])

    cells_meta = (list(args.cells) if args.cells else
                  {"cells": list(T.TERMINAL_CELLS), "below": T.COARSE_BELOW,
                   "cells_below": list(T.TERMINAL_CELLS_COARSE),
                   "coarsest_below": T.COARSEST_BELOW,
                   "cells_coarsest": list(T.TERMINAL_CELLS_COARSEST)})
    meta = {"format": "expwave.terminal/1", "cells": cells_meta, "nodes_per_panel": n,
            "jobs": args.jobs,
            "panels": [list(p) for p in PANELS], "per_decade": T.PER_DECADE,
            "tau_max_rule": "10^(8/(gamma-1)) clipped to [1e12, 1e40]",
            "build_seconds": build_seconds, "solves": len(solved),
            "built": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    lens = np.array([len(t) for t in hist_tau])
    np.savez_compressed(
        args.out, meta=np.array(json.dumps(meta)), panels=np.array(PANELS),
        coef=np.array(coef), trunc=np.array(trunc), err_s=np.array(err_s),
        err_rel=np.array(err_rel), node_gamma=np.array(node_g), node_E=np.array(node_E),
        node_err=np.array(node_err), node_lower=np.array(node_lo), node_upper=np.array(node_hi),
        check_gamma=chk_g, check_E=chk_E, check_err=chk_err,
        hist_gamma=np.array([float(k) for k in sorted(solved)]), hist_len=lens,
        hist_tau=np.concatenate(hist_tau), hist_KE=np.concatenate(hist_KE),
        hist_IE=np.concatenate(hist_IE), hist_KE_err=np.concatenate(hist_KE_err))

    # the check: the table against the runs at the non-node gammas
    tab = T.terminal_table(args.out, reload=True)
    E_t, err_t = tab.evaluate(chk_g)
    dev = np.abs(E_t - chk_E) / chk_E
    print(f"{args.out}: {os.path.getsize(args.out) / 1024:.0f} KiB, {len(solved)} solves in "
          f"{build_seconds:.0f} s")
    print("gamma        E_1 (table)      E_1 (runs)       |dev|/E    bound(table)  err(runs)/E")
    for g, a, b_, d, e1, e2 in zip(chk_g, E_t, chk_E, dev, err_t / E_t, chk_err / chk_E):
        flag = "" if d <= e1 + e2 else "  EXCEEDS"
        print(f"{g:.6f}  {a:.12f}  {b_:.12f}  {d:.2e}  {e1:.2e}      {e2:.2e}{flag}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
