/*
 * module.c -- expwave._core: module definition and shared binding helpers.
 */
#define EW_PY_MODULE_MAIN
#include "py/ew_py.h"
#include "py/dsmc_py.h"
int ew_py_add_md(PyObject *m);   /* md_py.c */
int ew_py_add_hybrid(PyObject *m);   /* hybrid_py.c */
int ew_py_add_rotation(PyObject *m);   /* rotation_py.c */

#include <gsl/gsl_errno.h>

/* The compiler and the flags that built the extension (the stored
   reference runs are bit-identical only on the build that made them);
   setup.py defines EW_PY_BUILD_FLAGS. */
#ifdef __VERSION__
#define EW_PY_COMPILER __VERSION__
#else
#define EW_PY_COMPILER "unknown"
#endif
#ifndef EW_PY_BUILD_FLAGS
#define EW_PY_BUILD_FLAGS "unknown"
#endif

/* The one mapping from ew_status to Python exceptions. */
static PyObject *
exception_of_impl(ew_status status)
{
    switch (status) {
    case EW_EDOM:
    case EW_EINVAL:    return PyExc_ValueError;
    case EW_ENOMEM:    return PyExc_MemoryError;
    case EW_ENONPHYS:  return PyExc_FloatingPointError;
    case EW_EINTR:     return PyExc_KeyboardInterrupt;
    case EW_SUCCESS:   return PyExc_SystemError;
    case EW_EMAXITER:
    case EW_ETOL:
    case EW_EFAILED:   return PyExc_RuntimeError;
    }
    return PyExc_RuntimeError;
}

PyObject *
ew_py_raise_detail(ew_status status, const char *what, const char *detail)
{
    if (status == EW_EINTR && PyErr_Occurred())
        return NULL;        /* the monitor's own exception (Ctrl-C) */
    if (status == EW_EINTR)
        PyErr_SetNone(PyExc_KeyboardInterrupt);
    else if (status == EW_SUCCESS)
        PyErr_Format(PyExc_SystemError, "%s: failure reported with success",
                     what);
    else
        PyErr_Format(exception_of_impl(status), "%s: %s", what,
                     detail != NULL ? detail : ew_strerror(status));
    return NULL;
}

PyObject *
ew_py_raise(ew_status status, const char *what)
{
    return ew_py_raise_detail(status, what, NULL);
}

/* NumPy's default type resolution; where it fails because an input does
   not cast to its loop's type (a str, None, a complex number), a TypeError
   that names the ufunc and the argument, taken from the signature that
   starts every doc of ew_py_add_ufunc: "name(arg0, arg1, ...) -> ...".
   Inputs are cast at most safely, as NumPy's default rule does, whatever
   casting NumPy passes for the outputs. */
static int
type_resolver_impl(PyUFuncObject *uf, NPY_CASTING casting, PyArrayObject **ops,
                   PyObject *type_tup, PyArray_Descr **out)
{
    const char *arg = uf->doc != NULL ? strchr(uf->doc, '(') : NULL;
    int i;

    if (PyUFunc_DefaultTypeResolver(uf, casting, ops, type_tup, out) == 0)
        return 0;
    if (arg == NULL || type_tup != NULL || !PyErr_ExceptionMatches(PyExc_TypeError))
        return -1;
    for (i = 0; i < uf->nin && *arg != ')' && *arg != '\0'; i++) {
        PyArray_Descr *want = PyArray_DescrFromType(uf->types[i]);
        size_t len;
        int ok;

        arg += strspn(arg + 1, " ") + 1;
        len = strcspn(arg, ",)");
        ok = want != NULL && PyArray_CanCastTypeTo(PyArray_DESCR(ops[i]), want,
                casting < NPY_SAFE_CASTING ? casting : NPY_SAFE_CASTING);
        Py_XDECREF(want);
        if (!ok) {
            PyObject *argname = PyUnicode_FromStringAndSize(arg, (Py_ssize_t)len);
            if (argname == NULL)
                return -1;
            PyErr_Clear();
            PyErr_Format(PyExc_TypeError, "%s: %U must be real (got dtype %S)",
                         uf->name, argname, (PyObject *)PyArray_DESCR(ops[i]));
            Py_DECREF(argname);
            return -1;
        }
        arg += len;
    }
    return -1;
}

int
ew_py_add_ufunc(PyObject *m, const char *name, PyUFuncGenericFunction loop,
                int nin, int nout, const char *types, const char *doc)
{
    /* NumPy keeps these three pointers for the lifetime of the ufunc, which
       is that of the process: they are allocated once per import. */
    PyUFuncGenericFunction *funcs;
    void **data;
    char *tcopy;
    PyObject *uf;
    size_t nt = (size_t)(nin + nout);

    funcs = PyMem_Calloc(1, sizeof(*funcs));
    data = PyMem_Calloc(1, sizeof(*data));
    tcopy = PyMem_Malloc(nt);
    if (funcs == NULL || data == NULL || tcopy == NULL) {
        PyMem_Free(funcs);
        PyMem_Free(data);
        PyMem_Free(tcopy);
        PyErr_NoMemory();
        return -1;
    }
    funcs[0] = loop;
    data[0] = NULL;
    memcpy(tcopy, types, nt);
    uf = PyUFunc_FromFuncAndData(funcs, data, tcopy, 1, nin, nout,
                                 PyUFunc_None, name, doc, 0);
    if (uf == NULL) {
        PyMem_Free(funcs);
        PyMem_Free(data);
        PyMem_Free(tcopy);
        return -1;
    }
    ((PyUFuncObject *)uf)->type_resolver = type_resolver_impl;
    if (PyModule_AddObject(m, name, uf) < 0) {
        Py_DECREF(uf);
        return -1;
    }
    return 0;
}

