/*
 * test_md.c -- C tests of the molecular dynamics: the pair prediction,
 * configuration checks, conservation, no overlap, reproducibility of
 * interrupted and piecewise runs, the TC model and the collision limit;
 * the column's checks, conservation and the invariant of its grid.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "md/md_impl.h"
#include "ew_test.h"

static void
test_pair_time(ew_test_state *T)
{
    double dr[3] = {3.0, 0.0, 0.0}, dv[3] = {-2.0, 0.0, 0.0};
    EW_CHECK(T, md_pair_time(dr, dv) == 1.0, "head-on: %g", md_pair_time(dr, dv));
    dv[0] = 2.0;
    EW_CHECK(T, isinf(md_pair_time(dr, dv)), "receding pair scheduled");
    dv[0] = -1.0; dv[1] = 0.0;
    dr[1] = 1.5;                      /* passes at distance 1.5 */
    EW_CHECK(T, isinf(md_pair_time(dr, dv)), "a miss scheduled");
    dr[0] = 1.0 - 1e-13; dr[1] = 0.0; /* overlap by round-off, approaching */
    EW_CHECK(T, md_pair_time(dr, dv) == 0.0, "overlapping pair not now");
    dv[0] = 1.0;                      /* overlapping but receding */
    EW_CHECK(T, isinf(md_pair_time(dr, dv)), "overlapping receding pair scheduled");
    /* a near-graze: t = 10 - sqrt(1 - y^2); the rounding of y^2 (1e-16)
       enters 1 - y^2 = 2e-6 amplified, about 4e-15 of t */
    dr[0] = 10.0; dr[1] = 1.0 - 1e-6; dv[0] = -1.0; dv[1] = 0.0;
    {
        long double y = 1.0L - 1e-6L, want = 10.0L - sqrtl(1.0L - y * y);
        double t = md_pair_time(dr, dv);
        EW_CHECK(T, fabsl(t - want) < 2e-14L * want, "graze: %.17g want %.17Lg", t, want);
    }
}

static void
test_config(ew_test_state *T)
{
    ew_md_config c;
    ew_status st;
    ew_md_config_init(&c);
    EW_CHECK(T, ew_md_config_check(&c) == EW_SUCCESS, "defaults rejected");
    EW_CHECK(T, ew_md_config_check(NULL) == EW_EINVAL, "NULL accepted");
    c.particles = EW_MD_PARTICLES_MIN - 1;
    EW_CHECK(T, ew_md_alloc(&c, &st) == NULL && st == EW_EINVAL, "few particles: %d", st);
    ew_md_config_init(&c);
    c.phi = EW_MD_PHI_MAX * 1.01;
    EW_CHECK(T, ew_md_alloc(&c, &st) == NULL && st == EW_EDOM, "phi: %d", st);
    c.phi = NAN;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "NaN phi");
    c.phi = EW_MD_PHI_MIN;
    EW_CHECK(T, ew_md_config_check(&c) == EW_SUCCESS, "smallest phi rejected");
    c.phi = 1e-253;    /* a box of side 1e84 sigma: would never equilibrate */
    EW_CHECK(T, ew_md_alloc(&c, &st) == NULL && st == EW_EDOM, "phi 1e-253: %d", st);
    c.geometry = EW_MD_VACUUM;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "column, phi 1e-253");
    ew_md_config_init(&c);
    c.e = 0.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "e = 0");
    ew_md_config_init(&c);
    c.t_c = -1.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "t_c < 0");
    ew_md_config_init(&c);
    memset(c.seed, 0, sizeof c.seed);
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "zero seed");
    EW_CHECK(T, ew_md_advance(NULL, 1.0) == EW_EINVAL, "advance(NULL)");
    EW_CHECK(T, ew_md_init(NULL) == EW_EINVAL, "init(NULL)");
    ew_md_free(NULL);
    /* an FCC lattice of 4 * 3^3 + 1 sites does not fit at phi = 0.5 */
    ew_md_config_init(&c);
    c.particles = 109;
    c.phi = 0.5;
    {
        ew_md_workspace *w = ew_md_alloc(&c, &st);
        EW_CHECK(T, w != NULL && ew_md_init(w) == EW_EDOM, "tight lattice accepted");
        EW_CHECK(T, ew_md_advance(w, 1.0) == EW_EINVAL, "advance before init");
        ew_md_free(w);
    }
}

static ew_md_workspace *
make(ew_md_config *c, double phi, double e, double beta)
{
    ew_status st;
    ew_md_workspace *w;
    c->phi = phi;
    c->e = e;
    c->beta = beta;
    c->particles = 500;
    w = ew_md_alloc(c, &st);
    if (w != NULL && ew_md_init(w) != EW_SUCCESS) {
        ew_md_free(w);
        return NULL;
    }
    return w;
}

