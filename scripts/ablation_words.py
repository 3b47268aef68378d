"""The prose of docs/validation.md, section 12, around the tables of ablation_text.py;
every number in it is read from the files make_ablation.py writes."""

from __future__ import annotations

import datetime
from pathlib import Path

import numpy as np
from make_ablation import (
    CASES,
    COLD_START,
    FALLBACK,
    FALLBACK_D,
    LABELS,
    LEVELS,
    OUT,
    RESIDUAL_GATE,
    WAVEFORMS,
    fallback_seconds,
    levels_for,
)
from scipy import signal

from pam.analysis import bands
from pam.cases import PAPER_CASES
from pam.scan import model_pair


def _medians(by_level: dict, key: str, lo: str, hi: str) -> str:
    return (f"{np.median(by_level[lo][key]) / 1e3:.1f} → "
            f"{np.median(by_level[hi][key]) / 1e3:.1f} kPa")


def _finished(runs: dict) -> str:
    stamps = [entry["when"] for entry in runs.values() if "when" in entry]
    if stamps:
        return max(stamps)
    mtime = (OUT / "runs.json").stat().st_mtime if (OUT / "runs.json").exists() else 0.0
    return datetime.datetime.fromtimestamp(mtime, datetime.timezone.utc).isoformat(
        timespec="seconds")


def _flagged(c: dict[str, np.ndarray]) -> np.ndarray:
    return (c["periodic1"] == 0) | (c["periodic2"] == 0) | (c["A2_near_zero"] == 1)


def _hz(text: str) -> str:
    return text if text == "none" else f"{text} Hz"


def _acceptable(c: dict[str, np.ndarray]) -> str:
    ok = (c["undesirable"] == 0) & ~_flagged(c)
    return f"{_hz(_band_text(c, ok))} ({int(ok.sum())} of {c['n'].size} points)"


def _band_text(c: dict[str, np.ndarray], mask: np.ndarray) -> str:
    return ", ".join(f"{a:.0f}" if a == b else f"{a:.0f}–{b:.0f}"
                     for a, b in bands(c["n"], mask)) or "none"


def _maxima(c: dict[str, np.ndarray]) -> str:
    """Where Model 1's amplitude peaks over n (prominent local maxima)."""
    a = np.log(np.maximum(c["A1_Pa"], 1.0))
    found, _ = signal.find_peaks(a, prominence=0.15)
    # a flagged run (the one-cell model's solver noise at high n) has no peak to speak of
    kept = [i for i in found if c["periodic1"][i] == 1]
    return ", ".join(f"{c['n'][i]:.0f}" for i in kept) or "none"


def _steps(waveform: str, by_level: dict) -> list[str]:
    """One line per step between consecutive levels present."""
    present = [n for n in LEVELS if n in by_level]
    out = [f"- {waveform}: Model 1's amplitude peaks (n, Hz) at "
           + "; ".join(f"{LABELS[n][:3]} {_maxima(by_level[n])}" for n in present) + "."]
    for lo, hi in zip(present, present[1:], strict=False):
        a, b = by_level[lo], by_level[hi]
        gained = (b["undesirable"] == 1) & (a["undesirable"] == 0)
        lost = (b["undesirable"] == 0) & (a["undesirable"] == 1)
        out.append(f"- {waveform}, {LABELS[lo][:3]} → {LABELS[hi][:3]}: median A1 "
                   f"{_medians(by_level, 'A1_Pa', lo, hi)}, A2 "
                   f"{_medians(by_level, 'A2_Pa', lo, hi)}; "
                   f"undesirable from {int(a['undesirable'].sum())} to "
                   f"{int(b['undesirable'].sum())} points; newly undesirable: "
                   f"{_hz(_band_text(b, gained))}; no longer: {_hz(_band_text(b, lost))}.")
    return out


