/*
 * dsmc.c -- DSMC of the expansion of a column of granular gas into vacuum:
 * the initial positions, the step and the frame (workspace.c drives them).
 *
 * Method (docs/dsmc.md):
 *   - particles of mass w = mass/particles (units of h) on a line x, with
 *     3-D velocities v and surface velocities W, structure of arrays, put
 *     in the order of x after each move (an O(n) sort, sort.c, and a gather
 *     of every array), so that the particles of a cell are contiguous;
 *   - each step: move dt/2, sort, collide in cells of Nc consecutive
 *     particles (a random first-cell size so that cell edges do not stay
 *     with particles), move dt/2 (the symmetric split removes the
 *     first-order bias of collide-then-move); the last half-move is made
 *     in one pass with the next step's first (the same arithmetic), and
 *     smooth spheres gather their velocities in the cell pass;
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
 *     clipped to output times;
 *   - in gravity g > 0 (toward +x) the flights are parabolas, reflected at
 *     the floor from the first root of the quadratic (ew_dsmc_fall_);
 *   - every random number of a step comes from the Philox stream of its
 *     cell (dsmc_cell_stream), and the move, the sort, the gathers and the
 *     cell pass run on the replica's threads (threads.c), each sum taken
 *     per block or cell and added in order: the same bits on any number.
 */
#include "dsmc/dsmc_impl.h"

#include <stdlib.h>
#include <string.h>

size_t
ew_dsmc_nbins_(size_t n, size_t nb)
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

/* The first time s in [0, dt] at which x0 + v0 s + g s^2/2 reaches L, for
   x0 <= L and g > 0: the positive root of (g/2) s^2 + v0 s + c = 0,
   c = x0 - L <= 0, without cancellation (q = -(b + sgn(b) sqrt(D))/2,
   roots q/a and c/q, Numerical Recipes 5.6); *vL the impact speed
   sqrt(v0^2 - 2 g c) >= 0. */
static double
wall_root_impl(double x0, double v0, double g, double L, double dt, double *vL)
{
    double c = x0 < L ? x0 - L : 0.0, D = sqrt(v0 * v0 - 2.0 * g * c), s;
    if (v0 >= 0.0)
        s = (v0 + D > 0.0) ? -2.0 * c / (v0 + D) : 0.0;    /* c/q */
    else
        s = (D - v0) / g;                                   /* q/a */
    *vL = D;
    return s < dt ? s : dt;
}

double
ew_dsmc_fall_(double *x, double *v, double g, double dt, double L, int wall)
{
    double x0 = *x, v0 = *v, vL, r, hop, k, xr;
    double x1 = x0 + dt * (v0 + 0.5 * g * dt);
    if (!wall || x1 <= L) {
        *x = x1;
        *v = v0 + g * dt;
        return 0.0;
    }
    r = dt - wall_root_impl(x0, v0, g, L, dt, &vL);
    hop = 2.0 * vL / g;            /* from the floor back to it at speed vL */
    if (!(hop > 0.0)) {            /* at rest on the floor: it pushes g r */
        *x = L;
        *v = 0.0;
        return g * r;
    }
    k = floor(r / hop);            /* whole hops after the first impact */
    r -= k * hop;
    if (r >= hop) {                /* rounding: the next impact is now */
        r = 0.0;
        k += 1.0;
    } else if (r < 0.0) {
        r = 0.0;
    }
    xr = L - r * (vL - 0.5 * g * r);
    *x = xr < L ? xr : L;
    *v = -vL + g * r;
    return 2.0 * vL * (k + 1.0);
}

/* One particle's flight of dt under gravity (docs/dsmc.md, "Gravity"),
   the wall's impulse per unit mass added to *imp. */
static inline void
gravity_flight_impl(double *x, double *v, double g, double dt, double L, int wall,
                    double *imp)
{
    double x1 = *x + dt * (*v + 0.5 * g * dt);    /* ew_dsmc_fall_'s */
    if (wall && x1 > L) {
        *imp += ew_dsmc_fall_(x, v, g, dt, L, 1);
    } else {
        *x = x1;
        *v += g * dt;
    }
}

