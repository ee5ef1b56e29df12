/*
 * hybrid.c -- the particle-continuum hybrid of the expansion (docs/hybrid.md).
 *
 * Where.  In the mass coordinate h (from the vacuum) the mean free path is
 * lambda_h = 1/(sqrt(2) pi) at any density (docs/dsmc.md, "Units"), and a
 * shell h has h/lambda_h mean free paths of gas between it and the vacuum:
 *     Kn(h) = lambda_h / h,                                          (H1)
 * the local Knudsen number of the layer above the shell (the Kn of
 * a row, 0.225/h_m, is (H1) at h_m).  The particles hold the shells with
 * Kn > Kn_I, 0 < h < h_I = lambda_h / Kn_I; the Lagrangian solver (the
 * model (8), Euler or flux-limited Navier-Stokes, locked or relaxing
 * rotation) holds
 * h > h_I in its own coordinate h' = h - h_I (the solver is invariant
 * under that shift: the undisturbed gas (11) depends on t only).
 *
 * The interface is a material surface: the solver's face 0 (its imposed top
 * face, ew_solver_config.top), at X_I(t) in the particles' frame, moving
 * with the face velocity u* of each coupling step.  For the particles it is
 * a piston.  Mass: no net mass crosses a material surface, so every
 * particle that reaches the piston is removed and at once replaced by one
 * drawn from the flux of the continuum's half-range Maxwellian across the
 * moving face,
 *     f(v) ~ (u* - v_x) exp(-|v - u* e_x|^2 / (2 T)),  v_x < u*,      (H2)
 * T = T_tr = P_0/(gamma rho_0) of cell 0, its rotational surface velocities
 * W Maxwellian at cell 0's T_rot (the relaxing rotation's field; theta_0 T,
 * the partition of the locked model (8)):
 *     v_x = u* - (-2 T ln U)^(1/2),  v_y, v_z ~ N(0, T),
 *     W_i ~ N(0, T_rot/kappa)  (smooth spheres keep W = 0).         (H3)
 * The number emitted equals the number absorbed, so h_I is exactly
 * Lagrangian and no cell of the mesh changes its mass.  What this costs:
 * the mass flux across h_I is zero in every coupling step, not only on
 * average, and the returning flux follows the particles' arrivals rather
 * than the continuum's density (a diffuse wall at the continuum's state).
 * Momentum and energy are conserved exactly: over a coupling step
 * [t, t + dt] the particles' momentum changes at the piston by dp = sum w
 * (v_x' - v_x) and their energy by dE = sum w [(1/2)(|v'|^2 - |v|^2) +
 * (1/2) kappa (|W'|^2 - |W|^2)], and the continuum's face 0 carries
 * exactly their opposites into cell 0,
 *     dt p*_0 = -dp,   dt (p* u*)_0 = -dE                             (H5)
 * (the AMAR-style flux coupling of Garcia, Bell, Crutchfield & Alder,
 * J. Comput. Phys. 154 (1999) 134: the continuum's interface fluxes are
 * the booked particle fluxes; with the relaxing rotation the rotational
 * part of dE goes into cell 0's e_rot, the rest into its translational
 * energy), so the totals are conserved to rounding;
 * a specular piston would give dE = u* dp, the ordinary face flux, and no
 * heat across the interface; (H3) carries the heat both ways.
 *
 * The face velocity.  The piston moves with the continuum's face velocity,
 * the velocity of cell 0's right state at face 0 at mid-step,
 *     u* = u_R(0, t + dt/2),                                          (H4)
 * so the interface is the continuum's material shell h_I and the volume of
 * cell 0 changes with the motion of the piston: the two domains never
 * overlap or part.  (The acoustic u* = u_R + (p_I - p_R)/C_R with the
 * particles' pressure p_I from earlier coupling steps was tried first:
 * the noise of p_I, a few arrivals per step, moved the face by a fifth of
 * cell 0 per step and the Euler run folded cell 0 at t = 0.17; an
 * exponentially filtered delivery of the booked fluxes kept too much
 * momentum in transit, 0.08 of 0.97 at t = 2.)  (H4) only sets the
 * geometry; whatever u* is, (H5) conserves.
 *
 * Budgets (tests): the particles' energy plus their collision losses plus
 * the booked energy is their initial energy to rounding, and likewise their
 * momentum (H6); the continuum's own budget is that of the solver with the
 * booked fluxes at face 0 (H7, the frame's continuum_residual).
 *
 * Time.  The solver steps (cfl 1, uniform mesh over H(t_last) of (12)) are
 * the coupling steps; in each the particles take ceil(dt nu_max/dt_factor)
 * steps of the DSMC's split (move dt/2, sort, collide, move dt/2,
 * particles.c), nu_max the largest collision frequency of their blocks.
 *
 * Not here (docs/hybrid.md): h_I moving deeper as the layer rarefies,
 * threads.
 */
