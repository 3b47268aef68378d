"""What a closed-loop run of the load is judged by: the positioning point, the steady
error, the settling time and the vibration there. Works on sampled traces; it holds no
formula of the model and does not know which runner made the trace.

Definitions (t0 the start of the run, n the PWM frequency, periods [t0 + k/n, t0 +
(k+1)/n] as pam.criteria cuts them; x the load position):

- positioning window: the whole PWM periods inside the last `window` seconds of the
  run (at least the last one);
- positioning point x_inf: the mean of the samples of x in the window;
- steady error: x_target - x_inf;
- vibration: the peak to peak (max - min) of x over the window's samples;
- settling time: the end of the first period from which on every period's mean of x is
  within `settle_fraction` (default 2 %) of the step |x_inf - x(t0)| of x_inf, counted
  from t0; NaN unless that is at least `window` seconds before the run ends (a load
  that arrives as the run stops has not been seen to stay). Period means, not
  samples: the PWM ripple must not decide whether the load has arrived, the
  vibration measures it;
- periodic: the run's last `RULE.periods` whole periods each repeat the one before
  sample by sample as pam.criteria.RepeatRule says (the positioning point is a
  PWM-periodic regime, not a slower hunting cycle around the band), with `floor` as
  the smallest peak to peak a change is measured against. The last periods of the
  run, not of the window, which at low n holds fewer than the rule needs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

from pam.criteria import Repeating, RepeatRule, period_bounds

WINDOW = 0.25  # s: the positioning window
SETTLE_FRACTION = 0.02
FLOOR = 1e-6  # m: a peak to peak below this is flat (solver noise on x is far smaller)
RULE = RepeatRule()


@dataclass(frozen=True)
class Positioning:
    """The numbers of one closed-loop run (SI units)."""

    x_inf: float  # m
    steady_error: float  # m
    vibration: float  # m, peak to peak
    settling_time: float  # s, NaN if not settled
    periodic: bool  # the last periods repeat one another
    duty_mean: float  # in the window
    p2_mean: float  # Pa
    p2_ptp: float  # Pa
    force_mean: float  # N
    force_ptp: float  # N
    kappa_ptp: float  # the contraction's swing, peak to peak
    window_start: float  # s
    # how the positioning point was reached, and what shooting knows of it (as
    # pam.criteria.Periodic records it): the residual of the period map (scaled as
    # pam.loop.period_map states), the largest Floquet multiplier's modulus, the
    # periods after which the response repeats, and why it is flagged
    regime: str = "simulate"
    residual: float = math.nan
    multiplier: float = math.nan
    repeats: int = 1
    note: str = ""

    def row(self) -> dict[str, float | str]:
        """The numbers and the regime's name, for a CSV row (the note is prose)."""
        return {name: value if isinstance(value, str) else float(value)
                for name, value in asdict(self).items() if name != "note"}


def window_bounds(t: np.ndarray, n: float, window: float = WINDOW,
                  t0: float = 0.0) -> list[tuple[int, int]]:
    """Index ranges of the whole periods inside the last `window` seconds."""
    bounds = period_bounds(t, n, t0)
    if not bounds:
        raise ValueError(f"the run ({t[-1] - t0:g} s) holds no whole PWM period at "
                         f"n = {n:g} Hz")
    last = float(t[bounds[-1][1]])
    inside = [b for b in bounds if t[b[0]] >= last - window - 1e-9 / n]
    return inside or bounds[-1:]


def settling_time(t: np.ndarray, x: np.ndarray, n: float, x_inf: float,
                  fraction: float = SETTLE_FRACTION, t0: float = 0.0,
                  hold: float = WINDOW) -> float:
    """The end of the first period from which on every period mean stays within
    fraction*|x_inf - x(t0)| of x_inf (module docstring); NaN unless the load then
    stays there for at least `hold` seconds before the run ends."""
    bounds = period_bounds(t, n, t0)
    means = np.array([x[i:j + 1].mean() for i, j in bounds])
    ends = np.array([t[j] for _, j in bounds])
    if ends.size == 0:
        return math.nan
    tolerance = fraction * abs(x_inf - x[0])
    outside = np.flatnonzero(np.abs(means - x_inf) > tolerance)
    settled = ends[0] if outside.size == 0 else (
        ends[outside[-1] + 1] if outside[-1] < means.size - 1 else math.inf)
    return float(settled - t0) if settled <= ends[-1] - hold + 1e-9 / n else math.nan


def periodic(t: np.ndarray, x: np.ndarray, n: float, rule: RepeatRule = RULE,
             floor: float = FLOOR, t0: float = 0.0) -> bool:
    """The rule applied to the run's last rule.periods + 1 periods (module docstring)."""
    bounds = period_bounds(t, n, t0)[-(rule.periods + 1):]
    repeating = Repeating(rule, floor)
    sizes = {j - i for i, j in bounds}
    if len(sizes) != 1:  # a grid that does not fit the period: compare on equal lengths
        size = min(sizes)
        bounds = [(i, i + size) for i, _ in bounds]
    for i, j in bounds:
        if repeating.add(x[i:j + 1], float(t[j])) is not None:
            return True
    return False


def positioning(trace: Mapping[str, np.ndarray], n: float, x_target: float,
                window: float = WINDOW, t0: float = 0.0) -> Positioning:
    """The numbers of one run from its trace: 'time', 'x', 'duty', 'p2', 'F', 'kappa'."""
    t, x = np.asarray(trace["time"], float), np.asarray(trace["x"], float)
    bounds = window_bounds(t, n, window, t0)
    first, last = bounds[0][0], bounds[-1][1]
    keep = slice(first, last + 1)

    def mean(name: str) -> float:
        return float(np.mean(trace[name][keep]))

    def ptp(name: str) -> float:
        return float(np.ptp(trace[name][keep]))

    x_inf = mean("x")
    return Positioning(
        x_inf=x_inf, steady_error=x_target - x_inf, vibration=ptp("x"),
        settling_time=settling_time(t, x, n, x_inf, t0=t0),
        periodic=periodic(t, x, n, t0=t0), duty_mean=mean("duty"),
        p2_mean=mean("p2"), p2_ptp=ptp("p2"), force_mean=mean("F"), force_ptp=ptp("F"),
        kappa_ptp=ptp("kappa"), window_start=float(t[first]))
