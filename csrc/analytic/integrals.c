/*
 * integrals.c -- integral quantities of the composite solution (section 4).
 *
 *   ew_escape            E_inf = (1/2) int_0^inf U(x)^2 dx,
 *                        M_inf = int_0^inf |U(x)| dx            (52), delta = 1
 *   ew_composite_energy  (1/2) int_0^H u_s(t, h)^2 dh            (59) / 2
 *   ew_composite_momentum     int_0^H |u_s(t, h)| dh
 *   ew_swept_energy      (1 - tau^-2) / (2 delta gamma (gamma - 1))
 *   ew_approx_energy     E_a = (1 - tau^-2) / (2 delta)           (58)
 *
 * Quadrature: GSL QAGIU (semi-infinite) for (52), QAGS (adaptive with
 * extrapolation, for the integrable endpoint singularity of u_s at h = 0)
 * for the others.  Every GSL status is checked, and a result whose error
 * estimate exceeds EW_QUAD_RTOL relative is reported as EW_ETOL.
 */
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "common/ew_internal.h"

#define EW_QUAD_LIMIT 1000
#define EW_QUAD_EPSREL 1e-13

/* Accept a quadrature result: GSL's own status first, then our bound on
   the error estimate. */
static ew_status
accept(int gsl_status, double value, double abserr)
{
    ew_status st = ew_from_gsl(gsl_status);
    if (st != EW_SUCCESS)
        return st;
    if (!isfinite(value) || !(abserr <= EW_QUAD_RTOL * fabs(value)))
        return (value == 0.0 && abserr == 0.0) ? EW_SUCCESS : EW_ETOL;
    return EW_SUCCESS;
}

typedef struct {
    double gamma;
    int power;
} U_params;

static double
U_integrand(double x, void *vp)
{
    const U_params *p = vp;
    const double u = ew_U(x, p->gamma);
    return (p->power == 2) ? 0.5 * u * u : -u;
}

ew_status
ew_escape(double gamma, ew_escape_result *r)
{
    gsl_integration_workspace *w;
    U_params p;
    gsl_function F;
    int s1, s2;
    ew_status st;
    double U_esc;

    if (r == NULL)
        return EW_EINVAL;
    r->E_inf = r->M_inf = r->h_m = r->k_E = r->k_M = NAN;
    r->E_err = r->M_err = NAN;
    if (!ew_gamma_ok(gamma))
        return EW_EDOM;
    w = gsl_integration_workspace_alloc(EW_QUAD_LIMIT);
    if (w == NULL)
        return EW_ENOMEM;
    p.gamma = gamma;
    F.function = U_integrand;
    F.params = &p;
    p.power = 2;
    s1 = gsl_integration_qagiu(&F, 0.0, 0.0, EW_QUAD_EPSREL, EW_QUAD_LIMIT, w,
                               &r->E_inf, &r->E_err);
    p.power = 1;
    s2 = gsl_integration_qagiu(&F, 0.0, 0.0, EW_QUAD_EPSREL, EW_QUAD_LIMIT, w,
                               &r->M_inf, &r->M_err);
    gsl_integration_workspace_free(w);
    st = accept(s1, r->E_inf, r->E_err);
    if (st == EW_SUCCESS)
        st = accept(s2, r->M_inf, r->M_err);
    U_esc = 2.0 / (gamma - 1.0);
    r->h_m = r->M_inf * r->M_inf / (2.0 * r->E_inf);       /* (56)  */
    r->k_E = r->E_inf / (U_esc * U_esc);                    /* (53a) */
    r->k_M = r->M_inf / U_esc;                              /* (53b) */
    return st;
}

typedef struct {
    double t, gamma, delta;
    int power;
} us_params;

static double
us_integrand(double h, void *vp)
{
    const us_params *p = vp;
    const double u = ew_velocity(p->t, h, p->gamma, p->delta);
    return (p->power == 2) ? 0.5 * u * u : -u;
}

static ew_status
composite_integral(double t, double gamma, double delta, int power,
                   double *value, double *abserr)
{
    gsl_integration_workspace *w;
    us_params p;
    gsl_function F;
    double H, U_esc, a;
    int s;

    if (value == NULL || abserr == NULL)
        return EW_EINVAL;
    *value = *abserr = NAN;
    if (!(t >= 0.0 && t < INFINITY) || !ew_gamma_ok(gamma)
        || !(delta >= 0.0 && delta < INFINITY))
        return EW_EDOM;
    H = ew_wave_head(t, delta);
    if (H == 0.0) {
        *value = *abserr = 0.0;
        return EW_SUCCESS;
    }
    if (delta == 0.0) {
        /* classical (13): u = -U_esc (1 - zeta^a), closed form */
        U_esc = 2.0 / (gamma - 1.0);
        a = (gamma - 1.0) / (gamma + 1.0);
        if (power == 2)
            *value = 0.5 * t * U_esc * U_esc
                     * (1.0 - 2.0 / (1.0 + a) + 1.0 / (1.0 + 2.0 * a));
        else
            *value = t * U_esc * (1.0 - 1.0 / (1.0 + a));
        *abserr = 0.0;
        return EW_SUCCESS;
    }
    w = gsl_integration_workspace_alloc(EW_QUAD_LIMIT);
    if (w == NULL)
        return EW_ENOMEM;
    p.t = t;
    p.gamma = gamma;
    p.delta = delta;
    p.power = power;
    F.function = us_integrand;
    F.params = &p;
    s = gsl_integration_qags(&F, 0.0, H, 0.0, EW_QUAD_EPSREL, EW_QUAD_LIMIT, w,
                             value, abserr);
    gsl_integration_workspace_free(w);
    return accept(s, *value, *abserr);
}

ew_status
ew_composite_energy(double t, double gamma, double delta,
                    double *value, double *abserr)
{
    return composite_integral(t, gamma, delta, 2, value, abserr);
}

ew_status
ew_composite_momentum(double t, double gamma, double delta,
                      double *value, double *abserr)
{
    return composite_integral(t, gamma, delta, 1, value, abserr);
}

/* (1 - tau^-2)/delta = (tau - 1)(tau + 1)/(delta tau^2) = t (2 + delta t)/tau^2,
   which is 2 t at delta = 0 and has no cancellation. */
static double
one_minus_tau2_over_delta(double t, double delta)
{
    const double tau = 1.0 + delta * t;
    if (tau == INFINITY)
        return 0.0;
    return (t / tau) * ((2.0 + delta * t) / tau);
}

double
ew_swept_energy(double t, double gamma, double delta)
{
    if (!(t >= 0.0) || !ew_gamma_ok(gamma) || !(delta >= 0.0 && delta < INFINITY))
        return NAN;
    if (t == INFINITY)
        return (delta == 0.0) ? INFINITY
                              : 1.0 / (2.0 * delta * gamma * (gamma - 1.0));
    return one_minus_tau2_over_delta(t, delta) / (2.0 * gamma * (gamma - 1.0));
}

double
ew_approx_energy(double t, double delta)
{
    if (!(t >= 0.0) || !(delta >= 0.0 && delta < INFINITY))
        return NAN;
    if (t == INFINITY)
        return (delta == 0.0) ? INFINITY : 1.0 / (2.0 * delta);
    return 0.5 * one_minus_tau2_over_delta(t, delta);
}

double
ew_energy_factor(double gamma, double alpha_t)
{
    return 0.25 * gamma * alpha_t;
}
