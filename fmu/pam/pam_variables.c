/* The one table of settable variables: name, value reference, kind, start value and
 * physical bounds (docs/model.md, section 2), and where each lives in pam_config. The
 * FMI glue, the cffi API and the test of modelDescription.xml all read it. */
#include <math.h>
#include <stddef.h>

#include "pam_config.h"
#include "pam_vr.h"

const char PAM_GUID[] = "{5b0d3c52-8f1e-4a57-9e2c-7d4a1f6b3e90}";

#define OPEN 1
#define CLOSED 0
/* physics parameters (and the two inputs) sit in pam_config.model, solver settings in
 * pam_config.solver */
#define REAL(nm, vr, caus, start, lo, open, hi, unit, desc)                                      \
    {                                                                                            \
#nm, vr, FMU_REAL, caus, start, lo, hi, open, unit, desc, offsetof(pam_config, model.nm) \
    }
#define WHOLE(nm, vr, kind, start, lo, hi, desc)                       \
    {                                                                  \
#nm, vr, kind, FMU_PARAMETER, start, lo, hi, CLOSED, "", desc, \
            offsetof(pam_config, model.nm)                             \
    }
#define SOLVER(nm, field, vr, start, lo, hi, desc)                            \
    {                                                                         \
#nm, vr, FMU_INTEGER, FMU_PARAMETER, start, lo, hi, CLOSED, "", desc, \
            offsetof(pam_config, solver.field)                                \
    }

/* defined without its length: if the rows are not PAM_NVARIABLES, this definition
 * conflicts with the declaration in pam_config.h and the build stops */
