/* The model of the Pipeline-PAM system (docs/model.md): the parameters, the state layout
 * they call for, the valve and the start-up rule, assembled into the right-hand side,
 * its Jacobian, the outputs and the next discontinuity. Knows nothing of FMI or
 * SUNDIALS. */
#ifndef PAM_MODEL_H
#define PAM_MODEL_H

#include "pam_geometry.h"
#include "pam_layout.h"
#include "pam_params.h"
#include "pam_valve.h"

typedef struct {
    /* the caller's parameter block, read in place: the inputs p_supply and duty may
     * change between communication points, the rest is fixed */
    const pam_params *par;
    const pam_layout *layout;
    pam_geometry geo;
    int nstates;
    double t0, t_front_L, t_front_L0; /* eqs. 4 and 23: when the fronts arrive */
    pam_pwm pwm;
    /* the law of the interval in progress: decided when it starts, never from t inside
     * the right-hand side, so that an evaluation at an interval's end uses its law */
    int p22_frozen, p2_frozen;
} pam_model;

/* Prepares a start at t0 from the parameters (which must pass every check) and writes
 * the initial state into y0 (at least pam_model_nstates values). */
void pam_model_init(pam_model *m, const pam_params *par, double t0, double *y0);

int pam_model_nstates(const pam_params *par);

/* pam_model_init with the initial state in a new array of m->nstates values, which the
 * caller frees; NULL if memory runs out. */
double *pam_model_start(pam_model *m, const pam_params *par, double t0);

/* The start of an integration interval at t: latches the duty if t starts a PWM
 * period, and decides the law. Returns 1 if the law changed. */
int pam_model_enter_interval(pam_model *m, double t);

/* Whether a new value of an input (duty if is_duty, else p_supply) changes the law of
 * the interval in progress. A duty change never does: a square period keeps the duty
 * it latched, and the other waveforms ignore it. */
int pam_model_input_acts_now(const pam_model *m, int is_duty);

/* The first discontinuity after t (beyond the drift allowance), or +inf. */
double pam_model_next_event(const pam_model *m, double t);

/* ydot = f(t, y): 0, or 1 if y is not physical. */
int pam_model_rhs(const pam_model *m, double t, const double *y, double *ydot);
void pam_model_jacobian(const pam_model *m, double t, const double *y, ode_jac_add add, void *ctx);
void pam_model_nominals(const pam_model *m, const double *y0, double *nominal);

/* The model as a system for the solver: its ctx is m, which must outlive it. */
ode_system pam_model_ode(pam_model *m);

/* Outputs and locals at (t, y), indexed by PAM_OUT_*. At a discontinuity they follow
 * the law that starts there. */
void pam_model_outputs(const pam_model *m, double t, const double *y, double *out);
void pam_model_profile(const pam_model *m, const double *y, double *pipeline, double *bladder);

#endif
