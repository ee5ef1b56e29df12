/*
 * dsmc.c -- DSMC of the expansion of a column of granular gas into vacuum.
 *
 * Method (docs/dsmc.md):
 *   - particles of mass w = mass/particles (units of h) on a line x, with
 *     3-D velocities v and surface velocities W, structure of arrays, kept
 *     sorted by x;
 *   - each step: move dt/2, sort, collide in cells of Nc consecutive
 *     particles (a random first-cell size so that cell edges do not stay
 *     with particles), move dt/2 (the symmetric split removes the
 *     first-order bias of collide-then-move);
 *   - the density of a cell of k particles is (k - 2) w / span, span the
 *     distance from its first to its last particle: for Poisson-distributed
 *     positions span is a sum of k - 1 exponential spacings and the
 *     estimate is unbiased (k w / span, say, would overestimate the
 *     collision rate by k/(k - 2), 67 % for 5-particle cells);
 *   - no-time-counter selection with the exact bound g_max = 2 max |v - vbar|
 *     of the cell (no pair can exceed it, so the acceptance g/g_max is never
 *     clipped) and stochastic rounding of the candidate number;
 *   - impact normals with density (g.n) over the hemisphere (hard spheres);
 *   - dt = dt_factor / (largest cell collision frequency pi rho <g>),
 *     clipped to output times.
 */
#include "dsmc/dsmc_impl.h"

#include <stdlib.h>
#include <string.h>

/* steps between gathers of the velocities into the sorted order */
#define DSMC_REORDER 8

/* particles over which the step's collision frequency is measured */
#define DSMC_BLOCK 256

typedef struct {
    size_t i0, k, m;               /* first particle, size, candidates    */
    double gmax;
} dsmc_cell;

typedef struct {
    const ew_dsmc_config *c;
    ew_dsmc_rule rule;
    ew_dsmc_rng rng;
    size_t n, nbins;
    double w, L;
    int wall, box;
    dsmc_key *key;                 /* positions in sorted order + ids     */
    double *vx, *vy, *vz, *wx, *wy, *wz;   /* velocities, by id           */
    double *tmp;                   /* gather buffer                       */
    double *bins;                  /* 9 arrays of nbins                   */
    dsmc_cell *cells;              /* cells with candidates this step     */
    double t, dissipated, wall_impulse, p0;
    size_t collisions, candidates, steps, last_monitor, moves;
    double nu_max;
    double cpu0, t_sort, t_cells, t_collide, t_move;
} dsmc_state;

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
    c->cell_particles = 10;
    c->bin_particles = 50;
    c->dt_factor = 0.2;
    c->seed[0] = 1;
    c->monitor_work = 1u << 20;
}

static size_t
nbins_impl(size_t n, size_t nb)
{
    size_t k = n / nb;
    if (k == 0)
        return 1;
    /* a remainder of at least nb/2 particles, and of at least 2 (the
       unbiased density and temperatures of a bin need two), makes a bin
       of its own; a smaller one joins the last bin */
    if (n - k * nb >= 2 && n - k * nb >= (nb + 1) / 2)
        k++;
    return k;
}

size_t
ew_dsmc_bytes(size_t particles, size_t cell_particles, size_t bin_particles)
{
    size_t nb = bin_particles >= 2 ? nbins_impl(particles, bin_particles) : 1;
    size_t ncell = particles / (cell_particles >= 2 ? cell_particles : 2) + 2;
    return 7 * particles * sizeof(double) + particles * sizeof(dsmc_key)
           + 9 * nb * sizeof(double) + ncell * sizeof(dsmc_cell) + sizeof(dsmc_state);
}

/* Stream every particle by dt; specular walls at x = L (and x = 0 for the
   box). */
static void
move_impl(dsmc_state *s, double dt)
{
    size_t i, n = s->n;
    dsmc_key *key = s->key;
    double *vx = s->vx, L = s->L, imp = 0.0;
    if (!s->wall) {
        for (i = 0; i < n; i++)
            key[i].x += vx[key[i].id] * dt;
        return;
    }
    for (i = 0; i < n; i++) {
        uint32_t q = key[i].id;
        double xi = key[i].x + vx[q] * dt;
        if (xi > L) {
            xi = 2.0 * L - xi;
            imp += 2.0 * vx[q];
            vx[q] = -vx[q];
        } else if (xi < 0.0 && s->box) {
            xi = -xi;
            imp += 2.0 * vx[q];
            vx[q] = -vx[q];
        }
        key[i].x = xi;
    }
    s->wall_impulse += s->w * imp;
}

