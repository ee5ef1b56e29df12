/*
 * workspace.c -- the particle simulation's workspace and time stepping,
 * shared by the expansion (dsmc.c) and the homogeneous box
 * (homogeneous.c).
 *
 * Layers, as in the solver (csrc/solver/driver.c):
 *   check_impl        one set of input checks for both kinds;
 *   alloc_impl        every block, taken before the first random number;
 *   init_impl         the initial state (positions, Maxwellian v and W);
 *   step_size_impl    dt = dt_factor / (largest collision frequency),
 *                     clipped to the target time ("control");
 *   ew_dsmc_advance   steps to a time, with the collision limit and the
 *                     monitor ("evolve");
 *   ew_dsmc_run       advance to each output time and deliver a frame
 *                     ("driver").
 */
#include "dsmc/dsmc_impl.h"

#include <stdlib.h>
#include <string.h>

/* output times lie in [0, DSMC_T_END) */
#define DSMC_T_END 1e300

void
ew_dsmc_config_init(ew_dsmc_config *c)
{
    memset(c, 0, sizeof *c);
    c->e = 1.0;
    c->beta = -1.0;
    c->kappa = EW_KAPPA_SOLID_SPHERE;
    c->T_tr0 = 0.6;
    c->theta0 = 0.0;
    c->particles = 1000;
    c->mass = 10.0;
    c->bottom = EW_DSMC_WALL;
    c->cell_particles = EW_DSMC_CELL;
    c->bin_particles = EW_DSMC_BIN;
    c->dt_factor = EW_DSMC_DT_FACTOR;
    c->seed[0] = 1;
    c->monitor_work = 1u << 20;
    c->wall_restitution = 1.0;
    c->virial_lo = -INFINITY;
    c->virial_hi = INFINITY;
}

/* The configuration of either kind: EW_EINVAL for NULL or counts out of
   range, EW_EDOM for reals out of range (the collision rule and the seed
   are checked by ew_dsmc_rule_init and ew_dsmc_rng_seed). */
static ew_status
check_impl(const ew_dsmc_config *c, int homogeneous)
{
    if (c == NULL)
        return EW_EINVAL;
    /* Bounds at which no speed, square or sum over 2^32 particles can
       overflow and no bin mass can underflow (docs/hardening.md, 8-10). */
    if (!(c->T_tr0 >= EW_DSMC_SCALE_MIN && c->T_tr0 <= EW_DSMC_SCALE_MAX)
        || !(c->theta0 >= 0.0 && c->theta0 <= EW_DSMC_SCALE_MAX)
        || !(c->dt_factor > 0.0 && c->dt_factor <= 1.0)
        || (!homogeneous && !(c->mass >= EW_DSMC_SCALE_MIN && c->mass <= EW_DSMC_SCALE_MAX))
        || (!homogeneous && !(c->gravity >= 0.0 && c->gravity <= EW_DSMC_GRAVITY_MAX))
        || (!homogeneous && c->bottom == EW_DSMC_BOX && c->gravity != 0.0)
        || !(c->solid_fraction >= 0.0 && c->solid_fraction < EW_SOLID_FRACTION_MAX)
        || (!homogeneous && c->solid_fraction != 0.0
            && c->bottom != EW_DSMC_WALL && c->bottom != EW_DSMC_VACUUM
            && c->bottom != EW_DSMC_PLATE)
        || !(c->virial_lo <= c->virial_hi)
        || (c->equilibrate > 0
            && (homogeneous || c->gravity != 0.0
                || (c->bottom != EW_DSMC_WALL && c->bottom != EW_DSMC_VACUUM))))
        return EW_EDOM;
    if (c->equilibrate > EW_DSMC_EQUILIBRATE_MAX)
        return EW_EINVAL;
    if (c->threads > EW_DSMC_THREADS_MAX)
        return EW_EINVAL;
    if (!homogeneous && c->bottom == EW_DSMC_PLATE) {     /* plate.c */
        ew_dsmc_plate p;
        if (ew_dsmc_plate_init(&p, c->mass, c->plate_amplitude, c->plate_frequency,
                               c->gravity, c->wall_restitution) != EW_SUCCESS)
            return EW_EDOM;
    }
    if (c->particles < (homogeneous ? 2u : 3u) || c->particles > ((size_t)1 << 32) - 1)
        return EW_EINVAL;
    if (!homogeneous
        && (c->cell_particles < 3 || c->cell_particles > c->particles
            || c->bin_particles < 2 || c->bin_particles > c->particles
            || (c->bottom != EW_DSMC_WALL && c->bottom != EW_DSMC_VACUUM
                && c->bottom != EW_DSMC_BOX && c->bottom != EW_DSMC_PLATE)))
        return EW_EINVAL;
    return EW_SUCCESS;
}

