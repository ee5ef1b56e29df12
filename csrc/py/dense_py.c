/*
 * dense_py.c -- ufuncs over the dense (Enskog) gas, csrc/closure/dense.c.
 *
 *   g0(phi, form) -> g_0
 *   dense_eos(phi, T, e, gamma, form) -> (P, c, sink)
 *   dense_isentrope(phi0, rho, e, gamma, form) -> T/T_0
 *   dense_escape_speed(phi0, e, gamma, form) -> (value, abserr, status)
 *   dense_rarefaction(xi, phi0, e, gamma, form) -> (rho, u, P, status)
 *
 * form is the code of an ew_g0_form (G0_FORMS maps the names to it).  The
 * first three follow the NaN convention of analytic_py.c: out-of-domain
 * input gives NaN and FE_INVALID, and under expwave.errstate(invalid=
 * "raise") a ValueError naming the argument and its domain.  The last two
 * return a status; the Python layer validates and raises before and after.
 * Constants: SOLID_FRACTION_MAX, PHI_RCP, PHI_FREEZING, G0_FORMS.
 * Functions of the shock tube (solver/eos_riemann.c): dense_riemann (the
 * exact solution) and dense_tube_run (the solver's scheme on it, a test
 * entry point).
 */
#include "py/ew_py.h"

#include <fenv.h>
#include <math.h>
#include <string.h>

typedef struct {
    const char *name;
    double lo, hi;            /* [lo, hi) or [lo, hi] (hi_open)            */
    int lo_open, hi_open;
    const char *range;
} dense_arg;

typedef struct {
    const char *ufunc;
    int nin, nout;
    dense_arg arg[5];
} dense_domain;

#define D_PHI(n) {n, 0.0, EW_SOLID_FRACTION_MAX, 0, 1, "[0, 0.64)"}
#define D_FORM {"form", 0.0, EW_G0_COUNT - 1.0, 0, 0, "{0, 1} (a code of G0_FORMS)"}
#define D_E {"e", 0.0, 1.0, 1, 0, "(0, 1]"}
#define D_G {"gamma", 1.0, EW_GAMMA_MAX, 1, 0, "(1, 5/3]"}

static const dense_domain DOM_g0 = {"g0", 2, 1, {D_PHI("phi"), D_FORM}};
static const dense_domain DOM_eos = {"dense_eos", 5, 3,
    {D_PHI("phi"), {"T", 0.0, INFINITY, 0, 1, "[0, inf) (finite)"}, D_E, D_G, D_FORM}};
static const dense_domain DOM_isentrope = {"dense_isentrope", 5, 1,
    {D_PHI("phi0"), {"rho", 0.0, 1.0, 0, 0, "[0, 1]"}, D_E, D_G, D_FORM}};

static int
arg_ok_impl(const dense_arg *a, double v)
{
    const int lo = a->lo_open ? (v > a->lo) : (v >= a->lo);
    const int hi = a->hi_open ? (v < a->hi) : (v <= a->hi);
    return lo && hi;
}

/* the ew_g0_form of a code, EW_G0_COUNT (no form) for anything else */
static ew_g0_form
form_of_impl(double code)
{
    return (code == 0.0 || code == 1.0) ? (ew_g0_form)(int)code : EW_G0_COUNT;
}

#define IN(k) (*(const double *)(args[k] + i * steps[k]))
#define OUT(k) (*(double *)(args[k] + i * steps[k]))

/* ValueError for the first element whose argument is out of its domain. */
static void
raise_domain_impl(const dense_domain *D, char **args, npy_intp n,
                  const npy_intp *steps)
{
    npy_intp i;
    int k;
    for (i = 0; i < n; i++)
        for (k = 0; k < D->nin; k++) {
            const double v = IN(k);
            if (!isnan(v) && (!arg_ok_impl(&D->arg[k], v)
                              || (strcmp(D->arg[k].name, "form") == 0
                                  && form_of_impl(v) == EW_G0_COUNT))) {
                char *s = PyOS_double_to_string(v, 'r', 0, Py_DTSF_ADD_DOT_0, NULL);
                PyErr_Format(PyExc_ValueError, "%s: %s must be in %s, got %s",
                             D->ufunc, D->arg[k].name, D->arg[k].range,
                             s ? s : "?");
                PyMem_Free(s);
                return;
            }
        }
}

