"""A fit of free parameters to a measured trace: the weighted residuals of every
channel, their Jacobian by central differences of core runs in parallel (the nuisance
columns analytic), the estimate (pam.calibration.estimate) and its uncertainty.

Weights: a channel's residuals are divided by its noise, so that channels in Pa and in
m add up and the covariance means what it says. Given with --weight, the weight is used
as it is; otherwise a first pass divides by a nominal scale (1 kPa, 1 mm) and a second,
from there, by each channel's residual RMS, the noise the first pass saw.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pam.calibration import estimate
from pam.calibration.free import Free, split
from pam.calibration.trace import Trace

NOMINAL = {"p2": 1e3, "x": 1e-3}  # Pa, m: the first pass's scale of each channel
DIFF_STEP = 1e-3  # relative step of the central differences (measured: see the bench)


@dataclass(frozen=True)
class Settings:
    window: tuple[float, float] | None = None
    weights: Mapping[str, float] | None = None
    diff_step: float = DIFF_STEP
    workers: int = os.cpu_count() or 1
    max_nfev: int | None = None


@dataclass(frozen=True)
class Fit:
    free: tuple[Free, ...]
    solution: estimate.Solution
    uncertainty: estimate.Uncertainty
    weights: dict[str, float]
    residual_rms: dict[str, float]
    samples: np.ndarray  # model times of the fitted samples
    predicted: dict[str, np.ndarray]  # gain * model(t - shift) + offset at those samples
    measured: dict[str, np.ndarray]

    @property
    def estimates(self) -> dict[str, float]:
        return {f.name: float(v) for f, v in zip(self.free, self.solution.x, strict=True)}


class Objective:
    """residual(x) and jacobian(x) of one fit; x in the order of `free`."""

    def __init__(self, plant: object, trace: Trace, free: Sequence[Free],
                 weights: Mapping[str, float], settings: Settings) -> None:
        self.plant, self.free, self.settings = plant, tuple(free), settings
        mask = trace.mask(settings.window)
        self.samples = trace.time[mask]
        self.channels = tuple(ch for ch in plant.channels if ch in trace.channels)
        self.measured = {ch: trace.channels[ch][mask] for ch in self.channels}
        self.weights = {ch: float(weights[ch]) for ch in self.channels}
        self._last: tuple[bytes, dict[str, np.ndarray]] | None = None

    def raw(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """The model's channels at the samples, shifted, before offset and gain."""
        key = np.asarray(x, dtype=float).tobytes()
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        model, nuisance = split(self.free, x)
        times = np.maximum(self.samples - nuisance.get("shift", 0.0), 0.0)
        out = self.plant.simulate(model, times)
        self._last = (key, out)
        return out

    def predict(self, x: np.ndarray) -> dict[str, np.ndarray]:
        raw = self.raw(x)
        _, nuisance = split(self.free, x)
        return {ch: nuisance.get(f"{ch}.gain", 1.0) * raw[ch]
                + nuisance.get(f"{ch}.offset", 0.0) for ch in self.channels}

    def residual(self, x: np.ndarray) -> np.ndarray:
        predicted = self.predict(x)
        return np.concatenate([self.weights[ch] * (predicted[ch] - self.measured[ch])
                               for ch in self.channels])

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        raw = self.raw(x)
        _, nuisance = split(self.free, x)
        sizes = [self.measured[ch].size for ch in self.channels]
        cols = np.zeros((sum(sizes), len(self.free)))
        simulated = [j for j, f in enumerate(self.free) if f.kind in ("model", "shift")]
        for j, column in zip(simulated, self._differences(x, simulated), strict=True):
            cols[:, j] = column
        row = 0
        for ch, size in zip(self.channels, sizes, strict=True):
            w = self.weights[ch]
            for j, f in enumerate(self.free):
                if f.channel == ch and f.kind == "offset":
                    cols[row:row + size, j] = w
                elif f.channel == ch and f.kind == "gain":
                    cols[row:row + size, j] = w * raw[ch]
            row += size
        del nuisance
        return cols

    def _differences(self, x: np.ndarray, which: Sequence[int]) -> list[np.ndarray]:
        """Central differences of the weighted prediction in each parameter of `which`
        (one-sided against a bound), their core runs in parallel threads: the core
        releases the GIL and keeps no global state."""
        probes: list[tuple[int, np.ndarray, np.ndarray, float]] = []
        for j in which:
            f = self.free[j]
            h = self.settings.diff_step * max(abs(x[j]), f.scale * 1e-3)
            up, down = min(x[j] + h, f.hi), max(x[j] - h, f.lo)
            xp, xm = x.copy(), x.copy()
            xp[j], xm[j] = up, down
            probes.append((j, xp, xm, up - down))
        points = [p for _, xp, xm, _ in probes for p in (xp, xm)]
        workers = max(1, min(self.settings.workers, len(points)))
        with cf.ThreadPoolExecutor(max_workers=workers) as pool:
            evaluated = list(pool.map(self._weighted, points))
        return [(evaluated[2 * k] - evaluated[2 * k + 1]) / width
                for k, (_, _, _, width) in enumerate(probes)]

    def _weighted(self, x: np.ndarray) -> np.ndarray:
        model, nuisance = split(self.free, x)
        times = np.maximum(self.samples - nuisance.get("shift", 0.0), 0.0)
        raw = self.plant.simulate(model, times)
        return np.concatenate([self.weights[ch] * (nuisance.get(f"{ch}.gain", 1.0) * raw[ch]
                                                   + nuisance.get(f"{ch}.offset", 0.0))
                               for ch in self.channels])


def _solve(objective: Objective, x0: np.ndarray) -> estimate.Solution:
    free = objective.free
    return estimate.solve(objective.residual, objective.jacobian, [f.name for f in free], x0,
                          np.array([f.lo for f in free]), np.array([f.hi for f in free]),
                          objective.settings.max_nfev)


def fit(plant: object, trace: Trace, free: Sequence[Free], settings: Settings) -> Fit:
    """The estimate of `free` from `trace`, with its uncertainty."""
    channels = [ch for ch in plant.channels if ch in trace.channels]
    x0 = np.array([f.start for f in free])
    if settings.weights is not None:
        weights = {ch: float(settings.weights.get(ch, 1.0 / NOMINAL[ch])) for ch in channels}
        objective = Objective(plant, trace, free, weights, settings)
        solution = _solve(objective, x0)
    else:
        objective = Objective(plant, trace, free, {ch: 1.0 / NOMINAL[ch] for ch in channels},
                              settings)
        solution = _solve(objective, x0)
        rms = _rms(objective, solution.x)
        weights = {ch: 1.0 / rms[ch] if rms[ch] > 0 else 1.0 / NOMINAL[ch] for ch in channels}
        if len(channels) > 1:  # one channel: a common scale changes no estimate
            nfev = solution.nfev
            objective = Objective(plant, trace, free, weights, settings)
            solution = _solve(objective, solution.x)
            solution = estimate.Solution(**{**solution.__dict__, "nfev": solution.nfev + nfev})
    return Fit(tuple(free), solution, estimate.uncertainty(solution), objective.weights,
               _rms(objective, solution.x), objective.samples, objective.predict(solution.x),
               objective.measured)


def _rms(objective: Objective, x: np.ndarray) -> dict[str, float]:
    predicted = objective.predict(x)
    return {ch: float(np.sqrt(np.mean((predicted[ch] - objective.measured[ch]) ** 2)))
            for ch in objective.channels}
