/*
 * workspace.c -- configuration, the workspace, the mesh extent and the
 * active region of the finite-volume solver.
 *
 * The settings (enums, limits, defaults) are those of expwave.h; the
 * Python binding exports them, and the Python layer derives its checks
 * and its memory estimate from them.  Everything that decides how many
 * cells exist and how many are active is in this file
 * (solver_internal.h, "Mesh extent and active cells").
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solver/solver_internal.h"

/* ------------------------------------------------------------------------ */
/* Configuration                                                            */
/* ------------------------------------------------------------------------ */

void
ew_solver_config_init(ew_solver_config *c, double gamma, double delta)
{
    memset(c, 0, sizeof *c);
    c->gamma = gamma;
    c->delta = delta;
    c->cells = 0;
    c->order = 2;
    c->mesh = EW_MESH_GRADED;
    c->grading = EW_SOLVER_DEFAULT_GRADING;
    c->cfl = 1.0;
    c->limiter = EW_LIMITER_MC;
    c->riemann = EW_RIEMANN_ACOUSTIC;
    c->dual_energy = EW_SOLVER_DEFAULT_DUAL_ENERGY;
    c->t0 = 0.0;
    c->buffer = EW_SOLVER_DEFAULT_BUFFER;
    c->layer = 0.0;
    c->bottom = EW_BOTTOM_WALL;
    c->max_steps = 0;
    c->monitor = NULL;
    c->monitor_ctx = NULL;
    c->monitor_work = 65536;
    c->output = NULL;
    c->output_ctx = NULL;
    c->gravity = 0.0;
    c->initial = EW_INITIAL_UNIFORM;
    c->solid_fraction = 0.0;
    c->restitution = 1.0;
    c->g0_form = EW_G0_CARNAHAN_STARLING;
    c->rotation = EW_ROTATION_LOCKED;      /* solver/relax.c */
    c->roughness = -1.0;
    c->inertia = EW_KAPPA_SOLID_SPHERE;
    c->rotation_relax = 1.0;
    c->transport.model = EW_SOLVER_EULER;
    c->transport.variant = (int)EW_TRANSPORT_AUTO;
    c->transport.limiter = EW_SOLVER_TRANSPORT_LIMITER;
}

/* The options of the scheme (everything but the physics and the times);
   *field names the one that fails. */
static ew_status
validate_numerics_impl(const ew_solver_config *c, const char **field)
{
    if (c->cells < 1 || c->cells > EW_SOLVER_MAX_CELLS)
        *field = "cells";
    else if (c->order != 1 && c->order != 2)
        *field = "order";
    else if ((unsigned)c->mesh >= EW_MESH_COUNT)
        *field = "mesh";
    else if ((unsigned)c->limiter >= EW_LIMITER_COUNT)
        *field = "limiter";
    else if ((unsigned)c->riemann >= EW_RIEMANN_COUNT)
        *field = "riemann";
    else if (!(c->grading >= EW_SOLVER_GRADING_MIN
               && c->grading <= EW_SOLVER_GRADING_MAX))
        *field = "grading";
    else if (!(c->cfl > 0.0 && c->cfl <= 1.0))
        *field = "cfl";
    else if (!(c->dual_energy >= 0.0 && c->dual_energy <= 1.0))
        *field = "dual_energy";
    else if (c->buffer < EW_SOLVER_BUFFER_MIN || c->buffer > EW_SOLVER_BUFFER_MAX)
        *field = "buffer";
    else if (c->monitor_work == 0)
        *field = "monitor_work";
    else
        return EW_SUCCESS;
    return EW_EINVAL;
}

/* The classical fan of a start at t0 > 0 covers 0 < h < t0 (13), and the
   mesh beyond H(t_last) repeats its last cell: the fan must fit in
   EW_SOLVER_MAX_CELLS cells (when delta t0 >> 1 it does not, and merely
   counting its cells would not end). */
static int
fan_fits_impl(const ew_solver_config *c, double t_last)
{
    ew_sv_params p;
    double last;

    if (c->t0 == 0.0)
        return 1;
    ew_sv_params_init(&p, c, t_last);
    if (p.c0 * c->t0 <= p.H_design)     /* the dense fan: 0 < h < c0 t0 */
        return 1;
    last = p.H_design - ew_sv_mesh_face(&p, p.N - 1);
    return (p.c0 * c->t0 - p.H_design) / last <= (double)EW_SOLVER_MAX_CELLS;
}

