/*
 * advance.c -- processing of events, ew_md_advance, the frame and the
 * overlap check.
 */
#include <string.h>

#include "md/md_impl.h"

/* Move i along its path (straight, or a parabola in gravity) to time t. */
void
md_sync(ew_md_workspace *w, uint32_t i, double t)
{
    if (w->grav != 0.0) {
        double dt = t - w->p[i].tp;
        md_position(w, i, t, w->p[i].r);
        w->p[i].v[0] += w->grav * dt;
    } else
        md_position(w, i, t, w->p[i].r);
    w->p[i].tp = t;
}

/* The pre-collision sums of a colliding pair (unit normal nrm from i to
   j): g = v_j - v_i, its normal and tangential parts, the normal part of
   v_i + v_j, and the translational energy K now (in the box T_tr =
   2 K / (3 N): the mean velocity is zero). */
static void
pair_sum_impl(ew_md_workspace *w, const double nrm[3], const double *vi, const double *vj)
{
    double g[3] = {vj[0] - vi[0], vj[1] - vi[1], vj[2] - vi[2]};
    double gn = g[0] * nrm[0] + g[1] * nrm[1] + g[2] * nrm[2];
    double s = (vi[0] + vj[0]) * nrm[0] + (vi[1] + vj[1]) * nrm[1] + (vi[2] + vj[2]) * nrm[2];
    double gt2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] - gn * gn;
    w->pc_n += 1.0;
    w->pc_gn += fabs(gn);
    w->pc_gn2 += gn * gn;
    w->pc_gt2 += gt2 > 0.0 ? gt2 : 0.0;
    w->pc_cm2 += s * s;
    w->pc_K += w->K;
}

/* The pair ratios of the frames (ew_md.h) from the sums since the last
   take, which restarts them: out = {collisions, pair_normal, pair_speed,
   pair_tangential, pair_cm}.  The box normalises by the temperature at
   the collisions; the column by the pairs' tangential temperature T_p =
   sum |g_t|^2 / (4 n) (pair_tangential and pair_cm are NaN there: the
   mean flow enters v_i + v_j). */
void
md_pair_take(ew_md_workspace *w, double out[5])
{
    double n = w->pc_n;
    out[0] = n;
    out[1] = out[2] = out[3] = out[4] = NAN;
    if (n > 0.0 && !w->column && w->pc_K > 0.0) {
        double sT = 2.0 * w->pc_K / (3.0 * (double)w->n);      /* sum of T */
        out[1] = w->pc_gn2 / (4.0 * sT);
        out[2] = (w->pc_gn / n) / sqrt(MD_PI * sT / n);
        out[3] = w->pc_gt2 / (4.0 * sT);
        out[4] = w->pc_cm2 / (2.0 * sT);
    } else if (n > 0.0 && w->column && w->pc_gt2 > 0.0) {
        double Tp = w->pc_gt2 / (4.0 * n);
        out[1] = w->pc_gn2 / (4.0 * n * Tp);
        out[2] = (w->pc_gn / n) / sqrt(MD_PI * Tp);
    }
    w->pc_n = w->pc_gn = w->pc_gn2 = w->pc_gt2 = w->pc_cm2 = w->pc_K = 0.0;
}

/* s^2 / mean of the occupations count[0..cells) of n particles (s^2 the
   sample variance over the cells); NaN for fewer than 2 cells or no
   particle. */
double
md_cluster_index(const uint32_t *count, size_t cells, size_t n)
{
    double mean = (double)n / (double)cells, s2 = 0.0;
    size_t k;
    if (cells < 2 || n == 0)
        return NAN;
    for (k = 0; k < cells; k++)
        s2 += ((double)count[k] - mean) * ((double)count[k] - mean);
    return s2 / ((double)(cells - 1) * mean);
}

