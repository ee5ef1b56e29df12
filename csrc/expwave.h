/*
 * expwave.h -- public interface of the expwave C core.
 *
 * The expansion of a dilute granular gas of inelastic rough spheres into
 * vacuum: Goldshtein, Shapiro & Gutfinger, "Mechanics of collisional motion
 * of granular materials. Part 4. Expansion wave", J. Fluid Mech. (1996).
 * Equation numbers in this header and in the sources refer to that paper;
 * corrections to its transcription are listed in docs/errata.md.
 *
 * Conventions
 *   - Every public name starts with ew_ (types, functions) or EW_ (macros,
 *     enum constants).  Nothing here allocates global state: every function
 *     is reentrant and may be called from several threads at once.
 *   - Functions that can fail return an ew_status and write their results
 *     through pointers.  Pointwise kernels (double f(double, ...)) return NaN
 *     for arguments outside their domain, as C99 math functions do.
 *   - Variables are the dimensionless ones of (7): density in rho_0, pressure
 *     in P_0, velocity in a_0 (u < 0 is motion toward the vacuum), mass
 *     coordinate h, time t.  x = delta h and tau = 1 + delta t are (20).
 *
 * This library calls GSL.  GSL's default error handler aborts the process;
 * a program that links expwave should call gsl_set_error_handler_off() once
 * at start-up (the Python extension does).  expwave checks every GSL status.
 */
#ifndef EXPWAVE_H
#define EXPWAVE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EW_VERSION "0.1.0"

/* The adiabatic exponent of every function lies in (1, EW_GAMMA_MAX]. */
#define EW_GAMMA_MAX (5.0 / 3.0)

/* ------------------------------------------------------------------------ */
/* Status codes: the one error vocabulary of the library.                    */
/* ------------------------------------------------------------------------ */
typedef enum {
    EW_SUCCESS = 0,   /* all went well                                        */
    EW_EDOM,          /* an argument is outside the domain of the function    */
    EW_EINVAL,        /* an invalid configuration (sizes, options, pointers)  */
    EW_ENOMEM,        /* memory could not be allocated                        */
    EW_EMAXITER,      /* an iteration did not converge in its budget          */
    EW_ETOL,          /* the requested tolerance could not be reached         */
    EW_ENONPHYS,      /* a solver state became non-physical (rho, P <= 0, NaN)*/
    EW_EINTR,         /* the caller's monitor asked the computation to stop   */
    EW_EFAILED        /* a GSL routine failed for another reason              */
} ew_status;

/* A static, human-readable description of a status code. Never NULL. */
const char *ew_strerror(ew_status status);

/* ------------------------------------------------------------------------ */
/* Coefficient functions of the collision model (closure "maxwell-ce").     */
/* The derivation is in docs/closure.md.                                    */
/* ------------------------------------------------------------------------ */

/* Parameter ranges. */
#define EW_KAPPA_SOLID_SPHERE 0.4       /* 4 I / (m sigma^2), uniform sphere */
#define EW_KAPPA_MAX (2.0 / 3.0)        /* thin spherical shell              */

typedef struct {
    /* inputs */
    double e;           /* normal restitution coefficient, (0, 1]            */
    double beta;        /* tangential restitution (roughness), [-1, 1]       */
    double kappa;       /* reduced moment of inertia 4I/(m sigma^2), (0,2/3] */
    /* collision rates per collision: <dE_tr> = 4(-A T_t + B T_r),
       <dE_rot> = 4(B T_t - C T_r)                                           */
    double A, B, C;
    double AmB, CmB;    /* A - B and C - B, formed without cancellation      */
    double S;           /* sqrt((A - C)^2 + 4 B^2): relaxation rate of theta */
    double z;           /* reduced cooling rate Lambda_0 / (1 + theta_0)     */
    /* closure */
    double theta;       /* theta_0 = T_r / T_t, stable energy partition      */
    double alpha_t;     /* P = (1/2) n E alpha_t, (3)                        */
    double C0;          /* sink coefficient of (4)                           */
    double C1;          /* work coefficient of (4)                           */
    double gamma;       /* adiabatic exponent, (6)                           */
    double delta;       /* dissipation parameter, (8d)                       */
    double U_esc;       /* escape velocity 2/(gamma - 1), (13e)              */
    double relax_ratio; /* S / z; +inf where the gas does not cool (z = 0)   */
    int valid;          /* 1 if the one-temperature closure is valid         */
} ew_coefficients;

/* Closure for (e, beta, kappa).  Returns EW_EDOM (and fills the struct with
   NaN) for e outside (0,1], beta outside [-1,1], kappa outside (0,2/3],
   relax_min not finite and >= 0, or any NaN.  A closure outside its
   validity is returned with valid = 0 and EW_SUCCESS.  Smooth spheres
   (beta = -1) are handled exactly (theta_0 = 0, C_1 = 0) and are always
   valid; so is e = 1, beta = 1 (theta_0 = 1, C_0 = C_1 = 0). */
ew_status ew_coefficients_compute(double e, double beta, double kappa,
                                  double relax_min, ew_coefficients *c);

/* Smallest beta such that the closure is valid on all of [beta, 1] (the
   isolated smooth point beta = -1, valid for every e, is not counted
   unless the whole interval is valid).  Found by bracketing from beta = 1
   and Brent's method (GSL) on the validity margin.  -1 when every beta is
   valid; NaN with EW_SUCCESS when no beta near 1 is valid (the answer:
   there is no valid range); EW_EDOM for bad arguments.  A failed root
   search returns its status with NaN: EW_EMAXITER (not converged in
   EW_BETA_MIN_MAXITER iterations), EW_ENOMEM (GSL's solver could not be
   allocated) or EW_EFAILED (GSL's iteration failed). */
#define EW_BETA_MIN_MAXITER 200
ew_status ew_beta_min(double e, double kappa, double relax_min,
                      double *beta_min);

/* The same with an iteration budget maxiter >= 1 (EW_EDOM below 1) for the
   root search. */
ew_status ew_beta_min_iter(double e, double kappa, double relax_min,
                           int maxiter, double *beta_min);

/* The homogeneous cooling state beyond the Maxwellian: the leading Sonine
   (cumulant) approximation of rough spheres, linear in the cumulants a20
   (translational), a02 (rotational) and a11 (their correlation) of the
   distribution (R1) of docs/closure.md, "The rough homogeneous cooling
   state beyond the Maxwellian" (Santos, Kremer & dos Santos 2011; Vega
   Reyes, Santos & Kremer 2014).  Rates in the units of ew_coefficients.z. */
#define EW_ROUGH_HCS_MAXITER 200   /* search steps, and bisections          */
/* The linearisation drops every product a_i a_j: the state is reported as
   valid where no |a| exceeds this. */
#define EW_ROUGH_HCS_CUMULANT_MAX 0.5
typedef struct {
    /* inputs */
    double e, beta, kappa;
    /* the Sonine state */
    double theta;         /* T_rot / T_tr                                    */
    double a20, a02, a11; /* cumulants: <v^4>, <w^4>, <v^2 w^2> over their
                             Maxwellian values, minus 1                      */
    double z;             /* reduced cooling rate -d ln T / (G sqrt(T_tr) dt)*/
    /* the Maxwellian (closure) state, for comparison */
    double theta_maxwell; /* theta_0                                         */
    double z_maxwell;     /* ew_coefficients.z                               */
    double zeta_ratio;    /* delta'/delta: Sonine over Maxwellian cooling at
                             equal total energy; NaN where z_maxwell = 0     */
    int valid;            /* 1 if |a20|, |a02|, |a11| (those defined) are all
                             <= EW_ROUGH_HCS_CUMULANT_MAX                    */
} ew_rough_hcs;

/* The Sonine state at (e, beta, kappa).  EW_EDOM (results NaN) for
   arguments outside the closure's ranges (e in (0, 1], beta in [-1, 1],
   kappa in (0, 2/3]) or NaN; EW_EINVAL for h = NULL.  beta = -1 (smooth)
   gives theta = 0, van Noije & Ernst's a20 and a02 = a11 = NaN (no spin).
   theta is the root nearest theta_0, searched outward in steps of 2^(1/8);
   EW_EMAXITER (no root within EW_ROUGH_HCS_MAXITER steps either side) or
   EW_EFAILED (a singular cumulant system at the root) leave the results
   NaN. */
