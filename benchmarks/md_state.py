"""The velocity correlation of pairs against their separation in the
cooling box, from the spheres' state (``md_homogeneous(..., state=True)``).

    PYTHONPATH=. nice python benchmarks/md_state.py [seeds] [t]

C(r) = <v_i . v_j> / <v^2> over the pairs at minimum-image separation r
in bins of 0.25 sigma from 1 to 5 sigma, at the final time t (default
100) of each run; e = 0.9 smooth and the elastic control e = 1, phi = 0.1
and 0.3, N = 4000 (the boxes of docs/md.md's pair table).  Means over
seeds 1..seeds (default 6) +- standard errors over the seeds.  Prints a
Markdown table (docs/md.md, benchmarks/results/md_correlations.md).
"""
import sys
import time

import numpy as np

import expwave

EDGES = np.arange(1.0, 5.0 + 1e-9, 0.25)
N = 4000


def correlation(r, v, L, chunk=250):
    """C(r) in the bins EDGES: sum v_i.v_j / (pairs <v^2>) per bin."""
    num = np.zeros(EDGES.size - 1)
    cnt = np.zeros(EDGES.size - 1)
    for a in range(0, len(r), chunk):
        d = r[a:a + chunk, None, :] - r[None, :, :]
        d -= L * np.round(d / L)
        s = np.sqrt(np.sum(d * d, axis=-1))
        dot = v[a:a + chunk] @ v.T
        idx = np.digitize(s, EDGES) - 1
        ok = (idx >= 0) & (idx < EDGES.size - 1)
        num += np.bincount(idx[ok], weights=dot[ok], minlength=EDGES.size - 1)
        cnt += np.bincount(idx[ok], minlength=EDGES.size - 1)
    return num / (cnt * np.mean(np.sum(v * v, axis=1)))


def case(e, phi, seeds, t_end):
    rows = []
    for seed in range(1, seeds + 1):
        sol = expwave.md_homogeneous(e, solid_fraction=phi, particles=N, seed=seed,
                                     t=[t_end], state=True)
        rows.append(correlation(sol.state["r"], sol.state["v"], sol.box))
    c = np.array(rows)
    return c.mean(axis=0), c.std(axis=0, ddof=1) / np.sqrt(seeds), sol.T_tr[-1]


def main():
    seeds = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    t_end = float(sys.argv[2]) if len(sys.argv) > 2 else 100.0
    cases = [(0.9, 0.1), (1.0, 0.1), (0.9, 0.3), (1.0, 0.3)]
    out = {}
    for e, phi in cases:
        c0 = time.process_time()
        out[e, phi] = case(e, phi, seeds, t_end)
        print(f"<!-- e = {e}, phi = {phi}: T_tr(t) = {out[e, phi][2]:.4g}, "
              f"{time.process_time() - c0:.0f} s of CPU -->")
    print(f"\nC(r) at t = {t_end:g}, N = {N}, {seeds} seeds; 1e3 x C, means +- standard errors; "
          f"the finite box's offset is -1/(N-1) = {-1e3 / (N - 1):.2f}e-3")
    print("| r / sigma | " + " | ".join(f"e = {e:g}, phi = {phi:g}" for e, phi in cases) + " |")
    print("|---" * (len(cases) + 1) + "|")
    for k in range(EDGES.size - 1):
        cells = [f"{1e3 * out[c][0][k]:.1f} +- {1e3 * out[c][1][k]:.1f}" for c in cases]
        print(f"| {EDGES[k]:.2f}-{EDGES[k + 1]:.2f} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
