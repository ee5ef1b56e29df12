/*
 * analytic.c -- pointwise kernels of the paper's analytic solution.
 *
 *   velocity        composite u_s, (42)
 *   density         composite rho_s, full form (43)
 *   density_simple  simplified rho_s, (45)
 *   pressure        P_s of (46)-(47), with rho_s^gamma (docs/errata.md, T6: not rho_s^2)
 *   terminal        U(x) of (41), c = 1
 *   classical       (13), delta = 0
 *   head            (35)-(36), corrected (36c): P = (1 + rho_H1 eps)^gamma tau^-2
 *   tail            (14)-(18) as printed
 *   wave_head       H(t) of (12)
 *
 * Variables.  x = delta h and tau - 1 = delta t (20) are formed as exact
 * double-double products, so that delta -> 0 is continuous and nothing
 * cancels in tau - 1 or e^x - 1.  Everything is written with
 *   Em = e^-x,  e1 = 1 - e^-x,  Emb = e^-b,  qbm = 1 - e^-b,  b = x/(2 gamma),
 * none of which overflows, and
 *   R   = e1 / qbm                  (-> 2 gamma as x -> 0)
 *   U   = -R Em Emb / (gamma (gamma-1))                            (41)
 *   V   = U'/U = W(x) - W(b)/(2 gamma) - 2,  W(z) = 1/(1-e^-z) - 1/z
 *       (a Bernoulli series for x < 1/2, the closed form above that)
 *   gap = tau e^-x - 1 = e^-x (tau - e^x)  (> 0 in the disturbed region)
 *   eta = (e^x - 1)/(tau - 1) = e1 / (Em (tau - 1))                (38)
 * so that U(x) e^x, U'(x) (tau - e^x) and (e^x - 1) U'(x) are products of
 * bounded factors; log eta and log(1/rho) are double-double, so that powers
 * such as eta^(-2/(gamma+1)) keep their last bits when eta is 1e-300.
 *
 * Structure.  The four composite functions run in blocks of EW_BLK points:
 * one branch-free loop (three short ones for velocity; vectorised by the
 * compiler; an AVX-512 build of it
 * is chosen at run time where the CPU has it) computes every point on the
 * assumption that it is an ordinary interior point, and flags those that
 * are not (out of domain, NaN, ahead of or within 2^-30 of the head, tiny
 * x, huge tau, ...).  The flagged points are then recomputed one by one by
 * a careful scalar path with the same formulas.  Both paths give the same
 * result to within a few ulp.
 */
#include <fenv.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdatomic.h>
#include <stdint.h>
#include <string.h>

#include "common/ew_internal.h"
#include "common/ew_math.h"

#define EW_XTINY 0x1p-400     /* below: the x -> 0 limits are exact       */
#define EW_XFAST 0x1p-300     /* fast path: x >= this                     */
#define EW_TMFAST 0x1p1000    /* fast path: tau - 1 <= this               */
#define EW_ETAMIN 0x1p-1000   /* eta below this: log by difference        */
#define EW_HEADGAP 0x1p-30    /* fast path: e^-x tau - 1 > this e^-x (tau-1) */
#define EW_BLK 256

/* ------------------------------------------------------------------------ */
/* Per-gamma constants                                                       */
/* ------------------------------------------------------------------------ */
typedef struct {
    double g, gm1, twog, U_esc, inv_gg1;
    double c2h, c2l;        /* 1/(2 gamma)              */
    double ch, cl;          /* 2/(gamma + 1)            */
    double ah, al;          /* (gamma - 1)/(gamma + 1)  */
    double eh, el;          /* 2 gamma/(gamma + 1)      */
    double hgm1, hgp1;      /* (gamma -+ 1)/2           */
    double vs0, vd0;        /* V(0) = -(3 + c2)/2, -(1 + c2) */
} ew_gc;

EW_INLINE void
gc_init(double g, ew_gc *K)
{
    const double gm1 = g - 1.0;            /* exact for g in [1/2, 2]   */
    const double twog = 2.0 * g;
    double gp1, gp1l;                      /* g + 1 = gp1 + gp1l exactly */

    ew_two_sum(g, 1.0, &gp1, &gp1l);
    K->g = g;
    K->gm1 = gm1;
    K->twog = twog;
    K->U_esc = 2.0 / gm1;
    K->inv_gg1 = 1.0 / (g * gm1);
    K->c2h = 1.0 / twog;
    K->c2l = fma(-K->c2h, twog, 1.0) / twog;
    K->ch = 2.0 / gp1;
    K->cl = (fma(-K->ch, gp1, 2.0) - K->ch * gp1l) / gp1;
    K->ah = gm1 / gp1;
    K->al = (fma(-K->ah, gp1, gm1) - K->ah * gp1l) / gp1;
    K->eh = twog / gp1;
    K->el = (fma(-K->eh, gp1, twog) - K->eh * gp1l) / gp1;
    K->hgm1 = 0.5 * gm1;
    K->hgp1 = 0.5 * gp1;
    K->vs0 = -0.5 * ((3.0 + K->c2h) + K->c2l);
    K->vd0 = -((1.0 + K->c2h) + K->c2l);
}

