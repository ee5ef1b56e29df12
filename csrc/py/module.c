/*
 * module.c -- expwave._core: module definition and shared binding helpers.
 */
#define EW_PY_MODULE_MAIN
#include "ew_py.h"
#include "dsmc_py.h"

#include <gsl/gsl_errno.h>

PyObject *
ew_py_raise(ew_status status, const char *what)
{
    switch (status) {
    case EW_SUCCESS:
        PyErr_Format(PyExc_SystemError, "%s: failure reported with success",
                     what);
        break;
    case EW_EDOM:
    case EW_EINVAL:
        PyErr_Format(PyExc_ValueError, "%s: %s", what, ew_strerror(status));
        break;
    case EW_ENOMEM:
        PyErr_Format(PyExc_MemoryError, "%s: %s", what, ew_strerror(status));
        break;
    case EW_EINTR:
        if (!PyErr_Occurred())
            PyErr_SetNone(PyExc_KeyboardInterrupt);
        break;
    default:
        PyErr_Format(PyExc_RuntimeError, "%s: %s", what, ew_strerror(status));
        break;
    }
    return NULL;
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

static PyMethodDef core_methods[] = {
    {"strerror", py_strerror, METH_O,
     "strerror(code) -> str\n\nDescription of an ew_status code."},
    {NULL, NULL, 0, NULL}
};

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
        || ew_py_add_coefficients(m) < 0
        || ew_py_add_analytic(m) < 0
        || ew_py_add_solver(m) < 0
        || ew_py_add_dsmc(m) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
