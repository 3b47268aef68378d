"""Independent numpy/scipy reference solver of the pipeline-PAM model (docs/model.md), and the
model's named quantities (areas, volumes, masses, delays, modes): the harness takes every
formula of the model from here or from the C core, never writes its own.

Written from docs/model.md alone, to validate the C/FMU implementation; it shares no code
with it. Equation numbers are those of Kotkas, Donskoy et al., Energies 17, 3381
(2024), as docs/model.md gives them.

The right-hand side has jumps (docs/model.md, section 8): the p22*/p2* start-up switches and
the square-PWM edges. The solver is therefore restarted on each piece between
consecutive breakpoints, and the discontinuous parts of the rhs are fixed per piece, so
an implicit method never sees a jump inside a step, not even at a piece's end point.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping

import numpy as np

# docs/model.md, section 2 (Table 2 constants, Fig. 4b geometry) plus the switches. Section 2
# gives no default for model/waveform; Model 1 and the real on-off valve (square) are
# taken, which is what makes the `duty` input's default meaningful.
DEFAULTS: dict[str, float] = {
    "model": 1, "waveform": 1, "friction": 1, "G_from_mL": 0,
    "n": 40.0, "L": 2.0, "D_L": 0.01, "d": 0.008, "zeta": 25.0,
    "L0": 2.0, "D0": 0.01, "d1": 0.008, "zeta1": 25.0,
    "R": 287.0, "k": 1.4, "T_S": 293.0, "c": 340.0, "lambda": 0.03,
    "p_A": 0.098e6, "p_init": 0.098e6, "mu": 1.81e-5, "dp_reg": 100.0,
    "lumped_factor": 1.0,
    "p_supply": 0.5e6, "duty": 0.5,
}
_CHOICES = {"model": (1, 2), "waveform": (1, 2, 3), "friction": (1, 2), "G_from_mL": (0, 1)}
_POSITIVE = ("n", "L", "D_L", "d", "zeta", "L0", "D0", "d1", "zeta1", "R", "k", "T_S",
             "c", "p_A", "p_init", "mu", "lumped_factor", "p_supply")
_MERGE_TOL = 1e-12  # breakpoints closer than this are one event (section 8, brief)
_RE_LAM, _RE_TURB = 2300.0, 4000.0

SQUARE, SINE, DIRECT = 1, 2, 3


def full_params(params: Mapping[str, float]) -> dict[str, float]:
    """Defaults overlaid with `params`; unknown names and invalid values raise."""
    for name in params:
        if name not in DEFAULTS:
            raise ValueError(f"unknown parameter name {name!r}")
    p = {**DEFAULTS, **{k: float(v) for k, v in params.items()}}
    for name, allowed in _CHOICES.items():
        if p[name] not in allowed:
            raise ValueError(f"parameter {name!r} = {p[name]!r} not one of {allowed}")
        p[name] = int(p[name])
    for name in _POSITIVE:
        if not p[name] > 0.0:
            raise ValueError(f"parameter {name!r} = {p[name]!r} must be > 0")
    for name in ("lambda", "dp_reg"):
        if not p[name] >= 0.0:
            raise ValueError(f"parameter {name!r} = {p[name]!r} must be >= 0")
    if not 0.0 <= p["duty"] <= 1.0:
        raise ValueError(f"parameter 'duty' = {p['duty']!r} must lie in [0, 1]")
    return p


# ---------------------------------------------------------------- named quantities
def area(diameter: float) -> float:
    """Cross-section of a line or an orifice (section 12 item 1: f is an area)."""
    return math.pi * diameter ** 2 / 4.0


def bladder_area(p: Mapping[str, float]) -> float:
    """f0: the force is F2 = f0 p2 (eqs. 31, 32)."""
    return area(p["D0"])


def front_delays(p: Mapping[str, float]) -> tuple[float, float]:
    """(L/c, L0/c) from t0: the start-up switches of eqs. 4 and 23."""
    return p["L"] / p["c"], p["L0"] / p["c"]


def front_at_bladder_end(p: Mapping[str, float]) -> float:
    """(L + L0)/c: until then the supply's front cannot have reached the bladder's end."""
    return (p["L"] + p["L0"]) / p["c"]


def node_shares(nodes: int) -> np.ndarray:
    """The fraction of a line each pressure node holds (docs/model.md, section 13): a segment
    each, half a segment at the two ends; a single node holds the whole line."""
    if nodes == 1:
        return np.ones(1)
    share = np.full(nodes, 1.0 / (nodes - 1))
    share[[0, -1]] = 0.5 / (nodes - 1)
    return share


def node_volumes(length: float, diameter: float, nodes: int) -> np.ndarray:
    return area(diameter) * length * node_shares(nodes)


def node_positions(start: float, length: float, nodes: int) -> np.ndarray:
    """Node j of N segments sits at j*length/N; a single node (lumped bladder) mid-line."""
    if nodes == 1:
        return np.array([start + length / 2])
    return start + np.linspace(0.0, length, nodes)


def node_edges(start: float, length: float, nodes: int) -> np.ndarray:
    """The nodes + 1 edges of the nodes' control volumes (node_shares)."""
    edges = start + length * np.concatenate([[0.0], np.cumsum(node_shares(nodes))])
    edges[-1] = start + length
    return edges


