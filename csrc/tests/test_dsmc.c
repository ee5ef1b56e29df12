/*
 * test_dsmc.c -- C tests of the DSMC subsystem: the collision rule, the
 * random numbers, and the conservation laws and reproducibility of runs.
 */
/* first: it sets _POSIX_C_SOURCE; ew_dsmc_fall_, the flight under gravity */
#include "dsmc/dsmc_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsmc/ew_dsmc.h"
#include "ew_test.h"

static void
cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double
dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* contact-point relative velocity g = v1 - v2 + (W1 + W2) x n */
static void
contact(const double v1[3], const double v2[3], const double W1[3],
        const double W2[3], const double n[3], double g[3])
{
    double s[3] = {W1[0] + W2[0], W1[1] + W2[1], W1[2] + W2[2]}, c[3];
    cross(s, n, c);
    for (int d = 0; d < 3; d++)
        g[d] = v1[d] - v2[d] + c[d];
}

static void
test_rule(ew_test_state *T)
{
    const double es[] = {1.0, 0.9, 0.5, 0.1}, bs[] = {-1.0, -0.3, 0.0, 0.5, 1.0};
    ew_dsmc_rng rng;
    uint64_t seed[4] = {1, 2, 3, 4};
    double worst_p = 0, worst_L = 0, worst_E = 0, worst_g = 0, worst_el = 0, worst_el1 = 0;
    ew_dsmc_rng_seed(&rng, seed);
    for (size_t a = 0; a < sizeof es / sizeof *es; a++)
        for (size_t b = 0; b < sizeof bs / sizeof *bs; b++)
            for (int trial = 0; trial < 2000; trial++) {
                ew_dsmc_rule r;
                double v1[3], v2[3], W1[3], W2[3], n[3], g0[3], g1[3];
                double p0[3], L0[6], E0, E1, lost, gn0, gn1, nn;
                double kap = 0.4;
                if (ew_dsmc_rule_init(&r, es[a], bs[b], kap) != EW_SUCCESS) {
                    EW_CHECK(T, 0, "rule e = %g, beta = %g refused", es[a], bs[b]);
                    continue;
                }
                for (int d = 0; d < 3; d++) {
                    v1[d] = ew_dsmc_rng_normal(&rng);
                    v2[d] = ew_dsmc_rng_normal(&rng);
                    W1[d] = bs[b] == -1.0 ? 0.0 : ew_dsmc_rng_normal(&rng);
                    W2[d] = bs[b] == -1.0 ? 0.0 : ew_dsmc_rng_normal(&rng);
                    n[d] = ew_dsmc_rng_normal(&rng);
                }
                nn = sqrt(dot(n, n));
                for (int d = 0; d < 3; d++)
                    n[d] /= nn;
                {
                    double dv[3] = {v1[0] - v2[0], v1[1] - v2[1], v1[2] - v2[2]};
                    if (dot(dv, n) < 0)
                        for (int d = 0; d < 3; d++)
                            n[d] = -n[d];
                }
                contact(v1, v2, W1, W2, n, g0);
                gn0 = dot(g0, n);
                for (int d = 0; d < 3; d++)
                    p0[d] = v1[d] + v2[d];
                /* angular momentum of each particle about the contact point,
                   per unit m sigma/2: kappa W + (r_i - r_c) x v with
                   r_1 - r_c = -n, r_2 - r_c = +n (units sigma/2) */
                {
                    double c1[3], c2[3], mn[3] = {-n[0], -n[1], -n[2]};
                    cross(mn, v1, c1);
                    cross(n, v2, c2);
                    for (int d = 0; d < 3; d++) {
                        L0[d] = kap * W1[d] + c1[d];
                        L0[3 + d] = kap * W2[d] + c2[d];
                    }
                }
                E0 = 0.5 * (dot(v1, v1) + dot(v2, v2) + kap * (dot(W1, W1) + dot(W2, W2)));
                lost = ew_dsmc_collide(&r, n, v1, v2, W1, W2);
                E1 = 0.5 * (dot(v1, v1) + dot(v2, v2) + kap * (dot(W1, W1) + dot(W2, W2)));
                contact(v1, v2, W1, W2, n, g1);
                gn1 = dot(g1, n);
                {
                    double c1[3], c2[3], mn[3] = {-n[0], -n[1], -n[2]}, gt0[3], gt1[3];
                    double want, gt2 = 0;
                    cross(mn, v1, c1);
                    cross(n, v2, c2);
                    for (int d = 0; d < 3; d++) {
                        worst_p = fmax(worst_p, fabs(v1[d] + v2[d] - p0[d]));
                        worst_L = fmax(worst_L, fabs(kap * W1[d] + c1[d] - L0[d]));
                        worst_L = fmax(worst_L, fabs(kap * W2[d] + c2[d] - L0[3 + d]));
                        gt0[d] = g0[d] - gn0 * n[d];
                        gt1[d] = g1[d] - gn1 * n[d];
                        worst_g = fmax(worst_g, fabs(gt1[d] + bs[b] * gt0[d]));
                        gt2 += gt0[d] * gt0[d];
                    }
                    worst_g = fmax(worst_g, fabs(gn1 + es[a] * gn0));
                    /* energy lost: normal (1 - e^2) g_n^2 / 4 plus tangential
                       kappa (1 - beta^2) g_t^2 / (4 (1 + kappa)) */
                    want = 0.25 * (1 - es[a] * es[a]) * gn0 * gn0
                           + kap * (1 - bs[b] * bs[b]) * gt2 / (4 * (1 + kap));
                    worst_E = fmax(worst_E, fabs(lost - want) / fmax(E0, 1e-300));
                    worst_el = fmax(worst_el, fabs(E0 - E1 - lost) / E0);
                    if (es[a] == 1.0 && fabs(bs[b]) == 1.0)
                        worst_el1 = fmax(worst_el1, fabs(E1 - E0) / E0);
                }
            }
    EW_CHECK(T, worst_p <= 1e-14, "momentum changed by %.3g", worst_p);
    EW_CHECK(T, worst_L <= 1e-14, "angular momentum about the contact point changed by %.3g", worst_L);
    EW_CHECK(T, worst_g <= 1e-13, "g_n -> -e g_n, g_t -> -beta g_t violated by %.3g", worst_g);
    EW_CHECK(T, worst_E <= 1e-13, "energy loss differs from the rule by %.3g", worst_E);
    EW_CHECK(T, worst_el <= 1e-14, "returned loss differs from E0 - E1 by %.3g", worst_el);
    EW_CHECK(T, worst_el1 <= 1e-14, "e = 1, beta = +-1: energy changed by %.3g", worst_el1);
    {
        ew_dsmc_rule r;
        EW_CHECK(T, ew_dsmc_rule_init(&r, 0.0, 0.0, 0.4) == EW_EDOM, "e = 0");
        EW_CHECK(T, ew_dsmc_rule_init(&r, 1.0, 1.5, 0.4) == EW_EDOM, "beta = 1.5");
        EW_CHECK(T, ew_dsmc_rule_init(&r, 1.0, 0.0, 0.7) == EW_EDOM, "kappa = 0.7");
        EW_CHECK(T, ew_dsmc_rule_init(&r, NAN, 0.0, 0.4) == EW_EDOM, "NaN");
    }
}

