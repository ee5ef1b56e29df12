/*
 * solver_py.c -- binding of the finite-volume solver.
 *
 * _core.solve(gamma, delta, t, *, cells, order, mesh, grading, cfl, limiter,
 *             riemann, dual_energy, t0, buffer, max_steps, monitor, interval,
 *             layer, bottom, gravity, initial, solid_fraction, restitution,
 *             g0_form, rotation, roughness, inertia, rotation_relax,
 *             transport, transport_variant, transport_limiter, plate_amplitude,
 *             plate_frequency)
 *     -> (frames, info)
 * The options are keyword-only; those not given take the defaults of
 * ew_solver_config_init.  The settings (SOLVER_DEFAULTS, SOLVER_MESHES,
 * SOLVER_LIMITERS, SOLVER_RIEMANN, SOLVER_MAX_CELLS, SOLVER_GRADING_RANGE,
 * SOLVER_GRADED_TAU, SOLVER_BOTTOMS, SOLVER_MAX_LAYER, SOLVER_INITIALS,
 * SOLVER_GRAVITY_RANGE, SOLVER_PLATE_MAX, SOLVER_PLATE_STEPS,
 * SOLVER_BUFFER_RANGE, SOLVER_RTOL_RANGE, SOLVER_RTOL_CELL_UPDATES),
 * workspace_bytes(cells, buffer) and the geometry of a run
 * (solver_check, solver_geometry, solver_head_cells, solver_cell_updates)
 * are exported from expwave.h, so that the Python layer writes none of
 * them again.
 *
 * frames is a list with one dict per output time (arrays h, dh, rho, u, P,
 * X and the scalar diagnostics of ew_solver_frame; with the relaxing
 * rotation also the arrays T_tr, T_rot and the scalar rotational); info is a dict with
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

static int
output_impl(const ew_solver_frame *f, void *vctx)
{
    ew_py_run_ctx *ctx = vctx;
    PyGILState_STATE g = PyGILState_Ensure();
    PyObject *d = PyDict_New();
    int bad = (d == NULL);

    if (!bad) {
        bad = ew_py_set_item(d, "t", PyFloat_FromDouble(f->t)) < 0
           || ew_py_set_item(d, "h", ew_py_copy_array(f->h, f->n)) < 0
           || ew_py_set_item(d, "dh", ew_py_copy_array(f->dh, f->n)) < 0
           || ew_py_set_item(d, "rho", ew_py_copy_array(f->rho, f->n)) < 0
           || ew_py_set_item(d, "u", ew_py_copy_array(f->u, f->n)) < 0
           || ew_py_set_item(d, "P", ew_py_copy_array(f->P, f->n)) < 0
           || ew_py_set_item(d, "X", ew_py_copy_array(f->X, f->n)) < 0
           || ew_py_set_item(d, "kinetic", PyFloat_FromDouble(f->kinetic)) < 0
           || ew_py_set_item(d, "momentum", PyFloat_FromDouble(f->momentum)) < 0
           || ew_py_set_item(d, "internal", PyFloat_FromDouble(f->internal)) < 0
           || ew_py_set_item(d, "dissipated", PyFloat_FromDouble(f->dissipated)) < 0
           || ew_py_set_item(d, "swept", PyFloat_FromDouble(f->swept)) < 0
           || ew_py_set_item(d, "residual", PyFloat_FromDouble(f->residual)) < 0
           || ew_py_set_item(d, "vacuum_fix", PyFloat_FromDouble(f->vacuum_fix)) < 0
           || ew_py_set_item(d, "entropy_fix", PyFloat_FromDouble(f->entropy_fix)) < 0
           || ew_py_set_item(d, "head", PyFloat_FromDouble(f->head)) < 0
           || ew_py_set_item(d, "front", PyFloat_FromDouble(f->front)) < 0
           || ew_py_set_item(d, "wall_impulse",
                             PyFloat_FromDouble(f->wall_impulse)) < 0
           || ew_py_set_item(d, "steps", PyLong_FromSize_t(f->steps)) < 0
           || ew_py_set_item(d, "cell_updates",
                            PyLong_FromSize_t(f->cell_updates)) < 0
           || ew_py_set_item(d, "potential", PyFloat_FromDouble(f->potential)) < 0
           || ew_py_set_item(d, "top", PyFloat_FromDouble(f->top)) < 0
           || ew_py_set_item(d, "collapse", PyFloat_FromDouble(f->collapse)) < 0
           || ew_py_set_item(d, "injected", PyFloat_FromDouble(f->injected)) < 0
           || ew_py_set_item(d, "plate", PyFloat_FromDouble(f->plate)) < 0
           || ew_py_set_item(d, "gap", PyFloat_FromDouble(f->gap)) < 0
           || ew_py_set_item(d, "contact", PyBool_FromLong(f->contact)) < 0
           || ew_py_set_item(d, "separations", PyLong_FromSize_t(f->separations)) < 0
           || ew_py_set_item(d, "lift_off", PyFloat_FromDouble(f->lift_off)) < 0
           || (f->T_rot != NULL
               && (ew_py_set_item(d, "T_tr", ew_py_copy_array(f->T_tr, f->n)) < 0
                   || ew_py_set_item(d, "T_rot", ew_py_copy_array(f->T_rot, f->n)) < 0
                   || ew_py_set_item(d, "rotational",
                                     PyFloat_FromDouble(f->rotational)) < 0))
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

/* The Navier-Stokes keywords of solve (transport, transport_variant,
   transport_limiter: the members of ew_solver_transport_config; the
   collision model is restitution, roughness, inertia), taken out of *kwds
   (a new dict in their place) into c->transport.  0, or -1 with an
   exception. */
