"""The periodic regime (Newton shooting) against the simulated one, in one run:

    nice .venv/bin/python -m bench.periodic [--reps 3] [--skip-n32] [--profile]

1. the method per state size (bench.periodic_methods): period integrations and
   milliseconds per point of a chain, dense Newton, Newton-Krylov and Anderson;
2. the 200-frequency x 2-model scan at the Fig. 4b geometry (square valve): serial, on
   2 local workers end to end (pool start included, as `pam scan` prints it) and on 2
   already started workers (the compute alone); target <= 0.5 s on 2 cores;
3. the same with converged lines N_L = N_0 = 32; target <= 20 s;
4. the closed-loop scan of 100 frequencies (bench.loop_scan); target <= 30 s.
Medians of --reps runs (the N = 32 scans run once each). With --profile, or where a
target is missed, cProfile of the periodic scan says where its time goes.
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bench.loop_scan import section as loop_section
from bench.periodic_methods import method_table
from bench.report import machine_summary, md_table
from bench.timing import Runs, cpu_seconds, profiled, timed, worker_pool
from pam.engine import Executor
from pam.regime import Chain, Job, Settings, chains, run_chain, run_job
from pam.studies import scan, scan_pairs

N_VALUES = [float(v) for v in np.linspace(5, 200, 200)]
SQUARE: dict[str, float] = {}
N32 = {"N_L": 32, "N_0": 32}


def _tasks(base: dict[str, float], regime: str) -> tuple[Callable, list]:
    """The units of work `pam scan` hands the executor for this regime."""
    settings = Settings(regime=regime)
    configs = list({repr(sorted(c.items())): c for pair in scan_pairs(base, "n", N_VALUES)
                    for c in pair}.values())
    if regime == "periodic":
        return run_chain, [Chain(tuple(configs[i] for i in link), settings)
                           for link in chains(configs, "n")]
    return run_job, [Job(c, settings) for c in configs]


def _warm_workers(task: Callable, items: list, reps: int) -> tuple[Runs, float]:
    """The tasks on 2 already started workers, reps rounds: the rounds' wall times, and
    the median over the rounds of the CPU seconds of the tasks."""
    spent: list[float] = []
    with worker_pool() as pool:
        list(pool.map(run_job, [Job({"n": 200.0}, Settings())] * 4))  # imports, first runs
        warm = timed(lambda: spent.append(cpu_seconds(pool, task, items)), reps)
    return warm, statistics.median(spent)


@dataclass
class _Regime:
    """One regime's scan: serial (None where not run), on 2 fresh workers end to end, on
    2 warm workers; its period integrations, simulated and CPU seconds."""

    serial: Runs | None
    pooled: Runs
    warm: Runs
    periods: int
    seconds: float
    cpu: float


def _count(points: list) -> tuple[int, float]:
    """Period integrations and simulated seconds over every run of a scan."""
    periods = sum(p.a.periods + p.b.periods for p in points)
    seconds = sum((p.a.periods + p.b.periods) / n for p, n in zip(points, N_VALUES,
                                                                    strict=True))
    return periods, seconds


def scan_section(title: str, base: dict[str, float], reps: int, target: float,
                 profile: bool, serial_too: bool = True) -> tuple[list[str], dict[str, float]]:
    """The table of one scan, both regimes; and the periodic one's figures. Without
    `serial_too` the serial column repeats the end-to-end one's result (a scan of the
    converged lines takes minutes)."""
    lines = [f"## {title}", ""]
    rows: dict[str, _Regime] = {}
    for regime in ("simulate", "periodic"):
        settings = Settings(regime=regime)
        pooled = timed(lambda s=settings: scan(base, "n", N_VALUES, s, Executor(
            2, progress=False)), reps)
        serial = timed(lambda s=settings: scan(base, "n", N_VALUES, s, Executor(
            1, progress=False)), reps) if serial_too else None
        warm, cpu = _warm_workers(*_tasks(base, regime), reps)
        rows[regime] = _Regime(serial, pooled, warm, *_count(pooled.last.points), cpu)
    lines.append(md_table(
        ["regime", "serial, wall", "2 workers, end to end, wall", "2 warm workers, wall",
         "CPU of the runs / 2", "period integrations", "simulated s"],
        [[regime, "not run" if r.serial is None else f"{r.serial.median:.2f} s",
          f"{r.pooled.median:.2f} s", f"{r.warm.median:.2f} s", f"{r.cpu / 2:.2f} s",
          r.periods, f"{r.seconds:.1f}"] for regime, r in rows.items()]))
    sim, per = rows["simulate"].pooled.last, rows["periodic"].pooled.last
    a = np.array([[p.a.amplitude, p.b.amplitude] for p in per.points])
    b = np.array([[p.a.amplitude, p.b.amplitude] for p in sim.points])
    same = sum(x == y for x, y in zip(per.undesirable, sim.undesirable, strict=True))
    for regime, r in rows.items():
        each = " / ".join(f"{t:.2f}" for t in r.pooled.wall)
        lines.append(f"{regime}, every end-to-end run: {each} s")
    lines.append(f"amplitudes, periodic against simulated: largest difference "
                 f"{100 * np.abs(a / b - 1).max():.2f} %; verdicts equal at {same} of "
                 f"{len(N_VALUES)} points; largest |multiplier| "
                 f"{max(p.a.multiplier for p in per.points):.3f} (Model 1), "
                 f"{max(p.b.multiplier for p in per.points):.3f} (Model 2)")
    periodic = rows["periodic"]
    two_cores = periodic.cpu / 2
    met = two_cores <= target
    lines.append(f"target <= {target:g} s on 2 cores (the runs' CPU seconds over 2): "
                 f"{'met' if met else 'MISSED'} ({two_cores:.2f} s; on 2 warm workers of "
                 f"this shared machine {periodic.warm.median:.2f} s wall, end to end with "
                 f"the pool's start {periodic.pooled.median:.2f} s)")
    if profile or not met:
        lines += ["", "cProfile of the periodic scan's chains, serial (tottime, top 12"
                  + ("; the first and the last chain of each model" if not serial_too else "")
                  + "):", "", "```", _profile(base, everything=serial_too), "```"]
    stats = {"periodic_cpu": periodic.cpu, "periodic_periods": periodic.periods,
             "two_cores": two_cores, "warm_wall": periodic.warm.median}
    return lines + [""], stats


def _profile(base: dict[str, float], everything: bool = True) -> str:
    task, items = _tasks(base, "periodic")
    if not everything:  # low and high frequencies of both models
        half = len(items) // 2
        items = [items[0], items[half - 1], items[half], items[-1]]
    return profiled(task, items, 12)


def regimes(reps: int, n32: bool = True) -> tuple[list[tuple[str, str]], list[tuple]]:
    """Both regimes side by side for the whole report (python -m bench): its sections
    (title, body) and, per target, (name, required s, measured s on 2 cores, detail)."""
    sections, targets = [], []
    scans = [("the 200-frequency x 2-model scan, Fig. 4b geometry, square valve", SQUARE,
              reps, 0.5, True)]
    if n32:
        scans.append(("the same scan with N_L = N_0 = 32", N32, 1, 20.0, False))
    for title, base, runs, goal, serial in scans:
        lines, stats = scan_section(title, base, runs, goal, False, serial_too=serial)
        sections.append((f"Periodic against simulated regime: {title}",
                         "\n".join(lines[2:]).strip()))
        targets.append((f"periodic regime, {title}", goal, stats["two_cores"],
                        f"CPU of the runs / 2; {stats['warm_wall']:.3g} s wall on 2 warm "
                        "workers"))
    lines, two_cores = loop_section(100, 8)
    sections.append(("Periodic against simulated regime: the closed-loop scan of 100 "
                     "frequencies", "\n".join(lines).strip()))
    targets.append(("periodic regime, the closed-loop scan of 100 frequencies (pam "
                    "loop-scan)", 30.0, two_cores, "wall on 2 workers, the whole scan"))
    return sections, targets


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m bench.periodic",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--reps", type=int, default=3)
    parser.add_argument("--skip-n32", action="store_true")
    parser.add_argument("--profile", action="store_true")
    args = parser.parse_args()
    print(f"# python -m bench.periodic\n\n{machine_summary()}\n")
    print("\n".join(method_table()))
    lines, stats = scan_section("The 200-frequency x 2-model scan, Fig. 4b geometry, "
                                "square valve", SQUARE, args.reps, 0.5, args.profile)
    print("\n".join(lines), flush=True)
    print("\n".join(loop_section(100, 8)[0]), flush=True)
    if not args.skip_n32:
        lines, _ = scan_section("The same scan with N_L = N_0 = 32", N32, 1, 20.0,
                                args.profile, serial_too=False)
        print("\n".join(lines))
    print(machine_summary())


if __name__ == "__main__":
    main()
