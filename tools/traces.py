"""Regenerate the regression traces in tests/data/ from the scipy reference.

One CSV per (paper case, model, waveform): every case of pam.model.cases for Model 1 and
Model 2, with its sine waveform and with the square waveform (duty 0.5).
t = 0..0.5 s on a 1e-3 s grid; columns time,p2,F2; '#' header lines carry
the provenance. Read back with numpy.loadtxt(path, delimiter=",").

    .venv/bin/python -m tools.traces [out_dir]
"""

from __future__ import annotations

import platform
import sys
import time
from pathlib import Path

import numpy as np
import scipy

from pam.model import PAPER_CASES, full_params, simulate_reference
from tools import REPO

T_OUT = np.linspace(0.0, 0.5, 501)
METHOD, RTOL = "Radau", 1e-10
WAVEFORM_NAMES = {1: "square", 2: "sine", 3: "direct"}


def runs() -> list[tuple[str, dict[str, float]]]:
    """(file stem, parameter overrides) for every trace."""
    out = []
    for case, over in PAPER_CASES.items():
        variants = [dict(over), {**over, "waveform": 1, "duty": 0.5}]
        for var in variants:
            for model in (1, 2):
                prm = {**var, "model": model}
                out.append((f"{case}_model{model}_{WAVEFORM_NAMES[int(prm['waveform'])]}",
                            prm))
    return out


def header(stem: str, full: dict[str, float]) -> str:
    lines = [
        f"regression trace {stem}",
        (f"generator: pam.model.reference.simulate_reference, scipy.integrate.solve_ivp "
         f"method={METHOD}, rtol={RTOL:g}, atol=rtol*nominal per state "
         "(1e5 Pa pressures, 1 m/s velocities, initial value masses), "
         "restarted at every docs/model.md section 8 breakpoint"),
        "parameters: " + ", ".join(f"{k}={v!r}" for k, v in full.items()),
        (f"numpy {np.__version__}, scipy {scipy.__version__}, "
         f"python {platform.python_version()}"),
        f"date: {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}",
        "units: time s, p2 Pa (absolute), F2 N",
        "time,p2,F2",
    ]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    out_dir = Path(argv[1]) if len(argv) > 1 else REPO / "tests" / "data"
    out_dir.mkdir(parents=True, exist_ok=True)
    for stem, prm in runs():
        res = simulate_reference(prm, T_OUT, rtol=RTOL, method=METHOD)
        data = np.column_stack([res["t"], res["p2"], res["F2"]])
        path = out_dir / f"{stem}.csv"
        np.savetxt(path, data, fmt="%.9e", delimiter=",", header=header(stem, full_params(prm)),
                   comments="# ")
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
