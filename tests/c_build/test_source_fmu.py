"""The source FMU: pam.fmu with binaries/ removed, compiled from its <SourceFiles> by
fmpy's build function, as a user on another platform would. The result must export
only the fmi2* functions, record its libm dependency, load in a master that has no libm
of its own, pass fmpy's validation, and compute bit for bit what the CMake build's
binaries/linux64/pam.so computes."""

import platform
import shutil
import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import extract
from fmpy.build import build_platform_binary
from fmpy.util import create_zip_archive
from fmpy.validation import validate_fmu
from support.checkout import BUILD

# The reference is the CMake build's linux64 (x86-64) binary: elsewhere there is nothing
# to compare with. fmpy names the folder linux64 on 64-bit ARM as well, hence the check
# of the machine.
pytestmark = [pytest.mark.slow, pytest.mark.skipif(
    not (sys.platform.startswith("linux") and platform.machine() == "x86_64"),
    reason="the CMake-built reference binary is linux64 on x86-64")]

# What a user must pass: fmpy's CMake project leaves every symbol visible (SUNDIALS' too)
# and links no libm, so the binary would only load into a process that has libm already.
CMAKE_OPTIONS = {"CMAKE_C_VISIBILITY_PRESET": "hidden", "CMAKE_C_STANDARD_LIBRARIES": "-lm"}

BINARY = Path("binaries") / "linux64" / "pam.so"
FMI_SCRIPT = BUILD / "fmi_script"
STOP, STEP = 0.5, 1e-3
STEPS = 500  # communication steps of STEP up to STOP

# Each runs different code: both models, the three waveforms, the dense (N = 1) and band
# (N > 1) linear solvers of BDF, Adams with fixed-point iteration, both capacitances,
# both friction laws, the eq. 24 option. None is the default experiment, so that a start
# value that did not reach the FMU shows up as a run equal to the default one.
CONFIGURATIONS = {
    "model1-square-dense": {"model": 1, "waveform": 1, "duty": 0.3, "n": 25},
    "model2-sine-adiabatic": {"model": 2, "waveform": 2, "capacitance": 2},
    "model1-direct-band-reynolds": {"model": 1, "waveform": 3, "N_L": 8, "N_0": 8,
                                    "friction": 2},
    "model1-sine-adams-GfromML": {"model": 1, "waveform": 2, "solver": 2, "max_order": 8,
                                  "G_from_mL": True},
    "model2-square-band-adiabatic-reynolds": {"model": 2, "waveform": 1, "N_L": 16,
                                              "capacitance": 2, "friction": 2},
    "model1-square-segments-adams": {"model": 1, "waveform": 1, "N_L": 4, "N_0": 3,
                                     "solver": 2},
}


def constant_outputs(config: dict) -> set[str]:
    """The outputs that stay constant by construction: everything else must vary."""
    constant = set()
    if config.get("model") == 2:
        constant.add("v0")  # the lumped bladder has no gas velocity
    if config.get("waveform") == 3:
        constant.add("pS")  # direct: the valve outlet is the constant p_supply
    return constant


def run(command: list[str], **kwargs) -> str:
    return subprocess.run(command, capture_output=True, text=True, check=True,
                          **kwargs).stdout


def needed(library: Path) -> list[str]:
    dynamic = run(["readelf", "-d", str(library)])
    return [line.split("[")[1].rstrip("]") for line in dynamic.splitlines()
            if "(NEEDED)" in line]


def exported(library: Path) -> set[str]:
    symbols = run(["nm", "-D", "--defined-only", str(library)])
    return {line.split()[-1] for line in symbols.splitlines() if line.strip()}


@pytest.fixture(scope="module")
def rebuilt(fmu_file, tmp_path_factory) -> Path:
    """pam.fmu unpacked, its binaries removed and linux64/pam.so compiled by fmpy: once
    for the module, since the compile takes about ten seconds."""
    root = tmp_path_factory.mktemp("source_fmu")
    unzipdir = root / "fmu"
    build_dir = root / "build"
    build_dir.mkdir()
    extract(str(fmu_file), unzipdir=str(unzipdir))
    shutil.rmtree(unzipdir / "binaries")
    # fmpy resolves the source paths against its own CMake project: they must be
    # absolute; it may add to the options it is given, hence a copy
    build_platform_binary(unzipdir.resolve(), build_dir=build_dir.resolve(),
                          cmake_options=dict(CMAKE_OPTIONS))
    return unzipdir


@pytest.fixture(scope="module")
def reported(model_description) -> list:
    """The variables to compare: the outputs p2, F2 and every local of the description."""
    variables = [v for v in model_description.modelVariables
                 if v.causality in ("output", "local")]
    assert {"p2", "F2"} <= {v.name for v in variables}
    assert sum(v.causality == "local" for v in variables) >= 10
    return variables


