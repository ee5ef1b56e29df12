/*
 * rough_hcs.c -- the homogeneous cooling state of inelastic rough spheres
 * in the leading Sonine approximation.
 *
 * The velocity distribution is the two-temperature Maxwellian times
 *     1 + a20 S2(c^2) + a02 S2(W^2) + a11 S1(c^2) S1(W^2)            (R1)
 * (c, W: translational and angular velocity over their thermal speeds;
 * S1, S2 the Sonine polynomials of order 1 and 2), the distribution of
 * Santos, Kremer & dos Santos (2011) and Vega Reyes, Santos & Kremer (2014).
 * The collisional rates of <v^2>, <v^4>, <O^2>, <O^4> and <v^2 O^2>
 * (O = sigma w / 2, the spin's surface speed) are linear in the three
 * cumulants (R2, the table below); the homogeneous cooling state is where
 * T_rot/T_tr and the three cumulants stand still (R3), with every product
 * of two cumulants dropped.  For given theta the three cumulant conditions
 * are linear (solved by Cramer's rule); theta is then the root of the
 * energy-partition condition, found by bisection from a bracket about the
 * Maxwellian theta_0.  Derivation and checks: docs/closure.md, "The rough
 * homogeneous cooling state beyond the Maxwellian".
 */
#include <float.h>
#include <math.h>

#include <gsl/gsl_math.h>

#include "common/ew_internal.h"

/* the five moments and the four parts of each rate */
enum { RH_V2, RH_V4, RH_W2, RH_W4, RH_V2W2, RH_NMOM };
enum { RH_M, RH_A20, RH_A02, RH_A11, RH_NPART };

/* One monomial coef * n^pn t^pt l^pl s^ps of a rate (R2), in units of
   4 sqrt(pi) n sigma^2 sqrt(T_tr) T_tr^k (k = 1 for the second moments,
   2 for the fourth), at T_tr = m = sigma = 1, with
     n = (1 + e)/2, t = eta_t = kappa (1 + beta)/(2 (1 + kappa)),
     l = eta_t / kappa, s = theta / kappa = <O^2>/<v^2>.                   */
typedef struct {
    int moment, part;
    double coef;
    int pn, pt, pl, ps;
} rh_term;

