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

The terminal values from the particles: run with ``--tau 100 --decade 4
--ns --rows ROWS.json`` (outputs also at 4 per decade over the last
decade, tau = 10-100, and the dense Navier-Stokes model for smooth
spheres), then ``--merge ROWS.json,... --final`` puts the section "At tau
= 100" at the end of the stored result file (replacing an earlier one, the
rest unchanged): KE, M and h_m at tau = 100 of the particles and of the
dense Euler and Navier-Stokes models; the particles' E_inf and M_inf, the
tau = 100 value plus the remainder (:func:`particle_terminal`) beside the
model's (``expwave.terminal``); their ratios to the dilute rows at equal
initial density and temperature and per unit of the initial pressure;
and the check of the closing wall.
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import expwave  # noqa: E402
from expwave.md import _h_m  # noqa: E402
from expwave.solver import terminal_remainder  # noqa: E402

CLOSURES = ((0.9, -1.0, 0.4), (0.9, 0.5, 0.4))
PHIS = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4)
SEED = 2024


def output_taus(tau, decade=0):
    """The output times: tau = 2, 5 and tau, and with decade = K > 0 also K
    per decade (evenly in ln tau) over the last decade, tau/10 to tau."""
    taus = {2.0, 5.0, float(tau)}
    if decade:
        taus |= {float(tau) * 10.0 ** (-k / decade) for k in range(1, decade + 1)}
    return sorted(x for x in taus if x > 1.0)


def default_column(e, beta, kappa, phi, t):
    """The mass of dsmc's default half-space column for the outputs t (the
    driver's own rule, 1.2 c(phi0) H(t[-1]) + 10)."""
    from expwave.dsmc import _column, _dense_speed
    c = expwave.coefficients(e, beta, kappa)
    return _column(np.asarray(t, float), c, None, "wall", None, _dense_speed(phi, c))


def one(e, beta, kappa, phi, tau, replicas, decade=0, ns=False, column_factor=None,
        threads=1):
    """Particles and model at tau = (2, 5, tau) (and the last decade's
    outputs, output_taus): a dict of the table's numbers; with ns and
    smooth spheres also the dense Navier-Stokes model's KE, M and h_m;
    with column_factor F a column F times the default one (the result
    does not depend on threads)."""
    c = expwave.coefficients(e, beta, kappa)
    taus = output_taus(tau, decade)
    t = [(x - 1.0) / float(c.delta) for x in taus]
    col = None if column_factor is None else \
        float(column_factor) * default_column(e, beta, kappa, phi, t)
    t0 = time.process_time()
    s = expwave.dsmc(e, beta, kappa, t=t, seed=SEED + int(1000 * phi), replicas=replicas,
                     threads=threads, solid_fraction=phi or None, column=col)
    cpu = time.process_time() - t0
    m = expwave.simulate(c.gamma, c.delta, t, solid_fraction=phi or None,
                         e=e if phi else None)
    h, he = _h_m(s.samples)
    out = dict(e=e, beta=beta, phi=phi, taus=taus, g0=float(expwave.g0(phi)),
               KE=s.kinetic, KE_err=s.errors["kinetic"], M=s.momentum,
               M_err=s.errors["momentum"], h=h, h_err=he, KE_m=m.kinetic,
               M_m=m.escaped_momentum, h_m=m.escaped_mass, cpu=cpu,
               particles=s.params["particles"], column=s.params["column"],
               front=s.front, **_deep(s), KE_samples=np.asarray(s.samples["kinetic"]),
               M_samples=np.asarray(s.samples["momentum"]))
    if ns and beta == -1.0:
        n = expwave.simulate(c.gamma, c.delta, t, solid_fraction=phi or None, e=e,
                             transport="navier-stokes")
        out.update(KE_ns=n.kinetic, M_ns=n.escaped_momentum, h_ns=n.escaped_mass)
    return out


