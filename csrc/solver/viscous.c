/*
 * viscous.c -- the Navier-Stokes-Fourier terms of the dilute gas
 * (ew_solver_config.transport; docs/solver.md, section 12, numbers
 * (V1)-(V8)).
 *
 * The equations.  With p = P/gamma, V = 1/rho, e = p V/(gamma - 1), the
 * temperature T = P/rho = gamma (gamma - 1) e (T/T_0 of docs/transport.md)
 * and the mass coordinate h, the model (8) gains a viscous stress sigma
 * and a heat flux q:
 *     V_t - u_h = 0,   u_t + (p - sigma)_h = 0,
 *     (e + u^2/2)_t + (p u - sigma u + q)_h = -S,                   (V1)
 * in the units of (7) (sigma in rho_0 a_0^2, q in rho_0 a_0^3).  From
 * docs/transport.md, with eta_0 = (5/16) (T/(pi gamma))^(1/2) in
 * m a_0/sigma^2 and d/dx = rho d/dh,
 *     sigma = (4/3) eta* eta_0 rho u_h = A_eta T^(1/2) rho u_h,
 *             A_eta = (5/12) eta* / (pi gamma)^(1/2),                  (V2)
 *     q     = -(1/gamma)(15/4) eta_0 (kappa* rho T_h + mu* T rho_h)
 *           = -T^(1/2) (A_kappa rho T_h + A_mu T rho_h),
 *             A_kappa = (75/64) kappa* / (gamma (pi gamma)^(1/2)),
 *             A_mu = (75/64) mu* / (gamma (pi gamma)^(1/2))            (V3)
 * (the 1/gamma of q turns the P_0 a_0 of docs/transport.md into
 * rho_0 a_0^3 = gamma P_0 a_0).  eta*, kappa*, mu* come from
 * ew_transport_compute at the config's closure block (restitution,
 * roughness, inertia).
 *
 * Rough spheres (docs/solver.md, sections 12.1, 12.2).  Locked: (8)'s gamma
 * is gamma_inf + zeta_u (gamma_inf = 1 + 2/(3 (1 + theta_0))), so the
 * zeta_u div u term of the cooling rate is already in it and is not added;
 * the normal stress takes the bulk viscosity, (4/3) eta* -> (4/3) eta* +
 * eta_b*, the heat flux grad T_h = ((1 + theta_0)/2) grad T_tr, and since
 * (8)'s e is r = (gamma_inf - 1)/(gamma - 1) times the physical 3 T_h, the
 * heat and the viscous heating enter e times r; (r - 1) times the heating
 * is booked in run.dissipated.                                        (V9)
 * Relaxing (c the hydro's config, gamma 5/3, T = P/rho of the gas of
 * T_tr): no bulk viscosity, no zeta_u, r = 1; the heat flux -kappa grad
 * T_h - mu grad n, T_h = (T_tr + T_rot)/2, is split by its translational
 * and rotational parts, x = X_rot/(X_tr + X_rot) of kappa and
 * y = Y_rot/(Y_tr + Y_rot) of mu (ew_transport kappa_rot, mu_rot), each
 * part driven by the gradient of its own temperature:
 *     q_tr  = -(1 - x) kappa ((1 + theta_0)/2) grad T_tr - (1 - y) mu grad n,
 *     q_rot = -x kappa ((1 + theta_0)/(2 theta_0)) grad T_rot - y mu grad n,
 * into e_tr and e_rot (a second implicit solve, rotation_impl, with the
 * limiter factor of their sum); at T_rot = theta_0 T_tr the parts are
 * those of the theory and their sum the locked flux.               (V10)
 *
 * The flux limiter.  At the vacuum edge the local Knudsen number grows
 * without bound (T and rho vanish like powers of h, so |d ln T/dh| ~ 1/h
 * while the mean free path in the mass coordinate, about 1/(sqrt 2 pi)
 * in units of m/sigma^2, stays fixed) and the Navier-Stokes fluxes exceed
 * what the molecules can carry.  Two bounds of the free-molecular gas fix
 * the limits before any comparison:
 *     |sigma| <= p            the normal stress P_xx = P - gamma sigma of
 *                             a gas streaming freely apart is >= 0;   (V4)
 *     |q| <= q_fs = p (2 T/(pi gamma))^(1/2)
 *                             the energy flux of a half-Maxwellian, the
 *                             most heat a gas at (P, T) can stream into
 *                             one direction (n T (2 T/(pi m))^(1/2)). (V5)
 * Each flux is limited as
 *     F = F_NS / (1 + |F_NS| / (lambda F_max)),                       (V6)
 * lambda = ew_solver_config.transport.limiter (1 by default: the bounds
 * themselves; inf switches the limiter off).  |F_NS|/F_max is the local
 * Knudsen number of the flux, so (V6) is F_NS where it is small and
 * lambda F_max where it is large.  The factor is formed from the state at
 * the start of the transport step (lagged), which keeps the step linear,
 * and formed again from the mean of the state before and after it for a
 * second pass (transport_impl).  The locked gas off the plate takes one
 * pass after its first step, at the state extrapolated toward the middle
 * of the step with the rates of the step before (transport_extrap_impl,
 * (V14)); the relaxing rotation, the plate and the box keep the two.
 *
 * The step (operator splitting, symmetric about the hyperbolic step of
 * driver.c: a transport step over the mean of two successive steps between
 * two hyperbolic steps, over half a step at the start and at each output;
 * at fixed V: the parabolic terms do not move the mesh).  Crank-Nicolson
 * in time, with the face coefficients (V6) frozen:
 *   (1) momentum: dh_i (u'_i - u_i) = dt (sigma_{i+1} - sigma_i),
 *       sigma_f = D_f (ub_f - ub_{f-1}), ub = (u + u')/2: one tridiagonal
 *       solve (Thomas), then u' = u + (dt/dh) (sigma_{i+1} - sigma_i), a
 *       flux difference, so sum u dh changes only by the wall's
 *       stress;                                                       (V7)
 *   (2) energy: the work flux W_f = sigma_f (ub_{f-1} + ub_f)/2, the heat
 *       flux q_f = -K_f (Tb_f - Tb_{f-1}) + Q_f with the mu part Q_f
 *       explicit (rho does not change in this step), Tb = (T + T')/2: one
 *       tridiagonal solve for T', then
 *       e' = e + (dt/dh)(W_{i+1} - q_{i+1} - W_i + q_i) - du (u + du/2),
 *       the update of update.c, so total energy is conserved to
 *       round-off.  With ub the mean velocity the viscous heating of a
 *       cell, (dt/dh)[sigma_{i+1}(ub_{i+1} - ub_i) + sigma_i (ub_i -
 *       ub_{i-1})]/2, is >= 0 term by term.                           (V8)
 * Boundaries: face 0 (the vacuum) carries no stress and no heat, and the
 * vacuum-edge treatment of boundary.c and reconstruct.c is kept: the
 * limited fluxes vanish with p at h = 0, so the first particle still
 * feels no force and the front law u = -2/(gamma - 1) holds.  The right
 * end of the half space's active region is undisturbed gas (no gradient:
 * no flux).  A wall has u = 0 (the mirror ghost), no heat flux (adiabatic)
 * and no work; its stress -D_w ub is added to the wall impulse.
 *
 * A floor in gravity and the plate (docs/solver.md, sections 12.5, 14.3).
 * Gravity enters only the hyperbolic step (gravity.c): this step changes
 * u and e by flux differences at fixed V, so it moves no centre of mass
 * and leaves the potential energy alone, and kinetic + internal changes
 * by the work at face n only.  A bottom = vacuum layer has no stress and
 * no heat at face n (D_n = K_n = 0, a vacuum edge like face 0).  The
 * plate (bottom = plate) is a wall while in contact at the end of the
 * hyperbolic step, moving at uw, its mean velocity over the step
 * (plate.c): no slip (the mirror ghost about uw, u_h = (uw - u)/d),
 * adiabatic (q_n = 0: a wall of restitution 1; a wall restitution below 1
 * would add a sink at the wall, not modelled), its stress
 *     sigma_n = D_w (uw - ub_{n-1}),  W_n = sigma_n uw,               (V11)
 * the first in the wall impulse (F_wall = p* - sigma_n) and the second in
 * the plate's work `injected`; while free, face n is a vacuum edge.
 *
 * Scratch: between two hyperbolic steps the face arrays and Vn, un, en
 * are free (the next step's sink forms Pf after this step); this file uses
 * them and allocates nothing in the step; the rates of (V14) have two
 * arrays of their own (ew_sv_viscous_reserve, with the workspace).
 */
