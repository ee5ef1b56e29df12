/*
 * solver_internal.h -- private interface between the parts of the solver.
 *
 * Not installed and not part of the API.  The parts, one role per file
 * (after Clawpack and Athena++):
 *   mesh.c         the mass grid (uniform, graded) and its geometry
 *   init.c         the initial state (discontinuity, or (13) at t0)
 *   source.c       the sink, integrated exactly at fixed volume
 *   reconstruct.c  face states: donor cell, MUSCL-Hancock + limiters
 *   riemann.c      interface velocity and pressure of interior faces
 *   boundary.c     vacuum face, undisturbed ghost, the clean-cell test
 *   update.c       conservative update, primitive recovery, CFL limit
 *   workspace.c    configuration, workspace, the mesh extent and the
 *                  active region
 *   eos.c          the dense (Enskog) gas: its equation of state, sink and
 *                  Riemann solvers, used where params.dense is set
 *   eos_riemann.c  the dense gas's exact Riemann problem, and a shock
 *                  tube run with the kernels above (a test entry point)
 *   driver.c       step size, Strang step, advance, run, frames
 *   gravity.c      gravity: checks, hydrostatic states, the hydrostatic
 *                  face pressures, the top, the potential energy
 *   relax.c        the relaxing rotation: e_rot, the exchange source step,
 *                  the units of the hydro step and the conversions
 *   viscous.c      the Navier-Stokes-Fourier terms (transport option)
 *
 * Storage is struct-of-arrays with room for `cap` cells plus two ghosts;
 * nothing is allocated inside the time loop except when the active region
 * outgrows `cap` (doubling, rare).  Face i lies between cell i-1 and cell
 * i: face 0 is the vacuum face, face n the right end of the active region
 * (cell n is the undisturbed ghost).
 *
 * Mesh extent and active cells.  All of it is in workspace.c: the mesh is
 * fixed by (par.N, par.H_design, par.mesh, par.grading) through
 * ew_sv_mesh_face (mesh.c), which is defined for every face index (beyond
 * H_design the last cell size repeats); st.cap cells have storage and
 * geometry, the first st.n of them are active, the rest is the state (11).
 * Only ew_sv_active_init and ew_sv_active_track change n, cap or the
 * geometry.  A mesh that grows with the head replaces those two functions
 * (and ew_sv_mesh_face); the driver sees only st.n and the face arrays.
 */
#ifndef EW_SOLVER_INTERNAL_H
#define EW_SOLVER_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "common/ew_internal.h"
#include "solver/plate.h"

typedef struct {
    size_t n;          /* active cells                                      */
    size_t cap;        /* allocated cells (ghosts excluded)                 */

    /* Geometry, fixed in time (solver/mesh.c); per cell unless noted.      */
    double *hf;        /* faces: hf[i] = left face of cell i (cap + 2)      */
    double *h;         /* centres                                           */
    double *dh, *idh;  /* masses and their inverses                         */
    double *gL, *gR;   /* 1/(h_i - h_{i-1}), 1/(h_{i+1} - h_i)              */
    double *wL, *wR;   /* weights of the centred 3-point derivative         */
    double *bL, *bR;   /* slope bounds 1 + dh_{i-1}/dh_i, 1 + dh_{i+1}/dh_i */

    /* State: conserved per unit mass, and derived.                         */
    double *V, *u, *e; /* specific volume, velocity, internal energy        */
    double *Vn, *un, *en; /* the same after the hydro update (swapped in)   */
    double *rho, *P;   /* density, pressure P (p = P/gamma)                 */
    double *C;         /* Lagrangian sound speed sqrt(rho P)                */
    double *Pf;        /* pressure fed to the hydro step (solver/source.c)  */
    double *fix;       /* e removed by the dual-energy switch in the last
                          update, per unit mass (solver/update.c)           */

    /* Faces (cap + 2): states left (from cell i-1) and right (cell i).     */
    double *rL, *uL, *PL, *cL;  /* PL, PR hold P; ps below is P/gamma */
    double *rR, *uR, *PR, *cR;
    double *us;        /* interface velocity u*                             */
    double *ps;        /* interface pressure p* = P* / gamma                 */
    double *pu;        /* p* u*                                             */

    double *work;      /* per-cell scratch for outputs (X)                  */
    int edge;          /* nonzero once the exact head has passed face 1:
                          cell 0 then holds the vacuum-edge profile
                          (solver/reconstruct.c) and face 0 moves with the exact
                          front law u = -2/(gamma - 1) (solver/boundary.c) */
    double uf_t, uf_mid; /* velocity of that front law at t and at t + dt/2:
                          -2/(gamma - 1) + g t (solver/gravity.c)          */
    /* the relaxing rotation (solver/relax.c; NULL, 0 otherwise): e_rot per
       unit mass, and the frame's u, T_tr, T_rot in the caller's units */
    int rot_on;
    double *er, *uo, *To, *Ro;
    /* the locked gas off the plate (solver/viscous.c, (V14); 0,
       NULL otherwise): the rates (u' - u)/dt, (e' - e)/dt of its last
       transport step, of dt = ns_hist_dt (0 before the first) and of
       cells [0, ns_hist_n) */
    int ns_hist_on;
    size_t ns_hist_n;
    double ns_hist_dt;
    double *nsu, *nse;
    ew_sv_plate pl;    /* the vibrating floor (solver/plate.c)              */
    /* the imposed top face (ew_solver_config.top): its fluxes of the step */
    int top;
    double top_us, top_ps, top_pu;
} ew_sv_state;

