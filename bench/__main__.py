"""The performance benchmark of pam.fmu: prints a Markdown report.

Not a test, and CI does not run it. After the README's setup command (which builds
build/pam.fmu, build/libpamcore.so, build/fmi_script and build/win64/):

    .venv/bin/python -m bench --write docs/performance.md    # about 15 minutes
    .venv/bin/python -m bench --quick                         # fewer repeats

from the repository's root (bench/ is a package there, as python/pam is one).

Everything in one run, side by side: the scipy reference, the C core through cffi,
pam.fmu through fmpy and through the minimal C master of bench/c_master.c (built here
with the system's cc against the FMI headers and two of pam's), the win64 binary under
wine, the 200-frequency x 2-model scan of `pam scan`, instruction profiles from callgrind, and
the solver studies behind the defaults. Core variants (band/dense threshold, step
trace) are the project's CMake build with an extra -D, each in a build-bench-NAME tree.
Times are medians of repeated runs (wall clock); errors are max |p2 - p2_ref| over the
1 ms output grid, against a tight reference: scipy LSODA at rtol 1e-10 for N = 1, the
C core itself at rtol 1e-10 for segmented lines.
"""

from __future__ import annotations

import argparse
import io
import os
import re
import shutil
import statistics
import sys
import time
from pathlib import Path