#define _POSIX_C_SOURCE 200809L   /* clock_gettime */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hybrid/hybrid_impl.h"

struct ew_hybrid_workspace {
    ew_hybrid_config c;
    ew_coefficients cf;
    int relaxing;                  /* the continuum's T_rot is a field      */
    double h_I, t;
    ew_solver_workspace *sv;
    ew_hy_particles q;
    double u_I;
    double booked_J, booked_E, lost;
    double P0, E0;                 /* the particles' initial totals         */
    size_t collisions, steps, coupling, emitted;
    double seconds;
    ew_status failed;
    double *fr;                    /* frame arrays: 7 (nbins + cap)         */
    size_t fr_len;
};

static double
cpu_seconds_impl(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void
ew_hybrid_config_init(ew_hybrid_config *c)
{
    memset(c, 0, sizeof *c);
    c->e = 1.0;
    c->beta = -1.0;
    c->kappa = EW_KAPPA_SOLID_SPHERE;
    c->knudsen = EW_HYBRID_KNUDSEN;
    c->density = EW_HYBRID_DENSITY;
    c->cell_particles = EW_DSMC_CELL;
    c->bin_particles = EW_DSMC_BIN;
    c->dt_factor = EW_DSMC_DT_FACTOR;
    c->cells = 0;
    c->order = 2;
    c->transport = EW_SOLVER_NAVIER_STOKES;
    c->rotation = EW_ROTATION_RELAXING;
    c->seed[0] = 1;
}

/* The solver's config of the continuum part (cells as configured, or 1 for
   the automatic choice until auto_cells_impl). */
static void
solver_config_impl(const ew_hybrid_config *c, const ew_coefficients *cf,
                   ew_solver_config *s)
{
    ew_solver_config_init(s, cf->gamma, cf->delta);
    s->cells = c->cells > 0 ? c->cells : 1;
    s->order = c->order;
    s->mesh = EW_MESH_UNIFORM;
    s->restitution = c->e;
    s->roughness = c->beta;
    s->inertia = c->kappa;
    s->transport.model = c->transport;
    s->rotation = c->rotation;
}

static int
top_stub_impl(const ew_solver_top_state *s, double *us, double *J, double *E,
              double *Er, void *ctx)
{
    return 0;
}

/* The particle count of c: density h_I, rounded. */
static double
particle_count_impl(const ew_hybrid_config *c)
{
    return floor(c->density * EW_HYBRID_LAMBDA_H / c->knudsen + 0.5);
}

/* density times the mass of the solver's first cell (NaN if its geometry
   fails). */
static double
cell_particles_impl(const ew_solver_config *s, const ew_hybrid_config *c,
                    double t_last)
{
    ew_solver_geometry g;
    if (ew_solver_geometry_init(s, t_last, &g, NULL) != EW_SUCCESS)
        return NAN;
    return c->density * g.first;
}

/* cells = 0: EW_HYBRID_CELLS, or fewer where the first cell would hold
   less than EW_HYBRID_CELL_PARTICLES_MIN particles' mass (s->cells is 1
   on entry: its first cell is the whole designed span). */
static void
auto_cells_impl(ew_solver_config *s, const ew_hybrid_config *c, double t_last)
{
    double m, n;
    if (c->cells > 0)
        return;
    m = cell_particles_impl(s, c, t_last);
    n = floor(m / EW_HYBRID_CELL_PARTICLES_MIN);
    s->cells = !(n >= 1.0) ? 1 : (n >= EW_HYBRID_CELLS ? EW_HYBRID_CELLS : (size_t)n);
}

static const char *
check_fields_impl(const ew_hybrid_config *c, double t_last)
{
    double np;
    if (!(c->e > 0.0 && c->e <= 1.0))
        return "e";
    if (!(c->beta >= -1.0 && c->beta <= 1.0))
        return "beta";
    if (!(c->kappa > 0.0 && c->kappa <= EW_KAPPA_MAX))
        return "kappa";
    if (!(c->knudsen >= EW_HYBRID_KNUDSEN_MIN && c->knudsen <= EW_HYBRID_KNUDSEN_MAX))
        return "knudsen";
    if (!(c->density > 0.0 && c->density < HUGE_VAL))
        return "density";
    np = particle_count_impl(c);
    if (!(np >= EW_HYBRID_PARTICLES_MIN && np <= EW_HYBRID_PARTICLES_MAX))
        return "particles";
    if (c->cell_particles < EW_DSMC_CELL_MIN || c->cell_particles > EW_DSMC_CELL_MAX)
        return "cell_particles";
    if (c->bin_particles < EW_DSMC_BIN_MIN || (double)c->bin_particles > np)
        return "bin_particles";
    if (!(c->dt_factor > 0.0 && c->dt_factor <= 1.0))
        return "dt_factor";
    if (c->cells > EW_SOLVER_MAX_CELLS)
        return "cells";
    if (c->order != 1 && c->order != 2)
        return "order";
    if ((unsigned)c->transport >= EW_SOLVER_TRANSPORT_COUNT)
        return "transport";
    if ((unsigned)c->rotation >= EW_ROTATION_COUNT)
        return "rotation";
    /* the Euler continuum is refused: its first cell became non-physical
       in 15 of 112 short random runs (3 of 53 locked, 12 of 59 relaxing),
       where the Navier-Stokes continuum failed 1 of 97, at e = 0.59
       (benchmarks/soak.py, family hybrid; docs/hybrid.md, section 3) */
    if (c->transport == EW_SOLVER_EULER)
        return "transport";
    if ((c->seed[0] | c->seed[1] | c->seed[2] | c->seed[3]) == 0)
        return "seed";
    if (!(t_last > 0.0 && t_last < HUGE_VAL))
        return "t_last";
    return NULL;
}

ew_status
ew_hybrid_check(const ew_hybrid_config *c, double t_last, const char **field)
{
    const char *dummy, *f;
    ew_coefficients cf;
    ew_solver_config s;

    if (field == NULL)
        field = &dummy;
    *field = NULL;
    if (c == NULL) {
        *field = "config";
        return EW_EINVAL;
    }
    if ((f = check_fields_impl(c, t_last)) != NULL) {
        *field = f;
        return EW_EDOM;
    }
    if (ew_coefficients_compute(c->e, c->beta, c->kappa, 1.0, &cf) != EW_SUCCESS
        || !cf.valid) {
        *field = "closure";
        return EW_EDOM;
    }
    solver_config_impl(c, &cf, &s);
    s.top = top_stub_impl;
    if (ew_solver_check(&s, &t_last, 1, &f) == EW_SUCCESS)
        auto_cells_impl(&s, c, t_last);
    if (ew_solver_check(&s, &t_last, 1, &f) != EW_SUCCESS) {
        *field = (f != NULL && strcmp(f, "transport") == 0) ? "closure" : "cells";
        return EW_EDOM;
    }
    if (!(cell_particles_impl(&s, c, t_last) >= EW_HYBRID_CELL_PARTICLES_MIN)) {
        *field = "cells";
        return EW_EDOM;
    }
    return EW_SUCCESS;
}

double
ew_hybrid_cell_particles(const ew_hybrid_config *c, double t_last)
{
    ew_coefficients cf;
    ew_solver_config s;
    if (c == NULL || check_fields_impl(c, t_last) != NULL
        || ew_coefficients_compute(c->e, c->beta, c->kappa, 1.0, &cf) != EW_SUCCESS
        || !cf.valid)
        return NAN;
    solver_config_impl(c, &cf, &s);
    s.top = top_stub_impl;
    auto_cells_impl(&s, c, t_last);
    return cell_particles_impl(&s, c, t_last);
}

/* The coupling step (H3)-(H5): the solver's top-face callback. */
static int
top_impl(const ew_solver_top_state *s, double *us, double *J, double *E,
         double *Er, void *ctx)
{
    ew_hybrid_workspace *w = ctx;
    const double g = w->cf.gamma;
    ew_hy_ledger lg;
    ew_hy_piston pi;

    memset(&lg, 0, sizeof lg);
    pi.u = s->u;                                                    /* (H4) */
    pi.X0 = w->h_I + s->X;
    pi.T = s->P0 / (g * s->rho0);
    pi.T_rot = w->relaxing ? s->T_rot0 : w->cf.theta * pi.T;
    if (!(pi.u == pi.u && fabs(pi.u) < HUGE_VAL && pi.T > 0.0
          && pi.T < HUGE_VAL && pi.T_rot >= 0.0 && pi.T_rot < HUGE_VAL)) {
        w->failed = EW_ENONPHYS;
        return 1;
    }
    ew_hy_particles_step(&w->q, &pi, s->dt, &lg);
    *us = pi.u;
    *J = -lg.dp;                                                    /* (H5) */
    *E = -lg.dE;
    *Er = -lg.dE_rot;
    w->u_I = pi.u;
    w->booked_J += *J;
    w->booked_E += *E;
    w->lost += lg.lost;
    w->collisions += lg.collisions;
    w->steps += lg.steps;
    w->emitted += lg.emitted;
    w->coupling++;
    if (w->c.max_collisions > 0 && w->collisions > w->c.max_collisions) {
        w->failed = EW_EMAXITER;
        return 1;
    }
    return 0;
}

static ew_status
alloc_parts_impl(ew_hybrid_workspace *w, double t_last)
{
    const ew_hybrid_config *c = &w->c;
    ew_solver_config s;
    ew_status st;
    size_t n = (size_t)particle_count_impl(c);

    if (ew_dsmc_rule_init(&w->q.rule, c->e, c->beta, c->kappa) != EW_SUCCESS)
        return EW_EDOM;
    w->q.kappa = c->kappa;
    w->q.smooth = (c->beta == -1.0);
    w->q.cell_particles = c->cell_particles;
    w->q.bin_particles = c->bin_particles;
    w->q.dt_factor = c->dt_factor;
    w->q.key[0] = c->seed[0] ^ c->seed[2];
    w->q.key[1] = c->seed[1] ^ c->seed[3];
    st = ew_hy_particles_init(&w->q, n, w->h_I, 1.0 / w->cf.gamma,
                              w->cf.theta / w->cf.gamma, c->seed);
    if (st != EW_SUCCESS)
        return st;
    ew_hy_particles_totals(&w->q, &w->P0, &w->E0);
    solver_config_impl(c, &w->cf, &s);
    auto_cells_impl(&s, c, t_last);
    s.top = top_impl;
    s.top_ctx = w;
    w->sv = ew_solver_alloc(&s, &t_last, 1, &st);
    return st;
}

ew_hybrid_workspace *
ew_hybrid_alloc(const ew_hybrid_config *c, double t_last, ew_status *status)
{
    ew_hybrid_workspace *w;
    ew_status st = ew_hybrid_check(c, t_last, NULL), dummy;

    if (status == NULL)
        status = &dummy;
    *status = st;
    if (st != EW_SUCCESS)
        return NULL;
    w = calloc(1, sizeof *w);
    if (w == NULL) {
        *status = EW_ENOMEM;
        return NULL;
    }
    w->c = *c;
    (void)ew_coefficients_compute(c->e, c->beta, c->kappa, 1.0, &w->cf);
    w->h_I = EW_HYBRID_LAMBDA_H / c->knudsen;
    w->relaxing = c->rotation == EW_ROTATION_RELAXING && c->beta != -1.0;
    w->seconds = -cpu_seconds_impl();
    st = alloc_parts_impl(w, t_last);
    w->seconds += cpu_seconds_impl();
    if (st != EW_SUCCESS) {
        ew_hybrid_free(w);
        *status = st;
        return NULL;
    }
    return w;
}

void
ew_hybrid_free(ew_hybrid_workspace *w)
{
    if (w == NULL)
        return;
    ew_solver_free(w->sv);
    ew_hy_particles_free(&w->q);
    free(w->fr);
    free(w);
}

ew_status
ew_hybrid_advance(ew_hybrid_workspace *w, double t1)
{
    ew_status st;
    double t0;

    if (w == NULL)
        return EW_EINVAL;
    if (w->failed != EW_SUCCESS)
        return w->failed;
    if (!(t1 >= w->t && t1 < HUGE_VAL))
        return EW_EDOM;
    t0 = cpu_seconds_impl();
    st = ew_solver_advance(w->sv, t1);
    w->seconds += cpu_seconds_impl() - t0;
    if (st == EW_EFAILED && w->failed != EW_SUCCESS)
        st = w->failed;
    if (st != EW_SUCCESS) {
        w->failed = st;
        return st;
    }
    w->t = t1;
    return EW_SUCCESS;
}

double
ew_hybrid_time(const ew_hybrid_workspace *w)
{
    return w == NULL ? NAN : w->t;
}

/* The continuum's cells into the frame arrays from index j0. */
static void
frame_cells_impl(ew_hybrid_workspace *w, const ew_solver_frame *s,
                 double *a[7], size_t j0)
{
    const double g = w->cf.gamma;
    size_t i;
    for (i = 0; i < s->n; i++) {
        const size_t j = j0 + i;
        a[0][j] = w->h_I + s->h[i];
        a[1][j] = s->dh[i];
        a[2][j] = w->h_I + s->X[i];
        a[3][j] = s->rho[i];
        a[4][j] = s->u[i];
        a[5][j] = s->T_tr != NULL ? s->T_tr[i] : s->P[i] / (g * s->rho[i]);
        a[6][j] = s->T_rot != NULL ? s->T_rot[i] : w->cf.theta * a[5][j];
    }
}

ew_status
ew_hybrid_get_frame(ew_hybrid_workspace *w, ew_hybrid_frame *f)
{
    ew_solver_frame s;
    double *a[7], Kp, Pp, Ep;
    const double *b[7];
    size_t nb, len, k;

    if (w == NULL || f == NULL)
        return EW_EINVAL;
    if (ew_solver_get_frame(w->sv, &s) != EW_SUCCESS)
        return EW_EINVAL;
    ew_hy_particles_bins(&w->q, &Kp);
    ew_hy_particles_totals(&w->q, &Pp, &Ep);
    nb = w->q.nbins;
    len = nb + s.n;
    if (len > w->fr_len) {
        double *fr = realloc(w->fr, 7 * len * sizeof *fr);
        if (fr == NULL)
            return EW_ENOMEM;
        w->fr = fr;
        w->fr_len = len;
    }
    b[0] = w->q.bh; b[1] = w->q.bdh; b[2] = w->q.bX; b[3] = w->q.brho;
    b[4] = w->q.bu; b[5] = w->q.bTt; b[6] = w->q.bTr;
    for (k = 0; k < 7; k++) {
        a[k] = w->fr + k * len;
        memcpy(a[k], b[k], nb * sizeof *a[k]);
    }
    frame_cells_impl(w, &s, a, nb);
    memset(f, 0, sizeof *f);
    f->t = w->t;
    f->nbins = nb;
    f->ncells = s.n;
    f->h = a[0]; f->dh = a[1]; f->X = a[2]; f->rho = a[3];
    f->u = a[4]; f->T_tr = a[5]; f->T_rot = a[6];
    f->h_I = w->h_I;
    f->X_I = w->h_I + s.front;
    f->u_I = w->u_I;
    f->kinetic_particles = Kp;
    f->kinetic_continuum = s.kinetic;
    f->kinetic = Kp + s.kinetic;
    f->momentum_particles_raw = Pp;
    f->momentum_particles0 = w->P0;
    f->momentum_particles = -(Pp - w->P0);
    f->momentum_continuum = s.momentum;
    f->momentum = f->momentum_particles + s.momentum;
    f->booked_impulse = w->booked_J;
    f->booked_energy = w->booked_E;
    f->energy_particles = Ep;
    f->energy_particles0 = w->E0;
    f->dissipated_particles = w->lost;
    f->continuum_residual = s.residual;
    f->continuum_entropy_fix = s.entropy_fix;
    f->wall_impulse = s.wall_impulse;
    f->particles = w->q.n;
    f->collisions = w->collisions;
    f->particle_steps = w->steps;
    f->coupling_steps = w->coupling;
    f->emitted = w->emitted;
    f->seconds = w->seconds;
    return EW_SUCCESS;
}
