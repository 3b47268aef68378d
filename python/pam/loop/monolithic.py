"""The closed loop as one monolithic hybrid system, the independent check of its
co-simulation: pam.model.reference's pipeline and bladder (the paper's one-cell Model 1
or Model 2) and pam.loop.muscle's muscle, load and controller, integrated together by
scipy.

Hybrid: the duty is a discrete state. At every PWM period start s_k = t0 + k/n the
controller samples the lift x(s_k) of the integrated state and sets the duty of period
k; between period starts the continuous states (the pneumatic ones and x, v) are
integrated as one ODE, the bladder pressure p2 driving the load within the same right-
hand side, restarted at every discontinuity inside the period (the valve edge s_k +
duty/n, the start-up switches) as pam.model.reference restarts. No communication step,
no hold of an input: the co-simulation (pam.loop.cosimulation) converges to this as its
step shrinks. The physics is that of pam.model.reference and pam.loop.muscle; this
module only composes and integrates.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping

import numpy as np

from pam.loop import muscle
from pam.model import reference

NAMES = ("x", "duty", "p2", "F", "kappa", "v")


def simulate_loop(pam: Mapping[str, float], load: Mapping[str, float],
                  controller: Mapping[str, float], t_out: np.ndarray, *,
                  rtol: float = 1e-9, method: str = "Radau") -> dict[str, np.ndarray]:
    """The loop from t0 = t_out[0] (at rest at x_start, every volume at p_init),
    sampled at t_out: 'time' and NAMES. `pam` are pam.fmu's parameters (its `duty` is
    the controller's), `load` muscle.fmu's, `controller` controller.fmu's; the PWM
    frequency must be the same in pam and controller."""
    from scipy import integrate  # here: the harness imports the package for its formulas

    p = reference.full_params({k: v for k, v in pam.items() if k != "duty"})
    m = muscle.full_params(load)
    law = muscle.Controller.from_params(controller)
    n = p["n"]
    if not math.isclose(law.n, n, rel_tol=1e-12):
        raise ValueError(f"the PWM frequency differs: pam {n:g} Hz, controller {law.n:g} Hz")
    t_out = np.asarray(t_out, dtype=float)
    if t_out.ndim != 1 or t_out.size == 0 or np.any(np.diff(t_out) < 0.0):
        raise ValueError("t_out must be a non-empty, non-decreasing 1-D array")
    t0, t_end = float(t_out[0]), float(t_out[-1])
    y_pam, nominal = reference.initial_state(p)
    x_max = m["kappa_max"] * m["L_n"]
    y = np.concatenate([y_pam, [m["x_start"], 0.0]])
    # the muscle's scales as muscle.fmu's solver has them: the stroke, a stroke in 0.1 s
    atol = rtol * np.concatenate([nominal, [x_max, 10.0 * x_max]])
    npam = y_pam.size
    out = {name: np.full(t_out.size, np.nan) for name in NAMES}

    def record(mask: np.ndarray, states: np.ndarray, duty: float, p2_of: object) -> None:
        for i, z in zip(np.flatnonzero(mask), states, strict=True):
            p2 = p2_of(z[:npam])  # type: ignore[operator]
            x, v = float(z[npam]), float(z[npam + 1])
            out["x"][i], out["v"][i], out["kappa"][i] = x, v, x / m["L_n"]
            out["p2"][i], out["duty"][i] = p2, duty
            out["F"][i] = muscle.force(m, p2, x / m["L_n"])

    k = 0
    while k == 0 or t0 + k / n < t_end - 1e-12:
        start, stop = t0 + k / n, t0 + (k + 1) / n
        if stop > t_end - 1e-12:  # the last period ends at t_end, whatever its rounding
            stop = t_end
        duty = law.sample(float(y[npam]))       # the discrete update, exactly at s_k
        period = {**p, "duty": duty}
        knots = [start, *reference.breakpoints(period, start, stop, t0=t0).tolist(), stop]
        for a, b in itertools.pairwise(knots):
            if b <= a:
                continue
            rhs, p2_of = reference.piece(period, t0, a, b)

            def f(t: float, z: np.ndarray, rhs: object = rhs, p2_of: object = p2_of
                  ) -> list[float]:
                pneumatic = rhs(t, z[:npam])  # type: ignore[operator]
                p2 = p2_of(z[:npam])  # type: ignore[operator]
                return [*pneumatic, *muscle.load_rhs(m, p2, float(z[npam]),
                                                     float(z[npam + 1]))]

            # scipy's finite-difference Jacobian overflows on columns the rhs ignores
            # (a frozen p2): noise, as in pam.model.reference
            with np.errstate(over="ignore"):
                sol = integrate.solve_ivp(f, (a, b), y, method=method, rtol=rtol,
                                          atol=atol, dense_output=True)
            if sol.status != 0:
                raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
            # output times are right-continuous: one on a knot takes the piece it starts
            inside = (t_out >= a) & ((t_out < b) | ((b == t_end) & (t_out <= b)))
            if np.any(inside):
                record(inside, sol.sol(t_out[inside]).T, duty, p2_of)
            y = sol.y[:, -1].copy()
        k += 1
    return {"time": t_out.copy(), **out}
