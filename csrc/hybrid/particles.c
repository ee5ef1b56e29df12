/*
 * particles.c -- the particles of the hybrid's front: a small DSMC on
 * 0 < h < h_I with the column DSMC's collision rule and selection
 * (docs/dsmc.md, "The method": cells of Nc consecutive particles in x, the
 * first of random size, no-time-counter candidates with the bound
 * g_max = 2 max |v - vbar|, normals of density (g.n) on the hemisphere,
 * ew_dsmc_collide), its counter-based generator (ew_dsmc_philox) and a
 * piston at the interface (hybrid.c, (H3)).  Step: move dt/2, sort,
 * collide dt, move dt/2.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hybrid/hybrid_impl.h"

#define HY_PI 3.14159265358979323846
#define HY_BLOCK EW_DSMC_BLOCK
/* purposes of the streams */
enum { HY_CELL_LAYOUT = 0, HY_COLLIDE = 1, HY_EMIT = 2 };

void
ew_hy_stream_init(ew_hy_stream *s, const uint64_t key[2], uint64_t step,
                  uint64_t cell, uint64_t purpose)
{
    s->ctr[0] = step;
    s->ctr[1] = cell;
    s->ctr[2] = purpose;
    s->ctr[3] = 0;
    s->key[0] = key[0];
    s->key[1] = key[1];
    s->used = 4;
}

static uint64_t
stream_word_impl(ew_hy_stream *s)
{
    if (s->used == 4) {
        ew_dsmc_philox(s->ctr, s->key, s->out);
        s->ctr[3]++;
        s->used = 0;
    }
    return s->out[s->used++];
}

double
ew_hy_uniform(ew_hy_stream *s)
{
    return (double)(stream_word_impl(s) >> 11) * 0x1.0p-53;
}

double
ew_hy_normal(ew_hy_stream *s)
{
    double a, b, r;
    do {
        a = 2.0 * ew_hy_uniform(s) - 1.0;
        b = 2.0 * ew_hy_uniform(s) - 1.0;
        r = a * a + b * b;
    } while (r >= 1.0 || r == 0.0);
    return a * sqrt(-2.0 * log(r) / r);
}

uint64_t
ew_hy_below(ew_hy_stream *s, uint64_t n)
{
    uint64_t v = (uint64_t)(ew_hy_uniform(s) * (double)n);
    return v < n ? v : n - 1;
}

static int
cmp_x_impl(const void *a, const void *b)
{
    double xa = ((const ew_hy_particle *)a)->x, xb = ((const ew_hy_particle *)b)->x;
    return (xa > xb) - (xa < xb);
}

ew_status
ew_hy_particles_init(ew_hy_particles *q, size_t n, double h_I, double T_tr,
                     double T_rot, const uint64_t seed[4])
{
    ew_dsmc_rng r;
    const double sv = sqrt(T_tr), sw = q->smooth ? 0.0 : sqrt(T_rot / q->kappa);
    size_t i, k, nb = n / q->bin_particles;

    if (ew_dsmc_rng_seed(&r, seed) != EW_SUCCESS)
        return EW_EDOM;
    q->n = n;
    q->w = h_I / (double)n;
    q->nbins = nb > 0 ? nb : 1;
    q->p = malloc(n * sizeof *q->p);
    q->tmp = malloc(n * sizeof *q->tmp);
    q->bh = malloc(7 * q->nbins * sizeof *q->bh);
    if (q->p == NULL || q->tmp == NULL || q->bh == NULL)
        return EW_ENOMEM;
    q->bdh = q->bh + q->nbins;
    q->bX = q->bdh + q->nbins;
    q->brho = q->bX + q->nbins;
    q->bu = q->brho + q->nbins;
    q->bTt = q->bu + q->nbins;
    q->bTr = q->bTt + q->nbins;
    for (i = 0; i < n; i++) {
        ew_hy_particle *a = &q->p[i];
        a->x = h_I * ew_dsmc_rng_uniform(&r);
        for (k = 0; k < 3; k++)
            a->v[k] = sv * ew_dsmc_rng_normal(&r);
        for (k = 0; k < 3; k++)
            a->W[k] = q->smooth ? 0.0 : sw * ew_dsmc_rng_normal(&r);
    }
    qsort(q->p, n, sizeof *q->p, cmp_x_impl);
    ew_hy_particles_sort(q);
    return EW_SUCCESS;
}

