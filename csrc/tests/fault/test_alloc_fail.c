/*
 * test_alloc_fail.c -- every allocation failure of every public entry point.
 *
 * For each entry point that can allocate, the n-th allocation is failed
 * for n = 1, 2, ... until a run makes no more than n - 1 allocations and
 * succeeds.  Every run with a failed allocation must return EW_ENOMEM,
 * hand back every block it took (the wrapped allocator's balance, and
 * LeakSanitizer or valgrind at exit), and leave no partial output: results
 * are NaN, a failed ew_solver_alloc returns NULL, a failed advance
 * delivers no frame.  Built with -Wl,--wrap=malloc,calloc,realloc,free and
 * static GSL, so GSL's internal allocations are failed too (ew_fault.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "expwave.h"
#include "hybrid/ew_hybrid.h"
#include "tests/ew_test.h"
#include "tests/fault/ew_fault.h"

/* One entry point under test: run it once; 0 for a well-formed outcome
   (EW_SUCCESS with results, or EW_ENOMEM with NaN results), with *st set. */
typedef struct {
    const char *name;
    int (*run)(void *ctx, ew_status *st);
    void *ctx;
    /* optional, called outside the counted window before and after run */
    void (*setup)(void *ctx);
    void (*teardown)(void *ctx);
} entry;

/* A run in which no allocation failed must succeed; one in which it did
   must report EW_ENOMEM.  Both must leave the allocation balance where it
   was.  Returns the allocations of the successful run. */
static long
sweep(ew_test_state *t, const entry *e)
{
    long n, max_n = 100000;
    for (n = 1; n <= max_n; n++) {
        ew_status st = EW_EFAILED;
        long live0 = ew_fault_live(), calls;
        int ok, fired;
        if (e->setup != NULL)
            e->setup(e->ctx);
        ew_fault_arm(n);
        ok = e->run(e->ctx, &st);
        fired = ew_fault_fired();
        calls = ew_fault_calls();
        ew_fault_arm(0);
        if (e->teardown != NULL)
            e->teardown(e->ctx);
        EW_CHECK(t, ew_fault_live() == live0,
                 "%s, allocation %ld failed: %ld blocks not freed", e->name, n,
                 ew_fault_live() - live0);
        EW_CHECK(t, ok, "%s, allocation %ld failed: partial or wrong output",
                 e->name, n);
        if (!fired) {
            EW_CHECK(t, st == EW_SUCCESS, "%s: %s without a failed allocation",
                     e->name, ew_strerror(st));
            return calls;
        }
        EW_CHECK(t, st == EW_ENOMEM, "%s, allocation %ld failed: status %s, "
                 "not EW_ENOMEM", e->name, n, ew_strerror(st));
        if (st != EW_ENOMEM)
            return -1;
    }
    EW_CHECK(t, 0, "%s: still failing after %ld allocations", e->name, max_n);
    return -1;
}

/* ---- closure and analytic entry points --------------------------------- */

static int
run_closure(void *ctx, ew_status *st)
{
    ew_coefficients c;
    (void)ctx;
    *st = ew_coefficients_compute(0.8, 0.5, 0.4, 1.0, &c);
    return isfinite(c.gamma);
}

static int
run_rough_hcs(void *ctx, ew_status *st)
{
    ew_rough_hcs h;
    (void)ctx;
    *st = ew_rough_hcs_compute(0.9, 0.5, 0.4, &h);
    return isfinite(h.theta) && h.valid;
}

static int
run_beta_min(void *ctx, ew_status *st)
{
    double b = 0.0;
    (void)ctx;
    *st = ew_beta_min(0.9, 0.4, 1.0, &b);
    return (*st == EW_SUCCESS) ? (b > 0.0 && b < 1.0) : isnan(b);
}

static int
run_x_max(void *ctx, ew_status *st)
{
    double x = 0.0;
    (void)ctx;
    *st = ew_x_max(1.0, 5.0 / 3.0, &x);
    return (*st == EW_SUCCESS) ? (x > 0.0 && isfinite(x)) : isnan(x);
}

static int
run_escape(void *ctx, ew_status *st)
{
    ew_escape_result r;
    (void)ctx;
    memset(&r, 0, sizeof r);
    *st = ew_escape(1.4, &r);
    if (*st == EW_SUCCESS)
        return isfinite(r.E_inf) && isfinite(r.M_inf) && isfinite(r.h_m);
    return isnan(r.E_inf) && isnan(r.M_inf) && isnan(r.h_m) && isnan(r.k_E)
           && isnan(r.k_M) && isnan(r.E_err) && isnan(r.M_err);
}

