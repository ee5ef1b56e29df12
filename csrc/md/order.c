/*
 * order.c -- the spheres renumbered in the order of their cells, so that
 * neighbours in space are neighbours in memory.
 *
 * The order of the cells is that of bricks of MD_BRICK^3 cells, the
 * bricks along x fastest, then y, then z, the cells within a brick in
 * Morton (Z) order; the spheres of a cell are numbered in the order of
 * its list.  Every index that names a sphere is renumbered with it: the
 * cell lists, the queue's links and its top, the partners of the events
 * and of the stored collisions.  The lists keep their order, so the pair
 * searches and the queue's ties see the spheres in the same order as
 * before: the trajectories do not change; only the sums over the spheres
 * (the frames) take them in another order.
 *
 * The new index of each sphere is kept in the queue's bucket array
 * (nb + 1 >= n + 1 entries), which the queue's links determine: a
 * bucket's head is the entry whose prev is n + the bucket.  So the
 * renumbering allocates nothing.
 */
#include "md/md_impl.h"

/* The cells of brick (bx, by, bz) in Morton order: cell coordinates of
   the brick's m-th cell (bits 0, 3, 6 of m along x, 1, 4, 7 along y,
   2, 5, 8 along z). */
static inline void
morton_impl(uint32_t m, uint32_t k[3])
{
    int d, b;
    for (d = 0; d < 3; d++) {
        k[d] = 0;
        for (b = 0; (1u << b) < MD_BRICK; b++)
            k[d] |= ((m >> (3 * b + d)) & 1u) << b;
    }
}

/* to[i]: the index of sphere i in the cells' order. */
static void
new_index_impl(const ew_md_workspace *w, uint32_t *to)
{
    uint32_t n[3] = {w->nx, w->ny, w->ny}, b[3], nbk[3], k = 0, m, c, q, kk[3];
    uint32_t cube[MD_BRICK * MD_BRICK * MD_BRICK][3];
    int d;
    for (m = 0; m < MD_BRICK * MD_BRICK * MD_BRICK; m++)
        morton_impl(m, cube[m]);
    for (d = 0; d < 3; d++)
        nbk[d] = (n[d] + MD_BRICK - 1) / MD_BRICK;
    for (b[2] = 0; b[2] < nbk[2]; b[2]++)
        for (b[1] = 0; b[1] < nbk[1]; b[1]++)
            for (b[0] = 0; b[0] < nbk[0]; b[0]++)
                for (m = 0; m < MD_BRICK * MD_BRICK * MD_BRICK; m++) {
                    for (d = 0; d < 3; d++)
                        kk[d] = cube[m][d] + b[d] * MD_BRICK;
                    if (kk[0] >= n[0] || kk[1] >= n[1] || kk[2] >= n[2])
                        continue;
                    c = (kk[2] * w->ny + kk[1]) * w->nx + kk[0];
                    for (q = w->head[c]; q != MD_NONE; q = w->p[q].next)
                        to[q] = k++;
                }
}

/* Every stored index j replaced by to[j]. */
static void
rename_impl(ew_md_workspace *w, const uint32_t *to)
{
    uint32_t i, c, ncells = w->nx * w->ny * w->ny, n = w->n;
    for (c = 0; c < ncells; c++)
        if (w->head[c] != MD_NONE)
            w->head[c] = to[w->head[c]];
    for (i = 0; i < n; i++) {
        md_qnode *e = &w->q[i];
        if (w->p[i].next != MD_NONE)
            w->p[i].next = to[w->p[i].next];
        if (e->next != MD_NONE)
            e->next = to[e->next];
        if (e->prev < n)
            e->prev = to[e->prev];
        if (e->cpart >= 0)
            e->cpart = (int32_t)to[e->cpart];
    }
    if (w->top != MD_NONE)
        w->top = to[w->top];
}

/* Sphere i's records moved to to[i], in place, by the cycles of the
   permutation (each swap puts one sphere where it belongs); to[] ends
   as the identity. */
static void
permute_impl(ew_md_workspace *w, uint32_t *to)
{
    uint32_t s, d;
    int k;
    for (s = 0; s < w->n; s++)
        while ((d = to[s]) != s) {
            md_particle p = w->p[s];
            md_qnode q = w->q[s];
            double tl = w->tlast[s], W;
            uint64_t nc = w->ncoll[s];
            w->p[s] = w->p[d];
            w->p[d] = p;
            w->q[s] = w->q[d];
            w->q[d] = q;
            w->tlast[s] = w->tlast[d];
            w->tlast[d] = tl;
            w->ncoll[s] = w->ncoll[d];
            w->ncoll[d] = nc;
            for (k = 0; k < 3; k++) {
                W = w->W[3 * s + k];
                w->W[3 * s + k] = w->W[3 * d + k];
                w->W[3 * d + k] = W;
            }
            to[s] = to[d];
            to[d] = d;
        }
}

/* Renumber the spheres in the cells' order (above).  A queue not yet
   linked is linked first, as its first top would (in the old order, so
   that its lists are those it would have had); the brute-force search of
   the tests, which takes ties in index order, keeps its numbering. */
void
md_order(ew_md_workspace *w)
{
    uint32_t i, s, by, *to = w->bucket;
    double swept;
    w->since_order = 0;
    if (w->c.brute)
        return;
    if (w->qdirty)
        md_queue_top(w);
    new_index_impl(w, to);
    rename_impl(w, to);
    permute_impl(w, to);
    for (s = 0; s <= w->nb; s++)
        w->bucket[s] = MD_NONE;
    for (i = 0; i < w->n; i++)
        if (w->q[i].prev >= w->n)
            w->bucket[w->q[i].prev - w->n] = i;
    w->orders++;
    /* a sweep over more than MD_CELLS_MAX cells per sphere (the bricks
       over a column's grid, grown for a dilute front) waits as much
       longer: it costs per event about what it costs in the box */
    by = (w->ny + MD_BRICK - 1) / MD_BRICK;
    swept = (double)((w->nx + MD_BRICK - 1) / MD_BRICK) * by * by * MD_BRICK * MD_BRICK * MD_BRICK;
    s = (uint32_t)(swept / (MD_CELLS_MAX * w->n));
    w->order_wait = w->order_every * (s > 1 ? s : 1);
}
