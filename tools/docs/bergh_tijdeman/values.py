"""The Markdown of docs/validation.md, section 10, from results.json
(make_bergh_tijdeman.py): the tables, and the statements whose numbers they hold."""

from __future__ import annotations

import math

TARGET_RMS, TARGET_AMPLITUDE, TARGET_FREQUENCY = 0.05, 0.03, 0.01
OPTIONS = {"11": "friction 1, capacitance 1", "12": "friction 1, capacitance 2",
           "21": "friction 2, capacitance 1", "22": "friction 2, capacitance 2"}


def pct(x: float | None, digits: int = 2) -> str:
    if x is None or not math.isfinite(x):
        return "—"
    if abs(x) >= 10:  # an undamped resonance: the grid, not the model, sets the number
        return f"{'+' if x > 0 else '-'}>1000 %"
    return f"{100 * x:+.{digits}f} %"


def worst(m: dict, field: str) -> float | None:
    """The largest error of `field` over the matched peaks, signed; None if none."""
    values = [p[field] for p in m["peaks"] if p[field] is not None]
    return max(values, key=abs) if values else None


def meets(m: dict) -> bool:
    amplitude, frequency = worst(m, "amplitude_error"), worst(m, "frequency_error")
    missing = any(p["amplitude_error"] is None for p in m["peaks"])
    return (m["rms"] <= TARGET_RMS and not missing and m["extra_peaks"] == 0
            and (amplitude is None or abs(amplitude) <= TARGET_AMPLITUDE)
            and (frequency is None or abs(frequency) <= TARGET_FREQUENCY))


def _peaks_cells(m: dict) -> list[str]:
    cells = []
    for i in range(3):
        if i < len(m["peaks"]):
            p = m["peaks"][i]
            cells.append(f"{pct(p['amplitude_error'])}, {pct(p['frequency_error'])}")
        else:
            cells.append("no peak")
    return cells


def geometry_table(data: dict) -> list[str]:
    lines = ["| | L, m | D, mm | Vv/Vt | p_m, bar | inviscid f1, f2, f3, Hz | Wo there | "
             "reference peaks, Hz | Wo there | band, Hz |", "|---" * 10 + "|"]
    for name, g in data["geometries"].items():
        peaks = g["full"][str(data["n_used"])]["peaks"]
        freqs = ", ".join(f"{p['freq']:.1f}" for p in peaks) or "none (overdamped)"
        wos = ", ".join(f"{p['wo']:.1f}" for p in peaks) or "—"
        lines.append(
            f"| {name} | {g['L']:g} | {1e3 * g['D']:g} | {g['ratio']:g} | {g['p_mean'] / 1e5:g} "
            f"| {', '.join(f'{f:.1f}' for f in g['lossless'])} "
            f"| {', '.join(f'{w:.1f}' for w in g['wo_lossless'])} "
            f"| {freqs} | {wos} "
            f"| {g['band'][0]:.2g}–{g['band'][1]:.0f} |")
    return lines


def results_table(data: dict, key: str = "full", n: str | None = None) -> list[str]:
    lines = ["| | rms | peak 1: amplitude, frequency | peak 2 | peak 3 | targets |",
             "|---" * 6 + "|"]
    for name, g in data["geometries"].items():
        m = g[key][n or str(data["n_used"])] if key == "full" else g[key]
        extra = f" ({m['extra_peaks']} extra peak)" if m["extra_peaks"] else ""
        lines.append(f"| {name} | {100 * m['rms']:.2f} % | " + " | ".join(_peaks_cells(m))
                     + f" | {'met' if meets(m) else 'missed'}{extra} |")
    return lines


