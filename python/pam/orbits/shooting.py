"""Periodic orbits of a period map: Newton shooting, Newton-Krylov, Anderson, Floquet
multipliers. Pure numerics on a callable z -> Phi_T(z); nothing here knows the model,
so a closed loop's period map (any object with `scale` and `__call__`) uses it as is.

Everything is done in scaled coordinates u = z/scale, with the max norm: a tolerance of
1e-4 with a scale of 1e5 Pa is 10 Pa. Jacobian-vector products of Phi are forward
differences of period integrations, so their accuracy is set by the integrator's
noise (its step sequence changes with the initial state): the step `fd_step` is chosen
well above that noise, and every tolerance here sits above it too.

Methods, by the size of the state (bench/periodic.py measures them):
- dense (dim <= dense_max, the one-cell models): Newton on the dense monodromy M (dim
  columns of forward differences, one period each) with a line search; along a
  continuation the neighbour's M is the first Jacobian (a chord), updated by Broyden's
  rank-one rule, and M is recomputed at the converged point, where its eigenvalues are
  the multipliers and it gives a last correction;
- anderson (beyond, the segmented lines): an Arnoldi process of Jacobian-vector
  products at the start point gives the dominant multipliers (pam.orbits.krylov), and
  its products, as secant pairs, seed an Anderson-accelerated fixed-point iteration
  (one period per iteration), whose first step is then a Newton step on their span;
- krylov: Newton-Krylov, GMRES on (M - I) du = -r from an Arnoldi process of
  Jacobian-vector products at every Newton step; measured, two to three times Anderson's
  period integrations on the segmented lines.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from pam.orbits import krylov

METHODS = ("auto", "dense", "krylov", "anderson")
SUBHARMONIC_WARM = 8  # periods of k simulated before a Phi_kT orbit is solved for


RESTART = 10.0  # Anderson's safeguard: a residual this many times the best one restarts it
NEAR_DOUBLING = 0.05  # a multiplier within this of -1 is flagged (note_of)


class PeriodMap(Protocol):
    """The state after `periods` forcing periods, from the state z at a period start."""

    scale: np.ndarray  # each coordinate's nominal magnitude

    def __call__(self, z: np.ndarray, periods: int = 1) -> np.ndarray: ...


@dataclass(frozen=True)
class Options:
    tol: float = 1e-4  # estimated distance to the orbit, scaled, max norm
    fd_step: float = 3e-3  # forward-difference step, scaled
    max_iterations: int = 15
    max_step: float = 0.5  # a step longer than this times max(1, |u|) is shortened
    method: str = "auto"
    dense_max: int = 24  # dims above this use `anderson` under "auto"
    krylov_max: int = 80  # Arnoldi vectors per Newton step
    krylov_eta: float = 1e-2  # GMRES's relative residual: an inexact Newton step
    anderson_depth: int = 64
    ritz: int = 6  # multipliers kept when M is not dense
    ritz_tol: float = 0.01  # Arnoldi stops when the largest Ritz values are this sure
    ritz_max: int = 30
    subharmonics: int = 3  # Phi_{kT} tried up to this k when the T-orbit is not stable
    # Anderson stops when its step is below tol and, if this is set, ||Phi(u) - u|| is
    # below it too: an accelerated step can be small far from the orbit when the map's
    # slowest multiplier is near 1 (the closed loop's, 0.97 to 0.99)
    residual_tol: float | None = None


@dataclass(frozen=True)
class Memory:
    """What a point of a continuation hands its neighbour, in scaled coordinates."""

    monodromy: np.ndarray | None = None  # dense M
    direction: np.ndarray | None = None  # the dominant Ritz vector

    def fits(self, size: int) -> bool:
        return all(a is None or a.shape[0] == size for a in (self.monodromy, self.direction))


@dataclass
class Orbit:
    """A fixed point of Phi_{kT} (k = `periods`), with what it cost and its stability."""

    z: np.ndarray
    residual: float  # ||Phi(z) - z||, scaled, max norm, at the last evaluated point
    converged: bool
    evaluations: int  # period integrations spent (k per evaluation of Phi_{kT})
    method: str
    multipliers: np.ndarray  # eigenvalues of M (or its dominant ones), by modulus
    periods: int = 1
    memory: Memory | None = field(default=None, repr=False)

    @property
    def largest(self) -> float:
        return float(np.abs(self.multipliers).max()) if self.multipliers.size else np.nan

    @property
    def stable(self) -> bool:
        return self.largest < 1.0


class _Scaled:
    """Phi in scaled coordinates, counting period integrations."""

    def __init__(self, phi: PeriodMap, periods: int) -> None:
        self.phi, self.periods, self.scale = phi, periods, np.asarray(phi.scale, float)
        self.calls = 0

    def __call__(self, u: np.ndarray) -> np.ndarray:
        self.calls += self.periods
        return self.phi(u * self.scale, self.periods) / self.scale


def _norm(v: np.ndarray) -> float:
    return float(np.abs(v).max()) if v.size else 0.0


def dense_monodromy(g: Callable[[np.ndarray], np.ndarray], u: np.ndarray, f: np.ndarray,
                    step: float) -> np.ndarray:
    """M = dPhi/du by forward differences, one period integration per column."""
    m = np.empty((u.size, u.size))
    for j in range(u.size):
        e = u.copy()
        e[j] += step
        m[:, j] = (g(e) - f) / step
    return m


def _solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.solve(a, b)
    except np.linalg.LinAlgError:  # a multiplier at 1: the least-squares step
        return np.linalg.lstsq(a, b, rcond=1e-12)[0]


def _try(g: _Scaled, u: np.ndarray) -> np.ndarray | None:
    """Phi(u), or None where the integration fails (a trial step far off the orbit can
    leave the physical states, e.g. a negative pressure)."""
    try:
        return g(u)
    except (RuntimeError, ValueError, ArithmeticError):
        return None


def _step(g: _Scaled, u: np.ndarray, r: np.ndarray, du: np.ndarray, opts: Options
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(du, u + du, Phi(u + du)) for the first of du, du/2, du/4 that lowers the
    residual; a step at the integrator's noise (10 tol) is taken as it is. None if
    none does."""
    cap = opts.max_step * max(1.0, _norm(u))
    if _norm(du) > cap:
        du = du * (cap / _norm(du))
    small = _norm(du) <= 10 * opts.tol
    for _ in range(3):
        f_new = _try(g, u + du)
        if f_new is not None and (small or _norm(f_new - u - du) < _norm(r)):
            return du, u + du, f_new
        du = du / 2
    return None


