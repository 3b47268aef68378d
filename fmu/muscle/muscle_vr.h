/* The value references of fmu/muscle/modelDescription.xml, in one place: the table of
 * muscle_variables.c takes each variable's from here, and a test
 * (tests/c_build/test_model_description.py) checks every reference, type, causality
 * and start value of the XML against that table. */
#ifndef MUSCLE_VR_H
#define MUSCLE_VR_H

enum {
    /* input */
    MUSCLE_VR_P = 0,
    /* outputs and locals: MUSCLE_VR_X + MUSCLE_OUT_* */
    MUSCLE_VR_X = 10,
    MUSCLE_VR_F = 11,
    MUSCLE_VR_V = 12,
    MUSCLE_VR_KAPPA = 13,
    MUSCLE_VR_F_STOP = 14,
    /* parameters */
    MUSCLE_VR_P_A = 200,
    MUSCLE_VR_L_N = 201,
    MUSCLE_VR_M = 202,
    MUSCLE_VR_C = 203,
    MUSCLE_VR_G = 204,
    MUSCLE_VR_X_START = 205,
    MUSCLE_VR_KAPPA_MAX = 206,
    MUSCLE_VR_D0 = 207,
    MUSCLE_VR_ALPHA0 = 208,
    MUSCLE_VR_EPSILON = 209,
    MUSCLE_VR_F_E0 = 210,
    MUSCLE_VR_F_E1 = 211,
    MUSCLE_VR_KAPPA_E = 212,
    MUSCLE_VR_K_STOP = 213,
    MUSCLE_VR_C_STOP = 214
};

#endif