def _deep(s, margin=5.0):
    """The gas next to the closing wall at the last output: the mean
    velocity u of the bins within `margin` (mass) of the wall over its
    standard error (replicas); the mass coordinate of the deepest block of
    bins (mass `margin` each) whose mean u exceeds 4 of its standard
    errors; the kinetic energy (1/2) sum dh u^2 of the bins within 2 margin
    of the wall (noise included: an upper bound); and T_undisturbed."""
    h, u, ue = np.asarray(s.h), np.asarray(s.u)[-1], np.asarray(s.u_err)[-1]
    block = np.floor(h / margin).astype(int)
    z = np.array([np.mean(u[block == b]) * np.sum(block == b)
                  / np.sqrt(np.sum(ue[block == b] ** 2)) for b in range(block[-1] + 1)])
    moved = np.nonzero(np.abs(z) > 4.0)[0]
    dh = np.asarray(s.dh)
    deep = h > s.params["column"] - 2.0 * margin
    return dict(u_wall_z=float(z[-1]), KE_deep=float(0.5 * np.sum(dh[deep] * u[deep] ** 2)),
                moved_depth=float(margin * (moved[-1] + 1)) if len(moved) else 0.0,
                T_undisturbed=float(np.asarray(s.T_undisturbed)[-1]))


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


FINAL = "## At tau = 100"
#: The particles' own exponent counts as measured when its
#: jackknife standard error (over replicas) is below this part of it.
RATE_MEASURED = 0.25
#: The exponent p of the late law X = X_inf - A tau^-p (the dense table's,
#: docs/solver.md section 10): gamma - 1 for the kinetic energy, 1 for M.
ASYMPTOTIC = {"KE": lambda gamma: gamma - 1.0, "M": lambda gamma: 1.0}


def _rate(d, step):
    """The exponent p of increments d (one per output, spaced by `step` in
    ln tau) that decay like tau^-p: least squares of ln d; NaN unless every
    increment is positive."""
    d = np.asarray(d, float)
    if len(d) < 2 or np.any(d <= 0.0):
        return math.nan
    return float(-np.polyfit(np.arange(len(d)), np.log(d), 1)[0] / step)


def last_decade(taus):
    """The indices of the outputs evenly spaced in ln tau (by the last
    spacing, `step`) over the last decade, and `step`."""
    taus = np.asarray(taus, float)
    step = math.log(taus[-1] / taus[-2])
    n = np.log(taus[-1] / taus) / step
    k = np.nonzero((np.abs(n - np.round(n)) < 1e-6) & (taus >= taus[-1] / 10.0 * (1 - 1e-9)))[0]
    return k, step


def particle_terminal(r, name, gamma):
    """X_inf = X(tau) + the remainder (terminal_remainder of the last
    increment) for the particles' KE or M of row r, over its last decade
    (the outputs tau/10..tau, evenly in ln tau): the particles' own exponent
    if measured (RATE_MEASURED), else the model's over the same decade.
    Returns dict(value, stat, rem, rem_err, p, source): stat the standard
    error of X(tau), rem_err the jackknife one of the remainder (the
    model's exponent: plus the change to the asymptotic exponent)."""
    k, step = last_decade(r["taus"])
    X = np.asarray(r[name + "_samples"], float)[:, k]
    n = X.shape[0]
    D = np.diff(X, axis=1)
    jack = [np.delete(D, i, axis=0).mean(axis=0) for i in range(n)]
    p = _rate(D.mean(axis=0), step)
    pj = np.array([_rate(d, step) for d in jack])
    p_err = math.sqrt((n - 1) / n * np.sum((pj - pj.mean()) ** 2)) if np.all(np.isfinite(pj)) \
        else math.inf
    own = math.isfinite(p) and p > 0.0 and p_err < RATE_MEASURED * p
    if not own:
        pj = np.full(n, _rate(np.diff(np.asarray(r[name + "_m"])[k]), step))
        p = float(pj[0])
    rem = terminal_remainder(float(D.mean(axis=0)[-1]), p * step)
    rj = np.array([terminal_remainder(float(d[-1]), q * step) for d, q in zip(jack, pj)])
    rem_err = math.sqrt((n - 1) / n * np.sum((rj - rj.mean()) ** 2))
    if not own:
        pa = ASYMPTOTIC[name](gamma)
        rem_err += abs(terminal_remainder(float(D.mean(axis=0)[-1]), pa * step) - rem)
    return dict(value=float(X[:, -1].mean() + rem), stat=float(r[name + "_err"][-1]),
                rem=float(rem), rem_err=float(rem_err), p=p, p_err=p_err,
                source="particles" if own else "model")


