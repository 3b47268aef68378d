"""Section 10 of docs/validation.md and its figures, from what the Bergh–Tijdeman
measurement wrote (docs/figures/bergh_tijdeman/results.json and a CSV per geometry);
the prose is in templates/.

    .venv/bin/python -m tools.docs.bergh_tijdeman --render-only
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from tools import REPO
from tools.docs import blocks
from tools.docs.bergh_tijdeman import values
from tools.docs.bergh_tijdeman.settings import DOC, GEOMETRIES, OUT, RESULTS, WRITER
from tools.docs.bergh_tijdeman.words import words
from tools.docs.figures import canvas
from tools.docs.templating import environment

TEMPLATES = environment(__file__)


def _grid(width: float, height: float) -> tuple[Figure, np.ndarray]:
    fig = canvas(width, height)
    return fig, fig.subplots(3, 4).ravel()


def _title(name: str, g: dict) -> str:
    return (f"{name}: L {g['L']:g} m, D {1e3 * g['D']:g} mm, Vv/Vt {g['ratio']:g}, "
            f"{g['p_mean'] / 1e5:g} bar")


def _finish(fig: Figure, axes: np.ndarray, xlabel: str, ylabel: str, path: Path) -> None:
    """The grid's legend (in its first panel), its outer panels' labels, and the file."""
    axes[0].legend(fontsize=7)
    for ax in axes[8:]:
        ax.set_xlabel(xlabel, fontsize=8)
    for ax in axes[::4]:
        ax.set_ylabel(ylabel, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")


def _responses(data: dict, into: Path) -> None:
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
    _finish(fig, axes, "frequency, Hz", "|p2/p12|", into / "responses.png")


def _errors(data: dict, into: Path) -> None:
    n_used = data["n_used"]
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
    _finish(fig, axes, "frequency / third inviscid resonance", "|H|/|H_exact| - 1, %",
            into / "errors.png")


def load() -> dict:
    """results.json, refused if it lacks a geometry of the settings."""
    data = json.loads(RESULTS.read_text())
    missing = set(GEOMETRIES) - set(data["geometries"])
    if missing:
        raise SystemExit(f"results.json lacks {sorted(missing)}: run the measurement")
    return data


def section(data: dict) -> str:
    n_list, convergence = values.convergence_rows(data)
    tables = {"geometries": values.geometry_rows(data), "results": values.result_rows(data),
              "n_list": n_list, "convergence": convergence,
              "quasi": values.quasi_rows(data), "decomposition": values.decomposition_rows(data),
              "checks": values.check_rows(data)}
    return TEMPLATES.get_template("section.md.j2").render(
        words(data), tables=tables, options=list(values.OPTIONS.values()))


def documents() -> dict[Path, str]:
    """The page as it is with the family's block rendered anew from results.json."""
    page = DOC.read_text() if DOC.exists() else ""
    return {DOC: blocks.replace(page, "bergh-tijdeman", WRITER, section(load()))}


def draw(into: Path = OUT) -> None:
    data = load()
    _responses(data, into)
    _errors(data, into)


def write() -> None:
    draw()
    for path, text in documents().items():
        path.write_text(text)
    print(f"wrote {DOC.relative_to(REPO)} (section 10) and {OUT.relative_to(REPO)}/")