/* The first face H(t_last) (1/N)^q of the mesh must be a normal number:
   for a tiny t_last (1e-314) the faces underflow to 0 and cells of zero
   mass would be returned as a successful run. */
static int
mesh_resolved_impl(const ew_solver_config *c, double t_last)
{
    ew_sv_params p;
    ew_sv_params_init(&p, c, t_last);
    return ew_sv_mesh_face(&p, 1) >= DBL_MIN;
}

/* A finite layer must fit in EW_SOLVER_MAX_CELLS cells
   (ew_sv_mesh_layer_cells returns more for one that does not). */
static int
layer_fits_impl(const ew_solver_config *c, double t_last)
{
    ew_sv_params p;
    ew_sv_params_init(&p, c, t_last);
    return p.NL <= EW_SOLVER_MAX_CELLS;
}

/* The dense gas (solver/eos.c): phi0 in [0, EW_SOLID_FRACTION_MAX); for
   phi0 > 0 a restitution in (0, 1] and a known g_0.  In gravity
   (solver/gravity.c) of the hydrostatic starts only the isothermal one,
   whose floor pressure gamma g L must be below that of close packing at
   T = 1. */
static void
validate_dense_impl(const ew_solver_config *c, const char **field)
{
    if (!(c->solid_fraction >= 0.0
          && c->solid_fraction < EW_SOLID_FRACTION_MAX))
        *field = "solid_fraction";
    else if (c->solid_fraction == 0.0)
        return;
    else if (!(c->restitution > 0.0 && c->restitution <= 1.0))
        *field = "restitution";
    else if ((unsigned)c->g0_form >= EW_G0_COUNT)
        *field = "g0_form";
    else if (c->initial == EW_INITIAL_ISENTROPIC)
        *field = "initial";
    else if (c->initial == EW_INITIAL_HYDROSTATIC) {
        const ew_dense_gas gas = {c->restitution, c->gamma, c->g0_form};
        if (!(c->gamma * c->gravity * c->layer
              < ew_dense_isothermal_limit(&gas, c->solid_fraction)))
            *field = "gravity";
    }
}

/* Physics (comparisons are false for NaN). */
static ew_status
validate_physics_impl(const ew_solver_config *c, const char **field)
{
    if (!ew_gamma_ok(c->gamma))
        *field = "gamma";
    else if (!(c->delta >= 0.0 && c->delta < HUGE_VAL))
        *field = "delta";
    else if (!(c->layer >= 0.0 && c->layer <= EW_SOLVER_MAX_LAYER))
        *field = "layer";
    else if ((unsigned)c->bottom >= EW_BOTTOM_COUNT)
        *field = "bottom";
    else if ((*field = ew_sv_gravity_check(c)) == NULL)
        validate_dense_impl(c, field);
    if (*field == NULL)
        *field = ew_sv_relax_check(c);     /* solver/relax.c */
    if (*field == NULL)
        *field = ew_sv_viscous_check(c);   /* solver/viscous.c */
    /* the imposed top face: the dilute half space from t = 0 */
    if (*field == NULL && c->top != NULL
        && (c->layer != 0.0 || c->gravity != 0.0 || c->solid_fraction != 0.0
            || c->t0 != 0.0))
        *field = "top";
    return (*field == NULL) ? EW_SUCCESS : EW_EDOM;
}

/* Output times: finite, >= t0 >= 0, strictly increasing, last > 0. */
static ew_status
validate_times_impl(const ew_solver_config *c, const double *t, size_t nt,
                    const char **field)
{
    size_t k;

    if (!(c->t0 >= 0.0 && c->t0 < HUGE_VAL)) {
        *field = "t0";
        return EW_EDOM;
    }
    for (k = 0; k < nt; k++)
        if (!(t[k] >= c->t0 && t[k] < HUGE_VAL) || (k > 0 && !(t[k] > t[k - 1])))
            break;
    if (k < nt || !(t[nt - 1] > 0.0))
        *field = "t";
    return (*field == NULL) ? EW_SUCCESS : EW_EDOM;
}