static ew_status
check_times_impl(const double *t, size_t nt)
{
    size_t k;
    if (nt > 0 && t == NULL)
        return EW_EINVAL;
    for (k = 0; k < nt; k++)
        if (!(t[k] >= 0.0 && t[k] < DSMC_T_END) || (k > 0 && !(t[k] > t[k - 1])))
            return EW_EDOM;
    return EW_SUCCESS;
}

/* The sizes of the blocks of a workspace (counts clamped to the checked
   ranges so that any input gives a size). */
/* The expansion's block: x and the six velocities, the sort's two word
   buffers (8 bytes each: 72 bytes per particle), then the bins; apart, the
   cells, the wall impulse per block of the move and, on threads, each
   part's counters and sort counts. */
static void
sizes_impl(const ew_dsmc_config *c, int homogeneous, size_t *nword,
           size_t *ncell, size_t *nbins)
{
    size_t n = c->particles, nc = c->cell_particles >= 3 ? c->cell_particles : 3;
    *nbins = c->bin_particles >= 2 ? ew_dsmc_nbins_(n, c->bin_particles) : 1;
    if (homogeneous) {
        *nword = 6 * n;
        *ncell = *nbins = 0;
        return;
    }
    *nword = 9 * n + 9 * *nbins;
    *ncell = n / nc + 2;
}

/* The threads a replica of config c runs on (parts of each pass). */
static size_t
parts_impl(const ew_dsmc_config *c, int homogeneous)
{
    size_t t = c->threads < EW_DSMC_THREADS_MAX ? c->threads : EW_DSMC_THREADS_MAX;
    size_t most = c->particles / EW_DSMC_THREAD_PARTICLES;
    if (homogeneous || t < 2 || most < 2)
        return 1;
    return t < most ? t : most;
}

/* The words of the move's blocks: the impulses of its two flights (the
   deferred half-move and the next), or on the vibrating floor the impulse
   and the energy it gave. */
static size_t
chunks_impl(const ew_dsmc_config *c)
{
    return 2 * (c->particles / DSMC_CHUNK + 1);
}

static size_t
bytes_impl(const ew_dsmc_config *c, int homogeneous)
{
    size_t nw, ncell, nb, parts;
    if (c == NULL)
        return 0;
    sizes_impl(c, homogeneous, &nw, &ncell, &nb);
    parts = parts_impl(c, homogeneous);
    return nw * sizeof(double) + ncell * sizeof(dsmc_cell) + sizeof(ew_dsmc_workspace)
           + (!homogeneous && c->solid_fraction > 0.0 ? ew_dsmc_enskog_bytes_(ncell) : 0)
           + parts * sizeof(dsmc_part)
           + (homogeneous ? 0 : chunks_impl(c) * sizeof(double)
                                + (parts > 1 ? parts * DSMC_SORT_HIST * sizeof(uint32_t) : 0));
}

size_t
ew_dsmc_bytes(const ew_dsmc_config *c)
{
    return bytes_impl(c, 0);
}

size_t
ew_dsmc_homogeneous_bytes(const ew_dsmc_config *c)
{
    return bytes_impl(c, 1);
}

