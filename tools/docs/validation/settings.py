"""What the validation's measurement and its rendering share: the cases, the segment
counts, the periodic rules, the map's and the scan's axes, the test files it times and
where the files are."""

from __future__ import annotations

import numpy as np

from pam.criteria import RepeatRule
from pam.model import PAPER_CASES
from tools import REPO

OUT = REPO / "docs" / "figures" / "validation"
RESULTS = OUT / "results.json"
DOC = REPO / "docs" / "validation.md"
CASES = [c for c in PAPER_CASES if c != "fig5b"]  # fig5b has fig4b's parameters
N_LIST = [1, 2, 4, 8, 16, 32, 64]
N_EXTRA = 128  # Model 1, isothermal only: the check beyond 64
# the one periodic rule, tightened for the docs and sampled 512 times a period; the CI
# test and every subcommand use its defaults
DOC_RULE = RepeatRule(rel_change=0.002, periods=3, cap=3.0, samples=512)
CI_RULE = RepeatRule()
MAP_N = [float(x) for x in np.geomspace(5.0, 200.0, 15)]
MAP_L0 = [float(x) for x in np.linspace(0.5, 4.0, 8)]
SCAN_N = [float(x) for x in np.geomspace(5.0, 200.0, 41)]
CONVERGED = 32  # the map's "converged" segment count
# the validation tests whose times the page states, under tests/model/
TEST_FILES = ["test_validation_resonance.py", "test_validation_front.py",
              "test_validation_convergence.py", "test_validation_conservation.py",
              "test_segments_fmu.py"]