/* The shape of the dense gas's centred rarefaction at delta = 0 near its
   tail, for the vacuum-edge profile of cell 0 (solver/eos.c): at fan
   points j = 0..EW_SV_FAN, the mean density w = m/(xi + U) of the fan's
   gas between the vacuum and the point, and the ratios of the point's
   density, u + U and e to their means there, and the exponents
   d ln(u + U)/d ln h and d ln P/d ln h of the fan at the point (j = 0:
   the dilute limits). */
#define EW_SV_FAN 128
typedef struct {
    double w[EW_SV_FAN + 1];
    double Rr[EW_SV_FAN + 1], Ru[EW_SV_FAN + 1], Re[EW_SV_FAN + 1];
    double ku[EW_SV_FAN + 1], kP[EW_SV_FAN + 1];
} ew_sv_fan;

/* Constants of one run, shared by the parts. */
typedef struct {
    double gamma;
    double gm1;        /* gamma - 1                                         */
    double igamma;     /* 1/gamma                                           */
    double ggm1;       /* gamma (gamma - 1)                                 */
    double esc;        /* 2/(gamma - 1)                                     */
    double z;          /* (gamma - 1)/(2 gamma), two-rarefaction exponent   */
    double iz;         /* 1/z                                               */
    double delta;
    int order;
    double eta;        /* dual-energy threshold (solver/update.c)           */
    ew_solver_mesh mesh;
    double grading;
    double H_design;   /* H(t_last): the span of the designed mesh          */
    size_t N;          /* cells in [0, H_design]                            */
    size_t buffer;
    double L;          /* mass of a finite layer; 0 for the half space      */
    size_t NL;         /* cells in [0, L] (face NL is h = L); 0: half space */
    double t_bottom;   /* when the exact head (12) reaches h = L              */
    ew_solver_bottom bottom;
    /* gravity (solver/gravity.c): all 0 without it */
    int grav_on;       /* gravity > 0 or a hydrostatic start                */
    double grav;       /* g                                                 */
    double G;          /* gamma g with a wall (the hydrostatic slope P_h of
                          the well-balanced reconstruction), else 0        */
    double gfree;      /* g without a wall (Hancock's half step), else 0    */
    ew_solver_initial initial;
    ew_sv_plate_par plate; /* the vibrating floor (solver/plate.c)          */
    /* The dense gas (solver/eos.c).  For the dilute gas dense = 0 and the
       undisturbed gas has c0 = 1, dd = delta, P0 = 1, U = esc, so that the
       products and quotients below that take them are exact there. */
    int dense;
    ew_dense_gas gas;
    double phi0;       /* initial solid fraction                            */
    double c0;         /* Lagrangian sound speed of the undisturbed gas at
                          t = 0, sqrt(K(phi0)) (D5)                         */
    double dd;         /* its cooling rate, delta g_0(phi0) (D6): its
                          T = (1 + dd t)^-2 and its head
                          H = c0 ln(1 + dd t)/dd                            */
    double P0;         /* its initial pressure Z(phi0) (D2)                 */
    double U;          /* the exact front speed U_esc(phi0) (D7)            */
    const ew_sv_fan *fan; /* the fan's shape (ew_sv_eos_init), NULL before   */
    /* The relaxing rotation (solver/relax.c): relax = 0 for the locked
       model (8), ts = 1.  Else the members above are those of the hydro
       step, the gas of exponent 5/3 in units of its sound speed (R2),
       ts = c0 its ratio to a_0, and rot the exchange system. */
    int relax;
    double ts;
    ew_rotation rot;
    /* Navier-Stokes transport (solver/viscous.c): all 0 for Euler.  With
       T = P/rho, sigma = ns_eta T^(1/2) rho u_h, q = -T^(1/2) (ns_kappa rho
       T_h + ns_mu T rho_h + ns_krot rho (T_rot)_h), the free-streaming heat
       flux ns_fs P T^(1/2), ns_ilim = 1/lambda of the limiter (V6); ns_r
       the factor of the heat and the viscous heating in e (V9: 1 but for
       rough spheres locked); ns_krot > 0 only for the relaxing rotation,
       whose rotational heat flux goes into e_rot (V10), with the part
       ns_murot of the mu flux. */
    int ns;
    double ns_eta, ns_kappa, ns_mu, ns_fs, ns_ilim, ns_r, ns_krot, ns_murot;
} ew_sv_params;