/* The box's clustering index: occupation of its m^3 cubes now. */
static double
box_cluster_impl(ew_md_workspace *w)
{
    uint32_t m = w->cm, i, cells = m * m * m;
    double L = w->L;
    if (m < 2 || w->column)
        return NAN;
    memset(w->ccount, 0, cells * sizeof(uint32_t));
    for (i = 0; i < w->n; i++) {
        double x[3];
        uint32_t k[3];
        int d;
        md_position(w, i, w->t, x);
        for (d = 0; d < 3; d++) {
            double q = floor((x[d] - L * floor(x[d] / L)) / L * (double)m);
            k[d] = q < 0.0 ? 0u : (q >= (double)m ? m - 1 : (uint32_t)q);
        }
        w->ccount[(k[2] * m + k[1]) * m + k[0]]++;
    }
    return md_cluster_index(w->ccount, cells, w->n);
}

/* The collision of i and j at time t with the rule of ew_dsmc_collide;
   the TC model makes it elastic and smooth if either particle collided
   less than t_c ago (Luding & McNamara 1998: collapse needs an infinite
   number of collisions in a finite time, so it cannot happen while
   collisions closer than t_c conserve energy).  Adds r_ij . dv_i to the
   virial (r_ij = r_i - r_j). */
static void
collide_impl(ew_md_workspace *w, uint32_t i, uint32_t j, double t)
{
    double *vi = w->p[i].v, *vj = w->p[j].v, dr[3], d, nrm[3], old[3];
    double k0, k1;
    const ew_dsmc_rule *rule = &w->rule;
    int k;
    md_sync(w, i, t);
    md_sync(w, j, t);
    for (k = 0; k < 3; k++)
        dr[k] = w->p[j].r[k] - w->p[i].r[k];
    md_image(w, dr);
    d = sqrt(dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]);
    for (k = 0; k < 3; k++) {
        nrm[k] = dr[k] / d;
        old[k] = vi[k];
    }
    if (w->equilibrating)
        rule = &w->elastic;
    else {
        pair_sum_impl(w, nrm, vi, vj);      /* the pre-collision velocities */
        if (w->tc > 0.0 && (t - w->tlast[i] < w->tc || t - w->tlast[j] < w->tc)) {
            rule = &w->elastic;
            w->elastic_collisions++;
        }
    }
    k0 = vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]
         + vj[0] * vj[0] + vj[1] * vj[1] + vj[2] * vj[2];
    w->dissipated += ew_dsmc_collide(rule, nrm, vi, vj, &w->W[3 * i], &w->W[3 * j]);
    k1 = vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]
         + vj[0] * vj[0] + vj[1] * vj[1] + vj[2] * vj[2];
    w->Kint += w->K * (t - w->t_last);
    w->t_last = t;
    w->K += 0.5 * (k1 - k0);
    w->virial -= dr[0] * (vi[0] - old[0]) + dr[1] * (vi[1] - old[1])
                 + dr[2] * (vi[2] - old[2]);
    w->ncoll[i]++;
    w->ncoll[j]++;
    w->tlast[i] = w->tlast[j] = t;
    w->collisions++;
    md_predict(w, i, t);
    md_predict(w, j, t);
}

/* i crosses face f of its cell at time t: it joins the neighbour cell,
   its position shifted by the period when it leaves the box; in the
   column's x the grid grows first when i leaves it (EW_ENOMEM if it
   cannot). */
static ew_status
cross_impl(ew_md_workspace *w, uint32_t i, int f, double t)
{
    uint32_t k[3], n[3];
    int d = f / 2;
    md_sync(w, i, t);
    md_cell_coords(w, w->p[i].cell, k);
    if (w->column && d == 0 && ((f & 1) ? k[0] + 1 == w->nx : k[0] == 0)) {
        ew_status st = md_grow(w, f & 1);
        if (st != EW_SUCCESS)
            return st;
        md_cell_coords(w, w->p[i].cell, k);     /* the grid has new layers */
    }
    n[0] = w->nx;
    n[1] = n[2] = w->ny;
    if (f & 1) {
        if (++k[d] == n[d]) {
            k[d] = 0;
            w->p[i].r[d] -= w->Ly;
        }
    } else if (k[d]-- == 0) {
        k[d] = n[d] - 1;
        w->p[i].r[d] += w->Ly;
    }
    md_cell_remove(w, i);
    md_cell_insert(w, i, (k[2] * w->ny + k[1]) * w->nx + k[0]);
    md_predict_crossed(w, i, f, t, k);
    return EW_SUCCESS;
}

