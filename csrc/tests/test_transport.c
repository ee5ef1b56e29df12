/* test_transport.c -- C tests of the Navier-Stokes transport coefficients. */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include <gsl/gsl_errno.h>

#include "expwave.h"
#include "tests/ew_test.h"

/* |got - want| <= half a unit of the last printed digit */
static int
printed_ok(double got, double want, double unit)
{
    return fabs(got - want) <= 0.5 * unit;
}

static void
test_elastic_limit(ew_test_state *t)
{
    static const int variants[] = {EW_TRANSPORT_AUTO, EW_TRANSPORT_FIRST,
                                   EW_TRANSPORT_MODIFIED};
    size_t i;
    for (i = 0; i < 3; i++) {
        ew_transport r;
        double e = 1.0;
        int k;
        EW_CHECK(t, ew_transport_compute(1.0, -1.0, 0.4, variants[i], &r)
                    == EW_SUCCESS, "e = 1");
        EW_CHECK(t, r.eta_star == 1.0 && r.kappa_star == 1.0, "e = 1: eta* %.17g"
                 " kappa* %.17g", r.eta_star, r.kappa_star);
        EW_CHECK(t, r.mu_star == 0.0 && r.zeta_star == 0.0 && r.a2 == 0.0
                 && !signbit(r.mu_star) && !signbit(r.a2),
                 "e = 1: mu* %g zeta* %g a2 %g", r.mu_star, r.zeta_star, r.a2);
        /* e = 1 - eps: every deviation from the elastic values is O(1 - e),
           with no cancellation: it is a few (1 - e), never 0 or noise */
        for (k = 0; k < 4; k++)
            e = nextafter(e, 0.0);
        ew_transport_compute(e, -1.0, 0.4, variants[i], &r);
        EW_CHECK(t, r.zeta_star > 0.0 && r.zeta_star < 4.0 * (1.0 - e),
                 "zeta* at 1-4ulp = %g", r.zeta_star);
        EW_CHECK(t, r.mu_star > 0.0 && r.mu_star < 4.0 * (1.0 - e),
                 "mu* at 1-4ulp = %g", r.mu_star);
        EW_CHECK(t, r.a2 < 0.0 && r.a2 > -(1.0 - e), "a2 at 1-4ulp = %g", r.a2);
        EW_CHECK(t, fabs(r.eta_star - 1.0) <= 4.0 * DBL_EPSILON
                 && fabs(r.kappa_star - 1.0) <= 4.0 * DBL_EPSILON,
                 "eta* %.17g kappa* %.17g at 1-4ulp", r.eta_star, r.kappa_star);
    }
}

/* eta* >= 1, kappa* >= 1 to the last bit next to e = 1 (their deviations
   are formed without cancellation), and the deviations grow like 1 - e. */
static void
test_next_to_elastic(ew_test_state *t)
{
    int v, k;
    for (v = EW_TRANSPORT_FIRST; v <= EW_TRANSPORT_MODIFIED; v++) {
        double e = 1.0;
        int bad = 0;
        for (k = 1; k <= 100000; k++) {
            ew_transport r;
            e = nextafter(e, 0.0);
            ew_transport_compute(e, -1.0, 0.4, v, &r);
            bad += !(r.eta_star >= 1.0 && r.kappa_star >= 1.0
                     && r.mu_star > 0.0 && r.zeta_star > 0.0);
        }
        EW_CHECK(t, bad == 0, "variant %d: %d of 1e5 points next to e = 1 "
                 "below the elastic values", v, bad);
        {
            ew_transport r;
            ew_transport_compute(1.0 - 1e-8, -1.0, 0.4, v, &r);
            EW_CHECK(t, r.kappa_star - 1.0 > 0.1e-8 && r.kappa_star - 1.0 < 1e-8
                     && r.eta_star - 1.0 > 0.1e-8 && r.eta_star - 1.0 < 1e-8,
                     "variant %d at 1 - 1e-8: eta* - 1 = %g, kappa* - 1 = %g",
                     v, r.eta_star - 1.0, r.kappa_star - 1.0);
        }
    }
}

/* The check values at e = 0.9, first Sonine (docs/transport.md): the
   digits the literature prints. */
