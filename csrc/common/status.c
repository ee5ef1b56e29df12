/* status.c -- the status vocabulary of expwave. */
#include "common/ew_internal.h"

const char *
ew_strerror(ew_status status)
{
    switch (status) {
    case EW_SUCCESS:  return "success";
    case EW_EDOM:     return "argument outside the domain of the function";
    case EW_EINVAL:   return "invalid configuration";
    case EW_ENOMEM:   return "out of memory";
    case EW_EMAXITER: return "iteration did not converge";
    case EW_ETOL:     return "requested tolerance not reached";
    case EW_ENONPHYS: return "state became non-physical";
    case EW_EINTR:    return "interrupted";
    case EW_EFAILED:  return "numerical routine failed";
    }
    return "unknown status";
}