/* S(z) = W(z) - 1/2 = sum_n B_2n z^(2n-1)/(2n)!, n = 1..9; for |z| < 1/2
   the first omitted term is below 2^-60 of W. */
EW_INLINE double
bern_S(double z)
{
    const double w = z * z;
    double p = 0x1.355871d652e9ep-47;
    p = fma(p, w, -0x1.7da4e1f79955cp-42);
    p = fma(p, w, 0x1.d6db2c4e09162p-37);
    p = fma(p, w, -0x1.22805d644267fp-31);
    p = fma(p, w, 0x1.66a8f2bf70ebep-26);
    p = fma(p, w, -0x1.bbd779334ef0bp-21);
    p = fma(p, w, 0x1.1566abc011567p-15);
    p = fma(p, w, -0x1.6c16c16c16c17p-10);
    p = fma(p, w, 0x1.5555555555555p-4);
    return z * p;
}

/* ------------------------------------------------------------------------ */
/* The quantities shared by the formulas                                     */
/* ------------------------------------------------------------------------ */
typedef struct {
    double x;           /* delta h (high part)                 */
    double R;           /* e1/qbm                              */
    double e1, Em, Emb; /* 1 - e^-x, e^-x, e^-b                */
    double V;           /* U'/U                                */
    double gap;         /* tau e^-x - 1                        */
    double dh, dl;      /* e^-x (tau - 1), double-double       */
    double Lh, Ll;      /* log eta, double-double              */
} ew_base;

/* V = U'/U from the pieces; x >= EW_XTINY. */
EW_INLINE double
V_eval(double x, double b, double e1, double Em, double qbm, double Emb,
       const ew_gc *K)
{
    const double vs = K->vs0 + (bern_S(x) - K->c2h * bern_S(b));
    const double vd = K->vd0 + fma(Em, qbm, -K->c2h * (Emb * e1)) / (e1 * qbm);
    return (x < 0.5) ? vs : vd;
}

/* Branch-free base for an ordinary interior point, all but log eta:
   eta = eh (1 + c) to double-double (c = el/eh).  *ok = 0 if the point
   needs the careful path (then the values are meaningless); *ahd = 1 if it
   lies clearly ahead of the head (the caller returns the undisturbed
   state). */
EW_INLINE void
base_fast_eta(double t, double h, double d, const ew_gc *K, ew_base *B,
              double *eta, double *c, int *ok, int *ahd)
{
    const double xh = d * h, xl = fma(d, h, -xh);
    const double th = d * t, tl = fma(d, t, -th);
    double Em, Mx, bh, bl, Emb, Mb, e1, qbm, dh, dl, r, inv_dh, inv_e1, eh, el;

    ew_exp_dd(-xh, -xl, &Em, &Mx);
    e1 = -Mx;
    ew_mul_dd(K->c2h, K->c2l, xh, xl, &bh, &bl);
    ew_exp_dd(-bh, -bl, &Emb, &Mb);
    qbm = -Mb;
    dh = Em * th;
    dl = fma(Em, th, -dh) + Em * tl;
    B->x = xh;
    B->e1 = e1;
    B->Em = Em;
    B->Emb = Emb;
    B->dh = dh;
    B->dl = dl;
    B->gap = (dh - e1) + dl;
    B->R = e1 / qbm;
    B->V = V_eval(xh, bh, e1, Em, qbm, Emb, K);
    /* eta = e1/(dh + dl) to double-double; one division for 1/dh, 1/e1. */
    r = 1.0 / (e1 * dh);
    inv_dh = e1 * r;
    inv_e1 = dh * r;
    eh = e1 * inv_dh;
    el = fma(-eh, dh, e1) - eh * dl;       /* residual, = el_true * dh  */
    *eta = eh;
    *c = el * inv_e1;
    {
        const int dom = (d > 0.0) & (d <= DBL_MAX) & (t >= 0.0) & (xh >= EW_XFAST)
                        & (th <= EW_TMFAST) & ew_gamma_ok(K->g);
        const int inside = (xh <= 709.0) & (B->gap > EW_HEADGAP * dh)
                           & (eh >= EW_ETAMIN);
        /* clearly ahead of the head: e^x - 1 > (tau - 1)(1 + 2^-30) */
        const int ahead = ((xh <= 709.0) & (B->gap < -EW_HEADGAP * dh))
                          | (xh > 709.0);
        *ok = dom & (inside | ahead);
        *ahd = dom & ahead;
    }
}

/* The same, with log eta = Lh + Ll. */
EW_INLINE void
base_fast(double t, double h, double d, const ew_gc *K, ew_base *B, int *ok,
          int *ahd)
{
    double eh, c;
    base_fast_eta(t, h, d, K, B, &eh, &c, ok, ahd);
    ew_log_dd(eh, &B->Lh, &B->Ll);
    B->Ll += c;                            /* el_true / eh              */
}