/* The parameters of a run of c to t_last (workspace.c); c must be valid
   but for the layer's cell count (then p->NL > EW_SOLVER_MAX_CELLS). */
void ew_sv_params_init(ew_sv_params *p, const ew_solver_config *c,
                       double t_last);

/* ---- gravity.c -------------------------------------------------- */
/* The name of the config field that the gravity options make invalid, or
   NULL. */
const char *ew_sv_gravity_check(const ew_solver_config *c);
/* The gravity members of p, after the rest of ew_sv_params_init: with
   gravity the whole layer is disturbed from t = 0 (t_bottom = 0) and the
   designed mesh spans it. */
void ew_sv_gravity_params(ew_sv_params *p, const ew_solver_config *c);
/* The total slope of P in cell i from the limited slope s of P - G h:
   s + G, bounded by P/half so that both face values stay positive (the
   MUSCL reconstruction, reconstruct.c; G = 0: s itself). */
static inline double
ew_sv_gravity_slope(double s, double G, double P, double half)
{
    double m, t;
    if (G == 0.0)
        return s;
    t = s + G;
    m = 0.999 * P / half;
    return t > m ? m : (t < -m ? -m : t);
}

/* ---- relax.c ---------------------------------------------------- */
#define EW_SV_GAMMA_TR (5.0 / 3.0)  /* the translational gas's exponent */
/* Nonzero for EW_ROTATION_RELAXING with rough spheres (beta != -1). */
int ew_sv_relax_on(const ew_solver_config *c);
/* The name of the rotation field that c makes invalid, or NULL. */
const char *ew_sv_relax_check(const ew_solver_config *c);
/* The config *h of the hydro step (R2) and the time scale *ts = c0 (c
   itself and 1 for the locked model). */
void ew_sv_relax_config(const ew_solver_config *c, ew_solver_config *h,
                        double *ts);
/* relax, ts and rot of p from the caller's config c. */
ew_status ew_sv_relax_params(ew_sv_params *p, const ew_solver_config *c);
/* (Re)allocate the four arrays of length len; free them. */
ew_status ew_sv_relax_reserve(ew_sv_state *s, size_t len);
void ew_sv_relax_release(ew_sv_state *s);
/* e_rot = theta_0 e on cells [i0, i1) (the undisturbed e), and on every
   active cell from its own e (the hydrostatic starts, ew_sv_relax_start). */
void ew_sv_relax_undisturbed(ew_sv_state *s, const ew_sv_params *p,
                             size_t i0, size_t i1, double e);
void ew_sv_relax_undisturbed_cells(ew_sv_state *s, const ew_sv_params *p);
/* ---- viscous.c: Navier-Stokes transport ------------------------- */
/* The name of the config field that the transport options make invalid,
   or NULL. */
const char *ew_sv_viscous_check(const ew_solver_config *c);
/* The arrays of the transport step's rates ((V14), viscous.c). */
ew_status ew_sv_viscous_reserve(ew_sv_state *s, size_t len);
void ew_sv_viscous_release(ew_sv_state *s);
/* The transport members of p (ns = 0 for Euler). */
void ew_sv_viscous_params(ew_sv_params *p, const ew_solver_config *c);

/* ---- mesh.c ----------------------------------------------------- */
/* Face i of the mesh (i may exceed N: beyond H_design the last cell size
   repeats). */
double ew_sv_mesh_face(const ew_sv_params *p, size_t i);
/* The number NL of cells in [0, L] of a finite layer (0 for the half
   space; EW_SOLVER_MAX_CELLS + 1 for one that needs more than
   EW_SOLVER_MAX_CELLS more cells); sets H_design = L when L does not
   exceed it. */
size_t ew_sv_mesh_layer_cells(ew_sv_params *p);
/* Fill the geometry of cells [i0, i1 + 2) (faces up to i1 + 3). */
void ew_sv_mesh_fill(ew_sv_state *s, const ew_sv_params *p, size_t i0,
                     size_t i1);

