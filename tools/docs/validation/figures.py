"""The figures of docs/validation.md, sections 1-7, drawn from what the validation's
measurement wrote (results.json and front.csv)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.colors import SymLogNorm
from matplotlib.figure import Figure

from pam.studies import plots
from tools.docs.figures import canvas
from tools.docs.validation.settings import CONVERGED, MAP_L0, MAP_N, OUT


def figures(data: dict, into: Path) -> None:
    """Every figure the page shows but the profiles (measure.profiles draws those), into
    `into`."""
    for case, table in data["convergence"].items():
        series = {}
        for key, label in [("M1 iso doc", "Model 1, isothermal (N_L = N_0 = N)"),
                           ("M1 adi doc", "Model 1, adiabatic"),
                           ("M2 iso doc", "Model 2, isothermal (N_L = N)"),
                           ("M2 adi doc", "Model 2, adiabatic")]:
            series[label] = (table[key]["N"], table[key]["amplitude"])
        plots.convergence(series, {}, into / f"convergence_{case}.png",
                          title=f"{case}: amplitude of p2 in the periodic regime against N "
                          "(N = 1: the paper's models)")
    fig, axes = _figure(1, 1, (7, 4))
    ax = axes[0]
    front = np.genfromtxt(OUT / "front.csv", delimiter=",", names=True)
    tau = front["tau"]
    for n in (1, 8, 64):
        ax.plot(tau, front[f"rise_N{n}"], lw=1, label=f"N = {n}")
    for x in (0.85, 1.1):
        ax.axvline(x, color="grey", ls=":", lw=0.8)
    ax.axhline(0.5, color="grey", ls=":", lw=0.8)
    ax.set_xlabel("t / (Lx/a)")
    ax.set_ylabel("closed-end rise / step")
    ax.set_title("1 % pressure step into the lossless pipeline test line", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, into / "front.png")
    scan = data["frequency_scan"]
    fig, axes = _figure(1, 1, (8, 4.5))
    ax = axes[0]
    for label in [k for k in scan if k != "n"]:
        ax.plot(scan["n"], np.asarray(scan[label]) * 1e-3, "o-" if "M1" in label else "s--",
                ms=3, lw=1, label=label)
    ax.set_xscale("log")
    ax.set_xlabel("PWM frequency n, Hz")
    ax.set_ylabel("peak to peak of p2, kPa")
    ax.set_title("Fig. 4b geometry (L = L0 = 2 m), sine valve pressure", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    _save(fig, into / "frequency_scan.png")
    _map_figure(data["maps"], into)


def _figure(rows: int, cols: int, size: tuple[float, float]) -> tuple[Figure, list]:
    fig = canvas(*size)
    return fig, list(np.atleast_1d(fig.subplots(rows, cols)).ravel())


def _save(fig: Figure, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")


def _map_figure(maps: dict, into: Path) -> None:
    names = ["paper", "converged"]
    values = np.concatenate([np.ravel(maps[k]["divergence"]) for k in names])
    values = values[np.isfinite(values)]
    # symmetric-log colours: the paper's map spans -100..+600 %, the converged one
    # reaches +2000 %, and the 50 % threshold must stay visible in both
    norm = SymLogNorm(linthresh=50.0, vmin=-100.0, vmax=max(values.max(), 100.0), base=10)
    fig, axes = _figure(1, 2, (12, 4.8))
    titles = {"paper": "the paper's models: Model 1 (one cell) vs Model 2 (N_L = 1)",
              "converged": f"converged: Model 1 (N_L = N_0 = {CONVERGED}) vs Model 2 "
              f"(N_L = {CONVERGED})"}
    for ax, name in zip(axes, names, strict=True):
        div = np.asarray(maps[name]["divergence"], dtype=float)
        mesh = ax.pcolormesh(MAP_N, MAP_L0, div, shading="nearest", cmap="RdBu_r", norm=norm)
        ax.contour(MAP_N, MAP_L0, np.abs(div), levels=[50.0], colors="k", linewidths=1)
        flagged = np.asarray(maps[name]["flagged"], dtype=bool)
        yy, xx = np.nonzero(flagged)
        if yy.size:
            ax.plot(np.asarray(MAP_N)[xx], np.asarray(MAP_L0)[yy], "x", color="k", ms=4)
        ax.set_xscale("log")
        ax.set_xlabel("PWM frequency n, Hz")
        ax.set_ylabel("bladder length L0, m")
        ax.set_title(titles[name], fontsize=9)
    fig.colorbar(mesh, ax=axes, label="divergence (A1 - A2)/A2, % (contour: |divergence| = 50 %)")
    fig.savefig(into / "resonance_map.png", dpi=120, format="png", bbox_inches="tight")
