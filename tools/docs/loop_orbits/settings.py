"""What the closed loop's shooting section shares between its measurement and its
rendering: the reference runs' length, the column tags of each line and model, and
where the files are."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pam.loop import LINES, MODELS
from tools import REPO

OUT = REPO / "docs" / "figures" / "closed_loop_periodic"
SIMULATED = REPO / "docs" / "figures" / "closed_loop" / "loop_scan.csv"
DOC = REPO / "docs" / "closed-loop.md"
WRITER = "tools/docs/loop_orbits"  # the block's markers name it
LONG = 10.0  # s
TAGS = {(line, model): f"{line.replace('-', '_')}_m{model[-1]}" for line in LINES
        for model in MODELS}


def read(path: Path) -> np.ndarray:
    """A CSV of the section as a structured array, by column name."""
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding=None)
