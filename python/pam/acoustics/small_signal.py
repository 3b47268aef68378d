"""The small-signal frequency response of the C core about an equilibrium, from its
analytic Jacobian: H(i omega) = c^T (i omega I - J)^{-1} b, the input p_supply.

The equilibrium: the valve open and direct (waveform 3, pS = p_supply), every pressure
at p_supply = p_init and the gas at rest. J is core.linearise's analytic Jacobian there;
b, the column of the input, is a central difference of the right-hand side in p_supply
(the state held fixed). The step stays inside the orifice's regularised band, where the
flow is a cubic of the pressures, so the difference is accurate to O(step/dp_reg)^2.
Rows and columns of states that nothing depends on (m_in, the mass counter) are
dropped: they do not change the response and would make J singular at omega = 0.

States are scaled by their magnitude (pressures ~1e5 Pa, velocities ~1 m/s) before each
solve, a similarity transform that leaves H unchanged and the matrix better balanced.

Only segmented layouts (N_L or N_0 above 1) are covered. Their state vector
(c_src/pam/pam_lines.h): [m_in, pipeline, bladder], a line of N segments being N + 1 nodes
and N segments interleaved with a stride of 2 + heat + shear states: node j holds q_j
(its density times R T_S) and its heat states theta (K), segment i its velocity and
its shear states; Model 2's lumped bladder is a line of one node. A node's pressure is
p = q (1 + sum theta/T_S), at rest (theta = 0) dp = dq + (p/T_S) sum dtheta. The core
does not report its layout, so the stride and the heat-state count are found from the
state counts of two segment counts (layout()).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import linalg, optimize

from pam.engine import core

DIRECT = 3  # waveform: pS = p_supply
STEP_OF_REGULARISATION = 0.01  # central-difference step, a fraction of dp_reg

Response = Callable[[np.ndarray], np.ndarray]  # H at frequencies in Hz


def full_values(params: Mapping[str, float]) -> dict[str, float]:
    """The core's defaults overlaid with params."""
    return {row["name"]: row["start"] for row in core.variables()} | dict(params)


@dataclass(frozen=True)
class Layout:
    """Where the nodes of a segmented layout sit in its state vector."""

    states: int
    stride: int  # states per node + segment
    heat: int  # heat states per node
    pipeline: int  # segments of the pipeline
    bladder: int  # segments of the bladder, 0 for Model 2's lumped one

    def node(self, line: str, j: int) -> int:
        """State index of node j's q on the "pipeline" or the "bladder"."""
        if line == "pipeline":
            return 1 + j * self.stride
        if line == "bladder":
            return 2 + self.pipeline * self.stride + self.heat + j * self.stride
        raise ValueError(f"line {line!r} is not pipeline or bladder")


def layout(params: Mapping[str, float]) -> Layout:
    """The layout of params; with S segments in all, n = 3 + S stride + 2 heat."""
    v = full_values(params)
    n_l, model = int(v["N_L"]), int(v["model"])
    n_0 = 0 if model == 2 else int(v["N_0"])
    if n_l <= 1 and int(v["N_0"]) <= 1:
        raise ValueError("the one-cell layouts (N_L = N_0 = 1) have another state vector")
    n = core.state_count(params)
    # one segment more, or one fewer at the core's largest N_L (256)
    most = next(float(row["max"]) for row in core.variables() if row["name"] == "N_L")
    step = 1 if n_l < most else -1
    stride = (core.state_count(dict(params) | {"N_L": n_l + step}) - n) * step
    heat, odd = divmod(n - 3 - (n_l + n_0) * stride, 2)
    if odd or heat < 0 or stride < 2 + heat:
        raise ValueError(f"{n} states with a stride of {stride} fit no segmented layout")
    return Layout(n, stride, heat, n_l, n_0)


