"""Event-driven molecular dynamics of inelastic rough hard spheres.

The expansion of a column of spheres into vacuum (:func:`md`, the particle
dynamics the paper's section 5 asks for) and the homogeneous state of a
dense or dilute granular gas in a periodic cubic box
(:func:`md_homogeneous`), with the collision rule of the closure and the particle simulation
(``docs/closure.md``: normal restitution e, tangential restitution beta,
reduced moment of inertia kappa) and no assumption on the velocity
distribution or the pair structure: unlike the DSMC, positions are exact and
the gas may be dense.  The C core is in ``csrc/md/``; the method (event
queue, prediction, TC model) and its checks are in ``docs/md.md``.

Units of :func:`md_homogeneous`: the sphere diameter sigma = 1, the mass
m = 1 and the initial translational temperature T_tr0 (the variance of one
velocity component), so time is in sigma sqrt(m / T_tr0) and pressure in
T_tr0 / sigma^3.  :func:`md` answers in the units of (7), as
:func:`expwave.dsmc`.  Every default and limit here comes from the core
(``_core.MD_DEFAULTS``, ``_core.MD_LIMITS``, ``_core.MD_BOTTOMS``).
"""
from __future__ import annotations

import math
import operator
import warnings
from dataclasses import dataclass, field, fields
import numpy as np

from . import _core
from .dsmc import ParticleSolution
from .dsmc import _Runner, _assemble as _particles_assemble, _check_memory, _closure, _column, _head
from .dsmc import _max_collisions, _replica_states, _threads
from ._seeds import child_state, resolve_seed
from ._stats import mean_sem
from ._validate import as_choice, as_count, as_real_array, as_real_scalar, check_memory
from ._validate import check_range, output_times, plate_pair
from .coefficients import KAPPA_SOLID_SPHERE, coefficients
from .dense import g0 as _g0
from .errors import ClosureWarning

__all__ = ["md", "MDSolution", "md_homogeneous", "MDHomogeneous", "DEFAULT_PARTICLES",
           "DEFAULT_T_C", "DEFAULT_WIDTH"]

_DEFAULTS = _core.MD_DEFAULTS
_LIMITS = _core.MD_LIMITS

#: Default number of spheres.
DEFAULT_PARTICLES = _DEFAULTS["particles"]
#: Default TC-model time t_c (0: off).
DEFAULT_T_C = _DEFAULTS["t_c"]
#: Default side of the column's cross-section in sigma: 400 particles per
#: unit of h, the DSMC's default density.
DEFAULT_WIDTH = _DEFAULTS["width"]
_BOTTOMS = _core.MD_BOTTOMS
#: Particles per output bin of the column (the DSMC's default).
_BIN = _DEFAULTS["bin_particles"]


@dataclass
class MDHomogeneous:
    """The outputs of :func:`md_homogeneous`, one entry per output time.

    Attributes
    ----------
    t, T_tr, T_rot, a2 : ndarray
        Output times, translational and rotational temperatures and the
        kurtosis a_2 = (3/5) <c^4>/<c^2>^2 - 1 of the velocities.
    energy : ndarray
        Total kinetic energy sum (1/2)|v|^2 + (1/2) kappa |W|^2.
    pressure, Z : ndarray
        The pressure (kinetic plus collisional virial) and the
        compressibility P / (n T_tr), each a time average over the interval
        since the previous output (from t = 0 for the first).
    pressure_mean, pressure_sem, Z_mean, Z_sem : float
        Mean over the outputs weighted by their intervals and its standard
        error, the outputs taken as independent blocks (NaN for one output).
    collisions, elastic, events : ndarray of int
        Collisions since t = 0, those the TC model made elastic, and all
        events (collisions, cell crossings, stale predictions).
    min_distance : ndarray
        The smallest pair distance at each output (``check_overlap=True``;
        NaN otherwise).
    pair_normal, pair_speed, pair_tangential, pair_cm : ndarray
        The colliding pairs of each output interval (``docs/md.md``,
        "Correlations and clusters"): with g = v_j - v_i and n the unit
        normal just before a collision and T = T_tr at its time,
        sum (g.n)^2 / sum 4 T, <|g.n|> / sqrt(pi <T>) (means over the
        interval's collisions),
        sum |g - (g.n) n|^2 / sum 4 T and sum ((v_i + v_j).n)^2 / sum 2 T
        over the interval's collisions.  Each is 1 under molecular chaos in
        a Maxwellian gas; NaN for an interval without collisions.
    pair_collisions : ndarray of int
        Collisions in each interval (the pairs those sums run over).
    cluster : ndarray
        Clustering index at each output: s^2 / mean of the occupation of
        the m^3 cubes of side ``box / cluster_cells`` (s^2 their sample
        variance): 1 in expectation for independent uniform positions,
        below 1 for the excluded volume of an equilibrium fluid, above 1
        once clusters form.  NaN for m < 2.
    cluster_cells : int
        m, floor(box / ``MD_DEFAULTS['cluster_cell']``) (4 sigma), at most
        the cell list's cells per side.
    box, density : float
        Box side L and number density N / L^3.
    seconds : float
        Wall-clock seconds of the run.
    params : dict
        The arguments, with the resolved seed.
    state : dict or None
        With ``state=True``: the spheres at the last output time, ``{"r",
        "v", "W"}``, each an (N, 3) array in the units of the run (sigma = 1,
        velocities in sqrt(T_tr0)): positions folded into [0, box)^3,
        velocities and surface velocities W = (sigma/2) w (so that
        ``energy[-1]`` is sum (1/2)|v|^2 + (1/2) kappa |W|^2 over the rows).
        The rows are in the core's numbering at that time (the spheres in
        the order of their cells at its last renumbering, not their initial
        labels); r, v and W of one row belong to one sphere.  None otherwise.
    """
    t: np.ndarray
    T_tr: np.ndarray
    T_rot: np.ndarray
    a2: np.ndarray
    energy: np.ndarray
    pressure: np.ndarray
    Z: np.ndarray
    collisions: np.ndarray
    elastic: np.ndarray
    events: np.ndarray
    min_distance: np.ndarray
    pair_normal: np.ndarray
    pair_speed: np.ndarray
    pair_tangential: np.ndarray
    pair_cm: np.ndarray
    pair_collisions: np.ndarray
    cluster: np.ndarray
    cluster_cells: int
    pressure_mean: float
    pressure_sem: float
    Z_mean: float
    Z_sem: float
    box: float
    density: float
    seconds: float
    params: dict = field(default_factory=dict)
    state: dict | None = None


