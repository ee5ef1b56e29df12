/* solver_py.c -- binding of the finite-volume solver (not yet bound). */
#include "ew_py.h"

int
ew_py_add_solver(PyObject *m)
{
    (void)m;
    return 0;
}
