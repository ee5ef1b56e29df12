/*
 * update.c -- the conservative Lagrangian update and the CFL limit.
 *
 * For cell i between faces i and i+1, with k = dt/dh_i:
 *     V_i += k (u*_{i+1} - u*_i)
 *     u_i -= k (p*_{i+1} - p*_i)
 *     E_i -= k (p*u*_{i+1} - p*u*_i),   E = e + u^2/2.
 * The internal energy is stored instead of E and updated as
 *     e_i += dE - du (u_old + du/2),
 * algebraically the same (so mass, momentum and total energy are conserved
 * to round-off) but without forming e as the small difference of two large
 * numbers E - u^2/2 near the vacuum, where u ~ U_esc and e -> 0.
 *
 * A cell with V <= 0, e <= 0 (so P <= 0) or a non-finite value is
 * non-physical.  Second-order face states do not guarantee positivity
 * (first-order Godunov with an exact or positive Riemann solver does, for
 * CFL <= 1/2).  Next to the vacuum, where e << u^2/2 and the first cell
 * carries the entropy error of the start (the Godunov average of the
 * vacuum fan), a MUSCL-Hancock step on a coarse mesh can make e negative.
 * Such a step is repaired a posteriori (the MOOD idea of Clain, Diot &
 * Loubere, J. Comput. Phys. 2011): the faces of the offending cell are
 * solved again from first-order states and its neighbourhood updated
 * again.  This changes nothing where the step was physical, needs no
 * floor, and keeps the update conservative.  If a cell is still
 * non-physical after a few rounds, the run stops there; nothing is
 * clipped.
 *
 * Dual energy (Bryan et al., ApJ 1995, in Lagrangian form).  Written with
 * c = u_old + du/2, the update of e is
 *     e_i += -k [p*_{i+1} (u*_{i+1} - c) - p*_i (u*_i - c)]
 *          = -p* dV  +  du (ubar* - c),   ubar* = (u*_i + u*_{i+1})/2,
 * up to the difference of the two face pressures times that of the face
 * velocities: the adiabatic work plus a term of the size of du times the
 * speed w of the faces relative to the cell.  In the cold, free-streaming
 * tail of a run with delta > 0 the velocity difference across a cell is
 * far larger than the sound speed (w/a ~ 10-100 at tau ~ 1e3 next to the
 * vacuum, growing like tau^((gamma-1)/2) since e ~ V^(1-gamma) there), the
 * second term is as large as e itself, and a second-order step drives
 * alternate cells hot and cold until one reaches e < 0 (gamma = 5/3,
 * tau ~ 4e3, N = 200).  Where the flow is smooth and resolved, w is
 * u_h dh/2 and e/w^2 = O(N^2).  So a cell with
 *     e_cons < eta w^2,   w = max(|u*_i - u_old|, |u*_{i+1} - u_old|),
 * takes the isentropic value e_S = e_old (V_old/V_new)^(gamma-1) of the
 * hydro step instead (the entropy P V^gamma is carried by the particle;
 * the sink is applied to it by the exact splitting of solver/source.c,
 * at fixed V).  Every flow in this problem is shock-free, so the entropy
 * form is the exact one there.  The energy e_cons - e_S this removes
 * (negative when it adds) is kept per cell in fix[] and reported in the
 * budget as `entropy_fix`.  eta = 0 switches the mechanism off.
 * Measured (delta = 1, gamma = 5/3): next to the vacuum at tau = 1e6 the
 * total energy gave e_cons = -3e-4 where e_S = 2e-8; without the switch
 * the first-order repair above hides this until tau ~ 4e3 (hundreds of
 * repairs per run).  With eta = 1e-2 no repair is needed to tau = 1e8;
 * entropy_fix at tau = 1e8 is -2.8e-6, -8e-9, -1.4e-11 for N = 200, 800,
 * 3200, and the kinetic energy moves by at most 4e-6, 1.5e-8, 5e-11.  The
 * switch never acts at delta = 0 (no cell switched at N = 1600).
 */
#include <math.h>

#include "solver/solver_internal.h"

/* The dual-energy switch (see the top): the internal energy of cell i
   (i > 0) after the update, e_cons from the total energy; *fix receives
   e_cons - e (0 unless switched). */
