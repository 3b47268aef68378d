"""pam3.fmu, the FMI 3.0 co-simulation FMU of the same core as pam.fmu: fmpy validates it
and runs its default experiment; on the same communication grid its p2 and F2 equal
pam.fmu's; its profile arrays, sized by the structural parameters N_L and N_0 and read
through fmpy's fmi3GetFloat64, are the core's profile (pam.engine.core.Run.profile) and
state vector; a step with early return allowed comes back at every PWM edge and front
arrival, with the values the core has there."""

import ctypes
import subprocess
import sys
import xml.etree.ElementTree as ET

import fmpy
import numpy as np
import pytest
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu
from support.fmi3_host import Host
from support.fmus import FMUS, unzipped
from support.raw_fmi3 import ERROR, vrs

from pam.engine import core
from pam.engine import fmu as pam_fmu

SPEC = FMUS["pam3"]
STOP, STEP = SPEC.stop_time, SPEC.step_size
# both models, the three waveforms, one cell and segmented lines, the wall's memories
# (friction 3, capacitance 3), the switching valve with ISO orifices, Adams
CONFIGURATIONS = {
    "model1-square": {},
    "model1-sine": {"waveform": 2},
    "model1-direct-segments": {"waveform": 3, "N_L": 8, "N_0": 8},
    "model2-square": {"model": 2},
    "model2-sine-segmented-pipeline": {"model": 2, "waveform": 2, "N_L": 8},
    "model1-segments-unsteady-friction": {"N_L": 6, "N_0": 4, "friction": 3},
    "model1-segments-heat-exchange": {"N_L": 6, "N_0": 4, "capacitance": 3},
    "model2-segments-both-memories": {"model": 2, "N_L": 5, "friction": 3, "capacitance": 3},
    "valve-times-iso6358": {"t_open": 2e-3, "t_close": 3e-3, "orifice_S": 2, "b_S": 0.3},
    "adams-G-from-mL": {"solver": 2, "max_order": 8, "G_from_mL": True, "waveform": 2},
}
RELATIVE = 1e-9


def test_fmpy_validates_pam3_with_no_problem():
    assert validate_fmu(str(SPEC.file())) == []


def test_fmpy_simulate_runs_the_default_experiment(tmp_path):
    out = tmp_path / "default.csv"
    fmpy_cli = [sys.executable, "-c", "import sys; from fmpy.cli import main; sys.exit(main())",
                "simulate", str(SPEC.file()), "--output-file", str(out)]
    done = subprocess.run(fmpy_cli, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    header, *rows = out.read_text().splitlines()
    assert header.split(",")[:3] == ['"time"', '"p2"', '"F2"']
    assert len(rows) == round(STOP / STEP) + 1
    assert float(rows[-1].split(",")[0]) == pytest.approx(STOP)


@pytest.mark.parametrize("config", CONFIGURATIONS.values(), ids=CONFIGURATIONS.keys())
def test_p2_and_F2_equal_pam_fmu_on_the_same_grid(config):
    names = ("p2", "F2")
    fmi2 = pam_fmu.simulate(config, stop_time=STOP, step=STEP, outputs=names)
    fmi3 = pam_fmu.simulate(config, stop_time=STOP, step=STEP, outputs=names, fmi=3)
    np.testing.assert_array_equal(fmi2["time"], fmi3["time"])
    assert len(fmi3) == round(STOP / STEP) + 1
    assert np.ptp(fmi2["p2"]) > 0.1 * fmi2["p2"].min(), "p2 hardly moves: nothing is compared"
    for name in names:
        worst = float(np.max(np.abs(fmi3[name] - fmi2[name]) / np.abs(fmi2[name])))
        assert worst <= RELATIVE, (name, worst)


# -- the profile arrays, read through fmpy

PROFILE_CASES = {
    "model1-one-cell": {},
    "model1-segments": {"N_L": 8, "N_0": 6},
    "model1-segments-memories": {"N_L": 4, "N_0": 3, "friction": 3, "capacitance": 3},
    "model2-one-cell": {"model": 2},
    "model2-segmented-pipeline": {"model": 2, "N_L": 5},
}
TIMES = (0.0, 0.004, 0.0125, 0.031, 0.05)


def fmpy_instance(values: dict) -> tuple[FMU3Slave, dict]:
    md = fmpy.read_model_description(str(unzipped("pam3")))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=str(unzipped("pam3")),
                    modelIdentifier="pam3", instanceName="profiles")
    fmu.instantiate()
    rest = pam_fmu.configure(fmu, md, values)
    for name, value in rest.items():
        var = next(v for v in md.modelVariables if v.name == name)
        setter = {"Float64": fmu.setFloat64, "Boolean": fmu.setBoolean}.get(var.type,
                                                                           fmu.setInt64)
        setter([var.valueReference], [value])
    fmu.enterInitializationMode(tolerance=1e-6, startTime=0.0)
    fmu.exitInitializationMode()
    return fmu, vr


