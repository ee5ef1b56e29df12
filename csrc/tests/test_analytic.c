/* test_analytic.c -- C tests of the analytic solution, its curves and
   integrals (the mpmath comparisons are in tests/test_analytic_accuracy.py). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "expwave.h"
#include "tests/ew_test.h"

#define G53 (5.0 / 3.0)

static void
test_limits(ew_test_state *t)
{
    double r, u, P, H;
    const double ts[] = {1e-6, 0.5, 3.0, 1e4};
    size_t i;

    /* U(0) = -U_esc, U'(0) = U_esc (3/2 + 1/(4 gamma)) */
    EW_CHECK_REL(t, ew_U(0.0, G53), -2.0 / (G53 - 1.0), 1e-15, "U(0)");
    EW_CHECK_REL(t, ew_dU(0.0, G53), 2.0 / (G53 - 1.0) * (1.5 + 0.25 / G53),
                 2e-15, "U'(0)");
    /* U' is continuous across the switch of formula at x = 1/2 */
    EW_CHECK_REL(t, ew_dU(0.5, 1.4), ew_dU(nextafter(0.5, 0.0), 1.4), 1e-15,
                 "U' at x = 1/2");
    EW_CHECK(t, ew_terminal_velocity(5.0, G53, 0.0) == -2.0 / (G53 - 1.0),
             "U at delta = 0");
    /* wave head (12) */
    EW_CHECK(t, ew_wave_head(2.0, 0.0) == 2.0, "H at delta = 0");
    EW_CHECK_REL(t, ew_wave_head(2.0, 0.5), log(2.0) / 0.5, 1e-15, "H(2)");
    EW_CHECK_REL(t, ew_wave_head(2.0, 1e-20), 2.0, 1e-15, "H, tiny delta");

    for (i = 0; i < sizeof ts / sizeof ts[0]; i++) {
        const double tt = ts[i];
        H = ew_wave_head(tt, 0.7);
        /* undisturbed state, exactly, at and ahead of the head */
        EW_CHECK(t, ew_velocity(tt, H, G53, 0.7) == 0.0, "u at head");
        EW_CHECK(t, ew_density(tt, 1e4, G53, 0.7) == 1.0, "rho ahead");
        EW_CHECK(t, ew_density_simple(tt, H, G53, 0.7) == 1.0, "rho_s ahead");
        EW_CHECK_REL(t, ew_pressure(tt, 1e4, G53, 0.7),
                     1.0 / ((1.0 + 0.7 * tt) * (1.0 + 0.7 * tt)), 5e-16, "P ahead");
        /* delta = 0: the classical solution (13) */
        ew_classical(tt, 0.3 * tt, G53, &r, &u, &P);
        EW_CHECK_REL(t, ew_velocity(tt, 0.3 * tt, G53, 0.0), u, 1e-15, "u_c");
        EW_CHECK_REL(t, ew_density(tt, 0.3 * tt, G53, 0.0), r, 1e-15, "rho_c");
        EW_CHECK_REL(t, r, pow(0.3, 0.75), 1e-15, "rho_c value");
        EW_CHECK_REL(t, P, pow(r, G53), 1e-15, "P_c value");
    }
    /* out of domain and NaN */
    EW_CHECK(t, isnan(ew_velocity(-1.0, 0.5, G53, 1.0)), "t < 0");
    EW_CHECK(t, isnan(ew_density(1.0, -0.5, G53, 1.0)), "h < 0");
    EW_CHECK(t, isnan(ew_pressure(1.0, 0.5, 1.0, 1.0)), "gamma = 1");
    EW_CHECK(t, isnan(ew_pressure(1.0, 0.5, 1.7, 1.0)), "gamma > 5/3");
    EW_CHECK(t, isnan(ew_density_simple(1.0, 0.5, G53, -1.0)), "delta < 0");
    EW_CHECK(t, isnan(ew_velocity(NAN, 0.5, G53, 1.0)), "NaN");
    ew_head(1.0, 0.5, G53, NAN, &r, &u, &P);
    EW_CHECK(t, isnan(r) && isnan(u) && isnan(P), "head NaN");
    /* t = inf: u -> U(x), rho -> 0 */
    EW_CHECK(t, ew_velocity(INFINITY, 0.4, G53, 1.0) == ew_U(0.4, G53), "u(inf)");
    EW_CHECK(t, ew_density(INFINITY, 0.4, G53, 1.0) == 0.0, "rho(inf)");
    /* no overflow for x > 354 */
    EW_CHECK(t, isfinite(ew_velocity(1e300, 400.0, G53, 1.0))
             && ew_velocity(1e300, 400.0, G53, 1.0) < 0.0, "x = 400");
}

static void
test_arrays(ew_test_state *t)
{
    enum { N = 1000 };
    static double T[N], Hh[N], G[2 * N], D[N], O[N];
    const double g1 = G53;
    ptrdiff_t steps[5];
    char *args[5];
    int i, k, mism = 0;

    for (i = 0; i < N; i++) {
        T[i] = 0.01 + 0.37 * i;
        D[i] = (i % 5 == 0) ? 0.0 : 0.1 * (i % 7);
        Hh[i] = ew_wave_head(T[i], D[i]) * ((i % 11) / 9.0);
        G[2 * i] = (i % 3 == 0) ? g1 : 1.2;
        G[2 * i + 1] = -1.0;
    }
    for (k = 0; k < 4; k++) {
        double (*fn)(double, double, double, double) =
            (k == 0) ? ew_velocity : (k == 1) ? ew_density
            : (k == 2) ? ew_density_simple : ew_pressure;
        void (*afn)(size_t, char *const *, const ptrdiff_t *) =
            (k == 0) ? ew_velocity_array : (k == 1) ? ew_density_array
            : (k == 2) ? ew_density_simple_array : ew_pressure_array;
        args[0] = (char *)T;
        args[1] = (char *)Hh;
        args[2] = (char *)G;            /* strided: every other element */
        args[3] = (char *)D;
        args[4] = (char *)O;
        steps[0] = steps[1] = steps[3] = steps[4] = sizeof(double);
        steps[2] = 2 * sizeof(double);
        afn(N, args, steps);
        for (i = 0; i < N; i++) {
            const double s = fn(T[i], Hh[i], G[2 * i], D[i]);
            if (!(fabs(O[i] - s) <= 4e-16 * fabs(s)))
                mism++;
        }
        /* a uniform gamma (stride 0) */
        args[2] = (char *)&g1;
        steps[2] = 0;
        afn(N, args, steps);
        for (i = 0; i < N; i++) {
            const double s = fn(T[i], Hh[i], g1, D[i]);
            if (!(fabs(O[i] - s) <= 4e-16 * fabs(s)))
                mism++;
        }
    }
    EW_CHECK(t, mism == 0, "array vs scalar: %d mismatches", mism);
}

