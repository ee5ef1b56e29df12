/*
 * dsmc_impl.h -- private parts of the DSMC subsystem (not installed).
 *
 * The random number generator and the collision of one pair are inlined
 * into the hot loops; rng.c and collide.c hold their public versions.
 *
 * Layers, as in the solver (csrc/solver/driver.c):
 *   workspace.c    configuration checks, allocation, the initial state,
 *                  the step size ("control"), ew_dsmc_advance ("evolve")
 *                  and ew_dsmc_run / ew_dsmc_homogeneous ("driver");
 *   dsmc.c         the step and the frame of the expansion;
 *   homogeneous.c  the step and the frame of the homogeneous box;
 *   collide.c      the collision rule and the pair selection both use;
 *   sort.c, rng.c  the ordering by position and the random numbers;
 *   plate.c        the flights on the vibrating floor (bottom "plate").
 */
#ifndef EW_DSMC_IMPL_H
#define EW_DSMC_IMPL_H

#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L   /* clock_gettime */
#endif

#include <math.h>
#include <stdint.h>
#include <time.h>

#include "dsmc/ew_dsmc.h"

#define DSMC_PI 3.14159265358979323846

static inline uint64_t
dsmc_rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

/* xoshiro256** 1.0 */
static inline uint64_t
dsmc_next(ew_dsmc_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = dsmc_rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = dsmc_rotl(s[3], 45);
    return result;
}

static inline double
dsmc_uniform(ew_dsmc_rng *r)
{
    return (double)(dsmc_next(r) >> 11) * 0x1.0p-53;
}

/* Integer uniform on [0, n), n < 2^32, by Lemire's multiply-shift with
   rejection (no modulo bias): the low word of m is rejected below
   thr = 2^32 mod n < n, so the division that gives thr is needed only
   when the low word is below n (a fraction n/2^32 of the draws). */
static inline uint64_t
dsmc_below(ew_dsmc_rng *r, uint64_t n)
{
    for (;;) {
        uint64_t m = (dsmc_next(r) >> 32) * n;
        uint32_t lo = (uint32_t)m;
        if (lo >= (uint32_t)n || lo >= (uint32_t)(-(uint32_t)n) % (uint32_t)n)
            return m >> 32;
    }
}

/* ---- Philox4x64-10 (ew_dsmc.h) ---- */
#define DSMC_PHILOX_M0 0xD2E7470EE14C6C93u
#define DSMC_PHILOX_M1 0xCA5A826395121157u
#define DSMC_PHILOX_W0 0x9E3779B97F4A7C15u
#define DSMC_PHILOX_W1 0xBB67AE8584CAA73Bu

/* The high and low words of a b. */
static inline uint64_t
dsmc_mulhilo(uint64_t a, uint64_t b, uint64_t *hi)
{
#ifdef __SIZEOF_INT128__
    __extension__ unsigned __int128 p = (unsigned __int128)a * b;
    *hi = (uint64_t)(p >> 64);
    return (uint64_t)p;
#else
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    return a * b;
#endif
}

/* The round keys of key: (k0, k1) bumped by (W0, W1) before each round
   but the first, rk[2 r] and rk[2 r + 1] those of round r. */
#define DSMC_PHILOX_ROUND_KEYS 20
static inline void
dsmc_philox_keys(const uint64_t key[2], uint64_t rk[DSMC_PHILOX_ROUND_KEYS])
{
    int r;
    rk[0] = key[0];
    rk[1] = key[1];
    for (r = 1; r < 10; r++) {
        rk[2 * r] = rk[2 * r - 2] + DSMC_PHILOX_W0;
        rk[2 * r + 1] = rk[2 * r - 1] + DSMC_PHILOX_W1;
    }
}

/* One round: (c0, c1, c2, c3) -> (hi(M1 c2) ^ c1 ^ k0, lo(M1 c2),
   hi(M0 c0) ^ c3 ^ k1, lo(M0 c0)). */
#define DSMC_PHILOX_ROUND(k0, k1)                                       \
    do {                                                                \
        uint64_t h0_, h1_, l0_, l1_;                                    \
        l0_ = dsmc_mulhilo(DSMC_PHILOX_M0, c0, &h0_);                   \
        l1_ = dsmc_mulhilo(DSMC_PHILOX_M1, c2, &h1_);                   \
        c0 = h1_ ^ c1 ^ (k0);                                           \
        c1 = l1_;                                                       \
        c2 = h0_ ^ c3 ^ (k1);                                           \
        c3 = l0_;                                                       \
    } while (0)

