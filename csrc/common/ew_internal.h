/*
 * ew_internal.h -- private helpers shared by the subsystems of the core.
 *
 * Not installed and not part of the API.  Every subsystem (closure,
 * analytic, solver, ...) includes it as "common/ew_internal.h"; the only
 * include path of the build is csrc/.
 */
#ifndef EW_INTERNAL_H
#define EW_INTERNAL_H

#include "expwave.h"

#if defined(__GNUC__)
#define EW_INLINE static inline __attribute__((always_inline))
#else
#define EW_INLINE static inline
#endif

/* The domain of gamma, (1, 5/3] (the upper end: smooth spheres, (6)).
   Branch-free, so that vectorised loops can use it; false for NaN. */
EW_INLINE int
ew_gamma_ok(double g)
{
    return (g > 1.0) & (g <= EW_GAMMA_MAX);
}

#endif /* EW_INTERNAL_H */