static int
parse_transport_impl(PyObject **kwds, ew_solver_transport_config *c)
{
    static const char *const reals[] = {"transport_limiter"};
    double *rv[1];
    PyObject *d, *v;
    long k;
    size_t i;

    rv[0] = &c->limiter;
    if (*kwds == NULL)
        return 0;
    d = PyDict_Copy(*kwds);
    if (d == NULL)
        return -1;
    Py_DECREF(*kwds);   /* the caller's reference to its dict */
    *kwds = d;          /* the caller releases the copy */
    for (i = 0; i < 1; i++) {
        if ((v = PyDict_GetItemString(d, reals[i])) == NULL)
            continue;
        *rv[i] = PyFloat_AsDouble(v);
        if (PyErr_Occurred() || PyDict_DelItemString(d, reals[i]) < 0)
            return -1;
    }
    if ((v = PyDict_GetItemString(d, "transport_variant")) != NULL) {
        k = PyLong_AsLong(v);
        if (PyErr_Occurred() || PyDict_DelItemString(d, "transport_variant") < 0)
            return -1;
        c->variant = (int)k;
    }
    if ((v = PyDict_GetItemString(d, "transport")) != NULL) {
        k = PyLong_AsLong(v);
        if (PyErr_Occurred() || PyDict_DelItemString(d, "transport") < 0)
            return -1;
        c->model = (k < 0 || k >= EW_SOLVER_TRANSPORT_COUNT)
                   ? EW_SOLVER_TRANSPORT_COUNT : (ew_solver_transport)k;
    }
    return 0;
}

/* The vibrating floor's keywords of solve (plate_amplitude,
   plate_frequency: ew_solver_plate_config), taken out of *kwds (a new dict
   in their place, as parse_transport_impl does) into *c.  0, or -1 with an
   exception. */
static int
parse_plate_impl(PyObject **kwds, ew_solver_plate_config *c)
{
    static const char *const names[] = {"plate_amplitude", "plate_frequency"};
    double *rv[2];
    PyObject *d, *v;
    size_t i;

    rv[0] = &c->amplitude;
    rv[1] = &c->frequency;
    if (*kwds == NULL)
        return 0;
    d = PyDict_Copy(*kwds);
    if (d == NULL)
        return -1;
    Py_DECREF(*kwds);
    *kwds = d;
    for (i = 0; i < 2; i++) {
        if ((v = PyDict_GetItemString(d, names[i])) == NULL)
            continue;
        *rv[i] = PyFloat_AsDouble(v);
        if (PyErr_Occurred() || PyDict_DelItemString(d, names[i]) < 0)
            return -1;
    }
    return 0;
}

/* The keyword arguments of solve into a config (defaults: config_init),
   the output times and the monitor.  0, or -1 with an exception set. */