def _weighted_mean_sem(x, w):
    """Mean of x weighted by w and its standard error over the blocks."""
    x, w = np.asarray(x, float), np.asarray(w, float)
    mean = float(np.sum(w * x) / np.sum(w))
    if x.size < 2:
        return mean, math.nan
    wn = w / np.sum(w)
    neff = 1.0 / np.sum(wn * wn)
    var = float(np.sum(wn * (x - mean) ** 2)) * neff / (neff - 1.0)
    return mean, math.sqrt(var / neff)


def _count(value, name, lo, hi):
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer, not bool")
    try:
        n = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer, not {type(value).__name__}") from None
    if not lo <= n <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi}], got {n}")
    return n


def _check_rule(e, beta, kappa):
    e = as_real_scalar(e, "e")
    beta = as_real_scalar(beta, "beta")
    kappa = as_real_scalar(kappa, "kappa")
    check_range(np.asarray(e), "e", 0.0, 1.0, lo_open=True)
    check_range(np.asarray(beta), "beta", -1.0, 1.0)
    check_range(np.asarray(kappa), "kappa", _LIMITS["kappa_min"], _LIMITS["kappa_max"])
    return e, beta, kappa


def _check_times(t):
    tt = as_real_array(t, "t")
    if tt.ndim != 1 or tt.size == 0:
        raise ValueError(f"t must be a non-empty 1-D array of output times, got shape {tt.shape}")
    check_range(tt, "t", 0.0, 1e300, lo_open=True)
    if np.any(np.diff(tt) <= 0):
        raise ValueError("t must be strictly increasing")
    return np.ascontiguousarray(tt)


def _progress(t_end, progress):
    if not progress:
        return None, None
    from tqdm.auto import tqdm
    bar = tqdm(total=t_end, desc="expwave.md_homogeneous", unit="t",
               bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} [{elapsed}<{remaining}]")

    def monitor(t, collisions):
        bar.update(max(t, 0.0) - bar.n)
    return bar, monitor


