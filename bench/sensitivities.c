/* The forward sensitivities of p2 by CVODES against the core's own run, for the benchmark
 * (bench/sensitivities.py builds and runs it): each method runs the same experiment in
 * rounds, timed with clock_gettime, the methods taking turns within a round.
 *
 *   pam_sensitivities key=value...
 *   keys: method=core|plain|simultaneous|staggered|unchecked, repeated: the order within
 *           a round (core: libpamcore's run; plain: CVODES without sensitivities; the
 *           others its corrector of the sensitivities, sensitivity_run.h)
 *         rounds=K rtol=R T=END rate=HZ (outputs at k/HZ, k = 0 .. END*HZ)
 *         p.NAME=VALUE (any variable of the core's table)
 *         free.NAME=VALUE (the same, and p2's sensitivity to it is wanted)
 *         at=T:NAME=VALUE (an input set at time T, as the fit's plant sets it)
 *         out=PREFIX (PREFIX-METHOD.txt: t, p2 and dp2/dNAME per output, last round)
 *
 * Prints one line of key=value pairs per method and round. The inputs are applied as
 * pam.calibration's open-loop plant applies them: the outputs before T, a stop at T,
 * the new value, the outputs from T on. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pam_api.h"
#include "sensitivity_run.h"

enum { CORE, PLAIN, SIMULTANEOUS, STAGGERED, UNCHECKED, NMETHODS };
enum { MAX_CHANGES = 16, MAX_METHODS = 8 };
static const char *const METHOD_NAMES[NMETHODS] = {"core", "plain", "simultaneous", "staggered",
                                                   "unchecked"};
/* each CVODES method's corrector (sensitivity_run.h) */
static const int CORRECTOR[NMETHODS] = {-1, SENS_NONE, SENS_SIMULTANEOUS, SENS_STAGGERED,
                                        SENS_UNCHECKED};

typedef struct {
    double t;
    int row;
    double value;
} change;

typedef struct {
    pam_config *config;
    int methods[MAX_METHODS], nmethods, rounds, nfree, nchanges;
    int free_rows[SENS_MAX_FREE];
    double free_values[SENS_MAX_FREE];
    change changes[MAX_CHANGES];
    double rtol, end, rate;
    const char *out;
} job;

/* One run of either kind, behind the same four calls. */
typedef struct {
    int method;
    pam_run *core;
    sens_run *sens;
} run;

static void die(const char *what, const char *msg)
{
    fprintf(stderr, "pam_sensitivities: %s: %s\n", what, msg);
    exit(1);
}

static int row_of(const char *name)
{
    const int row = pam_var_find(name);
    if (row < 0) die(name, "no variable of the table");
    return row;
}

static double number(const char *text)
{
    char *end;
    const double v = strtod(text, &end);
    if (end == text || *end) die(text, "not a number");
    return v;
}

static void set_value(job *j, const char *name, double value)
{
    char msg[256];
    if (pam_config_set(j->config, row_of(name), value, msg, sizeof msg)) die(name, msg);
}

static void parse(job *j, int argc, char **argv)
{
    for (int i = 1; i < argc; ++i) {
        char *eq = strchr(argv[i], '=');
        if (!eq) die(argv[i], "not key=value");
        *eq = '\0';
        const char *key = argv[i], *val = eq + 1;
        if (!strcmp(key, "method")) {
            int m = 0;
            while (m < NMETHODS && strcmp(METHOD_NAMES[m], val)) ++m;
            if (m == NMETHODS || j->nmethods == MAX_METHODS) die(val, "no method, or too many");
            j->methods[j->nmethods++] = m;
        } else if (!strcmp(key, "rounds")) {
            j->rounds = (int)number(val);
        } else if (!strcmp(key, "rtol")) {
            j->rtol = number(val);
        } else if (!strcmp(key, "T")) {
            j->end = number(val);
        } else if (!strcmp(key, "rate")) {
            j->rate = number(val);
        } else if (!strcmp(key, "out")) {
            j->out = val;
        } else if (!strncmp(key, "p.", 2)) {
            set_value(j, key + 2, number(val));
        } else if (!strncmp(key, "free.", 5)) {
            if (j->nfree == SENS_MAX_FREE) die(key, "too many free parameters");
            set_value(j, key + 5, number(val));
            j->free_rows[j->nfree] = row_of(key + 5);
            j->free_values[j->nfree++] = number(val);
        } else if (!strcmp(key, "at")) {
            char *colon = strchr(val, ':'), *eq2 = colon ? strchr(colon, '=') : NULL;
            if (!eq2 || j->nchanges == MAX_CHANGES) die(val, "not T:NAME=VALUE, or too many");
            *colon = *eq2 = '\0';
            const change c = {number(val), row_of(colon + 1), number(eq2 + 1)};
            pam_var_info info;
            if (pam_var_get(c.row, &info) || info.causality != 0) die(colon + 1, "not an input");
            if (j->nchanges && c.t <= j->changes[j->nchanges - 1].t)
                die(val, "times must increase");
            j->changes[j->nchanges++] = c;
        } else {
            die(key, "unknown key");
        }
    }
    if (!j->nmethods || !(j->rtol > 0.0) || !(j->end > 0.0) || !(j->rate > 0.0) || j->rounds < 1)
        die("usage", "give method=, rtol=, T= and rate= (rounds= at least 1)");
}

