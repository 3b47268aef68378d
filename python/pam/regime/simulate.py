"""The periodic regime by simulation: one configuration run from t = 0 one PWM period at
a time, by the cffi core or the FMU, until the rule says periodic.

Sampling grid: period j of frequency n is sampled at (j + i/K)/n, i = 1..K, with
K = max(64, ceil(1/(n * 1 ms))) unless the rule fixes K: at least 64 samples per period
(a sine's peak to peak is then underestimated by at most 1 - cos(pi/64) = 0.12 %) and
at least one per millisecond, so that the bladder's wave ringing at low PWM frequencies
is resolved. Every sample is a solver stop, as a communication point of the FMU is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from pam.criteria import Periodic, Repeating, RepeatRule
from pam.engine import params, stepper
from pam.model import reference
from pam.regime.base import TRACE, RunResult, Settings, near_zero

MIN_SAMPLES = 64
MAX_SPACING = 1e-3  # s


def samples_per_period(n: float, rule: RepeatRule | None = None) -> int:
    if rule is not None and rule.samples:
        return rule.samples
    return max(MIN_SAMPLES, math.ceil(1.0 / (n * MAX_SPACING) - 1e-9))


class PeriodicRun:
    """One configuration advanced one PWM period per `step()` on the sampling grid."""

    def __init__(self, overrides: Mapping[str, float] | None, settings: Settings,
                 keep_trace: bool = False) -> None:
        values = params.full(overrides)
        self.n = values["n"]
        self.rule = settings.rule
        self.quantity = settings.quantity
        self.k = samples_per_period(self.n, self.rule)
        self._phase = np.arange(1, self.k + 1) / self.k
        # until the front has reached the bladder's closed end p2 is flat: no verdict yet
        self.repeating = Repeating(self.rule, near_zero(values, self.quantity),
                                   reference.front_at_bladder_end(values))
        self._max_periods = int(math.floor(self.rule.cap * self.n + 1e-9))
        self._names = tuple(dict.fromkeys((self.quantity, *(TRACE if keep_trace else ()))))
        self._keep = keep_trace
        self._stepper = stepper(settings.engine, values, settings.rtol)
        start = self._stepper.advance(np.zeros(1), self._names)
        self._last = float(start[self.quantity][0])
        self._chunks = [{"time": np.zeros(1), **start}] if keep_trace else []
        self.periods = 0
        self.result: Periodic | None = None

    @property
    def time(self) -> float:
        return self.periods / self.n

    @property
    def settled(self) -> bool:
        return self.result is not None

    def step(self) -> None:
        """One more whole period; the verdict is taken at the first periodic one. (One
        period per call: batching several saves Python overhead but costs more in the
        periods simulated past the verdict; measured, a scan got 25 % slower.)"""
        t = (self.periods + self._phase) / self.n
        out = self._stepper.advance(t, self._names)
        y = np.concatenate([[self._last], out[self.quantity]])
        self.periods += 1
        if self._keep:
            self._chunks.append({"time": t, **out})
        if self.result is None:
            self.result = self.repeating.add(y, float(t[-1]))
            if self.result is None and self.periods >= self._max_periods:
                self.result = self.repeating.give_up(float(t[-1]))
        self._last = float(y[-1])

    def finish(self) -> RunResult:
        """The verdict and (if kept) the trace; frees the solver."""
        self._stepper.close()
        if self.result is None:  # a cap shorter than one period
            self.result = self.repeating.give_up(self.time)
        trace = None
        if self._keep:
            trace = {key: np.concatenate([c[key] for c in self._chunks])
                     for key in ("time", *TRACE)}
        return RunResult(self.result, trace)


class Simulate:
    """The regime reached by simulating the transient until a period repeats."""

    def describe(self, rule: RepeatRule) -> str:
        grid = (f"{rule.samples} points a period" if rule.samples else
                f"{MIN_SAMPLES} points a period (at least one every {1e3 * MAX_SPACING:g} ms)")
        return (f"each run is simulated from t = 0 one PWM period at a time, sampled at "
                f"{grid}, every sample a solver stop, and is {rule.describe()}; no period "
                "counts before the pressure front can have reached the bladder end, "
                "(L+L0)/c")

    def find(self, overrides: Mapping[str, float], settings: Settings) -> Periodic:
        run = PeriodicRun(overrides, settings)
        try:
            while not run.settled:
                run.step()
        finally:
            result = run.finish()
        return result.periodic

    def traced_pair(self, a: Mapping[str, float], b: Mapping[str, float],
                    settings: Settings, horizon: float) -> tuple[RunResult, RunResult]:
        """Each run until its own verdict, then both on until the later of their
        verdicts and `horizon`, so that the curves can be drawn together."""
        runs = [PeriodicRun(side, settings, keep_trace=True) for side in (a, b)]
        try:
            while not all(r.settled for r in runs):
                min(runs, key=lambda r: (r.settled, r.time)).step()
            end = max(horizon, *(r.time for r in runs))
            for run in runs:
                while run.time < end - 1e-12:
                    run.step()
        finally:
            results = [run.finish() for run in runs]
        return results[0], results[1]
