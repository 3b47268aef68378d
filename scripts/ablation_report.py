"""Figures and the sections of docs/validation.md (11: the orifice laws, 12: what the
new physics changes) drawn from what make_ablation.py measured in docs/figures/ablation/.

    .venv/bin/python scripts/make_ablation.py --render-only
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

import doc_blocks  # noqa: E402
from ablation_text import ablation_section, orifice_section  # noqa: E402
from make_ablation import LABELS, LEVELS, WAVEFORMS, levels_for  # noqa: E402

from pam.criteria import bands  # noqa: E402

DOC = REPO / "docs" / "validation.md"
COLORS = {"a": "C7", "b": "C0", "c": "C2", "d": "C1", "e": "C3"}


def read(path: Path) -> dict[str, np.ndarray]:
    rows = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(rows[name]) for name in rows.dtype.names}


def scans(out: Path) -> dict[str, dict[str, dict[str, np.ndarray]]]:
    """{waveform: {level: columns}} of the scans written so far."""
    found: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    for waveform in WAVEFORMS:
        for name in levels_for(waveform):
            path = out / f"scan_{waveform}_{name}.csv"
            if path.exists():
                found.setdefault(waveform, {})[name] = read(path)
    return found


def flagged(columns: dict[str, np.ndarray]) -> np.ndarray:
    return ((columns["periodic1"] == 0) | (columns["periodic2"] == 0)
            | (columns["A2_near_zero"] == 1))


def scan_bands(columns: dict[str, np.ndarray]) -> list[tuple[float, float]]:
    return bands(columns["n"], columns["undesirable"] == 1)


def _figure(rows: int, width: float, height: float) -> tuple[Figure, np.ndarray]:
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig, np.atleast_1d(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])


def band_figure(found: dict, path: Path) -> None:
    """The designer's chart: per waveform, one row per fidelity level, bars over the PWM
    frequencies to avoid (|divergence| > 50 %), crosses where a run is flagged."""
    fig, axes = _figure(len(found), 10, 1.2 + 0.55 * sum(len(v) for v in found.values()))
    for ax, (waveform, by_level) in zip(axes, found.items(), strict=True):
        names = [n for n in LEVELS if n in by_level]
        for row, name in enumerate(reversed(names)):
            c = by_level[name]
            step = float(np.median(np.diff(c["n"]))) if c["n"].size > 1 else 1.0
            spans = [(lo - step / 2, hi - lo + step) for lo, hi in scan_bands(c)]
            ax.broken_barh(spans, (row - 0.35, 0.7), color=COLORS[name], alpha=0.85)
            bad = flagged(c)
            ax.plot(c["n"][bad], np.full(bad.sum(), row), "kx", ms=4)
        ax.set_yticks(range(len(names)), [LABELS[n] for n in reversed(names)], fontsize=8)
        ax.set_ylim(-0.6, len(names) - 0.4)
        ax.set_title(f"{waveform} valve pressure, Fig. 4b geometry. Bars: PWM frequencies "
                     "to avoid, |A1 - A2|/A2 > 50 %\n(A1 Model 1, A2 Model 2, amplitudes of "
                     "p2); x: a run not periodic or A2 near zero", fontsize=9)
        ax.grid(alpha=0.3, axis="x")
    axes[-1].set_xlabel("PWM frequency n, Hz")
    axes[-1].set_xlim(0, 205)
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")


def amplitude_figure(found: dict, path: Path) -> None:
    """p2 peak to peak against n: Model 1 solid, Model 2 dashed, per level."""
    fig, axes = _figure(len(found), 10, 3.6 * len(found))
    for ax, (waveform, by_level) in zip(axes, found.items(), strict=True):
        for name in LEVELS:
            if name in by_level:
                c = by_level[name]
                ax.plot(c["n"], c["A1_Pa"] * 1e-3, "-", color=COLORS[name], lw=1.2,
                        label=f"{LABELS[name]}: Model 1")
                ax.plot(c["n"], c["A2_Pa"] * 1e-3, "--", color=COLORS[name], lw=1,
                        label="Model 2")
        ax.set_yscale("log")
        ax.set_ylabel("p2 peak to peak, kPa")
        ax.set_title(f"{waveform} valve pressure, Fig. 4b geometry", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2, loc="lower left")
    axes[-1].set_xlabel("PWM frequency n, Hz")
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")


def orifice_figure(c: dict[str, np.ndarray], path: Path) -> None:
    """Mass flow against the pressure ratio, both laws both ways, and the ratio of each
    to the paper's forward law."""
    fig, (top, bottom) = _figure(2, 8, 7)
    r = c["ratio"]
    curves = [("paper_forward", "paper, forward (= ISO 6358 with b = 0)", "k-"),
              ("paper_reverse", "paper, reverse: x (p_up/p_down)^((k-1)/2k)", "C3-"),
              ("iso_b03_forward", "ISO 6358, b = 0.3 (either way)", "C0--"),
              ("iso_b0_reverse", "ISO 6358, b = 0, reverse (= its forward)", "C7:")]
    for key, label, style in curves:
        top.plot(r, 1e3 * c[f"{key}_kg_s"], style, lw=1.4, label=label)
        with np.errstate(divide="ignore", invalid="ignore"):
            bottom.plot(r, c[f"{key}_kg_s"] / c["paper_forward_kg_s"], style, lw=1.4)
    top.set_ylabel("mass flow, g/s")
    top.set_title("default orifice (d = 8 mm, zeta = 25; C = 2.92e-8 m3/(s.Pa)), upstream "
                  "5 bar, T = 293 K; measured through the core", fontsize=9)
    top.legend(fontsize=8)
    bottom.set_ylabel("over the paper's forward flow")
    bottom.set_ylim(0.9, 1.6)
    bottom.set_xlabel("pressure ratio r = p_downstream/p_upstream")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120, format="png")


