/*
 * solver.c -- the finite-volume solver of (8): configuration, workspace,
 * time integrator and outputs.  The parts it drives are listed in
 * solver_internal.h; the scheme is summarised in expwave.h.
 *
 * One step, from t to t1 = t + dt (Strang splitting, Strang 1968):
 *   Step 1. dt from the CFL limit cfl * min dh/C on the active cells,
 *           clipped so that the step lands exactly on the next output time
 *           (a remainder between dt and 2 dt is split into two halves).
 *   Step 2. Exact sink over dt/2 (solver_source.c).
 *   Step 3. Hydro over dt: flux pressures, ghost, reconstruction, Riemann
 *           problems, vacuum and undisturbed boundary fluxes, conservative
 *           update with the dual-energy switch (solver_update.c), the
 *           isentropic vacuum cell, and the first-order repair of cells
 *           still non-physical.  The head and the vacuum front are
 *           advanced here.
 *   Step 4. Exact sink over dt/2.
 *   Step 5. Grow the active region so that `buffer` undisturbed cells stay
 *           ahead of the last disturbed one (solver_boundary.c).
 *   Step 6. Every `monitor_work` cell updates, ask the monitor.
 * Order 1 uses the same splitting; the first-order error of the donor-cell
 * reconstruction dominates it.
 *
 * Energy bookkeeping (verification.md, item 4).  The disturbed region is
 * 0 < h < H(t) of (12) (shifted by the kink offset for a start from (13)).
 * With e_inf(t) = tau^-2 / (gamma (gamma-1)) the internal energy of the
 * undisturbed gas, and `head` in these sums the exact H at the middle of
 * each sink substep,
 *   internal   = sum (e_i - e_inf) dh_i + head e_inf,
 *   dissipated = sum over sink substeps of
 *                [sum_i loss_i - loss_inf h_R + head loss_inf],
 *   swept      = head e_inf + sum over sink substeps of head loss_inf
 *              = integral of e_inf d(head)  (by parts),
 * where loss_inf = e_inf(before) - e_inf(after) per unit mass and h_R is the
 * mass of the active region: the gas between the head and h_R is counted
 * as undisturbed.  kinetic + internal + dissipated - swept then equals
 * sum (E_i - e_inf) dh_i plus the substep sums of (loss_i - loss_inf) dh_i,
 * which the scheme keeps at zero up to round-off and the work of the
 * right face (zero while the cells next to it are undisturbed): `residual`
 * measures the discrete conservation of energy (together with the energy
 * removed by the isentropic vacuum cell, `vacuum_fix`, and by the
 * dual-energy switch of solver_update.c, `entropy_fix`: residual -
 * vacuum_fix - entropy_fix is round-off).  `swept` differs
 * from the exact (1 - tau^-2)/(2 delta gamma (gamma-1)) by the midpoint
 * quadrature of the substep sums only.  The reported `head` is the
 * numerical one: the right face of the last cell whose speed exceeds 1e-6
 * of the largest.
 *
 * Time step.  dt = cfl * max over cells of the step with C_mid dt <= dh.
 * With cfl = 1 (the default) the step is moreover clipped at the time when
 * the exact head (12) reaches its next face, so the head crosses exactly
 * one cell per step.  The head is a weak discontinuity (u_h jumps), and a
 * second-order scheme that captures it smears it by its fourth-order
 * dissipation: measured L1 orders are then about 1.5 near the head at
 * cfl = 0.45 and fall with cfl.  At local Courant number 1 the upwind
 * update of the undisturbed side is exact and the head stays on the mesh
 * faces; the measured L1 order returns to 1.8-1.95 (README).  Behind the head
 * the Lagrangian sound speed is below the undisturbed one (the gas only
 * expands and cools) and cells grow with h, so the head cells bind the CFL
 * condition and the step stays stable.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solver_internal.h"

struct ew_solver_workspace {
    ew_solver_config cfg;
    ew_sv_params par;
    ew_sv_state st;
    double *t_out;
    size_t n_out;
    ew_sv_reconstruct_fn reconstruct;
    ew_sv_riemann_fn riemann;
    int used;
};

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
    c->grading = 2.5;
    c->cfl = 1.0;
    c->limiter = EW_LIMITER_MC;
    c->riemann = EW_RIEMANN_ACOUSTIC;
    c->dual_energy = 1e-2;
    c->t0 = 0.0;
    c->buffer = 8;
    c->max_steps = 0;
    c->monitor = NULL;
    c->monitor_ctx = NULL;
    c->monitor_work = 65536;
    c->output = NULL;
    c->output_ctx = NULL;
}

ew_status
ew_solver_validate(const ew_solver_config *c, const double *t, size_t nt)
{
    size_t k;

    if (c == NULL || t == NULL || nt == 0)
        return EW_EINVAL;
    /* Physics: comparisons are false for NaN. */
    if (!(c->gamma > 1.0 && c->gamma <= 5.0 / 3.0))
        return EW_EDOM;
    if (!(c->delta >= 0.0 && c->delta < HUGE_VAL))
        return EW_EDOM;
    /* Numerics. */
    if (c->cells < 1 || c->cells > EW_SOLVER_MAX_CELLS)
        return EW_EINVAL;
    if (c->order != 1 && c->order != 2)
        return EW_EINVAL;
    if (c->mesh != EW_MESH_UNIFORM && c->mesh != EW_MESH_GRADED)
        return EW_EINVAL;
    if (!(c->grading >= 1.0 && c->grading <= 8.0))
        return EW_EINVAL;
    if (!(c->cfl > 0.0 && c->cfl <= 1.0))
        return EW_EINVAL;
    if (c->limiter != EW_LIMITER_MC && c->limiter != EW_LIMITER_MINMOD
        && c->limiter != EW_LIMITER_VANLEER)
        return EW_EINVAL;
    if (c->riemann != EW_RIEMANN_ACOUSTIC
        && c->riemann != EW_RIEMANN_TWO_RAREFACTION)
        return EW_EINVAL;
    if (!(c->dual_energy >= 0.0 && c->dual_energy <= 1.0))
        return EW_EINVAL;
    if (c->buffer < 3 || c->buffer > 4096 || c->monitor_work == 0)
        return EW_EINVAL;
    /* Output times: finite, >= t0 >= 0, strictly increasing, last > 0. */
    if (!(c->t0 >= 0.0 && c->t0 < HUGE_VAL))
        return EW_EDOM;
    for (k = 0; k < nt; k++) {
        if (!(t[k] >= c->t0 && t[k] < HUGE_VAL))
            return EW_EDOM;
        if (k > 0 && !(t[k] > t[k - 1]))
            return EW_EDOM;
    }
    if (!(t[nt - 1] > 0.0))
        return EW_EDOM;
    return EW_SUCCESS;
}

