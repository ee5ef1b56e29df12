"""Work-precision: CPU time against error for every way expwave computes an answer.

Scene: gamma = 5/3; delta = 1 at tau = 10 and tau = 1000, and delta = 0 at
t = 1 (self-similar, so any t gives the same relative errors).  Errors:

- the relative error of the kinetic energy KE = (1/2) sum u^2 dh;
- the relative L1 error of u, sum |u_i - <u_ref>_i| dh_i / sum |u_ref| dh,
  where <u_ref>_i is the exact mass average of the reference over cell i.

References.  delta = 0: the exact centred rarefaction (13) (cell averages
and KE in closed form).  delta = 1: the solver at order 2 on the graded mesh
with N_REF cells; its own error is estimated by Richardson extrapolation from
the runs at N_REF/4, N_REF/2, N_REF (observed order p, error of the finest
about |K_N - K_N/2| / (2^p - 1)), and errors within a few times that
estimate are not resolved.

Variants: order 1 and 2, uniform and graded mesh, and the two starts
(t0 = 0 from the discontinuity; t0 > 0 from the classical solution (13) at
t0 = H (8/N)^2.5, the time at which a graded mesh has 8 cells in the fan),
each over a range of `cells`; the same scheme in plain NumPy
(numpy_solver.py; it computes the same numbers as the default variant, so
it differs only in cost); and the composite formula (expwave.velocity,
expwave.composite_energy) as one point.  Cost: CPU time (time.process_time)
of the whole call, median of repeated runs.

From the curves (log-log interpolation between measured points) the script
reports, per variant, the CPU time to reach a relative error of 1e-3 and
1e-5, and the ratio of that time to the NumPy version's at equal error.

Not a test.  Writes results/work_precision.png, work_precision.md,
work_precision.csv and work_precision.json.
"""
from __future__ import annotations

import json
import math
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import expwave as ew  # noqa: E402
import numpy_solver as ns  # noqa: E402
from bench_solver import build_id, cpu_model  # noqa: E402

G = 5.0 / 3.0
N_REF = 12800
TARGETS = (1e-3, 1e-5)
CELLS = (25, 50, 100, 200, 400, 800, 1600, 3200)
NP_CELLS = (25, 50, 100, 200, 400, 800, 1600)
PANELS = [("delta=1, tau=10", 1.0, 9.0), ("delta=1, tau=1000", 1.0, 999.0),
          ("delta=0 (exact reference)", 0.0, 1.0)]
VARIANTS = [  # name, order, mesh, classical start
    ("order 2, graded, t0=0 (default)", 2, "graded", False),
    ("order 2, graded, start (13)", 2, "graded", True),
    ("order 2, uniform, t0=0", 2, "uniform", False),
    ("order 2, uniform, start (13)", 2, "uniform", True),
    ("order 1, graded, t0=0", 1, "graded", False),
    ("order 1, graded, start (13)", 1, "graded", True),
    ("order 1, uniform, t0=0", 1, "uniform", False),
    ("order 1, uniform, start (13)", 1, "uniform", True),
]
NUMPY = "NumPy version (order 2, graded, t0=0)"
COMPOSITE = "composite formula"
QUICK = "--quick" in sys.argv
OUT = (pathlib.Path(sys.argv[sys.argv.index("--out") + 1]) if "--out" in sys.argv
       else HERE / "results")
if QUICK:           # a small version (for the notebook when no results exist)
    N_REF, CELLS, NP_CELLS = 1600, (25, 50, 100, 200), (25, 50, 100)


def head(d, t):
    return math.log1p(d * t) / d if d > 0 else t


def cpu_median(f, repeat):
    """Median CPU time of f(); short calls are repeated inside a sample."""
    t = time.process_time()
    res = f()
    first = time.process_time() - t
    inner = max(1, int(0.01 / max(first, 1e-6)))
    ts = []
    for _ in range(repeat):
        t = time.process_time()
        for _ in range(inner):
            f()
        ts.append((time.process_time() - t) / inner)
    return float(np.median(ts)), res


def faces_of(dh):
    return np.concatenate([[0.0], np.cumsum(dh)])