static void
test_rng(ew_test_state *T)
{
    /* xoshiro256** reference: state {1, 2, 3, 4} gives 11520, 0, 1509978240,
       1215971899390074240 (Vigna's reference implementation) */
    uint64_t seed[4] = {1, 2, 3, 4}, zero[4] = {0, 0, 0, 0};
    const uint64_t want[4] = {11520u, 0u, 1509978240u, 1215971899390074240u};
    ew_dsmc_rng r;
    double s = 0, s2 = 0;
    int n = 200000;
    EW_CHECK(T, ew_dsmc_rng_seed(&r, zero) == EW_EDOM, "all-zero seed accepted");
    ew_dsmc_rng_seed(&r, seed);
    for (int k = 0; k < 4; k++) {
        uint64_t x = ew_dsmc_rng_next(&r);
        EW_CHECK(T, x == want[k], "xoshiro256** output %d: %llu", k, (unsigned long long)x);
    }
    for (int k = 0; k < n; k++) {
        double z = ew_dsmc_rng_normal(&r);
        s += z;
        s2 += z * z;
    }
    EW_CHECK(T, fabs(s / n) < 5 / sqrt(n), "normal mean %.3g", s / n);
    EW_CHECK(T, fabs(s2 / n - 1) < 5 * sqrt(2.0 / n), "normal variance %.5g", s2 / n);
}

/* Philox4x64-10 against the known-answer vectors of Random123
   (kat_vectors, "philox4x64 10": counter, key, output), and the counter
   property: a block depends on its counter and key alone. */
static void
test_philox(ew_test_state *T)
{
    static const uint64_t kat[3][10] = {
        {0, 0, 0, 0, 0, 0,
         0x16554d9eca36314cu, 0xdb20fe9d672d0fdcu, 0xd7e772cee186176bu, 0x7e68b68aec7ba23bu},
        {~0ull, ~0ull, ~0ull, ~0ull, ~0ull, ~0ull,
         0x87b092c3013fe90bu, 0x438c3c67be8d0224u, 0x9cc7d7c69cd777b6u, 0xa09caebf594f0ba0u},
        {0x243f6a8885a308d3u, 0x13198a2e03707344u, 0xa4093822299f31d0u, 0x082efa98ec4e6c89u,
         0x452821e638d01377u, 0xbe5466cf34e90c6cu,
         0xa528f45403e61d95u, 0x38c72dbd566e9788u, 0xa5a1610e72fd18b5u, 0x57bd43b5e52b7fe6u}};
    uint64_t out[4], again[4], ctr[4] = {0, 7, 3, 1}, key[2] = {5, 6};
    double s = 0.0;
    int n = 100000;
    for (int v = 0; v < 3; v++) {
        ew_dsmc_philox(kat[v], kat[v] + 4, out);
        for (int k = 0; k < 4; k++)
            EW_CHECK(T, out[k] == kat[v][6 + k], "philox4x64-10 vector %d word %d: %016llx", v, k,
                     (unsigned long long)out[k]);
    }
    /* the same counter and key give the same block after other blocks */
    ew_dsmc_philox(ctr, key, out);
    for (int j = 0; j < n / 4; j++) {
        uint64_t c2[4] = {(uint64_t)j, 8, 3, 1}, o[4];
        ew_dsmc_philox(c2, key, o);
        for (int k = 0; k < 4; k++)
            s += (double)(o[k] >> 11) * 0x1.0p-53;
    }
    ew_dsmc_philox(ctr, key, again);
    EW_CHECK(T, memcmp(out, again, sizeof out) == 0, "philox: a block changed with the history");
    EW_CHECK(T, fabs(s / n - 0.5) < 5 * sqrt(1.0 / (12.0 * n)), "philox uniform mean %.5g", s / n);
    /* a cell's stream (two blocks made at once) gives block j's words in
       order: those of ew_dsmc_philox at counter (j, cell, step, tag) */
    {
        uint64_t rk[DSMC_PHILOX_ROUND_KEYS];
        dsmc_stream st;
        dsmc_philox_keys(key, rk);
        dsmc_stream_init(&st, rk, 1, 3, 9);
        for (int j = 0; j < 5; j++) {
            uint64_t c2[4] = {(uint64_t)j, 9, 3, 1}, o[4];
            ew_dsmc_philox(c2, key, o);
            for (int k = 0; k < 4; k++)
                EW_CHECK(T, dsmc_st_next(&st) == o[k], "stream block %d word %d", j, k);
        }
    }
}

typedef struct {
    double ke_total0, first_total, last_total, last_diss, last_mom, last_wall;
    double checksum;
    size_t frames, collisions;
} run_record;

static int
record_output(const ew_dsmc_frame *f, void *ctx)
{
    run_record *r = ctx;
    if (r->frames == 0)
        r->first_total = f->kinetic_total + f->dissipated;
    r->last_total = f->kinetic_total + f->dissipated;
    r->last_diss = f->dissipated;
    r->last_mom = f->momentum;
    r->last_wall = f->wall_impulse;
    r->collisions = f->collisions;
    for (size_t b = 0; b < f->nbins; b++)
        r->checksum += f->u[b] * (double)(b + 1) + f->T_tr[b];
    r->frames++;
    return 0;
}

static void
test_run(ew_test_state *T)
{
    const double t[] = {0.0, 1.0, 5.0};
    ew_dsmc_config c;
    run_record a, b, v;
    ew_dsmc_config_init(&c);
    c.e = 0.8;
    c.beta = 0.5;
    c.theta0 = 0.8;
    c.particles = 4000;
    c.mass = 20.0;
    c.seed[0] = 42; c.seed[1] = 7;
    c.output = record_output;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    c.output_ctx = &a;
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS, "run");
    c.output_ctx = &b;
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS, "run again");
    EW_CHECK(T, a.frames == 3, "frames %zu", a.frames);
    EW_CHECK(T, a.checksum == b.checksum && a.collisions == b.collisions,
             "same seed, different result");
    EW_CHECK(T, a.collisions > 10000, "only %zu collisions", a.collisions);
    EW_CHECK(T, a.last_diss > 0, "no dissipation");
    EW_CHECK_REL(T, a.last_total, a.first_total, 1e-12, "energy budget E + dissipated");
    EW_CHECK(T, fabs(a.last_mom - a.last_wall) <= 1e-12 * fabs(a.last_wall),
             "momentum %.17g != wall impulse %.17g", a.last_mom, a.last_wall);
    EW_CHECK(T, a.last_mom > 0, "the gas does not move toward the vacuum");
    /* a finite layer free on both sides: no impulse, momentum stays 0 */
    c.bottom = EW_DSMC_VACUUM;
    memset(&v, 0, sizeof v);
    c.output_ctx = &v;
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS, "vacuum run");
    EW_CHECK(T, fabs(v.last_mom) < 1e-12 && v.last_wall == 0.0, "momentum %.3g", v.last_mom);
    EW_CHECK_REL(T, v.last_total, v.first_total, 1e-12, "vacuum: energy budget");
    /* bad configurations */
    {
        const double bad_t[] = {1.0, 0.5};
        ew_dsmc_config d = c;
        EW_CHECK(T, ew_dsmc_run(&c, bad_t, 2) == EW_EDOM, "decreasing times");
        d.cell_particles = 2;
        EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EINVAL, "Nc = 2");
        d = c;
        d.dt_factor = 0.0;
        EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "dt_factor = 0");
        d = c;
        d.mass = -1.0;
        EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "mass < 0");
        d = c;
        d.seed[0] = d.seed[1] = d.seed[2] = d.seed[3] = 0;
        EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "zero seed");
    }
}

/* Every bit of every frame, hashed (FNV-1a over the words). */
static uint64_t
hash_doubles_impl(uint64_t h, const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, &a[i], sizeof u);
        h = (h ^ u) * 0x100000001b3u;
    }
    return h;
}

