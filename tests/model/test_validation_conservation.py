"""Conservation: isothermal, mL + m - (mL + m at t0) = m_in to 1e-9
relative (of the largest delivered mass over the run).

Two forms. The locals, as docs/model.md, section 13 states it: for N > 1 m_in is a state, the
integral of G_S, and mL, m are sums over the node pressures. And the node pressures of
core.Run.profile, which makes the N = 1 check real as well: there the local m_in is
mL + m - m(t0) of the mass states, so the locals alone would be an identity.
"""

import numpy as np
import pytest

from pam.engine import core
from pam.model import PAPER_CASES
from pam.studies.validation import mass_residual

TOL = 1e-9
T = np.linspace(0.0, 0.3, 151)

CONFIGS = {
    "M1 N=1": {"model": 1},
    "M1 N=2": {"model": 1, "N_L": 2, "N_0": 2},
    "M1 N_L=4 N_0=16": {"model": 1, "N_L": 4, "N_0": 16},
    "M1 N=32": {"model": 1, "N_L": 32, "N_0": 32},
    "M1 N_L=1 N_0=8": {"model": 1, "N_L": 1, "N_0": 8},
    "M2 N_L=1": {"model": 2},
    "M2 N_L=32": {"model": 2, "N_L": 32},
    "M2 lumped_factor=2": {"model": 2, "N_L": 8, "lumped_factor": 2.0},
}


@pytest.mark.parametrize("waveform", [1, 2])
@pytest.mark.parametrize("case", ["fig4b", "fig6b"])
@pytest.mark.parametrize("config", CONFIGS)
def test_delivered_mass_is_the_mass_gained(config, case, waveform):
    values = PAPER_CASES[case] | CONFIGS[config] | {"waveform": waveform}
    residual, m_in = mass_residual(values, T)
    scale = np.abs(m_in).max()
    assert scale > 1e-4  # something was delivered: about 0.1-1 g
    assert np.abs(residual).max() <= TOL * scale
    out, _ = core.simulate(values, T)
    locals_residual = out["mL"] + out["m"] - out["mL"][0] - out["m"][0] - out["m_in"]
    assert np.abs(locals_residual).max() <= TOL * scale


@pytest.mark.parametrize("config", ["M1 N=1", "M1 N=32", "M2 N_L=32"])
def test_the_check_can_fail(config):
    """The adiabatic option multiplies every dp/dt by k, so the node pressures count
    k times the mass delivered (docs/model.md, section 13): the same check sees it."""
    values = PAPER_CASES["fig4b"] | CONFIGS[config] | {"capacitance": 2}
    residual, m_in = mass_residual(values, T)
    assert np.abs(residual).max() > 0.3 * np.abs(m_in).max()


ISO = {"orifice_S": 2, "orifice_1": 2, "b_S": 0.3, "b_1": 0.3}
SWITCHING = {"t_open": 2e-3, "t_close": 2e-3}
OPTIONS = {
    "unsteady friction": {"friction": 3},
    "wall heat": {"capacitance": 3},
    "ISO 6358 orifices": ISO,
    "valve switching": SWITCHING,
    "all of them": {"friction": 3, "capacitance": 3} | ISO | SWITCHING,
}


@pytest.mark.parametrize("model", [1, 2])
@pytest.mark.parametrize("option", OPTIONS)
def test_every_physics_option_conserves_mass(option, model):
    """The options move gas only through the fluxes the plain lines have: the delivered
    mass (the integral of G_S) is what the nodes gained, to round-off. With wall heat
    (capacitance 3) a node's pressure is no longer its density times R T_S, so there the
    node densities of the locals are counted; otherwise the profile's pressures too."""
    values = (PAPER_CASES["fig4b"] | {"model": model, "N_L": 8, "N_0": 8 if model == 1 else 1}
              | OPTIONS[option] | {"waveform": 1})
    out, _ = core.simulate(values, T)
    scale = np.abs(out["m_in"]).max()
    assert scale > 1e-4
    locals_residual = out["mL"] + out["m"] - out["mL"][0] - out["m"][0] - out["m_in"]
    assert np.abs(locals_residual).max() <= TOL * scale
    if values.get("capacitance", 1) != 3:
        residual, _ = mass_residual(values, T)
        assert np.abs(residual).max() <= TOL * scale
