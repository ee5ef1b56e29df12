/*
 * md_py.c -- binding of the molecular dynamics (csrc/md/).
 *
 *   md_homogeneous(e, beta, kappa, phi, particles, T_tr0, theta0, t_c,
 *                  equilibrate, seed, t, max_collisions, check, monitor,
 *                  interval[, cluster_cell, state]) -> dict of arrays, one
 *                  entry per output time, and box, cluster_cells, seconds;
 *                  with state true also "state": {"r", "v", "W"}, (N, 3)
 *                  arrays of ew_md_get_state at the last output time
 *   md_bytes(particles, phi) -> bytes of the workspace
 *   md_column(e, beta, kappa, phi, particles, width, geometry, T_tr0,
 *             theta0, t_c, equilibrate, seed, t, bin_particles, brute,
 *             check, max_collisions, monitor, interval[, cluster_cell,
 *             gravity, plate_amplitude, plate_frequency, wall_restitution])
 *       -> list of frame dicts, one per output time, with the keys of
 *          _core.dsmc_run's frames (units of (7)) plus elastic, events,
 *          min_distance (check 1: over neighbour cells, 2: over every
 *          pair; NaN for 0), grid_low and kicks
 *   md_column_bytes(particles, phi, width, geometry, t_end, T_tr0,
 *                   bin_particles[, plate_amplitude, plate_frequency])
 *       -> bytes of the column's workspace
 *   MD_DEFAULTS, MD_LIMITS, MD_BOTTOMS   the settings of ew_md.h
 *
 * No validation here beyond what keeps the C call safe: expwave.md checks
 * the arguments.  The GIL is released around ew_md_init and every
 * ew_md_advance; the monitor (run_py.c) takes it back every `interval`
 * seconds to check for Ctrl-C and call monitor(t, collisions).
 */
#include "py/ew_py.h"

#include <time.h>

int ew_py_add_md(PyObject *m);

/* The frame columns, in the order of md_record_impl. */
enum { MD_T, MD_TTR, MD_TROT, MD_A2, MD_ENERGY, MD_P, MD_Z, MD_INTERVAL,
       MD_DMIN, MD_COLL, MD_ELASTIC, MD_EVENTS, MD_PAIRS, MD_PNORMAL, MD_PSPEED,
       MD_PTANG, MD_PCM, MD_CLUSTER, MD_NCOL };
static const char *const md_names[MD_NCOL] = {
    "t", "T_tr", "T_rot", "a2", "energy", "pressure", "Z", "interval",
    "min_distance", "collisions", "elastic", "events", "pair_collisions",
    "pair_normal", "pair_speed", "pair_tangential", "pair_cm", "cluster"};

static void
md_record_impl(const ew_md_frame *f, double dmin, double *row)
{
    row[MD_T] = f->t;
    row[MD_TTR] = f->T_tr;
    row[MD_TROT] = f->T_rot;
    row[MD_A2] = f->a2;
    row[MD_ENERGY] = f->energy;
    row[MD_P] = f->pressure;
    row[MD_Z] = f->Z;
    row[MD_INTERVAL] = f->interval;
    row[MD_DMIN] = dmin;
    row[MD_COLL] = (double)f->collisions;
    row[MD_ELASTIC] = (double)f->elastic;
    row[MD_EVENTS] = (double)f->events;
    row[MD_PAIRS] = (double)f->pair_collisions;
    row[MD_PNORMAL] = f->pair_normal;
    row[MD_PSPEED] = f->pair_speed;
    row[MD_PTANG] = f->pair_tangential;
    row[MD_PCM] = f->pair_cm;
    row[MD_CLUSTER] = f->cluster;
}

/* alloc, init, then advance to each t[k] with a frame; rows[k * MD_NCOL];
   state NULL, or 9 N doubles filled with r, v, W (ew_md_get_state) at the
   last output.  Runs without the GIL. */
