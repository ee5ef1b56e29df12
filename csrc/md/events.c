/*
 * events.c -- the event queue, the cell list and the prediction of a
 * particle's next event.
 *
 * The queue is a calendar queue of the N particles keyed by the time of
 * each one's single scheduled event (below): an update after a
 * particle's new prediction costs O(1), with a bucket width that follows
 * the event rate, which changes by orders of magnitude as the gas cools.
 */
#include "md/md_impl.h"

/* ---- the calendar queue ----------------------------------------------------
   One entry per particle (its single scheduled event), in the manner of
   Brown's calendar queue (Commun. ACM 31, 1988) as Paul (J. Comput. Phys.
   221, 2007) uses it for event-driven MD: the event at time t belongs to
   bucket b = floor((t - q0) qinv), counted from the origin q0, and sits
   in slot b mod nb while b is within the year [cur, cur + nb) from the
   bucket being scanned, else in the overflow list (bucket[nb]), of which
   ovmin bounds floor-less (t - q0) qinv from below.  An event earlier
   than bucket cur (the caller's clock may stand before the earliest
   event) joins bucket cur: the bucket's earliest is still the earliest
   of all, every later bucket holding only later times.  Insertion and
   removal are O(1); the earliest event is the earliest of the first
   non-empty bucket, about MD_QWIDTH entries.  The width follows the
   event rate (the gas cools, the column thins): every n / 8 tops (or 16,
   when a bucket holds over 32 MD_QWIDTH entries) it is set to MD_QWIDTH
   over the measured rate if it is off by more than a factor 2, and every
   entry relinked (O(N), at most once per n / 8 events while the rate
   holds). */
size_t
md_queue_slots(size_t n)
{
    size_t nb = 1;
    while (nb < n)
        nb *= 2;
    return nb;
}

static inline void
unlink_impl(ew_md_workspace *w, uint32_t i)
{
    uint32_t nx = w->q[i].next, pv = w->q[i].prev;
    if (pv >= w->n)
        w->bucket[pv - w->n] = nx;
    else
        w->q[pv].next = nx;
    if (nx != MD_NONE)
        w->q[nx].prev = pv;
}

static inline void
link_impl(ew_md_workspace *w, uint32_t i)
{
    double d = (w->q[i].t - w->q0) * w->qinv;
    uint32_t s, h;
    /* signed conversions (one instruction each; cur stays far below
       2^63): the same values as the unsigned ones */
    if (d < (double)(int64_t)(w->cur + w->nb))
        s = d < (double)(int64_t)w->cur ? (uint32_t)(w->cur & (w->nb - 1))
                                        : (uint32_t)((int64_t)d & (w->nb - 1));
    else {                                  /* beyond the year, or NaN */
        s = w->nb;
        if (d < w->ovmin)
            w->ovmin = d;
    }
    h = w->bucket[s];
    w->q[i].next = h;
    w->q[i].prev = w->n + s;
    if (h != MD_NONE)
        w->q[h].prev = i;
    w->bucket[s] = i;
}

/* Every entry relinked from the origin of the earliest finite time. */
static void
rebuild_impl(ew_md_workspace *w)
{
    uint32_t i;
    double tmin = INFINITY;
    for (i = 0; i < w->n; i++)
        if (w->q[i].t < tmin)
            tmin = w->q[i].t;
    w->q0 = isfinite(tmin) ? tmin : w->t;
    w->cur = 0;
    w->ovmin = INFINITY;
    for (i = 0; i <= w->nb; i++)
        w->bucket[i] = MD_NONE;
    for (i = 0; i < w->n; i++)
        link_impl(w, i);
    w->qdirty = 0;
    w->top = MD_NONE;
    w->qrebuilds++;
}

/* The first width: MD_QWIDTH times the mean time from the earliest event
   to the others over n (the mean horizon is about n over the rate). */
static void
first_width_impl(ew_md_workspace *w)
{
    double tmin = INFINITY, s = 0.0;
    uint32_t i, m = 0;
    for (i = 0; i < w->n; i++)
        if (w->q[i].t < tmin)
            tmin = w->q[i].t;
    for (i = 0; i < w->n; i++)
        if (isfinite(w->q[i].t)) {
            s += w->q[i].t - tmin;
            m++;
        }
    w->qinv = (double)m * (double)w->n / (MD_QWIDTH * s);
    if (!(w->qinv > 0.0 && isfinite(w->qinv)))
        w->qinv = 1.0;
    w->qmark = tmin;
    w->qpops = 0;
}

