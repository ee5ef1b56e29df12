/*
 * fuzz_solver.c -- the finite-volume solver from fuzzed configurations.
 *
 * The input sets every field of ew_solver_config (enum values and limits
 * included, one time in eight as raw bits or out-of-range integers; the
 * layer, its bottom, gravity and the initial state one time in four; the
 * dense gas's solid fraction, restitution and g_0 form one time in four
 * (and the dense gas in gravity, on a wall or a plate, one time in four);
 * the relaxing rotation with its closure one time in four; the
 * Navier-Stokes transport block one time in four, with a run of
 * ew_solver_box, combined with gravity and the plate where those blocks
 * are read too), the
 * output times, and what is done with the workspace (run, advance beyond
 * the design time, a monitor that interrupts).  The work is bounded
 * (at most 48 cells, max_steps at most 4000), so that an input runs in
 * milliseconds.
 *
 * Properties: ew_solver_validate, ew_solver_check and ew_solver_alloc
 * agree, and the geometry of a valid run is consistent (check_geometry_impl); a workspace
 * exists exactly when alloc succeeds; a successful run delivers every
 * output time in order, each frame with rho > 0, P > 0, finite u and
 * increasing h; a failed run is one of the documented statuses; a later
 * call after a final failure repeats it.  A layer in gravity on a wall
 * or the plate (locked rotation; Euler or Navier-Stokes) keeps the
 * momentum balance d/dt sum u dh = g L - F_wall, and at delta = 0 its
 * energy budget, to rounding up to its collapse.
 */
#include "expwave.h"
#include "tests/fuzz/fuzz.h"

typedef struct {
    const double *t;
    size_t nt, frames, bad;
    double last_t;
    unsigned stop_after;       /* monitor calls before it interrupts; 0: never */
    unsigned monitor_calls;
    int plate;                 /* bottom = EW_BOTTOM_PLATE                   */
    int floor;                 /* a layer in gravity on a wall or the plate,
                                  locked rotation                           */
    double gL, u0L;            /* g L and the start's sum u dh (A omega L)   */
} run_ctx;

static int
on_frame(const ew_solver_frame *f, void *vctx)
{
    run_ctx *c = vctx;
    size_t i;
    if (f->index != c->frames || f->t != c->t[c->frames] || f->n == 0)
        c->bad++;
    for (i = 0; i < f->n; i++) {
        if (!(f->rho[i] > 0.0 && f->P[i] > 0.0 && isfinite(f->rho[i])
              && isfinite(f->P[i]) && isfinite(f->u[i])))
            c->bad++;
        if (i > 0 && !(f->h[i] > f->h[i - 1]))
            c->bad++;
        if (f->T_rot != NULL
            && !(f->T_tr[i] > 0.0 && f->T_rot[i] >= 0.0 && isfinite(f->T_tr[i])
                 && isfinite(f->T_rot[i])))
            c->bad++;
    }
    if (!(f->kinetic >= 0.0 && isfinite(f->kinetic)))
        c->bad++;
    /* a vibrating floor: the face of h = L never passes the plate, the
       plate's work is finite, and at delta = 0 (no sink) the energy
       budget closes to rounding of the energies involved */
    if (!(f->gap >= 0.0 && isfinite(f->injected)))
        c->bad++;
    if ((c->plate || c->floor) && f->dissipated == 0.0
        && !(fabs(f->residual - f->vacuum_fix - f->entropy_fix)
             <= 1e-9 * (fabs(f->injected) + f->kinetic + f->internal
                        + fabs(f->potential) + 1.0)))
        c->bad++;
    /* a layer on a floor, Euler or Navier-Stokes: d/dt sum u dh = g L -
       F_wall (the wall force with its viscous stress), up to a collapse */
    if (c->floor && f->collapse == 0.0
        && !(fabs(-f->momentum - c->u0L - (c->gL * f->t - f->wall_impulse))
             <= 1e-9 * (c->gL * f->t + fabs(f->wall_impulse) + fabs(c->u0L) + 1.0)))
        c->bad++;
    c->frames++;
    c->last_t = f->t;
    return 0;
}

