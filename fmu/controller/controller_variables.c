/* The one table of controller.fmu's settable variables: name, value reference, kind,
 * start value and bounds (docs/muscle.md, section 6), and where each lives in
 * controller_config. The FMI glue and the test of fmu/controller/modelDescription.xml
 * read it. */
#include <math.h>
#include <stddef.h>

#include "controller_config.h"
#include "controller_vr.h"

const char CONTROLLER_GUID[] = "{7ddb9ba5-8bbf-446e-89df-11353955d354}";

#define OPEN 1
#define CLOSED 0
#define REAL(nm, vr, caus, start, lo, open, hi, unit, desc)       \
    {                                                             \
#nm, vr, FMU_REAL, caus, start, lo, hi, open, unit, desc, \
            offsetof(controller_config, par.nm)                   \
    }

/* defined without its length: if the rows are not CONTROLLER_NVARIABLES, this
 * definition conflicts with the declaration in controller_config.h and the build stops */
const fmu_var CONTROLLER_VARIABLES[] = {
    REAL(x, CONTROLLER_VR_X, FMU_INPUT, 0.0, -INFINITY, CLOSED, INFINITY, "m",
         "measured lift of the load (muscle.fmu's x), sampled at each PWM period start"),
    REAL(x_target, CONTROLLER_VR_X_TARGET, FMU_PARAMETER, 0.015, 0.0, CLOSED, INFINITY, "m",
         "target lift"),
    REAL(K_p, CONTROLLER_VR_K_P, FMU_PARAMETER, 100.0, 0.0, CLOSED, INFINITY, "1/m",
         "proportional gain: duty per metre of error"),
    REAL(K_i, CONTROLLER_VR_K_I, FMU_PARAMETER, 0.0, 0.0, CLOSED, INFINITY, "1/(m.s)",
         "integral gain (0: proportional only)"),
    REAL(band, CONTROLLER_VR_BAND, FMU_PARAMETER, 5e-4, 0.0, CLOSED, INFINITY, "m",
         "tolerance band: duty 0 and the integral frozen while |x_target - x| <= band"),
    /* pam.fmu's bound: every period start stays resolvable above the drift allowance */
    REAL(n, CONTROLLER_VR_N, FMU_PARAMETER, 40.0, 0.0, OPEN, 1e5, "Hz",
         "PWM frequency: one sample per period, as pam.fmu's n"),
};

const char *const CONTROLLER_OUTPUT_NAMES[CONTROLLER_NOUT] = {"duty", "e", "integral"};
