/* Lines of N segments (docs/model.md, section 13): the staggered finite-volume
 * generalisation of Model 1 that converges to the 1-D gas-dynamics equations as N
 * grows, with the memory of the wall as options: unsteady friction (friction = 3) and
 * heat exchange with the wall (capacitance = 3). The state layout is in pam_lines.h,
 * the Jacobian in pam_lines_jacobian.c. */
#include "pam_lines.h"

#include <math.h>

static int lumped(const pam_params *p) { return p->model == PAM_MODEL_LUMPED; }
static int shear_terms(const pam_params *p)
{
    return p->friction == PAM_FRICTION_UNSTEADY ? pam_shear_terms() : 0;
}
static int heat_terms(const pam_params *p)
{
    return p->capacitance == PAM_CAPACITANCE_HEAT ? pam_heat_terms() : 0;
}

static int line_states(const pam_line *g) { return g->N * g->stride + 1 + g->nt; }

static pam_line make_line(pam_system s, int base, int N, double Lx, double Dx, double fx, double Vx,
                          int nf)
{
    const pam_params *p = s.par;
    pam_line g = {base, N, Lx, Dx, fx, Vx, heat_terms(p), nf, 0, 0.0, 0.0};
    g.stride = 2 + g.nt + g.nf;
    /* continuity dq/dt = cap*R*T_S/V_j * (inflow - outflow): the end nodes hold half a
     * segment; a lumped volume holds all of it, with Model 2's lumped_factor (eq. 28,
     * reading 4) */
    const double cap = p->capacitance == PAM_CAPACITANCE_ADIABATIC ? p->k : 1.0;
    if (N == 0) {
        g.coefficient_end = cap * p->lumped_factor * s.geo->RT / Vx;
    } else {
        g.coefficient_end = cap * s.geo->RT / (Vx / (2.0 * N));
        g.coefficient_inner = cap * s.geo->RT / (Vx / N);
    }
    return g;
}

void pam_lines_of(pam_system s, pam_line *pipe, pam_line *bladder)
{
    const pam_params *p = s.par;
    const pam_geometry *geo = s.geo;
    *pipe = make_line(s, 1, p->N_L, p->L, p->D_L, geo->fL, geo->VL, shear_terms(p));
    const int base = 1 + line_states(pipe);
    *bladder = lumped(p)
                   ? make_line(s, base, 0, p->L0, p->D0, geo->f0, geo->V0, 0)
                   : make_line(s, base, p->N_0, p->L0, p->D0, geo->f0, geo->V0, shear_terms(p));
}

static int nstates(const pam_params *par)
{
    /* the counts alone, without the geometry */
    const int nt = heat_terms(par), nf = shear_terms(par), stride = 2 + nt + nf;
    const int pipe = par->N_L * stride + 1 + nt;
    const int bladder = lumped(par) ? 1 + nt : par->N_0 * stride + 1 + nt;
    return 1 + pipe + bladder;
}

static int bandwidth(const pam_params *par)
{
    /* a node's q reaches the next node's q through the segment masses (one stride), and
     * its heat states reach one stride plus theirs further */
    return 2 + 2 * heat_terms(par) + shear_terms(par);
}

static void initial_state(pam_system s, double *y0)
{
    pam_line lines[2];
    pam_lines_of(s, &lines[0], &lines[1]);
    const int n = nstates(s.par);
    for (int i = 0; i < n; ++i) y0[i] = 0.0; /* m_in, velocities, memories */
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j <= lines[k].N; ++j) y0[pam_line_node(&lines[k], j)] = s.par->p_init;
}

static void nominals(pam_system s, const double *y0, double *nominal)
{
    pam_line lines[2];
    (void)y0;
    pam_lines_of(s, &lines[0], &lines[1]);
    const int n = nstates(s.par);
    /* m_in starts at 0: the scale of the mass it measures is the gas already there;
     * velocities and shear memories in m/s, heat memories in kelvin */
    nominal[0] = s.geo->mL_start + s.geo->m_start;
    for (int i = 1; i < n; ++i) nominal[i] = 1.0;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j <= lines[k].N; ++j) nominal[pam_line_node(&lines[k], j)] = 1e5;
}

void pam_lines_flows(pam_system s, const pam_drive *d, double p_in, double p_end, double p_bl,
                     pam_line_flows *f)
{
    f->G_S = pam_supply_flow(s, d, p_in, &f->S_b);
    f->G_1 = pam_inlet_flow(s, p_end, p_bl, &f->G1_a, &f->G1_b);
}

double pam_node_heat(pam_system s, const pam_line *g, const double *y, int j, double q_dot,
                     double *theta_dot)
{
    const pam_kernel *K = PAM_HEAT_KERNEL;
    const pam_node_memory m = pam_node_memory_at(s, g, y, j);
    /* the sum of the heat states' equations, solved with p = q a for dtheta/dt */
    const double theta_sum_dot = (-m.S + m.e * (m.T / m.q) * q_dot) / (1.0 - m.e / m.a);
    const double p_dot = m.a * q_dot + (m.q / m.T) * theta_sum_dot;
    const double c = m.e * m.T / m.p;
    for (int k = 0; k < g->nt; ++k)
        theta_dot[k] = -K->rate[k] * m.scale * y[m.k0 + 1 + k] + K->weight[k] * c * p_dot;
    return p_dot;
}