/* Advance in steps of dt until at least ncoll collisions; the last frame. */
static ew_status
run_until(ew_md_workspace *w, double dt, size_t ncoll, ew_md_frame *f)
{
    ew_status st;
    double t = 0.0;
    do {
        t += dt;
        if ((st = ew_md_advance(w, t)) != EW_SUCCESS)
            return st;
        ew_md_get_frame(w, f);
    } while (f->collisions < ncoll);
    return EW_SUCCESS;
}

/* e = 1, smooth and perfectly rough: energy and momentum conserved, no
   overlap, at a dilute state, one of random addition's densest and on a
   melted lattice. */
static void
test_conservation(ew_test_state *T)
{
    const double phis[] = {0.05, 0.3, 0.45}, betas[] = {-1.0, 1.0};
    size_t a, b;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 2; b++) {
            ew_md_config c;
            ew_md_frame f0, f1;
            double d = 0.0, p[3] = {0, 0, 0};
            uint32_t i;
            int k;
            ew_md_workspace *w;
            ew_md_config_init(&c);
            w = make(&c, phis[a], 1.0, betas[b]);
            EW_CHECK(T, w != NULL, "init at phi %g", phis[a]);
            if (w == NULL)
                continue;
            ew_md_get_frame(w, &f0);
            EW_CHECK(T, run_until(w, 1.0, 20000, &f1) == EW_SUCCESS, "run");
            EW_CHECK(T, fabs(f1.energy - f0.energy) < 1e-12 * f0.energy,
                     "phi %g beta %g: energy %.17g -> %.17g after %zu collisions",
                     phis[a], betas[b], f0.energy, f1.energy, f1.collisions);
            EW_CHECK(T, ew_md_min_distance(w, &d) == EW_SUCCESS && d > 1.0 - 1e-10,
                     "phi %g: overlap, min distance %.17g", phis[a], d);
            for (i = 0; i < w->n; i++)
                for (k = 0; k < 3; k++)
                    p[k] += w->p[i].v[k];
            EW_CHECK(T, fabs(p[0]) + fabs(p[1]) + fabs(p[2]) < 1e-11 * w->n,
                     "momentum %g %g %g", p[0], p[1], p[2]);
            EW_CHECK(T, (f1.T_rot > 0.0) == (betas[b] > -1.0), "T_rot %g", f1.T_rot);
            EW_CHECK(T, f1.Z > 1.0 && isfinite(f1.pressure), "Z %g", f1.Z);
            ew_md_free(w);
        }
}

static int
stop_at(double t, size_t collisions, void *ctx)
{
    size_t *calls = ctx;
    (void)t;
    (void)collisions;
    return ++*calls == 3;
}

/* advance(t_a), advance(t_b) is advance(t_b) (events do not depend on
   where the clock stops), an interrupted run resumes to the same state, and
   the same seed gives the same bits. */
static void
test_reproducible(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w1, *w2;
    ew_md_frame f1, f2;
    size_t calls = 0;
    ew_status st;
    ew_md_config_init(&c);
    c.e = 0.9;
    c.beta = 0.2;
    c.particles = 400;
    c.monitor = stop_at;
    c.monitor_ctx = &calls;
    c.monitor_work = 1000;
    c.equilibrate = 1;        /* 400 collisions, under 3000 events */
    w1 = ew_md_alloc(&c, &st);
    EW_CHECK(T, w1 != NULL && ew_md_init(w1) == EW_SUCCESS, "init");
    calls = 0;                /* the stop comes at the third call of the run */
    c.monitor = NULL;
    w2 = ew_md_alloc(&c, &st);
    EW_CHECK(T, w2 != NULL && ew_md_init(w2) == EW_SUCCESS, "init");
    if (w1 == NULL || w2 == NULL)
        return;
    st = ew_md_advance(w1, 5.0);
    EW_CHECK(T, st == EW_EINTR, "monitor did not stop: %d", st);
    EW_CHECK(T, ew_md_advance(w1, 2.5) == EW_SUCCESS
             && ew_md_advance(w1, 5.0) == EW_SUCCESS, "resume");
    EW_CHECK(T, ew_md_advance(w1, 4.0) == EW_EDOM, "backwards accepted");
    EW_CHECK(T, ew_md_advance(w2, 5.0) == EW_SUCCESS, "run");
    ew_md_get_frame(w1, &f1);
    ew_md_get_frame(w2, &f2);
    EW_CHECK(T, f1.collisions == f2.collisions && f1.energy == f2.energy
             && f1.T_rot == f2.T_rot && f1.a2 == f2.a2,
             "pieces differ: %zu %zu collisions, energy %.17g %.17g", f1.collisions,
             f2.collisions, f1.energy, f2.energy);
    EW_CHECK(T, f1.energy < 0.99 * 1.5 * 400 * (1.0 + c.theta0), "no cooling");
    ew_md_free(w1);
    ew_md_free(w2);
}

/* The TC model: with t_c beyond the run every collision after a
   particle's first is elastic; without it none is.  max_collisions stops
   with EW_EMAXITER, finally. */
