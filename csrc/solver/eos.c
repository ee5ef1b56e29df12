/*
 * eos.c -- the dense (Enskog) gas in the solver: equation of state,
 * isentropes, sink and Riemann solvers for a general convex EOS.
 *
 * The closure is that of closure/dense.c (docs/closure.md, "The dense
 * gas"), with b = 2(1 + e), phi = phi0 rho and the dilute closure's gamma.
 * In the solver's units (7), with a_0 the sound speed of the dilute gas at
 * T_0 and P in units of the dilute P_0 = rho_0 T_0 (u_t + P_h/gamma = 0):
 *
 *   T = gamma (gamma - 1) e                 (e per unit mass, as dilute)
 *   P = rho T Z(phi)                                               (D2)
 *   C^2 = -(1/gamma) dP/dV|_s = rho^2 T K(phi)                     (D5)
 *   S = e V^(gamma-1) exp(-(gamma-1) b G(phi)) along particle paths (D4)
 *   dT/dt = -2 delta g_0 rho T^(3/2) at fixed V (the sink, D6),
 *
 * so that the dilute formulas are the case Z = K = g_0 = 1, G = 0.  The
 * local isentropic exponent is Gamma = d ln P/d ln rho|_s = gamma C^2/(rho P)
 * = gamma K/Z, a function of rho alone.
 *
 * The sink at fixed V keeps the dilute form: T^(-1/2) grows linearly, by
 * delta g_0 rho tau, so q = 1/(1 + x) with x = delta tau C g_0/sqrt(K), and
 * e, P scale with q^2 and C with q (source.c for the dilute gas).  The
 * undisturbed gas (rho = 1) cools like T = (1 + dd t)^-2 with
 * dd = delta g_0(phi0), its Lagrangian sound speed is c0/(1 + dd t),
 * c0 = sqrt(K(phi0)), and its head is H = c0 ln(1 + dd t)/dd.
 *
 * Riemann solvers.  The acoustic solver needs only the impedances C, so it
 * is unchanged; its fallbacks follow Colella & Glaz (J. Comput. Phys. 59,
 * 1985).  Strong rarefactions are solved exactly on the isentropes (D4) of
 * the two sides: Newton's method in ln P* on
 *     f(P) = u_R - I_R(P) - (u_L + I_L(P)) = 0,
 *     I_K(P) = int c/rho drho along side K's isentrope, down to P,
 *     df/d ln P = P (1/(gamma C_L*) + 1/(gamma C_R*)),
 * started from the solution for two local polytropes of exponents
 * Gamma_K = gamma K/Z (Newton's method in ln P* on
 *     e_L ((P/P_L)^z_L - 1) + e_R ((P/P_R)^z_R - 1) + u_R - u_L = 0,
 *     e_K = 2 a_K/(Gamma_K - 1),  z_K = (Gamma_K - 1)/(2 Gamma_K),
 *     a_K^2 = Gamma_K P_K/(gamma rho_K),
 * convex and increasing in ln P*), which also stands where the exact
 * iteration leaves the range of doubles; vacuum (P* = 0) when u_R - u_L
 * is at least the sum of the two sides' escape speeds.  The two-shock
 * correction takes the shock impedance of each side's polytrope,
 *     W_K = C_K sqrt(1 + (Gamma_K + 1)/(2 Gamma_K) (P0/P_K - 1))^+.
 * With Z = K = 1 both are the dilute solvers of riemann.c.
 *
 * The vacuum edge.  At h -> 0 the density, and so phi, vanishes, and the
 * front moves at the escape speed U_esc(phi0) of the whole isentrope (D7)
 * from the closure's quadrature; cell 0 is given the profile of the dense
 * gas's own centred rarefaction (the table below), and the Hancock half
 * step of its face takes that fan's own slopes d ln P/d ln h and
 * d ln(u + U)/d ln h, not the dilute 2 gamma/(gamma + 1) times the local
 * exponent (which above phi0 of about 0.45 drove the face faster than the
 * front, opened a vacuum at face 1 and squeezed cell 0 past close
 * packing).  Before the fan covers
 * cell 0, face 0 moves with the escape speed of the cell's own isentrope
 * (ew_sv_eos_escape).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "solver/solver_internal.h"

/* ---- the equation of state ---------------------------------------------- */

void
ew_sv_eos_params(ew_sv_params *p, const ew_solver_config *c)
{
    double Z, K, G, g;

    p->phi0 = c->solid_fraction;
    p->dense = c->solid_fraction > 0.0;
    p->gas.e = c->restitution;
    p->gas.gamma = c->gamma;
    p->gas.g0_form = c->g0_form;
    p->c0 = 1.0;
    p->dd = c->delta;
    p->P0 = 1.0;
    p->U = p->esc;
    p->fan = NULL;
    if (!p->dense)
        return;
    g = ew_dense_factors(&p->gas, p->phi0, &Z, &K, &G);
    p->c0 = sqrt(K);
    p->dd = c->delta * g;
    p->P0 = Z;
}

static void ew_sv_eos_fan(const ew_sv_params *p, ew_sv_fan *fan);

ew_status
ew_sv_eos_init(ew_sv_params *p, ew_sv_fan *fan)
{
    double U, err;
    ew_status st;

    if (!p->dense)
        return EW_SUCCESS;
    st = ew_dense_escape_speed(&p->gas, p->phi0, &U, &err);
    if (st != EW_SUCCESS)
        return st;
    p->U = U;
    ew_sv_eos_fan(p, fan);
    p->fan = fan;
    return EW_SUCCESS;
}

/* Z, K and G at the density rho; g_0 returned.  A density beyond close
   packing gives NaN factors (the state is then reported as not finite). */