/* The width against the rate of the last tops (t: the latest), and
   everything relinked if it is off by more than a factor 2. */
static void
adapt_impl(ew_md_workspace *w, double t)
{
    double span = t - w->qmark, want;
    if (span > 0.0 && isfinite(span)) {
        want = (double)w->qpops / (MD_QWIDTH * span);
        if (isfinite(want) && (want > 2.0 * w->qinv || want < 0.5 * w->qinv)) {
            w->qinv = want;
            rebuild_impl(w);
        }
    }
    w->qmark = t;
    w->qpops = 0;
}

/* Move the overflow's entries within the year from bucket cur into
   their slots; ovmin becomes the least of those left. */
static void
migrate_impl(ew_md_workspace *w)
{
    uint32_t i = w->bucket[w->nb], nx;
    double lim = (double)(w->cur + w->nb);
    w->ovmin = INFINITY;
    for (; i != MD_NONE; i = nx) {
        double d = (w->q[i].t - w->q0) * w->qinv;
        nx = w->q[i].next;
        if (d < lim) {
            unlink_impl(w, i);
            link_impl(w, i);
        } else if (d < w->ovmin)
            w->ovmin = d;
    }
}

void
md_queue_reset(ew_md_workspace *w)
{
    uint32_t i;
    for (i = 0; i < w->n; i++) {
        w->q[i].t = INFINITY;
        w->q[i].tag = 0;
    }
    w->qdirty = 1;
    w->qinv = 0.0;
    w->top = MD_NONE;
}

void
md_queue_update(ew_md_workspace *w, uint32_t i, double t)
{
    if (w->qdirty) {
        w->q[i].t = t;
        return;
    }
    unlink_impl(w, i);
    w->q[i].t = t;
    link_impl(w, i);
    if (w->top == i)
        w->top = MD_NONE;
    else if (w->top != MD_NONE && t < w->q[w->top].t)
        w->top = i;
}

/* The particle of the earliest event (the first of equal times in its
   bucket's list); an empty year relinks everything from the earliest. */
uint32_t
md_queue_top(ew_md_workspace *w)
{
    uint32_t i, best, empty = 0, len = 1;
    if (w->top != MD_NONE)
        return w->top;
    if (w->qdirty) {
        if (w->qinv == 0.0)
            first_width_impl(w);
        rebuild_impl(w);
    }
    for (;;) {
        if (w->ovmin < (double)(int64_t)w->cur + 1.0)
            migrate_impl(w);
        best = w->bucket[w->cur & (w->nb - 1)];
        if (best != MD_NONE)
            break;
        if (++empty > w->nb) {          /* all in the overflow */
            rebuild_impl(w);
            if (w->bucket[0] == MD_NONE) {
                w->top = w->bucket[w->nb];      /* none finite */
                return w->top;
            }
            empty = 0;
        } else
            w->cur++;
    }
    for (i = w->q[best].next; i != MD_NONE; i = w->q[i].next, len++)
        if (w->q[i].t < w->q[best].t)
            best = i;
    w->top = best;
    if (++w->qpops >= w->n / 8 + 16 || (len > 32 * MD_QWIDTH && w->qpops >= 16)) {
        adapt_impl(w, w->q[best].t);
        if (w->top == MD_NONE)
            return md_queue_top(w);         /* relinked: scan again */
    }
    return w->top;
}

/* Entries misfiled (the wrong slot, a broken link, an event before the
   clock or earlier than the top), for the tests; 0 if all is well. */
uint32_t
md_queue_check(const ew_md_workspace *w)
{
    uint32_t s, i, bad = 0, seen = 0, top = w->top;
    if (w->qdirty)
        return 0;
    for (s = 0; s <= w->nb; s++) {
        uint32_t pv = w->n + s;
        for (i = w->bucket[s]; i != MD_NONE && seen <= w->n; i = w->q[i].next, seen++) {
            double d = (w->q[i].t - w->q0) * w->qinv;
            bad += w->q[i].prev != pv;
            bad += w->q[i].t < w->t;
            if (s < w->nb)
                bad += !(d < (double)(w->cur + w->nb))
                       || (d >= (double)w->cur + 1.0
                           && (uint32_t)((uint64_t)d & (w->nb - 1)) != s);
            else
                bad += d < w->ovmin;
            bad += top != MD_NONE && w->q[i].t < w->q[top].t;
            pv = i;
        }
    }
    return bad + (seen != w->n);
}