static int physical(pam_system s, const double *y)
{
    pam_line lines[2];
    pam_lines_of(s, &lines[0], &lines[1]);
    const int n = nstates(s.par);
    for (int i = 0; i < n; ++i)
        if (!isfinite(y[i])) return 0;
    for (int k = 0; k < 2; ++k) {
        for (int j = 0; j <= lines[k].N; ++j) {
            double a;
            if (!(y[pam_line_node(&lines[k], j)] > 0.0)) return 0;
            if (!(pam_node_pressure(s, &lines[k], y, j, &a) > 0.0) || !(a > 0.0)) return 0;
        }
    }
    return 1;
}

/* Momentum of every segment, continuity at every node (its flow terms one by one),
 * and the shear memories. */
static void line_rhs(pam_system s, const pam_line *g, const double *y, const double *pressure,
                     double *ydot)
{
    for (int i = 1; i <= g->N; ++i) {
        pam_segment seg;
        pam_segment_terms(s, g, y, i, pressure[i - 1], pressure[i], &seg);
        const int kv = pam_line_segment(g, i);
        ydot[kv] = seg.dv;
        for (int k = 0; k < g->nf; ++k) ydot[kv + 1 + k] = -seg.rate[k] * y[kv + 1 + k] + seg.dv;
        ydot[pam_line_node(g, i - 1)] -= pam_line_coefficient(g, i - 1) * seg.G;
        ydot[pam_line_node(g, i)] += pam_line_coefficient(g, i) * seg.G;
    }
}

static void pressures(pam_system s, const pam_line *g, const double *y, double *out)
{
    double a;
    for (int j = 0; j <= g->N; ++j) out[j] = pam_node_pressure(s, g, y, j, &a);
}

static int rhs(pam_system s, const pam_drive *d, const double *y, double *ydot)
{
    pam_line pipe, bl;
    double p_pipe[PAM_MAX_SEGMENTS + 1], p_bl[PAM_MAX_SEGMENTS + 1];
    if (!physical(s, y)) return 1;
    pam_lines_of(s, &pipe, &bl);
    pressures(s, &pipe, y, p_pipe);
    pressures(s, &bl, y, p_bl);
    pam_line_flows f;
    pam_lines_flows(s, d, p_pipe[0], p_pipe[pipe.N], p_bl[0], &f);
    const int n = nstates(s.par), end = pam_line_node(&pipe, pipe.N), inlet = pam_line_node(&bl, 0);
    for (int i = 0; i < n; ++i) ydot[i] = 0.0;
    ydot[0] = f.G_S; /* dm_in/dt */
    ydot[pipe.base] = pam_line_coefficient(&pipe, 0) * f.G_S;
    ydot[end] = -pam_line_coefficient(&pipe, pipe.N) * f.G_1;
    line_rhs(s, &pipe, y, p_pipe, ydot);
    ydot[inlet] = pam_line_coefficient(&bl, 0) * f.G_1;
    line_rhs(s, &bl, y, p_bl, ydot);
    if (pipe.nt) {
        const pam_line *lines[2] = {&pipe, &bl};
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j <= lines[k]->N; ++j) {
                const int node = pam_line_node(lines[k], j);
                pam_node_heat(s, lines[k], y, j, ydot[node], ydot + node + 1);
            }
    }
    return 0;
}

static double line_mass(pam_system s, const pam_line *g, const double *y)
{
    if (g->N == 0) { /* Model 2: the mass grows by G_1 while q grows by lumped_factor*R*T_S/V0 */
        const pam_params *p = s.par;
        return (p->p_init + (y[g->base] - p->p_init) / p->lumped_factor) * g->Vx / s.geo->RT;
    }
    double sum = 0.0;
    for (int j = 0; j <= g->N; ++j) {
        const double half = (j == 0 || j == g->N) ? 2.0 : 1.0;
        sum += y[pam_line_node(g, j)] * (g->Vx / (half * g->N));
    }
    return sum / s.geo->RT;
}

static void outputs(pam_system s, const pam_drive *d, const double *y, double *out)
{
    pam_line pipe, bl;
    double a;
    pam_lines_of(s, &pipe, &bl);
    const double p_in = pam_node_pressure(s, &pipe, y, 0, &a);
    const double p_end = pam_node_pressure(s, &pipe, y, pipe.N, &a);
    const double p_bl = pam_node_pressure(s, &bl, y, 0, &a);
    pam_line_flows f;
    pam_lines_flows(s, d, p_in, p_end, p_bl, &f);
    out[PAM_OUT_P12] = p_in;
    out[PAM_OUT_P22] = p_end;
    out[PAM_OUT_V] = y[pam_line_segment(&pipe, 1)];
    out[PAM_OUT_ML] = line_mass(s, &pipe, y);
    out[PAM_OUT_P1] = p_bl;
    out[PAM_OUT_P2] = pam_node_pressure(s, &bl, y, bl.N, &a);
    out[PAM_OUT_V0] = bl.N ? y[pam_line_segment(&bl, 1)] : 0.0;
    out[PAM_OUT_M] = line_mass(s, &bl, y);
    out[PAM_OUT_GS] = f.G_S;
    out[PAM_OUT_G1] = f.G_1;
    out[PAM_OUT_MIN] = y[0];
}

static void profile(pam_system s, const double *y, double *pipe_p, double *bladder_p)
{
    pam_line pipe, bl;
    pam_lines_of(s, &pipe, &bl);
    pressures(s, &pipe, y, pipe_p);
    pressures(s, &bl, y, bladder_p);
}

const pam_layout PAM_LAYOUT_LINES = {
    "lines of N segments", bandwidth, 0,      nstates, initial_state, nominals, rhs,
    pam_lines_jacobian,    outputs,   profile};
