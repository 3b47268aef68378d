"""`pam bergh-tijdeman`: the core's small-signal response of a tube ending in a volume
against Bergh and Tijdeman's, end to end, and the rejection of bad input.

The geometry of the tests is a narrow tube (L = 1 m, D = 1.5 mm, Vv/Vt = 0.15 at 1 bar:
three resonances below 400 Hz, shear wave numbers 3.7 to 8.9), on N_L = 32 to keep the
runs short; docs/validation.md, section 10 has the converged study.
"""

import numpy as np
import pytest
from support.cli import assert_refused

from pam.cli import main

TUBE = ["--set", "L=1", "--set", "D_L=0.0015", "--set", "p_init=1e5", "--set", "N_L=32",
        "--volume-ratio", "0.15", "--points", "300"]


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def run(tmp_path, capsys, *extra):
    out = tmp_path / "bt"
    assert main(["bergh-tijdeman", *TUBE, *extra, "--out", str(out)]) == 0
    return out, capsys.readouterr().out


def test_unsteady_friction_and_wall_heat_reproduce_the_formula(tmp_path, capsys):
    out, printed = run(tmp_path, capsys)
    rows = read_csv(out / "bergh_tijdeman.csv")
    assert rows.size == 300
    np.testing.assert_allclose(rows["amplitude_error"],
                               rows["core_abs"] / rows["reference_abs"] - 1, rtol=1e-12)
    assert rows["freq_Hz"][-1] == pytest.approx(1.1 * 384.5, rel=2e-3)  # 1.1 x lossless f3
    peaks = read_csv(out / "bergh_tijdeman_peaks.csv")
    assert peaks.size == 3
    # the first resonance of this tube is near 57.8 Hz, damped below the lossless 74.7
    assert peaks["f_ref_Hz"][0] == pytest.approx(57.79, abs=0.05)
    # N = 32: within 1 % at each resonance, both ways
    assert np.all(np.abs(peaks["amplitude_error"]) < 0.01)
    assert np.all(np.abs(peaks["frequency_error"]) < 0.01)
    assert np.sqrt(np.mean(rows["amplitude_error"] ** 2)) < 0.015
    assert "reference: exact" in printed and "rms" in printed
    assert (out / "bergh_tijdeman.png").stat().st_size > 10_000


def test_quasi_steady_options_miss_the_formula(tmp_path, capsys):
    """Reynolds friction with an isothermal gas: far from the exact physics, yet the
    formula with the model's own physics (--reference model) is met to the grid's
    error, so the comparison can tell the physics from the discretisation."""
    out, _ = run(tmp_path, capsys, "--set", "friction=2", "--set", "capacitance=1")
    exact = read_csv(out / "bergh_tijdeman_peaks.csv")
    # measured: +10, +73, +128 % in amplitude, +4.5, -2.0, -4.8 % in frequency
    assert np.all(exact["amplitude_error"] > 0.05)
    assert np.max(np.abs(exact["frequency_error"])) > 0.03
    out, printed = run(tmp_path, capsys, "--set", "friction=2", "--set", "capacitance=1",
                       "--reference", "model")
    own = read_csv(out / "bergh_tijdeman_peaks.csv")
    assert np.all(np.abs(own["frequency_error"]) < 0.005)
    assert np.all(np.abs(own["amplitude_error"]) < 0.01)
    assert "reference: model" in printed


@pytest.mark.slow
def test_time_domain_check_through_the_fmu(tmp_path, capsys):
    out, printed = run(tmp_path, capsys, "--check", "30,57.8", "--rtol", "1e-8")
    check = read_csv(out / "bergh_tijdeman_check.csv")
    assert check.size == 2 and np.all(check["settled"] == 1)
    np.testing.assert_allclose(check["time_abs"], check["small_signal_abs"], rtol=1e-3)
    np.testing.assert_allclose(check["time_phase_deg"], check["small_signal_phase_deg"],
                               atol=0.1)
    assert "time domain at 57.8 Hz (fmu" in printed


def test_a_wide_band_of_its_own(tmp_path, capsys):
    out, _ = run(tmp_path, capsys, "--from", "10", "--to", "100")
    rows = read_csv(out / "bergh_tijdeman.csv")
    assert rows["freq_Hz"][0] == 10 and rows["freq_Hz"][-1] == 100
    assert read_csv(out / "bergh_tijdeman_peaks.csv").size == 1


BAD = [
    (["--set", "model=1"], "--set model: fixed by this command"),
    (["--set", "L0=1"], "--set L0: fixed by this command"),
    (["--set", "N_L=1"], "needs a segmented line, N_L >= 2"),
    (["--set", "foo=1"], "unknown parameter 'foo'"),
    (["--set", "D_L=-1"], "D_L = -1 is not accepted"),
    (["--volume", "-1"], "'-1' is not a positive number"),
    (["--volume", "1e-6", "--volume-ratio", "2"], "not allowed with argument"),
    (["--from", "100", "--to", "10"], "the band is empty"),
    (["--points", "1"], "--points 1: give at least 2"),
    (["--check", "abc"], "'abc' in 'abc' is not a number"),
    (["--check", "50,-3"], "is not a positive frequency"),
    (["--check", "50", "--delta", "2e5"], "--delta: delta 200000 Pa is not in (0, p_init"),
    (["--reference", "model"], "--reference model: the model's own physics"),
    (["--engine", "spice"], "invalid choice: 'spice'"),
    (["--rtol", "2"], "--rtol 2: must be below 1"),
]


@pytest.mark.parametrize(("args", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    assert_refused(["bergh-tijdeman", *args], message, tmp_path, capsys)
