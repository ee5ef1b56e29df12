/*
 * homogeneous.c -- the homogeneous cooling state in a periodic box.
 *
 * Without gradients the box is one collision cell at density 1 (units of
 * (7)): per step 0.5 N (N - 1) (1/N) pi g_max dt candidate pairs, accepted
 * with g/g_max, g_max = 2 max |v - vbar| (an exact bound).  Each step also
 * integrates (trapezoidal rule) the loss rate a Maxwellian two-temperature
 * gas at the same T_tr and T_rot would have (closure, docs/closure.md),
 *     -dE/dt = 8 sqrt(pi) sqrt(T_tr) ((A - B) T_tr + (C - B) T_rot)
 * per particle, so that the measured loss can be held against it.
 */
#include "dsmc/dsmc_impl.h"

#include <stdlib.h>
#include <string.h>

typedef struct {
    double T_tr, T_rot, a2, gmax;
} hcs_moments;

static void
moments_impl(size_t n, const double *vx, const double *vy, const double *vz,
             const double *wx, const double *wy, const double *wz,
             double kappa, hcs_moments *m)
{
    double mx = 0, my = 0, mz = 0, s2 = 0, s4 = 0, r = 0, r2 = 0, dn = (double)n;
    size_t i;
    for (i = 0; i < n; i++) {
        mx += vx[i]; my += vy[i]; mz += vz[i];
    }
    mx /= dn; my /= dn; mz /= dn;
    for (i = 0; i < n; i++) {
        double a = vx[i] - mx, b = vy[i] - my, c = vz[i] - mz;
        double q = a * a + b * b + c * c;
        s2 += q;
        s4 += q * q;
        if (q > r2)
            r2 = q;
        r += wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i];
    }
    m->T_tr = s2 / (3.0 * dn);
    m->T_rot = kappa * r / (3.0 * dn);
    /* a_2 = (d/(d + 2)) <c^4>/<c^2>^2 - 1, d = 3 */
    m->a2 = 0.6 * (s4 / dn) / ((s2 / dn) * (s2 / dn)) - 1.0;
    m->gmax = 2.0 * sqrt(r2);
}

