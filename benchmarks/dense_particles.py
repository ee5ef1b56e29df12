"""The Enskog particle simulation of the expansion against the dense model:
the answer table of docs/dsmc.md, "The Enskog expansion".

For e = 0.9 smooth and (e, beta, kappa) = (0.9, 0.5, 0.4) rough, at
phi0 = 0, 0.05, 0.1, 0.2, 0.3, 0.4: the kinetic energy KE, the escaped momentum
M and h_m = M^2/(2 KE) at tau = 1 + delta t = 10 (and the KE at tau = 2
and 5), from ``expwave.dsmc(..., solid_fraction=phi0)`` (the default
half space and resolution, ``replicas`` replicas, standard errors over
them; h_m's by the delta method) beside the dense continuum model
``expwave.simulate(gamma, delta, t, solid_fraction=phi0, e=0.9)`` (the
solver's defaults) and the dilute values (phi0 = 0) of both, with the CPU
seconds of each particle run (time.process_time: the replicas run on the
calling thread with threads=1).  Prints Markdown and writes it to
``benchmarks/results/dense_particles.md``.

Not a test: ``PYTHONPATH=. nice python benchmarks/dense_particles.py
[--replicas R] [--tau TAU] [--phis 0,0.05,...] [--out NAME.md]``; with
``--gravity`` the layer of 10 monolayers on a floor (g = 1) at phi0 = 0,
0.1, 0.2 instead (``benchmarks/results/dense_gravity.md``).

A later time: run with ``--tau 30 --rows ROWS.json`` (the tables of that
run are written to ``--out``), then ``--tau 30 --merge ROWS.json,...
--later`` puts the section "At a later time: tau = 30" at the end of the
stored result file (replacing an earlier one): KE, M and h_m at tau = 30
beside the stored tau = 10 table and the dense model's terminal values
(``expwave.terminal(gamma, delta, solid_fraction=phi0, e=0.9)``), with the
ratios to the dilute rows.  The rows given to ``--merge`` must hold each
closure's phi0 = 0 row (any order).
"""
from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import expwave  # noqa: E402
from expwave.md import _h_m  # noqa: E402

CLOSURES = ((0.9, -1.0, 0.4), (0.9, 0.5, 0.4))
PHIS = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4)
SEED = 2024


def one(e, beta, kappa, phi, tau, replicas):
    """Particles and model at tau = (2, 5, tau): a dict of the table's numbers."""
    c = expwave.coefficients(e, beta, kappa)
    taus = sorted({2.0, 5.0, float(tau)})
    t = [(x - 1.0) / float(c.delta) for x in taus]
    t0 = time.process_time()
    s = expwave.dsmc(e, beta, kappa, t=t, seed=SEED + int(1000 * phi), replicas=replicas,
                     threads=1, solid_fraction=phi or None)
    cpu = time.process_time() - t0
    m = expwave.simulate(c.gamma, c.delta, t, solid_fraction=phi or None,
                         e=e if phi else None)
    h, he = _h_m(s.samples)
    return dict(e=e, beta=beta, phi=phi, taus=taus, g0=float(expwave.g0(phi)),
                KE=s.kinetic, KE_err=s.errors["kinetic"], M=s.momentum,
                M_err=s.errors["momentum"], h=h, h_err=he, KE_m=m.kinetic,
                M_m=m.escaped_momentum, h_m=m.escaped_mass, cpu=cpu,
                particles=s.params["particles"], column=s.params["column"])


def _pm(x, err, digits=3):
    return f"{x:.{digits}f} +- {err:.{digits}f}"


def table(rows, tau):
    """The answer table at tau, with the ratios to the dilute values."""
    out = [f"| e, beta | phi0 | g_0 | KE particles | KE model | particles/model - 1 "
           f"| M particles | M model | h_m particles | h_m model "
           f"| KE/KE(0) particles | KE/KE(0) model | CPU s |",
           "|---|---:|---:|---|---:|---|---|---:|---|---:|---:|---:|---:|"]
    dil = {}
    for r in rows:
        k = r["taus"].index(tau)
        key = (r["e"], r["beta"])
        if r["phi"] == 0.0:
            dil[key] = (r["KE"][k], r["KE_m"][k])
        out.append(_row_line(r, k, *dil[key]))
    return "\n".join(out)


def _row_line(r, k, kp, km):
    """The answer table's line of row r at its k-th time, (kp, km) the
    dilute KE of the particles and the model."""
    dev = r["KE"][k] / r["KE_m"][k] - 1.0
    return (f"| {r['e']:g}, {r['beta']:g} | {r['phi']:g} | {r['g0']:.3f} "
            f"| {_pm(r['KE'][k], r['KE_err'][k])} | {r['KE_m'][k]:.3f} "
            f"| {100 * dev:+.1f} % +- {100 * r['KE_err'][k] / r['KE_m'][k]:.1f} % "
            f"| {_pm(r['M'][k], r['M_err'][k])} | {r['M_m'][k]:.3f} "
            f"| {_pm(r['h'][k], r['h_err'][k], 2)} | {r['h_m'][k]:.2f} "
            f"| {r['KE'][k] / kp:.3f} | {r['KE_m'][k] / km:.3f} | {r['cpu']:.0f} |")