/* One particle's straight flight of dt, reflected specularly at x = L
   (and at x = 0 in the box), the walls' impulse added to *imp. */
static inline void
wall_flight_impl(double *x, double *v, double dt, double L, int box, double *imp)
{
    double xi = *x + *v * dt;
    if (xi > L) {
        xi = 2.0 * L - xi;
        *imp += 2.0 * *v;
        *v = -*v;
    } else if (xi < 0.0 && box) {
        xi = -xi;
        *imp += 2.0 * *v;
        *v = -*v;
    }
    *x = xi;
}

/* Stream particles [i0, i1) by h[0], then by h[1] (h[0] = 0: by h[1]
   alone), in one pass: each flight is the arithmetic of a pass of its
   own, so the two give the bits of two passes.  Specular walls at x = L
   (and x = 0 for the box); under gravity parabolas.  The walls' impulse
   per unit mass of each flight goes to imp[0] and imp[1]. */
static void
move_range_impl(ew_dsmc_workspace *s, size_t i0, size_t i1, const double h[2],
                double imp[2])
{
    size_t i;
    double *x = s->x, *vx = s->vx, g = s->c.gravity, L = s->L, a = 0.0, b = 0.0;
    const double h0 = h[0], h1 = h[1];
    const int box = s->box, wall = s->wall;   /* held, not reloaded after stores */
    const int two = h0 > 0.0;
    if (g > 0.0) {
        for (i = i0; i < i1; i++) {
            if (two)
                gravity_flight_impl(&x[i], &vx[i], g, h0, L, wall, &a);
            gravity_flight_impl(&x[i], &vx[i], g, h1, L, wall, &b);
        }
    } else if (!wall && two) {
        for (i = i0; i < i1; i++) {
            double xi = x[i] + vx[i] * h0;
            x[i] = xi + vx[i] * h1;
        }
    } else if (!wall) {
        for (i = i0; i < i1; i++)
            x[i] += vx[i] * h1;
    } else if (two) {
        for (i = i0; i < i1; i++) {
            wall_flight_impl(&x[i], &vx[i], h0, L, box, &a);
            wall_flight_impl(&x[i], &vx[i], h1, L, box, &b);
        }
    } else {
        for (i = i0; i < i1; i++)
            wall_flight_impl(&x[i], &vx[i], h1, L, box, &b);
    }
    imp[0] = a;
    imp[1] = b;
}

/* Part p of the move: its blocks of DSMC_CHUNK particles, the impulses of
   each block's two flights kept apart (chunk[2 c], chunk[2 c + 1]). */
static void
move_task(ew_dsmc_workspace *s, size_t p, size_t parts)
{
    size_t nch = (s->n + DSMC_CHUNK - 1) / DSMC_CHUNK, c;
    const double h[2] = {s->task_dt0, s->task_dt};
    for (c = dsmc_split(nch, p, parts); c < dsmc_split(nch, p + 1, parts); c++) {
        size_t i0 = c * DSMC_CHUNK, i1 = i0 + DSMC_CHUNK < s->n ? i0 + DSMC_CHUNK : s->n;
        move_range_impl(s, i0, i1, h, &s->chunk[2 * c]);
    }
}

/* Every particle's flight of the deferred half-move s->pending (if any)
   and then of dt (dt = 0: the deferred one alone), in one pass on the
   threads; the impulses of the blocks added in block order, the deferred
   flight's first, as two passes would add them (the vibrating floor's
   moves are never deferred: plate.c). */