/* ---- cells ---------------------------------------------------------------- */
void
md_cell_coords(const ew_md_workspace *w, uint32_t cell, uint32_t k[3])
{
    k[0] = cell % w->nx;
    k[1] = (cell / w->nx) % w->ny;
    k[2] = cell / (w->nx * w->ny);
}

uint32_t
md_cell_of(const ew_md_workspace *w, const double x[3])
{
    double q[3] = {floor((x[0] - w->xlo) / w->cx), floor(x[1] / w->cy), floor(x[2] / w->cy)};
    uint32_t k[3], d, n[3] = {w->nx, w->ny, w->ny};
    for (d = 0; d < 3; d++)
        k[d] = q[d] < 0.0 ? 0u : (q[d] >= (double)n[d] ? n[d] - 1 : (uint32_t)q[d]);
    return (k[2] * w->ny + k[1]) * w->nx + k[0];
}

void
md_cell_insert(ew_md_workspace *w, uint32_t i, uint32_t cell)
{
    w->p[i].cell = cell;
    w->p[i].next = w->head[cell];
    w->head[cell] = i;
}

void
md_cell_remove(ew_md_workspace *w, uint32_t i)
{
    uint32_t *p = &w->head[w->p[i].cell];
    while (*p != i)
        p = &w->p[*p].next;
    *p = w->p[i].next;
}

/* ---- prediction ----------------------------------------------------------- */
/* The position of i at time t: a straight line, or in gravity a parabola
   in x (the lazy update of md_impl.h). */
void
md_position(const ew_md_workspace *w, uint32_t i, double t, double x[3])
{
    double dt = t - w->p[i].tp;
    if (w->grav != 0.0)
        x[0] = w->p[i].r[0] + (w->p[i].v[0] + 0.5 * w->grav * dt) * dt;
    else
        x[0] = w->p[i].r[0] + w->p[i].v[0] * dt;
    x[1] = w->p[i].r[1] + w->p[i].v[1] * dt;
    x[2] = w->p[i].r[2] + w->p[i].v[2] * dt;
}

/* The velocity of i at time t (v_x + g (t - tp) in gravity). */
void
md_velocity(const ew_md_workspace *w, uint32_t i, double t, double v[3])
{
    v[0] = w->p[i].v[0];
    if (w->grav != 0.0)
        v[0] += w->grav * (t - w->p[i].tp);
    v[1] = w->p[i].v[1];
    v[2] = w->p[i].v[2];
}

/* The nearest image of a displacement between two particles of the box
   (|d| < L: positions stay within round-off of [0, L)); in the column
   only y and z are periodic. */
void
md_image(const ew_md_workspace *w, double d[3])
{
    double L = w->Ly, h = 0.5 * w->Ly;
    int k;
    for (k = w->column; k < 3; k++) {
        if (d[k] > h)
            d[k] -= L;
        else if (d[k] < -h)
            d[k] += L;
    }
}

/* The cells k - 1, k, k + 1 along axis d (in that order, periodic; the
   column's x layers end at the grid's edges) and their offsets -1, 0,
   +1; returns their number. */
static inline int
axis_impl(const ew_md_workspace *w, int d, uint32_t k, uint32_t c[3], signed char o[3])
{
    uint32_t n = d == 0 ? w->nx : w->ny;
    int open = w->column && d == 0, m = 0;
    if (!open || k > 0) {
        o[m] = -1;
        c[m++] = k == 0 ? n - 1 : k - 1;
    }
    o[m] = 0;
    c[m++] = k;
    if (!open || k + 1 < n) {
        o[m] = 1;
        c[m++] = k + 1 == n ? 0 : k + 1;
    }
    return m;
}

/* The cells around cell (itself included): 27 in the box (periodic;
   nx = ny >= 3 makes them distinct), 18 or 27 in the column, whose x
   layers end at the grid's edges; off[m] (unless NULL) is the offset of
   out[m] from cell, -1, 0 or +1 along x, y and z, so that a prediction
   knows the image a neighbour cell stands for without dividing the cell
   index again.  k[] are the coordinates of cell.  Returns their number. */
