/*
 * ew_hybrid.h -- the particle-continuum hybrid of the expansion: particles
 * (the DSMC's collision rule) at the free-molecular front, the Lagrangian
 * solver below, coupled at a material mass shell (csrc/hybrid/hybrid.c
 * derives the coupling; docs/hybrid.md).
 *
 * Units are those of the solver and the DSMC, (7).  The mass coordinate h
 * counts from the vacuum; the particles hold 0 < h < h_I, the solver
 * h > h_I, and h_I = lambda_h / knudsen with lambda_h = 1/(sqrt(2) pi),
 * the mean free path in h: the shell above which lie 1/knudsen mean free
 * paths of gas.  Nothing here has global state.
 */
#ifndef EW_HYBRID_H
#define EW_HYBRID_H

#include <stddef.h>
#include <stdint.h>

#include "expwave.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The mean free path in the mass coordinate, 1/(sqrt(2) pi). */
#define EW_HYBRID_LAMBDA_H 0.22507907903927651
/* knudsen in [MIN, MAX]: h_I from 225 (MIN) down to 0.045 (MAX) */
#define EW_HYBRID_KNUDSEN_MIN 1e-3
#define EW_HYBRID_KNUDSEN_MAX 5.0
/* the default threshold: particles where Kn > 0.1 (h_I = 2.25) */
#define EW_HYBRID_KNUDSEN 0.1
/* the fewest and most simulation particles of the front */
#define EW_HYBRID_PARTICLES_MIN 10
#define EW_HYBRID_PARTICLES_MAX 10000000
/* The default simulation particles per unit of h, 5 times the DSMC's:
   cell 0 of the continuum then holds the mass of 60-120 particles at the
   default cells, and the noise of the impulse booked into it stays well
   below its momentum.  At the DSMC's 400 (12-24 particles' mass) cell 0
   folded (V or P <= 0) in 1 of 12 short Euler runs at (e, beta) =
   (0.9, 0.5) and in 3 of 6 runs to tau = 100 with Navier-Stokes
   (docs/hybrid.md). */
#define EW_HYBRID_DENSITY 2000
/* The fewest particles whose mass the continuum's first cell must hold
   (density times its mass, ew_hybrid_cell_particles): below it the noise
   of the impulse booked into cell 0 folds it.  Measured: no failure in 160
   replicas to tau = 100 at 24.7-141 (e = 0.7, 0.8, 0.9, 0.95
   smooth, (0.9, 0.5), (0.9, 1)), failures at 16.8 (e = 0.5 at 400 cells
   with knudsen 0.1 and 0.05; docs/hybrid.md). */
#define EW_HYBRID_CELL_PARTICLES_MIN 20.0
/* the default continuum cells (uniform, over H(t_last) of (12)) */
#define EW_HYBRID_CELLS 400

typedef struct {
    double e, beta, kappa;     /* the collision rule (ew_dsmc_rule_init)     */
    double knudsen;            /* the threshold Kn_I: h_I = lambda_h / Kn_I  */
    double density;            /* simulation particles per unit of h (> 0)   */
    size_t cell_particles;     /* Nc of the collision cells (>= 3)           */
    size_t bin_particles;      /* particles per output bin (>= 2)            */
    double dt_factor;          /* particle step / shortest collision time    */
    size_t cells;              /* continuum cells over H(t_last), uniform; 0:
                                  EW_HYBRID_CELLS, or fewer so that the first
                                  holds EW_HYBRID_CELL_PARTICLES_MIN
                                  particles' mass                          */
    int order;                 /* of the solver: 1 or 2                      */
    ew_solver_transport transport; /* the continuum's transport model       */
    ew_solver_rotation rotation;   /* the continuum's rotation (locked, or
                                      relaxing: T_rot a field of its own)   */
    uint64_t seed[4];          /* not all zero                               */
    size_t max_collisions;     /* 0: no limit; else EW_EMAXITER beyond it    */
} ew_hybrid_config;

/* Defaults: smooth spheres e = 1 (kappa 0.4), knudsen EW_HYBRID_KNUDSEN,
   EW_HYBRID_DENSITY particles per unit of h, EW_DSMC_CELL, EW_DSMC_BIN,
   EW_DSMC_DT_FACTOR, cells 0 (automatic), order 2, Navier-Stokes with
   the relaxing rotation, seed
   {1, 0, 0, 0}, no collision limit. */