static inline double
factors_impl(const ew_sv_params *p, double rho, double *Z, double *K,
             double *G)
{
    const double phi = p->phi0 * rho;
    if (!(phi >= 0.0 && phi < EW_SOLID_FRACTION_MAX)) {
        *Z = *K = *G = NAN;
        return NAN;
    }
    return ew_dense_factors(&p->gas, phi, Z, K, G);
}

void
ew_sv_eos_state(const ew_sv_params *p, double rho, double e, double *P,
                double *C)
{
    double Z, K, G;
    const double T = p->ggm1 * e;
    factors_impl(p, rho, &Z, &K, &G);
    *P = rho * T * Z;                                       /* (D2) */
    *C = rho * sqrt(T * K);                                 /* (D5) */
}

double
ew_sv_eos_impedance(const ew_sv_params *p, double rho, double P)
{
    double Z, K, G;
    factors_impl(p, rho, &Z, &K, &G);
    return sqrt(rho * P * K / Z);
}

/* The local isentropic exponent gamma K/Z at rho. */
static inline double
exponent_impl(const ew_sv_params *p, double rho)
{
    double Z, K, G;
    factors_impl(p, rho, &Z, &K, &G);
    return p->gamma * K / Z;
}

double
ew_sv_eos_entropy(const ew_sv_params *p, double e, double V)
{
    double Z, K, G;
    factors_impl(p, 1.0 / V, &Z, &K, &G);
    return e * pow(V, p->gm1) * exp(-p->gm1 * 2.0 * (1.0 + p->gas.e) * G);
}

double
ew_sv_eos_entropy_e(const ew_sv_params *p, double S, double V)
{
    double Z, K, G;
    factors_impl(p, 1.0 / V, &Z, &K, &G);
    return S * pow(V, -p->gm1) * exp(p->gm1 * 2.0 * (1.0 + p->gas.e) * G);
}

/* The isothermal state T = 1 (gravity.c's hydrostatic layer): P = rho Z
   with phi = phi0 rho, so phi Z(phi) = phi0 P, increasing in phi on
   [0, phi_max); bisection in phi until the bracket stops shrinking (at
   most 200 halvings), since P spans many decades over a layer and Z is
   steep near close packing.  The pressure of the densest state is that
   of the largest double below phi_max (finite for Torquato's g_0 too). */
double
ew_dense_isothermal_limit(const ew_dense_gas *gas, double phi0)
{
    const double phi = nextafter(EW_SOLID_FRACTION_MAX, 0.0);
    double Z, K, G;
    ew_dense_factors(gas, phi, &Z, &K, &G);
    return phi * Z / phi0;
}

double
ew_dense_isothermal_rho(const ew_dense_gas *gas, double phi0, double P)
{
    double lo = 0.0, hi = nextafter(EW_SOLID_FRACTION_MAX, 0.0);
    const double target = phi0 * P;
    int it;

    if (!(P >= 0.0 && P <= ew_dense_isothermal_limit(gas, phi0)))
        return NAN;
    for (it = 0; it < 200; it++) {
        const double mid = 0.5 * (lo + hi);
        double Z, K, G;
        if (!(mid > lo && mid < hi))
            break;
        ew_dense_factors(gas, mid, &Z, &K, &G);
        if (mid * Z < target)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi) / phi0;
}

/* A bed packed at the floor (gravity.c stops the run there): a cell the
   last step pressed beyond close packing, where the equation of state
   ends (NaN), reports the P and C of the densest state, phi just below
   phi_max, at its T; the others are unchanged. */
void
ew_sv_eos_packed(ew_sv_state *s, const ew_sv_params *p)
{
    const double phi = nextafter(EW_SOLID_FRACTION_MAX, 0.0);
    size_t i;

    for (i = 0; i < s->n; i++) {
        double Z, K, G, T;
        if (p->phi0 * s->rho[i] < EW_SOLID_FRACTION_MAX)
            continue;
        ew_dense_factors(&p->gas, phi, &Z, &K, &G);
        T = p->ggm1 * s->e[i];
        s->P[i] = s->rho[i] * T * Z;
        s->C[i] = s->rho[i] * sqrt(T * K);
    }
}

/* The pressure at a reflecting wall (the bottom of a finite layer) from
   the face state (rho, u, P, C) of the cell next to it, as the symmetric
   Riemann problem u* = 0: a compression (u > 0, toward the wall) takes the
   acoustic P + gamma C u; a rarefaction the local polytrope of exponent
   Gamma = gamma K/Z at rho, P (1 + (Gamma - 1) u/(2 a))^(2 Gamma/(Gamma - 1)),
   a^2 = Gamma P/(gamma rho) (0 past its vacuum).  With Z = K = 1 it is the
   dilute wall of boundary.c. */
double
ew_sv_eos_wall_pressure(const ew_sv_params *p, double rho, double u, double P,
                        double C)
{
    double Gm, a, b;
    if (u >= 0.0)
        return P + p->gamma * C * u;
    Gm = exponent_impl(p, rho);
    a = sqrt(Gm * P / (p->gamma * rho));
    b = 1.0 + 0.5 * (Gm - 1.0) * u / a;
    return b > 0.0 ? P * pow(b, 2.0 * Gm / (Gm - 1.0)) : 0.0;
}

/* 8-point Gauss-Legendre on [0, 1]: nodes and weights. */
static const double gl_x[8] = {
    0.01985507175123188, 0.10166676129318664, 0.23723379504183550,
    0.40828267875217510, 0.59171732124782490, 0.76276620495816450,
    0.89833323870681336, 0.98014492824876812};
static const double gl_w[8] = {
    0.05061426814518813, 0.11119051722668724, 0.15685332293894364,
    0.18134189168918099, 0.18134189168918099, 0.15685332293894364,
    0.11119051722668724, 0.05061426814518813};

