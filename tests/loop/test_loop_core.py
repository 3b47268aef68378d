"""The closed loop's units stepped in process (pam.loop.in_process, c_src/core/pam_loop.c):
the numbers of the FMUs co-simulated by fmpy's SSP support, to the bit; a state that
restores; bad values refused with a message that names them."""

import numpy as np
import pytest

from pam.engine.core import CoreError
from pam.loop import RUNNERS, STEP, pack
from pam.loop.cosimulation import run_fmpy_ssp
from pam.loop.in_process import TRACE, LoopCore
from pam.loop.system import Loop


@pytest.mark.parametrize("overrides", [{}, {"n": 25.0, "N_L": 4, "N_0": 4},
                                       {"pam.model": 2, "K_i": 5.0, "p_supply": 4e5}])
def test_the_units_in_process_step_as_the_fmus_co_simulated(tmp_path, overrides):
    stop = 0.08
    ssp = pack(Loop.with_overrides(overrides), tmp_path / "loop.ssp", stop_time=stop)
    reference = run_fmpy_ssp(ssp, stop, STEP, clock="container")
    got = RUNNERS["core"](ssp, stop, STEP)
    # the load moves and the controller acts on it: the feedback is in the numbers
    assert np.ptp(reference["x"]) > 1e-3 and np.ptp(reference["duty"]) > 1e-3
    for name in ("time", *TRACE):
        np.testing.assert_array_equal(got[name], reference[name], err_msg=name)


def _loop(**values: dict[str, float]) -> LoopCore:
    return LoopCore({**Loop.with_overrides({}).unit_values(), **values}, STEP)


def test_a_saved_state_restores_the_loop():
    with _loop() as loop:
        loop.advance(1200, keep=False)
        state = loop.save()
        ahead = loop.advance(600)
        loop.restore(state)
        again = loop.advance(600)
    np.testing.assert_array_equal(again["time"], ahead["time"])
    # a restore restarts the solvers (as fmi2SetFMUstate does), so the steps differ
    # within the solvers' tolerance, not more
    np.testing.assert_allclose(again["x"], ahead["x"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(again["p2"], ahead["p2"], rtol=1e-5)


def test_the_state_layout_is_the_api_s():
    with _loop() as loop:
        loop.advance(50, keep=False)
        state, (pam, muscle, controller) = loop.save(), loop.offsets
        row = loop.read()
    assert state[0] == 50 and pam == 4
    assert state[pam] == pytest.approx(50 * STEP) == state[muscle] == state[controller]
    assert state[muscle + 1] == row["x"][0] and state[2] == pytest.approx(row["p2"][0])
    assert state[3] == row["x"][0]  # what controller.x receives


@pytest.mark.parametrize(("values", "message"), [
    ({"muscle": {"stroke": 1.0}}, "muscle has no variable 'stroke'"),
    ({"valve": {"x": 1.0}}, "unit 'valve' is not one of pam, muscle, controller"),
    ({"controller": {"K_p": -1.0}}, "K_p"),
    ({"pam": {"N_L": 2.5}}, "N_L"),
    ({"muscle": {"M": float("nan")}}, "M"),
])
def test_bad_values_are_refused_by_name(values, message):
    with pytest.raises(CoreError, match=message):
        LoopCore(values, STEP)


def test_a_bad_step_and_a_bad_state_are_refused_by_name():
    for step, shown in ((0.0, "step = 0"), (float("inf"), "step = inf"), (1e-13, "step = 1e-13")):
        with pytest.raises(CoreError, match=shown):
            LoopCore({}, step)
    with _loop() as loop:
        loop.advance(10, keep=False)
        state = loop.save()
        for index, value, message in [(0, 2.5, "step index 2.5"),
                                      (2, np.nan, "passed value 1 \\(p\\)"),
                                      (loop.offsets[1] + 1, np.inf, "unit 1"),
                                      (loop.offsets[0] + 5, np.nan, "unit 0")]:
            bad = state.copy()
            bad[index] = value
            with pytest.raises(CoreError, match=message):
                loop.restore(bad)
        with pytest.raises(CoreError, match="the state has 3 values"):
            loop.restore(state[:3])
        with pytest.raises(CoreError, match="steps = -1"):
            loop.advance(-1)
        loop.restore(state)  # and the loop goes on
        assert loop.advance(5)["time"][-1] == pytest.approx(15 * STEP)


def test_a_refused_state_leaves_the_loop_as_it_was():
    with _loop() as loop:
        loop.advance(300, keep=False)
        saved = loop.save()
        loop.advance(200, keep=False)
        now = loop.save()
        # the controller's part refused after pam's and the muscle's were accepted
        bad = saved.copy()
        bad[loop.offsets[2] + 1] = 0.5  # its last sample's index
        with pytest.raises(CoreError, match="unit 2"):
            loop.restore(bad)
        np.testing.assert_array_equal(loop.save(), now)
        # a step index that is not where the units are
        bad = saved.copy()
        bad[0] = 0
        with pytest.raises(CoreError, match="unit 0 is at t = 0.03"):
            loop.restore(bad)
        np.testing.assert_array_equal(loop.save(), now)
        ahead = loop.advance(3)
    np.testing.assert_allclose(ahead["time"], (501 + np.arange(3)) * STEP, rtol=1e-12)
