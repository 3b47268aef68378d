"""`pam rig`, `pam fit` and the scans' --uncertainty end to end: the files they write,
what those hold, and the refusals (exit 2, nothing written)."""

import json
from pathlib import Path

import numpy as np
import pytest

from pam.cli import main


def read_csv(path: str) -> np.ndarray:
    """A CSV of pam's with its text columns (the regime's name) as text."""
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


KEYS = {"estimates", "stderr", "correlation", "residual_rms", "cost", "nfev", "converged",
        "identifiable"}


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    """A rig with values no other test uses, and its fit (d with zeta: not identifiable
    apart; d1 free)."""
    root = tmp_path_factory.mktemp("fit")
    assert main(["rig", "--set", "zeta=35", "--set", "d1=0.0075", "--command",
                 "duty=0:0.45,0.6:0.6", "--duration", "1.2", "--seed", "4",
                 "--out", str(root / "rig")]) == 0
    assert main(["fit", str(root / "rig" / "rig.csv"), "--free", "zeta", "--free", "d1",
                 "--free", "p2.offset", "--out", str(root / "fit")]) == 0
    assert main(["fit", str(root / "rig" / "rig.csv"), "--free", "zeta", "--free", "d",
                 "--free", "d1", "--free", "p2.offset", "--out", str(root / "both")]) == 0
    return root


@pytest.mark.slow
def test_fit_writes_its_record_figure_and_table(fitted, capsys):
    entry = json.loads((fitted / "fit" / "fit.json").read_text())
    assert KEYS <= set(entry)
    assert entry["converged"] is True and all(entry["identifiable"].values())
    assert entry["estimates"]["zeta"] == pytest.approx(35.0, abs=4 * entry["stderr"]["zeta"])
    assert entry["estimates"]["d1"] == pytest.approx(0.0075, abs=4 * entry["stderr"]["d1"])
    assert entry["residual_rms"]["p2"] == pytest.approx(1e3, rel=0.1)
    corr = np.array(entry["correlation"], dtype=float)
    assert corr.shape == (3, 3) and np.allclose(np.diag(corr), 1.0)
    assert (fitted / "fit" / "fit.png").stat().st_size > 10_000
    both = json.loads((fitted / "both" / "fit.json").read_text())
    assert both["identifiable"] == {"zeta": False, "d": False, "d1": True, "p2.offset": True}
    assert both["stderr"]["zeta"] is None and both["stderr"]["d"] is None
    assert both["correlation"][0] == [None] * 4


@pytest.mark.slow
def test_scan_with_uncertainty_adds_the_probability_and_ranges(fitted, tmp_path):
    record = fitted / "fit" / "fit.json"
    common = ["--regime", "periodic", "--from", "20", "--to", "80", "--points", "7",
              "--workers", "1", "--no-progress"]
    assert main(["scan", *common, "--uncertainty", str(record), "--samples", "6",
                 "--out", str(tmp_path / "u")]) == 0
    scan = read_csv(str(tmp_path / "u" / "scan.csv"))
    p = scan["p_undesirable"]
    assert p.size == 7 and ((p >= 0) & (p <= 1)).all()
    assert set(np.round(p * 6, 9)) <= set(range(7))  # fractions of the 6 sets
    for q in ("A1", "A2"):
        assert (scan[f"{q}_p05_Pa"] <= scan[f"{q}_p95_Pa"]).all()
    # the nominal columns are the scan at the estimates, to the bit
    estimates = json.loads(record.read_text())["estimates"]
    assert main(["scan", *common, "--set", f"zeta={estimates['zeta']!r}", "--set",
                 f"d1={estimates['d1']!r}", "--out", str(tmp_path / "plain")]) == 0
    plain = read_csv(str(tmp_path / "plain" / "scan.csv"))
    for name in ("A1_Pa", "A2_Pa", "divergence_percent"):
        assert np.array_equal(scan[name], plain[name])
    assert (tmp_path / "u" / "scan.png").stat().st_size > 10_000


