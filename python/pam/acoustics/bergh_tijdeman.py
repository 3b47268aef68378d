"""The analytic small-signal response of a tube closed by a volume: Bergh, H., Tijdeman,
H. (1965), "Theoretical and experimental results for the dynamic response of pressure
measuring systems", NLR-TR F.238, for one tube.

A rigid circular tube of length L and radius R, holding Vt = pi R^2 L, ends in a volume
Vv; the gas rests at p_m, T. For the pressure p_0 at the tube's entrance and p_L in the
volume,

    p_L/p_0 = 1/[cosh(phi L) + (Vv/Vt) (sigma + 1/n_v) n phi L sinh(phi L)],
    phi = (omega/a0) sqrt(J0(alpha)/J2(alpha)) sqrt(k/n),  alpha = i^(3/2) Wo,

with a0 = sqrt(k p_m/rho_m), n the tube's polytropic exponent of
pam.acoustics.laminar_tube, J0/J2 = -Z (the momentum impedance), and sigma the
dimensionless volume increase of a diaphragm (0 for a rigid volume). Bergh and Tijdeman
take the volume adiabatic, n_v = k; here n_v can also be 1 (an isothermal volume) or
follow the same heat conduction as the tube, n_v(omega) of a cylinder of the volume's
own radius (long enough that its ends do not matter). The formula is even in phi, so the
branch of the square root does not matter.

Derivation of the volume term, which fixes the generalisation: continuity at the end,
A U_L = s Vv p_L/(n_v p_m), with A U = -A/(rho s Z) dp/dx along the tube, gives the
coefficient (Vv/Vt)(n/n_v) phi L of sinh.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pam.acoustics import laminar_tube as ta

VolumeLaw = Literal["adiabatic", "isothermal", "conducting"]
Transfer = Callable[[np.ndarray], np.ndarray]  # of the dimensionless s~


def quasi_steady(s: np.ndarray) -> np.ndarray:
    """Z of steady Poiseuille friction and plain inertia, 1 + 8/s~: the FMU's lines."""
    return 1.0 + 8.0 / np.asarray(s)


def isothermal(s: np.ndarray) -> np.ndarray:
    """H = 0: a gas that keeps the wall's temperature (n = 1)."""
    return np.zeros_like(np.asarray(s))


def adiabatic(s: np.ndarray) -> np.ndarray:
    """H = 1: a gas that exchanges no heat (n = k)."""
    return np.ones_like(np.asarray(s))


@dataclass(frozen=True)
class Gas:
    """A perfect gas at rest; the FMU's defaults (air at 293 K)."""

    p_mean: float = 1e5  # Pa
    temperature: float = 293.0  # K
    gas_constant: float = 287.0  # J/(kg K)
    k: float = 1.4
    mu: float = 1.81e-5  # Pa s
    prandtl: float = 0.71

    @property
    def density(self) -> float:
        return self.p_mean / (self.gas_constant * self.temperature)

    @property
    def nu(self) -> float:
        return self.mu / self.density

    @property
    def sound_speed(self) -> float:
        """The adiabatic a0 = sqrt(k p_m/rho_m)."""
        return float(np.sqrt(self.k * self.p_mean / self.density))


def shear_wave_number(freq: np.ndarray, radius: float, gas: Gas) -> np.ndarray:
    return ta.shear_wave_number(2.0 * np.pi * np.asarray(freq, dtype=float), radius, gas.nu)


def polytropic(freq: np.ndarray, radius: float, gas: Gas,
               thermal: Transfer = ta.thermal_h) -> np.ndarray:
    """n of the gas in a cylinder of `radius`, from H at s~_t = i Pr Wo^2."""
    s = gas.prandtl * ta.frequency_variable(shear_wave_number(freq, radius, gas))
    return ta.polytropic_from_h(thermal(s), gas.k)


def propagation(freq: np.ndarray, radius: float, gas: Gas, impedance: Transfer = ta.impedance,
                thermal: Transfer = ta.thermal_h) -> tuple[np.ndarray, np.ndarray]:
    """(phi in 1/m, the tube's polytropic exponent n) at frequencies freq > 0 (Hz)."""
    n = polytropic(freq, radius, gas, thermal)
    z = impedance(ta.frequency_variable(shear_wave_number(freq, radius, gas)))
    omega = 2.0 * np.pi * np.asarray(freq, dtype=float)
    return 1j * omega / gas.sound_speed * np.sqrt(z * gas.k / n), n


