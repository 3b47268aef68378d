"""The shooting method per state size, measured: for each layout, a chain of frequencies
(each point from its neighbour, as a scan runs) solved by each method; the period
integrations and the wall time per point after the chain's first, cold, point."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bench.report import md_table
from pam.orbits import Options
from pam.regime import Chain, Settings, timed_chain

LAYOUTS = {  # name: (overrides, reduced state size)
    "Model 1, one cell": ({"model": 1}, 6),
    "Model 2, one cell": ({"model": 2, "N_0": 1}, 4),
    "Model 1, N = 8": ({"N_L": 8, "N_0": 8}, 33),
    "Model 2, N_L = 32": ({"model": 2, "N_0": 1, "N_L": 32}, 66),
    "Model 1, N = 32": ({"N_L": 32, "N_0": 32}, 130),
}
# two stretches of the 200-point scan's grid: about 1 Hz apart
STRETCHES = {"40 Hz": np.linspace(5, 200, 200)[35:41], "150 Hz": np.linspace(5, 200, 200)[148:154]}
METHODS = ("dense", "krylov", "anderson")


def _chain(base: dict[str, float], values: np.ndarray, method: str
           ) -> tuple[float, float, int, float]:
    """(periods per warm point, ms per warm point, cold periods, largest multiplier)."""
    settings = replace(Settings(regime="periodic"), shooting=Options(method=method))
    results, timings = timed_chain(Chain(tuple({**base, "n": float(v)} for v in values),
                                         settings))
    warm = results[1:]
    return (float(np.mean([r.periods for r in warm])), 1e3 * float(np.mean(timings[1:])),
            results[0].periods, max(r.multiplier for r in results))


def method_table() -> list[str]:
    lines = ["## The method per state size", "",
             "A chain of 6 frequencies about 1 Hz apart, each point from its neighbour's "
             "orbit (the scans' continuation); period integrations and wall time per "
             "point after the first, and the first (cold: a 3-period warm-up from rest) "
             "point's periods. The largest multiplier shows that the methods found the "
             "same orbit.", ""]
    rows: list[list[object]] = []
    for name, (base, size) in LAYOUTS.items():
        for where, values in STRETCHES.items():
            for method in METHODS:
                if method == "dense" and size > 66 and where == "40 Hz":
                    continue  # 130 columns a point at 12 ms a period: shown at 150 Hz
                periods, ms, cold, mu = _chain(base, values, method)
                rows.append([f"{name} ({size})", where, method, f"{periods:.1f}", f"{ms:.1f}",
                             cold, f"{mu:.3f}"])
    return lines + [md_table(["layout (reduced state)", "stretch", "method",
                              "periods / point", "ms / point", "cold point, periods",
                              "largest multiplier"], rows), ""]
