"""pam.acoustics.bergh_tijdeman against its limits and two classical results, and the C
core's small-signal response (pam.acoustics.small_signal) against it.

What is checked, and what is not. Bergh and Tijdeman's (1965) own figures and
measurements are not available here, so no point of them is reproduced. Checked:
- the limits: 1 at low frequency; the lossless 1/[cos - (Vv/Vt)(wL/a) sin(wL/a)] when the
  gas is inviscid and adiabatic, and with a = sqrt(RT) when it is isothermal;
- the volume term, including its generalisation to a polytropic end volume and
  Bergh and Tijdeman's sigma, against a transfer matrix written independently;
- the classical capillary lag of a narrow tube charging a volume, tau = 8 mu L^2/(p R^2)
  (1/2 + Vv/(n_v Vt)), i.e. 128 mu L Vv/(pi D^4 p) for an isothermal volume much larger
  than the tube;
- Kirchhoff's (1868) attenuation in a wide tube, (1 + (k-1)/sqrt(Pr)) sqrt(omega nu/2)
  /(a0 R) per metre, which tests the viscous and thermal parts of phi together;
- the C core's lines, linearised, against Bergh and Tijdeman's formula with the core's
  own physics in place of the exact laminar functions (quasi-steady friction
  Z = 1 + 8/s~, isothermal or adiabatic gas): they must agree to the discretisation
  error, second order in 1/N;
- the C core with unsteady friction and heat exchange (friction = 3, capacitance = 3)
  against the exact formula with a heat-conducting end volume: within 1 %, and not
  with either option off.
"""

import numpy as np
import pytest

from pam.acoustics import bergh_tijdeman as bt
from pam.acoustics import laminar_tube as ta
from pam.acoustics import small_signal as ss
from pam.engine import core

GAS = bt.Gas()
LENGTH, RADIUS = 1.0, 0.75e-3
TUBE_VOLUME = np.pi * RADIUS**2 * LENGTH
FREQ = np.linspace(1.0, 300.0, 600)


def inviscid(s):
    return np.ones_like(s)


@pytest.mark.parametrize("law", ["adiabatic", "isothermal", "conducting"])
def test_low_frequency_is_one(law):
    # the lag is first order in frequency: 2 pi f tau ~ 1e-8 at 1 uHz
    h = bt.pressure_ratio(np.array([1e-6]), length=LENGTH, radius=RADIUS,
                          volume=0.5 * TUBE_VOLUME, volume_law=law, volume_radius=0.01)
    assert abs(h[0] - 1.0) < 1e-7


@pytest.mark.parametrize("ratio", [0.15, 0.5, 3.0])
def test_lossless_limit(ratio):
    lossless = bt.lossless_ratio(FREQ, length=LENGTH, volume_ratio=ratio,
                                 sound_speed=GAS.sound_speed)
    h = bt.pressure_ratio(FREQ, length=LENGTH, radius=RADIUS, volume=ratio * TUBE_VOLUME,
                          impedance=inviscid, thermal=bt.adiabatic)
    np.testing.assert_allclose(h, lossless, rtol=1e-9)
    # isothermal gas everywhere: the same with the isothermal speed of sound
    h = bt.pressure_ratio(FREQ, length=LENGTH, radius=RADIUS, volume=ratio * TUBE_VOLUME,
                          impedance=inviscid, thermal=bt.isothermal, volume_law="isothermal")
    iso = bt.lossless_ratio(FREQ, length=LENGTH, volume_ratio=ratio,
                            sound_speed=GAS.sound_speed / np.sqrt(GAS.k))
    np.testing.assert_allclose(h, iso, rtol=1e-9)


def test_vanishing_viscosity_tends_to_the_lossless_limit():
    gas = bt.Gas(mu=1e-13)  # Wo ~ 1e5: Stokes layers of 1e-5 of the radius
    f = np.array([10.0, 30.0, 100.0, 140.0, 250.0])  # away from the resonances
    lossless = bt.lossless_ratio(f, length=LENGTH, volume_ratio=0.5,
                                 sound_speed=gas.sound_speed)
    h = bt.pressure_ratio(f, length=LENGTH, radius=RADIUS, volume=0.5 * TUBE_VOLUME, gas=gas)
    np.testing.assert_allclose(h, lossless, rtol=1e-3)