static const rh_term rh_terms[] = {
    /* v2 */
    {RH_V2, RH_M, -4, 0,1,0,0}, {RH_V2, RH_M, -4, 1,0,0,0}, {RH_V2, RH_M, 4, 0,2,0,0},
    {RH_V2, RH_M, 4, 2,0,0,0}, {RH_V2, RH_M, 4, 0,2,0,1},
    {RH_V2, RH_A20, -3.0/4, 0,1,0,0}, {RH_V2, RH_A20, -3.0/4, 1,0,0,0}, {RH_V2, RH_A20, 3.0/4, 0,2,0,0},
    {RH_V2, RH_A20, 3.0/4, 2,0,0,0}, {RH_V2, RH_A20, -1.0/4, 0,2,0,1},
    {RH_V2, RH_A11, 1, 0,2,0,1},
    /* v4 */
    {RH_V4, RH_M, -44, 0,1,0,0}, {RH_V4, RH_M, -44, 1,0,0,0}, {RH_V4, RH_M, 76, 0,2,0,0},
    {RH_V4, RH_M, 32, 1,1,0,0}, {RH_V4, RH_M, 76, 2,0,0,0}, {RH_V4, RH_M, -64, 0,3,0,0},
    {RH_V4, RH_M, -32, 1,2,0,0}, {RH_V4, RH_M, -32, 2,1,0,0}, {RH_V4, RH_M, -64, 3,0,0,0},
    {RH_V4, RH_M, 32, 0,4,0,0}, {RH_V4, RH_M, 32, 2,2,0,0}, {RH_V4, RH_M, 32, 4,0,0,0},
    {RH_V4, RH_M, 44, 0,2,0,1}, {RH_V4, RH_M, -64, 0,3,0,1}, {RH_V4, RH_M, -32, 1,2,0,1},
    {RH_V4, RH_M, 64, 0,4,0,1}, {RH_V4, RH_M, 32, 2,2,0,1}, {RH_V4, RH_M, 32, 0,4,0,2},
    {RH_V4, RH_A20, -269.0/4, 0,1,0,0}, {RH_V4, RH_A20, -269.0/4, 1,0,0,0}, {RH_V4, RH_A20, 357.0/4, 0,2,0,0},
    {RH_V4, RH_A20, 46, 1,1,0,0}, {RH_V4, RH_A20, 357.0/4, 2,0,0,0}, {RH_V4, RH_A20, -60, 0,3,0,0},
    {RH_V4, RH_A20, -30, 1,2,0,0}, {RH_V4, RH_A20, -30, 2,1,0,0}, {RH_V4, RH_A20, -60, 3,0,0,0},
    {RH_V4, RH_A20, 30, 0,4,0,0}, {RH_V4, RH_A20, 30, 2,2,0,0}, {RH_V4, RH_A20, 30, 4,0,0,0},
    {RH_V4, RH_A20, 41.0/4, 0,2,0,1}, {RH_V4, RH_A20, -12, 0,3,0,1}, {RH_V4, RH_A20, -6, 1,2,0,1},
    {RH_V4, RH_A20, 12, 0,4,0,1}, {RH_V4, RH_A20, 6, 2,2,0,1}, {RH_V4, RH_A20, -2, 0,4,0,2},
    {RH_V4, RH_A02, 16, 0,4,0,2},
    {RH_V4, RH_A11, 33, 0,2,0,1}, {RH_V4, RH_A11, -48, 0,3,0,1}, {RH_V4, RH_A11, -24, 1,2,0,1},
    {RH_V4, RH_A11, 48, 0,4,0,1}, {RH_V4, RH_A11, 24, 2,2,0,1}, {RH_V4, RH_A11, 16, 0,4,0,2},
    /* w2 */
    {RH_W2, RH_M, 4, 0,0,2,0}, {RH_W2, RH_M, -4, 0,0,1,1}, {RH_W2, RH_M, 4, 0,0,2,1},
    {RH_W2, RH_A20, 3.0/4, 0,0,2,0}, {RH_W2, RH_A20, 1.0/4, 0,0,1,1}, {RH_W2, RH_A20, -1.0/4, 0,0,2,1},
    {RH_W2, RH_A11, -1, 0,0,1,1}, {RH_W2, RH_A11, 1, 0,0,2,1},
    /* w4 */
    {RH_W4, RH_M, 32, 0,0,4,0}, {RH_W4, RH_M, 40, 0,0,2,1}, {RH_W4, RH_M, -64, 0,0,3,1},
    {RH_W4, RH_M, 64, 0,0,4,1}, {RH_W4, RH_M, -40, 0,0,1,2}, {RH_W4, RH_M, 72, 0,0,2,2},
    {RH_W4, RH_M, -64, 0,0,3,2}, {RH_W4, RH_M, 32, 0,0,4,2},
    {RH_W4, RH_A20, 30, 0,0,4,0}, {RH_W4, RH_A20, 15.0/2, 0,0,2,1}, {RH_W4, RH_A20, -12, 0,0,3,1},
    {RH_W4, RH_A20, 12, 0,0,4,1}, {RH_W4, RH_A20, 5.0/2, 0,0,1,2}, {RH_W4, RH_A20, -9.0/2, 0,0,2,2},
    {RH_W4, RH_A20, 4, 0,0,3,2}, {RH_W4, RH_A20, -2, 0,0,4,2},
    {RH_W4, RH_A02, -40, 0,0,1,2}, {RH_W4, RH_A02, 52, 0,0,2,2}, {RH_W4, RH_A02, -32, 0,0,3,2},
    {RH_W4, RH_A02, 16, 0,0,4,2},
    {RH_W4, RH_A11, 30, 0,0,2,1}, {RH_W4, RH_A11, -48, 0,0,3,1}, {RH_W4, RH_A11, 48, 0,0,4,1},
    {RH_W4, RH_A11, -20, 0,0,1,2}, {RH_W4, RH_A11, 36, 0,0,2,2}, {RH_W4, RH_A11, -32, 0,0,3,2},
    {RH_W4, RH_A11, 16, 0,0,4,2},
    /* v2w2 */
    {RH_V2W2, RH_M, 18, 0,0,2,0}, {RH_V2W2, RH_M, -32, 0,1,2,0}, {RH_V2W2, RH_M, -16, 1,0,2,0},
    {RH_V2W2, RH_M, 32, 0,2,2,0}, {RH_V2W2, RH_M, 16, 2,0,2,0}, {RH_V2W2, RH_M, -14, 0,0,1,1},
    {RH_V2W2, RH_M, -12, 0,1,0,1}, {RH_V2W2, RH_M, -12, 1,0,0,1}, {RH_V2W2, RH_M, 14, 0,0,2,1},
    {RH_V2W2, RH_M, 24, 0,1,1,1}, {RH_V2W2, RH_M, 12, 0,2,0,1}, {RH_V2W2, RH_M, 16, 1,0,1,1},
    {RH_V2W2, RH_M, 12, 2,0,0,1}, {RH_V2W2, RH_M, -32, 0,1,2,1}, {RH_V2W2, RH_M, -32, 0,2,1,1},
    {RH_V2W2, RH_M, -16, 1,0,2,1}, {RH_V2W2, RH_M, -16, 2,0,1,1}, {RH_V2W2, RH_M, 64, 0,2,2,1},
    {RH_V2W2, RH_M, 16, 2,0,2,1}, {RH_V2W2, RH_M, 16, 0,2,0,2}, {RH_V2W2, RH_M, -32, 0,2,1,2},
    {RH_V2W2, RH_M, 32, 0,2,2,2},
    {RH_V2W2, RH_A20, 159.0/8, 0,0,2,0}, {RH_V2W2, RH_A20, -30, 0,1,2,0}, {RH_V2W2, RH_A20, -15, 1,0,2,0},
    {RH_V2W2, RH_A20, 30, 0,2,2,0}, {RH_V2W2, RH_A20, 15, 2,0,2,0}, {RH_V2W2, RH_A20, -29.0/8, 0,0,1,1},
    {RH_V2W2, RH_A20, -9.0/4, 0,1,0,1}, {RH_V2W2, RH_A20, -9.0/4, 1,0,0,1}, {RH_V2W2, RH_A20, 29.0/8, 0,0,2,1},
    {RH_V2W2, RH_A20, 9.0/2, 0,1,1,1}, {RH_V2W2, RH_A20, 9.0/4, 0,2,0,1}, {RH_V2W2, RH_A20, 3, 1,0,1,1},
    {RH_V2W2, RH_A20, 9.0/4, 2,0,0,1}, {RH_V2W2, RH_A20, -6, 0,1,2,1}, {RH_V2W2, RH_A20, -6, 0,2,1,1},
    {RH_V2W2, RH_A20, -3, 1,0,2,1}, {RH_V2W2, RH_A20, -3, 2,0,1,1}, {RH_V2W2, RH_A20, 12, 0,2,2,1},
    {RH_V2W2, RH_A20, 3, 2,0,2,1}, {RH_V2W2, RH_A20, -1, 0,2,0,2}, {RH_V2W2, RH_A20, 2, 0,2,1,2},
    {RH_V2W2, RH_A20, -2, 0,2,2,2},
    {RH_V2W2, RH_A02, 10, 0,2,0,2}, {RH_V2W2, RH_A02, -16, 0,2,1,2}, {RH_V2W2, RH_A02, 16, 0,2,2,2},
    {RH_V2W2, RH_A11, -37.0/2, 0,0,1,1}, {RH_V2W2, RH_A11, -15, 0,1,0,1}, {RH_V2W2, RH_A11, -15, 1,0,0,1},
    {RH_V2W2, RH_A11, 21.0/2, 0,0,2,1}, {RH_V2W2, RH_A11, 30, 0,1,1,1}, {RH_V2W2, RH_A11, 9, 0,2,0,1},
    {RH_V2W2, RH_A11, 20, 1,0,1,1}, {RH_V2W2, RH_A11, 9, 2,0,0,1}, {RH_V2W2, RH_A11, -24, 0,1,2,1},
    {RH_V2W2, RH_A11, -24, 0,2,1,1}, {RH_V2W2, RH_A11, -12, 1,0,2,1}, {RH_V2W2, RH_A11, -12, 2,0,1,1},
    {RH_V2W2, RH_A11, 48, 0,2,2,1}, {RH_V2W2, RH_A11, 12, 2,0,2,1}, {RH_V2W2, RH_A11, 8, 0,2,0,2},
    {RH_V2W2, RH_A11, -16, 0,2,1,2}, {RH_V2W2, RH_A11, 16, 0,2,2,2},
};

