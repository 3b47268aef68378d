"""Rows of the bad-input matrix about calls rather than values, for FMI 2.0 and 3.0
alike (matrix_fmi.py knows what differs): the state rules of the version's co-simulation
state machine, step and experiment arguments, FMU-state functions and their bytes,
instantiation, a NULL instance, and parameters the solver cannot integrate."""

import ctypes as C
import math

from support.fmus import BUDGET_STEP, Fmu
from support.matrix_fmi import Fmi2
from support.matrix_rows import Row, Var

ERROR, DISCARD = 3, 2


def state_rule_rows(keys: dict[str, Var | None], d: Fmi2, states) -> list[Row]:
    """Each function with a state rule, called with good arguments where it is not
    allowed, in each of the states the FMU can reach; and each function of a capability
    the FMU declares false, refused wherever it is called."""
    rows = []
    for fn, (allowed, act) in d.rules(keys).items():
        for s in states:
            if s not in allowed:
                rows.append(Row(f"{fn} in {s}", s, act, ERROR,
                                f"{d.prefix}{fn}: not allowed in state '{d.state_text[s]}'"))
    for fn, act in d.unsupported(keys).items():
        rows.append(Row(f"{fn} (capability false)", d.running, act, ERROR,
                        f"{d.prefix}{fn} is not supported"))
    return rows


def step_rows(d: Fmi2) -> list[Row]:
    rows = []
    run = d.running
    for h in (0.0, -1e-3, math.nan, math.inf, -math.inf):
        rows.append(Row(f"DoStep h={h!r}", run, d.step(0.0, h), ERROR,
                        f"communicationStepSize = {format(h, 'g')} "))
    for t in (1e-3, -1e-3, math.nan, math.inf):
        rows.append(Row(f"DoStep t={t!r}", run, d.step(t, 1e-3), ERROR,
                        f"currentCommunicationPoint = {format(t, '.17g')} "))
    rows.append(Row("DoStep t behind after a step", run, d.step(0.0, 1e-3), ERROR,
                    "currentCommunicationPoint = 0 ", prep=d.step(0.0, 1e-3)))
    rows.append(Row("DoStep beyond stopTime", run, d.step(0.0, 0.02), ERROR,
                    "beyond stopTime = 0.01", stop_time=0.01))
    fn = d.experiment(0, 0.0, 0.0, 0, 0.0)[0]
    for tol in (0.0, -1.0, 1.0, math.nan, math.inf):
        rows.append(Row(f"{fn} tolerance={tol!r}", "instantiated",
                        d.experiment(1, tol, 0.0, 0, 0.0)[1], ERROR,
                        f"tolerance = {format(tol, 'g')} "))
    for t0 in (math.nan, math.inf, -math.inf):
        rows.append(Row(f"{fn} startTime={t0!r}", "instantiated",
                        d.experiment(0, 0.0, t0, 0, 0.0)[1], ERROR,
                        f"startTime = {format(t0, 'g')} "))
    for t1 in (0.5, math.nan, -math.inf):
        rows.append(Row(f"{fn} stopTime={t1!r} < startTime=1", "instantiated",
                        d.experiment(0, 0.0, 1.0, 1, t1)[1], ERROR,
                        f"stopTime = {format(t1, 'g')} "))
    if d.version == 3:  # fmi3DoStep's output arguments
        rows.append(Row("DoStep with NULL outputs", run,
                        lambda i: i("DoStep", 0.0, 1e-3, True, None, None, None, None), ERROR,
                        "must not be NULL"))
    return rows


def _flip(data: bytes, index: int) -> bytes:
    b = bytearray(data)
    b[index] ^= 0x10
    return bytes(b)


def _deserialize_act(make):
    """A row that deserializes bytes made from the state the row starts in."""
    def act(i):
        data = make(i.extra["bytes"])
        status, state = i.deserialize(data)
        if status == 0:
            i.free_state(state)
        return status
    return act


