"""The closed loop's positioning point as a periodic orbit (`pam loop-scan --regime
periodic`): the orbit of the loop's PWM period map (pam.loop.period_map, the three
units stepped in process as the co-simulation runners step the FMUs), solved for by
pam.orbits.shooting, instead of a run of the whole experiment.

A single point starts from TRANSIENT seconds simulated from rest, where the load is
near its positioning point (and from RETRIES seconds if that gives no stable orbit);
along a chain (one configuration at increasing PWM frequencies) each point starts from
its neighbour's orbit, with its monodromy or its dominant direction, and falls back to
the transient start if that does not give a stable orbit. The numbers are
pam.loop.metrics' over whole periods of the orbit spanning the positioning window, so
that they mean what a simulated run's mean; the settling time is NaN, since the orbit
says nothing of the way there. An orbit that is unstable, repeats only every k
periods, or was not found is reported not periodic, with the reason in the note.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from pam.engine import core, params
from pam.loop.in_process import LoopCore
from pam.loop.metrics import WINDOW, Positioning, positioning
from pam.loop.period_map import LoopMap, section_periods
from pam.loop.simulate import Task
from pam.orbits import Memory, Options, Orbit, note_of, one_thread, response
from pam.regime import Reduction, chains

# s from rest before a cold start: by then the default loop's period-mean lift is
# within 5 to 11 % of its positioning point's (measured at 10, 40 and 150 Hz), close
# enough for shooting. Where that finds no stable orbit it starts again from longer
# runs: a stiff loop (K_p = 40) still swings about its band at 0.5 s
TRANSIENT = 0.5
RETRIES = (2.0, 8.0)
# The units' solver tolerance for the orbits, tighter than their FMUs' default 1e-6: at
# 1e-6 the lift's integration error (about 1e-6 of x, 70 nm) is 7 times the shooting
# tolerance on it, so that Anderson wanders in that noise: on the converged lines at
# 125 Hz, from a neighbour's orbit, it stopped 7.8 % off a long run's vibration on its
# step alone; with the residual test below, from five starts, 0.25 to 1.0 % off at
# 1e-6 and 0.02 to 0.16 % at 1e-8, the orbits' residuals 0.9e-3 to 1.9e-3 against
# 0.4e-4 to 1.1e-4 (tests/loop/test_loop_periodic.py)
RTOL = 1e-8
# Anderson also waits for the residual ||Phi(u) - u||: with the loop's slowest
# multiplier mu at 0.97 to 0.99 a small accelerated step is no sign of being close, the
# distance to the orbit is about the residual / (1 - mu). 2e-5 (scaled: 2 nm of lift,
# three times its integration noise at RTOL) keeps that within 0.2 um at mu = 0.99: at
# the converged lines' 125 Hz the vibration is then within 0.16 % of a long run's from
# every start tried, where the step alone stopped 0.8 % off from one of them
OPTIONS = Options(residual_tol=2e-5)


@dataclass(frozen=True)
class LoopChain:
    """Closed-loop runs that differ only in n, in increasing n (picklable)."""

    tasks: tuple[Task, ...]
    options: Options = field(default_factory=lambda: OPTIONS)
    rtol: float = RTOL


@dataclass
class _Solved:
    orbit: Orbit
    red: Reduction


def _attempt(values: dict, task: Task, rtol: float, periods: int, red: Reduction | None,
             opts: Options, start: np.ndarray | None = None,
             memory: Memory | None = None
             ) -> tuple[LoopMap, Orbit] | None:
    """The orbit from the section after `periods` periods, from `start` (the section's
    state if None); None where an integration fails on the way (e.g. a start far off)."""
    cmap = LoopMap(values, task.step, rtol, periods, red)
    try:
        z0 = cmap.start() if start is None else start
        if z0.size != cmap.start().size:
            cmap.close()
            return None
        return cmap, response(cmap, z0, opts, memory=memory)
    except core.CoreError:
        cmap.close()
        return None


def _solve(task: Task, opts: Options, rtol: float, previous: _Solved | None
           ) -> tuple[LoopMap, _Solved]:
    values = task.loop.unit_values()
    pam = params.full(values["pam"])
    red = previous.red if previous is not None else None
    if previous is not None and previous.orbit.converged and previous.orbit.periods == 1:
        found = _attempt(values, task, rtol, section_periods(pam, 0.0), red, opts,
                         previous.orbit.z, previous.orbit.memory)
        if found is not None and found[1].converged and found[1].stable:
            return found[0], _Solved(found[1], found[0].red)
        if found is not None:
            found[0].close()
    # the orbit reported if no stable one is found: the first that converged (an
    # unstable one says more than a failed retry), else the first attempt's
    kept: tuple[LoopMap, Orbit] | None = None
    try:
        for transient in (TRANSIENT, *RETRIES):
            found = _attempt(values, task, rtol, section_periods(pam, transient), red, opts)
            if found is None:
                continue
            cmap, orbit = found
            red = cmap.red
            if orbit.converged and orbit.stable:
                if kept is not None:
                    kept[0].close()
                return cmap, _Solved(orbit, red)
            if kept is None or (orbit.converged and not kept[1].converged):
                if kept is not None:
                    kept[0].close()
                kept = (cmap, orbit)
            else:
                cmap.close()
    except BaseException:
        if kept is not None:
            kept[0].close()
        raise
    if kept is None:
        raise core.CoreError(f"n = {task.loop.n:g} Hz: every period integration from "
                        f"{', '.join(f'{t:g}' for t in (TRANSIENT, *RETRIES))} s failed")
    return kept[0], _Solved(kept[1], red)


def _measure(cmap: LoopMap, solved: _Solved, x_target: float) -> Positioning:
    orbit = solved.orbit
    periods = orbit.periods * max(1, math.ceil(WINDOW * cmap.n / orbit.periods - 1e-9))
    trace = cmap.sample(orbit.z, periods)
    end = cmap.reduce(cmap.loop.save())
    repeat = cmap(orbit.z, orbit.periods) if periods != orbit.periods else end
    residual = float(np.abs((repeat - orbit.z) / cmap.nominal).max())
    found = positioning(trace, cmap.n, x_target, window=WINDOW, t0=cmap.t)
    return dataclasses.replace(
        found, settling_time=math.nan,
        periodic=orbit.converged and orbit.stable and orbit.periods == 1,
        regime="periodic", residual=residual, multiplier=orbit.largest,
        repeats=orbit.periods, note=note_of(orbit))


def solve_chain(chain: LoopChain) -> list[Positioning]:
    """Every run of the chain, each from the orbit of the one before. The tasks are not
    checked here (pam.loop.check instantiates the FMUs: the caller does it once per
    configuration, as pam loop-scan does); a value the units refuse is a CoreError."""
    out: list[Positioning] = []
    previous: _Solved | None = None
    with one_thread():
        for task in chain.tasks:
            cmap, solved = _solve(task, chain.options, chain.rtol, previous)
            with cmap:
                out.append(_measure(cmap, solved, task.loop.values["x_target"]))
            previous = solved
    return out


def run_point(task: Task) -> Positioning:
    # module-level, so that process pools and Dask can pickle it
    return solve_chain(LoopChain((task,)))[0]


def long_run(task: Task, rtol: float = RTOL) -> Positioning:
    """The reference for an orbit: the same loop run from rest for task.stop_time, the
    units in process (which equals the co-simulated FMUs to the bit at the same
    tolerance: tests/loop/test_loop_core.py) at the orbits' tolerance."""
    loop = task.loop
    with LoopCore(loop.unit_values(), task.step, rtol) as units:
        trace = units.trajectory(round(task.stop_time / task.step))
    return positioning(trace, loop.n, loop.values["x_target"])


def long_job(task: Task) -> Positioning:
    # module-level, so that process pools and Dask can pickle it
    return long_run(task)


def chains_of(tasks: Sequence[Task], size: int) -> list[list[int]]:
    """Indices of `tasks` in chains (pam.regime.chains): equal but for n, in increasing
    n, cut into pieces of at most `size`. The runner does not enter: an orbit's units
    always run in process."""
    return chains([{**t.overrides, "n": t.loop.n, "step": t.step} for t in tasks], "n", size)
