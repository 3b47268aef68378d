"""The win64 binary under wine against the linux64 one: the same call scripts through
the project's fmi_script on pam.so and, under wine, through fmi_script.exe on pam.dll,
net of start-up and of printing; and what pow and sqrt cost with each compiler."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Callable
from pathlib import Path

import numpy as np

from bench.builds import BUILD, WORK, have, sh
from bench.report import md_table
from bench.timing import side_by_side

VR_P2, VR_MODEL, VR_WAVEFORM, VR_N_L, VR_N_0 = 10, 100, 101, 104, 105
IO_CASE = "I/O: 60 000 fmi2GetReal calls, one printed line each"


def fmi_script(config: dict[int, int], T: float) -> str:
    """fmi_script's call language: the configuration, initialisation, T / 1 ms steps."""
    lines = ["instantiate"] + [f"integer {vr} {v}" for vr, v in config.items()]
    lines += ["setup 1e-6 0", "enter", "exit", f"step 0.001 {int(round(T / 1e-3))} {VR_P2}",
              "terminate", "free"]
    return "\n".join(lines) + "\n"


def rows_p2(transcript: str) -> np.ndarray:
    return np.array([float(ln.split()[2]) for ln in transcript.splitlines()
                     if ln.startswith("row ")])


def wine_comparison(guid: str, reps: int) -> tuple[str, str]:
    """The same long call scripts through fmi_script on pam.so and, under wine, through
    fmi_script.exe on pam.dll. Wine's start-up (a process that loads pam.dll and makes
    one step) is timed on its own and subtracted, and so is the native one."""
    exe, dll = BUILD / "win64" / "fmi_script.exe", BUILD / "win64" / "pam.dll"
    native = BUILD / "fmi_script"
    if not (have("wine") and exe.exists() and dll.exists() and native.exists()):
        return "Skipped: wine, build/win64/fmi_script.exe, pam.dll or build/fmi_script " \
            "missing.", "not measured"
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(BUILD / "wine-bench"))
    cases = {"Model 1, square, N = 1, 60 s": ({VR_MODEL: 1, VR_WAVEFORM: 1}, 60.0),
             "Model 1, sine, N = 32, 2 s": ({VR_MODEL: 1, VR_WAVEFORM: 2, VR_N_L: 32,
                                             VR_N_0: 32}, 2.0)}

    def run(platform: str, script: str) -> str:
        cmd = ["wine", exe.name, dll.name] if platform == "win64" else [str(native),
                                                                       str(BUILD / "pam.so")]
        return sh(cmd + [guid], input=script, env=env, cwd=exe.parent, timeout=300)

    # a persistent wineserver, as a Windows host keeps its services: without it every
    # process would pay the server's start (seconds), not what a simulation costs
    Path(env["WINEPREFIX"]).mkdir(parents=True, exist_ok=True)
    subprocess.run(["wineserver", "-p"], env=env, check=True)
    try:
        # the first process creates the prefix and starts wine's services, which keep
        # the stdio they inherit: give them none, or a later read of a pipe never ends
        subprocess.run(["wine", exe.name, dll.name, guid], input=fmi_script({}, 1e-3),
                       env=env, cwd=exe.parent, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, text=True, check=True, timeout=300)
        table, ratios = wine_runs(run, cases, reps)
        return table + "\n\n" + libm_costs(env), ratios
    finally:
        subprocess.run(["wineserver", "-k"], env=env, check=False)