def line_mass(pressures: np.ndarray, length: float, diameter: float,
              p: Mapping[str, float]) -> float:
    """Isothermal gas mass of a line from its node pressures: sum p_j V_j/(R T_S)."""
    volumes = node_volumes(length, diameter, pressures.size)
    return float(pressures @ volumes / (p["R"] * p["T_S"]))


def lumped_bladder_mass(pressure: float, p: Mapping[str, float]) -> float:
    """Model 2's gas mass from its pressure: eq. 28 integrated from m(t0) = p_init V0/RT."""
    volume = area(p["D0"]) * p["L0"]
    gained = (pressure - p["p_init"]) / p["lumped_factor"]
    return (p["p_init"] + gained) * volume / (p["R"] * p["T_S"])


# ---------------------------------------------------------------- section 8 events
def _edges(p: Mapping[str, float], t0: float, t_start: float, t_end: float) -> list[float]:
    """Square-PWM edges t0 + j/n and t0 + (j + duty)/n, from integer j (no drift)."""
    duty, n = p["duty"], p["n"]
    if p["waveform"] != SQUARE or duty <= 0.0 or duty >= 1.0:
        return []
    j_lo = max(0, math.floor((t_start - t0) * n) - 1)
    j_hi = math.ceil((t_end - t0) * n) + 1
    out = []
    for j in range(j_lo, j_hi + 1):
        out.append(t0 + j / n)
        out.append(t0 + (j + duty) / n)
    return out


def breakpoints(params: Mapping[str, float], t_start: float, t_end: float,
                *, t0: float | None = None) -> np.ndarray:
    """Section-8 discontinuities b with t_start < b < t_end, sorted and merged.

    `t0` (the start of supply, from which every delay and PWM period counts) defaults
    to `t_start`. Points within 1e-12 s of each other or of an end are merged into it.
    """
    p = full_params(params)
    t0 = t_start if t0 is None else t0
    delay22, delay2 = front_delays(p)
    cand = [t0 + delay22]                              # eq. 4 switch
    if p["model"] == 1:
        cand.append(t0 + delay2)                       # eq. 23 switch
    cand += _edges(p, t0, t_start, t_end)
    out: list[float] = []
    for b in sorted(cand):
        if b - t_start <= _MERGE_TOL or t_end - b <= _MERGE_TOL:
            continue
        if out and b - out[-1] <= _MERGE_TOL:
            continue
        out.append(b)
    return np.asarray(out, dtype=float)


class _Mode:
    """Discontinuous parts of the rhs, fixed over one piece (or at one output time)."""

    def __init__(self, p: Mapping[str, float], t0: float, t: float) -> None:
        s = t - t0
        delay22, delay2 = front_delays(p)
        self.frozen22 = s < delay22                   # eq. 4: p22* = p22(t0)
        self.frozen2 = s < delay2                     # eq. 23: p2* = p2(t0)
        # Section 3: open while frac((t-t0)*n) < duty; duty 0/1 need no phase.
        duty, x = p["duty"], s * p["n"]
        self.valve_open = duty >= 1.0 or (duty > 0.0 and (x - math.floor(x)) < duty)


