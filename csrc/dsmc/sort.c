/*
 * sort.c -- order the particles by position, in O(n) per step.
 *
 * The step changes the order by a number of ranks that grows with the
 * density of simulation particles (at a fixed column a particle passes
 * about n/10^4 * 5 others per step, docs/dsmc.md "Cost per collision
 * against N"), so an insertion sort costs O(n^2) per step at a fixed
 * column.  Here each position gets a 22-bit key that is monotone in x (the
 * fixed-point position on the step's range [x_min, x_max]: (x - x_min)
 * 4194303/(x_max - x_min), truncated; rounding never inverts two values),
 * the (key, index) words are sorted by a stable LSD radix sort of two
 * 11-bit digits, and a last insertion pass orders the runs of equal keys by
 * the full double x.  The result is the stable sort of x: the order an
 * insertion sort of the same positions gives, ties (equal x) in their
 * previous order, so the cells and every random draw after it are those of
 * the insertion sort it replaces, whatever the key (docs/dsmc.md, "Cost
 * per collision against N": a key of single-precision bits needed three
 * digits).
 */
#include "dsmc/dsmc_impl.h"

#include <string.h>

/* 11-bit digits, two passes over a 22-bit key */
#define SORT_BITS 11
#define SORT_RADIX (1u << SORT_BITS)
#define SORT_DIGITS 2
#define SORT_KMAX ((1u << (SORT_DIGITS * SORT_BITS)) - 1u)
_Static_assert(SORT_DIGITS * SORT_RADIX == DSMC_SORT_HIST, "DSMC_SORT_HIST");

/* The key of x, scale = SORT_KMAX/(x_max - x_min) (0 for one value or an
   infinite range: every key 0, the ties pass sorts): x - lo, its product
   by scale >= 0, the comparisons and the truncation are each monotone, so
   x <= y gives key(x) <= key(y); -0 and +0 get one key. */
static inline uint32_t
key_impl(double x, double lo, double scale)
{
    double t = (x - lo) * scale;
    return t > 0.0 ? (t < (double)SORT_KMAX ? (uint32_t)t : SORT_KMAX) : 0u;
}

/* The scale of the range [lo, hi]. */
static double
scale_impl(double lo, double hi)
{
    double d = hi - lo;
    return (d > 0.0 && d <= 1.79e308) ? (double)SORT_KMAX / d : 0.0;
}

/* The sort as passes over parts of the words, so that the threads of a
   replica can share it (ew_dsmc_sort_parallel_) and one thread can run it
   alone (ew_dsmc_sort_): part p of `parts` owns the words [i0, i1) of
   dsmc_split, counts its digits into hist + p * SORT_DIGITS * SORT_RADIX
   and scatters them from its own offsets.  The offsets of part p for value
   v start after every word of a smaller value and the words of value v of
   the parts before p: the stable order, for any number of parts. */
struct dsmc_sort {
    const double *x;
    size_t n, parts;
    uint64_t *src, *dst;
    uint32_t *hist;                /* parts x SORT_DIGITS x SORT_RADIX    */
    int d;                         /* the digit of the pass               */
    double lo, scale;              /* the keys' range (key_impl)          */
    dsmc_part *part;               /* parts of them: each part's range    */
};

/* Part p: the smallest and the largest of its positions. */
static void
range_part_impl(dsmc_sort *so, size_t p)
{
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    const double *x = so->x;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++) {
        lo = x[i] < lo ? x[i] : lo;
        hi = x[i] > hi ? x[i] : hi;
    }
    so->part[p].lo = lo;
    so->part[p].hi = hi;
}

static uint32_t *
hist_impl(const dsmc_sort *so, size_t p, int d)
{
    return so->hist + (p * SORT_DIGITS + (size_t)d) * SORT_RADIX;
}

/* Part p: the words (key, index) of its positions and the counts of every
   digit. */
static void
keys_part_impl(dsmc_sort *so, size_t p)
{
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    const double *x = so->x;
    uint64_t *src = so->src;
    uint32_t *c = hist_impl(so, p, 0);
    int d;
    memset(c, 0, SORT_DIGITS * SORT_RADIX * sizeof *c);
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++) {
        uint32_t k = key_impl(x[i], so->lo, so->scale);
        src[i] = ((uint64_t)k << 32) | (uint64_t)i;
        for (d = 0; d < SORT_DIGITS; d++)
            c[d * SORT_RADIX + ((k >> (d * SORT_BITS)) & (SORT_RADIX - 1))]++;
    }
}

/* Part p: the counts of digit so->d in its words of src (after a scatter
   has changed which words it holds). */
static void
count_part_impl(dsmc_sort *so, size_t p)
{
    const int shift = 32 + so->d * SORT_BITS;
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    uint32_t *c = hist_impl(so, p, so->d);
    memset(c, 0, SORT_RADIX * sizeof *c);
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++)
        c[(so->src[i] >> shift) & (SORT_RADIX - 1)]++;
}

/* The counts of digit d of every part turned into the parts' start
   offsets; nonzero if all words share one value of the digit (nothing
   would move). */
static int
offsets_impl(dsmc_sort *so, int d)
{
    uint32_t sum = 0;
    size_t v, p;
    for (v = 0; v < SORT_RADIX; v++) {
        uint32_t tot = 0;
        for (p = 0; p < so->parts; p++)
            tot += hist_impl(so, p, d)[v];
        if (tot == so->n)
            return 1;
        for (p = 0; p < so->parts; p++) {
            uint32_t *c = hist_impl(so, p, d) + v, t = *c;
            *c = sum;
            sum += t;
        }
    }
    return 0;
}

