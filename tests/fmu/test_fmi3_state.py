"""pam3.fmu's FMU states (fmi3GetFMUState and the five functions around it), fmi3Reset,
the discarded step and the terminated state that an error leaves, with pam.fmu's
guarantees: a state holds primary data only and is checked field by field when set or
deserialized; restored twice and stepped alike it gives the same bits, in this instance
or a fresh one; its bytes are pam3.fmu's own, refused by pam.fmu and the other way
round."""

import struct
import zlib

import numpy as np
import pytest
from support.fmi3_host import Host
from support.fmus import FMUS, unzipped
from support.raw_fmi import OK as OK2
from support.raw_fmi import Instance as Instance2
from support.raw_fmi import Library as Library2
from support.raw_fmi3 import DISCARD, ERROR, OK

from pam.engine import core

OUTPUTS = ["p2", "F2", "pS", "p12", "p22", "p1", "v", "v0", "mL", "m", "G_S", "G_1",
           "p_pipeline", "v_bladder"]
STEP = 1e-3
CASES = {"model 1": {"waveform": 2}, "model 2": {"waveform": 2, "model": 2},
         "square PWM": {"n": 33.0}, "segmented lines": {"waveform": 2, "N_L": 20, "N_0": 10}}
# the serialized layout of fmu_state.c (tests/c/state_layout.h): a 24-byte header, then
# the snapshot, whose fmi_state word sits 12 bytes into it, then its values
HEADER, FMI_STATE, VALUES = 24, 24 + 12, 24 + 56


def steps(host: Host, n: int) -> np.ndarray:
    rows = []
    for _ in range(n):
        assert host.step(STEP) == OK, host.errors()
        rows.append(host.get(OUTPUTS))
    return np.array(rows)


@pytest.mark.parametrize("case", CASES)
def test_restored_twice_gives_the_same_bits(case):
    host = Host()
    host.start(**CASES[case])
    steps(host, 100)
    status, state = host.instance.get_state()
    assert status == OK
    runs = []
    for _ in range(2):
        steps(host, 10)  # wherever the instance has gone, a restore brings it back
        assert host("SetFMUState", state) == OK, host.errors()
        host.time = 0.1
        runs.append(steps(host, 100))
    assert np.array_equal(runs[0], runs[1])
    host.instance.free_state(state)
    host.close()


def test_serialized_bytes_restore_in_a_fresh_instance_and_agree_with_the_run():
    host = Host()
    host.start(tolerance=1e-8, waveform=2, N_L=6, N_0=4)
    steps(host, 100)
    _, state = host.instance.get_state()
    data = host.instance.serialize(state)
    continued = steps(host, 100)
    assert host("SetFMUState", state) == OK
    host.time = 0.1
    restored = steps(host, 100)
    fresh = Host()  # never initialized: the state brings everything
    status, copy = fresh.instance.deserialize(data)
    assert status == OK, fresh.errors()
    assert fresh("SetFMUState", copy) == OK, fresh.errors()
    fresh.time = 0.1
    assert np.array_equal(steps(fresh, 100), restored)
    # against the run that kept its CVODE history: the solver's own error
    np.testing.assert_allclose(restored[:, 0], continued[:, 0], rtol=1e-6)
    for h in (host, fresh):
        h.close()


def test_a_state_in_configuration_mode_brings_back_its_structural_parameters():
    host = Host()
    assert host("EnterConfigurationMode") == OK
    assert host.set(N_L=9) == OK
    _, state = host.instance.get_state()
    assert host("ExitConfigurationMode") == OK
    host.start(N_L=3)
    steps(host, 5)
    assert host("SetFMUState", state) == OK, host.errors()
    assert host.set(N_0=2) == OK  # configuration mode again: a structural parameter is taken
    assert host("ExitConfigurationMode") == OK
    assert host.length("p_pipeline") == 9 and host.length("p_bladder") == 2
    host.instance.free_state(state)
    host.close()


def test_reset_run_equals_a_fresh_run():
    fresh = Host()
    fresh.start(waveform=2)
    expected = steps(fresh, 100)
    host = Host()
    host.start(tolerance=1e-4, duty=0.2, model=2, N_L=4, p_supply=0.3e6)
    steps(host, 30)
    assert host("Reset") == OK
    # every settable variable is back at its start value, the arrays at their lengths
    assert host.get(["duty", "p_supply"]) == [0.5, 0.5e6]
    assert host.length("p_pipeline") == 1
    host.start(waveform=2)
    assert np.array_equal(steps(host, 100), expected)
    for h in (host, fresh):
        h.close()


