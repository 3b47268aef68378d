/* The two dissipative laws of the model: the orifice flow (docs/model.md, section 4) and the
 * pipe friction (section 9). Pure functions of pressures and flow state. */
#ifndef PAM_FLOW_LAWS_H
#define PAM_FLOW_LAWS_H

/* Mass flow from side a to side b, eqs. 21, 22, 27, 29, with the regularised square
 * root of section 4, and its partial derivatives with respect to pa and pb.
 * beta = A/sqrt(zeta*R*T_S). Requires pa, pb > 0. */
double pam_orifice_flow_d(double pa, double pb, double beta, double k, double dp_reg,
                          double *dQ_dpa, double *dQ_dpb);

/* ISO 6358 flow from side a to side b through an orifice of sonic conductance C and
 * critical pressure ratio b, as valve datasheets state them: with K = C*rho0*sqrt(T0/T)
 * (rho0 = 1.185 kg/m3 and T0 = 293.15 K, the standard reference atmosphere),
 * Q = K*p_up for p_down/p_up <= b (choked), Q = K*p_up*sqrt(1 - ((r - b)/(1 - b))^2)
 * above, r = p_down/p_up, and the opposite flow when pb > pa. The square root is
 * regularised within dp_reg of equal pressures as the paper's law is, and gives the
 * partial derivatives. */
double pam_iso6358_flow_d(double pa, double pb, double K, double b, double dp_reg, double *dQ_dpa,
                          double *dQ_dpb);

/* ISO 6358's reference atmosphere, from which pam_geometry.c makes an orifice's
 * K = C*rho0*sqrt(T0/T_S). */
#define PAM_ISO_RHO0 1.185
#define PAM_ISO_T0 293.15

/* An orifice of either law, as the model uses it. */
enum { PAM_ORIFICE_PAPER = 1, PAM_ORIFICE_ISO6358 = 2 };
typedef struct {
    int law;
    double coefficient; /* beta = A/sqrt(zeta*R*T_S), or K = C*rho0*sqrt(T0/T_S) */
    double b;           /* ISO 6358's critical pressure ratio */
    double k, dp_reg;
} pam_orifice;

double pam_orifice_eval(const pam_orifice *o, double pa, double pb, double *dQ_dpa, double *dQ_dpb);

/* Friction pressure loss of a line of length Lx, diameter Dx, volume Vx holding gas
 * mass mx moving at v: eqs. 20 and 26 with a constant lambda, or the Reynolds law of
 * section 9 when reynolds is non-zero; and its partial derivatives with respect to v
 * and the line mass mx. */
double pam_friction_loss_d(int reynolds, double lambda, double mu, double Lx, double Dx, double Vx,
                           double mx, double v, double *dF_dv, double *dF_dm);

#endif