/* log v to double-double for any positive finite v. */
static void
log_pos(double v, double *h, double *l)
{
    if (v < 0x1p-1000) {
        double a, b;
        ew_log_dd(v * 0x1p600, &a, &b);
        /* subtract 600 ln 2 (exact high part) */
        *h = a - 600.0 * EW_LN2_HI;
        *l = ((a - *h) - 600.0 * EW_LN2_HI) + b - 600.0 * EW_LN2_LO;
    } else {
        ew_log_dd(v, h, l);
    }
}

/* log(num / (den_h + den_l)) to double-double, clamped to <= 0;
   num >= 0, den > 0. */
static void
log_ratio(double num, double den_h, double den_l, double *Lh, double *Ll)
{
    double q;
    if (num == 0.0) {
        *Lh = -INFINITY;
        *Ll = 0.0;
        return;
    }
    q = num / den_h;
    if (q >= EW_ETAMIN && q < 1.0) {
        const double res = fma(-q, den_h, num) - q * den_l;
        ew_log_dd(q, Lh, Ll);
        *Ll += res / num;
    } else if (q >= 1.0) {
        *Lh = 0.0;
        *Ll = 0.0;
    } else {
        double ah, al, bh, bl, s, e;
        log_pos(num, &ah, &al);
        log_pos(den_h, &bh, &bl);
        ew_two_sum(ah, -bh, &s, &e);
        e += al - bl;
        *Lh = s + e;
        *Ll = e - (*Lh - s);
    }
}

/* log(h/t) to double-double, 0 <= h < t (t may be infinite). */
static void
log_zeta(double h, double t, double *Lh, double *Ll)
{
    if (h == 0.0 || t == INFINITY) {
        *Lh = -INFINITY;
        *Ll = 0.0;
        return;
    }
    log_ratio(h, t, 0.0, Lh, Ll);
}

/* Base for any disturbed point with finite t and tau - 1 (the slow path):
   handles x -> 0 (including delta = 0, where it is the classical limit),
   eta -> 0 and points next to the head. */
static void
base_robust(double t, double h, double d, const ew_gc *K, ew_base *B)
{
    const double xh = d * h, xl = fma(d, h, -xh);
    const double th = d * t, tl = fma(d, t, -th);

    B->x = xh;
    if (xh < EW_XTINY) {
        /* e1 = x, R = 2 gamma, e^-x = e^-b = 1 and V = V(0) to within a
           relative 2^-400; eta = delta h / (delta t) = h / t. */
        double g;
        B->R = K->twog;
        B->e1 = xh;
        B->Em = 1.0;
        B->Emb = 1.0;
        B->V = K->vs0;
        g = ((th - xh) + tl) - xh * th;
        B->gap = (g > 0.0) ? g : 0.0;
        B->dh = th;
        B->dl = tl;
        log_zeta(h, t, &B->Lh, &B->Ll);
    } else {
        double Em, Mx, bh, bl, Emb, Mb, e1, qbm, g;
        ew_exp_dd(-xh, -xl, &Em, &Mx);
        e1 = -Mx;
        ew_mul_dd(K->c2h, K->c2l, xh, xl, &bh, &bl);
        ew_exp_dd(-bh, -bl, &Emb, &Mb);
        qbm = -Mb;
        B->e1 = e1;
        B->Em = Em;
        B->Emb = Emb;
        B->R = e1 / qbm;
        B->V = V_eval(xh, bh, e1, Em, qbm, Emb, K);
        B->dh = Em * th;
        B->dl = fma(Em, th, -B->dh) + Em * tl;
        g = (B->dh - e1) + B->dl;
        B->gap = (g > 0.0) ? g : 0.0;
        log_ratio(e1, B->dh, B->dl, &B->Lh, &B->Ll);
    }
}

/* ------------------------------------------------------------------------ */
/* Formulas on the base                                                      */
/* ------------------------------------------------------------------------ */

/* (42): u_s = U(x) (1 - eta^((gamma-1)/(gamma+1))). */
EW_INLINE double
f_velocity(const ew_base *B, const ew_gc *K)
{
    double zh, zl, Ea, Ma;
    ew_mul_dd(K->ah, K->al, B->Lh, B->Ll, &zh, &zl);
    ew_exp_dd(zh, zl, &Ea, &Ma);                  /* Ma = eta^a - 1 */
    return (B->R * K->inv_gg1) * (B->Em * B->Emb) * Ma;
}

/* U'(x) (tau - e^x) */
EW_INLINE double
f_s(const ew_base *B, const ew_gc *K)
{
    return -(B->R * B->Emb * K->inv_gg1) * B->V * B->gap;
}

/* (45) */
EW_INLINE double
f_density_simple(const ew_base *B, const ew_gc *K)
{
    return 1.0 / (1.0 + f_s(B, K));
}