static int
parse_solve_impl(PyObject *args, PyObject *kwds, ew_solver_config *c,
                 PyArrayObject **t_arr, PyObject **monitor, double *interval)
{
    static char *kwlist[] = {"gamma", "delta", "t", "cells", "order", "mesh",
                             "grading", "cfl", "limiter", "riemann",
                             "dual_energy", "t0", "buffer", "max_steps",
                             "monitor", "interval", "layer", "bottom",
                             "gravity", "initial", "solid_fraction", "restitution",
                             "g0_form", "rotation", "roughness", "inertia",
                             "rotation_relax", NULL};
    double gamma, delta;
    PyObject *t_obj;
    Py_ssize_t cells = 0, buffer, max_steps = 0;
    int mesh, limiter, riemann, bottom, initial, g0_form, rotation, ok;
    ew_solver_config d;

    ew_solver_config_init(&d, NAN, NAN);
    if (kwds != NULL)
        Py_INCREF(kwds);
    if (parse_transport_impl(&kwds, &d.transport) < 0
        || parse_plate_impl(&kwds, &d.plate) < 0) {
        Py_XDECREF(kwds);
        return -1;
    }
    buffer = (Py_ssize_t)d.buffer;
    mesh = (int)d.mesh;
    limiter = (int)d.limiter;
    riemann = (int)d.riemann;
    bottom = (int)d.bottom;
    initial = (int)d.initial;
    g0_form = (int)d.g0_form;
    rotation = (int)d.rotation;
    *monitor = Py_None;
    *interval = 0.05;
    ok = PyArg_ParseTupleAndKeywords(args, kwds, "ddO|$niiddiiddnnOddididdiiddd",
                                     kwlist, &gamma, &delta, &t_obj, &cells,
                                     &d.order, &mesh, &d.grading, &d.cfl,
                                     &limiter, &riemann, &d.dual_energy, &d.t0,
                                     &buffer, &max_steps, monitor, interval,
                                     &d.layer, &bottom, &d.gravity, &initial,
                                     &d.solid_fraction, &d.restitution,
                                     &g0_form, &rotation, &d.roughness,
                                     &d.inertia, &d.rotation_relax);
    Py_XDECREF(kwds);
    if (!ok)
        return -1;
    if (*monitor != Py_None && !PyCallable_Check(*monitor)) {
        PyErr_SetString(PyExc_TypeError, "solve: monitor must be callable or None");
        return -1;
    }
    if (cells < 0 || buffer < 0 || max_steps < 0) {
        PyErr_SetString(PyExc_ValueError, "solve: negative count");
        return -1;
    }
    *t_arr = (PyArrayObject *)PyArray_FROMANY(t_obj, NPY_DOUBLE, 1, 1,
                                              NPY_ARRAY_IN_ARRAY);
    if (*t_arr == NULL)
        return -1;
    *c = d;
    c->gamma = gamma;
    c->delta = delta;
    c->cells = (size_t)cells;
    c->mesh = (ew_solver_mesh)mesh;
    c->limiter = (ew_solver_limiter)limiter;
    c->riemann = (ew_solver_riemann)riemann;
    c->bottom = (ew_solver_bottom)bottom;
    c->initial = (ew_solver_initial)initial;
    c->g0_form = (ew_g0_form)g0_form;
    c->rotation = (ew_solver_rotation)rotation;
    c->buffer = (size_t)buffer;
    c->max_steps = (size_t)max_steps;
    return 0;
}

/* The exception of a failed run: EW_ENONPHYS says where and when. */
static PyObject *
raise_run_impl(ew_status st, const ew_solver_info *info, size_t max_steps)
{
    char msg[512];

    if (st == EW_ENONPHYS) {
        snprintf(msg, sizeof msg,
                 "%s at h = %.17g (cell %zu), t = %.17g "
                 "(rho = %.6g, u = %.6g, P = %.6g)",
                 info->fail_what ? info->fail_what : "non-physical state",
                 info->fail_h, info->fail_cell, info->fail_t, info->fail_rho,
                 info->fail_u, info->fail_P);
        return ew_py_raise_detail(st, "simulate", msg);
    }
    if (st == EW_EMAXITER) {
        snprintf(msg, sizeof msg, "stopped after max_steps = %zu steps",
                 max_steps);
        return ew_py_raise_detail(st, "simulate", msg);
    }
    return ew_py_raise(st, "simulate");
}