static PyObject *
py_strerror(PyObject *self, PyObject *arg)
{
    long code = PyLong_AsLong(arg);
    (void)self;
    if (code == -1 && PyErr_Occurred())
        return NULL;
    return PyUnicode_FromString(ew_strerror((ew_status)code));
}

/* raise_status(code, what): raise the exception of a failed status (the
   Python layer's status arrays); None for EW_SUCCESS. */
static PyObject *
py_raise_status(PyObject *self, PyObject *args)
{
    int code;
    const char *what;
    (void)self;
    if (!PyArg_ParseTuple(args, "is", &code, &what))
        return NULL;
    if (code == EW_SUCCESS)
        Py_RETURN_NONE;
    return ew_py_raise((ew_status)code, what);
}

#ifdef EW_FAULT_INJECTION
/* The test build's allocator (csrc/tests/fault/ew_fault.h). */
#include "tests/fault/ew_fault.h"

static PyObject *
py_fault_arm(PyObject *self, PyObject *arg)
{
    long n = PyLong_AsLong(arg);
    (void)self;
    if (n == -1 && PyErr_Occurred())
        return NULL;
    ew_fault_arm(n);
    Py_RETURN_NONE;
}

static PyObject *
py_fault_state(PyObject *self, PyObject *noarg)
{
    (void)self;
    (void)noarg;
    return Py_BuildValue("(lil)", ew_fault_calls(), ew_fault_fired(),
                         ew_fault_live());
}
#endif

static PyMethodDef core_methods[] = {
#ifdef EW_FAULT_INJECTION
    {"_fault_arm", py_fault_arm, METH_O,
     "_fault_arm(n) -> None\n\nFail the n-th allocation of the core from now "
     "on (0 disarms). Only in the EW_FAULT_INJECTION test build."},
    {"_fault_state", py_fault_state, METH_NOARGS,
     "_fault_state() -> (calls, fired, live)\n\nAllocations since the last "
     "_fault_arm, whether the armed one failed, blocks not yet freed."},
#endif
    {"raise_status", py_raise_status, METH_VARARGS,
     "raise_status(code, what) -> None\n\nRaise the exception of a failed "
     "ew_status (ValueError, MemoryError, FloatingPointError, RuntimeError, "
     "...); None for success."},
    {"strerror", py_strerror, METH_O,
     "strerror(code) -> str\n\nDescription of an ew_status code."},
    {NULL, NULL, 0, NULL}
};

/* STATUS_NAMES[code]: the enum constant's name, for messages. */
static PyObject *
status_names_impl(void)
{
    static const char *const names[] = {
        "EW_SUCCESS", "EW_EDOM", "EW_EINVAL", "EW_ENOMEM", "EW_EMAXITER",
        "EW_ETOL", "EW_ENONPHYS", "EW_EINTR", "EW_EFAILED"};
    typedef char count_check[sizeof names / sizeof names[0]
                             == (size_t)EW_EFAILED + 1 ? 1 : -1];
    (void)sizeof(count_check);
    return Py_BuildValue("(sssssssss)", names[0], names[1], names[2], names[3],
                         names[4], names[5], names[6], names[7], names[8]);
}

static struct PyModuleDef core_module = {
    PyModuleDef_HEAD_INIT, "expwave._core",
    "Compiled core of expwave (C library wrapped for NumPy). Use the\n"
    "functions of the expwave package; this module has no validation.",
    -1, core_methods, NULL, NULL, NULL, NULL
};

PyMODINIT_FUNC
PyInit__core(void)
{
    PyObject *m;

    /* GSL must report errors through status codes, never abort. */
    gsl_set_error_handler_off();

    import_array();
    import_umath();

    m = PyModule_Create(&core_module);
    if (m == NULL)
        return NULL;
    if (PyModule_AddStringConstant(m, "version", EW_VERSION) < 0
        || PyModule_AddStringConstant(m, "compiler", EW_PY_COMPILER) < 0
        || PyModule_AddStringConstant(m, "build_flags", EW_PY_BUILD_FLAGS) < 0
        || PyModule_AddObject(m, "GAMMA_MAX", PyFloat_FromDouble(EW_GAMMA_MAX)) < 0
        || PyModule_AddObject(m, "STATUS_NAMES", status_names_impl()) < 0
        || ew_py_add_coefficients(m) < 0
        || ew_py_add_transport(m) < 0
        || ew_py_add_rough(m) < 0
        || ew_py_add_rotation(m) < 0
        || ew_py_add_dense(m) < 0
        || ew_py_add_analytic(m) < 0
        || ew_py_add_solver(m) < 0
        || ew_py_add_dsmc(m) < 0
        || ew_py_add_md(m) < 0
        || ew_py_add_hybrid(m) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
