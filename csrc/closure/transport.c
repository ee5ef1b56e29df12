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

#include "common/ew_internal.h"

#define TRANSPORT_PI 3.14159265358979323846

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
    t->kappa_rot = t->mu_rot = NAN;
}

/* The dilute smooth gas's a_2, zeta* and collision frequencies nu_eta*,
   nu_kappa* (T1)-(T4) and the coefficients c_eta, c_kappa of a_2 in them;
   variant is FIRST or MODIFIED. */
typedef struct {
    double a2, zeta, nu_eta, nu_kappa, c_eta, c_kappa;
} transport_freq;

static transport_freq
frequencies_impl(double e, ew_transport_variant variant)
{
    const double one_m_e = 1.0 - e;                 /* exact for e >= 1/2 */
    const double one_p_e = 1.0 + e;
    const double one_m_2e2 = fma(-2.0 * e, e, 1.0);
    /* (T1) a_2 = 16 (1-e)(1-2e^2) / (81 - 17e + 30 e^2 (1-e)) */
    const double a2 = 16.0 * one_m_e * one_m_2e2
                      / (81.0 - 17.0 * e + 30.0 * e * e * one_m_e);
    /* (T3) nu_eta* = (1 - (1-e)^2/4) (1 + c_eta a_2):
       c_eta = -1/32 (first Sonine), 7/16 (modified) */
    const double c_eta = (variant == EW_TRANSPORT_MODIFIED) ? 7.0 / 16.0
                                                            : -1.0 / 32.0;
    /* (T4) nu_kappa* = ((1+e)/3) (1 + 33 (1-e)/16 + c_kappa a_2):
       c_kappa = (19 - 3e)/512 (first), (947 - 579 e)/256 (modified) */
    const double c_kappa = (variant == EW_TRANSPORT_MODIFIED)
                           ? (947.0 - 579.0 * e) / 256.0
                           : (19.0 - 3.0 * e) / 512.0;
    transport_freq f;

    f.a2 = a2;
    /* (T2) zeta* = (5/12)(1 - e^2)(1 + 3 a_2/16) */
    f.zeta = (5.0 / 12.0) * one_m_e * one_p_e * (1.0 + (3.0 / 16.0) * a2);
    f.nu_eta = (1.0 - 0.25 * one_m_e * one_m_e) * (1.0 + c_eta * a2);
    f.nu_kappa = (one_p_e / 3.0)
                 * (1.0 + (33.0 / 16.0) * one_m_e + c_kappa * a2);
    f.c_eta = c_eta;
    f.c_kappa = c_kappa;
    return f;
}