void
ew_hy_particles_free(ew_hy_particles *q)
{
    free(q->p);
    free(q->tmp);
    free(q->bh);
    q->p = q->tmp = NULL;
    q->bh = NULL;
}

/* Re-emission at the piston (H3): the particle met the piston at time sh
   of a move of h from s0; it leaves with a velocity from the flux of the
   half-range Maxwellian of the piston's state, in the piston's frame. */
static void
emit_impl(ew_hy_particles *q, const ew_hy_piston *pi, ew_hy_particle *a,
          double s0, double sh, double h, ew_hy_stream *st, ew_hy_ledger *lg)
{
    const double sv = sqrt(pi->T), sw = sqrt(pi->T_rot / q->kappa);
    const double Xe = pi->X0 + pi->u * (s0 + h);
    double v0[3] = {a->v[0], a->v[1], a->v[2]}, E0, E1, x;
    double c = sqrt(-2.0 * pi->T * log(1.0 - ew_hy_uniform(st)));
    int k;

    E0 = 0.5 * (v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]);
    E1 = 0.0;
    a->v[0] = pi->u - c;
    a->v[1] = sv * ew_hy_normal(st);
    a->v[2] = sv * ew_hy_normal(st);
    if (!q->smooth) {
        double R0 = 0.0, R1 = 0.0;
        for (k = 0; k < 3; k++) {
            R0 += 0.5 * q->kappa * a->W[k] * a->W[k];
            a->W[k] = sw * ew_hy_normal(st);
            R1 += 0.5 * q->kappa * a->W[k] * a->W[k];
        }
        E0 += R0;
        E1 += R1;
        lg->dE_rot += q->w * (R1 - R0);
    }
    E1 += 0.5 * (a->v[0] * a->v[0] + a->v[1] * a->v[1] + a->v[2] * a->v[2]);
    lg->dp += q->w * (a->v[0] - v0[0]);
    lg->dE += q->w * (E1 - E0);
    lg->emitted++;
    x = pi->X0 + pi->u * (s0 + sh) + a->v[0] * (h - sh);
    a->x = x < Xe ? x : Xe;
}

/* Free flight of every particle over [s0, s0 + h] against the piston. */
static void
move_impl(ew_hy_particles *q, const ew_hy_piston *pi, double s0, double h,
          uint64_t purpose, ew_hy_ledger *lg)
{
    const double Xs = pi->X0 + pi->u * s0, Xe = pi->X0 + pi->u * (s0 + h);
    size_t i;

    for (i = 0; i < q->n; i++) {
        ew_hy_particle *a = &q->p[i];
        const double x1 = a->x + a->v[0] * h;
        if (x1 > Xe && a->v[0] > pi->u) {
            ew_hy_stream st;
            double sh = (Xs - a->x) / (a->v[0] - pi->u);
            sh = sh < 0.0 ? 0.0 : (sh > h ? h : sh);
            ew_hy_stream_init(&st, q->key, q->step, i, purpose);
            emit_impl(q, pi, a, s0, sh, h, &st, lg);
        } else {
            a->x = x1 < Xe ? x1 : Xe;
        }
    }
}

