/*
 * eos_riemann.c -- the exact Riemann problem of the dense (Enskog) gas at
 * delta = 0, and the solver's scheme run on it (a shock tube).
 *
 * Variables and units are the solver's (solver/eos.c): the Lagrangian mass
 * coordinate h, V = 1/rho, u, P in units of the dilute P_0 and p = P/gamma,
 *     V_t - u_h = 0,   u_t + p_h = 0,   (e + u^2/2)_t + (p u)_h = 0,
 *     e = T/(gamma (gamma - 1)),  P = rho T Z(phi),  phi = phi0 rho     (D2)
 * with the closure of closure/dense.c.  The problem: the state L for
 * h < 0, R for h > 0 at t = 0; the solution depends on xi = h/t.  As for
 * any convex equation of state (Colella & Glaz, J. Comput. Phys. 59, 1985;
 * Toro, "Riemann solvers and numerical methods", 3rd ed., ch. 4), a wave
 * of each family separates side K from its star state (P*, u*):
 *   u* = u_L - f_L(P*) = u_R + f_R(P*),
 *   f_K(P) = int_{rho_K}^{rho} (c/rho') drho'  along K's isentrope (D4),
 *            rho from P = rho T Z (a rarefaction, P <= P_K);
 *   f_K(P) = sqrt((p - p_K)(V_K - V))  on K's Hugoniot
 *            e(V, P) - e_K = (p + p_K)(V_K - V)/2 (a shock, P > P_K),
 * with c^2 = T K (D5).  The Hugoniot is solved for V by Brent's method,
 * the isentrope for rho, and f_L + f_R + u_R - u_L = 0 (increasing in P*)
 * for ln P*.  The rarefaction's integral is GSL QAGS in ln rho to 1e-13
 * (split at Torquato's kink).  In h the shock of side K moves at -+m_K,
 * m_K^2 = (p* - p_K)/(V_K - V*); a fan from -+C_K to -+C*_K, C = rho c
 * the Lagrangian sound speed, with C(rho) = |xi| inside; the contact
 * stays at xi = 0.
 *
 * ew_dense_tube_run runs the solver's scheme for the dense gas (the
 * MUSCL-Hancock reconstruction with the MC limiter, the acoustic Riemann
 * solver with its fallbacks, the conservative update with the dual-energy
 * switch: reconstruct.c, eos.c, update.c) on a uniform mesh of h in
 * [-1, 1] (an even number of cells, so that h = 0 is a face) with the two
 * states as the ghosts at its ends, at delta = 0.  It
 * is the solver's own kernels without its vacuum edge and growing active
 * region, which a half space that starts at rest does not need to cross a
 * shock; it serves the shock-tube test (docs/solver.md, "The dense gas").
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "solver/solver_internal.h"

#define EW_TUBE_QUAD_LIMIT 100
#define EW_TUBE_QUAD_EPSREL 1e-13
#define EW_TUBE_ROOT_MAXITER 200
/* the tube's Courant number and the part of [-1, 1] the waves may reach */
#define EW_TUBE_CFL 0.8
#define EW_TUBE_REACH 0.9

/* One side of the problem: its state and what its wave curves need. */
typedef struct {
    const ew_dense_gas *gas;
    double phi0;
    double rho, u, P, T, V, e, GK;  /* GK = G(phi0 rho_K)                  */
    double target;                  /* the P or C a root search aims at     */
    gsl_integration_workspace *w;
    int gsl_status;
} side_impl;

static double
factors_impl(const side_impl *k, double rho, double *Z, double *K, double *G)
{
    return ew_dense_factors(k->gas, k->phi0 * rho, Z, K, G);
}

static int
state_ok_impl(const ew_dense_state *s, double phi0)
{
    return s->rho > 0.0 && s->P > 0.0 && isfinite(s->P) && isfinite(s->u)
           && phi0 * s->rho < EW_SOLID_FRACTION_MAX;
}

static void
side_init_impl(side_impl *k, const ew_dense_tube *tube, const ew_dense_state *s,
               gsl_integration_workspace *w)
{
    double Z, K;
    k->gas = &tube->gas;
    k->phi0 = tube->phi0;
    k->rho = s->rho;
    k->u = s->u;
    k->P = s->P;
    factors_impl(k, s->rho, &Z, &K, &k->GK);
    k->T = s->P / (s->rho * Z);
    k->V = 1.0 / s->rho;
    k->e = k->T / (tube->gas.gamma * (tube->gas.gamma - 1.0));
    k->w = w;
    k->gsl_status = GSL_SUCCESS;
}

