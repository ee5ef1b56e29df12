/*
 * expwave.h -- public interface of the expwave C core.
 *
 * The expansion of a dilute granular gas of inelastic rough spheres into
 * vacuum: Goldshtein, Shapiro & Gutfinger, "Mechanics of collisional motion
 * of granular materials. Part 4. Expansion wave", J. Fluid Mech. (1996).
 * Equation numbers in this header and in the sources refer to that paper;
 * corrections to its transcription are listed in the project's errata.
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
/* See spec/coefficients.md of the project for the derivation.              */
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
   valid; EW_EDOM for bad arguments; EW_EFAILED with NaN if no beta near 1
   is valid. */
ew_status ew_beta_min(double e, double kappa, double relax_min,
                      double *beta_min);

/* ---- analytic solution: see the section below (ew_analytic_*) ---------- */
/* EW-ANALYTIC-BEGIN */
/* EW-ANALYTIC-END */

/* ---- finite-volume solver: see the section below (ew_solver_*) --------- */
/* EW-SOLVER-BEGIN */
/* EW-SOLVER-END */

#ifdef __cplusplus
}
#endif

#endif /* EXPWAVE_H */
