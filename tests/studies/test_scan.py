"""Scans: the same numbers as `pam compare`, on every executor and on both engines."""

from pathlib import Path

import numpy as np
import pytest
from distributed import LocalCluster

from pam.cli import main
from pam.studies import model_pair, scan
from pam.studies.scans import Executor, Settings

SERIAL = Executor(workers=1, progress=False)


def read_csv(path: Path) -> np.ndarray:
    return np.genfromtxt(path, delimiter=",", names=True)


def columns(result) -> dict[str, np.ndarray]:
    return result.columns()


@pytest.mark.parametrize("sets", [[], ["--set", "waveform=2", "--set", "L=1"]])
def test_scan_divergence_equals_compare_at_that_frequency(tmp_path, sets, capsys):
    assert main(["scan", "--from", "30", "--to", "50", "--points", "3", "--workers", "1",
                 "--no-progress", "--out", str(tmp_path / "scan"), *sets]) == 0
    assert main(["compare", "--set", "n=40", "--out", str(tmp_path / "compare"), *sets]) == 0
    rows = read_csv(tmp_path / "scan" / "scan.csv")
    at40 = rows[np.flatnonzero(rows["n"] == 40.0)[0]]
    summary = read_csv(tmp_path / "compare" / "compare_summary.csv")
    for name in ("A1", "A2", "divergence_percent"):
        scanned = at40[name if name == "divergence_percent" else f"{name}_Pa"]
        assert scanned == pytest.approx(float(summary[name]), rel=1e-9, abs=0)
    # and the divergence is not a trivial number that any run would give
    assert abs(float(summary["divergence_percent"])) > 1.0
    printed = capsys.readouterr().out
    assert f"{float(summary['divergence_percent']):+.3f} %" in printed


@pytest.mark.slow
def test_dask_cluster_gives_the_numbers_of_the_local_executor(tmp_path):
    values = [20.0, 45.0, 110.0]
    local = scan({"L0": 1.5}, "n", values, Settings(), SERIAL)
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster:
        remote = scan({"L0": 1.5}, "n", values, Settings(),
                      Executor(dask=cluster.scheduler_address, progress=False))
        # the CLI path too, through --dask
        assert main(["scan", "--from", "20", "--to", "110", "--points", "3", "--dask",
                     cluster.scheduler_address, "--no-progress", "--set", "L0=1.5",
                     "--out", str(tmp_path / "dask")]) == 0
    for name, col in columns(local).items():
        np.testing.assert_array_equal(columns(remote)[name], col, err_msg=name)
    rows = read_csv(tmp_path / "dask" / "scan.csv")
    np.testing.assert_array_equal(rows["n"], [20.0, 65.0, 110.0])
    assert rows["divergence_percent"][0] == columns(local)["divergence_percent"][0]
    assert rows["divergence_percent"][2] == columns(local)["divergence_percent"][2]


def test_process_pool_gives_the_serial_numbers():
    values = [15.0, 35.0, 60.0, 150.0]
    serial = columns(scan({}, "n", values, Settings(), SERIAL))
    pooled = columns(scan({}, "n", values, Settings(), Executor(workers=2, progress=False)))
    for name, col in serial.items():
        np.testing.assert_array_equal(pooled[name], col, err_msg=name)


def test_fmu_engine_gives_the_cffi_numbers():
    values = [60.0]
    cffi = columns(scan({"waveform": 2}, "n", values, Settings(engine="cffi"), SERIAL))
    fmu = columns(scan({"waveform": 2}, "n", values, Settings(engine="fmu"), SERIAL))
    for name in ("A1_Pa", "A2_Pa", "divergence_percent", "settled1_s", "settled2_s"):
        np.testing.assert_allclose(fmu[name], cffi[name], rtol=1e-9, atol=0, err_msg=name)


def test_scan_of_another_parameter_and_its_report(tmp_path, capsys):
    assert main(["scan", "--param", "L0", "--from", "0.5", "--to", "2", "--points", "4",
                 "--workers", "1", "--no-progress", "--target", "1.2",
                 "--out", str(tmp_path)]) == 0
    rows = read_csv(tmp_path / "scan.csv")
    np.testing.assert_allclose(rows["L0"], [0.5, 1.0, 1.5, 2.0])
    out = capsys.readouterr().out
    # at n = 40 Hz the divergence grows with the bladder length (fig. 4a against 4b)
    assert rows["divergence_percent"][-1] > rows["divergence_percent"][0]
    bad = rows["L0"][rows["undesirable"] == 1]
    assert "undesirable bands:" in out and "nearest acceptable to 1.2" in out
    if bad.size:
        assert f"{bad[-1]:.4g}" in out.split("undesirable bands:")[1]


def test_model_pair_keeps_model_2_lumped():
    a, b = model_pair({"N_0": 4.0, "N_L": 3.0, "L0": 1.0})
    assert a == {"N_0": 4.0, "N_L": 3.0, "L0": 1.0, "model": 1.0}
    assert b == {"N_0": 1.0, "N_L": 3.0, "L0": 1.0, "model": 2.0}