def _ke_line(r):
    cells = [f"{r['KE'][k] / r['KE_m'][k]:.3f} +- {r['KE_err'][k] / r['KE_m'][k]:.3f}"
             for k in range(len(r["taus"]))]
    return f"| {r['e']:g}, {r['beta']:g} | {r['phi']:g} | " + " | ".join(cells) + " |"


def insert(text, rows, tau):
    """The stored result text with the lines of `rows` (new phi0 of a
    closure whose dilute row the text has) put in both tables: after the
    closure's last line, or in place of a line of the same closure and
    phi0."""
    lines = text.splitlines()
    for r in rows:
        key = f"{r['e']:g}, {r['beta']:g}"
        cells = [[x.strip() for x in ln.strip().strip("|").split("|")] for ln in lines]
        dil = next(c for c in cells if len(c) == 13 and c[0] == key and c[1] == "0")
        kp, km = float(dil[3].split("+-")[0]), float(dil[4])
        for ncol, new in ((13, _row_line(r, r["taus"].index(tau), kp, km)), (5, _ke_line(r))):
            idx = [i for i, c in enumerate(cells) if len(c) == ncol and c[0] == key]
            same = [i for i in idx if cells[i][1] == f"{r['phi']:g}"]
            if same:
                lines[same[0]] = new
            else:
                lines.insert(idx[-1] + 1, new)
                cells.insert(idx[-1] + 1, [])
    return "\n".join(lines) + "\n"


def ke_table(rows):
    """KE(tau) of the particles over the model at tau = 2, 5, 10."""
    taus = rows[0]["taus"]
    out = ["| e, beta | phi0 | " + " | ".join(f"KE particles/model at tau = {x:g}"
                                               for x in taus) + " |",
           "|---|---:|" + "---|" * len(taus)]
    out += [_ke_line(r) for r in rows]
    return "\n".join(out)


LATER = "## At a later time"
QUANTITIES = (("KE", "KE_m", "E_inf", 3), ("M", "M_m", "M_inf", 6), ("h", "h_m", "h_m", 8))


def stored_rows(text):
    """The tau = 10 answer table of the stored result text: per (closure,
    phi0), the particles' and the model's KE, M and h_m, each particle
    value as (value, error)."""
    out = {}
    for ln in text.split(LATER)[0].splitlines():
        c = [x.strip() for x in ln.strip().strip("|").split("|")]
        if len(c) != 13 or not c[1].replace(".", "").isdigit():
            continue
        pm = [tuple(float(v) for v in c[k].split("+-")) for k in (3, 6, 8)]
        out[(c[0], c[1])] = dict(KE=pm[0], M=pm[1], h=pm[2], KE_m=float(c[4]),
                                 M_m=float(c[7]), h_m=float(c[9]))
    return out


def terminals(rows):
    """The dense model's terminal values per row (expwave.terminal at the
    row's gamma, delta, solid fraction and e), as a dict of (E_inf, M_inf, h_m)."""
    out = {}
    for r in rows:
        c = expwave.coefficients(r["e"], r["beta"], 0.4)
        tt = expwave.terminal(c.gamma, c.delta, solid_fraction=r["phi"] or None,
                              e=r["e"] if r["phi"] else None)
        out[(r["e"], r["beta"], r["phi"])] = dict(E_inf=float(tt.E_inf),
                                                  M_inf=float(tt.M_inf), h_m=float(tt.h_m))
    return out


def _ratio(x, dx, y, dy):
    """x/y and its standard error (x, y independent)."""
    q = x / y
    return q, abs(q) * float(np.hypot(dx / x, dy / y))


