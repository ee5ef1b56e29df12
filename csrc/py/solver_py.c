/*
 * solver_py.c -- binding of the finite-volume solver.
 *
 * _core.solve(gamma, delta, t, cells, order, mesh, grading, cfl, limiter,
 *             riemann, dual_energy, t0, buffer, max_steps, monitor, interval)
 *     -> (frames, info)
 *
 * frames is a list with one dict per output time (arrays h, dh, rho, u, P,
 * X and the scalar diagnostics of ew_solver_frame); info is a dict with
 * the cost of the run.  No validation beyond the core's: expwave.simulate
 * validates first.
 *
 * The GIL is released around the run.  The core calls the monitor every
 * few thousand cell updates; at most once per `interval` seconds of wall
 * time the monitor takes the GIL, checks for signals (Ctrl-C raises
 * KeyboardInterrupt) and calls `monitor(t, steps)` if it is not None.  An
 * exception from either stops the run and propagates.  The output callback
 * takes the GIL to copy each output into new arrays.
 */
#include "py/ew_py.h"

#include <stdio.h>
#include <time.h>

typedef struct {
    PyObject *frames;      /* list */
    PyObject *monitor;     /* callable or None */
    double interval, last;
} run_ctx;

static double
monotonic_impl(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int
monitor_impl(double t, size_t steps, void *vctx)
{
    run_ctx *ctx = vctx;
    double now = monotonic_impl();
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
                                            (Py_ssize_t)steps);
        if (r == NULL)
            stop = 1;
        Py_XDECREF(r);
    }
    PyGILState_Release(g);
    return stop;
}

static PyObject *
copy_array_impl(const double *x, size_t n)
{
    npy_intp dims[1] = {(npy_intp)n};
    PyObject *a = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (a != NULL && n > 0)
        memcpy(PyArray_DATA((PyArrayObject *)a), x, n * sizeof(double));
    return a;
}

static int
set_item_impl(PyObject *d, const char *key, PyObject *v)
{
    int rc;
    if (v == NULL)
        return -1;
    rc = PyDict_SetItemString(d, key, v);
    Py_DECREF(v);
    return rc;
}

static int
output_impl(const ew_solver_frame *f, void *vctx)
{
    run_ctx *ctx = vctx;
    PyGILState_STATE g = PyGILState_Ensure();
    PyObject *d = PyDict_New();
    int bad = (d == NULL);

    if (!bad) {
        bad = set_item_impl(d, "t", PyFloat_FromDouble(f->t)) < 0
           || set_item_impl(d, "h", copy_array_impl(f->h, f->n)) < 0
           || set_item_impl(d, "dh", copy_array_impl(f->dh, f->n)) < 0
           || set_item_impl(d, "rho", copy_array_impl(f->rho, f->n)) < 0
           || set_item_impl(d, "u", copy_array_impl(f->u, f->n)) < 0
           || set_item_impl(d, "P", copy_array_impl(f->P, f->n)) < 0
           || set_item_impl(d, "X", copy_array_impl(f->X, f->n)) < 0
           || set_item_impl(d, "kinetic", PyFloat_FromDouble(f->kinetic)) < 0
           || set_item_impl(d, "momentum", PyFloat_FromDouble(f->momentum)) < 0
           || set_item_impl(d, "internal", PyFloat_FromDouble(f->internal)) < 0
           || set_item_impl(d, "dissipated", PyFloat_FromDouble(f->dissipated)) < 0
           || set_item_impl(d, "swept", PyFloat_FromDouble(f->swept)) < 0
           || set_item_impl(d, "residual", PyFloat_FromDouble(f->residual)) < 0
           || set_item_impl(d, "vacuum_fix", PyFloat_FromDouble(f->vacuum_fix)) < 0
           || set_item_impl(d, "entropy_fix", PyFloat_FromDouble(f->entropy_fix)) < 0
           || set_item_impl(d, "head", PyFloat_FromDouble(f->head)) < 0
           || set_item_impl(d, "front", PyFloat_FromDouble(f->front)) < 0
           || set_item_impl(d, "steps", PyLong_FromSize_t(f->steps)) < 0
           || set_item_impl(d, "cell_updates",
                            PyLong_FromSize_t(f->cell_updates)) < 0
           || PyList_Append(ctx->frames, d) < 0;
    }
    Py_XDECREF(d);
    PyGILState_Release(g);
    return bad;
}

static PyObject *
info_dict_impl(const ew_solver_info *info)
{
    return Py_BuildValue("{s:n,s:n,s:n,s:d,s:d,s:d,s:n,s:n,s:n,s:n}",
                         "steps", (Py_ssize_t)info->steps,
                         "cell_updates", (Py_ssize_t)info->cell_updates,
                         "cells_max", (Py_ssize_t)info->cells_max,
                         "seconds", info->seconds,
                         "dt_min", info->dt_min,
                         "dt_max", info->dt_max,
                         "fallbacks", (Py_ssize_t)info->fallbacks,
                         "repairs", (Py_ssize_t)info->repairs,
                         "entropy_cells", (Py_ssize_t)info->entropy_cells,
                         "vacuum_faces", (Py_ssize_t)info->vacuum_faces);
}

