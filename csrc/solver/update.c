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
 * far larger than the sound speed (w/a grows like tau^((gamma-1)/2) next
 * to the vacuum, since e ~ V^(1-gamma) there), the second term is as large
 * as e itself, and a second-order step drives alternate cells hot and cold
 * until one reaches e < 0.  Where the flow is smooth and resolved, w is
 * u_h dh/2 and e/w^2 = O(N^2).  So a cell with
 *     e_cons < eta w^2,   w = max(|u*_i - u_old|, |u*_{i+1} - u_old|),
 * takes the isentropic value e_S = e_old (V_old/V_new)^(gamma-1) of the
 * hydro step instead (the entropy P V^gamma is carried by the particle;
 * the sink is applied to it by the exact splitting of solver/source.c,
 * at fixed V).  Every flow in this problem is shock-free, so the entropy
 * form is the exact one there.  The energy e_cons - e_S this removes
 * (negative when it adds) is kept per cell in fix[] and reported in the
 * budget as `entropy_fix`.  eta = 0 switches the mechanism off.
 * Measurements: docs/verification.md, "Measurement history".
 *
 * The dense gas (params.dense): P and C from the Enskog equation of state
 * and the isentropic value from its entropy (D4), in solver/eos.c.
 */
#include <math.h>

#include "solver/solver_internal.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define EW_SV_SSE2 1
#else
#define EW_SV_SSE2 0
#endif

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
    eS = p->dense
         ? ew_sv_eos_entropy_e(p, ew_sv_eos_entropy(p, e_old, V_old), V_new)
         : e_old * pow(V_old / V_new, p->gm1);
    *fix = e_cons - eS;
    return eS;
}

/* A cell state is physical: V > 0, e > 0 (so P > 0), everything finite
   (NaN fails every comparison). */
static inline int
physical_impl(double V, double e, double u)
{
    return V > 0.0 && V < HUGE_VAL && e > 0.0 && e < HUGE_VAL
           && fabs(u) < HUGE_VAL;
}

/* The new state of one cell. */
typedef struct {
    double V, u, e, rho, P, C, fix;
} cell_state;

/* The flux part of the update of one cell (the comment at the top) from
   its old state (V, u0, e), k = dt/dh and the fluxes of its two faces:
   *du, the new volume *Vn and the internal energy *ec from the total
   energy.  gdt = g dt: gravity adds g dt to u and its work
   g dt (u_old + u_new)/2 to E, which leaves e as the hydro step with the
   velocities at mid-step makes it (solver/gravity.c); a constant 0 folds
   the gravity terms away. */
static inline void
flux_update_impl(double k, double V, double u0, double e, const double us[2],
                 const double ps[2], const double pu[2], double gdt,
                 double *du_out, double *Vn, double *ec)
{
    double du = -k * (ps[1] - ps[0]);
    double dE = -k * (pu[1] - pu[0]);
    if (gdt != 0.0) {
        du += gdt;
        dE += gdt * (u0 + 0.5 * du);
    }
    *Vn = V + k * (us[1] - us[0]);
    *ec = e + dE - du * (u0 + 0.5 * du);
    *du_out = du;
}

/* The new state of one cell from Vn, u and en (dilute P and C). */
static inline int
dilute_state_impl(const ew_sv_params *p, double Vn, double un, double en,
                  double fix, cell_state *c)
{
    const double r = 1.0 / Vn;
    const double Pn = p->ggm1 * r * en;
    c->V = Vn;
    c->u = un;
    c->e = en;
    c->rho = r;
    c->P = Pn;
    c->C = sqrt(r * Pn);
    c->fix = fix;
    return physical_impl(Vn, en, un);
}

/* The update of one cell: the one kernel of ew_sv_update and of the
   repair.  first: cell 0, which boundary.c keeps isentropic (no
   dual-energy switch).  Returns 1 if the new state is physical. */
static inline int
update_cell_impl(const ew_sv_params *p, double k, double V, double u0,
                 double e, const double us[2], const double ps[2],
                 const double pu[2], int first, double gdt, cell_state *c)
{
    double du, Vn, ec, fix = 0.0;
    flux_update_impl(k, V, u0, e, us, ps, pu, gdt, &du, &Vn, &ec);
    /* (the faces' speed relative to the cell at mid-step: u0 + g dt/2) */
    const double en = first ? ec : dual_energy_impl(p, ec, e, V, Vn,
                                                    u0 + 0.5 * gdt, us[0],
                                                    us[1], &fix);
    return dilute_state_impl(p, Vn, u0 + du, en, fix, c);
}

/* The dense gas: P and C of the new state from its equation of state
   (solver/eos.c), in place of the dilute ones of update_cell_impl. */
