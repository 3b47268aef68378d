"""Where the tests find the checkout they run in: the repository, its build tree and the
tests' own folder (the working directory of the helpers run as child processes, which
import this package as `support`). The pam package itself never looks there (it
carries its FMU and core library)."""

from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
BUILD = REPO / "build"
TESTS = REPO / "tests"