/* 8-point Gauss-Legendre of sqrt(exp(bb (G(phi') - G)) K(phi')) ds over
   [a, b] of s = (rho'/rho)^((gamma-1)/2) on the isentrope through rho (of
   G(phi0 rho) = G), the integrand of (D7). */
static double
escape_s_impl(const ew_sv_params *p, double rho, double G, double a, double b)
{
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    double sum = 0.0;
    int j;
    for (j = 0; j < 8; j++) {
        double Zj, Kj, Gj;
        const double sj = a + (b - a) * gl_x[j];
        factors_impl(p, rho * pow(sj, p->esc), &Zj, &Kj, &Gj);
        sum += gl_w[j] * sqrt(exp(bb * (Gj - G)) * Kj);
    }
    return (b - a) * sum;
}

/* The same above Torquato's kink phi_f, in v = ln(w/w0), w = phi_c - phi',
   w0 = phi_c - phi (phi = phi0 rho > phi_f), as closure/dense.c does for
   (D7): the integrand has a peak of height ~ 1/w0 and width ~ w0 at s = 1,
   and sqrt(f) |ds/dv| = sqrt(f) s w/(p phi') is bounded and smooth in v on
   [0, v_f], v_f = ln((phi_c - phi_f)/w0).  8-point Gauss-Legendre on
   [va, vb] (v = 0 is s = 1). */
static double
escape_pole_impl(const ew_sv_params *p, double rho, double G, double va,
                 double vb)
{
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    const double phi = p->phi0 * rho, w0 = EW_PHI_RCP - phi;
    double sum = 0.0;
    int j;
    for (j = 0; j < 8; j++) {
        double Zj, Kj, Gj;
        const double w = w0 * exp(va + (vb - va) * gl_x[j]);
        const double phij = EW_PHI_RCP - w;
        const double sj = pow(phij / phi, 1.0 / p->esc);
        factors_impl(p, phij / p->phi0, &Zj, &Kj, &Gj);
        sum += gl_w[j] * sqrt(exp(bb * (Gj - G)) * Kj) * sj * w
               / (p->esc * phij);
    }
    return (vb - va) * sum;
}

/* v_f of escape_pole_impl for the isentrope through rho. */
static inline double
pole_vf_impl(const ew_sv_params *p, double rho)
{
    return log((EW_PHI_RCP - EW_PHI_FREEZING) / (EW_PHI_RCP - p->phi0 * rho));
}

double
ew_sv_eos_escape(const ew_sv_params *p, double rho, double P)
{
    /* With s = (rho'/rho)^((gamma-1)/2) (closure/dense.c, D7):
       int_0^rho c/rho' drho' = (2/(gamma-1)) T^(1/2) int_0^1
       sqrt(exp((gamma-1) b (G(phi') - G(phi))) K(phi')) ds,
       8-point Gauss-Legendre in s; for Torquato's g_0 above its kink split
       there, and the part above in v (escape_pole_impl).  Relative error of
       the whole isentrope's speed against the closure's QAGS (gamma = 5/3,
       e = 0.9): 3.3e-5 at phi = 0.4, 1.0e-2 at 0.6 and 3.0e-2 at 0.6399
       (Carnahan-Starling); Torquato above the kink 4.5e-4 at 0.5, 1.2e-4 at
       0.6, 4.0e-7 at 0.6398, where the single rule in s missed by 0.99. */
    double Z, K, G, T, sum;

    factors_impl(p, rho, &Z, &K, &G);
    T = P / (rho * Z);
    if (p->gas.g0_form == EW_G0_TORQUATO
        && p->phi0 * rho > EW_PHI_FREEZING) {
        const double sf = pow(EW_PHI_FREEZING / (p->phi0 * rho), 1.0 / p->esc);
        sum = escape_s_impl(p, rho, G, 0.0, sf)
              + escape_pole_impl(p, rho, G, 0.0, pole_vf_impl(p, rho));
    } else {
        sum = escape_s_impl(p, rho, G, 0.0, 1.0);
    }
    return p->esc * sqrt(T) * sum;
}

/* ---- the centred fan at delta = 0 (the start at t0 > 0, init.c) ------- */

typedef double (*rule_fn)(const ew_sv_params *, double, double, double,
                          double);

/* Composite 8-point Gauss-Legendre, FAN_PANELS equal panels of [a, b], on
   the fan's isentrope (rho = 1, G0).  Not adaptive: next to Torquato's
   pole G is rounded to about 1e-12 relative (phi_c - phi from phi), so no
   error test could settle there. */
#define FAN_PANELS 16
static double
composite_impl(const ew_sv_params *p, rule_fn rule, double G0, double a,
               double b)
{
    const double hp = (b - a) / FAN_PANELS;
    double sum = 0.0;
    int k;
    for (k = 0; k < FAN_PANELS; k++)
        sum += rule(p, 1.0, G0, a + k * hp,
                    (k == FAN_PANELS - 1) ? b : a + (k + 1) * hp);
    return sum;
}

/* I(s) = int_0^s sqrt(f) ds' on the fan's isentrope: u + U = p I(s) (D8);
   above Torquato's kink in v (escape_pole_impl). */
static double
fan_integral_impl(const ew_sv_params *p, double G0, double s)
{
    const double w0 = EW_PHI_RCP - p->phi0;
    double sf, w;
    if (!(p->gas.g0_form == EW_G0_TORQUATO && p->phi0 > EW_PHI_FREEZING))
        return composite_impl(p, escape_s_impl, G0, 0.0, s);
    sf = pow(EW_PHI_FREEZING / p->phi0, 1.0 / p->esc);
    if (s <= sf)
        return composite_impl(p, escape_s_impl, G0, 0.0, s);
    w = EW_PHI_RCP - p->phi0 * pow(s, p->esc);
    return composite_impl(p, escape_s_impl, G0, 0.0, sf)
           + composite_impl(p, escape_pole_impl, G0,
                                 w > w0 ? log(w / w0) : 0.0,
                                 pole_vf_impl(p, 1.0));
}

