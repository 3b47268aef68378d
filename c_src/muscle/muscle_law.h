/* The static force of a FESTO fluidic muscle DMSP-10-250 (inner diameter 10 mm, nominal
 * length 250 mm) as a function of its gauge pressure and contraction, and the end stops
 * of the load it lifts (docs/muscle.md). Values with their partial derivatives, for the
 * right-hand side and the analytic Jacobian of muscle_model.c. Knows nothing of FMI or
 * SUNDIALS. */
#ifndef MUSCLE_LAW_H
#define MUSCLE_LAW_H

/* The force law's parameters (docs/muscle.md, section 2): the braid of Tondu and Lopez
 * (2000) with its end-effect factor, less the bladder's elastic resistance. */
typedef struct {
    double D0;      /* inner diameter, m */
    double alpha0;  /* braid angle at full length, rad */
    double epsilon; /* Tondu-Lopez end-effect factor on the contraction */
    double F_e0;    /* the bladder's resistance at full length, N */
    double F_e1;    /* what it gains with contraction, N */
    double kappa_e; /* the contraction over which it gains it */
} muscle_law_params;

/* The braid's coefficients, computed once from the parameters. */
typedef struct {
    muscle_law_params p;
    double area, a, b; /* pi*D0^2/4, 3/tan^2(alpha0), 1/sin^2(alpha0) */
} muscle_law;

void muscle_law_init(muscle_law *law, const muscle_law_params *p);

/* A value and its partial derivatives. */
typedef struct {
    double value, d1, d2;
} muscle_value;

/* The muscle's pull F(p_gauge, kappa) >= 0, N, with dF/dp_gauge and dF/dkappa. */
muscle_value muscle_law_force(const muscle_law *law, double p_gauge, double kappa);

/* A stop's push >= 0 for a penetration depth and its rate (m, m/s), with its partial
 * derivatives in both: a stiff spring and a damper, both acting only inside the stop
 * (docs/muscle.md, section 3). */
muscle_value muscle_stop_force(double k_stop, double c_stop, double depth, double rate);

/* The width over which a force's corner at zero is rounded, N, and a stop's contact at
 * zero depth, m (docs/muscle.md, sections 2 and 3). */
#define MUSCLE_FORCE_ROUNDING 1.0
#define MUSCLE_STOP_ROUNDING 1e-5

#endif
