/* A minimal FMI 2.0 co-simulation master, which the benchmark builds and runs:
 * dlopens pam.so, instantiates it, sets a few parameters and calls
 * fmi2DoStep at a fixed communication step, timed with clock_gettime. In the same
 * process it can run the bare core (libpamcore.so's pam_simulate on the same grid of
 * output times), alternating with the FMU, so that the two are timed side by side.
 *
 *   c_master MODE key=value...
 *   MODE: fmu | core | both | mem
 *   keys: fmu=PATH core=PATH guid= model= waveform= N= solver= max_order= rtol= T= step=
 *         reps= trace=FILE (p2 at every communication point of the last FMU run)
 *         p.NAME=VALUE (any variable of the core's table, bare core only: profiles of
 *         other geometries)
 *
 * mem: one instance, no timing: the process's VmHWM and the heap in use (mallinfo2)
 * before fmi2Instantiate and after fmi2ExitInitializationMode and the run to T, the
 * instance still alive. Prints one line of key=value pairs. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <malloc.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"
#include "pam_api.h"
#include "pam_vr.h"

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter_init;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2SetIntegerTYPE *set_integer;
    fmi2GetRealTYPE *get_real;
    fmi2DoStepTYPE *do_step;
    fmi2TerminateTYPE *terminate;
} fmi2_api;

/* The master only passes the core's parameter block through: void *, whatever the
 * header names its struct. */
typedef struct {
    size_t (*params_size)(void);
    void (*params_defaults)(void *);
    int (*var_find)(const char *);
    int (*params_set)(void *, int, double, char *, size_t);
    int (*out_count)(void);
    int (*simulate)(const void *, double, const double *, int, double *, int *, pam_stats *, char *,
                    size_t);
} core_api;

enum { MAX_EXTRA = 16 };

typedef struct {
    const char *fmu, *core, *trace, *guid;
    int model, waveform, N, solver, max_order, reps;
    double rtol, T, step;
    int n_extra;
    const char *extra_name[MAX_EXTRA];
    double extra_value[MAX_EXTRA];
} options;

static void die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(2);
}

static void *symbol(void *lib, const char *name)
{
    void *p = dlsym(lib, name);
    if (!p) die("symbol %s: %s", name, dlerror());
    return p;
}

/* The parameter block's functions are pam_config_* in newer cores, pam_params_* before. */
static void *either(void *lib, const char *name, const char *older)
{
    void *p = dlsym(lib, name);
    return p ? p : symbol(lib, older);
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env;
    if (status != fmi2OK) fprintf(stderr, "[%s %s %d] %s\n", name, category, (int)status, message);
}

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double now(void) { return clock_s(CLOCK_MONOTONIC); }

/* The process's CPU time as well: on a shared machine whose other work outnumbers its
 * cores, wall time includes the waits for a core, CPU time does not. */
static double cpu_now(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }
static double last_cpu;

static long status_kb(const char *key)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long value = -1;
    const size_t n = strlen(key);
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, key, n) == 0 && line[n] == ':') value = atol(line + n + 1);
    if (f) fclose(f);
    return value;
}

static long heap_bytes(void)
{
    const struct mallinfo2 mi = mallinfo2();
    return (long)(mi.uordblks + mi.hblkhd);
}

static int n_steps(const options *o) { return (int)(o->T / o->step + 0.5); }

/* One FMU run from 0 to T; keeps the instance (for mem) if keep is not NULL. */
static double run_fmu(const fmi2_api *f, const options *o, double *p2, fmi2Component *keep)
{
    static const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    const double t0 = now(), c0 = cpu_now();
    fmi2Component c =
        f->instantiate("bench", fmi2CoSimulation, o->guid, "", &cb, fmi2False, fmi2False);
    if (!c) die("fmi2Instantiate failed");
    const fmi2ValueReference vr[] = {VR_MODEL, VR_WAVEFORM, VR_N_L,
                                     VR_N_0,   VR_SOLVER,   VR_MAX_ORDER};
    const fmi2Integer values[] = {o->model,  o->waveform, o->N, o->model == 2 ? 1 : o->N,
                                  o->solver, o->max_order};
    size_t nset = o->solver > 0 ? 6 : 4;
    if (f->set_integer(c, vr, nset, values) != fmi2OK) die("fmi2SetInteger failed");
    if (f->setup(c, fmi2True, o->rtol, 0.0, fmi2True, o->T) != fmi2OK) die("setup failed");
    if (f->enter_init(c) != fmi2OK || f->exit_init(c) != fmi2OK) die("initialisation failed");
    const fmi2ValueReference out = VR_P2;
    const int n = n_steps(o);
    double t = 0.0;
    if (p2) f->get_real(c, &out, 1, &p2[0]);
    for (int i = 1; i <= n; ++i) {
        const double next = i * o->step; /* from the integer index: no drift */
        if (f->do_step(c, t, next - t, fmi2True) != fmi2OK) die("fmi2DoStep failed at %g", t);
        t = next;
        if (p2) f->get_real(c, &out, 1, &p2[i]);
    }
    const double elapsed = now() - t0;
    last_cpu = cpu_now() - c0;
    if (keep) {
        *keep = c;
    } else {
        f->terminate(c);
        f->free_instance(c);
    }
    return elapsed;
}

