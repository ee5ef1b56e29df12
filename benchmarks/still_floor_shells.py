"""The still floor's mass shells by the particles, for the report's shell
figure (``expwave.report.gravity.shell_figure``, docs/solver.md 9.0, "The
answer: a layer of 10 monolayers released on a floor").

The figure's setting: e = 0.9, smooth spheres, a uniform layer of L = 10
monolayers released at T_0 on a wall in gravity g = 0.1 and 1 (units of
(7)), the shells h = 0.5, 2, 5, 8, the top and the centre of mass. The
model, ``simulate(c, t, layer=10, gravity=g, cells=100)``, stops at its
collapse t_c (the density at the floor beyond 1e6); the particles run to
the same t_c, at OUTPUTS equal steps:

    dsmc(0.9, t=..., layer=10, gravity=g, particles=PARTICLES,
         replicas=REPLICAS, seed=SEED, threads=1)

Shell heights above the floor are column - X interpolated at h between the
bins' mean positions (their errors the bins' X errors, interpolated the
same way); the top is column - front; the centre of mass potential/(g L).
Errors are the standard errors over replicas.

``python benchmarks/still_floor_shells.py`` writes
``benchmarks/results/still_floor_shells.md`` (a few seconds of CPU);
``--ship`` also writes ``expwave/data/still_floor_particles.npz`` from that
table (what the report draws; ``tests/test_report_shells.py`` checks that the
two agree).
"""
from __future__ import annotations

import argparse
import json
import pathlib
import re
import sys
import time
import warnings

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import expwave as ew  # noqa: E402

E, BETA, KAPPA, LAYER = 0.9, -1.0, 0.4, 10.0
GRAVITY = (0.1, 1.0)
SHELLS = (0.5, 2.0, 5.0, 8.0)
PARTICLES, REPLICAS, SEED, OUTPUTS, CELLS = 6400, 8, 1, 24, 100
RESULTS = HERE / "results" / "still_floor_shells.md"
SHIP = HERE.parent / "expwave" / "data" / "still_floor_particles.npz"
FORMAT = "expwave.still_floor_particles/1"
COMMAND = "python benchmarks/still_floor_shells.py"
#: the table's quantities: (key, column name)
COLUMNS = tuple((f"shell_{j}", f"h = {h:g}") for j, h in enumerate(SHELLS)) + (
    ("top", "top"), ("z_cm", "centre of mass"))


def model_collapse(g: float) -> float:
    """The model's collapse time, as the report's figure runs it."""
    t_end = min(1.2 * 3.0 / g + 5.0, 12.0 / g ** 0.5)
    t = np.linspace(t_end / 400, t_end, 400)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ew.DensityWarning)
        sol = ew.simulate(ew.coefficients(E, BETA, KAPPA), t, layer=LAYER, gravity=g,
                          cells=CELLS)
    return float(sol.info.get("collapse", {}).get("t", t_end))


def particle_rows(g: float, t_c: float) -> dict:
    """The particles' shells, top and centre of mass at OUTPUTS times to t_c."""
    t = np.linspace(0.0, t_c, OUTPUTS + 1)[1:]
    c0 = time.process_time()
    s = ew.dsmc(E, beta=BETA, kappa=KAPPA, t=t, layer=LAYER, gravity=g, particles=PARTICLES,
                replicas=REPLICAS, seed=SEED, threads=1, max_collisions=10 ** 10)
    cpu = time.process_time() - c0
    col = s.params["column"]
    out = {"t": s.t.copy(), "cpu": cpu}
    for j, h in enumerate(SHELLS):
        out[f"shell_{j}"] = np.array([col - np.interp(h, s.h, x) for x in s.X])
        out[f"shell_{j}_err"] = np.array([np.interp(h, s.h, e) for e in s.X_err])
    out["top"], out["top_err"] = col - s.front, s.front_err.copy()
    out["z_cm"] = s.potential / (g * LAYER)
    out["z_cm_err"] = s.potential_err / (g * LAYER)
    return out


def markdown(runs) -> str:
    """The table of every g: one row an output time."""
    text = [f"# The still floor's mass shells by the particles\n\n`dsmc({E}, t, layer="
            f"{LAYER:g}, gravity=g, particles={PARTICLES}, replicas={REPLICAS}, seed={SEED}, "
            f"threads=1)`, smooth spheres, released at T_0 on a wall; {OUTPUTS} equal steps to "
            f"the model's collapse t_c (`simulate(c, t, layer={LAYER:g}, gravity=g, cells="
            f"{CELLS})`). Heights above the floor (units of (7)), +- the standard error over "
            f"the replicas. Command: `{COMMAND}`.\n"]
    for g, (t_c, r) in runs.items():
        head = "| t | " + " | ".join(c for _, c in COLUMNS) + " |"
        lines = [f"## g = {g:g}\n", f"Model collapse t_c = {t_c!r}; CPU {r['cpu']:.1f} s.\n",
                 head, "|" + " --- |" * (len(COLUMNS) + 1)]
        for i, t in enumerate(r["t"]):
            cells = " | ".join(f"{r[k][i]:.6g} +- {r[k + '_err'][i]:.3g}" for k, _ in COLUMNS)
            lines.append(f"| {t:.6g} | {cells} |")
        text.append("\n".join(lines) + "\n")
    return "\n".join(text)


def collect(path=RESULTS) -> dict:
    """The shipped arrays, parsed from the table at ``path``."""
    text = pathlib.Path(path).read_text()
    out = {"gravity": np.array(GRAVITY), "shells": np.array(SHELLS),
           "closure": np.array([E, BETA, KAPPA]), "layer": np.array(LAYER),
           "collapse": np.full(len(GRAVITY), np.nan)}
    for i, g in enumerate(GRAVITY):
        part = text.split(f"## g = {g:g}\n", 1)[1].split("\n## ", 1)[0]
        out["collapse"][i] = float(re.search(r"t_c = ([0-9.eE+-]+);", part).group(1))
        rows = [ln.strip().strip("|").split("|") for ln in part.splitlines()
                if ln.startswith("| ") and not ln.startswith(("| t ", "| ---"))]
        out[f"t_{i}"] = np.array([float(r[0]) for r in rows])
        for k, (key, _) in enumerate(COLUMNS):
            v = [r[k + 1].split("+-") for r in rows]
            out[f"{key}_{i}"] = np.array([float(a) for a, _ in v])
            out[f"{key}_err_{i}"] = np.array([float(b) for _, b in v])
    return out


def meta() -> dict:
    return {"format": FORMAT, "source": f"{COMMAND} --ship: benchmarks/results/"
            f"still_floor_shells.md (dsmc, e = {E} smooth, layer {LAYER:g}, {PARTICLES} "
            f"particles, {REPLICAS} replicas)"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ship", action="store_true", help=f"also write {SHIP.name}")
    args = ap.parse_args(argv)
    runs = {}
    for g in GRAVITY:
        t_c = model_collapse(g)
        runs[g] = (t_c, particle_rows(g, t_c))
    RESULTS.write_text(markdown(runs))
    print(RESULTS)
    if args.ship:
        np.savez_compressed(SHIP, meta=json.dumps(meta()), **collect())
        print(SHIP)
    return 0


if __name__ == "__main__":
    sys.exit(main())
