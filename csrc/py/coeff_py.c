/*
 * coeff_py.c -- ufuncs over the collision closure.
 *
 * _core.closure(e, beta, kappa, relax_min) ->
 *     (theta, alpha_t, C0, C1, gamma, delta, U_esc, relax_ratio, valid)
 * _core.beta_min(e, kappa, relax_min) -> beta_min
 *
 * Out-of-domain input gives NaN (valid = False); the Python layer
 * validates and raises before it calls these.
 */
#include "py/ew_py.h"

#include <fenv.h>
#include <math.h>

static void
closure_loop(char **args, const npy_intp *dims, const npy_intp *steps,
             void *data)
{
    npy_intp i, n = dims[0];
    (void)data;
    for (i = 0; i < n; i++) {
        ew_coefficients c;
        int k;
        ew_coefficients_compute(*(double *)(args[0] + i * steps[0]),
                                *(double *)(args[1] + i * steps[1]),
                                *(double *)(args[2] + i * steps[2]),
                                *(double *)(args[3] + i * steps[3]), &c);
        {
            const double out[8] = {c.theta, c.alpha_t, c.C0, c.C1, c.gamma,
                                   c.delta, c.U_esc, c.relax_ratio};
            for (k = 0; k < 8; k++)
                *(double *)(args[4 + k] + i * steps[4 + k]) = out[k];
        }
        *(npy_bool *)(args[12] + i * steps[12]) = (npy_bool)(c.valid != 0);
    }
}

/* The root search evaluates the closure at points where it overflows or
   divides by zero; those flags are held, and FE_INVALID is raised only
   where a NaN comes out of non-NaN arguments (no valid closure), so that
   NumPy warns for a NaN result and for nothing else. */
static void
beta_min_loop(char **args, const npy_intp *dims, const npy_intp *steps,
              void *data)
{
    npy_intp i, n = dims[0];
    fenv_t env;
    int nan_out = 0;
    (void)data;
    feholdexcept(&env);
    for (i = 0; i < n; i++) {
        const double e = *(double *)(args[0] + i * steps[0]);
        const double kappa = *(double *)(args[1] + i * steps[1]);
        const double relax_min = *(double *)(args[2] + i * steps[2]);
        double b;
        ew_beta_min(e, kappa, relax_min, &b);
        *(double *)(args[3] + i * steps[3]) = b;
        if (isnan(b) && !isnan(e) && !isnan(kappa) && !isnan(relax_min))
            nan_out = 1;
    }
    fesetenv(&env);
    if (nan_out)
        feraiseexcept(FE_INVALID);
}

int
ew_py_add_coefficients(PyObject *m)
{
    static const char closure_types[] = {
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_BOOL};
    static const char beta_min_types[] = {
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE};

    if (ew_py_add_ufunc(m, "closure", closure_loop, 4, 9, closure_types,
            "closure(e, beta, kappa, relax_min) -> (theta, alpha_t, C0, C1, "
            "gamma, delta, U_esc, relax_ratio, valid)") < 0)
        return -1;
    if (ew_py_add_ufunc(m, "beta_min", beta_min_loop, 3, 1, beta_min_types,
            "beta_min(e, kappa, relax_min) -> smallest valid beta") < 0)
        return -1;
    return 0;
}