@pytest.mark.parametrize("law,sigma", [("adiabatic", 0.0), ("isothermal", 0.0),
                                       ("conducting", 0.0), ("adiabatic", 0.3)])
def test_volume_term_against_a_transfer_matrix(law, sigma):
    """Per metre, -dp/dx = Zs Q and -dQ/dx = Ys p for the volume flow Q; the end volume
    takes Q_L = s Vv (sigma + 1/n_v)/p_m p_L."""
    s = 2j * np.pi * FREQ
    wo = ta.shear_wave_number(2 * np.pi * FREQ, RADIUS, GAS.nu)
    area = np.pi * RADIUS**2
    zs = GAS.density * s * ta.impedance(ta.frequency_variable(wo)) / area
    ys = area * s / (ta.polytropic_exponent(wo, GAS.k, GAS.prandtl) * GAS.p_mean)
    gamma, zc = np.sqrt(zs * ys), np.sqrt(zs / ys)
    volume = 0.4 * TUBE_VOLUME
    n_v = bt.volume_exponent(FREQ, GAS, law, volume_radius=5e-3)
    y_end = s * volume * (sigma + 1.0 / n_v) / GAS.p_mean
    expected = 1.0 / (np.cosh(gamma * LENGTH) + zc * y_end * np.sinh(gamma * LENGTH))
    h = bt.pressure_ratio(FREQ, length=LENGTH, radius=RADIUS, volume=volume, sigma=sigma,
                          volume_law=law, volume_radius=5e-3)
    np.testing.assert_allclose(h, expected, rtol=1e-9)


def test_conducting_volume_between_its_limits():
    kw = {"length": LENGTH, "radius": RADIUS, "volume": 0.5 * TUBE_VOLUME}
    wide = bt.pressure_ratio(FREQ, **kw, volume_law="conducting", volume_radius=10.0)
    narrow = bt.pressure_ratio(FREQ, **kw, volume_law="conducting", volume_radius=1e-6)
    np.testing.assert_allclose(wide, bt.pressure_ratio(FREQ, **kw), rtol=1e-4)
    np.testing.assert_allclose(narrow, bt.pressure_ratio(FREQ, **kw, volume_law="isothermal"),
                               rtol=1e-4)
    assert np.max(np.abs(wide / narrow - 1.0)) > 0.1  # the choice matters


@pytest.mark.parametrize("law,n_v", [("isothermal", 1.0), ("adiabatic", 1.4)])
def test_capillary_lag(law, n_v):
    radius, ratio = 0.25e-3, 10.0
    volume = ratio * np.pi * radius**2 * LENGTH
    tau = 8 * GAS.mu * LENGTH**2 / (GAS.p_mean * radius**2) * (0.5 + ratio / n_v)
    if law == "isothermal":  # the textbook form is the volume's part of it
        textbook = 128 * GAS.mu * LENGTH * volume / (np.pi * (2 * radius) ** 4 * GAS.p_mean)
        assert textbook == pytest.approx(tau * ratio / (0.5 + ratio), rel=1e-12)
    f = np.array([0.01 / (2 * np.pi * tau)])  # omega tau = 0.01
    h = bt.pressure_ratio(f, length=LENGTH, radius=radius, volume=volume, volume_law=law)
    # the next terms are of relative order (omega tau)^2 and Wo^4
    assert (1.0 / h[0]).imag / (2 * np.pi * f[0]) == pytest.approx(tau, rel=1e-5)
    assert abs(h[0]) == pytest.approx(1.0 / np.sqrt(1.0 + 1e-4), rel=1e-5)


def test_kirchhoff_attenuation_in_a_wide_tube():
    radius, f = 0.05, np.array([1000.0])
    wo = bt.shear_wave_number(f, radius, GAS)[0]
    assert wo > 500.0
    phi, _ = bt.propagation(f, radius, GAS)
    omega = 2 * np.pi * f[0]
    kirchhoff = ((1 + (GAS.k - 1) / np.sqrt(GAS.prandtl)) * np.sqrt(omega * GAS.nu / 2)
                 / (GAS.sound_speed * radius))
    assert abs(phi[0].real) == pytest.approx(kirchhoff, rel=5e-3)
    # the viscous part alone would be (k-1)/sqrt(Pr) = 47 % short
    assert abs(phi[0].real) > 1.3 * np.sqrt(omega * GAS.nu / 2) / (GAS.sound_speed * radius)


# ---- the C core -----------------------------------------------------------------------