/* Part p: its words of src scattered into dst by digit so->d. */
static void
scatter_part_impl(dsmc_sort *so, size_t p)
{
    const int shift = 32 + so->d * SORT_BITS;
    const uint64_t *src = so->src;
    uint64_t *dst = so->dst;
    uint32_t *c = hist_impl(so, p, so->d);
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++) {
        uint64_t v = src[i];
        dst[c[(v >> shift) & (SORT_RADIX - 1)]++] = v;
    }
}

/* Runs of equal keys ordered by x (insertion, stable). */
static void
ties_impl(const double *x, uint64_t *r, size_t n)
{
    size_t i;
    for (i = 1; i < n; i++) {
        uint64_t v = r[i];
        double xv;
        size_t j;
        if ((v ^ r[i - 1]) >> 32)
            continue;                       /* a new key: in order        */
        xv = x[(uint32_t)v];
        if (!(xv < x[(uint32_t)r[i - 1]]))
            continue;
        j = i;
        do {
            r[j] = r[j - 1];
            j--;
        } while (j > 0 && !((v ^ r[j - 1]) >> 32) && xv < x[(uint32_t)r[j - 1]]);
        r[j] = v;
    }
}

/* The first word at or after i that starts a run of equal keys in r[0, n)
   (0 for i = 0, n past the end): runs never straddle two parts' words. */
static size_t
run_start_impl(const uint64_t *r, size_t i, size_t n)
{
    while (i > 0 && i < n && !((r[i] ^ r[i - 1]) >> 32))
        i++;
    return i;
}

/* Part p: the ties of the runs that start in its words (their bounds set
   by ties_bounds_impl before any part moves a word). */
static void
ties_part_impl(dsmc_sort *so, size_t p)
{
    size_t i0 = so->part[p].tie0, i1 = p + 1 < so->parts ? so->part[p + 1].tie0 : so->n;
    if (i1 > i0)
        ties_impl(so->x, so->src + i0, i1 - i0);
}

/* Each part's first run. */
static void
ties_bounds_impl(dsmc_sort *so)
{
    size_t p;
    for (p = 0; p < so->parts; p++)
        so->part[p].tie0 = run_start_impl(so->src, dsmc_split(so->n, p, so->parts), so->n);
}

typedef void (*sort_pass_fn)(dsmc_sort *so, size_t p);

/* Every part of a pass: on the workspace's threads, or here. */
static void
pass_impl(ew_dsmc_workspace *w, dsmc_sort *so, sort_pass_fn fn, dsmc_task_fn task)
{
    size_t p;
    if (w != NULL) {
        ew_dsmc_parallel_(w, task);
        return;
    }
    for (p = 0; p < so->parts; p++)
        fn(so, p);
}

/* The passes as tasks of the workspace's threads (w->sort: the sort). */
static void
range_task(ew_dsmc_workspace *w, size_t p, size_t parts)
{
    (void)parts;
    range_part_impl(w->sort, p);
}

static void
keys_task(ew_dsmc_workspace *w, size_t p, size_t parts)
{
    (void)parts;
    keys_part_impl(w->sort, p);
}

static void
count_task(ew_dsmc_workspace *w, size_t p, size_t parts)
{
    (void)parts;
    count_part_impl(w->sort, p);
}

static void
scatter_task(ew_dsmc_workspace *w, size_t p, size_t parts)
{
    (void)parts;
    scatter_part_impl(w->sort, p);
}

static void
ties_task(ew_dsmc_workspace *w, size_t p, size_t parts)
{
    (void)parts;
    ties_part_impl(w->sort, p);
}

/* The sort of so (src and dst the two buffers); returns the buffer that
   holds the order. */
static uint64_t *
sort_impl(ew_dsmc_workspace *w, dsmc_sort *so)
{
    int d, moved = 0;
    size_t p;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    pass_impl(w, so, range_part_impl, range_task);
    for (p = 0; p < so->parts; p++) {
        lo = so->part[p].lo < lo ? so->part[p].lo : lo;
        hi = so->part[p].hi > hi ? so->part[p].hi : hi;
    }
    so->lo = lo;
    so->scale = scale_impl(lo, hi);
    pass_impl(w, so, keys_part_impl, keys_task);
    for (d = 0; d < SORT_DIGITS && so->n > 0; d++) {
        uint64_t *t;
        so->d = d;
        /* one part's counts hold whatever the order; several parts hold
           other words after a scatter */
        if (moved && so->parts > 1)
            pass_impl(w, so, count_part_impl, count_task);
        if (offsets_impl(so, d))
            continue;                       /* one value: nothing moves   */
        pass_impl(w, so, scatter_part_impl, scatter_task);
        t = so->src;
        so->src = so->dst;
        so->dst = t;
        moved = 1;
    }
    ties_bounds_impl(so);
    pass_impl(w, so, ties_part_impl, ties_task);
    return so->src;
}

uint64_t *
ew_dsmc_sort_(const double *x, size_t n, uint64_t *perm, uint64_t *buf)
{
    uint32_t c[SORT_DIGITS * SORT_RADIX];
    dsmc_part one;
    dsmc_sort so = {x, n, 1, perm, buf, c, 0, 0.0, 0.0, &one};
    return sort_impl(NULL, &so);
}

uint64_t *
ew_dsmc_sort_parallel_(ew_dsmc_workspace *w)
{
    uint32_t c[SORT_DIGITS * SORT_RADIX];     /* one part: on the stack */
    dsmc_sort so = {w->x, w->n, w->parts, w->perm, w->spare, c, 0, 0.0, 0.0, w->part};
    uint64_t *r;
    if (w->parts > 1)
        so.hist = w->hist;
    w->sort = &so;
    r = sort_impl(w, &so);
    w->sort = NULL;
    return r;
}