static int
hash_output(const ew_dsmc_frame *f, void *ctx)
{
    uint64_t *h = ctx;
    const double *arr[8] = {f->h, f->dh, f->X, f->rho, f->u, f->T_xx, f->T_tr, f->T_rot};
    const double sc[8] = {f->kinetic, f->kinetic_total, f->dissipated, f->wall_impulse,
                          f->momentum, f->front, f->potential, (double)f->collisions};
    for (int a = 0; a < 8; a++)
        *h = hash_doubles_impl(*h, arr[a], f->nbins);
    *h = hash_doubles_impl(*h, sc, 8);
    *h = (*h ^ f->candidates ^ (f->steps << 32) ^ f->sort_moves) * 0x100000001b3u;
    return 0;
}

/* One replica on 1, 2, 3 and 7 threads (7 asked, 4 started for 20000
   particles): the same bits, smooth and rough, with and without gravity. */
static void
test_threads(ew_test_state *T)
{
    const double t[] = {0.3, 1.5};
    const size_t threads[4] = {1, 2, 3, 7};
    for (int v = 0; v < 3; v++) {
        ew_dsmc_config c;
        uint64_t h[4];
        ew_dsmc_config_init(&c);
        c.e = 0.8;
        c.beta = v == 0 ? -1.0 : 0.5;
        c.theta0 = 0.8;
        c.particles = 20000;
        c.mass = 20.0;
        c.gravity = v == 2 ? 0.5 : 0.0;
        c.seed[0] = 3; c.seed[1] = 1; c.seed[2] = 4;
        c.output = hash_output;
        for (int k = 0; k < 4; k++) {
            h[k] = 0xcbf29ce484222325u;
            c.threads = threads[k];
            c.output_ctx = &h[k];
            EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_SUCCESS, "run on %zu threads", threads[k]);
            EW_CHECK(T, h[k] == h[0], "variant %d: %zu threads differ from one", v, threads[k]);
        }
    }
    {
        ew_dsmc_config c;
        ew_dsmc_config_init(&c);
        c.threads = EW_DSMC_THREADS_MAX + 1;
        EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_EINVAL, "threads beyond the limit");
    }
}

typedef struct {
    double T[8], diss[8], maxwell[8], kin[8], vir[8];
    int k;
} hcs_record;

static int
hcs_output(const ew_dsmc_hcs_frame *f, void *ctx)
{
    hcs_record *r = ctx;
    r->T[r->k] = f->T_tr + f->T_rot;
    r->diss[r->k] = f->dissipated;
    r->maxwell[r->k] = f->maxwell_loss;
    r->kin[r->k] = f->kinetic_impulse;
    r->vir[r->k] = f->virial_impulse;
    r->k++;
    return 0;
}

/* A homogeneous box of n particles, T_tr0 = 0.6, seed {9, 9, 9, 9}. */
static void
hcs_config(ew_dsmc_config *c, double e, double beta, double theta0, size_t n,
           hcs_record *r)
{
    ew_dsmc_config_init(c);
    c->e = e;
    c->beta = beta;
    c->theta0 = theta0;
    c->particles = n;
    c->seed[0] = c->seed[1] = c->seed[2] = c->seed[3] = 9;
    c->hcs_output = hcs_output;
    c->hcs_output_ctx = r;
    memset(r, 0, sizeof *r);
}

static void
test_homogeneous(ew_test_state *T)
{
    /* e = 1, beta = 1 conserves energy: the temperature stays put */
    const double t[] = {0.0, 2.0};
    ew_dsmc_config c;
    hcs_record r;
    hcs_config(&c, 1.0, 1.0, 1.0, 20000, &r);
    EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 2) == EW_SUCCESS, "hcs run");
    EW_CHECK_REL(T, r.T[1], r.T[0], 1e-12, "e = 1, beta = 1: temperature");
    EW_CHECK(T, fabs(r.diss[1]) < 1e-12, "e = 1, beta = 1 dissipated %.3g", r.diss[1]);
    /* e = 0.7 smooth: the loss matches the Maxwellian rate to a few % */
    hcs_config(&c, 0.7, -1.0, 0.0, 20000, &r);
    EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 2) == EW_SUCCESS, "hcs run");
    EW_CHECK(T, fabs(r.diss[1] / r.maxwell[1] - 1) < 0.03, "loss / Maxwellian loss = %.4f",
             r.diss[1] / r.maxwell[1]);
    EW_CHECK_REL(T, r.T[0] * 1.5 - r.diss[1], r.T[1] * 1.5, 1e-10, "hcs energy budget");
}

/* The Enskog box: its solid fraction's range, the expansion refusing one
   in the box,
   no virial in the dilute box and the Enskog pressure of elastic spheres,
   Z = 1 + 4 phi g_0 (Carnahan-Starling), from the collisions' virial. */
static void
test_enskog(ew_test_state *T)
{
    const double t[] = {0.0, 2.0}, bad[] = {-0.1, EW_SOLID_FRACTION_MAX, NAN};
    const double phi = 0.2, z = 1.0 + 4.0 * phi * ew_g0(phi, EW_G0_CARNAHAN_STARLING);
    ew_dsmc_config c;
    hcs_record r;
    size_t k;
    for (k = 0; k < 3; k++) {
        hcs_config(&c, 0.9, -1.0, 0.0, 200, &r);
        c.solid_fraction = bad[k];
        EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 2) == EW_EDOM, "phi = %g refused", bad[k]);
    }
    ew_dsmc_config_init(&c);
    c.solid_fraction = 0.1;
    c.bottom = EW_DSMC_BOX;
    EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_EDOM, "expansion: phi = 0.1 in the box refused");
    c.bottom = EW_DSMC_WALL;
    c.virial_lo = NAN;
    EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_EDOM, "expansion: a NaN virial window refused");
    hcs_config(&c, 0.9, -1.0, 0.0, 2000, &r);
    EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 2) == EW_SUCCESS, "dilute hcs run");
    EW_CHECK(T, r.vir[1] == 0.0 && r.kin[1] > 0.0, "dilute: virial %g", r.vir[1]);
    hcs_config(&c, 1.0, -1.0, 0.0, 20000, &r);
    c.solid_fraction = phi;
    EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 2) == EW_SUCCESS, "Enskog hcs run");
    EW_CHECK_REL(T, r.T[1], r.T[0], 1e-12, "Enskog, e = 1: temperature");
    EW_CHECK_REL(T, 1.0 + r.vir[1] / r.kin[1], z, 0.01, "Enskog, e = 1: Z");
}

/* The Enskog expansion (enskog.c): per frame, for a free layer, the
   momentum stays 0 and kinetic_total + dissipated the initial energy to
   rounding (nothing lost at e = 1, beta = 1); in the half space the
   momentum is the walls' impulse; the virial is positive and only counts
   midpoints in its window; two threads give the same bits. */
typedef struct {
    size_t frames;
    double e0, de, p, mom, diss, virial, kinetic, collisions;
} enskog_record;

static int
enskog_frame(const ew_dsmc_frame *f, void *ctx)
{
    enskog_record *r = ctx;
    double e = f->kinetic_total + f->dissipated;
    if (r->frames++ == 0)
        r->e0 = e;
    r->de = fmax(r->de, fabs(e - r->e0));
    r->p = fmax(r->p, fabs(f->momentum - f->wall_impulse));
    r->mom = f->momentum;
    r->diss = f->dissipated;
    r->virial = f->virial;
    r->kinetic = f->kinetic;
    r->collisions = (double)f->collisions;
    return 0;
}

