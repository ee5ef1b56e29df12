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

#endif /* EW_INTERNAL_H */
