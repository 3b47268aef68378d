/* FMI 3.0 co-simulation: instance life cycle, configuration and initialization modes,
 * and fmi3DoStep with its early return, for the unit the binary is built with, over the
 * operations both FMI versions share (fmu_glue.c). Variable access is in fmi3_values.c,
 * FMU states in fmi3_state.c, the call-sequence rules in fmi3_rules.c, the functions of
 * capabilities this FMU lacks in fmi3_unsupported.c. */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3_instance.h"

const char *fmi3GetVersion(void) { return fmi3Version; }

static int blank(const char *s)
{
    for (; *s; ++s)
        if (!isspace((unsigned char)*s)) return 0;
    return 1;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    static const char *const FN = "fmi3InstantiateCoSimulation";
    const fmi3_unit_class *cls3 = fmi3_unit();
    (void)resourcePath, (void)visible, (void)requiredIntermediateVariables;
    /* never called: no variable has intermediateUpdate = true */
    (void)intermediateUpdate;
    fmi3_instance probe;
    fmi3_probe(&probe, instanceName, instanceEnvironment, logMessage);
    probe.cls3 = cls3;
    if (!instanceName || blank(instanceName)) {
        fmu_fail(&probe.fmu, "%s: instanceName is NULL, empty or blank", FN);
        return NULL;
    }
    if (!instantiationToken || strcmp(instantiationToken, cls3->token) != 0) {
        fmu_fail(&probe.fmu, "%s: instantiationToken = '%s' does not match this FMU's %s", FN,
                 instantiationToken ? instantiationToken : "(NULL)", cls3->token);
        return NULL;
    }
    if (eventModeUsed) {
        fmu_fail(&probe.fmu,
                 "%s: eventModeUsed is true, but this FMU has no event mode "
                 "(hasEventMode = false)",
                 FN);
        return NULL;
    }
    if (nRequiredIntermediateVariables > 0) {
        fmu_fail(&probe.fmu,
                 "%s: nRequiredIntermediateVariables = %zu, but no variable of this FMU has "
                 "intermediateUpdate = true",
                 FN, nRequiredIntermediateVariables);
        return NULL;
    }
    fmi3_instance *inst = calloc(1, sizeof *inst);
    if (inst) *inst = probe;
    if (!inst || fmu_open(&inst->fmu, cls3->unit, cls3->token, instanceName)) {
        free(inst);
        fmu_fail(&probe.fmu, "%s: out of memory", FN);
        return NULL;
    }
    /* FMI 3.0: with logging off, only errors are reported */
    for (int k = 0; k < LOG_NCATEGORIES; ++k) inst->fmu.log_on[k] = loggingOn ? 1 : 0;
    inst->fmu.log_on[LOG_ERROR] = 1;
    inst->early_return_allowed = earlyReturnAllowed ? 1 : 0;
    inst->fmu.state = S3_INSTANTIATED;
    return inst;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    fmi3_instance *inst = instance;
    if (!inst) return;
    fmu_close(&inst->fmu);
    free(inst->before_step);
    free(inst);
}

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3SetDebugLogging", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_set_debug_logging(&inst->fmu, "fmi3SetDebugLogging", loggingOn,
                                             nCategories, categories);
}

