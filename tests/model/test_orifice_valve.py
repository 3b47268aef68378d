"""The ISO 6358 orifice (orifice_S, orifice_1 = 2) and the valve that takes time to switch
(t_open, t_close), through the FMU and the core (docs/model.md, sections 4 and 3)."""

import math

import numpy as np
import pytest
from support.jacobians import STATES_M1, central_difference

from pam.engine import core, fmu

P_SUPPLY, P_A = 0.5e6, 0.098e6
RHO0, T0, T_S = 1.185, 293.15, 293.0
# the defaults of C_S and C_1: the paper's default orifice, d = 8 mm and zeta = 25
C_PAPER = math.pi * 0.008**2 / 4 / (RHO0 * math.sqrt(25 * 287 * T0))
ISO = {"orifice_S": 2, "orifice_1": 2}


def test_default_conductance_is_the_paper_orifice_converted():
    table = {v["name"]: v for v in core.variables()}
    assert table["C_S"]["start"] == pytest.approx(C_PAPER, rel=1e-15)
    assert table["C_1"]["start"] == table["C_S"]["start"]
    assert table["b_S"]["start"] == table["b_1"]["start"] == 0.0


@pytest.mark.parametrize("state", ["filling", "slow"])
def test_iso_with_b_zero_is_the_paper_law_for_forward_flow(state):
    """With b = 0 and C converted from (d, zeta), ISO 6358's ellipse is the paper's
    sqrt(pa^2 - pb^2): the same right-hand side wherever both flows run forward and
    outside the regularisation band (inside it the bands are drawn differently)."""
    y = np.array(STATES_M1[state])
    params = {"model": 1, "waveform": 3, "p_supply": 4e5}
    _, paper, _ = core.linearise(params, 0.3, y)
    _, iso, _ = core.linearise(params | ISO, 0.3, y)
    np.testing.assert_allclose(iso, paper, rtol=1e-12, atol=0)


def test_iso_flow_is_choked_below_the_critical_ratio():
    """Filling from p_A at b = 0.5: while p12 < b*p_supply the supply flow is
    C*rho0*sqrt(T0/T_S)*p_supply and does not see p12; above, it falls."""
    r = fmu.simulate({"waveform": 3, "orifice_S": 2, "b_S": 0.5}, stop_time=0.05, step=1e-4,
                     outputs=("G_S", "p12"))
    choked = r["p12"] < 0.5 * P_SUPPLY
    assert 50 < choked.sum() < len(r)  # both regimes are visited
    K = C_PAPER * RHO0 * math.sqrt(T0 / T_S)
    np.testing.assert_allclose(r["G_S"][choked], K * P_SUPPLY, rtol=1e-12)
    assert np.all(r["G_S"][~choked] < K * P_SUPPLY * (1 - 1e-9))
    # the paper's law has no choking: its flow falls from the first moment
    paper = fmu.simulate({"waveform": 3}, stop_time=0.05, step=1e-4, outputs=("G_S", "p12"))
    assert np.ptp(paper["G_S"][paper["p12"] < 0.5 * P_SUPPLY]) > 0.05 * K * P_SUPPLY


@pytest.mark.parametrize("b", [0.0, 0.3, 0.528])
@pytest.mark.parametrize("state", sorted(STATES_M1))
def test_iso_jacobian_is_the_derivative(state, b):
    params = {"model": 1, "waveform": 2, "friction": 2} | ISO | {"b_S": b, "b_1": b}
    y = np.array(STATES_M1[state])
    _, _, analytic = core.linearise(params, 0.3, y)
    numeric = central_difference(params, 0.3, y)
    scale = np.abs(numeric).max(axis=1, keepdims=True) + 1e-300
    np.testing.assert_allclose(analytic / scale, numeric / scale, atol=1e-6)


@pytest.mark.parametrize("model", [1, 2])
def test_halving_the_iso_regularisation_band_barely_moves_p2(model):
    """As for the paper's law (section 4): < 0.1 % of p_supply, max over 0.5 s, Fig. 4b."""
    base = {"model": model, "waveform": 2, "b_S": 0.3, "b_1": 0.3} | ISO
    wide = fmu.simulate(base | {"dp_reg": 100.0}, outputs=("p2",))
    narrow = fmu.simulate(base | {"dp_reg": 50.0}, outputs=("p2",))
    assert np.max(np.abs(wide["p2"] - narrow["p2"])) < 1e-3 * P_SUPPLY


