/* A minimal FMI 2.0 master for the C test driver: pam.so is loaded with dlopen and
 * used through its fmi2* functions only, as any importer would. */
#ifndef PAM_TEST_HOST_H
#define PAM_TEST_HOST_H

#include <stddef.h>

#include "fmi2FunctionTypes.h"
#include "pam_vr.h"

typedef struct {
    void *handle;
    fmi2GetVersionTYPE *GetVersion;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2DoStepTYPE *DoStep;
    fmi2GetRealStatusTYPE *GetRealStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
} fmi_api;

/* What the FMU logged to one instance; a test asserts on it. */
typedef struct {
    int messages, errors;
    char last[512];
} log_sink;

/* One run's parameters: name/value pairs by value reference, and the step plan. */
enum { MAX_SETTINGS = 8 };
typedef struct {
    int nset;
    fmi2ValueReference vr[MAX_SETTINGS];
    double value[MAX_SETTINGS];
    int is_integer[MAX_SETTINGS];
    double step;
    int nsteps;
} run_plan;

/* The computed variables read after every step: all of pam_vr.h's computed block. */
enum { NOUT = VR_LAST_COMPUTED - VR_FIRST_COMPUTED + 1 };

extern int failures;

/* Records a failed check with its reason (stdout: the Python test shows it). */
void fail(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
#define CHECK(cond, ...) ((cond) ? (void)0 : fail(__VA_ARGS__))

/* 0, or -1 with a failure recorded. */
int fmi_load(fmi_api *api, const char *so_path);
void fmi_unload(fmi_api *api);
const char *fmi_guid(void);

fmi2CallbackFunctions host_callbacks(log_sink *sink);

/* Instantiates, applies the plan's settings, initializes at t = 0. NULL on failure. */
fmi2Component host_start(const fmi_api *f, const fmi2CallbackFunctions *cb, const run_plan *p);

/* Steps nsteps times from t0, writing NOUT outputs per step into out (may be NULL).
 * Returns the number of steps done with fmi2OK. */
int host_steps(const fmi_api *f, fmi2Component c, double t0, double step, int nsteps, double *out);

/* A whole run on a fresh instance: start, steps, free. Returns steps done. */
int host_run(const fmi_api *f, const run_plan *p, double *out, log_sink *sink);

/* The i-th of a family of distinct configurations (model, waveform, inputs, PWM). */
run_plan plan_variant(int i, int nsteps);

#endif