static PyObject *
py_solve(PyObject *self, PyObject *args, PyObject *kwds)
{
    PyArrayObject *t_arr;
    PyObject *res, *d;
    ew_solver_config c;
    ew_solver_workspace *w;
    ew_solver_info info;
    ew_status st;
    ew_py_run_ctx ctx;
    (void)self;

    if (parse_solve_impl(args, kwds, &c, &t_arr, &ctx.monitor,
                         &ctx.interval) < 0)
        return NULL;
    c.monitor = ew_py_monitor;
    c.monitor_ctx = &ctx;
    c.monitor_work = 4096;
    c.output = output_impl;
    c.output_ctx = &ctx;
    ctx.last = ew_py_monotonic();
    ctx.frames = PyList_New(0);
    w = (ctx.frames == NULL) ? NULL
        : ew_solver_alloc(&c, (const double *)PyArray_DATA(t_arr),
                          (size_t)PyArray_DIM(t_arr, 0), &st);
    Py_DECREF(t_arr);
    if (w == NULL) {
        if (ctx.frames == NULL)
            return NULL;
        Py_DECREF(ctx.frames);
        return ew_py_raise(st, "simulate: allocating the workspace");
    }
    Py_BEGIN_ALLOW_THREADS
    st = ew_solver_run(w, &info);
    Py_END_ALLOW_THREADS
    ew_solver_free(w);
    if (st != EW_SUCCESS) {
        Py_DECREF(ctx.frames);
        return raise_run_impl(st, &info, c.max_steps);
    }
    d = info_dict_impl(&info);
    res = (d == NULL) ? NULL : PyTuple_Pack(2, ctx.frames, d);
    Py_DECREF(ctx.frames);
    Py_XDECREF(d);
    return res;
}

/* solver_box(rho, u, P, dh, *, gamma, delta, t, **options of solve) ->
   (rho, u, P, steps): ew_solver_box to t[-1] (the test geometry of the
   transport terms); ValueError for what the core refuses. */
static PyObject *
py_solver_box(PyObject *self, PyObject *args, PyObject *kwds)
{
    PyObject *ro, *uo, *Po, *monitor, *empty, *res = NULL;
    PyArrayObject *a[3] = {NULL, NULL, NULL}, *t_arr = NULL;
    ew_solver_config c;
    double dh, interval, t_end;
    size_t steps = 0;
    npy_intp n, k;
    ew_status st;
    int bad;
    (void)self;

    if (!PyArg_ParseTuple(args, "OOOd", &ro, &uo, &Po, &dh))
        return NULL;
    empty = PyTuple_New(0);
    bad = empty == NULL
          || parse_solve_impl(empty, kwds, &c, &t_arr, &monitor, &interval) < 0;
    Py_XDECREF(empty);
    if (bad)
        return NULL;
    n = PyArray_DIM(t_arr, 0);
    t_end = (n > 0) ? ((const double *)PyArray_DATA(t_arr))[n - 1] : NAN;
    Py_DECREF(t_arr);
    a[0] = (PyArrayObject *)PyArray_FROMANY(ro, NPY_DOUBLE, 1, 1,
                                            NPY_ARRAY_ENSURECOPY | NPY_ARRAY_CARRAY);
    a[1] = (PyArrayObject *)PyArray_FROMANY(uo, NPY_DOUBLE, 1, 1,
                                            NPY_ARRAY_ENSURECOPY | NPY_ARRAY_CARRAY);
    a[2] = (PyArrayObject *)PyArray_FROMANY(Po, NPY_DOUBLE, 1, 1,
                                            NPY_ARRAY_ENSURECOPY | NPY_ARRAY_CARRAY);
    if (a[0] == NULL || a[1] == NULL || a[2] == NULL)
        goto done;
    n = PyArray_DIM(a[0], 0);
    for (k = 1; k < 3; k++)
        if (PyArray_DIM(a[k], 0) != n) {
            PyErr_SetString(PyExc_ValueError, "solver_box: rho, u and P differ in length");
            goto done;
        }
    Py_BEGIN_ALLOW_THREADS
    st = ew_solver_box(&c, (size_t)n, dh, t_end, (double *)PyArray_DATA(a[0]),
                       (double *)PyArray_DATA(a[1]), (double *)PyArray_DATA(a[2]),
                       &steps);
    Py_END_ALLOW_THREADS
    if (st != EW_SUCCESS) {
        ew_py_raise(st, "solver_box");
        goto done;
    }
    res = Py_BuildValue("(OOOn)", a[0], a[1], a[2], (Py_ssize_t)steps);
done:
    for (k = 0; k < 3; k++)
        Py_XDECREF(a[k]);
    return res;
}