size_t
ew_dsmc_frame_bytes(const ew_dsmc_config *c)
{
    size_t nw, ncell, nb;
    if (c == NULL)
        return 0;
    sizes_impl(c, 0, &nw, &ncell, &nb);
    return 8 * nb * sizeof(double);     /* h, dh, X, rho, u, T_xx, T_tr, T_rot */
}

void
ew_dsmc_free(ew_dsmc_workspace *w)
{
    if (w == NULL)
        return;
    ew_dsmc_pool_free_(w->pool);
    free(w->mem);
    free(w->cells);
    free(w->part);
    free(w->chunk);
    free(w->hist);
    free(w->ens);
    free(w);
}

/* Checks, the rule, the seed and every block. */
static ew_dsmc_workspace *
alloc_impl(const ew_dsmc_config *c, int homogeneous, ew_status *status)
{
    ew_dsmc_workspace *w;
    ew_dsmc_rule rule;
    ew_dsmc_rng rng;
    size_t nw, ncell, nb;
    ew_status st = check_impl(c, homogeneous);

    if (st == EW_SUCCESS)
        st = ew_dsmc_rule_init(&rule, c->e, c->beta, c->kappa);
    if (st == EW_SUCCESS)
        st = ew_dsmc_rng_seed(&rng, c->seed);
    *status = st;
    if (st != EW_SUCCESS)
        return NULL;
    *status = EW_ENOMEM;
    if ((w = calloc(1, sizeof *w)) == NULL)
        return NULL;
    sizes_impl(c, homogeneous, &nw, &ncell, &nb);
    w->parts = parts_impl(c, homogeneous);
    w->mem = malloc(nw * sizeof(double));
    w->part = calloc(w->parts, sizeof(dsmc_part));
    if (!homogeneous) {
        w->cells = malloc(ncell * sizeof(dsmc_cell));
        w->chunk = malloc(chunks_impl(c) * sizeof(double));
        if (w->parts > 1)          /* one part counts on the stack */
            w->hist = malloc(w->parts * DSMC_SORT_HIST * sizeof(uint32_t));
        if (c->solid_fraction > 0.0 && (w->ens = malloc(ew_dsmc_enskog_bytes_(ncell))) != NULL)
            w->enskog_tmp = (double *)((char *)w->ens + ew_dsmc_enskog_bytes_(ncell)
                                       - 3 * ncell * sizeof(double));   /* after the cells */
    }
    if (w->mem == NULL || w->part == NULL
        || (!homogeneous && (w->cells == NULL || w->chunk == NULL))
        || (!homogeneous && w->parts > 1 && w->hist == NULL)
        || (!homogeneous && c->solid_fraction > 0.0 && w->ens == NULL)
        || (w->parts > 1 && (w->pool = ew_dsmc_pool_new_(w, w->parts)) == NULL)) {
        ew_dsmc_free(w);
        return NULL;
    }
    w->c = *c;
    w->homogeneous = homogeneous;
    w->rule = rule;
    w->w_zero = rule.smooth;       /* the run's rule, not the relaxation's */
    w->rng = rng;
    /* the steps' streams: key of seed words 0 and 1, the fourth counter
       word 2 ^ 3 */
    w->key[0] = c->seed[0];
    w->key[1] = c->seed[1];
    w->tag = c->seed[2] ^ c->seed[3];
    dsmc_philox_keys(w->key, w->rk);
    w->n = c->particles;
    w->nbins = nb;
    *status = EW_SUCCESS;
    return w;
}

int
ew_dsmc_poll_(const ew_dsmc_workspace *w)
{
    return w->c.monitor != NULL && w->c.monitor(0.0, 0, w->c.monitor_ctx);
}

/* Maxwellian v at T_tr0 and W at T_rot = theta0 T_tr0 (T_rot = kappa
   <W_i^2>), after the positions in the random stream.  EW_EINTR if the
   monitor asks to stop. */
