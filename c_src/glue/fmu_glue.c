/* The operations both FMI glues share (fmu_glue.h): logging by category, the rule check,
 * the instance's life cycle, the experiment, the start of the unit, a step's arguments,
 * and the store of a value. Messages name the calling FMI function, which the glue
 * passes in. */
#include "fmu_glue.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const CATEGORY_NAMES[LOG_NCATEGORIES] = {"logStatusError", "logStatusWarning",
                                                            "logEvents", "logSolver"};

/* The master's logger gives one character a meaning (a printf conversion, a value
 * reference): every one in the text is doubled, so that it reads as itself. */
static void escape(const char *in, char special, char *out, size_t len)
{
    size_t j = 0;
    for (size_t i = 0; in[i] && j + 2 < len; ++i) {
        if (in[i] == special) out[j++] = special;
        out[j++] = in[i];
    }
    out[j] = '\0';
}

static void vlog(fmu_instance *fi, int status, int category, const char *fmt, va_list ap)
{
    char text[1024], escaped[2048];
    if (!fi || !fi->log_on[category]) return;
    vsnprintf(text, sizeof text, fmt, ap);
    escape(text, fi->glue->escape, escaped, sizeof escaped);
    fi->glue->emit(fi, status, CATEGORY_NAMES[category], escaped);
}

void fmu_logf(fmu_instance *fi, int status, int category, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(fi, status, category, fmt, ap);
    va_end(ap);
}

int fmu_fail(fmu_instance *fi, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(fi, FMU_ERROR, LOG_ERROR, fmt, ap);
    va_end(ap);
    if (fi) fi->state = fi->glue->error_state;
    return FMU_ERROR;
}

int fmu_log_category(const char *name)
{
    for (int k = 0; k < LOG_NCATEGORIES; ++k)
        if (strcmp(name, CATEGORY_NAMES[k]) == 0) return k;
    return -1;
}

void fmu_unit_message(void *env, int level, const char *message)
{
    fmu_instance *fi = env;
    switch (level) {
    case FMU_LOG_EVENT: fmu_logf(fi, FMU_OK, LOG_EVENTS, "%s", message); break;
    case FMU_LOG_SOLVER: fmu_logf(fi, FMU_OK, LOG_SOLVER, "%s", message); break;
    case FMU_LOG_WARNING: fmu_logf(fi, FMU_WARNING, LOG_WARNING, "%s", message); break;
    default: fmu_logf(fi, FMU_ERROR, LOG_ERROR, "%s", message); break;
    }
}

int fmu_set_debug_logging(fmu_instance *fi, const char *fn, int on, size_t n,
                          const char *const categories[])
{
    if (n > 0 && !categories)
        return fmu_fail(fi, "%s: categories is NULL but nCategories = %zu", fn, n);
    int now[LOG_NCATEGORIES];
    memcpy(now, fi->log_on, sizeof now);
    if (n == 0)
        for (int k = 0; k < LOG_NCATEGORIES; ++k) now[k] = on ? 1 : 0;
    for (size_t i = 0; i < n; ++i) {
        const int k = categories[i] ? fmu_log_category(categories[i]) : -1;
        if (k < 0)
            return fmu_fail(fi, "%s: categories[%zu] = '%s' is not a log category of this FMU", fn,
                            i, categories[i] ? categories[i] : "(NULL)");
        now[k] = on ? 1 : 0;
    }
    /* all or nothing: a bad name leaves the switches as they were */
    memcpy(fi->log_on, now, sizeof now);
    return FMU_OK;
}

int fmu_allowed(fmu_instance *fi, const char *fn, unsigned allowed)
{
    if (!fi) return 0;
    if (allowed & fi->state) return 1;
    fmu_fail(fi, "%s: not allowed in state '%s'", fn, fi->glue->state_name(fi->state));
    return 0;
}

int fmu_open(fmu_instance *fi, const fmu_unit_class *cls, const char *token, const char *name)
{
    fi->name = malloc(strlen(name) + 1);
    fi->config = calloc(1, cls->config_size);
    if (!fi->name || !fi->config) {
        free(fi->name);
        free(fi->config);
        fi->name = NULL, fi->config = NULL;
        return -1;
    }
    strcpy(fi->name, name);
    fi->cls = cls;
    fi->token = token;
    fmu_defaults(fi);
    return 0;
}

void fmu_close(fmu_instance *fi)
{
    fi->cls->destroy(fi->unit);
    fi->unit = NULL;
    free(fi->config);
    free(fi->name);
}

void fmu_defaults(fmu_instance *fi)
{
    fi->cls->destroy(fi->unit);
    fi->unit = NULL;
    fmu_table_defaults(fi->cls, fi->config);
    fi->t_start = 0.0;
    fi->t_stop = INFINITY;
    fi->stop_defined = 0;
    fi->rtol = 1e-6;
    fi->t_last_success = 0.0;
}