ew_status ew_rough_hcs_compute(double e, double beta, double kappa,
                               ew_rough_hcs *h);

/* ------------------------------------------------------------------------ */
/* Two temperatures: the exchange system of the same collision rule         */
/* (csrc/closure/rotation.c; docs/closure.md, "Two temperatures").          */
/* ------------------------------------------------------------------------ */

/* Temperatures are energies per unit mass per degree of freedom in units
   of a_0^2 (the velocity unit of (7) squared): the undisturbed gas has
   T_tr = 1/gamma; in the solver's variables T_tr = P/(gamma rho).  At
   density rho the homogeneous gas obeys (docs/closure.md, section 2)

     dT_tr/dt  = G rho sqrt(T_tr) (M_tt T_tr + M_tr T_rot),
     dT_rot/dt = G rho sqrt(T_tr) (M_rt T_tr + M_rr T_rot),
     G = (16/3) sqrt(pi),                                             (X1)

   linear in (T_tr, T_rot) in the collision variable ds = G rho sqrt(T_tr)
   dt.  M has the eigenvector (1, theta_0) with eigenvalue -z (the cooling
   mode; theta_0 and z of the closure) and a second one with eigenvalue
   -(z + R) (the relaxation mode: T_rot/T_tr - theta_0 decays as
   exp(-R s) near theta_0), R = relax S, S the closure's relaxation rate
   of theta.  relax = 1 is the collision rule itself, M = [[-A, B],
   [B, -C]].  relax < 1 scales the relaxation eigenvalue of that symmetric
   M with its eigenvectors kept; relax > 1 adds to M the energy-conserving
   exchange (relax - 1) S/(1 + theta_0) (theta_0 T_tr - T_rot) (-1, 1), so
   that relax -> inf is the locked model (8): an instant, energy-conserving
   partition at theta_0 (docs/closure.md, "Two temperatures").  For every
   relax the off-diagonal of M is >= 0 and no column sum is > 0: no
   temperature becomes negative and no energy is created.  Smooth spheres
   (beta = -1): T_rot is constant (M_tr = M_rt = M_rr = 0, R = -z) and relax
   has no effect.  At theta = theta_0 the gas cools as dT_tr/dt =
   -2 sqrt(gamma) delta rho T_tr^(3/2), Haff's law with the closure's delta
   of (8d): G z = 2 sqrt(gamma) delta (X2). */
#define EW_ROTATION_G (16.0 / 3.0 * 1.77245385090551602729) /* (16/3) sqrt(pi) */
#define EW_ROTATION_RELAX_MAX 1e100        /* relax lies in (0, this]     */

typedef struct {
    /* inputs */
    double e, beta, kappa;
    double relax;       /* factor of the relaxation rate, (0, RELAX_MAX]     */
    /* the closure's rates per collision (ew_coefficients) and delta, gamma  */
    double A, B, C, S, gamma, delta;
    /* the exchange system in s (X1)                                         */
    double theta;       /* theta_0: the cooling mode is (1, theta_0)         */
    double z;           /* cooling rate in s: eigenvalue -z                  */
    double R;           /* relaxation rate in s: eigenvalue -(z + R)         */
    double M_tt, M_tr, M_rt, M_rr;   /* the matrix of (X1)                   */
    /* exp(s M) = exp(-z s) [I - (1 - exp(-R s)) Q], Q the projector on the
       relaxation mode along the cooling mode:
       Q = [[pi_t, -k_tr], [-k_rt, pi_r]], pi_t + pi_r = 1, all four >= 0,
       and the column sums of Q, d_t = pi_t - k_rt, d_r = pi_r - k_tr        */
    double pi_t, pi_r, k_tr, k_rt, d_t, d_r;
    double cooling_delta;      /* G z / (2 sqrt(gamma)): delta by (X2)       */
    int smooth;         /* beta = -1: T_rot decoupled                        */
} ew_rotation;

/* The exchange system at (e, beta, kappa) with the relaxation mode scaled
   by relax.  EW_EDOM (struct NaN) for parameters outside the closure's
   ranges, relax outside (0, EW_ROTATION_RELAX_MAX] or NaN, and where the
   closure's theta_0 is not finite (beta -> -1+ at tiny kappa);
   EW_EINVAL for NULL. */
ew_status ew_rotation_init(double e, double beta, double kappa, double relax,
                           ew_rotation *rot);

/* The rates (X1) at (rho, T_tr, T_rot), all finite and >= 0 (else EW_EDOM,
   rates NaN). */
ew_status ew_rotation_rates(const ew_rotation *rot, double rho, double T_tr,
                            double T_rot, double *dT_tr, double *dT_rot);

/* The exact solution of (X1) after a collision variable s >= 0:
   T(s) = exp(-z s) [I - (1 - exp(-R s)) Q] T(0), every entry formed from
   non-negative terms (the diagonal as (1 - pi) + pi exp(-R s)), so that no
   temperature becomes negative.  *loss (may be NULL) receives
   (T_tr + T_rot)(0) - (T_tr + T_rot)(s) without cancellation at small s.
   EW_EDOM for s, T_tr or T_rot negative or not finite (T unchanged). */
ew_status ew_rotation_evolve(const ew_rotation *rot, double s, double *T_tr,
                             double *T_rot, double *loss);

/* The exchange and the dissipation at fixed density rho over a time step
   dt, for any dt >= 0: the s that dt lasts, from
   G rho dt = int_0^s T_tr(s')^(-1/2) ds' (closed form where T_tr(s) is a
   single exponential: at theta = theta_0, for smooth spheres; otherwise
   a safeguarded Newton iteration on log tau inside a closed-form bracket,
   the integral by Gauss-Legendre on short spans and adaptive QK15 (GSL,
   1e-13) on long ones; docs/closure.md 11.4), then ew_rotation_evolve.
   No allocation; reentrant.  *s_out (may be NULL): that s.
   T_tr = 0 with T_rot > 0 starts the exchange from rest (T_tr grows as
   (B T_rot G rho t / 2)^2).  EW_EDOM for bad arguments (T unchanged);
   EW_EMAXITER, EW_ETOL if the iteration or the quadrature misses its
   tolerance (not seen in the tests; T is then the best estimate). */
ew_status ew_rotation_advance(const ew_rotation *rot, double rho, double dt,
                              double *T_tr, double *T_rot, double *loss,
                              double *s_out);

/* The same step at second order in dt, for the solver's source step:
   the collision variable s of the step from the midpoint rule on the
   clock (X4) (docs/closure.md 11.7), then the exact solution in s, so
   that no temperature becomes negative and theta_0 cools by Haff's law
   exactly.  Where the relaxation is stiff over the step (R s > 1/8 at
   the predicted middle of the step, about R G rho dt sqrt(T_tr) > 1/4),
   where T_tr = 0, for smooth spheres and for bad arguments it is
   ew_rotation_advance (same arguments, same statuses).  Local error of
   T_tr and T_rot: O(dt^3) relative to T_tr + T_rot.  No allocation. */
ew_status ew_rotation_step(const ew_rotation *rot, double rho, double dt,
                           double *T_tr, double *T_rot, double *loss,
                           double *s_out);

/* ------------------------------------------------------------------------ */
/* Transport: Navier-Stokes coefficients of the dilute gas (docs/transport.md) */
/* ------------------------------------------------------------------------ */

/* The Sonine approximation of the Chapman-Enskog solution.  FIRST is the
   standard first Sonine approximation (Brey, Dufty, Kim & Santos 1998;
   Garzo & Dufty 1999, dilute limit), MODIFIED that of Garzo, Santos &
   Montanero (2007), whose weight is the homogeneous cooling state instead
   of the Maxwellian; AUTO is MODIFIED for e <= EW_TRANSPORT_E_MODIFIED and
   FIRST above. */
typedef enum {
    EW_TRANSPORT_AUTO = 0,
    EW_TRANSPORT_FIRST,
    EW_TRANSPORT_MODIFIED,
    EW_TRANSPORT_VARIANT_COUNT
} ew_transport_variant;

/* AUTO uses the modified approximation at and below this e. */
#define EW_TRANSPORT_E_MODIFIED 0.7

/* Rough spheres need eta_t = kappa (1 + beta)/(2 (1 + kappa)) at least
   sqrt(DBL_MIN), so that eta_t^2 is a normal number (theta_0 ~ eta_t^-2). */
