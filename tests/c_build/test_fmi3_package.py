"""pam3.fmu as a file and as a description: its hand-written modelDescription.xml says
what pam.fmu's says of every variable (reference, causality, unit, bounds, start), in
FMI 3.0's types, and declares only the capabilities its glue implements; the archive
holds the x86_64-linux and x86_64-windows binaries, sources/ with the
buildDescription.xml that lists them, and the licences; the binary exports every FMI 3.0
function and nothing else; and compiled from its sources by fmpy it computes what the
CMake build's binary computes, bit for bit."""

import platform
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract
from fmpy.build import build_platform_binary
from fmpy.model_description import read_build_description
from support.checkout import REPO
from support.fmus import FMUS, unzipped

from pam.engine import fmu as pam_fmu

SPEC = FMUS["pam3"]
FMI2 = ET.parse(FMUS["pam"].xml).getroot()
FMI3 = ET.parse(SPEC.xml).getroot()
TYPES = {"Real": "Float64", "Integer": "Int32", "Enumeration": "Enumeration",
         "Boolean": "Boolean"}
STRUCTURAL = {"N_L", "N_0"}
FUNCTIONS = {line.split()[2].rstrip(";")
             for line in (REPO / "c_src" / "fmi" / "fmi3Functions.h").read_text().splitlines()
             if line.startswith("FMI3_Export ")}


def fmi2_variables() -> dict[str, tuple[ET.Element, ET.Element]]:
    return {sv.get("name"): (sv, next(iter(sv))) for sv in FMI2.iter("ScalarVariable")}


def fmi3_variables() -> dict[str, ET.Element]:
    return {v.get("name"): v for v in FMI3.find("ModelVariables")}


def test_every_variable_of_pam_fmu_is_there_with_its_reference_unit_bounds_and_start():
    ours = fmi3_variables()
    for name, (sv, typ) in fmi2_variables().items():
        v = ours[name]
        assert v.get("valueReference") == sv.get("valueReference"), name
        assert v.tag == ("UInt64" if name in STRUCTURAL else TYPES[typ.tag]), name
        assert v.get("causality") == ("structuralParameter" if name in STRUCTURAL
                                      else sv.get("causality")), name
        assert v.get("variability") == sv.get("variability"), name
        for attribute in ("unit", "displayUnit", "min", "max", "start", "declaredType"):
            assert v.get(attribute) == typ.get(attribute), (name, attribute)
        assert v.get("description").startswith(sv.get("description")), name
    extra = set(ours) - set(fmi2_variables())
    assert extra == {"time", "p_pipeline", "v_pipeline", "p_bladder", "v_bladder"}
    assert ours["time"].get("causality") == "independent"
    references = [v.get("valueReference") for v in ours.values()]
    assert len(references) == len(set(references))


def test_the_types_units_experiment_and_categories_are_pam_fmu_s():
    def items(root, tag):
        return {t.get("name"): [(i.get("name"), i.get("value")) for i in t.iter("Item")]
                for t in root.iter(tag)}
    assert items(FMI3, "EnumerationType") == items(FMI2, "SimpleType")
    assert ET.tostring(FMI3.find("UnitDefinitions")) == ET.tostring(FMI2.find("UnitDefinitions"))
    assert FMI3.find("DefaultExperiment").attrib == FMI2.find("DefaultExperiment").attrib
    assert [c.attrib for c in FMI3.find("LogCategories")] == \
        [c.attrib for c in FMI2.find("LogCategories")]
    assert FMI3.get("instantiationToken") != FMI2.get("guid")


def test_only_the_implemented_capabilities_are_declared():
    cs = FMI3.find("CoSimulation").attrib
    assert FMI3.get("fmiVersion") == "3.0" and cs["modelIdentifier"] == "pam3"
    # implemented and tested: early return (test_fmi3_fmu.py), FMU states and their
    # serialization (test_fmi3_state.py), variable step sizes
    for flag in ("mightReturnEarlyFromDoStep", "canGetAndSetFMUState", "canSerializeFMUState",
                 "canHandleVariableCommunicationStepSize"):
        assert cs[flag] == "true", flag
    for flag in ("providesIntermediateUpdate", "canReturnEarlyAfterIntermediateUpdate",
                 "hasEventMode", "providesDirectionalDerivatives", "providesAdjointDerivatives",
                 "providesPerElementDependencies", "providesEvaluateDiscreteStates",
                 "canBeInstantiatedOnlyOncePerProcess", "needsExecutionTool"):
        assert cs[flag] == "false", flag
    assert cs["maxOutputDerivativeOrder"] == "0"
    assert FMI3.find("ModelExchange") is None and FMI3.find("ScheduledExecution") is None
    assert not [v for v in fmi3_variables().values() if v.get("intermediateUpdate") == "true"]