static ew_status
md_run_impl(const ew_md_config *c, const double *t, size_t nt, int check,
            double *rows, double *box, size_t *cells, double *t_stop, double *state)
{
    ew_status st;
    ew_md_workspace *w = ew_md_alloc(c, &st);
    ew_md_frame f;
    size_t k;
    f.box = NAN;
    f.cluster_cells = 0;
    if (w == NULL)
        return st;
    st = ew_md_init(w);
    if (st == EW_SUCCESS)
        st = ew_md_get_frame(w, &f);       /* starts the first interval */
    for (k = 0; k < nt && st == EW_SUCCESS; k++) {
        double dmin = NAN;
        st = ew_md_advance(w, t[k]);
        if (st == EW_SUCCESS)
            st = ew_md_get_frame(w, &f);
        if (st == EW_SUCCESS && check)
            st = ew_md_min_distance(w, &dmin);
        if (st == EW_SUCCESS)
            md_record_impl(&f, dmin, rows + k * MD_NCOL);
    }
    if (st == EW_SUCCESS && state != NULL)
        st = ew_md_get_state(w, c->particles, state, state + 3 * c->particles,
                             state + 6 * c->particles);
    *box = f.box;
    *cells = f.cluster_cells;
    if (st == EW_EMAXITER && ew_md_get_frame(w, &f) == EW_SUCCESS)
        *t_stop = f.t;                       /* where the collisions ran out */
    ew_md_free(w);
    return st;
}

static PyObject *
md_result_impl(const double *rows, size_t nt, double box, size_t cells, double seconds)
{
    PyObject *d = PyDict_New();
    npy_intp dims[1] = {(npy_intp)nt};
    int j;
    size_t k;
    if (d == NULL)
        return NULL;
    for (j = 0; j < MD_NCOL; j++) {
        PyObject *a = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
        if (a != NULL)
            for (k = 0; k < nt; k++)
                ((double *)PyArray_DATA((PyArrayObject *)a))[k] = rows[k * MD_NCOL + j];
        if (ew_py_set_item(d, md_names[j], a) < 0) {
            Py_DECREF(d);
            return NULL;
        }
    }
    if (ew_py_set_item(d, "box", PyFloat_FromDouble(box)) < 0
        || ew_py_set_item(d, "cluster_cells", PyLong_FromSize_t(cells)) < 0
        || ew_py_set_item(d, "seconds", PyFloat_FromDouble(seconds)) < 0) {
        Py_DECREF(d);
        return NULL;
    }
    return d;
}

/* {"r", "v", "W"}: (n, 3) copies of the three blocks of state. */
static PyObject *
md_state_impl(const double *state, size_t n)
{
    static const char *const names[3] = {"r", "v", "W"};
    PyObject *d = PyDict_New();
    npy_intp dims[2] = {(npy_intp)n, 3};
    int j;
    if (d == NULL)
        return NULL;
    for (j = 0; j < 3; j++) {
        PyObject *a = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
        if (a != NULL)
            memcpy(PyArray_DATA((PyArrayObject *)a), state + 3 * n * (size_t)j,
                   3 * n * sizeof(double));
        if (ew_py_set_item(d, names[j], a) < 0) {
            Py_DECREF(d);
            return NULL;
        }
    }
    return d;
}

/* The exception of a failed box run (st not EW_SUCCESS). */
static void
md_raise_impl(ew_status st, Py_ssize_t maxc, double t_stop, double t_end)
{
    if (st == EW_EMAXITER) {
        char msg[200];           /* PyErr_Format has no %g */
        snprintf(msg, sizeof msg, "md_homogeneous: max_collisions = %zd reached at t = "
                 "%.6g of %.6g (inelastic collapse? raise t_c)", (size_t)maxc, t_stop,
                 t_end);
        PyErr_SetString(PyExc_RuntimeError, msg);
    }
    else if (st == EW_EDOM)
        ew_py_raise_detail(st, "md_homogeneous", "the configuration is out of range "
                           "(for phi above the random addition limit: the FCC "
                           "lattice of this many particles does not fit; use "
                           "more particles or a lower solid_fraction)");
    else if (!(st == EW_EINTR && PyErr_Occurred()))
        ew_py_raise(st, "md_homogeneous");
}

