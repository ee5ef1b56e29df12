"""The vibrated layer by molecular dynamics: event-driven hard spheres in
gravity on the vibrating plate, beside the dilute DSMC's rows of
``benchmarks/results/plate_states.md``, and one still-floor release beside
the Enskog DSMC's table of ``benchmarks/results/dense_gravity.md``
(docs/md.md, "In gravity and on a plate").

The plate: e = 0.9, smooth spheres, a layer of 10 monolayers
(``layer=10``), phi0 = 0.1, width 10 sigma (1000 spheres), g = 1, an
elastic plate, Gamma = A omega^2/g in GAMMAS at the frequencies FREQS
(units of (7)), PERIODS periods at 20 outputs a period from the uniform
layer at rest, the TC model at T_C; each (Gamma, f) with the seeds SEEDS:

    md(0.9, t=..., solid_fraction=0.1, layer=10, width=10, gravity=1,
       bottom="plate", plate=(A, f), seed=s, t_c=T_C)
    .period_averages(PERIODS // 2, 1.0, RHO_F, PHASE_BINS)

z_cm, the mass above height 1, the fluidized mass (the shells whose
density stays below RHO_F = 3.2, a local solid fraction of half of close
packing, 0.32 = 0.1 x 3.2: at every output of the window, the strict count;
in the period mean; or in the mean at each of PHASE_BINS drive phases, the
phase-resolved count of docs/solver.md, 14.6) and the energy injected and
dissipated per period are means over the seeds with their standard
errors; the state is ``plate_states.state_of`` of each seed's window (the
criterion of that benchmark), listed per seed.

The still floor: the same layer released on a floor, t = 0 ... 4 at 16
outputs per unit, the seeds SEEDS: the largest top height (column - front),
the centre of mass at t = 1, 2, 4 and the first output below 2.5.

Not a test: ``python benchmarks/md_plate.py [--quick]`` prints both tables
and writes ``benchmarks/results/md_plate.md``; ``--quick`` runs one seed
and f = 1 only.
"""
from __future__ import annotations

import argparse
import math
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import expwave as ew  # noqa: E402
from plate_states import state_of  # noqa: E402

E, LAYER, G, PHI0, WIDTH = 0.9, 10.0, 1.0, 0.1, 10.0
GAMMAS = (2.0, 5.0, 10.0, 20.0)
FREQS = (0.5, 1.0)
SEEDS = (1, 2, 3)
PERIODS = 32
OUTPUTS = 20
T_C = 1e-5
RHO_F = 0.5 * 0.64 / PHI0
PHASE_BINS = 10
RESULTS = HERE / "results" / "md_plate.md"


def _sem(x):
    x = np.asarray(x, float)
    return float(np.std(x, ddof=1) / math.sqrt(x.size)) if x.size > 1 else math.nan


