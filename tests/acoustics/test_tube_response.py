"""pam.acoustics.tube_response's parts that the comparison rests on, and what it added to
pam.acoustics.bergh_tijdeman and pam.acoustics.small_signal: the closed cylinder's heat
conduction, the inviscid resonances, the fundamental of a sampled sine, peak matching,
and the layout at the core's largest N_L."""

import numpy as np
import pytest
from scipy import special

from pam.acoustics import bergh_tijdeman as bt
from pam.acoustics import laminar_tube as ta
from pam.acoustics import small_signal as ss
from pam.acoustics import tube_response as tr

S = ta.frequency_variable(np.geomspace(0.1, 100.0, 9))


def test_closed_cylinder_is_the_double_sum_of_its_modes():
    """(4/j_n^2)(8/(pi^2 m^2)) s/(s + j_n^2 + (m pi/aspect)^2), summed directly."""
    aspect = 2.0
    j2 = special.jn_zeros(0, 400)[:, None] ** 2
    m = np.arange(1, 1601, 2)[None, :]
    weights = (4 / j2) * (8 / (np.pi * m) ** 2)
    rates = j2 + (m * np.pi / aspect) ** 2
    direct = np.array([np.sum(weights * s / (s + rates)) for s in S])
    np.testing.assert_allclose(bt.closed_cylinder(aspect)(S), direct, rtol=2e-4)


def test_closed_cylinder_limits():
    long = bt.closed_cylinder(1e3)(S)
    np.testing.assert_allclose(long, ta.thermal_h(S), rtol=5e-3)
    fast = bt.closed_cylinder(2.0)(np.array([1e8j]))
    assert abs(fast[0] - 1.0) < 1e-3  # adiabatic at high frequency: the weights sum to 1
    # the end caps conduct too: a short cylinder is more nearly isothermal than a long one
    assert np.all(np.abs(bt.closed_cylinder(2.0)(S)) < np.abs(ta.thermal_h(S)))
    with pytest.raises(ValueError):
        bt.closed_cylinder(0.0)


def test_volume_thermal_reaches_the_volume_only():
    kw = {"length": 1.0, "radius": 0.75e-3, "volume": 2e-6, "volume_law": "conducting",
          "volume_radius": 7e-3}
    f = np.linspace(10.0, 300.0, 30)
    same = bt.pressure_ratio(f, **kw, volume_thermal=ta.thermal_h)
    np.testing.assert_array_equal(same, bt.pressure_ratio(f, **kw))
    caps = bt.pressure_ratio(f, **kw, volume_thermal=bt.closed_cylinder(2.0))
    assert np.max(np.abs(caps / same - 1)) > 1e-3


@pytest.mark.parametrize("ratio", [1e-6, 0.15, 3.0])
def test_lossless_resonances_are_the_roots(ratio):
    geo = tr.Geometry(1.0, 2e-3, ratio * np.pi * 1e-6)
    f = tr.lossless_resonances(geo, 343.0)
    x = 2 * np.pi * f * geo.length / 343.0
    np.testing.assert_allclose(np.cos(x) - ratio * x * np.sin(x), 0.0, atol=1e-9)
    assert np.all(np.diff(f) > 0)
    if ratio < 1e-3:  # an open-closed quarter-wave tube
        np.testing.assert_allclose(f, [85.75, 257.25, 428.75], rtol=1e-5)


def test_fundamental_of_a_drifting_sine():
    """A sine over whole periods is correlated with time, so removing a fitted trend
    first would bias it; the joint fit recovers amplitude and phase exactly."""
    periods, samples = 4, 64
    x = 2 * np.pi * periods * np.arange(periods * samples) / (periods * samples)
    y = 3.0 + 0.7 * np.cos(x - 0.4) + 0.05 * x
    h = tr.fundamental(y, periods)
    assert abs(h) == pytest.approx(0.7, rel=1e-12)
    assert np.angle(h) == pytest.approx(-0.4, abs=1e-12)


def test_a_response_against_itself_has_no_error():
    geo = tr.Geometry(1.0, 1.5e-3, 0.15 * np.pi * 0.75e-3**2)
    values = tr.parameters(geo, {"p_init": 1e5, "N_L": 8, "friction": 2})
    f = tr.band(geo, values, 300)
    r = tr.compare(values, f, reference=tr.exact(values), model=tr.exact(values))
    assert r.rms == 0.0 and r.extra_peaks == 0 and len(r.peaks) == 3
    assert all(p.amplitude == 0.0 and p.frequency == 0.0 for p in r.peaks)
    # the core's 8-segment line against the exact physics is not exact
    assert tr.compare(values, f).rms > 0.05


def test_fixed_parameters_are_refused():
    geo = tr.Geometry(1.0, 1e-3, 1e-7)
    with pytest.raises(ValueError, match="L0"):
        tr.parameters(geo, {"L0": 1.0})


def test_layout_at_the_largest_segment_count():
    """N_L = 256 is the core's maximum: the layout is found from 255 instead of 257."""
    params = ss.tube_case(length=1.0, diameter=1e-3, volume=1e-7, p_mean=1e5,
                          capacitance=1, segments=256)
    lay = ss.layout(params)
    assert lay.pipeline == 256 and lay.stride == 2 and lay.heat == 0
    assert lay.states == 3 + 256 * 2
