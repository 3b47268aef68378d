"""A minimal FMI master on fmpy's FMU2Slave: one instance, a logger that keeps every
message, and raw statuses instead of exceptions, so tests can check both."""

from collections.abc import Sequence
from ctypes import byref
from pathlib import Path

from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3


class Host:
    def __init__(self, unzipped: Path, model_description, logging_on: bool = False,
                 instantiate: bool = True) -> None:
        self.md = model_description
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.messages: list[tuple[int, str, str]] = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)  # kept alive with the host
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(guid=model_description.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=model_description.coSimulation.modelIdentifier,
                             instanceName="host")
        if instantiate:
            self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def _log(self, env, name, status, category, message) -> None:
        self.messages.append((status, category.decode(), message.decode()))

    def call(self, method: str, *args) -> int:
        """Calls an FMU2Slave method; returns the FMI status instead of raising."""
        try:
            getattr(self.fmu, method)(*args)
        except FMICallException as e:
            return e.status
        return OK

    def errors(self) -> list[str]:
        return [m for status, _, m in self.messages if status >= DISCARD]

    def set(self, **values: float) -> int:
        for name, value in values.items():
            status = self.call(_setter(self.md, name), [self.vr[name]], [value])
            if status != OK:
                return status
        return OK

    def get(self, names: Sequence[str]) -> list[float]:
        return self.fmu.getReal([self.vr[n] for n in names])

    def start(self, tolerance: float | None = None, stop_time: float | None = None,
              **values: float) -> None:
        assert self.set(**values) == OK, self.errors()
        self.fmu.setupExperiment(tolerance=tolerance, startTime=0.0, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def close(self) -> None:
        self.fmu.freeInstance()


def _setter(md, name: str) -> str:
    kind = next(v.type for v in md.modelVariables if v.name == name)
    return {"Real": "setReal", "Enumeration": "setInteger", "Integer": "setInteger",
            "Boolean": "setBoolean"}[kind]

