"""Lossless small-signal resonances of the lines: the analytic values the validation
checks the core's segmented and one-cell lines against (docs/validation.md, section 1)."""

from __future__ import annotations

import math
from collections.abc import Mapping


def wave_speed(p: Mapping[str, float]) -> float:
    """Small-signal wave speed: sqrt(R T_S) isothermal (capacitance 1, the paper's),
    sqrt(k R T_S) adiabatic (capacitance 2, docs/model.md, section 13)."""
    k = p["k"] if int(p.get("capacitance", 1)) == 2 else 1.0
    return math.sqrt(k * p["R"] * p["T_S"])


def quarter_wave(j: int, a: float, length: float) -> float:
    """Mode j = 1, 2, ... of a line closed at one end, fed at imposed pressure."""
    return (2 * j - 1) * a / (4 * length)


def half_wave(j: int, a: float, length: float) -> float:
    """Mode j = 1, 2, ... of a line closed at both ends."""
    return j * a / (2 * length)


def one_cell(a: float, length: float) -> float:
    """The one mode of a one-cell line, 10 % below its quarter wave a/(4 Lx)."""
    return math.sqrt(2) * a / (2 * math.pi * length)