def later_table(rows, tau, old, term, name):
    """Quantity `name` (KE, M or h) at tau beside tau = 10 (`old`, the
    stored rows) and the terminal values `term`: the particles, the model,
    their ratio, and the ratios to the dilute values."""
    _, mod, inf, _ = next(q for q in QUANTITIES if q[0] == name)
    out = [f"| e, beta | phi0 | particles | model | model, tau -> inf "
           f"| particles/model, tau = 10 -> {tau:g} | /dilute, particles, 10 -> {tau:g} "
           f"| /dilute, model, 10 -> {tau:g} | /dilute, model, tau -> inf |",
           "|---|---:|---|---:|---:|---|---|---|---:|"]
    dil = {}
    for r in rows:
        k, key = r["taus"].index(tau), f"{r['e']:g}, {r['beta']:g}"
        x, dx, xm = r[name][k], r[name + "_err"][k], r[mod][k]
        o, ti = old[(key, f"{r['phi']:g}")], term[(r["e"], r["beta"], r["phi"])][inf]
        if r["phi"] == 0.0:
            dil[key] = (x, dx, xm, old[(key, "0")], ti)
        d = dil[key]
        now, then = _ratio(x, dx, d[0], d[1]), _ratio(*o[name], *d[3][name])
        out.append(f"| {key} | {r['phi']:g} | {_pm(x, dx)} | {xm:.3f} | {ti:.3f} "
                   f"| {o[name][0] / o[mod]:.3f} -> {x / xm:.3f} +- {dx / xm:.3f} "
                   f"| {then[0]:.3f} -> {_pm(*now) if r['phi'] else '1.000'} "
                   f"| {o[mod] / d[3][mod]:.3f} -> {xm / d[2]:.3f} | {ti / d[4]:.3f} |")
    return "\n".join(out)


def later_section(rows, tau, replicas, text):
    """The section of the result file at tau > 10: one table per quantity,
    the rows in the order of CLOSURES and phi0."""
    rows = sorted(rows, key=lambda r: (CLOSURES.index((r["e"], r["beta"], 0.4)), r["phi"]))
    old, term = stored_rows(text), terminals(rows)
    head = (f"{LATER}: tau = {tau:g}\n\nThe same runs (expwave.dsmc(..., "
            f"solid_fraction=phi0), {replicas} replicas, seed {SEED} + 1000 phi0, the "
            f"default column for the last time) and the dense model at tau = {tau:g}, "
            f"beside the tau = 10 table above and the dense model's terminal values "
            f"(expwave.terminal(gamma, delta, solid_fraction=phi0, e=0.9)). \"/dilute\" "
            f"is the ratio to the phi0 = 0 row of the same closure and time; errors are "
            f"standard errors over replicas (ratios: both rows' errors combined).\n")
    parts = [head]
    for name, label in (("KE", "KE"), ("M", "M (escaped momentum)"),
                        ("h", "h_m = M^2/(2 KE), monolayers")):
        parts.append(f"{label}:\n\n" + later_table(rows, tau, old, term, name) + "\n")
    cpu = "\n".join(f"| {r['e']:g}, {r['beta']:g} | {r['phi']:g} | {r['particles']} "
                     f"| {r['cpu']:.0f} |" for r in rows)
    parts.append("CPU seconds of each row (all replicas, threads=1):\n\n"
                 "| e, beta | phi0 | particles | CPU s |\n|---|---:|---:|---:|\n" + cpu + "\n")
    return "\n".join(parts)


def gravity_rows(phis=(0.0, 0.1, 0.2), layer=10.0, g=1.0, t_end=8.0, replicas=4):
    """A layer of `layer` monolayers (e = 0.9 smooth), uniform at T_0,
    released on a floor under g: per phi0, the largest height of the top
    (L - front) and its time, the height of the centre of mass above the
    floor (potential / (g M)) at t = 1, 2, 4 and t_end, and the time it
    first falls below L/4 (the settling), from dsmc with gravity."""
    t = np.linspace(0.0, t_end, int(8 * t_end) + 1)
    rows = []
    for phi in phis:
        t0 = time.process_time()
        s = expwave.dsmc(0.9, t=t, layer=layer, gravity=g, bottom="wall", replicas=replicas,
                         seed=SEED + int(1000 * phi), threads=1, solid_fraction=phi or None,
                         max_collisions=10**8)
        cpu = time.process_time() - t0
        com = np.array(s.potential) / (g * layer)
        com_err = np.array(s.errors["potential"]) / (g * layer)
        top = layer - np.array(s.front)
        k, kt = int(np.argmax(com)), int(np.argmax(top))
        after = np.nonzero(com < 0.25 * layer)[0]
        at = [int(np.argmin(np.abs(t - x))) for x in (1.0, 2.0, 0.5 * t_end, t_end)]
        at = [(com[q], com_err[q]) for q in at]
        rows.append(dict(phi=phi, com=com[k], com_err=com_err[k], t_com=t[k], top=top[kt], t_top=t[kt],
                         settle=float(t[after[0]]) if len(after) else float("nan"),
                         at=at, end=com[-1], cpu=cpu, particles=s.params["particles"]))
        print(f"gravity, phi0 = {phi:g}: {cpu:.1f} s CPU", file=sys.stderr, flush=True)
    return rows