#include <math.h>
#include <stdlib.h>

#include "solver/solver_internal.h"

/* Crank-Nicolson weight of the new state. */
#define VISCOUS_THETA 0.5

#define VISCOUS_PI 3.14159265358979323846

/* The largest solid fraction below close packing (the dense coefficients'
   domain ends at EW_SOLID_FRACTION_MAX). */
#define VISCOUS_PHI_TOP (EW_SOLID_FRACTION_MAX * (1.0 - 0x1p-52))

const char *
ew_sv_viscous_check(const ew_solver_config *c)
{
    const ew_solver_transport_config *t = &c->transport;
    ew_transport tr;
    double g;

    if ((unsigned)t->model >= EW_SOLVER_TRANSPORT_COUNT)
        return "transport";
    if (t->model == EW_SOLVER_EULER)
        return NULL;
    if (!(t->limiter >= EW_SOLVER_TRANSPORT_LIMITER_MIN))
        return "transport_limiter";
    /* gravity, the hydrostatic starts and every bottom combine with it
       (docs/solver.md, section 12.5); the dense gas with the coefficients
       of Garzo & Dufty for smooth spheres, first Sonine (section 12.7) */
    if (c->solid_fraction != 0.0
        && (c->roughness != -1.0 || t->variant == EW_TRANSPORT_MODIFIED))
        return "solid_fraction";
    if (ew_transport_compute(c->restitution, c->roughness, c->inertia,
                             t->variant, &tr) != EW_SUCCESS)
        return "transport";
    /* smooth spheres are a monatomic gas: their closure's gamma is 5/3;
       rough ones need the closure's gamma_inf + zeta_u (V9) */
    g = (c->roughness == -1.0)
        ? 5.0 / 3.0 : 1.0 + 2.0 / (3.0 * (1.0 + tr.theta0)) + tr.zeta_u;
    if (!(fabs(c->gamma - g) <= 1e-12 * g))
        return "transport";
    return NULL;
}

/* The coefficients of (V2), (V3) and (V9), (V10) by model: smooth spheres;
   rough ones locked (the bulk viscosity in the normal stress, grad T =
   ((1 + theta_0)/2) grad T_tr, the factor r); rough ones relaxing (no
   bulk viscosity, the heat flux split between grad T_tr and grad T_rot,
   r = 1).  c is the hydro's config (gamma 5/3 when relaxing). */
void
ew_sv_viscous_params(ew_sv_params *p, const ew_solver_config *c)
{
    const ew_solver_transport_config *t = &c->transport;
    const double spg = sqrt(VISCOUS_PI * c->gamma);
    ew_transport tr;
    double visc, kap;

    p->ns = 0;
    p->ns_eta = p->ns_kappa = p->ns_mu = p->ns_fs = p->ns_ilim = 0.0;
    p->ns_krot = p->ns_murot = 0.0;
    p->ns_r = 1.0;
    if (t->model != EW_SOLVER_NAVIER_STOKES
        || ew_transport_compute(c->restitution, c->roughness, c->inertia,
                                t->variant, &tr) != EW_SUCCESS)
        return;
    p->ns = 1;
    visc = tr.eta_star;
    kap = tr.kappa_star;
    if (c->roughness != -1.0 && ew_sv_relax_on(c)) {
        const double h = 0.5 * (1.0 + tr.theta0) * tr.kappa_star;  /* (V10) */
        kap = (1.0 - tr.kappa_rot) * h;
        p->ns_krot = (75.0 / 64.0) * (tr.kappa_rot * h / tr.theta0) / spg;
        p->ns_murot = tr.mu_rot;
    } else if (c->roughness != -1.0) {
        visc = tr.eta_star + 0.75 * tr.eta_b_star;                 /* (V9) */
        kap = 0.5 * (1.0 + tr.theta0) * tr.kappa_star;
        p->ns_r = (2.0 / (3.0 * (1.0 + tr.theta0))) / (c->gamma - 1.0);
    }
    p->ns_eta = (5.0 / 12.0) * visc / spg;                           /* (V2) */
    p->ns_kappa = (75.0 / 64.0) * kap / (c->gamma * spg);            /* (V3) */
    p->ns_mu = (75.0 / 64.0) * tr.mu_star / (c->gamma * spg);
    p->ns_fs = sqrt(2.0 / (VISCOUS_PI * c->gamma)) / c->gamma;             /* (V5) */
    p->ns_ilim = 1.0 / t->limiter;                                   /* (V6) */
}

