"""Segmented lines, Model 1 with N_L = N_0 = 32: method, order and tolerance against the
core's own tight reference, and what the line's fastest modes ask of the step size."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.builds import WORK, run_python
from bench.core_runs import ADAMS, BDF, WAVES, References, ladder, setting
from bench.report import Target, md_table
from pam.engine import core

N, T = 32, 0.5
SEG_GOAL, SEG_ERR = 20.0, 500.0
LADDER = [(BDF, 5, 1e-6), (BDF, 5, 1e-5), (BDF, 5, 3e-5), (BDF, 5, 1e-4), (BDF, 4, 3e-5),
          (BDF, 3, 3e-5), (ADAMS, 5, 1e-6), (ADAMS, 5, 1e-5), (ADAMS, 5, 3e-5),
          (ADAMS, 5, 5e-5), (ADAMS, 5, 7e-5), (ADAMS, 5, 1e-4), (ADAMS, 4, 7e-5),
          (ADAMS, 3, 7e-5), (ADAMS, 12, 7e-5)]


def seg_params(wf: int) -> dict:
    return {"model": 1, "waveform": wf, "N_L": N, "N_0": N}


def segment_study(refs: References, reps: int) -> tuple[str, Target, dict]:
    """Every setting of LADDER on both waveforms; the fastest within SEG_ERR, against the
    default, as the target; and that setting for the profile section."""
    results, best = ladder(LADDER, {wf: seg_params(wf) for wf in WAVES}, T, refs, reps,
                           SEG_ERR)
    rows = [[setting(*key)] + [x for p in pts.values()
                               for x in (p["ms_per_s"], p["rt"], p["err"], p["steps"], p["ncf"])]
            for key, pts in results.items()]
    head = ["setting"] + [f"{w} {c}" for w in WAVES.values()
                          for c in ("ms/s", "x real time", "err Pa", "steps/s", "ncf/s")]
    text = md_table(head, rows)
    default = results[(BDF, 5, 1e-6)]
    if best is None:
        target = Target("Model 1, N_L = N_0 = 32, within 500 Pa (the slower waveform)",
                        SEG_GOAL, 0.0, "x real time", detail="no setting within 500 Pa")
        return text, target, {}
    _, solver, order, rtol = best
    pts = results[(solver, order, rtol)]
    rt = min(p["rt"] for p in pts.values())
    cpu_rt = min(p["cpu_rt"] for p in pts.values())
    text += (f"\n\nFastest within {SEG_ERR:g} Pa on both waveforms: {setting(solver, order, rtol)}"
             f", {rt:.3g}x real time on the slower waveform, "
             f"{max(p['err'] for p in pts.values()):.0f} Pa; the default (BDF q<=5 rtol 1e-6): "
             f"{min(p['rt'] for p in default.values()):.3g}x, "
             f"{max(p['err'] for p in default.values()):.0f} Pa. Each run {T:g} s, "
             "1 ms outputs; reference: the core at rtol 1e-10.")
    target = Target("Model 1, N_L = N_0 = 32, within 500 Pa (the slower waveform)", SEG_GOAL, rt,
                    "x real time", detail=f"{setting(solver, order, rtol)}, {cpu_rt:.3g}x in "
                    f"CPU time; default {min(p['rt'] for p in default.values()):.3g}x")
    return text, target, {"solver": solver, "max_order": order, "rtol": rtol}


TRACE_RUN = """
import numpy as np
from pam.engine import core
core.simulate({params}, np.array([0.0, {T}]), rtol=1e-6)
"""


def linearised(params: dict, t: float, y: np.ndarray) -> np.ndarray:
    """Eigenvalues of the core's analytic Jacobian at (t, y)."""
    return np.linalg.eigvals(core.linearise(params, t, y)[2])


def fastest_modes(trace_lib: Path) -> str:
    """Along the default run (BDF, rtol 1e-6, 0.2 s): the Jacobian's eigenvalues at 12
    accepted steps (medians over them, the stiffest rate their maximum), the step size
    against the fastest oscillation, and how much of p2 the tight reference carries
    above 0.5-1.3 kHz (a zero-phase high-pass), against the 500 Pa the target allows."""
    from scipy import signal
    rows = []
    for wf in WAVES:
        log = WORK / f"modes_{wf}.txt"
        run_python(TRACE_RUN.format(params=seg_params(wf), T=0.2), core_lib=trace_lib,
                   PAM_STEP_TRACE=str(log))
        d = np.loadtxt(log)
        t, h = d[:, 0], d[:, 1]
        picks = np.linspace(len(t) // 4, len(t) - 1, 12).astype(int)
        ev = [linearised(seg_params(wf), t[i], d[i, 5:]) for i in picks]
        omega = np.array([e.imag.max() for e in ev])
        k = [int(np.argmax(e.imag)) for e in ev]
        damp = np.array([-e[j].real for e, j in zip(ev, k, strict=True)])
        stiff = np.array([-e.real.min() for e in ev])
        fine = 5e-6
        tt = np.arange(0.0, 0.3 + fine / 2, fine)
        p2 = core.simulate(seg_params(wf), tt, rtol=1e-10)[0]["p2"]
        hp = {}
        for lo in (500.0, 1000.0, 1300.0):
            sos = signal.butter(6, lo, "highpass", fs=1 / fine, output="sos")
            hp[lo] = float(np.abs(signal.sosfiltfilt(sos, p2)[tt >= 0.1]).max())
        hmed = float(np.median(h))
        rows.append([WAVES[wf], f"{np.median(omega) / (2 * np.pi):.0f}",
                     f"{np.median(damp):.0f}", f"{np.max(stiff):.3g}", len(t) / 0.2,
                     f"{1e6 * hmed:.1f}", f"{hmed * np.median(omega):.2f}",
                     f"{2 * np.pi / (hmed * np.median(omega)):.0f}",
                     f"{hp[500.0]:.0f} / {hp[1000.0]:.0f} / {hp[1300.0]:.0f}"])
    return md_table(["waveform", "fastest mode Hz (max Im lambda / 2 pi)",
                     "its damping 1/s (-Re)", "stiffest rate 1/s (max -Re lambda)", "steps/s",
                     "median h us", "h * omega_max", "steps per fastest period",
                     "reference p2 above 0.5 / 1 / 1.3 kHz, max Pa"], rows)
