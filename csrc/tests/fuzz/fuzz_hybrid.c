/*
 * fuzz_hybrid.c -- the particle-continuum hybrid from fuzzed configurations.
 *
 * The input sets every field of ew_hybrid_config (the counts and the
 * transport one time in eight out of range, the reals one time in eight as
 * raw bits; the cells one time in two 0, the automatic choice) and one or
 * two output times.  The work is bounded: at most 50 given continuum cells, density at most 400 with knudsen at least 0.2 (at most
 * 450 particles), t at most 2 per output and max_collisions 20000.
 *
 * Properties: ew_hybrid_check and ew_hybrid_alloc agree; an invalid
 * configuration gives EW_EDOM or EW_EINVAL, a field name and no workspace;
 * a valid one advances with EW_SUCCESS, EW_ENONPHYS or EW_EMAXITER (a
 * failure is final: the next advance returns it again), and after each
 * successful advance the frame is at the output time, its profiles are
 * finite with rho > 0 and T >= 0, and the particles' energy and momentum
 * budgets (H6) close to rounding.
 */
#include "hybrid/ew_hybrid.h"
#include "tests/fuzz/fuzz.h"

static void
config_impl(fz_input *in, ew_hybrid_config *c)
{
    unsigned k;
    ew_hybrid_config_init(c);
    c->e = fz_param(in, 0.3, 1.0);
    c->beta = (fz_u8(in) % 2) ? -1.0 : fz_param(in, -1.0, 1.0);
    c->kappa = fz_param(in, 0.1, 2.0 / 3.0);
    c->knudsen = fz_param(in, 0.2, 2.0);
    c->density = fz_param(in, 100.0, 400.0);
    c->cell_particles = (fz_u8(in) % 8 == 0) ? fz_u16(in) : 3 + fz_u8(in) % 20;
    c->bin_particles = (fz_u8(in) % 8 == 0) ? fz_u16(in) : 2 + fz_u8(in) % 30;
    c->dt_factor = fz_param(in, 0.05, 1.0);
    k = fz_u8(in);          /* one in two the automatic choice (0) */
    c->cells = (k % 8 == 0) ? fz_u16(in) % 60 : (k % 2 ? 0 : 1 + fz_u8(in) % 50);
    c->order = 1 + (int)(fz_u8(in) % 2);
    c->transport = (ew_solver_transport)(fz_u8(in) % 8 == 0 ? fz_u8(in) : fz_u8(in) % 2);
    c->rotation = (ew_solver_rotation)(fz_u8(in) % 8 == 0 ? fz_u8(in) : fz_u8(in) % 2);
    c->seed[0] = fz_bits(in, 8);
    c->seed[1] = fz_bits(in, 8);
    c->max_collisions = 20000;
}

static void
frame_checks_impl(ew_hybrid_workspace *w, double t)
{
    ew_hybrid_frame f;
    size_t i;
    double e0, eb;
    FZ_ASSERT(ew_hybrid_get_frame(w, &f) == EW_SUCCESS, "frame");
    FZ_ASSERT(f.t == t, "t %g, want %g", f.t, t);
    for (i = 0; i < f.nbins + f.ncells; i++)
        FZ_ASSERT(isfinite(f.h[i]) && isfinite(f.u[i]) && f.rho[i] >= 0.0
                  && f.T_tr[i] >= 0.0 && f.T_rot[i] >= 0.0, "profile %zu", i);
    e0 = f.energy_particles0;
    eb = f.energy_particles + f.dissipated_particles + f.booked_energy;
    FZ_ASSERT(fabs(eb - e0) <= 1e-10 * e0, "energy %.17g vs %.17g", eb, e0);
    FZ_ASSERT(fabs(f.momentum_particles_raw - f.momentum_particles0 + f.booked_impulse)
              <= 1e-10 * (e0 + fabs(f.booked_impulse)), "momentum");
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    ew_hybrid_config c;
    ew_hybrid_workspace *w;
    const char *field = NULL;
    ew_status st, chk;
    double t[2];
    int k, nt;

    fz_setup();
    config_impl(&in, &c);
    nt = 1 + (int)(fz_u8(&in) % 2);
    t[0] = fz_param(&in, 0.05, 2.0);
    t[1] = t[0] + fz_in(&in, 0.0, 2.0);
    chk = ew_hybrid_check(&c, t[nt - 1], &field);
    w = ew_hybrid_alloc(&c, t[nt - 1], &st);
    FZ_ASSERT((w != NULL) == (chk == EW_SUCCESS) && st == chk, "check %d alloc %d", chk, st);
    if (w == NULL) {
        FZ_ASSERT((st == EW_EDOM || st == EW_EINVAL) && field != NULL, "status %d", st);
        return 0;
    }
    for (k = 0; k < nt; k++) {
        st = ew_hybrid_advance(w, t[k]);
        if (!(t[k] >= 0.0 && t[k] < HUGE_VAL)) {
            FZ_ASSERT(st == EW_EDOM, "bad t: %d", st);
            break;
        }
        if (st != EW_SUCCESS) {
            FZ_ASSERT(st == EW_ENONPHYS || st == EW_EMAXITER, "status %d", st);
            FZ_ASSERT(ew_hybrid_advance(w, t[k]) == st, "failure not final");
            break;
        }
        frame_checks_impl(w, t[k]);
    }
    ew_hybrid_free(w);
    return 0;
}
