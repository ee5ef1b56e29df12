/*
 * rng.c -- random numbers for the DSMC (public wrappers of the inlined
 * generators of dsmc_impl.h).  xoshiro256** draws the initial state; its
 * state is seeded directly from four 64-bit words, which the Python layer
 * draws from NumPy's SeedSequence so that replica r of seed s has the same
 * bits anywhere.  Philox4x64-10 draws every number of the steps, from
 * counters (block, cell, step, seed word) under a key of two seed words.
 */
#include "dsmc/dsmc_impl.h"

ew_status
ew_dsmc_rng_seed(ew_dsmc_rng *r, const uint64_t words[4])
{
    if (r == NULL || words == NULL)
        return EW_EINVAL;
    if ((words[0] | words[1] | words[2] | words[3]) == 0)
        return EW_EDOM;        /* the all-zero state is a fixed point */
    r->s[0] = words[0];
    r->s[1] = words[1];
    r->s[2] = words[2];
    r->s[3] = words[3];
    return EW_SUCCESS;
}

uint64_t
ew_dsmc_rng_next(ew_dsmc_rng *r)
{
    return dsmc_next(r);
}

double
ew_dsmc_rng_uniform(ew_dsmc_rng *r)
{
    return dsmc_uniform(r);
}

double
ew_dsmc_rng_normal(ew_dsmc_rng *r)
{
    return dsmc_normal(r);
}

void
ew_dsmc_philox(const uint64_t ctr[4], const uint64_t key[2], uint64_t out[4])
{
    dsmc_philox(ctr, key, out);
}
