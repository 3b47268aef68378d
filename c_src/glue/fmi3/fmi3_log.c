/* What the shared glue code (fmu_glue.c, fmu_state.c) needs of FMI 3.0: how a message
 * reaches the master's logMessage, where an error leaves an instance (terminated: FMI
 * 3.0 has no error state), the names of the states, and which of them an FMU state may
 * hold. */
#include <string.h>

#include "fmi3_instance.h"

/* fmu_glue.h's statuses are FMI 3.0's */
typedef char statuses_agree[(FMU_OK == (int)fmi3OK && FMU_WARNING == (int)fmi3Warning &&
                             FMU_DISCARD == (int)fmi3Discard && FMU_ERROR == (int)fmi3Error)
                                ? 1
                                : -1];

static void emit(const fmu_instance *fi, int status, const char *category, const char *text)
{
    const fmi3_instance *inst = (const fmi3_instance *)fi;
    if (inst->log_message) inst->log_message(inst->env, (fmi3Status)status, category, text);
}

static const char *state_name(unsigned state)
{
    switch (state) {
    case S3_INSTANTIATED: return "instantiated";
    case S3_CONFIGURATION: return "configuration mode";
    case S3_INIT: return "initialization mode";
    case S3_STEP: return "step mode";
    default: return "terminated";
    }
}

/* A unit runs from the end of initialization on; terminated is reached by fmi3Terminate
 * from step mode, with a unit, or by an error in any state, with or without one. */
static int holds_unit(unsigned st)
{
    switch (st) {
    case S3_INSTANTIATED:
    case S3_CONFIGURATION:
    case S3_INIT: return 0;
    case S3_STEP: return 1;
    case S3_TERMINATED: return 2;
    default: return -1;
    }
}

/* '#' starts a value reference in an FMI 3.0 message: a literal one is doubled. */
const fmu_glue FMI3_GLUE = {S3_TERMINATED, state_name, emit, '#', holds_unit};

void fmi3_probe(fmi3_instance *probe, fmi3String name, fmi3InstanceEnvironment env,
                fmi3LogMessageCallback log_message)
{
    memset(probe, 0, sizeof *probe);
    probe->fmu.glue = &FMI3_GLUE;
    probe->fmu.name = (char *)(name ? name : "(no instance name)");
    probe->fmu.log_on[LOG_ERROR] = 1;
    probe->env = env;
    probe->log_message = log_message;
}
