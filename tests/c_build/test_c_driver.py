"""The C test driver of tests/c drives pam.so through its fmi2* functions only: eight
instances in eight threads bit-identical to sequential runs, FMU-state round trips and
corrupt bytes, NULL pointers. It runs against the normal build and against an
ASan+UBSan build of the driver and the FMU (build-asan), which must stay silent."""

import subprocess

import pytest
from support.c_driver import DRIVER, SANITIZER_ENV, build_sanitized, run

CHECKS = ("threads", "states", "abuse")


def passed(done) -> None:
    assert done.returncode == 0, done.stdout + done.stderr
    assert "all checks passed" in done.stdout
    assert "FAIL" not in done.stdout
    assert done.stderr == "", done.stderr


@pytest.mark.parametrize("check", CHECKS)
def test_driver_check_passes(check):
    assert DRIVER.is_file(), f"{DRIVER} is missing: build with scripts/setup.sh"
    passed(run(DRIVER, check))


@pytest.fixture(scope="module")
def sanitized_driver():
    return build_sanitized()


@pytest.mark.slow
def test_sanitizer_build_reports_nothing(sanitized_driver):
    # the 10,000 life cycles of test_memory.py too (resident memory is not compared:
    # ASan's quarantine holds freed blocks back on purpose)
    passed(run(sanitized_driver, *CHECKS, "memory", "10000", env=SANITIZER_ENV))


@pytest.mark.slow
def test_sanitizer_build_would_report(sanitized_driver, tmp_path):
    """The sanitizers are really in: a leak in a program built like the driver is seen."""
    source = tmp_path / "leak.c"
    source.write_text("#include <stdlib.h>\nvoid *p;\n"
                      "int main(void) { p = malloc(10); p = 0; return 0; }\n")
    for target in (sanitized_driver.parent / "CMakeFiles" / "pam_driver.dir",
                   sanitized_driver.parents[2] / "CMakeFiles" / "pam.dir"):
        assert "-fsanitize=address,undefined" in (target / "flags.make").read_text()
    exe = tmp_path / "leak"
    subprocess.run(["cc", "-fsanitize=address,undefined", str(source), "-o", str(exe)], check=True)
    done = run(exe, env=SANITIZER_ENV)
    assert done.returncode != 0 and "LeakSanitizer" in done.stderr
