"""The `pam` command line: every subcommand end to end, and the rejection of bad input."""

import ast
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from support.cli import assert_refused
from support.installed import install_copy

import pam.studies.plots
from pam import __version__
from pam.cli import COMMANDS, main
from pam.model import PAPER_CASES, PAPER_DIVERGENCE

PAM = [sys.executable, "-m", "pam.cli"]
NAMES = [command.NAME for command in COMMANDS]
# the subcommands that bring runs to their periodic regime
PERIODIC = ("compare", "scan", "map", "reproduce", "convergence")


def read_csv(path: Path) -> np.ndarray:
    return np.genfromtxt(path, delimiter=",", names=True)


def leftovers(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir()]


@pytest.mark.slow
def test_version_from_the_console_entry():
    done = subprocess.run([*PAM, "--version"], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == f"pam {__version__}"


# Reports which modules a `pam` command line loaded, after its exit
LOADED = """
import sys
from pam.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
print(" ".join(sorted(sys.modules)))
"""
LIBRARIES = {"numpy", "scipy", "matplotlib", "fmpy", "dask", "distributed", "cffi"}


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["simulate", "--help"]],
                         ids=" ".join)
def test_help_and_version_load_none_of_the_library(argv):
    """`pam --help` and `pam --version` answer without the library: a subcommand's
    module, and what it runs on, is imported only when that subcommand is parsed."""
    done = subprocess.run([sys.executable, "-c", LOADED, *argv], capture_output=True,
                          text=True, check=True)
    modules = set(done.stdout.splitlines()[-1].split())
    loaded = {name.split(".")[0] for name in modules} & LIBRARIES
    commands = {name for name in modules if name.startswith("pam.cli.")}
    if argv[0] == "simulate":  # the probe sees what a subcommand loads
        assert {"numpy", "fmpy"} <= loaded and "pam.cli.simulate" in commands
    else:
        assert not loaded and not commands and "pam.cli" in modules


def test_every_command_is_there():
    assert NAMES == ["simulate", "compare", "scan", "map", "reproduce", "profile",
                     "convergence", "bergh-tijdeman", "loop", "loop-scan", "rig", "fit"]


@pytest.mark.parametrize("command", NAMES)
def test_every_subcommand_has_help(command, capsys):
    with pytest.raises(SystemExit) as exit_:
        main([command, "--help"])
    assert exit_.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--set NAME=VALUE" in text and "--out DIR" in text
    if command in PERIODIC:
        # how "periodic" is decided is stated where the user looks for it: a whole
        # period must repeat, not only its amplitude
        assert ("every sample of a PWM period is within 0.5 % of the period's peak to "
                "peak of its value one period earlier, 3 periods in a row") in text
        assert "the mean and the shape must have settled" in text
        assert "3 s simulated" in text and "--regime {simulate,periodic}" in text


def test_simulate_writes_the_fmu_result(tmp_path, capsys):
    out = tmp_path / "sim"
    assert main(["simulate", "--stop-time", "0.05", "--step", "0.001", "--set", "n=20",
                 "--set", "waveform=2", "--out", str(out)]) == 0
    assert sorted(leftovers(out)) == ["simulate.csv", "simulate.png"]
    rows = read_csv(out / "simulate.csv")
    assert rows.size == 51 and rows["time"][-1] == pytest.approx(0.05)
    assert set(rows.dtype.names) >= {"time", "pS", "p2", "F2"}
    assert np.all((rows["p2"] >= 0.97e5) & (rows["p2"] <= 5e5))
    assert rows["p2"][-1] > 1.2e5  # the bladder is filling
    # eq. 30: pS is a sine between p_A and p_supply
    assert rows["pS"].min() == pytest.approx(0.98e5, rel=1e-3)
    assert rows["pS"].max() == pytest.approx(5e5, rel=1e-3)
    assert (out / "simulate.png").stat().st_size > 10_000
    assert "wrote simulate.csv" in capsys.readouterr().out