@pytest.mark.slow
@pytest.mark.parametrize(("extra", "words"), [
    (["--set", "zeta=20"], "--set zeta: "),
    (["--samples", "1"], "--samples 1: must be at least 2"),
    (["--param", "d1"], "--param d1: "),
])
def test_scan_refuses_what_contradicts_the_fit(fitted, tmp_path, capsys, extra, words):
    args = ["scan", "--uncertainty", str(fitted / "fit" / "fit.json"), *extra]
    if "--param" in extra:
        args += ["--from", "0.005", "--to", "0.01"]
    assert main([*args, "--out", str(tmp_path / "out")]) == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_loop_scan_with_uncertainty(tmp_path):
    """A loop fit's damping, drawn into the loop's scan (few points, short runs)."""
    assert main(["rig", "--loop", "--set", "c=270", "--duration", "1", "--seed", "2",
                 "--out", str(tmp_path / "rig")]) == 0
    assert main(["fit", str(tmp_path / "rig" / "rig.csv"), "--free", "c", "--free",
                 "p2.offset", "--free", "x.offset", "--out", str(tmp_path / "fit")]) == 0
    entry = json.loads((tmp_path / "fit" / "fit.json").read_text())
    assert entry["loop"] is True
    assert entry["estimates"]["c"] == pytest.approx(270.0, abs=4 * entry["stderr"]["c"])
    assert main(["loop-scan", "--uncertainty", str(tmp_path / "fit" / "fit.json"),
                 "--samples", "2", "--points", "2", "--stop-time", "0.5", "--step", "1e-3",
                 "--runner", "core", "--workers", "1", "--no-progress",
                 "--out", str(tmp_path / "scan")]) == 0
    scan = read_csv(str(tmp_path / "scan" / "loop_scan.csv"))
    for tag in ("one_cell", "converged"):
        assert ((scan[f"{tag}_p_undesirable"] >= 0) & (scan[f"{tag}_p_undesirable"] <= 1)).all()
        assert (scan[f"{tag}_m1_vibration_p05_m"] <= scan[f"{tag}_m1_vibration_p95_m"]).all()
    # a loop fit's damping is not pam.fmu's: the open-loop scan refuses it
    assert main(["scan", "--uncertainty", str(tmp_path / "fit" / "fit.json"),
                 "--out", str(tmp_path / "no")]) == 2


@pytest.mark.parametrize(("args", "words"), [
    (["--rate", "50"], "--rate 50: pam fit takes 100 to 20000 Hz"),
    (["--command", "duty=0:0.5,0.2"], "'0.2' is not T:V"),
    (["--command", "duty=0.1:0.5"], "the times must start at 0 and increase"),
    (["--command", "duty=0:1.5"], "duty = 1.5 is not accepted"),
    (["--command", "zeta=0:1"], "INPUT one of p_supply, duty"),
    (["--noise", "x=1"], "CH one of p2"),
    (["--loop", "--command", "duty=0:0.5"], "the loop's duty is the controller's"),
    (["--set", "nonsense=1"], "unknown parameter 'nonsense'"),
])
def test_rig_refuses_bad_input(tmp_path, capsys, args, words):
    assert main(["rig", *args, "--out", str(tmp_path / "out")]) == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_fit_and_rig_are_subcommands_with_their_help(capsys):
    for command in ("fit", "rig"):
        with pytest.raises(SystemExit) as exit_:
            main([command, "--help"])
        assert exit_.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    for words in ("CH.offset", "CH.gain", "shift", "--window T0:T1", "--weight CH=W",
                  "not identifiable", "rig.csv"):
        assert words in text, words


def test_the_commands_bad_record_is_refused(tmp_path, capsys):
    path = Path(tmp_path / "fit.json")
    path.write_text("[]")
    assert main(["scan", "--uncertainty", str(path), "--out", str(tmp_path / "o")]) == 2
    assert "not a fit.json of pam fit" in capsys.readouterr().err
