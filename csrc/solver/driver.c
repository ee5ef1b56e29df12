/*
 * driver.c -- the time integration of the finite-volume solver of (8).
 *
 * Layers, after GSL's odeiv2 (step / control / evolve / driver) and
 * PyClaw's step (source half step, hyperbolic step, source half step):
 *   step_size_impl    the step: CFL limit, head synchronisation, clipping
 *                     to the target time ("control");
 *   hydro_step_impl   ghost, reconstruction, Riemann problems, boundary
 *                     fluxes, update, vacuum cell and the first-order
 *                     repair;
 *   strang_step_impl  [transport], sink(dt/2), hydro(dt), sink(dt/2)
 *                     (Strang 1968; the transport step of viscous.c only
 *                     with transport = navier-stokes, over the half steps
 *                     on either side of the step's start); the
 *                     first sink sweep also forms the flux pressures of the
 *                     hydro step, the second the CFL maximum of the next
 *                     step (one sweep over the cells fewer each).
 *   ew_solver_advance  steps to a time, with the step limit and the
 *                     monitor ("evolve");
 *   ew_solver_run     advance to each output time and deliver a frame
 *                     ("driver").
 * The parts the steps call are listed in solver_internal.h; the scheme is
 * summarised in expwave.h.
 *
 * Energy bookkeeping (docs/verification.md, "4. The energy budget and the
 * energy bound").  The disturbed region is 0 < h < H(t) of (12) (shifted
 * by the kink offset for a start from (13)).  With e_inf(t) = tau^-2 / (gamma (gamma-1)) the
 * internal energy of the undisturbed gas, and `head` in these sums the
 * exact H at the middle of each sink substep,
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
 * dual-energy switch of update.c, `entropy_fix`: residual - vacuum_fix -
 * entropy_fix is round-off).  `swept` differs from the exact
 * (1 - tau^-2)/(2 delta gamma (gamma-1)) by the midpoint quadrature of the
 * substep sums only.  The reported `head` is the numerical one: the right
 * face of the last cell that moves faster than 1e-8 of the undisturbed
 * sound speed a_inf = 1/tau.
 *
 * Time step.  dt = cfl * the largest step with C_mid dt <= dh in every
 * active cell (the minimum over cells of dh/C_mid).  With cfl = 1 (the
 * default) the step is moreover clipped at the time when the exact head
 * (12) reaches its next face, so the head crosses exactly one cell per
 * step.  The head is a weak discontinuity (u_h jumps), and a second-order
 * scheme that captures it smears it by its fourth-order dissipation, which
 * lowers the L1 order near the head.  At local Courant number 1 the upwind
 * update of the undisturbed side is exact and the head stays on the mesh
 * faces (measurements: docs/verification.md, "Measurement history").  Behind
 * the head the Lagrangian sound speed is below the undisturbed one (the
 * gas only expands and cools) and cells grow with h, so the head cells
 * bind the CFL condition and the step stays stable.  A step is also
 * clipped to land exactly on the target time (a remainder between dt and
 * 2 dt is split into two halves).  Order 1 uses the same splitting; the
 * first-order error of the donor-cell reconstruction dominates it.
 */
#include <math.h>
#include <string.h>

#include "solver/solver_internal.h"

/* ------------------------------------------------------------------------ */
/* One step                                                                 */
/* ------------------------------------------------------------------------ */

/* ew_sv_cfl_max over the active cells (as in ew_sv_cfl_dt): the cells the
   last sink half step covered come with it (run.cfl_m), the rest (cells
   the active region has grown by since, or all of them before the first
   step and without a sink) are swept here. */
static double
cfl_max_impl(ew_solver_workspace *w)
{
    ew_sv_run *r = &w->run;
    const ew_sv_state *s = &w->st;
    double m = 0.0, c;
    size_t i0 = 0;

    if (r->cfl_n != 0 && r->cfl_n <= s->n) {
        m = r->cfl_m;
        i0 = r->cfl_n;
    }
    r->cfl_n = 0;
    c = ew_sv_cfl_max(s, &w->par, i0, s->n);
    return c > m ? c : m;
}