/* Ten rounds under the round keys rk, unrolled. */
static inline void
dsmc_philox_rk(const uint64_t ctr[4], const uint64_t rk[DSMC_PHILOX_ROUND_KEYS],
               uint64_t out[4])
{
    uint64_t c0 = ctr[0], c1 = ctr[1], c2 = ctr[2], c3 = ctr[3];
    DSMC_PHILOX_ROUND(rk[0], rk[1]);
    DSMC_PHILOX_ROUND(rk[2], rk[3]);
    DSMC_PHILOX_ROUND(rk[4], rk[5]);
    DSMC_PHILOX_ROUND(rk[6], rk[7]);
    DSMC_PHILOX_ROUND(rk[8], rk[9]);
    DSMC_PHILOX_ROUND(rk[10], rk[11]);
    DSMC_PHILOX_ROUND(rk[12], rk[13]);
    DSMC_PHILOX_ROUND(rk[14], rk[15]);
    DSMC_PHILOX_ROUND(rk[16], rk[17]);
    DSMC_PHILOX_ROUND(rk[18], rk[19]);
    out[0] = c0; out[1] = c1; out[2] = c2; out[3] = c3;
}

/* Philox4x64-10 of ctr under key (Salmon et al., SC11). */
static inline void
dsmc_philox(const uint64_t ctr[4], const uint64_t key[2], uint64_t out[4])
{
    uint64_t rk[DSMC_PHILOX_ROUND_KEYS];
    dsmc_philox_keys(key, rk);
    dsmc_philox_rk(ctr, rk, out);
}

/* The random numbers of one cell in one step: the blocks of counter
   (j, cell, step, tag) for j = 0, 1, ... under the run's key (its round
   keys rk, computed once a run), four words a block, used in order. */
typedef struct {
    const uint64_t *rk;
    uint64_t ctr[4], out[4];
    unsigned used;
} dsmc_stream;

static inline void
dsmc_stream_init(dsmc_stream *st, const uint64_t *rk, uint64_t tag,
                 uint64_t step, uint64_t cell)
{
    st->rk = rk;
    st->ctr[0] = 0;
    st->ctr[1] = cell;
    st->ctr[2] = step;
    st->ctr[3] = tag;
    st->used = 4;
}

static inline uint64_t
dsmc_st_next(dsmc_stream *st)
{
    if (st->used == 4) {
        dsmc_philox_rk(st->ctr, st->rk, st->out);
        st->ctr[0]++;
        st->used = 0;
    }
    return st->out[st->used++];
}

static inline double
dsmc_st_uniform(dsmc_stream *st)
{
    return (double)(dsmc_st_next(st) >> 11) * 0x1.0p-53;
}

/* dsmc_below's multiply-shift with rejection, on the stream */
static inline uint64_t
dsmc_st_below(dsmc_stream *st, uint64_t n)
{
    for (;;) {
        uint64_t m = (dsmc_st_next(st) >> 32) * n;
        uint32_t lo = (uint32_t)m;
        if (lo >= (uint32_t)n || lo >= (uint32_t)(-(uint32_t)n) % (uint32_t)n)
            return m >> 32;
    }
}

static inline double
dsmc_normal(ew_dsmc_rng *r)
{
    double a, b, s;
    do {
        a = 2.0 * dsmc_uniform(r) - 1.0;
        b = 2.0 * dsmc_uniform(r) - 1.0;
        s = a * a + b * b;
    } while (s >= 1.0 || s == 0.0);
    return a * sqrt(-2.0 * log(s) / s);
}

/* A unit vector n with density proportional to (g.n) on the hemisphere
   g.n > 0, for the unit vector g: the direction of g + r, r uniform on
   the unit sphere (the hard-sphere distribution of impact normals). */
static inline void
dsmc_impact_normal(dsmc_stream *r, const double g[3], double n[3])
{
    double a, b, s, q, len;
    do {
        do {
            a = 2.0 * dsmc_st_uniform(r) - 1.0;
            b = 2.0 * dsmc_st_uniform(r) - 1.0;
            s = a * a + b * b;
        } while (s >= 1.0);
        q = 2.0 * sqrt(1.0 - s);
        n[0] = g[0] + a * q;
        n[1] = g[1] + b * q;
        n[2] = g[2] + 1.0 - 2.0 * s;
        len = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    } while (len < 1e-20);
    len = 1.0 / sqrt(len);
    n[0] *= len;
    n[1] *= len;
    n[2] *= len;
}

/* The collision rule on pair (i, j) of structure-of-arrays storage, with
   normal n from i to j.  Returns the energy lost per unit mass. */
