"""The layers of the C code (cmake/layers.cmake, the table in CMakeLists.txt): the
configure step refuses an #include that crosses them, naming the file and the header,
and refuses a file no layer holds and two files of one name; past that check, the
compiler finds no header a layer may not include. Each case configures a copy of the
tree with one change."""

import json
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest
from support.checkout import BUILD, REPO

# what configuring the tree reads
TREE = ("CMakeLists.txt", "modelDescription.xml", "cmake", "c_src", "fmu", "tests/c")
SUNDIALS = BUILD / "deps" / "sundials-linux64"


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    for rel in TREE:
        source, target = REPO / rel, tmp_path / rel
        if source.is_dir():
            shutil.copytree(source, target, ignore=shutil.ignore_patterns("*.html"))
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(source, target)
    return tmp_path


def configure(root: Path) -> subprocess.CompletedProcess:
    assert (SUNDIALS / "include" / "cvode" / "cvode.h").is_file(), \
        f"{SUNDIALS} is missing: run scripts/setup.sh"
    return subprocess.run(["cmake", "-S", str(root), "-B", str(root / "build"),
                           f"-DSUNDIALS_ROOT={SUNDIALS}", "-DPAM_WIN64=OFF",
                           "-DPAM_PYTHON_NATIVE=OFF", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"],
                          capture_output=True, text=True, timeout=300)


def add_include(path: Path, include: str) -> None:
    """One more #include line, after the file's first."""
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    first = next(i for i, line in enumerate(lines) if line.startswith("#include"))
    lines.insert(first + 1, f"#include {include}\n")
    path.write_text("".join(lines), encoding="utf-8")


def refusal(root: Path) -> str:
    """The configure step's message, one line (CMake wraps long ones)."""
    done = configure(root)
    assert done.returncode != 0, "the tree configured: " + done.stdout[-2000:]
    return " ".join(done.stderr.split())


def test_the_tree_as_committed_configures(tree):
    done = configure(tree)
    assert done.returncode == 0, done.stderr[-3000:]


CROSSINGS = [
    # the physics: no glue, no unit interface, no FMI, no solver, no SUNDIALS, no binding
    ("c_src/pam/pam_geometry.c", '"fmu_glue.h"', "c_src/glue"),
    ("c_src/pam/pam_model.h", '"fmu_unit.h"', "c_src/unit"),
    ("c_src/pam/pam_valve.c", '"fmi2Functions.h"', "c_src/fmi"),
    ("c_src/pam/pam_model.c", '"cvode_solver.h"', "c_src/solver"),
    ("c_src/muscle/muscle_law.c", '"pam_layout.h"', "c_src/pam"),
    ("c_src/controller/controller_law.c", '"controller_config.h"', "fmu/controller"),
    # the glue: no physics, no solver, no binding
    ("c_src/glue/fmu_state.c", '"pam_model.h"', "c_src/pam"),
    ("c_src/glue/fmi2/fmi2_values.c", '"pam_config.h"', "fmu/pam"),
    ("c_src/glue/fmi3/fmi3_state.c", '"cvode_solver.h"', "c_src/solver"),
    # a binding: no glue, no FMI, no other FMU's binding
    ("fmu/pam/pam_unit.c", '"fmi2_instance.h"', "c_src/glue/fmi2"),
    ("fmu/muscle/muscle_unit.c", '"pam_config.h"', "fmu/pam"),
    # the core library: no FMI
    ("c_src/core/pam_api.c", '"fmi3Functions.h"', "c_src/fmi"),
]


@pytest.mark.parametrize(("file", "include", "folder"), CROSSINGS,
                         ids=[f"{f} {i}" for f, i, _ in CROSSINGS])
def test_an_include_across_the_layers_fails_to_configure(tree, file, include, folder):
    add_include(tree / file, include)
    header = include.strip('"')
    assert f"{file} includes {header} ({folder}), which {Path(file).parent} may not " \
           "include" in refusal(tree)


def test_sundials_outside_the_solver_fails_to_configure(tree):
    add_include(tree / "c_src/pam/pam_valve.c", "<cvode/cvode.h>")
    assert "c_src/pam/pam_valve.c includes SUNDIALS' cvode/cvode.h: only the solver" \
        in refusal(tree)


def test_a_header_of_no_folder_fails_to_configure(tree):
    add_include(tree / "c_src/pam/pam_wall.c", '"pam_nowhere.h"')
    assert 'c_src/pam/pam_wall.c includes "pam_nowhere.h", which is no header' in refusal(tree)


def test_two_files_of_one_name_fail_to_configure(tree):
    shutil.copy(tree / "c_src/pam/pam_wall.h", tree / "fmu/pam/pam_wall.h")
    assert "c_src/pam/pam_wall.h and fmu/pam/pam_wall.h have the same name" in refusal(tree)


def test_a_file_of_no_layer_fails_to_configure(tree):
    (tree / "c_src/pam/pam_extra.c").write_text("/* belongs nowhere */\n")
    (tree / "c_src/extra").mkdir()
    (tree / "c_src/extra/extra.h").write_text("/* belongs nowhere */\n")
    message = refusal(tree)
    assert "c_src/pam/pam_extra.c is a source of no layer" in message
    assert "c_src/extra/extra.h: c_src/extra is no layer's folder" in message


def compile_command(root: Path, file: str) -> list[str]:
    """The build's own compile line of FILE, to check its syntax only."""
    commands = json.loads((root / "build" / "compile_commands.json").read_text())
    entry, = [c for c in commands if c["file"] == str(root / file)]
    return [*shlex.split(entry["command"]), "-fsyntax-only"]


@pytest.mark.parametrize(("file", "include"), [
    ("c_src/pam/pam_geometry.c", '"fmu_glue.h"'),
    ("c_src/glue/fmu_state.c", '"pam_model.h"'),
    ("c_src/solver/cvode_solver.c", '"fmu_unit.h"'),
    ("fmu/pam/pam_unit.c", '"fmi2Functions.h"'),
], ids=["physics-glue", "glue-physics", "solver-unit", "binding-fmi"])
def test_the_compiler_finds_no_header_of_another_layer(tree, file, include):
    assert configure(tree).returncode == 0
    command = compile_command(tree, file)
    done = subprocess.run(command, capture_output=True, text=True, cwd=tree / "build")
    assert done.returncode == 0, done.stderr  # the file compiles as it is
    add_include(tree / file, include)
    done = subprocess.run(command, capture_output=True, text=True, cwd=tree / "build")
    assert done.returncode != 0 and f"{include.strip(chr(34))}: No such file" in done.stderr, \
        done.stderr
