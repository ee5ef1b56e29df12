/*
 * workspace.c -- configuration, allocation and the initial state of the
 * molecular dynamics.
 */
#define _DEFAULT_SOURCE 1          /* madvise */
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "md/md_impl.h"

/* Ask for huge pages (2 MiB) where the system gives them on request
   (Linux transparent huge pages in "madvise" mode) over the whole 2 MiB
   pages inside [p, p + bytes): at N = 1e5 and above the random accesses
   of the events reach more 4 kB pages than the TLB holds.  Only a hint:
   the contents and the results do not change. */
void
md_huge(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    uintptr_t a = (uintptr_t)p, lo, hi, huge = (uintptr_t)1 << 21;
    if (p == NULL || bytes < 2 * huge)
        return;
    lo = (a + huge - 1) & ~(huge - 1);
    hi = (a + bytes) & ~(huge - 1);
    if (hi > lo)
        (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

void
ew_md_config_init(ew_md_config *c)
{
    memset(c, 0, sizeof *c);
    c->e = 1.0;
    c->beta = -1.0;
    c->kappa = EW_KAPPA_SOLID_SPHERE;
    c->phi = 0.1;
    c->particles = EW_MD_PARTICLES;
    c->T_tr0 = 1.0;
    c->theta0 = 1.0;
    c->t_c = 0.0;
    c->equilibrate = EW_MD_EQUILIBRATE;
    c->seed[0] = 1;
    c->monitor_work = (size_t)1 << 20;
    c->geometry = EW_MD_BOX;
    c->width = EW_MD_WIDTH;
    c->bin_particles = EW_MD_BIN;
    c->cluster_cell = EW_MD_CLUSTER_CELL;
    c->wall_restitution = EW_MD_WALL_RESTITUTION;
}

/* Cells per side m of the clustering index over a side of length side
   (sigma): floor(side / cluster_cell), at most cells (the cell list's
   count per side, so that the counters never outnumber the list's
   heads), at least 1. */
uint32_t
md_cluster_side(const ew_md_config *c, double side, uint32_t cells)
{
    double m = floor(side / c->cluster_cell);
    if (!(m >= 1.0))
        return 1;
    return m > (double)cells ? cells : (uint32_t)m;
}

/* Gravity and the plate: g in [0, EW_MD_GRAVITY_MAX] and 0 without a
   floor; the plate needs g > 0, its amplitude, frequency and restitution
   in range (in the core's units too) and, below restitution 1, the TC
   model (which bounds the contacts per unit time: docs/md.md). */
static ew_status
floor_check_impl(const ew_md_config *c)
{
    ew_dsmc_plate p;
    if (!(c->gravity >= 0.0 && c->gravity <= EW_MD_GRAVITY_MAX))
        return EW_EDOM;
    if (c->gravity > 0.0 && c->geometry != EW_MD_WALL && c->geometry != EW_MD_PLATE)
        return EW_EDOM;
    if (c->geometry != EW_MD_PLATE)
        return EW_SUCCESS;
    if (!(c->gravity > 0.0) || !(c->plate_amplitude >= 0.0 && c->plate_amplitude <= EW_MD_PLATE_MAX)
        || !(c->plate_frequency > 0.0 && c->plate_frequency <= EW_MD_PLATE_MAX)
        || !(c->wall_restitution > 0.0 && c->wall_restitution <= 1.0)
        || (c->wall_restitution < 1.0 && !(c->t_c > 0.0)))
        return EW_EDOM;
    return md_plate_units(c, &p);
}

/* The column's own checks: its width, bins, t_end, phi within random
   addition, a length of at least sigma and a grid within 32-bit cells. */
static ew_status
column_check_impl(const ew_md_config *c)
{
    double L;
    uint32_t nx, ny;
    if (c->bin_particles < EW_MD_BIN_MIN || c->bin_particles > c->particles)
        return EW_EINVAL;
    if (!(c->width >= EW_MD_WIDTH_MIN && c->width <= EW_MD_WIDTH_MAX)
        || !(c->phi <= EW_MD_RSA_MAX) || !(c->t_end >= 0.0 && c->t_end <= 1e300))
        return EW_EDOM;
    md_column_geometry(c, &L, &nx, &ny);
    if (!(L >= 1.0) || (double)nx * ny * ny > 2147483648.0)
        return EW_EDOM;
    return floor_check_impl(c);
}

ew_status
ew_md_config_check(const ew_md_config *c)
{
    ew_dsmc_rule rule;
    if (c == NULL)
        return EW_EINVAL;
    if (c->particles < EW_MD_PARTICLES_MIN || c->particles > EW_MD_PARTICLES_MAX
        || c->equilibrate > EW_MD_EQUILIBRATE_MAX || c->monitor_work == 0
        || (unsigned)c->geometry >= EW_MD_GEOMETRY_COUNT)
        return EW_EINVAL;
    if ((c->seed[0] | c->seed[1] | c->seed[2] | c->seed[3]) == 0)
        return EW_EDOM;
    if (c->geometry == EW_MD_BOX && c->gravity != 0.0)
        return EW_EDOM;
    if (!(c->phi >= EW_MD_PHI_MIN && c->phi <= EW_MD_PHI_MAX)
        || !(c->T_tr0 >= EW_MD_SCALE_MIN && c->T_tr0 <= EW_MD_SCALE_MAX)
        || !(c->theta0 >= 0.0 && c->theta0 <= EW_MD_THETA_MAX)
        || !(c->t_c >= 0.0 && c->t_c <= EW_MD_TC_MAX)
        || !(c->cluster_cell >= EW_MD_CLUSTER_CELL_MIN
             && c->cluster_cell <= EW_MD_CLUSTER_CELL_MAX))
        return EW_EDOM;
    if (c->geometry != EW_MD_BOX) {
        ew_status st = column_check_impl(c);
        if (st != EW_SUCCESS)
            return st;
    }
    return ew_dsmc_rule_init(&rule, c->e, c->beta, c->kappa);
}

/* Box side and cells per side: cells at least sigma wide, at most about
   MD_CELLS_MAX N of them, and at least 3 per side (the particle limits
   ensure it). */
static void
geometry_impl(const ew_md_config *c, double *L, uint32_t *nc)
{
    double n = (double)c->particles, side = cbrt(n * MD_PI / (6.0 * c->phi));
    double m = floor(side), cap = floor(cbrt(MD_CELLS_MAX * n));
    if (m > cap)
        m = cap;
    if (m < 3.0)
        m = 3.0;
    *L = side;
    *nc = (uint32_t)m;
}

/* The workspace's geometry, box or column. */
static void
geometry_impl_all(ew_md_workspace *w)
{
    const ew_md_config *c = &w->c;
    if (c->geometry == EW_MD_BOX) {
        geometry_impl(c, &w->L, &w->nc);
        w->cell = w->L / (double)w->nc;
        w->nx = w->ny = w->nc;
        w->cx = w->cy = w->cell;
        w->Ly = w->L;
        w->tscale = 1.0;
    } else {
        md_column_geometry(c, &w->L, &w->nx, &w->ny);
        w->cx = w->L / (double)w->nx;
        w->cy = c->width / (double)w->ny;
        w->Ly = c->width;
        w->cell = w->cx < w->cy ? w->cx : w->cy;
        w->column = 1;
        w->wall = c->geometry == EW_MD_WALL;
        w->tscale = 6.0 * c->phi / MD_PI;       /* sigma in units of (7) */
    }
    w->xlo = 0.0;
    w->tc = c->t_c / w->tscale;                 /* the caller's time to ours */
    w->cm = w->column ? md_cluster_side(c, c->width, w->ny) : md_cluster_side(c, w->L, w->nc);
}

size_t
ew_md_bytes(const ew_md_config *c)
{
    ew_md_config k = *c;
    double L;
    uint32_t nc;
    size_t n, base;
    if (k.particles < EW_MD_PARTICLES_MIN)
        k.particles = EW_MD_PARTICLES_MIN;
    if (k.particles > EW_MD_PARTICLES_MAX)
        k.particles = EW_MD_PARTICLES_MAX;
    if (!(k.phi >= EW_MD_PHI_MIN && k.phi <= EW_MD_PHI_MAX))
        k.phi = EW_MD_PHI_MAX;
    n = k.particles;
    base = sizeof(ew_md_workspace) + 3 * MD_LINE
           + n * (sizeof(md_particle) + sizeof(md_qnode) + 4 * sizeof(double)
                  + sizeof(uint64_t))
           + (md_queue_slots(n) + 1) * sizeof(uint32_t);
    if (k.geometry != EW_MD_BOX) {
        if (!(k.width >= EW_MD_WIDTH_MIN && k.width <= EW_MD_WIDTH_MAX))
            k.width = EW_MD_WIDTH_MIN;
        if (!(k.t_end >= 0.0 && k.t_end <= 1e300))
            k.t_end = 1e300;
        if (!(k.T_tr0 >= EW_MD_SCALE_MIN && k.T_tr0 <= EW_MD_SCALE_MAX))
            k.T_tr0 = EW_MD_SCALE_MAX;
        uint32_t nx, ny, m;
        md_column_geometry(&k, &L, &nx, &ny);
        m = md_cluster_side(&k, k.width, ny);
        return base + md_column_extra_bytes(&k) + (size_t)m * m * sizeof(uint32_t);
    }
    geometry_impl(&k, &L, &nc);
    {
        uint32_t m = md_cluster_side(&k, L, nc);
        return base + ((size_t)nc * nc * nc + (size_t)m * m * m) * sizeof(uint32_t);
    }
}

void
ew_md_free(ew_md_workspace *w)
{
    if (w == NULL)
        return;
    free(w->pmem);
    free(w->W);
    free(w->tlast);
    free(w->ncoll);
    free(w->qmem);
    free(w->bucket);
    free(w->head);
    free(w->key);
    free(w->bins);
    free(w->ccount);
    free(w);
}

ew_md_workspace *
ew_md_alloc(const ew_md_config *c, ew_status *status)
{
    ew_md_workspace *w;
    ew_status st = ew_md_config_check(c);
    size_t n;
    if (st != EW_SUCCESS) {
        if (status != NULL)
            *status = st;
        return NULL;
    }
    if ((w = calloc(1, sizeof *w)) == NULL) {
        if (status != NULL)
            *status = EW_ENOMEM;
        return NULL;
    }
    w->c = *c;
    n = c->particles;
    w->n = (uint32_t)n;
    geometry_impl_all(w);
    w->pmem = malloc(n * sizeof(md_particle) + MD_LINE);
    w->W = malloc(3 * n * sizeof(double));
    w->tlast = malloc(n * sizeof(double));
    w->ncoll = malloc(n * sizeof(uint64_t));
    w->nb = (uint32_t)md_queue_slots(n);
    w->qmem = malloc(n * sizeof(md_qnode) + MD_LINE);
    w->bucket = malloc(((size_t)w->nb + 1) * sizeof(uint32_t));
    w->head = malloc((size_t)w->nx * w->ny * w->ny * sizeof(uint32_t));
    w->ccount = malloc((size_t)w->cm * w->cm * (w->column ? 1 : w->cm) * sizeof(uint32_t));
    if ((w->column && md_column_alloc(w) != EW_SUCCESS) || w->pmem == NULL || w->W == NULL
        || w->tlast == NULL || w->ncoll == NULL || w->qmem == NULL
        || w->bucket == NULL || w->head == NULL || w->ccount == NULL) {
        ew_md_free(w);
        if (status != NULL)
            *status = EW_ENOMEM;
        return NULL;
    }
    md_huge(w->pmem, n * sizeof(md_particle) + MD_LINE);
    md_huge(w->W, 3 * n * sizeof(double));
    md_huge(w->tlast, n * sizeof(double));
    md_huge(w->ncoll, n * sizeof(uint64_t));
    md_huge(w->qmem, n * sizeof(md_qnode) + MD_LINE);
    md_huge(w->bucket, ((size_t)w->nb + 1) * sizeof(uint32_t));
    md_huge(w->head, (size_t)w->nx * w->ny * w->ny * sizeof(uint32_t));
    w->p = (md_particle *)((char *)w->pmem
                           + (MD_LINE - (uintptr_t)w->pmem % MD_LINE) % MD_LINE);
    w->q = (md_qnode *)((char *)w->qmem + (MD_LINE - (uintptr_t)w->qmem % MD_LINE) % MD_LINE);
    ew_dsmc_rule_init(&w->rule, c->e, c->beta, c->kappa);
    ew_dsmc_rule_init(&w->elastic, 1.0, -1.0, c->kappa);
    ew_dsmc_rng_seed(&w->rng, c->seed);
    if (status != NULL)
        *status = EW_SUCCESS;
    return w;
}

/* ---- the initial state ------------------------------------------------- */
static int
overlaps_impl(const ew_md_workspace *w, const double x[3])
{
    uint32_t cells[27];
    int m, nn = md_neighbours(w, md_cell_of(w, x), cells);
    for (m = 0; m < nn; m++) {
        uint32_t q = w->head[cells[m]];
        for (; q != MD_NONE; q = w->p[q].next) {
            double d[3] = {w->p[q].r[0] - x[0], w->p[q].r[1] - x[1],
                           w->p[q].r[2] - x[2]};
            md_image(w, d);
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 1.0)
                return 1;
        }
    }
    return 0;
}

/* Random sequential addition: uniform trial positions, rejected while
   they overlap a particle already placed. */
static ew_status
place_random_impl(ew_md_workspace *w)
{
    uint32_t i;
    for (i = 0; i < w->n; i++) {
        size_t tries = 0;
        double *x = w->p[i].r;
        do {
            if (tries++ == EW_MD_RSA_TRIES * (size_t)w->n)
                return EW_EFAILED;
            x[0] = w->L * ew_dsmc_rng_uniform(&w->rng);
            x[1] = w->Ly * ew_dsmc_rng_uniform(&w->rng);
            x[2] = w->Ly * ew_dsmc_rng_uniform(&w->rng);
        } while (overlaps_impl(w, x));
        md_cell_insert(w, i, md_cell_of(w, x));
    }
    return EW_SUCCESS;
}

/* The first N sites of an FCC lattice of m^3 cells with 4 m^3 >= N, in an
   order that spreads the vacancies: site s = p mod (4 m^3) for p = s0 +
   k * stride with a stride coprime to the site count. */
static ew_status
place_lattice_impl(ew_md_workspace *w)
{
    static const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5},
                                       {0, 0.5, 0.5}};
    uint32_t m = (uint32_t)ceil(cbrt((double)w->n / 4.0) - 1e-9), i;
    uint64_t sites, stride;
    double a;
    while (4ull * m * m * m < w->n)
        m++;
    sites = 4ull * m * m * m;
    a = w->L / (double)m;
    if (a / sqrt(2.0) < 1.0 + 1e-9)
        return EW_EDOM;
    stride = sites / w->n;
    for (i = 0; i < w->n; i++) {
        uint64_t s = (i * stride) % sites, cellno = s / 4;
        double *x = w->p[i].r;
        int d;
        uint64_t k[3] = {cellno % m, (cellno / m) % m, cellno / ((uint64_t)m * m)};
        for (d = 0; d < 3; d++)
            x[d] = a * ((double)k[d] + basis[s % 4][d] + 0.25);
        md_cell_insert(w, i, md_cell_of(w, x));
    }
    return EW_SUCCESS;
}

