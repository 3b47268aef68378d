"""The win64 binaries of the project's FMUs under wine, against their linux64 binaries:
the same call scripts through the C master of tests/c/fmi_script.c, built for each
platform and speaking FMI 2.0 or 3.0 as the binary does, give the same runs (pam.fmu's
and pam3.fmu's p2 and muscle.fmu's lift to 1e-4 relative at every communication point,
controller.fmu's duty to the bit) and the same statuses and logger messages for each
FMU's bad-input matrix (what each DLL imports and exports: test_win64_dll.py). fmpy is
not used on the win64 side: driving a win64 binary through wine, it hangs at times."""

import difflib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from support.fmus import FMUS, MATRIX_NAMES, open_minimum, unzipped
from support.matrix_fmi import dialect
from support.matrix_probe import build_rows
from support.matrix_rows import read_variables, value_rows
from support.raw_fmi import DISCARD, ERROR
from support.wine_master import (
    LINUX_MASTER,
    Run,
    Wine,
    linux_run,
    log_entry,
    matrix_script,
    rows,
    sections,
    statuses,
    translate,
)

# Slow tier (wine starts a Windows process per run).
pytestmark = pytest.mark.slow

NAMES = MATRIX_NAMES
VARIABLES = {fmu: read_variables(FMUS[fmu].xml, open_minimum(fmu)) for fmu in NAMES}
VRS = {fmu: {v.name: v.vr for v in VARIABLES[fmu]} for fmu in NAMES}
KINDS = {fmu: {v.name: v.kind for v in VARIABLES[fmu]} for fmu in NAMES}
XML = FMUS["pam"].xml
VR = VRS["pam"]

# -- fixtures


@pytest.fixture(scope="session")
def wine() -> Wine:
    w = Wine()
    problem = w.missing()
    if problem:
        pytest.fail(problem)
    prepared = w.prepare()
    usage = ["usage: fmi_script BINARY GUID < script"]
    assert prepared.returncode == 2 and prepared.lines == usage, \
        "wine cannot run the win64 master (is wine64 installed?)\n" + prepared.tail()
    return w


def binaries_of(fmu: str) -> dict[str, Path]:
    found = {"linux64": FMUS[fmu].binary(unzipped(fmu)),
             "win64": FMUS[fmu].binary(unzipped(fmu), windows=True)}
    for platform, path in found.items():
        assert path.is_file(), f"{fmu}.fmu has no {platform} binary"
    assert LINUX_MASTER.is_file(), f"{LINUX_MASTER} is missing: build with scripts/setup.sh"
    return found


def guid_of(fmu: str) -> str:
    """The GUID (FMI 2.0) or instantiation token (FMI 3.0) of the packaged description."""
    root = ET.parse(unzipped(fmu) / "modelDescription.xml").getroot()
    return root.get(dialect(FMUS[fmu]).token_attribute)


@pytest.fixture(scope="session")
def binaries() -> dict[str, Path]:
    return binaries_of("pam")


@pytest.fixture(scope="session")
def guid() -> str:
    return guid_of("pam")


def both(wine: Wine, binaries: dict[str, Path], guid: str, script: str) -> tuple[Run, Run]:
    """The script's transcripts on linux64 and on win64; both masters must finish it."""
    linux = linux_run(binaries["linux64"], guid, script)
    win = wine.run(binaries["win64"], guid, script)
    assert linux.returncode == 0, linux.tail()
    assert win.returncode == 0, win.tail()
    # neither binary writes to stderr (WINEDEBUG=-all keeps wine's own notes away)
    assert linux.stderr == "" and win.stderr == "", (linux.stderr, win.stderr)
    return linux, win


def first_differences(a: list[str], b: list[str]) -> str:
    return "\n".join(list(difflib.unified_diff(a, b, "linux64", "win64", lineterm=""))[:40])


# -- (a) simulations: both models, the three waveforms, one and eight segments

# the FMU's default experiment: 0.5 s (twenty PWM periods) in steps of 1 ms
EXPERIMENT = ET.parse(XML).getroot().find("DefaultExperiment").attrib
STOP, STEP = float(EXPERIMENT["stopTime"]), float(EXPERIMENT["stepSize"])
STEPS = round(STOP / STEP)
OUTPUTS = ("p2", "F2", "pS")
CONFIGS = [(model, waveform, segments) for model in (1, 2) for waveform in (1, 2, 3)
           for segments in (1, 8)]


