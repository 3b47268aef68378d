"""Physics through the FMU (fmpy): the invariants of docs/model.md section 5, the output
law, steady states, the PWM rule and independence of the communication step."""

import math

import numpy as np
import pytest
from support.fmi_host import OK, Host

from pam.engine import fmu

R, T_S, P_A, P_SUPPLY = 287.0, 293.0, 0.098e6, 0.5e6
D_L = D0 = 0.01
L = L0 = 2.0
VL = math.pi * D_L**2 / 4 * L
V0 = math.pi * D0**2 / 4 * L0
PRESSURES = ("p12", "p22", "p1", "p2")
LOCALS = ("pS", "p2", "F2", "p12", "p22", "p1", "v", "v0", "mL", "m")


def run(params, stop_time=0.5, step=1e-3, outputs=LOCALS):
    return fmu.simulate(params, stop_time=stop_time, step=step, outputs=outputs)


@pytest.mark.parametrize("waveform", [1, 2])
def test_model1_mass_invariants(waveform):
    r = run({"model": 1, "waveform": waveform})
    np.testing.assert_allclose(r["mL"], (r["p12"] + r["p22"]) * VL / (2 * R * T_S), rtol=1e-9)
    # p2 is the output p2*, the state itself once the front has arrived (eq. 23)
    after = r["time"] >= L0 / 340.0
    np.testing.assert_allclose(r["m"][after], (r["p1"] + r["p2"])[after] * V0 / (2 * R * T_S),
                               rtol=1e-9)


@pytest.mark.parametrize("lumped_factor", [1.0, 2.0])
def test_model2_mass_invariants(lumped_factor):
    r = run({"model": 2, "waveform": 2, "lumped_factor": lumped_factor})
    np.testing.assert_allclose(r["mL"], (r["p12"] + r["p22"]) * VL / (2 * R * T_S), rtol=1e-9)
    m0 = P_A * V0 / (R * T_S)
    expected = m0 + (r["p2"] - P_A) * V0 / (lumped_factor * R * T_S)
    np.testing.assert_allclose(r["m"], expected, rtol=1e-9)


@pytest.mark.parametrize("model", [1, 2])
def test_force_is_area_times_p2(model):
    r = run({"model": model, "waveform": 2, "D0": 0.03}, outputs=("p2", "F2"))
    np.testing.assert_allclose(r["F2"], math.pi * 0.03**2 / 4 * r["p2"], rtol=1e-14)


CONSTANT_SUPPLY = [("direct", {"waveform": 3}), ("square duty 1", {"waveform": 1, "duty": 1.0})]


@pytest.mark.parametrize("model", [1, 2])
@pytest.mark.parametrize("label,supply", CONSTANT_SUPPLY)
def test_constant_supply_fills_every_volume(model, label, supply):
    r = run({"model": model} | supply, stop_time=5.0, step=1e-2)
    for name in PRESSURES:
        assert abs(r[name][-1] - P_SUPPLY) <= 1e-4 * P_SUPPLY, (label, name)


def envelope_decay_rate(t, v, start, stop, window=0.5):
    """The exponential rate (1/s) of the peaks of |v| over successive windows."""
    edges = np.arange(start, stop - 1e-9, window)
    peaks = [np.max(np.abs(v[(t >= a) & (t < a + window)])) for a in edges]
    return np.polyfit(edges + window / 2, np.log(peaks), 1)[0]


def late(r, t_from):
    return r["time"] >= t_from - 1e-9


@pytest.mark.parametrize("label,supply", CONSTANT_SUPPLY)
def test_paper_friction_bladder_mode_rings_down_at_the_reference_rate(label, supply):
    """With the paper's constant lambda the friction force v|v| vanishes at rest, so Model 1's
    bladder mode rings down only through the orifice regularisation (its linear branch
    below dp_reg): slowly, about a factor 0.43 per second. The FMU's decay rate is the
    independent reference's, and |v| < 1e-3 m/s holds from 7 s on (every sample over more
    than a period of the mode, so that a zero crossing cannot pass for rest).

    The rate of so small a ringing is sensitive to the solver's error: the FMU runs at
    tolerance 1e-8 here and agrees with the reference at 1e-10 within 1 %; at its default
    1e-6 the rate comes out about 4 % slower."""
    from pam.model import simulate_reference
    params = {"model": 1} | supply
    r = fmu.simulate(params, stop_time=7.2, step=1e-3, tolerance=1e-8, outputs=("v", "v0"))
    ref = simulate_reference(params, r["time"][r["time"] <= 6.0 + 1e-9], rtol=1e-10,
                             method="LSODA")
    rate = envelope_decay_rate(r["time"], r["v0"], 2.0, 6.0)
    rate_ref = envelope_decay_rate(ref["t"], ref["v0"], 2.0, 6.0)
    assert rate_ref < -0.5  # it does ring down, and slowly: not at the first period
    assert rate == pytest.approx(rate_ref, rel=0.01)
    for name in ("v", "v0"):
        assert np.max(np.abs(r[name][late(r, 7.0)])) < 1e-3, name
        assert np.max(np.abs(r[name][late(r, 5.0)])) > 1e-3 or name == "v"


