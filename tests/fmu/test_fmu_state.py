"""FMU states (fmi2GetFMUstate and the five functions around it) and fmi2Reset.
A restore restarts CVODE at the stored point, so a state restored twice and stepped
alike gives the same bits, in this process, in a fresh instance, or in another process.
Against the run that went on without a restore it differs only by CVODE's own error."""

import json
import subprocess
import sys

import numpy as np
import pytest
from support.checkout import TESTS
from support.fmi_host import ERROR, OK, Host
from support.state_probe import AFTER, BEFORE, PARAMS, STEP, steps

P_SUPPLY = 0.5e6
CASES = {"model 1": {"waveform": 2}, "model 2": {"waveform": 2, "model": 2},
         "square PWM": {"n": 33.0}, "segmented lines": {"waveform": 2, "N_L": 20, "N_0": 10}}
# The rolled-back run restarts CVODE, the continued one does not: they differ by the
# solver's error, which scales with its tolerance (about 40*rtol relative here:
# 4e-5 at rtol 1e-6, 3e-7 at 1e-8). 1e-6 relative therefore needs rtol 1e-8.
ROLLBACK_RTOL, ROLLBACK_TOLERANCE = 1e-6, 1e-8
STEP_INDEPENDENCE = 1e-3 * P_SUPPLY  # test_fmu_physics.py, on p2


@pytest.fixture
def new_host(unzipped, model_description):
    hosts = []

    def make() -> Host:
        hosts.append(Host(unzipped, model_description))
        return hosts[-1]
    yield make
    for h in hosts:
        h.close()


@pytest.mark.parametrize("case", CASES)
def test_restored_twice_gives_the_same_bits(new_host, case):
    host = new_host()
    host.start(**CASES[case])
    steps(host, 0.0, BEFORE, STEP)
    state = host.fmu.getFMUstate()
    runs, t = [], BEFORE * STEP
    for _ in range(2):
        steps(host, t, 10, STEP)  # wherever the instance has gone, a restore brings it back
        host.fmu.setFMUstate(state)
        runs.append(steps(host, BEFORE * STEP, AFTER, STEP))
        t = (BEFORE + AFTER) * STEP
    assert np.array_equal(runs[0], runs[1])
    host.fmu.freeFMUstate(state)


@pytest.mark.parametrize("case", CASES)
def test_rollback_agrees_with_the_continued_run(new_host, case):
    host = new_host()
    host.start(tolerance=ROLLBACK_TOLERANCE, **CASES[case])
    steps(host, 0.0, BEFORE, STEP)
    state = host.fmu.getFMUstate()
    continued = steps(host, BEFORE * STEP, AFTER, STEP)
    host.fmu.setFMUstate(state)
    rolled_back = steps(host, BEFORE * STEP, AFTER, STEP)
    np.testing.assert_allclose(rolled_back[:, 0], continued[:, 0], rtol=ROLLBACK_RTOL)
    host.fmu.freeFMUstate(state)


@pytest.mark.parametrize("case", CASES)
def test_rejected_step_retried_smaller_stays_step_independent(new_host, case):
    """A master rejects the step from the state and redoes the span in tenths."""
    host = new_host()
    host.start(**CASES[case])
    steps(host, 0.0, BEFORE, STEP)
    state = host.fmu.getFMUstate()
    continued = steps(host, BEFORE * STEP, AFTER, STEP)
    host.fmu.setFMUstate(state)
    finer = steps(host, BEFORE * STEP, 10 * AFTER, STEP / 10)[9::10]
    assert np.max(np.abs(finer[:, 0] - continued[:, 0])) <= STEP_INDEPENDENCE
    host.fmu.freeFMUstate(state)