# what sets and reads each type in a script (FMI 3.0: Int64 for an Enumeration)
SCRIPT_WORDS = {"Integer": "integer", "Enumeration": "integer", "Int32": "integer",
                "UInt64": "uint64"}


def simulation_script(model: int, waveform: int, segments: int, fmu: str = "pam") -> str:
    # Model 2 has a lumped bladder: only its pipeline is segmented
    values = {"model": model, "waveform": waveform, "N_L": segments,
              "N_0": segments if model == 1 else 1}
    vr, kind = VRS[fmu], KINDS[fmu]
    word = {n: "int64" if FMUS[fmu].fmi == 3 and kind[n] == "Enumeration"
            else SCRIPT_WORDS[kind[n]] for n in values}
    structural = [n for n in values if word[n] == "uint64"]
    lines = ["instantiate"]
    if structural:  # FMI 3.0: N_L and N_0 in configuration mode
        lines += ["configure", *(f"uint64 {vr[n]} {values[n]}" for n in structural),
                  "unconfigure"]
    lines += [f"{word[n]} {vr[n]} {x}" for n, x in values.items() if n not in structural]
    lines += [f"get_{word[n]} {vr[n]}" for n in values]
    return "\n".join([
        *lines,
        f"setup {EXPERIMENT['tolerance']} {EXPERIMENT['startTime']}",
        "enter",
        "exit",
        f"step {STEP!r} {STEPS} " + " ".join(str(vr[name]) for name in OUTPUTS),
        "terminate",
        "free",
    ]) + "\n"


SIMULATED = [(fmu, *config) for fmu in ("pam", "pam3") for config in CONFIGS]


@pytest.mark.parametrize(("fmu", "model", "waveform", "segments"), SIMULATED,
                         ids=[f"{f}-model{m}-waveform{w}-N{n}" for f, m, w, n in SIMULATED])
def test_simulation_agrees_with_linux64(wine, fmu, model, waveform, segments):
    linux, win = both(wine, binaries_of(fmu), guid_of(fmu),
                      simulation_script(model, waveform, segments, fmu))
    expected_values = [f"values {x}" for x in (model, waveform, segments,
                                               segments if model == 1 else 1)]
    for run in (linux, win):
        assert [x for x in run.lines if x.startswith("values ")] == expected_values, run.tail()
        assert statuses(run.lines)[0] == ("instantiate", "instance"), run.tail()
        assert all(code == "0" for _, code in statuses(run.lines)[1:]), run.tail()
    # everything but the numbers is the same text: calls, statuses, logger messages
    assert [x for x in linux.lines if not x.startswith("row ")] == \
        [x for x in win.lines if not x.startswith("row ")], first_differences(linux.lines,
                                                                              win.lines)
    a, b = np.array(rows(linux.lines)), np.array(rows(win.lines))
    assert a.shape == b.shape == (STEPS, 1 + len(OUTPUTS)), (a.shape, b.shape)
    np.testing.assert_array_equal(a[:, 0], b[:, 0])  # the same communication points
    p2 = a[:, 1]
    assert np.all(np.isfinite(p2)) and np.all(p2 > 0)
    assert p2.max() - p2.min() > 0.2 * p2.min(), "p2 hardly moves: nothing is compared"
    for column, name in enumerate(OUTPUTS, start=1):
        relative = np.abs(b[:, column] - a[:, column]) / np.abs(a[:, column])
        worst = int(np.argmax(relative))
        assert relative[worst] <= 1e-4, (
            f"{name} at t = {a[worst, 0]}: linux64 {a[worst, column]!r}, "
            f"win64 {b[worst, column]!r}, relative difference {relative[worst]:.3g}")


# -- (a') the loop's FMUs: a pressure history on the muscle, a lift history on the
# controller, each input changed between steps as a master would


def loop_script(fmu: str, inputs: list[float], step: float, outputs: tuple[str, ...],
                values: dict[str, float]) -> str:
    vr = VRS[fmu]
    name = "p" if fmu == "muscle" else "x"
    lines = ["instantiate"]
    lines += [f"real {vr[k]} {v!r}" for k, v in values.items()]
    lines += ["setup 1e-6 0", "enter", "exit"]
    for value in inputs:
        lines += [f"real {vr[name]} {value!r}",
                  f"step {step!r} 1 " + " ".join(str(vr[o]) for o in outputs)]
    return "\n".join([*lines, "terminate", "free"]) + "\n"