def md_homogeneous(e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, t=None, *, solid_fraction,
                   particles=DEFAULT_PARTICLES, seed=None, t_c=DEFAULT_T_C,
                   theta0=None, equilibrate=_DEFAULTS["equilibrate"],
                   max_collisions=None, check_overlap=False, progress=False,
                   memory=None, cluster_cell=_DEFAULTS["cluster_cell"],
                   state=False) -> MDHomogeneous:
    """Molecular dynamics of N hard spheres in a periodic box.

    The spheres start at non-overlapping random positions (random
    sequential addition up to ``MD_LIMITS['rsa_max']``, an FCC lattice
    above) with Maxwellian velocities at T_tr = 1 and, for rough spheres,
    rotations at T_rot = theta0; ``equilibrate`` elastic collisions per
    particle then melt the lattice and relax the pair structure, and the
    clock starts at t = 0.  From there on collisions follow the rule
    (e, beta, kappa): with e = 1 and beta = -1 the gas stays in equilibrium
    (pressure, Maxwellian), otherwise it cools (the homogeneous cooling
    state).

    Parameters
    ----------
    e : float
        Normal restitution coefficient, (0, 1].
    beta : float
        Tangential restitution, [-1, 1]; -1 is smooth (no spin).
    kappa : float
        Reduced moment of inertia 4 I / (m sigma^2), [kappa_min, 2/3].
    t : array_like, optional
        Increasing output times > 0 in sigma sqrt(m / T_tr0); default 1, 2,
        ..., 20.
    solid_fraction : float
        phi = N (pi/6) sigma^3 / L^3, in [``MD_LIMITS['solid_fraction_min']``,
        ``MD_LIMITS['solid_fraction_max']``].
    particles : int
        N, in ``MD_LIMITS['particles']``.
    seed : int or None
        The run uses child 0 of ``SeedSequence(seed)``; None draws a fresh
        seed (recorded in ``params``).
    t_c : float
        TC model (Luding & McNamara 1998): a collision of a particle whose
        previous one was less than t_c ago is elastic.  0 turns it off.
    theta0 : float, optional
        Initial T_rot / T_tr of rough spheres, in [0,
        ``MD_LIMITS['theta0_max']``] = [0, 1e6]; default the closure's
        theta_0 (``coefficients(e, beta, kappa).theta``).
    equilibrate : int
        Elastic collisions per particle before t = 0.
    max_collisions : int, optional
        RuntimeError (naming the time reached) beyond this many collisions:
        inelastic collapse without the TC model never reaches the next
        output time.  Default 20 times the collisions of the elastic gas at
        the hottest T_tr its energy allows, T_tr0 (1 + theta0), up to t[-1],
        plus 10^6: only a collapse reaches it.
    check_overlap : bool
        Measure the smallest pair distance at each output.
    progress : bool
        Show a progress bar (tqdm).
    memory : float, optional
        Memory budget in bytes (default a fraction of the machine's).
    cluster_cell : float
        Side in sigma of the cubes the clustering index counts, in
        ``MD_LIMITS['cluster_cell']`` (default ``MD_DEFAULTS['cluster_cell']``,
        4); the box holds floor(L / cluster_cell) of them per side, at most
        its cell list's count.
    state : bool
        Also return the positions, velocities and surface velocities of
        every sphere at the last output time (``MDHomogeneous.state``; 9 N
        doubles more).  The trajectories are the same either way.

    Returns
    -------
    MDHomogeneous

    Raises
    ------
    ValueError, TypeError
        An argument out of range or of the wrong type (named).
    MemoryError
        The workspace does not fit the budget.
    KeyboardInterrupt
        Ctrl-C during the run.
    """
    e, beta, kappa = _check_rule(e, beta, kappa)
    phi = as_real_scalar(solid_fraction, "solid_fraction")
    check_range(np.asarray(phi), "solid_fraction", _LIMITS["solid_fraction_min"],
                _LIMITS["solid_fraction_max"])
    n = _count(particles, "particles", *_LIMITS["particles"])
    eq = _count(equilibrate, "equilibrate", 0, _LIMITS["equilibrate_max"])
    maxc = None if max_collisions is None else _count(max_collisions, "max_collisions",
                                                       1, 2 ** 62)
    t_c = as_real_scalar(t_c, "t_c")
    check_range(np.asarray(t_c), "t_c", 0.0, _LIMITS["t_c_max"])
    ccell = _cluster_cell(cluster_cell)
    if not isinstance(state, (bool, np.bool_)):
        raise TypeError(f"state must be True or False, not {type(state).__name__}")
    if theta0 is None:
        with warnings.catch_warnings():   # the closure's validity is not needed here
            warnings.simplefilter("ignore", ClosureWarning)
            theta0 = float(coefficients(e, beta, kappa).theta) if beta > -1.0 else 0.0
    theta0 = as_real_scalar(theta0, "theta0")
    check_range(np.asarray(theta0), "theta0", 0.0, _LIMITS["theta0_max"])
    tt = _check_times(np.arange(1.0, 21.0) if t is None else t)
    if maxc is None:
        maxc = _box_max_collisions(n, phi, theta0, float(tt[-1]))
    check_memory(_core.md_bytes(n, phi), f"particles={n}", memory=memory,
                 remedy="use fewer particles or a larger memory=")
    seed = resolve_seed(seed)
    words = [int(x) for x in child_state(seed, 0)]
    bar, monitor = _progress(float(tt[-1]), progress)
    try:
        r = _core.md_homogeneous(e=e, beta=beta, kappa=kappa, phi=phi, particles=n,
                                 T_tr0=_DEFAULTS["T_tr0"], theta0=theta0, t_c=t_c,
                                 equilibrate=eq, seed=words, t=tt, max_collisions=maxc,
                                 check=bool(check_overlap), monitor=monitor,
                                 interval=0.2, cluster_cell=ccell, state=bool(state))
    finally:
        if bar is not None:
            bar.close()
    return _assemble(r, n, dict(e=e, beta=beta, kappa=kappa, solid_fraction=phi,
                                particles=n, seed=seed, t_c=t_c, theta0=theta0,
                                equilibrate=eq, cluster_cell=ccell))


