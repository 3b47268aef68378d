"""Runs pam.fmu, or its FMI 3.0 sibling pam3.fmu, through fmpy."""

import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path

import fmpy
import numpy as np
from fmpy.fmi3 import FMU3Slave
from fmpy.model_description import ModelDescription

from pam.engine.native import fmu3_path, fmu_path

OUTPUTS = ("pS", "p2", "F2")
FMI_VERSIONS = (2, 3)


def structural_parameters(model_description: ModelDescription) -> set[str]:
    """The names of an FMI 3.0 description's structural parameters (N_L, N_0)."""
    return {v.name for v in model_description.modelVariables
            if v.causality == "structuralParameter"}


def configure(fmu: FMU3Slave, model_description: ModelDescription,
              values: Mapping[str, float]) -> dict[str, float]:
    """Sets an instantiated FMI 3.0 FMU's structural parameters among values, in
    configuration mode (the only mode that takes them); returns the other values."""
    structural = structural_parameters(model_description)
    by_name = {v.name: v for v in model_description.modelVariables}
    mine = {name: value for name, value in values.items() if name in structural}
    if mine:
        fmu.enterConfigurationMode()
        for name, value in mine.items():
            fmu.setUInt64([by_name[name].valueReference], [int(value)])
        fmu.exitConfigurationMode()
    return {name: value for name, value in values.items() if name not in structural}


def simulate(
    params: Mapping[str, float] | None = None,
    *,
    stop_time: float = 0.5,
    step: float = 1e-3,
    tolerance: float | None = None,
    outputs: Sequence[str] = OUTPUTS,
    fmu: Path | None = None,
    fmi: int = 2,
) -> np.ndarray:
    """Simulates the FMU (pam.fmu, or pam3.fmu with fmi=3) from t = 0 with communication
    step `step`, the same grid either way.

    Returns fmpy's structured array (field 'time' plus one field per output).
    """
    if fmi not in FMI_VERSIONS:
        raise ValueError(f"fmi = {fmi!r}: pam's FMUs are of FMI 2 (pam.fmu) and 3 (pam3.fmu)")
    path = str(fmu or (fmu_path() if fmi == 2 else fmu3_path()))
    arguments = dict(stop_time=stop_time, step_size=step, output_interval=step,
                     relative_tolerance=tolerance, output=list(outputs))
    if fmi == 2:
        return fmpy.simulate_fmu(path, start_values=dict(params or {}), **arguments)
    # fmpy sets every start value in the instantiated state, where FMI 3.0 takes no
    # structural parameter: those go in first, in configuration mode
    from fmpy.simulation import instantiate_fmu

    directory = fmpy.extract(path)
    try:
        md = fmpy.read_model_description(directory)
        instance = instantiate_fmu(directory, md, "CoSimulation")
        try:
            rest = configure(instance, md, dict(params or {}))
            return fmpy.simulate_fmu(directory, model_description=md, fmu_instance=instance,
                                     start_values=rest, **arguments)
        finally:
            instance.freeInstance()
    finally:
        shutil.rmtree(directory, ignore_errors=True)
