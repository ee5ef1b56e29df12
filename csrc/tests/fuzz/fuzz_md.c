/*
 * fuzz_md.c -- the molecular dynamics from fuzzed configurations.
 *
 * The input sets every field of ew_md_config (counts one time in eight out
 * of range, reals one time in eight as raw bits), up to three output times
 * and a monitor that may interrupt the run (the advance is then resumed
 * once).
 * The work is bounded: at most 300 particles, t at most 2 per output, the
 * monitor stops a run beyond 20000 collisions, and a column's particles
 * stay within about 1000 of its length unit (8 sqrt(T_tr0 (1 + theta0)) t
 * at most that): a column's free flight is cell crossings, which no
 * collision count bounds (T_tr0 = 1e62 or theta0 = 1e80 from raw bits
 * crossed cells for minutes).
 *
 * The bytes after these choose the geometry (the box when the input ends
 * there, so the older corpus still drives the box), the column's width,
 * bins and t_end; a column's frames are checked too: the bins hold every
 * particle, momentum equals the wall's impulse and no pair overlaps (over
 * every pair, ew_md_min_distance_all).  A byte after those (when the input
 * has one) sets the clustering index's cell side (cluster_cell, one time
 * in eight raw bits); each frame's pair ratios are positive and finite,
 * or NaN for an interval without collisions, its clustering index finite
 * and non-negative or NaN (fewer than 2 cells per side).
 *
 * A last group of bytes (when the input has them) sets gravity, the
 * plate's amplitude and frequency and its restitution (geometry 3 is the
 * plate, refused without gravity); in gravity the frame's energy budget
 * (kinetic_total + potential + dissipated - injected) stays at its start
 * and the momentum at wall_impulse - g M t, both to 1e-9, and the bound
 * on the flights includes g t and the plate's speed.
 *
 * Properties: an invalid configuration gives EW_EDOM or EW_EINVAL from
 * ew_md_alloc and no workspace; ew_md_init succeeds or reports EW_EDOM
 * (a lattice that does not fit), EW_EFAILED (random addition jammed) or
 * EW_EINTR; frames come at the output times with non-decreasing counters,
 * finite non-negative temperatures, an energy that never grows (beyond
 * round-off) and no overlap (smallest distance above 1 - 1e-9).  An output
 * time before the clock or not finite (raw bits) gives EW_EDOM and leaves
 * the state as it was; any other time never does.
 */
#include <stdlib.h>

#include "expwave.h"
#include "tests/fuzz/fuzz.h"

#define FZ_MD_MAX_COLLISIONS 20000u

typedef struct {
    unsigned stop_after, calls;
} md_fz_ctx;

static int
on_monitor(double t, size_t collisions, void *vctx)
{
    md_fz_ctx *c = vctx;
    (void)t;
    c->calls++;
    if (collisions > FZ_MD_MAX_COLLISIONS)
        return 1;
    return c->stop_after != 0 && c->calls >= c->stop_after;
}

static size_t
fz_md_count(fz_input *in, size_t lo, size_t hi)
{
    return (fz_u8(in) % 8 == 0) ? (size_t)fz_u16(in)
                                : lo + (size_t)fz_u16(in) % (hi - lo + 1);
}

/* The column's frame at the output time: bins that hold the whole
   column, momentum from the wall alone, no overlap over every pair. */
static void
column_frame_impl(ew_md_workspace *w, const ew_md_config *c, double t, double e0)
{
    ew_md_column_frame f;
    double mass = 0.0, d, wt = 1.0 / (c->width * c->width);
    size_t b;
    FZ_ASSERT(ew_md_get_column_frame(w, &f) == EW_SUCCESS && f.t == t, "column frame");
    for (b = 0; b < f.nbins; b++)
        mass += f.dh[b];
    FZ_ASSERT(fabs(mass - wt * (double)c->particles) <= 1e-9 * mass, "bins: %g", mass);
    FZ_ASSERT(c->geometry == EW_MD_VACUUM
              || fabs(f.momentum - (f.wall_impulse - c->gravity * mass * t))
                 <= 1e-9 * (1.0 + fabs(f.wall_impulse) + c->gravity * mass * t),
              "momentum %g, wall %g, g M t %g", f.momentum, f.wall_impulse,
              c->gravity * mass * t);
    FZ_ASSERT(c->gravity == 0.0
              || fabs(f.kinetic_total + f.potential + f.dissipated - f.injected - e0)
                 <= 1e-9 * (fabs(e0) + fabs(f.potential) + fabs(f.injected)),
              "energy budget %.17g against %.17g",
              f.kinetic_total + f.potential + f.dissipated - f.injected, e0);
    FZ_ASSERT(c->geometry != EW_MD_VACUUM || fabs(f.momentum) <= 1e-9 * (1.0 + f.kinetic_total),
              "momentum %g without a wall", f.momentum);
    FZ_ASSERT(f.grid_low <= f.front && isfinite(f.kinetic_total), "grid %g, front %g",
              f.grid_low, f.front);
    FZ_ASSERT(ew_md_min_distance_all(w, &d) == EW_SUCCESS && d > 1.0 - 1e-9, "overlap: %.17g", d);
    FZ_ASSERT(f.pair_collisions == 0 ? isnan(f.pair_normal) && isnan(f.pair_speed)
              : f.pair_normal > 0.0 && isfinite(f.pair_normal) && f.pair_speed > 0.0
                && isfinite(f.pair_speed), "pairs %zu: %g %g", f.pair_collisions,
              f.pair_normal, f.pair_speed);
    FZ_ASSERT(f.cluster_cells >= 1 && (isnan(f.cluster_mean) || f.cluster_mean >= 0.0),
              "cluster %g over %zu cells", f.cluster_mean, f.cluster_cells);
    for (b = 0; b < f.nbins; b++)
        FZ_ASSERT(isnan(f.cluster[b]) || (f.cluster[b] >= 0.0 && isfinite(f.cluster[b])),
                  "cluster[%zu] = %g", b, f.cluster[b]);
}