# ---------------------------------------------------------------- section 4 orifice
def orifice(pa: float, pb: float, beta: float, kexp: float, dp_reg: float) -> float:
    """Regularised mass flow a -> b (eqs. 21, 22, 27, 29); kexp = (k-1)/(2k)."""
    if pa >= pb:
        x, sign, fac = pa * pa - pb * pb, 1.0, 1.0
    else:
        # Backward flow carries (upstream/downstream)^((k-1)/(2k)), as eqs. 21/27 print.
        x, sign, fac = pb * pb - pa * pa, -1.0, (pb / pa) ** kexp
    x0 = dp_reg * (pa + pb)
    # r(x): sqrt above x0, a cubic matching value and slope at x0 below (finite slope
    # at 0, which a stiff solver needs).
    r = math.sqrt(x) if x >= x0 else x / math.sqrt(x0) * (1.5 - 0.5 * x / x0)
    return sign * beta * fac * r


# ---------------------------------------------------------------- section 9 friction
def friction(m_line: float, vol: float, length: float, diam: float, v: float,
             lam: float, reynolds: bool, mu: float) -> float:
    """Friction pressure loss of one line (eqs. 20, 26; section 9 for Reynolds)."""
    rho = m_line / vol
    if not reynolds:
        return lam * (length / diam) * rho * v * abs(v) / 2.0
    re = rho * abs(v) * diam / mu
    if re <= _RE_LAM:
        # 64/Re written out, so that v -> 0 stays finite.
        return 32.0 * mu * length * v / (diam * diam)
    if re >= _RE_TURB:
        lam_re = 0.3164 / re ** 0.25                 # Blasius (section 12 item 6)
    else:
        # Section 9: lambda linear in Re between its values at 2300 and 4000.
        lo, hi = 64.0 / _RE_LAM, 0.3164 / _RE_TURB ** 0.25
        lam_re = lo + (re - _RE_LAM) / (_RE_TURB - _RE_LAM) * (hi - lo)
    return lam_re * (length / diam) * rho * v * abs(v) / 2.0