ew_status
ew_dsmc_homogeneous(double e, double beta, double kappa, double T_tr0,
                    double theta0, size_t particles, double dt_factor,
                    const uint64_t seed[4], const double *t, size_t nt,
                    ew_dsmc_monitor_fn monitor, void *monitor_ctx,
                    ew_dsmc_hcs_output_fn output, void *output_ctx)
{
    ew_dsmc_rule rule;
    ew_dsmc_rng rng;
    ew_status st;
    size_t n = particles, i, k, coll = 0, since = 0;
    double *mem, *vx, *vy, *vz, *wx, *wy, *wz;
    double A, B, C, eta_t, sdv, sdw, now = 0.0, lost = 0.0, maxwell = 0.0;
    hcs_moments m;

    if (seed == NULL || (nt > 0 && t == NULL))
        return EW_EINVAL;
    if ((st = ew_dsmc_rule_init(&rule, e, beta, kappa)) != EW_SUCCESS)
        return st;
    if ((st = ew_dsmc_rng_seed(&rng, seed)) != EW_SUCCESS)
        return st;
    if (!(T_tr0 >= EW_DSMC_SCALE_MIN && T_tr0 <= EW_DSMC_SCALE_MAX)
        || !(theta0 >= 0.0 && theta0 <= EW_DSMC_SCALE_MAX)
        || !(dt_factor > 0.0 && dt_factor <= 1.0))
        return EW_EDOM;
    if (n < 2 || n > ((size_t)1 << 32) - 1)
        return EW_EINVAL;
    for (k = 0; k < nt; k++)
        if (!(t[k] >= 0.0 && t[k] < 1e300) || (k > 0 && !(t[k] > t[k - 1])))
            return EW_EDOM;

    mem = malloc(6 * n * sizeof(double));
    if (mem == NULL)
        return EW_ENOMEM;
    vx = mem; vy = vx + n; vz = vy + n; wx = vz + n; wy = wx + n; wz = wy + n;
    sdv = sqrt(T_tr0);
    sdw = sqrt(theta0 * T_tr0 / kappa);
    for (i = 0; i < n; i++) {
        vx[i] = sdv * dsmc_normal(&rng);
        vy[i] = sdv * dsmc_normal(&rng);
        vz[i] = sdv * dsmc_normal(&rng);
    }
    for (i = 0; i < n; i++) {
        if (rule.smooth || sdw == 0.0) {
            wx[i] = wy[i] = wz[i] = 0.0;
        } else {
            wx[i] = sdw * dsmc_normal(&rng);
            wy[i] = sdw * dsmc_normal(&rng);
            wz[i] = sdw * dsmc_normal(&rng);
        }
    }
    eta_t = rule.eta_t;
    A = 0.25 * (1.0 - e * e) + eta_t * (1.0 - eta_t);
    B = eta_t * eta_t / kappa;
    C = (eta_t / kappa) * (1.0 - eta_t / kappa);

    moments_impl(n, vx, vy, vz, wx, wy, wz, kappa, &m);
    for (k = 0; k < nt && st == EW_SUCCESS; k++) {
        while (now < t[k]) {
            double nu = 4.0 * sqrt(DSMC_PI * m.T_tr);   /* pi <g>, rho = 1 */
            double dt = dt_factor / nu, M, rate0;
            size_t mc, c;
            int last = 0;
            if (!(dt < t[k] - now)) {
                dt = t[k] - now;
                last = 1;
            }
            rate0 = 8.0 * sqrt(DSMC_PI) * sqrt(m.T_tr)
                    * ((A - B) * m.T_tr + (C - B) * m.T_rot);
            M = 0.5 * (double)(n - 1) * DSMC_PI * m.gmax * dt;
            mc = (size_t)M;
            if (dsmc_uniform(&rng) < M - (double)mc)
                mc++;
            for (c = 0; c < mc; c++) {
                size_t a = (size_t)dsmc_below(&rng, n);
                size_t b = (size_t)dsmc_below(&rng, n - 1);
                double g[3], g2, u, nrm[3], inv;
                if (b >= a)
                    b++;
                g[0] = vx[a] - vx[b];
                g[1] = vy[a] - vy[b];
                g[2] = vz[a] - vz[b];
                g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
                u = dsmc_uniform(&rng) * m.gmax;
                if (!(u * u < g2))
                    continue;
                inv = 1.0 / sqrt(g2);
                g[0] *= inv; g[1] *= inv; g[2] *= inv;
                dsmc_impact_normal(&rng, g, nrm);
                lost += dsmc_collide_soa(&rule, nrm, vx, vy, vz, wx, wy, wz, a, b);
                coll++;
            }
            now = last ? t[k] : now + dt;
            moments_impl(n, vx, vy, vz, wx, wy, wz, kappa, &m);
            /* trapezoidal rule over the step */
            maxwell += 0.5 * dt * (rate0 + 8.0 * sqrt(DSMC_PI) * sqrt(m.T_tr)
                                   * ((A - B) * m.T_tr + (C - B) * m.T_rot));
            since += mc;
            if (monitor && since >= (1u << 20)) {
                since = 0;
                if (monitor(now, coll, monitor_ctx)) {
                    st = EW_EINTR;
                    break;
                }
            }
        }
        if (st == EW_SUCCESS && output) {
            ew_dsmc_hcs_frame f;
            f.index = k;
            f.t = now;
            f.T_tr = m.T_tr;
            f.T_rot = m.T_rot;
            f.a2 = m.a2;
            f.dissipated = lost / (double)n;
            f.maxwell_loss = maxwell;
            f.collisions = coll;
            if (output(&f, output_ctx))
                st = EW_EINTR;
        }
    }
    free(mem);
    return st;
}