def _cluster_cell(value):
    """The clustering index's cell side, checked against the core's range."""
    x = as_real_scalar(value, "cluster_cell")
    check_range(np.asarray(x), "cluster_cell", *_LIMITS["cluster_cell"])
    return x


def _box_max_collisions(n, phi, theta0, t_end):
    """The default collision limit of the box: 20 times the collisions of
    an elastic gas at the hottest T_tr its energy allows, T_tr0 (1 +
    theta0), up to t_end (Enskog's rate 4 n g_0 sqrt(pi T) per sphere, half
    of it per collision), plus 10^6.  A cooling gas makes fewer; only an
    inelastic collapse reaches it."""
    dens = 6.0 * phi / math.pi
    rate = 4.0 * dens * float(_g0(phi)) * math.sqrt(math.pi * (1.0 + theta0))
    return min(int(20 * 0.5 * n * rate * t_end) + 1_000_000, 2 ** 62)


def _assemble(r, n, params) -> MDHomogeneous:
    p_mean, p_sem = _weighted_mean_sem(r["pressure"], r["interval"])
    z_mean, z_sem = _weighted_mean_sem(r["Z"], r["interval"])
    ints = {k: r[k].astype(np.int64)
            for k in ("collisions", "elastic", "events", "pair_collisions")}
    pairs = {k: r[k] for k in ("pair_normal", "pair_speed", "pair_tangential", "pair_cm",
                               "cluster")}
    return MDHomogeneous(
        t=r["t"], T_tr=r["T_tr"], T_rot=r["T_rot"], a2=r["a2"], energy=r["energy"],
        pressure=r["pressure"], Z=r["Z"], min_distance=r["min_distance"], **pairs,
        cluster_cells=int(r["cluster_cells"]),
        pressure_mean=p_mean, pressure_sem=p_sem, Z_mean=z_mean, Z_sem=z_sem,
        box=r["box"], density=n / r["box"] ** 3, seconds=r["seconds"], params=params,
        state=r.get("state"), **ints)


# ---------------------------------------------------------------- the column
@dataclass(repr=False)
class MDSolution(ParticleSolution, format="expwave.MDSolution/1"):
    """A molecular-dynamics run of the column: a :class:`ParticleSolution`
    (the same profiles, diagnostics and ``<name>_err`` over replicas, in
    the units of (7)) with the counters of the event-driven method.

    collisions, seconds
        Collisions and CPU seconds in each output interval, summed over
        replicas (as the DSMC's).
    events
        Events in each output interval (collisions, cell crossings, wall
        hits, stale predictions), summed over replicas.
    elastic
        Collisions the TC model made elastic in each interval (0 with
        ``t_c = 0``, the default).
    min_distance
        The smallest centre distance at each output over the replicas, in
        sigma (``check_overlap=True``; NaN otherwise).
    pair_normal, pair_speed (and ``*_err``)
        The colliding pairs of each output interval, normalised by their
        own temperature T_p = <|g_t|^2>/4 (g = v_j - v_i, g_t its part
        normal to the line of centres n: Galilean invariant, so the mean
        flow does not enter): <(g.n)^2> / (4 T_p) and <|g.n|> / sqrt(pi
        T_p) over the interval's collisions, replica means.  1 under
        molecular chaos in a Maxwellian gas (``docs/md.md``, "Correlations
        and clusters").
    pair_collisions
        Collisions in each interval, summed over replicas.
    cluster_index (and ``cluster_index_err``)
        The clustering index at each output, the mean over the bins of
        ``cluster_profile``, replica means.
    cluster_profile (and ``cluster_profile_err``)
        Clustering index per bin (a slab of mass, outputs x bins): s^2 /
        mean of its particles' occupation of the m x m columns of side
        width/m of the cross-section, m = ``params['cluster_cells']``
        (floor(width / 4 sigma)); 1 in expectation for independent uniform
        positions, above 1 once clusters form; NaN for m < 2.

    :meth:`h_m` gives the escaping mass M^2/(2 E) at each output with its
    standard error over replicas.
    """

    events: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    elastic: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    min_distance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    pair_normal: np.ndarray = field(default_factory=lambda: np.zeros(0))
    pair_speed: np.ndarray = field(default_factory=lambda: np.zeros(0))
    pair_collisions: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    cluster_index: np.ndarray = field(default_factory=lambda: np.zeros(0))
    cluster_profile: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    def h_m(self):
        """(h_m, its standard error) at each output time: h_m = M^2/(2 E),
        the mass that carries momentum M and kinetic energy E moving at one
        speed (the solver's ``escaped_mass`` in the half space, (56)), from the replica
        means of ``momentum`` and ``kinetic``, the error propagated from
        their covariance over replicas (NaN for one replica)."""
        return _h_m(self.samples)

    def events_per_second(self) -> float:
        s = float(np.sum(self.seconds))
        return float(np.sum(self.events)) / s if s > 0 else math.inf

    def _archive_members(self):
        data, meta = super()._archive_members()
        data.update(events=self.events, elastic=self.elastic, min_distance=self.min_distance,
                    pair_collisions=self.pair_collisions)
        for name in _MD_STATS:
            data[name] = getattr(self, name)
            data["err_" + name] = self.errors[name]
        return data, meta

    @classmethod
    def _from_archive(cls, z, meta) -> "MDSolution":
        run = super()._from_archive(z, meta)
        n, m = len(run.t), len(run.h)
        run.events = z.get("events", (n,), "iuf")
        run.elastic = z.get("elastic", (n,), "iuf")
        run.min_distance = z.get("min_distance", (n,))
        # archives written before the pair and cluster statistics: NaN
        run.pair_collisions = z.get("pair_collisions", (n,), "iuf", default=np.zeros(n, np.int64))
        for name in _MD_STATS:
            shape = (n, m) if name == "cluster_profile" else (n,)
            nan = np.full(shape, np.nan)
            setattr(run, name, z.get(name, shape, default=nan))
            run.errors[name] = z.get("err_" + name, shape, default=nan)
        return run


