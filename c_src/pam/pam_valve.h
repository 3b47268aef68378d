/* The 3/2 valve and its PWM drive (docs/model.md, section 3): the valve outlet
 * pressure pS, the duty latched at each period start, and the valve's next edge. Every
 * state layout takes pS from here; nothing here knows a layout. */
#ifndef PAM_VALVE_H
#define PAM_VALVE_H

#include "ode_system.h"
#include "pam_params.h"

/* Where the PWM stands. period, duty_latched and the opening at the current time are
 * primary data (an FMU state stores them); the rest follows from them and the time. */
typedef struct {
    double t0;           /* the start of period 0 */
    long long period;    /* the period in progress: it started at t0 + period/n */
    double duty_latched; /* the duty input's value when that period started */
    int open;            /* square PWM: is the valve switched to p_supply? */
    /* the supply passage's opening a(t) = area_at + area_rate*(t - area_t), within
     * [0, 1]: a valve with switching times ramps between its states (t_open, t_close;
     * 0 switches at once, the paper's valve); the exhaust passage opens 1 - a */
    double area_at, area_t, area_rate;
} pam_pwm;

void pam_pwm_start(pam_pwm *w, const pam_params *p, double t0);

/* Enters the interval that starts at t: a period starting now latches the duty in
 * force now. Returns 1 if the valve switched. */
int pam_pwm_enter(pam_pwm *w, const pam_params *p, double t);

/* The first valve edge after t (beyond the drift allowance), or +inf. */
double pam_pwm_next_edge(const pam_pwm *w, const pam_params *p, double t);

/* Whether (period, duty_latched, area_at) can describe the PWM at time t: 0, or -1
 * with a message. Guards restored FMU states. */
int pam_pwm_check(const pam_pwm *w, const pam_params *p, double t, char *msg, size_t msg_len);

/* The supply passage's opening at t (1 for the sine and direct waveforms). */
double pam_pwm_area(const pam_pwm *w, const pam_params *p, double t);

/* Valve outlet pressure pS at t (section 3; the sine is eq. 30); mid-switch the
 * nominal p_A + a*(p_supply - p_A). */
double pam_valve_pressure(const pam_pwm *w, const pam_params *p, double t);

#endif