/* ---- init.c ----------------------------------------------------- */
/* Cells [i0, i1) to the undisturbed state (11) at time t. */
void ew_sv_init_undisturbed(ew_sv_state *s, const ew_sv_params *p,
                            size_t i0, size_t i1, double t);
/* Cells [0, n) to exact mass averages of the classical solution (13) at t0
   (rest state with P = 1 beyond h = t0), for the dense gas of its centred
   rarefaction (D8) over 0 < h < c0 t0; returns the number of cells that
   intersect the fan. */
size_t ew_sv_init_classical(ew_sv_state *s, const ew_sv_params *p, size_t n,
                            double t0);

/* ---- source.c --------------------------------------------------- */
/* Exact sink over time tau on cells [0, n): e, P and C updated.  Returns
   the energy removed, sum over cells of (e_before - e_after) dh. */
double ew_sv_sink(ew_sv_state *s, const ew_sv_params *p, double tau);
/* Pf = the exact time average over [t, t + dt] of the sink-only pressure,
   given the Strang mid-step state: Pf = P / (1 - (delta dt/2)^2 rho P). */
void ew_sv_flux_pressure(ew_sv_state *s, const ew_sv_params *p, double dt);
/* ew_sv_sink(s, p, tau) followed by ew_sv_flux_pressure(s, p, dt), in one
   pass over the cells (bit-identical to the two calls). */
double ew_sv_sink_flux_pressure(ew_sv_state *s, const ew_sv_params *p,
                                double tau, double dt);
/* ew_sv_sink(s, p, tau) and then *m = ew_sv_cfl_max(s, p, 0, n) (the
   CFL limit of the next step, update.c), in one pass over the cells
   (bit-identical to the two calls). */
double ew_sv_sink_cfl(ew_sv_state *s, const ew_sv_params *p, double tau,
                      double *m);

/* ---- reconstruct.c ----------------------------------------------------- */
/* Face states at t + dt/2 from cells [0, n) and the ghost n: the right
   state of face i and the left state of face i+1 from cell i.  Fills rL,
   uL, PL, cL of faces 1..n and rR, uR, PR, cR of faces 0..n-1. */
typedef void (*ew_sv_reconstruct_fn)(ew_sv_state *s, const ew_sv_params *p,
                                     double dt);
ew_sv_reconstruct_fn ew_sv_reconstruct_select(int order,
                                              ew_solver_limiter limiter);
/* The same for the dense gas (solver/eos.c). */
ew_sv_reconstruct_fn ew_sv_reconstruct_select_dense(int order,
                                                    ew_solver_limiter limiter);

/* ---- riemann.c -------------------------------------------------------- */
/* The interface of a Riemann solver, after Clawpack's rp1: face states in,
   fluxes and counts out; it does not see the rest of the solver state. */
typedef struct {
    const double *rL, *uL, *PL, *cL;   /* left states (from cell i-1)      */
    const double *rR, *uR, *PR, *cR;   /* right states (from cell i)       */
    double *us, *ps, *pu;              /* out: u*, p* = P* / gamma, p* u*  */
} ew_sv_faces;

typedef struct {
    size_t fallbacks;  /* faces solved by the two-rarefaction or two-shock
                          solver instead of the acoustic one (added to)     */
    size_t vacuum;     /* faces with vacuum between the fronts, P* = 0
                          (added to)                                       */
    size_t bad;        /* the face whose state is not finite, on failure   */
} ew_sv_rp_count;

/* Fluxes of faces [f0, f1).  0, or -1 if a face state is not finite
   (n->bad says which). */
typedef int (*ew_sv_riemann_fn)(const ew_sv_params *p, const ew_sv_faces *q,
                                size_t f0, size_t f1, ew_sv_rp_count *n);
ew_sv_riemann_fn ew_sv_riemann_select(ew_solver_riemann kind);

/* The face arrays of the state as a Riemann solver sees them. */
static inline ew_sv_faces
ew_sv_faces_of(ew_sv_state *s)
{
    ew_sv_faces q = {s->rL, s->uL, s->PL, s->cL, s->rR, s->uR, s->PR, s->cR,
                     s->us, s->ps, s->pu};
    return q;
}

/* ---- eos.c: the dense gas --------------------------------------- */
/* g_0, Z, K and G = int_0^phi g_0 at phi, no checks (closure/dense.c). */
double ew_dense_factors(const ew_dense_gas *gas, double phi, double *Z,
                        double *K, double *G);
/* The dense members of p from c (dense, gas, phi0, c0, dd, P0; U = esc
   until ew_sv_eos_init); the dilute values for phi0 = 0. */