/* T on side K's isentrope at rho (D4), with Z and K there. */
static double
iso_T_impl(const side_impl *k, double rho, double *Z, double *K)
{
    const double gm1 = k->gas->gamma - 1.0;
    double G;
    factors_impl(k, rho, Z, K, &G);
    return k->T * pow(rho / k->rho, gm1)
           * exp(gm1 * 2.0 * (1.0 + k->gas->e) * (G - k->GK));
}

/* c = sqrt(T K) at rho = exp(x): the integrand of f_K in ln rho. */
static double
iso_c_impl(double x, void *vp)
{
    const side_impl *k = vp;
    double Z, K;
    const double T = iso_T_impl(k, exp(x), &Z, &K);
    return sqrt(T * K);
}

/* int_{rho_a}^{rho_b} c/rho drho on K's isentrope, split at the kink. */
static double
iso_integral_impl(side_impl *k, double ra, double rb)
{
    gsl_function F = {iso_c_impl, k};
    double lo = fmin(ra, rb), hi = fmax(ra, rb), sum = 0.0, v, err;
    const double rf = EW_PHI_FREEZING / k->phi0;
    double cut[3];
    int n = 0, j, s;
    cut[n++] = lo;
    if (k->gas->g0_form == EW_G0_TORQUATO && lo < rf && rf < hi)
        cut[n++] = rf;
    cut[n++] = hi;
    for (j = 0; j + 1 < n; j++) {
        if (!(cut[j + 1] > cut[j]))
            continue;
        s = gsl_integration_qags(&F, log(cut[j]), log(cut[j + 1]), 0.0,
                                 EW_TUBE_QUAD_EPSREL, EW_TUBE_QUAD_LIMIT,
                                 k->w, &v, &err);
        if (s != GSL_SUCCESS && k->gsl_status == GSL_SUCCESS)
            k->gsl_status = s;
        sum += v;
    }
    return rb >= ra ? sum : -sum;
}

/* ln(P(rho)/target) on K's isentrope. */
static double
iso_P_root_impl(double rho, void *vp)
{
    const side_impl *k = vp;
    double Z, K;
    const double T = iso_T_impl(k, rho, &Z, &K);
    return log(rho * T * Z / k->target);
}

/* C(rho) - target on K's isentrope, C = rho sqrt(T K). */
static double
iso_C_root_impl(double rho, void *vp)
{
    const side_impl *k = vp;
    double Z, K;
    const double T = iso_T_impl(k, rho, &Z, &K);
    return rho * sqrt(T * K) - k->target;
}

/* e(V, P) - e_K - (p + p_K)(V_K - V)/2: the Hugoniot of K at P. */
static double
hugoniot_impl(double V, void *vp)
{
    const side_impl *k = vp;
    const double g = k->gas->gamma;
    double Z, K, G;
    factors_impl(k, 1.0 / V, &Z, &K, &G);
    return k->target * V / (g * (g - 1.0) * Z) - k->e
           - 0.5 * (k->target + k->P) / g * (k->V - V);
}

/* f_K(P) and the star density on K's side. */
static ew_status
wave_impl(side_impl *k, double P, double *f, double *rho)
{
    ew_bracket br;
    ew_status st;
    *f = *rho = NAN;
    k->target = P;
    if (P <= k->P) {            /* rarefaction: P(rho) >= P_K rho/rho_K */
        double lo = k->rho * (P / k->P);
        if (P == k->P) {
            *f = 0.0;
            *rho = k->rho;
            return EW_SUCCESS;
        }
        st = ew_brent(iso_P_root_impl, k, lo, k->rho, 4.0 * DBL_EPSILON,
                      EW_TUBE_ROOT_MAXITER, &br);
        if (st != EW_SUCCESS)
            return st;
        *rho = br.root;
        *f = iso_integral_impl(k, k->rho, br.root);
    } else {                    /* shock: V in (phi0/phi_max, V_K) */
        const double Vmin = k->phi0 / EW_SOLID_FRACTION_MAX * (1.0 + 1e-12);
        const double lo = fmax(Vmin, 1e-300);
        if (hugoniot_impl(lo, k) >= 0.0)
            return EW_EDOM;     /* compressed beyond close packing */
        st = ew_brent(hugoniot_impl, k, lo, k->V, 4.0 * DBL_EPSILON,
                      EW_TUBE_ROOT_MAXITER, &br);
        if (st != EW_SUCCESS)
            return st;
        *rho = 1.0 / br.root;
        *f = sqrt((P - k->P) / k->gas->gamma * (k->V - br.root));
    }
    return k->gsl_status == GSL_SUCCESS ? EW_SUCCESS : ew_from_gsl(k->gsl_status);
}