def plate_run(gamma_plate, f, seed, periods=PERIODS, t_c=T_C):
    """One seed's run at (Gamma, f): its period averages, state and cost."""
    a = gamma_plate * G / (2 * math.pi * f) ** 2
    t = np.arange(1, OUTPUTS * periods + 1) / (OUTPUTS * f)
    c0 = time.process_time()
    s = ew.md(E, t=t, solid_fraction=PHI0, layer=LAYER, width=WIDTH, gravity=G,
              bottom="plate", plate=(a, f), seed=seed, t_c=t_c, max_collisions=10 ** 10)
    cpu = time.process_time() - c0
    pa = s.period_averages(periods // 2, 1.0, RHO_F, PHASE_BINS)
    pa["fluidized_mean"] = float(np.sum(s.dh[pa["rho_mean"] < RHO_F]))
    i0 = int(np.searchsorted(s.t, pa["window"][0]))
    z = s.potential[i0:] / (G * s.params["column"])
    return dict(A=a, pa=pa, state=state_of(z, pa["repeat"]), cpu=cpu,
                collisions=int(np.sum(s.collisions)), events=int(np.sum(s.events)),
                elastic=int(np.sum(s.elastic)), kicks=s.params["kicks"])


def plate_row(gamma_plate, f, seeds=SEEDS, periods=PERIODS):
    runs = [plate_run(gamma_plate, f, s, periods) for s in seeds]
    row = {"Gamma": gamma_plate, "f": f, "A": runs[0]["A"], "states": [r["state"] for r in runs],
           "cpu": sum(r["cpu"] for r in runs), "collisions": sum(r["collisions"] for r in runs),
           "elastic": sum(r["elastic"] for r in runs), "kicks": sum(r["kicks"] for r in runs)}
    for key in ("z_cm", "mass_above", "fluidized", "fluidized_mean", "fluidized_phase",
                "injected", "dissipated"):
        vals = [r["pa"][key] for r in runs]
        row[key], row[key + "_err"] = float(np.mean(vals)), _sem(vals)
    row["repeat"] = [tuple(r["pa"]["repeat"][m] for m in (1, 2, 3)) for r in runs]
    return row


def floor_release(seeds=SEEDS, t_end=4.0):
    """The still-floor release: top height, centre of mass (units of (7))."""
    t = np.arange(1, int(16 * t_end) + 1) / 16.0
    tops, zs, cpu = [], [], 0.0
    for seed in seeds:
        c0 = time.process_time()
        s = ew.md(E, t=t, solid_fraction=PHI0, layer=LAYER, width=WIDTH, gravity=G,
                  seed=seed, t_c=T_C)
        cpu += time.process_time() - c0
        L = s.params["column"]
        tops.append(L - s.front)
        zs.append(s.potential / (G * L))
    tops, zs = np.array(tops), np.array(zs)
    top = tops.mean(axis=0)
    k = int(np.argmax(top))
    zm = zs.mean(axis=0)
    below = t[np.argmax(zm < 2.5)] if np.any(zm < 2.5) else math.nan
    at = {x: (float(zm[t == x][0]), _sem(zs[:, t == x][:, 0])) for x in (1.0, 2.0, t_end)}
    return {"top": float(top[k]), "top_err": _sem(tops[:, k]), "top_t": float(t[k]),
            "z": at, "below": float(below), "cpu": cpu}


def _fmt(x, e, d=3):
    return f"{x:.{d}f} +- {e:.{d}f}" if math.isfinite(e) else f"{x:.{d}f}"


def plate_table(rows, seeds, periods):
    head = (f"e = {E}, smooth, layer = {LAYER:g}, phi0 = {PHI0}, width {WIDTH:g} "
            f"({int(LAYER * WIDTH ** 2)} spheres), g = {G:g}, elastic plate, t_c = {T_C:g}, "
            f"{periods} periods ({periods // 2} averaged), 20 outputs a period, seeds "
            f"{', '.join(map(str, seeds))}; mean +- standard error over the seeds. "
            f"Fluidized: rho < {RHO_F:g} (solid fraction below 0.32) at every output "
            f"of the window, in its period mean, or in each of its {PHASE_BINS} phase bins' "
            f"means (`period_averages(..., phase_bins={PHASE_BINS})`). Command: "
            "`python benchmarks/md_plate.py`.\n\n")
    cols = ("Gamma", "f", "A", "z_cm", "mass above 1", "fluidized",
            "fluidized (period mean)", "fluidized (phase means)", "injected / dissipated per period", "r1, r2, r3 (first seed)", "state per seed",
            "collisions (elastic share)", "CPU s")
    lines = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
    for r in rows:
        rep = ", ".join(f"{v:.3g}" for v in r["repeat"][0])
        lines.append(
            f"| {r['Gamma']:g} | {r['f']:g} | {r['A']:.3g} | {_fmt(r['z_cm'], r['z_cm_err'])} "
            f"| {_fmt(r['mass_above'], r['mass_above_err'], 2)} "
            f"| {_fmt(r['fluidized'], r['fluidized_err'], 2)} "
            f"| {_fmt(r['fluidized_mean'], r['fluidized_mean_err'], 2)} "
            f"| {_fmt(r['fluidized_phase'], r['fluidized_phase_err'], 2)} "
            f"| {r['injected']:.3g} / {r['dissipated']:.3g} | {rep} "
            f"| {', '.join(r['states'])} "
            f"| {r['collisions']:.3g} ({r['elastic'] / max(r['collisions'], 1):.2g}) "
            f"| {r['cpu']:.1f} |")
    return head + "\n".join(lines) + "\n"


def floor_table(fl, seeds):
    z = fl["z"]
    return ("A layer of 10 monolayers released on a still floor (the same spheres, "
            f"`bottom='wall'`, t_c = {T_C:g}, seeds {', '.join(map(str, seeds))}); beside it "
            "the Enskog DSMC's row at phi0 = 0.1 from `benchmarks/results/dense_gravity.md` "
            "(2 replicas).\n\n"
            "| run | largest top height | at t | centre of mass at t = 1 | t = 2 | t = 4 "
            "| centre of mass below 2.5 at t | CPU s |\n|---|---|---|---|---|---|---|---|\n"
            f"| MD | {_fmt(fl['top'], fl['top_err'], 2)} | {fl['top_t']:.3g} "
            f"| {_fmt(*z[1.0])} | {_fmt(*z[2.0])} | {_fmt(*z[4.0])} | {fl['below']:.3g} "
            f"| {fl['cpu']:.1f} |\n"
            "| Enskog DSMC, phi0 = 0.1 | 12.34 | 2.50 | 4.527 +- 0.059 | 3.397 +- 0.042 "
            "| 1.119 +- 0.007 | 2.75 | |\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    seeds = SEEDS[:1] if args.quick else SEEDS
    freqs = (1.0,) if args.quick else FREQS
    rows = [plate_row(gm, f, seeds) for f in freqs for gm in GAMMAS]
    fl = floor_release(seeds)
    text = ("# The vibrated layer by molecular dynamics\n\n" + plate_table(rows, seeds, PERIODS)
            + "\n" + floor_table(fl, seeds))
    print(text)
    if not args.quick:
        RESULTS.write_text(text)


if __name__ == "__main__":
    main()
