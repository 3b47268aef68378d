"""The closed loop's SSP and its three runners: the system structure is valid SSP 1.0 and
says what the loop is; fmpy's SSP support, libcosim and the container FMU run the same
co-simulation scheme, so at the same communication step they agree to the bit where
their masters hand the units the same instants, and within the solvers' error where
their clocks differ in the last bit."""

import zipfile
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from pam.loop import BINDINGS, RUNNERS, LoopError, build_container, muscle, pack
from pam.loop.cosimulation import run_container, run_fmpy_ssp, run_libcosim
from pam.loop.system import CONNECTIONS, SSD_NAME, Loop

# Slow tier (three co-simulation runners over the same loop).
pytestmark = pytest.mark.slow

STOP, STEP = 1.0, 1e-4
# Across the two clocks (integer nanoseconds against k*step in double) the units see
# instants one ulp apart; an adaptive solver's step control turns that into another
# sequence of steps, so the traces differ by integration error, which CVODE keeps per
# step within its absolute tolerance: rtol 1e-6 times the nominal, for x the stroke
# kappa_max*L_n = 0.5 m, so 0.5 um, and for p2 0.1 Pa per 1e5 Pa. Measured over 3 s:
# 0.30 um (step 1e-4), 0.67 um (step 1e-3); 2 um is 4 such tolerances, 0.8 % of the
# 245 um vibration at the positioning point.
X_ACROSS_CLOCKS = 2e-6  # m
P2_ACROSS_CLOCKS = 50.0  # Pa, 1e-4 of p_supply
STATES = ("x", "v", "p2", "kappa")  # outputs that are functions of the units' states


@cache
def _packed(folder: Path) -> Path:
    return pack(Loop(), folder / "loop.ssp", stop_time=STOP)


@pytest.fixture(scope="module")
def ssp(tmp_path_factory) -> Path:
    return _packed(tmp_path_factory.mktemp("ssp"))


@pytest.fixture(scope="module")
def traces(ssp, tmp_path_factory) -> dict[str, np.ndarray]:
    container = build_container(ssp, tmp_path_factory.mktemp("fmu") / "loop.fmu", STEP)
    return {"fmpy-ssp": run_fmpy_ssp(ssp, STOP, STEP),
            "fmpy-ssp, container clock": run_fmpy_ssp(ssp, STOP, STEP, clock="container"),
            "libcosim": run_libcosim(ssp, STOP, STEP),
            "container": run_container(container, STOP, STEP),
            "core": RUNNERS["core"](ssp, STOP, STEP)}


def test_the_ssd_is_ssp_1_0_and_states_the_loop(ssp):
    from fmpy.ssp.ssd import find_components, read_ssd

    ssd = read_ssd(str(ssp), validate=True)  # against the SSP 1.0 schema fmpy ships
    units = {c.name: c for c in find_components(ssd.system)}
    assert set(units) == {"pam", "muscle", "controller"}
    links = {(f"{c.startElement}.{c.startConnector}", f"{c.endElement}.{c.endConnector}")
             for c in ssd.system.connections}
    assert links == {("pam.p2", "muscle.p"), ("muscle.x", "controller.x"),
                     ("controller.duty", "pam.duty")} == set(CONNECTIONS)
    values = {name: {p.name: float(p.value) for b in unit.parameterBindings
                     for s in b.parameterValues for p in s.parameters}
              for name, unit in units.items()}
    # one PWM frequency in the valve and the controller, one bladder in both models
    assert values["pam"]["n"] == values["controller"]["n"] == Loop().n
    assert values["pam"]["L0"] == values["muscle"]["L_n"]
    assert values["pam"]["D0"] == values["muscle"]["D0"]
    assert values["controller"]["x"] == values["muscle"]["x_start"]
    for name in ("x_target", "K_p", "K_i", "band"):
        assert values["controller"][name] == Loop().values[name]
    assert values["muscle"]["M"] == Loop().values["M"]
    with zipfile.ZipFile(ssp) as archive:
        assert sorted(archive.namelist()) == [SSD_NAME, "resources/controller.fmu",
                                              "resources/muscle.fmu", "resources/pam.fmu"]