#define RH_NTERMS ((int)(sizeof rh_terms / sizeof rh_terms[0]))

/* Sum of the table (R2) at (n, t, l, s): P[moment][part]. */
static void
rates_impl(double n, double t, double l, double s,
           double P[RH_NMOM][RH_NPART])
{
    int i, j;

    for (i = 0; i < RH_NMOM; i++)
        for (j = 0; j < RH_NPART; j++)
            P[i][j] = 0.0;
    for (i = 0; i < RH_NTERMS; i++) {
        const rh_term *q = &rh_terms[i];
        P[q->moment][q->part] += q->coef * gsl_pow_int(n, q->pn)
            * gsl_pow_int(t, q->pt) * gsl_pow_int(l, q->pl)
            * gsl_pow_int(s, q->ps);
    }
}

/* Rate `m` at the cumulants a[0..2] = (a20, a02, a11), linear (R2). */
static double
rate_at_impl(const double P[RH_NMOM][RH_NPART], int m, const double a[3])
{
    return P[m][RH_M] + a[0] * P[m][RH_A20] + a[1] * P[m][RH_A02]
           + a[2] * P[m][RH_A11];
}

static double
det3_impl(const double M[3][3])
{
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
           - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
           + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
}

/* The cumulant conditions (R3b-d) at fixed s, linearised:
     <v^4>:     R_V4   = 10 R_V2 (1 + a20)
     <O^4>:     R_W4   = 10 s R_W2 (1 + a02)
     <v^2 O^2>: R_V2W2 = 3 (s R_V2 + R_W2) (1 + a11)
   with R = P_M + sum_k a_k P_k and the products a_k a_j dropped.
   Solved by Cramer's rule; 0 on success, -1 if singular. */
