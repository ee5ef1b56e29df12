/*
 * ew_md.h -- event-driven molecular dynamics of inelastic rough hard
 * spheres in a periodic cubic box (the homogeneous state) or in a column
 * open to vacuum (the expansion wave).
 *
 * Units: the sphere diameter sigma = 1 and mass m = 1; temperatures are
 * the variance of one velocity component, T_tr = (1/3) <|v|^2> (the mean
 * velocity is zero by construction and conserved); time is in
 * sigma sqrt(m / T_unit) for whatever unit the caller gives T_tr0 in.  As
 * in the DSMC (ew_dsmc.h) the angular velocity w is stored as the surface
 * velocity W = (sigma/2) w, T_rot = (kappa/3) <|W|^2>, and a collision is
 * exactly ew_dsmc_collide (docs/closure.md: e, beta, kappa).
 *
 * Events (docs/md.md): one scheduled event per particle in a binary heap
 * keyed by time, either a collision with a partner (valid while the
 * partner's collision counter is unchanged) or the crossing of a face of
 * the particle's cell.  Each particle carries its own time (lazy update).
 * Inelastic collapse is prevented by the TC model (Luding & McNamara,
 * Granular Matter 1, 113 (1998)): a collision of a particle whose previous
 * collision was less than t_c ago is elastic and smooth.
 *
 * Nothing here has global state; a workspace belongs to one thread.
 */
#ifndef EW_MD_H
#define EW_MD_H

#include <stddef.h>
#include <stdint.h>

#include "expwave.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- defaults and limits (expwave.md exports them) ---------------------- */
#define EW_MD_PARTICLES 4000          /* default particles                   */
#define EW_MD_PARTICLES_MIN 100       /* fewer: the box is below 3 cells     */
#define EW_MD_PARTICLES_MAX 100000000 /* indices are 32-bit                  */
#define EW_MD_PHI_MIN 1e-6            /* smallest solid fraction: the box's
                                         side grows as phi^(-1/3) and the
                                         cell crossings per collision as
                                         phi^(-2/3) (about 3000 here), so a
                                         smaller phi would run without end */
#define EW_MD_PHI_MAX 0.5             /* largest solid fraction              */
#define EW_MD_RSA_MAX 0.3             /* random sequential addition up to
                                         this phi, a melted FCC lattice above */
#define EW_MD_EQUILIBRATE 10          /* elastic collisions per particle run
                                         before t = 0 (melting, pair
                                         structure)                          */
#define EW_MD_EQUILIBRATE_MAX 10000
#define EW_MD_TC_MAX 1e100            /* t_c in [0, this]                    */
#define EW_MD_SCALE_MIN 1e-100        /* T_tr0 in [min, max]                 */
#define EW_MD_SCALE_MAX 1e100
#define EW_MD_THETA_MAX 1e6           /* theta0 in [0, this]: a rotational
                                         energy 1e94 times the translational
                                         one, handed to translation by a rough
                                         collision, makes the gaps between
                                         events fall below the clock's
                                         rounding, and the run stands still  */
#define EW_MD_RSA_TRIES 1000          /* insertion attempts per particle     */

/* The column: side of the square cross-section in sigma (the default gives
   400 particles per unit of h, the DSMC's EW_DSMC_DENSITY), its range
   (3 cells of at least sigma; the upper end keeps the cell count of one
   layer within 32 bits), and particles per output bin (EW_DSMC_BIN). */
#define EW_MD_WIDTH 20.0
#define EW_MD_WIDTH_MIN 3.0
#define EW_MD_WIDTH_MAX 1000.0
#define EW_MD_BIN 25
#define EW_MD_BIN_MIN 2

/* The clustering index (docs/md.md): the side, in sigma, of the cells
   whose occupation it counts (the box cut into m^3 cubes, each slab of
   the column into m^2 columns of its cross-section, m = floor(side /
   cluster_cell) and at most the cell list's count per side), and its
   range. */
#define EW_MD_CLUSTER_CELL 4.0
#define EW_MD_CLUSTER_CELL_MIN 1.0
#define EW_MD_CLUSTER_CELL_MAX 1e6

/* Gravity and the vibrating floor (docs/md.md, "In gravity and on a
   plate"): g in the units of (7), toward +x (the floor), in [0, this]
   (a larger g makes every flight a few rounding steps of the clock); the
   plate's amplitude and frequency, units of (7), within those of the
   DSMC's plate (EW_DSMC_PLATE_MAX); its restitution in (0, 1], default
   1 (elastic in the plate's frame). */