/* After a loop: nothing unless FE_INVALID is set (analytic_py.c). */
static void
check_domain_impl(const dense_domain *D, char **args, npy_intp n,
                  const npy_intp *steps)
{
    PyGILState_STATE gs;
    fexcept_t flags;
    int mode;

    if (!fetestexcept(FE_INVALID))
        return;
    fegetexceptflag(&flags, FE_ALL_EXCEPT);
    gs = PyGILState_Ensure();
    mode = PyErr_Occurred() ? 0 : ew_py_errstate_mode();
    if (mode == 2)
        raise_domain_impl(D, args, n, steps);
    PyGILState_Release(gs);
    fesetexceptflag(&flags, FE_ALL_EXCEPT);
    if (mode != 0)
        feclearexcept(FE_INVALID);
}

/* NaN out of non-NaN input: the domain error of element i. */
static int
nan_out_impl(char **args, npy_intp i, const npy_intp *steps, int nin,
             double out)
{
    int k, nanin = 0;
    for (k = 0; k < nin; k++)
        nanin |= isnan(IN(k));
    return !nanin && isnan(out);
}

static void
g0_loop(char **args, const npy_intp *dims, const npy_intp *steps, void *data)
{
    npy_intp i;
    fenv_t env;
    int dom = 0;
    (void)data;
    feholdexcept(&env);
    for (i = 0; i < dims[0]; i++) {
        OUT(2) = ew_g0(IN(0), form_of_impl(IN(1)));
        dom |= nan_out_impl(args, i, steps, 2, OUT(2));
    }
    fesetenv(&env);
    if (dom)
        feraiseexcept(FE_INVALID);
    check_domain_impl(&DOM_g0, args, dims[0], steps);
}

static void
eos_loop(char **args, const npy_intp *dims, const npy_intp *steps, void *data)
{
    npy_intp i;
    fenv_t env;
    int dom = 0;
    (void)data;
    feholdexcept(&env);
    for (i = 0; i < dims[0]; i++) {
        const ew_dense_gas gas = {IN(2), IN(3), form_of_impl(IN(4))};
        ew_dense_point p;
        ew_dense_eos(&gas, IN(0), IN(1), &p);
        OUT(5) = p.P;
        OUT(6) = p.c;
        OUT(7) = p.sink;
        dom |= nan_out_impl(args, i, steps, 5, p.P);
    }
    fesetenv(&env);
    if (dom)
        feraiseexcept(FE_INVALID);
    check_domain_impl(&DOM_eos, args, dims[0], steps);
}

static void
isentrope_loop(char **args, const npy_intp *dims, const npy_intp *steps,
               void *data)
{
    npy_intp i;
    fenv_t env;
    int dom = 0;
    (void)data;
    feholdexcept(&env);
    for (i = 0; i < dims[0]; i++) {
        const ew_dense_gas gas = {IN(2), IN(3), form_of_impl(IN(4))};
        OUT(5) = ew_dense_isentrope(&gas, IN(0), IN(1));
        dom |= nan_out_impl(args, i, steps, 5, OUT(5));
    }
    fesetenv(&env);
    if (dom)
        feraiseexcept(FE_INVALID);
    check_domain_impl(&DOM_isentrope, args, dims[0], steps);
}

#define STATUS(k) (*(int *)(args[k] + i * steps[k]))

static void
escape_loop(char **args, const npy_intp *dims, const npy_intp *steps, void *data)
{
    npy_intp i;
    fenv_t env;
    (void)data;
    feholdexcept(&env);
    for (i = 0; i < dims[0]; i++) {
        const ew_dense_gas gas = {IN(1), IN(2), form_of_impl(IN(3))};
        double v, e;
        STATUS(6) = (int)ew_dense_escape_speed(&gas, IN(0), &v, &e);
        OUT(4) = v;
        OUT(5) = e;
    }
    fesetenv(&env);
}

static void
rarefaction_loop(char **args, const npy_intp *dims, const npy_intp *steps,
                 void *data)
{
    npy_intp i;
    fenv_t env;
    (void)data;
    feholdexcept(&env);
    for (i = 0; i < dims[0]; i++) {
        const ew_dense_gas gas = {IN(2), IN(3), form_of_impl(IN(4))};
        double r, u, P;
        STATUS(8) = (int)ew_dense_rarefaction(&gas, IN(1), IN(0), &r, &u, &P);
        OUT(5) = r;
        OUT(6) = u;
        OUT(7) = P;
    }
    fesetenv(&env);
}

