"""The banded analytic Jacobian of segmented lines against central differences of the C
right-hand side, with every wall option (quasi-steady and unsteady friction, isothermal,
adiabatic and heat-exchanging gas), at states that visit every branch: laminar, blended
and turbulent flow in the segments, forward and backward orifice flow. Also: no entry
lies outside the band the solver is given."""

import numpy as np
import pytest
from support.jacobians import central_difference

from pam.engine import core

LAYOUTS = {
    "Model 1, 4 + 3 segments": {"model": 1, "N_L": 4, "N_0": 3},
    "Model 2, 5 segments": {"model": 2, "N_L": 5},
}
WALLS = [(f, c) for f in (1, 2, 3) for c in (1, 2, 3)]
# a segment's Reynolds number is about 1300 |v| here: laminar, blended, turbulent
SPEEDS = {"laminar": 0.8, "blended": 2.3, "turbulent": 9.0}


def layout_counts(params):
    """The memory terms per segment and per node that params call for."""
    segments = params["N_L"] + (0 if params["model"] == 2 else params["N_0"])
    nodes = params["N_L"] + 1 + (1 if params["model"] == 2 else params["N_0"] + 1)
    plain = {**params, "friction": 2, "capacitance": 1}
    nf = (core.state_count({**plain, "friction": 3}) - core.state_count(plain)) // segments
    nt = (core.state_count({**plain, "capacitance": 3}) - core.state_count(plain)) // nodes
    return (nf if params.get("friction") == 3 else 0), (nt if params.get("capacitance") == 3 else 0)


def perturbed_state(params, speed, rng):
    """The initial state with every pressure, velocity and memory moved: masses stay
    consistent because the node states are pressures at T_S."""
    y0 = core.linearise(params, 0.0, None)[0]
    y = y0.copy()
    y[0] = 1e-4  # m_in
    nodes = y0 == params.get("p_init", 0.098e6)
    y[nodes] = 2.0e5 + rng.normal(0.0, 2.0e4, nodes.sum())
    others = ~nodes
    others[0] = False
    y[others] = rng.normal(speed, 0.3 * speed, others.sum())
    nf, nt = layout_counts(params)
    if params.get("capacitance") == 3:  # heat states: a few kelvin, not m/s
        for i in np.flatnonzero(nodes):
            y[i + 1:i + 1 + nt] = rng.normal(0.0, 2.0, nt)
    return y


@pytest.mark.parametrize("speed", sorted(SPEEDS))
@pytest.mark.parametrize("friction,capacitance", WALLS)
@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_banded_jacobian_is_the_derivative(layout, friction, capacitance, speed):
    params = LAYOUTS[layout] | {"friction": friction, "capacitance": capacitance,
                                "waveform": 2}
    y = perturbed_state(params, SPEEDS[speed], np.random.default_rng(7))
    _, _, analytic = core.linearise(params, 0.3, y)
    numeric = central_difference(params, 0.3, y, floor=1e-2)
    scale = np.abs(numeric).max(axis=1, keepdims=True) + 1e-300
    np.testing.assert_allclose(analytic / scale, numeric / scale, atol=2e-6)


@pytest.mark.parametrize("friction,capacitance", WALLS)
@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_no_entry_lies_outside_the_band(layout, friction, capacitance):
    params = LAYOUTS[layout] | {"friction": friction, "capacitance": capacitance}
    y = perturbed_state(params, SPEEDS["turbulent"], np.random.default_rng(3))
    _, _, jac = core.linearise(params, 0.3, y)
    nf, nt = layout_counts(params)
    width = 2 + 2 * nt + nf  # what pam_lines.c gives the band solver
    rows, cols = np.nonzero(jac)
    assert np.max(np.abs(rows - cols)) <= width
    # and the band is not wider than it needs to be by more than one stride
    assert np.max(np.abs(rows - cols)) >= width - (2 + nt + nf)
