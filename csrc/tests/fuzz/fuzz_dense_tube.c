/*
 * fuzz_dense_tube.c -- the dense gas's exact Riemann problem and the
 * solver's scheme on it (solver/eos_riemann.c) from fuzzed states.
 *
 * Properties: every status is one of the enum; EW_EDOM for arguments
 * outside their ranges (with NaN results); in range, a star state with
 * P* > 0, positive star densities below close packing, the waves in order
 * (left head <= left tail < 0 < right tail <= right head), a star density
 * above the side's for a shock (P* > P_K) and at most it for a fan, and
 * positive finite samples; the tube run, when it succeeds, has positive
 * finite cells and conserves the mass (sum V dh changes by t (u_R - u_L)).
 */
#include "expwave.h"
#include "tests/fuzz/fuzz.h"

static int
status_ok(ew_status s)
{
    return (int)s >= (int)EW_SUCCESS && (int)s <= (int)EW_EFAILED;
}

static int
state_ok(const ew_dense_state *s, double phi0)
{
    return s->rho > 0.0 && s->P > 0.0 && isfinite(s->P) && isfinite(s->u)
           && phi0 * s->rho < EW_SOLID_FRACTION_MAX;
}

static void
check_star(const ew_dense_tube *tube, const ew_dense_tube_star *s)
{
    const double phi0 = tube->phi0;
    FZ_ASSERT(s->P > 0.0 && isfinite(s->P) && isfinite(s->u), "star P %a u %a", s->P, s->u);
    FZ_ASSERT(s->rhoL > 0.0 && s->rhoR > 0.0 && phi0 * s->rhoL < EW_SOLID_FRACTION_MAX
              && phi0 * s->rhoR < EW_SOLID_FRACTION_MAX, "star rho %a %a", s->rhoL, s->rhoR);
    FZ_ASSERT(s->wL[0] <= s->wL[1] && s->wL[1] < 0.0 && 0.0 < s->wR[1]
              && s->wR[1] <= s->wR[0], "waves %a %a %a %a", s->wL[0], s->wL[1],
              s->wR[1], s->wR[0]);
    FZ_ASSERT((s->P > tube->left.P) == (s->rhoL > tube->left.rho)
              || s->rhoL == tube->left.rho, "left rho* %a for P* %a", s->rhoL, s->P);
    FZ_ASSERT((s->P > tube->right.P) == (s->rhoR > tube->right.rho)
              || s->rhoR == tube->right.rho, "right rho* %a for P* %a", s->rhoR, s->P);
}

static void
check_run(const ew_dense_tube *tube, size_t n, double t)
{
    double rho[40], u[40], P[40], mass = 0.0, want;
    size_t i;
    const ew_status st = ew_dense_tube_run(tube, n, t, rho, u, P);
    FZ_ASSERT(status_ok(st), "run status %d", (int)st);
    if (st != EW_SUCCESS) {
        FZ_ASSERT(isnan(rho[0]) && isnan(u[n - 1]) && isnan(P[n / 2]), "failed with results");
        return;
    }
    for (i = 0; i < n; i++) {
        FZ_ASSERT(rho[i] > 0.0 && P[i] > 0.0 && isfinite(rho[i]) && isfinite(P[i])
                  && isfinite(u[i]), "cell %zu: %a %a %a", i, rho[i], u[i], P[i]);
        mass += 2.0 / (double)n / rho[i];
    }
    want = 1.0 / tube->left.rho + 1.0 / tube->right.rho
           + t * (tube->right.u - tube->left.u);
    FZ_ASSERT(fz_close(mass, want, 1e-9 * (1.0 + fabs(t * tube->left.u)
                                            + fabs(t * tube->right.u))),
              "volume %a, want %a", mass, want);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    ew_dense_tube tube;
    ew_dense_tube_star s;
    unsigned what;
    int in_range;
    ew_status st;
    double xi;

    fz_setup();
    tube.phi0 = fz_param(&in, 0.0, 0.5);
    tube.left.rho = fz_param(&in, 0.05, 1.2);
    tube.left.u = fz_param(&in, -2.0, 2.0);
    tube.left.P = fz_param(&in, 0.01, 10.0);
    tube.right.rho = fz_param(&in, 0.05, 1.2);
    tube.right.u = fz_param(&in, -2.0, 2.0);
    tube.right.P = fz_param(&in, 0.01, 10.0);
    tube.gas.e = fz_param(&in, 0.0, 1.0);
    tube.gas.gamma = fz_param(&in, 1.0, 5.0 / 3.0);
    what = fz_u8(&in);
    tube.gas.g0_form = (ew_g0_form)(what % 3);        /* 2: not a form */
    in_range = ew_dense_gas_ok(&tube.gas) && tube.phi0 > 0.0
               && tube.phi0 < EW_SOLID_FRACTION_MAX && state_ok(&tube.left, tube.phi0)
               && state_ok(&tube.right, tube.phi0);

    st = ew_dense_riemann_star(&tube, &s);
    FZ_ASSERT(status_ok(st), "star status %d", (int)st);
    FZ_ASSERT(in_range || st == EW_EDOM, "star status %d out of range", (int)st);
    if (st != EW_SUCCESS) {
        FZ_ASSERT(isnan(s.P) && isnan(s.u) && isnan(s.wR[0]), "failed with results");
        return 0;
    }
    check_star(&tube, &s);
    xi = fz_in(&in, 1.2 * s.wL[0], 1.2 * s.wR[0]);
    {
        double rho = 0.0, u = 0.0, P = 0.0;
        st = ew_dense_riemann_sample(&tube, &s, xi, &rho, &u, &P);
        FZ_ASSERT(status_ok(st), "sample status %d", (int)st);
        if (st == EW_SUCCESS)
            FZ_ASSERT(rho > 0.0 && P > 0.0 && isfinite(u) && isfinite(P),
                      "sample at %a: %a %a %a", xi, rho, u, P);
    }
    if ((what / 3) % 2 == 1)
        check_run(&tube, 4 + 2 * (fz_u8(&in) % 19), fz_param(&in, 0.0, 0.3));
    return 0;
}