static void
move_impl(ew_dsmc_workspace *s, double dt)
{
    size_t nch = (s->n + DSMC_CHUNK - 1) / DSMC_CHUNK, c;
    double imp0 = 0.0, imp1 = 0.0;
    if (s->plate) {                /* nothing deferred: dt > 0 */
        if (dt > 0.0)
            ew_dsmc_plate_move_(s, dt);
        return;
    }
    s->task_dt0 = dt > 0.0 ? s->pending : 0.0;
    s->task_dt = dt > 0.0 ? dt : s->pending;
    s->pending = 0.0;
    if (!(s->task_dt > 0.0))
        return;
    ew_dsmc_parallel_(s, move_task);
    if (!s->wall)
        return;
    if (s->task_dt0 > 0.0) {
        for (c = 0; c < nch; c++)
            imp0 += s->chunk[2 * c];
        s->wall_impulse += s->w * imp0;
    }
    for (c = 0; c < nch; c++)
        imp1 += s->chunk[2 * c + 1];
    s->wall_impulse += s->w * imp1;
}

void
ew_dsmc_expansion_flush_(ew_dsmc_workspace *s)
{
    move_impl(s, 0.0);
    if (s->w_dirty) {              /* smooth: wx, wy served the gathers */
        memset(s->wx, 0, s->n * sizeof(double));
        memset(s->wy, 0, s->n * sizeof(double));
        s->w_dirty = 0;
    }
}

/* The order of the positions (ew_dsmc_sort_): the word buffer that holds
   it becomes s->perm, the other s->spare. */
static void
sort_impl(ew_dsmc_workspace *s)
{
    uint64_t *r = ew_dsmc_sort_parallel_(s);
    if (r != s->perm) {
        s->spare = s->perm;
        s->perm = r;
    }
}

/* Part p of a gather: task_dst[i] = task_src[index of rank i]. */
static void
gather_task(ew_dsmc_workspace *s, size_t p, size_t parts)
{
    const uint64_t *r = s->perm;
    const double *src = s->task_src;
    double *dst = s->task_dst;
    size_t i, i1 = dsmc_split(s->n, p + 1, parts);
    for (i = dsmc_split(s->n, p, parts); i < i1; i++)
        dst[i] = src[(uint32_t)r[i]];
}

/* The same for x, with the ranks the particles moved by. */
static void
gather_x_task(ew_dsmc_workspace *s, size_t p, size_t parts)
{
    const uint64_t *r = s->perm;
    const double *src = s->task_src;
    double *dst = s->task_dst;
    size_t i, i1 = dsmc_split(s->n, p + 1, parts), moved = 0;
    for (i = dsmc_split(s->n, p, parts); i < i1; i++) {
        uint32_t q = (uint32_t)r[i];
        dst[i] = src[q];
        moved += q > i ? q - i : i - q;
    }
    s->part[p].moved = moved;
}

/* *arr gathered into the order of s->perm by way of s->spare, which takes
   the old array's place (fn: gather_task, or gather_x_task for x). */
static void
gather_impl(ew_dsmc_workspace *s, double **arr, dsmc_task_fn fn)
{
    s->task_src = *arr;
    s->task_dst = (double *)(void *)s->spare;
    ew_dsmc_parallel_(s, fn);
    s->spare = (uint64_t *)(void *)*arr;
    *arr = s->task_dst;
}

/* Every particle array in the order of s->perm (the surface velocities of
   smooth spheres stay zero and need none); returns the ranks the particles
   moved by, sum |i - old index| (between the inversions and twice the
   inversions, the moves an insertion sort would make: Diaconis and Graham
   1977). */
static size_t
gather_all_impl(ew_dsmc_workspace *s)
{
    double **arr[7] = {&s->x, &s->vx, &s->vy, &s->vz, &s->wx, &s->wy, &s->wz};
    size_t moved = 0, p;
    int a, na = s->rule.smooth ? 4 : 7;
    gather_impl(s, arr[0], gather_x_task);
    for (p = 0; p < s->parts; p++)
        moved += s->part[p].moved;
    for (a = 1; a < na; a++)
        gather_impl(s, arr[a], gather_task);
    return moved;
}

/* Smooth spheres gather their velocities in the cell pass instead, each
   cell's just before it is used (cells_task): x alone here, then vx, vy,
   vz take the spare buffer and the zero surface velocities wx, wy as their
   new arrays (task_old the old ones).  The same values in the same places
   as gather_all_impl, with one read of the order and no second pass over
   the velocities; wx and wy are zeroed again by ew_dsmc_expansion_flush_.
   Not for rough spheres (no spare arrays), the Enskog pass (enskog.c) or a
   rough run's relaxation with smooth collisions (s->w_zero = 0). */
