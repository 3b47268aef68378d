"""Parameters by their FMU names: parsing `NAME=VALUE` and checking it against the core.

The core's variable table (fmu/pam/pam_variables.c, read through `core.variables()`) is the one
source of names, defaults and bounds; this module only turns command-line text into
checked numbers and says, in one line, what is wrong when it cannot.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from functools import cache

import numpy as np

from pam.engine import core

_TRUE = {"true": 1.0, "false": 0.0}


class ParameterError(ValueError):
    """A parameter name or value that is not accepted; str() is one line for the user."""


@cache
def table() -> dict[str, dict[str, object]]:
    """The core's settable variables by name."""
    return {str(row["name"]): row for row in core.variables()}


def defaults() -> dict[str, float]:
    return {name: float(row["start"]) for name, row in table().items()}


def _bounds_text(row: Mapping[str, object]) -> str:
    lo, hi, unit = float(row["min"]), float(row["max"]), str(row["unit"])
    unit = f" {unit}" if unit and unit != "1" else ""
    if row["kind"] != "Real":
        return f"a whole number from {lo:g} to {hi:g}"
    low = f"{'>' if row['min_open'] else '>='} {lo:g}{unit}"
    return low if math.isinf(hi) else f"{low} and <= {hi:g}{unit}"


def check(name: str, value: float, source: str = "") -> float:
    """`value` if `name` accepts it; else ParameterError naming both (and `source`)."""
    where = f"{source}: " if source else ""
    row = table().get(name)
    if row is None:
        known = ", ".join(table())
        raise ParameterError(f"{where}unknown parameter {name!r} (known: {known})")
    lo, hi = float(row["min"]), float(row["max"])
    whole = row["kind"] != "Real"
    ok = math.isfinite(value) and (value > lo if row["min_open"] else value >= lo)
    ok = ok and value <= hi and (not whole or value == math.floor(value))
    if not ok:
        raise ParameterError(f"{where}{name} = {value:g} is not accepted: it must be "
                             f"{_bounds_text(row)}")
    return float(value)


def number(text: str, what: str) -> float:
    """`text` as a float, or ParameterError saying `what` it was meant to be."""
    try:
        return float(text)
    except ValueError:
        raise ParameterError(f"{what}: {text!r} is not a number") from None


def parse_assignment(text: str, source: str = "--set") -> tuple[str, float]:
    """'NAME=VALUE' -> (NAME, checked value). Booleans also take true/false."""
    name, sep, raw = text.partition("=")
    name, raw = name.strip(), raw.strip()
    if not sep or not name or not raw:
        raise ParameterError(f"{source} {text!r}: expected NAME=VALUE, e.g. L0=1.0")
    check_name(name, f"{source} {text}")
    row = table()[name]
    if row["kind"] == "Boolean" and raw.lower() in _TRUE:
        value = _TRUE[raw.lower()]
    else:
        value = number(raw, f"{source} {text}")
    return name, check(name, value, f"{source} {text}")


def check_name(name: str, source: str) -> str:
    if name not in table():
        raise ParameterError(f"{source}: unknown parameter {name!r} "
                             f"(known: {', '.join(table())})")
    return name


def parse_sets(items: Iterable[str] | None, source: str = "--set") -> dict[str, float]:
    """Every `NAME=VALUE` of a repeated option, later ones winning."""
    return dict(parse_assignment(item, source) for item in items or ())


def parse_list(text: str, source: str) -> dict[str, float]:
    """'model=1,L=0.5': one configuration written as a comma-separated list."""
    return parse_sets([part for part in text.split(",") if part.strip()], source)


def full(overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    """The defaults with `overrides` applied, every value checked."""
    values = defaults()
    for name, value in (overrides or {}).items():
        values[check_name(name, "parameter")] = check(name, float(value))
    return values


def scan_values(name: str, start: float, stop: float, points: int, log: bool,
                source: str) -> list[float]:
    """`points` values of `name` from start to stop (both included), linear or
    geometric, each checked; ParameterError for an empty or unusable range."""
    if points < 1:
        raise ParameterError(f"{source}: the number of points is {points}; it must be >= 1")
    if start > stop:
        raise ParameterError(f"{source}: the range {start:g} to {stop:g} is empty "
                             "(from > to)")
    if start == stop and points > 1:
        raise ParameterError(f"{source}: from = to = {start:g} with {points} points; "
                             "give distinct ends, or 1 point")
    if log and start <= 0:
        raise ParameterError(f"{source}: a log range needs from > 0, not {start:g}")
    if name == "model":
        raise ParameterError(f"{source}: model is what is compared; scan another parameter")
    check_name(name, source)
    spaced = np.geomspace if log else np.linspace
    values = [float(v) for v in spaced(start, stop, points)]
    for value in values:
        check(name, value, source)
    return values


def parse_axis(text: str, option: str) -> tuple[str, list[float]]:
    """'NAME:FROM:TO:POINTS[:log]' -> (NAME, its checked values)."""
    parts = text.split(":")
    if len(parts) not in (4, 5) or (len(parts) == 5 and parts[4] != "log"):
        raise ParameterError(f"{option} {text!r}: expected NAME:FROM:TO:POINTS[:log]")
    source = f"{option} {text}"
    start, stop = number(parts[1], f"{source} (FROM)"), number(parts[2], f"{source} (TO)")
    try:
        points = int(parts[3])
    except ValueError:
        raise ParameterError(f"{source}: POINTS {parts[3]!r} is not a whole number") from None
    return parts[0], scan_values(parts[0], start, stop, points, len(parts) == 5, source)


def preflight(overrides: Mapping[str, float]) -> None:
    """ParameterError unless the core accepts the configuration as a whole (it checks
    combinations, e.g. N_0 > 1 with Model 2, as the FMU's initialisation does), so that
    a bad one is caught before any output is written; a run costs well under 1 ms to
    create."""
    try:
        core.Run(full(overrides)).close()
    except core.CoreError as error:
        raise ParameterError(str(error)) from None