def closed_cylinder(aspect: float, terms: int = 4000) -> Transfer:
    """H of a closed cylinder of radius R and length `aspect` R with isothermal walls and
    end caps, in s~ = s R^2/alpha, for volume_thermal. The conduction modes
    J0(j_n r/R) sin(m pi z/L), m odd, have the mean-temperature weights
    (4/j_n^2)(8/(pi^2 m^2)) and the rates j_n^2 + q_m^2, q_m = m pi/aspect; summed over
    n in closed form, each m gives (s~/(s~ + q_m^2)) H(s~ + q_m^2) with H the long
    cylinder's, and the terms fall off as 1/m^4."""
    if not aspect > 0.0:
        raise ValueError(f"aspect {aspect!r} is not > 0")
    m = np.arange(1, 2 * terms, 2, dtype=float)
    weights, shift = 8.0 / (np.pi * m) ** 2, (m * np.pi / aspect) ** 2

    def h(s: np.ndarray) -> np.ndarray:
        st = np.asarray(s, dtype=complex)
        flat = st.reshape(-1)
        out = np.empty(flat.shape, dtype=complex)
        for i in range(0, flat.size, 64):  # 64 frequencies at a time: bounded memory
            value = flat[i:i + 64, None]
            shifted = value + shift
            out[i:i + 64] = np.sum(weights * value / shifted * ta.thermal_h(shifted), axis=1)
        return out.reshape(st.shape)

    return h


def volume_exponent(freq: np.ndarray, gas: Gas, law: VolumeLaw,
                    volume_radius: float | None = None,
                    thermal: Transfer = ta.thermal_h) -> np.ndarray:
    """n_v of the end volume: k, 1, or that of a long cylinder of volume_radius."""
    shape = np.shape(freq)
    if law == "adiabatic":
        return np.full(shape, gas.k, dtype=complex)
    if law == "isothermal":
        return np.ones(shape, dtype=complex)
    if law == "conducting":
        if volume_radius is None:
            raise ValueError("a conducting volume needs its volume_radius")
        return polytropic(freq, volume_radius, gas, thermal)
    raise ValueError(f"volume law {law!r} is not adiabatic, isothermal or conducting")


def pressure_ratio(freq: np.ndarray, *, length: float, radius: float, volume: float,
                   gas: Gas | None = None, sigma: float = 0.0,
                   volume_law: VolumeLaw = "adiabatic", volume_radius: float | None = None,
                   impedance: Transfer = ta.impedance,
                   thermal: Transfer = ta.thermal_h,
                   volume_thermal: Transfer | None = None) -> np.ndarray:
    """p_L/p_0 at frequencies freq > 0 (Hz) of a tube (length, radius in m) ending in a
    volume (m^3). impedance (Z of s~) and thermal (H of s~_t) are the exact laminar
    ones unless replaced, e.g. by a model's (quasi_steady, isothermal, adiabatic,
    a fitted kernel) to see what that model alone predicts; a conducting volume
    follows `thermal` too unless volume_thermal (e.g. closed_cylinder) says otherwise."""
    gas = gas or Gas()
    phi, n = propagation(freq, radius, gas, impedance, thermal)
    # the decaying branch, Re phi >= 0, so that exp(-phi L) cannot overflow
    phi = np.where(phi.real < 0.0, -phi, phi)
    n_v = volume_exponent(freq, gas, volume_law, volume_radius,
                          thermal if volume_thermal is None else volume_thermal)
    tube_volume = np.pi * radius**2 * length
    q = volume / tube_volume * (sigma + 1.0 / n_v) * n * phi * length
    # 1/(cosh + q sinh) as sech/(1 + q tanh): a long, strongly damped tube tends to 0
    # instead of overflowing to inf/inf
    half = np.exp(-phi * length)
    e = half * half
    sech, tanh = 2.0 * half / (1.0 + e), (1.0 - e) / (1.0 + e)
    return sech / (1.0 + q * tanh)


def lossless_ratio(freq: np.ndarray, *, length: float, volume_ratio: float,
                   sound_speed: float) -> np.ndarray:
    """The inviscid, adiabatic limit 1/[cos(w L/a) - (Vv/Vt)(w L/a) sin(w L/a)]."""
    x = 2.0 * np.pi * np.asarray(freq, dtype=float) * length / sound_speed
    return 1.0 / (np.cos(x) - volume_ratio * x * np.sin(x))