def test_a_shared_value_is_set_once():
    loop = Loop.with_overrides({"n": 25.0, "pam.L": 1.0})
    units = loop.unit_values()
    assert units["pam"]["n"] == units["controller"]["n"] == 25.0
    assert units["pam"]["L"] == 1.0
    with pytest.raises(LoopError, match="set by the loop parameter n"):
        Loop.with_overrides({"controller.n": 50.0})
    with pytest.raises(LoopError, match="unknown loop parameter 'frequency'"):
        Loop.with_overrides({"frequency": 50.0})
    with pytest.raises(LoopError, match="whole number"):
        Loop.with_overrides({"N_L": 2.5})
    assert set(BINDINGS) >= {"p_supply", "n", "x_target", "K_p", "K_i", "band", "M"}


def test_libcosim_applies_the_parameter_sets(ssp):
    """libcosim ignores a parameter it cannot apply (with a warning only): read back."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    execution = CosimExecution.from_ssp_file(str(ssp), step_size=100_000)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    execution.step(1)
    units = Loop().unit_values()
    for info in execution.slave_infos():
        unit = info.name.decode()
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(info.index)}
        reals = {k: v for k, v in units[unit].items() if k not in ("N_L", "N_0", "x")}
        got = observer.last_real_values(info.index, [refs[k] for k in reals])
        assert dict(zip(reals, got, strict=True)) == reals, unit


def test_the_same_clock_gives_the_same_bits(traces):
    a, b = traces["fmpy-ssp"], traces["libcosim"]
    for name in a.dtype.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    a, c = traces["fmpy-ssp, container clock"], traces["container"]
    for name in ("time", *STATES):
        np.testing.assert_array_equal(a[name], c[name], err_msg=name)
    # the units in process: every column, F and the duty too (read as fmpy's SSP
    # support reads them, before the exchange)
    for name in a.dtype.names:
        np.testing.assert_array_equal(a[name], traces["core"][name], err_msg=name)


def test_the_clocks_differ_by_the_solvers_error_only(traces):
    a, c = traces["libcosim"], traces["container"]
    np.testing.assert_allclose(a["time"], c["time"], rtol=0, atol=1e-15)
    assert np.abs(a["x"] - c["x"]).max() <= X_ACROSS_CLOCKS
    assert np.abs(a["p2"] - c["p2"]).max() <= P2_ACROSS_CLOCKS
    # and the runs are not trivially equal: the load has moved by 70 mm
    assert a["x"][-1] > 0.05


def test_the_force_is_read_before_or_after_the_exchange(traces):
    """F is a function of the input p: libcosim and fmpy's SSP support read it after
    the step, before passing p2 on (F of the previous point's p2), the container after
    (F of this point's). pam.loop.muscle's law gives both, to round-off."""
    law = muscle.full_params(Loop().unit_values()["muscle"])
    for name, lag in (("libcosim", 1), ("container", 0)):
        t = traces[name]
        k = np.arange(1, t.size)
        expected = [muscle.force(law, t["p2"][i - lag], t["x"][i] / law["L_n"]) for i in k]
        np.testing.assert_allclose(t["F"][k], expected, rtol=1e-12, atol=1e-9,
                                   err_msg=name)


def test_every_runner_is_named():
    assert set(RUNNERS) == {"fmpy-ssp", "libcosim", "container", "core"}


def test_a_step_must_be_whole_nanoseconds(ssp):
    with pytest.raises(ValueError, match="whole number of nanoseconds"):
        run_libcosim(ssp, 1e-3, 1.5e-10)
    with pytest.raises(ValueError, match="whole number of steps"):
        run_fmpy_ssp(ssp, 1.05e-3, 1e-4 * 3)
