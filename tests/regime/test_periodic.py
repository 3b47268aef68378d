"""The periodic regime (Newton shooting on the core's period map) against runs simulated
to 10 s, the invariants it solves in, and where the simulated rule stops too early."""

import numpy as np
import pytest

from pam.engine import core, params
from pam.model import PAPER_CASES, reference
from pam.regime import Settings, find, last_period, reduction, start_time
from pam.regime.core_map import CoreMap
from pam.studies import model_pair

PERIODIC = Settings(regime="periodic")


def _state_at(values, t):
    with core.Run(values) as run:
        run.advance(np.array([t]))
        y, _ = run.state()
        pipeline, bladder = run.profile()
    return y, pipeline, bladder


@pytest.mark.parametrize("model", [1, 2])
def test_the_invariants_found_are_the_line_masses(model):
    """Found from the core's Jacobian, they are the formulas of docs/model.md, sections
    5 and 6: the masses are restored from the pressures."""
    values = params.full({"model": model, "waveform": 2})
    red = reduction(values, start_time(values))
    y, pipeline, bladder = _state_at(values, 0.3)
    masses = [6, 7] if model == 1 else [4, 5]
    assert list(red.drop) == masses
    restored = red.restore(red.reduce(y))
    np.testing.assert_allclose(restored, y, rtol=1e-10)
    line = reference.line_mass(pipeline, values["L"], values["D_L"], values)
    assert restored[masses[0]] == pytest.approx(line, rel=1e-9)
    held = (reference.line_mass(bladder, values["L0"], values["D0"], values) if model == 1
            else reference.lumped_bladder_mass(bladder[0], values))
    assert restored[masses[1]] == pytest.approx(held, rel=1e-9)


def test_the_counter_of_segmented_lines_is_restored_from_the_masses():
    values = params.full({"N_L": 4, "N_0": 3})
    red = reduction(values, start_time(values))
    assert list(red.drop) == [0]  # m_in, nothing depends on it
    y, pipeline, bladder = _state_at(values, 0.2)
    restored = red.restore(red.reduce(y))
    start = (reference.line_mass(np.full(5, values["p_init"]), values["L"], values["D_L"],
                                 values)
             + reference.line_mass(np.full(4, values["p_init"]), values["L0"], values["D0"],
                                   values))
    delivered = (reference.line_mass(pipeline, values["L"], values["D_L"], values)
                 + reference.line_mass(bladder, values["L0"], values["D0"], values) - start)
    assert restored[0] == pytest.approx(y[0], rel=1e-8)
    assert restored[0] == pytest.approx(delivered, rel=1e-8)


def test_a_choked_supply_is_no_invariant():
    """With the ISO 6358 orifices choked at the probe (5 bar against p_init), m_in's rate
    depends on no state, so its Jacobian row is zero as an invariant's is; the state
    is large enough (> 100 components) that one probe is all the search takes. Only the
    delivered-mass invariant may be found, and m_in must come back from the masses (the
    old search took m_in as constant as well and restored a pressure of -7.7 MPa)."""
    values = params.full({"N_L": 32, "N_0": 32, "waveform": 1, "orifice_S": 2,
                          "orifice_1": 2, "b_S": 0.3, "b_1": 0.3})
    red = reduction(values, start_time(values))
    assert values["N_L"] * 2 > 50 and red.drop.size == 1
    y, pipeline, bladder = _state_at(values, 0.2)
    restored = red.restore(red.reduce(y))
    np.testing.assert_allclose(restored, y, rtol=1e-8, atol=1e-12)


def _agree(overrides, settings=PERIODIC, rel=0.005):
    shot = find(overrides, settings)
    long = last_period(overrides, settings)
    assert shot.periodic and shot.regime == "periodic" and shot.note == ""
    assert shot.amplitude == pytest.approx(long.amplitude, rel=rel)
    assert 0 < shot.multiplier < 1 and len(shot.multipliers) >= 1
    assert shot.residual < 1e-2  # 1e5 Pa, 1 m/s: the velocities' noise dominates it
    return shot, long