static PyObject *
py_md_homogeneous(PyObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"e", "beta", "kappa", "phi", "particles", "T_tr0",
                             "theta0", "t_c", "equilibrate", "seed", "t",
                             "max_collisions", "check", "monitor", "interval",
                             "cluster_cell", "state", NULL};
    ew_md_config c;
    Py_ssize_t n, eq, maxc;
    PyObject *seed_obj, *t_obj, *monitor, *res = NULL;
    PyArrayObject *t_arr;
    ew_py_run_ctx ctx;
    ew_status st;
    int check, want_state = 0;
    double *rows, *state = NULL, box = NAN, t0, t_stop = NAN, t_end;
    size_t nt, cells = 0;
    (void)self;

    ew_md_config_init(&c);
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "ddddndddnOOnpOd|dp", kwlist, &c.e,
                                     &c.beta, &c.kappa, &c.phi, &n, &c.T_tr0,
                                     &c.theta0, &c.t_c, &eq, &seed_obj, &t_obj, &maxc,
                                     &check, &monitor, &ctx.interval, &c.cluster_cell,
                                     &want_state))
        return NULL;
    if (n < 0 || eq < 0 || maxc < 0) {
        PyErr_SetString(PyExc_ValueError, "md_homogeneous: negative count");
        return NULL;
    }
    if (monitor != Py_None && !PyCallable_Check(monitor)) {
        PyErr_SetString(PyExc_TypeError, "md_homogeneous: monitor must be callable or None");
        return NULL;
    }
    if (ew_py_seed_words(seed_obj, c.seed, "md_homogeneous") < 0)
        return NULL;
    c.particles = (size_t)n;
    c.equilibrate = (size_t)eq;
    c.max_collisions = (size_t)maxc;
    t_arr = (PyArrayObject *)PyArray_FROMANY(t_obj, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (t_arr == NULL)
        return NULL;
    nt = (size_t)PyArray_DIM(t_arr, 0);
    t_end = nt > 0 ? ((const double *)PyArray_DATA(t_arr))[nt - 1] : 0.0;
    rows = PyMem_Calloc(nt * MD_NCOL + 1, sizeof(double));
    if (want_state)
        state = PyMem_Calloc(9 * c.particles + 1, sizeof(double));
    if (rows == NULL || (want_state && state == NULL)) {
        Py_DECREF(t_arr);
        PyMem_Free(rows);
        PyMem_Free(state);
        return PyErr_NoMemory();
    }
    ctx.frames = NULL;
    ctx.monitor = monitor;
    ctx.last = t0 = ew_py_monotonic();
    c.monitor = ew_py_monitor;
    c.monitor_ctx = &ctx;
    c.monitor_work = 1u << 16;
    Py_BEGIN_ALLOW_THREADS
    st = md_run_impl(&c, (const double *)PyArray_DATA(t_arr), nt, check, rows, &box, &cells,
                     &t_stop, state);
    Py_END_ALLOW_THREADS
    Py_DECREF(t_arr);
    if (st == EW_SUCCESS) {
        res = md_result_impl(rows, nt, box, cells, ew_py_monotonic() - t0);
        if (res != NULL && state != NULL
            && ew_py_set_item(res, "state", md_state_impl(state, c.particles)) < 0)
            Py_CLEAR(res);
    }
    else
        md_raise_impl(st, maxc, t_stop, t_end);
    PyMem_Free(rows);
    PyMem_Free(state);
    return res;
}