static double
head_exact_impl(double delta, double t)
{
    /* H(t) = ln(1 + delta t)/delta (12); t at delta = 0, no 0/0.  For
       x = delta t < 1e-4 the series t (1 - x/2 + x^2/3 - x^3/4) (relative
       error below 2e-17): log1p(x)/delta loses every digit when delta is
       subnormal (delta t is then rounded to a multiple of 2^-1074). */
    const double x = delta * t;
    if (!(delta > 0.0))
        return t;
    if (x < 1e-4)
        return t * (1.0 - x * (0.5 - x * (1.0 / 3.0 - 0.25 * x)));
    return log1p(x) / delta;
}

/* The inverse of (12): the time at which the head reaches h (the series
   h (1 + y/2 + y^2/6 + y^3/24) for y = delta h < 1e-4, as above). */
static double
head_time_impl(double delta, double h)
{
    const double y = delta * h;
    if (!(delta > 0.0))
        return h;
    if (y < 1e-4)
        return h * (1.0 + y * (0.5 + y * (1.0 / 6.0 + y / 24.0)));
    return expm1(y) / delta;
}

enum { EW_SV_NARRAYS = 33 };

static void
arrays_impl(ew_sv_state *s, double **a[EW_SV_NARRAYS])
{
    double **list[EW_SV_NARRAYS] = {
        &s->hf, &s->h, &s->dh, &s->idh, &s->gL, &s->gR, &s->wL, &s->wR,
        &s->bL, &s->bR, &s->V, &s->u, &s->e, &s->Vn, &s->un, &s->en, &s->rho, &s->P, &s->C, &s->Pf, &s->fix,
        &s->rL, &s->uL, &s->pL, &s->cL, &s->rR, &s->uR, &s->pR, &s->cR,
        &s->us, &s->ps, &s->pu, &s->work};
    memcpy(a, list, sizeof list);
}