static int
run_composite(void *ctx, ew_status *st)
{
    double v = 0.0, err = 0.0;
    const int energy = *(const int *)ctx;
    *st = energy ? ew_composite_energy(3.0, 1.4, 0.5, &v, &err)
                 : ew_composite_momentum(3.0, 1.4, 0.5, &v, &err);
    return (*st == EW_SUCCESS) ? (v > 0.0 && isfinite(err))
                               : (isnan(v) && isnan(err));
}

/* ---- the dense gas ------------------------------------------------------ */

static int
run_dense_escape(void *ctx, ew_status *st)
{
    const ew_dense_gas gas = {0.9, 1.4, EW_G0_TORQUATO};
    double v = 0.0, err = 0.0;
    (void)ctx;
    *st = ew_dense_escape_speed(&gas, 0.55, &v, &err);
    return (*st == EW_SUCCESS) ? (v > 0.0 && isfinite(err)) : (isnan(v) && isnan(err));
}

static int
run_dense_rarefaction(void *ctx, ew_status *st)
{
    const ew_dense_gas gas = {0.9, 1.4, EW_G0_TORQUATO};
    double rho = 0.0, u = 0.0, P = 0.0;
    (void)ctx;
    *st = ew_dense_rarefaction(&gas, 0.55, 0.5, &rho, &u, &P);
    return (*st == EW_SUCCESS) ? (rho > 0.0 && rho < 1.0 && u < 0.0 && P > 0.0)
                               : (isnan(rho) && isnan(u) && isnan(P));
}

/* the dense shock tube (solver/eos_riemann.c): a fan into the left
   state, a shock into the right one */
static int
run_dense_tube(void *ctx, ew_status *st)
{
    const ew_dense_tube tube = {{0.9, 5.0 / 3.0, EW_G0_CARNAHAN_STARLING}, 0.2,
                                {1.0, 0.0, 2.3359375}, {0.25, 0.0, 0.076}};
    double rho[8], u[8], P[8];
    ew_dense_tube_star s;
    if (ctx == NULL) {
        *st = ew_dense_riemann_star(&tube, &s);
        return (*st == EW_SUCCESS) ? (s.P > 0.076 && s.P < 2.3359375 && s.u > 0.0)
                                   : (isnan(s.P) && isnan(s.u) && isnan(s.wL[0]));
    }
    *st = ew_dense_tube_run(&tube, 8, 0.1, rho, u, P);
    return (*st == EW_SUCCESS) ? (rho[0] == 1.0 && rho[7] == 0.25 && P[3] > 0.0)
                               : (isnan(rho[0]) && isnan(u[7]) && isnan(P[3]));
}

/* The pointwise kernels take no memory: a run with the first allocation
   armed must make none. */
static int
run_kernels(void *ctx, ew_status *st)
{
    double r, u, P, sum = 0.0, x = 0.0;
    double in_t[3] = {0.5, 2.0, 7.0}, in_h[3] = {0.1, 0.5, 1.0};
    double in_g[3] = {1.4, 1.4, 1.4}, in_d[3] = {0.3, 0.3, 0.3}, out[3];
    char *args[5] = {(char *)in_t, (char *)in_h, (char *)in_g, (char *)in_d,
                     (char *)out};
    const ptrdiff_t steps[5] = {8, 8, 8, 8, 8};
    (void)ctx;
    sum += ew_velocity(2.0, 0.5, 1.4, 0.3) + ew_density(2.0, 0.5, 1.4, 0.3)
           + ew_density_simple(2.0, 0.5, 1.4, 0.3) + ew_pressure(2.0, 0.5, 1.4, 0.3)
           + ew_terminal_velocity(0.5, 1.4, 0.3) + ew_U(0.5, 1.4) + ew_dU(0.5, 1.4)
           + ew_wave_head(2.0, 0.3) + ew_density_curve(0.5, 0.5, 1.4)
           + ew_density_curve_classical(0.5, 0.5, 1.4)
           + ew_velocity_curve(1.0, 0.5, 1.4) + ew_swept_energy(2.0, 1.4, 0.3)
           + ew_approx_energy(2.0, 0.3) + ew_energy_factor(1.4, 1.0);
    ew_classical(2.0, 0.5, 1.4, &r, &u, &P);
    sum += r + u + P;
    ew_head(2.0, 0.5, 1.4, 0.3, &r, &u, &P);
    sum += r + u + P;
    ew_tail(2.0, 0.5, 1.4, 0.3, &r, &u, &P);
    sum += r + u + P;
    ew_velocity_array(3, args, steps);
    x += out[0];
    ew_density_array(3, args, steps);
    x += out[0];
    ew_density_simple_array(3, args, steps);
    x += out[0];
    ew_pressure_array(3, args, steps);
    x += out[0];
    *st = EW_SUCCESS;
    return isfinite(sum) && isfinite(x);
}

