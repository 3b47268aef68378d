"""Four runners of the closed loop's SSP (pam.loop.system): fmpy's SSP support,
libcosim (libcosimpy), one container FMU built with fmpy from the same SSD, and the
units of the three FMUs stepped in process by the same scheme (pam.loop.in_process). Each
returns the trace pam.loop.system.TRACE names as an fmpy-style structured array
('time' and one field per name), on the grid t = k*step, k = 0 .. stop/step, the values
at t being those after the step that ends there (at k = 0 those after initialisation).

All four are the same co-simulation scheme: a fixed step; every unit steps from the
same communication point with the inputs of that point (a Jacobi scheme), the outputs
are passed on after all have stepped; start values are passed around the loop once
before the first step. At the same step they agree to the bit where the master hands
the units the same instants (fmpy's SSP support can take either clock, CLOCKS), and
within the units' solver tolerance across libcosim's integer-nanosecond clock and the
container's k*step. Outputs that follow an input at once (the muscle's force F of the
pressure p, the controller's duty of x at a sample instant) are read by libcosim and
fmpy's SSP support before the values are passed on, by the container after.
"""

from __future__ import annotations

import shutil
import tempfile
import uuid
import zipfile
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from pam.loop.system import BINDINGS, INTEGERS, TRACE

Trace = np.ndarray  # structured: 'time' and the TRACE names
NS = 1_000_000_000  # libcosim counts time in integer nanoseconds
DTYPE = np.dtype([("time", "f8")] + [(name, "f8") for name in TRACE])


def steps_of(stop_time: float, step: float) -> int:
    count = round(stop_time / step)
    if count < 1 or abs(count * step - stop_time) > 1e-9 * max(1.0, stop_time):
        raise ValueError(f"stop time {stop_time:g} s is not a whole number of steps of "
                         f"{step:g} s")
    return count


def nanoseconds(step: float) -> int:
    """The step in libcosim's integer nanoseconds; it must be a whole number of them."""
    count = round(step * NS)
    if count < 1 or abs(count - step * NS) > 1e-6 * step * NS:
        raise ValueError(f"step {step:g} s is not a whole number of nanoseconds")
    return count


def _libcosim_clock(count: int, step: float) -> tuple[np.ndarray, np.ndarray]:
    """libcosim counts integer nanoseconds, converts a point as count/1e9 (std::chrono)
    and hands a unit the difference of the converted ends as its step."""
    points = np.arange(count + 1) * nanoseconds(step) / NS
    return points, np.diff(points)


def _container_clock(count: int, step: float) -> tuple[np.ndarray, np.ndarray]:
    """The container multiplies its step count by its step, and hands that step."""
    return np.arange(count + 1) * step, np.full(count, step)


# The communication points k = 0..count of each master and the steps it hands a unit,
# to the bit.
CLOCKS: dict[str, Callable[[int, float], tuple[np.ndarray, np.ndarray]]] = {
    "libcosim": _libcosim_clock, "container": _container_clock,
}


def _trace(time: np.ndarray, columns: Mapping[str, np.ndarray]) -> Trace:
    out = np.empty(time.size, DTYPE)
    out["time"] = time
    for name in TRACE:
        out[name] = columns[name]
    return out


def _unit_parameters(ssp: Path) -> dict[str, dict[str, str]]:
    """Unit -> {variable: value text}: the SSD's parameter sets, read by fmpy."""
    from fmpy.ssp.ssd import find_components, read_ssd

    ssd = read_ssd(str(ssp))
    return {c.name: {p.name: p.value for b in c.parameterBindings
                     for s in b.parameterValues for p in s.parameters}
            for c in find_components(ssd.system)}


# ---- (a) fmpy's SSP support ------------------------------------------------------------

