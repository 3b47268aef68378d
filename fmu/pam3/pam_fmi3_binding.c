/* pam3.fmu, the FMI 3.0 co-simulation FMU of pam: pam.fmu's unit (PAM_UNIT, the same
 * model and solver, the same table of variables) with what FMI 3.0 adds, bound to the
 * FMI 3.0 glue: the variables' FMI 3.0 types, N_L and N_0 as structural parameters, the
 * pressure and velocity profiles along pipeline and bladder as arrays that they size,
 * and the unit's next event for an early return.
 *
 * A <Dimension> can only be a structural parameter's value, never N + 1: each pressure
 * array holds the nodes 1..N of its line (node i ends segment i), and node 0 is the
 * scalar p12 (pipeline) or p1 (bladder), so that reading [p12, p_pipeline] gives all N_L
 * + 1 node pressures of the core's profile. Model 2's lumped bladder is one volume at one
 * pressure p with no gas velocity: p_bladder is p and v_bladder 0, N_0 (= 1) times. */
#include <math.h>
#include <stdlib.h>

#include "fmi3_unit.h"
#include "pam_config.h"
#include "pam_lines.h"
#include "pam_vr.h"

/* The variables that FMI 2.0 has no place for, numbered apart from pam_vr.h's. */
enum { VR3_TIME = 9, VR3_P_PIPELINE = 30, VR3_V_PIPELINE = 31, VR3_P_BLADDER = 32 };
enum { VR3_V_BLADDER = 33 };

static const unsigned STRUCTURAL[] = {VR_N_L, VR_N_0};
static const unsigned INT32[] = {VR_MAX_ORDER};

enum { A_P_PIPELINE, A_V_PIPELINE, A_P_BLADDER, A_V_BLADDER, NARRAYS };
static const fmi3_array ARRAYS[NARRAYS] = {
    [A_P_PIPELINE] = {"p_pipeline", VR3_P_PIPELINE, VR_N_L},
    [A_V_PIPELINE] = {"v_pipeline", VR3_V_PIPELINE, VR_N_L},
    [A_P_BLADDER] = {"p_bladder", VR3_P_BLADDER, VR_N_0},
    [A_V_BLADDER] = {"v_bladder", VR3_V_BLADDER, VR_N_0},
};
typedef char arrays_fit[NARRAYS <= FMI3_MAX_ARRAYS ? 1 : -1];

/* Segment velocities: a segmented line's own states; a one-cell line's v or v0; none in a
 * lumped volume. */
static void velocities(const pam_model *m, const double *y, const double *out, double *pipe,
                       double *bladder)
{
    const pam_params *p = m->par;
    const int lumped = p->model == PAM_MODEL_LUMPED;
    if (m->layout != &PAM_LAYOUT_LINES) {
        pipe[0] = out[PAM_OUT_V];
        for (int i = 0; i < p->N_0; ++i) bladder[i] = lumped ? 0.0 : out[PAM_OUT_V0];
        return;
    }
    const pam_system s = {p, &m->geo};
    pam_line pl, bl;
    pam_lines_of(s, &pl, &bl);
    for (int i = 1; i <= pl.N; ++i) pipe[i - 1] = y[pam_line_segment(&pl, i)];
    for (int i = 1; i <= p->N_0; ++i) bladder[i - 1] = bl.N ? y[pam_line_segment(&bl, i)] : 0.0;
}

static void arrays_of(const pam_model *m, double t, const double *y, double *const values[])
{
    const pam_params *p = m->par;
    const int lumped = p->model == PAM_MODEL_LUMPED;
    double pipe[PAM_MAX_SEGMENTS + 1], bladder[PAM_MAX_SEGMENTS + 1], out[PAM_NOUT];
    pam_model_profile(m, y, pipe, bladder);
    pam_model_outputs(m, t, y, out);
    for (int j = 1; j <= p->N_L; ++j) values[A_P_PIPELINE][j - 1] = pipe[j];
    for (int j = 1; j <= p->N_0; ++j) values[A_P_BLADDER][j - 1] = lumped ? bladder[0] : bladder[j];
    velocities(m, y, out, values[A_V_PIPELINE], values[A_V_BLADDER]);
}

static void read_arrays(const void *unit, const void *config, double t0, double *const values[])
{
    const pam_params *par = &((const pam_config *)config)->model;
    if (unit) {
        arrays_of(pam_unit_model(unit), PAM_UNIT.time(unit), pam_unit_state(unit), values);
        return;
    }
    /* before initialization ends: the initial state of the values set so far */
    pam_model start;
    double *y0 = pam_model_start(&start, par, t0);
    if (!y0) { /* out of memory: nothing to show but that the values are unknown */
        for (int k = 0; k < NARRAYS; ++k)
            for (int i = 0, n = k < A_P_BLADDER ? par->N_L : par->N_0; i < n; ++i)
                values[k][i] = NAN;
        return;
    }
    arrays_of(&start, t0, y0, values);
    free(y0);
}

static double next_event(const void *unit)
{
    /* the law of the interval that starts now, as the solver will decide it when the
     * step starts: at a period's start the model still holds the period that ends */
    pam_model starting = *pam_unit_model(unit);
    const double t = PAM_UNIT.time(unit);
    pam_model_enter_interval(&starting, t);
    return pam_model_next_event(&starting, t);
}

static const fmi3_unit_class PAM3_UNIT = {&PAM_UNIT, "{56c23189-4105-42e9-8b23-c7ffb2d21c6d}",
                                          VR3_TIME,  STRUCTURAL,
                                          2,         INT32,
                                          1,         ARRAYS,
                                          NARRAYS,   read_arrays,
                                          next_event};

const fmi3_unit_class *fmi3_unit(void) { return &PAM3_UNIT; }