#define EW_TRANSPORT_ETA_T_MIN 1.4916681462400413e-154

/* Reduced coefficients of the dilute gas (d = 3), in units of the elastic
   smooth-sphere values at the translational temperature T_tr (T_tr = T for
   smooth spheres): eta_0 = (5/(16 sigma^2)) sqrt(m T_tr/pi),
   kappa_0 = 15 eta_0/(4 m), and nu_0 = n T_tr/eta_0 for rates.  T is the
   hydrodynamic temperature, (T_tr + T_rot)/2 for rough spheres:
     P_ij = n T_tr delta_ij - eta (d_i u_j + d_j u_i - (2/3) delta_ij div u)
            - eta_b delta_ij div u
     q    = -kappa grad T - mu grad n,   zeta = zeta_0 + zeta_u div u
   with eta = eta_star eta_0, eta_b = eta_b_star eta_0,
   kappa = kappa_star kappa_0, mu = mu_star kappa_0 T_tr/n,
   zeta_0 = zeta_star nu_0 (docs/transport.md).                           */
typedef struct {
    /* inputs */
    double e;           /* normal restitution coefficient, (0, 1]            */
    double beta;        /* tangential restitution, [-1, 1]; -1 smooth        */
    double kappa;       /* reduced moment of inertia, (0, 2/3]               */
    ew_transport_variant variant;  /* FIRST or MODIFIED: the one used        */
    /* coefficients */
    double a2;          /* fourth cumulant of the HCS (0: Maxwellian, rough) */
    double zeta_star;   /* zeta_0 / nu_0                                     */
    double eta_star;    /* eta / eta_0                                       */
    double kappa_star;  /* kappa / kappa_0                                   */
    double mu_star;     /* n mu / (T_tr kappa_0)                             */
    double eta_b_star;  /* eta_b / eta_0, bulk viscosity (0 for smooth)      */
    double zeta_u;      /* zeta_u, dimensionless (0 for smooth)              */
    double theta0;      /* T_rot / T_tr of the HCS (0 for smooth)            */
    double kappa_rot;   /* X_rot / (X_tr + X_rot): the rotational energy's
                           part of the kappa heat flux, (R7) (0 for smooth)  */
    double mu_rot;      /* Y_rot / (Y_tr + Y_rot): its part of mu, (R8)      */
} ew_transport;

/* Transport coefficients at (e, beta, kappa) with the given variant.
   beta = -1: smooth spheres (FIRST, MODIFIED or AUTO); -1 < beta <= 1: the
   rough spheres of Kremer, Santos & Garzo (2014), first Sonine with a
   Maxwellian HCS (AUTO or FIRST; MODIFIED is EW_EDOM).  EW_EDOM (results
   NaN) for e outside (0, 1], kappa outside (0, 2/3], beta outside [-1, 1],
   or any NaN, and for rough spheres with eta_t below
   EW_TRANSPORT_ETA_T_MIN (kappa (1 + beta) below about 3e-154).
   EW_EINVAL for a NULL pointer or an unknown variant. */
ew_status ew_transport_compute(double e, double beta, double kappa,
                               int variant, ew_transport *t);
/* The dense gas: the Enskog closure at finite solid fraction, pointwise    */
/* (csrc/closure/dense.c; docs/closure.md, "The dense gas").               */
/* ------------------------------------------------------------------------ */

/* Random close packing, where Torquato's g_0 diverges, and the freezing
   point above which that form leaves Carnahan-Starling. */
#define EW_PHI_RCP 0.64
#define EW_PHI_FREEZING 0.49
/* The solid fraction phi of every dense function lies in
   [0, EW_SOLID_FRACTION_MAX); 0 is the dilute gas. */
#define EW_SOLID_FRACTION_MAX EW_PHI_RCP

/* The contact value of the pair correlation. */
typedef enum {
    EW_G0_CARNAHAN_STARLING = 0,  /* (1 - phi/2)/(1 - phi)^3                 */
    EW_G0_TORQUATO,               /* CS up to EW_PHI_FREEZING, then
                                     g_f (phi_c - phi_f)/(phi_c - phi)      */
    EW_G0_COUNT
} ew_g0_form;

/* The gas: normal restitution e in (0, 1], the dilute closure's adiabatic
   exponent gamma in (1, 5/3] (6), and the form of g_0. */
typedef struct {
    double e;
    double gamma;
    ew_g0_form g0_form;
} ew_dense_gas;

/* The local quantities at (phi, T), T in units of the reference
   temperature T_0; P, c and sink in units of the dilute gas at the same
   density and at T_0 (P = n T_0, a_0 = sqrt(gamma T_0/m), the dilute sink). */
typedef struct {
    double g0;      /* contact value g_0(phi)                              */
    double Z;       /* compressibility factor P/(n T_t) = 1 + 2(1+e) phi g_0 */
    double K;       /* c^2 / (a_0^2 T/T_0), the sound-speed factor          */
    double P;       /* Z T                                                 */
    double c;       /* sqrt(K T)                                           */
    double sink;    /* g_0 T^(3/2): the dissipation over the dilute one     */
} ew_dense_point;

/* 1 if gas has e in (0, 1], gamma in (1, 5/3] and a known g_0 form. */
int ew_dense_gas_ok(const ew_dense_gas *gas);

/* g_0(phi); NaN for phi outside [0, EW_SOLID_FRACTION_MAX) or a bad form. */
double ew_g0(double phi, ew_g0_form form);

/* The equation of state, the sound speed and the sink at (phi, T), T in
   [0, inf).  EW_EDOM (NaN fields) for a bad gas, phi or T; EW_EINVAL for
   p == NULL.  At phi = 0 every factor is exactly 1. */
ew_status ew_dense_eos(const ew_dense_gas *gas, double phi, double T,
                       ew_dense_point *p);

/* T/T_0 along the isentrope through (phi0, T_0) at the density
   r = rho/rho_0 in [0, 1] (delta = 0):
   r^(gamma-1) exp((gamma-1) 2(1+e) (G(r phi0) - G(phi0))), G = int g_0.
   NaN outside the domain. */
double ew_dense_isentrope(const ew_dense_gas *gas, double phi0, double r);

/* The escape speed int_0^rho_0 (c/rho) drho along the isentrope, in units
   of a_0 (the dilute sound speed at T_0): 2/(gamma - 1) at phi0 = 0
   exactly.  GSL QAGS to 1e-13 relative; *abserr is its error estimate.
   EW_SUCCESS, EW_EDOM (bad gas or phi0), EW_EINVAL (NULL output),
   EW_ENOMEM, EW_ETOL (error estimate above EW_QUAD_RTOL relative) or the
   mapped GSL failure; NaN results on failure. */
ew_status ew_dense_escape_speed(const ew_dense_gas *gas, double phi0,
                                double *result, double *abserr);

/* The centred rarefaction of the dense gas at delta = 0, gas initially at
   rest at x > 0 with phi0 and T_0, vacuum at x < 0: at xi = x/t the
   density rho/rho_0, the velocity u (units of a_0, < 0 toward the vacuum)
   and the pressure P (units of the dilute rho_0 T_0: Z(phi0) at rest), from
   u - int_0^rho (c/rho) drho = -U_esc and u + c = xi (Brent's method on the
   quadrature).  xi >= c(phi0): the gas at rest; xi <= -U_esc: vacuum
   (rho = P = 0, u = -U_esc).  Statuses as ew_dense_escape_speed, EW_EDOM
   for NaN xi, EW_EMAXITER for a root search that did not converge. */
ew_status ew_dense_rarefaction(const ew_dense_gas *gas, double phi0,
                               double xi, double *rho, double *u, double *P);

/* The Riemann problem of the dense gas at delta = 0 in the solver's
   Lagrangian units (solver/eos_riemann.c): states (rho in units of rho_0,
   phi = phi0 rho; u; P in units of the dilute P_0) left and right of
   h = 0; rho > 0, P > 0, phi0 rho < EW_SOLID_FRACTION_MAX, phi0 in
   (0, EW_SOLID_FRACTION_MAX), else EW_EDOM.  The star state by the exact
   Hugoniot and isentrope of (D2)-(D5); the waves' ends in xi = h/t
   (wL[0], wR[0] the outer ones; equal for a shock).  EW_EDOM also when a
   vacuum opens between the sides or a shock would compress beyond close
   packing. */
