"""Krylov tools on Jacobian-vector products: Arnoldi, the GMRES step of a Newton
iteration, and Ritz values with their error bounds, the dominant Floquet multipliers of
a large state."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def eigenvalues(m: np.ndarray) -> np.ndarray:
    """Eigenvalues of a square matrix, largest modulus first."""
    mu = np.linalg.eigvals(m) if m.size else np.empty(0, complex)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def arnoldi(jvp: Callable[[np.ndarray], np.ndarray], start: np.ndarray, steps: int,
            stop: Callable[[np.ndarray, int], bool] | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """V (n x k+1) and H ((k+1) x k) with M V[:, :k] = V H, from `start`; `stop(H, k)`
    may end it early. Gram-Schmidt twice, so that noisy products keep V orthonormal."""
    n = start.size
    steps = min(steps, n)
    v = np.zeros((n, steps + 1))
    h = np.zeros((steps + 1, steps))
    v[:, 0] = start / np.linalg.norm(start)
    k = 0
    for k in range(1, steps + 1):
        w = jvp(v[:, k - 1])
        for _ in range(2):
            c = v[:, :k].T @ w
            h[:k, k - 1] += c
            w = w - v[:, :k] @ c
        h[k, k - 1] = np.linalg.norm(w)
        if h[k, k - 1] <= 1e-12 * max(1.0, np.abs(h[:k, k - 1]).max()):
            break  # an invariant subspace: the Krylov space is exhausted
        v[:, k] = w / h[k, k - 1]
        if stop is not None and stop(h[:k + 1, :k], k):
            break
    return v[:, :k + 1], h[:k + 1, :k]


def gmres_step(h: np.ndarray, beta: float) -> np.ndarray:
    """y minimising ||beta e1 + (H - I) y||: the GMRES step for (M - I) du = -r."""
    rhs = np.zeros(h.shape[0])
    rhs[0] = -beta
    return np.linalg.lstsq(h - np.eye(*h.shape), rhs, rcond=None)[0]


def gmres_residual(h: np.ndarray, beta: float) -> float:
    """||beta e1 + (H - I) y|| at the GMRES step y: the linear residual it leaves."""
    rhs = np.zeros(h.shape[0])
    rhs[0] = -beta
    return float(np.linalg.norm(rhs - (h - np.eye(*h.shape)) @ gmres_step(h, beta)))


def ritz(jvp: Callable[[np.ndarray], np.ndarray], start: np.ndarray, keep: int,
         tol: float, steps: int) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """The `keep` largest eigenvalues of M (jvp(d) = M d) by Arnoldi from `start`,
    stopped once the error bound |h_k+1,k s_k| of the largest Ritz value is below `tol`
    (a few steps where the map contracts fast, more where multipliers crowd near the
    unit circle). Also returns the largest one's Ritz vector, to start a neighbour's
    Arnoldi from, and the products as secant pairs (V, M V - V): differences well above
    an integrator's noise, where those of converging iterates are not."""
    def bounds(h: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k = h.shape[1]
        theta, s = np.linalg.eig(h[:k, :k])
        order = np.argsort(-np.abs(theta), kind="stable")
        return theta[order], s[:, order], np.abs(h[k, k - 1] * s[k - 1, order])

    def enough(h: np.ndarray, k: int) -> bool:
        return k >= 3 and bool(bounds(h)[2][0] <= tol)

    v, h = arnoldi(jvp, start, steps, enough)
    k = h.shape[1]
    theta, s, _ = bounds(h)
    vector = np.real(v[:, :k] @ s[:, 0])
    return theta[:keep], vector, (v[:, :k], v @ h - v[:, :k])
