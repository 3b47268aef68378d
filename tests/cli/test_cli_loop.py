"""`pam loop` and `pam loop-scan` end to end, the rejection of bad input in one line,
and the closed loop's modules in the harness's layers."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy.util import read_csv
from support.cli import assert_refused
from support.installed import install_copy

from pam.cli import COMMANDS, main

# Slow tier (each closed-loop run co-simulates three FMUs, some in a child process).
pytestmark = pytest.mark.slow

QUICK = ["--stop-time", "0.5", "--step", "1e-3"]  # 500 communication steps


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


@pytest.mark.parametrize("command", ["loop", "loop-scan"])
def test_the_subcommands_are_there_with_their_definitions(command, capsys):
    assert command in [c.NAME for c in COMMANDS]
    with pytest.raises(SystemExit) as exit_:
        main([command, "--help"])
    assert exit_.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--set NAME=VALUE" in text and "--out DIR" in text
    assert "a whole number of steps" in text
    if command == "loop":
        for words in ("the positioning point x_inf, the mean of x over the whole PWM "
                      "periods of the last 0.25 s", "the steady error x_target - x_inf",
                      "the vibration, the peak to peak of x over that window",
                      "every period's mean of x is within 2 % of the step"):
            assert words in text
    else:
        assert "N_L = N_0 = 1" in text and "N_L = N_0 = 32" in text


def test_loop_writes_the_trace_the_summary_and_the_plot(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["loop", "--target", "0.15", *QUICK, "--out", str(out)]) == 0
    assert leftovers(out) == ["loop.csv", "loop.png", "loop.ssd", "loop_summary.csv"]
    trace = read_csv(str(out / "loop.csv"))
    assert trace.dtype.names == ("time", "x", "duty", "p2", "F", "kappa", "v")
    assert trace.size == 501 and trace["time"][-1] == pytest.approx(0.5)
    assert trace["x"].max() > 0.03  # it lifted the load
    assert np.all((trace["duty"] >= 0) & (trace["duty"] <= 1))
    assert np.all((trace["p2"] > 0.9e5) & (trace["p2"] < 5e5))
    summary = np.genfromtxt(out / "loop_summary.csv", delimiter=",", names=True)
    window = trace["time"] >= summary["window_start"] - 1e-12
    assert summary["x_inf"] == pytest.approx(trace["x"][window].mean())
    assert summary["vibration"] == pytest.approx(np.ptp(trace["x"][window]))
    assert summary["steady_error"] == pytest.approx(0.15 - summary["x_inf"])
    assert "x_target" in (out / "loop.ssd").read_text()
    assert (out / "loop.png").stat().st_size > 20_000
    printed = capsys.readouterr().out
    assert "target 150.00 mm: positioning point" in printed and "wrote loop.csv" in printed


@pytest.mark.parametrize("runner", ["libcosim", "fmpy-ssp"])
def test_every_runner_gives_the_containers_trajectory(tmp_path, runner):
    traces = {}
    for name in ("container", runner):
        assert main(["loop", "--runner", name, *QUICK, "--out", str(tmp_path / name)]) == 0
        traces[name] = read_csv(str(tmp_path / name / "loop.csv"))
    # the tolerance of tests/loop/test_loop_runners.py across clocks
    assert np.abs(traces["container"]["x"] - traces[runner]["x"]).max() < 2e-6


@pytest.mark.slow
def test_loop_scan_puts_the_vibration_beside_the_paper_algorithm(tmp_path, capsys):
    out = tmp_path / "scan"
    # one frequency, a short run: the plumbing, not the finding (docs/closed-loop.md)
    assert main(["loop-scan", "--from", "100", "--to", "100", "--points", "1", *QUICK,
                 "--workers", "1", "--no-progress", "--out", str(out)]) == 0
    assert leftovers(out) == ["loop_scan.csv", "loop_scan.png"]
    rows = np.atleast_1d(np.genfromtxt(out / "loop_scan.csv", delimiter=",", names=True))
    np.testing.assert_allclose(rows["n"], [100.0])
    for line in ("one_cell", "converged"):
        v1, v2 = rows[f"{line}_m1_vibration"], rows[f"{line}_m2_vibration"]
        assert np.all((v1 > 0) & (v2 > 0))
        np.testing.assert_allclose(rows[f"{line}_vibration_divergence_percent"],
                                   100 * (v1 - v2) / v2)
        assert np.all(np.isfinite(rows[f"{line}_divergence_percent"]))
        assert np.all(rows[f"{line}_A1_Pa"] > 0)
        # the loop holds about half duty, and the paper's algorithm ran at that duty
        duty = rows[f"{line}_m1_duty_mean"]
        assert np.all((duty > 0.2) & (duty < 0.9))
    # Model 2 in the loop is another run than Model 1 (pam.model reached pam.fmu)
    assert np.all(rows["one_cell_m1_p2_ptp"] != rows["one_cell_m2_p2_ptp"])
    printed = capsys.readouterr().out
    assert "one-cell: undesirable bands" in printed and "converged:" in printed
    assert "x 4 configurations" in printed
    assert (out / "loop_scan.png").stat().st_size > 20_000


BAD = [
    (["loop", "--set", "foo=1"], "unknown loop parameter 'foo'"),
    (["loop", "--set", "n"], "expected NAME=VALUE"),
    (["loop", "--set", "n=abc"], "'abc' is not a number"),
    (["loop", "--set", "n=30"], "a PWM period is 333.333 steps"),
    (["loop", "--set", "controller.n=50"], "set by the loop parameter n"),
    (["loop", "--runner", "libcosim", "--set", "pam.model=2"],
     "pam.model is of type Enumeration: the libcosim runner sets only Real, Integer"),
    (["loop", "--set", "pam.G_from_mL=1"], "pam.G_from_mL is of type Boolean"),
    (["loop", "--set", "pam.nothing=2"], "pam.fmu has no parameter or input 'nothing'"),
    (["loop", "--set", "K_p=-1"], "controller.K_p = -1 is not accepted"),
    (["loop", "--set", "pam.L=0"], "pam.fmu refuses the values"),
    (["loop", "--set", "x_start=0.6"], "x_start <= kappa_max*L_n"),
    (["loop", "--set", "N_L=2.5"], "N_L = 2.5: must be a whole number"),
    (["loop", "--step", "0"], "'0' is not a positive number"),
    (["loop", "--stop-time", "0.01"], "shorter than one PWM period"),
    (["loop", "--stop-time", "0.10005"], "not a whole number of steps"),
    (["loop", "--runner", "spice"], "invalid choice: 'spice'"),
    (["loop", "--target", "-1"], "'-1' is not a number >= 0"),
    (["loop-scan", "--from", "200", "--to", "5"], "the range is empty"),
    (["loop-scan", "--points", "0"], "--points 0: must be >= 1"),
    (["loop-scan", "--set", "n=40"], "--set n: it is what the scan varies"),
    (["loop-scan", "--workers", "0"], "--workers 0"),
    (["loop-scan", "--stop-time", "0.1"], "shorter than one PWM period"),
]


@pytest.mark.parametrize(("args", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    assert_refused(args, message, tmp_path, capsys)


def test_bad_input_from_a_real_process(tmp_path):
    done = subprocess.run([sys.executable, "-m", "pam.cli", "loop", "--set", "n=33",
                           "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "Traceback" not in done.stderr and leftovers(tmp_path) == []


@pytest.mark.slow
def test_loop_scan_solves_for_the_loops_orbits(tmp_path, capsys):
    out = tmp_path / "scan"
    assert main(["loop-scan", "--from", "40", "--to", "100", "--points", "2", "--regime",
                 "periodic", "--workers", "1", "--no-progress", "--out", str(out)]) == 0
    rows = np.genfromtxt(out / "loop_scan.csv", delimiter=",", names=True, dtype=None,
                         encoding=None)
    np.testing.assert_allclose(rows["n"], [40.0, 100.0])
    for tag in ("one_cell_m1", "one_cell_m2", "converged_m1", "converged_m2"):
        assert list(rows[f"{tag}_regime"]) == ["periodic"] * 2
        assert np.all(rows[f"{tag}_residual"] < 0.05), tag
        assert np.all(rows[f"{tag}_multiplier"] < 1) and np.all(rows[f"{tag}_periodic"] == 1)
        assert np.all(np.isnan(rows[f"{tag}_settling_time"]))
        assert np.all(rows[f"{tag}_vibration"] > 0)
    # the paper's algorithm beside it ran by shooting too
    for line in ("one_cell", "converged"):
        assert list(rows[f"{line}_regime"]) == ["periodic"] * 2
        assert np.all(np.isfinite(rows[f"{line}_multiplier1"]))
    printed = capsys.readouterr().out
    assert "regime periodic:" in printed and "loop orbits: residual at most" in printed


@pytest.mark.slow
def test_the_loops_orbits_on_dask_are_the_local_ones():
    from dask.distributed import LocalCluster

    from pam.engine import Executor
    from pam.loop import STEP, STOP_TIME, loop_scan

    values = [50.0, 100.0]
    local = loop_scan({}, values, STOP_TIME, STEP, Executor(1, progress=False),
                      regime="periodic")
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster:
        remote = loop_scan({}, values, STOP_TIME, STEP,
                           Executor(dask=cluster.scheduler_address, progress=False),
                           regime="periodic")
    for name, column in local.columns().items():
        np.testing.assert_array_equal(remote.columns()[name], column, err_msg=name)


@pytest.mark.slow
def test_pam_loop_runs_the_units_in_process(tmp_path):
    assert main(["loop", "--runner", "core", *QUICK, "--out", str(tmp_path / "core")]) == 0
    assert main(["loop", "--runner", "fmpy-ssp", *QUICK, "--out", str(tmp_path / "ssp")]) == 0
    core, ssp = (read_csv(str(tmp_path / name / "loop.csv")) for name in ("core", "ssp"))
    # fmpy's SSP support on libcosim's clock against the container's: the solvers' error
    assert np.abs(core["x"] - ssp["x"]).max() < 2e-6 and core["x"][-1] > 0.01


@pytest.mark.slow
def test_an_installed_copy_runs_the_loop_from_anywhere(tmp_path):
    """`pip install` (not editable) into a fresh folder: `pam loop` from another folder
    finds the three FMUs in that copy."""
    import os

    site, elsewhere = install_copy(tmp_path)
    env = {k: v for k, v in os.environ.items() if not k.startswith("PAM_")}
    env["PYTHONPATH"] = str(site)
    done = subprocess.run([sys.executable, "-m", "pam.cli", "loop", *QUICK, "--out", "out"],
                          env=env, cwd=elsewhere, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert read_csv(str(elsewhere / "out" / "loop.csv"))["time"][-1] == pytest.approx(0.5)