typedef struct {
    double rho, u, P;
} ew_dense_state;
typedef struct {
    ew_dense_gas gas;
    double phi0;
    ew_dense_state left, right;
} ew_dense_tube;
typedef struct {
    double P, u, rhoL, rhoR;
    double wL[2], wR[2];
} ew_dense_tube_star;
ew_status ew_dense_riemann_star(const ew_dense_tube *tube,
                                ew_dense_tube_star *star);
/* The exact solution at xi = h/t, given the star of the same tube. */
ew_status ew_dense_riemann_sample(const ew_dense_tube *tube,
                                  const ew_dense_tube_star *star, double xi,
                                  double *rho, double *u, double *P);
/* A test of the solver's scheme (order 2, MC limiter, acoustic Riemann
   solver) on the tube: `cells` uniform cells of h in [-1, 1] to time t,
   the cell values into rho, u, P (`cells` each).  EW_EDOM for cells odd
   or outside [4, EW_SOLVER_MAX_CELLS], t not positive and finite, or waves
   that would reach 0.9 of the ends by t; EW_ENONPHYS, EW_ENOMEM. */
ew_status ew_dense_tube_run(const ew_dense_tube *tube, size_t cells,
                            double t, double *rho, double *u, double *P);

/* ------------------------------------------------------------------------ */
/* Transport of the dense gas: the Enskog coefficients of Garzo & Dufty     */
/* (1999) (csrc/closure/transport_dense.c; docs/transport.md, "The dense    */
/* gas").                                                                   */
/* ------------------------------------------------------------------------ */

/* The point at which the coefficients are wanted.  solid_fraction = 0 is
   the dilute gas of ew_transport_compute, bit for bit, for any beta and
   variant; solid_fraction in (0, EW_SOLID_FRACTION_MAX) needs smooth
   spheres (beta = -1) and the first Sonine approximation (variant AUTO,
   which resolves to FIRST there, or FIRST). */
typedef struct {
    double e;               /* normal restitution, (0, 1]                   */
    double beta;            /* tangential restitution, [-1, 1]              */
    double kappa;           /* reduced moment of inertia, (0, 2/3]          */
    double solid_fraction;  /* phi, [0, EW_SOLID_FRACTION_MAX)              */
    int g0_form;            /* ew_g0_form of g_0(phi)                       */
    int variant;            /* ew_transport_variant                         */
} ew_transport_point;

/* The coefficients of the Enskog gas at p, in the units of ew_transport
   (the dilute elastic eta_0, kappa_0 and nu_0 = n T/eta_0 at the same n
   and T, so that the density dependence is all in the starred values):
   eta_star, kappa_star, mu_star include the collisional transfer,
   eta_b_star is the bulk viscosity and zeta_u the coefficient of div u in
   the cooling rate (both 0 at phi = 0 for smooth spheres); *g0 (may be
   NULL) receives g_0(phi).  EW_EDOM (NaN results) for a point outside its
   ranges, phi > 0 with beta != -1 or variant MODIFIED; EW_EINVAL for a
   NULL p or t, or an unknown variant or g0_form. */
ew_status ew_transport_dense(const ew_transport_point *p, ew_transport *t,
                             double *g0);

/* ------------------------------------------------------------------------ */
/* The paper's analytic solution (csrc/analytic/).                          */
/* ------------------------------------------------------------------------ */
/*
 * The paper's closed-form results, in the variables (7): t >= 0, h >= 0,
 * gamma in (1, 5/3], delta >= 0 (finite).  Internally x = delta h and
 * tau - 1 = delta t (20) are exact double-double products.  Outside the
 * domain, or for NaN input, the pointwise functions return NaN.  Ahead of
 * the head, h >= H(t) (12), every function returns the undisturbed state
 * (11) exactly: rho = 1, u = 0, P = (1 + delta t)^-2.  At t = +inf the
 * composite functions return their limits (u -> U(x), rho, P -> 0).
 * Relative accuracy: a few ulp against the formula in exact arithmetic,
 * except next to the head, where the error grows like the conditioning
 * 1/(1 - h/H) (the tests measure it in those units).
 */

/* H(t) = ln(1 + delta t)/delta, (12); t at delta = 0. */
double ew_wave_head(double t, double delta);

/* Composite velocity u_s, (42) with c = 1 (41b); u <= 0. */
double ew_velocity(double t, double h, double gamma, double delta);

/* Composite density rho_s, full form (43).  Evaluated as a sum of three
   non-negative terms (1/rho_s >= 1), so that nothing cancels as gamma -> 1. */
double ew_density(double t, double h, double gamma, double delta);

/* Simplified density (45): rho_s = 1/(1 + U'(x)(tau - e^x)).  It drops the
   tail term of (43), so at delta = 0 it is 1, not the classical density. */
double ew_density_simple(double t, double h, double gamma, double delta);

/* Pressure P_s = rho_s^gamma / S^2 with S of (46) and rho_s of (45); the
   power gamma replaces the transcribed 2 of (47) (docs/errata.md, T6). */
double ew_pressure(double t, double h, double gamma, double delta);

/* Terminal velocity U(delta h), (41a) with c = 1; -U_esc at delta h = 0. */
double ew_terminal_velocity(double h, double gamma, double delta);

/* U(x) and its analytic derivative U'(x) (> 0), (41a), (44); x >= 0. */
double ew_U(double x, double gamma);
double ew_dU(double x, double gamma);

/* Classical centred rarefaction (13), zeta = h/t; (1, 0, 1) for h >= t. */
void ew_classical(double t, double h, double gamma,
                  double *rho, double *u, double *P);

/* Head expansion (35)-(36) to first order in eps = 1 - e^x/tau, c = 1,
   with the corrected (36c): P = (1 + rho_H1 eps)^gamma tau^-2 (NaN where
   1 + rho_H1 eps <= 0).  NaN for t = inf. */
void ew_head(double t, double h, double gamma, double delta,
             double *rho, double *u, double *P);

/* Tail expansion (14)-(18) to first order, coefficients as printed, with
   zeta = h/t (docs/errata.md, T2).  NaN for t = inf. */
void ew_tail(double t, double h, double gamma, double delta,
             double *rho, double *u, double *P);

/* Array forms of velocity, density, density_simple and pressure: n points;
   input k of point i at args[k] + i*steps[k] (steps in bytes, as in a NumPy
   ufunc inner loop), k = 0..3 for t, h, gamma, delta, and the output at
   args[4] + i*steps[4].  Vectorised (AVX-512 where the CPU has it). */
void ew_velocity_array(size_t n, char *const *args, const ptrdiff_t *steps);
void ew_density_array(size_t n, char *const *args, const ptrdiff_t *steps);
void ew_density_simple_array(size_t n, char *const *args, const ptrdiff_t *steps);
void ew_pressure_array(size_t n, char *const *args, const ptrdiff_t *steps);

/* Vector width in bits of the array forms on this CPU (512 or 0 = scalar). */
int ew_analytic_simd(void);

/* ---- characteristic curves (Fig. 3), scaled variables (delta = 1) ---- */

/* tau on which the simplified density (45) equals C_rho in (0, 1]: (50),
   tau = (1/C_rho - 1)/U'(x) + e^x.  NaN outside the domain. */
double ew_density_curve(double C_rho, double x, double gamma);

/* The classical lines (48): tau = 1 + x C_rho^(-(gamma+1)/2). */
double ew_density_curve_classical(double C_rho, double x, double gamma);

/* tau on which |u_s| of (42) equals C_u >= 0 (closed-form inversion:
   eta^((gamma-1)/(gamma+1)) = 1 - C_u/|U(x)|); +inf at x = x_max(C_u) and
   NaN for x > x_max, where |U(x)| < C_u (the curve has its asymptote). */
double ew_velocity_curve(double C_u, double x, double gamma);

/* The asymptote x_max of a velocity curve, |U(x_max)| = C_u, for C_u in
   (0, U_esc): Brent's method (GSL) to 4 DBL_EPSILON relative.  EW_EDOM for
   bad arguments; EW_EMAXITER / EW_EFAILED if the root finder fails. */
ew_status ew_x_max(double C_u, double gamma, double *x_max);

/* ---- integral quantities of the composite solution (section 4) ------- */

