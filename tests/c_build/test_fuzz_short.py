"""Short coverage-guided fuzzing campaigns (fuzz/run.sh: libFuzzer, ASan + UBSan, linked
against the FMU's own objects), starting from the committed seed corpora, where inputs
of past crashes belong as regression tests: random sequences of FMI calls with random
arguments (fuzz_fmi), and forged FMU states whose fields are rewritten and whose
checksum is sealed again, so that the FMU's checks behind the checksum are what is
tested (fuzz_state). Any crash, leak, sanitizer report or unit slower than 60 s fails."""

import re
import shutil
import subprocess

import pytest
from support.checkout import REPO

SECONDS = 30


@pytest.mark.slow
@pytest.mark.parametrize("target", ["fuzz_fmi", "fuzz_state"])
def test_short_fuzz_campaign_finds_nothing(target):
    assert shutil.which("clang"), "clang with libFuzzer is missing: run scripts/setup.sh"
    # the timeout is a hang guard for the build and the campaign, not a measurement
    done = subprocess.run(["bash", str(REPO / "fuzz" / "run.sh"), str(SECONDS), target],
                          capture_output=True, text=True, timeout=SECONDS + 900)
    log = done.stdout + done.stderr
    assert done.returncode == 0, log[-4000:]
    for sign in ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:",
                 "deadly signal", "ALARM: working on the last Unit", "SUMMARY:"):
        assert sign not in log, log[-4000:]
    runs = re.search(r"stat::number_of_executed_units: (\d+)", log)
    assert runs and int(runs.group(1)) > 0, log[-4000:]
    print(f"{target}: {runs.group(1)} executions in {SECONDS} s")
