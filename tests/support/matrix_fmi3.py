"""The FMI 3.0 side of the bad-input matrix (matrix_fmi.py has the FMI 2.0 side, which
this one builds on): pam3.fmu's states, types, rules, unsupported functions and what an
error and a discarded step leave."""

import ctypes as C

from support import raw_fmi3 as R3
from support.matrix_fmi import Fmi2


class Fmi3(Fmi2):
    """FMI 3.0 co-simulation (pam3.fmu): no event mode, no step-failed state (a failed
    step is discarded with the FMU back at its start), an fmi3Error leaves the instance
    terminated, where values can still be read and states got and set."""

    version = 3
    prefix = "fmi3"
    raw = R3
    token_attribute = "instantiationToken"
    states = ("instantiated", "configuration", "init", "stepMode", "terminated")
    state_text = {"instantiated": "instantiated", "configuration": "configuration mode",
                  "init": "initialization mode", "stepMode": "step mode",
                  "terminated": "terminated"}
    running = "stepMode"
    real = "Float64"
    setter = {"Float64": "SetFloat64", "Int32": "SetInt32", "Enumeration": "SetInt64",
              "UInt64": "SetUInt64", "Boolean": "SetBoolean"}
    types = {"Float64": R3.F64, "Int32": R3.I32, "Enumeration": R3.I64, "UInt64": R3.U64,
             "Boolean": R3.BOOL, "Int64": R3.I64, "String": R3.CHARP}
    element = {f"{op}{t}": e for t, e in types.items() if t != "Enumeration"
               for op in ("Get", "Set")}
    # what each type's C element can hold: a Boolean nothing but true and false
    ranges = {"Int32": (-2**31, 2**31 - 1), "Enumeration": (-2**63, 2**63 - 1),
              "UInt64": (0, 2**64 - 1), "Boolean": (0, 1)}
    state_functions = {"get": "GetFMUState", "set": "SetFMUState", "free": "FreeFMUState",
                       "size": "SerializedFMUStateSize", "serialize": "SerializeFMUState",
                       "deserialize": "DeserializeFMUState"}

    def values(self, kind: str, *xs):
        return R3.array(self.types[kind], *xs)

    def value_call(self, fn: str, refs, n: int, values):
        return lambda i: i(fn, refs, n, values, n)

    def set_call(self, kind: str, vr: int, value):
        x = bool(value) if kind == "Boolean" else float(value) if kind == self.real \
            else int(value)
        return lambda i: i(self.setter[kind], R3.vrs(vr), 1, self.values(kind, x), 1)

    def step(self, t: float, h: float):
        def act(i):  # the outputs stay with the instance, for after_discard
            i.last_step = R3.Step()
            return i("DoStep", t, h, True, *i.last_step.args())
        return act

    def experiment(self, tolerance_defined, tolerance, start, stop_defined, stop):
        return ("EnterInitializationMode",
                lambda i: i("EnterInitializationMode", tolerance_defined, tolerance, start,
                            stop_defined, stop))

    def settable_states(self, v) -> tuple[str, ...]:
        if v.causality == "structuralParameter":
            return ("configuration",)
        return ("instantiated", "init", "stepMode") if v.causality == "input" else \
            ("instantiated", "init") if v.causality == "parameter" else ()

    def refused_sets(self, v) -> list[tuple[str, str, str]]:
        if v.causality == "structuralParameter":
            return [(f"set in {s}", s, f"{v.name} is a structural parameter")
                    for s in ("instantiated", "init", "stepMode")]
        if v.causality not in ("input", "parameter"):
            return []
        rows = [("set in configuration", "configuration",
                 f"{v.name} cannot be set in configuration mode")]
        if v.causality == "parameter":
            rows.append(("set after initialization", "stepMode",
                         f"{v.name} is a fixed parameter"))
        return rows

    def reach(self, i, row, vr_of: dict, spec) -> None:
        """Structural values of the row in configuration mode first, then the state."""
        def ok(*call):
            assert i(*call) == R3.OK, (row.id, call, i.messages)
        if row.configure or row.state == "configuration":
            ok("EnterConfigurationMode")
            for name, value in row.configure.items():
                ok("SetUInt64", R3.vrs(vr_of[name]), 1, R3.array(R3.U64, value), 1)
            if row.state == "configuration":
                return
            ok("ExitConfigurationMode")
        if row.prep and row.extra.get("prep_before_init"):
            row.prep(i)
        if row.state == "instantiated":
            return
        ok("EnterInitializationMode", False, 0.0, 0.0, row.stop_time is not None,
           row.stop_time or 0.0)
        if row.state == "init":
            return
        ok("ExitInitializationMode")
        if row.state == "terminated":
            ok("Terminate")

    def reachable(self, spec) -> tuple[str, ...]:
        return self.states

    def rules(self, keys: dict) -> dict:
        f64 = R3.vrs(keys["input"].vr)
        enum, boolean = R3.vrs(keys["Integer"].vr), R3.vrs(keys["Boolean"].vr)
        whole, size = R3.vrs(keys["Int32"].vr), R3.vrs(keys["UInt64"].vr)
        writable = {"instantiated", "configuration", "init", "stepMode"}
        readable = {"instantiated", "init", "stepMode", "terminated"}
        return {
            "EnterConfigurationMode": ({"instantiated"}, lambda i: i("EnterConfigurationMode")),
            "ExitConfigurationMode": ({"configuration"}, lambda i: i("ExitConfigurationMode")),
            "EnterInitializationMode": ({"instantiated"}, lambda i: i(
                "EnterInitializationMode", False, 0.0, 0.0, False, 0.0)),
            "ExitInitializationMode": ({"init"}, lambda i: i("ExitInitializationMode")),
            "Terminate": ({"stepMode"}, lambda i: i("Terminate")),
            "DoStep": ({"stepMode"}, self.step(0.0, 1e-3)),
            "SetFloat64": (writable, lambda i: i("SetFloat64", f64, 1, R3.array(R3.F64, 0.5), 1)),
            "SetInt64": (writable, lambda i: i("SetInt64", enum, 1, R3.array(R3.I64, 1), 1)),
            "SetBoolean": (writable, lambda i: i("SetBoolean", boolean, 1,
                                                 R3.array(R3.BOOL, False), 1)),
            "SetString": (writable, lambda i: i("SetString", None, 0, None, 0)),
            "GetFloat64": (readable, lambda i: i("GetFloat64", f64, 1, R3.array(R3.F64, 0.0), 1)),
            "GetInt32": (readable, lambda i: i("GetInt32", whole, 1, R3.array(R3.I32, 0), 1)),
            "GetInt64": (readable, lambda i: i("GetInt64", enum, 1, R3.array(R3.I64, 0), 1)),
            "GetUInt64": (readable, lambda i: i("GetUInt64", size, 1, R3.array(R3.U64, 0), 1)),
            "GetBoolean": (readable, lambda i: i("GetBoolean", boolean, 1,
                                                 R3.array(R3.BOOL, False), 1)),
        }

    def unsupported(self, keys: dict) -> dict:
        f64 = R3.vrs(keys["input"].vr)
        flag = R3.BOOL()
        return {
            "EnterEventMode": lambda i: i("EnterEventMode"),
            "EnterStepMode": lambda i: i("EnterStepMode"),
            "UpdateDiscreteStates": lambda i: i("UpdateDiscreteStates", *(C.byref(flag),) * 5,
                                                C.byref(R3.F64())),
            "GetDirectionalDerivative": lambda i: i("GetDirectionalDerivative", f64, 1, f64, 1,
                                                    R3.array(R3.F64, 1.0), 1,
                                                    R3.array(R3.F64, 0.0), 1),
            "GetAdjointDerivative": lambda i: i("GetAdjointDerivative", f64, 1, f64, 1,
                                                R3.array(R3.F64, 1.0), 1,
                                                R3.array(R3.F64, 0.0), 1),
            "GetOutputDerivatives": lambda i: i("GetOutputDerivatives", f64, 1,
                                                R3.array(R3.I32, 1), R3.array(R3.F64, 0.0), 1),
            "GetNumberOfVariableDependencies": lambda i: i("GetNumberOfVariableDependencies",
                                                           keys["Real"].vr, C.byref(R3.SIZE())),
            "GetIntervalDecimal": lambda i: i("GetIntervalDecimal", f64, 1,
                                              R3.array(R3.F64, 0.0), R3.array(R3.INT, 0)),
            "SetTime": lambda i: i("SetTime", 0.0),
            "GetContinuousStates": lambda i: i("GetContinuousStates", R3.array(R3.F64, 0.0), 1),
            "ActivateModelPartition": lambda i: i("ActivateModelPartition", 0, 0.0),
        }

    def instantiate_cases(self) -> list[tuple[str, dict, str | None]]:
        return [
            ("wrong token", {"guid": "{00000000-0000-0000-0000-000000000000}"},
             "instantiationToken = '{0000"),
            ("NULL token", {"guid": None}, "instantiationToken = '(NULL)'"),
            ("NULL instanceName", {"name": None}, "instanceName is NULL, empty or blank"),
            ("empty instanceName", {"name": b""}, "instanceName is NULL, empty or blank"),
            ("blank instanceName", {"name": b" \t"}, "instanceName is NULL, empty or blank"),
            ("event mode", {"event_mode": True}, "eventModeUsed is true"),
            ("intermediate variables", {"required": (10,)}, "nRequiredIntermediateVariables = 1"),
            ("model exchange", {"interface": "ModelExchange"},
             "fmi3InstantiateModelExchange is not supported"),
            ("scheduled execution", {"interface": "ScheduledExecution"},
             "fmi3InstantiateScheduledExecution is not supported"),
            ("no logger", {"logger": False, "guid": "{0}"}, None),
        ]

    def after_error_calls(self, keys: dict, saved) -> dict:
        """An fmi3Error leaves the instance terminated: every function whose rule does
        not allow that state fails, and those FMI 3.0 allows there (reading, logging,
        FMU states) go on."""
        size = R3.SIZE(0)
        calls = {fn: (act, R3.OK if "terminated" in allowed else R3.ERROR)
                 for fn, (allowed, act) in self.rules(keys).items()}
        calls |= {fn: (act, R3.ERROR) for fn, act in self.unsupported(keys).items()}
        calls["SetDebugLogging"] = (lambda i: i("SetDebugLogging", True, 0, None), R3.OK)
        calls["SerializedFMUStateSize"] = (
            lambda i: i("SerializedFMUStateSize", saved, C.byref(size)), R3.OK)
        return calls

    def after_discard(self, i, keys: dict) -> dict:
        """What an instance tells after fmi3Discard: back at the step's start."""
        t = R3.array(R3.F64, -1.0)
        return {"last_time": i.last_step.last.value,
                "time_status": i("GetFloat64", R3.vrs(keys["time"].vr), 1, t, 1),
                "time": t[0], "step_again": self.step(0.0, 1e-3)(i)}

    def discard_holds(self, r: dict, row) -> None:
        """The step's start as lastSuccessfulTime and as the FMU's time, and a short step
        from there is taken: it fails again for unsolvable parameters, and goes where a
        step beyond the work budget could not."""
        assert r["last_time"] == 0.0
        assert r["time_status"] == R3.OK and r["time"] == 0.0
        assert r["step_again"] == (R3.OK if "step" in row.extra else R3.DISCARD)