/* The bare core on the same grid of output times (each one a call's output). */
static double run_core(const core_api *k, const options *o, pam_stats *stats)
{
    char msg[256];
    void *par = malloc(k->params_size());
    const int n = n_steps(o);
    double *t = malloc(sizeof(double) * (n + 1));
    double *out = malloc(sizeof(double) * (n + 1) * k->out_count());
    int done;
    const double t0 = now(), c0 = cpu_now();
    k->params_defaults(par);
    const char *names[] = {"model", "waveform", "N_L", "N_0", "solver", "max_order"};
    const double values[] = {o->model,  o->waveform, o->N, o->model == 2 ? 1 : o->N,
                             o->solver, o->max_order};
    for (int i = 0; i < (o->solver > 0 ? 6 : 4); ++i)
        if (k->params_set(par, k->var_find(names[i]), values[i], msg, sizeof msg)) die("%s", msg);
    for (int i = 0; i < o->n_extra; ++i)
        if (k->params_set(par, k->var_find(o->extra_name[i]), o->extra_value[i], msg, sizeof msg))
            die("%s", msg);
    for (int i = 0; i <= n; ++i) t[i] = i * o->step;
    if (k->simulate(par, o->rtol, t, n + 1, out, &done, stats, msg, sizeof msg)) die("%s", msg);
    const double elapsed = now() - t0;
    last_cpu = cpu_now() - c0;
    free(out);
    free(t);
    free(par);
    return elapsed;
}

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, by_value);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv)
{
    options o = {"build/pam.so",
                 "build/libpamcore.so",
                 NULL,
                 "",
                 1,
                 1,
                 1,
                 0,
                 0,
                 7,
                 1e-6,
                 1.0,
                 1e-3,
                 0,
                 {NULL},
                 {0.0}};
    if (argc < 2) die("usage: c_master fmu|core|both|mem key=value...");
    const char *mode = argv[1];
    for (int i = 2; i < argc; ++i) {
        char *eq = strchr(argv[i], '=');
        if (!eq) die("not key=value: %s", argv[i]);
        *eq = '\0';
        const char *key = argv[i], *val = eq + 1;
        if (!strcmp(key, "fmu"))
            o.fmu = val;
        else if (!strcmp(key, "core"))
            o.core = val;
        else if (!strcmp(key, "trace"))
            o.trace = val;
        else if (!strcmp(key, "guid"))
            o.guid = val;
        else if (!strcmp(key, "model"))
            o.model = atoi(val);
        else if (!strcmp(key, "waveform"))
            o.waveform = atoi(val);
        else if (!strcmp(key, "N"))
            o.N = atoi(val);
        else if (!strcmp(key, "solver"))
            o.solver = atoi(val);
        else if (!strcmp(key, "max_order"))
            o.max_order = atoi(val);
        else if (!strcmp(key, "reps"))
            o.reps = atoi(val);
        else if (!strcmp(key, "rtol"))
            o.rtol = atof(val);
        else if (!strcmp(key, "T"))
            o.T = atof(val);
        else if (!strcmp(key, "step"))
            o.step = atof(val);
        else if (!strncmp(key, "p.", 2) && o.n_extra < MAX_EXTRA) {
            o.extra_name[o.n_extra] = key + 2;
            o.extra_value[o.n_extra++] = atof(val);
        } else
            die("unknown key %s", key);
    }
    const int want_fmu = strcmp(mode, "core") != 0,
              want_core = !strcmp(mode, "core") || !strcmp(mode, "both");
    fmi2_api f = {0};
    core_api k = {0};
    const long hwm_start = status_kb("VmHWM"), rss_start = status_kb("VmRSS");
    if (want_fmu) {
        void *lib = dlopen(o.fmu, RTLD_NOW | RTLD_LOCAL);
        if (!lib) die("dlopen %s: %s", o.fmu, dlerror());
        f.instantiate = (fmi2InstantiateTYPE *)symbol(lib, "fmi2Instantiate");
        f.free_instance = (fmi2FreeInstanceTYPE *)symbol(lib, "fmi2FreeInstance");
        f.setup = (fmi2SetupExperimentTYPE *)symbol(lib, "fmi2SetupExperiment");
        f.enter_init =
            (fmi2EnterInitializationModeTYPE *)symbol(lib, "fmi2EnterInitializationMode");
        f.exit_init = (fmi2ExitInitializationModeTYPE *)symbol(lib, "fmi2ExitInitializationMode");
        f.set_integer = (fmi2SetIntegerTYPE *)symbol(lib, "fmi2SetInteger");
        f.get_real = (fmi2GetRealTYPE *)symbol(lib, "fmi2GetReal");
        f.do_step = (fmi2DoStepTYPE *)symbol(lib, "fmi2DoStep");
        f.terminate = (fmi2TerminateTYPE *)symbol(lib, "fmi2Terminate");
    }
    if (!strcmp(mode, "mem")) {
        /* the baseline: libraries loaded and touched, no instance yet */
        const long hwm0 = status_kb("VmHWM"), rss0 = status_kb("VmRSS"), heap0 = heap_bytes();
        fmi2Component c;
        run_fmu(&f, &o, NULL, &c);
        const long hwm1 = status_kb("VmHWM"), rss1 = status_kb("VmRSS"), heap1 = heap_bytes();
        printf("mem hwm_before_kb=%ld hwm_after_kb=%ld rss_before_kb=%ld rss_after_kb=%ld "
               "heap_before_b=%ld heap_after_b=%ld process_start_hwm_kb=%ld "
               "process_start_rss_kb=%ld\n",
               hwm0, hwm1, rss0, rss1, heap0, heap1, hwm_start, rss_start);
        f.terminate(c);
        f.free_instance(c);
        return 0;
    }
    if (want_core) {
        void *lib = dlopen(o.core, RTLD_NOW | RTLD_LOCAL);
        if (!lib) die("dlopen %s: %s", o.core, dlerror());
        k.params_size = (size_t(*)(void))either(lib, "pam_config_size", "pam_params_size");
        k.params_defaults =
            (void (*)(void *))either(lib, "pam_config_defaults", "pam_params_defaults");
        k.var_find = (int (*)(const char *))symbol(lib, "pam_var_find");
        k.params_set = (int (*)(void *, int, double, char *, size_t))either(lib, "pam_config_set",
                                                                            "pam_params_set");
        k.out_count = (int (*)(void))symbol(lib, "pam_out_count");
        k.simulate = (int (*)(const void *, double, const double *, int, double *, int *,
                              pam_stats *, char *, size_t))symbol(lib, "pam_simulate");
    }
    double *p2 = o.trace ? malloc(sizeof(double) * (n_steps(&o) + 1)) : NULL;
    double *tf = malloc(sizeof(double) * o.reps), *tc = malloc(sizeof(double) * o.reps);
    double *cf = malloc(sizeof(double) * o.reps), *cc = malloc(sizeof(double) * o.reps);
    pam_stats stats = {0};
    /* one untimed run of each warms caches and page tables; then they alternate */
    if (want_fmu) run_fmu(&f, &o, NULL, NULL);
    if (want_core) run_core(&k, &o, &stats);
    for (int r = 0; r < o.reps; ++r) {
        if (want_fmu) {
            tf[r] = run_fmu(&f, &o, r == o.reps - 1 ? p2 : NULL, NULL);
            cf[r] = last_cpu;
        }
        if (want_core) {
            tc[r] = run_core(&k, &o, &stats);
            cc[r] = last_cpu;
        }
    }
    if (p2) {
        FILE *out = fopen(o.trace, "w");
        if (!out) die("cannot write %s", o.trace);
        for (int i = 0; i <= n_steps(&o); ++i) fprintf(out, "%.17g\n", p2[i]);
        fclose(out);
    }
    printf("%s", mode);
    if (want_fmu)
        printf(" fmu_median_s=%.6g fmu_cpu_median_s=%.6g", median(tf, o.reps), median(cf, o.reps));
    if (want_core) printf(" core_cpu_median_s=%.6g", median(cc, o.reps));
    if (want_core)
        printf(" core_median_s=%.6g steps=%ld rhs=%ld etf=%ld ncf=%ld jac=%ld restarts=%ld",
               median(tc, o.reps), stats.steps, stats.rhs_evals, stats.err_test_fails,
               stats.nonlin_conv_fails, stats.jac_evals, stats.restarts);
    printf(" reps=%d\n", o.reps);
    return 0;
}
