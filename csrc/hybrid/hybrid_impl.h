/*
 * hybrid_impl.h -- internals of the particle-continuum hybrid (hybrid.c,
 * particles.c).
 */
#ifndef EW_HYBRID_IMPL_H
#define EW_HYBRID_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "dsmc/ew_dsmc.h"
#include "hybrid/ew_hybrid.h"

/* One simulation particle: position, velocity, surface velocity W. */
typedef struct {
    double x, v[3], W[3];
} ew_hy_particle;

/* A stream of Philox numbers at one counter (step, cell, purpose). */
typedef struct {
    uint64_t ctr[4], key[2], out[4];
    int used;
} ew_hy_stream;

/* The piston of a coupling step: position X0 at s = 0, velocity u, and the
   half-range Maxwellian it emits (T_tr, and W with T_rot). */
typedef struct {
    double X0, u, T, T_rot;
} ew_hy_piston;

/* What the particles did over one coupling step. */
typedef struct {
    double dp;           /* sum w dv_x at the piston (particles' gain)      */
    double dE;           /* sum w d((1/2)|v|^2 + (1/2) kappa |W|^2) there    */
    double dE_rot;       /* its rotational part, sum w d((1/2) kappa |W|^2)  */
    double lost;         /* energy lost in collisions                       */
    size_t collisions, steps, emitted;
} ew_hy_ledger;

typedef struct {
    ew_hy_particle *p, *tmp; /* n particles sorted by x; scratch            */
    size_t n;
    double w;                /* mass of one particle                         */
    ew_dsmc_rule rule;
    double kappa;
    int smooth;
    size_t cell_particles;
    double dt_factor;
    uint64_t key[2];
    uint64_t step;           /* particle steps so far (the streams' counter) */
    double nu_max;           /* largest collision frequency of the last sort */
    double *bh, *bdh, *bX, *brho, *bu, *bTt, *bTr; /* bins (nbins each)      */
    size_t bin_particles, nbins;
} ew_hy_particles;

/* particles.c */
void ew_hy_stream_init(ew_hy_stream *s, const uint64_t key[2], uint64_t step,
                       uint64_t cell, uint64_t purpose);
double ew_hy_uniform(ew_hy_stream *s);
double ew_hy_normal(ew_hy_stream *s);
uint64_t ew_hy_below(ew_hy_stream *s, uint64_t n);
ew_status ew_hy_particles_init(ew_hy_particles *q, size_t n, double h_I,
                               double T_tr, double T_rot,
                               const uint64_t seed[4]);
void ew_hy_particles_free(ew_hy_particles *q);
/* Advance the particles over [0, dt] against the piston (H3); *lg is
   added to. */
void ew_hy_particles_step(ew_hy_particles *q, const ew_hy_piston *pi,
                          double dt, ew_hy_ledger *lg);
/* Sort by x (insertion: the order changes little per step) and measure the
   collision frequency; collide the cells over dt (> 0). */
void ew_hy_particles_sort(ew_hy_particles *q);
void ew_hy_particles_collide(ew_hy_particles *q, double dt, ew_hy_ledger *lg);
/* The bins of the frame; bulk KE (bias-free) into *K. */
void ew_hy_particles_bins(ew_hy_particles *q, double *K);
/* sum w v_x, sum w ((1/2)|v|^2 + (1/2) kappa |W|^2). */
void ew_hy_particles_totals(const ew_hy_particles *q, double *P, double *E);

#endif /* EW_HYBRID_IMPL_H */
