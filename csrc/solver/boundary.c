/*
 * boundary.c -- the two ends of the active region.
 *
 * Left, face 0 (h = 0): vacuum.  The exact solution of the Riemann problem
 * between vacuum and the state R next to it is a rarefaction into vacuum:
 * the face pressure is 0 and the face (the vacuum front) moves with the
 * escape velocity of that state, u* = u_R - 2 a_R/(gamma - 1), a = sqrt(P/rho)
 * (Toro, section 4.6).  No momentum or energy crosses it.
 *
 * The front.  The gas particle at h = 0 feels no pressure gradient, since
 * P vanishes there faster than linearly in h for every delta
 * (P ~ h^(2 gamma/(gamma+1)), the leading term of the tail solution (14),
 * (16)): it keeps the velocity it took when the wall was removed, and the
 * front moves at exactly u = -2/(gamma - 1) for all t and delta
 * (docs/solver.md).  With the second-order scheme, once the exact head has
 * passed face 1 this law is the velocity of face 0, and cell 0 is
 * reconstructed with the vacuum-edge profile that ends in it
 * (reconstruct.c).  The vacuum Riemann solution of the cell average, used
 * before, made the front 2-4 % too fast at every resolution: it takes the
 * cell's velocity, and that velocity carried an error that the graded mesh
 * reproduces at every N (docs/solver.md).
 *
 * Right, face n: the gas beyond the active region is undisturbed and known
 * exactly, (11): rho = 1, u = 0, P = tau^-2.  Cell n is a ghost holding that
 * state, with the flux pressure Pinf = 1/(tau_n tau_{n+1}), the exact time
 * average of tau^-2 over the step (solver/source.c).  The face pressure is
 * set to exactly Pinf/gamma, so that the momentum of the active region
 * changes by exactly -(1/gamma) integral tau^-2 dt per step; the face
 * velocity comes from the acoustic solver against the ghost (it vanishes to
 * round-off while the cells next to the face are undisturbed).
 *
 * The bottom of a finite layer (ew_sv_at_bottom: the active region has
 * reached h = L).  A wall reflects: the ghost is the mirror image of the
 * last cell (same V, e, P, opposite u; the mesh mirrors too, mesh.c), so
 * the last cell's slopes see a symmetric neighbour, and face n is the
 * Riemann problem between the face state and its mirror image, whose
 * exact solution has u* = 0: a rarefaction when the gas moves away from
 * the wall (u_L < 0, the only case in this problem),
 *     P* = P_L (1 + (gamma-1) u_L/(2 a_L))^(2 gamma/(gamma-1)), a = sqrt(P/rho),
 * and P* = 0 if the bracket is not positive (the gas leaves the wall
 * faster than it can follow); the acoustic P* = P_L + gamma C_L u_L of a
 * weak compression otherwise.  No energy crosses the wall (u* = 0), and the
 * impulse p* dt it delivers is summed (wall_impulse): the momentum balance
 * -sum u dh = wall_impulse then holds to rounding.  Until the head reaches
 * the wall the gas next to it is undisturbed and P* is (11b) to rounding.
 * A vacuum bottom (a free layer solved directly, without the symmetry the
 * Python layer uses) is the mirror of face 0 without its vacuum-edge
 * profile: P* = 0 and u* = u_L + 2 a_L/(gamma - 1), the ghost a copy of the
 * last cell (zero slopes there).
 *
 * A vibrating floor (bottom = plate) is a one-sided contact: the wall's
 * problem with the plate's velocity while in contact, the vacuum bottom's
 * while free (solver/plate.c).
 *
 * The cell next to the vacuum.  The first steps average the vacuum fan
 * over cell 0, and the mass average of a fan has the variance of its
 * velocity as internal energy: cell 0 would keep an entropy up to 10^3
 * times that of the gas (the start-up error of a Lagrangian scheme at a
 * free surface), its sound speed would drive the vacuum front far beyond
 * the escape velocity, and its pressure would squeeze cell 1 until a
 * second-order step makes e negative there.  The exact solution is
 * isentropic along particle paths apart from the sink, so in the hydro step
 * cell 0 keeps its entropy: after the conservative update its pressure is
 * reset to K rho^gamma, K = P/rho^gamma before the step.  This is the one
 * place where the scheme does not conserve energy; the energy it removes
 * is returned to the driver, reported in the energy budget (`residual`),
 * and is of the order of the mass of cell 0, H/N^q.
 *
 * The active region.  After every step the last `look` cells are examined;
 * a cell counts as disturbed when it differs from (11) by more than a
 * relative 1e-10 in V or e, or by more than 1e-10 a_inf in u.  The driver
 * adds undisturbed cells so that `buffer` clean cells always separate the
 * last disturbed cell from the ghost.  A second-order step moves
 * information by at most two cells, so with buffer >= 3 no disturbance
 * above that level ever reaches the ghost: the truncation costs a relative
 * 1e-10 of the wave amplitude in the last cells, far below the
 * discretisation error.
 */
#include <math.h>

#include "solver/solver_internal.h"

#define EW_SV_CLEAN_TOL 1e-10

