/*
 * column.c -- the column open to vacuum: its geometry, the growth of its
 * cell grid, the wall events, its initial state and its frame.
 *
 * The grid covers x from xlo to xlo + nx cx.  A particle that crosses the
 * grid's end (x < xlo, or x > xlo + nx cx without a wall) makes it grow by
 * max(nx/2, MD_GROW_MIN) layers on that side before it moves into its new
 * cell, so every particle is in the cell its position is in and the
 * neighbour search of events.c sees every pair that can collide, however
 * far the free-molecular front flies (csrc/tests/test_md.c and
 * tests/test_md_column.py compare it with a search over all pairs).
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "md/md_impl.h"

/* The column length X_c = N (pi/6) / (phi W^2) (the mean density is phi
   exactly) and the initial grid: cells at least sigma wide and, at the
   initial density, at most about MD_CELLS_MAX per particle (as the box),
   at least 3 across y and z; the x layers end at x = 0 and x = X_c. */
void
md_column_geometry(const ew_md_config *c, double *L, uint32_t *nx, uint32_t *ny)
{
    double W = c->width, s0 = cbrt(MD_PI / (6.0 * c->phi * MD_CELLS_MAX)), my, mx;
    *L = (double)c->particles * MD_PI / (6.0 * c->phi * W * W);
    if (s0 < 1.0)
        s0 = 1.0;
    my = floor(W / s0);
    mx = floor(*L / s0);
    *ny = my < 3.0 ? 3u : (uint32_t)my;
    *nx = mx < 1.0 ? 1u : (uint32_t)mx;
}

/* Output bins of nb particles; a remainder of at least nb/2 and at least 2
   particles makes a bin of its own, as ew_dsmc_frame's. */
static size_t
nbins_impl(size_t n, size_t nb)
{
    size_t k = n / nb;
    if (k == 0)
        return 1;
    if (n - k * nb >= 2 && n - k * nb >= (nb + 1) / 2)
        k++;
    return k;
}

/* Layers of the grid when the front, at eight thermal speeds (plus the
   plate's speed A omega), has moved for t_end, with the overshoot of the
   growth by halves; on the plate also its stroke below x = L. */
static double
grown_layers_impl(const ew_md_config *c, double L, uint32_t nx)
{
    int plate = c->geometry == EW_MD_PLATE;
    double nu = 6.0 * c->phi / MD_PI, cx = L / (double)nx;
    double speed = sqrt(c->T_tr0) + (plate ? 2.0 * MD_PI * c->plate_amplitude
                                              * c->plate_frequency : 0.0);
    double reach = 8.0 * speed * c->t_end / nu, sides = c->geometry == EW_MD_VACUUM ? 2.0 : 1.0;
    double stroke = plate ? 1.5 * (c->plate_amplitude / (nu * cx) + 2.0 + MD_GROW_MIN) : 0.0;
    return 1.5 * sides * (reach / cx + MD_GROW_MIN) + stroke;
}

size_t
md_column_extra_bytes(const ew_md_config *c)
{
    double L, layers;
    uint32_t nx, ny;
    size_t nb = c->bin_particles < EW_MD_BIN_MIN ? EW_MD_BIN_MIN : c->bin_particles;
    md_column_geometry(c, &L, &nx, &ny);
    layers = grown_layers_impl(c, L, nx);
    if (!(layers < 1e15))
        layers = 1e15;
    return c->particles * sizeof(md_key) + MD_BIN_ARRAYS * nbins_impl(c->particles, nb) * sizeof(double)
           + (size_t)((layers + (double)nx) * (double)ny * (double)ny * sizeof(uint32_t));
}

ew_status
md_column_alloc(ew_md_workspace *w)
{
    w->nbins = nbins_impl(w->n, w->c.bin_particles);
    w->key = malloc(w->n * sizeof(md_key));
    w->bins = malloc(MD_BIN_ARRAYS * w->nbins * sizeof(double));
    return (w->key == NULL || w->bins == NULL) ? EW_ENOMEM : EW_SUCCESS;
}

