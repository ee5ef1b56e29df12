/*
 * ew_test.h -- a minimal harness for the C tests of the core.
 *
 * EW_CHECK(cond, ...) counts one check and prints a message on failure;
 * EW_CHECK_REL(got, want, rtol, what) compares with a relative tolerance;
 * ew_test_summary() prints "N passed, N failed" and gives the exit code.
 */
#ifndef EW_TEST_H
#define EW_TEST_H

#include <math.h>
#include <stdio.h>

typedef struct {
    const char *name;
    int passed, failed;
} ew_test_state;

#define EW_CHECK(T, cond, ...)                                               \
    do {                                                                     \
        if (cond) {                                                          \
            (T)->passed++;                                                   \
        } else {                                                             \
            (T)->failed++;                                                   \
            fprintf(stderr, "%s:%d: FAIL: ", __FILE__, __LINE__);            \
            fprintf(stderr, __VA_ARGS__);                                    \
            fputc('\n', stderr);                                             \
        }                                                                    \
    } while (0)

#define EW_CHECK_REL(T, got, want, rtol, what)                               \
    do {                                                                     \
        double g_ = (got), w_ = (want);                                      \
        double err_ = (w_ == g_) ? 0.0 : fabs(g_ - w_) / fmax(fabs(w_), 1e-300); \
        EW_CHECK(T, err_ <= (rtol), "%s: got %.17g, want %.17g (rel %.3g > %.3g)", \
                 (what), g_, w_, err_, (double)(rtol));                      \
    } while (0)

static inline int
ew_test_summary(const ew_test_state *t)
{
    printf("%s: %d passed, %d failed\n", t->name, t->passed, t->failed);
    return t->failed ? 1 : 0;
}

#endif /* EW_TEST_H */
