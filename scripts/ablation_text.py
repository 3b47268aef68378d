"""The Markdown of docs/validation.md, sections 11 (the orifice laws) and 12 (what the
new physics changes), from the files make_ablation.py writes; every number is read
from them."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from make_ablation import (
    B_VALVE,
    CASES,
    LABELS,
    LEVELS,
    SEGMENTS,
    SWITCHING,
    iso_conductance,
    levels_for,
)

from pam.criteria import MAX_DIVERGENCE, RepeatRule, bands

K_AIR = 1.4
P_A, P_SUPPLY = 0.098e6, 0.5e6  # the defaults


def _at(c: dict[str, np.ndarray], key: str, r: float) -> float:
    return float(np.interp(r, c["ratio"], c[key]))


def orifice_section(c: dict[str, np.ndarray], rel: Path) -> str:
    inner = c["ratio"] < 0.999  # away from zero flow at r = 1
    same = float(np.max(np.abs(c["iso_b0_forward_kg_s"][inner]
                               / c["paper_forward_kg_s"][inner] - 1)))

    def reverse(r: float) -> float:
        return _at(c, "paper_reverse_kg_s", r) / _at(c, "paper_forward_kg_s", r) - 1

    def choked(r: float) -> float:
        return _at(c, "iso_b03_forward_kg_s", r) / _at(c, "paper_forward_kg_s", r) - 1

    vent = P_A / P_SUPPLY
    both = _at(c, "iso_b03_reverse_kg_s", vent) / _at(c, "paper_reverse_kg_s", vent) - 1
    e = (K_AIR - 1) / (2 * K_AIR)
    return "\n".join([
        "## 11. The orifice laws: the paper's and ISO 6358",
        "",
        "`orifice_S` / `orifice_1` = 2 replace the paper's law (docs/model.md, section 4) "
        "by ISO 6358's: with r = p_down/p_up, the mass flow is C rho0 p_up sqrt(T0/T) "
        "sqrt(1 − ((r − b)/(1 − b))^2) above the critical ratio b and C rho0 p_up "
        "sqrt(T0/T), choked, at r ≤ b; the same law either way. `C_S`, `C_1` default to "
        "the paper's default orifice converted, C = (pi d^2/4)/(rho0 sqrt(zeta R T0)) = "
        f"{iso_conductance(0.008, 25.0, 287.0):.3e} m3/(s.Pa) (rho0 = 1.185 kg/m3, T0 = "
        "293.15 K), with `b_S` = `b_1` = 0. Measured through the core (its output `G_S` "
        "at t = 0 with waveform 3: `pS` = `p_supply` against `p12` = `p_init`) at the "
        "default orifice, upstream 5 bar (`make_ablation.py`, `orifice_laws.csv`):",
        "",
        f"- **Forward, b = 0**: the paper's flow at every ratio (largest relative "
        f"difference {same:.1e}).",
        f"- **Reverse**: the paper's law multiplies a reverse flow by "
        f"(p_up/p_down)^((k−1)/2k) = r^(−{e:.4f}) (eqs. 21, 27 as printed); ISO 6358 has no "
        "such factor. That is where the two laws differ most at b = 0: the paper's reverse "
        f"flow is {100 * reverse(0.5):+.1f} % at r = 0.5, {100 * reverse(vent):+.1f} % at "
        f"r = {vent:.3f} (p_A/p_supply: the line at 5 bar venting through the valve to "
        f"p_A), {100 * reverse(0.02):+.0f} % at r = 0.02, unbounded as r → 0.",
        f"- **Choking, b = {B_VALVE:g}**: with the same C the ISO flow is choked below b "
        "and its ellipse is squeezed onto (b, 1), so it exceeds the paper's forward flow "
        f"at every ratio: {100 * choked(0.02):+.2f} % at r = 0.02, "
        f"{100 * choked(B_VALVE):+.1f} % at r = b, {100 * choked(0.5):+.1f} % at 0.5, "
        f"{100 * choked(0.99):+.1f} % at 0.99, tending to 1/sqrt(1 − b) − 1 = "
        f"{100 * (1 / math.sqrt(1 - B_VALVE) - 1):+.1f} % at equal pressures (and within "
        "`dp_reg` of them both laws are the same regularised linear conductance, scaled "
        f"by that factor). Venting at r = p_A/p_supply its flow is {100 * abs(both):.0f} % "
        f"{'below' if both < 0 else 'above'} the paper's reverse flow. So b = {B_VALVE:g} "
        "at the "
        "converted C is not the paper's orifice choked: it is also a conductance up to "
        "20 % larger at small pressure drops, and level (d) of section 12 has both. "
        "A catalogue's C and b are measured together; to keep the paper's small-drop "
        "conductance, C would be scaled by sqrt(1 − b).",
        "",
        f"![orifice laws]({rel}/orifice_laws.png)",
        ""])


def _bands_text(bands: list[tuple[float, float]]) -> str:
    return ", ".join(f"{lo:.0f}" if lo == hi else f"{lo:.0f}–{hi:.0f}"
                     for lo, hi in bands) or "none"


def _flags(c: dict[str, np.ndarray]) -> int:
    return int(np.sum((c["periodic1"] == 0) | (c["periodic2"] == 0) | (c["A2_near_zero"] == 1)))


def cases_table(rows: dict[str, np.ndarray], waveform: str) -> list[str]:
    names = levels_for(waveform)
    lines = ["| case | " + " | ".join(f"A1 ({n})" for n in names) + " | "
             + " | ".join(f"A2 ({n})" for n in names) + " | "
             + " | ".join(f"divergence ({n})" for n in names) + " |",
             "|---" * (1 + 3 * len(names)) + "|"]
    for i, case in enumerate(CASES):
        pick = {LEVELS[int(lv)]: j for j, lv in enumerate(rows["level"]) if rows["case"][j] == i}
        a1 = [f"{rows['A1_Pa'][pick[n]] / 1e3:.1f}" for n in names]
        a2 = [f"{rows['A2_Pa'][pick[n]] / 1e3:.1f}" for n in names]
        div = [f"{rows['divergence_percent'][pick[n]]:+.0f} %"
               + ("" if rows["periodic1"][pick[n]] and rows["periodic2"][pick[n]] else " ⚑")
               for n in names]
        lines.append(f"| {case} | " + " | ".join(a1 + a2 + div) + " |")
    return lines


def bands_table(by_level: dict[str, dict[str, np.ndarray]], runs: dict,
                waveform: str) -> list[str]:
    lines = ["| level | undesirable bands, Hz | points | flagged | A1 median, kPa | "
             "A2 median, kPa | same verdict as the most complete level | wall, min | "
             "CPU s per simulated s |", "|---" * 9 + "|"]
    top = by_level[max(by_level, key=LEVELS.index)]
    for name in LEVELS:
        if name not in by_level:
            continue
        c = by_level[name]
        run = runs.get(f"scan {waveform} {name}", {})
        same = float(np.mean(c["undesirable"] == top["undesirable"]))
        lines.append(f"| {LABELS[name]} | {_bands_text(_bands(c))} | "
                     f"{int(c['undesirable'].sum())} of {c['n'].size} | {_flags(c)} | "
                     f"{np.median(c['A1_Pa']) / 1e3:.1f} | {np.median(c['A2_Pa']) / 1e3:.1f} | "
                     f"{100 * same:.0f} % | {run.get('wall_s', math.nan) / 60:.1f} | "
                     f"{run.get('cpu_s_per_simulated_s', math.nan):.2f} |")
    return lines


def _bands(c: dict[str, np.ndarray]) -> list[tuple[float, float]]:
    return bands(c["n"], c["undesirable"] == 1)


def ablation_section(found: dict, cases: dict, runs: dict, rel: Path,
                     reached: dict[str, dict[str, int]] | None = None) -> str:
    from ablation_words import words

    tables = {f"cases {w}": cases_table(rows, w) for w, rows in cases.items()}
    tables |= {f"bands {w}": bands_table(by_level, runs, w) for w, by_level in found.items()}
    return "\n".join(words(found, cases, runs, tables, rel, {
        "b": B_VALVE, "switching": SWITCHING, "segments": SEGMENTS,
        "max_divergence": MAX_DIVERGENCE, "rule": RepeatRule().describe(),
        "c_fig6": iso_conductance(0.016, 18.0, 287.0),
        "reached": reached or {}})) + "\n"
