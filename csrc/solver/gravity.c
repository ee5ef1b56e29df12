/*
 * gravity.c -- a finite layer in a uniform gravity g.
 *
 * The equations.  g points from the vacuum into the gas (toward h = L),
 * in the units of (7), a_0 / (m/(sigma^2 rho_0 a_0)).  In the mass
 * coordinate the momentum equation (8b) gains the body force per unit
 * mass, and the total energy its work:
 *     u_t + p_h = g,   (e + u^2/2)_t + (p u)_h = g u - S,   p = P/gamma,
 * so that with u < 0 toward the vacuum, d/dt int u dh = g L - p(L), the
 * wall force F_wall = p(L) (docs/solver.md, "Gravity").  With the
 * Eulerian position x (dx/dt = u) the potential energy per area above the
 * floor is g int (x_floor - x) dh, and kinetic + internal + potential +
 * dissipated energy is conserved.
 *
 * Hydrostatic states.  u = 0 needs p_h = g: p = g h + p(0), linear in h
 * whatever the temperature profile, and p(0) = 0 at a vacuum top.  The
 * initial states EW_INITIAL_HYDROSTATIC (T = P/rho = 1, the isothermal
 * layer, whose top has no finite height: dx = dh/rho = dh/(gamma g h))
 * and EW_INITIAL_ISENTROPIC (P/rho^gamma constant, T = 1 at the floor; a
 * finite top, where T -> 0) take P_i = gamma g h_i in cell i, exact as a
 * mass average of a linear function, and V_i = 1/rho(h_i) at the cell's
 * centre of mass (the mass average of V of the isothermal layer diverges
 * in cell 0).
 *
 * Well balanced.  The face pressures come from the reconstruction of the
 * deviation P - G h, G = gamma g, instead of P: its slopes are the
 * differences of P less G (in the mass coordinate the hydrostatic slope
 * is the constant G), limited as before, and G is added back
 * (ew_sv_gravity_slope, reconstruct.c).  A hydrostatic state has zero
 * deviation slopes, so both sides of every face see p* = g h_face, u* = 0,
 * and the update
 *     u_i += -(dt/dh_i)(p*_{i+1} - p*_i) + g dt = g dt - g dt
 * leaves it at rest to rounding.  This is the hydrostatic reconstruction
 * of well-balanced Godunov schemes (LeVeque, J. Comput. Phys. 146, 1998;
 * Kaeppeli & Mishra, J. Comput. Phys. 259, 2014), which in the mass
 * coordinate needs no local equilibrium profile: the equilibrium pressure
 * is linear in h for every equation of state and temperature.  The Hancock
 * half step of u uses the total slope with the force,
 * -(1/gamma)(sp - G) dt/2.  The total slope is bounded so that both face
 * values stay positive (a cell lighter than the weight of its own half).
 * Cell 0 and the donor cell (order 1, the repair) take the hydrostatic
 * faces P_i -+ G (distance from the centre to the face); the top face is
 * floored at 0 (vacuum), and a top face pressure below 1e-10 of the
 * cell's is taken as 0: it is the rounding of P_0 - G h_0 of a hydrostatic
 * top, whose vacuum speed 2 a/(gamma - 1) would grow like its square root.
 * At the wall the ghost continues the deviation symmetrically,
 * P_ghost = P_{n-1} + G dh_{n-1}.  Without a wall (bottom = vacuum) no
 * hydrostatic state exists and the reconstruction is the usual one (G = 0);
 * the force enters the Hancock half step of every face as g dt/2.
 *
 * The source.  Per cell the momentum gains g dt (exact: the force is
 * constant) and the total energy the work g dt (u_old + u_new)/2
 * (update.c), which changes only the kinetic energy: the internal energy
 * is updated as the hydro step would with every velocity at mid-step.
 * The potential energy is g sum dh_i (x_floor - xi_i), xi_i the centre of
 * mass of cell i, which moves with the cell's velocity; so
 * sum dh_i xi_i, the layer's centre of mass times L, advances by dt times
 * the mean of the momentum sum u dh before and after the step (trapezoid,
 * ew_sv_gravity_moved), and the potential loses exactly the work the
 * source gives: kinetic + internal + potential is conserved to rounding
 * at delta = 0 apart from the reported vacuum_fix and entropy_fix.  (At
 * t0 xi_i is the mid-point of the cell; the mid-points X of the output
 * differ from the centres of mass by the scheme's truncation.)  In a
 * freely falling frame (no wall) the scheme is the g = 0 scheme with every
 * velocity shifted by g t, to rounding: the Hancock face states and u*
 * carry g (t + dt/2), the front law and the dual-energy switch too, and
 * the free layer keeps the g = 0 mesh, head synchronisation and steps.
 *
 * The top.  The vacuum-edge profile of cell 0 and the exact front law
 * (boundary.c, reconstruct.c) hold while the top is a free rarefaction
 * edge: P ~ h^(2 gamma/(gamma+1)) has no gradient at h = 0, so the top
 * particle falls freely, u = -2/(gamma - 1) + g t.  The profile then lives
 * in the falling frame (s->uf_t).  Once cell 0 no longer moves away from
 * the top (u_0 <= the front law: the top falls onto the gas below) the
 * edge is switched off for good, and face 0 takes the vacuum Riemann
 * solution of cell 0's hydrostatic top state; a hydrostatic start never
 * uses the edge.
 *
 * The dense gas (solver/eos.c).  Nothing above depends on the equation
 * of state: the hydrostatic pressure is linear in h for the Enskog gas
 * too, the dense reconstruction limits the same deviation P - G h, and
 * the wall's symmetric Riemann problem and the acoustic solver see equal
 * pressures and velocities on the two sides of every face of a
 * hydrostatic state.  Its hydrostatic start is the isothermal one (T = 1,
 * rho Z(phi0 rho) = P_i by bisection, ew_dense_isothermal_rho); its
 * isentropic layer is refused (the dense isentrope has no closed form
 * for rho(P), and the isothermal start is the one a settled bed
 * approximates).  The edge's fan (ew_sv_eos_edge) lives in the falling
 * frame as the dilute profile does, and its switch uses the dense head
 * c0 ln(1 + dd t)/dd.  Under its weight the cooling dense gas compacts
 * toward close packing at the floor, where its equation of state ends:
 * the run stops (t_collapse) once phi0 rho_max reaches
 * EW_SOLVER_PACKED_FRACTION of it.
 *
 * The whole layer is disturbed at t = 0 (gravity acts on all of it): all
 * its cells are active, the mesh is designed over [0, L], and the
 * integrals cover the layer.
 */
