/*
 * ew_fault.h -- allocation-failure injection for the test builds.
 *
 * Not part of the library.  ew_fault.c defines __wrap_malloc, __wrap_calloc,
 * __wrap_realloc and __wrap_free; a binary linked with
 *     -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free
 * routes every call to those functions made by the objects of that link
 * through them.  The C test (test_alloc_fail) links GSL statically
 * (libgsl.a), so GSL's own allocations inside its workspaces and solvers
 * are counted and failed too.  The Python extension built with
 * EW_FAULT_INJECTION links GSL as a shared library, which --wrap cannot
 * reach; there the GSL allocators that the core calls
 * (gsl_integration_workspace_alloc, gsl_root_fsolver_alloc) are wrapped
 * as a whole, each counting as one allocation.
 *
 * The counter is process-wide state, acceptable for a test build only.
 */
#ifndef EW_FAULT_H
#define EW_FAULT_H

/* Fail the n-th counted allocation from now on (n >= 1), and only that one;
   n = 0 disarms. */
void ew_fault_arm(long n);
/* Counted allocation calls since the last ew_fault_arm. */
long ew_fault_calls(void);
/* 1 if the armed failure has happened since the last ew_fault_arm. */
int ew_fault_fired(void);
/* Blocks handed out through the wrappers and not yet freed. */
long ew_fault_live(void);

#endif /* EW_FAULT_H */