static inline double
dual_energy_impl(const ew_sv_params *p, double e_cons, double e_old,
                 double V_old, double V_new, double u_old, double usL,
                 double usR, double *fix)
{
    const double wl = fabs(usL - u_old), wr = fabs(usR - u_old);
    const double w = wr > wl ? wr : wl;
    double eS;

    *fix = 0.0;
    /* Step 1. Trust the total energy where e is not small against w^2
       (and leave a non-positive V to the physical check). */
    if (!(p->eta > 0.0 && e_cons < p->eta * w * w && V_new > 0.0
          && V_new < HUGE_VAL))
        return e_cons;
    /* Step 2. Isentropic at fixed mass: P V^gamma constant, so
       e V^(gamma-1) constant. */
    eS = e_old * pow(V_old / V_new, p->gm1);
    *fix = e_cons - eS;
    return eS;
}

/* Update of cell i into Vn, un, en, rho, P, C, fix; returns 1 if
   physical. */
static inline int
update_cell_impl(ew_sv_state *restrict s, const ew_sv_params *p, double dt,
                 size_t i)
{
    const double ggm1 = p->ggm1;
    const double k = dt * s->idh[i];
    const double du = -k * (s->ps[i + 1] - s->ps[i]);
    const double dE = -k * (s->pu[i + 1] - s->pu[i]);
    const double u0 = s->u[i];
    const double Vn = s->V[i] + k * (s->us[i + 1] - s->us[i]);
    const double ec = s->e[i] + dE - du * (u0 + 0.5 * du);
    const double en = (i > 0) ? dual_energy_impl(p, ec, s->e[i], s->V[i], Vn,
                                                 u0, s->us[i], s->us[i + 1],
                                                 &s->fix[i])
                              : ec;
    const double r = 1.0 / Vn;
    const double Pn = ggm1 * r * en;
    const double un = u0 + du;
    s->Vn[i] = Vn;
    s->un[i] = un;
    s->en[i] = en;
    s->rho[i] = r;
    s->P[i] = Pn;
    s->C[i] = sqrt(r * Pn);
    /* NaN fails every comparison */
    return Vn > 0.0 && Vn < HUGE_VAL && en > 0.0 && en < HUGE_VAL
           && fabs(un) < HUGE_VAL;
}

int
ew_sv_update(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    const size_t n = s->n;
    const double ggm1 = p->ggm1;
    const double *restrict idh = s->idh;
    const double *restrict us = s->us, *restrict ps = s->ps;
    const double *restrict pu = s->pu;
    const double *restrict V = s->V, *restrict u = s->u, *restrict e = s->e;
    double *restrict Vn = s->Vn, *restrict un = s->un, *restrict en = s->en;
    double *restrict rho = s->rho, *restrict P = s->P, *restrict C = s->C;
    double *restrict fix = s->fix;
    int bad = 0;
    size_t i;

    /* Step 1. Conservative update (the header); Step 2. the dual-energy
       switch (not in cell 0, which solver/boundary.c keeps isentropic);
       Step 3. the derived state and the physical check. */
    for (i = 0; i < n; i++) {
        const double k = dt * idh[i];
        const double du = -k * (ps[i + 1] - ps[i]);
        const double dE = -k * (pu[i + 1] - pu[i]);
        const double u0 = u[i];
        const double Vi = V[i] + k * (us[i + 1] - us[i]);
        const double ec = e[i] + dE - du * (u0 + 0.5 * du);
        const double ei = (i > 0) ? dual_energy_impl(p, ec, e[i], V[i], Vi,
                                                     u0, us[i], us[i + 1],
                                                     &fix[i])
                                  : (fix[i] = 0.0, ec);
        const double r = 1.0 / Vi;
        const double Pi = ggm1 * r * ei;
        const double ui = u0 + du;
        Vn[i] = Vi;
        un[i] = ui;
        en[i] = ei;
        rho[i] = r;
        P[i] = Pi;
        C[i] = sqrt(r * Pi);
        bad |= !(Vi > 0.0 && Vi < HUGE_VAL && ei > 0.0 && ei < HUGE_VAL
                 && fabs(ui) < HUGE_VAL);
    }
    return bad;
}

double
ew_sv_update_entropy_fix(const ew_sv_state *s, size_t *cells)
{
    const size_t n = s->n;
    double sum = 0.0;
    size_t i, m = 0;

    for (i = 1; i < n; i++) {
        if (s->fix[i] != 0.0) {
            sum += s->fix[i] * s->dh[i];
            m++;
        }
    }
    *cells = m;
    return sum;
}

static int
cell_ok_impl(const ew_sv_state *s, size_t i)
{
    return s->Vn[i] > 0.0 && s->Vn[i] < HUGE_VAL && s->en[i] > 0.0
           && s->en[i] < HUGE_VAL && fabs(s->un[i]) < HUGE_VAL;
}

