/*
 * ew_math.h -- private: exponential and logarithm in double-double form.
 *
 * The pointwise kernels of the analytic solution need e^z and e^z - 1 of
 * arguments that are themselves known to more than double precision (a
 * product gamma-coefficient * log), and log(v) to about 2^-62 relative, so
 * that powers v^p = exp(p log v) keep their last bits even when |p log v| is
 * several hundred.  The C library has neither a double-double exp nor a
 * double-double log, and its scalar calls prevent vectorisation.  The
 * functions below are branch-free straight-line code (polynomials after a
 * Cody-Waite reduction, integer operations on the IEEE representation) so
 * that a compiler can vectorise loops that call them.
 *
 * Accuracy (measured against mpmath in the tests of the analytic part):
 *   ew_exp_dd:  e^z and e^z - 1 within about 1 ulp for |z| < 1400
 *               (results beyond the double range saturate to 0, -1 or inf).
 *   ew_log_dd:  hi + lo within about 1e-17 + 2^-62 |log v| absolute for
 *               positive normal v (relative 2^-62 near v = 1).
 *
 * Not for general use: no errno, no special values except as documented.
 */
#ifndef EW_MATH_H
#define EW_MATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__GNUC__)
#define EW_INLINE static inline __attribute__((always_inline))
#else
#define EW_INLINE static inline
#endif

