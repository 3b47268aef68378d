"""Timing on a shared machine: medians of repeated calls, several calls side by side
(each round runs every one once, so that a burst of load falls on all of them alike),
the CPU seconds of tasks in warm worker processes, and cProfile's top lines."""

from __future__ import annotations

import concurrent.futures as cf
import cProfile
import io
import multiprocessing
import pstats
import statistics
import time
from collections.abc import Callable, Hashable, Iterable, Mapping
from dataclasses import dataclass
from typing import Generic, TypeVar

from bench.builds import ROOT

K = TypeVar("K", bound=Hashable)
T_ = TypeVar("T_")


@dataclass(frozen=True)
class Runs(Generic[T_]):
    """Wall and CPU seconds of the repeated calls of one thing, and its last result."""

    wall: list[float]
    cpu: list[float]
    last: T_

    @property
    def median(self) -> float:
        return statistics.median(self.wall)

    @property
    def cpu_median(self) -> float:
        return statistics.median(self.cpu)


def side_by_side(calls: Mapping[K, Callable[[], T_]], reps: int) -> dict[K, Runs[T_]]:
    """reps rounds, each calling every one of calls once, in their order."""
    wall: dict[K, list[float]] = {k: [] for k in calls}
    cpu: dict[K, list[float]] = {k: [] for k in calls}
    last = {}
    for _ in range(reps):
        for key, call in calls.items():
            t0, c0 = time.perf_counter(), time.process_time()
            last[key] = call()
            wall[key].append(time.perf_counter() - t0)
            cpu[key].append(time.process_time() - c0)
    return {k: Runs(wall[k], cpu[k], last[k]) for k in calls}


def timed(call: Callable[[], T_], reps: int) -> Runs[T_]:
    """reps calls of one thing."""
    return side_by_side({0: call}, reps)[0]


def cpu_task(item: tuple[Callable, object]) -> tuple[object, float]:
    """A task and the CPU seconds it took in its worker: on a shared machine the sum of
    these over a scan, halved, is what 2 cores of its own would take, where wall times
    depend on everyone else's load."""
    task, arg = item
    began = time.process_time()
    out = task(arg)
    return out, time.process_time() - began


def worker_pool(workers: int = 2) -> cf.ProcessPoolExecutor:
    """Fresh worker processes, as the project's own local executor starts them."""
    return cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("forkserver"))


def cpu_seconds(pool: cf.ProcessPoolExecutor, task: Callable, items: Iterable) -> float:
    """The CPU seconds task(item) took in the pool's workers, summed over the items."""
    return sum(c for _, c in pool.map(cpu_task, [(task, x) for x in items]))


def profiled(task: Callable, items: list, top: int) -> str:
    """cProfile of task(item) for every item, serial: the `top` lines by tottime."""
    prof = cProfile.Profile()
    prof.enable()
    for item in items:
        task(item)
    prof.disable()
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(top)
    keep = [line for line in out.getvalue().splitlines()
            if line.strip() and not line.startswith(("   Ordered", "   List"))]
    return "\n".join(line.replace(str(ROOT) + "/", "") for line in keep)
