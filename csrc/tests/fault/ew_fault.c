/*
 * ew_fault.c -- the wrapped allocator of the fault-injection builds
 * (ew_fault.h says how it is linked).
 */
#include <stddef.h>

#include "tests/fault/ew_fault.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t m, size_t n);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t m, size_t n);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);

/* The countdown and the balance of the wrapped blocks. */
static struct {
    long target, calls, live;
    int fired;
} fault;

void
ew_fault_arm(long n)
{
    fault.target = n;
    fault.calls = 0;
    fault.fired = 0;
}

long ew_fault_calls(void) { return fault.calls; }
int ew_fault_fired(void) { return fault.fired; }
long ew_fault_live(void) { return fault.live; }

/* Count one allocation; nonzero if it is the one to fail. */
static int
fail_now_impl(void)
{
    fault.calls++;
    if (fault.target > 0 && fault.calls == fault.target) {
        fault.fired = 1;
        return 1;
    }
    return 0;
}

void *
__wrap_malloc(size_t n)
{
    void *p;
    if (fail_now_impl())
        return NULL;
    p = __real_malloc(n);
    if (p != NULL)
        fault.live++;
    return p;
}

void *
__wrap_calloc(size_t m, size_t n)
{
    void *p;
    if (fail_now_impl())
        return NULL;
    p = __real_calloc(m, n);
    if (p != NULL)
        fault.live++;
    return p;
}

void *
__wrap_realloc(void *p, size_t n)
{
    void *q;
    if (fail_now_impl())
        return NULL;             /* p stays valid, as for a real failure */
    q = __real_realloc(p, n);
    if (p == NULL && q != NULL)
        fault.live++;
    return q;
}

void
__wrap_free(void *p)
{
    if (p != NULL)
        fault.live--;
    __real_free(p);
}

#ifdef EW_FAULT_WRAP_GSL
/* The extension's build: GSL is a shared library, so its allocators are
   failed at their entry (a failed GSL allocation returns NULL after calling
   the error handler, which the extension has turned off). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

gsl_integration_workspace *
__real_gsl_integration_workspace_alloc(size_t n);
gsl_integration_workspace *__wrap_gsl_integration_workspace_alloc(size_t n);
gsl_root_fsolver *__real_gsl_root_fsolver_alloc(const gsl_root_fsolver_type *T);
gsl_root_fsolver *__wrap_gsl_root_fsolver_alloc(const gsl_root_fsolver_type *T);

gsl_integration_workspace *
__wrap_gsl_integration_workspace_alloc(size_t n)
{
    if (fail_now_impl())
        return NULL;
    return __real_gsl_integration_workspace_alloc(n);
}

gsl_root_fsolver *
__wrap_gsl_root_fsolver_alloc(const gsl_root_fsolver_type *T)
{
    if (fail_now_impl())
        return NULL;
    return __real_gsl_root_fsolver_alloc(T);
}
#endif
