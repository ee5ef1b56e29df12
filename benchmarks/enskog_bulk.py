"""The Enskog DSMC's bulk against Enskog's Haff law (docs/dsmc.md, "The
Enskog expansion", "The bulk against Haff's law").

In the column at phi0 = 0.3, e = 0.9 smooth, the bulk that the dense wave
has not reached was 3.4 % hotter than T_0/(1 + g_0 delta t)^2 at tau = 10
(docs/md.md, "The bulk is 7 % hotter").  This script separates the three
candidates:

``--box [replicas]``: the homogeneous Enskog box (``dsmc_homogeneous``,
``solid_fraction`` = 0.1, 0.2, 0.3) to the time of the column's tau = 10,
against Enskog's Haff law with the a_2 correction (a_2 measured, and the
first-Sonine value), with the particle number and the step varied.

``--column [replicas [case ...]]``: the column (``dsmc(..., solid_fraction=0.3)``)
with outputs at 21 values of tau; per output the bulk's (the region
``md_gap._bulk_edges``) specific volume, mean velocity and mass mean of
T_tr, and the bulk's T against two laws: Haff's at density 1, and Haff's
integrated along the bulk's own measured volume history, with the
adiabatic work of the Enskog gas (dT/dt = -(2/3) Z T dln V/dt - cooling,
Z = 1 + 2 (1 + e) phi g_0 at the bulk's phi).  Cases: "default", "cells"
(cell_particles 20), "dt" (dt_factor 0.05), "dense" (twice the
particles per unit of h), "deep" (a column 40 units of h deeper),
"free" (a free layer of twice the column, vacuum on both sides: no wall),
"relaxed" (the relaxed start, equilibrate=10: the contact layers built
before t = 0).

``--regions [replicas]``: the default column cut into fixed ranges of h
up to the wall, each against both laws at tau = 5 and 10.

``--elastic [replicas]``: the same column at e = 1 (case "elastic"),
output after as many collisions per particle as the default at each tau;
the specific volume of ranges of h next to the wall in both.

Runs are cached, one .npz per replica, in $EXPWAVE_ENSKOG_BULK (default
/tmp/expwave_enskog_bulk).  Usage:

    PYTHONPATH=. nice python benchmarks/enskog_bulk.py --box 4
    PYTHONPATH=. nice python benchmarks/enskog_bulk.py --column 4 default deep free
    PYTHONPATH=. nice python benchmarks/enskog_bulk.py --regions 16
    PYTHONPATH=. nice python benchmarks/enskog_bulk.py --elastic 4

benchmarks/results/enskog_bulk.md collects the tables.
"""
import math
import os
import sys
import time

import numpy as np

import expwave
from expwave.dsmc import DEFAULT_DENSITY, _column, _dense_speed, a2_sonine

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from md_gap import _bulk_edges  # noqa: E402

E, PHI0 = 0.9, 0.3
TAUS = (2.0, 5.0, 10.0)
COLUMN_TAUS = np.r_[1.1, 1.25, 1.5, 1.75, np.arange(2.0, 10.01, 0.5)]
CACHE = os.environ.get("EXPWAVE_ENSKOG_BULK", "/tmp/expwave_enskog_bulk")
SEED = 34


def _sem(x):
    x = np.asarray(x, float)
    return float(np.std(x, ddof=1) / math.sqrt(len(x))) if len(x) > 1 else math.nan


def _fmt(x, d=4):
    return f"{np.mean(x):.{d}f} +- {_sem(x):.{d}f}"


def _times(taus):
    """t in the units of (7) of the column's tau = 1 + delta t."""
    c = expwave.coefficients(E)
    return (np.asarray(taus, float) - 1.0) / float(c.delta)


def _haff(phi, t, a2):
    """T/T_0 of Enskog's homogeneous cooling at density 1 with the a_2
    correction: sqrt(T_0/T) = 1 + g_0 delta (1 + 3 a_2/16) t."""
    c = expwave.coefficients(E)
    return 1.0 / (1.0 + float(expwave.g0(phi)) * float(c.delta) * (1.0 + 3.0 * a2 / 16.0)
                  * np.asarray(t, float)) ** 2


