"""Checks of the segmented lines (docs/model.md, section 13) against analytic acoustics, their
convergence in the number of segments N, and mass conservation. The formulas of the
model and of its acoustics come from pam.model.reference.

The test line. A closed-end line fed at imposed pressure is built from the model's own
parts, so that nothing but the line is tested:
- "pipeline": Model 2's pipeline. The valve pressure is constant (waveform 3, pS =
  p_supply) and enters through a supply orifice of d = 0.1 m, zeta = 1, whose (regularised,
  linear near zero pressure difference) conductance is about 1e4 times the line's
  characteristic admittance fL/a: the inlet node is held at pS, a pressure-release end,
  and what is left is a damping below 1e-4 of the frequency, no shift. The far end
  feeds the lumped bladder through d1 = 1 um, a leak of 3e-7 of the admittance: a
  closed end. Nothing else couples to the line.
- "bladder": Model 1's bladder line, fed from pS through the same large orifice, a
  1 mm pipeline (N_L = 1) and an equally large d1 (zeta1 = 1). The pipeline has the
  bladder's diameter, so acoustically it lengthens the line: Lx = L0 + L (0.05 %).
lambda = 0 in both; the quadratic friction would not enter a linearisation at rest
anyway (its slope at v = 0 is zero). All pressures start at p_supply, the gas at rest:
the initial state is then an equilibrium of the right-hand side.

Resonances are the eigenvalues of the analytic Jacobian (core.linearise) at that
equilibrium: the lightly damped complex pairs (|Re| < 1 % of Im), frequency Im/(2 pi).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pam.acoustics import line_modes
from pam.engine import core, params
from pam.model import reference

LINES = ("pipeline", "bladder")
ISOTHERMAL, ADIABATIC = 1, 2
REST_PRESSURE = 0.5e6  # Pa, the mean pressure the line rests at (p_supply, p_init)
TINY_PIPE = 1e-3  # m, the feed pipeline of the "bladder" test line
LIGHT_DAMPING = 0.01  # |Re(lambda)|/Im(lambda) below which an eigenvalue is a resonance


# ---- the test line ---------------------------------------------------------------------

def lossless_line(line: str, segments: int, capacitance: int = ISOTHERMAL,
                  **overrides: float) -> dict[str, float]:
    """Overrides making `line` a lossless closed-end line fed at imposed pressure (see
    the module docstring), cut into `segments`, at rest at REST_PRESSURE."""
    base = {"waveform": 3, "lambda": 0.0, "friction": 1, "p_supply": REST_PRESSURE,
            "p_init": REST_PRESSURE, "capacitance": capacitance, "d": 0.1, "zeta": 1.0}
    if line == "pipeline":
        base |= {"model": 2, "d1": 1e-6, "N_L": segments, "N_0": 1}
    elif line == "bladder":
        diameter = overrides.get("D0", params.defaults()["D0"])
        base |= {"model": 1, "L": TINY_PIPE, "D_L": diameter, "d1": 0.1,
                 "zeta1": 1.0, "N_L": 1, "N_0": segments}
    else:
        raise ValueError(f"line {line!r} is not one of {', '.join(LINES)}")
    return base | overrides


def line_length(values: Mapping[str, float], line: str) -> float:
    """The acoustic length Lx of the test line (the bladder's includes its feed pipe)."""
    v = params.full(values)
    return v["L"] if line == "pipeline" else v["L0"] + v["L"]


def closed_end(line: str) -> str:
    """The output that reads the test line's closed end."""
    return "p22" if line == "pipeline" else "p2"


def after_fronts(values: Mapping[str, float]) -> float:
    """A time after the one-cell start-up rule has switched off (eqs. 4, 23)."""
    return 2.0 * max(reference.front_delays(params.full(values)))


def modes(values: Mapping[str, float], count: int = 2,
          max_damping: float = LIGHT_DAMPING) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies in Hz, damping ratios -Re/|lambda|) of the `count` lowest modes whose
    damping ratio is below `max_damping`, from the linearisation at the initial state,
    which must be an equilibrium (ValueError if it is not)."""
    y, ydot, jac = core.linearise(values, after_fronts(values))
    scale = np.abs(jac).max() * np.maximum(np.abs(y), 1.0)
    if np.any(np.abs(ydot) > 1e-12 * scale):
        raise ValueError("the initial state is not an equilibrium: linearise at rest")
    lam = np.linalg.eigvals(jac)
    lam = lam[(lam.imag > 0) & (-lam.real < max_damping * np.abs(lam))]
    lam = lam[np.argsort(lam.imag)][:count]
    return lam.imag / (2 * np.pi), -lam.real / np.abs(lam)


def resonances(values: Mapping[str, float], count: int = 2) -> np.ndarray:
    """The `count` lowest resonance frequencies (Hz): modes damped by less than
    LIGHT_DAMPING (see `modes`)."""
    return modes(values, count)[0]


def at_rest(values: Mapping[str, float], pressure: float) -> dict[str, float]:
    """`values` with the valve open (waveform 3) and every volume at `pressure`, the
    gas at rest: an equilibrium to linearise at. The orifices then sit in their
    regularised linear band, conductance 1.5*beta*sqrt(2p/dp_reg) (docs/model.md, section 4)."""
    return {**values, "waveform": 3, "p_supply": pressure, "p_init": pressure}


# ---- the front -------------------------------------------------------------------------

@dataclass(frozen=True)
class StepResponse:
    tau: np.ndarray  # time over the travel time Lx/a
    rise: np.ndarray  # closed-end pressure rise over the step
    travel: float  # Lx/a, s


def step_response(line: str, segments: int = 64, capacitance: int = ISOTHERMAL,
                  step: float = 0.01, span: float = 1.5, points: int = 601,
                  rtol: float = 1e-6) -> StepResponse:
    """The closed end after the inlet pressure steps by `step` (relative) at t = 0. The
    step is small: a large one travels as a shock, faster than a (isothermal shock
    Mach number sqrt(p_after/p_before))."""
    values = lossless_line(line, segments, capacitance,
                           p_supply=REST_PRESSURE * (1 + step))
    travel = line_length(values, line) / line_modes.wave_speed(params.full(values))
    tau = np.linspace(0.0, span, points)
    out, _ = core.simulate(values, tau * travel, rtol=rtol)
    rise = (out[closed_end(line)] - REST_PRESSURE) / (REST_PRESSURE * step)
    return StepResponse(tau, rise, travel)


# ---- conservation ----------------------------------------------------------------------

def mass_residual(values: Mapping[str, float], t_out: np.ndarray,
                  rtol: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """(gas mass in the lines counted from the node pressures - mass at t0 - m_in, m_in)
    at t_out. For N = 1, m_in is the local mL + m - m(t0) of the mass states, so this
    compares those with the pressures; for N > 1 m_in is the integral of G_S."""
    v = params.full(values)
    lumped = int(v["model"]) == 2
    mass, m_in = np.empty(len(t_out)), np.empty(len(t_out))
    with core.Run(values, rtol=rtol, t0=float(t_out[0])) as run:
        for i, t in enumerate(t_out):
            m_in[i] = run.advance(np.array([t]))["m_in"][0]
            pipe, bladder = run.profile()
            mass[i] = reference.line_mass(pipe, v["L"], v["D_L"], v)
            mass[i] += (reference.lumped_bladder_mass(float(bladder[0]), v) if lumped
                        else reference.line_mass(bladder, v["L0"], v["D0"], v))
    return mass - mass[0] - (m_in - m_in[0]), m_in


# ---- convergence in N ----------------------------------------------------------------

def segmented(values: Mapping[str, float], segments: int) -> dict[str, float]:
    """`values` with N segments on every line that can have them (Model 2: pipeline)."""
    lumped = int(params.full(values)["model"]) == 2
    return {**values, "N_L": segments, "N_0": 1 if lumped else segments}


def observed_order(amplitudes: Sequence[float], ratio: float = 2.0) -> tuple[float, bool]:
    """(p, monotone) from the amplitudes at N, ratio*N, ratio^2*N: p = log_ratio of
    |A(N) - A(rN)| / |A(rN) - A(r^2 N)|; monotone is False when the two differences
    have opposite signs (then p says little: not yet in the asymptotic range)."""
    a1, a2, a3 = amplitudes
    e1, e2 = a1 - a2, a2 - a3
    if e2 == 0 or e1 == 0:
        return math.nan, False
    return math.log(abs(e1 / e2)) / math.log(ratio), (e1 > 0) == (e2 > 0)