def final_rows(rows):
    """Per row of the final runs: the particles' E_inf, M_inf
    (particle_terminal) and h_m = M_inf^2/(2 E_inf) (error: the first-order
    sum of both), Z(phi0) and the dense model's terminal values."""
    term = terminals(rows)
    out = []
    for r in rows:
        c = expwave.coefficients(r["e"], r["beta"], 0.4)
        E, M = (particle_terminal(r, q, float(c.gamma)) for q in ("KE", "M"))
        eE, eM = E["stat"] + E["rem_err"], M["stat"] + M["rem_err"]
        h = M["value"] ** 2 / (2.0 * E["value"])
        Z = float(expwave.dense_eos(r["phi"], 1.0, r["e"], float(c.gamma)).P) if r["phi"] else 1.0
        out.append(dict(row=r, E=E, M=M, E_err=eE, M_err=eM, h=h,
                        h_err=h * (2.0 * eM / M["value"] + eE / E["value"]), Z=Z,
                        model=term[(r["e"], r["beta"], r["phi"])]))
    return out


def _over(x, dx, y, dy):
    q = _ratio(x, dx, y, dy)
    return f"{q[0]:.3f} +- {q[1]:.3f}"


def final_now_table(rows, name):
    """Quantity `name` (KE, M or h) at the last output: the particles, the
    dense Euler and Navier-Stokes models, their ratios, and the ratios to
    the dilute row."""
    _, mod, _, _ = next(q for q in QUANTITIES if q[0] == name)
    out = ["| e, beta | phi0 | particles | Euler | Navier-Stokes | particles/Euler "
           "| particles/NS | /dilute, particles | /dilute, Euler | /dilute, NS |",
           "|---|---:|---|---:|---:|---|---|---|---:|---:|"]
    dil = {}
    for r in rows:
        key = f"{r['e']:g}, {r['beta']:g}"
        x, dx, xm = r[name][-1], r[name + "_err"][-1], r[mod][-1]
        xn = r[{"KE": "KE_ns", "M": "M_ns", "h": "h_ns"}[name]][-1] if "KE_ns" in r else math.nan
        if r["phi"] == 0.0:
            dil[key] = (x, dx, xm, xn)
        d = dil[key]
        ns = (f"{xn:.3f}", f"{x / xn:.3f} +- {dx / xn:.3f}", f"{xn / d[3]:.3f}") \
            if math.isfinite(xn) else ("-", "-", "-")
        out.append(f"| {key} | {r['phi']:g} | {_pm(x, dx)} | {xm:.3f} | {ns[0]} "
                   f"| {x / xm:.3f} +- {dx / xm:.3f} | {ns[1]} "
                   f"| {_over(x, dx, d[0], d[1]) if r['phi'] else '1.000'} "
                   f"| {xm / d[2]:.3f} | {ns[2]} |")
    return "\n".join(out)


def _inf(q):
    return (f"{q['value']:.3f} +- {q['stat']:.3f} +- {q['rem_err']:.3f} "
            f"(rem {q['rem']:.3f})")


def final_terminal_table(fin):
    """The particles' terminal values beside the dense model's."""
    out = ["| e, beta | phi0 | E_inf particles +- stat +- rem | p_E (from) "
           "| M_inf particles +- stat +- rem | p_M (from) | h_m particles "
           "| E_inf model | M_inf model | h_m model |",
           "|---|---:|---|---|---|---|---|---:|---:|---:|"]
    for f in fin:
        r, m = f["row"], f["model"]
        out.append(f"| {r['e']:g}, {r['beta']:g} | {r['phi']:g} | {_inf(f['E'])} "
                   f"| {f['E']['p']:.2f} ({f['E']['source']}) | {_inf(f['M'])} "
                   f"| {f['M']['p']:.2f} ({f['M']['source']}) | {_pm(f['h'], f['h_err'])} "
                   f"| {m['E_inf']:.3f} | {m['M_inf']:.3f} | {m['h_m']:.3f} |")
    return "\n".join(out)


