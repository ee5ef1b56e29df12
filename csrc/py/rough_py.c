/*
 * rough_py.c -- a ufunc over the Sonine homogeneous cooling state of rough
 * spheres (csrc/closure/rough_hcs.c).
 *
 * _core.rough_hcs(e, beta, kappa) ->
 *     (theta, a20, a02, a11, z, theta_maxwell, z_maxwell, zeta_ratio, valid,
 *      status)
 *
 * Out-of-domain input gives NaN and its status; the Python layer validates
 * and raises before it calls this.
 */
#include "py/ew_py.h"

#define RH_NOUT 8

static void
rough_hcs_loop(char **args, const npy_intp *dims, const npy_intp *steps,
               void *data)
{
    npy_intp i, n = dims[0];
    (void)data;
    for (i = 0; i < n; i++) {
        ew_rough_hcs r;
        int k;
        const ew_status st = ew_rough_hcs_compute(
            *(double *)(args[0] + i * steps[0]),
            *(double *)(args[1] + i * steps[1]),
            *(double *)(args[2] + i * steps[2]), &r);
        const double out[RH_NOUT] = {r.theta, r.a20, r.a02, r.a11, r.z,
                                     r.theta_maxwell, r.z_maxwell,
                                     r.zeta_ratio};
        for (k = 0; k < RH_NOUT; k++)
            *(double *)(args[3 + k] + i * steps[3 + k]) = out[k];
        *(int *)(args[3 + RH_NOUT] + i * steps[3 + RH_NOUT]) = r.valid;
        *(int *)(args[4 + RH_NOUT] + i * steps[4 + RH_NOUT]) = (int)st;
    }
}

int
ew_py_add_rough(PyObject *m)
{
    static const char types[] = {
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_INT, NPY_INT};
    PyObject *v;

    if (ew_py_add_ufunc(m, "rough_hcs", rough_hcs_loop, 3, RH_NOUT + 2,
        types, "rough_hcs(e, beta, kappa) -> (theta, a20, a02, a11, z, "
        "theta_maxwell, z_maxwell, zeta_ratio, valid, status)") < 0)
        return -1;
    v = PyFloat_FromDouble(EW_ROUGH_HCS_CUMULANT_MAX);
    if (v == NULL || PyModule_AddObject(m, "ROUGH_HCS_CUMULANT_MAX", v) < 0) {
        Py_XDECREF(v);
        return -1;
    }
    return 0;
}
