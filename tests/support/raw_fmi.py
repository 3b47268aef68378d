"""A raw FMI 2.0 master over ctypes, for the calls fmpy's wrappers would never make:
NULL pointers, wrong counts, a missing logger. Every function returns the bare status;
each instance keeps the messages logged to it."""

import ctypes as C
from collections.abc import Callable
from pathlib import Path

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
CO_SIMULATION, MODEL_EXCHANGE = 1, 0
LAST_SUCCESSFUL_TIME, TERMINATED = 2, 3  # fmi2StatusKind

VOIDP, INT, UINT, SIZE, DOUBLE, CHARP = (C.c_void_p, C.c_int, C.c_uint, C.c_size_t,
                                         C.c_double, C.c_char_p)
P = C.POINTER
LOGGER = C.CFUNCTYPE(None, VOIDP, CHARP, INT, CHARP, CHARP)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", VOIDP), ("freeMemory", VOIDP),
                ("stepFinished", VOIDP), ("componentEnvironment", VOIDP)]


SIGNATURES = {
    "Instantiate": (VOIDP, [CHARP, INT, CHARP, CHARP, P(Callbacks), INT, INT]),
    "FreeInstance": (None, [VOIDP]),
    "SetDebugLogging": (INT, [VOIDP, INT, SIZE, P(CHARP)]),
    "SetupExperiment": (INT, [VOIDP, INT, DOUBLE, DOUBLE, INT, DOUBLE]),
    "EnterInitializationMode": (INT, [VOIDP]),
    "ExitInitializationMode": (INT, [VOIDP]),
    "Terminate": (INT, [VOIDP]),
    "Reset": (INT, [VOIDP]),
    "GetReal": (INT, [VOIDP, P(UINT), SIZE, P(DOUBLE)]),
    "GetInteger": (INT, [VOIDP, P(UINT), SIZE, P(INT)]),
    "GetBoolean": (INT, [VOIDP, P(UINT), SIZE, P(INT)]),
    "GetString": (INT, [VOIDP, P(UINT), SIZE, P(CHARP)]),
    "SetReal": (INT, [VOIDP, P(UINT), SIZE, P(DOUBLE)]),
    "SetInteger": (INT, [VOIDP, P(UINT), SIZE, P(INT)]),
    "SetBoolean": (INT, [VOIDP, P(UINT), SIZE, P(INT)]),
    "SetString": (INT, [VOIDP, P(UINT), SIZE, P(CHARP)]),
    "DoStep": (INT, [VOIDP, DOUBLE, DOUBLE, INT]),
    "CancelStep": (INT, [VOIDP]),
    "GetStatus": (INT, [VOIDP, INT, P(INT)]),
    "GetRealStatus": (INT, [VOIDP, INT, P(DOUBLE)]),
    "GetIntegerStatus": (INT, [VOIDP, INT, P(INT)]),
    "GetBooleanStatus": (INT, [VOIDP, INT, P(INT)]),
    "GetStringStatus": (INT, [VOIDP, INT, P(CHARP)]),
    "GetFMUstate": (INT, [VOIDP, P(VOIDP)]),
    "SetFMUstate": (INT, [VOIDP, VOIDP]),
    "FreeFMUstate": (INT, [VOIDP, P(VOIDP)]),
    "SerializedFMUstateSize": (INT, [VOIDP, VOIDP, P(SIZE)]),
    "SerializeFMUstate": (INT, [VOIDP, VOIDP, P(C.c_char), SIZE]),
    "DeSerializeFMUstate": (INT, [VOIDP, P(C.c_char), SIZE, P(VOIDP)]),
    "SetRealInputDerivatives": (INT, [VOIDP, P(UINT), SIZE, P(INT), P(DOUBLE)]),
    "GetRealOutputDerivatives": (INT, [VOIDP, P(UINT), SIZE, P(INT), P(DOUBLE)]),
    "GetDirectionalDerivative": (INT, [VOIDP, P(UINT), SIZE, P(UINT), SIZE, P(DOUBLE),
                                       P(DOUBLE)]),
}


def vrs(*refs: int):
    return (UINT * len(refs))(*refs)


def reals(*values: float):
    return (DOUBLE * len(values))(*values)


def ints(*values: int):
    return (INT * len(values))(*values)


class Library:
    """pam.so with every fmi2 function typed; fn("DoStep", c, ...) returns the status."""

    def __init__(self, so: Path, guid: str) -> None:
        self.dll = C.CDLL(str(so))
        self.guid = guid
        libc = C.CDLL(None)
        self.calloc = C.cast(libc.calloc, VOIDP).value
        self.free = C.cast(libc.free, VOIDP).value
        self.fns = {}
        for name, (restype, argtypes) in SIGNATURES.items():
            f = getattr(self.dll, "fmi2" + name)
            f.restype, f.argtypes = restype, argtypes
            self.fns[name] = f

    def __call__(self, name: str, *args):
        return self.fns[name](*args)


class Calls:
    """What an instance of either FMI version does alike: call a function on itself, and
    the FMU-state round trip under the version's names (STATE: get, size, serialize,
    deserialize, free)."""

    STATE = ("GetFMUstate", "SerializedFMUstateSize", "SerializeFMUstate",
             "DeSerializeFMUstate", "FreeFMUstate")
    lib: Callable[..., object]
    c: object
    messages: list[tuple[int, str, str]]

    def __call__(self, name: str, *args):
        return self.lib(name, self.c, *args)

    def get_state(self):
        state = VOIDP()
        return self(self.STATE[0], C.byref(state)), state

    def serialize(self, state) -> bytes:
        size = SIZE()
        assert self(self.STATE[1], state, C.byref(size)) == OK
        buffer = C.create_string_buffer(size.value)
        assert self(self.STATE[2], state, buffer, size) == OK
        return buffer.raw

    def deserialize(self, data: bytes):
        state = VOIDP()
        buffer = C.create_string_buffer(data, len(data))
        return self(self.STATE[3], buffer, len(data), C.byref(state)), state

    def free_state(self, state) -> int:
        return self(self.STATE[4], C.byref(state))

    def errors(self) -> list[str]:
        return [text for status, _, text in self.messages if status >= DISCARD]

    def close(self) -> None:
        if self.c:
            self.lib("FreeInstance", self.c)
        self.c = None


class Instance(Calls):
    """One fmi2Component and the messages its logger received: (status, category, text)."""

    def __init__(self, lib: Library, *, logger: bool = True, callbacks: bool = True,
                 guid: str | None = "", name: bytes | None = b"matrix",
                 fmu_type: int = CO_SIMULATION) -> None:
        self.lib = lib
        self.messages: list[tuple[int, str, str]] = []
        self._logger = LOGGER(self._log)  # kept alive as long as the instance
        self.callbacks = Callbacks(self._logger if logger else LOGGER(), lib.calloc, lib.free,
                                   None, None)
        guid_bytes = None if guid is None else (guid or lib.guid).encode()
        self.c = lib("Instantiate", name, fmu_type, guid_bytes, None,
                     C.byref(self.callbacks) if callbacks else None, 0, 0)

    def _log(self, env, name, status, category, message) -> None:
        self.messages.append((status, (category or b"").decode(), (message or b"").decode()))