static PyObject *
py_md_bytes(PyObject *self, PyObject *args)
{
    Py_ssize_t n;
    ew_md_config c;
    (void)self;
    ew_md_config_init(&c);
    if (!PyArg_ParseTuple(args, "nd", &n, &c.phi))
        return NULL;
    if (n < 0) {
        PyErr_SetString(PyExc_ValueError, "md_bytes: negative count");
        return NULL;
    }
    c.particles = (size_t)n;
    return PyLong_FromSize_t(ew_md_bytes(&c));
}

/* ---- the column ------------------------------------------------------- */
static double
md_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The frame as a dict appended to ctx->frames (takes the GIL); nonzero
   with an exception on failure. */
static int
md_column_output_impl(const ew_md_column_frame *f, double dmin, double seconds,
                      ew_py_run_ctx *ctx)
{
    PyGILState_STATE g = PyGILState_Ensure();
    PyObject *d = PyDict_New();
    size_t n = f->nbins;
    int bad = (d == NULL);
    if (!bad)
        bad = ew_py_set_item(d, "t", PyFloat_FromDouble(f->t)) < 0
           || ew_py_set_item(d, "h", ew_py_copy_array(f->h, n)) < 0
           || ew_py_set_item(d, "dh", ew_py_copy_array(f->dh, n)) < 0
           || ew_py_set_item(d, "X", ew_py_copy_array(f->X, n)) < 0
           || ew_py_set_item(d, "rho", ew_py_copy_array(f->rho, n)) < 0
           || ew_py_set_item(d, "u", ew_py_copy_array(f->u, n)) < 0
           || ew_py_set_item(d, "T_xx", ew_py_copy_array(f->T_xx, n)) < 0
           || ew_py_set_item(d, "T_tr", ew_py_copy_array(f->T_tr, n)) < 0
           || ew_py_set_item(d, "T_rot", ew_py_copy_array(f->T_rot, n)) < 0
           || ew_py_set_item(d, "kinetic", PyFloat_FromDouble(f->kinetic)) < 0
           || ew_py_set_item(d, "kinetic_naive", PyFloat_FromDouble(f->kinetic_naive)) < 0
           || ew_py_set_item(d, "momentum", PyFloat_FromDouble(f->momentum)) < 0
           || ew_py_set_item(d, "kinetic_total", PyFloat_FromDouble(f->kinetic_total)) < 0
           || ew_py_set_item(d, "dissipated", PyFloat_FromDouble(f->dissipated)) < 0
           || ew_py_set_item(d, "wall_impulse", PyFloat_FromDouble(f->wall_impulse)) < 0
           || ew_py_set_item(d, "front", PyFloat_FromDouble(f->front)) < 0
           || ew_py_set_item(d, "potential", PyFloat_FromDouble(f->potential)) < 0
           || ew_py_set_item(d, "injected", PyFloat_FromDouble(f->injected)) < 0
           || ew_py_set_item(d, "kicks", PyLong_FromSize_t(f->kicks)) < 0
           || ew_py_set_item(d, "collisions", PyLong_FromSize_t(f->collisions)) < 0
           || ew_py_set_item(d, "elastic", PyLong_FromSize_t(f->elastic)) < 0
           || ew_py_set_item(d, "events", PyLong_FromSize_t(f->events)) < 0
           || ew_py_set_item(d, "min_distance", PyFloat_FromDouble(dmin)) < 0
           || ew_py_set_item(d, "grid_low", PyFloat_FromDouble(f->grid_low)) < 0
           || ew_py_set_item(d, "pair_collisions", PyLong_FromSize_t(f->pair_collisions)) < 0
           || ew_py_set_item(d, "pair_normal", PyFloat_FromDouble(f->pair_normal)) < 0
           || ew_py_set_item(d, "pair_speed", PyFloat_FromDouble(f->pair_speed)) < 0
           || ew_py_set_item(d, "cluster", ew_py_copy_array(f->cluster, n)) < 0
           || ew_py_set_item(d, "cluster_mean", PyFloat_FromDouble(f->cluster_mean)) < 0
           || ew_py_set_item(d, "cluster_cells", PyLong_FromSize_t(f->cluster_cells)) < 0
           || ew_py_set_item(d, "seconds", PyFloat_FromDouble(seconds)) < 0
           || ew_py_set_item(d, "t_sort", PyFloat_FromDouble(0.0)) < 0
           || ew_py_set_item(d, "t_gather", PyFloat_FromDouble(0.0)) < 0
           || ew_py_set_item(d, "t_cells", PyFloat_FromDouble(0.0)) < 0
           || ew_py_set_item(d, "t_collide", PyFloat_FromDouble(0.0)) < 0
           || ew_py_set_item(d, "t_move", PyFloat_FromDouble(seconds)) < 0
           || PyList_Append(ctx->frames, d) < 0;
    Py_XDECREF(d);
    PyGILState_Release(g);
    return bad;
}