/* ---- the solver --------------------------------------------------------- */

typedef struct {
    ew_solver_config cfg;
    double t[3];
    size_t nt;
    size_t frames;          /* frames delivered by the last run */
    double last_t;
    ew_solver_workspace *w; /* the workspace of advance and run */
} solver_ctx;

static int
count_frame(const ew_solver_frame *f, void *vctx)
{
    solver_ctx *c = vctx;
    c->frames++;
    c->last_t = f->t;
    return 0;
}

static void
solver_ctx_init(solver_ctx *c, double t0)
{
    memset(c, 0, sizeof *c);
    ew_solver_config_init(&c->cfg, 1.4, 0.5);
    c->cfg.cells = 40;
    c->cfg.t0 = t0;
    c->cfg.output = count_frame;
    c->cfg.output_ctx = c;
    c->t[0] = 0.5;
    c->t[1] = 1.0;
    c->t[2] = 2.0;
    c->nt = 3;
}

static int
run_solver_alloc(void *ctx, ew_status *st)
{
    solver_ctx *c = ctx;
    ew_solver_workspace *w = ew_solver_alloc(&c->cfg, c->t, c->nt, st);
    int ok = (*st == EW_SUCCESS) == (w != NULL);
    ew_solver_free(w);
    return ok;
}

static void
solver_setup(void *ctx)
{
    solver_ctx *c = ctx;
    ew_status st;
    c->w = ew_solver_alloc(&c->cfg, c->t, c->nt, &st);
    c->frames = 0;
}

static void
solver_teardown(void *ctx)
{
    solver_ctx *c = ctx;
    ew_solver_free(c->w);
    c->w = NULL;
}

/* Advance a fresh workspace (set up outside the counted window) to 500 times
   the design time: the active region outgrows the first allocation and the
   arrays are reallocated.  After a failure the workspace keeps reporting
   it and delivers no frame. */
static int
run_solver_advance(void *ctx, ew_status *st)
{
    solver_ctx *c = ctx;
    ew_solver_frame f;
    size_t n0;

    if (c->w == NULL) {
        *st = EW_EFAILED;
        return 0;
    }
    n0 = (ew_solver_get_frame(c->w, &f) == EW_SUCCESS) ? f.n : 0;
    *st = ew_solver_advance(c->w, 500.0 * c->t[c->nt - 1]);
    if (*st == EW_SUCCESS)
        return ew_solver_get_frame(c->w, &f) == EW_SUCCESS && f.n > n0
               && ew_solver_time(c->w) == 500.0 * c->t[c->nt - 1];
    return ew_solver_advance(c->w, 501.0 * c->t[c->nt - 1]) == *st
           && c->frames == 0;
}

/* ew_solver_run on a fresh workspace: whole frames at the output times
   before a failure, none after it. */
static int
run_solver_run(void *ctx, ew_status *st)
{
    solver_ctx *c = ctx;
    ew_solver_info info;

    if (c->w == NULL) {
        *st = EW_EFAILED;
        return 0;
    }
    *st = ew_solver_run(c->w, &info);
    return (*st == EW_SUCCESS) ? c->frames == c->nt : c->frames < c->nt;
}

static int
run_solver_solve(void *ctx, ew_status *st)
{
    solver_ctx *c = ctx;
    ew_solver_info info;
    c->frames = 0;
    *st = ew_solver_solve(&c->cfg, c->t, c->nt, &info);
    /* frames delivered before a failure are whole frames at output times */
    return (*st == EW_SUCCESS) ? c->frames == c->nt : c->frames < c->nt;
}

/* ew_solver_box (solver/viscous.c) on 8 cells: on failure the input is
   left as it was. */
static int
run_solver_box(void *ctx, ew_status *st)
{
    solver_ctx *c = ctx;
    double rho[8], u[8], P[8];
    size_t i, steps = 0;
    int same = 1;

    for (i = 0; i < 8; i++) {
        rho[i] = 1.0 + 0.01 * (double)i;
        u[i] = 0.0;
        P[i] = 1.0;
    }
    *st = ew_solver_box(&c->cfg, 8, 1.0, 2.0, rho, u, P, &steps);
    for (i = 0; i < 8; i++)
        same &= rho[i] == 1.0 + 0.01 * (double)i && P[i] == 1.0;
    return (*st == EW_SUCCESS) ? steps > 0 : same;
}

/* The geometry of a run and ew_solver_check allocate nothing: the sweep
   finds zero allocations, and the results are whole. */