/* workspace_bytes(cells, buffer, relaxing=False, navier_stokes=False,
   plate=False) -> (bytes, cells allocated) */
static PyObject *
py_workspace_bytes(PyObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"cells", "buffer", "relaxing", "navier_stokes", "plate",
                             NULL};
    Py_ssize_t cells, buffer;
    int relaxing = 0, navier_stokes = 0, plate = 0;
    ew_solver_config c;
    size_t cap = 0;
    double bytes;
    (void)self;

    if (!PyArg_ParseTupleAndKeywords(args, kwds, "nn|ppp", kwlist, &cells, &buffer,
                                     &relaxing, &navier_stokes, &plate))
        return NULL;
    if (cells < 0 || buffer < 0) {
        PyErr_SetString(PyExc_ValueError, "workspace_bytes: negative count");
        return NULL;
    }
    ew_solver_config_init(&c, NAN, NAN);
    c.cells = (size_t)cells;
    c.buffer = (size_t)buffer;
    c.rotation = relaxing ? EW_ROTATION_RELAXING : EW_ROTATION_LOCKED;
    c.transport.model = navier_stokes ? EW_SOLVER_NAVIER_STOKES : EW_SOLVER_EULER;
    c.bottom = plate ? EW_BOTTOM_PLATE : EW_BOTTOM_WALL;
    bytes = ew_solver_workspace_bytes(&c, &cap);
    return Py_BuildValue("(dn)", bytes, (Py_ssize_t)cap);
}

/* solver_check(gamma, delta, t, **options of solve) -> None or the name
   of what ew_solver_check refuses */
static PyObject *
py_solver_check(PyObject *self, PyObject *args, PyObject *kwds)
{
    PyArrayObject *t_arr;
    PyObject *monitor;
    ew_solver_config c;
    const char *field = NULL;
    double interval;
    (void)self;

    if (parse_solve_impl(args, kwds, &c, &t_arr, &monitor, &interval) < 0)
        return NULL;
    (void)ew_solver_check(&c, (const double *)PyArray_DATA(t_arr),
                          (size_t)PyArray_DIM(t_arr, 0), &field);
    Py_DECREF(t_arr);
    if (field == NULL)
        Py_RETURN_NONE;
    return PyUnicode_FromString(field);
}

/* solver_geometry(gamma, delta, t, **options of solve) -> dict of the
   ew_solver_geometry of a run to t[-1]; ValueError naming the field that
   ew_solver_check refuses */
static PyObject *
py_solver_geometry(PyObject *self, PyObject *args, PyObject *kwds)
{
    PyArrayObject *t_arr;
    PyObject *monitor;
    ew_solver_config c;
    ew_solver_geometry g;
    const char *field = NULL;
    double interval, t_last;
    npy_intp nt;
    ew_status st;
    (void)self;

    if (parse_solve_impl(args, kwds, &c, &t_arr, &monitor, &interval) < 0)
        return NULL;
    nt = PyArray_DIM(t_arr, 0);
    t_last = (nt > 0) ? ((const double *)PyArray_DATA(t_arr))[nt - 1] : NAN;
    Py_DECREF(t_arr);
    st = ew_solver_geometry_init(&c, t_last, &g, &field);
    if (st != EW_SUCCESS)
        return PyErr_Format(PyExc_ValueError, "solver_geometry: %s is out of range",
                            field ? field : "the configuration");
    return Py_BuildValue("{s:d,s:d,s:d,s:n,s:d,s:d,s:d,s:d,s:d,s:n,s:n,s:d}",
                         "delta", g.delta, "head_speed", g.head_speed,
                         "head_rate", g.head_rate, "cells", (Py_ssize_t)g.cells,
                         "grading", g.grading, "H_design", g.H_design,
                         "first", g.first, "last", g.last,
                         "head_end", g.head_end,
                         "layer_cells", (Py_ssize_t)g.layer_cells,
                         "buffer", (Py_ssize_t)g.buffer, "cfl", g.cfl);
}

/* The dict of solver_geometry back into the struct.  0, or -1 with an
   exception set. */
