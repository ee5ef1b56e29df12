"""Speed and memory of the molecular dynamics (expwave.md_homogeneous).

Collisions per CPU second of elastic hard spheres (e = 1, smooth) in the
periodic box at N = 1e3, 1e4, 1e5 and solid fractions 0.1 and 0.3, each
run for about 5 collisions per particle after no equilibration, the CPU
time (time.process_time: the core runs in the calling thread) the median
of 3 runs less the median of 3 runs of the initial placement alone; the cost per collision relative to N = 1e3 in the same run of
this script; bytes per particle of the workspace (``_core.md_bytes``).
Prints a Markdown table (docs/md.md quotes it).  Usage:

    PYTHONPATH=. nice python benchmarks/bench_md.py [reps]

With ``--driver BIN...`` it times instead the C driver
benchmarks/md_profile.c, built once per version of the core to compare
(the CPU time of ew_md_advance alone, 5 collisions per particle; the
versions alternate, so they see the same load), median of reps runs:

    PYTHONPATH=. nice python benchmarks/bench_md.py --driver old/md_profile new/md_profile

With ``--column [reps]`` it times the expanding column (expwave.md, e = 0.9
smooth, the default width of 20 sigma, no equilibration) at N = 1e4 and
1e5 and phi0 = 0.01 and 0.1: collisions per CPU second of the core's
thread in the second output interval (from t_1, about 0.3 collisions per
particle, to t_2, about 3 more), which leaves out the placement; the
median of reps runs (different seeds), with the ratio to N = 1e4 of the
same phi in the same run of this script.

With ``--speed OLD NEW [reps] [--million] [--only=G]`` it compares two builds of the
driver benchmarks/md_profile.c (the core before and after a change;
md_profile.c itself from the newer tree, which takes e), alternating
them run by run so that both see the same load: the box (e = 1 and 0.9)
and the column (the wall, width 20 sigma, e = 0.9 and 1) at phi = 0.1 and
0.3, and the dilute column (phi0 = 0.01), each at N = 1e4 (3 collisions
per sphere) and 1e5 (1 per sphere); ``--million`` adds N = 1e6 (the box
at phi = 0.1 and 0.3, e = 1, and the column at phi0 = 0.1 and 0.01,
e = 0.9; 1 per sphere).
Collisions per CPU second of ew_md_advance alone, median of reps runs
(default 3) each, the ratio new/old, the cost per collision against
N = 1e4 of the same row (new) and bytes per particle (new); the table
goes to benchmarks/results/md_speed.md as well as to the screen
(``--only=box``, ``column`` or ``million``: those rows alone, into
md_speed_box.md etc., so that the parts can run side by side):

    make build/ctest/libew.a      # in each tree, then in each:
    cc -O2 -Icsrc benchmarks/md_profile.c build/ctest/libew.a \
       $(gsl-config --libs) -lm -o /tmp/md_new
    PYTHONPATH=. nice python benchmarks/bench_md.py --speed /tmp/md_old /tmp/md_new

With ``--answer [replicas [beta [enskog_replicas]]] [--phis=P,...]`` it prints the answer table of
docs/md.md: e = 0.9, smooth (beta = -1, the default) or rough, KE at
tau = 10 and h_m = M^2/(2 E), molecular dynamics (width 10 sigma, the
default half space, 2 equilibrating collisions per sphere, ``replicas``
per phi0, default 8) at phi0 = 0.01, 0.05, 0.1, 0.2, 0.3 beside the dilute
DSMC (its default resolution, the same replicas; in the units of (7) it
does not depend on phi0), the dilute model (8) and the dense one
(``simulate(..., solid_fraction=phi0, e=e)``: the Enskog pressure of
smooth spheres with restitution e), with standard errors over replicas
and the CPU seconds of each run.  A second table puts the MD beside
the Enskog DSMC (``dsmc(..., solid_fraction=phi0)`` at its defaults,
``enskog_replicas`` runs, default 4, seed 26): KE, h_m and M with their
ratios and the differences in combined standard errors.  A third table gives the colliding pairs'
``pair_normal`` (<(g.n)^2> / (4 T_p), T_p the pairs' tangential
temperature; 1 under molecular chaos) and the clustering index (the mean
over the slabs of mass) in the output intervals ending at tau = 2, 4 and
10 (extra output times do not change the trajectories).  ``--phis=0.01,0.05``
restricts the rows to those phi0 (the same runs as the full table's rows:
each row's runs depend on phi0 and the seed alone), e.g. the Enskog DSMC at
the MD's replica count where the full table has fewer:

    PYTHONPATH=. nice python benchmarks/bench_md.py --answer 8 -1 8 --phis=0.01,0.05,0.1,0.2

With ``--profiles [replicas [dense_replicas]] [--ship]`` it puts the MD
(width 10 sigma, 2 equilibrating collisions per sphere) beside the Enskog
DSMC (``dsmc(..., solid_fraction=phi0)`` at its defaults) with equal
replica counts (default 16; ``dense_replicas``, default 12, for smooth
spheres at phi0 = 0.3, whose Enskog DSMC costs about 36 s of CPU a replica)
and the dense solver, e = 0.9 smooth and beta = 0.5, phi0 = 0.1 and 0.3:
KE, M and h_m at tau = 2, 5, 10 with the z of each difference (and 64 MD
replicas at smooth phi0 = 0.3), the momentum and KE by mass shell at
tau = 10, and the L1 distances of u(h), rho(h), T_tr(h) (and T_rot/T_tr
for rough spheres) at tau = 10 with bootstrap errors and the noise floor;
the tables go to benchmarks/results/md_profiles.md, and with ``--ship``
the profiles to expwave/data/md_profiles.npz (``make report``'s
md_profiles.png).  Replica r is child r of SeedSequence(26), computed
once and cached as an .npz under $EXPWAVE_MD_PROFILES (default
/tmp/expwave_md_profiles), so the runs can be made in parts, side by side:

    PYTHONPATH=. nice python benchmarks/bench_md.py --profiles run enskog -1 0.3 0 6
    PYTHONPATH=. nice python benchmarks/bench_md.py --profiles 16 12 --ship

(``run KIND BETA PHI0 R0 R1``: replicas R0 to R1 - 1 of "md", "enskog",
"mddeep" (the MD in the Enskog DSMC's column) or "mdeqN" (N equilibrating
collisions per sphere).)

With ``--correlations [seeds]`` it follows the homogeneous cooling of
e = 0.9 smooth spheres in the box (N = 4000, the boxes of the cooling-rate
table of docs/md.md) at phi = 0.1, 0.2 and 0.3 to t = 100, ``seeds`` runs
(default 3) each, and prints per window of time the pair ratios
(collision-weighted means of the frames'), the clustering index, the
collision frequency over Enskog's 4 n g_0 sqrt(pi T) per sphere
(omega/omega_E, T integrated over the window) and a_2, with standard
errors over seeds; the product omega/omega_E * pair_normal is the cooling
rate over Enskog's for a Maxwellian (the energy lost per collision is
(1 - e^2)/4 (g.n)^2).
"""
import os
import subprocess
import sys
import time

