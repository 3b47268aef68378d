"""A fit's uncertainty carried through a scan: parameter sets drawn from the fit, each
scanned as the nominal one is, and per scanned value the probability of being
undesirable and the 5-95 % range of each amplitude.

The draws: the identifiable model parameters from the multivariate normal of the fit's
estimates and covariance (the linearised posterior of least squares with a flat prior),
truncated to the fit's bounds by redrawing; a parameter the data could not determine
from the uniform distribution over its --free bounds, since the data say nothing of it.
The nuisances (offsets, gains, the time shift) belong to the sensors, not to the rig,
and are left out.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pam.criteria import Comparison
from pam.engine import Executor
from pam.loop import BINDINGS, LINES, LoopScan
from pam.regime import Settings
from pam.studies import Sides, compare_many, scan_pairs

FORMAT = 1
SEED = 0
MAX_REDRAWS = 100  # rounds of redrawing the draws outside the bounds, before giving up
PERCENTILES = (5.0, 95.0)


class RecordError(ValueError):
    """A fit.json that cannot be used; str() is one line naming the file and the key."""


@dataclass(frozen=True)
class FitRecord:
    source: str
    loop: bool
    fixed: dict[str, float]  # the fit's --set values
    estimates: dict[str, float]  # the model parameters only
    covariance: np.ndarray  # of the identifiable ones, in `identifiable` order
    identifiable: tuple[str, ...]
    unknown: dict[str, tuple[float, float]]  # not identifiable: their bounds
    bounds: dict[str, tuple[float, float]]

    def describe(self) -> str:
        text = (f"{len(self.identifiable)} parameter(s) "
                f"({', '.join(self.identifiable) or 'none'}) drawn from the multivariate "
                "normal of the fit's estimates and covariance, truncated to its bounds")
        if self.unknown:
            text += (f"; {', '.join(self.unknown)} (not identifiable) uniform over the "
                     "fit's bounds")
        return text


def load(path: Path) -> FitRecord:
    source = str(path)
    try:
        entry = json.loads(Path(path).read_text())
    except OSError as error:
        raise RecordError(f"{source}: cannot be read ({error.strerror})") from None
    except ValueError as error:
        raise RecordError(f"{source}: not JSON ({error})") from None
    if not isinstance(entry, dict) or entry.get("format") != FORMAT:
        raise RecordError(f"{source}: not a fit.json of pam fit (format {FORMAT})")
    for key in ("estimates", "identifiable", "names", "covariance", "kinds", "bounds", "set",
                "loop"):
        if key not in entry:
            raise RecordError(f"{source}: no {key!r}")
    names = list(entry["names"])
    kinds = entry["kinds"]
    model = [n for n in names if kinds.get(n) == "model"]
    if not model:
        raise RecordError(f"{source}: the fit has no model parameter to draw")
    cov = np.array([[math.nan if c is None else float(c) for c in row]
                    for row in entry["covariance"]], dtype=float)
    if cov.shape != (len(names), len(names)):
        raise RecordError(f"{source}: 'covariance' is not {len(names)} x {len(names)}")
    ident = [n for n in model if entry["identifiable"].get(n)]
    index = [names.index(n) for n in ident]
    sub = cov[np.ix_(index, index)]
    if not np.all(np.isfinite(sub)):
        raise RecordError(f"{source}: the covariance of {', '.join(ident)} is not finite")
    bounds = {n: (-math.inf if lo is None else float(lo), math.inf if hi is None else float(hi))
              for n in model for lo, hi in [entry["bounds"][n]]}
    return FitRecord(source, bool(entry["loop"]), {k: float(v) for k, v in entry["set"].items()},
                     {n: float(entry["estimates"][n]) for n in model}, sub, tuple(ident),
                     {n: bounds[n] for n in model if n not in ident}, bounds)


def draw(record: FitRecord, count: int, seed: int = SEED) -> list[dict[str, float]]:
    """`count` parameter sets (model parameters by name), reproducible from `seed`."""
    rng = np.random.default_rng(seed)
    names = record.identifiable
    mean = np.array([record.estimates[n] for n in names])
    lo = np.array([record.bounds[n][0] for n in names])
    hi = np.array([record.bounds[n][1] for n in names])
    values = np.empty((count, len(names)))
    todo = np.arange(count)
    for _ in range(MAX_REDRAWS):
        if not todo.size:
            break
        values[todo] = rng.multivariate_normal(mean, record.covariance, size=todo.size,
                                               method="svd") if names else 0.0
        inside = np.all((values[todo] >= lo) & (values[todo] <= hi), axis=1)
        todo = todo[~inside]
    if todo.size:
        raise RecordError(f"{record.source}: the fit's distribution lies mostly outside its "
                          f"bounds ({todo.size} of {count} draws still outside after "
                          f"{MAX_REDRAWS} rounds)")
    sets = []
    for k in range(count):
        sample = dict(zip(names, (float(v) for v in values[k]), strict=True))
        for name, (a, b) in record.unknown.items():
            sample[name] = float(rng.uniform(a, b))
        sets.append(sample)
    return sets


def summary(verdicts: np.ndarray, amplitudes: Mapping[str, np.ndarray]
            ) -> dict[str, np.ndarray]:
    """Columns per scanned value from (samples x values) arrays: the probability of being
    undesirable and each quantity's 5 and 95 % points (NaN-aware: a sample whose run
    gave no amplitude is left out of that quantity's range)."""
    out = {"p_undesirable": np.mean(verdicts, axis=0)}
    for name, values in amplitudes.items():
        low, high = np.nanpercentile(values, PERCENTILES, axis=0) if values.size else (
            np.array([]), np.array([]))
        stem, _, unit = name.rpartition("_")
        out[f"{stem}_p05_{unit}"] = low
        out[f"{stem}_p95_{unit}"] = high
    return out


