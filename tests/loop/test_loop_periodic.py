"""The closed loop's positioning point as a periodic orbit (pam.loop.periodic): the
orbit's numbers against long simulations of the same loop, a loop still ringing when
the default experiment ends, and the orbits that are not a plain positioning point
(an unstable orbit, hunting around the dead band) reported as such."""

import numpy as np
import pytest

from pam.loop import STOP_TIME, Task
from pam.loop.metrics import Positioning
from pam.loop.periodic import LoopChain, long_run, run_point, solve_chain

# Slow tier: about a minute of period integrations, converged lines at rtol 1e-8 among them.
pytestmark = pytest.mark.slow


def simulated(overrides: dict[str, float], seconds: float, rtol: float = 1e-8
              ) -> Positioning:
    """A run from rest: at the FMUs' default rtol 1e-6 a lumped bladder's vibration
    moves by 0.6 % between 4 and 8 s of the same run, at 1e-8 by 0.003 %."""
    return long_run(Task(overrides, seconds), rtol)


def agree(orbit: Positioning, run: Positioning) -> None:
    assert orbit.periodic and run.periodic
    assert orbit.vibration == pytest.approx(run.vibration, rel=5e-3)
    assert orbit.x_inf == pytest.approx(run.x_inf, abs=1e-6)
    assert orbit.duty_mean == pytest.approx(run.duty_mean, abs=1e-5)
    assert orbit.p2_ptp == pytest.approx(run.p2_ptp, rel=5e-3)


# frequencies where the vibration is above pam.loop.metrics' 1 um floor (at 125 Hz it is
# 40 nm, which neither regime resolves to 0.5 %)
@pytest.mark.parametrize("overrides", [{"n": 8.0}, {"n": 40.0}, {"n": 62.5},
                                       {"n": 40.0, "pam.model": 2},
                                       {"n": 20.0, "N_L": 8, "N_0": 8}])
def test_the_orbit_is_where_a_long_run_ends(overrides):
    orbit = run_point(Task(overrides))
    assert orbit.regime == "periodic" and orbit.multiplier < 1 and orbit.repeats == 1
    assert orbit.residual < 1e-2 and np.isnan(orbit.settling_time)
    agree(orbit, simulated(overrides, 8.0))


def test_the_fmus_default_tolerance_leaves_the_orbits_in_the_solvers_noise():
    # at rtol 1e-6 (the units' default, not the orbits') the shooting stops where the
    # integration noise lets it: its orbit's residual stays an order of magnitude above
    # the one at RTOL. Where in that noise it stops is chance (converged lines, 125 Hz,
    # five starts: vibration 0.25 to 1.0 % off a long run at 1e-6, 0.02 to 0.16 % at
    # 1e-8), the noise floor is not (residuals 0.9e-3 to 1.9e-3 against 0.4e-4 to 1.1e-4)
    chain = tuple(Task({"N_L": 32, "N_0": 32, "n": n}) for n in (109.89010989010988, 125.0))
    loose, tight = (solve_chain(LoopChain(chain, rtol=rtol))[-1] for rtol in (1e-6, 1e-8))
    run = simulated(dict(chain[-1].overrides), 6.0)
    assert abs(tight.vibration / run.vibration - 1) < 2e-3
    assert loose.residual > 5 * tight.residual


def test_a_chain_of_frequencies_gives_each_point_s_own_orbit():
    tasks = tuple(Task({"n": n}) for n in (20.0, 25.0, 31.25))
    chained = solve_chain(LoopChain(tasks))
    for task, point in zip(tasks, chained, strict=True):
        alone = run_point(task)
        assert point.vibration == pytest.approx(alone.vibration, rel=2e-3)
        assert point.x_inf == pytest.approx(alone.x_inf, abs=1e-6)


def test_a_loop_still_ringing_when_the_experiment_ends_has_its_orbit():
    # light damping: the load still rings at the default stop time, so the run's last
    # window is no positioning point; the orbit is, and a run four times as long ends on it
    ringing = {"n": 40.0, "c": 80.0}
    short = simulated(ringing, STOP_TIME, 1e-6)
    assert not short.periodic
    orbit = run_point(Task(ringing))
    assert 0.95 < orbit.multiplier < 1
    assert short.vibration > 5 * orbit.vibration
    agree(orbit, simulated(ringing, 4 * STOP_TIME))


def test_a_loop_without_a_stable_pwm_periodic_orbit_is_reported_as_such():
    # light damping: the PWM-periodic orbit is unstable and the load swings on a slower
    # cycle, which a long run shows too
    swinging = {"n": 40.0, "c": 20.0}
    orbit = run_point(Task(swinging))
    assert not orbit.periodic and orbit.note.startswith("unstable orbit")
    assert orbit.multiplier > 1
    run = simulated(swinging, 4 * STOP_TIME, 1e-6)
    assert not run.periodic and run.vibration > 100 * orbit.vibration


def test_a_stiff_loop_is_shot_from_a_longer_transient():
    # K_p = 40 still swings about its band after the first transient; from the retry's
    # the orbit is found, and it is where a long run ends
    stiff = {"n": 40.0, "K_p": 40.0}
    orbit = run_point(Task(stiff))
    agree(orbit, simulated(stiff, 4 * STOP_TIME))