/* The end t1 of the next step toward t_k (> r->t) and whether it lands on
   the face the exact head reaches next.  EW_ENONPHYS if the CFL limit is
   not positive. */
static ew_status
step_size_impl(ew_solver_workspace *w, double t_k, double *t1, int *synced)
{
    const ew_sv_params *p = &w->par;
    const ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;
    const double m = cfl_max_impl(w);
    double dt = w->cfg.cfl * (m > 0.0 ? 1.0 / m : HUGE_VAL), t_sync = 0.0;
    int last = 0, sync = 0;

    dt = ew_sv_plate_dt(w, dt);    /* a plate's period (solver/plate.c) */

    /* Once the head of a finite layer has reached its bottom no gas is at
       rest any more, and the cold expansion needs the volume limit too. */
    if (p->NL != 0 && r->t >= p->t_bottom) {
        double dv = ew_sv_volume_dt(s);
        if (dv < dt)
            dt = dv;
    }

    /* (the head of a finite layer stops at its bottom, face NL) */
    /* (and the faces end at hf[cap + 1]: a head past every allocated face
       of the half space has no face left to synchronise with) */
    if (w->cfg.cfl == 1.0 && (p->NL == 0 || r->sync_face <= p->NL)
        && r->sync_face <= s->cap + 1) {
        double tf = ew_sv_head_time_of(p, s->hf[r->sync_face] - r->kink_offset);
        while (tf <= r->t && (p->NL == 0 || r->sync_face < p->NL)
               && r->sync_face <= s->cap) {
            r->sync_face++;            /* reached by an unsynced step */
            tf = ew_sv_head_time_of(p, s->hf[r->sync_face] - r->kink_offset);
        }
        if (tf > r->t && tf - r->t <= dt) {
            dt = tf - r->t;
            t_sync = tf;
            sync = 1;
        }
    }
    if (!(dt > 0.0)) {
        ew_sv_fail(w, "time step not positive", 0, r->t);
        return EW_ENONPHYS;
    }
    if (dt >= t_k - r->t) {
        last = 1;
        sync = sync && (t_sync == t_k);
    } else if (!sync && dt > 0.5 * (t_k - r->t)) {
        dt = 0.5 * (t_k - r->t);
    }
    *t1 = last ? t_k : (sync ? t_sync : r->t + dt);
    *synced = sync;
    return EW_SUCCESS;
}

/* Sink over tau from t_from, with the bookkeeping of the comment at the
   top; with flux_dt > 0 (the first half step) also the flux pressure Pf
   of the hydro step over flux_dt, else (the second) the CFL maximum of
   the next step (run.cfl_m), in the same pass over the cells. */
static void
sink_impl(ew_solver_workspace *w, double t_from, double tau, double flux_dt)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;
    double L, hR, loss_inf;

    if (p->relax) {
        /* the exchange in place of the sink (solver/relax.c) */
        L = ew_sv_relax_sink(w, t_from, tau, flux_dt);
    } else if (p->delta == 0.0) {
        if (flux_dt > 0.0)
            ew_sv_flux_pressure(s, p, flux_dt);
        return;
    } else if (flux_dt > 0.0) {
        L = ew_sv_sink_flux_pressure(s, p, tau, flux_dt);
    } else {
        /* the second half step: the CFL maximum of the next step too */
        L = ew_sv_sink_cfl(s, p, tau, &r->cfl_m);
        r->cfl_n = s->n;
    }
    hR = s->hf[s->n];
    r->head = ew_sv_head(p, t_from + 0.5 * tau) + r->kink_offset;
    if (p->NL != 0 && r->head > p->L)
        r->head = p->L;          /* all of a finite layer is disturbed */
    loss_inf = (ew_undisturbed_pressure(t_from, p->dd)
                - ew_undisturbed_pressure(t_from + tau, p->dd)) / p->ggm1;
    r->dissipated += L - loss_inf * hR + r->head * loss_inf;
    r->swept_sum += r->head * loss_inf;
}