#include <math.h>

#include "solver/solver_internal.h"

#define EW_SV_TOP_TOL 1e-10

const char *
ew_sv_gravity_check(const ew_solver_config *c)
{
    if (!(c->gravity >= 0.0 && c->gravity <= EW_SOLVER_GRAVITY_MAX))
        return "gravity";
    if ((unsigned)c->initial >= EW_INITIAL_COUNT)
        return "initial";
    /* a half space in gravity has no state to start from (its pressure
       would grow without bound); a hydrostatic state needs the floor */
    if (c->gravity > 0.0 && (c->layer == 0.0 || c->t0 != 0.0))
        return "gravity";
    if (c->initial != EW_INITIAL_UNIFORM
        && !(c->gravity > 0.0 && (c->bottom == EW_BOTTOM_WALL
                                  || c->bottom == EW_BOTTOM_PLATE)))
        return "initial";
    return ew_sv_plate_check(c);        /* solver/plate.c */
}

void
ew_sv_gravity_params(ew_sv_params *p, const ew_solver_config *c)
{
    /* (a vibrating floor is a wall in contact: solver/plate.c) */
    const int wall = c->bottom == EW_BOTTOM_WALL
                     || c->bottom == EW_BOTTOM_PLATE;

    p->grav_on = c->gravity > 0.0 && c->layer > 0.0;
    p->grav = p->grav_on ? c->gravity : 0.0;
    p->G = (p->grav_on && wall) ? c->gamma * c->gravity : 0.0;
    p->gfree = (p->grav_on && !wall) ? c->gravity : 0.0;
    p->initial = c->initial;
    ew_sv_plate_params(p, c);
    if (!p->grav_on || !wall)
        return;     /* free fall: the g = 0 mesh, head and steps */
    p->H_design = p->L;
    p->NL = ew_sv_mesh_layer_cells(p);
    p->t_bottom = 0.0;
}

