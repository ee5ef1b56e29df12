"""T_rot/T_tr(h) inside the rough-sphere wave: particles against the relaxing
models, profile by profile (docs/solver.md, section 13.3).

For (e, beta) = (0.9, 0.5) and (0.9, 1) at tau = 10 and 100: the particles
(dsmc, the seeds of benchmarks/model_table.py, more replicas) against
euler/relaxing and navier-stokes/relaxing (CELLS cells), and the
navier-stokes/relaxing run at transport_limiter 0.5 and 2.  Inside the wave
is 1 < h < H(t) (model_table.H_INSIDE).  Per column:

- the mass-weighted median of theta = T_rot/T_tr over the particles' bins,
  the mass-weighted mean of theta_model - theta_particles (signed), and the
  L1 distance of model_table.l1_theta (the mean of |theta_model -
  theta_particles| on the particles' bins of 25 particles);
- "noise": the L1 distance a model equal to the particles' mean profile
  would have from their noise alone.  The particles are two runs of R/2
  replicas (seeds s and s + HALF_SEED) whose mean is the profile; the noise
  is half the L1 distance between the two halves (the mean of two
  independent halves has half the spread of their difference), on the fine
  bins and on the coarse ones;
- the same distance on coarse bins of COARSE particle bins (theta of a
  coarse bin = sum T_rot dh / sum T_tr dh over it, for the particles and
  for the model interpolated to the same fine bins);
- the particles' median of theta with T_tr less the spread of u across a
  bin, (1/3) (u_h dh)^2/12, and that of the gas at rest ahead of the head
  (H < h < H + 5), against the closure's theta_0.

Then the profiles themselves, and for e = 0.8 smooth the kinetic energy of
navier-stokes/locked against the particles by parts of the mass (front,
middle, bulk).

Usage: PYTHONPATH=. python benchmarks/rotation_profiles.py [--quick] [--out PATH]
  (default benchmarks/results/rotation_profiles.md; about 3 min of CPU;
  --quick: an eighth of the replicas).
"""
from __future__ import annotations

import pathlib
import sys
import time

import numpy as np

import expwave

#: (e, beta, replicas, the row's index in model_table.ROWS: its seed)
ROUGH = ((0.9, 0.5, 64, 7), (0.9, 1.0, 32, 6))
SMOOTH = (0.8, -1.0, 32, 3)
SEED = 20261221
TAUS = (10.0, 100.0)
CELLS = 400
H_INSIDE = 1.0
COARSE = 8
BIN = 25
HALF_SEED = 1000
#: (label, simulate keywords) of the model columns
COLUMNS = (("euler/relaxing", dict(transport="euler")),
           ("navier-stokes/relaxing", dict(transport="navier-stokes")),
           ("navier-stokes/relaxing, limiter 0.5",
            dict(transport="navier-stokes", transport_limiter=0.5)),
           ("navier-stokes/relaxing, limiter 2",
            dict(transport="navier-stokes", transport_limiter=2.0)))
#: the mass parts of the smooth kinetic-energy split
KE_PARTS = (0.0, 0.5, 2.0, None)
OUT = pathlib.Path(__file__).resolve().parent / "results" / "rotation_profiles.md"


def wmedian(x, w):
    """The w-weighted median of x."""
    o = np.argsort(x)
    cw = np.cumsum(w[o])
    return float(x[o][np.searchsorted(cw, 0.5 * cw[-1])])


def bins(part, k):
    """(h, dh, u, T_tr, T_rot) of the particles' bins at output k."""
    h = np.asarray(part.h, float)
    h = h[k] if h.ndim == 2 else h
    dh = np.broadcast_to(np.asarray(part.dh, float), np.shape(part.u))[k]
    return (h, dh) + tuple(np.asarray(getattr(part, n)[k], float) for n in ("u", "T_tr", "T_rot"))


def halves(pa, pb, k):
    """The bins of the mean of two equal runs, and half the L1 distance of
    their theta over the mask (fine bins, coarse bins) as a function."""
    a, b = bins(pa, k), bins(pb, k)
    mean = a[:2] + tuple(0.5 * (x + y) for x, y in zip(a[2:], b[2:]))

    def noise(m):
        dh = a[1][m]
        fine = 0.5 * float(np.sum(np.abs(a[4][m] / a[3][m] - b[4][m] / b[3][m]) * dh) / dh.sum())
        ca = coarse((a[4] * a[1])[m], COARSE) / coarse((a[3] * a[1])[m], COARSE)
        cb = coarse((b[4] * b[1])[m], COARSE) / coarse((b[3] * b[1])[m], COARSE)
        return fine, 0.5 * float(np.mean(np.abs(ca - cb)))
    return mean, noise


