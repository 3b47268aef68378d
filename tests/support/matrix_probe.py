"""Run in a child process by test_bad_input_matrix.py, so that the test sees anything
the FMU writes to stderr: runs every row of one FMU's matrix on a fresh instance, through
the raw master of its FMI version, and prints, as JSON, its status, the messages logged
during the call and, after an error, what the instance still accepts.
usage, from tests/: python -m support.matrix_probe NAME UNZIPPED_FMU (NAME one of
fmus.py's FMUs)"""

import json
import sys
from pathlib import Path

from support.fmus import FMUS, Fmu, open_minimum
from support.matrix_calls import (
    discard_rows,
    instantiate_rows,
    null_instance_rows,
    state_function_rows,
    state_rule_rows,
    step_rows,
)
from support.matrix_fmi import Fmi2, dialect
from support.matrix_rows import (
    Row,
    combination_rows,
    read_variables,
    reference_rows,
    value_rows,
)

OK, DISCARD, ERROR = 0, 2, 3


def load(spec: Fmu, unzipped: Path) -> tuple[object, list]:
    return (dialect(spec).library(spec, unzipped),
            read_variables(unzipped / "modelDescription.xml", open_minimum(spec.name)))


def key_variables(variables, d: Fmi2) -> dict:
    """An output, an Integer (or Enumeration) and a Boolean parameter, a Real input; and
    in FMI 3.0 an Int32, a UInt64, an array and the independent variable too. None where
    the FMU has no such variable."""
    def first(pred):
        return next((v for v in variables if pred(v)), None)
    settable = ("parameter", "structuralParameter")
    return {
        "Real": first(lambda v: v.causality == "output"),
        "Integer": first(lambda v: v.kind in ("Integer", "Enumeration")
                         and v.causality == "parameter"),
        "Boolean": first(lambda v: v.kind == "Boolean"),
        "input": first(lambda v: v.causality == "input" and v.kind == d.real),
        "Int32": first(lambda v: v.kind == "Int32" and v.causality in settable),
        "UInt64": first(lambda v: v.kind == "UInt64" and v.causality in settable),
        "array": first(lambda v: v.dimensions > 0),
        "time": first(lambda v: v.causality == "independent"),
    }


def build_rows(variables, spec: Fmu) -> list[Row]:
    d = dialect(spec)
    by_name = {v.name: v for v in variables}
    keys = key_variables(variables, d)
    rows = (value_rows(variables, d) + combination_rows(by_name, spec.combinations, d)
            + reference_rows(keys, d) + state_rule_rows(keys, d, d.reachable(spec))
            + step_rows(d) + state_function_rows(spec.foreign, d) + instantiate_rows(d)
            + null_instance_rows(d) + discard_rows(by_name, spec, d))
    ids = [r.id for r in rows]
    assert len(ids) == len(set(ids)), "row ids must be unique"
    return rows


def reach(i, row: Row, vr_of: dict[str, int], spec: Fmu) -> None:
    """Brings a fresh instance into the row's state with valid calls."""
    dialect(spec).reach(i, row, vr_of, spec)


def foreign_state(d: Fmi2, lib, by_name: dict, values: dict):
    """A running instance of another configuration, and its state."""
    other = d.instance(lib)
    for name, value in values.items():
        assert d.set_call(by_name[name].kind, by_name[name].vr, value)(other) == OK
    setup = Row("foreign", d.running, None, OK, None)
    d.reach(other, setup, {}, None)
    return other, other.get_state()[1]


def run_row(lib, row: Row, keys: dict, by_name: dict, spec: Fmu) -> dict:
    d = dialect(spec)
    result = {"id": row.id}
    if row.null_instance:
        result["status"] = row.act(lib)
        return result
    if row.instantiate is not None:
        i = d.instance(lib, **row.instantiate)
        result.update(status=ERROR if not i.c else OK, instance=bool(i.c), messages=i.messages)
        i.close()
        return result
    i = d.instance(lib)
    reach(i, row, {name: v.vr for name, v in by_name.items()}, spec)
    if row.prep and not row.extra.get("prep_before_init"):
        row.prep(i)
    status, saved = i.get_state()
    assert status == OK, (row.id, i.messages)
    i.extra = {"state": saved, "bytes": i.serialize(saved)}
    other = None
    if "foreign" in row.extra:
        other, i.extra["foreign"] = foreign_state(d, lib, by_name, row.extra["foreign"])
    before = len(i.messages)
    result["status"] = row.act(i)
    result["messages"] = i.messages[before:]
    if row.expect == DISCARD:
        result["after_discard"] = d.after_discard(i, keys)
    elif result["status"] == ERROR:
        calls = d.after_error_calls(keys, saved)
        result["after_error"] = {fn: [call(i), expected] for fn, (call, expected) in calls.items()}
        status, copy = i.deserialize(i.extra["bytes"])
        result["deserialize_in_error"] = status
        result["free_state_in_error"] = i.free_state(copy)
        result["set_state_in_error"] = i(d.state_functions["set"], saved)
        result["again_after_set_state"] = row.act(i)
        result["reset_in_error"] = i("Reset")
    i.free_state(saved)
    if other:
        other.free_state(i.extra["foreign"])
        other.close()
    i.close()
    return result


def main(name: str, unzipped: str) -> None:
    spec = FMUS[name]
    lib, variables = load(spec, Path(unzipped))
    by_name = {v.name: v for v in variables}
    keys = key_variables(variables, dialect(spec))
    print(json.dumps([run_row(lib, row, keys, by_name, spec)
                      for row in build_rows(variables, spec)]))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