def test_archive_holds_both_platforms_sources_and_licences():
    names = set(zipfile.ZipFile(SPEC.file()).namelist())
    assert {"modelDescription.xml", "binaries/x86_64-linux/pam3.so",
            "binaries/x86_64-windows/pam3.dll", "sources/buildDescription.xml",
            "documentation/index.html", "documentation/licenses/pam-fmu-LICENSE.txt",
            "documentation/licenses/SUNDIALS-LICENSE.txt"} <= names
    assert not any(n.startswith("binaries/linux64") or n.startswith("binaries/win64")
                   for n in names)
    assert (unzipped("pam3") / "modelDescription.xml").read_bytes() == SPEC.xml.read_bytes()


def test_build_description_lists_every_source_in_the_archive():
    (config,) = read_build_description(str(SPEC.file()))
    assert config.modelIdentifier == "pam3"
    (files,) = [s.sourceFiles for s in config.sourceFileSets]
    sources = unzipped("pam3") / "sources"
    assert all((sources / f).is_file() for f in files)
    assert {"fmi3_glue.c", "fmu_glue.c", "fmu_state.c", "pam_fmi3_binding.c",
            "pam_unit.c"} <= set(files)
    assert any(f.startswith("sundials_src/") for f in files)
    assert not any(f.startswith("fmi2_") for f in files)  # FMI 3.0's glue only


def exported(library) -> set[str]:
    out = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True,
                         text=True, check=True).stdout
    return {line.split()[-1] for line in out.splitlines() if line.strip()}


@pytest.mark.skipif(shutil.which("nm") is None, reason="binutils' nm is not installed")
def test_binary_exports_every_fmi3_function_and_nothing_else():
    assert exported(SPEC.binary(unzipped("pam3"))) == FUNCTIONS
    assert len(FUNCTIONS) > 70


def test_binary_needs_no_sundials_library():
    out = subprocess.run(["ldd", str(SPEC.binary(unzipped("pam3")))], capture_output=True,
                         text=True, check=True).stdout
    assert "sundials" not in out.lower()


@pytest.mark.slow
@pytest.mark.skipif(not (sys.platform.startswith("linux") and platform.machine() == "x86_64"),
                    reason="the CMake-built reference binary is x86_64-linux")
def test_built_from_its_sources_it_computes_the_same_bits(tmp_path):
    unzipdir = tmp_path / "fmu"
    extract(str(SPEC.file()), unzipdir=str(unzipdir))
    shutil.rmtree(unzipdir / "binaries")
    build_dir = tmp_path / "build"
    build_dir.mkdir()
    # as for pam.fmu (test_source_fmu.py): fmpy's CMake project exports everything and
    # links no libm unless told
    build_platform_binary(unzipdir.resolve(), build_dir=build_dir.resolve(),
                          cmake_options={"CMAKE_C_VISIBILITY_PRESET": "hidden",
                                         "CMAKE_C_STANDARD_LIBRARIES": "-lm"})
    rebuilt = SPEC.binary(unzipdir)
    assert rebuilt.is_file()
    assert exported(rebuilt) == FUNCTIONS
    for config in ({"model": 1, "waveform": 1, "N_L": 4, "N_0": 3, "friction": 3},
                   {"model": 2, "waveform": 2, "capacitance": 3, "N_L": 6}):
        # scalars: fmpy's recorder sizes an array by its Dimension's start, not by N_L
        names = ("p2", "F2", "p22", "v0")
        ours = pam_fmu.simulate(config, stop_time=0.05, outputs=names, fmi=3,
                                fmu=_zipped(unzipdir, tmp_path))
        theirs = pam_fmu.simulate(config, stop_time=0.05, outputs=names, fmi=3)
        for name in names:
            assert np.array_equal(ours[name], theirs[name]), name


def _zipped(unzipdir, tmp_path):
    from fmpy.util import create_zip_archive

    archive = tmp_path / "pam3-source-built.fmu"
    if not archive.exists():
        create_zip_archive(archive, unzipdir)
        binaries = [n for n in zipfile.ZipFile(archive).namelist()
                    if n.startswith("binaries/") and not n.endswith("/")]
        assert binaries == ["binaries/x86_64-linux/pam3.so"]  # fmpy's, nothing else
    return archive