def run_fmpy_ssp(ssp: Path, stop_time: float, step: float, clock: str = "libcosim") -> Trace:
    """fmpy.ssp: its SSD reader, instantiation, parameter setting and step of a unit.
    Its simulate_ssp is not used as it stands: it starts every connector at 0.0 and
    passes no start values before the first step, so pam.fmu would latch duty 0 for the
    whole first PWM period and the muscle would see 0 Pa for one step; it applies only a
    parameter set given as an argument, not the SSD's own; and it labels each row with
    the time before the step. This loop is its loop with those three fixed.

    `clock`: the communication points as libcosim computes them (k*step in integer
    nanoseconds, then seconds) or as the container does (k*step in double); they
    differ in the last bit, which is enough to send an adaptive solver along another
    sequence of steps."""
    from fmpy import extract
    from fmpy.ssp import simulation as ssp_sim
    from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, get_connections, read_ssd

    count = steps_of(stop_time, step)
    if clock not in CLOCKS:
        raise ValueError(f"clock {clock!r} is not one of {', '.join(CLOCKS)}")
    points, sizes = CLOCKS[clock](count, step)
    ssd = read_ssd(str(ssp))
    ssp_sim.add_path(ssd.system)
    components = find_components(ssd.system)
    by_name = {c.name: c for c in components}
    connections = get_connections(ssd.system)
    # the SSD's per-unit bindings as the prefixed set that fmpy applies
    parameters = ParameterSet(parameters=[
        Parameter(name=f"{c.name}.{p.name}", type=p.type, value=p.value)
        for c in components for b in c.parameterBindings for s in b.parameterValues
        for p in s.parameters])
    recorded = [target.partition(".")[::2] for target in TRACE.values()]
    rows = np.empty((count + 1, len(recorded)))
    unzipdir = extract(str(ssp))
    started = []
    try:
        for component in components:
            ssp_sim.instantiate_fmu(component, unzipdir, 0.0, stop_time, parameters)
            started.append(component)

        def record(k: int) -> None:
            rows[k] = [ssp_sim.get_value(by_name[u], v) for u, v in recorded]

        for start, end in connections:  # the start values, once around the loop
            end.value = ssp_sim.get_value(start.parent, start.name)
        record(0)
        for k in range(count):
            for component in components:
                ssp_sim.do_step(component, points[k], sizes[k])
            for start, end in connections:
                end.value = start.value
            record(k + 1)
    finally:
        for component in started:
            component.fmu.terminate()
            component.fmu.freeInstance()
            shutil.rmtree(component.unzipdir, ignore_errors=True)
        shutil.rmtree(unzipdir, ignore_errors=True)
    return _trace(points, dict(zip(TRACE, rows.T, strict=True)))


# ---- (b) libcosim ----------------------------------------------------------------------