/* (43): 1/rho = 1 + U'(1-eta)(tau-1) - (eta^(-c) - 1)
                 [(gamma-1)/2 U e^x + (gamma+1)/2 (e^x-1) U'],  c = 2/(gamma+1).
   With l = -log eta, (tau - e^x) = (e^x - 1) expm1(l), it is rearranged into
   three terms that are all >= 0, so that nothing cancels (as written, the
   second and third terms are O(1/(gamma-1)) and cancel as gamma -> 1):
     1/rho = 1 + expm1(c l) R e^-b/(2 gamma) + U' (e^x - 1) phi / c,
     phi   = c expm1(l) - expm1(c l) = e^(c l) expm1(a l) - a expm1(l) >= 0,
   a = 1 - c, and (e^x - 1) expm1(l) e^-x = gap. */
EW_INLINE double
f_density(const ew_base *B, const ew_gc *K)
{
    double zh, zl, Ec, Mc, Ea, Ma, ub1;
    ew_mul_dd(-K->ch, -K->cl, B->Lh, B->Ll, &zh, &zl);
    ew_exp_dd(zh, zl, &Ec, &Mc);                  /* eta^-c, eta^-c - 1 */
    ew_mul_dd(-K->ah, -K->al, B->Lh, B->Ll, &zh, &zl);
    ew_exp_dd(zh, zl, &Ea, &Ma);                  /* Ma = expm1(a l)    */
    /* U' (e^x - 1) phi / c = -R e^-b V (gamma+1)/(2 gamma (gamma-1))
                              (e1 Ec Ma - a gap) */
    ub1 = -(B->R * B->Emb * K->inv_gg1 * K->hgp1) * B->V
          * (B->e1 * Ec * Ma - K->ah * B->gap);
    /* eta^-c = inf (eta tiny): rho = 0, and e1 Ec Ma may be 0 * inf */
    return (Mc < INFINITY) ? 1.0 / ((1.0 + Mc * (B->R * B->Emb * K->c2h)) + ub1)
                           : 0.0;
}

/* (46)-(47) with rho_s^gamma:
   P = rho^gamma / S^2,  S = e^x + 2/(gamma-1) (1 - rho^((gamma-1)/2)) / U'
     = rho^gamma (e^-x / (1 + G))^2,  G = 2 gamma (1 - q) / (R e^-b (-V)). */
EW_INLINE double
f_pressure(const ew_base *B, const ew_gc *K)
{
    const double s = f_s(B, K);
    double Dh, Dl;
    const double Y = B->R * B->Emb * (-B->V);
    double Lh, Ll, zh, zl, Eq, Mq, Eg, Mg, w;

    ew_two_sum(1.0, s, &Dh, &Dl);
    ew_log_dd(Dh, &Lh, &Ll);
    Ll += Dl / Dh;
    ew_mul_dd(-K->hgm1, 0.0, Lh, Ll, &zh, &zl);
    ew_exp_dd(zh, zl, &Eq, &Mq);                  /* Mq = q - 1 */
    ew_mul_dd(-K->g, 0.0, Lh, Ll, &zh, &zl);
    ew_exp_dd(zh, zl, &Eg, &Mg);                  /* Eg = rho^gamma */
    w = B->Em * Y / (Y - K->twog * Mq);
    /* s = inf (rho_s underflows to 0, e.g. gamma -> 1 with tau ~ 1e300):
       P = 0, where Dl above is inf - inf */
    return (Dh == INFINITY) ? 0.0 : Eg * w * w;
}

/* ------------------------------------------------------------------------ */
/* Scalar entry points                                                       */
/* ------------------------------------------------------------------------ */

EW_INLINE int
domain4(double t, double h, double g, double d)
{
    return (t >= 0.0) & (h >= 0.0) & ew_gamma_ok(g) & (d >= 0.0) & (d <= DBL_MAX);
}

double
ew_wave_head(double t, double delta)
{
    if (!(t >= 0.0) || !(delta >= 0.0) || !(delta <= DBL_MAX))
        return NAN;
    return ew_head_of(t, delta);
}

/* U(x) for x = xh + xl >= 0. */
static double
U_of(double xh, double xl, const ew_gc *K)
{
    double Em, Mx, bh, bl, Emb, Mb;
    if (xh < EW_XTINY)
        return -K->U_esc;
    if (xh > 1400.0)
        return -0.0;
    ew_exp_dd(-xh, -xl, &Em, &Mx);
    ew_mul_dd(K->c2h, K->c2l, xh, xl, &bh, &bl);
    ew_exp_dd(-bh, -bl, &Emb, &Mb);
    return -((-Mx) / (-Mb)) * K->inv_gg1 * (Em * Emb);
}

double
ew_terminal_velocity(double h, double gamma, double delta)
{
    ew_gc K;
    double xh;
    if (!(h >= 0.0) || !ew_gamma_ok(gamma) || !(delta >= 0.0) || !(delta <= DBL_MAX))
        return NAN;
    gc_init(gamma, &K);
    xh = delta * h;
    if (xh == INFINITY)
        return -0.0;
    return U_of(xh, fma(delta, h, -xh), &K);
}

double
ew_U(double x, double gamma)
{
    return ew_terminal_velocity(x, gamma, 1.0);
}

