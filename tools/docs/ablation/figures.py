"""The figures of docs/validation.md, sections 11 and 12, drawn from the files the
ablation's measurement wrote: the designer's chart of bands by fidelity, the amplitudes
against n, and the two orifice laws."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from pam.criteria import bands
from tools.docs.ablation.settings import LABELS, LEVELS
from tools.docs.ablation.values import Columns, flagged
from tools.docs.figures import canvas

COLORS = {"a": "C7", "b": "C0", "c": "C2", "d": "C1", "e": "C3"}


def _column(rows: int, width: float, height: float) -> tuple[Figure, np.ndarray]:
    fig = canvas(width, height)
    return fig, np.atleast_1d(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])


def band_figure(found: dict[str, dict[str, Columns]], path: Path) -> None:
    """The designer's chart: per waveform, one row per fidelity level, bars over the PWM
    frequencies to avoid (|divergence| > 50 %), crosses where a run is flagged."""
    fig, axes = _column(len(found), 10, 1.2 + 0.55 * sum(len(v) for v in found.values()))
    for ax, (waveform, by_level) in zip(axes, found.items(), strict=True):
        names = [n for n in LEVELS if n in by_level]
        for row, name in enumerate(reversed(names)):
            c = by_level[name]
            step = float(np.median(np.diff(c["n"]))) if c["n"].size > 1 else 1.0
            spans = [(lo - step / 2, hi - lo + step)
                     for lo, hi in bands(c["n"], c["undesirable"] == 1)]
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


def amplitude_figure(found: dict[str, dict[str, Columns]], path: Path) -> None:
    """p2 peak to peak against n: Model 1 solid, Model 2 dashed, per level."""
    fig, axes = _column(len(found), 10, 3.6 * len(found))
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


def orifice_figure(c: Columns, path: Path) -> None:
    """Mass flow against the pressure ratio, both laws both ways, and the ratio of each
    to the paper's forward law."""
    fig, (top, bottom) = _column(2, 8, 7)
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
