"""Inputs set in the middle of a run, as the fits drive the core: the core's numbers are
pam.fmu's driven by fmpy with the same input steps, to the bit; the loop's supply is set
like an unconnected input; bad sets are refused with a message naming them."""

import fmpy
import numpy as np
import pytest

from pam import calibration as cal
from pam.engine import core, fmu_path, loop_fmu_path
from pam.loop import STEP, Loop, LoopCore, unit_variable

T = np.arange(0, 1.5 + 1e-9, 1e-3)
STEPS = {"duty": ((0.0, 0.5), (0.5, 0.7)), "p_supply": ((0.0, 5e5), (1.0, 4e5))}


def test_the_open_loop_plant_is_the_fmu_driven_by_fmpy_to_the_bit():
    inputs = {name: cal.synthetic.commanded(cal.Rig({}, commands=STEPS), name, T)
              for name in STEPS}
    rows = [(0.0, 5e5, 0.5), (0.5, 5e5, 0.5), (0.5, 5e5, 0.7), (1.0, 5e5, 0.7),
            (1.0, 4e5, 0.7), (1.5, 4e5, 0.7)]
    signals = np.array(rows, dtype=[("time", float), ("p_supply", float), ("duty", float)])
    fmu = fmpy.simulate_fmu(str(fmu_path()), stop_time=1.5, step_size=1e-3,
                            output_interval=1e-3, relative_tolerance=1e-8, input=signals,
                            output=["p2"])
    plant = cal.OpenLoop({}, cal.changes(T, inputs), rtol=1e-8)
    assert np.array_equal(plant.simulate({}, T)["p2"], fmu["p2"])


def test_a_core_run_refuses_a_bad_input():
    with core.Run({}) as run:
        with pytest.raises(core.CoreError, match="duty = 1.5 is not accepted"):
            run.set_input("duty", 1.5)
        with pytest.raises(core.CoreError, match="variable .* is not an input"):
            run.set_input("zeta", 20.0)
        with pytest.raises(core.CoreError, match="unknown input 'pressure'"):
            run.set_input("pressure", 1.0)
        run.set_input("p_supply", 4e5)  # and a good one is taken
        run.advance(np.array([0.01]))


def test_the_loop_takes_its_supply_and_refuses_a_fed_input():
    base = Loop.with_overrides({}).unit_values()
    with (LoopCore(base, STEP) as changed, LoopCore(base, STEP) as kept,
          LoopCore(base, STEP) as alone):
        for loop in (changed, kept, alone):
            loop.advance(100, keep=False)
        changed.set_input("pam", "p_supply", 4e5)
        kept.set_input("pam", "p_supply", 5e5)  # its value: no change, no restart
        a, b, c = changed.advance(200), kept.advance(200), alone.advance(200)
        assert np.array_equal(b, c)
        assert a["p2"][-1] < c["p2"][-1] - 5e3  # 20 ms on a supply 100 kPa lower
        with pytest.raises(core.CoreError, match="fed by the loop"):
            changed.set_input("pam", "duty", 0.3)
        with pytest.raises(core.CoreError, match="p_supply = -1: unit 0 refuses the value"):
            changed.set_input("pam", "p_supply", -1.0)
        with pytest.raises(core.CoreError, match="unit 'valve' is not one of"):
            changed.set_input("valve", "p_supply", 1.0)
    # a unit's row is its FMU's variable: start and bounds as muscle.fmu declares them
    declared = {v.name: v for v in fmpy.read_model_description(
        str(loop_fmu_path("muscle.fmu"))).modelVariables}["c"]
    row = unit_variable("muscle", "c")
    assert (row["start"], row["min"]) == (float(declared.start), float(declared.min))
    assert unit_variable("pam", "p_supply")["causality"] == "input"
