/* The internals of the segmented-line layout (docs/model.md, section 13), shared by its
 * right-hand side (pam_lines.c) and its Jacobian (pam_lines_jacobian.c).
 *
 * A line of N segments has N + 1 nodes and N segments, interleaved so that the Jacobian
 * is banded: node j holds q_j (the pressure the node's gas would have at T_S, i.e. its
 * density times R*T_S, so that mass is linear in the states and is conserved to
 * round-off) followed by its heat-memory states (capacitance = 3); segment i holds its
 * velocity v_i followed by its shear-memory states (friction = 3). The state vector is
 * [m_in, pipeline line, bladder line], and Model 2's lumped bladder is a line of no
 * segments: one node. The node's pressure is p_j = q_j (1 + theta_j/T_S), theta_j the
 * sum of its heat states (the mean temperature excess over T_S); without heat memory
 * p_j = q_j. */
#ifndef PAM_LINES_H
#define PAM_LINES_H

#include <math.h>

#include "pam_flow_laws.h"
#include "pam_layout.h"
#include "pam_wall.h"

typedef struct {
    int base, N;                               /* first state, segments (0: a lumped volume) */
    double Lx, Dx, fx, Vx;                     /* length, diameter, area, volume */
    int nt, nf, stride;                        /* heat and shear terms; states per node + segment */
    double coefficient_end, coefficient_inner; /* dq/dt per net inflow at the nodes */
} pam_line;

static inline int pam_line_node(const pam_line *g, int j) { return g->base + j * g->stride; }
static inline int pam_line_segment(const pam_line *g, int i)
{
    return g->base + (i - 1) * g->stride + 1 + g->nt;
}
static inline double pam_line_coefficient(const pam_line *g, int j)
{
    return (j == 0 || j == g->N) ? g->coefficient_end : g->coefficient_inner;
}

/* The two lines of a system: the pipeline, and the bladder (segmented or lumped). */
void pam_lines_of(pam_system s, pam_line *pipe, pam_line *bladder);

/* A node's pressure p = q (1 + theta/T_S) and its factor a = 1 + theta/T_S. */
static inline double pam_node_pressure(pam_system s, const pam_line *g, const double *y, int j,
                                       double *a)
{
    const int k0 = pam_line_node(g, j);
    double theta = 0.0;
    for (int k = 1; k <= g->nt; ++k) theta += y[k0 + k];
    *a = 1.0 + theta / s.par->T_S;
    return g->nt ? y[k0] * *a : y[k0];
}

/* Segment i of a line, between nodes of pressures pl, pr: its gas mass
 * m = (q_l + q_r)/2 * (Vx/N)/(R*T_S), its momentum m dv/dt = fx (pl - pr - pFR - pU) with
 * the quasi-steady loss pFR and the unsteady one pU, its mass flow G = m v/(Lx/N), the
 * rates of its shear-memory states, and the partial derivatives the Jacobian needs.
 * Inlined, so that the right-hand side, which uses dv, G and the rates only, costs no
 * more than they do. */
typedef struct {
    double dv, G, mass, dm_dq;
    double dv_dpl, dv_dpr, dv_dm, dv_dv, G_dv, G_dm;
    double dv_dy[PAM_KERNEL_MAX_TERMS], rate[PAM_KERNEL_MAX_TERMS];
    double rate_dm[PAM_KERNEL_MAX_TERMS], rate_dv[PAM_KERNEL_MAX_TERMS];
} pam_segment;

