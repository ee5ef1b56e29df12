/*
 * test_hybrid.c -- the particle-continuum hybrid (csrc/hybrid/): bad
 * configurations, and the conservation across the interface (H6), (H7).
 */
#include <math.h>
#include <stdio.h>

#include "hybrid/ew_hybrid.h"
#include "tests/ew_test.h"

static void
test_check(ew_test_state *T)
{
    ew_hybrid_config c;
    const char *field = NULL;

    ew_hybrid_config_init(&c);
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_SUCCESS && field == NULL,
             "defaults valid (%s)", field ? field : "");
    c.knudsen = 0.0;
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_EDOM
             && field != NULL && field[0] == 'k', "knudsen 0");
    ew_hybrid_config_init(&c);
    c.e = 1.5;
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_EDOM, "e 1.5");
    ew_hybrid_config_init(&c);
    c.seed[0] = 0;
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_EDOM, "seed 0");
    ew_hybrid_config_init(&c);
    EW_CHECK(T, ew_hybrid_check(&c, NAN, &field) == EW_EDOM, "t NaN");
    ew_hybrid_config_init(&c);
    c.transport = EW_SOLVER_EULER;
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_EDOM && field != NULL
             && field[0] == 't', "Euler continuum refused");
    c.rotation = EW_ROTATION_LOCKED;
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_EDOM, "Euler, locked, refused");
    /* the first continuum cell must hold EW_HYBRID_CELL_PARTICLES_MIN
       particles' mass: 400 cells over H(1) do not, the automatic choice
       does */
    ew_hybrid_config_init(&c);
    c.cells = 400;
    EW_CHECK(T, ew_hybrid_check(&c, 1.0, &field) == EW_EDOM && field != NULL
             && field[0] == 'c' && ew_hybrid_cell_particles(&c, 1.0) < 20.0,
             "400 cells at t = 1");
    c.cells = 0;
    EW_CHECK(T, ew_hybrid_cell_particles(&c, 1.0) >= EW_HYBRID_CELL_PARTICLES_MIN,
             "automatic cells: %g", ew_hybrid_cell_particles(&c, 1.0));
    EW_CHECK(T, isnan(ew_hybrid_cell_particles(NULL, 1.0)), "NULL");
    EW_CHECK(T, ew_hybrid_alloc(NULL, 1.0, NULL) == NULL, "NULL config");
    EW_CHECK(T, ew_hybrid_advance(NULL, 1.0) == EW_EINVAL, "NULL advance");
}

/* One run: the budgets of (H6) and (H7) at two times. */
static void
test_budgets(ew_test_state *T, double e, double beta, ew_solver_transport tr,
             ew_solver_rotation rot)
{
    ew_hybrid_config c;
    ew_hybrid_workspace *w;
    ew_hybrid_frame f;
    ew_status st;
    double times[2] = {2.0, 6.0};
    int k;

    ew_hybrid_config_init(&c);
    c.e = e;
    c.beta = beta;
    c.knudsen = 0.2;
    c.cells = 100;
    c.transport = tr;
    c.rotation = rot;
    c.seed[1] = 7;
    w = ew_hybrid_alloc(&c, times[1], &st);
    EW_CHECK(T, w != NULL && st == EW_SUCCESS, "alloc: %s", ew_strerror(st));
    if (w == NULL)
        return;
    for (k = 0; k < 2; k++) {
        double Eb, scale, Jc, Ec;
        st = ew_hybrid_advance(w, times[k]);
        EW_CHECK(T, st == EW_SUCCESS, "advance: %s", ew_strerror(st));
        if (st != EW_SUCCESS)
            break;
        ew_hybrid_get_frame(w, &f);
        scale = f.energy_particles0;
        Eb = f.energy_particles + f.dissipated_particles + f.booked_energy;
        EW_CHECK(T, fabs(Eb - f.energy_particles0) <= 1e-12 * scale,
                 "particle energy: %.17g vs %.17g", Eb, f.energy_particles0);
        EW_CHECK(T, fabs((f.momentum_particles_raw - f.momentum_particles0)
                         + f.booked_impulse) <= 1e-12 * (fabs(f.booked_impulse) + 1e-3),
                 "particle momentum: %.17g vs %.17g",
                 f.momentum_particles_raw - f.momentum_particles0, -f.booked_impulse);
        Jc = f.booked_impulse;
        Ec = f.booked_energy;
        EW_CHECK(T, fabs(f.momentum_continuum - (f.wall_impulse - Jc))
                    <= 1e-12 * (fabs(f.wall_impulse) + fabs(Jc)),
                 "continuum momentum: %.17g vs %.17g", f.momentum_continuum,
                 f.wall_impulse - Jc);
        EW_CHECK(T, fabs(f.continuum_residual + Ec - f.continuum_entropy_fix)
                    <= 1e-11 * (fabs(Ec) + 1.0),
                 "continuum energy: residual %.3g booked %.17g fix %.3g",
                 f.continuum_residual, f.booked_energy, f.continuum_entropy_fix);
        EW_CHECK(T, f.collisions > 0 && f.emitted > 0 && f.coupling_steps > 0,
                 "activity: %zu collisions, %zu emitted", f.collisions, f.emitted);
        EW_CHECK(T, f.kinetic > 0.0 && f.momentum > 0.0, "KE %g M %g", f.kinetic,
                 f.momentum);
        printf("  e=%g beta=%g tr=%d rot=%d t=%g: KE %.5f (p %.5f) M %.5f X_I %.4f coll %zu "
               "steps %zu/%zu res %.3g\n", e, beta, (int)tr, (int)rot, f.t, f.kinetic,
               f.kinetic_particles, f.momentum, f.X_I, f.collisions, f.particle_steps,
               f.coupling_steps, f.continuum_residual + Ec - f.continuum_entropy_fix);
    }
    ew_hybrid_free(w);
}

int
main(void)
{
    ew_test_state T = {"hybrid", 0, 0};
    test_check(&T);
    test_budgets(&T, 0.9, -1.0, EW_SOLVER_NAVIER_STOKES, EW_ROTATION_RELAXING);
    test_budgets(&T, 0.9, 0.5, EW_SOLVER_NAVIER_STOKES, EW_ROTATION_RELAXING);
    test_budgets(&T, 0.9, 0.5, EW_SOLVER_NAVIER_STOKES, EW_ROTATION_LOCKED);
    test_budgets(&T, 0.9, -1.0, EW_SOLVER_NAVIER_STOKES, EW_ROTATION_LOCKED);
    return ew_test_summary(&T);
}
