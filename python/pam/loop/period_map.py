"""The closed loop's period map (pam.loop.in_process): the state of the loop at a PWM
period start, i.e. the three units' states and the values passed between them, -> the
same one or more periods later, in the coordinates shooting (pam.orbits.shooting) solves
for.

The section is the communication point t_K = K m h (m steps of h to a period) after a
transient of K periods from rest. Of the loop's state vector (pam_api.h), the entries
that say where in time the loop is (the step index, each unit's time, pam's period
counter, the controller's sample index) are the section's and are not solved for;
pam's state vector is reduced by its mass invariants as pam's own map reduces it
(pam.regime.reduction); everything else is a coordinate on its own scale. Every period
integration restores the loop at the section, so the map is T-periodic by construction.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from pam.engine import params
from pam.loop.in_process import LoopCore
from pam.regime import Reduction, reduction, start_time

# Scales of the loop's own coordinates: a duty is 0..1; 1e5 Pa for the pressure passed
# to the muscle; the lift and the controller's error to 0.1 mm and the velocity to
# 1 mm/s, so that the shooting tolerance (1e-4 scaled) is 10 nm of position, 1e-2 of the
# 1 um below which pam.loop.metrics calls a vibration flat (with 1 mm and 1 cm/s, a
# tolerance of 0.1 um, a lumped bladder's 81 um vibration at 40 Hz was 0.6 % off)
_PASSED = (1.0, 1e5, 1e-4)  # into pam.duty, muscle.p, controller.x
_PAM = {0: None, 1: None, 2: 1.0, 3: 1.0}  # t, period: the section's; latched duty, opening
_UNIT = (0.0, 1.0)  # the range of the duties and the opening
_MUSCLE = {0: None, 1: 1e-4, 2: 1e-3}  # t; x, v
_CONTROLLER = {0: None, 1: None, 2: 1.0, 3: 1e-4, 4: 1e-4}  # t, last; duty, error, integral


def steps_per_period(n: float, step: float) -> int:
    m = 1.0 / (n * step)
    if abs(m - round(m)) > 1e-6 * m or round(m) < 1:
        raise ValueError(f"n = {n:g} Hz with a step of {step:g} s: a PWM period is {m:.6g} "
                         "steps; it must be a whole number of them")
    return round(m)


def section_periods(pam_values: Mapping[str, float], transient: float) -> int:
    """Periods from rest to the section: at least `transient` seconds and past pam's
    start-up fronts (its map starts there too)."""
    n = pam_values["n"]
    return max(1, math.ceil(max(transient, start_time(pam_values)) * n - 1e-9))


class LoopMap:
    """Phi_T of one closed loop (unit_values as pam.loop.system.Loop gives them) at the
    section after `periods` periods from rest; `transient` is that stretch's trace."""

    def __init__(self, unit_values: Mapping[str, Mapping[str, float]], step: float,
                 rtol: float, periods: int, red: Reduction | None = None) -> None:
        pam = params.full(unit_values["pam"])
        self.n = pam["n"]
        self.m = steps_per_period(self.n, step)
        self.loop = LoopCore(unit_values, step, rtol)
        try:
            self.transient = self.loop.trajectory(periods * self.m)
            self.t = float(self.transient["time"][-1])
            self.template = self.loop.save()
            self.red = red or reduction(pam, self.t)
        except Exception:
            self.loop.close()
            raise
        at_pam, at_muscle, at_controller = self.loop.offsets
        y = slice(at_pam + 4, at_muscle)
        if y.stop - y.start != self.red.y0.size:
            self.loop.close()
            raise ValueError(f"pam's state has {y.stop - y.start} values in the loop and "
                             f"{self.red.y0.size} in its own map")
        self._y = y
        # the valve's opening is a coordinate only with a switching time (without one
        # pam refuses a partial opening), as in pam's own map
        switching = pam.get("t_open", 0.0) > 0 or pam.get("t_close", 0.0) > 0
        pam_own = {i: s for i, s in _PAM.items() if i != 3 or switching}
        # without integral action the controller's integral stays 0 and acts on nothing:
        # as a coordinate it would be a multiplier of exactly 1
        integral = float(unit_values["controller"].get("K_i", 0.0)) != 0.0
        controller_own = {i: s for i, s in _CONTROLLER.items() if i != 4 or integral}
        own = [(1 + i, s) for i, s in enumerate(_PASSED)]
        for at, scales in ((at_pam, pam_own), (at_muscle, _MUSCLE),
                           (at_controller, controller_own)):
            own += [(at + i, s) for i, s in scales.items() if s is not None]
        self._own = np.array([i for i, _ in own], int)
        # duties and the opening stay in 0..1: a difference step must not leave it
        bounded = {1, at_pam + 2, at_pam + 3, at_controller + 2}
        self._bounded = np.array([k for k, (i, _) in enumerate(own) if i in bounded], int)
        own_scale = np.array([s for _, s in own])
        self.scale = np.concatenate([self.red.solver_scale(), own_scale])
        self.nominal = np.concatenate([self.red.nominal(), own_scale])

    def close(self) -> None:
        self.loop.close()

    def __enter__(self) -> LoopMap:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def reduce(self, state: np.ndarray) -> np.ndarray:
        return np.concatenate([self.red.reduce(state[self._y]), state[self._own]])

    def restore(self, z: np.ndarray) -> np.ndarray:
        state = self.template.copy()
        kept = self.red.keep.size
        state[self._y] = self.red.restore(z[:kept])
        own = z[kept:].copy()
        own[self._bounded] = np.clip(own[self._bounded], *_UNIT)
        state[self._own] = own
        return state

    def start(self) -> np.ndarray:
        """The section's state of the transient."""
        return self.reduce(self.template)

    def __call__(self, z: np.ndarray, periods: int = 1) -> np.ndarray:
        self.loop.restore(self.restore(z))
        self.loop.advance(periods * self.m, keep=False)
        return self.reduce(self.loop.save())

    def sample(self, z: np.ndarray, periods: int) -> np.ndarray:
        """The trace over `periods` periods from the orbit point z: every step, and the
        section first. Its row is the last one's (on an orbit they are the same
        point): the outputs a restored unit shows before its next step are those of
        its current inputs, not those it had when the state was saved."""
        self.loop.restore(self.restore(z))
        rows = self.loop.advance(periods * self.m)
        first = rows[-1:].copy()
        first["time"] = self.t
        return np.concatenate([first, rows])
