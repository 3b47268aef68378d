"""Running the C core: where the native files are (native: pam.fmu, pam3.fmu, the loop's
FMUs, the core library), the core library in process through cffi (core), pam.fmu and
pam3.fmu through fmpy (fmu), parameters by their FMU names, checked against the core's
table (params), the engines that advance one run through a grid of times (backends:
cffi, fmu, fmu3) and the workers independent runs go to (workers: inline, local
processes, a Dask cluster).

May import no other pam subpackage. Its modules core, fmu and params are public as
namespaces (core.Run, fmu.simulate, params.full); the rest through the names
below.
"""

from pam.engine import core, fmu, params
from pam.engine.backends import ENGINES, stepper
from pam.engine.native import core_library, fmu3_path, fmu_path, loop_fmu_path
from pam.engine.workers import Executor, default_workers, map_ordered

__all__ = ["ENGINES", "Executor", "core", "core_library", "default_workers", "fmu",
           "fmu3_path", "fmu_path", "loop_fmu_path", "map_ordered", "params", "stepper"]