# ---------------------------------------------------------------- model rhs
class _System:
    """Derived constants, the valve pressure and the per-mode rhs of one run."""

    def __init__(self, p: Mapping[str, float], t0: float) -> None:
        self.p, self.t0 = p, t0
        self.fL = area(p["D_L"])
        self.VL = self.fL * p["L"]
        self.f0 = bladder_area(p)
        self.V0 = self.f0 * p["L0"]
        rt = p["R"] * p["T_S"]
        self.rt = rt
        self.beta_s = area(p["d"]) / math.sqrt(p["zeta"] * rt)
        self.beta_1 = area(p["d1"]) / math.sqrt(p["zeta1"] * rt)
        self.kexp = (p["k"] - 1.0) / (2.0 * p["k"])
        pi0 = p["p_init"]
        mL0, m0 = pi0 * self.VL / rt, pi0 * self.V0 / rt
        if p["model"] == 1:
            self.y0 = np.array([0.0, 0.0, pi0, pi0, pi0, pi0, mL0, m0])
            self.nominal = np.array([1.0, 1.0, 1e5, 1e5, 1e5, 1e5, mL0, m0])
        else:
            self.y0 = np.array([0.0, pi0, pi0, pi0, mL0, m0])
            self.nominal = np.array([1.0, 1e5, 1e5, 1e5, mL0, m0])

    def p_s(self, t: float, mode: _Mode) -> float:
        """Valve outlet pressure pS (section 3; eq. 30 for sine)."""
        p = self.p
        wf = p["waveform"]
        if wf == SQUARE:
            return p["p_supply"] if mode.valve_open else p["p_A"]
        if wf == SINE:
            ph = 2.0 * math.pi * p["n"] * (t - self.t0) - math.pi / 2.0
            return (p["p_supply"] - p["p_A"]) / 2.0 * (math.sin(ph) + 1.0) + p["p_A"]
        return p["p_supply"]

    def rhs(self, mode: _Mode) -> Callable[[float, np.ndarray], list[float]]:
        """The rhs with the piece's mode baked in (never decided from t)."""
        p = self.p
        L, L0, D_L, D0 = p["L"], p["L0"], p["D_L"], p["D0"]
        fL, VL, f0, V0 = self.fL, self.VL, self.f0, self.V0
        bs, b1, kexp, dpr = self.beta_s, self.beta_1, self.kexp, p["dp_reg"]
        lam, re, mu = p["lambda"], p["friction"] == 2, p["mu"]
        cL, c0 = 2.0 * self.rt / VL, 2.0 * self.rt / V0   # half-volume ends
        p22_0 = float(self.y0[3] if p["model"] == 1 else self.y0[2])
        p2_0 = float(self.y0[5]) if p["model"] == 1 else 0.0
        f22, f2 = mode.frozen22, mode.frozen2
        g_mL = p["G_from_mL"] == 1
        p_s = self.p_s

        if p["model"] == 1:
            def f1(t: float, y: np.ndarray) -> list[float]:
                v, v0, p12, p22, p1, p2, mL, m = y.tolist()
                pS = p_s(t, mode)
                GS = orifice(pS, p12, bs, kexp, dpr)            # eq. 21
                G1 = orifice(p22, p1, b1, kexp, dpr)            # eq. 27
                GL = mL * v / L                                  # eq. 12
                G = (mL if g_mL else m) * v0 / L0                # eqs. 24, 25 (sec. 12.3)
                pFR = friction(mL, VL, L, D_L, v, lam, re, mu)   # eq. 20
                pFR0 = friction(m, V0, L0, D0, v0, lam, re, mu)  # eq. 26
                p22s = p22_0 if f22 else p22                     # eq. 4
                p2s = p2_0 if f2 else p2                         # eq. 23
                return [fL * (p12 - p22s - pFR) / mL,            # eq. 4
                        f0 * (p1 - p2s - pFR0) / m,              # eq. 23
                        cL * (GS - GL),                          # eq. 13
                        cL * (GL - G1),                          # eq. 18
                        c0 * (G1 - G),                           # eq. 24
                        c0 * G,                                  # eq. 25
                        GS - G1,                                 # sec. 12 item 2
                        G1]
            return f1

        cP = p["lumped_factor"] * self.rt / V0                   # sec. 12 item 4

        def f2_(t: float, y: np.ndarray) -> list[float]:
            v, p12, p22, pb, mL, _m = y.tolist()
            pS = p_s(t, mode)
            GS = orifice(pS, p12, bs, kexp, dpr)                 # eq. 21
            G1 = orifice(p22, pb, b1, kexp, dpr)                 # eq. 29
            GL = mL * v / L                                      # eq. 12
            pFR = friction(mL, VL, L, D_L, v, lam, re, mu)       # eq. 20
            p22s = p22_0 if f22 else p22                         # eq. 4
            return [fL * (p12 - p22s - pFR) / mL,                # eq. 4
                    cL * (GS - GL),                              # eq. 13
                    cL * (GL - G1),                              # eq. 18
                    cP * G1,                                     # eq. 28
                    GS - G1,
                    G1]
        return f2_

    def outputs(self, t: float, y: np.ndarray) -> dict[str, float]:
        """Outputs and locals at one time (sections 4, 6, 7; eqs. 31, 32)."""
        p = self.p
        # Every rule is right-continuous ("... while t - t0 < L0/c", "open while phase
        # < duty"); the tiny offset makes an output time on a breakpoint, up to float
        # noise in t_out, take the value that starts there.
        mode = _Mode(p, self.t0, t + 1e-13)
        pS = self.p_s(t, mode)
        if p["model"] == 1:
            v, v0, p12, p22, p1, p2, mL, m = (float(a) for a in y)
            p2_out = float(self.y0[5]) if mode.frozen2 else p2   # eq. 23 / sec. 7
        else:
            v, p12, p22, p2, mL, m = (float(a) for a in y)
            v0, p1, p2_out = 0.0, p2, p2
        GS = orifice(pS, p12, self.beta_s, self.kexp, p["dp_reg"])
        G1 = orifice(p22, p1, self.beta_1, self.kexp, p["dp_reg"])
        return {"p2": p2_out, "F2": self.f0 * p2_out, "pS": pS, "p12": p12,
                "p22": p22, "p1": p1, "v": v, "v0": v0, "mL": mL, "m": m,
                "G_S": GS, "G_1": G1, "p2_state": p2}


