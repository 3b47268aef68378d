"""The values sections 11 (the orifice laws) and 12 (its tables) of docs/validation.md
show, from the files the measurement wrote: the flows' ratios at the pressure ratios the
prose quotes, and the rows of the tables of the cases and of the scans."""

from __future__ import annotations

import math

import numpy as np

from pam.criteria import bands
from tools.docs.ablation.settings import B_VALVE, CASES, LABELS, LEVELS, iso_conductance

Columns = dict[str, np.ndarray]
K_AIR = 1.4
P_A, P_SUPPLY = 0.098e6, 0.5e6  # the defaults


def _at(c: Columns, key: str, r: float) -> float:
    return float(np.interp(r, c["ratio"], c[key]))


def orifice(c: Columns) -> dict[str, float]:
    """Section 11's numbers from orifice_laws.csv; ratios of flows as per cent."""
    inner = c["ratio"] < 0.999  # away from zero flow at r = 1
    same = float(np.max(np.abs(c["iso_b0_forward_kg_s"][inner]
                               / c["paper_forward_kg_s"][inner] - 1)))

    def reverse(r: float) -> float:
        return 100 * (_at(c, "paper_reverse_kg_s", r) / _at(c, "paper_forward_kg_s", r) - 1)

    def choked(r: float) -> float:
        return 100 * (_at(c, "iso_b03_forward_kg_s", r) / _at(c, "paper_forward_kg_s", r) - 1)

    vent = P_A / P_SUPPLY
    both = _at(c, "iso_b03_reverse_kg_s", vent) / _at(c, "paper_reverse_kg_s", vent) - 1
    return {"conductance": iso_conductance(0.008, 25.0, 287.0), "same": same,
            "exponent": (K_AIR - 1) / (2 * K_AIR), "vent": vent, "b": B_VALVE,
            "reverse_half": reverse(0.5), "reverse_vent": reverse(vent),
            "reverse_low": reverse(0.02), "choked_low": choked(0.02),
            "choked_b": choked(B_VALVE), "choked_half": choked(0.5),
            "choked_high": choked(0.99), "choked_equal": 100 * (1 / math.sqrt(1 - B_VALVE) - 1),
            "vent_both": 100 * abs(both), "vent_below": both < 0}


def band_text(n: np.ndarray, mask: np.ndarray) -> str:
    """The bands of consecutive points of `mask` along `n`, "29–55, 73–200" (Hz)."""
    return ", ".join(f"{lo:.0f}" if lo == hi else f"{lo:.0f}–{hi:.0f}"
                     for lo, hi in bands(n, mask)) or "none"


def flagged(c: Columns) -> np.ndarray:
    """The runs not periodic, or whose Model 2 amplitude is near zero."""
    return (c["periodic1"] == 0) | (c["periodic2"] == 0) | (c["A2_near_zero"] == 1)


def cases_rows(rows: Columns, names: tuple[str, ...]) -> list[list[str]]:
    """Per case: its name, then A1, A2 (kPa) and the divergence at each level of
    `names`, a divergence marked where a run is not periodic."""
    lines = []
    for i, case in enumerate(CASES):
        pick = {LEVELS[int(lv)]: j for j, lv in enumerate(rows["level"]) if rows["case"][j] == i}
        a1 = [f"{rows['A1_Pa'][pick[n]] / 1e3:.1f}" for n in names]
        a2 = [f"{rows['A2_Pa'][pick[n]] / 1e3:.1f}" for n in names]
        div = [f"{rows['divergence_percent'][pick[n]]:+.0f} %"
               + ("" if rows["periodic1"][pick[n]] and rows["periodic2"][pick[n]] else " ⚑")
               for n in names]
        lines.append([case, *a1, *a2, *div])
    return lines


def bands_rows(by_level: dict[str, Columns], runs: dict, waveform: str) -> list[list[str]]:
    """Per level of a scan: its label, bands, counts, medians, agreement with the
    fullest level and cost."""
    lines = []
    top = by_level[max(by_level, key=LEVELS.index)]
    for name in LEVELS:
        if name not in by_level:
            continue
        c = by_level[name]
        run = runs.get(f"scan {waveform} {name}", {})
        same = float(np.mean(c["undesirable"] == top["undesirable"]))
        lines.append([LABELS[name], band_text(c["n"], c["undesirable"] == 1),
                      f"{int(c['undesirable'].sum())} of {c['n'].size}",
                      f"{int(np.sum(flagged(c)))}", f"{np.median(c['A1_Pa']) / 1e3:.1f}",
                      f"{np.median(c['A2_Pa']) / 1e3:.1f}", f"{100 * same:.0f} %",
                      f"{run.get('wall_s', math.nan) / 60:.1f}",
                      f"{run.get('cpu_s_per_simulated_s', math.nan):.2f}"])
    return lines