typedef struct {
    side_impl L, R;
    ew_status st;
} pair_impl;

/* f_L + f_R + u_R - u_L at P = exp(x) (increasing). */
static double
star_root_impl(double x, void *vp)
{
    pair_impl *q = vp;
    double fL, fR, r;
    ew_status a = wave_impl(&q->L, exp(x), &fL, &r);
    ew_status b = wave_impl(&q->R, exp(x), &fR, &r);
    if (a != EW_SUCCESS || b != EW_SUCCESS) {
        if (q->st == EW_SUCCESS)
            q->st = a != EW_SUCCESS ? a : b;
        return x > log(fmax(q->L.P, q->R.P)) ? 1.0 : -1.0;
    }
    return fL + fR + q->R.u - q->L.u;
}

/* The Lagrangian sound speed of K's isentrope at rho. */
static double
lagrangian_c_impl(const side_impl *k, double rho)
{
    double Z, K;
    const double T = iso_T_impl(k, rho, &Z, &K);
    return rho * sqrt(T * K);
}

static ew_status
star_impl(pair_impl *q, ew_dense_tube_star *s)
{
    ew_bracket br;
    double lo = log(fmin(q->L.P, q->R.P)), hi = log(fmax(q->L.P, q->R.P));
    double fL, fR;
    ew_status st;
    int k;
    q->st = EW_SUCCESS;
    for (k = 0; k < 60 && star_root_impl(lo, q) > 0.0; k++)
        lo -= 2.0;                       /* toward vacuum (not reached) */
    for (k = 0; k < 60 && star_root_impl(hi, q) < 0.0; k++)
        hi += 1.0;
    if (q->st == EW_SUCCESS
        && !(star_root_impl(lo, q) <= 0.0 && star_root_impl(hi, q) >= 0.0)
        && q->st == EW_SUCCESS)
        return EW_EDOM;                  /* vacuum between the sides */
    if (q->st != EW_SUCCESS)
        return q->st;
    st = ew_brent(star_root_impl, q, lo, hi, 4.0 * DBL_EPSILON,
                  EW_TUBE_ROOT_MAXITER, &br);
    if (q->st != EW_SUCCESS)
        st = q->st;         /* an inner failure first (EW_ENOMEM) */
    s->P = exp(br.root);
    if (st == EW_SUCCESS)
        st = wave_impl(&q->L, s->P, &fL, &s->rhoL);
    if (st == EW_SUCCESS)
        st = wave_impl(&q->R, s->P, &fR, &s->rhoR);
    if (st != EW_SUCCESS)
        return st;
    s->u = 0.5 * ((q->L.u - fL) + (q->R.u + fR));
    /* the waves' ends in xi = h/t: [0] the outer (head), [1] the inner */
    if (s->P > q->L.P) {
        s->wL[0] = s->wL[1] = -sqrt((s->P - q->L.P) / q->L.gas->gamma
                                    / (q->L.V - 1.0 / s->rhoL));
    } else {
        s->wL[0] = -lagrangian_c_impl(&q->L, q->L.rho);
        s->wL[1] = -lagrangian_c_impl(&q->L, s->rhoL);
    }
    if (s->P > q->R.P) {
        s->wR[0] = s->wR[1] = sqrt((s->P - q->R.P) / q->R.gas->gamma
                                   / (q->R.V - 1.0 / s->rhoR));
    } else {
        s->wR[0] = lagrangian_c_impl(&q->R, q->R.rho);
        s->wR[1] = lagrangian_c_impl(&q->R, s->rhoR);
    }
    return EW_SUCCESS;
}

static ew_status
pair_init_impl(pair_impl *q, const ew_dense_tube *tube)
{
    gsl_integration_workspace *w;
    if (tube == NULL)
        return EW_EINVAL;
    if (!ew_dense_gas_ok(&tube->gas) || !(tube->phi0 > 0.0
        && tube->phi0 < EW_SOLID_FRACTION_MAX)
        || !state_ok_impl(&tube->left, tube->phi0)
        || !state_ok_impl(&tube->right, tube->phi0))
        return EW_EDOM;
    w = gsl_integration_workspace_alloc(EW_TUBE_QUAD_LIMIT);
    if (w == NULL)
        return EW_ENOMEM;
    side_init_impl(&q->L, tube, &tube->left, w);
    side_init_impl(&q->R, tube, &tube->right, w);
    return EW_SUCCESS;
}

