/*
 * gsl_glue.c -- the two places where the core meets GSL's conventions:
 * the mapping of GSL status codes to ew_status, and Brent's root finder
 * with its iteration loop.
 */
#include <stddef.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "common/ew_internal.h"

ew_status
ew_from_gsl(int gsl_status)
{
    switch (gsl_status) {
    case GSL_SUCCESS: return EW_SUCCESS;
    case GSL_EMAXITER: return EW_EMAXITER;
    case GSL_EROUND:
    case GSL_ETOL: return EW_ETOL;
    case GSL_ENOMEM: return EW_ENOMEM;
    case GSL_EDOM:
    case GSL_EINVAL: return EW_EDOM;
    default: return EW_EFAILED;
    }
}

ew_status
ew_brent(double (*f)(double, void *), void *params, double lo, double hi,
         double epsrel, int maxiter, ew_bracket *out)
{
    gsl_function F;
    gsl_root_fsolver *s;
    int status = GSL_CONTINUE, iter = 0;

    out->root = NAN;
    out->lo = lo;
    out->hi = hi;
    F.function = f;
    F.params = params;
    s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (s == NULL)
        return EW_ENOMEM;
    if (gsl_root_fsolver_set(s, &F, lo, hi) != GSL_SUCCESS) {
        gsl_root_fsolver_free(s);
        return EW_EFAILED;          /* the caller's bracket is checked */
    }
    while (status == GSL_CONTINUE && iter < maxiter) {
        iter++;
        status = gsl_root_fsolver_iterate(s);
        if (status != GSL_SUCCESS)
            break;
        out->lo = gsl_root_fsolver_x_lower(s);
        out->hi = gsl_root_fsolver_x_upper(s);
        status = gsl_root_test_interval(out->lo, out->hi, 0.0, epsrel);
    }
    out->root = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    if (status == GSL_CONTINUE)
        return EW_EMAXITER;
    return status == GSL_SUCCESS ? EW_SUCCESS : EW_EFAILED;
}