/* Smooth spheres; variant is FIRST or MODIFIED. */
static void
transport_smooth_impl(double e, ew_transport_variant variant, ew_transport *t)
{
    const double one_m_e = 1.0 - e;                 /* exact for e >= 1/2 */
    const double one_p_e = 1.0 + e;
    const transport_freq f = frequencies_impl(e, variant);
    const double a2 = f.a2, zeta = f.zeta, nu_eta = f.nu_eta;
    const double nu_kappa = f.nu_kappa, c_eta = f.c_eta, c_kappa = f.c_kappa;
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
    t->kappa_rot = t->mu_rot = 0.0;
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
    /* the rotational parts of the two heat fluxes (docs/transport.md) */
    t->kappa_rot = x[1] / (x[0] + x[1]);
    t->mu_rot = y[1] / (y[0] + y[1]);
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

/* ------------------------------------------------------------------------ */
/* The dense gas: Garzo & Dufty (1999), first Sonine, d = 3                 */
/* ------------------------------------------------------------------------ */

/* (E9), (E10): the coefficient zeta_U of div u in the cooling rate, at
   y = phi g_0, Z = p* and the dilute first-Sonine frequencies f. */
static double
zeta_u_dense_impl(double e, double g0, double y, double Z,
                  const transport_freq *f)
{
    const double one_m_e = 1.0 - e, one_p_e = 1.0 + e;
    const double one_m_e2 = one_m_e * one_p_e;
    const double c = 2.0 * f->a2;                    /* GD99's c* */
    const double e2 = e * e, e3 = e2 * e;
    const double nu_g = (one_p_e / 48.0) * g0
        * (128.0 - 96.0 * e + 15.0 * e2 - 15.0 * e3
           + (c / 64.0) * (15.0 * e3 - 15.0 * e2 + 498.0 * e - 434.0));
    /* lambda's constant is -19 (MFiX's transcription has -19 e; the two
       differ by < 1e-3 of zeta_U: docs/transport.md, "The dense gas") */
    const double lam = 0.375 * one_p_e
        * (one_m_e * (5.0 * e2 + 4.0 * e - 1.0)
           + (c / 12.0) * (159.0 * e + 3.0 * e2 - 19.0 - 15.0 * e3));
    const double zeta = g0 * f->zeta;
    const double cd = ((4.0 / 15.0) * lam * y + (Z - 1.0) * (2.0 / 3.0 - e) * c)
        / (0.5 * zeta + nu_g
           + (5.0 * c / 64.0) * (1.0 + 3.0 * c / 64.0) * g0 * one_m_e2);
    /* (E10) zeta_U = -2 (1 - e^2) phi g_0 + (5/32)(1 - e^2)(1 + 3c/64) g_0 c_D */
    return -2.0 * one_m_e2 * y
           + (5.0 / 32.0) * one_m_e2 * (1.0 + 3.0 * c / 64.0) * g0 * cd + 0.0;
}

/* (E1)-(E10) at phi > 0 for smooth spheres, first Sonine. */
static void
transport_dense_impl(double e, double phi, ew_g0_form form, ew_transport *t,
                     double *g0_out)
{
    const double one_m_e = 1.0 - e, one_p_e = 1.0 + e;
    const transport_freq f = frequencies_impl(e, EW_TRANSPORT_FIRST);
    const double a2 = f.a2;
    double dg;
    const double g0 = ew_g0_slope(phi, form, &dg);
    const double y = phi * g0;                       /* phi g_0 */
    const double L = phi * dg / g0;                  /* phi d ln g_0/d phi */
    const double Z = 1.0 + 2.0 * one_p_e * y;        /* p* (D2) */
    /* (E1) the collision frequencies are g_0 times the dilute ones */
    const double zeta = g0 * f.zeta;
    const double nu_eta = g0 * f.nu_eta, nu_kappa = g0 * f.nu_kappa;
    /* (E2) the kinetic part of the shear viscosity */
    const double eta_k = (1.0 - 0.4 * one_p_e * (1.0 - 3.0 * e) * y)
                         / (nu_eta - 0.5 * zeta);
    /* (E3) the bulk viscosity (128/(5 pi)) phi^2 g_0 (1 + e)(1 - a_2/16) */
    const double eta_b = (128.0 / (5.0 * TRANSPORT_PI)) * phi * y * one_p_e
                         * (1.0 - a2 / 16.0);
    /* (E5) the kinetic part of the thermal conductivity */
    const double kappa_k = (2.0 / 3.0)
        * (1.0 + (1.0 + Z) * a2
           + 0.6 * y * one_p_e * one_p_e
             * (2.0 * e - 1.0 + 2.0 * a2 * (0.5 * one_p_e
                                            - 5.0 / (3.0 * one_p_e))))
        / (nu_kappa - 2.0 * zeta);
    /* (E7) the kinetic part of mu; D = d(phi p*)/d phi.  Its density
       factors are 1 + L = n d ln zeta_0/d n and 1 + L/2, with d ln g_0
       (MFiX's transcription has d g_0: docs/transport.md) */
    const double D = Z + 2.0 * one_p_e * y * (1.0 + L);
    const double mu_k = 2.0
        * ((1.0 + L) * zeta * kappa_k + (2.0 / 3.0) * D * a2
           - 0.8 * y * (1.0 + 0.5 * L) * one_p_e
             * (e * one_m_e + 0.5 * a2 * (4.0 / 3.0 + e * one_m_e)))
        / (2.0 * nu_kappa - 3.0 * zeta);

    t->variant = EW_TRANSPORT_FIRST;
    t->a2 = a2 + 0.0;
    t->zeta_star = zeta;
    /* (E4) */
    t->eta_star = eta_k * (1.0 + 0.8 * y * one_p_e) + 0.6 * eta_b;
    t->eta_b_star = eta_b;
    /* (E6) */
    t->kappa_star = kappa_k * (1.0 + 1.2 * y * one_p_e)
                    + (256.0 / (25.0 * TRANSPORT_PI)) * phi * y * one_p_e
                      * (1.0 + (7.0 / 16.0) * a2);
    /* (E8) */
    t->mu_star = mu_k * (1.0 + 1.2 * y * one_p_e) + 0.0;
    t->zeta_u = zeta_u_dense_impl(e, g0, y, Z, &f);
    t->theta0 = 0.0;
    t->kappa_rot = t->mu_rot = 0.0;
    if (g0_out != NULL)
        *g0_out = g0;
}

void
ew_transport_dense_unchecked(double e, double phi, ew_g0_form form,
                             ew_transport *t, double *g0)
{
    t->e = e;
    t->beta = -1.0;
    t->kappa = 0.4;
    transport_dense_impl(e, phi, form, t, g0);
}

ew_status
ew_transport_dense(const ew_transport_point *p, ew_transport *t, double *g0)
{
    ew_status st;
    double phi;

    if (g0 != NULL)
        *g0 = NAN;
    if (p == NULL || t == NULL)
        return EW_EINVAL;
    phi = p->solid_fraction;
    if (p->g0_form < 0 || p->g0_form >= (int)EW_G0_COUNT) {
        st = ew_transport_compute(p->e, p->beta, p->kappa, p->variant, t);
        transport_fill_nan(t);
        return (st == EW_EINVAL) ? st : EW_EINVAL;
    }
    if (phi == 0.0) {
        st = ew_transport_compute(p->e, p->beta, p->kappa, p->variant, t);
        if (st == EW_SUCCESS && g0 != NULL)
            *g0 = 1.0;
        return st;
    }
    /* the inputs and the variant, as the dilute gas checks them */
    st = ew_transport_compute(p->e, p->beta, p->kappa, p->variant, t);
    if (st != EW_SUCCESS)
        return st;
    if (!(phi > 0.0 && phi < EW_SOLID_FRACTION_MAX) || p->beta != -1.0
        || p->variant == (int)EW_TRANSPORT_MODIFIED) {
        transport_fill_nan(t);
        t->variant = EW_TRANSPORT_AUTO;
        return EW_EDOM;
    }
    transport_dense_impl(p->e, phi, (ew_g0_form)p->g0_form, t, g0);
    return EW_SUCCESS;
}