static int
geometry_from_dict_impl(PyObject *d, ew_solver_geometry *g)
{
    static const char *const reals[] = {"delta", "grading", "H_design",
                                        "first", "last", "head_end", "cfl",
                                        "head_speed", "head_rate"};
    static const char *const counts[] = {"cells", "layer_cells", "buffer"};
    double *rv[9];
    size_t *cv[3];
    size_t k;

    rv[0] = &g->delta; rv[1] = &g->grading; rv[2] = &g->H_design;
    rv[3] = &g->first; rv[4] = &g->last; rv[5] = &g->head_end; rv[6] = &g->cfl;
    rv[7] = &g->head_speed; rv[8] = &g->head_rate;
    cv[0] = &g->cells; cv[1] = &g->layer_cells; cv[2] = &g->buffer;
    if (!PyDict_Check(d)) {
        PyErr_SetString(PyExc_TypeError, "geometry must be a dict of solver_geometry");
        return -1;
    }
    for (k = 0; k < 9; k++) {
        PyObject *v = PyDict_GetItemString(d, reals[k]);
        *rv[k] = (v == NULL) ? -1.0 : PyFloat_AsDouble(v);
        if (v == NULL || PyErr_Occurred())
            goto bad;
    }
    for (k = 0; k < 3; k++) {
        PyObject *v = PyDict_GetItemString(d, counts[k]);
        Py_ssize_t n = (v == NULL) ? -1 : PyLong_AsSsize_t(v);
        if (n < 0)
            goto bad;
        *cv[k] = (size_t)n;
    }
    return 0;
bad:
    if (!PyErr_Occurred())
        PyErr_SetString(PyExc_KeyError, "geometry: a field of solver_geometry is missing");
    return -1;
}

/* solver_head_cells(geometry, t), solver_cell_updates(geometry, t) */
static PyObject *
geometry_eval_impl(PyObject *args, double (*fn)(const ew_solver_geometry *, double))
{
    PyObject *d;
    ew_solver_geometry g;
    double t;

    if (!PyArg_ParseTuple(args, "Od", &d, &t) || geometry_from_dict_impl(d, &g) < 0)
        return NULL;
    return PyFloat_FromDouble(fn(&g, t));
}

static PyObject *
py_solver_head_cells(PyObject *self, PyObject *args)
{
    (void)self;
    return geometry_eval_impl(args, ew_solver_head_cells);
}

static PyObject *
py_solver_cell_updates(PyObject *self, PyObject *args)
{
    (void)self;
    return geometry_eval_impl(args, ew_solver_cell_updates);
}

static PyMethodDef solver_methods[] = {
    {"solve", (PyCFunction)(void (*)(void))py_solve,
     METH_VARARGS | METH_KEYWORDS,
     "solve(gamma, delta, t, *, cells, order, mesh, grading, cfl, limiter, "
     "riemann, dual_energy, t0, buffer, max_steps, monitor, interval) -> "
     "(frames, info)\n\n"
     "Run the finite-volume solver (no validation: use expwave.simulate).\n"
     "Options not given take the defaults of SOLVER_DEFAULTS."},
    {"solver_box", (PyCFunction)(void (*)(void))py_solver_box,
     METH_VARARGS | METH_KEYWORDS,
     "solver_box(rho, u, P, dh, *, gamma, delta, t, **options of solve)\n"
     "-> (rho, u, P, steps)\n\n"
     "The test geometry of the transport terms (ew_solver_box): n cells of\n"
     "mass dh between two reflecting walls, advanced to t[-1] without sink."},
    {"workspace_bytes", (PyCFunction)(void (*)(void))py_workspace_bytes,
     METH_VARARGS | METH_KEYWORDS,
     "workspace_bytes(cells, buffer, relaxing=False, navier_stokes=False,\n"
     "plate=False) -> (bytes, cells allocated)\n\n"
     "Memory the solver's workspace allocates at first, with the arrays the\n"
     "relaxing rotation and the Navier-Stokes transport add."},
    {"solver_check", (PyCFunction)(void (*)(void))py_solver_check,
     METH_VARARGS | METH_KEYWORDS,
     "solver_check(gamma, delta, t, **options of solve) -> None or str\n\n"
     "The name of the setting (a field of ew_solver_config, or 't') that\n"
     "the core refuses, None if it accepts the run (ew_solver_check)."},
    {"solver_geometry", (PyCFunction)(void (*)(void))py_solver_geometry,
     METH_VARARGS | METH_KEYWORDS,
     "solver_geometry(gamma, delta, t, **options of solve) -> dict\n\n"
     "The mesh of a run to t[-1] (ew_solver_geometry): delta, head_speed,\n"
     "head_rate (the head c(phi0) ln(1 + rate t)/rate), cells,\n"
     "grading (1 for a uniform mesh), H_design, first, last (cell masses),\n"
     "head_end (L of a layer, else inf), layer_cells, buffer, cfl.\n"
     "ValueError naming the field the core refuses."},
    {"solver_head_cells", py_solver_head_cells, METH_VARARGS,
     "solver_head_cells(geometry, t) -> float\n\n"
     "Index of the mesh face the exact head (12) has reached at t (the\n"
     "disturbed cells; the steps at cfl = 1), ew_solver_head_cells."},
    {"solver_cell_updates", py_solver_cell_updates, METH_VARARGS,
     "solver_cell_updates(geometry, t) -> float\n\n"
     "Estimated cell updates of a run to t, ew_solver_cell_updates."},
    {NULL, NULL, 0, NULL}
};

