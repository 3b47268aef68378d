"""Result tables as CSV files with a header line (numpy does the formatting)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np


def write_columns(path: Path, columns: Mapping[str, Sequence[float] | np.ndarray],
                  fmt: str = "%.10g") -> None:
    """Numeric columns, one per key; results are written with fmt="%.17g", which
    round-trips a double exactly. A column of strings (e.g. the regime's name) is
    written as it is."""
    raw = [np.atleast_1d(np.asarray(c)) for c in columns.values()]
    text = [c.dtype.kind in "US" for c in raw]
    if not any(text):
        data = np.column_stack([c.astype(float) for c in raw])
        np.savetxt(path, data, delimiter=",", header=",".join(columns), comments="", fmt=fmt)
        return
    cells = [c.astype(str) if t else np.char.mod(fmt, c.astype(float))
             for c, t in zip(raw, text, strict=True)]
    lines = [",".join(columns)] + [",".join(row) for row in zip(*cells, strict=True)]
    path.write_text("\n".join(lines) + "\n")