def state_function_rows(foreign: dict, d: Fmi2) -> list[Row]:
    fn = d.state_functions
    null_state, size = d.raw.VOIDP(), d.raw.SIZE
    run = d.running
    rows = [
        Row(f"{fn['get']} into NULL", run, lambda i: i(fn["get"], None), ERROR,
            "FMUstate pointer is NULL"),
        Row(f"{fn['set']} NULL", run, lambda i: i(fn["set"], None), ERROR, "FMUstate is NULL"),
        Row(f"{fn['free']} NULL", run, lambda i: i(fn["free"], None), ERROR,
            "FMUstate pointer is NULL"),
        Row(f"{fn['size']} of NULL", run, lambda i: i(fn["size"], null_state, C.byref(size())),
            ERROR, "FMUstate is NULL"),
        Row(f"{fn['size']} into NULL", run, lambda i: i(fn["size"], i.extra["state"], None),
            ERROR, "size is NULL"),
        Row(f"{fn['serialize']} into NULL", run,
            lambda i: i(fn["serialize"], i.extra["state"], None, len(i.extra["bytes"])),
            ERROR, "serializedState is NULL"),
        Row(f"{fn['serialize']} size too small", run,
            lambda i: i(fn["serialize"], i.extra["state"], C.create_string_buffer(8), 8),
            ERROR, "size = 8, but"),
        Row(f"{fn['deserialize']} NULL bytes", run,
            lambda i: i(fn["deserialize"], None, 64, C.byref(d.raw.VOIDP())), ERROR,
            "serializedState is NULL"),
        Row(f"{fn['deserialize']} into NULL", run,
            lambda i: i(fn["deserialize"], C.create_string_buffer(i.extra["bytes"]),
                        len(i.extra["bytes"]), None), ERROR, "FMUstate pointer is NULL"),
    ]
    damage = {
        "too short": (lambda b: b[:10], "is too short"),
        "truncated": (lambda b: b[:-1], "truncated or padded"),
        "padded": (lambda b: b + b"\0", "truncated or padded"),
        "bad magic": (lambda b: _flip(b, 0), "bad magic"),
        "other version": (lambda b: _flip(b, 4), "format version"),
        "payload bit": (lambda b: _flip(b, len(b) // 2), "checksum"),
        "checksum bit": (lambda b: _flip(b, len(b) - 1), "checksum"),
        "zeros": (lambda b: bytes(len(b)), "bad magic"),
    }
    for what, (make, text) in damage.items():
        rows.append(Row(f"{fn['deserialize']} {what}", run, _deserialize_act(make), ERROR,
                        text))
    if foreign:  # pam.fmu: a Model 2 state (6 values) into a Model 1 instance (8)
        def set_foreign(i):
            return i(fn["set"], i.extra["foreign"])
        rows.append(Row(f"{fn['set']} of another state count", run, set_foreign, ERROR,
                        "differently configured instance", extra={"foreign": foreign}))
    return rows


def instantiate_rows(d: Fmi2) -> list[Row]:
    return [Row(f"Instantiate {what}", "none", None, ERROR, text, instantiate=kw)
            for what, kw, text in d.instantiate_cases()]


def null_instance_rows(d: Fmi2) -> list[Row]:
    """Every function with an instance argument, given NULL: an error, nothing to log."""
    numbers = (d.raw.SIZE, C.c_double, C.c_int, C.c_bool, C.c_uint32)
    rows = []
    for fn, (restype, argtypes) in d.raw.SIGNATURES.items():
        if fn.startswith("Instantiate") or restype is None:
            continue
        args = tuple(0 if t in numbers else None for t in argtypes[1:])
        rows.append(Row(f"{fn} of a NULL instance", "none",
                        lambda lib, fn=fn, args=args: lib(fn, None, *args), ERROR, None,
                        null_instance=True))
    return rows


def discard_rows(by_name: dict[str, Var], spec: Fmu, d: Fmi2) -> list[Row]:
    rows = []
    for values in spec.unsolvable:
        if not all(n in by_name for n in values):
            continue

        def prep(i, values=values):
            for n, x in values.items():
                assert d.set_call(by_name[n].kind, by_name[n].vr, x)(i) == 0

        label = ", ".join(f"{n}={x!r}" for n, x in values.items())
        rows.append(Row(f"unsolvable {label}", d.running, d.step(0.0, 1e-3), DISCARD,
                        "the solver failed", prep=prep, extra={"prep_before_init": True}))
    if spec.budget:
        rows.append(Row("DoStep beyond the work budget", d.running, d.step(0.0, BUDGET_STEP),
                        DISCARD, "the solver failed", extra={"step": BUDGET_STEP}))
    return rows