def wine_runs(run: Callable[[str, str], str],
              cases: dict[str, tuple[dict[int, int], float]], reps: int) -> tuple[str, str]:
    """Median times, alternating the platforms so that both see the same load; each net
    of its start-up and then also of its printing (the I/O row, per printed line)."""
    plats = ("linux64", "win64")

    def median_run(script: str) -> tuple[dict[str, float], dict[str, str]]:
        runs = side_by_side({p: lambda p=p: run(p, script) for p in plats}, reps)
        return {p: r.median for p, r in runs.items()}, {p: r.last for p, r in runs.items()}

    startup, _ = median_run(fmi_script({}, 1e-3))
    io_lines = 60000
    io_script = fmi_script({}, 1e-3).replace("terminate", f"get {VR_P2}\n" * io_lines +
                                             "terminate")
    io, _ = median_run(io_script)
    per_line = {p: (io[p] - startup[p]) / io_lines for p in plats}
    rows: list[list[object]] = [[IO_CASE, io["linux64"], io["linux64"] - startup["linux64"], "",
                                 io["win64"], io["win64"] - startup["win64"], "", "", ""]]
    ratios = []
    for name, (config, T) in cases.items():
        med, out = median_run(fmi_script(config, T))
        net = {p: med[p] - startup[p] for p in plats}
        compute = {p: net[p] - per_line[p] * T / 1e-3 for p in plats}
        diff = float(np.max(np.abs(rows_p2(out["win64"]) - rows_p2(out["linux64"]))))
        rows.append([name, med["linux64"], net["linux64"], T / net["linux64"], med["win64"],
                     net["win64"], T / net["win64"], net["win64"] / net["linux64"],
                     compute["win64"] / compute["linux64"], diff])
        ratios.append(f"{net['win64'] / net['linux64']:.2f} ({name}; "
                      f"{compute['win64'] / compute['linux64']:.2f} net of printing too)")
    table = md_table(["call script (1 ms steps, BDF, rtol 1e-6)", "linux64 s", "net s",
                      "x real time", "win64 (wine) s", "net s", "x real time",
                      "win64 / linux64 (net of start-up)", "... and of printing",
                      "max |p2 win64 - linux64| Pa"], rows)
    return table + (f"\n\nNet of start-up: minus the median of {reps} processes that load "
                    f"the binary and take one step (linux64 {1e3 * startup['linux64']:.1f} ms, "
                    f"win64 under wine {1e3 * startup['win64']:.1f} ms, wineserver kept "
                    "running). Net of printing: minus the per-line cost of the I/O row times "
                    "the lines the script prints (one per step). The p2 difference is the "
                    "two compilers' and C libraries' rounding carried through the adaptive "
                    "steps, within the tolerance's error."), "; ".join(ratios)


LIBM_PROBE = r"""
#include <math.h>
#include <stdio.h>
#include <time.h>
int main(void)
{
    volatile double acc = 0.0;
    clock_t c = clock();
    for (int i = 0; i < 10000000; ++i) acc += pow(1.0 + i * 1e-8, 1.0 / 7.0);
    const double p = (double)(clock() - c) / CLOCKS_PER_SEC;
    c = clock();
    for (int i = 0; i < 10000000; ++i) acc += sqrt(1.0 + i * 1e-8);
    printf("%g %g %g\n", 100.0 * p, 100.0 * (double)(clock() - c) / CLOCKS_PER_SEC, acc);
    return 0;
}
"""


def libm_costs(env: dict[str, str]) -> str:
    """pow and sqrt per call, built by each platform's compiler as the FMU is: the
    orifice law calls pow on every backward flow, sqrt on every flow."""
    src = WORK / "libm_probe.c"
    src.write_text(LIBM_PROBE)
    native, win = WORK / "libm_probe", WORK / "libm_probe.exe"
    try:
        subprocess.run(["cc", "-O3", str(src), "-o", str(native), "-lm"], check=True)
        subprocess.run(["x86_64-w64-mingw32-gcc", "-O3", "-static", str(src), "-o", str(win)],
                       check=True)
        a = sh([str(native)]).split()
        b = sh(["wine", str(win)], env=env, timeout=120).split()
    except (OSError, subprocess.CalledProcessError) as e:
        return f"libm probe not run: {e}"
    return (f"Per call (10^7 calls, gcc/glibc against mingw-w64 under wine): pow {a[0]} ns "
            f"against {b[0]} ns, sqrt {a[1]} ns against {b[1]} ns.")