import numpy as np

import expwave
from expwave import _core

# time of ~5 collisions per particle: the rate per particle is
# 2 sqrt(pi) n g0 (T = 1), n = 6 phi / pi
def _t_end(phi, per_particle=5.0):
    n = 6 * phi / np.pi
    g0 = (1 - phi / 2) / (1 - phi) ** 3
    return per_particle / (2 * np.sqrt(np.pi) * n * g0)


def _cpu(n, phi, t, seed):
    t0 = time.process_time()
    r = expwave.md_homogeneous(1.0, t=[t], solid_fraction=phi, particles=n, seed=seed,
                               equilibrate=0)
    return time.process_time() - t0, r


def one(n, phi, reps):
    """Median CPU seconds of the dynamics alone: a run to t_end less a run
    to t = 1e-9 (the initial placement, which random addition makes
    costly near phi = 0.3), each the median of reps runs."""
    full, init, coll, ev = [], [], 0, 0
    for k in range(reps):
        s, r = _cpu(n, phi, _t_end(phi), k + 1)
        full.append(s)
        init.append(_cpu(n, phi, 1e-9, k + 1)[0])
        coll, ev = int(r.collisions[-1]), int(r.events[-1])
    return float(np.median(full) - np.median(init)), coll, ev


def main(reps=3):
    rows = []
    print("| N | phi | collisions | events/collision | CPU s (dynamics) | collisions/s "
          "| cost/collision vs N=1e3 | bytes/particle |")
    print("|---|---|---|---|---|---|---|---|")
    for phi in (0.1, 0.3):
        base = None
        for n in (1000, 10000, 100000):
            s, coll, ev = one(n, phi, reps)
            per = s / coll
            base = per if base is None else base
            rows.append((n, phi, coll, s))
            print(f"| {n} | {phi} | {coll} | {ev / coll:.2f} | {s:.3g} | {coll / s:.3g} "
                  f"| {per / base:.2f} | {_core.md_bytes(n, phi) / n:.0f} |", flush=True)


def _driver(binary, n, phi, per):
    out = subprocess.run([os.path.abspath(binary), str(n), str(phi), str(per)], check=True,
                         capture_output=True, text=True).stdout.split()
    field = dict(zip(out[::2], out[1::2]))
    return float(field["cpu"]), int(field["collisions"]), int(field["events"]), \
        float(field["bytes/particle"])


def _speed_run(binary, n, phi, per, geometry, e):
    out = subprocess.run([os.path.abspath(binary), str(n), str(phi), str(per), geometry,
                          str(e)], check=True, capture_output=True, text=True).stdout.split()
    field = dict(zip(out[::2], out[1::2]))
    return (float(field["cpu"]), int(field["collisions"]), int(field["events"]),
            float(field["bytes/particle"]))


SPEED_ROWS = [(g, e, phi) for g, es in (("box", (1.0, 0.9)), ("column", (0.9, 1.0)))
              for e in es for phi in (0.1, 0.3)] + [("column", 0.9, 0.01)]


def speed(old, new, reps=3, million=False, only=None, out="benchmarks/results/md_speed.md"):
    """Collisions per CPU second, old and new driver alternating; writes out
    (only: the rows of that geometry, "box" or "column", or of N = 1e6,
    "million", into md_speed_<only>.md beside out)."""
    lines = [f"Collisions per CPU second of ew_md_advance (`benchmarks/md_profile.c`), "
             f"median of {reps} runs each, old and new alternating; load average at the "
             f"start {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.", "",
             "| geometry | e | phi | N | collisions | events/collision | old coll/s "
             "| new coll/s | new/old | cost/collision vs N=1e4 (new) | bytes/particle (new) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    rows = [(g, e, phi, n, 3 if n == 10000 else 1) for g, e, phi in SPEED_ROWS
            for n in (10000, 100000)]
    if million or only == "million":
        rows += [("box", 1.0, 0.1, 1000000, 1), ("box", 1.0, 0.3, 1000000, 1),
                 ("column", 0.9, 0.1, 1000000, 1), ("column", 0.9, 0.01, 1000000, 1)]
    if only is not None:
        rows = [r for r in rows if (r[3] == 1000000) == (only == "million")
                and (only == "million" or r[0] == only)]
        out = out.replace(".md", f"_{only}.md")
    base = {}
    for g, e, phi, n, per in rows:
        cpu = {old: [], new: []}
        for _ in range(reps):
            for b in (old, new):
                s, coll, ev, byt = _speed_run(b, n, phi, per, g, e)
                cpu[b].append(s)
        r_old, r_new = coll / np.median(cpu[old]), coll / np.median(cpu[new])
        key = (g, e, phi)
        if n == 10000:
            base[key] = r_new
        cost = f"{base[key] / r_new:.2f}" if key in base else "-"
        line = (f"| {g} | {e:g} | {phi:g} | {n} | {coll} | {ev / coll:.2f} | {r_old:.3g} "
                f"| {r_new:.3g} | {r_new / r_old:.2f} | {cost} | {byt:.0f} |")
        lines.append(line)
        print(line, flush=True)
    with open(out, "w") as fh:
        fh.write("# Molecular dynamics: speed before and after (bench_md.py --speed)\n\n")
        fh.write("\n".join(lines) + "\n")