void
ew_sv_boundary_ghost(ew_sv_state *s, const ew_sv_params *p, double Pinf)
{
    const size_t n = s->n;
    /* (the dense gas: Pinf = P0 T, C = c0 T^(1/2); exact for the dilute) */
    const double T = Pinf / p->P0;
    const double C = p->c0 * sqrt(T);

    if (ew_sv_at_bottom(s, p) && n > 0) {
        const double sign = (p->bottom == EW_BOTTOM_WALL) ? -1.0 : 1.0;
        s->V[n] = s->V[n - 1];
        s->u[n] = sign * s->u[n - 1];
        s->e[n] = s->e[n - 1];
        s->rho[n] = s->rho[n - 1];
        s->P[n] = s->P[n - 1];
        s->Pf[n] = s->Pf[n - 1];
        s->C[n] = s->C[n - 1];
        s->rR[n] = s->rho[n];
        s->uR[n] = s->u[n];
        s->PR[n] = s->Pf[n];
        s->cR[n] = s->C[n];
        if (p->plate.on)
            ew_sv_plate_ghost(s);  /* mirrored about the plate (plate.c) */
        return;
    }
    s->V[n] = 1.0;
    s->u[n] = 0.0;
    s->e[n] = T / p->ggm1;
    s->rho[n] = 1.0;
    s->P[n] = Pinf;
    s->Pf[n] = Pinf;
    s->C[n] = C;
    s->rR[n] = 1.0;
    s->uR[n] = 0.0;
    s->PR[n] = Pinf;
    s->cR[n] = C;
}

void
ew_sv_boundary_fluxes(ew_sv_state *s, const ew_sv_params *p, double Pinf)
{
    const size_t n = s->n;

    /* Face 0: rarefaction into vacuum.  Once the fan covers cell 0 the
       face is the particle h = 0, which keeps the escape velocity it took
       at t = 0+ (see the top); before that, the vacuum Riemann solution of
       the cell's state. */
    if (s->top) {
        /* the imposed top face (ew_solver_config.top, driver.c) */
        s->us[0] = s->top_us;
        s->ps[0] = s->top_ps;
        s->pu[0] = s->top_pu;
    } else {
        if (s->edge && p->order == 2) {
            s->us[0] = s->uf_mid;      /* -U, -U + g t with gravity */
        } else if (p->dense) {
            s->us[0] = s->uR[0] - ew_sv_eos_escape(p, s->rR[0], s->PR[0]);
        } else {
            double a = sqrt(s->PR[0] / s->rR[0]);
            s->us[0] = s->uR[0] - p->esc * a;
        }
        s->ps[0] = 0.0;
        s->pu[0] = 0.0;
    }
    /* Face n of a finite layer: the wall or the vacuum (see the top). */
    if (ew_sv_at_bottom(s, p)) {
        const double rl = s->rL[n], ul = s->uL[n], Pl = s->PL[n];
        const double al = sqrt(Pl / rl);
        if (p->plate.on) {
            ew_sv_plate_face(s, p);    /* contact or free (plate.c) */
            return;
        }
        if (p->bottom == EW_BOTTOM_VACUUM) {
            s->us[n] = ul + (p->dense ? ew_sv_eos_escape(p, rl, Pl) : p->esc * al);
            s->ps[n] = 0.0;
        } else {
            double Ps;
            if (p->dense) {        /* solver/eos.c */
                Ps = ew_sv_eos_wall_pressure(p, rl, ul, Pl, s->cL[n]);
            } else if (ul < 0.0) {
                const double b = 1.0 + 0.5 * p->gm1 * ul / al;
                Ps = (b > 0.0) ? Pl * pow(b, 2.0 * p->gamma / p->gm1) : 0.0;
            } else {
                Ps = Pl + p->gamma * s->cL[n] * ul;
            }
            s->us[n] = 0.0;
            s->ps[n] = Ps * p->igamma;
        }
        s->pu[n] = s->ps[n] * s->us[n];
        return;
    }
    /* Face n: exact undisturbed pressure, acoustic velocity. */
    {
        double cl = s->cL[n], cr = s->cR[n];
        double u = (cl * s->uL[n] - p->igamma * (Pinf - s->PL[n])) / (cl + cr);
        s->us[n] = u;
        s->ps[n] = Pinf * p->igamma;
        s->pu[n] = s->ps[n] * u;
    }
}

double
ew_sv_boundary_vacuum_entropy(const ew_sv_state *s, const ew_sv_params *p)
{
    if (p->dense)
        return ew_sv_eos_entropy(p, s->e[0], s->V[0]);
    return s->P[0] * pow(s->V[0], p->gamma);
}

double
ew_sv_boundary_vacuum_cell(ew_sv_state *s, const ew_sv_params *p, double K)
{
    const double V = s->Vn[0];
    double P, e, removed;

    if (!(V > 0.0 && V < HUGE_VAL))
        return 0.0;         /* left for the physical check to report */
    if (p->dense) {
        /* the entropy of (D4) for the dense gas (solver/eos.c) */
        e = ew_sv_eos_entropy_e(p, K, V);
        removed = (s->en[0] - e) * s->dh[0];
        s->en[0] = e;
        s->rho[0] = 1.0 / V;
        ew_sv_eos_state(p, s->rho[0], e, &s->P[0], &s->C[0]);
        return removed;
    }
    P = K * pow(V, -p->gamma);
    e = P * V / p->ggm1;
    removed = (s->en[0] - e) * s->dh[0];
    s->en[0] = e;
    s->P[0] = P;
    s->rho[0] = 1.0 / V;
    s->C[0] = sqrt(P / V);
    return removed;
}

size_t
ew_sv_boundary_last_disturbed(const ew_sv_state *s, const ew_sv_params *p,
                              size_t look, double t)
{
    const size_t n = s->n;
    const double tau = 1.0 + p->dd * t;
    const double einf = ew_undisturbed_pressure(t, p->dd) / p->ggm1;
    const double tol = EW_SV_CLEAN_TOL;
    size_t i, lo = (look < n) ? n - look : 0;

    for (i = n; i-- > lo;) {
        if (fabs(s->u[i]) * tau > tol || fabs(s->V[i] - 1.0) > tol
            || fabs(s->e[i] - einf) > tol * einf)
            return i;
    }
    return (size_t)-1;
}
