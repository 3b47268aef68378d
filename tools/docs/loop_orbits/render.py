"""docs/closed-loop.md, section 10 (the positioning point by shooting), from the files
the measurement wrote in docs/figures/closed_loop_periodic/ and the simulated scan of
section 5 (docs/figures/closed_loop/loop_scan.csv); the prose is in templates/.

    .venv/bin/python -m tools.docs.loop_orbits --render-only
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pam.loop import FLOOR, LINES, MODELS, RTOL, TRANSIENT
from tools.docs import blocks
from tools.docs.loop_orbits.settings import DOC, LONG, OUT, SIMULATED, TAGS, WRITER, read
from tools.docs.templating import environment

TEMPLATES = environment(__file__)


def _pct(a: float, b: float) -> str:
    return f"{100 * (a / b - 1):+.2f} %"


def rows() -> dict:
    """The table's rows (each loop's vibration against its long run, the largest
    multiplier, whether the paper's algorithm flags as in section 5) and the counts the
    prose states."""
    orbit, long, simulated = read(OUT / "loop_scan.csv"), read(OUT / "long_runs.csv"), \
        read(SIMULATED)
    for other, name in ((long, "long_runs.csv"), (simulated, "section 5's loop_scan.csv")):
        if not np.array_equal(other["n"], orbit["n"]):
            raise SystemExit(f"{name} is not on the frequencies of loop_scan.csv: run again")
    lines, worst, count, flagged_off, notes = [], 0.0, 0, 0, 0
    for i, n in enumerate(orbit["n"]):
        cells, mult = [], 0.0
        for tag in TAGS.values():
            v, ref = orbit[f"{tag}_vibration"][i], long[f"{tag}_vibration"][i]
            ok = orbit[f"{tag}_periodic"][i] == 1 and long[f"{tag}_periodic"][i] == 1
            mult = float(np.nanmax([mult, orbit[f"{tag}_multiplier"][i]]))
            if ok and ref > FLOOR:
                worst, count = max(worst, abs(v / ref - 1)), count + 1
            notes += orbit[f"{tag}_periodic"][i] != 1
            cells.append({"vibration": f"{1e6 * v:.4g}", "against": _pct(v, ref),
                          "periodic": orbit[f"{tag}_periodic"][i] == 1})
        same = all(orbit[f"{line.replace('-', '_')}_undesirable"][i]
                   == simulated[f"{line.replace('-', '_')}_undesirable"][i] for line in LINES)
        flagged_off += not same
        lines.append({"n": f"{n:.4g}", "cells": cells, "multiplier": f"{mult:.3f}",
                      "same": same})
    return {"rows": lines, "worst": worst, "count": count, "notes": notes,
            "frequencies": len(orbit["n"]), "same": len(orbit["n"]) - flagged_off}


def section() -> str:
    return TEMPLATES.get_template("section.md.j2").render(
        rows(), results=json.loads((OUT / "results.json").read_text()), lines=LINES,
        models=MODELS, columns=len(TAGS), long=LONG, transient=TRANSIENT, rtol=RTOL,
        floor=FLOOR)


def documents() -> dict[Path, str]:
    """The page as it is with the section's block rendered anew."""
    page = DOC.read_text() if DOC.exists() else ""
    return {DOC: blocks.replace(page, "loop-orbits", WRITER, section())}


def write() -> None:
    for path, text in documents().items():
        path.write_text(text)