void ew_sv_eos_params(ew_sv_params *p, const ew_solver_config *c);
/* p->U = U_esc(phi0) from the closure's quadrature, and the fan's shape
   into *fan (p->fan = fan).  EW_ENOMEM, EW_ETOL. */
ew_status ew_sv_eos_init(ew_sv_params *p, ew_sv_fan *fan);
/* P and C of a cell of density rho and internal energy e (dense gas). */
void ew_sv_eos_state(const ew_sv_params *p, double rho, double e, double *P,
                     double *C);
/* C of a state (rho, P) of the dense gas (the donor states of the repair). */
double ew_sv_eos_impedance(const ew_sv_params *p, double rho, double P);
/* The entropy S = e V^(gamma-1) exp(-(gamma-1) b G(phi0/V)) of (D4), and
   the e of entropy S at the volume V. */
double ew_sv_eos_entropy(const ew_sv_params *p, double e, double V);
double ew_sv_eos_entropy_e(const ew_sv_params *p, double S, double V);
/* The vacuum-edge face state of cell 0 (reconstruct.c) from its mean
   volume V, velocity u, the front law uf (-U, or -U + g t in gravity),
   internal energy e and the ratio f = Pf/P of its flux pressure: the face
   density, velocity and pressure, the local isentropic exponent there and
   the fan's slopes at the face, d ln(u - uf)/d ln h and d ln P/d ln h. */
void ew_sv_eos_edge(const ew_sv_params *p, double V, double u, double uf,
                    double e, double f, double *rb, double *ub, double *Pb,
                    double *Gb, double *ku, double *kP);
/* The density of the isothermal state T = 1 of pressure P of the gas
   (phi0, gas): rho Z(phi0 rho) = P, by bisection in phi (gravity.c's
   hydrostatic layer); NaN where P is beyond the pressure at close
   packing, ew_dense_isothermal_limit = phi_max Z(phi_max-)/phi0. */
double ew_dense_isothermal_rho(const ew_dense_gas *gas, double phi0, double P);
double ew_dense_isothermal_limit(const ew_dense_gas *gas, double phi0);
/* The escape speed int_0^rho (c/rho') drho' along the isentrope through
   (rho, P) (D7 for any state; 8-point Gauss-Legendre in s, above
   Torquato's kink split there and in v = ln(w/w0) beyond it, solver/eos.c). */
double ew_sv_eos_escape(const ew_sv_params *p, double rho, double P);
/* The dense gas's centred rarefaction at delta = 0 (D8) from rho = 1,
   T = 1 (the start at t0 > 0, init.c), in s = rho^((gamma-1)/2):
   J = int_0^1 sqrt(f) ds (ew_sv_eos_fan_total; p J is the escape speed of
   the quadrature), and at the point of the fan where C = rho c = chi
   (= h/t, in [0, c0]; beyond c0 the head), the integrals over [0, h] of V,
   u and E = e + u^2/2 per unit t, from the balances of the self-similar
   fan: out = {xi + U, u C - P/gamma, E C - P u/gamma}.  u + U = p int_0^s
   sqrt(f) by 16 panels of 8-point Gauss-Legendre, in v = ln(phi_c - phi)
   above Torquato's kink (p J is the closure's U_esc to 1e-15 up to
   phi0 = 0.5, 1.2e-12 at 0.6 and 2.8e-11 at 0.64- with Carnahan-Starling's
   g_0, 4e-13 with Torquato's to 0.63999); s by bisection. */
double ew_sv_eos_fan_total(const ew_sv_params *p);
void ew_sv_eos_fan_point(const ew_sv_params *p, double J, double chi,
                         double out[3]);
/* P and C of the densest state for the cells beyond close packing of a
   bed packed at the floor (gravity.c, at the collapse). */
void ew_sv_eos_packed(ew_sv_state *s, const ew_sv_params *p);
/* The contact pressure p_s = P_s / gamma (the star pressure) of the vibrating floor's piston
   problem (plate.c) for the dense gas; 0 (and *ps = 0) at lift-off. */
int ew_sv_eos_piston(const ew_sv_params *p, double r, double u, double P,
                     double w, double *ps);
/* The wall pressure of a finite layer's bottom from the face state next
   to it (boundary.c; the symmetric Riemann problem, local polytrope). */
double ew_sv_eos_wall_pressure(const ew_sv_params *p, double rho, double u,
                               double P, double C);
/* The sink, the flux pressure and the CFL maximum of source.c and
   update.c for the dense gas, whose sink rate is delta g_0 rho T^(1/2)
   = delta C g_0/sqrt(K). */