/* A call whose one effect, where its rule admits it, is the instance's next state. */
static fmi3Status move_to(fmi3Instance instance, const char *fn, fmi3_rule rule, unsigned state)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, fn, rule)) return fmi3Error;
    inst->fmu.state = state;
    return fmi3OK;
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    return move_to(instance, "fmi3EnterConfigurationMode", R3_ENTER_CONFIGURATION,
                   S3_CONFIGURATION);
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    /* the arrays take their new lengths from the configuration whenever they are read */
    return move_to(instance, "fmi3ExitConfigurationMode", R3_EXIT_CONFIGURATION, S3_INSTANTIATED);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    static const char *const FN = "fmi3EnterInitializationMode";
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, FN, R3_ENTER_INIT)) return fmi3Error;
    if (fmu_experiment(&inst->fmu, FN, toleranceDefined, tolerance, startTime, stopTimeDefined,
                       stopTime) != FMU_OK)
        return fmi3Error;
    inst->fmu.state = S3_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3ExitInitializationMode", R3_EXIT_INIT)) return fmi3Error;
    if (fmu_start(&inst->fmu, "fmi3ExitInitializationMode") != FMU_OK) return fmi3Error;
    inst->fmu.state = S3_STEP; /* eventModeUsed is false */
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    return move_to(instance, "fmi3Terminate", R3_TERMINATE, S3_TERMINATED);
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3Reset", R3_ANY)) return fmi3Error;
    fmu_defaults(&inst->fmu);
    inst->fmu.state = S3_INSTANTIATED;
    return fmi3OK;
}

/* The unit's primary data now, to go back to if the step fails: 0, or -1 (logged). */
static int remember(fmi3_instance *inst)
{
    fmu_instance *fi = &inst->fmu;
    const size_t n = (size_t)fi->cls->state_size(fi->config);
    if (n > inst->before_step_len) {
        double *grown = realloc(inst->before_step, n * sizeof *grown);
        if (!grown) return fmu_fail(fi, "fmi3DoStep: out of memory"), -1;
        inst->before_step = grown, inst->before_step_len = n;
    }
    fi->cls->save(fi->unit, inst->before_step);
    return 0;
}

/* fmi3Discard means "in the same state as before the call": the unit goes back to the
 * step's start, and the master may retry with a shorter step or terminate. */
static fmi3Status back_to_start(fmi3_instance *inst, double now, double t_end)
{
    char msg[256];
    fmu_instance *fi = &inst->fmu;
    const double reached = fi->t_last_success;
    if (fi->cls->restore(fi->unit, inst->before_step, msg, sizeof msg))
        return (fmi3Status)fmu_fail(fi,
                                    "fmi3DoStep: the solver failed at t = %.17g, and the FMU "
                                    "could not go back to the step's start: %s",
                                    reached, msg);
    fi->t_last_success = now;
    fmu_logf(fi, FMU_DISCARD, LOG_ERROR,
             "fmi3DoStep: the solver failed between t = %.17g and %.17g (it reached %.17g); the "
             "FMU is back at t = %.17g: retry with a shorter step, or terminate",
             now, t_end, reached, now);
    return fmi3Discard;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    static const char *const FN = "fmi3DoStep";
    fmi3_instance *inst = instance;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!fmi3_allowed(inst, FN, R3_DO_STEP)) return fmi3Error;
    fmu_instance *fi = &inst->fmu;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return (fmi3Status)fmu_fail(fi,
                                    "%s: eventHandlingNeeded, terminateSimulation, "
                                    "earlyReturn and lastSuccessfulTime must not be NULL",
                                    FN);
    const double now = fi->cls->time(fi->unit);
    double t_end;
    if (fmu_step_end(fi, FN, currentCommunicationPoint, communicationStepSize, &t_end))
        return fmi3Error;
    /* with early return allowed, the step ends at the unit's next event (a PWM edge, a
     * valve stroke's end, a front's arrival) when it comes before the step's end */
    double target = t_end;
    const int early = inst->early_return_allowed &&
                      inst->cls3->next_event(fi->unit) < t_end - 1e-9 * fmax(1.0, fabs(t_end));
    if (early) target = inst->cls3->next_event(fi->unit);
    if (remember(inst)) return fmi3Error;
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = now;
    if (fmu_advance(fi, target)) return back_to_start(inst, now, t_end);
    *earlyReturn = early ? fmi3True : fmi3False;
    *lastSuccessfulTime = target;
    if (early)
        fmu_logf(fi, FMU_OK, LOG_EVENTS, "%s: early return at t = %.17g, the unit's next event", FN,
                 target);
    return fmi3OK;
}
