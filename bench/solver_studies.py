"""The solver studies of the benchmark: band against dense LU, where the error-test
failures are, and the orifice regularisation width."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.builds import WORK, cmake_variant, run_python
from bench.core_runs import ADAMS, BDF, METHOD, WAVES
from bench.report import md_table

P_SUPPLY = 0.5e6  # p_supply at its default, Pa
BAND_SCRIPT = """
import time, numpy as np, statistics
from pam.engine import core
t = np.linspace(0, {T}, {n})
for N in {Ns}:
    p = {{"N_L": N, "N_0": N, "waveform": 2}}
    times = []
    for _ in range({reps}):
        t0 = time.perf_counter()
        out, st = core.simulate(p, t, rtol=1e-6)
        times.append(time.perf_counter() - t0)
    print(N, 4 * N + 3, statistics.median(times) / {T}, st.steps)
"""


def band_dense(reps: int) -> str:
    Ns = [2, 3, 4, 5, 6, 8, 12, 16, 32]
    script = BAND_SCRIPT.format(T=0.25, n=251, Ns=Ns, reps=reps)
    res = {}
    for name, threshold in (("band", 0), ("dense", 100000)):
        lib = cmake_variant(name, f"-DPAM_BAND_MIN_STATES={threshold}")
        for line in run_python(script, core_lib=lib).splitlines():
            N, n, dt, steps = line.split()
            res.setdefault(int(N), {})[name] = (int(n), float(dt), int(steps))
    rows = [[N, v["band"][0], 1e3 * v["dense"][1], 1e3 * v["band"][1],
             v["dense"][1] / v["band"][1], v["band"][2] / 0.25] for N, v in sorted(res.items())]
    return md_table(["N_L = N_0", "states", "dense ms/s", "band ms/s", "dense/band",
                     "steps/s"], rows)


TRACE_SCRIPT = """
import os, numpy as np
from pam.engine import core
out, st = core.simulate({params}, np.array([0.0, {T}]), rtol={rtol})
print(st.steps, st.err_test_fails)
"""


def failure_study(lib: Path) -> str:
    """Where the error-test failures happen: the step trace (-DPAM_STEP_TRACE) of Fig.
    4b, Model 1, square, BDF q <= 5, rtol 1e-6, classified by what is within one step
    of the failed one: a restart, an orifice flow reversal (|dp| < dp_reg at either
    end of the step, or a sign change), a velocity zero crossing (friction v|v|)."""
    rows = []
    for wf in (1, 2):
        for solver, order in ((BDF, 5), (ADAMS, 5)):
            log = WORK / f"steps_{wf}_{solver}.txt"
            params = {"model": 1, "waveform": wf, "solver": solver, "max_order": order}
            run_python(TRACE_SCRIPT.format(params=params, T=1.0, rtol=1e-6), core_lib=lib,
                       PAM_STEP_TRACE=str(log))
            rows.append(classify(np.loadtxt(log), wf, solver, order))
    return md_table(["waveform", "method", "steps", "failed tests",
                     "after a restart (<= 3 steps)",
                     "orifice S reversal", "orifice 1 reversal", "v = 0 (pipeline)",
                     "v0 = 0 (bladder)", "none of these"], rows)


def classify(d: np.ndarray, wf: int, solver: int, order: int) -> list[object]:
    t, h, _q, nef, restart = d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4]
    y = d[:, 5:]
    v, v0, p12, p22, p1 = y[:, 0], y[:, 1], y[:, 2], y[:, 3], y[:, 4]
    n = 40.0
    if wf == 1:
        ps = np.where(((t - 0.5 * h) * n) % 1.0 < 0.5, P_SUPPLY, 0.098e6)
    else:
        ps = (P_SUPPLY - 0.098e6) / 2 * (np.sin(2 * np.pi * n * t - np.pi / 2) + 1) + 0.098e6

    def event(x: np.ndarray, band: float) -> np.ndarray:
        prev = np.concatenate([[x[0]], x[:-1]])
        hit = (np.sign(prev) != np.sign(x)) | (np.abs(x) < band) | (np.abs(prev) < band)
        near = hit.copy()
        near[:-1] |= hit[1:]
        near[1:] |= hit[:-1]
        return near

    since = np.zeros(len(t), dtype=int)
    count = 10**6
    for i, r in enumerate(restart):
        count = 0 if r else count + 1
        since[i] = count
    fail = nef > 0
    after_restart = since <= 3
    s_rev = event(ps - p12, 100.0) & ~after_restart
    one_rev = event(p22 - p1, 100.0)
    vz, v0z = event(v, 0.0), event(v0, 0.0)
    other = ~(after_restart | s_rev | one_rev | vz | v0z)
    tot = int(nef.sum())

    def share(mask: np.ndarray) -> str:
        k = int(nef[fail & mask].sum())
        return f"{k} ({100 * k / max(tot, 1):.0f} %)"
    return [WAVES[wf], f"{METHOD[solver]} q<={order}",
            len(t), tot, share(after_restart), share(s_rev), share(one_rev), share(vz),
            share(v0z), share(other)]


REG_SCRIPT = """
import numpy as np
from pam.engine import core
t = np.linspace(0, 0.5, 501)
base = {{"model": 1, "waveform": {wf}}}
ref = core.simulate(base | {{"dp_reg": 100.0}}, t, rtol=1e-10)[0]["p2"]
for dp in (25.0, 50.0, 100.0, 200.0, 500.0, 1000.0):
    out, st = core.simulate(base | {{"dp_reg": dp}}, t, rtol=1e-6)
    tight = core.simulate(base | {{"dp_reg": dp}}, t, rtol=1e-10)[0]["p2"]
    print(dp, np.max(np.abs(tight - ref)), st.steps, st.err_test_fails)
"""


def regularisation() -> str:
    rows = []
    for wf in (1, 2):
        for line in run_python(REG_SCRIPT.format(wf=wf)).splitlines():
            dp, diff, steps, etf = line.split()
            rows.append([WAVES[wf], float(dp), float(diff),
                         f"{100 * float(diff) / P_SUPPLY:.3f} %", int(steps) * 2,
                         int(etf) * 2])
    return md_table(["waveform", "dp_reg Pa", "max |p2 - p2(dp_reg=100)| Pa (rtol 1e-10)",
                     "of p_supply", "steps/s (rtol 1e-6)", "etf/s"], rows)