/* Put the velocity arrays in the sorted order (ids become 0..n-1). */
static void
reorder_impl(dsmc_state *s)
{
    double **arr[6] = {&s->vx, &s->vy, &s->vz, &s->wx, &s->wy, &s->wz};
    size_t i, n = s->n;
    dsmc_key *key = s->key;
    for (int a = 0; a < 6; a++) {
        double *src = *arr[a], *dst = s->tmp;
        for (i = 0; i < n; i++)
            dst[i] = src[key[i].id];
        *arr[a] = dst;
        s->tmp = src;
    }
    for (i = 0; i < n; i++)
        key[i].id = (uint32_t)i;
}

static int
cmp_key(const void *a, const void *b)
{
    double x = ((const dsmc_key *)a)->x, y = ((const dsmc_key *)b)->x;
    return (x > y) - (x < y);
}

/* Edges of the group [i0, i1) of sorted particles. */
static void
edges_impl(const dsmc_state *s, size_t i0, size_t i1, double *lo, double *hi)
{
    const dsmc_key *x = s->key;
    size_t n = s->n;
    if (i0 > 0)
        *lo = 0.5 * (x[i0 - 1].x + x[i0].x);
    else if (s->box)
        *lo = 0.0;
    else
        *lo = (n > 1) ? x[0].x - 0.5 * (x[1].x - x[0].x) : x[0].x - 0.5;
    if (i1 < n)
        *hi = 0.5 * (x[i1 - 1].x + x[i1].x);
    else if (s->wall)
        *hi = s->L;
    else
        *hi = (n > 1) ? x[n - 1].x + 0.5 * (x[n - 1].x - x[n - 2].x) : x[n - 1].x + 0.5;
}

/* The cell pass: group the sorted particles into cells, measure each
   cell (length, mean velocity, largest deviation, temperature), the
   largest collision frequency, and the candidate number of the step. */
static size_t
cells_impl(dsmc_state *s, double dt)
{
    const size_t n = s->n, nc = s->c->cell_particles;
    const double *vx = s->vx, *vy = s->vy, *vz = s->vz;
    const dsmc_key *key = s->key;
    double nu_max = 0.0, blen = 0.0, bss = 0.0;
    size_t i0 = 0, size, ncell = 0, bk = 0;
    const double w = s->w;

    const size_t kmin = (nc + 1) / 2 > 3 ? (nc + 1) / 2 : 3;

    size = kmin + (size_t)dsmc_below(&s->rng, nc);
    while (i0 < n) {
        size_t i1 = i0 + size, k, i, mc;
        double lo, hi, len, mx = 0.0, my = 0.0, mz = 0.0, r2 = 0.0, ss = 0.0;
        double nu, dens, M;
        if (i1 > n || n - i1 < kmin)
            i1 = n;
        k = i1 - i0;
        size = nc;
        if (k < 3) {
            i0 = i1;
            continue;
        }
        edges_impl(s, i0, i1, &lo, &hi);
        len = hi - lo;
        for (i = i0; i < i1; i++) {
            uint32_t p = key[i].id;
            mx += vx[p]; my += vy[p]; mz += vz[p];
        }
        mx /= (double)k; my /= (double)k; mz /= (double)k;
        for (i = i0; i < i1; i++) {
            uint32_t p = key[i].id;
            double a = vx[p] - mx, b = vy[p] - my, c = vz[p] - mz;
            double q = a * a + b * b + c * c;
            ss += q;
            r2 = q > r2 ? q : r2;
        }
        if (!(len > 0.0)) {
            i0 = i1;
            continue;
        }
        /* collision frequency pi rho <g>, <g> = 4 sqrt(T/pi) for a
           Maxwellian, measured over blocks of at least DSMC_BLOCK
           particles so that its maximum is not that of the noise */
        blen += len;
        bss += ss;
        bk += k;
        if (bk >= DSMC_BLOCK || i1 == n) {
            dens = (double)bk * w / blen;
            nu = dens * 4.0 * sqrt(DSMC_PI * bss / (3.0 * (double)(bk - 1)));
            nu_max = nu > nu_max ? nu : nu_max;
            blen = bss = 0.0;
            bk = 0;
        }
        if (dt > 0.0) {
            double gmax = 2.0 * sqrt(r2);
            /* (k - 2) w / span, span = x_last - x_first (k - 1 Poisson
               spacings), is an unbiased estimate of the density; each of the
               k particles collides at pi rho <g>, each collision counted once */
            double span = key[i1 - 1].x - key[i0].x;
            M = span > 0.0 ? 0.5 * (double)k * (double)(k - 2) * w * DSMC_PI * gmax * dt / span
                           : 0.0;
            mc = (size_t)M;
            if (dsmc_uniform(&s->rng) < M - (double)mc)
                mc++;
            if (mc > 0) {
                dsmc_cell *cl = &s->cells[ncell++];
                cl->i0 = i0;
                cl->k = k;
                cl->m = mc;
                cl->gmax = gmax;
            }
        }
        i0 = i1;
    }
    s->nu_max = nu_max;
    return ncell;
}