static int
run_solver_geometry(void *ctx, ew_status *st)
{
    solver_ctx *c = ctx;
    ew_solver_geometry g;
    const char *field = NULL;
    *st = ew_solver_check(&c->cfg, c->t, c->nt, &field);
    if (*st == EW_SUCCESS)
        *st = ew_solver_geometry_init(&c->cfg, c->t[c->nt - 1], &g, &field);
    return *st == EW_SUCCESS && field == NULL && g.last > 0.0
           && ew_solver_cell_updates(&g, c->t[c->nt - 1]) > 0.0;
}

/* ---- particle simulation ------------------------------------------------ */
/* Every block of a run is taken before the first step: a failed run
   delivers no frame at all. */
typedef struct {
    ew_dsmc_bottom bottom;
    int homogeneous;
    size_t frames;
    size_t threads;                /* > 1: the pool of a threaded replica */
    double solid_fraction;         /* > 0: the Enskog expansion's cells   */
} dsmc_ctx;

static int
dsmc_count_frame(const ew_dsmc_frame *f, void *ctx)
{
    (void)f;
    ((dsmc_ctx *)ctx)->frames++;
    return 0;
}

static int
hcs_count_frame(const ew_dsmc_hcs_frame *f, void *ctx)
{
    (void)f;
    ((dsmc_ctx *)ctx)->frames++;
    return 0;
}

static void
dsmc_config(ew_dsmc_config *c, ew_dsmc_bottom bottom)
{
    ew_dsmc_config_init(c);
    c->e = 0.9;
    c->beta = 0.5;
    c->kappa = 0.4;
    c->particles = 200;
    c->mass = 4.0;
    c->bottom = bottom;
    c->seed[0] = 1; c->seed[1] = 2; c->seed[2] = 3; c->seed[3] = 4;
    if (bottom == EW_DSMC_PLATE) {      /* the vibrating floor, Gamma = 4 */
        c->gravity = 1.0;
        c->plate_amplitude = 0.1;
        c->plate_frequency = 1.0;
    }
}

static int
run_dsmc_run(void *ctx, ew_status *st)
{
    dsmc_ctx *d = ctx;
    ew_dsmc_config c;
    static const double t[2] = {0.0, 0.5};

    dsmc_config(&c, d->bottom);
    c.solid_fraction = d->solid_fraction;
    c.seed[1] = c.seed[2] = c.seed[3] = 0;
    if (d->threads > 1) {
        c.threads = d->threads;
        c.particles = d->threads * EW_DSMC_THREAD_PARTICLES;
    }
    c.output = dsmc_count_frame;
    c.output_ctx = d;
    d->frames = 0;
    *st = ew_dsmc_run(&c, t, 2);
    return (*st == EW_SUCCESS) ? d->frames == 2 : d->frames == 0;
}

static int
run_dsmc_homogeneous(void *ctx, ew_status *st)
{
    dsmc_ctx *d = ctx;
    static const double t[2] = {0.0, 0.5};
    ew_dsmc_config c;

    dsmc_config(&c, EW_DSMC_WALL);
    c.theta0 = 0.5;
    c.T_tr0 = 1.0;
    c.hcs_output = hcs_count_frame;
    c.hcs_output_ctx = d;
    d->frames = 0;
    *st = ew_dsmc_homogeneous(&c, t, 2);
    return (*st == EW_SUCCESS) ? d->frames == 2 : d->frames == 0;
}

/* A workspace of either kind: NULL exactly on failure; a successful one
   advances and gives its frame. */
static int
run_dsmc_alloc(void *ctx, ew_status *st)
{
    const dsmc_ctx *d = ctx;
    ew_dsmc_config c;
    ew_dsmc_workspace *w;
    int ok;

    dsmc_config(&c, d->bottom);
    c.solid_fraction = d->solid_fraction;
    w = d->homogeneous ? ew_dsmc_homogeneous_alloc(&c, st) : ew_dsmc_alloc(&c, st);
    if (w == NULL)
        return *st != EW_SUCCESS;
    ok = *st == EW_SUCCESS && ew_dsmc_advance(w, 0.5) == EW_SUCCESS;
    if (d->homogeneous) {
        ew_dsmc_hcs_frame f;
        ok = ok && ew_dsmc_get_hcs_frame(w, &f) == EW_SUCCESS;
    } else {
        ew_dsmc_frame f;
        ok = ok && ew_dsmc_get_frame(w, &f) == EW_SUCCESS && f.nbins > 0;
    }
    ew_dsmc_free(w);
    return ok;
}

/* ew_dsmc_advance and the frames allocate nothing: a workspace set up
   outside the counted window runs with every allocation failing. */