def _newton_dense(g: _Scaled, u: np.ndarray, f: np.ndarray, opts: Options,
                  m: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray]:
    """Chord-Broyden Newton with a line search; M recomputed at the end (and whenever
    the chord fails)."""
    eye = np.eye(u.size)
    b = None if m is None else m - eye
    fresh = False  # is b a difference Jacobian taken at the current point?
    converged, last = False, np.inf
    for _ in range(opts.max_iterations):
        r = f - u
        if b is None:
            b, fresh = dense_monodromy(g, u, f, opts.fd_step) - eye, True
        du = _solve(b, -r)
        size = _norm(du)
        if size <= opts.tol:
            # already there (a good continuation predictor): the fresh M at this point
            # gives the last correction below, without a period spent on this step
            converged = True
            break
        taken = _step(g, u, r, du, opts)
        if taken is None:
            if fresh:
                break  # not even a fresh Jacobian's step helps: give up here
            b = None  # the chord has gone stale: differences at this point, then again
            continue
        du, u_new, f_new = taken
        # Broyden's rank-one update keeps b consistent with the step just taken
        b = b + np.outer((f_new - u_new - r) - b @ du, du) / float(du @ du)
        fresh = False
        u, f = u_new, f_new
        if size <= opts.tol or (size <= 10 * opts.tol and size > 0.5 * last):
            # small, or no longer shrinking: the integrator's noise is reached
            converged = True
            break
        last = size
    m_end = dense_monodromy(g, u, f, opts.fd_step)
    du = _solve(m_end - eye, u - f)
    if _norm(du) <= 10 * opts.tol:  # the fresh M's last correction, not evaluated again
        u = u + du
    return u, f, converged, m_end