ew_status
ew_solver_check(const ew_solver_config *c, const double *t, size_t nt,
                const char **field)
{
    const char *dummy;
    ew_solver_config h;
    double ts, tl;
    ew_status st;

    if (field == NULL)
        field = &dummy;
    *field = NULL;
    if (c == NULL || t == NULL || nt == 0) {
        *field = (c == NULL) ? "config" : "t";
        return EW_EINVAL;
    }
    st = validate_physics_impl(c, field);
    if (st == EW_SUCCESS)
        st = validate_numerics_impl(c, field);
    if (st == EW_SUCCESS)
        st = validate_times_impl(c, t, nt, field);
    if (st != EW_SUCCESS)
        return st;
    /* The mesh: a layer within the cell limit (first: the other two build
       its parameters), the classical fan of t0, the first face normal. */
    ew_sv_relax_config(c, &h, &ts);        /* the hydro's units (relax.c) */
    tl = (ts == 1.0) ? t[nt - 1] : ts * t[nt - 1];
    if (!layer_fits_impl(&h, tl))
        *field = "layer";
    else if (!fan_fits_impl(&h, tl))
        *field = "t0";
    else if (!mesh_resolved_impl(&h, tl))
        *field = "t";
    return (*field == NULL) ? EW_SUCCESS : EW_EDOM;
}

ew_status
ew_solver_validate(const ew_solver_config *c, const double *t, size_t nt)
{
    return ew_solver_check(c, t, nt, NULL);
}

/* ------------------------------------------------------------------------ */
/* Storage                                                                  */
/* ------------------------------------------------------------------------ */

void
ew_sv_state_arrays(ew_sv_state *s, double **a[EW_SOLVER_WORKSPACE_ARRAYS])
{
    double **list[] = {
        &s->hf, &s->h, &s->dh, &s->idh, &s->gL, &s->gR, &s->wL, &s->wR,
        &s->bL, &s->bR, &s->V, &s->u, &s->e, &s->Vn, &s->un, &s->en,
        &s->rho, &s->P, &s->C, &s->Pf, &s->fix,
        &s->rL, &s->uL, &s->PL, &s->cL, &s->rR, &s->uR, &s->PR, &s->cR,
        &s->us, &s->ps, &s->pu, &s->work};
    /* the public count must be the length of this list */
    typedef char count_check[sizeof list / sizeof list[0]
                             == EW_SOLVER_WORKSPACE_ARRAYS ? 1 : -1];
    (void)sizeof(count_check);
    memcpy(a, list, sizeof list);
}

/* Cells allocated at first: N plus the buffer plus an eighth (at least
   64) for the spread of the disturbance beyond H(t_last). */
static size_t
initial_cap_impl(const ew_solver_config *c)
{
    size_t extra = c->cells / 8;
    if (extra < 64)
        extra = 64;
    return c->cells + c->buffer + extra;
}

/* Whether a run keeps the rates of its last transport step: the locked
   gas with Navier-Stokes transport off the plate, whose transport step is
   the one pass of (V14) (viscous.c). */
static int
one_pass_impl(int ns, int relax, int bottom)
{
    return ns && !relax && bottom != EW_BOTTOM_PLATE;
}

/* The arrays a run of c allocates beside the EW_SOLVER_WORKSPACE_ARRAYS:
   the relaxing rotation's four (ew_sv_relax_reserve) and the two rates of
   the one-pass transport step (ew_sv_viscous_reserve). */
static size_t
extra_arrays_impl(const ew_solver_config *c)
{
    int relax = c->rotation == EW_ROTATION_RELAXING;
    int ns = c->transport.model == EW_SOLVER_NAVIER_STOKES;

    return (relax ? 4u : 0u) + (one_pass_impl(ns, relax, (int)c->bottom) ? 2u : 0u);
}

double
ew_solver_workspace_bytes(const ew_solver_config *c, size_t *cells)
{
    size_t cap;
    if (c == NULL)
        return 0.0;
    cap = initial_cap_impl(c);
    if (cells != NULL)
        *cells = cap;
    return (double)(EW_SOLVER_WORKSPACE_ARRAYS + extra_arrays_impl(c))
           * ((double)cap + 4.0) * sizeof(double);
}

/* (Re)allocate every array for cap cells, keeping the contents. */
static ew_status
reserve_impl(ew_sv_state *s, size_t cap)
{
    double **a[EW_SOLVER_WORKSPACE_ARRAYS];
    size_t k, len = cap + 4;

    if (len > ((size_t)-1) / sizeof(double))
        return EW_ENOMEM;
    ew_sv_state_arrays(s, a);
    for (k = 0; k < EW_SOLVER_WORKSPACE_ARRAYS; k++) {
        double *p = realloc(*a[k], len * sizeof(double));
        if (p == NULL)
            return EW_ENOMEM;
        *a[k] = p;
    }
    if (s->rot_on && ew_sv_relax_reserve(s, len) != EW_SUCCESS)
        return EW_ENOMEM;
    if (s->ns_hist_on && ew_sv_viscous_reserve(s, len) != EW_SUCCESS)
        return EW_ENOMEM;
    s->cap = cap;
    return EW_SUCCESS;
}