double
ew_dU(double x, double gamma)
{
    ew_gc K;
    ew_base B;
    if (!(x >= 0.0) || !ew_gamma_ok(gamma))
        return NAN;
    if (x > 1400.0)
        return 0.0;
    gc_init(gamma, &K);
    base_robust(1.0, x, 1.0, &K, &B);
    /* U' = U V = -R Em Emb V / (gamma (gamma - 1)) */
    return -(B.R * K.inv_gg1) * (B.Em * B.Emb) * B.V;
}

/* Which composite function a slow point computes. */
enum { F_VEL, F_DEN, F_DSIMPLE, F_PRES };

static double
composite_point(int which, double t, double h, double g, double d)
{
    ew_gc K;
    ew_base B;

    if (!domain4(t, h, g, d))
        return NAN;
    if (h >= ew_wave_head(t, d)) {
        if (which == F_VEL)
            return 0.0;
        if (which == F_PRES)
            return ew_undisturbed_pressure(t, d);
        return 1.0;
    }
    gc_init(g, &K);
    if (t == INFINITY || d * t == INFINITY) {
        /* t -> infinity at fixed h: u -> U(x); rho, P -> 0 */
        if (which == F_VEL) {
            const double xh = d * h;
            return U_of(xh, fma(d, h, -xh), &K);
        }
        return 0.0;
    }
    base_robust(t, h, d, &K, &B);
    switch (which) {
    case F_VEL:
        if (B.Lh == -INFINITY)        /* eta = 0: u = U(x) */
            return -(B.R * K.inv_gg1) * (B.Em * B.Emb);
        return f_velocity(&B, &K);
    case F_DEN:
        if (B.Lh == -INFINITY)        /* eta^(-2/(gamma+1)) = inf */
            return 0.0;
        return f_density(&B, &K);
    case F_DSIMPLE:
        return f_density_simple(&B, &K);
    default:
        return f_pressure(&B, &K);
    }
}

double
ew_velocity(double t, double h, double gamma, double delta)
{
    return composite_point(F_VEL, t, h, gamma, delta);
}

double
ew_density(double t, double h, double gamma, double delta)
{
    return composite_point(F_DEN, t, h, gamma, delta);
}

double
ew_density_simple(double t, double h, double gamma, double delta)
{
    return composite_point(F_DSIMPLE, t, h, gamma, delta);
}

double
ew_pressure(double t, double h, double gamma, double delta)
{
    return composite_point(F_PRES, t, h, gamma, delta);
}

/* p * L for p = ph + pl and L = Lh + Ll; -inf stays -inf. */
static void
mul_log(double ph, double pl, double Lh, double Ll, double *zh, double *zl)
{
    if (Lh == -INFINITY) {
        *zh = -INFINITY;
        *zl = 0.0;
        return;
    }
    ew_mul_dd(ph, pl, Lh, Ll, zh, zl);
}

/* e^z, e^z - 1 for dd z, with z = -inf allowed. */
static void
exp_z(double zh, double zl, double *e, double *em1)
{
    if (zh == -INFINITY) {
        *e = 0.0;
        *em1 = -1.0;
        return;
    }
    ew_exp_dd(zh, zl, e, em1);
}

void
ew_classical(double t, double h, double gamma, double *rho, double *u, double *P)
{
    ew_gc K;
    double Lh, Ll, zh, zl, E, M;

    if (!(t >= 0.0) || !(h >= 0.0) || !ew_gamma_ok(gamma)) {
        *rho = *u = *P = NAN;
        return;
    }
    if (h >= t) {
        *rho = 1.0;
        *u = 0.0;
        *P = 1.0;
        return;
    }
    gc_init(gamma, &K);
    log_zeta(h, t, &Lh, &Ll);
    mul_log(K.ch, K.cl, Lh, Ll, &zh, &zl);
    exp_z(zh, zl, &E, &M);
    *rho = E;                                   /* zeta^(2/(gamma+1)) (13a) */
    mul_log(K.ah, K.al, Lh, Ll, &zh, &zl);
    exp_z(zh, zl, &E, &M);
    *u = K.U_esc * M;                           /* (13c)                    */
    mul_log(K.eh, K.el, Lh, Ll, &zh, &zl);
    exp_z(zh, zl, &E, &M);
    *P = E;                                     /* rho_c^gamma (13b)        */
}