/* Number the particles cell by cell, so that neighbours in space are
   near in memory (W, not yet drawn, holds the positions meanwhile). */
static void
renumber_impl(ew_md_workspace *w)
{
    uint32_t ncells = w->nx * w->ny * w->ny, c, i, k = 0;
    int d;
    for (c = 0; c < ncells; c++)
        for (i = w->head[c]; i != MD_NONE; i = w->p[i].next, k++)
            for (d = 0; d < 3; d++)
                w->W[3 * k + d] = w->p[i].r[d];
    for (c = 0; c < ncells; c++)
        w->head[c] = MD_NONE;
    for (i = 0; i < w->n; i++) {
        for (d = 0; d < 3; d++)
            w->p[i].r[d] = w->W[3 * i + d];
        md_cell_insert(w, i, md_cell_of(w, w->p[i].r));
    }
}

/* Maxwellian velocities at exactly T_tr0 with zero mean; surface
   velocities at T_rot = theta0 T_tr0 (T_rot = kappa <W_i^2>). */
static void
velocities_impl(ew_md_workspace *w)
{
    double mean[3] = {0, 0, 0}, s2 = 0.0, scale, sw;
    uint32_t i, d, n = w->n;
    for (i = 0; i < n; i++)
        for (d = 0; d < 3; d++)
            w->p[i].v[d] = ew_dsmc_rng_normal(&w->rng);
    for (i = 0; i < n; i++)
        for (d = 0; d < 3; d++)
            mean[d] += w->p[i].v[d] / (double)n;
    for (i = 0; i < n; i++)
        for (d = 0; d < 3; d++) {
            w->p[i].v[d] -= mean[d];
            s2 += w->p[i].v[d] * w->p[i].v[d];
        }
    scale = sqrt(w->c.T_tr0 * 3.0 * (double)n / s2);
    for (i = 0; i < n; i++)
        for (d = 0; d < 3; d++)
            w->p[i].v[d] *= scale;
    sw = w->rule.smooth ? 0.0 : sqrt(w->c.theta0 * w->c.T_tr0 / w->c.kappa);
    for (i = 0; i < 3 * n; i++)
        w->W[i] = sw * ew_dsmc_rng_normal(&w->rng);
}

