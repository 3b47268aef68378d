"""The periodic regime of one configuration, however it is reached: every subcommand,
scan and validation script asks this package, never a regime directly.

A regime is a way to get there (base.Regime): `simulate` runs the transient period by
period until a whole period repeats (simulate); `periodic` solves for the orbit of the
PWM period map through the core (core_map) by Newton shooting (periodic, on
pam.orbits). A regime that can continue from one configuration to its neighbour also
has `find_chain`; scans hand it whole chains (`chains`, `run_chain`). Besides the
regimes: the coordinates of the core's period map, in which its mass invariants hold
(`Reduction`, `reduction`, `start_time`: the closed loop's period map, pam.loop,
reduces pam's state by them too), and the yardstick the regimes are checked against,
a run simulated to a fixed end (long_run: `last_period`, `long_comparisons`).

May import pam.criteria, pam.orbits, pam.model and pam.engine; its modules are its
own, the names below its interface.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from pam.criteria import Periodic
from pam.regime.base import QUANTITIES, TRACE, Regime, RunResult, Settings, near_zero
from pam.regime.core_map import Reduction, reduction, start_time
from pam.regime.long_run import LONG, LongJob, last_period, long_comparisons, run_long
from pam.regime.periodic import Shooting
from pam.regime.simulate import Simulate

__all__ = ["CHAIN_POINTS", "LONG", "QUANTITIES", "REGIMES", "TRACE", "Chain", "Job",
           "LongJob", "Reduction", "Regime", "RunResult", "Settings", "chains", "continues",
           "describe", "find", "last_period", "long_comparisons", "near_zero", "reduction",
           "run_chain", "run_job", "run_long", "start_time", "timed_chain", "timed_job",
           "traced_pair"]

REGIMES: dict[str, Regime] = {"simulate": Simulate(), "periodic": Shooting()}
# Points per chain of a continuation: fixed, not derived from the number of workers, so
# that every executor gives the same numbers; 25 keeps 16 chains in a 200-point scan of
# two models, enough to share between a few workers, each chain's cold start a few %.
CHAIN_POINTS = 25


def _regime(settings: Settings) -> Regime:
    try:
        return REGIMES[settings.regime]
    except KeyError:
        raise ValueError(f"unknown regime {settings.regime!r} (one of "
                         f"{', '.join(REGIMES)})") from None


def describe(settings: Settings) -> str:
    return _regime(settings).describe(settings.rule)


def find(overrides: Mapping[str, float] | None, settings: Settings | None = None) -> Periodic:
    """One configuration's periodic regime (or its verdict at the cap)."""
    settings = settings or Settings()
    return _regime(settings).find(overrides or {}, settings)


def traced_pair(a: Mapping[str, float], b: Mapping[str, float], settings: Settings,
                horizon: float = 0.0) -> tuple[RunResult, RunResult]:
    """Both configurations with traces on one time grid (at least up to `horizon`)."""
    return _regime(settings).traced_pair(a, b, settings, horizon)


@dataclass(frozen=True)
class Job:
    """One configuration to bring to its periodic regime: the unit of work of a pool."""

    overrides: dict[str, float]
    settings: Settings


def run_job(job: Job) -> Periodic:
    # module-level, so that process pools and Dask can pickle it
    return find(job.overrides, job.settings)


def timed_job(job: Job) -> tuple[Periodic, float]:
    """The result and the wall seconds it took (in the worker that ran it)."""
    began = time.perf_counter()
    result = run_job(job)
    return result, time.perf_counter() - began


def continues(settings: Settings) -> bool:
    """Does the regime take chains (each point started from its neighbour)?"""
    return hasattr(_regime(settings), "find_chain")


def chains(configs: Sequence[Mapping[str, float]], along: str,
           size: int = CHAIN_POINTS) -> list[list[int]]:
    """Indices of `configs` in chains: those equal but for `along`, ordered by it, cut
    into pieces of at most `size` consecutive values."""
    groups: dict[str, list[int]] = {}
    for i, config in enumerate(configs):
        rest = json.dumps({k: float(v) for k, v in config.items() if k != along},
                          sort_keys=True)
        groups.setdefault(rest, []).append(i)
    out = []
    for members in groups.values():
        members.sort(key=lambda i: float(configs[i].get(along, math.nan)))
        out += [members[k:k + size] for k in range(0, len(members), size)]
    return out


@dataclass(frozen=True)
class Chain:
    """Configurations solved one after the other, each from its neighbour's orbit."""

    overrides: tuple[dict[str, float], ...]
    settings: Settings


def run_chain(chain: Chain) -> list[Periodic]:
    regime = _regime(chain.settings)
    return regime.find_chain(chain.overrides, chain.settings)  # type: ignore[attr-defined]


def timed_chain(chain: Chain) -> tuple[list[Periodic], list[float]]:
    """run_chain's results and each point's wall seconds (bench/periodic_methods.py)."""
    timings: list[float] = []
    regime = _regime(chain.settings)
    results = regime.find_chain(chain.overrides, chain.settings,  # type: ignore[attr-defined]
                                timings)
    return results, timings
