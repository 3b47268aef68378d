/* FMI 2.0 co-simulation: instance life cycle and fmi2DoStep, for the unit the binary
 * is built with, over the operations both FMI versions share (fmu_glue.c). Variable
 * access is in fmi2_values.c, FMU states in fmi2_state.c, the call-sequence rules in
 * fmi2_rules.c, the version's logging in fmi2_log.c. */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi2_instance.h"

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    const fmu_unit_class *cls = fmu_unit();
    (void)fmuResourceLocation;
    (void)visible;
    if (!functions || !functions->logger) return NULL; /* nobody to tell */
    fmi2_instance probe;
    memset(&probe, 0, sizeof probe);
    probe.fmu.glue = &FMI2_GLUE;
    probe.fmu.log_on[LOG_ERROR] = 1;
    probe.cb = *functions;
    probe.fmu.name = (char *)(instanceName ? instanceName : "(no instance name)");
    if (!instanceName || !instanceName[0]) {
        fmu_fail(&probe.fmu, "fmi2Instantiate: instanceName is empty or NULL");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        fmu_fail(&probe.fmu,
                 "fmi2Instantiate: fmuType = %d is not supported: this FMU is co-simulation only",
                 (int)fmuType);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, cls->guid) != 0) {
        fmu_fail(&probe.fmu, "fmi2Instantiate: fmuGUID = '%s' does not match this FMU's %s",
                 fmuGUID ? fmuGUID : "(NULL)", cls->guid);
        return NULL;
    }
    fmi2_instance *inst = calloc(1, sizeof *inst);
    if (inst) *inst = probe;
    if (!inst || fmu_open(&inst->fmu, cls, cls->guid, instanceName)) {
        free(inst);
        fmu_fail(&probe.fmu, "fmi2Instantiate: out of memory");
        return NULL;
    }
    inst->fmu.log_on[LOG_ERROR] = inst->fmu.log_on[LOG_WARNING] = 1;
    inst->fmu.log_on[LOG_EVENTS] = inst->fmu.log_on[LOG_SOLVER] = loggingOn ? 1 : 0;
    inst->fmu.state = ST_INSTANTIATED;
    return inst;
}

void fmi2FreeInstance(fmi2Component c)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!inst) return;
    fmu_close(&inst->fmu);
    free(inst);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_SET_DEBUG_LOGGING)) return fmi2Error;
    return (fmi2Status)fmu_set_debug_logging(&inst->fmu, "fmi2SetDebugLogging", loggingOn,
                                             nCategories, categories);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_SETUP_EXPERIMENT)) return fmi2Error;
    return (fmi2Status)fmu_experiment(&inst->fmu, "fmi2SetupExperiment", toleranceDefined,
                                      tolerance, startTime, stopTimeDefined, stopTime);
}

/* A call whose one effect, where its rule admits it, is the instance's next state. */
static fmi2Status move_to(fmi2Component c, fmi2_function fn, unsigned state)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, fn)) return fmi2Error;
    inst->fmu.state = state;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    return move_to(c, FN_ENTER_INIT, ST_INIT);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_EXIT_INIT)) return fmi2Error;
    if (fmu_start(&inst->fmu, "fmi2ExitInitializationMode") != FMU_OK) return fmi2Error;
    inst->fmu.state = ST_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { return move_to(c, FN_TERMINATE, ST_TERMINATED); }

fmi2Status fmi2Reset(fmi2Component c)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_RESET)) return fmi2Error;
    fmu_defaults(&inst->fmu);
    inst->fmu.state = ST_INSTANTIATED;
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!fmi2_allowed(inst, FN_DO_STEP)) return fmi2Error;
    fmu_instance *fi = &inst->fmu;
    const double now = fi->cls->time(fi->unit);
    double t_end;
    if (fmu_step_end(fi, "fmi2DoStep", currentCommunicationPoint, communicationStepSize, &t_end))
        return fmi2Error;
    if (fmu_advance(fi, t_end)) {
        /* FMI 2.0 has no way back: the master learns the time reached and terminates */
        fi->state = ST_STEP_FAILED;
        fmu_logf(fi, FMU_DISCARD, LOG_ERROR,
                 "fmi2DoStep: the solver failed between t = %.17g and %.17g; the simulation is "
                 "terminated at t = %.17g",
                 now, t_end, fi->t_last_success);
        return fmi2Discard;
    }
    return fmi2OK;
}
