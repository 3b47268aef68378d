"""What each win64 DLL of the project's FMUs imports and exports, read from its PE headers
with mingw-w64's objdump (no wine needed): only Windows' own DLLs, and exactly the
functions of its FMI version, all of them, the same as its linux64 binary's."""

import shutil
import subprocess

import pytest
from support.checkout import REPO
from support.fmus import FMUS, MATRIX_NAMES, unzipped

TIMEOUT = 600  # a hang guard for objdump and nm, not a measurement


def binary(fmu: str, windows: bool) -> str:
    path = FMUS[fmu].binary(unzipped(fmu), windows=windows)
    assert path.is_file(), f"{fmu}.fmu has no {'win64' if windows else 'linux64'} binary"
    return str(path)

OBJDUMP = "x86_64-w64-mingw32-objdump"
# Windows' own DLLs, present on every installation: nothing to ship beside pam.dll
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ucrtbase.dll", "ntdll.dll", "advapi32.dll",
               "user32.dll", "bcrypt.dll"}
# FMI 2.0: the functions of both interface types, then the co-simulation ones
FMI2_COSIMULATION = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus",
}


# FMI 3.0: every function of its header, whatever the FMU supports
FMI3_FUNCTIONS = {line.split()[2].rstrip(";")
                  for line in (REPO / "c_src" / "fmi" / "fmi3Functions.h").read_text().splitlines()
                  if line.startswith("FMI3_Export ")}
EXPORTS = {2: ("fmi2", FMI2_COSIMULATION), 3: ("fmi3", FMI3_FUNCTIONS)}


@pytest.fixture(scope="module", params=MATRIX_NAMES)
def dll(request) -> tuple[str, str]:
    """Each FMU's win64 DLL: its name and objdump's account of its headers."""
    if shutil.which(OBJDUMP) is None:
        pytest.fail(f"{OBJDUMP} is missing (scripts/setup.sh installs mingw-w64 with it)")
    done = subprocess.run([OBJDUMP, "-p", "-f", binary(request.param, True)],
                          capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr
    return request.param, done.stdout


def imported_dlls(headers: str) -> list[str]:
    return [line.split(":", 1)[1].strip() for line in headers.splitlines()
            if line.strip().startswith("DLL Name:")]


def exported_names(headers: str) -> list[str]:
    """The names of objdump's export name table: "[   0] fmi2CancelStep" lines."""
    lines = headers.splitlines()
    start = lines.index("[Ordinal/Name Pointer] Table") + 1
    names = []
    for line in lines[start:]:
        if not line.strip().startswith("["):
            break
        names.append(line.split("]", 1)[1].strip())
    return names


def test_the_dll_is_a_64_bit_windows_dll(dll):
    _, pe_headers = dll
    assert "file format pei-x86-64" in pe_headers
    assert "architecture: i386:x86-64" in pe_headers


def test_the_dll_imports_only_windows_system_dlls(dll):
    fmu, pe_headers = dll
    dlls = imported_dlls(pe_headers)
    assert "kernel32.dll" in {d.lower() for d in dlls}, dlls  # the table was read
    foreign = [d for d in dlls if d.lower() not in SYSTEM_DLLS
               and not d.lower().startswith("api-ms-win-")]
    assert foreign == [], f"{fmu}.dll needs DLLs a Windows machine does not have: {foreign}"


def test_the_dll_exports_only_its_fmi_version_s_functions_and_all_a_master_needs(dll):
    fmu, pe_headers = dll
    prefix, needed = EXPORTS[FMUS[fmu].fmi]
    names = exported_names(pe_headers)
    assert [n for n in names if not n.startswith(prefix)] == []
    assert sorted(needed - set(names)) == []
    assert len(names) == len(set(names))


def test_the_dll_and_the_so_export_the_same_functions(dll):
    fmu, pe_headers = dll
    done = subprocess.run(["nm", "-D", "--defined-only", binary(fmu, False)],
                          capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr
    linux = {line.split()[-1] for line in done.stdout.splitlines() if line.strip()}
    assert set(exported_names(pe_headers)) == linux
