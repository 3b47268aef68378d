/* The analytic Jacobian of the segmented lines (pam_lines.c), differentiating the same
 * formulas through sparse gradients (pam_grad.h): a node's pressure, a segment's flow
 * and acceleration, a node's rate of q, and from these every row. Rows of q and m_in are
 * exact linear combinations of the flows' gradients, which keeps the linear mass
 * invariant to round-off in the Newton iterations. */
#include "pam_grad.h"
#include "pam_lines.h"

static double pressure_grad(pam_system s, const pam_line *g, const double *y, int j, pam_grad *gp)
{
    const int k0 = pam_line_node(g, j);
    double a;
    const double p = pam_node_pressure(s, g, y, j, &a);
    pam_grad_clear(gp);
    pam_grad_add(gp, k0, g->nt ? a : 1.0);
    for (int k = 1; k <= g->nt; ++k) pam_grad_add(gp, k0 + k, y[k0] / s.par->T_S);
    return p;
}

/* Segment i: its terms, and the gradients of its flow G and acceleration dv/dt. */
static void segment_grad(pam_system s, const pam_line *g, const double *y, int i, pam_segment *seg,
                         pam_grad *gG, pam_grad *gdv)
{
    pam_grad gl, gr;
    const double pl = pressure_grad(s, g, y, i - 1, &gl);
    const double pr = pressure_grad(s, g, y, i, &gr);
    pam_segment_terms(s, g, y, i, pl, pr, seg);
    const int kl = pam_line_node(g, i - 1), kr = pam_line_node(g, i), kv = pam_line_segment(g, i);
    pam_grad_clear(gdv);
    pam_grad_axpy(gdv, seg->dv_dpl, &gl);
    pam_grad_axpy(gdv, seg->dv_dpr, &gr);
    pam_grad_add(gdv, kl, seg->dv_dm * seg->dm_dq);
    pam_grad_add(gdv, kr, seg->dv_dm * seg->dm_dq);
    pam_grad_add(gdv, kv, seg->dv_dv);
    for (int k = 0; k < g->nf; ++k) pam_grad_add(gdv, kv + 1 + k, seg->dv_dy[k]);
    pam_grad_clear(gG);
    pam_grad_add(gG, kv, seg->G_dv);
    pam_grad_add(gG, kl, seg->G_dm * seg->dm_dq);
    pam_grad_add(gG, kr, seg->G_dm * seg->dm_dq);
}

typedef struct {
    const pam_line *pipe, *bladder;
    pam_line_flows flows;
    pam_grad G_S, G_1; /* the orifice flows' gradients */
} orifices;

static void orifice_grads(pam_system s, const pam_drive *d, const double *y, orifices *o)
{
    pam_grad in, end, bl;
    const double p_in = pressure_grad(s, o->pipe, y, 0, &in);
    const double p_end = pressure_grad(s, o->pipe, y, o->pipe->N, &end);
    const double p_bl = pressure_grad(s, o->bladder, y, 0, &bl);
    pam_lines_flows(s, d, p_in, p_end, p_bl, &o->flows);
    pam_grad_clear(&o->G_S);
    pam_grad_axpy(&o->G_S, o->flows.S_b, &in);
    pam_grad_clear(&o->G_1);
    pam_grad_axpy(&o->G_1, o->flows.G1_a, &end);
    pam_grad_axpy(&o->G_1, o->flows.G1_b, &bl);
}

/* dq_j/dt and its gradient: the net inflow of node j of line g times its coefficient. */
static double qdot_grad(pam_system s, const orifices *o, const pam_line *g, const double *y, int j,
                        pam_grad *gq)
{
    const double c = pam_line_coefficient(g, j);
    double net = 0.0;
    pam_segment seg;
    pam_grad gG, gdv;
    pam_grad_clear(gq);
    if (j > 0) {
        segment_grad(s, g, y, j, &seg, &gG, &gdv);
        net += seg.G;
        pam_grad_axpy(gq, c, &gG);
    }
    if (j < g->N) {
        segment_grad(s, g, y, j + 1, &seg, &gG, &gdv);
        net -= seg.G;
        pam_grad_axpy(gq, -c, &gG);
    }
    if (g == o->pipe && j == 0) net += o->flows.G_S, pam_grad_axpy(gq, c, &o->G_S);
    if (g == o->pipe && j == g->N) net -= o->flows.G_1, pam_grad_axpy(gq, -c, &o->G_1);
    if (g == o->bladder && j == 0) net += o->flows.G_1, pam_grad_axpy(gq, c, &o->G_1);
    return c * net;
}