# ------------------------------------------------------------------ the box
BOX_RUNS = ((20000, None), (100000, None), (20000, 0.05), (100000, 0.05))


def box(replicas=4):
    """T/T_Haff at the column's tau = 2, 5, 10 in the Enskog box."""
    tt = _times(TAUS)
    t = np.unique(np.r_[np.linspace(0.0, tt[-1], 41), tt])
    idx = [int(np.argmin(np.abs(t - x))) for x in tt]
    lines = ["| phi | g_0 | particles | dt_factor | a_2 (t > 5) | T/T_Haff(a_2 measured), "
             "tau = 2, 5, 10 | T/T_Haff(first Sonine), tau = 10 | T/T_Haff(a_2 = 0), "
             "tau = 10 | CPU s |", "|---" * 9 + "|"]
    for phi in (0.1, 0.2, 0.3):
        for n, dtf in BOX_RUNS:
            t0 = time.process_time()
            r = expwave.dsmc_homogeneous(E, t=t, particles=n, solid_fraction=phi,
                                         replicas=replicas, seed=SEED, dt_factor=dtf,
                                         threads=1)
            cpu = time.process_time() - t0
            T = np.asarray(r.samples["T_tr"]) * float(r.params["gamma"])
            a2 = float(np.mean(np.asarray(r.a2)[t > 5]))
            meas = [_fmt(T[:, i] / _haff(phi, t[i], a2)) for i in idx]
            son = _fmt(T[:, idx[-1]] / _haff(phi, t[idx[-1]], a2_sonine(E)))
            dil = _fmt(T[:, idx[-1]] / _haff(phi, t[idx[-1]], 0.0))
            lines.append(f"| {phi:g} | {float(expwave.g0(phi)):.4f} | {n} | "
                         f"{r.params['dt_factor']:g} | {a2:.4f} | {', '.join(meas)} | {son} "
                         f"| {dil} | {cpu:.1f} |")
            print(lines[-1], flush=True)
    return lines


# --------------------------------------------------------------- the column
CASES = {
    "default": {},
    "cells": {"cell_particles": 20},
    "dt": {"dt_factor": 0.05},
    "dense": {"density": 2},
    "deep": {"deeper": 40.0},
    "free": {"free": True},
    "elastic": {"e": 1.0},
    "relaxed": {"equilibrate": 10},
}


def _same_collisions(t):
    """The times of an elastic run with as many collisions per particle
    as the inelastic one at t: int sqrt(T/T_0) dt = ln(1 + g_0 delta t)/(g_0 delta)."""
    a = float(expwave.g0(PHI0)) * float(expwave.coefficients(E).delta)
    return np.log1p(a * np.asarray(t, float)) / a


def _column_run(case, r):
    """Replica r of a column case (child r of SeedSequence(SEED)), the
    profiles at COLUMN_TAUS, cached."""
    from expwave._seeds import child_state
    path = os.path.join(CACHE, f"{case}_r{r}.npz")
    if os.path.exists(path):
        with np.load(path) as z:
            return {k: z[k] for k in z.files}
    os.makedirs(CACHE, exist_ok=True)
    opt = dict(CASES[case])
    t = _times(COLUMN_TAUS)
    c = expwave.coefficients(E)
    col = _column(t, c, None, "wall", None, _dense_speed(PHI0, c))   # the default, 64.4
    e = opt.pop("e", E)
    if e != E:
        t = _same_collisions(t)
    kw = dict(seed=[int(x) for x in child_state(SEED, r, 4)], threads=1,
              solid_fraction=PHI0)
    density = DEFAULT_DENSITY * opt.pop("density", 1)
    if opt.pop("free", False):
        kw.update(layer=2.0 * col, bottom="vacuum")
        mass = 2.0 * col
    else:
        mass = col + opt.pop("deeper", 0.0)
        kw.update(column=mass)
    kw.update(opt)
    t0 = time.process_time()
    n = int(round(density * mass))
    s = expwave.dsmc(e, t=t, particles=n, **kw)
    out = {k: np.asarray(getattr(s, k), float) for k in ("h", "dh", "rho", "u", "T_tr")}
    out.update(t=t, mass=mass, particles=n, seconds=time.process_time() - t0)
    np.savez(path + ".tmp.npz", **out)
    os.replace(path + ".tmp.npz", path)
    return out