@pytest.mark.parametrize("case", sorted(PAPER_CASES))
def test_paper_cases_agree_with_ten_second_runs(case):
    for side in model_pair(PAPER_CASES[case]):
        _agree(side)


@pytest.mark.parametrize("overrides", [
    {"n": 40}, {"n": 150}, {"n": 150, "model": 2}, {"n": 15, "model": 2},
    {"n": 60, "duty": 0.3}, {"n": 45, "N_L": 4, "N_0": 4},
    {"n": 45, "model": 2, "N_L": 8}, {"n": 40, "friction": 2, "capacitance": 2},
])
def test_orbits_agree_with_ten_second_runs(overrides):
    shot, _ = _agree(overrides)
    # the reported period is the orbit's first, from the first period start after the
    # start-up fronts
    assert shot.repeats == 1 and shot.time == pytest.approx(
        start_time(params.full(overrides)) + 1 / params.full(overrides)["n"])


def test_a_valve_with_switching_times_carries_its_opening():
    overrides = {"n": 80, "t_open": 0.004, "t_close": 0.006}
    values = params.full(overrides)
    cmap = CoreMap(values, 1e-6, start_time(values))
    try:
        assert cmap.switching and cmap.scale.size == cmap.red.keep.size + 1
    finally:
        cmap.close()
    _agree(overrides)


def test_the_simulated_rule_stops_early_on_a_slow_fill_and_shooting_does_not():
    """A narrow supply orifice (d = 4 mm) fills the bladder slowly (largest multiplier
    0.94 per period), near Model 1's resonance, where the amplitude follows the mean
    pressure: every sample of a period repeats the one before within 0.5 % of the peak
    to peak long before the mean has settled, and the simulated rule reports an
    amplitude 0.9 % low and a mean 6 % of the amplitude low. The orbit is the 10 s
    run's."""
    overrides = {"d": 0.004, "n": 45}
    simulated = find(overrides, Settings())
    long = last_period(overrides, Settings())
    assert simulated.periodic and long.periodic and long.residual < 1e-4
    assert simulated.amplitude < 0.992 * long.amplitude
    assert simulated.mean < long.mean - 0.05 * long.amplitude
    shot = find(overrides, PERIODIC)
    assert shot.periodic
    assert shot.amplitude == pytest.approx(long.amplitude, rel=2e-4)
    assert shot.mean == pytest.approx(long.mean, abs=1e-3 * long.amplitude)
    assert 0.9 < shot.multiplier < 0.97


def test_the_fmu_engine_is_refused_for_shooting(tmp_path, capsys):
    from pam.cli import main

    assert main(["compare", "--regime", "periodic", "--engine", "fmu",
                 "--out", str(tmp_path / "out")]) == 2
    assert "--regime periodic needs --engine cffi" in capsys.readouterr().err


def test_a_point_without_an_orbit_hands_on_the_last_orbit_found(monkeypatch):
    """Along a chain, the point after a failure starts from the orbit before it, not
    cold: with the wall's heat memory one failed cold start would otherwise make every
    later point cold, and fail alike (measured at 85-100 Hz, level (c))."""
    from types import SimpleNamespace

    from pam.regime import periodic

    keep = np.arange(3)

    def solved(converged: bool) -> SimpleNamespace:
        orbit = SimpleNamespace(converged=converged, periods=1, z=np.zeros(3), memory=None)
        result = SimpleNamespace(periodic=converged)
        return SimpleNamespace(orbit=orbit, result=result,
                               map=SimpleNamespace(red=SimpleNamespace(keep=keep),
                                                   switching=False, close=lambda: None))

    outcomes = iter([True, False, True, True])
    handed: list[object] = []
    made: list[object] = []

    def fake_solve(values, settings, previous=None, red=None, guess=None):
        handed.append(previous)
        made.append(solved(next(outcomes)))
        return made[-1]

    monkeypatch.setattr(periodic, "solve", fake_solve)
    periodic.solve_chain([{"n": n} for n in (10.0, 11.0, 12.0, 13.0)], Settings())
    assert handed == [None, made[0], made[0], made[2]]