def reseal(data: bytearray) -> bytes:
    data[-4:] = struct.pack("<I", zlib.crc32(bytes(data[:-4])))
    return bytes(data)


def forged(data: bytes, offset: int, fmt: str, value) -> bytes:
    b = bytearray(data)
    struct.pack_into(fmt, b, offset, value)
    return reseal(b)


def test_every_restored_field_is_checked():
    """Bytes that pass the checksum are still refused field by field."""
    host = Host()
    host.start(N_L=4)
    steps(host, 20)
    _, state = host.instance.get_state()
    data = host.instance.serialize(state)
    names = [v.get("name") for v in host.vars.values()
             if v.get("causality") in ("input", "parameter", "structuralParameter")]
    rows = core.variables()
    n_l = next(i for i, r in enumerate(rows) if r["name"] == "N_L")
    nconfig = len(rows)
    assert len(names) == nconfig  # the state's values follow the one table
    cases = {
        "FMI 2.0's error state": (forged(data, FMI_STATE, "<I", 1 << 5), "no valid FMI state"),
        "no state code": (forged(data, FMI_STATE, "<I", 0), "no valid FMI state"),
        "N_L out of range": (forged(data, VALUES + 8 * n_l, "<d", 300.0), "N_L = 300"),
        "a state vector value": (forged(data, VALUES + 8 * (nconfig + 5), "<d", float("nan")),
                                 "not finite"),
        "a time before the start": (forged(data, VALUES + 8 * nconfig, "<d", -1.0), "time"),
    }
    for what, (bad, text) in cases.items():
        status, copy = host.instance.deserialize(bad)
        assert status == ERROR, what
        assert text in host.errors()[-1], (what, host.errors()[-1])
        assert host("Reset") == OK  # the error left the instance terminated
    host.instance.free_state(state)
    host.close()


def test_the_bytes_of_pam_fmu_and_pam3_fmu_are_not_interchangeable():
    host = Host()
    host.start()
    steps(host, 10)
    _, state = host.instance.get_state()
    ours = host.instance.serialize(state)
    guid = FMUS["pam"].xml.read_text().split('guid="')[1].split('"')[0]
    pam = Instance2(Library2(FMUS["pam"].binary(unzipped("pam")), guid))
    for call in (("SetupExperiment", 0, 0.0, 0.0, 0, 0.0), ("EnterInitializationMode",),
                 ("ExitInitializationMode",), ("DoStep", 0.0, 0.01, 1)):
        assert pam(*call) == OK2
    _, theirs_state = pam.get_state()
    theirs = pam.serialize(theirs_state)
    assert pam.deserialize(ours)[0] == ERROR
    assert "written by an FMU with other variables" in pam.errors()[-1]
    assert host.instance.deserialize(theirs)[0] == ERROR
    assert "written by an FMU with other variables" in host.errors()[-1]
    pam.close()
    host.close()


def test_a_failed_step_is_discarded_with_the_fmu_back_at_its_start():
    host = Host()
    host.start(dp_reg=1e-300)  # the flow law is singular at once
    before = host.get(OUTPUTS)
    assert host.step(1e-3) == DISCARD
    assert "the solver failed" in host.errors()[-1] and "back at t = 0" in host.errors()[-1]
    assert host.instance.last_step.last.value == 0.0
    assert host.get(["time"] + OUTPUTS) == [0.0] + before  # the state before the call
    assert host.step(1e-3) == DISCARD  # still in step mode: the same step fails again
    assert host("Terminate") == OK
    host.close()


def test_a_discarded_step_retried_shorter_goes_on():
    """The work budget of one step runs out over a day; a master retries shorter."""
    host = Host()
    host.start()
    assert host.step(1e5) == DISCARD
    assert host.time == 0.0
    assert host.step(1e-3) == OK and host.time == pytest.approx(1e-3, rel=1e-15)
    host.close()


def test_an_error_leaves_the_instance_terminated_where_reading_and_states_remain():
    host = Host()
    host.start(waveform=2)
    steps(host, 20)
    _, state = host.instance.get_state()
    p2 = host.get(["p2"])
    assert host.step(STEP, t=0.0) == ERROR  # the wrong time
    assert host.get(["p2"]) == p2  # FMI 3.0 allows reading in terminated
    assert host.set(duty=0.3) == ERROR
    assert "not allowed in state 'terminated'" in host.errors()[-1]
    assert host("SetFMUState", state) == OK  # a state leads back into step mode
    assert host.step(STEP) == OK
    host.instance.free_state(state)
    host.close()
