/*
 * ew_dsmc.h -- Direct Simulation Monte Carlo of a dilute gas of inelastic
 * rough spheres (Bird's method, no-time-counter selection).
 *
 * Units are those of the solver, (7): the mass coordinate h counts particles
 * per sigma^2 of area from the vacuum side, positions x are in units of
 * m/(sigma^2 rho_0) (so h = x in the undisturbed gas), velocities in a_0
 * (initially T_tr = 1/gamma, the variance of one velocity component), time
 * in m/(sigma^2 rho_0 a_0).  The angular velocity w of a particle is stored
 * as the velocity W = (sigma/2) w of its surface, so that the rotational
 * energy per unit mass is (1/2) kappa |W|^2 and T_rot = kappa <W_i^2>.
 * In these units the hard-sphere collision frequency is pi rho <|v_12|>
 * and the mean free path in h is 1/(sqrt(2) pi) = 0.225.
 *
 * Nothing here has global state; a workspace belongs to one thread.
 */
#ifndef EW_DSMC_H
#define EW_DSMC_H

#include <stddef.h>
#include <stdint.h>

#include "expwave.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- random numbers: xoshiro256** (Blackman & Vigna 2018) -------------- */
typedef struct {
    uint64_t s[4];
} ew_dsmc_rng;

/* Seed from four 64-bit words (not all zero; EW_EDOM otherwise). */
ew_status ew_dsmc_rng_seed(ew_dsmc_rng *r, const uint64_t words[4]);
uint64_t ew_dsmc_rng_next(ew_dsmc_rng *r);
/* Uniform on [0, 1) with 53 random bits. */
double ew_dsmc_rng_uniform(ew_dsmc_rng *r);
/* Standard normal deviate (Marsaglia's polar method, no cached value). */
double ew_dsmc_rng_normal(ew_dsmc_rng *r);

/* ---- the collision rule of inelastic rough spheres ---------------------- */
/* After a collision the normal part of the contact-point relative velocity
   g is multiplied by -e and the tangential part by -beta.  Particle 1's
   velocity changes by J = -(eta_n g_n + eta_t g_t), particle 2's by -J, and
   both surface velocities W by (1/kappa) n x J, which conserves momentum
   and the angular momentum of each particle about the contact point. */
typedef struct {
    double e, beta, kappa;
    double eta_n;       /* (1 + e)/2                                     */
    double eta_t;       /* kappa (1 + beta) / (2 (1 + kappa))            */
    int smooth;         /* beta == -1: rotation is left untouched        */
} ew_dsmc_rule;

/* The accepted range of the initial temperatures and the column mass,
   [EW_DSMC_SCALE_MIN, EW_DSMC_SCALE_MAX] (theta0 from 0), and the smallest
   kappa: with them no speed, square or sum over 2^32 particles overflows
   (spins go like sqrt(T_rot / kappa)) and no bin mass underflows. */
#define EW_DSMC_SCALE_MIN 1e-100
#define EW_DSMC_SCALE_MAX 1e100
#define EW_DSMC_KAPPA_MIN 1e-10

/* EW_EDOM for e outside (0, 1], beta outside [-1, 1], kappa outside
   [EW_DSMC_KAPPA_MIN, 2/3] or NaN. */
ew_status ew_dsmc_rule_init(ew_dsmc_rule *rule, double e, double beta,
                            double kappa);

/* Apply the rule to one pair with unit normal n (pointing from particle 1
   to particle 2, (v1 - v2).n > 0 for an approaching pair).  v and W are
   3-vectors, updated in place.  Returns the energy lost per unit mass,
   sum over both particles of (1/2)|v|^2 + (1/2) kappa |W|^2 before minus
   after. */
double ew_dsmc_collide(const ew_dsmc_rule *rule, const double n[3],
                       double v1[3], double v2[3], double W1[3], double W2[3]);

/* ---- the expansion into vacuum ------------------------------------------ */
typedef enum {
    EW_DSMC_WALL = 0,   /* specular wall at the end of the column       */
    EW_DSMC_VACUUM = 1, /* a finite layer free on both sides            */
    EW_DSMC_BOX = 2     /* walls at x = 0 and x = mass: no vacuum; the
                           homogeneous cooling state in collision cells */
} ew_dsmc_bottom;

/* One output time.  Arrays have nbins entries (bins of bin_particles
   consecutive particles in x, from the vacuum side) and are valid only
   during the output callback. */