static inline void pam_segment_terms(pam_system s, const pam_line *g, const double *y, int i,
                                     double pl, double pr, pam_segment *seg)
{
    const pam_params *p = s.par;
    const double dx = g->Lx / g->N, Vs = g->Vx / g->N;
    const int kv = pam_line_segment(g, i);
    const double ql = y[pam_line_node(g, i - 1)], qr = y[pam_line_node(g, i)], v = y[kv];
    const double mass = 0.5 * (ql + qr) * Vs / s.geo->RT;
    double F_v, F_m;
    const double F = pam_friction_loss_d(p->friction != PAM_FRICTION_CONSTANT, p->lambda, p->mu, dx,
                                         g->Dx, Vs, mass, v, &F_v, &F_m);
    double loss = pl - pr - F, loss_dm = -F_m, loss_dv = -F_v;
    if (g->nf) {
        /* Zielke / Vardy-Brown: pU = 16 mu dx/D^2 * sum weight_k y_k, the rates scaled
         * by nu/R^2 with nu = mu/rho of the segment's gas */
        const double rho = mass / Vs, R = 0.5 * g->Dx, Ku = 16.0 * p->mu * dx / (g->Dx * g->Dx);
        const double Re = rho * fabs(v) * g->Dx / p->mu;
        const double Re_dm = fabs(v) * g->Dx / (p->mu * Vs),
                     Re_dv = (v < 0 ? -rho : rho) * g->Dx / p->mu;
        const double nu_R2 = p->mu / (rho * R * R);
        pam_shear_memory mem;
        pam_shear_memory_at(Re, &mem);
        double pU = 0.0, pU_Re = 0.0;
        for (int k = 0; k < g->nf; ++k) {
            const double yk = y[kv + 1 + k];
            pU += mem.weight[k] * yk;
            pU_Re += mem.weight_Re[k] * yk;
            seg->dv_dy[k] = -g->fx * Ku * mem.weight[k] / mass;
            seg->rate[k] = nu_R2 * (mem.rate[k] + mem.shift);
            seg->rate_dm[k] = -seg->rate[k] / mass + nu_R2 * mem.shift_Re * Re_dm;
            seg->rate_dv[k] = nu_R2 * mem.shift_Re * Re_dv;
        }
        loss -= Ku * pU;
        loss_dm -= Ku * pU_Re * Re_dm;
        loss_dv -= Ku * pU_Re * Re_dv;
    }
    seg->mass = mass;
    seg->dm_dq = 0.5 * Vs / s.geo->RT;
    seg->dv = g->fx * loss / mass;
    seg->G = mass * v / dx;
    seg->dv_dpl = g->fx / mass;
    seg->dv_dpr = -g->fx / mass;
    seg->dv_dm = (g->fx * loss_dm - seg->dv) / mass;
    seg->dv_dv = g->fx * loss_dv / mass;
    seg->G_dv = mass / dx;
    seg->G_dm = v / dx;
}

/* The quantities of a node's heat memory: its q, pressure p = q a, e = (k-1)/k, the
 * scale alpha/R^2 of the kernel's rates (alpha = nu/Pr, nu = mu/rho, rho = q/(R*T_S)),
 * and S = sum of rate_k * scale * theta_k. */
typedef struct {
    int k0;
    double q, T, e, a, p, scale, S;
} pam_node_memory;

static inline pam_node_memory pam_node_memory_at(pam_system s, const pam_line *g, const double *y,
                                                 int j)
{
    const pam_params *p = s.par;
    pam_node_memory m;
    m.k0 = pam_line_node(g, j);
    m.q = y[m.k0];
    m.T = p->T_S;
    m.e = (p->k - 1.0) / p->k;
    m.p = pam_node_pressure(s, g, y, j, &m.a);
    const double R = 0.5 * g->Dx;
    m.scale = p->mu * s.geo->RT / (m.q * p->Pr * R * R);
    m.S = 0.0;
    for (int k = 0; k < g->nt; ++k) m.S += PAM_HEAT_KERNEL->rate[k] * m.scale * y[m.k0 + 1 + k];
    return m;
}

/* The heat memory of a node whose q changes at the rate q_dot: the rates of its heat
 * states into theta_dot (nt values), and the node pressure's rate. The Jacobian's
 * version (pam_lines_jacobian.c) differentiates these same formulas. */
double pam_node_heat(pam_system s, const pam_line *g, const double *y, int j, double q_dot,
                     double *theta_dot);

/* The flow through the inlet orifice and the one into the bladder (eqs. 21, 22) at the
 * lines' end pressures. */
typedef struct {
    double G_S, G_1, S_b, G1_a, G1_b;
} pam_line_flows;

void pam_lines_flows(pam_system s, const pam_drive *d, double p_in, double p_end, double p_bl,
                     pam_line_flows *f);

void pam_lines_jacobian(pam_system s, const pam_drive *d, const double *y, ode_jac_add add,
                        void *ctx);

#endif