void
ew_head(double t, double h, double gamma, double delta,
        double *rho, double *u, double *P)
{
    ew_gc K;
    ew_base B;
    double th, tl, T, Tl, y, ratio, gt, r, rl, Lh, Ll, zh, zl, E, M;

    if (!domain4(t, h, gamma, delta) || t == INFINITY) {
        *rho = *u = *P = NAN;
        return;
    }
    if (h >= ew_wave_head(t, delta)) {
        *rho = 1.0;
        *u = 0.0;
        *P = ew_undisturbed_pressure(t, delta);
        return;
    }
    gc_init(gamma, &K);
    th = delta * t;
    tl = fma(delta, t, -th);
    if (th == INFINITY) {
        *rho = *u = *P = NAN;
        return;
    }
    ew_two_sum(1.0, th, &T, &Tl);
    Tl += tl;
    base_robust(t, h, delta, &K, &B);
    /* eps = (tau - e^x)/tau = gap / (e^-x tau);
       rho_H1 = 1/(gamma (gamma+1) (1 - tau^(1/(2 gamma))))   (35), c = 1
       y = rho_H1 eps = -(gap/(tau-1)) ((tau-1)/expm1(log(tau)/(2 gamma)))
                        / (gamma (gamma+1) e^-x tau) */
    if (th < EW_XTINY) {
        gt = (t - h) / t;
        ratio = K.twog;
    } else {
        gt = B.gap / th;
        log_pos(T, &Lh, &Ll);
        Ll += Tl / T;
        ew_mul_dd(K.c2h, K.c2l, Lh, Ll, &zh, &zl);
        ew_exp_dd(zh, zl, &E, &M);
        ratio = th / M;
    }
    y = -gt * ratio / (K.g * (gamma + 1.0) * B.Em * T);
    ew_two_sum(1.0, y, &r, &rl);
    *rho = r;                                             /* (36a) */
    *u = y / T;                                           /* (36b) */
    if (r > 0.0) {
        log_pos(r, &Lh, &Ll);
        Ll += rl / r;
        ew_mul_dd(gamma, 0.0, Lh, Ll, &zh, &zl);
        ew_exp_dd(zh, zl, &E, &M);
        *P = E * ew_undisturbed_pressure(t, delta);       /* (36c) corrected */
    } else {
        *P = NAN;                      /* (1 + rho_H1 eps) <= 0: no power */
    }
}

void
ew_tail(double t, double h, double gamma, double delta,
        double *rho, double *u, double *P)
{
    ew_gc K;
    double Lh, Ll, zh, zl, Ec, Ea, Ma, Ee, M, lt, Brho, Arho, Ap, Bp, Au, Bu;

    if (!domain4(t, h, gamma, delta) || t == INFINITY) {
        *rho = *u = *P = NAN;
        return;
    }
    if (h >= ew_wave_head(t, delta)) {
        *rho = 1.0;
        *u = 0.0;
        *P = ew_undisturbed_pressure(t, delta);
        return;
    }
    gc_init(gamma, &K);
    log_zeta(h, t, &Lh, &Ll);
    mul_log(K.ch, K.cl, Lh, Ll, &zh, &zl);
    exp_z(zh, zl, &Ec, &M);                  /* rho_c = zeta^(2/(g+1))   */
    mul_log(K.ah, K.al, Lh, Ll, &zh, &zl);
    exp_z(zh, zl, &Ea, &Ma);                 /* zeta^((g-1)/(g+1))       */
    mul_log(K.eh, K.el, Lh, Ll, &zh, &zl);
    exp_z(zh, zl, &Ee, &M);                  /* P_c = zeta^(2g/(g+1))    */
    /* (18f), (18e), (18a-d); 3g^2 + 2g - 1 = (3g - 1)(g + 1) */
    Brho = 2.0 * (3.0 * gamma + 1.0) * delta / ((3.0 * gamma - 1.0) * (gamma + 1.0));
    Arho = (3.0 - gamma) / (2.0 * (3.0 * gamma - 1.0)) * Brho;
    Ap = gamma * Arho;
    Bp = gamma * Brho - 2.0 * delta;
    Au = -Arho / gamma - (gamma + 1.0) / (2.0 * gamma) * Brho;
    Bu = -Arho / gamma;
    lt = log(t);
    /* (17a-c): rho^(1) = h zeta^(2/(g+1)) (A + B ln t) = rho_c h (A + B ln t) */
    *rho = Ec * (1.0 + h * (Arho + Brho * lt));
    *u = K.U_esc * Ma + h * Ea * (Au + Bu * lt);
    *P = Ee * (1.0 + h * (Ap + Bp * lt));
}

/* ------------------------------------------------------------------------ */
/* Array versions: blocks, a vectorised fast path, scalar fix-ups            */
/* ------------------------------------------------------------------------ */

/* The undisturbed state (11) in branch-free form for the fast loops. */
EW_INLINE double
f_velocity_ahead(double t, double d)
{
    (void)t;
    (void)d;
    return 0.0;
}

EW_INLINE double
f_density_ahead(double t, double d)
{
    (void)t;
    (void)d;
    return 1.0;
}

#define f_density_simple_ahead f_density_ahead

/* tau^-2 for tau <= 2^1000 + 1, branch-free. */
#define f_pressure_ahead ew_undisturbed_pressure_dd

typedef void (*block_fn)(const double *T, const double *H, const double *G,
                         const double *D, double *out, int64_t *bad, int uniform);