def run_libcosim(ssp: Path, stop_time: float, step: float) -> Trace:
    """libcosim's SSP loader and fixed-step algorithm, through libcosimpy; its time
    series observer records every step (step 0 is after initialisation)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    count = steps_of(stop_time, step)
    step_ns = nanoseconds(step)
    # libcosim warns of every Enumeration variable it ignores (pam.fmu's switches)
    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
    index = {info.name.decode(): info.index for info in execution.slave_infos()}
    refs = {unit: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
            for unit, i in index.items()}
    # its default buffer keeps the last 10000 samples only
    observer = CosimObserver.create_time_series(buffer_size=count + 1)
    execution.add_observer(observer)
    watched = []
    for target in TRACE.values():
        unit, _, variable = target.partition(".")
        watched.append((index[unit], refs[unit][variable]))
        observer.start_time_series(*watched[-1], CosimVariableType.REAL)
    if not execution.simulate_until(count * step_ns):
        raise RuntimeError("libcosim stopped before the stop time")
    columns, time = {}, np.arange(count + 1) * step_ns
    for name, (slave, ref) in zip(TRACE, watched, strict=True):
        # libcosimpy trims a reply by the number of its step numbers that are 0, which
        # drops the last sample of a reply that starts at step 0: fetch the tail apart
        times, steps, values = observer.time_series_real_samples(slave, ref, 0, count + 1)
        if len(values) < count + 1:
            more = observer.time_series_real_samples(slave, ref, len(values),
                                                     count + 1 - len(values))
            times, steps, values = (list(a) + list(b) for a, b in
                                    zip((times, steps, values), more, strict=True))
        if list(steps) != list(range(count + 1)) or list(times) != list(time):
            raise RuntimeError(f"libcosim did not record {name} at every one of the "
                               f"{count + 1} communication points")
        columns[name] = np.asarray(values)
    return _trace(time / NS, columns)


# ---- (c) one container FMU ------------------------------------------------------------

@contextmanager
def _unpacked(ssp: Path) -> Iterator[Path]:
    folder = Path(tempfile.mkdtemp(prefix="pam-ssp-"))
    try:
        with zipfile.ZipFile(ssp) as archive:
            archive.extractall(folder)
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def build_container(ssp: Path, path: Path, step: float) -> Path:
    """loop.fmu: the SSD's units, connections and parameter values as one FMI 2.0
    co-simulation FMU (fmpy.container_fmu), stepping its units every `step` seconds.
    Its parameters are the loop's (one `n` sets pam.n and controller.n, as the SSD
    does) and the other values the SSD sets, by their dotted names; its outputs the
    TRACE names."""
    import attrs
    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import (
        CoSimulation,
        DefaultExperiment,
        ModelDescription,
        ModelVariable,
    )
    from fmpy.ssp.ssd import find_components, read_ssd

    ssd = read_ssd(str(ssp))
    values = _unit_parameters(ssp)
    with _unpacked(ssp) as folder:
        units: dict[str, Component] = {}
        variables: dict[str, dict[str, ModelVariable]] = {}
        for element in find_components(ssd.system):
            filename = folder / element.source
            description = read_model_description(str(filename))
            units[element.name] = Component(element.name, filename, description)
            variables[element.name] = {v.name: v for v in description.modelVariables}

        def target(dotted: str) -> tuple[Component, ModelVariable]:
            unit, _, name = dotted.partition(".")
            return units[unit], variables[unit][name]

        mappings: dict[ModelVariable, list[tuple[Component, ModelVariable]]] = {}
        shared = {t for targets in BINDINGS.values() for t in targets}
        for name, targets in BINDINGS.items():
            texts = {values[t.partition(".")[0]][t.partition(".")[2]] for t in targets}
            if len(texts) != 1:
                raise ValueError(f"the SSD gives {name}'s units different values: {texts}")
            kind = "Integer" if name in INTEGERS else "Real"
            mappings[ModelVariable(name=name, type=kind, causality="parameter",
                                   variability="fixed", initial="exact",
                                   start=texts.pop())] = [target(t) for t in targets]
        for unit, unit_values in values.items():
            for name, text in unit_values.items():
                dotted = f"{unit}.{name}"
                if dotted not in shared:
                    kind = "Integer" if dotted in INTEGERS else "Real"
                    mappings[ModelVariable(name=dotted, type=kind, causality="parameter",
                                           variability="fixed", initial="exact",
                                           start=text)] = [target(dotted)]
        for name, dotted in TRACE.items():
            mappings[ModelVariable(name=name, type="Real", causality="output",
                                   variability="continuous", initial="calculated")] = \
                [target(dotted)]
        connections = []
        # The container passes values connection by connection, reading each output
        # after the inputs set before it: read the units whose output follows an input
        # at once (the controller's duty at a sample instant) before setting that
        # input, so that every unit reads the outputs of the same point (Jacobi), as
        # libcosim and fmpy's SSP support do
        for c in reversed(ssd.system.connections):
            (a, out), (b, into) = target(f"{c.startElement}.{c.startConnector}"), \
                target(f"{c.endElement}.{c.endConnector}")
            # fmpy writes a connection's type as its FMI 2 name (Real), which its
            # container binary does not read: give it the name it reads (Float64)
            out, into = (attrs.evolve(v, type="Float64") for v in (out, into))
            connections.append(Connection(a, [out], b, [into]))
        time = ModelVariable(name="time", type="Real", causality="independent",
                             variability="continuous")
        description = ModelDescription(
            fmiVersion="2.0", modelName="pam-loop", instantiationToken=str(uuid.uuid4()),
            description="the closed loop of pam.fmu, muscle.fmu and controller.fmu",
            defaultExperiment=DefaultExperiment(startTime="0", stepSize=repr(step)),
            coSimulation=CoSimulation(fixedInternalStepSize=step),
            modelVariables=[time, *mappings])
        config = Configuration(parallelDoStep=False, modelDescription=description,
                               components=list(units.values()), connections=connections,
                               variableMappings=mappings)
        scratch = Path(tempfile.mkdtemp(prefix="pam-container-"))
        try:
            built, unzipped = scratch / "loop.fmu", scratch / "unzipped"
            unzipped.mkdir()  # fmpy empties it first, and needs it to exist
            create_container_fmu(config, unzipped, built)
            _keep_platforms(built, path, _platforms(units.values()))
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
    return path


def _platforms(units: Iterable[object]) -> set[str]:
    """The FMI 2.0 platforms every unit has a binary for."""
    common: set[str] | None = None
    for unit in units:
        with zipfile.ZipFile(unit.filename) as archive:  # type: ignore[attr-defined]
            have = {name.split("/")[1] for name in archive.namelist()
                    if name.startswith("binaries/") and name.count("/") >= 2}
        common = have if common is None else common & have
    return common or set()


def _keep_platforms(built: Path, path: Path, platforms: set[str]) -> None:
    """fmpy ships the container's own binary for every platform it has one for; keep
    those the units run on too, so that the container claims no platform it fails on."""
    with zipfile.ZipFile(built) as source, \
            zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as target:
        for item in source.infolist():
            parts = item.filename.split("/")
            if parts[0] == "binaries" and len(parts) > 2 and parts[1] not in platforms:
                continue
            target.writestr(item, source.read(item))


def run_container(container: Path, stop_time: float, step: float,
                  start_values: Mapping[str, float] | None = None,
                  tolerance: float | None = None) -> Trace:
    """The container FMU through fmpy.simulate_fmu, output every `step`. `tolerance`,
    if given, is handed to every unit's solver (fmi2SetupExperiment); else they use
    their default (1e-6), as the other runners' units do."""
    import fmpy

    count = steps_of(stop_time, step)
    # no stop time: the other runners set none, and a unit's solver may use it
    result = fmpy.simulate_fmu(str(container), stop_time=count * step, step_size=step,
                               output_interval=step, output=list(TRACE),
                               start_values=dict(start_values or {}),
                               relative_tolerance=tolerance, set_stop_time=False)
    if result.size != count + 1:
        raise RuntimeError(f"the container returned {result.size} rows, not {count + 1}")
    return _trace(np.arange(count + 1) * step, {name: result[name] for name in TRACE})