/* Cells that the update left non-physical: repair at first order, or
   fail. */
static ew_status
repair_impl(ew_solver_workspace *w, double dt, double Pinf, double t1)
{
    ew_sv_rp_count count = {0, 0, 0};
    size_t faces = 0;
    size_t bad = ew_sv_update_repair(&w->st, &w->par, w->riemann, dt, Pinf,
                                     4, &faces, &count);
    w->info.repairs += faces;
    w->info.vacuum_faces += count.vacuum;
    if (bad == (size_t)-1)
        return EW_SUCCESS;
    ew_sv_update_commit(&w->st);
    ew_sv_fail(w, "non-physical state (rho <= 0, P <= 0 or not finite)", bad,
               t1);
    return EW_ENONPHYS;
}

/* The imposed top face (ew_solver_config.top): the fluxes of face 0 over
   the step from the callback, kept in the state for boundary.c (and its
   repair, which must not change them), converted from and to the hydro
   step's units (ts = c0 of relax.c, (R2); 1 for the locked rotation); the
   relaxing rotation's share goes into e_rot of cell 0.  Nonzero if the
   callback asked to stop. */
static int
top_face_impl(ew_solver_workspace *w, double dt)
{
    ew_sv_state *s = &w->st;
    const double ts = w->par.ts, t2 = ts * ts;
    ew_solver_top_state q;
    double us = 0.0, J = 0.0, E = 0.0, Er = 0.0;
    int rc;

    q.t = w->run.t / ts;
    q.dt = dt / ts;
    q.rho = s->rR[0];
    q.u = ts * s->uR[0];
    q.P = s->PR[0];
    q.C = ts * s->cR[0];
    q.rho0 = s->rho[0];
    q.u0 = ts * s->u[0];
    q.P0 = s->P[0];
    q.T_rot0 = s->rot_on ? t2 * s->er[0] / 1.5 : 0.0;
    q.dh0 = s->dh[0];
    q.X = w->run.front;
    rc = w->cfg.top(&q, &us, &J, &E, &Er, w->cfg.top_ctx);
    if (s->rot_on) {
        s->er[0] += Er / (t2 * s->dh[0]);
        E -= Er;
    }
    s->top_us = us / ts;
    s->top_ps = J / (ts * dt);
    s->top_pu = E / (t2 * dt);
    return rc;
}

/* The hydro step over dt = t1 - t from the state after the first sink
   half step and its flux pressure Pf. */
static ew_status
hydro_step_impl(ew_solver_workspace *w, double dt, double t1)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;
    const double Pinf = p->P0 * ew_sv_Pinf_mean(p->dd, r->t, t1);
    const ew_sv_faces q = ew_sv_faces_of(s);
    ew_sv_rp_count count = {0, 0, 0};
    size_t cells;
    double K0, fix_sum;
    int update_bad;

    /* (Pf was set by the first sink half step, sink_impl) */
    ew_sv_boundary_ghost(s, p, Pinf);
    ew_sv_gravity_ghost(s, p);
    w->reconstruct(s, p, dt);
    ew_sv_gravity_faces(s, p, dt);
    if (w->riemann(p, &q, 1, s->n, &count) != 0) {
        w->info.vacuum_faces += count.vacuum;
        ew_sv_fail(w, "non-finite face state", count.bad, r->t);
        return EW_ENONPHYS;
    }
    w->info.fallbacks += count.fallbacks;
    w->info.vacuum_faces += count.vacuum;
    if (s->top && top_face_impl(w, dt) != 0)
        return EW_EFAILED;
    ew_sv_boundary_fluxes(s, p, Pinf);
    r->front += dt * s->us[0];
    K0 = ew_sv_boundary_vacuum_entropy(s, p);
    update_bad = ew_sv_update(s, p, dt, &fix_sum, &cells);
    if (!s->top)
        r->vacuum_fix += ew_sv_boundary_vacuum_cell(s, p, K0);
    if (update_bad) {
        /* the repair updates cells again: their fix[] is summed anew */
        if (repair_impl(w, dt, Pinf, t1) != EW_SUCCESS)
            return EW_ENONPHYS;
        fix_sum = ew_sv_update_entropy_fix(s, &cells);
    }
    r->entropy_fix += fix_sum;
    r->wall_impulse += dt * s->ps[s->n];
    w->info.entropy_cells += cells;
    ew_sv_update_commit(s);
    ew_sv_gravity_moved(w, dt);
    return EW_SUCCESS;
}

