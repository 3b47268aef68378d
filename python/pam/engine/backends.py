"""The engines that advance one configuration through a grid of times: the C core
in-process (cffi), pam.fmu itself (fmu) and its FMI 3.0 sibling pam3.fmu (fmu3), both
through fmpy.

All stop the solver at every requested time (an output time of `core.Run`, a
communication point of the FMU), so on the same grid they give the same numbers to
solver round-off.
"""

from __future__ import annotations

import shutil
from collections.abc import Mapping
from functools import cache
from multiprocessing.util import Finalize
from typing import Protocol

import numpy as np

from pam.engine import core
from pam.engine.fmu import configure
from pam.engine.native import fmu3_path, fmu_path

ENGINES = ("cffi", "fmu", "fmu3")


class Stepper(Protocol):
    def advance(self, t: np.ndarray, names: tuple[str, ...]) -> dict[str, np.ndarray]:
        """Advances through t (increasing); the outputs `names` at each time."""
        ...

    def close(self) -> None: ...


class CffiStepper:
    def __init__(self, values: Mapping[str, float], rtol: float) -> None:
        self._run = core.Run(values, rtol=rtol)

    def advance(self, t: np.ndarray, names: tuple[str, ...]) -> dict[str, np.ndarray]:
        out = self._run.advance(t)
        return {name: out[name] for name in names}

    def close(self) -> None:
        self._run.close()


@cache
def _unpacked_fmu(fmi: int = 2) -> tuple[str, object]:
    """pam.fmu (or pam3.fmu) unzipped once per process (removed at exit), and its
    description."""
    from fmpy import extract, read_model_description

    directory = extract(str(fmu_path() if fmi == 2 else fmu3_path()))
    # a Finalize, not atexit: worker processes of a pool run these, not atexit handlers
    Finalize(None, shutil.rmtree, args=(directory,), kwargs={"ignore_errors": True},
             exitpriority=0)
    return directory, read_model_description(directory)


class FmuStepper:
    def __init__(self, values: Mapping[str, float], rtol: float) -> None:
        from fmpy.fmi2 import FMU2Slave

        directory, md = _unpacked_fmu()
        self._vars = {v.name: v for v in md.modelVariables}
        self._fmu = FMU2Slave(guid=md.guid, unzipDirectory=directory,
                              modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName="pam")
        self._fmu.instantiate()
        try:
            self._fmu.setupExperiment(tolerance=rtol, startTime=0.0)
            for name, value in values.items():
                self._set(name, value)
            self._fmu.enterInitializationMode()
            self._fmu.exitInitializationMode()
        except Exception:
            self._fmu.freeInstance()
            raise
        self._time = 0.0

    def _set(self, name: str, value: float) -> None:
        var = self._vars[name]
        if var.type == "Real":
            self._fmu.setReal([var.valueReference], [float(value)])
        elif var.type == "Boolean":
            self._fmu.setBoolean([var.valueReference], [bool(value)])
        else:  # Integer and Enumeration
            self._fmu.setInteger([var.valueReference], [int(value)])

    def advance(self, t: np.ndarray, names: tuple[str, ...]) -> dict[str, np.ndarray]:
        refs = [self._vars[name].valueReference for name in names]
        rows = np.empty((t.size, len(names)))
        for i, ti in enumerate(t):
            if ti > self._time:  # t = 0 reads the initial outputs: no step to take
                self._fmu.doStep(self._time, float(ti) - self._time)
                self._time = float(ti)
            rows[i] = self._read(refs)
        return {name: rows[:, k] for k, name in enumerate(names)}

    def _read(self, refs: list[int]) -> list[float]:
        return self._fmu.getReal(refs)

    def close(self) -> None:
        self._fmu.terminate()
        self._fmu.freeInstance()


class Fmu3Stepper(FmuStepper):
    """pam3.fmu: the structural parameters go in first, in configuration mode; FMI 3.0's
    setters are typed (Float64, Int32, Enumeration as Int64, Boolean)."""

    def __init__(self, values: Mapping[str, float], rtol: float) -> None:
        from fmpy.fmi3 import FMU3Slave

        directory, md = _unpacked_fmu(3)
        self._vars = {v.name: v for v in md.modelVariables}
        self._fmu = FMU3Slave(guid=md.guid, unzipDirectory=directory,
                              modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName="pam3")
        self._fmu.instantiate()
        try:
            for name, value in configure(self._fmu, md, values).items():
                self._set(name, value)
            self._fmu.enterInitializationMode(tolerance=rtol, startTime=0.0)
            self._fmu.exitInitializationMode()
        except Exception:
            self._fmu.freeInstance()
            raise
        self._time = 0.0

    def _set(self, name: str, value: float) -> None:
        var = self._vars[name]
        setter = {"Float64": self._fmu.setFloat64, "Boolean": self._fmu.setBoolean,
                  "Int32": self._fmu.setInt32}.get(var.type, self._fmu.setInt64)
        setter([var.valueReference], [bool(value) if var.type == "Boolean" else
                                      float(value) if var.type == "Float64" else int(value)])

    def _read(self, refs: list[int]) -> list[float]:
        return self._fmu.getFloat64(refs)


def stepper(engine: str, values: Mapping[str, float], rtol: float) -> Stepper:
    if engine == "cffi":
        return CffiStepper(values, rtol)
    if engine == "fmu":
        return FmuStepper(values, rtol)
    if engine == "fmu3":
        return Fmu3Stepper(values, rtol)
    raise ValueError(f"unknown engine {engine!r} (one of {', '.join(ENGINES)})")