/* Relative bound on the quadrature error estimate; a result above it is
   returned with EW_ETOL. */
#define EW_QUAD_RTOL 1e-10

typedef struct {
    double E_inf, E_err;   /* (1/2) int_0^inf U(x)^2 dx and its error, (52a) */
    double M_inf, M_err;   /* int_0^inf |U(x)| dx and its error, (52b)       */
    double h_m;            /* M_inf^2 / (2 E_inf), (56)                      */
    double k_E, k_M;       /* E_inf / U_esc^2, M_inf / U_esc, (53)           */
} ew_escape_result;

/* The escape quantities of the composite terminal velocity (41) for
   delta = 1 (divide E_inf, M_inf and h_m by delta otherwise).  They are
   properties of the composite formula, not of the model (8): for an exact
   solution M_inf = 1/(gamma delta).  GSL QAGIU. */
ew_status ew_escape(double gamma, ew_escape_result *r);

/* (1/2) int_0^H(t) u_s(t, h)^2 dh and int_0^H(t) |u_s| dh of the composite
   velocity (42), in the units of (8) (velocities in a_0), with GSL's error
   estimate; closed forms at delta = 0.  GSL QAGS. */
ew_status ew_composite_energy(double t, double gamma, double delta,
                              double *value, double *abserr);
ew_status ew_composite_momentum(double t, double gamma, double delta,
                                double *value, double *abserr);

/* The bound that every exact solution of (8) obeys (same units):
   KE(t) <= (1 - tau^-2) / (2 delta gamma (gamma - 1)); t/(gamma(gamma-1))
   at delta = 0. */
double ew_swept_energy(double t, double gamma, double delta);

/* E_a of (58), (1 - tau^-2)/(2 delta), in units of the initial random
   energy per unit of h; t at delta = 0. */
double ew_approx_energy(double t, double delta);

/* m a_0^2 / (2 E_0) of (59): gamma alpha_t / 4 (5/9 for smooth spheres).
   The paper's E(t) of (59)-(60) is 2 * ew_energy_factor * KE. */
double ew_energy_factor(double gamma, double alpha_t);

/* ------------------------------------------------------------------------ */
/* Lagrangian finite-volume solver of the model equations (8).              */
/* ------------------------------------------------------------------------ */
/*
 * With p = P/gamma, V = 1/rho and e = p V/(gamma - 1) = P/(gamma (gamma-1) rho),
 * (8a-c) are Lagrangian gas dynamics in the mass coordinate h with a sink:
 *     V_t - u_h = 0,   u_t + p_h = 0,   (e + u^2/2)_t + (p u)_h = -S,
 * sound speed a = sqrt(P/rho), Lagrangian sound speed (impedance)
 * C = rho a = sqrt(rho P).  At fixed V the sink integrates in closed form,
 * P(t + dt) = P(t) / (1 + delta C(t) dt)^2.  Boundary conditions (section 2.3):
 * vacuum (P = 0) at h = 0, the undisturbed state (11) ahead of the head (12).
 *
 * Scheme (the files of csrc/solver/ say more): cell-centred Godunov in h; order 1 (donor cell) or 2 (MUSCL-Hancock with a
 * limiter); Lagrangian acoustic Riemann solver with a two-rarefaction
 * fallback for strong rarefactions (never a negative pressure), a two-shock
 * correction for strong compressions and P* = 0 where the sides separate
 * faster than their escape speeds; dual-energy switch in the cold,
 * hypersonic tail (isentropic where e < eta w^2); exact vacuum solution at h = 0;
 * exact undisturbed pressure flux at the right end of the active region;
 * exact sink by Strang splitting.  Only the cells the wave has reached plus
 * `buffer` undisturbed cells are advanced.  Index convention: face i lies
 * between cell i-1 and cell i; face 0 is the vacuum face.  Optionally
 * (ew_solver_config.transport) the flux-limited Navier-Stokes-Fourier
 * terms after the hyperbolic step, implicit (solver/viscous.c).
 */

/* Option enums.  The *_COUNT constants are not options: they bound the
   valid values (the Python layer reads them and the names from the
   binding). */
typedef enum {
    EW_MESH_UNIFORM = 0,   /* equal cell masses                              */
    EW_MESH_GRADED = 1,    /* face h_i = H (i/N)^q, refined toward h = 0      */
    EW_MESH_COUNT
} ew_solver_mesh;

typedef enum {
    EW_LIMITER_MC = 0,     /* monotonised central (van Leer 1977)            */
    EW_LIMITER_MINMOD = 1,
    EW_LIMITER_VANLEER = 2,/* harmonic mean                                  */
    EW_LIMITER_COUNT
} ew_solver_limiter;

typedef enum {
    EW_RIEMANN_ACOUSTIC = 0,       /* acoustic, two-rarefaction when strong  */
    EW_RIEMANN_TWO_RAREFACTION = 1,/* two-rarefaction everywhere             */
    EW_RIEMANN_COUNT
} ew_solver_riemann;

/* The bottom of a finite layer (ew_solver_config.layer > 0) at h = L. */
typedef enum {
    EW_BOTTOM_WALL = 0,    /* reflecting wall: u = 0 (the vessel's bottom)   */
    EW_BOTTOM_VACUUM = 1,  /* vacuum: a free layer (solver/boundary.c)       */
    EW_BOTTOM_PLATE = 2,   /* a vibrating floor, a one-sided contact
                              (ew_solver_config.plate, solver/plate.c)     */
    EW_BOTTOM_COUNT
} ew_solver_bottom;

/* The initial state of a finite layer (ew_solver_config.initial).  The
   hydrostatic states have P = gamma g h (P_h = gamma g: the weight of the
   mass above, whatever the temperature) and the layer's mass L
   (solver/gravity.c); they need gravity > 0 and a wall at h = L. */
typedef enum {
    EW_INITIAL_UNIFORM = 0,     /* rho = 1, u = 0, P = 1 (the paper's)        */
    EW_INITIAL_HYDROSTATIC = 1, /* isothermal, T = P/rho = 1                  */
    EW_INITIAL_ISENTROPIC = 2,  /* P/rho^gamma constant, T = 1 at the floor   */
    EW_INITIAL_COUNT
} ew_solver_initial;

/* The rotational degrees of freedom (ew_solver_config.rotation;
   docs/solver.md, "Relaxing rotation"). */
typedef enum {
    EW_ROTATION_LOCKED = 0,    /* T_rot = theta_0 T_tr everywhere: (8)       */
    EW_ROTATION_RELAXING = 1,  /* T_rot a field of its own, exchanged with
                                  T_tr at the collision rule's rates
                                  (closure/rotation.c, solver/relax.c)      */
    EW_ROTATION_COUNT
} ew_solver_rotation;
/* The transport model of the solver (ew_solver_config.transport.model). */
typedef enum {
    EW_SOLVER_EULER = 0,          /* the inviscid model (8), the default      */
    EW_SOLVER_NAVIER_STOKES = 1,  /* (8) with the dilute Navier-Stokes-Fourier
                                     terms of docs/transport.md, flux-limited
                                     (solver/viscous.c)                      */
    EW_SOLVER_TRANSPORT_COUNT
} ew_solver_transport;

/* The flux limiter of the Navier-Stokes terms: the viscous stress and the
   heat flux are limited to lambda times their free-streaming values
   (solver/viscous.c, (V6)); lambda in [MIN, inf] (inf: no limiter),
   default 1 (the bounds themselves). */
#define EW_SOLVER_TRANSPORT_LIMITER 1.0
#define EW_SOLVER_TRANSPORT_LIMITER_MIN 1e-3

/* The Navier-Stokes block of ew_solver_config: the model, the Sonine
   variant of ew_transport_compute and the limiter.  The collision model
   (e, beta, kappa) is the config's one closure block (restitution,
   roughness, inertia).  Unused with EW_SOLVER_EULER. */
typedef struct {
    ew_solver_transport model;
    int variant;           /* ew_transport_variant, default AUTO             */
    double limiter;        /* lambda of (V6)                                 */
} ew_solver_transport_config;

/* The plate block of ew_solver_config. */
typedef struct {
    double amplitude;      /* A in [0, EW_SOLVER_PLATE_MAX]                  */
    double frequency;      /* cyclic, in (0, EW_SOLVER_PLATE_MAX]            */
} ew_solver_plate_config;