static inline double
dsmc_collide_soa(const ew_dsmc_rule *rule, const double n[3],
                 double *vx, double *vy, double *vz,
                 double *wx, double *wy, double *wz, size_t i, size_t j)
{
    double g[3], gn, J[3], dW[3], e0, e1;
    double k = rule->kappa;

    g[0] = vx[i] - vx[j];
    g[1] = vy[i] - vy[j];
    g[2] = vz[i] - vz[j];
    e0 = 0.5 * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]
                + vx[j] * vx[j] + vy[j] * vy[j] + vz[j] * vz[j]);
    if (!rule->smooth) {
        /* contact-point velocity: + (W_i + W_j) x n */
        double sx = wx[i] + wx[j], sy = wy[i] + wy[j], sz = wz[i] + wz[j];
        g[0] += sy * n[2] - sz * n[1];
        g[1] += sz * n[0] - sx * n[2];
        g[2] += sx * n[1] - sy * n[0];
        e0 += 0.5 * k * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]
                         + wx[j] * wx[j] + wy[j] * wy[j] + wz[j] * wz[j]);
    }
    gn = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
    /* J = -(eta_n g_n + eta_t g_t), g_t = g - g_n */
    {
        double cn = rule->eta_n - rule->eta_t;
        J[0] = -(cn * gn * n[0] + rule->eta_t * g[0]);
        J[1] = -(cn * gn * n[1] + rule->eta_t * g[1]);
        J[2] = -(cn * gn * n[2] + rule->eta_t * g[2]);
    }
    vx[i] += J[0]; vy[i] += J[1]; vz[i] += J[2];
    vx[j] -= J[0]; vy[j] -= J[1]; vz[j] -= J[2];
    e1 = 0.5 * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]
                + vx[j] * vx[j] + vy[j] * vy[j] + vz[j] * vz[j]);
    if (!rule->smooth) {
        double ik = 1.0 / k;
        dW[0] = ik * (n[1] * J[2] - n[2] * J[1]);
        dW[1] = ik * (n[2] * J[0] - n[0] * J[2]);
        dW[2] = ik * (n[0] * J[1] - n[1] * J[0]);
        wx[i] += dW[0]; wy[i] += dW[1]; wz[i] += dW[2];
        wx[j] += dW[0]; wy[j] += dW[1]; wz[j] += dW[2];
        e1 += 0.5 * k * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]
                         + wx[j] * wx[j] + wy[j] * wy[j] + wz[j] * wz[j]);
    }
    return e0 - e1;
}

static inline double
dsmc_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Sort the positions x[0, n) (n < 2^32): the words of perm and buf (n
   each) are overwritten, and the one returned (perm or buf) holds in word
   i, in its low 32 bits, the index of the particle of rank i: the stable
   order by x (ties keep their index order), the order an insertion sort
   gives.  O(n): a radix sort of 22-bit fixed-point keys, high digit first,
   then the ties of the keys by x (sort.c). */
uint64_t *ew_dsmc_sort_(const double *x, size_t n, uint64_t *perm, uint64_t *buf);
/* The same sort of w->x through w->perm and w->spare on the replica's
   threads (the same order for any number). */
uint64_t *ew_dsmc_sort_parallel_(ew_dsmc_workspace *w);
typedef struct dsmc_sort dsmc_sort;
/* the sort's counts: parts x 4096 high digits (sort.c) */
#define DSMC_SORT_HIST 4096u

/* A collision cell of one step: the layout sets i0 and k, the cell pass
   (any thread) its length (0: no collisions, not measured), the sum of
   squared velocity deviations and the energy its collisions lost per unit
   mass; the sums over cells are then made in cell order. */
typedef struct {
    uint32_t i0, k;                /* first particle, size                */
    double len, ss, lost;
} dsmc_cell;

/* What one part of a parallel pass counts (a cache line each). */
typedef struct {
    size_t coll, cand, moved;
    double lo, hi;                 /* the sort's range of its positions   */
    size_t b0;                     /* its first bucket or run of the sort */
    ew_status status;              /* its flights on the plate            */
    double pad[1];
} dsmc_part;

/* Particles per block of the free flight: the wall impulse is summed per
   block and the blocks in order, whatever the threads. */
#define DSMC_CHUNK 4096

typedef struct dsmc_pool dsmc_pool;
typedef void (*dsmc_task_fn)(ew_dsmc_workspace *w, size_t part, size_t parts);

/* threads.c: parts - 1 workers (fewer if the system refuses threads; their
   parts then run on the caller); NULL if out of memory.  parallel_ runs
   fn(w, p, parts) for every part p (fn(w, 0, 1) without a pool) and
   returns when all are done; pool_cpu_ is the CPU time of the workers. */