OUTPUT_NAMES = ("p2", "F2", "pS", "p12", "p22", "p1", "v", "v0", "mL", "m", "G_S", "G_1")


def simulate_reference(params: Mapping[str, float], t_out: np.ndarray, *,
                       rtol: float = 1e-10, atol_scale: float | None = None,
                       method: str = "Radau") -> dict[str, np.ndarray]:
    """Integrate docs/model.md from t0 = t_out[0] and sample at `t_out`.

    atol per state is (atol_scale or rtol) * nominal: 1e5 Pa for pressures, 1 m/s for
    velocities, the initial value for masses. Returns arrays keyed 't' and
    OUTPUT_NAMES (plus 'p2_state', the Model 1 state p2 behind the output p2*).
    """
    from scipy import integrate  # here: the harness imports this module for its formulas

    p = full_params(params)
    if method not in ("Radau", "LSODA", "BDF"):
        raise ValueError(f"method {method!r} not one of Radau, LSODA, BDF")
    # Validation use wants rtol <= 1e-9; looser values are allowed for quick checks.
    if not 0.0 < rtol <= 1e-3:
        raise ValueError(f"rtol = {rtol!r} must lie in (0, 1e-3]")
    t_out = np.asarray(t_out, dtype=float)
    if t_out.ndim != 1 or t_out.size == 0 or np.any(np.diff(t_out) < 0.0):
        raise ValueError("t_out must be a non-empty, non-decreasing 1-D array")
    t0, t_end = float(t_out[0]), float(t_out[-1])
    sysm = _System(p, t0)
    atol = (rtol if atol_scale is None else atol_scale) * sysm.nominal

    ys = np.empty((t_out.size, sysm.y0.size))
    ys[t_out == t0] = sysm.y0
    knots = [t0, *breakpoints(p, t0, t_end, t0=t0).tolist(), t_end]
    y = sysm.y0.copy()
    for a, b in itertools.pairwise(knots):
        if b <= a:
            continue
        mode = _Mode(p, t0, 0.5 * (a + b))     # decided once for the whole piece
        # scipy's finite-difference Jacobian grows its probe without bound on columns
        # the rhs ignores (e.g. the frozen p2); the overflow warning it emits is noise.
        with np.errstate(over="ignore"):
            sol = integrate.solve_ivp(sysm.rhs(mode), (a, b), y, method=method,
                                      rtol=rtol, atol=atol, dense_output=True)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        inside = (t_out > a) & (t_out < b)
        if np.any(inside):
            ys[inside] = sol.sol(t_out[inside]).T
        y = sol.y[:, -1].copy()
        ys[t_out == b] = y                    # a breakpoint takes its piece's end value
    rows = [sysm.outputs(float(t), yy) for t, yy in zip(t_out, ys, strict=True)]
    res = {"t": t_out.copy()}
    for name in (*OUTPUT_NAMES, "p2_state"):
        res[name] = np.array([r[name] for r in rows])
    return res


# ---------------------------------------------------------------- for a larger system
def initial_state(params: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """The state at t0 and its nominal scale (the atol of simulate_reference), for a
    host that integrates the model inside a larger system (pam.loop.monolithic)."""
    sysm = _System(full_params(params), 0.0)
    return sysm.y0.copy(), sysm.nominal.copy()


def piece(params: Mapping[str, float], t0: float, a: float, b: float
          ) -> tuple[Callable[[float, np.ndarray], list[float]], Callable[[np.ndarray], float]]:
    """The rhs on [a, b], an interval between consecutive breakpoints (params' duty is
    that of its PWM period), and the output p2 (p2* of eq. 23; Model 2's p) of a state
    there: the law fixed over the piece, as simulate_reference does."""
    p = full_params(params)
    sysm, mode = _System(p, t0), _Mode(p, t0, 0.5 * (a + b))
    i, held = (5, mode.frozen2) if p["model"] == 1 else (3, False)
    p2_0 = float(sysm.y0[i])
    return sysm.rhs(mode), lambda y: p2_0 if held else float(y[i])
