"""Each FMU as a file: valid for fmpy, self-contained, exporting only fmi2* symbols, with
its hand-written description and its licences."""

import shutil
import subprocess
import zipfile

import pytest
from fmpy.validation import validate_fmu
from support.fmus import FMUS, NAMES, unzipped

LICENCES = {"documentation/licenses/pam-fmu-LICENSE.txt"}
SUNDIALS_LICENCES = {"documentation/licenses/SUNDIALS-LICENSE.txt",
                     "documentation/licenses/SUNDIALS-NOTICE.txt"}


def linux_binary(fmu: str):
    return unzipped(fmu) / "binaries" / "linux64" / f"{fmu}.so"


@pytest.mark.parametrize("fmu", NAMES)
def test_fmpy_validate_finds_no_problem(fmu):
    assert validate_fmu(str(FMUS[fmu].file())) == []


@pytest.mark.parametrize("fmu", NAMES)
def test_archive_holds_description_binaries_documentation_and_licences(fmu):
    names = set(zipfile.ZipFile(FMUS[fmu].file()).namelist())
    assert {"modelDescription.xml", f"binaries/linux64/{fmu}.so",
            "documentation/index.html"} | LICENCES <= names
    # SUNDIALS' licence where its code is inside, and its sources only there
    assert (SUNDIALS_LICENCES <= names) == FMUS[fmu].sundials
    assert any(n.startswith("sources/sundials_src/") for n in names) == FMUS[fmu].sundials


@pytest.mark.parametrize("fmu", NAMES)
def test_archive_holds_the_hand_written_description(fmu):
    assert (unzipped(fmu) / "modelDescription.xml").read_bytes() == FMUS[fmu].xml.read_bytes()


@pytest.mark.parametrize("fmu", NAMES)
def test_binary_needs_no_sundials_library(fmu):
    out = subprocess.run(["ldd", str(linux_binary(fmu))], capture_output=True, text=True,
                         check=True).stdout
    assert "sundials" not in out.lower()


@pytest.mark.skipif(shutil.which("nm") is None, reason="binutils' nm is not installed")
@pytest.mark.parametrize("fmu", NAMES)
def test_binary_exports_only_fmi2_functions(fmu):
    out = subprocess.run(["nm", "-D", "--defined-only", str(linux_binary(fmu))],
                         capture_output=True, text=True, check=True).stdout
    exported = [line.split()[-1] for line in out.splitlines() if line.strip()]
    assert exported, "nm listed no symbols"
    assert [s for s in exported if not s.startswith("fmi2")] == []
    assert {"fmi2Instantiate", "fmi2DoStep", "fmi2GetReal"} <= set(exported)


def test_every_fmu_exports_the_same_functions():
    """One glue: the same FMI interface from every binary."""
    def exported(fmu):
        out = subprocess.run(["nm", "-D", "--defined-only", str(linux_binary(fmu))],
                             capture_output=True, text=True, check=True).stdout
        return {line.split()[-1] for line in out.splitlines() if line.strip()}
    first = exported(NAMES[0])
    assert all(exported(fmu) == first for fmu in NAMES[1:])