def _newton_krylov(g: _Scaled, u: np.ndarray, f: np.ndarray, opts: Options
                   ) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray]:
    ritz = np.empty(0, complex)
    converged = False
    for _ in range(opts.max_iterations):
        r = f - u
        beta = float(np.linalg.norm(r))
        if beta == 0.0:
            converged = True
            break

        def jvp(d: np.ndarray, u: np.ndarray = u, f: np.ndarray = f) -> np.ndarray:
            return (g(u + opts.fd_step * d) - f) / opts.fd_step

        def enough(h: np.ndarray, k: int, beta: float = beta) -> bool:
            return krylov.gmres_residual(h, beta) <= opts.krylov_eta * beta

        v, h = krylov.arnoldi(jvp, r, opts.krylov_max, enough)
        ritz = krylov.eigenvalues(h[:-1])[:opts.ritz]
        du = v[:, :h.shape[1]] @ krylov.gmres_step(h, beta)
        size = _norm(du)
        taken = _step(g, u, r, du, opts)
        if taken is None:
            break
        _, u, f = taken
        if size <= opts.tol:
            converged = True
            break
    return u, f, converged, ritz


def _anderson(g: _Scaled, u: np.ndarray, f: np.ndarray, opts: Options,
              seeds: tuple[np.ndarray, np.ndarray] | None
              ) -> tuple[np.ndarray, np.ndarray, bool]:
    """Anderson acceleration (type II, no damping) of u -> Phi(u). `seeds`, secant pairs
    (du, dr = (M - I) du), start the least-squares history, so that the slow
    directions they span are known from the first step on. Safeguarded: an
    extrapolated iterate at which the period integration fails (one off the physical
    states: a negative pressure on a line with wall memory), or whose residual is more
    than RESTART times the best one's, is replaced by a Picard step from the best
    iterate, Phi of a physical state, and the history restarts there."""
    depth = opts.anderson_depth
    d_u = [] if seeds is None else list(seeds[0].T)
    d_r = [] if seeds is None else list(seeds[1].T)
    r = f - u
    best = (_norm(r), u, f)
    converged = False
    for _ in range(opts.max_iterations * 4):
        if d_u:
            du, dr = np.array(d_u[-depth:]).T, np.array(d_r[-depth:]).T
            gamma = np.linalg.lstsq(dr, r, rcond=1e-10)[0]
            u_new = u + r - (du + dr) @ gamma
        else:
            u_new = u + r
        f_new = _try(g, u_new)
        if d_u and (f_new is None or _norm(f_new - u_new) > RESTART * best[0]):
            d_u, d_r = [], []
            u, f = best[1], best[2]
            r = f - u
            u_new = f
            f_new = _try(g, u_new)
        if f_new is None:
            break
        step = _norm(u_new - u)
        r_new = f_new - u_new
        d_u.append(u_new - u)
        d_r.append(r_new - r)
        u, f, r = u_new, f_new, r_new
        if _norm(r) < best[0]:
            best = (_norm(r), u, f)
        if step <= opts.tol and (opts.residual_tol is None or _norm(r) <= opts.residual_tol):
            converged = True
            break
    return u, f, converged


