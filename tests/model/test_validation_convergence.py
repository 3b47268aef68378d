"""Convergence in N: for every paper case (docs/model.md, section 11) the
amplitude of p2 in the periodic regime (Model 1, N_L = N_0 = N) changes by less than 5 %
from N = 32 to N = 64. The periodic regime is pam.regime's with the default rule, the one
every subcommand uses (a whole PWM period repeats the one before to 0.5 % of its peak to
peak, 3 periods in a row). The
observed orders and the heavier study are in docs/validation.md
(python -m tools.docs.validation). fig5b has fig4b's parameters; it is run once.
"""

import math
import os

import numpy as np
import pytest
from support.cli import assert_refused

from pam.cli import main
from pam.engine import Executor, map_ordered
from pam.model import PAPER_CASES
from pam.regime import Job, Settings, find, run_job
from pam.studies.validation import observed_order, segmented

TOL = 0.05
COARSE, FINE = 32, 64


def _key(values):
    return tuple(sorted(values.items()))


@pytest.fixture(scope="module")
def amplitudes():
    """{(case parameters, N): Periodic}, every run in one batch on all cores."""
    distinct = {_key(v): v for v in PAPER_CASES.values()}
    jobs = {(key, n): Job(segmented(v, n), Settings())
            for key, v in distinct.items() for n in (COARSE, FINE)}
    where = Executor(workers=min(os.cpu_count() or 1, len(jobs)), progress=False)
    done = map_ordered(run_job, list(jobs.values()), where)
    return dict(zip(jobs, done, strict=True))


@pytest.mark.slow
@pytest.mark.parametrize("case", PAPER_CASES)
def test_amplitude_changes_less_than_5_percent_from_32_to_64(case, amplitudes):
    key = _key(PAPER_CASES[case])
    coarse, fine = amplitudes[key, COARSE], amplitudes[key, FINE]
    assert coarse.periodic and fine.periodic
    change = abs(fine.amplitude - coarse.amplitude) / fine.amplitude
    assert change < TOL, f"{case}: {coarse.amplitude:.1f} Pa -> {fine.amplitude:.1f} Pa"


def test_the_check_can_fail():
    """At coarse N the same criterion fails: one cell to two changes fig4b by > 5 %."""
    one, two = (find(segmented(PAPER_CASES["fig4b"], n)) for n in (1, 2))
    assert abs(two.amplitude - one.amplitude) / two.amplitude > TOL


def test_observed_order():
    n = np.array([16, 32, 64])
    p, monotone = observed_order(10.0 + 3.0 / n**2)
    assert p == pytest.approx(2.0) and monotone
    p, monotone = observed_order([1.0, 2.0, 1.5])
    assert p == pytest.approx(1.0) and not monotone
    assert math.isnan(observed_order([1.0, 1.0, 2.0])[0])


def test_pam_convergence_writes_table_and_plot(tmp_path, capsys):
    out = tmp_path / "conv"
    assert main(["convergence", "--case", "fig7", "--n-list", "1,2,4", "--out", str(out),
                "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "observed order from N = 1, 2, 4:" in printed
    assert "Model 2 (the paper's lumped bladder, N_L = 1)" in printed
    assert sorted(p.name for p in out.iterdir()) == ["convergence.csv", "convergence.png"]
    rows = np.genfromtxt(out / "convergence.csv", delimiter=",", names=True)
    assert list(rows["N"]) == [1, 2, 4] and np.all(rows["periodic"] == 1)
    # the first row is the paper's one-cell Model 1 itself
    one = find(PAPER_CASES["fig7"])
    assert rows["amplitude_Pa"][0] == one.amplitude
    assert rows["change_percent"][1] == pytest.approx(
        100 * (rows["amplitude_Pa"][1] / rows["amplitude_Pa"][0] - 1))


@pytest.mark.parametrize("argv, message", [
    (["--n-list", "4,2"], "give distinct values, increasing"),
    (["--n-list", "1,300"], "N_L = 300 is not accepted"),
    (["--n-list", "a"], "is not a whole number"),
    (["--case", "fig9"], "invalid choice: 'fig9'"),
    (["--set", "N_0=4"], "N is what is varied"),
    (["--set", "G_from_mL=1", "--n-list", "1,2"], "G_from_mL = true is not accepted"),
    (["--set", "lambda=-1"], "lambda = -1 is not accepted"),
    (["--periods", "0"], "--periods 0: must be at least 1"),
])
def test_pam_convergence_rejects_bad_input(tmp_path, capsys, argv, message):
    assert_refused(["convergence", *argv], message, tmp_path, capsys)
