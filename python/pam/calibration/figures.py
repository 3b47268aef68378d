"""The figures of calibration: a fit's data, fit and residuals (fit.png), and a scan
with its uncertainty (scan.png): each scanned value shaded by the probability that it is
undesirable, the divergence and the amplitudes with their 5-95 % ranges."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pam.calibration.fit import Fit
from pam.loop import LoopScan

UNIT = {"p2": ("kPa", 1e-3), "x": ("mm", 1e3)}


def fit_figure(result: Fit, path: Path, start: float = 0.0) -> None:
    """Per channel: the data and the fit over time, and the residuals below them."""
    channels = list(result.measured)
    fig = Figure(figsize=(9, 3.2 * len(channels)), constrained_layout=True)
    FigureCanvasAgg(fig)
    axes = fig.subplots(2 * len(channels), 1, sharex=True,
                        gridspec_kw={"height_ratios": [3, 1] * len(channels)})
    t = result.samples + start
    for k, ch in enumerate(channels):
        unit, factor = UNIT[ch]
        top, bottom = axes[2 * k], axes[2 * k + 1]
        top.plot(t, factor * result.measured[ch], ".", ms=1.5, color="0.55", label="data")
        top.plot(t, factor * result.predicted[ch], lw=1.0, color="C0", label="fit")
        top.set_ylabel(f"{ch} ({unit})")
        top.legend(loc="best", fontsize=8)
        resid = factor * (result.measured[ch] - result.predicted[ch])
        bottom.plot(t, resid, lw=0.6, color="C3")
        bottom.axhline(0.0, color="0.3", lw=0.6)
        bottom.set_ylabel(f"residual ({unit})")
        rms = float(np.sqrt(np.mean(resid ** 2)))
        bottom.set_title(f"{ch}: residual RMS {rms:.3g} {unit}", fontsize=8, loc="left")
    axes[-1].set_xlabel("time (s)")
    fig.savefig(path, dpi=110)


def scan_figure(name: str, unit: str, values: np.ndarray, nominal: Mapping[str, np.ndarray],
                spread: Mapping[str, np.ndarray], max_divergence: float, path: Path,
                samples: int, log: bool = False) -> None:
    """`nominal`: the scan at the estimates (scan.csv's columns); `spread`: the
    uncertainty columns (p_undesirable and the 5/95 % points)."""
    fig = Figure(figsize=(9, 7.5), constrained_layout=True)
    FigureCanvasAgg(fig)
    top, middle, bottom = fig.subplots(3, 1, sharex=True,
                                       gridspec_kw={"height_ratios": [3, 1.2, 3]})
    p = np.asarray(spread["p_undesirable"], dtype=float)
    edges = _edges(values, log)
    for ax in (top, middle, bottom):
        for k in np.flatnonzero(p > 0):
            ax.axvspan(edges[k], edges[k + 1], color="C3", alpha=0.45 * float(p[k]), lw=0)
        ax.grid(alpha=0.3)
        if log:
            ax.set_xscale("log")
    top.fill_between(values, spread["divergence_p05_percent"],
                     spread["divergence_p95_percent"], color="0.6", alpha=0.5,
                     label="5-95 % of the drawn sets")
    top.plot(values, nominal["divergence_percent"], color="k", lw=1, label="at the estimates")
    for level in (max_divergence, -max_divergence):
        top.axhline(level, color="C3", lw=0.8, ls=":")
    top.set_ylabel("divergence (A1-A2)/A2, %")
    top.legend(loc="upper right", fontsize=8)
    top.set_title(f"shading: probability of being undesirable over {samples} parameter sets "
                  "drawn from the fit", fontsize=9)
    middle.step(values, p, where="mid", color="C3")
    middle.set_ylim(-0.02, 1.02)
    middle.set_ylabel("P(undesirable)")
    for side, style, label in (("A1", "-", "A1 (Model 1)"), ("A2", "--", "A2 (Model 2)")):
        bottom.fill_between(values, 1e-3 * spread[f"{side}_p05_Pa"],
                            1e-3 * spread[f"{side}_p95_Pa"], alpha=0.3)
        bottom.plot(values, 1e-3 * nominal[f"{side}_Pa"], style, label=label)
    bottom.set_yscale("log")
    bottom.set_ylabel("peak to peak, kPa")
    bottom.set_xlabel(f"{name}, {unit}" if unit else name)
    bottom.legend(loc="upper right", fontsize=8)
    fig.savefig(path, dpi=110)


def _edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges halfway between the scanned values (geometrically, on a log axis)."""
    v = np.log(values) if log else np.asarray(values, dtype=float)
    mid = 0.5 * (v[1:] + v[:-1])
    first = v[0] - (mid[0] - v[0]) if v.size > 1 else v[0] - 0.5
    last = v[-1] + (v[-1] - mid[-1]) if v.size > 1 else v[0] + 0.5
    edges = np.concatenate([[first], mid, [last]])
    return np.exp(edges) if log else edges


def loop_scan_figure(result: LoopScan, spread: Mapping[str, np.ndarray], path: Path,
                     title: str, samples: int) -> None:
    """Per line model: the load's vibration with Model 1 and Model 2 at the estimates,
    their 5-95 % ranges over the drawn sets, and each frequency shaded by the
    probability that the paper's algorithm calls it undesirable there."""
    lines = list(result.lines)
    fig = Figure(figsize=(9, 3.6 * len(lines)), constrained_layout=True)
    FigureCanvasAgg(fig)
    axes = np.atleast_1d(fig.subplots(len(lines), 1, sharex=True))
    values = np.asarray(result.values, dtype=float)
    edges = _edges(values, log=True)
    for ax, line in zip(axes, lines, strict=True):
        tag = line.replace("-", "_")
        p = np.asarray(spread[f"{tag}_p_undesirable"], dtype=float)
        for k in np.flatnonzero(p > 0):
            ax.axvspan(edges[k], edges[k + 1], color="C3", alpha=0.3 * float(p[k]), lw=0)
        for model, style in (("1", "-"), ("2", "--")):
            ax.fill_between(values, 1e3 * spread[f"{tag}_m{model}_vibration_p05_m"],
                            1e3 * spread[f"{tag}_m{model}_vibration_p95_m"], alpha=0.3)
            ax.plot(values, 1e3 * result.vibration(line, f"Model {model}"), style,
                    label=f"Model {model} at the estimates")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylabel("load vibration, mm p-p")
        ax.set_title(f"{line} lines; shading: P(undesirable) over {samples} drawn sets",
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("n, Hz")
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=110)
