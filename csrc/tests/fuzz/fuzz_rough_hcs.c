/*
 * fuzz_rough_hcs.c -- the Sonine homogeneous cooling state of rough
 * spheres from fuzzed parameters.
 *
 * Properties: EW_EDOM exactly for arguments outside the closure's ranges,
 * with NaN results; in range either EW_SUCCESS with a finite theta > 0
 * (0 for beta = -1), finite cumulants (a02 = a11 = NaN for beta = -1), a
 * finite z and the closure's theta_0 as theta_maxwell, or EW_EMAXITER /
 * EW_EFAILED with NaN results; valid implies every defined |a| <= the
 * bound.
 */
#include <math.h>

#include "expwave.h"
#include "tests/fuzz/fuzz.h"

static int
all_nan_impl(const ew_rough_hcs *h)
{
    return isnan(h->theta) && isnan(h->a20) && isnan(h->a02) && isnan(h->a11)
           && isnan(h->z) && isnan(h->zeta_ratio) && !h->valid;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    const double e = fz_param(&in, 0.0, 1.0);
    const unsigned pick = fz_u8(&in);
    const double beta = (pick % 4 == 0) ? -1.0 : fz_param(&in, -1.0, 1.0);
    const double kappa = fz_param(&in, 0.0, 2.0 / 3.0);
    const int in_range = e > 0.0 && e <= 1.0 && beta >= -1.0 && beta <= 1.0
                         && kappa > 0.0 && kappa <= EW_KAPPA_MAX;
    const double amax = EW_ROUGH_HCS_CUMULANT_MAX;
    ew_rough_hcs h;
    ew_coefficients c;
    ew_status st;

    fz_setup();
    st = ew_rough_hcs_compute(e, beta, kappa, &h);
    if (!in_range) {
        FZ_ASSERT(st == EW_EDOM && all_nan_impl(&h), "status %d for e=%a "
                  "beta=%a kappa=%a", (int)st, e, beta, kappa);
        return 0;
    }
    FZ_ASSERT(st == EW_SUCCESS || st == EW_EMAXITER || st == EW_EFAILED,
              "status %d in range", (int)st);
    if (st != EW_SUCCESS) {
        FZ_ASSERT(all_nan_impl(&h), "failed with results");
        return 0;
    }
    ew_coefficients_compute(e, beta, kappa, 0.0, &c);
    FZ_ASSERT(h.theta_maxwell == c.theta, "theta_maxwell %a, closure %a",
              h.theta_maxwell, c.theta);
    FZ_ASSERT(isfinite(h.a20) && isfinite(h.z), "a20=%a z=%a", h.a20, h.z);
    if (beta == -1.0)
        FZ_ASSERT(h.theta == 0.0 && isnan(h.a02) && isnan(h.a11),
                  "smooth: theta=%a a02=%a a11=%a", h.theta, h.a02, h.a11);
    else
        FZ_ASSERT(isfinite(h.theta) && h.theta > 0.0 && isfinite(h.a02)
                  && isfinite(h.a11), "e=%a beta=%a kappa=%a: theta=%a a02=%a "
                  "a11=%a", e, beta, kappa, h.theta, h.a02, h.a11);
    if (h.valid)
        FZ_ASSERT(fabs(h.a20) <= amax && (beta == -1.0 || (fabs(h.a02) <= amax
                  && fabs(h.a11) <= amax)), "valid with a20=%a a02=%a a11=%a",
                  h.a20, h.a02, h.a11);
    return 0;
}
