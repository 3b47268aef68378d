"""Regenerates the closed loop's scan by shooting and its section of docs/closed-loop.md:
`pam loop-scan --points 32 --regime periodic` into docs/figures/closed_loop_periodic/,
every one of its loops run for LONG seconds from rest (the units in process, at the
orbits' tolerance) as the reference, and the comparison with both and with the
simulated scan of section 5 (docs/figures/closed_loop/loop_scan.csv).

    nice .venv/bin/python scripts/make_loop_orbit_docs.py [--workers 2] [--render-only]

A few minutes on two cores.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))
sys.path.insert(0, str(REPO / "scripts"))

import doc_blocks  # noqa: E402

from pam.cli import main as pam  # noqa: E402
from pam.engine import Executor, map_ordered  # noqa: E402
from pam.loop import (  # noqa: E402
    FLOOR,
    LINES,
    MODELS,
    RTOL,
    STEP,
    TRANSIENT,
    Task,
    long_job,
    scan_configs,
)
from pam.studies import write_columns  # noqa: E402

OUT = REPO / "docs" / "figures" / "closed_loop_periodic"
SIMULATED = REPO / "docs" / "figures" / "closed_loop" / "loop_scan.csv"
DOC = REPO / "docs" / "closed-loop.md"
LONG = 10.0  # s
TAGS = {(line, model): f"{line.replace('-', '_')}_m{model[-1]}" for line in LINES
        for model in MODELS}


def _read(path: Path) -> np.ndarray:
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding=None)


def measure(where: Executor) -> None:
    began = time.perf_counter()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        pam(["loop-scan", "--points", "32", "--regime", "periodic", "--no-progress",
             "--workers", str(where.workers), "--out", str(OUT)])
    wall = time.perf_counter() - began
    values = _read(OUT / "loop_scan.csv")["n"]
    tasks = [Task({**config, "n": float(n)}, LONG, STEP, "core")
             for _, _, config in scan_configs() for n in values]
    began = time.perf_counter()
    runs = map_ordered(long_job, tasks, where, "long runs")
    long_wall = time.perf_counter() - began
    columns: dict[str, object] = {"n": values}
    for i, key in enumerate(scan_configs()):
        part = runs[i * len(values):(i + 1) * len(values)]
        tag = TAGS[key[:2]]
        columns[f"{tag}_vibration"] = [p.vibration for p in part]
        columns[f"{tag}_x_inf"] = [p.x_inf for p in part]
        columns[f"{tag}_periodic"] = [float(p.periodic) for p in part]
    write_columns(OUT / "long_runs.csv", columns, fmt="%.17g")
    (OUT / "results.json").write_text(json.dumps(
        {"scan_wall_s": wall, "long_wall_s": long_wall, "workers": where.workers,
         "printed": printed.getvalue().replace(str(REPO) + "/", "").splitlines()},
        indent=1))


def _pct(a: float, b: float) -> str:
    return f"{100 * (a / b - 1):+.2f} %"


def render() -> str:
    orbit, long, simulated = _read(OUT / "loop_scan.csv"), _read(OUT / "long_runs.csv"), \
        _read(SIMULATED)
    results = json.loads((OUT / "results.json").read_text())
    for other, name in ((long, "long_runs.csv"), (simulated, "section 5's loop_scan.csv")):
        if not np.array_equal(other["n"], orbit["n"]):
            raise SystemExit(f"{name} is not on the frequencies of loop_scan.csv: run again")
    header = ("| n, Hz | " + " | ".join(f"{line} {model}: V, um (against {LONG:g} s)"
                                        for line in LINES for model in MODELS)
              + " | largest multiplier | flagged as in section 5 |")
    lines = [header, "|" + "---|" * (2 + len(TAGS) + 1)]
    worst, count, flagged_off, notes = 0.0, 0, 0, 0
    for i, n in enumerate(orbit["n"]):
        cells, mult = [], 0.0
        for tag in TAGS.values():
            v, ref = orbit[f"{tag}_vibration"][i], long[f"{tag}_vibration"][i]
            ok = orbit[f"{tag}_periodic"][i] == 1 and long[f"{tag}_periodic"][i] == 1
            mult = float(np.nanmax([mult, orbit[f"{tag}_multiplier"][i]]))
            if ok and ref > FLOOR:
                worst, count = max(worst, abs(v / ref - 1)), count + 1
            notes += orbit[f"{tag}_periodic"][i] != 1
            mark = "" if orbit[f"{tag}_periodic"][i] == 1 else " (not periodic)"
            cells.append(f"{1e6 * v:.4g} ({_pct(v, ref)}){mark}")
        same = all(orbit[f"{line.replace('-', '_')}_undesirable"][i]
                   == simulated[f"{line.replace('-', '_')}_undesirable"][i] for line in LINES)
        flagged_off += not same
        lines.append(f"| {n:.4g} | " + " | ".join(cells) + f" | {mult:.3f} | "
                     f"{'yes' if same else 'no'} |")
    summary = results["printed"]
    text = [
        "## 10. The positioning point by shooting: `pam loop-scan --regime periodic`", "",
        "The scan of section 5 again, each loop's positioning point now the periodic orbit "
        "of the loop's PWM period map (pam.loop.period_map: pam.fmu's, muscle.fmu's and "
        "controller.fmu's units stepped in one process by the runners' scheme, which "
        "gives fmpy's SSP support's numbers to the bit), solved for by shooting from "
        f"{TRANSIENT:g} s simulated from rest or from the neighbouring frequency's orbit, "
        "and the "
        "paper's algorithm by shooting too (docs/periodic.md). Each vibration is set "
        f"against the same loop run for {LONG:g} s from rest at the same tolerance "
        f"(rtol {RTOL:g}, the orbits'; at the FMUs' default 1e-6 the lift's integration "
        "noise is 1e-6 of it, 70 nm, a per cent of the smallest vibrations), in "
        "brackets; `docs/figures/closed_loop_periodic/` holds the CSVs "
        "(loop_scan.csv with the residual and the largest Floquet multiplier of every "
        "run, long_runs.csv).", "",
        f"- {summary[0]}" if summary else "",
        f"- Wall times on {results['workers']} workers of the shared machine: the scan "
        f"{results['scan_wall_s']:.0f} s (section 5 states its simulated scan's through the "
        f"container FMU), the {LONG:g} s reference runs {results['long_wall_s']:.0f} s.",
        f"- Vibrations against the {LONG:g} s runs, where both are periodic and the "
        f"vibration is above pam.loop.metrics' {1e6 * FLOOR:g} um floor: largest "
        f"difference {100 * worst:.2f} % over {count} runs. {notes} orbits are reported "
        "not periodic (the reason is in the run's note: an unstable orbit or none found).",
        f"- The paper's algorithm by shooting flags as the simulated one does at "
        f"{len(orbit['n']) - flagged_off} of {len(orbit['n'])} frequencies.", "",
        *lines, ""]
    return "\n".join(line for line in text if line is not None)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--render-only", action="store_true")
    args = parser.parse_args()
    if not args.render_only:
        OUT.mkdir(parents=True, exist_ok=True)
        measure(Executor(args.workers, progress=False))
    doc_blocks.write(DOC, "loop-orbits", "scripts/make_loop_orbit_docs.py", render())


if __name__ == "__main__":
    main()