/* Limits and defaults of ew_solver_config (ew_solver_validate,
   ew_solver_config_init). */
#define EW_SOLVER_MAX_CELLS ((size_t)10000000) /* cells in [1, this] (1e7) */
#define EW_SOLVER_MAX_LAYER 1e6                 /* layer in [0, this]      */
#define EW_SOLVER_GRADING_MIN 1.0               /* grading q in [min, max] */
#define EW_SOLVER_GRADING_MAX 8.0
#define EW_SOLVER_BUFFER_MIN 3                  /* buffer in [min, max]    */
#define EW_SOLVER_BUFFER_MAX 4096
#define EW_SOLVER_DEFAULT_GRADING 2.5
/* The default grading of the dense gas (solid_fraction > 0): with 2.5 the
   first cells lie in the cold, dilute tail of its fan, which holds little
   of its mass, and cell 0 overtook the front during the start for
   phi0 >= 0.3 (docs/solver.md, "The dense gas"). */
#define EW_SOLVER_DENSE_GRADING 2.0
#define EW_SOLVER_DEFAULT_DUAL_ENERGY 1e-2
#define EW_SOLVER_DEFAULT_BUFFER 8
/* gravity in [0, this], units of (7): a_0 / (m/(sigma^2 rho_0 a_0)) */
#define EW_SOLVER_GRAVITY_MAX 1e6
/* The vibrating floor (EW_BOTTOM_PLATE): amplitude in [0, this] and
   frequency in (0, this], units of (7); and the fewest steps per drive
   period (the time step is at most period/EW_SOLVER_PLATE_STEPS). */
#define EW_SOLVER_PLATE_MAX 1e6
#define EW_SOLVER_PLATE_STEPS 256
/* A layer in gravity whose largest density exceeds this (units of rho_0)
   has collapsed: the dilute model's inelastic collapse at the floor, where
   the density diverges in a finite time (solver/gravity.c).  The run stops
   there; later output times carry its state (ew_solver_frame.collapse). */
#define EW_SOLVER_COLLAPSE_DENSITY 1e6
/* The dense gas's collapse: a layer in gravity whose largest solid
   fraction phi0 rho reaches this fraction of EW_SOLID_FRACTION_MAX has
   packed at the floor (its equation of state ends at close packing), and
   the run stops as at EW_SOLVER_COLLAPSE_DENSITY (solver/gravity.c). */
#define EW_SOLVER_PACKED_FRACTION 0.999
/* For delta > 0 the mesh is designed (graded) for the disturbed region at
   min(tau_last, EW_SOLVER_GRADED_TAU); beyond it the head meets cells of
   the mass of the last designed cell, added as it advances, so that the
   resolution per unit of ln tau does not depend on the last output time
   (solver/mesh.c). */
#define EW_SOLVER_GRADED_TAU 10.0
/* simulate(rtol=): the relative tolerances accepted, and the default
   budget of its runs, in estimated cell updates (ew_solver_cell_updates),
   beyond which it refuses to go on (about 4 minutes at the 8e6 cell
   updates per second measured on one core). */
#define EW_SOLVER_RTOL_MIN 1e-9
#define EW_SOLVER_RTOL_MAX 0.1
#define EW_SOLVER_RTOL_CELL_UPDATES 2e9
/* Arrays of cap + 4 doubles that a workspace allocates. */
#define EW_SOLVER_WORKSPACE_ARRAYS 33

/* The state at one output time.  Arrays have n entries (the active cells,
   from h = 0; every cell of a finite layer) and are valid only during the
   output callback. */
typedef struct {
    size_t index;          /* output number k                                */
    double t;              /* exactly the requested output time              */
    size_t n;              /* active cells                                   */
    const double *h;       /* cell centres (mass coordinate)                 */
    const double *dh;      /* cell masses                                    */
    const double *rho, *u, *P;
    const double *X;       /* Eulerian position of the cell centres          */
    /* Integrals over the disturbed region 0 < h < head, velocities in a_0. */
    double kinetic;        /* (1/2) sum u^2 dh                               */
    double momentum;       /* -sum u dh (sum |u| dh for a vacuum bottom)    */
    double internal;       /* sum (e - e_inf) dh + head e_inf                */
    double dissipated;     /* energy removed by the sink in 0 < h < head     */
    double swept;          /* integral of e_inf d(head): energy swept in     */
    double residual;       /* swept - (kinetic + internal + dissipated)      */
    double vacuum_fix;     /* energy removed by keeping cell 0 isentropic
                              (solver/boundary.c)                           */
    double entropy_fix;    /* energy removed by the dual-energy switch
                              (solver/update.c); residual - vacuum_fix -
                              entropy_fix is round-off                     */
    double head;           /* numerical head: the characteristic dh/dt = C
                              from h = 0 traced through the computed state  */
    double front;          /* X(0, t), the Eulerian vacuum front             */
    double wall_impulse;   /* integral of p* dt (p = P/gamma) at the right
                              face, p* - sigma_n with Navier-Stokes (the
                              viscous normal stress at the wall, (V11)):
                              the wall at h = L of a finite layer, the
                              undisturbed gas (11) beyond the active region
                              of the half space; -sum u dh equals it
                              (momentum balance, (8a))                     */
    size_t steps;          /* time steps so far                              */
    size_t cell_updates;   /* sum over the steps of the active cells         */
    /* Gravity (solver/gravity.c; 0 without it).  With gravity > 0,
       residual = swept - (kinetic + internal + dissipated) - (potential -
       its value at t = 0); on a wall the whole layer is disturbed from
       t = 0, the integrals cover it and swept is its initial internal
       energy (a free layer keeps the g = 0 head and bookkeeping).         */
    double potential;      /* g sum (x_floor - X) dh: potential energy per
                              area above the floor, x_floor the position of
                              h = L at t = 0                                */
    double top;            /* x_floor - front: the height of the top         */
    double collapse;       /* 0, or the time at which the layer collapsed
                              (EW_SOLVER_COLLAPSE_DENSITY): the state is
                              that of this time                             */
    /* EW_ROTATION_RELAXING (NULL and 0 otherwise): the temperatures
       T_tr = p/rho and T_rot (units a_0^2, T_tr = 1/gamma in the gas at
       rest at t = 0) per cell, and the rotational energy
       sum (e_rot - e_rot,inf) dh + head e_rot,inf of the disturbed
       region; internal is then the translational energy alone, and
       residual = swept - (kinetic + internal + rotational + dissipated). */
    const double *T_tr, *T_rot;
    double rotational;
    /* The vibrating floor (EW_BOTTOM_PLATE; 0 otherwise, lift_off
       HUGE_VAL): residual then also counts injected and the initial
       kinetic energy of the layer, which starts moving with the plate. */
    double injected;       /* energy the plate gave the gas: -integral of
                              p* u* dt at face L (the wall force times the
                              plate's velocity while in contact)           */
    double plate;          /* the plate's displacement A sin(omega t)        */
    double gap;            /* plate position minus that of h = L (>= 0)      */
    int contact;           /* nonzero while face L rides the plate           */
    size_t separations;    /* lift-offs so far                               */
    double lift_off;       /* the time of the first lift-off, or HUGE_VAL    */
} ew_solver_frame;

/* Monitor: called every `monitor_work` cell updates; nonzero stops the run
   with EW_EINTR.  Output: called once per output time; nonzero stops the
   run with EW_EINTR. */
typedef int (*ew_solver_monitor_fn)(double t, size_t steps, void *ctx);
typedef int (*ew_solver_output_fn)(const ew_solver_frame *frame, void *ctx);

/* An imposed top face (ew_solver_config.top): face 0 is then not the
   vacuum of solver/boundary.c but a material surface whose fluxes a
   coupled model supplies, the particle-continuum hybrid of csrc/hybrid/.
   Called once per hydro step [t, t + dt] (after the first sink half step)
   with the right state of face 0 at t + dt/2 and the average of cell 0,
   in the caller's units (those of frames, also with the relaxing
   rotation), it returns in *us the velocity of face 0 over the step, in
   *impulse and *energy the momentum and the total energy per unit area
   that cross face 0 into cell 0 over the step (dt p* and dt p* u* of an
   ordinary face, solver/update.c), and in *energy_rot the rotational part
   of *energy (with the relaxing rotation it goes into cell 0's e_rot, the
   rest into its translational energy; with the locked rotation all of it
   into e); nonzero stops the run with EW_EFAILED (final).  Cell 0 then
   has no isentropic vacuum cell and no vacuum-edge profile, face 0 no
   viscous stress and no heat flux of its own (solver/viscous.c: what
   crosses it is what the callback returns), and the frame's front is the
   position of face 0. */