static int
on_monitor(double t, size_t steps, void *vctx)
{
    run_ctx *c = vctx;
    (void)t;
    (void)steps;
    c->monitor_calls++;
    return c->stop_after != 0 && c->monitor_calls >= c->stop_after;
}

/* ew_solver_check agrees with ew_solver_validate and names a field
   exactly when it fails; the geometry exists exactly when the run to
   t[nt-1] does; the head cells grow with t from 0; the cost is at least
   (n + buffer)^2; head_time inverts H. */
static void
check_geometry_impl(const ew_solver_config *c, const double *t, size_t nt,
                    ew_status vst)
{
    const char *field = NULL;
    ew_solver_geometry g;
    ew_status st = ew_solver_check(c, t, nt, &field);
    double n0, n1, tl = t[nt - 1];

    FZ_ASSERT(st == vst && (field == NULL) == (st == EW_SUCCESS),
              "check %d (%s), validate %d", (int)st, field ? field : "NULL", (int)vst);
    if (st != EW_SUCCESS)
        return;
    st = ew_solver_geometry_init(c, tl, &g, &field);
    FZ_ASSERT(st == EW_SUCCESS && field == NULL, "geometry %d of a valid run", (int)st);
    n0 = ew_solver_head_cells(&g, 0.5 * tl);
    n1 = ew_solver_head_cells(&g, tl);
    FZ_ASSERT(ew_solver_head_cells(&g, 0.0) == 0.0 && n0 >= 0.0 && n0 <= n1
              && isfinite(n1), "head cells %a, %a", n0, n1);
    FZ_ASSERT(g.first > 0.0 && g.last > 0.0 && g.H_design > 0.0,
              "cell masses %a %a", g.first, g.last);
    {
        double w = n1 + (double)g.buffer, cost = ew_solver_cell_updates(&g, tl);
        /* at least (n + buffer)^2; infinite for a subnormal cfl */
        FZ_ASSERT(cost >= w * w, "cost %a for %a cells", cost, n1);
    }
    if (c->delta * tl < 1e300) {
        double back = ew_solver_head_time(ew_wave_head(tl, c->delta), c->delta);
        FZ_ASSERT(fabs(back - tl) <= 1e-12 * tl, "head_time(H(%a)) = %a", tl, back);
    }
}

/* ew_solver_box (the test geometry of the transport terms) on a few
   cells of a perturbed uniform gas: its status agrees with the check of
   the configuration, and a successful run leaves a physical state with
   the total energy it started with (smooth spheres, or no transport). */
