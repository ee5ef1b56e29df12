/*
 * solver_internal.h -- private interface between the parts of the solver.
 *
 * Not installed and not part of the API.  The parts, one role per file
 * (after Clawpack and Athena++):
 *   solver_mesh.c      the mass grid (uniform, graded) and its geometry
 *   solver_init.c      the initial state (discontinuity, or (13) at t0)
 *   solver_source.c    the sink, integrated exactly at fixed volume
 *   reconstruct.c      face states: donor cell, MUSCL-Hancock + limiters
 *   riemann.c          interface velocity and pressure of interior faces
 *   solver_boundary.c  vacuum face, undisturbed ghost, the active region
 *   solver_update.c    conservative update, primitive recovery, CFL
 *   solver.c           configuration, workspace, time integrator, outputs
 *
 * Storage is struct-of-arrays with room for `cap` cells plus two ghosts;
 * nothing is allocated inside the time loop.  Face i lies between cell
 * i-1 and cell i: face 0 is the vacuum face, face n the right end of the
 * active region (cell n is the undisturbed ghost).
 */
#ifndef EW_SOLVER_INTERNAL_H
#define EW_SOLVER_INTERNAL_H

#include <stddef.h>

#include "expwave.h"

typedef struct {
    size_t n;          /* active cells                                      */
    size_t cap;        /* allocated cells (ghosts excluded)                 */

    /* Geometry, fixed in time (solver_mesh.c); per cell unless noted.      */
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
    double *Pf;        /* pressure fed to the hydro step (solver_source.c)  */
    double *fix;       /* e removed by the dual-energy switch in the last
                          update, per unit mass (solver_update.c)           */

    /* Faces (cap + 2): states left (from cell i-1) and right (cell i).     */
    double *rL, *uL, *pL, *cL;
    double *rR, *uR, *pR, *cR;
    double *us;        /* interface velocity u*                             */
    double *ps;        /* interface pressure p* = P* / gamma                 */
    double *pu;        /* p* u*                                             */

    double *work;      /* per-cell scratch for outputs (X)                  */
    size_t vacuum_faces; /* Riemann problems with vacuum between the fronts
                            (riemann.c), over the run                       */
    int edge;          /* nonzero once the exact head has passed face 1:
                          cell 0 then holds the vacuum-edge profile
                          (reconstruct.c) and face 0 moves with the exact
                          front law u = -2/(gamma - 1) (solver_boundary.c) */
} ew_sv_state;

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
    double eta;        /* dual-energy threshold (solver_update.c)           */
    ew_solver_mesh mesh;
    double grading;
    double H_design;   /* H(t_last): the span of the designed mesh          */
    size_t N;          /* cells in [0, H_design]                            */
    size_t buffer;
} ew_sv_params;

/* ---- solver_mesh.c ----------------------------------------------------- */
/* Face i of the mesh (i may exceed N: beyond H_design the last cell size
   repeats). */
double ew_sv_mesh_face(const ew_sv_params *p, size_t i);
/* Fill the geometry of cells [i0, i1 + 2) (faces up to i1 + 3). */
void ew_sv_mesh_fill(ew_sv_state *s, const ew_sv_params *p, size_t i0,
                     size_t i1);

/* ---- solver_init.c ----------------------------------------------------- */
/* Cells [i0, i1) to the undisturbed state (11) at time t. */
void ew_sv_init_undisturbed(ew_sv_state *s, const ew_sv_params *p,
                            size_t i0, size_t i1, double t);
/* Cells [0, n) to exact mass averages of the classical solution (13) at t0
   (rest state with P = 1 beyond h = t0); returns the number of cells that
   intersect the fan. */
size_t ew_sv_init_classical(ew_sv_state *s, const ew_sv_params *p, size_t n,
                            double t0);

/* ---- solver_source.c --------------------------------------------------- */
/* Exact sink over time tau on cells [0, n): e, P and C updated.  Returns
   the energy removed, sum over cells of (e_before - e_after) dh. */
double ew_sv_sink(ew_sv_state *s, const ew_sv_params *p, double tau);
/* Pf = the exact time average over [t, t + dt] of the sink-only pressure,
   given the Strang mid-step state: Pf = P / (1 - (delta dt/2)^2 rho P). */
void ew_sv_flux_pressure(ew_sv_state *s, const ew_sv_params *p, double dt);

/* ---- reconstruct.c ----------------------------------------------------- */
/* Face states at t + dt/2 from cells [0, n) and the ghost n: the right
   state of face i and the left state of face i+1 from cell i.  Fills rL,
   uL, pL, cL of faces 1..n and rR, uR, pR, cR of faces 0..n-1. */
typedef void (*ew_sv_reconstruct_fn)(ew_sv_state *s, const ew_sv_params *p,
                                     double dt);
ew_sv_reconstruct_fn ew_sv_reconstruct_select(int order,
                                              ew_solver_limiter limiter);

/* ---- riemann.c --------------------------------------------------------- */
/* u*, p*, p* u* of faces [f0, f1).  Returns the number of faces solved by
   the two-rarefaction fallback, or (size_t)-1 if a face state is not
   finite (the index goes to *bad).  Faces with vacuum between the two
   fronts get P* = 0 and are counted in s->vacuum_faces. */
typedef size_t (*ew_sv_riemann_fn)(ew_sv_state *s, const ew_sv_params *p,
                                   size_t f0, size_t f1, size_t *bad);
ew_sv_riemann_fn ew_sv_riemann_select(ew_solver_riemann kind);

/* ---- solver_boundary.c ------------------------------------------------- */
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

/* ---- solver_update.c --------------------------------------------------- */
/* Conservative update of cells [0, n) over dt from the face fluxes into
   Vn, un, en, with rho, P, C of the new state, and the dual-energy switch
   (fix[i]).  Returns nonzero if a cell became non-physical. */
int ew_sv_update(ew_sv_state *s, const ew_sv_params *p, double dt);
/* sum over cells [0, n) of fix_i dh_i, and the number of cells with
   fix_i != 0 (*cells) */
double ew_sv_update_entropy_fix(const ew_sv_state *s, size_t *cells);
/* A posteriori repair of non-physical cells: the faces of each such cell
   are solved again from first-order (donor cell) states and the cells
   next to them updated again, for up to `rounds` rounds.  Returns the
   first cell that is still non-physical or (size_t)-1; *faces counts the
   faces recomputed. */
size_t ew_sv_update_repair(ew_sv_state *s, const ew_sv_params *p,
                           ew_sv_riemann_fn riemann, double dt, double Pinf,
                           int rounds, size_t *faces);
/* Swap the updated state in (V <-> Vn, u <-> un, e <-> en). */
void ew_sv_update_commit(ew_sv_state *s);
/* The largest dt with C_mid dt <= dh on cells [0, n), C_mid the Lagrangian
   sound speed after the first half of the sink (HUGE_VAL if none limits). */
double ew_sv_cfl_dt(const ew_sv_state *s, const ew_sv_params *p);



/* Exact undisturbed pressure (11b) at t, and its time average over [t0, t1]. */
static inline double
ew_sv_Pinf(double delta, double t)
{
    double tau = 1.0 + delta * t;
    return 1.0 / (tau * tau);
}

static inline double
ew_sv_Pinf_mean(double delta, double t0, double t1)
{
    /* (1/dt) integral of tau^-2 dt = 1/(tau0 tau1): no cancellation. */
    return 1.0 / ((1.0 + delta * t0) * (1.0 + delta * t1));
}

#endif /* EW_SOLVER_INTERNAL_H */