static void
enskog_config(ew_dsmc_config *c, double e, double beta, ew_dsmc_bottom b, size_t n,
              enskog_record *r)
{
    ew_dsmc_config_init(c);
    c->e = e;
    c->beta = beta;
    c->particles = n;
    c->mass = (double)n / 400.0;
    c->bottom = b;
    c->solid_fraction = 0.2;
    c->seed[1] = 7;
    c->output = enskog_frame;
    c->output_ctx = r;
    memset(r, 0, sizeof *r);
}

static void
test_enskog_expansion(ew_test_state *T)
{
    const double t[] = {0.0, 0.5, 1.0};
    ew_dsmc_config c;
    enskog_record r, r2, rw;
    enskog_config(&c, 1.0, 1.0, EW_DSMC_VACUUM, 2000, &r);
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS && r.frames == 3, "free layer, e = 1");
    EW_CHECK(T, r.de <= 1e-13 * r.e0 && fabs(r.diss) <= 1e-13 * r.e0,
             "e = 1: energy off by %g, dissipated %g", r.de, r.diss);
    EW_CHECK(T, fabs(r.mom) <= 1e-13 * sqrt(r.e0) && r.virial > 0.0 && r.collisions > 0,
             "free layer: momentum %g, virial %g", r.mom, r.virial);
    enskog_config(&c, 0.7, -1.0, EW_DSMC_WALL, 2000, &r);
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS, "half space, e = 0.7");
    EW_CHECK(T, r.de <= 1e-13 * r.e0 && r.diss > 0.0 && r.p <= 1e-12 * (1.0 + r.mom),
             "e = 0.7: energy off by %g, momentum against the wall %g", r.de, r.p);
    enskog_config(&c, 0.7, -1.0, EW_DSMC_WALL, 2000, &rw);
    c.virial_lo = 1.0;
    c.virial_hi = 3.0;             /* a third of the column's collisions */
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS, "virial window");
    EW_CHECK(T, rw.virial > 0.1 * r.virial && rw.virial < 0.6 * r.virial
             && rw.kinetic == r.kinetic, "window: virial %g of %g", rw.virial, r.virial);
    enskog_config(&c, 0.9, 0.5, EW_DSMC_WALL, 2 * EW_DSMC_THREAD_PARTICLES, &r);
    EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_SUCCESS, "one thread");
    enskog_config(&c, 0.9, 0.5, EW_DSMC_WALL, 2 * EW_DSMC_THREAD_PARTICLES, &r2);
    c.threads = 2;
    EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_SUCCESS, "two threads");
    EW_CHECK(T, r.kinetic == r2.kinetic && r.virial == r2.virial
             && r.collisions == r2.collisions, "threads: the same bits");
}

/* Every bin holds at least two particles, so that its unbiased density
   and temperatures are defined: an odd count with bins of two once left
   a bin of one particle with NaN in it. */
static int
check_bins(const ew_dsmc_frame *f, void *ctx)
{
    size_t *bad = ctx, b;
    for (b = 0; b < f->nbins; b++)
        if (!(isfinite(f->rho[b]) && f->rho[b] > 0.0 && isfinite(f->T_tr[b])
              && isfinite(f->T_rot[b]) && isfinite(f->T_xx[b])))
            (*bad)++;
    return 0;
}

static void
test_small_bins(ew_test_state *T)
{
    const double t[] = {0.0, 0.5};
    const size_t n[] = {41, 7, 5, 3}, nb[] = {2, 2, 4, 2};
    size_t k;
    for (k = 0; k < sizeof n / sizeof n[0]; k++) {
        ew_dsmc_config c;
        size_t bad = 0;
        ew_dsmc_config_init(&c);
        c.particles = n[k];
        c.cell_particles = 3;
        c.bin_particles = nb[k];
        c.mass = 4.0;
        c.bottom = EW_DSMC_VACUUM;
        c.output = check_bins;
        c.output_ctx = &bad;
        EW_CHECK(T, ew_dsmc_run(&c, t, 2) == EW_SUCCESS, "run, %zu particles", n[k]);
        EW_CHECK(T, bad == 0, "%zu particles in bins of %zu: %zu bins not finite",
                 n[k], nb[k], bad);
    }
}

/* Found by the fuzzer (docs/hardening.md, 8-10): temperatures near 1e300
   overflowed the speeds (the run never ended), a subnormal kappa made the
   spins infinite and a subnormal column mass the densities NaN.  Each is
   now refused, and the edges of the accepted ranges still run. */
static void
test_scale_limits(ew_test_state *T)
{
    const double t[] = {0.01};
    ew_dsmc_config c;
    ew_dsmc_rule r;
    const uint64_t seed[4] = {1, 2, 3, 4};

    ew_dsmc_config_init(&c);
    c.particles = 60;
    c.T_tr0 = 1e299;
    EW_CHECK(T, ew_dsmc_run(&c, t, 1) == EW_EDOM, "T_tr0 = 1e299 refused");
    c.T_tr0 = 0.6;
    c.theta0 = 1e299;
    EW_CHECK(T, ew_dsmc_run(&c, t, 1) == EW_EDOM, "theta0 = 1e299 refused");
    c.theta0 = 0.0;
    c.mass = 1e-313;
    EW_CHECK(T, ew_dsmc_run(&c, t, 1) == EW_EDOM, "mass = 1e-313 refused");
    c.mass = EW_DSMC_SCALE_MIN;
    EW_CHECK(T, ew_dsmc_run(&c, t, 1) == EW_SUCCESS, "mass = 1e-100 runs");
    c.mass = 10.0;
    c.e = 0.9;
    c.beta = 0.5;
    c.kappa = 1e-320;
    EW_CHECK(T, ew_dsmc_run(&c, t, 1) == EW_EDOM, "kappa = 1e-320 refused");
    EW_CHECK(T, ew_dsmc_rule_init(&r, 0.9, 0.5, 1e-11) == EW_EDOM, "rule: kappa = 1e-11");
    EW_CHECK(T, ew_dsmc_rule_init(&r, 0.9, 0.5, EW_DSMC_KAPPA_MIN) == EW_SUCCESS,
             "rule: kappa = 1e-10");
    c.kappa = 0.4;
    c.beta = -1.0;
    c.T_tr0 = 1e299;
    memcpy(c.seed, seed, sizeof seed);
    EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 1) == EW_EDOM, "homogeneous: T_tr0 = 1e299 refused");
}

/* A monitor that stops while *stop is set. */
static int
stop_monitor(double t, size_t collisions, void *ctx)
{
    (void)t;
    (void)collisions;
    return *(int *)ctx;
}

/* The workspace: advancing output by output gives the frames of
   ew_dsmc_run bit for bit, also after an interrupt and a resumption. */