static void
dense_state_impl(const ew_sv_params *p, cell_state *c)
{
    ew_sv_eos_state(p, c->rho, c->e, &c->P, &c->C);
}

/* Update cell i of s in place (Vn, un, en, rho, P, C, fix). */
static inline int
update_store_impl(double *restrict Vn, double *restrict un,
                  double *restrict en, double *restrict rho,
                  double *restrict P, double *restrict C,
                  double *restrict fix, size_t i, int ok, const cell_state *c)
{
    Vn[i] = c->V;
    un[i] = c->u;
    en[i] = c->e;
    rho[i] = c->rho;
    P[i] = c->P;
    C[i] = c->C;
    fix[i] = c->fix;
    return ok;
}

/* The update of cell i of s: loads, kernel, stores. */
static inline int
update_cell_at_impl(ew_sv_state *s, const ew_sv_params *p, double dt,
                    size_t i)
{
    cell_state c;
    int ok = update_cell_impl(p, dt * s->idh[i], s->V[i], s->u[i], s->e[i],
                              s->us + i, s->ps + i, s->pu + i, i == 0,
                              p->grav * dt, &c);
    if (p->dense)
        dense_state_impl(p, &c);
    return update_store_impl(s->Vn, s->un, s->en, s->rho, s->P, s->C, s->fix,
                             i, ok, &c);
}

/* ew_sv_update for the dense gas: the same loop, with the state of
   dense_state_impl. */
static int
update_dense_impl(ew_sv_state *s, const ew_sv_params *p, double dt,
                  double *fix_sum, size_t *fix_cells)
{
    const size_t n = s->n;
    double sum = 0.0;
    size_t i, m = 0;
    int bad = 0;

    for (i = 0; i < n; i++) {
        cell_state c;
        /* (g dt = 0 without gravity: the terms fold away, solver/gravity.c) */
        int ok = update_cell_impl(p, dt * s->idh[i], s->V[i], s->u[i], s->e[i],
                                  s->us + i, s->ps + i, s->pu + i, i == 0,
                                  p->grav * dt, &c);
        dense_state_impl(p, &c);
        bad |= !update_store_impl(s->Vn, s->un, s->en, s->rho, s->P, s->C,
                                  s->fix, i, ok, &c);
        if (c.fix != 0.0) {
            sum += c.fix * s->dh[i];
            m++;
        }
    }
    *fix_sum = sum;
    *fix_cells = m;
    return bad;
}

/* Cell i >= 1 of the dilute gas without gravity (g dt = 0): the
   operations of update_cell_impl with gdt = 0, from the small kernels
   directly so that the compiler keeps them inline (called through
   update_cell_impl, the kernel was a call per cell).  u0 + g dt/2 =
   u0 + 0 can differ from u0 only in the sign of a zero, which
   fabs(u* - u0) does not see.  *f receives fix[i]. */
static inline int
dilute_cell_impl(ew_sv_state *s, const ew_sv_params *p, double dt, size_t i,
                 double *f)
{
    cell_state c;
    double du, Vi, ec, ei;

    flux_update_impl(dt * s->idh[i], s->V[i], s->u[i], s->e[i], s->us + i,
                     s->ps + i, s->pu + i, 0.0, &du, &Vi, &ec);
    ei = dual_energy_impl(p, ec, s->e[i], s->V[i], Vi, s->u[i], s->us[i],
                          s->us[i + 1], f);
    return update_store_impl(s->Vn, s->un, s->en, s->rho, s->P, s->C, s->fix,
                             i, dilute_state_impl(p, Vi, s->u[i] + du, ei,
                                                  *f, &c), &c);
}

#if EW_SV_SSE2
/* Cells i, i + 1 (SSE2): dilute_cell_impl on each lane with the same
   operations, where neither cell takes the dual-energy switch; returns -1
   (nothing stored) if one would, else 1 if both new states are physical,
   0 if not.  fabs is the sign bit cleared; max_pd(a, b) is a > b ? a : b;
   eta w^2 is (eta w) w as in dual_energy_impl. */