static size_t
gather_x_impl(ew_dsmc_workspace *s)
{
    size_t moved = 0, p;
    gather_impl(s, &s->x, gather_x_task);
    for (p = 0; p < s->parts; p++)
        moved += s->part[p].moved;
    s->task_old[0] = s->vx;
    s->task_old[1] = s->vy;
    s->task_old[2] = s->vz;
    s->vx = (double *)(void *)s->spare;
    s->vy = s->wx;
    s->vz = s->wy;
    return moved;
}

/* After the cell pass of gather_x_impl: the old velocity arrays become the
   spare buffer and the (dirty) wx, wy. */
static void
gather_done_impl(ew_dsmc_workspace *s)
{
    s->spare = (uint64_t *)(void *)s->task_old[0];
    s->wx = s->task_old[1];
    s->wy = s->task_old[2];
    s->task_old[0] = s->task_old[1] = s->task_old[2] = NULL;
    s->w_dirty = 1;
}

/* Ranks [i0, i1) of the velocities from the old arrays (gather_x_impl). */
static void
gather_cell_impl(ew_dsmc_workspace *s, size_t i0, size_t i1)
{
    const uint64_t *r = s->perm;
    const double *ox = s->task_old[0], *oy = s->task_old[1], *oz = s->task_old[2];
    double *vx = s->vx, *vy = s->vy, *vz = s->vz;
    size_t i;
    for (i = i0; i < i1; i++) {
        uint32_t q = (uint32_t)r[i];
        vx[i] = ox[q];
        vy[i] = oy[q];
        vz[i] = oz[q];
    }
}

size_t
ew_dsmc_order_(ew_dsmc_workspace *s)
{
    sort_impl(s);
    return gather_all_impl(s);
}

/* t = 0: uniform positions on [0, L] (density 1: x = h), sorted (the
   velocities are drawn after, in this order).  EW_EINTR if the monitor
   asks to stop. */
ew_status
ew_dsmc_positions_(ew_dsmc_workspace *s)
{
    const size_t n = s->n;
    size_t i;

    for (i = 0; i < n; i++) {
        if ((i & DSMC_POLL_MASK) == 0 && ew_dsmc_poll_(s))
            return EW_EINTR;
        s->x[i] = s->L * dsmc_uniform(&s->rng);
    }
    if (ew_dsmc_poll_(s))
        return EW_EINTR;
    sort_impl(s);
    gather_impl(s, &s->x, gather_task);
    if (ew_dsmc_poll_(s))
        return EW_EINTR;
    return EW_SUCCESS;
}

void
ew_dsmc_edges_(const ew_dsmc_workspace *s, size_t i0, size_t i1, double *lo, double *hi)
{
    const double *x = s->x;
    size_t n = s->n;
    if (i0 > 0)
        *lo = 0.5 * (x[i0 - 1] + x[i0]);
    else if (s->box)
        *lo = 0.0;
    else
        *lo = (n > 1) ? x[0] - 0.5 * (x[1] - x[0]) : x[0] - 0.5;
    if (i1 < n)
        *hi = 0.5 * (x[i1 - 1] + x[i1]);
    else if (s->wall)
        *hi = s->L;
    else
        *hi = (n > 1) ? x[n - 1] + 0.5 * (x[n - 1] - x[n - 2]) : x[n - 1] + 0.5;
}

/* The cell [i0, i1): sum of squared deviations from its mean velocity
   (*ss) and the largest one (returned). */
