"""The project's FMUs as the tests see them: each one's FMI version, hand-written model
description, packaged file, the C table of its variables (printed by the build tree's
tests/c/fmu_tables.c), and what its bad-input matrix needs beyond the description.
NAMES are the FMI 2.0 FMUs, which the tests of FMI 2.0 specifics take; MATRIX_NAMES every
FMU, pam3.fmu (FMI 3.0) too. $PAM_BUILD_DIR points the tests at another build tree than
build/ (the package copies have their own overrides, $PAM_FMU, $PAM_FMU3,
$PAM_MUSCLE_FMU and $PAM_CONTROLLER_FMU)."""

import atexit
import json
import os
import shutil
import subprocess
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from fmpy import extract

from pam.engine import fmu3_path, fmu_path, loop_fmu_path
from support.checkout import BUILD as DEFAULT_BUILD
from support.checkout import REPO

# relative to the checkout, so that a child process in tests/ finds the same tree
BUILD = REPO / os.environ.get("PAM_BUILD_DIR", DEFAULT_BUILD)
TABLES = BUILD / "fmu_tables"


@dataclass(frozen=True)
class Fmu:
    name: str  # the modelIdentifier: binaries/<platform>/<name>.so
    xml: Path
    sundials: bool  # the binary links CVODE: SUNDIALS' licence travels with it
    stop_time: float  # of the DefaultExperiment
    step_size: float
    # the bad-input matrix (matrix_rows.py, matrix_calls.py): combinations of values
    # refused when initialization ends, each with a text of its message; parameter
    # sets whose first step of 1 ms fails (fmi2Discard); whether a step of a day runs
    # out of the work budget of one step; how to reach the step-failed state (a set of
    # values and the step that then fails); a configuration whose state has another
    # count of values
    combinations: tuple = ()
    unsolvable: tuple = ()
    budget: bool = False
    failing: tuple | None = None
    foreign: dict = field(default_factory=dict)
    fmi: int = 2  # the FMI version
    table: str = ""  # the unit's C table, if not the FMU's name

    def file(self) -> Path:
        if self.name in ("pam", "pam3"):
            return fmu_path() if self.name == "pam" else fmu3_path()
        return loop_fmu_path(f"{self.name}.fmu")

    def unit(self) -> str:
        return self.table or self.name

    def platform(self, windows: bool = False) -> str:
        """The binaries/ folder of linux64 or win64, as the FMU's FMI version names it."""
        if self.fmi == 3:
            return "x86_64-windows" if windows else "x86_64-linux"
        return "win64" if windows else "linux64"

    def binary(self, root: Path, windows: bool = False) -> Path:
        """The binary of linux64 or win64 under an unpacked FMU's root."""
        return (root / "binaries" / self.platform(windows)
                / f"{self.name}.{'dll' if windows else 'so'}")


# an orifice band of 1e-300 Pa: pam's flow law is singular at the very first step, on
# every platform; a load of 1e-307 kg under a pull of hundreds of newtons: the muscle's
# acceleration overflows at its very first evaluation
PAM_UNSOLVABLE = {"dp_reg": 1e-300}
MUSCLE_UNSOLVABLE = {"M": 1e-307, "p": 7e5}
# a step of a day of PWM periods: the work budget of one step runs out at t > 0
BUDGET_STEP = 1e5

FMUS = {
    "pam": Fmu("pam", REPO / "modelDescription.xml", True, 0.5, 1e-3,
               combinations=(({"model": 2, "N_0": 4}, "N_0 = 4"),
                             ({"G_from_mL": 1, "N_L": 4}, "G_from_mL"),
                             ({"solver": 1, "max_order": 6}, "max_order = 6")),
               unsolvable=(PAM_UNSOLVABLE,), budget=True, failing=(PAM_UNSOLVABLE, 1e-3),
               foreign={"model": 2}),
    "muscle": Fmu("muscle", REPO / "fmu" / "muscle" / "modelDescription.xml", True, 1.0, 1e-3,
                  combinations=(({"x_start": 0.07}, "x_start = 0.07"),
                                ({"epsilon": 4.0}, "epsilon = 4")),
                  unsolvable=(MUSCLE_UNSOLVABLE,), failing=(MUSCLE_UNSOLVABLE, 1e-3)),
    # a law without an ODE: only a step too long to sample fails
    "controller": Fmu("controller", REPO / "fmu" / "controller" / "modelDescription.xml",
                      False, 1.0, 0.025, budget=True, failing=({}, BUDGET_STEP)),
    # pam.fmu's unit through the FMI 3.0 glue: a failed step is discarded, not failed
    "pam3": Fmu("pam3", REPO / "fmu" / "pam3" / "modelDescription.xml", True, 0.5, 1e-3,
                combinations=(({"model": 2, "N_0": 4}, "N_0 = 4"),
                              ({"G_from_mL": 1, "N_L": 4}, "G_from_mL"),
                              ({"solver": 1, "max_order": 6}, "max_order = 6")),
                unsolvable=(PAM_UNSOLVABLE,), budget=True, foreign={"model": 2}, fmi=3,
                table="pam"),
}
NAMES = tuple(name for name, fmu in FMUS.items() if fmu.fmi == 2)
MATRIX_NAMES = tuple(FMUS)
LOOP = ("muscle", "controller")


@cache
def tables() -> dict:
    """Every unit's C table, by FMU name."""
    assert TABLES.is_file(), f"{TABLES} is missing: build with `cmake --build build`"
    out = subprocess.run([str(TABLES)], capture_output=True, text=True, check=True,
                         timeout=60).stdout
    return json.loads(out)


def c_rows(name: str) -> dict[str, dict]:
    return {row["name"]: row for row in tables()[FMUS[name].unit()]["variables"]}


def open_minimum(name: str) -> set[str]:
    """The variables whose minimum is excluded: a model description cannot say it."""
    return {row["name"] for row in tables()[FMUS[name].unit()]["variables"] if row["min_open"]}


_EXTRACTED: dict[str, Path] = {}


def unzipped(name: str) -> Path:
    """The FMU's package, extracted once per process."""
    if name not in _EXTRACTED:
        path = FMUS[name].file()
        assert path.is_file(), f"{path} is missing: build it with `cmake --build build`"
        _EXTRACTED[name] = Path(extract(str(path)))
    return _EXTRACTED[name]


@atexit.register
def _remove_extracted() -> None:
    for directory in _EXTRACTED.values():
        shutil.rmtree(directory, ignore_errors=True)