/* alloc, init, then advance to each t[k] and output its frame; without
   the GIL (the output takes it). */
static ew_status
md_column_run_impl(const ew_md_config *c, const double *t, size_t nt, int check,
                   ew_py_run_ctx *ctx, double *t_stop)
{
    ew_status st;
    ew_md_column_frame f;
    double cpu0 = md_cpu_seconds();
    ew_md_workspace *w = ew_md_alloc(c, &st);
    size_t k;
    if (w == NULL)
        return st;
    st = ew_md_init(w);
    for (k = 0; k < nt && st == EW_SUCCESS; k++) {
        double dmin = NAN;
        st = ew_md_advance(w, t[k]);
        if (st == EW_SUCCESS)
            st = ew_md_get_column_frame(w, &f);
        if (st == EW_SUCCESS && check)
            st = check == 2 ? ew_md_min_distance_all(w, &dmin) : ew_md_min_distance(w, &dmin);
        if (st == EW_SUCCESS && md_column_output_impl(&f, dmin, md_cpu_seconds() - cpu0, ctx))
            st = EW_EINTR;
    }
    if (st == EW_EMAXITER && ew_md_get_column_frame(w, &f) == EW_SUCCESS)
        *t_stop = f.t;                       /* where the collisions ran out */
    ew_md_free(w);
    return st;
}

static PyObject *
md_column_raise_impl(ew_status st, Py_ssize_t maxc, double t_stop, double t_end)
{
    if (st == EW_EINTR && PyErr_Occurred())
        return NULL;
    if (st == EW_EMAXITER) {
        char msg[200];           /* PyErr_Format has no %g */
        snprintf(msg, sizeof msg, "md_column: max_collisions = %zd reached at t = %.6g "
                 "of %.6g (inelastic collapse? raise t_c)", (size_t)maxc, t_stop, t_end);
        PyErr_SetString(PyExc_RuntimeError, msg);
        return NULL;
    }
    if (st == EW_EFAILED)
        return ew_py_raise_detail(st, "md_column", "random sequential addition jammed "
                                  "(solid_fraction too high for this column), or a "
                                  "plate contact search did not converge");
    return ew_py_raise(st, "md_column");
}