/* ---- the grid ------------------------------------------------------------ */
ew_status
md_grow(ew_md_workspace *w, int high)
{
    uint32_t add = w->nx / 2 > MD_GROW_MIN ? w->nx / 2 : MD_GROW_MIN, off = high ? 0 : add;
    uint32_t nx = w->nx, ny = w->ny, mx = nx + add, row, kx, i, *head;
    if ((uint64_t)mx * ny * ny >= (uint64_t)UINT32_MAX)
        return EW_ENOMEM;
    head = malloc((size_t)mx * ny * ny * sizeof(uint32_t));
    if (head == NULL)
        return EW_ENOMEM;
    md_huge(head, (size_t)mx * ny * ny * sizeof(uint32_t));
    for (row = 0; row < ny * ny; row++) {
        for (kx = 0; kx < mx; kx++)
            head[row * mx + kx] = MD_NONE;
        for (kx = 0; kx < nx; kx++)
            head[row * mx + kx + off] = w->head[row * nx + kx];
    }
    for (i = 0; i < w->n; i++) {
        uint32_t c = w->p[i].cell;
        w->p[i].cell = (c / nx) * mx + c % nx + off;
    }
    free(w->head);
    w->head = head;
    w->nx = mx;
    w->xlo -= (double)off * w->cx;
    return EW_SUCCESS;
}

/* The speed away from the floor (in the plate's frame on the plate) given
   to a sphere that is at it without approaching it, u >= 0 toward the
   floor being its relative velocity: in gravity such a contact is one it
   cannot leave within the clock's rounding (a hop 2|u|/g below the
   rounding of t, or a height u^2/(2g) below that of x).  The least speed
   that leaves: twice |u|, and at least the speed whose hop spans 64
   roundings of the time and whose height 128 of the position.  Counted in
   w->kicks; its energy is booked as injected, so the energy budget
   still closes. */
static double
kick_impl(ew_md_workspace *w, double t, double u)
{
    double M = w->grav + (w->plate ? w->pl.A * w->pl.omega * w->pl.omega : 0.0);
    double tol = 4.0 * DBL_EPSILON * (2.0 * fabs(w->L) + w->pl.A);
    double vt = 64.0 * M * DBL_EPSILON * (fabs(t) + 1.0 + (w->plate ? 1.0 / w->pl.omega : 0.0));
    double vx = sqrt(256.0 * M * tol), k = 2.0 * fabs(u);
    w->kicks++;
    if (k < vt)
        k = vt;
    return k < vx ? vx : k;
}

/* A contact with the vibrating floor at time t: the relative velocity
   u = v - V_p becomes -e_w u (e_w = 1 if i collided less than t_c ago:
   the TC model, with the plate as a partner), v' = V_p - e_w u; the
   plate's impulse v - v' and work (v'^2 - v^2)/2 are booked. */
static void
plate_contact_impl(ew_md_workspace *w, uint32_t i, double t)
{
    double *x = w->p[i].r, *v = w->p[i].v, ph = w->pl.omega * (t - w->t_plate);
    double Xp = w->pl.L + w->pl.A * sin(ph), Vp = w->pl.A * w->pl.omega * cos(ph);
    double u, vn, ew = w->pl.e;
    if (x[0] > Xp)
        x[0] = Xp;
    u = v[0] - Vp;
    if (w->tc > 0.0 && t - w->tlast[i] < w->tc)
        ew = 1.0;
    vn = u > 0.0 ? Vp - ew * u : Vp - kick_impl(w, t - w->t_plate, u);
    w->wall_impulse += v[0] - vn;
    w->injected += 0.5 * (vn * vn - v[0] * v[0]);
    v[0] = vn;
    w->tlast[i] = t;
}

/* i hits a wall at time t (face MD_WALL_HIGH at x = L or MD_WALL_LOW at
   x = 0, or the plate, MD_PLATE_FACE): specular reflection of v_x (a
   sphere on the floor that does not approach it, in gravity, is given
   kick_impl's speed); the wall's impulse is counted from t = 0.  Every
   prediction against i is void (its counter moves on). */
