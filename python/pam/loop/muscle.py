"""The muscle, its load and the position controller of the closed loop, as numpy
formulas: the independent statement of muscle.fmu's and controller.fmu's physics that
pam.loop.monolithic integrates with pam.model.reference's pipeline and bladder.

Written from docs/muscle.md and the FMUs' documentation, never from their binaries; it
shares no code with them. A FESTO DMSP-10 fluidic muscle (inner diameter 10 mm) with
the static force law

    F = max0(A p_g (a (1 - epsilon kappa)^2 - b) - F_el(kappa)),  p_g = p - p_A,
    A = pi D0^2/4,  a = 3/tan^2(alpha0),  b = 1/sin^2(alpha0),
    F_el = F_e0 + F_e1 (1 - exp(-kappa/kappa_e))   (its tangent at 0 for kappa < 0),

lifts a hanging load of mass M: M x'' = F(p - p_A, x/L_n) - M g - c x' + F_lower -
F_upper, the end stops at x = 0 and x = kappa_max L_n each a spring k_stop and a
damper c_stop acting only inside the stop. max0 is max(f, 0) with its corner rounded
over [0, w] by 2 f^2/w - f^3/w^2 (w = 1 N for forces, 1e-5 m for a stop's depth), as
the FMU rounds it. The bladder's volume change is neglected, as the paper does.

The controller samples the lift at every PWM period start t0 + k/n: e = x_target - x;
inside the band |e| <= band the duty is 0 and the integral waits; else duty =
clip(K_p e + K_i I, 0, 1), and I grows by e/n unless the duty is clipped and e drives
it further into the clip (conditional integration).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

# muscle.fmu's parameters (docs/muscle.md): a DMSP-10-250 lifting 5 kg
DEFAULTS: dict[str, float] = {
    "p_A": 0.098e6, "L_n": 0.25, "M": 5.0, "c": 100.0, "g": 9.81, "x_start": 0.0,
    "kappa_max": 0.25, "D0": 0.01, "alpha0": 0.3808, "epsilon": 1.114, "F_e0": 40.2,
    "F_e1": 147.3, "kappa_e": 0.02366, "k_stop": 1e6, "c_stop": 4e3,
}
# controller.fmu's parameters (docs/muscle.md); x is its input's start
CONTROLLER_DEFAULTS: dict[str, float] = {
    "x": 0.0, "x_target": 0.015, "K_p": 100.0, "K_i": 0.0, "band": 5e-4, "n": 40.0,
}
FORCE_ROUNDING = 1.0  # N
STOP_ROUNDING = 1e-5  # m


def full_params(params: Mapping[str, float], defaults: Mapping[str, float] = DEFAULTS
                ) -> dict[str, float]:
    """`defaults` overlaid with `params`; an unknown name raises."""
    unknown = set(params) - set(defaults)
    if unknown:
        raise ValueError(f"unknown parameter(s) {', '.join(sorted(unknown))}")
    return {**defaults, **{k: float(v) for k, v in params.items()}}


def max0(f: float, w: float) -> float:
    """max(f, 0), its corner rounded over [0, w]: continuous with its slope."""
    if f <= 0.0:
        return 0.0
    if f >= w:
        return f
    r = f / w
    return f * r * (2.0 - r)


def max0_slope(f: float, w: float) -> float:
    """d max0/df: 0, then r (4 - 3 r) with r = f/w, then 1."""
    if f <= 0.0:
        return 0.0
    return 1.0 if f >= w else f / w * (4.0 - 3.0 * f / w)


def braid(m: Mapping[str, float], kappa: float) -> float:
    """The braid's pull per pascal of gauge pressure, N/Pa."""
    area = math.pi * m["D0"] ** 2 / 4.0
    a, b = 3.0 / math.tan(m["alpha0"]) ** 2, 1.0 / math.sin(m["alpha0"]) ** 2
    return area * (a * (1.0 - m["epsilon"] * kappa) ** 2 - b)


