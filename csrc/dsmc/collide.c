/*
 * collide.c -- the collision rule of inelastic rough spheres.
 *
 * g is the relative velocity of the contact points, g = v1 - v2 +
 * (W1 + W2) x n with W = (sigma/2) w and n the unit vector from the centre
 * of 1 to that of 2.  The rule multiplies g.n by -e and the tangential part
 * of g by -beta (closure, docs/closure.md): particle 1 receives
 * J = -(eta_n g_n + eta_t g_t), particle 2 -J, with eta_n = (1 + e)/2 and
 * eta_t = kappa (1 + beta)/(2 (1 + kappa)); the torque of J about each
 * centre changes both W by (1/kappa) n x J.
 */
#include "dsmc/dsmc_impl.h"

ew_status
ew_dsmc_rule_init(ew_dsmc_rule *rule, double e, double beta, double kappa)
{
    if (rule == NULL)
        return EW_EINVAL;
    if (!(e > 0.0 && e <= 1.0) || !(beta >= -1.0 && beta <= 1.0)
        || !(kappa >= EW_DSMC_KAPPA_MIN && kappa <= EW_KAPPA_MAX))
        return EW_EDOM;
    rule->e = e;
    rule->beta = beta;
    rule->kappa = kappa;
    rule->eta_n = 0.5 * (1.0 + e);
    rule->eta_t = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa));
    rule->smooth = (beta == -1.0);
    return EW_SUCCESS;
}

double
ew_dsmc_collide(const ew_dsmc_rule *rule, const double n[3],
                double v1[3], double v2[3], double W1[3], double W2[3])
{
    double vx[2] = {v1[0], v2[0]}, vy[2] = {v1[1], v2[1]}, vz[2] = {v1[2], v2[2]};
    double wx[2] = {W1[0], W2[0]}, wy[2] = {W1[1], W2[1]}, wz[2] = {W1[2], W2[2]};
    double lost = dsmc_collide_soa(rule, n, vx, vy, vz, wx, wy, wz, 0, 1);
    v1[0] = vx[0]; v1[1] = vy[0]; v1[2] = vz[0];
    v2[0] = vx[1]; v2[1] = vy[1]; v2[2] = vz[1];
    W1[0] = wx[0]; W1[1] = wy[0]; W1[2] = wz[0];
    W2[0] = wx[1]; W2[1] = wy[1]; W2[2] = wz[1];
    return lost;
}

size_t
ew_dsmc_pairs_(ew_dsmc_workspace *w, dsmc_stream *st, size_t i0, size_t k,
               size_t mc, double gmax, double *lost)
{
    double *vx = w->vx, *vy = w->vy, *vz = w->vz;
    double *wx = w->wx, *wy = w->wy, *wz = w->wz;
    double acc = *lost;
    size_t coll = 0, m;

    for (m = 0; m < mc; m++) {
        size_t a = (size_t)dsmc_st_below(st, k);
        size_t b = (size_t)dsmc_st_below(st, k - 1);
        double g[3], g2, u, nrm[3], inv;
        if (b >= a)
            b++;
        a += i0;
        b += i0;
        g[0] = vx[a] - vx[b];
        g[1] = vy[a] - vy[b];
        g[2] = vz[a] - vz[b];
        g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        u = dsmc_st_uniform(st) * gmax;
        if (!(u * u < g2))
            continue;
        inv = 1.0 / sqrt(g2);
        g[0] *= inv; g[1] *= inv; g[2] *= inv;
        dsmc_impact_normal(st, g, nrm);
        acc += dsmc_collide_soa(&w->rule, nrm, vx, vy, vz, wx, wy, wz, a, b);
        coll++;
    }
    *lost = acc;
    return coll;
}
