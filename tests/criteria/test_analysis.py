"""The periodic-regime rule, amplitudes and divergence on synthetic signals."""

import math

import numpy as np
import pytest

from pam.criteria import (
    Comparison,
    Periodic,
    Repeating,
    RepeatRule,
    bands,
    divergence,
    nearest_acceptable,
    period_amplitudes,
    periodic_amplitude,
)

N = 40.0  # Hz
K = 64  # samples per period, as the simulate regime uses at 40 Hz


def grid(periods: float, n: float = N, k: int = K) -> np.ndarray:
    return np.arange(int(round(periods * k)) + 1) / (k * n)


def test_a_sine_has_its_peak_to_peak_in_every_period():
    t = grid(10)
    y = 3e5 + 2e4 * np.sin(2 * np.pi * N * t + 0.3)
    amp, mean, end = period_amplitudes(t, y, N)
    assert amp.size == 10
    # 64 samples per period underestimate a sine's peaks by at most 1 - cos(pi/64)
    assert np.all(amp <= 4e4 + 1e-6)
    assert np.all(amp >= 4e4 * math.cos(math.pi / K))
    assert mean == pytest.approx(3e5, rel=1e-3)
    assert end[-1] == pytest.approx(10 / N)


def test_a_sine_sampled_at_its_peaks_gives_the_exact_amplitude():
    t = grid(6)
    y = 1.5 * np.sin(2 * np.pi * N * t)  # samples at i/64 hit pi/2 and 3pi/2
    result = periodic_amplitude(t, y, N, RepeatRule())
    assert result.periodic
    assert result.amplitude == pytest.approx(3.0, rel=1e-12)
    # three repeats need four periods
    assert result.periods == 4
    assert result.time == pytest.approx(4 / N)
    assert result.mean == pytest.approx(0.0, abs=1e-12)


def test_amplitude_covers_the_whole_period_including_its_ends():
    t = grid(2)
    y = np.zeros_like(t)
    y[K] = 5.0  # the sample shared by periods 0 and 1, at t = 1/n
    amp, _, _ = period_amplitudes(t, y, N)
    assert list(amp) == [5.0, 5.0]


def test_a_drifting_mean_is_not_periodic_although_the_amplitude_is_constant():
    """What an amplitude-only rule gets wrong: the bladder still filling under a steady
    swing. Every period has the same peak to peak; the mean rises by 1 % of it a period."""
    t = grid(3.0 * N)
    swing = np.sin(2 * np.pi * N * t)
    drifting = periodic_amplitude(t, swing + 0.02 * N * t, N, RepeatRule())
    assert not drifting.periodic and drifting.time == pytest.approx(3.0)
    # the same swing on a mean that has stopped moving is periodic at once
    settled = periodic_amplitude(t, swing + 0.02 * np.minimum(N * t, 20.0), N, RepeatRule())
    assert settled.periodic and settled.time == pytest.approx(24 / N)


def test_a_changing_shape_is_not_periodic_although_amplitude_and_mean_are_constant():
    t = grid(3.0 * N)
    phase = 0.05 * N * t  # the waveform slides by 0.05 rad a period
    result = periodic_amplitude(t, np.sin(2 * np.pi * N * t + phase), N, RepeatRule())
    assert not result.periodic


def test_a_slowly_decaying_oscillation_is_not_periodic_within_the_cap():
    t = grid(3.0 * N)  # exactly the 3 s cap
    y = np.exp(-t / 2.0) * np.sin(2 * np.pi * N * t + 0.1)  # -1.25 % per period
    result = periodic_amplitude(t, y, N, RepeatRule())
    assert not result.periodic
    assert result.periods == 120
    assert result.time == pytest.approx(3.0)
    assert result.amplitude == pytest.approx(2 * math.exp(-3.0 / 2.0), rel=0.02)


def test_a_decaying_transient_settles_once_its_change_is_small():
    t = grid(3.0 * N)
    envelope = 1 + np.exp(-t / 0.1)  # the change falls below 0.5 % of 2 at ~0.31 s
    y = envelope * np.sin(2 * np.pi * N * t)
    result = periodic_amplitude(t, y, N, RepeatRule())
    assert result.periodic
    assert 0.3 < result.time < 0.6
    assert result.amplitude == pytest.approx(2.0, rel=0.1)


def test_the_cap_is_respected_and_shorter_caps_give_up_sooner():
    t = grid(3.0 * N)
    y = (1 + t) * np.sin(2 * np.pi * N * t)  # grows for ever
    result = periodic_amplitude(t, y, N, RepeatRule(cap=0.5))
    assert not result.periodic
    assert result.time == pytest.approx(0.5)


def _period(level: float, k: int = 8) -> np.ndarray:
    """One period: a triangle of peak to peak 2 on `level`."""
    return level + np.abs(np.linspace(-2.0, 2.0, k + 1)) - 1.0