static size_t
initial_cap_impl(const ew_solver_config *c)
{
    size_t extra = c->cells / 8;
    if (extra < 64)
        extra = 64;
    return c->cells + c->buffer + extra;
}

double
ew_solver_workspace_bytes(const ew_solver_config *c, double t_last)
{
    (void)t_last;
    if (c == NULL)
        return 0.0;
    return (double)EW_SV_NARRAYS * ((double)initial_cap_impl(c) + 4.0)
           * sizeof(double);
}

/* (Re)allocate every array for cap cells, keeping the contents. */
static ew_status
reserve_impl(ew_sv_state *s, size_t cap)
{
    double **a[EW_SV_NARRAYS];
    size_t k, len = cap + 4;

    if (len > ((size_t)-1) / sizeof(double))
        return EW_ENOMEM;
    arrays_impl(s, a);
    for (k = 0; k < EW_SV_NARRAYS; k++) {
        double *p = realloc(*a[k], len * sizeof(double));
        if (p == NULL)
            return EW_ENOMEM;
        *a[k] = p;
    }
    s->cap = cap;
    return EW_SUCCESS;
}

static void
release_impl(ew_sv_state *s)
{
    double **a[EW_SV_NARRAYS];
    size_t k;

    arrays_impl(s, a);
    for (k = 0; k < EW_SV_NARRAYS; k++) {
        free(*a[k]);
        *a[k] = NULL;
    }
}