def segment_velocities(values: dict, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The segments' velocities in the state vector of segmented lines (docs/model.md,
    section 13): [m_in, pipeline nodes and segments, bladder nodes and segments]."""
    n_l, n_0 = values.get("N_L", 1), values.get("N_0", 1)
    nt = 6 if values.get("capacitance") == 3 else 0
    nf = 6 if values.get("friction") == 3 else 0
    stride = 2 + nt + nf
    pipe = [y[1 + (i - 1) * stride + 1 + nt] for i in range(1, n_l + 1)]
    if values.get("model") == 2:
        return np.array(pipe), np.zeros(n_0)
    base = 1 + n_l * stride + 1 + nt
    return np.array(pipe), np.array([y[base + (i - 1) * stride + 1 + nt]
                                     for i in range(1, n_0 + 1)])


@pytest.mark.parametrize("values", PROFILE_CASES.values(), ids=PROFILE_CASES.keys())
def test_profile_arrays_are_the_core_s_profile(values):
    n_l, n_0 = values.get("N_L", 1), values.get("N_0", 1)
    segmented = n_l > 1 or n_0 > 1
    fmu, vr = fmpy_instance(values)
    arrays = [vr[n] for n in ("p_pipeline", "v_pipeline", "p_bladder", "v_bladder")]
    scalars = [vr[n] for n in ("p12", "p1", "v", "v0")]
    run = core.Run(values)
    try:
        t = 0.0
        for t_next in TIMES:
            if t_next > t:
                fmu.doStep(t, t_next - t)
                t = t_next
            out = run.advance(np.array([t]))
            flat = np.array(fmu.getFloat64(arrays, 2 * n_l + 2 * n_0))
            p_pipe, v_pipe = flat[:n_l], flat[n_l:2 * n_l]
            p_blad, v_blad = flat[2 * n_l:2 * n_l + n_0], flat[2 * n_l + n_0:]
            p12, p1, v, v0 = fmu.getFloat64(scalars)
            pipeline, bladder = run.profile()
            # node 0 is the scalar p12 (p1): with it, every node of the core's profile
            np.testing.assert_allclose(np.r_[p12, p_pipe], pipeline, rtol=1e-12, atol=0)
            if values.get("model") == 2:  # one lumped volume: its pressure, no velocity
                np.testing.assert_allclose(np.r_[p1, p_blad], np.full(n_0 + 1, bladder[0]),
                                           rtol=1e-12, atol=0)
                assert np.all(v_blad == 0.0) and v0 == 0.0
            else:
                np.testing.assert_allclose(np.r_[p1, p_blad], bladder, rtol=1e-12, atol=0)
            if segmented:
                y, _ = run.state()
                pipe_v, blad_v = segment_velocities(values, y)
                np.testing.assert_allclose(v_pipe, pipe_v, rtol=1e-12, atol=0)
                np.testing.assert_allclose(v_blad, blad_v, rtol=1e-12, atol=0)
            # the first segments' velocities are the scalar locals v and v0, as in pam.fmu
            assert v_pipe[0] == v and (values.get("model") == 2 or v_blad[0] == v0)
            np.testing.assert_allclose([v, v0], [out["v"][0], out["v0"][0]], rtol=1e-12, atol=0)
        assert np.ptp(p_pipe) > 0 or n_l == 1
    finally:
        run.close()
        fmu.terminate()
        fmu.freeInstance()


def test_one_call_reads_p12_and_the_array_as_every_node():
    host = Host()
    host.start(N_L=7, N_0=3)
    assert host.step(0.01) == 0
    nodes = host.get(["p12", "p_pipeline"])
    assert len(nodes) == 8
    assert nodes[0] == host.get(["p12"])[0] and nodes[1:] == host.get(["p_pipeline"])
    assert nodes[-1] == host.get(["p22"])[0]  # node N_L ends the pipeline
    host.close()


def test_structural_parameters_size_the_arrays():
    host = Host()
    assert [host.length(n) for n in ("p_pipeline", "v_bladder")] == [1, 1]
    assert host.configure(N_L=12, N_0=5) == 0
    assert [host.length(n) for n in ("p_pipeline", "v_pipeline", "p_bladder", "v_bladder")] \
        == [12, 12, 5, 5]
    # before initialization: the initial state, every node at p_init
    assert host.get(["p_pipeline", "p_bladder"]) == [98000.0] * 17
    out = (ctypes.c_double * 12)()
    assert host("GetFloat64", vrs(host.vr["p_pipeline"]), 1, out, 1) == ERROR
    assert "nValues = 1, but the variables of vr hold 12 values" in host.errors()[-1]
    host.close()


def test_modelDescription_declares_arrays_over_the_structural_parameters():
    root = ET.parse(SPEC.xml).getroot()
    by_vr = {v.get("valueReference"): v for v in root.find("ModelVariables")}
    arrays = {v.get("name"): v for v in root.find("ModelVariables") if v.find("Dimension")
              is not None}
    assert set(arrays) == {"p_pipeline", "v_pipeline", "p_bladder", "v_bladder"}
    for name, v in arrays.items():
        size = by_vr[v.find("Dimension").get("valueReference")]
        assert size.get("name") == ("N_L" if "pipeline" in name else "N_0")
        assert size.tag == "UInt64" and size.get("causality") == "structuralParameter"
        assert v.tag == "Float64" and v.get("causality") == "output"
    outputs = {o.get("valueReference") for o in root.find("ModelStructure").iter("Output")}
    assert {by_vr[o].get("name") for o in outputs} == {"p2", "F2", *arrays}


# -- early return at the unit's events


def run_early(values: dict, stop: float, h: float, allowed: bool = True) -> tuple[list, list]:
    host = Host(early_return=allowed)
    host.start(**values)
    times, p2 = [], []
    while host.time < stop - 1e-12:
        assert host.step(min(h, stop - host.time)) == 0, host.errors()
        times.append((host.time, host.early))
        p2.append(host.get(["p2", "F2"]))
    host.close()
    return times, p2


def test_an_early_return_lands_on_every_pwm_edge_and_front_arrival():
    stop = 0.1
    times, values = run_early({}, stop, 0.1)
    n, duty, front = 40.0, 0.5, 2.0 / 340.0  # L = L0 = 2 m, c = 340 m/s: one arrival time
    # the periods start at k/n and close at (k + duty)/n; 4/n = 0.1 is the step's own end
    edges = sorted({k / n for k in range(1, 4)} | {(k + duty) / n for k in range(4)} | {front})
    assert [t for t, _ in times] == pytest.approx(edges + [stop], rel=1e-12, abs=0)
    assert [early for _, early in times] == [True] * len(edges) + [False]
    # the values at the returns are the core's at those times
    grid = np.array([0.0] + [t for t, _ in times])
    reference, _ = core.simulate({}, grid)
    np.testing.assert_allclose(np.array(values)[:, 0], reference["p2"][1:], rtol=1e-9, atol=0)
    np.testing.assert_allclose(np.array(values)[:, 1], reference["F2"][1:], rtol=1e-9, atol=0)


def test_without_early_return_allowed_a_step_is_never_cut():
    times, _ = run_early({}, 0.1, 0.1, allowed=False)
    assert times == [(pytest.approx(0.1, rel=1e-15), False)]


def test_a_model_without_events_never_returns_early():
    times, _ = run_early({"waveform": 3, "N_L": 4, "N_0": 4}, 0.05, 0.05)
    assert times == [(pytest.approx(0.05, rel=1e-15), False)]


def test_an_early_return_on_a_communication_grid_changes_nothing():
    """Early returns between grid points add points; the grid's own values stay the
    core's, so a master that wants the edges loses nothing by asking for them."""
    host = Host(early_return=True)
    host.start(duty=0.3, n=25.0)
    grid_values = []
    for k in range(1, 51):
        while host.time < k * 2e-3 - 1e-12:
            assert host.step(k * 2e-3 - host.time) == 0
        grid_values.append(host.get(["p2"])[0])
    host.close()
    reference, _ = core.simulate({"duty": 0.3, "n": 25.0}, np.arange(51) * 2e-3)
    np.testing.assert_allclose(grid_values, reference["p2"][1:], rtol=1e-9, atol=0)