static int
cumulants_impl(const double P[RH_NMOM][RH_NPART], double s, double a[3])
{
    const int part[3] = {RH_A20, RH_A02, RH_A11};
    double M[3][3], r[3], D;
    int i, k;

    for (k = 0; k < 3; k++) {
        const double v2 = P[RH_V2][part[k]], w2 = P[RH_W2][part[k]];
        M[0][k] = P[RH_V4][part[k]] - 10.0 * v2;
        M[1][k] = P[RH_W4][part[k]] - 10.0 * s * w2;
        M[2][k] = P[RH_V2W2][part[k]] - 3.0 * (s * v2 + w2);
    }
    M[0][0] -= 10.0 * P[RH_V2][RH_M];
    M[1][1] -= 10.0 * s * P[RH_W2][RH_M];
    M[2][2] -= 3.0 * (s * P[RH_V2][RH_M] + P[RH_W2][RH_M]);
    r[0] = 10.0 * P[RH_V2][RH_M] - P[RH_V4][RH_M];
    r[1] = 10.0 * s * P[RH_W2][RH_M] - P[RH_W4][RH_M];
    r[2] = 3.0 * (s * P[RH_V2][RH_M] + P[RH_W2][RH_M]) - P[RH_V2W2][RH_M];
    D = det3_impl((const double (*)[3])M);
    if (!(D != 0.0) || !isfinite(D))
        return -1;
    for (k = 0; k < 3; k++) {
        double Mk[3][3];
        for (i = 0; i < 3; i++) {
            Mk[i][0] = M[i][0];
            Mk[i][1] = M[i][1];
            Mk[i][2] = M[i][2];
            Mk[i][k] = r[i];
        }
        a[k] = det3_impl((const double (*)[3])Mk) / D;
    }
    return 0;
}

typedef struct {
    double n, t, l, kappa;
} rh_params;

/* The energy-partition condition (R3a) s R_V2 - R_W2 at theta, with the
   cumulants of that theta; its sign says on which side of the root theta
   lies (negative: below).  NaN if the cumulant system is singular. */
static double
partition_impl(const rh_params *p, double theta, double a[3])
{
    double P[RH_NMOM][RH_NPART];
    const double s = theta / p->kappa;

    rates_impl(p->n, p->t, p->l, s, P);
    if (cumulants_impl((const double (*)[RH_NPART])P, s, a) != 0)
        return NAN;
    return s * rate_at_impl((const double (*)[RH_NPART])P, RH_V2, a)
           - rate_at_impl((const double (*)[RH_NPART])P, RH_W2, a);
}