static void
test_advance(ew_test_state *T)
{
    const double t[] = {0.0, 1.0, 3.0};
    ew_dsmc_config c;
    ew_dsmc_workspace *w;
    ew_dsmc_frame f;
    ew_dsmc_hcs_frame hf;
    run_record a, b;
    ew_status st;
    int stop = 0, k, interrupts = 0;

    ew_dsmc_config_init(&c);
    c.e = 0.8;
    c.beta = 0.3;
    c.theta0 = 0.5;
    c.particles = 1500;
    c.mass = 6.0;
    c.seed[1] = 5;
    c.output = record_output;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    c.output_ctx = &a;
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS, "run");
    c.monitor = stop_monitor;
    c.monitor_ctx = &stop;
    c.monitor_work = 1;
    w = ew_dsmc_alloc(&c, &st);
    EW_CHECK(T, w != NULL && st == EW_SUCCESS, "alloc: status %d", (int)st);
    if (w == NULL)
        return;
    EW_CHECK(T, ew_dsmc_time(w) == 0.0, "initial time");
    for (k = 0; k < 3; k++) {
        stop = (k == 2);            /* interrupt the last interval once */
        while ((st = ew_dsmc_advance(w, t[k])) == EW_EINTR) {
            interrupts++;
            EW_CHECK(T, ew_dsmc_time(w) > t[k - 1] && ew_dsmc_time(w) < t[k],
                     "interrupted at t = %g", ew_dsmc_time(w));
            stop = 0;
        }
        EW_CHECK(T, st == EW_SUCCESS && ew_dsmc_time(w) == t[k], "advance to %g", t[k]);
        EW_CHECK(T, ew_dsmc_get_frame(w, &f) == EW_SUCCESS && f.index == (size_t)k,
                 "frame %d", k);
        record_output(&f, &b);
    }
    EW_CHECK(T, interrupts == 1, "%d interrupts", interrupts);
    EW_CHECK(T, a.checksum == b.checksum && a.collisions == b.collisions
             && a.last_diss == b.last_diss, "advance + get_frame differs from run");
    EW_CHECK(T, ew_dsmc_advance(w, 2.0) == EW_EDOM, "advance backwards");
    EW_CHECK(T, ew_dsmc_advance(w, NAN) == EW_EDOM, "advance to NaN");
    EW_CHECK(T, ew_dsmc_get_hcs_frame(w, &hf) == EW_EINVAL, "hcs frame of the column");
    ew_dsmc_free(w);
    /* past max_collisions: final */
    c.monitor = NULL;
    c.max_collisions = 100;
    w = ew_dsmc_alloc(&c, &st);
    EW_CHECK(T, w != NULL && ew_dsmc_advance(w, 3.0) == EW_EMAXITER, "max_collisions");
    EW_CHECK(T, ew_dsmc_advance(w, 3.0) == EW_EMAXITER, "EW_EMAXITER is final");
    ew_dsmc_free(w);
    EW_CHECK(T, ew_dsmc_advance(NULL, 1.0) == EW_EINVAL && isnan(ew_dsmc_time(NULL))
             && ew_dsmc_get_frame(NULL, &f) == EW_EINVAL, "NULL workspace");
    /* the initialisation polls the monitor: a stop there is EW_EINTR */
    c.max_collisions = 0;
    c.monitor = stop_monitor;
    stop = 1;
    EW_CHECK(T, ew_dsmc_alloc(&c, &st) == NULL && st == EW_EINTR, "stop in the alloc");
    EW_CHECK(T, ew_dsmc_homogeneous_alloc(&c, &st) == NULL && st == EW_EINTR,
             "stop in the homogeneous alloc");
    c.particles = 2;
    EW_CHECK(T, ew_dsmc_alloc(&c, &st) == NULL && st == EW_EINVAL, "2 particles");
    ew_dsmc_free(NULL);
}

/* The homogeneous box through the workspace is ew_dsmc_homogeneous. */
static void
test_advance_homogeneous(ew_test_state *T)
{
    const double t[] = {0.5, 1.5};
    ew_dsmc_config c;
    ew_dsmc_workspace *w;
    ew_dsmc_hcs_frame f;
    ew_dsmc_frame g;
    hcs_record r;
    ew_status st;
    int k;

    hcs_config(&c, 0.8, 0.4, 0.3, 3000, &r);
    EW_CHECK(T, ew_dsmc_homogeneous(&c, t, 2) == EW_SUCCESS, "hcs run");
    w = ew_dsmc_homogeneous_alloc(&c, &st);
    EW_CHECK(T, w != NULL && st == EW_SUCCESS, "hcs alloc");
    if (w == NULL)
        return;
    for (k = 0; k < 2; k++) {
        EW_CHECK(T, ew_dsmc_advance(w, t[k]) == EW_SUCCESS, "hcs advance");
        EW_CHECK(T, ew_dsmc_get_hcs_frame(w, &f) == EW_SUCCESS && f.t == t[k], "hcs frame");
        EW_CHECK(T, f.T_tr + f.T_rot == r.T[k] && f.dissipated == r.diss[k]
                 && f.maxwell_loss == r.maxwell[k], "hcs advance differs from the run");
    }
    EW_CHECK(T, ew_dsmc_get_frame(w, &g) == EW_EINVAL, "column frame of the box");
    ew_dsmc_free(w);
    EW_CHECK(T, ew_dsmc_homogeneous_bytes(&c) < ew_dsmc_bytes(&c)
             && ew_dsmc_homogeneous_bytes(&c) >= 6 * c.particles * sizeof(double),
             "homogeneous bytes");
    c.bin_particles = 30;
    EW_CHECK(T, ew_dsmc_frame_bytes(&c) == 8 * 100 * sizeof(double), "frame bytes");
}

/* One flight of ew_dsmc_fall_ against the laws it must keep: under the
   floor, (1/2) v^2 + g (L - x) unchanged, no higher than the apex
   x_c + v_c^2/(2g) of its start (in height L - x: H_c + v_c^2/(2g)), and
   v - v_c = g dt - (impulse from the wall).  Returns the impulse. */
static double
check_fall(ew_test_state *T, double x0, double v0, double g, double dt, double L,
           int wall)
{
    double x = x0, v = v0, imp = ew_dsmc_fall_(&x, &v, g, dt, L, wall);
    double e0 = 0.5 * v0 * v0 + g * (L - x0), e1 = 0.5 * v * v + g * (L - x);
    double apex = (L - x0) + v0 * v0 / (2.0 * g);
    double scale = fabs(v0) + g * dt + imp;
    EW_CHECK(T, !wall || x <= L, "below the floor: x = %.17g > L = %g", x, L);
    EW_CHECK(T, L - x <= apex * (1.0 + 1e-12) + 1e-300,
             "height %.17g above the apex %.17g (x0 %g v0 %g dt %g)", L - x, apex, x0, v0, dt);
    EW_CHECK(T, fabs(v - v0 - g * dt + imp) <= 1e-12 * scale,
             "momentum: v - v0 = %.17g, g dt - impulse = %.17g", v - v0, g * dt - imp);
    if (wall)
        EW_CHECK(T, fabs(e1 - e0) <= 1e-12 * (fabs(e0) + g * fabs(L - x) + 1e-300),
                 "energy %.17g -> %.17g (x0 %g v0 %g dt %g)", e0, e1, x0, v0, dt);
    else
        EW_CHECK(T, x == x0 + dt * (v0 + 0.5 * g * dt) && v == v0 + g * dt,
                 "free flight is not the parabola");
    EW_CHECK(T, imp >= 0.0 && (wall || imp == 0.0), "impulse %.17g", imp);
    return imp;
}

/* The flight under gravity, particle by particle: random starts, hops
   (many per step), a particle at rest on the floor, and one just hitting. */
