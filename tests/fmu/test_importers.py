"""Importers other than fmpy: OSP's libcosim (libcosimpy, from PyPI) runs pam.fmu and
agrees with fmpy on p2; fmu-manipulation-toolbox's `fmutool -check` finds nothing
against FMI 2.0 in any of the project's packages."""

import subprocess
import sys
import zipfile

import fmpy
import numpy as np
import pytest
from support.fmus import FMUS, NAMES

# Slow tier (external importers (libcosim, fmutool) in child processes).
pytestmark = pytest.mark.slow

# libcosim counts time in integer nanoseconds and converts with t = ns / 1e9. A step of
# 1/512 s is 1953125 ns exactly, and every multiple of it is exact in binary: both
# masters then hand the FMU the very same communication points, bit for bit.
STEP_NS = 1_953_125
STEP = STEP_NS / 1e9
N_STEPS = 256  # 0.5 s, the default experiment
P2_VR = 10


def libcosim_p2(fmu_file) -> np.ndarray:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)  # it warns that it ignores Enumerations
    execution = CosimExecution.from_step_size(STEP_NS)
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_file),
                                                      instance_name="pam"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    names = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    assert names["p2"] == P2_VR
    p2 = []
    for _ in range(N_STEPS):
        assert execution.step(1)
        p2.append(observer.last_real_values(index, [P2_VR])[0])
    assert execution.status().current_time == N_STEPS * STEP_NS
    return np.array(p2)


def test_libcosim_p2_agrees_with_fmpy(fmu_file):
    cosim = libcosim_p2(fmu_file)
    r = fmpy.simulate_fmu(str(fmu_file), stop_time=N_STEPS * STEP, step_size=STEP,
                          output_interval=STEP, output=["p2"])
    assert len(r) == N_STEPS + 1
    np.testing.assert_array_equal(r["time"][1:], np.arange(1, N_STEPS + 1) * STEP)
    assert cosim.max() > 1.5 * cosim[0]  # the bladder fills: a real run, not a flat line
    np.testing.assert_allclose(cosim, r["p2"][1:], rtol=1e-9)


def fmutool_check(path) -> str:
    done = subprocess.run(
        [sys.executable, "-c", "import sys; from fmu_manipulation_toolbox.cli.fmutool import "
         "fmutool; sys.exit(fmutool())", "-input", str(path), "-check"],
        capture_output=True, text=True, timeout=120)
    return done.stdout + done.stderr


@pytest.mark.parametrize("fmu", NAMES)
def test_fmutool_check_finds_no_problem(fmu):
    out = fmutool_check(FMUS[fmu].file())
    assert "This FMU seems to be compliant with FMI-2.0." in out, out
    assert "No semantic error against the FMI-2 standard." in out, out
    problems = [line for line in out.splitlines() if line.startswith(("ERROR", "WARNING"))]
    assert problems == [], out


@pytest.fixture
def broken_fmu(fmu_file, tmp_path):
    """pam.fmu with a variable name used twice, which the checker must notice."""
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(fmu_file) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'name="F2"', b'name="p2"', 1)
            dst.writestr(item, data)
    return broken


def test_fmutool_check_would_report_a_problem(broken_fmu):
    out = fmutool_check(broken_fmu)
    assert "Name 'p2' is used by several variables" in out, out