/* The hydrostatic state (see the top) in cells [0, NL).  The dense gas
   (solver/eos.c) has only the isothermal one: T = 1, e = 1/(gamma
   (gamma - 1)), and rho Z(phi0 rho) = P_i solved for rho
   (ew_dense_isothermal_rho; the validation keeps P(L) below close
   packing). */
static void
hydrostatic_impl(ew_sv_state *s, const ew_sv_params *p)
{
    const double PL = p->G * p->L;
    size_t i;

    for (i = 0; i < p->NL; i++) {
        const double P = p->G * s->h[i];
        double rho = (p->initial == EW_INITIAL_HYDROSTATIC)
                     ? P : PL * pow(P / PL, p->igamma);
        if (p->dense)
            rho = ew_dense_isothermal_rho(&p->gas, p->phi0, P);
        s->V[i] = 1.0 / rho;
        s->u[i] = 0.0;
        s->e[i] = p->dense ? 1.0 / p->ggm1 : P / (p->ggm1 * rho);
        s->rho[i] = rho;
        s->P[i] = P;
        s->C[i] = p->dense ? ew_sv_eos_impedance(p, rho, P) : sqrt(rho * P);
        s->Pf[i] = P;
    }
}

/* g sum dh_i (x_floor - xi_i) from com = sum dh_i xi_i */
static double
potential_impl(const ew_sv_params *p, const ew_sv_run *r)
{
    return p->grav * (r->x_floor * p->L - r->com);
}

void
ew_sv_gravity_start(ew_solver_workspace *w)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;
    double x = 0.0, I = 0.0, com = 0.0;
    size_t i;

    r->x_floor = p->L;            /* a uniform layer, front at 0 */
    r->t_collapse = HUGE_VAL;
    if (!p->grav_on) {
        ew_sv_plate_start(w);     /* (its frame members: no plate) */
        return;
    }
    if (p->initial != EW_INITIAL_UNIFORM)
        hydrostatic_impl(s, p);
    for (i = 0; i < p->NL; i++) {
        const double Vdh = s->V[i] * s->dh[i];
        com += (x + 0.5 * Vdh) * s->dh[i];
        x += Vdh;
        I += s->e[i] * s->dh[i];
    }
    r->x_floor = x;
    r->com = com;
    if (p->bottom != EW_BOTTOM_VACUUM)
        r->head = p->L;           /* all of it is disturbed: no head sync */
    r->internal0 = I;
    r->potential0 = potential_impl(p, r);
    r->edge_off = p->initial != EW_INITIAL_UNIFORM;
    ew_sv_plate_start(w);         /* the layer moves with the plate */
}

void
ew_sv_gravity_step(ew_solver_workspace *w, double dt)
{
    const ew_sv_params *p = &w->par;
    ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;

    if (!p->grav_on) {
        s->uf_t = s->uf_mid = -p->U;
        return;
    }
    /* (a layer on a plate starts with the plate's velocity A omega) */
    s->uf_t = p->plate.A * p->plate.omega - p->U + p->grav * r->t;
    s->uf_mid = p->plate.A * p->plate.omega - p->U
                + p->grav * (r->t + 0.5 * dt);
    ew_sv_plate_step(w, dt);      /* solver/plate.c */
    /* the edge needs the fan over cell 0 (the driver's test counts the
       whole layer as disturbed) and a top that still leaves the gas; the
       head is the gas's own, c0 ln(1 + dd t)/dd, that of (12) for the
       dilute gas bit for bit */
    s->edge = s->edge && !r->edge_off
              && ew_sv_head(p, r->t) >= s->hf[1] * (1.0 - 1e-9);
    if (s->edge && !(s->u[0] - s->uf_t > 0.0)) {
        r->edge_off = 1;
        s->edge = 0;
    }
}

void
ew_sv_gravity_ghost(ew_sv_state *s, const ew_sv_params *p)
{
    const size_t n = s->n;

    if (p->G == 0.0 || !ew_sv_at_bottom(s, p) || n == 0)
        return;
    s->P[n] = s->P[n - 1] + p->G * s->dh[n - 1];
    s->Pf[n] = s->Pf[n - 1] + p->G * s->dh[n - 1];
    s->PR[n] = s->Pf[n];
}