typedef struct {
    double t, dt;
    double rho, u, P, C;   /* face 0's right state at t + dt/2 (P = gamma p,
                              C = sqrt(rho P))                              */
    double rho0, u0, P0;   /* cell 0's average                              */
    double T_rot0;         /* cell 0's T_rot (relaxing rotation; else 0)    */
    double dh0;            /* cell 0's mass                                 */
    double X;              /* the position of face 0 at t                   */
} ew_solver_top_state;
typedef int (*ew_solver_top_fn)(const ew_solver_top_state *state, double *us,
                                double *impulse, double *energy,
                                double *energy_rot, void *ctx);

typedef struct {
    double gamma;          /* (1, 5/3]                                       */
    double delta;          /* [0, inf)                                       */
    size_t cells;          /* N: cells in 0 < h < H(min(t_last, t_g)), t_g the
                              time of tau = EW_SOLVER_GRADED_TAU (any t_last
                              at delta = 0), [1, EW_SOLVER_MAX_CELLS] */
    int order;             /* 1 or 2                                         */
    ew_solver_mesh mesh;
    double grading;        /* q >= 1 of EW_MESH_GRADED                       */
    double cfl;            /* (0, 1]; 1: steps synchronised with the head   */
    ew_solver_limiter limiter;
    ew_solver_riemann riemann;
    double dual_energy;    /* eta in [0, 1]: a cell whose internal energy
                              after the conservative update is below
                              eta w^2 (w the largest speed of its faces
                              relative to it) takes the isentropic value
                              instead (solver/update.c); 0 disables        */
    double t0;             /* 0: start from the discontinuity at t = 0;
                              > 0: start from the classical solution (13) at
                              t0 (the dense gas: its fan, D8; an
                              approximation of order delta t0 when
                              delta > 0); must not exceed the first output  */
    size_t buffer;         /* undisturbed cells kept ahead of the wave, >= 3 */
    double layer;          /* 0: the half space h > 0; > 0: a finite layer of
                              mass L = layer in 0 < h < L, whose frames
                              cover [0, L] (solver/mesh.c, boundary.c)      */
    ew_solver_bottom bottom; /* what lies at h = L of a finite layer        */
    size_t max_steps;      /* 0: no limit; else EW_EMAXITER beyond it         */
    ew_solver_monitor_fn monitor;  void *monitor_ctx;
    size_t monitor_work;   /* cell updates between monitor calls (> 0)       */
    ew_solver_output_fn output;    void *output_ctx;
    double gravity;        /* g in [0, EW_SOLVER_GRAVITY_MAX], units of (7),
                              from the vacuum into the gas (toward h = L):
                              u_t + p_h = g.  > 0 only for a finite layer;
                              with a wall the scheme is well balanced
                              (solver/gravity.c)                           */
    ew_solver_initial initial; /* EW_INITIAL_UNIFORM (default); the
                              hydrostatic ones need gravity > 0 and a wall  */
    /* The dense (Enskog) gas (solver/eos.c; docs/solver.md, "The dense
       gas"): the initial solid fraction phi0 in [0, EW_SOLID_FRACTION_MAX),
       0 the dilute gas of (8) (the default; the rest of this block is then
       unused).  With phi0 > 0 the pressure is the Enskog P = rho T Z(phi)
       of closure/dense.c (D2), phi = phi0 rho, in units of the dilute P_0
       (so P = Z(phi0) initially), the sink g_0(phi) times that of (8c)
       (D6), and the vacuum front moves at U_esc(phi0) (D7); a start at
       t0 > 0 takes the cell averages of the dense gas's own centred
       rarefaction (D8) over 0 < h < c(phi0) t0 (solver/init.c); a finite
       layer's wall and vacuum bottom take the dense gas's (solver/eos.c),
       and in gravity (solver/gravity.c) its hydrostatic start is the
       isothermal one. */
    double solid_fraction;
    /* The collision model, one block for every model that needs it: the
       dense gas's Z (restitution), the relaxing rotation and the
       Navier-Stokes coefficients (all three).  Default smooth elastic
       spheres (1, -1, EW_KAPPA_SOLID_SPHERE). */
    double restitution;    /* e in (0, 1]                                    */
    double roughness;      /* beta in [-1, 1]; -1 smooth spheres             */
    double inertia;        /* kappa in (0, 2/3]                              */
    ew_g0_form g0_form;
    /* Rotation (solver/relax.c; docs/solver.md, "Relaxing rotation"):
       EW_ROTATION_LOCKED (the default) is (8).  EW_ROTATION_RELAXING
       carries the rotational energy as a field of its own; the closure is
       that of (restitution, roughness, inertia) = (e, beta, kappa), whose
       gamma and delta must be the config's (relative 1e-12), and
       rotation_relax (default 1) scales its relaxation mode
       (ew_rotation_init).  Not with solid_fraction > 0.  For smooth
       spheres (beta = -1) the rotation is decoupled and the run is the
       locked one, bit for bit. */
    ew_solver_rotation rotation;
    double rotation_relax; /* (0, EW_ROTATION_RELAX_MAX]                     */
    /* Navier-Stokes transport (solver/viscous.c; docs/solver.md, section
       12): default EW_SOLVER_EULER, the model (8) bit for bit.  With
       EW_SOLVER_NAVIER_STOKES the dilute gas only (solid_fraction 0), no
       gravity, a uniform start, the half space or a layer on a wall; the
       coefficients at (restitution, roughness, inertia) must exist
       (ew_transport_compute); smooth spheres need gamma = 5/3, rough ones
       the closure's gamma (relative 1e-12).  Combines with either
       rotation. */
    ew_solver_transport_config transport;
    /* The vibrating floor (bottom = EW_BOTTOM_PLATE; solver/plate.c,
       docs/solver.md, "The vibrating floor"): the plate at
       x_floor + A sin(omega t), omega = 2 pi frequency (the particles'
       convention, dsmc/plate.c), x_floor the position of h = L at t = 0;
       needs gravity > 0, a layer, the dilute gas, the locked rotation and
       the Euler model.  Both 0 (the defaults) for every other bottom. */
    ew_solver_plate_config plate;
    /* The imposed top face (ew_solver_top_fn above): NULL, the default, is
       the vacuum.  Only the dilute half space (layer 0, no gravity, t0 0);
       either rotation, either transport. */
    ew_solver_top_fn top;  void *top_ctx;
} ew_solver_config;

/* Where and why a run failed (EW_ENONPHYS) and what it cost. */
typedef struct {
    size_t steps, cell_updates, cells_max;
    double seconds;        /* wall time of the run                           */
    double dt_min, dt_max; /* extreme time steps                             */
    size_t fallbacks;      /* Riemann problems solved by the fallback        */
    size_t repairs;        /* faces recomputed at first order because a cell
                              would otherwise have become non-physical     */
    size_t vacuum_faces;   /* Riemann problems whose sides separate faster
                              than their escape speeds: P* = 0 (solver/riemann.c) */
    size_t entropy_cells;  /* cell updates that took the isentropic internal
                              energy (dual_energy)                         */
    /* failure (EW_ENONPHYS): the cell, its centre h, the time and state     */
    const char *fail_what;
    size_t fail_cell;
    double fail_h, fail_t, fail_rho, fail_u, fail_P;
} ew_solver_info;

/* Defaults: order 2, graded mesh (q = EW_SOLVER_DEFAULT_GRADING), MC
   limiter, acoustic solver, dual_energy EW_SOLVER_DEFAULT_DUAL_ENERGY,
   cfl 1 (head-synchronised steps), t0 = 0, buffer EW_SOLVER_DEFAULT_BUFFER,
   cells 0 (must be set), monitor_work 65536. */
void ew_solver_config_init(ew_solver_config *c, double gamma, double delta);

/* EW_SUCCESS or EW_EINVAL/EW_EDOM for a bad configuration or output times
   (t finite, >= 0, strictly increasing, t[nt-1] > 0, nt >= 1). */