dsmc_pool *ew_dsmc_pool_new_(ew_dsmc_workspace *w, size_t parts);
void ew_dsmc_parallel_(ew_dsmc_workspace *w, dsmc_task_fn fn);
double ew_dsmc_pool_cpu_(dsmc_pool *p);
void ew_dsmc_pool_free_(dsmc_pool *p);

/* The first unit of part p of n units split into parts. */
static inline size_t
dsmc_split(size_t n, size_t p, size_t parts)
{
    return (size_t)((uint64_t)n * p / parts);
}

typedef struct {
    double T_tr, T_rot, a2, gmax;
} dsmc_moments;

struct ew_dsmc_workspace {
    ew_dsmc_config c;              /* a copy of the configuration         */
    int homogeneous;               /* the periodic box (no positions)     */
    ew_dsmc_rule rule;
    ew_dsmc_rng rng;               /* the initial state                   */
    uint64_t key[2], tag;          /* the steps' Philox streams           */
    uint64_t rk[DSMC_PHILOX_ROUND_KEYS];   /* the round keys of key       */
    size_t parts;                  /* threads of the replica              */
    dsmc_pool *pool;               /* NULL for one                        */
    dsmc_part *part;               /* parts of them                       */
    double *chunk;                 /* 2 per DSMC_CHUNK block: the wall
                                      impulses of the move's two flights
                                      (the plate's impulse and energy)    */
    double task_dt, task_t0;       /* the arguments of a parallel pass    */
    double task_dt0;               /* the move's deferred flight (0: none) */
    double pending;                /* the last step's second half-move,
                                      not made yet (0: none)              */
    const double *task_src;
    double *task_old[3];           /* the velocities before the sort, while
                                      the cell pass gathers them (dsmc.c) */
    int w_zero;                    /* smooth: wx, wy, wz are zero outside
                                      a step, and wx, wy may serve in it  */
    int w_dirty;                   /* wx, wy hold a step's old velocities */
    double *task_dst;
    size_t task_ncell;
    dsmc_sort *sort;               /* the sort in progress (sort.c)       */
    uint32_t *hist;                /* its counts, DSMC_SORT_HIST a part   */
    size_t n, nbins;
    double w, L;                   /* particle mass, column mass          */
    int wall, box;
    double *mem;                   /* the block of the arrays of n words  */
    double *x;                     /* positions, sorted after each step   */
    double *vx, *vy, *vz, *wx, *wy, *wz;   /* velocities, in the same order */
    uint64_t *perm, *spare;        /* the sort's two buffers; the gathers
                                      rotate spare through the arrays     */
    double *bins;                  /* 9 arrays of nbins                   */
    dsmc_cell *cells;              /* the cells of the step               */
    double t, dissipated, wall_impulse, p0;
    size_t collisions, candidates, steps, last_monitor, moves, frames;
    double nu_max;                 /* largest cell collision frequency    */
    double cpu0, t_sort, t_cells, t_collide, t_move, t_gather;
    /* the homogeneous box */
    dsmc_moments m;                /* at the current time                 */
    double lost, maxwell;          /* per unit mass, summed over the run  */
    double AmB, CmB;               /* closure: A - B and C - B            */
    double g0, sigma;              /* Enskog: g_0(phi), contact distance  */
    double kin_imp, vir_imp;       /* int n T_tr dt, int P_c dt           */
    ew_status failed;              /* a final failure of advance          */
    /* the vibrating floor (plate.c) */
    int plate;                     /* the moves go through plate.c        */
    size_t plate_mark;             /* steps + 1 after a step's first move */
    double injected;               /* energy the plate has given          */
    ew_status plate_status;        /* a failure of a plate move           */
    /* the Enskog expansion (enskog.c; sigma > 0) */
    struct dsmc_enskog_cell *ens;  /* the cells' densities and majorants  */
    double virial;                 /* the frame's virial so far           */
    double enskog_nu;              /* largest Enskog collision frequency  */
    double *enskog_tmp;            /* 3 x cells of scratch, in ens's block */
    size_t enskog_over;            /* candidates whose acceptance
                                      probability exceeded 1             */
};

/* The initialisation calls the monitor every DSMC_POLL_MASK + 1 particles
   (t = 0, no collisions), so that a large run can be stopped before its
   first step; ew_dsmc_poll_ is nonzero if the monitor asks to stop. */
#define DSMC_POLL_MASK 0xffffu
int ew_dsmc_poll_(const ew_dsmc_workspace *w);

