"""Where the C test driver (tests/c) is, and how to build its ASan+UBSan variant:
shared by test_c_driver.py and test_memory.py."""

import os
import subprocess
from pathlib import Path

from support.checkout import BUILD, REPO

DRIVER = BUILD / "tests" / "c" / "pam_driver"
SANITIZED_BUILD = REPO / "build-asan"
# halt on the first report, so that the exit status carries it; leaks are reports too
SANITIZER_ENV = {
    "ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1:abort_on_error=0",
    "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1",
}


def run(driver: Path, *args: str, env: dict[str, str] | None = None,
        timeout: float = 600) -> subprocess.CompletedProcess:
    # the timeout guards against a hang; it is not a measurement
    return subprocess.run([str(driver), *args], capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, **(env or {})})


def build_sanitized() -> Path:
    """Configures build-asan with -DPAM_SANITIZE=ON and builds the driver and pam.so."""
    for command in (["cmake", "-S", str(REPO), "-B", str(SANITIZED_BUILD), "-DPAM_SANITIZE=ON",
                     "-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DPAM_WIN64=OFF",
                     "-DPAM_PYTHON_NATIVE=OFF"],
                    ["cmake", "--build", str(SANITIZED_BUILD), "-j", str(os.cpu_count() or 2),
                     "--target", "pam_driver"]):
        done = subprocess.run(command, capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return SANITIZED_BUILD / "tests" / "c" / "pam_driver"
