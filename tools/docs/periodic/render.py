"""docs/periodic.md from docs/figures/periodic/results.json (every number on the page
comes from that file); the prose is in templates/.

    .venv/bin/python -m tools.docs.periodic --render-only
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

from tools.docs.periodic.settings import DOC, RESULTS
from tools.docs.templating import environment

TEMPLATES = environment(__file__)
SCANNED = ("scan-periodic", "scan-sine-periodic", "scan-sine-fig6-periodic")  # in page order


def line(printed: str, start: str) -> str:
    """The line of a command's output that begins with `start` ("" if none)."""
    return next((text for text in printed.splitlines() if text.startswith(start)), "")


def disputed(data: Mapping[str, Mapping]) -> list[dict]:
    """The points where a periodic scan and its simulated one differ by more than
    0.5 %, with their configuration as "name=value" items."""
    return [x | {"scan": mine, "settings": [f"{k}={v:.4g}" for k, v in x["config"].items()]}
            for mine, d in data.items() for x in d["disputed"]]


def page(results: Mapping) -> str:
    printed = results["printed"]
    scans = [{"folder": folder, "bands": line(printed[folder], "undesirable bands"),
              "acceptable": line(printed[folder], "nearest acceptable"),
              "flagged": line(printed[folder], "flagged"),
              "regime": line(printed[folder], "regime periodic")} for folder in SCANNED]
    return TEMPLATES.get_template("page.md.j2").render(
        results=results, scans=scans, disputed=disputed(results["against_simulated"]),
        map_line=line(printed["map-periodic"], "divergence over"))


def documents() -> dict[Path, str]:
    return {DOC: page(json.loads(RESULTS.read_text()))}


def write() -> None:
    for path, text in documents().items():
        path.write_text(text)
    print("wrote docs/periodic.md")