static run start(const job *j, int method)
{
    char msg[512] = "";
    run r = {method, NULL, NULL};
    if (method == CORE) {
        r.core = pam_run_create(j->config, j->rtol, 0.0, msg, sizeof msg);
    } else {
        r.sens = sens_run_create(j->config, j->free_rows, j->free_values, j->nfree,
                                 CORRECTOR[method], j->rtol, msg, sizeof msg);
    }
    if (!r.core && !r.sens) die(METHOD_NAMES[method], msg);
    return r;
}

static double time_of(const run *r)
{
    return r->core ? pam_run_time(r->core) : sens_run_time(r->sens);
}

/* Advances to t and writes p2 (and its sensitivities) into row, if row is not NULL. */
static void reach(run *r, double t, double *row)
{
    char msg[512] = "";
    if (r->core) {
        double out[64];
        if (pam_out_count() > 64) die("core", "more outputs than expected");
        if (pam_run_advance(r->core, &t, 1, out, NULL, msg, sizeof msg)) die("core", msg);
        if (row) row[0] = out[0]; /* p2 is the core's output 0 */
    } else {
        if (sens_run_advance(r->sens, t, msg, sizeof msg)) die(METHOD_NAMES[r->method], msg);
        if (row) sens_run_p2(r->sens, row);
    }
}

static void set_input(run *r, const change *c)
{
    char msg[256] = "";
    const int failed = r->core ? pam_run_set_input(r->core, c->row, c->value, msg, sizeof msg)
                               : sens_run_set_input(r->sens, c->row, c->value, msg, sizeof msg);
    if (failed) die("input", msg);
}

static void finish(run *r, sens_stats *st)
{
    memset(st, 0, sizeof *st);
    if (r->core) {
        pam_stats ps;
        pam_run_stats(r->core, &ps);
        st->steps = ps.steps, st->rhs_evals = ps.rhs_evals;
        st->err_test_fails = ps.err_test_fails, st->restarts = ps.restarts;
        pam_run_free(r->core);
    } else {
        sens_run_stats(r->sens, st);
        sens_run_free(r->sens);
    }
}

static double seconds(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One run of the experiment: rows of width values per output time. */
static void experiment(const job *j, int method, int count, int width, double *rows, sens_stats *st)
{
    run r = start(j, method);
    int k = 0;
    for (int c = 0; c <= j->nchanges; ++c) {
        const double until = c < j->nchanges ? j->changes[c].t : INFINITY;
        for (; k < count && (double)k / j->rate < until; ++k)
            reach(&r, (double)k / j->rate, rows + (size_t)k * width);
        if (c == j->nchanges) break;
        if (time_of(&r) < until) reach(&r, until, NULL);
        set_input(&r, &j->changes[c]);
    }
    finish(&r, st);
}

static void write_rows(const job *j, int method, int count, int width, const double *rows)
{
    char path[1024];
    snprintf(path, sizeof path, "%s-%s.txt", j->out, METHOD_NAMES[method]);
    FILE *f = fopen(path, "w");
    if (!f) die(path, "cannot write");
    for (int k = 0; k < count; ++k) {
        fprintf(f, "%.17g", (double)k / j->rate);
        for (int i = 0; i < width; ++i) fprintf(f, " %.17g", rows[(size_t)k * width + i]);
        fputc('\n', f);
    }
    fclose(f);
}

int main(int argc, char **argv)
{
    job j = {0};
    j.config = malloc(pam_config_size());
    if (!j.config) die("memory", "out of memory");
    pam_config_defaults(j.config);
    j.rounds = 1;
    parse(&j, argc, argv);
    const int count = (int)(j.end * j.rate + 0.5) + 1, width = 1 + j.nfree;
    double *rows = calloc((size_t)count * width * j.nmethods, sizeof *rows);
    if (!rows) die("memory", "out of memory");
    for (int round = 0; round < j.rounds; ++round) {
        for (int m = 0; m < j.nmethods; ++m) {
            const int method = j.methods[m];
            sens_stats st;
            const double wall = seconds(CLOCK_MONOTONIC), cpu = seconds(CLOCK_PROCESS_CPUTIME_ID);
            experiment(&j, method, count, width, rows + (size_t)m * count * width, &st);
            printf("method=%s round=%d wall=%.9g cpu=%.9g steps=%ld rhs=%ld sens_rhs=%ld etf=%ld "
                   "restarts=%ld\n",
                   METHOD_NAMES[method], round, seconds(CLOCK_MONOTONIC) - wall,
                   seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu, st.steps, st.rhs_evals,
                   st.sens_rhs_evals, st.err_test_fails, st.restarts);
            fflush(stdout);
        }
    }
    for (int m = 0; j.out && m < j.nmethods; ++m)
        write_rows(&j, j.methods[m], count, width, rows + (size_t)m * count * width);
    free(rows);
    free(j.config);
    return 0;
}
