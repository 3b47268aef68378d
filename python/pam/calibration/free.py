"""The parameters a fit estimates: `NAME[=LO:HI]` from the command line, resolved
against the model (its parameters' start values and bounds) and the trace (its
channels, for the nuisance parameters).

Besides the model's parameters a fit may free, per measured channel CH, a sensor
offset `CH.offset` (in the channel's unit, start 0) and gain `CH.gain` (start 1), and
one time shift `shift` (s, start 0) between command and measurement: the fit then
compares gain * model(t - shift) + offset with the sample at t.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

NUISANCES = ("offset", "gain")
SHIFT = "shift"
# a model parameter with no bounds given may move this factor either way from its start
# (a datasheet value known to its order of magnitude), within the model's own bounds
SPAN = 100.0
SHIFT_SPAN = 0.05  # s either way, unless bounds are given
GAIN_SPAN = (0.5, 2.0)


class FreeError(ValueError):
    """A --free item that cannot be fitted; str() is one line naming it."""


@dataclass(frozen=True)
class Free:
    """One estimated parameter: `kind` is 'model', 'offset', 'gain' or 'shift';
    `channel` names the channel of an offset or gain."""

    name: str
    start: float
    lo: float
    hi: float
    kind: str = "model"
    channel: str = ""

    @property
    def scale(self) -> float:
        """Its typical size, for the solver's scaling."""
        width = self.hi - self.lo
        size = abs(self.start) if self.start else 0.0
        return size or (width if math.isfinite(width) else 1.0)


Limits = tuple[float, float, bool]  # min, max, min_open
Model = tuple[Callable[[str], float], Callable[[str], Limits]]  # start(name), limits(name)


def parse(text: str) -> tuple[str, float | None, float | None]:
    """'NAME' or 'NAME=LO:HI' -> (NAME, LO, HI)."""
    name, sep, rest = (part.strip() for part in text.partition("="))
    if not name:
        raise FreeError(f"--free {text!r}: expected NAME or NAME=LO:HI, e.g. zeta=5:100")
    if not sep:
        return name, None, None
    low, colon, high = (part.strip() for part in rest.partition(":"))
    if not colon or not low or not high:
        raise FreeError(f"--free {text}: expected NAME=LO:HI, e.g. zeta=5:100")
    try:
        lo, hi = float(low), float(high)
    except ValueError:
        raise FreeError(f"--free {text}: LO and HI must be numbers") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise FreeError(f"--free {text}: need finite LO < HI")
    return name, lo, hi


def _model_bounds(name: str, start: float, limits: Limits) -> tuple[float, float]:
    low, high, open_low = limits
    lo = start / SPAN if start > 0 else low
    hi = start * SPAN if start > 0 else high
    lo, hi = max(lo, low), min(hi, high)
    if open_low and lo <= low:
        lo = math.nextafter(low, math.inf) if low == 0 else low * (1 + 1e-12)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise FreeError(f"--free {name}: its start {start:g} gives no range to search: "
                        f"give one, --free {name}=LO:HI")
    return lo, hi


def resolve(items: Iterable[str], model: Model, channels: Iterable[str]) -> tuple[Free, ...]:
    """Every --free item as a Free, checked: a known name, once, its start inside its
    bounds and the bounds inside what the model accepts."""
    start_of, limits_of = model
    channels = tuple(channels)
    out: list[Free] = []
    for text in items:
        name, lo, hi = parse(text)
        if any(f.name == name for f in out):
            raise FreeError(f"--free {name} is given twice")
        channel, _, kind = name.rpartition(".")
        if kind in NUISANCES and channel in channels:
            start = 0.0 if kind == "offset" else 1.0
            default = (-math.inf, math.inf) if kind == "offset" else GAIN_SPAN
            free = Free(name, start, *(default if lo is None else (lo, hi)), kind, channel)
        elif kind in NUISANCES and "." in name and channel not in channels:
            raise FreeError(f"--free {name}: the data has no channel {channel!r} (it has "
                            f"{', '.join(channels)})")
        elif name == SHIFT:
            free = Free(name, 0.0, *((-SHIFT_SPAN, SHIFT_SPAN) if lo is None else (lo, hi)),
                        "shift")
        else:
            start = start_of(name)  # raises for an unknown name
            limits = limits_of(name)
            if lo is None or hi is None:
                lo, hi = _model_bounds(name, start, limits)
            low, high, open_low = limits
            if lo < low or (open_low and lo <= low) or hi > high:
                raise FreeError(f"--free {text}: outside what {name} accepts "
                                f"({'>' if open_low else '>='} {low:g}, <= {high:g})")
            free = Free(name, start, lo, hi)
        if not free.lo <= free.start <= free.hi:
            raise FreeError(f"--free {text}: the start value {free.start:g} (the default or "
                            f"--set) is outside {free.lo:g}:{free.hi:g}")
        out.append(free)
    if not out:
        raise FreeError("nothing to fit: give at least one --free NAME")
    return tuple(out)


def split(free: Iterable[Free], x: Iterable[float]) -> tuple[dict[str, float], dict[str, float]]:
    """(the model's parameters, the nuisances) of a parameter vector, by name."""
    model, nuisance = {}, {}
    for f, value in zip(free, x, strict=True):
        (model if f.kind == "model" else nuisance)[f.name] = float(value)
    return model, nuisance


def starts(free: Iterable[Free]) -> Mapping[str, float]:
    return {f.name: f.start for f in free}
