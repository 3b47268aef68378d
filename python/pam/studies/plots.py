"""The figures: matplotlib with the Agg backend (files only, no display needed).

Figures are made as `Figure` objects on an Agg canvas rather than through pyplot, so
nothing depends on (or changes) a global backend, and threads may plot side by side.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from pam.criteria import Comparison

UNITS = {"p2": ("p2, MPa", 1e-6), "pS": ("pS, MPa", 1e-6), "F2": ("F2, N", 1.0)}


def _figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")


def simulate(columns: Mapping[str, np.ndarray], path: Path, title: str = "") -> None:
    """pS and p2 over time (MPa), F2 (N) below."""
    fig = _figure(8, 6)
    top, bottom = fig.subplots(2, 1, sharex=True)
    t = columns["time"]
    for name in ("pS", "p2"):
        top.plot(t, columns[name] * 1e-6, label=name)
    top.set_ylabel("pressure, MPa")
    top.legend(loc="upper right")
    bottom.plot(t, columns["F2"], color="C2", label="F2")
    bottom.set_ylabel("F2, N")
    bottom.set_xlabel("time, s")
    top.set_title(title or "pam.fmu")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    _save(fig, path)


def compare(traces: Sequence[Mapping[str, np.ndarray]], labels: Sequence[str],
            quantity: str, result: Comparison, path: Path, *, horizon: float | None = None,
            title: str = "") -> None:
    """Both configurations' `quantity` over time, the measured periods marked."""
    ylabel, scale = UNITS[quantity]
    fig = _figure(8, 4.5)
    ax = fig.subplots()
    for trace, label, run, style in zip(traces, labels, (result.a, result.b), ("-", "--"),
                                        strict=True):
        keep = trace["time"] <= (horizon if horizon else np.inf) + 1e-12
        ax.plot(trace["time"][keep], trace[quantity][keep] * scale, style, label=label)
        if horizon is None or run.time <= horizon:
            state = "periodic" if run.periodic else "not periodic"
            ax.axvline(run.time, color=ax.lines[-1].get_color(), lw=0.8, alpha=0.6,
                       label=f"{label.split(' (')[0]}: verdict ({state})")
    verdict = f"divergence (A1-A2)/A2 {result.divergence:+.1f} %"
    if result.flags:
        verdict += " (" + ", ".join(result.flags) + ")"
    ax.set_title(f"{title}\n{verdict}" if title else verdict, fontsize=10)
    ax.set_xlabel("time, s")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    _save(fig, path)


def scan(name: str, values: np.ndarray, points: Sequence[Comparison], max_divergence: float,
         path: Path, *, log: bool = False, unit: str = "") -> None:
    """Divergence against the scanned value, with both amplitudes below."""
    div = np.array([p.divergence for p in points])
    a1 = np.array([p.a.amplitude for p in points]) * 1e-3
    a2 = np.array([p.b.amplitude for p in points]) * 1e-3
    flagged = np.array([bool(p.flags) for p in points])
    bad = np.array([p.undesirable(max_divergence) for p in points])
    fig = _figure(9, 6.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(values, div, "-", color="k", lw=1)
    top.plot(values[bad], div[bad], "o", ms=3, color="C3", label="undesirable")
    if flagged.any():
        top.plot(values[flagged], div[flagged], "x", color="C1",
                 label="flagged (not periodic / A2 near zero)")
    for level in (max_divergence, -max_divergence):
        top.axhline(level, color="C3", lw=0.8, ls=":")
    top.axhline(0, color="grey", lw=0.5)
    top.set_ylabel("divergence (A1-A2)/A2, %")
    top.legend(loc="upper right")
    bottom.plot(values, a1, label="A1 (Model 1)")
    bottom.plot(values, a2, "--", label="A2 (Model 2)")
    bottom.set_ylabel("peak to peak, kPa")
    bottom.set_yscale("log")
    bottom.set_xlabel(f"{name}, {unit}" if unit else name)
    bottom.legend(loc="upper right")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        if log:
            ax.set_xscale("log")
    _save(fig, path)


def heat_map(x_name: str, x: np.ndarray, y_name: str, y: np.ndarray, divergence: np.ndarray,
             flagged: np.ndarray, max_divergence: float, path: Path) -> None:
    """Divergence over two parameters; the threshold contour drawn, flags crossed."""
    fig = _figure(8, 6)
    ax = fig.subplots()
    finite = divergence[np.isfinite(divergence)]
    lo = min(float(finite.min()) if finite.size else -1.0, -1e-9)
    hi = max(float(finite.max()) if finite.size else 1.0, 1e-9)
    mesh = ax.pcolormesh(x, y, divergence, shading="nearest", cmap="RdBu_r",
                         norm=TwoSlopeNorm(vmin=lo, vcenter=0.0, vmax=hi))
    fig.colorbar(mesh, ax=ax, label="divergence (A1-A2)/A2, %")
    if x.size > 1 and y.size > 1:
        ax.contour(x, y, np.abs(divergence), levels=[max_divergence], colors="k",
                   linewidths=1)
    yy, xx = np.nonzero(flagged)
    if yy.size:
        ax.plot(x[xx], y[yy], "x", color="k", ms=4, label="flagged")
        ax.legend(loc="upper right")
    ax.set_xlabel(x_name)
    ax.set_ylabel(y_name)
    ax.set_title(f"divergence (A1-A2)/A2 over {x_name} and {y_name}; black line: "
                 f"|divergence| = {max_divergence:g} %", fontsize=10)
    _save(fig, path)


def convergence(series: Mapping[str, tuple[Sequence[int], Sequence[float]]],
                references: Mapping[str, float], path: Path, title: str = "") -> None:
    """Amplitude of p2 (kPa) against N on a log2 axis; `references` as horizontal lines."""
    fig = _figure(7, 4.5)
    ax = fig.subplots()
    for label, (n, amp) in series.items():
        ax.plot(n, np.asarray(amp) * 1e-3, "o-", ms=4, label=label)
    for i, (label, amp) in enumerate(references.items()):
        ax.axhline(amp * 1e-3, color=f"C{len(series) + i}", ls="--", lw=1, label=label)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("segments per line N")
    ax.set_ylabel("peak to peak of p2, kPa")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    _save(fig, path)
