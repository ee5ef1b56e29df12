/*
 * sort.c -- order the particles by position, in O(n) per step.
 *
 * The step changes the order by a number of ranks that grows with the
 * density of simulation particles (at a fixed column a particle passes
 * about n/10^4 * 5 others per step, docs/dsmc.md "Cost per collision
 * against N"), so an insertion sort costs O(n^2) per step at a fixed
 * column.  Here each position gets a 32-bit key that is monotone in x (x
 * rounded to single precision, its bits turned so that unsigned order is
 * numeric order), the (key, index) words are sorted by a stable LSD radix
 * sort of three 11-bit digits, and a last insertion pass orders the runs of
 * equal keys by the full double x.  The result is the stable sort of x:
 * the order an insertion sort of the same positions gives, ties (equal x)
 * in their previous order, so the cells and every random draw after it
 * are those of the insertion sort it replaces.
 */
#include "dsmc/dsmc_impl.h"

#include <string.h>

/* 11-bit digits, three passes: faster than four of 8 bits (docs/dsmc.md,
   "Cost per collision against N") */
#define SORT_BITS 11
#define SORT_RADIX (1u << SORT_BITS)
#define SORT_DIGITS ((32 + SORT_BITS - 1) / SORT_BITS)

/* The key of x: unsigned order is the order of (float)x, which is monotone
   in x (round to nearest never inverts two values); + 0.0f makes -0 the
   key of +0, which double comparison holds equal. */
static inline uint32_t
key_impl(double x)
{
    float f = (float)x + 0.0f;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

/* One stable scatter of src into dst by digit d, with the counts c of its
   values (turned into the start offsets here). */
static void
scatter_impl(const uint64_t *src, uint64_t *dst, size_t n, uint32_t *c, int d)
{
    const int shift = 32 + d * SORT_BITS;
    uint32_t sum = 0, t;
    size_t i;
    for (i = 0; i < SORT_RADIX; i++) {
        t = c[i];
        c[i] = sum;
        sum += t;
    }
    for (i = 0; i < n; i++) {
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

uint64_t *
ew_dsmc_sort_(const double *x, size_t n, uint64_t *perm, uint64_t *buf)
{
    uint32_t c[SORT_DIGITS][SORT_RADIX];
    uint64_t *src = perm, *dst = buf, *t;
    size_t i;
    int d;

    memset(c, 0, sizeof c);
    for (i = 0; i < n; i++) {
        uint32_t k = key_impl(x[i]);
        perm[i] = ((uint64_t)k << 32) | (uint64_t)i;
        for (d = 0; d < SORT_DIGITS; d++)
            c[d][(k >> (d * SORT_BITS)) & (SORT_RADIX - 1)]++;
    }
    for (d = 0; d < SORT_DIGITS && n > 0; d++) {
        /* any word holds the digit that all share, if they do */
        uint32_t one = (uint32_t)((src[0] >> (32 + d * SORT_BITS)) & (SORT_RADIX - 1));
        if (c[d][one] == n)
            continue;                       /* one value: nothing moves   */
        scatter_impl(src, dst, n, c[d], d);
        t = src;
        src = dst;
        dst = t;
    }
    ties_impl(x, src, n);
    return src;
}
