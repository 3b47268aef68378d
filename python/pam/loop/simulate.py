"""One closed-loop run to its positioning point (`pam loop`, and every simulated run of
`pam loop-scan`, pam.loop.scan).

A run is pam.loop.system's description with overrides, packed into an SSP and run by one
of the runners of pam.loop.cosimulation (the container FMU unless told otherwise); its
numbers are pam.loop.metrics'. Every run is a task for pam.engine.workers, which packs
and builds its own SSP and container where it runs, so that a Dask worker needs nothing
but the installed package.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pam.loop.cosimulation import RUNNERS, Trace
from pam.loop.metrics import Positioning, positioning
from pam.loop.system import STEP, STOP_TIME, Loop, LoopError, pack, unit_fmus


def steps_per_period(n: float, step: float) -> float:
    return 1.0 / (n * step)


def check_grid(n: float, step: float) -> None:
    """A PWM period must be a whole number of communication steps: controller.fmu
    takes a sample due inside a step with the input set at the step's start and shows
    it at the step's end, after pam.fmu has latched that period's duty, so the duty
    would act a whole period late."""
    m = steps_per_period(n, step)
    if abs(m - round(m)) > 1e-6 * m or round(m) < 1:
        raise LoopError(f"n = {n:g} Hz with a step of {step:g} s: a PWM period is {m:.6g} "
                        "steps; it must be a whole number of them (e.g. n = "
                        f"{snap(n, step):.6g} Hz)")


def snap(n: float, step: float) -> float:
    """The frequency nearest to n whose period is a whole number of steps."""
    return 1.0 / (max(1, round(steps_per_period(n, step))) * step)


@dataclass(frozen=True)
class Task:
    """One closed-loop run: the unit of work of a pool (picklable)."""

    overrides: dict[str, float] = field(default_factory=dict)
    stop_time: float = STOP_TIME
    step: float = STEP
    runner: str = "container"

    @property
    def loop(self) -> Loop:
        return Loop.with_overrides(self.overrides)


def check(task: Task) -> Loop:
    """Everything a run needs, checked before it starts; LoopError says what is wrong."""
    if task.runner not in RUNNERS:
        raise LoopError(f"runner {task.runner!r} is not one of {', '.join(RUNNERS)}")
    loop = task.loop
    check_grid(loop.n, task.step)
    count = task.stop_time / task.step
    if abs(count - round(count)) > 1e-6 * count or round(count) < 1:
        raise LoopError(f"stop time {task.stop_time:g} s is not a whole number of steps "
                        f"of {task.step:g} s")
    if task.stop_time * loop.n < 1.0 - 1e-9:
        raise LoopError(f"stop time {task.stop_time:g} s is shorter than one PWM period "
                        f"at n = {loop.n:g} Hz")
    preflight(loop, task.runner)
    return loop


def preflight(loop: Loop, runner: str = "container") -> None:
    """Each unit instantiated and initialised with its values, as a runner will: a
    value or a combination it refuses is a LoopError with the unit's own message.
    Real, Integer and (but not for libcosim, whose SSP loader ignores them)
    Enumeration variables."""
    from fmpy import read_model_description

    fmus = unit_fmus()
    for unit, values in loop.unit_values().items():
        description = read_model_description(str(fmus[unit]))
        known = {v.name: v for v in description.modelVariables}
        for name, value in values.items():
            variable = known.get(name)
            if variable is None or variable.causality not in ("parameter", "input"):
                raise LoopError(f"{unit}.{name}: {unit}.fmu has no parameter or input "
                                f"{name!r}")
            kinds = ("Real", "Integer") + (() if runner == "libcosim" else ("Enumeration",))
            if variable.type not in kinds:
                raise LoopError(f"{unit}.{name} is of type {variable.type}: the {runner} runner "
                                "sets only " + ", ".join(kinds) + " variables"
                                + (" (libcosim ignores the others)"
                                   if runner == "libcosim" else ""))
            lo, hi = (-math.inf if variable.min is None else float(variable.min),
                      math.inf if variable.max is None else float(variable.max))
            if not (math.isfinite(value) and lo <= value <= hi):
                raise LoopError(f"{unit}.{name} = {value:g} is not accepted: {unit}.fmu "
                                f"takes {lo:g} to {hi:g}")
        _initialise(unit, fmus[unit], description, values)


def _initialise(unit: str, path: Path, description: object,
                values: Mapping[str, float]) -> None:
    """Instantiate, set, initialise, free; the FMU's last message if it refuses."""
    import shutil

    from fmpy import extract
    from fmpy.simulation import instantiate_fmu

    messages: list[str] = []

    def log(env: object, name: object, status: int, category: object,
            message: bytes) -> None:
        messages.append(message.decode(errors="replace"))

    known = {v.name: v for v in description.modelVariables}  # type: ignore[attr-defined]
    folder = extract(str(path))
    fmu = None
    try:
        fmu = instantiate_fmu(folder, description, fmi_type="CoSimulation", logger=log)
        fmu.setupExperiment(startTime=0.0)
        for name, value in values.items():
            vr = [known[name].valueReference]
            if known[name].type == "Real":
                fmu.setReal(vr, [float(value)])  # an Enumeration is set as an Integer
            else:
                fmu.setInteger(vr, [int(value)])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.terminate()
    except Exception as error:  # fmpy raises on a refused call; the FMU logged why
        raise LoopError(f"{unit}.fmu refuses the values: "
                        f"{messages[-1] if messages else error}") from None
    finally:
        if fmu is not None:
            fmu.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)


def run_trace(task: Task, ssp_copy: Path | None = None) -> Trace:
    """The trace of one run (pam.loop.cosimulation.TRACE); `ssp_copy`: keep its SSP
    there."""
    with tempfile.TemporaryDirectory(prefix="pam-loop-") as folder:
        ssp = pack(task.loop, Path(folder) / "loop.ssp", stop_time=task.stop_time)
        trace = RUNNERS[task.runner](ssp, task.stop_time, task.step)
        if ssp_copy is not None:
            ssp_copy.write_bytes(ssp.read_bytes())
    return trace


def run_point(task: Task) -> Positioning:
    # module-level, so that process pools and Dask can pickle it
    loop = task.loop
    return positioning(run_trace(task), loop.n, loop.values["x_target"])


def columns_of(trace: Trace) -> dict[str, np.ndarray]:
    return {name: trace[name] for name in trace.dtype.names}