/* One Strang step from r->t to t1 and the bookkeeping after it. */
static ew_status
strang_step_impl(ew_solver_workspace *w, double t1, int synced)
{
    ew_sv_run *r = &w->run;
    const double dt = t1 - r->t;
    const int split = w->par.ns && w->par.bottom != EW_BOTTOM_PLATE;
    ew_status st;

    if (dt < w->info.dt_min)
        w->info.dt_min = dt;
    if (dt > w->info.dt_max)
        w->info.dt_max = dt;
    /* whether the fan covers cell 0 (the vacuum edge of reconstruct.c and
       boundary.c); the margin makes the step that lands the head on face 1
       count in every scaling of delta.  Only with the default MC limiter:
       with minmod and van Leer the edge profile met a flatter face state
       of cell 1, which heated (entropy 25 times exact, gamma = 5/3,
       tau = 1e3, 100 cells) and with minmod cut the steps to 1/20
       (docs/solver.md). */
    /* (the relaxing rotation captures its front instead: solver/relax.c;
       nor with the Navier-Stokes terms: the front law needs the Euler
       edge profile, viscous.c) */
    w->st.edge = w->cfg.order == 2 && w->cfg.limiter == EW_LIMITER_MC
                 && !w->par.relax && !w->par.ns && !w->st.top
                 && ew_sv_head(&w->par, r->t) + r->kink_offset
                    >= w->st.hf[1] * (1.0 - 1e-9);
    /* Navier-Stokes (viscous.c): the transport step over the second half
       of the last step and the first half of this one (0.5 (ns_dt + dt)),
       the closing half at the end of advance_impl: the symmetric
       splitting T(dt/2) [sink, hydro, sink] T(dt/2).  On the plate, whose
       contact and wall velocity are those of the hydro step, the transport
       step follows the hydro step over the same dt. */
    if (split) {
        st = ew_sv_viscous_step(w, 0.5 * (r->ns_dt + dt));
        if (st == EW_SUCCESS)
            st = ew_sv_active_track(w);
        if (st != EW_SUCCESS)
            return st;
        r->ns_dt = dt;
    }
    ew_sv_gravity_step(w, dt);     /* the front law; gravity may end the edge */
    sink_impl(w, r->t, 0.5 * dt, dt);
    st = hydro_step_impl(w, dt, t1);
    if (st == EW_SUCCESS)
        ew_sv_viscous_cooling(w);   /* the dense gas's zeta_U (viscous.c) */
    if (st == EW_SUCCESS && !split)
        st = ew_sv_viscous_step(w, dt);
    if (st != EW_SUCCESS)
        return st;
    sink_impl(w, r->t + 0.5 * dt, 0.5 * dt, 0.0);
    r->t = t1;
    r->steps++;
    if (synced)
        r->sync_face++;
    r->cell_updates += w->st.n;
    r->work += w->st.n;
    return ew_sv_active_track(w);
}

/* ------------------------------------------------------------------------ */
/* Advance, frames, run                                                     */
/* ------------------------------------------------------------------------ */

/* Step limit and monitor after a step toward t_k. */
static ew_status
checks_impl(ew_solver_workspace *w, double t_k)
{
    const ew_solver_config *c = &w->cfg;
    ew_sv_run *r = &w->run;

    if (c->max_steps != 0 && r->steps >= c->max_steps && r->t < t_k)
        return EW_EMAXITER;
    if (c->monitor != NULL && r->work >= c->monitor_work) {
        r->work = 0;
        if (c->monitor(w->par.relax ? r->t / w->par.ts : r->t, r->steps,
                       c->monitor_ctx) != 0)
            return EW_EINTR;
    }
    return EW_SUCCESS;
}