static void
release_impl(ew_sv_state *s)
{
    double **a[EW_SOLVER_WORKSPACE_ARRAYS];
    size_t k;

    ew_sv_state_arrays(s, a);
    for (k = 0; k < EW_SOLVER_WORKSPACE_ARRAYS; k++) {
        free(*a[k]);
        *a[k] = NULL;
    }
    ew_sv_relax_release(s);
    ew_sv_viscous_release(s);
}

/* ------------------------------------------------------------------------ */
/* Mesh extent and active region                                            */
/* ------------------------------------------------------------------------ */

/* Make room for n_new active cells (doubling, rare) and fill them with
   the undisturbed state at t.  A finite layer has at most NL. */
static ew_status
grow_impl(ew_solver_workspace *w, size_t n_new, double t)
{
    ew_sv_state *s = &w->st;

    if (w->par.NL != 0 && n_new > w->par.NL)
        n_new = w->par.NL;
    if (n_new <= s->n)
        return EW_SUCCESS;

    if (n_new > s->cap) {
        size_t old = s->cap, cap = 2 * s->cap;
        ew_status st;
        if (cap < n_new)
            cap = n_new;
        st = reserve_impl(s, cap);
        if (st != EW_SUCCESS)
            return st;
        ew_sv_mesh_fill(s, &w->par, old, cap);
    }
    ew_sv_init_undisturbed(s, &w->par, s->n, n_new, t);
    s->n = n_new;
    return EW_SUCCESS;
}

ew_status
ew_sv_active_init(ew_solver_workspace *w)
{
    const ew_sv_params *p = &w->par;
    const double t0 = w->cfg.t0;
    ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;
    ew_status st;

    memset(r, 0, sizeof *r);
    r->t = t0;
    s->n = 0;
    s->edge = 0;
    if (t0 == 0.0) {
        /* a vacuum bottom starts a second rarefaction at h = L at once */
        /* (and gravity disturbs all of it at once, solver/gravity.c) */
        st = grow_impl(w, (p->NL != 0 && (p->bottom == EW_BOTTOM_VACUUM
                                          || p->grav_on))
                              ? p->NL : p->buffer, 0.0);
    } else {
        size_t fan = 0;
        while (ew_sv_mesh_face(p, fan) < p->c0 * t0)   /* c0 = 1 dilute */
            fan++;
        st = grow_impl(w, fan + p->buffer, t0);
        if (st == EW_SUCCESS)
            ew_sv_init_classical(s, p, s->n, t0);
        r->head = p->c0 * t0;
        r->front = -p->U * t0;      /* U = esc for the dilute gas */
    }
    if (st != EW_SUCCESS)
        return st;
    ew_sv_gravity_start(w);
    ew_sv_relax_start(w);
    r->kink_offset = r->head - ew_sv_head(p, r->t);
    r->sync_face = 1;
    while (s->hf[r->sync_face] <= r->head)
        r->sync_face++;
    return EW_SUCCESS;
}

ew_status
ew_sv_active_track(ew_solver_workspace *w)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    size_t j = ew_sv_boundary_last_disturbed(s, p, p->buffer, w->run.t);

    if (j != (size_t)-1) {
        ew_status st = grow_impl(w, j + 1 + p->buffer, w->run.t);
        if (st != EW_SUCCESS)
            return st;
    }
    if (s->n > w->info.cells_max)
        w->info.cells_max = s->n;
    return EW_SUCCESS;
}

/* ------------------------------------------------------------------------ */
/* The workspace                                                            */
/* ------------------------------------------------------------------------ */