def gravity_table(rows, layer, g):
    out = [f"| phi0 | largest top height | at t | centre of mass at t = 1, 2, t_end/2, t_end "
           f"| centre of mass below {layer / 4:g} at t | CPU s |",
           "|---:|---:|---:|---|---:|---:|"]
    for r in rows:
        out.append(f"| {r['phi']:g} | {r['top']:.2f} | {r['t_top']:.2f} "
                   f"| {', '.join(_pm(x, dx) for x, dx in r['at'])} | {r['settle']:.2f} "
                   f"| {r['cpu']:.0f} |")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--replicas", type=int, default=8)
    ap.add_argument("--tau", type=float, default=10.0)
    ap.add_argument("--phis", default=",".join(str(p) for p in PHIS))
    ap.add_argument("--gravity", action="store_true",
                    help="the layer of 10 monolayers on a floor (g = 1) instead; "
                         "writes results/dense_gravity.md")
    ap.add_argument("--t-end", type=float, default=8.0, help="with --gravity: the last time")
    ap.add_argument("--out", default="dense_particles.md",
                    help="file name under benchmarks/results")
    ap.add_argument("--closures", default="smooth,rough",
                    help="which of the two closures to run")
    ap.add_argument("--rows", default=None,
                    help="also keep the rows, as JSON, in this file (after every row)")
    ap.add_argument("--merge", default=None,
                    help="comma-separated JSON row files of earlier runs: write their "
                         "table instead of running")
    ap.add_argument("--insert", default=None,
                    help="comma-separated JSON row files: put their rows into the stored "
                         "results file (its dilute rows give the ratios) instead of running")
    ap.add_argument("--later", action="store_true",
                    help="with --merge and --tau > 10: put the rows' section at that tau, "
                         "beside the stored tau = 10 table and the terminal values, "
                         "at the end of the stored results file")
    args = ap.parse_args(argv)
    if args.gravity:
        rows = gravity_rows(replicas=args.replicas, t_end=args.t_end)
        text = (f"A layer of 10 monolayers (e = 0.9 smooth, expwave.dsmc(..., layer=10, "
                f"gravity=1, bottom='wall', solid_fraction=phi0), {args.replicas} replicas, "
                f"seed {SEED} + 1000 phi0) released at T_0 on a floor; heights above the "
                f"floor in the units of (7) (monolayers); errors are standard errors over "
                f"replicas; phi0 = 0 is the dilute gas. The wall's excluded volume is not "
                f"modelled.\n\n" + gravity_table(rows, 10.0, 1.0) + "\n")
        print(text)
        (HERE / "results" / "dense_gravity.md").write_text(text)
        return 0
    phis = [float(p) for p in args.phis.split(",")]
    rows = []
    if args.insert:
        out = HERE / "results" / args.out
        for name in args.insert.split(","):
            out.write_text(insert(out.read_text(), json.loads(pathlib.Path(name).read_text()),
                                  args.tau))
        print(out.read_text())
        return 0
    if args.merge:
        for name in args.merge.split(","):
            rows += json.loads(pathlib.Path(name).read_text())
        rows = [{k: np.asarray(v) if isinstance(v, list) and k != "taus" else v
                 for k, v in r.items()} for r in rows]
    if args.merge and args.later:
        out = HERE / "results" / args.out
        text = out.read_text().split("\n" + LATER)[0].rstrip("\n") + "\n"
        text += "\n" + later_section(rows, args.tau, args.replicas, text)
        out.write_text(text)
        print(text)
        return 0
    closures = [c for c, name in zip(CLOSURES, ("smooth", "rough"))
                if name in args.closures.split(",")]
    for e, beta, kappa in closures if not args.merge else ():
        for phi in phis:
            rows.append(one(e, beta, kappa, phi, args.tau, args.replicas))
            r = rows[-1]
            print(f"e = {e:g}, beta = {beta:g}, phi0 = {phi:g}: {r['particles']} particles, "
                  f"column {r['column']:.1f}, {r['cpu']:.1f} s CPU", file=sys.stderr,
                  flush=True)
            if args.rows:
                pathlib.Path(args.rows).write_text(json.dumps(
                    rows, default=lambda v: v.tolist() if hasattr(v, "tolist") else float(v)))
    text = (f"Enskog particles (expwave.dsmc(..., solid_fraction=phi0), {args.replicas} "
            f"replicas, seed {SEED} + 1000 phi0) and the dense model "
            f"(expwave.simulate(..., solid_fraction=phi0, e=0.9)) at tau = {args.tau:g}; "
            f"errors are standard errors over replicas; phi0 = 0 is the dilute gas of "
            f"both.\n\n" + table(rows, args.tau) + "\n\nKE(tau), particles over the model:\n\n"
            + ke_table(rows) + "\n\nCPU seconds per row: all replicas of the particles.\n")
    print(text)
    out = HERE / "results" / args.out
    out.parent.mkdir(exist_ok=True)
    out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