static void
test_fall(ew_test_state *T)
{
    ew_dsmc_rng r;
    const uint64_t words[4] = {5, 6, 7, 8};
    const double L = 3.0;
    double x, v, imp;
    int i;
    ew_dsmc_rng_seed(&r, words);
    for (i = 0; i < 20000; i++) {
        double g = 0.01 + 10.0 * ew_dsmc_rng_uniform(&r);
        double x0 = L * ew_dsmc_rng_uniform(&r), v0 = 2.0 * ew_dsmc_rng_normal(&r);
        double dt = (i % 4 == 0 ? 10.0 : 0.5) * ew_dsmc_rng_uniform(&r);
        check_fall(T, x0, v0, g, dt, L, i % 8 != 0);
    }
    /* at rest on the floor: stays, the floor carries it (impulse g dt) */
    x = L; v = 0.0;
    imp = ew_dsmc_fall_(&x, &v, 2.0, 0.25, L, 1);
    EW_CHECK(T, x == L && v == 0.0 && imp == 0.5, "at rest: x %g v %g impulse %g", x, v, imp);
    /* dropped from height 2 with g = 1: impact at t = 2, speed 2, hops of 4 */
    x = L - 2.0; v = 0.0;
    imp = check_fall(T, x, v, 1.0, 2.0 + 4.0 * 3.0 + 1.0, L, 1);
    EW_CHECK(T, imp == 2.0 * 2.0 * 4.0, "4 impacts of 2 v_L = 4: impulse %.17g", imp);
    x = L - 2.0; v = 0.0;
    ew_dsmc_fall_(&x, &v, 1.0, 2.0 + 4.0 * 3.0 + 1.0, L, 1);
    EW_CHECK_REL(T, L - x, 1.5, 1e-14, "height after 1 unit of the fifth hop");
    EW_CHECK_REL(T, v, -1.0, 1e-14, "velocity after 1 unit of the fifth hop");
}

typedef struct {
    double energy[8], mom[8], wall[8], t[8];
    size_t k;
} gravity_record;

static int
gravity_output(const ew_dsmc_frame *f, void *ctx)
{
    gravity_record *r = ctx;
    if (r->k < 8) {
        r->energy[r->k] = f->kinetic_total + f->potential + f->dissipated;
        r->mom[r->k] = f->momentum;
        r->wall[r->k] = f->wall_impulse;
        r->t[r->k] = f->t;
        r->k++;
    }
    return 0;
}

/* A run under gravity on a floor: energy and the momentum balance
   -(p - p0) = wall impulse - g L t to rounding; bad g refused. */
static void
test_gravity(ew_test_state *T)
{
    const double t[] = {0.0, 1.0, 3.0};
    const double g = 0.8;
    ew_dsmc_config c, d;
    gravity_record r;
    size_t k;
    ew_dsmc_config_init(&c);
    c.e = 0.9;
    c.beta = 0.3;
    c.theta0 = 0.5;
    c.particles = 2000;
    c.mass = 5.0;
    c.gravity = g;
    c.output = gravity_output;
    memset(&r, 0, sizeof r);
    c.output_ctx = &r;
    EW_CHECK(T, ew_dsmc_run(&c, t, 3) == EW_SUCCESS && r.k == 3, "gravity run");
    for (k = 0; k < r.k; k++) {
        EW_CHECK_REL(T, r.energy[k], r.energy[0], 1e-12, "E + potential + dissipated");
        EW_CHECK(T, fabs(r.mom[k] - (r.wall[k] - g * c.mass * r.t[k])) <= 1e-12 * (r.wall[k] + 1.0),
                 "momentum %.17g, impulse - g L t %.17g", r.mom[k], r.wall[k] - g * c.mass * r.t[k]);
    }
    EW_CHECK(T, r.wall[2] > g * c.mass * 1.0, "the floor carries the layer: impulse %g", r.wall[2]);
    d = c;
    d.gravity = -1.0;
    EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "g < 0");
    d.gravity = NAN;
    EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "g NaN");
    d.gravity = 2.0 * EW_DSMC_GRAVITY_MAX;
    EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "g too large");
    d.gravity = 1.0;
    d.bottom = EW_DSMC_BOX;
    EW_CHECK(T, ew_dsmc_run(&d, t, 3) == EW_EDOM, "gravity in the box");
}

/* ---- the vibrating floor (plate.c) ---- */
static double
plate_f(const ew_dsmc_plate *p, double t0, double x0, double v0, double s)
{
    return x0 + v0 * s + 0.5 * p->g * s * s - (p->L + p->A * sin(p->omega * (t0 + s)));
}

/* One random flight: the root against a scan of 20000 samples (never
   later than the scan's first crossing, f = 0 there), and the flight's
   balances: (1/2) v^2 - g x changes by injected, v by g dt - impulse, and
   the particle ends on the gas side of the plate. */
static void
check_plate_flight(ew_test_state *T, ew_dsmc_rng *r, int i)
{
    ew_dsmc_plate p;
    double L = 5.0, A = (i % 10 == 0) ? 0.0 : ew_dsmc_rng_uniform(r);
    double f = 0.05 + 3.0 * ew_dsmc_rng_uniform(r), g = 0.1 + 3.0 * ew_dsmc_rng_uniform(r);
    double t0 = 100.0 * ew_dsmc_rng_uniform(r), dt = 3.0 * ew_dsmc_rng_uniform(r);
    double e = (i % 3 == 0) ? ew_dsmc_rng_uniform(r) : 1.0;
    double x0, v0 = 2.0 * ew_dsmc_rng_normal(r), s, first = INFINITY, x, v, imp = 0.0, inj = 0.0;
    int k, n = 20000;
    ew_dsmc_plate_init(&p, L, A, f, g, e);
    x0 = p.L + p.A * sin(p.omega * t0) - ((i % 7 == 0) ? 0.0 : -log(1e-300 + ew_dsmc_rng_uniform(r)));
    EW_CHECK(T, ew_dsmc_plate_root(&p, t0, x0, v0, dt, &s) == EW_SUCCESS, "root status");
    for (k = 1; k <= n && first == INFINITY; k++)
        if (plate_f(&p, t0, x0, v0, dt * k / n) >= 0.0)
            first = dt * k / n;
    EW_CHECK(T, s <= first + 1e-12 * (1.0 + dt), "root %.17g after the scan's %.17g", s, first);
    if (isfinite(s))
        EW_CHECK(T, fabs(plate_f(&p, t0, x0, v0, s)) <= 1e-10 * L, "f(root) = %g",
                 plate_f(&p, t0, x0, v0, s));
    x = x0;
    v = v0;
    EW_CHECK(T, ew_dsmc_plate_flight(&p, t0, dt, &x, &v, &imp, &inj) == EW_SUCCESS,
             "flight status (case %d)", i);
    EW_CHECK(T, fabs((0.5 * v * v - g * x) - (0.5 * v0 * v0 - g * x0) - inj)
                    <= 1e-11 * (1.0 + 0.5 * v0 * v0 + g * L + fabs(inj)),
             "energy: change %.17g, injected %.17g", (0.5 * v * v - g * x) - (0.5 * v0 * v0 - g * x0), inj);
    EW_CHECK(T, fabs(v - v0 - (g * dt - imp)) <= 1e-11 * (1.0 + fabs(v0) + g * dt + fabs(imp)),
             "momentum: %.17g against %.17g", v - v0, g * dt - imp);
    EW_CHECK(T, x <= p.L + p.A * sin(p.omega * (t0 + dt)) + 1e-12 * L, "below the plate");
    EW_CHECK(T, e < 1.0 || A > 0.0 || fabs(inj) <= 1e-12 * (1.0 + 0.5 * v0 * v0 + g * L),
             "a still elastic plate gives no energy: %g", inj);
}

/* The plate: random flights, the still plate as ew_dsmc_fall_, a sticking
   particle, the lift-off at sin(omega t) = -1/Gamma, and the checks. */