/* Bracket the root of (R3a) about theta_0 by halving and doubling, then
   bisect it to the last bits.  EW_EMAXITER without a bracket,
   EW_EFAILED if the cumulant system turns singular on the way. */
static ew_status
theta_impl(const rh_params *p, double theta0, double *theta, double a[3])
{
    double lo = 0.5 * theta0, hi = 2.0 * theta0, flo, fhi;
    int k;

    flo = partition_impl(p, lo, a);
    for (k = 0; k < EW_ROUGH_HCS_MAXITER && flo > 0.0; k++)
        flo = partition_impl(p, lo *= 0.5, a);
    fhi = partition_impl(p, hi, a);
    for (k = 0; k < EW_ROUGH_HCS_MAXITER && fhi < 0.0; k++)
        fhi = partition_impl(p, hi *= 2.0, a);
    if (isnan(flo) || isnan(fhi))
        return EW_EFAILED;
    if (flo > 0.0 || fhi < 0.0)
        return EW_EMAXITER;
    for (k = 0; k < EW_ROUGH_HCS_MAXITER && hi - lo > 2.0 * DBL_EPSILON * hi;
         k++) {
        const double mid = 0.5 * (lo + hi);
        const double fm = partition_impl(p, mid, a);
        if (isnan(fm))
            return EW_EFAILED;
        if (fm < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    *theta = 0.5 * (lo + hi);
    return isnan(partition_impl(p, *theta, a)) ? EW_EFAILED : EW_SUCCESS;
}

static void
fill_nan_impl(ew_rough_hcs *h)
{
    h->theta = h->a20 = h->a02 = h->a11 = h->z = NAN;
    h->theta_maxwell = h->z_maxwell = h->zeta_ratio = NAN;
}

/* Smooth spheres: rotation decouples; the <v^4> condition alone gives
   van Noije & Ernst's a_2 (R4). */
static void
smooth_impl(double n, ew_rough_hcs *h)
{
    double P[RH_NMOM][RH_NPART];

    rates_impl(n, 0.0, 0.0, 0.0, P);
    h->theta = 0.0;
    h->a20 = (10.0 * P[RH_V2][RH_M] - P[RH_V4][RH_M])
             / (P[RH_V4][RH_A20] - 10.0 * P[RH_V2][RH_M]
                - 10.0 * P[RH_V2][RH_A20]);
    h->a02 = h->a11 = NAN;
    h->z = -0.25 * (P[RH_V2][RH_M] + h->a20 * P[RH_V2][RH_A20]) + 0.0;
}

ew_status
ew_rough_hcs_compute(double e, double beta, double kappa, ew_rough_hcs *h)
{
    ew_coefficients c;
    rh_params p;
    ew_status st;
    double a[3];

    if (h == NULL)
        return EW_EINVAL;
    h->e = e;
    h->beta = beta;
    h->kappa = kappa;
    fill_nan_impl(h);
    if (ew_coefficients_compute(e, beta, kappa, 0.0, &c) != EW_SUCCESS)
        return EW_EDOM;
    h->theta_maxwell = c.theta;
    h->z_maxwell = c.z;
    p.n = 0.5 * (1.0 + e);
    p.kappa = kappa;
    p.t = kappa * 0.5 * (1.0 + beta) / (1.0 + kappa);
    p.l = p.t / kappa;
    if (beta == -1.0) {
        smooth_impl(p.n, h);
    } else {
        double P[RH_NMOM][RH_NPART];
        st = theta_impl(&p, c.theta, &h->theta, a);
        if (st != EW_SUCCESS) {
            fill_nan_impl(h);
            return st;
        }
        h->a20 = a[0];
        h->a02 = a[1];
        h->a11 = a[2];
        rates_impl(p.n, p.t, p.l, h->theta / kappa, P);
        /* z = -R_V2/4: (R5), the units of ew_coefficients.z */
        h->z = -0.25 * rate_at_impl((const double (*)[RH_NPART])P, RH_V2, a);
    }
    /* delta'/delta at equal total energy (R6) */
    h->zeta_ratio = (c.z > 0.0)
        ? (h->z / c.z) * sqrt((1.0 + c.theta) / (1.0 + h->theta)) : NAN;
    return EW_SUCCESS;
}
