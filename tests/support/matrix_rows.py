"""The rows of the bad-input matrix (test_bad_input_matrix.py): each a call, the FMI
state it is made in, the status its FMI version prescribes and the text its one logger
line must contain. Value rows come from an FMU's modelDescription.xml, FMI 2.0 or 3.0
alike (matrix_fmi.py knows each version), so that every variable added there gets its
rows without an edit here; what a description cannot say (combinations its unit refuses)
comes from the FMU's entry in fmus.py."""

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from support.matrix_fmi import Fmi2, version_of, whole_candidates

ERROR = 3


@dataclass
class Var:
    name: str
    vr: int
    kind: str  # the element of its type: Real, Integer... (2.0), Float64, UInt64... (3.0)
    causality: str
    start: float
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    dimensions: int = 0  # an array's Dimension elements (FMI 3.0)


@dataclass
class Row:
    id: str
    state: str
    act: Callable
    expect: int
    message: str | None
    prep: Callable | None = None
    stop_time: float | None = None
    instantiate: dict | None = None  # an instantiation row: its arguments
    null_instance: bool = False
    extra: dict = field(default_factory=dict)
    configure: dict = field(default_factory=dict)  # structural values, set first (FMI 3.0)


def _enum_ranges(root: ET.Element) -> dict[str, tuple[int, int]]:
    out = {}
    for t in [*root.iter("SimpleType"), *root.iter("EnumerationType")]:
        values = [int(i.get("value")) for i in t.iter("Item")]
        if values:
            out[t.get("name")] = (min(values), max(values))
    return out


def read_variables(xml_path: Path, open_minimum: set[str]) -> list[Var]:
    """The variables of an FMI 2.0 or 3.0 description, with their bounds."""
    root = ET.parse(xml_path).getroot()
    enum_range = _enum_ranges(root)
    if version_of(xml_path) == 3:
        elements = [(v, v) for v in root.find("ModelVariables")]
    else:
        elements = [(sv, next(iter(sv))) for sv in root.iter("ScalarVariable")]
    out = []
    for variable, typ in elements:
        start = typ.get("start") or 0
        v = Var(variable.get("name"), int(variable.get("valueReference")), typ.tag,
                variable.get("causality", "local"),
                float({"true": 1, "false": 0}.get(start, start)),
                dimensions=len(typ.findall("Dimension")))
        if typ.tag == "Enumeration":
            v.low, v.high = enum_range[typ.get("declaredType")]
        elif typ.tag == "Boolean":
            v.low, v.high = 0, 1
        v.low = float(typ.get("min", v.low))
        v.high = float(typ.get("max", v.high))
        v.low_open = v.name in open_minimum
        out.append(v)
    return out


SETTABLE = ("input", "parameter", "structuralParameter")
COMPUTED = ("output", "local", "independent")


def invalid(v: Var, x: float) -> bool:
    if not math.isfinite(x):
        return True
    return x < v.low or (v.low_open and x == v.low) or x > v.high


def invalid_values(v: Var, d: Fmi2) -> list[float]:
    if v.kind == d.real:
        candidates = [math.nan, math.inf, -math.inf, 0.0, -1.0, -1e300, v.low - 1.0, v.low,
                      v.high * 1.5 + 1.0]
    else:  # whole numbers go through their own setter: those its type can carry
        candidates = whole_candidates(v.low, v.high, d.ranges[v.kind])
    seen, out = set(), []
    for x in candidates:
        key = repr(float(x))
        if invalid(v, x) and key not in seen:
            seen.add(key)
            out.append(x)
    return out


def shown(x: float) -> str:
    """The value as the FMU prints it (%.17g)."""
    return format(float(x), ".17g")


def value_rows(variables: list[Var], d: Fmi2) -> list[Row]:
    rows = []
    for v in variables:
        if v.causality not in SETTABLE:
            continue
        for x in invalid_values(v, d):
            for s in d.settable_states(v):
                rows.append(Row(f"{v.name}={shown(x)} in {s}", s, d.set_call(v.kind, v.vr, x),
                                ERROR, f"{v.name} = {shown(x)} "))
        for what, s, text in d.refused_sets(v):
            rows.append(Row(f"{v.name} {what}", s, d.set_call(v.kind, v.vr, v.start), ERROR,
                            text))
    for v in variables:
        if v.causality in COMPUTED:
            rows.append(Row(f"{v.name} is calculated", d.running, d.set_call(d.real, v.vr, 1.0),
                            ERROR, f"({v.name}) is calculated"))
    return rows