static void
test_curves(ew_test_state *t)
{
    double xm, Cu, tau;
    int st;

    /* on (50), rho_s of (45) equals C_rho */
    tau = ew_density_curve(0.5, 1.0, G53);
    EW_CHECK_REL(t, ew_density_simple(tau - 1.0, 1.0, G53, 1.0), 0.5, 1e-14,
                 "density curve");
    EW_CHECK(t, ew_density_curve(1.0, 2.0, G53) == exp(2.0), "C_rho = 1 on head");
    EW_CHECK(t, isnan(ew_density_curve(0.0, 1.0, G53)), "C_rho = 0");
    /* velocity curve and its asymptote */
    Cu = 2.0 / (G53 - 1.0) * (1.0 - pow(2.0 / 3.0, (G53 - 1.0) / 2.0));  /* (49) */
    st = ew_x_max(Cu, G53, &xm);
    EW_CHECK(t, st == EW_SUCCESS, "x_max status %d", st);
    EW_CHECK_REL(t, -ew_U(xm, G53), Cu, 1e-15, "|U(x_max)| = C_u");
    tau = ew_velocity_curve(Cu, 0.5 * xm, G53);
    EW_CHECK_REL(t, -ew_velocity(tau - 1.0, 0.5 * xm, G53, 1.0), Cu, 1e-13,
                 "velocity curve");
    EW_CHECK(t, isnan(ew_velocity_curve(Cu, 1.1 * xm, G53)), "beyond x_max");
    EW_CHECK(t, ew_x_max(0.0, G53, &xm) == EW_EDOM && isnan(xm), "C_u = 0");
    EW_CHECK(t, ew_x_max(3.5, G53, &xm) == EW_EDOM, "C_u > U_esc");
    EW_CHECK(t, ew_x_max(1.0, G53, NULL) == EW_EINVAL, "NULL");
}

static void
test_integrals(ew_test_state *t)
{
    ew_escape_result e;
    double v, err, va, ea;
    int st;

    st = ew_escape(G53, &e);
    EW_CHECK(t, st == EW_SUCCESS, "escape status %d", st);
    /* (54), to all printed digits */
    EW_CHECK(t, fabs(e.E_inf - 1.38326) < 5e-6, "E_inf = %.8f", e.E_inf);
    EW_CHECK(t, fabs(e.M_inf - 1.87113) < 5e-6, "M_inf = %.8f", e.M_inf);
    EW_CHECK(t, e.E_err < EW_QUAD_RTOL * e.E_inf && e.M_err < EW_QUAD_RTOL * e.M_inf,
             "escape error estimates %g %g", e.E_err, e.M_err);
    EW_CHECK_REL(t, e.h_m, e.M_inf * e.M_inf / (2.0 * e.E_inf), 1e-15, "h_m");
    EW_CHECK(t, ew_escape(1.0, &e) == EW_EDOM && isnan(e.E_inf), "escape gamma = 1");
    /* E_inf = 3.07 E_a_inf with the factor 5/9 of (60) */
    st = ew_escape(G53, &e);
    EW_CHECK(t, fabs(2.0 * ew_energy_factor(G53, 4.0 / 3.0) * e.E_inf
                     / ew_approx_energy(INFINITY, 1.0) - 3.07) < 5e-3, "3.07");
    /* composite energy: quadrature status, and the tau ~ 7 crossing */
    st = ew_composite_energy(5.0, G53, 1.0, &v, &err);          /* tau = 6 */
    EW_CHECK(t, st == EW_SUCCESS && err < EW_QUAD_RTOL * v, "KE(tau=6)");
    EW_CHECK(t, v < ew_swept_energy(5.0, G53, 1.0), "below bound at tau = 6");
    st = ew_composite_energy(9.0, G53, 1.0, &va, &ea);          /* tau = 10 */
    EW_CHECK(t, st == EW_SUCCESS && va > ew_swept_energy(9.0, G53, 1.0),
             "above bound at tau = 10");
    st = ew_composite_energy(-1.0, G53, 1.0, &v, &err);
    EW_CHECK(t, st == EW_EDOM && isnan(v), "KE bad t");
    st = ew_composite_momentum(0.0, G53, 1.0, &v, &err);
    EW_CHECK(t, st == EW_SUCCESS && v == 0.0, "M(0) = 0");
    EW_CHECK(t, ew_approx_energy(2.0, 0.0) == 2.0, "E_a(delta = 0)");
}

int
main(void)
{
    ew_test_state t = {"test_analytic", 0, 0};
    gsl_set_error_handler_off();
    test_limits(&t);
    test_arrays(&t);
    test_curves(&t);
    test_integrals(&t);
    return ew_test_summary(&t);
}