#define EW_MD_GRAVITY_MAX 1e6
#define EW_MD_PLATE_MAX EW_DSMC_PLATE_MAX
#define EW_MD_WALL_RESTITUTION 1.0

typedef enum {
    EW_MD_BOX = 0,            /* periodic cube of side L                 */
    EW_MD_WALL = 1,           /* column, specular wall at x = column     */
    EW_MD_VACUUM = 2,         /* column, vacuum on both sides            */
    EW_MD_PLATE = 3,          /* column on a vibrating floor at
                                 x = column + A sin(omega t), gravity > 0 */
    EW_MD_GEOMETRY_COUNT
} ew_md_geometry;

typedef int (*ew_md_monitor_fn)(double t, size_t collisions, void *ctx);

typedef struct {
    double e, beta, kappa;   /* collision rule, as ew_dsmc_rule_init        */
    double phi;              /* solid fraction N (pi/6) / L^3, [PHI_MIN, PHI_MAX] */
    size_t particles;        /* N                                           */
    double T_tr0;            /* initial translational temperature           */
    double theta0;           /* initial T_rot / T_tr (rough spheres)        */
    double t_c;              /* TC model: 0 = off; in the caller's time (the
                                box: sigma sqrt(m/T_unit); a column: the
                                units of (7), as ew_md_advance's t1)        */
    size_t equilibrate;      /* elastic collisions per particle before t = 0 */
    uint64_t seed[4];        /* xoshiro256** state (not all zero)           */
    size_t max_collisions;   /* EW_EMAXITER beyond this after t = 0 (0: none) */
    ew_md_monitor_fn monitor; void *monitor_ctx;
    size_t monitor_work;     /* events between monitor calls                */
    /* the column (geometry EW_MD_WALL or EW_MD_VACUUM) */
    ew_md_geometry geometry;
    double width;            /* side W of the cross-section, sigma          */
    size_t bin_particles;    /* particles per output bin                    */
    double t_end;            /* last output time, units of (7): ew_md_bytes
                                counts the grid the front needs by then     */
    int brute;               /* 1: predict against every particle (tests)   */
    double cluster_cell;     /* cell side of the clustering index, sigma    */
    /* gravity toward +x, units of (7), [0, EW_MD_GRAVITY_MAX]: only on a
       floor (EW_MD_WALL, EW_MD_PLATE); 0 runs the code of before bit for
       bit.  The plate (EW_MD_PLATE, needs gravity > 0): amplitude in
       [0, EW_MD_PLATE_MAX], frequency in (0, EW_MD_PLATE_MAX], units of
       (7); wall_restitution in (0, 1] in the plate's frame (below 1 only
       with the TC model, t_c > 0).  Ignored by the other geometries. */
    double gravity;
    double plate_amplitude, plate_frequency, wall_restitution;
} ew_md_config;

/* Defaults: smooth elastic (e = 1, beta = -1, kappa = 0.4), phi = 0.1,
   EW_MD_PARTICLES, T_tr0 = 1, theta0 = 1, t_c = 0, EW_MD_EQUILIBRATE, seed
   1, no collision limit, a monitor call every 2^20 events; the box, and
   for a column EW_MD_WIDTH, EW_MD_BIN, t_end = 0, no brute force;
   EW_MD_CLUSTER_CELL; no gravity, no plate, EW_MD_WALL_RESTITUTION. */
void ew_md_config_init(ew_md_config *c);

/* EW_SUCCESS, EW_EINVAL (NULL, counts, geometry) or EW_EDOM (a real out of
   range; for a column also phi above EW_MD_RSA_MAX, a column shorter
   than sigma or t_end outside [0, 1e300]; gravity outside its range or
   not 0 without a floor, a plate without gravity or out of range,
   wall_restitution below 1 without the TC model). */
ew_status ew_md_config_check(const ew_md_config *c);

/* ---- the workspace --------------------------------------------------------- */
typedef struct ew_md_workspace ew_md_workspace;

/* Allocate for config c (copied); not yet initialised.  *status:
   EW_SUCCESS, EW_EINVAL/EW_EDOM or EW_ENOMEM; NULL unless EW_SUCCESS. */
ew_md_workspace *ew_md_alloc(const ew_md_config *c, ew_status *status);
void ew_md_free(ew_md_workspace *w);

