"""pam.orbits.shooting on period maps whose orbits are known: the numerics alone, as a
closed loop's period map would use them."""

import numpy as np
import pytest

from pam.orbits import krylov, shooting


class Affine:
    """z -> A z + b: the fixed point solves (I - A) z = b, the multipliers are eig(A)."""

    def __init__(self, a: np.ndarray, b: np.ndarray, scale: np.ndarray) -> None:
        self.a, self.b, self.scale, self.calls = a, b, scale, 0

    def __call__(self, z: np.ndarray, periods: int = 1) -> np.ndarray:
        self.calls += periods
        for _ in range(periods):
            z = self.a @ z + self.b
        return z


def affine(dim: int, radius: float, seed: int = 0) -> Affine:
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((dim, dim)))
    mu = radius * np.linspace(1.0, 0.05, dim) * np.where(np.arange(dim) % 3 == 1, -1, 1)
    scale = np.where(np.arange(dim) % 2 == 0, 1e5, 100.0)  # pressures and velocities
    a = np.diag(scale) @ q @ np.diag(mu) @ q.T @ np.diag(1 / scale)
    return Affine(a, scale * rng.standard_normal(dim), scale)


@pytest.mark.parametrize("method", ["dense", "krylov", "anderson"])
@pytest.mark.parametrize("dim", [6, 40])
def test_fixed_point_and_multipliers_of_an_affine_map(method, dim):
    phi = affine(dim, 0.95)
    exact = np.linalg.solve(np.eye(dim) - phi.a, phi.b)
    orbit = shooting.solve(phi, np.zeros(dim), shooting.Options(method=method, tol=1e-8))
    assert orbit.converged and orbit.method == method
    assert np.abs((orbit.z - exact) / phi.scale).max() < 1e-6
    mu = np.sort(np.abs(np.linalg.eigvals(phi.a)))[::-1]
    assert orbit.largest == pytest.approx(mu[0], abs=1e-3)
    assert orbit.stable and orbit.periods == 1
    if method == "dense":  # every multiplier, from dim difference columns
        np.testing.assert_allclose(np.abs(orbit.multipliers), mu, atol=1e-6)


def test_a_continuation_reuses_the_neighbours_monodromy():
    phi = affine(6, 0.9)
    first = shooting.solve(phi, np.zeros(6))
    phi.b = phi.b * 1.01  # the neighbouring configuration
    cold = shooting.solve(phi, first.z)
    warm = shooting.solve(phi, first.z, memory=first.memory)
    exact = np.linalg.solve(np.eye(6) - phi.a, phi.b)
    assert np.abs((warm.z - exact) / phi.scale).max() < 1e-6
    assert warm.evaluations < cold.evaluations


def test_auto_chooses_dense_for_small_states_and_anderson_beyond():
    opts = shooting.Options()
    assert shooting.choose(8, opts) == "dense"
    assert shooting.choose(opts.dense_max + 1, opts) == "anderson"
    with pytest.raises(ValueError, match="unknown method"):
        shooting.choose(8, shooting.Options(method="bisection"))


class Logistic:
    """x -> r x (1 - x), r = 3.2: the fixed point 1 - 1/r has the multiplier 2 - r =
    -1.2 (unstable), and a stable 2-cycle attracts every start in (0, 1)."""

    scale = np.ones(1)
    r = 3.2

    def __call__(self, z: np.ndarray, periods: int = 1) -> np.ndarray:
        for _ in range(periods):
            z = self.r * z * (1.0 - z)
        return z


def test_an_unstable_orbit_gives_way_to_the_subharmonic():
    phi = Logistic()
    once = shooting.solve(phi, np.array([0.6]))
    assert once.converged and not once.stable
    # forward differences of step 3e-3 on the curvature 2r: 1 % off
    assert once.multipliers[0].real == pytest.approx(2.0 - phi.r, abs=0.02)
    found = shooting.response(phi, np.array([0.6]))
    assert found.periods == 2 and found.stable
    two = phi(found.z, 2)
    assert two[0] == pytest.approx(found.z[0], abs=shooting.Options().tol)
    assert abs(phi(found.z)[0] - found.z[0]) > 0.1  # it does not repeat every period
    assert found.evaluations > once.evaluations


def test_arnoldi_spans_the_krylov_space():
    rng = np.random.default_rng(3)
    m = rng.standard_normal((12, 12))
    v, h = krylov.arnoldi(lambda x: m @ x, rng.standard_normal(12), 8)
    np.testing.assert_allclose(m @ v[:, :-1], v @ h, atol=1e-10)
    np.testing.assert_allclose(v.T @ v, np.eye(v.shape[1]), atol=1e-12)