static void
test_tc_and_limit(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_frame f;
    ew_status st;
    ew_md_config_init(&c);
    c.e = 0.5;
    c.particles = 300;
    c.t_c = 1e6;
    w = ew_md_alloc(&c, &st);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "init");
    if (w == NULL)
        return;
    EW_CHECK(T, ew_md_advance(w, 20.0) == EW_SUCCESS, "run");
    ew_md_get_frame(w, &f);
    EW_CHECK(T, f.elastic > 0 && f.collisions - f.elastic <= c.particles,
             "TC: %zu of %zu elastic", f.elastic, f.collisions);
    ew_md_free(w);
    c.t_c = 0.0;
    c.max_collisions = 1000;
    w = ew_md_alloc(&c, &st);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "init");
    if (w == NULL)
        return;
    EW_CHECK(T, ew_md_advance(w, 1e6) == EW_EMAXITER, "no EW_EMAXITER");
    EW_CHECK(T, ew_md_advance(w, 2e6) == EW_EMAXITER, "EW_EMAXITER not final");
    ew_md_get_frame(w, &f);
    EW_CHECK(T, f.elastic == 0 && f.collisions == 1000, "%zu elastic, %zu collisions",
             f.elastic, f.collisions);
    ew_md_free(w);
}

/* The layout and the queue after a run of N = 1001: the particle
   records start 64-byte lines; every particle is once in the queue, in
   the slot of its event's time, no earlier than the clock or the top
   (md_queue_check); every particle is in the list of the cell it
   records, once. */
static void
test_layout_and_heap(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_status st;
    uint32_t k, bad = 0, ncells, seen = 0, q;
    ew_md_config_init(&c);
    c.particles = 1001;
    c.phi = 0.2;
    w = ew_md_alloc(&c, &st);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "init");
    if (w == NULL)
        return;
    EW_CHECK(T, (uintptr_t)w->p % 64 == 0, "alignment %zu", (size_t)((uintptr_t)w->p % 64));
    EW_CHECK(T, ew_md_advance(w, 3.0) == EW_SUCCESS, "run");
    md_queue_top(w);
    bad = md_queue_check(w);
    EW_CHECK(T, bad == 0 && w->q[w->top].t >= w->t, "queue: %u bad entries", bad);
    ncells = w->nc * w->nc * w->nc;
    for (k = 0, bad = 0; k < ncells; k++)
        for (q = w->head[k]; q != MD_NONE && seen <= w->n; q = w->p[q].next, seen++)
            bad += w->p[q].cell != k;
    EW_CHECK(T, bad == 0 && seen == w->n, "cell lists: %u misfiled, %u listed", bad, seen);
    ew_md_free(w);
}

/* The queue's width follows a cooling gas (e = 0.5: the collision rate
   falls with sqrt(T)); its entries stay in order after every relinking,
   and the spheres do not overlap. */
static void
test_queue_follows_cooling(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_frame f;
    ew_status st;
    double d = 0.0, t;
    uint32_t bad = 0;
    size_t r0;
    ew_md_config_init(&c);
    c.particles = 1000;
    c.phi = 0.1;
    c.e = 0.5;
    c.equilibrate = 0;
    w = ew_md_alloc(&c, &st);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "init");
    if (w == NULL)
        return;
    md_queue_top(w);
    r0 = w->qrebuilds;
    for (t = 1.0; t <= 64.0; t *= 2.0) {
        EW_CHECK(T, ew_md_advance(w, t) == EW_SUCCESS, "run to %g", t);
        md_queue_top(w);
        bad += md_queue_check(w);
    }
    ew_md_get_frame(w, &f);
    EW_CHECK(T, f.T_tr < 0.05 && w->qrebuilds >= r0 + 2 && bad == 0,
             "T_tr %g, %zu relinkings, %u misfiled", f.T_tr, w->qrebuilds - r0, bad);
    EW_CHECK(T, ew_md_min_distance(w, &d) == EW_SUCCESS && d > 1.0 - 1e-10, "overlap %g", d);
    ew_md_free(w);
}

/* Every particle is in the cell of its position at the current time
   (the invariant that lets the neighbour search see every pair). */
static int
cells_consistent_impl(const ew_md_workspace *w)
{
    uint32_t i, k[3];
    for (i = 0; i < w->n; i++) {
        double x[3], lo[3], side[3] = {w->cx, w->cy, w->cy};
        int d;
        md_position(w, i, w->t, x);
        md_cell_coords(w, w->p[i].cell, k);
        lo[0] = w->xlo + (double)k[0] * w->cx;
        lo[1] = (double)k[1] * w->cy;
        lo[2] = (double)k[2] * w->cy;
        for (d = 0; d < 3; d++)
            if (!(x[d] >= lo[d] - 1e-9 && x[d] <= lo[d] + side[d] + 1e-9))
                return 0;
    }
    return 1;
}

