"""The figures and section 10 of docs/validation.md, drawn from what
make_bergh_tijdeman.py measured (docs/figures/bergh_tijdeman/results.json).

    .venv/bin/python scripts/make_bergh_tijdeman.py --render-only
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

import doc_blocks  # noqa: E402
from bergh_tijdeman_text import section  # noqa: E402
from make_bergh_tijdeman import GEOMETRIES, OUT  # noqa: E402

DOC = REPO / "docs" / "validation.md"


def _grid(width: float, height: float) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig, fig.subplots(3, 4).ravel()


def _title(name: str, g: dict) -> str:
    return (f"{name}: L {g['L']:g} m, D {1e3 * g['D']:g} mm, Vv/Vt {g['ratio']:g}, "
            f"{g['p_mean'] / 1e5:g} bar")


def figures(data: dict) -> None:
    n_used = data["n_used"]
    fig, axes = _grid(15, 9.5)
    for ax, (name, g) in zip(axes, data["geometries"].items(), strict=True):
        c = np.genfromtxt(OUT / f"{name}.csv", delimiter=",", names=True)
        ax.semilogy(c["freq_Hz"], c["exact_abs"], "k-", lw=1.4, label="Bergh-Tijdeman, exact")
        ax.semilogy(c["freq_Hz"], c[f"core_N{n_used}_abs"], "C0--", lw=1.2,
                    label="core, friction 3, capacitance 3")
        ax.semilogy(c["freq_Hz"], c["core_f2c1_abs"], "C1:", lw=1.2,
                    label="core, friction 2, capacitance 1")
        ax.semilogy(c["freq_Hz"], c["core_f2c2_abs"], "C2:", lw=1.2,
                    label="core, friction 2, capacitance 2")
        ax.set_title(_title(name, g), fontsize=8)
        ax.grid(alpha=0.3, which="both")
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7)
    for ax in axes[8:]:
        ax.set_xlabel("frequency, Hz", fontsize=8)
    for ax in axes[::4]:
        ax.set_ylabel("|p2/p12|", fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "responses.png", dpi=110, format="png")

    fig, axes = _grid(15, 9.5)
    for ax, (name, g) in zip(axes, data["geometries"].items(), strict=True):
        c = np.genfromtxt(OUT / f"{name}.csv", delimiter=",", names=True)
        x = c["freq_Hz"] / g["lossless"][2]
        for key, style, label in [(f"core_N{n_used}_abs", "C0-", f"core, N = {n_used}"),
                                  ("core_N32_abs", "C0:", "core, N = 32"),
                                  ("kernels_abs", "C2--", "kernels alone (no grid)"),
                                  ("end_caps_abs", "C3-.", "closed volume (end caps)")]:
            ax.plot(x, 100 * (c[key] / c["exact_abs"] - 1), style, lw=1.1, label=label)
        ax.axhline(0, color="grey", lw=0.5)
        for level in (-5, 5):
            ax.axhline(level, color="grey", lw=0.6, ls=":")
        ax.set_ylim(-12, 12)
        ax.set_title(_title(name, g), fontsize=8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7)
    for ax in axes[8:]:
        ax.set_xlabel("frequency / third inviscid resonance", fontsize=8)
    for ax in axes[::4]:
        ax.set_ylabel("|H|/|H_exact| - 1, %", fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "errors.png", dpi=110, format="png")


def render(data: dict) -> None:
    missing = set(GEOMETRIES) - set(data["geometries"])
    if missing:
        raise SystemExit(f"results.json lacks {sorted(missing)}: run the measurement")
    figures(data)
    doc_blocks.write(DOC, "bergh-tijdeman", "scripts/make_bergh_tijdeman.py", section(data))
    print(f"wrote {DOC.relative_to(REPO)} (section 10) and {OUT.relative_to(REPO)}/")