static int
neighbours_impl(const ew_md_workspace *w, const uint32_t k[3], uint32_t out[27],
                signed char off[27][3])
{
    uint32_t nx = w->nx, n2 = nx * w->ny, c[3][3];
    signed char o[3][3];
    int a, b, d, na, nb, nd, m = 0;
    na = axis_impl(w, 0, k[0], c[0], o[0]);
    nb = axis_impl(w, 1, k[1], c[1], o[1]);
    nd = axis_impl(w, 2, k[2], c[2], o[2]);
    for (d = 0; d < nd; d++)
        for (b = 0; b < nb; b++) {
            uint32_t row = c[2][d] * n2 + c[1][b] * nx;
            for (a = 0; a < na; a++) {
                if (off != NULL) {
                    off[m][0] = o[0][a];
                    off[m][1] = o[1][b];
                    off[m][2] = o[2][d];
                }
                out[m++] = row + c[0][a];
            }
        }
    return m;
}

/* A cell (coordinates k) none of whose neighbours wraps a period or
   falls off the column's grid: they are the cell plus fixed strides. */
static inline int
interior_impl(const ew_md_workspace *w, const uint32_t k[3])
{
    return k[0] >= 1 && k[0] + 2 <= w->nx && k[1] >= 1 && k[1] + 2 <= w->ny && k[2] >= 1
           && k[2] + 2 <= w->ny;
}

int
md_neighbours(const ew_md_workspace *w, uint32_t cell, uint32_t out[27])
{
    uint32_t k[3];
    md_cell_coords(w, cell, k);
    return neighbours_impl(w, k, out, NULL);
}

/* Time from now until |dr + dv t| = 1 for the relative position dr and
   velocity dv of a pair, INFINITY if they miss or recede.  With b = dr.dv,
   c = |dr|^2 - 1 and the discriminant b^2 - |dv|^2 c the earlier root is
   written c / (-b + sqrt(disc)), which has no cancellation for b < 0; an
   approaching pair that overlaps by round-off (c <= 0) collides now. */
static inline double
pair_time_impl(const double dr[3], const double dv[3])
{
    double b = dr[0] * dv[0] + dr[1] * dv[1] + dr[2] * dv[2];
    double c, v2, disc;
    if (!(b < 0.0))
        return INFINITY;
    c = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2] - 1.0;
    if (c <= 0.0)
        return 0.0;
    v2 = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
    disc = b * b - v2 * c;
    if (disc < 0.0)
        return INFINITY;
    return c / (-b + sqrt(disc));
}

double
md_pair_time(const double dr[3], const double dv[3])
{
    return pair_time_impl(dr, dv);
}

/* The time until i (synced at x: its velocity is current) leaves its
   cell (coordinates k) through a face normal to x in gravity g > 0
   (toward +x): the first positive root s of x + u s + g s^2/2 = b for
   the face b ahead, each root taken without cancellation (q = -(B +
   sgn(B) sqrt(B^2 - 4AC))/2, roots q/A and C/q).  Moving up (u < 0) the
   low face at distance d = x - lo is reached if u^2 >= 2 g d, at
   s = 2d / (|u| + sqrt(u^2 - 2 g d)); otherwise, and for u >= 0, the high
   face at distance D = hi - x >= 0 at s = 2D / (u + sqrt(u^2 + 2 g D))
   (u >= 0) or (|u| + sqrt(u^2 + 2 g D)) / g (u < 0).  The high face of
   the last layer is the floor (MD_WALL_HIGH at x = L) on a still floor. */
static double
exit_x_gravity_impl(const ew_md_workspace *w, uint32_t i, const double x[3],
                    const uint32_t k[3], int *face)
{
    double u = w->p[i].v[0], g = w->grav, lo = w->xlo + (double)k[0] * w->cx, hi, D;
    if (u < 0.0) {
        double d = x[0] - lo, disc = u * u - 2.0 * g * d;
        *face = 0;
        if (d <= 0.0)
            return 0.0;
        if (disc >= 0.0)
            return 2.0 * d / (-u + sqrt(disc));
    }
    if (k[0] + 1 == w->nx && w->wall) {
        hi = w->L;
        *face = MD_WALL_HIGH;
    } else {
        hi = w->xlo + (double)(k[0] + 1) * w->cx;
        *face = 1;
    }
    D = hi - x[0];
    if (D < 0.0)
        D = 0.0;
    if (u < 0.0)
        return (-u + sqrt(u * u + 2.0 * g * D)) / g;
    return D > 0.0 ? 2.0 * D / (u + sqrt(u * u + 2.0 * g * D)) : 0.0;
}

