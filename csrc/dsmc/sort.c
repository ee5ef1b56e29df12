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
 * and the (key, index) words are sorted by one of two radix sorts that
 * give the same order.  Below SORT_MSD_N words, a stable LSD sort of two
 * 11-bit digits, then an insertion pass that orders the runs of equal keys
 * by the full double x.  From SORT_MSD_N on, high digit first: a stable
 * counting sort by the 12 high bits into buckets (the words arrive in the
 * previous step's order, so the scatter writes to a few buckets at a time),
 * then each bucket, small enough to stay in cache, by its 10 low bits (a
 * counting sort, or an insertion sort of the words for a small bucket) and
 * its runs of equal keys, which never leave a bucket, by x.  Either result
 * is the stable sort of x: the order an insertion sort of the same
 * positions gives, ties (equal x) in their previous order, so the cells and
 * every random draw after it are those of the insertion sort it replaces,
 * whatever the key and the digits (docs/dsmc.md, "Cost per collision
 * against N": the LSD sort is faster below about 3e5 words, where the
 * buckets' fixed cost weighs, the MSD sort by about 20 % at 2e6).
 */
#include "dsmc/dsmc_impl.h"

#include <string.h>

/* a 22-bit key: two 11-bit digits (LSD), or 12 high bits (the buckets)
   and 10 low bits (MSD) */
#define SORT_BITS 11
#define SORT_RADIX (1u << SORT_BITS)
#define SORT_HI_BITS 12
#define SORT_LO_BITS 10
#define SORT_HI (1u << SORT_HI_BITS)
#define SORT_LO (1u << SORT_LO_BITS)
#define SORT_KMAX ((1u << (SORT_HI_BITS + SORT_LO_BITS)) - 1u)
/* buckets of at most this many words are sorted by insertion */
#define SORT_SMALL 48u
/* the sort of at least this many words is MSD */
#define SORT_MSD_N 262144u
_Static_assert(SORT_HI == DSMC_SORT_HIST && 2 * SORT_RADIX == DSMC_SORT_HIST, "DSMC_SORT_HIST");
_Static_assert(2 * SORT_BITS == SORT_HI_BITS + SORT_LO_BITS, "one key");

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

/* The sort as passes over parts, so that the threads of a replica can
   share it (ew_dsmc_sort_parallel_) and one thread can run it alone
   (ew_dsmc_sort_).  A scatter by a digit: part p of `parts` owns the words
   [i0, i1) of dsmc_split, counts their digits into its DSMC_SORT_HIST
   words of hist and scatters them from its own offsets; the offsets of
   part p for value v start after every word of a smaller value and the
   words of value v of the parts before p: the stable order, for any number
   of parts.  After the MSD scatter the last part's counts are the ends of
   the buckets, and part p sorts the buckets that start in its words; after
   the LSD scatters, part p orders the runs of equal keys that start in its
   words. */
struct dsmc_sort {
    const double *x;
    size_t n, parts;
    uint64_t *src, *dst;
    uint32_t *hist;                /* parts x DSMC_SORT_HIST              */
    int shift;                     /* the digit: its lowest key bit,      */
    uint32_t radix;                /* its values                          */
    size_t base;                   /* and its counts in a part's words    */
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

/* The digit of the next pass. */
static void
digit_impl(dsmc_sort *so, int shift, uint32_t radix, size_t base)
{
    so->shift = shift;
    so->radix = radix;
    so->base = base;
}

/* Part p's counts of the current digit. */
static uint32_t *
hist_impl(const dsmc_sort *so, size_t p)
{
    return so->hist + p * DSMC_SORT_HIST + so->base;
}

/* Part p: the words (key, index) of its positions and the counts of their
   digits: the high one (MSD), or both 11-bit ones (LSD). */
static void
keys_part_impl(dsmc_sort *so, size_t p)
{
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    const double *x = so->x;
    const int msd = so->n >= SORT_MSD_N;
    uint64_t *src = so->src;
    uint32_t *c = so->hist + p * DSMC_SORT_HIST;
    memset(c, 0, DSMC_SORT_HIST * sizeof *c);
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++) {
        uint32_t k = key_impl(x[i], so->lo, so->scale);
        src[i] = ((uint64_t)k << 32) | (uint64_t)i;
        if (msd) {
            c[k >> SORT_LO_BITS]++;
        } else {
            c[k & (SORT_RADIX - 1)]++;
            c[SORT_RADIX + (k >> SORT_BITS)]++;
        }
    }
}

/* Part p: the counts of the digit in its words of src (after a scatter
   has changed which words it holds). */
static void
count_part_impl(dsmc_sort *so, size_t p)
{
    const int shift = 32 + so->shift;
    const uint32_t mask = so->radix - 1;
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    uint32_t *c = hist_impl(so, p);
    memset(c, 0, so->radix * sizeof *c);
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++)
        c[(so->src[i] >> shift) & mask]++;
}

/* The counts of the digit of every part turned into the parts' start
   offsets; nonzero if all words share one value of it (nothing would
   move). */
static int
offsets_impl(dsmc_sort *so)
{
    uint32_t sum = 0;
    size_t v, p;
    for (v = 0; v < so->radix; v++) {
        uint32_t tot = 0;
        for (p = 0; p < so->parts; p++)
            tot += hist_impl(so, p)[v];
        if (tot == so->n)
            return 1;
        for (p = 0; p < so->parts; p++) {
            uint32_t *c = hist_impl(so, p) + v, t = *c;
            *c = sum;
            sum += t;
        }
    }
    return 0;
}

/* Part p: its words of src scattered into dst by the digit. */
static void
scatter_part_impl(dsmc_sort *so, size_t p)
{
    const int shift = 32 + so->shift;
    const uint32_t mask = so->radix - 1;
    const uint64_t *src = so->src;
    uint64_t *dst = so->dst;
    uint32_t *c = hist_impl(so, p);
    size_t i, i1 = dsmc_split(so->n, p + 1, so->parts);
    for (i = dsmc_split(so->n, p, so->parts); i < i1; i++) {
        uint64_t v = src[i];
        dst[c[(v >> shift) & mask]++] = v;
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

/* The words src[0, k) of one bucket, in index order within each key,
   into dst[0, k) by (key, index), which is their order as integers: a
   counting sort by the low digit (stable), or an insertion sort of the
   words for a small bucket; then the ties by x. */
static void
bucket_impl(const double *x, const uint64_t *src, uint64_t *dst, size_t k)
{
    size_t i;
    if (k <= SORT_SMALL) {
        for (i = 0; i < k; i++) {
            uint64_t v = src[i];
            size_t j = i;
            while (j > 0 && dst[j - 1] > v) {
                dst[j] = dst[j - 1];
                j--;
            }
            dst[j] = v;
        }
    } else {
        uint32_t c[SORT_LO], sum = 0, t;
        size_t d;
        memset(c, 0, sizeof c);
        for (i = 0; i < k; i++)
            c[(src[i] >> 32) & (SORT_LO - 1)]++;
        for (d = 0; d < SORT_LO; d++) {
            t = c[d];
            c[d] = sum;
            sum += t;
        }
        for (i = 0; i < k; i++)
            dst[c[(src[i] >> 32) & (SORT_LO - 1)]++] = src[i];
    }
    ties_impl(x, dst, k);
}

/* The start of bucket v from the ends in the last part's counts. */
static size_t
bucket_start_impl(const uint32_t *end, size_t v)
{
    return v > 0 ? end[v - 1] : 0;
}

/* Part p: the buckets that start in its words. */
static void
buckets_part_impl(dsmc_sort *so, size_t p)
{
    const uint32_t *end = hist_impl(so, so->parts - 1);
    size_t v, v1 = p + 1 < so->parts ? so->part[p + 1].b0 : SORT_HI;
    for (v = so->part[p].b0; v < v1; v++) {
        size_t i0 = bucket_start_impl(end, v);
        if (end[v] > i0)
            bucket_impl(so->x, so->src + i0, so->dst + i0, end[v] - i0);
    }
}

/* Each part's first bucket: the first that starts in its words or after,
   the ends being nondecreasing (a bisection). */
static void
bucket_bounds_impl(dsmc_sort *so)
{
    const uint32_t *end = hist_impl(so, so->parts - 1);
    size_t p;
    for (p = 0; p < so->parts; p++) {
        size_t i0 = dsmc_split(so->n, p, so->parts), a = 0, b = SORT_HI;
        while (a < b) {                     /* first v with start >= i0   */
            size_t m = a + (b - a) / 2;
            if (bucket_start_impl(end, m) >= i0)
                b = m;
            else
                a = m + 1;
        }
        so->part[p].b0 = p == 0 ? 0 : a;
    }
}

/* The first word at or after i that starts a run of equal keys in r[0, n)
   (0 for i = 0, n past the end). */
static size_t
run_start_impl(const uint64_t *r, size_t i, size_t n)
{
    while (i > 0 && i < n && !((r[i] ^ r[i - 1]) >> 32))
        i++;
    return i;
}

/* LSD, part p: the ties of the runs that start in its words (their bounds
   set by ties_bounds_impl before any part moves a word). */
static void
ties_part_impl(dsmc_sort *so, size_t p)
{
    size_t i0 = so->part[p].b0, i1 = p + 1 < so->parts ? so->part[p + 1].b0 : so->n;
    if (i1 > i0)
        ties_impl(so->x, so->src + i0, i1 - i0);
}

/* LSD: each part's first run. */
static void
ties_bounds_impl(dsmc_sort *so)
{
    size_t p;
    for (p = 0; p < so->parts; p++)
        so->part[p].b0 = run_start_impl(so->src, dsmc_split(so->n, p, so->parts), so->n);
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
#define DSMC_SORT_TASK(name, fn)                                        \
    static void name(ew_dsmc_workspace *w, size_t p, size_t parts)      \
    {                                                                   \
        (void)parts;                                                    \
        fn(w->sort, p);                                                 \
    }
DSMC_SORT_TASK(range_task, range_part_impl)
DSMC_SORT_TASK(keys_task, keys_part_impl)
DSMC_SORT_TASK(count_task, count_part_impl)
DSMC_SORT_TASK(scatter_task, scatter_part_impl)
DSMC_SORT_TASK(ties_task, ties_part_impl)
DSMC_SORT_TASK(buckets_task, buckets_part_impl)

/* One scatter by the current digit (none if every word has one value
   of it: returns 0); src then holds the words. */
static int
scatter_impl(ew_dsmc_workspace *w, dsmc_sort *so)
{
    uint64_t *t;
    if (offsets_impl(so))
        return 0;
    pass_impl(w, so, scatter_part_impl, scatter_task);
    t = so->src;
    so->src = so->dst;
    so->dst = t;
    return 1;
}

/* LSD: both digits, then the ties; returns the buffer of the order. */
static uint64_t *
lsd_impl(ew_dsmc_workspace *w, dsmc_sort *so)
{
    int moved;
    digit_impl(so, 0, SORT_RADIX, 0);
    moved = scatter_impl(w, so);
    digit_impl(so, SORT_BITS, SORT_RADIX, SORT_RADIX);
    /* one part's counts hold whatever the order; several parts hold other
       words after a scatter */
    if (moved && so->parts > 1)
        pass_impl(w, so, count_part_impl, count_task);
    scatter_impl(w, so);
    ties_bounds_impl(so);
    pass_impl(w, so, ties_part_impl, ties_task);
    return so->src;
}

/* MSD: the high digit, then each bucket; returns the buffer of the order. */
static uint64_t *
msd_impl(ew_dsmc_workspace *w, dsmc_sort *so)
{
    digit_impl(so, SORT_LO_BITS, SORT_HI, 0);
    if (!scatter_impl(w, so)) {             /* one bucket of every word */
        uint32_t *end = hist_impl(so, so->parts - 1);
        size_t v;
        for (v = 0; v < SORT_HI; v++)
            end[v] = (uint32_t)so->n;
    }
    bucket_bounds_impl(so);
    pass_impl(w, so, buckets_part_impl, buckets_task);
    return so->dst;
}

/* The sort of so (src and dst the two buffers); returns the buffer that
   holds the order. */
static uint64_t *
sort_impl(ew_dsmc_workspace *w, dsmc_sort *so)
{
    size_t p;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    if (so->n == 0)
        return so->src;
    pass_impl(w, so, range_part_impl, range_task);
    for (p = 0; p < so->parts; p++) {
        lo = so->part[p].lo < lo ? so->part[p].lo : lo;
        hi = so->part[p].hi > hi ? so->part[p].hi : hi;
    }
    so->lo = lo;
    so->scale = scale_impl(lo, hi);
    pass_impl(w, so, keys_part_impl, keys_task);
    return so->n >= SORT_MSD_N ? msd_impl(w, so) : lsd_impl(w, so);
}

uint64_t *
ew_dsmc_sort_(const double *x, size_t n, uint64_t *perm, uint64_t *buf)
{
    uint32_t c[DSMC_SORT_HIST];
    dsmc_part one;
    dsmc_sort so = {x, n, 1, perm, buf, c, 0, 0, 0, 0.0, 0.0, &one};
    return sort_impl(NULL, &so);
}

uint64_t *
ew_dsmc_sort_parallel_(ew_dsmc_workspace *w)
{
    uint32_t c[DSMC_SORT_HIST];               /* one part: on the stack */
    dsmc_sort so = {w->x, w->n, w->parts, w->perm, w->spare, c, 0, 0, 0, 0.0, 0.0, w->part};
    uint64_t *r;
    if (w->parts > 1)
        so.hist = w->hist;
    w->sort = &so;
    r = sort_impl(w, &so);
    w->sort = NULL;
    return r;
}
