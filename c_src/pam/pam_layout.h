/* One state layout of the model: the paper's one-cell Model 1 (pam_model1.c), its
 * Model 2 (pam_model2.c), and lines of N segments (pam_lines.c). Each knows its state
 * vector and equations; the valve and the start-up rule reach it as a pam_drive, so
 * that no layout calls back into the model that dispatches to it. */
#ifndef PAM_LAYOUT_H
#define PAM_LAYOUT_H

#include "ode_system.h"
#include "pam_geometry.h"
#include "pam_params.h"

/* The boundary conditions of one instant, from pam_model: the valve outlet pressure
 * and the start-up rule of eqs. 4 and 23 (the far-end pressures held at their initial
 * value until the wave front arrives). */
typedef struct {
    double pS;   /* the valve's outlet pressure: p_A + area*(p_supply - p_A) for a square valve */
    double area; /* the supply passage's opening, 0..1; the exhaust's is 1 - area */
    int p22_frozen, p2_frozen;
} pam_drive;

/* Computed variables, in the order of pam_vr.h's block of outputs and locals. */
enum {
    PAM_OUT_P2,
    PAM_OUT_F2,
    PAM_OUT_PS,
    PAM_OUT_P12,
    PAM_OUT_P22,
    PAM_OUT_P1,
    PAM_OUT_V,
    PAM_OUT_V0,
    PAM_OUT_ML,
    PAM_OUT_M,
    PAM_OUT_GS,
    PAM_OUT_G1,
    PAM_OUT_MIN,
    PAM_NOUT
};

/* What a state component measures: it sets the absolute tolerance. */
enum { PAM_NOMINAL_PRESSURE, PAM_NOMINAL_VELOCITY, PAM_NOMINAL_MASS };

typedef struct {
    const pam_params *par;
    const pam_geometry *geo;
} pam_system;

typedef struct pam_layout {
    const char *name;
    /* half-bandwidth of a banded Jacobian, 0 for a dense one */
    int (*bandwidth)(const pam_params *par);
    int startup_rule; /* 1 if the layout follows eqs. 4 and 23 (one-cell lines) */
    int (*nstates)(const pam_params *par);
    void (*initial_state)(pam_system s, double *y0);
    /* nominal magnitude of each component of a state that starts at y0 */
    void (*nominals)(pam_system s, const double *y0, double *nominal);
    /* ydot = f(y): 0, or 1 if y is not physical (a recoverable failure: the solver
     * retries with a smaller step) */
    int (*rhs)(pam_system s, const pam_drive *d, const double *y, double *ydot);
    void (*jacobian)(pam_system s, const pam_drive *d, const double *y, ode_jac_add add, void *ctx);
    /* every PAM_OUT_* but pS and F2, which pam_model adds */
    void (*outputs)(pam_system s, const pam_drive *d, const double *y, double *out);
    /* node pressures: pipeline N_L + 1 values, bladder N_0 + 1 (a lumped bladder: 1) */
    void (*profile)(pam_system s, const double *y, double *pipeline, double *bladder);
} pam_layout;

extern const pam_layout PAM_LAYOUT_MODEL1, PAM_LAYOUT_MODEL2, PAM_LAYOUT_LINES;

/* The layout the parameters call for: lines when N_L or N_0 exceeds 1, else the
 * paper's one-cell Model 1 or Model 2. */
const pam_layout *pam_layout_for(const pam_params *par);

/* The flow through the supply orifice into a line whose inlet pressure is p_in (eq. 21):
 * from pS, or, while the valve switches, through its supply and exhaust passages in
 * proportion to their opening. Its derivative with respect to p_in in *d_pin. */
double pam_supply_flow(pam_system s, const pam_drive *d, double p_in, double *d_pin);

/* The flow from the pipeline's end into the bladder (eqs. 22, 27, 29), and its
 * partial derivatives. */
double pam_inlet_flow(pam_system s, double p_end, double p_bladder, double *d_end,
                      double *d_bladder);

/* The bandwidth of a layout whose Jacobian is dense: 0 for every parameter set. */
int pam_layout_dense(const pam_params *par);

/* Every component finite, and the listed ones (pressures, masses) positive. */
int pam_layout_physical(const double *y, int n, const int *positive, int npositive);

#endif