/* The plate's contact of i (synced at x, time t) within the horizon
   (its cell's exit, which no contact after it can precede): the
   certified search of the DSMC's plate (ew_dsmc_plate_root, csrc/dsmc/
   plate.c: safe steps under the bound f'' <= g + A omega^2, which never
   pass the first root; docs/dsmc.md, "A vibrating floor").  Returns the
   earlier of the contact and the horizon, *face MD_PLATE_FACE for the
   contact.  A failed search (EW_EMAXITER, never seen) stops the run with
   EW_EFAILED (w->status). */
static double
plate_time_impl(ew_md_workspace *w, uint32_t i, const double x[3], double t,
                double horizon, int *face)
{
    double s = INFINITY, h = isfinite(horizon) ? horizon : 1e300;
    ew_status st = ew_dsmc_plate_root(&w->pl, t - w->t_plate, x[0], w->p[i].v[0], h, &s);
    if (st != EW_SUCCESS) {
        w->status = EW_EFAILED;
        s = 0.0;
    }
    if (s <= horizon) {
        *face = MD_PLATE_FACE;
        return s;
    }
    return horizon;
}

/* The time until i, at x, leaves its cell (coordinates k), and through which face (2 d
   for -d, 2 d + 1 for +d, or a wall of the column: MD_WALL_HIGH at x = L,
   always with a wall and while equilibrating, MD_WALL_LOW at x = 0 while
   equilibrating, when the grid still starts there). */
static double
exit_time_impl(ew_md_workspace *w, uint32_t i, const double x[3],
               const uint32_t k[3], double t, int *face)
{
    const double *v = w->p[i].v;
    double best = INFINITY, side[3] = {w->cx, w->cy, w->cy};
    int d, ends;
    *face = 0;
    /* the column's walls stand at the grid's x ends only */
    ends = w->column && (k[0] == 0 || k[0] + 1 == w->nx);
    if (w->grav != 0.0)
        best = exit_x_gravity_impl(w, i, x, k, face);
    for (d = w->grav != 0.0; d < 3; d++) {
        double u = v[d], s;
        int up = u > 0.0, f = 2 * d + up;
        if (!(up || u < 0.0))
            continue;
        /* the face ahead: lo = k side, hi = (k + 1) side (x from xlo) */
        s = (double)(k[d] + (uint32_t)up) * side[d];
        s = (d == 0 ? w->xlo + s : s) - x[d];
        if (d == 0 && ends) {
            if (up && k[0] + 1 == w->nx && (w->wall || w->equilibrating)) {
                s = w->L - x[0];
                f = MD_WALL_HIGH;
            } else if (!up && k[0] == 0 && w->equilibrating) {
                s = -x[0];
                f = MD_WALL_LOW;
            }
        }
        s /= u;
        if (s < 0.0)
            s = 0.0;
        if (s < best) {
            best = s;
            *face = f;
        }
    }
    if (w->plate && (w->xlo + (double)k[0] * w->cx) + w->cx >= w->pl.L - w->pl.A - w->cx)
        best = plate_time_impl(w, i, x, t, best, face);
    return best;
}

/* The image of dr that the neighbour cell's offset s stands for (periodic
   directions only).  It is not always the nearest image: with 3 cells
   across a period a pair in adjacent cells may be nearer through the other
   side while they are about L/2 apart, and then collide through this one
   before either crosses a face -- the nearest image would miss that
   collision, and the cell list never predicts the pair again. */
static inline void
image_of_cell_impl(const ew_md_workspace *w, const double s[3], double dr[3])
{
    double L = w->Ly, h = 0.5 * w->Ly;
    int k;
    for (k = w->column; k < 3; k++) {
        double u = dr[k] - s[k];
        if (u > h)
            dr[k] -= L;
        else if (u < -h)
            dr[k] += L;
    }
}

/* The separation and relative velocity at t of sphere q (on its flight
   from p->tp, no gravity term) from a sphere at x moving with vi; returns
   the flight time t - p->tp. */
static inline double
relative_impl(const md_particle *pq, double t, const double x[3], const double vi[3],
              double dr[3], double dv[3])
{
    double dt = t - pq->tp;
    dr[0] = pq->r[0] + pq->v[0] * dt - x[0];
    dr[1] = pq->r[1] + pq->v[1] * dt - x[1];
    dr[2] = pq->r[2] + pq->v[2] * dt - x[2];
    dv[0] = pq->v[0] - vi[0];
    dv[1] = pq->v[1] - vi[1];
    dv[2] = pq->v[2] - vi[2];
    return dt;
}

