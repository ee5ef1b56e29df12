

/*
 * reconstruct.c -- face states for the Riemann problems.
 *
 * Interchangeable reconstructions with one signature (ew_sv_reconstruct_fn),
 * chosen once per run by ew_sv_reconstruct_select:
 *   order 1: donor cell, the face states are the cell values;
 *   order 2: MUSCL-Hancock (van Leer 1984; Toro, "Riemann solvers and
 *            numerical methods", section 14.4) in the Lagrangian primitive
 *            variables (rho, u, P), with a limiter compiled into the loop
 *            (MC, minmod or van Leer) so that no branch on the choice
 *            remains in the loop.
 *
 * The pressure reconstructed is Pf, the pressure fed to the hydro step
 * (solver/source.c).  Slopes are derivatives in h on the non-uniform grid
 * (solver/mesh.c).  Cell 0 borders the vacuum and has no left neighbour.
 * Until the fan covers it, its slopes are zero.  After that it is given
 * the profile the exact solution has at a vacuum edge, for every delta:
 * the leading term of the tail solution (14), (16) is (13) in h/t, so
 * V ~ h^(-2/(gamma+1)), u + U ~ h^((gamma-1)/(gamma+1)) with U = 2/(gamma-1)
 * the exact front velocity, and P ~ h^(2 gamma/(gamma+1)).  A linear or
 * constant representation of these powers over [0, h_1] is wrong by an
 * O(1) factor at face 1 at every resolution (the graded mesh shows cell 0
 * the same self-similar piece of the profile at every N), and the strong
 * rarefaction this puts at face 1 heats cell 1 step after step: its
 * entropy grew 10-100 fold and pushed cell 0 beyond the escape speed
 * (docs/solver.md).
 *
 * Positivity.  The limited face values lie between the neighbouring cell
 * values, so they are positive.  The Hancock half step uses the Lagrangian
 * primitive equations
 *     rho_t = -rho^2 u_h,  u_t = -(1/gamma) P_h,  P_t = -gamma rho P u_h,
 * whose exact solution over dt/2 at the cell's compression x = (dt/2) rho u_h
 * multiplies rho by 1/(1 + x) and P by (1 + x)^-gamma.  Both factors are
 * replaced by the rational forms (1 + m(-x))/(1 + m(x)) and
 * (1 + gamma m(-x))/(1 + gamma m(x)), m(x) = max(x, 0): equal to them to
 * O(x^2) = O(dt^2), as the predictor needs, and positive for any x, so the
 * predicted face states are positive without floors.  They are applied to
 * the face values, which differs from the textbook additive predictor by
 * O(dt dh) only.
 */
#include <math.h>

#include "solver/solver_internal.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define EW_SV_SSE2 1
#else
#define EW_SV_SSE2 0
#endif


/* min and max as compare-and-select: inlined (fmin/fmax are libm calls
   at -O2 on x86-64 because of their NaN rules, which no caller here
   needs: a NaN state is reported by the physical check of the update). */
static inline double min_impl(double a, double b) { return b < a ? b : a; }
static inline double max_impl(double a, double b) { return b > a ? b : a; }

static inline double
minmod2_impl(double a, double b)
{
    if (a * b <= 0.0)
        return 0.0;
    return (a > 0.0) ? min_impl(a, b) : max_impl(a, b);
}

/* all positive: the smallest; all negative: the largest; else 0 --
   without branches. */
static inline double
minmod3_impl(double a, double b, double c)
{
    const double lo = min_impl(a, min_impl(b, c));
    const double hi = max_impl(a, max_impl(b, c));
    return lo > 0.0 ? lo : (hi < 0.0 ? hi : 0.0);
}

/* Limited slope from the one-sided differences dL, dR of cell i. */
static inline double
limit_mc_impl(double dL, double dR, double wL, double wR, double bL, double bR)
{
    return minmod3_impl(wL * dL + wR * dR, bL * dL, bR * dR);
}

static inline double
limit_minmod_impl(double dL, double dR, double wL, double wR, double bL,
                  double bR)
{
    (void)wL; (void)wR; (void)bL; (void)bR;
    return minmod2_impl(dL, dR);
}

static inline double
limit_vanleer_impl(double dL, double dR, double wL, double wR, double bL,
                   double bR)
{
    double hm;
    (void)wL; (void)wR;
    if (dL * dR <= 0.0)
        return 0.0;
    hm = 2.0 * dL * dR / (dL + dR);
    /* keep the face values between the neighbours on a non-uniform grid */
    return minmod3_impl(hm, bL * dL, bR * dR);
}