/* The collisions of the step in the cells the cell pass selected. */
static void
collide_impl(dsmc_state *s, size_t ncell)
{
    double *vx = s->vx, *vy = s->vy, *vz = s->vz;
    double *wx = s->wx, *wy = s->wy, *wz = s->wz;
    const dsmc_key *key = s->key;
    double lost = 0.0;
    size_t cand = 0, coll = 0, j;

    for (j = 0; j < ncell; j++) {
        const size_t i0 = s->cells[j].i0, k = s->cells[j].k, mc = s->cells[j].m;
        const double gmax = s->cells[j].gmax;
        size_t m;
        for (m = 0; m < mc; m++) {
            size_t a = (size_t)dsmc_below(&s->rng, k);
            size_t b = (size_t)dsmc_below(&s->rng, k - 1);
            double g[3], g2, u, nrm[3], inv;
            if (b >= a)
                b++;
            a = key[i0 + a].id;
            b = key[i0 + b].id;
            g[0] = vx[a] - vx[b];
            g[1] = vy[a] - vy[b];
            g[2] = vz[a] - vz[b];
            g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
            u = dsmc_uniform(&s->rng) * gmax;
            if (!(u * u < g2))
                continue;
            inv = 1.0 / sqrt(g2);
            g[0] *= inv; g[1] *= inv; g[2] *= inv;
            dsmc_impact_normal(&s->rng, g, nrm);
            lost += dsmc_collide_soa(&s->rule, nrm, vx, vy, vz, wx, wy, wz, a, b);
            coll++;
        }
        cand += mc;
    }
    s->dissipated += s->w * lost;
    s->collisions += coll;
    s->candidates += cand;
}