void
ew_hy_particles_sort(ew_hy_particles *q)
{
    size_t i, j, n = q->n;
    double nu = 0.0;

    for (i = 1; i < n; i++) {
        ew_hy_particle a = q->p[i];
        for (j = i; j > 0 && q->p[j - 1].x > a.x; j--)
            q->p[j] = q->p[j - 1];
        q->p[j] = a;
    }
    /* the collision frequency pi rho <g>, <g> = 4 sqrt(T/pi), over blocks */
    for (i = 0; i < n; i += HY_BLOCK) {
        size_t k = (n - i < 2 * HY_BLOCK) ? n - i : HY_BLOCK, m;
        double len = q->p[i + k - 1].x - q->p[i].x, s[3] = {0, 0, 0}, ss = 0.0;
        for (m = i; m < i + k; m++)
            for (j = 0; j < 3; j++) {
                s[j] += q->p[m].v[j];
                ss += q->p[m].v[j] * q->p[m].v[j];
            }
        if (k > 2 && len > 0.0) {
            double T = (ss - (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) / k) / (3.0 * (k - 1));
            double f = HY_PI * ((double)(k - 1) * q->w / len) * 4.0 * sqrt(T / HY_PI);
            nu = f > nu ? f : nu;
        }
        if (k != HY_BLOCK)
            break;
    }
    q->nu_max = nu;
}

/* The collisions of the cell of k particles from i0 over dt. */
static void
cell_impl(ew_hy_particles *q, size_t i0, size_t k, double dt, uint64_t cell,
          ew_hy_ledger *lg)
{
    ew_hy_particle *c = q->p + i0;
    double vb[3] = {0, 0, 0}, r2 = 0.0, gmax, span, M;
    size_t i, j, m, mc;
    ew_hy_stream st;

    span = c[k - 1].x - c[0].x;
    if (k < 3 || !(span > 0.0))
        return;
    for (i = 0; i < k; i++)
        for (j = 0; j < 3; j++)
            vb[j] += c[i].v[j] / (double)k;
    for (i = 0; i < k; i++) {
        double d = 0.0;
        for (j = 0; j < 3; j++)
            d += (c[i].v[j] - vb[j]) * (c[i].v[j] - vb[j]);
        r2 = d > r2 ? d : r2;
    }
    gmax = 2.0 * sqrt(r2);
    M = 0.5 * (double)k * (double)(k - 2) * q->w * HY_PI * gmax * dt / span;
    ew_hy_stream_init(&st, q->key, q->step, cell, HY_COLLIDE);
    mc = (size_t)M;
    if (ew_hy_uniform(&st) < M - (double)mc)
        mc++;
    for (m = 0; m < mc; m++) {
        size_t a = (size_t)ew_hy_below(&st, k), b = (size_t)ew_hy_below(&st, k - 1);
        double g[3], g2, nrm[3], len, x, y, s;
        if (b >= a)
            b++;
        for (j = 0; j < 3; j++)
            g[j] = c[a].v[j] - c[b].v[j];
        g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if (!(ew_hy_uniform(&st) * gmax < sqrt(g2)))
            continue;
        len = 1.0 / sqrt(g2);
        do {                        /* g/|g| + r, r uniform on the sphere */
            do {
                x = 2.0 * ew_hy_uniform(&st) - 1.0;
                y = 2.0 * ew_hy_uniform(&st) - 1.0;
                s = x * x + y * y;
            } while (s >= 1.0);
            nrm[0] = g[0] * len + 2.0 * x * sqrt(1.0 - s);
            nrm[1] = g[1] * len + 2.0 * y * sqrt(1.0 - s);
            nrm[2] = g[2] * len + 1.0 - 2.0 * s;
            s = nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2];
        } while (s < 1e-20);
        s = 1.0 / sqrt(s);
        for (j = 0; j < 3; j++)
            nrm[j] *= s;
        lg->lost += q->w * ew_dsmc_collide(&q->rule, nrm, c[a].v, c[b].v,
                                           c[a].W, c[b].W);
        lg->collisions++;
    }
}

void
ew_hy_particles_collide(ew_hy_particles *q, double dt, ew_hy_ledger *lg)
{
    const size_t n = q->n, nc = q->cell_particles;
    const size_t kmin = (nc + 1) / 2 > 3 ? (nc + 1) / 2 : 3;
    size_t i0 = 0, size, cell = 0;
    ew_hy_stream st;

    ew_hy_stream_init(&st, q->key, q->step, 0, HY_CELL_LAYOUT);
    size = kmin + (size_t)ew_hy_below(&st, nc);
    while (i0 < n) {
        size_t i1 = i0 + size;
        if (i1 > n || n - i1 < kmin)
            i1 = n;
        cell_impl(q, i0, i1 - i0, dt, ++cell, lg);
        size = nc;
        i0 = i1;
    }
}