static PyObject *
py_solve(PyObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"gamma", "delta", "t", "cells", "order", "mesh",
                             "grading", "cfl", "limiter", "riemann",
                             "dual_energy", "t0",
                             "buffer", "max_steps", "monitor", "interval",
                             NULL};
    double gamma, delta, grading, cfl, dual_energy, t0, interval;
    PyObject *t_obj, *monitor;
    Py_ssize_t cells, buffer, max_steps;
    int order, mesh, limiter, riemann;
    PyArrayObject *t_arr;
    ew_solver_config c;
    ew_solver_workspace *w;
    ew_solver_info info;
    ew_status st;
    run_ctx ctx;
    (void)self;

    if (!PyArg_ParseTupleAndKeywords(args, kwds, "ddOniiddiiddnnOd", kwlist,
                                     &gamma, &delta, &t_obj, &cells, &order,
                                     &mesh, &grading, &cfl, &limiter, &riemann,
                                     &dual_energy, &t0, &buffer, &max_steps, &monitor,
                                     &interval))
        return NULL;
    if (monitor != Py_None && !PyCallable_Check(monitor)) {
        PyErr_SetString(PyExc_TypeError, "solve: monitor must be callable or None");
        return NULL;
    }
    if (cells < 0 || buffer < 0 || max_steps < 0) {
        PyErr_SetString(PyExc_ValueError, "solve: negative count");
        return NULL;
    }
    t_arr = (PyArrayObject *)PyArray_FROMANY(t_obj, NPY_DOUBLE, 1, 1,
                                             NPY_ARRAY_IN_ARRAY);
    if (t_arr == NULL)
        return NULL;

    ew_solver_config_init(&c, gamma, delta);
    c.cells = (size_t)cells;
    c.order = order;
    c.mesh = (ew_solver_mesh)mesh;
    c.grading = grading;
    c.cfl = cfl;
    c.limiter = (ew_solver_limiter)limiter;
    c.riemann = (ew_solver_riemann)riemann;
    c.dual_energy = dual_energy;
    c.t0 = t0;
    c.buffer = (size_t)buffer;
    c.max_steps = (size_t)max_steps;
    c.monitor = monitor_impl;
    c.monitor_ctx = &ctx;
    c.monitor_work = 4096;
    c.output = output_impl;
    c.output_ctx = &ctx;

    ctx.frames = PyList_New(0);
    ctx.monitor = monitor;
    ctx.interval = interval;
    ctx.last = monotonic_impl();
    if (ctx.frames == NULL) {
        Py_DECREF(t_arr);
        return NULL;
    }

    w = ew_solver_alloc(&c, (const double *)PyArray_DATA(t_arr),
                        (size_t)PyArray_DIM(t_arr, 0), &st);
    Py_DECREF(t_arr);
    if (w == NULL) {
        Py_DECREF(ctx.frames);
        return ew_py_raise(st, "simulate: allocating the workspace");
    }
    Py_BEGIN_ALLOW_THREADS
    st = ew_solver_run(w, &info);
    Py_END_ALLOW_THREADS
    ew_solver_free(w);

    if (st != EW_SUCCESS) {
        Py_DECREF(ctx.frames);
        if (st == EW_ENONPHYS) {
            char msg[512];
            snprintf(msg, sizeof msg,
                     "simulate: %s at h = %.17g (cell %zu), t = %.17g "
                     "(rho = %.6g, u = %.6g, P = %.6g)",
                     info.fail_what ? info.fail_what : "non-physical state",
                     info.fail_h, info.fail_cell, info.fail_t, info.fail_rho,
                     info.fail_u, info.fail_P);
            PyErr_SetString(PyExc_FloatingPointError, msg);
            return NULL;
        }
        if (st == EW_EMAXITER) {
            PyErr_Format(PyExc_RuntimeError,
                         "simulate: stopped after max_steps = %zd steps",
                         max_steps);
            return NULL;
        }
        return ew_py_raise(st, "simulate");
    }
    {
        PyObject *d = info_dict_impl(&info);
        PyObject *res;
        if (d == NULL) {
            Py_DECREF(ctx.frames);
            return NULL;
        }
        res = PyTuple_Pack(2, ctx.frames, d);
        Py_DECREF(ctx.frames);
        Py_DECREF(d);
        return res;
    }
}

static PyMethodDef solver_methods[] = {
    {"solve", (PyCFunction)(void (*)(void))py_solve,
     METH_VARARGS | METH_KEYWORDS,
     "solve(gamma, delta, t, cells, order, mesh, grading, cfl, limiter, "
     "riemann, dual_energy, t0, buffer, max_steps, monitor, interval) -> (frames, info)\n\n"
     "Run the finite-volume solver (no validation: use expwave.simulate)."},
    {NULL, NULL, 0, NULL}
};

int
ew_py_add_solver(PyObject *m)
{
    PyMethodDef *def;
    for (def = solver_methods; def->ml_name != NULL; def++) {
        PyObject *f = PyCFunction_NewEx(def, NULL, NULL);
        if (f == NULL)
            return -1;
        if (PyModule_AddObject(m, def->ml_name, f) < 0) {
            Py_DECREF(f);
            return -1;
        }
    }
    if (PyModule_AddIntConstant(m, "SOLVER_MAX_CELLS",
                                (long)EW_SOLVER_MAX_CELLS) < 0)
        return -1;
    return 0;
}
