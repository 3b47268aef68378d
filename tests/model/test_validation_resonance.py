"""Lossless resonance: the eigenvalues of the analytic Jacobian of a
lossless closed-end line fed at imposed pressure, against acoustics.

Tolerance 1 % throughout. With N >= 16 the two lowest modes are (2j-1) a/(4 Lx); with
N = 1 (the paper's one-cell line) the only mode is sqrt(2) a/(2 pi Lx). a = sqrt(R T_S)
for capacitance 1 (isothermal), sqrt(k R T_S) for 2 (adiabatic). The test line and why
its other resistances are negligible: pam.studies.validation's docstring.
"""

import numpy as np
import pytest

from pam.acoustics.line_modes import one_cell, quarter_wave, wave_speed
from pam.engine import core, params
from pam.studies.validation import LINES, line_length, lossless_line, resonances

TOL = 0.01


def expected_modes(values, line):
    a, lx = wave_speed(params.full(values)), line_length(values, line)
    return np.array([quarter_wave(j, a, lx) for j in (1, 2)])


@pytest.mark.parametrize("segments", [16, 32, 64])
@pytest.mark.parametrize("capacitance", [1, 2])
@pytest.mark.parametrize("line", LINES)
def test_first_two_modes_are_quarter_waves(line, capacitance, segments):
    values = lossless_line(line, segments, capacitance)
    found = resonances(values, 2)
    np.testing.assert_allclose(found, expected_modes(values, line), rtol=TOL)


@pytest.mark.parametrize("capacitance", [1, 2])
@pytest.mark.parametrize("line", LINES)
def test_one_cell_mode(line, capacitance):
    values = lossless_line(line, 1, capacitance)
    found = resonances(values, 1)
    expected = one_cell(wave_speed(params.full(values)), line_length(values, line))
    assert found[0] == pytest.approx(expected, rel=TOL)
    # ... which is 10 % below the line's true first mode
    assert found[0] / expected_modes(values, line)[0] == pytest.approx(2 * np.sqrt(2) / np.pi,
                                                                       rel=TOL)


def test_the_check_can_fail():
    """The tolerance is tight enough to see a coarse line, a one-cell line and a
    wrong wave speed."""
    coarse = lossless_line("pipeline", 4)
    assert not np.allclose(resonances(coarse, 2), expected_modes(coarse, "pipeline"),
                           rtol=TOL, atol=0)
    single = lossless_line("pipeline", 1)
    assert resonances(single, 1)[0] < (1 - TOL) * expected_modes(single, "pipeline")[0]
    iso, adiabatic = lossless_line("bladder", 32, 1), lossless_line("bladder", 32, 2)
    assert not np.allclose(resonances(iso, 2), expected_modes(adiabatic, "bladder"),
                           rtol=TOL, atol=0)


def test_resonances_need_an_equilibrium():
    """Away from rest the linearisation has no meaning as a set of resonances."""
    with pytest.raises(ValueError, match="equilibrium"):
        resonances(lossless_line("pipeline", 8, p_init=1e5))


def test_the_feed_is_nearly_an_imposed_pressure():
    """The justification of the test line, measured: its modes are damped by less than
    2e-4 of their frequency (lossless line, transparent feed, closed end)."""
    values = lossless_line("bladder", 32)
    _, _, jac = core.linearise(values, 0.0)
    lam = np.linalg.eigvals(jac)
    low = lam[(lam.imag > 0) & (lam.imag < 2 * np.pi * 500)]
    assert low.size >= 2
    assert np.all(np.abs(low.real) < 2e-4 * low.imag)
