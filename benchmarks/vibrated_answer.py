"""The vibrated layer's answer, model beside particles beside molecular
dynamics: the rows of the benchmark tables at e = 0.9 smooth, layer 10,
g = 1, Gamma = 2, 5, 10, 20 and f = 0.5, 1, collected into one file.

It reruns nothing: the benchmarks keep no JSON, so it parses the markdown
tables they wrote (the section headings and column names below):

- ``results/plate_states.md``: the dilute Euler solver (collapse time) and
  the dilute DSMC (400 particles, seed 3) of the first table; the dense
  Euler solver at phi0 = 0.1, carnahan-starling (packs at t); the Enskog
  DSMC at phi0 = 0.1 (400 particles, 5 seeds, and 1600 particles, 3 seeds,
  at three of the rows), with its three fluidized counts (every output,
  period mean, phase means); the layers of 10, 20 and 40
  monolayers of the Enskog DSMC at Gamma = 10, 20, f = 0.5, all with 25
  particles a shell (0.625 monolayers); the Enskog DSMC's counts against
  the particle number (NSERIES: 400-25600 particles, 16 shells, at
  Gamma = 10, 20, f = 0.5);
- ``results/plate_states_dense_navier-stokes.md``: the dense Navier-Stokes
  solver at phi0 = 0.1, 64 periods, carnahan-starling and torquato;
- ``results/md_plate.md``: molecular dynamics at phi0 = 0.1 (3 seeds).

``python benchmarks/vibrated_answer.py`` prints what it collected;
``--ship`` writes ``expwave/data/vibrated_answer.npz`` (``make report``'s
vibrated_answer.png; tests/test_report_vibrated.py checks it against the
tables).  A missing value is NaN, a state the string of its table.
"""
from __future__ import annotations

import argparse
import json
import pathlib
import re

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
RESULTS = HERE / "results"
SHIP = HERE.parent / "expwave" / "data" / "vibrated_answer.npz"
FORMAT = "expwave.vibrated_answer/1"
GAMMAS = (2.0, 5.0, 10.0, 20.0)
FREQS = (0.5, 1.0)
LAYERS = (10.0, 20.0, 40.0)
LAYER_GAMMAS = (10.0, 20.0)

PLATE = "plate_states.md"
DENSE_NS = "plate_states_dense_navier-stokes.md"
MD = "md_plate.md"
ENSKOG = "## The Enskog particles, phi0 = 0.1, layer 10, 400 particles"
#: (method, file, section heading, {quantity: column}); quantities: end (the
#: model's collapse or packing time), z_cm, fluid (every output), fluid_mean
#: (period mean), fluid_phase (phase means), state
METHODS = (
    ("euler", PLATE, "# Vibrated layer: solver beside particles",
     {"end": "solver: collapse at t (periods)"}),
    ("dsmc", PLATE, "# Vibrated layer: solver beside particles",
     {"z_cm": "particles: z_cm", "fluid": "fluidized", "state": "state"}),
    ("dense_euler", PLATE, "## The dense model, phi0 = 0.1, carnahan-starling",
     {"end": "settles at t (periods)", "state": "state"}),
    ("dense_ns", DENSE_NS, "## phi0 = 0.1, carnahan-starling, 64 periods",
     {"end": "settles at t (periods)", "z_cm": "z_cm", "fluid": "fluidized", "state": "state"}),
    ("dense_ns_torquato", DENSE_NS, "## phi0 = 0.1, torquato, 64 periods",
     {"end": "settles at t (periods)", "z_cm": "z_cm", "fluid": "fluidized", "state": "state"}),
    ("enskog", PLATE, ENSKOG,
     {"z_cm": "z_cm", "fluid": "fluidized (every output)",
      "fluid_mean": "fluidized (period mean)", "fluid_phase": "fluidized (phase means)",
      "state": "states"}),
    ("enskog_1600", PLATE, "## The Enskog particles, phi0 = 0.1, layer 10, 1600 particles",
     {"z_cm": "z_cm", "fluid": "fluidized (every output)",
      "fluid_mean": "fluidized (period mean)", "fluid_phase": "fluidized (phase means)",
      "state": "states"}),
    ("md", MD, "# The vibrated layer by molecular dynamics",
     {"z_cm": "z_cm", "fluid": "fluidized", "fluid_mean": "fluidized (period mean)",
      "fluid_phase": "fluidized (phase means)", "state": "state per seed"}),
)
#: the Enskog DSMC (phi0 = 0.1, layer 10, 16 shells) against the particle
#: number at Gamma = NSERIES_GAMMAS, f = 0.5: (particles, section heading)
NSERIES = tuple((n, f"## The Enskog particles, phi0 = 0.1, layer 10, {n} particles")
                for n in (400, 1600, 3200, 6400, 12800, 25600))
NSERIES_GAMMAS = (10.0, 20.0)
NSERIES_COLUMNS = (("fluid", "fluidized (every output)"), ("fluid_mean", "fluidized (period mean)"),
                   ("fluid_phase", "fluidized (phase means)"),
                   ("phi_phase", "largest phi of a phase mean"), ("z_cm", "z_cm"))
#: the Enskog layers at 25 particles a shell: (L, section heading)
LAYER_SECTIONS = (
    (10.0, ENSKOG),
    (20.0, "## The Enskog particles, phi0 = 0.1, layer 20, 800 particles, 32 bins"),
    (40.0, "## The Enskog particles, phi0 = 0.1, layer 40, 1600 particles, 32 periods, 64 bins"),
)


