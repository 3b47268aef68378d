"""The closed loop's PWM frequency scan (`pam loop-scan`): at every frequency and in
every configuration, the loop's positioning point, beside the paper's algorithm (Model
1 against Model 2, pam.studies.scans) at the duty the loop holds there.

Two regimes, as pam.regime has for the open system: `simulate` runs the whole experiment
(pam.loop.simulate, through the runner the tasks name); `periodic` solves for the loop's
periodic orbit (pam.loop.periodic), in chains of increasing frequency, and the paper's
algorithm by shooting too.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pam.criteria import MAX_DIVERGENCE, Comparison, bands
from pam.engine import Executor, map_ordered
from pam.loop.metrics import Positioning
from pam.loop.periodic import LoopChain, chains_of, solve_chain
from pam.loop.simulate import Task, check_grid, run_point, snap
from pam.loop.system import Loop, LoopError
from pam.regime import CHAIN_POINTS, Settings
from pam.studies import compare_many, comparison_columns, model_pair

REGIMES = ("simulate", "periodic")

# The two line models of every scan: the paper's one cell per line, and lines of 32
# segments (converged to a few per cent in docs/validation.md, section 4).
LINES: dict[str, dict[str, float]] = {"one-cell": {"N_L": 1.0, "N_0": 1.0},
                                      "converged": {"N_L": 32.0, "N_0": 32.0}}
# pam.fmu's two models in the loop: the bladder as a line with waves, and lumped.
MODELS: dict[str, dict[str, float]] = {"Model 1": {}, "Model 2": {"pam.model": 2.0}}
# The paper's algorithm on each: Model 1 against Model 2 on the same pipeline.
SIDES = {label: ({"model": 1.0, **line}, {"model": 2.0, "N_L": line["N_L"], "N_0": 1.0})
         for label, line in LINES.items()}

@dataclass(frozen=True)
class LoopScan:
    """At every frequency, for each line model: the loop's positioning point with
    pam.fmu's Model 1 (waves in the bladder) and with its Model 2 (a lumped bladder),
    and the paper's algorithm (Model 1 against Model 2 on their own, `pam scan`) at
    the duty the Model 1 loop holds there."""

    values: np.ndarray
    points: dict[tuple[str, str], list[Positioning]]  # (LINES, MODELS label) -> per n
    comparisons: dict[str, list[Comparison]]  # LINES label -> per frequency
    max_divergence: float = MAX_DIVERGENCE
    lines: tuple[str, ...] = tuple(LINES)
    models: tuple[str, ...] = tuple(MODELS)

    def vibration(self, line: str, model: str = "Model 1") -> np.ndarray:
        return np.array([p.vibration for p in self.points[line, model]])

    def vibration_divergence(self, line: str) -> np.ndarray:
        """(V1 - V2)/V2 in %: what the bladder's waves do to the load's vibration, as
        the paper's divergence says what they do to p2."""
        v1, v2 = self.vibration(line, "Model 1"), self.vibration(line, "Model 2")
        return 100.0 * (v1 - v2) / v2

    def divergence(self, line: str) -> np.ndarray:
        return np.array([c.divergence for c in self.comparisons[line]])

    def undesirable(self, line: str) -> list[bool]:
        return [c.undesirable(self.max_divergence) for c in self.comparisons[line]]

    def bands(self, line: str) -> list[tuple[float, float]]:
        return bands(self.values, self.undesirable(line))

    def columns(self) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {"n": self.values}
        for line in LINES:
            tag = line.replace("-", "_")
            for model in MODELS:
                rows = [p.row() for p in self.points[line, model]]
                for name in rows[0]:
                    out[f"{tag}_m{model[-1]}_{name}"] = np.array([r[name] for r in rows])
            out[f"{tag}_vibration_divergence_percent"] = self.vibration_divergence(line)
            scanned = comparison_columns({}, self.comparisons[line], self.max_divergence)
            for name, column in scanned.items():
                out[f"{tag}_{name}"] = column
        return out