/* The right face state of cell 0 from the vacuum-edge profile (see the
   top), at t + dt/2.  With beta = 2/(gamma+1), k = (gamma-1)/(gamma+1),
   U = 2/(gamma-1) and b = hf[1], the profile
       V = A h^-beta,   u = -U + B h^k,   P = K' h^(beta gamma)
   has the cell's mean V, mean u and mean internal energy (e = P V/(g(g-1))
   pointwise, so P V ~ h^(2k)); at h = b this gives
       rho_b = rho / (1 - beta),   u_b = -U + (1 + k)(u + U),
       P_b = (1 + 2k) P / (1 - beta),
   with rho = 1/<V>, P = g(g-1) <e>/<V> the cell values (P is the flux
   pressure Pf, which carries the sink's time average).  The half step uses
   the profile's derivatives at b, u_h = k (u_b + U)/b and
   P_h = beta gamma P_b/b, in the positive rational form of the other
   cells. */
static inline void
vacuum_edge_impl(ew_sv_state *restrict s, const ew_sv_params *p, double hdt)
{
    const double g = p->gamma;
    const double beta = 2.0 / (g + 1.0), k = p->gm1 / (g + 1.0);
    const double b = s->hf[1];
    double r = s->rho[0] / (1.0 - beta);
    /* (the front law is s->uf_t = -U, or -U + g t with gravity) */
    double u = s->uf_t + (1.0 + k) * (s->u[0] - s->uf_t);
    double P = (1.0 + 2.0 * k) * s->Pf[0] / (1.0 - beta);
    const double uh = k * (u - s->uf_t) / b, Ph = beta * g * P / b;
    const double x = hdt * r * uh;
    const double xp = max_impl(x, 0.0), xm = max_impl(-x, 0.0);

    r *= (1.0 + xm) / (1.0 + xp);
    P *= (1.0 + g * xm) / (1.0 + g * xp);
    u -= hdt * p->igamma * Ph;
    s->rL[1] = r;
    s->uL[1] = u;
    s->PL[1] = P;
    s->cL[1] = sqrt(r * P);
}

/* The same for the dense gas (solver/eos.c): the face state is that of
   the dense gas's own fan with the cell's mean volume (ew_sv_eos_edge),
   the dilute profile above wherever the cell holds dilute gas only; the
   half step takes the local isentropic exponent Gamma at the face. */
static inline void
vacuum_edge_dense_impl(ew_sv_state *restrict s, const ew_sv_params *p,
                       double hdt)
{
    const double b = s->hf[1];
    double r, u, P, G, ku, kP, uh, Ph, x, xp, xm;

    /* (the front law s->uf_t is -U, or -U + g t with gravity) */
    ew_sv_eos_edge(p, s->V[0], s->u[0], s->uf_t, s->e[0], s->Pf[0] / s->P[0],
                   &r, &u, &P, &G, &ku, &kP);
    uh = ku * (u - s->uf_t) / b;
    Ph = kP * P / b;
    x = hdt * r * uh;
    xp = max_impl(x, 0.0);
    xm = max_impl(-x, 0.0);
    r *= (1.0 + xm) / (1.0 + xp);
    P *= (1.0 + G * xm) / (1.0 + G * xp);
    u -= hdt * p->igamma * Ph;
    s->rL[1] = r;
    s->uL[1] = u;
    s->PL[1] = P;
    s->cL[1] = ew_sv_eos_impedance(p, r, P);
}

static void
reconstruct_donor(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    const size_t n = s->n;
    size_t i;
    (void)p; (void)dt;

    for (i = 0; i < n; i++) {
        s->rR[i] = s->rL[i + 1] = s->rho[i];
        s->uR[i] = s->uL[i + 1] = s->u[i];
        s->PR[i] = s->PL[i + 1] = s->Pf[i];
        s->cR[i] = s->cL[i + 1] = s->C[i];
    }
}

#if EW_SV_SSE2
/* The MC limiter of two cells (limit_mc_impl): min_pd(a, b) is
   a < b ? a : b and max_pd(a, b) a > b ? a : b, so min_impl(x, y) is
   min_pd(y, x).  minmod3 is lo where lo > 0, hi where hi < 0 and +0
   elsewhere; lo > 0 and hi < 0 never hold together (with a NaN argument
   lo and hi are the same value), so the two masked values are OR-ed. */
