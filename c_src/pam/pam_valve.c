/* The valve and its PWM drive of pam_valve.h: the latched duty, the edges and the
 * ramps of a switching valve, the outlet pressure, and the check of a restored PWM
 * state. */
#include "pam_valve.h"

#include <math.h>
#include <stdio.h>

static const double PI = 3.14159265358979323846;
static const double PERIOD_LIMIT =
    4e18; /* below LLONG_MAX, and a long long is 64 bits even on win64 */

/* Start of PWM period j, from the integer index so that edges do not drift. */
static double period_start(const pam_pwm *w, const pam_params *p, long long j)
{
    return w->t0 + (double)j / p->n;
}

static double falling_edge(const pam_pwm *w, const pam_params *p)
{
    return w->t0 + ((double)w->period + w->duty_latched) / p->n;
}

void pam_pwm_start(pam_pwm *w, const pam_params *p, double t0)
{
    w->t0 = t0;
    w->period = 0;
    w->duty_latched = p->duty;
    w->open = -1;     /* neither open nor closed: the first interval reports a switch */
    w->area_at = 0.0; /* closed before the start: supply is delivered from t0 on */
    w->area_t = t0;
    w->area_rate = 0.0;
}

/* When the ramp in progress reaches its end, or +inf. */
static double ramp_end(const pam_pwm *w)
{
    if (w->area_rate > 0.0) return w->area_t + (1.0 - w->area_at) / w->area_rate;
    if (w->area_rate < 0.0) return w->area_t + w->area_at / -w->area_rate;
    return INFINITY;
}

double pam_pwm_area(const pam_pwm *w, const pam_params *p, double t)
{
    if (p->waveform != PAM_WAVE_SQUARE) return 1.0;
    /* at the ramp's end (within the drift allowance) the passage is fully there */
    if (w->area_rate != 0.0 && t >= ramp_end(w) - ode_time_tol(t)) return w->area_rate > 0.0;
    const double a = w->area_at + w->area_rate * (t - w->area_t);
    return fmin(1.0, fmax(0.0, a));
}

/* The ramp that starts at t towards the valve's state: at once without a switching
 * time, else at 1/t_open or 1/t_close until the passage is fully open or closed. */
static void start_ramp(pam_pwm *w, const pam_params *p, double t)
{
    const double a = pam_pwm_area(w, p, t), time = w->open ? p->t_open : p->t_close;
    const double target = w->open ? 1.0 : 0.0;
    w->area_t = t;
    if (a == target || time <= 0.0) {
        w->area_at = target;
        w->area_rate = 0.0;
    } else {
        w->area_at = a;
        w->area_rate = (w->open ? 1.0 : -1.0) / time;
    }
}

int pam_pwm_enter(pam_pwm *w, const pam_params *p, double t)
{
    const int before = w->open;
    const double rate_before = w->area_rate;
    if (p->waveform == PAM_WAVE_SQUARE) {
        const double tol = ode_time_tol(t);
        /* clamped: a long long holds the index of any period a simulation can reach, and a
         * conversion out of range would be undefined */
        long long j = (long long)fmax(-PERIOD_LIMIT, fmin(PERIOD_LIMIT, floor((t - w->t0) * p->n)));
        if (period_start(w, p, j + 1) - t <= tol) ++j;
        if (fabs(t - period_start(w, p, j)) <= tol) w->duty_latched = p->duty;
        w->period = j;
        w->open = w->duty_latched > 0.0 && t < falling_edge(w, p) - tol;
        start_ramp(w, p, t);
    } else {
        w->open = 1;
    }
    return before != w->open || rate_before != w->area_rate;
}

static double earliest_after(double t, double tol, double best, double candidate)
{
    return (candidate > t + tol && candidate < best) ? candidate : best;
}

double pam_pwm_next_edge(const pam_pwm *w, const pam_params *p, double t)
{
    double next = INFINITY;
    if (p->waveform != PAM_WAVE_SQUARE) return next;
    const double tol = ode_time_tol(t);
    next = earliest_after(t, tol, next, period_start(w, p, w->period + 1));
    if (w->duty_latched > 0.0 && w->duty_latched < 1.0)
        next = earliest_after(t, tol, next, falling_edge(w, p));
    return earliest_after(t, tol, next, ramp_end(w)); /* a kink in the supply flow */
}

int pam_pwm_check(const pam_pwm *w, const pam_params *p, double t, char *msg, size_t msg_len)
{
    if (!(w->area_at >= 0.0 && w->area_at <= 1.0)) {
        snprintf(msg, msg_len, "the valve opening %.17g is not in [0, 1]", w->area_at);
        return -1;
    }
    if (p->t_open <= 0.0 && p->t_close <= 0.0 && w->area_at != 0.0 && w->area_at != 1.0) {
        snprintf(msg, msg_len, "the valve opening %.17g is partial, but the valve switches at once",
                 w->area_at);
        return -1;
    }
    if (!(w->duty_latched >= 0.0 && w->duty_latched <= 1.0)) {
        snprintf(msg, msg_len, "the latched duty %.17g is not in [0, 1]", w->duty_latched);
        return -1;
    }
    if (p->waveform != PAM_WAVE_SQUARE) {
        if (w->period == 0) return 0;
        snprintf(msg, msg_len,
                 "PWM period %lld is stored, but only the square waveform counts periods",
                 w->period);
        return -1;
    }
    if (!(fabs((t - w->t0) * p->n) < PERIOD_LIMIT)) {
        snprintf(msg, msg_len, "t = %.17g is too far from the start %.17g to count PWM periods", t,
                 w->t0);
        return -1;
    }
    /* the period in progress at t, or the one that ends there (entered at the next
     * interval), and nothing else */
    const double tol = ode_time_tol(t);
    if (!(period_start(w, p, w->period) <= t + tol &&
          t <= period_start(w, p, w->period + 1) + tol)) {
        snprintf(msg, msg_len, "PWM period %lld does not contain t = %.17g", w->period, t);
        return -1;
    }
    return 0;
}

double pam_valve_pressure(const pam_pwm *w, const pam_params *p, double t)
{
    switch (p->waveform) {
    case PAM_WAVE_SQUARE: {
        const double a = pam_pwm_area(w, p, t);
        return a >= 1.0 ? p->p_supply : a <= 0.0 ? p->p_A : p->p_A + a * (p->p_supply - p->p_A);
    }
    case PAM_WAVE_SINE: /* eq. 30 */
        return (p->p_supply - p->p_A) / 2.0 *
                   (sin(2.0 * PI * p->n * (t - w->t0) - PI / 2.0) + 1.0) +
               p->p_A;
    default: return p->p_supply;
    }
}
