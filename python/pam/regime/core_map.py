"""The period map of one configuration through the C core, in coordinates where the
state's mass invariants hold.

The core's state has linear invariants c.y = const: Model 1's line masses are
(p12 + p22) VL/(2 R T_S) and (p1 + p2) V0/(2 R T_S), Model 2's bladder mass follows its
pressure, and the segmented layouts' m_in counts the delivered mass, which is the
lines' gas mass minus the initial one. They are not written down here: they are found
as the left null space of the core's own Jacobian (c.f(t, y) = 0 at every state, so
c.J = 0 at any few states), which also catches the options that change them (the
adiabatic capacitance, lumped_factor). The state a shooting method solves for keeps
the other components; the eliminated ones (masses, the counter) are restored from the
invariants at their initial values before every call of the core, so that each period
integration starts on the physical manifold and no orbit of another total mass is
found. The valve's opening at a period start is one more coordinate when the valve has
a switching time.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from pam.engine import core
from pam.model import reference

# Solver scales: 1e5 Pa for pressures, 100 for velocities (m/s) and the wall-memory
# states: a velocity error of 1 cm/s carries the acoustic pressure of about 10 Pa
# (rho*a is about 1e3 Pa s/m at a few bar), so both weigh alike in the max norm and the
# difference steps perturb both by the same acoustic amount. The residual is reported in
# the tolerances' units instead: 1e5 Pa, 1 m/s.
PRESSURE, VELOCITY = 1e5, 100.0
_PROBES = 3  # states at which the Jacobian is sampled for the invariants


def start_time(values: Mapping[str, float], min_time: float = 0.0) -> float:
    """The first PWM period start at which the one-cell start-up rule is over (both
    fronts, L/c and L0/c, have arrived) and not before `min_time`."""
    n = values["n"]
    late = max(max(reference.front_delays(values)), min_time)
    return math.ceil(late * n - 1e-9) / n


class Reduction:
    """Which components of the core's state are solved for (`keep`) and which the
    invariants c.y = c.y0 restore (`drop`): y[drop] = offset + gain @ y[keep]."""

    def __init__(self, y0: np.ndarray, c: np.ndarray, drop: Sequence[int]) -> None:
        self.y0, self.c = y0, c
        self.drop = np.array(sorted(drop), int)
        self.keep = np.setdiff1d(np.arange(y0.size), self.drop)
        if self.drop.size:
            pivot = c[:, self.drop]
            self.offset = np.linalg.solve(pivot, c @ y0)
            self.gain = -np.linalg.solve(pivot, c[:, self.keep])

    def reduce(self, y: np.ndarray) -> np.ndarray:
        return y[self.keep]

    def restore(self, z: np.ndarray) -> np.ndarray:
        y = np.empty(self.y0.size)
        y[self.keep] = z
        if self.drop.size:
            y[self.drop] = self.offset + self.gain @ z
        return y

    def nominal(self) -> np.ndarray:
        """The reporting scale of each kept component: 1e5 Pa for pressures, 1 for
        velocities and memories (m/s, K), a mass's initial value for a mass. The
        initial state tells them apart, as the core's own nominals do: pressures start
        at p_init (>= 1 Pa), masses at p_init V/(R T_S) (a fraction of a gram),
        velocities, memories and m_in at 0."""
        y0 = self.y0[self.keep]
        return np.where(y0 >= 1.0, PRESSURE, np.where(y0 > 0.0, y0, 1.0))

    def solver_scale(self) -> np.ndarray:
        y0 = self.y0[self.keep]
        return np.where(y0 >= 1.0, PRESSURE, np.where(y0 > 0.0, y0, VELOCITY))


def reduction(values: Mapping[str, float], t: float) -> Reduction:
    """The invariants of the configuration's state, from the core's Jacobian at a few
    states about the initial one (velocities and pressures spread, so that no partial
    derivative vanishes by accident), in the law of the interval starting at t."""
    y0 = core.linearise(values, t)[0]
    size = np.where(y0 >= 1.0, y0, np.where(y0 > 0.0, y0, 1.0))
    rng = np.random.default_rng(0)  # fixed probes: the same reduction every time
    blocks, rates, unused = [], [], np.ones(y0.size, bool)
    for k in range(_PROBES if y0.size <= 100 else 1):
        spread = rng.uniform(-0.2, 0.2, y0.size)
        y = np.where(y0 > 0.0, y0 * (1.0 + spread), 10.0 * spread)
        _, ydot, jac = core.linearise(values, t + k * 0.3 / values["n"], y)
        blocks.append(jac)
        rates.append(ydot)
        unused &= ~np.any(jac != 0.0, axis=0)  # a counter: nothing depends on it
    physical = np.hstack([part for jac, ydot in zip(blocks, rates, strict=True)
                          for part in (jac, ydot[:, None])])
    blocks = [jac * size[None, :] / size[:, None] for jac in blocks]
    rates = [ydot / size for ydot in rates]
    u, s, _ = np.linalg.svd(np.hstack(blocks))
    found = _invariant(u[:, s <= 1e-10 * s[0]], np.column_stack(rates))
    c = found.T / size[None, :]  # back to physical units
    # eliminate counters first, then masses (the smallest nonzero initial values), then
    # whatever carries the invariant: Gauss-Jordan on c with those preferences
    weight = np.where(unused, 1e6, np.where((y0 > 0.0) & (y0 < 1.0), 1e3, 1.0)) * size
    work = c * weight[None, :]
    drop: list[int] = []
    for row in range(c.shape[0]):
        scores = np.abs(work[row])
        scores[drop] = -1.0
        j = int(np.argmax(scores))
        drop.append(j)
        others = np.arange(c.shape[0]) != row
        work[others] -= np.outer(work[others, j] / work[row, j], work[row])
    return Reduction(y0, _polished(drop, physical), drop)


def _polished(drop: Sequence[int], m: np.ndarray) -> np.ndarray:
    """The invariants again, one per dropped component j: c[j] = 1, c = 0 at the other
    dropped ones, the rest solved from c.m = 0 (m: the probes' Jacobians and rates side
    by side), equilibrated, with one refinement whose residual is summed in extended
    precision. The SVD's null vectors carry its normwise error over a Jacobian whose
    entries span orders of magnitude: 4e-8 relative in the masses' coefficients at
    N = 4 (uniform segments, unequal coefficients), which moved a restored m_in by as
    much, differently on every BLAS. Solved so, they are uniform to 1e-12."""
    keep = np.setdiff1d(np.arange(m.shape[0]), drop)
    row = np.abs(m).max(axis=0)
    row[row == 0.0] = 1.0
    a = m[keep].T / row[:, None]
    col = np.abs(a).max(axis=0)
    col[col == 0.0] = 1.0
    a /= col[None, :]
    wide = m.astype(np.longdouble)
    c = np.zeros((len(drop), m.shape[0]))
    for r, j in enumerate(drop):
        c[r, j] = 1.0
        for _ in range(2):  # the solve, then its refinement
            residual = (c[r].astype(np.longdouble) @ wide).astype(float)
            c[r, keep] -= np.linalg.lstsq(a, residual / row, rcond=None)[0] / col
    return c


def _invariant(candidates: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """The part of span(candidates) (scaled left null vectors of the Jacobian, columns)
    along which the rates vanish too. c.J = 0 alone also holds for a component whose
    rate depends on no state, which is no invariant: m_in while the supply orifice
    chokes (its flow then depends on p_supply only). Unchanged where every candidate
    annihilates the rates already, as the true invariants do to round-off."""
    along = candidates.T @ rates
    if candidates.shape[1] == 0 or np.abs(along).max() <= 1e-9 * np.abs(rates).max():
        return candidates
    _, s, vt = np.linalg.svd(along.T)
    s = np.concatenate([s, np.zeros(vt.shape[0] - s.size)])
    return candidates @ vt[s <= 1e-9 * np.abs(rates).max()].T


class CoreMap:
    """Phi_T of one configuration at the period start `t`: reduced state (and, with a
    switching time, the valve's opening) -> the same one or more periods later."""

    def __init__(self, values: Mapping[str, float], rtol: float, t: float,
                 red: Reduction | None = None) -> None:
        self.values = dict(values)
        self.period = 1.0 / values["n"]
        self.t = t
        self.red = red or reduction(values, t)
        self.switching = values.get("t_open", 0.0) > 0 or values.get("t_close", 0.0) > 0
        self.rtol = rtol
        self.run = core.Run(values, rtol=rtol)
        extra = np.ones(1 if self.switching else 0)
        self.scale = np.concatenate([self.red.solver_scale(), extra])
        self.nominal = np.concatenate([self.red.nominal(), extra])

    def close(self) -> None:
        self.run.close()

    def split(self, z: np.ndarray) -> tuple[np.ndarray, float]:
        """The core's full state and the valve's opening for z."""
        kept = self.red.keep.size
        area = float(np.clip(z[kept], 0.0, 1.0)) if self.switching else 0.0
        return self.red.restore(z[:kept]), area

    def join(self, y: np.ndarray, area: float) -> np.ndarray:
        z = self.red.reduce(y)
        return np.concatenate([z, [area]]) if self.switching else z

    def __call__(self, z: np.ndarray, periods: int = 1) -> np.ndarray:
        y, area = self.split(z)
        y_end, area_end = self.run.flow(self.t, y, area, self.t + periods * self.period)
        return self.join(y_end, area_end)

    def transient(self, t_end: float) -> np.ndarray:
        """The state at t_end of a run from rest (a fresh run, so that this map's own
        run keeps its step history out of it)."""
        with core.Run(self.values, rtol=self.rtol) as run:
            run.advance_to(t_end)
            return self.join(*run.state())

    def sample(self, z: np.ndarray, periods: int, samples: int) -> dict[str, np.ndarray]:
        """Every output over `periods` periods from z, `samples` a period, every
        sample a solver stop; the first row is the period start."""
        y, area = self.split(z)
        self.run.set_state(self.t, y, area)
        grid = self.t + np.arange(periods * samples + 1) * (self.period / samples)
        grid[-1] = self.t + periods * self.period
        return self.run.advance(grid)

    def end_state(self) -> np.ndarray:
        return self.join(*self.run.state())
