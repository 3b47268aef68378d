"""Shared fixtures, for the tests of every folder: the built FMU, its model description,
an unpacked copy. tests/README.md maps the folders; tests/support holds the helpers."""

import shutil
from pathlib import Path

import pytest
from fmpy import extract, read_model_description

from pam.engine import fmu_path


@pytest.fixture(scope="session")
def fmu_file() -> Path:
    path = fmu_path()
    assert path.is_file(), f"{path} is missing: build it with scripts/setup.sh"
    return path


@pytest.fixture(scope="session")
def model_description(fmu_file: Path):
    return read_model_description(str(fmu_file))


@pytest.fixture(scope="session")
def unzipped(fmu_file: Path):
    directory = extract(str(fmu_file))
    yield Path(directory)
    shutil.rmtree(directory, ignore_errors=True)