static void
test_check_values(ew_test_state *t)
{
    ew_transport r;
    ew_transport_compute(0.9, -1.0, 0.4, EW_TRANSPORT_FIRST, &r);
    EW_CHECK(t, r.variant == EW_TRANSPORT_FIRST, "variant %d", (int)r.variant);
    EW_CHECK(t, printed_ok(2.0 * r.a2, -0.029, 1e-3), "c* = %.6f", 2.0 * r.a2);
    EW_CHECK(t, printed_ok(r.zeta_star, 0.079, 1e-3), "zeta* = %.6f", r.zeta_star);
    EW_CHECK(t, printed_ok(r.eta_star, 1.043, 1e-3), "eta* = %.6f", r.eta_star);
    EW_CHECK(t, printed_ok(r.kappa_star, 1.068, 1e-3), "kappa* = %.6f",
             r.kappa_star);
    EW_CHECK(t, printed_ok(r.mu_star, 0.116, 1e-3), "mu* = %.6f", r.mu_star);
    /* the automatic variant is the first Sonine one at e = 0.9 */
    {
        ew_transport a;
        ew_transport_compute(0.9, -1.0, 0.4, EW_TRANSPORT_AUTO, &a);
        EW_CHECK(t, a.variant == EW_TRANSPORT_FIRST && a.eta_star == r.eta_star
                 && a.kappa_star == r.kappa_star && a.mu_star == r.mu_star,
                 "auto at 0.9");
    }
}

/* The variants share a_2 and zeta*, and differ only through the a_2 terms
   of nu_eta, nu_kappa: they coincide where a_2 = 0, at e = 1/sqrt 2 up to
   the rounding of a_2 itself. */
static void
test_variants(ew_test_state *t)
{
    ew_transport f, m;
    const double e0 = 1.0 / sqrt(2.0);
    ew_transport_compute(0.5, -1.0, 0.4, EW_TRANSPORT_FIRST, &f);
    ew_transport_compute(0.5, -1.0, 0.4, EW_TRANSPORT_MODIFIED, &m);
    EW_CHECK(t, f.a2 == m.a2 && f.zeta_star == m.zeta_star, "shared a2, zeta*");
    /* at strong dissipation the modified kappa* and mu* are lower */
    EW_CHECK(t, m.kappa_star < f.kappa_star && m.mu_star < f.mu_star
             && m.eta_star < f.eta_star, "e = 0.5: modified %g %g %g, first "
             "%g %g %g", m.eta_star, m.kappa_star, m.mu_star, f.eta_star,
             f.kappa_star, f.mu_star);
    ew_transport_compute(e0, -1.0, 0.4, EW_TRANSPORT_FIRST, &f);
    ew_transport_compute(e0, -1.0, 0.4, EW_TRANSPORT_MODIFIED, &m);
    EW_CHECK(t, fabs(f.a2) < 1e-15, "a2(1/sqrt 2) = %g", f.a2);
    EW_CHECK_REL(t, m.eta_star, f.eta_star, 1e-14, "eta* at a2 = 0");
    EW_CHECK_REL(t, m.kappa_star, f.kappa_star, 1e-14, "kappa* at a2 = 0");
    EW_CHECK_REL(t, m.mu_star, f.mu_star, 1e-14, "mu* at a2 = 0");
}

/* AUTO switches at e = 0.7: modified at and below, first Sonine above.
   The coefficients jump there by the difference of the two variants,
   small because a_2(0.7) = 1.3e-3: a few parts in 1e3. */
