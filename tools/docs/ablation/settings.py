"""What the ablation's measurement and its rendering share: the fidelity levels, the
waveforms, the paper's cases it runs, the choices of section 12 and where the files
are."""

from __future__ import annotations

import math
from collections.abc import Mapping

from pam.engine import params
from pam.model import PAPER_CASES
from tools import REPO

OUT = REPO / "docs" / "figures" / "ablation"
DOC = REPO / "docs" / "validation.md"
WRITER = "tools/docs/ablation"  # the blocks' markers name it
WAVEFORMS = {"sine": 2, "square": 1}
SEGMENTS = 32
# ISO 6358's reference state, as the core converts with it (fmu/pam/pam_variables.c)
RHO0, T0 = 1.185, 293.15
# a solenoid valve's critical pressure ratio: the value of SMC's worked example of the
# ISO 6358 flow characteristics of its solenoid valves (C = 2 dm3/(s.bar), b = 0.3),
# below the 0.528 of an ideal nozzle because a valve loses total pressure before its
# throat
B_VALVE = 0.3
SWITCHING = 2e-3  # s, a fast direct-acting solenoid valve of this size
# s simulated where shooting finds no orbit: the slowest multiplier met with the wall
# memories, 0.98 per period, has decayed to 3e-4 by then at 100 Hz (1e-7 at 200 Hz),
# and the run's last two periods must still repeat to the rule's 0.5 % to count
FALLBACK = 4.0
# the widest line FALLBACK is set for: the slowest thermal term relaxes in R^2/(alpha*j0^2)
# (docs/model.md section 18.2), so a line twice as wide needs a run four times as long
# (fig6a/b's 40 mm bladder: 64 s, where 4 s would leave 78 % of its initial offset)
FALLBACK_D = 0.01
# an orbit whose sampled period ends this far from where it began (1e5 Pa, 1 m/s, max
# norm) is not taken: measured at level (c), 82-102 Hz, sides at or below 0.03 agreed with
# 4 s runs within 0.12 % in amplitude, while Anderson's step criterion had stopped on
# others at 0.18-28 that were 0.5-14 % off (a cold start far from the wall's thermal
# state, slow multipliers 0.97-0.99) or reported a subharmonic that the runs do not show
RESIDUAL_GATE = 0.03
COLD_START = 1.0  # s simulated before shooting starts cold (measure.settings_for)
CASES = [c for c in PAPER_CASES if c != "fig5b"]  # fig5b has fig4b's parameters
LEVELS = ("a", "b", "c", "d", "e")
LABELS = {"a": "(a) the paper's one-cell models",
          "b": "(b) converged lines, the paper's laws",
          "c": "(c) + unsteady friction and wall heat",
          "d": f"(d) + choked ISO 6358 orifices, b = {B_VALVE:g}",
          "e": f"(e) + valve switching {1e3 * SWITCHING:g} ms"}


def iso_conductance(d: float, zeta: float, gas_constant: float) -> float:
    """C (m3/(s.Pa)) whose ISO 6358 forward flow with b = 0 is the paper's orifice law
    of diameter d and resistance zeta: C = (pi d^2/4)/(rho0 sqrt(zeta R T0))."""
    return (math.pi * d * d / 4.0) / (RHO0 * math.sqrt(zeta * gas_constant * T0))


def levels_for(waveform: str) -> tuple[str, ...]:
    """The switching time acts on the square PWM only (the sine is a prescribed valve
    pressure): with the sine, (e) is (d) and is not run again."""
    return LEVELS if waveform == "square" else LEVELS[:-1]


def fallback_seconds(pair: tuple[Mapping[str, float], Mapping[str, float]]) -> float:
    """FALLBACK, scaled with the square of the pair's widest line over FALLBACK_D."""
    widest = max(params.full(side)[name] for side in pair for name in ("D_L", "D0"))
    return FALLBACK * max(1.0, (widest / FALLBACK_D) ** 2)
