/*
 * riemann.c -- Lagrangian Riemann solvers for the interior faces.
 *
 * Equations: V_t - u_h = 0, u_t + p_h = 0, E_t + (p u)_h = 0 with
 * p = P/gamma.  Waves: a left and a right acoustic wave of Lagrangian speed
 * -C_L and +C_R (C = rho a = sqrt(rho P)) and the contact at h = const.
 * The flux of face i (between cell i-1 = L and cell i = R) is
 * (-u*, p*, p* u*).  Each solver fills us[i], ps[i] = P* / gamma and pu[i]
 * for i in [f0, f1) from the face states (rL, uL, pL, cL) and
 * (rR, uR, pR, cR) of reconstruct.c; pL, pR are values of P.
 *
 * Acoustic solver (Godunov's linearised Lagrangian solver, the Lagrangian
 * form of HLLC with impedances C_L, C_R):
 *     P* = (C_R P_L + C_L P_R - gamma C_L C_R (u_R - u_L)) / (C_L + C_R)
 *     u* = (C_L u_L + C_R u_R - (P_R - P_L)/gamma) / (C_L + C_R)
 * Its error is second order in the jumps, which is all a second-order
 * scheme needs in smooth flow, at a few flops and one division per face.
 * It is a linearisation: in a strong rarefaction it underestimates P*, and
 * can make it negative.  So where the result moves P* from either side by
 * more than half of that side's pressure (in this problem only next to the
 * vacuum, where u_h is infinite), the face is solved instead by
 *
 * the two-rarefaction solver (Toro, section 9.4.1, eq. 9.36), exact when
 * both waves are rarefactions, which every wave of this flow is:
 *     (P*)^z = (a_L + a_R - (gamma-1)/2 (u_R - u_L))
 *              / (a_L P_L^-z + a_R P_R^-z),   z = (gamma-1)/(2 gamma),
 *     u* = u_L + 2 a_L/(gamma-1) (1 - (P* / P_L)^z)       (averaged with the
 *          equivalent right-hand expression for symmetry),
 * with a = sqrt(P/rho).  It never gives a negative pressure.  A
 * non-positive numerator means that the two sides separate faster than
 * their escape speeds: vacuum would open inside the gas, which the
 * Lagrangian description cannot represent, and the face is reported as
 * cavitating (the run stops with EW_ENONPHYS).
 */
#include <math.h>

#include "solver_internal.h"

/* Two-rarefaction solution of face i.  Returns 0, or -1 on cavitation. */
static inline int
two_rarefaction_impl(ew_sv_state *s, const ew_sv_params *p, size_t i)
{
    const double rl = s->rL[i], ul = s->uL[i], pl = s->pL[i];
    const double rr = s->rR[i], ur = s->uR[i], pr = s->pR[i];
    const double al = sqrt(pl / rl), ar = sqrt(pr / rr);
    const double num = al + ar - 0.5 * p->gm1 * (ur - ul);
    double zl, zr, zs, Ps, us;

    if (!(num > 0.0))
        return -1;
    zl = pow(pl, p->z);
    zr = pow(pr, p->z);
    zs = num / (al / zl + ar / zr);
    Ps = pow(zs, p->iz);
    us = 0.5 * ((ul + p->esc * al * (1.0 - zs / zl))
                + (ur - p->esc * ar * (1.0 - zs / zr)));
    s->us[i] = us;
    s->ps[i] = Ps * p->igamma;
    s->pu[i] = s->ps[i] * us;
    return 0;
}

static size_t
riemann_acoustic(ew_sv_state *s, const ew_sv_params *p, size_t f0, size_t f1,
                 size_t *bad)
{
    const double g = p->gamma, ig = p->igamma;
    const double *restrict uL = s->uL, *restrict pL = s->pL;
    const double *restrict uR = s->uR, *restrict pR = s->pR;
    const double *restrict cL = s->cL, *restrict cR = s->cR;
    double *restrict us = s->us, *restrict ps = s->ps, *restrict pu = s->pu;
    size_t i, fallbacks = 0;

    for (i = f0; i < f1; i++) {
        const double cl = cL[i], cr = cR[i];
        const double inv = 1.0 / (cl + cr);
        const double Ps = (cr * pL[i] + cl * pR[i]
                           - g * cl * cr * (uR[i] - uL[i])) * inv;
        const double u = (cl * uL[i] + cr * uR[i] - ig * (pR[i] - pL[i])) * inv;
        /* strong wave: |P* - P_side| > P_side / 2 on either side */
        if (fabs(Ps - pL[i]) > 0.5 * pL[i] || fabs(Ps - pR[i]) > 0.5 * pR[i]) {
            fallbacks++;
            if (two_rarefaction_impl(s, p, i) != 0) {
                *bad = i;
                return (size_t)-1;
            }
            continue;
        }
        us[i] = u;
        ps[i] = Ps * ig;
        pu[i] = ps[i] * u;
    }
    return fallbacks;
}

static size_t
riemann_two_rarefaction(ew_sv_state *s, const ew_sv_params *p, size_t f0,
                        size_t f1, size_t *bad)
{
    size_t i;
    for (i = f0; i < f1; i++) {
        if (two_rarefaction_impl(s, p, i) != 0) {
            *bad = i;
            return (size_t)-1;
        }
    }
    return f1 - f0;
}

ew_sv_riemann_fn
ew_sv_riemann_select(ew_solver_riemann kind)
{
    switch (kind) {
    case EW_RIEMANN_ACOUSTIC:         return riemann_acoustic;
    case EW_RIEMANN_TWO_RAREFACTION:  return riemann_two_rarefaction;
    }
    return NULL;
}