typedef struct {
    ew_dsmc_workspace *w;
} dsmc_ws_ctx;

static void
dsmc_setup(void *ctx)
{
    ew_dsmc_config c;
    ew_status st;
    dsmc_config(&c, EW_DSMC_VACUUM);
    ((dsmc_ws_ctx *)ctx)->w = ew_dsmc_alloc(&c, &st);
}

static void
dsmc_teardown(void *ctx)
{
    ew_dsmc_free(((dsmc_ws_ctx *)ctx)->w);
    ((dsmc_ws_ctx *)ctx)->w = NULL;
}

static int
run_dsmc_advance(void *ctx, ew_status *st)
{
    ew_dsmc_workspace *w = ((dsmc_ws_ctx *)ctx)->w;
    ew_dsmc_frame f;
    if (w == NULL) {
        *st = EW_EFAILED;
        return 0;
    }
    *st = ew_dsmc_advance(w, 0.3);
    if (*st == EW_SUCCESS)
        *st = ew_dsmc_advance(w, 0.6);
    return *st == EW_SUCCESS && ew_dsmc_get_frame(w, &f) == EW_SUCCESS && f.t == 0.6;
}

/* ---- molecular dynamics ---------------------------------------------- */

static void
md_config(ew_md_config *c)
{
    ew_md_config_init(c);
    c->particles = 200;
    c->e = 0.9;
    c->beta = 0.3;
    c->equilibrate = 2;
    c->cluster_cell = 2.5;      /* clustering counters: 4^3 cubes, 2 x 2 columns */
}

/* ew_md_alloc: NULL exactly on failure; init, advance, the frame and the
   overlap check of a successful one allocate nothing. */
static int
run_md_alloc(void *ctx, ew_status *st)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_frame f;
    double d;
    int ok;
    (void)ctx;
    md_config(&c);
    w = ew_md_alloc(&c, st);
    if (w == NULL)
        return *st != EW_SUCCESS;
    ok = *st == EW_SUCCESS && ew_md_init(w) == EW_SUCCESS
         && ew_md_advance(w, 0.5) == EW_SUCCESS && ew_md_get_frame(w, &f) == EW_SUCCESS
         && f.t == 0.5 && ew_md_min_distance(w, &d) == EW_SUCCESS && d >= 1.0 - 1e-10
         && f.cluster_cells == 4 && isfinite(f.cluster) && f.pair_collisions > 0;
    ew_md_free(w);
    return ok;
}

/* ew_md_alloc, ew_md_init and ew_md_advance to t = 1 of the column or
   floor configured in c: the workspace (NULL when the allocation failed,
   *st then its status), with *st the status of init or the advance. */
static ew_md_workspace *
md_column_to_one(const ew_md_config *c, ew_status *st)
{
    ew_md_workspace *w = ew_md_alloc(c, st);
    if (w == NULL)
        return NULL;
    *st = ew_md_init(w);
    if (*st == EW_SUCCESS)
        *st = ew_md_advance(w, 1.0);
    return w;
}

/* The column (ctx: its ew_md_geometry): ew_md_alloc, init and an advance
   long enough for the front to leave the initial grid, whose growth
   allocates; the failure of any allocation is EW_ENOMEM from alloc or
   advance, and a successful run has grown the grid. */
static int
run_md_column(void *ctx, ew_status *st)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_column_frame f;
    double d;
    int ok;
    md_config(&c);
    c.geometry = *(const ew_md_geometry *)ctx;
    c.phi = 0.05;
    c.width = 5.0;
    c.particles = 300;
    w = md_column_to_one(&c, st);
    if (w == NULL)
        return *st != EW_SUCCESS;
    ok = *st == EW_ENOMEM
         || (*st == EW_SUCCESS && ew_md_get_column_frame(w, &f) == EW_SUCCESS && f.t == 1.0
             && f.grid_low < 0.0 && f.nbins > 0 && ew_md_min_distance_all(w, &d) == EW_SUCCESS
             && d >= 1.0 - 1e-10 && f.cluster_cells == 2 && isfinite(f.cluster_mean));
    ew_md_free(w);
    return ok;
}

/* A layer on a floor in gravity (ctx: EW_MD_WALL or EW_MD_PLATE): the
   plate's grid grows below the floor at the start (ew_md_init), the top's
   above it in the advance; EW_ENOMEM from either, or a run whose
   potential and wall impulse are positive. */