/* (V6): the factor 1/(1 + |F|/(lambda Fmax)); 0 where Fmax is 0. */
static inline double
limit_impl(double F, double Fmax, double ilim)
{
    if (!(Fmax > 0.0))
        return 0.0;
    return 1.0 / (1.0 + fabs(F) * ilim / Fmax);
}

/* The dense gas (docs/solver.md, section 12.7): the coefficients of (V2),
   (V3) at the density rho (phi = phi0 rho) from ew_transport_dense, in
   the units of ew_sv_viscous_params: A[0] of the stress, (4/3) eta* +
   eta_b* (V12), A[1] of the heat, A[2] of the mu flux; returns Z(phi), the
   factor of the pressure bounds (V4), (V5).  For the dilute gas A = the
   run's constants and Z = 1. */
static double
dense_coef_impl(const ew_sv_params *p, double rho, double A[3])
{
    ew_transport tr;
    double spg, Z, K, G, phi;

    if (!p->dense) {
        A[0] = p->ns_eta;
        A[1] = p->ns_kappa;
        A[2] = p->ns_mu;
        return 1.0;
    }
    /* a step may take a cell past close packing, where the run stops and
       flags it (eos.c): its coefficients are those just below; the gas
       and phi0 > 0 were checked (ew_sv_viscous_check) */
    phi = fmin(p->phi0 * rho, VISCOUS_PHI_TOP);
    ew_transport_dense_unchecked(p->gas.e, phi, p->gas.g0_form, &tr, NULL);
    spg = sqrt(VISCOUS_PI * p->gamma);
    A[0] = (5.0 / 12.0) * (tr.eta_star + 0.75 * tr.eta_b_star) / spg;
    A[1] = (75.0 / 64.0) * tr.kappa_star / (p->gamma * spg);
    A[2] = (75.0 / 64.0) * tr.mu_star / (p->gamma * spg);
    (void)ew_dense_factors(&p->gas, phi, &Z, &K, &G);
    return Z;
}

/* The face coefficients at the cell velocities uu and temperatures T
   (with the cells' densities): D (momentum, in cL), K (heat, per unit of
   e, in cR), Q (the explicit mu flux, in pu) of faces 0..n; with the
   rotational temperatures Tr (relaxing; else NULL) also Kr (the
   rotational heat, per unit of e_rot, in To).  Dw[0], Dw[1]: the
   coefficients of a wall at face 0 and at face n (wall[k] nonzero;
   sigma_0 = Dw[0] ub_0, sigma_n = Dw[1] (uw - ub_{n-1}), uw the velocity
   of the wall at face n: a plate's, else 0), else 0. */
static void
faces_impl(ew_sv_state *s, const ew_sv_params *p, const int wall[2],
           double uw, const double *uu, const double *T, const double *Tr,
           double Dw[2])
{
    const size_t n = s->n;
    double *D = s->cL, *K = s->cR, *Q = s->pu, *Kr = s->To, *Qr = s->uR;
    size_t i, f;

    D[0] = K[0] = Q[0] = 0.0;
    D[n] = K[n] = Q[n] = 0.0;
    if (Tr != NULL)
        Kr[0] = Kr[n] = Qr[0] = Qr[n] = 0.0;
    for (f = 1; f < n; f++) {
        const double Tf = 0.5 * (T[f - 1] + T[f]);
        const double rf = 0.5 * (s->rho[f - 1] + s->rho[f]);
        const double pf = 0.5 * (s->rho[f - 1] * T[f - 1] + s->rho[f] * T[f])
                          * p->igamma;
        const double sq = sqrt(Tf), g = s->gL[f];
        double Ac[3];
        const double Zf = dense_coef_impl(p, rf, Ac);       /* (V12) */
        const double A = Ac[0] * sq * rf * g;                        /* (V2) */
        const double Kc = Ac[1] * sq * rf * g;                       /* (V3) */
        const double Mc = Ac[2] * sq * Tf * g * (s->rho[f] - s->rho[f - 1]);
        const double Kt = (Tr != NULL) ? p->ns_krot * sq * rf * g : 0.0;
        const double qns = -(Kc * (T[f] - T[f - 1]) + Mc)
                           - ((Tr != NULL) ? Kt * (Tr[f] - Tr[f - 1]) : 0.0);
        const double psi = limit_impl(qns, p->ns_fs * Zf * pf * p->gamma * sq,
                                      p->ns_ilim);                   /* (V5) */
        D[f] = A * limit_impl(A * (uu[f] - uu[f - 1]), Zf * pf, p->ns_ilim);
        /* per unit of e = T/(gamma(gamma-1)), times r of (V9) */
        K[f] = psi * Kc * p->ggm1 * p->ns_r;
        Q[f] = -psi * Mc * p->ns_r;
        if (Tr != NULL) {
            Kr[f] = psi * Kt * (2.0 / 3.0);  /* per unit of e_rot (V10) */
            Qr[f] = p->ns_murot * Q[f];      /* the mu part of q_rot (V10) */
            Q[f] -= Qr[f];
        }
    }
    for (i = 0; i < 2; i++) {
        /* the mirror ghost about the wall's velocity: u_h = (u - uw)/d
           at a wall at distance d of the centre of the cell next to it */
        const size_t c = (i == 0) ? 0 : n - 1;
        const double d = (i == 0) ? s->h[0] - s->hf[0] : s->hf[n] - s->h[c];
        double Ac[3];
        const double Zc = (wall[i] && n > 0) ? dense_coef_impl(p, s->rho[c], Ac)
                                             : 1.0;
        const double A = ((wall[i] && n > 0) ? Ac[0] : 0.0) * sqrt(T[c])
                         * s->rho[c] / d;
        const double du = uu[c] - ((i == 0) ? 0.0 : uw);
        Dw[i] = (wall[i] && n > 0)
                ? A * limit_impl(A * du, Zc * s->rho[c] * T[c] * p->igamma,
                                 p->ns_ilim)
                : 0.0;
    }
}

