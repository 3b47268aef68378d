"""The closed loop of the paper's Fig. 1, described once: pam.fmu fills the muscle,
muscle.fmu lifts the load, controller.fmu sets the duty from the load's position.

This module is the one description of the system (its units, their connections and its
parameter set); SystemStructure.ssd (SSP 1.0) is generated from it into build/loop.ssp,
and every runner (pam.loop.cosimulation: fmpy's SSP support, libcosim, one container
FMU) and the reference (pam.loop.monolithic) read that file or these values. The
description is Python, not a committed .ssd, for three reasons: a value the units share
(the PWM frequency n in pam.fmu and controller.fmu, the bladder length in pam.fmu and
the muscle, the atmosphere) is stated once here and written to every unit that takes it,
where an SSD must repeat it per component (SSP 1.0 system-level parameters are not read
by libcosim's SSP parser, and fmpy's SSP support applies only per-unit names); the
overrides of `pam loop --set` and the variants of `pam loop-scan` are the same
description with other values, not edited XML; and nothing can drift between a committed
file and the code that reads it. `python -m pam.loop.system FILE.ssd` writes the SSD of
the defaults for anyone who wants to read it.
"""

from __future__ import annotations

import math
import sys
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from pam.engine import fmu_path, loop_fmu_path

SSD_NS = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC_NS = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV_NS = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
for _prefix, _uri in (("ssd", SSD_NS), ("ssc", SSC_NS), ("ssv", SSV_NS)):
    ET.register_namespace(_prefix, _uri)
SSD_NAME = "SystemStructure.ssd"
FMU_TYPE = "application/x-fmu-sharedlibrary"


@dataclass(frozen=True)
class Unit:
    """One component of the system: its FMU and the connectors the loop uses."""

    name: str
    fmu: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    # recorded but not connected (locals and extra outputs), read by value reference
    recorded: tuple[str, ...] = ()


UNITS = (
    Unit("pam", "pam.fmu", inputs=("duty",), outputs=("p2",)),
    Unit("muscle", "muscle.fmu", inputs=("p",), outputs=("x", "F"), recorded=("kappa", "v")),
    Unit("controller", "controller.fmu", inputs=("x",), outputs=("duty",)),
)
# output -> input; in this order a single pass carries the start values around the loop
CONNECTIONS = (("pam.p2", "muscle.p"), ("muscle.x", "controller.x"),
               ("controller.duty", "pam.duty"))
# The trace every runner returns: its column name -> the unit's variable.
TRACE = {"x": "muscle.x", "duty": "controller.duty", "p2": "pam.p2", "F": "muscle.F",
         "kappa": "muscle.kappa", "v": "muscle.v"}

# The loop's parameters: each value stated once, with every unit variable it sets.
# x_start also sets the controller's input x: its first sample then sees the load's
# start whatever a runner does before the first step.
BINDINGS: dict[str, tuple[str, ...]] = {
    "p_supply": ("pam.p_supply",),
    "n": ("pam.n", "controller.n"),
    "L0": ("pam.L0", "muscle.L_n"),
    "D0": ("pam.D0", "muscle.D0"),
    "p_A": ("pam.p_A", "pam.p_init", "muscle.p_A"),
    "x_start": ("muscle.x_start", "controller.x"),
    "x_target": ("controller.x_target",),
    "K_p": ("controller.K_p",),
    "K_i": ("controller.K_i",),
    "band": ("controller.band",),
    "M": ("muscle.M",),
    "c": ("muscle.c",),
    "N_L": ("pam.N_L",),
    "N_0": ("pam.N_0",),
}
# written as ssv:Integer (an FMI 2.0 Enumeration is set as an Integer)
INTEGERS = frozenset({"N_L", "N_0", "pam.N_L", "pam.N_0", "pam.max_order", "pam.model",
                      "pam.waveform", "pam.friction", "pam.capacitance", "pam.solver"})
DEFAULTS: dict[str, float] = {
    "p_supply": 5e5, "n": 40.0, "L0": 2.0, "D0": 0.01, "p_A": 98000.0, "x_start": 0.0,
    "x_target": 0.2, "K_p": 4.0, "K_i": 0.0, "band": 0.004, "M": 5.0, "c": 300.0,
    "N_L": 1, "N_0": 1,
}
STOP_TIME = 3.0  # s, the default experiment
STEP = 1e-4  # s, the default communication step


class LoopError(ValueError):
    """A loop parameter name or value that is not accepted; str() is one line."""


@dataclass(frozen=True)
class Loop:
    """One configuration of the closed loop: the loop parameters (BINDINGS' names) and
    any other unit variable by its dotted name, e.g. {'pam.L': 1.0}."""

    values: dict[str, float] = field(default_factory=lambda: dict(DEFAULTS))
    extra: dict[str, float] = field(default_factory=dict)

    @classmethod
    def with_overrides(cls, overrides: Mapping[str, float]) -> Loop:
        values, extra = dict(DEFAULTS), {}
        bound = {target: name for name, targets in BINDINGS.items() for target in targets}
        for name, value in overrides.items():
            if name in BINDINGS:
                values[name] = float(value)
            elif name in bound:
                raise LoopError(f"{name} is set by the loop parameter {bound[name]} "
                                f"(which also sets {', '.join(BINDINGS[bound[name]])}): "
                                f"set {bound[name]}")
            elif name.partition(".")[0] in {u.name for u in UNITS} and "." in name:
                extra[name] = float(value)
            else:
                raise LoopError(f"unknown loop parameter {name!r} (known: "
                                f"{', '.join(BINDINGS)}, or UNIT.VARIABLE with UNIT one "
                                f"of {', '.join(u.name for u in UNITS)})")
        for name in INTEGERS:
            value = values.get(name, extra.get(name))
            if value is not None and value != int(value):
                raise LoopError(f"{name} = {value:g}: must be a whole number")
        return cls(values, extra)

    def unit_values(self) -> dict[str, dict[str, float]]:
        """Unit name -> {variable: value}: what each unit's parameter set holds."""
        out: dict[str, dict[str, float]] = {u.name: {} for u in UNITS}
        for name, targets in BINDINGS.items():
            for target in targets:
                unit, _, variable = target.partition(".")
                out[unit][variable] = self.values[name]
        for target, value in self.extra.items():
            unit, _, variable = target.partition(".")
            out[unit][variable] = value
        return out

    @property
    def n(self) -> float:
        return self.values["n"]


