"""What the ablation's measurement and its rendering share: the fidelity levels, the
waveforms, the paper's cases it runs, the choices of section 12 and where the files
are."""

from __future__ import annotations

import math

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