/* The implicit systems of the step.  A diffusion with face coefficients F
   (faces 0..n, F_0 = F_n = 0) and the wall terms Fw[0], Fw[1] on the
   diagonals of the first and the last row, capacities cap_i, old values y,
   the walls' own values yw (NULL: 0) and an explicit source src_i:
   cap (y' - y) = dt [F_{i+1} (yb_{i+1} - yb_i) - F_i (yb_i - yb_{i-1})
                      - Fw (yb_i - yw) (first and last row)] + src_i,
   yb = th y' + (1 - th) y.  Row i is a_i y'_{i-1} + b_i y'_i + c_i y'_{i+1}
   = d_i with a_i = -dt th F_i and c_i = -dt th F_{i+1} = a_{i+1}; the
   system is diagonally dominant (an M-matrix), so the Thomas algorithm
   needs no pivoting.  Its elimination runs as the rows are formed, into
   piv (the inverse of the eliminated diagonal) and x (the eliminated
   right side, then y'): each row waits on the row before, so the systems
   that do not depend on each other are eliminated in one loop, where
   their chains overlap (pass_impl), and the back substitution multiplies
   by piv, so that its chain has no division (the product by the rounded
   inverse differs from the quotient by about an ulp, docs/solver.md
   section 12.7).  The operations are the same row by row however the
   loops are arranged. */
typedef struct {
    const double *F, *cap, *y, *yw;
    double Fw[2];
    double *piv, *x;
} diffusion_sys;

/* b_i of row i of q (n rows). */
static inline double
row_b_impl(const diffusion_sys *q, size_t n, size_t i, double dt)
{
    const double Fl = q->F[i], Fr = (i + 1 < n) ? q->F[i + 1] : 0.0;
    const double fw = ((i == 0) ? q->Fw[0] : 0.0)
                      + ((i + 1 == n) ? q->Fw[1] : 0.0);
    return q->cap[i] + dt * VISCOUS_THETA * (Fl + Fr + fw);
}

/* d_i of row i of q with the explicit source src. */
static inline double
row_d_impl(const diffusion_sys *q, size_t n, size_t i, double dt, double src)
{
    const double *F = q->F, *y = q->y;
    const double Fl = F[i], Fr = (i + 1 < n) ? F[i + 1] : 0.0;
    const double fw = ((i == 0) ? q->Fw[0] : 0.0)
                      + ((i + 1 == n) ? q->Fw[1] : 0.0);
    const double yl = (i > 0) ? y[i - 1] : 0.0;
    const double yr = (i + 1 < n) ? y[i + 1] : 0.0;
    const double flux = Fr * (yr - y[i]) - Fl * (y[i] - yl) - fw * y[i];
    double d = q->cap[i] * y[i] + dt * (1.0 - VISCOUS_THETA) * flux + src;

    if (q->yw != NULL)
        d += dt * (((i == 0) ? q->Fw[0] * q->yw[0] : 0.0)
                   + ((i + 1 == n) ? q->Fw[1] * q->yw[1] : 0.0));
    return d;
}

/* The inverse of the eliminated diagonal of row i into piv[i]; returns
   the multiplier a_i / b'_{i-1} = a_i piv_{i-1} of row i > 0 (0 for row
   0). */
static inline double
pivot_impl(const diffusion_sys *q, size_t n, size_t i, double dt)
{
    const double a = -dt * VISCOUS_THETA * q->F[i];      /* = c_{i-1} */
    double m;

    if (i == 0) {
        q->piv[0] = 1.0 / row_b_impl(q, n, 0, dt);
        return 0.0;
    }
    m = a * q->piv[i - 1];
    q->piv[i] = 1.0 / (row_b_impl(q, n, i, dt) - m * a);
    return m;
}

/* The eliminated right side of row i, with the multiplier m of
   pivot_impl. */
static inline void
eliminate_impl(const diffusion_sys *q, size_t n, size_t i, double dt,
               double src, double m)
{
    const double d = row_d_impl(q, n, i, dt, src);
    q->x[i] = (i == 0) ? d : d - m * q->x[i - 1];
}

/* Back substitution of row i (from i = n - 1 down). */
static inline void
back_impl(const diffusion_sys *q, size_t n, size_t i, double dt)
{
    if (i + 1 == n)
        q->x[i] *= q->piv[i];
    else
        q->x[i] = (q->x[i] - (-dt * VISCOUS_THETA * q->F[i + 1]) * q->x[i + 1])
                  * q->piv[i];
}

/* The work flux W_f = sigma_f (ub_{f-1} + ub_f)/2 of face f (0 at the
   vacuum and at a still wall, where u* = 0; sigma_n uw at a plate, V11). */
static inline double
work_impl(const ew_sv_state *s, size_t f)
{
    if (f == 0)
        return 0.0;
    if (f >= s->n)
        return (s->us[s->n] != 0.0) ? s->ps[s->n] * s->us[s->n] : 0.0;
    return s->ps[f] * 0.5 * (s->us[f - 1] + s->us[f]);
}

/* (V7) after the momentum solve (u' in rR): du = u' - u of cells [0, n)
   into un, the face stresses sigma into ps, the mean velocities ub into
   us, with us[n] the velocity uw of the wall at face n (V11), and the
   work fluxes W of faces 0..n into uL; the stresses of the two ends into
   sig_end. */
static void
momentum_impl(ew_sv_state *s, const double Dw[2], double uw, double dt,
              double sig_end[2])
{
    const size_t n = s->n;
    const double *D = s->cL, *x = s->rR;
    double *ub = s->us, *sig = s->ps, *du = s->un, *W = s->uL;
    size_t i;

    for (i = 0; i < n; i++)
        ub[i] = VISCOUS_THETA * x[i] + (1.0 - VISCOUS_THETA) * s->u[i];
    sig[0] = Dw[0] * ub[0];
    for (i = 1; i < n; i++)
        sig[i] = D[i] * (ub[i] - ub[i - 1]);
    sig[n] = (uw != 0.0) ? Dw[1] * (uw - ub[n - 1]) : -Dw[1] * ub[n - 1];
    ub[n] = uw;
    for (i = 0; i < n; i++) {
        du[i] = dt * s->idh[i] * (sig[i + 1] - sig[i]);
        W[i] = work_impl(s, i);
    }
    W[n] = work_impl(s, n);
    sig_end[0] = sig[0];
    sig_end[1] = sig[n];
}

/* The viscous heating of cell i, per unit mass: the work flux
   difference less the change of the kinetic energy (V8). */
