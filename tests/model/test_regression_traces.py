"""CI regression: the FMU against the reference traces of tests/data/ (made by
tools/traces.py from the scipy reference, pam.model.reference), to within
1e-4 * p_supply, for every paper case, both models, the case's sine and the square
valve; and the traces against the reference as it is now."""

from pathlib import Path

import numpy as np
import pytest
from support.checkout import TESTS

from pam.engine import fmu
from pam.model import PAPER_CASES, full_params, simulate_reference

DATA = TESTS / "data"
TRACES = sorted(DATA.glob("*.csv"))
MODELS = (1, 2)
WAVEFORMS = {"sine": {"waveform": 2}, "square": {"waveform": 1, "duty": 0.5}}
REGRESSION = 1e-4  # of p_supply: the FMU at its default rtol against the reference


def parameters(path: Path) -> dict[str, float]:
    """The full parameter set recorded in a trace's header."""
    for line in path.read_text().splitlines():
        if line.startswith("# parameters: "):
            pairs = (item.split("=") for item in line[len("# parameters: "):].split(", "))
            return {name: float(value) for name, value in pairs}
    raise AssertionError(f"{path.name} records no parameters")


def expected() -> dict[str, dict[str, float]]:
    """Every trace the case table calls for, by file stem: its full parameters."""
    return {f"{case}_model{model}_{name}": full_params({**over, **wave, "model": model})
            for case, over in PAPER_CASES.items() for model in MODELS
            for name, wave in WAVEFORMS.items()}


def test_every_case_has_its_traces():
    want = expected()
    assert len(want) == len(PAPER_CASES) * len(MODELS) * len(WAVEFORMS)
    assert [p.stem for p in TRACES] == sorted(want)
    for path in TRACES:
        assert parameters(path) == want[path.stem], path.stem


@pytest.mark.parametrize("path", TRACES, ids=[p.stem for p in TRACES])
def test_fmu_matches_trace(path):
    params = parameters(path)
    time, p2, F2 = np.loadtxt(path, delimiter=",", unpack=True)
    via_fmu = fmu.simulate(params, stop_time=time[-1], step=time[1] - time[0],
                           outputs=("p2", "F2"))
    np.testing.assert_array_almost_equal(via_fmu["time"], time, decimal=12)
    tolerance = REGRESSION * params["p_supply"]
    assert np.max(np.abs(via_fmu["p2"] - p2)) <= tolerance
    assert np.max(np.abs(via_fmu["F2"] - F2)) <= tolerance * np.pi * params["D0"] ** 2 / 4
    # relative as well: where p2 is low (near p_A) the absolute bound is loose
    np.testing.assert_allclose(via_fmu["F2"], F2, rtol=REGRESSION, atol=0)


@pytest.mark.slow
@pytest.mark.parametrize("path", TRACES, ids=[p.stem for p in TRACES])
def test_trace_is_what_the_reference_gives_now(path):
    """A change of pam.model.reference shows here, not only when the traces are
    regenerated. LSODA at rtol 1e-10 (15 times faster than the traces' Radau) agrees with them to
    about 1e-3 Pa; the bound, 1e-7 * p_supply, is a thousandth of the FMU's."""
    params = parameters(path)
    time, p2, F2 = np.loadtxt(path, delimiter=",", unpack=True)
    ref = simulate_reference(params, time, rtol=1e-10, method="LSODA")
    assert np.max(np.abs(ref["p2"] - p2)) <= 1e-7 * params["p_supply"]
    np.testing.assert_allclose(ref["F2"], F2, rtol=1e-7, atol=0)
