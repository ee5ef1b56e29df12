/*
 * hybrid_py.c -- the binding of the particle-continuum hybrid
 * (csrc/hybrid/):
 *   hybrid_run(e, beta, kappa, knudsen, density, cell_particles,
 *              bin_particles, dt_factor, cells, order, transport, rotation,
 *              seed, t)
 *       -> list of dicts, one per output time (increasing t > 0): the
 *          integrals and ledgers of ew_hybrid_frame and the profiles
 *          (h, dh, X, rho, u, T_tr, T_rot; nbins particle bins first).
 *          The run is one replica, without the GIL.
 *   HYBRID_SETTINGS: the defaults and limits of ew_hybrid.h.
 * Validation is the Python layer's (expwave/hybrid.py); the core's check
 * names the field otherwise.
 */
#include "py/ew_py.h"
#include "hybrid/ew_hybrid.h"

#include <stdio.h>
#include <string.h>

static int
frame_dict_impl(PyObject *d, const ew_hybrid_frame *f)
{
    const size_t n = f->nbins + f->ncells;
    const char *names[7] = {"h", "dh", "X", "rho", "u", "T_tr", "T_rot"};
    const double *arrs[7] = {f->h, f->dh, f->X, f->rho, f->u, f->T_tr, f->T_rot};
    const char *keys[] = {"t", "h_I", "X_I", "u_I", "kinetic", "kinetic_particles",
                          "kinetic_continuum", "momentum", "momentum_particles",
                          "momentum_continuum", "booked_impulse", "booked_energy",
                          "energy_particles", "energy_particles0",
                          "dissipated_particles", "continuum_residual",
                          "continuum_entropy_fix", "wall_impulse", "seconds"};
    const double vals[] = {f->t, f->h_I, f->X_I, f->u_I, f->kinetic,
                           f->kinetic_particles, f->kinetic_continuum, f->momentum,
                           f->momentum_particles, f->momentum_continuum,
                           f->booked_impulse, f->booked_energy, f->energy_particles,
                           f->energy_particles0, f->dissipated_particles,
                           f->continuum_residual, f->continuum_entropy_fix,
                           f->wall_impulse, f->seconds};
    size_t k;

    for (k = 0; k < sizeof vals / sizeof vals[0]; k++)
        if (ew_py_set_item(d, keys[k], PyFloat_FromDouble(vals[k])) < 0)
            return -1;
    for (k = 0; k < 7; k++)
        if (ew_py_set_item(d, names[k], ew_py_copy_array(arrs[k], n)) < 0)
            return -1;
    if (ew_py_set_item(d, "nbins", PyLong_FromSize_t(f->nbins)) < 0
        || ew_py_set_item(d, "particles", PyLong_FromSize_t(f->particles)) < 0
        || ew_py_set_item(d, "collisions", PyLong_FromSize_t(f->collisions)) < 0
        || ew_py_set_item(d, "particle_steps", PyLong_FromSize_t(f->particle_steps)) < 0
        || ew_py_set_item(d, "coupling_steps", PyLong_FromSize_t(f->coupling_steps)) < 0
        || ew_py_set_item(d, "emitted", PyLong_FromSize_t(f->emitted)) < 0)
        return -1;
    return 0;
}

/* Advance through the times, a frame dict at each. */
static PyObject *
run_impl(ew_hybrid_workspace *w, const double *t, Py_ssize_t nt)
{
    PyObject *out = PyList_New(0);
    Py_ssize_t k;
    ew_status st = EW_SUCCESS;

    if (out == NULL)
        return NULL;
    for (k = 0; k < nt; k++) {
        ew_hybrid_frame f;
        PyObject *d;
        Py_BEGIN_ALLOW_THREADS
        st = ew_hybrid_advance(w, t[k]);
        Py_END_ALLOW_THREADS
        if (st == EW_SUCCESS)
            st = ew_hybrid_get_frame(w, &f);
        if (st != EW_SUCCESS)
            break;
        d = PyDict_New();
        if (d == NULL || frame_dict_impl(d, &f) < 0 || PyList_Append(out, d) < 0) {
            Py_XDECREF(d);
            Py_DECREF(out);
            return NULL;
        }
        Py_DECREF(d);
    }
    if (st != EW_SUCCESS) {
        Py_DECREF(out);
        return ew_py_raise(st, "hybrid");
    }
    return out;
}

