"""A raw FMI 3.0 co-simulation master over ctypes, raw_fmi.py's counterpart, for the calls
fmpy's wrappers would never make: NULL pointers, wrong counts, calls in the wrong state.
Every function returns the bare status; each instance keeps the messages logged to it.
Library and Instance have raw_fmi.py's interface, so that the bad-input matrix drives
either version alike."""

import ctypes as C
from pathlib import Path

from support.raw_fmi import Calls

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3

VOIDP, SIZE, CHARP = C.c_void_p, C.c_size_t, C.c_char_p
F64, F32, BOOL, U32 = C.c_double, C.c_float, C.c_bool, C.c_uint32
I8, U8, I16, U16, I32, I64, U64 = (C.c_int8, C.c_uint8, C.c_int16, C.c_uint16, C.c_int32,
                                   C.c_int64, C.c_uint64)
INT = C.c_int  # enumerations: fmi3DependencyKind, fmi3IntervalQualifier
P = C.POINTER
VR = U32
LOGGER = C.CFUNCTYPE(None, VOIDP, INT, CHARP, CHARP)
INTERMEDIATE = C.CFUNCTYPE(None, VOIDP, F64, BOOL, BOOL, BOOL, BOOL, P(BOOL), P(F64))

# the element type of each type's getter and setter
ELEMENTS = {"Float32": F32, "Float64": F64, "Int8": I8, "UInt8": U8, "Int16": I16,
            "UInt16": U16, "Int32": I32, "UInt32": U32, "Int64": I64, "UInt64": U64,
            "Boolean": BOOL, "String": CHARP}

SIGNATURES = {
    "InstantiateCoSimulation": (VOIDP, [CHARP, CHARP, CHARP, BOOL, BOOL, BOOL, BOOL, P(VR), SIZE,
                                        VOIDP, LOGGER, INTERMEDIATE]),
    "InstantiateModelExchange": (VOIDP, [CHARP, CHARP, CHARP, BOOL, BOOL, VOIDP, LOGGER]),
    "InstantiateScheduledExecution": (VOIDP, [CHARP, CHARP, CHARP, BOOL, BOOL, VOIDP, LOGGER,
                                              VOIDP, VOIDP, VOIDP]),
    "FreeInstance": (None, [VOIDP]),
    "SetDebugLogging": (INT, [VOIDP, BOOL, SIZE, P(CHARP)]),
    "EnterConfigurationMode": (INT, [VOIDP]),
    "ExitConfigurationMode": (INT, [VOIDP]),
    "EnterInitializationMode": (INT, [VOIDP, BOOL, F64, F64, BOOL, F64]),
    "ExitInitializationMode": (INT, [VOIDP]),
    "EnterEventMode": (INT, [VOIDP]),
    "Terminate": (INT, [VOIDP]),
    "Reset": (INT, [VOIDP]),
    **{f"Get{t}": (INT, [VOIDP, P(VR), SIZE, P(e), SIZE]) for t, e in ELEMENTS.items()},
    **{f"Set{t}": (INT, [VOIDP, P(VR), SIZE, P(e), SIZE]) for t, e in ELEMENTS.items()},
    "GetBinary": (INT, [VOIDP, P(VR), SIZE, P(SIZE), P(VOIDP), SIZE]),
    "SetBinary": (INT, [VOIDP, P(VR), SIZE, P(SIZE), P(VOIDP), SIZE]),
    "GetClock": (INT, [VOIDP, P(VR), SIZE, P(BOOL)]),
    "SetClock": (INT, [VOIDP, P(VR), SIZE, P(BOOL)]),
    "GetNumberOfVariableDependencies": (INT, [VOIDP, VR, P(SIZE)]),
    "GetVariableDependencies": (INT, [VOIDP, VR, P(SIZE), P(VR), P(SIZE), P(INT), SIZE]),
    "GetFMUState": (INT, [VOIDP, P(VOIDP)]),
    "SetFMUState": (INT, [VOIDP, VOIDP]),
    "FreeFMUState": (INT, [VOIDP, P(VOIDP)]),
    "SerializedFMUStateSize": (INT, [VOIDP, VOIDP, P(SIZE)]),
    "SerializeFMUState": (INT, [VOIDP, VOIDP, P(C.c_char), SIZE]),
    "DeserializeFMUState": (INT, [VOIDP, P(C.c_char), SIZE, P(VOIDP)]),
    "GetDirectionalDerivative": (INT, [VOIDP, P(VR), SIZE, P(VR), SIZE, P(F64), SIZE, P(F64),
                                       SIZE]),
    "GetAdjointDerivative": (INT, [VOIDP, P(VR), SIZE, P(VR), SIZE, P(F64), SIZE, P(F64), SIZE]),
    "GetIntervalDecimal": (INT, [VOIDP, P(VR), SIZE, P(F64), P(INT)]),
    "GetIntervalFraction": (INT, [VOIDP, P(VR), SIZE, P(U64), P(U64), P(INT)]),
    "GetShiftDecimal": (INT, [VOIDP, P(VR), SIZE, P(F64)]),
    "GetShiftFraction": (INT, [VOIDP, P(VR), SIZE, P(U64), P(U64)]),
    "SetIntervalDecimal": (INT, [VOIDP, P(VR), SIZE, P(F64)]),
    "SetIntervalFraction": (INT, [VOIDP, P(VR), SIZE, P(U64), P(U64)]),
    "SetShiftDecimal": (INT, [VOIDP, P(VR), SIZE, P(F64)]),
    "SetShiftFraction": (INT, [VOIDP, P(VR), SIZE, P(U64), P(U64)]),
    "EvaluateDiscreteStates": (INT, [VOIDP]),
    "UpdateDiscreteStates": (INT, [VOIDP, P(BOOL), P(BOOL), P(BOOL), P(BOOL), P(BOOL), P(F64)]),
    "EnterContinuousTimeMode": (INT, [VOIDP]),
    "CompletedIntegratorStep": (INT, [VOIDP, BOOL, P(BOOL), P(BOOL)]),
    "SetTime": (INT, [VOIDP, F64]),
    "SetContinuousStates": (INT, [VOIDP, P(F64), SIZE]),
    "GetContinuousStateDerivatives": (INT, [VOIDP, P(F64), SIZE]),
    "GetEventIndicators": (INT, [VOIDP, P(F64), SIZE]),
    "GetContinuousStates": (INT, [VOIDP, P(F64), SIZE]),
    "GetNominalsOfContinuousStates": (INT, [VOIDP, P(F64), SIZE]),
    "GetNumberOfEventIndicators": (INT, [VOIDP, P(SIZE)]),
    "GetNumberOfContinuousStates": (INT, [VOIDP, P(SIZE)]),
    "EnterStepMode": (INT, [VOIDP]),
    "GetOutputDerivatives": (INT, [VOIDP, P(VR), SIZE, P(I32), P(F64), SIZE]),
    "DoStep": (INT, [VOIDP, F64, F64, BOOL, P(BOOL), P(BOOL), P(BOOL), P(F64)]),
    "ActivateModelPartition": (INT, [VOIDP, VR, F64]),
}