def how_reached(out: Path) -> dict[str, dict[str, int]]:
    """{"scan square c": {"simulate": sides, "periodic": sides, "simulated to 4 s": sides}}
    per scan, and per cases file over levels (c) to (e) ("cases square"): how each side
    of each run was brought to its regime (the per-side `regime1`, `regime2` columns,
    which with shooting name the sides simulated instead, or else the scan's
    `regime`)."""
    found: dict[str, dict[str, int]] = {}
    for path in sorted(out.glob("scan_*_*.csv")) + sorted(out.glob("cases_*.csv")):
        with path.open(newline="") as f:
            rows = list(csv.DictReader(f))
        if path.stem.startswith("cases"):  # only the levels with the wall memories
            rows = [r for r in rows if LEVELS[int(float(r["level"]))] in "cde"]
        counts: dict[str, int] = {}
        for row in rows:
            sides = [row.get("regime1"), row.get("regime2")]
            for side in sides if all(sides) else [row.get("regime", "simulate")] * 2:
                counts[side] = counts.get(side, 0) + 1
        found[" ".join(path.stem.split("_"))] = counts
    return found


def render(out: Path) -> None:
    found = scans(out)
    runs = json.loads((out / "runs.json").read_text()) if (out / "runs.json").exists() else {}
    cases = {w: read(out / f"cases_{w}.csv") for w in WAVEFORMS
             if (out / f"cases_{w}.csv").exists()}
    orifice = read(out / "orifice_laws.csv")
    orifice_figure(orifice, out / "orifice_laws.png")
    if found:
        band_figure(found, out / "ablation_bands.png")
        amplitude_figure(found, out / "ablation_amplitude.png")
    rel = out.relative_to(REPO / "docs") if out.is_relative_to(REPO / "docs") else out
    doc_blocks.write(DOC, "orifice-laws", "scripts/make_ablation.py",
                     orifice_section(orifice, rel))
    doc_blocks.write(DOC, "ablation", "scripts/make_ablation.py",
                     ablation_section(found, cases, runs, rel, how_reached(out)))
    print(f"wrote {DOC.relative_to(REPO)} (sections 11, 12) and {out}")