/* ew_solver_advance to t1 in the units of the hydro step (relax.c) */
static ew_status
advance_impl(ew_solver_workspace *w, double t1)
{
    double wall0;
    ew_status st = EW_SUCCESS;

    if (w->failed != EW_SUCCESS)
        return w->failed;
    if (!(t1 >= w->run.t && t1 < HUGE_VAL))
        return EW_EDOM;
    wall0 = ew_sv_now();
    while (w->run.t < t1 && st == EW_SUCCESS) {
        double t_next;
        int synced;
        if (w->run.t_collapse < HUGE_VAL)
            break;      /* the state stays that of the collapse (gravity.c) */
        st = step_size_impl(w, t1, &t_next, &synced);
        if (st == EW_SUCCESS)
            st = strang_step_impl(w, t_next, synced);
        if (st == EW_SUCCESS)
            st = checks_impl(w, t1);
    }
    if ((st == EW_SUCCESS || st == EW_EINTR) && w->run.ns_dt > 0.0) {
        /* the closing transport half step (strang_step_impl); the next
           step's CFL limit is taken from the state after it */
        ew_status sv = ew_sv_viscous_step(w, 0.5 * w->run.ns_dt);
        if (sv == EW_SUCCESS)
            sv = ew_sv_active_track(w);
        w->run.ns_dt = 0.0;
        w->run.cfl_n = 0;
        if (sv != EW_SUCCESS)
            st = sv;
    }
    if (st == EW_SUCCESS)
        w->run.t = t1;
    else if (st != EW_EINTR)
        w->failed = st;     /* an interrupt leaves a consistent state */
    if (!w->in_run)
        w->info.seconds += ew_sv_now() - wall0;
    return st;
}

ew_status
ew_solver_advance(ew_solver_workspace *w, double t1)
{
    ew_status st;
    if (w == NULL)
        return EW_EINVAL;
    if (!w->par.relax)
        return advance_impl(w, t1);
    st = advance_impl(w, w->par.ts * t1);
    if (st == EW_SUCCESS) {
        w->run.t_user = t1;            /* reported as such (relax.c) */
        w->run.t_user_int = w->run.t;
    }
    return st;
}