@pytest.mark.parametrize("force", [False, True])
def test_compare_prints_amplitudes_and_divergence(tmp_path, capsys, force):
    out = tmp_path / "cmp"
    args = ["compare", "--set", "L=1", "--out", str(out)] + (["--force"] if force else [])
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "A1 (Model 1)" in printed and "A2 (Model 2)" in printed
    assert "divergence (A1 - A2)/A2 = +" in printed
    s = read_csv(out / "compare_summary.csv")
    assert s["periodic1"] == 1 and s["periodic2"] == 1
    assert 100 * (s["A1"] - s["A2"]) / s["A2"] == pytest.approx(float(s["divergence_percent"]))
    traces = read_csv(out / "compare.csv")
    # both curves are drawn over the same span, up to the later verdict
    assert traces["time"][-1] == pytest.approx(max(s["settled1_s"], s["settled2_s"]))
    unit = 0.01**2 * np.pi / 4 if force else 1.0  # F2 = f0 * p2
    # the reported amplitude is a period's peak to peak, so it is below the whole range
    assert 0 < s["A1"] < np.ptp(traces["p2_model1"]) * unit
    assert (out / "compare.png").stat().st_size > 10_000
    if force:
        assert float(s["divergence_percent"]) > 50  # fig. 7, L = 1: Model 1 swings more


def test_map_writes_a_heat_map(tmp_path, capsys):
    out = tmp_path / "map"
    assert main(["map", "--x", "n:20:80:3", "--y", "L0:1:2:2", "--workers", "1",
                 "--no-progress", "--out", str(out)]) == 0
    rows = read_csv(out / "map.csv")
    assert rows.size == 6
    np.testing.assert_allclose(rows["n"], [20, 50, 80, 20, 50, 80])
    np.testing.assert_allclose(rows["L0"], [1, 1, 1, 2, 2, 2])
    assert np.all(np.isfinite(rows["divergence_percent"]))
    assert np.all(rows["A1_Pa"] > 0) and np.all(rows["A2_Pa"] > 0)
    assert (out / "map.png").stat().st_size > 10_000
    assert "points undesirable" in capsys.readouterr().out


def test_reproduce_writes_figures_and_the_table(tmp_path, capsys):
    out = tmp_path / "repro"
    assert main(["reproduce", "--out", str(out)]) == 0
    cases = tuple(PAPER_CASES)
    for case in cases:
        assert (out / f"{case}.png").stat().st_size > 10_000
        trace = read_csv(out / f"{case}.csv")
        assert trace["time"][-1] >= 0.5  # the figure's horizon
    table = (out / "reproduce.md").read_text()
    rows = [line for line in table.splitlines() if line.startswith("| fig")]
    assert [r.split("|")[1].strip() for r in rows] == list(cases)
    for paper in PAPER_DIVERGENCE.values():
        assert f"+{paper:.1f} %" in table
    summary = np.genfromtxt(out / "reproduce.csv", delimiter=",", names=True, dtype=None,
                            encoding="utf-8")
    assert np.all(summary["periodic1"] == 1) and np.all(summary["periodic2"] == 1)
    # fig4b and fig5b are the same case
    row = {case: i for i, case in enumerate(summary["case"])}
    assert summary["divergence_percent"][row["fig4b"]] == \
        summary["divergence_percent"][row["fig5b"]]
    assert "| fig7 |" in capsys.readouterr().out