def node_pressure(params: Mapping[str, float], line: str, j: int,
                  lay: Layout | None = None) -> np.ndarray:
    """c of the node's pressure at rest: dp = dq + (p_init/T_S) sum dtheta."""
    v, lay = full_values(params), lay or layout(params)
    c = np.zeros(lay.states)
    k = lay.node(line, j)
    c[k] = 1.0
    c[k + 1:k + 1 + lay.heat] = v["p_init"] / v["T_S"]
    return c


def bladder_pressure(params: Mapping[str, float], lay: Layout | None = None) -> np.ndarray:
    """c of p2: Model 2's lumped bladder, or Model 1's last bladder node."""
    lay = lay or layout(params)
    return node_pressure(params, "bladder", lay.bladder, lay)


@dataclass(frozen=True)
class Linearisation:
    """dx/dt = J x + b u about the equilibrium y, on the kept states."""

    y: np.ndarray  # the full equilibrium state
    jac: np.ndarray  # on the kept states
    b: np.ndarray  # d ydot / d p_supply, on the kept states
    kept: np.ndarray  # indices of the kept states in the full state


def linearise(params: Mapping[str, float], t: float = 0.0, keep: Sequence[int] = (),
              step: float | None = None) -> Linearisation:
    """The linearisation at the initial state of params with waveform 3 and p_supply =
    p_init, which must be an equilibrium (ValueError if it is not). States in `keep` are
    never dropped."""
    v = full_values(params)
    at_rest = dict(params) | {"waveform": DIRECT, "p_supply": v["p_init"]}
    y, ydot, jac = core.linearise(at_rest, t)
    scale = np.abs(jac).max() * np.maximum(np.abs(y), 1.0)
    if np.any(np.abs(ydot) > 1e-12 * scale):
        raise ValueError("the initial state is not an equilibrium")
    if step is None:
        if not v["dp_reg"] > 0.0:
            raise ValueError("dp_reg = 0: an orifice at rest has an infinite conductance")
        step = STEP_OF_REGULARISATION * v["dp_reg"]
    rhs = [core.linearise(at_rest | {"p_supply": v["p_init"] + sign * step}, t, y)[1]
           for sign in (1.0, -1.0)]
    b = (rhs[0] - rhs[1]) / (2.0 * step)
    kept = np.arange(y.size)
    while True:  # drop states that no kept state depends on, until none is left
        sub = jac[np.ix_(kept, kept)]
        unused = [i for i, col in enumerate(sub.T) if not np.any(col) and kept[i] not in keep]
        if not unused:
            break
        kept = np.delete(kept, unused)
    return Linearisation(y, jac[np.ix_(kept, kept)], b[kept], kept)


def frequency_response(lin: Linearisation, freq: np.ndarray,
                       outputs: Sequence[np.ndarray]) -> np.ndarray:
    """c . x(i omega)/p_supply for every c (over the full state) in outputs: an array of
    shape (len(freq), len(outputs)). ValueError if an output reads a dropped state."""
    c = np.array(outputs, dtype=float)
    if np.any(np.delete(c, lin.kept, axis=1)):
        raise ValueError("an output reads a state that was dropped: keep it")
    scale = np.maximum(np.abs(lin.y[lin.kept]), 1.0)
    a = lin.jac * (1.0 / scale)[:, None] * scale[None, :]  # D^-1 J D
    b, c = lin.b / scale, c[:, lin.kept] * scale[None, :]
    n = a.shape[0]
    rows, cols = np.nonzero(a)
    lower, upper = int(max(np.max(rows - cols), 0)), int(max(np.max(cols - rows), 0))
    # the lines' Jacobian is a band (pam_lines.h): banded LU costs n (l + u)^2, not n^3
    banded = lower + upper + 1 < n // 4
    if banded:
        band = np.zeros((lower + upper + 1, n), dtype=complex)
        for d in range(-lower, upper + 1):
            band[upper - d, max(d, 0):n + min(d, 0)] = -np.diagonal(a, d)
    out = np.empty((np.size(freq), c.shape[0]), dtype=complex)
    for i, f in enumerate(np.atleast_1d(np.asarray(freq, dtype=float))):
        s = 2j * np.pi * f
        if banded:
            band[upper] = s - np.diagonal(a)
            x = linalg.solve_banded((lower, upper), band, b, check_finite=False)
        else:
            x = linalg.solve(s * np.eye(n) - a, b, check_finite=False)
        out[i] = c @ x
    return out