static int
output_impl(dsmc_state *s, size_t index)
{
    const ew_dsmc_config *c = s->c;
    const size_t n = s->n, nb = c->bin_particles, nbins = s->nbins;
    double *h = s->bins, *dh = h + nbins, *X = dh + nbins, *rho = X + nbins;
    double *u = rho + nbins, *Txx = u + nbins, *Ttr = Txx + nbins;
    double *Trot = Ttr + nbins;
    double ke = 0.0, ke_naive = 0.0, etot = 0.0, px = 0.0;
    const double w = s->w, kap = c->kappa;
    size_t b, i;
    ew_dsmc_frame f;

    reorder_impl(s);               /* ids are now 0..n-1 */

    for (b = 0; b < nbins; b++) {
        size_t i0 = b * nb, i1 = (b + 1 == nbins) ? n : i0 + nb, k = i1 - i0;
        double lo, hi, sx = 0, m[3] = {0, 0, 0}, q[3] = {0, 0, 0}, r = 0, mr[3] = {0, 0, 0};
        double kk = (double)k, km1 = (double)(k > 1 ? k - 1 : 1);
        edges_impl(s, i0, i1, &lo, &hi);
        for (i = i0; i < i1; i++) {
            sx += s->key[i].x;
            m[0] += s->vx[i]; m[1] += s->vy[i]; m[2] += s->vz[i];
            mr[0] += s->wx[i]; mr[1] += s->wy[i]; mr[2] += s->wz[i];
        }
        for (int d = 0; d < 3; d++) {
            m[d] /= kk;
            mr[d] /= kk;
        }
        for (i = i0; i < i1; i++) {
            double a = s->vx[i] - m[0], bb = s->vy[i] - m[1], cc = s->vz[i] - m[2];
            double d0 = s->wx[i] - mr[0], d1 = s->wy[i] - mr[1], d2 = s->wz[i] - mr[2];
            q[0] += a * a; q[1] += bb * bb; q[2] += cc * cc;
            r += d0 * d0 + d1 * d1 + d2 * d2;
            etot += 0.5 * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i])
                  + 0.5 * kap * (s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i]);
            px += s->vx[i];
        }
        h[b] = w * 0.5 * (double)(i0 + i1);
        dh[b] = w * kk;
        X[b] = sx / kk;
        rho[b] = (hi > lo && k > 1) ? km1 * w / (hi - lo) : NAN;
        u[b] = m[0];
        Txx[b] = k > 1 ? q[0] / km1 : NAN;
        Ttr[b] = k > 1 ? (q[0] + q[1] + q[2]) / (3.0 * km1) : NAN;
        Trot[b] = k > 1 ? kap * r / (3.0 * km1) : NAN;
        ke_naive += 0.5 * dh[b] * m[0] * m[0];
        ke += 0.5 * dh[b] * (m[0] * m[0] - (k > 1 ? Txx[b] / kk : 0.0));
    }
    f.index = index;
    f.t = s->t;
    f.nbins = nbins;
    f.h = h; f.dh = dh; f.X = X; f.rho = rho; f.u = u;
    f.T_xx = Txx; f.T_tr = Ttr; f.T_rot = Trot;
    f.kinetic = ke;
    f.kinetic_naive = ke_naive;
    f.momentum = -(w * px - s->p0);
    f.kinetic_total = w * etot;
    f.dissipated = s->dissipated;
    f.wall_impulse = s->wall_impulse;
    f.front = s->key[0].x;
    f.collisions = s->collisions;
    f.candidates = s->candidates;
    f.steps = s->steps;
    f.sort_moves = s->moves;
    f.seconds = dsmc_cpu_seconds() - s->cpu0;
    f.t_sort = s->t_sort;
    f.t_cells = s->t_cells;
    f.t_collide = s->t_collide;
    f.t_move = s->t_move;
    return c->output ? c->output(&f, c->output_ctx) : 0;
}

static ew_status
check_impl(const ew_dsmc_config *c, const double *t, size_t nt)
{
    size_t k;
    if (c == NULL || (nt > 0 && t == NULL))
        return EW_EINVAL;
    /* Bounds at which no speed, square or sum over 2^32 particles can
       overflow and no bin mass can underflow (docs/hardening.md, 8-10). */
    if (!(c->T_tr0 >= EW_DSMC_SCALE_MIN && c->T_tr0 <= EW_DSMC_SCALE_MAX)
        || !(c->theta0 >= 0.0 && c->theta0 <= EW_DSMC_SCALE_MAX)
        || !(c->mass >= EW_DSMC_SCALE_MIN && c->mass <= EW_DSMC_SCALE_MAX)
        || !(c->dt_factor > 0.0 && c->dt_factor <= 1.0))
        return EW_EDOM;
    if (c->particles < 3 || c->particles > ((size_t)1 << 32) - 1
        || c->cell_particles < 3 || c->cell_particles > c->particles
        || c->bin_particles < 2 || c->bin_particles > c->particles
        || (c->bottom != EW_DSMC_WALL && c->bottom != EW_DSMC_VACUUM
            && c->bottom != EW_DSMC_BOX))
        return EW_EINVAL;
    for (k = 0; k < nt; k++)
        if (!(t[k] >= 0.0 && t[k] < 1e300) || (k > 0 && !(t[k] > t[k - 1])))
            return EW_EDOM;
    return EW_SUCCESS;
}

