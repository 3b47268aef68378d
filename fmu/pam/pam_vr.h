/* The value references of modelDescription.xml, in one place: the table of
 * pam_variables.c takes each variable's from here, and a test
 * (tests/c_build/test_model_description.py) checks every reference, type, causality
 * and start value of the XML against that table. */
#ifndef PAM_VR_H
#define PAM_VR_H

enum {
    /* inputs */
    VR_P_SUPPLY = 0,
    VR_DUTY = 1,
    /* outputs and locals: VR_P2 + PAM_OUT_* */
    VR_P2 = 10,
    VR_F2 = 11,
    VR_PS = 12,
    VR_P12 = 13,
    VR_P22 = 14,
    VR_P1 = 15,
    VR_V = 16,
    VR_V0 = 17,
    VR_ML = 18,
    VR_M = 19,
    VR_G_S = 20,
    VR_G_1 = 21,
    VR_M_IN = 22,
    /* structural parameters (Integer enumerations, one Boolean) */
    VR_MODEL = 100,
    VR_WAVEFORM = 101,
    VR_FRICTION = 102,
    VR_G_FROM_ML = 103,
    VR_N_L = 104,
    VR_N_0 = 105,
    VR_CAPACITANCE = 106,
    VR_SOLVER = 107,
    VR_MAX_ORDER = 108,
    VR_ORIFICE_S = 109,
    VR_ORIFICE_1 = 110,
    /* Real parameters */
    VR_N = 200,
    VR_L = 201,
    VR_D_L = 202,
    VR_D = 203,
    VR_ZETA = 204,
    VR_L0 = 205,
    VR_D0 = 206,
    VR_D1 = 207,
    VR_ZETA1 = 208,
    VR_R = 209,
    VR_K = 210,
    VR_T_S = 211,
    VR_C = 212,
    VR_LAMBDA = 213,
    VR_P_A = 214,
    VR_P_INIT = 215,
    VR_MU = 216,
    VR_DP_REG = 217,
    VR_LUMPED_FACTOR = 218,
    VR_PR = 219,
    VR_C_S = 220,
    VR_B_S = 221,
    VR_C_1 = 222,
    VR_B_1 = 223,
    VR_T_OPEN = 224,
    VR_T_CLOSE = 225
};

#define VR_FIRST_COMPUTED VR_P2
#define VR_LAST_COMPUTED VR_M_IN

#endif
