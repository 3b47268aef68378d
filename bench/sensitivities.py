"""The Jacobian of a fit: the finite differences `pam fit` uses (central differences of
core runs, in parallel threads) against CVODES's forward sensitivities
(bench/sensitivities.c), side by side in one run:

    .venv/bin/python -m bench.sensitivities [--reps 5]

after `bash scripts/sundials.sh cvodes` (scripts/setup.sh runs it) and a configure of
build/, which then has the program pam_sensitivities.

The experiments are the calibration tests' synthetic rigs: Model 1 with zeta and d1
free, Model 2 with an ISO 6358 inlet and C_1, b_1 free, each at the test's truth, duty
0.5 stepped to 0.7 at 1 s, p2 at 1 kHz for 2 s, at the fits' tolerance. Timed, median of
--reps rounds, each round running every method once: (a) one plain run, as the fit's
plant runs it (and the core and CVODES without sensitivities, in C); (b) the Jacobian as
pam.calibration's Objective computes it (relative step DIFF_STEP, two runs per
parameter), serially and on 2 threads; (c) one CVODES run with the sensitivities, each
corrector (and, as a comparison, the staggered one with the sensitivities outside
CVODES's error test, which (c) keeps them in). Accuracy: every column against CVODES at
rtol 1e-12, itself checked against the other corrector and against Richardson-
extrapolated central differences of core runs at 1e-12; and the floor of the fit's
identifiability test, the part of the d column that the zeta column does not explain
(they enter only as d^2/sqrt(zeta): exactly 0).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import subprocess
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from statistics import median

import numpy as np

from bench.builds import BUILD, sh
from bench.report import machine_summary, md_table
from bench.timing import side_by_side
from pam import calibration as cal

PROGRAM = BUILD / "bench" / "pam_sensitivities"
END, RATE = 2.0, 1e3  # s, Hz: as the synthetic rigs sample
TIME = np.arange(round(END * RATE) + 1) / RATE
STEP_AT, DUTY = 1.0, (0.5, 0.7)
REFERENCE_RTOL = 1e-12
CORRECTORS = ("simultaneous", "staggered")
UNCHECKED = "unchecked"  # staggered, the sensitivities outside the error test
C_METHODS = ("core", "plain", *CORRECTORS, UNCHECKED)
PAIR = {"zeta": 30.0, "d": 0.008}  # the supply orifice: only d^2/sqrt(zeta) matters


@dataclass(frozen=True)
class Case:
    base: Mapping[str, float]  # the plant's fixed values
    truth: Mapping[str, float]  # the free parameters at the test's truth
    others: Mapping[str, float] = field(default_factory=dict)  # fixed in the pair's runs


CASES = {
    "Model 1, zeta and d1": Case({"model": 1}, {"zeta": 30.0, "d1": 0.007}, {"d1": 0.007}),
    "Model 2 (ISO inlet), C_1 and b_1": Case({"model": 2, "orifice_1": 2},
                                            {"C_1": 2.5e-8, "b_1": 0.35},
                                            {"C_1": 2.5e-8, "b_1": 0.35}),
}


def program() -> Path:
    """pam_sensitivities, built in build/ (CMake defines it where CVODES is installed)."""
    try:
        sh(["cmake", "--build", str(BUILD), "--target", "pam_sensitivities"])
    except subprocess.CalledProcessError as err:
        raise SystemExit("pam_sensitivities does not build: run `bash scripts/sundials.sh "
                         "cvodes` and `cmake -S . -B build`\n" + err.stdout[-2000:]) from err
    return PROGRAM


def plant(base: Mapping[str, float], rtol: float = cal.RTOL) -> cal.OpenLoop:
    duty = np.where(TIME < STEP_AT, *DUTY)
    return cal.OpenLoop(dict(base), cal.changes(TIME, {"duty": duty}), rtol=rtol)


def differences(open_loop: cal.OpenLoop, free: Sequence[cal.Free], x: np.ndarray,
                workers: int, step: float = cal.DIFF_STEP) -> np.ndarray:
    """dp2/dx by pam.calibration's scheme: a central difference per parameter of relative
    step `step` (of max(|x|, its scale/1000)), clipped to its bounds, the 2 runs per
    parameter in `workers` threads."""
    probes = []
    for j, f in enumerate(free):
        h = step * max(abs(x[j]), f.scale * 1e-3)
        up, down = x.copy(), x.copy()
        up[j], down[j] = min(x[j] + h, f.hi), max(x[j] - h, f.lo)
        probes += [up, down]

    def p2(values: np.ndarray) -> np.ndarray:
        return open_loop.simulate({f.name: float(v) for f, v in zip(free, values, strict=True)},
                                  TIME)["p2"]

    with cf.ThreadPoolExecutor(max_workers=workers) as pool:
        runs = list(pool.map(p2, probes))
    return np.column_stack([(runs[2 * j] - runs[2 * j + 1]) /
                            (probes[2 * j][j] - probes[2 * j + 1][j])
                            for j in range(len(free))])


def richardson(open_loop: cal.OpenLoop, free: Sequence[cal.Free], x: np.ndarray
               ) -> np.ndarray:
    """Central differences at steps h and 2h, their h^2 terms cancelled."""
    fine = differences(open_loop, free, x, 2)
    coarse = differences(open_loop, free, x, 2, 2 * cal.DIFF_STEP)
    return (4.0 * fine - coarse) / 3.0


def run_program(exe: Path, base: Mapping[str, float], free: Mapping[str, float],
                rtol: float, methods: Sequence[str], folder: Path
                ) -> tuple[list[dict[str, float]], dict[str, np.ndarray]]:
    """One call of pam_sensitivities, one round: each method's figures, and its rows (t,
    p2, dp2/dNAME...)."""
    args = [str(exe), f"rtol={rtol!r}", f"T={END!r}", f"rate={RATE!r}",
            f"at={STEP_AT!r}:duty={DUTY[1]!r}", f"out={folder / 'run'}"]
    args += [f"p.{name}={value!r}" for name, value in base.items()]
    args += [f"free.{name}={value!r}" for name, value in free.items()]
    args += [f"method={m}" for m in methods]
    figures = [{k: float(v) if k != "method" else v for k, v in
                (item.split("=") for item in line.split())}
               for line in sh(args).splitlines()]
    rows = {m: np.loadtxt(folder / f"run-{m}.txt", ndmin=2) for m in methods}
    return figures, rows


def relative_error(columns: np.ndarray, reference: np.ndarray) -> np.ndarray:
    return np.linalg.norm(columns - reference, axis=0) / np.linalg.norm(reference, axis=0)


def unexplained(columns: np.ndarray) -> float:
    """The part of the second unit column the first does not explain: for two columns,
    what pam.calibration's identifiability test measures of either."""
    a, b = (c / np.linalg.norm(c) for c in columns.T)
    return float(np.linalg.norm(b - (a @ b) * a))


