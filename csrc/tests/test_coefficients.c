/* test_coefficients.c -- C tests of the collision closure. */
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>

#include "expwave.h"
#include "tests/ew_test.h"

static void
test_limits(ew_test_state *t)
{
    ew_coefficients c;
    double e;

    /* Smooth spheres: alpha_t = 4/3, C_1 = 0, gamma = 5/3, (55). */
    for (e = 0.1; e <= 1.0 + 1e-12; e += 0.1) {
        double ee = fmin(e, 1.0);
        EW_CHECK(t, ew_coefficients_compute(ee, -1.0, 0.4, 1.0, &c) == EW_SUCCESS,
                 "smooth e=%g", ee);
        EW_CHECK_REL(t, c.alpha_t, 4.0 / 3.0, 1e-15, "smooth alpha_t");
        EW_CHECK(t, c.C1 == 0.0 && c.theta == 0.0, "smooth C1, theta");
        EW_CHECK_REL(t, c.gamma, 5.0 / 3.0, 1e-15, "smooth gamma");
        EW_CHECK_REL(t, c.delta, sqrt(4.0 * M_PI / 15.0) * (1.0 - ee * ee),
                     1e-14, "smooth delta (55)");
        EW_CHECK(t, c.valid == 1 && isfinite(c.relax_ratio) + isinf(c.relax_ratio),
                 "smooth valid");
    }
    /* Elastic, perfectly rough: theta_0 = 1, C_0 = C_1 = 0, gamma = 4/3. */
    EW_CHECK(t, ew_coefficients_compute(1.0, 1.0, 0.4, 1.0, &c) == EW_SUCCESS, "rough");
    EW_CHECK(t, c.theta == 1.0, "rough theta %.17g", c.theta);
    EW_CHECK(t, c.C0 == 0.0 && c.C1 == 0.0 && c.delta == 0.0, "rough C0 C1 delta");
    EW_CHECK_REL(t, c.alpha_t, 2.0 / 3.0, 1e-15, "rough alpha_t");
    EW_CHECK_REL(t, c.gamma, 4.0 / 3.0, 1e-15, "rough gamma");
    EW_CHECK_REL(t, c.U_esc, 6.0, 1e-14, "rough U_esc");
}

static void
test_samples(ew_test_state *t)
{
    /* e, beta, theta_0, alpha_t, C_0, C_1, gamma, delta (docs/closure.md). */
    static const double tab[][8] = {
        {1.0, 0.0, 0.4, 0.952380952381, -0.665637745869, -0.0512820512821,
         1.50061050061, 0.393716487885},
        {0.9, 1.0, 1.12312379718, 0.628005458327, -0.118511001198,
         0.089293013931, 1.28596447909, 0.0932497065383},
        {0.9, 0.5, 0.867077381262, 0.71412858766, -0.657113072778,
         0.121252027398, 1.31376952429, 0.479708383466}};
    size_t i;
    for (i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        ew_coefficients c;
        ew_coefficients_compute(tab[i][0], tab[i][1], 0.4, 1.0, &c);
        /* the table has 12 significant digits */
        EW_CHECK_REL(t, c.theta, tab[i][2], 1e-11, "theta_0");
        EW_CHECK_REL(t, c.alpha_t, tab[i][3], 1e-11, "alpha_t");
        EW_CHECK_REL(t, c.C0, tab[i][4], 1e-11, "C_0");
        EW_CHECK_REL(t, c.C1, tab[i][5], 1e-11, "C_1");
        EW_CHECK_REL(t, c.gamma, tab[i][6], 1e-11, "gamma");
        EW_CHECK_REL(t, c.delta, tab[i][7], 1e-11, "delta");
    }
}

static void
test_domain(ew_test_state *t)
{
    ew_coefficients c;
    double b;
    EW_CHECK(t, ew_coefficients_compute(0.0, 0.0, 0.4, 1.0, &c) == EW_EDOM, "e=0");
    EW_CHECK(t, isnan(c.gamma), "NaN on EDOM");
    EW_CHECK(t, ew_coefficients_compute(1.1, 0.0, 0.4, 1.0, &c) == EW_EDOM, "e>1");
    EW_CHECK(t, ew_coefficients_compute(0.9, -1.5, 0.4, 1.0, &c) == EW_EDOM, "beta<-1");
    EW_CHECK(t, ew_coefficients_compute(0.9, 0.0, 0.7, 1.0, &c) == EW_EDOM, "kappa");
    EW_CHECK(t, ew_coefficients_compute(NAN, 0.0, 0.4, 1.0, &c) == EW_EDOM, "NaN e");
    EW_CHECK(t, ew_coefficients_compute(0.9, 0.0, 0.4, -1.0, &c) == EW_EDOM, "relax_min");
    EW_CHECK(t, ew_coefficients_compute(0.9, 0.0, 0.4, 1.0, NULL) == EW_EINVAL, "NULL");
    EW_CHECK(t, ew_beta_min(2.0, 0.4, 1.0, &b) == EW_EDOM && isnan(b), "beta_min EDOM");
}

static void
test_beta_min(ew_test_state *t)
{
    static const double es[] = {0.9, 0.8, 0.7};
    double b;
    size_t i;

    EW_CHECK(t, ew_beta_min(1.0, 0.4, 1.0, &b) == EW_SUCCESS && b == -1.0,
             "beta_min(1) = %.17g", b);
    for (i = 0; i < sizeof es / sizeof es[0]; i++) {
        ew_coefficients c;
        double below;
        EW_CHECK(t, ew_beta_min(es[i], 0.4, 1.0, &b) == EW_SUCCESS, "beta_min status");
        EW_CHECK(t, b > -1.0 && b < 1.0, "beta_min(%g) = %g", es[i], b);
        ew_coefficients_compute(es[i], b, 0.4, 1.0, &c);
        EW_CHECK(t, c.valid, "valid at beta_min(%g) = %.17g", es[i], b);
        below = b - 1e-9;
        ew_coefficients_compute(es[i], below, 0.4, 1.0, &c);
        EW_CHECK(t, !c.valid, "invalid below beta_min(%g)", es[i]);
        printf("beta_min(e=%.1f, kappa=0.4) = %.15f\n", es[i], b);
    }
}

int
main(void)
{
    ew_test_state t = {"test_coefficients", 0, 0};
    gsl_set_error_handler_off();
    test_limits(&t);
    test_samples(&t);
    test_domain(&t);
    test_beta_min(&t);
    return ew_test_summary(&t);
}