def coarse(x, n):
    """Sums over consecutive groups of n (a last partial group dropped)."""
    m = (x.size // n) * n
    return x[:m].reshape(-1, n).sum(axis=1)


def column_stats(sol, b, m):
    """The numbers of one model column on the particles' bins b, mask m."""
    h, dh, _, Tt, Tr = b
    tm_t = np.interp(h, sol.h_k, sol.T_tr_k)
    tm_r = np.interp(h, sol.h_k, sol.T_rot_k)
    tp, tm, w = Tr[m] / Tt[m], tm_r[m] / tm_t[m], dh[m] / dh[m].sum()
    ct = coarse((Tr * dh)[m], COARSE) / coarse((Tt * dh)[m], COARSE)
    cm = coarse((tm_r * dh)[m], COARSE) / coarse((tm_t * dh)[m], COARSE)
    return dict(median=wmedian(tm, dh[m]), signed=float(np.sum((tm - tp) * w)),
                l1=float(np.sum(np.abs(tm - tp) * w)),
                l1_coarse=float(np.mean(np.abs(cm - ct))))


class _Frame:
    """One output of a model run, its cells' h, T_tr, T_rot."""

    def __init__(self, sol, k):
        self.h_k = np.asarray(sol.h[k], float)
        self.T_tr_k = np.asarray(sol.T_tr[k], float)
        self.T_rot_k = np.asarray(sol.T_rot[k], float)


def rough_row(e, beta, replicas, index):
    c = expwave.coefficients(e, beta)
    times = [(tau - 1.0) / float(c.delta) for tau in TAUS]
    t0 = time.process_time()
    pa, pb = (expwave.dsmc(c, t=times, replicas=replicas // 2, seed=SEED + index + off,
                           bin_particles=BIN) for off in (0, HALF_SEED))
    cpu_p = time.process_time() - t0
    sols = {lab: expwave.simulate(c, times, cells=CELLS, rotation="relaxing", **kw)
            for lab, kw in COLUMNS}
    out = dict(e=e, beta=beta, replicas=replicas, theta0=float(c.theta), cpu=cpu_p, taus=[])
    for k, tau in enumerate(TAUS):
        head = float(expwave.wave_head(times[k], float(c.delta)))
        b, noise = halves(pa, pb, k)
        h, dh, u, Tt, Tr = b
        m = (h > H_INSIDE) & (h < head) & (Tt > 0)
        ahead = (h > head) & (h < head + 5.0)
        spread = (np.gradient(u, h) * dh) ** 2 / 36.0
        r = dict(tau=tau, head=head, median=wmedian(Tr[m] / Tt[m], dh[m]),
                 median_spread=wmedian(Tr[m] / (Tt[m] - spread[m]), dh[m]),
                 ahead=wmedian(Tr[ahead] / Tt[ahead], dh[ahead]),
                 noise=noise(m),
                 cols={lab: column_stats(_Frame(s, k), b, m) for lab, s in sols.items()},
                 profile=profile(b, head, {lab: _Frame(sols[lab], k) for lab, _ in COLUMNS[:2]}))
        out["taus"].append(r)
    return out


def profile(b, head, frames):
    """theta at a few h: particles (+- error) and the two main columns, and
    the models' T_tr and T_rot over the particles'."""
    h, dh, _, Tt, Tr = b
    pts = [0.5, 1.0] + [round(x, 2) for x in np.linspace(1.0, head, 6)[1:]]
    rows = []
    for x in pts:
        s = np.abs(h - x) <= 0.25            # 8 bins about x
        pt, pr = np.sum((Tt * dh)[s]), np.sum((Tr * dh)[s])
        row = dict(h=x, theta=pr / pt)
        for lab, f in frames.items():
            mt = np.sum(np.interp(h[s], f.h_k, f.T_tr_k) * dh[s])
            mr = np.sum(np.interp(h[s], f.h_k, f.T_rot_k) * dh[s])
            row[lab] = (mr / mt, mt / pt, mr / pr)
        rows.append(row)
    return rows


def smooth_ke(e, beta, replicas, index):
    """Kinetic energy of navier-stokes/locked and the particles by parts of
    the mass at tau = 100: (part, particles, model) rows."""
    c = expwave.coefficients(e, beta)
    t = (TAUS[-1] - 1.0) / float(c.delta)
    part = expwave.dsmc(c, t=[t], replicas=replicas, seed=SEED + index, bin_particles=BIN)
    sol = expwave.simulate(c, [t], cells=CELLS, transport="navier-stokes")
    head = float(expwave.wave_head(t, float(c.delta)))
    h = np.asarray(part.h, float)
    h = h[0] if h.ndim == 2 else h
    dh = np.broadcast_to(np.asarray(part.dh, float), np.shape(part.u))[0]
    u = np.asarray(part.u[0], float)
    Txx = np.asarray(part.P_xx[0], float) / (float(c.gamma) * np.asarray(part.rho[0], float))
    kp = 0.5 * dh * (u ** 2 - np.nan_to_num(Txx) / BIN)
    kpe = dh * np.abs(u) * np.nan_to_num(np.asarray(part.errors["u"][0], float))
    hf = np.asarray(sol.h[0], float)
    km = 0.5 * np.asarray(sol.dh[0], float) * np.asarray(sol.u[0], float) ** 2
    edges = [x if x is not None else head for x in KE_PARTS] + [np.inf]
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (h >= lo) & (h < hi)
        rows.append((lo, hi, float(np.sum(kp[sel])), float(np.sqrt(np.sum(kpe[sel] ** 2))),
                     float(np.sum(km[(hf >= lo) & (hf < hi)]))))
    return dict(e=e, replicas=replicas, head=head, rows=rows,
                total=(float(part.kinetic[0]), float(part.kinetic_err[0]), float(sol.kinetic[0])))


def markdown(rough, ke, seconds) -> str:
    L = ["## T_rot/T_tr inside the wave, 1 < h < H(t)\n",
         "| e, beta | tau | H | particles: median | median, T_tr less the u spread | "
         "ahead of the head (theta_0) | noise L1 (fine / coarse) | column | median | "
         f"signed mean | L1 | L1, bins of {COARSE} |",
         "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: |"]
    for r in rough:
        for t in r["taus"]:
            head = (f"| {r['e']:g}, {r['beta']:g} | {t['tau']:g} | {t['head']:.1f} | "
                    f"{t['median']:.3f} | {t['median_spread']:.3f} | {t['ahead']:.3f} "
                    f"({r['theta0']:.3f}) | {t['noise'][0]:.3f} / {t['noise'][1]:.3f} |")
            for lab, s in t["cols"].items():
                L.append(f"{head} {lab} | {s['median']:.3f} | {s['signed']:+.3f} | "
                         f"{s['l1']:.3f} | {s['l1_coarse']:.3f} |")
    L += ["", "## Profiles: theta (particles, over 8 bins about h) and the models' "
          "theta, T_tr/T_tr,particles, T_rot/T_rot,particles\n",
          "| e, beta | tau | h | particles | euler/relaxing | navier-stokes/relaxing |",
          "| --- | ---: | ---: | ---: | --- | --- |"]
    for r in rough:
        for t in r["taus"]:
            for p in t["profile"]:
                cells = [f"{v[0]:.3f} ({v[1]:.2f}, {v[2]:.2f})"
                         for v in (p["euler/relaxing"], p["navier-stokes/relaxing"])]
                L.append(f"| {r['e']:g}, {r['beta']:g} | {t['tau']:g} | {p['h']:g} | "
                         f"{p['theta']:.3f} | {cells[0]} | {cells[1]} |")
    kp, kpe, km = ke["total"]
    L += ["", f"## e = {ke['e']:g} smooth, tau = 100: kinetic energy by parts of the mass "
          f"(navier-stokes/locked against {ke['replicas']} particle replicas)\n",
          "| mass | particles (bins' ubar^2 less the noise, ± from the bins' errors of u) | "
          "model | model - particles | share of the excess |",
          "| --- | ---: | ---: | ---: | ---: |"]
    for lo, hi, p, pe, m in ke["rows"]:
        name = f"{lo:.3g} < h < {hi:.3g}" if np.isfinite(hi) else f"h > {lo:.3g} (ahead)"
        L.append(f"| {name} | {p:.4f} ± {pe:.4f} | {m:.4f} | {m - p:+.4f} "
                 f"({100 * (m / p - 1) if p > 0 else 0.0:+.1f} %) | {(m - p) / (km - kp):.2f} |")
    L.append(f"| all | {kp:.4f} ± {kpe:.4f} | {km:.4f} | {km - kp:+.4f} "
             f"({100 * (km / kp - 1):+.1f} %) | 1 |")
    cost = "; ".join(f"({r['e']:g}, {r['beta']:g}): {r['replicas']} replicas, "
                     f"{r['cpu']:.0f} s" for r in rough)
    L += ["", f"Particles: two runs dsmc(e, beta, t, replicas=R/2, seed={SEED} + the row of "
          f"model_table.py, and {HALF_SEED} more) for the rough rows, one of R replicas for the "
          f"smooth one, default density, bins of {BIN} particles ({cost}). Models at "
          f"{CELLS} cells. {seconds:.0f} s of CPU in all."]
    return "\n".join(L) + "\n"


def main(argv):
    out = pathlib.Path(argv[argv.index("--out") + 1]) if "--out" in argv else OUT
    t0 = time.process_time()
    q = 8 if "--quick" in argv else 1
    rough = [rough_row(e, b, R // q, i) for e, b, R, i in ROUGH]
    ke = smooth_ke(SMOOTH[0], SMOOTH[1], SMOOTH[2] // q, SMOOTH[3])
    md = markdown(rough, ke, time.process_time() - t0)
    print(md)
    out.write_text(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