/* C = rho c = s^(p+1) sqrt(f) on the fan at s (T_0 = 1). */
static double
fan_C_impl(const ew_sv_params *p, double G0, double s)
{
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    const double rho = pow(s, p->esc);
    double Z, K, G;
    factors_impl(p, rho, &Z, &K, &G);
    return rho * s * sqrt(exp(bb * (G - G0)) * K);
}

double
ew_sv_eos_fan_total(const ew_sv_params *p)
{
    double Z, K, G0;
    factors_impl(p, 1.0, &Z, &K, &G0);
    return fan_integral_impl(p, G0, 1.0);
}

void
ew_sv_eos_fan_point(const ew_sv_params *p, double J, double chi,
                    double out[3])
{
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    double Z, K, G, G0, lo = 0.0, hi = 1.0, sv, rho, T, c, C, uU, u, P, E;
    int it;

    factors_impl(p, 1.0, &Z, &K, &G0);
    /* Step 1. s where C(s) = chi: bisection (C increases along the fan) */
    if (!(chi > 0.0)) {
        out[0] = out[1] = out[2] = 0.0;       /* the vacuum end */
        return;
    }
    if (chi >= p->c0) {
        sv = 1.0;
    } else {
        for (it = 0; it < 200; it++) {
            const double mid = 0.5 * (lo + hi);
            if (!(mid > lo && mid < hi))
                break;
            if (fan_C_impl(p, G0, mid) < chi)
                lo = mid;
            else
                hi = mid;
        }
        sv = 0.5 * (lo + hi);
    }
    /* Step 2. the state at s (D4, D5, D8) */
    rho = pow(sv, p->esc);
    factors_impl(p, rho, &Z, &K, &G);
    T = sv * sv * exp(bb * (G - G0));
    c = sqrt(T * K);
    C = rho * c;
    uU = p->esc * fan_integral_impl(p, G0, sv);
    u = (sv == 1.0) ? 0.0 : uU - p->esc * J;   /* -p int_s^1 sqrt(f) */
    P = rho * T * Z;
    E = T / p->ggm1 + 0.5 * u * u;
    /* Step 3. the integrals over [0, h] per unit t */
    out[0] = c + uU;
    out[1] = u * C - P * p->igamma;
    out[2] = E * C - P * u * p->igamma;
}

/* ---- the sink (source.c, update.c) -------------------------------------- */

/* g_0/sqrt(K) at rho: the sink rate over delta C. */
static inline double
sink_factor_impl(const ew_sv_params *p, double rho)
{
    double Z, K, G;
    const double g = factors_impl(p, rho, &Z, &K, &G);
    return g / sqrt(K);
}

double
ew_sv_eos_sink(ew_sv_state *s, const ew_sv_params *p, double tau)
{
    const size_t n = s->n;
    const double d = p->delta * tau;
    double loss = 0.0;
    size_t i;

    if (d == 0.0)
        return 0.0;
    for (i = 0; i < n; i++) {
        const double x = d * s->C[i] * sink_factor_impl(p, s->rho[i]);
        const double q = 1.0 / (1.0 + x), q2 = q * q;
        /* a cell pressed beyond close packing (the last step of a bed
           packing at the floor, gravity.c, which then stops the run) has
           no sink: it keeps its e (outside the equation of state) */
        if (!(p->phi0 * s->rho[i] < EW_SOLID_FRACTION_MAX))
            continue;
        loss += s->e[i] * x * (2.0 + x) * q2 * s->dh[i];
        s->e[i] *= q2;
        s->P[i] *= q2;
        s->C[i] *= q;
    }
    return loss;
}

void
ew_sv_eos_flux_pressure(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    const size_t n = s->n;
    const double a = 0.5 * p->delta * dt;
    size_t i;

    if (a == 0.0) {
        memcpy(s->Pf, s->P, n * sizeof *s->Pf);
        return;
    }
    for (i = 0; i < n; i++) {
        const double y = a * s->C[i] * sink_factor_impl(p, s->rho[i]);
        s->Pf[i] = s->P[i] / (1.0 - y * y);
    }
}

double
ew_sv_eos_cfl_max(const ew_sv_state *s, const ew_sv_params *p, size_t i0,
                  size_t i1)
{
    /* C_mid = C/(1 + delta k C dt/2), k = g_0/sqrt(K): the condition
       C_mid dt <= dh is dt C (1/dh - delta k/2) <= 1 (update.c). */
    const double hd = 0.5 * p->delta;
    double m = 0.0;
    size_t i;

    for (i = i0; i < i1; i++) {
        const double k = (hd > 0.0) ? sink_factor_impl(p, s->rho[i]) : 0.0;
        const double a = s->idh[i] - hd * k;
        const double c = s->C[i] * (a > 0.0 ? a : 0.0);
        m = c > m ? c : m;
    }
    return m;
}

/* ---- Riemann solvers (see the top) -------------------------------------- */

/* One side of the two-rarefaction problem: its polytrope. */
typedef struct {
    double e, z, P;      /* 2 a/(Gamma - 1), (Gamma - 1)/(2 Gamma), P      */
} side_t;

static inline side_t
side_impl(const ew_sv_params *p, double rho, double P)
{
    const double G = exponent_impl(p, rho);
    side_t k;
    k.e = 2.0 * sqrt(G * P / (p->gamma * rho)) / (G - 1.0);
    k.z = 0.5 * (G - 1.0) / G;
    k.P = P;
    return k;
}