def _ritz_at(g: _Scaled, u: np.ndarray, f: np.ndarray, opts: Options, start: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    def jvp(d: np.ndarray) -> np.ndarray:
        return (g(u + opts.fd_step * d) - f) / opts.fd_step

    return krylov.ritz(jvp, start, opts.ritz, opts.ritz_tol, opts.ritz_max)


def choose(dim: int, opts: Options) -> str:
    if opts.method not in METHODS:
        raise ValueError(f"unknown method {opts.method!r} (one of {', '.join(METHODS)})")
    if opts.method != "auto":
        return opts.method
    return "dense" if dim <= opts.dense_max else "anderson"


def solve(phi: PeriodMap, z0: np.ndarray, opts: Options | None = None, *,
          memory: Memory | None = None, periods: int = 1) -> Orbit:
    """A fixed point of Phi_{kT}, k = `periods`, from z0. `memory` is a neighbouring
    point's (a continuation): its monodromy is the first Jacobian of the dense method,
    its dominant Ritz vector starts the Arnoldi of the others."""
    opts = opts or Options()
    g = _Scaled(phi, periods)
    u = np.asarray(z0, float) / g.scale
    if memory is not None and not memory.fits(u.size):
        memory = None
    f = g(u)
    method = choose(u.size, opts)
    if method == "dense":
        u, f, ok, m = _newton_dense(g, u, f, opts, memory and memory.monodromy)
        return Orbit(u * g.scale, _norm(f - u), ok, g.calls, method, krylov.eigenvalues(m),
                     periods, Memory(monodromy=m))
    # the Arnoldi start: the neighbour's dominant direction if there is one, and a fixed
    # random vector, so that no eigenvector is missing from the Krylov space; weighted
    # 1 to 0.2, the largest Ritz value settles in about 10 products instead of 15 on the
    # converged lines at 150 Hz (measured)
    start = np.random.default_rng(0).standard_normal(u.size)
    start /= np.linalg.norm(start)
    if memory is not None and memory.direction is not None:
        start = 0.2 * start + memory.direction / np.linalg.norm(memory.direction)
    if method == "krylov":
        u, f, ok, _ = _newton_krylov(g, u, f, opts)
        mu, direction, _ = _ritz_at(g, u, f, opts, start)
    else:
        # Arnoldi first, at the start point: its Ritz values are the multipliers (the
        # start is near the orbit, the neighbour's or a transient's end), and its
        # products, fresh secants along the slow directions, seed Anderson, whose first
        # step is then a Newton step on their span and a Picard step on the rest
        mu, direction, seeds = _ritz_at(g, u, f, opts, start)
        u, f, ok = _anderson(g, u, f, opts, seeds)
    return Orbit(u * g.scale, _norm(f - u), ok, g.calls, method, mu, periods,
                 Memory(direction=direction))


def response(phi: PeriodMap, z0: np.ndarray, opts: Options | None = None, *,
             memory: Memory | None = None) -> Orbit:
    """The orbit the forced system settles on: the T-periodic one if it is stable, else
    the first stable fixed point of Phi_{kT}, k = 2.., that is not T-periodic (a
    subharmonic), else the T-orbit as found (then not stable, or not converged)."""
    opts = opts or Options()
    orbit = solve(phi, z0, opts, memory=memory)
    if orbit.converged and orbit.stable:
        return orbit
    spent = orbit.evaluations
    for k in range(2, opts.subharmonics + 1):
        # Newton does not mind stability: start from a stretch of transient, which heads
        # for the attracting orbit, not from z0, from which it may find the T-orbit
        # again (a fixed point of Phi_kT too)
        try:
            start = phi(z0, SUBHARMONIC_WARM * k)
        except (RuntimeError, ValueError, ArithmeticError):
            continue
        sub = solve(phi, start, opts, periods=k)
        spent += sub.evaluations + SUBHARMONIC_WARM * k
        if sub.converged and sub.stable:
            once = phi(sub.z) / phi.scale - sub.z / phi.scale
            spent += 1
            if _norm(once) > 10 * opts.tol:
                sub.evaluations = spent
                return sub
    orbit.evaluations = spent
    return orbit


def note_of(orbit: Orbit) -> str:
    """Why an orbit is flagged ("" if it is not)."""
    if not orbit.converged:
        return f"no orbit found, residual {orbit.residual:.1e}"
    if orbit.periods > 1:
        return f"repeats every {orbit.periods} periods"
    if not orbit.stable:
        return f"unstable orbit, |multiplier| {orbit.largest:.3f}"
    doubling = orbit.multipliers[np.abs(orbit.multipliers + 1.0) < NEAR_DOUBLING]
    if doubling.size:
        return f"near period doubling, multiplier {doubling[0].real:.3f}"
    return ""