static double
cell_spread_impl(const ew_dsmc_workspace *s, size_t i0, size_t i1, double *ss)
{
    const double *vx = s->vx, *vy = s->vy, *vz = s->vz;
    double mx = 0.0, my = 0.0, mz = 0.0, r2 = 0.0, sum = 0.0, k = (double)(i1 - i0);
    size_t i;
    for (i = i0; i < i1; i++) {
        mx += vx[i]; my += vy[i]; mz += vz[i];
    }
    mx /= k; my /= k; mz /= k;
    for (i = i0; i < i1; i++) {
        double a = vx[i] - mx, b = vy[i] - my, c = vz[i] - mz;
        double q = a * a + b * b + c * c;
        sum += q;
        r2 = q > r2 ? q : r2;
    }
    *ss = sum;
    return r2;
}

/* The candidates of a cell of k particles in a step dt: (k - 2) w / span,
   span = x_last - x_first (k - 1 Poisson spacings), is an unbiased
   estimate of the density; each of the k particles collides at pi rho <g>,
   each collision counted once. */
static double
cell_candidates_impl(const ew_dsmc_workspace *s, size_t i0, size_t k, double gmax, double dt)
{
    double span = s->x[i0 + k - 1] - s->x[i0];
    return span > 0.0 ? 0.5 * (double)k * (double)(k - 2) * s->w * DSMC_PI * gmax * dt / span
                      : 0.0;
}

/* The cells of a step: groups of Nc consecutive particles, the first of
   random size (from the step's own stream), the last taking a remainder
   below kmin.  Returns their number. */
static size_t
layout_impl(ew_dsmc_workspace *s, uint64_t step)
{
    const size_t n = s->n, nc = s->c.cell_particles;
    const size_t kmin = (nc + 1) / 2 > 3 ? (nc + 1) / 2 : 3;
    size_t i0 = 0, size, ncell = 0;
    dsmc_stream st;

    dsmc_cell_stream(s, &st, step, DSMC_STEP_CELL);
    size = kmin + (size_t)dsmc_st_below(&st, nc);
    while (i0 < n) {
        size_t i1 = i0 + size;
        dsmc_cell *cl = &s->cells[ncell++];
        if (i1 > n || n - i1 < kmin)
            i1 = n;
        cl->i0 = (uint32_t)i0;
        cl->k = (uint32_t)(i1 - i0);
        size = nc;
        i0 = i1;
    }
    return ncell;
}

/* Part p of the cell pass: for each of its cells the length, the spread
   of the velocities and, for dt > 0, the candidates and collisions, every
   number from the cell's own stream (step, cell index). */
static void
cells_task(ew_dsmc_workspace *s, size_t p, size_t parts)
{
    const size_t ncell = s->task_ncell;
    const double dt = s->task_dt;
    const uint64_t step = dt > 0.0 ? (uint64_t)s->steps : DSMC_INIT_STEP;
    size_t j, j1 = dsmc_split(ncell, p + 1, parts), coll = 0, cand = 0;

    for (j = dsmc_split(ncell, p, parts); j < j1; j++) {
        dsmc_cell *cl = &s->cells[j];
        size_t i0 = cl->i0, k = cl->k;
        double lo, hi, r2, gmax, lost = 0.0;
        dsmc_stream st;
        size_t mc;
        cl->len = 0.0;
        cl->lost = 0.0;
        if (s->task_old[0] != NULL)
            gather_cell_impl(s, i0, i0 + k);
        if (k < 3)
            continue;
        ew_dsmc_edges_(s, i0, i0 + k, &lo, &hi);
        r2 = cell_spread_impl(s, i0, i0 + k, &cl->ss);
        if (!(hi - lo > 0.0))
            continue;
        cl->len = hi - lo;
        if (!(dt > 0.0))
            continue;
        gmax = 2.0 * sqrt(r2);
        dsmc_cell_stream(s, &st, step, j);
        mc = dsmc_round_impl(&st, cell_candidates_impl(s, i0, k, gmax, dt));
        if (mc > 0)
            coll += ew_dsmc_pairs_(s, &st, i0, k, mc, gmax, &lost);
        cand += mc;
        cl->lost = lost;
    }
    s->part[p].coll = coll;
    s->part[p].cand = cand;
}