/* P* of two rarefactions, num = e_L + e_R - (u_R - u_L) > 0. */
static double
two_rarefaction_pressure_impl(const side_t *l, const side_t *r, double num)
{
    const double zm = 0.5 * (l->z + r->z);
    double y = log(num / (l->e * pow(l->P, -zm) + r->e * pow(r->P, -zm))) / zm;
    int it;

    for (it = 0; it < 60; it++) {
        const double Al = exp(l->z * (y - log(l->P)));
        const double Ar = exp(r->z * (y - log(r->P)));
        const double f = l->e * Al + r->e * Ar - num;
        const double fy = l->e * l->z * Al + r->e * r->z * Ar;
        const double dy = f / fy;
        y -= dy;
        if (!(fabs(dy) > 1e-15 * (1.0 + fabs(y))))
            break;
    }
    return exp(y);
}

/* One side of the exact two-rarefaction problem: the isentrope through
   its state (rho, T) (D4). */
typedef struct {
    double rho, T, G, lnP;
} curve_t;

static void
curve_init_impl(const ew_sv_params *p, double rho, double P, curve_t *k)
{
    double Z, K;
    factors_impl(p, rho, &Z, &K, &k->G);
    k->rho = rho;
    k->T = P / (rho * Z);
    k->lnP = log(P);
}

/* T/T_K, Z and K on the isentrope of k at rho. */
static double
curve_T_impl(const ew_sv_params *p, const curve_t *k, double rho, double *Z,
             double *K)
{
    double G;
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    factors_impl(p, rho, Z, K, &G);
    return pow(rho / k->rho, p->gm1) * exp(bb * (G - k->G));
}

/* The density at which the isentrope of k has the pressure exp(lnPs):
   Newton's method in ln rho, d ln P/d ln rho = Gamma = gamma K/Z. */
static double
curve_rho_impl(const ew_sv_params *p, const curve_t *k, double lnPs,
               double G0)
{
    double y = log(k->rho) + (lnPs - k->lnP) / G0;
    int it;
    for (it = 0; it < 40; it++) {
        double Z, K;
        const double r = exp(y);
        const double th = curve_T_impl(p, k, r, &Z, &K);
        const double dy = (log(r * k->T * th * Z) - lnPs) / (p->gamma * K / Z);
        y -= dy;
        if (!(fabs(dy) > 1e-14))
            break;
    }
    return exp(y);
}

/* int_{rho_s}^{rho_K} c/rho drho on the isentrope of k (signed), in
   s = (rho/rho_K)^((gamma-1)/2): (2/(gamma-1)) T_K^(1/2)
   int_{s_s}^1 sqrt(T/(T_K s^2) K) ds, 8-point Gauss-Legendre. */
static double
curve_du_impl(const ew_sv_params *p, const curve_t *k, double rho_s)
{
    const double a = pow(rho_s / k->rho, 0.5 * p->gm1), w = 1.0 - a;
    double sum = 0.0;
    int j;
    for (j = 0; j < 8; j++) {
        const double sj = a + w * gl_x[j];
        double Z, K;
        const double th = curve_T_impl(p, k, k->rho * pow(sj, p->esc), &Z, &K);
        sum += gl_w[j] * sqrt(th * K) / sj;
    }
    return p->esc * sqrt(k->T) * w * sum;
}

/* gamma C at rho_s on the isentrope of k: dP/du along the wave. */
static double
curve_gC_impl(const ew_sv_params *p, const curve_t *k, double rho_s)
{
    double Z, K;
    const double th = curve_T_impl(p, k, rho_s, &Z, &K);
    return p->gamma * rho_s * sqrt(k->T * th * K);
}

/* The exact two-rarefaction solution on the isentropes of the two sides:
   f(P) = u_R - I_R(P) - (u_L + I_L(P)) = 0 by Newton's method in ln P
   from the local-polytrope estimate, df/d ln P = P (1/(gamma C_L*) +
   1/(gamma C_R*)); vacuum when f(0) = u_R - u_L - U_L - U_R >= 0, U_K the
   escape speed of side K.  *Ps, *us; 0, or -1 if not finite. */
static int
exact_rarefaction_impl(const ew_sv_params *p, double rl, double ul, double Pl,
                       double rr, double ur, double Pr, double Ps0,
                       double *Ps, double *us)
{
    curve_t L, R;
    const double Gl = exponent_impl(p, rl), Gr = exponent_impl(p, rr);
    double y = log(Ps0), dl = 0.0, dr = 0.0;
    int it;

    curve_init_impl(p, rl, Pl, &L);
    curve_init_impl(p, rr, Pr, &R);
    for (it = 0; it < 40; it++) {
        const double xl = curve_rho_impl(p, &L, y, Gl);
        const double xr = curve_rho_impl(p, &R, y, Gr);
        double dy;
        dl = curve_du_impl(p, &L, xl);
        dr = curve_du_impl(p, &R, xr);
        {
            const double P = exp(y);
            const double fv = (ur - dr) - (ul + dl);
            const double dfv = P * (1.0 / curve_gC_impl(p, &L, xl)
                                    + 1.0 / curve_gC_impl(p, &R, xr));
            dy = fv / dfv;
        }
        y -= dy;
        if (!(fabs(dy) > 1e-13))
            break;
    }
    *Ps = exp(y);
    *us = 0.5 * ((ul + dl) + (ur - dr));
    return (fabs(*us) < HUGE_VAL && *Ps < HUGE_VAL) ? 0 : -1;
}

/* The piston problem of the vibrating floor (plate.c, P1) for the dense
   gas: the face state (rho, u, P) on the gas's side, the piston's
   velocity w, du = u - w.  du >= 0 (into the piston): the shock of the
   local polytrope of exponent Gamma = gamma K/Z, as the two-shock
   correction above, p* = p + rho du (k + sqrt(k^2 + a^2)),
   k = (Gamma + 1) du/4, a^2 = Gamma P/(gamma rho) (the dilute formula at
   Gamma = gamma).  du < 0: the exact rarefaction on the state's isentrope
   (D4), int_{rho*}^{rho} c/rho' drho' = -du by Newton's method in ln P*
   (d/d ln P* of the integral is -P_s / (gamma C_s)) from the local
   polytrope's P*; no contact (lift-off) where -du reaches the escape
   speed of the isentrope (ew_sv_eos_escape).  *ps is the star pressure
   over gamma; returns 1 in contact, 0 at lift-off (*ps = 0). */