BAD = [
    (["compare", "--set", "foo=1"], "unknown parameter 'foo'"),
    (["compare", "--set", "L0=abc"], "'abc' is not a number"),
    (["compare", "--set", "L0=-1"], "L0 = -1 is not accepted"),
    (["compare", "--set", "L0=nan"], "L0 = nan is not accepted"),
    (["compare", "--set", "L0"], "expected NAME=VALUE"),
    (["compare", "--set", "model=2"], "model is fixed"),
    (["simulate", "--set", "waveform=4"], "waveform = 4 is not accepted"),
    (["simulate", "--set", "duty=1.5"], "duty = 1.5 is not accepted"),
    (["simulate", "--set", "p_supply=0"], "p_supply = 0 is not accepted"),
    (["simulate", "--step", "0"], "'0' is not a positive number"),
    (["simulate", "--stop-time", "abc"], "'abc' is not a number"),
    (["scan", "--from", "200", "--to", "5"], "is empty"),
    (["scan", "--points", "0"], "must be >= 1"),
    (["scan", "--from", "-5", "--to", "10"], "n = -5 is not accepted"),
    (["scan", "--from", "0", "--to", "10", "--log"], "log range needs from > 0"),
    (["scan", "--param", "foo", "--from", "1", "--to", "2"], "unknown parameter 'foo'"),
    (["scan", "--param", "L0"], "give --from and --to"),
    (["scan", "--workers", "0"], "--workers 0"),
    (["scan", "--max-divergence", "-1"], "'-1' is not a positive number"),
    (["scan", "--engine", "spice"], "invalid choice: 'spice'"),
    (["compare", "--regime", "shooting"], "invalid choice: 'shooting'"),
    (["reproduce", "--change", "0"], "'0' is not a positive number"),
    (["compare", "--periods", "0"], "--periods 0: must be at least 1"),
    (["map", "--x", "n:5:200", "--y", "L0:1:2:2"], "expected NAME:FROM:TO:POINTS"),
    (["map", "--x", "n:5:200:4", "--y", "L0:2:1:2"], "is empty"),
    (["map", "--x", "n:5:200:4"], "the following arguments are required: --y"),
    (["reproduce", "--set", "D0=-0.01"], "D0 = -0.01 is not accepted"),
    # combinations the core refuses are caught before anything runs
    (["compare", "--set", "max_order=12"], "max_order = 12 is not accepted with solver"),
    (["simulate", "--set", "model=2", "--set", "N_0=3"], "N_0 = 3 is not accepted"),
    (["scan", "--param", "max_order", "--from", "4", "--to", "8", "--points", "5"],
     "max_order = 6 is not accepted"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
]


@pytest.mark.parametrize(("args", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, args, message):
    assert_refused(args, message, tmp_path, capsys)


@pytest.mark.slow
def test_bad_input_from_a_real_process(tmp_path):
    out = tmp_path / "out"
    done = subprocess.run([*PAM, "scan", "--from", "50", "--to", "5", "--out", str(out)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "is empty" in done.stderr
    assert "Traceback" not in done.stderr
    assert leftovers(tmp_path) == []


def test_a_failure_while_running_leaves_no_partial_output(tmp_path, capsys, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(pam.studies.plots, "compare", broken)
    out = tmp_path / "deep" / "out"
    assert main(["compare", "--set", "n=100", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err == "pam: failed: the plot failed\n"
    assert leftovers(tmp_path) == []  # not even the CSV written before the plot


def test_the_rule_options_reach_the_runs(tmp_path):
    settled = {}
    for name, rule in (("default", []), ("late", ["--min-time", "1", "--cap", "2"]),
                       ("loose", ["--change", "50", "--periods", "1"])):
        out = tmp_path / name
        assert main(["compare", "--set", "waveform=2", *rule, "--out", str(out)]) == 0
        s = read_csv(out / "compare_summary.csv")
        settled[name] = float(s["settled1_s"]), float(s["settled2_s"])
        assert s["periodic1"] == 1 and s["periodic2"] == 1
    assert min(settled["late"]) >= 1.0
    assert all(a < b for a, b in zip(settled["loose"], settled["default"], strict=True))


def test_existing_output_folder_keeps_other_files(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["compare", "--set", "n=100", "--cap", "0.5", "--out", str(tmp_path)]) == 0
    assert sorted(leftovers(tmp_path)) == ["compare.csv", "compare.png",
                                           "compare_summary.csv", "notes.txt"]


def test_compare_any_two_configurations(tmp_path, capsys):
    """--a/--b: the one-cell Model 1 against a segmented one."""
    out = tmp_path / "ab"
    assert main(["compare", "--set", "waveform=2", "--a", "model=1",
                 "--b", "model=1,N_L=4,N_0=4", "--cap", "1", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "A1 (A: model=1)" in printed and "A2 (B: model=1,N_L=4,N_0=4)" in printed
    s = read_csv(out / "compare_summary.csv")
    # a four-segment line rings less than the paper's single cell at Fig. 4b
    assert s["A1"] > 1.2 * s["A2"]


def test_compare_rejects_a_bad_side(tmp_path, capsys):
    out = tmp_path / "bad"
    assert main(["compare", "--b", "model=2,N_0=4", "--out", str(out)]) == 2
    assert "N_0" in capsys.readouterr().err
    assert not out.exists()


def test_command_modules_do_not_import_each_other():
    """Each subcommand stands alone on pam.cli.common and the library, and the parser is
    built through argparse's public interface only."""
    import pam.cli

    package = Path(pam.cli.__file__).parent
    modules = {c.__name__.rsplit(".", 1)[1] for c in COMMANDS}
    assert modules == {p.stem for p in package.glob("*.py")} - {"__init__", "__main__",
                                                                  "common"}
    for path in package.glob("*.py"):
        tree = ast.parse(path.read_text())
        imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
        imported |= {f"{node.module}.{a.name}" for node in ast.walk(tree)
                     if isinstance(node, ast.ImportFrom) for a in node.names}
        imported |= {a.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                     for a in node.names}
        private = [node.attr for node in ast.walk(tree) if isinstance(node, ast.Attribute)
                   and node.attr.startswith("_") and not node.attr.startswith("__")]
        assert not private, f"{path.name} uses private attributes {private}"
        if path.stem in modules | {"common"}:
            others = {f"pam.cli.{m}" for m in modules - {path.stem}}
            assert not imported & others, f"{path.name} imports {imported & others}"


def test_a_missing_fmu_is_named_with_how_to_build_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PAM_FMU", str(tmp_path / "nowhere.fmu"))
    assert main(["simulate", "--out", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nowhere.fmu: no such file" in err
    monkeypatch.delenv("PAM_FMU")
    import pam.engine.native

    monkeypatch.setattr(pam.engine.native, "_packaged", lambda name: tmp_path / name)
    with pytest.raises(pam.engine.native.MissingNativeFile) as missing:
        pam.engine.native.fmu_path()
    assert "pam.fmu is missing" in str(missing.value)
    assert "cmake --build build" in str(missing.value) and "$PAM_FMU" in str(missing.value)
    assert leftovers(tmp_path) == []


def test_the_environment_overrides_the_packaged_fmu(tmp_path, monkeypatch):
    import shutil

    import pam.engine.native

    copy = tmp_path / "other.fmu"
    shutil.copy(pam.engine.native.fmu_path(), copy)
    monkeypatch.setenv("PAM_FMU", str(copy))
    assert pam.engine.native.fmu_path() == copy
    monkeypatch.delenv("PAM_FMU")
    assert pam.engine.native.fmu_path().parent.name == "_native"


# Run in the installed copy: which pam modules and native files the process used
PROBE = """
import json, os, sys
opened = []
sys.addaudithook(lambda event, args: opened.append(os.path.realpath(args[0]))
                 if event == "open" and isinstance(args[0], (str, os.PathLike)) else None)
import pam, pam.cli
status = pam.cli.main(sys.argv[1:])
with open("/proc/self/maps") as maps:
    libraries = sorted({line.split()[-1] for line in maps if "libpamcore" in line})
modules = sorted({m.__file__ for name, m in sys.modules.items()
                  if name.split(".")[0] == "pam" and getattr(m, "__file__", None)})
fmus = sorted({path for path in opened if path.endswith(".fmu")})
print(json.dumps({"status": status, "modules": modules, "libraries": libraries,
                  "fmus": fmus}))
"""


@pytest.mark.slow
def test_an_installed_copy_runs_from_anywhere(tmp_path):
    """`pip install` (not editable) into a fresh folder: `pam simulate` run from another
    folder uses that copy's modules, FMU and core library, not the checkout's."""
    import json
    import os

    site, elsewhere = install_copy(tmp_path)
    env = {k: v for k, v in os.environ.items() if k not in ("PAM_FMU", "PAM_CORE_LIB")}
    env["PYTHONPATH"] = str(site)
    argv = ["simulate", "--stop-time", "0.02", "--out", "out"]
    done = subprocess.run([sys.executable, "-c", PROBE, *argv], env=env, cwd=elsewhere,
                          capture_output=True, text=True, check=True)
    used = json.loads(done.stdout.splitlines()[-1])
    assert used["status"] == 0, done.stderr
    assert used["modules"] and all(m.startswith(str(site)) for m in used["modules"])
    assert used["fmus"] == [str(site / "pam" / "_native" / "pam.fmu")]
    assert used["libraries"] == [str(site / "pam" / "_native" / "libpamcore.so")]
    assert read_csv(elsewhere / "out" / "simulate.csv")["time"][-1] == pytest.approx(0.02)
    # and the console script pip wrote, pam = "pam.cli:main"
    script = subprocess.run([str(site / "bin" / "pam"), "--version"], env=env, cwd=elsewhere,
                            capture_output=True, text=True, check=True)
    assert script.stdout.strip() == f"pam {__version__}"