static inline __m128d
mc_pair_impl(__m128d dL, __m128d dR, __m128d wL, __m128d wR, __m128d bL,
             __m128d bR)
{
    const __m128d zero = _mm_setzero_pd();
    const __m128d a = _mm_add_pd(_mm_mul_pd(wL, dL), _mm_mul_pd(wR, dR));
    const __m128d b = _mm_mul_pd(bL, dL), c = _mm_mul_pd(bR, dR);
    const __m128d lo = _mm_min_pd(_mm_min_pd(c, b), a);
    const __m128d hi = _mm_max_pd(_mm_max_pd(c, b), a);
    return _mm_or_pd(_mm_and_pd(_mm_cmpgt_pd(lo, zero), lo),
                     _mm_and_pd(_mm_cmplt_pd(hi, zero), hi));
}

/* The one-sided differences of field f at cells i, i+1, limited. */
static inline __m128d
mc_slope_impl(const double *f, const ew_sv_state *s, size_t i)
{
    const __m128d c = _mm_loadu_pd(f + i);
    return mc_pair_impl(
        _mm_mul_pd(_mm_sub_pd(c, _mm_loadu_pd(f + i - 1)),
                   _mm_loadu_pd(s->gL + i)),
        _mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(f + i + 1), c),
                   _mm_loadu_pd(s->gR + i)),
        _mm_loadu_pd(s->wL + i), _mm_loadu_pd(s->wR + i),
        _mm_loadu_pd(s->bL + i), _mm_loadu_pd(s->bR + i));
}

/* Cells 1 .. of muscl_mc_impl two at a time: the operations of the loop
   of EW_MUSCL_HANCOCK without gravity on each cell.  Returns the first
   cell left to the scalar loop. */
static size_t
muscl_mc_pairs_impl(ew_sv_state *s, double hdt, double g, double ig)
{
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    const __m128d hv = _mm_set1_pd(hdt), gv = _mm_set1_pd(g);
    const __m128d nh = _mm_set1_pd(-hdt * ig), sign = _mm_set1_pd(-0.0);
    const size_t n = s->n;
    size_t i;

    for (i = 1; i + 2 <= n; i += 2) {
        const __m128d r = _mm_loadu_pd(s->rho + i), u = _mm_loadu_pd(s->u + i);
        const __m128d P = _mm_loadu_pd(s->Pf + i), C = _mm_loadu_pd(s->C + i);
        const __m128d sr = mc_slope_impl(s->rho, s, i);
        const __m128d su = mc_slope_impl(s->u, s, i);
        const __m128d sp = mc_slope_impl(s->Pf, s, i);
        const __m128d half = _mm_mul_pd(_mm_set1_pd(0.5),
                                        _mm_loadu_pd(s->dh + i));
        const __m128d x = _mm_mul_pd(_mm_mul_pd(hv, r), su);
        const __m128d xp = _mm_max_pd(zero, x);
        const __m128d xm = _mm_max_pd(zero, _mm_xor_pd(x, sign));
        const __m128d fr = _mm_div_pd(_mm_add_pd(one, xm), _mm_add_pd(one, xp));
        const __m128d fp = _mm_div_pd(_mm_add_pd(one, _mm_mul_pd(gv, xm)),
                                      _mm_add_pd(one, _mm_mul_pd(gv, xp)));
        const __m128d du = _mm_add_pd(_mm_mul_pd(nh, sp), zero);
        const __m128d hr = _mm_mul_pd(sr, half), hu = _mm_mul_pd(su, half);
        const __m128d hp = _mm_mul_pd(sp, half);
        _mm_storeu_pd(s->rR + i, _mm_mul_pd(_mm_sub_pd(r, hr), fr));
        _mm_storeu_pd(s->rL + i + 1, _mm_mul_pd(_mm_add_pd(r, hr), fr));
        _mm_storeu_pd(s->uR + i, _mm_add_pd(_mm_sub_pd(u, hu), du));
        _mm_storeu_pd(s->uL + i + 1, _mm_add_pd(_mm_add_pd(u, hu), du));
        _mm_storeu_pd(s->PR + i, _mm_mul_pd(_mm_sub_pd(P, hp), fp));
        _mm_storeu_pd(s->PL + i + 1, _mm_mul_pd(_mm_add_pd(P, hp), fp));
        _mm_storeu_pd(s->cR + i, C);
        _mm_storeu_pd(s->cL + i + 1, C);
    }
    return i;
}
#else
static size_t
muscl_mc_pairs_impl(ew_sv_state *s, double hdt, double g, double ig)
{
    (void)s; (void)hdt; (void)g; (void)ig;
    return 1;
}
#endif

