"""The periodic regime and the amplitude of docs/model.md, section 10.

Everything here works on sampled periods and their results; it does not know which
engine or regime produced them, and holds no formula of the model.

Amplitude of a period: peak to peak (max - min) over all samples of one whole PWM
period, both ends included. The periodic regime (RepeatRule) is reached when a whole
period repeats the one before it sample by sample, for a number of periods in a row;
the amplitude of the last of them is the one reported. A run that does not get there
within the cap is reported with its last period's amplitude and flagged "not periodic".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# A2 below this fraction of p_supply is "near zero": at the default rtol of 1e-6 the
# solver's own noise on p2 (about 3e5 Pa) is of the order of 1 Pa peak to peak, so a
# smaller amplitude says nothing and a divergence relative to it is meaningless.
NEAR_ZERO_FRACTION = 1e-5


@dataclass(frozen=True)
class RepeatRule:
    """When a run counts as periodic: every sample of a PWM period is within
    `rel_change` of the period's peak to peak of the sample one period earlier, for
    `periods` periods in a row. Comparing whole periods tests the mean and the shape as
    well as the amplitude: a rule on the amplitude alone passes while the mean still
    drifts (the bladder filling), and reports the amplitude of a transient."""

    rel_change: float = 0.005
    periods: int = 3
    cap: float = 3.0  # s simulated
    min_time: float = 0.0  # no period ending before this counts
    samples: int = 0  # per period; 0: the regime's own grid

    def describe(self) -> str:
        text = (f"periodic once every sample of a PWM period is within "
                f"{100 * self.rel_change:g} % of the period's peak to peak of its value one "
                f"period earlier, {self.periods} periods in a row (cap {self.cap:g} s "
                "simulated): the mean and the shape must have settled, not only the "
                "amplitude; the amplitude is that last period's peak to peak")
        if self.min_time > 0:
            text += f"; no period ending before {self.min_time:g} s counts"
        return text


@dataclass(frozen=True)
class Periodic:
    """The outcome of running one configuration until periodic (or the cap)."""

    amplitude: float  # peak to peak of the reported period
    periodic: bool
    periods: int  # whole periods simulated (or integrated, by shooting) until the verdict
    time: float  # end of the reported period
    mean: float  # mean of the samples of the reported period
    # how it was reached, and what a shooting regime knows of the orbit: the residual
    # ||Phi_T(x) - x|| (1e5 Pa, 1 m/s), the Floquet multipliers (largest modulus first),
    # the forcing periods after which the response repeats, and why it is flagged
    regime: str = "simulate"
    residual: float = math.nan
    multipliers: tuple[complex, ...] = ()
    repeats: int = 1
    note: str = ""

    @property
    def multiplier(self) -> float:
        """The largest modulus of the Floquet multipliers (NaN if not computed)."""
        return max((abs(m) for m in self.multipliers), default=math.nan)


@dataclass
class Repeating:
    """Applies a RepeatRule to whole periods fed one at a time.

    A period's change is measured against max(its peak to peak, `floor`), so that a flat
    signal (peak to peak below the near-zero amplitude `floor`), whose relative change
    is noise over noise, still settles. No period ending before `earliest` counts (e.g.
    before the pressure front can have reached the bladder's end, while p2 is flat).
    """

    rule: RepeatRule
    floor: float = 0.0
    earliest: float = 0.0
    periods: int = 0
    result: Periodic | None = None
    _previous: np.ndarray | None = field(default=None, repr=False)
    _calm: int = 0

    def add(self, y: np.ndarray, t_end: float) -> Periodic | None:
        """Feeds one whole period (its samples, both ends included); returns the verdict
        once there is one (then keeps it)."""
        if self.result is not None:
            return self.result
        y = np.asarray(y, dtype=float)
        self.periods += 1
        amplitude = float(np.ptp(y))
        if self._previous is not None and t_end >= max(self.earliest, self.rule.min_time):
            if self._previous.shape != y.shape:
                raise ValueError(f"period {self.periods} has {y.size} samples, the one "
                                 f"before {self._previous.size}: they cannot be compared")
            change = float(np.abs(y - self._previous).max())
            calm = change <= self.rule.rel_change * max(amplitude, self.floor)
            self._calm = self._calm + 1 if calm else 0
        self._previous = y
        if self._calm >= self.rule.periods:
            self.result = Periodic(amplitude, True, self.periods, t_end, float(y.mean()))
        return self.result

    def give_up(self, t_end: float) -> Periodic:
        """The verdict at the cap: the last period's amplitude, flagged not periodic."""
        if self.result is None:
            last = self._previous
            amplitude = math.nan if last is None else float(np.ptp(last))
            mean = math.nan if last is None else float(last.mean())
            self.result = Periodic(amplitude, False, self.periods, t_end, mean)
        return self.result


def period_bounds(t: np.ndarray, n: float, t0: float = 0.0) -> list[tuple[int, int]]:
    """Index ranges [i, j] (inclusive) of the whole periods in a sorted time grid."""
    tol = 1e-9 / n
    count = int(math.floor((t[-1] - t0) * n + 1e-9))
    bounds = []
    for k in range(count):
        i = int(np.searchsorted(t, t0 + k / n - tol))
        j = int(np.searchsorted(t, t0 + (k + 1) / n + tol)) - 1
        if j > i:
            bounds.append((i, j))
    return bounds


def period_amplitudes(t: np.ndarray, y: np.ndarray, n: float,
                      t0: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Peak to peak, mean and end time of every whole period of a sampled trace."""
    rows = [(np.ptp(y[i:j + 1]), np.mean(y[i:j + 1]), t[j]) for i, j in period_bounds(t, n, t0)]
    if not rows:
        return np.empty(0), np.empty(0), np.empty(0)
    amp, mean, end = (np.array(col) for col in zip(*rows, strict=True))
    return amp, mean, end


def periodic_amplitude(t: np.ndarray, y: np.ndarray, n: float, rule: RepeatRule,
                       *, floor: float = 0.0, earliest: float = 0.0,
                       t0: float = 0.0) -> Periodic:
    """The rule applied to a whole trace sampled alike in every period (periods beyond
    `rule.cap` are ignored)."""
    t, y = np.asarray(t), np.asarray(y)
    repeating = Repeating(rule, floor, earliest)
    last_end = t0
    for i, j in period_bounds(t, n, t0):
        if t[j] - t0 > rule.cap * (1 + 1e-12):
            break
        last_end = float(t[j])
        if repeating.add(y[i:j + 1], last_end) is not None:
            return repeating.result
    return repeating.give_up(last_end)
