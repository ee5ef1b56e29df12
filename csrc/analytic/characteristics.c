/*
 * characteristics.c -- the curves of constant density and velocity (Fig. 3).
 *
 * In the scaled variables (x, tau) of (20), i.e. delta = 1:
 *   density_curve   tau on which the simplified density (45) equals C_rho:
 *                   (50), tau = (1/C_rho - 1)/U'(x) + e^x; for delta = 0 the
 *                   classical lines (48), tau = 1 + x C_rho^(-(gamma+1)/2);
 *   velocity_curve  tau on which |u_s| of (42) equals C_u: from (42),
 *                   eta^a = 1 - C_u/|U(x)|, tau = 1 + (e^x - 1)/eta
 *                   (+inf at x = x_max, NaN beyond);
 *   x_max           the asymptote of a velocity curve, |U(x_max)| = C_u,
 *                   found by Brent's method (GSL) on log|U(x)| - log C_u.
 */
#include <float.h>
#include <math.h>

#include "common/ew_internal.h"

double
ew_density_curve(double C_rho, double x, double gamma)
{
    double dU;
    if (!(C_rho > 0.0 && C_rho <= 1.0) || !(x >= 0.0 && x < INFINITY)
        || !ew_gamma_ok(gamma))
        return NAN;
    dU = ew_dU(x, gamma);
    /* (1/C - 1) without cancellation: (1 - C)/C */
    return (1.0 - C_rho) / C_rho / dU + exp(x);
}

double
ew_density_curve_classical(double C_rho, double x, double gamma)
{
    if (!(C_rho > 0.0 && C_rho <= 1.0) || !(x >= 0.0 && x < INFINITY)
        || !ew_gamma_ok(gamma))
        return NAN;
    /* (48): C = (x/(tau - 1))^(2/(gamma+1)) */
    return 1.0 + x * exp(-0.5 * (gamma + 1.0) * log(C_rho));
}

double
ew_velocity_curve(double C_u, double x, double gamma)
{
    double U, r, eta, a;
    if (!(C_u >= 0.0) || !(x >= 0.0 && x < INFINITY) || !ew_gamma_ok(gamma))
        return NAN;
    U = -ew_U(x, gamma);                       /* |U(x)| */
    if (C_u > U)
        return NAN;                            /* beyond the asymptote */
    if (C_u == U)
        return INFINITY;
    if (x == 0.0)
        return 1.0;                            /* all curves start at the tail */
    r = C_u / U;
    a = (gamma - 1.0) / (gamma + 1.0);
    eta = exp(log1p(-r) / a);                  /* eta^a = 1 - C_u/|U| */
    if (eta == 0.0)
        return INFINITY;
    return 1.0 + expm1(x) / eta;
}

typedef struct {
    double gamma, logC;
} xmax_params;

/* log|U(x)| - log C_u, with log|U| = log(1 - e^-x) - log(1 - e^-b) - x - b
   - log(gamma (gamma - 1)), b = x/(2 gamma), from (41a): no underflow. */
static double
xmax_f(double x, void *vp)
{
    const xmax_params *p = vp;
    const double g = p->gamma, b = x / (2.0 * g);
    double logU;
    if (x < 1e-300)
        logU = log(2.0 / (g - 1.0));
    else
        logU = log(-expm1(-x)) - log(-expm1(-b)) - x - b - log(g * (g - 1.0));
    return logU - p->logC;
}

ew_status
ew_x_max(double C_u, double gamma, double *x_max)
{
    const double U_esc = 2.0 / (gamma - 1.0);
    xmax_params p;
    ew_bracket b;
    double lo = 0.0, hi = 1.0;
    ew_status st;

    if (x_max == NULL)
        return EW_EINVAL;
    *x_max = NAN;
    if (!ew_gamma_ok(gamma) || !(C_u > 0.0 && C_u < U_esc))
        return EW_EDOM;
    p.gamma = gamma;
    p.logC = log(C_u);
    /* |U| falls monotonically from U_esc at x = 0 to 0: bracket by doubling. */
    while (xmax_f(hi, &p) > 0.0) {
        lo = hi;
        hi *= 2.0;
        if (hi > 0x1p40)
            return EW_EDOM;        /* not reached for C_u > 0 (double) */
    }
    st = ew_brent(xmax_f, &p, lo, hi, 4.0 * DBL_EPSILON, 200, &b);
    *x_max = b.root;
    return st;
}