/* The box frame's pair ratios and clustering index (ew_md.h). */
static void
box_pairs_impl(const ew_md_frame *f)
{
    const double r[4] = {f->pair_normal, f->pair_speed, f->pair_tangential, f->pair_cm};
    int k;
    for (k = 0; k < 4; k++)
        FZ_ASSERT(f->pair_collisions == 0 ? isnan(r[k]) : r[k] >= 0.0 && isfinite(r[k]),
                  "pair ratio %d: %g after %zu collisions", k, r[k], f->pair_collisions);
    FZ_ASSERT(f->cluster_cells >= 1 && (f->cluster_cells < 2 ? isnan(f->cluster)
                                        : f->cluster >= 0.0 && isfinite(f->cluster)),
              "cluster %g over %zu cells", f->cluster, f->cluster_cells);
}

/* The box's exported state: its energy is the frame's, its positions lie
   in the box; a column's, or a wrong count or a NULL array, is EW_EINVAL. */
static void
state_impl(const ew_md_workspace *w, const ew_md_config *c, const ew_md_frame *f)
{
    size_t n = c->particles, i, k;
    double *r = malloc(9 * n * sizeof(double) + 1), K = 0.0;
    if (r == NULL)
        return;
    FZ_ASSERT(ew_md_get_state(w, n + 1, r, r + 3 * n, r + 6 * n) == EW_EINVAL
              && ew_md_get_state(w, n, r, NULL, r + 6 * n) == EW_EINVAL, "state: bad arguments");
    if (c->geometry != EW_MD_BOX) {
        FZ_ASSERT(ew_md_get_state(w, n, r, r + 3 * n, r + 6 * n) == EW_EINVAL, "state: column");
        free(r);
        return;
    }
    FZ_ASSERT(ew_md_get_state(w, n, r, r + 3 * n, r + 6 * n) == EW_SUCCESS, "state");
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) {
            double v = r[3 * n + 3 * i + k], W = r[6 * n + 3 * i + k], x = r[3 * i + k];
            K += 0.5 * (v * v + c->kappa * W * W);
            FZ_ASSERT(x >= 0.0 && x < f->box, "state: x = %.17g outside [0, %g)", x, f->box);
        }
    FZ_ASSERT(fabs(K - f->energy) <= 1e-12 * f->energy, "state: energy %.17g, frame %.17g",
              K, f->energy);
    free(r);
}