EW_INLINE uint64_t
ew_asu64(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

EW_INLINE double
ew_asdbl(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* ln 2 split so that k * EW_LN2_HI is exact for |k| < 2^11. */
#define EW_LN2_HI 0x1.62e42fefa3800p-1
#define EW_LN2_LO 0x1.ef35793c76730p-45
#define EW_INV_LN2 0x1.71547652b82fep+0

/* e^z and e^z - 1 for z = zh + zl (|zl| <= ulp(zh) or so).
   Step 1. Clamp |z| <= 1400 (NaN passes: comparisons with NaN are false).
   Step 2. z = k ln 2 + r, |r| <= ln2/2 (+ |zl|), k by the 1.5*2^52 shift.
   Step 3. p = e^r - 1 = r + r^2 Q(r), Taylor to degree 13 (truncation
           below 2^-56 relative).
   Step 4. e^z = 2^k (1 + p), e^z - 1 = 2^k p + (2^k - 1), each with one
           rounding (fma); 2^k is built as 2^k1 * 2^k2 so that it may be
           subnormal, zero or infinite without overflowing the exponent. */
EW_INLINE void
ew_exp_dd(double zh, double zl, double *e, double *em1)
{
    const double shift = 0x1.8p52;
    double z = zh, kd, r, r2, q, p, s1, s2, sk;
    int64_t k, k1, k2;

    z = (z > 1400.0) ? 1400.0 : z;
    z = (z < -1400.0) ? -1400.0 : z;
    kd = fma(z, EW_INV_LN2, shift);
    k = (int64_t)(ew_asu64(kd) - ew_asu64(shift));
    kd -= shift;
    r = fma(-kd, EW_LN2_HI, z);
    r = fma(-kd, EW_LN2_LO, r);
    r += zl;
    r2 = r * r;
    q = 0x1.6124613a86d09p-33;
    q = fma(q, r, 0x1.1eed8eff8d898p-29);
    q = fma(q, r, 0x1.ae64567f544e4p-26);
    q = fma(q, r, 0x1.27e4fb7789f5cp-22);
    q = fma(q, r, 0x1.71de3a556c734p-19);
    q = fma(q, r, 0x1.a01a01a01a01ap-16);
    q = fma(q, r, 0x1.a01a01a01a01ap-13);
    q = fma(q, r, 0x1.6c16c16c16c17p-10);
    q = fma(q, r, 0x1.1111111111111p-7);
    q = fma(q, r, 0x1.5555555555555p-5);
    q = fma(q, r, 0x1.5555555555555p-3);
    q = fma(q, r, 0.5);
    p = fma(r2, q, r);
    k1 = k >> 1;
    k2 = k - k1;
    s1 = ew_asdbl((uint64_t)(k1 + 1023) << 52);
    s2 = ew_asdbl((uint64_t)(k2 + 1023) << 52);
    sk = s1 * s2;
    *e = fma(sk, p, sk);
    *em1 = fma(sk, p, sk - 1.0);
}

/* log(v) = hi + lo for positive normal v (subnormal, zero, inf and NaN
   give garbage: callers exclude them).
   Step 1. v = 2^k m with m in [sqrt(1/2), sqrt(2)), by integer arithmetic.
   Step 2. f = m - 1 (exact), s = f / (2 + f) to double-double (one division).
   Step 3. log m = 2 atanh s = 2 s + s R(s^2), R to degree 9 in s^2 (the
           first omitted term is below 1e-17 absolute).
   Step 4. k ln2 + 2 s_hi by Fast2Sum, the small terms added to the tail. */
EW_INLINE void
ew_log_dd(double v, double *hi, double *lo)
{
    uint64_t iv = ew_asu64(v);
    uint64_t tmp = iv - UINT64_C(0x3fe6a09e667f3bcd);
    int64_t k = (int64_t)tmp >> 52;
    double m = ew_asdbl(iv - ((uint64_t)k << 52));
    double f = m - 1.0;
    double d = 2.0 + f;
    double dl = f - (d - 2.0);
    double inv_d = 1.0 / d;
    double s = f * inv_d;                     /* hi part, corrected by sl */
    double sl = (fma(-s, d, f) - s * dl) * inv_d;
    double w = s * s, R, kd = (double)k, A, B, h, l, H;

    R = 0x1.af286bca1af28p-4;
    R = fma(R, w, 0x1.e1e1e1e1e1e1ep-4);
    R = fma(R, w, 0x1.1111111111111p-3);
    R = fma(R, w, 0x1.3b13b13b13b14p-3);
    R = fma(R, w, 0x1.745d1745d1746p-3);
    R = fma(R, w, 0x1.c71c71c71c71cp-3);
    R = fma(R, w, 0x1.2492492492492p-2);
    R = fma(R, w, 0x1.999999999999ap-2);
    R = fma(R, w, 0x1.5555555555555p-1);
    R *= w;
    A = kd * EW_LN2_HI;
    B = 2.0 * s;
    h = A + B;
    l = (A - h) + B;
    l += fma(s, R, 2.0 * sl) + kd * EW_LN2_LO;
    H = h + l;
    *hi = H;
    *lo = l - (H - h);
}

/* a + b = s + e exactly (Knuth's TwoSum: no condition on |a|, |b|). */
EW_INLINE void
ew_two_sum(double a, double b, double *s, double *e)
{
    const double S = a + b, bv = S - a;
    *s = S;
    *e = (a - (S - bv)) + (b - bv);
}

/* tau = 1 + d t as a double-double T + Tl (the product d t to
   double-double by fma, then TwoSum). */
EW_INLINE void
ew_tau_dd(double t, double d, double *T, double *Tl)
{
    const double th = d * t, tl = fma(d, t, -th);
    double e;
    ew_two_sum(1.0, th, T, &e);
    *Tl = e + tl;
}

/* (T + Tl)^-2 for T >= 1, |Tl| <= ulp(T): 1/T to double-double, then the
   square with its rounding error, so that the result is within 1 ulp. */
EW_INLINE double
ew_inv_square_dd(double T, double Tl)
{
    const double r = 1.0 / T;
    const double rl = (fma(-T, r, 1.0) - Tl * r) * r;
    const double p = r * r;
    return p + (fma(r, r, -p) + 2.0 * r * rl);
}

/* p * (xh + xl) as a double-double, p = ph + pl. */
EW_INLINE void
ew_mul_dd(double ph, double pl, double xh, double xl, double *h, double *l)
{
    double a = ph * xh;
    *l = fma(ph, xh, -a) + (ph * xl + pl * xh);
    *h = a;
}

#endif /* EW_MATH_H */