def _cases_words(rows: dict[str, np.ndarray], waveform: str) -> list[str]:
    def value(case: int, level: str, key: str) -> float:
        pick = (rows["case"] == case) & (rows["level"] == LEVELS.index(level))
        return float(rows[key][pick][0])

    present = sorted({LEVELS[int(v)] for v in rows["level"]}, key=LEVELS.index)
    lines = []
    for lo, hi in zip(present, present[1:], strict=False):
        ratio = [value(i, hi, "A1_Pa") / value(i, lo, "A1_Pa") - 1 for i in range(len(CASES))]
        div = [value(i, hi, "divergence_percent") for i in range(len(CASES))]
        lines.append(f"{LABELS[lo][:3]} → {LABELS[hi][:3]}: A1 {100 * min(ratio):+.0f} to "
                     f"{100 * max(ratio):+.0f} % over the cases; divergence then "
                     f"{min(div):+.0f} to {max(div):+.0f} %.")
    return [f"- {waveform}: " + " ".join(lines)]


# What the simulated rule does to the levels with wall memory, measured against runs
# simulated to 4 s and against the periodic regime (docs/periodic.md)
def _early(reached: dict[str, dict[str, int]]) -> list[str]:
    # the scans with the wall memories, and the cases' levels with them, that the
    # simulated rule brought to their regime: it stops before their slow modes settle
    scans = [key for key, counts in reached.items()
             if (key.startswith("cases") or key.split()[-1] in "cde")
             and counts.get("simulate")]
    if not scans:
        return []
    return [
        f"**Caveat: {_names(scans)} below were reached by the simulated rule, which stops "
        "too early with the wall memories.** They add slow modes (Floquet multipliers up "
        "to 0.98 per PWM period), so that a period repeats the one before within the "
        "rule's 0.5 % while the amplitude is still moving. Measured at the Fig. 4b "
        "geometry, square valve, against the same runs simulated to 4 s: at 40 Hz, level "
        "(c), the rule's Model 1 amplitude is 2.6 % and its Model 2 amplitude 5.3 % above "
        "the 4 s run's, at level (e) Model 1 2.1 %; at 100 Hz, level (e), Model 1 21 % "
        "above (152.9 against 126.8 kPa). The periodic regime (shooting) is within 0.2 % "
        "of the 4 s runs at those points where it finds the orbit. Over the whole square "
        "scan at level (c), the rule's 40-point scan against the 200-point scan by "
        "shooting (interpolated at the rule's frequencies): Model 2 amplitudes 0.5 to "
        "9.9 % high, median 5.4 %. Where the lines are wider it is worse: at fig6a's 40 mm "
        "bladder the slowest mode relaxes in about 7 s (multiplier 0.969 to 0.992 per "
        "period at 15 Hz), and Model 2 at level (c), square valve, simulated to 8 s is "
        "5.5 % above the same run to 32 s (118.7 against 112.5 kPa; shooting 111.9). "
        "The square cases at levels (c) to (e), the rule's values against shooting (and "
        "the long run where it found no orbit): at the 10 mm lines Model 1 -0.4 to "
        "+13.8 %, Model 2 +5.4 to +8.8 %; at fig6a/b's 40 mm bladder Model 1 -0.2 to "
        "+50.5 %, Model 2 +16.5 to +22.4 %. "
        "Until these are "
        "regenerated with `scripts/make_ablation.py --regime periodic`, their amplitudes "
        "carry errors of a few per cent, up to 21 %, and the bands near their edges with "
        "them.",
        "",
    ]


def _name(key: str) -> str:
    """"scan square c" as "the square scan at level (c)", "cases sine" likewise."""
    kind, waveform, *level = key.split()
    if kind == "cases":
        return f"the {waveform} cases' levels (c) to ({levels_for(waveform)[-1]})"
    return f"the {waveform} scan at level ({level[0]})"


def _names(keys: list[str]) -> str:
    out = [_name(key) for key in keys]
    return ", ".join(out[:-1]) + (" and " if len(out) > 1 else "") + out[-1]