static inline double
heating_impl(const ew_sv_state *s, size_t i, double dt)
{
    const double du = s->un[i], *W = s->uL;
    return dt * s->idh[i] * (W[i + 1] - W[i]) - du * (s->u[i] + 0.5 * du);
}

/* (V8): the right side of the heat solve en, whose diagonal pass_impl
   has eliminated: the work, the kinetic energy's change, the explicit mu
   flux and the heating times r - 1 of (V9) (0 unless rough and
   locked). */
static void
energy_rhs_impl(const ew_sv_state *s, const ew_sv_params *p,
                const diffusion_sys *en, double dt)
{
    const size_t n = s->n;
    const double *Q = s->pu, *du = s->un, *W = s->uL;
    const double r1 = p->ns_r - 1.0;
    size_t i;

    for (i = 0; i < n; i++) {
        const double src = dt * (W[i + 1] - W[i])
            - s->dh[i] * du[i] * (s->u[i] + 0.5 * du[i])
            - dt * (Q[i + 1] - Q[i])
            + ((r1 != 0.0) ? r1 * s->dh[i] * heating_impl(s, i, dt) : 0.0);
        eliminate_impl(en, n, i, dt, src,
                       (i == 0) ? 0.0
                       : (-dt * VISCOUS_THETA * en->F[i]) * en->piv[i - 1]);
    }
}

/* (V8) after the heat solve (e' in y): the new e, u, P, C of cells
   [0, n); the heating times r - 1 of (V9) into *gain as sum dh.  Returns
   the first cell that is not physical, or (size_t)-1. */
static size_t
energy_impl(ew_sv_state *s, const ew_sv_params *p, const double *y,
            double dt, double *gain)
{
    const size_t n = s->n;
    const double *K = s->cR, *Q = s->pu, *du = s->un, *W = s->uL;
    const double th = VISCOUS_THETA, ex = 1.0 - VISCOUS_THETA;
    const double r1 = p->ns_r - 1.0;
    double *q = s->PR, G = 0.0;
    size_t i, bad = (size_t)-1;

    /* the heat flux of the faces from the mean state; 0 at both ends */
    q[0] = q[n] = 0.0;
    for (i = 1; i < n; i++)
        q[i] = -K[i] * ((th * y[i] + ex * s->e[i])
                        - (th * y[i - 1] + ex * s->e[i - 1])) + Q[i];
    for (i = 0; i < n; i++) {
        const double dE = dt * s->idh[i]
                          * ((W[i + 1] - q[i + 1]) - (W[i] - q[i]));
        const double x = (r1 != 0.0) ? r1 * heating_impl(s, i, dt) : 0.0;
        const double e = s->e[i] + dE - du[i] * (s->u[i] + 0.5 * du[i]) + x;
        G += x * s->dh[i];
        s->u[i] += du[i];
        s->e[i] = e;
        if (p->dense) {
            ew_sv_eos_state(p, s->rho[i], e, &s->P[i], &s->C[i]);  /* (D2) */
        } else {
            s->P[i] = p->ggm1 * s->rho[i] * e;
            s->C[i] = sqrt(s->rho[i] * s->P[i]);
        }
        if (!(e > 0.0 && e < HUGE_VAL && fabs(s->u[i]) < HUGE_VAL)
            && bad == (size_t)-1)
            bad = i;
    }
    *gain = G;
    return bad;
}

/* (V10): the rotational heat flux of the relaxing rotation, a diffusion
   of e_rot of its own with the face coefficients Kr (in To) and the
   explicit mu flux Qr (in uR), updated from its solution y as the heat
   of energy_impl (flux scratch Ro).
   Returns the first cell whose e_rot is not positive, or (size_t)-1. */
static size_t
rotation_impl(ew_sv_state *s, const double *y, double dt)
{
    const size_t n = s->n;
    const double *Kr = s->To, *Qr = s->uR;
    const double th = VISCOUS_THETA, ex = 1.0 - VISCOUS_THETA;
    double *q = s->Ro;
    size_t i, bad = (size_t)-1;

    q[0] = q[n] = 0.0;
    for (i = 1; i < n; i++)
        q[i] = -Kr[i] * ((th * y[i] + ex * s->er[i])
                         - (th * y[i - 1] + ex * s->er[i - 1])) + Qr[i];
    for (i = 0; i < n; i++) {
        s->er[i] -= dt * s->idh[i] * (q[i + 1] - q[i]);
        if (!(s->er[i] > 0.0 && s->er[i] < HUGE_VAL) && bad == (size_t)-1)
            bad = i;
    }
    return bad;
}

/* One pass of the transport step: face coefficients at (uu, T, Tr), the
   momentum, the energy and (Tr not NULL) the rotational energy.  The
   three systems' matrices are fixed by the face coefficients, and only
   the heat's right side waits for the momentum (its work): the
   momentum's elimination runs with the heat's diagonal and the rotational
   energy's system, the heat's back substitution with the rotational
   energy's.  Scratch of the solves: uL, rR (momentum; then W in uL), rL,
   PL (heat), fix, work (rotation: free once faces_impl has read uu and
   T). */
static size_t
pass_impl(ew_sv_state *s, const ew_sv_params *p, double dt, const int wall[2],
          double uw, const double *uu, const double *T, const double *Tr,
          double sig_end[2], double *gain)
{
    const size_t n = s->n;
    const double yw[2] = {0.0, uw};
    double Dw[2];
    diffusion_sys mo, en, ro;
    size_t i, bad;

    faces_impl(s, p, wall, uw, uu, T, Tr, Dw);
    mo = (diffusion_sys){s->cL, s->dh, s->u, (uw != 0.0) ? yw : NULL,
                         {Dw[0], Dw[1]}, s->uL, s->rR};
    en = (diffusion_sys){s->cR, s->dh, s->e, NULL, {0.0, 0.0}, s->rL, s->PL};
    ro = (diffusion_sys){s->To, s->dh, s->er, NULL, {0.0, 0.0}, s->fix,
                         s->work};
    for (i = 0; i < n; i++) {
        eliminate_impl(&mo, n, i, dt, 0.0, pivot_impl(&mo, n, i, dt));
        (void)pivot_impl(&en, n, i, dt);
        if (Tr != NULL)                  /* Qr of faces_impl: the mu part */
            eliminate_impl(&ro, n, i, dt, -dt * (s->uR[i + 1] - s->uR[i]),
                           pivot_impl(&ro, n, i, dt));
    }
    for (i = n; i-- > 0;)
        back_impl(&mo, n, i, dt);
    momentum_impl(s, Dw, uw, dt, sig_end);
    energy_rhs_impl(s, p, &en, dt);
    for (i = n; i-- > 0;) {
        back_impl(&en, n, i, dt);
        if (Tr != NULL)
            back_impl(&ro, n, i, dt);
    }
    bad = energy_impl(s, p, en.x, dt, gain);
    if (bad == (size_t)-1 && Tr != NULL)
        bad = rotation_impl(s, ro.x, dt);
    return bad;
}