def parse_sets(items: Iterable[str], source: str = "--set") -> dict[str, float]:
    """Every 'NAME=VALUE' (a loop parameter or UNIT.VARIABLE), later ones winning;
    LoopError naming the item that is not one."""
    out: dict[str, float] = {}
    for item in items:
        name, sep, raw = (part.strip() for part in item.partition("="))
        if not sep or not name or not raw:
            raise LoopError(f"{source} {item!r}: expected NAME=VALUE, e.g. n=40")
        try:
            value = float(raw)
        except ValueError:
            raise LoopError(f"{source} {item}: {raw!r} is not a number") from None
        if not math.isfinite(value):
            raise LoopError(f"{source} {item}: {name} = {raw} is not accepted")
        out[name] = value
    Loop.with_overrides(out)  # the names, and the whole numbers
    return out


def _literal(name: str, value: float) -> tuple[str, str]:
    """The ssv element type and the value's text (integers without a decimal point:
    fmpy's SSP support parses them with int())."""
    if name in INTEGERS:
        return "Integer", str(int(value))
    return "Real", repr(float(value))


def ssd_xml(loop: Loop, stop_time: float = STOP_TIME) -> bytes:
    """SystemStructure.ssd (SSP 1.0) of `loop`."""
    def q(ns: str, tag: str) -> str:
        return f"{{{ns}}}{tag}"

    root = ET.Element(q(SSD_NS, "SystemStructureDescription"),
                      {"version": "1.0", "name": "pam-loop"})
    system = ET.SubElement(root, q(SSD_NS, "System"),
                           {"name": "loop", "description": "PWM valve, pipeline and "
                            "muscle (pam.fmu), muscle and load (muscle.fmu), position "
                            "controller (controller.fmu)"})
    elements = ET.SubElement(system, q(SSD_NS, "Elements"))
    values = loop.unit_values()
    for unit in UNITS:
        component = ET.SubElement(elements, q(SSD_NS, "Component"),
                                  {"name": unit.name, "type": FMU_TYPE,
                                   "source": f"resources/{unit.fmu}"})
        connectors = ET.SubElement(component, q(SSD_NS, "Connectors"))
        for kind, names in (("input", unit.inputs), ("output", unit.outputs)):
            for name in names:
                connector = ET.SubElement(connectors, q(SSD_NS, "Connector"),
                                          {"name": name, "kind": kind})
                ET.SubElement(connector, q(SSC_NS, "Real"))
        bindings = ET.SubElement(component, q(SSD_NS, "ParameterBindings"))
        binding = ET.SubElement(bindings, q(SSD_NS, "ParameterBinding"))
        holder = ET.SubElement(binding, q(SSD_NS, "ParameterValues"))
        parameter_set = ET.SubElement(holder, q(SSV_NS, "ParameterSet"),
                                      {"version": "1.0", "name": unit.name})
        parameters = ET.SubElement(parameter_set, q(SSV_NS, "Parameters"))
        for name, value in sorted(values[unit.name].items()):
            kind, text = _literal(f"{unit.name}.{name}", value)
            parameter = ET.SubElement(parameters, q(SSV_NS, "Parameter"), {"name": name})
            ET.SubElement(parameter, q(SSV_NS, kind), {"value": text})
    connections = ET.SubElement(system, q(SSD_NS, "Connections"))
    for start, end in CONNECTIONS:
        (a, _, a_var), (b, _, b_var) = start.partition("."), end.partition(".")
        ET.SubElement(connections, q(SSD_NS, "Connection"),
                      {"startElement": a, "startConnector": a_var,
                       "endElement": b, "endConnector": b_var})
    ET.SubElement(root, q(SSD_NS, "DefaultExperiment"),
                  {"startTime": "0.0", "stopTime": repr(float(stop_time))})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def unit_fmus() -> dict[str, Path]:
    """Each unit's FMU file (pam.engine.native: the package's copies or the $PAM_*
    overrides)."""
    return {u.name: fmu_path() if u.fmu == "pam.fmu" else loop_fmu_path(u.fmu)
            for u in UNITS}


def pack(loop: Loop, path: Path, fmus: Mapping[str, Path] | None = None,
         stop_time: float = STOP_TIME) -> Path:
    """Writes the SSP archive `path`: SystemStructure.ssd and resources/*.fmu."""
    fmus = dict(fmus or unit_fmus())
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr(SSD_NAME, ssd_xml(loop, stop_time))
        for unit in UNITS:
            archive.write(fmus[unit.name], f"resources/{unit.fmu}")
    return path


if __name__ == "__main__":
    Path(sys.argv[1]).write_bytes(ssd_xml(Loop()))
