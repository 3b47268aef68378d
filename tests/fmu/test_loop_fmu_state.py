"""FMU states of muscle.fmu and controller.fmu: primary data only (the time, the
muscle's position and velocity; the controller's last sample index, duty, error and
integral; every parameter and input), restored into a fresh solver or law. A state
restored twice repeats its run bit for bit, in this instance or in one never
initialized; a rolled-back muscle agrees with the run that went on; and serialized
bytes whose unit values cannot be a state are refused by name even with a valid
checksum (fmi2_state.c's layout, forged here)."""

import struct
import zlib

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from support.fmi_host import ERROR, OK, Host
from support.fmus import unzipped

# fmi2_state.c: a 24-byte header, then the snapshot's six 32-bit fields and four
# doubles, then the configuration's values, the unit's values, and a CRC-32 of it all
VALUES_AT = 24 + 24 + 4 * 8
P_A = 0.098e6


def unit_values(blob: bytes) -> tuple[int, list[float]]:
    nconfig, nunit = struct.unpack_from("<II", blob, 24 + 4)
    start = VALUES_AT + 8 * nconfig
    return start, list(struct.unpack_from(f"<{nunit}d", blob, start))


def forged(blob: bytes, index: int, value: float) -> bytes:
    """The bytes with the unit's value index replaced, and a checksum that fits."""
    start, _ = unit_values(blob)
    body = bytearray(blob[:-4])
    struct.pack_into("<d", body, start + 8 * index, value)
    return bytes(body) + struct.pack("<I", zlib.crc32(bytes(body)))


@pytest.fixture
def new_host():
    hosts = []

    def make(name: str) -> Host:
        md = read_model_description(str(unzipped(name) / "modelDescription.xml"))
        hosts.append(Host(unzipped(name), md))
        return hosts[-1]
    yield make
    for h in hosts:
        h.close()


def muscle_steps(host, t0: float, n: int, dt: float = 1e-3, p=None) -> np.ndarray:
    rows = []
    for k in range(n):
        if p is not None:
            assert host.set(p=p(t0 + k * dt)) == OK
        assert host.call("doStep", t0 + k * dt, dt) == OK, host.errors()
        rows.append(host.get(["x", "F", "v", "kappa", "F_stop"]))
    return np.array(rows)


def pulses(t: float) -> float:
    """A pressure that keeps the load moving: 4 bar for 30 ms of every 60."""
    return P_A + (4e5 if (t % 0.06) < 0.03 else 1e5)


def test_muscle_restored_twice_gives_the_same_bits(new_host):
    host = new_host("muscle")
    host.start()
    muscle_steps(host, 0.0, 100, p=pulses)
    state = host.fmu.getFMUstate()
    runs, t = [], 0.1
    for _ in range(2):
        muscle_steps(host, t, 17, p=pulses)  # wherever it has gone, a restore brings it back
        host.fmu.setFMUstate(state)
        runs.append(muscle_steps(host, 0.1, 200, p=pulses))
        t = 0.1 + 200 * 1e-3
    assert np.array_equal(runs[0], runs[1])
    assert np.ptp(runs[0][:, 0]) > 1e-3  # the load moved: a real comparison
    blob = host.fmu.serializeFMUstate(state)
    fresh = new_host("muscle")  # never initialized: the state brings everything
    fresh.fmu.setFMUstate(fresh.fmu.deSerializeFMUstate(blob))
    assert np.array_equal(muscle_steps(fresh, 0.1, 200, p=pulses), runs[0])
    host.fmu.freeFMUstate(state)


def test_muscle_rollback_agrees_with_the_continued_run(new_host):
    """The restored run restarts CVODE, the continued one does not: they differ by the
    solver's error only."""
    host = new_host("muscle")
    host.start(tolerance=1e-9)
    muscle_steps(host, 0.0, 100, p=pulses)
    state = host.fmu.getFMUstate()
    continued = muscle_steps(host, 0.1, 200, p=pulses)
    host.fmu.setFMUstate(state)
    rolled_back = muscle_steps(host, 0.1, 200, p=pulses)
    np.testing.assert_allclose(rolled_back[:, 0], continued[:, 0], rtol=0, atol=1e-8)
    host.fmu.freeFMUstate(state)


