/*
 * rng.c -- xoshiro256** random numbers for the DSMC (public wrappers of
 * the inlined generator of dsmc_impl.h).  The state is seeded directly
 * from four 64-bit words, which the Python layer draws from NumPy's
 * SeedSequence so that replica r of seed s has the same bits anywhere.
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