void
md_wall(ew_md_workspace *w, uint32_t i, int face, double t)
{
    double *x = w->p[i].r, *v = w->p[i].v;
    md_sync(w, i, t);
    if (face == MD_PLATE_FACE) {
        plate_contact_impl(w, i, t);
    } else if (face == MD_WALL_HIGH) {
        if (x[0] > w->L)
            x[0] = w->L;
        if (v[0] > 0.0) {
            if (!w->equilibrating)
                w->wall_impulse += 2.0 * v[0];
            v[0] = -v[0];
        } else if (w->grav != 0.0) {
            double vn = -kick_impl(w, t - w->t_plate, v[0]);
            w->wall_impulse += v[0] - vn;
            w->injected += 0.5 * (vn * vn - v[0] * v[0]);
            v[0] = vn;
        }
    } else {
        if (x[0] < 0.0)
            x[0] = 0.0;
        if (v[0] < 0.0)
            v[0] = -v[0];
    }
    w->ncoll[i]++;
    md_predict(w, i, t);
}

/* ---- the initial state ----------------------------------------------------- */
/* The plate of c in the core's units (sigma, a_0 = sqrt(T_tr0) scale:
   lengths over nu = 6 phi/pi, times over nu, so A / nu, f nu, g nu),
   at the column's end L; EW_EDOM if out of range. */
ew_status
md_plate_units(const ew_md_config *c, ew_dsmc_plate *p)
{
    double L, nu = 6.0 * c->phi / MD_PI;
    uint32_t nx, ny;
    md_column_geometry(c, &L, &nx, &ny);
    return ew_dsmc_plate_init(p, L, c->plate_amplitude / nu, c->plate_frequency * nu,
                              c->gravity * nu, c->wall_restitution);
}

/* Gravity and the plate from the start of the clock: the grid grown
   below x = L to hold the plate's stroke (its lowest point L + A and a
   layer more). */
static ew_status
start_floor_impl(ew_md_workspace *w)
{
    w->grav = w->c.gravity * w->tscale;
    w->t_plate = w->t;
    w->injected = 0.0;
    w->kicks = 0;
    if (w->c.geometry != EW_MD_PLATE)
        return EW_SUCCESS;
    if (md_plate_units(&w->c, &w->pl) != EW_SUCCESS)
        return EW_EDOM;
    w->plate = 1;
    while (w->xlo + (double)w->nx * w->cx < w->pl.L + w->pl.A + w->cx) {
        ew_status st = md_grow(w, 1);
        if (st != EW_SUCCESS)
            return st;
    }
    return EW_SUCCESS;
}

/* After the equilibration between walls: every particle moved to the
   current time, the mean velocity removed and T_tr restored to T_tr0
   exactly, gravity and the plate switched on, every event predicted anew
   (the walls at x = 0 are gone).  EW_ENOMEM if the plate's grid cannot
   grow. */
ew_status
md_column_start(ew_md_workspace *w)
{
    ew_status st;
    double mean[3] = {0, 0, 0}, s2 = 0.0, scale, n = (double)w->n;
    uint32_t i;
    int d;
    for (i = 0; i < w->n; i++) {
        md_sync(w, i, w->t);
        for (d = 0; d < 3; d++)
            mean[d] += w->p[i].v[d] / n;
    }
    for (i = 0; i < w->n; i++)
        for (d = 0; d < 3; d++) {
            w->p[i].v[d] -= mean[d];
            s2 += w->p[i].v[d] * w->p[i].v[d];
        }
    scale = s2 > 0.0 ? sqrt(w->c.T_tr0 * 3.0 * n / s2) : 1.0;
    w->K = w->p0 = 0.0;
    for (i = 0; i < w->n; i++) {
        for (d = 0; d < 3; d++)
            w->p[i].v[d] *= scale;
        w->K += 0.5 * (w->p[i].v[0] * w->p[i].v[0] + w->p[i].v[1] * w->p[i].v[1]
                       + w->p[i].v[2] * w->p[i].v[2]);
        w->p0 += w->p[i].v[0];
        w->ncoll[i]++;
    }
    w->equilibrating = 0;
    if ((st = start_floor_impl(w)) != EW_SUCCESS)
        return st;
    md_queue_reset(w);
    for (i = 0; i < w->n; i++)
        md_predict(w, i, w->t);
    w->dissipated = w->wall_impulse = 0.0;
    return EW_SUCCESS;
}