ew_status
ew_dense_riemann_star(const ew_dense_tube *tube, ew_dense_tube_star *star)
{
    pair_impl q;
    ew_status st;
    if (star == NULL)
        return EW_EINVAL;
    star->P = star->u = star->rhoL = star->rhoR = NAN;
    star->wL[0] = star->wL[1] = star->wR[0] = star->wR[1] = NAN;
    st = pair_init_impl(&q, tube);
    if (st != EW_SUCCESS)
        return st;
    st = star_impl(&q, star);
    gsl_integration_workspace_free(q.L.w);
    if (st != EW_SUCCESS) {
        star->P = star->u = star->rhoL = star->rhoR = NAN;
        star->wL[0] = star->wL[1] = star->wR[0] = star->wR[1] = NAN;
    }
    return st;
}

/* The state at xi on side K (sign -1: left, +1: right) of the star. */
static ew_status
sample_side_impl(side_impl *k, double sign, const ew_dense_tube_star *s,
                 const double wv[2], double rho_star, double xi,
                 ew_dense_state *out)
{
    const double a = sign * xi;          /* distance outward, > 0 */
    ew_bracket br;
    ew_status st;
    double Z, K, T;
    if (a >= sign * wv[0]) {             /* ahead of the wave */
        out->rho = k->rho;
        out->u = k->u;
        out->P = k->P;
        return EW_SUCCESS;
    }
    if (a <= sign * wv[1]) {             /* the star state */
        out->rho = rho_star;
        out->u = s->u;
        out->P = s->P;
        return EW_SUCCESS;
    }
    k->target = a;                       /* inside the fan: C(rho) = |xi| */
    st = ew_brent(iso_C_root_impl, k, rho_star, k->rho, 4.0 * DBL_EPSILON,
                  EW_TUBE_ROOT_MAXITER, &br);
    if (st != EW_SUCCESS)
        return st;
    T = iso_T_impl(k, br.root, &Z, &K);
    out->rho = br.root;
    out->P = br.root * T * Z;
    out->u = k->u + sign * iso_integral_impl(k, k->rho, br.root);
    return k->gsl_status == GSL_SUCCESS ? EW_SUCCESS : ew_from_gsl(k->gsl_status);
}

ew_status
ew_dense_riemann_sample(const ew_dense_tube *tube,
                        const ew_dense_tube_star *star, double xi,
                        double *rho, double *u, double *P)
{
    ew_dense_state o = {NAN, NAN, NAN}, *out = &o;
    pair_impl q;
    ew_status st;
    if (star == NULL || rho == NULL || u == NULL || P == NULL)
        return EW_EINVAL;
    *rho = *u = *P = NAN;
    if (isnan(xi))
        return EW_EDOM;
    st = pair_init_impl(&q, tube);
    if (st != EW_SUCCESS)
        return st;
    if (xi < 0.0)
        st = sample_side_impl(&q.L, -1.0, star, star->wL, star->rhoL, xi, out);
    else
        st = sample_side_impl(&q.R, 1.0, star, star->wR, star->rhoR, xi, out);
    gsl_integration_workspace_free(q.L.w);
    if (st == EW_SUCCESS) {
        *rho = o.rho;
        *u = o.u;
        *P = o.P;
    }
    return st;
}

/* ---- the scheme on the tube -------------------------------------------- */

/* The arrays of the state, in one block of EW_SOLVER_WORKSPACE_ARRAYS
   arrays of n + 4 doubles (the ghosts included). */
static double *
tube_arrays_impl(ew_sv_state *s, size_t n)
{
    double **list[EW_SOLVER_WORKSPACE_ARRAYS];
    const size_t m = EW_SOLVER_WORKSPACE_ARRAYS, len = n + 4;
    double *block;
    size_t k;

    ew_sv_state_arrays(s, list);        /* the workspace's own list */
    if (len > ((size_t)-1) / sizeof(double) / m)
        return NULL;
    block = calloc(m * len, sizeof(double));
    if (block == NULL)
        return NULL;
    for (k = 0; k < m; k++)
        *list[k] = block + k * len;
    s->cap = n;
    s->n = n;
    s->edge = 0;
    return block;
}

/* Cell i (or a ghost) to the state st: V, u, e and rho, P, C, Pf. */
static void
tube_cell_impl(ew_sv_state *s, const ew_sv_params *p, size_t i,
               const ew_dense_state *st)
{
    double Z, K, G;
    ew_dense_factors(&p->gas, p->phi0 * st->rho, &Z, &K, &G);
    s->V[i] = 1.0 / st->rho;
    s->u[i] = st->u;
    s->e[i] = st->P / (st->rho * Z) / p->ggm1;
    s->rho[i] = st->rho;
    ew_sv_eos_state(p, st->rho, s->e[i], &s->P[i], &s->C[i]);
    s->Pf[i] = s->P[i];
}

