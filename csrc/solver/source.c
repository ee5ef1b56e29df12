/*
 * source.c -- the sink of (8c), integrated exactly.
 *
 * At fixed specific volume (8c) reads dP/dt = -2 delta rho^(1/2) P^(3/2),
 * so P^(-1/2) grows linearly in time (docs/verification.md, "The model"):
 *     P(t + tau) = (P^(-1/2) + delta sqrt(rho) tau)^(-2) = P q^2,
 *     q = 1 / (1 + delta tau C),   C = sqrt(rho P).
 * e = P/(gamma (gamma-1) rho) and C scale with q^2 and q: one division per
 * cell and no square root.  The removed energy e (1 - q^2) is formed as
 * e x (2 + x) q^2 with x = delta tau C, which has no cancellation when
 * delta tau is tiny.
 *
 * The integrator (solver/driver.c) applies this in Strang splitting,
 * sink(dt/2) hydro(dt) sink(dt/2).  The hydro step is given, instead of the
 * mid-step pressure P_m, the exact time average over the step of the
 * sink-only evolution through P_m.  With M = P_m^(-1/2) and
 * c = delta sqrt(rho) dt/2, P^(-1/2) runs from M - c to M + c, and
 *     (1/dt) integral P dt = 1/((M - c)(M + c)) = P_m / (1 - y^2),
 *     y = (delta dt/2) sqrt(rho P_m) < 1.
 * This changes the scheme at O(dt^2) only (second order is kept) but makes
 * the undisturbed gas feed the hydro step exactly 1/(tau_n tau_{n+1}), the
 * time average of (11b) over the step, which is also the pressure of the
 * right boundary flux.  The momentum budget d/dt integral u dh =
 * -(1/gamma) tau^-2 is then integrated exactly and the undisturbed cells
 * stay in equilibrium with that boundary.
 *
 * The dense gas (params.dense) has its own loops in solver/eos.c: its sink
 * rate is delta g_0 rho T^(1/2) = delta C g_0/sqrt(K) instead of delta C.
 */
#include <string.h>

#include "solver/solver_internal.h"

double
ew_sv_sink(ew_sv_state *s, const ew_sv_params *p, double tau)
{
    const size_t n = s->n;
    const double dt = p->delta * tau;
    double *restrict e = s->e, *restrict P = s->P, *restrict C = s->C;
    const double *restrict dh = s->dh;
    double loss = 0.0;
    size_t i;

    if (p->dense)
        return ew_sv_eos_sink(s, p, tau);   /* solver/eos.c */
    if (dt == 0.0)
        return 0.0;
    for (i = 0; i < n; i++) {
        double x = dt * C[i];
        double q = 1.0 / (1.0 + x);
        double q2 = q * q;
        loss += e[i] * x * (2.0 + x) * q2 * dh[i];
        e[i] *= q2;
        P[i] *= q2;
        C[i] *= q;
    }
    return loss;
}

void
ew_sv_flux_pressure(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    const size_t n = s->n;
    const double a = 0.5 * p->delta * dt;
    const double *restrict P = s->P, *restrict C = s->C;
    double *restrict Pf = s->Pf;
    size_t i;

    if (p->dense) {
        ew_sv_eos_flux_pressure(s, p, dt);  /* solver/eos.c */
        return;
    }
    if (a == 0.0) {
        memcpy(Pf, P, n * sizeof *Pf);
        return;
    }
    for (i = 0; i < n; i++) {
        double y = a * C[i];
        Pf[i] = P[i] / (1.0 - y * y);
    }
}

double
ew_sv_sink_flux_pressure(ew_sv_state *s, const ew_sv_params *p, double tau,
                         double dt)
{
    /* ew_sv_sink(tau) then ew_sv_flux_pressure(dt), in one sweep over the
       cells instead of two: the same operations on each cell in the same
       order, so the same bits, with P and C read once. */
    const size_t n = s->n;
    const double d = p->delta * tau, a = 0.5 * p->delta * dt;
    double *restrict e = s->e, *restrict P = s->P, *restrict C = s->C;
    double *restrict Pf = s->Pf;
    const double *restrict dh = s->dh;
    double loss = 0.0;
    size_t i;

    if (d == 0.0 || a == 0.0 || p->dense) {
        loss = ew_sv_sink(s, p, tau);
        ew_sv_flux_pressure(s, p, dt);
        return loss;
    }
    for (i = 0; i < n; i++) {
        const double x = d * C[i];
        const double q = 1.0 / (1.0 + x);
        const double q2 = q * q;
        const double Pi = P[i] * q2, Ci = C[i] * q, y = a * Ci;
        loss += e[i] * x * (2.0 + x) * q2 * dh[i];
        e[i] *= q2;
        P[i] = Pi;
        C[i] = Ci;
        Pf[i] = Pi / (1.0 - y * y);
    }
    return loss;
}

double
ew_sv_sink_cfl(ew_sv_state *s, const ew_sv_params *p, double tau, double *m)
{
    /* ew_sv_sink(tau) then ew_sv_cfl_max over the cells, in one sweep: the
       same operations on each cell, and a maximum does not depend on the
       order in which it is taken. */
    const size_t n = s->n;
    const double d = p->delta * tau, hd = 0.5 * p->delta;
    double *restrict e = s->e, *restrict P = s->P, *restrict C = s->C;
    const double *restrict dh = s->dh, *restrict idh = s->idh;
    double loss = 0.0, mx = 0.0;
    size_t i;

    if (d == 0.0 || p->dense) {
        loss = ew_sv_sink(s, p, tau);
        *m = ew_sv_cfl_max(s, p, 0, n);
        return loss;
    }
    for (i = 0; i < n; i++) {
        const double x = d * C[i];
        const double q = 1.0 / (1.0 + x);
        const double q2 = q * q;
        const double Ci = C[i] * q, a = idh[i] - hd;
        const double c = Ci * (a > 0.0 ? a : 0.0);
        loss += e[i] * x * (2.0 + x) * q2 * dh[i];
        e[i] *= q2;
        P[i] *= q2;
        C[i] = Ci;
        mx = c > mx ? c : mx;
    }
    *m = mx;
    return loss;
}