static PyObject *
py_md_column(PyObject *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"e", "beta", "kappa", "phi", "particles", "width", "geometry",
                             "T_tr0", "theta0", "t_c", "equilibrate", "seed", "t",
                             "bin_particles", "brute", "check", "max_collisions",
                             "monitor", "interval", "cluster_cell", "gravity",
                             "plate_amplitude", "plate_frequency", "wall_restitution",
                             NULL};
    ew_md_config c;
    Py_ssize_t n, eq, nb, maxc;
    int geometry, brute, check;
    PyObject *seed_obj, *t_obj, *monitor;
    PyArrayObject *t_arr;
    ew_py_run_ctx ctx;
    ew_status st;
    size_t nt;
    double t_stop = NAN;
    (void)self;
    ew_md_config_init(&c);
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "ddddndidddnOOnpinOd|ddddd", kwlist, &c.e,
                                     &c.beta, &c.kappa, &c.phi, &n, &c.width, &geometry,
                                     &c.T_tr0, &c.theta0, &c.t_c, &eq, &seed_obj, &t_obj,
                                     &nb, &brute, &check, &maxc, &monitor, &ctx.interval,
                                     &c.cluster_cell, &c.gravity, &c.plate_amplitude,
                                     &c.plate_frequency, &c.wall_restitution))
        return NULL;
    if (n < 0 || eq < 0 || nb < 0 || maxc < 0 || geometry <= EW_MD_BOX
        || geometry >= EW_MD_GEOMETRY_COUNT) {
        PyErr_SetString(PyExc_ValueError, "md_column: negative count or unknown geometry");
        return NULL;
    }
    if (monitor != Py_None && !PyCallable_Check(monitor)) {
        PyErr_SetString(PyExc_TypeError, "md_column: monitor must be callable or None");
        return NULL;
    }
    if (ew_py_seed_words(seed_obj, c.seed, "md_column") < 0)
        return NULL;
    c.particles = (size_t)n;
    c.equilibrate = (size_t)eq;
    c.bin_particles = (size_t)nb;
    c.max_collisions = (size_t)maxc;
    c.geometry = (ew_md_geometry)geometry;
    c.brute = brute;
    t_arr = (PyArrayObject *)PyArray_FROMANY(t_obj, NPY_DOUBLE, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (t_arr == NULL)
        return NULL;
    nt = (size_t)PyArray_DIM(t_arr, 0);
    c.t_end = nt > 0 ? ((const double *)PyArray_DATA(t_arr))[nt - 1] : 0.0;
    ctx.frames = PyList_New(0);
    if (ctx.frames == NULL) {
        Py_DECREF(t_arr);
        return NULL;
    }
    ctx.monitor = monitor;
    ctx.last = ew_py_monotonic();
    c.monitor = ew_py_monitor;
    c.monitor_ctx = &ctx;
    c.monitor_work = 1u << 16;
    Py_BEGIN_ALLOW_THREADS
    st = md_column_run_impl(&c, (const double *)PyArray_DATA(t_arr), nt, check, &ctx,
                            &t_stop);
    Py_END_ALLOW_THREADS
    Py_DECREF(t_arr);
    if (st == EW_SUCCESS)
        return ctx.frames;
    Py_DECREF(ctx.frames);
    return md_column_raise_impl(st, maxc, t_stop, c.t_end);
}

static PyObject *
py_md_column_bytes(PyObject *self, PyObject *args)
{
    Py_ssize_t n, nb;
    int geometry;
    ew_md_config c;
    (void)self;
    ew_md_config_init(&c);
    if (!PyArg_ParseTuple(args, "nddiddn|dd", &n, &c.phi, &c.width, &geometry, &c.t_end,
                          &c.T_tr0, &nb, &c.plate_amplitude, &c.plate_frequency))
        return NULL;
    if (n < 0 || nb < 0 || geometry <= EW_MD_BOX || geometry >= EW_MD_GEOMETRY_COUNT) {
        PyErr_SetString(PyExc_ValueError, "md_column_bytes: negative count or unknown geometry");
        return NULL;
    }
    c.particles = (size_t)n;
    c.bin_particles = (size_t)nb;
    c.geometry = (ew_md_geometry)geometry;
    return PyLong_FromSize_t(ew_md_bytes(&c));
}