static PyObject *
py_hybrid_run(PyObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"e", "beta", "kappa", "knudsen", "density",
                             "cell_particles", "bin_particles", "dt_factor",
                             "cells", "order", "transport", "rotation", "seed",
                             "t", NULL};
    ew_hybrid_config c;
    Py_ssize_t nc, nb, cells;
    int order, transport, rotation;
    PyObject *seed_obj, *t_obj, *t_arr, *out;
    ew_hybrid_workspace *w;
    const char *field = NULL;
    ew_status st;
    Py_ssize_t nt;

    ew_hybrid_config_init(&c);
    if (!PyArg_ParseTupleAndKeywords(args, kw, "dddddnndniiiOO", kwlist, &c.e,
                                     &c.beta, &c.kappa, &c.knudsen, &c.density,
                                     &nc, &nb, &c.dt_factor, &cells, &order,
                                     &transport, &rotation, &seed_obj, &t_obj))
        return NULL;
    if (nc < 0 || nb < 0 || cells < 0) {
        PyErr_SetString(PyExc_ValueError, "hybrid: negative count");
        return NULL;
    }
    c.cell_particles = (size_t)nc;
    c.bin_particles = (size_t)nb;
    c.cells = (size_t)cells;
    c.order = order;
    c.transport = (ew_solver_transport)transport;
    c.rotation = (ew_solver_rotation)rotation;
    if (ew_py_seed_words(seed_obj, c.seed, "hybrid") < 0)
        return NULL;
    t_arr = PyArray_FROM_OTF(t_obj, NPY_DOUBLE, NPY_ARRAY_IN_ARRAY);
    if (t_arr == NULL)
        return NULL;
    nt = PyArray_SIZE((PyArrayObject *)t_arr);
    if (nt < 1) {
        Py_DECREF(t_arr);
        PyErr_SetString(PyExc_ValueError, "hybrid: t: no output time");
        return NULL;
    }
    {
        const double *t = (const double *)PyArray_DATA((PyArrayObject *)t_arr);
        st = ew_hybrid_check(&c, t[nt - 1], &field);
        if (st == EW_EDOM && field != NULL && strcmp(field, "cells") == 0) {
            const double m = ew_hybrid_cell_particles(&c, t[nt - 1]);
            Py_DECREF(t_arr);
            if (m == m) {
                char msg[256];
                snprintf(msg, sizeof msg, "cells: the continuum's first cell would hold "
                         "the mass of %.1f particles, fewer than %.0f (the noise of the "
                         "impulse booked into it folds it): give fewer cells (or None, "
                         "the automatic choice) or more particles", m,
                         EW_HYBRID_CELL_PARTICLES_MIN);
                PyErr_SetString(PyExc_ValueError, msg);
                return NULL;
            }
            return ew_py_raise_detail(st, "hybrid", field);
        }
        if (st == EW_EDOM && field != NULL && strcmp(field, "transport") == 0
            && c.transport == EW_SOLVER_EULER) {
            Py_DECREF(t_arr);
            PyErr_SetString(PyExc_ValueError, "transport: the hybrid needs "
                            "transport='navier-stokes' (over the Euler continuum its first "
                            "cell can become non-physical, docs/hybrid.md)");
            return NULL;
        }
        if (st != EW_SUCCESS) {
            Py_DECREF(t_arr);
            return ew_py_raise_detail(st, "hybrid", field);
        }
        w = ew_hybrid_alloc(&c, t[nt - 1], &st);
        if (w == NULL) {
            Py_DECREF(t_arr);
            return ew_py_raise(st, "hybrid");
        }
        out = run_impl(w, t, nt);
    }
    ew_hybrid_free(w);
    Py_DECREF(t_arr);
    return out;
}

static PyMethodDef hybrid_methods[] = {
    {"hybrid_run", (PyCFunction)(void (*)(void))py_hybrid_run,
     METH_VARARGS | METH_KEYWORDS,
     "hybrid_run(e, beta, kappa, knudsen, density, cell_particles, "
     "bin_particles, dt_factor, cells, order, transport, rotation, seed, t) "
     "-> list of "
     "dict\n\nOne replica of the particle-continuum hybrid (csrc/hybrid/), a "
     "frame dict per output time. No validation."},
    {NULL, NULL, 0, NULL}
};

int
ew_py_add_hybrid(PyObject *m)
{
    PyObject *d;
    if (PyModule_AddFunctions(m, hybrid_methods) < 0)
        return -1;
    d = Py_BuildValue("{s:d,s:d,s:d,s:d,s:d,s:n,s:n,s:n,s:d,s:n}",
                      "lambda_h", EW_HYBRID_LAMBDA_H,
                      "knudsen", EW_HYBRID_KNUDSEN,
                      "knudsen_min", EW_HYBRID_KNUDSEN_MIN,
                      "knudsen_max", EW_HYBRID_KNUDSEN_MAX,
                      "density", (double)EW_HYBRID_DENSITY,
                      "particles_min", (Py_ssize_t)EW_HYBRID_PARTICLES_MIN,
                      "particles_max", (Py_ssize_t)EW_HYBRID_PARTICLES_MAX,
                      "cells", (Py_ssize_t)EW_HYBRID_CELLS,
                      "dt_factor", EW_DSMC_DT_FACTOR,
                      "cell_particles", (Py_ssize_t)EW_DSMC_CELL);
    if (d == NULL)
        return -1;
    if (PyDict_SetItemString(d, "bin_particles", PyLong_FromLong(EW_DSMC_BIN)) < 0) {
        Py_DECREF(d);
        return -1;
    }
    return PyModule_AddObject(m, "HYBRID_SETTINGS", d);
}