def merge(base: Mapping[str, float], sample: Mapping[str, float],
          forbidden: Sequence[str] = ()) -> dict[str, float]:
    """The scan's base overrides with a drawn set on top."""
    clash = [n for n in forbidden if n in sample]
    if clash:
        raise RecordError(f"--set {', '.join(clash)}: the fit estimated it; drop the --set")
    return {**base, **sample}


def pam_names(record: FitRecord) -> dict[str, str]:
    """pam.fmu's name of each drawn parameter (a loop fit's pam.X is X; a loop parameter
    that sets pam.X is X too); RecordError naming one that is not pam.fmu's."""
    out = {}
    for name in record.estimates:
        if not record.loop:
            out[name] = name
            continue
        targets = BINDINGS.get(name, (name,))
        mine = [t.partition(".")[2] for t in targets if t.startswith("pam.")]
        if not mine or (name in BINDINGS and mine[0] != name):
            raise RecordError(f"{record.source}: {name} is not a parameter of pam.fmu: its "
                              "uncertainty belongs to `pam loop-scan --uncertainty`")
        out[name] = mine[0]
    return out


def _loop_name(name: str) -> str:
    """The loop's name of pam.fmu's parameter `name`: the loop parameter of that name
    where it sets pam's, else pam.NAME (pam's c is not the loop's c, the damping)."""
    return name if f"pam.{name}" in BINDINGS.get(name, ()) else f"pam.{name}"


def loop_names(record: FitRecord) -> dict[str, str]:
    """The loop's name of each drawn parameter."""
    return {name: name if record.loop else _loop_name(name) for name in record.estimates}


# what `pam loop-scan` sets itself at every run: a fit's value of them is left out
LOOP_SCANNED = ("n", "N_L", "N_0", "pam.model", "pam.n", "pam.N_L", "pam.N_0")


def loop_fixed(record: FitRecord) -> dict[str, float]:
    """The fit's fixed values by the loop's names, but for what the loop scan varies."""
    named = {k if record.loop else _loop_name(k): v for k, v in record.fixed.items()}
    return {k: v for k, v in named.items() if k not in LOOP_SCANNED}


@dataclass(frozen=True)
class Spread:
    """The scan of every drawn set: samples x scanned values."""

    draws: list[dict[str, float]]
    undesirable: np.ndarray
    quantities: dict[str, np.ndarray]  # A1_Pa, A2_Pa, divergence_percent

    def columns(self) -> dict[str, np.ndarray]:
        return summary(self.undesirable, self.quantities)


def scan_spread(base: Mapping[str, float], name: str, values: Sequence[float],
                draws: Sequence[Mapping[str, float]], settings: Settings, where: Executor,
                max_divergence: float, sides: Sides) -> Spread:
    """Every drawn set scanned as the nominal one is, all runs in one batch (each set's
    runs continue along `name` in chains of their own)."""
    pairs = [pair for d in draws for pair in scan_pairs({**base, **d}, name, values, sides)]
    points = compare_many(pairs, settings, where, desc="uncertainty", along=name)
    shape = (len(draws), len(values))
    grid = [points[k * len(values):(k + 1) * len(values)] for k in range(len(draws))]

    def take(get: Callable[[Comparison], float]) -> np.ndarray:
        return np.array([[get(p) for p in row] for row in grid], dtype=float).reshape(shape)

    return Spread([dict(d) for d in draws],
                  take(lambda p: p.undesirable(max_divergence)).astype(bool),
                  {"A1_Pa": take(lambda p: p.a.amplitude), "A2_Pa": take(lambda p: p.b.amplitude),
                   "divergence_percent": take(lambda p: p.divergence)})


def loop_spread(overrides: Mapping[str, float], draws: Sequence[Mapping[str, float]],
                run: Callable[[dict[str, float]], LoopScan]) -> dict[str, np.ndarray]:
    """`pam loop-scan`'s scan of every drawn set (`run` scans one set of overrides): per
    line model, P(undesirable) of the paper's algorithm at the loop's duty and the 5-95 %
    points of the load's vibration with Model 1 and Model 2 and of A1 and A2."""
    scans = [run({**overrides, **d}) for d in draws]
    out: dict[str, np.ndarray] = {}
    for line in LINES:
        tag = line.replace("-", "_")
        verdicts = np.array([s.undesirable(line) for s in scans], dtype=bool)
        quantities = {
            f"{tag}_m1_vibration_m": np.array([s.vibration(line, "Model 1") for s in scans]),
            f"{tag}_m2_vibration_m": np.array([s.vibration(line, "Model 2") for s in scans]),
            f"{tag}_A1_Pa": np.array([[c.a.amplitude for c in s.comparisons[line]]
                                      for s in scans]),
            f"{tag}_A2_Pa": np.array([[c.b.amplitude for c in s.comparisons[line]]
                                      for s in scans])}
        for name, column in summary(verdicts, quantities).items():
            out[f"{tag}_{name}" if name == "p_undesirable" else name] = column
    return out
