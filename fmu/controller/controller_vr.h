/* The value references of fmu/controller/modelDescription.xml, in one place: the table
 * of controller_variables.c takes each variable's from here, and a test
 * (tests/c_build/test_model_description.py) checks every reference, type, causality
 * and start value of the XML against that table. */
#ifndef CONTROLLER_VR_H
#define CONTROLLER_VR_H

enum {
    /* input */
    CONTROLLER_VR_X = 0,
    /* output and locals: CONTROLLER_VR_DUTY + CONTROLLER_OUT_* */
    CONTROLLER_VR_DUTY = 10,
    CONTROLLER_VR_E = 11,
    CONTROLLER_VR_INTEGRAL = 12,
    /* parameters */
    CONTROLLER_VR_X_TARGET = 200,
    CONTROLLER_VR_K_P = 201,
    CONTROLLER_VR_K_I = 202,
    CONTROLLER_VR_BAND = 203,
    CONTROLLER_VR_N = 204
};

#endif
