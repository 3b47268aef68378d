"""One BLAS thread while an orbit is solved for.

numpy's OpenBLAS starts a thread per core, and on a machine whose cores are busy (a
pool of workers, other jobs) its threads wait on each other: measured on the project's
two-core VM under load, an SVD of a 131 x 131 matrix took 90-700 ms instead of 5 ms, a
least-squares fit of 131 x 64 13 ms instead of 0.2. The matrices of the shooting
methods are small (at most a few hundred rows), so one thread is always at least as
fast. The library is found through ctypes; where it is not numpy's OpenBLAS, nothing
changes.
"""

from __future__ import annotations

import ctypes
import glob
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import cache

import numpy as np

_SETTERS = ("scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
            "openblas_set_num_threads64_", "openblas_set_num_threads")


@cache
def _openblas() -> tuple[Callable[[int], None], Callable[[], int]] | None:
    folder = os.path.join(os.path.dirname(np.__file__), os.pardir, "numpy.libs")
    for path in glob.glob(os.path.join(folder, "*openblas*")):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name in _SETTERS:
            getter = name.replace("set_num_threads", "get_num_threads")
            if hasattr(lib, name) and hasattr(lib, getter):
                return getattr(lib, name), getattr(lib, getter)
    return None


@contextmanager
def one_thread() -> Iterator[None]:
    found = _openblas()
    if found is None:
        yield
        return
    setter, getter = found
    before = int(getter())
    setter(1)
    try:
        yield
    finally:
        setter(before)