/* The heat rows of node j: pam_node_heat's formulas, differentiated. */
static void heat_rows(pam_system s, const pam_line *g, const double *y, int j, double q_dot,
                      const pam_grad *gq, ode_jac_add add, void *ctx)
{
    const pam_kernel *K = PAM_HEAT_KERNEL;
    const pam_node_memory m = pam_node_memory_at(s, g, y, j);
    const int k0 = m.k0;
    const double q = m.q, T = m.T, e = m.e, a = m.a, pj = m.p, scale = m.scale, S = m.S;
    pam_grad gS, ga, gp, gNu, gth, gpd, gc;
    pam_grad_clear(&gS), pam_grad_clear(&ga), pam_grad_clear(&gp);
    pam_grad_add(&gS, k0, -S / q);
    pam_grad_add(&gp, k0, a);
    for (int k = 0; k < g->nt; ++k) {
        pam_grad_add(&gS, k0 + 1 + k, K->rate[k] * scale);
        pam_grad_add(&ga, k0 + 1 + k, 1.0 / T);
        pam_grad_add(&gp, k0 + 1 + k, q / T);
    }
    /* dtheta/dt = Nu/D, Nu = -S + e T q_dot/q, D = 1 - e/a */
    const double Nu = -S + e * (T / q) * q_dot, D = 1.0 - e / a, th = Nu / D;
    pam_grad_clear(&gNu);
    pam_grad_axpy(&gNu, -1.0, &gS);
    pam_grad_axpy(&gNu, e * T / q, gq);
    pam_grad_add(&gNu, k0, -e * T * q_dot / (q * q));
    pam_grad_clear(&gth);
    pam_grad_axpy(&gth, 1.0 / D, &gNu);
    pam_grad_axpy(&gth, -Nu / (D * D) * e / (a * a), &ga); /* dD = e/a^2 da */
    /* dp/dt = a q_dot + (q/T) dtheta/dt */
    const double p_dot = a * q_dot + (q / T) * th;
    pam_grad_clear(&gpd);
    pam_grad_axpy(&gpd, q_dot, &ga);
    pam_grad_axpy(&gpd, a, gq);
    pam_grad_add(&gpd, k0, th / T);
    pam_grad_axpy(&gpd, q / T, &gth);
    /* c = e T/p */
    const double c = e * T / pj;
    pam_grad_clear(&gc);
    pam_grad_axpy(&gc, -c / pj, &gp);
    for (int k = 0; k < g->nt; ++k) {
        const int row = k0 + 1 + k;
        const double rk = K->rate[k] * scale, theta_k = y[row];
        pam_grad r;
        pam_grad_clear(&r);
        pam_grad_add(&r, row, -rk);
        pam_grad_add(&r, k0, rk * theta_k / q); /* d(rate)/dq = -rate/q */
        pam_grad_axpy(&r, K->weight[k] * p_dot, &gc);
        pam_grad_axpy(&r, K->weight[k] * c, &gpd);
        pam_grad_emit(&r, row, add, ctx);
    }
}

static void line_rows(pam_system s, const orifices *o, const pam_line *g, const double *y,
                      ode_jac_add add, void *ctx)
{
    for (int i = 1; i <= g->N; ++i) {
        pam_segment seg;
        pam_grad gG, gdv;
        segment_grad(s, g, y, i, &seg, &gG, &gdv);
        const int kl = pam_line_node(g, i - 1), kr = pam_line_node(g, i),
                  kv = pam_line_segment(g, i);
        pam_grad_emit(&gdv, kv, add, ctx);
        for (int k = 0; k < g->nf; ++k) { /* dy/dt = -rate y + dv/dt */
            const int row = kv + 1 + k;
            pam_grad r = gdv;
            pam_grad_add(&r, row, -seg.rate[k]);
            pam_grad_add(&r, kl, -y[row] * seg.rate_dm[k] * seg.dm_dq);
            pam_grad_add(&r, kr, -y[row] * seg.rate_dm[k] * seg.dm_dq);
            pam_grad_add(&r, kv, -y[row] * seg.rate_dv[k]);
            pam_grad_emit(&r, row, add, ctx);
        }
    }
    for (int j = 0; j <= g->N; ++j) {
        pam_grad gq;
        const double q_dot = qdot_grad(s, o, g, y, j, &gq);
        pam_grad_emit(&gq, pam_line_node(g, j), add, ctx);
        if (g->nt) heat_rows(s, g, y, j, q_dot, &gq, add, ctx);
    }
}

void pam_lines_jacobian(pam_system s, const pam_drive *d, const double *y, ode_jac_add add,
                        void *ctx)
{
    pam_line pipe, bl;
    pam_lines_of(s, &pipe, &bl);
    orifices o;
    o.pipe = &pipe;
    o.bladder = &bl;
    orifice_grads(s, d, y, &o);
    pam_grad_emit(&o.G_S, 0, add, ctx); /* dm_in/dt = G_S */
    line_rows(s, &o, &pipe, y, add, ctx);
    line_rows(s, &o, &bl, y, add, ctx);
}