/* name -> value dict of an option enum */
static int
add_names_impl(PyObject *m, const char *attr, const char *const *names,
               int count)
{
    PyObject *d = PyDict_New();
    int k;

    if (d == NULL)
        return -1;
    for (k = 0; k < count; k++) {
        PyObject *v = PyLong_FromLong(k);
        if (v == NULL || PyDict_SetItemString(d, names[k], v) < 0) {
            Py_XDECREF(v);
            Py_DECREF(d);
            return -1;
        }
        Py_DECREF(v);
    }
    if (PyModule_AddObject(m, attr, d) < 0) {
        Py_DECREF(d);
        return -1;
    }
    return 0;
}

/* The transport models (SOLVER_TRANSPORTS), the limiter's default
   (SOLVER_TRANSPORT_LIMITER) and range (SOLVER_TRANSPORT_LIMITER_RANGE). */
static int
add_transport_impl(PyObject *m)
{
    static const char *const models[EW_SOLVER_TRANSPORT_COUNT] = {
        [EW_SOLVER_EULER] = "euler",
        [EW_SOLVER_NAVIER_STOKES] = "navier-stokes"};
    ew_solver_config c;

    ew_solver_config_init(&c, NAN, NAN);
    if (add_names_impl(m, "SOLVER_TRANSPORTS", models,
                       EW_SOLVER_TRANSPORT_COUNT) < 0)
        return -1;
    return (PyModule_AddObject(m, "SOLVER_TRANSPORT_LIMITER",
                               PyFloat_FromDouble(c.transport.limiter)) < 0
            || PyModule_AddObject(m, "SOLVER_TRANSPORT_LIMITER_RANGE",
                                  Py_BuildValue("(dd)",
                                                EW_SOLVER_TRANSPORT_LIMITER_MIN,
                                                HUGE_VAL)) < 0) ? -1 : 0;
}

/* The settings of the solver, from expwave.h and ew_solver_config_init:
   the Python layer derives its checks and defaults from them. */