static int
add_constants_impl(PyObject *m)
{
    static const char *const forms[EW_G0_COUNT] = {
        [EW_G0_CARNAHAN_STARLING] = "carnahan-starling",
        [EW_G0_TORQUATO] = "torquato"};
    PyObject *d = PyDict_New();
    int k;

    if (d == NULL)
        return -1;
    for (k = 0; k < EW_G0_COUNT; k++) {
        PyObject *v = PyLong_FromLong(k);
        if (v == NULL || PyDict_SetItemString(d, forms[k], v) < 0) {
            Py_XDECREF(v);
            Py_DECREF(d);
            return -1;
        }
        Py_DECREF(v);
    }
    if (PyModule_AddObject(m, "G0_FORMS", d) < 0) {
        Py_DECREF(d);
        return -1;
    }
    return (PyModule_AddObject(m, "SOLID_FRACTION_MAX",
                               PyFloat_FromDouble(EW_SOLID_FRACTION_MAX)) < 0
            || PyModule_AddObject(m, "PHI_RCP", PyFloat_FromDouble(EW_PHI_RCP)) < 0
            || PyModule_AddObject(m, "PHI_FREEZING",
                                  PyFloat_FromDouble(EW_PHI_FREEZING)) < 0) ? -1 : 0;
}

/* ---- the dense shock tube (solver/eos_riemann.c) ------------------------ */

#define TUBE_DOMAIN "phi0 must be in (0, 0.64), each state (rho, u, P) have " \
    "rho > 0 with phi0 rho < 0.64, P > 0 and u finite, e in (0, 1], gamma in " \
    "(1, 5/3], and no vacuum may open between the states"

/* The tube from (left, right, phi0, e, gamma, form), each state a
   (rho, u, P) tuple; 0, or -1 with an exception. */
static int
tube_of_impl(PyObject *args, ew_dense_tube *tube, PyObject **rest)
{
    int form;
    if (!PyArg_ParseTuple(args, "(ddd)(ddd)dddiO", &tube->left.rho,
                          &tube->left.u, &tube->left.P, &tube->right.rho,
                          &tube->right.u, &tube->right.P, &tube->phi0,
                          &tube->gas.e, &tube->gas.gamma, &form, rest))
        return -1;
    tube->gas.g0_form = (ew_g0_form)form;
    return 0;
}

/* dense_riemann(left, right, phi0, e, gamma, form, xi) -> (rho, u, P, star):
   the exact solution at the float64 array xi = h/t; star a dict. */
static PyObject *
py_dense_riemann(PyObject *self, PyObject *args)
{
    ew_dense_tube tube;
    ew_dense_tube_star s;
    PyObject *xo, *out[3] = {NULL, NULL, NULL}, *star;
    PyArrayObject *x;
    npy_intp n, i, k;
    ew_status st;
    (void)self;
    if (tube_of_impl(args, &tube, &xo) < 0)
        return NULL;
    st = ew_dense_riemann_star(&tube, &s);
    if (st == EW_EDOM)
        return ew_py_raise_detail(st, "dense_riemann", TUBE_DOMAIN);
    if (st != EW_SUCCESS)
        return ew_py_raise(st, "dense_riemann");
    x = (PyArrayObject *)PyArray_FROMANY(xo, NPY_DOUBLE, 1, 1, NPY_ARRAY_CARRAY_RO);
    if (x == NULL)
        return NULL;
    n = PyArray_SIZE(x);
    for (k = 0; k < 3; k++)
        if ((out[k] = PyArray_SimpleNew(1, &n, NPY_DOUBLE)) == NULL)
            goto fail;
    for (i = 0; i < n && st == EW_SUCCESS; i++)
        st = ew_dense_riemann_sample(&tube, &s, ((const double *)PyArray_DATA(x))[i],
                                     (double *)PyArray_DATA((PyArrayObject *)out[0]) + i,
                                     (double *)PyArray_DATA((PyArrayObject *)out[1]) + i,
                                     (double *)PyArray_DATA((PyArrayObject *)out[2]) + i);
    if (st != EW_SUCCESS) {
        ew_py_raise(st, "dense_riemann");
        goto fail;
    }
    star = Py_BuildValue("{sdsdsdsdsdsdsdsd}", "P", s.P, "u", s.u, "rhoL", s.rhoL,
                         "rhoR", s.rhoR, "left_head", s.wL[0], "left_tail", s.wL[1],
                         "right_head", s.wR[0], "right_tail", s.wR[1]);
    Py_DECREF(x);
    if (star == NULL)
        goto fail0;
    return Py_BuildValue("NNNN", out[0], out[1], out[2], star);
fail:
    Py_DECREF(x);
fail0:
    for (k = 0; k < 3; k++)
        Py_XDECREF(out[k]);
    return NULL;
}

