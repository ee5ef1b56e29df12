/*
 * fuzz.h -- shared pieces of the fuzz targets of the C core.
 *
 * Each target defines LLVMFuzzerTestOneInput.  Built with clang's
 * -fsanitize=fuzzer,address,undefined it is a libFuzzer binary (make fuzz);
 * built with fuzz_main.c instead, by any C compiler, it replays the corpus
 * files given on its command line (the regression run of make ctest).
 * A property that fails calls abort(), which both report as a crash.
 */
#ifndef EW_FUZZ_H
#define EW_FUZZ_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* GSL must return its status, as in the library's callers (expwave.h). */
static inline void
fz_setup(void)
{
    gsl_set_error_handler_off();
}

/* The fuzz input read front to back; past its end every read gives 0. */
typedef struct {
    const uint8_t *p;
    size_t n;
} fz_input;

static inline uint64_t
fz_bits(fz_input *in, size_t k)
{
    uint64_t v = 0;
    size_t i;
    for (i = 0; i < k; i++) {
        v = (v << 8) | (in->n ? *in->p : 0u);
        if (in->n) {
            in->p++;
            in->n--;
        }
    }
    return v;
}

static inline unsigned fz_u8(fz_input *in) { return (unsigned)fz_bits(in, 1); }
static inline unsigned fz_u16(fz_input *in) { return (unsigned)fz_bits(in, 2); }

/* Any double, NaN, infinities and subnormals included: raw bits. */
static inline double
fz_raw(fz_input *in)
{
    uint64_t b = fz_bits(in, 8);
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/* A double in [lo, hi] from 32 bits. */
static inline double
fz_in(fz_input *in, double lo, double hi)
{
    return lo + (hi - lo) * ((double)fz_bits(in, 4) / 4294967295.0);
}

/* Mostly in [lo, hi], one time in eight raw bits (the validation paths). */
static inline double
fz_param(fz_input *in, double lo, double hi)
{
    return (fz_u8(in) % 8 == 0) ? fz_raw(in) : fz_in(in, lo, hi);
}

#define FZ_ASSERT(cond, ...)                                                 \
    do {                                                                     \
        if (!(cond)) {                                                       \
            fprintf(stderr, "%s:%d: property failed: %s: ", __FILE__,       \
                    __LINE__, #cond);                                        \
            fprintf(stderr, __VA_ARGS__);                                    \
            fputc('\n', stderr);                                             \
            abort();                                                         \
        }                                                                    \
    } while (0)

/* Both NaN, or equal within rel (infinities equal). */
static inline int
fz_close(double a, double b, double rel)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    if (a == b)
        return 1;
    return fabs(a - b) <= rel * fmax(fabs(a), fabs(b));
}

#endif /* EW_FUZZ_H */