def _resolve(open_loop: cal.OpenLoop, names: Sequence[str]) -> tuple[cal.Free, ...]:
    return cal.resolve(names, (open_loop.start, open_loop.limits), ("p2",))


def timing(exe: Path, case: Case, reps: int, folder: Path
           ) -> tuple[list[list[object]], str, dict[str, np.ndarray]]:
    """The timing rows of a case, the ratio of (b) on 2 threads to the faster (c) on 2
    idle cores, and the last columns of (b) and (c)."""
    open_loop = plant(case.base)
    free = _resolve(open_loop, list(case.truth))
    x = np.array(list(case.truth.values()))
    calls = {"fit plant": lambda: open_loop.simulate(dict(case.truth), TIME)["p2"],
             "serial": lambda: differences(open_loop, free, x, 1),
             "threads": lambda: differences(open_loop, free, x, 2)}
    seconds: dict[str, list[tuple[float, float]]] = {k: [] for k in (*calls, *C_METHODS)}
    counts: dict[str, dict[str, float]] = {}
    last: dict[str, np.ndarray] = {}
    for _ in range(reps):
        for key, runs in side_by_side(calls, 1).items():
            seconds[key].append((runs.wall[0], runs.cpu[0]))
            last[key] = runs.last
        figures, rows = run_program(exe, case.base, case.truth, cal.RTOL, C_METHODS, folder)
        for fig in figures:
            seconds[str(fig["method"])].append((fig["wall"], fig["cpu"]))
            counts[str(fig["method"])] = fig
        last.update({m: rows[m][:, 2:] for m in (*CORRECTORS, UNCHECKED)})
    wall = {k: median(w for w, _ in v) for k, v in seconds.items()}
    cpu = {k: median(c for _, c in v) for k, v in seconds.items()}
    best = min(CORRECTORS, key=wall.__getitem__)
    runs_of_b = f"{2 * len(free)} x {int(counts['core']['steps'])}"
    labels = {"fit plant": ("(a) one plain run: the fit's plant (Python, cffi core)",
                            str(int(counts["core"]["steps"]))),
              "core": ("(a) the same run, the core in C (libpamcore)", None),
              "plain": ("(a) the same run, CVODES without sensitivities", None),
              "serial": ("(b) finite differences, serial", runs_of_b),
              "threads": ("(b) finite differences, 2 threads", runs_of_b),
              **{m: (f"(c) CVODES sensitivities, {m} corrector"
                     + (" (the faster)" if m == best else ""), None) for m in CORRECTORS},
              UNCHECKED: ("not (c): the staggered corrector with the sensitivities outside "
                          "CVODES's error test", None)}
    table = [[label, wall[k], cpu[k],
              steps if steps else int(counts[k]["steps"]),
              int(counts[k]["sens_rhs"]) if k in (*CORRECTORS, UNCHECKED) else "-",
              wall["threads"] / wall[k]] for k, (label, steps) in labels.items()]
    idle = (cpu["threads"] / 2) / cpu[best]
    last["fd"] = last["threads"]
    return table, f"{idle:.3g}", last


