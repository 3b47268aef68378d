"""The closed loop against its independent reference: pam.loop.muscle's physics is that
of muscle.fmu and controller.fmu, the load is held where the muscle's force equals its
weight, and the co-simulation converges to the monolithic hybrid system of
pam.loop.monolithic at first order in the communication step."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from pam.engine import loop_fmu_path
from pam.loop import Task, build_container, muscle, pack, positioning, run_trace
from pam.loop.cosimulation import run_container
from pam.loop.metrics import window_bounds
from pam.loop.monolithic import simulate_loop
from pam.loop.system import Loop

SETTINGS = {"L_n": 2.0, "c": 300.0, "M": 5.0}  # the loop's muscle and load


def _starts(name: str) -> dict[str, float]:
    description = read_model_description(str(loop_fmu_path(name)))
    return {v.name: float(v.start) for v in description.modelVariables
            if v.causality in ("parameter", "input")}


def test_the_reference_defaults_are_the_fmus():
    assert _starts("muscle.fmu") == {"p": 0.098e6, **muscle.DEFAULTS}
    assert _starts("controller.fmu") == muscle.CONTROLLER_DEFAULTS


def test_the_load_follows_the_same_law():
    """muscle.fmu alone at a held pressure, from rest on the lower stop, against
    scipy on pam.loop.muscle.load_rhs: the lift, the contact with the stop and the
    approach to equilibrium."""
    from scipy.integrate import solve_ivp

    m = muscle.full_params(SETTINGS)
    p = 3.6e5
    t = np.linspace(0.0, 1.5, 1501)
    fmu = simulate_fmu(str(loop_fmu_path("muscle.fmu")), start_values={**SETTINGS, "p": p},
                       stop_time=1.5, output_interval=1e-3, relative_tolerance=1e-10,
                       output=["x", "F"])
    sol = solve_ivp(lambda _, y: muscle.load_rhs(m, p, y[0], y[1]), (0.0, 1.5), [0.0, 0.0],
                    method="Radau", rtol=1e-11, atol=[1e-12, 1e-11], t_eval=t)
    assert np.abs(fmu["x"] - sol.y[0]).max() < 1e-7
    assert fmu["x"][-1] > 0.05  # it lifted the load
    forces = [muscle.force(m, p, x / m["L_n"]) for x in fmu["x"]]
    np.testing.assert_allclose(fmu["F"], forces, rtol=1e-12, atol=1e-9)


def test_the_volume_law_is_the_braid_of_the_force_law():
    """-dV/dL of the ideal braid is the force law's pull per pascal without the end
    effect (epsilon = 1): the volume `pam loop` states the swing of is that braid's."""
    m = muscle.full_params({**SETTINGS, "epsilon": 1.0})
    h = 1e-6
    for kappa in (0.0, 0.03, 0.1, 0.2):
        dv_dkappa = (muscle.bladder_volume(m, kappa + h) -
                     muscle.bladder_volume(m, kappa - h)) / (2 * h)
        assert dv_dkappa / m["L_n"] == pytest.approx(muscle.braid(m, kappa), rel=1e-7)
    assert muscle.bladder_volume(m, 0.0) == pytest.approx(np.pi * 0.01 ** 2 / 4 * 2.0)


def test_the_controller_follows_the_same_law():
    """controller.fmu alone, one sample per period, against pam.loop.muscle.Controller
    through the band, the clip and the integral."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    params = {"x_target": 0.05, "K_p": 20.0, "K_i": 40.0, "band": 0.002, "n": 25.0}
    lifts = [0.0, 0.01, 0.03, 0.049, 0.051, 0.06, 0.07, 0.04, 0.02, 0.045, 0.0495, 0.08]
    law = muscle.Controller.from_params(params)
    expected = [(law.sample(x), law.integral) for x in lifts]
    path = loop_fmu_path("controller.fmu")
    description = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in description.modelVariables}
    folder = extract(str(path))
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=folder, instanceName="c",
                    modelIdentifier=description.coSimulation.modelIdentifier)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr[k] for k in params], list(params.values()))
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    got = []
    for k, x in enumerate(lifts):
        fmu.setReal([vr["x"]], [x])
        # the sample of this period start, taken with the input as set now
        got.append(tuple(fmu.getReal([vr["duty"], vr["integral"]])))
        fmu.doStep(k / 25.0, 1 / 25.0)
    fmu.terminate()
    fmu.freeInstance()
    np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-15)
    assert {d for d, _ in expected} >= {0.0, 1.0}  # the band and the clip were met


def test_a_held_pressure_holds_the_load_where_its_force_equals_the_weight():
    """The static check on the muscle: the holding pressure of pam.loop.muscle for a lift
    x* applied to muscle.fmu; the load settles at x*, and the force there is M g."""
    m = muscle.full_params(SETTINGS)
    target = 0.07
    p = muscle.holding_pressure(m, target)
    fmu = simulate_fmu(str(loop_fmu_path("muscle.fmu")), start_values={**SETTINGS, "p": p},
                       stop_time=4.0, output_interval=1e-2, relative_tolerance=1e-10,
                       output=["x", "F", "v"])
    assert fmu["x"][-1] == pytest.approx(target, abs=1e-7)
    assert fmu["F"][-1] == pytest.approx(m["M"] * m["g"], rel=1e-6)
    assert abs(fmu["v"][-1]) < 1e-6


def test_at_the_positioning_point_the_mean_force_is_the_weight():
    """The static check in the loop: once the load holds its position under a held
    duty, the muscle's force averaged over whole PWM periods carries the weight (the
    means of M x'' and c x' vanish over a repeating period, no stop is touched)."""
    task = Task(stop_time=3.0, step=1e-4)
    trace = run_trace(task)
    loop = task.loop
    result = positioning(trace, loop.n, loop.values["x_target"])
    assert result.periodic
    (first, _), *_, (_, last) = window_bounds(trace["time"], loop.n)
    window = slice(first, last + 1)
    assert np.ptp(trace["duty"][window]) < 1e-4  # a held duty
    t, force = trace["time"][window], trace["F"][window]
    mean = np.trapezoid(force, t) / (t[-1] - t[0])
    load = loop.unit_values()["muscle"]
    weight = load["M"] * muscle.DEFAULTS["g"]
    assert mean == pytest.approx(weight, rel=2e-3)
    assert 0.0 < result.x_inf < loop.values["x_target"]


@pytest.mark.slow
def test_the_cosimulation_converges_to_the_reference_at_first_order(tmp_path):
    """1 s of the default loop: the lift of the container (units at rtol 1e-10) at
    steps of 1, 0.1 and 0.01 ms against the reference, on the 1 ms grid."""
    stop = 1.0
    loop = Loop()
    units = loop.unit_values()
    pam = {k: v for k, v in units["pam"].items() if k not in ("N_L", "N_0")}
    grid = np.arange(1001) * 1e-3
    ref = simulate_loop(pam, units["muscle"], units["controller"], grid, rtol=1e-10)
    ssp = pack(loop, tmp_path / "loop.ssp", stop_time=stop)
    errors = []
    for step in (1e-3, 1e-4, 1e-5):
        container = build_container(ssp, tmp_path / f"loop_{step:g}.fmu", step)
        trace = run_container(container, stop, step, tolerance=1e-10)
        every = round(1e-3 / step)
        errors.append(np.abs(trace["x"][::every] - ref["x"]).max())
    orders = np.log10(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all((orders > 0.9) & (orders < 1.1)), (errors, orders)
    assert errors[-1] < 5e-6
