"""The closed loop's figures: one run over time, and the frequency scan beside the
paper's algorithm. matplotlib on an Agg canvas, as pam.studies.plots draws; the scan is
read through what it offers (Scanned), so that this module needs none of the studies."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Protocol

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pam.loop.metrics import Positioning


class Scanned(Protocol):
    """What the scan figure reads of a pam.loop.scan.LoopScan."""

    values: np.ndarray
    lines: tuple[str, ...]
    models: tuple[str, ...]
    max_divergence: float

    def vibration(self, line: str, model: str = ...) -> np.ndarray: ...
    def vibration_divergence(self, line: str) -> np.ndarray: ...
    def divergence(self, line: str) -> np.ndarray: ...
    def bands(self, line: str) -> list[tuple[float, float]]: ...


def _figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def run(columns: Mapping[str, np.ndarray], result: Positioning, x_target: float,
        weight: float, path: Path, title: str = "") -> None:
    """Lift, duty, bladder pressure and muscle force over time; the target, the
    positioning point, the settling time and the positioning window marked."""
    fig = _figure(9, 11)
    zoom, *axes = fig.subplots(5, 1, gridspec_kw={"height_ratios": [1, 1.2, 1, 1, 1]})
    for ax in axes[1:]:
        ax.sharex(axes[0])
    t = columns["time"]
    lift, duty, pressure, force = axes
    window = t >= result.window_start
    zoom.plot(t[window], (columns["x"][window] - result.x_inf) * 1e6, lw=0.8)
    zoom.set_ylabel("x - x_inf, um")
    zoom.grid(alpha=0.3)
    lift.plot(t, columns["x"] * 1e3, lw=0.8, label="x")
    lift.axhline(x_target * 1e3, color="C3", ls="--", lw=0.8, label="target")
    lift.axhline(result.x_inf * 1e3, color="C2", ls=":", lw=0.8,
                 label=f"positioning point {result.x_inf * 1e3:.2f} mm")
    lift.set_ylabel("lift x, mm")
    duty.step(t, columns["duty"], where="post", lw=0.8, color="C1")
    duty.set_ylabel("duty")
    duty.set_ylim(-0.05, 1.05)
    pressure.plot(t, columns["p2"] * 1e-6, lw=0.6, color="C4")
    pressure.set_ylabel("p2, MPa")
    force.plot(t, columns["F"], lw=0.6, color="C5", label="F")
    force.axhline(weight, color="k", ls="--", lw=0.8, label=f"M g = {weight:.2f} N")
    force.set_ylabel("muscle force F, N")
    force.set_xlabel("time, s")
    for ax in axes:
        ax.axvspan(result.window_start, t[-1], color="grey", alpha=0.15, lw=0)
        if np.isfinite(result.settling_time):
            ax.axvline(t[0] + result.settling_time, color="C2", lw=0.8, alpha=0.7)
        ax.grid(alpha=0.3)
    lift.legend(loc="lower right", fontsize=8)
    force.legend(loc="lower right", fontsize=8)
    settled = (f"settled {result.settling_time:.3f} s" if np.isfinite(result.settling_time)
               else "not settled")
    zoom.set_title(f"{title}\n{settled}, steady error {result.steady_error * 1e3:.2f} mm, "
                   f"vibration {result.vibration * 1e6:.1f} um peak to peak in the "
                   "positioning window (grey below, zoomed here)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")


def scan(result: Scanned, path: Path, title: str = "") -> None:
    """The load's vibration against n with each of pam.fmu's models in the loop, for
    both line models, over the frequencies the paper's algorithm calls undesirable
    (shaded); below, what the bladder's waves do to the vibration, (V1 - V2)/V2,
    beside what they do to p2, the paper's (A1 - A2)/A2."""
    fig = _figure(9, 8)
    top, bottom = fig.subplots(2, 1, sharex=True)
    n = result.values
    shades = {"one-cell": {"color": "C0", "alpha": 0.10},
              "converged": {"color": "C3", "alpha": 0.10, "hatch": "//"}}
    width = np.diff(n).min() / 2 if n.size > 1 else 1.0
    for i, line in enumerate(result.lines):
        color = f"C{3 * i}"
        for model, style in zip(result.models, ("o-", "x--"), strict=True):
            top.plot(n, result.vibration(line, model) * 1e6, style, ms=3, color=color,
                     lw=1 if style == "o-" else 0.8, label=f"{model} loop, {line}")
        for lo, hi in result.bands(line):
            for ax in (top, bottom):
                ax.axvspan(lo - width, hi + width, lw=0, **shades[line])
        bottom.plot(n, result.vibration_divergence(line), "o-", ms=3, color=color,
                    label=f"load vibration (V1-V2)/V2, {line}")
        bottom.plot(n, result.divergence(line), ":", color=color, lw=1.2,
                    label=f"p2, the paper's (A1-A2)/A2, {line}")
    for level in (result.max_divergence, -result.max_divergence):
        bottom.axhline(level, color="k", lw=0.8, ls="--")
    top.set_yscale("log")
    top.set_ylabel("load vibration, um peak to peak")
    top.set_title(title + "\nshaded: undesirable by the paper's algorithm "
                  f"(|divergence| > {result.max_divergence:g} %; plain one-cell, hatched "
                  "converged)", fontsize=9)
    bottom.set_yscale("symlog", linthresh=100)
    bottom.set_ylabel("Model 1 against Model 2, %")
    bottom.set_xlabel("PWM frequency n, Hz")
    for ax in (top, bottom):
        ax.grid(alpha=0.3, which="both")
        ax.set_xscale("log")
        ax.legend(loc="best", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")