int
ew_sv_eos_piston(const ew_sv_params *p, double r, double u, double P,
                 double w, double *ps)
{
    const double du = u - w, Gm = exponent_impl(p, r);
    const double a = sqrt(Gm * P / (p->gamma * r));
    curve_t k;
    double b, y;
    int it;

    if (du >= 0.0) {
        const double kk = 0.25 * (Gm + 1.0) * du;
        *ps = P * p->igamma + r * du * (kk + sqrt(kk * kk + a * a));
        return 1;
    }
    *ps = 0.0;
    if (!(-du < ew_sv_eos_escape(p, r, P)))
        return 0;
    b = 1.0 + 0.5 * (Gm - 1.0) * du / a;
    curve_init_impl(p, r, P, &k);
    y = k.lnP + (b > 1e-3 ? 2.0 * Gm / (Gm - 1.0) * log(b) : log(1e-3));
    for (it = 0; it < 60; it++) {
        const double rs = curve_rho_impl(p, &k, y, Gm);
        const double F = du + curve_du_impl(p, &k, rs);   /* 0 at P* */
        const double dy = -F * curve_gC_impl(p, &k, rs) / exp(y);
        y -= dy;
        if (!(fabs(dy) > 1e-13))
            break;
    }
    if (!(y < k.lnP + 1e-12 && exp(y) > 0.0))
        return 0;
    *ps = exp(y) * p->igamma;
    return 1;
}

static int
two_rarefaction_dense_impl(const ew_sv_params *p, const ew_sv_faces *q,
                           size_t i, ew_sv_rp_count *n)
{
    const double rl = q->rL[i], ul = q->uL[i], Pl = q->PL[i];
    const double rr = q->rR[i], ur = q->uR[i], Pr = q->PR[i];
    const double Ul = ew_sv_eos_escape(p, rl, Pl);
    const double Ur = ew_sv_eos_escape(p, rr, Pr);
    const double num = Ul + Ur - (ur - ul);
    const side_t l = side_impl(p, rl, Pl), r = side_impl(p, rr, Pr);
    double Ps, us, num_p;

    if (!(num > 0.0)) {
        /* vacuum between the fronts u_L + U_L and u_R - U_R */
        if (!(num <= 0.0))
            return -1;
        us = 0.5 * ((ul + Ul) + (ur - Ur));
        if (!(fabs(us) < HUGE_VAL))
            return -1;
        q->us[i] = us;
        q->ps[i] = 0.0;
        q->pu[i] = 0.0;
        n->vacuum++;
        return 0;
    }
    /* the starting value: the local polytropes' P* (of the mean of the
       two escape-speed sums, which is positive) */
    num_p = l.e + r.e - (ur - ul);
    Ps = two_rarefaction_pressure_impl(&l, &r, num_p > 0.0 ? num_p : num);
    us = 0.5 * ((ul + l.e * (1.0 - pow(Ps / l.P, l.z)))
                + (ur - r.e * (1.0 - pow(Ps / r.P, r.z))));
    {
        /* the exact solution where Newton's method gives one (in the cold,
           hypersonic tail of long runs, P* some 1e-10 of the cells', it can
           leave the range of doubles: the local polytropes' then stand) */
        double Pe, ue;
        if (exact_rarefaction_impl(p, rl, ul, Pl, rr, ur, Pr, Ps, &Pe, &ue) == 0
            && Pe > 0.0) {
            Ps = Pe;
            us = ue;
        }
    }
    if (!(fabs(us) < HUGE_VAL && Ps >= 0.0 && Ps < HUGE_VAL))
        return -1;
    q->us[i] = us;
    q->ps[i] = Ps * p->igamma;
    q->pu[i] = q->ps[i] * us;
    return 0;
}

static void
two_shock_dense_impl(const ew_sv_params *p, const ew_sv_faces *q, size_t i,
                     double P0)
{
    const double g = p->gamma, ig = p->igamma;
    const double Gl = exponent_impl(p, q->rL[i]), Gr = exponent_impl(p, q->rR[i]);
    const double Pl = q->PL[i], Pr = q->PR[i], ul = q->uL[i], ur = q->uR[i];
    const double wl = q->cL[i] * sqrt(1.0 + 0.5 * (Gl + 1.0) / Gl
                                      * fmax(P0 / Pl - 1.0, 0.0));
    const double wr = q->cR[i] * sqrt(1.0 + 0.5 * (Gr + 1.0) / Gr
                                      * fmax(P0 / Pr - 1.0, 0.0));
    const double inv = 1.0 / (wl + wr);
    double Ps = (wr * Pl + wl * Pr - g * wl * wr * (ur - ul)) * inv;
    double us = (wl * ul + wr * ur - ig * (Pr - Pl)) * inv;

    if (!(Ps > 0.0)) {      /* keep the (positive) acoustic value */
        const double cl = q->cL[i], cr = q->cR[i];
        Ps = P0;
        us = (cl * ul + cr * ur - ig * (Pr - Pl)) / (cl + cr);
    }
    q->us[i] = us;
    q->ps[i] = Ps * ig;
    q->pu[i] = q->ps[i] * us;
}

