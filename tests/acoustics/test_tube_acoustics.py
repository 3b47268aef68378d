"""The exact laminar tube functions of pam.acoustics.laminar_tube: against the Bessel
functions of the textbook form (J of beta = i^(3/2) Wo), their low- and high-frequency
limits, Zielke's (1968) tabulated W(tau) through a numerical inverse Laplace transform
of W~, and the expansion of H over the zeros of J0 against its Bessel form."""

import numpy as np
import pytest
from scipy import integrate, special

from pam.acoustics import laminar_tube as ta

# J0 of i^(3/2) Wo grows like exp(Wo/sqrt(2)): the unscaled textbook form is fine here
WO = np.geomspace(0.05, 30.0, 60)
K, PR = 1.4, 0.71


def textbook_f(wo):
    beta = np.exp(0.75j * np.pi) * wo  # i^(3/2) Wo
    return 2.0 * special.jv(1, beta) / (beta * special.jv(0, beta))


def test_f_and_impedance_match_the_j_bessel_form():
    s = ta.frequency_variable(WO)
    f = textbook_f(WO)
    np.testing.assert_allclose(ta.f_function(s), f, rtol=1e-10)
    np.testing.assert_allclose(ta.impedance(s), 1.0 / (1.0 - f), rtol=1e-8)


def test_impedance_low_frequency_is_poiseuille_plus_four_thirds_inertia():
    s = ta.frequency_variable(1e-3)
    z = ta.impedance(s)
    # -dp/dx = 8 mu U/R^2 (32 mu U/D^2) + (4/3) rho dU/dt
    assert abs(z - 8.0 / s - 4.0 / 3.0) < 1e-5
    assert abs(z - 8.0 / s - 1.0) > 0.3  # plain inertia would be wrong


def test_impedance_high_frequency_is_the_stokes_layer():
    s = ta.frequency_variable(1e3)
    x = np.sqrt(s)
    z = ta.impedance(s)
    assert abs(z - (1.0 + 2.0 / x)) < 5.0 / abs(x) ** 2
    assert abs(z - (1.0 + 1.0 / x)) > 0.5 / abs(x)


@pytest.mark.parametrize("s", [0.01j, 0.3 + 0.2j, 0.999j, 1.001j, 4j, 50.0 + 10j, 1e4j])
def test_weighting_laplace_is_defined_by_f(s):
    """s~ F/(1 - F) = 8 + 4 s~ W~, on both sides of the switch to the power series."""
    f = ta.f_function(s)
    assert s * f / (1.0 - f) == pytest.approx(8.0 + 4.0 * s * ta.weighting_laplace(s),
                                              rel=1e-12)


def test_weighting_laplace_limits():
    # W~(0) = sum 1/j_{2,n}^2 = 1/12 (Rayleigh's sum), hence the 4/3 above
    assert ta.weighting_laplace(1e-12) == pytest.approx(1.0 / 12.0, rel=1e-10)
    # the short-time 1/(2 sqrt(pi tau)) dominates at high frequency
    s = 1e8j
    assert ta.weighting_laplace(s) == pytest.approx(ta.stokes_laplace(s), rel=1e-3)


def talbot(transform, t, m=32):
    """Fixed-Talbot inverse Laplace transform (Abate and Valko, 2004)."""
    r = 2.0 * m / (5.0 * t)
    theta = np.arange(1, m) * np.pi / m
    cot = 1.0 / np.tan(theta)
    s = r * theta * (cot + 1j)
    sigma = theta + (theta * cot - 1.0) * cot
    terms = np.exp(t * s) * transform(s) * (1.0 + 1j * sigma)
    return r / m * (0.5 * np.exp(r * t) * transform(np.array([r + 0j]))[0].real
                    + np.sum(terms.real))


TAU = [1e-4, 1e-3, 5e-3, 0.015, 0.0199, 0.0201, 0.025, 0.05, 0.1, 0.2]


@pytest.mark.parametrize("tau", TAU)
def test_zielke_tabulated_against_the_inverse_of_w(tau):
    w = talbot(ta.weighting_laplace, tau)
    # the residues of W~: all 1, at -j_{2,n}^2
    assert ta.weighting_exact(tau) == pytest.approx(w, rel=1e-7)
    # Zielke's closed forms: within 1.5e-4, the worst either side of the switch at 0.02
    assert ta.zielke_weighting(tau) == pytest.approx(w, rel=3e-4)


def test_inversion_tells_a_wrong_weighting_apart():
    """The inversion is sharp enough to fail a kernel from the wrong zeros (J1's)."""
    j1 = special.jn_zeros(1, 2000) ** 2
    wrong = float(np.sum(np.exp(-j1 * 0.05)))
    assert abs(wrong / talbot(ta.weighting_laplace, 0.05) - 1.0) > 0.1


def test_thermal_expansion_matches_the_bessel_form():
    s = PR * ta.frequency_variable(np.geomspace(0.1, 100.0, 40))
    np.testing.assert_allclose(ta.thermal_h_series(s, 3000), ta.thermal_h(s), atol=1e-6)
    # the weights 4/lambda_n^2 sum to 1: the partial sum lacks its tail, about
    # 4/(pi^2 (N + 1/4)) with lambda_n ~ (n - 1/4) pi
    n = 3000
    partial = np.sum(4.0 / special.jn_zeros(0, n) ** 2)
    assert 1.0 - partial == pytest.approx(4.0 / (np.pi**2 * (n + 0.25)), rel=1e-4)
    assert abs(ta.thermal_h_series(s, 3) - ta.thermal_h(s)).max() > 1e-3


def test_polytropic_exponent_limits():
    assert ta.polytropic_exponent(1e-3, K, PR) == pytest.approx(1.0, abs=1e-6)
    assert ta.polytropic_exponent(1e4, K, PR) == pytest.approx(K, rel=1e-3)
    # in between, heat flows: n is complex with the lag of a dissipating process
    mid = ta.polytropic_exponent(2.0, K, PR)
    assert 1.0 < mid.real < K and mid.imag > 0.0


def test_polytropic_from_h_definition():
    h = ta.thermal_h(PR * ta.frequency_variable(WO))
    n = ta.polytropic_from_h(h, K)
    np.testing.assert_allclose(1.0 / n, 1.0 - (K - 1.0) / K * h, rtol=1e-14)


def test_vardy_brown_laplace_transform():
    """The transform of exp(-tau/C*)/(2 sqrt(pi tau)), by quadrature (tau = u^2)."""
    re, s = 1e5, 300.0
    c = float(ta.vardy_brown_cstar(re))
    value, _ = integrate.quad(lambda u: np.exp(-(s + 1.0 / c) * u * u) / np.sqrt(np.pi),
                              0.0, np.inf)
    assert ta.vardy_brown_laplace(s, re).real == pytest.approx(value, rel=1e-9)
    # its short-time part is Zielke's first coefficient
    assert ta.ZIELKE_M[0] == pytest.approx(1.0 / (2.0 * np.sqrt(np.pi)), abs=1e-6)


def test_exp_sums_are_transforms_of_each_other():
    w, n = np.array([0.5, 2.0]), np.array([3.0, 40.0])
    s = 7.0
    value, _ = integrate.quad(lambda t: ta.exp_sum_time(w, n, t) * np.exp(-s * t), 0, np.inf)
    assert ta.exp_sum_laplace(w, n, s).real == pytest.approx(value, rel=1e-9)
    assert ta.relaxation_sum(w, n, s) == pytest.approx(s * ta.exp_sum_laplace(w, n, s))