def _reached(reached: dict[str, dict[str, int]], gate: float, fallback: float,
             widest: float) -> list[str]:
    """How the scans and cases run by shooting were brought to their regime, from the
    CSVs (the others are the simulated rule's, as the introduction says)."""
    lines = []
    for key, counts in reached.items():
        total, shot = sum(counts.values()), counts.get("periodic", 0)
        if shot:
            lines.append(f"{_name(key)}: {shot} of {total} sides by shooting, "
                         f"{total - shot} by the long run")
    if not lines:
        return []
    rest = [key for key, counts in reached.items() if not counts.get("periodic")]
    said = "; ".join(lines)
    return ["", "**How the runs reached their regime.** With `--regime periodic`: shooting "
            "(docs/periodic.md) along chains of n, each chain started cold from "
            f"{COLD_START:g} s simulated (at the Fig. 4b geometry the wall's heat memory "
            "relaxes in 0.2 to 1 s), "
            "without the subharmonic search; a side is simulated instead (the long run: "
            f"{fallback:g} s, times (D/{1e3 * widest:g} mm)^2 where the widest line D is "
            f"wider, {fallback_seconds(model_pair(PAPER_CASES['fig6a'])):g} s for fig6a/b's "
            "40 mm bladder, "
            "since the slowest thermal term's time scales with R^2) where shooting finds no "
            "stable orbit of the PWM period or its orbit's sampled "
            f"period ends more than {gate:g} (1e5 Pa, 1 m/s) from where it began, a gate "
            "set from measurements at level (c), 82-102 Hz: sides within it agreed with 4 s "
            "runs to 0.12 % in amplitude, sides above it, 0.18 to 28, were 0.5 to 14 % off "
            "or reported a subharmonic the runs do not show. "
            + said[0].upper() + said[1:] + "."
            + (f" By the simulated rule: {_names(rest)}." if rest else "")]