/* The transport step of the cells of s over dt with walls at face 0
   and face n as flagged (the one at face n moving at uw); the stresses of the two ends into sig_end, the
   gain of (V9) into *gain.  Two passes: the coefficients and the limiter
   (V6) of the first are those of the state before the step, those of the
   second the means of the state before and after the first (a Picard
   step: the lagged limiter then costs no order in time).  Scratch: Vn, en
   (the state before), fix, work (the means); with the relaxing rotation
   uo (e_rot before) and Ro (T_rot).  Returns the first cell that is not
   physical, or (size_t)-1. */
static size_t
transport_impl(ew_sv_state *s, const ew_sv_params *p, double dt,
               const int wall[2], double uw, double sig_end[2], double *gain)
{
    const size_t n = s->n;
    const int rot = p->ns_krot > 0.0;
    double *u0 = s->Vn, *e0 = s->en, *um = s->fix, *Tm = s->work;
    double *r0 = rot ? s->uo : NULL, *Tr = rot ? s->Ro : NULL;
    size_t i, bad;

    for (i = 0; i < n; i++) {
        u0[i] = s->u[i];
        e0[i] = s->e[i];
        Tm[i] = p->ggm1 * s->e[i];
        if (rot) {
            r0[i] = s->er[i];
            Tr[i] = (2.0 / 3.0) * s->er[i];
        }
    }
    bad = pass_impl(s, p, dt, wall, uw, s->u, Tm, Tr, sig_end, gain);
    if (bad != (size_t)-1)
        return bad;
    for (i = 0; i < n; i++) {
        um[i] = 0.5 * (u0[i] + s->u[i]);
        Tm[i] = 0.5 * p->ggm1 * (e0[i] + s->e[i]);
        s->u[i] = u0[i];
        s->e[i] = e0[i];
        if (rot) {
            Tr[i] = (1.0 / 3.0) * (r0[i] + s->er[i]);
            s->er[i] = r0[i];
        }
    }
    return pass_impl(s, p, dt, wall, uw, um, Tm, Tr, sig_end, gain);
}

/* (V14) The rates of the step just taken over dt from the state (u0, e0)
   into nsu, nse. */
static void
rates_impl(ew_sv_state *s, const double *u0, const double *e0, double dt)
{
    const double idt = 1.0 / dt;
    size_t i;

    for (i = 0; i < s->n; i++) {
        s->nsu[i] = (s->u[i] - u0[i]) * idt;
        s->nse[i] = (s->e[i] - e0[i]) * idt;
    }
    s->ns_hist_n = s->n;
    s->ns_hist_dt = dt;
}

/* (V14) The transport step of the locked gas in one pass: the
   coefficients and the limiter (V6) at the state extrapolated toward the
   middle of the step with the rates r of the last transport step (over
   dt_l),
       u_m = u + (tau/2) r_u,  e_m = e + (tau/2) r_e,  tau = min(dt, dt_l),
   e_m kept within [e/2, 2 e]; a cell the active region has taken in since
   has r = 0 (undisturbed gas).  r differs from the rate at the middle of
   this step by O(dt) (the hyperbolic step between, the time offset), so
   the coefficients are off by O(dt^2) where dt_l = dt, and the step is
   second order in time like the two passes of transport_impl, at the
   cost of one.  tau = min(dt, dt_l): a stiff mode of the diffusion, which
   Crank-Nicolson carries with the factor -1 a step, changes by the same
   amount in a step of any length, so its rate is that amount over dt_l;
   the minimum keeps the extrapolation within half the last step's own
   change (after the short steps that land the head on a face, dt_l <<
   dt, dt r would multiply it by dt/dt_l).  Scratch and result as
   transport_impl. */
static size_t
transport_extrap_impl(ew_sv_state *s, const ew_sv_params *p, double dt,
                      const int wall[2], double uw, double sig_end[2],
                      double *gain)
{
    const size_t n = s->n, nh = (s->ns_hist_n < n) ? s->ns_hist_n : n;
    const double hw = 0.5 * fmin(dt, s->ns_hist_dt);
    double *u0 = s->Vn, *e0 = s->en, *um = s->fix, *Tm = s->work;
    size_t i, bad;

    for (i = 0; i < n; i++) {
        const double ru = (i < nh) ? s->nsu[i] : 0.0;
        const double re = (i < nh) ? s->nse[i] : 0.0;
        const double em = s->e[i] + hw * re;
        const double lo = 0.5 * s->e[i], hi = 2.0 * s->e[i];
        u0[i] = s->u[i];
        e0[i] = s->e[i];
        um[i] = s->u[i] + hw * ru;
        /* the clamp as selections (fmin and fmax are calls of libm) */
        Tm[i] = p->ggm1 * ((em < lo) ? lo : ((em > hi) ? hi : em));
    }
    bad = pass_impl(s, p, dt, wall, uw, um, Tm, NULL, sig_end, gain);
    if (bad == (size_t)-1)
        rates_impl(s, u0, e0, dt);
    return bad;
}

ew_status
ew_sv_viscous_reserve(ew_sv_state *s, size_t len)
{
    double **a[2] = {&s->nsu, &s->nse};
    size_t k;

    for (k = 0; k < 2; k++) {
        double *q = realloc(*a[k], len * sizeof(double));
        if (q == NULL)
            return EW_ENOMEM;
        *a[k] = q;
    }
    return EW_SUCCESS;
}

void
ew_sv_viscous_release(ew_sv_state *s)
{
    free(s->nsu);
    free(s->nse);
    s->nsu = s->nse = NULL;
    s->ns_hist_n = 0;
    s->ns_hist_dt = 0.0;
}

