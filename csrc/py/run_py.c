/*
 * run_py.c -- what the bindings of the long-running C loops (the solver
 * and the particle simulation) share: the monitor that the loop calls
 * without the GIL, which takes it only every ctx->interval seconds to check
 * for Ctrl-C and call the user's monitor, and the two helpers that build the
 * dict of one output frame.
 */
#include "py/ew_py.h"

#include <string.h>
#include <time.h>

double
ew_py_monotonic(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int
ew_py_monitor(double t, size_t count, void *vctx)
{
    ew_py_run_ctx *ctx = vctx;
    double now = ew_py_monotonic();
    PyGILState_STATE g;
    int stop = 0;

    if (now - ctx->last < ctx->interval)
        return 0;
    ctx->last = now;
    g = PyGILState_Ensure();
    if (PyErr_CheckSignals() < 0) {
        stop = 1;
    } else if (ctx->monitor != Py_None) {
        PyObject *r = PyObject_CallFunction(ctx->monitor, "dn", t,
                                            (Py_ssize_t)count);
        if (r == NULL)
            stop = 1;
        Py_XDECREF(r);
    }
    PyGILState_Release(g);
    return stop;
}

PyObject *
ew_py_copy_array(const double *x, size_t n)
{
    npy_intp dims[1] = {(npy_intp)n};
    PyObject *a = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (a != NULL && n > 0)
        memcpy(PyArray_DATA((PyArrayObject *)a), x, n * sizeof(double));
    return a;
}

int
ew_py_set_item(PyObject *d, const char *key, PyObject *v)
{
    int rc;
    if (v == NULL)
        return -1;
    rc = PyDict_SetItemString(d, key, v);
    Py_DECREF(v);
    return rc;
}