/* Bytes ew_md_alloc allocates for c (counts clamped to the limits); for a
   column also the cells the grid grows to while the front, at eight
   thermal speeds sqrt(T_tr0), moves away until t_end. */
size_t ew_md_bytes(const ew_md_config *c);

/* The initial state: positions by random sequential addition (phi <=
   EW_MD_RSA_MAX) or on an FCC lattice, Maxwellian velocities at T_tr0 (mean
   removed, rescaled to exactly T_tr0) and surface velocities at T_rot =
   theta0 T_tr0 when beta > -1; then c.equilibrate elastic smooth
   collisions per particle, after which the clock and counters restart at
   zero.  EW_EINVAL (NULL), EW_EDOM (the lattice's neighbour distance is
   below sigma: phi too high for this N), EW_EFAILED (the addition jammed),
   EW_EINTR (the monitor stopped the equilibration). */
ew_status ew_md_init(ew_md_workspace *w);

/* Process every event up to t1 (>= the current time, finite) and stop the
   clock at t1.  EW_SUCCESS, EW_EINVAL (NULL, not initialised), EW_EDOM (t1
   not finite or below the time of the last frame or advance, however
   little; nothing changes),
   EW_EINTR (the monitor asked to stop; can be resumed), EW_EMAXITER (past
   max_collisions; final), EW_ENOMEM (the column's grid could not grow;
   final), EW_EFAILED (a plate contact search did not converge; final).
   For a column t1 is in the units of (7) (below). */
ew_status ew_md_advance(ew_md_workspace *w, double t1);

typedef struct {
    size_t index;            /* frames taken so far                          */
    double t;
    size_t collisions;       /* collisions since t = 0                       */
    size_t elastic;          /* of which made elastic by the TC model        */
    size_t events;           /* all events since t = 0 (collisions, cell
                                crossings, stale events)                     */
    double T_tr, T_rot;
    double energy;           /* sum (1/2)|v|^2 + (1/2) kappa |W|^2           */
    double c2, c4;           /* <|v|^2>, <|v|^4>                             */
    double a2;               /* (3/5) c4 / c2^2 - 1                          */
    double interval;         /* time since the previous frame                */
    double pressure;         /* time average over the interval: n <T_tr> +
                                (1/(3 V dt)) sum r_ij . dv_i (collisional
                                virial); NaN for an empty interval          */
    double Z;                /* pressure / (n <T_tr>)                        */
    double box;              /* L                                            */
    /* Colliding pairs over the interval (docs/md.md): with g = v_j - v_i
       and n the unit normal before the collision, and T the temperature
       T_tr at each collision, sums over the interval's n collisions:
         pair_normal     sum (g.n)^2 / sum 4 T
         pair_speed      (sum |g.n| / n) / sqrt(pi sum T / n)
         pair_tangential sum |g - (g.n) n|^2 / sum 4 T
         pair_cm         sum ((v_i + v_j).n)^2 / sum 2 T
       each 1 under molecular chaos in a Maxwellian gas; NaN without
       collisions. */
    size_t pair_collisions;
    double pair_normal, pair_speed, pair_tangential, pair_cm;
    /* Clustering index: s^2 / mean of the occupation of the m^3 cubes of
       side L/m (s^2 the sample variance over cubes): 1 in expectation for
       independent uniform positions (N fixed), below 1 for the excluded
       volume of an equilibrium fluid, above 1 once clusters form; NaN for
       m < 2. */
    double cluster;
    size_t cluster_cells;    /* m                                            */
} ew_md_frame;

/* The state now; resets the interval of the pressure average. */
ew_status ew_md_get_frame(ew_md_workspace *w, ew_md_frame *f);

/* The spheres now, in the box (EW_MD_BOX): for n = N, row-major n x 3
   arrays of the positions r, folded into [0, L)^3, the velocities v and
   the surface velocities W = (sigma/2) w, in the units of the run (sigma =
   1, velocities in sqrt(T_unit)).  The order is the core's numbering at
   this time: the spheres in the order of their cells at the last
   renumbering (md/order.c), not their initial labels; r, v and W of one
   row belong to one sphere.  Reads only.  EW_EINVAL (NULL, not
   initialised, a column, n not N). */
ew_status ew_md_get_state(const ew_md_workspace *w, size_t n, double *r, double *v,
                          double *W);

/* The smallest centre distance (units of sigma) over pairs in neighbouring
   cells at the current time (at least the cell side if there is none);
   the same over every pair, O(N^2), for tests. */
