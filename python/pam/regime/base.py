"""What every way of reaching the periodic regime shares: how a run is made (Settings),
what it gives (RunResult), and the interface a regime implements."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from pam.criteria import NEAR_ZERO_FRACTION, Periodic, RepeatRule
from pam.model import reference
from pam.orbits import Options

QUANTITIES = ("p2", "F2")
TRACE = ("pS", "p2", "F2")  # the columns a traced run keeps, besides 'time'


@dataclass(frozen=True)
class Settings:
    """How every run is made (picklable: sent to worker processes and Dask)."""

    engine: str = "cffi"
    rule: RepeatRule = field(default_factory=RepeatRule)
    quantity: str = "p2"
    rtol: float = 1e-6
    regime: str = "simulate"
    shooting: Options = field(default_factory=Options)  # the periodic regime's solver


@dataclass(frozen=True)
class RunResult:
    periodic: Periodic
    trace: dict[str, np.ndarray] | None  # TRACE columns and 'time', if asked for


class Regime(Protocol):
    """A way to reach the periodic regime of one configuration."""

    def describe(self, rule: RepeatRule) -> str:
        """How a run is made and when it counts as periodic, for the help texts."""
        ...

    def find(self, overrides: Mapping[str, float], settings: Settings) -> Periodic:
        """The periodic regime's amplitude (or the verdict at the cap)."""
        ...

    def traced_pair(self, a: Mapping[str, float], b: Mapping[str, float],
                    settings: Settings, horizon: float) -> tuple[RunResult, RunResult]:
        """Both configurations with traces on one time grid reaching at least `horizon`;
        their numbers are those `find` gives."""
        ...


def near_zero(values: Mapping[str, float], quantity: str) -> float:
    """The amplitude of `quantity` (p2 in Pa, F2 in N) below which it is noise, for the
    full parameter set `values`."""
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity {quantity!r} is not one of {', '.join(QUANTITIES)}")
    floor = NEAR_ZERO_FRACTION * values["p_supply"]
    return floor * reference.bladder_area(values) if quantity == "F2" else floor