static inline int
dilute_pair_impl(ew_sv_state *s, const ew_sv_params *p, double dt, size_t i)
{
    const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd();
    const __m128d big = _mm_set1_pd(HUGE_VAL), one = _mm_set1_pd(1.0);
    const __m128d k = _mm_mul_pd(_mm_set1_pd(dt), _mm_loadu_pd(s->idh + i));
    const __m128d nk = _mm_xor_pd(k, sign);
    const __m128d us0 = _mm_loadu_pd(s->us + i);
    const __m128d us1 = _mm_loadu_pd(s->us + i + 1);
    const __m128d u0 = _mm_loadu_pd(s->u + i), e = _mm_loadu_pd(s->e + i);
    const __m128d du = _mm_mul_pd(nk, _mm_sub_pd(_mm_loadu_pd(s->ps + i + 1),
                                                 _mm_loadu_pd(s->ps + i)));
    const __m128d dE = _mm_mul_pd(nk, _mm_sub_pd(_mm_loadu_pd(s->pu + i + 1),
                                                 _mm_loadu_pd(s->pu + i)));
    const __m128d Vn = _mm_add_pd(_mm_loadu_pd(s->V + i),
                                  _mm_mul_pd(k, _mm_sub_pd(us1, us0)));
    const __m128d ec = _mm_sub_pd(_mm_add_pd(e, dE), _mm_mul_pd(du,
        _mm_add_pd(u0, _mm_mul_pd(_mm_set1_pd(0.5), du))));
    const __m128d w = _mm_max_pd(_mm_andnot_pd(sign, _mm_sub_pd(us1, u0)),
                                 _mm_andnot_pd(sign, _mm_sub_pd(us0, u0)));
    const __m128d sw = _mm_and_pd(_mm_cmplt_pd(ec, _mm_mul_pd(_mm_mul_pd(
        _mm_set1_pd(p->eta), w), w)), _mm_and_pd(_mm_cmpgt_pd(Vn, zero),
                                                  _mm_cmplt_pd(Vn, big)));
    __m128d r, Pn, un, ok;

    if (p->eta > 0.0 && _mm_movemask_pd(sw) != 0)
        return -1;
    r = _mm_div_pd(one, Vn);
    Pn = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(p->ggm1), r), ec);
    un = _mm_add_pd(u0, du);
    _mm_storeu_pd(s->Vn + i, Vn);
    _mm_storeu_pd(s->un + i, un);
    _mm_storeu_pd(s->en + i, ec);
    _mm_storeu_pd(s->rho + i, r);
    _mm_storeu_pd(s->P + i, Pn);
    _mm_storeu_pd(s->C + i, _mm_sqrt_pd(_mm_mul_pd(r, Pn)));
    _mm_storeu_pd(s->fix + i, zero);
    /* physical_impl */
    ok = _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(Vn, zero), _mm_cmplt_pd(Vn, big)),
                    _mm_and_pd(_mm_cmpgt_pd(ec, zero), _mm_cmplt_pd(ec, big)));
    ok = _mm_and_pd(ok, _mm_cmplt_pd(_mm_andnot_pd(sign, un), big));
    return _mm_movemask_pd(ok) == 3;
}
#endif

/* ew_sv_update for the dilute gas without gravity, the loop of every
   default run: cell 0 (first: no switch), then cells two at a time where
   the compiler has SSE2 (a pair with a switching cell cell by cell), then
   cell by cell.  The sum of the switch is formed in the order of i. */
static int
update_dilute_impl(ew_sv_state *s, const ew_sv_params *p, double dt,
                   double *fix_sum, size_t *fix_cells)
{
    const size_t n = s->n;
    double sum = 0.0, du, Vi, ec, f;
    size_t i = 1, j, m = 0;
    int bad = 0;
    cell_state c;

    *fix_sum = 0.0;
    *fix_cells = 0;
    if (n == 0)
        return 0;
    flux_update_impl(dt * s->idh[0], s->V[0], s->u[0], s->e[0], s->us, s->ps,
                     s->pu, 0.0, &du, &Vi, &ec);
    bad |= !update_store_impl(s->Vn, s->un, s->en, s->rho, s->P, s->C, s->fix,
                              0, dilute_state_impl(p, Vi, s->u[0] + du, ec,
                                                   0.0, &c), &c);
#if EW_SV_SSE2
    for (; i + 2 <= n; i += 2) {
        const int ok = dilute_pair_impl(s, p, dt, i);
        if (ok >= 0) {
            bad |= !ok;
            continue;
        }
        for (j = i; j < i + 2; j++) {
            bad |= !dilute_cell_impl(s, p, dt, j, &f);
            if (f != 0.0) {
                sum += f * s->dh[j];
                m++;
            }
        }
    }
#endif
    for (j = i; j < n; j++) {
        bad |= !dilute_cell_impl(s, p, dt, j, &f);
        if (f != 0.0) {
            sum += f * s->dh[j];
            m++;
        }
    }
    *fix_sum = sum;
    *fix_cells = m;
    return bad;
}

