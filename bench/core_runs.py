"""Runs of the C core (through cffi) and of the scipy reference, timed and held against
tight references: the figures every solver table reads (ms per simulated second, x real
time, max |p2 - p2_ref|, steps and failures per simulated second), and a ladder of
solver settings on both waveforms with the fastest of them within an error."""

from __future__ import annotations

from collections.abc import Hashable

import numpy as np

from bench.timing import side_by_side, timed
from pam.engine import core
from pam.model import simulate_reference

BDF, ADAMS = 1, 2
METHOD = {BDF: "BDF", ADAMS: "Adams"}
WAVES = {1: "square", 2: "sine"}
Setting = tuple[int, int, float]  # solver, max_order, rtol


def grid(T: float, step: float = 1e-3) -> np.ndarray:
    return np.linspace(0.0, T, int(round(T / step)) + 1)


def setting(solver: int, order: int, rtol: float) -> str:
    return f"{METHOD[solver]} q<={order} rtol {rtol:.0e}"


class References:
    """Tight references, computed once: scipy LSODA rtol 1e-10 (N = 1), the C core at
    rtol 1e-10 (segmented lines: the scipy reference has no segments)."""

    def __init__(self) -> None:
        self._cache: dict[tuple, np.ndarray] = {}

    def get(self, params: dict, T: float) -> np.ndarray:
        params = {k: v for k, v in params.items() if k not in ("solver", "max_order")}
        key = (tuple(sorted(params.items())), T)
        if key not in self._cache:
            t = grid(T)
            if params.get("N_L", 1) > 1:
                self._cache[key] = core.simulate(params, t, rtol=1e-10)[0]["p2"]
            else:
                self._cache[key] = simulate_reference(params, t, rtol=1e-10,
                                                      method="LSODA")["p2"]
        return self._cache[key]


def err(p2: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(p2) - ref)))


def figures(params: dict, T: float, dt: float, out: dict, st: core.Stats,
            refs: References, cpu: float) -> dict:
    return {"ms_per_s": 1e3 * dt / T, "rt": T / dt, "cpu_rt": T / cpu,
            "err": err(out["p2"], refs.get(params, T)),
            "steps": st.steps / T, "rhs": st.rhs_evals / T, "etf": st.err_test_fails / T,
            "ncf": st.nonlin_conv_fails / T, "jac": st.jac_evals / T}


def core_points(points: dict[Hashable, tuple[dict, float]], T: float, refs: References,
                reps: int) -> dict[Hashable, dict]:
    """Several (params, rtol) of the core on the 1 ms grid to T, side by side."""
    t = grid(T)
    for params, _ in points.values():
        refs.get(params, T)
    runs = side_by_side({k: lambda p=params, r=rtol: core.simulate(p, t, rtol=r)
                         for k, (params, rtol) in points.items()}, reps)
    return {k: figures(points[k][0], T, r.median, *r.last, refs, r.cpu_median)
            for k, r in runs.items()}


def core_point(params: dict, T: float, rtol: float, refs: References, reps: int) -> dict:
    return core_points({0: (params, rtol)}, T, refs, reps)[0]


def scipy_point(params: dict, T: float, rtol: float, refs: References, reps: int) -> dict:
    t = grid(T)
    run = timed(lambda: simulate_reference(params, t, rtol=rtol, method="LSODA"), reps)
    return {"ms_per_s": 1e3 * run.median / T, "rt": T / run.median,
            "err": err(run.last["p2"], refs.get(params, T))}


def ladder(settings: list[Setting], params: dict[int, dict], T: float, refs: References,
           reps: int, goal: float) -> tuple[dict[Setting, dict[int, dict]], tuple | None]:
    """Every setting on both waveforms (params[waveform] the rest of the run), side by
    side: the figures per setting and waveform, and the fastest setting whose worst error
    over the waveforms is within goal, as (its slower waveform's ms per simulated s,
    solver, max_order, rtol), or None."""
    measured = core_points({(solver, order, rtol, wf): (
        params[wf] | {"solver": solver, "max_order": order}, rtol)
        for solver, order, rtol in settings for wf in WAVES}, T, refs, reps)
    results, best = {}, None
    for solver, order, rtol in settings:
        pts = {wf: measured[(solver, order, rtol, wf)] for wf in WAVES}
        results[(solver, order, rtol)] = pts
        worst = max(p["err"] for p in pts.values())
        slowest = max(p["ms_per_s"] for p in pts.values())
        if worst <= goal and (best is None or slowest < best[0]):
            best = (slowest, solver, order, rtol)
    return results, best
