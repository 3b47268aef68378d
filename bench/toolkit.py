"""What every benchmark section shares: paths, timing, the CMake builds of core variants,
the tight references, target bookkeeping and Markdown tables."""

from __future__ import annotations

import cProfile
import io
import os
import platform
import pstats
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

import numpy as np

from pam.engine import core
from pam.model import simulate_reference

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"

# The prefix scripts/sundials.sh installs; a checkout without one (a worktree) names
# another in the environment, as CMake itself reads it.
SUNDIALS_ROOT = Path(os.environ.get("SUNDIALS_ROOT") or BUILD / "deps" / "sundials-linux64")
WORK = Path(tempfile.mkdtemp(prefix="pam-bench-"))
P_SUPPLY = 0.5e6
BDF, ADAMS = 1, 2
METHOD = {BDF: "BDF", ADAMS: "Adams"}
MARKER = "<!-- everything below is written by python -m bench --write -->"
T_ = TypeVar("T_")


# ------------------------------------------------------------------ helpers
def timed(fn: Callable[[], T_], reps: int) -> tuple[float, T_]:
    """(median seconds, last result) of reps calls."""
    times, result = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def cpu_task(item: tuple[Callable, object]) -> tuple[object, float]:
    """A task and the CPU seconds it took in its worker: on a shared machine the sum of
    these over a scan, halved, is what 2 cores of its own would take, where wall times
    depend on everyone else's load."""
    task, arg = item
    began = time.process_time()
    out = task(arg)
    return out, time.process_time() - began


def profiled(task: Callable, items: list, top: int) -> str:
    """cProfile of task(item) for every item, serial: the `top` lines by tottime."""
    prof = cProfile.Profile()
    prof.enable()
    for item in items:
        task(item)
    prof.disable()
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(top)
    keep = [line for line in out.getvalue().splitlines()
            if line.strip() and not line.startswith(("   Ordered", "   List"))]
    return "\n".join(line.replace(str(ROOT) + "/", "") for line in keep)


def grid(T: float, step: float = 1e-3) -> np.ndarray:
    return np.linspace(0.0, T, int(round(T / step)) + 1)


def sh(cmd: list[str], **kw: object) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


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


def machine() -> list[str]:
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


def stale_build() -> list[str]:
    """Sources newer than the binaries the benchmark loads from the build tree."""
    built = [BUILD / "libpamcore.so", BUILD / "pam.so", BUILD / "pam.fmu"]
    missing = [str(b) for b in built if not b.exists()]
    if missing:
        return missing
    oldest = min(b.stat().st_mtime for b in built)
    return [str(f.relative_to(ROOT)) for folder in ("c_src", "fmu")
            for f in sorted((ROOT / folder).rglob("*.[ch]")) if f.stat().st_mtime > oldest]


# ------------------------------------------------------------------ C builds
def build_master() -> Path:
    """bench/c_master.c, Linux only, against the FMI headers, pam's value references and
    the core library's API header, nothing else: it dlopens the binaries it times."""
    out = WORK / "c_master"
    headers = [f"-I{ROOT / folder}" for folder in ("c_src/fmi", "fmu/pam", "c_src/core")]
    subprocess.run(["cc", "-O3", "-std=c99", *headers,
                    str(ROOT / "bench" / "c_master.c"), "-o", str(out), "-ldl"], check=True)
    return out


def cmake_variant(name: str, c_flags: str, target: str = "pamcore") -> Path:
    """The project's own build with extra compiler flags (a -D of the sources), in a
    build tree of its own beside build/; returns the core library it made. Going
    through CMake keeps the list of sources where the project keeps it."""
    tree = ROOT / f"build-bench-{name}"
    sh(["cmake", "-S", str(ROOT), "-B", str(tree), "-DCMAKE_BUILD_TYPE=Release",
        f"-DCMAKE_C_FLAGS={c_flags}", f"-DSUNDIALS_ROOT={SUNDIALS_ROOT}", "-DPAM_WIN64=OFF"])
    sh(["cmake", "--build", str(tree), "--target", target, "-j", str(os.cpu_count() or 2)])
    found = sorted(tree.rglob("libpamcore*.so"), key=lambda p: len(p.parts))
    if not found:
        raise RuntimeError(f"no libpamcore in {tree} after building {target}")
    return found[0]


def run_core_lib(lib: Path, script: str, **env: str) -> str:
    """A Python snippet in a process whose pam.engine.core loads lib."""
    full = dict(os.environ, PAM_CORE_LIB=str(lib), PYTHONPATH=str(ROOT / "python"), **env)
    return sh([sys.executable, "-c", script], env=full)


def have(program: str) -> bool:
    return shutil.which(program) is not None


# ------------------------------------------------------------------ reports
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
    """One target of the issue against its measured figure. ratio >= 1 is met: measured
    over required for rates, required over measured for times."""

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


# ------------------------------------------------------------------ references
class References:
    """Tight references, computed once: scipy LSODA rtol 1e-10 (N = 1), the C core at
    rtol 1e-10 (segmented lines: the scipy reference has no segments)."""

    def __init__(self) -> None:
        self._cache: dict[tuple, np.ndarray] = {}

    def get(self, params: dict, T: float) -> np.ndarray:
        params = {k: v for k, v in params.items() if k not in ("solver", "max_order")}
        key = (tuple(sorted(params.items())), T)
        if key not in self._cache:
            t = grid(T)
            if params.get("N_L", 1) > 1:
                self._cache[key] = core.simulate(params, t, rtol=1e-10)[0]["p2"]
            else:
                self._cache[key] = simulate_reference(params, t, rtol=1e-10,
                                                      method="LSODA")["p2"]
        return self._cache[key]


def err(p2: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(p2) - ref)))
