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
    /* <v^2>  {moment, part, coefficient, powers of n, t, l, s} */
    {RH_V2, RH_M, -4, 0,1,0,0}, {RH_V2, RH_M, -4, 1,0,0,0}, {RH_V2, RH_M, 4, 0,2,0,0},
    {RH_V2, RH_M, 4, 2,0,0,0}, {RH_V2, RH_M, 4, 0,2,0,1},
    {RH_V2, RH_A20, -3.0/4, 0,1,0,0}, {RH_V2, RH_A20, -3.0/4, 1,0,0,0}, {RH_V2, RH_A20, 3.0/4, 0,2,0,0},
    {RH_V2, RH_A20, 3.0/4, 2,0,0,0}, {RH_V2, RH_A20, -1.0/4, 0,2,0,1},
    {RH_V2, RH_A11, 1, 0,2,0,1},
    /* <v^4> */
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
    /* <O^2> */
    {RH_W2, RH_M, 4, 0,0,2,0}, {RH_W2, RH_M, -4, 0,0,1,1}, {RH_W2, RH_M, 4, 0,0,2,1},
    {RH_W2, RH_A20, 3.0/4, 0,0,2,0}, {RH_W2, RH_A20, 1.0/4, 0,0,1,1}, {RH_W2, RH_A20, -1.0/4, 0,0,2,1},
    {RH_W2, RH_A11, -1, 0,0,1,1}, {RH_W2, RH_A11, 1, 0,0,2,1},
    /* <O^4> */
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
    /* <v^2 O^2> */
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
   with R = P_M + sum_k a_k P_k and the products a_k a_j dropped:
   M a = r.  Cramer's rule gives a[k] = N_k / D; returns D, and the
   numerators in N (so that no pole of a is ever formed). */
static double
cumulants_impl(const double P[RH_NMOM][RH_NPART], double s, double N[3])
{
    const int part[3] = {RH_A20, RH_A02, RH_A11};
    double M[3][3], r[3];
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
    for (k = 0; k < 3; k++) {
        double Mk[3][3];
        for (i = 0; i < 3; i++) {
            Mk[i][0] = M[i][0];
            Mk[i][1] = M[i][1];
            Mk[i][2] = M[i][2];
            Mk[i][k] = r[i];
        }
        N[k] = det3_impl((const double (*)[3])Mk);
    }
    return det3_impl((const double (*)[3])M);
}

typedef struct {
    double n, t, l, kappa;
} rh_params;

/* The energy-partition condition (R3a), s R_V2 - R_W2 at theta with the
   cumulants of that theta, times the determinant D of the cumulant system:
   D (s R_V2 - R_W2) = s (D P_V2 + P_V2 . N) - (D P_W2 + P_W2 . N) is a
   polynomial in theta, so a pole of the cumulants is never taken for a
   change of sign.  The cumulants go to a[] (NaN where D = 0). */
static double
partition_impl(const rh_params *p, double theta, double a[3])
{
    double P[RH_NMOM][RH_NPART], N[3], fv, fw;
    const double s = theta / p->kappa;
    int k;

    rates_impl(p->n, p->t, p->l, s, P);
    {
        const double D = cumulants_impl((const double (*)[RH_NPART])P, s, N);
        fv = D * P[RH_V2][RH_M] + N[0] * P[RH_V2][RH_A20]
             + N[1] * P[RH_V2][RH_A02] + N[2] * P[RH_V2][RH_A11];
        fw = D * P[RH_W2][RH_M] + N[0] * P[RH_W2][RH_A20]
             + N[1] * P[RH_W2][RH_A02] + N[2] * P[RH_W2][RH_A11];
        for (k = 0; k < 3; k++)
            a[k] = (D != 0.0) ? N[k] / D : NAN;
    }
    return s * fv - fw;
}

/* Bisect the bracket [lo, hi] of (R3a) (flo: the sign at lo) to the last
   bits. */
static double
bisect_impl(const rh_params *p, double lo, double hi, double flo, double a[3])
{
    int k;

    for (k = 0; k < EW_ROUGH_HCS_MAXITER && hi - lo > 2.0 * DBL_EPSILON * hi;
         k++) {
        const double mid = 0.5 * (lo + hi);
        const double fm = partition_impl(p, mid, a);
        if (fm == 0.0)
            return mid;
        if ((fm < 0.0) == (flo < 0.0))
            lo = mid, flo = fm;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The root of (R3a) nearest theta_0: steps of a factor EW_RH_STEP outward
   on both sides of theta_0, the first change of sign found (the
   polynomial has other roots far from theta_0, which are not the cooling
   state), then bisection.  EW_EMAXITER without a change of sign within
   EW_ROUGH_HCS_MAXITER steps (a factor 2^25 either side), EW_EFAILED if
   the cumulant system is singular at the root. */
#define EW_RH_STEP 1.0905077326652577     /* 2^(1/8) */
static ew_status
theta_impl(const rh_params *p, double theta0, double *theta, double a[3])
{
    double lo = theta0, hi = theta0;
    const double f0 = partition_impl(p, theta0, a);
    double flo = f0, fhi = f0;
    int k;

    if (f0 == 0.0) {
        *theta = theta0;
    } else {
        for (k = 0; k < EW_ROUGH_HCS_MAXITER; k++) {
            const double fu = partition_impl(p, hi * EW_RH_STEP, a);
            const double fd = partition_impl(p, lo / EW_RH_STEP, a);
            if (!(fu * fhi > 0.0)) {
                lo = hi, flo = fhi, hi *= EW_RH_STEP;
                break;
            }
            if (!(fd * flo > 0.0)) {
                hi = lo, lo /= EW_RH_STEP, flo = fd;
                break;
            }
            hi *= EW_RH_STEP, fhi = fu;
            lo /= EW_RH_STEP, flo = fd;
        }
        if (k == EW_ROUGH_HCS_MAXITER || isnan(flo))
            return EW_EMAXITER;
        *theta = bisect_impl(p, lo, hi, flo, a);
    }
    partition_impl(p, *theta, a);
    return (isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]))
           ? EW_SUCCESS : EW_EFAILED;
}

static void
fill_nan_impl(ew_rough_hcs *h)
{
    h->theta = h->a20 = h->a02 = h->a11 = h->z = NAN;
    h->theta_maxwell = h->z_maxwell = h->zeta_ratio = NAN;
    h->valid = 0;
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
    h->valid = fabs(h->a20) <= EW_ROUGH_HCS_CUMULANT_MAX
               && (beta == -1.0 || (fabs(h->a02) <= EW_ROUGH_HCS_CUMULANT_MAX
                                    && fabs(h->a11) <= EW_ROUGH_HCS_CUMULANT_MAX));
    /* delta'/delta at equal total energy (R6) */
    h->zeta_ratio = (c.z > 0.0)
        ? (h->z / c.z) * sqrt((1.0 + c.theta) / (1.0 + h->theta)) : NAN;
    return EW_SUCCESS;
}
