"""A rig's measured trace (DATA.csv), read and checked before anything runs.

The file has a header line and one row per sample: `time` (s), any of the inputs as
the rig commanded them (`p_supply` in Pa, `duty` 0..1; each held from its sample to
the next, as a co-simulation master holds an input over a step) and the measured
channels (`p2` in Pa; in a loop fit also `x`, the load's position in m). Every error
names the row (counted from 1 after the header, with its line in the file) or the
column, in one line.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

INPUTS = ("p_supply", "duty")
CHANNELS = ("p2", "x")
COLUMNS = ("time", *INPUTS, *CHANNELS)
UNITS = {"time": "s", "p_supply": "Pa", "duty": "1", "p2": "Pa", "x": "m"}
# the sampling rates the fit is made for: a median rate outside them is refused
MIN_RATE, MAX_RATE = 100.0, 20e3  # Hz


class TraceError(ValueError):
    """Bad data: str() is one line naming the file and the row or column."""


@dataclass(frozen=True)
class Trace:
    """Samples at `time` (s, the first at 0: the rig's start is the model's), the
    commanded inputs and the measured channels, each an array of the same length."""

    time: np.ndarray
    inputs: dict[str, np.ndarray]
    channels: dict[str, np.ndarray]
    source: str = ""
    start: float = 0.0  # the file's first time, subtracted from `time`

    @property
    def rate(self) -> float:
        """The median sampling rate, Hz."""
        return float(1.0 / np.median(np.diff(self.time)))

    def mask(self, window: tuple[float, float] | None) -> np.ndarray:
        """The samples inside `window` (the file's own times, inclusive)."""
        if window is None:
            return np.ones(self.time.size, dtype=bool)
        t = self.time + self.start
        return (t >= window[0]) & (t <= window[1])


def _number(cell: str, where: str) -> float:
    try:
        value = float(cell)
    except ValueError:
        raise TraceError(f"{where}: {cell.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise TraceError(f"{where}: {cell.strip()} is not a finite number")
    return value


def _header(row: Sequence[str], source: str, loop: bool | None) -> list[str]:
    names = [cell.strip() for cell in row]
    for i, name in enumerate(names):
        if name not in COLUMNS:
            raise TraceError(f"{source}: unknown column {name!r} (column {i + 1}; known: "
                             f"{', '.join(COLUMNS)})")
        if names.index(name) != i:
            raise TraceError(f"{source}: column {name!r} appears twice")
    if "time" not in names:
        raise TraceError(f"{source}: no 'time' column")
    if not any(name in names for name in CHANNELS):
        raise TraceError(f"{source}: no measured channel (one of {', '.join(CHANNELS)})")
    if "x" in names and loop is False:
        raise TraceError(f"{source}: column 'x' (the load's position) is measured in the "
                         "closed loop only")
    if "duty" in names and (loop or "x" in names):
        raise TraceError(f"{source}: column 'duty' is the controller's output in the closed "
                         "loop, not a commanded input: remove it")
    return names


def read_trace(path: Path, loop: bool | None = None) -> Trace:
    """DATA.csv as a Trace; TraceError naming what is wrong. `loop`: the trace is of the
    closed loop (True), of pam.fmu open loop (False), or of whichever its columns say
    (None: the loop if it has 'x')."""
    source = str(path)
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as error:
        raise TraceError(f"{source}: cannot be read ({error.strerror})") from None
    except (UnicodeDecodeError, csv.Error) as error:
        raise TraceError(f"{source}: not a CSV text file ({error})") from None
    rows = [(line, row) for line, row in enumerate(rows, start=1) if any(c.strip() for c in row)]
    if not rows:
        raise TraceError(f"{source}: empty file")
    names = _header(rows[0][1], source, loop)
    data = np.empty((len(rows) - 1, len(names)))
    for k, (line, row) in enumerate(rows[1:]):
        if len(row) != len(names):
            raise TraceError(f"{source}: row {k + 1} (line {line}) has {len(row)} values; "
                             f"the header names {len(names)}")
        for j, cell in enumerate(row):
            data[k, j] = _number(cell, f"{source}: row {k + 1} (line {line}), column "
                                       f"{names[j]!r}")
    columns = {name: data[:, j] for j, name in enumerate(names)}
    return make_trace(columns, source, [line for line, _ in rows[1:]])


def make_trace(columns: Mapping[str, np.ndarray], source: str = "data",
               lines: Sequence[int] | None = None) -> Trace:
    """A Trace from columns already in memory (the same checks as a file's)."""
    time = np.asarray(columns["time"], dtype=float)

    def row(k: int) -> str:
        return f"row {k + 1}" + (f" (line {lines[k]})" if lines is not None else "")

    if time.size < 2:
        raise TraceError(f"{source}: {time.size} sample(s); a trace needs at least two")
    steps = np.diff(time)
    bad = np.flatnonzero(~(steps > 0))
    if bad.size:
        k = int(bad[0]) + 1
        raise TraceError(f"{source}: {row(k)}, column 'time': {time[k]:.17g} s does not come "
                         f"after the row before ({time[k - 1]:.17g} s)")
    rate = float(1.0 / np.median(steps))
    if not MIN_RATE <= rate <= MAX_RATE:
        raise TraceError(f"{source}: column 'time': sampled at {rate:.4g} Hz (median); the "
                         f"fit takes {MIN_RATE:g} Hz to {MAX_RATE:g} Hz")
    inputs = {n: np.asarray(columns[n], dtype=float) for n in INPUTS if n in columns}
    for name, limits in (("p_supply", (0.0, math.inf)), ("duty", (0.0, 1.0))):
        values = inputs.get(name)
        if values is None:
            continue
        outside = np.flatnonzero(~((values > limits[0] if name == "p_supply" else
                                    values >= limits[0]) & (values <= limits[1])))
        if outside.size:
            k = int(outside[0])
            need = "> 0" if name == "p_supply" else "in [0, 1]"
            raise TraceError(f"{source}: {row(k)}, column {name!r}: {values[k]:g} is not "
                             f"accepted: it must be {need}")
    channels = {n: np.asarray(columns[n], dtype=float) for n in CHANNELS if n in columns}
    return Trace(time - time[0], inputs, channels, source, float(time[0]))


def check_length(trace: Trace, period: float, window: tuple[float, float] | None) -> None:
    """A trace (or its window) shorter than one PWM period cannot tell the response."""
    t = trace.time[trace.mask(window)]
    span = float(t[-1] - t[0]) if t.size else 0.0
    if span < period:
        where = f" in the window {window[0]:g}:{window[1]:g} s" if window else ""
        raise TraceError(f"{trace.source}: {span:.4g} s of samples{where} is shorter than "
                         f"one PWM period ({period:.4g} s at n = {1.0 / period:g} Hz)")
