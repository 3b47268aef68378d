/* The paper's position control as a sampled-data law (docs/muscle.md, section 6): at
 * each PWM period start t_k = t0 + k/n, the duty of period k from the position error
 * e = x_target - x, a proportional and an integral part clipped to [0, 1], and zero
 * inside the tolerance band |e| <= band; held until the next period starts. The grid is
 * pam.fmu's duty latch (pam_valve.c), so that the duty sampled at t_k is the one the
 * valve latches there. Knows nothing of FMI. */
#ifndef CONTROLLER_LAW_H
#define CONTROLLER_LAW_H

#include <stddef.h>

/* The parameters and the input, each a row of controller_variables.c's table. */
typedef struct {
    double x; /* input: the measured lift, m */
    double x_target, K_p, K_i, band, n;
} controller_params;

/* The law's primary data: the FMU state stores all of it with the time. */
typedef struct {
    double t0;       /* the start of period 0 */
    long long last;  /* the index of the last sample taken, -1 before the first */
    double duty;     /* the duty that sample set */
    double error;    /* the error it sampled, m */
    double integral; /* of the sampled error, each held for its period, up to the end of
                      * the last sample's period, m.s */
} controller_state;

/* Time comparisons allow this much drift: the glue's and ode_time_tol's allowance. */
double controller_time_tol(double t);

void controller_start(controller_state *s, double t0);

/* The time of sample k: computed from the index, as pam.fmu's period starts are. */
double controller_sample_time(const controller_state *s, const controller_params *p, long long k);

/* The index of the first sample not yet due at t: a sample at t (within the drift
 * allowance) is taken by the step that starts at t, with the input as set there. */
long long controller_pending(const controller_state *s, const controller_params *p, double t);

/* Takes the next sample, s->last + 1, with the input p->x. */
void controller_sample(controller_state *s, const controller_params *p);

/* The law in force at t, where the instance stands: if t is the time of the pending
 * sample, that sample taken with the input as it is now, else the last one. */
controller_state controller_in_force(const controller_state *s, const controller_params *p,
                                     double t);

/* Whether s can be the law's state at t (restored FMU states): 0, or -1 with a message. */
int controller_check(const controller_state *s, const controller_params *p, double t, char *msg,
                     size_t msg_len);

/* A sample index read back from a double (FMU states carry doubles): 0 if it is whole
 * and in the range doubles hold exactly, else -1. */
int controller_index_of(double value, long long *index);

#endif