static PyMethodDef md_methods[] = {
    {"md_homogeneous", (PyCFunction)(void (*)(void))py_md_homogeneous,
     METH_VARARGS | METH_KEYWORDS,
     "md_homogeneous(...) -> dict of arrays (no validation: use expwave.md_homogeneous)."},
    {"md_bytes", py_md_bytes, METH_VARARGS,
     "md_bytes(particles, phi) -> bytes the workspace allocates."},
    {"md_column", (PyCFunction)(void (*)(void))py_md_column, METH_VARARGS | METH_KEYWORDS,
     "md_column(...) -> list of frame dicts (no validation: use expwave.md)."},
    {"md_column_bytes", py_md_column_bytes, METH_VARARGS,
     "md_column_bytes(particles, phi, width, geometry, t_end, T_tr0, bin_particles) "
     "-> bytes the column's workspace allocates, its grown grid included."},
    {NULL, NULL, 0, NULL}
};

/* The defaults and limits of ew_md.h and ew_md_config_init. */
static int
add_settings_impl(PyObject *m)
{
    ew_md_config c;
    PyObject *d;
    ew_md_config_init(&c);
    d = Py_BuildValue("{s:n,s:d,s:d,s:d,s:d,s:n,s:d,s:n,s:d,s:d,s:d}",
                      "particles", (Py_ssize_t)c.particles, "T_tr0", c.T_tr0,
                      "theta0", c.theta0, "t_c", c.t_c, "solid_fraction", c.phi,
                      "equilibrate", (Py_ssize_t)c.equilibrate, "width", c.width,
                      "bin_particles", (Py_ssize_t)c.bin_particles,
                      "cluster_cell", c.cluster_cell, "gravity", c.gravity,
                      "wall_restitution", c.wall_restitution);
    if (d == NULL || PyModule_AddObject(m, "MD_DEFAULTS", d) < 0) {
        Py_XDECREF(d);
        return -1;
    }
    d = Py_BuildValue("{s:(nn),s:d,s:d,s:d,s:n,s:d,s:(dd),s:d,s:d,s:d,s:(dd),s:n,s:(dd),"
                      "s:(dd),s:(dd),s:(dd),s:(dd)}",
                      "particles", (Py_ssize_t)EW_MD_PARTICLES_MIN,
                      (Py_ssize_t)EW_MD_PARTICLES_MAX,
                      "solid_fraction_min", EW_MD_PHI_MIN,
                      "solid_fraction_max", EW_MD_PHI_MAX,
                      "rsa_max", EW_MD_RSA_MAX,
                      "equilibrate_max", (Py_ssize_t)EW_MD_EQUILIBRATE_MAX,
                      "t_c_max", EW_MD_TC_MAX,
                      "scale", EW_MD_SCALE_MIN, EW_MD_SCALE_MAX,
                      "theta0_max", EW_MD_THETA_MAX,
                      "kappa_min", EW_DSMC_KAPPA_MIN, "kappa_max", EW_KAPPA_MAX,
                      "width", EW_MD_WIDTH_MIN, EW_MD_WIDTH_MAX,
                      "bin_particles_min", (Py_ssize_t)EW_MD_BIN_MIN,
                      "cluster_cell", EW_MD_CLUSTER_CELL_MIN, EW_MD_CLUSTER_CELL_MAX,
                      "gravity", 0.0, EW_MD_GRAVITY_MAX,
                      "plate_amplitude", 0.0, EW_MD_PLATE_MAX,
                      "plate_frequency", 0.0, EW_MD_PLATE_MAX,
                      "wall_restitution", 0.0, 1.0);
    if (d == NULL || PyModule_AddObject(m, "MD_LIMITS", d) < 0) {
        Py_XDECREF(d);
        return -1;
    }
    d = Py_BuildValue("{s:i,s:i,s:i}", "wall", (int)EW_MD_WALL, "vacuum", (int)EW_MD_VACUUM,
                      "plate", (int)EW_MD_PLATE);
    if (d == NULL || PyModule_AddObject(m, "MD_BOTTOMS", d) < 0) {
        Py_XDECREF(d);
        return -1;
    }
    return 0;
}

int
ew_py_add_md(PyObject *m)
{
    if (ew_py_add_methods(m, md_methods) < 0)
        return -1;
    return add_settings_impl(m);
}