def table(path, heading: str):
    """(columns, rows) of the first markdown table after the line
    ``heading`` of the file ``path``; rows are lists of cell strings."""
    lines = pathlib.Path(path).read_text().splitlines()
    try:
        i = lines.index(heading)
    except ValueError:
        raise ValueError(f"{path}: no section {heading!r}") from None
    while i < len(lines) and not lines[i].startswith("|"):
        i += 1
    block = []
    while i < len(lines) and lines[i].startswith("|"):
        block.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
        i += 1
    if len(block) < 3:
        raise ValueError(f"{path}: no table under {heading!r}")
    return block[0], block[2:]


def number(cell: str):
    """(value, error) of a cell "v", "v +- e" or "v (periods)"; NaN for
    "-", "none" and the like."""
    m = re.match(r"^\s*(-?[0-9][0-9.eE+-]*)(?:\s*\+-\s*([0-9][0-9.eE+-]*))?", cell)
    if m is None:
        return np.nan, np.nan
    return float(m.group(1)), float(m.group(2)) if m.group(2) else np.nan


def _grid(cols, rows, column: str, as_text: bool):
    """A quantity on the (FREQS, GAMMAS) grid: (values, errors) or strings."""
    ig, jf, k = cols.index("Gamma"), cols.index("f"), cols.index(column)
    val = np.full((len(FREQS), len(GAMMAS)), np.nan)
    err = np.full_like(val, np.nan)
    txt = np.full(val.shape, "", dtype="<U40")
    for r in rows:
        g, f = float(r[ig]), float(r[jf])
        if g in GAMMAS and f in FREQS:
            i, j = FREQS.index(f), GAMMAS.index(g)
            txt[i, j] = r[k]
            val[i, j], err[i, j] = number(r[k])
    return txt if as_text else (val, err)


def collect(results=RESULTS) -> dict:
    """The arrays of the shipped file from the tables in ``results``."""
    results = pathlib.Path(results)
    out = {"gamma": np.array(GAMMAS), "freq": np.array(FREQS)}
    for name, fname, heading, cols_of in METHODS:
        cols, rows = table(results / fname, heading)
        for q, column in cols_of.items():
            if q == "state":
                out[f"{name}_state"] = _grid(cols, rows, column, True)
            else:
                out[f"{name}_{q}"], out[f"{name}_{q}_err"] = _grid(cols, rows, column, False)
    out["layers"] = np.array(LAYERS)
    out["layer_gamma"] = np.array(LAYER_GAMMAS)
    shape = (len(LAYERS), len(LAYER_GAMMAS))
    for q in ("fluid", "fluid_mean", "z_cm"):
        out[f"layer_{q}"], out[f"layer_{q}_err"] = np.full(shape, np.nan), np.full(shape, np.nan)
    for i, (L, heading) in enumerate(LAYER_SECTIONS):
        cols, rows = table(results / PLATE, heading)
        for q, column in (("fluid", "fluidized (every output)"),
                          ("fluid_mean", "fluidized (period mean)"), ("z_cm", "z_cm")):
            v, e = _grid(cols, rows, column, False)
            j = FREQS.index(0.5)
            for k, g in enumerate(LAYER_GAMMAS):
                out[f"layer_{q}"][i, k] = v[j, GAMMAS.index(g)]
                out[f"layer_{q}_err"][i, k] = e[j, GAMMAS.index(g)]
    out.update(_nseries(results))
    return out


def _nseries(results) -> dict:
    """The Enskog counts against the particle number (NaN where a section
    lacks the row or the column)."""
    out = {"nseries_particles": np.array([n for n, _ in NSERIES], dtype=float),
           "nseries_gamma": np.array(NSERIES_GAMMAS)}
    shape = (len(NSERIES), len(NSERIES_GAMMAS))
    j = FREQS.index(0.5)
    for q, column in NSERIES_COLUMNS:
        val, err = np.full(shape, np.nan), np.full(shape, np.nan)
        for i, (_, heading) in enumerate(NSERIES):
            cols, rows = table(results / PLATE, heading)
            if column not in cols:
                continue
            v, e = _grid(cols, rows, column, False)
            for k, g in enumerate(NSERIES_GAMMAS):
                val[i, k], err[i, k] = v[j, GAMMAS.index(g)], e[j, GAMMAS.index(g)]
        out[f"nseries_{q}"], out[f"nseries_{q}_err"] = val, err
    return out


def meta() -> dict:
    return {"format": FORMAT,
            "source": "benchmarks/vibrated_answer.py --ship: the tables of "
                      "benchmarks/results/plate_states.md, plate_states_dense_navier-stokes.md "
                      "and md_plate.md (e = 0.9 smooth, layer 10, g = 1)",
            "sections": {m[0]: f"{m[1]}: {m[2].lstrip('# ')}" for m in METHODS},
            "layer_sections": [f"{PLATE}: {h.lstrip('# ')}" for _, h in LAYER_SECTIONS],
            "nseries_sections": [f"{PLATE}: {h.lstrip('# ')}" for _, h in NSERIES]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ship", action="store_true", help=f"write {SHIP.relative_to(HERE.parent)}")
    args = ap.parse_args(argv)
    d = collect()
    with np.printoptions(precision=3, linewidth=120):
        for k, v in d.items():
            print(k, v.tolist() if v.dtype.kind == "U" else v)
    if args.ship:
        np.savez_compressed(SHIP, meta=json.dumps(meta()), **d)
        print(SHIP)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
