/* analytic_py.c -- ufuncs of the analytic solution (not yet bound). */
#include "ew_py.h"

int
ew_py_add_analytic(PyObject *m)
{
    (void)m;
    return 0;
}