def elastic(m: Mapping[str, float], kappa: float) -> float:
    """The bladder's elastic resistance, N; beyond full length (kappa < 0, only inside
    the lower stop's compliance) its tangent at 0, which stays bounded."""
    if kappa >= 0.0:
        return m["F_e0"] + m["F_e1"] * (1.0 - math.exp(-kappa / m["kappa_e"]))
    return m["F_e0"] + m["F_e1"] * kappa / m["kappa_e"]


def force(m: Mapping[str, float], p: float, kappa: float) -> float:
    """The muscle's pull at absolute bladder pressure p and contraction kappa, N."""
    return max0((p - m["p_A"]) * braid(m, kappa) - elastic(m, kappa), FORCE_ROUNDING)


def stop_push(m: Mapping[str, float], depth: float, rate: float) -> float:
    """A stop's push for a penetration depth and its rate: the spring starts with zero
    slope and the damper with zero strength at contact, and the push is never a pull."""
    engaged = max0_slope(depth, STOP_ROUNDING)
    push = m["k_stop"] * max0(depth, STOP_ROUNDING) + m["c_stop"] * engaged * rate
    return max0(push, FORCE_ROUNDING)


def load_rhs(m: Mapping[str, float], p: float, x: float, v: float) -> tuple[float, float]:
    """(x', v') of the load at bladder pressure p."""
    x_max = m["kappa_max"] * m["L_n"]
    lower = stop_push(m, -x, -v)
    upper = stop_push(m, x - x_max, v)
    pull = force(m, p, x / m["L_n"])
    return v, (pull + lower - upper - m["c"] * v) / m["M"] - m["g"]


def bladder_volume(m: Mapping[str, float], kappa: float) -> float:
    """The bladder's volume at contraction kappa, m^3, of the ideal braid whose pull is
    the force law's braid term with epsilon = 1 (Chou and Hannaford: the pull is
    -p_g dV/dL, the threads keep their length L_n/cos(alpha0)): V = A L_n (1 - kappa)
    (1 - (1 - kappa)^2 cos^2(alpha0))/sin^2(alpha0), A L_n at full length, the pipe
    pam.fmu's bladder is. Not in the loop's physics (the model neglects the volume
    change); for stating how large that change is."""
    area = math.pi * m["D0"] ** 2 / 4.0
    c2, s2 = math.cos(m["alpha0"]) ** 2, math.sin(m["alpha0"]) ** 2
    u = 1.0 - kappa
    return area * m["L_n"] * u * (1.0 - u * u * c2) / s2


def holding_pressure(m: Mapping[str, float], x: float) -> float:
    """The absolute pressure whose pull holds the load at rest at lift x (between the
    stops): F(p, x/L_n) = M g, solved in closed form (the force is linear in p where it
    is above the rounding width)."""
    kappa = x / m["L_n"]
    weight = m["M"] * m["g"]
    if weight < FORCE_ROUNDING:
        raise ValueError("the load is below the force's rounding width")
    per_pascal = braid(m, kappa)
    if per_pascal <= 0.0:
        raise ValueError(f"at kappa = {kappa:g} the braid no longer pulls")
    return m["p_A"] + (weight + elastic(m, kappa)) / per_pascal


@dataclass
class Controller:
    """The sampled law: one sample per PWM period start, the duty held until the next."""

    x_target: float
    K_p: float
    K_i: float
    band: float
    n: float
    integral: float = 0.0

    @classmethod
    def from_params(cls, params: Mapping[str, float]) -> Controller:
        c = full_params(params, CONTROLLER_DEFAULTS)
        return cls(c["x_target"], c["K_p"], c["K_i"], c["band"], c["n"])

    def sample(self, x: float) -> float:
        """The duty of the period that starts now, from the lift x sampled now."""
        e = self.x_target - x
        if abs(e) <= self.band:  # at the target: the valve exhausts, the integral waits
            return 0.0
        u = self.K_p * e + self.K_i * self.integral
        duty = min(1.0, max(0.0, u))
        clipped_further = (u >= 1.0 and e > 0.0) or (u <= 0.0 and e < 0.0)
        if self.K_i != 0.0 and not clipped_further:
            self.integral += e / self.n
        return duty