P_A = 0.098e6
# 4 bar for 30 ms of every 60, then nothing: lifts, falls onto the lower stop
MUSCLE_INPUTS = [P_A + (4e5 if (k % 60) < 30 and k < 240 else 0.0) for k in range(300)]
CONTROLLER_INPUTS = [0.02 * k / 200 for k in range(200)]


@pytest.mark.parametrize(("fmu", "inputs", "step", "outputs", "values"), [
    ("muscle", MUSCLE_INPUTS, 1e-3, ("x", "F", "v", "F_stop"), {}),
    ("controller", CONTROLLER_INPUTS, 1 / 160, ("duty", "e", "integral"), {"K_i": 800.0}),
], ids=["muscle", "controller"])
def test_loop_fmu_run_agrees_with_linux64(wine, fmu, inputs, step, outputs, values):
    script = loop_script(fmu, inputs, step, outputs, values)
    linux, win = both(wine, binaries_of(fmu), guid_of(fmu), script)
    for run in (linux, win):
        assert all(code in ("0", "instance") for _, code in statuses(run.lines)), run.tail()
    assert [x for x in linux.lines if not x.startswith("row ")] == \
        [x for x in win.lines if not x.startswith("row ")], first_differences(linux.lines,
                                                                              win.lines)
    a, b = np.array(rows(linux.lines)), np.array(rows(win.lines))
    assert a.shape == b.shape == (len(inputs), 1 + len(outputs))
    np.testing.assert_array_equal(a[:, 0], b[:, 0])
    assert np.ptp(a[:, 1]) > (1e-2 if fmu == "muscle" else 0.5), "nothing moves"
    if fmu == "controller":  # arithmetic only: the same bits
        np.testing.assert_array_equal(a, b)
    else:  # CVODE through each platform's libm: the same run to its tolerance
        scale = np.max(np.abs(a[:, 1:]), axis=0)
        assert np.all(np.abs(b[:, 1:] - a[:, 1:]) <= 1e-4 * scale), \
            np.max(np.abs(b[:, 1:] - a[:, 1:]) / scale, axis=0)


@pytest.mark.parametrize(("line", "refusal"), [
    ("integer 104 1.5", "'1.5' is not an int"),  # atoi would pass 1 on
    ("integer 104 2147483648", "'2147483648' is not an int"),
    ("real 201 2x", "'2x' is not a real number"),
    ("real 201", "real needs pairs of VR VALUE"),
    ("get -1", "'-1' is not a value reference"),  # strtoul would pass 4294967295 on
])
def test_masters_stop_at_a_line_they_cannot_read(wine, binaries, guid, line, refusal):
    for run in (linux_run(binaries["linux64"], guid, f"instantiate\n{line}\n"),
                wine.run(binaries["win64"], guid, f"instantiate\n{line}\n")):
        assert run.returncode == 2, run.tail()
        assert run.lines == ["status instantiate instance", "error: " + refusal], run.tail()


def test_a_non_integer_for_an_integer_is_refused_on_both_platforms(wine, binaries, guid):
    """Through fmi2SetReal, the only way to hand an Integer a fraction."""
    linux, win = both(wine, binaries, guid, f"instantiate\nreal {VR['N_L']} 1.5\n")
    assert linux.lines == win.lines, first_differences(linux.lines, win.lines)
    assert statuses(linux.lines) == [("instantiate", "instance"), ("real", "3")]
    (status, category, text), = [log_entry(x) for x in linux.lines if x.startswith("log ")]
    assert (status, category) == (ERROR, "logStatusError")
    assert f"vr[0] = {VR['N_L']} is not a" in text


# -- (c) each FMU's bad-input matrix, every row the script language can say

# Rows whose transcript is not a property of the FMU alone: pam.fmu's work budget of one
# step runs out on both platforms (fmi2Discard), but at a time that depends on the last
# bits of pow() in CVODE's step-size control, which glibc and mingw-w64 compute
# differently, and the messages print that time. (A pipeline of 1e-12 m was worse: it
# failed on one platform and passed on the other, so the matrix no longer has it.) The
# controller's budget runs out before any sample, at the same time everywhere.
PLATFORM_DEPENDENT = {"pam": {"DoStep beyond the work budget"},
                      "pam3": {"DoStep beyond the work budget"}}