static ew_status
maxwellian_impl(ew_dsmc_workspace *w)
{
    const double sdv = sqrt(w->c.T_tr0);
    const double sdw = sqrt(w->c.theta0 * w->c.T_tr0 / w->c.kappa);
    size_t i, n = w->n;
    for (i = 0; i < n; i++) {
        if ((i & DSMC_POLL_MASK) == 0 && ew_dsmc_poll_(w))
            return EW_EINTR;
        w->vx[i] = sdv * dsmc_normal(&w->rng);
        w->vy[i] = sdv * dsmc_normal(&w->rng);
        w->vz[i] = sdv * dsmc_normal(&w->rng);
    }
    for (i = 0; i < n; i++) {
        if (w->rule.smooth || sdw == 0.0) {
            w->wx[i] = w->wy[i] = w->wz[i] = 0.0;
        } else {
            w->wx[i] = sdw * dsmc_normal(&w->rng);
            w->wy[i] = sdw * dsmc_normal(&w->rng);
            w->wz[i] = sdw * dsmc_normal(&w->rng);
        }
    }
    return EW_SUCCESS;
}

/* After the relaxation: the mean velocity removed, sum |v|^2 = 3 n T_tr0
   exactly (as md_column_start), the rotations as drawn. */
static void
rescale_impl(ew_dsmc_workspace *w)
{
    double m[3] = {0.0, 0.0, 0.0}, s2 = 0.0, f, n = (double)w->n;
    size_t i;
    for (i = 0; i < w->n; i++) {
        m[0] += w->vx[i]; m[1] += w->vy[i]; m[2] += w->vz[i];
    }
    m[0] /= n; m[1] /= n; m[2] /= n;
    for (i = 0; i < w->n; i++) {
        w->vx[i] -= m[0]; w->vy[i] -= m[1]; w->vz[i] -= m[2];
        s2 += w->vx[i] * w->vx[i] + w->vy[i] * w->vy[i] + w->vz[i] * w->vz[i];
    }
    f = s2 > 0.0 ? sqrt(3.0 * n * w->c.T_tr0 / s2) : 1.0;
    for (i = 0; i < w->n; i++) {
        w->vx[i] *= f; w->vy[i] *= f; w->vz[i] *= f;
    }
}

/* The relaxed start (config.equilibrate = k > 0): the steps of the
   expansion with elastic smooth collisions, a lid at x = 0 (the box's
   walls, ew_dsmc_edges_ and the move) and streams of their own (the tag
   complemented), until k n collisions; then rescale_impl, and the clock,
   the counters and the sums back to those of t = 0.  EW_EINTR if the
   monitor (every DSMC_EQ_POLL steps, t = 0) asks to stop; EW_EMAXITER if
   the collisions stall (more than DSMC_EQ_STEPS k / dt_factor steps). */
#define DSMC_EQ_POLL 64u
#define DSMC_EQ_STEPS 1000.0
static ew_status
equilibrate_impl(ew_dsmc_workspace *w)
{
    const ew_dsmc_rule rule = w->rule;
    const int wall = w->wall, box = w->box;
    const uint64_t tag = w->tag;
    const size_t target = w->c.equilibrate * w->n;
    const double smax = DSMC_EQ_STEPS * (double)w->c.equilibrate / w->c.dt_factor;
    ew_status st = EW_SUCCESS;

    if ((st = ew_dsmc_rule_init(&w->rule, 1.0, -1.0, w->c.kappa)) != EW_SUCCESS)
        return st;
    w->wall = w->box = 1;
    w->tag = ~tag;
    ew_dsmc_expansion_init_(w);             /* the measure, with the lid */
    while (w->collisions < target && st == EW_SUCCESS) {
        double nu = w->nu_max > 0.0 ? w->nu_max : 1e-300;
        ew_dsmc_expansion_step_(w, w->c.dt_factor / nu);
        w->steps++;
        if ((double)w->steps > smax)
            st = EW_EMAXITER;
        else if ((w->steps % DSMC_EQ_POLL) == 0 && ew_dsmc_poll_(w))
            st = EW_EINTR;
    }
    ew_dsmc_expansion_flush_(w);
    ew_dsmc_order_(w);
    w->rule = rule;
    w->wall = wall;
    w->box = box;
    w->tag = tag;
    rescale_impl(w);
    w->collisions = w->candidates = w->steps = w->moves = w->last_monitor = 0;
    w->dissipated = w->wall_impulse = w->virial = w->injected = 0.0;
    w->enskog_over = 0;
    w->t_sort = w->t_cells = w->t_collide = w->t_move = w->t_gather = 0.0;
    ew_dsmc_expansion_init_(w);             /* p0 and the measure, t = 0 */
    return st;
}