def test_serialized_state_restores_in_another_process(new_host, unzipped, tmp_path):
    out = tmp_path / "child.json"
    done = subprocess.run([sys.executable, "-m", "support.state_probe", str(unzipped),
                           str(out)], capture_output=True, text=True, timeout=120, cwd=TESTS)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    child = json.loads(out.read_text())
    host = new_host()  # never initialized: the state brings everything
    state = host.fmu.deSerializeFMUstate(out.with_suffix(".bin").read_bytes())
    host.fmu.setFMUstate(state)
    here = steps(host, BEFORE * STEP, AFTER, STEP)
    assert np.array_equal(here, np.array(child["restored"]))
    assert np.max(np.abs(here[:, 0] - np.array(child["continued"])[:, 0])) \
        <= STEP_INDEPENDENCE
    host.fmu.freeFMUstate(state)


def test_a_state_before_initialization_restores_the_start_values(new_host):
    host = new_host()
    assert host.set(duty=0.3, model=2) == OK
    state = host.fmu.getFMUstate()
    host.start(duty=0.7)
    steps(host, 0.0, 10, STEP)
    host.fmu.setFMUstate(state)
    assert host.get(["duty"]) == [0.3]
    host.start()  # fmi2SetupExperiment is accepted: the instance is instantiated again
    again = steps(host, 0.0, 50, STEP)
    host.fmu.freeFMUstate(state)
    fresh = new_host()
    fresh.start(duty=0.3, model=2)
    assert np.array_equal(again, steps(fresh, 0.0, 50, STEP))


def test_set_state_leaves_the_error_state(new_host):
    host = new_host()
    host.start(**PARAMS)
    steps(host, 0.0, 20, STEP)
    state = host.fmu.getFMUstate()
    assert host.call("doStep", 0.0, STEP) == ERROR  # wrong time: the error state
    assert host.call("doStep", 20 * STEP, STEP) == ERROR  # nothing goes any more
    host.fmu.setFMUstate(state)
    after_error = steps(host, 20 * STEP, 30, STEP)
    host.fmu.setFMUstate(state)
    assert np.array_equal(after_error, steps(host, 20 * STEP, 30, STEP))
    host.fmu.freeFMUstate(state)


def test_reset_run_equals_a_fresh_run(new_host, model_description):
    fresh = new_host()
    fresh.start(**PARAMS)
    expected = steps(fresh, 0.0, 200, STEP)
    host = new_host()
    host.start(tolerance=1e-4, duty=0.2, model=2, N_L=4, p_supply=0.3e6)
    steps(host, 0.0, 30, STEP)
    assert host.call("reset") == OK
    # every settable variable is back at its start value
    for v in model_description.modelVariables:
        if v.causality in ("parameter", "input"):
            getter = {"Real": host.fmu.getReal, "Boolean": host.fmu.getBoolean}.get(
                v.type, host.fmu.getInteger)
            start = {"true": 1, "false": 0}.get(v.start, v.start)
            assert getter([v.valueReference])[0] == float(start), v.name
    host.start(**PARAMS)
    assert np.array_equal(steps(host, 0.0, 200, STEP), expected)


def test_restore_brings_back_the_inputs(new_host):
    """Inputs are part of the state: changed after it was taken, they are undone."""
    host = new_host()
    host.start(tolerance=ROLLBACK_TOLERANCE, **PARAMS)
    steps(host, 0.0, 20, STEP)
    state = host.fmu.getFMUstate()
    first = steps(host, 20 * STEP, 30, STEP)
    assert host.set(p_supply=0.3e6, duty=0.9) == OK
    changed = steps(host, 50 * STEP, 30, STEP)
    host.fmu.setFMUstate(state)
    assert host.get(["p_supply", "duty"]) == [P_SUPPLY, 0.5]
    again = steps(host, 20 * STEP, 30, STEP)
    host.fmu.setFMUstate(state)
    assert np.array_equal(again, steps(host, 20 * STEP, 30, STEP))
    assert not np.array_equal(changed[-1], again[-1])
    np.testing.assert_allclose(again[:, 0], first[:, 0], rtol=ROLLBACK_RTOL)
    host.fmu.freeFMUstate(state)
