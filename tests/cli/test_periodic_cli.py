"""`--regime periodic` through the subcommands and the executors: what is written and
printed, and that every executor gives the same numbers."""

from pathlib import Path

import numpy as np
import pytest
from distributed import LocalCluster

from pam.cli import main
from pam.studies import scan
from pam.studies.scans import Executor, Settings

PERIODIC = Settings(regime="periodic")


def read_csv(path: Path) -> np.ndarray:
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


def test_scan_records_the_regime_residuals_and_multipliers(tmp_path, capsys):
    out = tmp_path / "scan"
    assert main(["scan", "--regime", "periodic", "--from", "30", "--to", "50", "--points",
                 "3", "--workers", "1", "--no-progress", "--out", str(out)]) == 0
    rows = read_csv(out / "scan.csv")
    assert list(rows["regime"]) == ["periodic"] * 3
    for side in ("1", "2"):
        assert np.all(rows[f"residual{side}"] < 1e-2)
        assert np.all((rows[f"multiplier{side}"] > 0) & (rows[f"multiplier{side}"] < 1))
        assert np.all(rows[f"repeats{side}"] == 1)
    printed = capsys.readouterr().out
    assert "regime periodic" in printed and "largest |Floquet multiplier|" in printed
    # the simulated regime's table has the same columns, empty where it knows nothing
    assert main(["scan", "--from", "30", "--to", "50", "--points", "3", "--workers", "1",
                 "--no-progress", "--out", str(tmp_path / "sim")]) == 0
    sim = read_csv(tmp_path / "sim" / "scan.csv")
    assert sim.dtype.names == rows.dtype.names
    assert list(sim["regime"]) == ["simulate"] * 3 and np.all(np.isnan(sim["residual1"]))
    # the same verdicts, amplitudes within the simulated rule's own 0.5 %
    np.testing.assert_array_equal(sim["undesirable"], rows["undesirable"])
    np.testing.assert_allclose(rows["A1_Pa"], sim["A1_Pa"], rtol=5e-3)


def test_every_executor_gives_the_same_orbits():
    values = [20.0, 45.0, 110.0, 111.0]  # chains: one configuration after the other
    serial = scan({"L0": 1.5}, "n", values, PERIODIC, Executor(1, progress=False)).columns()
    pooled = scan({"L0": 1.5}, "n", values, PERIODIC, Executor(2, progress=False)).columns()
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster:
        remote = scan({"L0": 1.5}, "n", values, PERIODIC,
                      Executor(dask=cluster.scheduler_address, progress=False)).columns()
    for name, col in serial.items():
        np.testing.assert_array_equal(pooled[name], col, err_msg=name)
        np.testing.assert_array_equal(remote[name], col, err_msg=name)


def test_compare_draws_the_orbits_and_reports_them(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", "--regime", "periodic", "--set", "waveform=2", "--out",
                 str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.count("periodic orbit, residual") == 2
    summary = read_csv(out / "compare_summary.csv")
    assert str(summary["regime"]) == "periodic" and float(summary["multiplier1"]) < 1
    traces = read_csv(out / "compare.csv")
    # three periods of 40 Hz from the first period start after the fronts (25 ms)
    assert traces["time"][0] == pytest.approx(0.025)
    assert traces["time"][-1] == pytest.approx(0.1)
    one = traces["time"] <= 0.05 + 1e-9  # the orbit's first period: the amplitude
    assert np.ptp(traces["p2_model1"][one]) == pytest.approx(float(summary["A1"]), rel=1e-9)
    assert (out / "compare.png").stat().st_size > 10_000


def test_map_and_convergence_take_the_periodic_regime(tmp_path, capsys):
    assert main(["map", "--regime", "periodic", "--x", "n:20:80:3", "--y", "L0:1:2:2",
                 "--workers", "1", "--no-progress", "--out", str(tmp_path / "map")]) == 0
    rows = read_csv(tmp_path / "map" / "map.csv")
    assert rows.size == 6 and np.all(rows["multiplier1"] < 1)
    assert main(["convergence", "--regime", "periodic", "--case", "fig4a", "--n-list",
                 "1,2", "--out", str(tmp_path / "conv")]) == 0
    conv = read_csv(tmp_path / "conv" / "convergence.csv")
    assert list(conv["regime"]) == ["periodic"] * 2 and np.all(conv["residual"] < 1e-2)
    assert "regime periodic" in capsys.readouterr().out
