"""What the report says and how it is laid out: the machine and the build measured, the
targets against their figures, Markdown tables, and the report written below the marker
line of docs/performance.md (the notes above it kept)."""

from __future__ import annotations

import io
import os
import platform
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bench.builds import ROOT, SUNDIALS_ROOT, sh

MARKER = "<!-- everything below is written by python -m bench --write -->"


# ------------------------------------------------------------------ the machine
def load() -> str:
    one, five, _ = os.getloadavg()
    return f"{one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def machine_summary() -> str:
    """One line: the machine and its load now (the regime benchmarks' header)."""
    one, five, _ = os.getloadavg()
    return (f"{platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}, load average {one:.1f} (1 min) {five:.1f} (5 min)")


def first_line(cmd: list[str]) -> str:
    try:
        return sh(cmd).strip().splitlines()[0]
    except (OSError, subprocess.CalledProcessError, IndexError):
        return "not installed"


def commit() -> str:
    """The commit measured, and whether the sources the binaries come from differ."""
    head = sh(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"]).strip()
    dirty = sh(["git", "-C", str(ROOT), "status", "--porcelain", "--", "c_src", "fmu", "cmake",
                "CMakeLists.txt", "modelDescription.xml"]).strip()
    return head + (" with uncommitted changes to the C sources or the build" if dirty else
                   " (C sources and build files as committed)")


def sundials() -> str:
    header = SUNDIALS_ROOT / "include" / "sundials" / "sundials_config.h"
    found = re.search(r'SUNDIALS_VERSION "([^"]+)"', header.read_text()) if header.exists() \
        else None
    release = (SUNDIALS_ROOT / "lib" / "cmake" / "sundials" /
               "SUNDIALSTargets-release.cmake").exists()
    kind = "CMake Release build (-O3)" if release else "build type unknown"
    return (f"SUNDIALS {found.group(1) if found else '?'} built from Debian's source "
            f"package by scripts/sundials.sh, {kind}")


def machine_description() -> list[str]:
    lscpu = sh(["lscpu"])
    keep = ("Model name", "CPU(s)", "Thread(s) per core", "L2 cache", "L3 cache",
            "Hypervisor vendor", "CPU max MHz")
    cpu = [ln.strip() for ln in lscpu.splitlines() if ln.split(":")[0].strip() in keep]
    mem = re.search(r"MemTotal:\s+(\d+)", Path("/proc/meminfo").read_text())
    cpu_text = "; ".join(re.sub(r"\s+", " ", c) for c in cpu)
    return [f"- CPU: {cpu_text}; memory {int(mem.group(1)) / 2**20:.1f} GiB" if mem else
            f"- CPU: {cpu_text}",
            f"- kernel: {platform.system()} {platform.release()}",
            f"- compiler: {first_line(['cc', '--version'])} (the project's Release flags: "
            "-O3); mingw-w64: " + first_line(["x86_64-w64-mingw32-gcc", "--version"]),
            f"- {sundials()}",
            f"- Python {platform.python_version()}, numpy {np.__version__}, "
            f"scipy {__import__('scipy').__version__}, fmpy {__import__('fmpy').__version__}",
            f"- {first_line(['wine', '--version'])}, {first_line(['valgrind', '--version'])}",
            f"- commit measured: {commit()}"]


# ------------------------------------------------------------------ tables and targets
def md_table(header: list[str], rows: list[list[object]]) -> str:
    def fmt(x: object) -> str:
        if isinstance(x, float):
            return f"{x:.3g}" if abs(x) < 1e4 else f"{x:.0f}"
        return str(x)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(x) for x in r) + " |" for r in rows]
    return "\n".join(lines)


@dataclass
class Target:
    """One target of the benchmark against its measured figure. ratio >= 1 is met:
    measured over required for rates, required over measured for times."""

    name: str
    required: float
    figure: float
    unit: str
    higher_is_better: bool = True
    detail: str = ""
    load: float = field(default_factory=lambda: os.getloadavg()[0])

    @property
    def ratio(self) -> float:
        if not (self.figure > 0):
            return float("nan")
        return self.figure / self.required if self.higher_is_better else \
            self.required / self.figure

    def row(self) -> list[object]:
        sign = ">=" if self.higher_is_better else "<="
        verdict = "met" if self.ratio >= 1 else "missed"
        return [self.name, f"{sign} {self.required:g} {self.unit}",
                f"{self.figure:.3g} {self.unit}", f"{self.ratio:.2f}", verdict,
                f"{self.load:.1f}", self.detail]


# ------------------------------------------------------------------ the report
def targets_table(targets: list[Target]) -> str:
    return md_table(["target", "required", "measured", "ratio (>= 1 met)", "verdict",
                     "load (1 min) when measured", "setting, notes"],
                    [t.row() for t in targets])


def report(write: Path | None, reps: int, start_load: str, targets: list[Target],
           notes: list[str], sections: list[tuple[str, str]]) -> None:
    """Prints the report, or writes it below MARKER in `write`, keeping what is above."""
    out = io.StringIO()
    out.write("# The latest run\n\nProduced by `python -m bench`; every figure below comes from "
              "one run of it, side by side on this machine:\n\n")
    out.write("\n".join(machine_description()) + "\n")
    out.write(f"- load average: {start_load} at the start, {load()} at the end\n\n"
              f"Repeats per timing: {reps} (median) unless a table says otherwise. The "
              "machine is shared and noisy: read the ratios measured within this run.\n\n")
    out.write("## Targets\n\n" + targets_table(targets) + "\n\n"
              + "".join(f"{n}\n\n" for n in notes))
    for title, body in sections:
        out.write(f"## {title}\n\n{body}\n\n")
    text = out.getvalue().rstrip() + "\n"
    if not write:
        print(text, end="")
        return
    old = write.read_text() if write.exists() else ""
    kept = old.split(MARKER)[0] if MARKER in old else old
    write.write_text(kept.rstrip() + "\n\n" + MARKER + "\n\n" + text)
    print(f"wrote {write}")