static void
test_column(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w, *w2;
    ew_md_column_frame f, f2;
    ew_md_frame g;
    ew_status st;
    double d, e0;
    int geo;
    ew_md_config_init(&c);
    c.geometry = EW_MD_WALL;
    c.width = 2.5;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "width 2.5 accepted");
    c.width = 6.0;
    c.bin_particles = 1;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EINVAL, "one particle per bin accepted");
    c.bin_particles = EW_MD_BIN;
    c.phi = 0.35;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "phi above random addition accepted");
    c.phi = 0.1;
    c.geometry = EW_MD_GEOMETRY_COUNT;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EINVAL, "unknown geometry accepted");
    for (geo = EW_MD_WALL; geo <= EW_MD_VACUUM; geo++) {
        c.geometry = (ew_md_geometry)geo;
        c.particles = 800;
        c.T_tr0 = 0.6;
        w = ew_md_alloc(&c, &st);
        w2 = ew_md_alloc(&c, &st);
        EW_CHECK(T, w != NULL && w2 != NULL && ew_md_init(w) == EW_SUCCESS
                 && ew_md_init(w2) == EW_SUCCESS, "column init");
        if (w == NULL || w2 == NULL)
            return;
        EW_CHECK(T, ew_md_get_column_frame(w, &f) == EW_SUCCESS && f.momentum == 0.0, "t = 0");
        e0 = f.kinetic_total;
        /* piecewise or in one go: the same bits; the grid grows meanwhile */
        EW_CHECK(T, ew_md_advance(w, 1.0) == EW_SUCCESS && ew_md_advance(w, 3.0) == EW_SUCCESS
                 && ew_md_advance(w2, 3.0) == EW_SUCCESS, "advance");
        ew_md_get_column_frame(w, &f);
        ew_md_get_column_frame(w2, &f2);
        EW_CHECK(T, f.collisions == f2.collisions && f.kinetic_total == f2.kinetic_total
                 && f.front == f2.front, "piecewise differs");
        EW_CHECK(T, fabs(f.kinetic_total - e0) < 1e-12 * e0, "energy %.17g -> %.17g", e0,
                 f.kinetic_total);
        EW_CHECK(T, geo != EW_MD_WALL || fabs(f.momentum - f.wall_impulse) < 1e-12,
                 "momentum %g, wall %g", f.momentum, f.wall_impulse);
        EW_CHECK(T, f.grid_low < f.front && f.front < 0.0, "grid %g, front %g", f.grid_low,
                 f.front);
        EW_CHECK(T, cells_consistent_impl(w), "a particle outside its cell");
        EW_CHECK(T, ew_md_min_distance_all(w, &d) == EW_SUCCESS && d > 1.0 - 1e-10,
                 "overlap %.17g", d);
        EW_CHECK(T, ew_md_get_frame(w, &g) == EW_SUCCESS && isnan(g.pressure), "box frame");
        ew_md_free(w);
        ew_md_free(w2);
    }
    ew_md_config_init(&c);
    w = ew_md_alloc(&c, &st);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS
             && ew_md_get_column_frame(w, &f) == EW_EINVAL, "column frame of the box");
    ew_md_free(w);
}

/* The overlap the fuzzer found: a column 3 cells across (W = 3.2), so that
   a pair in adjacent cells about W/2 apart is nearer through the other
   side yet collides through the side of its cells' offset.  A prediction
   with the nearest image missed such collisions; the monitor, called after
   every event, checks every pair each time. */
typedef struct {
    const ew_md_workspace *w;
    size_t calls, overlaps;
} narrow_ctx;

static int
narrow_monitor_impl(double t, size_t collisions, void *vctx)
{
    narrow_ctx *c = vctx;
    double d;
    (void)t;
    (void)collisions;
    c->calls++;
    if (ew_md_min_distance_all(c->w, &d) == EW_SUCCESS && !(d > 1.0 - 1e-9))
        c->overlaps++;
    return 0;
}

static void
test_narrow_column(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_status st;
    narrow_ctx ctx = {NULL, 0, 0};
    uint64_t s;
    for (s = 1; s <= 4; s++) {
        ew_md_config_init(&c);
        c.geometry = s % 2 ? EW_MD_VACUUM : EW_MD_BOX;
        c.width = 3.2;
        c.bin_particles = 10;
        c.particles = c.geometry == EW_MD_BOX ? 100 : 140;
        c.phi = c.geometry == EW_MD_BOX ? 0.3 : 0.12;
        c.e = 0.2;
        c.t_c = 0.08;
        c.equilibrate = 2;
        c.seed[0] = s;
        c.monitor = narrow_monitor_impl;
        c.monitor_ctx = &ctx;
        c.monitor_work = 1;
        w = ew_md_alloc(&c, &st);
        ctx.w = w;
        EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS
                 && ew_md_advance(w, -1e-200) == EW_EDOM   /* rounds to t = 0 inside */
                 && ew_md_advance(w, 2.0) == EW_SUCCESS, "narrow column, seed %d", (int)s);
        ew_md_free(w);
    }
    EW_CHECK(T, ctx.calls > 1000 && ctx.overlaps == 0, "%zu overlaps in %zu events",
             ctx.overlaps, ctx.calls);
}