static int
run_md_floor(void *ctx, ew_status *st)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_column_frame f;
    int ok;
    md_config(&c);
    c.geometry = *(const ew_md_geometry *)ctx;
    c.width = 5.0;
    c.particles = 300;
    c.gravity = 1.0;
    c.plate_amplitude = 0.2;
    c.plate_frequency = 1.0;
    c.t_c = 1e-4;
    w = md_column_to_one(&c, st);
    if (w == NULL)
        return *st != EW_SUCCESS;
    ok = *st == EW_ENOMEM
         || (*st == EW_SUCCESS && ew_md_get_column_frame(w, &f) == EW_SUCCESS && f.t == 1.0
             && f.potential > 0.0 && f.wall_impulse > 0.0 && f.grid_low < 0.0);
    ew_md_free(w);
    return ok;
}

static void
md_sweep_impl(ew_test_state *t)
{
    static const ew_md_geometry wall = EW_MD_WALL, vacuum = EW_MD_VACUUM, plate = EW_MD_PLATE;
    const entry es[] = {
        {"ew_md_alloc/init/advance", run_md_alloc, NULL, NULL, NULL},
        {"ew_md column (wall)", run_md_column, (void *)&wall, NULL, NULL},
        {"ew_md column (vacuum)", run_md_column, (void *)&vacuum, NULL, NULL},
        {"ew_md floor (gravity)", run_md_floor, (void *)&wall, NULL, NULL},
        {"ew_md floor (plate)", run_md_floor, (void *)&plate, NULL, NULL},
    };
    size_t k;
    for (k = 0; k < sizeof es / sizeof es[0]; k++) {
        long calls = sweep(t, &es[k]);
        printf("  %-24s %4ld allocations, each failed in turn\n", es[k].name, calls);
    }
}

/* ---- the particle-continuum hybrid (csrc/hybrid/) ---------------------- */

/* alloc (particles, solver), advance (the solver may grow, the particles
   allocate nothing), frame (its arrays): NULL exactly on failure, EW_ENOMEM
   from any step, or a run with a positive kinetic energy and emissions. */
static int
run_hybrid(void *ctx, ew_status *st)
{
    ew_hybrid_config c;
    ew_hybrid_workspace *w;
    ew_hybrid_frame f;
    int ok;

    ew_hybrid_config_init(&c);
    c.e = 0.9;
    c.beta = *(const double *)ctx;
    c.knudsen = 0.5;
    c.density = 1000.0;     /* cell 0 holds the mass of 46 particles */
    c.cells = 20;
    w = ew_hybrid_alloc(&c, 1.0, st);
    if (w == NULL)
        return *st != EW_SUCCESS;
    *st = ew_hybrid_advance(w, 1.0);
    if (*st == EW_SUCCESS)
        *st = ew_hybrid_get_frame(w, &f);
    ok = *st == EW_ENOMEM
         || (*st == EW_SUCCESS && f.kinetic > 0.0 && f.emitted > 0 && f.t == 1.0);
    ew_hybrid_free(w);
    return ok;
}

static void
hybrid_sweep_impl(ew_test_state *t)
{
    static const double smooth = -1.0, rough = 0.5;
    const entry es[] = {
        {"ew_hybrid (smooth)", run_hybrid, (void *)&smooth, NULL, NULL},
        {"ew_hybrid (rough)", run_hybrid, (void *)&rough, NULL, NULL},
    };
    size_t k;
    for (k = 0; k < sizeof es / sizeof es[0]; k++) {
        long calls = sweep(t, &es[k]);
        printf("  %-24s %4ld allocations, each failed in turn\n", es[k].name, calls);
    }
}