#define EW_DEFINE_BLOCK(NAME, ATTR, FORMULA)                                  \
    ATTR static void                                                          \
    NAME(const double *restrict T, const double *restrict H,                  \
         const double *restrict G, const double *restrict D,                  \
         double *restrict out, int64_t *restrict bad, int uniform)            \
    {                                                                         \
        int i;                                                                \
        if (uniform) {                                                        \
            ew_gc K;                                                          \
            gc_init(G[0], &K);                                                \
            for (i = 0; i < EW_BLK; i++) {                                    \
                ew_base B;                                                    \
                int ok, ahd;                                                  \
                double v;                                                     \
                base_fast(T[i], H[i], D[i], &K, &B, &ok, &ahd);               \
                v = FORMULA(&B, &K);                                          \
                out[i] = ahd ? FORMULA##_ahead(T[i], D[i]) : v;               \
                bad[i] = !ok;                                                 \
            }                                                                 \
        } else {                                                              \
            for (i = 0; i < EW_BLK; i++) {                                    \
                ew_gc K;                                                      \
                ew_base B;                                                    \
                int ok, ahd;                                                  \
                double v;                                                     \
                gc_init(G[i], &K);                                            \
                base_fast(T[i], H[i], D[i], &K, &B, &ok, &ahd);               \
                v = FORMULA(&B, &K);                                          \
                out[i] = ahd ? FORMULA##_ahead(T[i], D[i]) : v;               \
                bad[i] = !ok;                                                 \
            }                                                                 \
        }                                                                     \
    }

/* Velocity with one gamma per block, in three passes over the block (the
   base and eta; log eta; the power and the product): each is a short loop
   whose iterations overlap in the processor, where the single loop is one
   long chain of dependent operations per point.  Same operations and
   roundings as base_fast and f_velocity, so the same results. */
