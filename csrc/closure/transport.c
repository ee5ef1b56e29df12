/*
 * transport.c -- Navier-Stokes transport coefficients of a dilute gas of
 * smooth inelastic hard spheres (d = 3), pointwise.
 *
 * Chapman-Enskog solution of the Boltzmann equation to first order in the
 * gradients around the homogeneous cooling state (HCS), in the first
 * Sonine approximation (Brey, Dufty, Kim & Santos, PRE 58, 4638 (1998);
 * Garzo & Dufty, PRE 59, 5895 (1999), its dilute limit) or in the modified
 * one (Garzo, Santos & Montanero, Physica A 376, 94 (2007)).  The two
 * share one structure and differ only in the a_2 terms of the collision
 * frequencies nu_eta and nu_kappa; docs/transport.md has the formulas,
 * numbered (T1)-(T7) there and here.
 *
 * Every quantity that vanishes in the elastic limit is formed from the
 * exact factor 1 - e, and 1 - 2 e^2 (the zero of a_2 at e = 1/sqrt 2) with
 * one rounding by fma, so that e -> 1 gives eta* = kappa* = 1 and
 * zeta* = mu* = a_2 = 0 to round-off.
 *
 * Rough spheres (-1 < beta <= 1): the one-temperature Chapman-Enskog
 * solution around the rough HCS of Kremer, Santos & Garzo, PRE 90, 022205
 * (2014), first Sonine approximation with a Maxwellian HCS, numbered
 * (R1)-(R8) in docs/transport.md.  theta_0, S, z, A, B, C are those of the
 * closure (coefficients.c), so that the two agree by construction.
 */
#include <math.h>

#include "expwave.h"

static int
transport_param_ok(double e, double beta, double kappa)
{
    /* Comparisons are false for NaN, so NaN fails every test. */
    return (e > 0.0 && e <= 1.0) && (beta >= -1.0 && beta <= 1.0)
        && (kappa > 0.0 && kappa <= EW_KAPPA_MAX);
}

static void
transport_fill_nan(ew_transport *t)
{
    t->a2 = t->zeta_star = t->eta_star = t->kappa_star = t->mu_star = NAN;
    t->eta_b_star = t->zeta_u = t->theta0 = NAN;
}