void ew_hybrid_config_init(ew_hybrid_config *c);

/* EW_SUCCESS, or EW_EDOM/EW_EINVAL with *field (may be NULL) naming the
   member that fails ("e", "beta", "kappa", "knudsen", "density",
   "particles" (density h_I outside the particle limits),
   "cell_particles", "bin_particles", "dt_factor", "cells" (also when the
   first continuum cell would hold the mass of fewer than
   EW_HYBRID_CELL_PARTICLES_MIN particles), "order",
   "transport", "rotation", "seed", "t_last", "closure" (no valid closure, or no
   transport coefficients, at (e, beta, kappa))) for a run to t_last. */
ew_status ew_hybrid_check(const ew_hybrid_config *c, double t_last,
                          const char **field);

/* The particles' mass that the continuum's first cell holds in a run of c
   to t_last: density times the mass of the solver's first cell (its
   uniform mesh over H(min(t_last, t_g)), ew_solver_geometry); NaN for a
   configuration that ew_hybrid_check refuses for another reason.  Below
   EW_HYBRID_CELL_PARTICLES_MIN ew_hybrid_check refuses "cells". */
double ew_hybrid_cell_particles(const ew_hybrid_config *c, double t_last);

/* The state at the current time.  Arrays point into the workspace (valid
   until its next advance or free): nbins particle bins (bins of
   bin_particles consecutive particles from the vacuum side, as the DSMC's
   frames), then ncells continuum cells. */
typedef struct {
    double t;
    size_t nbins, ncells;
    const double *h, *dh, *X;      /* nbins + ncells: centre, mass, position */
    const double *rho, *u, *T_tr, *T_rot;
    double h_I;                    /* the interface's mass coordinate       */
    double X_I, u_I;               /* its position, its last velocity       */
    /* integrals (the DSMC's and the solver's definitions) */
    double kinetic;                /* bulk KE: particles (bias-free, per bin)
                                      plus (1/2) sum u^2 dh of the cells    */
    double kinetic_particles, kinetic_continuum;
    double momentum;               /* -(sum w v_x - initial) - sum u dh     */
    double momentum_particles, momentum_continuum;
    /* the interface ledger: momentum and energy the particles gave up at
       the piston, all of it booked into cell 0 in the same coupling step */
    double booked_impulse, booked_energy;
    /* particle budget: sum w ((1/2)|v|^2 + (1/2) kappa |W|^2) now, at
       t = 0, and lost in collisions: energy_particles + dissipated_particles
       + booked_energy = energy_particles0 to rounding (H6) */
    double energy_particles, energy_particles0, dissipated_particles;
    double momentum_particles_raw; /* sum w v_x                             */
    double momentum_particles0;    /* its initial value                     */
    /* the continuum's own budget (the solver's frame): residual + booked
       energy - entropy_fix is rounding; wall_impulse - booked impulse
       equals -sum u dh to rounding (H7) */
    double continuum_residual, continuum_entropy_fix, wall_impulse;
    size_t particles, collisions, particle_steps, coupling_steps;
    size_t emitted;                /* particles re-emitted at the piston     */
    double seconds;                /* CPU seconds so far                     */
} ew_hybrid_frame;

typedef struct ew_hybrid_workspace ew_hybrid_workspace;

/* A workspace for c and a run to t_last (the solver's mesh is designed for
   it), at t = 0: particles uniform on [0, h_I] with Maxwellian velocities
   (T_tr = 1/gamma, T_rot = theta_0 T_tr), the solver's undisturbed gas
   beyond.  *status: EW_SUCCESS, EW_EDOM/EW_EINVAL, EW_ENOMEM. */
ew_hybrid_workspace *ew_hybrid_alloc(const ew_hybrid_config *c, double t_last,
                                     ew_status *status);
void ew_hybrid_free(ew_hybrid_workspace *w);

/* Advance to t1 (>= the current time, finite).  EW_SUCCESS, EW_EDOM,
   EW_ENOMEM, EW_EMAXITER (max_collisions), EW_ENONPHYS (the solver's);
   a failure is final. */
ew_status ew_hybrid_advance(ew_hybrid_workspace *w, double t1);
double ew_hybrid_time(const ew_hybrid_workspace *w);
ew_status ew_hybrid_get_frame(ew_hybrid_workspace *w, ew_hybrid_frame *f);

#ifdef __cplusplus
}
#endif

#endif /* EW_HYBRID_H */
