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
import re
import shutil
import sys
from pathlib import Path

from bench import calibration, sensitivities
from bench.builds import ROOT, WORK, build_master, cmake_variant, stale_build
from bench.commands import cli_startup, scan_timing
from bench.core_runs import ADAMS, BDF, References
from bench.engines import engine_table, memory
from bench.instructions import case, profiles
from bench.one_cell import headline, paper_cases, scipy_ladder, solver_study
from bench.periodic import regimes as periodic_regimes
from bench.physics_options import option_costs
from bench.report import Target, load, report
from bench.segmented_lines import fastest_modes, segment_study
from bench.solver_studies import band_dense, failure_study, regularisation
from bench.wine import wine_comparison


def main() -> None:
    ap = argparse.ArgumentParser(prog="python -m bench", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats (noisier)")
    ap.add_argument("--write", type=Path, metavar="MD",
                    help="replace what follows the marker line in MD (docs/performance.md) "
                         "with the report, keeping the notes above it")
    ap.add_argument("--skip", nargs="*", default=[],
                    help="sections to skip: solvers cases main memory segments options modes "
                         "scan periodic wine profile band failures reg startup calibration "
                         "sensitivities")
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
    if "calibration" not in skip:
        found_sections, found = calibration.section(1 if args.quick else 3)
        sections += found_sections
        targets += found
    if "sensitivities" not in skip:
        sections.append(("The fit's Jacobian: finite differences against CVODES's forward "
                         "sensitivities", sensitivities.section(2 if args.quick else 5)))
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


if __name__ == "__main__":
    main()
