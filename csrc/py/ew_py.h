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

/* Registration of each part; 0 on success, -1 with an exception set. */
int ew_py_add_coefficients(PyObject *m);
int ew_py_add_analytic(PyObject *m);
int ew_py_add_solver(PyObject *m);

#endif /* EW_PY_H */