/* After the cell pass, in cell order: the collision frequency pi rho <g>,
   <g> = 4 sqrt(T/pi) for a Maxwellian, measured over blocks of at least
   EW_DSMC_BLOCK particles so that its maximum is not that of the noise,
   and the energy lost. */
static void
cells_finish_impl(ew_dsmc_workspace *s, size_t ncell)
{
    double nu_max = 0.0, blen = 0.0, bss = 0.0, lost = 0.0;
    size_t j, bk = 0, p;
    for (j = 0; j < ncell; j++) {
        const dsmc_cell *cl = &s->cells[j];
        if (!(cl->len > 0.0))
            continue;
        blen += cl->len;
        bss += cl->ss;
        bk += cl->k;
        lost += cl->lost;
        if (bk >= EW_DSMC_BLOCK || (size_t)cl->i0 + cl->k == s->n) {
            double dens = (double)bk * s->w / blen;
            double nu = dens * 4.0 * sqrt(DSMC_PI * bss / (3.0 * (double)(bk - 1)));
            nu_max = nu > nu_max ? nu : nu_max;
            blen = bss = 0.0;
            bk = 0;
        }
    }
    s->nu_max = nu_max;
    s->dissipated += s->w * lost;
    for (p = 0; p < s->parts; p++) {
        s->collisions += s->part[p].coll;
        s->candidates += s->part[p].cand;
    }
}

/* The cell pass (dt = 0: the measure alone) on the threads. */
static void
cells_impl(ew_dsmc_workspace *s, double dt)
{
    s->task_ncell = layout_impl(s, dt > 0.0 ? (uint64_t)s->steps : DSMC_INIT_STEP);
    s->task_dt = dt;
    if (s->ens != NULL)
        ew_dsmc_enskog_cells_(s, dt);
    else
        ew_dsmc_parallel_(s, cells_task);
    cells_finish_impl(s, s->task_ncell);
    if (s->ens != NULL)
        s->nu_max = s->enskog_nu;   /* the Enskog rate, enskog.c */
}

void
ew_dsmc_expansion_init_(ew_dsmc_workspace *s)
{
    double px = 0.0;
    size_t i;
    for (i = 0; i < s->n; i++)
        px += s->vx[i];
    s->p0 = s->w * px;
    cells_impl(s, 0.0);
}

/* One step: move dt/2, sort and gather, collide in cells, move dt/2
   (symmetric split), with the CPU time of each phase if asked.  The last
   half-move is deferred (s->pending) and made in one pass with the next
   step's first, or by ew_dsmc_expansion_flush_ before the particles are
   read; on the vibrating floor it is made at once.  Smooth spheres gather
   their velocities in the cell pass (gather_x_impl). */
void
ew_dsmc_expansion_step_(ew_dsmc_workspace *s, double dt)
{
    const int timers = s->c.timers;
    double t0 = 0.0, t1 = 0.0;
    int fused;

    if (timers) t0 = dsmc_cpu_seconds();
    move_impl(s, 0.5 * dt);
    if (timers) { t1 = dsmc_cpu_seconds(); s->t_move += t1 - t0; t0 = t1; }
    sort_impl(s);
    if (timers) { t1 = dsmc_cpu_seconds(); s->t_sort += t1 - t0; t0 = t1; }
    fused = s->w_zero && s->rule.smooth && s->ens == NULL;
    s->moves += fused ? gather_x_impl(s) : gather_all_impl(s);
    if (timers) { t1 = dsmc_cpu_seconds(); s->t_gather += t1 - t0; t0 = t1; }
    cells_impl(s, dt);
    if (fused)
        gather_done_impl(s);
    if (timers) { t1 = dsmc_cpu_seconds(); s->t_collide += t1 - t0; t0 = t1; }
    if (s->plate) {
        move_impl(s, 0.5 * dt);
        if (timers) { t1 = dsmc_cpu_seconds(); s->t_move += t1 - t0; }
    } else {
        s->pending = 0.5 * dt;     /* made with the next step's first half */
    }
}

/* Bin b of the sorted particles into the arrays of the
   frame; adds its energy and momentum to *etot, *px, its kinetic energies
   to *ke, *ke_naive. */
