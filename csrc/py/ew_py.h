/*
 * ew_py.h -- internal header of the CPython binding (expwave._core).
 *
 * The binding is split by the part of the core it wraps; each part adds
 * its objects to the module through one ew_py_add_* function called from
 * module.c.  Only module.c imports the NumPy C API tables; every other
 * translation unit sees them through the unique symbols below.
 */
#ifndef EW_PY_H
#define EW_PY_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL ew_ARRAY_API
#define PY_UFUNC_UNIQUE_SYMBOL ew_UFUNC_API
#ifndef EW_PY_MODULE_MAIN
#define NO_IMPORT_ARRAY
#define NO_IMPORT_UFUNC
#endif
#include <numpy/arrayobject.h>
#include <numpy/ufuncobject.h>

#include "expwave.h"

/* Set the Python exception of a failed status and return NULL: ValueError
   for EW_EDOM and EW_EINVAL, MemoryError, FloatingPointError for
   EW_ENONPHYS, KeyboardInterrupt for EW_EINTR when no other exception is
   set, RuntimeError otherwise (module.c holds the one mapping).  The
   message is "what: detail", detail defaulting to ew_strerror(status). */
PyObject *ew_py_raise(ew_status status, const char *what);
PyObject *ew_py_raise_detail(ew_status status, const char *what,
                             const char *detail);

/* Create a ufunc with a single float64 loop and add it to module m.
   Returns 0 on success, -1 with an exception set. */
int ew_py_add_ufunc(PyObject *m, const char *name, PyUFuncGenericFunction loop,
                    int nin, int nout, const char *types, const char *doc);

/* The context of a long C loop run without the GIL (run_py.c): the frames
   collected so far (a list, or a dict of lists), the user's monitor (callable or None), and how often
   (seconds) ew_py_monitor takes the GIL to check for Ctrl-C and call it. */
typedef struct {
    PyObject *frames;
    PyObject *monitor;
    double interval, last;
} ew_py_run_ctx;

/* Seconds of CLOCK_MONOTONIC. */
double ew_py_monotonic(void);
/* The loop's monitor (vctx an ew_py_run_ctx): nonzero to stop, with the
   Python exception (KeyboardInterrupt or the monitor's own) set. */
int ew_py_monitor(double t, size_t count, void *vctx);
/* A new float64 array holding a copy of x[0..n); NULL with an exception. */
PyObject *ew_py_copy_array(const double *x, size_t n);
/* d[key] = v, stealing v; -1 (with an exception) for v == NULL or failure. */
int ew_py_set_item(PyObject *d, const char *key, PyObject *v);
/* The 4 words of a generator state from a sequence of integers; -1 with an
   exception naming *what* otherwise. */
int ew_py_seed_words(PyObject *obj, uint64_t seed[4], const char *what);
/* Every function of the NULL-terminated table defs into module m; -1 with an
   exception on failure. */
int ew_py_add_methods(PyObject *m, PyMethodDef *defs);

/* Registration of each part; 0 on success, -1 with an exception set. */
int ew_py_add_coefficients(PyObject *m);
int ew_py_add_analytic(PyObject *m);
int ew_py_add_solver(PyObject *m);
int ew_py_add_transport(PyObject *m);
int ew_py_add_rough(PyObject *m);
int ew_py_add_dense(PyObject *m);

/* The mode of expwave.errstate: 2 raise, 1 ignore, 0 warn (analytic_py.c).
   GIL held. */
int ew_py_errstate_mode(void);

#endif /* EW_PY_H */
