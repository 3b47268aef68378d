"""The project's C files follow .clang-format (the official FMI headers are not ours)."""

import shutil
import subprocess

from support.checkout import REPO

FOLDERS = ("c_src", "fmu", "tests/c", "fuzz", "bench")
THEIRS = REPO / "c_src" / "fmi"


def project_c_files():
    files = [p for folder in FOLDERS for p in sorted((REPO / folder).rglob("*.[ch]"))]
    return [p for p in files if p.parent != THEIRS]


def test_every_project_c_file_is_formatted():
    tool = shutil.which("clang-format")
    assert tool, "clang-format is missing: run scripts/setup.sh"
    files = project_c_files()
    assert len(files) > 20
    done = subprocess.run([tool, "--dry-run", "--Werror", *map(str, files)],
                          capture_output=True, text=True, cwd=REPO, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
