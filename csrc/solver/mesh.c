/*
 * mesh.c -- the mass grid of the solver and its fixed geometry.
 *
 * The mesh is designed for the disturbed region [0, H] with N cells:
 *   uniform:  h_i = H i/N
 *   graded:   h_i = H (i/N)^q
 * with H = H(t_last) of (12), but for delta > 0 at most H at
 * tau = EW_SOLVER_GRADED_TAU (10), ln(10)/delta.  Beyond H the mass of the
 * last cell repeats: the active region grows into these cells as the head
 * advances.  So for delta > 0 the resolution is a property of the flow,
 * about N/(q ln 10) cells per unit of x = delta h = ln tau where the head
 * has passed after tau = 10 (35 for N = 200), whatever the last output
 * time: a later end time adds cells instead of coarsening the whole run
 * (it did: KE at tau = 1e3 in a run to 1e40 at N = 200 was 0.235848
 * against 0.236124 converged).  It also keeps every cell lighter than
 * 2/delta, which the time average of the sink pressure (solver/source.c)
 * needs: at N = 200 a mesh designed for t = 1e300 had cells of mass 2.4
 * near h = 80 and broke there at t = 1.9e33.  At delta = 0 the flow is
 * self-similar and the mesh spans H(t_last).  Being Lagrangian, the grid
 * never moves in h.
 *
 * Why a power law and not a geometric progression: near the vacuum the
 * solution behaves like a power of h, rho ~ h^(2/(gamma+1)) and
 * u + U_esc ~ h^k with k = (gamma-1)/(gamma+1) (13), so u_h is infinite.
 * On a uniform mesh a piecewise-linear representation of h^k has L1 error
 * O(dh^(1+k)) (order 1.25 for gamma = 5/3, 1.14 for 4/3).  With h = H s^q
 * the same function is (s^q)^k; its second derivative in s is integrable
 * against the cell masses as soon as q (1 + k) > 2, which restores O(N^-2).
 * q = 2 satisfies this for every gamma in (1, 5/3], since
 * 2/(1 + k) = (gamma + 1)/gamma < 2.  A geometric progression of fixed
 * ratio range is locally uniform near h = 0, so it only lowers the constant
 * of the O(dh^(1+k)) error, not its order.  The cost of q = 2 is that the
 * cells at the head are twice as large as uniform ones.
 */
#include <math.h>
#include <string.h>

#include "solver/solver_internal.h"

/* Face i of the half-space mesh. */
static double
half_space_face_impl(const ew_sv_params *p, size_t i)
{
    const double N = (double)p->N;
    const double H = p->H_design;

    if (i <= p->N) {
        double s = (double)i / N;
        if (i == p->N)
            return H;
        if (p->mesh == EW_MESH_GRADED)
            return p->grading == 2.0 ? H * s * s : H * pow(s, p->grading);
        return H * s;
    }
    /* Beyond the designed region: repeat the last cell. */
    {
        double last = H - half_space_face_impl(p, p->N - 1);
        return H + (double)(i - p->N) * last;
    }
}

/* A finite layer of mass L.  Its faces below h = L are those of the half
   space (so that until the head reaches the bottom the two runs share
   their mesh, and their solutions agree to rounding), face NL is L
   exactly, and the faces beyond L mirror those below it: the ghost cell
   of a wall is the mirror image of the last cell, in geometry as in
   state (solver/boundary.c). */
double
ew_sv_mesh_face(const ew_sv_params *p, size_t i)
{
    const size_t NL = p->NL;

    if (NL == 0 || i < NL)
        return half_space_face_impl(p, i);
    if (i == NL)
        return p->L;
    if (i <= 2 * NL)
        return 2.0 * p->L - half_space_face_impl(p, 2 * NL - i);
    return 2.0 * p->L
           + (double)(i - 2 * NL) * (p->L - half_space_face_impl(p, NL - 1));
}

/* The cells of a finite layer (workspace.c): the designed mesh covers
   [0, min(H_design, L)]; beyond it whole cells of the last designed mass,
   the last one stretched or shrunk by at most half a cell to end at L. */
size_t
ew_sv_mesh_layer_cells(ew_sv_params *p)
{
    double last, m;

    if (!(p->L > 0.0))
        return 0;
    if (p->L <= p->H_design) {
        p->H_design = p->L;
        return p->N;
    }
    last = p->H_design - half_space_face_impl(p, p->N - 1);
    m = floor((p->L - p->H_design) / last + 0.5);
    if (m < 1.0) {
        p->H_design = p->L;           /* less than half a cell beyond */
        return p->N;
    }
    if (!(m <= (double)EW_SOLVER_MAX_CELLS))   /* ew_solver_check refuses */
        return EW_SOLVER_MAX_CELLS + 1;
    return p->N + (size_t)m;
}