/* One step over dt: the ghost n is R, face 0 and face n carry the
   fluxes of L and R (the waves do not reach them). */
static ew_status
tube_step_impl(ew_sv_state *s, const ew_sv_params *p, const ew_dense_tube *tube,
               ew_sv_reconstruct_fn rec, ew_sv_riemann_fn rp, double dt)
{
    const ew_sv_faces q = ew_sv_faces_of(s);
    ew_sv_rp_count count = {0, 0, 0};
    const size_t n = s->n;
    double fix;
    size_t cells, i;
    tube_cell_impl(s, p, n, &tube->right);
    rec(s, p, dt);
    if (rp(p, &q, 1, n, &count) != 0)
        return EW_ENONPHYS;
    s->us[0] = tube->left.u;
    s->ps[0] = tube->left.P * p->igamma;
    s->pu[0] = s->ps[0] * s->us[0];
    s->us[n] = tube->right.u;
    s->ps[n] = tube->right.P * p->igamma;
    s->pu[n] = s->ps[n] * s->us[n];
    if (ew_sv_update(s, p, dt, &fix, &cells) != 0)
        return EW_ENONPHYS;
    ew_sv_update_commit(s);
    for (i = 0; i < n; i++)
        s->Pf[i] = s->P[i];
    return EW_SUCCESS;
}

/* The parameters of the tube: the solver's for its configuration, on the
   uniform mesh of [0, 2] (h - 1 in [-1, 1]). */
static void
tube_params_impl(ew_sv_params *p, const ew_dense_tube *tube, size_t cells,
                 double t)
{
    ew_solver_config c;
    ew_solver_config_init(&c, tube->gas.gamma, 0.0);
    c.cells = cells;
    c.mesh = EW_MESH_UNIFORM;
    c.grading = 1.0;
    c.solid_fraction = tube->phi0;
    c.restitution = tube->gas.e;
    c.g0_form = tube->gas.g0_form;
    ew_sv_params_init(p, &c, t);
    p->H_design = 2.0;
}

ew_status
ew_dense_tube_run(const ew_dense_tube *tube, size_t cells, double t,
                  double *rho, double *u, double *P)
{
    ew_dense_tube_star star;
    ew_sv_params p;
    ew_sv_state s;
    double *block, now = 0.0, reach;
    ew_status st;
    size_t i;

    if (rho == NULL || u == NULL || P == NULL)
        return EW_EINVAL;
    for (i = 0; i < cells && cells <= EW_SOLVER_MAX_CELLS; i++)
        rho[i] = u[i] = P[i] = NAN;
    if (cells < 4 || cells > EW_SOLVER_MAX_CELLS || cells % 2 != 0
        || !(t > 0.0 && t < HUGE_VAL))
        return EW_EDOM;
    st = ew_dense_riemann_star(tube, &star);
    if (st != EW_SUCCESS)
        return st;
    reach = fmax(-star.wL[0], star.wR[0]) * t;
    if (!(reach < EW_TUBE_REACH))
        return EW_EDOM;                  /* the waves would reach the ends */
    tube_params_impl(&p, tube, cells, t);
    block = tube_arrays_impl(&s, cells);
    if (block == NULL)
        return EW_ENOMEM;
    ew_sv_mesh_fill(&s, &p, 0, cells);
    for (i = 0; i < cells; i++)
        tube_cell_impl(&s, &p, i, 2 * i < cells ? &tube->left : &tube->right);
    while (now < t && st == EW_SUCCESS) {
        const double m = ew_sv_cfl_max(&s, &p, 0, cells);
        double dt = m > 0.0 ? EW_TUBE_CFL / m : t - now;
        if (dt >= t - now)
            dt = t - now;
        else if (dt > 0.5 * (t - now))
            dt = 0.5 * (t - now);
        st = tube_step_impl(&s, &p, tube, ew_sv_reconstruct_select_dense(
                                2, EW_LIMITER_MC),
                            ew_sv_eos_riemann_select(EW_RIEMANN_ACOUSTIC), dt);
        now = (dt == t - now) ? t : now + dt;
    }
    for (i = 0; i < cells; i++) {
        rho[i] = st == EW_SUCCESS ? s.rho[i] : NAN;
        u[i] = st == EW_SUCCESS ? s.u[i] : NAN;
        P[i] = st == EW_SUCCESS ? s.P[i] : NAN;
    }
    free(block);
    return st;
}