ew_status
ew_dsmc_run(const ew_dsmc_config *c, const double *t, size_t nt)
{
    dsmc_state s;
    ew_status st;
    size_t i, k, n;
    double sdv, sdw, px = 0.0;
    double *mem;

    if ((st = check_impl(c, t, nt)) != EW_SUCCESS)
        return st;
    memset(&s, 0, sizeof s);
    s.c = c;
    if ((st = ew_dsmc_rule_init(&s.rule, c->e, c->beta, c->kappa)) != EW_SUCCESS)
        return st;
    if ((st = ew_dsmc_rng_seed(&s.rng, c->seed)) != EW_SUCCESS)
        return st;
    s.cpu0 = dsmc_cpu_seconds();
    n = s.n = c->particles;
    s.nbins = nbins_impl(n, c->bin_particles);
    s.w = c->mass / (double)n;
    s.L = c->mass;
    s.wall = (c->bottom == EW_DSMC_WALL || c->bottom == EW_DSMC_BOX);
    s.box = (c->bottom == EW_DSMC_BOX);
    mem = malloc((7 * n + 9 * s.nbins) * sizeof(double));
    s.key = malloc(n * sizeof(dsmc_key));
    s.cells = malloc((n / c->cell_particles + 2) * sizeof(dsmc_cell));
    if (mem == NULL || s.cells == NULL || s.key == NULL) {
        free(mem);
        free(s.cells);
        free(s.key);
        return EW_ENOMEM;
    }
    s.vx = mem; s.vy = s.vx + n; s.vz = s.vy + n;
    s.wx = s.vz + n; s.wy = s.wx + n; s.wz = s.wy + n;
    s.tmp = s.wz + n;
    s.bins = s.tmp + n;

    /* t = 0: uniform positions on [0, L] (density 1: x = h), Maxwellian
       v at T_tr0 and W at T_rot = theta0 T_tr0 (T_rot = kappa <W_i^2>). */
    for (i = 0; i < n; i++)
        s.key[i].x = s.L * dsmc_uniform(&s.rng);
    qsort(s.key, n, sizeof(dsmc_key), cmp_key);
    for (i = 0; i < n; i++) {
        s.key[i].id = (uint32_t)i;
        s.key[i].pad = 0;
    }
    sdv = sqrt(c->T_tr0);
    sdw = sqrt(c->theta0 * c->T_tr0 / c->kappa);
    for (i = 0; i < n; i++) {
        s.vx[i] = sdv * dsmc_normal(&s.rng);
        s.vy[i] = sdv * dsmc_normal(&s.rng);
        s.vz[i] = sdv * dsmc_normal(&s.rng);
        px += s.vx[i];
    }
    for (i = 0; i < n; i++) {
        if (c->beta == -1.0 || sdw == 0.0) {
            s.wx[i] = s.wy[i] = s.wz[i] = 0.0;
        } else {
            s.wx[i] = sdw * dsmc_normal(&s.rng);
            s.wy[i] = sdw * dsmc_normal(&s.rng);
            s.wz[i] = sdw * dsmc_normal(&s.rng);
        }
    }
    s.p0 = s.w * px;
    cells_impl(&s, 0.0);

    st = EW_SUCCESS;
    for (k = 0; k < nt && st == EW_SUCCESS; k++) {
        while (s.t < t[k]) {
            double dt = c->dt_factor / (s.nu_max > 0.0 ? s.nu_max : 1e-300);
            double t0 = 0.0, t1 = 0.0;
            size_t ncell;
            int last = 0;
            if (!(dt < t[k] - s.t) ) {
                dt = t[k] - s.t;
                last = 1;
            }
            if (c->timers) t0 = dsmc_cpu_seconds();
            move_impl(&s, 0.5 * dt);
            if (c->timers) { t1 = dsmc_cpu_seconds(); s.t_move += t1 - t0; t0 = t1; }
            s.moves += ew_dsmc_sort_keys_(s.key, n);
            if (s.steps % DSMC_REORDER == DSMC_REORDER - 1)
                reorder_impl(&s);
            if (c->timers) { t1 = dsmc_cpu_seconds(); s.t_sort += t1 - t0; t0 = t1; }
            ncell = cells_impl(&s, dt);
            if (c->timers) { t1 = dsmc_cpu_seconds(); s.t_cells += t1 - t0; t0 = t1; }
            collide_impl(&s, ncell);
            if (c->timers) { t1 = dsmc_cpu_seconds(); s.t_collide += t1 - t0; t0 = t1; }
            move_impl(&s, 0.5 * dt);
            if (c->timers) { t1 = dsmc_cpu_seconds(); s.t_move += t1 - t0; }
            s.t = last ? t[k] : s.t + dt;
            s.steps++;
            if (c->max_collisions > 0 && s.collisions > c->max_collisions) {
                st = EW_EMAXITER;
                break;
            }
            if (c->monitor && s.collisions - s.last_monitor >= c->monitor_work) {
                s.last_monitor = s.collisions;
                if (c->monitor(s.t, s.collisions, c->monitor_ctx)) {
                    st = EW_EINTR;
                    break;
                }
            }
        }
        ew_dsmc_sort_keys_(s.key, n);
        if (st == EW_SUCCESS && output_impl(&s, k))
            st = EW_EINTR;
    }
    free(mem);
    free(s.cells);
    free(s.key);
    return st;
}
