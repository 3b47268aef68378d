"""The analytic Jacobian of the C right-hand side against central differences, at
states that visit every branch: forward and backward orifice flow, inside and outside
the regularisation band, laminar, blended and turbulent friction."""

import numpy as np
import pytest

from pam.engine import core

STATES_M1 = {  # [v, v0, p12, p22, p1, p2, mL, m]
    "filling": [20.0, 5.0, 3.0e5, 2.0e5, 1.5e5, 1.2e5, 3.5e-4, 2.0e-4],
    "emptying": [-15.0, -3.0, 1.5e5, 2.5e5, 3.0e5, 3.2e5, 3.2e-4, 4.0e-4],
    "in the band": [0.3, -0.2, 2.0e5, 2.0e5 + 40.0, 2.0e5 - 30.0, 2.0e5, 3.7e-4, 3.7e-4],
    "slow": [0.01, 0.004, 1.2e5, 1.2e5 + 500, 1.2e5 - 300, 1.2e5 + 200, 2.2e-4, 2.2e-4],
}


def central_difference(params, t, y):
    n = len(y)
    jac = np.empty((n, n))
    for j in range(n):
        h = 1e-6 * abs(y[j])
        up, down = y.copy(), y.copy()
        up[j] += h
        down[j] -= h
        rise = core.linearise(params, t, up)[1] - core.linearise(params, t, down)[1]
        jac[:, j] = rise / (2 * h)
    return jac


@pytest.mark.parametrize("friction", [1, 2])
@pytest.mark.parametrize("G_from_mL", [0, 1])
@pytest.mark.parametrize("state", sorted(STATES_M1))
@pytest.mark.parametrize("t", [0.001, 0.3])  # before and after the fronts (eqs. 4, 23)
def test_model1_jacobian(state, friction, G_from_mL, t):
    params = {"model": 1, "waveform": 2, "friction": friction, "G_from_mL": G_from_mL}
    y = np.array(STATES_M1[state])
    _, _, analytic = core.linearise(params, t, y)
    numeric = central_difference(params, t, y)
    scale = np.abs(numeric).max(axis=1, keepdims=True) + 1e-300
    np.testing.assert_allclose(analytic / scale, numeric / scale, atol=1e-6)


@pytest.mark.parametrize("state", sorted(STATES_M1))
def test_model2_jacobian(state):
    v, _, p12, p22, p1, _, mL, m = STATES_M1[state]
    y = np.array([v, p12, p22, p1, mL, m])
    params = {"model": 2, "waveform": 2, "lumped_factor": 1.5, "friction": 2}
    _, _, analytic = core.linearise(params, 0.3, y)
    numeric = central_difference(params, 0.3, y)
    scale = np.abs(numeric).max(axis=1, keepdims=True) + 1e-300
    np.testing.assert_allclose(analytic / scale, numeric / scale, atol=1e-6)
