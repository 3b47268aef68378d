"""Where independent tasks run: inline for one worker, a local process pool, or a Dask
cluster through its concurrent.futures face (`Client.get_executor()`). Results come
back in the order of the tasks, with a tqdm progress bar on stderr."""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TypeVar

from tqdm import tqdm

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    return os.cpu_count() or 1


@dataclass(frozen=True)
class Executor:
    """Where the tasks run: `workers` local processes, or the Dask scheduler at `dask`."""

    workers: int = 1
    dask: str | None = None
    progress: bool = True

    def describe(self) -> str:
        return f"Dask {self.dask}" if self.dask else f"{self.workers} worker(s)"


@contextmanager
def _pool(where: Executor) -> Iterator[cf.Executor | None]:
    if where.dask:
        from distributed import Client

        with Client(where.dask, timeout="10s") as client:
            yield client.get_executor()
    elif where.workers > 1:
        # forkserver, not fork: the parent may already run threads (tqdm's monitor, a
        # Dask client), and a fork taken while one holds a lock can deadlock the child
        context = multiprocessing.get_context("forkserver")
        with cf.ProcessPoolExecutor(max_workers=where.workers, mp_context=context) as pool:
            yield pool
    else:
        yield None


def map_ordered(task: Callable[[T], R], items: Sequence[T], where: Executor,
                desc: str = "runs") -> list[R]:
    """[task(item) for item in items], run where `where` says; `task` must be picklable
    (a module-level function) unless it runs inline."""
    results: list[R | None] = [None] * len(items)
    done = [False] * len(items)
    with tqdm(total=len(items), desc=desc, unit="run", disable=not where.progress or None,
              leave=False) as bar, _pool(where) as pool:
        if pool is None:
            for i, item in enumerate(items):
                results[i], done[i] = task(item), True
                bar.update()
        else:
            futures = {pool.submit(task, item): i for i, item in enumerate(items)}
            try:
                for future in cf.as_completed(futures):
                    i = futures[future]
                    results[i], done[i] = future.result(), True
                    bar.update()
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
    missing = done.count(False)
    if missing:  # cannot happen unless an executor loses a task; never return a gap
        raise RuntimeError(f"{missing} of {len(items)} tasks returned no result")
    return results  # type: ignore[return-value]