def combination_rows(by_name: dict[str, Var], combos, d: Fmi2) -> list[Row]:
    """The unit's check: values valid alone, refused together when initialization ends.
    combos: (values, text of the message) pairs. Structural values go in configuration
    mode, the others in initialization mode."""
    rows = []
    for values, text in combos:
        if not all(n in by_name for n in values):
            continue
        structural = {n: x for n, x in values.items()
                      if by_name[n].causality == "structuralParameter"}

        def prep(i, values=values, structural=structural):
            for n, x in values.items():
                if n not in structural:
                    assert d.set_call(by_name[n].kind, by_name[n].vr, x)(i) == 0

        rows.append(Row("combination " + ", ".join(f"{n}={x}" for n, x in values.items()),
                        "init", lambda i: i("ExitInitializationMode"), ERROR, text, prep=prep,
                        configure=structural))
    return rows


def vr_of(v: Var | None) -> int | None:
    return None if v is None else v.vr


def reference_rows(keys: dict[str, Var | None], d: Fmi2) -> list[Row]:
    """keys: an output, an Integer and a Boolean parameter, a Real input; an FMU without
    Integer or Boolean variables has None there, and the rows about them are made with
    its Real variables instead or left out."""
    raw = d.raw
    real, whole, boolean = (vr_of(keys[k]) for k in ("Real", "Integer", "Boolean"))
    rows = []
    for fn, element in d.element.items():
        for bad in (9999, 0xFFFFFFFF):
            rows.append(Row(f"{fn} vr={bad}", d.running,
                            lambda i, fn=fn, e=element, bad=bad:
                            d.value_call(fn, raw.vrs(bad), 1, (e * 2)())(i),
                            ERROR, f"vr[0] = {bad} "))
        rows.append(Row(f"{fn} vr NULL", d.running,
                        lambda i, fn=fn, e=element: d.value_call(fn, None, 1, (e * 2)())(i),
                        ERROR, "vr is NULL"))
        rows.append(Row(f"{fn} values NULL", d.running,
                        lambda i, fn=fn: d.value_call(fn, raw.vrs(real), 1, None)(i), ERROR,
                        "value array is NULL"))
    integer, setter = ("GetInteger", "SetInteger") if d.version == 2 else ("GetInt64",
                                                                            "SetInt64")
    other_types = [(integer, real), (f"Get{d.real}", whole), ("GetBoolean", real),
                   (setter, boolean if boolean is not None else real), ("GetString", real)]
    if d.version == 3:
        other_types += [("GetInt32", real), ("GetUInt64", whole), ("SetUInt64", real)]
    for fn, vr in [(fn, vr) for fn, vr in other_types if vr is not None]:
        rows.append(Row(f"{fn} of vr {vr} (another type)", "instantiated",
                        lambda i, fn=fn, vr=vr: d.value_call(fn, raw.vrs(vr), 1,
                                                             (d.element[fn] * 1)())(i),
                        ERROR, f"vr[0] = {vr} is not a"))
    second = keys["input"].vr
    rows.append(Row(f"Set{d.real} second vr unknown", d.running,
                    d.value_call(f"Set{d.real}", raw.vrs(second, 9999), 2,
                                 d.values(d.real, 0.5, 0.5)), ERROR, "vr[1] = 9999 "))
    if d.version == 3:  # the count of values, arrays included
        array = keys["array"]
        rows += [
            Row("GetFloat64 nValues too large", "stepMode",
                lambda i: i("GetFloat64", raw.vrs(real), 1, (raw.F64 * 2)(), 2), ERROR,
                "nValues = 2, but the variables of vr hold 1 values"),
            Row(f"GetFloat64 of {array.name} with nValues 0", "stepMode",
                lambda i: i("GetFloat64", raw.vrs(array.vr), 1, (raw.F64 * 1)(), 0), ERROR,
                "nValues = 0, but the variables of vr hold 1 values"),
            Row("SetFloat64 nValues too small", "stepMode",
                lambda i: i("SetFloat64", raw.vrs(second), 1, (raw.F64 * 1)(), 0), ERROR,
                "nValues = 0, but the variables of vr hold 1 values"),
        ]
    return rows
