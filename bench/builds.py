"""Paths, and what the benchmark runs outside its own process: programs, a Python
snippet in a fresh interpreter against a chosen core library, the project's CMake build
with extra compiler flags, and the C master of bench/c_master.c."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build"
# The prefix scripts/sundials.sh installs; a checkout without one (a worktree) names
# another in the environment, as CMake itself reads it.
SUNDIALS_ROOT = Path(os.environ.get("SUNDIALS_ROOT") or BUILD / "deps" / "sundials-linux64")
WORK = Path(tempfile.mkdtemp(prefix="pam-bench-"))


def sh(cmd: list[str], **kw: object) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def have(program: str) -> bool:
    return shutil.which(program) is not None


def run_python(script: str, *argv: str, core_lib: Path | None = None, **env: str) -> str:
    """A Python snippet in a fresh process, with the package of python/ and, where
    core_lib is given, a pam.engine.core that loads it; what it prints."""
    full = dict(os.environ, PYTHONPATH=str(ROOT / "python"), **env)
    if core_lib is not None:
        full["PAM_CORE_LIB"] = str(core_lib)
    return sh([sys.executable, "-c", script, *argv], env=full)


def stale_build() -> list[str]:
    """Sources newer than the binaries the benchmark loads from the build tree."""
    built = [BUILD / "libpamcore.so", BUILD / "pam.so", BUILD / "pam.fmu"]
    missing = [str(b) for b in built if not b.exists()]
    if missing:
        return missing
    oldest = min(b.stat().st_mtime for b in built)
    return [str(f.relative_to(ROOT)) for folder in ("c_src", "fmu")
            for f in sorted((ROOT / folder).rglob("*.[ch]")) if f.stat().st_mtime > oldest]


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


def build_master() -> Path:
    """bench/c_master.c, Linux only, against the FMI headers, pam's value references and
    the core library's API header, nothing else: it dlopens the binaries it times."""
    out = WORK / "c_master"
    headers = [f"-I{ROOT / folder}" for folder in ("c_src/fmi", "fmu/pam", "c_src/core")]
    subprocess.run(["cc", "-O3", "-std=c99", *headers,
                    str(ROOT / "bench" / "c_master.c"), "-o", str(out), "-ldl"], check=True)
    return out


def master_call(master: Path, mode: str, **args: object) -> list[str]:
    """The command line of the C master in a mode (fmu, core, both, mem) with its
    key=value arguments."""
    return [str(master), mode] + [f"{k}={v}" for k, v in args.items()]


def master_figures(line: str) -> dict[str, str]:
    """The C master's printed line (its mode, then key=value pairs) as a dict."""
    return dict(item.split("=") for item in line.split()[1:])


def run_master(master: Path, mode: str, **args: object) -> dict[str, str]:
    return master_figures(sh(master_call(master, mode, **args)))