/* Stochastic rounding of a candidate number M >= 0 (one uniform). */
static inline size_t
dsmc_round_impl(dsmc_stream *r, double M)
{
    size_t mc = (size_t)M;
    if (dsmc_st_uniform(r) < M - (double)mc)
        mc++;
    return mc;
}

/* The stream of cell `cell` in step `step` of the run (dsmc_stream_init
   with the workspace's key and tag); cell DSMC_STEP_CELL is the step's own
   (the first cell's size), step DSMC_INIT_STEP the initial cell pass. */
#define DSMC_STEP_CELL UINT64_MAX
#define DSMC_INIT_STEP UINT64_MAX
static inline void
dsmc_cell_stream(const ew_dsmc_workspace *w, dsmc_stream *st, uint64_t step, uint64_t cell)
{
    dsmc_stream_init(st, w->rk, w->tag, step, cell);
}

/* No-time-counter selection: mc candidate pairs among the k particles
   i0 .. i0 + k - 1, each accepted with probability |g|/gmax, collided with
   a hard-sphere impact normal, every number from the cell's stream st.
   The energy lost per unit mass is added to *lost collision by collision;
   returns the collisions. */
size_t ew_dsmc_pairs_(ew_dsmc_workspace *w, dsmc_stream *st, size_t i0,
                      size_t k, size_t mc, double gmax, double *lost);

/* One particle's free flight of dt under gravity g > 0 (toward +x): x and
   v (its x velocity) follow the parabola x + v t + g t^2/2, v + g t,
   reflected specularly at x = L when wall is nonzero (the first crossing
   from the root of the quadratic, then hops of 2 v_L / g at the impact
   speed v_L).  Returns the momentum per unit mass the wall gave it
   (toward -x). */
double ew_dsmc_fall_(double *x, double *v, double g, double dt, double L, int wall);

/* Every particle's flight of dt on the vibrating floor (plate.c), on the
   replica's threads; a failure of a flight is kept in plate_status, which
   ends the advance. */
void ew_dsmc_plate_move_(ew_dsmc_workspace *s, double dt);
/* The plate's position L + A sin(omega t) at time t (plate.c). */
double ew_dsmc_plate_x_(const ew_dsmc_workspace *s, double t);

/* The expansion: initial positions, then (after the velocities) the
   initial momentum and cell pass; one step of dt; the particles sorted by
   position, every array in that order (returns the ranks they moved by,
   sum |rank - old index|); the frame (of sorted particles, the deferred
   half-move made). */
ew_status ew_dsmc_positions_(ew_dsmc_workspace *w);
size_t ew_dsmc_order_(ew_dsmc_workspace *w);
void ew_dsmc_expansion_init_(ew_dsmc_workspace *w);
void ew_dsmc_expansion_step_(ew_dsmc_workspace *w, double dt);
/* The step's second half-move, deferred to the next step's first
   (dsmc.c), made now: before the particles are sorted for a frame or read
   in any other way. */
void ew_dsmc_expansion_flush_(ew_dsmc_workspace *w);  /* and wx, wy zero */
void ew_dsmc_expansion_frame_(ew_dsmc_workspace *w, ew_dsmc_frame *f);
size_t ew_dsmc_nbins_(size_t n, size_t bin_particles);

/* The edges of the group [i0, i1) of sorted particles (dsmc.c): halfway
   to the neighbours, the wall, or half a spacing beyond the outermost
   particle on a vacuum side. */
void ew_dsmc_edges_(const ew_dsmc_workspace *s, size_t i0, size_t i1, double *lo,
                    double *hi);

/* The Enskog expansion (enskog.c): the per-cell record, and the cell pass
   of a step dt (0: the measure alone) over the task_ncell cells of the
   layout, on the calling thread, with the same outputs as the dilute pass
   (each cell's len, ss, lost; part[0]'s counts) and s->enskog_nu, the
   step's measure of the largest collision frequency. */
typedef struct dsmc_enskog_cell dsmc_enskog_cell;
void ew_dsmc_enskog_cells_(ew_dsmc_workspace *s, double dt);
size_t ew_dsmc_enskog_bytes_(size_t ncell);

/* The homogeneous box: closure numbers and moments, one step, the frame. */
ew_status ew_dsmc_hcs_init_(ew_dsmc_workspace *w);
void ew_dsmc_hcs_step_(ew_dsmc_workspace *w, double dt);
void ew_dsmc_hcs_frame_(const ew_dsmc_workspace *w, ew_dsmc_hcs_frame *f);

#endif /* EW_DSMC_IMPL_H */
