/*
 * md_impl.h -- private parts of the molecular dynamics (not installed).
 *
 * Layers, as in the solver (csrc/solver/driver.c):
 *   workspace.c  configuration checks, allocation, the initial state;
 *   events.c     the heap, the cell list, the prediction of one particle's
 *                next event;
 *   advance.c    processing of events (collision, cell crossing, stale
 *                event), ew_md_advance, the frame and the overlap check;
 *   column.c     the column: its geometry, the growth of its grid, the
 *                wall events, its initial state and its frame;
 *   order.c      the particles renumbered in the order of their cells.
 *
 * Storage is by particle i in [0, N): p[i] holds the position r valid
 * at the particle's own time tp (lazy update: r(t) = r + v (t - tp), and
 * in gravity g toward +x x(t) = x + v_x s + g s^2/2, v_x(t) = v_x + g s),
 * the velocity v, its cell and the next particle of that cell's list;
 * tlast[i] is the time of its last collision (TC model), W[3i..3i+2] its
 * surface velocity, ncoll[i] its collision counter.  The event of
 * particle i is q[i] (its time t, its partner md_event_partner and the
 * count in its tag): a collision with partner >= 0, valid while
 * ncoll[partner] has the count, or (partner = -1 - face) the crossing of face 0..5 (-x, +x, -y, +y,
 * -z, +z) of its cell, or the hit of the wall at x = X_c (face
 * MD_WALL_HIGH) or, while equilibrating, x = 0 (MD_WALL_LOW).
 *
 * Cells: nx along x (the box: periodic; the column: from x = xlo, grown
 * at either end), ny along y and z (periodic), index (kz ny + ky) nx + kx.
 *
 * The earliest collision found (q[i].ctime, cpart or -1, its count) is
 * kept while a crossing comes first, so that a crossing searches only the
 * newly adjacent cells.  q[i] holds the time of i's event and its links
 * in the calendar queue (events.c): nb buckets of width 1 / qinv from
 * the origin q0, bucket[s] the head of slot s's list, bucket[nb] the
 * overflow beyond the year the slots span.
 */
#ifndef EW_MD_IMPL_H
#define EW_MD_IMPL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "md/ew_md.h"

#define MD_PI 3.14159265358979323846
#define MD_NONE UINT32_MAX
#define MD_CELLS_MAX 6.0          /* cells per particle at most           */
#define MD_QWIDTH 2.0             /* events per bucket the width aims at  */
#define MD_LINE 64                /* bytes of a cache line                */
#define MD_WALL_HIGH 6            /* event faces of the column's walls    */
#define MD_WALL_LOW 7
#define MD_PLATE_FACE 8           /* the event face of the vibrating floor */
#define MD_GROW_MIN 16            /* layers added to the grid at least    */
#define MD_BRICK 8                /* cells per side of the order's bricks */
#define MD_ORDER_EVENTS 16        /* events per particle between renumberings */

/* What a prediction reads of a neighbour, in one 64-byte line (the
   array is aligned to 64 bytes): the cell and the next particle of the
   cell's list travel with the position, so that walking a cell reads
   nothing else. */
typedef struct {
    double r[3], tp;              /* position at the particle's own time  */
    double v[3];                  /* velocity                             */
    uint32_t next, cell;          /* cell list                            */
} md_particle;

/* A particle's event, in one record of 32 bytes (half a line; the array
   is aligned to 64 bytes): its time, its bucket's list in the calendar
   queue (prev >= n: the head of bucket prev - n), the earliest collision
   found (cpart or -1, at ctime) and in tag the event's kind and the
   partner's count it is valid for.  tag >> MD_COUNT_BITS is 0 for the
   collision with cpart, else 1 + the face crossed (md_event_partner);
   the low MD_COUNT_BITS bits are ncoll[cpart] then, modulo
   2^MD_COUNT_BITS (a stale event would pass for valid only if cpart
   collided a multiple of 2^28 times while it was pending). */
typedef struct {
    double t, ctime;
    uint32_t next, prev;
    int32_t cpart;
    uint32_t tag;
} md_qnode;

#define MD_COUNT_BITS 28
#define MD_COUNT_MASK ((1u << MD_COUNT_BITS) - 1u)

/* The partner of event e (cpart), or -1 - face for a crossing or a wall. */
static inline int32_t
md_event_partner(const md_qnode *e)
{
    uint32_t f = e->tag >> MD_COUNT_BITS;
    return f != 0 ? -(int32_t)f : e->cpart;
}

/* Whether j has collided since the count c (a tag) was taken. */
static inline int
md_count_moved(uint64_t ncoll_j, uint32_t c)
{
    return ((uint32_t)ncoll_j & MD_COUNT_MASK) != (c & MD_COUNT_MASK);
}

/* A particle's x and index, sorted for the column's frame. */
typedef struct {
    double x;
    uint32_t id, pad;
} md_key;