static void
test_plate(ew_test_state *T)
{
    ew_dsmc_rng r;
    const uint64_t words[4] = {9, 10, 11, 12};
    ew_dsmc_plate p;
    ew_dsmc_config c;
    double x, v, imp, inj, xf, vf, impf, t_off, Gam;
    const double tt[] = {1.0};
    int i;
    ew_dsmc_rng_seed(&r, words);
    for (i = 0; i < 600; i++)
        check_plate_flight(T, &r, i);
    /* still and elastic: the wall's closed form, many hops per step */
    ew_dsmc_plate_init(&p, 3.0, 0.0, 1.0, 1.0, 1.0);
    for (i = 0; i < 200; i++) {
        double x0 = 3.0 - 2.0 * ew_dsmc_rng_uniform(&r), v0 = ew_dsmc_rng_normal(&r);
        double dt = 10.0 * ew_dsmc_rng_uniform(&r);
        x = xf = x0; v = vf = v0; imp = inj = 0.0;
        ew_dsmc_plate_flight(&p, 2.0, dt, &x, &v, &imp, &inj);
        impf = ew_dsmc_fall_(&xf, &vf, 1.0, dt, 3.0, 1);
        EW_CHECK(T, fabs(x - xf) <= 1e-9 && fabs(v - vf) <= 1e-9 && fabs(imp - impf) <= 1e-9,
                 "still plate: x %.17g/%.17g v %.17g/%.17g", x, xf, v, vf);
    }
    /* e = 0 on a still plate: dropped from height 2, it stays */
    ew_dsmc_plate_init(&p, 3.0, 0.0, 1.0, 1.0, 0.0);
    x = 1.0; v = 0.0; imp = inj = 0.0;
    EW_CHECK(T, ew_dsmc_plate_flight(&p, 0.0, 5.0, &x, &v, &imp, &inj) == EW_SUCCESS
                && x == 3.0 && v == 0.0, "sticks: x %g v %g", x, v);
    EW_CHECK_REL(T, imp, 5.0, 1e-12, "the floor carries it (impulse g t)");
    EW_CHECK_REL(T, inj, -2.0, 1e-12, "it loses (1/2) v_L^2 = g h");
    /* at rest on a plate at Gamma = 4: rides until sin(omega t) = -1/Gamma */
    ew_dsmc_plate_init(&p, 3.0, 4.0 / (4.0 * DSMC_PI * DSMC_PI), 1.0, 1.0, 0.0);
    Gam = p.A * p.omega * p.omega / p.g;
    t_off = (DSMC_PI + asin(1.0 / Gam)) / p.omega;
    x = 3.0; v = p.A * p.omega;
    imp = inj = 0.0;
    ew_dsmc_plate_flight(&p, 0.0, t_off - 1e-6, &x, &v, &imp, &inj);
    EW_CHECK(T, x == p.L + p.A * sin(p.omega * (t_off - 1e-6)), "riding before the lift-off");
    ew_dsmc_plate_flight(&p, t_off - 1e-6, 0.05, &x, &v, &imp, &inj);
    EW_CHECK(T, x < p.L + p.A * sin(p.omega * (t_off - 1e-6 + 0.05)) - 1e-6,
             "free after the lift-off: x %.17g", x);
    /* configuration checks */
    ew_dsmc_config_init(&c);
    c.bottom = EW_DSMC_PLATE;
    c.particles = 200;
    c.mass = 2.0;
    c.plate_amplitude = 0.1;
    c.plate_frequency = 1.0;
    EW_CHECK(T, c.wall_restitution == 1.0, "default restitution");
    EW_CHECK(T, ew_dsmc_run(&c, tt, 1) == EW_EDOM, "plate without gravity");
    c.gravity = 1.0;
    EW_CHECK(T, ew_dsmc_run(&c, tt, 1) == EW_SUCCESS, "plate run");
    c.plate_amplitude = -0.1;
    EW_CHECK(T, ew_dsmc_run(&c, tt, 1) == EW_EDOM, "amplitude < 0");
    c.plate_amplitude = 0.1;
    c.plate_frequency = 0.0;
    EW_CHECK(T, ew_dsmc_run(&c, tt, 1) == EW_EDOM, "frequency 0");
    c.plate_frequency = NAN;
    EW_CHECK(T, ew_dsmc_run(&c, tt, 1) == EW_EDOM, "frequency NaN");
    c.plate_frequency = 1.0;
    c.wall_restitution = 1.5;
    EW_CHECK(T, ew_dsmc_run(&c, tt, 1) == EW_EDOM, "restitution > 1");
    EW_CHECK(T, ew_dsmc_plate_init(NULL, 1, 0, 1, 1, 1) == EW_EINVAL
                && ew_dsmc_plate_root(&p, 0.0, NAN, 0.0, 1.0, &x) == EW_EDOM
                && ew_dsmc_plate_flight(&p, 0.0, -1.0, &x, &v, &imp, &inj) == EW_EDOM,
             "bad arguments");
}

/* The sort of the positions (sort.c) is the stable sort: the order of an
   insertion sort of the same array, ties (equal x, -0 and +0 included) in
   their index order, for nearly sorted and for shuffled positions with
   many equal single-precision keys, negative, tiny and huge values. */
static void
test_sort(ew_test_state *T)
{
    enum { N = 3000 };
    static double x[N];
    static uint64_t a[N], b[N];
    static uint32_t ref[N];
    const double special[6] = {-0.0, 0.0, 1e-300, -1e300, 1e300, 25.0};
    ew_dsmc_rng r;
    uint64_t words[4] = {7, 8, 9, 10};
    int kind, bad = 0;

    ew_dsmc_rng_seed(&r, words);
    for (kind = 0; kind < 3; kind++) {
        size_t i, j;
        const uint64_t *out;
        for (i = 0; i < N; i++) {
            double u = ew_dsmc_rng_uniform(&r);
            if (kind == 0)          /* sorted, then moved by a few spacings */
                x[i] = 25.0 * ((double)i + 20.0 * (u - 0.5)) / N;
            else if (kind == 1)     /* shuffled, equal floats: 1e-9 apart */
                x[i] = 25.0 + 1e-9 * floor(200.0 * u);
            else
                x[i] = (i % 7 == 0) ? special[i % 6] : 100.0 * (u - 0.7);
        }
        for (i = 0; i < N; i++) {   /* the insertion sort of the indices */
            for (j = i; j > 0 && x[i] < x[ref[j - 1]]; j--)
                ref[j] = ref[j - 1];
            ref[j] = (uint32_t)i;
        }
        out = ew_dsmc_sort_(x, N, a, b);
        for (i = 0; i < N; i++)
            bad += (uint32_t)out[i] != ref[i];
    }
    EW_CHECK(T, bad == 0, "the sort is the stable (insertion) order: %d misplaced", bad);
}

/* The sort of at least 262144 words (high digit first, sort.c) is the
   stable sort too: nearly sorted positions, and shuffled ones with long
   runs of equal values, against qsort by (x, index). */
static const double *sort_large_x;

static int
sort_large_cmp(const void *a, const void *b)
{
    uint32_t i = *(const uint32_t *)a, j = *(const uint32_t *)b;
    double xi = sort_large_x[i], xj = sort_large_x[j];
    return xi < xj ? -1 : xj < xi ? 1 : (i > j) - (i < j);
}

