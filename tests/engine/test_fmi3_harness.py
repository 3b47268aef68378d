"""The harness with pam3.fmu: `pam simulate --fmi 3` writes what `pam simulate` writes,
and the scan engines take pam3.fmu (engine fmu3) for the same numbers as the C core,
structural parameters included."""

from pathlib import Path

import numpy as np
import pytest

from pam.cli import main
from pam.engine import backends as steppers
from pam.studies import scan
from pam.studies.scans import Executor, Settings

SERIAL = Executor(workers=1, progress=False)


def read_csv(path: Path) -> np.ndarray:
    return np.genfromtxt(path, delimiter=",", names=True)


def test_pam_simulate_fmi_3_writes_what_fmi_2_writes(tmp_path):
    sets = ["--set", "N_L=6", "--set", "N_0=3", "--set", "waveform=2", "--stop-time", "0.1"]
    assert main(["simulate", *sets, "--out", str(tmp_path / "two")]) == 0
    assert main(["simulate", "--fmi", "3", *sets, "--out", str(tmp_path / "three")]) == 0
    two, three = (read_csv(tmp_path / d / "simulate.csv") for d in ("two", "three"))
    assert two.dtype.names == three.dtype.names == ("time", "p2", "F2", "pS")
    for name in two.dtype.names:
        np.testing.assert_allclose(three[name], two[name], rtol=1e-9, atol=0, err_msg=name)
    assert (tmp_path / "three" / "simulate.png").is_file()


def test_pam_simulate_refuses_another_fmi_version(tmp_path):
    assert main(["simulate", "--fmi", "1", "--out", str(tmp_path)]) == 2


@pytest.mark.parametrize("values", [{}, {"N_L": 5, "N_0": 2, "friction": 3, "model": 1}],
                         ids=["one-cell", "segmented"])
def test_fmu3_stepper_gives_the_core_s_numbers(values):
    t = np.linspace(0.0, 0.06, 61)
    runs = {}
    for engine in ("cffi", "fmu3"):
        run = steppers.stepper(engine, values, 1e-6)
        runs[engine] = run.advance(t, ("p2", "F2", "pS"))
        run.close()
    for name in ("p2", "F2", "pS"):
        np.testing.assert_allclose(runs["fmu3"][name], runs["cffi"][name], rtol=1e-9, atol=0)


def test_fmu3_engine_gives_the_cffi_numbers_in_a_scan():
    values = [60.0]
    base = {"waveform": 2, "N_L": 4, "N_0": 4}
    cffi = scan(base, "n", values, Settings(engine="cffi"), SERIAL).columns()
    fmu3 = scan(base, "n", values, Settings(engine="fmu3"), SERIAL).columns()
    for name in ("A1_Pa", "A2_Pa", "divergence_percent", "settled1_s", "settled2_s"):
        np.testing.assert_allclose(fmu3[name], cffi[name], rtol=1e-9, atol=0, err_msg=name)
