"""The cffi core and the FMU run the same sources: on the same grid of stops they
agree to 1e-9 relative (in practice to the last bit)."""

import numpy as np
import pytest

from pam.engine import core, fmu
from pam.model import PAPER_CASES

OUTPUTS = ("p2", "F2", "pS", "p12", "v", "mL")


@pytest.mark.parametrize("case", ["fig4b", "fig6b"])
@pytest.mark.parametrize("model", [1, 2])
@pytest.mark.parametrize("waveform", [1, 2])
@pytest.mark.parametrize("step", [1e-3, 7e-3])
def test_core_equals_fmu_on_the_same_grid(case, model, waveform, step):
    params = PAPER_CASES[case] | {"model": model, "waveform": waveform}
    via_fmu = fmu.simulate(params, stop_time=0.5, step=step, outputs=OUTPUTS)
    via_core, _ = core.simulate(params, via_fmu["time"], rtol=1e-6)
    for name in OUTPUTS:
        np.testing.assert_allclose(via_core[name], via_fmu[name], rtol=1e-9, atol=0,
                                   err_msg=name)