MATRIX = {fmu: build_rows(VARIABLES[fmu], FMUS[fmu]) for fmu in NAMES}
SCRIPTED = {fmu: [s for s in (translate(r, VRS[fmu], FMUS[fmu]) for r in MATRIX[fmu])
                  if s is not None and s.row.id not in PLATFORM_DEPENDENT.get(fmu, set())]
            for fmu in NAMES}
ROWS = [(fmu, k) for fmu in NAMES for k in range(len(SCRIPTED[fmu]))]


@pytest.mark.parametrize("fmu", NAMES)
def test_the_subset_covers_every_kind_of_bad_input(fmu):
    ids = {s.row.id for s in SCRIPTED[fmu]}
    assert len(SCRIPTED[fmu]) >= 100
    assert PLATFORM_DEPENDENT.get(fmu, set()) <= {r.id for r in MATRIX[fmu]}, "a stale exclusion"
    # every value row: each variable of modelDescription.xml, each invalid value, each
    # state it may be set in, the fixed parameters after initialization, the outputs
    d = dialect(FMUS[fmu])
    assert [r.id for r in value_rows(VARIABLES[fmu], d) if r.id not in ids] == []
    experiment = d.experiment(0, 0.0, 0.0, 0, 0.0)[0]
    fragments = ["=nan in", "=inf in", "=-inf in", "set after initialization", "is calculated",
                 "vr=9999", "vr=4294967295", "second vr unknown", "(another type)", "DoStep in",
                 "DoStep h=", f"{experiment} tolerance=", "Instantiate wrong"]
    if fmu in ("pam", "pam3"):
        fragments += ["=0 in", "=-1 in", "=257 in"]
    if d.version == 3:
        fragments += ["in configuration", "set in instantiated", "N_L=257 in configuration"]
    fragments += ["combination "] * bool(FMUS[fmu].combinations)
    fragments += ["unsolvable "] * bool(FMUS[fmu].unsolvable)
    for fragment in fragments:
        assert any(fragment in i for i in ids), fragment


@pytest.fixture(scope="module")
def matrix_runs(wine) -> dict[str, tuple[Run, Run]]:
    return {fmu: both(wine, binaries_of(fmu), guid_of(fmu), matrix_script(SCRIPTED[fmu]))
            for fmu in NAMES}


@pytest.fixture(scope="module")
def matrix_parts(matrix_runs) -> dict[str, list[tuple[Run, dict[str, list[str]]]]]:
    return {fmu: [(run, sections(run.lines)) for run in runs]
            for fmu, runs in matrix_runs.items()}


@pytest.mark.parametrize("fmu", NAMES)
def test_transcripts_are_the_same_on_both_platforms(matrix_runs, fmu):
    linux, win = matrix_runs[fmu]
    assert len(linux.lines) > 6 * len(SCRIPTED[fmu])
    assert linux.lines == win.lines, first_differences(linux.lines, win.lines)


@pytest.mark.parametrize(("fmu", "k"), ROWS, ids=[f"{f}: {SCRIPTED[f][k].row.id}" for f, k in ROWS])
def test_row(matrix_parts, fmu, k):
    """On both platforms, the row's call gets the matrix's status and logger line."""
    scripted = SCRIPTED[fmu][k]
    row = scripted.row
    for run, part in matrix_parts[fmu]:
        assert f"{k} after" in part, f"the transcript stops before row {k}: {run.tail()}"
        reached, call = statuses(part[f"{k} reach"]), part[f"{k} call"]
        # the row's state was reached with good calls only
        assert all(code in ("0", "instance") or (row.state == "stepFailed" and c == "dostep"
                                                 and code == "2") for c, code in reached), \
            part[f"{k} reach"]
        logs = [log_entry(x) for x in call if x.startswith("log ")]
        (_, code), = statuses(call)
        if row.instantiate is not None:
            assert code == "NULL" and len(logs) == 1 and row.message in logs[0][2], call
            continue
        assert int(code) == row.expect, call
        if row.expect == DISCARD:
            assert any(s == DISCARD and row.message in text for s, _, text in logs), call
        else:
            assert row.expect == ERROR
            assert len(logs) == 1, call
            assert logs[0][:2] == (ERROR, "logStatusError") and row.message in logs[0][2], call
        assert statuses(part[f"{k} after"]) == [("reset", "0"), ("free", "0")]
