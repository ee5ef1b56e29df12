/*
 * init.c -- initial states of the solver.
 *
 * The default start is the physical one: at t = 0 the gas is at rest,
 * rho = 1, u = 0, P = 1 (11), and vacuum borders it at h = 0; only the
 * `buffer` cells next to the vacuum are active.
 *
 * The alternative start (t0 > 0) takes the mass averages of V, u and
 * E = e + u^2/2 over each cell of the classical centred rarefaction (13)
 * at t0, in closed form (the integrands are powers of s = h/t0):
 *     V = s^(-2/(g+1)),  u = -U (1 - s^k),  e = s^(2k)/(g (g-1)),
 *     k = (g-1)/(g+1),  U = 2/(g-1),
 * and e_i = <E> - <u>^2/2 (>= 0 by Jensen's inequality).  For delta > 0 (13)
 * is not the solution at t0: its error is O(delta t0) in a region of mass
 * t0, so the integrals carry an error of order delta t0^2 (the momentum
 * is then t0/gamma instead of t0/(gamma tau0)).  Ahead of h = t0 the state
 * is the undisturbed (11) at t0.
 *
 * The dense gas (solver/eos.c) starts from its own centred rarefaction
 * (D8) at t0, which covers 0 < h < c0 t0 (C = rho c = h/t along it,
 * c0 = c(phi0)).  Its cell averages need no quadrature of V, u or E over
 * the cell: the fan is self-similar, so the integrals over [0, h(s)] of V,
 * u and E = e + u^2/2 are t0 times
 *     xi + U,   u C - P/gamma,   E C - P u/gamma
 * at the point s (the volume is the distance from the front; the other two
 * are the balances u_t + P_h/gamma = 0 and E_t + (P u)_h/gamma = 0 of the
 * part [0, h] swept at the speed C), and a cell's integral is the
 * difference at its faces.  Only u + U = p int_0^s sqrt(f) (the Riemann
 * invariant, D8) is a quadrature.  With Z = K = 1 these are the closed
 * forms above.  For delta > 0 the treatment is the dilute one: the fan of
 * delta = 0, and ahead of it the undisturbed gas cooled to t0.
 */
#include <math.h>

#include "solver/solver_internal.h"

void
ew_sv_init_undisturbed(ew_sv_state *s, const ew_sv_params *p, size_t i0,
                       size_t i1, double t)
{
    /* the dense gas: T = tau^-2 with its own cooling rate dd, P = Z T and
       C = c0 T^(1/2) (solver/eos.c); the dilute products are exact */
    const double T = ew_undisturbed_pressure(t, p->dd);
    const double P = p->P0 * T;
    const double e = T / p->ggm1;
    const double C = p->c0 * sqrt(T);
    size_t i;

    for (i = i0; i < i1; i++) {
        s->V[i] = 1.0;
        s->u[i] = 0.0;
        s->e[i] = e;
        s->rho[i] = 1.0;
        s->P[i] = P;
        s->C[i] = C;
        s->Pf[i] = P;
    }
    if (p->relax)
        ew_sv_relax_undisturbed(s, p, i0, i1, e);    /* solver/relax.c */
}

/* integral over [a, b] (a, b in [0, t0]) of (h/t0)^m dh, m > -1 */
static double
power_integral_impl(double a, double b, double t0, double m)
{
    const double m1 = m + 1.0;
    return t0 * (pow(b / t0, m1) - pow(a / t0, m1)) / m1;
}

/* The mass averages of cell i from its integrals IV, Iu, IE over mass m. */
static void
cell_state_impl(ew_sv_state *s, const ew_sv_params *p, size_t i, double m,
                double IV, double Iu, double IE)
{
    const double V = IV / m, u = Iu / m, E = IE / m;
    s->V[i] = V;
    s->u[i] = u;
    s->e[i] = E - 0.5 * u * u;
    s->rho[i] = 1.0 / V;
    ew_sv_eos_state(p, s->rho[i], s->e[i], &s->P[i], &s->C[i]);
    s->Pf[i] = s->P[i];
}

/* The dense start (see the top). */
static size_t
init_dense_impl(ew_sv_state *s, const ew_sv_params *p, size_t n, double t0)
{
    const double head = p->c0 * t0, J = ew_sv_eos_fan_total(p);
    const double e_rest = ew_undisturbed_pressure(t0, p->dd) / p->ggm1;
    double Fa[3] = {0.0, 0.0, 0.0}, Fb[3];
    size_t i, fan = 0;

    ew_sv_init_undisturbed(s, p, 0, n, t0);
    for (i = 0; i < n; i++) {
        const double a = s->hf[i], b = s->hf[i + 1];
        const double bf = fmin(b, head);
        double IV, Iu, IE;
        int k;

        if (a >= head)
            break;
        fan++;
        /* Step 1. the fan part [a, bf]: differences at the faces */
        ew_sv_eos_fan_point(p, J, bf / t0, Fb);
        IV = t0 * (Fb[0] - Fa[0]);
        Iu = t0 * (Fb[1] - Fa[1]);
        IE = t0 * (Fb[2] - Fa[2]);
        for (k = 0; k < 3; k++)
            Fa[k] = Fb[k];
        /* Step 2. the undisturbed part [bf, b] of the head cell, at rest */
        if (b > bf) {
            IV += b - bf;
            IE += (b - bf) * e_rest;
        }
        cell_state_impl(s, p, i, b - a, IV, Iu, IE);
    }
    return fan;
}

size_t
ew_sv_init_classical(ew_sv_state *s, const ew_sv_params *p, size_t n,
                     double t0)
{
    const double g = p->gamma;
    const double k = (g - 1.0) / (g + 1.0);
    const double U = p->esc;
    size_t i, fan = 0;

    if (p->dense)
        return init_dense_impl(s, p, n, t0);
    ew_sv_init_undisturbed(s, p, 0, n, t0);
    for (i = 0; i < n; i++) {
        double a = s->hf[i], b = s->hf[i + 1];
        double m = b - a;
        double bf, IV, Iu, IE;

        if (a >= t0)
            break;
        fan++;
        bf = fmin(b, t0);
        /* Step 1. Integrals over the fan part [a, bf]. */
        {
            double Ik = power_integral_impl(a, bf, t0, k);
            double I2k = power_integral_impl(a, bf, t0, 2.0 * k);
            double Iv = power_integral_impl(a, bf, t0, -2.0 / (g + 1.0));
            double w = bf - a;
            IV = Iv;
            Iu = -U * (w - Ik);
            IE = 0.5 * U * U * (w - 2.0 * Ik + I2k) + I2k / p->ggm1;
        }
        /* Step 2. The undisturbed part [bf, b] of the head cell, at rest. */
        if (b > bf) {
            double w = b - bf;
            IV += w;
            IE += w * ew_undisturbed_pressure(t0, p->delta) / p->ggm1;
        }
        /* Step 3. Mass averages and the derived state. */
        {
            double V = IV / m, u = Iu / m, E = IE / m;
            double e = E - 0.5 * u * u;
            s->V[i] = V;
            s->u[i] = u;
            s->e[i] = e;
            s->rho[i] = 1.0 / V;
            s->P[i] = p->ggm1 * s->rho[i] * e;
            s->C[i] = sqrt(s->rho[i] * s->P[i]);
            s->Pf[i] = s->P[i];
        }
    }
    return fan;
}