def accuracy(exe: Path, case: Case, last: Mapping[str, np.ndarray], folder: Path
             ) -> tuple[list[list[object]], list[object]]:
    """Each column's error against CVODES at 1e-12, and the pair's floor."""
    _, tight = run_program(exe, case.base, case.truth, REFERENCE_RTOL, CORRECTORS, folder)
    reference = tight["staggered"][:, 2:]
    open_loop, tight_loop = plant(case.base), plant(case.base, REFERENCE_RTOL)
    free = _resolve(open_loop, list(case.truth))
    x = np.array(list(case.truth.values()))
    checks = {"fd": last["fd"], **{m: last[m] for m in (*CORRECTORS, UNCHECKED)},
              "other": tight["simultaneous"][:, 2:],
              "richardson": richardson(tight_loop, free, x)}
    errors = {k: relative_error(v, reference) for k, v in checks.items()}
    rows = [[name, *[errors[k][j] for k in checks]] for j, name in enumerate(case.truth)]
    # the confounded pair, the case's own free parameters fixed at their truth
    pair_base = {**case.base, **case.others}
    pair_loop, pair_tight = plant(pair_base), plant(pair_base, REFERENCE_RTOL)
    pair_free = _resolve(pair_loop, list(PAIR))
    px = np.array(list(PAIR.values()))
    _, loose = run_program(exe, pair_base, PAIR, cal.RTOL, CORRECTORS, folder)
    _, tight_pair = run_program(exe, pair_base, PAIR, REFERENCE_RTOL, ("staggered",), folder)
    floor = [unexplained(differences(pair_loop, pair_free, px, 2)),
             *[unexplained(loose[m][:, 2:]) for m in CORRECTORS],
             unexplained(tight_pair["staggered"][:, 2:]),
             unexplained(richardson(pair_tight, pair_free, px))]
    return rows, floor


def section(reps: int) -> str:
    """The section's Markdown: timing, accuracy and the identifiability floor per case."""
    exe = program()
    parts = [f"Each case: 2 s of p2 at 1 kHz, duty {DUTY[0]:g} stepped to {DUTY[1]:g} at "
             f"{STEP_AT:g} s, the free parameters at the calibration test's truth, rtol "
             f"{cal.RTOL:g} (the fits'); times are medians of {reps} rounds, every method "
             "once per round; the last column is the wall time of (b) on 2 threads over "
             "the row's."]
    floors = []
    with tempfile.TemporaryDirectory(prefix="pam-sens-") as tmp:
        for title, case in CASES.items():
            rows, idle, last = timing(exe, case, reps, Path(tmp))
            parts += [f"### {title}: wall times", md_table(
                ["method", "wall s", "CPU s", "steps", "sensitivity rhs calls",
                 "(b, 2 threads) / this, wall"], rows),
                      "(b, 2 threads) / (c, the faster) on 2 idle cores, from the CPU times "
                      f"(the threads' halved): {idle}"]
            errors, floor = accuracy(exe, case, last, Path(tmp))
            floors.append([title, *floor])
            parts += [f"### {title}: each column's relative error (2-norm over the samples) "
                      f"against CVODES at rtol {REFERENCE_RTOL:g}", md_table(
                          ["column", f"(b) differences, rtol {cal.RTOL:g}",
                           *[f"(c) {m}, rtol {cal.RTOL:g}" for m in CORRECTORS],
                           f"not (c): unchecked, rtol {cal.RTOL:g}",
                           f"check: simultaneous, rtol {REFERENCE_RTOL:g}",
                           f"check: Richardson differences, rtol {REFERENCE_RTOL:g}"], errors)]
    parts += ["### The identifiability test's floor: the part of the d column that zeta's "
              "does not explain (exactly 0: d and zeta enter only as d^2/sqrt(zeta)); "
              f"the case's own parameters fixed, zeta = {PAIR['zeta']:g}, d = {PAIR['d']:g}",
              md_table(["case", f"(b) differences, rtol {cal.RTOL:g}",
                        *[f"(c) {m}, rtol {cal.RTOL:g}" for m in CORRECTORS],
                        f"CVODES, rtol {REFERENCE_RTOL:g}",
                        f"Richardson differences, rtol {REFERENCE_RTOL:g}"], floors)]
    return "\n\n".join(parts)


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m bench.sensitivities",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--reps", type=int, default=5)
    args = parser.parse_args()
    print(f"# python -m bench.sensitivities\n\n{machine_summary()}\n")
    print(section(args.reps))
    print(f"\n{machine_summary()}")


if __name__ == "__main__":
    main()
