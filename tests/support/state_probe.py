"""Run in a child process by test_fmu_state.py: steps pam.fmu to a point, serializes
its FMU state into a file, then restores it and steps on, writing what it saw; the
parent restores the same bytes in its own process, on the same run (the constants and
steps() here, which test_fmu_state.py shares). usage, from tests/:
python -m support.state_probe UNZIPPED OUT"""

import json
import sys
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from support.fmi_host import OK, Host

OUTPUTS = ("p2", "F2", "pS", "p12", "p22", "p1", "v", "v0", "mL", "m", "G_S", "G_1")
STEP, BEFORE, AFTER = 1e-3, 100, 100
# the sine valve has no discontinuity at the restore point, so that the continued run
# keeps its CVODE history while the restored one restarts: the hard case
PARAMS = {"waveform": 2}


def steps(host: Host, t0: float, n: int, dt: float) -> np.ndarray:
    rows = []
    for k in range(n):
        assert host.call("doStep", t0 + k * dt, dt) == OK, host.errors()
        rows.append(host.get(OUTPUTS))
    return np.array(rows)


def main(unzipped: str, out: str) -> None:
    md = read_model_description(str(Path(unzipped) / "modelDescription.xml"))
    host = Host(Path(unzipped), md)
    host.start(**PARAMS)
    steps(host, 0.0, BEFORE, STEP)
    state = host.fmu.getFMUstate()
    Path(out).with_suffix(".bin").write_bytes(host.fmu.serializeFMUstate(state))
    continued = steps(host, BEFORE * STEP, AFTER, STEP)
    host.fmu.setFMUstate(state)
    restored = steps(host, BEFORE * STEP, AFTER, STEP)
    host.fmu.freeFMUstate(state)
    host.close()
    Path(out).write_text(json.dumps({"continued": continued.tolist(),
                                     "restored": restored.tolist()}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
