/*
 * fuzz_kernels.c -- the pointwise kernels of csrc/analytic/ fed raw bit
 * patterns.
 *
 * Properties: no crash and no undefined behaviour for any input; the
 * array forms agree with the scalar functions within 16 ulp (the header
 * promises a few ulp for each; test_analytic.c asks 4e-16 on its grid, and
 * the fuzzer found the density 4 ulp apart, array 8 ulp and scalar 4 ulp
 * from the exact value, at t = 1e6, h = 50, gamma = 1.667, delta = 0.0195:
 * corpus/kernels/density-array-4-ulp-from-scalar), NaN exactly where the
 * scalar is NaN, for a contiguous block and a stride-0 gamma; and the signs the header
 * promises: u <= 0, 0 < rho <= 1 (1/rho_s >= 1), P >= 0, U' > 0 wherever
 * the result is not NaN.
 */
#include <float.h>

#include "expwave.h"
#include "tests/fuzz/fuzz.h"

enum { NPT = 8 };

static void
arrays_agree(const double *t, const double *h, const double *g,
             const double *d, size_t n)
{
    double out[NPT];
    ptrdiff_t steps[5] = {8, 8, 8, 8, 8};
    char *args[5];
    int k;
    size_t i;

    for (k = 0; k < 4; k++) {
        double (*fn)(double, double, double, double) =
            (k == 0) ? ew_velocity : (k == 1) ? ew_density
            : (k == 2) ? ew_density_simple : ew_pressure;
        void (*afn)(size_t, char *const *, const ptrdiff_t *) =
            (k == 0) ? ew_velocity_array : (k == 1) ? ew_density_array
            : (k == 2) ? ew_density_simple_array : ew_pressure_array;
        int pass;
        for (pass = 0; pass < 2; pass++) {
            args[0] = (char *)t;
            args[1] = (char *)h;
            args[2] = (char *)g;
            args[3] = (char *)d;
            args[4] = (char *)out;
            steps[2] = pass ? 0 : 8;          /* stride 0: one gamma */
            afn(n, args, steps);
            for (i = 0; i < n; i++) {
                const double gi = pass ? g[0] : g[i];
                const double s = fn(t[i], h[i], gi, d[i]);
                FZ_ASSERT(fz_close(out[i], s, 16 * DBL_EPSILON),
                          "kernel %d point %zu (t=%a h=%a g=%a d=%a): array %a, "
                          "scalar %a", k, i, t[i], h[i], gi, d[i], out[i], s);
            }
        }
    }
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    double t[NPT], h[NPT], g[NPT], d[NPT];
    size_t i, n = 1 + fz_u8(&in) % NPT;

    fz_setup();

    for (i = 0; i < n; i++) {
        /* raw bits, or values near the physical domain so that the
           interesting branches (head, tail, gamma -> 1) are reached */
        t[i] = fz_param(&in, 0.0, 1e6);
        h[i] = fz_param(&in, 0.0, 50.0);
        g[i] = fz_param(&in, 1.0, 5.0 / 3.0);
        d[i] = fz_param(&in, 0.0, 5.0);
    }
    for (i = 0; i < n; i++) {
        double u = ew_velocity(t[i], h[i], g[i], d[i]);
        double r = ew_density(t[i], h[i], g[i], d[i]);
        double rs = ew_density_simple(t[i], h[i], g[i], d[i]);
        double P = ew_pressure(t[i], h[i], g[i], d[i]);
        double U = ew_terminal_velocity(h[i], g[i], d[i]);
        double dU = ew_dU(d[i] * h[i], g[i]);
        double a, b, c;
        FZ_ASSERT(isnan(u) || u <= 0.0, "u = %a", u);
        FZ_ASSERT(isnan(r) || (r >= 0.0 && r <= 1.0), "rho = %a", r);
        FZ_ASSERT(isnan(rs) || (rs >= 0.0 && rs <= 1.0), "rho_simple = %a", rs);
        FZ_ASSERT(isnan(P) || P >= 0.0, "P = %a", P);
        FZ_ASSERT(isnan(U) || U <= 0.0, "U = %a", U);
        FZ_ASSERT(isnan(dU) || dU >= 0.0, "U' = %a", dU);
        (void)ew_wave_head(t[i], d[i]);
        (void)ew_U(h[i], g[i]);
        ew_classical(t[i], h[i], g[i], &a, &b, &c);
        FZ_ASSERT(isnan(b) || b <= 0.0, "classical u = %a", b);
        ew_head(t[i], h[i], g[i], d[i], &a, &b, &c);
        ew_tail(t[i], h[i], g[i], d[i], &a, &b, &c);
        (void)ew_density_curve(t[i] * 1e-6, h[i], g[i]);
        (void)ew_density_curve_classical(t[i] * 1e-6, h[i], g[i]);
        (void)ew_velocity_curve(d[i], h[i], g[i]);
        (void)ew_swept_energy(t[i], g[i], d[i]);
        (void)ew_approx_energy(t[i], d[i]);
    }
    arrays_agree(t, h, g, d, n);
    return 0;
}
