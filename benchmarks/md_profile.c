/*
 * md_profile.c -- a C driver of the molecular dynamics for profilers
 * (valgrind --tool=callgrind / cachegrind, perf): elastic smooth spheres
 * in the periodic box, no equilibration, run to a number of collisions
 * per particle.  Prints N, phi, collisions, events and the CPU seconds of
 * the dynamics (ew_md_advance alone, not the placement).
 *
 *   make build/ctest/libew.a
 *   cc -O2 -Icsrc benchmarks/md_profile.c build/ctest/libew.a \
 *      $(gsl-config --libs) -lm -o build/md_profile
 *   valgrind --tool=callgrind build/md_profile 10000 0.1 2
 *
 * The instructions per collision are the inclusive count of md_run over
 * the collisions printed.  The hash printed last is of the final state
 * (positions, velocities, surface velocities; independent of the
 * particles' numbering): two builds that print the same hash ran the
 * same trajectories.  The driver reads the workspace (md_impl.h), so it
 * is built against the headers of the core it links.
 *
 * With a fourth argument "column" it drives instead the expanding column
 * (e = 0.9 smooth, the wall, width 20 sigma, T_tr0 = 3/5, no
 * equilibration) for the same number of collisions per particle; a
 * fifth argument sets e (box and column alike; default 1 in the box, 0.9
 * in the column):
 *
 *   build/md_profile 100000 0.3 2 box 0.9
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "md/md_impl.h"

int
main(int argc, char **argv)
{
    ew_md_config c;
    ew_md_workspace *w;
    ew_md_frame f;
    ew_status st;
    clock_t t0;
    double per;
    if (argc < 4) {
        fprintf(stderr, "usage: %s N phi collisions-per-particle [box|column [e]]\n", argv[0]);
        return 2;
    }
    ew_md_config_init(&c);
    c.particles = (size_t)strtod(argv[1], NULL);
    c.phi = strtod(argv[2], NULL);
    per = strtod(argv[3], NULL);
    c.equilibrate = 0;
    c.max_collisions = (size_t)(per * (double)c.particles);
    if (argc > 4 && strcmp(argv[4], "column") == 0) {
        c.geometry = EW_MD_WALL;
        c.e = 0.9;
        c.T_tr0 = 0.6;
        c.t_end = 10.0;
    }
    if (argc > 5)
        c.e = strtod(argv[5], NULL);
    w = ew_md_alloc(&c, &st);
    if (w == NULL || ew_md_init(w) != EW_SUCCESS) {
        fprintf(stderr, "md_profile: allocation or placement failed (%d)\n", st);
        return 1;
    }
    t0 = clock();
    st = ew_md_advance(w, 1e300);
    per = (double)(clock() - t0) / CLOCKS_PER_SEC;
    ew_md_get_frame(w, &f);
    printf("N %zu phi %g collisions %zu events %zu cpu %.4g coll/s %.4g bytes/particle %.1f"
           " a2 %.17g hash %016llx\n",
           c.particles, c.phi, f.collisions, f.events, per, (double)f.collisions / per,
           (double)ew_md_bytes(&c) / (double)c.particles, f.a2,
           (unsigned long long)md_state_hash(w));
    ew_md_free(w);
    return st == EW_EMAXITER ? 0 : 1;
}
