"""docs/validation.md, sections 1-9, and their figures, from what the validation's
measurement wrote (docs/figures/validation/results.json and the CSVs beside it); the
prose is in templates/, and the blocks other families write stay as they are.

    .venv/bin/python -m tools.docs.validation --render-only
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pam import regime
from pam.acoustics import line_modes as M
from pam.engine import params
from pam.model import PAPER_CASES
from pam.regime import Settings
from pam.studies import validation as V
from tools import REPO
from tools.docs import blocks
from tools.docs.templating import environment
from tools.docs.validation import figures, values
from tools.docs.validation.settings import (
    CASES,
    CI_RULE,
    CONVERGED,
    DOC,
    DOC_RULE,
    MAP_L0,
    MAP_N,
    OUT,
    RESULTS,
)
from tools.docs.validation.values import series

TEMPLATES = environment(__file__)


def _flagged_map() -> dict:
    """The paper's map's flagged points: whether all are its one-cell Model 1 "not
    periodic", and Model 1's largest amplitude among them."""
    table = np.genfromtxt(OUT / "map_paper.csv", delimiter=",", names=True)
    flagged = (table["periodic1"] == 0) | (table["periodic2"] == 0) | (table["A2_near_zero"] == 1)
    return {"a1": max(table["A1_Pa"][flagged], default=0.0),
            "only_a1": bool(np.all(table["periodic1"][flagged] == 0)
                            and np.all(table["periodic2"][flagged] == 1)
                            and np.all(table["A2_near_zero"][flagged] == 0))}


def _resonances(data: dict) -> dict:
    """Section 5's modes: at rest, the quarter and half waves of Fig. 4b, in operation."""
    rest, conv, scan = data["rest_modes"], f"M1 N={CONVERGED}", data["frequency_scan"]
    v4 = params.full(PAPER_CASES["fig4b"])
    a_iso = M.wave_speed(v4)
    return {"rest": rest[conv], "one_cell": rest["M1 N=1"],
            "quarter": [M.quarter_wave(j, a_iso, v4["L"] + v4["L0"]) for j in (1, 2, 3, 4)],
            "half": [M.half_wave(j, a_iso, v4["L0"]) for j in (1, 2)],
            "low": rest["M1 N=1"][1], "second": rest[conv][1], "paper_n": v4["n"],
            "peaks_one": values.peaks(scan["n"], scan["M1 N=1"]),
            "peaks_conv": values.peaks(scan["n"], scan[conv]),
            "one_200": values.kpa(scan["M1 N=1"][-1]), "conv_200": values.kpa(scan[conv][-1])}


def page(data: dict) -> str:
    """Sections 1-9 of the page, without the blocks of other families."""
    one_cell, numbers = values.one_cell(data)
    ratio = {case: {m: series(data, case, f"{m} adi doc")[64]
                    / series(data, case, f"{m} iso doc")[64] for m in ("M1", "M2")}
             for case in CASES}
    cons = data["conservation"]
    return TEMPLATES.get_template("page.md.j2").render(
        data=data, resonance=values.resonance(data), front=values.front(data),
        convergence=values.convergence(data), one_cell=one_cell, numbers=numbers,
        describe=regime.describe(Settings(rule=DOC_RULE)), doc_rule=DOC_RULE, ci_rule=CI_RULE,
        within=max(abs(series(data, c, "M1 iso doc")[32] / series(data, c, "M1 iso doc")[128]
                       - 1) for c in CASES),
        orders=[V.observed_order([series(data, c, "M1 iso doc")[n] for n in (16, 32, 64)])[0]
                for c in CASES],
        iso=max(v for k, v in cons.items() if "adiabatic" not in k),
        adi=min(v for k, v in cons.items() if "adiabatic" in k),
        m1_ratio=[r["M1"] for r in ratio.values()], m2_ratio=[r["M2"] for r in ratio.values()],
        modes=_resonances(data), stats=values.map_stats(data), flagged=_flagged_map(),
        map_n=MAP_N, map_l0=MAP_L0, converged=CONVERGED, series=list(values.SERIES.values()),
        pct=values.pct, kpa=values.kpa)


def documents() -> dict[Path, str]:
    """The page rendered anew from results.json, with the blocks it has now."""
    old = DOC.read_text() if DOC.exists() else ""
    return {DOC: blocks.keep(page(json.loads(RESULTS.read_text())), old)}


def draw(into: Path = OUT) -> None:
    figures.figures(json.loads(RESULTS.read_text()), into)


def write() -> None:
    draw()
    for path, text in documents().items():
        path.write_text(text)
    print(f"wrote {DOC.relative_to(REPO)} and {OUT.relative_to(REPO)}/")