def drivers(binaries, reps=3, sizes=(1000, 10000, 100000), phis=(0.1, 0.3), per=5):
    """Collisions per CPU second of each driver binary, alternating runs."""
    print("| N | phi | " + " | ".join(f"coll/s ({b})" for b in binaries)
          + " | events/coll | bytes/particle |")
    print("|---|---|" + "---|" * (len(binaries) + 2))
    for phi in phis:
        for n in sizes:
            cpu = {b: [] for b in binaries}
            for _ in range(reps):
                for b in binaries:
                    s, coll, ev, byt = _driver(b, n, phi, per)
                    cpu[b].append(s)
            rates = " | ".join(f"{coll / np.median(cpu[b]):.3g}" for b in binaries)
            print(f"| {n} | {phi} | {rates} | {ev / coll:.2f} | {byt:.0f} |", flush=True)


def column(reps=3, sizes=(10000, 100000), phis=(0.01, 0.1)):
    """Collisions per CPU second of the column in its second interval."""
    from expwave.md import md
    print("| N | phi0 | collisions | events/collision | collisions/s (median) "
          "| cost/collision vs N=1e4 | bytes/particle |")
    print("|---|---|---|---|---|---|---|")
    for phi in phis:
        base = None
        for n in sizes:
            column = n / 400.0
            t1, t2 = 0.05, 0.6       # ~5.5 g0 collisions per particle per unit of t
            rates, coll, ev = [], 0, 0
            for k in range(reps):
                r = md(0.9, t=[t1, t2], solid_fraction=phi, particles=n, column=column,
                       seed=k + 1, equilibrate=0, threads=1)
                coll, ev = int(r.collisions[1]), int(r.events[1])
                rates.append(coll / float(r.seconds[1]))
            rate = float(np.median(rates))
            base = rate if base is None else base
            print(f"| {n} | {phi} | {coll} | {ev / coll:.2f} | {rate:.3g} | {base / rate:.2f} "
                  f"| {r.params['bytes_per_particle']:.0f} |", flush=True)


def _pair_rows(r, tt):
    """pair_normal, pair_speed and the clustering index of an MDSolution
    at the output times tt, as text."""
    out = []
    for k in range(len(tt)):
        out.append(f"{r.pair_normal[k]:.3f} +- {r.pair_normal_err[k]:.3f} "
                   f"/ {r.cluster_index[k]:.3f} +- {r.cluster_index_err[k]:.3f}")
    return " | ".join(out)


def _z(a, ea, b, eb):
    """(a - b) in combined standard errors."""
    return (a - b) / float(np.hypot(ea, eb))


def _enskog_cells(e, beta, t, phi, replicas, md_row):
    """The Enskog DSMC at phi0 (its defaults, ``replicas`` runs, seed 26)
    as table cells, with MD's z-scores against it; and its CPU seconds."""
    from expwave.md import _h_m
    t0 = time.process_time()
    d = expwave.dsmc(e, beta, t=t, seed=26, replicas=replicas, threads=1, solid_fraction=phi)
    s = time.process_time() - t0
    h, he = _h_m(d.samples)
    ke, kee, m, me = d.kinetic[0], d.kinetic_err[0], d.momentum[0], d.momentum_err[0]
    zk = _z(md_row[0], md_row[1], ke, kee)
    zh = _z(md_row[2], md_row[3], h[0], he[0])
    zm = _z(md_row[4], md_row[5], m, me)
    return (f"{ke:.3f} +- {kee:.3f} | {h[0]:.2f} +- {he[0]:.2f} | {m:.3f} +- {me:.3f} "
            f"| {md_row[0] / ke - 1:+.1%} ({zk:+.1f}) | {md_row[2] / h[0] - 1:+.1%} ({zh:+.1f}) "
            f"| {md_row[4] / m - 1:+.1%} ({zm:+.1f})"), d.params["particles"], s


