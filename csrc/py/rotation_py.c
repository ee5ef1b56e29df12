/*
 * rotation_py.c -- ufuncs over the two-temperature exchange system.
 *
 * _core.rotation_exchange(e, beta, kappa, relax) ->
 *     (theta, cooling, relaxation, M_tt, M_tr, M_rt, M_rr, cooling_delta,
 *      status)
 * _core.rotation_advance(e, beta, kappa, relax, rho, dt, T_tr, T_rot) ->
 *     (T_tr, T_rot, loss, s, status)
 *
 * Out-of-domain input gives NaN and its status; the Python layer validates
 * and raises before it calls these.  G and the range of relax are exported
 * from here.
 */
#include "py/ew_py.h"

static void
exchange_loop(char **args, const npy_intp *dims, const npy_intp *steps,
              void *data)
{
    npy_intp i, n = dims[0];
    (void)data;
    for (i = 0; i < n; i++) {
        ew_rotation r;
        int k;
        const ew_status st = ew_rotation_init(
            *(double *)(args[0] + i * steps[0]),
            *(double *)(args[1] + i * steps[1]),
            *(double *)(args[2] + i * steps[2]),
            *(double *)(args[3] + i * steps[3]), &r);
        const double out[8] = {r.theta, r.z, r.R, r.M_tt, r.M_tr, r.M_rt,
                               r.M_rr, r.cooling_delta};
        for (k = 0; k < 8; k++)
            *(double *)(args[4 + k] + i * steps[4 + k]) = out[k];
        *(int *)(args[12] + i * steps[12]) = (int)st;
    }
}

static void
advance_loop(char **args, const npy_intp *dims, const npy_intp *steps,
             void *data)
{
    npy_intp i, n = dims[0];
    (void)data;
    for (i = 0; i < n; i++) {
        ew_rotation r;
        double T_tr = *(double *)(args[6] + i * steps[6]);
        double T_rot = *(double *)(args[7] + i * steps[7]);
        double loss = NAN, s = NAN;
        ew_status st = ew_rotation_init(
            *(double *)(args[0] + i * steps[0]),
            *(double *)(args[1] + i * steps[1]),
            *(double *)(args[2] + i * steps[2]),
            *(double *)(args[3] + i * steps[3]), &r);
        if (st == EW_SUCCESS)
            st = ew_rotation_advance(&r, *(double *)(args[4] + i * steps[4]),
                                     *(double *)(args[5] + i * steps[5]),
                                     &T_tr, &T_rot, &loss, &s);
        if (st == EW_EDOM || st == EW_EINVAL)
            T_tr = T_rot = NAN;
        *(double *)(args[8] + i * steps[8]) = T_tr;
        *(double *)(args[9] + i * steps[9]) = T_rot;
        *(double *)(args[10] + i * steps[10]) = loss;
        *(double *)(args[11] + i * steps[11]) = s;
        *(int *)(args[12] + i * steps[12]) = (int)st;
    }
}

static int
add_float_impl(PyObject *m, const char *name, double v)
{
    PyObject *o = PyFloat_FromDouble(v);
    if (o == NULL || PyModule_AddObject(m, name, o) < 0) {
        Py_XDECREF(o);
        return -1;
    }
    return 0;
}

int
ew_py_add_rotation(PyObject *m)
{
    static const char exchange_types[] = {
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_INT};
    static const char advance_types[] = {
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
        NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_INT};

    if (ew_py_add_ufunc(m, "rotation_exchange", exchange_loop, 4, 9,
            exchange_types,
            "rotation_exchange(e, beta, kappa, relax) -> (theta, cooling, "
            "relaxation, M_tt, M_tr, M_rt, M_rr, cooling_delta, status)") < 0)
        return -1;
    if (ew_py_add_ufunc(m, "rotation_advance", advance_loop, 8, 5,
            advance_types,
            "rotation_advance(e, beta, kappa, relax, rho, dt, T_tr, T_rot) -> "
            "(T_tr, T_rot, loss, s, status)") < 0)
        return -1;
    if (add_float_impl(m, "ROTATION_G", EW_ROTATION_G) < 0
        || add_float_impl(m, "ROTATION_RELAX_MAX", EW_ROTATION_RELAX_MAX) < 0)
        return -1;
    return 0;
}