ew_status
ew_solver_get_frame(ew_solver_workspace *w, ew_solver_frame *f)
{
    const ew_sv_params *p;
    ew_sv_state *s;
    const ew_sv_run *r;
    double einf, H, K = 0.0, M = 0.0, I = 0.0, Xf, umax = 0.0;
    size_t i, n;
    int two_streams;

    if (w == NULL || f == NULL)
        return EW_EINVAL;
    p = &w->par;
    s = &w->st;
    r = &w->run;
    /* A finite layer is shown whole: the cells the wave has not reached
       yet are in the state (11) at t (grow_impl sets it again when they
       become active). */
    if (p->NL != 0 && s->n < p->NL)
        ew_sv_init_undisturbed(s, p, s->n, p->NL, r->t);
    n = (p->NL != 0) ? p->NL : s->n;
    einf = ew_undisturbed_pressure(r->t, p->dd) / p->ggm1;
    H = ew_sv_head(p, r->t) + r->kink_offset;
    if (p->NL != 0 && H > p->L)
        H = p->L;
    Xf = r->front;
    /* The momentum toward the vacuum at h = 0 is -sum u dh: the quantity
       of the balance (8a), conserved by the update to rounding.  The exact
       u is <= 0 in the half space and a wall layer, where it equals the
       paper's integral of |u|; sum |u| dh would add twice the weak
       odd-even ripple of u ahead of the head of coarse runs (about 1e-10,
       docs/solver.md).  A free layer solved directly has two streams, and
       its momentum is sum |u| dh. */
    two_streams = p->NL != 0 && p->bottom == EW_BOTTOM_VACUUM;
    for (i = 0; i < n; i++) {
        const double dh = s->dh[i], u = s->u[i], Vdh = s->V[i] * dh;
        K += 0.5 * u * u * dh;
        M += (two_streams ? fabs(u) : -u) * dh;
        umax = fmax(umax, fabs(u));
        I += (s->e[i] - einf) * dh;
        s->work[i] = Xf + 0.5 * Vdh;
        Xf += Vdh;
    }
    f->index = w->frames++;
    f->t = r->t;
    f->n = n;
    f->h = s->h;
    f->dh = s->dh;
    f->rho = s->rho;
    f->u = s->u;
    f->P = s->P;
    f->X = s->work;
    f->kinetic = K;
    f->momentum = M;
    f->internal = I + H * einf;
    f->dissipated = r->dissipated;
    f->swept = H * einf + r->swept_sum;
    f->residual = f->swept - (f->kinetic + f->internal + f->dissipated);
    f->vacuum_fix = r->vacuum_fix;
    f->entropy_fix = r->entropy_fix;
    /* numerical head: see the comment at the top */
    for (i = n; i-- > 0;)
        if (fabs(s->u[i]) * (1.0 + p->dd * r->t) > 1e-8)
            break;
    f->head = (umax > 0.0 && i != (size_t)-1) ? s->hf[i + 1] : 0.0;
    f->front = r->front;
    f->wall_impulse = r->wall_impulse;
    f->steps = r->steps;
    f->cell_updates = r->cell_updates;
    ew_sv_gravity_frame(w, f);
    ew_sv_relax_frame(w, f);       /* the caller's units (solver/relax.c) */
    return EW_SUCCESS;
}

void
ew_solver_get_info(const ew_solver_workspace *w, ew_solver_info *info)
{
    if (info == NULL)
        return;
    if (w == NULL) {
        memset(info, 0, sizeof *info);
        return;
    }
    *info = w->info;
    info->steps = w->run.steps;
    info->cell_updates = w->run.cell_updates;
    if (w->st.n > info->cells_max)
        info->cells_max = w->st.n;
    if (info->dt_min == HUGE_VAL)
        info->dt_min = 0.0;
    ew_sv_relax_info(w, info);
}

double
ew_solver_time(const ew_solver_workspace *w)
{
    return w == NULL ? NAN : (w->par.relax ? ew_sv_relax_time(w) : w->run.t);
}

ew_status
ew_solver_run(ew_solver_workspace *w, ew_solver_info *info)
{
    const double wall0 = ew_sv_now();
    ew_status st = EW_SUCCESS;

    if (w == NULL) {
        ew_solver_get_info(NULL, info);
        return EW_EINVAL;
    }
    w->in_run = 1;
    for (; w->k_next < w->n_out && st == EW_SUCCESS; w->k_next++) {
        ew_solver_frame f;
        if (w->t_out[w->k_next] < w->run.t)
            continue;                /* passed by an earlier advance */
        st = advance_impl(w, w->t_out[w->k_next]);
        if (st != EW_SUCCESS)
            break;
        ew_solver_get_frame(w, &f);
        f.index = w->k_next;
        if (w->par.relax) {
            f.t = w->t_out[w->n_out + w->k_next];     /* the caller's t */
            w->run.t_user = f.t;
            w->run.t_user_int = w->run.t;
        }
        if (w->cfg.output != NULL && w->cfg.output(&f, w->cfg.output_ctx) != 0)
            st = EW_EINTR;
    }
    w->in_run = 0;
    w->info.seconds += ew_sv_now() - wall0;
    ew_solver_get_info(w, info);
    return st;
}

ew_status
ew_solver_solve(const ew_solver_config *c, const double *t, size_t nt,
                ew_solver_info *info)
{
    ew_status st;
    ew_solver_workspace *w = ew_solver_alloc(c, t, nt, &st);
    if (w == NULL) {
        ew_solver_get_info(NULL, info);
        return st;
    }
    st = ew_solver_run(w, info);
    ew_solver_free(w);
    return st;
}
