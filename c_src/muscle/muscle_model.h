/* A FESTO DMSP-10 fluidic muscle lifting a hanging load (docs/muscle.md): the load's
 * position (the lift x = L_n*kappa, 0 at the muscle's full length) and velocity, driven
 * by the muscle's static force at the bladder pressure, gravity, viscous damping and
 * two end stops, as a system of ODEs for cvode_solver. The bladder's volume change is
 * neglected, as the paper neglects it. Knows nothing of FMI or SUNDIALS. */
#ifndef MUSCLE_MODEL_H
#define MUSCLE_MODEL_H

#include <stddef.h>

#include "muscle_law.h"
#include "ode_system.h"

/* The parameters and the input, each a row of muscle_variables.c's table. */
typedef struct {
    double p; /* input: the bladder pressure, absolute, Pa */
    double p_A, L_n, M, c, g, x_start, kappa_max;
    muscle_law_params law;
    double k_stop, c_stop;
} muscle_params;

/* The combinations of values that single bounds cannot express: 0, or -1 with a message
 * naming the variables. */
int muscle_params_check(const muscle_params *par, char *msg, size_t msg_len);

/* The computed variables, in the order of the value references from MUSCLE_VR_X. */
enum { MUSCLE_OUT_X, MUSCLE_OUT_F, MUSCLE_OUT_V, MUSCLE_OUT_KAPPA, MUSCLE_OUT_F_STOP, MUSCLE_NOUT };

enum { MUSCLE_STATE_X, MUSCLE_STATE_V, MUSCLE_NSTATES };

typedef struct {
    /* the caller's parameter block, read in place: the input p may change between
     * communication points, the rest is fixed */
    const muscle_params *par;
    muscle_law law;
    double t0, x_max;
} muscle_model;

/* Prepares a start at t0 (the parameters must pass every check) and writes the initial
 * state, at rest at x_start, into y0. */
void muscle_model_init(muscle_model *m, const muscle_params *par, double t0, double *y0);

/* ydot = f(y): 0, or 1 if y is not a state of the muscle (the solver retries smaller). */
int muscle_model_rhs(const muscle_model *m, const double *y, double *ydot);
void muscle_model_jacobian(const muscle_model *m, const double *y, ode_jac_add add, void *ctx);

/* Outputs and locals at y, indexed by MUSCLE_OUT_*. */
void muscle_model_outputs(const muscle_model *m, const double *y, double *out);

/* Whether y can be a state of the muscle (restored FMU states): 0, or -1 with a message. */
int muscle_model_check_state(const muscle_model *m, const double *y, char *msg, size_t msg_len);

/* The model as a system for the solver: its ctx is m, which must outlive it. */
ode_system muscle_model_ode(muscle_model *m);

#endif
