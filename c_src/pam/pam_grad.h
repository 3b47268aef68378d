/* Sparse gradients for the analytic Jacobian of the segmented lines: each intermediate
 * quantity (a node pressure, a segment's acceleration, a node's pressure rate) carries
 * its partial derivatives with respect to the state as a short list, so that the chain
 * rule is written once per quantity and not once per pair of states. */
#ifndef PAM_GRAD_H
#define PAM_GRAD_H

#include "pam_layout.h"

/* A node and its two segments with every memory term: a generous bound. */
#define PAM_GRAD_MAX 160

typedef struct {
    int n;
    int col[PAM_GRAD_MAX];
    double val[PAM_GRAD_MAX];
} pam_grad;

static inline void pam_grad_clear(pam_grad *g) { g->n = 0; }

/* g += value * e_col */
static inline void pam_grad_add(pam_grad *g, int col, double value)
{
    for (int i = 0; i < g->n; ++i) {
        if (g->col[i] == col) {
            g->val[i] += value;
            return;
        }
    }
    if (g->n < PAM_GRAD_MAX) {
        g->col[g->n] = col;
        g->val[g->n++] = value;
    }
}

/* g += a * x */
static inline void pam_grad_axpy(pam_grad *g, double a, const pam_grad *x)
{
    for (int i = 0; i < x->n; ++i) pam_grad_add(g, x->col[i], a * x->val[i]);
}

/* Adds g as row `row` of the Jacobian. */
static inline void pam_grad_emit(const pam_grad *g, int row, ode_jac_add add, void *ctx)
{
    for (int i = 0; i < g->n; ++i) add(ctx, row, g->col[i], g->val[i]);
}

#endif
