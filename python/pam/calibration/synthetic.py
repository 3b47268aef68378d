"""Synthetic rigs: traces made by the FMUs with chosen parameter values, sampled as a
rig samples them, with Gaussian sensor noise and a sensor offset. The repository has no
measured data; these stand in for it in the tests and the worked example, where the
truth is known.

The open-loop rig runs pam.fmu itself (fmpy, its inputs as the rig commands them), so
that the fit, which runs the core, is held against the FMU; the closed-loop rig runs the
loop's three FMUs as one container FMU.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pam.calibration.plants import RTOL

# what a rig's sensors add: 1 kPa of noise on p2 (a 0-1 MPa transducer's 0.1 %), 0.1 mm
# on the load's position, and offsets the fit must not mistake for physics
NOISE = {"p2": 1e3, "x": 1e-4}
OFFSET = {"p2": 2e3, "x": 5e-4}


@dataclass(frozen=True)
class Rig:
    """What the rig commands (each input a list of (from time, value)), over what
    duration and at what sampling rate; the truth is the parameter set it runs."""

    truth: Mapping[str, float]
    duration: float = 2.0
    rate: float = 1e3
    commands: Mapping[str, tuple[tuple[float, float], ...]] = field(default_factory=dict)
    noise: Mapping[str, float] = field(default_factory=lambda: dict(NOISE))
    offset: Mapping[str, float] = field(default_factory=lambda: dict(OFFSET))
    loop: bool = False
    rtol: float = RTOL  # the FMUs' tolerance: the fits' own, unless the truth is too costly

    @property
    def time(self) -> np.ndarray:
        count = int(round(self.duration * self.rate))
        return np.arange(count + 1) / self.rate


def commanded(rig: Rig, name: str, time: np.ndarray) -> np.ndarray | None:
    """An input's commanded value at each sample: the last step at or before it."""
    steps = rig.commands.get(name)
    if not steps:
        return None
    starts = np.array([t for t, _ in steps])
    values = np.array([v for _, v in steps])
    index = np.searchsorted(starts, time, side="right") - 1
    return values[np.maximum(index, 0)]


def clean(rig: Rig) -> dict[str, np.ndarray]:
    """The noise-free trace: time, the commanded inputs, and the channels."""
    time = rig.time
    inputs = {name: v for name in ("p_supply", "duty")
              if (v := commanded(rig, name, time)) is not None}
    if rig.loop:
        if rig.commands:
            raise ValueError("the loop's rig commands nothing: its duty is the controller's, "
                             "its supply the truth's p_supply")
        channels = _loop_channels(rig, time)
    else:
        channels = {"p2": _fmu_p2(rig, time, inputs)}
    return {"time": time, **inputs, **channels}


def measured(rig: Rig, seed: int, trace: Mapping[str, np.ndarray] | None = None
             ) -> dict[str, np.ndarray]:
    """The rig's trace as its sensors give it: noise (seeded) and offset added."""
    trace = dict(trace if trace is not None else clean(rig))
    rng = np.random.default_rng(seed)
    for channel in ("p2", "x"):
        if channel in trace:
            noise = rng.normal(0.0, rig.noise.get(channel, 0.0), trace[channel].size)
            trace[channel] = trace[channel] + rig.offset.get(channel, 0.0) + noise
    return trace


def _fmu_p2(rig: Rig, time: np.ndarray, inputs: Mapping[str, np.ndarray]) -> np.ndarray:
    """pam.fmu through fmpy, its communication points the samples: an input changes at a
    communication point and holds to the next, as the fit's core run holds it."""
    import fmpy

    from pam.engine import fmu_path, params

    # every input as a signal (fmpy warns of one it is not given), the uncommanded ones
    # at the truth's value
    values = params.full(rig.truth)
    inputs = {name: inputs.get(name, np.full(time.size, values[name]))
              for name in ("p_supply", "duty")}
    # fmpy reads a repeated time as a step: the old value up to it, the new after
    rows = [(float(time[0]), *[float(v[0]) for v in inputs.values()])]
    for k in range(1, time.size):
        new = tuple(float(v[k]) for v in inputs.values())
        if new != rows[-1][1:]:
            rows += [(float(time[k]), *rows[-1][1:]), (float(time[k]), *new)]
    rows.append((float(time[-1]), *rows[-1][1:]))
    signals = np.array(rows, dtype=[("time", float)] + [(name, float) for name in inputs])
    step = 1.0 / rig.rate
    result = fmpy.simulate_fmu(str(fmu_path()), start_values=dict(rig.truth),
                               stop_time=float(time[-1]), step_size=step, output_interval=step,
                               relative_tolerance=rig.rtol, input=signals, output=["p2"])
    return np.interp(time, result["time"], result["p2"])


def _loop_channels(rig: Rig, time: np.ndarray) -> dict[str, np.ndarray]:
    """The loop's three FMUs as one container FMU, every unit at the fits' tolerance."""
    import tempfile

    from pam.loop import STEP, Loop, build_container, pack, run_container

    stop = round(float(time[-1]) / STEP) * STEP
    with tempfile.TemporaryDirectory(prefix="pam-rig-") as folder:
        ssp = pack(Loop.with_overrides(dict(rig.truth)), Path(folder) / "loop.ssp",
                   stop_time=stop)
        container = build_container(ssp, Path(folder) / "loop.fmu", STEP)
        trace = run_container(container, stop, STEP, tolerance=rig.rtol)
    return {ch: np.interp(time, trace["time"], trace[ch]) for ch in ("p2", "x")}