const fmu_var PAM_VARIABLES[] = {
    REAL(p_supply, VR_P_SUPPLY, FMU_INPUT, 0.5e6, 0.0, OPEN, INFINITY, "Pa",
         "compressor pressure, absolute (pS0)"),
    REAL(duty, VR_DUTY, FMU_INPUT, 0.5, 0.0, CLOSED, 1.0, "1",
         "PWM duty cycle, latched at each period start"),
    WHOLE(model, VR_MODEL, FMU_INTEGER, 1, 1, 2,
          "1 distributed (Model 1), 2 lumped bladder (Model 2)"),
    WHOLE(waveform, VR_WAVEFORM, FMU_INTEGER, 1, 1, 3,
          "valve outlet pressure: 1 square PWM, 2 sine (eq. 30), 3 direct"),
    WHOLE(friction, VR_FRICTION, FMU_INTEGER, 1, 1, 3,
          "1 constant lambda, 2 Reynolds-dependent, 3 that and the unsteady wall shear"),
    WHOLE(G_from_mL, VR_G_FROM_ML, FMU_BOOLEAN, 0, 0, 1,
          "bladder mean flow from the pipeline mass, as eq. 24 prints"),
    WHOLE(N_L, VR_N_L, FMU_INTEGER, 1, 1, PAM_MAX_SEGMENTS,
          "pipeline segments (1: the paper's Model 1 line)"),
    WHOLE(N_0, VR_N_0, FMU_INTEGER, 1, 1, PAM_MAX_SEGMENTS,
          "bladder segments (1: the paper's Model 1 bladder)"),
    WHOLE(capacitance, VR_CAPACITANCE, FMU_INTEGER, 1, 1, 3,
          "1 isothermal (the paper), 2 adiabatic small-signal, 3 heat exchange with the wall"),
    WHOLE(orifice_S, VR_ORIFICE_S, FMU_INTEGER, 1, 1, 2,
          "law of the supply orifice: 1 the paper's (d, zeta), 2 ISO 6358 (C_S, b_S)"),
    WHOLE(orifice_1, VR_ORIFICE_1, FMU_INTEGER, 1, 1, 2,
          "law of the PAM inlet orifice: 1 the paper's (d1, zeta1), 2 ISO 6358 (C_1, b_1)"),
    SOLVER(solver, method, VR_SOLVER, 1, 1, 2,
           "CVODE method: 1 BDF with Newton iteration, 2 Adams with fixed-point iteration"),
    SOLVER(max_order, max_order, VR_MAX_ORDER, 5, 1, 12,
           "CVODE's maximum method order (BDF at most 5, Adams at most 12)"),
    /* 100 kHz: far above any on-off valve, and keeps every PWM edge resolvable above
     * the 1e-9 s drift allowance of the event logic */
    REAL(n, VR_N, FMU_PARAMETER, 40.0, 0.0, OPEN, 1e5, "Hz", "PWM frequency"),
    REAL(L, VR_L, FMU_PARAMETER, 2.0, 0.0, OPEN, INFINITY, "m", "pipeline length"),
    REAL(D_L, VR_D_L, FMU_PARAMETER, 0.01, 0.0, OPEN, INFINITY, "m", "pipeline diameter"),
    REAL(d, VR_D, FMU_PARAMETER, 0.008, 0.0, OPEN, INFINITY, "m",
         "pipeline inlet orifice diameter"),
    REAL(zeta, VR_ZETA, FMU_PARAMETER, 25.0, 0.0, OPEN, INFINITY, "1",
         "pipeline inlet orifice resistance coefficient"),
    REAL(L0, VR_L0, FMU_PARAMETER, 2.0, 0.0, OPEN, INFINITY, "m", "bladder initial length"),
    REAL(D0, VR_D0, FMU_PARAMETER, 0.01, 0.0, OPEN, INFINITY, "m", "bladder diameter"),
    REAL(d1, VR_D1, FMU_PARAMETER, 0.008, 0.0, OPEN, INFINITY, "m", "PAM inlet orifice diameter"),
    REAL(zeta1, VR_ZETA1, FMU_PARAMETER, 25.0, 0.0, OPEN, INFINITY, "1",
         "PAM inlet orifice resistance coefficient"),
    REAL(R, VR_R, FMU_PARAMETER, 287.0, 0.0, OPEN, INFINITY, "J/(kg.K)", "gas constant"),
    REAL(k, VR_K, FMU_PARAMETER, 1.4, 1.0, CLOSED, INFINITY, "1", "polytropic coefficient"),
    REAL(T_S, VR_T_S, FMU_PARAMETER, 293.0, 0.0, OPEN, INFINITY, "K", "gas temperature"),
    REAL(c, VR_C, FMU_PARAMETER, 340.0, 0.0, OPEN, INFINITY, "m/s",
         "speed of sound of the wave-front delay (eqs. 4, 23)"),
    REAL(lambda, VR_LAMBDA, FMU_PARAMETER, 0.03, 0.0, CLOSED, INFINITY, "1",
         "air friction coefficient (constant friction)"),
    REAL(p_A, VR_P_A, FMU_PARAMETER, 0.098e6, 0.0, OPEN, INFINITY, "Pa",
         "atmospheric pressure, absolute"),
    REAL(p_init, VR_P_INIT, FMU_PARAMETER, 0.098e6, 0.0, OPEN, INFINITY, "Pa",
         "initial pressure of every volume"),
    REAL(mu, VR_MU, FMU_PARAMETER, 1.81e-5, 0.0, OPEN, INFINITY, "Pa.s",
         "dynamic viscosity of air (Reynolds friction)"),
    REAL(dp_reg, VR_DP_REG, FMU_PARAMETER, 100.0, 0.0, OPEN, INFINITY, "Pa",
         "orifice regularisation band (docs/model.md, section 4)"),
    REAL(lumped_factor, VR_LUMPED_FACTOR, FMU_PARAMETER, 1.0, 0.0, OPEN, INFINITY, "1",
         "factor on R*T_S/V0 in Model 2 (the printed eq. 28 has 2)"),
    REAL(Pr, VR_PR, FMU_PARAMETER, 0.71, 0.0, OPEN, INFINITY, "1",
         "Prandtl number of the gas (heat exchange with the wall)"),
    /* the defaults are the paper's default orifice, d = 8 mm, zeta = 25, converted:
     * C = (pi d^2/4)/(rho0 sqrt(zeta R T0)) and b = 0 give its forward flow exactly */
    REAL(C_S, VR_C_S, FMU_PARAMETER, 2.924796154456364e-08, 0.0, OPEN, INFINITY, "m3/(s.Pa)",
         "ISO 6358 sonic conductance of the supply orifice"),
    REAL(b_S, VR_B_S, FMU_PARAMETER, 0.0, 0.0, CLOSED, 0.99, "1",
         "ISO 6358 critical pressure ratio of the supply orifice"),
    REAL(C_1, VR_C_1, FMU_PARAMETER, 2.924796154456364e-08, 0.0, OPEN, INFINITY, "m3/(s.Pa)",
         "ISO 6358 sonic conductance of the PAM inlet orifice"),
    REAL(b_1, VR_B_1, FMU_PARAMETER, 0.0, 0.0, CLOSED, 0.99, "1",
         "ISO 6358 critical pressure ratio of the PAM inlet orifice"),
    REAL(t_open, VR_T_OPEN, FMU_PARAMETER, 0.0, 0.0, CLOSED, INFINITY, "s",
         "valve opening time: the supply passage opens linearly over it (square PWM)"),
    REAL(t_close, VR_T_CLOSE, FMU_PARAMETER, 0.0, 0.0, CLOSED, INFINITY, "s",
         "valve closing time: the supply passage closes linearly over it (square PWM)"),
};

const char *const PAM_OUTPUT_NAMES[PAM_NOUT] = {"p2", "F2", "pS", "p12", "p22", "p1",  "v",
                                                "v0", "mL", "m",  "G_S", "G_1", "m_in"};