ew_status ew_solver_validate(const ew_solver_config *c, const double *t,
                             size_t nt);

/* As ew_solver_validate; in *field (if not NULL) the name of what failed:
   a member of ew_solver_config ("gamma", "delta", "cells", "order",
   "mesh", "limiter", "riemann", "grading", "cfl", "dual_energy", "buffer",
   "monitor_work", "layer", "bottom", "t0", "gravity", "initial",
   "rotation", "rotation_relax", "transport", "transport_limiter",
   "plate", "top") or "t"
   for the output times
   ("t0" also when the classical fan of the start does not fit in
   EW_SOLVER_MAX_CELLS cells; "t" when t[nt-1] is so small that the first
   face of the mesh underflows; "layer" when a finite layer would need more
   than EW_SOLVER_MAX_CELLS cells); NULL on success. */
ew_status ew_solver_check(const ew_solver_config *c, const double *t,
                          size_t nt, const char **field);

/* The inverse of H(t) (12): the time at which the head reaches the mass h,
   (e^(delta h) - 1)/delta, h at delta = 0, accurate to a few ulp for
   every delta (a series where delta h < 2^-30, so that a subnormal delta
   loses no digit).  NaN unless h >= 0 and 0 <= delta < inf. */
double ew_solver_head_time(double h, double delta);

/* The mesh that ew_solver_alloc builds for c and the last output time
   (solver/mesh.c): faces h_i = H (i/N)^q, i <= N, then cells of the mass
   of the last one. */
typedef struct {
    double delta;          /* of the config                                 */
    double head_speed;     /* the head H = head_speed ln(1 + head_rate t)/
                              head_rate: c(phi0) of the dense gas (D5), 1  */
    double head_rate;      /* delta g_0(phi0) of the dense gas, delta       */
    size_t cells;          /* N, the cells of the designed region           */
    double grading;        /* q (1 for EW_MESH_UNIFORM)                     */
    double H_design;       /* span of the designed region: H(t_last), for
                              delta > 0 at most ln(EW_SOLVER_GRADED_TAU)/delta,
                              for a finite layer at most L                 */
    double first;          /* mass of the first cell, H (1/N)^q             */
    double last;           /* mass of the last designed cell, repeated
                              beyond H_design                               */
    double head_end;       /* where the head stops: L, or HUGE_VAL          */
    size_t layer_cells;    /* every cell of a finite layer; 0: half space   */
    size_t buffer;         /* of the config                                 */
    double cfl;            /* of the config                                 */
} ew_solver_geometry;

/* The geometry of a run of c to t_last.  EW_SUCCESS, or the status of
   ew_solver_check (with t = {t_last}; *field as there, may be NULL). */
ew_status ew_solver_geometry_init(const ew_solver_config *c, double t_last,
                                  ew_solver_geometry *g, const char **field);

/* The (fractional) index of the mesh face that the exact head (12) has
   reached at time t (for the dense gas the head of its sound speed and
   cooling rate, solver/eos.c): the disturbed cells, and the steps of a run
   at cfl = 1.  0 for t <= 0, NaN for NaN. */
double ew_solver_head_cells(const ew_solver_geometry *g, double t);

/* The estimated cost, in cell updates, of a run to t (from t0 = 0):
   ((n + buffer)^2 + 4 NL ln(t/t_b)) / cfl, n = ew_solver_head_cells(g, t),
   the second term only for a finite layer of NL cells after the head has
   reached its bottom at t_b.  At cfl = 1 a run takes about 1.6 n steps
   (the head crosses one cell per step, the numerical disturbance a little
   faster) over on average about half the cells, and then about 2.3-3.7
   steps per unit of ln t with every cell of a layer active.  Measured:
   0.8 to 3.3 times the true count (gamma = 1.4 and 5/3, delta = 0 and 1,
   half space and finite layers of mass 0.5 to 50, tau up to 1e95, cfl 0.5
   and 1; below 1 only for layers at delta = 0).  NaN for NaN. */
double ew_solver_cell_updates(const ew_solver_geometry *g, double t);

/* Bytes the workspace for c allocates at first (EW_SOLVER_WORKSPACE_ARRAYS
   arrays, and those c's rotation and transport add: four for the relaxing
   rotation, two for the locked Navier-Stokes step off the plate; it may grow
   by doubling if the disturbance spreads further than expected), and in
   *cells (if not NULL) the cells it has room for. */
double ew_solver_workspace_bytes(const ew_solver_config *c, size_t *cells);

typedef struct ew_solver_workspace ew_solver_workspace;

/* Allocate a workspace for config c and output times t[0..nt-1] (copied)
   and set the initial state at t = c->t0.  The mesh is designed for
   t[nt-1] (H = H(t[nt-1]) of (12)).  *status: EW_SUCCESS, EW_EINVAL/EW_EDOM
   (bad input) or EW_ENOMEM. */
ew_solver_workspace *ew_solver_alloc(const ew_solver_config *c,
                                     const double *t, size_t nt,
                                     ew_status *status);
void ew_solver_free(ew_solver_workspace *w);

/* Advance the workspace from its current time to t1 (finite, >= the
   current time; the last step lands exactly on t1).  It may be called any
   number of times; t1 may exceed the last output time (the mesh beyond
   H(t[nt-1]) repeats its last cell).  EW_SUCCESS, EW_EDOM (t1 before the
   current time or not finite), EW_ENONPHYS (ew_solver_get_info says where),
   EW_EMAXITER, EW_ENOMEM, EW_EINTR (the monitor asked to stop; the state is
   that after a whole step and the workspace can be advanced again).  Any
   other failure is final: later calls return it again. */
ew_status ew_solver_advance(ew_solver_workspace *w, double t1);

/* The current time of the workspace (NaN for NULL). */
double ew_solver_time(const ew_solver_workspace *w);

/* The state at the current time as a frame (index: frames taken from this
   workspace so far).  The arrays point into the workspace and are valid
   until the next advance or free.  EW_EINVAL for NULL. */
ew_status ew_solver_get_frame(ew_solver_workspace *w, ew_solver_frame *f);

/* Cost of the work so far, and the failure if any. */
void ew_solver_get_info(const ew_solver_workspace *w, ew_solver_info *info);

/* Advance through every output time not yet passed, calling the output
   callback at each (frame index k of t[k]), then fill info.  EW_SUCCESS,
   EW_ENONPHYS (info says where), EW_EINTR, EW_EMAXITER, EW_ENOMEM.  A second
   call delivers nothing more and returns EW_SUCCESS. */
ew_status ew_solver_run(ew_solver_workspace *w, ew_solver_info *info);

/* A test geometry of the transport terms (solver/viscous.c;
   docs/solver.md, section 12): a box of n >= 4 cells of mass dh each
   between two reflecting walls, no sink (delta is taken as 0), advanced
   from the cell states rho, u, P (n each; rho, P > 0) to t with the scheme
   of c (order, limiter, riemann, cfl, dual_energy, transport) and steps
   of cfl times the acoustic limit: the hyperbolic step of the solver with
   mirror ghost cells and its transport step between adiabatic no-slip
   walls, split symmetrically (a transport step over half the first step
   first, over half the last one at the end; docs/solver.md 12.7) (delta, mesh, cells, layer, bottom, t0, gravity and initial of c
   are not used; solid_fraction > 0 is the dense gas, P its pressure (D2),
   EW_EDOM for a cell at or beyond close packing).  The states at t replace
   the input,
   *steps (if not NULL) the
   steps taken.  EW_SUCCESS, EW_EINVAL/EW_EDOM (bad input or
   configuration), EW_ENOMEM, EW_ENONPHYS or EW_EMAXITER (more than
   c->max_steps steps, if set); on failure the input arrays are left as
   they were. */
ew_status ew_solver_box(const ew_solver_config *c, size_t n, double dh,
                        double t, double *rho, double *u, double *P,
                        size_t *steps);

/* alloc + run + free. */
ew_status ew_solver_solve(const ew_solver_config *c, const double *t,
                          size_t nt, ew_solver_info *info);

#ifdef __cplusplus
}
#endif

/* The particle simulation (DSMC) has its own public header, part of this API. */
#include "dsmc/ew_dsmc.h"
#include "md/ew_md.h"

#endif /* EXPWAVE_H */
