"""Exact small-signal acoustics of laminar gas in a rigid circular tube, and the sums of
exponentials that approximate its memory in the time domain.

Everything is dimensionless, in the Laplace variable s~ = s R^2/nu of the shear layer
(nu the kinematic viscosity, R the radius) or s~ = s R^2/alpha of the thermal layer
(alpha = nu/Pr). On the frequency axis s~ = i Wo^2, Wo = R sqrt(omega/nu) the shear wave
(Womersley) number. The Bessel functions of beta = i^(3/2) Wo are written as modified
Bessel functions of x = sqrt(s~) (J_n(i x) = i^n I_n(x)), which are evaluated scaled
(scipy.special.ive) so that ratios stay finite at any frequency, and in forms with no
cancellation: 1 - F = I2/I0.

- F(s~) = 2 J1(beta)/(beta J0(beta)) = 2 I1(x)/(x I0(x)), beta^2 = -s~.
- Momentum (the exact Womersley profile): -dp/dx = rho s U Z, Z = 1/(1 - F) = I0/I2.
- Zielke, W. (1968), "Frequency-dependent friction in transient pipe flow": the wall
  shear is (4 mu/R) U + (2 mu/R) W * dU/dt, which in the Laplace domain reads
  Z = 1 + 8/s~ + 4 W~(s~); W~ has simple poles at s~ = -j_{2,n}^2 (zeros of J2), all of
  residue 1, so W(tau) = sum_n exp(-j_{2,n}^2 tau), tau = nu t/R^2.
- Heat conduction to an isothermal wall (the same diffusion problem with alpha): the
  mean temperature is ((k-1)/k)(T/p) H p', H = 1 - F(s~_t) = I2/I0, and the effective
  polytropic exponent is 1/n = 1 - ((k-1)/k) H. Mittag-Leffler's expansion over the
  zeros lambda_n of J0: H = sum_n (4/lambda_n^2) s~/(s~ + lambda_n^2), weights summing
  to 1.
- Vardy, A. E., Brown, J. M. B. (2003), "Transient turbulent friction in smooth pipe
  flows": W(tau) = exp(-tau/C*)/(2 sqrt(pi tau)), whose Laplace transform is
  1/(2 sqrt(s~ + 1/C*)).
"""

from __future__ import annotations

import numpy as np
from scipy import special

ArrayLike = np.ndarray | float | complex

# Zielke's closed forms of W(tau): a short-time series and five exponentials.
ZIELKE_SWITCH = 0.02
ZIELKE_M = (0.282095, -1.25, 1.057855, 0.9375, 0.396696, -0.351563)
ZIELKE_N = (26.3744, 70.8493, 135.0198, 218.9216, 322.5544)

# below this |s~| the Bessel form of W~ cancels (2 x I1/I2 -> 8): use the power series
_SERIES_BELOW = 1.0
_SERIES_TERMS = 30


def _complex(s: ArrayLike) -> np.ndarray:
    return np.asarray(s, dtype=complex)


def _ratio(order: int, x: np.ndarray) -> np.ndarray:
    """I_order(x)/I_0(x); the exponential scaling of ive cancels in the ratio."""
    return special.ive(order, x) / special.ive(0, x)


def frequency_variable(wo: ArrayLike) -> np.ndarray:
    """s~ = i Wo^2 on the frequency axis."""
    return 1j * np.asarray(wo, dtype=float) ** 2


def shear_wave_number(omega: ArrayLike, radius: float, nu: float) -> np.ndarray:
    """Wo = R sqrt(omega/nu)."""
    return radius * np.sqrt(np.asarray(omega, dtype=float) / nu)


def f_function(s: ArrayLike) -> np.ndarray:
    """F = 2 J1(beta)/(beta J0(beta)) with beta^2 = -s~."""
    return 1.0 - _ratio(2, np.sqrt(_complex(s)))


def impedance(s: ArrayLike) -> np.ndarray:
    """Z = -dp/dx/(rho s U) = 1/(1 - F) of fully developed laminar flow."""
    return 1.0 / _ratio(2, np.sqrt(_complex(s)))


def thermal_h(s: ArrayLike) -> np.ndarray:
    """H = 1 - F(s~_t), s~_t = s R^2/alpha: 0 isothermal (slow), 1 adiabatic (fast)."""
    return _ratio(2, np.sqrt(_complex(s)))


def thermal_h_series(s: ArrayLike, terms: int) -> np.ndarray:
    """The first `terms` of H = sum_n (4/lambda_n^2) s~/(s~ + lambda_n^2)."""
    lam2 = special.jn_zeros(0, terms) ** 2
    st = _complex(s)[..., None]
    return np.sum(4.0 / lam2 * st / (st + lam2), axis=-1)


def polytropic_from_h(h: ArrayLike, k: float) -> np.ndarray:
    """n from 1/n = 1 - ((k-1)/k) H."""
    return 1.0 / (1.0 - (k - 1.0) / k * np.asarray(h))


