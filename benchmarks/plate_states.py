"""The vibrated layer's periodic state, model beside particles: the table of
docs/solver.md, "The vibrating floor".

e = 0.9, smooth spheres, a layer of 10 monolayers (``layer=10``), g = 1,
an elastic plate, Gamma = A omega^2/g in GAMMAS at the frequencies FREQS
(units of (7)), both starting from the uniform layer of (7) (the particles
at rest, the solver's layer moving with the plate). Each runs PERIODS drive
periods at 20 outputs a period:

- the solver, ``simulate(gamma, delta, t, cells=100, layer=10,
  bottom="plate", plate=(A, f), gravity=1)``: the collapse time (the dilute
  model's density at the floor beyond SOLVER_COLLAPSE_DENSITY, where the
  run stops), the lift-offs and the energy the plate injected before it;
  and, where it does not collapse, the period averages;
- the particles, ``dsmc(0.9, t=..., layer=10, gravity=1, bottom="plate",
  plate=(A, f), particles=400, seed=3, threads=1)``, and
  ``period_averages(PERIODS // 2, 1.0, RHO_F)``.

The state (a measured criterion, :func:`state_of`): with s the rms of z_cm
about its mean over the window and r_m the rms of z_cm(t + m/f) - z_cm(t)
(``repeat``), "period 1" if r_1 <= 0.25 s; else "period m" for the
smallest m in (2, 3) with r_m <= 0.5 r_1; else "none". Fluidized: the mass
(monolayers) of the shells whose density stays below RHO_F = 6.4 (half of
close packing at nu_0 = 0.05, the particles' definition, docs/dsmc.md).

Not a test: ``python benchmarks/plate_states.py [--quick]`` prints the table
and writes ``benchmarks/results/plate_states.md`` (about 5 minutes of CPU);
``tests/test_solver_plate_states.py`` (``make verify``) checks its claims.

``--dense PHI [--g0-form FORM]``: the solver's rows only, for the dense gas
``simulate(c, t, ..., solid_fraction=PHI, g0_form=FORM)`` (docs/solver.md,
14.2), with the same definitions; its collapse is the bed at the floor
reaching close packing, and fluidized is the mass below half of close
packing, rho < 0.32/PHI (the RHO_F above at 0.05). The table goes into its
own section of ``plate_states.md`` (the dilute table above it unchanged).

``--particles-dense PHI``: the Enskog particles on the plate,
``dsmc(0.9, ..., solid_fraction=PHI, bottom="plate")`` (docs/dsmc.md, "The
dense bed on the plate"), each row over the seeds ``--seeds S ...`` (or
1 .. K of ``--replicas K``, default 3), one run a seed, the errors the
standard errors of the seed scatter; ``--particles N`` (default 40 a
monolayer), ``--layer L``, ``--periods P``, ``--gammas``/``--freqs`` select
the runs; ``--bins B`` shells of equal mass (default 16: 0.625 monolayers
at L = 10) at any N.
Fluidized: the mass whose local solid fraction PHI rho stays below half of
close packing (rho < 0.32/PHI) at every output of the window, and (a second
column) whose period-mean solid fraction does, and (a third) whose mean at
each drive phase does (``period_averages(..., phase_bins=B)``, ``--phase-bins
B``, default PHASE_BINS = 10; docs/solver.md, 14.1); beside it the dense
model's packing time at the same PHI (``--dense``'s solver row). The table
goes into its own section of ``plate_states.md``, named by PHI, L and N (and
B if not the default). ``--runs DIR`` keeps each seed's run in DIR
(``expwave.save``, with its CPU seconds) and reads it back instead of
rerunning it: the runs are deterministic, so a section can be rewritten
with new columns without the CPU.

``--transport navier-stokes`` runs the solver's rows with the Navier-Stokes
terms beside the Euler ones, without the particles (they do not depend on
the model: their columns are those of plate_states.md), and writes
``benchmarks/results/plate_states_navier-stokes.md`` (seconds of CPU).

``--dense PHI --transport navier-stokes``: the dense rows with the
Navier-Stokes terms (Garzo-Dufty coefficients, docs/solver.md, 12.7) and the
layer released on a still floor, into a section of
``benchmarks/results/plate_states_dense_navier-stokes.md``.
"""
from __future__ import annotations