/* Every event up to internal time t1 (an infinite t1: until max_coll);
   EW_EMAXITER once max_coll (> 0) collisions are done, EW_EINTR if the
   monitor asks to stop. */
ew_status
md_run(ew_md_workspace *w, double t1, size_t max_coll)
{
    for (;;) {
        uint32_t i = md_queue_top(w);
        double te = w->q[i].t;
        int32_t p = md_event_partner(&w->q[i]);
        if (!(te <= t1) || isinf(te))
            return EW_SUCCESS;
        if (max_coll > 0 && w->collisions >= max_coll)
            return EW_EMAXITER;
        w->t = te;
        w->events++;
        if (p <= -1 - MD_WALL_HIGH) {
            md_wall(w, i, -1 - p, te);
        } else if (p < 0) {
            ew_status st = cross_impl(w, i, -1 - p, te);
            if (st != EW_SUCCESS)
                return st;
        } else if (md_count_moved(w->ncoll[p], w->q[i].tag))
            md_predict(w, i, te);          /* the partner has collided */
        else
            collide_impl(w, i, (uint32_t)p, te);
        if (w->status != EW_SUCCESS)       /* a plate search failed */
            return w->status;
        /* renumbered as the spheres move (order.c); not while the
           column equilibrates, whose start sums over the spheres */
        if (++w->since_order >= w->order_wait && w->order_every > 0
            && !(w->equilibrating && w->column))
            md_order(w);
        if (++w->since_monitor >= w->c.monitor_work) {
            w->since_monitor = 0;
            if (w->c.monitor != NULL
                && w->c.monitor((w->t - w->t_origin) * w->tscale, w->collisions,
                                w->c.monitor_ctx))
                return EW_EINTR;
        }
    }
}

ew_status
ew_md_advance(ew_md_workspace *w, double t1)
{
    ew_status st;
    double ti;
    if (w == NULL || !w->ready)
        return EW_EINVAL;
    if (w->final)
        return (ew_status)w->final;
    ti = t1 / w->tscale + w->t_origin;
    /* before the caller's clock, even where the internal time rounds to
       the clock (a t1 of -1e-200 at t = 0) */
    if (!(isfinite(t1) && t1 >= w->t_user && isfinite(ti)))
        return EW_EDOM;
    if (ti < w->t)
        ti = w->t;
    st = md_run(w, ti, w->c.max_collisions);
    if (st == EW_EMAXITER || st == EW_ENOMEM || st == EW_EFAILED)
        w->final = (int)st;
    if (st == EW_SUCCESS) {
        w->t = ti;
        w->t_user = t1;      /* exactly, not (t1 + t_origin) - t_origin */
    } else {
        w->t_user = (w->t - w->t_origin) * w->tscale;
        if (w->t_user > t1)
            w->t_user = t1;  /* round-off: the same t1 resumes the run */
    }
    return st;
}

/* The frame's pair ratios and clustering index. */
static void
frame_pairs_impl(ew_md_workspace *w, ew_md_frame *f)
{
    double pr[5];
    md_pair_take(w, pr);
    f->pair_collisions = (size_t)pr[0];
    f->pair_normal = pr[1];
    f->pair_speed = pr[2];
    f->pair_tangential = pr[3];
    f->pair_cm = pr[4];
    f->cluster = box_cluster_impl(w);
    f->cluster_cells = w->cm;
}

