"""The rule table of the model choice, and the pure function that applies it.

Each row of :data:`RULES` names a model (an adapter of ``_adapters.py``),
when it applies at an output time, and its stated error there *before* it
runs (the prior): a bound, or an estimate where it says so. The rows are in
order of cost, cheapest first. :func:`choose` applies the table to
(scene, times, rtol) and returns a :class:`Plan`: for every output time the
candidate models in the order in which they are to be tried. It runs
nothing. ``docs/scenes.md`` contains :func:`rules_markdown` verbatim (a test
checks it). Adding a model is one adapter (``register``) and one row here.

Every constant below is set by a measurement; docs/scenes.md gives the
tables and the commands (benchmarks/scene_thresholds.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Dict, List, Tuple

import numpy as np

from ..solver import RTOL_RANGE as _SOLVER_RTOL_RANGE

__all__ = ["Rule", "RULES", "Plan", "choose", "rules_markdown", "RTOL_RANGE",
           "C_COMPOSITE", "K_HYDRO", "K_ROUGH", "DSMC_BIAS", "ROUNDING", "DENSE_CHECKED_MAX",
           "DENSE_PARTICLES", "DENSE_PARTICLES_MAX", "dense_particle_distance",
           "SOLVER_MODELS", "MODEL_K", "model_k", "FLOOR_K", "DENSE_FLOOR_K",
           "DENSE_FLOOR_MAX", "MEASURED_MODELS", "DENSE_NS_K", "DENSE_NS_FLOOR_K",
           "DENSE_NS", "PLATE_STATE"]

#: Accepted rtol of Scene.solve: the range of ``simulate(..., rtol=)``,
#: exported by the core (EW_SOLVER_RTOL_MIN/MAX).
RTOL_RANGE = _SOLVER_RTOL_RANGE

#: Composite formula: relative error of its kinetic energy against the model
#: (8) is at most C_COMPOSITE (tau - 1) (measured maximum 0.531 over
#: gamma in [1.01, 5/3], tau - 1 in [1e-4, 1]; rounded up).
C_COMPOSITE = 0.55
#: Hydrodynamics against the particle gas: the model's error in the kinetic
#: energy is estimated as K_HYDRO sqrt(Kn) for smooth spheres (the DSMC's
#: measured deficits over sqrt(Kn) lie in 0.35-0.58 at Kn from 0.011 to 0.2,
#: docs/scenes.md) and K_ROUGH sqrt(Kn) for rough spheres, whose rotational
#: partition departs from the closure's theta_0 (one measured scene: 0.85).
K_HYDRO = 0.6
K_ROUGH = 0.9
#: The continuum models of the solver's options: model name ->
#: (``simulate(transport=)``, ``simulate(rotation=)``).
SOLVER_MODELS = {
    "solver": ("euler", "locked"),
    "relaxing": ("euler", "relaxing"),
    "navier-stokes": ("navier-stokes", "locked"),
    "navier-stokes-relaxing": ("navier-stokes", "relaxing"),
}
#: The continuum models with a K of their own on a floor in gravity (FLOOR_K,
#: DENSE_FLOOR_K): hydro_error of an answer is asked with its model's name.
MEASURED_MODELS = tuple(SOLVER_MODELS) + ("dense",)
#: The key of the dense Navier-Stokes model's measured distance
#: (DENSE_NS_K, DENSE_NS_FLOOR_K): the model "navier-stokes" of a dense
#: scene (Scene.dense_applies) is the dense solver with
#: ``transport="navier-stokes"``, and its hydro_error is asked with this.
DENSE_NS = "dense-navier-stokes"
#: The measured distance of the new continuum models from the particle gas:
#: |KE/KE_particles - 1| <= K sqrt(Kn) at every stored particle measurement
#: of its class, (K smooth, K rough), each the largest measured
#: (|d| + 2 se)/sqrt(Kn) rounded up to 0.05 (benchmarks/scene_thresholds.py
#: --models; docs/scenes.md, table 3). None would mean not measured (a
#: combination the solver refuses): no stated error against the particles,
#: never taken by the automatic choice. Relaxing smooth spheres are the
#: locked run bit for bit: K_HYDRO; Navier-Stokes with relaxing rotation is,
#: for smooth spheres, the locked Navier-Stokes run bit for bit (0.4 both).
MODEL_K = {
    "relaxing": (K_HYDRO, 0.75),
    "navier-stokes": (0.4, 0.25),
    "navier-stokes-relaxing": (0.4, 0.2),
}
#: The measured distance of the solver's models from the dilute particles
#: on a floor in gravity (a layer of 10 monolayers at g = 1 and 0.1 in the
#: units of (7), before the models' collapse: benchmarks/scene_floor.py,
#: benchmarks/results/scene_floor.md, docs/scenes.md section 5, "The floor
#: models' measured accuracy"): |KE/KE_particles - 1| <= K sqrt(Kn), Kn the
#: scene's (Scene.knudsen), (K smooth, K rough), each the largest measured
#: (|d| + 2 se)/sqrt(Kn) rounded up to 0.05. On a floor in gravity these
#: replace K_HYDRO, K_ROUGH and MODEL_K (model_k(floor=True)).
FLOOR_K = {
    "solver": (0.8, 1.3),
    "relaxing": (0.8, 0.75),
    "navier-stokes": (0.2, 0.35),
    "navier-stokes-relaxing": (0.2, 0.25),
}
#: The dense (Enskog) solver on a floor in gravity against the Enskog
#: particles on the same floor (dsmc(solid_fraction=)), measured like
#: FLOOR_K at e = 0.9 smooth and (0.9, 0.5) rough, phi0 = 0.1 and 0.2 (same
#: benchmark): (K smooth, K rough); None would mean not measured (stated
#: error inf, never taken by the automatic choice). On a floor it is the
#: dense model's whole measured distance (dense_error adds nothing there).
DENSE_FLOOR_K = (0.8, 1.45)
#: The dense Navier-Stokes model (``simulate(c, t, solid_fraction=phi0,
#: transport="navier-stokes")``) against the Enskog particles of the
#: expansion, benchmarks/results/dense_ns_expansion.md (e = 0.9 smooth,
#: phi0 = 0.05-0.4, tau = 10 and 30): the largest (|d| + 2 se)/sqrt(Kn),
#: Kn the scene's (Scene.knudsen, that of the dilute h_m), rounded up to
#: 0.05, (K smooth, K rough). Rough spheres: None, not measured (the solver
#: refuses them: the dense transport coefficients are those of smooth
#: spheres), so never taken. The whole measured distance of the model: no
#: dense_error is added.
DENSE_NS_K = (0.3, None)
#: The same on a floor in gravity, measured like DENSE_FLOOR_K (smooth,
#: phi0 = 0.1 and 0.2, benchmarks/scene_floor.py, the rows
#: ``dense-navier-stokes`` of benchmarks/results/scene_floor.md).
DENSE_NS_FLOOR_K = (0.2, None)
#: The largest solid fraction at which DENSE_FLOOR_K was measured; the
#: dense floor applies up to DENSE_CHECKED_MAX, beyond this with a
#: DensityWarning (an extrapolation).
DENSE_FLOOR_MAX = 0.2
#: The criterion of a plate run's state (docs/solver.md 14.1,
#: benchmarks/plate_states.py): "period 1" where r_1 <= PLATE_STATE[0] s
#: (s the rms of the centre of mass about its mean over the window), else
#: "period m" for the smallest m in (2, 3) with r_m <= PLATE_STATE[1] r_1.
PLATE_STATE = (0.25, 0.5)
#: Relative bias of the particle simulation from its finite particle number
#: (docs/dsmc.md: about 1 % at the default density): the floor of its error.
DSMC_BIAS = 0.01
#: The dense solver was checked (its exact rarefaction at delta = 0,
#: docs/solver.md, "The dense gas") at phi0 = 0.05, 0.2, 0.3 and 0.4; the
#: rule "dense" applies up to it, DensityWarning above.
DENSE_CHECKED_MAX = 0.4
#: The dense model against the dense (Enskog) particles of the expansion,
#: benchmarks/results/dense_particles.md (benchmarks/dense_particles.py,
#: 8 replicas, e = 0.9): per closure, (phi0, KE particles/model at tau = 10,
#: its standard error). phi0 = 0 is the dilute gas of both. Checked up to
#: DENSE_PARTICLES_MAX; DensityWarning above.
DENSE_PARTICLES = {
    "smooth": ((0.0, 0.898, 0.011), (0.05, 0.922, 0.011), (0.1, 0.936, 0.013),
               (0.2, 0.966, 0.013), (0.3, 0.959, 0.014), (0.4, 0.977, 0.012)),
    "rough": ((0.0, 0.643, 0.011), (0.05, 0.690, 0.011), (0.1, 0.690, 0.006),
              (0.2, 0.685, 0.014), (0.3, 0.692, 0.014), (0.4, 0.669, 0.011)),
}
DENSE_PARTICLES_MAX = 0.4


def dense_particle_distance(phi, rough=False) -> float:
    """The measured distance of the dense model from the dense particles
    beyond the dilute gas's (which hydro_error holds): |r(phi)/r(0) - 1| +
    2 standard errors, r the KE ratio of :data:`DENSE_PARTICLES` at
    tau = 10, linear in phi0 between the measured points and 0 at phi0 = 0;
    beyond DENSE_PARTICLES_MAX the largest measured value (an
    extrapolation). An estimate, not a bound (docs/scenes.md)."""
    rows = DENSE_PARTICLES["rough" if rough else "smooth"]
    _, r0, s0 = rows[0]
    x = [0.0] + [p for p, _, _ in rows[1:]]
    d = [0.0] + [abs(r / r0 - 1.0) + 2.0 * math.hypot(s, s0) / r0 for _, r, s in rows[1:]]
    if phi > DENSE_PARTICLES_MAX:
        return max(d)
    return float(np.interp(phi, x, d))
#: Relative rounding error of the closed forms.
ROUNDING = 8.0 * np.finfo(float).eps


def _half_space_holds(scene, td):
    """True where the half-space solution is that of the scene (before the
    head reaches a finite layer's bottom), and there is no plate."""
    return (np.asarray(td) <= scene.t_bottom) & _no_plate(scene, td)


def _no_plate(scene, td):
    """Only the particles have a vibrating floor."""
    return np.full(np.shape(td), scene.plate is None)


def _never(scene, td):
    return np.zeros(np.shape(td), dtype=bool)


def _always(scene, td):
    return np.ones(np.shape(td), dtype=bool)


@dataclass(frozen=True)
class Rule:
    """One row of the rule table.

    ``applies(scene, td)`` and ``prior(scene, td, rtol)`` take the
    dimensionless output times (an array) and give, per time, whether the
    model can answer there and its stated relative error of the kinetic
    energy against the particle gas before it runs. The texts are the docs'.
    """

    model: str
    applies: Callable
    prior: Callable
    when: str
    error: str


#: The continuum models that solve the model (8) itself.
_MODEL8 = ("exact", "composite", "solver", "dense")


def model_k(model, rough, floor=False):
    """K of the distance K sqrt(Kn) of a continuum model from the particle
    gas: MODEL_K for the new solver models (inf where not measured), else
    K_HYDRO or K_ROUGH, the model (8)'s (model None, or a model that
    solves it: exact, composite, solver, dense). On a floor in gravity
    (``floor``) the solver models' and the dense model's FLOOR_K and
    DENSE_FLOOR_K (inf where not measured); DENSE_NS (the dense
    Navier-Stokes model) DENSE_NS_K, on a floor DENSE_NS_FLOOR_K (inf for
    rough spheres, not measured); the closed forms, which leave
    gravity out, keep the model (8)'s K (their gravity_error is apart)."""
    if model is not None and not isinstance(model, str):
        raise TypeError(f"model must be None or a model name, not {type(model).__name__}")
    known = _MODEL8 + tuple(MODEL_K) + (DENSE_NS,)
    if model is not None and model not in known:
        raise ValueError(f"model must be None or one of {known} (a continuum model), "
                         f"got {model!r}")
    measured = (dict(FLOOR_K, dense=DENSE_FLOOR_K, **{DENSE_NS: DENSE_NS_FLOOR_K}) if floor
                else dict(MODEL_K, **{DENSE_NS: DENSE_NS_K}))
    if model in measured:
        k = measured[model][1 if rough else 0]
        return math.inf if k is None else k
    return K_ROUGH if rough else K_HYDRO


def _solver_model_applies(name):
    """A model of the solver's options applies where the solver accepts the
    combination for the scene's closure (Scene.model_refusal: a run-time
    answer, not a list; on a floor in gravity with the scene's layer and
    gravity, where its distance is FLOOR_K's), without a plate."""
    def applies(scene, td):
        ok = scene.plate is None and scene.model_refusal(name) is None
        return np.full(np.shape(td), ok)
    return applies


def _distance(scene, td, model):
    """The measured distance from the particles plus density_error (none
    for the dense models, whose distance is from the Enskog particles:
    the dense Navier-Stokes model's whole, the dense Euler's beside
    dense_error)."""
    if model == "dense":
        return np.asarray(scene.hydro_error(td, model) + scene.dense_error(td), dtype=float)
    dense = model == "navier-stokes" and scene.dense_ns
    return np.asarray(scene.hydro_error(td, model) + (0.0 if dense else _dilute(scene, td)),
                      dtype=float)


def _solver_model_prior(name):
    """rtol + the measured distance + density_error where that is below
    rtol and the same sum of no cheaper available solver model is; inf
    elsewhere. So the cheapest solver model whose measured distance meets
    rtol is the one tried, and a new model is never a fallback where none
    does. In a dense scene the dense (Euler) solver is one of the cheaper
    ones, and "navier-stokes" is the dense Navier-Stokes model, with
    DENSE_NS_K (DENSE_NS_FLOOR_K) and no density_error."""
    cheaper = list(SOLVER_MODELS)[:list(SOLVER_MODELS).index(name)]

    def prior(scene, td, rtol):
        d = _distance(scene, td, name)
        ok = d < rtol
        for m in cheaper + (["dense"] if scene.dense_applies and scene.plate is None else []):
            if m in ("solver", "dense") or scene.model_refusal(m) is None:
                ok &= ~(_distance(scene, td, m) < rtol)
        return np.where(ok, rtol + d, math.inf)
    return prior


def _solver_model_row(name, when, dense=""):
    return Rule(name, _solver_model_applies(name), _solver_model_prior(name),
                when, "its own estimate, rtol before the run (`simulate(rtol=)`) + its measured "
                "distance from the particles K sqrt(Kn) (`MODEL_K`, table 3; on a floor in "
                "gravity `FLOOR_K`, table 4; an estimate; inf where not measured) + "
                "density_error (an estimate)" + dense + "; tried only where that distance and "
                "density_error are below rtol and those of every cheaper solver model are not")


def _dilute(scene, td):
    """The density error of a dilute model (docs/scenes.md)."""
    return scene.density_error(td)


def _particles_density(scene, td):
    """The density error of the particles: none where they are the Enskog
    ones (a dense layer on a still floor or the plate, Scene.dense_particles),
    else a dilute model's."""
    return np.zeros(np.shape(td)) if scene.dense_particles else _dilute(scene, td)


def _closed_prior(scene, td):
    """What every closed form adds to its own error: hydrodynamics, density
    and, on a floor, gravity, which the closed forms leave out."""
    return scene.hydro_error(td) + _dilute(scene, td) + scene.gravity_error(td)


RULES: Tuple[Rule, ...] = (
    Rule("exact",
         lambda s, td: (s.delta == 0.0) & _half_space_holds(s, td),
         lambda s, td, rtol: ROUNDING + _closed_prior(s, td),
         "delta = 0, before the head reaches a layer's bottom",
         "rounding (8 eps, a bound) + hydro_error + density_error + gravity_error (estimates)"),
    Rule("table", _never, lambda s, td, rtol: np.full(np.shape(td), math.inf),
         "never at a finite time (terminal quantities only: every result's `terminal`)",
         "-"),
    Rule("composite",
         lambda s, td: (s.delta > 0.0) & _half_space_holds(s, td),
         lambda s, td, rtol: C_COMPOSITE * s.delta * np.asarray(td) + _closed_prior(s, td),
         "delta > 0, before the head reaches a layer's bottom",
         "0.55 (tau - 1) (a measured bound for tau - 1 <= 1) + hydro_error + density_error + "
         "gravity_error (estimates)"),
    Rule("solver", _no_plate,
         lambda s, td, rtol: rtol + s.hydro_error(td, "solver") + _dilute(s, td),
         "no plate; dilute (a finite layer past its bottom time, or on a floor in gravity: "
         "`simulate(layer=, bottom=, gravity=)`)",
         "its own estimate, rtol before the run (`simulate(rtol=)`) + hydro_error (on a "
         "floor in gravity its measured distance `FLOOR_K` sqrt(Kn)) + density_error "
         "(estimates)"),
    Rule("dense",
         lambda s, td: np.full(np.shape(td), s.dense_applies) & _no_plate(s, td),
         lambda s, td, rtol: rtol + s.hydro_error(td, "dense") + s.dense_error(td),
         "the half space, or a layer on a still floor in gravity, at solid fraction up to 0.4 "
         "with a density correction above 3 % (`simulate(solid_fraction=, e=)`, on a floor "
         "with `layer=, gravity=`)",
         "its own estimate, rtol before the run + hydro_error + dense_error, its measured "
         "distance from the dense particles beyond the dilute one (estimates; Enskog theory "
         "itself unchecked); on a floor hydro_error is its measured distance from the Enskog "
         "particles there, `DENSE_FLOOR_K` sqrt(Kn), and dense_error 0"),
    _solver_model_row("relaxing", "the solver accepts it (`simulate(rotation=\"relaxing\")`, "
                      "T_rot a field); no plate"),
    _solver_model_row("navier-stokes", "the solver accepts it (`simulate(transport="
                      "\"navier-stokes\")`; in a dense scene, where `dense` applies, the dense "
                      "Navier-Stokes model `simulate(solid_fraction=, transport="
                      "\"navier-stokes\")`, smooth spheres only); no plate",
                      "; in a dense scene its measured distance from the Enskog particles, "
                      "`DENSE_NS_K` sqrt(Kn) (on a floor `DENSE_NS_FLOOR_K`), and no "
                      "density_error, the dense solver among the cheaper models"),
    _solver_model_row("navier-stokes-relaxing", "the solver accepts it (`simulate(transport="
                      "\"navier-stokes\", rotation=\"relaxing\")`); no plate"),
    Rule("dsmc", _always,
         lambda s, td, rtol: DSMC_BIAS + _particles_density(s, td),
         "always (`dsmc(layer=, bottom=, gravity=, plate=)`); dilute, but the Enskog "
         "particles (`dsmc(solid_fraction=)`) for a dense layer on a floor in gravity, "
         "still or the plate",
         "2 standard errors (measured) + the 1 % particle-number bias (before the run the "
         "bias alone) + density_error (an estimate; none for the Enskog particles)"),
)


@dataclass
class Plan:
    """Per output time, the models to try in order, with their priors.

    ``order[k]`` is a list of (model, prior) for time k; ``notes`` say why.
    """

    td: np.ndarray
    rtol: float
    order: List[List[Tuple[str, float]]]
    notes: List[str]


def _candidates(scene, td, rtol, rules, available) -> Dict[str, np.ndarray]:
    """model -> prior per time (inf where the model does not apply)."""
    out = {}
    for r in rules:
        if r.model not in available:
            continue
        ok = np.asarray(r.applies(scene, td), dtype=bool) & np.ones(td.shape, dtype=bool)
        prior = np.broadcast_to(np.asarray(r.prior(scene, td, rtol), dtype=float), td.shape)
        out[r.model] = np.where(ok, prior, math.inf)
    return out


def _absorb(first, pri, rtol, cost, notes):
    """A model that runs to a time anyway answers the earlier times it meets
    rtol at: one run instead of two, and one model along the history."""
    n = len(first)
    for m in sorted({f for f in first if f is not None}, key=cost.get, reverse=True):
        last = max(k for k in range(n) if first[k] == m)
        moved = [k for k in range(last) if first[k] not in (None, m)
                 and cost[first[k]] < cost[m] and pri[m][k] <= rtol]
        for k in moved:
            first[k] = m
        if moved:
            notes.append(f"{m} runs to output {last + 1} anyway and meets rtol a priori at "
                         f"outputs {', '.join(str(k + 1) for k in moved)}: it answers them too")
    return first


def choose(scene, td, rtol, rules=None, available=None) -> Plan:
    """The plan for output times td (dimensionless, increasing) at rtol.

    Per time: the cheapest model whose prior meets rtol comes first (then
    :func:`_absorb`), then the others by prior; where none meets rtol, all by
    prior, smallest first. The caller runs them in that order until a
    model's stated error meets rtol, and otherwise keeps the smallest.
    """
    rules = RULES if rules is None else rules
    names = [r.model for r in rules]
    available = names if available is None else [m for m in names if m in available]
    cost = {m: i for i, m in enumerate(names)}
    td = np.atleast_1d(np.asarray(td, dtype=float))
    pri = _candidates(scene, td, rtol, rules, available)
    if not pri:
        raise ValueError("no model is registered for the rule table")
    notes, first = [], []
    missing = [m for m in names if m not in available]
    if missing:
        notes.append(f"rows of the rule table without a registered adapter, not considered: "
                     f"{', '.join(missing)}")
    for k in range(td.size):
        ok = [m for m in pri if pri[m][k] <= rtol]
        first.append(min(ok, key=cost.get) if ok else None)
    first = _absorb(first, pri, rtol, cost, notes)
    order = []
    for k in range(td.size):
        rest = sorted((m for m in pri if math.isfinite(pri[m][k]) and m != first[k]),
                      key=lambda m: (pri[m][k], cost[m]))
        head = [first[k]] if first[k] is not None else []
        order.append([(m, float(pri[m][k])) for m in head + rest])
        if not order[-1]:
            raise ValueError(f"no registered model applies at output {k + 1}")
    contested = [k + 1 for k in range(td.size) if first[k] is None]
    if contested:
        notes.append(f"no model meets rtol = {rtol:g} a priori at outputs "
                     f"{', '.join(map(str, contested))}: each is tried, smallest prior first, "
                     "and the smallest stated error answers")
    return Plan(td=td, rtol=rtol, order=order, notes=notes)


def rules_markdown(rules=None) -> str:
    """The rule table as the markdown of docs/scenes.md."""
    rules = RULES if rules is None else rules
    lines = ["| cost | model | applies at an output time | stated error (KE, relative, against "
             "the particle gas) |", "| --- | --- | --- | --- |"]
    for i, r in enumerate(rules, 1):
        lines.append(f"| {i} | `{r.model}` | {r.when} | {r.error} |")
    return "\n".join(lines)
