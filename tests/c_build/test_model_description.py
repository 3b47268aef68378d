"""Each FMU's hand-written modelDescription.xml against its unit's C table
(tests/c/fmu_tables.c prints them): value references, kinds, causalities, start values,
bounds, units and the GUID; then what every description of the project shares."""

import math
import xml.etree.ElementTree as ET

import pytest
from support.fmus import FMUS, NAMES, c_rows, tables

XML = {name: ET.parse(fmu.xml).getroot() for name, fmu in FMUS.items()}
XML_TYPE = {"Real": ("Real",), "Integer": ("Enumeration", "Integer"), "Boolean": ("Boolean",)}
# pam.fmu's outputs; every other computed variable of it is a local
OUTPUTS = {"pam": {"p2", "F2"}, "muscle": {"x", "F"}, "controller": {"duty"}}


def variables(name: str) -> list:
    return XML[name].find("ModelVariables").findall("ScalarVariable")


def by_name(name: str) -> dict:
    return {v.get("name"): v for v in variables(name)}


def type_element(variable):
    return next(child for child in variable if child.tag in
                ("Real", "Integer", "Enumeration", "Boolean", "String"))


SETTABLE = [(fmu, v.get("name")) for fmu in NAMES for v in variables(fmu)
            if v.get("causality") in ("input", "parameter")]
COMPUTED = [(fmu, v.get("name")) for fmu in NAMES for v in variables(fmu)
            if v.get("causality") in ("output", "local")]


@pytest.mark.parametrize("fmu", NAMES)
def test_guid_matches_the_binary(fmu):
    assert XML[fmu].get("guid") == tables()[fmu]["guid"]


def test_every_fmu_has_its_own_guid():
    guids = [XML[fmu].get("guid") for fmu in NAMES]
    assert len(set(guids)) == len(guids)


@pytest.mark.parametrize("fmu", NAMES)
def test_every_xml_variable_is_known_to_the_c_table(fmu):
    names = by_name(fmu)
    assert set(names) == set(c_rows(fmu)) | set(tables()[fmu]["outputs"])
    assert len(names) == len(variables(fmu)), "duplicate names"
    assert len({v.get("valueReference") for v in variables(fmu)}) == len(variables(fmu))


@pytest.mark.parametrize(("fmu", "name"), SETTABLE, ids=[f"{f}-{n}" for f, n in SETTABLE])
def test_settable_variable_matches_c_table(fmu, name):
    row, var = c_rows(fmu)[name], by_name(fmu)[name]
    element = type_element(var)
    assert int(var.get("valueReference")) == row["vr"]
    assert element.tag in XML_TYPE[row["kind"]]
    assert var.get("causality") == row["causality"]
    if row["causality"] == "input":
        assert var.get("variability") == "continuous"
        assert var.get("initial") is None
    else:
        assert var.get("variability") == "fixed"
        assert var.get("initial") in (None, "exact")
    start = element.get("start")
    if row["kind"] == "Boolean":
        assert start == ("true" if row["start"] else "false")
    else:
        assert float(start) == row["start"]
    if row["kind"] == "Real":
        assert element.get("unit") == row["unit"]
        for bound in ("min", "max"):
            if math.isinf(row[bound]):
                assert element.get(bound) is None, bound
            else:
                assert float(element.get(bound)) == row[bound], bound
    elif element.tag == "Integer":
        assert (int(element.get("min")), int(element.get("max"))) == (row["min"], row["max"])
    elif row["kind"] == "Integer":
        items = XML[fmu].find(f"TypeDefinitions/SimpleType[@name='{element.get('declaredType')}']")
        values = sorted(int(i.get("value")) for i in items.iter("Item"))
        assert values == list(range(int(row["min"]), int(row["max"]) + 1))


@pytest.mark.parametrize(("fmu", "name"), COMPUTED, ids=[f"{f}-{n}" for f, n in COMPUTED])
def test_computed_variable_matches_c_outputs(fmu, name):
    table = tables()[fmu]
    index = table["outputs"].index(name)
    var = by_name(fmu)[name]
    assert int(var.get("valueReference")) == table["first_output_vr"] + index
    assert var.get("causality") == ("output" if name in OUTPUTS[fmu] else "local")
    assert var.get("variability") == "continuous"
    assert var.get("initial") == "calculated"
    assert type_element(var).get("start") is None