ew_solver_workspace *
ew_solver_alloc(const ew_solver_config *c, const double *t, size_t nt,
                ew_status *status)
{
    ew_solver_workspace *w;
    ew_status st;
    ew_status dummy;

    if (status == NULL)
        status = &dummy;
    st = ew_solver_validate(c, t, nt);
    if (st != EW_SUCCESS) {
        *status = st;
        return NULL;
    }
    w = calloc(1, sizeof *w);
    if (w == NULL) {
        *status = EW_ENOMEM;
        return NULL;
    }
    w->cfg = *c;
    w->t_out = malloc(nt * sizeof *w->t_out);
    if (w->t_out == NULL) {
        free(w);
        *status = EW_ENOMEM;
        return NULL;
    }
    memcpy(w->t_out, t, nt * sizeof *t);
    w->n_out = nt;

    {
        ew_sv_params *p = &w->par;
        p->gamma = c->gamma;
        p->gm1 = c->gamma - 1.0;
        p->igamma = 1.0 / c->gamma;
        p->ggm1 = c->gamma * p->gm1;
        p->esc = 2.0 / p->gm1;
        p->z = p->gm1 / (2.0 * c->gamma);
        p->iz = 1.0 / p->z;
        p->delta = c->delta;
        p->order = c->order;
        p->eta = c->dual_energy;
        p->mesh = c->mesh;
        p->grading = c->grading;
        p->H_design = head_exact_impl(c->delta, t[nt - 1]);
        p->N = c->cells;
        p->buffer = c->buffer;
    }
    w->reconstruct = ew_sv_reconstruct_select(c->order, c->limiter);
    w->riemann = ew_sv_riemann_select(c->riemann);

    st = reserve_impl(&w->st, initial_cap_impl(c));
    if (st != EW_SUCCESS) {
        ew_solver_free(w);
        *status = st;
        return NULL;
    }
    ew_sv_mesh_fill(&w->st, &w->par, 0, w->st.cap);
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

/* ------------------------------------------------------------------------ */
/* The run                                                                  */
/* ------------------------------------------------------------------------ */

typedef struct {
    double t;
    double head;           /* exact head (12) at the last sink substep     */
    double front;          /* X(0, t)                                      */
    double dissipated;     /* see the comment at the top                     */
    double swept_sum;      /* sum of head loss_inf                           */
    double vacuum_fix;     /* energy removed by the isentropic cell 0        */
    double entropy_fix;    /* energy removed by the dual-energy switch       */
    size_t sync_face;      /* next face the exact head reaches (cfl = 1) */
    double kink_offset;    /* initial kink position minus H(t_start)     */
    size_t steps, cell_updates, work;
} run_state;

static double
now_impl(void)
{
    struct timespec ts;
    if (timespec_get(&ts, TIME_UTC) != TIME_UTC)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Make room for n_new active cells (doubling, rare) and fill them with
   the undisturbed state at t. */
static ew_status
grow_impl(ew_solver_workspace *w, size_t n_new, double t)
{
    ew_sv_state *s = &w->st;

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

/* Sink over tau with the bookkeeping of the comment at the top. */
static void
sink_impl(ew_solver_workspace *w, run_state *r, double t_from, double tau)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    double L, hR, loss_inf;

    if (p->delta == 0.0)
        return;
    L = ew_sv_sink(s, p, tau);
    hR = s->hf[s->n];
    r->head = head_exact_impl(p->delta, t_from + 0.5 * tau) + r->kink_offset;
    loss_inf = (ew_sv_Pinf(p->delta, t_from)
                - ew_sv_Pinf(p->delta, t_from + tau)) / p->ggm1;
    r->dissipated += L - loss_inf * hR + r->head * loss_inf;
    r->swept_sum += r->head * loss_inf;
}

static ew_status
output_impl(ew_solver_workspace *w, run_state *r, size_t k)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    const size_t n = s->n;
    const double einf = ew_sv_Pinf(p->delta, r->t) / p->ggm1;
    const double H = head_exact_impl(p->delta, r->t) + r->kink_offset;
    double K = 0.0, M = 0.0, I = 0.0, Xf = r->front, umax = 0.0;
    ew_solver_frame f;
    size_t i;

    for (i = 0; i < n; i++) {
        const double dh = s->dh[i], u = s->u[i], Vdh = s->V[i] * dh;
        K += 0.5 * u * u * dh;
        M += fabs(u) * dh;
        umax = fmax(umax, fabs(u));
        I += (s->e[i] - einf) * dh;
        s->work[i] = Xf + 0.5 * Vdh;
        Xf += Vdh;
    }
    f.index = k;
    f.t = r->t;
    f.n = n;
    f.h = s->h;
    f.dh = s->dh;
    f.rho = s->rho;
    f.u = s->u;
    f.P = s->P;
    f.X = s->work;
    f.kinetic = K;
    f.momentum = M;
    f.internal = I + H * einf;
    f.dissipated = r->dissipated;
    f.swept = H * einf + r->swept_sum;
    f.residual = f.swept - (f.kinetic + f.internal + f.dissipated);
    f.vacuum_fix = r->vacuum_fix;
    f.entropy_fix = r->entropy_fix;
    /* numerical head: right face of the last cell that moves faster than
       1e-8 of the undisturbed sound speed a_inf = 1/tau */
    for (i = n; i-- > 0;)
        if (fabs(s->u[i]) * (1.0 + p->delta * r->t) > 1e-8)
            break;
    f.head = (umax > 0.0 && i != (size_t)-1) ? s->hf[i + 1] : 0.0;
    f.front = r->front;
    f.steps = r->steps;
    f.cell_updates = r->cell_updates;
    if (w->cfg.output != NULL && w->cfg.output(&f, w->cfg.output_ctx) != 0)
        return EW_EINTR;
    return EW_SUCCESS;
}

static void
fail_impl(ew_solver_workspace *w, ew_solver_info *info, const char *what,
          size_t cell, double t)
{
    const ew_sv_state *s = &w->st;
    info->fail_what = what;
    info->fail_cell = cell;
    info->fail_h = s->h[cell];
    info->fail_t = t;
    info->fail_rho = s->rho[cell];
    info->fail_u = s->u[cell];
    info->fail_P = s->P[cell];
}

ew_status
ew_solver_run(ew_solver_workspace *w, ew_solver_info *info)
{
    ew_solver_info dummy;
    ew_sv_state *s;
    const ew_sv_params *p;
    const ew_solver_config *c;
    run_state r;
    double t_wall0;
    ew_status st = EW_SUCCESS;
    size_t k, bad;

    if (info == NULL)
        info = &dummy;
    memset(info, 0, sizeof *info);
    info->dt_min = HUGE_VAL;
    if (w == NULL || w->used)
        return EW_EINVAL;
    w->used = 1;
    s = &w->st;
    p = &w->par;
    c = &w->cfg;
    t_wall0 = now_impl();
    memset(&r, 0, sizeof r);

    /* Step 0. The initial state. */
    r.t = c->t0;
    if (c->t0 == 0.0) {
        s->n = 0;
        st = grow_impl(w, p->buffer, 0.0);
    } else {
        size_t fan = 0;
        while (ew_sv_mesh_face(p, fan) < c->t0)
            fan++;
        s->n = 0;
        st = grow_impl(w, fan + p->buffer, c->t0);
        if (st == EW_SUCCESS)
            ew_sv_init_classical(s, p, s->n, c->t0);
        r.head = c->t0;
        r.front = -p->esc * c->t0;
    }
    if (st != EW_SUCCESS)
        goto done;
    r.kink_offset = r.head - head_exact_impl(p->delta, r.t);
    r.sync_face = 1;
    while (s->hf[r.sync_face] <= r.head)
        r.sync_face++;

    for (k = 0; k < w->n_out; k++) {
        const double t_k = w->t_out[k];

        while (r.t < t_k) {
            double dt, t1, Pinf, t_sync = 0.0;
            int update_bad;
            int last = 0, synced;

            /* Step 1. Time step.  With cfl = 1 the step is also clipped
               at the time the exact head (12) reaches its next face, so
               that the head crosses one cell per step: see the comment at
               the top. */
            dt = c->cfl * ew_sv_cfl_dt(s, p);
            synced = 0;
            if (c->cfl == 1.0) {
                double tf = head_time_impl(p->delta,
                                           s->hf[r.sync_face] - r.kink_offset);
                while (tf <= r.t) {        /* reached by an unsynced step */
                    r.sync_face++;
                    tf = head_time_impl(p->delta,
                                        s->hf[r.sync_face] - r.kink_offset);
                }
                if (tf - r.t <= dt) {
                    dt = tf - r.t;
                    t_sync = tf;
                    synced = 1;
                }
            }
            if (!(dt > 0.0)) {
                fail_impl(w, info, "time step not positive", 0, r.t);
                st = EW_ENONPHYS;
                goto done;
            }
            if (dt >= t_k - r.t) {
                dt = t_k - r.t;
                last = 1;
                synced = synced && (t_sync == t_k);
            } else if (!synced && dt > 0.5 * (t_k - r.t)) {
                dt = 0.5 * (t_k - r.t);
            }
            t1 = last ? t_k : (synced ? t_sync : r.t + dt);
            dt = t1 - r.t;          /* the step actually taken */
            if (dt < info->dt_min)
                info->dt_min = dt;
            if (dt > info->dt_max)
                info->dt_max = dt;

            /* Step 2. Sink, first half (and whether the fan covers cell 0,
               for the vacuum edge of reconstruct.c; the margin makes the
               step that lands the head on face 1 count in every scaling
               of delta). */
            s->edge = head_exact_impl(p->delta, r.t) + r.kink_offset
                      >= s->hf[1] * (1.0 - 1e-9);
            sink_impl(w, &r, r.t, 0.5 * dt);

            /* Step 3. Hydro. */
            Pinf = ew_sv_Pinf_mean(p->delta, r.t, t1);
            ew_sv_flux_pressure(s, p, dt);
            ew_sv_boundary_ghost(s, p, Pinf);
            w->reconstruct(s, p, dt);
            {
                size_t nf = w->riemann(s, p, 1, s->n, &bad);
                if (nf == (size_t)-1) {
                    fail_impl(w, info, "non-finite face state", bad, r.t);
                    st = EW_ENONPHYS;
                    goto done;
                }
                info->fallbacks += nf;
            }
            ew_sv_boundary_fluxes(s, p, Pinf);
            r.front += dt * s->us[0];
            {
                double K0 = ew_sv_boundary_vacuum_entropy(s, p);
                int badu = ew_sv_update(s, p, dt);
                r.vacuum_fix += ew_sv_boundary_vacuum_cell(s, p, K0);
                if (badu && s->n > 0 && !(s->en[0] > 0.0))
                    badu = 1;
                update_bad = badu;
            }
            if (update_bad) {
                size_t faces = 0;
                bad = ew_sv_update_repair(s, p, w->riemann, dt, Pinf, 4,
                                          &faces);
                info->repairs += faces;
                if (bad != (size_t)-1) {
                    ew_sv_update_commit(s);
                    fail_impl(w, info, "non-physical state (rho <= 0, P <= 0 or not finite)",
                              bad, t1);
                    st = EW_ENONPHYS;
                    goto done;
                }
            }
            {
                size_t m;
                r.entropy_fix += ew_sv_update_entropy_fix(s, &m);
                info->entropy_cells += m;
            }
            ew_sv_update_commit(s);

            /* Step 4. Sink, second half. */
            sink_impl(w, &r, r.t + 0.5 * dt, 0.5 * dt);
            r.t = t1;
            r.steps++;
            if (synced)
                r.sync_face++;
            r.cell_updates += s->n;
            r.work += s->n;

            /* Step 5. Keep `buffer` clean cells ahead of the disturbance. */
            {
                size_t j = ew_sv_boundary_last_disturbed(s, p, p->buffer, r.t);
                if (j != (size_t)-1) {
                    st = grow_impl(w, j + 1 + p->buffer, r.t);
                    if (st != EW_SUCCESS)
                        goto done;
                }
            }
            if (s->n > info->cells_max)
                info->cells_max = s->n;

            /* Step 6. Monitor. */
            if (c->max_steps != 0 && r.steps >= c->max_steps && r.t < t_k) {
                st = EW_EMAXITER;
                goto done;
            }
            if (c->monitor != NULL && r.work >= c->monitor_work) {
                r.work = 0;
                if (c->monitor(r.t, r.steps, c->monitor_ctx) != 0) {
                    st = EW_EINTR;
                    goto done;
                }
            }
        }
        r.t = t_k;
        st = output_impl(w, &r, k);
        if (st != EW_SUCCESS)
            goto done;
    }

done:
    info->vacuum_faces = s->vacuum_faces;
    info->steps = r.steps;
    info->cell_updates = r.cell_updates;
    if (s->n > info->cells_max)
        info->cells_max = s->n;
    if (info->dt_min == HUGE_VAL)
        info->dt_min = 0.0;
    info->seconds = now_impl() - t_wall0;
    return st;
}

ew_status
ew_solver_solve(const ew_solver_config *c, const double *t, size_t nt,
                ew_solver_info *info)
{
    ew_status st;
    ew_solver_workspace *w = ew_solver_alloc(c, t, nt, &st);
    if (w == NULL)
        return st;
    st = ew_solver_run(w, info);
    ew_solver_free(w);
    return st;
}
