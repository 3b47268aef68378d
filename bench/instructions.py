"""Where the instructions go, from valgrind's callgrind: repeatable where wall-clock time
on a shared machine is not. The C master runs the bare core (its FMU costs the same, see
the engine table) with collection on inside pam_simulate only."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from bench.builds import BUILD, WORK, have, master_call, master_figures, sh
from bench.core_runs import setting
from bench.report import md_table

# Function-name patterns, first match wins: SUNDIALS' own kernels by their prefixes,
# then whatever else lives in the core library (the model and its solver glue).
GROUPS = [
    ("vector ops (N_Vector serial)", re.compile(r"^(N_V|Vaxpy|VLin|VScale|VSum|VDiff|VProd"
                                                r"|VCopy|VNeg|VScaleSum|VScaleDiff)")),
    ("dense/band LU and matrix", re.compile(r"^(SUNDlsMat|SUNMat|SUNLinSol|dense|band)")),
    ("CVODE integrator and nonlinear solver", re.compile(r"^(CVode|cv|SUNNonlinSol)")),
    ("libm (pow, exp, ...)", re.compile(r"^(__ieee754|__pow|__exp|__log|pow|exp|log)")),
    ("libc (memset, memcpy, ...)", re.compile(r"^(__mem|mem)")),
]
MODEL = "model, right-hand side, Jacobian, glue"
LINE = re.compile(r"^\s*([\d,]+)\s+\([^)]*\)\s+(\S+?):(\S+)\s*(\[.*\])?\s*$")


def classify(function: str, obj: str) -> str:
    for name, pattern in GROUPS:
        if pattern.match(function):
            return name
    if "libpamcore" in obj:
        return MODEL
    return "other"


@dataclass
class Profile:
    label: str
    T: float
    steps: int
    rhs: int
    groups: dict[str, int]
    top: list[tuple[int, str]]

    @property
    def total(self) -> int:
        return sum(self.groups.values())


def profile(master: Path, label: str, args: dict[str, object]) -> Profile:
    out = WORK / f"callgrind_{len(label)}_{abs(hash(label))}.out"
    cmd = ["valgrind", "--tool=callgrind", "--toggle-collect=pam_simulate",
           f"--callgrind-out-file={out}"] + master_call(
               master, "core", core=BUILD / "libpamcore.so", reps=1, **args)
    stats = master_figures(sh(cmd))
    text = sh(["callgrind_annotate", "--threshold=100", str(out)])
    groups: dict[str, int] = {}
    top: list[tuple[int, str]] = []
    for line in text.splitlines():
        m = LINE.match(line)
        if not m or "TOTALS" in line:
            continue
        count = int(m.group(1).replace(",", ""))
        function = m.group(3).split("'")[0]
        group = classify(function, m.group(4) or "")
        groups[group] = groups.get(group, 0) + count
        top.append((count, function))
    return Profile(label, float(args["T"]), int(stats["steps"]), int(stats["rhs"]), groups,
                   sorted(top, reverse=True)[:4])


def profiles(master: Path, cases: list[tuple[str, dict[str, object]]]) -> str:
    if not (have("valgrind") and have("callgrind_annotate")):
        return "Skipped: valgrind is not installed."
    results = [profile(master, label, args) for label, args in cases]
    names = [g for g, _ in GROUPS] + [MODEL, "other"]
    # the master runs the core twice: one untimed warm-up, then the timed run
    rows = [[r.label, r.steps, f"{r.rhs / r.steps:.2f}", f"{r.total / 2 / r.steps:.0f}",
             f"{r.total / 2 / r.T / 1e6:.1f}"] +
            [f"{100 * r.groups.get(g, 0) / r.total:.0f} %" for g in names] for r in results]
    table = md_table(["case (one run)", "steps", "rhs per step", "instructions per step",
                      "M instructions per simulated s"] + names, rows)
    tops = "; ".join(f"{r.label}: " + ", ".join(
        f"{f} {100 * c / r.total:.0f} %" for c, f in r.top) for r in results)
    return table + "\n\nLargest single functions: " + tops + "."


def case(label: str, model: int, wf: int, N: int, T: float, solver: int, order: int,
         rtol: float) -> tuple[str, dict[str, object]]:
    full = f"{label}: {setting(solver, order, rtol)}, {T:g} s"
    return full, {"model": model, "waveform": wf, "N": N, "T": T, "solver": solver,
                  "max_order": order, "rtol": rtol}