/* ---- the frame --------------------------------------------------------- */
static int
key_cmp_impl(const void *a, const void *b)
{
    const md_key *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return (p->id > q->id) - (p->id < q->id);
}

/* Edges in x (sigma) of the sorted particles [i0, i1), as the DSMC's. */
static void
edges_impl(const ew_md_workspace *w, size_t i0, size_t i1, double *lo, double *hi)
{
    const md_key *k = w->key;
    size_t n = w->n;
    *lo = i0 > 0 ? 0.5 * (k[i0 - 1].x + k[i0].x) : k[0].x - 0.5 * (k[1].x - k[0].x);
    if (i1 < n)
        *hi = 0.5 * (k[i1 - 1].x + k[i1].x);
    else
        *hi = w->wall ? w->L : k[n - 1].x + 0.5 * (k[n - 1].x - k[n - 2].x);
}

/* The clustering index of the slab of sorted particles [i0, i1): their
   occupation of the m x m columns of side W/m of the cross-section (y
   and z wrapped into [0, W)). */
static double
slab_cluster_impl(ew_md_workspace *w, size_t i0, size_t i1)
{
    uint32_t m = w->cm;
    double W = w->Ly;
    size_t i;
    if (m < 2)
        return NAN;
    memset(w->ccount, 0, (size_t)m * m * sizeof(uint32_t));
    for (i = i0; i < i1; i++) {
        double x[3];
        uint32_t k[2];
        int d;
        md_position(w, w->key[i].id, w->t, x);
        for (d = 0; d < 2; d++) {
            double q = floor((x[d + 1] - W * floor(x[d + 1] / W)) / W * (double)m);
            k[d] = q < 0.0 ? 0u : (q >= (double)m ? m - 1 : (uint32_t)q);
        }
        w->ccount[k[1] * m + k[0]]++;
    }
    return md_cluster_index(w->ccount, (size_t)m * m, i1 - i0);
}

/* Bin b of the sorted particles into the frame's arrays (the estimators
   of ew_dsmc_frame), in the units of (7): mass w = 1/W^2 per particle,
   lengths times nu = sigma. */
static void
bin_impl(ew_md_workspace *w, size_t b, double *ke, double *ke_naive)
{
    const size_t nbins = w->nbins, nb = w->c.bin_particles;
    double *h = w->bins, *dh = h + nbins, *X = dh + nbins, *rho = X + nbins;
    double *u = rho + nbins, *Txx = u + nbins, *Ttr = Txx + nbins, *Trot = Ttr + nbins;
    double *clus = Trot + nbins;
    const double wt = 1.0 / (w->Ly * w->Ly), nu = w->tscale, kap = w->c.kappa;
    size_t i0 = b * nb, i1 = (b + 1 == nbins) ? w->n : i0 + nb, k = i1 - i0, i;
    double lo, hi, sx = 0, m[3] = {0, 0, 0}, mr[3] = {0, 0, 0}, q[3] = {0, 0, 0}, r = 0;
    double kk = (double)k, km1 = (double)(k > 1 ? k - 1 : 1);
    int d;
    edges_impl(w, i0, i1, &lo, &hi);
    for (i = i0; i < i1; i++) {
        uint32_t p = w->key[i].id;
        double v[3];
        md_velocity(w, p, w->t, v);
        sx += w->key[i].x;
        for (d = 0; d < 3; d++) {
            m[d] += v[d] / kk;
            mr[d] += w->W[3 * p + d] / kk;
        }
    }
    for (i = i0; i < i1; i++) {
        uint32_t p = w->key[i].id;
        double v[3];
        md_velocity(w, p, w->t, v);
        for (d = 0; d < 3; d++) {
            double a = v[d] - m[d], c = w->W[3 * p + d] - mr[d];
            q[d] += a * a;
            r += c * c;
        }
    }
    h[b] = wt * 0.5 * (double)(i0 + i1);
    dh[b] = wt * kk;
    X[b] = nu * sx / kk;
    rho[b] = (hi > lo && k > 1) ? km1 * wt / (nu * (hi - lo)) : NAN;
    u[b] = m[0];
    Txx[b] = k > 1 ? q[0] / km1 : NAN;
    Ttr[b] = k > 1 ? (q[0] + q[1] + q[2]) / (3.0 * km1) : NAN;
    Trot[b] = k > 1 ? kap * r / (3.0 * km1) : NAN;
    clus[b] = slab_cluster_impl(w, i0, i1);
    *ke_naive += 0.5 * dh[b] * m[0] * m[0];
    *ke += 0.5 * dh[b] * (m[0] * m[0] - (k > 1 ? Txx[b] / kk : 0.0));
}