/* Restart the clock at the current internal time. */
static void
restart_impl(ew_md_workspace *w)
{
    w->t_origin = w->t;
    w->t_user = 0.0;
    w->t_last = w->t_frame = w->t;
    w->collisions = w->elastic_collisions = w->events = 0;
    w->virial = w->Kint = 0.0;
    w->pc_n = w->pc_gn = w->pc_gn2 = w->pc_gt2 = w->pc_cm2 = w->pc_K = 0.0;
}

ew_status
ew_md_init(ew_md_workspace *w)
{
    ew_status st;
    uint32_t i, ncells;
    if (w == NULL)
        return EW_EINVAL;
    w->grav = 0.0;               /* gravity and the plate from t = 0 on */
    w->plate = 0;
    w->status = EW_SUCCESS;
    if (w->column) {             /* a grid grown by an earlier run shrinks */
        double L;
        md_column_geometry(&w->c, &L, &w->nx, &w->ny);
        w->xlo = 0.0;
    }
    ncells = w->nx * w->ny * w->ny;
    for (i = 0; i < ncells; i++)
        w->head[i] = MD_NONE;
    w->t = 0.0;
    st = w->c.phi <= EW_MD_RSA_MAX ? place_random_impl(w) : place_lattice_impl(w);
    if (st != EW_SUCCESS)
        return st;
    renumber_impl(w);
    velocities_impl(w);
    w->K = 0.0;
    for (i = 0; i < w->n; i++) {
        w->p[i].tp = 0.0;
        w->tlast[i] = -INFINITY;
        w->ncoll[i] = 0;
        w->K += 0.5 * (w->p[i].v[0] * w->p[i].v[0] + w->p[i].v[1] * w->p[i].v[1]
                       + w->p[i].v[2] * w->p[i].v[2]);
    }
    w->order_every = w->order_wait = MD_ORDER_EVENTS * (size_t)w->n;
    w->since_order = 0;
    w->equilibrating = w->c.equilibrate > 0;    /* the column's walls at 0 */
    md_queue_reset(w);
    for (i = 0; i < w->n; i++)
        md_predict(w, i, 0.0);
    restart_impl(w);
    w->ready = 1;
    w->final = 0;
    if (w->c.equilibrate > 0) {
        st = md_run(w, INFINITY, w->c.equilibrate * (size_t)w->n);
        if (st != EW_SUCCESS && st != EW_EMAXITER) {
            w->equilibrating = 0;
            w->ready = 0;
            return st;
        }
    }
    if (w->column && (st = md_column_start(w)) != EW_SUCCESS) {
        w->ready = 0;
        return st;
    }
    w->equilibrating = 0;
    for (i = 0; i < w->n; i++)
        w->tlast[i] = -INFINITY;
    md_order(w);
    if (w->column) {             /* the momentum's origin, in the new order */
        w->p0 = 0.0;
        for (i = 0; i < w->n; i++)
            w->p0 += w->p[i].v[0];
    }
    restart_impl(w);
    return EW_SUCCESS;
}

ew_status
ew_md_get_state(const ew_md_workspace *w, size_t n, double *r, double *v, double *W)
{
    uint32_t i;
    int d;
    if (w == NULL || r == NULL || v == NULL || W == NULL || !w->ready || w->column
        || n != (size_t)w->n)
        return EW_EINVAL;
    for (i = 0; i < w->n; i++) {
        double x[3];
        md_position(w, i, w->t, x);
        md_velocity(w, i, w->t, &v[3 * (size_t)i]);
        for (d = 0; d < 3; d++) {
            if (x[d] < 0.0)                /* within round-off of [0, L) */
                x[d] += w->L;
            if (x[d] >= w->L)
                x[d] -= w->L;
            r[3 * (size_t)i + d] = x[d];
            W[3 * (size_t)i + d] = w->W[3 * (size_t)i + d];
        }
    }
    return EW_SUCCESS;
}
