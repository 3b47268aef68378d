"""What the bad-input matrix must know of each FMI version: its states and
how the glue names them, its raw master (raw_fmi.py, raw_fmi3.py), the setter and the
element type of each variable type, the calls that set the experiment and take a step,
the causalities' rules for setting a value, how a fresh instance reaches each state,
which functions have a state rule, which are unsupported, what an instance still
accepts after an error and what a discarded step leaves. Fmi2 is FMI 2.0's, Fmi3
(matrix_fmi3.py) FMI 3.0's; matrix_rows.py, matrix_calls.py and matrix_probe.py build and
run the rows of either version through them."""

import ctypes as C
import math
import xml.etree.ElementTree as ET
from pathlib import Path

from support import raw_fmi as R2


class Fmi2:
    """FMI 2.0 co-simulation (pam.fmu, muscle.fmu, controller.fmu)."""

    version = 2
    prefix = "fmi2"
    raw = R2
    token_attribute = "guid"
    states = ("instantiated", "init", "stepComplete", "stepFailed", "terminated")
    # how fmi2_log.c names them in its messages
    state_text = {"instantiated": "instantiated", "init": "initialization mode",
                  "stepComplete": "step complete", "stepFailed": "step failed",
                  "terminated": "terminated"}
    running = "stepComplete"  # where the rows about a running instance are made
    real = "Real"
    setter = {"Real": "SetReal", "Integer": "SetInteger", "Enumeration": "SetInteger",
              "Boolean": "SetBoolean"}
    # every getter and setter with the element type of its values
    element = {"GetReal": R2.DOUBLE, "SetReal": R2.DOUBLE, "GetInteger": R2.INT,
               "SetInteger": R2.INT, "GetBoolean": R2.INT, "SetBoolean": R2.INT,
               "GetString": R2.CHARP, "SetString": R2.CHARP}
    # fmi2Integer and fmi2Boolean are C ints: every whole number of 32 bits reaches the FMU
    ranges = {"Integer": (-2**31, 2**31 - 1), "Enumeration": (-2**31, 2**31 - 1),
              "Boolean": (-2**31, 2**31 - 1)}
    state_functions = {"get": "GetFMUstate", "set": "SetFMUstate", "free": "FreeFMUstate",
                       "size": "SerializedFMUstateSize", "serialize": "SerializeFMUstate",
                       "deserialize": "DeSerializeFMUstate"}

    def library(self, spec, unzipped: Path):
        xml = unzipped / "modelDescription.xml"
        return self.raw.Library(spec.binary(unzipped),
                                ET.parse(xml).getroot().get(self.token_attribute))

    def instance(self, lib, **kwargs):
        return self.raw.Instance(lib, **kwargs)

    def values(self, kind: str, *xs):
        element = R2.DOUBLE if kind == self.real else R2.INT
        return (element * len(xs))(*xs)

    def value_call(self, fn: str, refs, n: int, values):
        """A getter's or setter's call on n values."""
        return lambda i: i(fn, refs, n, values)

    def set_call(self, kind: str, vr: int, value):
        x = float(value) if kind == self.real else int(value)
        return lambda i: i(self.setter[kind], self.raw.vrs(vr), 1, self.values(kind, x))

    def step(self, t: float, h: float):
        return lambda i: i("DoStep", t, h, 1)

    def experiment(self, tolerance_defined, tolerance, start, stop_defined, stop):
        """The call that sets the experiment, made in the instantiated state."""
        return ("SetupExperiment", lambda i: i("SetupExperiment", tolerance_defined, tolerance,
                                               start, stop_defined, stop))

    def settable_states(self, v) -> tuple[str, ...]:
        if v.causality == "input":
            return ("instantiated", "init", "stepComplete")
        return ("instantiated", "init") if v.causality == "parameter" else ()

    def refused_sets(self, v) -> list[tuple[str, str, str]]:
        """(what, state, message) of setting v where its causality forbids it."""
        if v.causality == "parameter":  # a fixed parameter is frozen by initialization
            return [("set after initialization", "stepComplete",
                     f"{v.name} is a fixed parameter")]
        return []

    def reach(self, i, row, vr_of: dict, spec) -> None:
        """Brings a fresh instance into the row's state with valid calls; the step-failed
        state through the FMU's failing configuration and step."""
        def ok(*call):
            assert i(*call) == R2.OK, (row.id, call, i.messages)
        if row.prep and row.extra.get("prep_before_init"):
            row.prep(i)
        if row.state == "instantiated":
            return
        ok("SetupExperiment", 0, 0.0, 0.0, row.stop_time is not None, row.stop_time or 0.0)
        ok("EnterInitializationMode")
        if row.state == "init":
            return
        if row.state == "stepFailed":  # the combination that fails at once
            for name, value in spec.failing[0].items():
                ok("SetReal", R2.vrs(vr_of[name]), 1, R2.reals(value))
        ok("ExitInitializationMode")
        if row.state == "stepFailed":
            assert i("DoStep", 0.0, spec.failing[1], 1) == R2.DISCARD, i.messages
        if row.state == "terminated":
            ok("Terminate")

    def reachable(self, spec) -> tuple[str, ...]:
        """A step can fail only in an FMU that has a way to fail one."""
        return tuple(s for s in self.states if s != "stepFailed" or spec.failing)

    def rules(self, keys: dict) -> dict:
        """Each function with a state rule: the states that allow it, and a call with good
        arguments. The state is checked before the value reference, so an FMU without
        Integer or Boolean variables is called with its Real input."""
        duty = keys["input"].vr
        param = (keys["Integer"] or keys["input"]).vr
        boolean = (keys["Boolean"] or keys["input"]).vr
        after_init = {"stepComplete", "stepFailed", "terminated"}
        writable = {"instantiated", "init", "stepComplete"}
        return {
            "SetupExperiment": ({"instantiated"},
                                lambda i: i("SetupExperiment", 0, 0.0, 0.0, 0, 0.0)),
            "EnterInitializationMode": ({"instantiated"},
                                        lambda i: i("EnterInitializationMode")),
            "ExitInitializationMode": ({"init"}, lambda i: i("ExitInitializationMode")),
            "Terminate": ({"stepComplete", "stepFailed"}, lambda i: i("Terminate")),
            "DoStep": ({"stepComplete"}, lambda i: i("DoStep", 0.0, 1e-3, 1)),
            "SetReal": (writable, lambda i: i("SetReal", R2.vrs(duty), 1, R2.reals(0.5))),
            "SetInteger": (writable, lambda i: i("SetInteger", R2.vrs(param), 1, R2.ints(1))),
            "SetBoolean": (writable,
                           lambda i: i("SetBoolean", R2.vrs(boolean), 1, R2.ints(0))),
            "SetString": (writable, lambda i: i("SetString", None, 0, None)),
            "GetStatus": (after_init, lambda i: i("GetStatus", 0, C.byref(R2.INT()))),
            "GetRealStatus": (after_init, lambda i: i("GetRealStatus", R2.LAST_SUCCESSFUL_TIME,
                                                      C.byref(R2.DOUBLE()))),
            "GetIntegerStatus": (after_init,
                                 lambda i: i("GetIntegerStatus", 0, C.byref(R2.INT()))),
            "GetBooleanStatus": (after_init, lambda i: i("GetBooleanStatus", R2.TERMINATED,
                                                         C.byref(R2.INT()))),
            "GetStringStatus": (after_init,
                                lambda i: i("GetStringStatus", 0, C.byref(R2.CHARP()))),
        }

    def unsupported(self, keys: dict) -> dict:
        duty = R2.vrs(keys["input"].vr)
        return {
            "CancelStep": lambda i: i("CancelStep"),
            "SetRealInputDerivatives": lambda i: i("SetRealInputDerivatives", duty, 1,
                                                   R2.ints(1), R2.reals(0.0)),
            "GetRealOutputDerivatives": lambda i: i("GetRealOutputDerivatives", duty, 1,
                                                    R2.ints(1), R2.reals(0.0)),
            "GetDirectionalDerivative": lambda i: i("GetDirectionalDerivative", duty, 1, duty,
                                                    1, R2.reals(1.0), R2.reals(0.0)),
        }

    def instantiate_cases(self) -> list[tuple[str, dict, str | None]]:
        return [
            ("wrong GUID", {"guid": "{00000000-0000-0000-0000-000000000000}"},
             "fmuGUID = '{0000"),
            ("NULL GUID", {"guid": None}, "fmuGUID = '(NULL)'"),
            ("NULL instanceName", {"name": None}, "instanceName is empty or NULL"),
            ("empty instanceName", {"name": b""}, "instanceName is empty or NULL"),
            ("model exchange", {"fmu_type": R2.MODEL_EXCHANGE}, "fmuType = 0"),
            ("no callbacks", {"callbacks": False}, None),
            ("no logger", {"logger": False}, None),
        ]

    def after_error_calls(self, keys: dict, saved) -> dict:
        """Every function but reset, free and the set-state ones, with good arguments,
        and the status each must give in the error state: fmi2Error (no value reference
        is looked at there: a Real one stands in for a missing Integer or Boolean)."""
        out = keys["Real"].vr
        whole, boolean = ((keys[k] or keys["input"]).vr for k in ("Integer", "Boolean"))
        size = R2.SIZE(0)
        calls = {
            "SetDebugLogging": lambda i: i("SetDebugLogging", 1, 0, None),
            "GetReal": lambda i: i("GetReal", R2.vrs(out), 1, R2.reals(0.0)),
            "GetInteger": lambda i: i("GetInteger", R2.vrs(whole), 1, R2.ints(0)),
            "GetBoolean": lambda i: i("GetBoolean", R2.vrs(boolean), 1, R2.ints(0)),
            "GetString": lambda i: i("GetString", None, 0, None),
            "GetFMUstate": lambda i: i("GetFMUstate", C.byref(R2.VOIDP())),
            "SerializedFMUstateSize": lambda i: i("SerializedFMUstateSize", saved,
                                                  C.byref(size)),
            "SerializeFMUstate": lambda i: i("SerializeFMUstate", saved,
                                             C.create_string_buffer(16), 16),
            **{fn: act for fn, (_, act) in self.rules(keys).items()},
            **self.unsupported(keys),
        }
        return {fn: (act, R2.ERROR) for fn, act in calls.items()}

    def after_discard(self, i, keys: dict) -> dict:
        """What an instance tells after fmi2Discard: the simulation is over."""
        t, done = R2.DOUBLE(-1.0), R2.INT(0)
        return {"terminated_status": i("GetBooleanStatus", R2.TERMINATED, C.byref(done)),
                "terminated": done.value,
                "last_time_status": i("GetRealStatus", R2.LAST_SUCCESSFUL_TIME, C.byref(t)),
                "last_time": t.value, "step_again": i("DoStep", t.value, 1e-3, 1)}

    def discard_holds(self, r: dict, row) -> None:
        """fmi2Terminated true, the last successful time inside the step, no further step."""
        assert r["terminated_status"] == R2.OK and r["terminated"] == 1
        assert r["last_time_status"] == R2.OK
        assert 0.0 <= r["last_time"] < row.extra.get("step", 1e-3)
        assert r["step_again"] == R2.ERROR


def dialect(spec) -> Fmi2:
    from support.matrix_fmi3 import Fmi3  # which builds on Fmi2

    return Fmi3() if spec.fmi == 3 else Fmi2()


def version_of(xml: Path) -> int:
    return 3 if ET.parse(xml).getroot().get("fmiVersion", "").startswith("3") else 2


def whole_candidates(low: float, high: float, representable: tuple[int, int]) -> list[float]:
    """Invalid whole numbers to try: just outside the bounds, 0, -1 and the ends of what
    the type holds, those the type can hold at all."""
    lo, hi = representable
    out = [x for x in (low - 1, high + 1, 0, -1, hi, lo) if math.isfinite(x)]
    return [x for x in out if lo <= x <= hi]
