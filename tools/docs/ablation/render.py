"""Sections 11 (the orifice laws) and 12 (what the new physics changes) of
docs/validation.md and their figures, from the files the ablation's measurement wrote
in docs/figures/ablation/ (or the folder given); the prose is in templates/.

    .venv/bin/python -m tools.docs.ablation --render-only
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from tools import REPO
from tools.docs import blocks
from tools.docs.ablation import figures, values, words
from tools.docs.ablation.settings import DOC, LABELS, LEVELS, OUT, WAVEFORMS, WRITER, levels_for
from tools.docs.ablation.values import Columns
from tools.docs.templating import environment

TEMPLATES = environment(__file__)


def read(path: Path) -> Columns:
    rows = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(rows[name]) for name in rows.dtype.names}


def scans(out: Path) -> dict[str, dict[str, Columns]]:
    """{waveform: {level: columns}} of the scans written so far."""
    found: dict[str, dict[str, Columns]] = {}
    for waveform in WAVEFORMS:
        for name in levels_for(waveform):
            path = out / f"scan_{waveform}_{name}.csv"
            if path.exists():
                found.setdefault(waveform, {})[name] = read(path)
    return found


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


def _relative(out: Path) -> Path:
    """`out` as the page links it: relative to docs/ when it is inside."""
    return out.relative_to(REPO / "docs") if out.is_relative_to(REPO / "docs") else out


def section(out: Path) -> str:
    """Section 12's Markdown from the files in `out`."""
    found = scans(out)
    runs = json.loads((out / "runs.json").read_text()) if (out / "runs.json").exists() else {}
    cases = {w: read(out / f"cases_{w}.csv") for w in WAVEFORMS
             if (out / f"cases_{w}.csv").exists()}
    tables = {w: {"levels": levels_for(w), "rows": values.cases_rows(rows, levels_for(w)),
                  "steps": words.case_steps(rows)} for w, rows in cases.items()}
    scanned = {}
    for waveform, by_level in found.items():
        fullest = max(by_level, key=LEVELS.index)
        scanned[waveform] = {
            "points": next(iter(by_level.values()))["n"].size,
            "rows": values.bands_rows(by_level, runs, waveform),
            "steps": words.steps(by_level), "fullest": LABELS[fullest],
            "acceptable": words.acceptable(by_level[fullest]),
            "paper_label": LABELS["a"][:3], "paper": words.acceptable(by_level["a"])}
    wall = sum(entry.get("wall_s", 0.0) for entry in runs.values()) / 3600 if runs else None
    return TEMPLATES.get_template("section.md.j2").render(
        regimes=words.regimes(how_reached(out)), choices=words.choices(),
        finished=words.finished(runs, out), rel=_relative(out), cases=tables, scans=scanned,
        reynolds=words.reynolds(out / "reynolds.csv"),
        convergence=words.convergence(out / "convergence.csv"), wall_hours=wall)


def orifice_section(out: Path) -> str:
    """Section 11's Markdown from orifice_laws.csv in `out`."""
    return TEMPLATES.get_template("orifice.md.j2").render(
        values.orifice(read(out / "orifice_laws.csv")), rel=_relative(out))


def documents(out: Path = OUT) -> dict[Path, str]:
    """The page as it is with the family's two blocks rendered anew from `out`."""
    page = DOC.read_text() if DOC.exists() else ""
    page = blocks.replace(page, "orifice-laws", WRITER, orifice_section(out))
    return {DOC: blocks.replace(page, "ablation", WRITER, section(out))}


def draw(out: Path = OUT, into: Path | None = None) -> None:
    """The figures from the files in `out`, into `into` (by default beside them)."""
    into = into or out
    figures.orifice_figure(read(out / "orifice_laws.csv"), into / "orifice_laws.png")
    found = scans(out)
    if found:
        figures.band_figure(found, into / "ablation_bands.png")
        figures.amplitude_figure(found, into / "ablation_amplitude.png")


def write(out: Path = OUT) -> None:
    draw(out)
    for path, text in documents(out).items():
        path.write_text(text)
    print(f"wrote {DOC.relative_to(REPO)} (sections 11, 12) and {out}")