#: The replica statistics MDSolution adds to ParticleSolution's.
_MD_STATS = ("pair_normal", "pair_speed", "cluster_index", "cluster_profile")


def _h_m(samples):
    """h_m = <M>^2/(2 <E>) over replicas and its standard error (delta
    method, from the covariance of M and E over replicas)."""
    M = np.asarray(samples["momentum"], float)
    E = np.asarray(samples["kinetic"], float)
    mM, mE = M.mean(axis=0), E.mean(axis=0)
    h = mM ** 2 / (2.0 * mE)
    n = M.shape[0]
    if n < 2:
        return h, np.full_like(h, np.nan)
    g = (mM / mE) * (M - mM) - (mM ** 2 / (2.0 * mE ** 2)) * (E - mE)
    return h, np.sqrt(np.sum(g ** 2, axis=0) / ((n - 1) * n))


def _md_geometry(tt, c, particles, width, column, layer, bottom):
    """(particles, width, mass of the column in units of h): two of
    particles, width and the mass given (or defaulted) fix the third."""
    wlo, whi = _LIMITS["width"]
    plo, phi = _LIMITS["particles"]
    if width is not None:
        width = as_real_scalar(width, "width")
        check_range(np.asarray(width), "width", wlo, whi)
    if particles is not None:
        particles = as_count(particles, "particles", plo, phi)
    if particles is not None and width is not None:
        if column is not None or layer is not None:
            raise ValueError("particles, width and column (or layer) are linked by "
                             "particles = column * width**2: give at most two of them")
        mass = particles / width ** 2
        if bottom != "wall":
            raise ValueError(f"bottom={bottom!r} needs a finite layer (layer=...)")
        return particles, width, mass
    mass = _column(tt, c, layer, bottom, column)
    if particles is None:
        width = DEFAULT_WIDTH if width is None else width
        n = int(round(mass * width ** 2))
        if not plo <= n <= phi:
            raise ValueError(f"particles = column * width**2 = {mass:.6g} * {width:.6g}**2 "
                             f"= {n} must be in [{plo}, {phi}]: change width or the column")
        return n, width, mass
    width = math.sqrt(particles / mass)
    if not wlo <= width <= whi:
        raise ValueError(f"width = sqrt(particles / column) = sqrt({particles} / {mass:.6g}) "
                         f"= {width:.6g} must be in [{wlo}, {whi}]: change particles or "
                         "the column")
    return particles, width, mass