/* The pair ratios and clustering index of the frames (ew_md.h): their
   range checks; in an elastic box at phi = 0.1 (molecular chaos holds in
   equilibrium) the pair ratios pooled over 20 frames are 1 within 4 %, the
   counts add up, and the clustering index lies between the large-cell
   limit S(0) = (1 - phi)^4 / (1 + 4 phi + 4 phi^2 - 4 phi^3 + phi^4) =
   0.457 of Carnahan-Starling and the ideal gas's 1; an empty interval
   gives NaN; the column's index per bin averages to cluster_mean. */
static void
test_pair_diagnostics(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_frame f;
    ew_md_column_frame cf;
    double sum[5] = {0, 0, 0, 0, 0}, mean = 0.0;
    size_t k, b, pairs = 0, nb = 0;
    ew_md_config_init(&c);
    c.cluster_cell = 0.5;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "cluster_cell 0.5 accepted");
    c.cluster_cell = NAN;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "cluster_cell NaN accepted");
    ew_md_config_init(&c);
    c.particles = 2000;
    c.phi = 0.1;
    w = ew_md_alloc(&c, NULL);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "box");
    if (w == NULL)
        return;
    for (k = 1; k <= 20; k++) {
        ew_md_advance(w, (double)k);
        ew_md_get_frame(w, &f);
        sum[0] += f.pair_normal / 20.0;
        sum[1] += f.pair_speed / 20.0;
        sum[2] += f.pair_tangential / 20.0;
        sum[3] += f.pair_cm / 20.0;
        sum[4] += f.cluster / 20.0;
        pairs += f.pair_collisions;
    }
    for (k = 0; k < 4; k++)
        EW_CHECK(T, fabs(sum[k] - 1.0) < 0.04, "pair ratio %zu: %g", k, sum[k]);
    EW_CHECK(T, sum[4] > 0.457 && sum[4] < 1.0 && f.cluster_cells == 5,
             "cluster %g over %zu cells", sum[4], f.cluster_cells);
    EW_CHECK(T, pairs == f.collisions, "pairs %zu of %zu", pairs, f.collisions);
    ew_md_get_frame(w, &f);
    EW_CHECK(T, f.pair_collisions == 0 && isnan(f.pair_normal) && isnan(f.pair_cm),
             "empty interval: %zu, %g", f.pair_collisions, f.pair_normal);
    ew_md_free(w);
    ew_md_config_init(&c);
    c.geometry = EW_MD_WALL;
    c.particles = 1000;
    c.width = 10.0;
    c.t_end = 1.0;
    w = ew_md_alloc(&c, NULL);
    EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "column");
    if (w == NULL)
        return;
    ew_md_advance(w, 1.0);
    ew_md_get_column_frame(w, &cf);
    for (b = 0; b < cf.nbins; b++)
        if (isfinite(cf.cluster[b])) {
            mean += cf.cluster[b];
            nb++;
        }
    EW_CHECK(T, nb == cf.nbins && fabs(mean / (double)nb - cf.cluster_mean) < 1e-12
             && cf.cluster_cells == 2, "column cluster %g over %zu bins", cf.cluster_mean, nb);
    EW_CHECK(T, cf.pair_collisions == cf.collisions && fabs(cf.pair_normal - 1.0) < 0.1
             && fabs(cf.pair_speed - 1.0) < 0.1, "column pairs %zu: %g %g",
             cf.pair_collisions, cf.pair_normal, cf.pair_speed);
    ew_md_free(w);
}

/* Cells whose list is not a run of consecutive indices, and particles
   whose cell is not that of their position or not in its list. */
static uint32_t
order_faults(const ew_md_workspace *w, int runs)
{
    uint32_t c, q, bad = 0, seen = 0, ncells = w->nx * w->ny * w->ny;
    for (c = 0; c < ncells; c++)
        for (q = w->head[c]; q != MD_NONE && seen <= w->n; q = w->p[q].next, seen++) {
            double x[3];
            md_position(w, q, w->t, x);
            bad += w->p[q].cell != c || md_cell_of(w, x) != c;
            bad += runs && w->p[q].next != MD_NONE && w->p[q].next != q + 1;
        }
    return bad + (seen != w->n);
}

/* The renumbering (order.c) changes no trajectory: a run renumbered
   every 29 events ends in the same state, bit for bit, as one renumbered
   only at the start, box (rough, inelastic, t_c) and column alike, and
   leaves the cells' lists as runs of consecutive indices and the queue
   consistent. */