/* The earliest collision of i at x (its velocity current at t) with
   the particles of the lists that start at first[0..nu), in that order;
   *j = MD_NONE if there is none.  off = NULL: cells around an interior
   cell, whose displacements are their images (both spheres within their
   cells, |dr - s| < one cell < L / 2: image_of_cell_impl changes
   nothing); else off[used[u]] is the offset of list u's cell (-1, 0, +1
   cell per direction) from i's.  The usual case, an interior cell out of
   gravity, takes a loop of its own without either test. */
static double
pairs_impl(const ew_md_workspace *w, uint32_t i, const double x[3], double t,
           const uint32_t *first, int nu, const int *used, const signed char (*off)[3],
           uint32_t *j)
{
    const md_particle *p = w->p;
    const double vi[3] = {p[i].v[0], p[i].v[1], p[i].v[2]}, g = w->grav;
    double best = INFINITY;
    int u;
    *j = MD_NONE;
    for (u = 0; u < nu; u++) {
        uint32_t q = first[u];
        double s3[3] = {0.0, 0.0, 0.0};
        if (off != NULL) {
            s3[0] = off[used[u]][0] * w->cx;
            s3[1] = off[used[u]][1] * w->cy;
            s3[2] = off[used[u]][2] * w->cy;
        }
        for (; q != MD_NONE; q = p[q].next) {
            double dt, dr[3], dv[3], s;
            if (q == i)
                continue;
            dt = relative_impl(&p[q], t, x, vi, dr, dv);
            if (off != NULL)
                image_of_cell_impl(w, s3, dr);
            if (g != 0.0) {     /* q on its parabola, i synced at t */
                dr[0] += 0.5 * g * dt * dt;
                dv[0] += g * dt;
            }
            s = pair_time_impl(dr, dv);
            if (s < best) {
                best = s;
                *j = q;
            }
        }
    }
    return best;
}

/* pairs_impl for an interior cell out of gravity (off = NULL, g = 0). */
static double
pairs_plain_impl(const ew_md_workspace *w, uint32_t i, const double x[3], double t,
                 const uint32_t *first, int nu, uint32_t *j)
{
    const md_particle *p = w->p;
    const double vi[3] = {p[i].v[0], p[i].v[1], p[i].v[2]};
    double best = INFINITY;
    int u;
    *j = MD_NONE;
    for (u = 0; u < nu; u++) {
        uint32_t q;
        for (q = first[u]; q != MD_NONE; q = p[q].next) {
            double dr[3], dv[3], s;
            if (q == i)
                continue;
            (void)relative_impl(&p[q], t, x, vi, dr, dv);
            s = pair_time_impl(dr, dv);
            if (s < best) {
                best = s;
                *j = q;
            }
        }
    }
    return best;
}

/* The first particle of the non-empty cells among the ncell listed (the
   cell's index in the list to used[], unless NULL), each record fetched
   meanwhile: the loads of the heads and records overlap instead of
   waiting on each other through the pair loop's branches.  Returns
   their number. */
static inline int
gather_impl(const ew_md_workspace *w, const uint32_t *cells, int ncell, uint32_t *first,
            int *used)
{
    int m, nu = 0;
    for (m = 0; m < ncell; m++) {
        uint32_t q = w->head[cells[m]];
        if (q != MD_NONE) {
            __builtin_prefetch(&w->p[q]);
            used[nu] = m;
            first[nu++] = q;
        }
    }
    return nu;
}

/* One head h[0] of the lists: kept (and its record fetched) if not empty. */
#define MD_TAKE(h)                                          \
    do {                                                    \
        uint32_t q_ = (h);                                  \
        if (q_ != MD_NONE) {                                \
            __builtin_prefetch(&w->p[q_]);                  \
            first[nu++] = q_;                               \
        }                                                   \
    } while (0)

/* The earliest collision of i at x with the particles of the 27 cells
   around its interior cell (index cell): the cells in the order of
   neighbours_impl (z slowest, then y, then x), nine runs of three heads
   read from the head array at fixed strides, no list of cells built. */
