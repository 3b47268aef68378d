"""The periodic regime by shooting: the orbit x* = Phi_T(x*) of one configuration's
forcing period T = 1/n, solved for directly (pam.orbits.shooting on the core's period
map, pam.regime.core_map), then sampled over one period for its amplitude.

The orbit is that of the system after the one-cell start-up rule (its fronts arrive at
L/c and L0/c): the map starts at the first period start after both. A single point is
warm-started by WARM_PERIODS periods simulated from rest; along a chain (a scan of one
parameter) each point starts from the neighbour's orbit and takes its monodromy as the
first Jacobian. A point whose T-orbit is unstable, or whose response repeats only
every k > 1 periods, is reported not periodic with the reason; one with a multiplier
near -1 (close to a period doubling) is flagged.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pam.criteria import Periodic, RepeatRule
from pam.engine import params
from pam.orbits import Options, Orbit, note_of, one_thread, response
from pam.regime.base import TRACE, RunResult, Settings
from pam.regime.core_map import CoreMap, Reduction, reduction, start_time
from pam.regime.simulate import MAX_SPACING, MIN_SAMPLES, samples_per_period

WARM_PERIODS = 3  # 1 and 6 measured to cost about the same on single one-cell points
KEPT_MULTIPLIERS = 6


@dataclass
class Solved:
    """A configuration's orbit as the regime found it, enough to continue from or draw."""

    result: Periodic
    orbit: Orbit
    map: CoreMap
    cold: bool


def _compatible(previous: Solved | None, red: Reduction, switching: bool) -> bool:
    return (previous is not None and previous.orbit.converged and previous.orbit.periods == 1
            and np.array_equal(previous.map.red.keep, red.keep)
            and previous.map.switching == switching)


def solve(values: Mapping[str, float], settings: Settings, previous: Solved | None = None,
          red: Reduction | None = None, guess: np.ndarray | None = None) -> Solved:
    """The orbit of the full parameter set `values`, from `previous` if it fits (and
    from `guess`, a prediction of this orbit along a continuation, if given)."""
    t = start_time(values, settings.rule.min_time)
    cmap = CoreMap(values, settings.rtol, t, red)
    opts = settings.shooting
    try:
        warm = _compatible(previous, cmap.red, cmap.switching)
        if warm:
            # the neighbour's orbit (or the prediction from it), restored with this
            # configuration's invariants
            start = previous.orbit.z if guess is None else guess
            orbit = response(cmap, start, opts, memory=previous.orbit.memory)
        if not warm or not (orbit.converged and orbit.stable):
            cold = response(cmap, cmap.transient(t + WARM_PERIODS * cmap.period), opts)
            cold.evaluations += round(t * values["n"]) + WARM_PERIODS
            if warm:
                cold.evaluations += orbit.evaluations
            orbit, warm = cold, False
        result = _measure(cmap, orbit, settings)
    except Exception:
        cmap.close()
        raise
    return Solved(result, orbit, cmap, not warm)


def _measure(cmap: CoreMap, orbit: Orbit, settings: Settings) -> Periodic:
    """The orbit sampled as the simulated regime samples a period: its amplitude, mean
    and residual (the sampled periods' end against their start)."""
    k = samples_per_period(cmap.values["n"], settings.rule)
    out = cmap.sample(orbit.z, orbit.periods, k)
    y = out[settings.quantity]
    residual = float(np.abs((cmap.end_state() - orbit.z) / cmap.nominal).max())
    note = note_of(orbit)
    periodic = orbit.converged and orbit.stable and orbit.periods == 1
    return Periodic(float(np.ptp(y)), periodic, orbit.evaluations + orbit.periods,
                    float(out["time"][-1]), float(y.mean()), regime="periodic",
                    residual=residual,
                    multipliers=tuple(complex(m) for m in orbit.multipliers[:KEPT_MULTIPLIERS]),
                    repeats=orbit.periods, note=note)


