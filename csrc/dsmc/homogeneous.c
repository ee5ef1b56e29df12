/*
 * homogeneous.c -- the homogeneous cooling state in a periodic box.
 *
 * Without gradients the box is one collision cell at density 1 (units of
 * (7)): per step 0.5 N (N - 1) (1/N) pi g_max dt candidate pairs, accepted
 * with g/g_max, g_max = 2 max |v - vbar| (an exact bound).  Each step also
 * integrates (trapezoidal rule) the loss rate a Maxwellian two-temperature
 * gas at the same T_tr and T_rot would have (closure, docs/closure.md),
 *     -dE/dt = 8 sqrt(pi) sqrt(T_tr) ((A - B) T_tr + (C - B) T_rot)
 * per particle, so that the measured loss can be held against it; A - B
 * and C - B are those of ew_coefficients_compute.
 *
 * The Enskog box (solid_fraction phi > 0; Montanero & Santos' Enskog
 * simulation Monte Carlo reduced to a uniform state, where the shift of
 * the partner by sigma n does not change its distribution): every
 * collision rate, the candidates and the Maxwellian loss, is g_0(phi)
 * times the dilute one (D1, D6 of csrc/closure/dense.c, Carnahan-Starling),
 * and each collision adds its virial r_12 . J_1 = sigma eta_n g_n (J_1 the
 * velocity change of 1, r_12 = -sigma n, g_n = (v_1 - v_2) . n > 0) to the
 * collisional pressure
 *     P_c = (1/(3 V)) d/dt sum sigma eta_n g_n,    V = N (density 1),
 * with sigma = n_0 sigma^3 = 6 phi/pi in the units of (7) (length
 * 1/(n_0 sigma^2)).  Its mean is n T_tr 2 (1 + e) phi g_0 for any roughness
 * and any velocity distribution (only <g^2> = 6 T_tr enters): (D2).  At
 * phi = 0, g_0 = 1 and sigma = 0 exactly, and the box is the dilute one
 * bit for bit.
 */
#include "dsmc/dsmc_impl.h"

static void
moments_impl(ew_dsmc_workspace *w)
{
    const size_t n = w->n;
    const double *vx = w->vx, *vy = w->vy, *vz = w->vz;
    const double *wx = w->wx, *wy = w->wy, *wz = w->wz;
    double mx = 0, my = 0, mz = 0, s2 = 0, s4 = 0, r = 0, r2 = 0, dn = (double)n;
    dsmc_moments *m = &w->m;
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
    m->T_rot = w->c.kappa * r / (3.0 * dn);
    /* a_2 = (d/(d + 2)) <c^4>/<c^2>^2 - 1, d = 3 */
    m->a2 = 0.6 * (s4 / dn) / ((s2 / dn) * (s2 / dn)) - 1.0;
    m->gmax = 2.0 * sqrt(r2);
}

/* The Maxwellian loss rate per particle at the current moments. */
static double
maxwell_rate_impl(const ew_dsmc_workspace *w)
{
    return 8.0 * sqrt(DSMC_PI) * sqrt(w->m.T_tr)
           * (w->AmB * w->m.T_tr + w->CmB * w->m.T_rot) * w->g0;
}

/* No-time-counter selection of mc candidate pairs in the whole box from
   the stream st, as ew_dsmc_pairs_ (the same random numbers in the same
   order),
   adding each accepted pair's g_n = (v_a - v_b) . n to *gn (the virial
   without sigma eta_n).  Returns the collisions. */
static size_t
pairs_impl(ew_dsmc_workspace *w, dsmc_stream *st, size_t mc, double gmax, double *gn)
{
    double *vx = w->vx, *vy = w->vy, *vz = w->vz;
    double *wx = w->wx, *wy = w->wy, *wz = w->wz;
    double acc = w->lost, sn = 0.0;
    size_t coll = 0, m, k = w->n;

    for (m = 0; m < mc; m++) {
        size_t a = (size_t)dsmc_st_below(st, k);
        size_t b = (size_t)dsmc_st_below(st, k - 1);
        double g[3], g2, u, nrm[3], inv;
        if (b >= a)
            b++;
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
        sn += (g[0] * nrm[0] + g[1] * nrm[1] + g[2] * nrm[2]) / inv;
        acc += dsmc_collide_soa(&w->rule, nrm, vx, vy, vz, wx, wy, wz, a, b);
        coll++;
    }
    w->lost = acc;
    *gn += sn;
    return coll;
}

/* The closure's A - B and C - B (expwave.h), in the form that does not
   cancel for e -> 1, beta -> -1; the moments at t = 0. */
ew_status
ew_dsmc_hcs_init_(ew_dsmc_workspace *w)
{
    ew_coefficients cf;
    ew_status st = ew_coefficients_compute(w->c.e, w->c.beta, w->c.kappa, 0.0, &cf);
    if (st != EW_SUCCESS)
        return st;
    w->AmB = cf.AmB;
    w->CmB = cf.CmB;
    w->g0 = 1.0;
    w->sigma = 0.0;
    if (w->c.solid_fraction > 0.0) {
        w->g0 = ew_g0(w->c.solid_fraction, EW_G0_CARNAHAN_STARLING);
        w->sigma = 6.0 * w->c.solid_fraction / DSMC_PI;   /* n_0 sigma^3 */
    }
    moments_impl(w);
    return EW_SUCCESS;
}

/* One step: the candidates of the whole box at density 1 (times g_0),
   their collisions and virial, the new moments, the trapezoidal rule for
   the Maxwellian loss and dt sqrt(T_0 T_1) for the kinetic pressure n T_tr
   over the step.  The candidates of a step stand for times spread evenly
   over it, and each accepted one (rate ~ sqrt(T)) removes energy ~ T, so
   that T follows Haff's shape T_0/(1 + a s)^2 along them, whose mean over
   the step is sqrt(T_0 T_1) exactly: the virial sums the same collisions,
   and their ratio stays exact at steps over which T falls by 30 % (where
   the trapezoidal rule was 1 % high, e = 0.64, phi = 0.54, 1.5 collisions
   per particle a step). */
void
ew_dsmc_hcs_step_(ew_dsmc_workspace *w, double dt)
{
    const size_t n = w->n;
    double rate0 = maxwell_rate_impl(w), T0 = w->m.T_tr, gn = 0.0;
    double M = 0.5 * (double)(n - 1) * DSMC_PI * w->m.gmax * dt * w->g0;
    dsmc_stream st;
    size_t mc;

    dsmc_cell_stream(w, &st, w->steps, 0);      /* the box is cell 0 */
    mc = dsmc_round_impl(&st, M);
    w->collisions += pairs_impl(w, &st, mc, w->m.gmax, &gn);
    w->candidates += mc;
    w->vir_imp += w->sigma * w->rule.eta_n * gn / (3.0 * (double)n);
    moments_impl(w);
    w->maxwell += 0.5 * dt * (rate0 + maxwell_rate_impl(w));
    w->kin_imp += dt * sqrt(T0 * w->m.T_tr);
}

void
ew_dsmc_hcs_frame_(const ew_dsmc_workspace *w, ew_dsmc_hcs_frame *f)
{
    f->index = w->frames;
    f->t = w->t;
    f->T_tr = w->m.T_tr;
    f->T_rot = w->m.T_rot;
    f->a2 = w->m.a2;
    f->dissipated = w->lost / (double)w->n;
    f->maxwell_loss = w->maxwell;
    f->collisions = w->collisions;
    f->kinetic_impulse = w->kin_imp;
    f->virial_impulse = w->vir_imp;
}
