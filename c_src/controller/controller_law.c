/* The sampled position law of controller_law.h: its sampling grid, one sample, the duty
 * in force between samples, and the checks of a restored law state. */
#include "controller_law.h"

#include <math.h>
#include <stdio.h>

/* below LLONG_MAX, and a long long is 64 bits even on win64 */
static const double INDEX_LIMIT = 4e18;
/* a sample index travels in an FMU state as a double: exact below 2^53 */
static const double EXACT_INDEX = 9007199254740992.0;

/* The allowance of ode_time_tol (ode_system.h, which the controller, no system of
 * ODEs, does not include), so that pam.fmu and controller.fmu take the same instants
 * for period starts. */
double controller_time_tol(double t) { return 1e-9 * fmax(1.0, fabs(t)); }

void controller_start(controller_state *s, double t0)
{
    s->t0 = t0;
    s->last = -1;
    s->duty = 0.0;
    s->error = 0.0;
    s->integral = 0.0;
}

double controller_sample_time(const controller_state *s, const controller_params *p, long long k)
{
    return s->t0 + (double)k / p->n;
}

long long controller_pending(const controller_state *s, const controller_params *p, double t)
{
    /* pam_pwm_enter's reading of the period grid, step for step */
    const double tol = controller_time_tol(t);
    long long j = (long long)fmax(-INDEX_LIMIT, fmin(INDEX_LIMIT, floor((t - s->t0) * p->n)));
    if (controller_sample_time(s, p, j + 1) - t <= tol) ++j;
    return fabs(t - controller_sample_time(s, p, j)) <= tol ? j : j + 1;
}

void controller_sample(controller_state *s, const controller_params *p)
{
    const double e = p->x_target - p->x;
    s->last += 1;
    s->error = e;
    if (fabs(e) <= p->band) { /* at the target: the valve exhausts, the integral waits */
        s->duty = 0.0;
        return;
    }
    const double u = p->K_p * e + p->K_i * s->integral;
    s->duty = fmin(1.0, fmax(0.0, u));
    /* anti-windup by conditional integration: while the duty is clipped, an error that
     * would drive it further into the clip is not integrated, so that the integral
     * never holds more than the clip lets act; without integral action it stays 0 */
    if (p->K_i == 0.0 || (u >= 1.0 && e > 0.0) || (u <= 0.0 && e < 0.0)) return;
    s->integral += e / p->n;
}

controller_state controller_in_force(const controller_state *s, const controller_params *p,
                                     double t)
{
    controller_state view = *s;
    const double due = controller_sample_time(s, p, s->last + 1);
    if (fabs(t - due) <= controller_time_tol(t)) controller_sample(&view, p);
    return view;
}

int controller_check(const controller_state *s, const controller_params *p, double t, char *msg,
                     size_t msg_len)
{
    const long long expected = controller_pending(s, p, t) - 1;
    if (s->last != expected) {
        snprintf(msg, msg_len, "its last sample %lld is not the last one due by t = %.17g (%lld)",
                 s->last, t, expected);
        return -1;
    }
    if (!(s->duty >= 0.0 && s->duty <= 1.0) || !isfinite(s->error) || !isfinite(s->integral)) {
        snprintf(msg, msg_len,
                 "its duty %.17g is not in [0, 1], or its error %.17g or integral %.17g is not "
                 "finite",
                 s->duty, s->error, s->integral);
        return -1;
    }
    if (s->last < 0 && (s->duty != 0.0 || s->error != 0.0 || s->integral != 0.0)) {
        snprintf(msg, msg_len, "it holds a duty, an error or an integral before any sample");
        return -1;
    }
    return 0;
}

int controller_index_of(double value, long long *index)
{
    if (!(fabs(value) < EXACT_INDEX) || value != floor(value)) return -1;
    *index = (long long)value;
    return 0;
}