int
ew_sv_update(ew_sv_state *s, const ew_sv_params *p, double dt,
             double *fix_sum, size_t *fix_cells)
{
    /* The same as update_cell_at_impl for every cell, with the arrays in
       restrict locals: the pow of the dual-energy switch is an external
       call, after which s->... would be loaded again.  The sum of
       ew_sv_update_entropy_fix is formed on the way, in the same order
       (cell 0 never switches). */
    const size_t n = s->n;
    const double *restrict idh = s->idh, *restrict dh = s->dh;
    const double *restrict us = s->us, *restrict ps = s->ps;
    const double *restrict pu = s->pu;
    const double *restrict V = s->V, *restrict u = s->u, *restrict e = s->e;
    double *restrict Vn = s->Vn, *restrict un = s->un, *restrict en = s->en;
    double *restrict rho = s->rho, *restrict P = s->P, *restrict C = s->C;
    double *restrict fix = s->fix;
    const double gdt = p->grav * dt;
    double sum = 0.0;
    size_t i, m = 0;
    int bad = 0;

    if (p->dense)
        return update_dense_impl(s, p, dt, fix_sum, fix_cells);
    if (gdt == 0.0)
        return update_dilute_impl(s, p, dt, fix_sum, fix_cells);
    for (i = 0; i < n; i++) {
        cell_state c;
        int ok = update_cell_impl(p, dt * idh[i], V[i], u[i], e[i], us + i,
                                  ps + i, pu + i, i == 0, gdt, &c);
        bad |= !update_store_impl(Vn, un, en, rho, P, C, fix, i, ok, &c);
        if (c.fix != 0.0) {
            sum += c.fix * dh[i];
            m++;
        }
    }
    *fix_sum = sum;
    *fix_cells = m;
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
    return physical_impl(s->Vn[i], s->en[i], s->un[i]);
}

/* Donor-cell states of face f from the pre-update cells f-1 and f. */
static double
donor_impedance_impl(const ew_sv_params *p, double r, double P)
{
    return p->dense ? ew_sv_eos_impedance(p, r, P) : sqrt(r * P);
}

static void
donor_face_impl(ew_sv_state *s, const ew_sv_params *p, size_t f)
{
    if (f > 0) {
        size_t i = f - 1;
        double r = 1.0 / s->V[i];
        s->rL[f] = r;
        s->uL[f] = s->u[i];
        s->PL[f] = s->Pf[i];
        s->cL[f] = donor_impedance_impl(p, r, s->Pf[i]);
    }
    if (f < s->n) {
        double r = 1.0 / s->V[f];
        s->rR[f] = r;
        s->uR[f] = s->u[f];
        s->PR[f] = s->Pf[f];
        s->cR[f] = donor_impedance_impl(p, r, s->Pf[f]);
    }
}

size_t
ew_sv_update_repair(ew_sv_state *s, const ew_sv_params *p,
                    ew_sv_riemann_fn riemann, double dt, double Pinf,
                    int rounds, size_t *faces, ew_sv_rp_count *count)
{
    const size_t n = s->n;
    const ew_sv_faces q = ew_sv_faces_of(s);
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
            size_t f;
            if (cell_ok_impl(s, i))
                continue;
            any = 1;
            for (f = i; f <= i + 1; f++) {
                donor_face_impl(s, p, f);
                ew_sv_gravity_donor_face(s, p, f);
                if (f == 0 || f == n) {
                    ew_sv_boundary_fluxes(s, p, Pinf);
                } else {
                    /* fallbacks of repaired faces are not counted */
                    ew_sv_rp_count c = {0, 0, 0};
                    int rc = riemann(p, &q, f, f + 1, &c);
                    count->vacuum += c.vacuum;
                    if (rc != 0)
                        return i;
                }
                (*faces)++;
            }
            {
                size_t j0 = (i > 0) ? i - 1 : 0;
                size_t j1 = (i + 2 < n) ? i + 2 : n;
                size_t j;
                for (j = j0; j < j1; j++)
                    update_cell_at_impl(s, p, dt, j);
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
ew_sv_cfl_max(const ew_sv_state *s, const ew_sv_params *p, size_t i0,
              size_t i1)
{
    const double hd = 0.5 * p->delta;
    const double *restrict C = s->C, *restrict idh = s->idh;
    double m = 0.0;
    size_t i;

    if (p->dense)
        return ew_sv_eos_cfl_max(s, p, i0, i1);    /* solver/eos.c */
    /* The hydro step sees the state after the first half of the sink, in
       which C falls to C/(1 + delta C dt/2).  The condition
       C_mid dt <= dh is dt C (1/dh - delta/2) <= 1: the largest of
       C (1/dh - delta/2) gives the step, with no division in the loop.  A
       cell with dh >= 2/delta imposes no limit (C_mid dt < 2/delta). */
    for (i = i0; i < i1; i++) {
        const double a = idh[i] - hd, c = C[i] * (a > 0.0 ? a : 0.0);
        m = c > m ? c : m;
    }
    return m;
}

double
ew_sv_cfl_dt(const ew_sv_state *s, const ew_sv_params *p)
{
    const double m = ew_sv_cfl_max(s, p, 0, s->n);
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