def final_bound_table(fin):
    """The particles' and the model's terminal values over the dilute
    ones, at equal initial density and temperature and per unit of the
    initial pressure (over Z(phi0))."""
    out = ["| e, beta | phi0 | Z | E_inf/dilute particles | model | M_inf/dilute particles "
           "| model | h_m/dilute particles | model | E_inf/(Z dilute) particles | model "
           "| M_inf/(Z dilute) particles | model | h_m/(Z dilute) particles | model |",
           "|---|---:|---:|---|---:|---|---:|---|---:|---|---:|---|---:|---|---:|"]
    dil = {}
    for f in fin:
        r, m = f["row"], f["model"]
        key = f"{r['e']:g}, {r['beta']:g}"
        if r["phi"] == 0.0:
            dil[key] = f
        d, cells = dil[key], []
        for z in (1.0, f["Z"]):
            for q, qe, mq in (("E", "E_err", "E_inf"), ("M", "M_err", "M_inf"),
                              ("h", "h_err", "h_m")):
                x = f[q]["value"] if q != "h" else f["h"]
                x0 = d[q]["value"] if q != "h" else d["h"]
                cell = _over(x / z, f[qe] / z, x0, d[qe]) if r["phi"] else "1.000"
                cells += [cell, f"{m[mq] / z / d['model'][mq]:.3f}"]
        out.append(f"| {key} | {r['phi']:g} | {f['Z']:.3f} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def final_check_table(rows):
    """The closing wall and the cost of each row."""
    out = ["| e, beta | phi0 | replicas | particles | column | u within 5 of the wall / s.e. "
           "| deepest block (5) with mean u beyond 4 s.e. | KE within 10 of the wall "
           "| T undisturbed | CPU s |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        out.append(f"| {r['e']:g}, {r['beta']:g} | {r['phi']:g} | {len(r['KE_samples'])} "
                   f"| {r['particles']} | {r['column']:.1f} | {r['u_wall_z']:+.1f} "
                   f"| {r['moved_depth']:.0f} | {r['KE_deep']:.1e} | {r['T_undisturbed']:.2e} "
                   f"| {r['cpu']:.0f} |")
    return "\n".join(out)


def final_section(rows):
    """The section "At tau = 100" of the result file: the particles and
    the dense Euler and Navier-Stokes models at the last output, the
    particles' terminal values beside the model's, the ratios to the
    dilute rows, and the wall check with the cost of each row."""
    rows = sorted(rows, key=lambda r: (CLOSURES.index((r["e"], r["beta"], 0.4)), r["phi"],
                                       -r["column"]))
    shorter = [r for i, r in enumerate(rows) if i and _same(r, rows[i - 1])]
    ids = {id(r) for r in shorter}
    longer = [r for r in rows if any(_same(r, q) for q in shorter) and id(r) not in ids]
    rows = [r for r in rows if id(r) not in ids]
    tau, fin = rows[0]["taus"][-1], final_rows(rows)
    reps = sorted({len(r["KE_samples"]) for r in rows})
    taus = [rows[0]["taus"][k] for k in last_decade(rows[0]["taus"])[0]]
    head = (f"{FINAL}: the particles' terminal values\n\n"
            f"New runs to tau = {tau:g} (expwave.dsmc(..., solid_fraction=phi0), "
            f"{'-'.join(str(n) for n in reps)} replicas (the last table), seed {SEED} + 1000 "
            f"phi0, the default column for tau = {tau:g}), outputs at tau = "
            f"{', '.join(f'{x:.4g}' for x in rows[0]['taus'])}; the dense Euler model "
            f"(expwave.simulate(..., solid_fraction=phi0, e=0.9)) and, for smooth spheres, "
            f"the dense Navier-Stokes model (the same with transport=\"navier-stokes\") "
            f"at the same outputs. Errors are standard errors over replicas; ratios of "
            f"two rows combine both rows' errors.\n")
    parts = [head]
    for name, label in (("KE", "KE"), ("M", "M (escaped momentum)"),
                        ("h", "h_m = M^2/(2 KE), monolayers")):
        parts.append(f"{label} at tau = {tau:g}:\n\n" + final_now_table(rows, name) + "\n")
    parts.append(
        f"Terminal values: X_inf = X(tau = {tau:g}) + the remainder, "
        f"expwave.solver.terminal_remainder of the last increment with the exponent p of "
        f"X = X_inf - A tau^-p fitted (least squares of ln of the increments) over the last "
        f"decade, tau = {', '.join(f'{x:.4g}' for x in taus)}: the particles' own p "
        f"(\"particles\") where its jackknife error over replicas is below "
        f"{RATE_MEASURED:.2g} of it, else the dense Euler model's p over the same outputs "
        f"(\"model\"). \"stat\" is the standard error of X(tau = {tau:g}); \"rem\" the "
        f"jackknife error of the remainder, plus, with the model's p, the change of the "
        f"remainder to the asymptotic p (gamma - 1 for KE, 1 for M, the dense table's). "
        f"h_m = M_inf^2/(2 E_inf), its error the first-order sum of both. The model's "
        f"columns: expwave.terminal(gamma, delta, solid_fraction=phi0, e=0.9).\n\n"
        + final_terminal_table(fin) + "\n")
    parts.append("Over the dilute values (phi0 = 0, the same closure): at equal initial "
                 "density and temperature, and per unit of the initial pressure (divided by "
                 "Z(phi0) = P_0(phi0)/(rho_0 T_0), expwave.dense_eos(phi0, 1, e, gamma).P):\n\n"
                 + final_bound_table(fin) + "\n")
    parts.append("The closing wall at the last output, and the cost (all replicas, "
                 "threads=1):\n\n" + final_check_table(rows + shorter) + "\n")
    if shorter:
        parts.append("Rows run in two columns (the same seeds: different particle numbers, "
                     "so independent replicas); the tables above take the longer one:\n\n"
                     + column_table(longer, shorter) + "\n")
    return "\n".join(parts)


def _same(r, q):
    return (r["e"], r["beta"], r["phi"]) == (q["e"], q["beta"], q["phi"])


def column_table(longer, shorter):
    """KE and M at the last output in the longer column minus the shorter
    one's, with the combined standard error."""
    out = ["| e, beta | phi0 | columns | KE | KE, longer - shorter | M | M, longer - shorter |",
           "|---|---:|---|---|---|---|---|"]
    for a in longer:
        for b in (q for q in shorter if _same(a, q)):
            cells = []
            for q in ("KE", "M"):
                x, dx, y, dy = a[q][-1], a[q + "_err"][-1], b[q][-1], b[q + "_err"][-1]
                cells += [f"{_pm(x, dx)}, {_pm(y, dy)}",
                          f"{x - y:+.3f} +- {math.hypot(dx, dy):.3f} "
                          f"({100 * (x / y - 1):+.1f} %)"]
            out.append(f"| {a['e']:g}, {a['beta']:g} | {a['phi']:g} | {a['column']:.1f}, "
                       f"{b['column']:.1f} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def _put_section(text, heading, section):
    """`text` with its section starting at `heading` (up to the next "## "
    heading) replaced by `section`, or `section` appended."""
    head, sep, tail = text.partition("\n" + heading)
    rest = ""
    if sep:
        nxt = tail.find("\n## ")
        rest = tail[nxt:] if nxt >= 0 else ""
    return head.rstrip("\n") + "\n\n" + section.rstrip("\n") + "\n" + rest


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
    ap.add_argument("--decade", type=int, default=0,
                    help="also K outputs per decade over the last decade (tau/10 to tau)")
    ap.add_argument("--threads", type=int, default=1,
                    help="threads of each particle run (the result does not depend on it)")
    ap.add_argument("--column-factor", type=float, default=None,
                    help="a half-space column this many times dsmc's default one")
    ap.add_argument("--ns", action="store_true",
                    help="also the dense Navier-Stokes model (smooth spheres) at the outputs")
    ap.add_argument("--final", action="store_true",
                    help="with --merge (runs with --decade K and --ns): put the section "
                         "\"At tau = 100\" (the particles' terminal values) at the end of "
                         "the stored results file, replacing an earlier one")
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
    if args.merge and (args.later or args.final):
        out = HERE / "results" / args.out
        text = out.read_text()
        if args.final:
            text = _put_section(text, FINAL, final_section(rows))
        else:
            text = _put_section(text, LATER, later_section(rows, args.tau, args.replicas, text))
        out.write_text(text)
        print(text)
        return 0
    closures = [c for c, name in zip(CLOSURES, ("smooth", "rough"))
                if name in args.closures.split(",")]
    for e, beta, kappa in closures if not args.merge else ():
        for phi in phis:
            rows.append(one(e, beta, kappa, phi, args.tau, args.replicas, args.decade,
                            args.ns, args.column_factor, args.threads))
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