static void
test_auto_switch(ew_test_state *t)
{
    const double e_lo = EW_TRANSPORT_E_MODIFIED;
    const double e_hi = nextafter(e_lo, 1.0);
    ew_transport lo, hi;
    ew_transport_compute(e_lo, -1.0, 0.4, EW_TRANSPORT_AUTO, &lo);
    ew_transport_compute(e_hi, -1.0, 0.4, EW_TRANSPORT_AUTO, &hi);
    EW_CHECK(t, lo.variant == EW_TRANSPORT_MODIFIED
             && hi.variant == EW_TRANSPORT_FIRST, "auto: %d at 0.7, %d above",
             (int)lo.variant, (int)hi.variant);
    EW_CHECK(t, fabs(hi.eta_star / lo.eta_star - 1.0) < 1e-3
             && fabs(hi.kappa_star / lo.kappa_star - 1.0) < 5e-3
             && fabs(hi.mu_star / lo.mu_star - 1.0) < 1e-2,
             "jump at 0.7: eta* %g, kappa* %g, mu* %g (relative)",
             hi.eta_star / lo.eta_star - 1.0, hi.kappa_star / lo.kappa_star - 1.0,
             hi.mu_star / lo.mu_star - 1.0);
    EW_CHECK(t, hi.eta_star != lo.eta_star, "there is a jump");
    printf("auto variant, jump at e = 0.7: eta* %+.2e, kappa* %+.2e, mu* %+.2e"
           " (relative)\n", hi.eta_star / lo.eta_star - 1.0,
           hi.kappa_star / lo.kappa_star - 1.0, hi.mu_star / lo.mu_star - 1.0);
}

/* Positive, finite coefficients on all of (0, 1]. */
static void
test_grid(ew_test_state *t)
{
    int i, v;
    for (v = EW_TRANSPORT_FIRST; v <= EW_TRANSPORT_MODIFIED; v++)
        for (i = 1; i <= 1000; i++) {
            ew_transport r;
            const double e = i / 1000.0;
            ew_transport_compute(e, -1.0, 0.4, v, &r);
            EW_CHECK(t, isfinite(r.eta_star) && r.eta_star >= 1.0
                     && isfinite(r.kappa_star) && r.kappa_star >= 1.0
                     && isfinite(r.mu_star) && r.mu_star >= 0.0
                     && r.zeta_star >= 0.0, "variant %d e = %g: %g %g %g", v,
                     e, r.eta_star, r.kappa_star, r.mu_star);
        }
}

static void
test_domain(ew_test_state *t)
{
    static const double bad[][3] = {
        {0.0, -1.0, 0.4}, {-0.1, -1.0, 0.4}, {1.0000000000000002, -1.0, 0.4},
        {NAN, -1.0, 0.4}, {0.9, -1.0, 0.0}, {0.9, -1.0, 0.7},
        {0.9, -1.0, NAN}, {0.9, NAN, 0.4}, {0.9, -1.5, 0.4}, {0.9, 1.5, 0.4},
        {0.9, 1.0000000000000002, 0.4}, {0.9, -1.0000000000000002, 0.4}};
    size_t i;
    ew_transport r;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ew_status st = ew_transport_compute(bad[i][0], bad[i][1], bad[i][2],
                                            EW_TRANSPORT_AUTO, &r);
        EW_CHECK(t, st == EW_EDOM && isnan(r.eta_star) && isnan(r.kappa_star)
                 && isnan(r.mu_star) && isnan(r.zeta_star) && isnan(r.a2)
                 && isnan(r.eta_b_star) && isnan(r.zeta_u) && isnan(r.theta0),
                 "bad input %zu: status %d", i, (int)st);
    }
    /* eta_t below EW_TRANSPORT_ETA_T_MIN: refused, not NaN with EW_SUCCESS */
    EW_CHECK(t, ew_transport_compute(1.0, 1.0, 5e-324, EW_TRANSPORT_AUTO, &r)
             == EW_EDOM && isnan(r.eta_star) && isnan(r.theta0),
             "rough, kappa = 5e-324");
    EW_CHECK(t, ew_transport_compute(0.9, 0.5, 1e-300, EW_TRANSPORT_AUTO, &r)
             == EW_EDOM, "rough, kappa = 1e-300");
    EW_CHECK(t, ew_transport_compute(1.0, 1.0, 1e-140, EW_TRANSPORT_AUTO, &r)
             == EW_SUCCESS && isfinite(r.kappa_star) && r.theta0 == 1.0,
             "rough, kappa = 1e-140");
    /* the modified approximation exists for smooth spheres only */
    EW_CHECK(t, ew_transport_compute(0.9, 0.5, 0.4, EW_TRANSPORT_MODIFIED, &r)
             == EW_EDOM && isnan(r.eta_star) && isnan(r.eta_b_star),
             "modified, rough");
    EW_CHECK(t, ew_transport_compute(0.9, -1.0, 0.4, -1, &r) == EW_EINVAL
             && isnan(r.eta_star), "variant -1");
    EW_CHECK(t, ew_transport_compute(0.9, -1.0, 0.4,
                                     EW_TRANSPORT_VARIANT_COUNT, &r)
             == EW_EINVAL, "variant COUNT");
    EW_CHECK(t, ew_transport_compute(0.9, -1.0, 0.4, 0, NULL) == EW_EINVAL,
             "NULL");
    EW_CHECK(t, ew_transport_compute(1e-300, -1.0, EW_KAPPA_MAX,
                                     EW_TRANSPORT_FIRST, &r) == EW_SUCCESS
             && isfinite(r.mu_star), "e = 1e-300, kappa = 2/3");
}

