"""Front arrival: after a pressure step into a nearly lossless line of
N = 64 segments, the closed end rises by less than 1 % of the step before 0.85 Lx/a and
by more than 50 % of it by 1.1 Lx/a. The step is 1 % of the rest pressure (a larger one
travels as a shock, faster than a). The same seen along the line in `pam profile`.
"""


import numpy as np
import pytest
from support.cli import assert_refused

from pam.acoustics.line_modes import wave_speed
from pam.cli import main
from pam.engine import params
from pam.studies.validation import LINES, REST_PRESSURE, lossless_line, step_response

BEFORE, BY = 0.85, 1.1  # in units of the travel time Lx/a
QUIET, RISEN = 0.01, 0.5  # fractions of the step


@pytest.mark.parametrize("capacitance", [1, 2])
@pytest.mark.parametrize("line", LINES)
def test_the_closed_end_waits_for_the_front(line, capacitance):
    r = step_response(line, 64, capacitance)
    assert np.abs(r.rise[r.tau < BEFORE]).max() < QUIET
    assert r.rise[r.tau <= BY][-1] > RISEN
    # behind the front the closed end holds twice the step (total reflection), about
    # which the non-dissipative scheme rings: its mean over 1.1..1.5 Lx/a, within 5 %
    after = (r.tau > BY) & (r.tau < 1.5)
    assert r.rise[after].mean() == pytest.approx(2.0, rel=0.05)


def test_the_check_can_fail():
    """Eight segments spread the front ahead of itself (the scheme's dispersion): the
    closed end moves by more than 1 % of the step before 0.85 Lx/a."""
    r = step_response("pipeline", 8)
    assert np.abs(r.rise[r.tau < BEFORE]).max() > QUIET


def test_pam_profile_shows_the_front_travel(tmp_path, capsys):
    """Every node of the line's far half stays quiet until 0.85 x/a and has risen by
    half the step by 1.1 x/a: the profile's positions and times are right."""
    values = lossless_line("pipeline", 64, p_supply=REST_PRESSURE * 1.01)
    a, length = wave_speed(params.full(values)), params.full(values)["L"]
    sets = [arg for name, v in values.items() for arg in ("--set", f"{name}={v!r}")]
    out = tmp_path / "prof"
    assert main(["profile", *sets, "--stop-time", f"{1.5 * length / a!r}", "--step", "2e-5",
                "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["profile.csv", "profile.png",
                                                     "profile_nodes.csv"]
    assert "wrote profile.csv" in capsys.readouterr().out
    rows = np.genfromtxt(out / "profile.csv", delimiter=",", names=True)
    nodes = np.genfromtxt(out / "profile_nodes.csv", delimiter=",", names=True)
    assert nodes.size == 65 + 1  # 64-segment pipeline, then the lumped bladder
    assert nodes["x_m"][64] == pytest.approx(length)
    t = rows["time"]
    for j in range(32, 65):
        x = nodes["x_m"][j]
        rise = (rows[f"pipeline_{j}"] - REST_PRESSURE) / (0.01 * REST_PRESSURE)
        assert np.abs(rise[t < BEFORE * x / a]).max() < QUIET, j
        assert rise[t <= BY * x / a][-1] > RISEN, j
    assert (out / "profile.png").stat().st_size > 20_000


@pytest.mark.parametrize("argv, message", [
    (["--set", "model=2", "--set", "N_0=4"], "N_0 = 4 is not accepted with model = 2"),
    (["--step", "0.1", "--stop-time", "0.01"], "--step 0.1 is longer than the span drawn"),
    (["--start-time", "0.2", "--stop-time", "0.1"], "--start-time 0.2 is not before"),
    (["--set", "N_L=0"], "N_L = 0 is not accepted"),
    (["--set", "G_from_mL=true"], "G_from_mL = true is not accepted"),
])
def test_pam_profile_rejects_bad_input(tmp_path, capsys, argv, message):
    assert_refused(["profile", *argv], message, tmp_path, capsys)