def convergence_table(data: dict) -> list[str]:
    n_list = list(next(iter(data["geometries"].values()))["full"])
    lines = ["| | " + " | ".join(f"rms, N = {n}" for n in n_list)
             + f" | largest change of a peak error, N = {n_list[-2]} → {n_list[-1]}: "
             "amplitude, frequency | wall, s (N = " + ", ".join(n_list) + ") |",
             "|---" * (len(n_list) + 3) + "|"]
    for name, g in data["geometries"].items():
        a, b = g["full"][n_list[-2]], g["full"][n_list[-1]]
        d_amp = max((abs(q["amplitude_error"] - p["amplitude_error"])
                     for p, q in zip(a["peaks"], b["peaks"], strict=True)
                     if p["amplitude_error"] is not None
                     and q["amplitude_error"] is not None), default=None)
        d_freq = max((abs(q["frequency_error"] - p["frequency_error"])
                      for p, q in zip(a["peaks"], b["peaks"], strict=True)
                      if p["frequency_error"] is not None
                      and q["frequency_error"] is not None), default=None)
        change = ("—" if d_amp is None else
                  f"{100 * d_amp:.3f} %, {100 * d_freq:.3f} %")
        lines.append(f"| {name} | " + " | ".join(f"{100 * g['full'][n]['rms']:.2f} %"
                                                  for n in n_list)
                     + f" | {change} | "
                     + ", ".join(f"{g['full'][n]['wall_s']:.1f}" for n in n_list) + " |")
    return lines


def quasi_table(data: dict) -> list[str]:
    lines = ["| | " + " | ".join(OPTIONS.values()) + " |", "|---" * 5 + "|"]
    for name, g in data["geometries"].items():
        cells = []
        for key in OPTIONS:
            m = g["quasi"][key]
            rms = f"{100 * m['rms']:.0f} %" if m["rms"] < 10 else ">1000 %"
            cells.append(f"{rms}; {pct(worst(m, 'amplitude_error'), 0)}; "
                         f"{pct(worst(m, 'frequency_error'), 1)}"
                         + ("" if meets(m) else " ✗"))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def decomposition_table(data: dict) -> list[str]:
    lines = ["| | kernels alone vs exact: rms; worst peak amplitude, frequency | core vs "
             "kernels (the grid, N = " + str(data["n_used"]) + ") | closed volume vs long "
             "cylinder |", "|---" * 4 + "|"]
    for name, g in data["geometries"].items():
        cells = [f"{100 * g[k]['rms']:.2f} %; {pct(worst(g[k], 'amplitude_error'))}, "
                 f"{pct(worst(g[k], 'frequency_error'))}" for k in ("kernels", "grid",
                                                                   "end_caps")]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def stokes_reynolds(check: dict, data: dict) -> float:
    """U delta_s/nu, delta_s = sqrt(2 nu/omega), of a check's largest velocity: Re
    delta_s/D."""
    g = data["geometries"][check["geometry"]]
    nu = 1.81e-5 * 287.0 * 293.0 / g["p_mean"]  # the FMU's mu, R, T_S
    return check["reynolds"] * math.sqrt(2 * nu / (2 * math.pi * check["freq"])) / g["D"]


def checks_table(data: dict) -> list[str]:
    lines = ["| | N | f, Hz | delta/p_m | \\|H\\| small signal | \\|H\\| time domain | "
             "amplitude | phase, deg | Re | U delta_s/nu | periods | wall, s |",
             "|---" * 12 + "|"]
    for c in data["checks"]:
        state = "" if c["settled"] else " (not settled)"
        lines.append(f"| {c['geometry']} | {c['N']} | {c['freq']:.2f} | {c['delta']:g} | "
                     f"{c['small_signal_abs']:.5f} | {c['time_abs']:.5f} | "
                     f"{100 * c['amplitude_error']:+.4f} % | {c['phase_error_deg']:+.4f} | "
                     f"{c['reynolds']:.0f} | {stokes_reynolds(c, data):.0f} | "
                     f"{c['periods']}{state} | {c['wall_s']:.1f} |")
    return lines


def section(data: dict) -> str:
    from bergh_tijdeman_words import words

    return "\n".join(words(data, {
        "geometries": geometry_table(data), "results": results_table(data),
        "convergence": convergence_table(data), "quasi": quasi_table(data),
        "decomposition": decomposition_table(data), "checks": checks_table(data)})) + "\n"
