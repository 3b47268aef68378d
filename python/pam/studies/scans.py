"""The paper's steps 1-4 over a range: scans of one parameter, maps over two.

Every scanned point is two independent runs (configuration A, Model 1, and B, Model
2), each brought to its periodic regime by pam.regime; the runs are the tasks handed
to the executor (pam.engine.workers: inline, local processes or Dask).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pam.criteria import MAX_DIVERGENCE, Comparison, bands, nearest_acceptable, regime_columns
from pam.engine import Executor, map_ordered, params
from pam.regime import Chain, Job, Settings, chains, continues, near_zero, run_chain, run_job

MODEL_1 = {"model": 1.0}
MODEL_2 = {"model": 2.0}

Pair = tuple[dict[str, float], dict[str, float]]

# The two sides of a comparison as overrides of the common parameters; the default is
# the paper's: Model 1 (A) against Model 2 (B).
Sides = tuple[Mapping[str, float], Mapping[str, float]]
PAPER_SIDES: Sides = (MODEL_1, MODEL_2)


def _key(config: Mapping[str, float]) -> str:
    return json.dumps({k: float(v) for k, v in config.items()}, sort_keys=True)


def compare_many(configs: Sequence[tuple[Mapping[str, float], Mapping[str, float]]],
                 settings: Settings, where: Executor, desc: str = "runs",
                 along: str | None = None) -> list[Comparison]:
    """(A, B) override pairs -> their comparisons, all runs in one batch; a
    configuration that occurs more than once is run once (runs are deterministic). With
    `along` (the scanned parameter) and a regime that continues, the runs go in chains
    along it, each point started from its neighbour's orbit."""
    distinct = {_key(side): dict(side) for pair in configs for side in pair}
    if along is not None and continues(settings):
        members = list(distinct.values())
        links = chains(members, along)
        solved = map_ordered(run_chain, [Chain(tuple(members[i] for i in link), settings)
                                         for link in links], where, desc)
        found = {i: r for link, rs in zip(links, solved, strict=True)
                 for i, r in zip(link, rs, strict=True)}
        done = [found[i] for i in range(len(members))]
    else:
        done = map_ordered(run_job, [Job(c, settings) for c in distinct.values()], where,
                           desc)
    result = dict(zip(distinct, done, strict=True))
    return [Comparison(result[_key(a)], result[_key(b)],
                       near_zero(params.full(b), settings.quantity)) for a, b in configs]


def model_pair(base: Mapping[str, float], sides: Sides = PAPER_SIDES) -> Pair:
    """Configuration A against configuration B on the same base parameters. Model 2's
    bladder is lumped, so bladder segments (N_0) apply to Model 1 only, unless a side
    sets N_0 itself."""
    pair = []
    for side in sides:
        config = {**base, **side}
        if config.get("model") == 2.0 and "N_0" not in side and "N_0" in params.table():
            config["N_0"] = 1.0
        pair.append(config)
    return pair[0], pair[1]


def scan_pairs(base: Mapping[str, float], name: str, values: Sequence[float],
               sides: Sides = PAPER_SIDES) -> list[Pair]:
    return [model_pair({**base, name: float(v)}, sides) for v in values]


def map_pairs(base: Mapping[str, float], x_name: str, x: Sequence[float], y_name: str,
              y: Sequence[float], sides: Sides = PAPER_SIDES) -> list[Pair]:
    """Row-major: y outer, x inner."""
    return [model_pair({**base, x_name: float(xv), y_name: float(yv)}, sides)
            for yv in y for xv in x]


def preflight_pairs(pairs: Sequence[Pair]) -> None:
    """Every distinct configuration checked by the core before anything runs."""
    for config in {_key(side): side for pair in pairs for side in pair}.values():
        params.preflight(config)


@dataclass(frozen=True)
class ScanResult:
    name: str
    values: np.ndarray
    points: list[Comparison]
    max_divergence: float = MAX_DIVERGENCE

    @property
    def undesirable(self) -> list[bool]:
        return [p.undesirable(self.max_divergence) for p in self.points]

    @property
    def acceptable(self) -> list[bool]:
        return [p.acceptable(self.max_divergence) for p in self.points]

    def bands(self) -> list[tuple[float, float]]:
        return bands(self.values, self.undesirable)

    def nearest(self, target: float) -> tuple[float | None, float | None]:
        return nearest_acceptable(self.values, self.acceptable, target)

    def columns(self) -> dict[str, np.ndarray]:
        return comparison_columns({self.name: self.values}, self.points, self.max_divergence)


def scan(base: Mapping[str, float], name: str, values: Sequence[float], settings: Settings,
         where: Executor, max_divergence: float = MAX_DIVERGENCE,
         sides: Sides = PAPER_SIDES) -> ScanResult:
    """Steps 1-4 of the paper at every value of parameter `name`."""
    points = compare_many(scan_pairs(base, name, values, sides), settings, where,
                          desc=f"scan {name}", along=name)
    return ScanResult(name, np.asarray(values, dtype=float), points, max_divergence)


@dataclass(frozen=True)
class MapResult:
    x_name: str
    x: np.ndarray
    y_name: str
    y: np.ndarray
    points: list[Comparison]  # row-major: y outer, x inner
    max_divergence: float = MAX_DIVERGENCE

    def divergence(self) -> np.ndarray:
        return np.array([p.divergence for p in self.points]).reshape(self.y.size, self.x.size)

    def flagged(self) -> np.ndarray:
        return np.array([bool(p.flags) for p in self.points]).reshape(self.y.size, self.x.size)

    def columns(self) -> dict[str, np.ndarray]:
        xx, yy = np.meshgrid(self.x, self.y)
        axes = {self.x_name: xx.ravel(), self.y_name: yy.ravel()}
        return comparison_columns(axes, self.points, self.max_divergence)


def divergence_map(base: Mapping[str, float], x_name: str, x: Sequence[float], y_name: str,
                   y: Sequence[float], settings: Settings, where: Executor,
                   max_divergence: float = MAX_DIVERGENCE,
                   sides: Sides = PAPER_SIDES) -> MapResult:
    points = compare_many(map_pairs(base, x_name, x, y_name, y, sides), settings, where,
                          desc=f"map {x_name} x {y_name}", along=x_name)
    return MapResult(x_name, np.asarray(x, float), y_name, np.asarray(y, float), points,
                     max_divergence)


def comparison_columns(axes: Mapping[str, np.ndarray], points: Sequence[Comparison],
                       max_divergence: float) -> dict[str, np.ndarray]:
    """The table written to CSV: axes, amplitudes, divergence, verdicts (1/0)."""
    def col(get: Callable[[Comparison], float]) -> np.ndarray:
        return np.array([get(p) for p in points], dtype=float)

    return {
        **axes,
        "A1_Pa": col(lambda p: p.a.amplitude),
        "A2_Pa": col(lambda p: p.b.amplitude),
        "divergence_percent": col(lambda p: p.divergence),
        "periodic1": col(lambda p: p.a.periodic),
        "periodic2": col(lambda p: p.b.periodic),
        "settled1_s": col(lambda p: p.a.time),
        "settled2_s": col(lambda p: p.b.time),
        "A2_near_zero": col(lambda p: p.b_near_zero),
        "undesirable": col(lambda p: p.undesirable(max_divergence)),
        **regime_columns(points),
    }