def run_container_ssp(ssp: Path, stop_time: float, step: float) -> Trace:
    """(c) from the SSP: build the container beside it, then run it."""
    with tempfile.TemporaryDirectory(prefix="pam-loop-") as folder:
        container = build_container(ssp, Path(folder) / "loop.fmu", step)
        return run_container(container, stop_time, step)


# ---- (d) the units in process ---------------------------------------------------------

def run_core(ssp: Path, stop_time: float, step: float) -> Trace:
    """The SSD's parameter sets on the three units of the FMUs, stepped in one process
    by the same scheme and the container's clock (pam.loop.in_process): the trace equals
    fmpy's SSP support's with that clock to the bit (tests/loop/test_loop_core.py), at a
    fraction of the cost, and without the FMUs."""
    from pam.loop.in_process import LoopCore

    count = steps_of(stop_time, step)
    values = {unit: {name: float(text) for name, text in named.items()}
              for unit, named in _unit_parameters(ssp).items()}
    with LoopCore(values, step) as loop:
        rows = loop.trajectory(count)
    return _trace(np.arange(count + 1) * step, {name: rows[name] for name in TRACE})


RUNNERS: dict[str, Callable[[Path, float, float], Trace]] = {
    "fmpy-ssp": run_fmpy_ssp, "libcosim": run_libcosim, "container": run_container_ssp,
    "core": run_core,
}