/* Smooth spheres; variant is FIRST or MODIFIED. */
static void
transport_smooth_impl(double e, ew_transport_variant variant, ew_transport *t)
{
    const double one_m_e = 1.0 - e;                 /* exact for e >= 1/2 */
    const double one_p_e = 1.0 + e;
    const double one_m_2e2 = fma(-2.0 * e, e, 1.0);
    /* (T1) a_2 = 16 (1-e)(1-2e^2) / (81 - 17e + 30 e^2 (1-e)) */
    const double a2 = 16.0 * one_m_e * one_m_2e2
                      / (81.0 - 17.0 * e + 30.0 * e * e * one_m_e);
    /* (T2) zeta* = (5/12)(1 - e^2)(1 + 3 a_2/16) */
    const double zeta = (5.0 / 12.0) * one_m_e * one_p_e
                        * (1.0 + (3.0 / 16.0) * a2);
    /* (T3) nu_eta* = (1 - (1-e)^2/4) (1 + c_eta a_2):
       c_eta = -1/32 (first Sonine), 7/16 (modified) */
    const double c_eta = (variant == EW_TRANSPORT_MODIFIED) ? 7.0 / 16.0
                                                            : -1.0 / 32.0;
    const double nu_eta = (1.0 - 0.25 * one_m_e * one_m_e) * (1.0 + c_eta * a2);
    /* (T4) nu_kappa* = ((1+e)/3) (1 + 33 (1-e)/16 + c_kappa a_2):
       c_kappa = (19 - 3e)/512 (first), (947 - 579 e)/256 (modified) */
    const double c_kappa = (variant == EW_TRANSPORT_MODIFIED)
                           ? (947.0 - 579.0 * e) / 256.0
                           : (19.0 - 3.0 * e) / 512.0;
    const double nu_kappa = (one_p_e / 3.0)
                            * (1.0 + (33.0 / 16.0) * one_m_e + c_kappa * a2);

    /* eta* - 1 and kappa* - 1 are formed from their numerators, each a sum
       of terms proportional to 1 - e, so that neither 1 - nu_eta* nor
       (2/3)(1 + 2 a_2) - nu_kappa* cancels: eta*, kappa* >= 1 hold to the
       last bit as e -> 1. */
    const double den_eta = nu_eta - 0.5 * zeta;
    const double num_eta = 0.25 * one_m_e * one_m_e * (1.0 + c_eta * a2)
                           - c_eta * a2 + 0.5 * zeta;
    const double den_kappa = nu_kappa - 2.0 * zeta;
    const double num_kappa = one_m_e * (1.0 / 3.0 - (33.0 / 48.0) * one_p_e)
                             + a2 * (4.0 / 3.0 - one_p_e * c_kappa / 3.0)
                             + 2.0 * zeta;

    t->variant = variant;
    t->a2 = a2 + 0.0;                      /* -0.0 of e = 1 becomes +0.0 */
    t->zeta_star = zeta;
    /* (T5) eta* = 1 / (nu_eta* - zeta* / 2) */
    t->eta_star = 1.0 + num_eta / den_eta;
    /* (T6) kappa* = (2/3)(1 + 2 a_2) / (nu_kappa* - 2 zeta*) */
    t->kappa_star = 1.0 + num_kappa / den_kappa;
    /* (T7) mu* = 2 (zeta* kappa* + (2/3) a_2) / (2 nu_kappa* - 3 zeta*) */
    t->mu_star = 2.0 * (zeta * t->kappa_star + (2.0 / 3.0) * a2)
                 / (2.0 * nu_kappa - 3.0 * zeta) + 0.0;
    /* no rotational degrees of freedom: no bulk viscosity, no div-u term */
    t->eta_b_star = 0.0;
    t->zeta_u = 0.0;
    t->theta0 = 0.0;
}

/* x = (m - s I)^(-1) r for the 2x2 matrix m, by Cramer's rule */
static void
solve2_impl(double m[2][2], double s, const double r[2], double x[2])
{
    const double m00 = m[0][0] - s, m11 = m[1][1] - s;
    const double det = m00 * m11 - m[0][1] * m[1][0];
    x[0] = (r[0] * m11 - m[0][1] * r[1]) / det;
    x[1] = (m00 * r[1] - m[1][0] * r[0]) / det;
}

/* (R6) The collision frequencies of the translational and rotational heat
   fluxes q_tr = int (m V^2/2) V f, q_rot = int (I w^2/2) V f, in units of
   nu_0:  d(q_tr, q_rot)/dt|coll = -nu_0 N (q_tr, q_rot).  a = (1 + e)/2,
   b = eta_t = kappa (1 + beta)/(2 (1 + kappa)), B = b^2/kappa. */
static void
heat_matrix_impl(double a, double b, double kappa, double th, double B,
                 double n[2][2])
{
    const double bk = b / kappa;
    n[0][0] = (41.0 / 12.0) * (a + b) - (11.0 / 4.0) * (a * a + b * b)
              - (4.0 / 3.0) * a * b - (7.0 / 12.0) * B * th;
    n[0][1] = -(25.0 / 18.0) * B;
    n[1][0] = (5.0 / 12.0) * (bk * th - 3.0 * B - B * th / kappa);
    n[1][1] = (5.0 / 18.0) * (3.0 * (a + b) + 7.0 * bk - 4.0 * a * bk
                              - 6.0 * B - 3.0 * B / kappa);
}