static int
add_settings_impl(PyObject *m)
{
    static const char *const meshes[EW_MESH_COUNT] = {
        [EW_MESH_UNIFORM] = "uniform", [EW_MESH_GRADED] = "graded"};
    static const char *const limiters[EW_LIMITER_COUNT] = {
        [EW_LIMITER_MC] = "mc", [EW_LIMITER_MINMOD] = "minmod",
        [EW_LIMITER_VANLEER] = "vanleer"};
    static const char *const bottoms[EW_BOTTOM_COUNT] = {
        [EW_BOTTOM_WALL] = "wall", [EW_BOTTOM_VACUUM] = "vacuum",
        [EW_BOTTOM_PLATE] = "plate"};
    static const char *const initials[EW_INITIAL_COUNT] = {
        [EW_INITIAL_UNIFORM] = "uniform",
        [EW_INITIAL_HYDROSTATIC] = "hydrostatic",
        [EW_INITIAL_ISENTROPIC] = "isentropic"};
    static const char *const riemanns[EW_RIEMANN_COUNT] = {
        [EW_RIEMANN_ACOUSTIC] = "acoustic",
        [EW_RIEMANN_TWO_RAREFACTION] = "two-rarefaction"};
    static const char *const rotations[EW_ROTATION_COUNT] = {
        [EW_ROTATION_LOCKED] = "locked", [EW_ROTATION_RELAXING] = "relaxing"};
    ew_solver_config c;
    PyObject *d;

    ew_solver_config_init(&c, NAN, NAN);
    d = Py_BuildValue("{s:i,s:i,s:d,s:d,s:i,s:i,s:d,s:d,s:n,s:n,s:d,s:i,s:i,s:d}",
                      "order", c.order, "mesh", (int)c.mesh,
                      "grading", c.grading, "cfl", c.cfl,
                      "limiter", (int)c.limiter, "riemann", (int)c.riemann,
                      "dual_energy", c.dual_energy, "t0", c.t0,
                      "buffer", (Py_ssize_t)c.buffer,
                      "max_steps", (Py_ssize_t)c.max_steps,
                      "gravity", c.gravity, "initial", (int)c.initial,
                      "rotation", (int)c.rotation,
                      "rotation_relax", c.rotation_relax);
    if (d == NULL || PyModule_AddObject(m, "SOLVER_DEFAULTS", d) < 0) {
        Py_XDECREF(d);
        return -1;
    }
    if (add_names_impl(m, "SOLVER_MESHES", meshes, EW_MESH_COUNT) < 0
        || add_names_impl(m, "SOLVER_LIMITERS", limiters, EW_LIMITER_COUNT) < 0
        || add_names_impl(m, "SOLVER_RIEMANN", riemanns, EW_RIEMANN_COUNT) < 0
        || add_names_impl(m, "SOLVER_BOTTOMS", bottoms, EW_BOTTOM_COUNT) < 0
        || add_names_impl(m, "SOLVER_INITIALS", initials, EW_INITIAL_COUNT) < 0
        || add_names_impl(m, "SOLVER_ROTATIONS", rotations, EW_ROTATION_COUNT) < 0
        || add_transport_impl(m) < 0)
        return -1;
    return (PyModule_AddIntConstant(m, "SOLVER_MAX_CELLS",
                                    (long)EW_SOLVER_MAX_CELLS) < 0
            || PyModule_AddObject(m, "SOLVER_GRADING_RANGE",
                                  Py_BuildValue("(dd)", EW_SOLVER_GRADING_MIN,
                                                EW_SOLVER_GRADING_MAX)) < 0
            || PyModule_AddObject(m, "SOLVER_BUFFER_RANGE",
                                  Py_BuildValue("(ii)", EW_SOLVER_BUFFER_MIN,
                                                EW_SOLVER_BUFFER_MAX)) < 0
            || PyModule_AddObject(m, "SOLVER_MAX_LAYER",
                                  PyFloat_FromDouble(EW_SOLVER_MAX_LAYER)) < 0
            || PyModule_AddObject(m, "SOLVER_COLLAPSE_DENSITY",
                                  PyFloat_FromDouble(EW_SOLVER_COLLAPSE_DENSITY)) < 0
            || PyModule_AddObject(m, "SOLVER_PACKED_FRACTION",
                                  PyFloat_FromDouble(EW_SOLVER_PACKED_FRACTION)) < 0
            || PyModule_AddObject(m, "SOLVER_PLATE_MAX",
                                  PyFloat_FromDouble(EW_SOLVER_PLATE_MAX)) < 0
            || PyModule_AddIntConstant(m, "SOLVER_PLATE_STEPS",
                                       EW_SOLVER_PLATE_STEPS) < 0
            || PyModule_AddObject(m, "SOLVER_GRAVITY_RANGE",
                                  Py_BuildValue("(dd)", 0.0,
                                                EW_SOLVER_GRAVITY_MAX)) < 0
            || PyModule_AddObject(m, "SOLVER_DENSE_GRADING",
                                  PyFloat_FromDouble(EW_SOLVER_DENSE_GRADING)) < 0
            || PyModule_AddObject(m, "SOLVER_GRADED_TAU",
                                  PyFloat_FromDouble(EW_SOLVER_GRADED_TAU)) < 0
            || PyModule_AddObject(m, "SOLVER_RTOL_RANGE",
                                  Py_BuildValue("(dd)", EW_SOLVER_RTOL_MIN,
                                                EW_SOLVER_RTOL_MAX)) < 0
            || PyModule_AddObject(m, "SOLVER_RTOL_CELL_UPDATES",
                                  PyFloat_FromDouble(EW_SOLVER_RTOL_CELL_UPDATES)) < 0)
           ? -1 : 0;
}

int
ew_py_add_solver(PyObject *m)
{
    if (ew_py_add_methods(m, solver_methods) < 0)
        return -1;
    return add_settings_impl(m);
}
