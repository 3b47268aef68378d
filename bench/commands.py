"""The `pam` command as a user meets it, each run a fresh process: the 200-frequency x
2-model scan of `pam scan` (default and Adams, serial and on 2 workers, the pool's start
within the time) with a profile of where its serial time goes, and the start-up of
`pam --help` and `pam --version`."""

from __future__ import annotations

import sys
from pathlib import Path
from statistics import median

from bench.builds import BUILD, run_python, sh
from bench.report import Target, load, md_table
from bench.timing import side_by_side

SCAN_GOAL = 2.0
SCAN_SCRIPT = """
import sys, time, numpy as np
from pam.engine import Executor
from pam.regime import Settings
from pam.studies import scan
base, workers = {"solver": 2.0} if sys.argv[1] == "adams" else {}, int(sys.argv[2])
t0 = time.perf_counter()
r = scan(base, "n", np.linspace(5.0, 200.0, 200), Settings(engine="cffi"),
         Executor(workers=workers, progress=False))
dt = time.perf_counter() - t0
periodic = sum(p.a.periodic and p.b.periodic for p in r.points)
sim = sum(p.a.time + p.b.time for p in r.points)
bands = ", ".join(f"{lo:.1f}-{hi:.1f}" for lo, hi in r.bands())
div = ",".join(f"{p.divergence:.6g}" for p in r.points)
print(dt, periodic, sim, bands, div, sep=";")
"""
PROFILE_SCAN = """
import cProfile, pstats, numpy as np
from pam.engine import Executor
from pam.regime import Settings
from pam.studies import scan
prof = cProfile.Profile()
prof.runcall(scan, {}, "n", np.linspace(5.0, 200.0, 200), Settings(engine="cffi"),
             Executor(workers=1, progress=False))
st = pstats.Stats(prof).stats
total = sum(v[2] for v in st.values())
solver = sum(v[2] for k, v in st.items() if k[0].endswith("core.py") and k[2] == "advance")
print(total, solver)
"""


def scan_timing(reps: int) -> tuple[str, Target]:
    """Default settings and Adams (`--set solver=2`), serial and on 2 workers, each run
    in a fresh process as `pam scan` is (its process pool starts within the time, the
    interpreter's start and imports not: the child times the scan itself)."""
    names = {"default": "default (BDF)", "adams": "Adams (--set solver=2)"}
    configs = [(s, w) for s in names for w in (1, 2)]
    runs: dict[tuple[str, int], list[float]] = {c: [] for c in configs}
    info, divergence = {}, {}
    for _ in range(reps):
        for c in configs:
            out = run_python(SCAN_SCRIPT, c[0], str(c[1]))
            dt, periodic, sim, bands, div = out.strip().split(";")
            runs[c].append(float(dt))
            info[c] = (int(periodic), float(sim), bands)
            divergence[c[0]] = [float(x) for x in div.split(",")]
    rows = []
    for c, times in runs.items():
        moved = max(abs(a - b) for a, b in zip(divergence[c[0]], divergence["default"],
                                               strict=True))
        rows.append([names[c[0]], c[1], median(times), len(times), info[c][0],
                     info[c][1], info[c][2], f"{moved:.2f}"])
    total, solver = (float(x) for x in run_python(PROFILE_SCAN,
                                                 core_lib=BUILD / "libpamcore.so").split())
    text = md_table(["settings", "workers", "wall s (median)", "runs",
                     "points periodic (of 200)", "simulated s (both models)",
                     "undesirable bands Hz",
                     "max divergence change against the default, points of %"], rows)
    text += (f"\n\nSerial scan under cProfile: {100 * solver / total:.0f} % of its "
             f"{total:.1f} s inside the C core (core.Run.advance), the rest in Python. "
             f"Load average at the end: {load()}.")
    adams, figure = median(runs[("adams", 2)]), median(runs[("default", 2)])
    return text, Target("200-frequency x 2-model scan on 2 cores (defaults)", SCAN_GOAL,
                        figure, "s", higher_is_better=False,
                        detail=f"{adams:.3g} s with --set solver=2, " + (
                            "same bands" if info[("adams", 2)][2] == info[("default", 2)][2]
                            else "other bands"))


STARTUP_GOAL = 0.3


def cli_startup(reps: int) -> tuple[str, Target]:
    """`pam --help` and `pam --version` through the console script, each a fresh
    process as a user runs it: a subcommand's module, and the library under it, is
    imported only when that subcommand runs."""
    pam = Path(sys.executable).parent / "pam"
    runs = side_by_side({option: lambda o=option: sh([str(pam), o])
                         for option in ("--help", "--version")}, reps)
    rows = [[f"pam {option}", run.median, min(run.wall), max(run.wall), len(run.wall)]
            for option, run in runs.items()]
    slower = max(run.median for run in runs.values())
    return (md_table(["command", "wall s (median)", "min", "max", "runs"], rows),
            Target("`pam --help` and `pam --version` (the slower)", STARTUP_GOAL, slower, "s",
                   higher_is_better=False))