def _check_half_space(tt, c, layer, mass):
    """The half space is a column whose bottom the head has not reached by
    t[-1]: ValueError unless mass >= 1.2 H(t[-1]) + 6, the DSMC's
    undisturbed region (beyond 1.2 H + 4) and 2 more."""
    if layer is not None:
        return
    need = 1.2 * float(_head(tt[-1], c.delta)) + 6.0
    if mass < need:
        raise ValueError(f"column = {mass:.6g} (units of h) is too short for the half space "
                         f"up to t = {tt[-1]:.6g}: the head reaches its bottom; it must be "
                         f">= 1.2 H(t) + 6 = {need:.6g} (or give layer= for a finite layer)")


def md(e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, t=None, *, solid_fraction, particles=None,
       width=None, column=None, seed=None, replicas=1, threads=None, layer=None,
       bottom="wall", progress=False, callback=None, equilibrate=None, t_c=DEFAULT_T_C,
       max_collisions=None, check_overlap=False, memory=None,
       cluster_cell=_DEFAULTS["cluster_cell"], gravity=0.0, plate=None,
       wall_restitution=None) -> MDSolution:
    """Molecular dynamics of the expansion of a column of spheres into vacuum.

    N inelastic rough hard spheres (the closure's collision rule, exactly
    the DSMC's) fill a column periodic in y and z, of square cross-section
    ``width`` x ``width`` (sigma^2), at solid fraction ``solid_fraction``
    with vacuum at x < 0: non-overlapping random positions (random
    sequential addition), Maxwellian velocities at T_tr = 1/gamma and
    rotations at theta_0 T_tr, uniform in x, relaxed by ``equilibrate``
    elastic collisions per particle between walls at both ends, after
    which the mean velocity is removed, the temperatures restored and the
    wall at x = 0 removed at t = 0.

    The answer is in the units of (7), as :func:`expwave.dsmc`'s: the
    length is 1/(n_0 sigma^2), so sigma itself is n_0 sigma^3 =
    6 phi_0/pi; velocities in a_0; time in that length over a_0; the mass
    coordinate h counts particles per sigma^2 of cross-section from the
    vacuum side, and the density of the gas at rest is 1.

    The inputs are linked: particles = column x width^2 (column, or layer,
    a mass in units of h).  Give at most two; the third is derived:

    * neither particles nor width: width = :data:`DEFAULT_WIDTH` (20 sigma,
      400 particles per unit of h), particles derived;
    * particles only: width = sqrt(particles / column) derived;
    * particles and width: the column (particles / width^2) derived.

    The column's mass is ``layer`` for a finite layer, else ``column``,
    by default 1.2 H(t[-1]) + 10 (H the head (12)), as the DSMC's: the half
    space is a column closed by a specular wall that the head does not
    reach by the last output time (a column shorter than 1.2 H(t[-1]) + 6
    is refused).  The wall reflects the centres at x = column (its surface
    is sigma/2 beyond).

    Parameters
    ----------
    e, beta, kappa
        The collision rule, as for :func:`expwave.dsmc` (``e`` may be a
        Coefficients object).
    t : float or sequence of float
        Output times (required), finite, >= 0, strictly increasing.
    solid_fraction : float, keyword-only
        phi_0 in [``MD_LIMITS['solid_fraction_min']``, ``MD_LIMITS['rsa_max']``] (random sequential
        addition).
    particles : int, keyword-only
        N per replica, in ``MD_LIMITS['particles']``.
    width : float, keyword-only
        Side of the cross-section in sigma, in ``MD_LIMITS['width']``.
    column, layer, bottom : keyword-only
        As for :func:`expwave.dsmc`: the half space's column mass, or a
        finite layer's mass with ``bottom`` "wall", "vacuum" or "plate"
        (the vibrating floor: ``plate``, ``gravity``).
    seed, replicas, threads, progress, callback : keyword-only
        As for :func:`expwave.dsmc` (replica r uses child r of
        ``SeedSequence(seed)``; the result does not depend on threads).
    equilibrate : int, keyword-only
        Elastic collisions per particle before t = 0, in
        [0, ``MD_LIMITS['equilibrate_max']``] (default
        ``MD_DEFAULTS['equilibrate']``, 10).
    t_c : float, keyword-only
        TC model (Luding & McNamara 1998), in the units of (7) as ``t``: a
        collision of a sphere whose previous one was less than t_c ago is
        elastic and smooth, which rules out inelastic collapse.  0 (the
        default) turns it off; in [0, ``MD_LIMITS['t_c_max']``].
        ``docs/md.md`` gives the range over which the answer does not
        depend on it.
    max_collisions : int, keyword-only
        RuntimeError (naming the time reached) once a replica has made
        this many collisions; by default 20 times those of a uniform gas at
        density 1 cooling by Haff's law, plus 10^6, as the DSMC's.  An
        inelastic collapse (t_c too small for strong dissipation) makes
        the collision rate diverge and ends here instead of hanging.
    check_overlap : bool, keyword-only
        Measure the smallest pair distance at each output
        (``min_distance``).
    memory : float or None, keyword-only
        Memory budget in bytes, as for :func:`expwave.dsmc`; the estimate
        includes the cell grid that the front makes grow.
    cluster_cell : float, keyword-only
        Side in sigma of the cross-section's columns the clustering index
        counts, in ``MD_LIMITS['cluster_cell']`` (default
        ``MD_DEFAULTS['cluster_cell']``, 4): floor(width / cluster_cell) of
        them per side, at most the cell list's count (NaN below 2).
    gravity : float, keyword-only
        g in the units of (7), toward the floor (+x), as for
        :func:`expwave.dsmc`, in ``MD_LIMITS['gravity']``; only for a
        finite layer on a floor (``bottom="wall"`` or ``"plate"``).  0 (the
        default) is the run without gravity bit for bit.  Free flights are
        parabolas, switched on at t = 0 (the layer equilibrates without
        it); ``potential``, ``wall_impulse`` and ``front`` are the DSMC's
        floor outputs (docs/md.md, "In gravity and on a plate").
    plate : (amplitude, frequency) or None, keyword-only
        The vibrating floor of ``bottom="plate"`` (required there):
        x = column + amplitude sin(2 pi frequency t), units of (7),
        amplitude in ``MD_LIMITS['plate_amplitude']``, frequency in
        (0, ``MD_LIMITS['plate_frequency'][1]``]; needs gravity > 0.
        :meth:`period_averages` averages over its periods.
    wall_restitution : float or None, keyword-only
        Restitution of the plate's contacts in its own frame, in (0, 1]
        (default ``MD_DEFAULTS['wall_restitution']``, 1); below 1 it needs
        the TC model (t_c > 0), which also makes a contact less than t_c
        after a sphere's last collision elastic.  Only for
        ``bottom="plate"``.

    Returns
    -------
    MDSolution
        A :class:`ParticleSolution` with ``events``, ``elastic`` and
        ``min_distance``; ``params`` records particles, width and column,
        t_c and the collision limit, gravity, plate, wall_restitution and
        ``kicks`` (contacts with the floor or plate a sphere could not
        leave within the clock's rounding, given the least speed that
        leaves and booked in ``injected``: docs/md.md).  In gravity the
        column (and layer) is the spheres' own mass, particles / width^2.

    Raises
    ------
    TypeError, ValueError
        For bad input, naming the parameter and its range.
    MemoryError
        If the run would not fit its memory budget.
    KeyboardInterrupt
        On Ctrl-C (every replica stops within about 0.1 s).
    """
    c = _closure(e, beta, kappa)
    if not (np.isfinite(c.gamma) and 1.0 < c.gamma <= 5.0 / 3.0 and np.isfinite(c.theta)):
        raise ValueError(f"(e, beta, kappa) = ({c.e}, {c.beta}, {c.kappa}): the closure "
                         f"gives gamma = {c.gamma}, theta_0 = {c.theta}; the initial state "
                         "needs 1 < gamma <= 5/3 and a finite theta_0")
    tt = output_times(t)
    phi = as_real_scalar(solid_fraction, "solid_fraction")
    check_range(np.asarray(phi), "solid_fraction", _LIMITS["solid_fraction_min"],
                _LIMITS["rsa_max"])
    bottom = as_choice(bottom, "bottom", _BOTTOMS)
    replicas = as_count(replicas, "replicas", *_core.DSMC_LIMITS["replicas"])
    n, width, mass = _md_geometry(tt, c, particles, width, column, layer, bottom)
    _check_half_space(tt, c, layer, mass)
    eq = as_count(_DEFAULTS["equilibrate"] if equilibrate is None else equilibrate,
                  "equilibrate", 0, _LIMITS["equilibrate_max"])
    t_c = as_real_scalar(t_c, "t_c")
    check_range(np.asarray(t_c), "t_c", 0.0, _LIMITS["t_c_max"])
    grav, amp, freq, rest = _floor(gravity, plate, wall_restitution, bottom, layer, t_c)
    if grav > 0.0:
        # on a floor the layer's own mass (particles / width^2, the floor's
        # position in (7)) enters g M t, z_cm and the heights, not the
        # requested one that particles = round(layer * width^2) rounds
        mass = n / width ** 2
    ccell = _cluster_cell(cluster_cell)
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable or None")
    threads = _threads(threads)
    seed, states = _replica_states(seed, replicas)
    g, theta0 = float(c.gamma), float(c.theta)
    geom = _BOTTOMS[bottom]
    nbytes = _core.md_column_bytes(n, phi, width, geom, float(tt[-1]), 1.0 / g, _BIN, amp,
                                   freq)
    _check_memory(nbytes * min(threads, replicas),
                        replicas * len(tt) * 3 * _core.dsmc_frame_bytes(n, _BIN),
                        f"particles={n}, replicas={replicas}, threads={threads}, "
                        f"{len(tt)} output times", memory)
    maxc = _max_collisions(max_collisions, n, c, tt)
    runner = _Runner(replicas, threads, float(tt[-1]), progress, callback, "expwave.md")

    def job(r, mon):
        return _core.md_column(
            e=float(c.e), beta=float(c.beta), kappa=float(c.kappa), phi=phi, particles=n,
            width=width, geometry=geom, T_tr0=1.0 / g, theta0=theta0, t_c=t_c,
            equilibrate=eq, seed=states[r], t=tt, bin_particles=_BIN,
            brute=False, check=1 if check_overlap else 0, max_collisions=maxc, monitor=mon,
            interval=0.1, cluster_cell=ccell, gravity=grav, plate_amplitude=amp,
            plate_frequency=freq, wall_restitution=rest)

    runs = runner.run(job)
    params = dict(e=float(c.e), beta=float(c.beta), kappa=float(c.kappa), gamma=g,
                  delta=float(c.delta), theta0=theta0, T_tr0=1.0 / g, particles=n,
                  width=width, solid_fraction=phi, bin_particles=_BIN, equilibrate=eq,
                  t_c=t_c, max_collisions=maxc, seed=seed, cluster_cell=ccell,
                  replicas=replicas, layer=None if layer is None else mass, column=mass,
                  bottom=bottom, weight=1.0 / width ** 2, bytes_per_particle=nbytes / n,
                  gravity=grav, plate=(amp, freq) if bottom == "plate" else None,
                  wall_restitution=rest, kicks=int(sum(frames[-1]["kicks"] for frames in runs)))
    return _md_assemble(runs, tt, c, params)