/* The frame's pair ratios (md_pair_take) and clustering index. */
static void
frame_pairs_impl(ew_md_workspace *w, ew_md_column_frame *f)
{
    double pr[5], sum = 0.0;
    size_t b, nb = 0;
    md_pair_take(w, pr);
    f->pair_collisions = (size_t)pr[0];
    f->pair_normal = pr[1];
    f->pair_speed = pr[2];
    f->cluster = w->bins + 8 * w->nbins;
    for (b = 0; b < w->nbins; b++)
        if (isfinite(f->cluster[b])) {
            sum += f->cluster[b];
            nb++;
        }
    f->cluster_mean = nb > 0 ? sum / (double)nb : NAN;
    f->cluster_cells = w->cm;
}

ew_status
ew_md_get_column_frame(ew_md_workspace *w, ew_md_column_frame *f)
{
    double ke = 0.0, ke_naive = 0.0, etot = 0.0, px = 0.0, pot = 0.0, wt, x[3];
    size_t b, nbins;
    uint32_t i;
    if (w == NULL || f == NULL || !w->ready || !w->column)
        return EW_EINVAL;
    nbins = w->nbins;
    for (i = 0; i < w->n; i++) {
        const double *W = &w->W[3 * i];
        double v[3];
        md_position(w, i, w->t, x);
        md_velocity(w, i, w->t, v);
        w->key[i].x = x[0];
        w->key[i].id = i;
        etot += 0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                + 0.5 * w->c.kappa * (W[0] * W[0] + W[1] * W[1] + W[2] * W[2]);
        px += v[0];
        pot += w->L - x[0];
    }
    qsort(w->key, w->n, sizeof(md_key), key_cmp_impl);
    for (b = 0; b < nbins; b++)
        bin_impl(w, b, &ke, &ke_naive);
    wt = 1.0 / (w->Ly * w->Ly);
    f->index = w->frames++;
    f->t = w->t_user;
    f->nbins = nbins;
    f->h = w->bins;
    f->dh = f->h + nbins;
    f->X = f->dh + nbins;
    f->rho = f->X + nbins;
    f->u = f->rho + nbins;
    f->T_xx = f->u + nbins;
    f->T_tr = f->T_xx + nbins;
    f->T_rot = f->T_tr + nbins;
    f->kinetic = ke;
    f->kinetic_naive = ke_naive;
    f->momentum = -wt * (px - w->p0);
    f->kinetic_total = wt * etot;
    f->dissipated = wt * w->dissipated;
    f->wall_impulse = wt * w->wall_impulse;
    f->potential = wt * w->grav * pot;      /* g (L - x) per particle, (7) */
    f->injected = wt * w->injected;
    f->kicks = w->kicks;
    f->front = w->tscale * w->key[0].x;
    f->collisions = w->collisions;
    f->elastic = w->elastic_collisions;
    f->events = w->events;
    f->grid_low = w->tscale * w->xlo;
    frame_pairs_impl(w, f);
    return EW_SUCCESS;
}