def test_muscle_restore_brings_back_the_input(new_host):
    host = new_host("muscle")
    host.start(p=P_A + 3e5)
    muscle_steps(host, 0.0, 50)
    state = host.fmu.getFMUstate()
    assert host.set(p=P_A + 6e5) == OK
    host.fmu.setFMUstate(state)
    assert host.get(["p"]) == [P_A + 3e5]
    host.fmu.freeFMUstate(state)


def test_the_unit_values_hold_what_the_docs_say(new_host):
    muscle = new_host("muscle")
    muscle.start(x_start=0.02, p=P_A + 3e5)
    muscle_steps(muscle, 0.0, 30)
    x, v = muscle.get(["x", "v"])
    _, values = unit_values(muscle.fmu.serializeFMUstate(muscle.fmu.getFMUstate()))
    assert values == [pytest.approx(0.03), x, v]
    ctrl = new_host("controller")
    ctrl.start(K_i=100.0, x=0.01)
    assert ctrl.call("doStep", 0.0, 0.06) == OK  # samples 0, 1 and 2
    duty, e, integral = ctrl.get(["duty", "e", "integral"])
    _, values = unit_values(ctrl.fmu.serializeFMUstate(ctrl.fmu.getFMUstate()))
    assert values == [0.06, 2.0, duty, e, integral]


def running_blob(host, name: str) -> bytes:
    if name == "muscle":
        host.start(p=P_A + 3e5)
        muscle_steps(host, 0.0, 20)
    else:
        host.start(K_i=100.0, x=0.01)
        assert host.call("doStep", 0.0, 0.06) == OK
    return host.fmu.serializeFMUstate(host.fmu.getFMUstate())


FORGERIES = [
    ("muscle", 0, float("nan"), "its time"),
    ("muscle", 0, -1.0, "before the start"),
    ("muscle", 1, 0.3, "beyond the muscle's length"),
    ("muscle", 2, float("inf"), "is not finite"),
    ("controller", 1, 1.0, "is not the last one due"),
    ("controller", 1, 2.5, "not a whole number"),
    ("controller", 1, 1e300, "not a whole number"),
    ("controller", 2, 1.5, "is not in [0, 1]"),
    ("controller", 4, float("nan"), "is not finite"),
    ("controller", 0, 0.05, "is not the last one due"),
]


@pytest.mark.parametrize(("name", "index", "value", "text"), FORGERIES,
                         ids=[f"{n}[{i}]={v!r}" for n, i, v, _ in FORGERIES])
def test_a_forged_unit_value_is_refused_by_name(new_host, name, index, value, text):
    host = new_host(name)
    blob = running_blob(host, name)
    fresh = new_host(name)
    with pytest.raises(FMICallException):
        fresh.fmu.deSerializeFMUstate(forged(blob, index, value))
    assert any("not a valid state" in m and text in m for m in fresh.errors()), fresh.messages


@pytest.mark.parametrize("name", ["muscle", "controller"])
def test_a_forged_but_possible_state_is_accepted(new_host, name):
    """The forgery itself is sound: a value the unit can hold passes."""
    host = new_host(name)
    blob = running_blob(host, name)
    index, value = (1, 0.01) if name == "muscle" else (4, 0.123)
    fresh = new_host(name)
    state = fresh.fmu.deSerializeFMUstate(forged(blob, index, value))
    fresh.fmu.setFMUstate(state)
    read = fresh.get(["x"] if name == "muscle" else ["integral"])[0]
    assert read == value
    assert fresh.call("doStep", *((0.02, 1e-3) if name == "muscle" else (0.06, 0.01))) == OK
    fresh.fmu.freeFMUstate(state)


def test_a_state_of_one_fmu_is_refused_by_the_other(new_host):
    blob = running_blob(new_host("controller"), "controller")
    muscle = new_host("muscle")
    assert muscle.call("deSerializeFMUstate", blob) == ERROR
    assert any("written by an FMU with other variables" in m for m in muscle.errors())