/* With an argument, only the entries whose name contains it. */
int
main(int argc, char **argv)
{
    ew_test_state t = {"test_alloc_fail", 0, 0};
    static const int energy = 1, momentum = 0;
    solver_ctx sc0, sc1, sc2, sc3, sc4, sc5, sc6, sc7, sc8, sc9, sc10, sc11;
    solver_ctx sc12;
    dsmc_ctx dw = {EW_DSMC_WALL, 0, 0, 1, 0.0}, dv = {EW_DSMC_VACUUM, 0, 0, 1, 0.0};
    dsmc_ctx db = {EW_DSMC_BOX, 0, 0, 1, 0.0}, dh = {EW_DSMC_WALL, 1, 0, 1, 0.0};
    dsmc_ctx dp = {EW_DSMC_PLATE, 0, 0, 1, 0.0}, dt = {EW_DSMC_WALL, 0, 0, 2, 0.0};
    dsmc_ctx de = {EW_DSMC_WALL, 0, 0, 1, 0.2}, dev = {EW_DSMC_VACUUM, 0, 0, 1, 0.3};
    dsmc_ctx dep = {EW_DSMC_PLATE, 0, 0, 1, 0.2};
    dsmc_ws_ctx ws = {NULL};
    size_t k;
    long calls;

    gsl_set_error_handler_off();
    solver_ctx_init(&sc0, 0.0);
    solver_ctx_init(&sc1, 0.2);      /* start from the classical solution */
    solver_ctx_init(&sc2, 0.0);      /* a hydrostatic layer in gravity */
    sc2.cfg.layer = 5.0;
    sc2.cfg.gravity = 0.4;
    sc2.cfg.initial = EW_INITIAL_HYDROSTATIC;
    solver_ctx_init(&sc3, 0.0);      /* the dense gas (solver/eos.c) */
    sc3.cfg.solid_fraction = 0.3;
    sc3.cfg.restitution = 0.9;
    sc12 = sc3;                      /* the dense start from its fan (init.c) */
    sc12.cfg.t0 = 0.2;
    sc12.cfg.output_ctx = &sc12;
    solver_ctx_init(&sc4, 0.0);      /* the relaxing rotation (solver/relax.c) */
    {
        ew_coefficients cf;
        (void)ew_coefficients_compute(0.9, 0.5, 0.4, 0.0, &cf);
        sc4.cfg.gamma = cf.gamma;
        sc4.cfg.delta = cf.delta;
        sc4.cfg.rotation = EW_ROTATION_RELAXING;
        sc4.cfg.restitution = 0.9;
        sc4.cfg.roughness = 0.5;
    }
    solver_ctx_init(&sc5, 0.0);      /* Navier-Stokes (solver/viscous.c) */
    sc5.cfg.gamma = 5.0 / 3.0;
    sc5.cfg.delta = 0.17;
    sc5.cfg.transport.model = EW_SOLVER_NAVIER_STOKES;
    sc5.cfg.restitution = 0.9;
    /* Navier-Stokes for rough spheres, locked and relaxing */
    sc6 = sc4;
    sc6.cfg.rotation = EW_ROTATION_LOCKED;
    sc6.cfg.transport.model = EW_SOLVER_NAVIER_STOKES;
    sc6.cfg.output_ctx = &sc6;
    sc7 = sc4;
    sc7.cfg.transport.model = EW_SOLVER_NAVIER_STOKES;
    sc7.cfg.output_ctx = &sc7;
    /* Navier-Stokes in gravity: a hydrostatic layer on a wall, and on the
       plate (solver/viscous.c, (V11)) */
    sc8 = sc5;
    sc8.cfg.delta = 0.0;
    sc8.cfg.restitution = 1.0;
    sc8.cfg.layer = 5.0;
    sc8.cfg.gravity = 0.4;
    sc8.cfg.initial = EW_INITIAL_HYDROSTATIC;
    sc8.cfg.output_ctx = &sc8;
    sc9 = sc8;
    sc9.cfg.bottom = EW_BOTTOM_PLATE;
    sc9.cfg.plate.amplitude = 2.0;
    sc9.cfg.plate.frequency = 0.1;
    sc9.cfg.output_ctx = &sc9;
    /* the dense gas with Navier-Stokes transport (viscous.c, (V12), (V13)):
       a hydrostatic dense layer at e = 0.9 on a wall, and on the plate */
    sc10 = sc8;
    sc10.cfg.solid_fraction = 0.2;
    sc10.cfg.restitution = 0.9;
    sc10.cfg.delta = 0.17;
    sc10.cfg.output_ctx = &sc10;
    sc11 = sc9;
    sc11.cfg.solid_fraction = 0.2;
    sc11.cfg.output_ctx = &sc11;
    const entry entries[] = {
        {"ew_coefficients_compute", run_closure, NULL, NULL, NULL},
        {"pointwise kernels", run_kernels, NULL, NULL, NULL},
        {"ew_beta_min", run_beta_min, NULL, NULL, NULL},
        {"ew_rough_hcs_compute", run_rough_hcs, NULL, NULL, NULL},
        {"ew_x_max", run_x_max, NULL, NULL, NULL},
        {"ew_escape", run_escape, NULL, NULL, NULL},
        {"ew_composite_energy", run_composite, (void *)&energy, NULL, NULL},
        {"ew_composite_momentum", run_composite, (void *)&momentum, NULL, NULL},
        {"ew_dense_escape_speed", run_dense_escape, NULL, NULL, NULL},
        {"ew_dense_rarefaction", run_dense_rarefaction, NULL, NULL, NULL},
        {"ew_dense_riemann_star", run_dense_tube, NULL, NULL, NULL},
        {"ew_dense_tube_run", run_dense_tube, (void *)&energy, NULL, NULL},
        {"ew_solver_alloc", run_solver_alloc, &sc1, NULL, NULL},
        {"ew_solver_advance", run_solver_advance, &sc0, solver_setup, solver_teardown},
        {"ew_solver_run", run_solver_run, &sc1, solver_setup, solver_teardown},
        {"ew_solver_solve", run_solver_solve, &sc0, NULL, NULL},
        {"ew_solver_geometry_init", run_solver_geometry, &sc1, NULL, NULL},
        {"ew_solver_alloc (gravity)", run_solver_alloc, &sc2, NULL, NULL},
        {"ew_solver_run (gravity)", run_solver_run, &sc2, solver_setup, solver_teardown},
        {"ew_solver_alloc (dense)", run_solver_alloc, &sc3, NULL, NULL},
        {"ew_solver_advance (dense)", run_solver_advance, &sc3, solver_setup,
         solver_teardown},
        {"ew_solver_alloc (dense, t0)", run_solver_alloc, &sc12, NULL, NULL},
        {"ew_solver_run (dense, t0)", run_solver_run, &sc12, solver_setup,
         solver_teardown},
        {"ew_solver_alloc (relaxing)", run_solver_alloc, &sc4, NULL, NULL},
        {"ew_solver_advance (relaxing)", run_solver_advance, &sc4, solver_setup,
         solver_teardown},
        {"ew_solver_advance (navier-stokes)", run_solver_advance, &sc5,
         solver_setup, solver_teardown},
        {"ew_solver_box", run_solver_box, &sc5, NULL, NULL},
        {"ew_solver_advance (navier-stokes, rough)", run_solver_advance, &sc6,
         solver_setup, solver_teardown},
        {"ew_solver_box (rough)", run_solver_box, &sc6, NULL, NULL},
        {"ew_solver_advance (navier-stokes, relaxing)", run_solver_advance, &sc7,
         solver_setup, solver_teardown},
        {"ew_solver_alloc (navier-stokes, gravity)", run_solver_alloc, &sc8, NULL, NULL},
        {"ew_solver_run (navier-stokes, gravity)", run_solver_run, &sc8,
         solver_setup, solver_teardown},
        {"ew_solver_alloc (navier-stokes, plate)", run_solver_alloc, &sc9, NULL, NULL},
        {"ew_solver_run (navier-stokes, plate)", run_solver_run, &sc9,
         solver_setup, solver_teardown},
        {"ew_solver_alloc (dense navier-stokes, gravity)", run_solver_alloc, &sc10,
         NULL, NULL},
        {"ew_solver_alloc (dense navier-stokes, plate)", run_solver_alloc, &sc11,
         NULL, NULL},
        {"ew_solver_run (dense navier-stokes, gravity)", run_solver_run, &sc10,
         solver_setup, solver_teardown},
        {"ew_solver_run (dense navier-stokes, plate)", run_solver_run, &sc11,
         solver_setup, solver_teardown},
        {"ew_dsmc_run (wall)", run_dsmc_run, &dw, NULL, NULL},
        {"ew_dsmc_run (vacuum)", run_dsmc_run, &dv, NULL, NULL},
        {"ew_dsmc_run (box)", run_dsmc_run, &db, NULL, NULL},
        {"ew_dsmc_run (plate)", run_dsmc_run, &dp, NULL, NULL},
        {"ew_dsmc_run (2 threads)", run_dsmc_run, &dt, NULL, NULL},
        {"ew_dsmc_run (Enskog, wall)", run_dsmc_run, &de, NULL, NULL},
        {"ew_dsmc_run (Enskog, vacuum)", run_dsmc_run, &dev, NULL, NULL},
        {"ew_dsmc_run (Enskog, plate)", run_dsmc_run, &dep, NULL, NULL},
        {"ew_dsmc_alloc (Enskog)", run_dsmc_alloc, &de, NULL, NULL},
        {"ew_dsmc_homogeneous", run_dsmc_homogeneous, &dw, NULL, NULL},
        {"ew_dsmc_alloc (box)", run_dsmc_alloc, &db, NULL, NULL},
        {"ew_dsmc_homogeneous_alloc", run_dsmc_alloc, &dh, NULL, NULL},
        {"ew_dsmc_advance", run_dsmc_advance, &ws, dsmc_setup, dsmc_teardown},
    };
    for (k = 0; k < sizeof entries / sizeof entries[0]; k++) {
        if (argc > 1 && strstr(entries[k].name, argv[1]) == NULL)
            continue;
        calls = sweep(&t, &entries[k]);
        printf("  %-24s %4ld allocations, each failed in turn\n",
               entries[k].name, calls);
    }
    md_sweep_impl(&t);
    hybrid_sweep_impl(&t);
    EW_CHECK(&t, ew_fault_live() == 0, "%ld blocks live at exit", ew_fault_live());
    return ew_test_summary(&t);
}
