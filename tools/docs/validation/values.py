"""The tables and derived numbers of docs/validation.md, from the measured results
(results.json) that make_validation_docs.py writes."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.signal import find_peaks

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

from make_validation_docs import CASES, MAP_N, N_EXTRA, N_LIST  # noqa: E402

from pam.criteria import divergence  # noqa: E402
from pam.model import PAPER_CASES, PAPER_DIVERGENCE  # noqa: E402
from pam.studies import validation as V  # noqa: E402


def kpa(value: float) -> str:
    return f"{value * 1e-3:.2f}"


def pct(value: float, digits: int = 1) -> str:
    return "—" if not math.isfinite(value) else f"{value:+.{digits}f} %"


def series(data: dict, case: str, key: str) -> dict[int, float]:
    entry = data["convergence"][case][key]
    return dict(zip(entry["N"], entry["amplitude"], strict=True))


def resonance_section(data: dict) -> list[str]:
    lines = ["| line | capacitance | a, m/s | Lx, m | N | f1, Hz | f1 vs (2j-1)a/(4Lx) | "
             "f1 vs sqrt(2)a/(2 pi Lx) | f2, Hz | f2 vs 3a/(4Lx) |", "|---" * 10 + "|"]
    for r in data["resonance"]:
        one = 100 * (r["f1"] / r["one_cell"] - 1) if r["N"] == 1 else math.nan
        lines.append(f"| {r['line']} | {('isothermal', 'adiabatic')[r['capacitance'] - 1]} | "
                     f"{r['a']:.1f} | {r['Lx']:.3f} | {r['N']} | {r['f1']:.3f} | "
                     f"{pct(100 * (r['f1'] / r['exact1'] - 1), 3)} | {pct(one, 3)} | "
                     + ("—" if r["N"] == 1 else f"{r['f2']:.3f}") + " | "
                     + pct(100 * (r["f2"] / r["exact2"] - 1), 3) + " |")
    pipe = {r["N"]: r for r in data["resonance"] if r["line"] == "pipeline"
            and r["capacitance"] == 1}
    errors = [abs(pipe[n]["f2"] / pipe[n]["exact2"] - 1) for n in (16, 32, 64)]
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    lines += ["", f"The error of the second mode falls by {orders[0]:.2f} and {orders[1]:.2f} "
              "binary orders from N = 16 to 32 to 64: the staggered scheme is second order "
              "for small (linear) waves. The discrete modes are those of the staggered "
              "chain, (2a/dx) sin((2j-1) pi dx/(4 Lx)) with dx = Lx/N; N = 1 gives "
              "sqrt(2) a/(2 pi Lx) exactly, which is why the one-cell line is 10 % low."]
    return lines


def front_section(data: dict) -> list[str]:
    lines = ["| line | N | largest rise before 0.85 Lx/a | rise at 1.1 Lx/a |",
             "|---|---|---|---|"]
    for r in data["front"]:
        lines.append(f"| {r['line']} | {r['N']} | {100 * r['max_before']:.3g} % | "
                     f"{100 * r['at_1_1']:.0f} % |")
    return lines


def convergence_section(data: dict) -> list[str]:
    out = []
    names = {"M1 iso doc": "Model 1 isothermal", "M1 adi doc": "Model 1 adiabatic",
             "M2 iso doc": "Model 2 isothermal", "M2 adi doc": "Model 2 adiabatic"}
    for case in CASES:
        changes = ", ".join(f"`{k}={v:g}`" for k, v in PAPER_CASES[case].items()
                            if k != "waveform") or "none"
        out += [f"### {case}" + (" (and fig5b, the same parameters)" if case == "fig4b"
                                 else ""), "", f"Changes from the defaults: {changes}.", "",
                "| N | " + " | ".join(names.values()) + " |", "|---" * 5 + "|"]
        table = {k: series(data, case, k) for k in names}
        for n in N_LIST + [N_EXTRA]:
            cells = [kpa(table[k][n]) if n in table[k] else "—" for k in names]
            out.append(f"| {n} | " + " | ".join(cells) + " |")
        row32 = [pct(100 * (table[k][64] / table[k][32] - 1), 2) for k in names]
        out.append("| change 32 → 64 | " + " | ".join(row32) + " |")
        orders = []
        for k in names:
            p, monotone = V.observed_order([table[k][n] for n in (16, 32, 64)])
            orders.append(f"{p:.2f}" + ("" if monotone else " (sign change)"))
        out.append("| observed order (16, 32, 64) | " + " | ".join(orders) + " |")
        m1 = table["M1 iso doc"]
        out += [f"| change 64 → 128 | {pct(100 * (m1[128] / m1[64] - 1), 2)} | | | |", ""]
        ci = series(data, case, "M1 iso ci")
        out += [f"CI test (the default rule, 64 samples a period): {kpa(ci[32])} → "
                f"{kpa(ci[64])} kPa, "
                f"{pct(100 * (ci[64] / ci[32] - 1), 2)}.", "",
                f"![convergence {case}](figures/validation/convergence_{case}.png)", ""]
    return out


def one_cell_rows(data: dict) -> tuple[list[str], dict[str, dict[str, float]]]:
    lines = ["| case | A1 one cell | A1 converged (N = 64) | one cell vs converged | "
             "A2 (N_L = 1) | A2 (N_L = 64) | divergence, paper's models | divergence, "
             "converged | paper's stated divergence |", "|---" * 9 + "|"]
    numbers = {}
    for case in CASES:
        m1, m2 = series(data, case, "M1 iso doc"), series(data, case, "M2 iso doc")
        row = {"one": m1[1], "conv": m1[64], "a2": m2[1], "a2c": m2[64],
               "err": 100 * (m1[1] / m1[64] - 1), "div_paper": divergence(m1[1], m2[1]),
               "div_conv": divergence(m1[64], m2[64])}
        numbers[case] = row
        stated = PAPER_DIVERGENCE.get(case)
        lines.append(f"| {case} | {kpa(row['one'])} | {kpa(row['conv'])} | "
                     f"{pct(row['err'], 0)} | {kpa(row['a2'])} | {kpa(row['a2c'])} | "
                     f"{pct(row['div_paper'], 0)} | {pct(row['div_conv'], 0)} | "
                     + ("—" if stated is None else f"+{stated:.0f} %") + " |")
    return lines, numbers


def peaks(n: list[float], amplitude: list[float]) -> str:
    idx, _ = find_peaks(np.asarray(amplitude), prominence=0.05 * max(amplitude))
    return ", ".join(f"{n[i]:.0f} Hz ({amplitude[i] * 1e-3:.0f} kPa)" for i in idx) or "none"


def map_stats(data: dict) -> dict[str, float]:
    paper = np.asarray(data["maps"]["paper"]["divergence"], dtype=float)
    conv = np.asarray(data["maps"]["converged"]["divergence"], dtype=float)
    both = np.isfinite(paper) & np.isfinite(conv)
    bad_p, bad_c = np.abs(paper) > 50, np.abs(conv) > 50
    low = np.asarray(MAP_N)[None, :] <= 15.0
    return {"agree": 100 * float(np.mean((bad_p == bad_c)[both])), "points": int(both.sum()),
            "missed": int(np.sum(bad_c & ~bad_p)), "false": int(np.sum(bad_p & ~bad_c)),
            "low_gap": float(np.nanmax(np.abs(paper - conv)[low & both])),
            "flag_p": int(np.sum(data["maps"]["paper"]["flagged"])),
            "flag_c": int(np.sum(data["maps"]["converged"]["flagged"])),
            "max_c": float(np.nanmax(conv)), "min_p": float(np.nanmin(paper)),
            "max_p": float(np.nanmax(paper))}