/* Rough spheres, -1 < beta <= 1: (R1)-(R8) */
static ew_status
transport_rough_impl(double e, double beta, double kappa, ew_transport *t)
{
    ew_coefficients c;
    const ew_status st = ew_coefficients_compute(e, beta, kappa, 0.0, &c);
    double a, b, th, zeta, nu_eta, lag, n[2][2], r[2], x[2], y[2];

    if (st != EW_SUCCESS)
        return st;
    a = 0.5 * (1.0 + e);
    b = kappa * 0.5 * (1.0 + beta) / (1.0 + kappa);
    /* Below EW_TRANSPORT_ETA_T_MIN, b^2 (the closure's B kappa) leaves the
       normal range: theta_0 loses its digits, then becomes 0 or infinite. */
    if (!(b >= EW_TRANSPORT_ETA_T_MIN))
        return EW_EDOM;
    th = c.theta;
    /* (R1) zeta* = (5/3) z, z = ((A - B) + (C - B) theta_0) / (1 + theta_0) */
    zeta = (5.0 / 3.0) * c.z;
    /* (R2) nu_eta* = 1 - (1 - a - b)^2 + b^2 theta_0 / (6 kappa) */
    {
        const double d = 0.5 * (1.0 - e) - b;       /* 1 - a - b */
        nu_eta = 1.0 - d * d + c.B * th / 6.0;
    }
    /* (R3) eta* = 1 / (nu_eta* - zeta* / 2) */
    t->eta_star = 1.0 / (nu_eta - 0.5 * zeta);
    /* (R4), (R5): the lag theta_1 = (2/5) theta_0 div u / (nu_0 (S + z/2)) */
    lag = th / ((1.0 + th) * (c.S + 0.5 * c.z));
    t->eta_b_star = 0.4 * lag;
    t->zeta_u = (2.0 / 3.0) * lag * (c.CmB - 1.5 * c.z) + 0.0;
    /* (R7) kappa* = (8/15) (X_tr + X_rot) / (1 + theta_0),
            X = (N - 2 zeta*)^(-1) (5/2, (3/2) theta_0) */
    heat_matrix_impl(a, b, kappa, th, c.B, n);
    r[0] = 2.5;
    r[1] = 1.5 * th;
    solve2_impl(n, 2.0 * zeta, r, x);
    t->kappa_star = (8.0 / 15.0) * (x[0] + x[1]) / (1.0 + th);
    /* (R8) mu* = (4/15) (Y_tr + Y_rot), Y = zeta* (N - (3/2) zeta*)^(-1) X */
    solve2_impl(n, 1.5 * zeta, x, y);
    t->mu_star = (4.0 / 15.0) * zeta * (y[0] + y[1]) + 0.0;
    t->zeta_star = zeta;
    t->a2 = 0.0;                  /* the HCS is taken as Maxwellian */
    t->theta0 = th;
    t->variant = EW_TRANSPORT_FIRST;
    if (!(isfinite(t->eta_star) && isfinite(t->kappa_star)
          && isfinite(t->mu_star) && isfinite(t->eta_b_star)
          && isfinite(t->zeta_u)))
        return EW_EDOM;               /* not seen: a guard */
    return EW_SUCCESS;
}

ew_status
ew_transport_compute(double e, double beta, double kappa, int variant,
                     ew_transport *t)
{
    ew_transport_variant v;

    if (t == NULL)
        return EW_EINVAL;
    t->e = e;
    t->beta = beta;
    t->kappa = kappa;
    t->variant = EW_TRANSPORT_AUTO;
    if (variant < 0 || variant >= (int)EW_TRANSPORT_VARIANT_COUNT) {
        transport_fill_nan(t);
        return EW_EINVAL;
    }
    if (!transport_param_ok(e, beta, kappa)) {
        transport_fill_nan(t);
        return EW_EDOM;
    }
    v = (ew_transport_variant)variant;
    if (beta != -1.0) {
        /* the modified approximation exists for smooth spheres only */
        const ew_status st = (v == EW_TRANSPORT_MODIFIED)
                             ? EW_EDOM : transport_rough_impl(e, beta, kappa, t);
        if (st != EW_SUCCESS)
            transport_fill_nan(t);
        return st;
    }
    if (v == EW_TRANSPORT_AUTO)
        v = (e <= EW_TRANSPORT_E_MODIFIED) ? EW_TRANSPORT_MODIFIED
                                           : EW_TRANSPORT_FIRST;
    transport_smooth_impl(e, v, t);
    return EW_SUCCESS;
}