double ew_sv_eos_sink(ew_sv_state *s, const ew_sv_params *p, double tau);
void ew_sv_eos_flux_pressure(ew_sv_state *s, const ew_sv_params *p,
                             double dt);
double ew_sv_eos_cfl_max(const ew_sv_state *s, const ew_sv_params *p,
                         size_t i0, size_t i1);
/* The Riemann solvers for the dense gas (ew_sv_riemann_select's kinds). */
ew_sv_riemann_fn ew_sv_eos_riemann_select(ew_solver_riemann kind);

/* ---- boundary.c ------------------------------------------------- */
/* Nonzero when face n is the bottom of a finite layer (the active region
   covers the whole layer). */
static inline int
ew_sv_at_bottom(const ew_sv_state *s, const ew_sv_params *p)
{
    return p->NL != 0 && s->n == p->NL;
}
/* The ghost cell n: the undisturbed state with the flux pressure Pinf. */
void ew_sv_boundary_ghost(ew_sv_state *s, const ew_sv_params *p, double Pinf);
/* Fluxes of face 0 (vacuum) and face n (undisturbed, p* = Pinf/gamma). */
void ew_sv_boundary_fluxes(ew_sv_state *s, const ew_sv_params *p,
                           double Pinf);
/* Entropy K = P V^gamma of cell 0 before the hydro step, and the
   isentropic reset of cell 0 after it; returns the energy removed. */
double ew_sv_boundary_vacuum_entropy(const ew_sv_state *s,
                                     const ew_sv_params *p);
double ew_sv_boundary_vacuum_cell(ew_sv_state *s, const ew_sv_params *p,
                                  double K);
/* Index of the last disturbed cell among the last `look` cells, or
   (size_t)-1 when all of them are undisturbed at time t. */
size_t ew_sv_boundary_last_disturbed(const ew_sv_state *s,
                                     const ew_sv_params *p, size_t look,
                                     double t);

/* ---- update.c --------------------------------------------------- */
/* Conservative update of cells [0, n) over dt from the face fluxes into
   Vn, un, en, with rho, P, C of the new state, and the dual-energy switch
   (fix[i]); *fix_sum and *fix_cells receive what ew_sv_update_entropy_fix
   would return for this update.  Returns nonzero if a cell became
   non-physical. */
int ew_sv_update(ew_sv_state *s, const ew_sv_params *p, double dt,
                 double *fix_sum, size_t *fix_cells);
/* sum over cells [0, n) of fix_i dh_i, and the number of cells with
   fix_i != 0 (*cells) */
double ew_sv_update_entropy_fix(const ew_sv_state *s, size_t *cells);
/* A posteriori repair of non-physical cells: the faces of each such cell
   are solved again from first-order (donor cell) states and the cells
   next to them updated again, for up to `rounds` rounds.  Returns the
   first cell that is still non-physical or (size_t)-1; *faces counts the
   faces recomputed, n->vacuum the vacuum faces among them. */
size_t ew_sv_update_repair(ew_sv_state *s, const ew_sv_params *p,
                           ew_sv_riemann_fn riemann, double dt, double Pinf,
                           int rounds, size_t *faces, ew_sv_rp_count *n);
/* Swap the updated state in (V <-> Vn, u <-> un, e <-> en). */
void ew_sv_update_commit(ew_sv_state *s);
/* The largest dt with C_mid dt <= dh on cells [0, n), C_mid the Lagrangian
   sound speed after the first half of the sink (HUGE_VAL if none limits). */
double ew_sv_cfl_dt(const ew_sv_state *s, const ew_sv_params *p);
/* max over cells [i0, i1) of C (1/dh - delta/2)^+, the quantity whose
   inverse ew_sv_cfl_dt is (0 if no cell limits). */
double ew_sv_cfl_max(const ew_sv_state *s, const ew_sv_params *p, size_t i0,
                     size_t i1);
/* The largest dt that changes no cell volume by more than about half
   (finite layers after the reflection; HUGE_VAL if none limits). */
double ew_sv_volume_dt(const ew_sv_state *s);



/* The undisturbed pressure (11b) at t is ew_undisturbed_pressure
   (common/ew_internal.h); its time average over [t0, t1]: */
static inline double
ew_sv_Pinf_mean(double delta, double t0, double t1)
{
    /* (1/dt) integral of tau^-2 dt = 1/(tau0 tau1): no cancellation. */
    return 1.0 / ((1.0 + delta * t0) * (1.0 + delta * t1));
}

/* ---- the workspace (workspace.c, driver.c) ------------------------------ */
/* The addresses of the EW_SOLVER_WORKSPACE_ARRAYS arrays of a state, in the
   one order in which every block of them is laid out (workspace.c; the
   test tube of eos_riemann.c uses it too). */