def words(found: dict, cases: dict, runs: dict, tables: dict[str, list[str]], rel: Path,
          k: dict) -> list[str]:
    text = [
        "## 12. What the new physics changes: the paper's cases and the PWM scan",
        "",
        "Five levels of fidelity, each compared as `pam scan` compares (Model 1 against "
        "Model 2 on the same parameters, each run brought to its periodic regime by "
        "`pam.regime` with the rule of every subcommand: " + k["rule"] + "; undesirable where "
        f"|divergence| > {k['max_divergence']:g} %, bands of consecutive undesirable "
        "points), with pam.scan's engine (`scan_pairs`, `compare_many`, `ScanResult`) on "
        "2 worker processes:",
        "",
        *_early(k["reached"]),
        "- (a) the paper's models: `N_L` = `N_0` = 1, `friction` = 1, `capacitance` = 1, "
        "`orifice_S` = `orifice_1` = 1, `t_open` = `t_close` = 0;",
        f"- (b) converged lines with the paper's laws: Model 1 `N_L` = `N_0` = "
        f"{k['segments']}, Model 2 `N_L` = {k['segments']} (section 4: within 2.4 % of N = "
        "128);",
        "- (c) (b) with `friction` = 3 (Reynolds law plus Zielke / Vardy–Brown unsteady "
        "shear) and `capacitance` = 3 (heat exchange with the wall), validated in section 10;",
        f"- (d) (c) with `orifice_S` = `orifice_1` = 2, `b_S` = `b_1` = {k['b']:g}, `C_S`, "
        "`C_1` converted from each case's (d, zeta), section 11;",
        f"- (e) (d) with `t_open` = `t_close` = {1e3 * k['switching']:g} ms.",
        "",
        "Measured by `scripts/make_ablation.py`, last run finished "
        f"{_finished(runs)}, core as built in python/pam/_native/; the results are the CSVs "
        f"of `docs/{rel}/` (one per scan and level, `cases_*.csv`, `runs.json` with the "
        "wall times).",
        *_reached(k["reached"], RESIDUAL_GATE, FALLBACK, FALLBACK_D),
        "",
        f"**Choices.** b = {k['b']:g}: the critical ratio of SMC's worked example of ISO 6358 "
        "flow characteristics for its solenoid valves (its catalogues' front matter, "
        "'Solenoid Valves Flow Characteristics': C = 2 dm3/(s.bar), b = 0.3), below the "
        "0.528 of an ideal nozzle because a valve loses total pressure before its throat; "
        "the paper gives no valve data. C: the conversion of section 11, so that the "
        "orifices' choked flow equals the paper's flow into vacuum (fig6a/b's 16 mm, zeta = "
        f"18 orifices: C = {k['c_fig6']:.3e} m3/(s.Pa)). {1e3 * k['switching']:g} ms: the "
        "order of the switching times of small direct-acting solenoid valves; it is 1 % of "
        "the period at 5 Hz and 40 % at 200 Hz, so it matters at the top of the scan only.",
        "",
        "**Waveforms: both.** The sine (eq. 30) is the paper's: all its figures use it, so "
        "under it levels (a) to (d) answer what the paper's algorithm finds with more "
        "physics. But it prescribes the valve's outlet pressure: there is no valve in it to "
        "switch, and `t_open`, `t_close` act on the square PWM only (c_src/pam_valve.c), so "
        "under the sine (e) is (d) and is not run again. The square PWM (`waveform` = 1, "
        "`duty` = 0.5) is the real on–off valve, with every level.",
    ]
    for waveform in cases:
        text += ["", f"### The paper's cases, {waveform} valve pressure", "",
                 "Amplitudes of p2 (peak to peak, kPa) and the divergence (A1 − A2)/A2; "
                 "⚑: a run not periodic. fig5b has fig4b's parameters."
                 + (" Under the square PWM the cases keep their geometry and n; the duty "
                    "is 0.5." if waveform == "square" else ""),
                 "", *tables[f"cases {waveform}"]]
    if cases:
        text += ["", "Level to level:", ""]
        for waveform, rows in cases.items():
            text += _cases_words(rows, waveform)
    for waveform, by_level in found.items():
        points = next(iter(by_level.values()))["n"].size
        text += ["", f"### Scan of n, {waveform} valve pressure, Fig. 4b geometry", "",
                 f"{points} values of n, 5 to 200 Hz evenly spaced; every other parameter "
                 "the FMU's default (L = L0 = 2 m, D_L = D0 = 10 mm, p_supply = 5 bar).", "",
                 *tables[f"bands {waveform}"]]
    if found:
        text += ["", "What each step changes:", ""]
        for waveform, by_level in found.items():
            text += _steps(waveform, by_level)
        text += ["", "**For a designer** (the chart below: a bar is a band of PWM frequencies "
                 "to avoid). Acceptable, i.e. within the threshold and not flagged, at each "
                 "waveform's fullest level:", ""]
        for waveform, by_level in found.items():
            name = max(by_level, key=LEVELS.index)
            text.append(f"- {waveform}, {LABELS[name]}: {_acceptable(by_level[name])}; with "
                        f"the paper's models, {LABELS['a'][:3]}: {_acceptable(by_level['a'])}.")
        text += ["", f"![bands by fidelity]({rel}/ablation_bands.png)", "",
                 f"![amplitudes by fidelity]({rel}/ablation_amplitude.png)"]
    text += _reynolds(OUT / "reynolds.csv") + _convergence(OUT / "convergence.csv")
    text += _costs(OUT / "costs.csv")
    if runs:
        wall = sum(entry.get("wall_s", 0.0) for entry in runs.values())
        text += ["", f"**Cost.** All runs of this section took {wall / 3600:.1f} h of wall time "
                 "on the 2-core machine, shared with other jobs throughout (the tables' "
                 "'CPU s per simulated s' is wall time × 2 workers over the simulated "
                 "seconds, an upper bound): the full-option levels cost one to two orders of "
                 "magnitude more than (b), and more at high n, where each of a period's 64 "
                 "samples is a solver stop and the periods are short."]
    text += ["", "Regenerate: `.venv/bin/python scripts/make_ablation.py --workers 2` "
             "(background, `nice`; `--resume` keeps what is written, `--render-only` "
             "redraws). Not run in CI."]
    return text