/* (V13) The first-order cooling zeta_U div u of the dense gas over the
   hydrodynamic step just taken: de/dt = -zeta_U e div u with div u =
   d ln V/dt, integrated exactly at fixed zeta_U, e' = e (Vn/V)^zeta_U (Vn
   the volume before the step, V after it; zeta_U at the mean density).
   P and C follow in energy_impl.  Returns the energy removed, sum dh
   (e - e'), for the ledger. */
static double
zeta_u_impl(ew_sv_state *s, const ew_sv_params *p)
{
    ew_transport tr;
    double loss = 0.0;
    size_t i;

    if (p->gas.e == 1.0)
        return 0.0;                 /* zeta_U = 0 exactly */
    for (i = 0; i < s->n; i++) {
        const double r = s->V[i] / s->Vn[i];
        double e1;
        if (r == 1.0)
            continue;
        ew_transport_dense_unchecked(
            p->gas.e, fmin(p->phi0 * 2.0 / (s->V[i] + s->Vn[i]), VISCOUS_PHI_TOP),
            p->gas.g0_form, &tr, NULL);
        e1 = s->e[i] * exp(-tr.zeta_u * log(r));
        loss += s->dh[i] * (s->e[i] - e1);
        s->e[i] = e1;
    }
    return loss;
}

double
ew_sv_viscous_wall_stress(const ew_sv_state *s, const ew_sv_params *p,
                          double uw)
{
    const size_t n = s->n;
    double T, A, du;

    if (!p->ns || n == 0)
        return 0.0;
    /* the wall term of faces_impl at the state of the last cell (V11) */
    {
        double Ac[3];
        const double Z = dense_coef_impl(p, s->rho[n - 1], Ac);
        T = p->ggm1 * s->e[n - 1];
        A = Ac[0] * sqrt(T) * s->rho[n - 1] / (s->hf[n] - s->h[n - 1]);
        du = s->u[n - 1] - uw;
        return -A * limit_impl(A * du, Z * s->rho[n - 1] * T * p->igamma,
                               p->ns_ilim) * du;
    }
}

void
ew_sv_viscous_cooling(ew_solver_workspace *w)
{
    if (w->par.ns && w->par.dense && w->st.n != 0)
        w->run.dissipated += zeta_u_impl(&w->st, &w->par);
}

ew_status
ew_sv_viscous_step(ew_solver_workspace *w, double dt)
{
    ew_sv_state *s = &w->st;
    const ew_sv_params *p = &w->par;
    /* a plate is a wall while in contact at the step's end (V11) */
    const int plate = p->bottom == EW_BOTTOM_PLATE && s->pl.contact;
    const int wall[2] = {0, ew_sv_at_bottom(s, p)
                            && (p->bottom == EW_BOTTOM_WALL || plate)};
    const double uw = (wall[1] && plate) ? ew_sv_plate_velocity(w) : 0.0;
    double sig_end[2], gain = 0.0;
    size_t bad;

    if (!p->ns || s->n == 0 || dt == 0.0)
        return EW_SUCCESS;
    /* (V14): one pass once a step's rates are known (the locked gas off
       the plate), else the two of transport_impl */
    if (s->ns_hist_on && s->ns_hist_dt > 0.0) {
        bad = transport_extrap_impl(s, p, dt, wall, uw, sig_end, &gain);
    } else {
        bad = transport_impl(s, p, dt, wall, uw, sig_end, &gain);
        if (bad == (size_t)-1 && s->ns_hist_on)
            rates_impl(s, s->Vn, s->en, dt);    /* Vn, en: the state before */
    }
    w->run.wall_impulse -= dt * sig_end[1];
    if (plate)
        s->pl.injected += dt * sig_end[1] * uw;     /* its work (V11) */
    w->run.dissipated -= gain;      /* the ledger's share of (V9) */
    if (bad != (size_t)-1) {
        ew_sv_fail(w, "non-physical state after the transport step", bad,
                   w->run.t + dt);
        return EW_ENONPHYS;
    }
    return EW_SUCCESS;
}

/* ------------------------------------------------------------------------ */
/* The box: a test geometry for the transport terms                         */
/* ------------------------------------------------------------------------ */

/* Mirror cells on each side of the box in the hyperbolic step: the MUSCL
   slopes of the cells next to a wall reach two cells out. */
#define BOX_GHOSTS 3

/* The mirror ghosts of the box of n cells behind BOX_GHOSTS ghosts, and
   the extra ghost cell N = n + 2 BOX_GHOSTS of the state; Pf = P (no
   sink). */
static void
box_ghosts_impl(ew_sv_state *s, size_t n)
{
    const size_t G = BOX_GHOSTS, N = n + 2 * BOX_GHOSTS;
    size_t j, i;

    for (j = 0; j <= 2 * G; j++) {
        /* j < G: the left ghosts; else the right ones and cell N */
        const size_t dst = (j < G) ? G - 1 - j : G + n + (j - G);
        const size_t src = (j < G) ? G + j
                           : G + n - 1 - ((j - G < G) ? j - G : G - 1);
        s->V[dst] = s->V[src];
        s->e[dst] = s->e[src];
        s->u[dst] = -s->u[src];
        s->rho[dst] = s->rho[src];
        s->P[dst] = s->P[src];
        s->C[dst] = s->C[src];
    }
    for (i = 0; i <= N; i++)
        s->Pf[i] = s->P[i];
}

/* The cells of the box proper as a state of n cells (the arrays the
   transport step reads and writes, offset past the ghosts). */
static ew_sv_state
box_view_impl(const ew_sv_state *s, size_t n)
{
    const size_t G = BOX_GHOSTS;
    ew_sv_state v = *s;
    v.n = n;
    v.V += G; v.u += G; v.e += G; v.rho += G; v.P += G; v.C += G;
    v.h += G; v.hf += G; v.dh += G; v.idh += G; v.gL += G;
    return v;
}

/* The transport step of the box proper over dt between its walls (none
   without transport or for dt = 0).  0, or -1 if a cell of the box is not
   physical. */
static int
box_transport_impl(ew_solver_workspace *w, size_t n, double dt)
{
    const int wall[2] = {1, 1};
    ew_sv_state v = box_view_impl(&w->st, n);
    double sig[2], gain;
    size_t i;

    if (!w->par.ns || dt == 0.0)
        return 0;
    if (transport_impl(&v, &w->par, dt, wall, 0.0, sig, &gain) != (size_t)-1)
        return -1;
    for (i = 0; i < n; i++)
        if (!(v.V[i] > 0.0 && v.e[i] > 0.0 && v.e[i] < HUGE_VAL
              && fabs(v.u[i]) < HUGE_VAL))
            return -1;
    return 0;
}