def frequencies(start: float, stop: float, points: int, step: float) -> list[float]:
    """`points` frequencies from start to stop, geometric, each snapped to the nearest
    whose period is a whole number of steps (fewer where two snap to the same); the
    messages name the options of `pam loop-scan`, which takes them from here."""
    if points < 1:
        raise LoopError(f"--points {points}: must be >= 1")
    if start > stop:
        raise LoopError(f"--from {start:g} --to {stop:g}: the range is empty")
    if start == stop and points > 1:
        raise LoopError(f"--from = --to = {start:g} with {points} points")
    snapped = sorted({snap(float(n), step) for n in np.geomspace(start, stop, points)})
    for n in snapped:
        check_grid(n, step)
    return snapped


def scan_configs() -> list[tuple[str, str, dict[str, float]]]:
    """(line, model, overrides) of every loop run at one frequency."""
    return [(line, model, {**LINES[line], **MODELS[model],
                           **({"N_0": 1.0} if model == "Model 2" else {})})
            for line in LINES for model in MODELS]


def scan_tasks(overrides: Mapping[str, float], values: Sequence[float],
               stop_time: float, step: float, runner: str = "container") -> list[Task]:
    """The loop runs of a scan: configuration outer, frequency inner."""
    return [Task({**overrides, **config, "n": float(n)}, stop_time, step, runner)
            for _, _, config in scan_configs() for n in values]


def _periodic_points(tasks: Sequence[Task], where: Executor) -> list[Positioning]:
    links = chains_of(tasks, CHAIN_POINTS)
    solved = map_ordered(solve_chain,
                         [LoopChain(tuple(tasks[i] for i in link))
                          for link in links], where, desc="loop orbits")
    found = {i: p for link, ps in zip(links, solved, strict=True)
             for i, p in zip(link, ps, strict=True)}
    return [found[i] for i in range(len(tasks))]


def loop_scan(overrides: Mapping[str, float], values: Sequence[float], stop_time: float,
              step: float, where: Executor, settings: Settings | None = None,
              max_divergence: float = MAX_DIVERGENCE, regime: str = "simulate",
              runner: str = "container") -> LoopScan:
    """The loop at every frequency in every configuration, then the paper's algorithm
    (pam.studies.scans: Model 1 against Model 2) for the same pam.fmu parameters at the
    duty the Model 1 loop holds there. `regime` periodic: the loop's orbits by shooting
    (stop_time unused, `runner` too: the units run in process) and the paper's
    algorithm with Settings(regime="periodic") unless `settings` says otherwise."""
    if regime not in REGIMES:
        raise ValueError(f"regime {regime!r} is not one of {', '.join(REGIMES)}")
    tasks = scan_tasks(overrides, values, stop_time, step, runner)
    if regime == "periodic":
        done = _periodic_points(tasks, where)
        settings = settings or Settings(regime="periodic")
    else:
        done = map_ordered(run_point, tasks, where, desc="loop runs")
    count = len(values)
    points = {(line, model): done[i * count:(i + 1) * count]
              for i, (line, model, _) in enumerate(scan_configs())}
    pairs, base = [], {k: v for k, v in Loop.with_overrides(overrides).unit_values()
                       ["pam"].items() if k not in ("N_L", "N_0", "model")}
    for line in LINES:
        for n, point in zip(values, points[line, "Model 1"], strict=True):
            duty = point.duty_mean if math.isfinite(point.duty_mean) else 0.5
            pairs.append(model_pair({**base, "n": float(n), "duty": duty}, SIDES[line]))
    compared = compare_many(pairs, settings or Settings(), where, desc="Model 1 vs 2",
                            along="n")
    comparisons = {line: compared[i * count:(i + 1) * count] for i, line in enumerate(LINES)}
    return LoopScan(np.asarray(values, dtype=float), points, comparisons, max_divergence)
