"""The values the prose of docs/validation.md, section 12, shows around its tables, from
the files the measurement wrote: when it ran, how each run reached its regime, what
each step between levels changes, the turbulence and the convergence in N."""

from __future__ import annotations

import datetime
from pathlib import Path

import numpy as np
from scipy import signal

from pam.criteria import MAX_DIVERGENCE, RepeatRule
from pam.model import PAPER_CASES
from pam.studies import model_pair
from tools.docs.ablation.settings import (
    B_VALVE,
    CASES,
    LABELS,
    LEVELS,
    SEGMENTS,
    SWITCHING,
    WAVEFORMS,
    iso_conductance,
    levels_for,
)
from tools.docs.ablation.values import Columns, band_text, flagged
from tools.docs.regime_runs import (
    COLD_START,
    FALLBACK,
    FALLBACK_D,
    RESIDUAL_GATE,
    fallback_seconds,
)


def finished(runs: dict, out: Path) -> str:
    """When the last run finished: its stamp in runs.json, else the file's time."""
    stamps = [entry["when"] for entry in runs.values() if "when" in entry]
    if stamps:
        return max(stamps)
    mtime = (out / "runs.json").stat().st_mtime if (out / "runs.json").exists() else 0.0
    return datetime.datetime.fromtimestamp(mtime, datetime.timezone.utc).isoformat(
        timespec="seconds")


def _maxima(c: Columns) -> str:
    """Where Model 1's amplitude peaks over n (prominent local maxima)."""
    a = np.log(np.maximum(c["A1_Pa"], 1.0))
    found, _ = signal.find_peaks(a, prominence=0.15)
    # a flagged run (the one-cell model's solver noise at high n) has no peak to speak of
    kept = [i for i in found if c["periodic1"][i] == 1]
    return ", ".join(f"{c['n'][i]:.0f}" for i in kept) or "none"


def _median(c: Columns, key: str) -> str:
    return f"{np.median(c[key]) / 1e3:.1f}"


def steps(by_level: dict[str, Columns]) -> dict:
    """A scan's peaks of Model 1 at each level, and what each step between consecutive
    levels present changes."""
    present = [n for n in LEVELS if n in by_level]
    out: dict = {"peaks": [(LABELS[n][:3], _maxima(by_level[n])) for n in present],
                 "steps": []}
    for lo, hi in zip(present, present[1:], strict=False):
        a, b = by_level[lo], by_level[hi]
        gained = (b["undesirable"] == 1) & (a["undesirable"] == 0)
        lost = (b["undesirable"] == 0) & (a["undesirable"] == 1)
        out["steps"].append({
            "lo": LABELS[lo][:3], "hi": LABELS[hi][:3],
            "a1": (_median(a, "A1_Pa"), _median(b, "A1_Pa")),
            "a2": (_median(a, "A2_Pa"), _median(b, "A2_Pa")),
            "before": int(a["undesirable"].sum()), "after": int(b["undesirable"].sum()),
            "gained": band_text(b["n"], gained), "lost": band_text(b["n"], lost)})
    return out


def acceptable(c: Columns) -> dict:
    """The frequencies within the threshold and not flagged, and how many."""
    ok = (c["undesirable"] == 0) & ~flagged(c)
    return {"bands": band_text(c["n"], ok), "count": int(ok.sum()), "points": c["n"].size}


def case_steps(rows: Columns) -> list[dict]:
    """Per step between consecutive levels of the cases: the range of Model 1's change
    and of the divergence after it, over the cases (per cent)."""
    def value(case: int, level: str, key: str) -> float:
        pick = (rows["case"] == case) & (rows["level"] == LEVELS.index(level))
        return float(rows[key][pick][0])

    cases = range(len(CASES))
    present = sorted({LEVELS[int(v)] for v in rows["level"]}, key=LEVELS.index)
    out = []
    for lo, hi in zip(present, present[1:], strict=False):
        ratio = [100 * (value(i, hi, "A1_Pa") / value(i, lo, "A1_Pa") - 1) for i in cases]
        div = [value(i, hi, "divergence_percent") for i in cases]
        out.append({"lo": LABELS[lo][:3], "hi": LABELS[hi][:3], "ratio": (min(ratio), max(ratio)),
                    "divergence": (min(div), max(div))})
    return out


def _what(key: str) -> dict:
    """"scan square c" or "cases sine" as the template's name of it takes it."""
    kind, waveform, *level = key.split()
    return {"kind": kind, "waveform": waveform,
            "level": level[0] if level else levels_for(waveform)[-1]}


def regimes(reached: dict[str, dict[str, int]]) -> dict:
    """How the scans and cases were brought to their regime (from their CSVs): whether
    the simulated rule did any, those of the wall memories it did, the sides by shooting
    and by the long run of each, and those by the rule alone."""
    early = [key for key, counts in reached.items()
             if (key.startswith("cases") or key.split()[-1] in "cde") and counts.get("simulate")]
    shot = [_what(key) | {"shot": counts.get("periodic", 0), "total": sum(counts.values())}
            for key, counts in reached.items() if counts.get("periodic", 0)]
    return {"simulated": any(counts.get("simulate") for counts in reached.values()),
            "early": [_what(key) for key in early], "shot": shot,
            "rest": [_what(key) for key, counts in reached.items() if not counts.get("periodic")],
            "rule": RepeatRule().describe(), "cold_start": COLD_START, "fallback": FALLBACK,
            "widest_mm": 1e3 * FALLBACK_D, "gate": RESIDUAL_GATE,
            "fig6": fallback_seconds(model_pair(PAPER_CASES["fig6a"]))}


def choices() -> dict:
    """The section's settings as its prose states them."""
    return {"b": B_VALVE, "switching_ms": 1e3 * SWITCHING, "segments": SEGMENTS,
            "max_divergence": MAX_DIVERGENCE, "c_fig6": iso_conductance(0.016, 18.0, 287.0)}


def reynolds(path: Path) -> dict | None:
    """The ranges over the levels of reynolds.csv's columns."""
    if not path.exists():
        return None
    rows = np.genfromtxt(path, delimiter=",", names=True)
    return {key: (rows[key].min(), rows[key].max())
            for key in ("v_max_m_s", "reynolds", "stokes_reynolds")}


def convergence(path: Path) -> list[dict] | None:
    """Per waveform of convergence.csv: its level, and A1, A2 and the divergence at
    both segment counts."""
    if not path.exists():
        return None
    rows = np.genfromtxt(path, delimiter=",", names=True)
    names = {WAVEFORMS[w]: w for w in WAVEFORMS}
    out = []
    for code in sorted(set(rows["waveform"].astype(int))):
        pick = rows["waveform"] == code
        n, a1, a2, div = (rows[k][pick] for k in ("N", "A1_Pa", "A2_Pa", "divergence_percent"))
        out.append({"waveform": names[code], "level": LEVELS[int(rows["level"][pick][0])],
                    "a1": a1 / 1e3, "a2": a2 / 1e3, "a1_change": 100 * (a1[1] / a1[0] - 1),
                    "a2_change": 100 * (a2[1] / a2[0] - 1), "divergence": div, "n": n})
    return out
