"""What a fit simulates: pam.fmu's core driven open loop by the trace's commanded
inputs, or the closed loop's three units in one process, both through the C core and
the FMUs' own solver. Each answers its channels at given model times for given
parameter values.

An input is held from its sample to the next, as a co-simulation master holds it over
a step, and set only where its value changes (a set may restart CVODE): on the same
grid the open-loop plant gives pam.fmu's numbers driven by fmpy to the bit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from pam.calibration.free import Limits
from pam.engine import core, params
from pam.loop import BINDINGS, STEP, Loop, LoopCore, unit_variable

# CVODE's relative tolerance of a fit's runs: the Jacobian's central differences divide
# the integrator's noise by the step, and at 1e-8 that noise is 1e-3 of a column (an
# exactly confounded pair of columns, d and zeta, left 6e-4 apart, near the independence
# test's 1e-3); at 1e-10, 1e-5. Each run costs more, but the cleaner Jacobian needs fewer
# evaluations: the same wall time for a fit (python -m bench, its calibration section)
RTOL = 1e-10
Changes = tuple[tuple[float, dict[str, float]], ...]  # (model time, the inputs set then)


def changes(time: np.ndarray, inputs: Mapping[str, np.ndarray]) -> Changes:
    """The times at which an input takes a new value, with the values (the first at 0)."""
    out: list[tuple[float, dict[str, float]]] = []
    last: dict[str, float] = {}
    for k in range(time.size):
        new = {name: float(values[k]) for name, values in inputs.items()
               if last.get(name) != float(values[k])}
        if new:
            out.append((float(time[k]), new))
            last.update(new)
    return tuple(out) or ((0.0, {}),)


@dataclass(frozen=True)
class OpenLoop:
    """pam.fmu's model over `base` (FMU names), driven by the inputs' changes."""

    base: Mapping[str, float]
    inputs: Changes
    rtol: float = RTOL
    channels: tuple[str, ...] = ("p2",)

    def start(self, name: str) -> float:
        params.check_name(name, "--free")
        if params.table()[name]["causality"] == "input":
            raise params.ParameterError(f"--free {name}: {name} is an input of pam.fmu; the "
                                        f"data's column {name!r} gives it")
        return params.full(self.base)[name]

    def limits(self, name: str) -> Limits:
        row = params.table()[name]
        return float(row["min"]), float(row["max"]), bool(row["min_open"])

    def simulate(self, values: Mapping[str, float], times: np.ndarray
                 ) -> dict[str, np.ndarray]:
        """p2 at `times` (model time, increasing, >= 0)."""
        out = np.empty(times.size)
        first = self.inputs[0][1]
        with core.Run({**self.base, **values, **first}, rtol=self.rtol) as run:
            begin = 0
            for until, setting in self.inputs[1:]:
                end = int(np.searchsorted(times, until, side="left"))
                if end > begin:
                    out[begin:end] = run.advance(times[begin:end])["p2"]
                    begin = end
                if run.time < until:
                    run.advance(np.array([until]))
                for name, value in setting.items():
                    run.set_input(name, value)
            if begin < times.size:
                out[begin:] = run.advance(times[begin:])["p2"]
        return {"p2": out}


@dataclass(frozen=True)
class ClosedLoop:
    """The closed loop (pam.loop's parameters over `base`), its supply pressure
    commanded by the trace; the trace's duty is the controller's, not an input."""

    base: Mapping[str, float]
    inputs: Changes
    rtol: float = RTOL
    step: float = STEP
    channels: tuple[str, ...] = ("p2", "x")

    def _loop(self, values: Mapping[str, float]) -> Loop:
        return Loop.with_overrides({**self.base, **values})

    def start(self, name: str) -> float:
        loop = self._loop({})
        if name in loop.values:
            return loop.values[name]
        if name in loop.extra:
            return loop.extra[name]
        self._loop({name: self._row(name)["start"]})  # the name, as the loop takes it
        return float(self._row(name)["start"])

    def _row(self, name: str) -> dict[str, object]:
        unit, _, variable = (BINDINGS[name][0] if name in BINDINGS else name).partition(".")
        row = unit_variable(unit, variable)
        if name == "p_supply" or row["causality"] == "input":
            raise params.ParameterError(f"--free {name}: an input of the loop, not a "
                                        "parameter")
        return row

    def limits(self, name: str) -> Limits:
        row = self._row(name)
        return float(row["min"]), float(row["max"]), bool(row["min_open"])

    def simulate(self, values: Mapping[str, float], times: np.ndarray
                 ) -> dict[str, np.ndarray]:
        """p2 and x at `times`, interpolated linearly between the loop's communication
        points (its step), where a co-simulation defines them."""
        supply = self.inputs[0][1].get("p_supply")
        loop = self._loop({**values, **({} if supply is None else {"p_supply": supply})})
        total = int(math.ceil(float(times[-1]) / self.step - 1e-9)) + 1 if times.size else 1
        with LoopCore(loop.unit_values(), self.step, self.rtol) as lc:
            pieces, done = [lc.read()], 0
            for at, setting in self.inputs[1:]:
                mark = min(int(math.ceil(at / self.step - 1e-9)), total)
                if mark > done:
                    pieces.append(lc.advance(mark - done))
                    done = mark
                for name, value in setting.items():
                    lc.set_input("pam", name, value)
            if total > done:
                pieces.append(lc.advance(total - done))
        trace = np.concatenate(pieces)
        return {ch: np.interp(times, trace["time"], trace[ch]) for ch in self.channels}