def _floor(gravity, plate, wall_restitution, bottom, layer, t_c):
    """(g, amplitude, frequency, restitution) of the floor, checked against
    the core's ranges (``MD_LIMITS``): gravity only for a finite layer on a
    floor, the plate only with gravity, a restitution below 1 only with
    the TC model; (g, 0, 0, 1) off the plate."""
    g = as_real_scalar(gravity, "gravity")
    check_range(np.asarray(g), "gravity", *_LIMITS["gravity"])
    if g > 0.0 and (layer is None or bottom == "vacuum"):
        raise ValueError(f"gravity > 0 needs a finite layer on a floor (layer=..., "
                         f"bottom='wall' or 'plate'), got layer={layer!r}, bottom={bottom!r}")
    rest = _DEFAULTS["wall_restitution"]
    if wall_restitution is not None:
        rest = as_real_scalar(wall_restitution, "wall_restitution")
        check_range(np.asarray(rest), "wall_restitution", *_LIMITS["wall_restitution"],
                    lo_open=True)
    if bottom != "plate":
        if plate is not None or rest != _DEFAULTS["wall_restitution"]:
            raise ValueError(f"plate and wall_restitution apply to bottom='plate' only, "
                             f"got bottom={bottom!r}")
        return g, 0.0, 0.0, rest
    if not g > 0.0:
        raise ValueError(f"bottom='plate' needs gravity > 0, got gravity={g!r}")
    if rest < 1.0 and not t_c > 0.0:
        raise ValueError(f"wall_restitution = {rest!r} < 1 needs the TC model (t_c > 0): "
                         "without it a sphere's contacts with the plate can collapse")
    amp, freq = plate_pair(plate, _LIMITS)
    return g, amp, freq, rest


def _md_assemble(runs, tt, c, params) -> MDSolution:
    """The DSMC's means and errors over replicas, and the counters."""
    ps = _particles_assemble(runs, tt, c, params)
    kw = {f.name: getattr(ps, f.name) for f in fields(ParticleSolution)}

    def per_interval(key):
        return np.sum([np.diff([0] + [int(f[key]) for f in frames]) for frames in runs],
                      axis=0).astype(np.int64)

    dmin = np.min([[f["min_distance"] for f in frames] for frames in runs], axis=0)
    stats = {}
    for name, key in zip(_MD_STATS, ("pair_normal", "pair_speed", "cluster_mean", "cluster")):
        stats[name], kw["errors"][name] = mean_sem(
            np.array([[f[key] for f in frames] for frames in runs], dtype=float))
    kw["params"]["cluster_cells"] = int(runs[0][0]["cluster_cells"])
    return MDSolution(**kw, events=per_interval("events"), elastic=per_interval("elastic"),
                      min_distance=np.asarray(dmin, dtype=float),
                      pair_collisions=np.sum([[f["pair_collisions"] for f in frames]
                                              for frames in runs], axis=0).astype(np.int64),
                      **stats)