static void
bin_impl(ew_dsmc_workspace *s, size_t b, double *etot, double *px, double *ke,
         double *ke_naive)
{
    const size_t n = s->n, nb = s->c.bin_particles, nbins = s->nbins;
    double *h = s->bins, *dh = h + nbins, *X = dh + nbins, *rho = X + nbins;
    double *u = rho + nbins, *Txx = u + nbins, *Ttr = Txx + nbins;
    double *Trot = Ttr + nbins;
    const double w = s->w, kap = s->c.kappa;
    size_t i0 = b * nb, i1 = (b + 1 == nbins) ? n : i0 + nb, k = i1 - i0, i;
    double lo, hi, sx = 0, m[3] = {0, 0, 0}, q[3] = {0, 0, 0}, r = 0, mr[3] = {0, 0, 0};
    double kk = (double)k, km1 = (double)(k > 1 ? k - 1 : 1);

    ew_dsmc_edges_(s, i0, i1, &lo, &hi);
    for (i = i0; i < i1; i++) {
        sx += s->x[i];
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
        *etot += 0.5 * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i])
               + 0.5 * kap * (s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i]);
        *px += s->vx[i];
    }
    h[b] = w * 0.5 * (double)(i0 + i1);
    dh[b] = w * kk;
    X[b] = sx / kk;
    rho[b] = (hi > lo && k > 1) ? km1 * w / (hi - lo) : NAN;
    u[b] = m[0];
    Txx[b] = k > 1 ? q[0] / km1 : NAN;
    Ttr[b] = k > 1 ? (q[0] + q[1] + q[2]) / (3.0 * km1) : NAN;
    Trot[b] = k > 1 ? kap * r / (3.0 * km1) : NAN;
    *ke_naive += 0.5 * dh[b] * m[0] * m[0];
    *ke += 0.5 * dh[b] * (m[0] * m[0] - (k > 1 ? Txx[b] / kk : 0.0));
}

/* sum w g (L - x): the potential energy per area relative to x = L. */
static double
potential_impl(const ew_dsmc_workspace *s)
{
    double sum = 0.0;
    size_t i;
    if (s->c.gravity == 0.0)
        return 0.0;
    for (i = 0; i < s->n; i++)
        sum += s->L - s->x[i];
    return s->w * s->c.gravity * sum;
}

void
ew_dsmc_expansion_frame_(ew_dsmc_workspace *s, ew_dsmc_frame *f)
{
    const size_t nbins = s->nbins;
    double ke = 0.0, ke_naive = 0.0, etot = 0.0, px = 0.0;
    size_t b;

    for (b = 0; b < nbins; b++)
        bin_impl(s, b, &etot, &px, &ke, &ke_naive);
    f->index = s->frames;
    f->t = s->t;
    f->nbins = nbins;
    f->h = s->bins;
    f->dh = f->h + nbins;
    f->X = f->dh + nbins;
    f->rho = f->X + nbins;
    f->u = f->rho + nbins;
    f->T_xx = f->u + nbins;
    f->T_tr = f->T_xx + nbins;
    f->T_rot = f->T_tr + nbins;
    f->kinetic = ke;
    f->kinetic_naive = ke_naive;
    f->momentum = -(s->w * px - s->p0);
    f->kinetic_total = s->w * etot;
    f->dissipated = s->dissipated;
    f->wall_impulse = s->wall_impulse;
    f->potential = potential_impl(s);
    f->front = s->x[0];
    f->collisions = s->collisions;
    f->candidates = s->candidates;
    f->majorant_over = s->enskog_over;
    f->steps = s->steps;
    f->sort_moves = s->moves;
    f->seconds = dsmc_cpu_seconds() - s->cpu0 + ew_dsmc_pool_cpu_(s->pool);
    f->t_sort = s->t_sort;
    f->t_cells = s->t_cells;
    f->t_collide = s->t_collide;
    f->t_move = s->t_move;
    f->injected = s->injected;
    f->t_gather = s->t_gather;
    f->virial = s->virial;
}
