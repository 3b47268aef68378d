"""Calibration as a user meets it, each command a fresh process: `pam fit` of 3 parameters
(zeta, d1 and the sensor's offset) to 2 s of p2 at 1 kHz from a synthetic rig, serial and
on 2 workers, at the fits' tolerance and at 1e-8; and the 200-frequency x 64-sample
uncertainty scan of the one-cell models (`pam scan --regime periodic --uncertainty`).
The tolerance's other side, the finite differences' noise on an exactly confounded pair
of columns (d and zeta), comes from bench.sensitivities' helpers. A section of the
report, or on its own:

    .venv/bin/python -m bench.calibration [--reps 3]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

from bench.builds import sh
from bench.report import Target, load, machine_summary, md_table, targets_table
from bench.sensitivities import PAIR, differences, plant, unexplained
from bench.timing import side_by_side
from pam import calibration as cal

FIT_GOAL, SCAN_GOAL = 30.0, 60.0  # s on 2 cores
TRUTH = {"zeta": 27.0, "d1": 0.0068}  # the rig: values no test uses
FREE = ("zeta", "d1", "p2.offset")
LOOSE = 1e-8
SAMPLES, POINTS = 64, 200


def _pam(*args: str) -> list[str]:
    return [str(Path(sys.executable).parent / "pam"), *args]


def _rig(folder: Path) -> Path:
    sets = [a for k, v in TRUTH.items() for a in ("--set", f"{k}={v!r}")]
    sh(_pam("rig", *sets, "--command", "duty=0:0.5,1:0.7", "--seed", "11",
            "--out", str(folder / "rig")))
    return folder / "rig" / "rig.csv"


def _fit_args(data: Path, out: Path, workers: int, rtol: float) -> list[str]:
    free = [a for name in FREE for a in ("--free", name)]
    return _pam("fit", str(data), *free, "--workers", str(workers), "--rtol", repr(rtol),
                "--out", str(out))


def fits(reps: int) -> tuple[str, Target, Path]:
    """The three fit configurations side by side; the 2-worker fit's fit.json stays for
    the scan (in a folder the caller removes)."""
    folder = Path(tempfile.mkdtemp(prefix="pam-bench-fit-"))
    data = _rig(folder)
    configs = {(1, cal.RTOL): "serial", (2, cal.RTOL): "2 workers",
               (2, LOOSE): "2 workers, rtol 1e-8"}
    outs = {c: folder / f"fit-{c[0]}-{c[1]:g}" for c in configs}
    runs = side_by_side({c: lambda c=c: sh(_fit_args(data, outs[c], *c)) for c in configs},
                        reps)
    records = {c: json.loads((outs[c] / "fit.json").read_text()) for c in configs}
    tight = records[(2, cal.RTOL)]
    rows = []
    for c, label in configs.items():
        rec = records[c]
        moved = max(abs(rec["estimates"][k] - tight["estimates"][k]) / tight["stderr"][k]
                    for k in FREE)
        rows.append([label, f"{c[1]:g}", runs[c].median, min(runs[c].wall), len(runs[c].wall),
                     rec["nfev"], rec["converged"],
                     ", ".join(f"{k} {rec['estimates'][k]:.5g}" for k in FREE),
                     f"{moved:.2g}"])
    text = md_table(["fit", "rtol", "wall s (median)", "min", "runs", "evaluations",
                     "converged", "estimates",
                     "max |estimate - 2-worker rtol 1e-10's| / its standard error"], rows)
    cost = runs[(2, cal.RTOL)].median / runs[(2, LOOSE)].median
    text += (f"\n\nThe rig: `pam rig` with {', '.join(f'{k} = {v:g}' for k, v in TRUTH.items())},"
             " duty 0.5 stepped to 0.7 at 1 s, 2 s at 1 kHz, noise 1 kPa and the default "
             f"offset. rtol {cal.RTOL:g} over rtol {LOOSE:g}, wall: {cost:.2f}. "
             f"Load average at the end: {load()}.")
    target = Target("`pam fit`, 3 parameters, 2 s at 1 kHz, 2 workers", FIT_GOAL,
                    runs[(2, cal.RTOL)].median, "s", higher_is_better=False,
                    detail=f"serial {runs[(1, cal.RTOL)].median:.3g} s")
    return text, target, outs[(2, cal.RTOL)] / "fit.json"


def confounded_floor() -> str:
    """What the tolerance buys: the part of the d column that the zeta column does not
    explain (exactly 0, they enter only as d^2/sqrt(zeta)), by the fit's differences."""
    free_names = list(PAIR)
    x = np.array(list(PAIR.values()))
    rows = []
    for rtol in (LOOSE, 1e-9, cal.RTOL):
        open_loop = plant({"model": 1}, rtol)
        free = cal.resolve(free_names, (open_loop.start, open_loop.limits), ("p2",))
        rows.append([f"{rtol:g}", f"{unexplained(differences(open_loop, free, x, 2)):.2g}"])
    return md_table(["rtol", "d's column unexplained by zeta's (relative; independence "
                     f"threshold {cal.COLLINEAR:g})"], rows)


def uncertainty_scan(fit_json: Path, reps: int) -> tuple[str, Target]:
    """`pam scan --regime periodic --uncertainty` over 200 frequencies x 64 samples."""
    out = fit_json.parent.parent / "scan"
    args = _pam("scan", "--regime", "periodic", "--uncertainty", str(fit_json), "--samples",
                str(SAMPLES), "--from", "5", "--to", "200", "--points", str(POINTS),
                "--workers", "2", "--no-progress", "--out", str(out))
    run = side_by_side({"scan": lambda: sh(args)}, reps)["scan"]
    header = (out / "scan.csv").read_text().splitlines()[0]
    text = md_table(["command", "wall s (median)", "min", "max", "runs"],
                    [[f"`pam scan --regime periodic --uncertainty fit.json --samples {SAMPLES}"
                      f" --points {POINTS} --workers 2`", run.median, min(run.wall),
                      max(run.wall), len(run.wall)]])
    text += (f"\n\n{POINTS} x ({SAMPLES} + 1) parameter sets x 2 models; scan.csv's columns: "
             f"{header}. Load average at the end: {load()}.")
    return text, Target(f"{POINTS}-frequency x {SAMPLES}-sample uncertainty scan, one-cell "
                        "models, 2 workers", SCAN_GOAL, run.median, "s",
                        higher_is_better=False)


def section(reps: int) -> tuple[list[tuple[str, str]], list[Target]]:
    fit_text, fit_target, fit_json = fits(reps)
    try:
        scan_text, scan_target = uncertainty_scan(fit_json, max(1, reps // 2))
    finally:
        shutil.rmtree(fit_json.parent.parent, ignore_errors=True)
    return ([("Target: `pam fit` of 3 parameters to 2 s at 1 kHz", fit_text),
             ("What the fits' tolerance buys (Model 1, d and zeta, 2 s at 1 kHz)",
              confounded_floor()),
             ("Target: the uncertainty scan, 200 frequencies x 64 samples", scan_text)],
            [fit_target, scan_target])


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m bench.calibration",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--reps", type=int, default=3)
    args = parser.parse_args()
    print(f"# python -m bench.calibration\n\n{machine_summary()}\n")
    sections, targets = section(args.reps)
    for title, text in sections:
        print(f"## {title}\n\n{text}\n")
    print(targets_table(targets))
    print(f"\n{machine_summary()}")


if __name__ == "__main__":
    main()
