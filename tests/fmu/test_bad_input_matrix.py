"""The bad-input matrix of every FMU of the project, FMI 2.0 and FMI 3.0 (pam3.fmu)
alike: every row is one call on a fresh instance (wrong values of every variable of its
modelDescription.xml, calls in the wrong state, bad step and experiment arguments, NULL
pointers, unknown value references, wrong counts of values, damaged FMU states,
instantiation misuse, a NULL instance, unsolvable parameters). Each gets the status its
FMI version prescribes and one logger line naming what was wrong. After an fmi2Error
only fmi2Reset, fmi2FreeInstance and the set-state functions are accepted; an fmi3Error
leaves the instance terminated, where FMI 3.0 still allows reading values, logging and
FMU states. The rows of each FMU run in a child process (matrix_probe.py), so that the
test sees its stderr and survives it."""

import json
import subprocess
import sys
from functools import cache

import pytest
from support.checkout import TESTS
from support.fmus import FMUS, MATRIX_NAMES, open_minimum, unzipped
from support.matrix_fmi import dialect
from support.matrix_probe import build_rows
from support.matrix_rows import SETTABLE, read_variables

# Slow tier (the whole matrix, every row in a child host process).
pytestmark = pytest.mark.slow

OK, DISCARD, ERROR = 0, 2, 3
NAMES = MATRIX_NAMES


def variables(fmu: str):
    return read_variables(FMUS[fmu].xml, open_minimum(fmu))


ROWS = [(fmu, row) for fmu in NAMES for row in build_rows(variables(fmu), FMUS[fmu])]
IDS = [f"{fmu}: {row.id}" for fmu, row in ROWS]
# set-state is how a master leaves the error state (FMI 2.0, 2.1.3): deserializing and
# freeing states belong to it; reset and free are the other ways out
ACCEPTED_IN_ERROR = ("deserialize_in_error", "free_state_in_error", "set_state_in_error",
                     "reset_in_error")


@cache
def probe(fmu: str) -> subprocess.CompletedProcess:
    # the timeout is a hang guard, not a measurement
    return subprocess.run([sys.executable, "-m", "support.matrix_probe", fmu,
                           str(unzipped(fmu))],
                          capture_output=True, text=True, timeout=300, cwd=TESTS)


@cache
def results(fmu: str) -> dict:
    done = probe(fmu)
    assert done.returncode == 0, done.stderr[-3000:]
    return {r["id"]: r for r in json.loads(done.stdout)}


@pytest.mark.parametrize("fmu", NAMES)
def test_the_host_survives_and_nothing_reaches_stderr(fmu):
    assert probe(fmu).returncode == 0
    assert probe(fmu).stderr == ""


@pytest.mark.parametrize("fmu", NAMES)
def test_every_row_was_answered(fmu):
    expected = [r.id for r in build_rows(variables(fmu), FMUS[fmu])]
    assert sorted(results(fmu)) == sorted(expected)


@pytest.mark.parametrize(("fmu", "row"), ROWS, ids=IDS)
def test_row(fmu, row):
    r = results(fmu)[row.id]
    assert r["status"] == row.expect, r
    if row.null_instance:
        return  # no instance, no logger: the status is all there is
    messages = r["messages"]
    if row.instantiate is not None:
        assert r["instance"] is False
        if row.message is None:  # no logger to tell
            assert messages == []
        else:
            assert len(messages) == 1 and row.message in messages[0][2], messages
        return
    if row.expect == DISCARD:
        check_discard(r, row, fmu)
        return
    assert len(messages) == 1, messages
    status, category, text = messages[0]
    assert status == ERROR and category == "logStatusError"
    assert row.message in text, text
    wrong = {fn: s for fn, (s, expected) in r["after_error"].items() if s != expected}
    assert not wrong, f"after the error, (status, expected): {r['after_error']}"
    assert all(r[k] == OK for k in ACCEPTED_IN_ERROR), {k: r[k] for k in ACCEPTED_IN_ERROR}
    # restored to the state before the call, the instance answers the call the same way
    assert r["again_after_set_state"] == ERROR


def check_discard(r, row, fmu):
    """An unsolvable combination is discarded with the reason logged. FMI 2.0: the run
    is over (fmi2Terminated true, the last successful time inside the step, no further
    step); FMI 3.0: the FMU is back at the step's start and steps again."""
    assert any(s == DISCARD and row.message in text for s, _, text in r["messages"]), r
    dialect(FMUS[fmu]).discard_holds(r["after_discard"], row)


@pytest.mark.parametrize("fmu", NAMES)
def test_matrix_covers_every_settable_variable(fmu):
    rows = build_rows(variables(fmu), FMUS[fmu])
    settable = [v for v in variables(fmu) if v.causality in SETTABLE]
    for v in settable:  # FMI 3.0's Boolean carries no invalid value: its refused sets count
        assert any(row.id.startswith((f"{v.name}=", f"{v.name} set ")) for row in rows), v.name


@pytest.mark.parametrize("fmu", NAMES)
def test_matrix_has_every_kind_of_row(fmu):
    """What each FMU's entry of fmus.py adds to its description's rows."""
    ids = {r.id for r in build_rows(variables(fmu), FMUS[fmu])}
    spec = FMUS[fmu]
    assert sum(i.startswith("combination ") for i in ids) == len(spec.combinations)
    assert sum(i.startswith("unsolvable ") for i in ids) == len(spec.unsolvable)
    assert ("DoStep beyond the work budget" in ids) == spec.budget
    assert any(i.endswith(" in stepFailed") for i in ids) == (spec.failing is not None)
    if spec.fmi == 3:  # every state of FMI 3.0's machine, configuration mode included
        assert {i.rsplit(" in ", 1)[1] for i in ids if " in " in i} >= set(dialect(spec).states)