int fmu_experiment(fmu_instance *fi, const char *fn, int tolerance_defined, double tolerance,
                   double start, int stop_defined, double stop)
{
    if (tolerance_defined && !(tolerance > 0.0 && tolerance < 1.0))
        return fmu_fail(fi, "%s: tolerance = %g is not accepted: it must be in (0, 1)", fn,
                        tolerance);
    if (!isfinite(start)) return fmu_fail(fi, "%s: startTime = %g is not finite", fn, start);
    if (stop_defined && !(stop >= start))
        return fmu_fail(fi, "%s: stopTime = %g is before startTime = %g", fn, stop, start);
    fi->rtol = tolerance_defined ? tolerance : 1e-6;
    fi->t_start = start;
    fi->stop_defined = stop_defined ? 1 : 0;
    fi->t_stop = stop_defined ? stop : INFINITY;
    return FMU_OK;
}

int fmu_start(fmu_instance *fi, const char *fn)
{
    char msg[256];
    if (fmu_table_check(fi->cls, fi->config, msg, sizeof msg))
        return fmu_fail(fi, "%s: %s", fn, msg);
    fi->unit = fi->cls->create(fi->config, fi->t_start, fi->rtol, fmu_unit_message, fi);
    if (!fi->unit) return fmu_fail(fi, "%s: the solver could not be created", fn);
    fi->t_last_success = fi->t_start;
    return FMU_OK;
}

int fmu_step_end(fmu_instance *fi, const char *fn, double t, double h, double *t_end)
{
    const double now = fi->cls->time(fi->unit);
    const double tol = 1e-9 * fmax(1.0, fabs(now)); /* the units' drift allowance */
    if (!(h > 0.0) || !isfinite(h))
        return fmu_fail(
            fi, "%s: communicationStepSize = %g is not accepted: it must be > 0 and finite", fn, h);
    if (!(fabs(t - now) <= tol))
        return fmu_fail(fi,
                        "%s: currentCommunicationPoint = %.17g differs from the FMU's time %.17g",
                        fn, t, now);
    /* the step starts at the FMU's own time and ends where the master asks, so that
     * its communication points are the solver's stops to the last bit */
    *t_end = t + h;
    if (fi->stop_defined && *t_end > fi->t_stop) {
        if (*t_end - fi->t_stop > 1e-9 * fmax(1.0, fabs(fi->t_stop)))
            return fmu_fail(fi, "%s: the step to %.17g goes beyond stopTime = %.17g", fn, *t_end,
                            fi->t_stop);
        *t_end = fi->t_stop;
    }
    return FMU_OK;
}

int fmu_advance(fmu_instance *fi, double t_end)
{
    if (fi->cls->advance(fi->unit, t_end)) {
        fi->t_last_success = fi->cls->time(fi->unit);
        return -1;
    }
    fi->t_last_success = t_end;
    if (fi->log_on[LOG_SOLVER]) {
        char text[256];
        fi->cls->describe(fi->unit, text, sizeof text);
        fmu_logf(fi, FMU_OK, LOG_SOLVER, "t = %.17g: %s", t_end, text);
    }
    return 0;
}

int fmu_output_index(const fmu_instance *fi, unsigned vr)
{
    const unsigned first = fi->cls->first_output_vr;
    return (vr >= first && vr < first + (unsigned)fi->cls->noutputs) ? (int)(vr - first) : -1;
}

void fmu_current_outputs(fmu_instance *fi, double *out)
{
    if (fi->unit)
        fi->cls->read_outputs(fi->unit, out);
    else /* before initialization ends: the initial state of the values set so far */
        fi->cls->start_outputs(fi->config, fi->t_start, out);
}

int fmu_arguments_ok(fmu_instance *fi, const char *fn, const void *vr, size_t nvr,
                     const void *values)
{
    if (nvr > 0 && !vr) {
        fmu_fail(fi, "%s: vr is NULL but nvr = %zu", fn, nvr);
        return 0;
    }
    if (nvr > 0 && !values) {
        fmu_fail(fi, "%s: the value array is NULL but nvr = %zu", fn, nvr);
        return 0;
    }
    return 1;
}

int fmu_store(fmu_instance *fi, const char *fn, int row, double value)
{
    char msg[256];
    const double before = fmu_table_get(fi->cls, fi->config, row);
    if (fmu_table_set(fi->cls, fi->config, row, value, msg, sizeof msg))
        return fmu_fail(fi, "%s: %s", fn, msg);
    /* the unit reads its inputs in place; it needs to know only whether to restart */
    if (fi->unit && fi->cls->vars[row].causality == FMU_INPUT && before != value)
        fi->cls->input_changed(fi->unit, row);
    return FMU_OK;
}
