"""pam.loop.metrics on traces whose answers are known: a load that settles onto a
ripple, one that never settles, and one that hunts slower than the PWM period."""

import numpy as np
import pytest

from pam.loop import positioning
from pam.loop.metrics import settling_time

N = 40.0  # Hz
T = np.arange(0, 120001) * 2.5e-5  # 3 s, 1000 samples a period


def trace(x: np.ndarray) -> dict[str, np.ndarray]:
    ones = np.ones_like(T)
    return {"time": T, "x": x, "duty": 0.5 * ones, "p2": 3e5 * ones, "F": 49.05 * ones,
            "kappa": x / 2.0}


def test_a_load_settling_onto_a_ripple():
    # a first-order rise to 70 mm (time constant 0.1 s) and a 100 um ripple at n
    x = 0.07 * (1 - np.exp(-T / 0.1)) + 50e-6 * np.sin(2 * np.pi * N * T)
    result = positioning(trace(x), N, x_target=0.2)
    assert result.x_inf == pytest.approx(0.07, abs=1e-9)
    assert result.steady_error == pytest.approx(0.13, abs=1e-9)
    assert result.vibration == pytest.approx(100e-6, rel=1e-4)
    assert result.kappa_ptp == pytest.approx(50e-6, rel=1e-4)
    assert result.periodic
    assert result.window_start == pytest.approx(2.75)
    # the period means enter 2 % of the 70 mm step when exp(-t/0.1) < 0.02, t = 0.391 s
    # (a period's mean lags its end by about half a period): the end of the first
    # period that is within
    assert 0.39 < result.settling_time < 0.44
    assert result.settling_time * N == pytest.approx(round(result.settling_time * N))


def test_a_load_that_never_settles():
    x = 0.07 * T / 3.0  # still rising at the end
    result = positioning(trace(x), N, x_target=0.2)
    assert np.isnan(result.settling_time)
    assert not result.periodic


def test_a_load_hunting_slower_than_the_pwm():
    # a 4 Hz hunt of 5 mm under the 40 Hz ripple, from a lift of 70 mm: one whole hunt
    # in the window, and never PWM-periodic
    x = 0.07 * (1 - np.exp(-T / 0.1)) + 2.5e-3 * np.sin(2 * np.pi * 4.0 * T)
    x += 50e-6 * np.sin(2 * np.pi * N * T)
    result = positioning(trace(x), N, x_target=0.2)
    assert not result.periodic
    assert result.vibration == pytest.approx(5.1e-3, rel=0.02)
    # the hunt (7 % of the step) keeps the period means out of 2 %, not out of 10 %
    assert np.isnan(result.settling_time)
    assert settling_time(T, x, N, result.x_inf, fraction=0.1) < 0.5