static void
box_impl(const ew_solver_config *c0, fz_input *in)
{
    ew_solver_config c = *c0;
    const size_t n = 4 + fz_u8(in) % 12;
    const double dh = fz_param(in, 0.5, 5.0), t = fz_param(in, 0.0, 10.0);
    double rho[16], u[16], P[16], E0 = 0.0, E1 = 0.0;
    ew_status st;
    size_t i;

    for (i = 0; i < n; i++) {
        rho[i] = fz_in(in, 0.5, 1.5);
        u[i] = fz_in(in, -0.2, 0.2);
        P[i] = fz_in(in, 0.5, 1.5);
        if (isfinite(rho[i]) && isfinite(P[i]) && isfinite(u[i]) && rho[i] > 0.0)
            E0 += (P[i] / (rho[i] * c.gamma * (c.gamma - 1.0)) + 0.5 * u[i] * u[i]) * dh;
    }
    c.max_steps = 2000;
    st = ew_solver_box(&c, n, dh, t, rho, u, P, NULL);
    FZ_ASSERT(st == EW_SUCCESS || st == EW_EDOM || st == EW_EINVAL
              || st == EW_ENONPHYS || st == EW_EMAXITER || st == EW_ENOMEM,
              "box: status %d", (int)st);
    if (st != EW_SUCCESS)
        return;
    for (i = 0; i < n; i++) {
        FZ_ASSERT(rho[i] > 0.0 && P[i] > 0.0 && isfinite(u[i]) && isfinite(P[i]),
                  "box cell %zu: rho=%a P=%a u=%a", i, rho[i], P[i], u[i]);
        E1 += (P[i] / (rho[i] * c.gamma * (c.gamma - 1.0)) + 0.5 * u[i] * u[i]) * dh;
    }
    /* rough spheres locked: the transport puts r times the physical heat
       into e ((V9) of viscous.c), the hyperbolic step conserves e itself,
       so neither energy is conserved by the box alone */
    if (c.transport.model == EW_SOLVER_EULER || c.roughness == -1.0)
        FZ_ASSERT(fabs(E1 - E0) <= 1e-9 * E0, "box energy %a -> %a", E0, E1);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    ew_solver_config c;
    double t[4];
    size_t nt, k;
    unsigned raw, mode;
    run_ctx rc;
    ew_status vst, ast, st;
    ew_solver_workspace *w;
    ew_solver_info info;

    fz_setup();

    ew_solver_config_init(&c, fz_param(&in, 1.0, 5.0 / 3.0), fz_param(&in, 0.0, 4.0));
    raw = fz_u8(&in);
    /* the out-of-range integers are out of range only: a valid huge
       cells or buffer would allocate gigabytes or run for seconds */
    c.cells = (raw % 8 == 0) ? ((fz_u8(&in) & 1) ? 0
                                : EW_SOLVER_MAX_CELLS + 1 + (size_t)fz_bits(&in, 4))
                             : 1 + fz_u8(&in) % 48;
    c.order = (raw % 8 == 1) ? (int)fz_bits(&in, 4) : 1 + (int)(fz_u8(&in) % 2);
    c.mesh = (ew_solver_mesh)((raw % 8 == 2) ? (int)fz_bits(&in, 4)
                                             : (int)(fz_u8(&in) % EW_MESH_COUNT));
    c.limiter = (ew_solver_limiter)((raw % 8 == 3) ? (int)fz_bits(&in, 4)
                                    : (int)(fz_u8(&in) % EW_LIMITER_COUNT));
    c.riemann = (ew_solver_riemann)((raw % 8 == 4) ? (int)fz_bits(&in, 4)
                                    : (int)(fz_u8(&in) % EW_RIEMANN_COUNT));
    c.buffer = (raw % 8 == 5) ? ((fz_u8(&in) & 1) ? fz_u8(&in) % EW_SOLVER_BUFFER_MIN
                                 : EW_SOLVER_BUFFER_MAX + 1 + (size_t)fz_bits(&in, 8))
                              : EW_SOLVER_BUFFER_MIN + fz_u8(&in) % 10;
    c.grading = fz_param(&in, EW_SOLVER_GRADING_MIN, EW_SOLVER_GRADING_MAX);
    c.cfl = fz_param(&in, 0.05, 1.0);
    c.dual_energy = fz_param(&in, 0.0, 1.0);
    c.max_steps = 1 + fz_u16(&in) % 4000;
    c.monitor_work = 1 + fz_u16(&in);
    nt = 1 + fz_u8(&in) % 4;
    for (k = 0; k < nt; k++)
        t[k] = ((k ? t[k - 1] : 0.0) + fz_param(&in, 0.0, 30.0));
    c.t0 = (fz_u8(&in) % 4 == 0) ? fz_param(&in, 0.0, t[0]) : 0.0;
    mode = fz_u8(&in);

    memset(&rc, 0, sizeof rc);
    rc.t = t;
    rc.nt = nt;
    rc.stop_after = (mode & 4) ? 1 + fz_u8(&in) % 4 : 0;
    /* a layer in gravity (one input in four; read last, so that the
       inputs of before keep their meaning): L, the bottom, g (one in
       eight raw), the initial state (one value beyond the enum) */
#ifdef FZ_VERBOSE
    fprintf(stderr, "layer block at %zu of %zu\n", size - in.n, size);
#endif
    if (fz_u8(&in) % 4 == 1) {
        c.layer = fz_param(&in, 0.0, 20.0);
        /* (wall or vacuum: the plate has its own block below) */
        c.bottom = (ew_solver_bottom)(fz_u8(&in) % EW_BOTTOM_PLATE);
        c.gravity = (fz_u8(&in) % 8 == 0) ? fz_raw(&in) : fz_param(&in, 0.0, 3.0);
        c.initial = (ew_solver_initial)(fz_u8(&in) % (EW_INITIAL_COUNT + 1));
    }
    /* the dense gas, one input in four (read last: the older corpus keeps
       its meaning, phi0 = 0); fz_param gives raw bits one time in eight */
    if (fz_u8(&in) % 4 == 1) {
        c.solid_fraction = fz_param(&in, 0.0, 0.6);
        c.restitution = fz_param(&in, 0.0, 1.0);
        c.g0_form = (ew_g0_form)(fz_u8(&in) % (EW_G0_COUNT + 1));
    }
    /* the relaxing rotation, one input in four (read after the dense gas):
       e, beta, kappa and the relax factor (fz_param: raw bits one time in
       eight), gamma and delta those of the closure but one time in eight,
       the enum one value beyond its range */
    if (fz_u8(&in) % 4 == 1) {
        ew_coefficients cf;
        c.rotation = (ew_solver_rotation)(fz_u8(&in) % (EW_ROTATION_COUNT + 1));
        c.restitution = fz_param(&in, 0.0, 1.0);
        c.roughness = fz_param(&in, -1.0, 1.0);
        c.inertia = fz_param(&in, 0.0, EW_KAPPA_MAX);
        c.rotation_relax = (fz_u8(&in) % 2) ? 1.0 : fz_param(&in, 0.0, 1e3);
        if (fz_u8(&in) % 8 != 0
            && ew_coefficients_compute(c.restitution, c.roughness, c.inertia, 0.0,
                                       &cf) == EW_SUCCESS) {
            c.gamma = cf.gamma;
            c.delta = cf.delta;
        }
    }
    /* Navier-Stokes transport, one input in four (read last): the model
       (one value beyond the enum), e, beta (smooth one time in two), the
       variant (one beyond), the limiter (raw bits one time in eight), and
       one time in two gamma as the collision model needs it (5/3 smooth,
       the closure's rough).  After a relaxing block e and beta are read
       but its closure is kept: the two models combined. */
    if (fz_u8(&in) % 4 == 1) {
        const int relaxing = c.rotation != EW_ROTATION_LOCKED;
        double e, beta;
        ew_coefficients cf;
        c.transport.model = (ew_solver_transport)(fz_u8(&in)
                                                  % (EW_SOLVER_TRANSPORT_COUNT + 1));
        e = fz_param(&in, 0.0, 1.0);
        beta = (fz_u8(&in) & 1) ? -1.0 : fz_param(&in, -1.0, 1.0);
        if (!relaxing) {
            c.restitution = e;
            c.roughness = beta;
        }
        c.transport.variant = (int)(fz_u8(&in) % (EW_TRANSPORT_VARIANT_COUNT + 1));
        c.transport.limiter = fz_param(&in, 0.0, 10.0);
        if ((fz_u8(&in) & 1) && c.roughness == -1.0)
            c.gamma = 5.0 / 3.0;
        else if (c.roughness != -1.0
                 && ew_coefficients_compute(c.restitution, c.roughness,
                                            c.inertia, 0.0, &cf) == EW_SUCCESS) {
            c.gamma = cf.gamma;
            c.delta = cf.delta;
        }
        box_impl(&c, &in);
    }
    /* the vibrating floor, one input in four (read last): the plate's
       amplitude and frequency (fz_param: raw bits one time in eight), the
       bottom left as chosen one time in eight (a plate on another bottom
       is refused), and a layer in gravity where there was none */
    if (fz_u8(&in) % 4 == 1) {
        c.plate.amplitude = fz_param(&in, 0.0, 2.0);
        c.plate.frequency = fz_param(&in, 0.0, 4.0);
        if (fz_u8(&in) % 8 != 0)
            c.bottom = EW_BOTTOM_PLATE;
        if (c.layer == 0.0 && (fz_u8(&in) & 1)) {
            c.layer = fz_param(&in, 0.0, 20.0);
            c.gravity = fz_param(&in, 0.0, 3.0);
        }
        rc.plate = c.bottom == EW_BOTTOM_PLATE;
    }
    /* the dense gas in gravity and on the plate, one input in four (read
       last): a solid fraction where there was none, a layer in gravity
       where there was none, then a wall (with the initial state, one value
       beyond the enum) or a plate, or the bottom left as it was */
    if (fz_u8(&in) % 4 == 1) {
        unsigned k;
        if (c.solid_fraction == 0.0) {
            c.solid_fraction = fz_param(&in, 0.0, 0.6);
            c.restitution = fz_param(&in, 0.0, 1.0);
            c.g0_form = (ew_g0_form)(fz_u8(&in) % (EW_G0_COUNT + 1));
        }
        if (c.layer == 0.0) {
            c.layer = fz_param(&in, 0.0, 20.0);
            c.gravity = fz_param(&in, 0.0, 3.0);
        }
        k = fz_u8(&in) % 3;
        if (k == 0) {
            c.bottom = EW_BOTTOM_WALL;
            c.initial = (ew_solver_initial)(fz_u8(&in) % (EW_INITIAL_COUNT + 1));
        } else if (k == 1) {
            c.bottom = EW_BOTTOM_PLATE;
            c.plate.amplitude = fz_param(&in, 0.0, 2.0);
            c.plate.frequency = fz_param(&in, 0.0, 4.0);
        }
        rc.plate = c.bottom == EW_BOTTOM_PLATE;
    }
    rc.floor = c.gravity > 0.0 && c.layer > 0.0 && c.rotation == EW_ROTATION_LOCKED
               && (c.bottom == EW_BOTTOM_WALL || c.bottom == EW_BOTTOM_PLATE);
    rc.gL = c.gravity * c.layer;
    rc.u0L = (c.bottom == EW_BOTTOM_PLATE)
             ? c.plate.amplitude * 2.0 * 3.14159265358979323846 * c.plate.frequency
               * c.layer
             : 0.0;
    c.output = on_frame;
    c.output_ctx = &rc;
    c.monitor = on_monitor;
    c.monitor_ctx = &rc;

#ifdef FZ_VERBOSE
    fprintf(stderr, "gamma %a delta %a cells %zu order %d mesh %d limiter %d "
            "riemann %d buffer %zu grading %a cfl %a dual %a max_steps %zu "
            "monitor_work %zu t0 %a mode %u stop %u phi0 %a e %a g0 %d transport %d t",
            c.gamma,
            c.delta, c.cells, c.order, (int)c.mesh, (int)c.limiter, (int)c.riemann,
            c.buffer, c.grading, c.cfl, c.dual_energy, c.max_steps, c.monitor_work,
            c.t0, mode, rc.stop_after, c.solid_fraction, c.restitution,
            (int)c.g0_form, (int)c.transport.model);
    for (k = 0; k < nt; k++)
        fprintf(stderr, " %a", t[k]);
    fputc('\n', stderr);
#endif
    vst = ew_solver_validate(&c, t, nt);
#ifdef FZ_VERBOSE
    fprintf(stderr, "bottom %d plate %a %a layer %a gravity %a validate %d\n",
            (int)c.bottom, c.plate.amplitude, c.plate.frequency, c.layer,
            c.gravity, (int)vst);
#endif
    check_geometry_impl(&c, t, nt, vst);
    if (vst == EW_SUCCESS && c.t0 > 0.0) {
        /* a valid start whose classical fan spreads over many cells of the
           mesh beyond H(t_last) (last cell >= H/N) is valid but not quick */
        const double H = ew_wave_head(t[nt - 1], c.delta);
        if (c.t0 > H && (c.t0 - H) / H * (double)c.cells > 4096.0)
            return 0;
    }
    w = ew_solver_alloc(&c, t, nt, &ast);
    FZ_ASSERT((w != NULL) == (ast == EW_SUCCESS), "alloc: %d with %p", (int)ast,
              (void *)w);
    FZ_ASSERT(vst == EW_SUCCESS ? (ast == EW_SUCCESS || ast == EW_ENOMEM)
                                : ast == vst,
              "validate %d, alloc %d", (int)vst, (int)ast);
    if (w == NULL)
        return 0;
    if (c.t0 > 0.0) {
        /* the start from the fan at t0 (dilute (13), dense (D8), init.c):
           a physical state below close packing in every cell */
        ew_solver_frame f0;
        FZ_ASSERT(ew_solver_get_frame(w, &f0) == EW_SUCCESS && f0.t == c.t0,
                  "frame at t0");
        for (k = 0; k < f0.n; k++)
            FZ_ASSERT(f0.rho[k] > 0.0 && f0.P[k] > 0.0 && isfinite(f0.u[k])
                      && c.solid_fraction * f0.rho[k] < EW_SOLID_FRACTION_MAX,
                      "cell %zu at t0: rho=%a P=%a u=%a", k, f0.rho[k],
                      f0.P[k], f0.u[k]);
    }

    if (mode & 1) {
        /* run through the outputs, then beyond the design time */
        st = ew_solver_run(w, &info);
        if (st == EW_SUCCESS)
            FZ_ASSERT(rc.frames == nt && rc.bad == 0, "run: %zu of %zu frames, "
                      "%zu bad values", rc.frames, nt, rc.bad);
        FZ_ASSERT(st == EW_SUCCESS || st == EW_ENONPHYS || st == EW_EINTR
                  || st == EW_EMAXITER || st == EW_ENOMEM, "run: status %d", (int)st);
        if (st == EW_SUCCESS && (mode & 2)) {
            ew_solver_frame f;
            st = ew_solver_advance(w, 3.0 * t[nt - 1]);
            if (st == EW_SUCCESS) {
                FZ_ASSERT(ew_solver_get_frame(w, &f) == EW_SUCCESS
                          && f.t == 3.0 * t[nt - 1], "frame after advance");
                for (k = 0; k < f.n; k++)
                    FZ_ASSERT(f.rho[k] > 0.0 && f.P[k] > 0.0 && isfinite(f.u[k]),
                              "cell %zu after advance: rho=%a P=%a u=%a", k,
                              f.rho[k], f.P[k], f.u[k]);
            }
        }
    } else {
        /* advance in uneven pieces; a final failure must repeat */
        double t1 = c.t0;
        for (k = 0; k < 3; k++) {
            t1 += fz_in(&in, 0.0, t[nt - 1]);
            st = ew_solver_advance(w, t1);
            if (st == EW_SUCCESS) {
                FZ_ASSERT(ew_solver_time(w) == t1, "time %a after advance to %a",
                          ew_solver_time(w), t1);
                continue;
            }
            if (st != EW_EINTR) {
                FZ_ASSERT(ew_solver_advance(w, t1 + 1.0) == st,
                          "failure %d did not repeat", (int)st);
                break;
            }
            rc.stop_after = 0;         /* interrupted: may go on */
        }
        ew_solver_get_info(w, &info);
    }
    ew_solver_free(w);
    return 0;
}