#define EW_DEFINE_VEL_BLOCK(NAME, ATTR)                                       \
    EW_DEFINE_BLOCK(NAME##_mixed, ATTR, f_velocity)                           \
    ATTR static void                                                          \
    NAME(const double *restrict T, const double *restrict H,                  \
         const double *restrict G, const double *restrict D,                  \
         double *restrict out, int64_t *restrict bad, int uniform)            \
    {                                                                         \
        double P_eh[EW_BLK], P_c[EW_BLK], P_pre[EW_BLK], P_zl[EW_BLK];        \
        int64_t P_ahd[EW_BLK];                                                \
        ew_gc K;                                                              \
        int i;                                                                \
        if (!uniform) {                                                       \
            NAME##_mixed(T, H, G, D, out, bad, uniform);                      \
            return;                                                           \
        }                                                                     \
        gc_init(G[0], &K);                                                    \
        for (i = 0; i < EW_BLK; i++) {                                        \
            ew_base B;                                                        \
            int ok, ahd;                                                      \
            base_fast_eta(T[i], H[i], D[i], &K, &B, &P_eh[i], &P_c[i],        \
                          &ok, &ahd);                                         \
            P_pre[i] = (B.R * K.inv_gg1) * (B.Em * B.Emb);                    \
            P_ahd[i] = ahd;                                                   \
            bad[i] = !ok;                                                     \
        }                                                                     \
        for (i = 0; i < EW_BLK; i++) {                                        \
            double Lh, Ll, zh, zl;                                            \
            ew_log_dd(P_eh[i], &Lh, &Ll);                                     \
            Ll += P_c[i];                                                     \
            ew_mul_dd(K.ah, K.al, Lh, Ll, &zh, &zl);                          \
            P_eh[i] = zh;                                                     \
            P_zl[i] = zl;                                                     \
        }                                                                     \
        for (i = 0; i < EW_BLK; i++) {                                        \
            double Ea, Ma, v;                                                 \
            ew_exp_dd(P_eh[i], P_zl[i], &Ea, &Ma);                            \
            v = P_pre[i] * Ma;                                                \
            out[i] = P_ahd[i] ? 0.0 : v;                                      \
        }                                                                     \
    }

#define EW_DEFINE_BLOCKS(SUFFIX, ATTR)                                        \
    EW_DEFINE_VEL_BLOCK(vel_block_##SUFFIX, ATTR)                             \
    EW_DEFINE_BLOCK(den_block_##SUFFIX, ATTR, f_density)                      \
    EW_DEFINE_BLOCK(dsi_block_##SUFFIX, ATTR, f_density_simple)               \
    EW_DEFINE_BLOCK(pre_block_##SUFFIX, ATTR, f_pressure)

EW_DEFINE_BLOCKS(generic, )

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) \
    && (__GNUC__ >= 11) && !defined(EW_NO_AVX512)
#define EW_HAVE_V4 1
EW_DEFINE_BLOCKS(v4, __attribute__((target("arch=x86-64-v4"))))
#endif

/* Whether the CPU runs the x86-64-v4 blocks.  The answer is asked of the
   CPU once and kept (an atomic, so that threads calling at once agree
   without a lock; each may ask, all get the same answer). */
static int
cpu_has_v4(void)
{
#ifdef EW_HAVE_V4
    static _Atomic int cached = -1;
    int v = atomic_load_explicit(&cached, memory_order_relaxed);
    if (v < 0) {
        v = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")
            && __builtin_cpu_supports("avx512vl")
            && __builtin_cpu_supports("avx512bw")
            && __builtin_cpu_supports("avx512cd");
        atomic_store_explicit(&cached, v, memory_order_relaxed);
    }
    return v;
#else
    return 0;
#endif
}

static block_fn
pick_block(int which, int fast)
{
#ifdef EW_HAVE_V4
    if (fast) {
        switch (which) {
        case F_VEL: return vel_block_v4;
        case F_DEN: return den_block_v4;
        case F_DSIMPLE: return dsi_block_v4;
        default: return pre_block_v4;
        }
    }
#else
    (void)fast;
#endif
    switch (which) {
    case F_VEL: return vel_block_generic;
    case F_DEN: return den_block_generic;
    case F_DSIMPLE: return dsi_block_generic;
    default: return pre_block_generic;
    }
}

/* Pointer to the EW_BLK inputs of one block: the array itself when it is
   contiguous and the block is full, else a copy in buf (a value repeated
   along a zero stride is copied once, by the caller). */
static const double *
block_input(double *buf, const char *src, ptrdiff_t step, size_t m)
{
    size_t i;
    if (step == (ptrdiff_t)sizeof(double)) {
        if (m == EW_BLK)
            return (const double *)(const void *)src;
        memcpy(buf, src, m * sizeof(double));
    } else if (step != 0) {
        for (i = 0; i < m; i++)
            memcpy(buf + i, src + (ptrdiff_t)i * step, sizeof(double));
    }
    return buf;
}

static int
overlaps(const char *a, size_t na, const char *b, size_t nb)
{
    return (uintptr_t)a < (uintptr_t)b + nb && (uintptr_t)b < (uintptr_t)a + na;
}

static void
composite_array(int which, size_t n, char *const *args, const ptrdiff_t *steps)
{
    double buf[4][EW_BLK], O[EW_BLK];
    int64_t bad[EW_BLK];
    const block_fn blk = pick_block(which, cpu_has_v4());
    size_t start, i;
    int k, domain_error = 0;
    fenv_t env;

    /* The fast loop evaluates the formulas on points it then rejects, which
       can raise spurious flags: hold them, and raise FE_INVALID at the end
       only if a NaN came out of non-NaN arguments (out of domain). */
    feholdexcept(&env);
    for (k = 0; k < 4; k++) {             /* zero strides: fill once      */
        if (steps[k] == 0 && n > 0) {
            double v;
            memcpy(&v, args[k], sizeof v);
            for (i = 0; i < EW_BLK; i++)
                buf[k][i] = v;
        } else {
            for (i = 0; i < EW_BLK; i++)  /* harmless padding             */
                buf[k][i] = (k == 1) ? 0.5 : 1.0;
        }
    }
    for (start = 0; start < n; start += EW_BLK) {
        const size_t m = (n - start < EW_BLK) ? n - start : EW_BLK;
        const double *in[4];
        double *o = O;
        char *op = args[4] + (ptrdiff_t)start * steps[4];
        int uniform = 1;

        for (k = 0; k < 4; k++)
            in[k] = block_input(buf[k], args[k] + (ptrdiff_t)start * steps[k],
                                steps[k], m);
        if (m < EW_BLK && in[2] == buf[2])
            for (i = m; i < EW_BLK; i++)
                buf[2][i] = buf[2][0];
        if (steps[2] != 0)
            for (i = 1; i < m; i++)
                uniform &= (in[2][i] == in[2][0]);
        /* write straight into a full contiguous output block that does not
           overlap the inputs of this block */
        if (steps[4] == (ptrdiff_t)sizeof(double) && m == EW_BLK) {
            int ov = 0;
            for (k = 0; k < 4; k++)
                ov |= overlaps(op, EW_BLK * sizeof(double),
                               (const char *)in[k], EW_BLK * sizeof(double));
            if (!ov)
                o = (double *)(void *)op;
        }
        blk(in[0], in[1], in[2], in[3], o, bad, uniform);
        for (i = 0; i < m; i++)
            if (bad[i]) {
                o[i] = composite_point(which, in[0][i], in[1][i], in[2][i], in[3][i]);
                if (isnan(o[i]) && !isnan(in[0][i]) && !isnan(in[1][i])
                    && !isnan(in[2][i]) && !isnan(in[3][i]))
                    domain_error = 1;
            }
        if (o == O) {
            if (steps[4] == (ptrdiff_t)sizeof(double))
                memcpy(op, O, m * sizeof(double));
            else
                for (i = 0; i < m; i++)
                    memcpy(op + (ptrdiff_t)i * steps[4], O + i, sizeof(double));
        }
    }
    fesetenv(&env);
    if (domain_error)
        feraiseexcept(FE_INVALID);
}

void
ew_velocity_array(size_t n, char *const *args, const ptrdiff_t *steps)
{
    composite_array(F_VEL, n, args, steps);
}

void
ew_density_array(size_t n, char *const *args, const ptrdiff_t *steps)
{
    composite_array(F_DEN, n, args, steps);
}

void
ew_density_simple_array(size_t n, char *const *args, const ptrdiff_t *steps)
{
    composite_array(F_DSIMPLE, n, args, steps);
}

void
ew_pressure_array(size_t n, char *const *args, const ptrdiff_t *steps)
{
    composite_array(F_PRES, n, args, steps);
}

int
ew_analytic_simd(void)
{
    return cpu_has_v4() ? 512 : 0;
}