static void
test_sort_large(ew_test_state *T)
{
    enum { N = 300000 };
    double *x = malloc(N * sizeof *x);
    uint64_t *a = malloc(N * sizeof *a), *b = malloc(N * sizeof *b);
    uint32_t *ref = malloc(N * sizeof *ref);
    ew_dsmc_rng r;
    uint64_t words[4] = {5, 6, 7, 8};
    int kind, bad = 0;

    EW_CHECK(T, x && a && b && ref, "memory of the large sort");
    ew_dsmc_rng_seed(&r, words);
    for (kind = 0; kind < 2 && x && a && b && ref; kind++) {
        size_t i;
        const uint64_t *out;
        for (i = 0; i < N; i++) {
            double u = ew_dsmc_rng_uniform(&r);
            x[i] = kind == 0 ? 25.0 * ((double)i + 30.0 * (u - 0.5)) / N
                             : (i % 3 == 0 ? -0.0 : floor(3000.0 * u) / 7.0);
            ref[i] = (uint32_t)i;
        }
        sort_large_x = x;
        qsort(ref, N, sizeof *ref, sort_large_cmp);
        out = ew_dsmc_sort_(x, N, a, b);
        for (i = 0; i < N; i++)
            bad += (uint32_t)out[i] != ref[i];
    }
    EW_CHECK(T, bad == 0, "the large sort is the stable order: %d misplaced", bad);
    free(x);
    free(a);
    free(b);
    free(ref);
}

/* The gather into sorted order (dsmc.c), smooth (4 arrays) and rough (7),
   on 1 and 3 threads, of 20000 particles and of 270001 (the sort by the
   high digit first): positions moved by up to 20 spacings, reversed, and
   with one particle moved from the front to the back; every array follows
   x, and the ranks moved (returned) are sum |i - old index|. */
static double
gather_value_impl(int a, double x)
{
    return (double)(a + 1) * x + (double)a;
}

static int
gather_case_impl(ew_dsmc_workspace *w, int kind, int na, ew_dsmc_rng *r, size_t *moved)
{
    double *arr[7] = {w->x, w->vx, w->vy, w->vz, w->wx, w->wy, w->wz};
    const size_t n = w->n;
    size_t i, d;
    int a, bad = 0;
    for (i = 0; i < n; i++) {
        double u = ew_dsmc_rng_uniform(r);
        arr[0][i] = kind == 0 ? (double)i + 20.0 * u : kind == 1 ? (double)(n - i) + 0.5 * u
                                                                : (double)i + 0.5 * u;
    }
    if (kind == 2)
        arr[0][0] = (double)n + 1.0;
    for (a = 1; a < na; a++)
        for (i = 0; i < n; i++)
            arr[a][i] = gather_value_impl(a, arr[0][i]);
    *moved = 0;                             /* the ranks, by counting */
    for (i = 0; i < n; i++) {
        size_t rank = 0;
        for (d = i > 24 ? i - 24 : 0; kind == 0 && d < n && d < i + 24; d++)
            rank += arr[0][d] < arr[0][i];
        rank += kind == 0 ? (i > 24 ? i - 24 : 0) : 0;
        if (kind == 1)
            rank = n - 1 - i;
        if (kind == 2)
            rank = i == 0 ? n - 1 : i - 1;
        *moved += rank > i ? rank - i : i - rank;
    }
    bad += ew_dsmc_order_(w) != *moved;
    arr[0] = w->x; arr[1] = w->vx; arr[2] = w->vy; arr[3] = w->vz;
    arr[4] = w->wx; arr[5] = w->wy; arr[6] = w->wz;
    for (i = 1; i < n; i++)
        bad += !(arr[0][i - 1] < arr[0][i]);
    for (a = 1; a < na; a++)
        for (i = 0; i < n; i++)
            bad += arr[a][i] != gather_value_impl(a, arr[0][i]);
    return bad;
}

static void
test_gather(ew_test_state *T)
{
    uint64_t words[4] = {2, 7, 1, 8};
    ew_dsmc_rng r;
    ew_dsmc_rng_seed(&r, words);
    for (int v = 0; v < 6; v++) {
        ew_dsmc_config c;
        ew_dsmc_workspace *w;
        ew_status st;
        ew_dsmc_config_init(&c);
        c.beta = v % 2 == 0 ? -1.0 : 0.5;
        c.threads = v % 4 < 2 ? 1 : 3;
        c.particles = v >= 4 ? 270001 : 20000;
        c.mass = v >= 4 ? 300.0 : 25.0;
        w = ew_dsmc_alloc(&c, &st);
        EW_CHECK(T, w != NULL, "the gather's workspace");
        if (w == NULL)
            continue;
        for (int kind = 0; kind < 3; kind++) {
            size_t moved;
            int bad = gather_case_impl(w, kind, v % 2 == 0 ? 4 : 7, &r, &moved);
            EW_CHECK(T, bad == 0, "gather %d of variant %d: %d values out of order", kind, v, bad);
        }
        ew_dsmc_free(w);
    }
}

/* Smooth spheres gather their velocities inside the cell pass (dsmc.c,
   gather_x_impl) and defer each step's second half-move: against the same
   run with the separate gathers (w_zero cleared), every array and sum is
   the same to the bit after each advance, on 1 and 3 threads, and the
   surface velocities are zero again. */
static int
cell_gather_case_impl(ew_dsmc_workspace *a, ew_dsmc_workspace *b)
{
    const size_t n = a->n;
    size_t i;
    int bad = 0;
    bad += memcmp(a->x, b->x, n * sizeof(double)) != 0;
    bad += memcmp(a->vx, b->vx, n * sizeof(double)) != 0;
    bad += memcmp(a->vy, b->vy, n * sizeof(double)) != 0;
    bad += memcmp(a->vz, b->vz, n * sizeof(double)) != 0;
    bad += a->collisions != b->collisions || a->steps != b->steps;
    bad += memcmp(&a->wall_impulse, &b->wall_impulse, sizeof(double)) != 0;
    bad += memcmp(&a->dissipated, &b->dissipated, sizeof(double)) != 0;
    for (i = 0; i < n; i++)
        bad += a->wx[i] != 0.0 || a->wy[i] != 0.0 || a->wz[i] != 0.0;
    return bad;
}

static void
test_cell_gather(ew_test_state *T)
{
    const double t[3] = {0.5, 1.0, 2.5};
    for (int v = 0; v < 4; v++) {
        ew_dsmc_config c;
        ew_dsmc_workspace *a, *b;
        ew_status st;
        ew_dsmc_config_init(&c);
        c.threads = v % 2 == 0 ? 1 : 3;
        c.bottom = v < 2 ? EW_DSMC_WALL : EW_DSMC_VACUUM;
        c.particles = 20000;
        c.mass = 25.0;
        a = ew_dsmc_alloc(&c, &st);
        b = ew_dsmc_alloc(&c, &st);
        EW_CHECK(T, a != NULL && b != NULL, "the cell gather's workspaces");
        if (a != NULL && b != NULL) {
            EW_CHECK(T, a->w_zero == 1, "a smooth run may gather in the cell pass");
            b->w_zero = 0;                  /* the separate gathers */
            for (int k = 0; k < 3; k++) {
                int bad;
                ew_dsmc_advance(a, t[k]);
                ew_dsmc_advance(b, t[k]);
                bad = cell_gather_case_impl(a, b);
                EW_CHECK(T, bad == 0 && a->collisions > 1000,
                         "variant %d, t = %g: %d differences", v, t[k], bad);
            }
        }
        ew_dsmc_free(a);
        ew_dsmc_free(b);
    }
}

int
main(void)
{
    ew_test_state T = {"test_dsmc", 0, 0};
    test_rule(&T);
    test_rng(&T);
    test_philox(&T);
    test_sort(&T);
    test_sort_large(&T);
    test_gather(&T);
    test_cell_gather(&T);
    test_run(&T);
    test_threads(&T);
    test_small_bins(&T);
    test_scale_limits(&T);
    test_homogeneous(&T);
    test_enskog(&T);
    test_enskog_expansion(&T);
    test_advance(&T);
    test_advance_homogeneous(&T);
    test_fall(&T);
    test_gravity(&T);
    test_plate(&T);
    return ew_test_summary(&T);
}
