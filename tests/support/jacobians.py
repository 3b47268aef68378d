"""The yardstick of the core's analytic Jacobians: central differences of the C
right-hand side (pam.engine.core.linearise), and Model 1 states that visit every branch
of the orifice and friction laws (forward and backward flow, inside and outside the
regularisation band, laminar, blended and turbulent friction)."""

import numpy as np

from pam.engine import core

STATES_M1 = {  # [v, v0, p12, p22, p1, p2, mL, m]
    "filling": [20.0, 5.0, 3.0e5, 2.0e5, 1.5e5, 1.2e5, 3.5e-4, 2.0e-4],
    "emptying": [-15.0, -3.0, 1.5e5, 2.5e5, 3.0e5, 3.2e5, 3.2e-4, 4.0e-4],
    "in the band": [0.3, -0.2, 2.0e5, 2.0e5 + 40.0, 2.0e5 - 30.0, 2.0e5, 3.7e-4, 3.7e-4],
    "slow": [0.01, 0.004, 1.2e5, 1.2e5 + 500, 1.2e5 - 300, 1.2e5 + 200, 2.2e-4, 2.2e-4],
}


def central_difference(params: dict, t: float, y: np.ndarray,
                       floor: float = 0.0) -> np.ndarray:
    """d(dy/dt)/dy by central differences, each step 1e-6 of |y_j| or of floor, the
    larger (a floor keeps the step off zero where a state may be near it)."""
    n = len(y)
    jac = np.empty((n, n))
    for j in range(n):
        h = 1e-6 * max(abs(y[j]), floor)
        up, down = y.copy(), y.copy()
        up[j] += h
        down[j] -= h
        rise = core.linearise(params, t, up)[1] - core.linearise(params, t, down)[1]
        jac[:, j] = rise / (2 * h)
    return jac