void
ew_sv_params_init(ew_sv_params *p, const ew_solver_config *c, double t_last)
{
    p->gamma = c->gamma;
    p->gm1 = c->gamma - 1.0;
    p->igamma = 1.0 / c->gamma;
    p->ggm1 = c->gamma * p->gm1;
    p->esc = 2.0 / p->gm1;
    p->z = p->gm1 / (2.0 * c->gamma);
    p->iz = 1.0 / p->z;
    p->delta = c->delta;
    ew_sv_eos_params(p, c);
    p->order = c->order;
    p->eta = c->dual_energy;
    p->mesh = c->mesh;
    p->grading = c->grading;
    p->H_design = p->c0 * ew_sv_design_head(p->dd, t_last);
    p->N = c->cells;
    p->buffer = c->buffer;
    p->L = c->layer;
    p->bottom = c->bottom;
    p->NL = ew_sv_mesh_layer_cells(p);
    p->t_bottom = (p->NL != 0) ? ew_sv_head_time_of(p, p->L) : HUGE_VAL;
    ew_sv_gravity_params(p, c);
    ew_sv_viscous_params(p, c);
}

static ew_solver_workspace *
alloc_fail_impl(ew_solver_workspace *w, ew_status st, ew_status *status)
{
    ew_solver_free(w);
    *status = st;
    return NULL;
}

ew_solver_workspace *
ew_solver_alloc(const ew_solver_config *c, const double *t, size_t nt,
                ew_status *status)
{
    ew_solver_workspace *w;
    ew_solver_config h;
    ew_status st, dummy;
    double ts;
    size_t k;

    if (status == NULL)
        status = &dummy;
    st = ew_solver_validate(c, t, nt);
    if (st != EW_SUCCESS)
        return alloc_fail_impl(NULL, st, status);
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return alloc_fail_impl(NULL, EW_ENOMEM, status);
    /* the relaxing rotation runs in the hydro's units (solver/relax.c):
       its config and times, and the caller's times after them */
    ew_sv_relax_config(c, &h, &ts);
    w->cfg = h;
    /* (the caller's times are kept whenever the rotation relaxes, also
       where its closure's gamma is 5/3 and ts is exactly 1) */
    w->t_out = malloc((ew_sv_relax_on(c) ? 2 : 1) * nt * sizeof *w->t_out);
    if (w->t_out == NULL)
        return alloc_fail_impl(w, EW_ENOMEM, status);
    memcpy(w->t_out, t, nt * sizeof *t);
    if (ew_sv_relax_on(c)) {
        memcpy(w->t_out + nt, t, nt * sizeof *t);
        for (k = 0; k < nt; k++)
            w->t_out[k] = ts * t[k];
    }
    w->n_out = nt;
    ew_sv_params_init(&w->par, &h, w->t_out[nt - 1]);
    st = ew_sv_relax_params(&w->par, c);
    if (st == EW_SUCCESS)
        st = ew_sv_eos_init(&w->par, &w->fan);
    w->st.rot_on = w->par.relax;
    w->st.ns_hist_on = one_pass_impl(w->par.ns, w->par.relax, (int)w->par.bottom);
    w->st.top = c->top != NULL;        /* the imposed top face (driver.c) */
    if (st != EW_SUCCESS)
        return alloc_fail_impl(w, st, status);
    w->reconstruct = w->par.dense
        ? ew_sv_reconstruct_select_dense(c->order, c->limiter)
        : ew_sv_reconstruct_select(c->order, c->limiter);
    w->riemann = w->par.dense ? ew_sv_eos_riemann_select(c->riemann)
                              : ew_sv_riemann_select(c->riemann);
    w->info.dt_min = HUGE_VAL;
    w->failed = EW_SUCCESS;

    st = reserve_impl(&w->st, initial_cap_impl(c) > w->par.NL
                                  ? initial_cap_impl(c) : w->par.NL + 1);
    if (st != EW_SUCCESS)
        return alloc_fail_impl(w, st, status);
    ew_sv_mesh_fill(&w->st, &w->par, 0, w->st.cap);
    st = ew_sv_active_init(w);
    if (st != EW_SUCCESS)
        return alloc_fail_impl(w, st, status);
    *status = EW_SUCCESS;
    return w;
}

void
ew_solver_free(ew_solver_workspace *w)
{
    if (w == NULL)
        return;
    release_impl(&w->st);
    free(w->t_out);
    free(w);
}

void
ew_sv_fail(ew_solver_workspace *w, const char *what, size_t cell, double t)
{
    const ew_sv_state *s = &w->st;
    ew_solver_info *info = &w->info;
    info->fail_what = what;
    info->fail_cell = cell;
    info->fail_h = s->h[cell];
    info->fail_t = t;
    info->fail_rho = s->rho[cell];
    info->fail_u = s->u[cell];
    info->fail_P = s->P[cell];
}

double
ew_sv_now(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