static double
interior_time_impl(const ew_md_workspace *w, uint32_t i, const double x[3], double t,
                   uint32_t cell, uint32_t *j)
{
    uint32_t nx = w->nx, n2 = nx * w->ny, first[27];
    const uint32_t *h = w->head + (cell - n2 - nx - 1);
    int a, b, nu = 0;
    for (b = 0; b < 3; b++, h += n2 - 3 * nx)
        for (a = 0; a < 3; a++, h += nx) {
            MD_TAKE(h[0]);
            MD_TAKE(h[1]);
            MD_TAKE(h[2]);
        }
    if (w->grav != 0.0)
        return pairs_impl(w, i, x, t, first, nu, NULL, NULL, j);
    return pairs_plain_impl(w, i, x, t, first, nu, j);
}

/* The earliest collision of i at x with a particle of the ncell cells
   listed, at offsets off[] from i's (off = NULL: around an interior
   cell); *j = MD_NONE if there is none. */
static double
collision_time_impl(const ew_md_workspace *w, uint32_t i, const double x[3],
                    double t, const uint32_t *cells, const signed char (*off)[3],
                    int ncell, uint32_t *j)
{
    uint32_t first[27];
    int used[27], nu = gather_impl(w, cells, ncell, first, used);
    if (off == NULL && w->grav == 0.0)
        return pairs_plain_impl(w, i, x, t, first, nu, j);
    return pairs_impl(w, i, x, t, first, nu, used, off, j);
}

/* Schedule the earlier of i's stored collision (ctime, cpart) and its
   crossing of its cell (coordinates k) from time t, and update the heap. */
static void
schedule_impl(ew_md_workspace *w, uint32_t i, double t, const double x[3],
              const uint32_t k[3])
{
    int face;
    double tx = t + exit_time_impl(w, i, x, k, t, &face);
    uint32_t c = w->q[i].tag & MD_COUNT_MASK;
    if (w->q[i].cpart >= 0 && w->q[i].ctime <= tx) {
        w->q[i].tag = c;
        md_queue_update(w, i, w->q[i].ctime);
    } else {
        w->q[i].tag = c | ((uint32_t)(face + 1) << MD_COUNT_BITS);
        md_queue_update(w, i, tx);
    }
}

static void
store_impl(ew_md_workspace *w, uint32_t i, double when, uint32_t j)
{
    if (j == MD_NONE) {
        w->q[i].cpart = -1;
        w->q[i].ctime = INFINITY;
    } else {
        w->q[i].cpart = (int32_t)j;
        w->q[i].ctime = when;
        w->q[i].tag = (w->q[i].tag & ~MD_COUNT_MASK) | ((uint32_t)w->ncoll[j] & MD_COUNT_MASK);
    }
}

/* The earliest collision of i at x with any particle (brute force, for
   the tests of the cell list). */
static double
brute_time_impl(const ew_md_workspace *w, uint32_t i, const double x[3], double t,
                uint32_t *j)
{
    const md_particle *p = w->p;
    double best = INFINITY;
    uint32_t q;
    *j = MD_NONE;
    for (q = 0; q < w->n; q++) {
        double dt = t - p[q].tp, dr[3], dv[3], s;
        int d;
        if (q == i)
            continue;
        for (d = 0; d < 3; d++) {
            dr[d] = p[q].r[d] + p[q].v[d] * dt - x[d];
            dv[d] = p[q].v[d] - p[i].v[d];
        }
        if (w->grav != 0.0) {
            dr[0] += 0.5 * w->grav * dt * dt;
            dv[0] += w->grav * dt;
        }
        md_image(w, dr);
        s = pair_time_impl(dr, dv);
        if (s < best) {
            best = s;
            *j = q;
        }
    }
    return best;
}

/* Predict i's next collision against all cells around its cell (at
   coordinates k) from time t (its position is extrapolated from its own
   time) and schedule. */
static void
predict_impl(ew_md_workspace *w, uint32_t i, double t, const uint32_t k[3])
{
    double x[3], tc;
    uint32_t j, cells[27];
    signed char off[27][3];
    int nn;
    if (w->grav != 0.0)
        md_sync(w, i, t);       /* its velocity at t, for the search */
    md_position(w, i, t, x);
    if (w->c.brute) {
        tc = brute_time_impl(w, i, x, t, &j);
    } else if (interior_impl(w, k)) {
        tc = interior_time_impl(w, i, x, t, (k[2] * w->ny + k[1]) * w->nx + k[0], &j);
    } else {
        nn = neighbours_impl(w, k, cells, off);
        tc = collision_time_impl(w, i, x, t, cells, (const signed char (*)[3])off, nn, &j);
    }
    store_impl(w, i, t + tc, j);
    schedule_impl(w, i, t, x, k);
}