ew_status
ew_md_get_frame(ew_md_workspace *w, ew_md_frame *f)
{
    double mean[3] = {0, 0, 0}, s2 = 0, s4 = 0, sw = 0, sk = 0, n, V, dt, Tm;
    uint32_t i;
    int k;
    if (w == NULL || f == NULL || !w->ready)
        return EW_EINVAL;
    n = (double)w->n;
    for (i = 0; i < w->n; i++) {
        double v[3];
        md_velocity(w, i, w->t, v);
        for (k = 0; k < 3; k++)
            mean[k] += v[k] / n;
    }
    for (i = 0; i < w->n; i++) {
        const double *W = &w->W[3 * i];
        double v[3];
        double c[3], c2;
        md_velocity(w, i, w->t, v);
        c[0] = v[0] - mean[0];
        c[1] = v[1] - mean[1];
        c[2] = v[2] - mean[2];
        c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        double w2 = W[0] * W[0] + W[1] * W[1] + W[2] * W[2];
        s2 += c2;
        s4 += c2 * c2;
        sw += w2;
        sk += v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + w->c.kappa * w2;
    }
    w->Kint += w->K * (w->t - w->t_last);
    w->t_last = w->t;
    V = w->L * w->L * w->L;
    dt = w->t - w->t_frame;
    Tm = 2.0 * w->Kint / (3.0 * n * dt);
    f->index = w->frames++;
    f->t = w->t_user;
    f->collisions = w->collisions;
    f->elastic = w->elastic_collisions;
    f->events = w->events;
    f->T_tr = s2 / (3.0 * n);
    f->T_rot = w->c.kappa * sw / (3.0 * n);
    f->energy = 0.5 * sk;
    f->c2 = s2 / n;
    f->c4 = s4 / n;
    f->a2 = 0.6 * f->c4 / (f->c2 * f->c2) - 1.0;
    f->interval = dt;
    f->pressure = dt > 0.0 && !w->column ? (n / V) * Tm + w->virial / (3.0 * V * dt) : NAN;
    f->Z = dt > 0.0 && !w->column ? f->pressure / ((n / V) * Tm) : NAN;
    f->box = w->L;
    frame_pairs_impl(w, f);
    w->virial = 0.0;
    w->Kint = 0.0;
    w->t_frame = w->t;
    return EW_SUCCESS;
}

/* The smallest squared distance from i (at x, time t) to a particle q > i
   of the cells listed, or of all particles for cells == NULL. */
static double
nearest_impl(const ew_md_workspace *w, uint32_t i, const double x[3],
             const uint32_t *cells, int ncell, double best)
{
    int m;
    uint32_t q;
    for (m = 0; m < (cells == NULL ? 1 : ncell); m++) {
        q = cells == NULL ? i + 1 : w->head[cells[m]];
        for (; q != MD_NONE && q < w->n; q = cells == NULL ? q + 1 : w->p[q].next) {
            double y[3], d2;
            if (q <= i)
                continue;
            md_position(w, q, w->t, y);
            y[0] -= x[0]; y[1] -= x[1]; y[2] -= x[2];
            md_image(w, y);
            d2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
            if (d2 < best)
                best = d2;
        }
    }
    return best;
}

static ew_status
min_distance_impl(const ew_md_workspace *w, double *dmin, int all)
{
    uint32_t i, cells[27];
    double best;
    if (w == NULL || dmin == NULL || !w->ready)
        return EW_EINVAL;
    best = w->cx < w->cy ? w->cx * w->cx : w->cy * w->cy;
    for (i = 0; i < w->n; i++) {
        double x[3];
        md_position(w, i, w->t, x);
        if (all)
            best = nearest_impl(w, i, x, NULL, 0, best);
        else
            best = nearest_impl(w, i, x, cells, md_neighbours(w, w->p[i].cell, cells), best);
    }
    *dmin = sqrt(best);
    return EW_SUCCESS;
}

ew_status
ew_md_min_distance(const ew_md_workspace *w, double *dmin)
{
    return min_distance_impl(w, dmin, 0);
}

ew_status
ew_md_min_distance_all(const ew_md_workspace *w, double *dmin)
{
    return min_distance_impl(w, dmin, 1);
}
