"""The analytic Jacobian of the C right-hand side against central differences, at
states that visit every branch: forward and backward orifice flow, inside and outside
the regularisation band, laminar, blended and turbulent friction."""

import numpy as np
import pytest
from support.jacobians import STATES_M1, central_difference

from pam.engine import core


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