def simulate(unzipdir: Path, config: dict, names: list[str]) -> np.ndarray:
    return fmpy.simulate_fmu(str(unzipdir), start_values=dict(config), stop_time=STOP,
                             step_size=STEP, output_interval=STEP, output=names)


def test_binaries_hold_only_the_compiled_library(rebuilt):
    files = sorted(p.relative_to(rebuilt).as_posix()
                   for p in (rebuilt / "binaries").rglob("*") if p.is_file())
    assert files == [BINARY.as_posix()]


def test_compiled_library_exports_only_the_fmi2_functions(rebuilt, unzipped):
    ours = exported(rebuilt / BINARY)
    assert {"fmi2Instantiate", "fmi2DoStep", "fmi2GetReal", "fmi2SerializeFMUstate"} <= ours
    assert sorted(s for s in ours if not s.startswith("fmi2")) == []
    # the same interface as the CMake build's, whose version script states it
    assert ours == exported(unzipped / BINARY)


def test_compiled_library_records_libm(rebuilt):
    assert "libm.so.6" in needed(rebuilt / BINARY)


def script(config: dict, model_description, variables: list) -> str:
    """An fmi_script call script: the configuration, initialisation, STEPS steps."""
    by_name = {v.name: v for v in model_description.modelVariables}
    kinds = {"Real": "real", "Integer": "integer", "Enumeration": "integer",
             "Boolean": "boolean"}
    lines = ["instantiate"]
    for name, value in config.items():
        kind = kinds[by_name[name].type]
        text = repr(float(value)) if kind == "real" else str(int(value))
        lines.append(f"{kind} {by_name[name].valueReference} {text}")
    vrs = " ".join(str(v.valueReference) for v in variables)
    lines += ["setup 1e-6 0", "enter", "exit", f"step {STEP!r} {STEPS} {vrs}", "terminate",
              "free"]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("config", CONFIGURATIONS.values(), ids=CONFIGURATIONS.keys())
def test_c_master_without_libm_loads_it_and_reads_the_same_values(
        rebuilt, unzipped, model_description, reported, config):
    # a process without libm of its own: a library that does not record its libm
    # dependency fails to load here (undefined exp, pow, ...), while it loads in Python,
    # which has libm already; RTLD_NOW also fails on any symbol <SourceFiles> left out.
    # The two binaries run in separate processes, so neither can stand in for the other.
    assert FMI_SCRIPT.is_file(), f"{FMI_SCRIPT} is missing: build it with scripts/setup.sh"
    assert not [n for n in needed(FMI_SCRIPT) if n.startswith("libm.")]
    calls = script(config, model_description, reported)
    transcripts = {}
    for name, binary in (("source", rebuilt / BINARY), ("cmake", unzipped / BINARY)):
        done = subprocess.run([str(FMI_SCRIPT), str(binary), model_description.guid],
                              input=calls, capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, f"{name}: {done.stdout[-2000:]}{done.stderr[-2000:]}"
        transcripts[name] = done.stdout.splitlines()
    ours = transcripts["source"]
    assert "status exit 0" in ours and "status step 0" in ours, "\n".join(ours[-20:])
    rows = [line.split()[1:] for line in ours if line.startswith("row ")]
    assert len(rows) == STEPS and all(len(r) == 1 + len(reported) for r in rows)
    p2 = [float(r[1 + [v.name for v in reported].index("p2")]) for r in rows]
    assert max(p2) > min(p2)
    # 17 significant digits: equal text is equal doubles
    assert ours == transcripts["cmake"]


@pytest.fixture(scope="module")
def default_p2(unzipped) -> np.ndarray:
    return simulate(unzipped, {}, ["p2"])["p2"]


@pytest.mark.parametrize("config", CONFIGURATIONS.values(), ids=CONFIGURATIONS.keys())
def test_fmpy_results_are_bit_identical_to_the_cmake_build(rebuilt, unzipped, reported,
                                                            default_p2, config):
    names = [v.name for v in reported]
    ours = simulate(rebuilt, config, names)
    theirs = simulate(unzipped, config, names)
    assert len(ours) == len(theirs) == STEPS + 1
    assert np.array_equal(ours["time"], theirs["time"])
    # the configuration reached the FMU, and the comparison is of moving values
    assert not np.array_equal(theirs["p2"], default_p2)
    varying = {n for n in names if np.ptp(theirs[n]) > 0}
    assert varying == set(names) - constant_outputs(config)
    differing = [n for n in names
                 if not np.array_equal(ours[n], theirs[n])]  # atol = rtol = 0
    assert differing == [], {n: float(np.max(np.abs(ours[n] - theirs[n]))) for n in differing}


def test_rebuilt_fmu_passes_fmpy_validation(rebuilt, tmp_path):
    archive = tmp_path / "pam-source-built.fmu"
    create_zip_archive(archive, rebuilt)
    assert validate_fmu(str(archive)) == []
    assert fmpy.supported_platforms(str(archive)) == ["c-code", "linux64"]