/* The acoustic solver of riemann.c with the fallbacks above. */
static int
riemann_acoustic_dense(const ew_sv_params *p, const ew_sv_faces *q,
                       size_t f0, size_t f1, ew_sv_rp_count *n)
{
    const double g = p->gamma, ig = p->igamma;
    size_t i;

    for (i = f0; i < f1; i++) {
        const double cl = q->cL[i], cr = q->cR[i], pl = q->PL[i], pr = q->PR[i];
        const double inv = 1.0 / (cl + cr);
        const double Ps = (cr * pl + cl * pr
                           - g * cl * cr * (q->uR[i] - q->uL[i])) * inv;
        const double u = (cl * q->uL[i] + cr * q->uR[i] - ig * (pr - pl)) * inv;
        const double Phi = pr > pl ? pr : pl, Plo = pr < pl ? pr : pl;
        /* Step 1. strong rarefaction; Step 2. strong compression */
        if (Ps < 0.5 * Phi) {
            n->fallbacks++;
            if (two_rarefaction_dense_impl(p, q, i, n) != 0) {
                n->bad = i;
                return -1;
            }
            continue;
        }
        if (Ps > 1.5 * Plo) {
            n->fallbacks++;
            two_shock_dense_impl(p, q, i, Ps);
            continue;
        }
        /* Step 3. weak waves (a NaN state fails both tests and lands
           here; the update's physical check reports it) */
        q->us[i] = u;
        q->ps[i] = Ps * ig;
        q->pu[i] = q->ps[i] * u;
    }
    return 0;
}

static int
riemann_two_rarefaction_dense(const ew_sv_params *p, const ew_sv_faces *q,
                              size_t f0, size_t f1, ew_sv_rp_count *n)
{
    size_t i;
    for (i = f0; i < f1; i++) {
        n->fallbacks++;
        if (two_rarefaction_dense_impl(p, q, i, n) != 0) {
            n->bad = i;
            return -1;
        }
    }
    return 0;
}

ew_sv_riemann_fn
ew_sv_eos_riemann_select(ew_solver_riemann kind)
{
    switch (kind) {
    case EW_RIEMANN_ACOUSTIC:         return riemann_acoustic_dense;
    case EW_RIEMANN_TWO_RAREFACTION:  return riemann_two_rarefaction_dense;
    case EW_RIEMANN_COUNT:            break;  /* not an option (validated) */
    }
    return NULL;
}

/* ---- the vacuum edge (reconstruct.c) ------------------------------------ */

/*
 * The profile of cell 0.  For the dilute gas (reconstruct.c) the cell next
 * to the vacuum holds a piece of the power-law tail (13) in h/t, and its
 * face values follow from its means by fixed ratios.  The dense gas's tail
 * is dilute too (phi -> 0 at the edge), but while the fan spans few cells
 * cell 0 holds dense gas as well, whose profile is not a power law: the
 * face values are taken from the dense gas's own centred rarefaction at
 * delta = 0 (D8), by the ratios of the face state to the mean of the gas
 * between the vacuum and the face, at the point of the fan where that mean
 * density equals the cell's.  The ratios do not depend on the temperature
 * of the fan (every velocity scales by T^(1/2)), so the table serves the
 * cooled gas of delta > 0 as well.  With s = rho^((gamma-1)/2) along the
 * fan and f(s) = exp((gamma-1) b (G - G_0)) K of closure/dense.c:
 *   u = -U + p int_0^s sqrt(f),  c = s sqrt(f),  xi = u + c,  p = 2/(gamma-1),
 *   m(s) = int rho dxi = rho xi - int xi drho           (+ U terms, below)
 * and the same by parts for int u dm and int e dm, so that no derivative
 * of f is needed; every integral is 8-point Gauss-Legendre on each of the
 * EW_SV_FAN intervals of s.
 */
typedef struct {
    double xi, u, e, rho;
} fan_point;

static fan_point
fan_point_impl(const ew_sv_params *p, double s, double uU)
{
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    double Z, K, G, G0;
    fan_point q;
    factors_impl(p, 1.0, &Z, &K, &G0);
    q.rho = pow(s, p->esc);
    factors_impl(p, q.rho, &Z, &K, &G);
    q.u = uU;                                     /* u + U */
    q.xi = uU + s * sqrt(exp(bb * (G - G0)) * K); /* xi + U */
    q.e = s * s * exp(bb * (G - G0)) / p->ggm1;
    return q;
}

static double
sqrtf_impl(const ew_sv_params *p, double s)
{
    const double bb = p->gm1 * 2.0 * (1.0 + p->gas.e);
    double Z, K, G, G0;
    factors_impl(p, 1.0, &Z, &K, &G0);
    factors_impl(p, pow(s, p->esc), &Z, &K, &G);
    return sqrt(exp(bb * (G - G0)) * K);
}

/* The fan's slopes at its point of density rho, where u + U = uU and
   c = sqrt(T K): with A = d ln C/d ln rho on the isentrope (C = rho c = h/t
   along the fan), A = 1 + ((gamma-1) Z + d ln K/d ln rho)/2 (D4, D5),
   d ln P/d ln h = Gamma/A and d ln(u + U)/d ln h = c/((u + U) A), since
   d(u + U) = c d ln rho along the fan.  In the dilute gas these are
   2 gamma/(gamma + 1) and (gamma - 1)/(gamma + 1), those of (13).
   d ln K/d ln rho by central differences (step 1e-5 in ln rho), one-sided
   (second order, backward) where the forward point would pass close
   packing. */