typedef struct {
    size_t index;           /* output number k                            */
    double t;               /* the output time                            */
    size_t nbins;
    const double *h;        /* mass coordinate of the bin centre          */
    const double *dh;       /* mass of the bin                            */
    const double *X;        /* mean position of its particles             */
    const double *rho;      /* (n_b - 1) w / length: unbiased density     */
    const double *u;        /* mean x velocity                            */
    const double *T_xx;     /* unbiased variance of v_x                   */
    const double *T_tr;     /* unbiased translational temperature         */
    const double *T_rot;    /* kappa <W_i^2>                              */
    double kinetic;         /* (1/2) sum m_b (ubar^2 - s_x^2/n_b), bias-free */
    double kinetic_naive;   /* (1/2) sum m_b ubar^2                       */
    double momentum;        /* -(sum w v_x - its initial value)           */
    double kinetic_total;   /* sum w ((1/2)|v|^2 + (1/2) kappa |W|^2)     */
    double dissipated;      /* energy lost in collisions so far           */
    double wall_impulse;    /* momentum the walls have given (toward -x)  */
    double front;           /* position of the leftmost particle          */
    size_t collisions;      /* collisions so far                          */
    size_t candidates;      /* candidate pairs so far                     */
    size_t steps;           /* time steps so far                          */
    size_t sort_moves;      /* element moves of the sort so far           */
    double seconds;         /* CPU time so far                            */
    double t_sort, t_cells, t_collide, t_move; /* CPU seconds by phase    */
} ew_dsmc_frame;

typedef int (*ew_dsmc_monitor_fn)(double t, size_t collisions, void *ctx);
typedef int (*ew_dsmc_output_fn)(const ew_dsmc_frame *frame, void *ctx);

typedef struct {
    double e, beta, kappa;  /* collision rule                             */
    double T_tr0;           /* initial translational temperature (a_0^2)  */
    double theta0;          /* initial T_rot / T_tr                       */
    size_t particles;       /* simulation particles                       */
    double mass;            /* column mass in units of h (> 0)            */
    ew_dsmc_bottom bottom;  /* what is at x = mass                        */
    size_t cell_particles;  /* Nc: particles per collision cell (>= 3)    */
    size_t bin_particles;   /* particles per output bin (>= 2)            */
    double dt_factor;       /* step = dt_factor / largest cell collision
                               frequency (0, 1]                          */
    uint64_t seed[4];
    size_t max_collisions;  /* stop with EW_EMAXITER beyond this (0: none) */
    int timers;             /* 1: time the phases (thread CPU clock)      */
    ew_dsmc_monitor_fn monitor;  void *monitor_ctx;
    size_t monitor_work;    /* collisions between monitor calls           */
    ew_dsmc_output_fn output;    void *output_ctx;
} ew_dsmc_config;

/* Defaults: smooth e = 1, T_tr0 = 3/5, theta0 = 0, 1000 particles over a
   column of mass 10, wall, Nc = 10, 50 per bin, dt_factor 0.2, seed 1. */
void ew_dsmc_config_init(ew_dsmc_config *c);

/* Run from t = 0 (uniform density, Maxwellian velocities at T_tr0 and
   T_rot = theta0 T_tr0) to the increasing output times t[0..nt-1] >= 0.
   EW_EDOM/EW_EINVAL for bad configuration, EW_ENOMEM, EW_EINTR if the
   monitor or the output asked to stop, EW_EMAXITER past max_collisions
   (checked after each step). */
ew_status ew_dsmc_run(const ew_dsmc_config *c, const double *t, size_t nt);

/* Bytes of memory a run allocates (particles, cell list, output bins). */
size_t ew_dsmc_bytes(size_t particles, size_t cell_particles, size_t bin_particles);

/* ---- the homogeneous cooling state --------------------------------------- */
typedef struct {
    size_t index;
    double t;
    double T_tr, T_rot;     /* (1/3) <|v - vbar|^2>, kappa <W_i^2>/...      */
    double a2;              /* (3/5) <c^4>/<c^2>^2 - 1, c = v - vbar        */
    double dissipated;      /* energy lost per particle so far              */
    double maxwell_loss;    /* int of the Maxwellian loss rate at the
                               current T_tr, T_rot, per particle            */
    size_t collisions;
} ew_dsmc_hcs_frame;

typedef int (*ew_dsmc_hcs_output_fn)(const ew_dsmc_hcs_frame *frame, void *ctx);

/* A periodic box at density 1 (the collision cell is the whole box).
   Output times increasing, t >= 0. */
ew_status ew_dsmc_homogeneous(double e, double beta, double kappa,
                              double T_tr0, double theta0, size_t particles,
                              double dt_factor, const uint64_t seed[4],
                              const double *t, size_t nt,
                              ew_dsmc_monitor_fn monitor, void *monitor_ctx,
                              ew_dsmc_hcs_output_fn output, void *output_ctx);

#ifdef __cplusplus
}
#endif

#endif /* EW_DSMC_H */