/* The state at t = 0. */
static ew_status
init_impl(ew_dsmc_workspace *w)
{
    size_t n = w->n;
    ew_status st;
    w->cpu0 = dsmc_cpu_seconds();
    w->vx = w->mem; w->vy = w->vx + n; w->vz = w->vy + n;
    w->wx = w->vz + n; w->wy = w->wx + n; w->wz = w->wy + n;
    if (w->homogeneous)
        return (st = maxwellian_impl(w)) != EW_SUCCESS ? st : ew_dsmc_hcs_init_(w);
    w->x = w->wz + n;
    w->perm = (uint64_t *)(void *)(w->x + n);
    w->spare = w->perm + n;
    w->bins = w->x + 3 * n;
    w->w = w->c.mass / (double)n;
    w->L = w->c.mass;
    w->wall = (w->c.bottom == EW_DSMC_WALL || w->c.bottom == EW_DSMC_BOX);
    /* a plate of zero amplitude is the wall; elastic, it moves as the wall */
    if (w->c.bottom == EW_DSMC_PLATE) {
        w->wall = (w->c.plate_amplitude == 0.0);
        w->plate = !(w->wall && w->c.wall_restitution == 1.0);
    }
    w->box = (w->c.bottom == EW_DSMC_BOX);
    if (w->ens != NULL)                /* the Enskog expansion, enskog.c */
        w->sigma = 6.0 * w->c.solid_fraction / DSMC_PI;
    if ((st = ew_dsmc_positions_(w)) != EW_SUCCESS
        || (st = maxwellian_impl(w)) != EW_SUCCESS)
        return st;
    ew_dsmc_expansion_init_(w);
    return w->c.equilibrate > 0 ? equilibrate_impl(w) : EW_SUCCESS;
}

static ew_dsmc_workspace *
alloc_init_impl(const ew_dsmc_config *c, int homogeneous, ew_status *status)
{
    ew_status st;
    ew_dsmc_workspace *w = alloc_impl(c, homogeneous, &st);
    if (w != NULL && (st = init_impl(w)) != EW_SUCCESS) {
        ew_dsmc_free(w);
        w = NULL;
    }
    if (status != NULL)
        *status = st;
    return w;
}

ew_dsmc_workspace *
ew_dsmc_alloc(const ew_dsmc_config *c, ew_status *status)
{
    return alloc_init_impl(c, 0, status);
}

ew_dsmc_workspace *
ew_dsmc_homogeneous_alloc(const ew_dsmc_config *c, ew_status *status)
{
    return alloc_init_impl(c, 1, status);
}

/* The step: dt_factor over the largest collision frequency (pi <g> at
   density 1 in the box, the cell pass's measure in the column), clipped
   to land on t1 (*last = 1). */
static double
step_size_impl(const ew_dsmc_workspace *w, double t1, int *last)
{
    double nu = w->homogeneous ? 4.0 * sqrt(DSMC_PI * w->m.T_tr)   /* pi <g>, rho = 1 */
                               : (w->nu_max > 0.0 ? w->nu_max : 1e-300);
    double dt = w->c.dt_factor / nu;
    *last = 0;
    if (!(dt < t1 - w->t)) {
        dt = t1 - w->t;
        *last = 1;
    }
    return dt;
}

/* After a step: the collision limit, then the monitor every monitor_work
   collisions. */