def bladder_over_inlet(params: Mapping[str, float]) -> Response:
    """p2/p12 as a function of frequency (Hz): the bladder pressure over the pipeline's
    inlet node, Bergh and Tijdeman's p_L/p_0 (the supply orifice drops out of the
    ratio). Linearised once; each call solves at its frequencies."""
    lay = layout(params)
    outputs = (bladder_pressure(params, lay), node_pressure(params, "pipeline", 0, lay))
    lin = linearise(params, keep=np.flatnonzero(outputs[0] + outputs[1]))

    def response(freq: np.ndarray) -> np.ndarray:
        h = frequency_response(lin, freq, outputs)
        return h[:, 0] / h[:, 1]

    return response


def tube_case(*, length: float, diameter: float, volume: float, p_mean: float,
              capacitance: int, segments: int = 64, **overrides: float) -> dict[str, float]:
    """Model 2 parameters for a tube (the pipeline, `segments` segments, laminar
    friction) ending in a volume (the lumped bladder, a cylinder as long as it is wide:
    only its volume enters Model 2, its shape only a heat-conducting reference), both
    orifices transparent: d = d1 = 0.1 m, zeta = zeta1 = 1, whose conductance at rest,
    1.5 beta sqrt(2 p/dp_reg), is some 1e5 times the characteristic admittance A/a of a
    tube of a few millimetres."""
    bladder_diameter = (4.0 * volume / np.pi) ** (1.0 / 3.0)
    return {"model": 2, "waveform": DIRECT, "friction": 2, "capacitance": capacitance,
            "N_L": segments, "N_0": 1, "L": length, "D_L": diameter,
            "L0": bladder_diameter, "D0": bladder_diameter, "d": 0.1, "zeta": 1.0,
            "d1": 0.1, "zeta1": 1.0, "p_supply": p_mean, "p_init": p_mean} | overrides


# ---- comparing two responses --------------------------------------------------------------


@dataclass(frozen=True)
class Peak:
    freq: float  # Hz
    amplitude: float  # |H| there


def peaks(response: Response, freq: np.ndarray) -> list[Peak]:
    """Local maxima of |response| on the grid freq, each refined between its
    neighbours (bounded scalar search on the response itself)."""
    amp = np.abs(response(freq))
    found = []
    for i in np.flatnonzero((amp[1:-1] > amp[:-2]) & (amp[1:-1] >= amp[2:])) + 1:
        res = optimize.minimize_scalar(lambda f: -abs(complex(response(np.array([f]))[0])),
                                       bounds=(freq[i - 1], freq[i + 1]), method="bounded",
                                       options={"xatol": 1e-6 * freq[i]})
        found.append(Peak(float(res.x), float(-res.fun)))
    return found


@dataclass(frozen=True)
class Comparison:
    model: list[Peak]
    reference: list[Peak]
    rms: float  # of |H|/|H_ref| - 1 on the grid
    worst: float  # largest |H|/|H_ref| - 1 in magnitude, signed

    def peak_errors(self, count: int = 2) -> list[tuple[float, float]]:
        """(amplitude, frequency) relative errors of the `count` lowest resonances."""
        return [(m.amplitude / r.amplitude - 1.0, m.freq / r.freq - 1.0)
                for m, r in zip(self.model[:count], self.reference[:count], strict=True)]


def compare(model: Response, reference: Response, freq: np.ndarray) -> Comparison:
    """Amplitude ratios |H| of model against reference over the grid freq."""
    err = np.abs(model(freq)) / np.abs(reference(freq)) - 1.0
    return Comparison(peaks(model, freq), peaks(reference, freq),
                      float(np.sqrt(np.mean(err**2))), float(err[np.argmax(np.abs(err))]))