def answer(replicas=8, beta=-1.0, phis=(0.01, 0.05, 0.1, 0.2, 0.3), e=0.9, width=10.0,
           tau=10.0, enskog_replicas=4):
    """The answer table: MD, the dilute and the Enskog DSMC and the models at tau."""
    from expwave.md import _h_m, md
    c = expwave.coefficients(e, beta)
    t = [(tau - 1.0) / float(c.delta)]
    t0 = time.process_time()
    d = expwave.dsmc(e, beta, t=t, seed=26, replicas=replicas, threads=1)
    sd = time.process_time() - t0
    hd, hde = _h_m(d.samples)
    dil = expwave.simulate(c.gamma, c.delta, t)
    print(f"e = {e}, beta = {beta}, tau = {tau:g} (t = {t[0]:.4g}); MD width {width:g} sigma, "
          f"{replicas} replicas each; DSMC {d.params['particles']} particles, {replicas} "
          f"replicas, {sd:.0f} s; Enskog DSMC at its defaults, {enskog_replicas} replicas")
    print("| phi0 | g_0 | KE MD | KE DSMC | KE model | KE dense model | h_m MD | h_m DSMC "
          "| h_m model | h_m dense model | M MD | M dense model | spheres | CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    taus = (2.0, 4.0)
    tt = [(x - 1.0) / float(c.delta) for x in taus] + t
    pairs, enskog = [], []
    for phi in phis:
        t0 = time.process_time()
        r = md(e, beta, t=tt, solid_fraction=phi, width=width, seed=26, replicas=replicas,
               equilibrate=2, threads=1)
        s = time.process_time() - t0
        pairs.append(f"| {phi} | {_pair_rows(r, tt)} |")
        h, he = r.h_m()
        row = (r.kinetic[-1], r.kinetic_err[-1], h[-1], he[-1], r.momentum[-1],
               r.momentum_err[-1])
        cells, n, se = _enskog_cells(e, beta, t, phi, enskog_replicas, row)
        enskog.append(f"| {phi} | {r.kinetic[-1]:.3f} +- {r.kinetic_err[-1]:.3f} "
                      f"| {h[-1]:.2f} +- {he[-1]:.2f} | {r.momentum[-1]:.3f} +- "
                      f"{r.momentum_err[-1]:.3f} | {cells} | {n} | {se:.0f} |")
        den = expwave.simulate(c.gamma, c.delta, t, solid_fraction=phi, e=e)
        g0 = float(expwave.g0(phi))
        print(f"| {phi} | {g0:.3f} | {r.kinetic[-1]:.3f} +- {r.kinetic_err[-1]:.3f} "
              f"| {d.kinetic[0]:.3f} +- {d.kinetic_err[0]:.3f} | {dil.kinetic[0]:.3f} "
              f"| {den.kinetic[0]:.3f} | {h[-1]:.2f} +- {he[-1]:.2f} | {hd[0]:.2f} +- {hde[0]:.2f} "
              f"| {dil.escaped_mass[0]:.2f} | {den.escaped_mass[0]:.2f} "
              f"| {r.momentum[-1]:.3f} +- {r.momentum_err[-1]:.3f} | {den.momentum[0]:.3f} "
              f"| {r.params['particles']} | {s:.0f} |", flush=True)
    print()
    print("MD against the Enskog DSMC (MD/Enskog - 1, in parentheses the difference in "
          "combined standard errors):")
    print("| phi0 | KE MD | h_m MD | M MD | KE Enskog DSMC | h_m Enskog DSMC | M Enskog DSMC "
          "| KE MD/Enskog | h_m MD/Enskog | M MD/Enskog | DSMC particles | CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for row in enskog:
        print(row, flush=True)
    print()
    print("pair_normal / clustering index of the MD column, in the intervals ending at tau:")
    print("| phi0 | " + " | ".join(f"tau = {x:g}" for x in taus + (tau,)) + " |")
    print("|---|" + "---|" * (len(taus) + 1))
    for row in pairs:
        print(row, flush=True)


def _window(r, t, lo, hi, n, phi):
    """The pair ratios, clustering index, omega/omega_E and a_2 of one run
    over the frames with lo < t <= hi."""
    k = (t > lo) & (t <= hi)
    w = r.pair_collisions[k].astype(float)
    out = {name: float(np.sum(w * getattr(r, name)[k]) / np.sum(w))
           for name in ("pair_normal", "pair_speed", "pair_tangential", "pair_cm")}
    out["cluster"] = float(np.mean(r.cluster[k]))
    out["a2"] = float(np.mean(r.a2[k]))
    tk = np.r_[0.0, t]
    sq = np.sqrt(np.r_[1.0, r.T_tr])
    i0, i1 = int(np.searchsorted(tk, lo)), int(np.searchsorted(tk, hi))   # window edges
    integral = float(np.trapezoid(sq[i0:i1 + 1], tk[i0:i1 + 1]))
    dens = 6.0 * phi / np.pi
    rate = 4.0 * dens * float(expwave.g0(phi)) * np.sqrt(np.pi)
    out["omega"] = (2.0 * float(np.sum(w)) / n) / (rate * integral)
    return out


def correlations(seeds=3, phis=(0.1, 0.2, 0.3), e=0.9, n=4000, t_end=100.0,
                 windows=((0, 2), (2, 5), (5, 10), (10, 20), (20, 50), (50, 100))):
    """The growth of the pair correlations and the clustering in the box."""
    t = np.arange(1.0, t_end + 0.5, 1.0)
    names = ("pair_normal", "pair_speed", "pair_tangential", "pair_cm", "cluster", "omega",
             "a2")
    print(f"e = {e} smooth, N = {n}, {seeds} seeds; means over seeds +- standard errors")
    print("| phi | t | pair_normal | pair_speed | pair_tangential | pair_cm | cluster "
          "| omega/omega_E | omega/omega_E * pair_normal | a2 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for phi in phis:
        rows = {wdw: [] for wdw in windows}
        t0 = time.process_time()
        for seed in range(1, seeds + 1):
            r = expwave.md_homogeneous(e, t=t, solid_fraction=phi, particles=n, seed=seed)
            for wdw in windows:
                rows[wdw].append(_window(r, t, wdw[0], wdw[1], n, phi))
        cpu = time.process_time() - t0
        for wdw in windows:
            v = {k: np.array([x[k] for x in rows[wdw]]) for k in names}
            v["prod"] = v["omega"] * v["pair_normal"]

            def f(k, d=3):
                sem = np.std(v[k], ddof=1) / np.sqrt(seeds) if seeds > 1 else np.nan
                return f"{np.mean(v[k]):.{d}f} +- {sem:.{d}f}"
            print(f"| {phi} | {wdw[0]}-{wdw[1]} | {f('pair_normal')} | {f('pair_speed')} "
                  f"| {f('pair_tangential')} | {f('pair_cm')} | {f('cluster')} "
                  f"| {f('omega')} | {f('prod')} | {f('a2', 4)} |", flush=True)
        print(f"<!-- phi = {phi}: {cpu:.0f} s of CPU -->", flush=True)


# ------------------------------------------------------------ --profiles
PROFILE_SEED = 26
PROFILE_CACHE = os.environ.get("EXPWAVE_MD_PROFILES", "/tmp/expwave_md_profiles")
PROFILE_TAUS = (2.0, 5.0, 10.0)
PROFILE_FIELDS = ("h", "dh", "rho", "u", "T_tr", "T_rot")


def _profile_times(beta, e=0.9):
    c = expwave.coefficients(e, beta)
    return c, [(x - 1.0) / float(c.delta) for x in PROFILE_TAUS]


def _profile_replica(kind, beta, phi, r, cache=PROFILE_CACHE, e=0.9, width=10.0):
    """Replica r of the MD (width 10, 2 equilibrating collisions per sphere;
    kind "md", its default half space, "mddeep", the column of the Enskog
    DSMC, or "mdeqN", N equilibrating collisions per sphere) or of the Enskog DSMC (kind "enskog", its defaults; "enskogeqN", started relaxed by N collisions per particle) at phi0, seeded with child r of
    SeedSequence(PROFILE_SEED) (the bits of replica r of a run with
    replicas=R and that seed): its diagnostics and profiles at tau = 2, 5,
    10, cached as one .npz per replica."""
    from expwave._seeds import child_state
    from expwave.md import md
    path = os.path.join(cache, f"{kind}_e{e:g}_b{beta:g}_phi{phi:g}_r{r}.npz")
    if os.path.exists(path):
        with np.load(path) as z:
            return {k: z[k] for k in z.files}
    os.makedirs(cache, exist_ok=True)
    _, t = _profile_times(beta, e)
    words = [int(x) for x in child_state(PROFILE_SEED, r, 4)]
    t0 = time.process_time()
    if kind in ("md", "mddeep") or kind.startswith("mdeq"):
        # "mddeep": the column of the Enskog DSMC's half space (its replica 0)
        column = (float(np.sum(_profile_replica("enskog", beta, phi, 0, cache, e)["dh"]))
                  if kind == "mddeep" else None)
        s = md(e, beta, t=t, solid_fraction=phi, width=width, column=column, seed=words,
               equilibrate=int(kind[4:]) if kind.startswith("mdeq") else 2, threads=1)
    else:       # "enskog", or "enskogeqN": started relaxed by N collisions per particle
        eq = int(kind[8:]) if kind.startswith("enskogeq") else 0
        s = expwave.dsmc(e, beta, t=t, seed=words, threads=1, solid_fraction=phi,
                         equilibrate=eq)
    out = {k: np.asarray(getattr(s, k), float) for k in PROFILE_FIELDS}
    out.update(t=np.asarray(t), kinetic=np.asarray(s.kinetic, float),
               momentum=np.asarray(s.momentum, float), particles=s.params["particles"],
               seconds=time.process_time() - t0)
    np.savez(path + ".tmp.npz", **out)
    os.replace(path + ".tmp.npz", path)
    return out


PROFILE_SHELLS = (0.0, 1.0, 0.25, 0.5, 1.0)     # h = 0, 1, then fractions of H(t); the ends
PROFILE_BOOT = 200


def _stack(runs, name):
    return np.stack([np.asarray(x[name], float) for x in runs])


def _profile_means(runs, k, idx=None):
    """Replica means of u, rho, T_tr and T_rot/T_tr (a ratio of means) at
    output k over the replicas idx (all by default)."""
    idx = np.arange(len(runs)) if idx is None else idx
    m = {f: _stack(runs, f)[idx, k].mean(axis=0) for f in ("u", "rho", "T_tr", "T_rot")}
    with np.errstate(invalid="ignore", divide="ignore"):
        m["theta"] = m["T_rot"] / m["T_tr"]
    return m


def _profile_errors(runs, k, boot):
    """Standard errors of the replica means (the bootstrap's for theta)."""
    from expwave._stats import mean_sem
    err = {f: mean_sem(_stack(runs, f)[:, k])[1] for f in ("u", "rho", "T_tr")}
    err["theta"] = np.std([_profile_means(runs, k, b)["theta"] for b in boot], axis=0, ddof=1)
    return err


def _cuts(a_dh, b_dh, hmax):
    """The bins of b up to the first that reaches hmax, and of a up to the
    first that covers them."""
    nb = int(np.searchsorted(np.cumsum(b_dh), hmax)) + 1
    return int(np.searchsorted(np.cumsum(a_dh), np.sum(b_dh[:nb]) + 1e-9)) + 1, nb


def _l1(a_dh, fa, b_dh, fb, hmax):
    """sum |f_a - f_b| dh over b's bins below hmax, f_a remapped
    conservatively onto them (expwave.solver._u_l1_distance)."""
    from expwave.solver import _u_l1_distance
    na, nb = _cuts(a_dh, b_dh, hmax)
    fa, fb = np.nan_to_num(fa[:na]), np.nan_to_num(fb[:nb])
    return _u_l1_distance({"dh": a_dh[:na], "u": fa}, {"dh": b_dh[:nb], "u": fb})


def _model_profiles(c, phi, t, e=0.9):
    """The dense solver at t: its cells (h, dh), u, rho and T_tr = P / (Z rho)
    in a_0^2 (Z from expwave.dense_eos at the local solid fraction phi0 rho;
    P in the dilute rho_0 T_0, T_0 = a_0^2 / gamma)."""
    m = expwave.simulate(c.gamma, c.delta, [t], solid_fraction=phi, e=e)
    rho, P = np.asarray(m.rho[0]), np.asarray(m.P[0])
    z = expwave.dense_eos(phi * rho, 1.0, e, float(c.gamma)).P
    with np.errstate(invalid="ignore", divide="ignore"):
        T = np.where(rho > 0, P / (z * rho), 0.0) / float(c.gamma)
    return {"h": np.asarray(m.h[0]), "dh": np.asarray(m.dh[0]), "u": np.asarray(m.u[0]),
            "rho": rho, "T_tr": T}


def _profile_l1(md_runs, en_runs, model, k, hmax, boot_md, boot_en, fields):
    """L1 distances of MD from the Enskog DSMC and from the model at output
    k (h < hmax) per field: the distance of the means, its bootstrap
    standard error, and the noise floor (the mean L1 of the bootstrap
    deviations alone: what two profiles with equal expectations give)."""
    dm, de = md_runs[0]["dh"], en_runs[0]["dh"]
    a, b = _profile_means(md_runs, k), _profile_means(en_runs, k)
    out = {}
    for f in fields:
        d0 = _l1(de, b[f], dm, a[f], hmax)
        ds, fl, dmod = [], [], []
        for im, ie in zip(boot_md, boot_en):
            am, be = _profile_means(md_runs, k, im)[f], _profile_means(en_runs, k, ie)[f]
            ds.append(_l1(de, be, dm, am, hmax))
            fl.append(_l1(de, be - b[f], dm, am - a[f], hmax))
            if f in model:
                dmod.append(_l1(model["dh"], model[f], dm, am, hmax))
        out[f] = {"enskog": (d0, float(np.std(ds, ddof=1)), float(np.mean(fl)))}
        if f in model:
            out[f]["model"] = (_l1(model["dh"], model[f], dm, a[f], hmax),
                               float(np.std(dmod, ddof=1)))
    return out


def _shell_sums(run, k, edges):
    """Per replica: -sum u dh (momentum), (1/2) sum dh (u^2 - T_tr / n_b)
    (the kinetic energy, its noise bias removed with T_tr for T_xx; n_b the
    bin's particles) and the mass mean of T_tr in the mass shells between
    edges (bins by centre; T_tr NaN in an empty shell)."""
    dh, h = np.asarray(run["dh"]), np.asarray(run["h"])
    nb = dh * float(run["particles"]) / float(np.sum(dh))
    u, T = np.asarray(run["u"][k]), np.nan_to_num(np.asarray(run["T_tr"][k]))
    which = np.searchsorted(edges, h, side="right") - 1
    shells = range(len(edges) - 1)
    mom = np.array([-np.sum((u * dh)[which == j]) for j in shells])
    ke = np.array([0.5 * np.sum((dh * (u * u - T / nb))[which == j]) for j in shells])
    with np.errstate(invalid="ignore"):
        temp = np.array([np.sum((dh * T)[which == j]) / np.sum(dh[which == j]) for j in shells])
    return mom, ke, temp



def _profile_case(beta, phi, replicas, rng):
    """The cached replicas of one case and the bootstrap draws."""
    md_runs = [_profile_replica("md", beta, phi, r) for r in range(replicas)]
    en_runs = [_profile_replica("enskog", beta, phi, r) for r in range(replicas)]
    boot_md = [rng.integers(0, replicas, replicas) for _ in range(PROFILE_BOOT)]
    boot_en = [rng.integers(0, replicas, replicas) for _ in range(PROFILE_BOOT)]
    c, t = _profile_times(beta)
    return md_runs, en_runs, boot_md, boot_en, c, t


def _diag_lines(beta, phi, md_runs, en_runs, label=None):
    """Rows of KE, M and h_m at tau = 2, 5, 10: MD, Enskog DSMC, ratio and z."""
    from expwave._stats import mean_sem
    from expwave.md import _h_m
    out, st = [], {}
    for name, runs in (("md", md_runs), ("en", en_runs)):
        smp = {"kinetic": _stack(runs, "kinetic"), "momentum": _stack(runs, "momentum")}
        st[name] = {"KE": mean_sem(smp["kinetic"]), "M": mean_sem(smp["momentum"]),
                    "h_m": _h_m(smp)}
    for k, tau in enumerate(PROFILE_TAUS):
        cells = []
        for q in ("KE", "M", "h_m"):
            (a, ea), (b, eb) = [(st[n][q][0][k], st[n][q][1][k]) for n in ("md", "en")]
            cells.append(f"{a:.4g} +- {ea:.2g} | {b:.4g} +- {eb:.2g} | {a / b - 1:+.2%} "
                         f"({_z(a, ea, b, eb):+.1f})")
        out.append(f"| {label or f'{beta:g}'} | {phi:g} | {tau:g} | " + " | ".join(cells)
                   + " |")
    return out


def _shell_lines(beta, phi, md_runs, en_runs, t, label=None):
    """Rows of the momentum, KE and T_tr by mass shell at tau = 10, MD
    against the Enskog DSMC, with z; the inner edges are multiples of the
    MD's bin (0.25, four DSMC bins of 0.0625, so that both sum the same
    mass), the last shells end at the shorter and at the longer column."""
    from expwave._stats import mean_sem
    from expwave.dsmc import _head
    c, _ = _profile_times(beta)
    H = float(_head(t[-1], float(c.delta)))
    ends = sorted(float(np.sum(r[0]["dh"])) for r in (md_runs, en_runs))
    step = float(md_runs[0]["dh"][0])              # edges on the MD's bin edges
    inner = [step * round(x * H / step) for x in PROFILE_SHELLS[2:]]
    edges = np.unique(list(PROFILE_SHELLS[:2]) + inner + [ends[0] + 1e-9, ends[1] + 1.0])
    sums = {n: [_shell_sums(r, len(t) - 1, edges) for r in runs]
            for n, runs in (("md", md_runs), ("en", en_runs))}
    out = []
    for j in range(len(edges) - 2 + (ends[1] - ends[0] > 0.5)):
        cells = []
        for q in (0, 1, 2):
            a, ea = mean_sem(np.array([x[q][j] for x in sums["md"]]))
            b, eb = mean_sem(np.array([x[q][j] for x in sums["en"]]))
            cells.append(f"{a:.4f} +- {ea:.4f} | {b:.4f} +- {eb:.4f} | {a - b:+.4f} "
                         f"({_z(a, ea, b, eb):+.1f})")
        hi = "end" if j == len(edges) - 2 else f"{edges[j + 1]:.2f}"
        out.append(f"| {label or f'{beta:g}'} | {phi:g} | {edges[j]:.2f}-{hi} | "
                   + " | ".join(cells) + " |")
    return out


def _profiles_markdown(replicas, dense_replicas, cpu, diag, shells, l1):
    """The lines of benchmarks/results/md_profiles.md around the rows."""
    lines = [f"# Molecular dynamics against the Enskog DSMC: diagnostics and profiles "
             f"(bench_md.py --profiles {replicas} {dense_replicas})", "",
             f"e = 0.9, smooth (beta = -1) and rough (beta = 0.5, kappa = 0.4); MD width 10 "
             f"sigma, 2 equilibrating collisions per sphere; the Enskog DSMC "
             f"(`dsmc(..., solid_fraction=phi0)`) at its defaults; {replicas} replicas of each "
             f"({dense_replicas} for smooth spheres at phi0 = 0.3), replica r seeded with child r "
             f"of SeedSequence({PROFILE_SEED}). Errors are standard errors over replicas; z is "
             "the difference in combined errors; the first column gives beta and (MD + Enskog "
             "DSMC replicas).", "",
             "| beta | phi0 | MD CPU s | Enskog DSMC CPU s | MD spheres | DSMC particles |",
             "|---|---|---|---|---|---|"]
    lines += [f"| {b:g} | {p:g} | {v[0]:.0f} | {v[1]:.0f} | {v[2]} | {v[3]} |"
              for (b, p), v in cpu.items()]
    lines += ["", "## KE, M and h_m (MD, Enskog DSMC, MD/Enskog - 1 (z))", "",
              "| beta | phi0 | tau | KE MD | KE Enskog | KE | M MD | M Enskog | M "
              "| h_m MD | h_m Enskog | h_m |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += diag
    lines += ["", "## Momentum -sum u dh, KE (1/2) sum dh (u^2 - T_tr/n_b) and the mass mean "
              "of T_tr by mass shell at tau = 10 (h from the vacuum side; H = H(t) the dilute "
              "wave's head, (12); the last shells end at the MD's and the DSMC's columns)", "",
              "| beta | phi0 | shell h | M MD | M Enskog | MD - Enskog (z) | KE MD "
              "| KE Enskog | MD - Enskog (z) | T_tr MD | T_tr Enskog | MD - Enskog (z) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    lines += shells
    lines += ["", "## L1 distances of the profiles at tau = 10, sum |f_MD - f| dh over the "
              "MD's bins with h < h_max = 1.2 H (the other profile remapped conservatively "
              "onto them); error: bootstrap over replicas (200 draws); noise: the mean L1 "
              "of the bootstrap deviations alone (two profiles with equal expectations)", "",
              "| beta | phi0 | field | h_max | L1 MD-Enskog DSMC | noise | L1 MD-dense model |",
              "|---|---|---|---|---|---|---|"]
    lines += l1
    return lines


def profiles(replicas=16, dense_replicas=12, extra_md=64, deep_md=24, eq_md=(10, 30),
             phis=(0.1, 0.3), betas=(-1.0, 0.5),
             out="benchmarks/results/md_profiles.md", ship_to=None):
    """MD against the Enskog DSMC (equal replicas) and the dense solver:
    the diagnostics at tau = 2, 5, 10, the momentum and KE by mass shell
    and the L1 distances of the profiles at tau = 10; writes out (and, with
    ship_to, the profiles and distances as the .npz the report draws)."""
    from expwave.dsmc import _head
    rng = np.random.default_rng(PROFILE_SEED)
    diag, shells, l1, cpu, ship = [], [], [], {}, {}
    for beta in betas:
        for phi in phis:
            n = dense_replicas if (beta, phi) == (-1.0, 0.3) else replicas
            md_runs, en_runs, bm, be, c, t = _profile_case(beta, phi, n, rng)
            cpu[(beta, phi)] = (sum(float(x["seconds"]) for x in md_runs),
                                sum(float(x["seconds"]) for x in en_runs),
                                int(md_runs[0]["particles"]), int(en_runs[0]["particles"]))
            diag += _diag_lines(beta, phi, md_runs, en_runs, f"{beta:g} ({n} + {n})")
            if (beta, phi) == (-1.0, 0.3) and extra_md:
                more = [_profile_replica("md", beta, phi, r) for r in range(extra_md)]
                diag += _diag_lines(beta, phi, more, en_runs, f"{beta:g} ({extra_md} + {n})")
            shells += _shell_lines(beta, phi, md_runs, en_runs, t, f"{beta:g} ({n} + {n})")
            if (beta, phi) == (-1.0, 0.3) and eq_md:
                for eq, kind in [(2, "md")] + [(q, f"mdeq{q}") for q in eq_md]:
                    runs = [_profile_replica(kind, beta, phi, r) for r in range(32)]
                    diag += _diag_lines(beta, phi, runs, en_runs, f"{beta:g} (32 + {n}, {eq} eq.)")
            if (beta, phi) == (-1.0, 0.3) and deep_md:
                deep = [_profile_replica("mddeep", beta, phi, r) for r in range(deep_md)]
                lab = f"{beta:g} ({deep_md} deep + {n})"
                diag += _diag_lines(beta, phi, deep, en_runs, lab)
                shells += _shell_lines(beta, phi, deep, en_runs, t, lab)
            hmax = 1.2 * float(_head(t[-1], float(c.delta)))
            fields = ("u", "rho", "T_tr") + (("theta",) if beta > -1 else ())
            model = _model_profiles(c, phi, t[-1])
            if beta > -1:
                model.pop("T_tr")            # the model's T is the closure's total one
            res = _profile_l1(md_runs, en_runs, model, -1, hmax, bm, be, fields)
            ship.update(_ship_arrays(beta, phi, md_runs, en_runs, model, hmax, bm, be, res))
            for f in fields:
                d, ed, fl = res[f]["enskog"]
                mod = res[f].get("model")
                mcell = f"{mod[0]:.4f} +- {mod[1]:.4f}" if mod else "-"
                l1.append(f"| {beta:g} | {phi:g} | {f} | {hmax:.2f} | {d:.4f} +- {ed:.4f} "
                          f"| {fl:.4f} | {mcell} |")
    lines = _profiles_markdown(replicas, dense_replicas, cpu, diag, shells, l1)
    text = "\n".join(lines) + "\n"
    print(text)
    with open(out, "w") as fh:
        fh.write(text)
    if ship_to is not None:
        import json
        meta = {"format": "expwave.md_profiles/1", "replicas": replicas, "tau": PROFILE_TAUS[-1],
                "source": f"benchmarks/bench_md.py --profiles {replicas} {dense_replicas} "
                          "--ship: e = 0.9, smooth and beta = 0.5; MD (width 10 sigma) and the "
                          f"Enskog DSMC (its defaults), {replicas} replicas each "
                          f"({dense_replicas} smooth at phi0 = 0.3), and the dense solver; "
                          "benchmarks/results/md_profiles.md"}
        np.savez_compressed(ship_to, meta=json.dumps(meta), **ship)
        print(ship_to)


def _ship_arrays(beta, phi, md_runs, en_runs, model, hmax, boot_md, boot_en, res):
    """The arrays of one case for the shipped .npz (the bins of the L1
    distances, up to hmax; float32):
    profiles of MD and the Enskog DSMC at tau = 10 with their errors, the
    model's, and the L1 distances (value, error, noise floor)."""
    key = f"{'smooth' if beta == -1 else 'rough'}_{phi:g}"
    out = {f"{key}_hmax": np.float64(hmax)}
    cut = dict(zip(("enskog", "md"), _cuts(en_runs[0]["dh"], md_runs[0]["dh"], hmax)))
    for name, runs, boot in (("md", md_runs, boot_md), ("enskog", en_runs, boot_en)):
        keep = slice(0, cut[name])
        m, e = _profile_means(runs, -1), _profile_errors(runs, -1, boot)
        for f in ("h", "dh"):
            out[f"{key}_{name}_{f}"] = np.asarray(runs[0][f])[keep].astype(np.float32)
        for f in ("u", "rho", "T_tr", "theta"):
            if f == "theta" and beta == -1:
                continue
            out[f"{key}_{name}_{f}"] = m[f][keep].astype(np.float32)
            out[f"{key}_{name}_{f}_err"] = e[f][keep].astype(np.float32)
    keep = slice(0, _cuts(model["dh"], md_runs[0]["dh"], hmax)[0])
    for f in ("h", "dh", "u", "rho", "T_tr"):
        if f in model:
            out[f"{key}_model_{f}"] = np.asarray(model[f])[keep].astype(np.float32)
    for f, v in res.items():
        out[f"{key}_l1_{f}_enskog"] = np.array(v["enskog"])
        if "model" in v:
            out[f"{key}_l1_{f}_model"] = np.array(v["model"])
    return out


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--driver":
        drivers(sys.argv[2:])
    elif len(sys.argv) > 1 and sys.argv[1] == "--answer":
        _rest = [a for a in sys.argv[2:] if not a.startswith("--")]
        _phis = [a[7:] for a in sys.argv[2:] if a.startswith("--phis=")]
        answer(int(_rest[0]) if _rest else 8,
               float(_rest[1]) if len(_rest) > 1 else -1.0,
               enskog_replicas=int(_rest[2]) if len(_rest) > 2 else 4,
               **({"phis": tuple(float(x) for x in _phis[0].split(","))} if _phis else {}))
    elif len(sys.argv) > 6 and sys.argv[1:3] == ["--profiles", "run"]:
        for _r in range(int(sys.argv[6]), int(sys.argv[7])):
            _o = _profile_replica(sys.argv[3], float(sys.argv[4]), float(sys.argv[5]), _r)
            print(sys.argv[3:6], _r, f"{float(_o['seconds']):.1f} s", flush=True)
    elif len(sys.argv) > 1 and sys.argv[1] == "--profiles":
        _rest = [a for a in sys.argv[2:] if not a.startswith("--")]
        profiles(int(_rest[0]) if _rest else 16, int(_rest[1]) if len(_rest) > 1 else 12,
                 ship_to="expwave/data/md_profiles.npz" if "--ship" in sys.argv else None)
    elif len(sys.argv) > 1 and sys.argv[1] == "--correlations":
        correlations(int(sys.argv[2]) if len(sys.argv) > 2 else 3)
    elif len(sys.argv) > 3 and sys.argv[1] == "--speed":
        rest = [a for a in sys.argv[4:] if not a.startswith("--")]
        only = [a[7:] for a in sys.argv[4:] if a.startswith("--only=")]
        speed(sys.argv[2], sys.argv[3], int(rest[0]) if rest else 3,
              "--million" in sys.argv[4:], only[0] if only else None)
    elif len(sys.argv) > 1 and sys.argv[1] == "--column":
        column(int(sys.argv[2]) if len(sys.argv) > 2 else 3)
    else:
        main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