static void
test_order(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w[2];
    ew_status st;
    int geo, k;
    ew_md_config_init(&c);
    c.e = 0.9;
    c.beta = 0.2;
    c.t_c = 1e-3;
    c.particles = 700;
    c.equilibrate = 2;
    for (geo = EW_MD_BOX; geo <= EW_MD_WALL; geo++) {
        c.geometry = (ew_md_geometry)geo;
        c.width = 6.0;
        c.T_tr0 = geo == EW_MD_BOX ? 1.0 : 0.6;
        for (k = 0; k < 2; k++) {
            w[k] = ew_md_alloc(&c, &st);
            EW_CHECK(T, w[k] != NULL && ew_md_init(w[k]) == EW_SUCCESS, "init");
            if (w[k] == NULL)
                return;
            w[k]->order_every = w[k]->order_wait = k == 0 ? 29 : 0;
        }
        EW_CHECK(T, order_faults(w[0], 1) == 0, "not in the cells' order after init");
        EW_CHECK(T, ew_md_advance(w[0], 4.0) == EW_SUCCESS
                 && ew_md_advance(w[1], 4.0) == EW_SUCCESS, "advance");
        EW_CHECK(T, w[0]->orders > 100 && w[1]->orders == 1,
                 "renumberings %zu and %zu", w[0]->orders, w[1]->orders);
        EW_CHECK(T, w[0]->collisions == w[1]->collisions && w[0]->events == w[1]->events
                 && w[0]->collisions > 1000, "collisions %zu %zu, events %zu %zu",
                 w[0]->collisions, w[1]->collisions, w[0]->events, w[1]->events);
        EW_CHECK(T, md_state_hash(w[0]) == md_state_hash(w[1]), "geometry %d: states differ", geo);
        EW_CHECK(T, md_queue_check(w[0]) == 0 && order_faults(w[0], 0) == 0,
                 "queue or cells broken");
        md_order(w[0]);
        EW_CHECK(T, order_faults(w[0], 1) == 0 && md_queue_check(w[0]) == 0,
                 "md_order: not in the cells' order");
        for (k = 0; k < 2; k++)
            ew_md_free(w[k]);
    }
}

/* A layer on a floor in gravity (internal units: g = w->grav, the floor
   or the plate's mean at x = L): e = 1 energy (kinetic, rotational,
   potential) and the momentum balance sum v_x - p0 = g N t - impulse to
   rounding; between outputs every sphere that did not collide stays on
   its parabola's side of the apex, x >= x_0 - v_0^2/(2 g) (x grows
   toward the floor), and never passes the floor or the plate (a fine
   scan of the time against the plate's sinusoid: no missed contact). */
typedef struct {
    double x, v;
    uint64_t n;
} apex_state;

static void
floor_scan_impl(ew_test_state *T, ew_md_workspace *w, double t_end, double dt, int elastic,
                const char *what)
{
    apex_state *a = malloc(w->n * sizeof *a);
    double e0 = NAN, worst_e = 0.0, worst_m = 0.0, worst_apex = 0.0, worst_floor = 0.0, t;
    uint32_t i;
    if (a == NULL)
        return;
    w->order_every = w->order_wait = 0;     /* the indices stay the spheres' */
    for (t = 0.0; t <= t_end + 1e-12; t += dt) {
        ew_md_column_frame f;
        double g = w->grav, Xp = w->L;
        EW_CHECK(T, ew_md_advance(w, t) == EW_SUCCESS && ew_md_get_column_frame(w, &f)
                 == EW_SUCCESS, "%s: advance", what);
        if (w->plate)
            Xp = w->pl.L + w->pl.A * sin(w->pl.omega * (w->t - w->t_plate));
        for (i = 0; i < w->n; i++) {
            double x[3], v[3];
            md_position(w, i, w->t, x);
            md_velocity(w, i, w->t, v);
            if (t > 0.0 && a[i].n == w->ncoll[i]) {
                double lo = a[i].x - (a[i].v < 0.0 ? a[i].v * a[i].v / (2.0 * g) : 0.0);
                if (lo - x[0] > worst_apex)
                    worst_apex = lo - x[0];
            }
            if (x[0] - Xp > worst_floor)
                worst_floor = x[0] - Xp;
            a[i].x = x[0];
            a[i].v = v[0];
            a[i].n = w->ncoll[i];
        }
        {
            double E = f.kinetic_total + f.potential + f.dissipated - f.injected;
            double m = f.momentum - (f.wall_impulse - w->c.gravity * (double)w->n
                                     / (w->Ly * w->Ly) * f.t);
            if (t == 0.0)
                e0 = E;
            if (fabs(E / e0 - 1.0) > worst_e)
                worst_e = fabs(E / e0 - 1.0);
            if (fabs(m) > worst_m)
                worst_m = fabs(m);
        }
    }
    EW_CHECK(T, worst_apex <= 1e-11 * w->L, "%s: a sphere above its apex by %g", what,
             worst_apex);
    EW_CHECK(T, worst_floor <= 1e-11 * w->L, "%s: a sphere below the floor by %g", what,
             worst_floor);
    EW_CHECK(T, !elastic || worst_e < 1e-12, "%s: energy budget off by %g", what, worst_e);
    EW_CHECK(T, worst_m < 1e-11, "%s: momentum balance off by %g", what, worst_m);
    EW_CHECK(T, w->kicks == 0 && md_queue_check(w) == 0, "%s: %zu kicks, queue", what,
             w->kicks);
    printf("%s: %zu collisions, %zu events; energy %.2g, momentum %.2g, apex %.2g, "
           "floor %.2g\n", what, w->collisions, w->events, worst_e, worst_m, worst_apex,
           worst_floor);
    free(a);
}

