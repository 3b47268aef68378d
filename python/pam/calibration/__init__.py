"""Calibration: the parameters of a rig estimated from its measured traces, and their
uncertainty carried into the scans.

- trace: a measured trace (DATA.csv), read and checked;
- free: the parameters a fit estimates, the model's and the sensors' (offset, gain,
  time shift);
- plants: what a fit simulates: pam.fmu's core open loop, or the closed loop;
- estimate: bounded least squares and what its Jacobian says (standard errors,
  correlations, identifiability);
- fit: the weighted residuals, their parallel finite-difference Jacobian, the fit;
- report: fit.json, the printed table, fit.png;
- synthetic: rigs made of the FMUs, for tests and the worked example;
- uncertainty: parameter sets drawn from a fit, and what they make of a scan.

May import pam.criteria, pam.model, pam.engine, pam.regime, pam.studies and pam.loop.
"""

from pam.calibration.estimate import COLLINEAR
from pam.calibration.figures import fit_figure, loop_scan_figure, scan_figure
from pam.calibration.fit import DIFF_STEP, Fit, Settings, fit
from pam.calibration.free import Free, FreeError, resolve
from pam.calibration.plants import RTOL, ClosedLoop, OpenLoop, changes
from pam.calibration.report import record, table, write_json
from pam.calibration.synthetic import NOISE, OFFSET, Rig, clean, measured
from pam.calibration.trace import (
    INPUTS,
    MAX_RATE,
    MIN_RATE,
    Trace,
    TraceError,
    check_length,
    make_trace,
    read_trace,
)
from pam.calibration.uncertainty import (
    FitRecord,
    RecordError,
    Spread,
    draw,
    load,
    loop_fixed,
    loop_names,
    loop_spread,
    pam_names,
    scan_spread,
    summary,
)

__all__ = ["COLLINEAR", "DIFF_STEP", "INPUTS", "MAX_RATE", "MIN_RATE", "NOISE", "OFFSET",
           "RTOL", "ClosedLoop", "Fit", "FitRecord", "Free", "FreeError", "OpenLoop",
           "RecordError", "Rig",
           "Settings", "Spread", "Trace", "TraceError", "changes", "check_length",
           "clean", "draw", "fit", "fit_figure", "load", "loop_fixed", "loop_names",
           "loop_scan_figure", "loop_spread", "make_trace", "measured", "pam_names",
           "read_trace", "record", "resolve", "scan_figure", "scan_spread", "summary",
           "table", "write_json"]