@pytest.mark.parametrize("fmu", NAMES)
def test_units_are_declared_with_display_units(fmu):
    units = {u.get("name"): u for u in XML[fmu].find("UnitDefinitions")}
    used = {type_element(v).get("unit") for v in variables(fmu)} - {None}
    assert used <= set(units)
    assert "1" in units
    if "Pa" in units:
        displays = {d.get("name"): float(d.get("factor")) for d in units["Pa"].iter("DisplayUnit")}
        assert displays == {"bar": 1e-5, "MPa": 1e-6}
    for v in variables(fmu):  # a display unit belongs to the variable's unit
        element = type_element(v)
        if element.get("displayUnit"):
            names = {d.get("name") for d in units[element.get("unit")].iter("DisplayUnit")}
            assert element.get("displayUnit") in names, v.get("name")


@pytest.mark.parametrize("fmu", NAMES)
def test_default_experiment(fmu):
    experiment = XML[fmu].find("DefaultExperiment")
    assert float(experiment.get("startTime")) == 0.0
    assert float(experiment.get("stopTime")) == FMUS[fmu].stop_time
    assert float(experiment.get("stepSize")) == FMUS[fmu].step_size
    if FMUS[fmu].sundials:  # the tolerance of a unit that integrates
        assert float(experiment.get("tolerance")) == 1e-6


@pytest.mark.parametrize("fmu", NAMES)
def test_model_structure_lists_the_outputs(fmu):
    outputs = {str(i + 1) for i, v in enumerate(variables(fmu)) if v.get("causality") == "output"}
    assert {v.get("name") for v in variables(fmu) if v.get("causality") == "output"} == \
        OUTPUTS[fmu]
    structure = XML[fmu].find("ModelStructure")
    assert {u.get("index") for u in structure.find("Outputs")} == outputs
    assert {u.get("index") for u in structure.find("InitialUnknowns")} == outputs


def test_loop_outputs_declare_what_they_depend_on():
    """The lift is a state, so a master may run muscle -> controller -> pam in one pass
    without an algebraic loop; the pull and the duty follow their inputs at once."""
    def dependencies(fmu):
        index = {str(i + 1): v.get("name") for i, v in enumerate(variables(fmu))}
        return {index[u.get("index")]: {index[d] for d in u.get("dependencies").split()}
                for u in XML[fmu].find("ModelStructure/Outputs")}
    assert dependencies("muscle") == {"x": set(), "F": {"p"}}
    assert dependencies("controller") == {"duty": {"x"}}


@pytest.mark.parametrize("fmu", NAMES)
def test_capability_flags(fmu):
    cs = XML[fmu].find("CoSimulation").attrib
    assert cs["modelIdentifier"] == fmu
    assert cs["canHandleVariableCommunicationStepSize"] == "true"
    assert cs["canBeInstantiatedOnlyOncePerProcess"] == "false"
    assert cs["canGetAndSetFMUstate"] == cs["canSerializeFMUstate"] == "true"
    assert cs["providesDirectionalDerivative"] == "false"
    assert XML[fmu].get("variableNamingConvention") == "flat"
    assert XML[fmu].get("fmiVersion") == "2.0"


def test_every_description_lists_the_glue_s_log_categories():
    """One glue serves every FMU: its categories, in its order, are every FMU's."""
    lists = {fmu: [c.get("name") for c in XML[fmu].find("LogCategories")] for fmu in NAMES}
    assert all(names == ["logStatusError", "logStatusWarning", "logEvents", "logSolver"]
               for names in lists.values()), lists


def test_every_description_lists_the_glue_as_its_sources():
    glue = {f.get("name") for f in XML["pam"].iter("File") if f.get("name").startswith("fmi2_")}
    assert len(glue) >= 5
    for fmu in NAMES:
        files = {f.get("name") for f in XML[fmu].iter("File")}
        assert glue <= files, fmu
        assert f"{fmu}_fmu.c" in files  # the file that binds the FMU's unit
        assert any(name.startswith("sundials_src/") for name in files) == FMUS[fmu].sundials
