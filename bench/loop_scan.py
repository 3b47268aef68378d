"""The closed-loop scan of 100 frequencies (`pam loop-scan --points 100`), both regimes
side by side in one run:

    nice .venv/bin/python -m bench.loop_scan [--points 100] [--container-points 8]

- periodic: the loops' orbits by shooting (pam.loop.periodic, the units in process) and
  the paper's algorithm by shooting;
- simulated, the units in process (--runner core): the whole 3 s experiment per run;
- simulated through the container FMU (the default runner, what any FMI tool does): on
  --container-points of the frequencies only, scaled to 100 (it takes minutes).
Each as the CPU seconds of its tasks in 2 warm worker processes, over 2 (the machine is
shared: that is what 2 cores of its own would take), and the wall time of the whole
scan on 2 fresh workers, as the command prints it. Target: <= 30 s on 2 cores. Where
missed, cProfile says where a converged-lines chain spends its time.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence

from bench.report import machine_summary, md_table
from bench.timing import cpu_seconds, profiled, timed, worker_pool
from pam.engine import Executor
from pam.loop import (
    FLOOR,
    LINES,
    MODELS,
    STEP,
    STOP_TIME,
    frequencies,
    loop_scan,
    run_point,
    scan_tasks,
)
from pam.loop import periodic as loop_periodic
from pam.regime import CHAIN_POINTS

TARGET = 30.0  # s on 2 cores


def _cpu(task: Callable, items: Sequence) -> float:
    """CPU seconds of the tasks in 2 warm workers."""
    with worker_pool() as pool:
        cpu_seconds(pool, task, [items[0]] * 2)  # imports, first runs
        return cpu_seconds(pool, task, items)


def _loop_runs(values: list[float], runner: str) -> tuple[Callable, list]:
    """The units of work loop_scan hands the executor: chains of orbits (`periodic`),
    or the runs of a runner."""
    tasks = scan_tasks({}, values, STOP_TIME, STEP, "core" if runner == "periodic" else runner)
    if runner == "periodic":
        links = loop_periodic.chains_of(tasks, CHAIN_POINTS)
        return loop_periodic.solve_chain, [
            loop_periodic.LoopChain(tuple(tasks[i] for i in link)) for link in links]
    return run_point, tasks


def _profile(values: list[float]) -> str:
    """cProfile of the converged lines' Model 1 chains, serial."""
    task, items = _loop_runs(values, "periodic")
    chosen = [c for c in items if c.tasks[0].overrides.get("N_L") == 32.0
              and "pam.model" not in c.tasks[0].overrides]
    return profiled(task, chosen, 10)


def _agreement(per: object, sim: object) -> str:
    """Vibrations of the periodic scan against the simulated one, where both runs are
    periodic and the vibration is above pam.loop.metrics' floor."""
    worst, count, verdicts = 0.0, 0, 0
    for line in LINES:
        for model in MODELS:
            for a, b in zip(per.points[line, model], sim.points[line, model], strict=True):
                if a.periodic and b.periodic and b.vibration > FLOOR:
                    worst = max(worst, abs(a.vibration / b.vibration - 1))
                    count += 1
        verdicts += sum(x == y for x, y in zip(per.undesirable(line), sim.undesirable(line),
                                               strict=True))
    flagged = sum(not p.periodic for pts in per.points.values() for p in pts)
    return (f"load vibration, periodic against simulated (3 s, rtol 1e-6), where both are "
            f"periodic and above {1e6 * FLOOR:g} um: largest difference "
            f"{100 * worst:.2f} % over {count} runs; the paper's verdicts equal at "
            f"{verdicts} of {len(per.values) * len(LINES)}; {flagged} orbits reported not "
            "periodic")


def section(points: int, container_points: int) -> tuple[list[str], float]:
    """The section's lines and the periodic scan's seconds on 2 cores."""
    values = frequencies(5.0, 200.0, points, STEP)
    rows, loops, scans = [], {}, {}
    for regime, runner in (("periodic", "periodic"), ("simulate", "core")):
        loops[regime] = _cpu(*_loop_runs(values, runner)) / 2
        scans[regime] = timed(lambda r=regime: loop_scan(
            {}, values, STOP_TIME, STEP, Executor(2, progress=False), regime=r,
            runner="core"), 1)
        label = "periodic" if regime == "periodic" else "simulated, units in process"
        rows.append([label, f"{loops[regime]:.1f} s", f"{scans[regime].median:.1f} s"])
    some = values[::max(1, len(values) // container_points)][:container_points]
    container = _cpu(*_loop_runs(some, "container")) / 2 * len(values) / len(some)
    rows.append([f"simulated, container FMU ({len(some)} frequencies, scaled)",
                 f"{container:.0f} s", "-"])
    lines = [f"{len(values)} frequencies 5-200 Hz (geometric, snapped to whole steps of "
             f"{STEP:g} s) x {len(LINES) * len(MODELS)} configurations; then the paper's "
             "algorithm at each Model 1 loop's duty", "",
             md_table(["regime", "loop runs, CPU / 2", "whole scan, 2 workers, wall"], rows),
             "", _agreement(scans["periodic"].last, scans["simulate"].last)]
    two_cores = scans["periodic"].median
    met = two_cores <= TARGET
    lines.append(f"target <= {TARGET:g} s on 2 cores for the whole scan: "
                 f"{'met' if met else 'MISSED'} ({two_cores:.1f} s wall on 2 workers; the "
                 f"loop orbits alone {loops['periodic']:.1f} s of CPU / 2)")
    if not met:
        lines += ["", "cProfile of the converged lines' Model 1 loop chains, serial "
                  "(tottime, top 10):", "", "```", _profile(values), "```"]
    return lines, two_cores


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m bench.loop_scan",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=100)
    parser.add_argument("--container-points", type=int, default=8)
    args = parser.parse_args()
    print(f"# python -m bench.loop_scan\n\n{machine_summary()}\n")
    lines, _ = section(args.points, args.container_points)
    print("\n".join(lines))
    print(f"\n{machine_summary()}")


if __name__ == "__main__":
    main()