static void
test_gravity(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_status st;
    int k;
    ew_md_config_init(&c);
    c.geometry = EW_MD_WALL;
    c.width = 5.0;
    c.particles = 400;
    c.phi = 0.1;
    c.T_tr0 = 0.6;
    c.equilibrate = 2;
    c.gravity = 1.0;
    c.t_c = 1e-3;
    for (k = 0; k < 3; k++) {
        const char *what[3] = {"wall, e = 1", "wall, e = 0.9 rough", "plate, e = 1"};
        c.e = k == 1 ? 0.9 : 1.0;
        c.beta = k == 1 ? 0.3 : -1.0;
        if (k == 2) {             /* a fast plate: Gamma = 4 pi^2 0.05 25 = 49 */
            c.geometry = EW_MD_PLATE;
            c.plate_amplitude = 0.05;
            c.plate_frequency = 5.0;
        }
        w = ew_md_alloc(&c, &st);
        EW_CHECK(T, w != NULL && ew_md_init(w) == EW_SUCCESS, "%s: init", what[k]);
        if (w == NULL)
            return;
        floor_scan_impl(T, w, 2.0, k == 2 ? 1e-3 : 5e-3, k != 1, what[k]);
        EW_CHECK(T, w->collisions > 2000, "%s: only %zu collisions", what[k], w->collisions);
        ew_md_free(w);
    }
    /* the configuration's checks */
    ew_md_config_init(&c);
    c.gravity = 1.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "gravity in the box");
    c.geometry = EW_MD_VACUUM;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "gravity without a floor");
    c.geometry = EW_MD_WALL;
    c.gravity = -1.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "g < 0");
    c.gravity = NAN;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "g NaN");
    c.geometry = EW_MD_PLATE;
    c.gravity = 0.0;
    c.plate_frequency = 1.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "plate without gravity");
    c.gravity = 1.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_SUCCESS, "plate rejected");
    c.plate_amplitude = -0.1;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "A < 0");
    c.plate_amplitude = 0.1;
    c.plate_frequency = 0.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "f = 0");
    c.plate_frequency = 1.0;
    c.wall_restitution = 0.5;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "e_w < 1 without the TC model");
    c.t_c = 1e-4;
    EW_CHECK(T, ew_md_config_check(&c) == EW_SUCCESS, "e_w < 1 with the TC model");
    c.wall_restitution = 0.0;
    EW_CHECK(T, ew_md_config_check(&c) == EW_EDOM, "e_w = 0");
}

/* The plate at zero amplitude is the still floor: the same collisions
   and, over a short run, the same state to the rounding the different
   contact search (the plate's certified steps against the floor's
   quadratic) leaves. */
static void
test_plate_still(ew_test_state *T)
{
    ew_md_config c;
    ew_md_workspace *w[2];
    ew_md_column_frame f[2];
    ew_status st;
    int k;
    ew_md_config_init(&c);
    c.width = 5.0;
    c.particles = 400;
    c.T_tr0 = 0.6;
    c.e = 0.9;
    c.equilibrate = 2;
    c.gravity = 1.0;
    c.plate_frequency = 1.0;
    for (k = 0; k < 2; k++) {
        c.geometry = k ? EW_MD_PLATE : EW_MD_WALL;
        w[k] = ew_md_alloc(&c, &st);
        EW_CHECK(T, w[k] != NULL && ew_md_init(w[k]) == EW_SUCCESS, "init %d", k);
        if (w[k] == NULL)
            return;
        EW_CHECK(T, ew_md_advance(w[k], 0.3) == EW_SUCCESS
                 && ew_md_get_column_frame(w[k], &f[k]) == EW_SUCCESS, "advance %d", k);
    }
    EW_CHECK(T, f[0].collisions == f[1].collisions && f[0].collisions > 100,
             "collisions %zu against %zu", f[0].collisions, f[1].collisions);
    EW_CHECK(T, fabs(f[0].wall_impulse - f[1].wall_impulse) < 1e-9 * f[0].wall_impulse
             && fabs(f[0].potential - f[1].potential) < 1e-9 * f[0].potential
             && fabs(f[0].kinetic_total - f[1].kinetic_total) < 1e-9 * f[0].kinetic_total
             && f[1].injected == 0.0 && f[0].wall_impulse > 0.0,
             "wall impulse %.17g %.17g, potential %.17g %.17g", f[0].wall_impulse,
             f[1].wall_impulse, f[0].potential, f[1].potential);
    for (k = 0; k < 2; k++)
        ew_md_free(w[k]);
}

/* The queue entry's tag: the event's kind and the partner's count share
   one word (md_impl.h); every face decodes to -1 - face, a collision to
   its partner, and the count compares modulo 2^MD_COUNT_BITS. */
