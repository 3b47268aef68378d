"""Where the native files are: pam.fmu, its FMI 3.0 sibling pam3.fmu, the closed loop's
muscle.fmu and controller.fmu, the core library and its C header ship inside the package
(pam/_native/, filled by the build), so an installed copy finds them wherever it is;
$PAM_FMU, $PAM_FMU3, $PAM_MUSCLE_FMU, $PAM_CONTROLLER_FMU and $PAM_CORE_LIB override them.
"""

import atexit
import os
from contextlib import ExitStack
from functools import cache
from importlib import resources
from pathlib import Path

NATIVE = "_native"
FMU, CORE_LIBRARY, C_API_HEADER = "pam.fmu", "libpamcore.so", "pam_api.h"
FMU3 = "pam3.fmu"
LOOP_FMUS = ("muscle.fmu", "controller.fmu")
HOW_TO_BUILD = ("build it with `cmake --build build` in a pam.fmu checkout, which copies "
                f"{FMU}, {CORE_LIBRARY} and {C_API_HEADER} into python/pam/{NATIVE}/, then "
                "reinstall the package")

# A package inside a zip file hands out temporary copies; they live as long as the process
_COPIES = ExitStack()
atexit.register(_COPIES.close)


class MissingNativeFile(FileNotFoundError):
    """A native file is not where it should be; str() names it and says how to build it."""


@cache
def _packaged(name: str) -> Path:
    return _COPIES.enter_context(resources.as_file(resources.files("pam") / NATIVE / name))


def _find(name: str, variable: str | None) -> Path:
    override = os.environ.get(variable) if variable else None
    if override:
        path = Path(override)
        if not path.is_file():
            raise MissingNativeFile(f"${variable} = {override}: no such file (unset it to "
                                    f"use the package's {name})")
        return path
    path = _packaged(name)
    if not path.is_file():
        override_hint = f", or set ${variable} to one" if variable else ""
        raise MissingNativeFile(f"{name} is missing from the pam package ({path}): "
                                f"{HOW_TO_BUILD}{override_hint}")
    return path


def fmu_path() -> Path:
    """pam.fmu: $PAM_FMU, else the package's own copy."""
    return _find(FMU, "PAM_FMU")


def fmu3_path() -> Path:
    """pam3.fmu, the FMI 3.0 FMU of the same core: $PAM_FMU3, else the package's own copy."""
    return _find(FMU3, "PAM_FMU3")


def loop_fmu_path(name: str) -> Path:
    """muscle.fmu or controller.fmu (the closed loop's other units): $PAM_MUSCLE_FMU or
    $PAM_CONTROLLER_FMU, else the package's own copy."""
    if name not in LOOP_FMUS:
        raise ValueError(f"{name!r} is not one of {', '.join(LOOP_FMUS)}")
    return _find(name, f"PAM_{name.removesuffix('.fmu').upper()}_FMU")


def core_library() -> Path:
    """The core library for cffi: $PAM_CORE_LIB, else the package's own copy."""
    return _find(CORE_LIBRARY, "PAM_CORE_LIB")


def c_api_header() -> Path:
    """pam_api.h, the core library's API as cffi reads it: the package's own copy."""
    return _find(C_API_HEADER, None)