def at(r, name, t):
    return r[name][np.argmin(np.abs(r["time"] - t))]


def test_instant_switching_is_the_paper_valve():
    base = fmu.simulate({"waveform": 1}, outputs=("p2", "pS"))
    explicit = fmu.simulate({"waveform": 1, "t_open": 0.0, "t_close": 0.0}, outputs=("p2", "pS"))
    np.testing.assert_array_equal(base["p2"], explicit["p2"])


def test_the_supply_passage_ramps_and_the_flow_does_not_jump():
    """n = 40 Hz, duty 0.5: edges at 0, 12.5 and 25 ms. With 2 ms switching times the
    nominal pS is half-way 1 ms after each edge, and G_S changes gradually, where the
    instant valve makes it jump."""
    ramp = fmu.simulate({"waveform": 1, "t_open": 2e-3, "t_close": 2e-3}, stop_time=0.06,
                        step=1e-4, outputs=("pS", "G_S"))
    half = P_A + 0.5 * (P_SUPPLY - P_A)
    for t in (1e-3, 13.5e-3, 26e-3, 38.5e-3):
        assert at(ramp, "pS", t) == pytest.approx(half, rel=1e-12), t
    for t in (2e-3, 12.5e-3, 27e-3):
        assert at(ramp, "pS", t) == pytest.approx(P_SUPPLY, rel=1e-12), t
    instant = fmu.simulate({"waveform": 1}, stop_time=0.06, step=1e-4, outputs=("G_S",))
    assert np.max(np.abs(np.diff(ramp["G_S"]))) < 0.2 * np.max(np.abs(np.diff(instant["G_S"])))


def test_a_switch_longer_than_the_phase_is_interrupted():
    """t_open = 20 ms against an open phase of 12.5 ms: the passage reaches 12.5/20 of
    its area and closes again from there, at 1/t_close."""
    r = fmu.simulate({"waveform": 1, "t_open": 20e-3, "t_close": 5e-3}, stop_time=0.05,
                     step=1e-4, outputs=("pS",))
    assert r["pS"].max() == pytest.approx(P_A + 12.5 / 20 * (P_SUPPLY - P_A), rel=1e-9)
    closing = P_A + (12.5 / 20 - 1e-3 / 5e-3) * (P_SUPPLY - P_A)
    assert at(r, "pS", 13.5e-3) == pytest.approx(closing, rel=1e-9)
    assert at(r, "pS", 20e-3) == P_A


@pytest.mark.parametrize("times", [(2e-3, 2e-3), (20e-3, 5e-3)])
def test_switching_valve_does_not_depend_on_the_communication_step(times):
    params = {"waveform": 1, "t_open": times[0], "t_close": times[1]}
    fine = fmu.simulate(params, step=1e-4, outputs=("p2",))
    lookup = dict(zip(np.round(fine["time"], 9), fine["p2"], strict=True))
    for step in (1e-3, 7e-3):
        coarse = fmu.simulate(params, step=step, outputs=("p2",))
        reference = np.array([lookup[t] for t in np.round(coarse["time"], 9)])
        assert np.max(np.abs(coarse["p2"] - reference)) <= 1e-3 * P_SUPPLY, step


def test_linearising_a_switching_valve_replays_its_edges():
    """The opening of a valve with switching times depends on its history: at 0.3175 s,
    in a closed phase after the closing ramp, the law is that of a closed valve, as for
    the instant valve, not that of a valve that has just begun to close."""
    y = np.array(STATES_M1["filling"])
    t = 0.3175  # period 12 at 40 Hz: open until 0.3125 s, closed from 0.3145 s on
    _, instant, _ = core.linearise({"waveform": 1}, t, y)
    _, switching, _ = core.linearise({"waveform": 1, "t_open": 2e-3, "t_close": 2e-3}, t, y)
    np.testing.assert_array_equal(switching, instant)
    _, opening, _ = core.linearise({"waveform": 1, "t_open": 2e-3, "t_close": 2e-3}, 0.3, y)
    assert not np.array_equal(opening, core.linearise({"waveform": 1}, 0.3, y)[1])
