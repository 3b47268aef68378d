"""The FMU through its FMI functions: reading every variable back, logging categories,
the call sequence, and the optional functions its capability flags rule out."""

import math
import xml.etree.ElementTree as ET

import pytest
from support.checkout import REPO
from support.fmi_host import ERROR, OK, Host

from pam.engine import core

XML = ET.parse(REPO / "modelDescription.xml").getroot()


@pytest.fixture
def host(unzipped, model_description):
    h = Host(unzipped, model_description)
    yield h
    h.close()


def read(host, variable):
    getter = {"Real": host.fmu.getReal, "Enumeration": host.fmu.getInteger,
              "Integer": host.fmu.getInteger, "Boolean": host.fmu.getBoolean}[variable.type]
    return getter([variable.valueReference])[0]


def test_start_values_read_back_before_initialization(host, model_description):
    defaults = {row["name"]: row["start"] for row in core.variables()}
    for variable in model_description.modelVariables:
        if variable.name in defaults:
            assert read(host, variable) == defaults[variable.name], variable.name


def test_every_variable_reads_back_after_initialization(host, model_description):
    host.start()
    assert host.call("doStep", 0.0, 1e-3) == OK
    for variable in model_description.modelVariables:
        value = read(host, variable)
        assert math.isfinite(value), variable.name
    p2, F2, p12 = host.get(["p2", "F2", "p12"])
    assert p2 > 0 and F2 > 0 and p12 > 0


def test_set_values_read_back(host):
    assert host.set(L0=1.25, n=15.0, waveform=2, G_from_mL=True) == OK
    assert host.get(["L0", "n"]) == [1.25, 15.0]
    assert host.fmu.getInteger([host.vr["waveform"]]) == [2]
    assert host.fmu.getBoolean([host.vr["G_from_mL"]]) == [1]


def test_each_log_category_can_be_switched(host):
    categories = [c.get("name") for c in XML.find("LogCategories")]
    for name in categories:
        assert host.call("setDebugLogging", True, [name]) == OK


def test_unknown_log_category_is_an_error_naming_it(host):
    assert host.call("setDebugLogging", True, ["logNoSuchThing"]) == ERROR
    assert any("logNoSuchThing" in m for m in host.errors())


def test_debug_logging_filters_by_category(unzipped, model_description):
    host = Host(unzipped, model_description, logging_on=False)
    host.start(waveform=1)
    host.fmu.doStep(0.0, 0.05)
    assert not [m for m in host.messages if m[1] == "logEvents"]
    host.fmu.setDebugLogging(True, ["logEvents"])
    host.fmu.doStep(0.05, 0.05)
    events = [m for m in host.messages if m[1] == "logEvents"]
    assert any("valve closed" in m[2] for m in events), events
    assert events and not [m for m in host.messages if m[1] == "logSolver"]
    host.close()


def test_fixed_parameter_cannot_change_after_initialization(host):
    host.start()
    assert host.set(L=1.0) == ERROR
    assert any("L is a fixed parameter" in m for m in host.errors())
    # after an error only reset, free (and set-state) are accepted
    assert host.call("doStep", 0.0, 1e-3) == ERROR
    assert host.call("reset") == OK
    host.start()
    assert host.call("doStep", 0.0, 1e-3) == OK


def test_do_step_before_initialization_is_an_error(host):
    assert host.call("doStep", 0.0, 1e-3) == ERROR
    assert any("fmi2DoStep" in m and "instantiated" in m for m in host.errors())


# capability flags and a function each unlocks; a flag that is false must refuse it
FLAGGED_FUNCTIONS = {
    "canGetAndSetFMUstate": ("getFMUstate",),
    "providesDirectionalDerivative": ("getDirectionalDerivative", [], [], []),
}
FALSE_FLAGS = sorted(f for f in FLAGGED_FUNCTIONS if XML.find("CoSimulation").get(f) != "true")


def test_some_capability_flag_is_false():
    """So that the next test checks something: this FMU declares no directional
    derivatives (its FMU states are covered by the tests of that capability)."""
    assert FALSE_FLAGS


@pytest.mark.parametrize("flag", FALSE_FLAGS)
def test_capability_flag_false_means_function_refused(host, flag):
    host.start()
    method, *args = FLAGGED_FUNCTIONS[flag]
    assert host.call(method, *args) == ERROR
    assert any(flag in m for m in host.errors())


def test_communication_point_within_drift_allowance_is_snapped(host):
    host.start()
    assert host.call("doStep", 0.0, 1e-3) == OK
    assert host.call("doStep", 1e-3 + 0.5e-9, 1e-3) == OK
    assert host.get(["p2"])[0] > 0


def test_communication_point_far_off_is_an_error(host):
    host.start()
    assert host.call("doStep", 0.0, 1e-3) == OK
    assert host.call("doStep", 1e-3 + 1e-6, 1e-3) == ERROR
    assert any("currentCommunicationPoint" in m for m in host.errors())


@pytest.mark.parametrize("step", [0.0, -1e-3, float("nan"), float("inf")])
def test_step_size_must_be_positive_and_finite(host, step):
    host.start()
    assert host.call("doStep", 0.0, step) == ERROR
    assert any("communicationStepSize" in m for m in host.errors())


def test_step_beyond_stop_time_is_an_error(host):
    host.start(stop_time=0.01)
    assert host.call("doStep", 0.0, 0.02) == ERROR
    assert any("stopTime" in m for m in host.errors())


def test_step_to_stop_time_within_drift_is_accepted(host):
    host.start(stop_time=0.01)
    assert host.call("doStep", 0.0, 0.01 + 1e-12) == OK


@pytest.mark.parametrize("params", [{"solver": 2}, {"solver": 2, "N_L": 8, "N_0": 8},
                                    {"solver": 2, "waveform": 2, "model": 2}])
def test_adams_logs_only_real_errors(unzipped, model_description, params):
    """Adams iterates without a Jacobian: asking CVODE for its Jacobian counters would log
    a false error at every solver message. With every category on, a good run logs no
    error or warning, and its solver lines are there."""
    host = Host(unzipped, model_description, logging_on=True)
    host.start(**params)
    t = 0.0
    for _ in range(100):
        assert host.call("doStep", t, 1e-3) == OK, host.errors()
        t += 1e-3
    assert [m for s, _, m in host.messages if s != OK] == []
    assert any(c == "logSolver" for _, c, _ in host.messages)
    host.close()