def _edges(case, run, t):
    """The bulk at t: the region of md_gap._bulk_edges from the vacuum's
    side to 2 short of the wall; in the free layer the same distance from
    both vacuum edges."""
    lo, hi = _bulk_edges(E, PHI0, t, float(run["mass"]))
    return (lo, float(run["mass"]) - lo) if case == "free" else (lo, hi)


def _bulk(case, run, k, region=None):
    """Over the bulk at output k (or over ``region`` = (lo, hi) in h): its
    specific volume (the bins' lengths over their mass: 1 at rest and
    density 1; a bin of n_b particles has rho = (n_b - 1) w / L_b,
    docs/dsmc.md, The estimators), mass mean u and mass mean T_tr."""
    h, dh = run["h"], run["dh"]
    lo, hi = region or _edges(case, run, float(run["t"][k]))
    sel = (h > lo) & (h < hi)
    w = dh[sel]
    nb = w * float(run["particles"]) / float(run["mass"])
    return (float(np.sum(w * (nb - 1.0) / nb / run["rho"][k][sel]) / np.sum(w)),
            float(np.sum(w * run["u"][k][sel]) / np.sum(w)),
            float(np.sum(w * run["T_tr"][k][sel]) / np.sum(w)))


def _z_factor(phi):
    """Enskog's compressibility of smooth spheres, 1 + 2 (1 + e) phi g_0."""
    return 1.0 + 2.0 * (1.0 + E) * phi * float(expwave.g0(phi))


def _haff_volume(t, V, a2, sub=200):
    """T/T_0 of a uniform Enskog parcel whose specific volume follows V(t)
    (piecewise linear through (0, 1) and the outputs): the adiabatic work
    and the cooling at its own density rho = 1/V,
    dT/dt = -(2/3) Z T dln V/dt - 2 delta (1 + 3 a_2/16) rho g_0(phi0 rho) T^(3/2),
    T in units of T_0 (RK4, ``sub`` steps an interval)."""
    c = expwave.coefficients(E)
    d = float(c.delta) * (1.0 + 3.0 * a2 / 16.0)
    tk, vk = np.r_[0.0, t], np.r_[1.0, V]

    def rhs(x, T, i):
        v = vk[i] + (vk[i + 1] - vk[i]) * (x - tk[i]) / (tk[i + 1] - tk[i])
        dlnv = (vk[i + 1] - vk[i]) / (tk[i + 1] - tk[i]) / v
        phi = PHI0 / v
        return (-(2.0 / 3.0) * _z_factor(phi) * T * dlnv
                - 2.0 * d * (1.0 / v) * float(expwave.g0(phi)) * T ** 1.5)

    out, T = [], 1.0
    for i in range(len(t)):
        hstep = (tk[i + 1] - tk[i]) / sub
        for j in range(sub):
            x = tk[i] + j * hstep
            k1 = rhs(x, T, i)
            k2 = rhs(x + 0.5 * hstep, T + 0.5 * hstep * k1, i)
            k3 = rhs(x + 0.5 * hstep, T + 0.5 * hstep * k2, i)
            k4 = rhs(x + hstep, T + hstep * k3, i)
            T += hstep * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
        out.append(T)
    return np.array(out)


def column_case(case, replicas):
    """Per output tau: the bulk's V, u, T over Haff's law at density 1 and
    over Haff's law along the bulk's own mean V(t) (a_2 first Sonine)."""
    runs = [_column_run(case, r) for r in range(replicas)]
    t = runs[0]["t"]
    m = np.array([[_bulk(case, x, k) for k in range(len(t))] for x in runs])
    T0 = 1.0 / float(expwave.coefficients(E).gamma)
    a2 = a2_sonine(E)
    own = _haff_volume(t, np.mean(m[:, :, 0], axis=0), a2)
    rows = []
    for k, tau in enumerate(COLUMN_TAUS):
        T = m[:, k, 2] / T0
        rows.append((tau, m[:, k, 0], m[:, k, 1], T / _haff(PHI0, t[k], a2), T / own[k],
                     _edges(case, runs[0], t[k])))
    cpu = sum(float(x["seconds"]) for x in runs)
    return rows, cpu, float(runs[0]["mass"])