/* dense_tube_run(left, right, phi0, e, gamma, form, (cells, t)) -> (rho, u, P) */
static PyObject *
py_dense_tube_run(PyObject *self, PyObject *args)
{
    ew_dense_tube tube;
    PyObject *ct, *r;
    Py_ssize_t cells, k;
    double t, *buf;
    ew_status st;
    (void)self;
    if (tube_of_impl(args, &tube, &ct) < 0)
        return NULL;
    if (!PyArg_ParseTuple(ct, "nd", &cells, &t))
        return NULL;
    if (cells < 4 || (size_t)cells > EW_SOLVER_MAX_CELLS || cells % 2 != 0)
        return ew_py_raise_detail(EW_EDOM, "dense_tube_run",
                                  "cells must be even and in [4, 1e7]");
    buf = PyMem_Malloc(3 * (size_t)cells * sizeof(double));
    if (buf == NULL)
        return PyErr_NoMemory();
    Py_BEGIN_ALLOW_THREADS
    st = ew_dense_tube_run(&tube, (size_t)cells, t, buf, buf + cells, buf + 2 * cells);
    Py_END_ALLOW_THREADS
    if (st != EW_SUCCESS) {
        PyMem_Free(buf);
        return st == EW_EDOM ? ew_py_raise_detail(st, "dense_tube_run", TUBE_DOMAIN
                                   " (or the waves reach 0.9 of h in [-1, 1] by t)")
                             : ew_py_raise(st, "dense_tube_run");
    }
    r = PyTuple_New(3);
    for (k = 0; r != NULL && k < 3; k++) {
        PyObject *a = ew_py_copy_array(buf + k * cells, (size_t)cells);
        if (a == NULL)
            Py_CLEAR(r);
        else
            PyTuple_SET_ITEM(r, k, a);
    }
    PyMem_Free(buf);
    return r;
}

static PyMethodDef dense_methods[] = {
    {"dense_riemann", py_dense_riemann, METH_VARARGS,
     "dense_riemann(left, right, phi0, e, gamma, form, xi) -> (rho, u, P, star): "
     "the exact Riemann problem of the dense gas at delta = 0 in the mass "
     "coordinate, states (rho, u, P), xi = h/t"},
    {"dense_tube_run", py_dense_tube_run, METH_VARARGS,
     "dense_tube_run(left, right, phi0, e, gamma, form, (cells, t)) -> (rho, u, P): "
     "the solver's scheme on the tube h in [-1, 1] (a test entry point)"},
    {NULL, NULL, 0, NULL}};

int
ew_py_add_dense(PyObject *m)
{
    static const char T2[] = {NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE};
    static const char T5x3[] = {NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                                NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE};
    static const char T5x1[] = {NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                                NPY_DOUBLE, NPY_DOUBLE};
    static const char Tesc[] = {NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                                NPY_DOUBLE, NPY_DOUBLE, NPY_INT};
    static const char Trf[] = {NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                               NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE, NPY_DOUBLE,
                               NPY_INT};

    if (ew_py_add_ufunc(m, "g0", g0_loop, 2, 1, T2,
            "g0(phi, form) -> contact value g_0 of the pair correlation") < 0
        || ew_py_add_ufunc(m, "dense_eos", eos_loop, 5, 3, T5x3,
            "dense_eos(phi, T, e, gamma, form) -> (P, c, sink), in units of "
            "the dilute gas at the same density and T_0") < 0
        || ew_py_add_ufunc(m, "dense_isentrope", isentrope_loop, 5, 1, T5x1,
            "dense_isentrope(phi0, rho, e, gamma, form) -> T/T_0") < 0
        || ew_py_add_ufunc(m, "dense_escape_speed", escape_loop, 4, 3, Tesc,
            "dense_escape_speed(phi0, e, gamma, form) -> (value, abserr, "
            "status)") < 0
        || ew_py_add_ufunc(m, "dense_rarefaction", rarefaction_loop, 5, 4, Trf,
            "dense_rarefaction(xi, phi0, e, gamma, form) -> (rho, u, P, "
            "status)") < 0
        || ew_py_add_methods(m, dense_methods) < 0)
        return -1;
    return add_constants_impl(m);
}