void ew_sv_state_arrays(ew_sv_state *s, double **a[EW_SOLVER_WORKSPACE_ARRAYS]);

/* The state of the time integration between steps (the "evolve" state of
   GSL's odeiv2): time, exact head, budgets and counters.  The energy
   bookkeeping is explained in driver.c. */
typedef struct {
    double t;
    double head;           /* exact head (12) at the last sink substep      */
    double front;          /* X(0, t)                                       */
    double dissipated;     /* energy removed by the sink (driver.c)         */
    double swept_sum;      /* sum of head loss_inf                          */
    double vacuum_fix;     /* energy removed by the isentropic cell 0       */
    double entropy_fix;    /* energy removed by the dual-energy switch      */
    double wall_impulse;   /* integral of p* dt at the right face           */
    size_t sync_face;      /* next face the exact head reaches (cfl = 1)    */
    double kink_offset;    /* initial kink position minus H(t_start)        */
    size_t steps, cell_updates;
    size_t work;           /* cell updates since the last monitor call      */
    double cfl_m;          /* ew_sv_cfl_max of cells [0, cfl_n) after the last
                              sink half step (0 cells: none; driver.c)      */
    size_t cfl_n;
    /* gravity (solver/gravity.c) */
    double x_floor;        /* position of h = L at t0 (front at 0)          */
    double internal0, potential0; /* sum e dh and potential at t0       */
    double com;            /* sum over cells of dh times the centre of mass */
    double rho_max;        /* the largest density after the last step       */
    double t_collapse;     /* HUGE_VAL, or when rho_max exceeded
                              EW_SOLVER_COLLAPSE_DENSITY                    */
    int edge_off;          /* the top is no longer a free vacuum edge       */
    /* the relaxing rotation (solver/relax.c): the rotational halves of
       dissipated and swept_sum */
    double rot_dissipated, rot_swept_sum;
    double rot_internal0;  /* sum e_rot dh at t0 (gravity on a wall)       */
    double t_user, t_user_int; /* the caller's last time reached and its
                              image in the hydro's units                    */
    double ns_dt;          /* the last step, whose closing transport half
                              step is pending (0: none; driver.c)           */
} ew_sv_run;

struct ew_solver_workspace {
    ew_solver_config cfg;
    ew_sv_params par;
    ew_sv_state st;
    ew_sv_run run;
    ew_solver_info info;   /* cost and failure so far (dt_min HUGE_VAL
                              before the first step)                         */
    double *t_out;         /* output times of ew_solver_run                 */
    size_t n_out;
    size_t k_next;         /* first output time not yet delivered           */
    size_t frames;         /* frames taken so far (ew_solver_frame.index)   */
    ew_sv_reconstruct_fn reconstruct;
    ew_sv_riemann_fn riemann;
    ew_sv_fan fan;         /* the dense gas's fan (solver/eos.c)            */
    ew_status failed;      /* sticky: a failed step ends the workspace      */
    int in_run;            /* inside ew_solver_run (timing)                 */
};

/* The undisturbed state at t0 (discontinuity, t0 = 0) or (13) at t0 > 0 on
   the first cells, and the run state at t0.  EW_ENOMEM. */
ew_status ew_sv_active_init(ew_solver_workspace *w);
/* After a step: keep `buffer` undisturbed cells ahead of the last disturbed
   one (boundary.c says when a cell is disturbed), growing the storage if
   needed.  EW_ENOMEM. */
ew_status ew_sv_active_track(ew_solver_workspace *w);
/* Gravity's parts of the workspace (solver/gravity.c), no-ops without it:
   the start (after the initial state: the hydrostatic state, the whole
   layer disturbed, x_floor, the initial energies); the front law and the vacuum edge
   of a step from r->t over dt (every run); the ghost of the wall; the face
   states after the reconstruction; a donor face of the repair; the
   gravity diagnostics of a frame. */
void ew_sv_gravity_start(ew_solver_workspace *w);
void ew_sv_gravity_step(ew_solver_workspace *w, double dt);
void ew_sv_gravity_ghost(ew_sv_state *s, const ew_sv_params *p);
void ew_sv_gravity_faces(ew_sv_state *s, const ew_sv_params *p, double dt);
void ew_sv_gravity_donor_face(ew_sv_state *s, const ew_sv_params *p,
                              size_t f);
/* after the update of a step over dt (u new, un old): the centre of mass,
   the largest density and the collapse */
