/* What the shared glue code (fmu_glue.c, fmu_state.c) needs of FMI 2.0: how a message
 * reaches the master's logger, where an error leaves an instance, the names of the
 * states, and which states an FMU state may hold. */
#include "fmi2Functions.h"
#include "fmi2_instance.h"

/* fmu_glue.h's statuses are FMI 2.0's */
typedef char statuses_agree[(FMU_OK == (int)fmi2OK && FMU_WARNING == (int)fmi2Warning &&
                             FMU_DISCARD == (int)fmi2Discard && FMU_ERROR == (int)fmi2Error)
                                ? 1
                                : -1];

static void emit(const fmu_instance *fi, int status, const char *category, const char *text)
{
    const fmi2_instance *inst = (const fmi2_instance *)fi;
    if (!inst->cb.logger) return;
    inst->cb.logger(inst->cb.componentEnvironment, fi->name, (fmi2Status)status, category, text);
}

static const char *state_name(unsigned state)
{
    switch (state) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INIT: return "initialization mode";
    case ST_STEP_COMPLETE: return "step complete";
    case ST_STEP_FAILED: return "step failed";
    case ST_TERMINATED: return "terminated";
    default: return "error";
    }
}

/* A unit runs from the end of initialization on; no state is taken in the error state. */
static int holds_unit(unsigned st)
{
    if (st == ST_INSTANTIATED || st == ST_INIT) return 0;
    if (st == ST_STEP_COMPLETE || st == ST_STEP_FAILED || st == ST_TERMINATED) return 1;
    return -1;
}

/* The master's logger may be printf-like: '%' is doubled. */
const fmu_glue FMI2_GLUE = {ST_ERROR, state_name, emit, '%', holds_unit};