/* Rough spheres: the elastic perfectly rough gas (Pidduck; Chapman &
   Cowling 11.6), the closure's theta_0 and C_1, and the smooth fields. */
static void
test_rough(ew_test_state *t)
{
    static const double ks[] = {0.05, 0.2, 0.4, 2.0 / 3.0};
    static const double pts[][3] = {{0.9, 0.5, 0.4}, {0.5, 0.0, 0.1},
                                    {0.99, -0.9, 2.0 / 3.0}, {0.3, 1.0, 0.4}};
    ew_transport r;
    ew_coefficients c;
    size_t i;

    for (i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        const double K = ks[i];
        const double eta = 6.0 * (1 + K) * (1 + K) / (6.0 + 13.0 * K);
        const double eta_b = (1 + K) * (1 + K) / (10.0 * K);
        const double lam = 12.0 * (1 + K) * (1 + K) * (37 + 151 * K + 50 * K * K)
                           / (25.0 * (12 + 75 * K + 101 * K * K + 102 * K * K * K));
        ew_status st = ew_transport_compute(1.0, 1.0, K, EW_TRANSPORT_AUTO, &r);
        EW_CHECK(t, st == EW_SUCCESS && r.variant == EW_TRANSPORT_FIRST
                 && r.theta0 == 1.0 && r.zeta_star == 0.0 && r.mu_star == 0.0
                 && r.zeta_u == 0.0, "Pidduck K=%g: exact zeros", K);
        EW_CHECK(t, fabs(r.eta_star / eta - 1) < 1e-15
                 && fabs(r.eta_b_star / eta_b - 1) < 1e-15
                 && fabs(r.kappa_star / lam - 1) < 4e-15,
                 "Pidduck K=%g: eta* %.17g/%.17g eta_b* %.17g/%.17g "
                 "kappa* %.17g/%.17g", K, r.eta_star, eta, r.eta_b_star,
                 eta_b, r.kappa_star, lam);
    }
    for (i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        ew_status st = ew_transport_compute(pts[i][0], pts[i][1], pts[i][2],
                                            EW_TRANSPORT_FIRST, &r);
        ew_coefficients_compute(pts[i][0], pts[i][1], pts[i][2], 0.0, &c);
        EW_CHECK(t, st == EW_SUCCESS && r.theta0 == c.theta && r.a2 == 0.0
                 && fabs(r.zeta_u + (2.0 / 3.0) * c.C1 / (1 + c.theta))
                    <= 1e-15 + 1e-14 * fabs(c.C1)
                 && fabs(r.zeta_star - (5.0 / 3.0) * c.z) <= 1e-16
                 && r.eta_star > 0 && r.kappa_star > 0 && r.mu_star >= 0
                 && r.eta_b_star > 0,
                 "rough point %zu against the closure", i);
    }
    /* the rotational parts of the heat fluxes, X_rot/(X_tr + X_rot) and
       Y_rot/(Y_tr + Y_rot) of (R7), (R8), from a NumPy solve of (R6) */
    ew_transport_compute(0.9, 0.5, 0.4, EW_TRANSPORT_AUTO, &r);
    EW_CHECK(t, fabs(r.kappa_rot - 0.3560144560435271) < 1e-13
             && fabs(r.mu_rot - 0.365258155064311) < 1e-13,
             "rough (0.9, 0.5): kappa_rot %.16g, mu_rot %.16g", r.kappa_rot,
             r.mu_rot);
    ew_transport_compute(0.9, -1.0, 0.4, EW_TRANSPORT_AUTO, &r);
    EW_CHECK(t, r.kappa_rot == 0.0 && r.mu_rot == 0.0,
             "smooth: no rotational heat flux");
    EW_CHECK(t, r.eta_b_star == 0.0 && r.zeta_u == 0.0 && r.theta0 == 0.0,
             "smooth: no bulk viscosity, no div-u term, theta_0 = 0");
}

