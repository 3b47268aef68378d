"""The tables and derived numbers of docs/validation.md, sections 1-5, from
results.json: the resonances, the front, the convergence per case and the one-cell
model against the converged one, as the template shows them."""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import find_peaks

from pam.criteria import divergence
from pam.model import PAPER_CASES, PAPER_DIVERGENCE
from pam.studies import validation as V
from tools.docs.validation.settings import CASES, MAP_N, N_EXTRA, N_LIST

SERIES = {"M1 iso doc": "Model 1 isothermal", "M1 adi doc": "Model 1 adiabatic",
          "M2 iso doc": "Model 2 isothermal", "M2 adi doc": "Model 2 adiabatic"}


def kpa(value: float) -> str:
    return f"{value * 1e-3:.2f}"


def pct(value: float, digits: int = 1) -> str:
    return "—" if not math.isfinite(value) else f"{value:+.{digits}f} %"


def series(data: dict, case: str, key: str) -> dict[int, float]:
    entry = data["convergence"][case][key]
    return dict(zip(entry["N"], entry["amplitude"], strict=True))


def resonance(data: dict) -> dict:
    """Section 1's rows, and the binary orders by which the second mode's error falls."""
    rows = []
    for r in data["resonance"]:
        one = 100 * (r["f1"] / r["one_cell"] - 1) if r["N"] == 1 else math.nan
        rows.append([r["line"], ("isothermal", "adiabatic")[r["capacitance"] - 1],
                     f"{r['a']:.1f}", f"{r['Lx']:.3f}", str(r["N"]), f"{r['f1']:.3f}",
                     pct(100 * (r["f1"] / r["exact1"] - 1), 3), pct(one, 3),
                     "—" if r["N"] == 1 else f"{r['f2']:.3f}",
                     pct(100 * (r["f2"] / r["exact2"] - 1), 3)])
    pipe = {r["N"]: r for r in data["resonance"] if r["line"] == "pipeline"
            and r["capacitance"] == 1}
    errors = [abs(pipe[n]["f2"] / pipe[n]["exact2"] - 1) for n in (16, 32, 64)]
    return {"rows": rows, "orders": [math.log2(errors[i] / errors[i + 1]) for i in range(2)]}


def front(data: dict) -> list[list[str]]:
    return [[r["line"], str(r["N"]), f"{100 * r['max_before']:.3g} %",
             f"{100 * r['at_1_1']:.0f} %"] for r in data["front"]]


def convergence(data: dict) -> list[dict]:
    """Per case: its changes from the defaults, the amplitudes (kPa) by N and series,
    the last changes and observed orders, and the CI test's rule at N = 32 and 64."""
    out = []
    for case in CASES:
        table = {k: series(data, case, k) for k in SERIES}
        rows = [[str(n)] + [kpa(table[k][n]) if n in table[k] else "—" for k in SERIES]
                for n in N_LIST + [N_EXTRA]]
        orders = []
        for k in SERIES:
            p, monotone = V.observed_order([table[k][n] for n in (16, 32, 64)])
            orders.append({"order": f"{p:.2f}", "monotone": monotone})
        m1, ci = table["M1 iso doc"], series(data, case, "M1 iso ci")
        out.append({"case": case, "changes": [f"{k}={v:g}" for k, v in PAPER_CASES[case].items()
                                              if k != "waveform"],
                    "rows": rows, "orders": orders,
                    "change32": [pct(100 * (table[k][64] / table[k][32] - 1), 2) for k in SERIES],
                    "change128": pct(100 * (m1[128] / m1[64] - 1), 2),
                    "ci": (kpa(ci[32]), kpa(ci[64]), pct(100 * (ci[64] / ci[32] - 1), 2))})
    return out


def one_cell(data: dict) -> tuple[list[list[str]], dict[str, dict[str, float]]]:
    """Section 5's rows, and its numbers by case."""
    lines, numbers = [], {}
    for case in CASES:
        m1, m2 = series(data, case, "M1 iso doc"), series(data, case, "M2 iso doc")
        row = {"one": m1[1], "conv": m1[64], "a2": m2[1], "a2c": m2[64],
               "err": 100 * (m1[1] / m1[64] - 1), "div_paper": divergence(m1[1], m2[1]),
               "div_conv": divergence(m1[64], m2[64])}
        numbers[case] = row
        stated = PAPER_DIVERGENCE.get(case)
        lines.append([case, kpa(row["one"]), kpa(row["conv"]), pct(row["err"], 0),
                      kpa(row["a2"]), kpa(row["a2c"]), pct(row["div_paper"], 0),
                      pct(row["div_conv"], 0), "—" if stated is None else f"+{stated:.0f} %"])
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