static void
test_event_tag(ew_test_state *T)
{
    md_qnode e;
    uint32_t c = MD_COUNT_MASK - 1u;
    int f, bad = 0;
    EW_CHECK(T, sizeof(md_qnode) == 32, "md_qnode is %zu bytes", sizeof(md_qnode));
    memset(&e, 0, sizeof e);
    e.cpart = 12345;
    for (f = 0; f <= MD_PLATE_FACE; f++) {
        e.tag = c | ((uint32_t)(f + 1) << MD_COUNT_BITS);
        bad += md_event_partner(&e) != -1 - f;
        bad += (e.tag & MD_COUNT_MASK) != c;
    }
    EW_CHECK(T, bad == 0, "faces decoded wrong: %d", bad);
    e.tag = c;
    EW_CHECK(T, md_event_partner(&e) == 12345, "collision partner %d", md_event_partner(&e));
    EW_CHECK(T, !md_count_moved((uint64_t)c, e.tag) && md_count_moved((uint64_t)c + 1, e.tag)
             && !md_count_moved(((uint64_t)7 << MD_COUNT_BITS) + c, e.tag | (3u << MD_COUNT_BITS)),
             "counts compared wrong");
}

/* The exported state: its energy and momentum are the frame's, the
   positions lie in the box, no two spheres overlap (minimum image), and
   bad arguments are EW_EINVAL. */
static double
state_min_distance_impl(const double *r, size_t n, double L)
{
    double best = INFINITY;
    size_t i, j;
    int k;
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) {
            double d2 = 0.0;
            for (k = 0; k < 3; k++) {
                double d = r[3 * j + k] - r[3 * i + k];
                d -= L * nearbyint(d / L);
                d2 += d * d;
            }
            if (d2 < best)
                best = d2;
        }
    return sqrt(best);
}

static void
test_state(ew_test_state *T)
{
    ew_md_config c;
    ew_md_frame f;
    ew_md_workspace *w;
    double *r, *v, *W, K = 0.0, p[3] = {0, 0, 0}, vmax = 0.0;
    size_t i, n, outside = 0;
    int k;
    ew_md_config_init(&c);
    w = make(&c, 0.3, 0.9, 0.5);
    EW_CHECK(T, w != NULL, "state: init");
    if (w == NULL)
        return;
    n = w->n;
    r = malloc(9 * n * sizeof(double));
    EW_CHECK(T, r != NULL, "state: malloc");
    if (r == NULL) {
        ew_md_free(w);
        return;
    }
    v = r + 3 * n;
    W = v + 3 * n;
    EW_CHECK(T, run_until(w, 0.5, 5000, &f) == EW_SUCCESS, "state: run");
    EW_CHECK(T, ew_md_get_state(w, n, r, v, W) == EW_SUCCESS, "state: get");
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            double x = r[3 * i + k];
            K += 0.5 * (v[3 * i + k] * v[3 * i + k] + c.kappa * W[3 * i + k] * W[3 * i + k]);
            p[k] += v[3 * i + k];
            outside += !(x >= 0.0 && x < f.box);
            vmax = fmax(vmax, fabs(v[3 * i + k]));
        }
    EW_CHECK(T, fabs(K - f.energy) < 1e-13 * f.energy, "state: energy %.17g, frame %.17g",
             K, f.energy);
    EW_CHECK(T, fabs(p[0]) + fabs(p[1]) + fabs(p[2]) < 1e-12 * (double)n * vmax,
             "state: momentum %g %g %g", p[0], p[1], p[2]);
    EW_CHECK(T, outside == 0, "state: %zu coordinates outside [0, %g)", outside, f.box);
    EW_CHECK(T, state_min_distance_impl(r, n, f.box) > 1.0 - 1e-10,
             "state: overlap, min distance %.17g", state_min_distance_impl(r, n, f.box));
    EW_CHECK(T, ew_md_get_state(NULL, n, r, v, W) == EW_EINVAL
                && ew_md_get_state(w, n, NULL, v, W) == EW_EINVAL
                && ew_md_get_state(w, n, r, NULL, W) == EW_EINVAL
                && ew_md_get_state(w, n, r, v, NULL) == EW_EINVAL
                && ew_md_get_state(w, n - 1, r, v, W) == EW_EINVAL,
             "state: bad arguments");
    free(r);
    ew_md_free(w);
}

int
main(void)
{
    ew_test_state T = {"test_md", 0, 0};
    test_pair_time(&T);
    test_config(&T);
    test_conservation(&T);
    test_reproducible(&T);
    test_tc_and_limit(&T);
    test_layout_and_heap(&T);
    test_queue_follows_cooling(&T);
    test_column(&T);
    test_narrow_column(&T);
    test_pair_diagnostics(&T);
    test_order(&T);
    test_event_tag(&T);
    test_gravity(&T);
    test_plate_still(&T);
    test_state(&T);
    return ew_test_summary(&T);
}
