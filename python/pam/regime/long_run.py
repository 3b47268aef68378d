"""The yardstick of the regimes: one configuration simulated from rest to a fixed end
(10 s, far beyond every rule), its last whole period sampled as the regimes sample
theirs. Not a regime: nothing decides when to stop, so it is slow and certain."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pam.criteria import Comparison, Periodic
from pam.engine import Executor, core, map_ordered, params
from pam.regime.base import Settings, near_zero
from pam.regime.simulate import samples_per_period

LONG = 10.0  # s


@dataclass(frozen=True)
class LongJob:
    overrides: dict[str, float]
    settings: Settings
    end: float = LONG


def last_period(overrides: Mapping[str, float], settings: Settings,
                end: float = LONG) -> Periodic:
    """The last whole period before `end` of a run from rest, and the one before it:
    `periodic` says whether they agree to the rule's rel_change, `residual` is their
    largest sample difference over the last one's peak to peak."""
    values = params.full(overrides)
    n = values["n"]
    k = samples_per_period(n, settings.rule)
    last = int(math.floor(end * n + 1e-9))
    with core.Run(values, rtol=settings.rtol) as run:
        run.advance_to((last - 2) / n)
        out = run.advance((last - 2 + np.arange(2 * k + 1) / k) / n)
    y = out[settings.quantity]
    before, final = y[:k + 1], y[k:]
    ptp = float(np.ptp(final))
    change = float(np.abs(final - before).max()) / ptp if ptp > 0 else math.nan
    return Periodic(ptp, change <= settings.rule.rel_change, last, last / n,
                    float(final.mean()), regime=f"simulated to {end:g} s", residual=change)


def run_long(job: LongJob) -> Periodic:
    # module-level, so that process pools and Dask can pickle it
    return last_period(job.overrides, job.settings, job.end)


def long_comparisons(pairs: Sequence[tuple[Mapping[str, float], Mapping[str, float]]],
                     settings: Settings, where: Executor, end: float = LONG,
                     desc: str = "long runs") -> list[Comparison]:
    """Each (A, B) pair's comparison from runs simulated to `end`, for checking a
    regime's verdicts against; a configuration that occurs more than once runs once."""
    distinct = {json.dumps(dict(sorted(side.items()))): dict(side) for pair in pairs
                for side in pair}
    done = map_ordered(run_long, [LongJob(c, settings, end) for c in distinct.values()],
                       where, desc)
    result = dict(zip(distinct, done, strict=True))
    return [Comparison(result[json.dumps(dict(sorted(a.items())))],
                       result[json.dumps(dict(sorted(b.items())))],
                       near_zero(params.full(b), settings.quantity)) for a, b in pairs]