/* Step 1. limited slopes; Step 2. face values at t; Step 3. Hancock half
   step (positive rational factors for rho and P).  EDGE is the vacuum-edge
   state of cell 0 and GEXP the exponent of the pressure factor of cell i:
   gamma for the dilute gas, the local Gamma = gamma C^2/(rho P) of the
   dense one (solver/eos.c; P_t = -gamma C^2 u_h in general).  GW and GF
   are the wall's weight gamma g and the free fall's g (solver/gravity.c):
   p->G and p->gfree, or the constants 0.0 of the variant without gravity,
   in which the compiler drops the terms that are exact identities
   (x - 0.0 is x) and keeps the one that is not (x + 0.0 turns -0 into
   +0; hdt 0.0 is +0 for the step's positive hdt), so that both give the
   same bits.  The loop over cells i >= 1 starts at START: 1, or the first
   cell that muscl_mc_pairs_impl left to it. */
#define EW_MUSCL_HANCOCK(NAME, LIMIT, EDGE, GEXP, GW, GF, START)              \
static void                                                                   \
NAME(ew_sv_state *s, const ew_sv_params *p, double dt)                        \
{                                                                             \
    const size_t n = s->n;                                                    \
    const double hdt = 0.5 * dt, g = p->gamma, ig = p->igamma;                \
    const double G = GW, gf = GF;                                             \
    const double *restrict rho = s->rho, *restrict u = s->u;                  \
    const double *restrict P = s->Pf, *restrict C = s->C;                     \
    const double *restrict Pc = s->P;                                         \
    const double *restrict gL = s->gL, *restrict gR = s->gR;                  \
    const double *restrict wL = s->wL, *restrict wR = s->wR;                  \
    const double *restrict bL = s->bL, *restrict bR = s->bR;                  \
    const double *restrict dh = s->dh;                                        \
    double *restrict rL = s->rL, *restrict uL = s->uL, *restrict PL = s->PL;  \
    double *restrict rR = s->rR, *restrict uR = s->uR, *restrict PR = s->PR;  \
    double *restrict cL = s->cL, *restrict cR = s->cR;                        \
    size_t i;                                                                 \
                                                                              \
    (void)Pc;                                                                 \
    if (n == 0)                                                               \
        return;                                                               \
    /* The cell next to the vacuum: zero slopes, then the vacuum-edge        \
       profile once the fan covers the cell. */                              \
    rR[0] = rL[1] = rho[0];                                                   \
    uR[0] = uL[1] = u[0];                                                     \
    PR[0] = PL[1] = P[0];                                                     \
    cR[0] = cL[1] = C[0];                                                     \
    if (s->edge && n > 1)                                                     \
        EDGE(s, p, hdt);                                                      \
    for (i = START; i < n; i++) {                                             \
        const double sr = LIMIT((rho[i] - rho[i - 1]) * gL[i],                \
                                (rho[i + 1] - rho[i]) * gR[i],                \
                                wL[i], wR[i], bL[i], bR[i]);                  \
        const double su = LIMIT((u[i] - u[i - 1]) * gL[i],                    \
                                (u[i + 1] - u[i]) * gR[i],                    \
                                wL[i], wR[i], bL[i], bR[i]);                  \
        const double half = 0.5 * dh[i];                                      \
        /* (P - G h limited: well balanced with gravity, gravity.c) */        \
        const double sp = ew_sv_gravity_slope(                                \
            LIMIT((P[i] - P[i - 1]) * gL[i] - G, (P[i + 1] - P[i]) * gR[i] - G,\
                  wL[i], wR[i], bL[i], bR[i]), G, P[i], half);                \
        const double x = hdt * rho[i] * su;                                   \
        const double xp = max_impl(x, 0.0), xm = max_impl(-x, 0.0);           \
        const double fr = (1.0 + xm) / (1.0 + xp);                            \
        const double gi = GEXP;                                               \
        const double fp = (1.0 + gi * xm) / (1.0 + gi * xp);                  \
        const double du = -hdt * ig * (sp - G) + (GF == 0.0 ? 0.0 : hdt * gf);\
        rR[i] = (rho[i] - sr * half) * fr;                                    \
        rL[i + 1] = (rho[i] + sr * half) * fr;                                \
        uR[i] = u[i] - su * half + du;                                        \
        uL[i + 1] = u[i] + su * half + du;                                    \
        PR[i] = (P[i] - sp * half) * fp;                                      \
        PL[i + 1] = (P[i] + sp * half) * fp;                                  \
        cR[i] = cL[i + 1] = C[i];                                             \
    }                                                                         \
}

#define EW_GW (p->G)
#define EW_GF (p->gfree)
EW_MUSCL_HANCOCK(muscl_mc_gravity_impl, limit_mc_impl, vacuum_edge_impl, g,
                 EW_GW, EW_GF, 1)