static void
fan_slopes_impl(const ew_sv_params *p, double rho, double uU, double c,
                double *ku, double *kP)
{
    const double h = 1e-5;
    double Z, K, G, Za, Ka, Ga, Zb, Kb, Gb, dK, A;
    factors_impl(p, rho, &Z, &K, &G);
    if (p->phi0 * rho * exp(h) < EW_SOLID_FRACTION_MAX) {
        factors_impl(p, rho * exp(h), &Za, &Ka, &Ga);
        factors_impl(p, rho * exp(-h), &Zb, &Kb, &Gb);
        dK = (log(Ka) - log(Kb)) / (2.0 * h);
    } else {
        factors_impl(p, rho * exp(-h), &Za, &Ka, &Ga);
        factors_impl(p, rho * exp(-2.0 * h), &Zb, &Kb, &Gb);
        dK = (3.0 * log(K) - 4.0 * log(Ka) + log(Kb)) / (2.0 * h);
    }
    A = 1.0 + 0.5 * (p->gm1 * Z + dK);
    *kP = p->gamma * K / Z / A;
    *ku = c / (uU * A);
}

static void
ew_sv_eos_fan(const ew_sv_params *p, ew_sv_fan *fan)
{
    const double kd = p->gm1 / (p->gamma + 1.0), beta = 2.0 / (p->gamma + 1.0);
    const double hs = 1.0 / EW_SV_FAN;
    double uU = 0.0, Im = 0.0, Iu = 0.0, Ie = 0.0;
    int j, l;

    fan->w[0] = 0.0;
    fan->Rr[0] = 1.0 / (1.0 - beta);
    fan->Ru[0] = 1.0 + kd;
    fan->Re[0] = 1.0 + 2.0 * kd;
    fan->ku[0] = kd;
    fan->kP[0] = beta * p->gamma;
    for (j = 1; j <= EW_SV_FAN; j++) {
        /* Step 1. int over the interval of xi drho, xi d(u rho), xi d(e rho)
           (all with xi and u shifted by U: the shifts cancel in the ratios
           below, since m, int (u + U) dm and int e dm vanish at s = 0) */
        const double a = (j - 1) * hs;
        double du = 0.0;
        fan_point q;
        for (l = 0; l < 8; l++) {
            const double sl = a + hs * gl_x[l], wl = hs * gl_w[l];
            const double sf = sqrtf_impl(p, sl);
            double uUl = uU, ds;
            int m;
            /* u + U at sl: the running integral plus this piece (GL-8) */
            for (m = 0, ds = sl - a; m < 8; m++)
                uUl += p->esc * ds * gl_w[m] * sqrtf_impl(p, a + ds * gl_x[m]);
            q = fan_point_impl(p, sl, uUl);
            {
                /* d rho/ds and dT/ds = T (2/s + (gamma-1) b g_0 phi0 d rho/ds) */
                double Z, K, G;
                const double drho = p->esc * pow(sl, p->esc - 1.0);
                const double g0 = factors_impl(p, q.rho, &Z, &K, &G);
                const double T = q.e * p->ggm1, dT = (2.0 / sl) * T
                    + T * p->gm1 * 2.0 * (1.0 + p->gas.e) * p->phi0 * drho * g0;
                Im += wl * q.xi * drho;
                Iu += wl * q.xi * (p->esc * sf * q.rho + q.u * drho);
                Ie += wl * q.xi * (dT / p->ggm1 * q.rho + q.e * drho);
            }
            du += wl * p->esc * sf;
        }
        uU += du;
        /* Step 2. the means of [0, s_j] and the ratios at s_j */
        q = fan_point_impl(p, j * hs, uU);
        {
            const double m = q.rho * q.xi - Im;
            const double mu = (q.rho * q.xi * q.u - Iu) / m;
            const double me = (q.rho * q.xi * q.e - Ie) / m;
            fan->w[j] = m / q.xi;
            fan->Rr[j] = q.rho / fan->w[j];
            fan->Ru[j] = q.u / mu;
            fan->Re[j] = q.e / me;
            fan_slopes_impl(p, q.rho, q.u, q.xi - q.u, &fan->ku[j],
                            &fan->kP[j]);
        }
    }
}

void
ew_sv_eos_edge(const ew_sv_params *p, double V, double u, double uf,
               double e, double f, double *rb, double *ub, double *Pb,
               double *Gb, double *ku, double *kP)
{
    /* Step 1. the fan point of the cell's mean density (w increasing) */
    const ew_sv_fan *fan = p->fan;
    const double w = 1.0 / V;
    double t, Rr, Ru, Re, Z, K, G;
    size_t lo = 0, hi = EW_SV_FAN;

    if (w >= fan->w[EW_SV_FAN]) {
        lo = EW_SV_FAN - 1;
        t = 1.0;
    } else {
        while (hi - lo > 1) {
            const size_t mid = (lo + hi) / 2;
            if (fan->w[mid] <= w)
                lo = mid;
            else
                hi = mid;
        }
        t = (w - fan->w[lo]) / (fan->w[lo + 1] - fan->w[lo]);
    }
    Rr = fan->Rr[lo] + t * (fan->Rr[lo + 1] - fan->Rr[lo]);
    Ru = fan->Ru[lo] + t * (fan->Ru[lo + 1] - fan->Ru[lo]);
    Re = fan->Re[lo] + t * (fan->Re[lo + 1] - fan->Re[lo]);
    *ku = fan->ku[lo] + t * (fan->ku[lo + 1] - fan->ku[lo]);
    *kP = fan->kP[lo] + t * (fan->kP[lo + 1] - fan->kP[lo]);
    /* Step 2. the face state from the cell's means; a cell faster than the
       front (possible in the start of the densest runs) gets the front's
       velocity and at most the fan's largest density at its face: the
       fan has neither.  uf is the front law, -U, or -U + g t in gravity
       (the fan then lives in the falling frame, solver/gravity.c) */
    *rb = Rr * (w < fan->w[EW_SV_FAN] ? w : fan->w[EW_SV_FAN]);
    *ub = uf + Ru * (u - uf > 0.0 ? u - uf : 0.0);
    factors_impl(p, *rb, &Z, &K, &G);
    *Pb = p->ggm1 * (*rb) * Re * e * f * Z;
    *Gb = p->gamma * K / Z;
}