import argparse
import math
import pathlib
import sys
import time
import warnings

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import expwave as ew  # noqa: E402

E, LAYER, G = 0.9, 10.0, 1.0
GAMMAS = (2.0, 5.0, 10.0, 20.0)
FREQS = (0.5, 1.0)
PERIODS = 16
OUTPUTS = 20
CELLS = 100
PARTICLES = 400
RHO_F = 6.4
PHASE_BINS = 10


def times(f, periods=PERIODS):
    """The output times: OUTPUTS a period over ``periods`` periods."""
    return np.arange(1, OUTPUTS * periods + 1) / (OUTPUTS * f)


def amplitude(gamma_plate, f):
    return gamma_plate * G / (2 * math.pi * f) ** 2


def state_of(z, repeat) -> str:
    """The measured state of a window of z_cm(t) (see the top)."""
    s = float(np.sqrt(np.mean((z - np.mean(z)) ** 2)))
    if repeat[1] <= 0.25 * s:
        return "period 1"
    for m in (2, 3):
        if repeat[m] <= 0.5 * repeat[1]:
            return f"period {m}"
    return "none"


def solver_row(gamma_plate, f, periods=PERIODS, cells=CELLS, dense=None,
               transport="euler") -> dict:
    """The solver's run at (Gamma, f): collapse, lift-offs, injection;
    ``dense`` = (phi0, g0_form) for the dense gas, ``transport`` the model's."""
    c = ew.coefficients(E)
    t = times(f, periods)
    kw = {} if dense is None else {"solid_fraction": dense[0], "e": E, "g0_form": dense[1]}
    if transport != "euler":
        kw.update(transport=transport, e=E)
    rho_f = RHO_F if dense is None else 0.5 * ew.SOLID_FRACTION_MAX / dense[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ew.DensityWarning)
        sol = ew.simulate(c.gamma, c.delta, t, cells=cells, layer=LAYER, bottom="plate",
                          plate=(amplitude(gamma_plate, f), f), gravity=G, **kw)
    t_c = sol.info.get("collapse", {"t": math.inf})["t"]
    k = int(np.searchsorted(sol.t, t_c)) if t_c < math.inf else len(sol.t) - 1
    row = {"collapse": t_c, "collapse_periods": t_c * f,
           "separations": int(sol.separations[k]), "injected": float(sol.injected[k]),
           "dissipated": float(sol.dissipated[k]), "rho_max": float(sol.rho_max[k]),
           "state": "collapse", "solution": sol}
    if t_c == math.inf:
        pa = sol.period_averages(periods // 2, 1.0, rho_f)
        i0 = len(sol.t) - OUTPUTS * (periods // 2) - 1
        row.update(z_cm=pa["z_cm"], fluidized=pa["fluidized"], repeat=pa["repeat"],
                   injected_period=pa["injected"], dissipated_period=pa["dissipated"],
                   state=state_of(sol.potential[i0:] / (G * LAYER), pa["repeat"]))
    return row


def dense_markdown(rows) -> str:
    """The dense solver's rows (dense_table)."""
    head = ("| Gamma | f | A | settles at t (periods) | lift-offs | largest phi | "
            "injected / dissipated (before, or per period) | z_cm | fluidized | "
            "r1, r2, r3 | state | CPU s |\n" + "| --- " * 12 + "|")
    out = [head]
    for r in rows:
        s = r["solver"]
        done = s["collapse"] < math.inf
        col = "none" if not done else f"{s['collapse']:.3g} ({s['collapse_periods']:.2g})"
        if done:
            rest = (f"{s['injected']:.3g} / {s['dissipated']:.3g} | - | - | - | "
                    f"packed")
        else:
            rr = ", ".join(f"{s['repeat'][m]:.3g}" for m in (1, 2, 3))
            rest = (f"{s['injected_period']:.3g} / {s['dissipated_period']:.3g} | "
                    f"{s['z_cm']:.3g} | {s['fluidized']:.3g} | {rr} | {s['state']}")
        out.append(f"| {r['Gamma']:g} | {r['f']:g} | {r['A']:.3g} | {col} | "
                   f"{s['separations']} | {s['rho_max'] * r['phi']:.4f} | {rest} | "
                   f"{r['cpu']:.1f} |")
    return "\n".join(out)


def dense_table(phi, form, gammas=GAMMAS, freqs=FREQS, periods=PERIODS, progress=None,
                transport="euler"):
    """The dense solver's rows at solid fraction phi."""
    rows = []
    for f in freqs:
        for gp in gammas:
            t0 = time.process_time()
            s = solver_row(gp, f, periods, dense=(phi, form), transport=transport)
            rows.append({"Gamma": gp, "f": f, "A": amplitude(gp, f), "phi": phi,
                         "solver": s, "cpu": time.process_time() - t0})
            if progress is not None:
                progress(rows)
    return rows


def dense_main(phi, form, out) -> int:
    """--dense: the section of plate_states.md for (phi, form)."""
    title = f"## The dense model, phi0 = {phi:g}, {form}"
    old = out.read_text() if out.exists() else ""
    keep = old.split(title)[0].rstrip() if title in old else old.rstrip()

    def write(rows):
        text = (f"{title}\n\nThe solver only, `simulate(..., solid_fraction={phi:g}, "
                f"g0_form={form!r})`, {CELLS} cells, otherwise as above. Settles: the "
                f"bed at the floor reaches {ew._core.SOLVER_PACKED_FRACTION:g} of close "
                f"packing and the run stops. Fluidized: the mass whose density stays "
                f"below half of close packing, rho < {0.32 / phi:.4g}. Command: "
                f"`python benchmarks/plate_states.py --dense {phi:g} --g0-form {form}`."
                f"\n\n{dense_markdown(rows)}\n")
        out.write_text((keep + "\n\n" if keep else "") + text)
        print(dense_markdown(rows[-1:]).splitlines()[-1], flush=True)

    dense_table(phi, form, GAMMAS, FREQS[::-1], progress=write)
    return 0


def still_floor_row(phi, form, transport, t_end=12.0) -> dict:
    """The layer released on a still floor (bottom="wall"), dense, with
    ``transport``: when the bed packs, the top's largest height, and the
    centre of mass at the end or at packing."""
    c = ew.coefficients(E)
    t = np.linspace(0.1, t_end, 120)
    t0 = time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ew.DensityWarning)
        sol = ew.simulate(c.gamma, c.delta, t, cells=CELLS, layer=LAYER, bottom="wall",
                          gravity=G, solid_fraction=phi, e=E, g0_form=form,
                          transport=transport)
    t_c = sol.info.get("collapse", {"t": math.inf})["t"]
    k = max(int(np.searchsorted(sol.t, t_c)) - 1, 0) if t_c < math.inf else len(sol.t) - 1
    return {"collapse": t_c, "top_max": float(np.max(sol.top[:k + 1])),
            "z_cm_last": float(sol.potential[k] / (G * LAYER)), "t_last": float(sol.t[k]),
            "cpu": cpu}


def dense_transport_main(phi, form, transport, periods=PERIODS, out=None) -> int:
    """--dense PHI --transport navier-stokes: the dense rows with the
    transport terms, and the still floor, into their own section of
    ``out`` (default plate_states_dense_navier-stokes.md)."""
    out = out or HERE / "results" / f"plate_states_dense_{transport}.md"
    title = f"## phi0 = {phi:g}, {form}, {periods} periods"
    old = out.read_text() if out.exists() else (
        f"# Vibrated layer: the dense solver with transport={transport!r}\n\n"
        f"e = {E}, smooth, layer = {LAYER:g}, g = {G:g}, {OUTPUTS} outputs a period, "
        f"{CELLS} cells; the definitions of plate_states.md's dense sections (the last "
        f"half of the periods averaged). Command: `python benchmarks/plate_states.py "
        f"--dense PHI --transport {transport} [--periods N]`.")
    keep = old.split(title)[0].rstrip() if title in old else old.rstrip()
    w = still_floor_row(phi, form, transport)
    floor = (f"Still floor (bottom='wall', released at T_0): the bed packs at t = "
             f"{w['collapse']:.3g}; the top's largest height {w['top_max']:.3g}; centre "
             f"of mass {w['z_cm_last']:.3g} at t = {w['t_last']:.3g} (the last output before it "
             f"packs); {w['cpu']:.2f} s of CPU.")

    def write(rows):
        out.write_text(f"{keep}\n\n{title}\n\n{floor}\n\n{dense_markdown(rows)}\n")
        print(dense_markdown(rows[-1:]).splitlines()[-1], flush=True)

    print(floor, flush=True)
    dense_table(phi, form, GAMMAS, FREQS[::-1], periods, progress=write,
                transport=transport)
    return 0


def particle_row(gamma_plate, f, periods=PERIODS, particles=PARTICLES, seed=3) -> dict:
    """The particles at (Gamma, f) and their period averages."""
    t = np.concatenate([[0.0], times(f, periods)])
    sol = ew.dsmc(E, t=t, layer=LAYER, gravity=G, bottom="plate",
                  plate=(amplitude(gamma_plate, f), f), particles=particles, seed=seed,
                  threads=1, max_collisions=10 ** 10)
    k = periods // 2
    pa = sol.period_averages(k, 1.0, RHO_F)
    i0 = len(sol.t) - OUTPUTS * k - 1
    z = sol.potential[i0:] / (G * LAYER)
    return {"z_cm": pa["z_cm"], "z_cm_err": float(np.std(pa["z_cm_periods"]) / math.sqrt(k)),
            "fluidized": pa["fluidized"], "injected": pa["injected"],
            "dissipated": pa["dissipated"], "repeat": pa["repeat"], "state": state_of(z, pa["repeat"]),
            "rho_peak": float(np.max(pa["rho_peak"]))}


def _dense_particle_solution(gamma_plate, f, phi, seed, particles, layer, periods, bins,
                             runs=None):
    """The run of one seed and its CPU seconds; with ``runs`` (a folder) the
    run is kept there (``expwave.save``, its CPU seconds beside it) and
    read back instead of rerun when it is there."""
    name = (f"enskog_G{gamma_plate:g}_f{f:g}_phi{phi:g}_L{layer:g}_N{particles}_b{bins}"
            f"_p{periods}_s{seed}")
    if runs is not None and (runs / (name + ".npz")).exists():
        return ew.load(runs / (name + ".npz")), float((runs / (name + ".cpu")).read_text())
    t = np.concatenate([[0.0], times(f, periods)])
    t0 = time.process_time()
    sol = ew.dsmc(E, t=t, layer=layer, gravity=G, bottom="plate",
                  plate=(amplitude(gamma_plate, f), f), particles=particles,
                  bin_particles=max(2, round(particles / bins)), seed=seed, threads=1,
                  max_collisions=10 ** 10, solid_fraction=phi)
    cpu = time.process_time() - t0
    if runs is not None:
        runs.mkdir(parents=True, exist_ok=True)
        sol.save(runs / (name + ".npz"))
        (runs / (name + ".cpu")).write_text(repr(cpu))
    return sol, cpu


def dense_particle_run(gamma_plate, f, phi, seed, particles, layer=LAYER,
                       periods=PERIODS, bins=16, runs=None, phase_bins=PHASE_BINS) -> dict:
    """One seed of the Enskog particles at (Gamma, f): the period averages
    of the last half, the fluidized masses (half of close packing, see the
    top) and the largest solid fractions of the window."""
    sol, cpu = _dense_particle_solution(gamma_plate, f, phi, seed, particles, layer,
                                        periods, bins, runs)
    k = periods // 2
    rho_f = 0.5 * ew.SOLID_FRACTION_MAX / phi
    pa = sol.period_averages(k, 1.0, rho_f, phase_bins)
    z = sol.potential[len(sol.t) - OUTPUTS * k - 1:] / (G * layer)
    zp = pa["z_cm_periods"]
    return {"z_cm": pa["z_cm"], "fluidized": pa["fluidized"],
            "fluidized_mean": float(np.sum(sol.dh[pa["rho_mean"] < rho_f])),
            "fluidized_phase": pa["fluidized_phase"],
            "phi_phase": phi * float(np.max(pa["rho_phase"][:, :-1])),
            "injected": pa["injected"], "dissipated": pa["dissipated"],
            "drift": float(np.mean(zp[k - k // 2:]) - np.mean(zp[:k // 2])),
            "phi_peak": phi * float(np.max(pa["rho_peak"][:-1])),
            "phi_mean": phi * float(np.max(pa["rho_mean"][:-1])),
            "state": state_of(z, pa["repeat"]), "collisions": int(np.sum(sol.collisions)),
            "cpu": cpu}


def _mean_err(values):
    v = np.asarray(values, dtype=float)
    return float(np.mean(v)), (float(np.std(v, ddof=1) / math.sqrt(len(v)))
                               if len(v) > 1 else math.nan)


def dense_particle_row(gamma_plate, f, phi, seeds, particles, layer=LAYER,
                       periods=PERIODS, bins=16, keep=None, phase_bins=PHASE_BINS) -> dict:
    """The seeds of one row, their means and standard errors, and the dense
    model's packing time (t, inf if it does not pack) at the same phi."""
    runs = [dense_particle_run(gamma_plate, f, phi, s, particles, layer, periods, bins, keep,
                               phase_bins) for s in seeds]
    row = {"Gamma": gamma_plate, "f": f, "A": amplitude(gamma_plate, f), "runs": runs,
           "cpu": sum(r["cpu"] for r in runs)}
    row["phase_bins"] = phase_bins
    for name in ("z_cm", "fluidized", "fluidized_mean", "fluidized_phase", "injected",
                 "dissipated", "drift", "phi_peak", "phi_mean", "phi_phase"):
        row[name] = _mean_err([r[name] for r in runs])
    row["states"] = [r["state"] for r in runs]
    if layer == LAYER:
        row["model_packs"] = solver_row(gamma_plate, f, periods,
                                        dense=(phi, "carnahan-starling"))["collapse"]
    return row


def _pm(v, fmt=".3g"):
    return f"{v[0]:{fmt}} +- {v[1]:.2g}"


def dense_particles_markdown(rows) -> str:
    """The Enskog particles' rows (dense_particle_row)."""
    head = ("| Gamma | f | A omega | z_cm | fluidized (every output) | fluidized (period "
            "mean) | fluidized (phase means) | injected / dissipated per period | z_cm drift "
            "| largest phi: mean, peak | largest phi of a phase mean | states | dense model "
            "packs at t | CPU s |\n" + "| --- " * 14 + "|")
    out = [head]
    for r in rows:
        states = ", ".join(f"{s.split()[-1]}" for s in r["states"])
        model = r.get("model_packs")
        model = "-" if model is None else ("never" if model == math.inf else f"{model:.3g}")
        out.append(f"| {r['Gamma']:g} | {r['f']:g} | {r['A'] * 2 * math.pi * r['f']:.3g} | "
                   f"{_pm(r['z_cm'])} | {_pm(r['fluidized'])} | {_pm(r['fluidized_mean'])} | "
                   f"{_pm(r['fluidized_phase'])} | "
                   f"{_pm(r['injected'])} / {_pm(r['dissipated'])} | {_pm(r['drift'], '.2g')} | "
                   f"{r['phi_mean'][0]:.3g}, {r['phi_peak'][0]:.3g} | "
                   f"{_pm(r['phi_phase'])} | {states} | {model} | "
                   f"{r['cpu']:.1f} |")
    return "\n".join(out)


def _replace_section(old, title, text):
    """old with the section ``title`` (to the next "## ") replaced by text,
    or text appended."""
    if title not in old:
        return old.rstrip() + "\n\n" + text
    head, rest = old.split(title, 1)
    tail = rest.split("\n## ", 1)
    return head + text + ("\n## " + tail[1] if len(tail) > 1 else "")


def dense_particles_main(args, out) -> int:
    """--particles-dense: a section of plate_states.md for (phi, layer, N)."""
    phi, layer = args.particles_dense, args.layer
    n = args.particles or int(round(40 * layer))
    seeds = args.seeds or list(range(1, args.replicas + 1))
    title = (f"## The Enskog particles, phi0 = {phi:g}, layer {layer:g}, {n} particles"
             + ("" if args.periods == PERIODS else f", {args.periods} periods")
             + ("" if args.bins == 16 else f", {args.bins} bins")
            + ("" if args.phase_bins == PHASE_BINS else f", {args.phase_bins} phase bins"))
    argv, skip = [], False
    for a in args.argv or []:                  # (the command without --out, --runs)
        if not skip and a not in ("--out", "--runs"):
            argv.append(a)
        skip = a in ("--out", "--runs")
    cmd = " ".join(["python benchmarks/plate_states.py"] + argv)
    rows = []

    def write():
        text = (f"{title}\n\n`dsmc(0.9, t, layer={layer:g}, gravity=1, bottom='plate', "
                f"plate=(A, f), particles={n}, bin_particles={max(2, round(n / args.bins))}, "
                f"solid_fraction={phi:g}, seed=s)`, seeds {seeds} (one run each; +- the "
                f"standard error of the seed scatter), {args.periods} periods "
                f"({args.periods // 2} averaged), {OUTPUTS} outputs a period. Fluidized: "
                f"the mass (monolayers) of the shells whose solid fraction {phi:g} rho stays "
                f"below half of close packing (rho < {0.32 / phi:.4g}) at every output of the "
                f"window, or in its period mean, or in each of its {args.phase_bins} phase "
                f"bins' means (the outputs at that drive phase averaged over the window's "
                f"periods, `period_averages(..., phase_bins={args.phase_bins})`). Drift: z_cm over the last half of the window "
                f"minus the first. Largest phi: over the shells but the one on the plate, "
                f"their largest period mean and peak, and of a phase mean. States (`state_of`), per seed: 1, 2, 3 "
                f"for a state of that period, none for none. CPU s: the row's seeds. Command: `{cmd}`.\n\n{dense_particles_markdown(rows)}\n")
        old = out.read_text() if out.exists() else ""
        out.write_text(_replace_section(old, title, text))
        print(dense_particles_markdown(rows[-1:]).splitlines()[-1], flush=True)

    for f in args.freqs:
        for gp in args.gammas:
            rows.append(dense_particle_row(gp, f, phi, seeds, n, layer, args.periods,
                                           args.bins, args.runs, args.phase_bins))
            write()
    return 0


def table(gammas=GAMMAS, freqs=FREQS, periods=PERIODS, progress=None) -> list:
    """The rows, frequency by frequency; ``progress(rows)`` after each."""
    rows = []
    for f in freqs:
        for gp in gammas:
            t0 = time.process_time()
            s = solver_row(gp, f, periods)
            t1 = time.process_time()
            p = particle_row(gp, f, periods)
            rows.append({"Gamma": gp, "f": f, "A": amplitude(gp, f), "solver": s,
                         "particles": p, "cpu": (t1 - t0, time.process_time() - t1)})
            if progress is not None:
                progress(rows)
    return rows


def markdown(rows, periods=PERIODS) -> str:
    head = ("| Gamma | f | A | A omega | solver: collapse at t (periods) | lift-offs | "
            "injected / dissipated before | particles: z_cm | fluidized | "
            "injected / dissipated per period | r1, r2, r3 | state | CPU s (solver, particles) |\n"
            + "| --- " * 13 + "|")
    out = [head]
    for r in rows:
        s, p = r["solver"], r["particles"]
        col = ("none" if s["collapse"] == math.inf
               else f"{s['collapse']:.3g} ({s['collapse_periods']:.2g})")
        rr = ", ".join(f"{p['repeat'][m]:.3g}" for m in (1, 2, 3))
        out.append(f"| {r['Gamma']:g} | {r['f']:g} | {r['A']:.3g} | "
                   f"{r['A'] * 2 * math.pi * r['f']:.3g} | {col} | {s['separations']} | "
                   f"{s['injected']:.3g} / {s['dissipated']:.3g} | "
                   f"{p['z_cm']:.3g} +- {p['z_cm_err']:.2g} | {p['fluidized']:.3g} | "
                   f"{p['injected']:.3g} / {p['dissipated']:.3g} | {rr} | {p['state']} | "
                   f"{r['cpu'][0]:.2f}, {r['cpu'][1]:.1f} |")
    return "\n".join(out)


def _solver_cells(s) -> str:
    col = ("none" if s["collapse"] == math.inf
           else f"{s['collapse']:.3g} ({s['collapse_periods']:.2g})")
    tail = ("" if s["collapse"] < math.inf
            else f", z_cm {s['z_cm']:.3g}, fluidized {s['fluidized']:.3g}, {s['state']}")
    return (f"{col} | {s['separations']} | {s['injected']:.3g} / {s['dissipated']:.3g}"
            f"{tail}")


def transport_table(transport, gammas=GAMMAS, freqs=FREQS[::-1], periods=PERIODS,
                    cells=CELLS) -> str:
    """The solver's rows with ``transport`` beside the Euler ones."""
    out = ["| Gamma | f | euler: collapse at t (periods) | lift-offs | injected / dissipated "
           f"before | {transport}: collapse at t (periods) | lift-offs | injected / "
           "dissipated before | CPU s (euler, " + transport + ") |", "| --- " * 9 + "|"]
    for f in freqs:
        for gp in gammas:
            t0 = time.process_time()
            e = solver_row(gp, f, periods, cells)
            t1 = time.process_time()
            n = solver_row(gp, f, periods, cells, transport)
            t2 = time.process_time()
            out.append(f"| {gp:g} | {f:g} | {_solver_cells(e)} | {_solver_cells(n)} | "
                       f"{t1 - t0:.2f}, {t2 - t1:.2f} |")
            print(out[-1], flush=True)
    return "\n".join(out)


def _transport_main(transport, cells, out=None) -> int:
    if out is None:
        out = HERE / "results" / (f"plate_states_{transport}"
                                  + ("" if cells == CELLS else f"_{cells}") + ".md")
    text = (f"# Vibrated layer: the solver with transport={transport!r}\n\ne = {E}, smooth, "
            f"layer = {LAYER:g}, g = {G:g}, {PERIODS} periods, {OUTPUTS} outputs a period, "
            f"{cells} cells; the particles' columns are those of plate_states.md. Command: "
            f"`python benchmarks/plate_states.py --transport {transport}"
            f"{'' if cells == CELLS else f' --cells {cells}'}`.\n\n"
            f"{transport_table(transport, cells=cells)}\n")
    out.write_text(text)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="Gamma = 5, 20 at f = 1 only (to plate_states_quick.md)")
    ap.add_argument("--dense", type=float, default=None, metavar="PHI",
                    help="the dense solver's rows at solid fraction PHI (own section)")
    ap.add_argument("--g0-form", default="carnahan-starling",
                    choices=("carnahan-starling", "torquato"))
    ap.add_argument("--transport", choices=("euler", "navier-stokes"), default="euler",
                    help="navier-stokes: the solver's rows with the transport terms beside "
                         "the Euler ones, no particles (to plate_states_navier-stokes.md)")
    ap.add_argument("--cells", type=int, default=CELLS,
                    help="the solver's cells (with --transport navier-stokes only)")
    ap.add_argument("--particles-dense", type=float, default=None, metavar="PHI",
                    help="the Enskog particles' rows at solid fraction PHI (own section)")
    ap.add_argument("--replicas", type=int, default=3, metavar="K",
                    help="with --particles-dense: seeds 1 .. K (default 3)")
    ap.add_argument("--seeds", type=int, nargs="+", default=None,
                    help="with --particles-dense: these seeds instead")
    ap.add_argument("--particles", type=int, default=None,
                    help="with --particles-dense: particles (default 40 a monolayer)")
    ap.add_argument("--layer", type=float, default=LAYER,
                    help="with --particles-dense: the layer in monolayers (default 10)")
    ap.add_argument("--periods", type=int, default=PERIODS,
                    help="drive periods (default 16; with --particles-dense, or --dense PHI\n"
                         "--transport navier-stokes)")
    ap.add_argument("--out", type=pathlib.Path, default=None,
                    help="the file to write to (default: the mode's own file under "
                         "benchmarks/results/: plate_states.md, plate_states_quick.md, "
                         "plate_states_navier-stokes[_CELLS].md, "
                         "plate_states_dense_navier-stokes.md)")
    ap.add_argument("--runs", type=pathlib.Path, default=None, metavar="DIR",
                    help="with --particles-dense: keep each seed's run in DIR and reuse it")
    ap.add_argument("--phase-bins", type=int, default=PHASE_BINS,
                    help="with --particles-dense: drive-phase bins of the phase-resolved "
                         "count (default 10)")
    ap.add_argument("--bins", type=int, default=16,
                    help="with --particles-dense: mass shells (default 16)")
    ap.add_argument("--gammas", type=float, nargs="+", default=list(GAMMAS),
                    help="with --particles-dense: the drives Gamma (default all)")
    ap.add_argument("--freqs", type=float, nargs="+", default=list(FREQS[::-1]),
                    help="with --particles-dense: the frequencies (default 1, 0.5)")
    args = ap.parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)
    main_file = HERE / "results" / "plate_states.md"
    if args.particles_dense is not None:
        return dense_particles_main(args, args.out or main_file)
    if args.transport != "euler" and args.dense is not None:
        return dense_transport_main(args.dense, args.g0_form, args.transport, args.periods,
                                    out=args.out)
    if args.transport != "euler":
        return _transport_main(args.transport, args.cells, out=args.out)
    if args.dense is not None:
        return dense_main(args.dense, args.g0_form, args.out or main_file)
    out = args.out or HERE / "results" / ("plate_states_quick.md" if args.quick
                                          else "plate_states.md")

    def write(rows):
        text = (f"# Vibrated layer: solver beside particles\n\ne = {E}, smooth, layer = "
                f"{LAYER:g}, g = {G:g}, {PERIODS} periods ({PERIODS // 2} averaged), "
                f"{OUTPUTS} outputs a period; solver {CELLS} cells, particles {PARTICLES} "
                f"(seed 3). Command: `python benchmarks/plate_states.py`.\n\n"
                f"{markdown(rows)}\n")
        out.write_text(text)
        print(markdown(rows[-1:]).splitlines()[-1], flush=True)

    # (the rows of f = 1, then 0.5; the file holds those done so far)
    table((5.0, 20.0) if args.quick else GAMMAS, (1.0,) if args.quick else FREQS[::-1],
          progress=write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