static ew_status
checks_impl(ew_dsmc_workspace *w)
{
    const ew_dsmc_config *c = &w->c;
    if (w->plate_status != EW_SUCCESS)
        return w->plate_status;
    if (c->max_collisions > 0 && w->collisions > c->max_collisions)
        return EW_EMAXITER;
    if (c->monitor && w->collisions - w->last_monitor >= c->monitor_work) {
        w->last_monitor = w->collisions;
        if (c->monitor(w->t, w->collisions, c->monitor_ctx))
            return EW_EINTR;
    }
    return EW_SUCCESS;
}

ew_status
ew_dsmc_advance(ew_dsmc_workspace *w, double t1)
{
    ew_status st = EW_SUCCESS;
    if (w == NULL)
        return EW_EINVAL;
    if (w->failed != EW_SUCCESS)
        return w->failed;
    if (!(t1 >= w->t && t1 < DSMC_T_END))
        return EW_EDOM;
    while (w->t < t1 && st == EW_SUCCESS) {
        int last;
        double dt = step_size_impl(w, t1, &last);
        if (w->homogeneous)
            ew_dsmc_hcs_step_(w, dt);
        else
            ew_dsmc_expansion_step_(w, dt);
        w->t = last ? t1 : w->t + dt;
        w->steps++;
        st = checks_impl(w);
    }
    if (!w->homogeneous) {
        ew_dsmc_expansion_flush_(w);       /* the step's last half-move */
        ew_dsmc_order_(w);                 /* the frame's order */
    }
    if (st != EW_SUCCESS && st != EW_EINTR)
        w->failed = st;
    return st;
}

double
ew_dsmc_time(const ew_dsmc_workspace *w)
{
    return w != NULL ? w->t : NAN;
}

ew_status
ew_dsmc_get_frame(ew_dsmc_workspace *w, ew_dsmc_frame *f)
{
    if (w == NULL || f == NULL || w->homogeneous)
        return EW_EINVAL;
    ew_dsmc_expansion_frame_(w, f);
    w->frames++;
    return EW_SUCCESS;
}

ew_status
ew_dsmc_get_hcs_frame(ew_dsmc_workspace *w, ew_dsmc_hcs_frame *f)
{
    if (w == NULL || f == NULL || !w->homogeneous)
        return EW_EINVAL;
    ew_dsmc_hcs_frame_(w, f);
    w->frames++;
    return EW_SUCCESS;
}

/* Advance to each output time and hand its frame to the callback. */
static ew_status
run_impl(const ew_dsmc_config *c, const double *t, size_t nt, int homogeneous)
{
    ew_status st = check_times_impl(t, nt);
    ew_dsmc_workspace *w;
    size_t k;

    if (st == EW_SUCCESS && c == NULL)
        st = EW_EINVAL;
    if (st != EW_SUCCESS)
        return st;
    if ((w = alloc_init_impl(c, homogeneous, &st)) == NULL)
        return st;
    for (k = 0; k < nt && st == EW_SUCCESS; k++) {
        if ((st = ew_dsmc_advance(w, t[k])) != EW_SUCCESS)
            break;
        if (homogeneous) {
            ew_dsmc_hcs_frame f;
            ew_dsmc_get_hcs_frame(w, &f);
            if (c->hcs_output && c->hcs_output(&f, c->hcs_output_ctx))
                st = EW_EINTR;
        } else {
            ew_dsmc_frame f;
            ew_dsmc_get_frame(w, &f);
            if (c->output && c->output(&f, c->output_ctx))
                st = EW_EINTR;
        }
    }
    ew_dsmc_free(w);
    return st;
}

ew_status
ew_dsmc_run(const ew_dsmc_config *c, const double *t, size_t nt)
{
    return run_impl(c, t, nt, 0);
}

ew_status
ew_dsmc_homogeneous(const ew_dsmc_config *c, const double *t, size_t nt)
{
    return run_impl(c, t, nt, 1);
}