def project(faces, ref_faces, ref_u):
    """Mass averages over [faces[i], faces[i+1]] of the piecewise-constant
    reference (zero beyond its active region)."""
    F = np.concatenate([[0.0], np.cumsum(ref_u * np.diff(ref_faces))])
    Fi = np.interp(faces, ref_faces, F)          # constant beyond the end
    return np.diff(Fi) / np.diff(faces)


class Reference:
    """KE and cell-average operator of the reference of one panel."""

    def __init__(self, d, t):
        self.d, self.t = d, t
        self.note = ""
        if d == 0.0:
            k, U = (G - 1) / (G + 1), 2 / (G - 1)
            self.k, self.U = k, U
            self.KE = 0.5 * U * U * t * (1 - 2 / (k + 1) + 1 / (2 * k + 1))
            self.norm = U * t * (1 - 1 / (k + 1))
            self.KE_err = 0.0
            self.u_err = 0.0
            check = float(ew.composite_energy(t, G, 0.0))
            self.note = (f"exact (13); KE = {self.KE:.15g} (composite_energy at "
                         f"delta = 0: {check:.15g})")
            return
        runs = [ew.simulate(G, d, t, cells=N) for N in (N_REF // 4, N_REF // 2, N_REF)]
        K = [s.kinetic[-1] for s in runs]
        self.faces = faces_of(runs[-1].dh[-1])
        self.u = runs[-1].u[-1]
        self.KE = K[-1]
        self.norm = float(np.sum(np.abs(self.u) * runs[-1].dh[-1]))
        d1, d2 = K[1] - K[0], K[2] - K[1]
        p = math.log2(abs(d1 / d2)) if d2 != 0 and d1 != 0 else float("nan")
        pp = p if p == p and 0.5 < p < 4 else 2.0
        self.KE_err = abs(d2) / (2 ** pp - 1) / abs(self.KE)
        # L1 distance of the two finest, on the coarser one's cells
        s2 = runs[1]
        uh = project(faces_of(s2.dh[-1]), self.faces, self.u)
        e21 = float(np.sum(np.abs(s2.u[-1] - uh) * s2.dh[-1])) / self.norm
        s1 = runs[0]
        uh = project(faces_of(s1.dh[-1]), self.faces, self.u)
        e10 = float(np.sum(np.abs(s1.u[-1] - uh) * s1.dh[-1])) / self.norm
        pu = math.log2(e10 / e21 - 1) if e10 > e21 else float("nan")
        puu = pu if pu == pu and 0.5 < pu < 4 else 2.0
        self.u_err = e21 / (2 ** puu - 1)      # e21 ~ (2^p - 1) err(N)
        self.note = (f"solver, order 2, graded, N = {N_REF}, {runs[-1].steps} steps; "
                     f"KE = {self.KE:.10f}, observed order {p:.2f}, Richardson error "
                     f"{self.KE_err:.1e} relative; L1(u) order {pu:.2f}, error {self.u_err:.1e}")

    def averages(self, faces):
        if self.d == 0.0:
            t, k, U = self.t, self.k, self.U
            a, b = faces[:-1], np.minimum(faces[1:], t)
            a = np.minimum(a, t)
            w = b - a
            I = -U * (w - t * ((b / t) ** (k + 1) - (a / t) ** (k + 1)) / (k + 1))
            return I / np.diff(faces)
        return project(faces, self.faces, self.u)

    def errors(self, KE, u, dh):
        eK = abs(KE - self.KE) / abs(self.KE)
        ua = self.averages(faces_of(dh))
        eu = float(np.sum(np.abs(u - ua) * dh)) / self.norm
        return eK, eu


def composite_point(ref, d, t):
    """Cost and errors of the composite formula."""
    cK, KE = cpu_median(lambda: float(ew.composite_energy(t, G, d)), 21)
    eK = abs(KE - ref.KE) / abs(ref.KE)
    if d == 0.0:        # graded sample points: the tail is singular
        faces = t * np.linspace(0.0, 1.0, 4001) ** 2.5
        ua = ref.averages(faces)
    else:
        faces, ua = ref.faces, ref.u
    hc = 0.5 * (faces[1:] + faces[:-1])
    dh = np.diff(faces)
    cu, us = cpu_median(lambda: ew.velocity(t, hc, G, d), 21)
    eu = float(np.sum(np.abs(us - ua) * dh)) / ref.norm
    return {"variant": COMPOSITE, "cells": len(hc), "steps": 0,
            "cost_KE": cK, "cost_u": cu, "err_KE": eK, "err_u": eu}


def time_to(points, key_err, key_cost, target):
    """CPU time at which the curve first reaches `target` (log-log
    interpolation), or None."""
    pts = sorted(points, key=lambda r: r["cells"])
    for a, b in zip(pts, pts[1:]):
        if a[key_err] <= target:
            return a[key_cost]
        if a[key_err] > target >= b[key_err]:
            la, lb = math.log(a[key_err]), math.log(b[key_err])
            f = (math.log(target) - la) / (lb - la)
            return math.exp(math.log(a[key_cost]) + f * (math.log(b[key_cost])
                                                         - math.log(a[key_cost])))
    if pts and pts[0][key_err] <= target:
        return pts[0][key_cost]
    return None


def measure():
    rows, refs = [], {}
    for pname, d, t in PANELS:
        t_ref = time.perf_counter()
        ref = Reference(d, t)
        refs[pname] = ref.note
        print(f"[{pname}] reference: {ref.note} ({time.perf_counter() - t_ref:.1f} s)",
              flush=True)
        H = head(d, t)
        for vname, order, mesh, classical in VARIANTS:
            for N in CELLS:
                t0 = H * (8.0 / N) ** 2.5 if classical else 0.0
                rep = 5 if N <= 800 else 3
                try:
                    cost, s = cpu_median(lambda: ew.simulate(G, d, t, cells=N, order=order,
                                                             mesh=mesh, t0=t0), rep)
                except FloatingPointError as exc:
                    print(f"  {vname} N={N}: failed ({exc})", flush=True)
                    continue
                eK, eu = ref.errors(s.kinetic[-1], s.u[-1], s.dh[-1])
                rows.append({"panel": pname, "variant": vname, "cells": N, "steps": s.steps,
                             "cost_KE": cost, "cost_u": cost, "err_KE": eK, "err_u": eu})
            print(f"  {vname}: done", flush=True)
        for N in NP_CELLS:
            rep = 3
            cost, (o, sv) = cpu_median(lambda: ns.simulate(G, d, t, cells=N), rep)
            eK, eu = ref.errors(o[-1]["kinetic"], o[-1]["u"], o[-1]["dh"])
            rows.append({"panel": pname, "variant": NUMPY, "cells": N, "steps": sv.steps,
                         "cost_KE": cost, "cost_u": cost, "err_KE": eK, "err_u": eu})
        print(f"  {NUMPY}: done", flush=True)
        r = composite_point(ref, d, t)
        r["panel"] = pname
        rows.append(r)
        refs[pname + " KE_err"] = ref.KE_err
        refs[pname + " u_err"] = ref.u_err
    return rows, refs


def plot(rows, refs, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {("2", "graded"): "C0", ("2", "uniform"): "C1", ("1", "graded"): "C2",
              ("1", "uniform"): "C3"}
    fig, axes = plt.subplots(2, len(PANELS), figsize=(5.2 * len(PANELS), 8.4),
                             squeeze=False)
    for j, (pname, d, t) in enumerate(PANELS):
        for i, (ek, ck, lab) in enumerate([("err_KE", "cost_KE", "relative error of KE"),
                                           ("err_u", "cost_u", "relative L1 error of u")]):
            ax = axes[i][j]
            for vname, order, mesh, classical in VARIANTS:
                pts = sorted((r for r in rows if r["panel"] == pname and r["variant"] == vname),
                             key=lambda r: r["cells"])
                if not pts:
                    continue
                ax.loglog([r[ck] for r in pts], [max(r[ek], 1e-16) for r in pts],
                          ls="--" if classical else "-", marker="o", ms=3,
                          color=colors[(str(order), mesh)], label=vname,
                          lw=2.2 if "default" in vname else 1.2)
            pts = sorted((r for r in rows if r["panel"] == pname and r["variant"] == NUMPY),
                         key=lambda r: r["cells"])
            ax.loglog([r[ck] for r in pts], [max(r[ek], 1e-16) for r in pts], color="k",
                      ls=":", marker="s", ms=3, label=NUMPY)
            lo = 1e-9 if d > 0 else 1e-12
            for r in rows:
                if r["panel"] == pname and r["variant"] == COMPOSITE:
                    ax.loglog([r[ck]], [max(r[ek], 2 * lo)], marker="*", ms=14, color="C4",
                              ls="none", label=COMPOSITE)
                    if r[ek] < 2 * lo:
                        ax.annotate(f"{r[ek]:.0e} (exact at delta = 0)", (r[ck], 2 * lo),
                                    xytext=(8, 4), textcoords="offset points", fontsize=7)
            for r in rows:
                if (r["panel"] == pname and r["variant"].endswith("(default)")
                        and r["cells"] == 200):
                    ax.loglog([r[ck]], [max(r[ek], 1e-16)], marker="o", ms=10, mfc="none",
                              color="C0", ls="none", label="default run (cells = 200)")
            floor = refs.get(pname + (" KE_err" if ek == "err_KE" else " u_err"), 0.0)
            if floor > 0:
                ax.axhspan(1e-16, 3 * floor, color="0.85", zorder=0,
                           label="not resolved by the reference")
            for tg in TARGETS:
                ax.axhline(tg, color="0.5", lw=0.6)
            ax.set_ylim(1e-9 if d > 0 else 1e-12, 10.0)
            ax.set_xlabel("CPU seconds (median)")
            ax.set_ylabel(lab)
            ax.set_title(pname, fontsize=10)
            ax.grid(True, which="major", alpha=0.3)
    h, lab = axes[0][0].get_legend_handles_labels()
    fig.legend(h, lab, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.09, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt_t(x):
    if x is None:
        return "not reached"
    return f"{x * 1e3:.3g} ms" if x < 1 else f"{x:.3g} s"


def summary(rows, refs):
    """Markdown table: time to 1e-3 and 1e-5 per variant, ratio to NumPy."""
    out = []
    names = [v[0] for v in VARIANTS] + [NUMPY, COMPOSITE]
    data = {}
    for pname, d, t in PANELS:
        out.append(f"\n**{pname}**. Reference: {refs[pname]}.\n")
        out.append("| variant | KE: time to 1e-3 | KE: 1e-5 | L1(u): time to 1e-3 | "
                   "L1(u): 1e-5 | at cells = 200: KE err, L1(u) err, CPU |")
        out.append("| --- | --- | --- | --- | --- | --- |")
        npt = {}
        for ek, ck in (("err_KE", "cost_KE"), ("err_u", "cost_u")):
            pts = [r for r in rows if r["panel"] == pname and r["variant"] == NUMPY]
            for tg in TARGETS:
                npt[(ek, tg)] = time_to(pts, ek, ck, tg)
        for vname in names:
            pts = [r for r in rows if r["panel"] == pname and r["variant"] == vname]
            if not pts:
                continue
            cells = []
            for ek, ck in (("err_KE", "cost_KE"), ("err_u", "cost_u")):
                for tg in TARGETS:
                    tt = time_to(pts, ek, ck, tg) if vname != COMPOSITE else (
                        pts[0][ck] if pts[0][ek] <= tg else None)
                    ref_t = npt[(ek, tg)]
                    data[(pname, vname, ek, tg)] = tt
                    s = fmt_t(tt)
                    if tt is not None and ref_t is not None and vname != NUMPY:
                        s += f" (NumPy/this: {ref_t / tt:.3g})"
                    elif tt is not None and vname != NUMPY and ref_t is None:
                        s += " (NumPy: not reached)"
                    cells.append(s)
            at = [r for r in pts if r["cells"] == 200] or (pts if vname == COMPOSITE else [])
            if at:
                r = at[0]
                cells.append(f"{r['err_KE']:.1e}, {r['err_u']:.1e}, {fmt_t(r['cost_KE'])}")
            else:
                cells.append("")
            out.append(f"| {vname} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n", data


def _interp_err(pts, ek, ck, cost):
    """log-log interpolated error of a curve at `cost` (None outside it)."""
    pts = sorted(pts, key=lambda r: r[ck])
    for a, b in zip(pts, pts[1:]):
        if a[ck] <= cost <= b[ck]:
            if b[ck] == a[ck]:
                return min(a[ek], b[ek])
            f = (math.log(cost) - math.log(a[ck])) / (math.log(b[ck]) - math.log(a[ck]))
            ea, eb = max(a[ek], 1e-300), max(b[ek], 1e-300)
            return math.exp(math.log(ea) + f * (math.log(eb) - math.log(ea)))
    return None


def dominance(rows):
    """For each variant and each (panel, metric): the variants whose curve
    has a smaller error at equal cost at every measured point of this one
    that lies within the other's cost range (at least 3 such points)."""
    names = [v[0] for v in VARIANTS]
    res = {}
    for pname, d, t in PANELS:
        for ek, ck in (("err_KE", "cost_KE"), ("err_u", "cost_u")):
            curves = {v: [r for r in rows if r["panel"] == pname and r["variant"] == v]
                      for v in names}
            for v in names:
                by = []
                for w in names:
                    if w == v or not curves[w]:
                        continue
                    cmp = [(r[ek], _interp_err(curves[w], ek, ck, r[ck])) for r in curves[v]]
                    cmp = [(a, b) for a, b in cmp if b is not None]
                    if len(cmp) >= 3 and all(b < a for a, b in cmp):
                        by.append(w)
                res[(pname, ek, v)] = by
    return res


def dominance_lines(dom):
    names = [v[0] for v in VARIANTS]
    combos = [(p[0], ek) for p in PANELS for ek in ("err_KE", "err_u")]
    out = ["| variant | dominated in (of %d panel x metric) | by (in every one of them) |"
           % len(combos), "| --- | --- | --- |"]
    for v in names:
        hit = [c for c in combos if dom[(c[0], c[1], v)]]
        common = set(names)
        for c in hit:
            common &= set(dom[(c[0], c[1], v)])
        where = "; ".join(f"{p} {'KE' if ek == 'err_KE' else 'L1(u)'}" for p, ek in hit)
        out.append(f"| {v} | {len(hit)}: {where or '-'} | "
                   f"{', '.join(sorted(common)) if hit and common else '-'} |")
    return out


def main():
    t_start = time.perf_counter()
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    rows, refs = measure()
    res = OUT
    res.mkdir(parents=True, exist_ok=True)
    suffix = ""
    cond = (f"{date}; {cpu_model()}, 2 cores shared; {build_id()}; CPU time, medians of "
            f"3-5 runs (C) and 3 (NumPy); gamma = 5/3")
    plot(rows, refs, res / f"work_precision{suffix}.png",
         "expwave work-precision: " + cond)
    table, data = summary(rows, refs)
    dom = dominance(rows)
    lines = [f"# Work-precision ({'quick version, ' if QUICK else ''}`benchmarks/bench_work_precision.py`)",
             "", f"Measured {cond}. Error: relative error of the kinetic energy (KE) and "
             "relative L1 error of u against the reference of each panel; time: CPU "
             "seconds to reach the error, interpolated log-log on the measured curve "
             "(cells " + ", ".join(map(str, CELLS)) + "; NumPy " +
             ", ".join(map(str, NP_CELLS)) + "); in brackets the ratio of the NumPy "
             "version's time at equal error to this time. \"not reached\": not within "
             "the measured range. The composite formula's cost is one call of "
             "composite_energy (KE) or of velocity on the reference's cell centres (u). The start (13) uses t0 = H (8/N)^2.5.", table]
    lines.append("\n**Dominated variants.** A variant counts as dominated in a panel and "
                 "metric when another variant's curve has a smaller error at equal CPU time "
                 "at every point of it inside the other's cost range (at least 3 points).\n")
    lines += dominance_lines(dom)
    (res / f"work_precision{suffix}.md").write_text("\n".join(lines) + "\n")
    keys = ["panel", "variant", "cells", "steps", "cost_KE", "cost_u", "err_KE", "err_u"]
    with open(res / f"work_precision{suffix}.csv", "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f'"{r[k]}"' if isinstance(r[k], str) else repr(r[k])
                             for k in keys) + "\n")
    (res / f"work_precision{suffix}.json").write_text(json.dumps(
        {"date": date, "conditions": cond, "references": refs, "rows": rows,
         "time_to": [{"panel": k[0], "variant": k[1], "metric": k[2], "target": k[3],
                      "seconds": v} for k, v in data.items()]}, indent=1))
    print("\n".join(lines))
    print(f"\n({time.perf_counter() - t_start:.0f} s wall)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