void
ew_hy_particles_step(ew_hy_particles *q, const ew_hy_piston *pi, double dt,
                     ew_hy_ledger *lg)
{
    size_t m, k;
    double h, s0 = 0.0;

    m = (q->nu_max > 0.0) ? (size_t)ceil(dt * q->nu_max / q->dt_factor) : 1;
    if (m < 1)
        m = 1;
    h = dt / (double)m;
    for (k = 0; k < m; k++) {
        q->step++;
        move_impl(q, pi, s0, 0.5 * h, HY_EMIT, lg);
        ew_hy_particles_sort(q);
        ew_hy_particles_collide(q, h, lg);
        move_impl(q, pi, s0 + 0.5 * h, 0.5 * h, HY_EMIT + 1, lg);
        s0 = (k + 1 == m) ? dt : s0 + h;
        lg->steps++;
    }
    ew_hy_particles_sort(q);
}

void
ew_hy_particles_totals(const ew_hy_particles *q, double *P, double *E)
{
    double p = 0.0, e = 0.0;
    size_t i;
    for (i = 0; i < q->n; i++) {
        const ew_hy_particle *a = &q->p[i];
        p += a->v[0];
        e += 0.5 * (a->v[0] * a->v[0] + a->v[1] * a->v[1] + a->v[2] * a->v[2])
             + 0.5 * q->kappa * (a->W[0] * a->W[0] + a->W[1] * a->W[1]
                                 + a->W[2] * a->W[2]);
    }
    *P = q->w * p;
    *E = q->w * e;
}

/* One bin of k particles from i0: its moments, and its bias-free bulk KE
   (1/2) m (ubar^2 - s_x^2/k) (docs/dsmc.md, "The estimators"). */
static double
bin_impl(ew_hy_particles *q, size_t b, size_t i0, size_t k)
{
    const ew_hy_particle *c = q->p + i0;
    double sx = 0.0, s[3] = {0, 0, 0}, ss[3] = {0, 0, 0}, rr = 0.0, len, var_x, Tt;
    size_t i, j;

    for (i = 0; i < k; i++) {
        sx += c[i].x;
        for (j = 0; j < 3; j++) {
            s[j] += c[i].v[j];
            ss[j] += c[i].v[j] * c[i].v[j];
            rr += c[i].W[j] * c[i].W[j];
        }
    }
    Tt = 0.0;
    for (j = 0; j < 3; j++)
        Tt += (k > 1) ? (ss[j] - s[j] * s[j] / k) / (double)(k - 1) : 0.0;
    var_x = (k > 1) ? (ss[0] - s[0] * s[0] / k) / (double)(k - 1) : 0.0;
    len = c[k - 1].x - c[0].x;
    q->bh[b] = q->w * ((double)i0 + 0.5 * (double)k);
    q->bdh[b] = q->w * (double)k;
    q->bX[b] = sx / (double)k;
    q->brho[b] = (len > 0.0 && k > 1) ? (double)(k - 1) * q->w / len : 0.0;
    q->bu[b] = s[0] / (double)k;
    q->bTt[b] = Tt / 3.0;
    q->bTr[b] = q->kappa * rr / (3.0 * (double)k);
    return 0.5 * q->bdh[b] * (q->bu[b] * q->bu[b] - var_x / (double)k);
}

void
ew_hy_particles_bins(ew_hy_particles *q, double *K)
{
    const size_t n = q->n, nb = q->nbins;
    double k_sum = 0.0;
    size_t b;
    for (b = 0; b < nb; b++) {
        size_t i0 = b * q->bin_particles;
        size_t k = (b + 1 == nb) ? n - i0 : q->bin_particles;
        k_sum += bin_impl(q, b, i0, k);
    }
    *K = k_sum;
}
