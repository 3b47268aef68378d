"""One comparison of configuration A with B in their periodic regimes, with the traces
that draw it: `pam compare` and each of the paper's figures."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from pam import regime
from pam.criteria import Comparison, regime_columns
from pam.engine import params
from pam.regime import RunResult, Settings


def compare_traced(a: Mapping[str, float], b: Mapping[str, float], settings: Settings,
                   horizon: float = 0.0) -> tuple[Comparison, RunResult, RunResult]:
    """Both runs with traces; the numbers are those a scan gives for the same pair."""
    ra, rb = regime.traced_pair(a, b, settings, horizon)
    floor = regime.near_zero(params.full(b), settings.quantity)
    return Comparison(ra.periodic, rb.periodic, floor), ra, rb


def trace_columns(ra: RunResult, rb: RunResult,
                  suffixes: Sequence[str] = ("model1", "model2")) -> dict[str, np.ndarray]:
    """One table of both traces (they share the time grid when n is the same)."""
    ta, tb = ra.trace, rb.trace
    if ta is None or tb is None or not np.array_equal(ta["time"], tb["time"]):
        raise ValueError("the two traces are not on one time grid")
    columns = {"time": ta["time"], "pS": ta["pS"]}
    for trace, suffix in zip((ta, tb), suffixes, strict=True):
        columns |= {f"p2_{suffix}": trace["p2"], f"F2_{suffix}": trace["F2"]}
    return columns


def summary_columns(c: Comparison) -> dict[str, list[float | str]]:
    """The one-row table of `pam compare`: amplitudes, divergence, verdicts, and how
    the regime was reached (pam.studies.scans.regime_columns)."""
    return {"A1": [c.a.amplitude], "A2": [c.b.amplitude], "divergence_percent":
            [c.divergence], "periodic1": [c.a.periodic], "periodic2": [c.b.periodic],
            "settled1_s": [c.a.time], "settled2_s": [c.b.time],
            "A2_near_zero": [c.b_near_zero], **{k: list(v) for k, v in
                                                 regime_columns([c]).items()}}
