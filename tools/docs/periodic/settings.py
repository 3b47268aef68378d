"""What the periodic page's measurement and its rendering share: the scans made again
by shooting, the configurations where the simulated rule stops early, the pairs of
periodic and simulated scans, and where the files are."""

from __future__ import annotations

import numpy as np

from pam.model import PAPER_CASES
from tools import REPO

FIGURES = REPO / "docs" / "figures"
OUT = FIGURES / "periodic"
RESULTS = OUT / "results.json"
DOC = REPO / "docs" / "periodic.md"
N_VALUES = [float(v) for v in np.linspace(5, 200, 200)]
FIG6 = {k: v for k, v in PAPER_CASES["fig6a"].items() if k != "n"}
# the sine scans at rtol 1e-8, as docs/reproduction.md makes them: at 1e-6 the core's
# noise on p2 (1-2 Pa) is as large as Model 1's amplitude above 90 Hz
SCANS = {
    "scan-periodic": (["--target", "40"], {}, 1e-6),
    "scan-sine-periodic": (["--set", "waveform=2", "--rtol", "1e-8", "--target", "40"],
                           {"waveform": 2}, 1e-8),
    "scan-sine-fig6-periodic": ([x for k, v in FIG6.items() for x in ("--set", f"{k}={v:g}")]
                                + ["--rtol", "1e-8", "--target", "40"], FIG6, 1e-8),
}
# where the simulated rule stops too early: the slowly drifting mean of
# tests/regime/test_periodic.py (a narrow supply orifice near Model 1's resonance, both models),
# and the converged lines at high frequency, whose acoustic modes decay slowly
EARLY = {"d=0.004, n=45, Model 1": {"d": 0.004, "n": 45.0, "model": 1.0},
         "d=0.004, n=45, Model 2": {"d": 0.004, "n": 45.0, "model": 2.0},
         "N_L=N_0=32, n=189.2, Model 1": {"N_L": 32.0, "N_0": 32.0, "n": N_VALUES[188]}}
# each periodic scan and the simulated one of docs/reproduction.md beside it
PAIRED = {"scan-periodic": "scan", "scan-sine-periodic": "scan-sine",
          "scan-sine-fig6-periodic": "scan-sine-fig6", "map-periodic": "map"}