/* Donor-cell states of face f from the pre-update cells f-1 and f. */
static void
donor_face_impl(ew_sv_state *s, size_t f)
{
    if (f > 0) {
        size_t i = f - 1;
        double r = 1.0 / s->V[i];
        s->rL[f] = r;
        s->uL[f] = s->u[i];
        s->PL[f] = s->Pf[i];
        s->cL[f] = sqrt(r * s->Pf[i]);
    }
    if (f < s->n) {
        double r = 1.0 / s->V[f];
        s->rR[f] = r;
        s->uR[f] = s->u[f];
        s->PR[f] = s->Pf[f];
        s->cR[f] = sqrt(r * s->Pf[f]);
    }
}

size_t
ew_sv_update_repair(ew_sv_state *s, const ew_sv_params *p,
                    ew_sv_riemann_fn riemann, double dt, double Pinf,
                    int rounds, size_t *faces)
{
    const size_t n = s->n;
    size_t i, first = (size_t)-1;
    int round;

    /* Step 1. Find the bad cells; Step 2. solve their two faces again at
       first order (vacuum and boundary faces included); Step 3. update the
       cells on both sides of those faces again.  Fluxes stay single-valued
       per face, so the repaired step is still conservative.  A round can
       make a neighbour bad; the next round then repairs that one. */
    for (round = 0; round < rounds; round++) {
        int any = 0;
        for (i = 0; i < n; i++) {
            size_t f, bad_face = 0;
            if (cell_ok_impl(s, i))
                continue;
            any = 1;
            for (f = i; f <= i + 1; f++) {
                donor_face_impl(s, f);
                if (f == 0 || f == n) {
                    ew_sv_boundary_fluxes(s, p, Pinf);
                } else if (riemann(s, p, f, f + 1, &bad_face) == (size_t)-1) {
                    return i;
                }
                (*faces)++;
            }
            {
                size_t j0 = (i > 0) ? i - 1 : 0;
                size_t j1 = (i + 2 < n) ? i + 2 : n;
                size_t j;
                for (j = j0; j < j1; j++)
                    update_cell_impl(s, p, dt, j);
            }
        }
        if (!any)
            return (size_t)-1;
    }
    for (i = 0; i < n; i++) {
        if (!cell_ok_impl(s, i)) {
            first = i;
            break;
        }
    }
    return first;
}

void
ew_sv_update_commit(ew_sv_state *s)
{
    double *t;
    t = s->V; s->V = s->Vn; s->Vn = t;
    t = s->u; s->u = s->un; s->un = t;
    t = s->e; s->e = s->en; s->en = t;
}

double
ew_sv_cfl_dt(const ew_sv_state *s, const ew_sv_params *p)
{
    const size_t n = s->n;
    const double hd = 0.5 * p->delta;
    const double *restrict C = s->C, *restrict idh = s->idh;
    double m = 0.0;
    size_t i;

    /* The hydro step sees the state after the first half of the sink, in
       which C falls to C/(1 + delta C dt/2).  The condition
       C_mid dt <= dh is dt C (1/dh - delta/2) <= 1: the largest of
       C (1/dh - delta/2) gives the step, with no division in the loop.  A
       cell with dh >= 2/delta imposes no limit (C_mid dt < 2/delta). */
    for (i = 0; i < n; i++) {
        const double a = idh[i] - hd, c = C[i] * (a > 0.0 ? a : 0.0);
        m = c > m ? c : m;
    }
    return m > 0.0 ? 1.0 / m : HUGE_VAL;
}

double
ew_sv_volume_dt(const ew_sv_state *s)
{
    const size_t n = s->n;
    double m = 0.0;
    size_t i;

    /* A cell's volume V dh changes by dt (u*_{i+1} - u*_i) in a step; with
       w the larger velocity difference to its neighbours, dt <= V dh/(2 w)
       keeps the change below about half the volume.  In the free,
       cold expansion of a finite layer the sound speed no longer limits dt
       (V dh/w grows like t there, so this gives dt <= t/2). */
    for (i = 0; i < n; i++) {
        const double dl = (i > 0) ? fabs(s->u[i] - s->u[i - 1]) : 0.0;
        const double dr = (i + 1 < n) ? fabs(s->u[i + 1] - s->u[i]) : 0.0;
        const double w = (dl > dr ? dl : dr) / (s->V[i] * s->dh[i]);
        m = w > m ? w : m;
    }
    return m > 0.0 ? 0.5 / m : HUGE_VAL;
}