ew_status ew_md_min_distance(const ew_md_workspace *w, double *d);
ew_status ew_md_min_distance_all(const ew_md_workspace *w, double *d);

/* ---- the column -------------------------------------------------------- *
 * N spheres in a column periodic in y and z (square cross-section of side
 * W = width) fill 0 <= x <= X_c, X_c = N (pi/6) / (phi W^2), at solid
 * fraction phi: random sequential addition (phi <= EW_MD_RSA_MAX),
 * Maxwellian velocities and rotations as in the box.  Vacuum is at x < 0;
 * at x = X_c a specular wall reflects the centres (EW_MD_WALL: its surface
 * is sigma/2 beyond), or vacuum (EW_MD_VACUUM).  The equilibrating
 * collisions run between walls at x = 0 and X_c; then the mean velocity is
 * removed, the temperatures are restored exactly, and the clock starts
 * with vacuum at x < 0 (and beyond X_c for EW_MD_VACUUM).  The cell grid
 * grows by layers whenever a particle leaves it, so every particle is
 * always in the cell of its position and no pair is missed.
 *
 * Units of the column are those of (7) in ew_md_advance and the column
 * frame: lengths in 1/(n_0 sigma^2), so sigma = n_0 sigma^3 = 6 phi/pi,
 * velocities in the caller's unit of sqrt(T_tr0) (a_0 when T_tr0 =
 * 1/gamma), times in the length over that velocity, the mass coordinate h
 * in particles per sigma^2 of cross-section. */
typedef struct {
    size_t index;            /* frames taken so far                          */
    double t;                /* the output time                              */
    size_t nbins;
    const double *h, *dh;    /* bins of bin_particles particles sorted in x,
                                from the vacuum side, as ew_dsmc_frame: mass
                                coordinate of the centre, mass              */
    const double *X;         /* mean position                                */
    const double *rho;       /* (n_b - 1) w / length: unbiased density       */
    const double *u;         /* mean x velocity                              */
    const double *T_xx, *T_tr, *T_rot; /* unbiased variances, kappa <W_i^2>  */
    double kinetic;          /* (1/2) sum m_b (ubar^2 - s_x^2/n_b)           */
    double kinetic_naive;    /* (1/2) sum m_b ubar^2                         */
    double momentum;         /* -(sum w v_x - its value at t = 0)            */
    double kinetic_total;    /* sum w ((1/2)|v|^2 + (1/2) kappa |W|^2)       */
    double dissipated;       /* energy lost in collisions since t = 0        */
    double wall_impulse;     /* momentum the wall or plate gave (toward -x)  */
    double front;            /* position of the leftmost particle            */
    double potential;        /* sum w g (column - x): potential energy per
                                area relative to the floor (the plate's mean
                                position); 0 without gravity                 */
    double injected;         /* energy the plate has given since t = 0       */
    size_t kicks;            /* floor or plate contacts from which a sphere
                                could not leave within the clock's rounding
                                and was given the least speed that leaves
                                (docs/md.md; 0 in every run measured)        */
    size_t collisions, elastic, events;  /* since t = 0, as ew_md_frame     */
    double grid_low;         /* low x edge of the cell grid                  */
    /* Colliding pairs over the interval, normalised by the pairs' own
       temperature T_p = sum |g_t|^2 / (4 n) (g_t = g - (g.n) n, Galilean
       invariant): pair_normal = sum (g.n)^2 / (4 n T_p), pair_speed =
       (sum |g.n| / n) / sqrt(pi T_p); 1 under molecular chaos in a
       Maxwellian gas; NaN without collisions. */
    size_t pair_collisions;
    double pair_normal, pair_speed;
    /* Clustering index per bin (a slab of bin_particles particles): s^2 /
       mean of their occupation of the m x m columns of side W/m of the
       cross-section, 1 in expectation for independent uniform positions,
       NaN for m < 2; cluster_mean is its mean over the bins. */
    const double *cluster;
    double cluster_mean;
    size_t cluster_cells;    /* m                                            */
} ew_md_column_frame;

/* The column's state now; the arrays point into the workspace, valid
   until the next call.  EW_EINVAL (NULL, not initialised, the box). */
ew_status ew_md_get_column_frame(ew_md_workspace *w, ew_md_column_frame *f);

#ifdef __cplusplus
}
#endif

#endif /* EW_MD_H */