/* The Enskog gas (ew_transport_dense): phi = 0 is ew_transport_compute bit
   for bit; the elastic limit is Chapman & Cowling's Enskog gas; the
   refusals. */
static void
test_dense(ew_test_state *t)
{
    const double pi = 3.14159265358979323846;
    ew_transport_point q = {0.9, -1.0, 0.4, 0.0, EW_G0_CARNAHAN_STARLING,
                            EW_TRANSPORT_AUTO};
    ew_transport a, b;
    double g0, y, eta, kap;

    ew_transport_compute(0.9, -1.0, 0.4, EW_TRANSPORT_AUTO, &a);
    EW_CHECK(t, ew_transport_dense(&q, &b, &g0) == EW_SUCCESS && g0 == 1.0
             && a.eta_star == b.eta_star && a.kappa_star == b.kappa_star
             && a.mu_star == b.mu_star && a.zeta_star == b.zeta_star,
             "phi = 0: the dilute gas");
    q.e = 1.0;
    q.solid_fraction = 0.3;
    EW_CHECK(t, ew_transport_dense(&q, &b, &g0) == EW_SUCCESS, "phi = 0.3");
    y = 4.0 * 0.3 * g0;
    eta = 1.0 / g0 + 3.2 * 0.3 + (64.0 / 25.0) * (1.0 + 12.0 / pi) * 0.09 * g0;
    kap = ((1.0 + 0.6 * y) * (1.0 + 0.6 * y) + 32.0 / (25.0 * pi) * y * y) / g0;
    EW_CHECK(t, fabs(b.eta_star - eta) < 4e-15 * eta
             && fabs(b.kappa_star - kap) < 4e-15 * kap,
             "Enskog: eta* %.17g (%.17g), kappa* %.17g (%.17g)", b.eta_star,
             eta, b.kappa_star, kap);
    EW_CHECK(t, b.zeta_star == 0.0 && b.mu_star == 0.0 && b.zeta_u == 0.0,
             "e = 1: no cooling, mu, zeta_U");
    q.beta = 0.5;
    EW_CHECK(t, ew_transport_dense(&q, &b, &g0) == EW_EDOM && isnan(b.eta_star)
             && isnan(g0), "rough and dense: EW_EDOM");
    q.beta = -1.0;
    q.variant = EW_TRANSPORT_MODIFIED;
    EW_CHECK(t, ew_transport_dense(&q, &b, NULL) == EW_EDOM, "modified, dense");
    q.variant = EW_TRANSPORT_FIRST;
    q.solid_fraction = EW_SOLID_FRACTION_MAX;
    EW_CHECK(t, ew_transport_dense(&q, &b, NULL) == EW_EDOM, "phi_max");
    q.solid_fraction = NAN;
    EW_CHECK(t, ew_transport_dense(&q, &b, NULL) == EW_EDOM, "phi NaN");
    q.solid_fraction = 0.1;
    q.g0_form = EW_G0_COUNT;
    EW_CHECK(t, ew_transport_dense(&q, &b, NULL) == EW_EINVAL, "bad form");
    EW_CHECK(t, ew_transport_dense(NULL, &b, NULL) == EW_EINVAL
             && ew_transport_dense(&q, NULL, NULL) == EW_EINVAL, "NULL");
}

int
main(void)
{
    ew_test_state t = {"test_transport", 0, 0};
    gsl_set_error_handler_off();
    test_elastic_limit(&t);
    test_next_to_elastic(&t);
    test_check_values(&t);
    test_variants(&t);
    test_auto_switch(&t);
    test_grid(&t);
    test_domain(&t);
    test_rough(&t);
    test_dense(&t);
    return ew_test_summary(&t);
}
