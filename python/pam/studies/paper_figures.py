"""The paper's figures 4-7 (docs/model.md, section 11) and the table of their divergences.

Nothing here is tuned to the paper: each case is the defaults plus the case's printed
changes (plus any overrides the user asks for, e.g. for a sensitivity study), run by
the same procedure as `pam compare`.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from pam import regime
from pam.criteria import Comparison
from pam.model import PAPER_CASES, PAPER_DIVERGENCE
from pam.regime import Settings
from pam.studies import plots
from pam.studies.compare import compare_traced, trace_columns
from pam.studies.scans import Pair, model_pair
from pam.studies.tables import write_columns

HORIZON = 0.5  # s drawn in each figure: the FMU's default experiment (the paper gives none)
FORCE_CASES = ("fig7",)  # the paper's figure 7 compares the force F2 with F
LABELS = ("Model 1 (distributed)", "Model 2 (lumped bladder)")


@dataclass(frozen=True)
class CaseResult:
    case: str
    quantity: str
    changes: dict[str, float]
    comparison: Comparison
    paper: float | None


def case_pairs(overrides: Mapping[str, float],
               cases: Sequence[str] = tuple(PAPER_CASES)) -> list[Pair]:
    """Each case's (Model 1, Model 2) configurations, the user's overrides on top."""
    return [model_pair({**PAPER_CASES[case], **overrides}) for case in cases]


def _changes(case: str) -> dict[str, float]:
    return {k: v for k, v in PAPER_CASES[case].items() if k != "waveform"}


def run_case(case: str, overrides: Mapping[str, float], settings: Settings, out: Path,
             horizon: float = HORIZON) -> CaseResult:
    quantity = "F2" if case in FORCE_CASES else "p2"
    settings = replace(settings, quantity=quantity)
    a, b = case_pairs(overrides, [case])[0]
    result, ra, rb = compare_traced(a, b, settings, horizon)
    write_columns(out / f"{case}.csv", trace_columns(ra, rb))
    changes = ", ".join(f"{k}={v:g}" for k, v in _changes(case).items()) or "none"
    plots.compare([ra.trace, rb.trace], LABELS, quantity, result, out / f"{case}.png",
                  horizon=horizon, title=f"{case} ({changes})")
    return CaseResult(case, quantity, _changes(case), result, PAPER_DIVERGENCE.get(case))


def _amp(value: float, quantity: str) -> str:
    return f"{value:.2f} N" if quantity == "F2" else f"{value * 1e-3:.2f} kPa"


def _pct(value: float | None) -> str:
    return "—" if value is None or not math.isfinite(value) else f"{value:+.1f} %"


def markdown_table(results: Sequence[CaseResult]) -> str:
    lines = ["| case | changes from the defaults | A1 (Model 1) | A2 (Model 2) | "
             "our divergence | paper's divergence | periodic at (M1 / M2) |",
             "|---|---|---|---|---|---|---|"]
    for r in results:
        c = r.comparison
        changes = ", ".join(f"`{k}={v:g}`" for k, v in r.changes.items()) or "none"
        settled = " / ".join(f"{run.time:.3f} s" if run.periodic else "not periodic"
                             for run in (c.a, c.b))
        flags = f" ({', '.join(c.flags)})" if c.flags else ""
        lines.append(f"| {r.case} | {changes} | {_amp(c.a.amplitude, r.quantity)} | "
                     f"{_amp(c.b.amplitude, r.quantity)} | {_pct(c.divergence)}{flags} | "
                     f"{_pct(r.paper)} | {settled} |")
    return "\n".join(lines) + "\n"


def write_summary(path: Path, results: Sequence[CaseResult]) -> None:
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["case", "quantity", "A1", "A2", "divergence_percent",
                         "paper_divergence_percent", "periodic1", "periodic2",
                         "settled1_s", "settled2_s"])
        for r in results:
            c = r.comparison
            writer.writerow([r.case, r.quantity, repr(c.a.amplitude), repr(c.b.amplitude),
                             repr(c.divergence), "" if r.paper is None else r.paper,
                             int(c.a.periodic), int(c.b.periodic), c.a.time, c.b.time])


def reproduce(out: Path, overrides: Mapping[str, float], settings: Settings,
              cases: Sequence[str] = tuple(PAPER_CASES), horizon: float = HORIZON) -> str:
    """Writes <case>.png/.csv, reproduce.csv and reproduce.md into `out`; returns the
    Markdown table."""
    results = [run_case(case, overrides, settings, out, horizon) for case in cases]
    table = markdown_table(results)
    note = ", ".join(f"{k}={v:g}" for k, v in overrides.items())
    header = ("# Figures 4-7 of Kotkas, Donskoy et al. (2024): Model 1 against Model 2\n\n"
              f"Each case as docs/model.md, section 11 gives it (sine valve pressure, eq. 30); "
              f"{regime.describe(settings)}; amplitudes peak to peak of p2 (fig7: F2); "
              f"rtol {settings.rtol:g}, engine {settings.engine}"
              + (f"; overrides on every case: {note}" if note else "") + ".\n\n")
    (out / "reproduce.md").write_text(header + table)
    write_summary(out / "reproduce.csv", results)
    return table