@pytest.mark.parametrize("model", [1, 2])
@pytest.mark.parametrize("label,supply", CONSTANT_SUPPLY)
def test_reynolds_friction_brings_the_gas_to_rest_by_5_s(model, label, supply):
    """friction = 2: the laminar branch 32 mu L v/D^2 is linear at rest and damps every
    line mode; every velocity is below 1e-3 m/s at every sample from 5 s on."""
    r = run({"model": model, "friction": 2} | supply, stop_time=5.1, step=1e-3,
            outputs=("v", "v0"))
    for name in ("v", "v0"):
        assert np.max(np.abs(r[name][late(r, 5.0)])) < 1e-3, (label, name)


@pytest.mark.parametrize("model", [1, 2])
def test_duty_zero_keeps_atmospheric_pressure(model):
    r = run({"model": model, "waveform": 1, "duty": 0.0})
    for name in PRESSURES + ("pS",):
        np.testing.assert_allclose(r[name], P_A, rtol=1e-12, err_msg=name)


def test_duty_change_waits_for_the_next_period(unzipped, model_description):
    """n = 40 Hz: periods start every 25 ms. Duty 0.5 -> 1.0 set at 112.5 ms, mid-period."""
    steady, changed = (Host(unzipped, model_description) for _ in range(2))
    for host in (steady, changed):
        host.start(waveform=1, duty=0.5)
    t, h, rows = 0.0, 0.5e-3, []
    while t < 0.15 - 1e-12:
        if abs(t - 0.1125) < 1e-12:
            assert changed.set(duty=1.0) == OK
        for host in (steady, changed):
            assert host.call("doStep", t, h) == OK
        t = round(t + h, 9)
        rows.append((t, *steady.get(["pS", "p2"]), *changed.get(["pS", "p2"])))
    rows = np.array(rows)
    time, pS_steady, p2_steady, pS_changed, p2_changed = rows.T
    before = time < 0.125 - 1e-12
    # the period in progress keeps its latched duty 0.5: closed from 112.5 ms on
    np.testing.assert_array_equal(pS_changed[before], pS_steady[before])
    assert np.all(pS_changed[(time > 0.1125) & before] == P_A)
    np.testing.assert_allclose(p2_changed[before], p2_steady[before], atol=1e-3 * P_SUPPLY)
    # the next period runs at duty 1: open throughout
    assert np.all(pS_changed[~before] == P_SUPPLY)
    assert np.any(pS_steady[~before] == P_A)
    for host in (steady, changed):
        host.close()


@pytest.mark.parametrize("waveform", [1, 2])
def test_result_does_not_depend_on_the_communication_step(waveform):
    fine = run({"waveform": waveform}, step=1e-4, outputs=("p2",))
    fine_p2 = dict(zip(np.round(fine["time"], 9), fine["p2"], strict=True))
    for step in (1e-3, 7e-3, 5e-2):
        coarse = run({"waveform": waveform}, step=step, outputs=("p2",))
        times = np.round(coarse["time"], 9)
        reference = np.array([fine_p2[t] for t in times])
        assert np.max(np.abs(coarse["p2"] - reference)) <= 1e-3 * P_SUPPLY, step


@pytest.mark.parametrize("model", [1, 2])
@pytest.mark.parametrize("waveform", [1, 2, 3])
def test_every_model_runs_with_every_waveform(model, waveform):
    r = run({"model": model, "waveform": waveform}, outputs=("p2", "F2", "pS"))
    assert len(r) == round(0.5 / 1e-3) + 1  # the default experiment's grid
    assert np.all(np.isfinite(r["p2"])) and np.all(r["p2"] > 0)
    assert r["p2"].max() > P_A * 1.5  # the bladder fills


@pytest.mark.parametrize("model", [1, 2])
def test_halving_the_regularisation_band_barely_moves_p2(model):
    """docs/model.md section 4: less than 0.1 % of p_supply, max over 0.5 s, Fig. 4b."""
    wide = run({"model": model, "waveform": 2, "dp_reg": 100.0}, outputs=("p2",))
    narrow = run({"model": model, "waveform": 2, "dp_reg": 50.0}, outputs=("p2",))
    assert np.max(np.abs(wide["p2"] - narrow["p2"])) < 1e-3 * P_SUPPLY