/* ------------------------------------------------------------------------ */
/* The geometry of a run, for the callers that plan one (expwave.h).       */
/* ------------------------------------------------------------------------ */

double
ew_solver_head_time(double h, double delta)
{
    if (!(h >= 0.0) || !(delta >= 0.0 && delta < HUGE_VAL))
        return NAN;
    return ew_sv_head_time(delta, h);
}

ew_status
ew_solver_geometry_init(const ew_solver_config *c, double t_last,
                        ew_solver_geometry *g, const char **field)
{
    ew_sv_params p;
    ew_solver_config h;
    double ts;
    ew_status st = ew_solver_check(c, &t_last, 1, field);

    if (g == NULL)
        return (st == EW_SUCCESS) ? EW_EINVAL : st;
    memset(g, 0, sizeof *g);
    if (st != EW_SUCCESS)
        return st;
    ew_sv_relax_config(c, &h, &ts);        /* the hydro's units (relax.c) */
    ew_sv_params_init(&p, &h, ts == 1.0 ? t_last : ts * t_last);
    g->delta = h.delta;
    g->head_speed = p.c0;              /* the dense head (solver/eos.c) */
    g->head_rate = p.dd;
    g->cells = c->cells;
    g->grading = (c->mesh == EW_MESH_GRADED) ? c->grading : 1.0;
    g->H_design = p.H_design;
    g->first = ew_sv_mesh_face(&p, 1);
    g->last = p.H_design - ew_sv_mesh_face(&p, p.N - 1);
    g->head_end = (p.NL != 0) ? p.L : HUGE_VAL;
    g->layer_cells = p.NL;
    g->buffer = c->buffer;
    g->cfl = c->cfl;
    return EW_SUCCESS;
}

double
ew_solver_head_cells(const ew_solver_geometry *g, double t)
{
    double H;

    if (g == NULL || isnan(t))
        return NAN;
    if (!(t > 0.0))
        return 0.0;
    H = g->head_speed * ew_head_of(t, g->head_rate);
    if (H > g->head_end)
        H = g->head_end;
    if (H <= g->H_design)
        return (double)g->cells * pow(H / g->H_design, 1.0 / g->grading);
    return (double)g->cells + (H - g->H_design) / g->last;
}

double
ew_solver_cell_updates(const ew_solver_geometry *g, double t)
{
    const double n = ew_solver_head_cells(g, t);
    double w, cost;

    if (isnan(n))
        return NAN;
    w = n + (double)g->buffer;
    cost = w * w;
    /* a finite layer after the head has reached its bottom at tb: all its
       cells, about 4 steps per unit of ln t (measured 2.3-3.7) */
    if (g->layer_cells != 0) {
        const double tb = ew_sv_head_time(g->head_rate,
                                          g->head_end / g->head_speed);
        if (t > tb)
            cost += 4.0 * (double)g->layer_cells * log(t / tb);
    }
    return cost / g->cfl;
}

void
ew_sv_mesh_fill(ew_sv_state *s, const ew_sv_params *p, size_t i0, size_t i1)
{
    size_t i;

    /* Step 1. Faces and centres (and those of the two ghosts). */
    for (i = i0; i <= i1 + 3; i++)
        s->hf[i] = ew_sv_mesh_face(p, i);
    for (i = i0; i < i1 + 2; i++) {
        s->dh[i] = s->hf[i + 1] - s->hf[i];
        s->idh[i] = 1.0 / s->dh[i];
        s->h[i] = 0.5 * (s->hf[i] + s->hf[i + 1]);
    }

    /* Step 2. Slope geometry.  dL, dR are the one-sided differences over
       the centre distances; the centred derivative
       wL dL + wR dR, wL = DR/(DL + DR), wR = DL/(DL + DR), is exact for
       quadratics on a non-uniform grid; bL, bR bound the slope so that the
       face values stay between the neighbouring cell values (the
       non-uniform form of the factor 2 of the MC limiter).  Cell 0 has no
       left neighbour; its slope is zero (reconstruct.c). */
    for (i = i0; i < i1 + 2; i++) {
        double DL = (i > 0) ? s->h[i] - s->h[i - 1] : s->h[i];
        double DR = s->hf[i + 2] - s->hf[i + 1];
        DR = 0.5 * (s->dh[i] + DR);              /* h_{i+1} - h_i */
        s->gL[i] = 1.0 / DL;
        s->gR[i] = 1.0 / DR;
        s->wL[i] = DR / (DL + DR);
        s->wR[i] = DL / (DL + DR);
        s->bL[i] = (i > 0) ? 1.0 + s->dh[i - 1] / s->dh[i] : 0.0;
        s->bR[i] = 1.0 + (s->hf[i + 2] - s->hf[i + 1]) / s->dh[i];
    }
}
