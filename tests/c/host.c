/* The minimal FMI 2.0 master of host.h: pam.so loaded with dlopen, stepped and read
 * through its fmi2* functions. */
#define _POSIX_C_SOURCE 200809L
#include "host.h"

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pam_vr.h"

int failures = 0;

void fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("FAIL: ");
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    fflush(stdout);
    ++failures;
}

const char *fmi_guid(void) { return PAM_GUID; }

/* dlsym returns an object pointer; ISO C has no cast from it to a function pointer,
 * but copying the bytes is what POSIX guarantees to work. */
static int bind(void *handle, const char *name, void *fp, size_t size)
{
    void *sym = dlsym(handle, name);
    if (!sym) {
        fail("%s is not exported by the FMU", name);
        return -1;
    }
    memcpy(fp, &sym, size);
    return 0;
}

#define BIND(field) bind(api->handle, "fmi2" #field, &api->field, sizeof api->field)

int fmi_load(fmi_api *api, const char *so_path)
{
    memset(api, 0, sizeof *api);
    api->handle = dlopen(so_path, RTLD_NOW | RTLD_LOCAL);
    if (!api->handle) {
        fail("dlopen(%s): %s", so_path, dlerror());
        return -1;
    }
    int bad = 0;
    bad |= BIND(GetVersion) | BIND(Instantiate) | BIND(FreeInstance) | BIND(SetDebugLogging);
    bad |= BIND(SetupExperiment) | BIND(EnterInitializationMode) | BIND(ExitInitializationMode);
    bad |= BIND(Terminate) | BIND(Reset) | BIND(GetReal) | BIND(GetInteger) | BIND(SetReal);
    bad |= BIND(SetInteger) | BIND(DoStep) | BIND(GetRealStatus) | BIND(GetBooleanStatus);
    bad |= BIND(GetFMUstate) | BIND(SetFMUstate) | BIND(FreeFMUstate);
    bad |= BIND(SerializedFMUstateSize) | BIND(SerializeFMUstate) | BIND(DeSerializeFMUstate);
    return bad ? -1 : 0;
}

void fmi_unload(fmi_api *api)
{
    if (api->handle) dlclose(api->handle);
    api->handle = NULL;
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    log_sink *sink = (log_sink *)env;
    char text[sizeof sink->last];
    va_list ap;
    (void)name, (void)category;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    if (!sink) return;
    sink->messages++;
    if (status >= fmi2Discard) sink->errors++;
    memcpy(sink->last, text, sizeof text);
}

fmi2CallbackFunctions host_callbacks(log_sink *sink)
{
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, sink};
    return cb;
}

fmi2Component host_start(const fmi_api *f, const fmi2CallbackFunctions *cb, const run_plan *p)
{
    fmi2Component c =
        f->Instantiate("driver", fmi2CoSimulation, fmi_guid(), NULL, cb, fmi2False, fmi2False);
    if (!c) {
        fail("fmi2Instantiate returned NULL");
        return NULL;
    }
    for (int i = 0; i < p->nset; ++i) {
        const fmi2Integer whole = (fmi2Integer)p->value[i];
        const fmi2Status st = p->is_integer[i] ? f->SetInteger(c, &p->vr[i], 1, &whole)
                                               : f->SetReal(c, &p->vr[i], 1, &p->value[i]);
        CHECK(st == fmi2OK, "setting vr %u = %g: status %d", p->vr[i], p->value[i], st);
    }
    const fmi2Status st = f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    if (st != fmi2OK || f->EnterInitializationMode(c) != fmi2OK ||
        f->ExitInitializationMode(c) != fmi2OK) {
        fail("initialization failed");
        f->FreeInstance(c);
        return NULL;
    }
    return c;
}

int host_steps(const fmi_api *f, fmi2Component c, double t0, double step, int nsteps, double *out)
{
    fmi2ValueReference vr[NOUT];
    for (int k = 0; k < NOUT; ++k) vr[k] = (fmi2ValueReference)(VR_P2 + k);
    for (int i = 0; i < nsteps; ++i) {
        /* the same arithmetic as a master's: t_i = t0 + i*h, no accumulation */
        if (f->DoStep(c, t0 + i * step, step, fmi2True) != fmi2OK) return i;
        if (out && f->GetReal(c, vr, NOUT, out + (size_t)i * NOUT) != fmi2OK) return i;
    }
    return nsteps;
}

int host_run(const fmi_api *f, const run_plan *p, double *out, log_sink *sink)
{
    fmi2CallbackFunctions cb = host_callbacks(sink);
    fmi2Component c = host_start(f, &cb, p);
    if (!c) return 0;
    const int done = host_steps(f, c, 0.0, p->step, p->nsteps, out);
    f->FreeInstance(c);
    return done;
}

static void add(run_plan *p, fmi2ValueReference vr, double value, int is_integer)
{
    p->vr[p->nset] = vr;
    p->value[p->nset] = value;
    p->is_integer[p->nset] = is_integer;
    p->nset++;
}

run_plan plan_variant(int i, int nsteps)
{
    run_plan p;
    memset(&p, 0, sizeof p);
    add(&p, VR_MODEL, 1 + i % 2, 1);
    add(&p, VR_WAVEFORM, 1 + (i / 2) % 3, 1);
    add(&p, VR_DUTY, 0.2 + 0.08 * i, 0);
    add(&p, VR_P_SUPPLY, 0.3e6 + 0.05e6 * i, 0);
    add(&p, VR_N, 20.0 + 7.0 * i, 0);
    add(&p, VR_L, 1.0 + 0.25 * i, 0);
    add(&p, VR_N_L, i % 4 == 3 ? 12 : 1, 1); /* segmented lines: the band solver's memory */
    p.step = 1e-3;
    p.nsteps = nsteps;
    return p;
}