def vrs(*refs: int):
    return (VR * len(refs))(*refs)


def array(element, *values):
    return (element * len(values))(*values)


class Library:
    """pam3.so with every fmi3 function typed; fn("DoStep", c, ...) returns the status."""

    def __init__(self, so: Path, guid: str) -> None:
        self.dll = C.CDLL(str(so))
        self.guid = guid  # the instantiationToken
        self.fns = {}
        for name, (restype, argtypes) in SIGNATURES.items():
            f = getattr(self.dll, "fmi3" + name)
            f.restype, f.argtypes = restype, argtypes
            self.fns[name] = f
        self.dll.fmi3GetVersion.restype = CHARP

    def __call__(self, name: str, *args):
        return self.fns[name](*args)


class Step:
    """The output arguments of one fmi3DoStep."""

    def __init__(self) -> None:
        self.event, self.terminate, self.early = BOOL(), BOOL(), BOOL()
        self.last = F64(-1.0)

    def args(self) -> tuple:
        return (C.byref(self.event), C.byref(self.terminate), C.byref(self.early),
                C.byref(self.last))


class Instance(Calls):
    """One fmi3Instance and the messages its logger received: (status, category, text)."""

    STATE = ("GetFMUState", "SerializedFMUStateSize", "SerializeFMUState",
             "DeserializeFMUState", "FreeFMUState")

    def __init__(self, lib: Library, *, logger: bool = True, guid: str | None = "",
                 name: bytes | None = b"matrix", event_mode: bool = False,
                 early_return: bool = False, required: tuple[int, ...] = (),
                 logging_on: bool = False, interface: str = "CoSimulation") -> None:
        self.lib = lib
        self.messages: list[tuple[int, str, str]] = []
        self._logger = LOGGER(self._log) if logger else LOGGER()  # alive with the instance
        token = None if guid is None else (guid or lib.guid).encode()
        if interface == "ModelExchange":
            self.c = lib("InstantiateModelExchange", name, token, None, False, logging_on, None,
                         self._logger)
        elif interface == "ScheduledExecution":
            self.c = lib("InstantiateScheduledExecution", name, token, None, False, logging_on,
                         None, self._logger, None, None, None)
        else:
            self.c = lib("InstantiateCoSimulation", name, token, None, False, logging_on,
                         event_mode, early_return, vrs(*required) if required else None,
                         len(required), None, self._logger, INTERMEDIATE())
        self.extra: dict = {}
        self.last_step = Step()

    def _log(self, env, status, category, message) -> None:
        self.messages.append((status, (category or b"").decode(), (message or b"").decode()))

    def step(self, t: float, h: float) -> int:
        """fmi3DoStep(t, h); its outputs in last_step."""
        self.last_step = Step()
        return self("DoStep", t, h, True, *self.last_step.args())