/* A hydrostatic face pressure below the centre: floored at vacuum, and
   the rounding of a hydrostatic top taken as vacuum (see the top). */
static inline double
face_below_impl(double P, double drop)
{
    const double v = P - drop;
    return v > EW_SV_TOP_TOL * P ? v : 0.0;
}

/* Hydrostatic donor faces of cell i: PR[i], PL[i+1]. */
static inline void
donor_cell_impl(ew_sv_state *s, const ew_sv_params *p, size_t i)
{
    s->PR[i] = face_below_impl(s->Pf[i], p->G * (s->h[i] - s->hf[i]));
    s->PL[i + 1] = s->Pf[i] + p->G * (s->hf[i + 1] - s->h[i]);
}

void
ew_sv_gravity_faces(ew_sv_state *s, const ew_sv_params *p, double dt)
{
    const double hdt = 0.5 * dt;
    const size_t n = s->n;
    size_t i, last;

    if (!p->grav_on || n == 0)
        return;
    if (s->edge && p->order == 2) {
        /* the profile's face state of cell 0 falls with the gas */
        s->uL[1] += hdt * p->grav;
        return;
    }
    /* cell 0 at order 2 (zero slopes), every cell at order 1 */
    last = (p->order == 1) ? n : 1;
    for (i = 0; i < last; i++) {
        if (p->G != 0.0)
            donor_cell_impl(s, p, i);
        s->uR[i] += hdt * p->gfree;
        s->uL[i + 1] += hdt * p->gfree;
    }
}

void
ew_sv_gravity_donor_face(ew_sv_state *s, const ew_sv_params *p, size_t f)
{
    if (p->G == 0.0)
        return;
    if (f > 0)
        s->PL[f] += p->G * (s->hf[f] - s->h[f - 1]);
    if (f < s->n)
        s->PR[f] = face_below_impl(s->PR[f], p->G * (s->h[f] - s->hf[f]));
}

void
ew_sv_gravity_moved(ew_solver_workspace *w, double dt)
{
    const ew_sv_state *s = &w->st;
    ew_sv_run *r = &w->run;
    double m = 0.0, rmax = 0.0;
    size_t i;

    if (!w->par.grav_on)
        return;
    for (i = 0; i < s->n; i++) {
        m += (s->un[i] + s->u[i]) * s->dh[i];
        rmax = s->rho[i] > rmax ? s->rho[i] : rmax;
    }
    r->com += 0.5 * dt * m;
    r->rho_max = rmax;
    ew_sv_plate_moved(w, dt);
    /* (r->t is still the start of the step; the dense gas collapses at
       close packing, where its equation of state ends: a cell pressed
       beyond it reports the pressure of the densest state) */
    if (rmax > EW_SOLVER_COLLAPSE_DENSITY)
        r->t_collapse = r->t + dt;
    if (w->par.dense && !(w->par.phi0 * rmax
                          < EW_SOLVER_PACKED_FRACTION * EW_SOLID_FRACTION_MAX)) {
        r->t_collapse = r->t + dt;
        ew_sv_eos_packed(&w->st, &w->par);   /* (no NaN P beyond packing) */
    }
}

void
ew_sv_gravity_frame(const ew_solver_workspace *w, ew_solver_frame *f)
{
    const ew_sv_params *p = &w->par;
    const ew_sv_run *r = &w->run;

    ew_sv_plate_frame(w, f);      /* the plate's members (solver/plate.c) */
    f->potential = 0.0;
    f->collapse = (r->t_collapse < HUGE_VAL) ? r->t_collapse : 0.0;
    f->top = (p->NL != 0) ? r->x_floor - r->front : 0.0;
    if (!p->grav_on)
        return;
    f->potential = potential_impl(p, r);
    if (p->bottom != EW_BOTTOM_VACUUM)
        f->swept = r->internal0;  /* nothing is swept: all of it is disturbed */
    f->residual = f->swept - (f->kinetic + f->internal + f->dissipated)
                  - (f->potential - r->potential0);
    /* a plate's work and the layer's start with the plate's velocity */
    f->residual += f->injected + w->st.pl.kinetic0;
}