/* Advance to each output (an interrupt resumed once) and check its frame. */
static void
drive_impl(ew_md_workspace *w, const ew_md_config *c, const double *t, size_t nt,
           md_fz_ctx *mc)
{
    ew_md_frame f, prev;
    ew_md_column_frame f0;
    double e0 = 0.0;
    size_t k;
    int resumed = 0;
    ew_status st;
    FZ_ASSERT(ew_md_get_frame(w, &prev) == EW_SUCCESS, "first frame");
    if (c->geometry != EW_MD_BOX) {       /* the energy budget's start */
        FZ_ASSERT(ew_md_get_column_frame(w, &f0) == EW_SUCCESS, "first column frame");
        e0 = f0.kinetic_total + f0.potential + f0.dissipated - f0.injected;
    }
    for (k = 0; k < nt; k++) {
        double d;
        if (!(isfinite(t[k]) && t[k] >= prev.t)) {
            FZ_ASSERT(ew_md_advance(w, t[k]) == EW_EDOM, "advance to %g from %g", t[k], prev.t);
            FZ_ASSERT(ew_md_get_frame(w, &f) == EW_SUCCESS && f.t == prev.t
                      && f.events == prev.events, "state after EW_EDOM");
            prev = f;
            continue;
        }
        while ((st = ew_md_advance(w, t[k])) == EW_EINTR && !resumed) {
            resumed = 1;
            mc->stop_after = 0;
        }
        if (st != EW_SUCCESS) {
            FZ_ASSERT(st == EW_EINTR || st == EW_EMAXITER, "advance: status %d", (int)st);
        /* (EW_EFAILED, a plate search that did not converge, is not
           allowed either: never seen) */
            return;
        }
        FZ_ASSERT(ew_md_get_frame(w, &f) == EW_SUCCESS && f.t == t[k], "frame at %g", t[k]);
        FZ_ASSERT(f.collisions >= prev.collisions && f.events >= prev.events
                  && f.elastic <= f.collisions, "counters");
        FZ_ASSERT(f.T_tr >= 0.0 && isfinite(f.T_tr) && f.T_rot >= 0.0 && isfinite(f.T_rot)
                  && isfinite(f.energy)
                  && (c->gravity > 0.0 || f.energy <= prev.energy * (1.0 + 1e-12)),
                  "T_tr %g T_rot %g energy %g -> %g", f.T_tr, f.T_rot, prev.energy, f.energy);
        FZ_ASSERT(ew_md_min_distance(w, &d) == EW_SUCCESS && d > 1.0 - 1e-9,
                  "overlap: %.17g", d);
        if (c->geometry != EW_MD_BOX)
            column_frame_impl(w, c, t[k], e0);
        else
            box_pairs_impl(&f);
        state_impl(w, c, &f);
        prev = f;
    }
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    ew_md_config c;
    ew_md_workspace *w;
    md_fz_ctx mc = {0, 0};
    unsigned stop_after;
    double t[3];
    size_t nt, k;
    ew_status st;

    fz_setup();
    ew_md_config_init(&c);
    c.e = fz_param(&in, 0.0, 1.0);
    c.beta = fz_param(&in, -1.0, 1.0);
    c.kappa = fz_param(&in, 0.05, 2.0 / 3.0);
    c.phi = fz_param(&in, 0.0, 0.55);
    c.particles = fz_md_count(&in, 90, 300);
    c.T_tr0 = fz_param(&in, 1e-3, 3.0);
    c.theta0 = fz_param(&in, 0.0, 3.0);
    c.t_c = fz_param(&in, 0.0, 0.1);
    c.equilibrate = fz_md_count(&in, 0, 3);
    for (k = 0; k < 4; k++)
        c.seed[k] = fz_bits(&in, 8);
    c.max_collisions = (fz_u8(&in) % 4 == 0) ? (size_t)fz_u16(&in) : 0;
    c.monitor = on_monitor;
    c.monitor_ctx = &mc;
    c.monitor_work = 1 + fz_u8(&in) * 16u;
    stop_after = (fz_u8(&in) % 2) ? 1 + fz_u8(&in) % 8 : 0;
    nt = fz_u8(&in) % 4;
    for (k = 0; k < nt; k++)
        t[k] = (k ? t[k - 1] : 0.0) + fz_param(&in, 0.0, 2.0);
    c.geometry = (ew_md_geometry)(fz_u8(&in) % 4);   /* 3: the plate */
    if (c.geometry != EW_MD_BOX) {
        c.width = fz_param(&in, 2.0, 8.0);
        c.bin_particles = fz_md_count(&in, 1, 40);
        c.t_end = fz_param(&in, 0.0, 6.0);
    }
    if (in.n > 0)
        c.cluster_cell = fz_param(&in, 0.5, 8.0);
    if (in.n > 0) {               /* gravity and the plate */
        c.gravity = fz_param(&in, 0.0, 3.0);
        c.plate_amplitude = fz_param(&in, 0.0, 0.5);
        c.plate_frequency = fz_param(&in, 0.0, 5.0);
        c.wall_restitution = fz_param(&in, 0.0, 1.0);
    }

    /* bounded work only */
    if (c.particles > 300 || c.equilibrate > 3)
        return 0;
    for (k = 0; k < nt; k++)
        if (!(t[k] <= 2.0 * (double)(k + 1)))
            return 0;
    if (c.geometry != EW_MD_BOX && nt > 0 && ew_md_config_check(&c) == EW_SUCCESS
        && !(8.0 * (sqrt(c.T_tr0 * (1.0 + c.theta0)) + c.gravity * t[nt - 1]
                    + (c.geometry == EW_MD_PLATE ? 6.3 * c.plate_amplitude * c.plate_frequency
                                                 : 0.0)) * t[nt - 1] <= 1e3))
        return 0;

    w = ew_md_alloc(&c, &st);
    FZ_ASSERT((w == NULL) == (st != EW_SUCCESS), "alloc: status %d", (int)st);
    if (w == NULL) {
        FZ_ASSERT(st == EW_EDOM || st == EW_EINVAL, "alloc: status %d", (int)st);
        FZ_ASSERT(ew_md_config_check(&c) == st, "check and alloc disagree");
        return 0;
    }
    st = ew_md_init(w);
    FZ_ASSERT(st == EW_SUCCESS || st == EW_EDOM || st == EW_EFAILED || st == EW_EINTR,
              "init: status %d", (int)st);
    if (st == EW_SUCCESS) {
        mc.stop_after = stop_after;   /* interrupts of the run, not of init */
        mc.calls = 0;
        drive_impl(w, &c, t, nt, &mc);
    }
    else
        FZ_ASSERT(ew_md_advance(w, 1.0) == EW_EINVAL, "advance after a failed init");
    ew_md_free(w);
    return 0;
}