def core_against_its_own_physics(capacitance, segments):
    volume = 0.15 * TUBE_VOLUME
    params = ss.tube_case(length=LENGTH, diameter=2 * RADIUS, volume=volume,
                          p_mean=GAS.p_mean, capacitance=capacitance, segments=segments)
    heat, law = (bt.isothermal, "isothermal") if capacitance == 1 else (bt.adiabatic,
                                                                       "adiabatic")

    def reference(f):
        return bt.pressure_ratio(f, length=LENGTH, radius=RADIUS, volume=volume, gas=GAS,
                                 volume_law=law, impedance=bt.quasi_steady, thermal=heat)

    return ss.compare(ss.bladder_over_inlet(params), reference, FREQ)


@pytest.mark.parametrize("capacitance", [1, 2])
def test_core_lines_converge_to_the_quasi_steady_formula(capacitance):
    c = core_against_its_own_physics(capacitance, 64)
    assert len(c.model) == len(c.reference) == 2
    for amplitude, frequency in c.peak_errors(2):
        assert abs(amplitude) < 2e-3 and abs(frequency) < 5e-4
    assert c.rms < 2e-3


def test_core_comparison_fails_a_coarse_line():
    c = core_against_its_own_physics(1, 8)
    assert c.rms > 2e-3 and abs(c.peak_errors(2)[1][0]) > 2e-3


def test_core_response_is_one_at_low_frequency():
    params = ss.tube_case(length=LENGTH, diameter=2 * RADIUS, volume=0.15 * TUBE_VOLUME,
                          p_mean=GAS.p_mean, capacitance=1)
    h = ss.bladder_over_inlet(params)(np.array([1e-6]))
    assert abs(h[0] - 1.0) < 1e-7


# ---- the C core with the memory of the wall ---------------------------------------------

def core_against_the_exact_formula(friction, capacitance, segments=64):
    volume = 0.15 * TUBE_VOLUME
    params = ss.tube_case(length=LENGTH, diameter=2 * RADIUS, volume=volume,
                          p_mean=GAS.p_mean, capacitance=capacitance, segments=segments)
    params["friction"] = friction

    def reference(f):
        # the bladder exchanges heat too (capacitance 3): a cylinder of its own radius
        return bt.pressure_ratio(f, length=LENGTH, radius=RADIUS, volume=volume, gas=GAS,
                                 volume_law="conducting", volume_radius=params["D0"] / 2)

    return ss.compare(ss.bladder_over_inlet(params), reference, FREQ)


def test_core_with_wall_memory_reproduces_bergh_tijdeman():
    """Unsteady friction (friction 3) and heat exchange (capacitance 3) against the exact
    laminar response: what is left is the kernels' 1 % and the discretisation."""
    c = core_against_the_exact_formula(3, 3)
    for amplitude, frequency in c.peak_errors(2):
        assert abs(amplitude) < 0.01 and abs(frequency) < 0.005
    assert c.rms < 0.01


@pytest.mark.parametrize("friction,capacitance", [(2, 1), (3, 1), (2, 3)])
def test_core_without_either_memory_does_not(friction, capacitance):
    c = core_against_the_exact_formula(friction, capacitance)
    worst_peak = max(max(abs(a), abs(f)) for a, f in c.peak_errors(2))
    assert worst_peak > 0.05 and c.rms > 0.1


@pytest.mark.parametrize("friction,capacitance", [(2, 1), (3, 1), (2, 3), (3, 3)])
def test_layout_of_the_memory_states(friction, capacitance):
    params = ss.tube_case(length=LENGTH, diameter=2 * RADIUS, volume=0.15 * TUBE_VOLUME,
                          p_mean=GAS.p_mean, capacitance=capacitance, segments=8)
    params["friction"] = friction
    lay = ss.layout(params)
    shear = lay.stride - 2 - lay.heat
    assert (lay.heat > 0) == (capacitance == 3) and (shear > 0) == (friction == 3)
    assert lay.node("bladder", 0) == lay.states - 1 - lay.heat  # the last node
    y, _, _ = core.linearise(params, 0.0)
    nodes = [lay.node("pipeline", j) for j in range(9)] + [lay.node("bladder", 0)]
    assert np.all(y[nodes] == GAS.p_mean)  # q = p at rest; everything else starts at 0
    assert np.count_nonzero(y) == len(nodes)