def column(replicas=4, cases=("default",)):
    lines = ["| case | mass | tau | bulk h | V (specific volume) | u | T/T_Haff (rho = 1) "
             "| T/T_Haff (own V(t)) |", "|---" * 8 + "|"]
    for case in cases:
        rows, cpu, mass = column_case(case, replicas)
        for tau, V, u, r1, r2, (lo, hi) in rows:
            if tau in (1.5, 2.0, 3.0, 5.0, 7.5, 10.0):
                lines.append(f"| {case} | {mass:.1f} | {tau:g} | {lo:.1f}-{hi:.1f} | {_fmt(V)} "
                             f"| {_fmt(u)} | {_fmt(r1)} | {_fmt(r2)} |")
        print("\n".join(lines[-6:]), f"\n({case}: {replicas} replicas, {cpu:.0f} s of CPU)",
              flush=True)
    return lines


REGIONS = ((34.0, 44.0), (44.0, 54.0), (54.0, 62.4), (62.4, 63.4), (63.4, 64.4))


def regions(replicas=16, case="default"):
    """The default column's bulk at tau = 10 cut into fixed mass ranges up
    to the wall: each range's V, T over Haff's at density 1 and along its
    own V(t), at tau = 5 and 10."""
    runs = [_column_run(case, r) for r in range(replicas)]
    t = runs[0]["t"]
    T0 = 1.0 / float(expwave.coefficients(E).gamma)
    a2 = a2_sonine(E)
    lines = ["| h | tau | V | T/T_Haff (rho = 1) | T/T_Haff (own V(t)) |", "|---" * 5 + "|"]
    for reg in REGIONS:
        m = np.array([[_bulk(case, x, k, reg) for k in range(len(t))] for x in runs])
        own = _haff_volume(t, np.mean(m[:, :, 0], axis=0), a2)
        for tau in (5.0, 10.0):
            k = int(np.argmin(np.abs(COLUMN_TAUS - tau)))
            T = m[:, k, 2] / T0
            lines.append(f"| {reg[0]:g}-{reg[1]:g} | {tau:g} | {_fmt(m[:, k, 0])} "
                         f"| {_fmt(T / _haff(PHI0, t[k], a2))} | {_fmt(T / own[k])} |")
    return lines


def elastic(replicas=4):
    """The wall's contact layer with and without cooling: V of fixed ranges
    of h near the wall in the default column at e = 0.9 (tau) and at e = 1
    after as many collisions per particle."""
    runs = {c: [_column_run(c, r) for r in range(replicas)] for c in ("default", "elastic")}
    lines = ["| tau (e = 0.9) | t at e = 1 | h | V, e = 0.9 | V, e = 1 |", "|---" * 5 + "|"]
    for tau in (1.1, 2.0, 5.0, 10.0):
        k = int(np.argmin(np.abs(COLUMN_TAUS - tau)))
        for reg in ((44.0, 54.0), (54.0, 62.4), (63.4, 64.4)):
            v = {c: [_bulk(c, x, k, reg)[0] for x in runs[c]] for c in runs}
            lines.append(f"| {tau:g} | {float(runs['elastic'][0]['t'][k]):.3f} | "
                         f"{reg[0]:g}-{reg[1]:g} | {_fmt(v['default'])} | {_fmt(v['elastic'])} |")
    return lines


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--box":
        print("\n".join(box(int(sys.argv[2]) if len(sys.argv) > 2 else 4)))
    elif len(sys.argv) > 1 and sys.argv[1] == "--column":
        reps = int(sys.argv[2]) if len(sys.argv) > 2 else 4
        print("\n".join(column(reps, tuple(sys.argv[3:]) or ("default",))))
    elif len(sys.argv) > 1 and sys.argv[1] == "--regions":
        print("\n".join(regions(int(sys.argv[2]) if len(sys.argv) > 2 else 16)))
    elif len(sys.argv) > 1 and sys.argv[1] == "--elastic":
        print("\n".join(elastic(int(sys.argv[2]) if len(sys.argv) > 2 else 4)))
    else:
        print(__doc__)