/* One step of the box: the transport step over dtv, then the hyperbolic
   step of the scheme over dt on all cells (the ghosts' own updates are
   discarded).  ew_solver_box passes dtv = the mean of this dt and the one
   before (dt/2 for the first step) and ends with a transport step over
   the last dt/2: the symmetric (Strang) splitting of the solver
   (driver.c), whose state carries no first-order offset (docs/solver.md,
   section 12.7, "The heat modes").  0, or -1 if a cell of the box is not
   physical. */
static int
box_step_impl(ew_solver_workspace *w, size_t n, double dtv, double dt)
{
    ew_sv_state *s = &w->st;
    const ew_sv_params *p = &w->par;
    const ew_sv_faces q = ew_sv_faces_of(s);
    ew_sv_rp_count count = {0, 0, 0};
    ew_sv_state v;
    double fix_sum;
    size_t cells, i, N = s->n;

    if (box_transport_impl(w, n, dtv) != 0)
        return -1;
    box_ghosts_impl(s, n);
    w->reconstruct(s, p, dt);
    if (w->riemann(p, &q, 1, N, &count) != 0)
        return -1;
    s->us[0] = s->ps[0] = s->pu[0] = 0.0;
    s->us[N] = s->ps[N] = s->pu[N] = 0.0;
    (void)ew_sv_update(s, p, dt, &fix_sum, &cells);
    ew_sv_update_commit(s);
    v = box_view_impl(s, n);
    for (i = 0; i < n; i++)
        if (!(v.V[i] > 0.0 && v.e[i] > 0.0 && v.e[i] < HUGE_VAL
              && fabs(v.u[i]) < HUGE_VAL))
            return -1;
    return 0;
}

/* The box's input: n >= 4 cells within EW_SOLVER_MAX_CELLS, dh > 0, t >= 0
   finite, states finite with rho, P > 0. */
static int
box_input_ok_impl(size_t n, double dh, double t, const double *rho,
                  const double *u, const double *P)
{
    size_t i;

    if (rho == NULL || u == NULL || P == NULL || n < 4
        || n > EW_SOLVER_MAX_CELLS - 2 * BOX_GHOSTS
        || !(dh > 0.0 && dh < HUGE_VAL) || !(t >= 0.0 && t < HUGE_VAL)
        || !(dh * (double)(n + 2 * BOX_GHOSTS) <= EW_SOLVER_MAX_LAYER))
        return 0;
    for (i = 0; i < n; i++)
        if (!(rho[i] > 0.0 && rho[i] < HUGE_VAL && P[i] > 0.0
              && P[i] < HUGE_VAL && fabs(u[i]) < HUGE_VAL))
            return 0;
    return 1;
}

ew_status
ew_solver_box(const ew_solver_config *c, size_t n, double dh, double t,
              double *rho, double *u, double *P, size_t *steps)
{
    const size_t G = BOX_GHOSTS;
    ew_solver_config cc;
    ew_solver_workspace *w;
    ew_sv_state *s;
    double time = 0.0, t_alloc, dt_prev = 0.0;
    size_t i, k = 0;
    ew_status st;

    if (c == NULL || !box_input_ok_impl(n, dh, t, rho, u, P))
        return (c == NULL) ? EW_EINVAL : EW_EDOM;
    if (ew_sv_relax_on(c))
        return EW_EDOM;     /* the box has no exchange step */
    cc = *c;
    cc.delta = 0.0;
    cc.mesh = EW_MESH_UNIFORM;
    cc.cells = n + 2 * G;
    cc.layer = dh * (double)(n + 2 * G);
    cc.bottom = EW_BOTTOM_WALL;
    cc.t0 = 0.0;
    cc.gravity = 0.0;
    cc.initial = EW_INITIAL_UNIFORM;
    /* the dense gas keeps its solid fraction: every cell below packing */
    for (i = 0; i < n; i++)
        if (!(c->solid_fraction * rho[i] < EW_SOLID_FRACTION_MAX))
            return EW_EDOM;
    t_alloc = 2.0 * cc.layer;     /* the mesh spans the layer: faces L i/N */
    w = ew_solver_alloc(&cc, &t_alloc, 1, &st);
    if (w == NULL)
        return st;
    s = &w->st;
    s->n = cc.cells;
    s->edge = 0;
    for (i = 0; i < n; i++) {
        const size_t j = G + i;
        s->rho[j] = rho[i];
        s->V[j] = 1.0 / rho[i];
        s->u[j] = u[i];
        s->P[j] = P[i];
        s->e[j] = P[i] * s->V[j] / w->par.ggm1;
        s->C[j] = sqrt(rho[i] * P[i]);
        if (w->par.dense) {
            /* (D2): T = P/(rho Z), e = T/(gamma (gamma - 1)) */
            double Z, K, G;
            (void)ew_dense_factors(&w->par.gas, w->par.phi0 * rho[i], &Z, &K, &G);
            s->e[j] /= Z;
            ew_sv_eos_state(&w->par, rho[i], s->e[j], &s->P[j], &s->C[j]);
        }
    }
    st = EW_SUCCESS;
    while (time < t && st == EW_SUCCESS) {
        const double m = ew_sv_cfl_max(s, &w->par, G, G + n);
        double dt = (m > 0.0) ? cc.cfl / m : t - time;
        if (dt >= t - time)
            dt = t - time;
        else if (dt > 0.5 * (t - time))
            dt = 0.5 * (t - time);
        if (cc.max_steps != 0 && k >= cc.max_steps)
            st = EW_EMAXITER;
        else if (box_step_impl(w, n, 0.5 * (dt_prev + dt), dt) != 0)
            st = EW_ENONPHYS;
        time = (dt == t - time) ? t : time + dt;
        dt_prev = dt;
        k++;
    }
    if (st == EW_SUCCESS && box_transport_impl(w, n, 0.5 * dt_prev) != 0)
        st = EW_ENONPHYS;
    for (i = 0; i < n && st == EW_SUCCESS; i++) {
        rho[i] = s->rho[G + i];
        u[i] = s->u[G + i];
        P[i] = s->P[G + i];
    }
    if (steps != NULL)
        *steps = k;
    ew_solver_free(w);
    return st;
}
