"""What the calibration page's measurement and its rendering share: the worked
example's rig and commands, the model-form study's truth, its coarse models and what
they fit, and where the files are."""

from __future__ import annotations

from tools import REPO
from tools.docs.ablation.settings import B_VALVE, SWITCHING, iso_conductance

OUT = REPO / "docs" / "figures" / "calibration"
DOC = REPO / "docs" / "calibration.md"
RESULTS = OUT / "results.json"
EXAMPLE = "calibration-example"  # the worked example's --out folders, under OUT

# ---- the worked example: a rig with values no test uses, fitted and scanned ----------
EXAMPLE_TRUTH = {"zeta": 31.0, "d1": 0.0072}
_TRUTH_SETS = [a for k, v in EXAMPLE_TRUTH.items() for a in ("--set", f"{k}={v:g}")]
_FREE = ["--free", "zeta", "--free", "d1", "--free", "p2.offset"]
EXAMPLE_DUTY = (0.45, 0.65)  # the rig's duty, stepped after a second
SAMPLES = 64  # parameter sets the example's scans draw
SHORT = {"duration": 0.2, "noise": 2e4}  # s, Pa: the short, noisy log of the same rig
_SCAN = ["scan", "--regime", "periodic", "--samples", str(SAMPLES), "--no-progress"]
# by name, in the order they run; the page prints each as it is
EXAMPLE_COMMANDS = {
    "rig": ["rig", *_TRUTH_SETS, "--command",
            f"duty=0:{EXAMPLE_DUTY[0]:g},1:{EXAMPLE_DUTY[1]:g}", "--seed", "7",
            "--out", f"{EXAMPLE}/rig"],
    "fit": ["fit", f"{EXAMPLE}/rig/rig.csv", *_FREE, "--out", f"{EXAMPLE}/fit"],
    "confounded": ["fit", f"{EXAMPLE}/rig/rig.csv", "--free", "zeta", "--free", "d", "--free",
                   "d1", "--free", "p2.offset", "--out", f"{EXAMPLE}/confounded"],
    "scan": [*_SCAN, "--uncertainty", f"{EXAMPLE}/fit/fit.json", "--out", f"{EXAMPLE}/scan"],
    # the same rig, logged briefly by a noisier sensor (SHORT)
    "short_rig": ["rig", *_TRUTH_SETS, "--command", f"duty=0:{EXAMPLE_DUTY[0]:g}",
                  "--duration", f"{SHORT['duration']:g}", "--noise", f"p2={SHORT['noise']:g}",
                  "--seed", "7", "--out", f"{EXAMPLE}/short-rig"],
    "short_fit": ["fit", f"{EXAMPLE}/short-rig/rig.csv", *_FREE, "--out",
                  f"{EXAMPLE}/short-fit"],
    "short_scan": [*_SCAN, "--uncertainty", f"{EXAMPLE}/short-fit/fit.json", "--out",
                   f"{EXAMPLE}/short-scan"],
}

# ---- the model-form study --------------------------------------------------------------
# The truth: the fullest physics of docs/validation.md section 12's level (e) at the
# Fig. 4b geometry, square valve, lines of 64 segments, its orifices a rig's own (the
# supply's as the paper's d = 8 mm with zeta = 30, the inlet's d1 = 7 mm with zeta1 = 25)
TRUTH_ORIFICES = {"d": 0.008, "zeta": 30.0, "d1": 0.007, "zeta1": 25.0}  # m, 1
TRUTH = {"N_L": 64, "N_0": 64, "friction": 3, "capacitance": 3, "orifice_S": 2,
         "orifice_1": 2,
         "C_S": iso_conductance(TRUTH_ORIFICES["d"], TRUTH_ORIFICES["zeta"], 287.0),
         "C_1": iso_conductance(TRUTH_ORIFICES["d1"], TRUTH_ORIFICES["zeta1"], 287.0),
         "b_S": B_VALVE, "b_1": B_VALVE,
         "t_open": SWITCHING, "t_close": SWITCHING}
TRUTH_RTOL = 1e-8  # the truth's traces: 1807 states, 3 to 10 min a trace at 1e-8
TRAIN = 40.0  # Hz: the one PWM frequency the rig is run at
HELD_OUT = (15.0, 80.0, 120.0)  # Hz: the traces the fitted models must predict
FREQUENCIES = (TRAIN, *HELD_OUT)
DUTY = ((0.0, 0.5), (1.0, 0.7))  # the rig's command: a duty step halfway through 2 s
SEED = 1
# the coarse models, each with the parameters a datasheet gives only roughly set free
COARSE = {
    "one-cell": {
        "label": "the paper's one-cell Model 1 (its orifice laws)",
        "base": {},
        "free": ("zeta", "zeta1", "p2.offset"),
        "side2": {"model": 2},  # its Model 2 in the band scan
        "rtol": 1e-10, "diff_step": 1e-3},
    "N8-memories": {
        "label": "lines of 8 segments with the wall's memories, ISO 6358 orifices "
                 "(b = 0.3) and the valve's 2 ms stroke",
        "base": {k: v for k, v in TRUTH.items() if k not in ("C_S", "C_1")}
                | {"N_L": 8, "N_0": 8},
        "free": ("C_S", "C_1", "p2.offset"),
        "side2": {"model": 2, "N_0": 1},
        # 239 states: at 1e-8 a fit is minutes, not an hour; the central differences then
        # take a 1 % step, ten times the integrator's noise on the columns at that tolerance
        "rtol": 1e-8, "diff_step": 1e-2},
}
POINTS = 200  # the band scans: 5 to 200 Hz, as section 12's
CHUNK = 50  # pairs per resumable batch of the truth's scan