void
md_predict(ew_md_workspace *w, uint32_t i, double t)
{
    uint32_t k[3];
    md_cell_coords(w, w->p[i].cell, k);
    predict_impl(w, i, t, k);
}

/* The cells that have just become adjacent to the new cell (coordinates
   k, not interior: crossed_time_impl takes those) of a sphere that
   crossed face f, with their offsets; returns their number (9, fewer at
   the x ends of the column's grid, 0 beyond them). */
static int
crossed_cells_impl(const ew_md_workspace *w, int f, const uint32_t k[3], uint32_t cells[9],
                   signed char off[9][3])
{
    uint32_t c[3][3], stride[3], layer;
    int d = f / 2, e1 = (d + 1) % 3, e2 = (d + 2) % 3, a, b, na, nb, m = 0, s;
    signed char o[3][3];
    stride[0] = 1;
    stride[1] = w->nx;
    stride[2] = w->nx * w->ny;
    /* the layer beyond the new cell along d: the last of axis_impl's list
       for +d, the first for -d (none at the ends of the column's grid) */
    na = axis_impl(w, d, k[d], c[d], o[d]);
    if ((f & 1) ? o[d][na - 1] != 1 : o[d][0] != -1)
        return 0;
    s = (f & 1) ? na - 1 : 0;
    layer = c[d][s] * stride[d];
    na = axis_impl(w, e1, k[e1], c[e1], o[e1]);
    nb = axis_impl(w, e2, k[e2], c[e2], o[e2]);
    for (b = 0; b < nb; b++)
        for (a = 0; a < na; a++) {
            off[m][d] = o[d][s];
            off[m][e1] = o[e1][a];
            off[m][e2] = o[e2][b];
            cells[m++] = layer + c[e1][a] * stride[e1] + c[e2][b] * stride[e2];
        }
    return m;
}

/* The earliest collision of i at x with the particles of the 9 cells
   that have just become adjacent to its new interior cell (coordinates
   k) after it crossed face f: the layer beyond the cell along the face's
   axis d, in the order of crossed_cells_impl (the axis after d fastest),
   read at fixed strides. */
static double
crossed_time_impl(const ew_md_workspace *w, uint32_t i, int f, const double x[3], double t,
                  const uint32_t k[3], uint32_t *j)
{
    uint32_t stride[3], first[9];
    int d = f / 2, a, b, nu = 0;
    const uint32_t *h;
    stride[0] = 1;
    stride[1] = w->nx;
    stride[2] = w->nx * w->ny;
    h = w->head + ((k[2] * w->ny + k[1]) * w->nx + k[0] + ((f & 1) ? stride[d] : -stride[d])
                   - stride[(d + 1) % 3] - stride[(d + 2) % 3]);
    for (b = 0; b < 3; b++, h += stride[(d + 2) % 3])
        for (a = 0; a < 3; a++)
            MD_TAKE(h[a * stride[(d + 1) % 3]]);
    if (w->grav != 0.0)
        return pairs_impl(w, i, x, t, first, nu, NULL, NULL, j);
    return pairs_plain_impl(w, i, x, t, first, nu, j);
}

/* After i crossed face f into its new cell at time t: unless its stored
   collision has lost its partner (who collided since), only the 9 cells
   that have just become adjacent (fewer at the x ends of the column's
   grid) can hold an earlier one -- also when none was found: a neighbour
   that collided since predicted against i itself, and keeps that
   collision in its own event -- else predict against all of them.  k[]
   are the new cell's coordinates (the caller has them: no division). */
void
md_predict_crossed(ew_md_workspace *w, uint32_t i, int f, double t, const uint32_t k[3])
{
    uint32_t cells[9], j;
    signed char off[9][3];
    double x[3], tc;
    int m;
    if (w->c.brute || (w->q[i].cpart >= 0 && md_count_moved(w->ncoll[w->q[i].cpart], w->q[i].tag))) {
        predict_impl(w, i, t, k);
        return;
    }
    md_position(w, i, t, x);
    if (interior_impl(w, k))
        tc = crossed_time_impl(w, i, f, x, t, k, &j);
    else {
        m = crossed_cells_impl(w, f, k, cells, off);
        tc = collision_time_impl(w, i, x, t, cells, (const signed char (*)[3])off, m, &j);
    }
    if (j != MD_NONE && t + tc < w->q[i].ctime)
        store_impl(w, i, t + tc, j);
    schedule_impl(w, i, t, x, k);
}
