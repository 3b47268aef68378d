"""The divergence of docs/model.md, section 10: configuration A (Model 1) against B
(Model 2) in their periodic regimes, the undesirable points of a scan and their bands.

Works on the results of runs (pam.criteria.periods); holds no formula of the model.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pam.criteria.periods import Periodic

MAX_DIVERGENCE = 50.0  # percent, the default threshold of an undesirable point


def divergence(a1: float, a2: float) -> float:
    """(A1 - A2)/A2 in percent, signed; NaN when A2 is zero."""
    return 100.0 * (a1 - a2) / a2 if a2 != 0 else math.nan


@dataclass(frozen=True)
class Comparison:
    """Configuration A (Model 1) against B (Model 2) in their periodic regimes."""

    a: Periodic
    b: Periodic
    near_zero: float  # the A2 below which the divergence is flagged

    @property
    def divergence(self) -> float:
        return divergence(self.a.amplitude, self.b.amplitude)

    @property
    def b_near_zero(self) -> bool:
        return not self.b.amplitude >= self.near_zero

    @property
    def flags(self) -> tuple[str, ...]:
        out = []
        for name, run in (("A1", self.a), ("A2", self.b)):
            note = f" ({run.note})" if run.note else ""
            if not run.periodic:
                out.append(f"{name} not periodic{note}")
            elif run.note:  # periodic, but e.g. close to a period doubling
                out.append(f"{name} {run.note}")
        if self.b_near_zero:
            out.append("A2 near zero")
        return tuple(out)

    def undesirable(self, max_divergence: float = MAX_DIVERGENCE) -> bool:
        """|divergence| above the threshold (a NaN divergence counts as above)."""
        return not abs(self.divergence) <= max_divergence

    def acceptable(self, max_divergence: float = MAX_DIVERGENCE) -> bool:
        """Within the threshold and trustworthy: periodic, A2 not near zero."""
        return not self.undesirable(max_divergence) and not self.flags


def bands(values: Sequence[float], mask: Sequence[bool]) -> list[tuple[float, float]]:
    """Runs of consecutive True points of a scan as (first value, last value)."""
    out: list[tuple[float, float]] = []
    start = None
    for i, flag in enumerate(mask):
        if flag and start is None:
            start = i
        if start is not None and (not flag or i == len(mask) - 1):
            last = i if flag else i - 1
            out.append((float(values[start]), float(values[last])))
            start = None
    return out


def nearest_acceptable(values: Sequence[float], acceptable: Sequence[bool],
                       target: float) -> tuple[float | None, float | None]:
    """The acceptable scanned values nearest to `target` at or below, and at or above."""
    ok = [float(v) for v, a in zip(values, acceptable, strict=True) if a]
    below = max((v for v in ok if v <= target), default=None)
    above = min((v for v in ok if v >= target), default=None)
    return below, above


def regime_columns(points: Sequence[Comparison]) -> dict[str, np.ndarray]:
    """How each run was brought to its periodic regime: the regime's name, and what a
    shooting regime knows (NaN for the simulated one): the residual ||Phi_T(x) - x||
    (1e5 Pa, 1 m/s), the largest modulus of the Floquet multipliers, and after how
    many periods the response repeats."""
    out: dict[str, np.ndarray] = {"regime": np.array([p.a.regime for p in points])}
    for side, get in (("1", lambda p: p.a), ("2", lambda p: p.b)):
        out[f"residual{side}"] = np.array([get(p).residual for p in points], dtype=float)
        out[f"multiplier{side}"] = np.array([get(p).multiplier for p in points], dtype=float)
        out[f"repeats{side}"] = np.array([get(p).repeats for p in points], dtype=float)
    return out
