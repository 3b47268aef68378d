"""Nonlinear least squares with bounds (scipy.optimize.least_squares) and what its
Jacobian says about the estimates: standard errors, correlations, and which parameters
the data cannot determine.

The linearised covariance s^2 (J^T J)^-1 at the solution is an honest error bar only
where J has full rank and is well conditioned. A parameter whose column of J is
(numerically) a combination of the others has no meaningful error bar: it is named not
identifiable, gets none, and the others' errors are those with it held at its estimate.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

# A column whose part not explained by the other columns is below this fraction of its
# length is treated as a combination of them: sqrt(variance inflation) above 1/this. The
# Jacobian's columns come from central differences with a relative error near 1e-6;
# an exact confounding (an orifice's d and zeta, which enter only as d^2/sqrt(zeta))
# measures 1e-7 to 1e-9 here, the identifiable sets of the tests 3e-2 or more.
COLLINEAR = 1e-3
# restarts of the solver from its own result: least_squares' step criterion can stop in
# a curved valley (ISO 6358's C and b) before the cost stops falling
RESTARTS = 3
RESTART_GAIN = 1e-9  # relative fall of the cost that makes another restart worth it


@dataclass(frozen=True)
class Solution:
    names: tuple[str, ...]
    x: np.ndarray
    cost: float  # 0.5 * sum of squared weighted residuals
    residuals: np.ndarray
    jacobian: np.ndarray
    nfev: int
    converged: bool
    message: str
    at_bound: tuple[bool, ...]


@dataclass(frozen=True)
class Uncertainty:
    """stderr and correlation as NaN where a parameter is not identifiable."""

    identifiable: tuple[bool, ...]
    stderr: np.ndarray
    correlation: np.ndarray
    covariance: np.ndarray
    sigma: float  # the residuals' scale, sqrt(sum r^2 / (m - p))
    independence: np.ndarray  # each column's part not explained by the others, 0..1


def solve(residual: Callable[[np.ndarray], np.ndarray],
          jacobian: Callable[[np.ndarray], np.ndarray],
          names: Sequence[str], x0: np.ndarray, lo: np.ndarray, hi: np.ndarray,
          max_nfev: int | None = None) -> Solution:
    """The bounded least-squares estimate from x0; residual(x) -> r, jacobian(x) ->
    dr/dx (least_squares evaluates r at x first). The variables are scaled by the
    Jacobian's columns (x_scale='jac'): measured on the synthetic rigs, it needs 4 to 13
    Jacobians where the parameters' typical sizes as scales needed 13 to 19."""
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    nfev, result = 0, None
    for _ in range(1 + RESTARTS):
        found = least_squares(residual, x, jac=jacobian,
                              bounds=(lo, hi), x_scale="jac", method="trf",
                              max_nfev=max_nfev)
        nfev += found.nfev
        better = result is None or found.cost < result.cost * (1.0 - RESTART_GAIN)
        if result is None or found.cost <= result.cost:
            result = found
        if not better or found.status <= 0:
            break
        x = found.x
    assert result is not None
    tiny = 1e-12 * np.maximum(np.abs(hi - lo), 1.0)
    at_bound = tuple(bool(a) for a in (result.x - lo < tiny) | (hi - result.x < tiny))
    return Solution(tuple(names), result.x, float(result.cost), result.fun, result.jac,
                    nfev, result.status > 0, result.message, at_bound)



def uncertainty(solution: Solution) -> Uncertainty:
    """Standard errors and correlations from the Jacobian at the solution."""
    jac = np.asarray(solution.jacobian, dtype=float)
    m, p = jac.shape
    sigma = float(np.sqrt(2.0 * solution.cost / max(m - p, 1)))
    norms = np.linalg.norm(jac, axis=0)
    independence = np.zeros(p)
    for j in range(p):
        if norms[j] == 0.0:
            continue
        others = np.delete(jac, j, axis=1)
        column = jac[:, j] / norms[j]
        if others.shape[1]:
            fitted, *_ = np.linalg.lstsq(others, column, rcond=None)
            column = column - others @ fitted
        independence[j] = float(np.linalg.norm(column))
    keep = independence > COLLINEAR
    cov = np.full((p, p), np.nan)
    if keep.any():
        # inverted with unit columns: a gain's column is 1e5 times an offset's in Pa
        sub = jac[:, keep] / norms[keep]
        inv = np.linalg.inv(sub.T @ sub) / np.outer(norms[keep], norms[keep])
        cov[np.ix_(keep, keep)] = sigma ** 2 * inv
    stderr = np.sqrt(np.where(np.diag(cov) >= 0, np.diag(cov), np.nan))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(stderr, stderr)
    return Uncertainty(tuple(bool(k) for k in keep), stderr, corr, cov, sigma, independence)