def solve_chain(chain: Sequence[Mapping[str, float]], settings: Settings,
                timings: list[float] | None = None) -> list[Periodic]:
    """Configurations in the order of a continuation (neighbours differ in one value):
    each from the orbit of the one before. The invariants are found once for configs
    that differ only in n, which does not enter them. `timings`, if given, receives
    each point's wall seconds (for bench/periodic.py)."""
    results: list[Periodic] = []
    previous: Solved | None = None
    reductions: dict[str, Reduction] = {}
    track: list[tuple[float, np.ndarray]] = []  # (position along the chain, orbit)
    for i, overrides in enumerate(chain):
        began = time.perf_counter()
        values = params.full(overrides)
        key = repr(sorted((k, v) for k, v in values.items() if k != "n"))
        if key not in reductions:
            reductions[key] = reduction(values, start_time(values, settings.rule.min_time))
        where = _position(chain, i)
        guess = _predict(track, where)
        solved = solve(values, settings, previous, reductions[key], guess)
        solved.map.close()
        results.append(solved.result)
        usable = solved.result.periodic and where is not None
        track = (track + [(where, solved.orbit.z)])[-2:] if usable else []
        # a point without an orbit hands on the last one found, not a cold start: with
        # the wall's heat memory a cold start at 85-100 Hz fails where the orbit from a
        # few points back still converges, and one failure would otherwise cold-start
        # every point after it
        if solved.orbit.converged and solved.orbit.periods == 1:
            previous = solved
        if timings is not None:
            timings.append(time.perf_counter() - began)
    return results


def _position(chain: Sequence[Mapping[str, float]], i: int) -> float | None:
    """The value of the one parameter that varies along the chain, at point i."""
    if len(chain) < 2:
        return None
    j = 1 if i == 0 else i - 1
    varying = [k for k in set(chain[i]) | set(chain[j])
               if chain[i].get(k) != chain[j].get(k)]
    return float(chain[i][varying[0]]) if len(varying) == 1 else None


def _predict(track: list[tuple[float, np.ndarray]], where: float | None
             ) -> np.ndarray | None:
    """The secant predictor of a continuation: the orbit extrapolated linearly from the
    last two, which halves the iterations needed where the orbit moves much from one
    value to the next (measured in bench/periodic.py)."""
    if where is None or len(track) < 2 or track[0][1].shape != track[1][1].shape:
        return None
    (s0, z0), (s1, z1) = track
    return z1 + (z1 - z0) * (where - s1) / (s1 - s0) if s1 != s0 else None


class Shooting:
    """The regime reached by Newton shooting on the period map."""

    def describe(self, rule: RepeatRule) -> str:
        opts = Options()
        start = "the first PWM period start after the start-up fronts (L/c, L0/c)"
        if rule.min_time > 0:
            start += f" and after {rule.min_time:g} s"
        return (f"the periodic orbit x = Phi_T(x) of the PWM period map T = 1/n is solved "
                f"for directly from {start}: Newton shooting with the monodromy by finite "
                f"differences of period integrations (Newton-Krylov beyond "
                f"{opts.dense_max} states), in coordinates where the mass invariants hold, "
                f"warm-started by {WARM_PERIODS} periods simulated from rest or, along a "
                f"scan, from the neighbouring point's orbit, to {opts.tol:g} of 1e5 Pa and "
                f"100 m/s; the amplitude is the orbit's peak to peak sampled as a simulated "
                f"period is ({MIN_SAMPLES} points, at least one every {1e3 * MAX_SPACING:g} "
                "ms); the residual ||Phi_T(x) - x|| (1e5 Pa, 1 m/s) and the Floquet "
                "multipliers are reported, and an unstable orbit, a response repeating "
                "only every k periods (Phi_kT tried up to "
                f"k = {opts.subharmonics}) or a multiplier near -1 is flagged")

    def find(self, overrides: Mapping[str, float], settings: Settings) -> Periodic:
        with one_thread():
            solved = solve(params.full(overrides), settings)
        solved.map.close()
        return solved.result

    def find_chain(self, chain: Sequence[Mapping[str, float]], settings: Settings,
                   timings: list[float] | None = None) -> list[Periodic]:
        with one_thread():
            return solve_chain(chain, settings, timings)

    def traced_pair(self, a: Mapping[str, float], b: Mapping[str, float],
                    settings: Settings, horizon: float) -> tuple[RunResult, RunResult]:
        """Both orbits drawn from the later of their start times, for at least three
        response periods and up to `horizon`."""
        with one_thread():
            solved = [solve(params.full(side), settings) for side in (a, b)]
        try:
            start = max(s.map.t for s in solved)
            traces = [_trace(s, start, horizon, settings) for s in solved]
        finally:
            for s in solved:
                s.map.close()
        return (RunResult(solved[0].result, traces[0]), RunResult(solved[1].result, traces[1]))


def _trace(solved: Solved, start: float, horizon: float,
           settings: Settings) -> dict[str, np.ndarray]:
    cmap, orbit = solved.map, solved.orbit
    k = samples_per_period(cmap.values["n"], settings.rule)
    skip = round((start - cmap.t) / cmap.period)
    periods = max(3 * orbit.periods, math.ceil((horizon - start) / cmap.period - 1e-9))
    out = cmap.sample(orbit.z, skip + periods, k)
    keep = slice(skip * k, None)
    return {"time": out["time"][keep], **{name: out[name][keep] for name in TRACE}}
