"""Segmented lines through the FMU, by fmpy: N = 1 is the paper's
Model 1 bit for bit, N_0 > 1 with Model 2 is refused at initialisation, and segmented
runs are the core's (the same sources) to 1e-9 relative on the same grid."""

import numpy as np
import pytest
from support.fmi_host import ERROR, OK, Host

from pam.engine import core, fmu
from pam.model import PAPER_CASES

OUTPUTS = ("p2", "F2", "pS", "p12", "p22", "p1", "v", "v0", "mL", "m", "m_in")


@pytest.mark.parametrize("model", [1, 2])
@pytest.mark.parametrize("case", ["fig4b", "fig6b"])
def test_one_segment_set_explicitly_is_the_default_run(case, model):
    base = PAPER_CASES[case] | {"model": model}
    default = fmu.simulate(base, stop_time=0.3, step=1e-3, outputs=OUTPUTS)
    explicit = fmu.simulate(base | {"N_L": 1, "N_0": 1}, stop_time=0.3, step=1e-3,
                            outputs=OUTPUTS)
    for name in OUTPUTS:
        assert np.array_equal(default[name], explicit[name]), name


@pytest.mark.parametrize("segments", [2, 32])
def test_bladder_segments_with_model_2_fail_initialisation(unzipped, model_description,
                                                           segments):
    host = Host(unzipped, model_description, logging_on=True)
    try:
        assert host.set(model=2, N_0=segments) == OK  # each value is in range by itself
        host.fmu.setupExperiment(startTime=0.0)
        host.fmu.enterInitializationMode()
        assert host.call("exitInitializationMode") == ERROR
        assert any("N_0" in m and str(segments) in m for m in host.errors()), host.messages
    finally:
        host.close()


@pytest.mark.parametrize("config", [
    {"N_L": 8, "N_0": 8},
    {"N_L": 32, "N_0": 32, "capacitance": 2},
    {"N_L": 3, "N_0": 17, "friction": 2},
    {"model": 2, "N_L": 16},
])
@pytest.mark.parametrize("waveform", [1, 2])
def test_segmented_fmu_equals_core_on_the_same_grid(config, waveform):
    values = PAPER_CASES["fig4b"] | config | {"waveform": waveform}
    via_fmu = fmu.simulate(values, stop_time=0.2, step=1e-3, outputs=OUTPUTS)
    via_core, _ = core.simulate(values, via_fmu["time"], rtol=1e-6)
    for name in OUTPUTS:
        np.testing.assert_allclose(via_core[name], via_fmu[name], rtol=1e-9, atol=0,
                                   err_msg=name)


def test_model_2_with_a_segmented_pipeline_runs():
    values = PAPER_CASES["fig4b"] | {"model": 2, "N_L": 32}
    result = fmu.simulate(values, stop_time=0.5, step=1e-3, outputs=OUTPUTS)
    assert result["time"][-1] == pytest.approx(0.5)
    p2 = result["p2"]
    assert np.all(np.isfinite(p2)) and np.all((p2 > 0.9e5) & (p2 < 5.1e5))
    assert p2[-1] > 2e5  # the bladder has filled towards the mean valve pressure
    # the lumped bladder: p1 reads p, v0 is 0
    assert np.array_equal(result["p1"], p2) and not result["v0"].any()