from bench.engines import engine_table, memory, wine_comparison
from bench.instructions import case, profiles
from bench.one_cell import headline, paper_cases, scipy_ladder, solver_study
from bench.periodic import regimes as periodic_regimes
from bench.physics_options import option_costs
from bench.segmented_lines import fastest_modes, segment_study
from bench.solver_studies import band_dense, failure_study, regularisation
from bench.toolkit import (
    ADAMS,
    BDF,
    BUILD,
    MARKER,
    ROOT,
    WORK,
    References,
    Target,
    build_master,
    cmake_variant,
    load,
    machine,
    md_table,
    run_core_lib,
    sh,
    stale_build,
)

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
    in a fresh process as `pam scan` is (its process pool starts within the time)."""
    names = {"default": "default (BDF)", "adams": "Adams (--set solver=2)"}
    configs = [(s, w) for s in names for w in (1, 2)]
    runs: dict[tuple[str, int], list[float]] = {c: [] for c in configs}
    info, divergence = {}, {}
    for _ in range(reps):
        for c in configs:
            out = sh([sys.executable, "-c", SCAN_SCRIPT, c[0], str(c[1])],
                     env=dict(os.environ, PYTHONPATH=str(ROOT / "python")))
            dt, periodic, sim, bands, div = out.strip().split(";")
            runs[c].append(float(dt))
            info[c] = (int(periodic), float(sim), bands)
            divergence[c[0]] = [float(x) for x in div.split(",")]
    rows = []
    for c, times in runs.items():
        moved = max(abs(a - b) for a, b in zip(divergence[c[0]], divergence["default"],
                                               strict=True))
        rows.append([names[c[0]], c[1], statistics.median(times), len(times), info[c][0],
                     info[c][1], info[c][2], f"{moved:.2f}"])
    total, solver = (float(x) for x in run_core_lib(BUILD / "libpamcore.so",
                                                   PROFILE_SCAN).split())
    text = md_table(["settings", "workers", "wall s (median)", "runs",
                     "points periodic (of 200)", "simulated s (both models)",
                     "undesirable bands Hz",
                     "max divergence change against the default, points of %"], rows)
    text += (f"\n\nSerial scan under cProfile: {100 * solver / total:.0f} % of its "
             f"{total:.1f} s inside the C core (core.Run.advance), the rest in Python. "
             f"Load average at the end: {load()}.")
    adams = statistics.median(runs[("adams", 2)])
    figure = statistics.median(runs[("default", 2)])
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
    runs: dict[str, list[float]] = {"--help": [], "--version": []}
    for _ in range(reps):
        for option, times in runs.items():
            began = time.perf_counter()
            sh([str(pam), option])
            times.append(time.perf_counter() - began)
    rows = [[f"pam {option}", statistics.median(times), min(times), max(times), len(times)]
            for option, times in runs.items()]
    slower = max(statistics.median(times) for times in runs.values())
    return (md_table(["command", "wall s (median)", "min", "max", "runs"], rows),
            Target("`pam --help` and `pam --version` (the slower)", STARTUP_GOAL, slower, "s",
                   higher_is_better=False))


def main() -> None:
    ap = argparse.ArgumentParser(prog="python -m bench", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats (noisier)")
    ap.add_argument("--write", type=Path, metavar="MD",
                    help="replace what follows the marker line in MD (docs/performance.md) "
                         "with the report, keeping the notes above it")
    ap.add_argument("--skip", nargs="*", default=[],
                    help="sections to skip: solvers cases main memory segments options modes "
                         "scan periodic wine profile band failures reg startup")
    args = ap.parse_args()
    stale = stale_build()
    if stale:
        sys.exit("build/ is missing or older than these sources, run `cmake --build build`: "
                 + ", ".join(stale))
    reps = 3 if args.quick else 7
    guid = re.search(r'guid="([^"]+)"', (ROOT / "modelDescription.xml").read_text()).group(1)
    master = build_master()
    trace_lib = cmake_variant("trace", "-DPAM_STEP_TRACE")
    refs = References()
    start_load = load()
    sections, targets, notes = [], [], []
    best = {"solver": ADAMS, "max_order": 3, "rtol": 3e-6}
    seg_best = {"solver": ADAMS, "max_order": 5, "rtol": 7e-5}
    skip = set(args.skip)
    if "solvers" not in skip:
        text, study = solver_study(refs, reps)
        head, found = headline(study, scipy_ladder(refs, max(1, reps // 3)))
        targets += found
        if study["best"]:
            best = dict(zip(("solver", "max_order", "rtol"), study["best"][1:], strict=True))
        sections += [("Target: the core at <= 50 Pa (Fig. 4b, Model 1), against scipy", head),
                     ("Method, order and tolerance (Fig. 4b, Model 1, 1 s, 1 ms outputs)", text)]
    if "main" not in skip:
        text, target = engine_table(refs, reps, master, guid)
        targets.append(target)
        sections.append(("Every engine at the FMU's defaults (rtol 1e-6)", text))
    if "segments" not in skip:
        text, target, found32 = segment_study(refs, max(3, reps - 2))
        targets.append(target)
        seg_best = found32 or seg_best
        sections.append(("Target: Model 1 with N_L = N_0 = 32 within 500 Pa", text))
    if "options" not in skip:
        sections.append(("What each physics option costs (N = 32)",
                         option_costs(max(3, reps - 4))))
    if "modes" not in skip:
        sections.append(("What the line's fastest modes need (N_L = N_0 = 32, default run)",
                         fastest_modes(trace_lib)))
    if "scan" not in skip:
        text, target = scan_timing(1 if args.quick else 3)
        targets.append(target)
        sections.append(("Target: the 200-frequency x 2-model scan (5-200 Hz, cffi engine)",
                         text))
    if "startup" not in skip:
        text, target = cli_startup(max(10, reps))
        targets.append(target)
        sections.append(("Target: `pam --help` and `pam --version` (console script)", text))
    if "periodic" not in skip:
        found_sections, found = periodic_regimes(1 if args.quick else 3)
        sections += found_sections
        targets += [Target(name, goal, figure, "s", higher_is_better=False, detail=detail)
                    for name, goal, figure, detail in found]
    if "wine" not in skip:
        text, ratios = wine_comparison(guid, 3 if args.quick else 5)
        notes.append(f"win64 under wine against linux64, net of start-up (no target, a "
                     f"ratio): {ratios}.")
        sections.append(("win64 under wine against linux64 (fmi_script, same call scripts)",
                         text))
    if "profile" not in skip:
        cases = [case("FMU default", 1, 1, 1, 1.0, BDF, 5, 1e-6),
                 case("N = 1 at <= 50 Pa", 1, 1, 1, 1.0, best["solver"], best["max_order"],
                      best["rtol"]),
                 case("N = 32 default", 1, 2, 32, 0.1, BDF, 5, 1e-6),
                 case("N = 32 at <= 500 Pa", 1, 2, 32, 0.1, seg_best["solver"],
                      seg_best["max_order"], seg_best["rtol"])]
        sections.append(("Where the instructions go (callgrind, Model 1, square for N = 1, "
                         "sine for N = 32)", profiles(master, cases)))
    if "cases" not in skip:
        sections.append(("The candidate defaults on every paper case", paper_cases(refs, 3)))
    if "memory" not in skip:
        sections.append(("Peak memory of one FMU instance (C master)", memory(master, guid)))
    if "band" not in skip:
        sections.append(("Band against dense LU (Model 1, sine, N_L = N_0 = N, BDF, rtol 1e-6)",
                         band_dense(3)))
    if "failures" not in skip:
        sections.append(("Where the error-test failures are (Fig. 4b, Model 1, rtol 1e-6, 1 s)",
                         failure_study(trace_lib)))
    if "reg" not in skip:
        sections.append(("The orifice regularisation width (Model 1, 0.5 s)", regularisation()))
    report(args.write, reps, start_load, targets, notes, sections)
    shutil.rmtree(WORK, ignore_errors=True)


def report(write: Path | None, reps: int, start_load: str, targets: list[Target],
           notes: list[str], sections: list[tuple[str, str]]) -> None:
    out = io.StringIO()
    out.write("# The latest run\n\nProduced by `python -m bench`; every figure below comes from "
              "one run of it, side by side on this machine:\n\n")
    out.write("\n".join(machine()) + "\n")
    out.write(f"- load average: {start_load} at the start, {load()} at the end\n\n"
              f"Repeats per timing: {reps} (median) unless a table says otherwise. The "
              "machine is shared and noisy: read the ratios measured within this run.\n\n")
    out.write("## Targets\n\n" + md_table(
        ["target", "required", "measured", "ratio (>= 1 met)", "verdict",
         "load (1 min) when measured", "setting, notes"],
        [t.row() for t in targets]) + "\n\n" + "".join(f"{n}\n\n" for n in notes))
    for title, body in sections:
        out.write(f"## {title}\n\n{body}\n\n")
    text = out.getvalue().rstrip() + "\n"
    if not write:
        print(text, end="")
        return
    old = write.read_text() if write.exists() else ""
    notes = old.split(MARKER)[0] if MARKER in old else old
    write.write_text(notes.rstrip() + "\n\n" + MARKER + "\n\n" + text)
    print(f"wrote {write}")


if __name__ == "__main__":
    main()