def test_change_threshold_and_number_of_periods():
    r = Repeating(RepeatRule(rel_change=0.005, periods=3))
    levels = [1.0, 0.0, 0.0, 0.0, 0.009, 0.0]
    verdicts = [r.add(_period(x), i + 1.0) for i, x in enumerate(levels)]
    # 0.009 is 0.45 % of the peak to peak: a repeat; 1.0 -> 0 is not
    assert verdicts[:4] == [None] * 4
    assert verdicts[4] is not None and verdicts[4].periodic and verdicts[4].periods == 5
    assert verdicts[5] is verdicts[4]  # the verdict is kept
    r = Repeating(RepeatRule(rel_change=0.005, periods=3))
    verdicts = [r.add(_period(x), i + 1.0) for i, x in enumerate([0.0, 0.0, 0.0, 0.02, 0.02])]
    assert verdicts == [None] * 5  # a 1 % step restarts the count


def test_a_flat_signal_settles_on_the_floor_but_not_before_earliest():
    r = Repeating(RepeatRule(), floor=1.0, earliest=0.5)
    verdicts = [r.add(np.full(9, 0.003 * (i % 2)), 0.1 * (i + 1)) for i in range(10)]
    # noise below 0.5 % of the floor counts as a repeat, from the period ending at 0.5 s on
    first = next(v for v in verdicts if v is not None)
    assert first.periodic and first.time == pytest.approx(0.7)
    r = Repeating(RepeatRule(), floor=0.1)
    assert all(r.add(np.full(9, 0.003 * (i % 2)), i + 1.0) is None for i in range(10))


def test_periods_of_different_lengths_cannot_be_compared():
    r = Repeating(RepeatRule())
    r.add(_period(0.0), 1.0)
    with pytest.raises(ValueError, match="cannot be compared"):
        r.add(_period(0.0, k=16), 2.0)


def test_min_time_of_the_rule_delays_the_verdict():
    t = grid(40)
    y = np.sin(2 * np.pi * N * t)
    assert periodic_amplitude(t, y, N, RepeatRule(min_time=0.5)).time == pytest.approx(0.55)


def test_the_rule_says_what_it_checks():
    text = RepeatRule(rel_change=0.002, periods=4, cap=2.0, min_time=1.5).describe()
    assert "within 0.2 %" in text and "4 periods in a row" in text and "cap 2 s" in text
    assert "the mean and the shape" in text and "before 1.5 s" in text


def test_divergence_is_signed_and_nan_for_zero_a2():
    assert divergence(3.0, 1.0) == pytest.approx(200.0)
    assert divergence(1.0, 4.0) == pytest.approx(-75.0)
    assert math.isnan(divergence(1.0, 0.0))


def _periodic(a: float, ok: bool = True) -> Periodic:
    return Periodic(a, ok, 10, 0.25, 3e5)


def test_comparison_flags_and_threshold():
    good = Comparison(_periodic(120.0), _periodic(100.0), near_zero=5.0)
    assert good.divergence == pytest.approx(20.0)
    assert good.flags == ()
    assert not good.undesirable(50.0) and good.acceptable(50.0)
    assert good.undesirable(10.0)
    low = Comparison(_periodic(10.0), _periodic(20.0), near_zero=5.0)
    assert low.divergence == pytest.approx(-50.0)
    assert not low.undesirable(50.0) and low.undesirable(49.0)  # |.| is tested
    tiny = Comparison(_periodic(1.0), _periodic(1.0), near_zero=5.0)
    assert tiny.flags == ("A2 near zero",) and not tiny.acceptable()
    zero = Comparison(_periodic(1.0), _periodic(0.0), near_zero=5.0)
    assert zero.undesirable() and "A2 near zero" in zero.flags
    unsettled = Comparison(_periodic(1e4, ok=False), _periodic(1e4), near_zero=5.0)
    assert unsettled.flags == ("A1 not periodic",)
    assert not unsettled.undesirable() and not unsettled.acceptable()


def test_bands_group_consecutive_points():
    values = [10, 20, 30, 40, 50, 60]
    assert bands(values, [False, True, True, False, True, True]) == [(20, 30), (50, 60)]
    assert bands(values, [True, False, False, False, False, True]) == [(10, 10), (60, 60)]
    assert bands(values, [False] * 6) == []
    assert bands(values, [True] * 6) == [(10, 60)]


def test_nearest_acceptable_below_and_above():
    values = [10, 20, 30, 40, 50]
    ok = [True, True, False, False, True]
    assert nearest_acceptable(values, ok, 35) == (20, 50)
    assert nearest_acceptable(values, ok, 20) == (20, 20)
    assert nearest_acceptable(values, ok, 5) == (None, 10)
    assert nearest_acceptable(values, [False] * 5, 30) == (None, None)