def _reynolds(path: Path) -> list[str]:
    if not path.exists():
        return []
    rows = np.genfromtxt(path, delimiter=",", names=True)
    return ["", "**How turbulent the regime is.** Model 1 at 40 Hz under the sine, over "
            "its last period of 1 s simulated, the pipeline's first segment: largest "
            f"|v| {rows['v_max_m_s'].min():.0f} to {rows['v_max_m_s'].max():.0f} m/s over the "
            f"levels, Re = rho |v| D_L/mu {rows['reynolds'].min():.0f} to "
            f"{rows['reynolds'].max():.0f}, Stokes-layer Reynolds number "
            f"{rows['stokes_reynolds'].min():.0f} to {rows['stokes_reynolds'].max():.0f}: "
            "turbulent by the steady criterion and by the oscillating one (section 10), so "
            "the turbulent branches of friction 3 are the right ones here, and the early "
            "switch of section 10 plays no part."]


def _convergence(path: Path) -> list[str]:
    if not path.exists():
        return []
    rows = np.genfromtxt(path, delimiter=",", names=True)
    names = {WAVEFORMS[w]: w for w in WAVEFORMS}
    out = []
    for code in sorted(set(rows["waveform"].astype(int))):
        pick = rows["waveform"] == code
        n, a1, a2, div = (rows[k][pick] for k in ("N", "A1_Pa", "A2_Pa", "divergence_percent"))
        level = LEVELS[int(rows["level"][pick][0])]
        out.append(f"{names[code]}, level ({level}): A1 {a1[0] / 1e3:.1f} → {a1[1] / 1e3:.1f} "
                   f"kPa ({100 * (a1[1] / a1[0] - 1):+.1f} %), A2 {a2[0] / 1e3:.1f} → "
                   f"{a2[1] / 1e3:.1f} kPa ({100 * (a2[1] / a2[0] - 1):+.1f} %), divergence "
                   f"{div[0]:+.0f} → {div[1]:+.0f} % from N = {n[0]:.0f} to {n[1]:.0f}")
    return ["", "**Is N = 32 converged with the new physics?** The Fig. 4b case at 40 Hz: "
            + "; ".join(out) + "."]


def _costs(path: Path) -> list[str]:
    if not path.exists():
        return []
    rows = np.genfromtxt(path, delimiter=",", names=True)
    names = {WAVEFORMS[w]: w for w in WAVEFORMS}
    n_list = sorted(set(rows["n"]))
    lines = ["", "**CPU seconds per simulated second** of single runs (CPU time of the "
             "process, so the sharing of the machine counts little), Fig. 4b geometry, "
             "each cell Model 1 / Model 2:", "",
             "| waveform | level | " + " | ".join(f"n = {n:g} Hz" for n in n_list) + " |",
             "|---" * (2 + len(n_list)) + "|"]
    for code in sorted(set(rows["waveform"].astype(int)), reverse=True):
        for lv in sorted(set(rows["level"][rows["waveform"] == code].astype(int))):
            cells = []
            for n in n_list:
                pick = (rows["waveform"] == code) & (rows["level"] == lv) & (rows["n"] == n)
                per = rows["cpu_s"][pick] / rows["simulated_s"][pick]
                models = rows["model"][pick]
                cells.append(" / ".join(f"{per[models == m][0]:.2f}" for m in (1, 2)))
            lines.append(f"| {names[code]} | {LABELS[LEVELS[lv]]} | " + " | ".join(cells)
                         + " |")
    return lines