struct ew_md_workspace {
    ew_md_config c;
    ew_dsmc_rule rule, elastic;   /* the configured rule; e = 1 smooth   */
    ew_dsmc_rng rng;
    uint32_t n, nc;               /* particles, cells per side (box)      */
    double L, cell;               /* box side (column: X_c), cell side    */
    uint32_t nx, ny;              /* cells along x, along y and z         */
    double cx, cy, xlo, Ly;       /* cell sides, grid's low x, period y z */
    int column, wall;             /* a column; its wall at x = L          */
    double tscale;                /* user time per internal time: 1 for
                                     the box, sigma in (7) for a column   */
    double tc;                    /* the TC model's t_c, internal time    */
    md_particle *p;
    void *pmem;                   /* the allocation p is aligned within   */
    double *W, *tlast;
    md_qnode *q;                  /* the queue's entries (aligned)        */
    void *qmem;                   /* the allocation q is aligned within   */
    uint32_t *bucket;             /* nb slots and the overflow            */
    uint32_t nb, top;             /* slots (a power of 2); the earliest   */
    int qdirty;                   /* relink every entry before the next top */
    uint64_t cur;                 /* the bucket being scanned (from q0)   */
    double q0, qinv, ovmin;       /* origin, 1/width; overflow's earliest */
    double qmark;                 /* time of the top when qpops was reset */
    size_t qpops, qrebuilds;      /* tops since qmark; width changes      */
    uint64_t *ncoll;
    uint32_t *head;
    size_t order_every;           /* events between renumberings (0: none) */
    size_t since_order, orders;   /* events since the last; renumberings  */
    size_t order_wait;            /* order_every, longer on a sparse grid */
    double t;                     /* the clock (internal time)            */
    double t_origin;              /* internal time of t = 0               */
    double t_user;                /* the caller's time of the clock       */
    int ready, final, equilibrating;
    size_t collisions, elastic_collisions, events, frames, since_monitor;
    /* pressure: since the last frame */
    double virial, K, Kint, t_last, t_frame;
    /* the column: bookkeeping since t = 0 and the frame's storage */
    double dissipated, wall_impulse, p0;
    /* gravity (internal units, 0 until the clock starts: the column
       equilibrates without it) and the plate (internal units, its phase
       counted from t_plate, the internal time of t = 0) */
    double grav, injected, t_plate;
    int plate;
    ew_dsmc_plate pl;
    size_t kicks;
    ew_status status;             /* a failed plate search (EW_EMAXITER)  */
    md_key *key;
    double *bins;                 /* MD_BIN_ARRAYS arrays of nbins        */
    size_t nbins;
    /* colliding pairs since the last frame (md_pair_take) */
    double pc_n, pc_gn, pc_gn2, pc_gt2, pc_cm2, pc_K;
    /* the clustering index: cells per side m and their counters */
    uint32_t cm;
    uint32_t *ccount;
};

#define MD_BIN_ARRAYS 9           /* h dh X rho u T_xx T_tr T_rot cluster */

/* events.c */
size_t md_queue_slots(size_t n);
void md_queue_reset(ew_md_workspace *w);
void md_queue_update(ew_md_workspace *w, uint32_t i, double t);
uint32_t md_queue_top(ew_md_workspace *w);
uint32_t md_queue_check(const ew_md_workspace *w);
uint32_t md_cell_of(const ew_md_workspace *w, const double x[3]);
void md_cell_insert(ew_md_workspace *w, uint32_t i, uint32_t cell);
void md_cell_remove(ew_md_workspace *w, uint32_t i);
void md_position(const ew_md_workspace *w, uint32_t i, double t, double x[3]);
void md_velocity(const ew_md_workspace *w, uint32_t i, double t, double v[3]);

/* An exclusive or of the bits of every particle's position (at the
   clock), velocity and surface velocity: the same for the same state
   whatever the particles' numbering (md/order.c), unlike the frame's sums.
   For the tests and the profile driver. */
static inline uint64_t
md_state_hash(const ew_md_workspace *w)
{
    uint64_t h = 0, b;
    uint32_t i;
    int d;
    for (i = 0; i < w->n; i++) {
        double x[3];
        md_position(w, i, w->t, x);
        for (d = 0; d < 3; d++) {
            memcpy(&b, &x[d], sizeof b);
            h ^= b * (uint64_t)(2 * d + 1);
            memcpy(&b, &w->p[i].v[d], sizeof b);
            h ^= b * (uint64_t)(2 * d + 7);
            memcpy(&b, &w->W[3 * i + d], sizeof b);
            h ^= b * (uint64_t)(2 * d + 13);
        }
    }
    return h;
}
void md_image(const ew_md_workspace *w, double d[3]);
int md_neighbours(const ew_md_workspace *w, uint32_t cell, uint32_t out[27]);
void md_cell_coords(const ew_md_workspace *w, uint32_t cell, uint32_t k[3]);
double md_pair_time(const double dr[3], const double dv[3]);
void md_predict(ew_md_workspace *w, uint32_t i, double t);
void md_predict_crossed(ew_md_workspace *w, uint32_t i, int face, double t,
                        const uint32_t k[3]);

/* workspace.c */
void md_huge(void *p, size_t bytes);

/* order.c */
void md_order(ew_md_workspace *w);

/* advance.c */
ew_status md_run(ew_md_workspace *w, double t1, size_t max_coll);
void md_sync(ew_md_workspace *w, uint32_t i, double t);
void md_pair_take(ew_md_workspace *w, double out[5]);
double md_cluster_index(const uint32_t *count, size_t cells, size_t n);
uint32_t md_cluster_side(const ew_md_config *c, double side, uint32_t cells);

/* column.c */
void md_column_geometry(const ew_md_config *c, double *L, uint32_t *nx, uint32_t *ny);
size_t md_column_extra_bytes(const ew_md_config *c);
ew_status md_column_alloc(ew_md_workspace *w);
ew_status md_column_start(ew_md_workspace *w);
ew_status md_plate_units(const ew_md_config *c, ew_dsmc_plate *p);
ew_status md_grow(ew_md_workspace *w, int high);
void md_wall(ew_md_workspace *w, uint32_t i, int face, double t);

#endif /* EW_MD_IMPL_H */