EW_MUSCL_HANCOCK(muscl_mc_impl, limit_mc_impl, vacuum_edge_impl, g, 0.0, 0.0,
                 muscl_mc_pairs_impl(s, hdt, g, ig))
EW_MUSCL_HANCOCK(reconstruct_muscl_minmod, limit_minmod_impl,
                 vacuum_edge_impl, g, EW_GW, EW_GF, 1)
EW_MUSCL_HANCOCK(reconstruct_muscl_vanleer, limit_vanleer_impl,
                 vacuum_edge_impl, g, EW_GW, EW_GF, 1)
#define EW_DENSE_GAMMA (g * C[i] * C[i] / (rho[i] * Pc[i]))
EW_MUSCL_HANCOCK(muscl_mc_dense_impl, limit_mc_impl,
                 vacuum_edge_dense_impl, EW_DENSE_GAMMA, EW_GW, EW_GF, 1)
EW_MUSCL_HANCOCK(muscl_minmod_dense_impl, limit_minmod_impl,
                 vacuum_edge_dense_impl, EW_DENSE_GAMMA, EW_GW, EW_GF, 1)
EW_MUSCL_HANCOCK(muscl_vanleer_dense_impl, limit_vanleer_impl,
                 vacuum_edge_dense_impl, EW_DENSE_GAMMA, EW_GW, EW_GF, 1)

/* The dense gas's equation of state ends at close packing: a cell whose
   predicted face density would reach it (next to a bed packing at the
   floor, solver/gravity.c) takes its own values at both faces (order 1
   there), as the limiter keeps face values between positive
   neighbours.  Cells whose faces stay below close packing keep their
   bits. */
static void
dense_packing_impl(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    const double lim = EW_SOLID_FRACTION_MAX / p->phi0;
    size_t i;

    for (i = 1; i < s->n; i++) {
        double v;
        if (s->rR[i] < lim && s->rL[i + 1] < lim)
            continue;
        /* (in gravity the hydrostatic donor faces of gravity.c) */
        v = s->Pf[i] - p->G * (s->h[i] - s->hf[i]);
        s->rR[i] = s->rL[i + 1] = s->rho[i];
        s->uR[i] = s->uL[i + 1] = s->u[i] + 0.5 * dt * p->gfree;
        s->PR[i] = v > 0.0 ? v : 0.0;
        s->PL[i + 1] = s->Pf[i] + p->G * (s->hf[i + 1] - s->h[i]);
        s->cR[i] = s->cL[i + 1] = s->C[i];
    }
}

#define EW_DENSE_VARIANT(NAME, IMPL)                                          \
static void                                                                   \
NAME(ew_sv_state *s, const ew_sv_params *p, double dt)                        \
{                                                                             \
    IMPL(s, p, dt);                                                           \
    dense_packing_impl(s, p, dt);                                             \
}
EW_DENSE_VARIANT(reconstruct_muscl_mc_dense, muscl_mc_dense_impl)
EW_DENSE_VARIANT(reconstruct_muscl_minmod_dense, muscl_minmod_dense_impl)
EW_DENSE_VARIANT(reconstruct_muscl_vanleer_dense, muscl_vanleer_dense_impl)

/* MUSCL-Hancock with the MC limiter, the default: without gravity the
   variant in which its terms are constants. */
static void
reconstruct_muscl_mc(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    if (p->G == 0.0 && p->gfree == 0.0)
        muscl_mc_impl(s, p, dt);
    else
        muscl_mc_gravity_impl(s, p, dt);
}

ew_sv_reconstruct_fn
ew_sv_reconstruct_select(int order, ew_solver_limiter limiter)
{
    if (order == 1)
        return reconstruct_donor;
    switch (limiter) {
    case EW_LIMITER_MC:      return reconstruct_muscl_mc;
    case EW_LIMITER_MINMOD:  return reconstruct_muscl_minmod;
    case EW_LIMITER_VANLEER: return reconstruct_muscl_vanleer;
    case EW_LIMITER_COUNT:   break;      /* not an option (validated) */
    }
    return NULL;
}

ew_sv_reconstruct_fn
ew_sv_reconstruct_select_dense(int order, ew_solver_limiter limiter)
{
    if (order == 1)
        return reconstruct_donor;
    switch (limiter) {
    case EW_LIMITER_MC:      return reconstruct_muscl_mc_dense;
    case EW_LIMITER_MINMOD:  return reconstruct_muscl_minmod_dense;
    case EW_LIMITER_VANLEER: return reconstruct_muscl_vanleer_dense;
    case EW_LIMITER_COUNT:   break;      /* not an option (validated) */
    }
    return NULL;
}
