/* What the CVODE wrapper (cvode_solver.c) asks of a system of ODEs: its size and band, the
 * right-hand side and its analytic Jacobian, the nominal size of each state, and the
 * piecewise-constant law of the intervals between its discontinuities. The model of
 * pam.fmu is one such system (pam_model.c); so is every other unit's. */
#ifndef ODE_SYSTEM_H
#define ODE_SYSTEM_H

#include <math.h>
#include <stddef.h>

/* Adds value to d ydot_i / d y_j of a Jacobian the caller has zeroed. */
typedef void (*ode_jac_add)(void *ctx, int i, int j, double value);

typedef struct {
    void *ctx;
    int n;         /* states */
    int bandwidth; /* half-bandwidth of a banded Jacobian, 0 for a dense one */
    double t0;
    /* ydot = f(t, y): 0, or 1 if y is not admissible (the solver retries smaller) */
    int (*rhs)(void *ctx, double t, const double *y, double *ydot);
    void (*jacobian)(void *ctx, double t, const double *y, ode_jac_add add, void *jac_ctx);
    /* the magnitude of each state of a trajectory from y0: its absolute tolerance scale */
    void (*nominals)(void *ctx, const double *y0, double *nominal);
    /* enters the interval that starts at t: 1 if the law changed (the solver restarts) */
    int (*enter_interval)(void *ctx, double t);
    /* the first discontinuity after t, or +inf */
    double (*next_event)(void *ctx, double t);
    /* a line for the logEvents category about the law in force, or NULL */
    void (*describe_law)(void *ctx, char *text, size_t len);
} ode_system;

/* Time comparisons allow this much drift: two times closer than this are one event. */
static inline double ode_time_tol(double t) { return 1e-9 * fmax(1.0, fabs(t)); }

#endif