def polytropic_exponent(wo: ArrayLike, k: float, prandtl: float) -> np.ndarray:
    """n(omega) of the gas in a tube of shear wave number Wo (thermal s~_t = i Pr Wo^2)."""
    return polytropic_from_h(thermal_h(prandtl * frequency_variable(wo)), k)


def _weighting_series(s: np.ndarray) -> np.ndarray:
    """W~ from the power series of I1 and I2 in u = s~/4: with A = sum u^m/(m!(m+1)!) and
    B = sum u^m/(m!(m+2)!), 2 x I1/I2 = 4 A/B, so 4 s~ W~ = 4 (A - 2B)/B and the constant
    terms cancel exactly: W~ = sum_{m>=1} u^(m-1)/((m-1)!(m+2)!) / (4 B)."""
    u = s / 4.0
    num, den = np.zeros_like(s), np.zeros_like(s)
    power = np.ones_like(s)
    for m in range(_SERIES_TERMS):
        den = den + power / (special.factorial(m) * special.factorial(m + 2))
        num = num + power / (special.factorial(m) * special.factorial(m + 3))
        power = power * u
    return num / (4.0 * den)


def weighting_laplace(s: ArrayLike) -> np.ndarray:
    """Zielke's W~(s~), defined by s~ F/(1 - F) = 8 + 4 s~ W~(s~)."""
    st = _complex(s)
    flat = st.reshape(-1)
    small = np.abs(flat) < _SERIES_BELOW
    out = np.empty_like(flat)
    out[small] = _weighting_series(flat[small])
    x = np.sqrt(flat[~small])
    out[~small] = (2.0 * x * special.ive(1, x) / special.ive(2, x) - 8.0) / (4.0 * flat[~small])
    return out.reshape(st.shape)


def weighting_exact(tau: ArrayLike, terms: int = 2000) -> np.ndarray:
    """W(tau) = sum_n exp(-j_{2,n}^2 tau), the residues of W~ (tau > 0)."""
    j2 = special.jn_zeros(2, terms) ** 2
    return np.sum(np.exp(-np.multiply.outer(np.asarray(tau, dtype=float), j2)), axis=-1)


def zielke_weighting(tau: ArrayLike) -> np.ndarray:
    """Zielke's (1968) closed-form approximations of W(tau)."""
    t = np.asarray(tau, dtype=float)
    short = sum(m * t ** ((i - 1) / 2.0) for i, m in enumerate(ZIELKE_M))
    long = sum(np.exp(-n * t) for n in ZIELKE_N)
    return np.where(t <= ZIELKE_SWITCH, short, long)


def stokes_laplace(s: ArrayLike) -> np.ndarray:
    """Laplace transform of 1/(2 sqrt(pi tau)): 1/(2 sqrt(s~))."""
    return 0.5 / np.sqrt(_complex(s))


def vardy_brown_cstar(reynolds: ArrayLike) -> np.ndarray:
    """C* = 12.86/Re^kappa, kappa = log10(15.29/Re^0.0567) (Vardy and Brown, 2003)."""
    re = np.asarray(reynolds, dtype=float)
    return 12.86 / re ** np.log10(15.29 / re**0.0567)


def vardy_brown_laplace(s: ArrayLike, reynolds: float) -> np.ndarray:
    """W~ of the smooth-pipe turbulent weighting function: 1/(2 sqrt(s~ + 1/C*))."""
    return stokes_laplace(_complex(s) + 1.0 / vardy_brown_cstar(reynolds))


# ---- sums of exponentials ---------------------------------------------------------------

def exp_sum_time(weights: np.ndarray, rates: np.ndarray, tau: ArrayLike) -> np.ndarray:
    """sum_k w_k exp(-n_k tau)."""
    t = np.asarray(tau, dtype=float)[..., None]
    return np.sum(np.asarray(weights) * np.exp(-np.asarray(rates) * t), axis=-1)


def exp_sum_laplace(weights: np.ndarray, rates: np.ndarray, s: ArrayLike) -> np.ndarray:
    """Laplace transform of exp_sum_time: sum_k w_k/(s~ + n_k)."""
    st = _complex(s)[..., None]
    return np.sum(np.asarray(weights) / (st + np.asarray(rates)), axis=-1)


def relaxation_sum(weights: np.ndarray, rates: np.ndarray, s: ArrayLike) -> np.ndarray:
    """sum_k w_k s~/(s~ + n_k): the thermal kernel's H."""
    st = _complex(s)[..., None]
    return np.sum(np.asarray(weights) * st / (st + np.asarray(rates)), axis=-1)


def impedance_from_weighting(w_laplace: ArrayLike, s: ArrayLike) -> np.ndarray:
    """Z = 1 + 8/s~ + 4 W~: steady Poiseuille shear plus the unsteady part."""
    return 1.0 + 8.0 / _complex(s) + 4.0 * np.asarray(w_laplace)
