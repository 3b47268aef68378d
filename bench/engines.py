"""Every engine at the FMU's defaults: the core through cffi, the scipy reference, the
FMU through fmpy and through the C master of bench/c_master.c (against the bare core in
the same process); and the memory of one FMU instance."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.builds import BUILD, WORK, run_master
from bench.core_runs import WAVES, References, core_point, err, scipy_point
from bench.report import Target, md_table
from bench.timing import timed
from pam.engine import fmu

FMU_GOAL = 200.0
ADAMS_N1 = {"solver": 2, "max_order": 5, "rtol": 1e-6}
ADAMS_N32 = {"solver": 2, "max_order": 4, "rtol": 7e-5}


def c_master_run(master: Path, guid: str, model: int, wf: int, N: int, T: float, step: float,
                 reps: int, **solver: float) -> tuple[dict[str, str], np.ndarray]:
    """The FMU and the bare core side by side in the C master: its figures, and the FMU's
    p2 at every communication point of its last run."""
    trace = WORK / "trace.txt"
    figures = run_master(master, "both", fmu=BUILD / "pam.so", core=BUILD / "libpamcore.so",
                         guid=guid, model=model, waveform=wf, N=N, T=T, step=step, reps=reps,
                         trace=trace, **solver)
    return figures, np.loadtxt(trace)


def master_row(case: str, engine: str, figures: dict[str, str], T: float,
               error: float) -> list[object]:
    """A row of the engine table from the C master's figures: the FMU, and its cost over
    the bare core's in the same process."""
    fm, cm = float(figures["fmu_median_s"]), float(figures["core_median_s"])
    return [case, engine, 1e3 * fm / T, T / fm, error, "", "", "",
            f"{fm / cm:.2f} (core {1e3 * cm / T:.3g} ms/s)"]


def engine_table(refs: References, reps: int, master: Path, guid: str) -> tuple[str, Target]:
    """Every engine on Model 1/2, square/sine, N = 1/32, at the FMU's defaults."""
    rows: list[list[object]] = []
    default_rt = default_cpu = adams_rt = float("nan")
    for N in (1, 32):
        T = 1.0 if N == 1 else 0.5
        for model in (1, 2):
            for wf in WAVES:
                params = {"model": model, "waveform": wf}
                if N > 1:
                    params |= {"N_L": N} | ({"N_0": N} if model == 1 else {})
                ref = refs.get(params, T)
                case = f"M{model} {WAVES[wf]} N={N}"
                c = core_point(params, T, 1e-6, refs, reps)
                rows.append([case, "core (cffi)", c["ms_per_s"], c["rt"], c["err"],
                             c["steps"], c["rhs"], c["etf"]])
                if N == 1:
                    s = scipy_point(params, T, 1e-6, refs, max(1, reps // 3))
                    rows.append([case, "scipy LSODA rtol 1e-6", s["ms_per_s"], s["rt"],
                                 s["err"]])
                run = timed(lambda p=params, T=T: fmu.simulate(
                    p, stop_time=T, step=1e-3, outputs=("p2",)), max(1, reps // 3))
                rows.append([case, "FMU via fmpy, 1 ms", 1e3 * run.median / T, T / run.median,
                             err(run.last["p2"], ref)])
                for step in (1e-3, 1e-4):
                    # a run of N = 1 is milliseconds: more of them steady the median
                    kv, p2 = c_master_run(master, guid, model, wf, N, T, step,
                                          3 * reps if N == 1 else reps)
                    e = err(p2[::10], ref) if step == 1e-4 else err(p2, ref)
                    rows.append(master_row(case, f"FMU via C master, {step * 1e3:g} ms", kv, T,
                                           e))
                    if (N, model, wf, step) == (1, 1, 1, 1e-3):
                        default_rt = T / float(kv["fmu_median_s"])
                        default_cpu = T / float(kv["fmu_cpu_median_s"])
                if model == 1:
                    # the settings the studies below recommend, through the same master
                    alt = ADAMS_N1 if N == 1 else ADAMS_N32
                    kv, p2 = c_master_run(master, guid, model, wf, N, T, 1e-3,
                                          3 * reps if N == 1 else reps, **alt)
                    rows.append(master_row(case, f"FMU via C master, 1 ms, Adams "
                                           f"q<={alt['max_order']} rtol {alt['rtol']:.0e}", kv,
                                           T, err(p2, ref)))
                    if (N, wf) == (1, 1):
                        adams_rt = T / float(kv["fmu_median_s"])
    for r in rows:
        r += [""] * (9 - len(r))
    text = md_table(["case", "engine", "ms per sim s", "x real time", "max err Pa",
                     "steps/s", "rhs/s", "etf/s", "FMU / bare core (same process)"], rows)
    return text, Target("FMU default (Model 1, square, N = 1, BDF, rtol 1e-6), C master, 1 ms",
                        FMU_GOAL, default_rt, "x real time",
                        detail=f"{default_cpu:.3g}x in CPU time; {adams_rt:.3g}x with solver = 2 "
                        "(Adams), same master and rtol")


def memory(master: Path, guid: str) -> str:
    """Peak RSS, RSS and heap growth of one instance of the FMU, set up and run to T."""
    rows = []
    for N, T in ((1, 1.0), (32, 0.5)):
        kv = {k: int(v) for k, v in run_master(master, "mem", fmu=BUILD / "pam.so", guid=guid,
                                                 N=N, T=T).items()}
        rows.append([f"Model 1, N = {N}", kv["hwm_after_kb"] - kv["hwm_before_kb"],
                     kv["rss_after_kb"] - kv["rss_before_kb"],
                     (kv["heap_after_b"] - kv["heap_before_b"]) / 1024])
    return md_table(["one FMU instance", "peak RSS (VmHWM) growth kB",
                     "RSS growth kB", "heap in use kB (mallinfo2)"], rows)