void ew_sv_gravity_moved(ew_solver_workspace *w, double dt);
void ew_sv_gravity_frame(const ew_solver_workspace *w, ew_solver_frame *f);
/* The vibrating floor (solver/plate.c; no-ops unless p->plate.on): the
   check (a field name or NULL), the constants, the start (after gravity's:
   the layer moving with the plate), the step limit, the plate over the
   step from r->t, the ghost and the face of h = L (boundary.c), the
   bookkeeping after the update, and the frame's members. */
const char *ew_sv_plate_check(const ew_solver_config *c);
void ew_sv_plate_params(ew_sv_params *p, const ew_solver_config *c);
void ew_sv_plate_start(ew_solver_workspace *w);
double ew_sv_plate_dt(const ew_solver_workspace *w, double dt);
void ew_sv_plate_step(ew_solver_workspace *w, double dt);
void ew_sv_plate_ghost(ew_sv_state *s);
void ew_sv_plate_face(ew_sv_state *s, const ew_sv_params *p);
void ew_sv_plate_moved(ew_solver_workspace *w, double dt);
void ew_sv_plate_frame(const ew_solver_workspace *w, ew_solver_frame *f);
/* The plate's mean velocity over the step in progress (viscous.c). */
double ew_sv_plate_velocity(const ew_solver_workspace *w);

/* The relaxing rotation's parts of the workspace (solver/relax.c): the
   start, the source step over tau from t_from in place of the sink
   (driver.c's sink_impl, the same flux_dt; returns the decrease of
   sum e dh, the translational energy), and the conversion of a frame and
   of the info into the caller's units (no-ops for the locked model). */
void ew_sv_relax_start(ew_solver_workspace *w);
double ew_sv_relax_sink(ew_solver_workspace *w, double t_from, double tau,
                        double flux_dt);
void ew_sv_relax_frame(ew_solver_workspace *w, ew_solver_frame *f);
void ew_sv_relax_info(const ew_solver_workspace *w, ew_solver_info *info);
/* The current time in the caller's units: exactly the last time it asked
   for while the workspace is there. */
double ew_sv_relax_time(const ew_solver_workspace *w);
/* The transport step over dt (viscous.c), at fixed V: u, e, P, C of the
   active cells; the wall's viscous stress in the wall impulse.  No-op for
   Euler and for dt = 0.  EW_ENONPHYS (w->info says where). */
ew_status ew_sv_viscous_step(ew_solver_workspace *w, double dt);
/* The dense gas's cooling zeta_U div u over the hyperbolic step just
   taken (viscous.c, (V13)); no-op unless dense with transport. */
void ew_sv_viscous_cooling(ew_solver_workspace *w);
/* The viscous stress sigma_n of a wall at face n moving at uw, from the
   state at the step's start (the lift-off test of plate.c); 0 for Euler. */
double ew_sv_viscous_wall_stress(const ew_sv_state *s, const ew_sv_params *p,
                                 double uw);

/* Record a failure (EW_ENONPHYS) of cell `cell` at time t in w->info. */
void ew_sv_fail(ew_solver_workspace *w, const char *what, size_t cell,
                double t);
/* Wall-clock seconds (for the cost in ew_solver_info). */
double ew_sv_now(void);

/* The span of the designed mesh (solver/mesh.c): H(t_last), but for
   delta > 0 at most H at tau = EW_SOLVER_GRADED_TAU, ln(tau_g)/delta. */
static inline double
ew_sv_design_head(double delta, double t_last)
{
    const double Hg = log(EW_SOLVER_GRADED_TAU) / delta;
    const double H = ew_head_of(t_last, delta);
    return (delta > 0.0 && H > Hg) ? Hg : H;
}

/* H(t) of (12) is ew_head_of (common/ew_internal.h); its inverse, the time
   at which the head reaches h (for y = delta h < 2^-30 the series
   h (1 + y/2 + y^2/6): expm1(y)/delta loses every digit when delta is
   subnormal, delta h being rounded to a multiple of 2^-1074): */
static inline double
ew_sv_head_time(double delta, double h)
{
    const double y = delta * h;
    if (!(delta > 0.0))
        return h;
    if (y < 0x1p-30)
        return h * (1.0 + y * (0.5 + y / 6.0));
    return expm1(y) / delta;
}

/* H(t) of the undisturbed gas, c0 ln(1 + dd t)/dd, and its inverse: (12)
   and ew_sv_head_time for the dilute gas, bit for bit (c0 = 1). */
static inline double
ew_sv_head(const ew_sv_params *p, double t)
{
    return p->c0 * ew_head_of(t, p->dd);
}

static inline double
ew_sv_head_time_of(const ew_sv_params *p, double h)
{
    return ew_sv_head_time(p->dd, h / p->c0);
}

#endif /* EW_SOLVER_INTERNAL_H */
