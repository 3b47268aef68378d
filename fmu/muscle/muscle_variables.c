/* The one table of muscle.fmu's settable variables: name, value reference, kind, start
 * value and physical bounds (docs/muscle.md), and where each lives in muscle_config.
 * The FMI glue and the test of fmu/muscle/modelDescription.xml read it. */
#include <math.h>
#include <stddef.h>

#include "muscle_config.h"
#include "muscle_vr.h"

const char MUSCLE_GUID[] = "{34dda059-87ff-45ae-881d-604e956b4e8d}";

#define OPEN 1
#define CLOSED 0
#define REAL(nm, field, vr, caus, start, lo, open, hi, unit, desc) \
    {                                                              \
#nm, vr, FMU_REAL, caus, start, lo, hi, open, unit, desc,  \
            offsetof(muscle_config, par.field)                     \
    }
#define PARAM(nm, field, vr, start, lo, open, hi, unit, desc) \
    REAL(nm, field, vr, FMU_PARAMETER, start, lo, open, hi, unit, desc)

/* defined without its length: if the rows are not MUSCLE_NVARIABLES, this definition
 * conflicts with the declaration in muscle_config.h and the build stops */
const fmu_var MUSCLE_VARIABLES[] = {
    REAL(p, p, MUSCLE_VR_P, FMU_INPUT, 0.098e6, 0.0, OPEN, INFINITY, "Pa",
         "bladder pressure, absolute (pam.fmu's p2)"),
    PARAM(p_A, p_A, MUSCLE_VR_P_A, 0.098e6, 0.0, OPEN, INFINITY, "Pa",
          "atmospheric pressure, absolute: the reference of the gauge pressure p - p_A"),
    PARAM(L_n, L_n, MUSCLE_VR_L_N, 0.25, 0.0, OPEN, INFINITY, "m",
          "nominal length of the muscle (DMSP-10-250)"),
    PARAM(M, M, MUSCLE_VR_M, 5.0, 0.0, OPEN, INFINITY, "kg", "mass of the hanging load"),
    PARAM(c, c, MUSCLE_VR_C, 100.0, 0.0, CLOSED, INFINITY, "N.s/m",
          "viscous damping of the load's motion"),
    PARAM(g, g, MUSCLE_VR_G, 9.81, 0.0, CLOSED, INFINITY, "m/s2", "gravitational acceleration"),
    PARAM(x_start, x_start, MUSCLE_VR_X_START, 0.0, 0.0, CLOSED, INFINITY, "m",
          "initial lift, at rest (at most kappa_max*L_n)"),
    /* DMSP: a maximum contraction of 25 % of the nominal length */
    PARAM(kappa_max, kappa_max, MUSCLE_VR_KAPPA_MAX, 0.25, 0.0, OPEN, 1.0, "1",
          "contraction of the upper end stop"),
    PARAM(D0, law.D0, MUSCLE_VR_D0, 0.01, 0.0, OPEN, INFINITY, "m",
          "inner diameter of the muscle (DMSP-10)"),
    /* below 54.7 degrees (0.9553 rad), 3/tan^2 > 1/sin^2: only such a braid contracts */
    PARAM(alpha0, law.alpha0, MUSCLE_VR_ALPHA0, 0.3808, 0.0, OPEN, 0.95, "rad",
          "braid angle at full length (21.8 deg, fitted)"),
    PARAM(epsilon, law.epsilon, MUSCLE_VR_EPSILON, 1.114, 0.0, CLOSED, INFINITY, "1",
          "end-effect factor on the contraction (Tondu and Lopez; fitted)"),
    PARAM(F_e0, law.F_e0, MUSCLE_VR_F_E0, 40.2, 0.0, CLOSED, INFINITY, "N",
          "elastic resistance of the bladder at full length (fitted)"),
    PARAM(F_e1, law.F_e1, MUSCLE_VR_F_E1, 147.3, 0.0, CLOSED, INFINITY, "N",
          "what the elastic resistance gains with contraction (fitted)"),
    PARAM(kappa_e, law.kappa_e, MUSCLE_VR_KAPPA_E, 0.02366, 0.0, OPEN, INFINITY, "1",
          "contraction scale of that gain (fitted)"),
    /* 0.05 mm of compliance under a 5 kg load, a contact frequency of 70 Hz */
    PARAM(k_stop, k_stop, MUSCLE_VR_K_STOP, 1e6, 0.0, OPEN, INFINITY, "N/m",
          "stiffness of the end stops"),
    PARAM(c_stop, c_stop, MUSCLE_VR_C_STOP, 4e3, 0.0, CLOSED, INFINITY, "N.s/m",
          "damping of the end stops (0.9 of critical with a 5 kg load)"),
};

const char *const MUSCLE_OUTPUT_NAMES[MUSCLE_NOUT] = {"x", "F", "v", "kappa", "F_stop"};
