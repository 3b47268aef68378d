"""A minimal FMI 3.0 master over raw_fmi3.py for pam3.fmu's tests: variables by name with
their FMI 3.0 types from the model description, structural parameters through
configuration mode, steps with their output arguments, raw statuses instead of
exceptions, every logged message kept."""

import ctypes as C
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

from support.fmus import FMUS, unzipped
from support.raw_fmi3 import ELEMENTS, OK, Instance, Library, array, vrs

SETTERS = {"Float64": "SetFloat64", "Int32": "SetInt32", "Enumeration": "SetInt64",
           "UInt64": "SetUInt64", "Boolean": "SetBoolean"}
ELEMENT_OF = {"Enumeration": ELEMENTS["Int64"], **ELEMENTS}


def variables(xml: Path) -> dict[str, ET.Element]:
    return {v.get("name"): v for v in ET.parse(xml).getroot().find("ModelVariables")}


def library() -> Library:
    root = unzipped("pam3")
    token = ET.parse(root / "modelDescription.xml").getroot().get("instantiationToken")
    return Library(FMUS["pam3"].binary(root), token)


class Host:
    """One pam3.fmu instance."""

    def __init__(self, lib: Library | None = None, **instantiate) -> None:
        self.vars = variables(FMUS["pam3"].xml)
        self.vr = {name: int(v.get("valueReference")) for name, v in self.vars.items()}
        self.instance = Instance(lib or library(), **instantiate)
        self.time = 0.0

    def __call__(self, fn: str, *args) -> int:
        return self.instance(fn, *args)

    @property
    def messages(self) -> list[tuple[int, str, str]]:
        return self.instance.messages

    def errors(self) -> list[str]:
        return self.instance.errors()

    def structural(self) -> set[str]:
        return {n for n, v in self.vars.items() if v.get("causality") == "structuralParameter"}

    def set(self, **values: float) -> int:
        for name, value in values.items():
            kind = self.vars[name].tag
            x = bool(value) if kind == "Boolean" else float(value) if kind == "Float64" \
                else int(value)
            status = self(SETTERS[kind], vrs(self.vr[name]), 1, array(ELEMENT_OF[kind], x), 1)
            if status != OK:
                return status
        return OK

    def configure(self, **values: float) -> int:
        """The structural parameters, in configuration mode."""
        for call in (("EnterConfigurationMode",), None, ("ExitConfigurationMode",)):
            status = self.set(**values) if call is None else self(*call)
            if status != OK:
                return status
        return OK

    def start(self, tolerance: float | None = None, stop_time: float | None = None,
              **values: float) -> None:
        """Configures, sets, initializes: the instance ends in step mode at t = 0."""
        mine = {n: v for n, v in values.items() if n in self.structural()}
        if mine:
            assert self.configure(**mine) == OK, self.errors()
        rest = {n: v for n, v in values.items() if n not in mine}
        assert self.set(**rest) == OK, self.errors()
        assert self("EnterInitializationMode", tolerance is not None, tolerance or 0.0, 0.0,
                    stop_time is not None, stop_time or 0.0) == OK, self.errors()
        assert self("ExitInitializationMode") == OK, self.errors()
        self.time = 0.0

    def step(self, h: float, t: float | None = None) -> int:
        """One fmi3DoStep from the host's time; the time becomes lastSuccessfulTime."""
        status = self.instance.step(self.time if t is None else t, h)
        if status == OK:
            self.time = self.instance.last_step.last.value
        return status

    @property
    def early(self) -> bool:
        return bool(self.instance.last_step.early.value)

    def length(self, name: str) -> int:
        dims = self.vars[name].findall("Dimension")
        if not dims:
            return 1
        size_vr = int(dims[0].get("valueReference"))
        size_name = next(n for n, vr in self.vr.items() if vr == size_vr)
        out = (ELEMENTS["UInt64"] * 1)()
        assert self("GetUInt64", vrs(size_vr), 1, out, 1) == OK, (size_name, self.errors())
        return int(out[0])

    def get(self, names: Sequence[str]) -> list[float]:
        """Float64 values of scalars and arrays, flattened in the order of names."""
        n = sum(self.length(name) for name in names)
        out = (C.c_double * max(n, 1))()
        status = self("GetFloat64", vrs(*(self.vr[x] for x in names)), len(names), out, n)
        assert status == OK, self.errors()
        return list(out)[:n]

    def close(self) -> None:
        self.instance.close()
