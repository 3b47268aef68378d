"""The closed loop of the paper's Fig. 1: pam.fmu fills the muscle, muscle.fmu lifts the
load, controller.fmu sets the duty from the load's position.

- system: the loop described once (its units, connections, parameters; its SSD);
- cosimulation: the loop's SSP co-simulated (fmpy's SSP support, libcosim, one
  container FMU) or its three units stepped in one process by the same scheme
  (`--runner core`, through in_process);
- in_process: the three units stepped in one process through the core library, with a
  state that can be saved and restored;
- muscle, monolithic: the independent statement of the muscle's, load's and
  controller's physics, and the whole loop as one hybrid system integrated by scipy
  with pam.model's pipeline and bladder (the check of the co-simulation);
- metrics: what a run is judged by (positioning point, settling, vibration);
- simulate: one run to its positioning point, as a task for the workers;
- period_map, periodic: the loop's PWM period map and its periodic orbit by shooting;
- scan: the frequency scan beside the paper's algorithm (`pam loop-scan`);
- plots: the loop's figures.

May import pam.criteria, pam.orbits, pam.model, pam.engine, pam.regime and
pam.studies. The modules muscle, periodic and plots are public as namespaces; the
rest through the names below.
"""

from pam.loop import muscle, periodic, plots
from pam.loop.cosimulation import RUNNERS, build_container, run_container
from pam.loop.in_process import LoopCore, unit_variable
from pam.loop.metrics import FLOOR, SETTLE_FRACTION, WINDOW, positioning
from pam.loop.periodic import RTOL, TRANSIENT, long_job
from pam.loop.scan import (
    LINES,
    MODELS,
    REGIMES,
    LoopScan,
    frequencies,
    loop_scan,
    scan_configs,
    scan_tasks,
)
from pam.loop.simulate import Task, check, columns_of, run_point, run_trace
from pam.loop.system import BINDINGS, STEP, STOP_TIME, Loop, LoopError, pack, parse_sets, ssd_xml

__all__ = ["BINDINGS", "FLOOR", "LINES", "MODELS", "REGIMES", "RTOL", "RUNNERS", "SETTLE_FRACTION",
           "STEP", "STOP_TIME", "TRANSIENT", "WINDOW", "Loop", "LoopCore", "LoopError",
           "LoopScan", "Task", "build_container", "check", "columns_of", "frequencies",
           "long_job", "loop_scan", "muscle", "pack", "parse_sets", "periodic", "plots",
           "positioning", "run_container", "run_point", "run_trace", "scan_configs",
           "scan_tasks", "ssd_xml", "unit_variable"]
